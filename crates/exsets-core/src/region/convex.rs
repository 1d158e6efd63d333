//! [`Hull`]: the convex hull of a point set in any dimension.

use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

use super::geometry::Geometry;
use super::points::{PointSet, dist2};
use super::polygon::Polygon;
use super::span::AffineSpan;
use super::wolfe::{INLINE_DIM, nearest_in_hull_of_all};
use super::{RegionError, Tolerance};

mod vertices;

use vertices::{Witness, interval, polytope, representatives};

/// The convex hull of a point set of any dimension `d ≥ 1`: which members are its vertices
/// (the paper's `H_x(s)`), whether a query lies inside, and the nearest point of the hull.
///
/// # Vertices
/// The vertices are the *extreme* points: a point is a vertex when its distance to the convex
/// hull of the other (deduplicated) points exceeds `tolerance() / 2`. So a point on an edge or a
/// facet but not at a corner is *interior*. Among points within `tolerance() / 2` of each other
/// (duplicates) only the lowest index can be a vertex; the other copies are interior, so set
/// learning tests them: two examples with the same parameter but different appearance are
/// caught. [`vertices`](Self::vertices) and [`interior`](Self::interior) partition the input
/// indices, both ascending.
///
/// # Tolerance
/// One absolute length `tol` ([`tolerance`](Self::tolerance)), by default `1e-9 ×` the
/// bounding-box diagonal (see [`Tolerance`]). A query is contained when its distance to the hull
/// is at most `tol`; [`nearest_point_into`](Self::nearest_point_into) returns such a query
/// itself with distance 0, so clamping is idempotent.
///
/// # Degenerate sets
/// The points are first fitted with their affine span (an orthonormal basis of the flat through
/// them, within `tol / 2`): a single point or duplicates give a point, collinear points a
/// segment, coplanar points a polygon, fewer than `d + 1` points a lower-dimensional polytope.
/// Queries are projected onto the span; containment and nearest point add the off-span
/// distance (`dist² = off² + in_span²`), and the nearest point lies in the span.
///
/// # Methods
/// * span dimension 0 or 1: a point or an interval, exact;
/// * span dimension 2 (2-D sets, or coplanar sets in higher dimension): Andrew's monotone
///   chain with robust orientation predicates (`robust::orient2d`), then containment and
///   nearest point over the polygon's edges. Allocation-free; this is the arm's hot path;
/// * span dimension ≥ 3: extreme points by Wolfe's minimum-norm-point algorithm (point `i` is
///   extreme iff its distance to the hull of the others exceeds `tol / 2`), containment and
///   nearest point by Wolfe's algorithm on the vertices. These queries allocate small buffers.
///   Set learning grows a hull a point at a time; each step tests only the earlier vertices
///   and the new points, and keeps without a test each earlier vertex that a separating
///   direction, found when it was tested, still shows extreme.
///
/// # Serialization
/// Serialized as its input points and [`Tolerance`]; deserializing rebuilds (and so validates)
/// the hull.
///
/// # Example
/// ```
/// use exsets_core::region::Hull;
///
/// // A unit square, the midpoint of its bottom edge, its centre and a copy of a corner.
/// let params = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.5], [1.0, 1.0]];
/// let hull = Hull::try_new(&params)?;
/// assert_eq!(hull.vertices(), &[0, 1, 2, 3]);
/// assert_eq!(hull.interior(), &[4, 5, 6]);
/// assert!(hull.contains(&[0.25, 0.75]));
///
/// // Clamp an outside query to the nearest point of the hull.
/// let mut clamped = [0.0; 2];
/// let dist = hull.nearest_point_into(&[2.0, 0.5], &mut clamped);
/// assert_eq!((clamped, dist), ([1.0, 0.5], 1.0));
/// # Ok::<(), exsets_core::region::RegionError>(())
/// ```
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "HullData", into = "HullData")]
pub struct Hull {
    points: PointSet,
    tolerance: Tolerance,
    tol: f64,
    span: AffineSpan,
    shape: Shape,
    vertices: Vec<usize>,
    interior: Vec<usize>,
}

