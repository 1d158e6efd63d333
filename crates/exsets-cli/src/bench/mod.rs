//! `exsets bench`: every method on every benchmark scene, scored with armsim's validity and
//! the reach metric (answered: valid, hand where asked), the reach/validity frontier over ε, a
//! scaling table for set learning, figures, and exports for the Python comparison.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use armsim::Scene;
use clap::Args;
use exsets_core::{
    ExampleSeq, LearnParams, RegionRule, SetModel, Synthesizer,
    baseline::{GlobalRbf, LocalRbf},
    learn_trajectory,
    rbf::{Kernel, RbfParams, Tail},
};
use glam::DVec2;

mod figures;
mod grid;
mod images;
mod markdown;
mod mocap;
mod rail;
mod report;
mod scaling;
mod scenes;
mod score;

use grid::{boundary_queries, query_grid};
use report::{Report, SceneReport, machine};
use scaling::scaling;
use scenes::{Case, World};
use score::{Judge, MethodScore, Queries, evaluate, score_shapes};

use crate::format;

#[derive(Debug, Args)]
pub(crate) struct BenchArgs {
    /// Small sizes (600-example walks, 20×20 query grid, ε = 1 only, images of the first scene
    /// only, scaling up to 2,000) for CI.
    #[arg(long)]
    pub(crate) quick: bool,
    /// Output directory.
    #[arg(long, default_value = "bench-out")]
    pub(crate) out: PathBuf,
    /// Contours synthesized elsewhere (scripts/bench_scipy_sets.py) for the exported queries of
    /// the first scene, scored into the same table.
    #[arg(long, value_name = "FILE")]
    pub(crate) score_external: Option<PathBuf>,
    /// Only the scenes with these names (repeatable; all when absent), and no scaling table.
    /// `--score-external` needs the first scene, paper_walk.
    #[arg(long = "scene", value_name = "NAME")]
    pub(crate) scenes: Vec<String>,
}

/// The name of the default method among [`set_methods`].
const DEFAULT_METHOD: &str = "sets, validated";

/// The set methods: name and region rule, given the support region's max edge.
fn set_methods(max_edge: f64) -> [(&'static str, RegionRule); 4] {
    [
        ("sets, convex hull (paper)", RegionRule::ConvexHull),
        ("sets, support", RegionRule::Support { max_edge }),
        ("sets, validated, no margin", RegionRule::ValidatedCore),
        (DEFAULT_METHOD, RegionRule::Validated),
    ]
}

/// What answers a method's queries.
enum Answerer {
    /// An RBF baseline.
    Baseline(Box<dyn Synthesizer>),
    /// Example sets, whose regions the panels draw.
    Sets(Box<SetModel>),
}

/// One method of a case, fitted.
struct Fitted {
    name: &'static str,
    epsilon: Option<f64>,
    answerer: Answerer,
    fit_time_s: f64,
    sets: Option<usize>,
    /// The learned sets of a set method.
    learned: Option<exsets_core::LearnedSets>,
}

impl Fitted {
    fn synth(&self) -> &dyn Synthesizer {
        match &self.answerer {
            Answerer::Baseline(b) => b.as_ref(),
            Answerer::Sets(m) => m.as_ref(),
        }
    }

    fn model(&self) -> Option<&SetModel> {
        match &self.answerer {
            Answerer::Baseline(_) => None,
            Answerer::Sets(m) => Some(m.as_ref()),
        }
    }
}

/// The global RBF that refuses every query farther than [`REFUSE_STEPS`] median steps
/// between consecutive examples from every example.
const REFUSING_METHOD: &str = "global RBF, refusing beyond 5 steps";

/// How far from the nearest example [`REFUSING_METHOD`] still answers, in median steps.
const REFUSE_STEPS: f64 = 5.0;

fn rbf() -> RbfParams {
    RbfParams::new(Kernel::Linear).with_tail(Tail::Affine)
}

/// Learns sets and builds the model, timing both.
fn fit_sets(seq: &ExampleSeq, name: &'static str, params: LearnParams) -> Result<Fitted> {
    let epsilon = params.epsilon;
    let t = Instant::now();
    let learned = learn_trajectory(seq, params)?;
    let model = SetModel::new(seq, &learned)?;
    Ok(Fitted {
        name,
        epsilon: Some(epsilon),
        answerer: Answerer::Sets(Box::new(model)),
        fit_time_s: t.elapsed().as_secs_f64(),
        sets: Some(learned.sets().len()),
        learned: Some(learned),
    })
}

/// What the first scene leaves for scoring external contours: its scene and queries.
struct Export {
    scene: Scene,
    queries: Queries,
}

/// Whether the first scene's examples and queries are exported for the Python comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Exports {
    Write,
    Skip,
}

