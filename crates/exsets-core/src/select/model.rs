//! [`SetModel`]: learned example sets ready to answer queries (paper §4).

use rayon::prelude::*;

use super::cells::Cells;
use super::check::{ROUNDING_OF_EPSILON, check_reproduces, check_sets, witnesses};
use super::error::SelectError;
use super::nearest::NearestExamples;
use crate::example::ExampleSeq;
use crate::rbf::Rbf;
use crate::rbf::query::QueryRbf;
use crate::region::Region;
use crate::sets::constants::FigureRanges;
use crate::sets::{
    ErrorBound, LearnedSets, Near, Neighbourhoods, appearance_diameter, nearest_distance,
};

/// One set at query time: its region, median parameter and shape network.
#[derive(Debug, Clone)]
pub(super) struct Entry {
    pub(super) region: Region,
    /// The region's margin, where the set answers too but no query is clamped to.
    pub(super) margin: Option<Region>,
    pub(super) median: Vec<f64>,
    pub(super) net: QueryRbf,
    pub(super) centres: Vec<usize>,
    /// How far the network may be off, by the distance to its nearest centre.
    pub(super) bound: ErrorBound,
    /// Each centre's nearest others, for the bound's lateral term.
    pub(super) neighbourhoods: Neighbourhoods,
}

impl Entry {
    /// The nearest centre to `x` and its distance: the cheap part of the bound at `x`.
    #[inline]
    pub(super) fn nearest_centre(&self, x: &[f64]) -> Option<(usize, f64)> {
        Neighbourhoods::nearest(self.net.fitted().centres(), x)
    }

    /// The bound at `x` ([`ErrorBound::at`]: by the distance to the nearest centre and to the
    /// hull of its neighbourhood).
    #[inline]
    pub(super) fn bound_at(&self, x: &[f64]) -> f64 {
        self.bound_from(x, self.nearest_centre(x))
    }

    /// [`Self::bound_at`], given `nearest`, which must be [`Self::nearest_centre`] of `x`: the
    /// nearest centre is not found again.
    #[inline]
    pub(super) fn bound_from(&self, x: &[f64], nearest: Option<(usize, f64)>) -> f64 {
        debug_assert_eq!(nearest, self.nearest_centre(x));
        let near = nearest.map(|n| {
            self.neighbourhoods
                .near_from(self.net.fitted().centres(), x, n)
        });
        let (distance, outside) = Near::distances(near);
        self.bound.at_distances(distance, outside)
    }

    /// Where the set covers `x`: its region, else its margin.
    #[inline]
    pub(super) fn cover(&self, x: &[f64]) -> Option<Cover> {
        if self.region.contains(x) {
            Some(Cover::Region)
        } else if self.margin.as_ref().is_some_and(|m| m.contains(x)) {
            Some(Cover::Margin)
        } else {
            None
        }
    }
}

/// Where a set covers a query.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Cover {
    /// Its region: among its examples.
    Region,
    /// Its margin only: past its examples, where its bound vouches for its network (a
    /// stateless query there may be answered by the nearest examples' network instead,
    /// [`crate::Synthesis::from_nearest`]).
    Margin,
}

