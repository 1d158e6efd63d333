//! Scratch probes (`docs/measurements.md`, "The default on fresh held-out variants, and the
//! recorded arm's last gap"), not product code.
//!
//! They ran as ignored tests in `crates/exsets-cli/src/bench/` (`#[cfg(test)] mod probe;` in
//! `bench/mod.rs`, with `long_arm` and `long_forearm` in `bench/scenes.rs` made
//! `pub(crate)`): `cargo test --release -p exsets-cli --bin exsets sweep_probe -- --ignored
//! --nocapture`, and `PROBE_SCENES=recorded_arm … gap_probe …`. `gap_probe` also needs
//! three accessors on `SetModel`, added for the run and not kept: `probe_figure_holds(flat)`
//! (`self.figure`'s check of a contour), `probe_reach()` (its reach) and
//! `probe_nearest_answer(x, reach, out)` (`self.nearest`'s `answer_into`, unchecked).
use super::*;
use exsets_core::Synthesis;

fn probed() -> Result<Vec<Case>> {
    let only = std::env::var("PROBE_SCENES").unwrap_or_default();
    Ok(scenes::cases(false)?
        .into_iter()
        .filter(|c| only.is_empty() || only.split(',').any(|s| s == c.name))
        .collect())
}

fn lattice(case: &Case) -> Result<(Queries, &dyn Judge)> {
    let seq = &case.examples;
    Ok(match &case.world {
        World::Arm(scene) => (query_grid(scene, seq, 60)?, scene),
        World::Rail(r) => (rail::queries(r, seq, 30, 5)?, r),
        World::Recorded(arm) => (arm.queries(seq, 60)?, arm),
    })
}

fn flat(s: &[DVec2]) -> Vec<f64> {
    s.iter().flat_map(|p| [p.x, p.y]).collect()
}

#[test]
#[ignore]
fn gap_probe() -> Result<()> {
    for case in probed()? {
        let seq = &case.examples;
        let (queries, judge) = lattice(&case)?;
        let step = seq.median_step();
        let learned = learn_trajectory(seq, LearnParams::new(case.epsilon))?;
        let model = SetModel::new(seq, &learned)?;
        let global = GlobalRbf::new(seq, &rbf())?;
        let reach = model.probe_reach().unwrap_or(0.0);
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        let mut scratch = vec![0.0; 2 * model.shape_len()];
        let ok = |v: &score::Verdict| v.valid && v.off_px <= judge.answered_within();
        // per steps bucket: n, default ans, refusing-rbf ans, gap(rbf ans & def not), gap&global holds, gap & near holds, gap & near valid
        let mut b = vec![[0usize; 10]; 12];
        let mut tot = [0usize; 8];
        for (x, &h) in queries.params.iter().zip(&queries.in_hull) {
            if !h {
                continue;
            }
            let d = seq.examples().iter().map(|e| e.param.iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt()).fold(f64::INFINITY, f64::min) / step;
            let k = ((2.0 * d) as usize).min(11);
            model.synthesize_into(x, &mut out)?;
            let dv = ok(&judge.judge(x, &out.shape)?);
            let g = global.synthesize(x)?;
            let gv = judge.judge(x, &g.shape)?;
            let ga = ok(&gv) && d <= 5.0;
            let gh = model.probe_figure_holds(&flat(&g.shape)).unwrap_or(false);
            let near = model.probe_nearest_answer(x, f64::INFINITY, &mut scratch);
            let nshape: Vec<DVec2> = scratch.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect();
            let nv = near && ok(&judge.judge(x, &nshape)?);
            let nh = near && model.probe_figure_holds(&scratch).unwrap_or(false);
            let r = &mut b[k];
            r[0] += 1;
            r[1] += dv as usize;
            r[2] += ga as usize;
            if ga && !dv {
                r[3] += 1;
                r[4] += gh as usize;
                r[5] += nh as usize;
                r[6] += nv as usize;
            }
            // global + figure check within 5 steps as a fallback after default
            let fb = dv || (!dv && d <= 5.0 && gh && ok(&gv));
            let fb_invalid = !dv && d <= 5.0 && gh && !gv.valid;
            r[7] += fb as usize;
            r[8] += fb_invalid as usize;
            r[9] += (!dv && out.clamped && gh) as usize;
            tot[0] += 1;
            let _ = reach;
        }
        println!("{} (median step {step:.3}, reach {:.2} steps):", case.name, reach / step);
        println!("half-steps n def rbf gap gap&globalholds gap&nearholds gap&nearvalid def+global-fallback-ans fallback-invalid");
        for (k, r) in b.iter().enumerate() {
            println!("{:4.1} {:?}", k as f64 / 2.0, r);
        }
        let s = |i: usize| b.iter().map(|r| r[i]).sum::<usize>();
        println!("total n {} def {} rbf {} gap {} gh {} nh {} nv {} fb {} fbinv {}", s(0), s(1), s(2), s(3), s(4), s(5), s(6), s(7), s(8));
    }
    Ok(())
}

