//! Errors of example-set learning.

use crate::example::DataError;
use crate::rbf::RbfError;
use crate::region::RegionError;

/// What can go wrong when learning example sets.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetError {
    /// `epsilon` is not a finite positive number.
    #[error("epsilon must be finite and > 0, got {0}")]
    Epsilon(f64),
    /// The seed count or spacing is zero.
    #[error("seeds: {what} must be at least 1, got 0")]
    Seeds {
        /// Which seed setting.
        what: &'static str,
    },
    /// The support region's edge bound (or step multiple) is not a finite positive number.
    #[error("region rule: max_edge / step_multiple must be finite and > 0, got {0}")]
    MaxEdge(f64),
    /// [`crate::sets::Centres::AllMembers`] asked of validated regions, whose sets interpolate
    /// from all their members and the examples their region admitted whatever `centres` says.
    #[error(
        "centres: AllMembers applies to convex-hull and support regions only; a validated set \
         ({rule:?}) interpolates from all its members and the examples its region admitted, so \
         leave centres at HullMembers or choose another region rule"
    )]
    CentresWithValidated {
        /// The region rule given.
        rule: crate::sets::RegionRule,
    },
    /// The largest interval tried for a seed is too small to have an interior.
    #[error("max_seed_len must be at least {min} (parameter dimension + 2), got {found}")]
    MaxSeedLen {
        /// Smallest useful value.
        min: usize,
        /// Value given.
        found: usize,
    },
    /// A parameter of more components than learning takes ([`crate::LearnParams::MAX_PARAM_DIM`]).
    #[error(
        "the parameters have {found} components; learning takes at most {max}: the hull tests \
         of every candidate set, and the examples a set needs (the dimension + 2 at least, \
         in general position), grow steeply with the dimension. Reduce the parameter (an end \
         effector's position, say)"
    )]
    ParamDimension {
        /// The examples' parameter dimension.
        found: usize,
        /// The most learning takes.
        max: usize,
    },
    /// Fewer examples than the smallest set with an interior needs.
    #[error("too few examples: a set with an interior needs at least {needed}, got {found}")]
    TooFewExamples {
        /// Examples needed (parameter dimension + 2).
        needed: usize,
        /// Examples given.
        found: usize,
    },
    /// The examples themselves are invalid.
    #[error(transparent)]
    Data(#[from] DataError),
    /// An RBF network could not be fitted (the parameters given are invalid for it).
    #[error(transparent)]
    Rbf(#[from] RbfError),
    /// A hull or region could not be built.
    #[error(transparent)]
    Region(#[from] RegionError),
    /// A new example does not match the learned examples.
    #[error("new example: parameter dimension {found}, expected {expected}")]
    NewExampleDimension {
        /// Dimension of the learned examples.
        expected: usize,
        /// Dimension given.
        found: usize,
    },
}
