//! The window driven headless through egui_kittest (no GPU): pointer drags on the canvas,
//! arrow keys, the side panel's controls, and the accessibility check (every widget labelled).

use armsim::Preset;
use egui::{Key, Pos2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use exsets_core::{LearnParams, Reason};
use exsets_viewer::{ViewerApp, ViewerState};
use glam::DVec2;

const CANVAS: &str = "arm view: drag the hand";

fn harness() -> Harness<'static, ViewerApp> {
    let state = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 600, 1).expect("learn");
    let mut h = Harness::builder()
        .with_size([1000.0, 700.0])
        .build_ui_state(
            |ui, app: &mut ViewerApp| app.show(ui),
            ViewerApp::new(state),
        );
    h.run();
    h
}

/// Scene pixels → screen points on the harness's canvas.
fn to_screen(h: &Harness<'_, ViewerApp>, p: DVec2) -> Pos2 {
    let rect = h.get_by_label(CANVAS).rect();
    let (w, _) = h.state().state.scene().size();
    let s = rect.width() / w as f32;
    rect.min + egui::vec2(p.x as f32, p.y as f32) * s
}

#[test]
fn dragging_across_the_canvas_hands_over_between_sets() {
    let mut h = harness();
    assert!(h.state().state.frame().is_none());
    let path: Vec<DVec2> = h
        .state()
        .state
        .examples()
        .examples()
        .iter()
        .take(300)
        .map(|e| DVec2::new(e.param[0], e.param[1]))
        .collect();
    let screen: Vec<Pos2> = path.iter().map(|&p| to_screen(&h, p)).collect();
    h.hover_at(screen[0]);
    h.drag_at(screen[0]);
    h.step();
    let first = h.state().state.active_set();
    assert!(first.is_some(), "the press alone answers the hand");
    let mut seen = std::collections::BTreeSet::new();
    for &p in &screen[1..] {
        h.hover_at(p);
        h.step();
        seen.extend(h.state().state.active_set());
    }
    let last = *screen.last().unwrap();
    h.drop_at(last);
    h.run();
    let app = h.state();
    let f = app.state.frame().unwrap();
    // One screen point is 256 / canvas-width scene pixels; the press is quantised to f32.
    let end = *path.last().unwrap();
    assert!((f.hand - end).length() < 1e-3, "{:?} vs {end:?}", f.hand);
    assert!(seen.len() > 1, "the drag visited sets {seen:?}");
    let log: Vec<_> = app.state.transitions().collect();
    assert!(log.len() >= 2, "{log:?}");
    assert_eq!(log[0].reason, Reason::Initial);
    assert!(app.last_error.is_none());
}

#[test]
fn arrow_keys_nudge_the_hand_by_one_pixel() {
    let mut h = harness();
    let p = to_screen(&h, DVec2::new(150.0, 120.0));
    h.hover_at(p);
    h.drag_at(p);
    h.step();
    h.drop_at(p);
    h.run();
    let start = h.state().state.frame().unwrap().hand;
    h.key_press(Key::ArrowRight);
    h.run();
    h.key_press(Key::ArrowDown);
    h.key_press(Key::ArrowDown);
    h.run();
    let hand = h.state().state.frame().unwrap().hand;
    assert!(
        (hand - (start + DVec2::new(1.0, 2.0))).length() < 1e-9,
        "{hand:?} from {start:?}"
    );
}

#[test]
fn a_far_drag_is_clamped_and_the_panel_controls_work() {
    let mut h = harness();
    let p = to_screen(&h, DVec2::new(250.0, 10.0));
    h.hover_at(p);
    h.drag_at(p);
    h.step();
    h.drop_at(p);
    h.run();
    let f = h.state().state.frame().unwrap();
    assert!(f.synthesis.clamped && f.synthesis.clamp_distance > 0.0);
    assert!(h.query_by_label_contains("clamped by").is_some());

    assert!(!h.state().options.show_adjacency);
    h.get_by_label("show adjacency").click();
    h.run();
    assert!(h.state().options.show_adjacency);
    h.get_by_label("show global RBF").click();
    h.run();
    assert!(!h.state().options.show_global);

    assert!(h.state().state.active_set().is_some());
    h.get_by_label("reset session").click();
    h.run();
    assert_eq!(h.state().state.active_set(), None);
}
