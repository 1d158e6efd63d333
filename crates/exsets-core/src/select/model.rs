//! [`SetModel`]: learned example sets ready to answer queries (paper §4).

use rayon::prelude::*;

use super::cells::{Candidate, Cells};
use super::error::{SelectError, check_query};
use super::synthesis::{Synthesis, Synthesizer};
use crate::example::ExampleSeq;
use crate::rbf::Rbf;
use crate::rbf::query::QueryRbf;
use crate::region::{Region, SupportRegion, Tolerance, bbox_of, box_scale};
use crate::sets::{
    ErrorBound, LearnedSets, Near, Neighbourhoods, appearance_diameter, nearest_distance,
};

/// One set at query time: its region, median parameter and shape network.
#[derive(Debug, Clone)]
struct Entry {
    region: Region,
    /// The region's margin, where the set answers too but no query is clamped to.
    margin: Option<Region>,
    median: Vec<f64>,
    net: QueryRbf,
    centres: Vec<usize>,
    /// How far the network may be off, by the distance to its nearest centre.
    bound: ErrorBound,
    /// Each centre's nearest others, for the bound's lateral term.
    neighbourhoods: Neighbourhoods,
}

impl Entry {
    /// Distance from `x` to the nearest centre, and to the hull of its neighbourhood: what
    /// the bound is of ([`ErrorBound::at`]).
    #[inline]
    fn near(&self, x: &[f64]) -> Option<Near> {
        self.neighbourhoods.near(self.net.fitted().centres(), x)
    }

    /// `(distance, outside)` of [`Self::near`].
    #[inline]
    fn nearest_and_outside(&self, x: &[f64]) -> (f64, f64) {
        Near::distances(self.near(x))
    }

    #[inline]
    fn covers(&self, x: &[f64]) -> bool {
        self.region.contains(x) || self.margin.as_ref().is_some_and(|m| m.contains(x))
    }
}

