//! [`ImageSynthesis`]: the synthesized image, the shape answer and reusable scratch.

use glam::DVec2;

use super::ImagePart;
use crate::select::Synthesis;
use crate::warp::{BlendWarper, PremulImage, TextureBlend, WarpStats};

/// The answer to one image query, and the scratch that makes the next one allocation-free.
///
/// Reuse one value across queries (and across [`crate::ImageModel`] and
/// [`crate::baseline::GlobalImageRbf`] if you like): after the first query of a model, answering
/// another allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct ImageSynthesis {
    pub(crate) image: Option<PremulImage>,
    /// Where the parts after the first are drawn before they are composited.
    layer: Option<PremulImage>,
    pub(crate) shape: Synthesis,
    pub(crate) stats: WarpStats,
    pub(crate) vertices: Vec<DVec2>,
    pub(crate) weights: Vec<f64>,
    /// Indices into the model's textures of the weights kept.
    pub(crate) chosen: Vec<usize>,
    /// The size of the images made, when not the examples' own.
    size: Option<(u32, u32)>,
    warper: BlendWarper,
}

impl ImageSynthesis {
    /// Empty buffers; they grow on the first query.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Buffers for images of `width × height` pixels instead of the examples' size: the
    /// figure is drawn scaled from the examples' frame by the largest factor that fits it
    /// (the same on both axes) and centred, so the examples' frame fills the new one across
    /// its width or its height. The shape answer ([`Self::synthesis`]) stays in the examples'
    /// pixels. Textures are sampled at the new size directly, not the image resized: with the
    /// default 2 texels per pixel, twice the examples' size keeps their detail.
    ///
    /// # Errors
    /// [`WarpError::EmptyImage`](crate::warp::WarpError::EmptyImage) for a zero side.
    pub fn with_size(width: u32, height: u32) -> Result<Self, crate::warp::WarpError> {
        crate::warp::check_size("image", width, height)?;
        Ok(Self {
            size: Some((width, height)),
            ..Self::default()
        })
    }

    /// The size of the images made: the one given to [`Self::with_size`], or `None` for the
    /// examples' own.
    #[must_use]
    pub fn size(&self) -> Option<(u32, u32)> {
        self.size
    }

    /// The synthesized image, premultiplied RGBA, transparent outside the figure (`None`
    /// before the first successful query).
    #[must_use]
    pub fn image(&self) -> Option<&PremulImage> {
        self.image.as_ref()
    }

    /// The shape answer: contour, set, parameter used, clamping, error bound.
    #[must_use]
    pub fn synthesis(&self) -> &Synthesis {
        &self.shape
    }

    /// How far the figure's contour may be off the true one at the parameter used
    /// ([`Synthesis::bound`]): the image is warped to that contour.
    #[must_use]
    pub fn bound(&self) -> Option<f64> {
        self.shape.bound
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

    /// For each part in order: blends the part's `textures[chosen[k]]` with `weights[k]`,
    /// warps the blend to the part's mesh vertices for the synthesized shape, and composites
    /// it over the parts before it, into the image (of `size`).
    pub(crate) fn render(
        &mut self,
        parts: &[ImagePart],
        frame: (u32, u32),
    ) -> Result<(), crate::warp::WarpError> {
        let size = self.size.unwrap_or(frame);
        // Only images of another size than the examples' move the vertices.
        let fitted = (size != frame).then(|| fit(frame, size));
        if self.image.as_ref().map(PremulImage::dimensions) != Some(size) {
            self.image = Some(PremulImage::new(size.0, size.1)?);
        }
        if parts.len() > 1 && self.layer.as_ref().map(PremulImage::dimensions) != Some(size) {
            self.layer = Some(PremulImage::new(size.0, size.1)?);
        }
        let (Some(image), mut layer) = (self.image.as_mut(), self.layer.as_mut()) else {
            unreachable!("the image was just made")
        };
        self.stats = WarpStats::default();
        for (k, part) in parts.iter().enumerate() {
            self.vertices.resize(part.mesh.vertex_count(), DVec2::ZERO);
            part.mesh
                .vertices_for_into(&self.shape.shape[part.points.clone()], &mut self.vertices)?;
            if let Some((scale, offset)) = fitted {
                for v in &mut self.vertices {
                    *v = *v * scale + offset;
                }
            }
            let target = match (k, layer.as_deref_mut()) {
                (0, _) | (_, None) => &mut *image,
                (_, Some(layer)) => layer,
            };
            let blend = TextureBlend::chosen(&part.textures, &self.chosen, &self.weights);
            self.stats += self
                .warper
                .warp_into(&part.mesh, blend, &self.vertices, target)?;
            if k > 0
                && let Some(layer) = layer.as_deref()
            {
                let (lo, hi) = pixel_bounds(&self.vertices);
                image.composite_over(layer, lo, hi);
            }
        }
        Ok(())
    }
}

/// The scale and offset that fit a `frame` into `size`: the largest scale that keeps the whole
/// frame inside, the same on both axes, and the frame centred.
fn fit(frame: (u32, u32), size: (u32, u32)) -> (f64, DVec2) {
    let (fw, fh) = (f64::from(frame.0), f64::from(frame.1));
    let (w, h) = (f64::from(size.0), f64::from(size.1));
    let scale = (w / fw).min(h / fh);
    (
        scale,
        DVec2::new((w - fw * scale) / 2.0, (h - fh * scale) / 2.0),
    )
}

/// The pixels `lo.0..hi.0 × lo.1..hi.1` that a mesh with these vertices can touch (its
/// antialiased edge included), clamped at zero; the caller clamps at the image size.
fn pixel_bounds(vertices: &[DVec2]) -> ((u32, u32), (u32, u32)) {
    let (lo, hi) = vertices.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
    );
    let at = |v: f64| v.clamp(0.0, f64::from(u32::MAX)) as u32;
    (
        (at(lo.x.floor() - 1.0), at(lo.y.floor() - 1.0)),
        (at(hi.x.ceil() + 2.0), at(hi.y.ceil() + 2.0)),
    )
}
