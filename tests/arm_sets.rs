//! End to end on the arm world: example sets learned on a realistic trajectory synthesize
//! physically valid arms where one global network does not.

use armsim::{GridSpec, Preset, Scene, WalkSpec};
use exsets_core::{
    LearnParams, RegionRule, Session, SetModel, Synthesizer, TransitionReason,
    baseline::GlobalRbf,
    learn_trajectory,
    rbf::{Kernel, RbfParams, Tail},
};

fn walk(scene: &Scene, samples: usize) -> exsets_core::ExampleSeq {
    scene
        .random_walk(&WalkSpec {
            samples,
            ..WalkSpec::default()
        })
        .expect("walk")
        .seq
}

fn grid(scene: &Scene) -> Vec<Vec<f64>> {
    let grid = scene
        .grid(&GridSpec {
            columns: 30,
            rows: 30,
            ..GridSpec::default()
        })
        .expect("grid");
    grid.seq
        .examples()
        .iter()
        .map(|e| e.param.clone())
        .collect()
}

fn invalid_fraction(scene: &Scene, s: &dyn Synthesizer, queries: &[Vec<f64>]) -> f64 {
    let invalid = queries
        .iter()
        .filter(|q| {
            let out = s.synthesize(q).expect("query");
            !scene.validity(&out.shape).expect("validity").is_valid
        })
        .count();
    invalid as f64 / queries.len() as f64
}

#[test]
fn support_following_sets_beat_the_global_network_on_the_paper_scene() {
    let scene = Preset::Paper.scene();
    let examples = walk(&scene, 2000);
    let queries = grid(&scene);
    // The defaults: support-following regions, linear kernel with an affine tail.
    let learned = learn_trajectory(&examples, LearnParams::new(1.0)).expect("learn");
    assert!(learned.sets().len() > 10, "{} sets", learned.sets().len());
    let model = SetModel::new(&examples, &learned).expect("model");
    let global = GlobalRbf::new(
        &examples,
        &RbfParams::new(Kernel::Linear).with_tail(Tail::Affine),
    )
    .expect("global");
    let sets = invalid_fraction(&scene, &model, &queries);
    let single = invalid_fraction(&scene, &global, &queries);
    assert!(single > 0.08, "global network invalid fraction {single}");
    assert!(sets < 0.25 * single, "sets {sets} vs global {single}");
}

#[test]
fn the_paper_criterion_keeps_every_learned_example_within_epsilon() {
    let scene = Preset::Paper.scene();
    let examples = walk(&scene, 600);
    let epsilon = 1.0;
    let params = LearnParams::new(epsilon).with_validity(RegionRule::ConvexHull);
    let learned = learn_trajectory(&examples, params).expect("learn");
    assert!(!learned.sets().is_empty());
    for set in learned.sets() {
        assert!(set.interior_error() < epsilon);
        assert!(set.hull_members().len() < set.members().len());
    }
    let report = learned.report(&examples, 0);
    assert!(report.compression < 1.0);
    assert!(report.covered_examples > examples.len() / 2, "{report:?}");
}

#[test]
fn dragging_across_the_elbow_boundary_logs_transitions_between_adjacent_sets() {
    let scene = Preset::Paper.scene();
    let examples = walk(&scene, 2000);
    let params = LearnParams::new(1.0).with_validity(RegionRule::Support { max_edge: 12.0 });
    let learned = learn_trajectory(&examples, params).expect("learn");
    let model = SetModel::new(&examples, &learned).expect("model");
    // The paper's session: no jump, however long or far the answer is clamped.
    let mut session = Session::new(&model)
        .with_patience(u32::MAX)
        .with_lag(f64::INFINITY);
    // Replay the trajectory itself as the drag path: every query lies in some set's region.
    for ex in examples.examples().iter().take(800) {
        let out = session.synthesize(&ex.param).expect("query");
        let set = out.set.expect("a set answers");
        assert!(model.covers(set, &out.param_used));
    }
    let events = session.events();
    assert!(events.len() > 3, "{} transitions", events.len());
    assert_eq!(events[0].reason, TransitionReason::Initial);
    for t in &events[1..] {
        let from = t.from.expect("after the first, every change has an origin");
        assert!(
            model.adjacent(from).contains(&t.to),
            "{t:?} is not between adjacent sets"
        );
        assert_ne!(t.reason, TransitionReason::Jump);
    }
}