/// Learned example sets that answer queries: each query is answered by one set only.
///
/// Selection (paper §4): among the sets whose valid region contains the query (or its margin,
/// [`crate::sets::ExampleSet::margin`]: where the set's error bound is still below `ε`), the one
/// whose median parameter ([`crate::sets::ExampleSet::median_param`]) is closest to it (the lower
/// index on a tie); if none contains it, the query is *clamped* to the nearest point of any
/// set's region — not of a margin — and that set answers: never extrapolation beyond the
/// bound. The set interpolates from its hull members or from all its members, as
/// [`crate::LearnParams::centres`] says.
#[derive(Debug, Clone)]
pub struct SetModel {
    dim: usize,
    points: usize,
    entries: Vec<Entry>,
    /// Per set, the bounding box of its region's points grown by the region's tolerance,
    /// `[lo, hi]` per dimension, all sets in one array: the region lies inside it, so it
    /// rejects queries and bounds clamping distances without touching the region.
    bboxes: Vec<[f64; 2]>,
    adjacency: Vec<Vec<usize>>,
    /// The examples' spacing, [`SetModel::spacing`].
    spacing: f64,
    /// The learning's `ε`: a clamped answer moves to where its set's bound is at most this
    /// ([`SetModel::vouch_clamp`]).
    epsilon: f64,
    /// For planar and 3-D parameters, the sets that may answer a query, per cell of a grid.
    cells: Option<Cells>,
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
            .clone()
            .check()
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
        };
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
        self.entries[i].covers(x)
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
        let entry = &self.entries[i];
        let (nearest, outside) = entry.nearest_and_outside(x);
        entry.bound.at_distances(nearest, outside)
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

    /// [`SetModel::choose`] among every set: among the sets of `x`'s cell, where the model
    /// has cells ([`Cells`]), which give the same answer.
    #[inline]
    pub(crate) fn choose_any(&self, x: &[f64], param_used: &mut [f64]) -> (usize, f64) {
        match self.cells.as_ref().and_then(|c| c.get(x)) {
            Some(candidates) => self.choose(x, candidates.iter().copied(), param_used),
            None => self.choose(x, (0..self.entries.len()).map(Candidate::any), param_used),
        }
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

    /// Picks the set for `x` among `candidates` by the paper's rule and writes the parameter
    /// to use into `param_used`. Returns the set and the clamping distance (0 when a region
    /// contains `x`). `candidates` must not be empty; what they say of `x` ([`Candidate`]) must
    /// hold, and only spares work.
    pub(crate) fn choose(
        &self,
        x: &[f64],
        candidates: impl Iterator<Item = Candidate> + Clone,
        param_used: &mut [f64],
    ) -> (usize, f64) {
        // One pass: the containing regions (only where the box contains `x`, and the
        // candidate may contain it) compete by median; meanwhile the candidate with the
        // lowest bound on its region's distance (lowest index on a tie) is noted to start the
        // clamping search.
        //
        // The regions whose box holds `x` are tested in order of their median's distance (then
        // of the candidates' order), so the first that contains `x` wins and the rest are not
        // tested; up to `ORDERED` of them are ordered on the stack, beyond that all are tested
        // in the candidates' order. Both give the same set.
        const ORDERED: usize = 32;
        // (distance², position among the candidates, set)
        let mut boxed = [(0.0_f64, 0_usize, 0_usize); ORDERED];
        let mut count = 0;
        let mut nearest: Option<(usize, f64)> = None;
        // The square of a lower bound on the distance from `x` to candidate `c`'s region.
        let lower2 = |c: &Candidate, box2: f64| box2.max(c.lower * c.lower);
        for c in candidates.clone() {
            let i = c.set;
            let b = self.bbox_distance_sq(i, x);
            let l = lower2(&c, b);
            if nearest.is_none_or(|(n, nl)| l < nl || (l == nl && i < n)) {
                nearest = Some((i, l));
            }
            if b == 0.0 && c.may_contain {
                if count < ORDERED {
                    boxed[count] = (squared_distance(&self.entries[i].median, x), count, i);
                }
                count += 1;
            }
        }
        let winner = if count <= ORDERED {
            let boxed = &mut boxed[..count];
            // Equal distances keep the candidates' order, as the full scan does.
            boxed.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            boxed
                .iter()
                .find(|&&(_, _, i)| self.entries[i].covers(x))
                .map(|&(_, _, i)| i)
        } else {
            let mut best: Option<(usize, f64)> = None;
            for c in candidates.clone() {
                let i = c.set;
                if c.may_contain && self.bbox_distance_sq(i, x) == 0.0 && self.entries[i].covers(x)
                {
                    let d = squared_distance(&self.entries[i].median, x);
                    if best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((i, d));
                    }
                }
            }
            best.map(|(i, _)| i)
        };
        if let Some(i) = winner {
            param_used.copy_from_slice(x);
            return (i, 0.0);
        }
        // Clamp: the nearest region. The lower bounds (boxes, and the candidates' own) prune:
        // the candidate with the lowest goes first so that most others are pruned without a
        // region query, and the regions queried after it give up once they are provably
        // farther than the best.
        let Some((first, _)) = nearest else {
            return (usize::MAX, f64::INFINITY);
        };
        // The output is the scratch; the winner's point is kept aside (up to 8 dimensions,
        // else recomputed) so the winner never costs a second region query.
        let dim = x.len();
        let mut kept = [0.0; 8];
        // No region contains `x`, so each is searched for its nearest point outside only.
        let mut best = (
            first,
            self.entries[first]
                .region
                .nearest_point_outside(x, param_used, f64::INFINITY),
        );
        if dim <= kept.len() {
            kept[..dim].copy_from_slice(param_used);
        }
        for c in candidates {
            let i = c.set;
            // A region as far as the best may still be a tie, which the lower index wins.
            if i == first || lower2(&c, self.bbox_distance_sq(i, x)) > best.1 * best.1 {
                continue;
            }
            let d = self.entries[i]
                .region
                .nearest_point_outside(x, param_used, best.1);
            if d < best.1 || (d == best.1 && i < best.0) {
                best = (i, d);
                if dim <= kept.len() {
                    kept[..dim].copy_from_slice(param_used);
                }
            }
        }
        let (set, distance) = best;
        if dim <= kept.len() {
            param_used.copy_from_slice(&kept[..dim]);
        } else {
            self.entries[set]
                .region
                .nearest_point_outside(x, param_used, f64::INFINITY);
        }
        (set, distance)
    }

    /// The examples' spacing in parameter space: the median distance between the parameters of
    /// consecutive examples, pauses (steps of zero) left out — a trajectory's typical step.
    /// Infinite when every example has the same parameter. [`crate::Session`] bounds its lag
    /// behind the query in this unit.
    #[must_use]
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Moves a clamped answer's parameter `param_used`, a point of set `set`'s region that
    /// answers query `x`, to one the set vouches for within `ε`: where the leave-out part of
    /// the set's bound at `param_used` exceeds `ε`, the point moves along the line to the
    /// set's nearest centre to the distance from it at which that part is `ε` (every point
    /// that near a centre is within it), or to the centre itself when it never is, as long as
    /// the point stays in the set's region (else it stays where it was). Returns the clamping
    /// distance (`distance`, the one so far, where the point stays) and the set's whole bound
    /// at the point, its lateral part included ([`ErrorBound::at`]).
    ///
    /// The nearest point of a region can lie far from every centre, where the bound, and the
    /// network's error, grow: a clamped answer is one the query did not get, and should at
    /// least be one the examples confirm.
    pub(crate) fn vouch_clamp(
        &self,
        set: usize,
        x: &[f64],
        param_used: &mut [f64],
        distance: f64,
    ) -> (f64, Option<f64>) {
        let entry = &self.entries[set];
        let bound = &entry.bound;
        let centres = entry.net.fitted().centres();
        let dim = x.len();
        let eps = self.epsilon;
        // Most clamp targets are vouched for already.
        let near = entry.near(param_used);
        let (nearest, outside) = Near::distances(near);
        let here = bound.at_distances(nearest, outside);
        if bound.at_distance(nearest) <= eps {
            return (distance, Some(here));
        }
        let Some(near) = near else {
            return (distance, Some(here));
        };
        let (c, d) = (
            &centres[near.centre * dim..(near.centre + 1) * dim],
            near.distance,
        );
        // Every point nearer a centre than this is within ε, whatever centre is nearest.
        let reach = bound.reach(eps);
        let mut moved = [0.0; 8];
        if dim > moved.len() {
            return (distance, Some(here));
        }
        let moved = &mut moved[..dim];
        let point = |t: f64, moved: &mut [f64]| {
            for ((m, &p), &c) in moved.iter_mut().zip(param_used.iter()).zip(c) {
                *m = c + t * (p - c);
            }
        };
        for t in [(reach / d).clamp(0.0, 1.0), 0.0] {
            point(t, moved);
            if entry.region.contains(moved) {
                param_used.copy_from_slice(moved);
                let (nearest, outside) = entry.nearest_and_outside(param_used);
                return (
                    squared_distance(x, param_used).sqrt(),
                    Some(bound.at_distances(nearest, outside)),
                );
            }
        }
        (distance, Some(here))
    }

    /// Answers query `x` from set `set`, chosen with the clamping `distance` to
    /// `out.param_used` (0 where the set covers `x`): a clamped answer first moves to where
    /// the set vouches for it ([`Self::vouch_clamp`]), then the set's network answers there.
    #[inline]
    pub(crate) fn answer(
        &self,
        set: usize,
        x: &[f64],
        distance: f64,
        out: &mut Synthesis,
    ) -> Result<(), SelectError> {
        let (distance, bound) = if distance > 0.0 {
            self.vouch_clamp(set, x, &mut out.param_used, distance)
        } else {
            (0.0, None)
        };
        out.set = Some(set);
        out.clamped = distance > 0.0;
        out.clamp_distance = distance;
        self.eval_set_bounded(set, out, bound)
    }

    /// Set `set`'s network at `out.param_used`, with its bound there.
    pub(crate) fn eval_set(&self, set: usize, out: &mut Synthesis) -> Result<(), SelectError> {
        self.eval_set_bounded(set, out, None)
    }

    /// [`Self::eval_set`], given the bound at `out.param_used` where the caller knows it.
    #[inline]
    fn eval_set_bounded(
        &self,
        set: usize,
        out: &mut Synthesis,
        bound: Option<f64>,
    ) -> Result<(), SelectError> {
        let entry = &self.entries[set];
        let param = std::mem::take(&mut out.param_used);
        let result = entry.net.eval_into(&param, out.shape_flat_mut());
        out.bound = Some(bound.unwrap_or_else(|| self.bound_at(set, &param)));
        out.param_used = param;
        result.map_err(SelectError::from)
    }

    /// Synthesizes a batch of queries in parallel (results in query order, identical to
    /// one-by-one calls).
    ///
    /// # Errors
    /// The first query (in order) that is of the wrong dimension or not finite.
    pub fn synthesize_batch<P: AsRef<[f64]> + Sync>(
        &self,
        queries: &[P],
    ) -> Result<Vec<Synthesis>, SelectError> {
        queries
            .par_iter()
            .map(|q| self.synthesize(q.as_ref()))
            .collect()
    }
}