/// Learned example sets that answer queries: each query is answered by one set only.
///
/// Selection (paper §4): among the sets whose valid region contains the query (or its margin,
/// [`crate::sets::ExampleSet::margin`]: where the set's error bound is still below `ε`), the one
/// whose median parameter ([`crate::sets::ExampleSet::median_param`]) is closest to it (the lower
/// index on a tie); if none contains it, the set of the nearest point of any set's region —
/// not of a margin — answers. Outside the regions the examples may vouch for an answer at the
/// query itself by what the figure keeps: with validated regions and a figure whose every part
/// has a size the examples keep (a planar arm's rigid links, a bone drawn in two views), a
/// stateless query in a margin or beyond, near an example, is answered first by the network on
/// the examples around the nearest one where the figure it draws keeps every distance the
/// examples keep ([`crate::Synthesis::from_nearest`]); beyond the margins, then by the set
/// itself, near one of its centres, where its figure there keeps them. Otherwise the query is
/// *clamped* to that nearest point. Every answer carries the set's bound at the parameter it
/// used. The set interpolates from its hull members or from all its members, as
/// [`crate::LearnParams::centres`] says.
#[derive(Debug, Clone)]
pub struct SetModel {
    pub(super) dim: usize,
    pub(super) points: usize,
    pub(super) entries: Vec<Entry>,
    /// Per set, the bounding box of its region's points grown by the region's tolerance,
    /// `[lo, hi]` per dimension, all sets in one array: the region lies inside it, so it
    /// rejects queries and bounds clamping distances without touching the region.
    pub(super) bboxes: Vec<[f64; 2]>,
    pub(super) adjacency: Vec<Vec<usize>>,
    /// The examples' spacing, [`SetModel::spacing`].
    pub(super) spacing: f64,
    /// The learning's `ε`: a clamped answer moves to where its set's bound is at most this
    /// ([`SetModel::vouch_clamp`]).
    pub(super) epsilon: f64,
    /// For planar and 3-D parameters, the sets that may answer a query, per cell of a grid.
    pub(super) cells: Option<Cells>,
    /// Where validated sets learned a figure whose every part has a size: what the figure
    /// keeps across the examples, and how far from its set's nearest centre a query outside
    /// every region may be answered where the set's figure there keeps it
    /// ([`SetModel::answer`]).
    pub(super) figure: Option<(FigureRanges, f64)>,
    /// Where the model checks its figure: every example, with each one's neighbourhood
    /// network, for the answers outside the regions from the examples around the one nearest
    /// a query ([`SetModel::answer`]).
    pub(super) nearest: Option<NearestExamples>,
}

