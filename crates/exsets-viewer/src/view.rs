//! The views of the central panel. For armsim's arm, the arm view: the scene's obstacles, the
//! examples, the sets' regions and margins, their adjacency, and the arms (the synthesized one
//! as textured meshes warped on the GPU, the true arm and the global network outlined), on a
//! square canvas that maps scene pixels to the screen and the dragged pointer back. For a
//! figure of its own, the parameter plane (axes in the data's units, the same layers, cut by
//! the slice above 2-D) beside the figure pane (the synthesized figure in its own pixels).

use armsim::{Obstacle, Scene};
use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Shape, Stroke, Vec2};
use exsets_core::region::{Region, SupportRegion};
use glam::DVec2;

use crate::app::ViewOptions;
use crate::fill::triangulate;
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
/// Share of a slice coordinate's range within which an example counts as on the slice (drawn
/// bright; the others faint).
const ON_SLICE: f64 = 0.05;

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
    if options.show_bound {
        bound_layer_ui(&painter, state, map);
    }
    obstacles_ui(&painter, scene, map);
    regions_ui(&painter, state, options, map);
    examples_ui(&painter, state, map);
    if options.show_adjacency {
        adjacency_ui(&painter, state, map);
    }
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

/// The bound layer: each cell of the state's [`crate::BoundMap`] where a set answers, coloured
/// by its bound against ε ([`theme::bound_colour`]).
fn bound_layer_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
    let bounds = state.bound_map();
    let epsilon = bounds.epsilon();
    for (centre, size, bound) in bounds.cells() {
        let (lo, hi) = (centre - size / 2.0, centre + size / 2.0);
        let rect = Rect::from_two_pos(map.to_screen(lo), map.to_screen(hi));
        painter.rect_filled(rect, 0.0, theme::bound_colour(bound / epsilon));
    }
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
    if options.show_bound {
        bound_layer_ui(&painter, state, map);
    }
    regions_ui(&painter, state, options, map);
    examples_ui(&painter, state, map);
    if options.show_adjacency {
        adjacency_ui(&painter, state, map);
    }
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

