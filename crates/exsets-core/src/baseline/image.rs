//! [`GlobalImageRbf`]: the single-network image baseline.

use super::GlobalRbf;
use crate::example::ExampleSeq;
use crate::rbf::{CardinalRbf, RbfParams};
use crate::select::{Synthesizer, check_query};
use crate::synth::canonical::{canonical_meshes, example_image, image_parts, premultiplied};
use crate::synth::{ImageOptions, ImagePart, ImageSynthesis, SynthError};
use crate::warp::PremulImage;

/// The paper's "full network" for images: shape from one [`GlobalRbf`] over every example,
/// texture from the cardinal weights of one network over every example. It blends elbow-up
/// with elbow-down examples, so near a configuration switch its image is a physically
/// impossible arm — the point of comparison for [`crate::ImageModel`].
///
/// Every example gets a canonical texture (n textures of the canonical frame's size), and a
/// query blends all of them: with the linear kernel the cardinal weights have global support,
/// so the blend costs n texture passes per frame — tens of milliseconds for hundreds of
/// examples, against a set's ≤ 16. [`ImageOptions::with_weight_threshold`] drops weights with
/// `|b_i|` at or below the threshold and renormalises the rest to sum 1, which speeds the
/// blend up at the price of an approximation (exact again at threshold 0).
#[derive(Debug, Clone)]
pub struct GlobalImageRbf {
    shape: GlobalRbf,
    card: CardinalRbf,
    canonical: usize,
    parts: Vec<ImagePart>,
    threshold: f64,
    size: (u32, u32),
}

impl GlobalImageRbf {
    /// Fits both networks on every example with `rbf` and builds every canonical texture.
    ///
    /// # Errors
    /// [`SynthError::BadOption`]; [`SynthError::NoImages`]; [`SynthError::DegenerateCanonical`];
    /// [`SynthError::Texture`]; [`SynthError::Select`] / [`SynthError::Rbf`] when a network
    /// cannot be fitted.
    pub fn new(
        examples: &ExampleSeq,
        rbf: &RbfParams,
        options: ImageOptions,
    ) -> Result<Self, SynthError> {
        if examples.image_size().is_none() {
            return Err(SynthError::NoImages);
        }
        Self::build(examples, rbf, options, |i| example_image(examples, i))
    }

    /// Like [`Self::new`] for examples that carry no images: `image_of(i)` gives example
    /// `i`'s image (every example's is asked for once, from several threads at once), so a
    /// caller that renders or loads images on demand never holds them all.
    ///
    /// # Errors
    /// As [`Self::new`]; an error `image_of` returns; [`SynthError::ImageSize`] when its
    /// images differ in size.
    pub fn with_images<F>(
        examples: &ExampleSeq,
        rbf: &RbfParams,
        options: ImageOptions,
        image_of: F,
    ) -> Result<Self, SynthError>
    where
        F: Fn(usize) -> Result<image::RgbaImage, SynthError> + Sync,
    {
        Self::build(examples, rbf, options, |index| {
            premultiplied(index, &image_of(index)?)
        })
    }

    fn build<F>(
        examples: &ExampleSeq,
        rbf: &RbfParams,
        options: ImageOptions,
        image_of: F,
    ) -> Result<Self, SynthError>
    where
        F: Fn(usize) -> Result<PremulImage, SynthError> + Sync,
    {
        options.check()?;
        let shape = GlobalRbf::new(examples, rbf)?;
        let params: Vec<&[f64]> = examples
            .examples()
            .iter()
            .map(|e| e.param.as_slice())
            .collect();
        let card = CardinalRbf::fit(rbf, &params)?;
        let (canonical, meshes) = canonical_meshes(examples, &options)?;
        let all: Vec<usize> = (0..examples.len()).collect();
        let (parts, size) = image_parts(meshes, examples, &all, image_of)?;
        Ok(Self {
            shape,
            card,
            canonical,
            parts,
            threshold: options.weight_threshold(),
            size,
        })
    }

    /// Synthesizes the image at `x` (no sets, no clamping: the network extrapolates).
    ///
    /// # Errors
    /// [`SynthError::Select`] for a bad query; [`SynthError::Warp`] when the synthesized
    /// shape cannot be rasterised.
    pub fn synthesize_into(&self, x: &[f64], out: &mut ImageSynthesis) -> Result<(), SynthError> {
        check_query(x, self.shape.param_dim())?;
        self.shape.synthesize_into(x, &mut out.shape)?;
        // All weights first (in `weights`), then keep the large ones in place.
        out.weights.resize(self.card.n_centres(), 0.0);
        self.card.weights_into(x, &mut out.weights)?;
        out.chosen.clear();
        let mut kept = 0;
        let mut sum = 0.0;
        for i in 0..out.weights.len() {
            let w = out.weights[i];
            if w.abs() > self.threshold {
                out.weights[kept] = w;
                out.chosen.push(i);
                sum += w;
                kept += 1;
            }
        }
        out.weights.truncate(kept);
        if self.threshold > 0.0 && kept > 0 && sum.abs() > f64::EPSILON {
            out.weights.iter_mut().for_each(|w| *w /= sum);
        }
        out.render(&self.parts, self.size)?;
        Ok(())
    }

