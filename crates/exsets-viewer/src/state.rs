//! [`ViewerState`]: what the viewer shows, computed from the dragged hand position.

use std::collections::VecDeque;
use std::path::Path;
use std::sync::Arc;

use armsim::{ArmPose, Preset, Scene, WalkSpec};
use exsets_core::{
    ExampleSeq, ImageModel, ImageOptions, ImageSynthesis, LearnParams, LearnedSets, Session,
    SetModel, SynthError, Synthesis, Synthesizer, Transition,
    baseline::GlobalRbf,
    learn_trajectory,
    warp::{BlendWarper, PremulImage, TextureBlend},
};
use glam::DVec2;
use image::RgbaImage;

use crate::config::LearnConfig;
use crate::error::ViewerError;
use crate::job::{Progress, Stage};

/// Transitions kept in the viewer's log (older ones are dropped).
pub const LOG_CAPACITY: usize = 256;

/// One part of the textured arm of one frame: the set's texture blend and where the part's
/// mesh lands.
#[derive(Debug, Clone, PartialEq)]
pub struct PartTexture {
    /// The blend of the set's canonical textures of this part over its canonical frame
    /// ([`exsets_core::synth::ImagePart::mesh`]'s `frame()`), by [`BlendWarper::blend_into`].
    pub image: PremulImage,
    /// The part's canonical mesh vertices for the sets' contour, scene pixels.
    pub vertices: Vec<DVec2>,
}

/// The textured arm of one frame: one [`PartTexture`] per part of the figure
/// ([`ImageModel::parts`]), in draw order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameTexture {
    /// The parts, drawn first to last.
    pub parts: Vec<PartTexture>,
}

/// Everything shown for one query.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Counts the frames of this state, from 1: a new value means new content.
    pub serial: u64,
    /// The dragged hand position, pixels.
    pub hand: DVec2,
    /// The example sets' answer (set, parameter used, clamping, contour).
    pub synthesis: Synthesis,
    /// Validity error of the sets' contour, in upper-arm lengths.
    pub validity_error: f64,
    /// Whether the sets' contour is a physically valid arm.
    pub valid: bool,
    /// The single global network's contour at the same query.
    pub global_shape: Vec<DVec2>,
    /// Validity error of the global network's contour, in upper-arm lengths.
    pub global_validity_error: f64,
    /// The true arm's contour, when the hand position is reachable.
    pub truth: Option<Vec<DVec2>>,
    /// The textured arm, when the model has images.
    pub texture: Option<FrameTexture>,
}

/// The image side of a model: the image model and the scene without the arm (the backdrop
/// of exported frames).
#[derive(Debug)]
struct Images {
    model: ImageModel,
    background: RgbaImage,
}

/// The hand position a parameter names (its first two components; `None` for fewer).
pub(crate) fn hand_of(param: &[f64]) -> Option<DVec2> {
    match param {
        [x, y, ..] => Some(DVec2::new(*x, *y)),
        _ => None,
    }
}

/// Where the examples' pictures come from.
enum Pictures<'a> {
    /// No image model.
    None,
    /// Rendered from the examples' poses, on demand (the centres only).
    Render(&'a [ArmPose]),
    /// The examples' own images (from a file).
    Examples,
}

/// The `format` field of a file's JSON `text`.
fn file_format(path: &Path, text: &str) -> Result<String, ViewerError> {
    #[derive(serde::Deserialize)]
    struct Header {
        format: String,
    }
    serde_json::from_str::<Header>(text)
        .map(|h| h.format)
        .map_err(|e| ViewerError::File {
            path: path.to_owned(),
            reason: format!("not an exsets file: {e}"),
        })
}

/// Scratch of the texture blend, kept across frames.
#[derive(Debug, Default)]
struct BlendScratch {
    textures: Vec<usize>,
    weights: Vec<f64>,
    warper: BlendWarper,
}

