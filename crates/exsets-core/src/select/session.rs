//! [`Session`]: temporally consistent answers to a sequence of queries (paper §4).

use std::borrow::Borrow;

use serde::{Deserialize, Serialize};

use super::cells::Candidate;
use super::choose::{Beyond, Choice};
use super::error::{SelectError, check_query};
use super::model::SetModel;
use super::synthesis::{Synthesis, Synthesizer};

/// Why the active set changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum TransitionReason {
    /// The first query (or the first after [`Session::reset`]): chosen by the model's global
    /// rule among all sets.
    Initial,
    /// The query left the active set's region and an adjacent set's region contains it.
    LeftRegion,
    /// The query left the active set's region, no adjacent region contains it, and the
    /// adjacent set whose region is nearest takes over with the query clamped into it. Over
    /// the following frames the session keeps walking the adjacency graph this way.
    Clamped,
    /// The query stayed clamped for [`Session::patience`] consecutive frames, or was clamped
    /// farther than [`Session::lag`] example spacings, while a set that is not adjacent
    /// contains it, or — when no set contains it — while another set's region lies nearer to
    /// it: the adjacency graph offers no way there, so the session re-chooses among all sets
    /// by the model's own rule (beyond the paper, which would stay clamped, and so frozen,
    /// for ever).
    Jump,
}

/// A change of active set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Transition {
    /// Index of the query (frame) at which it happened, counted from the session's start.
    pub frame: u64,
    /// The set active before (`None` at the start or after a reset).
    pub from: Option<usize>,
    /// The set active now.
    pub to: usize,
    /// Why.
    pub reason: TransitionReason,
}

/// Answers a sequence of queries with temporal consistency.
///
/// The active set is kept while the query stays in its valid region. When the query leaves
/// it, only the active set and the sets adjacent to it may take over: those whose regions
/// contain the query compete by the median rule; if none does, the query is clamped into the
/// nearest of their regions (staying put when the active set's own region is nearest) — so a
/// query that jumps far walks the adjacency graph one set per frame instead of teleporting.
/// If the query stays clamped for [`Session::patience`] consecutive frames, or is clamped
/// farther than [`Session::lag`] times the examples' spacing ([`SetModel::spacing`]), although
/// some other set's region contains it or lies nearer, the session re-chooses among all sets
/// ([`TransitionReason::Jump`]): it never stays frozen on a set while a nearer answer exists, and a
/// fast drag does not leave the figure behind for the whole patience.
/// Outside every region it chose among, the chosen set answers as a stateless query's set
/// does ([`SetModel`]): at the query itself where the figure it draws there keeps what every
/// example keeps, else clamped. Such a frame counts as clamped here, for the patience and the
/// transitions, though the answer is not marked clamped.
/// [`Session::reset`] forgets the active set; the next query is chosen among all sets.
/// Every change of set is recorded as a [`Transition`]. Here a set's region includes its
/// margin ([`crate::sets::ExampleSet::margin`]) wherever containment is asked; clamping goes to
/// the regions alone, as in [`SetModel`].
///
/// `M` is how the session holds its model: `&SetModel` (`Session::new(&model)`) or an owning
/// handle such as `Arc<SetModel>` for a session that lives beside its model.
#[derive(Debug, Clone)]
pub struct Session<M> {
    model: M,
    active: Option<usize>,
    frame: u64,
    clamped_frames: u32,
    patience: u32,
    lag: f64,
    events: Vec<Transition>,
}

/// Default [`Session::lag`]: one example spacing. Along the examples' own walk, one example a
/// frame, this keeps a session's unclamped frames within a few tenths of a point of stateless
/// queries (paper scene, 400 and 1,500 examples), where the patience alone left 5–37 points
/// fewer.
pub const DEFAULT_LAG: f64 = 1.0;

/// Default [`Session::patience`]: half a second at 60 frames per second.
pub const DEFAULT_PATIENCE: u32 = 30;

impl<M: Borrow<SetModel>> Session<M> {
    /// A session with no active set.
    #[must_use]
    pub fn new(model: M) -> Self {
        Self {
            model,
            active: None,
            frame: 0,
            clamped_frames: 0,
            patience: DEFAULT_PATIENCE,
            lag: DEFAULT_LAG,
            events: Vec::new(),
        }
    }

    /// Sets how far, in example spacings ([`SetModel::spacing`]), the answer may lag behind a
    /// clamped query before the session leaves the adjacency graph for a set that contains the
    /// query or lies nearer, whatever the patience. `f64::INFINITY` (or NaN) leaves the
    /// patience alone in charge, as the paper's session; 0 leaves at the first clamped frame.
    #[must_use]
    pub fn with_lag(mut self, spacings: f64) -> Self {
        self.lag = if spacings.is_nan() {
            f64::INFINITY
        } else {
            spacings.max(0.0)
        };
        self
    }

    /// The lag bound, in example spacings.
    #[must_use]
    pub fn lag(&self) -> f64 {
        self.lag
    }

