//! [`PremulImage`]: the premultiplied-alpha RGBA8 image every warp reads and writes.

use image::RgbaImage;

use super::WarpError;

/// An RGBA image with 8 bits per channel and **premultiplied** alpha, stored row-major with
/// interleaved channels (`[r, g, b, a]` per pixel, `0 ≤ r, g, b ≤ a`).
///
/// Premultiplied alpha makes bilinear sampling and weighted blending plain linear operations;
/// 8-bit channels keep 16 textures of a few hundred pixels square inside the last-level cache,
/// which the synthesis fast path depends on.
///
/// Pixel `(x, y)` covers the square `[x, x + 1) × [y, y + 1)`; its centre is `(x + 0.5, y + 0.5)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PremulImage {
    width: u32,
    height: u32,
    pixels: Vec<[u8; 4]>,
}

impl PremulImage {
    /// A fully transparent image.
    ///
    /// # Errors
    /// [`WarpError::EmptyImage`] when `width` or `height` is zero.
    pub fn new(width: u32, height: u32) -> Result<Self, WarpError> {
        check_size("image", width, height)?;
        Ok(Self {
            width,
            height,
            pixels: vec![[0; 4]; width as usize * height as usize],
        })
    }

    /// Wraps premultiplied pixels, row-major.
    ///
    /// Values with a colour channel above alpha are accepted as they are (they are not valid
    /// premultiplied colours, but sampling stays well defined).
    ///
    /// # Errors
    /// [`WarpError::EmptyImage`] for a zero size, [`WarpError::BufferLength`] when
    /// `pixels.len() != width * height`.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<[u8; 4]>) -> Result<Self, WarpError> {
        check_size("image", width, height)?;
        let expected = width as usize * height as usize;
        if pixels.len() != expected {
            return Err(WarpError::BufferLength {
                expected,
                found: pixels.len(),
            });
        }
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// Converts a straight-alpha image (as [`image`] stores it), rounding to nearest.
    ///
    /// # Errors
    /// [`WarpError::EmptyImage`] for a zero-size image.
    pub fn from_rgba(straight: &RgbaImage) -> Result<Self, WarpError> {
        let (width, height) = straight.dimensions();
        check_size("image", width, height)?;
        let mut pixels = vec![[0u8; 4]; width as usize * height as usize];
        premultiply_bytes(straight.as_raw(), pixels.as_flattened_mut());
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// Converts back to straight alpha, rounding to nearest; fully transparent pixels become
    /// `[0, 0, 0, 0]`.
    #[must_use]
    pub fn to_rgba(&self) -> RgbaImage {
        let mut out = RgbaImage::new(self.width, self.height);
        for (dst, &[r, g, b, a]) in out.pixels_mut().zip(&self.pixels) {
            dst.0 = [unpremul(r, a), unpremul(g, a), unpremul(b, a), a];
        }
        out
    }

    /// Writes row `y` as straight 8-bit RGBA into `out` (four bytes a pixel, as many pixels
    /// as both hold): the pixels as [`Self::to_rgba`] gives them, or composited over the
    /// opaque colour `background` as [`Self::draw_over`] rounds it. For writing an image a
    /// row at a time, without a straight copy of the whole. A row past the image writes
    /// nothing.
    pub fn straight_row_into(&self, y: u32, background: Option<[u8; 3]>, out: &mut [u8]) {
        let Some(row) = self.pixels.chunks(self.width as usize).nth(y as usize) else {
            return;
        };
        for (dst, &[r, g, b, a]) in out.chunks_exact_mut(4).zip(row) {
            let pixel = match background {
                None => [unpremul(r, a), unpremul(g, a), unpremul(b, a), a],
                // Over an opaque backdrop the result is opaque, and its premultiplied colour
                // is its straight one.
                Some([ur, ug, ub]) => {
                    let mut under = [ur, ug, ub, 255];
                    draw_pixel_over(&mut under, &[r, g, b, a]);
                    under
                }
            };
            dst.copy_from_slice(&pixel);
        }
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// `(width, height)`.
    #[must_use]
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The pixels, row-major.
    #[must_use]
    pub fn pixels(&self) -> &[[u8; 4]] {
        &self.pixels
    }

    /// The pixels, row-major, mutable.
    #[must_use]
    pub fn pixels_mut(&mut self) -> &mut [[u8; 4]] {
        &mut self.pixels
    }

    /// Pixel `(x, y)`, or `None` outside the image.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        (x < self.width && y < self.height)
            .then(|| self.pixels[y as usize * self.width as usize + x as usize])
    }

    /// Sets every pixel to transparent black.
    pub fn clear(&mut self) {
        self.pixels.fill([0; 4]);
    }
}

impl PremulImage {
    /// Composites `top` over this image: premultiplied "over", `top + self · (1 − αtop)`,
    /// rounded to nearest.
    ///
    /// # Errors
    /// [`WarpError::ImageSize`] when `top` is of another size.
    pub fn draw_over(&mut self, top: &PremulImage) -> Result<(), WarpError> {
        if top.dimensions() != self.dimensions() {
            return Err(WarpError::ImageSize {
                field: "top",
                expected: self.dimensions(),
                found: top.dimensions(),
            });
        }
        self.composite_over(top, (0, 0), self.dimensions());
        Ok(())
    }

