//! Errors of the hull and region constructors and of their checked queries.

use super::points::MAX_COORD;

/// Errors in caller-supplied points, tolerances or queries of [`Hull`](super::Hull),
/// [`SupportRegion`](super::SupportRegion) and [`Region`](super::Region).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RegionError {
    /// The point set holds no point.
    #[error("a hull needs at least one point, got none")]
    Empty,
    /// The first point has no component (the dimension must be at least 1).
    #[error("point 0 is empty: the dimension must be at least 1")]
    ZeroDimension,
    /// A point's length differs from the first point's.
    #[error("point {index}: has dimension {found}, expected {expected} (as point 0)")]
    DimensionMismatch {
        /// Index of the point at fault.
        index: usize,
        /// Dimension of point 0.
        expected: usize,
        /// Dimension found.
        found: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point {index}: component {component} is not finite ({value})")]
    NonFinite {
        /// Index of the point at fault.
        index: usize,
        /// Component index inside the point.
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// A coordinate is too large in magnitude for the Delaunay triangulation
    /// (above `spade::MAX_ALLOWED_VALUE`, about 3.2e60).
    #[error("point {index}: component {component} is out of the triangulation's range ({value})")]
    CoordinateOutOfRange {
        /// Index of the point at fault.
        index: usize,
        /// Component index inside the point.
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// A coordinate is too large in magnitude for distances between points to stay finite
    /// (beyond `±1e150`; squared distances would overflow to infinity and then NaN).
    #[error("point {index}: component {component} is {value}, beyond ±{limit}")]
    CoordinateTooLarge {
        /// Index of the point at fault.
        index: usize,
        /// Component index inside the point.
        component: usize,
        /// The offending value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// The tolerance is not a positive finite number.
    #[error("tolerance must be positive and finite, got {value}")]
    InvalidTolerance {
        /// The offending value.
        value: f64,
    },
    /// The support region's `max_edge` is not a positive finite number.
    #[error("max_edge must be positive and finite, got {value}")]
    InvalidMaxEdge {
        /// The offending value.
        value: f64,
    },
    /// A region's triangle names a point that does not exist, or one point twice.
    #[error("triangles[{triangle}] names a point out of range (< {points}) or one point twice")]
    TriangleIndex {
        /// Index of the triangle.
        triangle: usize,
        /// Number of points.
        points: usize,
    },
    /// Triangles were given for points that are not 2-D.
    #[error("a region of triangles needs 2-D points, got dimension {dim}")]
    TrianglesNotPlanar {
        /// The points' dimension.
        dim: usize,
    },
    /// Tetrahedra were given for points that are not 3-D.
    #[error("a region of tetrahedra needs 3-D points, got dimension {dim}")]
    TetrahedraNotSolid {
        /// The points' dimension.
        dim: usize,
    },
    /// A serialized region names both triangles and tetrahedra.
    #[error("a region has either `triangles` (2-D) or `tetrahedra` (3-D), not both")]
    TrianglesAndTetrahedra,
    /// A query's length differs from the region's dimension.
    #[error("query has dimension {found}, expected {expected}")]
    QueryDimension {
        /// The region's dimension.
        expected: usize,
        /// The query's length.
        found: usize,
    },
    /// A query component is NaN or infinite.
    #[error("query component {component} is not finite ({value})")]
    QueryNonFinite {
        /// Component index inside the query.
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// A query component is beyond `±1e150`, where distances to the region overflow (checked
    /// by every `try_*` query, like [`RegionError::QueryNonFinite`]).
    #[error("query component {component} is {value}, beyond ±{limit}")]
    QueryTooLarge {
        /// Component index inside the query.
        component: usize,
        /// The offending value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// An output buffer's length differs from the region's dimension.
    #[error("output buffer has length {found}, expected {expected}")]
    OutputDimension {
        /// The region's dimension.
        expected: usize,
        /// The buffer's length.
        found: usize,
    },
}

/// Checks a point queried of a region of dimension `dim` (and optionally an output buffer).
pub(crate) fn check_point(q: &[f64], dim: usize, out: Option<&[f64]>) -> Result<(), RegionError> {
    if q.len() != dim {
        return Err(RegionError::QueryDimension {
            expected: dim,
            found: q.len(),
        });
    }
    if let Some((component, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(RegionError::QueryNonFinite { component, value });
    }
    if let Some((component, &value)) = q.iter().enumerate().find(|(_, v)| v.abs() > MAX_COORD) {
        return Err(RegionError::QueryTooLarge {
            component,
            value,
            limit: MAX_COORD,
        });
    }
    if let Some(out) = out
        && out.len() != dim
    {
        return Err(RegionError::OutputDimension {
            expected: dim,
            found: out.len(),
        });
    }
    Ok(())
}
