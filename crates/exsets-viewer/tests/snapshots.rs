//! The window as a person sees it: snapshots rendered through wgpu (lavapipe in CI) and
//! compared with the images in `tests/snapshots/` under the thresholds in `kittest.toml`.
//!
//! They need a wgpu adapter. Without one (no GPU and no Debian `mesa-vulkan-drivers`) they are
//! skipped with a note on stderr — unless `EXSETS_REQUIRE_WGPU=1`, which `.ci/run` sets, makes
//! a missing adapter a failure. `UPDATE_SNAPSHOTS=1` rewrites the stored images after a
//! deliberate change of the look (check the new PNGs before committing them).

mod common;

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
    harness_sized(state, [1000.0, 760.0])
}

fn harness_sized(state: ViewerState, size: [f32; 2]) -> Harness<'static, ViewerApp> {
    let mut app = ViewerApp::new(state);
    // The UI time differs on every run.
    app.show_ui_time = false;
    let mut h = Harness::builder()
        .with_size(size)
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
    let (w, _) = h
        .state()
        .state
        .as_ref()
        .expect("state")
        .scene()
        .expect("arm")
        .size();
    let p = rect.min + egui::vec2(p.x as f32, p.y as f32) * (rect.width() / w as f32);
    h.hover_at(p);
    h.drag_at(p);
    h.step();
    h.drop_at(p);
    // Move the pointer off the canvas, so no tooltip is drawn.
    h.hover_at(egui::pos2(990.0, 750.0));
    h.run();
}

/// The example nearest the middle whose surroundings lie inside a set's region (a press lands
/// within a screen point of it).
fn inside_hand(state: &ViewerState) -> DVec2 {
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
            let s = state.model().synthesize(&q).expect("query");
            !s.clamped && s.set.is_some_and(|set| state.model().covers(set, &q))
        })
    };
    hands
        .into_iter()
        .find(|&p| inside(p))
        .expect("an inside hand")
}

