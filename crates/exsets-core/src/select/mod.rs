//! Query-time synthesis (paper §4): one set per query, clamping instead of extrapolation
//! (except near the examples, where the figure a set, or a network on the examples nearest the
//! query, draws keeps what every example keeps),
//! and temporal consistency across frames. [`crate::SetModel`], [`crate::Session`] and their
//! outputs are re-exported at the crate root; the baselines the paper compares against are in
//! [`crate::baseline`].

mod cells;
mod check;
mod choose;
mod error;
mod model;
mod nearest;
mod session;
mod synthesis;

pub(crate) use crate::region::dist2 as squared_distance;
pub use error::SelectError;
pub(crate) use error::check_query;
pub use model::SetModel;
pub use session::{DEFAULT_LAG, DEFAULT_PATIENCE, Session, Transition, TransitionReason};
pub use synthesis::{Synthesis, Synthesizer};
