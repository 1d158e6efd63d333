//! [`BlendWarper`]: blend canonical textures ([`TextureBlend`]) and warp the blend to a new
//! shape in one call.

use glam::{DVec2, Vec4};
use pulp::{Arch, Simd, WithSimd};

use super::check::check_points;
use super::raster::Edges;
use super::sample::{Grid, store};
use super::{CanonicalMesh, CanonicalTexture, PremulImage, WarpError, WarpStats, Warper};

/// Channels blended per chunk: 16 texels, held in registers while every texture is added in.
const CHUNK: usize = 64;

/// Which canonical textures a blend adds up, and with what weights: `weights[k]` of
/// `textures[indices[k]]` ([`Self::chosen`]), or of `textures[k]` ([`Self::new`]). The
/// textures are addressed by index, so a caller that blends a few of many textures (a set's
/// centres among all textured examples) passes its textures and its indices as they are.
#[derive(Debug, Clone, Copy)]
pub struct TextureBlend<'a> {
    textures: &'a [CanonicalTexture],
    indices: Option<&'a [usize]>,
    weights: &'a [f64],
}

impl<'a> TextureBlend<'a> {
    /// `weights[k]` of `textures[k]`, for every texture.
    #[must_use]
    pub fn new(textures: &'a [CanonicalTexture], weights: &'a [f64]) -> Self {
        Self {
            textures,
            indices: None,
            weights,
        }
    }

    /// `weights[k]` of `textures[indices[k]]`.
    #[must_use]
    pub fn chosen(
        textures: &'a [CanonicalTexture],
        indices: &'a [usize],
        weights: &'a [f64],
    ) -> Self {
        Self {
            textures,
            indices: Some(indices),
            weights,
        }
    }

    /// Number of terms: the indices given, or every texture.
    fn len(&self) -> usize {
        self.indices.map_or(self.textures.len(), <[usize]>::len)
    }

    /// The terms' textures, in order (indices out of range skipped: [`check_blend`] refuses
    /// them first).
    fn textures(&self) -> impl Iterator<Item = &'a CanonicalTexture> + use<'a> {
        let (textures, indices) = (self.textures, self.indices);
        let chosen = indices
            .into_iter()
            .flatten()
            .filter_map(move |&i| textures.get(i));
        let all = indices.is_none().then_some(textures).into_iter().flatten();
        chosen.chain(all)
    }
}

/// Drops the terms of a blend that cannot move it by more than a stated amount: those of
/// smallest weight, as long as their weights' magnitudes sum to at most `levels / 255`
/// ([`Self::prune`]).
///
/// Texels lie in `0 ..= 255`, so leaving out terms whose weights' magnitudes sum to `m` moves
/// every blended channel by at most `255 · m`, and the warp (bilinear sampling, coverage,
/// clamping to the premultiplied range) moves no channel farther. With `levels` below 1, each
/// stored channel differs from the full blend's by at most one level, and the image stays
/// within 48 dB PSNR of it. A set's cardinal weights at a query are mostly small, so an
/// interactive frame blends a fraction of the set's textures.
#[derive(Debug, Clone, Default)]
pub struct TermPruner {
    order: Vec<usize>,
    dropped: Vec<bool>,
}

impl TermPruner {
    /// Empty scratch; it grows on first use, then allocates nothing.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Removes from `indices` and `weights` (one per term, as for [`TextureBlend::chosen`])
    /// the terms of smallest `|weight|` (the later term first on a tie) while the removed
    /// magnitudes sum to at most `levels / 255`, keeping the others in their order. Returns
    /// that sum. A NaN or negative `levels`, or a NaN weight, removes nothing more; zero
    /// weights are always removed, as the blend skips them anyway.
    ///
    /// # Panics
    /// If `indices` and `weights` differ in length.
    pub fn prune(&mut self, indices: &mut Vec<usize>, weights: &mut Vec<f64>, levels: f64) -> f64 {
        assert_eq!(indices.len(), weights.len(), "one weight per term");
        let budget = levels / 255.0;
        self.order.clear();
        self.order.extend(0..weights.len());
        self.order.sort_unstable_by(|&a, &b| {
            weights[a]
                .abs()
                .total_cmp(&weights[b].abs())
                .then(b.cmp(&a))
        });
        self.dropped.clear();
        self.dropped.resize(weights.len(), false);
        let mut sum = 0.0;
        for &k in &self.order {
            let w = weights[k].abs();
            // Stops at a NaN too (a NaN budget or weight compares as neither).
            let within = (sum + w).partial_cmp(&budget).is_some_and(|o| o.is_le());
            if w != 0.0 && !within {
                break;
            }
            sum += w;
            self.dropped[k] = true;
        }
        // The kept terms, moved down in order.
        let mut kept = 0;
        for k in 0..weights.len() {
            if !self.dropped[k] {
                (indices[kept], weights[kept]) = (indices[k], weights[k]);
                kept += 1;
            }
        }
        indices.truncate(kept);
        weights.truncate(kept);
        sum
    }
}

