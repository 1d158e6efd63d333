//! Coupled shape and texture image synthesis (paper §2, Fig. 3).
//!
//! An image is `[Σ_i b_i(x) t_i] ∘ s(x)`: the canonical textures `t_i` of the examples,
//! blended with the cardinal RBF weights `b(x)` of the set that answers `x`, warped by the
//! shape `s(x)` that set's shape network interpolates.
//!
//! * [`ImageModel`] answers queries from example sets: one [`crate::CanonicalMesh`] of the
//!   canonical example's silhouette, canonical textures of only the examples some set
//!   interpolates from, and per set a [`crate::CardinalRbf`] on its centres.
//! * [`GlobalImageRbf`] is the single-network baseline: shape from [`crate::GlobalRbf`],
//!   textures blended with the cardinal weights of one network over every example.
//! * [`ImageSynthesis`] holds the answer and the scratch that makes repeated queries
//!   allocation-free.

mod baseline;
mod canonical;
mod error;
#[cfg(test)]
mod fixture;
mod model;
mod occlusion;
mod options;
mod output;
mod part;

pub use baseline::GlobalImageRbf;
pub use error::SynthError;
pub use model::ImageModel;
pub use options::{DEFAULT_TEXELS_PER_PX, ImageOptions};
pub use output::ImageSynthesis;
pub use part::ImagePart;
