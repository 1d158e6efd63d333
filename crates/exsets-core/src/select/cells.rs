//! Which sets can answer a planar query, per cell of a grid over the sets' boxes
//! (crate-private): a query in a cell is chosen among that cell's sets only, with the answer
//! of a search over every set.
//!
//! A set belongs to a cell when its region or margin may contain a point of the cell, or its
//! region may be the nearest to one. With `c` the cell's centre, `h` its half-diagonal and
//! `d_s = dist(c, region_s)`, every point `x` of the cell has `d_s − h ≤ dist(x, region_s) ≤
//! d_s + h`. So set `s` can contain `x` only if `dist(c, region_s ∪ margin_s) ≤ h` (plus the
//! region's tolerance), and can be (or tie with) the nearest only if `d_s − h ≤ min_t d_t + h`.
//! Distances are compared with a margin far above their rounding error, so no set that a
//! search over all of them could choose is left out.

use rayon::prelude::*;

use super::model::SetModel;

/// Cells per set the grid aims for: a cell a few times smaller than a set's region keeps the
/// sets near its boundary few.
const CELLS_PER_SET: usize = 256;

/// At most this many cells (memory stays bounded for many sets)…
const MAX_CELLS: usize = 1 << 14;

/// …and at most this many cell-set pairs, since each cell's build passes over every set's
/// box (its time stays bounded: with many sets, cells grow, and list more sets).
const MAX_PAIRS: usize = 1 << 21;

/// Relative margin on the distance comparisons (their rounding is ~1e-16 of the extent).
const MARGIN_REL: f64 = 1e-9;

/// The grid and, per cell, the sets that may answer a query in it (ascending).
#[derive(Debug, Clone)]
pub(crate) struct Cells {
    lo: [f64; 2],
    /// Cells per unit length.
    scale: [f64; 2],
    cols: usize,
    rows: usize,
    /// Cell `k` holds `sets[start[k]..start[k + 1]]`.
    start: Vec<usize>,
    sets: Vec<usize>,
}

impl Cells {
    /// The cells over the union of the sets' boxes (`bboxes`: `[lo, hi]` of each of the two
    /// dimensions, set after set); `None` where that union has no area.
    pub(crate) fn new(model: &SetModel, bboxes: &[[f64; 2]]) -> Option<Self> {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for b in bboxes.chunks_exact(2) {
            for k in 0..2 {
                lo[k] = lo[k].min(b[k][0]);
                hi[k] = hi[k].max(b[k][1]);
            }
        }
        let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
        if !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
            return None;
        }
        let count = model.set_count().max(1);
        let target = (CELLS_PER_SET * count)
            .min(MAX_CELLS)
            .min(MAX_PAIRS / count)
            .max(1) as f64;
        let side = (w * h / target).sqrt();
        let along = |extent: f64| ((extent / side).ceil() as usize).clamp(1, MAX_CELLS);
        let (cols, rows) = (along(w), along(h));
        if cols * rows > 4 * MAX_CELLS {
            return None;
        }
        let (cw, ch) = (w / cols as f64, h / rows as f64);
        let margin = MARGIN_REL * w.max(h).max(lo[0].abs()).max(lo[1].abs());
        // The half-diagonal, grown: a query's computed cell may be off by rounding.
        let half = 0.5 * (cw * cw + ch * ch).sqrt() + margin;
        let lists: Vec<Vec<usize>> = (0..cols * rows)
            .into_par_iter()
            .map_init(Vec::new, |order, k| {
                let centre = [
                    lo[0] + ((k % cols) as f64 + 0.5) * cw,
                    lo[1] + ((k / cols) as f64 + 0.5) * ch,
                ];
                model.sets_near(centre, half, margin, order)
            })
            .collect();
        let mut start = Vec::with_capacity(lists.len() + 1);
        start.push(0);
        let mut sets = Vec::new();
        for list in lists {
            sets.extend(list);
            start.push(sets.len());
        }
        Some(Self {
            lo,
            scale: [cols as f64 / w, rows as f64 / h],
            cols,
            rows,
            start,
            sets,
        })
    }

    /// The sets that may answer `x` (ascending), or `None` outside the grid (and for NaN).
    #[inline]
    pub(crate) fn get(&self, x: &[f64]) -> Option<&[usize]> {
        let [x0, x1] = *x else {
            return None;
        };
        let (u, v) = (
            (x0 - self.lo[0]) * self.scale[0],
            (x1 - self.lo[1]) * self.scale[1],
        );
        // The negated test also refuses NaN.
        if !(u >= 0.0 && v >= 0.0 && u <= self.cols as f64 && v <= self.rows as f64) {
            return None;
        }
        let (col, row) = (
            (u as usize).min(self.cols - 1),
            (v as usize).min(self.rows - 1),
        );
        let k = row * self.cols + col;
        Some(&self.sets[self.start[k]..self.start[k + 1]])
    }

    /// Number of cells.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// Number of candidates over all cells.
    #[cfg(test)]
    pub(crate) fn candidates(&self) -> usize {
        self.sets.len()
    }
}

