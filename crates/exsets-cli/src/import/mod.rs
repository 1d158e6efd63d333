//! `exsets import`: frames and their masks (and per-frame parameters, and optionally named
//! keypoints) to an examples file whose contours are the masks' outer boundaries, resampled in
//! correspondence, and whose images are the frames cut out by their masks.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use exsets_core::outline::{self, Mask, Outline, OutlineError, TraceOptions};
use exsets_core::{Example, ExampleSeq};
use glam::DVec2;

use crate::ImportArgs;
use crate::format;

mod inputs;

use crate::image_folder::{ImageFolder, OpenImageFolder, fnv1a};
use inputs::{Keypoints, frame_paths, read_image, read_mask};

/// The most parts (`--masks` folders) a figure may have: each holds two per-pixel sums while
/// the frames are read.
const MAX_PARTS: usize = 64;

/// `exsets import`.
///
/// # Errors
/// An unreadable or undecodable frame or mask, a mask of another size than its frame, frames
/// of different sizes, CSV rows that are not one per frame or not numbers, a keypoint outside
/// its frame, a mask that is empty, split or holed (unless `--skip-bad`), an unwritable output.
pub(crate) fn import(a: &ImportArgs) -> Result<()> {
    let parts = check_flags(a)?;
    let frames = frame_paths(&a.frames)?;
    // Every file this run reads is an input, which `--out` may not replace.
    let masks: Vec<PathBuf> = a
        .masks
        .iter()
        .flat_map(|dir| {
            frames
                .iter()
                .map(|f| dir.join(f.file_name().unwrap_or_default()))
        })
        .collect();
    format::note_inputs(
        frames
            .iter()
            .chain(&masks)
            .map(PathBuf::as_path)
            .chain([a.params.as_path()])
            .chain(a.keypoints.as_deref()),
    );
    format::check_output(&a.out).context("--out")?;
    let params = format::load_params_csv(&a.params).context("--params")?;
    if params.len() != frames.len() {
        bail!(
            "{}: {} parameter rows for {} frames (--params needs one row per frame, in the frames' order{})",
            a.params.display(),
            params.len(),
            frames.len(),
            if a.frames.len() == 1 && a.frames[0].is_dir() {
                ": their file names' order"
            } else {
                ""
            }
        );
    }
    let keypoints = a
        .keypoints
        .as_deref()
        .map(|path| Keypoints::load(path, frames.len()))
        .transpose()?;

    let folder = ImageFolder::next_to(&a.out)?.create()?;
    let traced = trace_frames(a, &frames, keypoints.as_ref(), parts, &folder)?;
    for (path, e) in &traced.skipped {
        say!("warning: skipped {}: {e}", path.display());
    }
    if traced.kept.is_empty() {
        bail!(
            "no frame has a usable mask ({} skipped)",
            traced.skipped.len()
        );
    }
    let shapes = resample(a, &frames, &traced, keypoints.as_ref(), parts)?;
    let kept = &traced.kept;
    let examples: Vec<Example> = kept
        .iter()
        .zip(shapes)
        .map(|(&f, shape)| Example::new(params[f].values.clone(), shape))
        .collect();
    let seq = ExampleSeq::new(examples)
        .and_then(|seq| {
            if parts > 1 {
                seq.with_parts(vec![a.points; parts])
            } else {
                Ok(seq)
            }
        })
        .context("the imported examples")?;
    let dir_name = ImageFolder::next_to(&a.out)?.name(fnv1a(&traced.digest));
    folder.finish(&dir_name, seq.len())?;
    let paths: Vec<String> = (0..seq.len())
        .map(|i| format!("{dir_name}/{}", ImageFolder::file_name(i)))
        .collect();
    let records = format::records_of(&seq, Some(&paths));
    format::save_examples(&a.out, &records, seq.parts())?;
    say!(
        "wrote {} examples ({} points{}) to {}, kept {} of {} frames{}",
        seq.len(),
        a.points,
        if parts > 1 {
            format!(" in each of {parts} parts")
        } else {
            " each".to_owned()
        },
        a.out.display(),
        kept.len(),
        frames.len(),
        if traced.skipped.is_empty() {
            String::new()
        } else {
            format!(" ({} skipped)", traced.skipped.len())
        }
    );
    Ok(())
}

