//! The layers drawn around the figure: bound, obstacles, regions, examples, adjacency, query.
//!
//! Every canvas draws them from the state through its [`Mapping`]: the bound map, the scene's
//! obstacles, the sets' regions and margins (or their sections by the slice), the examples,
//! the adjacency between sets, and the query with its clamp point.

use armsim::{Obstacle, Scene};
use egui::{Color32, Pos2, Rect, Shape, Stroke};
use exsets_core::region::{Region, SupportRegion};
use glam::DVec2;

use super::Mapping;
use crate::app::ViewOptions;
use crate::state::ViewerState;
use crate::theme;

/// Share of a slice coordinate's range within which an example counts as on the slice (drawn
/// bright; the others faint).
const ON_SLICE: f64 = 0.05;

/// The layers that stay put while the hand moves — the bound, the obstacles, the regions, the
/// examples and the adjacency, in that order — drawn from shapes kept in egui's memory under
/// `id` and rebuilt only when what they show changes: another model, mapping, slice, active
/// set or choice of layers.
pub(super) fn backdrop_ui(
    painter: &egui::Painter,
    id: egui::Id,
    state: &ViewerState,
    scene: Option<&Scene>,
    options: ViewOptions,
    map: Mapping,
) {
    let key = BackdropKey::of(state, options, map);
    let ctx = painter.ctx();
    let kept = ctx
        .data(|d| d.get_temp::<std::sync::Arc<Backdrop>>(id))
        .filter(|b| b.key == key);
    let backdrop = kept.unwrap_or_else(|| {
        let mut shapes = Vec::new();
        if options.show_bound {
            bound_layer_ui(&mut shapes, state, map);
        }
        if let Some(scene) = scene {
            obstacles_ui(&mut shapes, scene, map);
        }
        regions_ui(&mut shapes, state, options, map);
        examples_ui(&mut shapes, state, map);
        if options.show_adjacency {
            adjacency_ui(&mut shapes, state, map);
        }
        let built = std::sync::Arc::new(Backdrop { key, shapes });
        ctx.data_mut(|d| d.insert_temp(id, std::sync::Arc::clone(&built)));
        built
    });
    painter.extend(backdrop.shapes.iter().cloned());
}

/// What a [`Backdrop`] was drawn for.
#[derive(Debug, Clone, PartialEq)]
struct BackdropKey {
    state: u64,
    origin: Pos2,
    scale: egui::Vec2,
    offset: DVec2,
    active: Option<usize>,
    slice: Vec<f64>,
    /// Bound, regions, adjacency shown.
    layers: [bool; 3],
}

impl BackdropKey {
    fn of(state: &ViewerState, options: ViewOptions, map: Mapping) -> Self {
        Self {
            state: state.id(),
            origin: map.origin,
            scale: map.scale,
            offset: map.offset,
            active: state.active_set(),
            slice: state.slice().to_vec(),
            layers: [
                options.show_bound,
                options.show_regions,
                options.show_adjacency,
            ],
        }
    }
}

/// The shapes of [`backdrop_ui`]'s layers, as drawn for `key`.
#[derive(Debug)]
struct Backdrop {
    key: BackdropKey,
    shapes: Vec<Shape>,
}

/// The bound layer: each cell of the state's [`crate::BoundMap`] where a set answers, coloured
/// by its bound against ε ([`theme::bound_colour`]).
fn bound_layer_ui(out: &mut Vec<Shape>, state: &ViewerState, map: Mapping) {
    let bounds = state.bound_map();
    let epsilon = bounds.epsilon();
    for (centre, size, bound) in bounds.cells() {
        let (lo, hi) = (centre - size / 2.0, centre + size / 2.0);
        let rect = Rect::from_two_pos(map.to_screen(lo), map.to_screen(hi));
        out.push(Shape::rect_filled(
            rect,
            0.0,
            theme::bound_colour(bound / epsilon),
        ));
    }
}

/// `triangles` filled as one mesh (no seams between them).
fn triangles_ui(out: &mut Vec<Shape>, triangles: &[[DVec2; 3]], fill: Color32, map: Mapping) {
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
    out.push(Shape::mesh(mesh));
}

