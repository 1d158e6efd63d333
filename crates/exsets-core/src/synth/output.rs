//! [`ImageSynthesis`]: the synthesized image, the shape answer and reusable scratch.

use glam::DVec2;

use crate::select::Synthesis;
use crate::warp::{BlendWarper, CanonicalMesh, CanonicalTexture, PremulImage, WarpStats};

/// The answer to one image query, and the scratch that makes the next one allocation-free.
///
/// Reuse one value across queries (and across [`crate::ImageModel`] and
/// [`crate::GlobalImageRbf`] if you like): after the first query of a model, answering
/// another allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct ImageSynthesis {
    pub(crate) image: Option<PremulImage>,
    pub(crate) shape: Synthesis,
    pub(crate) stats: WarpStats,
    pub(crate) vertices: Vec<DVec2>,
    pub(crate) weights: Vec<f64>,
    /// Indices into the model's textures of the weights kept.
    pub(crate) chosen: Vec<usize>,
    /// Capacity for the texture references handed to the blend (always empty between calls).
    refs: Vec<&'static CanonicalTexture>,
    warper: BlendWarper,
}

impl ImageSynthesis {
    /// Empty buffers; they grow on the first query.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The synthesized image, premultiplied RGBA, transparent outside the figure (`None`
    /// before the first successful query).
    #[must_use]
    pub fn image(&self) -> Option<&PremulImage> {
        self.image.as_ref()
    }

    /// The shape answer: contour, set, parameter used, clamping.
    #[must_use]
    pub fn synthesis(&self) -> &Synthesis {
        &self.shape
    }

    /// Counts from the last warp (folded triangles, …).
    #[must_use]
    pub fn stats(&self) -> WarpStats {
        self.stats
    }

    /// The texture weights of the last query, one per texture blended (see
    /// [`Self::texture_indices`]).
    #[must_use]
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Which of the model's textures the last query blended (indices into
    /// [`crate::ImageModel::textured_examples`] or the baseline's examples).
    #[must_use]
    pub fn texture_indices(&self) -> &[usize] {
        &self.chosen
    }

    /// Blends `textures[chosen[k]]` with `weights[k]` and warps the blend to `vertices` into
    /// the image (of `size`).
    pub(crate) fn render(
        &mut self,
        mesh: &CanonicalMesh,
        textures: &[CanonicalTexture],
        size: (u32, u32),
    ) -> Result<(), crate::warp::WarpError> {
        if self.image.as_ref().map(PremulImage::dimensions) != Some(size) {
            self.image = Some(PremulImage::new(size.0, size.1)?);
        }
        let Some(image) = self.image.as_mut() else {
            unreachable!("the image was just made")
        };
        let mut refs = recycle(std::mem::take(&mut self.refs));
        refs.extend(self.chosen.iter().map(|&i| &textures[i]));
        let result = self
            .warper
            .synthesize_into(mesh, &refs, &self.weights, &self.vertices, image);
        self.refs = recycle(refs);
        self.stats = result?;
        Ok(())
    }
}

/// Empties a vector of references and hands its allocation back with another lifetime.
///
/// Collecting a `vec::IntoIter` into a `Vec` of an element type of the same size and
/// alignment reuses the source allocation (std's in-place collect), so this allocates
/// nothing; it keeps the buffer of texture references alive across calls without tying
/// [`ImageSynthesis`] to a model's lifetime.
fn recycle<'a, 'b>(mut v: Vec<&'a CanonicalTexture>) -> Vec<&'b CanonicalTexture> {
    v.clear();
    v.into_iter()
        .map(|_| -> &'b CanonicalTexture { unreachable!("the vector is empty") })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recycling_keeps_the_allocation() {
        let mut v: Vec<&'static CanonicalTexture> = Vec::with_capacity(32);
        let ptr = v.as_ptr();
        v = recycle(recycle(v));
        assert!(v.capacity() >= 32);
        assert_eq!(v.as_ptr(), ptr);
    }
}
