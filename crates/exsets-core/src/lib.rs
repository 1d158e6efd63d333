//! Example-based image synthesis of articulated figures, after Darrell, *Example Based Image
//! Synthesis of Articulated Figures* (NIPS 1998).
//!
//! Examples pair a parameter `x` (say, the hand position of an arm) with an appearance (a contour
//! and an optional image). An RBF network interpolates appearance over parameters; because one
//! global network blends physically incompatible examples (elbow up with elbow down), exsets groups
//! the examples into *example sets* that are each well interpolated from the examples on their
//! convex hull, and answers every query from one set only.
//!
//! From examples to an image: learn example sets from a trajectory, answer queries from one
//! set at a time, and render the set's blend of its examples' textures warped to its shape:
//!
//! ```
//! use exsets_core::{Example, ExampleSeq, ImageModel, ImageOptions, LearnParams, SetModel};
//! use exsets_core::{Synthesizer, learn_trajectory};
//! use glam::DVec2;
//! use image::{Rgba, RgbaImage};
//!
//! // A figure of 4 contour points (pixels) whose appearance jumps across x₀ = 5: it mirrors,
//! // and turns from red to blue. Its examples follow a serpentine trajectory over
//! // [0, 10] × [0, 4], each with its picture.
//! let figure = |x: f64, y: f64| -> Vec<DVec2> {
//!     let flip = if x < 5.0 { 1.0 } else { -1.0 };
//!     (0..4)
//!         .map(|k| {
//!             let a = f64::from(k) * std::f64::consts::FRAC_PI_2;
//!             DVec2::new(10.0 + 10.0 * x + flip * 8.0 * a.cos(), 10.0 + 10.0 * y + 8.0 * a.sin())
//!         })
//!         .collect()
//! };
//! let colour = |x: f64| if x < 5.0 { [200, 0, 0, 255] } else { [0, 0, 200, 255] };
//! let mut examples = Vec::new();
//! for i in 0..=20 {
//!     for j in 0..=8 {
//!         let j = if i % 2 == 0 { j } else { 8 - j };
//!         let (x, y) = (0.5 * f64::from(i) + 0.01, 0.5 * f64::from(j));
//!         let picture = RgbaImage::from_pixel(128, 64, Rgba(colour(x)));
//!         examples.push(Example::new(vec![x, y], figure(x, y)).with_image(picture));
//!     }
//! }
//! let examples = ExampleSeq::new(examples)?;
//!
//! // ε is in contour units: the RMS distance between corresponding points, here pixels.
//! let learned = learn_trajectory(&examples, LearnParams::new(1.0))?;
//! assert!(learned.sets().len() >= 2);
//! let model = SetModel::new(&examples, &learned)?;
//!
//! // Inside a set: its own figure, never a blend of the two sides.
//! let out = model.synthesize(&[2.3, 1.7])?;
//! assert!(!out.clamped);
//! assert!(out.shape.iter().zip(figure(2.3, 1.7)).all(|(p, q)| p.distance(q) < 1e-6));
//! // Every answer says how far it may be off, estimated from the set's own examples.
//! let bound = out.bound.expect("a set's answer has an error bound");
//! assert!(bound.is_finite() && bound >= 0.0);
//! // Far outside every set: clamped to the nearest valid parameter, never extrapolated.
//! let out = model.synthesize(&[2.0, 9.0])?;
//! assert!(out.clamped && (out.param_used[1] - 4.0).abs() < 1e-9);
//!
//! // Images: the same sets, each blending its examples' textures and warping the blend to the
//! // shape it interpolates. The figure at (2.3, 1.7) is centred on pixel (33, 27).
//! let images = ImageModel::from_set_model(model, &examples, &learned, ImageOptions::new())?;
//! let out = images.synthesize(&[2.3, 1.7])?;
//! assert_eq!(out.image().and_then(|i| i.get(33, 27)), Some(colour(2.3)));
//!
//! // Frame after frame, a session keeps its set while the query stays inside it.
//! let mut session = images.session();
//! for x in [2.3, 2.5, 2.7, 2.9] {
//!     session.synthesize(&[x, 1.7])?;
//! }
//! assert_eq!(session.events().len(), 1); // the first frame's choice, and no change since
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Where things are
//!
//! The crate root holds the pipeline: examples ([`ExampleSeq`]), learning
//! ([`learn_trajectory`], [`LearnParams`], [`LearnedSets`]), the model ([`SetModel`]), sessions
//! ([`Session`]), the image model ([`ImageModel`], [`ImageSession`]) and their errors. The
//! building blocks live in modules:
//!
//! * [`rbf`]: RBF networks, their kernels, tails and solvers;
//! * [`region`]: convex hulls and the support and validated regions of sets;
//! * [`warp`]: canonical meshes and textures, blending and warping;
//! * [`outline`]: contours from silhouettes: a mask's outer boundary, and many frames'
//!   boundaries resampled in correspondence;
//! * [`baseline`]: one global network (shapes and images) and a local network, to compare
//!   against;
//! * [`sets`], [`select`] and [`synth`]: the details of learning (incremental learning, set
//!   summaries, seeds), of selection and of image synthesis;
//! * [`rng`]: the small deterministic generator the tests, benches and simulations share.
//!
//! Dependencies point one way: this crate knows nothing of the arm simulator, the viewer or files
//! on disk beyond its own model format.
// Every dependency in Cargo.toml is used (a test build also sees the dev-dependencies,
// which each test target uses only in part, so the check is off there).
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

pub mod baseline;
mod example;
pub mod outline;
pub mod rbf;
pub mod region;
pub mod rng;
pub mod select;
pub mod sets;
pub mod synth;
#[cfg(test)]
mod testutil;
pub mod warp;

pub use example::{DataError, Example, ExampleSeq};
pub use select::{
    SelectError, Session, SetModel, Synthesis, Synthesizer, Transition, TransitionReason,
};
pub use sets::{LearnParams, LearnedSets, RegionRule, SetError, learn_trajectory, learn_unordered};
pub use synth::{ImageModel, ImageOptions, ImageSession, ImageSynthesis, SynthError};