fn obstacles_ui(out: &mut Vec<Shape>, scene: &Scene, map: Mapping) {
    for o in scene.obstacles() {
        match *o {
            Obstacle::Disc { center, radius } => {
                out.push(Shape::circle_filled(
                    map.to_screen(center),
                    radius as f32 * map.scale.x,
                    theme::OBSTACLE,
                ));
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
                out.push(Shape::convex_polygon(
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
fn regions_ui(out: &mut Vec<Shape>, state: &ViewerState, options: ViewOptions, map: Mapping) {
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
            triangles_ui(out, &section.region, fill, map);
            triangles_ui(out, &section.margin, faint, map);
            continue;
        }
        region_ui(out, set.region(), fill, stroke, map);
        if let Some(margin) = set.margin() {
            support_ui(out, margin, faint, Stroke::NONE, map);
        }
    }
}

fn region_ui(out: &mut Vec<Shape>, region: &Region, fill: Color32, stroke: Stroke, map: Mapping) {
    match region {
        Region::Support(s) => support_ui(out, s, fill, stroke, map),
        Region::ConvexHull(hull) => {
            let pt = |i: &usize| hull.point(*i).and_then(|p| map.param(p));
            match hull.polygon_ccw() {
                Some(ccw) => {
                    let pts: Vec<Pos2> = ccw.iter().filter_map(pt).collect();
                    out.push(Shape::convex_polygon(pts, fill, stroke));
                }
                None => {
                    for p in hull.vertices().iter().filter_map(pt) {
                        out.push(Shape::circle_filled(p, theme::DEGENERATE_RADIUS, fill));
                    }
                }
            }
        }
        _ => {}
    }
}

fn support_ui(
    out: &mut Vec<Shape>,
    s: &SupportRegion,
    fill: Color32,
    stroke: Stroke,
    map: Mapping,
) {
    let pt = |i: usize| s.point(i).and_then(|p| map.param(p));
    if s.triangles().is_empty() {
        // A region of segments or points (no kept triangle): its members as dots.
        for p in (0..s.len()).filter_map(pt) {
            out.push(Shape::circle_filled(p, theme::DEGENERATE_RADIUS, fill));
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
    out.push(Shape::mesh(mesh));
    // Short edges in no kept triangle are part of the region too.
    let lone = if stroke == Stroke::NONE {
        Stroke::new(theme::DEGENERATE_RADIUS, fill)
    } else {
        stroke
    };
    for [a, b] in s.edges() {
        if let (Some(a), Some(b)) = (pt(*a), pt(*b)) {
            out.push(Shape::line_segment([a, b], lone));
        }
    }
    if stroke != Stroke::NONE {
        for [a, b] in s.boundary_edges() {
            if let (Some(a), Some(b)) = (pt(*a), pt(*b)) {
                out.push(Shape::line_segment([a, b], stroke));
            }
        }
    }
}

/// The examples' parameters; above 2-D, those off the slice (farther than [`ON_SLICE`] of a
/// coordinate's range from it) faint.
fn examples_ui(out: &mut Vec<Shape>, state: &ViewerState, map: Mapping) {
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
            out.push(Shape::circle_filled(p, theme::EXAMPLE_RADIUS, colour));
        }
    }
}

fn adjacency_ui(out: &mut Vec<Shape>, state: &ViewerState, map: Mapping) {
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
            out.push(Shape::line_segment([a, b], stroke));
        }
    }
}

/// The dragged point and, when the answer was clamped, the line to the parameter used.
pub(super) fn query_ui(painter: &egui::Painter, state: &ViewerState, map: Mapping) {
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

#[cfg(test)]
mod tests {
    use armsim::Preset;
    use exsets_core::LearnParams;

    use super::*;

    /// The backdrop is drawn anew exactly when what it shows changes.
    #[test]
    fn the_backdrop_is_redrawn_for_another_set_model_view_or_layer() {
        let mut state = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 400, 1).unwrap();
        let map = Mapping::uniform(Pos2::new(10.0, 20.0), 2.0);
        let options = ViewOptions::default();
        let first = state.examples().examples()[0].param.clone();
        state.go_to(&first).unwrap();
        let key = BackdropKey::of(&state, options, map);
        assert_eq!(
            BackdropKey::of(&state, options, map),
            key,
            "nothing changed"
        );

        // Another active set: the walk's far end (the session hands over on the way).
        let last = state.examples().examples().last().unwrap().param.clone();
        state.go_to(&last).unwrap();
        assert_ne!(state.active_set(), key.active);
        assert_ne!(BackdropKey::of(&state, options, map), key);

        // Another model, mapping or choice of layers.
        let relearned = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 400, 1).unwrap();
        assert_ne!(relearned.id(), state.id());
        let here = BackdropKey::of(&state, options, map);
        assert_ne!(BackdropKey::of(&relearned, options, map).state, here.state);
        let zoomed = Mapping::uniform(Pos2::new(10.0, 20.0), 3.0);
        assert_ne!(BackdropKey::of(&state, options, zoomed), here);
        let no_regions = ViewOptions {
            show_regions: false,
            ..options
        };
        assert_ne!(BackdropKey::of(&state, no_regions, map), here);
    }
}
