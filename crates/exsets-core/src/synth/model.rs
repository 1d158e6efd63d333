//! [`ImageModel`]: example sets that synthesize images, shape and texture coupled.

use std::sync::Arc;

use rayon::prelude::*;

use super::canonical::{canonical_meshes, example_image, image_parts, premultiplied};
use super::{ImageOptions, ImagePart, ImageSession, ImageSynthesis, SynthError};
use crate::example::ExampleSeq;
use crate::rbf::CardinalRbf;
use crate::select::{SetModel, Synthesis, Synthesizer, check_query};
use crate::sets::LearnedSets;
use crate::warp::PremulImage;

/// Example sets that answer a query with an image (paper §2 and §4, Fig. 3).
///
/// The set that answers `x` is the [`SetModel`]'s choice (with its clamping). Its shape
/// network gives the contour at the parameter used, the canonical mesh turns it into mesh
/// vertices, and the set's [`CardinalRbf`] — fitted on the set's centres with the same
/// [`crate::rbf::RbfParams`] as its shape network, so shape and texture are interpolated by the
/// same network — weighs the centres' canonical textures. The blend is warped once to the
/// synthesized vertices.
///
/// Only the examples some set interpolates from ([`SetModel::centres`]) get a canonical
/// texture: with the paper's sets (their hull members) that is its compression — the other
/// examples' images are never stored; validated sets interpolate from every example of
/// their regions, so nearly every example is textured.
/// The canonical example is the one whose contour is closest to the mean contour (see
/// [`ImageOptions`] for the mesh's interior spacing).
///
/// A figure made of parts ([`ExampleSeq::with_parts`]) gets one mesh and one texture per
/// example for each part ([`Self::parts`]); the parts are warped with the same weights and
/// composited in draw order, so where the forearm crosses the upper arm it is drawn over it.
/// A part's texture is taken from the example's image inside that part's contour, so where
/// a later part covered it in the example, it holds the later part's pixels: hidden at the
/// example's own parameter, and blended with the other examples' views elsewhere.
///
/// The image model holds its set model (shared: [`Self::set_model`] hands out the same
/// networks, never a copy), and answers frame after frame through its own sessions
/// ([`Self::session`]), which can only run on it.
#[derive(Debug, Clone)]
pub struct ImageModel {
    sets: Arc<SetModel>,
    canonical: usize,
    /// Example index of each texture, ascending.
    textured: Vec<usize>,
    parts: Vec<ImagePart>,
    /// Per set: its cardinal network and, per centre, the texture index.
    nets: Vec<(CardinalRbf, Vec<usize>)>,
    size: (u32, u32),
}

impl ImageModel {
    /// Fits the sets' shape networks ([`SetModel::new`]) and builds the image model on them.
    ///
    /// # Errors
    /// As [`SetModel::new`] (wrapped in [`SynthError::Select`]) and [`Self::from_set_model`].
    pub fn new(
        examples: &ExampleSeq,
        learned: &LearnedSets,
        options: ImageOptions,
    ) -> Result<Self, SynthError> {
        if learned.sets().is_empty() {
            return Err(SynthError::NoSets);
        }
        if examples.image_size().is_none() {
            return Err(SynthError::NoImages);
        }
        Self::from_set_model(
            Arc::new(SetModel::new(examples, learned)?),
            examples,
            learned,
            options,
        )
    }

    /// Builds the image model on an existing set model, which must have been built from
    /// `examples` and `learned`; the image model shares it (pass an `Arc` to keep a handle,
    /// or the model itself).
    ///
    /// # Errors
    /// [`SynthError::BadOption`]; [`SynthError::NoSets`]; [`SynthError::ExampleCount`] /
    /// [`SynthError::SetCount`] / [`SynthError::Dimension`] when the pieces do not belong
    /// together;
    /// [`SynthError::NoImages`] when the examples carry none;
    /// [`SynthError::DegenerateCanonical`] when no contour can be meshed;
    /// [`SynthError::Texture`] when an example's image cannot be warped;
    /// [`SynthError::Rbf`] when a set's cardinal network cannot be fitted.
    pub fn from_set_model(
        sets: impl Into<Arc<SetModel>>,
        examples: &ExampleSeq,
        learned: &LearnedSets,
        options: ImageOptions,
    ) -> Result<Self, SynthError> {
        if examples.image_size().is_none() {
            return Err(SynthError::NoImages);
        }
        Self::build(sets.into(), examples, learned, options, |i| {
            example_image(examples, i)
        })
    }

