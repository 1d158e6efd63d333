//! Errors of query-time synthesis.

use crate::rbf::RbfError;
use crate::region::MAX_COORD;
use crate::sets::SetError;

/// What can go wrong when building a model or answering a query.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SelectError {
    /// The learned sets are empty: there is nothing to answer queries with.
    #[error("the model has no example set; learn with a larger epsilon or more examples")]
    NoSets,
    /// The learned sets refer to a different number of examples than given.
    #[error("the sets were learned from {expected} examples, but {found} were given")]
    ExampleCount {
        /// Examples the sets were learned from.
        expected: usize,
        /// Examples given.
        found: usize,
    },
    /// A set names an example (a member or hull member) that the sequence does not have.
    #[error("set {set} names example {index}, but only {examples} examples were given")]
    MemberIndex {
        /// Index of the set at fault.
        set: usize,
        /// The example index it names.
        index: usize,
        /// Examples given.
        examples: usize,
    },
    /// A set's region or median parameter has another dimension than the examples.
    #[error("set {set} has dimension {found}, the examples' parameters have {expected}")]
    SetDimension {
        /// Index of the set at fault.
        set: usize,
        /// The examples' parameter dimension.
        expected: usize,
        /// The set's region or median dimension.
        found: usize,
    },
    /// The adjacency graph names a set that does not exist.
    #[error("set {set} is adjacent to set {adjacent}, but there are {sets} sets")]
    AdjacentIndex {
        /// Index of the set whose adjacency list is at fault.
        set: usize,
        /// The set index it names.
        adjacent: usize,
        /// Number of sets.
        sets: usize,
    },
    /// A set that its examples cannot have produced: a list out of order, hull members that
    /// are not members, a region not built from the set's examples, a tolerance out of range,
    /// an adjacency that is not symmetric or names the set itself.
    #[error("set {set}: {field} {problem}")]
    SetInconsistent {
        /// Index of the set.
        set: usize,
        /// The field at fault.
        field: &'static str,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A query of the wrong dimension.
    #[error("query has dimension {found}, the model's parameters have {expected}")]
    QueryDimension {
        /// The model's parameter dimension.
        expected: usize,
        /// The query's.
        found: usize,
    },
    /// A NaN or infinite query component.
    #[error("query[{component}] is not finite ({value})")]
    QueryNonFinite {
        /// Index of the component.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// A query component beyond `±1e150`, where distances to regions and kernel values
    /// overflow to infinity (the bound of [`crate::region::RegionError::QueryTooLarge`]).
    #[error("query[{component}] = {value:e} is beyond ±{limit:e}")]
    QueryTooLarge {
        /// Index of the component.
        component: usize,
        /// Its value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// The local baseline's neighbour count is too small or too large.
    #[error("neighbours: k must be in {min}..={max}, got {found}")]
    Neighbours {
        /// Smallest k the network's tail needs.
        min: usize,
        /// Number of examples.
        max: usize,
        /// k given.
        found: usize,
    },
    /// A network could not be fitted.
    #[error(transparent)]
    Rbf(#[from] RbfError),
    /// The learning parameters stored with the sets are out of range.
    #[error(transparent)]
    Params(SetError),
}

/// Checks a query's dimension and finiteness.
pub(crate) fn check_query(x: &[f64], dim: usize) -> Result<(), SelectError> {
    if x.len() != dim {
        return Err(SelectError::QueryDimension {
            expected: dim,
            found: x.len(),
        });
    }
    if let Some((component, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SelectError::QueryNonFinite { component, value });
    }
    match x.iter().enumerate().find(|(_, v)| v.abs() > MAX_COORD) {
        Some((component, &value)) => Err(SelectError::QueryTooLarge {
            component,
            value,
            limit: MAX_COORD,
        }),
        None => Ok(()),
    }
}
