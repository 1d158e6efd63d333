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

/// A row-major grid of premultiplied texels in 0–255 units, sampled bilinearly.
pub(crate) trait Sampler {
    /// `(width, height)` in texels.
    fn size(&self) -> (usize, usize);
    /// Texel `i` (row-major), `i < width * height`.
    fn texel(&self, i: usize) -> Vec4;
    /// Texels `i`, `i + 1`, `i + width` and `i + width + 1`; the caller guarantees all four
    /// exist.
    fn quad(&self, i: usize) -> [Vec4; 4];
}

#[inline(always)]
pub(crate) fn texel_u8(p: [u8; 4]) -> Vec4 {
    Vec4::new(
        f32::from(p[0]),
        f32::from(p[1]),
        f32::from(p[2]),
        f32::from(p[3]),
    )
}

impl Sampler for PremulImage {
    #[inline(always)]
    fn size(&self) -> (usize, usize) {
        (self.width() as usize, self.height() as usize)
    }

    #[inline(always)]
    fn texel(&self, i: usize) -> Vec4 {
        texel_u8(self.pixels()[i])
    }

    #[inline(always)]
    fn quad(&self, i: usize) -> [Vec4; 4] {
        let (w, px) = (self.width() as usize, self.pixels());
        let (top, bottom) = (&px[i..i + 2], &px[i + w..i + w + 2]);
        [top[0], top[1], bottom[0], bottom[1]].map(texel_u8)
    }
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
pub(crate) fn sample_fixed<S: Sampler>(s: &S, fx: i64, fy: i64) -> Vec4 {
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
pub(crate) fn sample_at<S: Sampler>(s: &S, u: f64, v: f64) -> Vec4 {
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

/// Fills `out` with the samples at fixed-point coordinates `(fx + i·dfx, fy + i·dfy)`,
/// `i = 0..out.len()`, stored as by [`store`].
///
/// When the footprints of both ends lie inside the grid, all do (the coordinates are affine
/// in `i`), and the loop reads the four texels without range tests.
#[inline(always)]
pub(crate) fn sample_span<S: Sampler>(
    s: &S,
    (fx, fy): (i64, i64),
    (dfx, dfy): (i64, i64),
    out: &mut [[u8; 4]],
) {
    let Some(last) = out.len().checked_sub(1) else {
        return;
    };
    let (w, h) = s.size();
    let within = |f: i64, d: i64, size: usize| {
        let (first, end) = (i128::from(f), i128::from(f) + i128::from(d) * last as i128);
        // The footprint's top-left texel t needs 0 ≤ t and t + 1 < size.
        let limit = (size as i128 - 1) << FRAC_BITS;
        first.min(end) >= 0 && first.max(end) < limit
    };
    let fast = within(fx, dfx, w) && within(fy, dfy, h);
    let (mut u, mut v) = (fx, fy);
    if fast {
        for px in out {
            let i = (v >> FRAC_BITS) as usize * w + (u >> FRAC_BITS) as usize;
            *px = store(bilinear(s.quad(i), weight(u), weight(v)));
            // Past the last sample the values are unused; wrapping keeps them harmless.
            u = u.wrapping_add(dfx);
            v = v.wrapping_add(dfy);
        }
    } else {
        for px in out {
            *px = store(sample_fixed(s, u, v));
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
            sample_span(&img, f, d, &mut out);
            for (i, &got) in out.iter().enumerate() {
                let i = i as i64;
                let want = store(sample_fixed(&img, f.0 + i * d.0, f.1 + i * d.1));
                assert_eq!(got, want, "sample {i} of span from {start:?}");
            }
        }
    }
}
