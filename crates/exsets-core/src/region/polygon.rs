//! The exact 2-D fast path: Andrew's monotone chain with robust orientation predicates, and
//! containment / nearest point over the polygon's edges (crate-private).

use robust::{Coord, orient2d};

/// One counter-clockwise edge `a → a + d` with its outward unit normal `n` and offset `c = n·a`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Edge {
    a: [f64; 2],
    d: [f64; 2],
    inv_len2: f64,
    n: [f64; 2],
    c: f64,
}

/// A convex polygon with at least three vertices, counter-clockwise.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Polygon {
    /// Input indices of the vertices, counter-clockwise, starting at the lowest (x, y).
    ccw: Vec<usize>,
    edges: Vec<Edge>,
    /// `[min_x, min_y, max_x, max_y]` of the vertices.
    bbox: [f64; 4],
    area: f64,
}

impl Edge {
    /// Closest point of the edge to `q`.
    #[inline]
    fn closest(&self, q: [f64; 2]) -> [f64; 2] {
        let t = (((q[0] - self.a[0]) * self.d[0] + (q[1] - self.a[1]) * self.d[1]) * self.inv_len2)
            .clamp(0.0, 1.0);
        [self.a[0] + t * self.d[0], self.a[1] + t * self.d[1]]
    }
}

fn coord(p: [f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

impl Polygon {
    /// Convex hull of `pts`, pruned within `eps`: among points within `eps` of a hull vertex the
    /// lowest index stands for it, and a vertex within `eps` of the segment between its
    /// neighbours is dropped. `None` when fewer than three vertices survive (a thin set).
    pub(crate) fn build(pts: &[[f64; 2]], eps: f64) -> Option<Self> {
        let mut order: Vec<usize> = (0..pts.len()).collect();
        order.sort_by(|&i, &j| {
            pts[i][0]
                .total_cmp(&pts[j][0])
                .then(pts[i][1].total_cmp(&pts[j][1]))
                .then(i.cmp(&j))
        });
        order.dedup_by(|b, a| pts[*a] == pts[*b]);
        if order.len() < 3 {
            return None;
        }
        // Andrew's monotone chain; pops on `orient <= 0` so exactly collinear points are dropped.
        let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
        for pass in 0..2 {
            let start = hull.len();
            let iter: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
                Box::new(order.iter())
            } else {
                Box::new(order.iter().rev())
            };
            for &i in iter {
                while hull.len() >= start + 2 {
                    let a = pts[hull[hull.len() - 2]];
                    let b = pts[hull[hull.len() - 1]];
                    if orient2d(coord(a), coord(b), coord(pts[i])) <= 0.0 {
                        hull.pop();
                    } else {
                        break;
                    }
                }
                hull.push(i);
            }
            hull.pop();
        }
        // Near-duplicates: the lowest index within eps of each vertex stands for it.
        let eps2 = eps * eps;
        for v in &mut hull {
            let pv = pts[*v];
            if let Some(lowest) = (0..*v).find(|&j| {
                let (dx, dy) = (pts[j][0] - pv[0], pts[j][1] - pv[1]);
                dx * dx + dy * dy <= eps2
            }) {
                *v = lowest;
            }
        }
        hull.dedup();
        while hull.len() > 1 && hull.first() == hull.last() {
            hull.pop();
        }
        // Drop vertices within eps of the chord between their neighbours, until none is.
        let mut changed = true;
        while changed && hull.len() >= 3 {
            changed = false;
            let mut i = 0;
            while i < hull.len() && hull.len() >= 3 {
                let n = hull.len();
                let (a, b, c) = (
                    pts[hull[(i + n - 1) % n]],
                    pts[hull[i]],
                    pts[hull[(i + 1) % n]],
                );
                if segment_dist2(b, a, c) <= eps2 {
                    hull.remove(i);
                    changed = true;
                } else {
                    i += 1;
                }
            }
        }
        if hull.len() < 3 {
            return None;
        }
        // Start at the lowest (x, y) for a canonical order.
        let first = (0..hull.len())
            .min_by(|&i, &j| {
                let (p, q) = (pts[hull[i]], pts[hull[j]]);
                p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]))
            })
            .unwrap_or(0);
        hull.rotate_left(first);
        Some(Self::from_ccw(hull, pts))
    }

    fn from_ccw(ccw: Vec<usize>, pts: &[[f64; 2]]) -> Self {
        let n = ccw.len();
        let mut edges = Vec::with_capacity(n);
        let mut bbox = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut twice_area = 0.0;
        for i in 0..n {
            let a = pts[ccw[i]];
            let b = pts[ccw[(i + 1) % n]];
            let d = [b[0] - a[0], b[1] - a[1]];
            let len2 = d[0] * d[0] + d[1] * d[1];
            let len = len2.sqrt();
            let nrm = [d[1] / len, -d[0] / len];
            edges.push(Edge {
                a,
                d,
                inv_len2: 1.0 / len2,
                n: nrm,
                c: nrm[0] * a[0] + nrm[1] * a[1],
            });
            bbox = [
                bbox[0].min(a[0]),
                bbox[1].min(a[1]),
                bbox[2].max(a[0]),
                bbox[3].max(a[1]),
            ];
            twice_area += a[0] * b[1] - a[1] * b[0];
        }
        Self {
            ccw,
            edges,
            bbox,
            area: 0.5 * twice_area,
        }
    }

    /// Input indices of the vertices, counter-clockwise.
    pub(crate) fn ccw(&self) -> &[usize] {
        &self.ccw
    }

    pub(crate) fn area(&self) -> f64 {
        self.area
    }

    /// Whether `q` is within `tol` of the polygon. A NaN query is not contained.
    #[inline]
    pub(crate) fn contains(&self, q: [f64; 2], tol: f64) -> bool {
        let b = &self.bbox;
        // Written so that NaN fails every comparison and is rejected.
        if !(q[0] >= b[0] - tol && q[0] <= b[2] + tol && q[1] >= b[1] - tol && q[1] <= b[3] + tol) {
            return false;
        }
        let mut worst = f64::NEG_INFINITY;
        for e in &self.edges {
            let s = e.n[0] * q[0] + e.n[1] * q[1] - e.c;
            if s > tol {
                return false;
            }
            worst = worst.max(s);
        }
        worst <= 0.0 || self.boundary_dist2(q).0 <= tol * tol
    }

    /// Nearest point of the polygon to `q`, and its distance; `q` itself with 0 when inside.
    ///
    /// One pass: only edges that face `q` (positive signed distance) can hold the nearest
    /// point of a convex polygon, whether it lies inside the edge or at one of its ends.
    #[inline]
    pub(crate) fn nearest(&self, q: [f64; 2]) -> ([f64; 2], f64) {
        let mut best = (f64::INFINITY, q);
        for e in &self.edges {
            if e.n[0] * q[0] + e.n[1] * q[1] - e.c > 0.0 {
                let p = e.closest(q);
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let d2 = dx * dx + dy * dy;
                if d2 < best.0 {
                    best = (d2, p);
                }
            }
        }
        if best.0.is_finite() {
            (best.1, best.0.sqrt())
        } else {
            (q, 0.0)
        }
    }

    /// Squared distance to the boundary, and the nearest boundary point.
    fn boundary_dist2(&self, q: [f64; 2]) -> (f64, [f64; 2]) {
        let mut best = (f64::INFINITY, q);
        for e in &self.edges {
            let p = e.closest(q);
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let d2 = dx * dx + dy * dy;
            if d2 < best.0 {
                best = (d2, p);
            }
        }
        best
    }
}