/// Reusable state for synthesis: the blend buffer and the warp scratch. After the first call
/// for a given mesh and output size, [`Self::warp_into`] allocates nothing (unless a
/// shape's silhouette is longer than all before, as for [`Warper::warp_into`]).
///
/// Synthesis renders `[Σ_i b_i t_i] ∘ s` (paper §2): the textures `t_i`, blended with weights
/// `b_i`, warped by the shape `s` given as destination mesh vertices. Bilinear sampling is
/// linear, so blending the textures on the canonical frame first and then warping once gives
/// the same image as sampling every texture at every output pixel and blending the samples,
/// with k + 1 instead of 4k texel reads per pixel: the blend is a streaming pass over the
/// texels the mesh's textures can make non-zero (vectorised), the warp a single bilinear
/// lookup per output pixel. The result is clamped to the valid premultiplied range after
/// sampling.
///
/// ```
/// use exsets_core::warp::{
///     BlendWarper, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, TextureBlend,
/// };
/// use glam::DVec2;
///
/// // Two examples of a square: the canonical one, and one moved right by 10 px.
/// let square = |dx: f64| {
///     [(10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0)]
///         .map(|(x, y)| DVec2::new(x + dx, y))
///         .to_vec()
/// };
/// let mesh = CanonicalMesh::new(&square(0.0), MeshOptions::default().with_interior_spacing_px(5.0))?;
/// let red = PremulImage::from_pixels(64, 40, vec![[255, 0, 0, 255]; 64 * 40])?;
/// let blue = PremulImage::from_pixels(64, 40, vec![[0, 0, 255, 255]; 64 * 40])?;
/// let mut v = Vec::new();
/// mesh.vertices_for(&square(0.0), &mut v)?;
/// let mut textures = vec![CanonicalTexture::new(&mesh, &red, &v)?];
/// mesh.vertices_for(&square(10.0), &mut v)?;
/// textures.push(CanonicalTexture::new(&mesh, &blue, &v)?);
///
/// // Halfway: shape and texture both interpolated.
/// mesh.vertices_for(&square(5.0), &mut v)?;
/// let mut out = PremulImage::new(64, 40)?;
/// let blend = TextureBlend::new(&textures, &[0.5, 0.5]);
/// let stats = BlendWarper::new().warp_into(&mesh, blend, &v, &mut out)?;
/// assert_eq!(stats.folded, 0);
/// assert_eq!(out.get(20, 20), Some([128, 0, 128, 255]));
/// assert_eq!(out.get(12, 20), Some([0, 0, 0, 0])); // left of the moved square
/// # Ok::<(), exsets_core::warp::WarpError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct BlendWarper {
    blend: Vec<Vec4>,
    /// Id of the mesh whose spans the blend buffer is zero outside of.
    mesh_id: u64,
    warper: Warper,
}

