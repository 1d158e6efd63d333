//! The 2-D support region: short Delaunay triangles, short edges and lone points
//! (crate-private; the public face is [`SupportRegion`](super::SupportRegion)).

use spade::{DelaunayTriangulation, Point2, Triangulation};

use super::RegionError;
use super::bvh::Bvh;
use super::grid::{Buckets, Grid};
use super::points::PointSet;

/// The union of the members' Delaunay triangles whose three edges are all `≤ max_edge`, the
/// Delaunay edges `≤ max_edge` in no kept triangle, and the members in neither.
///
/// Containment tests only the triangles bucketed in the query's cell of a [`Grid`] over the
/// bounding box, and the nearest point descends a hierarchy of the boundary primitives'
/// boxes ([`Bvh`]; boundary edges, lone edges, lone points, in that order). Answers are those
/// of a linear scan over everything: among primitives at the same distance, the first in that
/// order wins.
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
    /// Boxed: as large as the rest, and only queries look at it.
    index: Box<Index>,
}

/// What queries use, built from the rest: the triangles' grid and buckets, and the
/// primitives' hierarchy and geometry.
#[derive(Debug, Clone, PartialEq)]
struct Index {
    grid: Grid,
    /// Kept triangles per cell.
    tri_cells: Buckets,
    /// Over the primitives: `0..boundary.len()` boundary edges, then lone edges, then lone
    /// points.
    prims: Bvh<2>,
    /// Each primitive as a segment, ready for [`Segment::dist2`] (a point has `d = 0`), in the
    /// hierarchy's leaf order ([`Bvh::order`])…
    segments: Vec<Segment>,
    /// …and its index among the primitives.
    prim_of: Vec<usize>,
}

/// A segment `a + t·d`, `t ∈ [0, 1]`, with `len2 = |d|²` computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    a: [f64; 2],
    d: [f64; 2],
    len2: f64,
}

impl Segment {
    fn new(a: [f64; 2], b: [f64; 2]) -> Self {
        let d = [b[0] - a[0], b[1] - a[1]];
        Self {
            a,
            d,
            len2: d[0] * d[0] + d[1] * d[1],
        }
    }