/// The viewer's state: scene, examples, model, session, baseline, current frame and log.
#[derive(Debug)]
pub struct ViewerState {
    config: LearnConfig,
    scene: Scene,
    examples: ExampleSeq,
    learned: LearnedSets,
    session: Session<Arc<SetModel>>,
    global: GlobalRbf,
    images: Option<Images>,
    frame: Option<Frame>,
    serial: u64,
    log: VecDeque<Transition>,
    scratch: BlendScratch,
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
        Self::assemble(config, scene, walk.seq, None, images, progress)
    }

    /// Opens an examples file (learned with `config`'s parameters) or a model file (its sets
    /// as saved), in the command line's formats (`exsets gen` / `exsets fit`), over
    /// `config`'s scene. The file's images, if any, make the textured arm when
    /// `config.images` is on.
    ///
    /// # Errors
    /// [`ViewerError::File`] for a file that cannot be read or is not a valid examples or
    /// model file (the message names the field at fault), or whose parameters are not 2-D
    /// hand positions; then as [`Self::build`].
    pub fn open(
        path: &Path,
        config: &LearnConfig,
        progress: &Progress,
    ) -> Result<Self, ViewerError> {
        progress.enter(Stage::Examples)?;
        // The viewer's error names the file; the reason says where in it and what is wrong.
        let file_error = |e: exsets_format::FormatError| ViewerError::File {
            reason: e.reason(),
            path: e.path,
        };
        let text = exsets_format::read_text(path).map_err(file_error)?;
        let (seq, learned) = match file_format(path, &text)?.as_str() {
            exsets_format::MODEL_FORMAT => {
                let file = exsets_format::model_from_str(path, &text).map_err(file_error)?;
                (file.seq, Some(file.learned))
            }
            exsets_format::EXAMPLES_FORMAT => {
                let file = exsets_format::examples_from_str(path, &text).map_err(file_error)?;
                (file.seq, None)
            }
            other => {
                return Err(ViewerError::File {
                    path: path.to_owned(),
                    reason: format!(
                        "field `format` is {other:?}; the viewer opens {:?} and {:?} files",
                        exsets_format::EXAMPLES_FORMAT,
                        exsets_format::MODEL_FORMAT
                    ),
                });
            }
        };
        if seq.param_dim() != 2 {
            return Err(ViewerError::File {
                path: path.to_owned(),
                reason: format!(
                    "parameters are {}-dimensional; the viewer shows 2-D hand positions",
                    seq.param_dim()
                ),
            });
        }
        let scene = config.preset.scene().with_contour_points(seq.shape_len())?;
        // The view scores and draws the figure as armsim's arm: a contour of other parts (an
        // imported silhouette, another figure) would be scored as an arm it is not.
        if seq.parts() != scene.layout().parts() {
            return Err(ViewerError::File {
                path: path.to_owned(),
                reason: format!(
                    "the figure's contour has parts {:?}, armsim's arm of {} points has {:?}; \
                     the viewer shows armsim's arm only (use `exsets synth` and `exsets inspect` \
                     for other figures)",
                    seq.parts(),
                    seq.shape_len(),
                    scene.layout().parts()
                ),
            });
        }
        let images = if config.images && seq.image_size().is_some() {
            Pictures::Examples
        } else {
            Pictures::None
        };
        let mut config = config.clone();
        config.samples = seq.len();
        if let Some(l) = &learned {
            config.params = l.params().clone();
        }
        Self::assemble(&config, scene, seq, learned, images, progress)
    }

    /// The model over `examples`: `learned` as given or learned now, the networks, and the
    /// image model from `pictures`.
    fn assemble(
        config: &LearnConfig,
        scene: Scene,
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
            let background = scene.render_poses(&[], 1.0);
            // Images of another size than the scene get a blank backdrop of their size.
            let background = if background.dimensions() == model.image_size() {
                background
            } else {
                let (w, h) = model.image_size();
                RgbaImage::from_pixel(w, h, image::Rgba([255, 255, 255, 255]))
            };
            Images { model, background }
        });
        Ok(Self {
            config: config.clone(),
            scene,
            examples,
            learned,
            session: Session::new(model),
            global,
            images,
            frame: None,
            serial: 0,
            log: VecDeque::with_capacity(LOG_CAPACITY),
            scratch: BlendScratch::default(),
        })
    }

    /// Moves the hand to `hand` and recomputes the frame (the session decides the set).
    ///
    /// # Errors
    /// A non-finite position; the state is then unchanged.
    pub fn drag_to(&mut self, hand: DVec2) -> Result<(), ViewerError> {
        if !hand.is_finite() {
            return Err(ViewerError::NonFiniteHand {
                x: hand.x,
                y: hand.y,
            });
        }
        let (mut synthesis, mut texture) = self
            .frame
            .take()
            .map(|f| (f.synthesis, f.texture))
            .unwrap_or_default();
        let q = [hand.x, hand.y];
        self.session.synthesize_into(&q, &mut synthesis)?;
        for t in self.session.take_events() {
            if self.log.len() == LOG_CAPACITY {
                self.log.pop_front();
            }
            self.log.push_back(t);
        }
        let texture = match &self.images {
            Some(images) => {
                let mut t = texture.take().unwrap_or_default();
                textured_arm(images, &synthesis, &mut self.scratch, &mut t)?;
                Some(t)
            }
            None => None,
        };
        let validity = self.scene.validity(&synthesis.shape)?;
        let global = self.global.synthesize(&q)?;
        let global_validity = self.scene.validity(&global.shape)?;
        self.serial += 1;
        self.frame = Some(Frame {
            serial: self.serial,
            hand,
            validity_error: validity.rms_upper_arm,
            valid: validity.is_valid,
            synthesis,
            global_shape: global.shape,
            global_validity_error: global_validity.rms_upper_arm,
            truth: self.scene.truth(hand).ok().map(|t| t.contour),
            texture,
        });
        Ok(())
    }

    /// Moves the hand by `delta` pixels from where it is (keyboard control); from the first
    /// example's position when nothing was dragged yet.
    ///
    /// # Errors
    /// As [`ViewerState::drag_to`].
    pub fn nudge(&mut self, delta: DVec2) -> Result<(), ViewerError> {
        let from = self
            .frame
            .as_ref()
            .map_or_else(|| self.hands().next().unwrap_or_default(), |f| f.hand);
        self.drag_to(from + delta)
    }

    /// Forgets the active set: the next position is answered as a first query.
    pub fn reset_session(&mut self) {
        self.session.reset();
    }

    /// The current frame, once a position was given.
    #[must_use]
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// The set transitions so far, oldest first (at most [`LOG_CAPACITY`]).
    pub fn transitions(&self) -> impl ExactSizeIterator<Item = &Transition> + DoubleEndedIterator {
        self.log.iter()
    }

    /// The active set.
    #[must_use]
    pub fn active_set(&self) -> Option<usize> {
        self.session.active()
    }

    /// The scene.
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The examples the model was learned from.
    #[must_use]
    pub fn examples(&self) -> &ExampleSeq {
        &self.examples
    }

    /// The learned sets (members, regions, adjacency).
    #[must_use]
    pub fn learned(&self) -> &LearnedSets {
        &self.learned
    }

    /// The examples' hand positions, in order.
    pub fn hands(&self) -> impl Iterator<Item = DVec2> + '_ {
        self.examples
            .examples()
            .iter()
            .filter_map(|e| hand_of(&e.param))
    }

    /// What the model was learned from.
    #[must_use]
    pub fn config(&self) -> &LearnConfig {
        &self.config
    }

    /// The image model, when learned with images.
    #[must_use]
    pub fn images(&self) -> Option<&ImageModel> {
        self.images.as_ref().map(|i| &i.model)
    }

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

    /// The model answering queries.
    #[must_use]
    pub fn model(&self) -> &SetModel {
        self.session.model()
    }
}

