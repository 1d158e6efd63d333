//! The views of the central panel. For armsim's arm, the arm view: the scene's obstacles, the
//! examples, the sets' regions and margins, their adjacency, and the arms (the synthesized one
//! as textured meshes warped on the GPU, the true arm and the global network outlined), on a
//! square canvas that maps scene pixels to the screen and the dragged pointer back. For a
//! figure of its own, the parameter plane (axes in the data's units, the same layers, cut by
//! the slice above 2-D) beside the figure pane (the synthesized figure in its own pixels).
//!
//! The canvases and their mapping are here; the layers they draw ([`layers`]) and the
//! synthesized figure ([`figure`]) have their own files.

mod figure;
mod layers;

use armsim::Scene;
use egui::{Align2, FontId, Pos2, Rect, Sense, Stroke, Vec2};
use glam::DVec2;

pub use self::figure::figure_meshes;
use self::figure::{figure_ui, outline_ui};
use self::layers::{backdrop_ui, query_ui};
use crate::app::ViewOptions;
use crate::plane::{ParamPlane, ticks};
use crate::state::{ViewerState, hand_of};
use crate::theme;

/// The parameter plane's label in the accessibility tree (and for tests).
pub const PLANE_LABEL: &str = "parameter plane: drag the query";
/// The figure pane's label.
pub const FIGURE_LABEL: &str = "synthesized figure";

/// Room around the plane's plot for the axes' ticks and labels, points.
const AXIS_ROOM: f32 = 44.0;
/// The plane's two axes keep one scale unless one would be stretched more than this much
/// against the other (parameters in unrelated units); then each fills its side.
const MAX_ASPECT: f64 = 3.0;

/// Maps a plane (scene pixels, or two parameters) to the screen and back:
/// `screen = origin + scale · (p − offset)`, per axis.
#[derive(Debug, Clone, Copy)]
struct Mapping {
    origin: Pos2,
    scale: Vec2,
    offset: DVec2,
}

impl Mapping {
    /// Scene pixels at `scale` points each, pixel (0, 0) at `origin`.
    fn uniform(origin: Pos2, scale: f32) -> Self {
        Self {
            origin,
            scale: Vec2::splat(scale),
            offset: DVec2::ZERO,
        }
    }

    fn to_screen(self, p: DVec2) -> Pos2 {
        let d = p - self.offset;
        self.origin + Vec2::new(d.x as f32 * self.scale.x, d.y as f32 * self.scale.y)
    }

    fn to_scene(self, p: Pos2) -> DVec2 {
        let v = p - self.origin;
        self.offset + DVec2::new(f64::from(v.x / self.scale.x), f64::from(v.y / self.scale.y))
    }

    fn param(self, p: &[f64]) -> Option<Pos2> {
        hand_of(p).map(|h| self.to_screen(h))
    }
}

/// The arm view: a square canvas showing the scene; returns the hand position requested by
/// the primary button held on it (scene pixels).
pub(crate) fn arm_view_ui(
    ui: &mut egui::Ui,
    state: &ViewerState,
    scene: &Scene,
    options: ViewOptions,
    textures: Option<&[egui::TextureId]>,
) -> Option<DVec2> {
    let (w, h) = scene.size();
    let side = ui.available_size().min_elem().max(64.0);
    let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
    // Arms reach past the scene's border; keep them on the canvas.
    let painter = painter.with_clip_rect(response.rect);
    response.widget_info(|| {
        egui::WidgetInfo::labeled(egui::Role::Canvas, true, "arm view: drag the hand")
    });
    let map = Mapping::uniform(response.rect.min, side / w.max(h).max(1) as f32);
    painter.rect_filled(response.rect, 0.0, theme::BACKGROUND);
    backdrop_ui(&painter, response.id, state, Some(scene), options, map);
    figure_ui(&painter, state, options, textures, map);
    if let Some(frame) = state.frame()
        && options.show_truth
        && let Some(truth) = &frame.truth
    {
        outline_ui(&painter, state, truth, theme::TRUTH, map);
    }
    query_ui(&painter, state, map);
    hint_ui(&painter, response.rect, "drag the hand");
    requested(&response, map)
}

/// Room above a plot for [`hint_ui`]'s line (points).
const HINT_ROOM: f32 = 20.0;

/// What the canvas `rect` is for, in its top-right corner: on the canvas rather than in a
/// tooltip, which would follow the pointer over the side panel.
fn hint_ui(painter: &egui::Painter, rect: Rect, text: &str) {
    painter.text(
        rect.right_top() + Vec2::new(-6.0, 4.0),
        Align2::RIGHT_TOP,
        text,
        FontId::proportional(12.0),
        theme::HINT,
    );
}

/// The point the primary button held on `response` asks for, mapped back by `map`.
fn requested(response: &egui::Response, map: Mapping) -> Option<DVec2> {
    let held = response.is_pointer_button_down_on() || response.clicked();
    held.then(|| response.interact_pointer_pos())
        .flatten()
        .filter(|p| response.rect.contains(*p))
        .map(|p| map.to_scene(p))
}

