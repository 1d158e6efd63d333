// A measurement, not product code, kept for reproduction (docs/measurements.md, "One
// hierarchy for every region, and the lateral term where it is kept"): the mean time of a
// stateless default query over `rail_walk_3d`'s lattice, the median over PASSES passes.
//
// Run at bfe4853 or later: copy to `crates/exsets-bench/examples/`, then
// `cargo build --release -p exsets-bench --example rail_query_passes` and
// `RAYON_NUM_THREADS=1 target/release/examples/rail_query_passes 150`. The printed sum of
// the bounds tells two builds' answers apart.

use armsim::{Rail, RailWalkSpec};
use exsets_core::{LearnParams, SetModel, Synthesis, Synthesizer, learn_trajectory};

fn main() {
    let passes: usize = std::env::args().nth(1).map_or(100, |s| s.parse().unwrap());
    let rail = Rail::new();
    let seq = rail.walk(&RailWalkSpec { samples: 1000, seed: 11, ..RailWalkSpec::default() }).unwrap();
    let q = rail.lattice(30, 5).unwrap();
    let learned = learn_trajectory(&seq, LearnParams::new(1.0)).unwrap();
    let model = SetModel::new(&seq, &learned).unwrap();
    let mut out = Synthesis::with_sizes(model.shape_len(), 3);
    let mut times = Vec::new();
    let mut check = 0.0;
    for _ in 0..passes {
        let t = std::time::Instant::now();
        for p in &q {
            model.synthesize_into(p, &mut out).unwrap();
            check += out.bound.unwrap_or(0.0);
        }
        times.push(t.elapsed().as_secs_f64() * 1e6 / q.len() as f64);
    }
    times.sort_by(f64::total_cmp);
    if passes > 0 {
        println!("{} queries, median mean {:.3} µs, check {check}", q.len(), times[passes / 2]);
    }
}