/// The sets' textured arm for `synthesis`: blend weights of its set at the parameter used,
/// then for each part the blend over its canonical frame and its mesh vertices for the
/// contour.
fn textured_arm(
    images: &Images,
    synthesis: &Synthesis,
    scratch: &mut BlendScratch,
    out: &mut FrameTexture,
) -> Result<(), ViewerError> {
    let model = &images.model;
    let set = synthesis.set.ok_or(ViewerError::NoFrame)?;
    model.texture_weights_into(
        set,
        &synthesis.param_used,
        &mut scratch.textures,
        &mut scratch.weights,
    )?;
    let parts = model.parts();
    out.parts.truncate(parts.len());
    while out.parts.len() < parts.len() {
        out.parts.push(PartTexture {
            image: PremulImage::new(1, 1).map_err(SynthError::from)?,
            vertices: Vec::new(),
        });
    }
    for (part, t) in parts.iter().zip(&mut out.parts) {
        let mesh = part.mesh();
        t.vertices.resize(mesh.vertex_count(), DVec2::ZERO);
        mesh.vertices_for_into(&synthesis.shape[part.points()], &mut t.vertices)
            .map_err(SynthError::from)?;
        let blend = TextureBlend::chosen(part.textures(), &scratch.textures, &scratch.weights);
        scratch
            .warper
            .blend_into(mesh, blend, &mut t.image)
            .map_err(SynthError::from)?;
    }
    Ok(())
}

