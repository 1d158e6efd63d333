//! The `gen`, `fit`, `synth` and `inspect` subcommands.

use std::cell::RefCell;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, anyhow, bail};
use armsim::{GridSpec, ImageMode, LissajousSpec, Scene, Trajectory, WalkSpec};
use clap::ValueEnum as _;
use exsets_core::{
    ExampleSeq, ImageModel, ImageOptions, ImageSynthesis, LearnParams, LearnedSets, SetModel,
    Synthesis, Synthesizer, ValidityMode, learn_trajectory, learn_unordered,
    rbf::{Kernel, RbfParams, Tail},
    sets::{Centres, Seeds},
};
use glam::DVec2;
use image::RgbaImage;
use serde::Serialize;

use crate::format;
use crate::{
    Background, CentresArg, FitArgs, GenArgs, InspectArgs, KernelArg, OrderArg, SynthArgs, TailArg,
    TrajectoryKind, ValidityArg, draw,
};

/// The trajectory `kind` of `samples` points through `scene`.
///
/// # Errors
/// Invalid sizes (armsim's checks).
pub(crate) fn trajectory(
    scene: &Scene,
    kind: TrajectoryKind,
    samples: usize,
    seed: u64,
    images: ImageMode,
) -> Result<Trajectory> {
    let t = match kind {
        TrajectoryKind::Walk => scene.random_walk(&WalkSpec {
            samples,
            seed,
            images,
            ..WalkSpec::default()
        })?,
        TrajectoryKind::Lissajous => scene.lissajous(&LissajousSpec {
            samples,
            images,
            ..LissajousSpec::default()
        })?,
        TrajectoryKind::Grid => {
            let side = (samples as f64).sqrt().ceil().max(1.0) as usize;
            scene.grid(&GridSpec {
                columns: side,
                rows: side,
                images,
                ..GridSpec::default()
            })?
        }
    };
    Ok(t)
}

/// `exsets gen`.
///
/// # Errors
/// Bad sizes, an unwritable output.
pub(crate) fn gen_examples(a: &GenArgs) -> Result<()> {
    if a.samples == 0 || a.samples > format::MAX_EXAMPLES {
        bail!("--samples must be in 1..={}", format::MAX_EXAMPLES);
    }
    format::check_output(&a.out).context("--out")?;
    let scene = a.preset.preset().scene();
    let mode = if a.images {
        ImageMode::Render
    } else {
        ImageMode::None
    };
    let t = trajectory(&scene, a.trajectory, a.samples, a.seed, mode)?;
    let paths = if a.images {
        Some(write_images(a, &t.seq)?)
    } else {
        None
    };
    let records = format::records_of(&t.seq, paths.as_deref());
    format::save_examples(&a.out, &records, t.seq.parts())?;
    eprintln!(
        "wrote {} examples to {} ({} visited, {} out of reach, {} blocked)",
        t.seq.len(),
        a.out.display(),
        t.visited,
        t.out_of_reach,
        t.blocked
    );
    Ok(())
}