/// Runs every method on one case, and the set methods over the ε sweep; `images` asks for its
/// image figure.
fn run_case(
    case: &Case,
    (quick, images): (bool, bool),
    (out_dir, outputs): (&Path, &mut format::Outputs),
    exports: Exports,
    bar: &indicatif::ProgressBar,
) -> Result<(SceneReport, Option<Export>)> {
    let seq = &case.examples;
    let side = if quick { 20 } else { 60 };
    let (queries, judge): (Queries, &dyn Judge) = match &case.world {
        World::Arm(scene) => (query_grid(scene, seq, side)?, scene),
        World::Rail(rail) => (
            rail::queries(rail, seq, side / 2, if quick { 3 } else { 5 })?,
            rail,
        ),
        World::Recorded(arm) => (arm.queries(seq, side)?, arm),
    };
    let max_edge = 4.0 * seq.median_step();
    bar.set_message(format!("{}: RBF baselines", case.name));
    let t0 = Instant::now();
    let global = GlobalRbf::new(seq, &rbf())?;
    let global_fit = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let local = LocalRbf::new(seq, &rbf(), 12)?;
    let local_fit = t0.elapsed().as_secs_f64();
    let mut fitted = vec![
        Fitted {
            name: "global RBF",
            epsilon: None,
            answerer: Answerer::Baseline(Box::new(global)),
            fit_time_s: global_fit,
            sets: None,
            learned: None,
        },
        Fitted {
            name: REFUSING_METHOD,
            epsilon: None,
            answerer: Answerer::Baseline(Box::new(GlobalRbf::new(seq, &rbf())?)),
            fit_time_s: global_fit,
            sets: None,
            learned: None,
        },
        Fitted {
            name: "local RBF (k = 12)",
            epsilon: None,
            answerer: Answerer::Baseline(Box::new(local)),
            fit_time_s: local_fit,
            sets: None,
            learned: None,
        },
    ];
    for (name, mode) in set_methods(max_edge) {
        bar.set_message(format!("{}: {name}", case.name));
        fitted.push(fit_sets(
            seq,
            name,
            LearnParams::new(case.epsilon).with_validity(mode),
        )?);
    }
    let mut scores = Vec::new();
    let mut panels = Vec::new();
    let mut maps = Vec::new();
    let cell = 240.0 / (side.max(2) - 1) as f32;
    // The plain rule that refuses what no example is near: one global RBF that answers only
    // within REFUSE_STEPS median steps of an example.
    let reach = REFUSE_STEPS * seq.median_step();
    let far = |q: &[f64]| {
        seq.examples().iter().all(|e| {
            let d2: f64 = e.param.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum();
            d2 > reach * reach
        })
    };
    for f in &fitted {
        bar.set_message(format!("{}: scoring {}", case.name, f.name));
        let refuses: &dyn Fn(&[f64]) -> bool = if f.name == REFUSING_METHOD {
            &far
        } else {
            &|_| false
        };
        let mut score = evaluate(
            judge,
            f.synth(),
            f.name,
            &queries,
            f.fit_time_s,
            f.sets,
            refuses,
        )?;
        score.epsilon = f.epsilon;
        // The panels and maps draw the 2-D hand plane of an arm scene.
        if let World::Arm(scene) = &case.world {
            // The refusing network's arms are the global one's: no panel of its own.
            if f.name != REFUSING_METHOD {
                let picks = boundary_queries(scene, &queries.params, 6);
                let panel = figures::panel(scene, seq, f.model(), f.synth(), &picks)?;
                panels.push((f.name, panel));
            }
            maps.push((f.name, figures::outcome_map(scene, &queries, &score, cell)?));
        }
        scores.push(score);
    }
    // Images from the default method and the global network (arm scenes: the rail's figure
    // has no renderer of its own).
    let default = fitted.iter().find(|f| f.name == DEFAULT_METHOD);
    let image_report = match (&case.world, default) {
        (World::Arm(scene), Some(f)) if images => match (f.model(), &f.learned) {
            (Some(sets), Some(learned)) => {
                bar.set_message(format!("{}: images", case.name));
                let (report, figure) = images::images(scene, seq, sets, learned, &rbf())?;
                outputs.save_png(&out_dir.join(format!("images_{}.png", case.name)), &figure)?;
                Some(report)
            }
            _ => None,
        },
        _ => None,
    };
    bar.inc(1);
    // The sweep: half and twice the scene's ε.
    let epsilons: &[f64] = if quick { &[] } else { &[0.5, 2.0] };
    let mut sweep = Vec::new();
    for epsilon in epsilons.iter().map(|f| f * case.epsilon) {
        for (name, mode) in set_methods(max_edge) {
            bar.set_message(format!("{}: {name}, ε = {epsilon}", case.name));
            let f = fit_sets(seq, name, LearnParams::new(epsilon).with_validity(mode))?;
            let never = |_: &[f64]| false;
            let (fit, sets) = (f.fit_time_s, f.sets);
            let mut score = evaluate(judge, f.synth(), f.name, &queries, fit, sets, &never)?;
            score.epsilon = f.epsilon;
            sweep.push(score);
        }
    }
    let frontier: Vec<&MethodScore> = scores.iter().chain(&sweep).collect();
    if !panels.is_empty() {
        outputs.save_png(
            &out_dir.join(format!("fig1_{}.png", case.name)),
            &figures::row(&panels, &figures::panel_legend())?,
        )?;
        outputs.save_png(
            &out_dir.join(format!("validity_{}.png", case.name)),
            &figures::row(&maps, &figures::outcome_legend())?,
        )?;
    }
    outputs.save_png(
        &out_dir.join(format!("frontier_{}.png", case.name)),
        &figures::frontier(case.name, (case.epsilon, case.unit()), &frontier)?,
    )?;
    // A scene with no known truth between its examples has no calibration to draw.
    let default_score = scores.iter().find(|s| s.method == DEFAULT_METHOD);
    if let Some(score) = default_score.filter(|s| s.bound_exceeded_fraction.is_some()) {
        outputs.save_png(
            &out_dir.join(format!("calibration_{}.png", case.name)),
            &figures::calibration(case.name, &score.method, &score.calibration)?,
        )?;
    }
    let queries_in_hull = queries.in_hull_count();
    let export = match (&case.world, exports) {
        (World::Arm(scene), Exports::Write) => {
            let records = format::records_of(seq, None);
            outputs.save_bytes(
                &out_dir.join("examples.json"),
                &format::examples_to_vec(&records, seq.parts())?,
            )?;
            outputs.save_bytes(
                &out_dir.join("queries.json"),
                &format::queries_to_vec(&queries.params)?,
            )?;
            Some(Export {
                scene: scene.clone(),
                queries,
            })
        }
        _ => None,
    };
    Ok((
        SceneReport {
            name: case.name.to_owned(),
            role: case.role,
            examples: seq.len(),
            queries: scores.first().map_or(0, |m| m.queries),
            queries_in_hull,
            support_max_edge_px: max_edge,
            methods: scores,
            sweep,
            images: image_report,
        },
        export,
    ))
}

