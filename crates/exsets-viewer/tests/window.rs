//! The window driven headless through egui_kittest (no GPU): pointer drags on the canvas,
//! arrow keys, the side panel's controls (learning in the background, playback, export), and
//! the accessibility check (every widget labelled).

mod common;

use std::time::Duration;

use armsim::Preset;
use egui::{Key, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use exsets_core::{LearnParams, Synthesizer, TransitionReason, select::DEFAULT_PATIENCE};
use exsets_viewer::{
    FIGURE_LABEL, LearnConfig, PLANE_LABEL, PathKind, Source, ViewerApp, ViewerState,
};
use glam::DVec2;

const CANVAS: &str = "arm view: drag the hand";

fn harness_for(app: ViewerApp) -> Harness<'static, ViewerApp> {
    Harness::builder()
        .with_size([1000.0, 760.0])
        .build_ui_state(|ui, app: &mut ViewerApp| app.show(ui), app)
}

fn harness() -> Harness<'static, ViewerApp> {
    let state = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 600, 1).expect("learn");
    let mut h = harness_for(ViewerApp::new(state));
    h.run();
    h
}

fn viewer<'a>(h: &'a Harness<'_, ViewerApp>) -> &'a ViewerState {
    h.state().state.as_ref().expect("a learned state")
}

