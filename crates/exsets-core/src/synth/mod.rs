//! Coupled shape and texture image synthesis (paper §2, Fig. 3).
//!
//! An image is `[Σ_i b_i(x) t_i] ∘ s(x)`: the canonical textures `t_i` of the examples,
//! blended with the cardinal RBF weights `b(x)` of the set that answers `x`, warped by the
//! shape `s(x)` that set's shape network interpolates.
//!
//! * [`ImageModel`] answers queries from example sets: per part of the figure one
//!   [`crate::warp::CanonicalMesh`] of the canonical example's silhouette ([`ImagePart`]),
//!   canonical textures of only the examples some set interpolates from, and per set a
//!   [`crate::rbf::CardinalRbf`] on its centres.
//! * [`ImageSession`] answers frame after frame on one image model, with the temporal
//!   consistency of [`crate::Session`].
//! * [`ImageSynthesis`] holds the answer and the scratch that makes repeated queries
//!   allocation-free.
//!
//! The single-network baseline for images is [`crate::baseline::GlobalImageRbf`].

pub(crate) mod canonical;
mod error;
mod model;
mod occlusion;
mod options;
mod output;
mod part;
mod session;

pub use error::SynthError;
pub use model::ImageModel;
pub use options::ImageOptions;
pub use output::ImageSynthesis;
pub use part::ImagePart;
pub use session::ImageSession;
