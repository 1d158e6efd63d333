//! Radial basis function networks (Darrell 1998, §2): `ŷ(x) = Σ_i c_i f(|x − x_i|) + p(x)`,
//! fitted by `C = D R⁺`, and their cardinal weights.
//!
//! * [`RbfParams`] — kernel, polynomial tail, smoothing, solver; checked once by
//!   [`RbfParams::check`].
//! * [`Rbf`] — a fitted network over centres of any dimension and outputs of any width.
//! * [`CardinalRbf`] — the weights `b(x)` with `ŷ(x) = Σ b_i(x) y_i`, fitted on centres alone.
//!
//! Definitions follow `scipy.interpolate.RBFInterpolator` (kernels, `epsilon`, `smoothing`,
//! `degree` −1/0/1 as [`Tail`]), and the tests check parity with it to 1e-9.

mod basis;
mod cardinal;
mod error;
mod kernel;
mod network;
mod params;
mod projected;
pub(crate) mod query;
pub(crate) mod simd;
mod solve;

pub use cardinal::CardinalRbf;
pub use error::RbfError;
pub use kernel::{Kernel, Tail};
pub(crate) use network::Bordered;
pub use network::Rbf;
pub use params::{RbfParams, SolveMethod, Solver};