/// The hull in span coordinates.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// All points within `tol / 2` of point 0.
    Point,
    /// `[lo, hi]` along the span's single axis.
    Interval { lo: f64, hi: f64 },
    /// A polygon in the span's two coordinates.
    Polygon(Polygon),
    /// The vertices' span coordinates, row-major with rows of length `k`, and why each is
    /// one.
    Polytope {
        k: usize,
        coords: Vec<f64>,
        witnesses: Vec<Witness>,
        /// The points that stand for their duplicates ([`representatives`]).
        reps: Vec<usize>,
    },
}

/// Which construction to use (the general one cross-checks the 2-D fast path in tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    Auto,
    #[cfg_attr(
        not(test),
        expect(
            dead_code,
            reason = "forced only by tests, to cross-check the 2-D fast path"
        )
    )]
    General,
}

/// Serialized form of a [`Hull`].
#[derive(Serialize, Deserialize)]
struct HullData {
    points: Vec<Vec<f64>>,
    tolerance: Tolerance,
}

impl From<Hull> for HullData {
    fn from(h: Hull) -> Self {
        Self {
            points: h.points.to_vecs(),
            tolerance: h.tolerance,
        }
    }
}

impl TryFrom<HullData> for Hull {
    type Error = RegionError;
    fn try_from(d: HullData) -> Result<Self, RegionError> {
        Self::try_with_tolerance(&d.points, d.tolerance)
    }
}

impl Hull {
    /// The convex hull of `points` with the default tolerance (`1e-9 ×` bounding-box diagonal).
    ///
    /// # Errors
    /// [`RegionError::Empty`], [`RegionError::ZeroDimension`], [`RegionError::DimensionMismatch`],
    /// [`RegionError::NonFinite`] or [`RegionError::CoordinateTooLarge`], naming the point (and
    /// component) at fault.
    pub fn try_new<P: AsRef<[f64]>>(points: &[P]) -> Result<Self, RegionError> {
        Self::try_with_tolerance(points, Tolerance::default())
    }

    /// The convex hull of `points` with the given tolerance.
    ///
    /// # Errors
    /// As [`try_new`](Self::try_new), and [`RegionError::InvalidTolerance`] when the tolerance is
    /// not positive and finite.
    pub fn try_with_tolerance<P: AsRef<[f64]>>(
        points: &[P],
        tolerance: Tolerance,
    ) -> Result<Self, RegionError> {
        Self::build(points, tolerance, Method::Auto)
    }

    pub(crate) fn build<P: AsRef<[f64]>>(
        points: &[P],
        tolerance: Tolerance,
        method: Method,
    ) -> Result<Self, RegionError> {
        let tolerance = tolerance.check()?;
        let points = PointSet::try_from_points(points)?;
        Ok(Self::from_point_set(points, tolerance, method))
    }

    /// The hull of `points`, whose first [`len`](Self::len) points are this hull's: the hull
    /// [`try_with_tolerance`](Self::try_with_tolerance) gives, with this hull's tolerance.
    ///
    /// Faster where the span has 3 or more dimensions: a point that is not a vertex here is
    /// not one among more points, so only this hull's vertices and the points after its own
    /// are tested. (The hull of the others only grows, and the tolerance with it.) That
    /// holds while the duplicates among this hull's points stay the same and the span keeps
    /// its dimension; otherwise, or when the first points are not this hull's, every point
    /// is tested, as from scratch.
    ///
    /// # Errors
    /// As [`try_with_tolerance`](Self::try_with_tolerance).
    pub(crate) fn extended<P: AsRef<[f64]>>(&self, points: &[P]) -> Result<Self, RegionError> {
        let points = PointSet::try_from_points(points)?;
        let before = (points.dim() == self.dim()
            && points.len() >= self.len()
            && (0..self.len()).all(|i| points.point(i) == self.points.point(i)))
        .then_some(self);
        Ok(Self::from_point_set_after(
            points,
            self.tolerance,
            Method::Auto,
            before,
        ))
    }

    fn from_point_set(points: PointSet, tolerance: Tolerance, method: Method) -> Self {
        Self::from_point_set_after(points, tolerance, method, None)
    }