impl BlendWarper {
    /// Empty state; buffers grow on first use.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Blends the textures of `blend` with its weights (any real weights; cardinal RBF
    /// weights summing to 1, possibly slightly negative, are the intended use) and warps the
    /// blend from the
    /// canonical frame to `dst_vertices` (the mesh's vertices for the synthesised shape, in
    /// `out`'s pixels). `out` is cleared to transparent first; the silhouette is antialiased
    /// as by [`Warper::warp_into`].
    ///
    /// Textures are taken to be built on `mesh` ([`CanonicalTexture::new`]); texels a texture
    /// holds outside the mesh's silhouette (plus bleed) are ignored.
    ///
    /// # Errors
    /// [`WarpError::NoTextures`], [`WarpError::WeightCount`], [`WarpError::TextureIndex`],
    /// [`WarpError::NonFiniteWeight`], [`WarpError::ForeignTexture`] for a texture of another
    /// frame size or vertex count, [`WarpError::PointCount`] / [`WarpError::NonFinite`] /
    /// [`WarpError::OutOfRange`] for bad destination vertices.
    pub fn warp_into(
        &mut self,
        mesh: &CanonicalMesh,
        blend: TextureBlend<'_>,
        dst_vertices: &[DVec2],
        out: &mut PremulImage,
    ) -> Result<WarpStats, WarpError> {
        check_blend(mesh, &blend)?;
        check_points("dst_vertices", dst_vertices, mesh.vertex_count())?;
        self.blend(mesh, blend);
        let frame = mesh.frame();

        out.clear();
        let (ow, oh) = out.dimensions();
        // The blended texture, premultiplied, in 0–255 units, unclamped.
        let blend = Grid::new(&self.blend, frame.width(), frame.height());
        Ok(self.warper.rasterize(
            blend,
            mesh.frame_vertices(),
            dst_vertices,
            mesh.triangles(),
            mesh.boundary_edges(),
            out.pixels_mut(),
            (ow as usize, oh as usize),
            Edges::Antialias,
        ))
    }

    /// The blend alone, clamped to valid premultiplied RGBA, into `out` (resized to the
    /// mesh's canonical frame): for callers that warp it themselves — the viewer draws it as a
    /// textured mesh on the GPU, with [`CanonicalMesh::frame_vertices`] as texture
    /// coordinates. The same texels, weights and rounding as [`Self::warp_into`]'s blend.
    ///
    /// # Errors
    /// As [`Self::warp_into`]'s for the blend.
    pub fn blend_into(
        &mut self,
        mesh: &CanonicalMesh,
        blend: TextureBlend<'_>,
        out: &mut PremulImage,
    ) -> Result<(), WarpError> {
        check_blend(mesh, &blend)?;
        self.blend(mesh, blend);
        let (w, h) = mesh.frame().dimensions();
        if out.dimensions() != (w, h) {
            *out = PremulImage::new(w, h)?;
        }
        for (o, &b) in out.pixels_mut().iter_mut().zip(&self.blend) {
            *o = store(b);
        }
        Ok(())
    }

    /// Fills the blend buffer (inputs checked by [`check_blend`]).
    fn blend(&mut self, mesh: &CanonicalMesh, blend: TextureBlend<'_>) {
        let (w, h) = mesh.frame().dimensions();
        let len = w as usize * h as usize;
        if self.blend.len() != len || self.mesh_id != mesh.id() {
            self.blend.clear();
            self.blend.resize(len, Vec4::ZERO);
            self.mesh_id = mesh.id();
        }
        self.blend_spans(mesh, blend);
    }

    /// `blend = Σ_k weights[k] · textures[k]` over the texels the mesh's textures can make
    /// non-zero (the rest of the buffer stays zero).
    fn blend_spans(&mut self, mesh: &CanonicalMesh, terms: TextureBlend<'_>) {
        Arch::new().dispatch(Blend {
            runs: mesh.texel_runs(),
            terms,
            blend: bytemuck::cast_slice_mut(&mut self.blend),
        });
    }
}

/// The blend's inputs: at least one term, one finite weight each, indices that name a
/// texture, textures of `mesh`.
fn check_blend(mesh: &CanonicalMesh, blend: &TextureBlend<'_>) -> Result<(), WarpError> {
    let terms = blend.len();
    if terms == 0 {
        return Err(WarpError::NoTextures);
    }
    if blend.weights.len() != terms {
        return Err(WarpError::WeightCount {
            textures: terms,
            weights: blend.weights.len(),
        });
    }
    let count = blend.textures.len();
    let indices = blend.indices.unwrap_or_default().iter().enumerate();
    if let Some((term, &texture)) = indices.into_iter().find(|&(_, &i)| i >= count) {
        return Err(WarpError::TextureIndex {
            term,
            texture,
            count,
        });
    }
    let weights = blend.weights.iter().enumerate();
    if let Some((index, &value)) = weights.into_iter().find(|(_, w)| !w.is_finite()) {
        return Err(WarpError::NonFiniteWeight { index, value });
    }
    let frame = mesh.frame();
    for (index, t) in blend.textures().enumerate() {
        if t.dimensions() != frame.dimensions() || t.vertex_count() != mesh.vertex_count() {
            return Err(WarpError::ForeignTexture { index });
        }
    }
    Ok(())
}

