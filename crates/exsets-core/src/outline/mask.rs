//! [`Mask`]: a silhouette, as the coverage of each pixel.

use super::OutlineError;

/// A silhouette: per pixel, how much of it the figure covers, in `[0, 1]`, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Mask {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) coverage: Vec<f64>,
}

impl Mask {
    /// A mask of `width × height` pixels from row-major coverage values.
    ///
    /// # Errors
    /// [`OutlineError::MaskSize`] for a length other than `width × height` (or a side of 0),
    /// [`OutlineError::Coverage`] for a value that is not a finite number in `[0, 1]`.
    pub fn new(width: u32, height: u32, coverage: Vec<f64>) -> Result<Self, OutlineError> {
        let expected = u64::from(width) * u64::from(height);
        if expected == 0 || coverage.len() as u64 != expected {
            return Err(OutlineError::MaskSize {
                width,
                height,
                expected,
                found: coverage.len(),
            });
        }
        if let Some((index, &value)) = coverage
            .iter()
            .enumerate()
            .find(|(_, v)| !(0.0..=1.0).contains(*v))
        {
            return Err(OutlineError::Coverage { index, value });
        }
        Ok(Self {
            width,
            height,
            coverage,
        })
    }

    /// The mask an image encodes: its alpha channel where some pixel is not opaque, else its
    /// grey level (white is the figure). Binary masks, greyscale mattes and cut-outs with
    /// transparency all read as a user expects.
    ///
    /// # Errors
    /// [`OutlineError::MaskSize`] for an image with no pixel.
    pub fn from_image(image: &image::DynamicImage) -> Result<Self, OutlineError> {
        let rgba = image.to_rgba8();
        let translucent = image.color().has_alpha() && rgba.pixels().any(|p| p[3] < u8::MAX);
        let coverage = if translucent {
            rgba.pixels().map(|p| f64::from(p[3]) / 255.0).collect()
        } else {
            image
                .to_luma8()
                .pixels()
                .map(|p| f64::from(p[0]) / 255.0)
                .collect()
        };
        Self::new(rgba.width(), rgba.height(), coverage)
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

    /// The coverage values, row-major.
    #[must_use]
    pub fn coverage(&self) -> &[f64] {
        &self.coverage
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_coverage_is_refused() {
        assert!(matches!(
            Mask::new(2, 2, vec![0.0; 3]),
            Err(OutlineError::MaskSize { found: 3, .. })
        ));
        assert!(matches!(
            Mask::new(0, 2, vec![]),
            Err(OutlineError::MaskSize { expected: 0, .. })
        ));
        assert!(matches!(
            Mask::new(2, 1, vec![0.0, f64::NAN]),
            Err(OutlineError::Coverage { index: 1, .. })
        ));
        assert!(matches!(
            Mask::new(2, 1, vec![1.5, 0.0]),
            Err(OutlineError::Coverage { index: 0, .. })
        ));
    }

    #[test]
    fn an_image_reads_as_its_alpha_or_else_its_grey_level() {
        let mut cut_out = image::RgbaImage::new(3, 1);
        cut_out.put_pixel(1, 0, image::Rgba([0, 0, 0, 255]));
        let mask = Mask::from_image(&image::DynamicImage::ImageRgba8(cut_out)).unwrap();
        assert_eq!(mask.coverage(), &[0.0, 1.0, 0.0]);
        let mut grey = image::GrayImage::new(3, 1);
        grey.put_pixel(2, 0, image::Luma([255]));
        let mask = Mask::from_image(&image::DynamicImage::ImageLuma8(grey)).unwrap();
        assert!(matches!(
            Mask::from_image(&image::DynamicImage::new_luma8(0, 3)),
            Err(OutlineError::MaskSize { .. })
        ));
        assert_eq!(mask.coverage(), &[0.0, 0.0, 1.0]);
    }
}