#[test]
fn textured_arm_inside_a_set() {
    if !wgpu_available() {
        return;
    }
    let state = state();
    let hand = inside_hand(&state);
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

/// The bound layer: where a set answers, its error bound against ε, green to red.
#[test]
fn the_error_bound_over_the_arm_scene() {
    if !wgpu_available() {
        return;
    }
    let state = state();
    let hand = inside_hand(&state);
    let mut h = harness(state);
    h.state_mut().options.show_bound = true;
    h.state_mut().options.show_regions = false;
    press_at(&mut h, hand);
    let f = frame(&h);
    assert!(f.synthesis.bound.is_some());
    h.snapshot("the_error_bound_over_the_arm_scene");
}

/// The figure as the viewer draws it on the GPU (one textured mesh per part, in order) and as
/// `ImageModel` draws it on the CPU (the reference), at one scene pixel per screen pixel:
/// they agree inside the figure, away from its outlines, where the GPU's unantialiased mesh
/// edges and the CPU's 4 × 4 supersampled ones differ by design.
#[test]
fn the_gpu_draws_the_figure_the_cpu_draws() {
    if !wgpu_available() {
        return;
    }
    struct Gpu {
        state: ViewerState,
        handles: Vec<egui::TextureHandle>,
    }
    let mut state = state();
    let hand = inside_hand(&state);
    state.drag_to(hand).expect("drag");
    let f = state.frame().expect("a frame").clone();
    let set = f.synthesis.set.expect("a set");
    let mut cpu = exsets_core::ImageSynthesis::new();
    state
        .images()
        .expect("images")
        .synthesize_with_set_into(set, &f.synthesis.param_used, &mut cpu)
        .expect("cpu render");
    let cpu = cpu.image().expect("an image").clone();
    let (w, h) = cpu.dimensions();
    let mut harness = Harness::builder()
        .with_size([w as f32, h as f32])
        .with_pixels_per_point(1.0)
        .renderer(WgpuTestRenderer::new())
        .build_ui_state(
            |ui, g: &mut Gpu| {
                let Some(texture) = g.state.frame().and_then(|f| f.texture.as_ref()) else {
                    return;
                };
                if g.handles.is_empty() {
                    g.handles = texture
                        .parts
                        .iter()
                        .enumerate()
                        .map(|(k, p)| {
                            ui.ctx().load_texture(
                                format!("part-{k}"),
                                exsets_viewer::texture_image(p),
                                egui::TextureOptions::LINEAR,
                            )
                        })
                        .collect();
                }
                let ids: Vec<egui::TextureId> = g.handles.iter().map(|t| t.id()).collect();
                let painter = ui.ctx().layer_painter(egui::LayerId::background());
                painter.rect_filled(ui.ctx().content_rect(), 0.0, egui::Color32::BLACK);
                for mesh in exsets_viewer::figure_meshes(&g.state, &ids, egui::Pos2::ZERO, 1.0)
                    .expect("meshes")
                {
                    painter.add(egui::Shape::mesh(mesh));
                }
            },
            Gpu {
                state,
                handles: Vec::new(),
            },
        );
    harness.run();
    let gpu = harness.render().expect("gpu render");
    assert_eq!(gpu.dimensions(), (w, h));
    // Pixels farther than 1.5 px from every part's outline, opaque on the CPU.
    let shape = &f.synthesis.shape;
    let parts: Vec<std::ops::Range<usize>> =
        harness.state().state.examples().part_ranges().collect();
    let near_outline = |p: DVec2| {
        parts.iter().any(|r| {
            let c = &shape[r.clone()];
            (0..c.len()).any(|i| {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                let ab = b - a;
                let t = ((p - a).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
                p.distance(a + t * ab) < 1.5
            })
        })
    };
    let (mut compared, mut within_one, mut sum, mut worst) = (0usize, 0usize, 0u64, 0u8);
    for y in 0..h {
        for x in 0..w {
            let c = cpu.get(x, y).expect("cpu pixel");
            if c[3] != 255 || near_outline(DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5)) {
                continue;
            }
            let g = gpu.get_pixel(x, y).0;
            for k in 0..3 {
                let d = c[k].abs_diff(g[k]);
                compared += 1;
                within_one += usize::from(d <= 1);
                sum += u64::from(d);
                worst = worst.max(d);
            }
        }
    }
    let share = within_one as f64 / compared as f64;
    let mean = sum as f64 / compared as f64;
    println!(
        "GPU against CPU over {} interior pixels: {:.2} % of channels within 1 level, mean {mean:.3} levels, worst {worst}",
        compared / 3,
        100.0 * share
    );
    assert!(compared > 3 * 1500, "{} interior pixels", compared / 3);
    assert!(
        worst <= 1 && mean < 0.5,
        "{share} within 1 level, mean {mean}, worst {worst}"
    );
}

/// A figure of its own — the arm imported from cut-out renders as one silhouette, in
/// centimetres — on its parameter plane beside the textured figure, in the binary's window
/// size (the side panel scrolls where it is taller).
#[test]
fn a_figure_of_its_own_on_its_plane() {
    if !wgpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = common::imported_figure(dir.path(), 300, true);
    let state =
        ViewerState::open(&path, &LearnConfig::default(), &Progress::default()).expect("open");
    assert!(state.scene().is_none() && state.images().is_some());
    let mut h = harness_sized(state, [1120.0, 800.0]);
    // An example's parameter, answered inside a set's region.
    let at = {
        let v = h.state().state.as_ref().expect("state");
        v.examples()
            .examples()
            .iter()
            .map(|e| e.param.clone())
            .find(|p| !v.model().synthesize(p).expect("query").clamped)
            .expect("an example inside a region")
    };
    h.state_mut()
        .state
        .as_mut()
        .expect("state")
        .go_to(&at)
        .expect("go to");
    h.run();
    let f = frame(&h);
    assert!(!f.synthesis.clamped && f.texture.is_some());
    assert!(h.query_by_label(exsets_viewer::PLANE_LABEL).is_some());
    h.snapshot("a_figure_of_its_own_on_its_plane");
}

/// A 3-D parameter on its plane: the slice's slider, and the sets' regions cut between two
/// of the examples' turns.
#[test]
fn a_slice_of_a_three_dimensional_parameter() {
    if !wgpu_available() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let path = common::ellipses_file(dir.path(), 3);
    let config = LearnConfig {
        images: false,
        ..LearnConfig::default()
    };
    let mut state = ViewerState::open(&path, &config, &Progress::default()).expect("open");
    state.go_to(&[8.0, 4.0, 0.3]).expect("go to");
    assert!(!state.frame().expect("a frame").synthesis.clamped);
    let mut h = harness(state);
    h.run();
    h.snapshot("a_slice_of_a_three_dimensional_parameter");
}
