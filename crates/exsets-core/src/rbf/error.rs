//! Errors of RBF fitting and evaluation.

use super::kernel::Tail;

/// Errors in RBF parameters, training data or queries.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RbfError {
    /// No centre was given.
    #[error("an RBF needs at least one centre, got none")]
    NoCentres,
    /// A centre (or query) has no component.
    #[error("centre {index}: the parameter vector is empty (dimension must be at least 1)")]
    ZeroDimension {
        /// Index of the centre at fault.
        index: usize,
    },
    /// A centre's dimension differs from centre 0's.
    #[error("centre {index}: dimension {found}, expected {expected} (as centre 0)")]
    CentreDimension {
        /// Index of the centre at fault.
        index: usize,
        /// Dimension of centre 0.
        expected: usize,
        /// Dimension found.
        found: usize,
    },
    /// The number of value vectors differs from the number of centres.
    #[error("got {found} value vectors for {expected} centres")]
    ValueCount {
        /// Number of centres.
        expected: usize,
        /// Number of value vectors.
        found: usize,
    },
    /// A value vector is empty.
    #[error("value {index}: the value vector is empty (width must be at least 1)")]
    ZeroWidth {
        /// Index of the value vector at fault.
        index: usize,
    },
    /// A value vector's width differs from value 0's.
    #[error("value {index}: width {found}, expected {expected} (as value 0)")]
    ValueWidth {
        /// Index of the value vector at fault.
        index: usize,
        /// Width of value 0.
        expected: usize,
        /// Width found.
        found: usize,
    },
    /// A number is NaN or infinite.
    #[error("{field}[{index}][{component}] is not finite ({value})")]
    NonFinite {
        /// `"centres"`, `"values"` or `"query"`.
        field: &'static str,
        /// Index of the vector at fault (0 for a single query).
        index: usize,
        /// Component inside that vector.
        component: usize,
        /// The offending value.
        value: f64,
    },
    /// A kernel's shape parameter is not positive and finite.
    #[error("kernel {kernel}: shape parameter epsilon must be positive and finite, got {value}")]
    InvalidShape {
        /// Kernel name.
        kernel: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The smoothing is negative or not finite.
    #[error("smoothing must be finite and at least 0, got {value}")]
    InvalidSmoothing {
        /// The offending value.
        value: f64,
    },
    /// The pseudo-inverse tolerance is not in (0, 1).
    #[error("relative tolerance must lie in (0, 1), got {value}")]
    InvalidTolerance {
        /// The offending value.
        value: f64,
    },
    /// Fewer centres than polynomial-tail terms.
    #[error("a {tail:?} tail in dimension {dim} needs at least {needed} centres, got {found}")]
    TooFewCentres {
        /// The tail asked for.
        tail: Tail,
        /// Parameter dimension.
        dim: usize,
        /// Number of tail terms (the minimum number of centres).
        needed: usize,
        /// Number of centres given.
        found: usize,
    },
    /// The polynomial matrix of the centres does not have full column rank (for an affine tail:
    /// the centres lie in a lower-dimensional affine subspace, e.g. collinear points in 2-D).
    #[error(
        "the {tail:?} tail is not determined by these centres: polynomial matrix has rank {rank}, needs {needed}"
    )]
    TailRankDeficient {
        /// The tail asked for.
        tail: Tail,
        /// Numerical rank of the polynomial matrix.
        rank: usize,
        /// Number of tail terms.
        needed: usize,
    },
    /// A query's dimension differs from the centres'.
    #[error("query {index}: dimension {found}, expected {expected}")]
    QueryDimension {
        /// Index of the query at fault (0 for a single query).
        index: usize,
        /// Dimension of the centres.
        expected: usize,
        /// Dimension found.
        found: usize,
    },
    /// An output buffer has the wrong length.
    #[error("{buffer}: length {found}, expected {expected}")]
    OutputLength {
        /// Which buffer (`"out"`, `"weights"`).
        buffer: &'static str,
        /// Required length.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// The fitted coefficients are not all finite: the values or the kernel's values at the
    /// centres' distances are too large for `f64` arithmetic (say, values near `f64::MAX`, or
    /// a huge shape parameter).
    #[error(
        "the fitted coefficients are not finite: the values or the kernel values are too large"
    )]
    NonFiniteFit,
    /// The network's output at a query is not finite: its coefficients times the kernel's
    /// values there overflow.
    #[error("the output at the query is not finite: the network's values overflow there")]
    NonFiniteOutput,
    /// The eigendecomposition behind the pseudo-inverse did not converge (or the system held
    /// non-finite numbers, which cannot come from checked input unless it overflowed).
    #[error("the pseudo-inverse failed: {reason}")]
    SolveFailed {
        /// What went wrong.
        reason: &'static str,
    },
}
