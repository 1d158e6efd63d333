//! Property tests across the crates: the parameter a query uses lies in the chosen set's
//! region and clamping it again changes nothing, on models learned from random arm walks;
//! learning is deterministic; examples and model files round-trip byte-identically through the
//! command line's format code.
//!
//! The single-crate invariants live beside their code: RBF centre reproduction, cardinal
//! weights summing to 1 and affine reproduction in `crates/exsets-core/tests/rbf_properties.rs`;
//! hull and support-region clamping in `hull/convex.rs` and `hull/support.rs`; selection on
//! a fixed model in `select/model.rs`.

use std::path::Path;

use armsim::{Preset, WalkSpec};
use exsets_core::{
    ExampleSeq, LearnParams, LearnedSets, RegionRule, Session, SetModel, Synthesizer,
    learn_trajectory, learn_unordered, sets::Centres,
};
use exsets_format as format;
use proptest::prelude::*;

/// A random walk of `samples` hand positions through the paper's scene.
fn walk(seed: u64, samples: usize) -> ExampleSeq {
    Preset::Paper
        .scene()
        .random_walk(&WalkSpec {
            samples,
            seed,
            ..WalkSpec::default()
        })
        .expect("walk")
        .seq
}

fn validity(support: bool) -> RegionRule {
    if support {
        RegionRule::DEFAULT
    } else {
        RegionRule::ConvexHull
    }
}

fn learn(seq: &ExampleSeq, support: bool) -> LearnedSets {
    let params = LearnParams::new(1.0).with_validity(validity(support));
    learn_trajectory(seq, params).expect("learn")
}

/// The bytes the command line saves for `seq` and `learned`.
fn model_bytes(seq: &ExampleSeq, learned: &LearnedSets) -> Vec<u8> {
    format::model_to_vec(&format::records_of(seq, None), seq.parts(), learned).expect("serialize")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn the_parameter_used_lies_in_the_chosen_region_and_clamping_is_idempotent(
        seed in 0u64..10_000,
        support in any::<bool>(),
        queries in prop::collection::vec((-40.0..300.0_f64, -40.0..300.0_f64), 1..24),
    ) {
        let seq = walk(seed, 250);
        let learned = learn(&seq, support);
        prop_assume!(!learned.sets().is_empty());
        let model = SetModel::new(&seq, &learned).expect("model");
        let mut session = Session::new(&model);
        for (x, y) in queries {
            let q = [x, y];
            let stepped = session.synthesize(&q).expect("query");
            prop_assert!(!stepped.from_nearest, "a session answered {q:?} from the nearest examples");
            for out in [model.synthesize(&q).expect("query"), stepped] {
                let set = out.set.expect("a set answers");
                // Clamping goes to a region, never to a margin; the nearest examples'
                // network answers a stateless query outside its set's region (in its margin,
                // or beyond every margin, when no set covers it), at the query.
                let inside = if out.clamped {
                    model.region(set).contains(&out.param_used)
                } else if out.from_nearest {
                    let covered = (0..model.set_count()).any(|i| model.covers(i, &q));
                    !model.region(set).contains(&q) && (model.covers(set, &q) || !covered)
                } else {
                    model.covers(set, &out.param_used)
                };
                prop_assert!(inside, "{q:?} → {:?} is outside set {set}'s region", out.param_used);
                prop_assert_eq!(out.clamped, out.clamp_distance > 0.0);
                if !out.clamped {
                    prop_assert_eq!(&out.param_used[..], &q[..]);
                }
                // Clamping the clamped parameter again: nothing moves.
                let again = model.synthesize(&out.param_used).expect("query");
                prop_assert!(!again.clamped, "{:?} clamped again to {:?}", out.param_used, again.param_used);
                prop_assert_eq!(&again.param_used, &out.param_used);
            }
        }
    }

    #[test]
    fn learning_is_deterministic(
        seed in 0u64..10_000,
        support in any::<bool>(),
        unordered in any::<bool>(),
        all_members in any::<bool>(),
    ) {
        let seq = walk(seed, 160);
        // Validated regions take hull centres only (they interpolate from all members anyway).
        let centres = if all_members && !support { Centres::AllMembers } else { Centres::HullMembers };
        let params = LearnParams::new(1.0).with_validity(validity(support)).with_centres(centres);
        let run = || if unordered {
            learn_unordered(&seq, params.clone())
        } else {
            learn_trajectory(&seq, params.clone())
        }.expect("learn");
        let (a, b) = (run(), run());
        prop_assert_eq!(a.sets().len(), b.sets().len());
        for (s, t) in a.sets().iter().zip(b.sets()) {
            prop_assert_eq!(s.members(), t.members());
            prop_assert_eq!(s.hull_members(), t.hull_members());
            prop_assert_eq!(s.interior_error().to_bits(), t.interior_error().to_bits());
        }
        prop_assert_eq!(a.diagnostics(), b.diagnostics());
        prop_assert!(model_bytes(&seq, &a) == model_bytes(&seq, &b), "serialized models differ");
    }

    #[test]
    fn model_files_round_trip_byte_identically(seed in 0u64..10_000, support in any::<bool>()) {
        let seq = walk(seed, 200);
        let learned = learn(&seq, support);
        prop_assume!(!learned.sets().is_empty());
        let saved = model_bytes(&seq, &learned);
        let text = String::from_utf8(saved.clone()).expect("utf-8");
        let loaded = format::Load::new().model_from_str(Path::new("model.json"), &text).expect("load");
        let again = format::model_to_vec(
            &format::records_of(&loaded.seq, None),
            loaded.seq.parts(),
            &loaded.learned,
        )
            .expect("serialize");
        prop_assert!(saved == again, "save → load → save changed the model file");
    }
}

