//! Which sets can answer a query of a planar or 3-D parameter, per cell of a grid over the
//! sets' boxes (crate-private): a query in a cell is chosen among that cell's sets only, with
//! the answer of a search over every set.
//!
//! A set belongs to a cell when its region or margin may contain a point of the cell, or its
//! region may be the nearest to one. With `c` the cell's centre, `h` its half-diagonal and
//! `d_s = dist(c, region_s)`, every point `x` of the cell has `d_s − h ≤ dist(x, region_s) ≤
//! d_s + h`. So set `s` can contain `x` only if `dist(c, region_s ∪ margin_s) ≤ h` (plus the
//! region's tolerance), and can be (or tie with) the nearest only if `d_s − h ≤ min_t d_t + h`.
//! Distances are compared with a margin far above their rounding error, so no set that a
//! search over all of them could choose is left out.
//!
//! Each cell's entry for a set ([`Candidate`]) also keeps what was learned of it on the way:
//! whether the set may contain a point of the cell at all, and `d_s − h`, a lower bound on
//! every point's distance to its region. A query then tests only the sets that may contain
//! it, and a clamped one measures only the regions that may be nearer than the best so far.

use rayon::prelude::*;

use super::model::SetModel;

/// Cells per set the grid aims for, by dimension (2, 3): a cell a few times smaller than a
/// set's region keeps the sets near its boundary few. Fewer in 3-D, where each cell's build
/// measures its nearest regions' distances in 3-D.
const CELLS_PER_SET: [usize; 2] = [256, 64];

/// At most this many cells (memory stays bounded for many sets)…
const MAX_CELLS: usize = 1 << 14;

/// …and at most this many cell-set pairs, since each cell's build passes over every set's
/// box (its time stays bounded: with many sets, cells grow, and list more sets).
const MAX_PAIRS: usize = 1 << 21;

/// Relative margin on the distance comparisons (their rounding is ~1e-16 of the extent).
const MARGIN_REL: f64 = 1e-9;

/// Most dimensions a grid has.
const MAX_DIM: usize = 3;

/// A set that may answer the queries of a cell, with what the cell knows of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Candidate {
    pub(crate) set: usize,
    /// Whether the set's region or margin may contain a query in the cell: when not, it can
    /// only be the nearest region of a clamped one.
    pub(crate) may_contain: bool,
    /// A lower bound on the distance from every query in the cell to the set's region.
    pub(crate) lower: f64,
}

impl Candidate {
    /// Set `set`, of which nothing is known.
    #[inline]
    pub(crate) fn any(set: usize) -> Self {
        Self {
            set,
            may_contain: true,
            lower: 0.0,
        }
    }
}

/// The grid and, per cell, the sets that may answer a query in it (ascending).
#[derive(Debug, Clone)]
pub(crate) struct Cells {
    /// 2 or 3.
    dim: usize,
    lo: [f64; MAX_DIM],
    /// Cells per unit length, per axis.
    scale: [f64; MAX_DIM],
    /// Cells along each axis (1 past `dim`).
    counts: [usize; MAX_DIM],
    /// Cell `k` (`Σ index_a · stride_a`, the first axis fastest) holds
    /// `sets[start[k]..start[k + 1]]`.
    start: Vec<usize>,
    sets: Vec<Candidate>,
}

impl Cells {
    /// The cells over the union of the sets' boxes (`bboxes`: `[lo, hi]` of each of the
    /// model's 2 or 3 dimensions, set after set); `None` in other dimensions or where that
    /// union has no volume.
    pub(crate) fn new(model: &SetModel, dim: usize, bboxes: &[[f64; 2]]) -> Option<Self> {
        if !(dim == 2 || dim == 3) {
            return None;
        }
        let (mut lo, mut hi) = ([0.0; MAX_DIM], [0.0; MAX_DIM]);
        lo[..dim].fill(f64::INFINITY);
        hi[..dim].fill(f64::NEG_INFINITY);
        for b in bboxes.chunks_exact(dim) {
            for k in 0..dim {
                lo[k] = lo[k].min(b[k][0]);
                hi[k] = hi[k].max(b[k][1]);
            }
        }
        let extent: Vec<f64> = (0..dim).map(|k| hi[k] - lo[k]).collect();
        if !extent.iter().all(|e| *e > 0.0 && e.is_finite()) {
            return None;
        }
        let count = model.set_count().max(1);
        let target = (CELLS_PER_SET[dim - 2] * count)
            .min(MAX_CELLS)
            .min(MAX_PAIRS / count)
            .max(1) as f64;
        let volume: f64 = extent.iter().product();
        let side = (volume / target).powf(1.0 / dim as f64);
        let mut counts = [1; MAX_DIM];
        for k in 0..dim {
            counts[k] = ((extent[k] / side).ceil() as usize).clamp(1, MAX_CELLS);
        }
        let total: usize = counts.iter().product();
        if total > 4 * MAX_CELLS {
            return None;
        }
        let size: Vec<f64> = (0..dim).map(|k| extent[k] / counts[k] as f64).collect();
        let largest = (0..dim).fold(0.0_f64, |m, k| m.max(extent[k]).max(lo[k].abs()));
        let margin = MARGIN_REL * largest;
        // The half-diagonal, grown: a query's computed cell may be off by rounding.
        let half = 0.5 * size.iter().map(|s| s * s).sum::<f64>().sqrt() + margin;
        let lists: Vec<Vec<Candidate>> = (0..total)
            .into_par_iter()
            .map_init(Vec::new, |order, cell| {
                let mut centre = [0.0; MAX_DIM];
                let mut rest = cell;
                for k in 0..dim {
                    centre[k] = lo[k] + ((rest % counts[k]) as f64 + 0.5) * size[k];
                    rest /= counts[k];
                }
                model.sets_near(&centre[..dim], half, margin, order)
            })
            .collect();
        let mut start = Vec::with_capacity(lists.len() + 1);
        start.push(0);
        let mut sets = Vec::new();
        for list in lists {
            sets.extend(list);
            start.push(sets.len());
        }
        let mut scale = [0.0; MAX_DIM];
        for k in 0..dim {
            scale[k] = counts[k] as f64 / extent[k];
        }
        Some(Self {
            dim,
            lo,
            scale,
            counts,
            start,
            sets,
        })
    }

