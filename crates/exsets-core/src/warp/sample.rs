//! Bilinear sampling, the per-pixel kernel of the rasteriser: one sample at a point, and a
//! span of samples stepped in fixed point.
//!
//! Source coordinates are fixed point with [`FRAC_BITS`] fractional bits, offset by half a
//! texel (`f = u - 0.5`, so texel `i`'s centre is at `f = i`): the integer part names the
//! top-left texel of the bilinear footprint and the fraction is the interpolation weight.
//! Along a span the coordinates step by an exact integer, so the footprint of every sample
//! is known from the two ends and the inner loop needs no per-pixel range test.

use glam::Vec4;

use super::PremulImage;

/// Fractional bits of fixed-point source coordinates: 2⁻³² texel, far below what 8-bit
/// output can show, and exact integer stepping along a span of any length.
pub(crate) const FRAC_BITS: u32 = 32;
const ONE: f64 = (1u64 << FRAC_BITS) as f64;
/// Bits of the fraction kept for the interpolation weight: all that an `f32` holds.
const WEIGHT_BITS: u32 = 24;
const INV_WEIGHT_ONE: f32 = 1.0 / (1u32 << WEIGHT_BITS) as f32;

/// A texel type a [`Grid`] can hold: premultiplied RGBA in 0–255 units.
pub(crate) trait Texel: Copy {
    fn rgba(self) -> Vec4;
}

impl Texel for [u8; 4] {
    #[inline(always)]
    fn rgba(self) -> Vec4 {
        texel_u8(self)
    }
}

impl Texel for Vec4 {
    #[inline(always)]
    fn rgba(self) -> Vec4 {
        self
    }
}

/// A row-major grid of texels, sampled bilinearly; a `Copy` view, so that the sampling loops
/// keep its fields in registers.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid<'a, T> {
    texels: &'a [T],
    width: u32,
    height: u32,
}

impl<'a, T: Texel> Grid<'a, T> {
    /// The grid of `width × height` texels; `texels.len()` must be `width * height`.
    pub(crate) fn new(texels: &'a [T], width: u32, height: u32) -> Self {
        assert_eq!(texels.len(), width as usize * height as usize, "grid size");
        Self {
            texels,
            width,
            height,
        }
    }

    /// `(width, height)` in texels.
    #[inline(always)]
    fn size(self) -> (usize, usize) {
        (self.width as usize, self.height as usize)
    }

    /// Texel `i` (row-major), `i < width * height`.
    #[inline(always)]
    fn texel(self, i: usize) -> Vec4 {
        self.texels[i].rgba()
    }

    /// Texels `i`, `i + 1`, `i + width` and `i + width + 1` (transparent if the caller, who
    /// guarantees they exist, were wrong).
    #[inline(always)]
    fn quad(self, i: usize) -> [Vec4; 4] {
        let w = self.width as usize;
        match self.texels.get(i..i.saturating_add(w + 2)) {
            Some(q) => [q[0], q[1], q[w], q[w + 1]].map(T::rgba),
            None => [Vec4::ZERO; 4],
        }
    }

    /// [`Self::quad`] at a 32-bit index from a span whose footprints were checked to lie in
    /// the grid: the end of the range cannot overflow, so a single comparison checks all four
    /// texels (and a failed one is a bug of the caller, not of the caller's data).
    #[inline(always)]
    fn quad32(self, i: u32) -> [Vec4; 4] {
        let (i, w) = (i as usize, self.width as usize);
        let q = &self.texels[i..i + w + 2];
        [q[0], q[1], q[w], q[w + 1]].map(T::rgba)
    }
}

impl<'a> From<&'a PremulImage> for Grid<'a, [u8; 4]> {
    fn from(image: &'a PremulImage) -> Self {
        Self::new(image.pixels(), image.width(), image.height())
    }
}

/// An empty grid: every sample is transparent (for rasterising coverage alone).
pub(crate) const TRANSPARENT: Grid<'static, Vec4> = Grid {
    texels: &[],
    width: 0,
    height: 0,
};

#[inline(always)]
pub(crate) fn texel_u8(p: [u8; 4]) -> Vec4 {
    Vec4::new(
        f32::from(p[0]),
        f32::from(p[1]),
        f32::from(p[2]),
        f32::from(p[3]),
    )
}

