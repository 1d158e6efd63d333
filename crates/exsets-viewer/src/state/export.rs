//! PNG export of the synthesized frame: the arm composited over the scene on the CPU.

use std::path::Path;

use exsets_core::ImageSynthesis;
use image::RgbaImage;

use super::ViewerState;
use crate::error::ViewerError;

impl ViewerState {
    /// Writes the current frame's synthesized image, over the scene without the arm, to
    /// `path` as PNG. The file appears complete or not at all: the image goes to a temporary
    /// file beside it, which then replaces `path`.
    ///
    /// # Errors
    /// [`ViewerError::NoImages`], [`ViewerError::NoFrame`], [`ViewerError::Images`] when the
    /// frame cannot be rendered, [`ViewerError::Write`] when the file cannot be written.
    pub fn export_png(&self, path: &Path) -> Result<(), ViewerError> {
        let images = self.images.as_ref().ok_or(ViewerError::NoImages)?;
        let frame = self.frame.as_ref().ok_or(ViewerError::NoFrame)?;
        let set = frame.synthesis.set.ok_or(ViewerError::NoFrame)?;
        let mut out = ImageSynthesis::new();
        images
            .model
            .synthesize_with_set_into(set, &frame.synthesis.param_used, &mut out)?;
        let mut picture = images.background.clone();
        if let Some(arm) = out.image() {
            over(&mut picture, arm.pixels());
        }
        write_png_atomically(path, &picture)
    }
}

/// Composites premultiplied `arm` over the straight-alpha `picture` of the same size.
///
/// Not exsets-core's routine ([`exsets_core::warp::PremulImage::draw_over`], which
/// [`armsim::composite`] uses): this one rounds each channel down where that one rounds to
/// nearest, so a partly covered pixel's channels come out up to one level lower here. Changing
/// it would change the exported PNGs' bits.
fn over(picture: &mut RgbaImage, arm: &[[u8; 4]]) {
    for (dst, src) in picture.pixels_mut().zip(arm) {
        let inv = 255 - u32::from(src[3]);
        let da = u32::from(dst[3]);
        let out_a = u32::from(src[3]) + da * inv / 255;
        // Premultiply the straight destination, composite, and divide back out.
        let mix = |s: u8, d: u8| {
            let v = u32::from(s) + u32::from(d) * da / 255 * inv / 255;
            (v * 255).checked_div(out_a).map_or(0, |c| c.min(255) as u8)
        };
        *dst = image::Rgba([
            mix(src[0], dst[0]),
            mix(src[1], dst[1]),
            mix(src[2], dst[2]),
            out_a.min(255) as u8,
        ]);
    }
}

/// Writes `picture` as PNG with the formats' atomic writer: complete or not at all.
fn write_png_atomically(path: &Path, picture: &RgbaImage) -> Result<(), ViewerError> {
    exsets_format::save_png(path, picture).map_err(|e| ViewerError::Write {
        reason: e.reason(),
        path: e.path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compositing_keeps_the_backdrop_where_the_arm_is_transparent() {
        let mut picture = RgbaImage::from_pixel(3, 1, image::Rgba([10, 20, 30, 255]));
        over(
            &mut picture,
            &[[200, 100, 0, 255], [0, 0, 0, 0], [100, 50, 0, 128]],
        );
        assert_eq!(picture.get_pixel(0, 0).0, [200, 100, 0, 255]);
        assert_eq!(picture.get_pixel(1, 0).0, [10, 20, 30, 255]);
        // Half-covered: the premultiplied arm plus half the backdrop (integer rounding down).
        assert_eq!(picture.get_pixel(2, 0).0, [104, 59, 14, 255]);
    }
}
