//! [`OutlineError`]: why a mask or a set of outlines was refused.

use thiserror::Error;

#[cfg(doc)]
use super::TraceOptions;

/// Why a mask or a set of outlines was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OutlineError {
    /// The coverage has another length than `width × height`, or a side is 0.
    #[error("a {width} × {height} mask needs {expected} coverage values, got {found}")]
    MaskSize {
        /// The mask's width.
        width: u32,
        /// The mask's height.
        height: u32,
        /// `width × height`.
        expected: u64,
        /// The values given.
        found: usize,
    },
    /// A coverage value is not a finite number in `[0, 1]`.
    #[error("the coverage of pixel {index} is {value}, not in [0, 1]")]
    Coverage {
        /// Row-major pixel index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// No pixel reaches the level: nothing to trace.
    #[error("the mask is empty (no pixel reaches the level traced)")]
    Empty,
    /// Every region of the mask is smaller than the minimum area: all were ignored.
    #[error(
        "every region of the mask is below the minimum area (the largest is {largest:.1} px², \
         the minimum {min_area} px²)"
    )]
    BelowMinArea {
        /// The largest region's area, px².
        largest: f64,
        /// The minimum area ([`TraceOptions::min_area`]).
        min_area: f64,
    },
    /// The mask has several separate regions.
    #[error("the mask has {count} separate regions; a figure's silhouette is one")]
    Components {
        /// The regions counted (each of at least the minimum area).
        count: usize,
    },
    /// The silhouette has holes: its boundary is more than one curve.
    #[error("the silhouette has {count} hole(s); only its outer boundary can be a contour")]
    Holes {
        /// The holes counted (each of at least the minimum area).
        count: usize,
    },
    /// The minimum area is not a finite number ≥ 0.
    #[error("the minimum area must be a finite number ≥ 0, got {0}")]
    MinArea(f64),
    /// The level is not a number strictly between 0 and 1.
    #[error("the level must be a number strictly between 0 and 1, got {0}")]
    Level(f64),
    /// Fewer points were asked for than there are anchors, or fewer than 3.
    #[error("{points} points cannot hold {anchors} anchor(s): ask for at least {}", (*anchors).max(3))]
    TooFewPoints {
        /// The points asked for.
        points: usize,
        /// The anchors per frame.
        anchors: usize,
    },
    /// Outlines and anchor lists of different counts, or no outline.
    #[error("{outlines} outline(s) but anchors for {anchors} frame(s)")]
    FrameCount {
        /// Outlines given.
        outlines: usize,
        /// Anchor lists given.
        anchors: usize,
    },
    /// A frame has another number of anchors than the first frame, or none.
    #[error("frame {frame} has {found} anchor(s), the first frame {expected}")]
    AnchorCount {
        /// The frame.
        frame: usize,
        /// Its anchors.
        found: usize,
        /// The first frame's (at least 1).
        expected: usize,
    },
    /// An anchor is not finite.
    #[error("anchor {anchor} of frame {frame} is not a finite point")]
    AnchorNotFinite {
        /// The frame.
        frame: usize,
        /// The anchor.
        anchor: usize,
    },
    /// Two anchors of a frame fall on the same point of its outline.
    #[error("anchors {first} and {second} of frame {frame} fall on the same point of its outline")]
    AnchorsCoincide {
        /// The frame.
        frame: usize,
        /// The anchors (in the order given).
        first: usize,
        /// The anchors (in the order given).
        second: usize,
    },
    /// The anchors of a frame come in another order along its outline than in the first frame:
    /// the correspondence would be folded.
    #[error(
        "the anchors of frame {frame} come in another order along its outline than in frame 0 \
         ({order:?} there, {first:?} in frame 0)"
    )]
    AnchorOrder {
        /// The frame.
        frame: usize,
        /// Its anchors in outline order, from anchor 0.
        order: Vec<usize>,
        /// Frame 0's.
        first: Vec<usize>,
    },
}
