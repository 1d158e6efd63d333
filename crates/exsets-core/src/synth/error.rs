//! The one error type of image synthesis.

use crate::rbf::RbfError;
use crate::select::SelectError;
use crate::warp::WarpError;

/// What can go wrong when building an image model or answering a query with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SynthError {
    /// The examples carry no images (build them with images, e.g. armsim's
    /// `ImageMode::Render`). Images of different sizes cannot occur: [`crate::ExampleSeq`]
    /// rejects them ([`crate::DataError::ImageSize`]).
    #[error("the examples carry no images; image synthesis needs one image per example")]
    NoImages,
    /// An image given by the caller for a textured example differs in size from the first
    /// one ([`crate::ImageModel::from_set_model_with_images`]).
    #[error(
        "example {index}: image is {found:?} pixels, expected {expected:?} (as the first textured example)"
    )]
    ImageSize {
        /// The example.
        index: usize,
        /// `(width, height)` of the first textured example's image.
        expected: (u32, u32),
        /// `(width, height)` found.
        found: (u32, u32),
    },
    /// The model has no example set.
    #[error("the model has no example set; learn with a larger epsilon or more examples")]
    NoSets,
    /// The set model and the learned sets disagree.
    #[error("the set model has {model} sets but the learned sets have {learned}")]
    SetCount {
        /// Sets in the [`crate::SetModel`].
        model: usize,
        /// Sets in the [`crate::LearnedSets`].
        learned: usize,
    },
    /// The sets were learned from another number of examples than given.
    #[error("the sets were learned from {expected} examples, but {found} were given")]
    ExampleCount {
        /// Examples the sets were learned from.
        expected: usize,
        /// Examples given.
        found: usize,
    },
    /// The set model was built for examples of another shape or parameter dimension.
    #[error("the set model has {field} {model}, the examples have {examples}")]
    Dimension {
        /// `"shape_len"` (points per shape) or `"param_dim"`.
        field: &'static str,
        /// The set model's value.
        model: usize,
        /// The examples' value.
        examples: usize,
    },
    /// A set index out of range.
    #[error("set {set} does not exist; the model has {count} sets")]
    SetIndex {
        /// Index given.
        set: usize,
        /// Number of sets.
        count: usize,
    },
    /// No example's contour can be meshed as the canonical silhouette (every contour tried is
    /// degenerate or not a simple polygon); `source` is the error of the first one tried.
    #[error("no example contour can be the canonical silhouette; example {index}: {source}")]
    DegenerateCanonical {
        /// The example tried first (the one closest to the mean contour).
        index: usize,
        /// Why its mesh could not be built.
        source: WarpError,
    },
    /// An example's image could not be warped to the canonical frame.
    #[error("example {index}'s texture: {source}")]
    Texture {
        /// The example.
        index: usize,
        /// The warp's error.
        source: WarpError,
    },
    /// An option is out of range.
    #[error("image option {field} = {value} is invalid: {reason}")]
    BadOption {
        /// Option name.
        field: &'static str,
        /// Value given.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// Selecting the set or evaluating its shape failed (a bad query, say).
    #[error(transparent)]
    Select(#[from] SelectError),
    /// A network could not be fitted or evaluated.
    #[error(transparent)]
    Rbf(#[from] RbfError),
    /// Warping failed (a synthesized shape out of the rasteriser's range, say).
    #[error(transparent)]
    Warp(#[from] WarpError),
}