    /// Composites `top` over this image (premultiplied "over": `top + self · (1 − αtop)`)
    /// inside the pixel rectangle `x0..x1 × y0..y1` (clamped to the image); elsewhere `top`
    /// is taken to be transparent. Both images have this image's size.
    pub(crate) fn composite_over(
        &mut self,
        top: &PremulImage,
        (x0, y0): (u32, u32),
        (x1, y1): (u32, u32),
    ) {
        debug_assert_eq!(self.dimensions(), top.dimensions());
        let (x1, y1) = (x1.min(self.width), y1.min(self.height));
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        let w = self.width as usize;
        for y in y0 as usize..y1 as usize {
            let row = y * w + x0 as usize..y * w + x1 as usize;
            for (under, over) in self.pixels[row.clone()].iter_mut().zip(&top.pixels[row]) {
                if over[3] == 0 {
                    continue;
                }
                draw_pixel_over(under, over);
            }
        }
    }
}

/// Composites premultiplied `top` over `under` in place, `top + under · (1 − αtop)`, each
/// channel rounded to nearest (and saturated, for colours above their alpha): the one
/// compositing routine, behind [`PremulImage::draw_over`], the synthesis's layers and
/// [`PremulImage::straight_row_into`]'s backdrop.
///
/// In place and by reference: a version that returns a new pixel packs and unpacks the four
/// bytes, and the whole-image loop of [`PremulImage::composite_over`] slows down.
fn draw_pixel_over(under: &mut [u8; 4], top: &[u8; 4]) {
    let keep = 255 - u32::from(top[3]);
    for c in 0..4 {
        let below = (u32::from(under[c]) * keep + 127) / 255;
        under[c] = (u32::from(top[c]) + below).min(255) as u8;
    }
}

/// Rejects a zero-size image.
pub(crate) fn check_size(field: &'static str, width: u32, height: u32) -> Result<(), WarpError> {
    if width == 0 || height == 0 {
        return Err(WarpError::EmptyImage {
            field,
            found: (width, height),
        });
    }
    Ok(())
}

/// Whether every pixel of the RGBA bytes `rgba` (four a pixel) is opaque: its alpha, the
/// fourth byte, 255. Eight bytes at a time; a trailing partial pixel counts as not opaque.
/// Opaque pixels read the same straight or premultiplied.
#[must_use]
#[inline]
pub fn rgba_opaque(rgba: &[u8]) -> bool {
    const ALPHA: u64 = 0xff00_0000_ff00_0000;
    let mut words = rgba.chunks_exact(8);
    let all = words
        .by_ref()
        .map(|w| u64::from_le_bytes(w.try_into().unwrap_or_default()))
        .fold(ALPHA, |m, w| m & w);
    let tail = words.remainder();
    all & ALPHA == ALPHA && (tail.is_empty() || tail.len() == 4 && tail[3] == 255)
}

/// Premultiplies straight RGBA bytes `src` into `dst` (as long). Opaque pixels, most of a
/// rendered or photographed frame, are copied as they are, eight at a time where they can be.
fn premultiply_bytes(src: &[u8], dst: &mut [u8]) {
    const BLOCK: usize = 32;
    let pixels = |s: &[u8], d: &mut [u8]| {
        for (s, d) in s.chunks_exact(4).zip(d.chunks_exact_mut(4)) {
            let a = s[3];
            if a == 255 {
                d.copy_from_slice(s);
            } else {
                d.copy_from_slice(&[premul(s[0], a), premul(s[1], a), premul(s[2], a), a]);
            }
        }
    };
    let mut blocks = src.chunks_exact(BLOCK).zip(dst.chunks_exact_mut(BLOCK));
    for (s, d) in blocks.by_ref() {
        if rgba_opaque(s) {
            d.copy_from_slice(s);
        } else {
            pixels(s, d);
        }
    }
    let tail = src.len() / BLOCK * BLOCK;
    pixels(&src[tail..], &mut dst[tail..]);
}

#[inline(always)]
fn premul(c: u8, a: u8) -> u8 {
    // c · a / 255 rounded to nearest (never a tie, 255 being odd): with t = c · a + 128,
    // (t + t / 256) / 256, exact over all of u8 × u8 and never above u16.
    let t = u16::from(c) * u16::from(a) + 128;
    ((t + (t >> 8)) >> 8) as u8
}

fn unpremul(c: u8, a: u8) -> u8 {
    if a == 0 {
        return 0;
    }
    let v = (u32::from(c) * 255 + u32::from(a) / 2) / u32::from(a);
    v.min(255) as u8
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    #[test]
    fn whole_images_premultiply_pixel_by_pixel() {
        // 13 × 3: opaque blocks of eight, blocks with one translucent pixel, and a tail.
        let mut img = RgbaImage::new(13, 3);
        for (k, p) in img.pixels_mut().enumerate() {
            let k = k as u32;
            let a = if k < 16 || k % 11 != 5 {
                255
            } else {
                (k * 53 % 256) as u8
            };
            *p = Rgba([
                (k * 37 % 256) as u8,
                (k * 91 % 256) as u8,
                (k * 13 % 256) as u8,
                a,
            ]);
        }
        let premul_img = PremulImage::from_rgba(&img).unwrap();
        for (p, q) in img.pixels().zip(premul_img.pixels()) {
            let [r, g, b, a] = p.0;
            assert_eq!(*q, [premul(r, a), premul(g, a), premul(b, a), a], "{p:?}");
        }
        assert!(premul_img.pixels().iter().any(|q| q[3] < 255 && q[0] > 0));
    }

    #[test]
    fn opaque_means_every_alpha_byte_is_full() {
        let mut px = [7u8, 8, 9, 255].repeat(5);
        assert!(rgba_opaque(&px));
        assert!(rgba_opaque(&[]));
        for k in 0..5 {
            let mut one = px.clone();
            one[4 * k + 3] = 254;
            assert!(!rgba_opaque(&one), "pixel {k}");
        }
        // Colour bytes do not count; a partial pixel is not opaque.
        px[0] = 0;
        assert!(rgba_opaque(&px));
        assert!(!rgba_opaque(&px[..18]));
    }

    #[test]
    fn premultiplying_rounds_to_nearest_everywhere() {
        for a in 0..=255u8 {
            for c in 0..=255u8 {
                let exact = (f64::from(c) * f64::from(a) / 255.0).round() as u8;
                assert_eq!(premul(c, a), exact, "c {c}, a {a}");
            }
        }
    }

    /// A row at a time gives the bits of the whole-image conversions: [`PremulImage::to_rgba`],
    /// and "over" an opaque backdrop as [`PremulImage::draw_over`] computes it.
    #[test]
    fn rows_are_the_whole_images_rows() {
        let mut img = RgbaImage::new(7, 3);
        for (k, p) in img.pixels_mut().enumerate() {
            let k = k as u32;
            *p = Rgba([
                (k * 37 % 256) as u8,
                (k * 91 % 256) as u8,
                (k * 13 % 256) as u8,
                (k * 53 % 256) as u8,
            ]);
        }
        let top = PremulImage::from_rgba(&img).unwrap();
        let straight = top.to_rgba();
        let colour = [20, 36, 44];
        let mut under =
            PremulImage::from_rgba(&RgbaImage::from_pixel(7, 3, Rgba([20, 36, 44, 255]))).unwrap();
        under.draw_over(&top).unwrap();
        let over = under.to_rgba();
        let mut row = vec![0; 4 * 7];
        for y in 0..3 {
            let want =
                |im: &RgbaImage| -> Vec<u8> { (0..7).flat_map(|x| im.get_pixel(x, y).0).collect() };
            top.straight_row_into(y, None, &mut row);
            assert_eq!(row, want(&straight));
            top.straight_row_into(y, Some(colour), &mut row);
            assert_eq!(row, want(&over));
        }
        // Past the image: nothing written.
        row.fill(9);
        top.straight_row_into(3, None, &mut row);
        assert!(row.iter().all(|&b| b == 9));
    }

    #[test]
    fn round_trips_opaque_and_zeroes_transparent() {
        let mut img = RgbaImage::new(3, 1);
        img.put_pixel(0, 0, Rgba([10, 200, 255, 255]));
        img.put_pixel(1, 0, Rgba([10, 200, 255, 0]));
        img.put_pixel(2, 0, Rgba([200, 100, 50, 128]));
        let p = PremulImage::from_rgba(&img).unwrap();
        assert_eq!(p.get(0, 0), Some([10, 200, 255, 255]));
        assert_eq!(p.get(1, 0), Some([0, 0, 0, 0]));
        assert_eq!(p.get(2, 0), Some([100, 50, 25, 128]));
        assert_eq!(p.get(3, 0), None);
        let back = p.to_rgba();
        assert_eq!(back.get_pixel(0, 0).0, [10, 200, 255, 255]);
        assert_eq!(back.get_pixel(1, 0).0, [0, 0, 0, 0]);
        let [r, g, b, a] = back.get_pixel(2, 0).0;
        assert_eq!(a, 128);
        for (got, want) in [(r, 200), (g, 100), (b, 50)] {
            assert!(got.abs_diff(want) <= 1, "{got} vs {want}");
        }
    }

    #[test]
    fn over_keeps_what_shows_through() {
        let mut under = PremulImage::from_pixels(3, 1, vec![[200, 100, 0, 255]; 3]).unwrap();
        let top = PremulImage::from_pixels(
            3,
            1,
            vec![[0, 0, 0, 0], [0, 0, 128, 128], [10, 20, 30, 255]],
        )
        .unwrap();
        let mut all = under.clone();
        all.composite_over(&top, (0, 0), (3, 1));
        assert_eq!(
            all.pixels(),
            [[200, 100, 0, 255], [100, 50, 128, 255], [10, 20, 30, 255]]
        );
        let mut whole = PremulImage::from_pixels(3, 1, vec![[200, 100, 0, 255]; 3]).unwrap();
        whole.draw_over(&top).unwrap();
        assert_eq!(whole, all);
        assert!(matches!(
            whole.draw_over(&PremulImage::new(2, 1).unwrap()),
            Err(WarpError::ImageSize { field: "top", .. })
        ));
        // Outside the rectangle nothing changes.
        under.composite_over(&top, (0, 0), (2, 9));
        assert_eq!(under.pixels()[2], [200, 100, 0, 255]);
        under.composite_over(&top, (2, 0), (2, 1));
        assert_eq!(under.pixels()[2], [200, 100, 0, 255]);
    }

    #[test]
    fn rejects_bad_sizes() {
        assert_eq!(
            PremulImage::new(0, 3),
            Err(WarpError::EmptyImage {
                field: "image",
                found: (0, 3)
            })
        );
        assert_eq!(
            PremulImage::from_pixels(2, 2, vec![[0; 4]; 3]),
            Err(WarpError::BufferLength {
                expected: 4,
                found: 3
            })
        );
    }
}
