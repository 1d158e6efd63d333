//! Moving the query (dragging, going to a parameter, the slice, nudges) and the frame there.

use exsets_core::Synthesizer;
use glam::DVec2;

use super::frame::textured_arm;
use super::{ArmScore, Frame, LOG_CAPACITY, ViewerState, sections_of};
use crate::error::ViewerError;

impl ViewerState {
    /// Moves the dragged point to `hand` (the slice's coordinates kept) and recomputes the
    /// frame (the session decides the set).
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
        // The last frame's buffers are reused.
        let (mut synthesis, mut texture, mut q) = self
            .frame
            .take()
            .map(|f| (f.synthesis, f.texture, f.query))
            .unwrap_or_default();
        q.clear();
        q.extend([hand.x, hand.y].iter().chain(&self.slice));
        self.session.synthesize_into(&q, &mut synthesis)?;
        for t in self.session.take_events() {
            if self.log.len() == LOG_CAPACITY {
                self.log.pop_front();
            }
            self.log.push_back(t);
        }
        let texture = match &self.images {
            Some(images) => {
                let mut t = texture.take().unwrap_or_default();
                textured_arm(images, &synthesis, &mut self.scratch, &mut t)?;
                Some(t)
            }
            None => None,
        };
        let global = self.global.synthesize(&q)?;
        let score = match &self.scene {
            Some(scene) => {
                let sets = scene.validity(&synthesis.shape)?;
                Some(ArmScore {
                    error: sets.rms_upper_arm,
                    valid: sets.is_valid,
                    global_error: scene.validity(&global.shape)?.rms_upper_arm,
                })
            }
            None => None,
        };
        self.serial += 1;
        self.frame = Some(Frame {
            serial: self.serial,
            hand,
            query: q,
            synthesis,
            global_shape: global.shape,
            score,
            truth: self
                .scene
                .as_ref()
                .and_then(|s| s.truth(hand).ok())
                .map(|t| t.contour),
            texture,
        });
        Ok(())
    }

    /// Moves to the whole parameter `param`: the dragged point to its first two coordinates,
    /// the slice to the others.
    ///
    /// # Errors
    /// [`ViewerError::QueryDimension`] for a parameter of another dimension than the
    /// examples', [`ViewerError::NonFiniteQuery`] for a non-finite coordinate; the state is
    /// then unchanged.
    pub fn go_to(&mut self, param: &[f64]) -> Result<(), ViewerError> {
        let dim = self.plane.dim();
        if param.len() != dim {
            return Err(ViewerError::QueryDimension {
                expected: dim,
                got: param.len(),
            });
        }
        if let Some(index) = param.iter().position(|v| !v.is_finite()) {
            return Err(ViewerError::NonFiniteQuery {
                index,
                value: param[index],
            });
        }
        if self.slice[..] == param[2..] {
            return self.drag_to(DVec2::new(param[0], param[1]));
        }
        let slice = std::mem::replace(&mut self.slice, param[2..].to_vec());
        let sections = std::mem::replace(
            &mut self.sections,
            sections_of(&self.learned, &self.plane, &param[2..]),
        );
        let moved = self.drag_to(DVec2::new(param[0], param[1]));
        if moved.is_err() {
            self.slice = slice;
            self.sections = sections;
        } else {
            self.bound_map = std::sync::OnceLock::new();
        }
        moved
    }

    /// Sets coordinate `index` (≥ 2) of the slice to `value` and recomputes the frame at the
    /// same dragged point.
    ///
    /// # Errors
    /// [`ViewerError::NotSliceCoordinate`] for an index that is not a slice coordinate,
    /// [`ViewerError::NonFiniteQuery`] for a non-finite value; the state is then unchanged.
    pub fn set_slice(&mut self, index: usize, value: f64) -> Result<(), ViewerError> {
        let mut param: Vec<f64> = match &self.frame {
            Some(f) => f.query.clone(),
            None => self
                .examples
                .examples()
                .first()
                .map(|e| e.param.clone())
                .unwrap_or_default(),
        };
        if index < 2 || index >= param.len() {
            return Err(ViewerError::NotSliceCoordinate {
                index,
                dim: self.plane.dim(),
            });
        }
        param[index] = value;
        self.go_to(&param)
    }

    /// Moves the dragged point by `delta` steps from where it is (keyboard control): pixels
    /// for armsim's arm, hundredths of the plane's shown range otherwise (down the screen is
    /// +y for the arm, −y on the plane, whose y axis points up). From the first example's
    /// position when nothing was dragged yet.
    ///
    /// # Errors
    /// As [`ViewerState::drag_to`].
    pub fn nudge(&mut self, delta: DVec2) -> Result<(), ViewerError> {
        let from = self
            .frame
            .as_ref()
            .map_or_else(|| self.hands().next().unwrap_or_default(), |f| f.hand);
        let step = match (&self.scene, self.plane.shown(0), self.plane.shown(1)) {
            (None, Some([x0, x1]), Some([y0, y1])) => DVec2::new(x1 - x0, y0 - y1) / 100.0,
            _ => DVec2::ONE,
        };
        self.drag_to(from + delta * step)
    }

    /// Forgets the active set: the next position is answered as a first query.
    pub fn reset_session(&mut self) {
        self.session.reset();
    }
}

#[cfg(test)]
mod tests {
    use armsim::Preset;
    use exsets_core::{LearnParams, Transition, TransitionReason};

    use super::*;

    fn viewer() -> ViewerState {
        ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 1500, 1).unwrap()
    }

    #[test]
    fn dragging_along_the_examples_hands_over_between_adjacent_sets() {
        let mut v = viewer();
        let path: Vec<DVec2> = v.hands().take(600).collect();
        let mut elbows = std::collections::BTreeSet::new();
        let (mut invalid, mut global_invalid) = (0, 0);
        for &hand in &path {
            v.drag_to(hand).unwrap();
            let f = v.frame().unwrap();
            let score = f.score.unwrap();
            invalid += usize::from(!score.valid);
            global_invalid += usize::from(score.global_error > 0.02);
            let truth = v.scene().unwrap().truth(hand).unwrap();
            elbows.insert(format!("{:?}", truth.elbow));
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
        assert_eq!(log[0].reason, TransitionReason::Initial);
        // Only a jump (after the patience or the lag bound) may leave the adjacency graph.
        for t in log[1..]
            .iter()
            .filter(|t| t.reason != TransitionReason::Jump)
        {
            assert!(v.model().adjacent(t.from.unwrap()).contains(&t.to), "{t:?}");
        }
        let jumps = log
            .iter()
            .filter(|t| t.reason == TransitionReason::Jump)
            .count();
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
}
