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

use crate::bounds::BoundMap;
use crate::config::LearnConfig;
use crate::error::ViewerError;
use crate::job::{Progress, Stage};
use crate::plane::{ParamPlane, section, support_section};

/// Transitions kept in the viewer's log (older ones are dropped).
pub const LOG_CAPACITY: usize = 256;

/// How far, in pixels, an opened file's examples may lie from armsim's arm (the contour from
/// the nearest valid arm, the hand from the parameter) for the file to be shown as that arm:
/// the reach metric's tolerance.
const ARM_TOLERANCE_PX: f64 = 1.5;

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

/// How armsim judges the arms of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmScore {
    /// Validity error of the sets' contour, in upper-arm lengths.
    pub error: f64,
    /// Whether the sets' contour is a physically valid arm.
    pub valid: bool,
    /// Validity error of the global network's contour, in upper-arm lengths.
    pub global_error: f64,
}

/// Everything shown for one query.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Counts the frames of this state, from 1: a new value means new content.
    pub serial: u64,
    /// The dragged point: the hand position for armsim's arm (pixels), the first two
    /// parameters for a figure of its own.
    pub hand: DVec2,
    /// The whole parameter asked: the dragged point, then the slice's coordinates.
    pub query: Vec<f64>,
    /// The example sets' answer (set, parameter used, clamping, contour).
    pub synthesis: Synthesis,
    /// The single global network's contour at the same query.
    pub global_shape: Vec<DVec2>,
    /// armsim's verdict on both arms; `None` for a figure of its own, which has no judge.
    pub score: Option<ArmScore>,
    /// The true arm's contour, when the figure is armsim's arm and the hand is reachable.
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

/// A set's region and margin cut by the slice of a parameter above 2-D, as triangles in plane
/// coordinates: a 3-D region of tetrahedra cut exactly, any other sampled on a grid.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SetSection {
    /// The section of the set's region.
    pub region: Vec<[DVec2; 3]>,
    /// The section of its margin (empty without one).
    pub margin: Vec<[DVec2; 3]>,
}

/// The viewer's state: scene, examples, model, session, baseline, current frame and log.
#[derive(Debug)]
pub struct ViewerState {
    config: LearnConfig,
    name: String,
    /// The file the examples (and model) came from; `None` for a built-in walk.
    file: Option<std::path::PathBuf>,
    /// armsim's scene when the figure is its arm; `None` for a figure of its own.
    scene: Option<Scene>,
    plane: ParamPlane,
    /// The parameters after the first two, fixed while dragging.
    slice: Vec<f64>,
    /// Per set, its section by the slice (only above 2-D).
    sections: Vec<SetSection>,
    /// The figure's pixels the figure pane shows: the images, or the contours' bounds.
    figure_frame: (DVec2, DVec2),
    examples: ExampleSeq,
    learned: LearnedSets,
    session: Session<Arc<SetModel>>,
    global: GlobalRbf,
    images: Option<Images>,
    frame: Option<Frame>,
    serial: u64,
    log: VecDeque<Transition>,
    scratch: BlendScratch,
    /// The bound over the view, computed when first asked for (at this slice).
    bound_map: std::sync::OnceLock<BoundMap>,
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

