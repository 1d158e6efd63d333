//! The `gen`, `fit` and `inspect` subcommands (`synth` is in `synth.rs`).

use std::io::Write;

use anyhow::{Context, Result, bail};
use armsim::{GridSpec, ImageMode, LissajousSpec, Scene, Trajectory, WalkSpec};
use clap::ValueEnum as _;
use exsets_core::{
    ExampleSeq, LearnParams, LearnedSets, RegionRule, SetModel, learn_trajectory, learn_unordered,
    rbf::{Kernel, RbfParams, Tail},
    sets::{Centres, Seeds},
};

use crate::format;
use crate::image_folder::{ImageFolder, fnv1a};
use crate::{
    CentresArg, FitArgs, GenArgs, InspectArgs, KernelArg, OrderArg, TailArg, TrajectoryKind,
    ValidityArg,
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
    if let Some(dir) = &a.frames
        && std::fs::symlink_metadata(dir).is_ok()
    {
        bail!(
            "--frames {}: already exists; give a new folder",
            dir.display()
        );
    }
    let mode = if a.images || a.frames.is_some() {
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
    if let Some(dir) = &a.frames {
        write_frames(dir, &scene, &t)?;
    }
    let records = format::records_of(&t.seq, paths.as_deref());
    format::save_examples(&a.out, &records, t.seq.parts())?;
    say!(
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
    let settings = format!(
        "{} {:?} {:?} {} {}",
        env!("CARGO_PKG_VERSION"),
        a.preset,
        a.trajectory,
        a.samples,
        a.seed
    );
    let folder = ImageFolder::next_to(&a.out)?;
    let dir_name = folder.name(fnv1a(settings.as_bytes()));
    let paths: Vec<String> = (0..seq.len())
        .map(|i| format!("{dir_name}/{}", ImageFolder::file_name(i)))
        .collect();
    let existing = folder.parent.join(&dir_name);
    if std::fs::symlink_metadata(&existing).is_ok() {
        ImageFolder::check_complete(&existing, seq.len())?;
        return Ok(paths);
    }
    let folder = folder.create()?;
    let bar = indicatif::ProgressBar::new(seq.len() as u64);
    for (i, ex) in seq.examples().iter().enumerate() {
        let Some(image) = &ex.image else {
            bail!("example {i} has no rendered image");
        };
        folder.save(i, image)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    folder.finish(&dir_name, seq.len())?;
    Ok(paths)
}

/// Writes `t` as frames, masks, parameters and keypoints into the new folder `dir` (built as a
/// temporary folder beside it and renamed when complete).
fn write_frames(dir: &std::path::Path, scene: &Scene, t: &Trajectory) -> Result<()> {
    let parent = format::directory_of(dir);
    let temp = format::temp_dir_in(parent, "frames")
        .with_context(|| format!("--frames: {}: cannot create a folder", parent.display()))?;
    let _unfinished = format::unfinished(temp.path().to_path_buf());
    for sub in ["frames", "masks", "masks-upper", "masks-fore"] {
        std::fs::create_dir(temp.path().join(sub))
            .with_context(|| format!("{}: cannot create", temp.path().join(sub).display()))?;
    }
    let mut params = String::from("x,y\n");
    let mut keypoints = String::from("shoulder_x,shoulder_y,hand_x,hand_y\n");
    let arm = scene.arm();
    let bar = indicatif::ProgressBar::new(t.seq.len() as u64);
    for (i, (ex, pose)) in t.seq.examples().iter().zip(&t.poses).enumerate() {
        let name = ImageFolder::file_name(i);
        let Some(frame) = &ex.image else {
            bail!("example {i} has no rendered image");
        };
        format::save_png(&temp.path().join("frames").join(&name), frame)?;
        // The whole silhouette, then each link's (amodal: whole where the other covers it).
        let [upper, fore] = scene.render_link_cut_outs(pose);
        for (sub, cut) in [
            ("masks", scene.render_cut_out(pose)),
            ("masks-upper", upper),
            ("masks-fore", fore),
        ] {
            let mask = image::GrayImage::from_fn(cut.width(), cut.height(), |x, y| {
                image::Luma([cut.get_pixel(x, y)[3]])
            });
            let path = temp.path().join(sub).join(&name);
            format::save_grey_png(&path, &mask)?;
        }
        params.push_str(&format!("{},{}\n", ex.param[0], ex.param[1]));
        // Landmarks on the silhouette, which keep their order along it in either elbow
        // configuration: the back of the shoulder's cap and the tip of the hand's.
        let j = arm.forward(pose);
        let back =
            j.shoulder - (j.elbow - j.shoulder).normalize_or_zero() * arm.upper_width() / 2.0;
        let tip = j.hand + (j.hand - j.elbow).normalize_or_zero() * arm.fore_width() / 2.0;
        keypoints.push_str(&format!("{},{},{},{}\n", back.x, back.y, tip.x, tip.y));
        bar.inc(1);
    }
    bar.finish_and_clear();
    for (name, text) in [("params.csv", &params), ("keypoints.csv", &keypoints)] {
        format::write_atomic(&temp.path().join(name), |w| w.write_all(text.as_bytes()))?;
    }
    let written = temp.keep();
    std::fs::rename(&written, dir).map_err(|e| {
        let _ = std::fs::remove_dir_all(&written);
        anyhow::Error::new(e).context(format!("--frames {}: cannot create", dir.display()))
    })?;
    Ok(())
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
        ValidityArg::Validated => RegionRule::Validated,
        ValidityArg::ValidatedCore => RegionRule::ValidatedCore,
        ValidityArg::ConvexHull => RegionRule::ConvexHull,
        ValidityArg::Support => {
            let max_edge = a.max_edge.unwrap_or_else(|| 4.0 * seq.median_step());
            if !(max_edge.is_finite() && max_edge > 0.0) {
                bail!("--max-edge must be a positive number, got {max_edge}");
            }
            RegionRule::Support { max_edge }
        }
    };
    let centres = match a.centres {
        CentresArg::Hull => Centres::HullMembers,
        CentresArg::All if validity.is_validated() => bail!(
            "--centres all needs --validity convex-hull or support: a validated set \
             interpolates from all its members and the examples its region admitted"
        ),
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
    format::note_inputs([a.examples.as_path()]);
    format::check_output(&a.out).context("--out")?;
    // Learning needs the shapes only: the images are checked (and their budget), not decoded.
    let mut file = format::Load::new()
        .limits(a.limits.limits())
        .defer_images()
        .examples(&a.examples)?;
    // The model names the examples' images relative to itself.
    format::relocate_images(&mut file.records, &a.examples, &a.out).context("--out")?;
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
    say!(
        "learned {} sets from {} examples in {:.2} s; wrote {}",
        learned.sets().len(),
        file.seq.len(),
        started.elapsed().as_secs_f64(),
        a.out.display()
    );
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
    // The report needs no image: they are checked (and their budget), not decoded.
    let model = format::Load::new()
        .limits(a.limits.limits())
        .defer_images()
        .model(&a.model)?;
    let report = model.learned.report(&model.seq, a.area_samples);
    let (mean_deg, max_deg) = adjacency_degree(&model.learned);
    // The bounds come from the sets' networks, fitted as `synth` fits them.
    let sets = SetModel::new(&model.seq, &model.learned)
        .with_context(|| format!("{}: the sets do not fit the examples", a.model.display()))?;
    let epsilon = model.learned.params().epsilon;
    let bounds: Vec<format::BoundSummary> = (0..sets.set_count())
        .map(|i| format::BoundSummary::of(sets.bound(i), epsilon))
        .collect();
    let mut stdout = std::io::stdout().lock();
    if a.json {
        let doc = format::InspectReport {
            report,
            params: model.learned.params().clone(),
            adjacency_mean_degree: mean_deg,
            adjacency_max_degree: max_deg,
            diagnostics: model.learned.diagnostics().clone(),
            bounds,
        };
        format::write_inspect_json(&mut stdout, &doc)?;
        return Ok(());
    }
    let p = model.learned.params();
    writeln!(stdout, "model: {}", a.model.display())?;
    writeln!(
        stdout,
        "params: epsilon {} (the contour's units), seeds {:?}, kernel {}, tail {:?}, validity {:?}, centres {}",
        p.epsilon,
        p.seeds,
        p.rbf.kernel().name(),
        p.rbf.tail(),
        p.validity,
        // Validated sets interpolate from every member and admitted example (`centres` is
        // HullMembers there, or AllMembers in a model learned before that was refused).
        if p.validity.is_validated() {
            "every member and admitted example (validated regions)".to_owned()
        } else {
            format!("{:?}", p.centres)
        }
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
    let cautious = bounds.iter().filter(|b| b.estimate == "cautious").count();
    writeln!(
        stdout,
        "error bound: floor + rate · d^{} at a distance d from the nearest example a set \
         interpolates from, estimated by leaving each out, + slope · h at a distance h off \
         the hull of the examples around it; {cautious} of {} sets cautious \
         (too few examples to leave one out: the steepest change between two of them)",
        exsets_core::sets::bound_power(p.rbf.kernel()),
        bounds.len()
    )?;
    writeln!(
        stdout,
        "{:>5} {:>8} {:>6} {:>10} {:>11} {:>10} {:>10} {:>9}",
        "set", "members", "hull", "E_I", "bound rate", "slope", "ε reach", "estimate"
    )?;
    for ((i, s), b) in report.sets.iter().enumerate().zip(&bounds) {
        writeln!(
            stdout,
            "{i:>5} {:>8} {:>6} {:>10.4} {:>11} {:>10.3e} {:>10} {:>9}",
            s.members,
            s.hull_members,
            s.interior_error,
            b.rate
                .map_or_else(|| "–".to_owned(), |r| format!("{r:.3e}")),
            b.slope,
            b.reach_of_epsilon
                .map_or_else(|| "never".to_owned(), |r| format!("{r:.3}")),
            b.estimate
        )?;
    }
    Ok(())
}
