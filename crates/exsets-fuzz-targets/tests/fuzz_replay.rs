//! The fuzz targets without instrumentation: every committed input under `fuzz/regressions/`
//! (seeds and the inputs of crashes that were fixed), then generated inputs, through the same
//! [`Target::run`] the fuzzers call. `scripts/fuzz.sh` does the long, instrumented runs.
//!
//! `EXSETS_FUZZ_CASES` sets the number of generated inputs per target (default 2,000; CI's
//! fuzz step asks for more). Inputs come from a fixed seed, so every run replays the same ones.

use std::path::{Path, PathBuf};

use exsets_core::rng::SplitMix64;
use exsets_fuzz_targets::Target;

/// Where the committed inputs of `target` are: `fuzz/regressions/<target>` at the repository
/// root.
fn regressions_dir(target: Target) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions")
        .join(target.name())
}

/// The committed inputs of `target`.
fn regressions(target: Target) -> Vec<PathBuf> {
    let dir = regressions_dir(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.map(|e| e.expect("dir entry").path()).collect())
        .unwrap_or_default();
    files.sort();
    files
}

/// Replays the committed input `name` of `target`.
fn replay(target: Target, name: &str) {
    let path = regressions_dir(target).join(name);
    let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    target.run(&data);
}

/// `len` pseudo-random bytes of a fixed stream (splitmix64's low bytes).
fn fill(rng: &mut SplitMix64, len: usize) -> Vec<u8> {
    (0..len).map(|_| rng.next_u64() as u8).collect()
}

fn cases() -> usize {
    std::env::var("EXSETS_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2_000)
}

#[test]
fn every_target_has_committed_inputs() {
    for target in Target::ALL {
        assert!(
            !regressions(target).is_empty(),
            "fuzz/regressions/{} is empty",
            target.name()
        );
        assert_eq!(Target::from_name(target.name()), Some(target));
    }
}

#[test]
fn committed_inputs_replay() {
    for target in Target::ALL {
        for file in regressions(target) {
            let data = std::fs::read(&file).expect("read");
            eprintln!("{}", file.display());
            target.run(&data);
        }
    }
}

#[test]
fn generated_inputs_replay() {
    let n = cases();
    for (k, target) in Target::ALL.into_iter().enumerate() {
        let mut rng = SplitMix64::new(0x5eed_0000 + k as u64);
        for _ in 0..n {
            let len = (rng.next_u64() % 384) as usize;
            let data = fill(&mut rng, len);
            if std::panic::catch_unwind(|| target.run(&data)).is_err() {
                // Keep the input: it becomes a file under fuzz/regressions/ once fixed.
                let path = std::env::temp_dir().join(format!("exsets-fuzz-{}.bin", target.name()));
                std::fs::write(&path, &data).expect("write the failing input");
                panic!(
                    "{}: generated input failed, saved as {}",
                    target.name(),
                    path.display()
                );
            }
        }
    }
}

// Crashes the fuzzers found, each replayed by name (the input files hold the exact bytes).

/// `exsets_format`: serde_json's default float parser read `-2.3806077786722974e-258` one
/// ulp off, so save → load → save changed the file. Fixed by serde_json's `float_roundtrip`.
#[test]
fn examples_file_float_parse_off_by_one_ulp() {
    replay(Target::ExamplesFile, "float-parse-off-by-one-ulp");
}

/// `SetModel::new` indexed the examples with a deserialized hull member out of range (a
/// panic); it now returns `SelectError::MemberIndex`.
#[test]
fn model_file_set_hull_member_out_of_range() {
    replay(Target::ModelFile, "set-hull-member-out-of-range");
}

/// The target's own expectation was wrong: centre 0 may have another dimension than the one
/// generated, and a network's queries are checked against `Rbf::dim`.
#[test]
fn rbf_first_centre_of_another_dimension() {
    replay(Target::Rbf, "first-centre-of-another-dimension");
}

/// The target's own expectation was wrong: with a caller's tolerance below rounding error
/// (`Tolerance::Absolute(1e-300)`), clamping twice may move by an ulp; idempotence is checked
/// with the default tolerance only.
#[test]
fn hull_tiny_tolerance_clamp_drift() {
    replay(Target::Hull, "tiny-tolerance-clamp-drift");
}

/// The target's own expectation was wrong (found by this replay): with
/// `Tolerance::Absolute(4.0)` on a triangle reaching y = -1e36, `contains` says yes while the
/// nearest point, rounded at that scale, lies 4.1 away; "inside clamps to itself" is checked
/// with the default tolerance only.
#[test]
fn hull_inside_but_clamped_far() {
    replay(Target::Hull, "inside-but-clamped-far");
}

/// Found by this replay: collinear points at ±1e300 overflowed a hull's span to NaN and a
/// query panicked in `f64::clamp`; such points are now `RegionError::CoordinateTooLarge`.
#[test]
fn hull_clamp_with_nan_bounds() {
    replay(Target::Hull, "clamp-with-nan-bounds");
}

/// Found by this replay, left open: in 4-D, Wolfe's nearest point is good to about 3e-8 of
/// the scale, above the 1e-9 tolerance, so clamping a clamped point moved it by 0.057 (the
/// bounding box spans ~2e6). The target checks idempotence exactly in 1-D and 2-D and to 1e-6
/// of the scale from 3-D on; this input stays within that.
#[test]
fn hull_wolfe_clamp_not_idempotent_4d() {
    replay(Target::Hull, "wolfe-clamp-not-idempotent-4d");
}

/// A finite query at `f64::MAX` in 4-D got a NaN distance from `try_nearest_point`; queries
/// beyond ±1e150 are now `RegionError::QueryTooLarge`.
#[test]
fn hull_query_distance_overflows() {
    replay(Target::Hull, "query-distance-overflows");
}