/// Textures blended per pass over the buffer: their channels and weights sit in a stack
/// array, so the inner loop chases no pointers.
const GROUP: usize = 16;

/// The blend, vectorised by the compiler for the widest instruction set `pulp` finds at run
/// time. Per chunk of [`CHUNK`] channels, the textures are added in ascending order, each with
/// one fused multiply-add where the CPU has FMA (AVX2 machines, aarch64) and one multiply and
/// one add elsewhere: the result depends only on the inputs and on whether the CPU fuses.
struct Blend<'a> {
    runs: &'a [(usize, usize)],
    terms: TextureBlend<'a>,
    /// The blend buffer's channels.
    blend: &'a mut [f32],
}

impl WithSimd for Blend<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        let mut used = self
            .terms
            .textures()
            .zip(self.terms.weights)
            .filter(|&(_, &w)| w != 0.0)
            .map(|(t, &w)| (t.image().pixels().as_flattened(), w as f32));
        let mut first = true;
        loop {
            let mut group: [(&[u8], f32); GROUP] = [(&[], 0.0); GROUP];
            let mut n = 0;
            for (slot, t) in group.iter_mut().zip(&mut used) {
                *slot = t;
                n += 1;
            }
            if n == 0 && !first {
                return;
            }
            if fuses() {
                add_group::<true>(self.runs, &group[..n], self.blend, first);
            } else {
                add_group::<false>(self.runs, &group[..n], self.blend, first);
            }
            first = false;
        }
    }
}

/// Whether the CPU has fused multiply-add (so `f32::mul_add` is one instruction).
#[inline(always)]
fn fuses() -> bool {
    #[cfg(target_arch = "x86_64")]
    return pulp::x86::V3::try_new().is_some();
    #[cfg(not(target_arch = "x86_64"))]
    return cfg!(target_arch = "aarch64");
}

/// `blend (+)= Σ w · texels` over `group`, on `runs`; `=` when `first`.
#[inline(always)]
fn add_group<const FUSED: bool>(
    runs: &[(usize, usize)],
    group: &[(&[u8], f32)],
    blend: &mut [f32],
    first: bool,
) {
    for &(a, b) in runs {
        let mut start = 4 * a;
        let mut chunks = blend[4 * a..4 * b].chunks_exact_mut(CHUNK);
        for chunk in &mut chunks {
            let mut acc = [0.0f32; CHUNK];
            if !first {
                acc.copy_from_slice(chunk);
            }
            for &(texels, w) in group {
                // Always `Some`: the textures have the frame's size.
                if let Some(texels) = texels[start..].first_chunk() {
                    add_scaled::<CHUNK, FUSED>(&mut acc, texels, w);
                }
            }
            chunk.copy_from_slice(&acc);
            start += CHUNK;
        }
        let rest = chunks.into_remainder();
        if first {
            rest.fill(0.0);
        }
        for &(texels, w) in group {
            for (acc, &c) in rest.iter_mut().zip(&texels[start..]) {
                *acc = mul_add::<FUSED>(f32::from(c), w, *acc);
            }
        }
    }
}

/// `acc += w · texels`, on fixed-size arrays so that `acc` stays in registers.
#[inline(always)]
fn add_scaled<const N: usize, const FUSED: bool>(acc: &mut [f32; N], texels: &[u8; N], w: f32) {
    for (acc, &c) in acc.iter_mut().zip(texels) {
        *acc = mul_add::<FUSED>(f32::from(c), w, *acc);
    }
}

/// `a · b + c`, fused or not.
#[inline(always)]
fn mul_add<const FUSED: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FUSED { a.mul_add(b, c) } else { a * b + c }
}

