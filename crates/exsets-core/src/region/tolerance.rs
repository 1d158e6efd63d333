//! How close counts as "the same" or "inside" for hulls and regions.

use serde::{Deserialize, Serialize};

use super::RegionError;

/// The geometric tolerance of a [`Hull`](super::Hull) or [`SupportRegion`](super::SupportRegion).
///
/// It resolves to one absolute length `tol` per region:
///
/// * a query is *contained* when its distance to the region is at most `tol`;
/// * structural decisions use `tol / 2`: two input points closer than `tol / 2` are duplicates,
///   a point within `tol / 2` of the convex hull of the others is not extreme, and the set is
///   treated as lying in a lower-dimensional affine span when every point is within `tol / 2`
///   of it. The halving leaves every input point inside with a margin.
///
/// The default is [`Tolerance::Relative`]`(1e-9)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Tolerance {
    /// `tol = factor × scale`, where `scale` is the diagonal of the points' bounding box, or,
    /// when all points coincide, the largest absolute coordinate (at least 1).
    Relative(f64),
    /// `tol` is this length, in parameter units.
    Absolute(f64),
}

impl Default for Tolerance {
    fn default() -> Self {
        Self::Relative(1e-9)
    }
}

impl Tolerance {
    /// The default relative factor, `1e-9` of the bounding-box diagonal.
    pub const DEFAULT_RELATIVE: f64 = 1e-9;

    /// Checks the factor or length.
    ///
    /// # Errors
    /// [`RegionError::InvalidTolerance`] when it is not positive and finite.
    pub fn check(self) -> Result<Self, RegionError> {
        let value = match self {
            Self::Relative(v) | Self::Absolute(v) => v,
        };
        if value.is_finite() && value > 0.0 {
            Ok(self)
        } else {
            Err(RegionError::InvalidTolerance { value })
        }
    }

    /// The absolute tolerance for a set whose bounding-box diagonal is `diag` and whose largest
    /// absolute coordinate is `max_abs`.
    #[must_use]
    pub(crate) fn resolve(self, diag: f64, max_abs: f64) -> f64 {
        match self {
            Self::Absolute(v) => v,
            Self::Relative(f) => {
                let scale = if diag > 0.0 { diag } else { max_abs.max(1.0) };
                f * scale
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_non_positive_and_nan() {
        for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Tolerance::Relative(v).check(),
                Err(RegionError::InvalidTolerance { .. })
            ));
            assert!(Tolerance::Absolute(v).check().is_err());
        }
        assert!(Tolerance::default().check().is_ok());
    }

    #[test]
    fn relative_uses_diagonal_or_magnitude() {
        let t = Tolerance::Relative(1e-9);
        assert!((t.resolve(5.0, 3.0) - 5e-9).abs() < 1e-24);
        assert!((t.resolve(0.0, 100.0) - 1e-7).abs() < 1e-22);
        assert!((t.resolve(0.0, 0.0) - 1e-9).abs() < 1e-24);
        assert!((Tolerance::Absolute(0.5).resolve(5.0, 3.0) - 0.5).abs() < 1e-15);
    }
}
