//! [`ImageOptions`]: how the canonical mesh is built and how the baseline prunes weights.

use super::SynthError;

/// Options for [`crate::ImageModel`] and [`crate::baseline::GlobalImageRbf`].
///
/// The canonical mesh gets interior vertices on a square grid of spacing
/// [`Self::interior_spacing_px`]; by default `sqrt(A) / 8` for a canonical silhouette of
/// area `A` px² (about 5.3 px for armsim's 256 × 256 arm, whose links are 16 and 12 px
/// wide, and twice that for the scene scaled ×2), never below 2 px.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImageOptions {
    interior_spacing_px: Option<f64>,
    texels_per_px: Option<u32>,
    weight_threshold: f64,
}

/// Smallest default interior spacing, px.
const MIN_DEFAULT_SPACING_PX: f64 = 2.0;

impl ImageOptions {
    /// Default options: spacing from the silhouette's area, no weight pruning.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// A fixed interior grid spacing, px (> 0).
    #[must_use]
    pub fn with_interior_spacing_px(mut self, spacing_px: f64) -> Self {
        self.interior_spacing_px = Some(spacing_px);
        self
    }

    /// Canonical textures of `texels_per_px` texels per pixel along each axis (1 to
    /// [`crate::warp::MAX_TEXELS_PER_PX`]; default [`crate::warp::DEFAULT_TEXELS_PER_PX`]). See
    /// [`crate::warp::MeshOptions::with_texels_per_px`].
    #[must_use]
    pub fn with_texels_per_px(mut self, texels_per_px: u32) -> Self {
        self.texels_per_px = Some(texels_per_px);
        self
    }

    /// Texels per pixel of the canonical textures.
    #[must_use]
    pub fn texels_per_px(&self) -> u32 {
        self.texels_per_px
            .unwrap_or(crate::warp::DEFAULT_TEXELS_PER_PX)
    }

    /// Texture weights with `|b_i|` at most this are dropped and the rest renormalised to sum
    /// 1 (in `[0, 1)`; 0 keeps every weight). Only [`crate::baseline::GlobalImageRbf`] prunes: a set
    /// has few centres, the global network one weight per example.
    #[must_use]
    pub fn with_weight_threshold(mut self, threshold: f64) -> Self {
        self.weight_threshold = threshold;
        self
    }

    /// The fixed interior spacing, if one was set.
    #[must_use]
    pub fn interior_spacing_px(&self) -> Option<f64> {
        self.interior_spacing_px
    }

    /// The weight threshold.
    #[must_use]
    pub fn weight_threshold(&self) -> f64 {
        self.weight_threshold
    }

    /// Checks the options.
    pub(crate) fn check(&self) -> Result<(), SynthError> {
        if let Some(s) = self.interior_spacing_px
            && !(s.is_finite() && s > 0.0)
        {
            return Err(SynthError::BadOption {
                field: "interior_spacing_px",
                value: s,
                reason: "must be finite and positive",
            });
        }
        // Checked here too, before any mesh: the mesh's own refusal would come only after
        // every example had been tried as the canonical one.
        let d = self.texels_per_px();
        if !crate::warp::texels_per_px_ok(d) {
            return Err(SynthError::BadOption {
                field: "texels_per_px",
                value: f64::from(d),
                reason: crate::warp::TEXELS_PER_PX_RULE,
            });
        }
        let t = self.weight_threshold;
        if !(t.is_finite() && (0.0..1.0).contains(&t)) {
            return Err(SynthError::BadOption {
                field: "weight_threshold",
                value: t,
                reason: "must be in [0, 1)",
            });
        }
        Ok(())
    }

    /// The spacing for a canonical silhouette of `area_px2`.
    pub(crate) fn spacing_for(&self, area_px2: f64) -> f64 {
        self.interior_spacing_px
            .unwrap_or_else(|| (area_px2.abs().sqrt() / 8.0).max(MIN_DEFAULT_SPACING_PX))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_spacing_scales_with_the_silhouette() {
        let o = ImageOptions::new();
        assert!((o.spacing_for(6400.0) - 10.0).abs() < 1e-12);
        assert!((o.spacing_for(4.0) - 2.0).abs() < 1e-12);
        assert!((o.with_interior_spacing_px(3.0).spacing_for(6400.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_image_model_and_a_bare_mesh_default_to_one_texel_density() {
        let mesh = crate::warp::MeshOptions::default();
        assert_eq!(ImageOptions::new().texels_per_px(), mesh.texels_per_px());
        assert_eq!(mesh.texels_per_px(), crate::warp::DEFAULT_TEXELS_PER_PX);
    }

    #[test]
    fn bad_options_are_errors() {
        assert!(matches!(
            ImageOptions::new().with_interior_spacing_px(0.0).check(),
            Err(SynthError::BadOption {
                field: "interior_spacing_px",
                ..
            })
        ));
        assert!(matches!(
            ImageOptions::new().with_weight_threshold(f64::NAN).check(),
            Err(SynthError::BadOption {
                field: "weight_threshold",
                ..
            })
        ));
        assert!(
            ImageOptions::new()
                .with_weight_threshold(1e-3)
                .check()
                .is_ok()
        );
    }
}