/// Scores an external file against the exported queries.
fn score_external(
    path: &Path,
    methods: &[format::ExternalMethod],
    export: &Export,
) -> Result<Vec<MethodScore>> {
    let queries = export.queries.params.len();
    let points = export.scene.contour_points();
    for (m, method) in methods.iter().enumerate() {
        if method.shapes.len() != queries {
            bail!(
                "{}: methods[{m}] has {} shapes, there are {queries} queries",
                path.display(),
                method.shapes.len(),
            );
        }
        // An empty contour would read as a refusal.
        if let Some((k, shape)) = method
            .shapes
            .iter()
            .enumerate()
            .find(|(_, s)| s.len() != points)
        {
            bail!(
                "{}: methods[{m}].shapes[{k}] has {} points, the scene's contour has {points}",
                path.display(),
                shape.len(),
            );
        }
    }
    let mut scores = Vec::new();
    for (m, method) in methods.iter().enumerate() {
        let shapes: Vec<Vec<DVec2>> = method
            .shapes
            .iter()
            .map(|s| s.iter().map(|&[x, y]| DVec2::new(x, y)).collect())
            .collect();
        let mut score = score_shapes(
            &export.scene,
            method.name.clone(),
            &export.queries,
            &shapes,
            &vec![false; export.queries.params.len()],
        )
        .with_context(|| format!("{}: methods[{m}]", path.display()))?;
        score.fit_time_s = method.fit_time_s;
        scores.push(score);
    }
    Ok(scores)
}