/// `x` (texels) in fixed point, rounded; saturates far outside any image.
#[inline(always)]
pub(crate) fn to_fixed(x: f64) -> i64 {
    // Round half away from zero without a libm call; `as` saturates.
    let t = x * ONE;
    (t + if t < 0.0 { -0.5 } else { 0.5 }) as i64
}

/// The interpolation weight of a fixed-point coordinate.
#[inline(always)]
fn weight(f: i64) -> f32 {
    // The fraction is the low FRAC_BITS bits; its top WEIGHT_BITS convert exactly (and
    // through `i32`, one instruction).
    (((f as u32) >> (FRAC_BITS - WEIGHT_BITS)) as i32) as f32 * INV_WEIGHT_ONE
}

#[inline(always)]
fn bilinear([t00, t10, t01, t11]: [Vec4; 4], tx: f32, ty: f32) -> Vec4 {
    let top = t00 + (t10 - t00) * tx;
    let bottom = t01 + (t11 - t01) * tx;
    top + (bottom - top) * ty
}

/// The bilinear sample at fixed-point coordinates `(fx, fy)` (see the module docs);
/// texels outside the grid read as transparent.
#[inline(always)]
pub(crate) fn sample_fixed<T: Texel>(s: Grid<'_, T>, fx: i64, fy: i64) -> Vec4 {
    let (w, h) = s.size();
    let (xi, yi) = (fx >> FRAC_BITS, fy >> FRAC_BITS);
    let texels = if xi >= 0 && yi >= 0 && xi + 1 < w as i64 && yi + 1 < h as i64 {
        s.quad(yi as usize * w + xi as usize)
    } else {
        let at = |x: i64, y: i64| {
            if x >= 0 && y >= 0 && x < w as i64 && y < h as i64 {
                s.texel(y as usize * w + x as usize)
            } else {
                Vec4::ZERO
            }
        };
        [
            at(xi, yi),
            at(xi + 1, yi),
            at(xi, yi + 1),
            at(xi + 1, yi + 1),
        ]
    };
    bilinear(texels, weight(fx), weight(fy))
}

/// The bilinear sample at the source point `(u, v)` (pixel units, centres at half-integers).
#[inline(always)]
pub(crate) fn sample_at<T: Texel>(s: Grid<'_, T>, u: f64, v: f64) -> Vec4 {
    sample_fixed(s, to_fixed(u - 0.5), to_fixed(v - 0.5))
}

/// Clamps to the valid premultiplied range: `0 ≤ a ≤ 255`, `0 ≤ c ≤ a` (NaN reads as 0).
#[inline(always)]
#[expect(
    clippy::manual_clamp,
    reason = "NaN must read as 0; `f32::clamp` keeps it"
)]
pub(crate) fn clamp_premul(v: Vec4) -> Vec4 {
    let a = v.w.max(0.0).min(255.0);
    // `max` returns its argument when `v` is NaN.
    v.max(Vec4::ZERO).min(Vec4::splat(a))
}

/// Clamps to the valid premultiplied range and rounds to 8 bits (half up).
#[inline(always)]
pub(crate) fn store(v: Vec4) -> [u8; 4] {
    to_u8(clamp_premul(v))
}

/// `2²³`: adding it to an `f32` in `[0, 2²³)` rounds it to an integer, held in the low
/// mantissa bits.
const MAGIC: f32 = 8_388_608.0;

/// Rounds channels in `[0, 255]` half up, as `(c + 0.5) as u8` does, but in vector
/// registers: the float → integer conversion is done by the `MAGIC` addition (which rounds
/// to nearest even), corrected to rounding down, and read from the bits.
#[inline(always)]
fn to_u8(c: Vec4) -> [u8; 4] {
    let y = c + Vec4::splat(0.5);
    let nearest = (y + Vec4::splat(MAGIC)) - Vec4::splat(MAGIC);
    let floor = nearest - Vec4::select(nearest.cmpgt(y), Vec4::ONE, Vec4::ZERO);
    let bits: [u32; 4] = bytemuck::cast(floor + Vec4::splat(MAGIC));
    bits.map(|b| b as u8)
}

