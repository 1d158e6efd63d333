//! Parameters of example-set learning, checked once.

use serde::{Deserialize, Serialize};

use super::error::SetError;
use crate::rbf::{Kernel, RbfParams, Tail};

/// The rule that draws each learned set's region: where the set may answer queries. (Whether
/// a synthesized figure is physically possible is the scene's business, not this rule's.)
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum RegionRule {
    /// The paper's rule: the convex hull of the members' parameters.
    ConvexHull,
    /// The part of the hull the members support: the union of the members' Delaunay
    /// triangles whose edges are all at most `max_edge` long (parameter units), plus short
    /// edges and the members themselves. Follows a trajectory that bends around empty space
    /// instead of spanning it. In dimensions other than 2 see [`crate::region::SupportRegion`].
    Support {
        /// Longest Delaunay edge kept, in parameter units.
        max_edge: f64,
    },
    /// [`RegionRule::Support`] with `max_edge` set from the examples: `step_multiple` times
    /// the median distance between consecutive examples of the sequence (the default before
    /// [`RegionRule::Validated`], with `step_multiple = 4`).
    SupportRelative {
        /// Multiple of the median trajectory step.
        step_multiple: f64,
    },
    /// Where the examples confirm the set's interpolation: the triangles of the Delaunay
    /// triangulation of *all* examples — of every set and every pass of the trajectory —
    /// whose three vertices the set's network reproduces within `epsilon`, grown across
    /// shared edges from the triangles around the set's members, plus the members. This is the
    /// paper's `E < ε` test taken over every example the region covers, not only the set's
    /// own: the region reaches across the space between passes where the examples there show
    /// interpolation holds, and stops at the first example it fails on, so a triangle that
    /// straddles an appearance discontinuity is never kept.
    ///
    /// The set then interpolates from its members (not only those on its hull: each passed the
    /// interior test, and as a centre it comes back exactly at its own parameter) and the
    /// examples its region admitted.
    /// Around the region lies its margin ([`crate::sets::ExampleSet::margin`]): the parts of the
    /// triangles across the region's edge where the set's error, measured at their vertices
    /// and interpolated linearly between them, stays below `epsilon`. The set answers queries in its margin as in its region; clamping goes to the
    /// region alone. The default ([`RegionRule::DEFAULT`]).
    ///
    /// In 2-D the mesh is spade's Delaunay triangulation; in 3-D it is the Delaunay
    /// tetrahedralization of the examples (exact predicates) and the region is a union of
    /// tetrahedra, checked the same way (all four vertices admitted, the network agreeing
    /// with the vertices' blend at the centroid). In 1-D and above 3-D the region is a support
    /// region with edges up to 4 median trajectory steps
    /// (`SupportRelative { step_multiple: 4.0 }`), which above 3-D is the members' convex
    /// hull: there, as in the paper, a set is trusted on the hull of its members.
    Validated,
    /// [`RegionRule::Validated`] without the margin: the set answers only on the simplices
    /// whose vertices it reproduces (the default before margins, kept as a reference).
    ValidatedCore,
}

/// The `step_multiple` of [`RegionRule::Validated`]'s region in 1-D and above 3-D, a support region
/// (`SupportRelative`).
pub(crate) const SUPPORT_STEP_MULTIPLE: f64 = 4.0;

impl RegionRule {
    /// The default: regions validated on all examples ([`RegionRule::Validated`]).
    pub const DEFAULT: Self = Self::Validated;

    /// Whether regions are grown over all examples: [`RegionRule::Validated`] or
    /// [`RegionRule::ValidatedCore`].
    #[must_use]
    pub fn is_validated(self) -> bool {
        matches!(self, Self::Validated | Self::ValidatedCore)
    }
}

/// Which members of a set its network interpolates from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Centres {
    /// The members on the convex hull in parameter space, `H_x(s)` (the paper's choice, and
    /// the centres the learning criterion itself uses). The one value validated regions take:
    /// see [`LearnParams::centres`].
    HullMembers,
    /// Every member of the set.
    AllMembers,
}