/// Squared distance from `p` to the segment `a`–`b`.
pub(crate) fn segment_dist2(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (p[0] - a[0] - t * d[0], p[1] - a[1] - t * d[1]);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_with_edge_midpoint_and_centre() {
        let pts = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [0.0, 2.0],
            [1.0, 0.0],
            [1.0, 1.0],
        ];
        let p = Polygon::build(&pts, 1e-12).unwrap();
        assert_eq!(p.ccw(), &[0, 1, 2, 3]);
        assert!((p.area() - 4.0).abs() < 1e-12);
        assert!(p.contains([1.0, 1.0], 1e-9));
        assert!(p.contains([2.0 + 5e-10, 1.0], 1e-9));
        assert!(!p.contains([2.0 + 2e-9, 1.0], 1e-9));
        assert!(!p.contains([f64::NAN, 1.0], 1e-9));
        let (n, d) = p.nearest([3.0, 3.0]);
        assert!((d - 2f64.sqrt()).abs() < 1e-12 && n == [2.0, 2.0]);
    }

    #[test]
    fn near_duplicate_takes_lowest_index() {
        let pts = [
            [0.5, 0.5],
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [1.0 + 1e-13, 1e-13],
        ];
        let p = Polygon::build(&pts, 1e-9).unwrap();
        let mut v = p.ccw().to_vec();
        v.sort_unstable();
        assert_eq!(v, vec![1, 2, 3]);
    }

    #[test]
    fn thin_set_collapses() {
        let pts = [[0.0, 0.0], [1.0, 1e-12], [2.0, 0.0]];
        assert!(Polygon::build(&pts, 1e-9).is_none());
    }
}