/// Steps the window until its learning job is done (a guard against a hung job, not a
/// timing check: learning takes well under a second here).
fn until_learned(h: &mut Harness<'_, ViewerApp>) {
    for _ in 0..2000 {
        h.step();
        if h.state().job.is_none() && h.state().state.is_some() {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("learning did not finish: {:?}", h.state().last_error);
}

/// Steps the window until its job is done, successfully or not (a hang guard as above).
fn until_done(h: &mut Harness<'_, ViewerApp>) {
    for _ in 0..2000 {
        h.step();
        if h.state().job.is_none() {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("the job did not finish");
}

/// Scene pixels → screen points on the harness's canvas.
fn to_screen(h: &Harness<'_, ViewerApp>, p: DVec2) -> Pos2 {
    let rect = h.get_by_label(CANVAS).rect();
    let (w, _) = viewer(h).scene().expect("arm").size();
    let s = rect.width() / w as f32;
    rect.min + egui::vec2(p.x as f32, p.y as f32) * s
}

/// Clicks the panel's widget `label`, scrolled into view first: the settings scroll above
/// the panel's foot.
fn click_label(h: &mut Harness<'_, ViewerApp>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run();
    h.get_by_label(label).click();
}

fn click_canvas(h: &mut Harness<'_, ViewerApp>, p: DVec2) {
    let p = to_screen(h, p);
    press(h, p);
}

#[test]
fn dragging_across_the_canvas_hands_over_between_sets() {
    let mut h = harness();
    assert!(viewer(&h).frame().is_none());
    let path: Vec<DVec2> = viewer(&h).hands().take(300).collect();
    let screen: Vec<Pos2> = path.iter().map(|&p| to_screen(&h, p)).collect();
    h.hover_at(screen[0]);
    h.drag_at(screen[0]);
    h.step();
    let first = viewer(&h).active_set();
    assert!(first.is_some(), "the press alone answers the hand");
    let mut seen = std::collections::BTreeSet::new();
    // Per step: the true arm at the hand, the frame's set, validity, whether the answer lies
    // in the set's region, and the last logged transition.
    let mut steps = Vec::new();
    for (&p, &hand) in screen[1..].iter().zip(&path[1..]) {
        h.hover_at(p);
        h.step();
        let v = viewer(&h);
        seen.extend(v.active_set());
        let truth = v
            .scene()
            .expect("arm")
            .truth(hand)
            .expect("examples are reachable");
        let f = v.frame().expect("a frame");
        let last = v.transitions().last().copied();
        let valid = f.score.expect("an arm is judged").valid;
        let set = f.synthesis.set.expect("a set");
        let within = v.model().covers(set, &f.synthesis.param_used);
        steps.push((truth, f.synthesis.set, valid, within, last));
    }
    // Where the obstacle flips the arm between elbow-up and elbow-down its appearance jumps
    // (near full reach the two poses meet and the switch is smooth). No set spans the jump and
    // sets on its two sides are not adjacent (paper §4: adjacency needs close appearance), so
    // the session keeps its set, clamped into its region — a valid arm, never a blend of the
    // two — until a logged transition hands over: to an adjacent set, or a jump once the
    // patience ran out or the answer lagged more than an example spacing behind. (Where both
    // configurations are valid the session may already be on the other side's set, which
    // then answers inside its region.)
    let rms = |a: &[DVec2], b: &[DVec2]| {
        (a.iter()
            .zip(b)
            .map(|(p, q)| p.distance_squared(*q))
            .sum::<f64>()
            / a.len() as f64)
            .sqrt()
    };
    let jumps: Vec<usize> = (1..steps.len())
        .filter(|&i| {
            let (a, b) = (&steps[i - 1].0, &steps[i].0);
            a.elbow != b.elbow && rms(&a.contour, &b.contour) > 10.0
        })
        .collect();
    assert!(!jumps.is_empty(), "the path crosses the elbow boundary");
    // Jumps too close to the path's end may still be waiting for the handover.
    let patience = DEFAULT_PATIENCE as usize;
    let settled = steps.len().saturating_sub(patience + 2);
    for &i in jumps.iter().filter(|&&i| i < settled) {
        let before = steps[i - 1].1.expect("a set");
        let handover = (i..steps.len())
            .find(|&k| steps[k].1 != Some(before))
            .filter(|&k| k <= i + patience + 1)
            .unwrap_or_else(|| {
                panic!("step {i}: set {before} did not hand over within the patience")
            });
        for (k, step) in steps.iter().enumerate().take(handover).skip(i) {
            assert!(step.2, "step {k}: an invalid arm after the jump");
            assert!(step.3, "step {k}: set {before} answers beyond its region");
        }
        let t = steps[handover].4.expect("a logged transition");
        assert_eq!((t.from, Some(t.to)), (Some(before), steps[handover].1));
        if t.reason != TransitionReason::Jump {
            assert!(
                viewer(&h).model().adjacent(before).contains(&t.to),
                "step {handover}: {t:?} to a set not adjacent to {before}"
            );
        }
    }
    let last = *screen.last().unwrap();
    h.drop_at(last);
    h.run();
    let f = viewer(&h).frame().unwrap();
    // One screen point is 256 / canvas-width scene pixels; the press is quantised to f32.
    let end = *path.last().unwrap();
    assert!((f.hand - end).length() < 1e-3, "{:?} vs {end:?}", f.hand);
    assert!(seen.len() > 1, "the drag visited sets {seen:?}");
    let log: Vec<_> = viewer(&h).transitions().collect();
    assert!(log.len() >= 2, "{log:?}");
    assert_eq!(log[0].reason, TransitionReason::Initial);
    assert!(h.state().last_error.is_none());
}

/// The examples' hull (of their first two parameters) shrunk to 80 % about its centroid,
/// walked `step` a frame.
fn hull_loop(v: &ViewerState, step: f64) -> Vec<DVec2> {
    let params: Vec<[f64; 2]> = v.hands().map(|h| [h.x, h.y]).collect();
    let hull = exsets_core::region::Hull::try_new(&params).expect("hull");
    let corners: Vec<DVec2> = hull
        .vertices()
        .iter()
        .map(|&i| DVec2::from(params[i]))
        .collect();
    let centroid = corners.iter().copied().sum::<DVec2>() / corners.len() as f64;
    let corners: Vec<DVec2> = corners
        .iter()
        .map(|&c| centroid + 0.8 * (c - centroid))
        .collect();
    let mut path = Vec::new();
    for (k, &a) in corners.iter().enumerate() {
        let b = corners[(k + 1) % corners.len()];
        let n = (a.distance(b) / step).ceil().max(1.0) as usize;
        path.extend((0..n).map(|j| a.lerp(b, j as f64 / n as f64)));
    }
    path.push(corners[0]);
    for p in &path {
        assert!(
            hull.contains(&[p.x, p.y]),
            "{p:?} is outside the examples' hull"
        );
    }
    path
}

/// Whether `shape` is answered at `hand`: a valid arm whose hand (of the nearest valid arm)
/// lies within 1.5 px of it — the benchmark's reach metric.
fn answered(scene: &armsim::Scene, shape: &[DVec2], hand: DVec2) -> bool {
    let v = scene.validity(shape).expect("a scorable contour");
    v.is_valid && scene.arm().forward(&v.fitted).hand.distance(hand) <= 1.5
}

#[test]
fn a_dragged_loop_through_the_examples_is_answered_as_often_as_stateless_queries() {
    // The session keeps its set while the hand stays in the set's region and hands over to
    // adjacent sets, clamping meanwhile: along a loop through the examples' hull that must cost
    // little reach against answering every point afresh (the regression: a session whose hand
    // left every region stayed clamped to its set for ever).
    let mut h = harness();
    // The examples' hull shrunk to 80 % about its centroid, walked 1 px a frame.
    let path = hull_loop(viewer(&h), 1.0);
    let arm = viewer(&h).scene().expect("arm").arm();
    for p in &path {
        assert!(arm.can_reach(*p), "{p:?} is out of reach");
    }
    let screen: Vec<Pos2> = path.iter().map(|&p| to_screen(&h, p)).collect();
    h.hover_at(screen[0]);
    h.drag_at(screen[0]);
    h.step();
    let (mut session, mut stateless) = (0_usize, 0_usize);
    for &p in &screen[1..] {
        h.hover_at(p);
        h.step();
        let v = viewer(&h);
        let f = v.frame().expect("a frame");
        let q = [f.hand.x, f.hand.y];
        session += usize::from(answered(
            v.scene().expect("arm"),
            &f.synthesis.shape,
            f.hand,
        ));
        let fresh = v.model().synthesize(&q).expect("query");
        // A session never takes the nearest examples' network's answers. A stateless query
        // takes them first in a margin, where a session answers from the set, and beyond the
        // margins, where the sets' own networks stop: compared without the latter.
        let set_answers = !fresh.from_nearest
            || fresh
                .set
                .is_some_and(|s| v.model().covers(s, &fresh.param_used));
        stateless +=
            usize::from(set_answers && answered(v.scene().expect("arm"), &fresh.shape, f.hand));
    }
    h.drop_at(*screen.last().unwrap());
    h.run();
    let n = (screen.len() - 1) as f64;
    let (a, b) = (session as f64 / n, stateless as f64 / n);
    eprintln!("answered along the loop: session {a:.3}, stateless {b:.3} of {n} frames");
    assert!(b > 0.3, "stateless answers only {b:.3} of the loop");
    assert!(
        (a - b).abs() <= 0.05,
        "session {a:.3} against stateless {b:.3}"
    );
}

#[test]
fn arrow_keys_nudge_the_hand_by_one_pixel() {
    let mut h = harness();
    click_canvas(&mut h, DVec2::new(150.0, 120.0));
    let start = viewer(&h).frame().unwrap().hand;
    h.key_press(Key::ArrowRight);
    h.run();
    h.key_press(Key::ArrowDown);
    h.key_press(Key::ArrowDown);
    h.run();
    let hand = viewer(&h).frame().unwrap().hand;
    assert!(
        (hand - (start + DVec2::new(1.0, 2.0))).length() < 1e-9,
        "{hand:?} from {start:?}"
    );
}

#[test]
fn a_far_drag_is_clamped_and_the_panel_controls_work() {
    let mut h = harness();
    click_canvas(&mut h, DVec2::new(250.0, 10.0));
    let f = viewer(&h).frame().unwrap();
    assert!(f.synthesis.clamped && f.synthesis.clamp_distance > 0.0);
    assert!(h.query_by_label_contains("clamped by").is_some());
    // The answer's error bound is shown, with the value the session gave.
    let bound = f.synthesis.bound.expect("the sets' answer carries a bound");
    let label = if bound < 0.001 {
        "error bound: < 0.001".to_owned()
    } else {
        format!("error bound: {bound:.3}")
    };
    assert!(h.query_by_label_contains(&label).is_some(), "{label}");

    // The bound layer: off by default, on with its box, over the cells where a set answers.
    assert!(!h.state().options.show_bound);
    h.get_by_label("error bound").click();
    h.run();
    assert!(h.state().options.show_bound);
    let map = viewer(&h).bound_map();
    let cells = map.cells().count();
    let side = exsets_viewer::BOUND_MAP_SIDE;
    assert!(cells > 0 && cells < side * side, "{cells} cells");
    assert!(map.cells().all(|(_, _, b)| b.is_finite() && b >= 0.0));

    assert!(!h.state().options.show_adjacency);
    h.get_by_label("show adjacency").click();
    h.run();
    assert!(h.state().options.show_adjacency);
    h.get_by_label("show global RBF").click();
    h.run();
    assert!(!h.state().options.show_global);

    assert!(viewer(&h).active_set().is_some());
    h.get_by_label("reset session").click();
    h.run();
    assert_eq!(viewer(&h).active_set(), None);
}

#[test]
fn an_answer_beyond_the_regions_says_so_with_its_bound() {
    let mut h = harness();
    // Hands near the examples but outside every region and margin, where a set answers at
    // the query because the arm it draws keeps its links' sizes.
    let candidates: Vec<DVec2> = {
        let v = viewer(&h);
        let model = v.model();
        (0..60)
            .flat_map(|i| (0..60).map(move |j| DVec2::new(4.0 * f64::from(i), 4.0 * f64::from(j))))
            .filter(|p| {
                let s = model.synthesize(&[p.x, p.y]).expect("query");
                !s.clamped && s.set.is_some_and(|set| !model.covers(set, &[p.x, p.y]))
            })
            .collect()
    };
    assert!(
        candidates.len() > 10,
        "{} hands beyond the regions",
        candidates.len()
    );
    let mut shown = 0;
    for p in candidates.iter().step_by(candidates.len() / 10) {
        click_canvas(&mut h, *p);
        let f = viewer(&h).frame().unwrap();
        let set = f.synthesis.set.expect("a set answers");
        if f.synthesis.clamped || viewer(&h).model().covers(set, &f.synthesis.param_used) {
            continue;
        }
        assert_eq!(f.synthesis.param_used, vec![f.hand.x, f.hand.y]);
        assert!(
            h.query_by_label_contains("beyond the regions, the figure kept; error bound")
                .is_some()
        );
        shown += 1;
    }
    assert!(shown > 0, "no click was answered beyond the regions");
}

#[test]
fn the_window_learns_in_the_background_then_relearns_from_the_panel() {
    let config = LearnConfig {
        samples: 400,
        ..LearnConfig::default()
    };
    let mut h = harness_for(ViewerApp::learning(Source::Builtin(config)));
    h.step();
    assert!(h.state().job.is_some(), "learning starts on the first pass");
    until_learned(&mut h);
    let first = viewer(&h);
    // The walk skips hand positions the arm cannot reach.
    assert_eq!(first.config().samples, 400);
    assert!((300..=400).contains(&first.examples().len()));
    let sets = first.learned().sets().len();
    // The first model starts with the hand on its first example, textured.
    let frame = first.frame().expect("a first frame");
    let texture = frame.texture.as_ref().expect("a textured arm");
    let parts = first.images().expect("images").parts();
    assert_eq!(texture.parts.len(), 2, "upper arm and forearm");
    for (t, part) in texture.parts.iter().zip(parts) {
        let mesh = part.mesh();
        assert_eq!(t.vertices.len(), mesh.vertex_count());
        assert_eq!(t.image.dimensions(), mesh.frame().dimensions());
        assert!(
            t.image.pixels().iter().any(|p| p[3] == 255),
            "an opaque link"
        );
    }
    let hand = frame.hand;

    // A larger ε from the panel's draft: fewer, larger sets, the hand kept where it was.
    h.state_mut().draft.params.epsilon = 4.0;
    h.state_mut().draft.images = false;
    h.get_by_label("learn").click();
    h.step();
    assert!(h.state().job.is_some());
    until_learned(&mut h);
    let second = viewer(&h);
    assert_eq!(second.config().params.epsilon, 4.0);
    assert!(second.images().is_none());
    assert!(second.learned().sets().len() < sets);
    assert_eq!(second.frame().unwrap().hand, hand);
    assert!(
        h.state()
            .last_status
            .as_deref()
            .is_some_and(|s| s.starts_with("learned")),
        "{:?}",
        h.state().last_status
    );
}

#[test]
fn playback_moves_the_hand_until_the_user_takes_it() {
    let mut h = harness();
    h.state_mut().playback.kind = PathKind::Training;
    click_label(&mut h, "play");
    for _ in 0..30 {
        h.step();
    }
    assert!(h.state().playback.playing);
    let hand = viewer(&h).frame().unwrap().hand;
    let on_path = viewer(&h).hands().any(|p| (p - hand).length() < 1e-12);
    assert!(on_path, "the hand {hand:?} follows the training trajectory");
    assert!(h.state().playback.position > 20);
    // Taking the hand stops playback.
    click_canvas(&mut h, DVec2::new(150.0, 120.0));
    assert!(!h.state().playback.playing);
    let hand = viewer(&h).frame().unwrap().hand;
    assert!((hand - DVec2::new(150.0, 120.0)).length() < 1e-3);
}

#[test]
fn export_writes_a_png_or_says_why_not() {
    let dir = tempfile::tempdir().unwrap();
    let config = LearnConfig {
        samples: 400,
        ..LearnConfig::default()
    };
    let state = ViewerState::build(&config, &exsets_viewer::Progress::default()).unwrap();
    let mut h = harness_for(ViewerApp::new(state));
    h.run();
    // Nothing to export before the first frame.
    h.state_mut().export();
    assert!(
        h.state()
            .last_error
            .as_deref()
            .unwrap()
            .contains("drag the hand")
    );

    click_canvas(&mut h, DVec2::new(150.0, 120.0));
    let good = dir.path().join("frame.png");
    h.state_mut().export_path = good.display().to_string();
    click_label(&mut h, "export");
    h.run();
    click_label(&mut h, "export PNG");
    h.run();
    assert_eq!(h.state().last_error, None);
    let png = image::open(&good).unwrap().to_rgba8();
    assert_eq!(png.dimensions(), viewer(&h).scene().expect("arm").size());

    let bad = dir.path().join("no such dir").join("frame.png");
    h.state_mut().export_path = bad.display().to_string();
    click_label(&mut h, "export PNG");
    h.run();
    let err = h.state().last_error.clone().unwrap();
    assert!(err.contains("no such dir"), "{err}");
    assert!(!bad.exists());
    // Nothing but the good export was left in the directory (no temporary files).
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn opening_files_from_the_panel_shows_errors_and_keeps_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = harness();
    let sets = viewer(&h).learned().sets().len();
    let records = exsets_format::records_of(viewer(&h).examples(), None);
    let model = dir.path().join("model.json");
    exsets_format::save_model(
        &model,
        &records,
        viewer(&h).examples().parts(),
        viewer(&h).learned(),
    )
    .unwrap();
    let broken = dir.path().join("broken.json");
    std::fs::write(
        &broken,
        "{\"format\": \"exsets-model\", \"version\": 1, \"exam",
    )
    .unwrap();

    h.get_by_label("files").click();
    h.run();
    h.state_mut().open_path = broken.display().to_string();
    h.get_by_label("open file").click();
    h.step();
    until_done(&mut h);
    let err = h.state().last_error.clone().expect("an error");
    assert!(err.contains("broken.json"), "{err}");
    assert_eq!(viewer(&h).learned().sets().len(), sets, "the model is kept");

    h.state_mut().open_path = model.display().to_string();
    h.get_by_label("open file").click();
    h.step();
    until_done(&mut h);
    assert_eq!(h.state().last_error, None);
    assert_eq!(viewer(&h).learned().sets().len(), sets);
    assert!(h.query_by_label_contains("learned").is_some());
}

/// An opened model's panel shows the settings it was learned with (its ε, its example
/// count), not the defaults it was opened with, and says which file it shows.
#[test]
fn an_opened_models_panel_shows_its_own_settings() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Preset::Paper.scene();
    let walk = scene
        .random_walk(&armsim::WalkSpec {
            samples: 300,
            seed: 4,
            images: armsim::ImageMode::None,
            ..armsim::WalkSpec::default()
        })
        .unwrap();
    let learned = exsets_core::learn_trajectory(&walk.seq, LearnParams::new(2.5)).unwrap();
    let model = dir.path().join("mine-model.json");
    let records = exsets_format::records_of(&walk.seq, None);
    exsets_format::save_model(&model, &records, walk.seq.parts(), &learned).unwrap();
    let mut h = opened(&model);
    assert_eq!(h.state().draft.params.epsilon, 2.5);
    assert_eq!(h.state().draft.samples, walk.seq.len());
    assert!(
        h.query_by_label_contains("showing mine-model.json")
            .is_some()
    );
    // A built-in walk learned from the panel shows no file.
    h.get_by_label("learn").click();
    h.step();
    until_learned(&mut h);
    h.run();
    assert!(viewer(&h).file().is_none());
    assert!(
        h.query_by_label_contains("showing mine-model.json")
            .is_none()
    );
}

/// Opens `path` in a new window and waits for it to be learned.
fn opened(path: &std::path::Path) -> Harness<'static, ViewerApp> {
    let config = LearnConfig {
        images: false,
        ..LearnConfig::default()
    };
    let mut h = harness_for(ViewerApp::learning(Source::File(path.to_owned(), config)));
    until_learned(&mut h);
    h.run();
    h
}

/// Presses the primary button at `p` on the screen and lets go.
fn press(h: &mut Harness<'_, ViewerApp>, p: Pos2) {
    h.hover_at(p);
    h.drag_at(p);
    h.step();
    h.drop_at(p);
    h.run();
}

/// The plane's mapping, found by pressing at two points of it: plane point → screen.
fn plane_to_screen(h: &mut Harness<'_, ViewerApp>) -> impl Fn(DVec2) -> Pos2 + use<> {
    let rect = h.get_by_label(PLANE_LABEL).rect();
    let a = rect.center();
    let b = a + egui::vec2(60.0, -40.0);
    press(h, a);
    let pa = viewer(h).frame().expect("a frame").hand;
    press(h, b);
    let pb = viewer(h).frame().expect("a frame").hand;
    // Right is +x and up is +y on the plane.
    assert!(pb.x > pa.x && pb.y > pa.y, "{pa} then {pb}");
    let scale = DVec2::new(60.0 / (pb.x - pa.x), -40.0 / (pb.y - pa.y));
    move |p: DVec2| {
        let d = (p - pa) * scale;
        a + egui::vec2(d.x as f32, d.y as f32)
    }
}

#[test]
fn a_figure_of_its_own_is_dragged_on_its_parameter_plane() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::imported_figure(dir.path(), 600, false);
    let mut h = opened(&path);
    assert!(viewer(&h).scene().is_none());
    assert!(h.query_by_label(CANVAS).is_none());
    assert!(h.query_by_label(FIGURE_LABEL).is_some());
    assert!(h.query_by_label("show true arm").is_none());
    assert!(h.query_by_label_contains("a figure of its own").is_some());
    assert!(h.query_by_label_contains("query: (").is_some());
    let to_screen = plane_to_screen(&mut h);
    // As for the arm: the examples' hull shrunk to 80 % about its centroid, walked a hundredth
    // of the plane's width a frame. The figure follows the pointer, the sets hand over, and the
    // session leaves about as many frames unclamped as answering each afresh does.
    let path = hull_loop(
        viewer(&h),
        viewer(&h)
            .plane()
            .shown(0)
            .map_or(1.0, |[a, b]| (b - a) / 100.0),
    );
    let screen: Vec<Pos2> = path.iter().map(|&p| to_screen(p)).collect();
    h.hover_at(screen[0]);
    h.drag_at(screen[0]);
    h.step();
    let (mut session, mut stateless) = (0_usize, 0_usize);
    for (&p, &want) in screen[1..].iter().zip(&path[1..]) {
        h.hover_at(p);
        h.step();
        let v = viewer(&h);
        let f = v.frame().expect("a frame");
        assert!(f.hand.distance(want) < 1e-3, "{} for {want}", f.hand);
        assert!(f.score.is_none() && f.truth.is_none());
        session += usize::from(!f.synthesis.clamped);
        let fresh = v.model().synthesize(&f.query).expect("query");
        stateless += usize::from(!fresh.clamped);
    }
    h.drop_at(*screen.last().unwrap());
    h.run();
    let n = (screen.len() - 1) as f64;
    let (a, b) = (session as f64 / n, stateless as f64 / n);
    eprintln!("unclamped along the loop: session {a:.3}, stateless {b:.3} of {n} frames");
    // Traced and resampled contours are interpolated less well than armsim's own, so at
    // ε = 1 px their regions cover less of the loop than the arm's do.
    assert!(
        b > 0.15,
        "stateless leaves only {b:.3} of the loop unclamped"
    );
    assert!(
        (a - b).abs() <= 0.05,
        "session {a:.3} against stateless {b:.3}"
    );
    let v = viewer(&h);
    assert!(
        v.transitions().len() > 1,
        "the loop hands over between sets"
    );
    for t in v.transitions().skip(1) {
        assert!(
            t.reason == TransitionReason::Jump
                || v.model().adjacent(t.from.unwrap()).contains(&t.to),
            "{t:?}"
        );
    }
    // The arrow keys step a hundredth of the plane (up is up).
    let before = viewer(&h).frame().unwrap().hand;
    h.key_press(Key::ArrowUp);
    h.run();
    assert!(viewer(&h).frame().unwrap().hand.y > before.y);
    assert!(h.state().last_error.is_none(), "{:?}", h.state().last_error);
}

#[test]
fn a_three_dimensional_parameter_is_explored_in_slices() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::ellipses_file(dir.path(), 3);
    let mut h = opened(&path);
    assert_eq!(viewer(&h).plane().dim(), 3);
    assert!(
        h.query_all_by_label("parameter 2").next().is_some(),
        "a slider for the third"
    );
    // The window starts at the first example, the slice through it.
    let first = viewer(&h).examples().examples()[0].param.clone();
    assert_eq!(viewer(&h).frame().unwrap().query, first);
    assert_eq!(viewer(&h).slice(), &first[2..]);
    // Between two turns of the examples the sets' regions are cut by the slice, and dragging
    // keeps the slice where it is.
    h.state_mut()
        .state
        .as_mut()
        .unwrap()
        .set_slice(2, 0.3)
        .unwrap();
    h.run();
    let to_screen = plane_to_screen(&mut h);
    press(&mut h, to_screen(DVec2::new(8.0, 4.0)));
    let f = viewer(&h).frame().unwrap();
    assert!(f.hand.distance(DVec2::new(8.0, 4.0)) < 1e-3, "{}", f.hand);
    assert_eq!(f.query[2], 0.3);
    assert!(!f.synthesis.clamped);
    let section = viewer(&h).section(f.synthesis.set.unwrap()).unwrap();
    assert!(
        !section.region.is_empty(),
        "the active set's region is cut by the slice"
    );
    // Playback of the examples' own walk moves the slice too.
    h.state_mut().playback.kind = PathKind::Training;
    click_label(&mut h, "play");
    h.step();
    h.step();
    let q = viewer(&h).frame().unwrap().query.clone();
    assert!(
        viewer(&h)
            .examples()
            .examples()
            .iter()
            .any(|e| e.param == q)
    );
    assert_eq!(viewer(&h).slice(), &q[2..]);
    assert!(h.state().last_error.is_none(), "{:?}", h.state().last_error);
}