/// Pixels per batch of a span: their texel indices and weights are computed together (the
/// compiler vectorises that), then each pixel is sampled and packed.
const BATCH: usize = 8;

/// The texel indices and interpolation weights of a batch of pixels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Batch {
    /// `row · width + col` of each footprint's top-left texel (wrapping).
    index: [u32; BATCH],
    tx: [f32; BATCH],
    ty: [f32; BATCH],
}

/// The per-pixel arithmetic of a span, by the fastest means the instruction set offers.
/// Every implementation gives the same bits as [`Portable`].
pub(crate) trait Kernel: Copy {
    /// Per-span constants of [`Self::batch`].
    type Steps: Copy;

    /// The constants for steps `(du, dv)` per pixel.
    fn steps(self, du: i64, dv: i64) -> Self::Steps;

    /// The batch of pixels `j = 0..BATCH` at fixed-point coordinates `(u + j·du, v + j·dv)`
    /// (wrapping), in a grid of `width` texels per row.
    fn batch(self, steps: Self::Steps, u: i64, v: i64, width: u32) -> Batch;

    /// Clamps a colour to the valid premultiplied range and rounds it to 8 bits, half up:
    /// [`store`].
    fn pack(self, v: Vec4) -> [u8; 4];

    /// Two pixels: each the packed bilinear sample of its four texels at its weights.
    #[inline(always)]
    fn pair(self, a: [Vec4; 4], b: [Vec4; 4], wa: (f32, f32), wb: (f32, f32)) -> [[u8; 4]; 2] {
        [
            self.pack(bilinear(a, wa.0, wa.1)),
            self.pack(bilinear(b, wb.0, wb.1)),
        ]
    }
}

/// [`Kernel`] in plain Rust, for any instruction set.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Portable;

impl Kernel for Portable {
    type Steps = (i64, i64);

    #[inline(always)]
    fn steps(self, du: i64, dv: i64) -> (i64, i64) {
        (du, dv)
    }

    #[inline(always)]
    fn batch(self, (du, dv): (i64, i64), mut u: i64, mut v: i64, width: u32) -> Batch {
        let mut b = Batch {
            index: [0; BATCH],
            tx: [0.0; BATCH],
            ty: [0.0; BATCH],
        };
        for ((i, x), y) in b.index.iter_mut().zip(&mut b.tx).zip(&mut b.ty) {
            let (col, row) = ((u >> FRAC_BITS) as u32, (v >> FRAC_BITS) as u32);
            *i = row.wrapping_mul(width).wrapping_add(col);
            (*x, *y) = (weight(u), weight(v));
            u = u.wrapping_add(du);
            v = v.wrapping_add(dv);
        }
        b
    }

    #[inline(always)]
    fn pack(self, v: Vec4) -> [u8; 4] {
        store(v)
    }
}

/// [`Kernel`] with AVX2 for the batch (both coordinates of 8 pixels in four 64-bit lanes
/// twice) and SSE2's conversions for the packing: truncation of `c + 0.5` and saturating
/// packs to bytes (which also clamp to 255).
#[cfg(target_arch = "x86_64")]
impl Kernel for pulp::x86::V3 {
    /// Per coordinate, the offsets `j · d` of pixels `[0, 1, 4, 5]` and `[2, 3, 6, 7]`:
    /// the order in which taking the odd (or even) 32-bit halves of two 256-bit vectors
    /// lane by lane yields pixels `0..8`.
    type Steps = [(std::arch::x86_64::__m256i, std::arch::x86_64::__m256i); 2];

    #[inline(always)]
    fn steps(self, du: i64, dv: i64) -> Self::Steps {
        let avx = self.avx;
        let (u, v) = (du, dv);
        let m = i64::wrapping_mul;
        [
            (
                avx._mm256_set_epi64x(m(u, 5), m(u, 4), u, 0),
                avx._mm256_set_epi64x(m(u, 7), m(u, 6), m(u, 3), m(u, 2)),
            ),
            (
                avx._mm256_set_epi64x(m(v, 5), m(v, 4), v, 0),
                avx._mm256_set_epi64x(m(v, 7), m(v, 6), m(v, 3), m(v, 2)),
            ),
        ]
    }