    /// Sets how many consecutive clamped frames the session waits before leaving the
    /// adjacency graph for a set that contains the query (0 jumps at once).
    #[must_use]
    pub fn with_patience(mut self, frames: u32) -> Self {
        self.patience = frames;
        self
    }

    /// Consecutive clamped frames tolerated before a [`TransitionReason::Jump`].
    #[must_use]
    pub fn patience(&self) -> u32 {
        self.patience
    }

    /// The model the session answers from.
    #[must_use]
    pub fn model(&self) -> &SetModel {
        self.model.borrow()
    }

    /// The active set, if a query was answered since the start or the last reset.
    #[must_use]
    pub fn active(&self) -> Option<usize> {
        self.active
    }

    /// Every change of set so far, oldest first.
    #[must_use]
    pub fn events(&self) -> &[Transition] {
        &self.events
    }

    /// Takes the recorded changes, leaving the log empty.
    pub fn take_events(&mut self) -> Vec<Transition> {
        std::mem::take(&mut self.events)
    }

    /// Forgets the active set (the log is kept); the next query starts afresh.
    pub fn reset(&mut self) {
        self.active = None;
        self.clamped_frames = 0;
    }

    /// Answers the next query of the sequence.
    ///
    /// # Errors
    /// A query of the wrong dimension or with non-finite values; the session is unchanged.
    pub fn synthesize_into(&mut self, x: &[f64], out: &mut Synthesis) -> Result<(), SelectError> {
        let model: &SetModel = self.model.borrow();
        check_query(x, model.param_dim())?;
        out.prepare(model.shape_len(), model.param_dim());
        let held = self
            .active
            .and_then(|a| model.cover(a, x).map(|cover| Choice::covering(a, cover)));
        let (choice, reason) = match (self.active, held) {
            (_, Some(held)) => {
                out.param_used.copy_from_slice(x);
                (held, TransitionReason::LeftRegion)
            }
            (None, None) => (
                model.choose_any(x, &mut out.param_used),
                TransitionReason::Initial,
            ),
            (Some(a), None) => {
                let neighbours = std::iter::once(a)
                    .chain(model.adjacent(a).iter().copied())
                    .map(Candidate::any);
                let near = model.choose(x, neighbours, &mut out.param_used);
                let d = near.distance;
                let lagging = d > self.lag * model.spacing();
                if d > 0.0 && (self.clamped_frames >= self.patience || lagging) {
                    let global = model.choose_any(x, &mut out.param_used);
                    if global.distance < d {
                        (global, TransitionReason::Jump)
                    } else {
                        let s = near.set;
                        model.choose(x, std::iter::once(Candidate::any(s)), &mut out.param_used);
                        (near, TransitionReason::Clamped)
                    }
                } else {
                    let reason = if d > 0.0 {
                        TransitionReason::Clamped
                    } else {
                        TransitionReason::LeftRegion
                    };
                    (near, reason)
                }
            }
        };
        let (set, distance) = (choice.set, choice.distance);
        self.clamped_frames = if distance > 0.0 {
            self.clamped_frames.saturating_add(1)
        } else {
            0
        };
        if self.active != Some(set) {
            self.events.push(Transition {
                frame: self.frame,
                from: self.active,
                to: set,
                reason,
            });
            self.active = Some(set);
        }
        self.frame += 1;
        // Never from the nearest examples: they may draw the other side of an appearance jump
        // the session has not handed over across.
        model.answer(choice, x, Beyond::SetOnly, out)
    }