/// Writes each example's image as `<stem>_images-<run>/NNNNNN.png` next to `a.out`, and returns
/// the paths relative to `a.out`'s directory.
///
/// `<run>` is a digest of what the images depend on (the program version, preset, trajectory,
/// sample count and seed), so runs of different settings never share a folder and the
/// examples file, written after it, names exactly its own images. The images go to a
/// temporary folder first, renamed to its name when complete: a folder of that name is always
/// complete, and a run that finds it already there (the same settings, so the same images)
/// keeps it. Older folders are left alone.
fn write_images(a: &GenArgs, seq: &ExampleSeq) -> Result<Vec<String>> {
    let stem = a.out.file_stem().map_or_else(
        || "examples".to_owned(),
        |s| s.to_string_lossy().into_owned(),
    );
    let settings = format!(
        "{} {:?} {:?} {} {}",
        env!("CARGO_PKG_VERSION"),
        a.preset,
        a.trajectory,
        a.samples,
        a.seed
    );
    let dir_name = format!("{stem}_images-{:016x}", fnv1a(settings.as_bytes()));
    let parent = format::directory_of(&a.out);
    let dir = parent.join(&dir_name);
    let paths: Vec<String> = (0..seq.len())
        .map(|i| format!("{dir_name}/{i:06}.png"))
        .collect();
    if dir.is_dir() {
        return Ok(paths);
    }
    let temp = tempfile::Builder::new()
        .prefix(&format!(".{dir_name}."))
        .tempdir_in(parent)
        .with_context(|| format!("{}: cannot create a folder", parent.display()))?;
    let _unfinished = format::unfinished(temp.path().to_path_buf());
    let bar = indicatif::ProgressBar::new(seq.len() as u64);
    for (i, ex) in seq.examples().iter().enumerate() {
        let Some(image) = &ex.image else {
            bail!("example {i} has no rendered image");
        };
        format::save_png(&temp.path().join(format!("{i:06}.png")), image)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let written = temp.keep();
    if let Err(e) = std::fs::rename(&written, &dir) {
        // Another run of the same settings got there first: its folder is complete.
        let _ = std::fs::remove_dir_all(&written);
        if !dir.is_dir() {
            return Err(e).with_context(|| format!("{}: cannot create", dir.display()));
        }
    }
    Ok(paths)
}

/// 64-bit FNV-1a: a digest that stays the same across Rust releases (unlike std's hasher).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Learning parameters from `fit`'s flags.
///
/// # Errors
/// A non-positive ε or seed spacing, a non-positive max edge.
pub(crate) fn learn_params(a: &FitArgs, seq: &ExampleSeq) -> Result<LearnParams> {
    if !(a.epsilon.is_finite() && a.epsilon > 0.0) {
        bail!("--epsilon must be a positive number, got {}", a.epsilon);
    }
    let seeds = match a.seeds {
        Some(0) => bail!("--seeds must be at least 1"),
        Some(k) => Seeds::Count(k),
        None if a.seed_every == 0 => bail!("--seed-every must be at least 1"),
        None => Seeds::Every(a.seed_every),
    };
    let kernel = match a.kernel {
        KernelArg::Linear => Kernel::Linear,
        KernelArg::ThinPlate => Kernel::ThinPlate,
        KernelArg::Cubic => Kernel::Cubic,
    };
    let tail = match a.tail {
        TailArg::None => Tail::None,
        TailArg::Constant => Tail::Constant,
        TailArg::Affine => Tail::Affine,
    };
    if a.max_edge.is_some() && a.validity != ValidityArg::Support {
        bail!(
            "--max-edge applies to --validity support only; the validity is {}",
            a.validity
                .to_possible_value()
                .map_or_else(|| format!("{:?}", a.validity), |v| v.get_name().to_owned())
        );
    }
    let validity = match a.validity {
        ValidityArg::Validated => ValidityMode::Validated,
        ValidityArg::ValidatedCore => ValidityMode::ValidatedCore,
        ValidityArg::ConvexHull => ValidityMode::ConvexHull,
        ValidityArg::Support => {
            let max_edge = a.max_edge.unwrap_or_else(|| 4.0 * seq.median_step());
            if !(max_edge.is_finite() && max_edge > 0.0) {
                bail!("--max-edge must be a positive number, got {max_edge}");
            }
            ValidityMode::Support { max_edge }
        }
    };
    let centres = match a.centres {
        CentresArg::Hull => Centres::HullMembers,
        CentresArg::All => Centres::AllMembers,
    };
    Ok(LearnParams::new(a.epsilon)
        .with_seeds(seeds)
        .with_rbf(RbfParams::new(kernel).with_tail(tail))
        .with_validity(validity)
        .with_centres(centres))
}

/// `exsets fit`.
///
/// # Errors
/// A bad examples file, bad parameters, learning that finds no set, an unwritable output.
pub(crate) fn fit(a: &FitArgs) -> Result<()> {
    format::check_output(&a.out).context("--out")?;
    let file = format::load_examples_with(&a.examples, a.limits.limits())?;
    let params = learn_params(a, &file.seq)?;
    let spinner = indicatif::ProgressBar::new_spinner().with_message("learning example sets");
    spinner.enable_steady_tick(std::time::Duration::from_millis(120));
    let started = std::time::Instant::now();
    let learned = match a.order {
        OrderArg::Trajectory => learn_trajectory(&file.seq, params),
        OrderArg::Unordered => learn_unordered(&file.seq, params),
    }
    .with_context(|| format!("{}: learning failed", a.examples.display()))?;
    spinner.finish_and_clear();
    if learned.sets().is_empty() {
        let d = learned.diagnostics();
        bail!(
            "{}: no example set could be formed ({} seeds, {} without a set); try a larger --epsilon",
            a.examples.display(),
            d.seeds,
            d.seeds_without_set
        );
    }
    // Check the model can be built before saving it.
    SetModel::new(&file.seq, &learned).context("building the set model")?;
    format::save_model(&a.out, &file.records, file.seq.parts(), &learned)?;
    eprintln!(
        "learned {} sets from {} examples in {:.2} s; wrote {}",
        learned.sets().len(),
        file.seq.len(),
        started.elapsed().as_secs_f64(),
        a.out.display()
    );
    Ok(())
}

/// One answered query in `synth`'s output.
#[derive(Debug, Serialize)]
struct SynthRecord {
    query: Vec<f64>,
    shape: Vec<[f64; 2]>,
    set: Option<usize>,
    param_used: Vec<f64>,
    clamped: bool,
    clamp_distance: f64,
    /// With `--images`: the examples whose textures were blended, and their weights.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    textures: Vec<TextureWeight>,
}

/// One texture of a synthesized image: its example and its cardinal weight.
#[derive(Debug, Serialize)]
struct TextureWeight {
    example: usize,
    weight: f64,
}

#[derive(Serialize)]
struct SynthOut<'a> {
    format: &'a str,
    version: u64,
    results: Answers<'a>,
}

