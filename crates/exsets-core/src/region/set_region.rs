//! [`Region`]: a set's valid region, convex hull or support region, behind one API.

use serde::{Deserialize, Serialize};

use super::geometry::Geometry;
use super::{Hull, RegionError, SupportRegion};

/// The valid region of an example set: its convex hull (the paper's choice) or its
/// [`SupportRegion`]. Set learning and query-time selection use only this API, so they treat
/// both alike.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Region {
    /// The convex hull of the set's parameters.
    ConvexHull(Hull),
    /// The region that follows the set's parameters.
    Support(SupportRegion),
}

impl From<Hull> for Region {
    fn from(h: Hull) -> Self {
        Self::ConvexHull(h)
    }
}

impl From<SupportRegion> for Region {
    fn from(s: SupportRegion) -> Self {
        Self::Support(s)
    }
}

impl Region {
    /// The variant's geometry, for the accessors and checked queries; the unchecked queries
    /// match on the variant instead, so they call its implementation statically.
    fn geometry(&self) -> &dyn Geometry {
        match self {
            Self::ConvexHull(h) => h,
            Self::Support(s) => s,
        }
    }

    /// Dimension of the parameter space.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.geometry().dim()
    }

    /// The bounding box of the region's points, `[lo, hi]` per dimension: the region lies
    /// inside it.
    pub(crate) fn bounds(&self) -> Vec<[f64; 2]> {
        let (lo, hi) = self.geometry().points().bbox();
        lo.into_iter().zip(hi).map(|(l, h)| [l, h]).collect()
    }

    /// Number of the points the region was built from.
    pub(crate) fn point_count(&self) -> usize {
        self.geometry().points().len()
    }

    /// Point `i` of the points the region was built from.
    pub(crate) fn point(&self, i: usize) -> &[f64] {
        self.geometry().points().point(i)
    }

    /// The absolute tolerance, in parameter units.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.geometry().tolerance()
    }

    /// The region's 2-D measure when `d = 2` (0 for a segment or point); `None` for `d ≠ 2`.
    #[must_use]
    pub fn area(&self) -> Option<f64> {
        self.geometry().area()
    }

    /// Whether `q` lies within the region's tolerance; the unchecked fast path of
    /// [`Hull::contains`] / [`SupportRegion::contains`].
    #[must_use]
    #[inline]
    pub fn contains(&self, q: &[f64]) -> bool {
        match self {
            Self::ConvexHull(h) => Geometry::contains(h, q),
            Self::Support(s) => Geometry::contains(s, q),
        }
    }

    /// Checked [`contains`](Self::contains).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`] or [`RegionError::QueryNonFinite`].
    pub fn try_contains(&self, q: &[f64]) -> Result<bool, RegionError> {
        self.geometry().try_contains(q)
    }

    /// Nearest point of the region into `out`, returning its distance (0 and `q` itself when
    /// contained; NaN on wrong lengths or a non-finite query).
    #[inline]
    pub fn nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> f64 {
        self.nearest(q, out, f64::INFINITY, false)
    }

    /// [`nearest_point_into`](Self::nearest_point_into) for a `q` the region is known not to
    /// contain ([`contains`](Self::contains) said so), when the region lies within `limit` of
    /// `q`; when it lies farther, may return +∞ sooner with `out` unspecified.
    #[inline]
    pub(crate) fn nearest_point_outside(&self, q: &[f64], out: &mut [f64], limit: f64) -> f64 {
        self.nearest(q, out, limit, true)
    }

    /// [`nearest_point_into`](Self::nearest_point_into) when the region lies within `limit`
    /// of `q`; when it lies farther, may return +∞ sooner with `out` unspecified.
    #[inline]
    pub(crate) fn nearest_point_within(&self, q: &[f64], out: &mut [f64], limit: f64) -> f64 {
        self.nearest(q, out, limit, false)
    }

    /// The variant's [`Geometry::nearest_point_within`], called statically.
    #[inline]
    fn nearest(&self, q: &[f64], out: &mut [f64], limit: f64, outside: bool) -> f64 {
        match self {
            Self::ConvexHull(h) => h.nearest_point_within(q, out, limit, outside),
            Self::Support(s) => s.nearest_point_within(q, out, limit, outside),
        }
    }

    /// Checked [`nearest_point_into`](Self::nearest_point_into).
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`], [`RegionError::QueryNonFinite`] or
    /// [`RegionError::OutputDimension`].
    pub fn try_nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> Result<f64, RegionError> {
        self.geometry().try_nearest_point_into(q, out)
    }

    /// The nearest point of the region to `q` and its distance.
    ///
    /// # Errors
    /// [`RegionError::QueryDimension`] or [`RegionError::QueryNonFinite`].
    pub fn try_nearest_point(&self, q: &[f64]) -> Result<(Vec<f64>, f64), RegionError> {
        self.geometry().try_nearest_point(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_variants_answer_alike_on_a_convex_set() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let regions = [
            Region::from(Hull::try_new(&pts).unwrap()),
            Region::from(SupportRegion::try_new(&pts, 2.0).unwrap()),
        ];
        for r in &regions {
            assert_eq!(r.dim(), 2);
            assert!((r.area().unwrap() - 1.0).abs() < 1e-12);
            assert!(r.contains(&[0.5, 0.5]) && !r.contains(&[1.5, 0.5]));
            assert_eq!(r.try_contains(&[0.5, 0.5]), Ok(true));
            let mut out = [0.0; 2];
            let d = r.nearest_point_into(&[1.5, 0.5], &mut out);
            assert!((d - 0.5).abs() < 1e-12 && (out[0] - 1.0).abs() < 1e-12);
            let (p, d) = r.try_nearest_point(&[0.5, 0.5]).unwrap();
            assert_eq!((p, d), (vec![0.5, 0.5], 0.0));
            assert!(r.tolerance() > 0.0 && r.tolerance() < 1e-8);
            assert!(r.try_nearest_point_into(&[0.0], &mut out).is_err());
        }
    }

    #[test]
    fn serde_round_trip_keeps_the_variant() {
        let r = Region::Support(SupportRegion::try_new(&[[0.0], [1.0], [3.0]], 1.0).unwrap());
        let json = serde_json::to_string(&r).unwrap();
        let back: Region = serde_json::from_str(&json).unwrap();
        assert!(matches!(back, Region::Support(_)));
        assert!(back.contains(&[0.5]) && !back.contains(&[2.0]));
        assert_eq!(back.area(), None);
    }
}
