//! [`ViewerState`]: what the viewer shows, computed from the dragged hand position.

use std::collections::VecDeque;
use std::sync::Arc;

use armsim::{ArmError, Preset, Scene, WalkSpec};
use exsets_core::{
    ExampleSeq, GlobalRbf, LearnParams, LearnedSets, SelectError, Session, SetError, SetModel,
    Synthesis, Synthesizer, Transition, learn_trajectory,
};
use glam::DVec2;

/// Transitions kept in the viewer's log (older ones are dropped).
pub const LOG_CAPACITY: usize = 256;

/// What can go wrong in the viewer's state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ViewerError {
    /// The arm world refused (a trajectory or a validity query).
    #[error("arm world: {0}")]
    Arm(#[from] ArmError),
    /// Learning failed.
    #[error("learning: {0}")]
    Learn(#[from] SetError),
    /// The model could not be built or queried.
    #[error("model: {0}")]
    Select(#[from] SelectError),
    /// A hand position that is not finite.
    #[error("hand position ({x}, {y}) is not finite")]
    NonFiniteHand {
        /// x, pixels.
        x: f64,
        /// y, pixels.
        y: f64,
    },
}

/// Everything shown for one query.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The dragged hand position, pixels.
    pub hand: DVec2,
    /// The example sets' answer (set, parameter used, clamping, contour).
    pub synthesis: Synthesis,
    /// Validity error of the sets' contour, in upper-arm lengths.
    pub validity_error: f64,
    /// Whether the sets' contour is a physically valid arm.
    pub valid: bool,
    /// The single global network's contour at the same query.
    pub global_shape: Vec<DVec2>,
    /// Validity error of the global network's contour, in upper-arm lengths.
    pub global_validity_error: f64,
    /// The true arm's contour, when the hand position is reachable.
    pub truth: Option<Vec<DVec2>>,
}

/// The viewer's state: scene, examples, model, session, baseline, current frame and log.
#[derive(Debug)]
pub struct ViewerState {
    scene: Scene,
    examples: ExampleSeq,
    learned: LearnedSets,
    session: Session<Arc<SetModel>>,
    global: GlobalRbf,
    frame: Option<Frame>,
    log: VecDeque<Transition>,
}

impl ViewerState {
    /// Learns a model on a `samples`-long realistic walk of `preset` (seeded), with the
    /// single global network beside it for comparison.
    ///
    /// # Errors
    /// Invalid parameters, or a walk on which no set forms.
    pub fn learn(
        preset: Preset,
        params: LearnParams,
        samples: usize,
        seed: u64,
    ) -> Result<Self, ViewerError> {
        let scene = preset.scene();
        let examples = scene
            .random_walk(&WalkSpec {
                samples,
                seed,
                ..WalkSpec::default()
            })?
            .seq;
        let global = GlobalRbf::new(&examples, &params.rbf)?;
        let learned = learn_trajectory(&examples, params)?;
        let model = Arc::new(SetModel::new(&examples, &learned)?);
        Ok(Self {
            scene,
            examples,
            learned,
            session: Session::new(model),
            global,
            frame: None,
            log: VecDeque::with_capacity(LOG_CAPACITY),
        })
    }

    /// Moves the hand to `hand` and recomputes the frame (the session decides the set).
    ///
    /// # Errors
    /// A non-finite position; the state is then unchanged.
    pub fn drag_to(&mut self, hand: DVec2) -> Result<(), ViewerError> {
        if !hand.is_finite() {
            return Err(ViewerError::NonFiniteHand {
                x: hand.x,
                y: hand.y,
            });
        }
        let mut synthesis = self.frame.take().map(|f| f.synthesis).unwrap_or_default();
        let q = [hand.x, hand.y];
        self.session.synthesize_into(&q, &mut synthesis)?;
        for t in self.session.take_events() {
            if self.log.len() == LOG_CAPACITY {
                self.log.pop_front();
            }
            self.log.push_back(t);
        }
        let validity = self.scene.validity(&synthesis.shape)?;
        let global = self.global.synthesize(&q)?;
        let global_validity = self.scene.validity(&global.shape)?;
        self.frame = Some(Frame {
            hand,
            validity_error: validity.rms_upper_arm,
            valid: validity.is_valid,
            synthesis,
            global_shape: global.shape,
            global_validity_error: global_validity.rms_upper_arm,
            truth: self.scene.truth(hand).ok().map(|t| t.contour),
        });
        Ok(())
    }

    /// Moves the hand by `delta` pixels from where it is (keyboard control); from the first
    /// example's position when nothing was dragged yet.
    ///
    /// # Errors
    /// As [`ViewerState::drag_to`].
    pub fn nudge(&mut self, delta: DVec2) -> Result<(), ViewerError> {
        let from = self.frame.as_ref().map_or_else(
            || {
                let p = &self.examples.examples()[0].param;
                DVec2::new(p[0], p[1])
            },
            |f| f.hand,
        );
        self.drag_to(from + delta)
    }

    /// Forgets the active set: the next position is answered as a first query.
    pub fn reset_session(&mut self) {
        self.session.reset();
    }

    /// The current frame, once a position was given.
    #[must_use]
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// The set transitions so far, oldest first (at most [`LOG_CAPACITY`]).
    pub fn transitions(&self) -> impl ExactSizeIterator<Item = &Transition> + DoubleEndedIterator {
        self.log.iter()
    }

    /// The active set.
    #[must_use]
    pub fn active_set(&self) -> Option<usize> {
        self.session.active()
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The examples the model was learned from.
    #[must_use]
    pub fn examples(&self) -> &ExampleSeq {
        &self.examples
    }

    /// The learned sets (members, regions, adjacency).
    #[must_use]
    pub fn learned(&self) -> &LearnedSets {
        &self.learned
    }

    /// The model answering queries.
    #[must_use]
    pub fn model(&self) -> &SetModel {
        self.session.model()
    }
}

#[cfg(test)]
mod tests {
    use exsets_core::Reason;

    use super::*;

    fn viewer() -> ViewerState {
        ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 1500, 1).unwrap()
    }

    #[test]
    fn dragging_along_the_examples_hands_over_between_adjacent_sets() {
        let mut v = viewer();
        let path: Vec<DVec2> = v
            .examples()
            .examples()
            .iter()
            .take(600)
            .map(|e| DVec2::new(e.param[0], e.param[1]))
            .collect();
        let mut elbows = std::collections::BTreeSet::new();
        let (mut invalid, mut global_invalid) = (0, 0);
        for &hand in &path {
            v.drag_to(hand).unwrap();
            let f = v.frame().unwrap();
            invalid += usize::from(!f.valid);
            global_invalid += usize::from(f.global_validity_error > 0.02);
            elbows.insert(format!("{:?}", v.scene().truth(hand).unwrap().elbow));
        }
        assert_eq!(elbows.len(), 2, "the path crosses the elbow boundary");
        assert!(
            invalid * 50 <= path.len(),
            "{invalid} invalid frames of {}",
            path.len()
        );
        assert!(global_invalid >= invalid, "{global_invalid} vs {invalid}");
        let log: Vec<Transition> = v.transitions().copied().collect();
        assert!(log.len() > 2);
        assert_eq!(log[0].reason, Reason::Initial);
        // Only a jump (after the patience ran out) may leave the adjacency graph.
        for t in log[1..].iter().filter(|t| t.reason != Reason::Jump) {
            assert!(v.model().adjacent(t.from.unwrap()).contains(&t.to), "{t:?}");
        }
        let jumps = log.iter().filter(|t| t.reason == Reason::Jump).count();
        assert!(
            jumps * 4 <= log.len(),
            "{jumps} jumps in {} transitions",
            log.len()
        );
    }

    #[test]
    fn a_far_drag_is_clamped_and_the_global_network_is_shown_beside() {
        let mut v = viewer();
        v.drag_to(DVec2::new(250.0, 10.0)).unwrap();
        let f = v.frame().unwrap().clone();
        assert!(f.synthesis.clamped && f.synthesis.clamp_distance > 0.0);
        assert_eq!(f.global_shape.len(), f.synthesis.shape.len());
        v.nudge(DVec2::new(-1.0, 0.0)).unwrap();
        assert_eq!(v.frame().unwrap().hand, DVec2::new(249.0, 10.0));
        assert!(matches!(
            v.drag_to(DVec2::new(f64::NAN, 0.0)),
            Err(ViewerError::NonFiniteHand { .. })
        ));
        assert_eq!(v.frame().unwrap().hand, DVec2::new(249.0, 10.0));
        v.reset_session();
        assert_eq!(v.active_set(), None);
    }

    #[test]
    fn learning_errors_are_reported() {
        assert!(matches!(
            ViewerState::learn(Preset::Paper, LearnParams::new(-1.0), 100, 1),
            Err(ViewerError::Learn(SetError::Epsilon(_)))
        ));
    }
}
