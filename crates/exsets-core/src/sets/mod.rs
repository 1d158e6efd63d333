//! Example-set learning (paper §3): sets of examples that are well interpolated from the
//! examples on their convex hull in parameter space.
//!
//! # The criterion
//! For a set `s` and a candidate `p`, `E(s, p) = max(E_I(s ∪ {p}), E_E(s, p))`, where
//! `E_I(s)` is the largest error of an interior member (`s − H_x(s)`) predicted by the network
//! fitted on the hull members `H_x(s)` only, and `E_E(s, p)` the error of that network at `p`.
//! `p` joins when `E < ε`.
//!
//! # The error bound
//! Each set's [`ErrorBound`] says how far its network may be off at a parameter, from
//! leave-out residuals of its own examples, one at a time and in runs along the trajectory;
//! validated regions keep only the simplices the examples vouch for by it, and every answer
//! carries it ([`crate::Synthesis::bound`]).
//!
//! # The appearance norm
//! Errors are RMS distances between corresponding contour points, `‖y − ŷ‖₂ / √P` for `P`
//! points: `ε` is in the shape's units (pixels for image contours). Textures are not part of
//! the criterion (the paper learns on contours).

mod bound;
pub(crate) mod constants;
mod error;
mod example_set;
mod incremental;
mod learned;
mod mesh;
mod params;
mod problem;
mod report;
mod trajectory;
mod unordered;
mod validated;

pub use bound::{BOUND_SAFETY, BoundSource, ErrorBound, FLOOR_OF_CEILING, RUN_WIDTHS, bound_power};
pub(crate) use bound::{Near, Neighbourhoods, appearance_diameter, nearest_distance};
pub use error::SetError;
pub use example_set::ExampleSet;
pub use incremental::{Learner, Pushed};
pub use learned::{LearnDiagnostics, LearnedSets, learn_trajectory, learn_unordered};
pub use params::{Centres, LearnParams, RegionRule, Seeds};
pub use report::{LearnReport, SetSummary};
