//! The silhouette's boundary pixels: those its edges cross, and the triangle under each sample.

use glam::DVec2;

use super::{NO_TRIANGLE, Slot, Warper};
use crate::warp::triangle::{SUB, Setup, snap};

impl Warper {
    pub(super) fn mark_boundary(
        &mut self,
        dst: &[DVec2],
        boundary: &[[u32; 2]],
        width: usize,
        height: usize,
    ) {
        let (w, h) = (width as i64, height as i64);
        // A segment crosses at most |Δx| + |Δy| + 1 pixels (one more where it only touches
        // one): reserving that bound up front, the scratch grows only for a longer silhouette.
        let bound = boundary
            .iter()
            .map(|e| {
                let (a, b) = (snap(dst[e[0] as usize]), snap(dst[e[1] as usize]));
                ((a.0 - b.0).abs() / SUB + (a.1 - b.1).abs() / SUB + 3) as usize
            })
            .fold(0usize, usize::saturating_add)
            .min(width * height);
        self.sorted.clear();
        self.runs.clear();
        self.edges_scratch_rows.clear();
        self.slots.reserve(bound);
        self.sorted.reserve(bound);
        self.runs.reserve(bound);
        self.edges_scratch_rows.reserve(bound);
        for e in boundary {
            let (ax, ay) = snap(dst[e[0] as usize]);
            let (bx, by) = snap(dst[e[1] as usize]);
            let row0 = (ay.min(by).div_euclid(SUB)).max(0);
            let row1 = (ay.max(by).div_euclid(SUB)).min(h - 1);
            for row in row0..=row1 {
                let (yb0, yb1) = ((row * SUB) as f64, ((row + 1) * SUB) as f64);
                let (fax, fay, fbx, fby) = (ax as f64, ay as f64, bx as f64, by as f64);
                let (lo, hi) = if ay == by {
                    (fax.min(fbx), fax.max(fbx))
                } else {
                    let ya = fay.min(fby).max(yb0);
                    let yb = fay.max(fby).min(yb1);
                    let xa = fax + (ya - fay) * (fbx - fax) / (fby - fay);
                    let xb = fax + (yb - fay) * (fbx - fax) / (fby - fay);
                    (xa.min(xb), xa.max(xb))
                };
                // ⌊x / SUB⌋ without the libm call.
                let column = |x: f64| {
                    let t = x as i64;
                    (t - i64::from(x < t as f64)).div_euclid(SUB)
                };
                let x0 = column(lo).max(0);
                let x1 = column(hi).min(w - 1);
                if x0 > x1 {
                    continue;
                }
                for x in x0..=x1 {
                    let pixel = row as usize * width + x as usize;
                    if self.mask[pixel] == 0 {
                        self.slots.push(Slot {
                            pixel,
                            centre: NO_TRIANGLE,
                            covered: 0,
                            subsamples: [NO_TRIANGLE; 16],
                        });
                        self.mask[pixel] = self.slots.len() as u32;
                    }
                }
            }
        }
    }

    /// Groups the boundary pixels into per-row runs.
    pub(super) fn build_runs(&mut self, width: usize, height: usize) {
        self.sorted.clear();
        self.sorted.extend(self.slots.iter().map(|s| s.pixel));
        self.sorted.sort_unstable();
        self.runs.clear();
        self.row_runs.clear();
        self.row_runs.resize(height + 1, 0);
        let mut row_of_run = Vec::new();
        std::mem::swap(&mut row_of_run, &mut self.edges_scratch_rows);
        row_of_run.clear();
        for &p in &self.sorted {
            let (row, x) = ((p / width) as i64, (p % width) as i64);
            match (self.runs.last_mut(), row_of_run.last()) {
                (Some(run), Some(&r)) if r == row && run.1 + 1 == x => run.1 = x,
                _ => {
                    self.runs.push((x, x));
                    row_of_run.push(row);
                }
            }
        }
        // Counting sort of run starts per row (runs are already in row order).
        for &r in &row_of_run {
            self.row_runs[r as usize + 1] += 1;
        }
        for r in 0..height {
            self.row_runs[r + 1] += self.row_runs[r];
        }
        self.edges_scratch_rows = row_of_run;
    }

    /// The indices into `runs` of output row `row`'s boundary runs.
    fn run_range(&self, row: i64) -> std::ops::Range<usize> {
        let r = row as usize;
        self.row_runs[r] as usize..self.row_runs[r + 1] as usize
    }

    /// Records triangle `t` as the one covering the centre and subsamples of boundary pixels
    /// that it covers.
    #[inline(always)]
    pub(super) fn find_samples(&mut self, t: u32, s: &Setup, (width, height): (usize, usize)) {
        let (row0, row1) = s.rows(height);
        let (x0, x1) = s.columns();
        for row in row0..=row1 {
            let runs = &self.runs[self.run_range(row)];
            // Most rows of most triangles meet no boundary pixel: a cheap test first.
            if !runs.iter().any(|&(r0, r1)| r0 <= x1 && r1 >= x0) {
                continue;
            }
            let (b0, b1) = s.band_span(row * SUB);
            if b0 > b1 {
                continue;
            }
            let line = row as usize * width;
            for k in self.run_range(row) {
                let (r0, r1) = self.runs[k];
                for x in r0.max(b0)..=r1.min(b1) {
                    let centre = s.covers(x * SUB + SUB / 2, row * SUB + SUB / 2);
                    let mask = s.subsample_mask(x, row);
                    if !centre && mask == 0 {
                        continue;
                    }
                    let slot = &mut self.slots[self.mask[line + x as usize] as usize - 1];
                    if centre {
                        slot.centre = t;
                    }
                    slot.covered |= mask;
                    let mut bits = mask;
                    while bits != 0 {
                        slot.subsamples[bits.trailing_zeros() as usize] = t;
                        bits &= bits - 1;
                    }
                }
            }
        }
    }
}
