//! The window as a person sees it: snapshots rendered through wgpu (lavapipe in CI) and
//! compared with the images in `tests/snapshots/` under the thresholds in `kittest.toml`.
//!
//! They need a wgpu adapter. Without one (no GPU and no Debian `mesa-vulkan-drivers`) they are
//! skipped with a note on stderr — unless `EXSETS_REQUIRE_WGPU=1`, which `.ci/run` sets, makes
//! a missing adapter a failure. `UPDATE_SNAPSHOTS=1` rewrites the stored images after a
//! deliberate change of the look (check the new PNGs before committing them).

use std::sync::OnceLock;

use armsim::Preset;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use egui_kittest::wgpu::WgpuTestRenderer;
use exsets_core::Synthesizer;
use exsets_viewer::{LearnConfig, Progress, ViewerApp, ViewerState};
use glam::DVec2;

const CANVAS: &str = "arm view: drag the hand";

/// Whether a wgpu adapter exists (checked once); fails when one is required and missing.
fn wgpu_available() -> bool {
    static AVAILABLE: OnceLock<bool> = OnceLock::new();
    let available = *AVAILABLE.get_or_init(|| {
        // The renderer panics when no adapter is found.
        let made = std::panic::catch_unwind(WgpuTestRenderer::new).is_ok();
        if !made {
            eprintln!(
                "no wgpu adapter: skipping the viewer's snapshot tests \
                 (install mesa-vulkan-drivers, or set EXSETS_REQUIRE_WGPU=1 to fail instead)"
            );
        }
        made
    });
    let required = std::env::var_os("EXSETS_REQUIRE_WGPU").is_some_and(|v| v == "1");
    assert!(
        available || !required,
        "EXSETS_REQUIRE_WGPU=1 but no wgpu adapter"
    );
    available
}

/// The paper scene with images, learned once for every snapshot.
fn state() -> ViewerState {
    let config = LearnConfig {
        samples: 600,
        preset: Preset::Paper,
        ..LearnConfig::default()
    };
    ViewerState::build(&config, &Progress::default()).expect("learn")
}

fn harness(state: ViewerState) -> Harness<'static, ViewerApp> {
    let mut app = ViewerApp::new(state);
    // The UI time differs on every run.
    app.show_ui_time = false;
    let mut h = Harness::builder()
        .with_size([1000.0, 760.0])
        .renderer(WgpuTestRenderer::new())
        .build_ui_state(|ui, app: &mut ViewerApp| app.show(ui), app);
    h.run();
    h
}

fn frame<'a>(h: &'a Harness<'_, ViewerApp>) -> &'a exsets_viewer::Frame {
    h.state()
        .state
        .as_ref()
        .and_then(|s| s.frame())
        .expect("a frame")
}

fn press_at(h: &mut Harness<'_, ViewerApp>, p: DVec2) {
    let rect = h.get_by_label(CANVAS).rect();
    let (w, _) = h.state().state.as_ref().expect("state").scene().size();
    let p = rect.min + egui::vec2(p.x as f32, p.y as f32) * (rect.width() / w as f32);
    h.hover_at(p);
    h.drag_at(p);
    h.step();
    h.drop_at(p);
    // Move the pointer off the canvas, so no tooltip is drawn.
    h.hover_at(egui::pos2(990.0, 750.0));
    h.run();
}

#[test]
fn textured_arm_inside_a_set() {
    if !wgpu_available() {
        return;
    }
    let state = state();
    // The example nearest the middle whose surroundings lie inside a set's region (the press
    // lands within a screen point of it).
    let mut hands: Vec<DVec2> = state.hands().collect();
    hands.sort_by(|a, b| {
        let d = |p: &DVec2| p.distance(DVec2::new(150.0, 150.0));
        d(a).total_cmp(&d(b))
    });
    let inside = |p: DVec2| {
        [
            (0.0, 0.0),
            (0.5, 0.5),
            (-0.5, -0.5),
            (0.5, -0.5),
            (-0.5, 0.5),
        ]
        .iter()
        .all(|&(dx, dy)| {
            let q = [p.x + dx, p.y + dy];
            !state.model().synthesize(&q).expect("query").clamped
        })
    };
    let hand = hands
        .into_iter()
        .find(|&p| inside(p))
        .expect("an inside hand");
    let mut h = harness(state);
    press_at(&mut h, hand);
    let f = frame(&h);
    assert!(!f.synthesis.clamped && f.texture.is_some());
    h.snapshot("textured_arm_inside_a_set");
}

#[test]
fn clamped_flat_arm_with_adjacency() {
    if !wgpu_available() {
        return;
    }
    let mut h = harness(state());
    h.state_mut().options.show_texture = false;
    h.state_mut().options.show_adjacency = true;
    press_at(&mut h, DVec2::new(250.0, 10.0));
    let f = frame(&h);
    assert!(f.synthesis.clamped);
    h.snapshot("clamped_flat_arm_with_adjacency");
}
