//! A uniform grid over a 3-D region's bounding box, with buckets of the items (tetrahedra,
//! boundary faces, lone points) whose bounding boxes meet each cell (crate-private): the
//! planar regions' [`Grid`](super::grid::Grid) in three dimensions.
//!
//! Containment looks only at the items of the query's cell; a nearest-item search walks
//! shells of cells outwards (the cells at Chebyshev distance 0, 1, 2, … from the query's),
//! skipping cells and stopping once a lower bound on the distance of everything left exceeds
//! the best found.
//!
//! Exactness, as in the planar grid: an item is bucketed in every cell between the cells of
//! its bounding box's two corners, computed by the same monotone function as a query's cell,
//! so a point of the item always lies in a cell that holds it; distance bounds are shrunk by a
//! margin far above rounding error, so pruning never skips an item a linear scan would take.

use super::grid::{Buckets, CELLS_PER_ITEM, MARGIN_REL, SINGLE_CELL_ITEMS};

/// The most bucket entries per item, on average, before the grid is made coarser: long thin
/// items (slivers) meet many cells, and memory stays linear in the items.
const MAX_ENTRIES_PER_ITEM: usize = 16;

/// An axis-aligned box, `[min, max]`.
pub(crate) type Aabb = [[f64; 3]; 2];

/// The grid's geometry: `n[0] × n[1] × n[2]` equal cells over a box.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid3 {
    lo: [f64; 3],
    /// Cells per unit length per axis; 0 on an axis of zero extent (one cell there).
    scale: [f64; 3],
    /// Cell boundaries per axis (`n[k] + 1`, ascending).
    bounds: [Vec<f64>; 3],
    n: [usize; 3],
    /// Absolute shrink of each component of a distance lower bound.
    margin: f64,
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
        let bounds = std::array::from_fn(|k| {
            let step = extent[k] / n[k] as f64;
            (0..=n[k]).map(|i| lo[k] + i as f64 * step).collect()
        });
        let scale = std::array::from_fn(|k| {
            if extent[k] > 0.0 {
                n[k] as f64 / extent[k]
            } else {
                0.0
            }
        });
        let size = (0..3).fold(0.0_f64, |m, k| {
            m.max(extent[k]).max(bbox[0][k].abs()).max(bbox[1][k].abs())
        });
        Self {
            lo,
            scale,
            bounds,
            n,
            margin: MARGIN_REL * size,
        }
    }

    /// Number of cells.
    pub(crate) fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Whether the grid is one cell (few items): a search would only add overhead to a scan.
    pub(crate) fn is_single_cell(&self) -> bool {
        self.len() == 1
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

    /// Distance from `v` to the cells `a..=b` of `axis`, shrunk by the margin (0 when within
    /// them). The boundaries' rounding is far below the margin.
    #[inline]
    fn gap(&self, axis: usize, v: f64, a: usize, b: usize) -> f64 {
        let bounds = &self.bounds[axis];
        ((bounds[a] - v).max(v - bounds[b + 1]) - self.margin).max(0.0)
    }

    /// A lower bound on the squared distance from `q` to the block of cells `c[k][0]..=c[k][1]`.
    #[inline]
    fn lower_bound2(&self, q: [f64; 3], c: [[usize; 2]; 3]) -> f64 {
        let d: [f64; 3] = std::array::from_fn(|k| self.gap(k, q[k], c[k][0], c[k][1]));
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * (1.0 - MARGIN_REL)
    }

    /// The cells `[first, last]` per axis that box `b` meets.
    fn cell_range(&self, b: &Aabb) -> [[usize; 2]; 3] {
        std::array::from_fn(|k| {
            let (a, z) = (self.coord(k, b[0][k]), self.coord(k, b[1][k]));
            [a.min(z), z]
        })
    }

    /// Buckets items by their bounding boxes.
    pub(crate) fn buckets(&self, boxes: &[Aabb]) -> Buckets {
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

    /// Offers the items of `buckets` around `q` to `visit`, shell by shell of cells (nearest
    /// first); `visit` returns the new squared distance limit, or `None` to stop.
    ///
    /// A cell is skipped when all of it lies farther than the limit, and the search ends when
    /// all unvisited cells do: items farther than the limit may be missed, but every item
    /// within it (ties included) is offered, some more than once.
    pub(crate) fn search(
        &self,
        q: [f64; 3],
        buckets: &Buckets,
        mut limit2: f64,
        mut visit: impl FnMut(usize) -> Option<f64>,
    ) {
        let centre: [usize; 3] = std::array::from_fn(|k| self.coord(k, q[k]));
        let last: [usize; 3] = std::array::from_fn(|k| self.n[k] - 1);
        let max_ring = (0..3)
            .map(|k| centre[k].max(last[k] - centre[k]))
            .max()
            .unwrap_or(0);
        for ring in 0..=max_ring {
            let block: [[usize; 2]; 3] = std::array::from_fn(|k| {
                [
                    centre[k].saturating_sub(ring),
                    (centre[k] + ring).min(last[k]),
                ]
            });
            // The shell: the block's cells at Chebyshev distance `ring` from the centre.
            for z in block[2][0]..=block[2][1] {
                for y in block[1][0]..=block[1][1] {
                    let on_face = z.abs_diff(centre[2]) == ring || y.abs_diff(centre[1]) == ring;
                    let xs: [Option<usize>; 2] = if on_face {
                        [None, None]
                    } else {
                        [
                            (centre[0] >= ring).then(|| centre[0] - ring),
                            (ring > 0 && centre[0] + ring <= last[0]).then(|| centre[0] + ring),
                        ]
                    };
                    let mut offer = |x: usize, limit2: &mut f64| {
                        let c = [x, y, z];
                        let items = buckets.get(self.index(c));
                        if items.is_empty()
                            || self.lower_bound2(q, [[x, x], [y, y], [z, z]]) > *limit2
                        {
                            return true;
                        }
                        for &k in items {
                            match visit(k) {
                                Some(l) => *limit2 = l,
                                None => return false,
                            }
                        }
                        true
                    };
                    if on_face {
                        for x in block[0][0]..=block[0][1] {
                            if !offer(x, &mut limit2) {
                                return;
                            }
                        }
                    } else {
                        for x in xs.into_iter().flatten() {
                            if !offer(x, &mut limit2) {
                                return;
                            }
                        }
                    }
                }
            }
            // Everything unvisited lies in the slabs beyond the block's six faces: along x
            // over the whole grid, along y over the block's columns, along z over its columns
            // and rows (together, the grid less the block).
            let beyond = (0..3).any(|k| {
                let mut slab: [[usize; 2]; 3] =
                    std::array::from_fn(|j| if j < k { block[j] } else { [0, last[j]] });
                let low = block[k][0] > 0 && {
                    slab[k] = [0, block[k][0] - 1];
                    self.lower_bound2(q, slab) <= limit2
                };
                let high = block[k][1] < last[k] && {
                    slab[k] = [block[k][1] + 1, last[k]];
                    self.lower_bound2(q, slab) <= limit2
                };
                low || high
            });
            if !beyond {
                return;
            }
        }
    }
}