    /// Allocating convenience for [`Self::synthesize_into`].
    ///
    /// # Errors
    /// As [`Self::synthesize_into`].
    pub fn synthesize(&self, x: &[f64]) -> Result<ImageSynthesis, SynthError> {
        let mut out = ImageSynthesis::new();
        self.synthesize_into(x, &mut out)?;
        Ok(out)
    }

    /// Index of the canonical example (chosen as for [`crate::ImageModel`]).
    #[must_use]
    pub fn canonical_example(&self) -> usize {
        self.canonical
    }

    /// The figure's parts in draw order, with their meshes and textures (one per example).
    #[must_use]
    pub fn parts(&self) -> &[ImagePart] {
        &self.parts
    }

    /// Number of canonical textures (one per example).
    #[must_use]
    pub fn texture_count(&self) -> usize {
        self.card.n_centres()
    }

    /// Size `(width, height)` of the synthesized images.
    #[must_use]
    pub fn image_size(&self) -> (u32, u32) {
        self.size
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::{Kernel, Tail};
    use crate::select::SelectError;
    use crate::testutil::image::{examples, interior_error};

    fn rbf() -> RbfParams {
        RbfParams::new(Kernel::Linear).with_tail(Tail::Affine)
    }

    #[test]
    fn on_a_smooth_figure_the_baseline_is_right_too() {
        let ex = examples(120, true);
        let global = GlobalImageRbf::new(&ex, &rbf(), ImageOptions::new()).unwrap();
        assert_eq!(global.texture_count(), ex.len());
        let p = [5.5, 4.5];
        let out = global.synthesize(&p).unwrap();
        assert_eq!(
            out.weights().len(),
            ex.len(),
            "threshold 0 keeps every weight"
        );
        let sum: f64 = out.weights().iter().sum();
        assert!((sum - 1.0).abs() < 1e-9);
        let (worst, count) = interior_error(p, out.image().unwrap());
        assert!(count > 200 && worst <= 6, "worst {worst} over {count}");
    }

    #[test]
    fn images_given_on_demand_make_the_same_baseline() {
        let ex = examples(60, true);
        let bare = examples(60, false);
        let global = GlobalImageRbf::new(&ex, &rbf(), ImageOptions::new()).unwrap();
        let asked = std::sync::atomic::AtomicUsize::new(0);
        let on_demand = GlobalImageRbf::with_images(&bare, &rbf(), ImageOptions::new(), |i| {
            asked.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            ex.examples()[i].image.clone().ok_or(SynthError::NoImages)
        })
        .unwrap();
        assert_eq!(asked.into_inner(), ex.len());
        let p = [5.5, 4.5];
        assert_eq!(
            on_demand.synthesize(&p).unwrap().image(),
            global.synthesize(&p).unwrap().image()
        );
    }

    #[test]
    fn pruned_weights_are_renormalised() {
        let ex = examples(120, true);
        let opts = ImageOptions::new().with_weight_threshold(1e-2);
        let global = GlobalImageRbf::new(&ex, &rbf(), opts).unwrap();
        let out = global.synthesize(&[5.5, 4.5]).unwrap();
        assert!(out.weights().len() < ex.len());
        assert_eq!(out.weights().len(), out.texture_indices().len());
        assert!(out.weights().iter().all(|w| w.abs() > 0.0));
        let sum: f64 = out.weights().iter().sum();
        assert!((sum - 1.0).abs() < 1e-9);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let bare = examples(50, false);
        assert_eq!(
            GlobalImageRbf::new(&bare, &rbf(), ImageOptions::new()).unwrap_err(),
            SynthError::NoImages
        );
        let ex = examples(50, true);
        assert!(matches!(
            GlobalImageRbf::new(&ex, &rbf(), ImageOptions::new().with_weight_threshold(1.0)),
            Err(SynthError::BadOption {
                field: "weight_threshold",
                ..
            })
        ));
        let global = GlobalImageRbf::new(&ex, &rbf(), ImageOptions::new()).unwrap();
        assert!(matches!(
            global.synthesize(&[0.0, 0.0, 0.0]),
            Err(SynthError::Select(SelectError::QueryDimension { .. }))
        ));
    }
}