/// A set's network answers from single-precision coefficients where rounding them moves no
/// output in the set's box by more than this fraction of the learning's error bound `ε`
/// ([`QueryRbf`]).
const ROUNDING_OF_EPSILON: f64 = 1e-3;

/// Checks that set `s`'s network answers within `epsilon` at its own centres (`params`, whose
/// appearances are `values`; at most [`REPRODUCED_CENTRES`] of them, spread over the list),
/// as the method promises of a set: one that misses a centre by more was fitted with other
/// learning parameters than its sets were learned with (a file's `smoothing` of 1e300 with no
/// tail turns every contour into a point). Returns the largest miss.
fn check_reproduces(
    net: &QueryRbf,
    params: &[&[f64]],
    values: &[Vec<f64>],
    epsilon: f64,
    s: usize,
) -> Result<f64, SelectError> {
    let mut worst = 0.0_f64;
    let mut out = vec![0.0; values.first().map_or(0, Vec::len)];
    let step = params.len().div_ceil(REPRODUCED_CENTRES).max(1);
    for (x, want) in params.iter().zip(values).step_by(step) {
        net.eval_into(x, &mut out)?;
        let rms = rms_over_points(&out, want);
        // NaN fails too.
        if rms.is_nan() || rms > epsilon {
            return Err(SelectError::SetInconsistent {
                set: s,
                field: "learned.params",
                problem: "do not give a network that answers within ε at the set's own \
                          examples: the sets were learned with other parameters",
            });
        }
        worst = worst.max(rms);
    }
    Ok(worst)
}

