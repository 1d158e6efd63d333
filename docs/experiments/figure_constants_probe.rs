//! Scratch probe: do invalid answers break what the examples keep constant?
//!
//! For every default answer of the bench's scenes, the farthest distance between two points
//! of one part outside the range the examples show, in ε, by outcome (valid or invalid,
//! clamped or not). It ran at 91835c5 as an ignored test in `crates/exsets-cli/src/bench/`
//! (`#[cfg(test)] mod probe;` in `bench/mod.rs`), with `VOUCHED_STEPS` in
//! `crates/exsets-core/src/sets/validated.rs` temporarily read from `PROBE_STEPS`:
//! `PROBE_STEPS=4 PROBE_SCENES=paper_walk,long_forearm_walk <test binary> --ignored
//! --nocapture invariant_probe`. Results: `docs/measurements.md`, "What the figure keeps".
use super::*;
use exsets_core::Synthesis;

fn pair_ranges(seq: &ExampleSeq) -> Vec<(usize, usize, f64, f64)> {
    let mut out = Vec::new();
    let mut start = 0;
    for &n in seq.parts() {
        for i in start..start + n {
            for j in i + 1..start + n {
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

fn q(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[((v.len() - 1) as f64 * p).round() as usize]
}

#[test]
#[ignore]
fn invariant_probe() -> Result<()> {
    let only = std::env::var("PROBE_SCENES").unwrap_or_default();
    for case in scenes::cases(false)? {
        if !only.is_empty() && !only.split(',').any(|s| s == case.name) {
            continue;
        }
        let seq = &case.examples;
        let side = 60;
        let (queries, judge): (Queries, &dyn Judge) = match &case.world {
            World::Arm(scene) => (query_grid(scene, seq, side)?, scene),
            World::Rail(r) => (rail::queries(r, seq, side / 2, 5)?, r),
            World::Recorded(arm) => (arm.queries(seq, side)?, arm),
        };
        let ranges = pair_ranges(seq);
        let tight = ranges.iter().filter(|r| r.3 - r.2 <= 2.0 * case.epsilon).count();
        let learned = learn_trajectory(seq, LearnParams::new(case.epsilon))?;
        let model = SetModel::new(seq, &learned)?;
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        // (valid?, clamped?, deviation in ε, in hull)
        let mut rows = Vec::new();
        for (x, &h) in queries.params.iter().zip(&queries.in_hull) {
            model.synthesize_into(x, &mut out)?;
            let v = judge.judge(x, &out.shape)?;
            rows.push((v.valid, out.clamped, deviation(&ranges, &out.shape) / case.epsilon, h));
        }
        println!(
            "{}: {} pairs, {} within 2 eps; queries {}",
            case.name,
            ranges.len(),
            tight,
            rows.len()
        );
        for (label, valid, clamped) in [
            ("valid unclamped", true, false),
            ("valid clamped", true, true),
            ("invalid unclamped", false, false),
            ("invalid clamped", false, true),
        ] {
            let mut d: Vec<f64> = rows
                .iter()
                .filter(|r| r.0 == valid && r.1 == clamped)
                .map(|r| r.2)
                .collect();
            let n = d.len();
            let over = |t: f64| d.iter().filter(|&&x| x > t).count();
            let (o1, o2, o4) = (over(1.0), over(2.0), over(4.0));
            println!(
                "  {label:18} n={n:6} p50={:.3} p90={:.3} p99={:.3} max={:.3} >1e {o1} >2e {o2} >4e {o4}",
                q(&mut d, 0.5),
                q(&mut d, 0.9),
                q(&mut d, 0.99),
                q(&mut d, 1.0)
            );
        }
    }
    Ok(())
}
