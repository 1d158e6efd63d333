//! [`CanonicalTexture`]: one example's image in shape-normalised coordinates.

use std::sync::Arc;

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
    /// The mesh's silhouette coverage, shared by every texture on it.
    coverage: Arc<[u8]>,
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
        let mut image = Self::unbled(warper, mesh, example_image, example_vertices)?;
        mesh.bleed().apply(image.pixels_mut());
        Ok(Self {
            image,
            coverage: Arc::clone(mesh.coverage()),
            vertex_count: mesh.vertex_count(),
        })
    }

    /// The texels of [`Self::new_with`] before the bleed: zero outside the silhouette.
    pub(crate) fn unbled(
        warper: &mut Warper,
        mesh: &CanonicalMesh,
        example_image: &PremulImage,
        example_vertices: &[DVec2],
    ) -> Result<PremulImage, WarpError> {
        check_points("example_vertices", example_vertices, mesh.vertex_count())?;
        let frame = mesh.frame();
        let (w, h) = (frame.width() as usize, frame.height() as usize);
        let mut image = PremulImage::new(frame.width(), frame.height())?;
        // Coverage depends on the frame vertices alone: it is the mesh's, not drawn again.
        warper.rasterize(
            Grid::from(example_image),
            example_vertices,
            mesh.frame_vertices(),
            mesh.triangles(),
            mesh.boundary_edges(),
            image.pixels_mut(),
            (w, h),
            Edges::Separate(None),
        );
        Ok(image)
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

/// The colour bleed of every texture on one mesh: covered texels' colour extended
/// [`BLEED_PX`] texels outward, each pass giving every uncovered texel next to a filled one
/// the mean of its filled 8-neighbours (in row-major order). Which texels each pass fills,
/// and from which neighbours, depends on the silhouette alone, so it is worked out once per
/// mesh; a texture then visits only the texels it fills.
#[derive(Debug, Clone, Default)]
pub(crate) struct BleedPlan {
    /// The texels filled, pass after pass, each in row-major order within its pass.
    targets: Vec<usize>,
    /// `sources[starts[k]..starts[k + 1]]` are target `k`'s filled neighbours, row-major.
    starts: Vec<usize>,
    sources: Vec<usize>,
}

impl BleedPlan {
    /// The plan for a `w × h` frame whose silhouette covers the texels with `coverage > 0`.
    pub(crate) fn new(coverage: &[u8], w: usize, h: usize) -> Self {
        let mut plan = Self {
            starts: vec![0],
            ..Self::default()
        };
        let mut filled: Vec<bool> = coverage.iter().map(|&c| c > 0).collect();
        let mut next = filled.clone();
        for _ in 0..BLEED_PX {
            for y in 0..h {
                for x in 0..w {
                    let i = y * w + x;
                    if filled[i] {
                        continue;
                    }
                    let before = plan.sources.len();
                    for ny in y.saturating_sub(1)..(y + 2).min(h) {
                        for nx in x.saturating_sub(1)..(x + 2).min(w) {
                            let j = ny * w + nx;
                            if filled[j] {
                                plan.sources.push(j);
                            }
                        }
                    }
                    if plan.sources.len() > before {
                        plan.targets.push(i);
                        plan.starts.push(plan.sources.len());
                        next[i] = true;
                    }
                }
            }
            filled.copy_from_slice(&next);
        }
        plan
    }

    /// The texels the bleed fills (outside the silhouette), pass after pass.
    pub(crate) fn targets(&self) -> &[usize] {
        &self.targets
    }

    /// Bleeds `pixels` (a texture of the plan's mesh, zero outside the silhouette). A pass
    /// reads only texels filled before it, so running the targets in order is the passes'
    /// result.
    pub(crate) fn apply(&self, pixels: &mut [[u8; 4]]) {
        for (k, &i) in self.targets.iter().enumerate() {
            let sources = &self.sources[self.starts[k]..self.starts[k + 1]];
            let sum: glam::Vec4 = sources.iter().map(|&j| texel_u8(pixels[j])).sum();
            pixels[i] = store(sum / sources.len() as f32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use crate::warp::MeshOptions;

    /// The bleed as its definition says: pass after pass over the whole frame.
    fn bleed_by_passes(pixels: &mut [[u8; 4]], coverage: &[u8], w: usize, h: usize) {
        let mut filled: Vec<bool> = coverage.iter().map(|&c| c > 0).collect();
        for _ in 0..BLEED_PX {
            let before = filled.clone();
            for y in 0..h {
                for x in 0..w {
                    let i = y * w + x;
                    if before[i] {
                        continue;
                    }
                    let (mut sum, mut n) = (glam::Vec4::ZERO, 0u32);
                    for ny in y.saturating_sub(1)..(y + 2).min(h) {
                        for nx in x.saturating_sub(1)..(x + 2).min(w) {
                            if before[ny * w + nx] {
                                sum += texel_u8(pixels[ny * w + nx]);
                                n += 1;
                            }
                        }
                    }
                    if n > 0 {
                        pixels[i] = store(sum / n as f32);
                        filled[i] = true;
                    }
                }
            }
        }
    }

    #[test]
    fn the_bleed_plan_gives_the_passes_result_and_coverage_is_the_meshs() {
        // An L whose thin arms put texels next to two silhouette sides at once.
        let contour: Vec<DVec2> = [
            (10.3, 10.55),
            (70.3, 10.55),
            (70.3, 16.55),
            (16.3, 16.55),
            (16.3, 70.55),
            (10.3, 70.55),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        let mesh = CanonicalMesh::new(
            &contour,
            MeshOptions::default().with_interior_spacing_px(5.0),
        )
        .unwrap();
        let mut rng = SplitMix64::new(7);
        let pixels = (0..100 * 100)
            .map(|_| {
                let a = (rng.next_u64() % 256) as u8;
                let c = |v: u64| ((v % 256) * u64::from(a) / 255) as u8;
                [c(rng.next_u64()), c(rng.next_u64()), c(rng.next_u64()), a]
            })
            .collect();
        let image = PremulImage::from_pixels(100, 100, pixels).unwrap();
        // A distorted (partly folded) example: coverage must still be the mesh's.
        let vertices: Vec<DVec2> = mesh
            .canonical_vertices()
            .iter()
            .enumerate()
            .map(|(k, &v)| v * 1.2 + DVec2::new((k % 5) as f64 * 3.0, (k % 3) as f64 * -4.0))
            .collect();
        let mut warper = Warper::new();
        let texture = CanonicalTexture::new_with(&mut warper, &mesh, &image, &vertices).unwrap();
        let mut expected = CanonicalTexture::unbled(&mut warper, &mesh, &image, &vertices).unwrap();
        let mut coverage = vec![0u8; expected.pixels().len()];
        let (w, h) = expected.dimensions();
        Warper::new().rasterize(
            Grid::from(&image),
            &vertices,
            mesh.frame_vertices(),
            mesh.triangles(),
            mesh.boundary_edges(),
            &mut vec![[0; 4]; coverage.len()],
            (w as usize, h as usize),
            Edges::Separate(Some(&mut coverage)),
        );
        assert_eq!(texture.coverage(), &coverage[..]);
        bleed_by_passes(expected.pixels_mut(), &coverage, w as usize, h as usize);
        assert_eq!(texture.image().pixels(), expected.pixels());
        // The bleed did something: uncovered texels took colour.
        let coloured = texture
            .image()
            .pixels()
            .iter()
            .zip(texture.coverage())
            .filter(|(p, c)| **c == 0 && p[3] > 0)
            .count();
        assert!(coloured > 100, "{coloured} bled texels");
    }
}