/// Allocating convenience for [`BlendWarper::warp_into`] into a new image of
/// `size = (width, height)`.
///
/// # Errors
/// As [`BlendWarper::warp_into`], and [`WarpError::EmptyImage`] for a zero `size`.
pub fn blend_warp(
    mesh: &CanonicalMesh,
    blend: TextureBlend<'_>,
    dst_vertices: &[DVec2],
    size: (u32, u32),
) -> Result<(PremulImage, WarpStats), WarpError> {
    let mut out = PremulImage::new(size.0, size.1)?;
    let stats = BlendWarper::new().warp_into(mesh, blend, dst_vertices, &mut out)?;
    Ok((out, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::warp::MeshOptions;

    /// A 20 px square moved right by `dx`.
    fn square(dx: f64) -> Vec<DVec2> {
        [(10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0)]
            .map(|(x, y)| DVec2::new(x + dx, y))
            .to_vec()
    }

    /// The square's canonical mesh.
    fn square_mesh() -> CanonicalMesh {
        CanonicalMesh::new(
            &square(0.0),
            MeshOptions::default().with_interior_spacing_px(5.0),
        )
        .unwrap()
    }

    #[test]
    fn the_blend_alone_is_the_weighted_textures_clamped() {
        let mesh = square_mesh();
        let red = PremulImage::from_pixels(64, 40, vec![[255, 0, 0, 255]; 64 * 40]).unwrap();
        let blue = PremulImage::from_pixels(64, 40, vec![[0, 0, 255, 255]; 64 * 40]).unwrap();
        let mut v = Vec::new();
        mesh.vertices_for(&square(0.0), &mut v).unwrap();
        let textures = [
            CanonicalTexture::new(&mesh, &red, &v).unwrap(),
            CanonicalTexture::new(&mesh, &blue, &v).unwrap(),
        ];
        let both = |weights| TextureBlend::new(&textures, weights);
        let mut warper = BlendWarper::new();
        let mut out = PremulImage::new(1, 1).unwrap();
        let first = TextureBlend::chosen(&textures, &[0], &[1.0]);
        warper.blend_into(&mesh, first, &mut out).unwrap();
        assert_eq!(out.pixels(), textures[0].image().pixels());
        warper
            .blend_into(&mesh, both(&[0.5, 0.5]), &mut out)
            .unwrap();
        let (w, _) = mesh.frame().dimensions();
        let centre = (10 * w + 10) as usize;
        assert_eq!(out.pixels()[centre], [128, 0, 128, 255]);
        // Extrapolating weights are clamped into valid premultiplied RGBA.
        warper
            .blend_into(&mesh, both(&[-3.0, 4.0]), &mut out)
            .unwrap();
        assert_eq!(out.pixels()[centre], [0, 0, 255, 255]);
        assert!(
            out.pixels()
                .iter()
                .all(|p| p[..3].iter().all(|&c| c <= p[3]))
        );
        assert!(matches!(
            warper.blend_into(
                &mesh,
                TextureBlend::chosen(&textures, &[1], &[f64::NAN]),
                &mut out
            ),
            Err(WarpError::NonFiniteWeight { index: 0, .. })
        ));
        assert_eq!(
            warper.blend_into(&mesh, TextureBlend::new(&[], &[]), &mut out),
            Err(WarpError::NoTextures)
        );
        assert_eq!(
            warper.blend_into(
                &mesh,
                TextureBlend::chosen(&textures, &[1, 2], &[0.5, 0.5]),
                &mut out
            ),
            Err(WarpError::TextureIndex {
                term: 1,
                texture: 2,
                count: 2
            })
        );
        assert_eq!(
            warper.blend_into(&mesh, both(&[1.0]), &mut out),
            Err(WarpError::WeightCount {
                textures: 2,
                weights: 1
            })
        );
    }

    #[test]
    fn pruned_terms_move_no_channel_by_more_than_one_level() {
        let mesh = square_mesh();
        let mut v = Vec::new();
        mesh.vertices_for(&square(0.0), &mut v).unwrap();
        // 40 noisy textures; weights like a set's cardinal ones: a few large, many small of
        // either sign.
        let mut s = 9u64;
        let mut next = move || {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (s >> 33) as u32
        };
        let textures: Vec<CanonicalTexture> = (0..40)
            .map(|_| {
                let px = (0..64 * 40)
                    .map(|_| {
                        let a = (next() % 256) as u8;
                        [0, 1, 2]
                            .map(|_| (next() % (u32::from(a) + 1)) as u8)
                            .into_iter()
                            .chain([a])
                            .collect::<Vec<u8>>()
                            .try_into()
                            .unwrap()
                    })
                    .collect();
                let img = PremulImage::from_pixels(64, 40, px).unwrap();
                CanonicalTexture::new(&mesh, &img, &v).unwrap()
            })
            .collect();
        let all: Vec<usize> = (0..textures.len()).rev().collect();
        let weights: Vec<f64> = (0..textures.len())
            .map(|k| {
                let sign = if next() % 2 == 0 { 1.0 } else { -1.0 };
                match k {
                    0 => 0.6,
                    1 => 0.3,
                    2 => 0.0,
                    _ => sign * 0.4 * 0.7_f64.powi(k as i32),
                }
            })
            .collect();
        let mut pruner = TermPruner::new();
        let (mut warper, mut full_warper) = (BlendWarper::new(), BlendWarper::new());
        let (mut out, mut full) = (
            PremulImage::new(1, 1).unwrap(),
            PremulImage::new(1, 1).unwrap(),
        );
        let (mut warped, mut full_warped) = (
            PremulImage::new(64, 40).unwrap(),
            PremulImage::new(64, 40).unwrap(),
        );
        mesh.vertices_for(&square(6.0), &mut v).unwrap();
        for levels in [0.0, 0.5, 0.99] {
            let (mut idx, mut w) = (all.clone(), weights.clone());
            let dropped = pruner.prune(&mut idx, &mut w, levels);
            assert!(dropped <= levels / 255.0, "{levels}: {dropped}");
            // The zero weight always goes; past that, only what the budget allows.
            assert!(!w.contains(&0.0));
            if levels > 0.0 {
                assert!(idx.len() < all.len() - 10, "{levels}: {} kept", idx.len());
            } else {
                assert_eq!(idx.len(), all.len() - 1);
            }
            // The kept terms keep their order.
            let kept: Vec<usize> = all.iter().copied().filter(|i| idx.contains(i)).collect();
            assert_eq!(idx, kept);
            let pruned = TextureBlend::chosen(&textures, &idx, &w);
            let whole = TextureBlend::chosen(&textures, &all, &weights);
            warper.blend_into(&mesh, pruned, &mut out).unwrap();
            full_warper.blend_into(&mesh, whole, &mut full).unwrap();
            warper.warp_into(&mesh, pruned, &v, &mut warped).unwrap();
            full_warper
                .warp_into(&mesh, whole, &v, &mut full_warped)
                .unwrap();
            for (a, b) in [(&out, &full), (&warped, &full_warped)] {
                let worst = a
                    .pixels()
                    .as_flattened()
                    .iter()
                    .zip(b.pixels().as_flattened())
                    .map(|(&x, &y)| x.abs_diff(y))
                    .max()
                    .unwrap();
                assert!(worst <= 1, "{levels}: {worst}");
            }
        }
        // Nothing but zeros is dropped without a budget.
        let (mut idx, mut w) = (vec![4, 5, 6], vec![0.5, 0.0, 1e-9]);
        assert_eq!(pruner.prune(&mut idx, &mut w, f64::NAN), 0.0);
        assert_eq!((idx, w), (vec![4, 6], vec![0.5, 1e-9]));
    }

    /// The fused and the unfused blend agree to float rounding (they differ only in whether
    /// each multiply-add rounds once or twice).
    #[test]
    fn fused_and_unfused_blends_agree() {
        let texels: Vec<Vec<u8>> = (0..3)
            .map(|k| {
                (0..4 * 300)
                    .map(|i| ((i * 7 + k * 91) % 256) as u8)
                    .collect()
            })
            .collect();
        let group: Vec<(&[u8], f32)> = texels
            .iter()
            .zip([0.7f32, -0.2, 0.5])
            .map(|(t, w)| (t.as_slice(), w))
            .collect();
        let runs = [(3, 77), (80, 81), (100, 300)];
        let (mut fused, mut unfused) = (vec![0f32; 4 * 300], vec![0f32; 4 * 300]);
        add_group::<true>(&runs, &group, &mut fused, true);
        add_group::<false>(&runs, &group, &mut unfused, true);
        for (i, (a, b)) in fused.iter().zip(&unfused).enumerate() {
            assert!((a - b).abs() <= 1e-4, "channel {i}: {a} vs {b}");
        }
        // Outside the runs the buffer is untouched; inside, the values are the blend.
        assert_eq!(fused[4 * 90], 0.0);
        let want = 0.7 * f32::from(texels[0][4 * 5]) - 0.2 * f32::from(texels[1][4 * 5])
            + 0.5 * f32::from(texels[2][4 * 5]);
        assert!((fused[4 * 5] - want).abs() < 1e-3);
    }
}