/// Where the growing starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Seeds {
    /// `K` seeds spread evenly along the examples (the paper's `K`).
    Count(usize),
    /// A seed every `n` examples, starting at `n / 2`.
    Every(usize),
}

/// Settings of example-set learning. Build one, adjust it, then [`LearnParams::check`] it.
///
/// Defaults: `epsilon` must be chosen by the caller (it is in appearance units: the RMS
/// distance between corresponding contour points, in pixels); a seed every 8 examples; a linear
/// kernel `f(r) = r` with an affine tail (the tail is what lets sets grow beyond a handful of
/// members); regions validated on all examples ([`RegionRule::DEFAULT`] =
/// [`RegionRule::Validated`], with margins), which reach between the passes of a trajectory
/// where the examples there confirm the set and stop where they do not, unlike the paper's
/// convex hulls (`RegionRule::ConvexHull`, the paper-faithful reference), which span space
/// the trajectory never visited; interpolation from hull members (and, for validated regions,
/// the examples they admitted); seed intervals of at most 64 examples. How the modes compare
/// on the benchmark's scenes is in `assets/bench/report.md`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnParams {
    /// Largest accepted error, in appearance units (RMS contour-point distance, pixels).
    pub epsilon: f64,
    /// Seeds of the growing.
    pub seeds: Seeds,
    /// The RBF network of every set.
    pub rbf: RbfParams,
    /// The rule for each set's region (serialized as `validity`, the paper's "region of
    /// validity").
    pub validity: RegionRule,
    /// Which members a set interpolates from at query time, for convex-hull and support regions.
    /// A validated set interpolates from all its members and the examples its region admitted,
    /// so with a validated rule this must stay [`Centres::HullMembers`] (the default): learning
    /// refuses [`Centres::AllMembers`] there rather than ignore it.
    pub centres: Centres,
    /// Longest trajectory interval tried when looking for a seed's first set.
    pub max_seed_len: usize,
}

impl LearnParams {
    /// The most parameter components learning takes: above it the hull tests of every
    /// candidate set, and the examples a set needs, grow steeply with the dimension (learning
    /// is meant for the few parameters of a pose: an end effector's position, a few joint
    /// angles).
    pub const MAX_PARAM_DIM: usize = 8;

    /// The defaults with the given `epsilon`.
    #[must_use]
    pub fn new(epsilon: f64) -> Self {
        Self {
            epsilon,
            seeds: Seeds::Every(8),
            rbf: RbfParams::new(Kernel::Linear).with_tail(Tail::Affine),
            validity: RegionRule::DEFAULT,
            centres: Centres::HullMembers,
            max_seed_len: 64,
        }
    }

    /// Sets the seeds.
    #[must_use]
    pub fn with_seeds(mut self, seeds: Seeds) -> Self {
        self.seeds = seeds;
        self
    }

    /// Sets the RBF network.
    #[must_use]
    pub fn with_rbf(mut self, rbf: RbfParams) -> Self {
        self.rbf = rbf;
        self
    }

    /// Sets the region rule.
    #[must_use]
    pub fn with_validity(mut self, validity: RegionRule) -> Self {
        self.validity = validity;
        self
    }

    /// Sets the interpolation centres.
    #[must_use]
    pub fn with_centres(mut self, centres: Centres) -> Self {
        self.centres = centres;
        self
    }

    /// Checks every setting, as learning does.
    ///
    /// # Errors
    /// A [`SetError`] naming the setting at fault.
    pub fn check(&self) -> Result<(), SetError> {
        self.clone().validate().map(drop)
    }

    /// [`Self::check`], keeping the proof: what the learners take.
    pub(crate) fn validate(self) -> Result<ValidLearnParams, SetError> {
        if self.validity.is_validated() && self.centres != Centres::HullMembers {
            return Err(SetError::CentresWithValidated {
                rule: self.validity,
            });
        }
        self.check_stored()?;
        Ok(ValidLearnParams { params: self })
    }

