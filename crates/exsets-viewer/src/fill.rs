//! Ear-clipping triangulation, to fill the (non-convex) arm contours.

use glam::DVec2;

/// Triangulates the simple polygon `poly` (either orientation) by ear clipping.
///
/// Returns index triples into `poly`; `None` when the polygon has fewer than three points,
/// non-finite coordinates, or is not simple enough for an ear to be found at some step (a
/// self-intersecting synthesized contour) — the caller then draws the outline only.
#[must_use]
pub(crate) fn triangulate(poly: &[DVec2]) -> Option<Vec<[usize; 3]>> {
    let n = poly.len();
    if n < 3 || poly.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let area2: f64 = (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum();
    if area2 == 0.0 {
        return None;
    }
    let sign = area2.signum();
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n - 2);
    while idx.len() > 3 {
        let m = idx.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (pa, pb, pc) = (poly[a], poly[b], poly[c]);
            if sign * (pb - pa).perp_dot(pc - pb) <= 0.0 {
                return false;
            }
            idx.iter()
                .filter(|&&j| j != a && j != b && j != c)
                .all(|&j| !inside(poly[j], pa, pb, pc, sign))
        })?;
        out.push([idx[(ear + m - 1) % m], idx[ear], idx[(ear + 1) % m]]);
        idx.remove(ear);
    }
    out.push([idx[0], idx[1], idx[2]]);
    Some(out)
}

/// Whether `p` lies in the closed triangle `a b c` of orientation `sign`.
fn inside(p: DVec2, a: DVec2, b: DVec2, c: DVec2, sign: f64) -> bool {
    sign * (b - a).perp_dot(p - a) >= 0.0
        && sign * (c - b).perp_dot(p - b) >= 0.0
        && sign * (a - c).perp_dot(p - c) >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(poly: &[DVec2], tris: &[[usize; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                0.5 * (poly[t[1]] - poly[t[0]])
                    .perp_dot(poly[t[2]] - poly[t[0]])
                    .abs()
            })
            .sum()
    }

    #[test]
    fn an_l_shape_is_covered_exactly_in_both_orientations() {
        let mut l = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        for _ in 0..2 {
            let tris = triangulate(&l).unwrap();
            assert_eq!(tris.len(), 4);
            assert!((area(&l, &tris) - 3.0).abs() < 1e-12);
            l.reverse();
        }
    }

    #[test]
    fn degenerate_polygons_are_refused() {
        assert!(triangulate(&[DVec2::ZERO, DVec2::X]).is_none());
        assert!(triangulate(&[DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)]).is_none());
        assert!(triangulate(&[DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]).is_none());
    }

    #[test]
    fn a_true_arm_contour_is_covered_by_its_area() {
        let scene = armsim::Preset::Paper.scene();
        let c = scene.truth(DVec2::new(150.0, 120.0)).unwrap().contour;
        let tris = triangulate(&c).unwrap();
        assert_eq!(tris.len(), c.len() - 2);
        let shoelace: f64 = (0..c.len())
            .map(|i| c[i].perp_dot(c[(i + 1) % c.len()]))
            .sum::<f64>()
            .abs()
            / 2.0;
        assert!((area(&c, &tris) - shoelace).abs() < 1e-6 * shoelace);
    }
}