/// Checks the flags before any file is read; returns the figure's part count.
fn check_flags(a: &ImportArgs) -> Result<usize> {
    if !(ExampleSeq::MIN_PART_POINTS..=format::MAX_SHAPE_POINTS).contains(&a.points) {
        bail!(
            "--points must be in {}..={}, got {}",
            ExampleSeq::MIN_PART_POINTS,
            format::MAX_SHAPE_POINTS,
            a.points
        );
    }
    if !(a.min_area.is_finite() && a.min_area >= 0.0) {
        bail!("--min-area must be a number ≥ 0, got {}", a.min_area);
    }
    if !(a.level > 0.0 && a.level < 1.0) {
        bail!(
            "--level must be a number strictly between 0 and 1, got {}",
            a.level
        );
    }
    let parts = a.masks.len().max(1);
    if parts > MAX_PARTS {
        bail!("--masks given {parts} times; a figure of at most {MAX_PARTS} parts is imported");
    }
    // The examples file holds every part's points in one shape, which its reader caps.
    if parts * a.points > format::MAX_SHAPE_POINTS {
        bail!(
            "--points {} in each of {parts} parts (--masks) is {} points per shape, more than \
             the {} an examples file holds: give --points {} or fewer",
            a.points,
            parts * a.points,
            format::MAX_SHAPE_POINTS,
            format::MAX_SHAPE_POINTS / parts
        );
    }
    if parts > 1 && a.start.is_some() {
        bail!("--start places one part's start; with several --masks, give --keypoints");
    }
    if a.keypoints.is_some() && a.start.is_some() {
        bail!("--start and --keypoints both say where contours start: give one");
    }
    Ok(parts)
}

/// The frames' masks traced, their cut-outs written to `folder`, and what the default starts
/// need.
struct Traced {
    /// The frames kept, by index among all frames.
    kept: Vec<usize>,
    /// Per part, the kept frames' outlines.
    outlines: Vec<Vec<Outline>>,
    /// The frames skipped (`--skip-bad`), and why.
    skipped: Vec<(PathBuf, String)>,
    /// The frames' width.
    width: u32,
    /// Per part and pixel: how many masks cover it, and their summed coverage.
    covered: Vec<Vec<u32>>,
    coverage: Vec<Vec<f64>>,
    /// A digest of every cut-out, naming their folder.
    digest: Vec<u8>,
}

