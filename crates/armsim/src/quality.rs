//! How close a synthesized image of the scene is to its true render: PSNR and SSIM over the
//! window around the figure.
//!
//! The synthesized figure (premultiplied, transparent outside it) is first composited over the
//! scene without the arm ([`Scene::backdrop`]), so both images show the same background, and
//! both measures are taken over the [`Window`] around the true and the synthesized contours:
//! the background elsewhere is equal by construction and would only dilute the figures.

use exsets_core::warp::PremulImage;
use glam::DVec2;
use image::RgbaImage;

use crate::scene::Scene;

/// Margin of [`Window::around`] beyond the contours' bounding box, pixels.
pub const WINDOW_MARGIN_PX: f64 = 3.0;

/// Side of SSIM's square window, pixels (scikit-image's default).
pub const SSIM_WINDOW: u32 = 7;

/// A pixel rectangle `x0..x1 × y0..y1` of an image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Window {
    /// The bounding box of `contours` plus [`WINDOW_MARGIN_PX`], clipped to an image of
    /// `(width, height)`; empty when no point is given.
    #[must_use]
    pub fn around(contours: &[&[DVec2]], (width, height): (u32, u32)) -> Self {
        let (lo, hi) = contours.iter().flat_map(|c| c.iter()).fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        if lo.x > hi.x {
            return Self {
                x0: 0,
                y0: 0,
                x1: 0,
                y1: 0,
            };
        }
        let clip = |v: f64, max: u32| v.clamp(0.0, f64::from(max)) as u32;
        Self {
            x0: clip((lo.x - WINDOW_MARGIN_PX).floor(), width),
            y0: clip((lo.y - WINDOW_MARGIN_PX).floor(), height),
            x1: clip((hi.x + WINDOW_MARGIN_PX).ceil(), width),
            y1: clip((hi.y + WINDOW_MARGIN_PX).ceil(), height),
        }
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }
}

/// `figure` (premultiplied RGBA) composited over the opaque `backdrop` of the same size
/// ([`PremulImage::draw_over`]); `None` when the sizes differ.
#[must_use]
pub fn composite(backdrop: &RgbaImage, figure: &PremulImage) -> Option<RgbaImage> {
    // Opaque, the backdrop's straight and premultiplied values are the same.
    let mut out = PremulImage::from_rgba(backdrop).ok()?;
    out.draw_over(figure).ok()?;
    Some(out.to_rgba())
}

/// Peak signal-to-noise ratio of `image` against `truth` over `window`, dB, on the RGB
/// channels (peak 255); capped at 100 dB for identical windows; `None` when the sizes differ
/// or the window is empty.
#[must_use]
pub fn psnr(truth: &RgbaImage, image: &RgbaImage, window: Window) -> Option<f64> {
    if truth.dimensions() != image.dimensions() || window.width() == 0 || window.height() == 0 {
        return None;
    }
    let (mut sum, mut n) = (0.0, 0usize);
    for y in window.y0..window.y1 {
        for x in window.x0..window.x1 {
            let (t, s) = (truth.get_pixel(x, y).0, image.get_pixel(x, y).0);
            for c in 0..3 {
                let d = f64::from(t[c]) - f64::from(s[c]);
                sum += d * d;
                n += 1;
            }
        }
    }
    let mse = sum / n as f64;
    Some(if mse > 0.0 {
        (10.0 * (255.0 * 255.0 / mse).log10()).min(100.0)
    } else {
        100.0
    })
}

/// Mean structural similarity (Wang et al. 2004) of `image` against `truth` over `window`:
/// per RGB channel, [`SSIM_WINDOW`]-pixel square uniform windows with sample statistics,
/// `K1 = 0.01`, `K2 = 0.03`, data range 255, averaged over every window position inside
/// `window` and over the channels — scikit-image's `structural_similarity` with its defaults
/// on the cropped images. `None` when the sizes differ or the window is smaller than
/// [`SSIM_WINDOW`].
#[must_use]
pub fn ssim(truth: &RgbaImage, image: &RgbaImage, window: Window) -> Option<f64> {
    let k = SSIM_WINDOW;
    if truth.dimensions() != image.dimensions() || window.width() < k || window.height() < k {
        return None;
    }
    let (c1, c2) = ((0.01 * 255.0_f64).powi(2), (0.03 * 255.0_f64).powi(2));
    let n = f64::from(k * k);
    let (mut total, mut count) = (0.0, 0usize);
    for c in 0..3 {
        for y in window.y0..=window.y1 - k {
            for x in window.x0..=window.x1 - k {
                let (mut sa, mut sb, mut saa, mut sbb, mut sab) = (0.0, 0.0, 0.0, 0.0, 0.0);
                for v in y..y + k {
                    for u in x..x + k {
                        let a = f64::from(truth.get_pixel(u, v).0[c]);
                        let b = f64::from(image.get_pixel(u, v).0[c]);
                        sa += a;
                        sb += b;
                        saa += a * a;
                        sbb += b * b;
                        sab += a * b;
                    }
                }
                let (ma, mb) = (sa / n, sb / n);
                // Sample (co)variances, as scikit-image's default.
                let unbias = n / (n - 1.0);
                let va = (saa / n - ma * ma) * unbias;
                let vb = (sbb / n - mb * mb) * unbias;
                let cov = (sab / n - ma * mb) * unbias;
                total += ((2.0 * ma * mb + c1) * (2.0 * cov + c2))
                    / ((ma * ma + mb * mb + c1) * (va + vb + c2));
                count += 1;
            }
        }
    }
    Some(total / count as f64)
}