/// Composites premultiplied `arm` over the straight-alpha `picture` of the same size.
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
    use exsets_core::{Reason, SetError};

    use super::*;

    fn viewer() -> ViewerState {
        ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 1500, 1).unwrap()
    }

    #[test]
    fn dragging_along_the_examples_hands_over_between_adjacent_sets() {
        let mut v = viewer();
        let path: Vec<DVec2> = v.hands().take(600).collect();
        let mut elbows = std::collections::BTreeSet::new();
        let (mut invalid, mut global_invalid) = (0, 0);
        for &hand in &path {
            v.drag_to(hand).unwrap();
            let f = v.frame().unwrap();
            invalid += usize::from(!f.valid);
            global_invalid += usize::from(f.global_validity_error > 0.02);
            elbows.insert(format!("{:?}", v.scene().truth(hand).unwrap().elbow));
        }
        assert_eq!(elbows.len(), 2, "the path crosses the elbow boundary");
        assert!(
            invalid * 50 <= path.len(),
            "{invalid} invalid frames of {}",
            path.len()
        );
        assert!(global_invalid >= invalid, "{global_invalid} vs {invalid}");
        let log: Vec<Transition> = v.transitions().copied().collect();
        assert!(log.len() > 2);
        assert_eq!(log[0].reason, Reason::Initial);
        // Only a jump (after the patience ran out) may leave the adjacency graph.
        for t in log[1..].iter().filter(|t| t.reason != Reason::Jump) {
            assert!(v.model().adjacent(t.from.unwrap()).contains(&t.to), "{t:?}");
        }
        let jumps = log.iter().filter(|t| t.reason == Reason::Jump).count();
        assert!(
            jumps * 4 <= log.len(),
            "{jumps} jumps in {} transitions",
            log.len()
        );
    }

    #[test]
    fn a_far_drag_is_clamped_and_the_global_network_is_shown_beside() {
        let mut v = viewer();
        v.drag_to(DVec2::new(250.0, 10.0)).unwrap();
        let f = v.frame().unwrap().clone();
        assert!(f.synthesis.clamped && f.synthesis.clamp_distance > 0.0);
        assert_eq!(f.global_shape.len(), f.synthesis.shape.len());
        v.nudge(DVec2::new(-1.0, 0.0)).unwrap();
        assert_eq!(v.frame().unwrap().hand, DVec2::new(249.0, 10.0));
        assert!(matches!(
            v.drag_to(DVec2::new(f64::NAN, 0.0)),
            Err(ViewerError::NonFiniteHand { .. })
        ));
        assert_eq!(v.frame().unwrap().hand, DVec2::new(249.0, 10.0));
        v.reset_session();
        assert_eq!(v.active_set(), None);
    }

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

    #[test]
    fn textured_frames_blend_the_sets_textures() {
        let config = LearnConfig {
            samples: 400,
            ..LearnConfig::default()
        };
        let mut v = ViewerState::build(&config, &Progress::default()).unwrap();
        let ex = &v.examples().examples()[50].param;
        v.drag_to(DVec2::new(ex[0], ex[1])).unwrap();
        let f = v.frame().unwrap();
        let texture = f.texture.as_ref().unwrap();
        let images = v.images().unwrap();
        // The arm's two parts, upper arm then forearm.
        assert_eq!(texture.parts.len(), 2);
        let (mut idx, mut w) = (Vec::new(), Vec::new());
        let s = &f.synthesis;
        images
            .texture_weights_into(s.set.unwrap(), &s.param_used, &mut idx, &mut w)
            .unwrap();
        for (t, part) in texture.parts.iter().zip(images.parts()) {
            // Every texel is valid premultiplied RGBA, and the link is there.
            assert!(
                t.image
                    .pixels()
                    .iter()
                    .all(|p| p[..3].iter().all(|&c| c <= p[3]))
            );
            assert!(t.image.pixels().iter().filter(|p| p[3] == 255).count() > 500);
            // The mesh lands on the part's points of the synthesized contour.
            let contour = part.mesh().contour_len();
            assert_eq!(&t.vertices[..contour], &f.synthesis.shape[part.points()]);
            // The texture is the set's blend at the parameter used (the blend itself, single
            // textures and clamped extrapolation, is tested in exsets-core's warp::blend).
            let mut want = PremulImage::new(1, 1).unwrap();
            let blend = TextureBlend::chosen(part.textures(), &idx, &w);
            BlendWarper::new()
                .blend_into(part.mesh(), blend, &mut want)
                .unwrap();
            assert_eq!(t.image, want);
        }
    }

    #[test]
    fn examples_and_model_files_open_and_bad_files_say_why() {
        let dir = tempfile::tempdir().unwrap();
        let config = LearnConfig {
            samples: 400,
            images: false,
            ..LearnConfig::default()
        };
        let built = ViewerState::build(&config, &Progress::default()).unwrap();
        let records = exsets_format::records_of(built.examples(), None);
        let examples = dir.path().join("ex.json");
        exsets_format::save_examples(&examples, &records, built.examples().parts()).unwrap();
        let model = dir.path().join("model.json");
        exsets_format::save_model(&model, &records, built.examples().parts(), built.learned())
            .unwrap();

        // An examples file learned with the same parameters is the built model again.
        let from_examples = ViewerState::open(&examples, &config, &Progress::default()).unwrap();
        let members = |v: &ViewerState| -> Vec<Vec<usize>> {
            v.learned()
                .sets()
                .iter()
                .map(|s| s.members().to_vec())
                .collect()
        };
        assert_eq!(members(&from_examples), members(&built));
        // A model file keeps its sets, whatever the panel's ε says.
        let mut other = config.clone();
        other.params.epsilon = 5.0;
        let mut from_model = ViewerState::open(&model, &other, &Progress::default()).unwrap();
        assert_eq!(members(&from_model), members(&built));
        assert_eq!(from_model.config().params.epsilon, config.params.epsilon);
        from_model.drag_to(DVec2::new(150.0, 150.0)).unwrap();

        let write = |name: &str, text: &str| {
            let p = dir.path().join(name);
            std::fs::write(&p, text).unwrap();
            p
        };
        let cases = [
            (dir.path().join("missing.json"), "cannot open"),
            (write("garbage.json", "{not json"), "not an exsets file"),
            (
                write(
                    "queries.json",
                    r#"{"format": "exsets-queries", "version": 1}"#,
                ),
                "the viewer opens",
            ),
            (
                write(
                    "three.json",
                    r#"{"format": "exsets-examples", "version": 1, "examples": [
                        {"param": [0, 0, 0], "shape": [[0, 0], [1, 0], [1, 1]]},
                        {"param": [1, 0, 0], "shape": [[0, 0], [2, 0], [1, 1]]}]}"#,
                ),
                "3-dimensional",
            ),
            (
                write(
                    "silhouette.json",
                    r#"{"format": "exsets-examples", "version": 1, "examples": [
                        {"param": [100, 100], "shape": [[0, 0], [1, 0], [1, 1], [0, 1],
                            [0, 2], [1, 2], [2, 2], [2, 3], [1, 3], [0, 3], [0, 4], [1, 4]]},
                        {"param": [101, 100], "shape": [[0, 0], [1, 0], [1, 1], [0, 1],
                            [0, 2], [1, 2], [2, 2], [2, 3], [1, 3], [0, 3], [0, 4], [1, 5]]}]}"#,
                ),
                "armsim's arm only",
            ),
            (
                write(
                    "nan.json",
                    r#"{"format": "exsets-examples", "version": 1, "examples": [
                        {"param": [0, "x"], "shape": [[0, 0], [1, 0], [1, 1]]}]}"#,
                ),
                "examples[0]",
            ),
        ];
        for (path, expected) in cases {
            let err = ViewerState::open(&path, &config, &Progress::default()).unwrap_err();
            assert!(matches!(err, ViewerError::File { .. }), "{path:?}: {err:?}");
            let msg = err.to_string();
            assert!(msg.contains(expected), "{path:?}: {msg}");
            let name = path.display().to_string();
            assert!(msg.starts_with(&name), "{msg}");
            assert_eq!(msg.matches(&name).count(), 1, "the path said once: {msg}");
        }
    }

    #[test]
    fn learning_errors_are_reported() {
        assert!(matches!(
            ViewerState::learn(Preset::Paper, LearnParams::new(-1.0), 100, 1),
            Err(ViewerError::Learn(SetError::Epsilon(_)))
        ));
    }
}
