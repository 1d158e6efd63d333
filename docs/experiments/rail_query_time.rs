// A measurement, not product code, kept for reproduction (docs/measurements.md, "Kernel
// values on full vectors, large fits on two threads, 3-D clamping"): the mean time of a
// stateless default query over `rail_walk_3d`'s 2,591 queries, on one thread.
//
// Run at 7192e7e: append to `crates/exsets-cli/src/bench/rail.rs`, then
// `RAYON_NUM_THREADS=1 cargo test --release -p exsets-cli --bin exsets rail_query_time --
// --ignored --nocapture` (under `perf record --call-graph dwarf` for the profile).

#[cfg(test)]
mod rail_query_time {
    use super::*;
    use exsets_core::{LearnParams, SetModel, Synthesis, Synthesizer, learn_trajectory};

    #[test]
    #[ignore = "a measurement"]
    fn rail_query_time() {
        let rail = Rail::new();
        // The bench's full run: 1,000 examples, its query lattice (side 30, 5 layers), ε = 1.
        let seq = rail.walk(1000, 11, 3.0).unwrap();
        let q = rail.queries(&seq, 30, 5).unwrap();
        let learned = learn_trajectory(&seq, LearnParams::new(1.0)).unwrap();
        let model = SetModel::new(&seq, &learned).unwrap();
        let mut out = Synthesis::with_sizes(model.shape_len(), 3);
        let mut passes = Vec::new();
        for _ in 0..200 {
            let t = std::time::Instant::now();
            for p in &q.params {
                model.synthesize_into(p, &mut out).unwrap();
            }
            passes.push(t.elapsed().as_secs_f64() * 1e6 / q.params.len() as f64);
        }
        passes.sort_by(f64::total_cmp);
        eprintln!(
            "{} queries: median over 200 passes of the mean query, {:.2} µs",
            q.params.len(),
            passes[100]
        );
    }
}