    /// The checks a stored model's settings pass: every one of [`Self::check`]'s but the
    /// centres rule. A model learned before learning refused [`Centres::AllMembers`] with a
    /// validated rule was learned exactly as with [`Centres::HullMembers`], so it still loads.
    pub(crate) fn check_stored(&self) -> Result<(), SetError> {
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return Err(SetError::Epsilon(self.epsilon));
        }
        match self.seeds {
            Seeds::Count(0) => return Err(SetError::Seeds { what: "count" }),
            Seeds::Every(0) => return Err(SetError::Seeds { what: "spacing" }),
            _ => {}
        }
        match self.validity {
            RegionRule::Support { max_edge: v }
            | RegionRule::SupportRelative { step_multiple: v }
                if !(v.is_finite() && v > 0.0) =>
            {
                return Err(SetError::MaxEdge(v));
            }
            _ => {}
        }
        self.rbf.check()?;
        Ok(())
    }
}

/// [`LearnParams`] that passed [`LearnParams::validate`].
#[derive(Debug, Clone)]
pub(crate) struct ValidLearnParams {
    params: LearnParams,
}

impl ValidLearnParams {
    /// The settings.
    #[must_use]
    pub(crate) fn params(&self) -> &LearnParams {
        &self.params
    }

    /// Seed indices for `n` examples, ascending and distinct.
    pub(crate) fn seed_indices(&self, n: usize) -> Vec<usize> {
        let mut seeds: Vec<usize> = match self.params.seeds {
            Seeds::Count(k) => {
                let k = k.min(n);
                (0..k).map(|i| ((2 * i + 1) * n) / (2 * k)).collect()
            }
            Seeds::Every(step) => (step / 2..n).step_by(step).collect(),
        };
        seeds.dedup();
        seeds
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validated_regions_refuse_all_members_but_stored_models_keep_loading() {
        let all = LearnParams::new(1.0).with_centres(Centres::AllMembers);
        for rule in [RegionRule::Validated, RegionRule::ValidatedCore] {
            let p = all.clone().with_validity(rule);
            assert_eq!(
                p.check().unwrap_err(),
                SetError::CentresWithValidated { rule }
            );
            assert_eq!(p.check_stored(), Ok(()));
        }
        for rule in [
            RegionRule::ConvexHull,
            RegionRule::Support { max_edge: 3.0 },
        ] {
            assert_eq!(all.clone().with_validity(rule).check(), Ok(()));
        }
        assert_eq!(LearnParams::new(1.0).check(), Ok(()));
    }

    #[test]
    fn rejects_bad_settings() {
        assert_eq!(
            LearnParams::new(0.0).check().unwrap_err(),
            SetError::Epsilon(0.0)
        );
        assert!(matches!(
            LearnParams::new(f64::NAN).check(),
            Err(SetError::Epsilon(_))
        ));
        assert_eq!(
            LearnParams::new(1.0)
                .with_seeds(Seeds::Count(0))
                .check()
                .unwrap_err(),
            SetError::Seeds { what: "count" }
        );
        assert_eq!(
            LearnParams::new(1.0)
                .with_validity(RegionRule::Support { max_edge: -1.0 })
                .check()
                .unwrap_err(),
            SetError::MaxEdge(-1.0)
        );
    }

    #[test]
    fn seeds_are_spread() {
        let p = LearnParams::new(1.0)
            .with_seeds(Seeds::Count(4))
            .validate()
            .unwrap();
        assert_eq!(p.seed_indices(100), vec![12, 37, 62, 87]);
        assert_eq!(p.seed_indices(2), vec![0, 1]);
        let p = LearnParams::new(1.0)
            .with_seeds(Seeds::Every(10))
            .validate()
            .unwrap();
        assert_eq!(p.seed_indices(35), vec![5, 15, 25]);
    }
}
