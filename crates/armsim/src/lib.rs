//! The paper's synthetic arm world (Darrell 1998, Fig. 1): a planar two-link arm whose inverse
//! kinematics switches between elbow-up and elbow-down to avoid obstacles, so its appearance is a
//! discontinuous function of the hand position. It provides the arm ([`Arm`], forward and inverse
//! kinematics for both [`Elbow`] solutions), obstacles and scenes with built-in [`Preset`]s, the
//! arm's contour as a fixed number of corresponding points ([`ContourLayout`]), textured
//! anti-aliased images ([`Scene::render`]), seeded example trajectories ([`Scene::random_walk`],
//! [`Scene::lissajous`], [`Scene::grid`]), a variant with a 3-D parameter ([`Rail`]: the shoulder
//! on a rail), and ground truth for evaluation: the true pose and contour at any hand position
//! ([`Scene::truth`]) and a validity metric for any contour ([`Scene::validity`]). Coordinates are
//! image pixels, y down; an example's parameter is the hand position in those pixels (for
//! [`Rail`], the hand's and the shoulder's x).
//!
//! Dependencies point one way: armsim depends on nothing of exsets but `exsets-core`'s plain
//! data types ([`exsets_core::Example`], [`exsets_core::ExampleSeq`], [`exsets_core::DataError`]),
//! its generator ([`exsets_core::rng::SplitMix64`]) and its premultiplied image with the one
//! compositing routine ([`exsets_core::warp::PremulImage`]); core knows nothing of the arm.
//!
//! ```
//! use armsim::{Elbow, Preset};
//! use glam::DVec2;
//!
//! let scene = Preset::Paper.scene();
//! // Near the disc the elbow-up arm would hit it, so the scene reaches elbow-down.
//! let truth = scene.truth(DVec2::new(170.0, 120.0))?;
//! assert_eq!(truth.elbow, Elbow::Down);
//! assert_eq!(truth.contour.len(), 64);
//! let validity = scene.validity(&truth.contour)?;
//! assert!(validity.is_valid && validity.rms_upper_arm < 1e-6);
//! // The elbow-up pose reaches the same hand, but goes through the obstacle.
//! let up = scene.arm().inverse(DVec2::new(170.0, 120.0), Elbow::Up)?;
//! assert!(scene.validity(&scene.contour(&up))?.penetrates);
//! # Ok::<(), armsim::ArmError>(())
//! ```
// Every dependency in Cargo.toml is used (a test build also sees the dev-dependencies,
// which each test target uses only in part, so the check is off there).
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod arm;
mod contour;
mod error;
mod obstacle;
mod quality;
mod rail;
mod render;
mod scene;
mod texture;
mod trajectory;
mod validity;

pub use arm::{Arm, ArmPose, ArmSpec, Elbow, Joints};
pub use contour::{
    CONTOUR_OUTSET_PX, ContourCounts, ContourLayout, DEFAULT_CONTOUR_POINTS, MIN_CONTOUR_POINTS,
};
pub use error::ArmError;
pub use obstacle::Obstacle;
pub use quality::{SSIM_WINDOW, WINDOW_MARGIN_PX, Window, composite, psnr, ssim};
pub use rail::{Rail, RailWalkSpec};
pub use render::MAX_CANVAS_SIDE;
pub use scene::{Configuration, Preset, Scene, SceneSpec, Truth};
pub use texture::{SLEEVE_HEIGHT, SLEEVE_WIDTH, sleeve_texture};
pub use trajectory::{GridSpec, ImageMode, LissajousSpec, Trajectory, WalkSpec};
pub use validity::{PENETRATION_TOLERANCE_PX, VALIDITY_THRESHOLD_UPPER_ARM, Validity};
