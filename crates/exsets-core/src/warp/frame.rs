//! [`CanonicalFrame`]: the pixel grid that shape-normalised textures live on.

use glam::DVec2;

/// The canonical frame: an integer-aligned window onto the canonical example's image plane,
/// just large enough for the canonical silhouette plus a margin.
///
/// A point at `p` in the canonical example's image pixels is at
/// `(p - origin_px) · texels_per_px` in the frame. Textures ([`crate::warp::CanonicalTexture`]) are
/// images of exactly this size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanonicalFrame {
    pub(crate) origin_px: DVec2,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) texels_per_px: u32,
}

impl CanonicalFrame {
    /// Empty margin kept around the canonical contour's bounding box, in pixels. Wide enough
    /// for the texture bleed (2 px) and the bilinear footprint (1 px).
    pub const MARGIN_PX: u32 = 4;

    /// Where the frame's pixel `(0, 0)` corner sits in the canonical example's image pixels
    /// (integer coordinates).
    #[must_use]
    pub fn origin_px(&self) -> DVec2 {
        self.origin_px
    }

    /// Texels per canonical-image pixel along each axis (1 unless the mesh was made with
    /// [`crate::warp::MeshOptions::with_texels_per_px`]).
    #[must_use]
    pub fn texels_per_px(&self) -> u32 {
        self.texels_per_px
    }

    /// Width in texels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// `(width, height)`.
    #[must_use]
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The frame around the bounding box `[min, max]` of a contour, `texels_per_px` texels
    /// to a pixel.
    pub(crate) fn around(min: DVec2, max: DVec2, texels_per_px: u32) -> Self {
        let m = f64::from(Self::MARGIN_PX);
        let origin_px = min.floor() - DVec2::splat(m);
        let far = max.ceil() + DVec2::splat(m);
        let size = (far - origin_px) * f64::from(texels_per_px);
        Self {
            origin_px,
            width: size.x as u32,
            height: size.y as u32,
            texels_per_px,
        }
    }

    /// Where the canonical image's point `p` (pixels) lies in the frame (texels).
    pub(crate) fn frame_point(self, p: DVec2) -> DVec2 {
        (p - self.origin_px) * f64::from(self.texels_per_px)
    }
}