/// At 1120 × 800, after many transitions and with the readout's extra line for a hand out
/// of reach, the transition log's heading and newest line are on screen at the panel's foot,
/// and the pointer on the canvas beside the panel raises no tooltip over it.
#[test]
fn the_transition_log_stays_in_view_and_uncovered() {
    let (w, hgt) = (1120.0, 800.0);
    let state = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 600, 1).expect("learn");
    let mut h = Harness::builder().with_size([w, hgt]).build_ui_state(
        |ui, app: &mut ViewerApp| app.show(ui),
        ViewerApp::new(state),
    );
    h.run();
    for i in 0..30 {
        let t = f64::from(i) / 29.0;
        let p = DVec2::new(20.0 + 220.0 * t, 30.0 + 200.0 * (7.0 * t).sin().abs());
        click_canvas(&mut h, p);
    }
    click_canvas(&mut h, DVec2::new(250.0, 10.0));
    assert!(h.query_by_label("hand out of reach: no true arm").is_some());
    let count = viewer(&h).transitions().len();
    assert!(count > 12, "{count} transitions");
    let window = egui::Rect::from_min_size(Pos2::ZERO, egui::vec2(w, hgt));
    let heading = h
        .get_by_label(&format!("transitions ({count} logged)"))
        .rect();
    assert!(window.contains_rect(heading), "{heading:?}");
    // The six newest lines are on screen; older ones scroll.
    for t in viewer(&h).transitions().rev().take(6) {
        let line = h.get_by_label_contains(&format!("{:>6}  ", t.frame)).rect();
        assert!(window.contains_rect(line), "frame {}: {line:?}", t.frame);
    }
    // At the panel's foot, below every setting.
    let reset = h.get_by_label("reset session").rect();
    assert!(heading.top() > hgt / 2.0 && heading.top() >= reset.bottom());
    let canvas = h.get_by_label(CANVAS).rect();
    h.hover_at(canvas.right_center() - egui::vec2(4.0, 0.0));
    h.run();
    assert!(h.query_by_label("drag the hand").is_none(), "a tooltip");
}
