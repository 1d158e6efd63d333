//! Scratch probes: where the bench's default answers, and what a set's network draws beyond
//! its regions (`docs/measurements.md`, "Answers beyond the regions, vouched by the figure").
//!
//! They ran as ignored tests in `crates/exsets-cli/src/bench/` (`#[cfg(test)] mod probe;` in
//! `bench/mod.rs`, with `mod score` made `pub(crate)`):
//! `PROBE_SCENES=recorded_arm,… cargo test --release -p exsets-cli --bin exsets NAME --
//! --ignored --nocapture`. `extrapolation_probe` and `tube_probe` also need two accessors on
//! `SetModel`, added for the run and not kept: `probe_eval(i, x)`, set `i`'s network at `x`
//! (`entries[i].net.fitted().eval(x)`), and `probe_nearest(i, x)`, the distance from `x` to
//! set `i`'s nearest centre. `tube_probe` ran before the change, `beyond_probe` after it at
//! one step and 2 ε.
use super::*;
use exsets_core::Synthesis;

/// The bench's scenes named in `PROBE_SCENES` (all of them when it is unset).
fn probed() -> Result<Vec<Case>> {
    let only = std::env::var("PROBE_SCENES").unwrap_or_default();
    Ok(scenes::cases(false)?
        .into_iter()
        .filter(|c| only.is_empty() || only.split(',').any(|s| s == c.name))
        .collect())
}

/// A scene's queries, as the full bench asks them, and its judge.
fn lattice(case: &Case) -> Result<(Queries, &dyn Judge)> {
    let seq = &case.examples;
    Ok(match &case.world {
        World::Arm(scene) => (query_grid(scene, seq, 60)?, scene),
        World::Rail(r) => (rail::queries(r, seq, 30, 5)?, r),
        World::Recorded(arm) => (arm.queries(seq, 60)?, arm),
    })
}