    /// Like [`Self::from_set_model`] for examples that carry no images: `image_of(i)` gives
    /// example `i`'s image, and is asked only for the examples that get a texture
    /// ([`Self::textured_examples`]): the centres of some set, so that a caller that renders
    /// or loads images on demand never holds the others — but every example where the set
    /// model may answer from the nearest examples ([`crate::Synthesis::from_nearest`]), whose
    /// images blend those examples' textures. It is called from several threads at once.
    ///
    /// # Errors
    /// As [`Self::from_set_model`]; an error `image_of` returns (use [`SynthError::NoImages`]
    /// for a missing one); [`SynthError::ImageSize`] when its images differ in size.
    pub fn from_set_model_with_images<F>(
        sets: impl Into<Arc<SetModel>>,
        examples: &ExampleSeq,
        learned: &LearnedSets,
        options: ImageOptions,
        image_of: F,
    ) -> Result<Self, SynthError>
    where
        F: Fn(usize) -> Result<image::RgbaImage, SynthError> + Sync,
    {
        Self::build(sets.into(), examples, learned, options, |index| {
            premultiplied(index, &image_of(index)?)
        })
    }

    fn build<F>(
        sets: Arc<SetModel>,
        examples: &ExampleSeq,
        learned: &LearnedSets,
        options: ImageOptions,
        image_of: F,
    ) -> Result<Self, SynthError>
    where
        F: Fn(usize) -> Result<PremulImage, SynthError> + Sync,
    {
        options.check()?;
        if learned.sets().is_empty() || sets.set_count() == 0 {
            return Err(SynthError::NoSets);
        }
        if learned.example_count() != examples.len() {
            return Err(SynthError::ExampleCount {
                expected: learned.example_count(),
                found: examples.len(),
            });
        }
        if sets.set_count() != learned.sets().len() {
            return Err(SynthError::SetCount {
                model: sets.set_count(),
                learned: learned.sets().len(),
            });
        }
        for (field, model, given) in [
            ("shape_len", sets.shape_len(), examples.shape_len()),
            ("param_dim", sets.param_dim(), examples.param_dim()),
        ] {
            if model != given {
                return Err(SynthError::Dimension {
                    field,
                    model,
                    examples: given,
                });
            }
        }
        let (canonical, meshes) = canonical_meshes(examples, &options)?;

        // Answers from the nearest examples blend any example's texture.
        let mut textured: Vec<usize> = if sets.answers_from_nearest() {
            (0..examples.len()).collect()
        } else {
            (0..sets.set_count())
                .flat_map(|s| sets.centres(s).iter().copied())
                .collect()
        };
        textured.sort_unstable();
        textured.dedup();
        if let Some(&bad) = textured.iter().find(|&&i| i >= examples.len()) {
            return Err(SynthError::ExampleCount {
                expected: bad + 1,
                found: examples.len(),
            });
        }
        let (parts, size) = image_parts(meshes, examples, &textured, image_of)?;

        let rbf = learned.params().rbf;
        let ex = examples.examples();
        let nets = (0..sets.set_count())
            .into_par_iter()
            .map(|s| {
                let centres = sets.centres(s);
                let params: Vec<&[f64]> = centres.iter().map(|&i| ex[i].param.as_slice()).collect();
                let card = CardinalRbf::fit(&rbf, &params)?;
                let slots = centres
                    .iter()
                    .map(|i| textured.binary_search(i).unwrap_or_default())
                    .collect();
                Ok((card, slots))
            })
            .collect::<Result<Vec<_>, SynthError>>()?;
        Ok(Self {
            sets,
            canonical,
            textured,
            parts,
            nets,
            size,
        })
    }

