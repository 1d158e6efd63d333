//! Query-time synthesis (paper §4): one set per query, clamping instead of extrapolation,
//! temporal consistency across frames, and the baselines the paper compares against.

mod baseline;
mod error;
mod model;
mod session;
mod synthesis;

pub use baseline::{GlobalRbf, LocalRbf};
pub use error::SelectError;
pub(crate) use error::check_query;
pub use model::SetModel;
pub use session::{DEFAULT_PATIENCE, Reason, Session, Transition};
pub use synthesis::{Synthesis, Synthesizer};
