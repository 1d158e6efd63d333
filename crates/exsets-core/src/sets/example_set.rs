//! One learned example set.

use serde::{Deserialize, Serialize};

use super::constants::FigureRanges;
use super::error::SetError;
use super::mesh::ExampleMesh;
use super::params::{Centres, RegionRule, SUPPORT_STEP_MULTIPLE, ValidLearnParams};
use super::problem::{Candidate, Problem};
use super::validated;
use crate::region::{Region, SupportRegion, Tolerance};

/// A learned example set: examples well interpolated from the examples on its convex hull
/// in parameter space, and the region of parameter space where it answers queries.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ExampleSet {
    members: Vec<usize>,
    hull_members: Vec<usize>,
    interior_error: f64,
    median_param: Vec<f64>,
    region: Region,
    /// The example behind each of the region's points, for a region grown over all examples
    /// ([`RegionRule::Validated`]); empty for the other modes, whose points are the members.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    region_examples: Vec<usize>,
    /// The examples a set with a region grown over all examples interpolates from: its hull
    /// members and the examples its region admitted. Empty for the other modes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    region_centres: Vec<usize>,
    /// Around a region grown over all examples, where the set's error bound is still below
    /// `ε` ([`margin`](Self::margin)); absent for the other modes, and in files written before
    /// margins existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    margin: Option<SupportRegion>,
}

/// What every set's region is built from: the settings, and what they need of the examples.
pub(crate) struct RegionBuilder<'a> {
    pub(crate) params: &'a ValidLearnParams,
    /// Median distance between consecutive examples.
    pub(crate) median_step: f64,
    /// The examples' triangulation, for [`RegionRule::Validated`] in 2-D and 3-D.
    pub(crate) mesh: Option<&'a ExampleMesh>,
    /// What the figure keeps across its examples, for validated regions.
    pub(crate) figure: Option<&'a FigureRanges>,
}

impl ExampleSet {
    pub(crate) fn from_candidate(
        problem: &Problem,
        candidate: Candidate,
        build: &RegionBuilder<'_>,
    ) -> Result<Self, SetError> {
        let mut members = candidate.members;
        members.sort_unstable();
        let network = candidate.network;
        let mut hull_members = network.hull_members;
        // The candidate's network is on its hull members in hull order: it is the network of
        // the sorted hull members only when that order is ascending already. A bordered one
        // is left for a new fit, so that a set's region grows from the network its centres
        // are fitted to, however learning reached them.
        let sorted_net =
            (hull_members.is_sorted() && network.bordered.is_none()).then_some(network.net);
        hull_members.sort_unstable();
        let points: Vec<&[f64]> = members.iter().map(|&i| problem.param(i)).collect();
        let support = |step_multiple: f64| -> Result<Region, SetError> {
            let max_edge = step_multiple * build.median_step;
            Ok(Region::Support(SupportRegion::try_new(&points, max_edge)?))
        };
        let (mut region_examples, mut region_centres, mut margin) = (Vec::new(), Vec::new(), None);
        let region = match build.params.params().validity {
            RegionRule::ConvexHull => {
                let hull_points: Vec<&[f64]> =
                    hull_members.iter().map(|&i| problem.param(i)).collect();
                Region::ConvexHull(crate::region::Hull::try_new(&hull_points)?)
            }
            RegionRule::Support { max_edge } => {
                Region::Support(SupportRegion::try_new(&points, max_edge)?)
            }
            RegionRule::SupportRelative { step_multiple } => support(step_multiple)?,
            mode @ (RegionRule::Validated | RegionRule::ValidatedCore) => match build.mesh {
                Some(mesh) => {
                    let params = build.params.params();
                    let grown = validated::grow(
                        validated::Ground {
                            problem,
                            mesh,
                            median_step: build.median_step,
                            figure: build.figure,
                        },
                        &params.rbf,
                        validated::Origin {
                            members: &members,
                            hull_members: &hull_members,
                            net: sorted_net,
                        },
                        params.epsilon,
                        mode == RegionRule::Validated,
                    )?;
                    let coords: Vec<&[f64]> =
                        grown.examples.iter().map(|&i| problem.param(i)).collect();
                    let tolerance = Tolerance::default();
                    let region = if grown.arity == 4 {
                        SupportRegion::try_from_tetrahedra(
                            &coords,
                            arrays(&grown.simplices),
                            tolerance,
                        )?
                    } else {
                        SupportRegion::try_from_triangles(
                            &coords,
                            arrays(&grown.simplices),
                            tolerance,
                        )?
                    };
                    if !grown.margin_simplices.is_empty() {
                        margin = Some(if grown.arity == 4 {
                            SupportRegion::try_from_tetrahedra(
                                &grown.margin_points,
                                arrays(&grown.margin_simplices),
                                tolerance,
                            )?
                        } else {
                            SupportRegion::try_from_triangles(
                                &grown.margin_points,
                                arrays(&grown.margin_simplices),
                                tolerance,
                            )?
                        });
                    }
                    region_examples = grown.examples;
                    region_centres = grown.centres;
                    Region::Support(region)
                }
                None => support(SUPPORT_STEP_MULTIPLE)?,
            },
        };
        Ok(Self {
            median_param: median(&points, problem.dim()),
            members,
            hull_members,
            interior_error: candidate.interior_error,
            region,
            region_examples,
            region_centres,
            margin,
        })
    }

