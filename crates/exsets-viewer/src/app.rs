//! [`ViewerApp`]: the window. State is plain data ([`ViewerState`], [`ViewOptions`]); drawing
//! is the `*_ui` functions below, colours are in `theme`.

use std::time::{Duration, Instant};

use armsim::Obstacle;
use egui::{Color32, Key, Pos2, Sense, Shape, Stroke, Vec2};
use exsets_core::{Reason, Region};
use glam::DVec2;

use crate::fill::triangulate;
use crate::state::ViewerState;
use crate::theme;

/// Transitions listed in the side panel, newest first.
pub const LOG_SHOWN: usize = 20;

/// What the arm view draws besides the sets' arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewOptions {
    /// Outline the single global RBF network's arm.
    pub show_global: bool,
    /// Outline the true arm at the dragged hand position.
    pub show_truth: bool,
    /// Draw lines between adjacent sets' median parameters.
    pub show_adjacency: bool,
    /// Draw every set's valid region faintly (the active one is always drawn).
    pub show_regions: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            show_global: true,
            show_truth: true,
            show_adjacency: false,
            show_regions: true,
        }
    }
}

/// The viewer window: the state, the view options, the last error and the frame timing.
#[derive(Debug)]
pub struct ViewerApp {
    /// What is shown.
    pub state: ViewerState,
    /// How it is shown.
    pub options: ViewOptions,
    /// The last error from the state (shown in the side panel until the next good update).
    pub last_error: Option<String>,
    /// CPU time of the last UI pass (state update and drawing).
    pub last_ui_time: Duration,
    /// Log each pass's UI time to stderr (`EXSETS_VIEWER_TIMING=1` in the binary).
    pub log_timing: bool,
}

impl ViewerApp {
    /// A window over `state` with the default options.
    #[must_use]
    pub fn new(state: ViewerState) -> Self {
        Self {
            state,
            options: ViewOptions::default(),
            last_error: None,
            last_ui_time: Duration::ZERO,
            log_timing: false,
        }
    }

    /// One UI pass: the side panel, the arm view and the keyboard.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let start = Instant::now();
        let mut request = None;
        egui::Panel::right("exsets_side_panel")
            .resizable(false)
            .exact_size(300.0)
            .show(ui, |ui| {
                side_panel_ui(ui, self);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            request = arm_view_ui(ui, &self.state, self.options);
        });
        // A held button that did not move asks for nothing (no busy repaint while holding).
        let request = request.filter(|&h| self.state.frame().map(|f| f.hand) != Some(h));
        let nudge = keyboard_nudge(ui);
        let moved = request.is_some() || nudge != DVec2::ZERO;
        let result = match request {
            Some(hand) => Some(self.state.drag_to(hand)),
            None => (nudge != DVec2::ZERO).then(|| self.state.nudge(nudge)),
        };
        if let Some(r) = result {
            self.last_error = r.err().map(|e| e.to_string());
        }
        if moved {
            // This pass drew the previous frame; draw the new one at once.
            ui.ctx().request_repaint();
        }
        self.last_ui_time = start.elapsed();
        if self.log_timing {
            eprintln!(
                "exsets-viewer: ui {:.3} ms{}",
                self.last_ui_time.as_secs_f64() * 1e3,
                if moved { " (moved)" } else { "" }
            );
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }
}

/// The arrow keys' nudge this pass, 1 px per press (repeats included).
fn keyboard_nudge(ui: &egui::Ui) -> DVec2 {
    ui.input(|i| {
        let mut d = DVec2::ZERO;
        for (key, step) in [
            (Key::ArrowLeft, DVec2::NEG_X),
            (Key::ArrowRight, DVec2::X),
            (Key::ArrowUp, DVec2::NEG_Y),
            (Key::ArrowDown, DVec2::Y),
        ] {
            let presses = i
                .events
                .iter()
                .filter(
                    |e| matches!(e, egui::Event::Key { key: k, pressed: true, .. } if *k == key),
                )
                .count();
            d += step * presses as f64;
        }
        d
    })
}

/// Maps scene pixels to a square canvas and back.
#[derive(Debug, Clone, Copy)]
struct Mapping {
    origin: Pos2,
    scale: f32,
}

impl Mapping {
    fn to_screen(self, p: DVec2) -> Pos2 {
        self.origin + Vec2::new(p.x as f32, p.y as f32) * self.scale
    }

    fn to_scene(self, p: Pos2) -> DVec2 {
        let v = (p - self.origin) / self.scale;
        DVec2::new(f64::from(v.x), f64::from(v.y))
    }

    fn param(self, p: &[f64]) -> Option<Pos2> {
        match p {
            [x, y, ..] => Some(self.to_screen(DVec2::new(*x, *y))),
            _ => None,
        }
    }
}