/// The members of a set that its network does not interpolate (not among `centres`, in any
/// order), at most [`WITNESSES`] of them spread over the list, each with its parameter and
/// the network's RMS error there: evidence for [`ErrorBound::estimate`] beyond the leave-outs.
fn witnesses<'a>(
    net: &Rbf,
    examples: &'a ExampleSeq,
    members: &[usize],
    centres: &[usize],
) -> Result<Vec<(&'a [f64], f64)>, SelectError> {
    let mut sorted = centres.to_vec();
    sorted.sort_unstable();
    let others: Vec<usize> = members
        .iter()
        .copied()
        .filter(|m| sorted.binary_search(m).is_err())
        .collect();
    let step = others.len().div_ceil(WITNESSES).max(1);
    let mut out = vec![0.0; 2 * examples.shape_len()];
    let mut witnesses = Vec::with_capacity(others.len().min(WITNESSES));
    for &m in others.iter().step_by(step) {
        let ex = &examples.examples()[m];
        net.eval_into(&ex.param, &mut out)?;
        let want: &[f64] = bytemuck::cast_slice(ex.shape.as_slice());
        witnesses.push((ex.param.as_slice(), rms_over_points(&out, want)));
    }
    Ok(witnesses)
}

/// The RMS distance between two flat contours (`[x0, y0, x1, y1, …]`) over their points: the
/// unit of `ε`.
fn rms_over_points(a: &[f64], b: &[f64]) -> f64 {
    let squares: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (squares / (a.len() / 2).max(1) as f64).sqrt()
}

/// Most members beyond its centres at which [`witnesses`] measures a set's network.
const WITNESSES: usize = 64;

/// How many of a set's centres [`check_reproduces`] evaluates: learning parameters that do
/// not match the sets miss them all.
const REPRODUCED_CENTRES: usize = 8;

/// Checks that every set of `learned` names only examples of `examples`, has their dimension,
/// and is adjacent only to sets that exist.
fn check_sets(examples: &ExampleSeq, learned: &LearnedSets) -> Result<(), SelectError> {
    let (n, dim, sets) = (examples.len(), examples.param_dim(), learned.sets().len());
    let extent = Extent::of(examples);
    if learned.adjacency_lists() != sets {
        return Err(SelectError::SetInconsistent {
            // The first set without a list, or the last set where there are too many.
            set: learned.adjacency_lists().min(sets - 1),
            field: "adjacency",
            problem: "does not hold one list per set",
        });
    }
    for (s, set) in learned.sets().iter().enumerate() {
        if let Some(&index) = set
            .members()
            .iter()
            .chain(set.hull_members())
            .chain(set.region_examples())
            .chain(set.centres(learned.params().centres))
            .find(|&&m| m >= n)
        {
            return Err(SelectError::MemberIndex {
                set: s,
                index,
                examples: n,
            });
        }
        if let Some(found) = [set.region().dim(), set.median_param().len()]
            .into_iter()
            .chain(set.margin().map(SupportRegion::dim))
            .find(|&d| d != dim)
        {
            return Err(SelectError::SetDimension {
                set: s,
                expected: dim,
                found,
            });
        }
        if let Some(&adjacent) = learned.adjacent(s).iter().find(|&&a| a >= sets) {
            return Err(SelectError::AdjacentIndex {
                set: s,
                adjacent,
                sets,
            });
        }
        check_set_consistency(examples, learned, s, &extent)?;
    }
    Ok(())
}