    #[inline(always)]
    fn batch(self, [su, sv]: Self::Steps, u: i64, v: i64, width: u32) -> Batch {
        let (avx, avx2) = (self.avx, self.avx2);
        let (col, tx) = split_v3(self, u, su);
        let (row, ty) = split_v3(self, v, sv);
        let w = avx._mm256_set1_epi32(width as i32);
        let index = avx2._mm256_add_epi32(avx2._mm256_mullo_epi32(row, w), col);
        Batch {
            index: bytemuck::cast(index),
            tx: bytemuck::cast(tx),
            ty: bytemuck::cast(ty),
        }
    }

    /// Both pixels in one 256-bit register, half each: the same operations lane by lane.
    #[inline(always)]
    fn pair(self, a: [Vec4; 4], b: [Vec4; 4], wa: (f32, f32), wb: (f32, f32)) -> [[u8; 4]; 2] {
        let avx = self.avx;
        let join = |k: usize| join_v3(self, a[k], b[k]);
        let (t00, t10, t01, t11) = (join(0), join(1), join(2), join(3));
        let tx = join_v3(self, Vec4::splat(wa.0), Vec4::splat(wb.0));
        let ty = join_v3(self, Vec4::splat(wa.1), Vec4::splat(wb.1));
        let top = lerp_v3(self, t00, t10, tx);
        let bottom = lerp_v3(self, t01, t11, tx);
        let v = lerp_v3(self, top, bottom, ty);
        // As `pack`, per 128-bit half.
        let v = avx._mm256_min_ps(
            avx._mm256_max_ps(v, avx._mm256_set1_ps(0.0)),
            avx._mm256_set1_ps(255.0),
        );
        let alpha = avx._mm256_permute_ps::<0xFF>(v);
        let c = avx._mm256_add_ps(avx._mm256_min_ps(v, alpha), avx._mm256_set1_ps(0.5));
        let i = avx._mm256_cvttps_epi32(c);
        let avx2 = self.avx2;
        let w = avx2._mm256_packs_epi32(i, i);
        let bytes = avx2._mm256_packus_epi16(w, w);
        [
            avx2._mm256_cvtsi256_si32(bytes).to_le_bytes(),
            avx2._mm256_extract_epi32::<4>(bytes).to_le_bytes(),
        ]
    }

    #[inline(always)]
    fn pack(self, v: Vec4) -> [u8; 4] {
        use std::arch::x86_64::__m128;
        // NaN reads as 0 (`max` returns its second operand then); the upper clamp keeps the
        // conversion in range.
        let v = v.max(Vec4::ZERO).min(Vec4::splat(255.0));
        let c = v.min(Vec4::splat(v.w)) + Vec4::splat(0.5);
        let sse2 = self.sse2;
        let i = sse2._mm_cvttps_epi32(__m128::from(c));
        let w = sse2._mm_packs_epi32(i, i);
        let b = sse2._mm_packus_epi16(w, w);
        sse2._mm_cvtsi128_si32(b).to_le_bytes()
    }
}

/// `[lo | hi]` in one 256-bit register.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn join_v3(simd: pulp::x86::V3, lo: Vec4, hi: Vec4) -> std::arch::x86_64::__m256 {
    use std::arch::x86_64::__m128;
    simd.avx
        ._mm256_setr_m128(__m128::from(lo), __m128::from(hi))
}

/// `p + (q - p) · t`, lane by lane, as [`bilinear`] computes it.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn lerp_v3(
    simd: pulp::x86::V3,
    p: std::arch::x86_64::__m256,
    q: std::arch::x86_64::__m256,
    t: std::arch::x86_64::__m256,
) -> std::arch::x86_64::__m256 {
    let avx = simd.avx;
    avx._mm256_add_ps(p, avx._mm256_mul_ps(avx._mm256_sub_ps(q, p), t))
}

