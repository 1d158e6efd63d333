//! A figure's contour from its silhouette: the outer boundary of a mask, traced to sub-pixel
//! accuracy, and the boundaries of many frames resampled to the same number of points in
//! correspondence, as an [`crate::ExampleSeq`] needs them.
//!
//! * [`Mask`]: coverage in `[0, 1]` per pixel (a binary mask, an alpha matte).
//! * [`trace`]: the boundary where the coverage crosses ½ (marching squares with linear
//!   interpolation, from the `contour` crate), checked to be one component without holes.
//! * [`correspond`]: the traced outlines of a sequence of frames resampled to `n` points each,
//!   point `k` of every frame at the same relative arc length between the same anchors (named
//!   keypoints, or one start point), so that point `k` is the same physical point as far as arc
//!   length can say.
//!
//! Coordinates are the image's pixel coordinates: pixel `(i, j)` covers `[i, i + 1] × [j, j + 1]`,
//! `y` down. Outlines run clockwise as drawn on the screen (a positive shoelace area with `y`
//! down).
//!
//! ```
//! use exsets_core::outline::{Mask, TraceOptions, correspond, trace};
//! use glam::DVec2;
//!
//! // A 4 × 2 px rectangle in an 8 × 6 mask, then a 5 × 2 px one: two frames.
//! let frame = |w: u32| {
//!     let coverage = (0..48)
//!         .map(|i| f64::from(u8::from((2..2 + w).contains(&(i % 8)) && (2..4).contains(&(i / 8)))))
//!         .collect();
//!     trace(&Mask::new(8, 6, coverage)?, TraceOptions::default())
//! };
//! let outlines = [frame(4)?, frame(5)?];
//! // 4 × 2 px, less the corners marching squares cuts (an eighth of a pixel each).
//! assert!((outlines[0].area() - 7.5).abs() < 1e-9);
//! // Eight points each, starting nearest the top-left corner.
//! let start = vec![DVec2::new(2.0, 2.0)];
//! let shapes = correspond(&outlines, &[start.clone(), start], 8)?;
//! assert_eq!(shapes[1].len(), 8);
//! assert!(shapes[1][0].distance(DVec2::new(2.0, 2.0)) < 0.6);
//! # Ok::<(), exsets_core::outline::OutlineError>(())
//! ```

mod correspond;
mod curve;
mod error;
mod mask;
mod trace;

pub use correspond::correspond;
pub use curve::Outline;
pub use error::OutlineError;
pub use mask::Mask;
pub use trace::{LEVEL, TraceOptions, trace};