/// A region's absolute tolerance may be at most this fraction of the examples' parameter
/// extent (learning uses `1e-9` of the region's own extent).
const MAX_TOLERANCE_OF_EXTENT: f64 = 1e-6;

/// The examples' parameter box, and the largest tolerance a region over them may have.
struct Extent {
    /// The lowest and highest value of each parameter component.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// [`MAX_TOLERANCE_OF_EXTENT`] of the parameters' extent, resolved as a relative
    /// [`Tolerance`] is (the bounding-box diagonal, or the largest magnitude when that is 0).
    max_tolerance: f64,
}

impl Extent {
    fn of(examples: &ExampleSeq) -> Self {
        let (lo, hi) = bbox_of(
            examples.param_dim(),
            examples.examples().iter().map(|e| e.param.as_slice()),
        );
        let (diag, max_abs) = box_scale(&lo, &hi);
        let max_tolerance = Tolerance::Relative(MAX_TOLERANCE_OF_EXTENT).resolve(diag, max_abs);
        Self {
            lo,
            hi,
            max_tolerance,
        }
    }

    /// Whether a region's tolerance is below the bound (NaN-proof: NaN is not).
    fn allows_tolerance(&self, tolerance: f64) -> bool {
        tolerance.partial_cmp(&self.max_tolerance) == Some(std::cmp::Ordering::Less)
    }

    /// Whether `p` lies in the parameter box, grown by the largest tolerance.
    fn holds(&self, p: &[f64]) -> bool {
        let t = self.max_tolerance;
        p.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .all(|(&v, (&l, &h))| v >= l - t && v <= h + t)
    }
}

/// What learning guarantees of set `s`, checked for sets that come from elsewhere (a file):
/// ascending lists without repeats, hull members among the members, centres among the
/// region's examples, a region built from exactly the points learning builds it from,
/// tolerances below the examples' bound ([`Extent`]), a margin only around a validated region
/// and inside the examples' box, a finite median, and an adjacency without self-loops that is
/// symmetric. Indices are known to be in range.
fn check_set_consistency(
    examples: &ExampleSeq,
    learned: &LearnedSets,
    s: usize,
    extent: &Extent,
) -> Result<(), SelectError> {
    let set = &learned.sets()[s];
    let bad = |field: &'static str, problem: &'static str| SelectError::SetInconsistent {
        set: s,
        field,
        problem,
    };
    let check_tolerance = |field: &'static str, tolerance: f64| {
        if extent.allows_tolerance(tolerance) {
            Ok(())
        } else {
            Err(bad(
                field,
                "is not below 1e-6 of the examples' parameter extent",
            ))
        }
    };
    let ascending = |list: &[usize]| list.windows(2).all(|w| w[0] < w[1]);
    let within =
        |part: &[usize], whole: &[usize]| part.iter().all(|m| whole.binary_search(m).is_ok());
    if set.members().is_empty() {
        return Err(bad("members", "is empty"));
    }
    for (field, list) in [
        ("members", set.members()),
        ("hull_members", set.hull_members()),
        ("region_examples", set.region_examples()),
        ("region_centres", set.region_centres()),
    ] {
        if !ascending(list) {
            return Err(bad(field, "is not ascending without repeats"));
        }
    }
    if set.hull_members().is_empty() || !within(set.hull_members(), set.members()) {
        return Err(bad("hull_members", "are not a non-empty subset of members"));
    }
    let validated = !set.region_examples().is_empty();
    if validated {
        if !within(set.members(), set.region_examples()) {
            return Err(bad("region_examples", "do not include every member"));
        }
        if !within(set.region_centres(), set.region_examples())
            || !within(set.hull_members(), set.region_centres())
        {
            return Err(bad(
                "region_centres",
                "are not hull members and region examples",
            ));
        }
    } else if !set.region_centres().is_empty() {
        return Err(bad("region_centres", "are given without region_examples"));
    }
    if let Some(margin) = set.margin() {
        if !validated {
            return Err(bad("margin", "is given without region_examples"));
        }
        // A margin lies in simplices of the examples: inside their bounding box.
        if !(0..margin.len())
            .filter_map(|k| margin.point(k))
            .all(|p| extent.holds(p))
        {
            return Err(bad(
                "margin",
                "has a point outside the examples' parameter bounds",
            ));
        }
        check_tolerance("margin.tolerance", margin.tolerance())?;
    }
    // The region's points are the parameters of the examples learning builds it from.
    let from = match set.region() {
        Region::ConvexHull(_) => set.hull_members(),
        Region::Support(_) if validated => set.region_examples(),
        Region::Support(_) => set.members(),
    };
    let region = set.region();
    let same_points = region.point_count() == from.len()
        && from
            .iter()
            .enumerate()
            .all(|(k, &i)| region.point(k) == examples.examples()[i].param.as_slice());
    if !same_points {
        return Err(bad(
            "region",
            "is not built from the parameters of the set's examples",
        ));
    }
    check_tolerance("region.tolerance", region.tolerance())?;
    if !set.median_param().iter().all(|v| v.is_finite()) {
        return Err(bad("median_param", "is not finite"));
    }
    if !(set.interior_error().is_finite() && set.interior_error() >= 0.0) {
        return Err(bad("interior_error", "is not a finite error ≥ 0"));
    }
    let adjacent = learned.adjacent(s);
    if !ascending(adjacent) || adjacent.contains(&s) {
        return Err(bad(
            "adjacency",
            "is not ascending, or names the set itself",
        ));
    }
    if adjacent
        .iter()
        .any(|&a| learned.adjacent(a).binary_search(&s).is_err())
    {
        return Err(bad("adjacency", "is not symmetric"));
    }
    Ok(())
}