    /// Synthesizes the image at `x`: the [`SetModel`]'s set and clamping, that set's shape and
    /// texture blend at the parameter used.
    ///
    /// # Errors
    /// [`SynthError::Select`] for a bad query; [`SynthError::Warp`] when the synthesized
    /// shape cannot be rasterised (coordinates beyond the rasteriser's range).
    pub fn synthesize_into(&self, x: &[f64], out: &mut ImageSynthesis) -> Result<(), SynthError> {
        self.sets.synthesize_into(x, &mut out.shape)?;
        self.render(out)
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

    /// Synthesizes from set `set` at `param` as given (no selection, no clamping): what the
    /// viewer draws for a set some other logic chose. `out.synthesis().clamped` is false.
    ///
    /// # Errors
    /// [`SynthError::SetIndex`] for a set that does not exist, [`SynthError::Select`] for a
    /// parameter of the wrong dimension or not finite, and as [`Self::synthesize_into`].
    pub fn synthesize_with_set_into(
        &self,
        set: usize,
        param: &[f64],
        out: &mut ImageSynthesis,
    ) -> Result<(), SynthError> {
        self.check_set(set)?;
        check_query(param, self.sets.param_dim())?;
        let s = &mut out.shape;
        s.prepare(self.sets.shape_len(), self.sets.param_dim());
        s.param_used.copy_from_slice(param);
        s.set = Some(set);
        s.clamped = false;
        s.from_nearest = false;
        s.clamp_distance = 0.0;
        self.sets.eval_set(set, s)?;
        self.render(out)
    }

    /// A session on this model: frame after frame, with the temporal consistency and
    /// adjacency of [`crate::Session`]. [`ImageSession::new`] makes one that owns its model
    /// (`Arc<ImageModel>`).
    #[must_use]
    pub fn session(&self) -> ImageSession<&Self> {
        ImageSession::new(self)
    }

    fn check_set(&self, set: usize) -> Result<(), SynthError> {
        if set < self.nets.len() {
            Ok(())
        } else {
            Err(SynthError::SetIndex {
                set,
                count: self.nets.len(),
            })
        }
    }

    /// The texture blend of `out`'s answer ([`Self::texture_blend_into`]), then the blend and
    /// warp.
    pub(super) fn render(&self, out: &mut ImageSynthesis) -> Result<(), SynthError> {
        self.texture_blend_into(&out.shape, &mut out.chosen, &mut out.weights)?;
        out.render(&self.parts, self.size)?;
        Ok(())
    }

    /// The texture blend of `synthesis`, an answer of this model's [`SetModel`], without
    /// rendering: `textures` receives indices into every part's [`ImagePart::textures`] and
    /// `weights` their weights (the same for every part), as its image blends them. That is
    /// the cardinal weights of its set at its parameter used, or, for an answer from the
    /// nearest examples ([`crate::Synthesis::from_nearest`]), the weights that blended its
    /// contour, on those examples' textures.
    ///
    /// # Errors
    /// [`SynthError::SetIndex`] for a synthesis without a set of this model,
    /// [`SynthError::Select`] for a parameter of the wrong dimension or not finite.
    pub fn texture_blend_into(
        &self,
        synthesis: &Synthesis,
        textures: &mut Vec<usize>,
        weights: &mut Vec<f64>,
    ) -> Result<(), SynthError> {
        let set = synthesis.set.unwrap_or(usize::MAX);
        self.check_set(set)?;
        let param = &synthesis.param_used;
        check_query(param, self.sets.param_dim())?;
        if synthesis.from_nearest && self.sets.nearest_weights_into(param, textures, weights) {
            // Every example is textured where such answers come, in index order.
            for e in textures.iter_mut() {
                let slot = self.textured.binary_search(e);
                debug_assert!(slot.is_ok(), "example {e} has no texture");
                *e = slot.unwrap_or_default();
            }
            return Ok(());
        }
        // An answer from the nearest examples whose blend cannot be made again would be drawn
        // with its set's texture; the blend is the same computation as its contour's.
        debug_assert!(
            !synthesis.from_nearest,
            "no blend for an answer from the nearest"
        );
        self.texture_weights_into(set, param, textures, weights)
    }

    /// The set model that selects sets and shapes, shared (clone the `Arc` to hold it).
    #[must_use]
    pub fn set_model(&self) -> &Arc<SetModel> {
        &self.sets
    }

    /// Index of the canonical example.
    #[must_use]
    pub fn canonical_example(&self) -> usize {
        self.canonical
    }

    /// The figure's parts in draw order (one for a single contour): each part's points,
    /// canonical mesh and textures.
    #[must_use]
    pub fn parts(&self) -> &[ImagePart] {
        &self.parts
    }

    /// The examples that have a canonical texture (those some set interpolates from, or every
    /// example where the set model may answer from the nearest examples), ascending.
    #[must_use]
    pub fn textured_examples(&self) -> &[usize] {
        &self.textured
    }

    /// Size `(width, height)` of the synthesized images (the examples' image size).
    #[must_use]
    pub fn image_size(&self) -> (u32, u32) {
        self.size
    }

    /// The texture blend of set `set` at `param`, without rendering (for an answer in hand,
    /// [`Self::texture_blend_into`], which also knows answers from the nearest examples):
    /// `textures` receives the
    /// indices into every part's [`ImagePart::textures`] of the set's centres and `weights`
    /// their cardinal
    /// weights, as [`Self::synthesize_with_set_into`] would blend them (the same weights for
    /// every part). For callers that warp on their own (the viewer draws each part's blend as
    /// a textured mesh on the GPU); together with [`crate::warp::CanonicalMesh::vertices_for_into`]
    /// of each part's points of the set's contour it is everything a render needs.
    ///
    /// # Errors
    /// [`SynthError::SetIndex`] for a set that does not exist, [`SynthError::Select`] for a
    /// parameter of the wrong dimension or not finite.
    pub fn texture_weights_into(
        &self,
        set: usize,
        param: &[f64],
        textures: &mut Vec<usize>,
        weights: &mut Vec<f64>,
    ) -> Result<(), SynthError> {
        self.check_set(set)?;
        check_query(param, self.sets.param_dim())?;
        let (card, slots) = &self.nets[set];
        weights.resize(slots.len(), 0.0);
        card.weights_into(param, weights)?;
        textures.clear();
        textures.extend_from_slice(slots);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::SelectError;
    use crate::sets::{LearnParams, RegionRule, learn_trajectory};
    use crate::testutil::image::{SIZE, examples, interior_error, learned};

    fn model() -> (ExampleSeq, ImageModel) {
        let ex = examples(200, true);
        let sets = learned(&ex);
        let model = ImageModel::new(&ex, &sets, ImageOptions::new()).unwrap();
        (ex, model)
    }

    #[test]
    fn held_out_queries_reproduce_the_figure() {
        let (_, model) = model();
        let mut out = ImageSynthesis::new();
        for p in [[3.3, 4.1], [6.2, 5.5], [5.0, 5.0]] {
            model.synthesize_into(&p, &mut out).unwrap();
            assert!(!out.synthesis().clamped, "{p:?} should lie in a region");
            let img = out.image().unwrap();
            assert_eq!(img.dimensions(), SIZE);
            let (worst, count) = interior_error(p, img);
            assert!(count > 200, "{count} interior pixels");
            // Bilinear resampling twice (to the canonical frame and back) of a ramp of
            // ≤ 7 levels per pixel: a few levels at most.
            assert!(worst <= 6, "{p:?}: worst channel error {worst}");
            let sum: f64 = out.weights().iter().sum();
            assert!((sum - 1.0).abs() < 1e-9, "weights sum to {sum}");
            assert_eq!(out.stats().folded, 0);
        }
    }

    #[test]
    fn an_examples_own_parameter_reproduces_its_image() {
        let (ex, model) = model();
        let mut out = ImageSynthesis::new();
        let i = model.textured_examples()[0];
        let p = [ex.examples()[i].param[0], ex.examples()[i].param[1]];
        model.synthesize_into(&p, &mut out).unwrap();
        let (worst, _) = interior_error(p, out.image().unwrap());
        assert!(worst <= 6, "worst channel error {worst}");
    }

    #[test]
    fn images_of_another_size_draw_the_figure_scaled_to_fit() {
        let (_, model) = model();
        let p = [4.4, 4.6];
        let same = model.synthesize(&p).unwrap();
        let coverage = |img: &PremulImage| -> f64 {
            img.pixels().iter().map(|px| f64::from(px[3]) / 255.0).sum()
        };
        let base = coverage(same.image().unwrap());
        // Twice as wide and three times as tall: scaled by 2, centred vertically.
        let (w, h) = (SIZE.0 * 2, SIZE.1 * 3);
        let mut big = ImageSynthesis::with_size(w, h).unwrap();
        assert_eq!(big.size(), Some((w, h)));
        model.synthesize_into(&p, &mut big).unwrap();
        let img = big.image().unwrap();
        assert_eq!(img.dimensions(), (w, h));
        // Four times the area, within the edges' antialiasing.
        let ratio = coverage(img) / base;
        assert!((ratio - 4.0).abs() < 0.1, "{ratio}");
        // The shape answer stays in the examples' pixels.
        assert_eq!(big.synthesis().shape, same.synthesis().shape);
        // Nothing is drawn in the bands above and below the scaled frame.
        let band = (h - SIZE.1 * 2) / 2;
        let rows = |r: std::ops::Range<u32>| {
            r.flat_map(|y| (0..w).map(move |x| (x, y)))
                .all(|(x, y)| img.get(x, y).is_some_and(|px| px[3] == 0))
        };
        assert!(rows(0..band) && rows(h - band..h));
        assert!(ImageSynthesis::with_size(0, 4).is_err());
    }

    #[test]
    fn only_the_centres_are_textured() {
        let ex = examples(200, true);
        // Validated sets interpolate from every example of their regions; the paper's sets
        // from their hull members only, so most examples' images are never stored.
        let hulls = LearnParams::new(0.5).with_validity(RegionRule::ConvexHull);
        let paper = learn_trajectory(&ex, hulls).unwrap();
        for learned in [&learned(&ex), &paper] {
            let model = ImageModel::new(&ex, learned, ImageOptions::new()).unwrap();
            let sets = model.set_model();
            let mut centres: Vec<usize> = (0..sets.set_count())
                .flat_map(|s| sets.centres(s).to_vec())
                .collect();
            centres.sort_unstable();
            centres.dedup();
            assert_eq!(model.textured_examples(), centres.as_slice());
            assert_eq!(model.parts().len(), 1);
            assert_eq!(model.parts()[0].textures().len(), centres.len());
            assert!(model.canonical_example() < ex.len());
        }
        let model = ImageModel::new(&ex, &paper, ImageOptions::new()).unwrap();
        let textured = model.textured_examples().len();
        assert!(textured < ex.len() / 2, "{textured} of {}", ex.len());
    }

    #[test]
    fn a_given_set_and_a_session_render_what_selection_renders() {
        let (_, model) = model();
        let p = [4.0, 6.0];
        let by_model = model.synthesize(&p).unwrap();
        let set = by_model.synthesis().set.unwrap();
        let mut by_set = ImageSynthesis::new();
        model
            .synthesize_with_set_into(set, &p, &mut by_set)
            .unwrap();
        assert_eq!(by_set.image(), by_model.image());
        // Each carries the set's error bound at the parameter, the shape answer's.
        let bound = model.set_model().bound_at(set, &p);
        assert_eq!(by_model.bound(), Some(bound));
        assert_eq!(by_set.bound(), Some(bound));
        let mut session = model.session();
        let by_session = session.synthesize(&p).unwrap();
        assert_eq!(by_session.synthesis().set, Some(set));
        assert_eq!(by_session.bound(), Some(bound));
        assert_eq!(by_session.image(), by_model.image());
        assert_eq!(session.active(), Some(set));
        assert_eq!(session.events().len(), 1);
        // A session that owns its model answers the same, on the same shared set model.
        let model = Arc::new(model);
        let mut owning = ImageSession::new(Arc::clone(&model));
        assert!(std::ptr::eq(
            owning.shapes().model(),
            Arc::as_ptr(model.set_model())
        ));
        assert_eq!(owning.synthesize(&p).unwrap().image(), by_model.image());
    }

    #[test]
    fn parts_are_drawn_in_order_each_with_its_own_mesh() {
        use crate::testutil::image::{BADGE, badge, parted_examples, rect, truth_at};
        let ex = parted_examples(200);
        // As one contour, two disjoint squares are no simple polygon: nothing to mesh.
        let single = ExampleSeq::new(ex.examples().to_vec()).unwrap();
        assert!(matches!(
            ImageModel::new(&single, &learned(&single), ImageOptions::new()),
            Err(SynthError::DegenerateCanonical { .. })
        ));
        let model = ImageModel::new(&ex, &learned(&ex), ImageOptions::new()).unwrap();
        assert_eq!(model.parts().len(), 2);
        // The badge slides along the rectangle, so each example's image hides another stretch
        // of it; those texels come from the examples that show them. Without that, a ghost of
        // the badge would show beside it, blended from the set's examples.
        assert_eq!(model.parts()[1].points(), 24..48);
        let mut out = ImageSynthesis::new();
        for p in [[3.3, 4.1], [6.2, 5.5]] {
            model.synthesize_into(&p, &mut out).unwrap();
            assert!(!out.synthesis().clamped, "{p:?}");
            assert_eq!(out.stats().folded, 0);
            let img = out.image().unwrap();
            let (bx0, by0, bx1, by1) = badge(p);
            let (x0, y0, x1, y1) = rect(p);
            let (mut on_badge, mut on_rect) = (0, 0);
            for y in 0..SIZE.1 {
                for x in 0..SIZE.0 {
                    let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                    let inside = |(a, b, c, d): (f64, f64, f64, f64)| {
                        cx > a + 2.0 && cx < c - 2.0 && cy > b + 2.0 && cy < d - 2.0
                    };
                    let near = |(a, b, c, d): (f64, f64, f64, f64)| {
                        cx > a - 2.0 && cx < c + 2.0 && cy > b - 2.0 && cy < d + 2.0
                    };
                    let s = img.get(x, y).unwrap();
                    let want = if inside((bx0, by0, bx1, by1)) {
                        on_badge += 1;
                        BADGE
                    } else if inside((x0, y0, x1, y1)) && !near((bx0, by0, bx1, by1)) {
                        on_rect += 1;
                        truth_at(p, x, y).unwrap()
                    } else {
                        continue;
                    };
                    let worst = (0..3).map(|c| want[c].abs_diff(s[c])).max().unwrap();
                    assert!(
                        worst <= 6 && s[3] == 255,
                        "{p:?} at ({x}, {y}): {s:?} vs {want:?}"
                    );
                }
            }
            assert!(on_badge > 40 && on_rect > 40, "{on_badge} {on_rect}");
        }
    }

    #[test]
    fn images_given_on_demand_make_the_same_model() {
        let (ex, model) = model();
        let bare = ExampleSeq::new(
            ex.examples()
                .iter()
                .map(|e| crate::Example::new(e.param.clone(), e.shape.clone()))
                .collect(),
        )
        .unwrap();
        let sets = learned(&ex);
        let asked = std::sync::Mutex::new(Vec::new());
        let on_demand = ImageModel::from_set_model_with_images(
            SetModel::new(&bare, &sets).unwrap(),
            &bare,
            &sets,
            ImageOptions::new(),
            |i| {
                asked.lock().unwrap().push(i);
                ex.examples()[i].image.clone().ok_or(SynthError::NoImages)
            },
        )
        .unwrap();
        let mut asked = asked.into_inner().unwrap();
        asked.sort_unstable();
        assert_eq!(
            asked,
            model.textured_examples(),
            "only the centres are asked for"
        );
        for p in [[3.3, 4.1], [6.2, 5.5]] {
            assert_eq!(
                on_demand.synthesize(&p).unwrap().image(),
                model.synthesize(&p).unwrap().image()
            );
        }
        let first = model.textured_examples()[0];
        let odd = ImageModel::from_set_model_with_images(
            SetModel::new(&bare, &sets).unwrap(),
            &bare,
            &sets,
            ImageOptions::new(),
            |i| {
                let (w, h) = if i == first {
                    (SIZE.0 + 1, SIZE.1)
                } else {
                    SIZE
                };
                Ok(image::RgbaImage::new(w, h))
            },
        );
        assert!(
            matches!(odd, Err(SynthError::ImageSize { .. })),
            "{:?}",
            odd.map(|_| ())
        );
        let missing = ImageModel::from_set_model_with_images(
            SetModel::new(&bare, &sets).unwrap(),
            &bare,
            &sets,
            ImageOptions::new(),
            |_| Err(SynthError::NoImages),
        );
        assert_eq!(missing.unwrap_err(), SynthError::NoImages);
    }

    #[test]
    fn texture_weights_are_the_ones_a_render_blends() {
        let (_, model) = model();
        let out = model.synthesize(&[4.0, 6.0]).unwrap();
        let s = out.synthesis();
        let (mut textures, mut weights) = (vec![7], Vec::new());
        model
            .texture_weights_into(s.set.unwrap(), &s.param_used, &mut textures, &mut weights)
            .unwrap();
        assert_eq!(textures, out.texture_indices());
        assert_eq!(weights, out.weights());
        let count = model.set_model().set_count();
        assert_eq!(
            model
                .texture_weights_into(count, &[1.0, 1.0], &mut textures, &mut weights)
                .unwrap_err(),
            SynthError::SetIndex { set: count, count }
        );
        assert!(matches!(
            model.texture_weights_into(0, &[f64::NAN, 1.0], &mut textures, &mut weights),
            Err(SynthError::Select(SelectError::QueryNonFinite { .. }))
        ));
    }

    #[test]
    fn clamped_queries_render_at_the_clamped_parameter() {
        let (_, model) = model();
        let out = model.synthesize(&[40.0, 5.0]).unwrap();
        assert!(out.synthesis().clamped);
        let mut direct = ImageSynthesis::new();
        let s = out.synthesis();
        model
            .synthesize_with_set_into(s.set.unwrap(), &s.param_used, &mut direct)
            .unwrap();
        assert_eq!(direct.image(), out.image());
    }

    #[test]
    fn repeated_queries_reuse_the_buffers() {
        let (_, model) = model();
        let mut out = ImageSynthesis::new();
        model.synthesize_into(&[3.0, 3.0], &mut out).unwrap();
        let image_ptr = out.image().unwrap().pixels().as_ptr();
        let weights_cap = out.weights.capacity();
        let vertices_ptr = out.vertices.as_ptr();
        model.synthesize_into(&[6.0, 6.0], &mut out).unwrap();
        assert_eq!(out.image().unwrap().pixels().as_ptr(), image_ptr);
        assert_eq!(out.vertices.as_ptr(), vertices_ptr);
        assert!(out.weights.capacity() == weights_cap || out.weights.len() > weights_cap);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let bare = examples(200, false);
        let sets = learned(&bare);
        assert_eq!(
            ImageModel::new(&bare, &sets, ImageOptions::new()).unwrap_err(),
            SynthError::NoImages
        );
        let (ex, model) = model();
        assert!(matches!(
            model.synthesize(&[1.0]),
            Err(SynthError::Select(SelectError::QueryDimension {
                expected: 2,
                found: 1
            }))
        ));
        assert!(matches!(
            model.synthesize(&[1.0, f64::INFINITY]),
            Err(SynthError::Select(SelectError::QueryNonFinite {
                component: 1,
                ..
            }))
        ));
        let count = model.set_model().set_count();
        assert_eq!(
            model
                .synthesize_with_set_into(count, &[1.0, 1.0], &mut ImageSynthesis::new())
                .unwrap_err(),
            SynthError::SetIndex { set: count, count }
        );
        let fewer = ExampleSeq::new(ex.examples()[..50].to_vec()).unwrap();
        let sets = learned(&ex);
        assert!(matches!(
            ImageModel::from_set_model(
                model.set_model().clone(),
                &fewer,
                &sets,
                ImageOptions::new()
            ),
            Err(SynthError::ExampleCount { .. })
        ));
        // The same examples with four points fewer per shape: not the model's examples.
        let shorter = ExampleSeq::new(
            ex.examples()
                .iter()
                .map(|e| {
                    let mut e = e.clone();
                    e.shape.truncate(e.shape.len() - 4);
                    e
                })
                .collect(),
        )
        .unwrap();
        let err = ImageModel::from_set_model(
            model.set_model().clone(),
            &shorter,
            &sets,
            ImageOptions::new(),
        )
        .unwrap_err();
        assert_eq!(
            err,
            SynthError::Dimension {
                field: "shape_len",
                model: ex.shape_len(),
                examples: ex.shape_len() - 4
            }
        );
        assert!(err.to_string().contains("shape_len"), "{err}");
        assert!(matches!(
            ImageModel::new(
                &ex,
                &sets,
                ImageOptions::new().with_interior_spacing_px(-1.0)
            ),
            Err(SynthError::BadOption { .. })
        ));
        let none = learn_trajectory(&ex, LearnParams::new(1e-12)).unwrap();
        if none.sets().is_empty() {
            assert_eq!(
                ImageModel::new(&ex, &none, ImageOptions::new()).unwrap_err(),
                SynthError::NoSets
            );
        }
    }
}