impl Scene {
    /// The scene without the arm: background and obstacles, what a synthesized figure is
    /// composited over before it is compared with [`Scene::render`].
    #[must_use]
    pub fn backdrop(&self) -> RgbaImage {
        self.render_poses(&[], 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    /// A pair of 12 × 10 test images: a ramp, and the ramp with a bright square and noise.
    fn pair() -> (RgbaImage, RgbaImage) {
        let a = RgbaImage::from_fn(12, 10, |x, y| {
            Rgba([(x * 20) as u8, (y * 25) as u8, ((x + y) * 10) as u8, 255])
        });
        let b = RgbaImage::from_fn(12, 10, |x, y| {
            let p = a.get_pixel(x, y).0;
            let bump = if (3..7).contains(&x) && (2..6).contains(&y) {
                60
            } else {
                0
            };
            let noise = ((x * 7 + y * 13) % 5) as u8;
            Rgba([
                p[0].saturating_add(bump + noise),
                p[1].saturating_add(noise),
                p[2].saturating_sub(noise),
                255,
            ])
        });
        (a, b)
    }

    #[test]
    fn psnr_and_ssim_match_scikit_image() {
        let (a, b) = pair();
        let all = Window {
            x0: 0,
            y0: 0,
            x1: 12,
            y1: 10,
        };
        // skimage.metrics.peak_signal_noise_ratio(a, b, data_range=255) and
        // structural_similarity(a, b, channel_axis=-1, data_range=255) on the RGB channels of
        // these images (scikit-image 0.26).
        let p = psnr(&a, &b, all).unwrap();
        let s = ssim(&a, &b, all).unwrap();
        assert!((p - PSNR_SKIMAGE).abs() < 1e-9, "{p}");
        assert!((s - SSIM_SKIMAGE).abs() < 1e-9, "{s}");
        assert_eq!(psnr(&a, &a, all), Some(100.0));
        assert!((ssim(&a, &a, all).unwrap() - 1.0).abs() < 1e-12);
        let tiny = Window {
            x0: 0,
            y0: 0,
            x1: 6,
            y1: 10,
        };
        assert_eq!(ssim(&a, &b, tiny), None);
        assert_eq!(psnr(&a, &RgbaImage::new(3, 3), all), None);
    }

    #[test]
    fn the_window_bounds_the_contours_and_the_image() {
        let c = [DVec2::new(10.2, 20.0), DVec2::new(30.0, 5.5)];
        let w = Window::around(&[&c], (32, 64));
        assert_eq!(
            w,
            Window {
                x0: 7,
                y0: 2,
                x1: 32,
                y1: 23
            }
        );
        assert_eq!(Window::around(&[], (32, 64)).width(), 0);
    }

    #[test]
    fn a_transparent_figure_leaves_the_backdrop() {
        let backdrop = RgbaImage::from_pixel(4, 2, Rgba([200, 100, 50, 255]));
        let mut figure = PremulImage::new(4, 2).unwrap();
        figure.pixels_mut()[1] = [0, 0, 128, 128];
        let out = composite(&backdrop, &figure).unwrap();
        assert_eq!(out.get_pixel(0, 0).0, [200, 100, 50, 255]);
        assert_eq!(out.get_pixel(1, 0).0, [100, 50, 153, 255]);
        assert!(composite(&backdrop, &PremulImage::new(2, 2).unwrap()).is_none());
    }

    const PSNR_SKIMAGE: f64 = 25.659_257_459_867_84;
    const SSIM_SKIMAGE: f64 = 0.928_563_058_516_815_9;
}