/// Any finite `f64`, edge cases included (signed zeros, subnormals, extremes).
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        -1e3..1e3_f64,
    ]
}

/// Any finite `f64` within ±`limit`, its edges included: an examples file holds parameter
/// components within ±[`ExampleSeq::MAX_PARAM_MAGNITUDE`] and contour coordinates within
/// ±[`ExampleSeq::MAX_SHAPE_MAGNITUDE`].
fn any_within(limit: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        any_finite().prop_filter("within the limit", move |v| v.abs() <= limit),
        Just(limit),
        Just(-limit),
    ]
}

/// Example records: 1–8 examples of one parameter dimension (1–4) and point count (1–6).
fn records() -> impl Strategy<Value = Vec<format::ExampleRecord>> {
    (1usize..=4, 1usize..=6, 1usize..=8).prop_flat_map(|(dim, points, n)| {
        prop::collection::vec(
            (
                prop::collection::vec(any_within(ExampleSeq::MAX_PARAM_MAGNITUDE), dim),
                prop::collection::vec(
                    [
                        any_within(ExampleSeq::MAX_SHAPE_MAGNITUDE),
                        any_within(ExampleSeq::MAX_SHAPE_MAGNITUDE),
                    ],
                    points,
                ),
            )
                .prop_map(|(param, shape)| format::ExampleRecord {
                    param,
                    shape,
                    image: None,
                }),
            n,
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn examples_files_round_trip_byte_identically(records in records()) {
        let path = Path::new("examples.json");
        // Shapes of six points or more are split into two parts (a version 2 file).
        let points = records[0].shape.len();
        let parts = if points >= 6 { vec![3, points - 3] } else { vec![points] };
        let saved = format::examples_to_vec(&records, &parts).expect("serialize");
        let loaded = format::Load::new().examples_from_str(path, std::str::from_utf8(&saved).expect("utf-8"))
            .expect("load");
        // Exactly the values written, signed zeros included.
        for (a, b) in loaded.records.iter().zip(&records) {
            prop_assert!(a.param.iter().zip(&b.param).all(|(x, y)| x.to_bits() == y.to_bits()));
            prop_assert!(a.shape.iter().flatten().zip(b.shape.iter().flatten()).all(|(x, y)| x.to_bits() == y.to_bits()));
        }
        prop_assert_eq!(loaded.seq.parts(), parts.as_slice());
        let again = format::examples_to_vec(&loaded.records, loaded.seq.parts()).expect("serialize");
        prop_assert!(saved == again, "save → load → save changed the examples file");
    }
}
