//! Query-time selection on a paper-scale arm model (the query benchmark's): the indexed
//! regions and the pruned search across sets give the answers of a brute-force search over
//! every set, and a query allocates nothing once its output buffers fit.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use armsim::{GridSpec, Preset, Scene, WalkSpec};
use exsets_core::{
    ExampleSeq, LearnParams, LearnedSets, RegionRule, SetModel, Synthesis, Synthesizer,
    learn_trajectory, sets::Seeds,
};

thread_local! {
    /// Allocations made by this thread (tests run on several threads at once).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting each thread's allocations.
struct Counting;

#[expect(
    unsafe_code,
    reason = "counting allocations needs a GlobalAlloc, an unsafe trait; it only forwards"
)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged; the caller upholds `alloc`'s contract.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this allocator, with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: as `dealloc`, and the caller upholds `realloc`'s contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// The query benchmark's model: a 400-sample walk of the paper scene, about 27 sets.
fn model(scene: &Scene, validity: RegionRule) -> (ExampleSeq, LearnedSets, SetModel) {
    let examples = scene
        .random_walk(&WalkSpec {
            samples: 400,
            ..WalkSpec::default()
        })
        .expect("walk")
        .seq;
    let params = LearnParams::new(2.0)
        .with_seeds(Seeds::Every(8))
        .with_validity(validity);
    let learned = learn_trajectory(&examples, params).expect("learn");
    let model = SetModel::new(&examples, &learned).expect("model");
    (examples, learned, model)
}

/// The benchmark's 32 × 32 grid of valid parameters, plus a deterministic scatter over a
/// box twice the grid's size (far outside every region).
fn queries(scene: &Scene) -> Vec<Vec<f64>> {
    let mut qs = scene.grid(&GridSpec::default()).expect("grid").params();
    let (lo, hi) = qs.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), q| {
            (
                [lo[0].min(q[0]), lo[1].min(q[1])],
                [hi[0].max(q[0]), hi[1].max(q[1])],
            )
        },
    );
    let mut s = 7u64;
    let mut unit = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 0.5
    };
    for _ in 0..400 {
        qs.push(vec![
            lo[0] + unit() * (hi[0] - lo[0]),
            lo[1] + unit() * (hi[1] - lo[1]),
        ]);
    }
    qs
}

/// The paper's rule by brute force: among the regions that contain `q`, the closest median
/// (lowest index on a tie); else the nearest point of any region (lowest index on a tie).
fn brute_force(learned: &LearnedSets, model: &SetModel, q: &[f64]) -> (usize, Vec<f64>, f64) {
    let median_d2 = |i: usize| -> f64 {
        let m = learned.sets()[i].median_param();
        m.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum()
    };
    let mut inside: Option<(usize, f64)> = None;
    for i in 0..model.set_count() {
        if model.covers(i, q) && inside.is_none_or(|(_, d)| median_d2(i) < d) {
            inside = Some((i, median_d2(i)));
        }
    }
    if let Some((i, _)) = inside {
        return (i, q.to_vec(), 0.0);
    }
    let mut best: Option<(usize, Vec<f64>, f64)> = None;
    for i in 0..model.set_count() {
        let (p, d) = model.region(i).try_nearest_point(q).expect("query");
        if best.as_ref().is_none_or(|b| d < b.2) {
            best = Some((i, p, d));
        }
    }
    best.expect("a model has sets")
}

#[test]
fn selection_equals_the_brute_force_search_over_every_set() {
    let scene = Preset::Paper.scene();
    let qs = queries(&scene);
    for validity in [
        RegionRule::Validated,
        RegionRule::Support { max_edge: 12.0 },
        RegionRule::ConvexHull,
    ] {
        let (_, learned, model) = model(&scene, validity);
        assert!(model.set_count() > 10, "{} sets", model.set_count());
        let (mut outside, mut beyond) = (0, 0);
        for q in &qs {
            let s = model.synthesize(q).expect("query");
            let (set, param, distance) = brute_force(&learned, &model, q);
            assert_eq!(s.set, Some(set), "{validity:?} {q:?}");
            // A clamp target the set does not vouch for within ε moves towards the set's
            // nearest centre, inside its region (SetModel's clamping); every other answer
            // is the brute-force one.
            let epsilon = learned.params().epsilon;
            if !s.clamped && distance > 0.0 {
                // Outside every region, answered where it is: where the figure the set draws
                // keeps what every example keeps (validated sets only).
                beyond += 1;
                assert_eq!(validity, RegionRule::Validated, "{q:?}");
                assert_eq!(&s.param_used, q, "{validity:?} {q:?}");
                assert_eq!(s.clamp_distance, 0.0, "{validity:?} {q:?}");
            } else if s.clamped && model.bound_at(set, &param) > epsilon {
                assert!(
                    model.region(set).contains(&s.param_used),
                    "{validity:?} {q:?}"
                );
                assert!(s.clamp_distance >= distance, "{validity:?} {q:?}");
            } else {
                assert_eq!(s.param_used, param, "{validity:?} {q:?}");
                assert_eq!(s.clamp_distance, distance, "{validity:?} {q:?}");
            }
            outside += usize::from(distance > 0.0);
        }
        // Most queries lie outside every region: the clamping search is what is tested.
        assert!(outside * 2 > qs.len(), "{outside} of {} outside", qs.len());
        // ...and, for validated sets of the arm, whose links keep their sizes, some of those
        // are answered where they are.
        assert_eq!(
            beyond > 0,
            validity == RegionRule::Validated,
            "{validity:?}: {beyond}"
        );
    }
}