/// Makes the record of query `i`.
type Answer<'a> = dyn FnMut(usize) -> Result<SynthRecord> + 'a;

/// The results, each made when it is written: `answer(i)` for every query `i`. The first
/// error stops the writing and is kept in `failure`.
struct Answers<'a> {
    count: usize,
    answer: RefCell<&'a mut Answer<'a>>,
    failure: &'a RefCell<Option<anyhow::Error>>,
}

impl Serialize for Answers<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{Error as _, SerializeSeq as _};
        let mut seq = s.serialize_seq(Some(self.count))?;
        let mut answer = self.answer.borrow_mut();
        for i in 0..self.count {
            match answer(i) {
                Ok(record) => seq.serialize_element(&record)?,
                Err(e) => {
                    let message = format!("{e:#}");
                    *self.failure.borrow_mut() = Some(e);
                    return Err(S::Error::custom(message));
                }
            }
        }
        seq.end()
    }
}

/// Parses `--at` values.
fn parse_at(values: &[String], dim: usize) -> Result<Vec<Vec<f64>>> {
    let mut out = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        let q: Vec<f64> = v
            .split(',')
            .map(|f| f.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("--at {v:?} (query {i}): not comma-separated numbers"))?;
        format::check_query(&q, dim).map_err(|kind| {
            // A component's index follows the query's directly: `query 0[1] is not finite`.
            let sep = match kind {
                format::FormatErrorKind::NonFinite { .. } => "",
                _ => " ",
            };
            anyhow!("--at: query {i}{sep}{kind}")
        })?;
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

/// `exsets synth`.
///
/// # Errors
/// A bad model or query, an unwritable output.
pub(crate) fn synth(a: &SynthArgs) -> Result<()> {
    if let Some(path) = &a.out {
        format::check_output(path).context("--out")?;
    }
    let format::ModelFile {
        seq,
        learned,
        model,
    } = format::load_model_with(&a.model, a.limits.limits())?;
    // One set model, shared with the image model when there is one.
    let model = Arc::new(model);
    // With `--images`: the image model and the folder its images go to.
    let images = match &a.images {
        Some(_) if seq.image_size().is_none() => bail!(
            "{}: --images needs a model whose examples have images (fit an examples file \
             written with `exsets gen --images`, or one whose examples name their images)",
            a.model.display()
        ),
        Some(dir) => Some((
            ImageModel::from_set_model(Arc::clone(&model), &seq, &learned, ImageOptions::new())
                .with_context(|| format!("{}: building the image model", a.model.display()))?,
            dir,
        )),
        None => None,
    };
    let dim = seq.param_dim();
    let mut queries = parse_at(&a.at, dim)?;
    if let Some(path) = &a.queries {
        let is_csv = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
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
    let mut image_out = ImageSynthesis::new();
    // The PNGs this run writes, removed again if a later step fails: a failed `synth` leaves
    // no outputs of its own behind. Images are written as they are made (one in memory).
    let mut pngs = Outputs::default();
    let contours = a.png.as_ref().map(|dir| (dir, shape_bounds(&seq)));
    let written = (|| -> Result<()> {
        for dir in [images.as_ref().map(|(_, dir)| *dir), a.png.as_ref()]
            .into_iter()
            .flatten()
        {
            pngs.create_dir(dir)?;
        }
        // One query's record, and its pictures: run as the results are written.
        let mut answer = |i: usize| -> Result<SynthRecord> {
            let q = &queries[i];
            let (synthesis, textures) = match &images {
                Some((im, dir)) => {
                    im.synthesize_into(q, &mut image_out)
                        .with_context(|| format!("query {i}"))?;
                    let textured = im.textured_examples();
                    let textures = image_out
                        .texture_indices()
                        .iter()
                        .zip(image_out.weights())
                        .map(|(&t, &weight)| TextureWeight {
                            example: textured[t],
                            weight,
                        })
                        .collect();
                    if let Some(frame) = image_out.image() {
                        let path = dir.join(format!("image_{i:04}.png"));
                        let image = over_background(frame, a.background);
                        pngs.add(format::save_png_unfinished(&path, &image)?, path);
                    }
                    (image_out.synthesis(), textures)
                }
                None => {
                    model
                        .synthesize_into(q, &mut out)
                        .with_context(|| format!("query {i}"))?;
                    (&out, Vec::new())
                }
            };
            let record = SynthRecord {
                query: q.clone(),
                shape: synthesis.shape.iter().map(|p| [p.x, p.y]).collect(),
                set: synthesis.set,
                param_used: synthesis.param_used.clone(),
                clamped: synthesis.clamped,
                clamp_distance: synthesis.clamp_distance,
                textures,
            };
            if let Some((dir, bounds)) = contours {
                let path = dir.join(format!("query_{i:04}.png"));
                let picture = contour_png(&seq, &record, bounds)?;
                pngs.add(format::save_png_unfinished(&path, &picture)?, path);
            }
            Ok(record)
        };
        let failure = RefCell::new(None);
        let doc = SynthOut {
            format: "exsets-synthesis",
            version: format::VERSION,
            results: Answers {
                count: queries.len(),
                answer: RefCell::new(&mut answer),
                failure: &failure,
            },
        };
        let written = write_synthesis(a, &doc);
        // A query that failed stopped the writing: its error is the one to report.
        match failure.into_inner() {
            Some(e) => Err(e),
            None => written,
        }
    })();
    if written.is_err() {
        pngs.remove();
    }
    written
}

/// The files a command wrote, unfinished (removed by an interrupt, see
/// [`format::exit_removing_unfinished`]) until it drops them, and removed by [`Self::remove`] when a
/// later step fails: a failed command leaves no outputs of its own behind.
#[derive(Debug, Default)]
struct Outputs {
    paths: Vec<PathBuf>,
    guards: Vec<format::Unfinished>,
    /// Folders this command created, removed too if they are empty then.
    dirs: Vec<PathBuf>,
}

impl Outputs {
    /// Creates `dir` (and its parents) unless it exists, noting it for [`Self::remove`].
    fn create_dir(&mut self, dir: &Path) -> Result<()> {
        if !dir.is_dir() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("{}: cannot create", dir.display()))?;
            self.dirs.push(dir.to_path_buf());
        }
        Ok(())
    }

    fn add(&mut self, guard: format::Unfinished, path: PathBuf) {
        self.guards.push(guard);
        self.paths.push(path);
    }

    fn remove(&self) {
        for p in &self.paths {
            let _ = std::fs::remove_file(p);
        }
        for d in self.dirs.iter().rev() {
            // Only an empty folder goes: another process may have put files there.
            let _ = std::fs::remove_dir(d);
        }
    }
}

