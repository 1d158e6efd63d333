//! The exsets viewer's state, as plain data: the arm scene (or a figure's parameter plane),
//! the learned model, the session that answers the dragged hand frame after frame, the
//! baseline and the ground truth at the same query, the textured figure, and the log of set
//! transitions. The window (egui/eframe on
//! wgpu) draws this state and feeds it pointer and keyboard input; everything it shows is
//! computed here, so it is tested without a window.
//!
//! ```
//! use armsim::Preset;
//! use exsets_core::LearnParams;
//! use exsets_viewer::ViewerState;
//! use glam::DVec2;
//!
//! let mut viewer = ViewerState::learn(Preset::Paper, LearnParams::new(1.0), 600, 1)?;
//! viewer.drag_to(DVec2::new(150.0, 120.0))?;
//! let frame = viewer.frame().expect("a frame after the first drag");
//! assert!(frame.synthesis.set.is_some());
//! # Ok::<(), exsets_viewer::ViewerError>(())
//! ```
//!
//! * [`ViewerState`] — scene, examples, model, session, global network, image model, frame,
//!   transition log; PNG export of the synthesized frame.
//! * [`LearnConfig`] and [`LearnJob`] — what a model is learned from, and learning it on a
//!   background thread with its [`Stage`] readable from the UI thread.
//! * [`Playback`] — the hand moved along a [`PathKind`] path, a few points per frame.
//! * [`ParamPlane`] — the parameter space of a figure of its own (any file that is not
//!   armsim's arm in armsim's pixels): the examples' bounds, shown as a plane of the first two
//!   parameters, a slice through the others ([`ViewerState::set_slice`]) and each set's region
//!   cut by it ([`SetSection`]).
//! * [`ViewerApp`] — the window (eframe on wgpu): the arm view (obstacles, examples, the sets'
//!   valid regions, the synthesized arm as a textured mesh warped on the GPU, the true arm and
//!   the single global RBF network outlined), or for a figure of its own the parameter plane
//!   beside the figure pane, and a side panel (learning settings, view toggles, the slice,
//!   playback, export, readouts, transition log). The `exsets-viewer` binary opens it.
//!
//! Depends on `exsets-core`, `armsim`, `egui` and `eframe`; nothing depends on it.
// Every dependency in Cargo.toml is used (a test build also sees the dev-dependencies,
// which each test target uses only in part, so the check is off there).
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

// The binary's argument parser: a dependency of the package that the library does not use.
use clap as _;

mod app;
mod bounds;
mod config;
mod error;
mod fill;
mod job;
mod panel;
mod plane;
mod playback;
mod state;
mod theme;
mod view;

pub use app::{LOG_SHOWN, ViewOptions, ViewerApp, texture_image};
pub use bounds::{BOUND_MAP_SIDE, BoundMap};
pub use config::LearnConfig;
pub use error::ViewerError;
pub use job::{LearnJob, Progress, Source, Stage};
pub use plane::ParamPlane;
pub use playback::{PathKind, Playback};
pub use state::{
    ArmScore, Frame, FrameTexture, LOG_CAPACITY, PartTexture, SetSection, ViewerState,
};
pub use view::{FIGURE_LABEL, PLANE_LABEL, figure_meshes};
