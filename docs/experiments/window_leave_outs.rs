//! A measurement, not product code, kept for reproduction (docs/measurements.md, "Runs left
//! out in the bound"): leave out windows of consecutive centres along the trajectory, refit
//! each set's network on the rest, and compare the left-out centres' residuals with the
//! leave-one-out-calibrated bound of 24b0d89.
//!
//! Run at 24b0d89: copy to `crates/exsets-cli/src/bench/window.rs`, add `#[cfg(test)] mod
//! window;` to `bench/mod.rs`, then `WINDOW_SCENES=paper_walk,recorded_arm cargo test --release
//! -p exsets-cli --bin exsets window_leave_outs -- --ignored --nocapture`.

use std::fmt::Write as _;
use std::time::Instant;

use exsets_core::rbf::Rbf;
use exsets_core::sets::BOUND_SAFETY;
use exsets_core::{LearnParams, SetModel, learn_trajectory};
use rayon::prelude::*;

use super::scenes::cases;

const WIDTHS: [usize; 5] = [1, 2, 4, 8, 16];
/// Bin edges, median steps.
const BINS: [f64; 4] = [1.0, 2.0, 4.0, 8.0];
const BIN_NAMES: [&str; 5] = ["<1", "1-2", "2-4", "4-8", ">8"];

