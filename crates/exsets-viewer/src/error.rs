//! [`ViewerError`]: what can go wrong in the viewer's state.

use std::path::PathBuf;

use armsim::ArmError;
use exsets_core::{SelectError, SetError, SynthError};

/// What can go wrong in the viewer's state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ViewerError {
    /// The arm world refused (a trajectory or a validity query).
    #[error("arm world: {0}")]
    Arm(ArmError),
    /// Learning failed.
    #[error("learning: {0}")]
    Learn(SetError),
    /// The model could not be built or queried.
    #[error("model: {0}")]
    Select(SelectError),
    /// The image model could not be built or rendered.
    #[error("images: {0}")]
    Images(SynthError),
    /// A hand position that is not finite.
    #[error("hand position ({x}, {y}) is not finite")]
    NonFiniteHand {
        /// x, pixels.
        x: f64,
        /// y, pixels.
        y: f64,
    },
    /// A parameter of another dimension than the examples'.
    #[error("the examples' parameters are {expected}-dimensional, not {got}-dimensional")]
    QueryDimension {
        /// The examples' parameter dimension.
        expected: usize,
        /// The dimension given.
        got: usize,
    },
    /// A coordinate the slice does not fix: the plane's two (0 and 1), or one past the
    /// parameter's dimension.
    #[error(
        "coordinate {index} is not a slice coordinate of a {dim}-dimensional parameter \
         (the slice fixes coordinates 2 and up)"
    )]
    NotSliceCoordinate {
        /// The coordinate asked for.
        index: usize,
        /// The parameter's dimension.
        dim: usize,
    },
    /// A parameter coordinate that is not finite.
    #[error("parameter coordinate {index} is {value}, not a finite number")]
    NonFiniteQuery {
        /// The coordinate.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// PNG export needs the image model, which this state was learned without.
    #[error("no images: learn with images on to export the synthesized frame")]
    NoImages,
    /// PNG export before any frame was shown.
    #[error("nothing to export yet: drag the hand first")]
    NoFrame,
    /// Writing a file failed; nothing was written at `path`.
    #[error("{}: {reason}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// A file could not be opened as examples or a model; nothing changed.
    #[error("{}: {reason}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A learning job was cancelled (a newer one replaced it).
    #[error("learning was cancelled")]
    Cancelled,
    /// A learning job's thread ended without an answer (it panicked).
    #[error("the learning thread failed")]
    JobFailed,
}

// The wrapped errors' text is part of the message (the window shows `to_string()`), so they
// are not also given as the `source`, which would print them twice in a chain.
macro_rules! viewer_error_from {
    ($($variant:ident($ty:ty)),*) => {$(
        impl From<$ty> for ViewerError {
            fn from(e: $ty) -> Self {
                Self::$variant(e)
            }
        }
    )*};
}
viewer_error_from!(
    Arm(ArmError),
    Learn(SetError),
    Select(SelectError),
    Images(SynthError)
);

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    #[test]
    fn a_wrapped_error_is_said_once() {
        let e = ViewerError::from(SetError::Epsilon(-1.0));
        let inner = SetError::Epsilon(-1.0).to_string();
        assert_eq!(e.to_string(), format!("learning: {inner}"));
        // Not also the source: a printer of the chain would repeat it.
        assert!(e.source().is_none());
    }
}