/// The arm view: a square canvas showing the scene; returns the hand position requested by
/// the primary button held on it (scene pixels).
fn arm_view_ui(ui: &mut egui::Ui, state: &ViewerState, options: ViewOptions) -> Option<DVec2> {
    let (w, h) = state.scene().size();
    let side = ui.available_size().min_elem().max(64.0);
    let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
    let response = response.on_hover_text("drag the hand");
    response.widget_info(|| {
        egui::WidgetInfo::labeled(egui::Role::Canvas, true, "arm view: drag the hand")
    });
    let map = Mapping {
        origin: response.rect.min,
        scale: side / w.max(h).max(1) as f32,
    };
    painter.rect_filled(response.rect, 0.0, theme::BACKGROUND);
    obstacles_ui(&painter, state, map);
    regions_ui(&painter, state, options, map);
    examples_ui(&painter, state, map);
    if options.show_adjacency {
        adjacency_ui(&painter, state, map);
    }
    arms_ui(&painter, state, options, map);
    let held = response.is_pointer_button_down_on() || response.clicked();
    held.then(|| response.interact_pointer_pos())
        .flatten()
        .filter(|p| response.rect.contains(*p))
        .map(|p| map.to_scene(p))
}

fn obstacles_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
    for o in state.scene().obstacles() {
        match *o {
            Obstacle::Disc { center, radius } => {
                painter.circle_filled(
                    map.to_screen(center),
                    radius as f32 * map.scale,
                    theme::OBSTACLE,
                );
            }
            Obstacle::Rect {
                center,
                half_size,
                angle_rad,
            } => {
                let rot = DVec2::from_angle(angle_rad);
                let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .map(|(sx, sy)| {
                        map.to_screen(center + rot.rotate(half_size * DVec2::new(sx, sy)))
                    })
                    .to_vec();
                painter.add(Shape::convex_polygon(
                    corners,
                    theme::OBSTACLE,
                    Stroke::NONE,
                ));
            }
        }
    }
}

fn regions_ui(painter: &egui::Painter, state: &ViewerState, options: ViewOptions, map: Mapping) {
    let active = state.active_set();
    for (i, set) in state.learned().sets().iter().enumerate() {
        let is_active = active == Some(i);
        if !options.show_regions && !is_active {
            continue;
        }
        let (fill, stroke) = if is_active {
            (
                theme::ACTIVE_REGION,
                Stroke::new(theme::OUTLINE_WIDTH, theme::ACTIVE_EDGE),
            )
        } else {
            (theme::REGION, Stroke::NONE)
        };
        region_ui(painter, set.region(), fill, stroke, map);
    }
}

fn region_ui(
    painter: &egui::Painter,
    region: &Region,
    fill: Color32,
    stroke: Stroke,
    map: Mapping,
) {
    match region {
        Region::Support(s) => {
            let pt = |i: usize| s.point(i).and_then(|p| map.param(p));
            if s.triangles().is_empty() {
                // A region of segments or points (no kept triangle): its members as dots.
                for p in (0..s.len()).filter_map(pt) {
                    painter.circle_filled(p, theme::DEGENERATE_RADIUS, fill);
                }
            }
            for t in s.triangles() {
                if let [Some(a), Some(b), Some(c)] = t.map(pt) {
                    painter.add(Shape::convex_polygon(vec![a, b, c], fill, stroke));
                }
            }
        }
        Region::ConvexHull(hull) => {
            let pt = |i: &usize| hull.point(*i).and_then(|p| map.param(p));
            match hull.polygon_ccw() {
                Some(ccw) => {
                    let pts: Vec<Pos2> = ccw.iter().filter_map(pt).collect();
                    painter.add(Shape::convex_polygon(pts, fill, stroke));
                }
                None => {
                    for p in hull.vertices().iter().filter_map(pt) {
                        painter.circle_filled(p, theme::DEGENERATE_RADIUS, fill);
                    }
                }
            }
        }
        _ => {}
    }
}

fn examples_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
    for e in state.examples().examples() {
        if let Some(p) = map.param(&e.param) {
            painter.circle_filled(p, theme::EXAMPLE_RADIUS, theme::EXAMPLE);
        }
    }
}

fn adjacency_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
    let sets = state.learned().sets();
    let stroke = Stroke::new(1.0, theme::ADJACENCY);
    for (i, set) in sets.iter().enumerate() {
        for &j in state.model().adjacent(i) {
            if j <= i {
                continue;
            }
            let (Some(a), Some(b)) = (
                map.param(set.median_param()),
                sets.get(j).and_then(|s| map.param(s.median_param())),
            ) else {
                continue;
            };
            painter.line_segment([a, b], stroke);
        }
    }
}

