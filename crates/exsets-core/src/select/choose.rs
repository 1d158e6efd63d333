//! Choosing the one set that answers a query (paper §4): the candidates' regions and margins,
//! clamping to the nearest region, and moving a clamped answer to where its set vouches for it.

use rayon::prelude::*;

use super::cells::Candidate;
use super::error::{SelectError, check_query};
use super::model::{Cover, SetModel};
use super::squared_distance;
use super::synthesis::{Synthesis, Synthesizer};

/// Who may answer a query outside the region of the set chosen for it, where the model checks
/// its figure ([`SetModel::answer`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Beyond {
    /// The chosen set's own network only: a session's frames come from its set until a logged
    /// hand-over.
    SetOnly,
    /// First the network on the examples around the one nearest the query, in a margin or
    /// beyond: a stateless query.
    NearestToo,
}

/// The set chosen for a query ([`SetModel::choose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Choice {
    pub(crate) set: usize,
    /// The clamping distance to the parameter used: 0 where the set covers the query.
    pub(crate) distance: f64,
    /// Where the set covers the query; `None` when it is clamped.
    pub(crate) cover: Option<Cover>,
}

impl Choice {
    /// The set as given: it covers the query there.
    pub(crate) fn covering(set: usize, cover: Cover) -> Self {
        Self {
            set,
            distance: 0.0,
            cover: Some(cover),
        }
    }
}

impl SetModel {
    /// [`SetModel::choose`] among every set: among the sets of `x`'s cell, where the model
    /// has cells ([`Cells`]), which give the same answer.
    #[inline]
    pub(crate) fn choose_any(&self, x: &[f64], param_used: &mut [f64]) -> Choice {
        match self.cells.as_ref().and_then(|c| c.get(x)) {
            Some(candidates) => self.choose(x, candidates.iter().copied(), param_used),
            None => self.choose(x, (0..self.entries.len()).map(Candidate::any), param_used),
        }
    }

