// A measurement, not product code, kept for reproduction (docs/measurements.md, "The
// stateless query, path by path"): the stateless default query of the query bench's models,
// sorted by the path each query took, each query timed over REPS calls in a row; then the
// mean over the whole lattice in its order (the criterion bench's access pattern), and, with
// CAT=<clamped><from_nearest> (`00`, `01` or `10`), a 10 s loop over that path's queries only.
//
// Run at 2872298 or later: copy to `crates/exsets-bench/examples/`, then
// `cargo build --release -p exsets-bench --example query_paths` and
// `RAYON_NUM_THREADS=1 target/release/examples/query_paths 2d` (or `3d` for the rail).

use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

use armsim::{GridSpec, Preset, Rail, RailWalkSpec, WalkSpec};
use exsets_core::sets::Seeds;
use exsets_core::{LearnParams, RegionRule, SetModel, Synthesis, Synthesizer, learn_trajectory};

const REPS: usize = 2000;

fn main() {
    let three = std::env::args().nth(1).as_deref() == Some("3d");
    let (examples, queries): (_, Vec<Vec<f64>>) = if three {
        let rail = Rail::new();
        let seq = rail
            .walk(&RailWalkSpec { samples: 1000, seed: 11, ..RailWalkSpec::default() })
            .unwrap();
        let q = rail.lattice(30, 5).unwrap().iter().map(|p| p.as_ref().to_vec()).collect();
        (seq, q)
    } else {
        let scene = Preset::Paper.scene();
        let seq = scene.random_walk(&WalkSpec { samples: 400, ..WalkSpec::default() }).unwrap().seq;
        (seq, scene.grid(&GridSpec::default()).unwrap().params())
    };
    let params = if three {
        LearnParams::new(1.0)
    } else {
        LearnParams::new(2.0).with_seeds(Seeds::Every(8)).with_validity(RegionRule::Validated)
    };
    let learned = learn_trajectory(&examples, params).unwrap();
    let model = SetModel::new(&examples, &learned).unwrap();
    let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
    let path = |model: &SetModel, q: &[f64], out: &mut Synthesis| {
        model.synthesize_into(q, out).unwrap();
        format!("{}{}", u8::from(out.clamped), u8::from(out.from_nearest))
    };
    if let Ok(want) = std::env::var("CAT") {
        let chosen: Vec<&Vec<f64>> =
            queries.iter().filter(|q| path(&model, q, &mut out) == want).collect();
        let (start, mut calls) = (Instant::now(), 0_u64);
        while start.elapsed().as_secs_f64() < 10.0 {
            for q in &chosen {
                model.synthesize_into(black_box(q), &mut out).unwrap();
                calls += 1;
            }
        }
        println!("path {want}: {:.3} us", start.elapsed().as_secs_f64() * 1e6 / calls as f64);
        return;
    }
    let mut paths: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for q in &queries {
        let name = path(&model, q, &mut out);
        let start = Instant::now();
        for _ in 0..REPS {
            model.synthesize_into(black_box(q), &mut out).unwrap();
        }
        paths.entry(name).or_default().push(start.elapsed().as_secs_f64() * 1e6 / REPS as f64);
    }
    for (name, times) in &paths {
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        println!("path {name} (clamped, from the nearest): {} queries, mean {mean:.3} us", times.len());
    }
    let passes = 20;
    let start = Instant::now();
    for _ in 0..passes {
        for q in &queries {
            model.synthesize_into(black_box(q), &mut out).unwrap();
        }
    }
    let per = start.elapsed().as_secs_f64() * 1e6 / (passes * queries.len()) as f64;
    println!("the lattice in order: {per:.3} us a query");
}