    /// [`from_point_set`](Self::from_point_set), given the hull of the first of `points`,
    /// where there is one ([`extended`](Self::extended)).
    fn from_point_set_after(
        points: PointSet,
        tolerance: Tolerance,
        method: Method,
        before: Option<&Self>,
    ) -> Self {
        let (diag, max_abs) = points.scale();
        let tol = tolerance.resolve(diag, max_abs);
        let eps = 0.5 * tol;
        let span = AffineSpan::fit(&points, eps);
        let k = span.k();
        let n = points.len();
        // Span coordinates of every point.
        let mut coords = vec![0.0; n * k];
        for i in 0..n {
            let _ = span.project(points.point(i), &mut coords[i * k..(i + 1) * k]);
        }
        let (shape, mut vertices) = match k {
            0 => (Shape::Point, vec![0]),
            1 => interval(&coords, eps),
            2 if method == Method::Auto => {
                let pts2: Vec<[f64; 2]> = coords.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
                match Polygon::build(&pts2, eps) {
                    Some(poly) => {
                        let v = poly.ccw().to_vec();
                        (Shape::Polygon(poly), v)
                    }
                    None => polytope(&coords, k, eps, representatives(&coords, k, eps), None),
                }
            }
            _ => {
                let reps = representatives(&coords, k, eps);
                let before = before.and_then(|b| b.before_extending(&span, &reps, eps, n));
                polytope(&coords, k, eps, reps, before.as_ref())
            }
        };
        vertices.sort_unstable();
        vertices.dedup();
        let interior = (0..n)
            .filter(|i| vertices.binary_search(i).is_err())
            .collect();
        Self {
            points,
            tolerance,
            tol,
            span,
            shape,
            vertices,
            interior,
        }
    }

