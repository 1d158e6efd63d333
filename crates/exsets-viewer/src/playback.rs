//! [`Playback`]: moving the hand along a path, a few points per frame.

use armsim::{LissajousSpec, WalkSpec};

use crate::state::ViewerState;

/// Which path playback follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PathKind {
    /// A fresh walk the model never saw (another seed than the examples').
    #[default]
    HeldOut,
    /// The examples' own trajectory, in order.
    Training,
    /// A Lissajous figure across the workspace.
    Lissajous,
}

impl PathKind {
    /// Every path, in the order the panel lists them.
    pub const ALL: [Self; 3] = [Self::HeldOut, Self::Training, Self::Lissajous];

    /// The paths `state` can play: every path over armsim's arm, the examples' own for a
    /// figure of its own (the others walk armsim's scene).
    #[must_use]
    pub fn available(state: &ViewerState) -> &'static [Self] {
        if state.scene().is_some() {
            &Self::ALL
        } else {
            &[Self::Training]
        }
    }

    /// The path's name in the panel.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::HeldOut => "held-out walk",
            Self::Training => "training trajectory",
            Self::Lissajous => "lissajous sweep",
        }
    }
}

/// Seed offset of the held-out walk from the examples' walk.
const HELD_OUT_SEED: u64 = 1_000_003;
/// Points of the held-out walk and the Lissajous sweep.
const PATH_POINTS: usize = 2000;

/// Playback of a hand path: which path, whether it plays, how fast, and where it is.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Playback {
    /// The path played.
    pub kind: PathKind,
    /// Whether the hand moves along the path every frame.
    pub playing: bool,
    /// Path points advanced per frame (0 means the default of 1).
    pub speed: usize,
    /// Index of the next point.
    pub position: usize,
    /// The path's parameters, made when first played.
    points: Vec<Vec<f64>>,
    points_kind: Option<PathKind>,
}

impl Playback {
    /// The next parameter, advancing by [`Self::speed`] points (wrapping at the end); `None`
    /// when the path is empty (or not one `state` can play).
    pub fn advance(&mut self, state: &ViewerState) -> Option<Vec<f64>> {
        if self.points_kind != Some(self.kind) {
            self.points = path_points(self.kind, state);
            self.points_kind = Some(self.kind);
            self.position = 0;
        }
        let n = self.points.len();
        if n == 0 {
            return None;
        }
        let p = self.points[self.position % n].clone();
        self.position = (self.position % n + self.speed.max(1)) % n;
        Some(p)
    }

    /// Length of the current path, once made (0 before).
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether no path was made yet (or it is empty).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Drops the path, so it is made again for the next model (a new scene, say).
    pub fn forget_path(&mut self) {
        self.points.clear();
        self.points_kind = None;
    }
}

/// The parameters of `kind` in `state` (hand positions in armsim's scene); empty if the scene
/// refuses the path, or for a path over armsim's scene and a figure of its own.
fn path_points(kind: PathKind, state: &ViewerState) -> Vec<Vec<f64>> {
    let params = |t: armsim::Trajectory| -> Vec<Vec<f64>> {
        t.seq.examples().iter().map(|e| e.param.clone()).collect()
    };
    let training = || {
        state
            .examples()
            .examples()
            .iter()
            .map(|e| e.param.clone())
            .collect()
    };
    match (kind, state.scene()) {
        (PathKind::Training, _) => training(),
        (PathKind::HeldOut, Some(scene)) => scene
            .random_walk(&WalkSpec {
                samples: PATH_POINTS,
                seed: state.config().seed.wrapping_add(HELD_OUT_SEED),
                ..WalkSpec::default()
            })
            .map(params)
            .unwrap_or_default(),
        (PathKind::Lissajous, Some(scene)) => scene
            .lissajous(&LissajousSpec {
                samples: PATH_POINTS,
                ..LissajousSpec::default()
            })
            .map(params)
            .unwrap_or_default(),
        (_, None) => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use armsim::Preset;
    use exsets_core::LearnParams;

    use super::*;

    #[test]
    fn playback_walks_each_path_and_wraps() {
        let state = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 300, 1).unwrap();
        let mut p = Playback {
            kind: PathKind::Training,
            speed: 7,
            ..Playback::default()
        };
        let first = p.advance(&state).unwrap();
        assert_eq!(first, state.examples().examples()[0].param);
        assert_eq!(p.len(), state.examples().len());
        let second = p.advance(&state).unwrap();
        assert_eq!(second, state.examples().examples()[7].param);
        for _ in 0..p.len() {
            assert!(p.position < p.len());
            p.advance(&state).unwrap();
        }
        for kind in [PathKind::HeldOut, PathKind::Lissajous] {
            p.kind = kind;
            p.advance(&state).unwrap();
            assert_eq!(p.position, 7, "{kind:?} starts over");
            assert!(p.len() > 100, "{kind:?}: {} points", p.len());
        }
        p.forget_path();
        assert!(p.is_empty());
    }
}
