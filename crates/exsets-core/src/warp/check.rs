//! The checks of a warp's inputs (vertex lists, triangles) and the boundary of a triangle
//! list, shared by the meshes, the textures and the rasteriser.

use glam::DVec2;

use super::WarpError;

/// Largest accepted coordinate magnitude in pixels; keeps all edge functions inside `i64`.
pub(crate) const COORD_LIMIT_PX: f64 = 1.0e6;

/// Checks a vertex list: length, finiteness and range.
///
/// # Errors
/// [`WarpError::PointCount`], [`WarpError::NonFinite`], [`WarpError::OutOfRange`].
pub(crate) fn check_points(
    field: &'static str,
    points: &[DVec2],
    expected: usize,
) -> Result<(), WarpError> {
    if points.len() != expected {
        return Err(WarpError::PointCount {
            field,
            expected,
            found: points.len(),
        });
    }
    for (index, p) in points.iter().enumerate() {
        if !p.is_finite() {
            return Err(WarpError::NonFinite {
                field,
                index,
                x: p.x,
                y: p.y,
            });
        }
        if p.x.abs() > COORD_LIMIT_PX || p.y.abs() > COORD_LIMIT_PX {
            return Err(WarpError::OutOfRange {
                field,
                index,
                x: p.x,
                y: p.y,
                limit: COORD_LIMIT_PX,
            });
        }
    }
    Ok(())
}

/// Checks that every triangle names an existing vertex.
///
/// # Errors
/// [`WarpError::BadTriangle`].
pub(crate) fn check_triangles(
    triangles: &[[u32; 3]],
    vertex_count: usize,
) -> Result<(), WarpError> {
    for (triangle, t) in triangles.iter().enumerate() {
        if let Some(&vertex) = t.iter().find(|&&v| v as usize >= vertex_count) {
            return Err(WarpError::BadTriangle {
                triangle,
                vertex,
                vertex_count,
            });
        }
    }
    Ok(())
}

/// Edges used by exactly one triangle, appended to `out` (cleared first); `scratch` is reused.
pub(crate) fn boundary_edges(
    triangles: &[[u32; 3]],
    scratch: &mut Vec<(u32, u32)>,
    out: &mut Vec<[u32; 2]>,
) {
    scratch.clear();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            scratch.push((a.min(b), a.max(b)));
        }
    }
    scratch.sort_unstable();
    out.clear();
    let mut i = 0;
    while i < scratch.len() {
        let mut j = i + 1;
        while j < scratch.len() && scratch[j] == scratch[i] {
            j += 1;
        }
        if j - i == 1 {
            out.push([scratch[i].0, scratch[i].1]);
        }
        i = j;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_edges_are_the_unshared_ones() {
        let t = [[0, 1, 2], [0, 2, 3]];
        let (mut scratch, mut out) = (Vec::new(), Vec::new());
        boundary_edges(&t, &mut scratch, &mut out);
        assert_eq!(out, vec![[0, 1], [0, 3], [1, 2], [2, 3]]);
    }
}
