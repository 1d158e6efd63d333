//! [`SupportRegion`]: a valid region that follows the examples instead of their convex hull.

use serde::{Deserialize, Serialize};

use super::geometry::Geometry;
use super::intervals::Intervals;
use super::planar::Planar;
use super::points::PointSet;
use super::solid::Solid;
use super::{Hull, RegionError, Tolerance};

mod simplices;

/// A valid region that follows the members rather than covering their convex hull.
///
/// On a trajectory that bends around an empty region, the convex hull covers parameters the
/// examples never visited; the support region does not.
///
/// * `d = 2`: the union of the members' Delaunay triangles (spade) whose three edges are all
///   `≤ max_edge`, plus every Delaunay edge `≤ max_edge` that lies in no kept triangle, plus
///   the members themselves. Thin or collinear sets so still have a region (segments and points).
/// * `d = 1` (fallback): the union of the intervals between consecutive sorted members whose gap
///   is `≤ max_edge`; an isolated member is a zero-length interval.
/// * `d ≥ 3` (fallback): the members' convex hull ([`Hull`]); `max_edge` is kept but unused.
///
/// A region may also be made of given simplices: triangles in 2-D
/// ([`try_from_triangles`](Self::try_from_triangles)) or tetrahedra in 3-D
/// ([`try_from_tetrahedra`](Self::try_from_tetrahedra)), with the points in none of them.
///
/// Containment and nearest point use the same tolerance as [`Hull`]: a query within
/// [`tolerance`](Self::tolerance) is contained, and
/// [`nearest_point_into`](Self::nearest_point_into) returns it itself with distance 0.
///
/// In 2-D, containment and nearest point go through a uniform grid built with the region, so a
/// query looks at a few nearby triangles and edges, not all of them; the answers are those of
/// a scan over all of them.
///
/// Serialized as its input points, `max_edge` and [`Tolerance`]; deserializing rebuilds (and so
/// validates) the region and its grid.
///
/// # Example
/// ```
/// use exsets_core::region::{Hull, SupportRegion};
///
/// // Examples along an L: the bottom row, then up the right-hand side.
/// let mut params = Vec::new();
/// for i in 0..=4 {
///     params.push([f64::from(i), 0.0]);
/// }
/// for j in 1..=4 {
///     params.push([4.0, f64::from(j)]);
/// }
/// let support = SupportRegion::try_new(&params, 1.5)?;
/// let hull = Hull::try_new(&params)?;
/// // The hull covers the empty inside of the bend; the support region does not.
/// assert!(hull.contains(&[3.0, 1.0]));
/// assert!(!support.contains(&[3.0, 1.0]));
/// assert!(support.contains(&[4.0, 2.5]));
/// # Ok::<(), exsets_core::region::RegionError>(())
/// ```
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "SupportData", into = "SupportData")]
pub struct SupportRegion {
    points: PointSet,
    max_edge: f64,
    tolerance: Tolerance,
    tol: f64,
    kind: Kind,
    /// How the kept triangles were chosen: by `max_edge`, or given
    /// ([`try_from_triangles`](Self::try_from_triangles)).
    made: Made,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Made {
    ByMaxEdge,
    /// Triangles (2-D) or tetrahedra (3-D) given.
    FromSimplices,
}

#[derive(Debug, Clone)]
enum Kind {
    Planar(Planar),
    Intervals(Intervals),
    Hull(Hull),
    Solid(Solid),
}

/// Serialized form of a [`SupportRegion`].
#[derive(Serialize, Deserialize)]
struct SupportData {
    points: Vec<Vec<f64>>,
    max_edge: f64,
    tolerance: Tolerance,
    /// The kept triangles of a region made from triangles; absent for one made by `max_edge`
    /// (so files of such regions are as before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    triangles: Option<Vec<[usize; 3]>>,
    /// The kept tetrahedra of a 3-D region made from tetrahedra.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tetrahedra: Option<Vec<[usize; 4]>>,
}

impl From<SupportRegion> for SupportData {
    fn from(s: SupportRegion) -> Self {
        let given = s.made == Made::FromSimplices;
        let (triangles, tetrahedra) = match &s.kind {
            Kind::Solid(solid) => (None, given.then(|| solid.tetrahedra().to_vec())),
            _ => (given.then(|| s.triangles().to_vec()), None),
        };
        Self {
            points: s.points.to_vecs(),
            max_edge: s.max_edge,
            tolerance: s.tolerance,
            triangles,
            tetrahedra,
        }
    }
}

impl TryFrom<SupportData> for SupportRegion {
    type Error = RegionError;
    fn try_from(d: SupportData) -> Result<Self, RegionError> {
        match (d.triangles, d.tetrahedra) {
            (Some(_), Some(_)) => Err(RegionError::TrianglesAndTetrahedra),
            (Some(triangles), None) => Self::try_from_triangles(&d.points, triangles, d.tolerance),
            (None, Some(tets)) => Self::try_from_tetrahedra(&d.points, tets, d.tolerance),
            (None, None) => Self::try_with_tolerance(&d.points, d.max_edge, d.tolerance),
        }
    }
}

impl SupportRegion {
    /// The support region of `points` with edges up to `max_edge`, default tolerance.
    ///
    /// # Errors
    /// [`RegionError::InvalidMaxEdge`] when `max_edge` is not positive and finite; the point
    /// errors of [`Hull::try_new`]; [`RegionError::CoordinateOutOfRange`] (2-D) for coordinates
    /// beyond the triangulation's range.
    pub fn try_new<P: AsRef<[f64]>>(points: &[P], max_edge: f64) -> Result<Self, RegionError> {
        Self::try_with_tolerance(points, max_edge, Tolerance::default())
    }