fn arms_ui(painter: &egui::Painter, state: &ViewerState, options: ViewOptions, map: Mapping) {
    let Some(frame) = state.frame() else {
        return;
    };
    let screen = |c: &[DVec2]| c.iter().map(|&p| map.to_screen(p)).collect::<Vec<_>>();
    let shape = &frame.synthesis.shape;
    if let Some(tris) = triangulate(shape) {
        let mut mesh = egui::Mesh::default();
        for &p in shape {
            mesh.colored_vertex(map.to_screen(p), theme::SYNTH_FILL);
        }
        for [a, b, c] in tris {
            // Contours have a few dozen points, far below u32::MAX.
            mesh.add_triangle(a as u32, b as u32, c as u32);
        }
        painter.add(Shape::mesh(mesh));
    }
    painter.add(Shape::closed_line(
        screen(shape),
        Stroke::new(theme::OUTLINE_WIDTH, theme::SYNTH_EDGE),
    ));
    if options.show_global {
        painter.add(Shape::closed_line(
            screen(&frame.global_shape),
            Stroke::new(theme::OUTLINE_WIDTH, theme::GLOBAL),
        ));
    }
    if options.show_truth
        && let Some(truth) = &frame.truth
    {
        painter.add(Shape::closed_line(
            screen(truth),
            Stroke::new(theme::OUTLINE_WIDTH, theme::TRUTH),
        ));
    }
    let hand = map.to_screen(frame.hand);
    painter.circle_stroke(hand, 4.0, Stroke::new(1.5, theme::HAND));
    if frame.synthesis.clamped
        && let Some(used) = map.param(&frame.synthesis.param_used)
    {
        painter.line_segment([hand, used], Stroke::new(1.0, theme::CLAMPED));
        painter.circle_filled(used, 3.0, theme::CLAMPED);
    }
}

fn reason_name(r: Reason) -> &'static str {
    match r {
        Reason::Initial => "initial",
        Reason::LeftRegion => "left region",
        Reason::Clamped => "clamped",
        Reason::Jump => "jump",
        _ => "other",
    }
}

fn side_panel_ui(ui: &mut egui::Ui, app: &mut ViewerApp) {
    ui.heading("exsets viewer");
    ui.label(format!(
        "{} examples, {} sets",
        app.state.examples().len(),
        app.state.learned().sets().len()
    ));
    ui.separator();
    ui.checkbox(&mut app.options.show_global, "show global RBF");
    ui.checkbox(&mut app.options.show_truth, "show true arm");
    ui.checkbox(&mut app.options.show_adjacency, "show adjacency");
    ui.checkbox(&mut app.options.show_regions, "show all regions");
    if ui.button("reset session").clicked() {
        app.state.reset_session();
    }
    ui.separator();
    frame_info_ui(ui, &app.state);
    if let Some(e) = &app.last_error {
        ui.colored_label(theme::INVALID_TEXT, e.as_str());
    }
    ui.label(format!(
        "ui time: {:.2} ms",
        app.last_ui_time.as_secs_f64() * 1e3
    ));
    ui.separator();
    transition_log_ui(ui, &app.state);
}

fn frame_info_ui(ui: &mut egui::Ui, state: &ViewerState) {
    let Some(f) = state.frame() else {
        ui.label("drag the hand on the canvas (or use the arrow keys)");
        return;
    };
    ui.label(format!("hand: ({:.1}, {:.1}) px", f.hand.x, f.hand.y));
    ui.label(match f.synthesis.set {
        Some(s) => format!("set: {s}"),
        None => "set: none".to_owned(),
    });
    ui.label(if f.synthesis.clamped {
        format!("clamped by {:.2} px", f.synthesis.clamp_distance)
    } else {
        "not clamped".to_owned()
    });
    let err = |valid: bool| {
        if valid {
            Color32::GRAY
        } else {
            theme::INVALID_TEXT
        }
    };
    ui.colored_label(
        err(f.valid),
        format!("sets' arm error: {:.4} upper-arm", f.validity_error),
    );
    ui.colored_label(
        err(f.global_validity_error <= f.validity_error.max(0.02)),
        format!("global RBF error: {:.4} upper-arm", f.global_validity_error),
    );
    if f.truth.is_none() {
        ui.label("hand out of reach: no true arm");
    }
}

fn transition_log_ui(ui: &mut egui::Ui, state: &ViewerState) {
    ui.label(format!(
        "transitions ({} logged)",
        state.transitions().len()
    ));
    egui::ScrollArea::vertical().show(ui, |ui| {
        for t in state.transitions().rev().take(LOG_SHOWN) {
            let from = t.from.map_or_else(|| "—".to_owned(), |f| f.to_string());
            ui.monospace(format!(
                "{:>6}  {from:>3} → {:<3} {}",
                t.frame,
                t.to,
                reason_name(t.reason)
            ));
        }
    });
}
