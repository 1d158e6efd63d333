//! The crate's one error type.

use exsets_core::DataError;

/// Everything that can go wrong in the arm world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ArmError {
    /// A length, width, radius or size is zero or negative.
    #[error("{field} must be > 0, got {value}")]
    NonPositive {
        /// The field at fault, e.g. `"upper_len"`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A value is NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// The field at fault, e.g. `"hand.x"`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A field of one obstacle is invalid (not finite, or not > 0 where a size is expected).
    #[error(
        "obstacle {index}: {field} is invalid ({value}); sizes must be finite and > 0, positions finite"
    )]
    InvalidObstacle {
        /// Index of the obstacle in the scene.
        index: usize,
        /// The field at fault, e.g. `"radius"`.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The canvas has zero width or height.
    #[error("the scene's canvas is empty: {width}x{height} pixels")]
    EmptyCanvas {
        /// Canvas width in pixels.
        width: u32,
        /// Canvas height in pixels.
        height: u32,
    },
    /// The canvas is larger than the renderer accepts.
    #[error("the scene's canvas {width}x{height} exceeds {max} pixels on a side")]
    CanvasTooLarge {
        /// Canvas width in pixels.
        width: u32,
        /// Canvas height in pixels.
        height: u32,
        /// The largest side allowed.
        max: u32,
    },
    /// The hand position lies outside the annulus the arm can reach.
    #[error(
        "hand ({x}, {y}) is out of reach: {distance_px} px from the shoulder, reach is [{min_px}, {max_px}] px"
    )]
    OutOfReach {
        /// Hand x, pixels.
        x: f64,
        /// Hand y, pixels.
        y: f64,
        /// Distance of the hand from the shoulder, pixels.
        distance_px: f64,
        /// Inner radius of the reachable annulus, `|l1 - l2|`.
        min_px: f64,
        /// Outer radius of the reachable annulus, `l1 + l2`.
        max_px: f64,
    },
    /// Both elbow configurations reaching the hand position collide with an obstacle.
    #[error("hand ({x}, {y}) is blocked: both elbow configurations collide with an obstacle")]
    Blocked {
        /// Hand x, pixels.
        x: f64,
        /// Hand y, pixels.
        y: f64,
    },
    /// A contour has the wrong number of points.
    #[error("contour has {found} points, the scene's contours have {expected}")]
    ContourLength {
        /// The scene's contour point count.
        expected: usize,
        /// The count found.
        found: usize,
    },
    /// A count parameter is too small.
    #[error("{field} must be at least {min}, got {found}")]
    TooFew {
        /// The field at fault, e.g. `"contour_points"`.
        field: &'static str,
        /// The smallest allowed value.
        min: usize,
        /// The value given.
        found: usize,
    },
    /// A ratio parameter lies outside its allowed interval.
    #[error("{field} must lie in [{min}, {max}], got {value}")]
    OutOfRange {
        /// The field at fault, e.g. `"momentum"`.
        field: &'static str,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
        /// The value given.
        value: f64,
    },
    /// Every sample of a trajectory was unreachable, so no example sequence can be formed.
    #[error("no reachable sample: all {skipped} samples were out of reach or blocked")]
    NoReachableSample {
        /// Number of samples skipped.
        skipped: usize,
    },
    /// No preset has this name.
    #[error("unknown preset {name:?}; expected one of paper, cluttered, free")]
    UnknownPreset {
        /// The name given.
        name: String,
    },
    /// The examples were rejected by `exsets-core`.
    #[error(transparent)]
    Data(#[from] DataError),
}

/// `Ok(value)` when `value` is finite, otherwise [`ArmError::NonFinite`].
pub(crate) fn finite(field: &'static str, value: f64) -> Result<f64, ArmError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ArmError::NonFinite { field, value })
    }
}

/// `Ok(value)` when `value` is finite and > 0.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<f64, ArmError> {
    let value = finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ArmError::NonPositive { field, value })
    }
}
