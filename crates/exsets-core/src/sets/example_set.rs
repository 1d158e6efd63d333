//! One learned example set.

use serde::{Deserialize, Serialize};

use super::error::SetError;
use super::params::{Centres, ValidityMode};
use super::problem::{Candidate, Problem};
use crate::hull::{Region, SupportRegion};

/// A learned example set: examples well interpolated from the examples on its convex hull
/// in parameter space, and the region of parameter space where it answers queries.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ExampleSet {
    members: Vec<usize>,
    hull_members: Vec<usize>,
    interior_error: f64,
    median_param: Vec<f64>,
    region: Region,
}

impl ExampleSet {
    pub(crate) fn from_candidate(
        problem: &Problem,
        candidate: Candidate,
        validity: ValidityMode,
        median_step: f64,
    ) -> Result<Self, SetError> {
        let mut members = candidate.members;
        members.sort_unstable();
        let mut hull_members = candidate.hull_members;
        hull_members.sort_unstable();
        let points: Vec<&[f64]> = members.iter().map(|&i| problem.param(i)).collect();
        let region = match validity {
            ValidityMode::ConvexHull => {
                let hull_points: Vec<&[f64]> =
                    hull_members.iter().map(|&i| problem.param(i)).collect();
                Region::ConvexHull(crate::hull::Hull::try_new(&hull_points)?)
            }
            ValidityMode::Support { max_edge } => {
                Region::Support(SupportRegion::try_new(&points, max_edge)?)
            }
            ValidityMode::SupportRelative { step_multiple } => {
                let max_edge = step_multiple * median_step;
                Region::Support(SupportRegion::try_new(&points, max_edge)?)
            }
        };
        Ok(Self {
            median_param: median(&points, problem.dim()),
            members,
            hull_members,
            interior_error: candidate.interior_error,
            region,
        })
    }

    /// Indices (into the learned example sequence) of the members, ascending.
    #[must_use]
    pub fn members(&self) -> &[usize] {
        &self.members
    }

    /// Indices of the members on the convex hull in parameter space, `H_x(s)`, ascending.
    #[must_use]
    pub fn hull_members(&self) -> &[usize] {
        &self.hull_members
    }

    /// The members the set interpolates from under `centres`.
    #[must_use]
    pub fn centres(&self, centres: Centres) -> &[usize] {
        match centres {
            Centres::AllMembers => &self.members,
            Centres::HullMembers => &self.hull_members,
        }
    }

    /// `E_I(s)`: the largest error of an interior member interpolated from the hull members,
    /// in appearance units.
    #[must_use]
    pub fn interior_error(&self) -> f64 {
        self.interior_error
    }

    /// The set's median parameter: the component-wise median of its members' parameters (the
    /// mean of the two middle values for an even count). Query-time selection prefers, among
    /// sets whose region contains a query, the one whose median is closest.
    #[must_use]
    pub fn median_param(&self) -> &[f64] {
        &self.median_param
    }

    /// Where the set answers queries.
    #[must_use]
    pub fn region(&self) -> &Region {
        &self.region
    }

    /// Whether `self`'s members are a subset of (or equal to) `other`'s.
    pub(crate) fn is_subset_of(&self, other: &Self) -> bool {
        if self.members.len() > other.members.len() {
            return false;
        }
        let mut theirs = other.members.iter().peekable();
        self.members.iter().all(|m| {
            while theirs.next_if(|&&t| t < *m).is_some() {}
            theirs.next_if_eq(&m).is_some()
        })
    }
}

fn median(points: &[&[f64]], dim: usize) -> Vec<f64> {
    let mut column = Vec::with_capacity(points.len());
    (0..dim)
        .map(|k| {
            column.clear();
            column.extend(points.iter().map(|p| p[k]));
            column.sort_unstable_by(f64::total_cmp);
            let n = column.len();
            if n % 2 == 1 {
                column[n / 2]
            } else {
                0.5 * (column[n / 2 - 1] + column[n / 2])
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_is_component_wise() {
        let pts: Vec<&[f64]> = vec![&[0.0, 5.0], &[3.0, 1.0], &[1.0, 2.0], &[10.0, 0.0]];
        assert_eq!(median(&pts, 2), vec![2.0, 1.5]);
        assert_eq!(median(&pts[..3], 2), vec![1.0, 2.0]);
    }
}
