//! The 3-D region of given tetrahedra (crate-private; the public face is
//! [`SupportRegion::try_from_tetrahedra`](super::SupportRegion::try_from_tetrahedra)): the union
//! of the tetrahedra and of the points in none of them.

use super::RegionError;
use super::bvh::{Bvh, box_dist2};
use super::grid::Buckets;
use super::grid3::{Aabb, Grid3};
use super::points::{PointSet, dist2};

/// A union of tetrahedra and lone points in 3-D.
///
/// Containment tests the tetrahedra of the query's grid cell ([`Grid3`]) whose bounding box
/// holds it against their four face planes; the nearest point of a query outside is the
/// nearest point of the union's boundary (the faces of exactly one tetrahedron) or of a lone
/// point, found by a descent of a hierarchy of their bounding boxes ([`Bvh`]) that skips every
/// subtree and primitive whose box is farther than the best so far. Both give what a scan of
/// every tetrahedron and primitive gives.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Solid {
    /// Positively oriented (`(b − a) · ((c − a) × (d − a)) > 0`), as input indices.
    tets: Vec<[usize; 4]>,
    /// Per tetrahedron, its four outward face planes `(n, o)` with `|n| = 1`: `n · q − o` is the
    /// signed distance of `q` from the face's plane.
    planes: Vec<[[f64; 4]; 4]>,
    tet_bbox: Vec<Aabb>,
    /// Faces of exactly one tetrahedron, and lone points (`[i, i, i]`), ready for the nearest
    /// point, in the order of the hierarchy's leaves ([`Bvh::order`]).
    prims: Vec<Triangle>,
    prim_bbox: Vec<Aabb>,
    /// Each primitive's rank in ascending order of its corners (faces, then lone points): the
    /// order in which a scan breaks ties.
    prim_rank: Vec<usize>,
    lone_points: Vec<usize>,
    volume: f64,
    /// Behind a box, so that a region stays small beside the other kinds.
    index: Box<Index>,
}

/// The tetrahedra's grid over the points' box, and the primitives' hierarchy.
#[derive(Debug, Clone, PartialEq)]
struct Index {
    grid: Grid3,
    /// The tetrahedra per cell of `grid`.
    tet_cells: Buckets,
    prims: Bvh<3>,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn aabb(points: &[[f64; 3]]) -> Aabb {
    let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
    for p in points {
        for k in 0..3 {
            b[0][k] = b[0][k].min(p[k]);
            b[1][k] = b[1][k].max(p[k]);
        }
    }
    b
}

/// A triangle `a, b, c` (possibly a point, `a = b = c`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Triangle {
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
}

impl Triangle {
    /// The nearest point of the triangle to `p` (Ericson, *Real-Time Collision Detection*,
    /// §5.1.5: by the Voronoi regions of its vertices, edges and face).
    fn nearest(&self, p: [f64; 3]) -> [f64; 3] {
        let Self { a, b, c } = *self;
        let lerp = |u: [f64; 3], v: [f64; 3], t: f64| {
            [
                u[0] + t * (v[0] - u[0]),
                u[1] + t * (v[1] - u[1]),
                u[2] + t * (v[2] - u[2]),
            ]
        };
        let ab = sub(b, a);
        let ac = sub(c, a);
        let ap = sub(p, a);
        let d1 = dot(ab, ap);
        let d2 = dot(ac, ap);
        if d1 <= 0.0 && d2 <= 0.0 {
            return a;
        }
        let bp = sub(p, b);
        let d3 = dot(ab, bp);
        let d4 = dot(ac, bp);
        if d3 >= 0.0 && d4 <= d3 {
            return b;
        }
        let vc = d1 * d4 - d3 * d2;
        if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            return lerp(a, b, d1 / (d1 - d3));
        }
        let cp = sub(p, c);
        let d5 = dot(ab, cp);
        let d6 = dot(ac, cp);
        if d6 >= 0.0 && d5 <= d6 {
            return c;
        }
        let vb = d5 * d2 - d1 * d6;
        if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            return lerp(a, c, d2 / (d2 - d6));
        }
        let va = d3 * d6 - d5 * d4;
        if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
            return lerp(b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
        }
        let denom = va + vb + vc;
        if denom.abs() < f64::MIN_POSITIVE {
            // A degenerate (collinear) face whose regions above did not catch `p`: its
            // nearest vertex.
            return [a, b, c]
                .into_iter()
                .min_by(|u, v| dist2(&p, u).total_cmp(&dist2(&p, v)))
                .unwrap_or(a);
        }
        let v = vb / denom;
        let w = vc / denom;
        [
            a[0] + ab[0] * v + ac[0] * w,
            a[1] + ab[1] * v + ac[1] * w,
            a[2] + ab[2] * v + ac[2] * w,
        ]
    }
}