impl Synthesizer for SetModel {
    fn name(&self) -> String {
        "example sets".to_owned()
    }

    fn param_dim(&self) -> usize {
        self.dim
    }

    fn shape_len(&self) -> usize {
        self.points
    }

    fn synthesize_into(&self, x: &[f64], out: &mut Synthesis) -> Result<(), SelectError> {
        check_query(x, self.dim)?;
        out.prepare(self.points, self.dim);
        let (set, distance) = self.choose_any(x, &mut out.param_used);
        self.answer(set, x, distance, out)
    }
}

/// [`SetModel::spacing`] of `examples`.
fn spacing(examples: &ExampleSeq) -> f64 {
    let mut steps = crate::example::steps(examples.examples().iter().map(|e| e.param.as_slice()));
    steps.retain(|&d| d > 0.0);
    if steps.is_empty() {
        return f64::INFINITY;
    }
    let mid = steps.len() / 2;
    *steps.select_nth_unstable_by(mid, f64::total_cmp).1
}

pub(crate) fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

#[cfg(test)]
pub(crate) mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::sets::{LearnParams, Seeds, SetError, ValidityMode, learn_trajectory};
    use crate::testutil::two_blocks;

    pub(crate) fn block_model() -> (ExampleSeq, SetModel) {
        let examples = two_blocks();
        // Support regions: the two blocks interleave in x₀ ∈ [4.25, 6], where a region grown
        // over all examples (the default) is cut up by the other block's examples.
        let params = LearnParams::new(0.5)
            .with_seeds(Seeds::Count(2))
            .with_validity(ValidityMode::SupportRelative { step_multiple: 4.0 });
        let learned = learn_trajectory(&examples, params).unwrap();
        let model = SetModel::new(&examples, &learned).unwrap();
        (examples, model)
    }

    fn block_of(examples: &ExampleSeq, model: &SetModel, set: usize) -> usize {
        usize::from(model.centres(set)[0] >= examples.len() / 2)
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
    fn inside_one_region_that_set_answers() {
        let (examples, model) = block_model();
        let s = model.synthesize(&[2.0, 5.0]).unwrap();
        assert_eq!(s.set.map(|s| block_of(&examples, &model, s)), Some(0));
        assert!(!s.clamped);
        assert_eq!(s.param_used, vec![2.0, 5.0]);
        // The answer is block A's figure, not a blend with the mirrored one.
        let truth = crate::testutil::toy_shape([2.0, 5.0], 100.0);
        for (a, b) in s.shape.iter().zip(&truth) {
            assert!(a.distance(*b) < 0.3, "{a} vs {b}");
        }
    }

    #[test]
    fn in_the_overlap_the_closest_median_wins() {
        let (examples, model) = block_model();
        let left = model.synthesize(&[4.6, 5.0]).unwrap();
        let right = model.synthesize(&[5.7, 5.0]).unwrap();
        assert_eq!(left.set.map(|s| block_of(&examples, &model, s)), Some(0));
        assert_eq!(right.set.map(|s| block_of(&examples, &model, s)), Some(1));
        assert!(!left.clamped && !right.clamped);
    }

    #[test]
    fn outside_every_region_the_query_is_clamped() {
        let (examples, model) = block_model();
        let s = model.synthesize(&[12.0, 5.0]).unwrap();
        assert_eq!(s.set.map(|s| block_of(&examples, &model, s)), Some(1));
        assert!(s.clamped);
        assert!((s.param_used[0] - 9.25).abs() < 1e-9 && (s.param_used[1] - 5.0).abs() < 1e-9);
        assert!((s.clamp_distance - 2.75).abs() < 1e-9);
    }

    #[test]
    fn bad_queries_are_errors() {
        let (_, model) = block_model();
        assert_eq!(
            model.synthesize(&[1.0]).unwrap_err(),
            SelectError::QueryDimension {
                expected: 2,
                found: 1
            }
        );
        assert_eq!(
            model.synthesize(&[1.0, f64::NAN]).unwrap_err().to_string(),
            "query[1] is not finite (NaN)"
        );
        // Finite but so large that distances overflow: refused, where it used to give NaNs.
        assert!(matches!(
            model.synthesize(&[1e200, 0.0]).unwrap_err(),
            SelectError::QueryTooLarge { component: 0, .. }
        ));
        // The largest accepted magnitude still clamps to a finite answer.
        let far = model.synthesize(&[-1e150, 1e150]).unwrap();
        assert!(far.clamped && far.shape.iter().all(|p| p.is_finite()));
    }

    #[test]
    fn a_model_needs_sets_and_its_own_examples() {
        let examples = two_blocks();
        let learned = learn_trajectory(&examples, LearnParams::new(1e-9)).unwrap();
        assert!(learned.sets().is_empty());
        assert_eq!(
            SetModel::new(&examples, &learned).unwrap_err(),
            SelectError::NoSets
        );
        let learned = learn_trajectory(&examples, LearnParams::new(0.5)).unwrap();
        let fewer = ExampleSeq::new(examples.examples()[..10].to_vec()).unwrap();
        assert!(matches!(
            SetModel::new(&fewer, &learned),
            Err(SelectError::ExampleCount { .. })
        ));
    }

    /// Regression (fuzz target `model_file`, `fuzz/regressions/model_file/`): deserialized sets
    /// naming examples, sets or dimensions that do not exist made `SetModel::new` index out of
    /// bounds (and a session over such a model, later).
    #[test]
    fn deserialized_sets_that_do_not_fit_the_examples_are_errors() {
        let (examples, model) = block_model();
        assert_eq!(model.set_count(), 2);
        let learned =
            learn_trajectory(&examples, LearnParams::new(0.5).with_seeds(Seeds::Count(2))).unwrap();
        let edited = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = serde_json::to_value(&learned).unwrap();
            edit(&mut v);
            let bad: LearnedSets = serde_json::from_value(v).unwrap();
            SetModel::new(&examples, &bad).unwrap_err()
        };
        let n = examples.len();
        assert_eq!(
            edited(&|v| v["sets"][1]["hull_members"][0] = n.into()),
            SelectError::MemberIndex {
                set: 1,
                index: n,
                examples: n
            }
        );
        assert_eq!(
            edited(&|v| v["sets"][0]["members"][2] = (n + 7).into()),
            SelectError::MemberIndex {
                set: 0,
                index: n + 7,
                examples: n
            }
        );
        assert_eq!(
            edited(&|v| v["adjacency"][1] = serde_json::json!([0, 2])),
            SelectError::AdjacentIndex {
                set: 1,
                adjacent: 2,
                sets: 2
            }
        );
        let err = edited(&|v| v["sets"][0]["median_param"] = serde_json::json!([1.0]));
        assert_eq!(
            err,
            SelectError::SetDimension {
                set: 0,
                expected: 2,
                found: 1
            }
        );
        assert_eq!(
            err.to_string(),
            "set 0 has dimension 1, the examples' parameters have 2"
        );
        // The stored learning parameters are checked as learning checks them.
        assert_eq!(
            edited(&|v| v["params"]["epsilon"] = (-1.0).into()),
            SelectError::Params(SetError::Epsilon(-1.0))
        );
        // A margin reaching past the examples would answer queries no example is near.
        let with_margin = (0..learned.sets().len())
            .find(|&s| learned.sets()[s].margin().is_some())
            .expect("a validated set with a margin");
        let err = edited(&|v| v["sets"][with_margin]["margin"]["points"][0][0] = 1e6.into());
        assert!(
            matches!(&err, SelectError::SetInconsistent { set, field: "margin", .. } if *set == with_margin),
            "{err:?}"
        );
        // Learning parameters that give other networks than the sets were learned with: a
        // smoothing that turns every contour into a point. (With the affine tail it would give
        // the least-squares plane, which reproduces these contours, affine in the parameters,
        // within ε: no other network at the centres.)
        let err = edited(&|v| {
            v["params"]["rbf"]["smoothing"] = 1e300.into();
            v["params"]["rbf"]["tail"] = "None".into();
        });
        assert!(
            matches!(
                &err,
                SelectError::SetInconsistent {
                    field: "learned.params",
                    ..
                }
            ),
            "{err:?}"
        );
        let err = edited(&|v| v["sets"][1]["interior_error"] = (-5.0).into());
        assert_eq!(
            err,
            SelectError::SetInconsistent {
                set: 1,
                field: "interior_error",
                problem: "is not a finite error ≥ 0"
            }
        );
        // An adjacency cut short: one list per set, or the sets past it would have none.
        let err = edited(&|v| {
            v["adjacency"].as_array_mut().unwrap().truncate(1);
            v["adjacency"][0] = serde_json::json!([]);
        });
        assert_eq!(
            err,
            SelectError::SetInconsistent {
                set: 1,
                field: "adjacency",
                problem: "does not hold one list per set"
            }
        );
        // A margin belongs to a region grown over all examples.
        let err = edited(&|v| {
            let set = v["sets"][with_margin].as_object_mut().unwrap();
            set.remove("region_examples");
            set.remove("region_centres");
        });
        assert!(
            matches!(
                &err,
                SelectError::SetInconsistent {
                    field: "margin",
                    ..
                }
            ),
            "{err:?}"
        );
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

    #[test]
    fn every_answer_carries_a_bound_that_covers_the_truth_and_grows_away_from_examples() {
        let (examples, model) = block_model();
        let mut grew = false;
        for i in 0..80 {
            let q = [f64::from(i) * 0.15 - 1.0, 4.0 + f64::from(i % 7) * 0.3];
            let s = model.synthesize(&q).unwrap();
            let set = s.set.unwrap();
            let bound = s.bound.expect("a set's answer has a bound");
            assert!(
                bound.is_finite() && bound >= model.bound(set).floor(),
                "{q:?}: {bound}"
            );
            assert_eq!(bound, model.bound_at(set, &s.param_used));
            // The truth at the parameter used: block B's figure is mirrored.
            let split = [100.0, -100.0][block_of(&examples, &model, set)];
            let truth = crate::testutil::toy_shape([s.param_used[0], s.param_used[1]], split);
            let error = crate::testutil::rms_distance(&s.shape, &truth);
            assert!(
                error <= bound,
                "{q:?}: error {error} above its bound {bound}"
            );
            grew |= bound > 10.0 * model.bound(set).floor();
        }
        assert!(grew, "the bound never left its floor");
        // At an example the set interpolates from, the bound is its floor.
        let centre = model.centres(0)[0];
        let at = model
            .synthesize(&examples.examples()[centre].param)
            .unwrap();
        assert_eq!(at.bound, Some(model.bound(at.set.unwrap()).floor()));
    }

    #[test]
    fn batches_match_single_queries() {
        let (_, model) = block_model();
        let queries: Vec<[f64; 2]> = (0..50).map(|i| [f64::from(i) * 0.3 - 1.0, 5.0]).collect();
        let batch = model.synthesize_batch(&queries).unwrap();
        for (q, b) in queries.iter().zip(&batch) {
            assert_eq!(&model.synthesize(q).unwrap(), b);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn param_used_lies_in_the_chosen_region_and_clamping_is_idempotent(
            x in -5.0..15.0f64, y in -5.0..15.0f64,
        ) {
            let (_, model) = block_model();
            let s = model.synthesize(&[x, y]).unwrap();
            let set = s.set.unwrap();
            if s.clamped {
                prop_assert!(model.region(set).contains(&s.param_used));
            } else {
                prop_assert!(model.covers(set, &s.param_used));
            }
            let again = model.synthesize(&s.param_used).unwrap();
            prop_assert!(!again.clamped || again.clamp_distance < 1e-9);
            for (a, b) in again.param_used.iter().zip(&s.param_used) {
                prop_assert!((a - b).abs() < 1e-9);
            }
        }
    }
}
