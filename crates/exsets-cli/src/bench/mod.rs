//! `exsets bench`: every method on every benchmark scene, scored with armsim's validity, a
//! scaling table for set learning, figures, and exports for the Python comparison.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use armsim::{Elbow, GridSpec, ImageMode, Preset, Scene};
use clap::Args;
use exsets_core::{
    ExampleSeq, GlobalRbf, Kernel, LearnParams, LocalRbf, RbfParams, SetModel, Synthesis,
    Synthesizer, Tail, ValidityMode, learn_trajectory,
};
use glam::DVec2;
use serde::{Deserialize, Serialize};

mod markdown;

use crate::commands::{median_step, trajectory};
use crate::{TrajectoryKind, draw, format};

#[derive(Debug, Args)]
pub(crate) struct BenchArgs {
    /// Small sizes (600 examples, 20×20 query grid, scaling up to 2,000) for CI.
    #[arg(long)]
    pub(crate) quick: bool,
    /// Output directory.
    #[arg(long, default_value = "bench-out")]
    pub(crate) out: PathBuf,
    /// Contours synthesized elsewhere (scripts/bench_scipy_sets.py) for the exported queries of
    /// the first scene, scored into the same table.
    #[arg(long, value_name = "FILE")]
    pub(crate) score_external: Option<PathBuf>,
}

/// Scores of one method on one scene.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct MethodScore {
    method: String,
    queries: usize,
    invalid_fraction: f64,
    validity_error_mean: f64,
    validity_error_p95: f64,
    validity_error_max: f64,
    endpoint_error_mean_px: f64,
    endpoint_error_p95_px: f64,
    coverage: f64,
    fit_time_s: Option<f64>,
    median_query_us: Option<f64>,
    sets: Option<usize>,
    /// Per-query validity error (upper-arm lengths), for the map.
    #[serde(skip)]
    errors: Vec<f64>,
    #[serde(skip)]
    valid: Vec<bool>,
}

#[derive(Debug, Serialize)]
struct SceneReport {
    name: String,
    examples: usize,
    queries: usize,
    support_max_edge_px: f64,
    methods: Vec<MethodScore>,
}

#[derive(Debug, Serialize)]
struct SweepRow {
    epsilon: f64,
    validity: String,
    invalid_fraction: f64,
    coverage: f64,
    endpoint_error_mean_px: f64,
    sets: usize,
    fit_time_s: f64,
}

#[derive(Debug, Serialize)]
struct ScalingRow {
    examples: usize,
    learn_time_s: f64,
    sets: usize,
}

#[derive(Debug, Serialize)]
struct Report {
    quick: bool,
    command: String,
    scenes: Vec<SceneReport>,
    sweep: Vec<SweepRow>,
    scaling: Vec<ScalingRow>,
}

/// External contours: `{"format": "exsets-external", "version": 1, "methods": [{"name": ..,
/// "shapes": [[[x, y], ..], ..]}]}`, one shape per exported query.
#[derive(Debug, Deserialize)]
struct ExternalFile {
    format: String,
    version: u64,
    methods: Vec<ExternalMethod>,
}

#[derive(Debug, Deserialize)]
struct ExternalMethod {
    name: String,
    shapes: Vec<Vec<[f64; 2]>>,
    #[serde(default)]
    fit_time_s: Option<f64>,
}

/// The first scene and its queries, kept for scoring external contours.
type Export = (Scene, Vec<Vec<f64>>);

/// One method of a case: name, synthesizer, fit time (s), set count, and the set model for
/// drawing regions.
type Method<'a> = (
    &'a str,
    &'a dyn Synthesizer,
    f64,
    Option<usize>,
    Option<&'a SetModel>,
);

