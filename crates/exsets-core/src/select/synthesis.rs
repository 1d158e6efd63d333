//! The answer to one query, and the interface every synthesizer shares.

use glam::DVec2;

use super::error::SelectError;

/// The answer to one query, written into caller-owned buffers so steady-state queries do not
/// allocate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Synthesis {
    /// The synthesized contour.
    pub shape: Vec<DVec2>,
    /// The parameter actually used: the query, or its clamped version.
    pub param_used: Vec<f64>,
    /// The set that answered, or the one chosen for the query where
    /// [`Synthesis::from_nearest`] (`None` for the baselines, which have no sets).
    pub set: Option<usize>,
    /// Whether the query lay outside every valid region and was clamped. A query outside
    /// every region that a set answers where it is, because the figure there keeps what every
    /// example keeps ([`crate::SetModel`]), is not clamped.
    pub clamped: bool,
    /// Whether, outside its set's region (in its margin, or beyond every margin), the answer
    /// came from a network on the examples around the one nearest the query, of every set,
    /// rather than from [`Synthesis::set`]'s own, because the figure that network draws keeps
    /// what every example keeps ([`crate::SetModel`]): it interpolates between the examples
    /// around the query, where a set's network, past its examples, extrapolates from its own,
    /// and between passes of a trajectory that belong to different sets. Stateless queries
    /// only: a [`crate::Session`] keeps to its set. An [`crate::ImageModel`] blends those
    /// examples' textures for it.
    pub from_nearest: bool,
    /// Distance from the query to [`Synthesis::param_used`] (0 when not clamped).
    pub clamp_distance: f64,
    /// How far [`Synthesis::shape`] may be off the figure at [`Synthesis::param_used`], in
    /// the contour's units (RMS over points, as `ε`): the answering (or chosen) set's
    /// [`crate::sets::ErrorBound`]. `None` for the baselines, which estimate none.
    pub bound: Option<f64>,
}

impl Synthesis {
    /// A buffer for `points` contour points and `dim`-dimensional parameters.
    #[must_use]
    pub fn with_sizes(points: usize, dim: usize) -> Self {
        Self {
            shape: vec![DVec2::ZERO; points],
            param_used: vec![0.0; dim],
            ..Self::default()
        }
    }

    /// Resizes the buffers (no allocation when they already fit).
    pub(crate) fn prepare(&mut self, points: usize, dim: usize) {
        self.shape.resize(points, DVec2::ZERO);
        self.param_used.resize(dim, 0.0);
    }

    /// Marks the contour in [`Synthesis::shape`] as set `set`'s answer at query `x` itself,
    /// outside its region, with its `bound` there (from the nearest examples' network when
    /// `from_nearest`).
    pub(crate) fn answered_at_query(
        &mut self,
        x: &[f64],
        set: usize,
        bound: f64,
        from_nearest: bool,
    ) {
        self.param_used.copy_from_slice(x);
        self.set = Some(set);
        self.clamped = false;
        self.from_nearest = from_nearest;
        self.clamp_distance = 0.0;
        self.bound = Some(bound);
    }

    /// The contour as a flat `[x0, y0, x1, y1, …]` slice.
    pub(crate) fn shape_flat_mut(&mut self) -> &mut [f64] {
        bytemuck::cast_slice_mut(self.shape.as_mut_slice())
    }
}

/// Anything that synthesizes a contour at a parameter: example sets and the baselines.
pub trait Synthesizer {
    /// A short name for reports ("example sets", "global RBF", …).
    fn name(&self) -> String;

    /// Parameter dimension.
    fn param_dim(&self) -> usize;

    /// Points per contour.
    fn shape_len(&self) -> usize;

    /// Synthesizes at `x` into `out`.
    ///
    /// # Errors
    /// A query of the wrong dimension or with non-finite values.
    fn synthesize_into(&self, x: &[f64], out: &mut Synthesis) -> Result<(), SelectError>;

    /// Allocating convenience for [`Synthesizer::synthesize_into`].
    ///
    /// # Errors
    /// As [`Synthesizer::synthesize_into`].
    fn synthesize(&self, x: &[f64]) -> Result<Synthesis, SelectError> {
        let mut out = Synthesis::with_sizes(self.shape_len(), self.param_dim());
        self.synthesize_into(x, &mut out)?;
        Ok(out)
    }
}
