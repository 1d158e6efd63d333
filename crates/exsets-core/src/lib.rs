//! Example-based image synthesis of articulated figures, after Darrell, *Example Based Image
//! Synthesis of Articulated Figures* (NIPS 1998).
//!
//! Examples pair a parameter `x` (say, the hand position of an arm) with an appearance (a contour
//! and an optional image). An RBF network interpolates appearance over parameters; because one
//! global network blends physically incompatible examples (elbow up with elbow down), exsets groups
//! the examples into *example sets* that are each well interpolated from the examples on their
//! convex hull, and answers every query from one set only.
//!
//! The interpolation at the heart of it is an RBF network; here one with the paper's linear
//! kernel and an affine tail, fitted to four 2-D parameters with 2-D appearances:
//!
//! ```
//! use exsets_core::{Kernel, Rbf, RbfParams, Tail};
//!
//! let params = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
//! let appearance = [[0.0, 1.0], [2.0, 1.0], [0.0, 3.0], [2.5, 3.5]];
//! let rbf = Rbf::fit(&RbfParams::new(Kernel::Linear).with_tail(Tail::Affine), &params, &appearance)?;
//!
//! // It reproduces the examples…
//! let y = rbf.eval(&[1.0, 0.0])?;
//! assert!((y[0] - 2.0).abs() < 1e-12 && (y[1] - 1.0).abs() < 1e-12);
//! // …and blends them in between.
//! let mid = rbf.eval(&[0.5, 0.5])?;
//! assert!(mid[0] > 0.0 && mid[0] < 2.5);
//! # Ok::<(), exsets_core::RbfError>(())
//! ```
//!
//! Dependencies point one way: this crate knows nothing of the arm simulator, the viewer or files
//! on disk beyond its own model format.

mod example;
mod hull;
mod rbf;
mod select;
mod sets;
mod synth;
#[cfg(test)]
mod testutil;
mod warp;

pub use example::{DataError, Example, ExampleSeq};
pub use hull::{Hull, HullError, Region, SupportRegion, Tolerance};
pub use rbf::{
    CardinalRbf, Kernel, Rbf, RbfError, RbfParams, SolveMethod, Solver, Tail, ValidRbfParams,
};
pub use select::{
    DEFAULT_PATIENCE, GlobalRbf, LocalRbf, Reason, SelectError, Session, SetModel, Synthesis,
    Synthesizer, Transition,
};
pub use sets::{
    Centres, ExampleSet, LearnDiagnostics, LearnParams, LearnReport, LearnedSets, Learner, Pushed,
    Seeds, SetError, SetSummary, ValidLearnParams, ValidityMode, learn_trajectory, learn_unordered,
};
pub use synth::{GlobalImageRbf, ImageModel, ImageOptions, ImageSynthesis, SynthError};
pub use warp::{
    BlendWarper, CanonicalFrame, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage,
    WarpError, WarpStats, Warper, blend_warp, warp,
};