impl SetModel {
    /// Fits the shape network of every set in `learned` on `examples` (the sequence the sets
    /// were learned from).
    ///
    /// # Errors
    /// [`SelectError::NoSets`] when `learned` has no set; [`SelectError::ExampleCount`] when
    /// `examples` is not the sequence the sets were learned from; [`SelectError::MemberIndex`],
    /// [`SelectError::SetDimension`], [`SelectError::AdjacentIndex`] or
    /// [`SelectError::SetInconsistent`] for sets that do not fit the examples or each other
    /// (deserialized sets are not checked against examples before: this is the one check of a
    /// loaded model, which the file formats use too); [`SelectError::Params`] for learning
    /// parameters out of range; [`SelectError::Rbf`] when a set's network cannot be fitted.
    pub fn new(examples: &ExampleSeq, learned: &LearnedSets) -> Result<Self, SelectError> {
        if learned.sets().is_empty() {
            return Err(SelectError::NoSets);
        }
        if learned.example_count() != examples.len() {
            return Err(SelectError::ExampleCount {
                expected: learned.example_count(),
                found: examples.len(),
            });
        }
        learned
            .params()
            .check_stored()
            .map_err(SelectError::Params)?;
        check_sets(examples, learned)?;
        let rbf = &learned.params().rbf;
        let epsilon = learned.params().epsilon;
        let ceiling = appearance_diameter(
            examples
                .examples()
                .iter()
                .map(|e| bytemuck::cast_slice::<_, f64>(e.shape.as_slice())),
        );
        let entries = learned
            .sets()
            .par_iter()
            .enumerate()
            .map(|(s, set)| {
                let centres = set.centres(learned.params().centres).to_vec();
                let ex = examples.examples();
                let params: Vec<&[f64]> = centres.iter().map(|&i| ex[i].param.as_slice()).collect();
                let values: Vec<Vec<f64>> = centres.iter().map(|&i| ex[i].shape_flat()).collect();
                // The region's own points: a region grown over all examples reaches beyond
                // the members.
                let margin = set.margin().cloned().map(Region::Support);
                let mut bbox = vec![[f64::INFINITY, f64::NEG_INFINITY]; examples.param_dim()];
                for r in std::iter::once(set.region()).chain(margin.as_ref()) {
                    let tol = r.tolerance();
                    for (b, [lo, hi]) in bbox.iter_mut().zip(r.bounds()) {
                        *b = [b[0].min(lo - tol), b[1].max(hi + tol)];
                    }
                }
                let (lo, hi): (Vec<f64>, Vec<f64>) = bbox.iter().map(|&[l, h]| (l, h)).unzip();
                let net = Rbf::fit(rbf, &params, &values)?;
                let net = QueryRbf::new(net, &lo, &hi, epsilon * ROUNDING_OF_EPSILON);
                let misfit = check_reproduces(&net, &params, &values, epsilon, s)?;
                let witnesses = witnesses(net.fitted(), examples, set.members(), &centres)?;
                let neighbourhoods =
                    Neighbourhoods::new(net.fitted().centres(), examples.param_dim());
                let bound = ErrorBound::estimate_with(
                    net.fitted(),
                    &values,
                    &centres,
                    &witnesses,
                    misfit + std::f64::consts::SQRT_2 * net.rounding_bound(),
                    ceiling,
                    &neighbourhoods,
                );
                let entry = Entry {
                    region: set.region().clone(),
                    margin,
                    median: set.median_param().to_vec(),
                    net,
                    centres,
                    bound,
                    neighbourhoods,
                };
                Ok((entry, bbox))
            })
            .collect::<Result<Vec<_>, SelectError>>()?;
        let (entries, bboxes): (Vec<Entry>, Vec<Vec<[f64; 2]>>) = entries.into_iter().unzip();
        let mut model = Self {
            dim: examples.param_dim(),
            points: examples.shape_len(),
            entries,
            bboxes: bboxes.concat(),
            adjacency: (0..learned.sets().len())
                .map(|i| learned.adjacent(i).to_vec())
                .collect(),
            spacing: spacing(examples),
            epsilon,
            cells: None,
            figure: None,
            nearest: None,
        };
        if learned.params().validity.is_validated() {
            let figure = FigureRanges::over(
                examples.parts(),
                examples.len(),
                |i| bytemuck::cast_slice(examples.examples()[i].shape.as_slice()),
                ANSWER_SLACK_OF_EPSILON * epsilon,
            );
            if figure.sizes_every_part() && model.spacing.is_finite() {
                model.figure = Some((figure, FIGURE_REACH_STEPS * model.spacing));
                model.nearest = NearestExamples::new(examples, rbf);
            }
        }
        model.cells = Cells::new(&model, model.dim, &model.bboxes);
        Ok(model)
    }

    /// Number of sets.
    #[must_use]
    pub fn set_count(&self) -> usize {
        self.entries.len()
    }

    /// The valid region of set `i`.
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    pub fn region(&self, i: usize) -> &Region {
        &self.entries[i].region
    }

    /// The margin of set `i`'s region ([`crate::sets::ExampleSet::margin`]), if it has one.
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    pub fn margin(&self, i: usize) -> Option<&Region> {
        self.entries[i].margin.as_ref()
    }

    /// Whether set `i` answers `x` unclamped: its region or its margin contains `x`.
    /// Unchecked, like [`Region::contains`]: `x` must have the model's parameter dimension.
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    #[inline]
    pub fn covers(&self, i: usize, x: &[f64]) -> bool {
        self.entries[i].cover(x).is_some()
    }

    /// Where set `i` covers `x`, as [`Self::covers`].
    pub(crate) fn cover(&self, i: usize, x: &[f64]) -> Option<Cover> {
        self.entries[i].cover(x)
    }

    /// The examples set `i` interpolates from (indices into the learned sequence).
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    pub fn centres(&self, i: usize) -> &[usize] {
        &self.entries[i].centres
    }

    /// How far set `i`'s answers may be off ([`ErrorBound`]).
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    pub fn bound(&self, i: usize) -> &ErrorBound {
        &self.entries[i].bound
    }

