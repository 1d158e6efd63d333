//! A uniform grid over a planar region's bounding box, with buckets of the items (triangles,
//! edges, points) whose bounding boxes meet each cell (crate-private).
//!
//! Built once with the region; queries then look at the cell of the query instead of every
//! item, and a nearest-item search walks rings of cells outwards, skipping cells and stopping
//! once a lower bound on the distance of everything left exceeds the best found.
//!
//! Exactness: an item is bucketed in every cell between the cells of its bounding box's two
//! corners, computed by the same monotone function as a query's cell, so a point of the item
//! (inside its bounding box) always lies in a cell that holds it. Distance bounds are shrunk
//! by a margin far above rounding error, so pruning never skips an item a linear scan would
//! have chosen.

/// How many cells per item the grid aims for: a few items per cell keep both the cells a
/// search walks and the items it measures few.
pub(crate) const CELLS_PER_ITEM: f64 = 0.25;

/// Up to this many items, one cell: a scan of so few beats walking cells.
pub(crate) const SINGLE_CELL_ITEMS: usize = 16;

/// Relative safety margin on distance lower bounds (rounding error is ~1e-16).
pub(crate) const MARGIN_REL: f64 = 1e-9;

/// The grid's geometry: `cols × rows` equal cells over `[lo, hi]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    lo: [f64; 2],
    /// Cells per unit length per axis; 0 on an axis of zero extent (one cell there).
    scale: [f64; 2],
    /// Cell boundaries along x (`cols + 1`, ascending), then along y (`rows + 1`).
    xs: Vec<f64>,
    ys: Vec<f64>,
    cols: usize,
    rows: usize,
    /// Absolute shrink of each component of a distance lower bound.
    margin: f64,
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
        let axis = |lo: f64, extent: f64, n: usize| {
            let side = extent / n as f64;
            let bounds = (0..=n).map(|i| lo + i as f64 * side).collect::<Vec<_>>();
            let scale = if extent > 0.0 { n as f64 / extent } else { 0.0 };
            (scale, bounds)
        };
        let ((sx, xs), (sy, ys)) = (axis(lo[0], w, cols), axis(lo[1], h, rows));
        let size = bbox.iter().fold(w.max(h), |m, v| m.max(v.abs()));
        Self {
            lo,
            scale: [sx, sy],
            xs,
            ys,
            cols,
            rows,
            margin: MARGIN_REL * size,
        }
    }

    /// Whether the grid is one cell (few items): a search would only add overhead to a scan.
    pub(crate) fn is_single_cell(&self) -> bool {
        self.cols * self.rows == 1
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

    /// Distance from `v` to the cells `a..=b` of the axis with boundaries `bounds`, shrunk by
    /// the margin (0 when within them). The boundaries' rounding is far below the margin.
    #[inline]
    fn gap(&self, bounds: &[f64], v: f64, a: usize, b: usize) -> f64 {
        ((bounds[a] - v).max(v - bounds[b + 1]) - self.margin).max(0.0)
    }

    /// A lower bound on the squared distance from `q` to the rectangle of cells
    /// `c[0]..=c[1]` × `r[0]..=r[1]`.
    #[inline]
    fn lower_bound2(&self, q: [f64; 2], c: [usize; 2], r: [usize; 2]) -> f64 {
        let dx = self.gap(&self.xs, q[0], c[0], c[1]);
        let dy = self.gap(&self.ys, q[1], r[0], r[1]);
        (dx * dx + dy * dy) * (1.0 - MARGIN_REL)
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

    /// Offers the items of `buckets` around `q` to `visit`, cell ring by cell ring (nearest
    /// ring first); `visit` returns the new squared distance limit, or `None` to stop.
    ///
    /// A cell is skipped when all of it lies farther than the limit, and the search ends when
    /// all unvisited cells do: items farther than the limit may be missed, but every item
    /// within it (ties included) is offered, some more than once.
    pub(crate) fn search(
        &self,
        q: [f64; 2],
        buckets: &Buckets,
        mut limit2: f64,
        mut visit: impl FnMut(usize) -> Option<f64>,
    ) {
        let (cx, cy) = (self.coord(0, q[0]), self.coord(1, q[1]));
        let (last_col, last_row) = (self.cols - 1, self.rows - 1);
        let max_ring = cx.max(last_col - cx).max(cy).max(last_row - cy);
        // Offers the items of the cells `c0..=c1` × `r0..=r1`; false when `visit` stopped.
        let mut cells = |[c0, c1]: [usize; 2], [r0, r1]: [usize; 2], limit2: &mut f64| {
            for row in r0..r1 + 1 {
                for col in c0..c1 + 1 {
                    let items = buckets.get(row * self.cols + col);
                    if items.is_empty() || self.lower_bound2(q, [col, col], [row, row]) > *limit2 {
                        continue;
                    }
                    for &k in items {
                        match visit(k) {
                            Some(l) => *limit2 = l,
                            None => return false,
                        }
                    }
                }
            }
            true
        };
        if !cells([cx, cx], [cy, cy], &mut limit2) {
            return;
        }
        for ring in 0..=max_ring {
            let (c0, c1) = (cx.saturating_sub(ring), (cx + ring).min(last_col));
            let (r0, r1) = (cy.saturating_sub(ring), (cy + ring).min(last_row));
            if ring > 0 {
                // The ring's rows at its bottom and top, then its columns at the sides, where
                // they lie inside the grid.
                let (bottom, top) = (cy >= ring, cy + ring <= last_row);
                if bottom && !cells([c0, c1], [r0, r0], &mut limit2) {
                    return;
                }
                if top && !cells([c0, c1], [r1, r1], &mut limit2) {
                    return;
                }
                let (s0, s1) = (r0 + usize::from(bottom), r1 - usize::from(top));
                if s0 <= s1 {
                    if cx >= ring && !cells([c0, c0], [s0, s1], &mut limit2) {
                        return;
                    }
                    if cx + ring <= last_col && !cells([c1, c1], [s0, s1], &mut limit2) {
                        return;
                    }
                }
            }
            // Everything unvisited lies in the strips beyond the ring's block.
            let left = c0 > 0 && self.lower_bound2(q, [0, c0 - 1], [0, last_row]) <= limit2;
            let right =
                c1 < last_col && self.lower_bound2(q, [c1 + 1, last_col], [0, last_row]) <= limit2;
            let below = r0 > 0 && self.lower_bound2(q, [c0, c1], [0, r0 - 1]) <= limit2;
            let above =
                r1 < last_row && self.lower_bound2(q, [c0, c1], [r1 + 1, last_row]) <= limit2;
            if !(left || right || below || above) {
                return;
            }
        }
    }
}

/// Cells along one axis for a wished-for count `want`: at least 1, at most `cap`.
fn cells_along(want: f64, cap: f64) -> usize {
    want.ceil().clamp(1.0, cap.max(1.0)) as usize
}
