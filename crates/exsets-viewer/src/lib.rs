//! The exsets viewer's state, as plain data: the arm scene, the learned model, the session
//! that answers the dragged hand frame after frame, the baseline and the ground truth at the
//! same query, and the log of set transitions. The window (egui/eframe on wgpu) draws this
//! state and feeds it pointer and keyboard input; everything it shows is computed here, so it
//! is tested without a window.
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
//! Depends on `exsets-core` and `armsim`; nothing depends on it.

mod state;

pub use state::{Frame, LOG_CAPACITY, ViewerError, ViewerState};