/// A synthesized image (premultiplied) as straight RGBA over `background`.
fn over_background(frame: &exsets_core::warp::PremulImage, background: Background) -> RgbaImage {
    match background {
        Background::Transparent => frame.to_rgba(),
        Background::Colour([r, g, b]) => {
            let (w, h) = frame.dimensions();
            let canvas = RgbaImage::from_pixel(w, h, image::Rgba([r, g, b, 255]));
            armsim::composite(&canvas, frame).unwrap_or(canvas)
        }
    }
}

/// The contour picture of one result (`--png`): its contour over the examples' `bounds`, and
/// the query.
fn contour_png(seq: &ExampleSeq, r: &SynthRecord, (lo, hi): (DVec2, DVec2)) -> Result<RgbaImage> {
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

/// Writes the synthesis document to `a.out` as the results are made (atomically: a failure
/// leaves no file), or to standard output once they all are (so a failure prints none).
fn write_synthesis(a: &SynthArgs, doc: &SynthOut) -> Result<()> {
    match &a.out {
        Some(path) => format::save_value(path, doc)?,
        None => {
            let mut text = serde_json::to_vec_pretty(doc)?;
            text.push(b'\n');
            std::io::stdout().lock().write_all(&text)?;
        }
    }
    Ok(())
}

/// Mean and largest adjacency degree.
#[must_use]
pub(crate) fn adjacency_degree(learned: &LearnedSets) -> (f64, usize) {
    let n = learned.sets().len().max(1);
    let degrees: Vec<usize> = (0..learned.sets().len())
        .map(|i| learned.adjacent(i).len())
        .collect();
    let mean = degrees.iter().sum::<usize>() as f64 / n as f64;
    (mean, degrees.iter().copied().max().unwrap_or(0))
}

#[derive(Debug, Serialize)]
struct InspectOut {
    report: exsets_core::sets::LearnReport,
    params: LearnParams,
    adjacency_mean_degree: f64,
    adjacency_max_degree: usize,
    diagnostics: exsets_core::sets::LearnDiagnostics,
}

/// Largest `--area-samples`: a 4,096² grid of containment tests.
const MAX_AREA_SAMPLES: usize = 4096;

/// `exsets inspect`.
///
/// # Errors
/// A bad model file.
pub(crate) fn inspect(a: &InspectArgs) -> Result<()> {
    if a.area_samples > MAX_AREA_SAMPLES {
        bail!(
            "--area-samples must be at most {MAX_AREA_SAMPLES} (the estimate's grid grows with its square), got {}",
            a.area_samples
        );
    }
    let model = format::load_model_with(&a.model, a.limits.limits())?;
    let report = model.learned.report(&model.seq, a.area_samples);
    let (mean_deg, max_deg) = adjacency_degree(&model.learned);
    let mut stdout = std::io::stdout().lock();
    if a.json {
        let doc = InspectOut {
            report,
            params: model.learned.params().clone(),
            adjacency_mean_degree: mean_deg,
            adjacency_max_degree: max_deg,
            diagnostics: model.learned.diagnostics().clone(),
        };
        serde_json::to_writer_pretty(&mut stdout, &doc)?;
        writeln!(stdout)?;
        return Ok(());
    }
    let p = model.learned.params();
    writeln!(stdout, "model: {}", a.model.display())?;
    writeln!(
        stdout,
        "params: epsilon {}, seeds {:?}, kernel {}, tail {:?}, validity {:?}, centres {:?}",
        p.epsilon,
        p.seeds,
        p.rbf.kernel().name(),
        p.rbf.tail(),
        p.validity,
        p.centres
    )?;
    writeln!(stdout, "sets: {}", report.sets.len())?;
    writeln!(
        stdout,
        "examples: {} (covered {}, used {}), compression {:.3}",
        report.examples, report.covered_examples, report.used_examples, report.compression
    )?;
    let d = model.learned.diagnostics();
    writeln!(
        stdout,
        "learning: {} seeds ({} without a set), {} subsets removed, {} repeated examples merged",
        d.seeds, d.seeds_without_set, d.subsets_removed, d.duplicates_merged
    )?;
    match report.area_fraction {
        Some(f) => writeln!(stdout, "area fraction of the examples' hull: {f:.3}")?,
        None => writeln!(stdout, "area fraction: not computed")?,
    }
    writeln!(
        stdout,
        "adjacency degree: mean {mean_deg:.2}, max {max_deg}"
    )?;
    writeln!(
        stdout,
        "{:>5} {:>8} {:>6} {:>10}",
        "set", "members", "hull", "E_I (px)"
    )?;
    for (i, s) in report.sets.iter().enumerate() {
        writeln!(
            stdout,
            "{i:>5} {:>8} {:>6} {:>10.4}",
            s.members, s.hull_members, s.interior_error
        )?;
    }
    Ok(())
}
