//! [`CanonicalTexture`]: one example's image in shape-normalised coordinates.

use glam::DVec2;
use image::RgbaImage;

use super::check::check_points;
use super::raster::Edges;
use super::sample::{Grid, store, texel_u8};
use super::{CanonicalMesh, PremulImage, WarpError, Warper};

/// Width of the colour bleed written outside the canonical silhouette, in texels.
pub(crate) const BLEED_PX: usize = 2;

/// An example image warped back into the canonical frame: the texture `t_i` with
/// `y_i = t_i ∘ d_i` (paper §2).
///
/// The texture has the size of the mesh's [`crate::warp::CanonicalFrame`] (the canonical contour's
/// bounding box plus [`crate::warp::CanonicalFrame::MARGIN_PX`]). Its colour is *not* attenuated at
/// the silhouette: boundary texels carry the colour of their covered part, and the colour bleeds
/// 2 texels further out, so that bilinear sampling just inside the silhouette never mixes in
/// transparent black (the output warp antialiases the silhouette once, itself). How much of each
/// texel the canonical silhouette covers is kept separately in [`Self::coverage`].
#[derive(Debug, Clone, PartialEq)]
pub struct CanonicalTexture {
    image: PremulImage,
    coverage: Vec<u8>,
    vertex_count: usize,
}

impl CanonicalTexture {
    /// Warps `example_image` (premultiplied) from the example's mesh vertices
    /// (`mesh.vertices_for(example_contour)`, in the example image's pixels) to the canonical
    /// frame.
    ///
    /// # Errors
    /// [`WarpError::PointCount`], [`WarpError::NonFinite`], [`WarpError::OutOfRange`] for bad
    /// vertices.
    pub fn new(
        mesh: &CanonicalMesh,
        example_image: &PremulImage,
        example_vertices: &[DVec2],
    ) -> Result<Self, WarpError> {
        Self::new_with(&mut Warper::new(), mesh, example_image, example_vertices)
    }

    /// As [`Self::new`] from a straight-alpha image and the example's contour.
    ///
    /// # Errors
    /// As [`Self::new`] and [`CanonicalMesh::vertices_for`], and [`WarpError::EmptyImage`].
    pub fn from_rgba(
        mesh: &CanonicalMesh,
        example_image: &RgbaImage,
        example_contour: &[DVec2],
    ) -> Result<Self, WarpError> {
        let mut vertices = Vec::new();
        mesh.vertices_for(example_contour, &mut vertices)?;
        Self::new(mesh, &PremulImage::from_rgba(example_image)?, &vertices)
    }

    /// As [`Self::new`], reusing a [`Warper`]'s scratch.
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn new_with(
        warper: &mut Warper,
        mesh: &CanonicalMesh,
        example_image: &PremulImage,
        example_vertices: &[DVec2],
    ) -> Result<Self, WarpError> {
        check_points("example_vertices", example_vertices, mesh.vertex_count())?;
        let frame = mesh.frame();
        let (w, h) = (frame.width() as usize, frame.height() as usize);
        let mut image = PremulImage::new(frame.width(), frame.height())?;
        let mut coverage = vec![0u8; w * h];
        warper.rasterize(
            Grid::from(example_image),
            example_vertices,
            mesh.frame_vertices(),
            mesh.triangles(),
            mesh.boundary_edges(),
            image.pixels_mut(),
            (w, h),
            Edges::Separate(&mut coverage),
        );
        bleed(image.pixels_mut(), &coverage, w, h);
        Ok(Self {
            image,
            coverage,
            vertex_count: mesh.vertex_count(),
        })
    }

    /// The texture, premultiplied, on the canonical frame.
    #[must_use]
    pub fn image(&self) -> &PremulImage {
        &self.image
    }

    /// Per texel, the fraction of it the canonical silhouette covers, in 0–255 (4 × 4
    /// supersampled on the silhouette, 255 inside, 0 outside, bleed texels included).
    #[must_use]
    pub fn coverage(&self) -> &[u8] {
        &self.coverage
    }

    /// `(width, height)` of the canonical frame.
    #[must_use]
    pub fn dimensions(&self) -> (u32, u32) {
        self.image.dimensions()
    }

    /// The texels, for completing occluded ones from other examples' textures.
    pub(crate) fn pixels_mut(&mut self) -> &mut [[u8; 4]] {
        self.image.pixels_mut()
    }

    pub(crate) fn vertex_count(&self) -> usize {
        self.vertex_count
    }
}

/// Extends the colour of covered texels `BLEED_PX` texels outward: each pass gives every
/// uncovered texel next to a filled one the mean of its filled 8-neighbours.
fn bleed(pixels: &mut [[u8; 4]], coverage: &[u8], w: usize, h: usize) {
    let mut filled: Vec<bool> = coverage.iter().map(|&c| c > 0).collect();
    let mut next = filled.clone();
    for _ in 0..BLEED_PX {
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                if filled[i] {
                    continue;
                }
                let (mut sum, mut n) = (glam::Vec4::ZERO, 0u32);
                for ny in y.saturating_sub(1)..(y + 2).min(h) {
                    for nx in x.saturating_sub(1)..(x + 2).min(w) {
                        let j = ny * w + nx;
                        if filled[j] {
                            sum += texel_u8(pixels[j]);
                            n += 1;
                        }
                    }
                }
                if n > 0 {
                    pixels[i] = store(sum / n as f32);
                    next[i] = true;
                }
            }
        }
        filled.copy_from_slice(&next);
    }
}
