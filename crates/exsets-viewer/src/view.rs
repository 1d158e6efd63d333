//! The arm view: the scene's obstacles, the examples, the sets' regions and margins, their
//! adjacency, and the arms (the synthesized one as textured meshes warped on the GPU, the true
//! arm and the global network outlined), on a square canvas that maps scene pixels to the
//! screen and the dragged pointer back.

use armsim::Obstacle;
use egui::{Color32, Pos2, Sense, Shape, Stroke, Vec2};
use exsets_core::region::{Region, SupportRegion};
use glam::DVec2;

use crate::app::ViewOptions;
use crate::fill::triangulate;
use crate::state::{ViewerState, hand_of};
use crate::theme;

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
        hand_of(p).map(|h| self.to_screen(h))
    }
}

/// The arm view: a square canvas showing the scene; returns the hand position requested by
/// the primary button held on it (scene pixels).
pub(crate) fn arm_view_ui(
    ui: &mut egui::Ui,
    state: &ViewerState,
    options: ViewOptions,
    textures: Option<&[egui::TextureId]>,
) -> Option<DVec2> {
    let (w, h) = state.scene().size();
    let side = ui.available_size().min_elem().max(64.0);
    let (response, painter) = ui.allocate_painter(Vec2::splat(side), Sense::click_and_drag());
    // Arms reach past the scene's border; keep them on the canvas.
    let painter = painter.with_clip_rect(response.rect);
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
    arms_ui(&painter, state, options, textures, map);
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
        if let Some(margin) = set.margin() {
            // Where the set still answers, by its error bound: fainter, without an outline.
            support_ui(painter, margin, fill.gamma_multiply(0.5), Stroke::NONE, map);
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
    let map = Mapping { origin, scale };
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

fn arms_ui(
    painter: &egui::Painter,
    state: &ViewerState,
    options: ViewOptions,
    textures: Option<&[egui::TextureId]>,
    map: Mapping,
) {
    let Some(frame) = state.frame() else {
        return;
    };
    let parts: Vec<std::ops::Range<usize>> = state.examples().part_ranges().collect();
    // Each part's closed outline (a figure's shape concatenates its parts' contours).
    let outline = |c: &[DVec2], colour: Color32| {
        for range in &parts {
            let Some(part) = c.get(range.clone()) else {
                continue;
            };
            painter.add(Shape::closed_line(
                part.iter().map(|&p| map.to_screen(p)).collect(),
                Stroke::new(theme::OUTLINE_WIDTH, colour),
            ));
        }
    };
    let shape = &frame.synthesis.shape;
    if let Some(meshes) = textures.and_then(|t| figure_meshes(state, t, map.origin, map.scale)) {
        for mesh in meshes {
            painter.add(Shape::mesh(mesh));
        }
    } else {
        for part in parts.iter().filter_map(|r| shape.get(r.clone())) {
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
    outline(shape, theme::SYNTH_EDGE);
    if options.show_global {
        outline(&frame.global_shape, theme::GLOBAL);
    }
    if options.show_truth
        && let Some(truth) = &frame.truth
    {
        outline(truth, theme::TRUTH);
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
