//! The synthesized figure: textured meshes for the GPU's warp (or filled flat) and outlines.
//!
//! The outlines are the figure's, the global network's answer's and the true arm's.

use egui::{Color32, Pos2, Shape, Stroke};
use glam::DVec2;

use super::Mapping;
use crate::app::ViewOptions;
use crate::fill::triangulate;
use crate::state::ViewerState;
use crate::theme;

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
pub(super) fn figure_ui(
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
pub(super) fn outline_ui(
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