/// Reads every frame and its masks, traces each part's outline and writes the frame's cut-out
/// to `folder`.
fn trace_frames(
    a: &ImportArgs,
    frames: &[PathBuf],
    keypoints: Option<&Keypoints>,
    parts: usize,
    folder: &OpenImageFolder,
) -> Result<Traced> {
    let options = TraceOptions {
        level: a.level,
        min_area: a.min_area,
        fill_holes: a.fill_holes,
    };
    let mut digest = Vec::new();
    let mut kept: Vec<usize> = Vec::new();
    let mut outlines: Vec<Vec<Outline>> = vec![Vec::new(); parts];
    let mut skipped: Vec<(PathBuf, String)> = Vec::new();
    let mut size = None;
    // Per part and pixel: how many masks cover it, and their summed coverage; for the default
    // starts.
    let mut covered: Vec<Vec<u32>> = Vec::new();
    let mut coverage: Vec<Vec<f64>> = Vec::new();
    let bar = indicatif::ProgressBar::new(frames.len() as u64);
    for (i, frame_path) in frames.iter().enumerate() {
        let frame = read_image(frame_path)?;
        let (width, height) = (frame.width(), frame.height());
        match size {
            None => {
                size = Some((width, height));
                covered = vec![vec![0; width as usize * height as usize]; parts];
                coverage = vec![vec![0.0; width as usize * height as usize]; parts];
            }
            Some((w, h)) if (w, h) != (width, height) => bail!(
                "{}: the frame is {width}×{height}, the first frame {w}×{h}; all frames must have one size",
                frame_path.display()
            ),
            Some(_) => {}
        }
        if let Some(k) = keypoints {
            k.check_inside(i, frame_path, (width, height))?;
        }
        let masks: Vec<Mask> = if a.masks.is_empty() {
            if !frame.color().has_alpha() {
                bail!(
                    "{}: the frame has no alpha channel to take its mask from; give --masks",
                    frame_path.display()
                );
            }
            vec![Mask::from_image(&frame).with_context(|| frame_path.display().to_string())?]
        } else {
            a.masks
                .iter()
                .map(|dir| read_mask(dir, frame_path, (width, height)))
                .collect::<Result<_>>()?
        };
        let traced: Result<Vec<Outline>, (usize, OutlineError)> = masks
            .iter()
            .enumerate()
            .map(|(k, m)| outline::trace(m, options).map_err(|e| (k, e)))
            .collect();
        let traced = match traced {
            Ok(t) => t,
            Err((k, e)) => {
                // The file at fault: the mask, or the frame whose alpha channel is the mask.
                let at = match a.masks.get(k) {
                    Some(dir) => format!(
                        "{} (the mask of {})",
                        dir.join(frame_path.file_name().unwrap_or_default())
                            .display(),
                        frame_path.display()
                    ),
                    None => format!("{} (its alpha channel)", frame_path.display()),
                };
                if a.skip_bad {
                    skipped.push((frame_path.clone(), format!("{at}: {e}")));
                    bar.inc(1);
                    continue;
                }
                bail!(
                    "{at}: {e} (--skip-bad skips such frames{})",
                    match e {
                        OutlineError::Holes { .. } =>
                            "; --fill-holes traces the outer boundary, --min-area ignores specks",
                        OutlineError::Components { .. } => "; --min-area ignores specks",
                        _ => "",
                    }
                );
            }
        };
        for (k, mask) in masks.iter().enumerate() {
            for (px, &c) in mask.coverage().iter().enumerate() {
                covered[k][px] += u32::from(c >= a.level);
                coverage[k][px] += c;
            }
        }
        // The figure is what any part covers; with --uncut, the frame as it is.
        let mut cut_out = frame.to_rgba8();
        if !a.uncut {
            for (px, p) in cut_out.pixels_mut().enumerate() {
                let c = masks.iter().map(|m| m.coverage()[px]).fold(0.0, f64::max);
                p[3] = (f64::from(p[3]) * c).round() as u8;
            }
        }
        digest.extend_from_slice(&fnv1a(cut_out.as_raw()).to_le_bytes());
        folder.save(kept.len(), &cut_out)?;
        kept.push(i);
        for (all, outline) in outlines.iter_mut().zip(traced) {
            all.push(outline);
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(Traced {
        kept,
        outlines,
        skipped,
        width: size.map_or(1, |(w, _)| w),
        covered,
        coverage,
        digest,
    })
}

/// Each kept frame's contour: every part's outline resampled in correspondence, concatenated
/// in draw order.
fn resample(
    a: &ImportArgs,
    frames: &[PathBuf],
    traced: &Traced,
    keypoints: Option<&Keypoints>,
    parts: usize,
) -> Result<Vec<Vec<DVec2>>> {
    let kept = &traced.kept;
    // Each keypoint anchors the part whose outline is nearest it in the first frame kept; a
    // part without one starts nearest its own fixed part (or at --start).
    let owner: Vec<usize> = keypoints.map_or_else(Vec::new, |k| {
        k.points[kept[0]]
            .1
            .iter()
            .map(|&p| {
                let distance = |part: usize| {
                    let o = &traced.outlines[part][0];
                    o.at(o.locate(p)).distance(p)
                };
                (0..parts)
                    .min_by(|&x, &y| distance(x).total_cmp(&distance(y)))
                    .unwrap_or(0)
            })
            .collect()
    });
    let mut shapes: Vec<Vec<DVec2>> = vec![Vec::with_capacity(parts * a.points); kept.len()];
    for part in 0..parts {
        let mine: Vec<usize> = (0..owner.len()).filter(|&j| owner[j] == part).collect();
        let anchors: Vec<Vec<DVec2>> = match (keypoints, a.start) {
            (Some(k), _) if !mine.is_empty() => kept
                .iter()
                .map(|&f| mine.iter().map(|&j| k.points[f].1[j]).collect())
                .collect(),
            (_, Some(start)) => vec![vec![start]; kept.len()],
            _ => {
                let start = fixed_part_centre(
                    &traced.covered[part],
                    &traced.coverage[part],
                    kept.len(),
                    traced.width,
                );
                vec![vec![start]; kept.len()]
            }
        };
        let resampled = outline::correspond(&traced.outlines[part], &anchors, a.points);
        let resampled = resampled.map_err(|e| {
            // Name frames by file, not by their index among the kept ones.
            let frame = |f: usize| frames[kept[f]].display().to_string();
            match &e {
                OutlineError::AnchorOrder { frame: f, .. }
                | OutlineError::AnchorsCoincide { frame: f, .. } => {
                    anyhow::anyhow!("{}: {e} (frame {f} of those kept)", frame(*f))
                }
                _ => anyhow::anyhow!("{e}"),
            }
        })?;
        for (shape, part_shape) in shapes.iter_mut().zip(resampled) {
            shape.extend(part_shape);
        }
    }
    Ok(shapes)
}

/// The centre of the pixels every mask covers (the figure's fixed part, where it is attached),
/// or, where no pixel is in every mask, the centre of the masks' mean coverage.
fn fixed_part_centre(covered: &[u32], coverage: &[f64], frames: usize, width: u32) -> DVec2 {
    let centre = |weight: &dyn Fn(usize) -> f64| {
        let mut sum = DVec2::ZERO;
        let mut total = 0.0;
        for k in 0..covered.len() {
            let w = weight(k);
            if w > 0.0 {
                let (x, y) = (k % width as usize, k / width as usize);
                sum += w * DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                total += w;
            }
        }
        (total > 0.0).then(|| sum / total)
    };
    centre(&|k| f64::from(u8::from(covered[k] as usize == frames)))
        .or_else(|| centre(&|k| coverage[k]))
        .unwrap_or(DVec2::ZERO)
}
