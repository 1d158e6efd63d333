//! Learning a [`ViewerState`]: on a built-in walk of armsim's arm, or over a file's examples.

use std::collections::VecDeque;
use std::sync::Arc;

use armsim::{ArmPose, Preset, Scene, WalkSpec};
use exsets_core::{
    ExampleSeq, ImageModel, ImageOptions, LearnParams, LearnedSets, Session, SetModel, SynthError,
    baseline::GlobalRbf, learn_trajectory,
};
use glam::DVec2;
use image::RgbaImage;

use super::frame::BlendScratch;
use super::{Images, LOG_CAPACITY, ViewerState, sections_of};
use crate::config::LearnConfig;
use crate::error::ViewerError;
use crate::job::{Progress, Stage};
use crate::plane::ParamPlane;

/// Where the examples' pictures come from.
pub(super) enum Pictures<'a> {
    /// No image model.
    None,
    /// Rendered from the examples' poses, on demand (the centres only).
    Render(&'a [ArmPose]),
    /// The examples' own images (from a file).
    Examples,
}

impl ViewerState {
    /// Learns a model on a `samples`-long realistic walk of `preset` (seeded), with the
    /// single global network beside it for comparison, without images.
    ///
    /// # Errors
    /// Invalid parameters, or a walk on which no set forms.
    pub fn learn(
        preset: Preset,
        params: LearnParams,
        samples: usize,
        seed: u64,
    ) -> Result<Self, ViewerError> {
        let config = LearnConfig {
            preset,
            samples,
            seed,
            params,
            images: false,
        };
        Self::build(&config, &Progress::default())
    }

    /// Learns what `config` says, reporting each stage to `progress` (and stopping with
    /// [`ViewerError::Cancelled`] when it is cancelled). With images, only the examples some
    /// set interpolates from are rendered.
    ///
    /// # Errors
    /// Invalid parameters, a walk on which no set forms, or an image model that cannot be
    /// built.
    pub fn build(config: &LearnConfig, progress: &Progress) -> Result<Self, ViewerError> {
        progress.enter(Stage::Examples)?;
        let scene = config.preset.scene();
        let walk = scene.random_walk(&WalkSpec {
            samples: config.samples,
            seed: config.seed,
            ..WalkSpec::default()
        })?;
        let images = if config.images {
            Pictures::Render(&walk.poses)
        } else {
            Pictures::None
        };
        let name = config.preset.name().to_owned();
        Self::assemble(config, name, Some(scene), walk.seq, None, images, progress)
    }

    /// The model over `examples`: `learned` as given or learned now, the networks, and the
    /// image model from `pictures` (rendered ones need the scene).
    pub(super) fn assemble(
        config: &LearnConfig,
        name: String,
        scene: Option<Scene>,
        examples: ExampleSeq,
        learned: Option<LearnedSets>,
        pictures: Pictures<'_>,
        progress: &Progress,
    ) -> Result<Self, ViewerError> {
        progress.enter(Stage::Sets)?;
        let learned = match learned {
            Some(l) => l,
            None => learn_trajectory(&examples, config.params.clone())?,
        };
        progress.enter(Stage::Networks)?;
        let global = GlobalRbf::new(&examples, &learned.params().rbf)?;
        let model = Arc::new(SetModel::new(&examples, &learned)?);
        let image_model = match pictures {
            Pictures::None => None,
            Pictures::Render(poses) => {
                progress.enter(Stage::Textures)?;
                let scene = scene.as_ref().ok_or(SynthError::NoImages)?;
                Some(ImageModel::from_set_model_with_images(
                    Arc::clone(&model),
                    &examples,
                    &learned,
                    ImageOptions::new(),
                    |i| {
                        poses
                            .get(i)
                            .map(|pose| scene.render(pose))
                            .ok_or(SynthError::NoImages)
                    },
                )?)
            }
            Pictures::Examples => {
                progress.enter(Stage::Textures)?;
                Some(ImageModel::from_set_model(
                    Arc::clone(&model),
                    &examples,
                    &learned,
                    ImageOptions::new(),
                )?)
            }
        };
        let images = image_model.map(|model| {
            let (w, h) = model.image_size();
            // Images of another size than the scene (or without one) get a blank backdrop.
            let background = scene
                .as_ref()
                .map(|s| s.render_poses(&[], 1.0))
                .filter(|b| b.dimensions() == (w, h))
                .unwrap_or_else(|| RgbaImage::from_pixel(w, h, image::Rgba([255, 255, 255, 255])));
            Images { model, background }
        });
        let plane = ParamPlane::of(&examples);
        let slice = examples
            .examples()
            .first()
            .map(|e| e.param[2.min(e.param.len())..].to_vec())
            .unwrap_or_default();
        let sections = sections_of(&learned, &plane, &slice);
        let figure_frame = match &images {
            Some(i) => {
                let (w, h) = i.model.image_size();
                (DVec2::ZERO, DVec2::new(f64::from(w), f64::from(h)))
            }
            None => contour_bounds(&examples),
        };
        Ok(Self {
            config: config.clone(),
            name,
            file: None,
            scene,
            plane,
            slice,
            sections,
            figure_frame,
            examples,
            learned,
            session: Session::new(model),
            global,
            images,
            frame: None,
            serial: 0,
            log: VecDeque::with_capacity(LOG_CAPACITY),
            scratch: BlendScratch::default(),
            bound_map: std::sync::OnceLock::new(),
            id: Self::next_id(),
        })
    }
}

/// The bounds of every example's contour, with a margin of 5 % of the larger side each side.
fn contour_bounds(examples: &ExampleSeq) -> (DVec2, DVec2) {
    let (min, max) = examples
        .examples()
        .iter()
        .flat_map(|e| &e.shape)
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let pad = DVec2::splat((max - min).max_element().max(1.0) * 0.05);
    (min - pad, max + pad)
}

#[cfg(test)]
mod tests {
    use armsim::Preset;
    use exsets_core::{LearnParams, SetError};

    use super::*;

    #[test]
    fn learning_errors_are_reported() {
        assert!(matches!(
            ViewerState::learn(Preset::Paper, LearnParams::new(-1.0), 100, 1),
            Err(ViewerError::Learn(SetError::Epsilon(_)))
        ));
    }
}