    /// Set `i`'s [`ErrorBound`] at `x`: how far its network's contour at `x` may be off the
    /// figure there, in the contour's units (RMS over points). Unchecked, like
    /// [`SetModel::covers`].
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    #[inline]
    pub fn bound_at(&self, i: usize, x: &[f64]) -> f64 {
        self.entries[i].bound_at(x)
    }

    /// The leave-out part of set `i`'s bound at `x` ([`ErrorBound::at_distance`] at the
    /// distance to its nearest centre, without the lateral term): what its regions are
    /// vouched by and its clamped answers move by (to where it is at most `ε`); at most
    /// [`Self::bound_at`].
    ///
    /// # Panics
    /// If `i` is not a set index.
    #[must_use]
    pub fn leave_out_bound_at(&self, i: usize, x: &[f64]) -> f64 {
        let entry = &self.entries[i];
        entry
            .bound
            .at_distance(nearest_distance(entry.net.fitted().centres(), x))
    }

    /// The sets adjacent to set `i` (empty for an index out of range).
    #[must_use]
    pub fn adjacent(&self, i: usize) -> &[usize] {
        self.adjacency.get(i).map_or(&[], Vec::as_slice)
    }

    /// Squared distance from `x` to set `i`'s bounding box (0 inside).
    pub(super) fn bbox_distance_sq(&self, i: usize, x: &[f64]) -> f64 {
        let gap2 = |[lo, hi]: [f64; 2], v: f64| {
            let d = (lo - v).max(v - hi).max(0.0);
            d * d
        };
        let bbox = &self.bboxes[i * self.dim..(i + 1) * self.dim];
        if let (&[bx, by], &[x0, x1]) = (bbox, x) {
            // The common 2-D case, unrolled.
            return gap2(bx, x0) + gap2(by, x1);
        }
        bbox.iter().zip(x).map(|(&b, &v)| gap2(b, v)).sum()
    }

    /// How far set `i`'s outputs may lie from its network's as fitted (0 when the fitted
    /// coefficients answer; [`QueryRbf`]).
    #[cfg(test)]
    pub(crate) fn rounding_bound(&self, i: usize) -> f64 {
        self.entries[i].net.rounding_bound()
    }

    /// The cells of a planar or 3-D model.
    #[cfg(test)]
    pub(super) fn cells(&self) -> Option<&Cells> {
        self.cells.as_ref()
    }

    /// The examples' spacing in parameter space: the median distance between the parameters of
    /// consecutive examples, pauses left out as [`ExampleSeq::median_step`] leaves them — a
    /// trajectory's typical step. Infinite when every example has the same parameter.
    /// [`crate::Session`] bounds its lag behind the query in this unit.
    #[must_use]
    pub fn spacing(&self) -> f64 {
        self.spacing
    }
}

/// How far, in [`SetModel::spacing`]s from its set's region and nearest centre, a query
/// outside every region is answered where it is when the figure the set draws there keeps what
/// every example keeps, within [`ANSWER_SLACK_OF_EPSILON`] (a figure whose every part has a
/// size: [`SetModel::answer`]). No farther than a validated region's simplices reach from
/// their centres for such a figure (`VOUCHED_STEPS_SIZED` in `sets/validated.rs`): an answer
/// beyond the regions lies no farther from the examples than an answer inside one may.
///
/// Chosen with [`ANSWER_SLACK_OF_EPSILON`] on the tuning scenes (`docs/measurements.md`): of
/// 0.5, 1, 1.5, 2, 3, 4 and 5 steps and slacks of 1 and 2 `ε`, the pair within that limit
/// that answers the most of them while each stays at most 0.5 % invalid, inside the examples'
/// hull and over all queries.
pub(crate) const FIGURE_REACH_STEPS: f64 = 4.0;

