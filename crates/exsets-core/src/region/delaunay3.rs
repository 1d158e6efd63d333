//! The Delaunay tetrahedralization of 3-D points (crate-private): Bowyer–Watson insertion with
//! Shewchuk's exact `orient3d` / `insphere` predicates (the `robust` crate, as spade uses in 2-D).
//!
//! Points are inserted in Morton order, each located by a visibility walk from the last new
//! tetrahedron, and the tetrahedra whose circumsphere strictly contains it are replaced by the
//! cone from it over their boundary. Before insertion the points are moved by a deterministic
//! jitter of `1e-9 ×` their extent, so that cospherical and coplanar inputs (a parameter grid)
//! are in general position and every cavity is star-shaped; the exact predicates then never
//! disagree with each other. The tetrahedra returned are those of the jittered points, which
//! triangulate the input points as well (a tetrahedron that is flat in the input coordinates is
//! dropped).

use std::collections::HashMap;

use robust::{Coord3D, insphere, orient3d};

use super::points::lexicographic;

/// No neighbour across a face.
const NONE: u32 = u32::MAX;

/// Positively oriented tetrahedra (`orient3d(a, b, c, d) > 0`) of the Delaunay tetrahedralization
/// of `points`, as input indices.
///
/// Points at one position are represented by the lowest index (the others are in no
/// tetrahedron); fewer than four distinct points, or coplanar ones, give no tetrahedron.
pub(crate) fn tetrahedralize(points: &[[f64; 3]]) -> Vec<[usize; 4]> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| lexicographic(&points[a], &points[b]).then(a.cmp(&b)));
    order.dedup_by(|b, a| points[*a] == points[*b]);
    if order.len() < 4 {
        return Vec::new();
    }
    let (lo, hi) = bounds(order.iter().map(|&i| points[i]));
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if !(extent > 0.0 && extent.is_finite()) {
        return Vec::new();
    }
    // The predicates are exact only while their products of five coordinate differences
    // (the enclosing tetrahedron's included) neither overflow nor underflow. Scaled by a
    // power of two, which is exact, every predicate has the sign it has unscaled: the
    // points are scaled so that their extent is about 1, with no coordinate beyond 2^200.
    let magnitude = lo.iter().chain(&hi).fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut exponent = extent.log2().floor() as i32;
    exponent = exponent.max(magnitude.log2().floor() as i32 - 200);
    let scale = 2.0_f64.powi(-exponent.clamp(-1000, 1000));
    let scaled: Vec<[f64; 3]> = points.iter().map(|p| p.map(|v| v * scale)).collect();
    let points = &scaled[..];
    let (lo, hi) = (lo.map(|v| v * scale), hi.map(|v| v * scale));
    let extent = extent * scale;
    // Morton order of the distinct points keeps each walk short.
    let cell = |v: f64, k: usize| (((v - lo[k]) / extent) * 1023.0).clamp(0.0, 1023.0) as u32;
    order.sort_by_key(|&i| {
        let p = points[i];
        morton([cell(p[0], 0), cell(p[1], 1), cell(p[2], 2)])
    });
    let jitter = extent * 1e-9;
    let jittered: Vec<[f64; 3]> = order
        .iter()
        .map(|&i| {
            let p = points[i];
            let mut h = (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0xd1b5_4a32_d192_ed03;
            std::array::from_fn(|k| {
                h = splitmix(h);
                let unit = (h >> 11) as f64 / (1_u64 << 53) as f64;
                p[k] + jitter * (2.0 * unit - 1.0)
            })
        })
        .collect();
    let mut mesh = Mesh::enclosing(&jittered, lo, hi, extent);
    for v in 0..jittered.len() {
        mesh.insert(v as u32);
    }
    let real = jittered.len() as u32;
    let c = |i: usize| coord(points[i]);
    let mut out = Vec::new();
    for t in 0..mesh.verts.len() {
        if !mesh.alive[t] || mesh.verts[t].iter().any(|&v| v >= real) {
            continue;
        }
        let mut tet = mesh.verts[t].map(|v| order[v as usize]);
        let o = orient3d(c(tet[0]), c(tet[1]), c(tet[2]), c(tet[3]));
        if o == 0.0 {
            continue;
        }
        if o < 0.0 {
            tet.swap(2, 3);
        }
        out.push(tet);
    }
    out.sort_unstable();
    out
}