struct Case {
    name: &'static str,
    preset: Preset,
    kind: TrajectoryKind,
    samples: usize,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// Scores synthesized contours: validity error, endpoint error (hand of the fitted pose to the
/// query), and invalid fraction.
fn score_shapes(
    scene: &Scene,
    method: String,
    queries: &[Vec<f64>],
    shapes: &[Vec<DVec2>],
    clamped: &[bool],
) -> Result<MethodScore> {
    let mut errors = Vec::with_capacity(queries.len());
    let mut valid = Vec::with_capacity(queries.len());
    let mut endpoint = Vec::with_capacity(queries.len());
    for (q, shape) in queries.iter().zip(shapes) {
        let v = scene
            .validity(shape)
            .context("validity of a synthesized contour")?;
        let hand = scene.arm().forward(&v.fitted).hand;
        endpoint.push(hand.distance(DVec2::new(q[0], q[1])));
        errors.push(v.rms_upper_arm);
        valid.push(v.is_valid);
    }
    let invalid = valid.iter().filter(|v| !**v).count();
    let mut sorted = errors.clone();
    sorted.sort_by(f64::total_cmp);
    let mut ep_sorted = endpoint.clone();
    ep_sorted.sort_by(f64::total_cmp);
    let n = queries.len().max(1) as f64;
    Ok(MethodScore {
        method,
        queries: queries.len(),
        invalid_fraction: invalid as f64 / n,
        validity_error_mean: mean(&errors),
        validity_error_p95: percentile(&sorted, 0.95),
        validity_error_max: sorted.last().copied().unwrap_or(0.0),
        endpoint_error_mean_px: mean(&endpoint),
        endpoint_error_p95_px: percentile(&ep_sorted, 0.95),
        coverage: clamped.iter().filter(|c| !**c).count() as f64 / n,
        fit_time_s: None,
        median_query_us: None,
        sets: None,
        errors,
        valid,
    })
}

/// Synthesizes every query (timing each, after a warm-up pass) and scores the results.
fn evaluate(
    scene: &Scene,
    s: &dyn Synthesizer,
    name: &str,
    queries: &[Vec<f64>],
    fit_time_s: f64,
    sets: Option<usize>,
) -> Result<(MethodScore, Vec<Vec<DVec2>>)> {
    let mut out = Synthesis::with_sizes(s.shape_len(), s.param_dim());
    for q in queries.iter().take(64) {
        s.synthesize_into(q, &mut out)?;
    }
    let mut times = Vec::with_capacity(queries.len());
    let mut shapes = Vec::with_capacity(queries.len());
    let mut clamped = Vec::with_capacity(queries.len());
    for q in queries {
        let t = Instant::now();
        s.synthesize_into(q, &mut out)?;
        times.push(t.elapsed().as_secs_f64() * 1e6);
        shapes.push(out.shape.clone());
        clamped.push(out.clamped);
    }
    times.sort_by(f64::total_cmp);
    let mut score = score_shapes(scene, name.to_owned(), queries, &shapes, &clamped)?;
    score.fit_time_s = Some(fit_time_s);
    score.median_query_us = Some(percentile(&times, 0.5));
    score.sets = sets;
    Ok((score, shapes))
}

fn rbf() -> RbfParams {
    RbfParams::new(Kernel::Linear).with_tail(Tail::Affine)
}

/// Learns sets and builds the model, timing both.
fn fit_sets(seq: &ExampleSeq, params: LearnParams) -> Result<(SetModel, f64, usize)> {
    let t = Instant::now();
    let learned = learn_trajectory(seq, params)?;
    let model = SetModel::new(seq, &learned)?;
    Ok((model, t.elapsed().as_secs_f64(), learned.sets().len()))
}

/// The reachable, unblocked hand positions of a `side × side` grid over the canvas.
fn query_grid(scene: &Scene, side: usize) -> Result<Vec<Vec<f64>>> {
    let g = scene.grid(&GridSpec {
        columns: side,
        rows: side,
        ..GridSpec::default()
    })?;
    let mut q: Vec<Vec<f64>> = g.seq.examples().iter().map(|e| e.param.clone()).collect();
    // Row-major order (the grid is a serpentine) so maps and exports read naturally.
    q.sort_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
    Ok(q)
}

/// Up to `n` queries near the elbow-switch boundary, spread over it.
fn boundary_queries(scene: &Scene, queries: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    let map = scene.elbow_map();
    let (w, h) = scene.size();
    let at = |x: i64, y: i64| -> Option<Elbow> {
        if x < 0 || y < 0 || x >= i64::from(w) || y >= i64::from(h) {
            return None;
        }
        map[(y as usize) * (w as usize) + x as usize]
    };
    let near: Vec<&Vec<f64>> = queries
        .iter()
        .filter(|q| {
            let (x, y) = (q[0] as i64, q[1] as i64);
            let here = at(x, y);
            here.is_some()
                && [(-6, 0), (6, 0), (0, -6), (0, 6)]
                    .iter()
                    .any(|(dx, dy)| matches!(at(x + dx, y + dy), Some(e) if Some(e) != here))
        })
        .collect();
    if near.is_empty() {
        return queries.iter().take(n).cloned().collect();
    }
    let step = (near.len() as f64 / n as f64).max(1.0);
    (0..n)
        .map(|i| ((i as f64 + 0.5) * step) as usize)
        .filter(|&i| i < near.len())
        .map(|i| near[i].clone())
        .collect()
}

/// A Fig. 1-style panel: the scene, the sets' valid regions, the examples and the contours
/// synthesized at the boundary queries.
fn panel(
    scene: &Scene,
    seq: &ExampleSeq,
    model: Option<&SetModel>,
    s: &dyn Synthesizer,
    picks: &[Vec<f64>],
) -> Result<image::RgbaImage> {
    let mut pix = draw::from_image(&scene.render_figure(&[], &[]))?;
    if let Some(model) = model {
        let (w, h) = scene.size();
        let step = 2;
        for y in (0..h).step_by(step) {
            for x in (0..w).step_by(step) {
                let q = [f64::from(x) + 1.0, f64::from(y) + 1.0];
                if let Some(i) = (0..model.set_count()).find(|&i| model.region(i).contains(&q)) {
                    draw::cell(
                        &mut pix,
                        x as f32,
                        y as f32,
                        2.0,
                        2.0,
                        draw::set_colour(i, 110),
                    );
                }
            }
        }
    }
    for ex in seq.examples() {
        draw::dot(
            &mut pix,
            DVec2::new(ex.param[0], ex.param[1]),
            0.8,
            draw::theme::DOT,
        );
    }
    for q in picks {
        let out = s.synthesize(q)?;
        draw::contour(&mut pix, &out.shape, DVec2::ZERO, draw::theme::CONTOUR_FILL);
        draw::dot(&mut pix, DVec2::new(q[0], q[1]), 2.5, draw::theme::QUERY);
    }
    Ok(draw::to_image(&pix))
}

/// The validity-error map of one method: a cell per query, green when valid (darker with
/// larger error), red when invalid.
fn error_map(
    scene: &Scene,
    queries: &[Vec<f64>],
    score: &MethodScore,
    cell: f32,
) -> Result<image::RgbaImage> {
    let mut pix = draw::from_image(&scene.render_figure(&[], &[]))?;
    let threshold = armsim::VALIDITY_THRESHOLD_UPPER_ARM;
    for ((q, e), ok) in queries.iter().zip(&score.errors).zip(&score.valid) {
        let t = (e / threshold).clamp(0.0, 5.0) / 5.0;
        let c = if *ok {
            draw::theme::VALID
        } else {
            draw::theme::INVALID
        };
        let shade = if *ok { 1.0 - 0.6 * t } else { 0.5 + 0.5 * t };
        let col = [
            (f64::from(c[0]) * shade) as u8,
            (f64::from(c[1]) * shade) as u8,
            (f64::from(c[2]) * shade) as u8,
            230,
        ];
        let half = cell / 2.0;
        draw::cell(
            &mut pix,
            q[0] as f32 - half,
            q[1] as f32 - half,
            cell,
            cell,
            col,
        );
    }
    Ok(draw::to_image(&pix))
}

/// Runs every method on one case.
fn run_case(
    case: &Case,
    quick: bool,
    out_dir: &Path,
    first: bool,
    bar: &indicatif::ProgressBar,
) -> Result<(SceneReport, Option<Export>)> {
    let scene = case.preset.scene();
    let t = trajectory(&scene, case.kind, case.samples, 1, ImageMode::None)?;
    let seq = t.seq;
    let side = if quick { 20 } else { 60 };
    let queries = query_grid(&scene, side)?;
    let max_edge = 4.0 * median_step(&seq);
    bar.set_message(format!("{}: global RBF", case.name));
    let t0 = Instant::now();
    let global = GlobalRbf::new(&seq, &rbf())?;
    let global_fit = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let local = LocalRbf::new(&seq, &rbf(), 12)?;
    let local_fit = t0.elapsed().as_secs_f64();
    let (paper, paper_fit, paper_sets) = fit_sets(
        &seq,
        LearnParams::new(1.0).with_validity(ValidityMode::ConvexHull),
    )?;
    let (support, support_fit, support_sets) = fit_sets(
        &seq,
        LearnParams::new(1.0).with_validity(ValidityMode::Support { max_edge }),
    )?;
    let methods: [Method<'_>; 4] = [
        ("global RBF", &global, global_fit, None, None),
        ("local RBF (k = 12)", &local, local_fit, None, None),
        (
            "sets, convex hull (paper)",
            &paper,
            paper_fit,
            Some(paper_sets),
            Some(&paper),
        ),
        (
            "sets, support",
            &support,
            support_fit,
            Some(support_sets),
            Some(&support),
        ),
    ];
    let picks = boundary_queries(&scene, &queries, 6);
    let mut scores = Vec::new();
    let mut panels = Vec::new();
    let mut maps = Vec::new();
    let cell = 240.0 / (side.max(2) - 1) as f32;
    for (name, s, fit, sets, model) in methods {
        bar.set_message(format!("{}: {name}", case.name));
        let (score, _) = evaluate(&scene, s, name, &queries, fit, sets)?;
        panels.push(panel(&scene, &seq, model, s, &picks)?);
        maps.push(error_map(&scene, &queries, &score, cell)?);
        scores.push(score);
        bar.inc(1);
    }
    format::save_png(
        &out_dir.join(format!("fig1_{}.png", case.name)),
        &draw::side_by_side(&panels, 6),
    )?;
    format::save_png(
        &out_dir.join(format!("validity_{}.png", case.name)),
        &draw::side_by_side(&maps, 6),
    )?;
    let export = if first {
        let records = format::records_of(&seq, None);
        format::save_examples(&out_dir.join("examples.json"), &records)?;
        format::save_queries(&out_dir.join("queries.json"), &queries)?;
        Some((scene, queries.clone()))
    } else {
        None
    };
    Ok((
        SceneReport {
            name: case.name.to_owned(),
            examples: seq.len(),
            queries: queries.len(),
            support_max_edge_px: max_edge,
            methods: scores,
        },
        export,
    ))
}

/// ε and validity-mode sweep on the first case.
fn sweep(quick: bool, bar: &indicatif::ProgressBar) -> Result<Vec<SweepRow>> {
    let scene = Preset::Paper.scene();
    let samples = if quick { 600 } else { 2000 };
    let seq = trajectory(&scene, TrajectoryKind::Walk, samples, 1, ImageMode::None)?.seq;
    let queries = query_grid(&scene, if quick { 20 } else { 60 })?;
    let max_edge = 4.0 * median_step(&seq);
    let epsilons: &[f64] = if quick { &[1.0] } else { &[0.5, 1.0, 2.0] };
    let mut rows = Vec::new();
    for &epsilon in epsilons {
        for (label, mode) in [
            ("convex hull", ValidityMode::ConvexHull),
            ("support", ValidityMode::Support { max_edge }),
        ] {
            bar.set_message(format!("sweep: ε = {epsilon}, {label}"));
            let (model, fit, sets) = fit_sets(&seq, LearnParams::new(epsilon).with_validity(mode))?;
            let (score, _) = evaluate(&scene, &model, label, &queries, fit, Some(sets))?;
            rows.push(SweepRow {
                epsilon,
                validity: label.to_owned(),
                invalid_fraction: score.invalid_fraction,
                coverage: score.coverage,
                endpoint_error_mean_px: score.endpoint_error_mean_px,
                sets,
                fit_time_s: fit,
            });
            bar.inc(1);
        }
    }
    Ok(rows)
}

/// Learning time and set count against trajectory length.
fn scaling(quick: bool, bar: &indicatif::ProgressBar) -> Result<Vec<ScalingRow>> {
    let scene = Preset::Paper.scene();
    let sizes: &[usize] = if quick {
        &[500, 1000, 2000]
    } else {
        &[500, 1000, 2000, 5000, 10_000, 20_000]
    };
    let mut rows = Vec::new();
    for &n in sizes {
        bar.set_message(format!("scaling: {n} examples"));
        let seq = trajectory(&scene, TrajectoryKind::Walk, n, 1, ImageMode::None)?.seq;
        let t = Instant::now();
        let learned = learn_trajectory(
            &seq,
            LearnParams::new(1.0).with_validity(ValidityMode::ConvexHull),
        )?;
        rows.push(ScalingRow {
            examples: seq.len(),
            learn_time_s: t.elapsed().as_secs_f64(),
            sets: learned.sets().len(),
        });
        bar.inc(1);
    }
    Ok(rows)
}

/// Scores an external file against the exported queries.
fn score_external(path: &Path, scene: &Scene, queries: &[Vec<f64>]) -> Result<Vec<MethodScore>> {
    let meta =
        std::fs::metadata(path).with_context(|| format!("{}: cannot open", path.display()))?;
    if meta.len() > format::MAX_FILE_BYTES {
        bail!(
            "{}: larger than {} bytes",
            path.display(),
            format::MAX_FILE_BYTES
        );
    }
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let file: ExternalFile = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a valid external file", path.display()))?;
    if file.format != "exsets-external" || file.version != format::VERSION {
        bail!(
            "{}: format {:?} version {}, expected \"exsets-external\" version {}",
            path.display(),
            file.format,
            file.version,
            format::VERSION
        );
    }
    let mut scores = Vec::new();
    for (m, method) in file.methods.iter().enumerate() {
        if method.shapes.len() != queries.len() {
            bail!(
                "{}: methods[{m}] has {} shapes, there are {} queries",
                path.display(),
                method.shapes.len(),
                queries.len()
            );
        }
        let shapes: Vec<Vec<DVec2>> = method
            .shapes
            .iter()
            .map(|s| s.iter().map(|&[x, y]| DVec2::new(x, y)).collect())
            .collect();
        let mut score = score_shapes(
            scene,
            method.name.clone(),
            queries,
            &shapes,
            &vec![false; queries.len()],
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
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("{}: cannot create", a.out.display()))?;
    let walk = if a.quick { 600 } else { 2000 };
    let cases = [
        Case {
            name: "paper_walk",
            preset: Preset::Paper,
            kind: TrajectoryKind::Walk,
            samples: walk,
        },
        Case {
            name: "paper_lissajous",
            preset: Preset::Paper,
            kind: TrajectoryKind::Lissajous,
            samples: if a.quick { 400 } else { 1000 },
        },
        Case {
            name: "cluttered_walk",
            preset: Preset::Cluttered,
            kind: TrajectoryKind::Walk,
            samples: walk,
        },
    ];
    let sweeps = if a.quick { 2 } else { 6 };
    let scalings = if a.quick { 3 } else { 6 };
    let bar = indicatif::ProgressBar::new((cases.len() * 4 + sweeps + scalings) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut scenes = Vec::new();
    let mut export = None;
    for (i, case) in cases.iter().enumerate() {
        let (report, ex) = run_case(case, a.quick, &a.out, i == 0, &bar)?;
        scenes.push(report);
        if ex.is_some() {
            export = ex;
        }
    }
    if let (Some(path), Some((scene, queries))) = (&a.score_external, &export) {
        let extra = score_external(path, scene, queries)?;
        if let Some(first) = scenes.first_mut() {
            first.methods.extend(extra);
        }
    }
    let sweep = sweep(a.quick, &bar)?;
    let scaling = scaling(a.quick, &bar)?;
    bar.finish_and_clear();
    let mut command = String::from("exsets bench");
    if a.quick {
        command.push_str(" --quick");
    }
    let _ = write!(command, " --out {}", a.out.display());
    if let Some(p) = &a.score_external {
        let _ = write!(command, " --score-external {}", p.display());
    }
    let report = Report {
        quick: a.quick,
        command,
        scenes,
        sweep,
        scaling,
    };
    let md = markdown::markdown(&report);
    format::save_value(&a.out.join("report.json"), &report)?;
    format::write_atomic(&a.out.join("report.md"), |w| {
        w.write_all(md.as_bytes())?;
        Ok(())
    })?;
    eprintln!("wrote {}", a.out.join("report.md").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_pick_sorted_elements() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((percentile(&v, 0.5) - 3.0).abs() < 1e-12);
        assert!((percentile(&v, 1.0) - 5.0).abs() < 1e-12);
        assert!((percentile(&[], 0.5)).abs() < 1e-12);
    }

    #[test]
    fn external_contours_are_scored_and_checked_against_the_queries() {
        let scene = Preset::Paper.scene();
        let truth = scene.truth(DVec2::new(170.0, 120.0)).unwrap();
        let shape: Vec<[f64; 2]> = truth.contour.iter().map(|p| [p.x, p.y]).collect();
        let queries = vec![vec![170.0, 120.0]];
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("ext.json");
        let doc = serde_json::json!({"format": "exsets-external", "version": 1,
            "methods": [{"name": "truth", "shapes": [shape]}]});
        std::fs::write(&p, doc.to_string()).unwrap();
        let scores = score_external(&p, &scene, &queries).unwrap();
        assert_eq!(scores.len(), 1);
        assert!(scores[0].invalid_fraction.abs() < 1e-12);
        assert!(scores[0].endpoint_error_mean_px < 1e-6);
        let two = vec![queries[0].clone(), queries[0].clone()];
        let msg = format!("{:#}", score_external(&p, &scene, &two).unwrap_err());
        assert!(
            msg.contains("methods[0] has 1 shapes, there are 2 queries"),
            "{msg}"
        );
    }

    #[test]
    fn boundary_queries_lie_near_a_switch() {
        let scene = Preset::Paper.scene();
        let q = query_grid(&scene, 20).unwrap();
        let picks = boundary_queries(&scene, &q, 6);
        assert!(!picks.is_empty() && picks.len() <= 6);
        for p in &picks {
            assert!(q.contains(p));
        }
    }
}
