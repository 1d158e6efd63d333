// A measurement, not product code, kept for reproduction (docs/measurements.md, "Nearest
// points through a box hierarchy"): the mean time of a stateless default query over
// `recorded_arm_3d`'s 21,124 queries, on one thread.
//
// Run at 5f0693e and at 4a5f6d2: append to `crates/exsets-cli/src/bench/mocap.rs`, then
// `RAYON_NUM_THREADS=1 cargo test --release -p exsets-cli --bin exsets recorded_query_time --
// --ignored --nocapture`.

#[cfg(test)]
mod recorded_query_time {
    use super::*;
    use exsets_core::{LearnParams, SetModel, Synthesis, Synthesizer, learn_trajectory};

    #[test]
    #[ignore = "a measurement"]
    fn recorded_query_time() {
        // The bench's full run: the wrist in 3-D, its query grid (side 60, so 30 per axis),
        // the scene's ε.
        let arm = Recorded::new(3).unwrap();
        let seq = arm.examples().unwrap();
        let q = arm.queries(&seq, 60).unwrap();
        let learned = learn_trajectory(&seq, LearnParams::new(EPSILON_CM)).unwrap();
        let model = SetModel::new(&seq, &learned).unwrap();
        let mut out = Synthesis::with_sizes(model.shape_len(), 3);
        let mut passes = Vec::new();
        for _ in 0..40 {
            let t = std::time::Instant::now();
            for p in &q.params {
                model.synthesize_into(p, &mut out).unwrap();
            }
            passes.push(t.elapsed().as_secs_f64() * 1e6 / q.params.len() as f64);
        }
        passes.sort_by(f64::total_cmp);
        eprintln!(
            "{} queries: median over 40 passes of the mean query, {:.2} µs",
            q.params.len(),
            passes[20]
        );
    }
}