    /// Dimension `d` of the points.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.points.dim()
    }

    /// Number of input points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: a hull has at least one point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Input point `i`, or `None` when out of range.
    #[must_use]
    pub fn point(&self, i: usize) -> Option<&[f64]> {
        Geometry::point(self, i)
    }

    /// Dimension of the affine span (0 for a point, 1 for a segment, ..., `d` when full).
    #[must_use]
    pub fn span_dim(&self) -> usize {
        self.span.k()
    }

    /// The absolute tolerance `tol`, in parameter units.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// The tolerance as given at construction.
    #[must_use]
    pub fn tolerance_spec(&self) -> Tolerance {
        self.tolerance
    }

    /// Indices of the hull's vertices (extreme points), ascending.
    #[must_use]
    pub fn vertices(&self) -> &[usize] {
        &self.vertices
    }

    /// Indices of the non-vertex points (interior, on a facet, or duplicate copies), ascending.
    #[must_use]
    pub fn interior(&self) -> &[usize] {
        &self.interior
    }

    /// Whether input point `i` is a vertex (false when out of range).
    #[must_use]
    pub fn is_vertex(&self, i: usize) -> bool {
        self.vertices.binary_search(&i).is_ok()
    }

    /// For a set whose span is 2-D, the vertices in counter-clockwise order (in the span's
    /// orientation; for `d = 2` the plane's). `None` otherwise.
    #[must_use]
    pub fn polygon_ccw(&self) -> Option<&[usize]> {
        match &self.shape {
            Shape::Polygon(p) => Some(p.ccw()),
            _ => None,
        }
    }

    /// Area of the hull when `d = 2` (0 for a segment or a point); `None` for other dimensions.
    #[must_use]
    pub fn area(&self) -> Option<f64> {
        (self.dim() == 2).then(|| match &self.shape {
            Shape::Polygon(p) => p.area(),
            Shape::Polytope { coords, .. } if self.span.is_full() => polytope_area_2d(coords),
            _ => 0.0,
        })
    }

    /// Whether `q` lies within [`tolerance`](Self::tolerance) of the hull.
    ///
    /// The fast path for inner loops: a query of the wrong length, or with a NaN or infinite
    /// component, is simply not contained (checked by `debug_assert` in debug builds). Use
    /// [`try_contains`](Self::try_contains) to get an error instead. Allocation-free unless the
    /// span has dimension ≥ 3.
    #[must_use]
    #[inline]
    pub fn contains(&self, q: &[f64]) -> bool {
        debug_assert_eq!(q.len(), self.dim(), "query dimension");
        if q.len() != self.dim() {
            return false;
        }
        if let (true, Shape::Polygon(p)) = (self.span.is_full(), &self.shape) {
            return p.contains([q[0], q[1]], self.tol);
        }
        if !q.iter().all(|v| v.is_finite()) {
            return false;
        }
        self.distance_general(q, None) <= self.tol
    }

    /// Checked [`contains`](Self::contains).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`] or [`RegionError::QueryNonFinite`].
    pub fn try_contains(&self, q: &[f64]) -> Result<bool, RegionError> {
        Geometry::try_contains(self, q)
    }

    /// Writes the nearest point of the hull to `q` into `out` and returns its distance; a
    /// query within [`tolerance`](Self::tolerance) is returned itself with distance 0, so
    /// clamping twice gives the same point.
    ///
    /// Fast path: when `q` or `out` has the wrong length (a `debug_assert` in debug builds),
    /// `out` is left alone and NaN is returned; a non-finite query gives NaN. Use
    /// [`try_nearest_point_into`](Self::try_nearest_point_into) for errors. Allocation-free
    /// unless the span has dimension above 8.
    #[inline]
    pub fn nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> f64 {
        debug_assert_eq!(q.len(), self.dim(), "query dimension");
        debug_assert_eq!(out.len(), self.dim(), "output dimension");
        if q.len() != self.dim() || out.len() != self.dim() {
            return f64::NAN;
        }
        if !q.iter().all(|v| v.is_finite()) {
            return f64::NAN;
        }
        if let (true, Shape::Polygon(p)) = (self.span.is_full(), &self.shape) {
            let (n, d) = p.nearest([q[0], q[1]]);
            if d <= self.tol {
                out.copy_from_slice(q);
                return 0.0;
            }
            out.copy_from_slice(&n);
            return d;
        }
        let d = self.distance_general(q, Some(out));
        if d <= self.tol {
            out.copy_from_slice(q);
            0.0
        } else {
            d
        }
    }

    /// Checked [`nearest_point_into`](Self::nearest_point_into).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`], [`RegionError::QueryNonFinite`] or
    /// [`RegionError::OutputDimension`].
    pub fn try_nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> Result<f64, RegionError> {
        Geometry::try_nearest_point_into(self, q, out)
    }

    /// The nearest point of the hull to `q` and its distance (see
    /// [`nearest_point_into`](Self::nearest_point_into)).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`] or [`RegionError::QueryNonFinite`].
    pub fn try_nearest_point(&self, q: &[f64]) -> Result<(Vec<f64>, f64), RegionError> {
        Geometry::try_nearest_point(self, q)
    }

    /// Distance of a finite, right-length `q` to the hull; writes the nearest point when asked.
    fn distance_general(&self, q: &[f64], out: Option<&mut [f64]>) -> f64 {
        let k = self.span.k();
        match &self.shape {
            Shape::Point => {
                let p = self.points.point(0);
                if let Some(out) = out {
                    out.copy_from_slice(p);
                }
                dist2(p, q).sqrt()
            }
            Shape::Interval { lo, hi } => {
                let mut t = [0.0];
                let off2 = self.span.project(q, &mut t);
                let c = t[0].clamp(*lo, *hi);
                if let Some(out) = out {
                    self.span.lift(&[c], out);
                }
                (off2 + (t[0] - c) * (t[0] - c)).sqrt()
            }
            Shape::Polygon(p) => {
                let mut t = [0.0; 2];
                let off2 = self.span.project(q, &mut t);
                let (n, d) = p.nearest(t);
                if let Some(out) = out {
                    self.span.lift(&n, out);
                }
                (off2 + d * d).sqrt()
            }
            Shape::Polytope { coords, .. } => {
                let mut t: SmallVec<[f64; INLINE_DIM]> = smallvec::smallvec![0.0; k];
                let off2 = self.span.project(q, &mut t);
                let mut near: SmallVec<[f64; INLINE_DIM]> = smallvec::smallvec![0.0; k];
                let d = nearest_in_hull_of_all(coords, k, &t, &mut near);
                if let Some(out) = out {
                    self.span.lift(&near, out);
                }
                (off2 + d * d).sqrt()
            }
        }
    }
}