fn sweep_cases() -> Result<Vec<(String, World, ExampleSeq, f64)>> {
    use armsim::{ImageMode, LissajousSpec, Preset, Rail, RailWalkSpec, WalkSpec};
    let mut v = Vec::new();
    let scenes: Vec<(&str, armsim::Scene)> = vec![
        ("paper", Preset::Paper.scene()),
        ("cluttered", Preset::Cluttered.scene()),
        ("long_arm", scenes::long_arm()?),
        ("long_forearm", scenes::long_forearm()?),
    ];
    for (name, scene) in &scenes {
        for &(samples, step, seed) in &[(1500usize, 3.0, 31u64), (400, 7.0, 32), (200, 10.0, 33)] {
            let t = scene.random_walk(&WalkSpec { samples, seed, step_px: step, images: ImageMode::None, ..WalkSpec::default() })?;
            v.push((format!("{name}_walk_{samples}_{step}_{seed}"), World::Arm(scene.clone()), t.seq, 1.0));
        }
        for &(samples, f) in &[(250usize, [4u32, 3u32]), (600, [7, 6])] {
            let t = scene.lissajous(&LissajousSpec { samples, frequency: f, images: ImageMode::None, ..LissajousSpec::default() })?;
            v.push((format!("{name}_lissajous_{}_{}_{samples}", f[0], f[1]), World::Arm(scene.clone()), t.seq, 1.0));
        }
    }
    // Real-data quirks: pauses (each 10th frame held for 6 frames), near-repeats (a held
    // frame jittered by 1e-9 px), and a recording that stops and resumes elsewhere (the
    // walk's middle third left out).
    for (name, scene) in &scenes[..2] {
        let t = scene.random_walk(&WalkSpec { samples: 400, seed: 41, step_px: 7.0, images: ImageMode::None, ..WalkSpec::default() })?;
        let parts = t.seq.parts().to_vec();
        let ex = t.seq.into_examples();
        let mut paused = Vec::new();
        let mut jittered = Vec::new();
        for (i, e) in ex.iter().enumerate() {
            paused.push(e.clone());
            jittered.push(e.clone());
            if i % 10 == 0 {
                for k in 1..6 {
                    paused.push(e.clone());
                    let mut j = e.clone();
                    for v in &mut j.param { *v += 1e-9 * k as f64; }
                    for p in &mut j.shape { p.x += 1e-9 * k as f64; }
                    jittered.push(j);
                }
            }
        }
        let n = ex.len();
        let resumed: Vec<_> = ex.iter().enumerate().filter(|(i, _)| *i < n / 3 || *i >= 2 * n / 3).map(|(_, e)| e.clone()).collect();
        for (kind, list) in [("paused", paused), ("jittered", jittered), ("resumed", resumed)] {
            let seq = ExampleSeq::new(list)?.with_parts(parts.clone())?;
            v.push((format!("{name}_walk_400_{kind}"), World::Arm(scene.clone()), seq, 1.0));
        }
    }
    for seed in [21u64, 22] {
        let rail = Rail::new();
        let ex = rail.walk(&RailWalkSpec { samples: 600, seed, ..RailWalkSpec::default() })?;
        v.push((format!("rail_600_{seed}"), World::Rail(rail), ex, 1.0));
    }
    Ok(v)
}

#[test]
#[ignore]
fn sweep_probe() -> Result<()> {
    let only = std::env::var("SWEEP").unwrap_or_default();
    for (name, world, seq, eps) in sweep_cases()? {
        if !only.is_empty() && !name.contains(&only) {
            continue;
        }
        let (queries, judge): (Queries, &dyn Judge) = match &world {
            World::Arm(scene) => (query_grid(scene, &seq, 60)?, scene),
            World::Rail(r) => (rail::queries(r, &seq, 30, 5)?, r),
            World::Recorded(arm) => (arm.queries(&seq, 60)?, arm),
        };
        let learned = learn_trajectory(&seq, LearnParams::new(eps))?;
        let model = SetModel::new(&seq, &learned)?;
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        let (mut n, mut nh, mut ans_h, mut inv_h, mut inv, mut bounded, mut exceeded) = (0, 0, 0, 0, 0, 0, 0);
        for (x, &h) in queries.params.iter().zip(&queries.in_hull) {
            model.synthesize_into(x, &mut out)?;
            let v = judge.judge(x, &out.shape)?;
            n += 1;
            inv += (!v.valid) as usize;
            if h {
                nh += 1;
                inv_h += (!v.valid) as usize;
                ans_h += (v.valid && v.off_px <= judge.answered_within()) as usize;
            }
            if let Some(b) = out.bound {
                if let Some(e) = judge.true_error_px(&out.param_used, &out.shape)? {
                    bounded += 1;
                    exceeded += (e > b) as usize;
                }
            }
        }
        let p = |a: usize, b: usize| 100.0 * a as f64 / b.max(1) as f64;
        println!(
            "{name:40} n {} sets {:3} ans_hull {:5.1} inv_hull {:5.2} inv_all {:5.2} exceeded {:5.2}",
            seq.len(), model.set_count(), p(ans_h, nh), p(inv_h, nh), p(inv, n), p(exceeded, bounded)
        );
    }
    Ok(())
}