/// The high words and interpolation weights of the 8 fixed-point coordinates
/// `p + offsets` (see [`Kernel::Steps`] for `pulp::x86::V3`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn split_v3(
    simd: pulp::x86::V3,
    p: i64,
    (a, b): (std::arch::x86_64::__m256i, std::arch::x86_64::__m256i),
) -> (std::arch::x86_64::__m256i, std::arch::x86_64::__m256) {
    let (avx, avx2) = (simd.avx, simd.avx2);
    let base = avx._mm256_set1_epi64x(p);
    let a = avx._mm256_castsi256_ps(avx2._mm256_add_epi64(base, a));
    let b = avx._mm256_castsi256_ps(avx2._mm256_add_epi64(base, b));
    let high = avx._mm256_castps_si256(avx._mm256_shuffle_ps::<0xDD>(a, b));
    let low = avx._mm256_castps_si256(avx._mm256_shuffle_ps::<0x88>(a, b));
    let top = avx2._mm256_srli_epi32::<{ (FRAC_BITS - WEIGHT_BITS) as i32 }>(low);
    let w = avx._mm256_mul_ps(
        avx._mm256_cvtepi32_ps(top),
        avx._mm256_set1_ps(INV_WEIGHT_ONE),
    );
    (high, w)
}

/// Fills `out` with the samples at fixed-point coordinates `(fx + i·dfx, fy + i·dfy)`,
/// `i = 0..out.len()`, stored as by [`store`]; `steps` is `kernel.steps(dfx, dfy)`.
///
/// When the footprints of both ends lie inside the grid, all do (the coordinates are affine
/// in `i`), and the loop reads the four texels without range tests.
#[inline(always)]
pub(crate) fn sample_span<T: Texel, K: Kernel>(
    s: Grid<'_, T>,
    (fx, fy): (i64, i64),
    (dfx, dfy): (i64, i64),
    steps: K::Steps,
    out: &mut [[u8; 4]],
    kernel: K,
) {
    let Some(last) = out.len().checked_sub(1) else {
        return;
    };
    let (w, h) = s.size();
    let within = |f: i64, d: i64, size: usize| {
        // The footprint's top-left texel t needs 0 ≤ t and t + 1 < size.
        let limit = (size as i64 - 1).min(i64::MAX >> FRAC_BITS) << FRAC_BITS;
        let end = (last as i64).checked_mul(d).and_then(|s| s.checked_add(f));
        end.is_some_and(|end| f.min(end) >= 0 && f.max(end) < limit)
    };
    // 32-bit texel indices suffice below 2³² texels.
    let fast = within(fx, dfx, w) && within(fy, dfy, h) && u32::try_from(s.texels.len()).is_ok();
    if fast {
        let (mut u, mut v) = (fx, fy);
        let batch = BATCH as i64;
        for chunk in out.chunks_mut(BATCH) {
            // In range for the pixels of the chunk; past its end the values are unused.
            let b = kernel.batch(steps, u, v, w as u32);
            let last = chunk.len() - 1;
            let mut pairs = chunk.chunks_exact_mut(2);
            for (j, pair) in (&mut pairs).enumerate() {
                let (a, c) = (2 * j, 2 * j + 1);
                let [pa, pc] = kernel.pair(
                    s.quad32(b.index[a]),
                    s.quad32(b.index[c]),
                    (b.tx[a], b.ty[a]),
                    (b.tx[c], b.ty[c]),
                );
                pair.copy_from_slice(&[pa, pc]);
            }
            if let [px] = pairs.into_remainder() {
                *px = kernel.pack(bilinear(s.quad32(b.index[last]), b.tx[last], b.ty[last]));
            }
            u = u.wrapping_add(dfx.wrapping_mul(batch));
            v = v.wrapping_add(dfy.wrapping_mul(batch));
        }
    } else {
        let (mut u, mut v) = (fx, fy);
        for px in out {
            *px = kernel.pack(sample_fixed(s, u, v));
            u = u.saturating_add(dfx);
            v = v.saturating_add(dfy);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn store_clamps_to_premultiplied_range() {
        assert_eq!(store(Vec4::new(300.0, -5.0, 100.0, 90.0)), [90, 0, 90, 90]);
        assert_eq!(store(Vec4::new(10.0, 10.0, 10.0, 400.0)), [10, 10, 10, 255]);
        assert_eq!(store(Vec4::splat(f32::NAN)), [0; 4]);
        assert_eq!(
            store(Vec4::new(f32::NAN, 20.0, 30.0, 40.0)),
            [0, 20, 30, 40]
        );
        // Half up, like `(c + 0.5) as u8`, for every representable step near the ties.
        for i in 0..=255 * 64 {
            let c = i as f32 / 64.0;
            let want = (c + 0.5) as u8;
            assert_eq!(store(Vec4::splat(c)), [want; 4], "{c}");
            let below = f32::from_bits(c.to_bits().saturating_sub(1)).max(0.0);
            assert_eq!(
                store(Vec4::splat(below)),
                [(below + 0.5) as u8; 4],
                "{below}"
            );
        }
    }

    /// The x86 kernel gives exactly the portable one's bytes: packing (clamping and NaN
    /// included) and batches.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn simd_pack_equals_store() {
        let Some(v3) = pulp::x86::V3::try_new() else {
            return;
        };
        let values = [
            -1e30,
            -300.0,
            -0.5,
            -0.0,
            0.0,
            0.25,
            0.5,
            0.75,
            1.5,
            2.5,
            127.5,
            128.49999,
            254.5,
            254.99,
            255.0,
            255.5,
            256.0,
            1e9,
            3e9,
            1e30,
            f32::INFINITY,
            f32::NAN,
        ];
        for &r in &values {
            for &a in &values {
                let v = Vec4::new(r, a * 0.5, 200.0, a);
                assert_eq!(v3.pack(v), store(v), "{v}");
            }
        }
        let w = 1000;
        for (u, v, du, dv) in [
            (0, 0, 1 << 31, 3 << 30),
            (
                5 << 32 | 12345,
                7 << 32 | 999,
                -(1 << 29) - 17,
                (1 << 33) + 5,
            ),
            (i64::MAX - 3, i64::MIN + 5, i64::MAX / 3, -7),
        ] {
            let (a, b) = (
                v3.batch(v3.steps(du, dv), u, v, w),
                Portable.batch(Portable.steps(du, dv), u, v, w),
            );
            assert_eq!(
                (a.index, a.tx, a.ty),
                (b.index, b.tx, b.ty),
                "{u} {v} {du} {dv}"
            );
        }
    }

    #[test]
    fn fixed_point_rounds_to_nearest() {
        assert_eq!(to_fixed(1.0), 1 << FRAC_BITS);
        assert_eq!(to_fixed(-1.0), -(1 << FRAC_BITS));
        assert_eq!(to_fixed(2.5) >> FRAC_BITS, 2);
        assert_eq!(to_fixed(-0.25) >> FRAC_BITS, -1);
        assert_eq!(to_fixed(1e300), i64::MAX);
        assert!((weight(to_fixed(3.75)) - 0.75).abs() < 1e-7);
    }

    /// The span kernel equals one [`sample_fixed`] per pixel, on the fast path and on the
    /// range-checked one (steps that leave the image).
    #[test]
    fn span_matches_pointwise_samples() {
        let px: Vec<[u8; 4]> = (0..12 * 9)
            .map(|i| {
                let a = (i * 37 % 200 + 55) as u8;
                [a / 3, a / 2, a, a]
            })
            .collect();
        let img = PremulImage::from_pixels(12, 9, px).unwrap();
        for (start, step, n) in [
            ((0.3, 0.9), (0.37, 0.11), 25),
            ((1.0, 2.0), (0.0, 0.25), 20),
            ((10.2, 7.9), (-0.41, -0.3), 30),
            ((-3.0, 4.0), (0.5, 0.0), 40),
            ((5.0, -1.5), (0.0, 0.3), 40),
        ] {
            let f = (to_fixed(start.0), to_fixed(start.1));
            let d = (to_fixed(step.0), to_fixed(step.1));
            let mut out = vec![[0u8; 4]; n];
            sample_span(Grid::from(&img), f, d, d, &mut out, Portable);
            #[cfg(target_arch = "x86_64")]
            if let Some(v3) = pulp::x86::V3::try_new() {
                let mut simd = vec![[0u8; 4]; n];
                sample_span(Grid::from(&img), f, d, v3.steps(d.0, d.1), &mut simd, v3);
                assert_eq!(simd, out);
            }
            for (i, &got) in out.iter().enumerate() {
                let i = i as i64;
                let want = store(sample_fixed(Grid::from(&img), f.0 + i * d.0, f.1 + i * d.1));
                assert_eq!(got, want, "sample {i} of span from {start:?}");
            }
        }
    }
}