    /// Picks the set for `x` among `candidates` by the paper's rule and writes the parameter
    /// to use into `param_used`. Returns the set, the clamping distance (0 when its region or
    /// margin covers `x`) and which covers it. `candidates` must not be empty; what they say
    /// of `x` ([`Candidate`]) must hold, and only spares work.
    pub(crate) fn choose(
        &self,
        x: &[f64],
        candidates: impl Iterator<Item = Candidate> + Clone,
        param_used: &mut [f64],
    ) -> Choice {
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
                .find_map(|&(_, _, i)| self.entries[i].cover(x).map(|c| (i, c)))
        } else {
            let mut best: Option<(usize, f64, Cover)> = None;
            for c in candidates.clone() {
                let i = c.set;
                if !(c.may_contain && self.bbox_distance_sq(i, x) == 0.0) {
                    continue;
                }
                if let Some(cover) = self.entries[i].cover(x) {
                    let d = squared_distance(&self.entries[i].median, x);
                    if best.is_none_or(|(_, bd, _)| d < bd) {
                        best = Some((i, d, cover));
                    }
                }
            }
            best.map(|(i, _, cover)| (i, cover))
        };
        if let Some((i, cover)) = winner {
            param_used.copy_from_slice(x);
            return Choice::covering(i, cover);
        }
        // Clamp: the nearest region. The lower bounds (boxes, and the candidates' own) prune:
        // the candidate with the lowest goes first so that most others are pruned without a
        // region query, and the regions queried after it give up once they are provably
        // farther than the best.
        let Some((first, _)) = nearest else {
            return Choice {
                set: usize::MAX,
                distance: f64::INFINITY,
                cover: None,
            };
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
        Choice {
            set,
            distance,
            cover: None,
        }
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
        // Most clamp targets are vouched for already. The bound's lateral term, the costly
        // part, is computed only for the point the answer keeps.
        let nearest = entry.nearest_centre(param_used);
        let Some((near, d)) = nearest else {
            return (distance, Some(entry.bound_from(param_used, None)));
        };
        if bound.at_distance(d) <= eps {
            return (distance, Some(entry.bound_from(param_used, nearest)));
        }
        let c = &centres[near * dim..(near + 1) * dim];
        // Every point nearer a centre than this is within ε, whatever centre is nearest.
        let reach = bound.reach(eps);
        let mut moved = [0.0; 8];
        if dim > moved.len() {
            return (distance, Some(entry.bound_from(param_used, nearest)));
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
                return (
                    squared_distance(x, param_used).sqrt(),
                    Some(entry.bound_from(param_used, entry.nearest_centre(param_used))),
                );
            }
        }
        (distance, Some(entry.bound_from(param_used, nearest)))
    }

    /// Answers query `x` from the set chosen for it, `choice` (with its clamping distance to
    /// `out.param_used`): a clamped answer first moves to where the set vouches for it
    /// ([`Self::vouch_clamp`]), then the set's network answers there.
    ///
    /// Where the model checks its figure ([`SetModel::figure`]), the examples may vouch for an
    /// answer at the query itself by what the figure keeps, and it carries the set's bound
    /// there:
    /// - with [`Beyond::NearestToo`] (a stateless query), a query outside the chosen set's
    ///   region (in its margin, or beyond every margin) is first answered by the network on
    ///   the neighbourhood of the example nearest it, where the figure that network draws
    ///   keeps what every example keeps ([`Self::answer_from_nearest`]): it interpolates
    ///   between the examples around the query, where a set's network, past its examples,
    ///   extrapolates from its own;
    /// - a query outside the regions it was chosen among (every region for a stateless query,
    ///   a session's candidates for it) but within reach of the set's region and nearest
    ///   centre is then answered by the set where it is, if the figure the set draws there
    ///   keeps what every example keeps.
    #[inline]
    pub(crate) fn answer(
        &self,
        choice: Choice,
        x: &[f64],
        beyond: Beyond,
        out: &mut Synthesis,
    ) -> Result<(), SelectError> {
        let Choice {
            set,
            distance,
            cover,
        } = choice;
        debug_assert!(set < self.entries.len(), "no set was chosen");
        if beyond == Beyond::NearestToo
            && cover != Some(Cover::Region)
            && self.answer_from_nearest(set, x, out)
        {
            return Ok(());
        }
        if distance > 0.0 && self.answer_keeping_figure(set, x, distance, out) {
            return Ok(());
        }
        let (distance, bound) = if distance > 0.0 {
            self.vouch_clamp(set, x, &mut out.param_used, distance)
        } else {
            (0.0, None)
        };
        out.set = Some(set);
        out.clamped = distance > 0.0;
        out.from_nearest = false;
        out.clamp_distance = distance;
        self.eval_set_bounded(set, out, bound)
    }

    /// Answers `x`, which lies `distance` from set `set`'s region, from that set where it is,
    /// when the model checks its figure, `x` lies within reach of the region and of the set's
    /// nearest centre, and the figure there keeps what every example keeps. Returns whether it
    /// did; when not, `out`'s shape is scratch (and its parameter untouched).
    fn answer_keeping_figure(
        &self,
        set: usize,
        x: &[f64],
        distance: f64,
        out: &mut Synthesis,
    ) -> bool {
        let Some((figure, reach)) = &self.figure else {
            return false;
        };
        if distance > *reach {
            return false;
        }
        let entry = &self.entries[set];
        let nearest = entry.nearest_centre(x);
        if nearest.is_none_or(|(_, d)| d > *reach) {
            return false;
        }
        // A network that cannot be evaluated at the query (its output not finite) leaves the
        // query to the clamp, as does a figure that breaks the examples' ranges.
        if entry.net.eval_into(x, out.shape_flat_mut()).is_err()
            || !figure.holds(out.shape_flat_mut())
        {
            return false;
        }
        out.answered_at_query(x, set, entry.bound_from(x, nearest), false);
        true
    }

    /// Answers `x`, outside the regions of set `set`, chosen for it, from the network on the
    /// neighbourhood of the example nearest `x` (that example and those nearest it,
    /// [`super::nearest::NEAREST_EXAMPLES`] in all, of every set), when the model checks its
    /// figure, that example lies within reach, and the figure that network draws at `x` keeps
    /// what every example keeps. The answer carries set `set`'s bound at `x`:
    /// its distance term is at that set's nearest centre, no nearer than the nearest example.
    /// Returns whether it did; when not, `out`'s shape is scratch (and its parameter
    /// untouched).
    fn answer_from_nearest(&self, set: usize, x: &[f64], out: &mut Synthesis) -> bool {
        let (Some((figure, reach)), Some(nearest)) = (&self.figure, &self.nearest) else {
            return false;
        };
        if !nearest.answer_into(x, *reach, out.shape_flat_mut())
            || !figure.holds(out.shape_flat_mut())
        {
            return false;
        }
        out.answered_at_query(x, set, self.entries[set].bound_at(x), true);
        true
    }

    /// Whether a stateless answer may come from the network on the examples nearest the query
    /// ([`Synthesis::from_nearest`]): where the model checks its figure.
    pub(crate) fn answers_from_nearest(&self) -> bool {
        self.figure.is_some() && self.nearest.is_some()
    }

    /// The blend an answer from the nearest examples at `x` makes
    /// ([`Synthesis::from_nearest`]): the examples, by index, into `examples`, and their
    /// cardinal weights into `weights`. Returns `false`, with both empty, where no such
    /// network is fitted at `x` (no example within reach, too few, or a singular system).
    pub(crate) fn nearest_weights_into(
        &self,
        x: &[f64],
        examples: &mut Vec<usize>,
        weights: &mut Vec<f64>,
    ) -> bool {
        match (&self.figure, &self.nearest) {
            (Some((_, reach)), Some(nearest)) => nearest.weights_into(x, *reach, examples, weights),
            _ => {
                examples.clear();
                weights.clear();
                false
            }
        }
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
        let choice = self.choose_any(x, &mut out.param_used);
        self.answer(choice, x, Beyond::NearestToo, out)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::select::model::tests::{block_model, block_of};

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

    /// Hands of the toy arm (`testutil::toy_arm`) along a sparse walk over its reach, 1.3 to
    /// 4.7 from the shoulder: its sets' regions are thin, and most queries lie outside them.
    fn sparse_arm() -> &'static (crate::ExampleSeq, SetModel) {
        static ARM: std::sync::OnceLock<(crate::ExampleSeq, SetModel)> = std::sync::OnceLock::new();
        ARM.get_or_init(|| {
            let examples = crate::testutil::toy_arm_walk(160, 0.45, 5);
            let learned =
                crate::learn_trajectory(&examples, crate::LearnParams::new(0.02)).unwrap();
            let model = SetModel::new(&examples, &learned).unwrap();
            (examples, model)
        })
    }

    /// Queries over the toy arm's reach: `n` radii by `n` angles.
    fn arm_queries(n: u32) -> impl Iterator<Item = [f64; 2]> {
        let last = f64::from(n - 1);
        (0..n).flat_map(move |i| {
            (0..n).map(move |j| {
                let (r, t) = (1.3 + 3.4 * f64::from(i) / last, 3.5 * f64::from(j) / last);
                [r * t.cos(), r * t.sin()]
            })
        })
    }

    /// In a margin (its set's, not its region), a stateless query is answered by the nearest
    /// examples' network wherever that network's figure keeps what every example keeps, and by
    /// the set's own network elsewhere; a session there answers from the set.
    #[test]
    fn in_a_margin_the_nearest_examples_answer_first() {
        let (_, model) = sparse_arm();
        let (figure, reach) = model
            .figure
            .as_ref()
            .expect("the arm's links keep their sizes");
        let nearest = model.nearest.as_ref().expect("every example");
        let (mut from_nearest, mut from_set) = (0, 0);
        let mut scratch = vec![0.0; 2 * model.shape_len()];
        for q in arm_queries(60) {
            let s = model.synthesize(&q).unwrap();
            let set = s.set.unwrap();
            if s.clamped || model.cover(set, &q) != Some(Cover::Margin) {
                continue;
            }
            assert_eq!(s.param_used, q);
            let holds = nearest.answer_into(&q, *reach, &mut scratch) && figure.holds(&scratch);
            assert_eq!(s.from_nearest, holds, "{q:?}");
            if holds {
                from_nearest += 1;
                let flat: &[f64] = bytemuck::cast_slice(s.shape.as_slice());
                assert_eq!(flat, &scratch[..], "{q:?}");
            } else {
                from_set += 1;
                let mut own = Synthesis::with_sizes(model.shape_len(), 2);
                own.param_used.copy_from_slice(&q);
                model.eval_set(set, &mut own).unwrap();
                assert_eq!(own.shape, s.shape, "{q:?}");
            }
            assert_eq!(s.bound, Some(model.bound_at(set, &q)));
            let mut session = crate::Session::new(model);
            assert!(!session.synthesize(&q).unwrap().from_nearest);
        }
        assert!(
            from_nearest > 0,
            "no margin query answered by the nearest examples"
        );
        eprintln!("margins: {from_nearest} from the nearest examples, {from_set} from the set");
    }

    /// Outside every region, a query within reach of its set's region and nearest centre is
    /// answered where it is exactly when the figure the set draws there keeps what every
    /// example keeps; every other one is clamped. The answers beyond the regions draw links of the
    /// arm's own sizes, within the slack, with the set's bound at the query.
    #[test]
    fn beyond_the_regions_the_figure_vouches_for_an_answer_near_a_centre() {
        use crate::select::model::ANSWER_SLACK_OF_EPSILON;
        use crate::testutil::{toy_arm, toy_arm_sizes};
        let (examples, model) = sparse_arm();
        let (figure, reach) = model
            .figure
            .as_ref()
            .expect("the arm's links keep their sizes");
        let truth = toy_arm_sizes(&toy_arm([3.0, 2.0]));
        let slack = ANSWER_SLACK_OF_EPSILON * 0.02;
        let nearest_example = |q: &[f64]| {
            examples
                .examples()
                .iter()
                .map(|e| squared_distance(&e.param, q).sqrt())
                .fold(f64::INFINITY, f64::min)
        };
        let (mut beyond, mut from_nearest, mut clamped_near) = (0, 0, 0);
        let mut scratch = Synthesis::with_sizes(model.shape_len(), 2);
        for q in arm_queries(60) {
            let s = model.synthesize(&q).unwrap();
            let set = s.set.unwrap();
            if !s.clamped && !model.covers(set, &q) {
                beyond += 1;
                assert_eq!(s.param_used, q);
                assert_eq!(s.bound, Some(model.bound_at(set, &q)));
                if s.from_nearest {
                    from_nearest += 1;
                    assert!(nearest_example(&q) <= *reach, "{q:?}");
                } else {
                    let near = model.entries[set].nearest_centre(&q).unwrap();
                    assert!(near.1 <= *reach, "{q:?}: {} from a centre", near.1);
                }
                for (d, want) in toy_arm_sizes(&s.shape).iter().zip(&truth) {
                    assert!(
                        (d - want).abs() <= slack + 1e-9,
                        "{q:?}: {d} against {want}"
                    );
                }
            } else if s.clamped {
                assert!(!s.from_nearest);
                // The set clamped to: had its figure at the query kept the sizes within
                // reach of its region (at most the clamping distance away) and of a
                // centre, it would have answered there.
                let near = model.entries[set].nearest_centre(&q).unwrap();
                if near.1 <= *reach && s.clamp_distance <= *reach {
                    clamped_near += 1;
                    scratch.param_used.copy_from_slice(&q);
                    model.eval_set(set, &mut scratch).unwrap();
                    assert!(!figure.holds(scratch.shape_flat_mut()), "{q:?}");
                }
            }
        }
        assert!(beyond > 50, "{beyond} answered beyond the regions");
        assert!(from_nearest > 0, "no answer came from the nearest examples");
        assert!(
            clamped_near > 0,
            "no query near a centre was refused by the figure"
        );
    }

    /// Only validated sets of a figure whose every part keeps a size answer beyond their
    /// regions: not the paper's hull regions, and not a figure that changes size.
    #[test]
    fn only_a_figure_that_keeps_its_sizes_is_answered_beyond_the_regions() {
        let (examples, model) = sparse_arm();
        assert!(model.figure.is_some());
        // Every query outside the regions of such a model is clamped.
        let clamps_outside = |model: &SetModel| {
            arm_queries(30).all(|q| {
                let s = model.synthesize(&q).unwrap();
                s.clamped || model.covers(s.set.unwrap(), &q)
            })
        };
        assert!(!clamps_outside(model));
        let hulls = crate::learn_trajectory(
            examples,
            crate::LearnParams::new(0.02).with_validity(crate::RegionRule::ConvexHull),
        )
        .unwrap();
        let hulls = SetModel::new(examples, &hulls).unwrap();
        assert!(hulls.figure.is_none());
        assert!(clamps_outside(&hulls));
        // The same arm, every link growing with the hand's distance from the shoulder.
        let growing = crate::ExampleSeq::new(
            examples
                .examples()
                .iter()
                .map(|e| {
                    let scale = 1.0 + 0.3 * e.param[0].hypot(e.param[1]);
                    let shape = e.shape.iter().map(|p| *p * scale).collect();
                    crate::Example::new(e.param.clone(), shape)
                })
                .collect(),
        )
        .and_then(|seq| seq.with_parts(vec![4, 4]))
        .unwrap();
        let learned = crate::learn_trajectory(&growing, crate::LearnParams::new(0.02)).unwrap();
        let growing = SetModel::new(&growing, &learned).unwrap();
        assert!(growing.figure.is_none());
        assert!(clamps_outside(&growing));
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
            } else if !model.covers(set, &s.param_used) {
                // Answered beyond the regions, where the figure vouches for it.
                let (_, reach) = model.figure.as_ref().expect("a figure check");
                prop_assert_eq!(&s.param_used, &vec![x, y]);
                let near = model.entries[set].nearest_centre(&s.param_used).unwrap();
                prop_assert!(near.1 <= *reach);
            }
            let again = model.synthesize(&s.param_used).unwrap();
            prop_assert!(!again.clamped || again.clamp_distance < 1e-9);
            for (a, b) in again.param_used.iter().zip(&s.param_used) {
                prop_assert!((a - b).abs() < 1e-9);
            }
        }

        /// The same on the sparse toy arm, whose sets answer beyond their regions.
        #[test]
        fn beyond_the_regions_the_query_is_the_parameter_used_and_answers_again(
            r in 1.0..5.0f64, t in -0.3..3.8f64,
        ) {
            let (_, model) = sparse_arm();
            let q = [r * t.cos(), r * t.sin()];
            let s = model.synthesize(&q).unwrap();
            let set = s.set.unwrap();
            if s.clamped {
                prop_assert!(model.region(set).contains(&s.param_used));
            } else if !model.covers(set, &q) {
                let (_, reach) = model.figure.as_ref().expect("a figure check");
                prop_assert_eq!(&s.param_used, &q.to_vec());
                prop_assert_eq!(s.clamp_distance, 0.0);
                let near = model.entries[set].nearest_centre(&q).unwrap();
                prop_assert!(near.1 <= *reach);
                prop_assert_eq!(&model.synthesize(&q).unwrap(), &s);
            }
        }
    }
}
