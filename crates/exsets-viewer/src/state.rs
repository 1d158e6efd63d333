//! [`ViewerState`]: what the viewer shows, computed from the dragged hand position.
//!
//! The state's type and its accessors are here; learning it ([`learn`]), opening a file as
//! one ([`open`]), moving its query ([`navigate`]), one frame's content and its textured arm
//! ([`frame`]) and PNG export ([`export`]) each have their own file.

mod export;
mod frame;
mod learn;
mod navigate;
mod open;

use std::collections::VecDeque;
use std::path::Path;
use std::sync::Arc;

use armsim::Scene;
use exsets_core::{
    ExampleSeq, ImageModel, LearnedSets, Session, SetModel, Transition, baseline::GlobalRbf,
};
use glam::DVec2;
use image::RgbaImage;

use self::frame::BlendScratch;
pub use self::frame::{ArmScore, Frame, FrameTexture, PartTexture};
use crate::bounds::BoundMap;
use crate::config::LearnConfig;
use crate::plane::{ParamPlane, section, support_section};

/// Transitions kept in the viewer's log (older ones are dropped).
pub const LOG_CAPACITY: usize = 256;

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
    /// This state among all the process made ([`Self::id`]).
    id: u64,
}

/// The next [`ViewerState::id`].
static NEXT_STATE_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

impl ViewerState {
    /// A number no other state of this process has: what a view keeps drawn for one model
    /// is not shown for another.
    #[must_use]
    pub fn id(&self) -> u64 {
        self.id
    }

    fn next_id() -> u64 {
        NEXT_STATE_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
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
