//! The 2-D support region: short Delaunay triangles, short edges and lone points
//! (crate-private; the public face is [`SupportRegion`](super::SupportRegion)).

use spade::{DelaunayTriangulation, Point2, Triangulation};

use super::HullError;
use super::points::PointSet;
use super::polygon::segment_dist2;

/// The union of the members' Delaunay triangles whose three edges are all `≤ max_edge`, the
/// Delaunay edges `≤ max_edge` in no kept triangle, and the members in neither.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Planar {
    pts: Vec<[f64; 2]>,
    /// Kept triangles, counter-clockwise, as input indices.
    triangles: Vec<[usize; 3]>,
    /// `[min_x, min_y, max_x, max_y]` per kept triangle.
    tri_bbox: Vec<[f64; 4]>,
    /// Edges of exactly one kept triangle: the union's boundary.
    boundary: Vec<[usize; 2]>,
    /// Short edges in no kept triangle.
    lone_edges: Vec<[usize; 2]>,
    /// Members in no kept triangle or edge.
    lone_points: Vec<usize>,
    bbox: [f64; 4],
    area: f64,
}

fn bbox_of(ps: &[[f64; 2]]) -> [f64; 4] {
    ps.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

impl Planar {
    /// # Errors
    /// [`HullError::CoordinateOutOfRange`] for coordinates beyond spade's range.
    pub(crate) fn build(points: &PointSet, max_edge: f64) -> Result<Self, HullError> {
        let n = points.len();
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let p = points.point(i);
                [p[0], p[1]]
            })
            .collect();
        let mut tri: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
        // Vertex handle index -> lowest input index at that position.
        let mut owner: Vec<usize> = Vec::with_capacity(n);
        for (index, p) in pts.iter().enumerate() {
            for (component, &value) in p.iter().enumerate() {
                if value.abs() > spade::MAX_ALLOWED_VALUE {
                    return Err(HullError::CoordinateOutOfRange {
                        index,
                        component,
                        value,
                    });
                }
            }
            // spade rejects non-zero magnitudes below MIN_ALLOWED_VALUE; they are zero here.
            let flush = |v: f64| {
                if v.abs() < spade::MIN_ALLOWED_VALUE {
                    0.0
                } else {
                    v
                }
            };
            let h = tri
                .insert(Point2::new(flush(p[0]), flush(p[1])))
                .map_err(|_| HullError::CoordinateOutOfRange {
                    index,
                    component: 0,
                    value: p[0],
                })?;
            if h.index() >= owner.len() {
                owner.resize(h.index() + 1, usize::MAX);
            }
            if owner[h.index()] == usize::MAX {
                owner[h.index()] = index;
            }
        }
        let max2 = max_edge * max_edge;
        let mut kept = vec![false; tri.num_all_faces()];
        let mut triangles = Vec::new();
        for f in tri.inner_faces() {
            let short = f.adjacent_edges().iter().all(|e| e.length_2() <= max2);
            if short {
                kept[f.fix().index()] = true;
                let v = f.vertices();
                triangles.push([
                    owner[v[0].fix().index()],
                    owner[v[1].fix().index()],
                    owner[v[2].fix().index()],
                ]);
            }
        }
        let mut covered = vec![false; n];
        for t in &triangles {
            for &i in t {
                covered[i] = true;
            }
        }
        let mut boundary = Vec::new();
        let mut lone_edges = Vec::new();
        for e in tri.undirected_edges() {
            let d = e.as_directed();
            let in_kept = |face: Option<usize>| face.is_some_and(|i| kept[i]);
            let left = in_kept(d.face().as_inner().map(|f| f.fix().index()));
            let right = in_kept(d.rev().face().as_inner().map(|f| f.fix().index()));
            let [a, b] = e.vertices();
            let ends = [owner[a.fix().index()], owner[b.fix().index()]];
            match (left, right) {
                (true, true) => {}
                (true, false) | (false, true) => boundary.push(ends),
                (false, false) if e.length_2() <= max2 => {
                    covered[ends[0]] = true;
                    covered[ends[1]] = true;
                    lone_edges.push(ends);
                }
                (false, false) => {}
            }
        }
        let lone_points = tri
            .vertices()
            .map(|v| owner[v.fix().index()])
            .filter(|&i| !covered[i])
            .collect::<Vec<_>>();
        let tri_bbox: Vec<[f64; 4]> = triangles
            .iter()
            .map(|t| bbox_of(&[pts[t[0]], pts[t[1]], pts[t[2]]]))
            .collect();
        let area = triangles
            .iter()
            .map(|t| 0.5 * cross(pts[t[0]], pts[t[1]], pts[t[2]]).abs())
            .sum();
        let bbox = bbox_of(&pts);
        let mut lone_points = lone_points;
        lone_points.sort_unstable();
        Ok(Self {
            pts,
            triangles,
            tri_bbox,
            boundary,
            lone_edges,
            lone_points,
            bbox,
            area,
        })
    }

    pub(crate) fn triangles(&self) -> &[[usize; 3]] {
        &self.triangles
    }

    pub(crate) fn lone_edges(&self) -> &[[usize; 2]] {
        &self.lone_edges
    }

    pub(crate) fn boundary_edges(&self) -> &[[usize; 2]] {
        &self.boundary
    }

    pub(crate) fn lone_points(&self) -> &[usize] {
        &self.lone_points
    }

    pub(crate) fn area(&self) -> f64 {
        self.area
    }

    /// Whether `q` is inside a kept triangle (no tolerance).
    fn in_triangle(&self, q: [f64; 2]) -> bool {
        self.triangles.iter().zip(&self.tri_bbox).any(|(t, b)| {
            q[0] >= b[0] && q[0] <= b[2] && q[1] >= b[1] && q[1] <= b[3] && {
                let (a, bb, c) = (self.pts[t[0]], self.pts[t[1]], self.pts[t[2]]);
                cross(a, bb, q) >= 0.0 && cross(bb, c, q) >= 0.0 && cross(c, a, q) >= 0.0
            }
        })
    }

    /// Squared distance to the nearest edge or lone point, the point, with an early exit once
    /// a distance `≤ stop2` is found.
    fn primitive_dist2(&self, q: [f64; 2], stop2: f64) -> (f64, [f64; 2]) {
        let mut best = (f64::INFINITY, q);
        for e in self.boundary.iter().chain(&self.lone_edges) {
            let (a, b) = (self.pts[e[0]], self.pts[e[1]]);
            let d2 = segment_dist2(q, a, b);
            if d2 < best.0 {
                best = (d2, nearest_on_segment(q, a, b));
                if d2 <= stop2 {
                    return best;
                }
            }
        }
        for &i in &self.lone_points {
            let p = self.pts[i];
            let d2 = (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2);
            if d2 < best.0 {
                best = (d2, p);
                if d2 <= stop2 {
                    return best;
                }
            }
        }
        best
    }

    /// Whether `q` is within `tol` of the region. A NaN query is not contained.
    pub(crate) fn contains(&self, q: [f64; 2], tol: f64) -> bool {
        let b = &self.bbox;
        if !(q[0] >= b[0] - tol && q[0] <= b[2] + tol && q[1] >= b[1] - tol && q[1] <= b[3] + tol) {
            return false;
        }
        self.in_triangle(q) || self.primitive_dist2(q, tol * tol).0 <= tol * tol
    }

    /// Nearest point of the region and its distance; `q` itself with 0 when inside.
    pub(crate) fn nearest(&self, q: [f64; 2]) -> ([f64; 2], f64) {
        if self.in_triangle(q) {
            return (q, 0.0);
        }
        let (d2, p) = self.primitive_dist2(q, 0.0);
        (p, d2.sqrt())
    }
}

fn nearest_on_segment(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    [a[0] + t * d[0], a[1] + t * d[1]]
}