impl Geometry for Hull {
    fn points(&self) -> &PointSet {
        &self.points
    }

    fn tolerance(&self) -> f64 {
        Self::tolerance(self)
    }

    fn area(&self) -> Option<f64> {
        Self::area(self)
    }

    #[inline]
    fn contains(&self, q: &[f64]) -> bool {
        Self::contains(self, q)
    }

    /// The nearest point whatever `limit` and `outside` say: a hull has no faster path for them.
    #[inline]
    fn nearest_point_within(&self, q: &[f64], out: &mut [f64], _: f64, _: bool) -> f64 {
        Self::nearest_point_into(self, q, out)
    }
}

/// Area of the 2-D convex hull of a few points (the general method's thin-set fallback).
fn polytope_area_2d(coords: &[f64]) -> f64 {
    let pts: Vec<[f64; 2]> = coords.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    Polygon::build(&pts, 0.0).map_or(0.0, |p| p.area())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn random_points(seed: u64, n: usize, d: usize) -> Vec<Vec<f64>> {
        let mut r = lcg(seed);
        (0..n)
            .map(|_| (0..d).map(|_| 2.0 * r() - 1.0).collect())
            .collect()
    }

    #[test]
    fn errors_are_typed() {
        let empty: [[f64; 2]; 0] = [];
        assert_eq!(Hull::try_new(&empty).err(), Some(RegionError::Empty));
        assert!(matches!(
            Hull::try_new(&[vec![0.0, 0.0], vec![1.0]]),
            Err(RegionError::DimensionMismatch { index: 1, .. })
        ));
        assert!(matches!(
            Hull::try_new(&[[0.0, 0.0], [1.0, f64::NAN]]),
            Err(RegionError::NonFinite {
                index: 1,
                component: 1,
                ..
            })
        ));
        assert!(matches!(
            Hull::try_with_tolerance(&[[0.0]], Tolerance::Absolute(-1.0)),
            Err(RegionError::InvalidTolerance { .. })
        ));
        let h = Hull::try_new(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]).unwrap();
        assert_eq!(
            h.try_contains(&[0.0]),
            Err(RegionError::QueryDimension {
                expected: 2,
                found: 1
            })
        );
        assert!(matches!(
            h.try_contains(&[0.0, f64::INFINITY]),
            Err(RegionError::QueryNonFinite { component: 1, .. })
        ));
        let mut out = [0.0; 3];
        assert!(matches!(
            h.try_nearest_point_into(&[0.0, 0.0], &mut out),
            Err(RegionError::OutputDimension { .. })
        ));
        // The fast paths answer, never panic, in release; here (debug) only valid calls.
        assert!(!h.contains(&[f64::NAN, 0.0]));
        assert!(
            h.nearest_point_into(&[f64::NAN, 0.0], &mut [0.0; 2])
                .is_nan()
        );
    }

    #[test]
    fn square_edge_points_and_duplicates_are_interior() {
        let pts = [
            [0.0, 0.0],   // 0 corner
            [1.0, 0.0],   // 1 corner
            [1.0, 1.0],   // 2 corner
            [0.0, 1.0],   // 3 corner
            [0.5, 0.0],   // 4 on an edge
            [0.5, 0.5],   // 5 inside
            [1.0, 1.0],   // 6 exact duplicate of 2
            [1e-12, 1.0], // 7 near-duplicate of 3
        ];
        for method in [Method::Auto, Method::General] {
            let h = Hull::build(&pts, Tolerance::default(), method).unwrap();
            assert_eq!(h.vertices(), &[0, 1, 2, 3], "{method:?}");
            assert_eq!(h.interior(), &[4, 5, 6, 7], "{method:?}");
            assert!(h.is_vertex(2) && !h.is_vertex(6) && !h.is_vertex(99));
            assert!((h.area().unwrap() - 1.0).abs() < 1e-12);
            for p in &pts {
                assert!(h.contains(p));
            }
            let (n, d) = h.try_nearest_point(&[2.0, 0.5]).unwrap();
            assert!((d - 1.0).abs() < 1e-12 && (n[0] - 1.0).abs() < 1e-12);
        }
        let h = Hull::try_new(&pts).unwrap();
        assert_eq!(h.polygon_ccw(), Some(&[0, 1, 2, 3][..]));
    }

    #[test]
    fn one_dimensional_interval() {
        let h = Hull::try_new(&[[2.0], [-1.0], [0.5], [2.0], [-1.0]]).unwrap();
        assert_eq!(h.span_dim(), 1);
        assert_eq!(h.vertices(), &[0, 1]);
        assert_eq!(h.interior(), &[2, 3, 4]);
        assert!(h.contains(&[0.0]) && h.contains(&[2.0]) && !h.contains(&[2.1]));
        let (n, d) = h.try_nearest_point(&[5.0]).unwrap();
        assert!((n[0] - 2.0).abs() < 1e-12 && (d - 3.0).abs() < 1e-12);
        assert_eq!(h.area(), None);
    }

    #[test]
    fn single_point_and_duplicates() {
        let h = Hull::try_new(&[[1.0, 2.0], [1.0, 2.0]]).unwrap();
        assert_eq!(
            (h.span_dim(), h.vertices(), h.interior()),
            (0, &[0][..], &[1][..])
        );
        assert!(h.contains(&[1.0, 2.0]) && !h.contains(&[1.0, 2.1]));
        let (n, d) = h.try_nearest_point(&[4.0, 6.0]).unwrap();
        assert_eq!(n, vec![1.0, 2.0]);
        assert!((d - 5.0).abs() < 1e-12);
        assert_eq!(h.area(), Some(0.0));
    }

    #[test]
    fn collinear_in_2d_and_3d() {
        let h = Hull::try_new(&[[0.0, 0.0], [1.0, 1.0], [3.0, 3.0], [2.0, 2.0]]).unwrap();
        assert_eq!(h.span_dim(), 1);
        assert_eq!(h.vertices(), &[0, 2]);
        assert!(h.contains(&[1.5, 1.5]) && !h.contains(&[1.5, 1.6]));
        let (n, d) = h.try_nearest_point(&[0.0, 2.0]).unwrap();
        assert!((n[0] - 1.0).abs() < 1e-12 && (n[1] - 1.0).abs() < 1e-12);
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
        let h3 = Hull::try_new(&[[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [0.5, 1.0, 1.5]]).unwrap();
        assert_eq!((h3.span_dim(), h3.vertices()), (1, &[0, 1][..]));
        let (_, d) = h3.try_nearest_point(&[2.0, 4.0, 6.0]).unwrap();
        assert!((d - 14f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn coplanar_in_3d_adds_off_plane_distance() {
        let pts = [
            [0.0, 0.0, 1.0],
            [2.0, 0.0, 1.0],
            [2.0, 2.0, 1.0],
            [0.0, 2.0, 1.0],
            [1.0, 1.0, 1.0],
        ];
        let h = Hull::try_new(&pts).unwrap();
        assert_eq!(h.span_dim(), 2);
        assert_eq!(h.vertices(), &[0, 1, 2, 3]);
        assert!(h.contains(&[1.0, 1.5, 1.0]) && !h.contains(&[1.0, 1.0, 1.1]));
        // Outside in-plane by 1 and off-plane by 1.
        let (n, d) = h.try_nearest_point(&[3.0, 1.0, 2.0]).unwrap();
        assert!((d - 2f64.sqrt()).abs() < 1e-12, "{d}");
        for (a, b) in n.iter().zip([2.0, 1.0, 1.0]) {
            assert!((a - b).abs() < 1e-12);
        }
        assert_eq!(h.area(), None);
    }

    #[test]
    fn cube_with_face_and_inner_points() {
        let mut pts: Vec<Vec<f64>> = Vec::new();
        for i in 0..8 {
            pts.push(vec![
                f64::from(i & 1),
                f64::from((i >> 1) & 1),
                f64::from((i >> 2) & 1),
            ]);
        }
        pts.push(vec![0.5, 0.5, 0.0]); // 8: face centre
        pts.push(vec![0.5, 0.5, 0.5]); // 9: centre
        pts.push(vec![1.0, 0.5, 1.0]); // 10: edge midpoint
        let h = Hull::try_new(&pts).unwrap();
        assert_eq!(h.span_dim(), 3);
        assert_eq!(h.vertices(), &[0, 1, 2, 3, 4, 5, 6, 7]);
        assert_eq!(h.interior(), &[8, 9, 10]);
        assert!(h.contains(&[0.2, 0.9, 0.4]) && !h.contains(&[0.2, 0.9, 1.01]));
        let (n, d) = h.try_nearest_point(&[2.0, 2.0, 0.5]).unwrap();
        assert!((d - 2f64.sqrt()).abs() < 1e-9, "{d}");
        for (a, b) in n.iter().zip([1.0, 1.0, 0.5]) {
            assert!((a - b).abs() < 1e-9);
        }
    }

    #[test]
    fn fewer_than_d_plus_one_points_in_3d() {
        // A triangle in 3-D: span 2, all three vertices.
        let h = Hull::try_new(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).unwrap();
        assert_eq!((h.span_dim(), h.vertices().len()), (2, 3));
        assert!(h.contains(&[0.25, 0.0, 0.25]) && !h.contains(&[0.25, 0.1, 0.25]));
    }

    #[test]
    fn fast_path_matches_general_method_on_random_sets() {
        for seed in 0..40 {
            let n = 3 + (seed as usize * 7) % 60;
            let pts = random_points(seed, n, 2);
            let fast = Hull::build(&pts, Tolerance::default(), Method::Auto).unwrap();
            let general = Hull::build(&pts, Tolerance::default(), Method::General).unwrap();
            assert!(fast.polygon_ccw().is_some());
            assert_eq!(fast.vertices(), general.vertices(), "seed {seed}");
            let queries = random_points(1000 + seed, 50, 2);
            for q in &queries {
                let q: Vec<f64> = q.iter().map(|v| 1.5 * v).collect();
                assert_eq!(
                    fast.contains(&q),
                    general.contains(&q),
                    "seed {seed} q {q:?}"
                );
                let (a, da) = fast.try_nearest_point(&q).unwrap();
                let (b, db) = general.try_nearest_point(&q).unwrap();
                assert!((da - db).abs() < 1e-9, "seed {seed}: {da} vs {db}");
                assert!(dist2(&a, &b).sqrt() < 1e-6, "seed {seed}: {a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn random_3d_vertices_are_extreme_along_some_direction() {
        let pts = random_points(7, 200, 3);
        let h = Hull::try_new(&pts).unwrap();
        // Each coordinate-axis extreme is a vertex.
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let best = (0..pts.len())
                    .max_by(|&i, &j| (sign * pts[i][axis]).total_cmp(&(sign * pts[j][axis])))
                    .unwrap();
                assert!(h.is_vertex(best));
            }
        }
        // Points well inside the unit ball of radius 0.3 cannot be extreme for 200 cube samples.
        for (i, p) in pts.iter().enumerate() {
            if p.iter().map(|v| v * v).sum::<f64>() < 0.09 {
                assert!(!h.is_vertex(i), "point {i}");
            }
        }
        assert!(h.vertices().len() > 8 && h.vertices().len() < 120);
    }

    /// Grows hulls point by point, as set learning does, and checks each against a hull
    /// built from scratch: curves (every point a vertex), clouds (most inside), repeats,
    /// points that only just leave the hull, a flat start that becomes solid, 4-D.
    #[test]
    fn extended_hulls_match_hulls_from_scratch() {
        let mut r = lcg(11);
        let curve = |t: f64| vec![t.cos(), t.sin(), 0.3 * t];
        let mut families: Vec<Vec<Vec<f64>>> = vec![
            (0..60).map(|i| curve(0.2 * f64::from(i))).collect(),
            random_points(5, 80, 3),
            random_points(6, 50, 4),
        ];
        // Repeats and near-repeats of earlier points, and points just beyond the hull.
        let mut repeats = random_points(8, 30, 3);
        for i in 0..30 {
            let p = repeats[i].clone();
            repeats.push(p.iter().map(|v| v + 1e-12 * r()).collect());
            repeats.push(p.iter().map(|v| v * (1.0 + 1e-7)).collect());
        }
        families.push(repeats);
        // Flat (span 2) for the first 20 points, then solid.
        let mut flat: Vec<Vec<f64>> = random_points(9, 40, 3);
        for p in &mut flat[..20] {
            p[2] = 0.0;
        }
        families.push(flat);
        for (f, points) in families.iter().enumerate() {
            let mut hull = Hull::try_new(&points[..1]).unwrap();
            for n in 2..=points.len() {
                hull = hull.extended(&points[..n]).unwrap();
                let scratch = Hull::try_new(&points[..n]).unwrap();
                assert_eq!(
                    hull.vertices(),
                    scratch.vertices(),
                    "family {f}, {n} points"
                );
                assert_eq!(
                    hull.span_dim(),
                    scratch.span_dim(),
                    "family {f}, {n} points"
                );
            }
            // Several points at once, as when members inside the hull were added meanwhile.
            let half = Hull::try_new(&points[..points.len() / 2]).unwrap();
            let scratch = Hull::try_new(points).unwrap();
            assert_eq!(
                half.extended(points).unwrap().vertices(),
                scratch.vertices()
            );
        }
        // Points that are not the hull's own are all tested.
        let pts = random_points(12, 20, 3);
        let other = Hull::try_new(&random_points(13, 10, 3)).unwrap();
        let scratch = Hull::try_new(&pts).unwrap();
        assert_eq!(other.extended(&pts).unwrap().vertices(), scratch.vertices());
    }

    #[test]
    fn serde_round_trip_rebuilds() {
        let pts = random_points(3, 30, 2);
        let h = Hull::try_with_tolerance(&pts, Tolerance::Absolute(1e-6)).unwrap();
        let json = serde_json::to_string(&h).unwrap();
        let back: Hull = serde_json::from_str(&json).unwrap();
        assert_eq!(back.vertices(), h.vertices());
        assert!((back.tolerance() - 1e-6).abs() < 1e-18);
        let bad = r#"{"points":[[0.0,1.0],[2.0]],"tolerance":{"Relative":1e-9}}"#;
        assert!(serde_json::from_str::<Hull>(bad).is_err());
    }

    fn point_sets(d: usize) -> impl Strategy<Value = Vec<Vec<f64>>> {
        prop::collection::vec(prop::collection::vec(-10.0..10.0f64, d), 1..25)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn hull_properties(
            d in 1usize..4,
            seed in 0u64..1_000_000,
            n in 1usize..25,
            q in prop::collection::vec(-20.0..20.0f64, 3),
        ) {
            let pts = random_points(seed, n, d).into_iter()
                .map(|p| p.iter().map(|v| 10.0 * v).collect::<Vec<f64>>())
                .collect::<Vec<_>>();
            let h = Hull::try_new(&pts).unwrap();
            for p in &pts {
                prop_assert!(h.contains(p));
            }
            let q = &q[..d];
            let (c, dist) = h.try_nearest_point(q).unwrap();
            prop_assert!(dist >= 0.0);
            prop_assert!(h.contains(&c));
            prop_assert_eq!(dist == 0.0, h.contains(q));
            let (c2, dist2) = h.try_nearest_point(&c).unwrap();
            prop_assert_eq!(&c2, &c);
            prop_assert_eq!(dist2, 0.0);
            let mut v = h.vertices().to_vec();
            v.extend_from_slice(h.interior());
            v.sort_unstable();
            prop_assert_eq!(v, (0..n).collect::<Vec<_>>());
        }

        #[test]
        fn arbitrary_2d_sets_contain_their_points(pts in point_sets(2)) {
            let h = Hull::try_new(&pts).unwrap();
            for p in &pts {
                prop_assert!(h.contains(p));
            }
            let g = Hull::build(&pts, Tolerance::default(), Method::General).unwrap();
            for p in &pts {
                prop_assert!(g.contains(p));
            }
        }
    }
}
