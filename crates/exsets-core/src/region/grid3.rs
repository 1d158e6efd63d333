//! A uniform grid over a 3-D region's bounding box, with buckets of the items (its
//! tetrahedra) whose bounding boxes meet each cell (crate-private): the planar regions'
//! [`Grid`](super::grid::Grid) in three dimensions, for containment only. Containment looks
//! only at the items of the query's cell; the nearest point is the hierarchy's
//! ([`Bvh`](super::bvh::Bvh)).
//!
//! Exactness, as in the planar grid: an item is bucketed in every cell between the cells of
//! its bounding box's two corners, computed by the same monotone function as a query's cell,
//! so a point of the item always lies in a cell that holds it.

use super::grid::{Buckets, CELLS_PER_ITEM, SINGLE_CELL_ITEMS};

/// The most bucket entries per item, on average, before the grid is made coarser: long thin
/// items (slivers) meet many cells, and memory stays linear in the items.
const MAX_ENTRIES_PER_ITEM: usize = 16;

/// An axis-aligned box, `[min, max]`: the hierarchy's box in 3-D.
pub(crate) type Aabb = super::bvh::Aabb<3>;

/// The grid's geometry: `n[0] × n[1] × n[2]` equal cells over a box.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid3 {
    lo: [f64; 3],
    /// Cells per unit length per axis; 0 on an axis of zero extent (one cell there).
    scale: [f64; 3],
    n: [usize; 3],
}

impl Grid3 {
    /// A grid over `bbox` (finite) for `boxes`, the items' bounding boxes, with about
    /// [`CELLS_PER_ITEM`] cells per item, roughly cubic, and buckets of the items; coarser
    /// where the items would meet more than [`MAX_ENTRIES_PER_ITEM`] cells each on average.
    pub(crate) fn with_buckets(bbox: Aabb, boxes: &[Aabb]) -> (Self, Buckets) {
        let items = boxes.len();
        let mut target = if items <= SINGLE_CELL_ITEMS {
            1.0
        } else {
            CELLS_PER_ITEM * items as f64
        };
        loop {
            let grid = Self::new(bbox, target);
            let entries: usize = boxes
                .iter()
                .map(|b| {
                    grid.cell_range(b)
                        .iter()
                        .map(|[a, z]| z - a + 1)
                        .product::<usize>()
                })
                .sum();
            if entries <= MAX_ENTRIES_PER_ITEM * items + grid.len() || grid.len() == 1 {
                let buckets = grid.buckets(boxes);
                return (grid, buckets);
            }
            target = (target / 8.0).max(1.0);
        }
    }

    fn new(bbox: Aabb, target: f64) -> Self {
        let lo = bbox[0];
        let extent: [f64; 3] = std::array::from_fn(|k| (bbox[1][k] - bbox[0][k]).max(0.0));
        // Cubic cells over the axes of positive extent.
        let spread: Vec<f64> = extent.iter().copied().filter(|&e| e > 0.0).collect();
        let side = if spread.is_empty() {
            0.0
        } else {
            let volume: f64 = spread.iter().product();
            (volume / target).powf(1.0 / spread.len() as f64)
        };
        let n: [usize; 3] = std::array::from_fn(|k| {
            if extent[k] > 0.0 && side > 0.0 {
                (extent[k] / side).ceil().clamp(1.0, target.max(1.0)) as usize
            } else {
                1
            }
        });
        let scale = std::array::from_fn(|k| {
            if extent[k] > 0.0 {
                n[k] as f64 / extent[k]
            } else {
                0.0
            }
        });
        Self { lo, scale, n }
    }

    /// Number of cells.
    pub(crate) fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Cell coordinate of `v` along `axis`, clamped into the grid; monotone in `v` (NaN gives
    /// 0).
    #[inline]
    fn coord(&self, axis: usize, v: f64) -> usize {
        // The cast saturates: below the grid and NaN give 0, beyond it usize::MAX.
        let i = ((v - self.lo[axis]) * self.scale[axis]) as usize;
        i.min(self.n[axis] - 1)
    }

    #[inline]
    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }

    /// The cell of `p` (clamped into the grid).
    #[inline]
    pub(crate) fn cell_of(&self, p: [f64; 3]) -> usize {
        self.index(std::array::from_fn(|k| self.coord(k, p[k])))
    }

    /// The cells `[first, last]` per axis that box `b` meets.
    fn cell_range(&self, b: &Aabb) -> [[usize; 2]; 3] {
        std::array::from_fn(|k| {
            let (a, z) = (self.coord(k, b[0][k]), self.coord(k, b[1][k]));
            [a.min(z), z]
        })
    }

    /// Buckets items by their bounding boxes.
    fn buckets(&self, boxes: &[Aabb]) -> Buckets {
        let ranges = || boxes.iter().map(|b| self.cell_range(b));
        let cells = |r: [[usize; 2]; 3]| {
            (r[2][0]..=r[2][1]).flat_map(move |z| {
                (r[1][0]..=r[1][1]).flat_map(move |y| (r[0][0]..=r[0][1]).map(move |x| [x, y, z]))
            })
        };
        let mut start = vec![0usize; self.len() + 1];
        for r in ranges() {
            for c in cells(r) {
                start[self.index(c) + 1] += 1;
            }
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut fill = start.clone();
        let mut items = vec![0usize; start[start.len() - 1]];
        for (k, r) in ranges().enumerate() {
            for c in cells(r) {
                let cell = self.index(c);
                items[fill[cell]] = k;
                fill[cell] += 1;
            }
        }
        Buckets::from_parts(start, items)
    }
}
