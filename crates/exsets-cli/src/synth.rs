//! `exsets synth`: answer queries from a model file, as contours or images, written as they
//! are made.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, anyhow, bail};
use exsets_core::{
    ExampleSeq, ImageModel, ImageOptions, ImageSynthesis, LearnedSets, SetModel, SynthError,
    Synthesis, Synthesizer,
};
use glam::DVec2;
use image::RgbaImage;

use crate::format;
use crate::{Background, SynthArgs, draw};

/// Parses `--at` values.
fn parse_at(values: &[String], dim: usize) -> Result<Vec<Vec<f64>>> {
    let mut out = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        let q: Vec<f64> = v
            .split(',')
            .map(|f| f.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| {
                format!(
                    "--at {:?} (query {i}): not comma-separated numbers",
                    format::shortened(v)
                )
            })?;
        format::check_query_row(&q, dim)
            .map_err(|kind| anyhow!("--at: query {i}{}{kind}", kind.separator()))?;
        out.push(q);
    }
    Ok(out)
}

/// The bounding box of every example contour, with a margin.
fn shape_bounds(seq: &ExampleSeq) -> (DVec2, DVec2) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for p in seq.examples().iter().flat_map(|e| &e.shape) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    (lo - 8.0, hi + 8.0)
}

/// The image model on `model`, decoding the images of its textured examples from `files`.
fn image_model(
    a: &SynthArgs,
    model: &Arc<SetModel>,
    seq: &ExampleSeq,
    learned: &LearnedSets,
    files: &format::ImageFiles,
) -> Result<ImageModel> {
    // An image that cannot be decoded is the file's error, said as such; the image model
    // only hears that it is missing.
    let unreadable = std::sync::Mutex::new(None);
    let built = ImageModel::from_set_model_with_images(
        Arc::clone(model),
        seq,
        learned,
        ImageOptions::new(),
        |i| {
            files.load(i).map_err(|e| {
                let mut first = unreadable
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                first.get_or_insert(e);
                SynthError::NoImages
            })
        },
    );
    let unreadable = unreadable
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    match (built, unreadable) {
        (Ok(model), _) => Ok(model),
        (Err(_), Some(e)) => Err(e.into()),
        (Err(e), None) => {
            Err(e).with_context(|| format!("{}: building the image model", a.model.display()))
        }
    }
}

/// `exsets synth`.
///
/// # Errors
/// A bad model or query, an unwritable output.
pub(crate) fn synth(a: &SynthArgs) -> Result<()> {
    if a.size.is_some() && a.images.is_none() {
        bail!("--size sets the size of --images' images; give --images DIR too");
    }
    format::note_inputs(std::iter::once(a.model.as_path()).chain(a.queries.as_deref()));
    // `--out -` is standard output, as no `--out` is.
    let out_file = a.out.as_deref().filter(|p| *p != Path::new(format::STDIN));
    if let Some(path) = out_file {
        format::check_output(path).context("--out")?;
    }
    // The images are checked now (and their budget), and decoded only with `--images`, when
    // the image model asks for them: its textured examples' (the sets' centres, or every
    // example where answers may come from the nearest examples).
    let format::ModelFile {
        seq,
        learned,
        model,
        images: image_files,
    } = format::Load::new()
        .limits(a.limits.limits())
        .defer_images()
        .model(&a.model)?;
    let image_files = a.images.is_some().then_some(image_files);
    // One set model, shared with the image model when there is one.
    let model = Arc::new(model);
    // With `--images`: the image model and the folder its images go to.
    let images = match (&a.images, &image_files) {
        (Some(_), Some(files)) if files.is_empty() => bail!(
            "{}: --images needs a model whose examples have images (fit an examples file \
             written with `exsets gen --images`, or one whose examples name their images)",
            a.model.display()
        ),
        (Some(dir), Some(files)) => Some((image_model(a, &model, &seq, &learned, files)?, dir)),
        _ => None,
    };
    let dim = seq.param_dim();
    let mut queries = parse_at(&a.at, dim)?;
    if let Some(path) = &a.queries {
        // A `.csv` file is CSV; another is what it holds: a JSON object is a queries file
        // (or the wrong kind of file, which the loader names), other text CSV.
        let is_csv = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
            || (path != Path::new(format::STDIN) && format::sniff(path)? == format::FileKind::Text);
        queries.extend(if is_csv {
            format::load_queries_csv(path, dim)?
        } else {
            format::load_queries_json(path, dim)?
        });
    }
    if queries.is_empty() {
        bail!("no query: give --at X,Y or --queries FILE");
    }
    let mut out = Synthesis::with_sizes(model.shape_len(), dim);
    let mut image_out = match a.size {
        Some((w, h)) => ImageSynthesis::with_size(w, h).context("--size")?,
        None => ImageSynthesis::new(),
    };
    let image_dir = images.as_ref().map(|(_, dir)| *dir);
    // Every picture this run will write, checked before any work (a link or a folder in the
    // way, an input of the run).
    for (dir, prefix, flag) in [
        (image_dir, "image", "--images"),
        (a.png.as_ref(), "query", "--png"),
    ] {
        if let Some(dir) = dir.filter(|d| d.is_dir()) {
            for i in 0..queries.len() {
                format::check_output(&picture_path(dir, prefix, i)).context(flag)?;
            }
        }
    }
    // The pictures are staged beside their targets as they are made (one in memory) and put
    // in place with the results when every query has been answered: a failed or
    // interrupted `synth` leaves every file as it was.
    let mut pictures = format::Outputs::new();
    for dir in [image_dir, a.png.as_ref()].into_iter().flatten() {
        pictures.create_dir_all(dir)?;
    }
    let contours = a.png.as_ref().map(|dir| (dir, shape_bounds(&seq)));
    let source = |i: usize| query_source(a, i);
    let summary = Summary::default();
    // One query's record, and its pictures: run as the results are written.
    let answer = |i: usize| -> Result<format::SynthesisRecord> {
        let q = &queries[i];
        let (synthesis, textures) = match &images {
            Some((im, dir)) => {
                im.synthesize_into(q, &mut image_out)
                    .with_context(|| source(i))?;
                let textured = im.textured_examples();
                let textures = image_out
                    .texture_indices()
                    .iter()
                    .zip(image_out.weights())
                    .map(|(&t, &weight)| format::TextureWeight {
                        example: textured[t],
                        weight,
                    })
                    .collect();
                if let Some(frame) = image_out.image() {
                    // Row by row over the background: no straight copy of a large image.
                    let background = match a.background {
                        Background::Transparent => None,
                        Background::Colour(rgb) => Some(rgb),
                    };
                    pictures.save_png_rows(
                        &picture_path(dir, "image", i),
                        frame.dimensions(),
                        |y, row| frame.straight_row_into(y, background, row),
                    )?;
                }
                (image_out.synthesis(), textures)
            }
            None => {
                model
                    .synthesize_into(q, &mut out)
                    .with_context(|| source(i))?;
                (&out, Vec::new())
            }
        };
        summary.add(synthesis);
        let record = format::SynthesisRecord {
            query: q.clone(),
            shape: synthesis.shape.iter().map(|p| [p.x, p.y]).collect(),
            set: synthesis.set,
            param_used: synthesis.param_used.clone(),
            clamped: synthesis.clamped,
            clamp_distance: synthesis.clamp_distance,
            from_nearest: synthesis.from_nearest,
            bound: synthesis.bound,
            textures,
        };
        if let Some((dir, bounds)) = contours {
            let picture = contour_png(&seq, &record, bounds)?;
            pictures.save_png(&picture_path(dir, "query", i), &picture)?;
        }
        Ok(record)
    };
    let mut results = format::Outputs::new();
    // A query that failed stops the writing: its error is the one reported.
    write_synthesis(out_file, queries.len(), answer, &mut results)?;
    results.append(pictures);
    results.commit()?;
    say!("{}", summary.line(queries.len()));
    Ok(())
}