/// One left-out prediction.
#[derive(Clone, Copy)]
struct Sample {
    /// Residual, RMS over points.
    r: f64,
    /// Distance to the nearest remaining centre, median steps.
    d_steps: f64,
    /// The set's current bound's leave-out term at that distance (uncapped):
    /// floor + rate · d^p.
    bound: f64,
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    let s: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (s / (a.len() / 2).max(1) as f64).sqrt()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn pct(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    pct(&v, 0.5)
}

/// Per set: its samples by width, its raw rate per width (largest r/d^p), and its bound.
struct SetResult {
    n: usize,
    by_width: Vec<Vec<Sample>>,
    implied: Vec<f64>,
    /// bound.rate() / BOUND_SAFETY: the largest leave-out (and witness) r/d^p.
    loo_raw: f64,
    floor: f64,
    power: f64,
    cautious: bool,
    /// Windows skipped because the refit failed.
    failed: usize,
}

#[test]
#[ignore = "a measurement: minutes"]
fn window_leave_outs() {
    let wanted: Vec<String> = std::env::var("WINDOW_SCENES")
        .unwrap_or_else(|_| "paper_walk,recorded_arm".into())
        .split(',')
        .map(str::to_owned)
        .collect();
    let max_width: usize = std::env::var("WINDOW_MAX_WIDTH")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(16);
    let mut report = String::new();
    for case in cases(false).unwrap() {
        if !wanted.iter().any(|w| w == case.name) {
            continue;
        }
        let t0 = Instant::now();
        let from = report.len();
        let seq = &case.examples;
        let eps = case.epsilon;
        let learned = learn_trajectory(seq, LearnParams::new(eps)).unwrap();
        let model = SetModel::new(seq, &learned).unwrap();
        let rbf = learned.params().rbf.clone();
        let step = model.spacing();
        let ex = seq.examples();
        let mut results = Vec::new();
        for s in 0..model.set_count() {
            let bound = model.bound(s);
            let mut centres = model.centres(s).to_vec();
            centres.sort_unstable();
            let n = centres.len();
            let p = bound.power();
            let rate = bound.rate().unwrap_or(f64::INFINITY);
            let floor = bound.floor();
            let mut by_width = Vec::new();
            let mut implied = Vec::new();
            let mut failed = 0;
            for &w in WIDTHS.iter().filter(|&&w| w <= max_width) {
                // Enough left to fit an affine tail and more.
                if n < w + 4 {
                    by_width.push(Vec::new());
                    implied.push(f64::NAN);
                    continue;
                }
                let stride: usize = std::env::var("WINDOW_STRIDE_HALF")
                    .map_or(1, |_| (w / 2).max(1));
                let starts: Vec<usize> = (0..=n - w).step_by(stride).collect();
                let per: Vec<Option<Vec<(Sample, f64)>>> = starts
                    .par_iter()
                    .map(|&a| {
                        let keep: Vec<usize> = (0..n).filter(|&j| j < a || j >= a + w).collect();
                        let params: Vec<&[f64]> =
                            keep.iter().map(|&j| ex[centres[j]].param.as_slice()).collect();
                        let values: Vec<Vec<f64>> =
                            keep.iter().map(|&j| ex[centres[j]].shape_flat()).collect();
                        let net = Rbf::fit(&rbf, &params, &values).ok()?;
                        let mut out = Vec::new();
                        for j in a..a + w {
                            let e = &ex[centres[j]];
                            let pred = net.eval(&e.param).ok()?;
                            let r = rms(&pred, &e.shape_flat());
                            let d = params
                                .iter()
                                .map(|c| dist(c, &e.param))
                                .fold(f64::INFINITY, f64::min);
                            let sample = Sample {
                                r,
                                d_steps: d / step,
                                bound: floor + rate * d.powf(p),
                            };
                            let ratio = if d > 0.0 { r / d.powf(p) } else { f64::NAN };
                            out.push((sample, ratio));
                        }
                        Some(out)
                    })
                    .collect();
                let mut samples = Vec::new();
                let mut top = 0.0_f64;
                for o in per {
                    match o {
                        None => failed += 1,
                        Some(o) => {
                            for (smp, ratio) in o {
                                if ratio.is_finite() {
                                    top = top.max(ratio);
                                }
                                samples.push(smp);
                            }
                        }
                    }
                }
                by_width.push(samples);
                implied.push(top);
            }
            results.push(SetResult {
                n,
                by_width,
                implied,
                loo_raw: rate / BOUND_SAFETY,
                floor,
                power: p,
                cautious: bound.source() != exsets_core::sets::BoundSource::LeaveOneOut,
                failed,
            });
        }
        let _ = writeln!(
            report,
            "\n## {} (ε = {eps}, median step = {step:.4}, {} examples, {} sets, centres per \
             set: {}, cautious sets: {}, failed refits: {}, {:.0} s)",
            case.name,
            seq.len(),
            results.len(),
            {
                let mut ns: Vec<usize> = results.iter().map(|r| r.n).collect();
                ns.sort_unstable();
                format!(
                    "min {} / median {} / max {}",
                    ns[0],
                    ns[ns.len() / 2],
                    ns[ns.len() - 1]
                )
            },
            results.iter().filter(|r| r.cautious).count(),
            results.iter().map(|r| r.failed).sum::<usize>(),
            t0.elapsed().as_secs_f64()
        );
        let widths: Vec<usize> = WIDTHS.iter().copied().filter(|&w| w <= max_width).collect();
        let _ = writeln!(
            report,
            "\n| w | sets | left-out preds | r > bound term | r > ε | median r/ε | p90 r/ε | \
             implied rate / LOO rate (median over sets) | max over sets | max(w' ≤ w) / LOO (median over these sets) | sets with some r > bound term |"
        );
        let _ = writeln!(report, "|---|---|---|---|---|---|---|---|---|---|---|");
        for (wi, &w) in widths.iter().enumerate() {
            let all: Vec<Sample> = results
                .iter()
                .filter(|r| !r.cautious)
                .flat_map(|r| r.by_width[wi].iter().copied())
                .collect();
            let sets = results
                .iter()
                .filter(|r| !r.cautious && !r.by_width[wi].is_empty())
                .count();
            let over_b = all.iter().filter(|s| s.r > s.bound).count();
            let over_e = all.iter().filter(|s| s.r > eps).count();
            let mut re: Vec<f64> = all.iter().map(|s| s.r / eps).collect();
            re.sort_by(f64::total_cmp);
            let ratios: Vec<f64> = results
                .iter()
                .filter(|r| !r.cautious)
                .map(|r| r.implied[wi] / r.loo_raw)
                .filter(|x| x.is_finite())
                .collect();
            let max_ratio = ratios.iter().copied().fold(f64::NAN, f64::max);
            let cumulative: Vec<f64> = results
                .iter()
                .filter(|r| !r.cautious && r.implied[wi].is_finite())
                .map(|r| {
                    r.implied[..=wi]
                        .iter()
                        .copied()
                        .filter(|x| x.is_finite())
                        .fold(0.0, f64::max)
                        / r.loo_raw
                })
                .collect();
            let _ = writeln!(
                report,
                "| {w} | {sets} | {} | {:.2} % ({over_b}) | {:.2} % ({over_e}) | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} | {} |",
                all.len(),
                100.0 * over_b as f64 / all.len().max(1) as f64,
                100.0 * over_e as f64 / all.len().max(1) as f64,
                pct(&re, 0.5),
                pct(&re, 0.9),
                median(ratios),
                max_ratio,
                median(cumulative),
                results
                    .iter()
                    .filter(|r| !r.cautious && r.by_width[wi].iter().any(|s| s.r > s.bound))
                    .count()
            );
        }
        let _ = writeln!(
            report,
            "\nBy distance to the nearest remaining centre (median steps): n, r > bound term, \
             r > ε, median r/ε, p90 r/ε\n"
        );
        let _ = writeln!(report, "| w | {} |", BIN_NAMES.join(" | "));
        let _ = writeln!(report, "|---|---|---|---|---|---|");
        for (wi, &w) in widths.iter().enumerate() {
            let mut cells = Vec::new();
            for b in 0..BIN_NAMES.len() {
                let lo = if b == 0 { f64::NEG_INFINITY } else { BINS[b - 1] };
                let hi = if b == BINS.len() { f64::INFINITY } else { BINS[b] };
                let bin: Vec<Sample> = results
                    .iter()
                    .filter(|r| !r.cautious)
                    .flat_map(|r| r.by_width[wi].iter().copied())
                    .filter(|s| s.d_steps >= lo && s.d_steps < hi)
                    .collect();
                if bin.is_empty() {
                    cells.push("–".to_string());
                    continue;
                }
                let mut re: Vec<f64> = bin.iter().map(|s| s.r / eps).collect();
                re.sort_by(f64::total_cmp);
                let ob = bin.iter().filter(|s| s.r > s.bound).count();
                let oe = bin.iter().filter(|s| s.r > eps).count();
                cells.push(format!(
                    "{}: {:.1} % / {:.1} % / {:.2} / {:.2}",
                    bin.len(),
                    100.0 * ob as f64 / bin.len() as f64,
                    100.0 * oe as f64 / bin.len() as f64,
                    pct(&re, 0.5),
                    pct(&re, 0.9)
                ));
            }
            let _ = writeln!(report, "| {w} | {} |", cells.join(" | "));
        }
        // Reach of the bound: distance (median steps) at which floor + rate d^p reaches a limit,
        // median over sets, for today's rate and window-calibrated ones.
        let reach = |rate: f64, floor: f64, p: f64, limit: f64| {
            if floor >= limit {
                0.0
            } else if rate <= 0.0 {
                f64::INFINITY
            } else {
                ((limit - floor) / rate).powf(1.0 / p) / step
            }
        };
        let _ = writeln!(
            report,
            "\nWhere the bound's leave-out term reaches ε and 5 ε (median steps; median over \
             non-cautious sets; in brackets the share of sets whose 5 ε reach is under the 3-step \
             vouching limit)\n"
        );
        let _ = writeln!(report, "| rate | reach ε | reach 5 ε |");
        let _ = writeln!(report, "|---|---|---|");
        let ok: Vec<&SetResult> = results.iter().filter(|r| !r.cautious).collect();
        let mut rows: Vec<(String, Box<dyn Fn(&SetResult) -> f64>)> = vec![(
            "today: 2 × LOO".into(),
            Box::new(|r: &SetResult| BOUND_SAFETY * r.loo_raw),
        )];
        for cap in [2_usize, 4, 8, 16] {
            if cap > max_width {
                continue;
            }
            let n = widths.iter().filter(|&&w| w <= cap).count();
            for safety in [1.0, BOUND_SAFETY] {
                rows.push((
                    format!("{safety} × max(LOO, windows w ≤ {cap})"),
                    Box::new(move |r: &SetResult| {
                        let top = r.implied[..n]
                            .iter()
                            .copied()
                            .filter(|x| x.is_finite())
                            .fold(r.loo_raw, f64::max);
                        safety * top
                    }),
                ));
            }
        }
        for (name, rate) in &rows {
            let e1: Vec<f64> = ok
                .iter()
                .map(|r| reach(rate(r), r.floor, r.power, eps))
                .collect();
            let e5: Vec<f64> = ok
                .iter()
                .map(|r| reach(rate(r), r.floor, r.power, 5.0 * eps))
                .collect();
            let under = e5.iter().filter(|&&x| x < 3.0).count();
            let _ = writeln!(
                report,
                "| {name} | {:.2} | {:.2} ({}/{}) |",
                median(e1),
                median(e5.clone()),
                under,
                ok.len()
            );
        }
        // What the vouching rule would admit among the left-out predictions: d ≤ 3 steps and
        // the leave-out term ≤ 5 ε, with today's rate and with 2 × max(LOO, windows w ≤ 4).
        let _ = writeln!(
            report,
            "\nLeft-out predictions the vouching rule would admit (d ≤ 3 median steps, leave-out \
             term ≤ 5 ε): count, and of them r > ε, r > 5 ε, r > bound term; then the same with \
             the rate 2 × max(LOO, windows w ≤ 4) (in-sample for w ≤ 4)\n"
        );
        let _ = writeln!(
            report,
            "| w | today: admitted | r > ε | r > 5 ε | r > bound | w≤4-rate: admitted | r > ε | r > 5 ε | r > its bound |"
        );
        let _ = writeln!(report, "|---|---|---|---|---|---|---|---|---|");
        let n4 = widths.iter().filter(|&&w| w <= 4).count();
        for (wi, &w) in widths.iter().enumerate() {
            let (mut a, mut a1, mut a5, mut ab) = (0, 0, 0, 0);
            let (mut b, mut b1, mut b5, mut bb) = (0, 0, 0, 0);
            for r in results.iter().filter(|r| !r.cautious) {
                let top = r.implied[..n4]
                    .iter()
                    .copied()
                    .filter(|x| x.is_finite())
                    .fold(r.loo_raw, f64::max);
                let rate4 = BOUND_SAFETY * top;
                for s in &r.by_width[wi] {
                    if s.d_steps > 3.0 {
                        continue;
                    }
                    if s.bound <= 5.0 * eps {
                        a += 1;
                        a1 += usize::from(s.r > eps);
                        a5 += usize::from(s.r > 5.0 * eps);
                        ab += usize::from(s.r > s.bound);
                    }
                    let b4 = r.floor + rate4 * (s.d_steps * step).powf(r.power);
                    if b4 <= 5.0 * eps {
                        b += 1;
                        b1 += usize::from(s.r > eps);
                        b5 += usize::from(s.r > 5.0 * eps);
                        bb += usize::from(s.r > b4);
                    }
                }
            }
            let f = |x: usize, n: usize| format!("{:.2} % ({x})", 100.0 * x as f64 / n.max(1) as f64);
            let _ = writeln!(
                report,
                "| {w} | {a} | {} | {} | {} | {b} | {} | {} | {} |",
                f(a1, a),
                f(a5, a),
                f(ab, a),
                f(b1, b),
                f(b5, b),
                f(bb, b)
            );
        }
        eprintln!("{}", &report[from..]);
    }
    println!("{report}");
    if let Ok(path) = std::env::var("WINDOW_OUT") {
        std::fs::write(path, &report).unwrap();
    }
}
