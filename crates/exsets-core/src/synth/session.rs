//! [`ImageSession`]: an image model's answers frame after frame.

use std::borrow::Borrow;
use std::sync::Arc;

use super::{ImageModel, ImageSynthesis, SynthError};
use crate::select::{Session, SetModel, Transition};

/// Frame-after-frame image synthesis on one [`ImageModel`]: a [`Session`] on the model's own
/// set model chooses the set (temporal consistency, adjacent sets first, clamping), and the
/// image model renders that set's shape and texture blend.
///
/// `M` is how the session holds its model: `&ImageModel` ([`ImageModel::session`]) or an
/// owning handle such as `Arc<ImageModel>` for a session that lives beside its model. The
/// set session is built from the image model's own set model, so the two cannot disagree.
#[derive(Debug, Clone)]
pub struct ImageSession<M> {
    model: M,
    shapes: Session<Arc<SetModel>>,
}

impl<M: Borrow<ImageModel>> ImageSession<M> {
    /// A session with no active set, on `model`.
    #[must_use]
    pub fn new(model: M) -> Self {
        let shapes = Session::new(Arc::clone(model.borrow().set_model()));
        Self { model, shapes }
    }

    /// Sets the patience of the set session ([`Session::with_patience`]).
    #[must_use]
    pub fn with_patience(mut self, frames: u32) -> Self {
        self.shapes = self.shapes.with_patience(frames);
        self
    }

    /// Sets the lag bound of the set session ([`Session::with_lag`]).
    #[must_use]
    pub fn with_lag(mut self, spacings: f64) -> Self {
        self.shapes = self.shapes.with_lag(spacings);
        self
    }

    /// The image model the session answers from.
    #[must_use]
    pub fn model(&self) -> &ImageModel {
        self.model.borrow()
    }

    /// The set session that chooses the sets: its active set, patience and transitions.
    #[must_use]
    pub fn shapes(&self) -> &Session<Arc<SetModel>> {
        &self.shapes
    }

    /// The active set, if a query was answered since the start or the last reset.
    #[must_use]
    pub fn active(&self) -> Option<usize> {
        self.shapes.active()
    }

    /// Every change of set so far, oldest first.
    #[must_use]
    pub fn events(&self) -> &[Transition] {
        self.shapes.events()
    }

    /// Takes the recorded changes, leaving the log empty.
    pub fn take_events(&mut self) -> Vec<Transition> {
        self.shapes.take_events()
    }

    /// Forgets the active set (the log is kept); the next query starts afresh.
    pub fn reset(&mut self) {
        self.shapes.reset();
    }

    /// Answers the next query of the sequence: the set session's set and shape, rendered.
    ///
    /// # Errors
    /// As [`Session::synthesize_into`] (the session is then unchanged) and
    /// [`ImageModel::synthesize_into`].
    pub fn synthesize_into(
        &mut self,
        x: &[f64],
        out: &mut ImageSynthesis,
    ) -> Result<(), SynthError> {
        self.shapes.synthesize_into(x, &mut out.shape)?;
        self.model.borrow().render(out)
    }

    /// Allocating convenience for [`Self::synthesize_into`].
    ///
    /// # Errors
    /// As [`Self::synthesize_into`].
    pub fn synthesize(&mut self, x: &[f64]) -> Result<ImageSynthesis, SynthError> {
        let mut out = ImageSynthesis::new();
        self.synthesize_into(x, &mut out)?;
        Ok(out)
    }
}