fn bounds(points: impl Iterator<Item = [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// One SplitMix64 step from state `z`: a 64-bit hash of `z`.
fn splitmix(z: u64) -> u64 {
    crate::rng::SplitMix64::new(z).next_u64()
}

/// Interleaves the low 10 bits of each coordinate.
fn morton(c: [u32; 3]) -> u32 {
    let spread = |mut x: u32| {
        x &= 0x3ff;
        x = (x | (x << 16)) & 0x0300_00ff;
        x = (x | (x << 8)) & 0x0300_f00f;
        x = (x | (x << 4)) & 0x030c_30c3;
        (x | (x << 2)) & 0x0924_9249
    };
    spread(c[0]) | (spread(c[1]) << 1) | (spread(c[2]) << 2)
}

fn coord(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// The triangulation under construction: the points, then the four vertices of an enclosing
/// tetrahedron; per tetrahedron its vertices (positively oriented) and the neighbour across the
/// face opposite each vertex.
struct Mesh {
    pts: Vec<[f64; 3]>,
    verts: Vec<[u32; 4]>,
    nbrs: Vec<[u32; 4]>,
    alive: Vec<bool>,
    free: Vec<u32>,
    /// A live tetrahedron to start the next walk from.
    last: u32,
    // Scratch, kept between insertions.
    in_cavity: Vec<bool>,
    cavity: Vec<u32>,
    stack: Vec<u32>,
    created: Vec<u32>,
    /// Per edge of a new tetrahedron opposite `q`, the first new tetrahedron met on it and the
    /// face.
    edges: HashMap<(u32, u32), (u32, usize)>,
}

impl Mesh {
    /// A mesh of one tetrahedron that encloses the box `lo..hi` by far (its vertices are 10⁴
    /// box extents away, so only near-flat tetrahedra on the points' hull are lost to it).
    fn enclosing(points: &[[f64; 3]], lo: [f64; 3], hi: [f64; 3], extent: f64) -> Self {
        let c: [f64; 3] = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
        let r = 1e4 * extent;
        let mut pts = points.to_vec();
        for s in [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ] {
            pts.push(std::array::from_fn(|k| c[k] + r * s[k]));
        }
        let n = points.len() as u32;
        let mut tet = [n, n + 1, n + 2, n + 3];
        let p = |v: u32| coord(pts[v as usize]);
        if orient3d(p(tet[0]), p(tet[1]), p(tet[2]), p(tet[3])) < 0.0 {
            tet.swap(2, 3);
        }
        Self {
            pts,
            verts: vec![tet],
            nbrs: vec![[NONE; 4]],
            alive: vec![true],
            free: Vec::new(),
            last: 0,
            in_cavity: vec![false],
            cavity: Vec::new(),
            stack: Vec::new(),
            created: Vec::new(),
            edges: HashMap::new(),
        }
    }

    fn p(&self, v: u32) -> Coord3D<f64> {
        coord(self.pts[v as usize])
    }

    /// The orientation of tetrahedron `t` with vertex `i` replaced by `q`.
    fn orient_with(&self, t: u32, i: usize, q: u32) -> f64 {
        let mut v = self.verts[t as usize];
        v[i] = q;
        orient3d(self.p(v[0]), self.p(v[1]), self.p(v[2]), self.p(v[3]))
    }

    /// A tetrahedron containing point `q` (closed), by a visibility walk from `last`; the faces
    /// are tried in an order that rotates with the step, so the walk cannot cycle.
    fn locate(&self, q: u32) -> u32 {
        let mut t = self.last;
        let mut step = 0_usize;
        'walk: loop {
            step += 1;
            for k in 0..4 {
                let i = (k + step) % 4;
                if self.orient_with(t, i, q) < 0.0 {
                    let next = self.nbrs[t as usize][i];
                    if next != NONE {
                        t = next;
                        continue 'walk;
                    }
                }
            }
            return t;
        }
    }

    fn in_sphere(&self, t: u32, q: u32) -> bool {
        let v = self.verts[t as usize];
        insphere(
            self.p(v[0]),
            self.p(v[1]),
            self.p(v[2]),
            self.p(v[3]),
            self.p(q),
        ) > 0.0
    }

    fn alloc(&mut self, verts: [u32; 4]) -> u32 {
        if let Some(t) = self.free.pop() {
            self.verts[t as usize] = verts;
            self.nbrs[t as usize] = [NONE; 4];
            self.alive[t as usize] = true;
            self.in_cavity[t as usize] = false;
            t
        } else {
            self.verts.push(verts);
            self.nbrs.push([NONE; 4]);
            self.alive.push(true);
            self.in_cavity.push(false);
            (self.verts.len() - 1) as u32
        }
    }

    fn insert(&mut self, q: u32) {
        let start = self.locate(q);
        // The cavity: every tetrahedron connected to `start` whose circumsphere holds `q`.
        self.cavity.clear();
        self.stack.clear();
        self.stack.push(start);
        self.in_cavity[start as usize] = true;
        while let Some(t) = self.stack.pop() {
            self.cavity.push(t);
            for &n in &self.nbrs[t as usize] {
                if n != NONE && !self.in_cavity[n as usize] && self.in_sphere(n, q) {
                    self.in_cavity[n as usize] = true;
                    self.stack.push(n);
                }
            }
        }
        // Cone from `q` over the cavity's boundary faces.
        let mut created = std::mem::take(&mut self.created);
        created.clear();
        let cavity = std::mem::take(&mut self.cavity);
        for &t in &cavity {
            for i in 0..4 {
                let outer = self.nbrs[t as usize][i];
                if outer != NONE && self.in_cavity[outer as usize] {
                    continue;
                }
                let mut v = self.verts[t as usize];
                v[i] = q;
                let new = self.alloc(v);
                // Across the face opposite `q` lies `outer`.
                self.nbrs[new as usize][i] = outer;
                if outer != NONE {
                    let back = self.nbrs[outer as usize]
                        .iter()
                        .position(|&x| x == t)
                        .expect("neighbours are symmetric");
                    self.nbrs[outer as usize][back] = new;
                }
                created.push(new);
            }
        }
        for &t in &cavity {
            self.alive[t as usize] = false;
            self.in_cavity[t as usize] = false;
            self.free.push(t);
        }
        self.cavity = cavity;
        // Link the new tetrahedra to each other across their faces through `q`: the face
        // opposite vertex `j ≠ q` is shared by the new tetrahedron on the same edge (the two
        // vertices other than `q` and `j`).
        let mut edges = std::mem::take(&mut self.edges);
        edges.clear();
        for &t in &created {
            let v = self.verts[t as usize];
            for j in 0..4 {
                if v[j] == q {
                    continue;
                }
                let mut e = v.iter().copied().filter(|&x| x != q && x != v[j]);
                let (a, b) = (e.next().unwrap_or(NONE), e.next().unwrap_or(NONE));
                let key = (a.min(b), a.max(b));
                if let Some((other, k)) = edges.remove(&key) {
                    self.nbrs[t as usize][j] = other;
                    self.nbrs[other as usize][k] = t;
                } else {
                    edges.insert(key, (t, j));
                }
            }
        }
        debug_assert!(edges.is_empty(), "the cavity's boundary is closed");
        self.last = created[0];
        self.created = created;
        self.edges = edges;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn volume(points: &[[f64; 3]], t: [usize; 4]) -> f64 {
        let [a, b, c, d] = t.map(|i| points[i]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let w = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
        (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0]))
            .abs()
            / 6.0
    }

    fn hull_volume_of_cube_grid(n: usize) -> (Vec<[f64; 3]>, f64) {
        let mut pts = Vec::new();
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    pts.push([i as f64, j as f64, k as f64]);
                }
            }
        }
        let side = (n - 1) as f64;
        (pts, side * side * side)
    }

    #[test]
    fn a_grid_is_filled_exactly_once() {
        // Every cube of the grid is cospherical: the jitter makes it general.
        let (pts, expected) = hull_volume_of_cube_grid(5);
        let tets = tetrahedralize(&pts);
        let total: f64 = tets.iter().map(|&t| volume(&pts, t)).sum();
        assert!((total - expected).abs() < 1e-6, "{total} vs {expected}");
        // Orientation as documented.
        for &t in &tets {
            let [a, b, c, d] = t.map(|i| coord(pts[i]));
            assert!(orient3d(a, b, c, d) > 0.0);
        }
    }

    #[test]
    fn random_points_are_delaunay() {
        let mut h = 7_u64;
        let mut next = || {
            h = splitmix(h);
            (h >> 11) as f64 / (1_u64 << 53) as f64
        };
        let pts: Vec<[f64; 3]> = (0..300).map(|_| [next(), next(), 0.3 * next()]).collect();
        let tets = tetrahedralize(&pts);
        assert!(!tets.is_empty());
        // The empty-sphere property: no point lies inside a tetrahedron's circumsphere.
        for &t in &tets {
            let [a, b, c, d] = t.map(|i| coord(pts[i]));
            for (i, p) in pts.iter().enumerate() {
                if t.contains(&i) {
                    continue;
                }
                let s = insphere(a, b, c, d, coord(*p));
                // The jitter is 1e-9 of the extent: only near-cospherical points may disagree.
                assert!(s <= 1e-12, "point {i} inside the sphere of {t:?}: {s}");
            }
        }
        // Inside the convex hull is inside some tetrahedron, and outside it in none.
        let hull = crate::region::Hull::try_new(&pts).unwrap();
        for _ in 0..500 {
            let q = [next(), next(), 0.3 * next()];
            let in_tets = tets.iter().any(|&t| {
                let [a, b, c, d] = t.map(|i| coord(pts[i]));
                let qc = coord(q);
                orient3d(qc, b, c, d) >= 0.0
                    && orient3d(a, qc, c, d) >= 0.0
                    && orient3d(a, b, qc, d) >= 0.0
                    && orient3d(a, b, c, qc) >= 0.0
            });
            assert_eq!(in_tets, hull.contains(&q), "{q:?}");
        }
    }

    #[test]
    fn points_at_any_scale_give_the_tetrahedra_they_give_at_one() {
        let mut h = 3_u64;
        let mut next = || {
            h = splitmix(h);
            (h >> 11) as f64 / (1_u64 << 53) as f64
        };
        let pts: Vec<[f64; 3]> = (0..200).map(|_| [next(), next(), next()]).collect();
        let want = tetrahedralize(&pts);
        assert!(!want.is_empty());
        // Far beyond where a predicate's products of unscaled coordinates overflow (2^205 and
        // up) or underflow, and off the origin.
        for (exponent, offset) in [
            (-900, 0.0),
            (-200, 3.0),
            (205, 0.0),
            (400, -2.0),
            (900, 0.0),
        ] {
            let scale = 2.0_f64.powi(exponent);
            let shifted: Vec<[f64; 3]> = pts.iter().map(|p| p.map(|v| v + offset)).collect();
            let moved: Vec<[f64; 3]> = shifted.iter().map(|p| p.map(|v| v * scale)).collect();
            let got = tetrahedralize(&moved);
            if offset == 0.0 {
                assert_eq!(got, want, "2^{exponent}");
            } else {
                // Moved off the origin the coordinates round anew: still a tetrahedralization
                // of the same hull.
                let total: f64 = got.iter().map(|&t| volume(&shifted, t)).sum();
                let expected: f64 = want.iter().map(|&t| volume(&shifted, t)).sum();
                assert!(
                    (total / expected - 1.0).abs() < 1e-9,
                    "2^{exponent}: {total} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn degenerate_inputs_give_no_tetrahedra() {
        assert!(tetrahedralize(&[]).is_empty());
        assert!(tetrahedralize(&[[0.0; 3]; 5]).is_empty());
        let flat: Vec<[f64; 3]> = (0..20)
            .map(|i| [f64::from(i % 5), f64::from(i / 5), 0.0])
            .collect();
        assert!(tetrahedralize(&flat).is_empty());
        // Duplicates belong to the lowest index only.
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
        ];
        assert_eq!(tetrahedralize(&pts).len(), 1);
        assert!(tetrahedralize(&pts).iter().all(|t| !t.contains(&4)));
    }
}