impl Solid {
    /// The union of `tets` (input indices, either orientation) over `points` and of the
    /// points in none of them.
    ///
    /// # Errors
    /// [`RegionError::TriangleIndex`] for a tetrahedron naming a point out of range or one point
    /// twice.
    pub(crate) fn from_tetrahedra(
        points: &PointSet,
        mut tets: Vec<[usize; 4]>,
    ) -> Result<Self, RegionError> {
        debug_assert_eq!(points.dim(), 3);
        let n = points.len();
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let p = points.point(i);
                [p[0], p[1], p[2]]
            })
            .collect();
        let mut covered = vec![false; n];
        let mut planes = Vec::with_capacity(tets.len());
        let mut tet_bbox = Vec::with_capacity(tets.len());
        let mut volume = 0.0;
        for (k, t) in tets.iter_mut().enumerate() {
            let distinct = (0..4).all(|i| (i + 1..4).all(|j| t[i] != t[j]));
            if t.iter().any(|&i| i >= n) || !distinct {
                return Err(RegionError::TriangleIndex {
                    triangle: k,
                    points: n,
                });
            }
            let [a, b, c, d] = t.map(|i| pts[i]);
            let six_v = dot(sub(b, a), cross(sub(c, a), sub(d, a)));
            if six_v < 0.0 {
                t.swap(2, 3);
            }
            volume += six_v.abs() / 6.0;
            // Face opposite vertex i; the opposite vertex lies on the inner side.
            let v = t.map(|i| pts[i]);
            planes.push(std::array::from_fn(|i| {
                let f: Vec<[f64; 3]> = (0..4).filter(|&j| j != i).map(|j| v[j]).collect();
                let mut nrm = cross(sub(f[1], f[0]), sub(f[2], f[0]));
                let len = dot(nrm, nrm).sqrt();
                if len > 0.0 {
                    nrm = nrm.map(|x| x / len);
                }
                let mut o = dot(nrm, f[0]);
                if dot(nrm, v[i]) - o > 0.0 {
                    nrm = nrm.map(|x| -x);
                    o = -o;
                }
                [nrm[0], nrm[1], nrm[2], o]
            }));
            tet_bbox.push(aabb(&v));
            for &i in t.iter() {
                covered[i] = true;
            }
        }
        // Boundary: faces of exactly one tetrahedron, in ascending order of their corners.
        let mut faces: Vec<[usize; 3]> = tets
            .iter()
            .flat_map(|t| {
                (0..4).map(move |i| {
                    let mut f = [0; 3];
                    let mut k = 0;
                    for (j, &v) in t.iter().enumerate() {
                        if j != i {
                            f[k] = v;
                            k += 1;
                        }
                    }
                    f.sort_unstable();
                    f
                })
            })
            .collect();
        faces.sort_unstable();
        let mut prims = Vec::new();
        let mut i = 0;
        while i < faces.len() {
            let mut j = i + 1;
            while j < faces.len() && faces[j] == faces[i] {
                j += 1;
            }
            if j - i == 1 {
                let [a, b, c] = faces[i].map(|v| pts[v]);
                prims.push(Triangle { a, b, c });
            }
            i = j;
        }
        let lone_points: Vec<usize> = (0..n).filter(|&i| !covered[i]).collect();
        prims.extend(lone_points.iter().map(|&i| Triangle {
            a: pts[i],
            b: pts[i],
            c: pts[i],
        }));
        let prim_bbox: Vec<Aabb> = prims.iter().map(|t| aabb(&[t.a, t.b, t.c])).collect();
        let (grid, tet_cells) = Grid3::with_buckets(aabb(&pts), &tet_bbox);
        let prim_index = Bvh::new(&prim_bbox);
        let prim_rank = prim_index.order().to_vec();
        let prims = prim_rank.iter().map(|&k| prims[k]).collect();
        let prim_bbox = prim_rank.iter().map(|&k| prim_bbox[k]).collect();
        Ok(Self {
            tets,
            planes,
            tet_bbox,
            prims,
            prim_bbox,
            prim_rank,
            lone_points,
            volume,
            index: Box::new(Index {
                grid,
                tet_cells,
                prims: prim_index,
            }),
        })
    }

    pub(crate) fn tetrahedra(&self) -> &[[usize; 4]] {
        &self.tets
    }

    pub(crate) fn lone_points(&self) -> &[usize] {
        &self.lone_points
    }

    pub(crate) fn volume(&self) -> f64 {
        self.volume
    }

    /// Whether `q` lies inside a tetrahedron, or within `tol` of the union.
    pub(crate) fn contains(&self, q: [f64; 3], tol: f64) -> bool {
        self.nearest_within(q, tol).is_some()
    }

    /// The nearest point of the union to `q` and its distance (`q` itself and 0 inside a
    /// tetrahedron), or `None` when it lies farther than `limit`.
    pub(crate) fn nearest_within(&self, q: [f64; 3], limit: f64) -> Option<([f64; 3], f64)> {
        let inside = |t: usize| {
            box_dist2(&self.tet_bbox[t], q) <= 0.0
                && self.planes[t]
                    .iter()
                    .all(|p| p[0] * q[0] + p[1] * q[1] + p[2] * q[2] - p[3] <= 0.0)
        };
        // A tetrahedron that holds `q` has a box that holds it, and so is in `q`'s cell.
        let ix = &*self.index;
        if ix
            .tet_cells
            .get(ix.grid.cell_of(q))
            .iter()
            .any(|&t| inside(t))
        {
            return Some((q, 0.0));
        }
        self.nearest_outside_within(q, limit)
    }

    /// [`nearest_within`](Self::nearest_within) for a `q` known to lie outside the union
    /// ([`contains`](Self::contains) said so): the tetrahedra are not tested again.
    pub(crate) fn nearest_outside_within(
        &self,
        q: [f64; 3],
        limit: f64,
    ) -> Option<([f64; 3], f64)> {
        // Every `d2` with `sqrt(d2) ≤ limit` is `≤ best2` (room for rounding), so a point
        // exactly `limit` away, a tie with a distance found elsewhere, is found.
        let limit2 = limit * limit * (1.0 + 1e-12);
        // The scan's answer in any order: the nearest primitive, the last in rank among equally
        // near ones (the scan replaces its best on a tie).
        let mut best: Option<(usize, [f64; 3], f64)> = None;
        let mut best2 = limit2;
        self.index.prims.search(q, limit2, |k| {
            if box_dist2(&self.prim_bbox[k], q) <= best2 {
                let p = self.prims[k].nearest(q);
                let d2 = dist2(&p, &q);
                let rank = self.prim_rank[k];
                if d2 <= best2 && best.is_none_or(|(b, _, bd2)| d2 < bd2 || rank > b) {
                    best2 = d2;
                    best = Some((rank, p, d2));
                }
            }
            best2
        });
        let best = best.map(|(_, p, d2)| (p, d2.sqrt()));
        best.filter(|&(_, d)| d <= limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_cube() -> (PointSet, Vec<[usize; 4]>) {
        let mut pts = Vec::new();
        for i in 0..8 {
            pts.push([f64::from(i & 1), f64::from((i >> 1) & 1), f64::from(i >> 2)]);
        }
        // A far point in no tetrahedron.
        pts.push([5.0, 0.5, 0.5]);
        let tets = super::super::tetrahedralize(&pts[..8]);
        (PointSet::try_from_points(&pts).unwrap(), tets)
    }

    #[test]
    fn a_cube_of_tetrahedra_contains_and_clamps() {
        let (points, tets) = unit_cube();
        let s = Solid::from_tetrahedra(&points, tets).unwrap();
        assert!((s.volume() - 1.0).abs() < 1e-12);
        assert_eq!(s.lone_points(), &[8]);
        assert!(s.contains([0.5, 0.5, 0.5], 0.0));
        assert!(s.contains([1.0, 1.0, 1.0], 0.0));
        assert!(!s.contains([1.5, 0.5, 0.5], 0.1));
        assert!(s.contains([5.0, 0.5, 0.5], 1e-9));
        // Nearest to a point beside a face, an edge and a corner.
        let (p, d) = s.nearest_within([1.5, 0.5, 0.5], f64::INFINITY).unwrap();
        assert!(
            (d - 0.5).abs() < 1e-12 && (p[0] - 1.0).abs() < 1e-12,
            "{p:?}"
        );
        let (p, d) = s.nearest_within([2.0, 2.0, 0.5], f64::INFINITY).unwrap();
        assert!((d - 2.0_f64.sqrt()).abs() < 1e-12, "{p:?} {d}");
        let (p, d) = s.nearest_within([-1.0, -1.0, -1.0], f64::INFINITY).unwrap();
        assert!((d - 3.0_f64.sqrt()).abs() < 1e-12 && p == [0.0; 3]);
        // Nearer the lone point than the cube.
        let (p, d) = s.nearest_within([4.0, 0.5, 0.5], f64::INFINITY).unwrap();
        assert!((d - 1.0).abs() < 1e-12 && p == [5.0, 0.5, 0.5]);
        assert!(s.nearest_within([3.0, 0.5, 0.5], 1.0).is_none());
    }

    /// What the grid and the hierarchy replace: every tetrahedron, then every primitive, in
    /// rank order.
    fn scan(s: &Solid, q: [f64; 3], limit: f64) -> Option<([f64; 3], f64)> {
        for (t, planes) in s.planes.iter().enumerate() {
            if box_dist2(&s.tet_bbox[t], q) <= 0.0
                && planes
                    .iter()
                    .all(|p| p[0] * q[0] + p[1] * q[1] + p[2] * q[2] - p[3] <= 0.0)
            {
                return Some((q, 0.0));
            }
        }
        let mut best2 = limit * limit * (1.0 + 1e-12);
        let mut best = None;
        let mut by_rank: Vec<usize> = (0..s.prims.len()).collect();
        by_rank.sort_unstable_by_key(|&k| s.prim_rank[k]);
        for (prim, b) in by_rank.iter().map(|&k| (&s.prims[k], &s.prim_bbox[k])) {
            if box_dist2(b, q) > best2 {
                continue;
            }
            let p = prim.nearest(q);
            let d2 = dist2(&p, &q);
            if d2 <= best2 {
                best2 = d2;
                best = Some((p, d2.sqrt()));
            }
        }
        best.filter(|&(_, d)| d <= limit)
    }

    /// The index's answers equal a scan's, bit for bit, on regions of many tetrahedra with holes
    /// and lone points, a flat one among them, at queries inside, near, between and far.
    #[test]
    fn indexed_answers_equal_a_scan_of_every_tetrahedron_and_face() {
        let mut rng = crate::rng::SplitMix64::new(41);
        for case in 0..12 {
            let n = [12, 40, 150, 400][case % 4];
            let flat = case == 5;
            let mut pts: Vec<[f64; 3]> = (0..n)
                .map(|_| {
                    let z = if flat { 0.25 } else { rng.uniform() * 3.0 };
                    [rng.uniform() * 10.0, rng.uniform() * 4.0 - 2.0, z]
                })
                .collect();
            // Repeated coordinates make ties between equally near faces.
            if case % 3 == 1 {
                for p in &mut pts {
                    *p = p.map(|v| (v * 2.0).round() / 2.0 + 1e-3 * rng.uniform());
                }
            }
            let all = if flat {
                Vec::new()
            } else {
                super::super::tetrahedralize(&pts)
            };
            // Keep about two thirds: holes, tunnels and lone points.
            let tets: Vec<[usize; 4]> = all.into_iter().filter(|_| rng.uniform() < 0.65).collect();
            let points = PointSet::try_from_points(&pts).unwrap();
            let s = Solid::from_tetrahedra(&points, tets).unwrap();
            for _ in 0..400 {
                let q = [
                    rng.uniform() * 16.0 - 3.0,
                    rng.uniform() * 8.0 - 4.0,
                    rng.uniform() * 5.0 - 1.0,
                ];
                for limit in [f64::INFINITY, 0.3, 0.0] {
                    assert_eq!(
                        s.nearest_within(q, limit),
                        scan(&s, q, limit),
                        "case {case}, {q:?} within {limit}"
                    );
                    assert_eq!(
                        s.contains(q, limit.min(1.0)),
                        scan(&s, q, limit.min(1.0)).is_some(),
                        "case {case}, {q:?}"
                    );
                }
            }
            // At the points themselves, where faces meet.
            for p in pts.iter().step_by(7) {
                assert_eq!(
                    s.nearest_within(*p, 1e-9),
                    scan(&s, *p, 1e-9),
                    "case {case}"
                );
            }
        }
    }

    #[test]
    fn bad_tetrahedra_are_refused() {
        let (points, _) = unit_cube();
        for bad in [[0, 1, 2, 2], [0, 1, 2, 9]] {
            assert!(matches!(
                Solid::from_tetrahedra(&points, vec![[0, 1, 2, 4], bad]),
                Err(RegionError::TriangleIndex { triangle: 1, .. })
            ));
        }
    }

    #[test]
    fn the_nearest_point_of_a_triangle_matches_a_dense_search() {
        let t = Triangle {
            a: [0.0, 0.0, 0.0],
            b: [2.0, 0.0, 0.5],
            c: [0.5, 1.5, -0.5],
        };
        let mut h = 3_u64;
        let mut next = || {
            h = h.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            ((h >> 11) as f64 / (1_u64 << 53) as f64) * 6.0 - 3.0
        };
        for _ in 0..200 {
            let q = [next(), next(), next()];
            let p = t.nearest(q);
            let got = dot(sub(p, q), sub(p, q));
            let mut best = f64::INFINITY;
            for i in 0..=200 {
                for j in 0..=(200 - i) {
                    let (u, v) = (f64::from(i) / 200.0, f64::from(j) / 200.0);
                    let s = [
                        t.a[0] + u * (t.b[0] - t.a[0]) + v * (t.c[0] - t.a[0]),
                        t.a[1] + u * (t.b[1] - t.a[1]) + v * (t.c[1] - t.a[1]),
                        t.a[2] + u * (t.b[2] - t.a[2]) + v * (t.c[2] - t.a[2]),
                    ];
                    best = best.min(dot(sub(s, q), sub(s, q)));
                }
            }
            assert!(
                got <= best + 1e-12 && got >= best - 0.05,
                "{q:?}: {got} vs {best}"
            );
        }
    }
}