/// `exsets bench`.
///
/// # Errors
/// An unwritable output directory, a bad external file, a failure of any method.
pub(crate) fn run(a: &BenchArgs) -> Result<()> {
    format::note_inputs(a.score_external.as_deref());
    // Every file of the report is staged and put in place when the whole bench has run; a
    // failed run leaves no folder it made and no file changed.
    let mut outputs = format::Outputs::new();
    outputs.create_dir_all(&a.out).context("--out")?;
    let mut cases = scenes::cases(a.quick)?;
    if let Some(unknown) = a
        .scenes
        .iter()
        .find(|name| !cases.iter().any(|c| c.name == name.as_str()))
    {
        let names: Vec<&str> = cases.iter().map(|c| c.name).collect();
        bail!(
            "--scene {unknown:?}: no such scene (there are {})",
            names.join(", ")
        );
    }
    if !a.scenes.is_empty() {
        cases.retain(|c| a.scenes.iter().any(|name| name == c.name));
    }
    if a.score_external.is_some() && cases.first().is_none_or(|c| c.name != "paper_walk") {
        bail!("--score-external scores the paper_walk scene: keep it among --scene");
    }
    // Every file the report will hold, checked before the work (a link or a folder in the
    // way, an input of the run).
    let figures = cases.iter().flat_map(|c| {
        ["fig1", "validity", "frontier", "images", "calibration"]
            .map(|kind| format!("{kind}_{}.png", c.name))
    });
    for name in ["report.json", "report.md", "examples.json", "queries.json"]
        .map(String::from)
        .into_iter()
        .chain(figures)
    {
        format::check_output(&a.out.join(name)).context("--out")?;
    }
    let external = a
        .score_external
        .as_deref()
        .map(format::load_external)
        .transpose()
        .context("--score-external")?;
    let scalings = if a.quick { 4 } else { 8 };
    let bar = indicatif::ProgressBar::new((cases.len() + scalings) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut scenes = Vec::new();
    let mut export = None;
    for (i, case) in cases.iter().enumerate() {
        let exports = if i == 0 {
            Exports::Write
        } else {
            Exports::Skip
        };
        // Textured image models are the costliest part of a scene: a quick run makes them
        // for its first scene only.
        let images = !a.quick || i == 0;
        let (report, ex) = run_case(
            case,
            (a.quick, images),
            (&a.out, &mut outputs),
            exports,
            &bar,
        )?;
        scenes.push(report);
        if ex.is_some() {
            export = ex;
        }
    }
    if let (Some(path), Some(file), Some(export)) = (&a.score_external, &external, &export) {
        let extra = score_external(path, file, export)?;
        if let Some(first) = scenes.first_mut() {
            first.methods.extend(extra);
        }
    }
    // The scaling table belongs to a full run: a run of chosen scenes skips it.
    let scaling = if a.scenes.is_empty() {
        scaling(a.quick, &bar)?
    } else {
        Vec::new()
    };
    bar.finish_and_clear();
    let mut command = String::from("exsets bench");
    if a.quick {
        command.push_str(" --quick");
    }
    for name in &a.scenes {
        let _ = write!(command, " --scene {name}");
    }
    let _ = write!(command, " --out {}", a.out.display());
    if let Some(p) = &a.score_external {
        let _ = write!(command, " --score-external {}", p.display());
    }
    let report = Report {
        quick: a.quick,
        command,
        threads: rayon::current_num_threads(),
        machine: machine(),
        scenes,
        scaling,
    };
    let md = markdown::markdown(&report);
    outputs.save_value(&a.out.join("report.json"), &report)?;
    outputs.save_bytes(&a.out.join("report.md"), md.as_bytes())?;
    outputs.commit()?;
    say!("wrote {}", a.out.join("report.md").display());
    // The headline on standard output: all a pipe gets (progress and notes go to the
    // terminal's standard error).
    std::io::Write::write_all(
        &mut std::io::stdout().lock(),
        markdown::headline(&report).as_bytes(),
    )
    .context("standard output")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use armsim::Preset;

    #[test]
    fn external_contours_are_scored_and_checked_against_the_queries() {
        let scene = Preset::Paper.scene();
        let truth = scene.truth(DVec2::new(170.0, 120.0)).unwrap();
        let shape: Vec<[f64; 2]> = truth.contour.iter().map(|p| [p.x, p.y]).collect();
        let export = |n: usize| Export {
            scene: scene.clone(),
            queries: Queries {
                params: vec![vec![170.0, 120.0]; n],
                in_hull: vec![true; n],
            },
        };
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("ext.json");
        let methods = [format::ExternalMethod {
            name: "truth".to_owned(),
            shapes: vec![shape],
            fit_time_s: None,
        }];
        format::save_external(&p, &methods).unwrap();
        let file = format::load_external(&p).unwrap();
        let scores = score_external(&p, &file, &export(1)).unwrap();
        assert_eq!(scores.len(), 1);
        assert!(scores[0].invalid_fraction.abs() < 1e-12);
        assert!(scores[0].endpoint_error_mean_px < 1e-6);
        assert!((scores[0].answered_fraction - 1.0).abs() < 1e-12);
        let msg = format!("{:#}", score_external(&p, &file, &export(2)).unwrap_err());
        assert!(
            msg.contains("methods[0] has 1 shapes, there are 2 queries"),
            "{msg}"
        );
    }
}