    /// Squared distance to `q`: the same arithmetic as `polygon::segment_dist2`, and for a point
    /// (`d = 0`) exactly `(q − a)²`.
    fn dist2(&self, q: [f64; 2]) -> f64 {
        let (a, d) = (self.a, self.d);
        let t = if self.len2 > 0.0 {
            (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / self.len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (dx, dy) = (q[0] - a[0] - t * d[0], q[1] - a[1] - t * d[1]);
        dx * dx + dy * dy
    }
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

/// The points of a 2-D point set as arrays.
fn planar_points(points: &PointSet) -> Vec<[f64; 2]> {
    (0..points.len())
        .map(|i| {
            let p = points.point(i);
            [p[0], p[1]]
        })
        .collect()
}

fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

impl Planar {
    /// # Errors
    /// [`RegionError::CoordinateOutOfRange`] for coordinates beyond spade's range.
    pub(crate) fn build(points: &PointSet, max_edge: f64) -> Result<Self, RegionError> {
        let n = points.len();
        let pts = planar_points(points);
        let mut tri: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
        // Vertex handle index -> lowest input index at that position.
        let mut owner: Vec<usize> = Vec::with_capacity(n);
        for (index, p) in pts.iter().enumerate() {
            for (component, &value) in p.iter().enumerate() {
                if value.abs() > spade::MAX_ALLOWED_VALUE {
                    return Err(RegionError::CoordinateOutOfRange {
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
                .map_err(|_| RegionError::CoordinateOutOfRange {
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
        Ok(Self::assemble(
            pts,
            triangles,
            boundary,
            lone_edges,
            lone_points,
        ))
    }

    /// The union of the given triangles (input indices, either orientation) and of the points
    /// in none of them. Triangles with a repeated index are refused; collinear ones are kept
    /// (they contain their segment).
    ///
    /// # Errors
    /// [`RegionError::TriangleIndex`] for an index out of range or repeated.
    pub(crate) fn from_triangles(
        points: &PointSet,
        mut triangles: Vec<[usize; 3]>,
    ) -> Result<Self, RegionError> {
        let n = points.len();
        let pts = planar_points(points);
        let mut covered = vec![false; n];
        for (k, t) in triangles.iter_mut().enumerate() {
            if t.iter().any(|&i| i >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(RegionError::TriangleIndex {
                    triangle: k,
                    points: n,
                });
            }
            if cross(pts[t[0]], pts[t[1]], pts[t[2]]) < 0.0 {
                t.swap(1, 2);
            }
            for &i in t.iter() {
                covered[i] = true;
            }
        }
        // Boundary: the edges of exactly one triangle, in ascending order of their ends.
        let mut edges: Vec<([usize; 2], [usize; 2])> = triangles
            .iter()
            .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
            .map(|e| ([e[0].min(e[1]), e[0].max(e[1])], e))
            .collect();
        edges.sort_unstable();
        let mut boundary = Vec::new();
        let mut i = 0;
        while i < edges.len() {
            let mut j = i + 1;
            while j < edges.len() && edges[j].0 == edges[i].0 {
                j += 1;
            }
            if j - i == 1 {
                boundary.push(edges[i].1);
            }
            i = j;
        }
        let lone_points = (0..n).filter(|&i| !covered[i]).collect();
        Ok(Self::assemble(
            pts,
            triangles,
            boundary,
            Vec::new(),
            lone_points,
        ))
    }

    /// The region from its parts, with its index.
    fn assemble(
        pts: Vec<[f64; 2]>,
        triangles: Vec<[usize; 3]>,
        boundary: Vec<[usize; 2]>,
        lone_edges: Vec<[usize; 2]>,
        lone_points: Vec<usize>,
    ) -> Self {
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
        let grid = Grid::new(bbox, triangles.len());
        let tri_cells = grid.buckets(tri_bbox.iter().copied());
        let prim_boxes: Vec<[[f64; 2]; 2]> = boundary
            .iter()
            .chain(&lone_edges)
            .map(|e| bbox_of(&[pts[e[0]], pts[e[1]]]))
            .chain(lone_points.iter().map(|&i| bbox_of(&[pts[i]])))
            .map(|b| [[b[0], b[1]], [b[2], b[3]]])
            .collect();
        let hierarchy = Bvh::new(&prim_boxes);
        let all: Vec<Segment> = boundary
            .iter()
            .chain(&lone_edges)
            .map(|e| Segment::new(pts[e[0]], pts[e[1]]))
            .chain(lone_points.iter().map(|&i| Segment::new(pts[i], pts[i])))
            .collect();
        let prim_of = hierarchy.order().to_vec();
        let segments = prim_of.iter().map(|&k| all[k]).collect();
        Self {
            pts,
            triangles,
            tri_bbox,
            boundary,
            lone_edges,
            lone_points,
            bbox,
            area,
            index: Box::new(Index {
                grid,
                tri_cells,
                prims: hierarchy,
                segments,
                prim_of,
            }),
        }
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

    /// Whether kept triangle `t` contains `q` (no tolerance).
    fn triangle_contains(&self, t: usize, q: [f64; 2]) -> bool {
        let (tri, b) = (&self.triangles[t], &self.tri_bbox[t]);
        q[0] >= b[0] && q[0] <= b[2] && q[1] >= b[1] && q[1] <= b[3] && {
            let (a, bb, c) = (self.pts[tri[0]], self.pts[tri[1]], self.pts[tri[2]]);
            cross(a, bb, q) >= 0.0 && cross(bb, c, q) >= 0.0 && cross(c, a, q) >= 0.0
        }
    }

    /// Whether `q` is inside a kept triangle (no tolerance): only the triangles of its cell
    /// can contain it.
    fn in_triangle(&self, q: [f64; 2]) -> bool {
        self.index
            .tri_cells
            .get(self.index.grid.cell_of(q))
            .iter()
            .any(|&t| self.triangle_contains(t, q))
    }

    /// The point of primitive `k` nearest to `q`.
    fn prim_nearest(&self, k: usize, q: [f64; 2]) -> [f64; 2] {
        let edges = self.boundary.len() + self.lone_edges.len();
        if k < edges {
            let e = self.edge(k);
            nearest_on_segment(q, self.pts[e[0]], self.pts[e[1]])
        } else {
            self.pts[self.lone_points[k - edges]]
        }
    }

    /// Edge `k` of the boundary edges followed by the lone edges.
    fn edge(&self, k: usize) -> [usize; 2] {
        match self.boundary.get(k) {
            Some(&e) => e,
            None => self.lone_edges[k - self.boundary.len()],
        }
    }

    /// The nearest primitive to `q` among those within squared distance `limit2` (ties: the
    /// lowest index) and its squared distance, or `None` when none is within `limit2` at a
    /// finite distance. With `first`, returns the first primitive found within `limit2`.
    fn nearest_prim(&self, q: [f64; 2], limit2: f64, first: bool) -> Option<(usize, f64)> {
        // Starting from (0, +∞), only a finite distance is ever taken, as in a linear scan.
        let (mut best_k, mut best_d2) = (0, f64::INFINITY);
        let ix = &*self.index;
        ix.prims.search(q, limit2, |position| {
            let d2 = ix.segments[position].dist2(q);
            let k = ix.prim_of[position];
            if d2 <= limit2 && (d2 < best_d2 || (d2 == best_d2 && k < best_k)) {
                (best_k, best_d2) = (k, d2);
                if first {
                    return -1.0;
                }
            }
            best_d2.min(limit2)
        });
        (best_d2 < f64::INFINITY).then_some((best_k, best_d2))
    }

    /// Whether `q` is within `tol` of the region. A NaN query is not contained.
    pub(crate) fn contains(&self, q: [f64; 2], tol: f64) -> bool {
        let b = &self.bbox;
        if !(q[0] >= b[0] - tol && q[0] <= b[2] + tol && q[1] >= b[1] - tol && q[1] <= b[3] + tol) {
            return false;
        }
        self.in_triangle(q) || self.nearest_prim(q, tol * tol, true).is_some()
    }

    /// Nearest point of the region to `q` and its distance (`q` itself with 0 inside) when
    /// that distance is at most `limit`; `None`, found sooner, when it is farther.
    pub(crate) fn nearest_within(&self, q: [f64; 2], limit: f64) -> Option<([f64; 2], f64)> {
        if self.in_triangle(q) {
            return Some((q, 0.0));
        }
        self.nearest_outside_within(q, limit)
    }

    /// [`nearest_within`](Self::nearest_within) for a `q` known to lie outside the region
    /// ([`contains`](Self::contains) said so): the triangles are not tested again.
    pub(crate) fn nearest_outside_within(
        &self,
        q: [f64; 2],
        limit: f64,
    ) -> Option<([f64; 2], f64)> {
        // Every `d2` with `sqrt(d2) ≤ limit` is `≤ limit2` (room for rounding).
        let limit2 = limit * limit * (1.0 + 1e-12);
        match self.nearest_prim(q, limit2, false) {
            Some((k, d2)) => {
                let d = d2.sqrt();
                (d <= limit).then(|| (self.prim_nearest(k, q), d))
            }
            // Every distance overflowed (an absurdly far query): `q` itself at +∞, as the scan.
            None if limit == f64::INFINITY => Some((q, f64::INFINITY)),
            None => None,
        }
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

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::super::grid::CELLS_PER_ITEM;
    use super::super::polygon::segment_dist2;
    use super::*;

    fn build(pts: &[[f64; 2]], max_edge: f64) -> Planar {
        Planar::build(&PointSet::try_from_points(pts).unwrap(), max_edge).unwrap()
    }

    /// The linear scans the index replaced: every kept triangle.
    fn scan_in_triangle(p: &Planar, q: [f64; 2]) -> bool {
        (0..p.triangles.len()).any(|t| p.triangle_contains(t, q))
    }

    /// The linear scan over every primitive, in order, the first of equals winning, with an
    /// early exit once a distance `≤ stop2` is found.
    fn scan_primitives(p: &Planar, q: [f64; 2], stop2: f64) -> (f64, [f64; 2]) {
        let mut best = (f64::INFINITY, q);
        for e in p.boundary.iter().chain(&p.lone_edges) {
            let (a, b) = (p.pts[e[0]], p.pts[e[1]]);
            let d2 = segment_dist2(q, a, b);
            if d2 < best.0 {
                best = (d2, nearest_on_segment(q, a, b));
                if d2 <= stop2 {
                    return best;
                }
            }
        }
        for &i in &p.lone_points {
            let c = p.pts[i];
            let d2 = (q[0] - c[0]).powi(2) + (q[1] - c[1]).powi(2);
            if d2 < best.0 {
                best = (d2, c);
                if d2 <= stop2 {
                    return best;
                }
            }
        }
        best
    }

    fn scan_contains(p: &Planar, q: [f64; 2], tol: f64) -> bool {
        let b = &p.bbox;
        (q[0] >= b[0] - tol && q[0] <= b[2] + tol && q[1] >= b[1] - tol && q[1] <= b[3] + tol)
            && (scan_in_triangle(p, q) || scan_primitives(p, q, tol * tol).0 <= tol * tol)
    }

    fn scan_nearest(p: &Planar, q: [f64; 2]) -> ([f64; 2], f64) {
        if scan_in_triangle(p, q) {
            return (q, 0.0);
        }
        let (d2, c) = scan_primitives(p, q, 0.0);
        (c, d2.sqrt())
    }

    /// The index's answers (grid and hierarchy) are the scans' answers, bit for bit, within
    /// and beyond `limit`.
    fn check_against_scan(p: &Planar, q: [f64; 2], tol: f64, limit: f64) {
        assert_eq!(
            p.contains(q, tol),
            scan_contains(p, q, tol),
            "contains {q:?}"
        );
        let (c, d) = scan_nearest(p, q);
        assert_eq!(
            p.nearest_within(q, f64::INFINITY),
            Some((c, d)),
            "nearest {q:?}"
        );
        let within = p.nearest_within(q, limit);
        if d <= limit {
            assert_eq!(within, Some((c, d)), "within {limit}: {q:?}");
        } else {
            assert_eq!(within, None, "beyond {limit}: {q:?}");
        }
        // The limit at the exact distance still finds it (ties are kept).
        assert_eq!(p.nearest_within(q, d), Some((c, d)), "at {d}: {q:?}");
    }

    /// Queries around the region: on a lattice through the points (exact ties between
    /// primitives), at the points, and far outside.
    fn probe(p: &Planar, tol: f64, limit: f64) {
        let b = p.bbox;
        let (w, h) = (b[2] - b[0], b[3] - b[1]);
        let s = w.max(h).max(1.0);
        for i in -4..=24 {
            for j in -4..=24 {
                let q = [
                    b[0] + w * f64::from(i) / 20.0,
                    b[1] + h * f64::from(j) / 20.0,
                ];
                check_against_scan(p, q, tol, limit);
            }
        }
        for &c in &p.pts {
            check_against_scan(p, c, tol, limit);
        }
        for q in [
            [-1e3 * s, 0.0],
            [1e3 * s, 1e3 * s],
            [b[0], 50.0 * s],
            [1e300, 1e300],
            [-1e300, b[1]],
        ] {
            check_against_scan(p, q, tol, limit);
        }
    }

    #[test]
    fn given_triangles_make_the_same_region_as_the_delaunay_ones() {
        // A ring of triangles around a hole: the same triangles, given in either orientation
        // and any order, answer as the region that chose them by edge length.
        let mut ring = Vec::new();
        for k in 0..24 {
            let a = std::f64::consts::TAU * f64::from(k) / 24.0;
            ring.push([4.0 * a.cos(), 4.0 * a.sin()]);
            ring.push([5.0 * a.cos(), 5.0 * a.sin()]);
        }
        let chosen = build(&ring, 1.6);
        let mut given: Vec<[usize; 3]> = chosen.triangles().to_vec();
        given.reverse();
        for t in given.iter_mut().step_by(2) {
            t.swap(0, 1);
        }
        let pts = PointSet::try_from_points(&ring).unwrap();
        let made = Planar::from_triangles(&pts, given).unwrap();
        assert_eq!(made.triangles().len(), chosen.triangles().len());
        assert!((made.area() - chosen.area()).abs() < 1e-9);
        assert!(made.lone_points().is_empty() && made.lone_edges().is_empty());
        let mut a: Vec<[usize; 2]> = made.boundary_edges().iter().map(|e| sorted(*e)).collect();
        let mut b: Vec<[usize; 2]> = chosen.boundary_edges().iter().map(|e| sorted(*e)).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
        probe(&made, 1e-9, 1.0);
        assert!(!made.contains([0.0, 0.0], 1e-9) && made.contains([4.5, 0.0], 1e-9));
        // Points in no triangle are lone points; bad triangles are refused.
        let extra =
            PointSet::try_from_points(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [5.0, 5.0]]).unwrap();
        let one = Planar::from_triangles(&extra, vec![[0, 1, 2]]).unwrap();
        assert_eq!(one.lone_points(), &[3]);
        probe(&one, 1e-9, 0.5);
        for bad in [[0, 1, 4], [0, 0, 1]] {
            assert_eq!(
                Planar::from_triangles(&extra, vec![[0, 1, 2], bad]).unwrap_err(),
                RegionError::TriangleIndex {
                    triangle: 1,
                    points: 4
                }
            );
        }
    }

    fn sorted([a, b]: [usize; 2]) -> [usize; 2] {
        [a.min(b), a.max(b)]
    }

    #[test]
    fn degenerate_regions_match_the_scan() {
        // Collinear points (lone edges and a lone point), horizontal and vertical.
        let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [10.0, 0.0]];
        probe(&build(&line, 1.5), 1e-9, 0.5);
        let column = [[3.0, 0.0], [3.0, 1.0], [3.0, 2.5], [3.0, 9.0]];
        probe(&build(&column, 1.5), 1e-9, 0.5);
        // A single point, and duplicates of it.
        probe(&build(&[[3.0, 4.0]], 1.0), 1e-9, 2.0);
        probe(&build(&[[3.0, 4.0], [3.0, 4.0]], 1.0), 1e-9, 2.0);
        // A single triangle.
        let tri = build(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], 2.0);
        assert_eq!(tri.triangles.len(), 1);
        probe(&tri, 1e-9, 0.3);
        // A ring of triangles around a hole, and a square lattice (many exact ties).
        let mut ring = Vec::new();
        for k in 0..24 {
            let a = std::f64::consts::TAU * f64::from(k) / 24.0;
            ring.push([4.0 * a.cos(), 4.0 * a.sin()]);
            ring.push([5.0 * a.cos(), 5.0 * a.sin()]);
        }
        let ring = build(&ring, 1.6);
        assert!(ring.area() > 0.0 && !ring.in_triangle([0.0, 0.0]));
        probe(&ring, 1e-9, 1.0);
        let lattice: Vec<[f64; 2]> = (0..36)
            .map(|k| [f64::from(k % 6), f64::from(k / 6)])
            .collect();
        probe(&build(&lattice, 1.0), 1e-9, 0.25);
    }

    #[test]
    fn the_grid_size_follows_the_item_count() {
        let pts: Vec<[f64; 2]> = (0..400)
            .map(|k| [f64::from(k % 20), f64::from(k / 20)])
            .collect();
        let p = build(&pts, 1.5);
        let items = p.triangles.len();
        let (cells, wanted) = (p.index.grid.len() as f64, CELLS_PER_ITEM * items as f64);
        assert!(
            cells >= 0.5 * wanted && cells <= 2.0 * wanted,
            "{cells} cells"
        );
        // A query's cell holds a handful of triangles, not all of them.
        let here = p
            .index
            .tri_cells
            .get(p.index.grid.cell_of([9.5, 9.5]))
            .len();
        assert!(here <= 24 && here * 20 < items, "{here} of {items}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn indexed_answers_equal_the_linear_scan(
            pts in prop::collection::vec(prop::array::uniform2(-5.0..5.0f64), 1..60),
            max_edge in 0.3..6.0f64,
            tol in prop::sample::select(vec![1e-9, 1e-3, 0.2]),
            limit in 0.0..4.0f64,
            qs in prop::collection::vec(prop::array::uniform2(-12.0..12.0f64), 32),
        ) {
            let p = build(&pts, max_edge);
            for q in qs {
                check_against_scan(&p, q, tol, limit);
            }
            for c in &p.pts {
                check_against_scan(&p, *c, tol, limit);
            }
        }

        #[test]
        fn indexed_answers_equal_the_scan_on_snapped_points(
            cells in prop::collection::vec((0..8i32, 0..8i32), 1..40),
            max_edge in 0.9..3.0f64,
            qs in prop::collection::vec((-8..24i32, -8..24i32), 32),
        ) {
            // Points and queries on lattices: collinear runs, duplicates and exact ties.
            let pts: Vec<[f64; 2]> =
                cells.iter().map(|&(i, j)| [f64::from(i), f64::from(j)]).collect();
            let p = build(&pts, max_edge);
            for (i, j) in qs {
                check_against_scan(&p, [f64::from(i) * 0.5, f64::from(j) * 0.5], 1e-9, 1.0);
            }
        }
    }
}