    /// Opens an examples file (learned with `config`'s parameters) or a model file (its sets
    /// as saved), in the command line's formats (`exsets gen`, `exsets import` / `exsets fit`).
    /// The file's images, if any, make the textured figure when `config.images` is on.
    ///
    /// A file of armsim's arm (2-D hand positions, armsim's contour layout, and examples that
    /// are the arm at their hand positions, within 1.5 px) is shown over `config`'s scene, with
    /// the true arm and validity. Any other figure — other units, other contours, parameters
    /// of any dimension ≥ 2 — is shown on its [`ParamPlane`], beside the synthesized figure;
    /// above 2-D the plane is a slice through the other coordinates.
    ///
    /// # Errors
    /// [`ViewerError::File`] for a file that cannot be read or is not a valid examples or
    /// model file (the message names the field at fault), or whose parameters are 1-D; then
    /// as [`Self::build`].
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
        if seq.param_dim() < 2 {
            return Err(ViewerError::File {
                path: path.to_owned(),
                reason: format!(
                    "parameters are {}-dimensional; the viewer shows a plane of two \
                     parameters (and slices of more)",
                    seq.param_dim()
                ),
            });
        }
        let scene = arm_scene(config.preset, &seq);
        let file_name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let name = match &scene {
            Some(_) => format!("{file_name} ({})", config.preset.name()),
            None => file_name,
        };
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
        let mut state = Self::assemble(&config, name, scene, seq, learned, images, progress)?;
        state.file = Some(path.to_owned());
        Ok(state)
    }

    /// The model over `examples`: `learned` as given or learned now, the networks, and the
    /// image model from `pictures` (rendered ones need the scene).
    fn assemble(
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
        })
    }

    /// Moves the dragged point to `hand` (the slice's coordinates kept) and recomputes the
    /// frame (the session decides the set).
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
        // The last frame's buffers are reused.
        let (mut synthesis, mut texture, mut q) = self
            .frame
            .take()
            .map(|f| (f.synthesis, f.texture, f.query))
            .unwrap_or_default();
        q.clear();
        q.extend([hand.x, hand.y].iter().chain(&self.slice));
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
        let global = self.global.synthesize(&q)?;
        let score = match &self.scene {
            Some(scene) => {
                let sets = scene.validity(&synthesis.shape)?;
                Some(ArmScore {
                    error: sets.rms_upper_arm,
                    valid: sets.is_valid,
                    global_error: scene.validity(&global.shape)?.rms_upper_arm,
                })
            }
            None => None,
        };
        self.serial += 1;
        self.frame = Some(Frame {
            serial: self.serial,
            hand,
            query: q,
            synthesis,
            global_shape: global.shape,
            score,
            truth: self
                .scene
                .as_ref()
                .and_then(|s| s.truth(hand).ok())
                .map(|t| t.contour),
            texture,
        });
        Ok(())
    }

    /// Moves to the whole parameter `param`: the dragged point to its first two coordinates,
    /// the slice to the others.
    ///
    /// # Errors
    /// [`ViewerError::QueryDimension`] for a parameter of another dimension than the
    /// examples', [`ViewerError::NonFiniteQuery`] for a non-finite coordinate; the state is
    /// then unchanged.
    pub fn go_to(&mut self, param: &[f64]) -> Result<(), ViewerError> {
        let dim = self.plane.dim();
        if param.len() != dim {
            return Err(ViewerError::QueryDimension {
                expected: dim,
                got: param.len(),
            });
        }
        if let Some(index) = param.iter().position(|v| !v.is_finite()) {
            return Err(ViewerError::NonFiniteQuery {
                index,
                value: param[index],
            });
        }
        if self.slice[..] == param[2..] {
            return self.drag_to(DVec2::new(param[0], param[1]));
        }
        let slice = std::mem::replace(&mut self.slice, param[2..].to_vec());
        let sections = std::mem::replace(
            &mut self.sections,
            sections_of(&self.learned, &self.plane, &param[2..]),
        );
        let moved = self.drag_to(DVec2::new(param[0], param[1]));
        if moved.is_err() {
            self.slice = slice;
            self.sections = sections;
        } else {
            self.bound_map = std::sync::OnceLock::new();
        }
        moved
    }

    /// Sets coordinate `index` (≥ 2) of the slice to `value` and recomputes the frame at the
    /// same dragged point.
    ///
    /// # Errors
    /// [`ViewerError::NotSliceCoordinate`] for an index that is not a slice coordinate,
    /// [`ViewerError::NonFiniteQuery`] for a non-finite value; the state is then unchanged.
    pub fn set_slice(&mut self, index: usize, value: f64) -> Result<(), ViewerError> {
        let mut param: Vec<f64> = match &self.frame {
            Some(f) => f.query.clone(),
            None => self
                .examples
                .examples()
                .first()
                .map(|e| e.param.clone())
                .unwrap_or_default(),
        };
        if index < 2 || index >= param.len() {
            return Err(ViewerError::NotSliceCoordinate {
                index,
                dim: self.plane.dim(),
            });
        }
        param[index] = value;
        self.go_to(&param)
    }

    /// Moves the dragged point by `delta` steps from where it is (keyboard control): pixels
    /// for armsim's arm, hundredths of the plane's shown range otherwise (down the screen is
    /// +y for the arm, −y on the plane, whose y axis points up). From the first example's
    /// position when nothing was dragged yet.
    ///
    /// # Errors
    /// As [`ViewerState::drag_to`].
    pub fn nudge(&mut self, delta: DVec2) -> Result<(), ViewerError> {
        let from = self
            .frame
            .as_ref()
            .map_or_else(|| self.hands().next().unwrap_or_default(), |f| f.hand);
        let step = match (&self.scene, self.plane.shown(0), self.plane.shown(1)) {
            (None, Some([x0, x1]), Some([y0, y1])) => DVec2::new(x1 - x0, y0 - y1) / 100.0,
            _ => DVec2::ONE,
        };
        self.drag_to(from + delta * step)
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

    /// armsim's scene, when the figure is its arm; `None` for a figure of its own.
    #[must_use]
    pub fn scene(&self) -> Option<&Scene> {
        self.scene.as_ref()
    }

    /// What the model was made from: the scene's name, or the file's.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The parameter space: the examples' bounds per coordinate.
    #[must_use]
    pub fn plane(&self) -> &ParamPlane {
        &self.plane
    }

    /// The parameter's coordinates after the first two, where the plane cuts them (empty for
    /// a 2-D parameter).
    #[must_use]
    pub fn slice(&self) -> &[f64] {
        &self.slice
    }

    /// The figure's pixels the figure pane shows, as its top-left and bottom-right corners:
    /// the examples' images, or without them the bounds of every example's contour with a
    /// margin of 5 % each side.
    #[must_use]
    pub fn figure_frame(&self) -> (DVec2, DVec2) {
        self.figure_frame
    }

    /// Set `set`'s region and margin cut by the slice, for a parameter above 2-D.
    #[must_use]
    pub fn section(&self, set: usize) -> Option<&SetSection> {
        self.sections.get(set)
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

    /// What the model was learned from: for an opened file, its own learning parameters and
    /// example count.
    #[must_use]
    pub fn config(&self) -> &LearnConfig {
        &self.config
    }

    /// The file the examples (and model) came from; `None` for a built-in walk.
    #[must_use]
    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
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

    /// The error bound over the view ([`BoundMap`]), computed on first use and again after
    /// the slice changes.
    #[must_use]
    pub fn bound_map(&self) -> &BoundMap {
        self.bound_map.get_or_init(|| BoundMap::of(self))
    }

    /// The model answering queries.
    #[must_use]
    pub fn model(&self) -> &SetModel {
        self.session.model()
    }
}

/// armsim's scene of `preset` when `seq` is its arm: 2-D hand positions, the arm's contour
/// layout, and the first, middle and last examples within [`ARM_TOLERANCE_PX`] of the nearest
/// valid arm, whose hand is within as much of the example's parameter.
fn arm_scene(preset: Preset, seq: &ExampleSeq) -> Option<Scene> {
    if seq.param_dim() != 2 {
        return None;
    }
    let scene = preset.scene().with_contour_points(seq.shape_len()).ok()?;
    if seq.parts() != scene.layout().parts() {
        return None;
    }
    let examples = seq.examples();
    let is_arm = [0, examples.len() / 2, examples.len().saturating_sub(1)]
        .iter()
        .all(|&i| {
            let Some(e) = examples.get(i) else {
                return false;
            };
            scene.validity(&e.shape).is_ok_and(|v| {
                let hand = scene.arm().forward(&v.fitted).hand;
                v.rms_px <= ARM_TOLERANCE_PX
                    && hand_of(&e.param).is_some_and(|p| p.distance(hand) <= ARM_TOLERANCE_PX)
            })
        });
    is_arm.then_some(scene)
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

/// Each set's region and margin cut by `slice` (none for a 2-D parameter, drawn whole).
fn sections_of(learned: &LearnedSets, plane: &ParamPlane, slice: &[f64]) -> Vec<SetSection> {
    if slice.is_empty() {
        return Vec::new();
    }
    learned
        .sets()
        .iter()
        .map(|set| SetSection {
            region: section(set.region(), plane, slice),
            margin: set
                .margin()
                .map(|m| support_section(m, plane, slice))
                .unwrap_or_default(),
        })
        .collect()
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
    use exsets_core::{SetError, TransitionReason};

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
            let score = f.score.unwrap();
            invalid += usize::from(!score.valid);
            global_invalid += usize::from(score.global_error > 0.02);
            let truth = v.scene().unwrap().truth(hand).unwrap();
            elbows.insert(format!("{:?}", truth.elbow));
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
        assert_eq!(log[0].reason, TransitionReason::Initial);
        // Only a jump (after the patience or the lag bound) may leave the adjacency graph.
        for t in log[1..]
            .iter()
            .filter(|t| t.reason != TransitionReason::Jump)
        {
            assert!(v.model().adjacent(t.from.unwrap()).contains(&t.to), "{t:?}");
        }
        let jumps = log
            .iter()
            .filter(|t| t.reason == TransitionReason::Jump)
            .count();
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
                    "one.json",
                    r#"{"format": "exsets-examples", "version": 1, "examples": [
                        {"param": [0], "shape": [[0, 0], [1, 0], [1, 1]]},
                        {"param": [1], "shape": [[0, 0], [2, 0], [1, 1]]}]}"#,
                ),
                "1-dimensional",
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
    fn an_arm_file_in_other_units_is_a_figure_of_its_own() {
        // armsim's arm, its hand positions in centimetres (0.5 cm per pixel, y up): the arm's
        // contours, but parameters that are not its hand in pixels.
        let config = LearnConfig {
            samples: 300,
            images: false,
            ..LearnConfig::default()
        };
        let built = ViewerState::build(&config, &Progress::default()).unwrap();
        let cm: Vec<exsets_core::Example> = built
            .examples()
            .examples()
            .iter()
            .map(|e| {
                let param = vec![e.param[0] * 0.5, (256.0 - e.param[1]) * 0.5];
                exsets_core::Example::new(param, e.shape.clone())
            })
            .collect();
        let cm = ExampleSeq::new(cm)
            .and_then(|s| s.with_parts(built.examples().parts().to_vec()))
            .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let save = |name: &str, seq: &ExampleSeq| {
            let path = dir.path().join(name);
            let records = exsets_format::records_of(seq, None);
            exsets_format::save_examples(&path, &records, seq.parts()).unwrap();
            ViewerState::open(&path, &config, &Progress::default()).unwrap()
        };
        let px = save("px.json", built.examples());
        assert!(px.scene().is_some());
        assert_eq!(px.name(), "px.json (paper)");
        let cm = save("cm.json", &cm);
        assert!(cm.scene().is_none());
        assert_eq!(cm.learned().sets().len(), px.learned().sets().len());
    }

    #[test]
    fn learning_errors_are_reported() {
        assert!(matches!(
            ViewerState::learn(Preset::Paper, LearnParams::new(-1.0), 100, 1),
            Err(ViewerError::Learn(SetError::Epsilon(_)))
        ));
    }
}
