//! [`Geometry`]: the point-set questions every kind of valid region answers.
//!
//! [`Region`](super::Region) asks them of its variant through this one trait instead of
//! forwarding each question per variant.

use super::RegionError;
use super::error::check_point;
use super::points::PointSet;

/// The point-set geometry a valid region answers for: its points, tolerance and measure,
/// containment and nearest point, and their checked twins, written once here.
///
/// Implemented by [`Hull`](super::Hull) and [`SupportRegion`](super::SupportRegion), whose
/// public methods of the same names answer through it. [`Region`](super::Region) reaches the
/// accessors through `&dyn Geometry`, and the queries (`contains`, `nearest_point_*`) through a
/// `match` that calls the variant's implementation statically, so the hot paths stay inlined.
pub(crate) trait Geometry {
    /// The points the region was built from.
    fn points(&self) -> &PointSet;

    /// The absolute tolerance, in parameter units.
    fn tolerance(&self) -> f64;

    /// The region's 2-D measure when `d = 2` (0 for a segment or point); `None` for `d ≠ 2`.
    fn area(&self) -> Option<f64>;

    /// Whether `q` lies within the tolerance of the region; `false` for a query of the wrong
    /// length or with a non-finite component.
    fn contains(&self, q: &[f64]) -> bool;

    /// The nearest point of the region to `q` into `out` and its distance (0 and `q` itself
    /// when contained; NaN on wrong lengths or a non-finite query), when the region lies within
    /// `limit` of `q`; when it lies farther, may return +∞ sooner with `out` unspecified. With
    /// `outside`, the caller knows that the region does not contain `q`.
    fn nearest_point_within(&self, q: &[f64], out: &mut [f64], limit: f64, outside: bool) -> f64;

    /// Dimension `d` of the points.
    fn dim(&self) -> usize {
        self.points().dim()
    }

    /// Input point `i`, or `None` when out of range.
    fn point(&self, i: usize) -> Option<&[f64]> {
        let points = self.points();
        (i < points.len()).then(|| points.point(i))
    }

    /// [`nearest_point_within`](Self::nearest_point_within) with no limit, for any `q`.
    fn nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> f64 {
        self.nearest_point_within(q, out, f64::INFINITY, false)
    }

    /// Checked [`contains`](Self::contains).
    fn try_contains(&self, q: &[f64]) -> Result<bool, RegionError> {
        check_point(q, self.dim(), None)?;
        Ok(self.contains(q))
    }

    /// Checked [`nearest_point_into`](Self::nearest_point_into).
    fn try_nearest_point_into(&self, q: &[f64], out: &mut [f64]) -> Result<f64, RegionError> {
        check_point(q, self.dim(), Some(out))?;
        Ok(self.nearest_point_into(q, out))
    }

    /// The nearest point of the region to `q` and its distance.
    fn try_nearest_point(&self, q: &[f64]) -> Result<(Vec<f64>, f64), RegionError> {
        let mut out = vec![0.0; self.dim()];
        let d = self.try_nearest_point_into(q, &mut out)?;
        Ok((out, d))
    }
}