#[test]
#[ignore]
fn reach_probe() -> Result<()> {
    for case in probed()? {
        let seq = &case.examples;
        let (queries, judge) = lattice(&case)?;
        let step = seq.median_step();
        let learned = learn_trajectory(seq, LearnParams::new(case.epsilon))?;
        let model = SetModel::new(seq, &learned)?;
        let global = GlobalRbf::new(seq, &rbf())?;
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        // buckets by steps: [answered, valid off, invalid, unclamped, global answered]
        let mut b = vec![[0usize; 6]; 9];
        for (x, &h) in queries.params.iter().zip(&queries.in_hull) {
            if !h {
                continue;
            }
            let d = seq
                .examples()
                .iter()
                .map(|e| {
                    e.param
                        .iter()
                        .zip(x)
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(f64::INFINITY, f64::min)
                / step;
            let k = (d as usize).min(8);
            model.synthesize_into(x, &mut out)?;
            let v = judge.judge(x, &out.shape)?;
            let row = &mut b[k];
            row[5] += 1;
            if v.valid && v.off_px <= judge.answered_within() {
                row[0] += 1;
            } else if v.valid {
                row[1] += 1;
            } else {
                row[2] += 1;
            }
            if !out.clamped {
                row[3] += 1;
            }
            let g = global.synthesize(x)?;
            let gv = judge.judge(x, &g.shape)?;
            if gv.valid && gv.off_px <= judge.answered_within() {
                row[4] += 1;
            }
        }
        println!("{} (median step {step:.3}):", case.name);
        println!("steps  n  answered  off  invalid  unclamped  global-answered");
        for (k, r) in b.iter().enumerate() {
            println!("{k}  {:5} {:5} {:5} {:5} {:5} {:5}", r[5], r[0], r[1], r[2], r[3], r[4]);
        }
    }
    Ok(())
}

#[test]
#[ignore]
fn extrapolation_probe() -> Result<()> {
    for case in probed()? {
        let seq = &case.examples;
        let (queries, judge) = lattice(&case)?;
        let step = seq.median_step();
        let learned = learn_trajectory(seq, LearnParams::new(case.epsilon))?;
        let model = SetModel::new(seq, &learned)?;
        // by steps from the nearest set's nearest centre: n, valid, answered
        let mut b = vec![[0usize; 3]; 9];
        for (x, &h) in queries.params.iter().zip(&queries.in_hull) {
            if !h {
                continue;
            }
            let (s, d) = (0..model.set_count())
                .map(|i| (i, model.probe_nearest(i, x)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            let y = model.probe_eval(s, x);
            let shape: Vec<DVec2> = y.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect();
            let v = judge.judge(x, &shape)?;
            let k = ((d / step) as usize).min(8);
            b[k][0] += 1;
            if v.valid {
                b[k][1] += 1;
                if v.off_px <= judge.answered_within() {
                    b[k][2] += 1;
                }
            }
        }
        println!("{} nearest set unclamped: steps n valid answered", case.name);
        for (k, r) in b.iter().enumerate() {
            println!("{k} {:5} {:5} {:5}", r[0], r[1], r[2]);
        }
    }
    Ok(())
}

fn pair_ranges(seq: &ExampleSeq) -> Vec<(usize, usize, f64, f64)> {
    let mut out = Vec::new();
    let mut start = 0;
    for &n in seq.parts() {
        let stride = (n / 16).max(1);
        for i in (start..start + n).step_by(stride) {
            for j in (i + 1..start + n).step_by(stride) {
                let mut lo = f64::INFINITY;
                let mut hi = f64::NEG_INFINITY;
                for e in seq.examples() {
                    let d = e.shape[i].distance(e.shape[j]);
                    lo = lo.min(d);
                    hi = hi.max(d);
                }
                out.push((i, j, lo, hi));
            }
        }
        start += n;
    }
    out
}

fn deviation(r: &[(usize, usize, f64, f64)], shape: &[DVec2]) -> f64 {
    r.iter()
        .map(|&(i, j, lo, hi)| {
            let d = shape[i].distance(shape[j]);
            (d - hi).max(lo - d).max(0.0)
        })
        .fold(0.0, f64::max)
}

#[test]
#[ignore]
fn tube_probe() -> Result<()> {
    for case in probed()? {
        let seq = &case.examples;
        let (queries, judge) = lattice(&case)?;
        let step = seq.median_step();
        let eps = case.epsilon;
        let ranges = pair_ranges(seq);
        let learned = learn_trajectory(seq, LearnParams::new(eps))?;
        let model = SetModel::new(seq, &learned)?;
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        println!("{} ({} pairs):", case.name, ranges.len());
        let mut base = [0usize; 3];
        // (reach steps, bound multiple): [answered, valid off, invalid] with the tube
        let variants = [(1.0, 1.0), (1.0, 5.0), (2.0, 1.0), (2.0, 5.0), (3.0, 5.0), (3.0, 1e9)];
        let mut rows = vec![[0usize; 3]; variants.len()];
        let mut n = 0;
        for (x, &h) in queries.params.iter().zip(&queries.in_hull) {
            if !h {
                continue;
            }
            n += 1;
            model.synthesize_into(x, &mut out)?;
            let v = judge.judge(x, &out.shape)?;
            let cls = |v: &score::Verdict| {
                if v.valid && v.off_px <= judge.answered_within() {
                    0
                } else if v.valid {
                    1
                } else {
                    2
                }
            };
            let c0 = cls(&v);
            base[c0] += 1;
            let tube = if out.clamped {
                let (s, d) = (0..model.set_count())
                    .map(|i| (i, model.probe_nearest(i, x)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                let y = model.probe_eval(s, x);
                let shape: Vec<DVec2> =
                    y.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect();
                let keeps = deviation(&ranges, &shape) <= 2.0 * eps;
                let b = model.leave_out_bound_at(s, x);
                Some((d / step, b / eps, keeps, cls(&judge.judge(x, &shape)?)))
            } else {
                None
            };
            for (k, &(r, bm)) in variants.iter().enumerate() {
                let c = match tube {
                    Some((d, b, keeps, c)) if d <= r && b <= bm && keeps => c,
                    _ => c0,
                };
                rows[k][c] += 1;
            }
        }
        let pct = |v: usize| 100.0 * v as f64 / n as f64;
        println!("  default: answered {:.1} off {:.1} invalid {:.2}", pct(base[0]), pct(base[1]), pct(base[2]));
        for (k, &(r, bm)) in variants.iter().enumerate() {
            println!(
                "  tube {r} steps, bound <= {bm} eps: answered {:.1} off {:.1} invalid {:.2}",
                pct(rows[k][0]),
                pct(rows[k][1]),
                pct(rows[k][2])
            );
        }
    }
    Ok(())
}

fn all_pair_ranges(seq: &ExampleSeq) -> Vec<(usize, usize, f64, f64)> {
    let n = seq.shape_len();
    let stride = (n / 32).max(1);
    let mut out = Vec::new();
    for i in (0..n).step_by(stride) {
        for j in (i + 1..n).step_by(stride) {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for e in seq.examples() {
                let d = e.shape[i].distance(e.shape[j]);
                lo = lo.min(d);
                hi = hi.max(d);
            }
            out.push((i, j, lo, hi));
        }
    }
    out
}

#[test]
#[ignore]
fn beyond_probe() -> Result<()> {
    for case in probed()? {
        let seq = &case.examples;
        let (queries, judge) = lattice(&case)?;
        let eps = case.epsilon;
        let within = pair_ranges(seq);
        let all = all_pair_ranges(seq);
        let learned = learn_trajectory(seq, LearnParams::new(eps))?;
        let model = SetModel::new(seq, &learned)?;
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        println!("{}:", case.name);
        // valid/invalid beyond: deviations within parts and over all pairs, in eps
        let mut rows: Vec<(bool, f64, f64, f64)> = Vec::new();
        for x in &queries.params {
            model.synthesize_into(x, &mut out)?;
            let set = out.set.unwrap();
            if out.clamped || model.covers(set, x) {
                continue;
            }
            let v = judge.judge(x, &out.shape)?;
            rows.push((
                v.valid,
                deviation(&within, &out.shape) / eps,
                deviation(&all, &out.shape) / eps,
                v.rms_upper_arm,
            ));
        }
        let valid: Vec<_> = rows.iter().filter(|r| r.0).collect();
        let invalid: Vec<_> = rows.iter().filter(|r| !r.0).collect();
        let over = |v: &[&(bool, f64, f64, f64)], t: f64, k: usize| {
            v.iter().filter(|r| if k == 1 { r.1 > t } else { r.2 > t }).count()
        };
        println!(
            "  beyond: valid {} (within>1e {}, all>1e {}, all>2e {}), invalid {} (within>1e {}, all>1e {}, all>2e {})",
            valid.len(),
            over(&valid, 1.0, 1),
            over(&valid, 1.0, 2),
            over(&valid, 2.0, 2),
            invalid.len(),
            over(&invalid, 1.0, 1),
            over(&invalid, 1.0, 2),
            over(&invalid, 2.0, 2)
        );
        for r in &invalid {
            println!("   invalid: within {:.2} all {:.2} rms {:.4}", r.1, r.2, r.3);
        }
    }
    Ok(())
}