/// What `synth` says on standard error when it is done: how many queries were answered
/// where asked, how many clamped and how far, and the largest error bound.
#[derive(Debug, Default)]
struct Summary {
    clamped: std::cell::Cell<usize>,
    farthest: std::cell::Cell<f64>,
    largest_bound: std::cell::Cell<Option<f64>>,
}

impl Summary {
    fn add(&self, s: &Synthesis) {
        if s.clamped {
            self.clamped.set(self.clamped.get() + 1);
            self.farthest.set(self.farthest.get().max(s.clamp_distance));
        }
        if let Some(b) = s.bound {
            self.largest_bound
                .set(Some(self.largest_bound.get().map_or(b, |m| m.max(b))));
        }
    }

    fn line(&self, queries: usize) -> String {
        let clamped = self.clamped.get();
        let mut line = format!(
            "{queries} {}: {} answered where asked, {clamped} clamped",
            if queries == 1 { "query" } else { "queries" },
            queries - clamped
        );
        if clamped > 0 {
            let _ = write!(
                line,
                " (the farthest {:.3} from its query, in the parameter's units)",
                self.farthest.get()
            );
        }
        if let Some(b) = self.largest_bound.get() {
            let _ = write!(line, "; largest error bound {b:.3} (the contour's units)");
        }
        line
    }
}

/// Where query `i` of the run came from, for its errors: `--at` (given first) or the
/// queries file.
fn query_source(a: &SynthArgs, i: usize) -> String {
    match (i.checked_sub(a.at.len()), &a.queries) {
        (Some(k), Some(file)) => format!("{}: query {k} (query {i} of the run)", file.display()),
        _ => format!(
            "--at {:?} (query {i})",
            a.at.get(i).map_or("", |v| v.as_str())
        ),
    }
}

/// The picture of query `i` in `dir`: `<prefix>_NNNN.png`.
fn picture_path(dir: &Path, prefix: &str, i: usize) -> PathBuf {
    dir.join(format!("{prefix}_{i:04}.png"))
}

/// The contour picture of one result (`--png`): its contour over the examples' `bounds`, and
/// the query.
fn contour_png(
    seq: &ExampleSeq,
    r: &format::SynthesisRecord,
    (lo, hi): (DVec2, DVec2),
) -> Result<RgbaImage> {
    let size = (hi - lo).ceil().clamp(DVec2::ONE, DVec2::splat(4096.0));
    let mut pix = draw::canvas(size.x as u32, size.y as u32)?;
    let shape: Vec<DVec2> = r.shape.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
    draw::contour(
        &mut pix,
        &shape,
        seq.parts(),
        -lo,
        draw::theme::CONTOUR_FILL,
    );
    let q = DVec2::new(r.query[0], r.query.get(1).copied().unwrap_or(0.0)) - lo;
    draw::dot(&mut pix, q, 2.5, draw::theme::QUERY);
    Ok(draw::to_image(&pix))
}

/// Writes the synthesis document of `count` results as they are made by `answer`: staged
/// in `results` for `out` (in place when the run succeeds), or to standard output (where a
/// failure stops it short, and the exit status says so).
fn write_synthesis(
    out: Option<&Path>,
    count: usize,
    answer: impl FnMut(usize) -> Result<format::SynthesisRecord>,
    results: &mut format::Outputs,
) -> Result<()> {
    match out {
        Some(path) => format::save_synthesis(results, path, count, answer),
        None => {
            let mut w = std::io::BufWriter::new(std::io::stdout().lock());
            format::write_synthesis_pretty(&mut w, count, answer)
        }
    }
}