#[test]
fn a_steady_state_query_allocates_nothing() {
    let scene = Preset::Paper.scene();
    let qs = queries(&scene);
    for validity in [
        RegionRule::Validated,
        RegionRule::Support { max_edge: 12.0 },
        RegionRule::ConvexHull,
    ] {
        let (_, _, model) = model(&scene, validity);
        // The counter counts: the allocating convenience call allocates its output.
        let before = allocations();
        let _ = model.synthesize(&qs[0]).expect("query");
        assert!(allocations() > before);
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        model.synthesize_into(&qs[0], &mut out).expect("query");
        let before = allocations();
        for q in &qs {
            model.synthesize_into(q, &mut out).expect("query");
        }
        assert_eq!(allocations() - before, 0, "{validity:?}");
    }
}

/// A walk of 600 steps in `[0, 10]³` and a figure of its 3-D parameter: a ring of 24 points
/// whose radius, squash and twist follow the three coordinates.
fn walk_3d() -> ExampleSeq {
    let mut p = [5.0_f64, 5.0, 5.0];
    let mut v = [0.3_f64, 0.0, 0.1];
    let examples = (0..600_u32)
        .map(|i| {
            // A deterministic wobble in place of a random generator.
            let t = f64::from(i);
            let push = [
                (0.37 * t).sin(),
                (0.23 * t + 1.0).sin(),
                (0.31 * t + 2.0).cos(),
            ];
            for k in 0..3 {
                v[k] = 0.9 * v[k] + 0.06 * push[k];
                if !(1.0..9.0).contains(&(p[k] + v[k])) {
                    v[k] = -v[k];
                }
                p[k] += v[k];
            }
            let shape = (0..24)
                .map(|j| {
                    let a = std::f64::consts::TAU * f64::from(j) / 24.0 + 0.2 * p[2];
                    glam::DVec2::new(
                        (10.0 + p[0]) * a.cos(),
                        (10.0 + p[0]) * (1.0 + 0.05 * p[1]) * a.sin(),
                    )
                })
                .collect();
            exsets_core::Example::new(p.to_vec(), shape)
        })
        .collect();
    ExampleSeq::new(examples).expect("examples")
}

/// 512 queries over a box wider than [`walk_3d`]'s: most are clamped, and their bounds
/// measure the lateral term in 3-D.
fn queries_3d() -> Vec<[f64; 3]> {
    (0..512_u32)
        .map(|i| {
            let c = |k: u32| -3.0 + 16.0 * f64::from((i >> (3 * k)) & 7) / 7.0;
            [c(0), c(1), c(2)]
        })
        .collect()
}

#[test]
fn every_three_dimensional_answer_carries_the_bound_at_the_parameter_it_used() {
    let examples = walk_3d();
    let params = LearnParams::new(0.05).with_seeds(Seeds::Every(8));
    let learned = learn_trajectory(&examples, params).expect("learn");
    let model = SetModel::new(&examples, &learned).expect("model");
    let (mut clamped, mut moved) = (0, 0);
    for q in queries_3d() {
        let s = model.synthesize(&q).expect("query");
        let set = s.set.expect("a set answers");
        let bound = s.bound.expect("an answer has a bound");
        // The whole bound, lateral term included, wherever the clamped point ended up.
        assert_eq!(bound, model.bound_at(set, &s.param_used), "{q:?}");
        assert!(
            bound.is_finite() && bound >= model.bound(set).floor(),
            "{q:?}"
        );
        if s.clamped {
            clamped += 1;
            // Moved towards a centre, the clamped point lies farther from the query than the
            // region's nearest point.
            let nearest = model.region(set).try_nearest_point(&q).expect("nearest").1;
            moved += usize::from(s.clamp_distance > nearest + 1e-9);
        }
    }
    assert!(
        clamped > 256 && moved > 0,
        "{clamped} clamped, {moved} moved"
    );
}

#[test]
fn a_steady_state_query_of_a_three_dimensional_parameter_allocates_nothing() {
    let examples = walk_3d();
    let qs = queries_3d();
    for validity in [RegionRule::Validated, RegionRule::Support { max_edge: 1.5 }] {
        let params = LearnParams::new(0.05)
            .with_seeds(Seeds::Every(8))
            .with_validity(validity);
        let learned = learn_trajectory(&examples, params).expect("learn");
        let model = SetModel::new(&examples, &learned).expect("model");
        assert!(model.set_count() > 1, "{validity:?}");
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        model.synthesize_into(&qs[0], &mut out).expect("query");
        let (before, mut clamped) = (allocations(), 0);
        for q in &qs {
            model.synthesize_into(q, &mut out).expect("query");
            clamped += usize::from(out.clamped);
        }
        assert_eq!(allocations() - before, 0, "{validity:?}");
        assert!(clamped * 2 > qs.len(), "{clamped} of {} clamped", qs.len());
    }
}
