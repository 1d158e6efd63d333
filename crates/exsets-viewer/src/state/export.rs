//! PNG export of the synthesized frame: the arm composited over the scene on the CPU.

use std::path::Path;

use exsets_core::warp::PremulImage;
use exsets_core::{ImageSynthesis, SynthError};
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
        let picture = match out.image() {
            Some(arm) => over(&images.background, arm)?,
            None => images.background.clone(),
        };
        write_png_atomically(path, &picture)
    }
}

/// Composites premultiplied `arm` over the straight-alpha `picture` of the same size, with
/// exsets-core's one compositing routine ([`PremulImage::draw_over`]).
fn over(picture: &RgbaImage, arm: &PremulImage) -> Result<RgbaImage, ViewerError> {
    let mut out = PremulImage::from_rgba(picture).map_err(SynthError::from)?;
    out.draw_over(arm).map_err(SynthError::from)?;
    Ok(out.to_rgba())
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
        let picture = RgbaImage::from_pixel(3, 1, image::Rgba([10, 20, 30, 255]));
        let mut arm = RgbaImage::new(3, 1);
        for (x, p) in [[200, 100, 0, 255], [0, 0, 0, 0], [200, 100, 0, 128]]
            .into_iter()
            .enumerate()
        {
            arm.put_pixel(x as u32, 0, image::Rgba(p));
        }
        let arm = PremulImage::from_rgba(&arm).unwrap();
        let picture = over(&picture, &arm).unwrap();
        assert_eq!(picture.get_pixel(0, 0).0, [200, 100, 0, 255]);
        assert_eq!(picture.get_pixel(1, 0).0, [10, 20, 30, 255]);
        // Half-covered: the premultiplied arm (100, 50, 0) plus 127/255 of the backdrop,
        // rounded to nearest.
        assert_eq!(picture.get_pixel(2, 0).0, [105, 60, 15, 255]);
    }
}
