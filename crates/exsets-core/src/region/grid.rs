//! A uniform grid over a planar region's bounding box, with buckets of the items (its
//! triangles) whose bounding boxes meet each cell (crate-private).
//!
//! Built once with the region; containment then looks at the items of the query's cell instead
//! of every item (the nearest point is the hierarchy's, [`Bvh`](super::bvh::Bvh)).
//!
//! Exactness: an item is bucketed in every cell between the cells of its bounding box's two
//! corners, computed by the same monotone function as a query's cell, so a point of the item
//! (inside its bounding box) always lies in a cell that holds it.

/// How many cells per item the grid aims for: a few items per cell keep both the cells and
/// the items a query looks at few.
pub(crate) const CELLS_PER_ITEM: f64 = 0.25;

/// Up to this many items, one cell: a scan of so few costs no more than finding a cell.
pub(crate) const SINGLE_CELL_ITEMS: usize = 16;

/// The grid's geometry: `cols × rows` equal cells over `[lo, hi]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    lo: [f64; 2],
    /// Cells per unit length per axis; 0 on an axis of zero extent (one cell there).
    scale: [f64; 2],
    cols: usize,
    rows: usize,
}

/// Items per cell, compressed: cell `c` holds `items[start[c]..start[c + 1]]`, ascending.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Buckets {
    start: Vec<usize>,
    items: Vec<usize>,
}

impl Buckets {
    /// Buckets from their offsets (`cells + 1`, ascending, the last `items.len()`) and items.
    pub(crate) fn from_parts(start: Vec<usize>, items: Vec<usize>) -> Self {
        debug_assert_eq!(start.last(), Some(&items.len()));
        Self { start, items }
    }

    /// The items of cell `cell`, ascending.
    pub(crate) fn get(&self, cell: usize) -> &[usize] {
        &self.items[self.start[cell]..self.start[cell + 1]]
    }
}

impl Grid {
    /// A grid over `bbox` (`[min_x, min_y, max_x, max_y]`, finite) with about
    /// [`CELLS_PER_ITEM`] × `items` roughly square cells.
    pub(crate) fn new(bbox: [f64; 4], items: usize) -> Self {
        let lo = [bbox[0], bbox[1]];
        let (w, h) = ((bbox[2] - bbox[0]).max(0.0), (bbox[3] - bbox[1]).max(0.0));
        let target = if items <= SINGLE_CELL_ITEMS {
            1.0
        } else {
            CELLS_PER_ITEM * items as f64
        };
        let (cols, rows) = if w > 0.0 && h > 0.0 {
            let s = (w * h / target).sqrt();
            (cells_along(w / s, target), cells_along(h / s, target))
        } else if w > 0.0 {
            (cells_along(target, target), 1)
        } else if h > 0.0 {
            (1, cells_along(target, target))
        } else {
            (1, 1)
        };
        let scale = |extent: f64, n: usize| if extent > 0.0 { n as f64 / extent } else { 0.0 };
        Self {
            lo,
            scale: [scale(w, cols), scale(h, rows)],
            cols,
            rows,
        }
    }

    /// Number of cells.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// Cell coordinate of `v` along `axis`, clamped into the grid; monotone in `v` (NaN gives 0).
    #[inline]
    fn coord(&self, axis: usize, v: f64) -> usize {
        let n = if axis == 0 { self.cols } else { self.rows };
        // The cast saturates: below the grid and NaN give 0, beyond it usize::MAX.
        let i = ((v - self.lo[axis]) * self.scale[axis]) as usize;
        i.min(n - 1)
    }

    /// The cell of `p` (clamped into the grid).
    pub(crate) fn cell_of(&self, p: [f64; 2]) -> usize {
        self.coord(1, p[1]) * self.cols + self.coord(0, p[0])
    }

    /// Buckets items by their bounding boxes (`[min_x, min_y, max_x, max_y]`).
    pub(crate) fn buckets(&self, bboxes: impl Iterator<Item = [f64; 4]> + Clone) -> Buckets {
        let ranges = bboxes.map(|b| {
            (
                self.coord(0, b[0])..=self.coord(0, b[2]),
                self.coord(1, b[1])..=self.coord(1, b[3]),
            )
        });
        let mut start = vec![0usize; self.cols * self.rows + 1];
        for (cols, rows) in ranges.clone() {
            for r in rows {
                for c in cols.clone() {
                    start[r * self.cols + c + 1] += 1;
                }
            }
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut fill = start.clone();
        let mut items = vec![0usize; start[start.len() - 1]];
        for (k, (cols, rows)) in ranges.enumerate() {
            for r in rows {
                for c in cols.clone() {
                    let cell = r * self.cols + c;
                    items[fill[cell]] = k;
                    fill[cell] += 1;
                }
            }
        }
        Buckets { start, items }
    }
}

/// Cells along one axis for a wished-for count `want`: at least 1, at most `cap`.
fn cells_along(want: f64, cap: f64) -> usize {
    want.ceil().clamp(1.0, cap.max(1.0)) as usize
}
