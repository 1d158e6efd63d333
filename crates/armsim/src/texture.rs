//! The sleeve texture mapped onto each link.

use image::{Rgba, RgbaImage};

/// Width of the sleeve texture (along the link), pixels.
pub const SLEEVE_WIDTH: u32 = 256;
/// Height of the sleeve texture (across the link), pixels.
pub const SLEEVE_HEIGHT: u32 = 64;

/// The sleeve texture, [`SLEEVE_WIDTH`] × [`SLEEVE_HEIGHT`], opaque.
///
/// The texture's x axis runs along a link (shoulder or elbow end at x = 0), its y axis across
/// it (y = 0 on side A). It has enough structure that a wrong warp shows: a warm-to-cool
/// gradient along the link, cylindrical shading across it, dark bands every 32 px, a checker
/// band of 8 px cells down the middle, and two light seams of different widths near the edges
/// (so a flipped sleeve is visible too).
///
/// Computed with integer and basic floating-point arithmetic only, so it is bit-identical on
/// every platform; `assets/sleeve.png` is this image (`cargo run -p armsim --example
/// render_assets` writes it).
#[must_use]
pub fn sleeve_texture() -> RgbaImage {
    RgbaImage::from_fn(SLEEVE_WIDTH, SLEEVE_HEIGHT, |x, y| {
        let u = (f64::from(x) + 0.5) / f64::from(SLEEVE_WIDTH);
        let v = (f64::from(y) + 0.5) / f64::from(SLEEVE_HEIGHT);
        // Warm (shoulder end) to cool (distal end).
        let mut rgb = [200.0 - 120.0 * u, 96.0 + 60.0 * u, 64.0 + 140.0 * u];
        // Checker band across the middle.
        if (24..40).contains(&y) && ((x / 8) + (y / 8)) % 2 == 0 {
            for c in &mut rgb {
                *c = 0.55 * *c + 0.45 * 250.0;
            }
        }
        // Seams: a 3 px seam on side A, a 1 px seam on side B.
        if (7..10).contains(&y) || y == 55 {
            rgb = [245.0, 235.0, 200.0];
        }
        // Dark bands every 32 px.
        if x % 32 < 4 {
            for c in &mut rgb {
                *c *= 0.35;
            }
        }
        // Cylindrical shading, brightest along the middle.
        let shade = 0.55 + 1.8 * v * (1.0 - v);
        let px = rgb.map(|c| (c * shade).round().clamp(0.0, 255.0) as u8);
        Rgba([px[0], px[1], px[2], 255])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_has_structure_in_both_directions() {
        let t = sleeve_texture();
        assert_eq!(t.dimensions(), (SLEEVE_WIDTH, SLEEVE_HEIGHT));
        assert!(t.pixels().all(|p| p[3] == 255));
        // Along: the gradient makes the two ends differ.
        assert!(t.get_pixel(20, 30)[0] > t.get_pixel(230, 30)[0] + 60);
        // A band is darker than its neighbourhood.
        assert!(u32::from(t.get_pixel(33, 16)[1]) * 2 < u32::from(t.get_pixel(40, 16)[1]));
        // The checker alternates.
        assert_ne!(t.get_pixel(8, 26), t.get_pixel(16, 26));
        // Not symmetric across: side A's seam is 3 px, side B's 1 px.
        assert_ne!(t.get_pixel(50, 7), t.get_pixel(50, 63 - 7));
    }
}