/// The regression: `exsets gen --samples 250 --seed 630` (and 689, 984, 1393, 1508, …) wrote
/// walks with a repeated hand position, which learning refused with `DuplicateParam`. Repeats
/// are data now: of the generator's seeds 0–2,000, every walk that repeats a hand position
/// learns, and so does every 100th walk (learning all 2,001 would take two minutes here).
#[test]
fn every_generator_seed_learns_its_walk() {
    let scene = Preset::Paper.scene();
    let mut repeating = Vec::new();
    for seed in 0..=2000 {
        let seq = scene
            .random_walk(&WalkSpec {
                samples: 250,
                seed,
                ..WalkSpec::default()
            })
            .expect("walk")
            .seq;
        let mut params: Vec<&[f64]> = seq.examples().iter().map(|e| e.param.as_slice()).collect();
        params.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        let repeats = params.windows(2).any(|w| w[0] == w[1]);
        if !repeats && seed % 100 != 0 {
            continue;
        }
        let learned = learn_trajectory(&seq, LearnParams::new(1.0))
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert_eq!(learned.example_count(), seq.len(), "seed {seed}");
        assert_eq!(
            learned.diagnostics().duplicates_merged > 0,
            repeats,
            "seed {seed}"
        );
        if repeats {
            repeating.push(seed);
        }
    }
    for seed in [630, 689, 984, 1393, 1508] {
        assert!(repeating.contains(&seed), "seed {seed}: {repeating:?}");
    }
}

/// How `answer` fared along `walk`, one example a frame: the shares of frames clamped,
/// answered (a valid arm whose hand is within 1.5 px of the query) and invalid, and the elbow
/// flips of the answers.
fn stepped(
    scene: &Scene,
    walk: &armsim::Trajectory,
    mut answer: impl FnMut(&[f64]) -> exsets_core::Synthesis,
) -> (f64, f64, f64, usize) {
    let (mut clamped, mut answered, mut invalid) = (0_usize, 0_usize, 0_usize);
    let (mut flips, mut last) = (0_usize, None);
    for e in walk.seq.examples() {
        let s = answer(&e.param);
        // Not answered by a set at the query: clamped, or (stateless only) answered by the
        // network on the examples nearest it, which a session never takes.
        clamped += usize::from(s.clamped || s.from_nearest);
        let v = scene.validity(&s.shape).expect("validity");
        let hand = glam::DVec2::new(e.param[0], e.param[1]);
        let reached = scene.arm().forward(&v.fitted).hand.distance(hand) <= 1.5;
        answered += usize::from(v.is_valid && reached);
        invalid += usize::from(!v.is_valid);
        flips += usize::from(last.is_some_and(|l| l != v.fitted_elbow));
        last = Some(v.fitted_elbow);
    }
    let n = walk.seq.len() as f64;
    (
        clamped as f64 / n,
        answered as f64 / n,
        invalid as f64 / n,
        flips,
    )
}