/// How far, in multiples of `ε`, a distance of an answer beyond the regions may lie outside
/// the examples' range ([`FIGURE_REACH_STEPS`]). Tighter than a region's check
/// ([`crate::sets::constants::CONSTANT_SLACK_OF_EPSILON`]): an answer refused here is
/// clamped, not lost.
pub(crate) const ANSWER_SLACK_OF_EPSILON: f64 = 1.0;

/// [`SetModel::spacing`] of `examples`.
fn spacing(examples: &ExampleSeq) -> f64 {
    crate::example::moving_median(examples.examples().iter().map(|e| e.param.as_slice()))
        .unwrap_or(f64::INFINITY)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sets::{LearnParams, RegionRule, Seeds, learn_trajectory};
    use crate::testutil::two_blocks;

    pub(crate) fn block_model() -> (ExampleSeq, SetModel) {
        let examples = two_blocks();
        // Support regions: the two blocks interleave in x₀ ∈ [4.25, 6], where a region grown
        // over all examples (the default) is cut up by the other block's examples.
        let params = LearnParams::new(0.5)
            .with_seeds(Seeds::Count(2))
            .with_validity(RegionRule::SupportRelative { step_multiple: 4.0 });
        let learned = learn_trajectory(&examples, params).unwrap();
        let model = SetModel::new(&examples, &learned).unwrap();
        (examples, model)
    }

    pub(crate) fn block_of(examples: &ExampleSeq, model: &SetModel, set: usize) -> usize {
        usize::from(model.centres(set)[0] >= examples.len() / 2)
    }

    #[test]
    fn contours_at_the_largest_coordinates_answer_with_finite_bounds() {
        use crate::{Example, Synthesizer};
        // A triangle sliding with a planar parameter, drawn about as far out as examples may
        // lie (`ExampleSeq::MAX_SHAPE_MAGNITUDE`).
        let big = 0.98 * ExampleSeq::MAX_SHAPE_MAGNITUDE;
        let examples: Vec<Example> = (0..60)
            .map(|i| {
                let (x, y) = (f64::from(i % 20) * 0.3, f64::from(i / 20));
                let c = glam::DVec2::new(big * (1.0 + 1e-3 * x), big * (1.0 + 1e-3 * y));
                let d = big * 1e-2;
                let shape = vec![
                    c,
                    c + glam::DVec2::new(d, 0.0),
                    c + glam::DVec2::new(0.0, d),
                ];
                Example::new(vec![x, y], shape)
            })
            .collect();
        let examples = ExampleSeq::new(examples).unwrap();
        let learned = learn_trajectory(&examples, LearnParams::new(big * 1e-6)).unwrap();
        let model = SetModel::new(&examples, &learned).unwrap();
        for set in 0..model.set_count() {
            assert!(model.bound(set).ceiling().is_finite(), "set {set}");
        }
        for i in 0..40 {
            let q = [f64::from(i) * 0.25 - 2.0, f64::from(i % 7) * 0.5 - 1.0];
            let s = model.synthesize(&q).unwrap();
            assert!(s.shape.iter().all(|p| p.is_finite()), "{q:?}");
            assert!(s.bound.is_some_and(f64::is_finite), "{q:?}: {:?}", s.bound);
        }
    }

    #[test]
    fn two_blocks_learn_two_sets() {
        let (examples, model) = block_model();
        assert_eq!(model.set_count(), 2);
        assert_eq!(block_of(&examples, &model, 0), 0);
        assert_eq!(block_of(&examples, &model, 1), 1);
        assert!(model.adjacent(0).is_empty());
    }

    #[test]
    fn sets_answer_from_rounded_coefficients_within_a_thousandth_of_epsilon() {
        let (_, model) = block_model();
        for i in 0..model.set_count() {
            let bound = model.rounding_bound(i);
            // 0 would mean the set answers from its coefficients as fitted.
            assert!(
                bound > 0.0 && bound <= 0.5 * ROUNDING_OF_EPSILON,
                "set {i}: {bound}"
            );
        }
    }
}