    /// Allocating convenience for [`Session::synthesize_into`].
    ///
    /// # Errors
    /// As [`Session::synthesize_into`].
    pub fn synthesize(&mut self, x: &[f64]) -> Result<Synthesis, SelectError> {
        let mut out = Synthesis::default();
        self.synthesize_into(x, &mut out)?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> SetModel {
        crate::select::model::tests::block_model().1
    }

    #[test]
    fn the_active_set_is_kept_while_the_query_stays_in_its_region() {
        let model = model();
        let mut session = Session::new(&model);
        let first = session.synthesize(&[2.0, 5.0]).unwrap().set.unwrap();
        // B's median is closer here, but A still contains the query: A stays.
        let s = session.synthesize(&[5.9, 5.0]).unwrap();
        assert_eq!(s.set, Some(first));
        assert!(!s.clamped);
        assert_eq!(
            session.events(),
            &[Transition {
                frame: 0,
                from: None,
                to: first,
                reason: TransitionReason::Initial
            }]
        );
        // A fresh, stateless answer would pick the other set.
        assert_ne!(model.synthesize(&[5.9, 5.0]).unwrap().set, Some(first));
    }

    #[test]
    fn leaving_the_region_without_adjacent_sets_clamps_then_jumps() {
        let model = model();
        let mut session = Session::new(&model)
            .with_patience(3)
            .with_lag(f64::INFINITY);
        let a = session.synthesize(&[2.0, 5.0]).unwrap().set.unwrap();
        // Only B contains x₀ = 8, but B is not adjacent to A: clamp into A.
        for frame in 0..3 {
            let s = session.synthesize(&[8.0, 5.0]).unwrap();
            assert_eq!(s.set, Some(a), "frame {frame}");
            assert!(s.clamped);
            assert!((s.param_used[0] - 6.0).abs() < 1e-9);
        }
        let s = session.synthesize(&[8.0, 5.0]).unwrap();
        assert_ne!(s.set, Some(a));
        assert!(!s.clamped);
        let last = session.events().last().copied().unwrap();
        assert_eq!(last.reason, TransitionReason::Jump);
        assert_eq!((last.from, last.frame), (Some(a), 4));
    }

    #[test]
    fn a_query_outside_every_region_moves_to_the_nearest_set_after_the_patience() {
        // The regression: with the hand outside every region, the session stayed clamped to
        // its set for ever, however much nearer another set's region was.
        let model = model();
        let mut session = Session::new(&model)
            .with_patience(3)
            .with_lag(f64::INFINITY);
        let a = session.synthesize(&[2.0, 5.0]).unwrap().set.unwrap();
        // Above B and far from A (y ∈ [1, 9] for both): no region contains it, and B's
        // nearest point (9.25, 9) is much nearer than A's (6, 9).
        let q = [9.0, 12.0];
        assert!((0..model.set_count()).all(|i| !model.covers(i, &q)));
        let stateless = model.synthesize(&q).unwrap();
        assert_ne!(stateless.set, Some(a));
        for frame in 0..3 {
            let s = session.synthesize(&q).unwrap();
            assert_eq!(s.set, Some(a), "frame {frame}");
            assert!(s.clamp_distance > stateless.clamp_distance + 1.0);
        }
        let s = session.synthesize(&q).unwrap();
        assert_eq!(s.set, stateless.set);
        assert_eq!(s.param_used, stateless.param_used);
        let last = session.events().last().copied().unwrap();
        assert_eq!((last.from, last.reason), (Some(a), TransitionReason::Jump));
        // And it stays there: the nearest set is kept, no further transition.
        session.synthesize(&q).unwrap();
        assert_eq!(session.events().last().copied(), Some(last));
    }

    #[test]
    fn an_answer_lagging_farther_than_the_lag_bound_jumps_at_once() {
        let model = model();
        let spacing = model.spacing();
        assert!(spacing > 0.0 && spacing < 2.0, "{spacing}");
        // The patience alone would keep A for ever; clamped into A by 2 (x₀ = 8 → 6), far
        // more than a spacing, the session leaves at once for B, which contains the query.
        let mut session = Session::new(&model).with_patience(u32::MAX);
        assert_eq!(session.lag(), DEFAULT_LAG);
        let a = session.synthesize(&[2.0, 5.0]).unwrap().set.unwrap();
        let s = session.synthesize(&[8.0, 5.0]).unwrap();
        assert_ne!(s.set, Some(a));
        assert!(!s.clamped);
        assert_eq!(
            session.events().last().unwrap().reason,
            TransitionReason::Jump
        );
        // With a bound above the lag, A keeps it, clamped.
        let mut patient = Session::new(&model)
            .with_patience(u32::MAX)
            .with_lag(3.0 / spacing);
        patient.synthesize(&[2.0, 5.0]).unwrap();
        let s = patient.synthesize(&[8.0, 5.0]).unwrap();
        assert_eq!(s.set, Some(a));
        assert!(s.clamped && (s.clamp_distance - 2.0).abs() < 1e-9);
        // NaN and negative bounds are the two ends.
        assert_eq!(Session::new(&model).with_lag(f64::NAN).lag(), f64::INFINITY);
        assert_eq!(Session::new(&model).with_lag(-1.0).lag(), 0.0);
    }

    #[test]
    fn reset_starts_afresh() {
        let model = model();
        let mut session = Session::new(&model);
        let a = session.synthesize(&[2.0, 5.0]).unwrap().set.unwrap();
        session.reset();
        let b = session.synthesize(&[8.0, 5.0]).unwrap().set.unwrap();
        assert_ne!(a, b);
        let events = session.take_events();
        assert_eq!(events.len(), 2);
        assert_eq!(
            events[1],
            Transition {
                frame: 1,
                from: None,
                to: b,
                reason: TransitionReason::Initial
            }
        );
        assert!(session.events().is_empty());
    }

    #[test]
    fn a_bad_query_leaves_the_session_unchanged() {
        let model = model();
        let mut session = Session::new(&model);
        session.synthesize(&[2.0, 5.0]).unwrap();
        assert!(session.synthesize(&[f64::INFINITY, 5.0]).is_err());
        assert_eq!(session.events().len(), 1);
        assert!(session.synthesize(&[2.0, 5.0]).is_ok());
    }
}