/// `triangles` filled as one mesh (no seams between them).
fn triangles_ui(painter: &egui::Painter, triangles: &[[DVec2; 3]], fill: Color32, map: Mapping) {
    if triangles.is_empty() {
        return;
    }
    let mut mesh = egui::Mesh::default();
    for (k, t) in triangles.iter().enumerate() {
        for &p in t {
            mesh.colored_vertex(map.to_screen(p), fill);
        }
        // A section has far fewer than u32::MAX / 3 triangles.
        let k = k as u32 * 3;
        mesh.add_triangle(k, k + 1, k + 2);
    }
    painter.add(Shape::mesh(mesh));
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

fn obstacles_ui(painter: &egui::Painter, scene: &Scene, map: Mapping) {
    for o in scene.obstacles() {
        match *o {
            Obstacle::Disc { center, radius } => {
                painter.circle_filled(
                    map.to_screen(center),
                    radius as f32 * map.scale.x,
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

/// Every set's region (the active one bright and outlined) with its margin fainter; above 2-D,
/// their sections by the slice.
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
        // The margin is where the set still answers, by its error bound: fainter, without an
        // outline.
        let faint = fill.gamma_multiply(0.5);
        if let Some(section) = state.section(i) {
            triangles_ui(painter, &section.region, fill, map);
            triangles_ui(painter, &section.margin, faint, map);
            continue;
        }
        region_ui(painter, set.region(), fill, stroke, map);
        if let Some(margin) = set.margin() {
            support_ui(painter, margin, faint, Stroke::NONE, map);
        }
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
        Region::Support(s) => support_ui(painter, s, fill, stroke, map),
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

fn support_ui(
    painter: &egui::Painter,
    s: &SupportRegion,
    fill: Color32,
    stroke: Stroke,
    map: Mapping,
) {
    let pt = |i: usize| s.point(i).and_then(|p| map.param(p));
    if s.triangles().is_empty() {
        // A region of segments or points (no kept triangle): its members as dots.
        for p in (0..s.len()).filter_map(pt) {
            painter.circle_filled(p, theme::DEGENERATE_RADIUS, fill);
        }
    }
    // One mesh for the fill (no seams, no per-triangle feathering), the outline drawn
    // on its boundary edges only.
    let mut mesh = egui::Mesh::default();
    for i in 0..s.len() {
        mesh.colored_vertex(pt(i).unwrap_or(Pos2::ZERO), fill);
    }
    for t in s.triangles() {
        // Region members are far fewer than u32::MAX.
        mesh.add_triangle(t[0] as u32, t[1] as u32, t[2] as u32);
    }
    painter.add(Shape::mesh(mesh));
    // Short edges in no kept triangle are part of the region too.
    let lone = if stroke == Stroke::NONE {
        Stroke::new(theme::DEGENERATE_RADIUS, fill)
    } else {
        stroke
    };
    for [a, b] in s.edges() {
        if let (Some(a), Some(b)) = (pt(*a), pt(*b)) {
            painter.line_segment([a, b], lone);
        }
    }
    if stroke != Stroke::NONE {
        for [a, b] in s.boundary_edges() {
            if let (Some(a), Some(b)) = (pt(*a), pt(*b)) {
                painter.line_segment([a, b], stroke);
            }
        }
    }
}

/// The examples' parameters; above 2-D, those off the slice (farther than [`ON_SLICE`] of a
/// coordinate's range from it) faint.
fn examples_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
    let plane = state.plane();
    let slice = state.slice();
    let on_slice = |param: &[f64]| {
        slice.iter().enumerate().all(|(k, &z)| {
            plane.bounds(k + 2).is_some_and(|[lo, hi]| {
                param
                    .get(k + 2)
                    .is_some_and(|v| (v - z).abs() <= ON_SLICE * (hi - lo))
            })
        })
    };
    for e in state.examples().examples() {
        if let Some(p) = map.param(&e.param) {
            let colour = if on_slice(&e.param) {
                theme::EXAMPLE
            } else {
                theme::EXAMPLE.gamma_multiply(0.3)
            };
            painter.circle_filled(p, theme::EXAMPLE_RADIUS, colour);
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

/// The sets' figure of the current frame as textured meshes, one per part in draw order, as
/// the arm view draws it: each part's canonical mesh triangles with the synthesized vertex
/// positions and the canonical positions as texture coordinates, so the GPU does the
/// piecewise-affine warp of the part's blended texture. `textures` holds one texture per part,
/// uploaded from the frame's [`crate::FrameTexture`] by [`crate::texture_image`]; scene pixel
/// `p` lands at `origin + scale · p` on the screen.
///
/// `None` without a textured frame, or when `textures` is not one per part.
#[must_use]
pub fn figure_meshes(
    state: &ViewerState,
    textures: &[egui::TextureId],
    origin: Pos2,
    scale: f32,
) -> Option<Vec<egui::Mesh>> {
    let map = Mapping::uniform(origin, scale);
    let frame = state.frame()?;
    let arm = frame.texture.as_ref()?;
    let parts = state.images()?.parts();
    if parts.len() != arm.parts.len() || parts.len() != textures.len() {
        return None;
    }
    let meshes = parts
        .iter()
        .zip(&arm.parts)
        .zip(textures)
        .map(|((part, t), &texture)| {
            let mesh = part.mesh();
            let (w, h) = mesh.frame().dimensions();
            let size = DVec2::new(f64::from(w), f64::from(h));
            let mut out = egui::Mesh::with_texture(texture);
            for (&p, &uv) in t.vertices.iter().zip(mesh.frame_vertices()) {
                let uv = uv / size;
                out.vertices.push(egui::epaint::Vertex {
                    pos: map.to_screen(p),
                    uv: Pos2::new(uv.x as f32, uv.y as f32),
                    color: Color32::WHITE,
                });
            }
            for t in mesh.triangles() {
                out.add_triangle(t[0], t[1], t[2]);
            }
            out
        })
        .collect();
    Some(meshes)
}

/// The sets' figure of the current frame (textured when `textures` are given and the frame
/// has them, else filled flat), its outline, and the global network's outline.
fn figure_ui(
    painter: &egui::Painter,
    state: &ViewerState,
    options: ViewOptions,
    textures: Option<&[egui::TextureId]>,
    map: Mapping,
) {
    let Some(frame) = state.frame() else {
        return;
    };
    let shape = &frame.synthesis.shape;
    let meshes = textures.and_then(|t| {
        // The textured meshes map pixels uniformly; so does every figure map.
        let origin = map.to_screen(DVec2::ZERO);
        figure_meshes(state, t, origin, map.scale.x)
    });
    if let Some(meshes) = meshes {
        for mesh in meshes {
            painter.add(Shape::mesh(mesh));
        }
    } else {
        for part in state.examples().part_ranges().filter_map(|r| shape.get(r)) {
            let Some(tris) = triangulate(part) else {
                continue;
            };
            let mut mesh = egui::Mesh::default();
            for &p in part {
                mesh.colored_vertex(map.to_screen(p), theme::SYNTH_FILL);
            }
            for [a, b, c] in tris {
                // Contours have a few dozen points, far below u32::MAX.
                mesh.add_triangle(a as u32, b as u32, c as u32);
            }
            painter.add(Shape::mesh(mesh));
        }
    }
    outline_ui(painter, state, shape, theme::SYNTH_EDGE, map);
    if options.show_global {
        outline_ui(painter, state, &frame.global_shape, theme::GLOBAL, map);
    }
}

/// Each part's closed outline of contour `c` (a figure's shape concatenates its parts'
/// contours).
fn outline_ui(
    painter: &egui::Painter,
    state: &ViewerState,
    c: &[DVec2],
    colour: Color32,
    map: Mapping,
) {
    for part in state.examples().part_ranges().filter_map(|r| c.get(r)) {
        painter.add(Shape::closed_line(
            part.iter().map(|&p| map.to_screen(p)).collect(),
            Stroke::new(theme::OUTLINE_WIDTH, colour),
        ));
    }
}

/// The dragged point and, when the answer was clamped, the line to the parameter used.
fn query_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
    let Some(frame) = state.frame() else {
        return;
    };
    let hand = map.to_screen(frame.hand);
    painter.circle_stroke(hand, 4.0, Stroke::new(1.5, theme::HAND));
    if frame.synthesis.clamped
        && let Some(used) = map.param(&frame.synthesis.param_used)
    {
        painter.line_segment([hand, used], Stroke::new(1.0, theme::CLAMPED));
        painter.circle_filled(used, 3.0, theme::CLAMPED);
    }
}