    /// The examples behind the region's points, ascending, for a region grown over all
    /// examples ([`RegionRule::Validated`]): the members and every example the set's
    /// network was found to reproduce within `ε` there. Empty for the other modes, whose
    /// region points are the members.
    #[must_use]
    pub fn region_examples(&self) -> &[usize] {
        &self.region_examples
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

    /// The examples the set interpolates from under `centres`; for a region grown over all
    /// examples ([`RegionRule::Validated`]), always its members (one per parameter, at most 96
    /// inside its hull) and the examples its region admitted, one cross-validation at a time
    /// ([`region_examples`](Self::region_examples)).
    #[must_use]
    pub fn centres(&self, centres: Centres) -> &[usize] {
        if !self.region_centres.is_empty() {
            return &self.region_centres;
        }
        match centres {
            Centres::AllMembers => &self.members,
            Centres::HullMembers => &self.hull_members,
        }
    }

    /// The centres of a set with a validated region (its members and admitted examples,
    /// ascending); empty for the other modes.
    pub(crate) fn region_centres(&self) -> &[usize] {
        &self.region_centres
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

    /// The margin of a region grown over all examples ([`RegionRule::Validated`]): the parts
    /// of the simplices across the region's edge where the set's error, measured at the
    /// simplices' vertices (below `ε` at the examples it reproduces, above at those it does
    /// not) and interpolated linearly between them, stays below `ε`. The set answers queries
    /// there as in its region, but a query outside both is clamped to the region alone, never
    /// to the margin. `None` for the other modes.
    #[must_use]
    pub fn margin(&self) -> Option<&SupportRegion> {
        self.margin.as_ref()
    }

    /// Whether the set answers `x` unclamped: its region or its margin contains it. Unchecked,
    /// like [`Region::contains`]: `x` must have the set's dimension.
    #[must_use]
    pub fn covers(&self, x: &[f64]) -> bool {
        self.region.contains(x) || self.margin.as_ref().is_some_and(|m| m.contains(x))
    }

    /// Turns indices into the examples `kept` (learned on alone) into the full sequence's.
    pub(crate) fn renumber(&mut self, kept: &[usize]) {
        for list in [
            &mut self.members,
            &mut self.hull_members,
            &mut self.region_examples,
            &mut self.region_centres,
        ] {
            for i in list.iter_mut() {
                *i = kept[*i];
            }
        }
    }

    /// The examples the set answers around: [`region_examples`](Self::region_examples) where
    /// the region was grown over all examples, else the members. Ascending.
    pub(crate) fn covered(&self) -> &[usize] {
        if self.region_examples.is_empty() {
            &self.members
        } else {
            &self.region_examples
        }
    }
}

/// Flat simplices of `K` vertices as arrays.
fn arrays<const K: usize>(flat: &[usize]) -> Vec<[usize; K]> {
    flat.chunks_exact(K)
        .map(|t| std::array::from_fn(|k| t[k]))
        .collect()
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