impl SetModel {
    /// The sets that may answer a query within `half` of `centre` (ascending): those whose
    /// region or margin comes within `half` (and the region's tolerance), and those whose
    /// region may be the nearest ([`Cells`]). `order` is scratch.
    fn sets_near(
        &self,
        centre: [f64; 2],
        half: f64,
        margin: f64,
        order: &mut Vec<(f64, usize)>,
    ) -> Vec<usize> {
        // The set with the nearest box bounds the nearest region's distance; only the sets
        // whose boxes lie within that bound (and `2 · half`) are measured, nearest box first.
        let mut point = [0.0; 2];
        order.clear();
        order.extend((0..self.set_count()).map(|s| (self.bbox_distance_sq(s, &centre).sqrt(), s)));
        let Some(&(_, first)) = order.iter().min_by(|a, b| a.0.total_cmp(&b.0)) else {
            return Vec::new();
        };
        let first_distance = self.region(first).nearest_point_into(&centre, &mut point);
        order.retain(|&(lower, _)| lower <= first_distance + 2.0 * half + margin);
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let reach = half + margin;
        let mut best = first_distance;
        let mut measured = Vec::new();
        for &(lower, s) in order.iter() {
            // Nothing from here on can be the nearest (its box is too far), nor contain a
            // query within `half` (that needs a box within `half`; `best ≥ 0`).
            if lower > best + 2.0 * half + margin {
                break;
            }
            let d = if s == first {
                first_distance
            } else {
                // A region farther than this can be neither (+∞ then).
                let region = self.region(s);
                let limit = (best + 2.0 * half + margin).max(reach + region.tolerance());
                region.nearest_point_within(&centre, &mut point, limit)
            };
            best = best.min(d);
            measured.push((s, d, lower));
        }
        let mut near: Vec<usize> = measured
            .iter()
            .filter(|&&(s, d, lower)| {
                let tolerance = self.region(s).tolerance();
                let may_contain = lower <= reach
                    && (d <= reach + tolerance
                        || self.margin(s).is_some_and(|m| {
                            let limit = reach + m.tolerance();
                            m.nearest_point_within(&centre, &mut point, limit) <= limit
                        }));
                may_contain || d - half <= best + half + margin
            })
            .map(|&(s, _, _)| s)
            .collect();
        near.sort_unstable();
        near
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sets::{LearnParams, Seeds, ValidityMode, learn_trajectory};
    use crate::testutil::{toy_examples, walk};

    /// Models of many sets over one walk, in each validity mode.
    fn models() -> Vec<SetModel> {
        let examples = toy_examples(&walk(400, 0.4, 2), 5.0);
        [
            ValidityMode::Validated,
            ValidityMode::Support { max_edge: 1.5 },
            ValidityMode::ConvexHull,
        ]
        .into_iter()
        .map(|validity| {
            let params = LearnParams::new(0.05)
                .with_seeds(Seeds::Every(8))
                .with_validity(validity);
            let learned = learn_trajectory(&examples, params).unwrap();
            SetModel::new(&examples, &learned).unwrap()
        })
        .collect()
    }

    #[test]
    fn a_query_chooses_among_its_cell_as_among_every_set() {
        for model in models() {
            let n = model.set_count();
            let cells = model.cells().expect("a planar model has cells");
            assert!(n >= 5, "{n} sets");
            // Fewer candidates than sets, on average: the cells prune.
            assert!(cells.candidates() < cells.len() * n / 2);
            // Every cell's corners, edge midpoints and centre, and a ring of points around
            // the grid (outside it, where every set is searched).
            let (step_x, step_y) = (0.5 / cells.scale[0], 0.5 / cells.scale[1]);
            let (mut every, mut fast) = (vec![0.0; 2], vec![0.0; 2]);
            for i in -2..=2 * cells.cols as i64 + 2 {
                for j in -2..=2 * cells.rows as i64 + 2 {
                    let x = [
                        cells.lo[0] + i as f64 * step_x,
                        cells.lo[1] + j as f64 * step_y,
                    ];
                    let a = model.choose(&x, 0..n, &mut every);
                    let b = model.choose_any(&x, &mut fast);
                    assert_eq!(a, b, "{x:?}");
                    assert_eq!(every, fast, "{x:?}");
                }
            }
        }
    }

    #[test]
    fn no_grid_without_area_or_off_the_plane() {
        let model = &models()[0];
        let cells = model.cells().unwrap();
        assert!(cells.get(&[f64::NAN, cells.lo[1]]).is_none());
        assert!(cells.get(&[cells.lo[0], cells.lo[1], 0.0]).is_none());
        assert!(cells.get(&[cells.lo[0] - 1.0, cells.lo[1]]).is_none());
        assert!(cells.get(&cells.lo).is_some());
        // Boxes on one line: no area.
        assert!(Cells::new(model, &[[0.0, 1.0], [2.0, 2.0]]).is_none());
        assert!(Cells::new(model, &[[0.0, f64::INFINITY], [0.0, 1.0]]).is_none());
    }
}