    /// The support region with the given tolerance.
    ///
    /// # Errors
    /// As [`try_new`](Self::try_new), and [`RegionError::InvalidTolerance`].
    pub fn try_with_tolerance<P: AsRef<[f64]>>(
        points: &[P],
        max_edge: f64,
        tolerance: Tolerance,
    ) -> Result<Self, RegionError> {
        if !(max_edge.is_finite() && max_edge > 0.0) {
            return Err(RegionError::InvalidMaxEdge { value: max_edge });
        }
        let tolerance = tolerance.check()?;
        let points = PointSet::try_from_points(points)?;
        let (diag, max_abs) = points.scale();
        let tol = tolerance.resolve(diag, max_abs);
        let kind = match points.dim() {
            1 => {
                let xs: Vec<f64> = (0..points.len()).map(|i| points.point(i)[0]).collect();
                Kind::Intervals(Intervals::build(&xs, max_edge))
            }
            2 => Kind::Planar(Planar::build(&points, max_edge)?),
            _ => Kind::Hull(Hull::try_with_tolerance(&points.to_vecs(), tolerance)?),
        };
        Ok(Self {
            points,
            max_edge,
            tolerance,
            tol,
            kind,
            made: Made::ByMaxEdge,
        })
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

    /// Always false: a region has at least one point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Input point `i`, or `None` when out of range.
    #[must_use]
    pub fn point(&self, i: usize) -> Option<&[f64]> {
        Geometry::point(self, i)
    }

    /// The longest edge a kept triangle or segment may have.
    #[must_use]
    pub fn max_edge(&self) -> f64 {
        self.max_edge
    }

    /// The absolute tolerance, in parameter units.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// Kept triangles (2-D), counter-clockwise, as input indices; empty for `d ≠ 2`.
    /// Duplicated members are represented by their lowest index.
    #[must_use]
    pub fn triangles(&self) -> &[[usize; 3]] {
        match &self.kind {
            Kind::Planar(p) => p.triangles(),
            _ => &[],
        }
    }

    /// Short Delaunay edges in no kept triangle (2-D), as input indices; empty for `d ≠ 2`.
    #[must_use]
    pub fn edges(&self) -> &[[usize; 2]] {
        match &self.kind {
            Kind::Planar(p) => p.lone_edges(),
            _ => &[],
        }
    }

    /// The boundary of the kept triangles' union (2-D): edges of exactly one kept triangle.
    #[must_use]
    pub fn boundary_edges(&self) -> &[[usize; 2]] {
        match &self.kind {
            Kind::Planar(p) => p.boundary_edges(),
            _ => &[],
        }
    }

    /// Kept tetrahedra of a 3-D region made from tetrahedra
    /// ([`try_from_tetrahedra`](Self::try_from_tetrahedra)), positively oriented, as input
    /// indices; empty otherwise.
    #[must_use]
    pub fn tetrahedra(&self) -> &[[usize; 4]] {
        match &self.kind {
            Kind::Solid(s) => s.tetrahedra(),
            _ => &[],
        }
    }

    /// Volume of the kept tetrahedra of a 3-D region made from tetrahedra; `None` otherwise.
    #[must_use]
    pub fn volume(&self) -> Option<f64> {
        match &self.kind {
            Kind::Solid(s) => Some(s.volume()),
            _ => None,
        }
    }

    /// Members in no kept triangle or edge (2-D) or tetrahedron (3-D), ascending; empty
    /// otherwise.
    #[must_use]
    pub fn isolated_points(&self) -> &[usize] {
        match &self.kind {
            Kind::Planar(p) => p.lone_points(),
            Kind::Solid(s) => s.lone_points(),
            _ => &[],
        }
    }

    /// The intervals `[lo, hi]` of the 1-D fallback, ascending; empty for `d ≠ 1`.
    #[must_use]
    pub fn intervals(&self) -> &[[f64; 2]] {
        match &self.kind {
            Kind::Intervals(iv) => iv.runs(),
            _ => &[],
        }
    }

    /// The convex hull of the `d ≥ 3` fallback; `None` for `d ≤ 2`.
    #[must_use]
    pub fn hull(&self) -> Option<&Hull> {
        match &self.kind {
            Kind::Hull(h) => Some(h),
            _ => None,
        }
    }

    /// Area of the kept triangles when `d = 2`; `None` otherwise (see
    /// [`length`](Self::length) for `d = 1`).
    #[must_use]
    pub fn area(&self) -> Option<f64> {
        match &self.kind {
            Kind::Planar(p) => Some(p.area()),
            _ => None,
        }
    }

    /// Total length of the intervals when `d = 1`; `None` otherwise.
    #[must_use]
    pub fn length(&self) -> Option<f64> {
        match &self.kind {
            Kind::Intervals(iv) => Some(iv.length()),
            _ => None,
        }
    }

    /// Whether `q` lies within [`tolerance`](Self::tolerance) of the region.
    ///
    /// A query of the wrong length (a `debug_assert` in debug builds) or with a non-finite
    /// component is not contained; [`try_contains`](Self::try_contains) reports an error
    /// instead. Allocation-free for `d ≤ 2`.
    #[must_use]
    pub fn contains(&self, q: &[f64]) -> bool {
        debug_assert_eq!(q.len(), self.dim(), "query dimension");
        if q.len() != self.dim() {
            return false;
        }
        match &self.kind {
            Kind::Planar(p) => p.contains([q[0], q[1]], self.tol),
            Kind::Intervals(iv) => iv.nearest(q[0]).1 <= self.tol,
            Kind::Hull(h) => h.contains(q),
            Kind::Solid(s) => s.contains([q[0], q[1], q[2]], self.tol),
        }
    }

    /// Checked [`contains`](Self::contains).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`] or [`RegionError::QueryNonFinite`].
    pub fn try_contains(&self, q: &[f64]) -> Result<bool, RegionError> {
        Geometry::try_contains(self, q)
    }

    /// Writes the nearest point of the region to `q` into `out` and returns its distance; a
    /// query within [`tolerance`](Self::tolerance) is returned itself with distance 0.
    ///
    /// When `q` or `out` has the wrong length, `out` is left alone and NaN is returned; a
    /// non-finite query gives NaN. Allocation-free for `d ≤ 2`.
    pub fn nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> f64 {
        Geometry::nearest_point_into(self, q, out)
    }

    /// Checked [`nearest_point_into`](Self::nearest_point_into).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`], [`RegionError::QueryNonFinite`] or
    /// [`RegionError::OutputDimension`].
    pub fn try_nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> Result<f64, RegionError> {
        Geometry::try_nearest_point_into(self, q, out)
    }

    /// The nearest point of the region to `q` and its distance.
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`] or [`RegionError::QueryNonFinite`].
    pub fn try_nearest_point(&self, q: &[f64]) -> Result<(Vec<f64>, f64), RegionError> {
        Geometry::try_nearest_point(self, q)
    }
}

impl Geometry for SupportRegion {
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

    /// [`nearest_point_into`](Self::nearest_point_into) when the region lies within `limit`
    /// of `q` (same point, same distance); when it lies farther, may give up early and return
    /// +∞ with `out` unspecified. Clamping among several regions passes the best distance so
    /// far. With `outside`, the caller knows that the region does not contain `q`
    /// ([`contains`](Self::contains) said so, or its bounding box does not hold `q`), and the
    /// inside of the region is not searched again.
    fn nearest_point_within(&self, q: &[f64], out: &mut [f64], limit: f64, outside: bool) -> f64 {
        debug_assert_eq!(q.len(), self.dim(), "query dimension");
        debug_assert_eq!(out.len(), self.dim(), "output dimension");
        if q.len() != self.dim() || out.len() != self.dim() || !q.iter().all(|v| v.is_finite()) {
            return f64::NAN;
        }
        let d = match &self.kind {
            Kind::Planar(p) => {
                let (q, limit) = ([q[0], q[1]], limit.max(self.tol));
                let found = if outside {
                    p.nearest_outside_within(q, limit)
                } else {
                    p.nearest_within(q, limit)
                };
                let Some((n, d)) = found else {
                    return f64::INFINITY;
                };
                out.copy_from_slice(&n);
                d
            }
            Kind::Intervals(iv) => {
                let (c, d) = iv.nearest(q[0]);
                out[0] = c;
                d
            }
            Kind::Hull(h) => return h.nearest_point_into(q, out),
            Kind::Solid(s) => {
                let (q, limit) = ([q[0], q[1], q[2]], limit.max(self.tol));
                let found = if outside {
                    s.nearest_outside_within(q, limit)
                } else {
                    s.nearest_within(q, limit)
                };
                let Some((n, d)) = found else {
                    return f64::INFINITY;
                };
                out.copy_from_slice(&n);
                d
            }
        };
        if d <= self.tol {
            out.copy_from_slice(q);
            0.0
        } else {
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// An L-shaped trajectory: along the x axis, then up the line x = 4.
    pub(super) fn l_shape() -> Vec<[f64; 2]> {
        let mut pts = Vec::new();
        for i in 0..=8 {
            let x = 0.5 * f64::from(i);
            pts.push([x, 0.0]);
            pts.push([x, 0.5]);
        }
        for j in 2..=8 {
            let y = 0.5 * f64::from(j);
            pts.push([3.5, y]);
            pts.push([4.0, y]);
        }
        pts
    }

    #[test]
    fn follows_a_bent_trajectory() {
        let pts = l_shape();
        let s = SupportRegion::try_new(&pts, 0.75).unwrap();
        let h = Hull::try_new(&pts).unwrap();
        // The empty corner is inside the convex hull but not the support region.
        let corner = [2.5, 2.0];
        assert!(h.contains(&corner));
        assert!(!s.contains(&corner));
        let (n, d) = s.try_nearest_point(&corner).unwrap();
        assert!((d - 1.0).abs() < 1e-12 && s.contains(&n), "{d} {n:?}");
        assert!((n[0] - 3.5).abs() < 1e-12 && (n[1] - 2.0).abs() < 1e-12);
        // Strip interiors are covered.
        assert!(s.contains(&[1.2, 0.25]) && s.contains(&[3.75, 3.1]));
        for p in &pts {
            assert!(s.contains(p));
        }
        // Area: [0, 4] × [0, 0.5] plus [3.5, 4] × [0.5, 4], plus the one Delaunay triangle
        // (3, 0.5), (3.5, 0.5), (3.5, 1) in the inner corner, whose edges are ≤ 0.71.
        let area = s.area().unwrap();
        assert!((area - (2.0 + 1.75 + 0.125)).abs() < 1e-9, "{area}");
        assert!(area < h.area().unwrap());
        assert!(!s.triangles().is_empty() && s.edges().is_empty());
        assert!(s.isolated_points().is_empty());
    }

    #[test]
    fn collinear_and_sparse_sets_keep_segments_and_points() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [10.0, 0.0]];
        let s = SupportRegion::try_new(&pts, 1.5).unwrap();
        assert!(s.triangles().is_empty());
        assert_eq!(s.edges().len(), 2);
        assert_eq!(s.isolated_points(), &[3]);
        assert!(s.contains(&[1.5, 0.0]) && !s.contains(&[5.0, 0.0]) && s.contains(&[10.0, 0.0]));
        assert_eq!(s.area(), Some(0.0));
        let (n, d) = s.try_nearest_point(&[1.5, 1.0]).unwrap();
        assert!((d - 1.0).abs() < 1e-12 && (n[0] - 1.5).abs() < 1e-12 && n[1].abs() < 1e-12);
        let single = SupportRegion::try_new(&[[3.0, 4.0]], 1.0).unwrap();
        assert_eq!(single.isolated_points(), &[0]);
        assert!((single.try_nearest_point(&[0.0, 0.0]).unwrap().1 - 5.0).abs() < 1e-12);
    }

    #[test]
    fn duplicates_use_the_lowest_index() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
        let s = SupportRegion::try_new(&pts, 2.0).unwrap();
        assert_eq!(s.triangles().len(), 1);
        let mut t = s.triangles()[0];
        t.sort_unstable();
        assert_eq!(t, [0, 1, 2]);
        assert!((s.area().unwrap() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn one_dimensional_fallback() {
        let s = SupportRegion::try_new(&[[0.0], [1.0], [5.0], [2.0]], 1.5).unwrap();
        assert_eq!(s.intervals(), &[[0.0, 2.0], [5.0, 5.0]]);
        assert!(s.contains(&[1.5]) && !s.contains(&[3.0]));
        assert_eq!(s.length(), Some(2.0));
        assert_eq!(s.area(), None);
        let (n, d) = s.try_nearest_point(&[3.9]).unwrap();
        assert!((n[0] - 5.0).abs() < 1e-12 && (d - 1.1).abs() < 1e-12);
    }

    #[test]
    fn three_dimensional_fallback_is_the_hull() {
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let s = SupportRegion::try_new(&pts, 0.1).unwrap();
        assert_eq!(s.hull().map(Hull::vertices), Some(&[0, 1, 2, 3][..]));
        assert!(s.contains(&[0.1, 0.1, 0.1]));
    }

    #[test]
    fn errors() {
        assert_eq!(
            SupportRegion::try_new(&[[0.0, 0.0]], 0.0).err(),
            Some(RegionError::InvalidMaxEdge { value: 0.0 })
        );
        assert!(matches!(
            SupportRegion::try_new(&[[0.0, 0.0]], f64::NAN),
            Err(RegionError::InvalidMaxEdge { .. })
        ));
        assert!(matches!(
            SupportRegion::try_new(&[[0.0, 0.0], [1e70, 0.0]], 1.0),
            Err(RegionError::CoordinateOutOfRange {
                index: 1,
                component: 0,
                ..
            })
        ));
        let s = SupportRegion::try_new(&[[0.0, 0.0], [1.0, 0.0]], 2.0).unwrap();
        assert!(matches!(
            s.try_contains(&[0.0]),
            Err(RegionError::QueryDimension { .. })
        ));
    }

    #[test]
    fn serde_round_trip() {
        let s = SupportRegion::try_new(&l_shape(), 0.75).unwrap();
        let json = serde_json::to_string(&s).unwrap();
        let back: SupportRegion = serde_json::from_str(&json).unwrap();
        assert_eq!(back.triangles(), s.triangles());
        assert_eq!(back.max_edge(), 0.75);
        // The query index is not serialized: the file is the same, and the rebuilt index
        // gives the same answers.
        assert_eq!(serde_json::to_string(&back).unwrap(), json);
        for q in [[2.5, 2.0], [1.2, 0.25], [-3.0, 7.0], [3.75, 3.1]] {
            assert_eq!(back.contains(&q), s.contains(&q));
            assert_eq!(back.try_nearest_point(&q), s.try_nearest_point(&q));
        }
        let bad = r#"{"points":[[0.0,1.0]],"max_edge":-1.0,"tolerance":{"Relative":1e-9}}"#;
        assert!(serde_json::from_str::<SupportRegion>(bad).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn support_properties(
            pts in prop::collection::vec(prop::array::uniform2(-5.0..5.0f64), 1..30),
            max_edge in 0.5..6.0f64,
            q in prop::array::uniform2(-8.0..8.0f64),
        ) {
            let s = SupportRegion::try_new(&pts, max_edge).unwrap();
            for p in &pts {
                prop_assert!(s.contains(p));
            }
            let (c, d) = s.try_nearest_point(&q).unwrap();
            prop_assert!(d >= 0.0);
            prop_assert!(s.contains(&c));
            prop_assert_eq!(d == 0.0, s.contains(&q));
            let (c2, d2) = s.try_nearest_point(&c).unwrap();
            prop_assert_eq!(&c2[..], &c[..]);
            prop_assert_eq!(d2, 0.0);
            // The support region lies inside the convex hull.
            let h = Hull::try_new(&pts).unwrap();
            if s.contains(&q) {
                prop_assert!(h.contains(&q));
            }
            prop_assert!(s.area().unwrap() <= h.area().unwrap() + 1e-9);
        }
    }
}