#[test]
fn a_session_stepped_along_the_walk_keeps_up_with_stateless_queries() {
    // One example a frame along the examples' own walk is a fast drag (about one example
    // spacing a frame). The patience alone let the answer trail the hand, clamped, for up to
    // 30 frames at each handover the adjacency graph does not offer; the lag bound hands over
    // once the answer is more than a spacing behind. Its default was chosen on the paper walk;
    // the long forearm and the sparse walk are the benchmark's held-out scenes.
    let long_forearm = {
        let mut spec = Preset::Paper.spec();
        spec.arm = armsim::ArmSpec {
            base: glam::DVec2::new(96.0, 120.0),
            upper_len: 56.0,
            fore_len: 70.0,
            upper_width: 15.0,
            fore_width: 12.0,
        };
        spec.obstacles = vec![armsim::Obstacle::Rect {
            center: glam::DVec2::new(120.0, 196.0),
            half_size: glam::DVec2::new(22.0, 10.0),
            angle_rad: 0.25,
        }];
        spec.check().expect("scene")
    };
    let cases = [
        ("paper walk", Preset::Paper.scene(), 400, 5, 3.0),
        ("long forearm walk", long_forearm, 1200, 3, 4.0),
        (
            "cluttered sparse walk",
            Preset::Cluttered.scene(),
            240,
            5,
            8.0,
        ),
    ];
    for (name, scene, samples, seed, step_px) in cases {
        let walk = scene
            .random_walk(&WalkSpec {
                samples,
                seed,
                step_px,
                ..WalkSpec::default()
            })
            .expect("walk");
        let examples = &walk.seq;
        let learned = learn_trajectory(examples, LearnParams::new(1.0)).expect("learn");
        let model = SetModel::new(examples, &learned).expect("model");
        let (stateless, stateless_answered, stateless_invalid, _) =
            stepped(&scene, &walk, |q| model.synthesize(q).expect("query"));
        let mut session = Session::new(&model);
        let (bounded, answered, invalid, flips) =
            stepped(&scene, &walk, |q| session.synthesize(q).expect("query"));
        let mut patient = Session::new(&model).with_lag(f64::INFINITY);
        let (patient, patient_answered, patient_invalid, patient_flips) =
            stepped(&scene, &walk, |q| patient.synthesize(q).expect("query"));
        let truth_flips = walk.elbows.windows(2).filter(|w| w[0] != w[1]).count();
        let pc = |v: f64| 100.0 * v;
        println!(
            "{name}: clamped / answered / invalid: session {:.1} / {:.1} / {:.1} % (elbow flips \
             {flips}), patience alone {:.1} / {:.1} / {:.1} % ({patient_flips}), stateless \
             {:.1} / {:.1} / {:.1} %; the true arm flips {truth_flips} times",
            pc(bounded),
            pc(answered),
            pc(invalid),
            pc(patient),
            pc(patient_answered),
            pc(patient_invalid),
            pc(stateless),
            pc(stateless_answered),
            pc(stateless_invalid)
        );
        assert!(
            bounded <= stateless + 0.02,
            "{name}: {bounded} against {stateless}"
        );
        assert!(
            patient > bounded + 0.2,
            "{name}: the patience alone {patient}"
        );
        // Handing over sooner does not flip the arm more often than the walk itself does.
        assert!(
            flips <= truth_flips,
            "{name}: {flips} flips, {truth_flips} in the walk"
        );
    }
}

/// The default on trajectories unlike every scene its constants were chosen on (sparse walks
/// and a sparse self-crossing curve, with their own seeds): it stays valid on every query of
/// the workspace's grid, clamped or not, and still answers where the examples are.
#[test]
fn the_default_stays_valid_on_sparse_trajectories_it_was_not_tuned_on() {
    for preset in [Preset::Paper, Preset::Cluttered] {
        let scene = preset.scene();
        let queries = grid(&scene);
        let sparse_walk = scene
            .random_walk(&WalkSpec {
                samples: 200,
                seed: 33,
                step_px: 10.0,
                ..WalkSpec::default()
            })
            .expect("walk");
        let crossing = scene
            .lissajous(&armsim::LissajousSpec {
                samples: 250,
                frequency: [4, 3],
                ..armsim::LissajousSpec::default()
            })
            .expect("curve");
        for (name, t) in [("sparse walk", sparse_walk), ("4:3 curve", crossing)] {
            let learned = learn_trajectory(&t.seq, LearnParams::new(1.0)).expect("learn");
            let model = SetModel::new(&t.seq, &learned).expect("model");
            let step = t.seq.median_step();
            let (mut near, mut answered_near, mut invalid) = (0_usize, 0_usize, 0_usize);
            for q in &queries {
                let s = model.synthesize(q).expect("query");
                let v = scene.validity(&s.shape).expect("validity");
                let hand = glam::DVec2::new(q[0], q[1]);
                let reached = scene.arm().forward(&v.fitted).hand.distance(hand) <= 1.5;
                invalid += usize::from(!v.is_valid);
                // Within a step of an example, the examples confirm the query.
                let confirmed = t
                    .seq
                    .examples()
                    .iter()
                    .any(|e| glam::DVec2::new(e.param[0], e.param[1]).distance(hand) <= step);
                near += usize::from(confirmed);
                answered_near += usize::from(confirmed && v.is_valid && reached);
            }
            let invalid = invalid as f64 / queries.len() as f64;
            let answered_near = answered_near as f64 / near as f64;
            println!(
                "{preset:?}, {name}: {near} near, answered {answered_near:.3}, invalid {invalid:.4}"
            );
            assert!(invalid <= 0.005, "{preset:?}, {name}: invalid {invalid}");
            assert!(
                answered_near >= 1.0 / 3.0,
                "{preset:?}, {name}: answered {answered_near} within a step"
            );
        }
    }
}