    /// The sets that may answer `x` (ascending), or `None` outside the grid, for a query of
    /// another dimension and for NaN.
    #[inline]
    pub(crate) fn get(&self, x: &[f64]) -> Option<&[Candidate]> {
        if x.len() != self.dim {
            return None;
        }
        let mut cell = 0;
        let mut stride = 1;
        for (k, &v) in x.iter().enumerate() {
            let u = (v - self.lo[k]) * self.scale[k];
            // The negated test also refuses NaN.
            if !(u >= 0.0 && u <= self.counts[k] as f64) {
                return None;
            }
            cell += (u as usize).min(self.counts[k] - 1) * stride;
            stride *= self.counts[k];
        }
        Some(&self.sets[self.start[cell]..self.start[cell + 1]])
    }

    /// Number of cells.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.counts.iter().product()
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
        centre: &[f64],
        half: f64,
        margin: f64,
        order: &mut Vec<(f64, usize)>,
    ) -> Vec<Candidate> {
        // The set with the nearest box bounds the nearest region's distance; only the sets
        // whose boxes lie within that bound (and `2 · half`) are measured, nearest box first.
        let mut point = [0.0; MAX_DIM];
        let point = &mut point[..centre.len()];
        order.clear();
        order.extend((0..self.set_count()).map(|s| (self.bbox_distance_sq(s, centre).sqrt(), s)));
        let Some(&(_, first)) = order.iter().min_by(|a, b| a.0.total_cmp(&b.0)) else {
            return Vec::new();
        };
        let first_distance = self.region(first).nearest_point_into(centre, point);
        order.retain(|&(lower, _)| lower <= first_distance + 2.0 * half + margin);
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let reach = half + margin;
        let mut best = first_distance;
        // (set, distance from `centre` to its region or +∞ beyond the search's limit, a
        // lower bound on that distance, box distance)
        let mut measured = Vec::new();
        for &(lower, s) in order.iter() {
            // Nothing from here on can be the nearest (its box is too far), nor contain a
            // query within `half` (that needs a box within `half`; `best ≥ 0`).
            if lower > best + 2.0 * half + margin {
                break;
            }
            let (d, at_least) = if s == first {
                (first_distance, first_distance)
            } else {
                // A region farther than this can be neither (+∞ then).
                let region = self.region(s);
                let limit = (best + 2.0 * half + margin).max(reach + region.tolerance());
                let d = region.nearest_point_within(centre, point, limit);
                (d, if d.is_finite() { d } else { limit })
            };
            best = best.min(d);
            measured.push((s, d, at_least, lower));
        }
        let mut near: Vec<Candidate> = measured
            .iter()
            .filter_map(|&(s, d, at_least, lower)| {
                let tolerance = self.region(s).tolerance();
                let may_contain = lower <= reach
                    && (d <= reach + tolerance
                        || self.margin(s).is_some_and(|m| {
                            let limit = reach + m.tolerance();
                            m.nearest_point_within(centre, point, limit) <= limit
                        }));
                (may_contain || d - half <= best + half + margin).then(|| Candidate {
                    set: s,
                    may_contain,
                    // Every query of the cell lies within `half` of `centre`.
                    lower: (at_least - half - margin).max(0.0),
                })
            })
            .collect();
        near.sort_unstable_by_key(|c| c.set);
        near
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::{Example, ExampleSeq};
    use crate::sets::{LearnParams, RegionRule, Seeds, learn_trajectory};
    use crate::testutil::{toy_examples, toy_shape, walk};

    /// Models of many sets over one walk, under each region rule.
    fn models() -> Vec<SetModel> {
        let examples = toy_examples(&walk(400, 0.4, 2), 5.0);
        [
            RegionRule::Validated,
            RegionRule::Support { max_edge: 1.5 },
            RegionRule::ConvexHull,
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
            // And they know more than the set: some only for clamping, some farther than 0.
            assert!(cells.sets.iter().any(|c| !c.may_contain));
            assert!(cells.sets.iter().any(|c| c.lower > 0.0));
            // Every cell's corners, edge midpoints and centre, and a ring of points around
            // the grid (outside it, where every set is searched).
            let (step_x, step_y) = (0.5 / cells.scale[0], 0.5 / cells.scale[1]);
            let (mut every, mut fast) = (vec![0.0; 2], vec![0.0; 2]);
            for i in -2..=2 * cells.counts[0] as i64 + 2 {
                for j in -2..=2 * cells.counts[1] as i64 + 2 {
                    let x = [
                        cells.lo[0] + i as f64 * step_x,
                        cells.lo[1] + j as f64 * step_y,
                    ];
                    let a = model.choose(&x, (0..n).map(Candidate::any), &mut every);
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
        assert!(cells.get(&cells.lo[..2]).is_some());
        // Boxes on one line: no area.
        assert!(Cells::new(model, 2, &[[0.0, 1.0], [2.0, 2.0]]).is_none());
        assert!(Cells::new(model, 2, &[[0.0, f64::INFINITY], [0.0, 1.0]]).is_none());
        // Only 2 and 3 dimensions.
        assert!(Cells::new(model, 1, &[[0.0, 1.0]]).is_none());
    }

    /// A walk in `[0, 10]³` and a figure of its 3-D parameter that flips across `x₀ = 5`.
    fn examples_3d(n: usize) -> ExampleSeq {
        let mut rng = crate::rng::SplitMix64::new(3);
        let mut p = [5.0, 5.0, 5.0];
        let mut v = [0.3, 0.0, 0.1];
        let examples = (0..n)
            .map(|_| {
                for k in 0..3 {
                    v[k] = 0.9 * v[k] + 0.12 * (rng.uniform() - 0.5);
                    if !(1.0..9.0).contains(&(p[k] + v[k])) {
                        v[k] = -v[k];
                    }
                    p[k] += v[k];
                }
                let mut shape = toy_shape([p[0], p[1]], 5.0);
                for (i, q) in shape.iter_mut().enumerate() {
                    let phase = i as f64 * 0.7;
                    q.x += (1.1 * p[2] + phase).sin();
                    q.y += (0.9 * p[2] - phase).cos() * (0.5 * p[1]).sin();
                }
                Example::new(p.to_vec(), shape)
            })
            .collect();
        ExampleSeq::new(examples).unwrap()
    }

    #[test]
    fn a_three_dimensional_query_chooses_among_its_cell_as_among_every_set() {
        let examples = examples_3d(500);
        for validity in [RegionRule::Validated, RegionRule::Support { max_edge: 1.5 }] {
            let params = LearnParams::new(0.01)
                .with_seeds(Seeds::Every(8))
                .with_validity(validity);
            let learned = learn_trajectory(&examples, params).unwrap();
            let model = SetModel::new(&examples, &learned).unwrap();
            let n = model.set_count();
            let cells = model.cells().expect("a 3-D model has cells");
            assert!(n >= 5, "{n} sets");
            assert!(cells.candidates() < cells.len() * n / 2);
            // Every cell's centre and corners, and points around the grid, on a lattice of
            // half cells (every other one of the corners, to keep the count down).
            let step: Vec<f64> = (0..3).map(|k| 0.5 / cells.scale[k]).collect();
            let (mut every, mut fast) = (vec![0.0; 3], vec![0.0; 3]);
            let ranges: Vec<i64> = (0..3).map(|k| 2 * cells.counts[k] as i64 + 2).collect();
            let mut checked = 0;
            for i in -2..=ranges[0] {
                for j in -2..=ranges[1] {
                    for l in -2..=ranges[2] {
                        if (i + j + l) % 2 != 1 && (i, j, l) != (0, 0, 0) {
                            continue;
                        }
                        let x = [
                            cells.lo[0] + i as f64 * step[0],
                            cells.lo[1] + j as f64 * step[1],
                            cells.lo[2] + l as f64 * step[2],
                        ];
                        let a = model.choose(&x, (0..n).map(Candidate::any), &mut every);
                        let b = model.choose_any(&x, &mut fast);
                        assert_eq!(a, b, "{x:?}");
                        assert_eq!(every, fast, "{x:?}");
                        checked += 1;
                    }
                }
            }
            assert!(checked > 1000, "{checked}");
        }
    }
}
