// A measurement, not product code, kept for reproduction (docs/measurements.md, "A second
// recording in the bench, and set networks grown by bordering"): `learn_trajectory` alone on a
// recorded arm with the wrist in 3-D, on one thread.
//
// Append to `crates/exsets-cli/src/bench/mocap.rs` (at 97dabf7 or later), then
// `TRIAL=30 N=500 REPS=3 RAYON_NUM_THREADS=1 cargo test --release -p exsets-cli --bin exsets
// recorded_learn_time -- --ignored --nocapture` (`TRIAL=16` for trial 16; `N` takes the first
// N frames). The leg figures read an extract from a file instead: replace the choice of `trial`
// by `Recording { trial: "file", text: Box::leak(std::fs::read_to_string(PATH)?.into_boxed_str()) }`.
// The in-process comparisons switched bordering with a temporary flag in
// `Problem::network_on` (and in `seed_interval` for the seed search), not kept.
#[cfg(test)]
mod recorded_learn_time {
    use super::*;
    use exsets_core::{LearnParams, learn_trajectory};

    #[test]
    #[ignore = "a measurement"]
    fn recorded_learn_time() {
        let trial = if std::env::var("TRIAL").as_deref() == Ok("16") {
            TRIAL_141_16
        } else {
            TRIAL_141_30
        };
        let arm = Recorded::new(trial, 3).unwrap();
        let seq = arm.examples().unwrap();
        let n: usize = std::env::var("N")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(500)
            .min(seq.len());
        let seq = ExampleSeq::new(seq.examples()[..n].to_vec())
            .unwrap()
            .with_parts(seq.parts().to_vec())
            .unwrap();
        let reps: usize = std::env::var("REPS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(3);
        for _ in 0..reps {
            let t = std::time::Instant::now();
            let learned = learn_trajectory(&seq, LearnParams::new(EPSILON_CM)).unwrap();
            println!(
                "{} examples: {} sets, {:.1} ms",
                seq.len(),
                learned.sets().len(),
                t.elapsed().as_secs_f64() * 1e3
            );
        }
    }
}
