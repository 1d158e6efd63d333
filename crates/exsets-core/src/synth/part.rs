//! [`ImagePart`]: one part of a figure as image synthesis draws it.

use std::ops::Range;

use crate::warp::{CanonicalMesh, CanonicalTexture};

/// One part of a figure (see [`crate::ExampleSeq::with_parts`]): which points of the
/// concatenated shape are its contour, the canonical mesh of that contour, and the canonical
/// textures of the textured examples on it. Parts are warped on their own and composited in
/// draw order, the first under the others.
#[derive(Debug, Clone)]
pub struct ImagePart {
    pub(crate) points: Range<usize>,
    pub(crate) mesh: CanonicalMesh,
    /// One per textured example, in the model's texture order.
    pub(crate) textures: Vec<CanonicalTexture>,
}

impl ImagePart {
    /// The points of the concatenated shape that are this part's contour.
    #[must_use]
    pub fn points(&self) -> Range<usize> {
        self.points.clone()
    }

    /// The canonical mesh of this part.
    #[must_use]
    pub fn mesh(&self) -> &CanonicalMesh {
        &self.mesh
    }

    /// This part's canonical textures, one per texture of the model (index `i` belongs to the
    /// model's texture `i`).
    #[must_use]
    pub fn textures(&self) -> &[CanonicalTexture] {
        &self.textures
    }
}
