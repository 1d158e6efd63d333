//! Example-based image synthesis of articulated figures, after Darrell, *Example Based Image
//! Synthesis of Articulated Figures* (NIPS 1998).
//!
//! Examples pair a parameter `x` (say, the hand position of an arm) with an appearance (a contour
//! and an optional image). An RBF network interpolates appearance over parameters; because one
//! global network blends physically incompatible examples (elbow up with elbow down), exsets groups
//! the examples into *example sets* that are each well interpolated from the examples on their
//! convex hull, and answers every query from one set only.
//!
//! Dependencies point one way: this crate knows nothing of the arm simulator, the viewer or files
//! on disk beyond its own model format.

mod example;
mod warp;

pub use example::{DataError, Example, ExampleSeq};
pub use warp::{
    CanonicalFrame, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, Synthesizer,
    WarpError, WarpStats, Warper, synthesize, warp,
};