/// The parameter plane of a figure of its own, `size` points: the examples' parameters on
/// axes in their own units (the plot fitted to the examples' bounds), the sets' regions (cut
/// by the slice above 2-D), the query and the clamp point; returns the point of the plane the
/// primary button held on it asks for.
pub(crate) fn plane_view_ui(
    ui: &mut egui::Ui,
    state: &ViewerState,
    options: ViewOptions,
    size: Vec2,
) -> Option<DVec2> {
    let (response, painter) = ui.allocate_painter(size, Sense::click_and_drag());
    let painter = painter.with_clip_rect(response.rect);
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, PLANE_LABEL));
    painter.rect_filled(response.rect, 0.0, theme::BACKGROUND);
    let plot = Rect::from_min_max(
        response.rect.min + Vec2::new(AXIS_ROOM, HINT_ROOM),
        response.rect.max - Vec2::new(8.0, AXIS_ROOM),
    );
    let plane = state.plane();
    let map = plane_mapping(plane, plot)?;
    axes_ui(&painter, plane, map);
    backdrop_ui(&painter, response.id, state, None, options, map);
    query_ui(&painter, state, map);
    hint_ui(&painter, response.rect, "drag the query");
    requested(&response, map)
}

/// The plane's shown range in `plot`, y up: one scale for both axes unless that stretches one
/// more than [`MAX_ASPECT`] times, centred.
fn plane_mapping(plane: &ParamPlane, plot: Rect) -> Option<Mapping> {
    let ([x0, x1], [y0, y1]) = (plane.shown(0)?, plane.shown(1)?);
    let sx = f64::from(plot.width()) / (x1 - x0);
    let sy = f64::from(plot.height()) / (y1 - y0);
    let (sx, sy) = if sx.max(sy) <= MAX_ASPECT * sx.min(sy) {
        (sx.min(sy), sx.min(sy))
    } else {
        (sx, sy)
    };
    let used = Vec2::new(((x1 - x0) * sx) as f32, ((y1 - y0) * sy) as f32);
    let pad = (plot.size() - used) / 2.0;
    Some(Mapping {
        origin: Pos2::new(plot.left() + pad.x, plot.bottom() - pad.y),
        scale: Vec2::new(sx as f32, -(sy as f32)),
        offset: DVec2::new(x0, y0),
    })
}

/// The plot's frame, ticks with their values, and the axes' names.
fn axes_ui(painter: &egui::Painter, plane: &ParamPlane, map: Mapping) {
    let (Some([x0, x1]), Some([y0, y1])) = (plane.shown(0), plane.shown(1)) else {
        return;
    };
    let corner = map.to_screen(DVec2::new(x0, y0));
    let far = map.to_screen(DVec2::new(x1, y1));
    let frame = Rect::from_two_pos(corner, far);
    painter.rect_stroke(
        frame,
        0.0,
        Stroke::new(1.0, theme::AXIS),
        egui::StrokeKind::Middle,
    );
    let font = FontId::proportional(11.0);
    let tick = Stroke::new(1.0, theme::AXIS);
    let (xs, dx) = ticks(x0, x1);
    for x in xs {
        let p = map.to_screen(DVec2::new(x, y0));
        painter.line_segment([p, p + Vec2::new(0.0, 4.0)], tick);
        painter.text(
            p + Vec2::new(0.0, 6.0),
            Align2::CENTER_TOP,
            format!("{x:.dx$}"),
            font.clone(),
            theme::AXIS_TEXT,
        );
    }
    let (ys, dy) = ticks(y0, y1);
    for y in ys {
        let p = map.to_screen(DVec2::new(x0, y));
        painter.line_segment([p, p - Vec2::new(4.0, 0.0)], tick);
        painter.text(
            p - Vec2::new(6.0, 0.0),
            Align2::RIGHT_CENTER,
            format!("{y:.dy$}"),
            font.clone(),
            theme::AXIS_TEXT,
        );
    }
    painter.text(
        Pos2::new(frame.center().x, frame.bottom() + 22.0),
        Align2::CENTER_TOP,
        "parameter 0",
        font.clone(),
        theme::AXIS_TEXT,
    );
    painter.text(
        Pos2::new(frame.left() + 4.0, frame.top() + 4.0),
        Align2::LEFT_TOP,
        "parameter 1",
        font,
        theme::AXIS_TEXT,
    );
}

/// The figure pane of a figure of its own, `size` points: the synthesized figure (textured
/// where the model has images) and the global network's outline, in the figure's pixels
/// ([`ViewerState::figure_frame`]) fitted to the pane.
pub(crate) fn figure_pane_ui(
    ui: &mut egui::Ui,
    state: &ViewerState,
    options: ViewOptions,
    textures: Option<&[egui::TextureId]>,
    size: Vec2,
) {
    let (response, painter) = ui.allocate_painter(size, Sense::hover());
    let painter = painter.with_clip_rect(response.rect);
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, FIGURE_LABEL));
    painter.rect_filled(response.rect, 0.0, theme::BACKGROUND);
    let (min, max) = state.figure_frame();
    let extent = (max - min).max(DVec2::splat(1e-9));
    let rect = response.rect.shrink(8.0);
    let scale = (f64::from(rect.width()) / extent.x).min(f64::from(rect.height()) / extent.y);
    let used = Vec2::new((extent.x * scale) as f32, (extent.y * scale) as f32);
    let top_left = rect.min + (rect.size() - used) / 2.0;
    let map = Mapping {
        origin: top_left,
        scale: Vec2::splat(scale as f32),
        offset: min,
    };
    painter.rect_filled(
        Rect::from_min_size(top_left, used),
        0.0,
        theme::FIGURE_FRAME,
    );
    figure_ui(&painter, state, options, textures, map);
}
