//! [`BoundMap`]: the error bound over the parameter plane, for the view's bound layer.

use exsets_core::{Synthesis, Synthesizer};
use glam::DVec2;

use crate::state::ViewerState;

/// The centre of cell `(i, j)` of a grid from `lo` of cells of `size`.
fn centre(lo: DVec2, size: DVec2, i: usize, j: usize) -> DVec2 {
    lo + size * DVec2::new(i as f64 + 0.5, j as f64 + 0.5)
}

/// Cells along each side of a [`BoundMap`].
pub const BOUND_MAP_SIDE: usize = 64;

/// The bound of the sets' stateless answer at the centre of each cell of a grid over the
/// plane the view shows (scene pixels for armsim's arm; the first two parameters, at the
/// state's slice, for a figure of its own): where a set's region or margin holds the cell's
/// centre, the bound there; none where the answer would be clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundMap {
    lo: DVec2,
    cell: DVec2,
    /// Row-major, `BOUND_MAP_SIDE²`, row 0 at `lo.y`.
    bounds: Vec<Option<f64>>,
    epsilon: f64,
}

impl BoundMap {
    /// The map of `state`'s model over its view.
    #[must_use]
    pub fn of(state: &ViewerState) -> Self {
        let (lo, hi) = match state.scene() {
            Some(scene) => {
                let (w, h) = scene.size();
                (DVec2::ZERO, DVec2::new(f64::from(w), f64::from(h)))
            }
            None => {
                let plane = state.plane();
                let [x0, x1] = plane.shown(0).unwrap_or([0.0, 1.0]);
                let [y0, y1] = plane.shown(1).unwrap_or([0.0, 1.0]);
                (DVec2::new(x0, y0), DVec2::new(x1, y1))
            }
        };
        let side = BOUND_MAP_SIDE;
        let cell = (hi - lo) / side as f64;
        let model = state.model();
        let mut query: Vec<f64> = [0.0, 0.0]
            .into_iter()
            .chain(state.slice().iter().copied())
            .collect();
        let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
        let mut bounds = Vec::with_capacity(side * side);
        for j in 0..side {
            for i in 0..side {
                let at = centre(lo, cell, i, j);
                (query[0], query[1]) = (at.x, at.y);
                let answered = model.synthesize_into(&query, &mut out).is_ok() && !out.clamped;
                bounds.push(if answered { out.bound } else { None });
            }
        }
        Self {
            lo,
            cell,
            bounds,
            epsilon: state.learned().params().epsilon,
        }
    }

    /// The cells where a set answers unclamped: each one's centre, size and bound.
    pub fn cells(&self) -> impl Iterator<Item = (DVec2, DVec2, f64)> + '_ {
        let side = BOUND_MAP_SIDE;
        self.bounds.iter().enumerate().filter_map(move |(k, b)| {
            b.map(|b| (centre(self.lo, self.cell, k % side, k / side), self.cell, b))
        })
    }

    /// The learning's ε, the unit the layer's colours are scaled by.
    #[must_use]
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }
}

#[cfg(test)]
mod tests {
    use armsim::Preset;
    use exsets_core::LearnParams;

    use super::*;

    #[test]
    fn the_map_holds_the_bound_of_the_answer_wherever_a_set_answers_unclamped() {
        let state = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 600, 1).unwrap();
        let map = state.bound_map();
        let mut cells = 0;
        for (centre, _, bound) in map.cells() {
            let s = state.model().synthesize(&[centre.x, centre.y]).unwrap();
            assert!(!s.clamped, "{centre}");
            assert_eq!(s.bound, Some(bound), "{centre}");
            cells += 1;
        }
        // Some of the scene is answered, not all of it (the obstacle, out of reach).
        assert!(
            cells > 100 && cells < BOUND_MAP_SIDE * BOUND_MAP_SIDE,
            "{cells}"
        );
        assert_eq!(map.epsilon(), 1.0);
    }
}
