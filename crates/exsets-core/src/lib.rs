//! Example-based image synthesis of articulated figures, after Darrell, *Example Based Image
//! Synthesis of Articulated Figures* (NIPS 1998).
//!
//! Examples pair a parameter `x` (say, the hand position of an arm) with an appearance (a contour
//! and an optional image). An RBF network interpolates appearance over parameters; because one
//! global network blends physically incompatible examples (elbow up with elbow down), exsets groups
//! the examples into *example sets* that are each well interpolated from the examples on their
//! convex hull, and answers every query from one set only.
//!
//! Learn example sets from a trajectory, then answer queries from one set at a time:
//!
//! ```
//! use exsets_core::{Example, ExampleSeq, LearnParams, SetModel, Synthesizer, learn_trajectory};
//! use glam::DVec2;
//!
//! // A figure of 4 contour points whose appearance jumps (it mirrors) across x₀ = 5, sampled
//! // along a serpentine trajectory over [0, 10] × [0, 4].
//! let figure = |x: f64, y: f64| -> Vec<DVec2> {
//!     let flip = if x < 5.0 { 1.0 } else { -1.0 };
//!     (0..4)
//!         .map(|k| {
//!             let a = f64::from(k) * std::f64::consts::FRAC_PI_2;
//!             DVec2::new(x + flip * 2.0 * a.cos(), y + 2.0 * a.sin())
//!         })
//!         .collect()
//! };
//! let mut examples = Vec::new();
//! for i in 0..=20 {
//!     for j in 0..=8 {
//!         let j = if i % 2 == 0 { j } else { 8 - j };
//!         let (x, y) = (0.5 * f64::from(i) + 0.01, 0.5 * f64::from(j));
//!         examples.push(Example::new(vec![x, y], figure(x, y)));
//!     }
//! }
//! let examples = ExampleSeq::new(examples)?;
//!
//! // ε is in contour units: the RMS distance between corresponding points.
//! let learned = learn_trajectory(&examples, LearnParams::new(0.1))?;
//! assert!(learned.sets().len() >= 2);
//! let model = SetModel::new(&examples, &learned)?;
//!
//! // Inside a set: its own figure, never a blend of the two sides.
//! let out = model.synthesize(&[2.3, 1.7])?;
//! assert!(!out.clamped);
//! assert!(out.shape.iter().zip(figure(2.3, 1.7)).all(|(p, q)| p.distance(q) < 1e-6));
//! // Outside every set: clamped to the nearest valid parameter, never extrapolated.
//! let out = model.synthesize(&[2.0, 9.0])?;
//! assert!(out.clamped && (out.param_used[1] - 4.0).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Dependencies point one way: this crate knows nothing of the arm simulator, the viewer or files
//! on disk beyond its own model format.

mod example;
mod hull;
mod rbf;
pub mod rng;
mod select;
mod sets;
mod synth;
#[cfg(test)]
mod testutil;
mod warp;

pub use example::{DataError, Example, ExampleSeq, MIN_PART_POINTS};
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
pub use synth::{
    DEFAULT_TEXELS_PER_PX, GlobalImageRbf, ImageModel, ImageOptions, ImagePart, ImageSynthesis,
    SynthError,
};
pub use warp::{
    BlendWarper, CanonicalFrame, CanonicalMesh, CanonicalTexture, MAX_TEXELS_PER_PX, MeshOptions,
    PremulImage, WarpError, WarpStats, Warper, blend_warp, warp,
};
