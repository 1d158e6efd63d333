//! Answers from the examples nearest a query (crate-private): the network on the neighbourhood
//! of the example nearest the query, [`NEAREST_EXAMPLES`] examples whatever set they belong
//! to.
//!
//! A set's own network, beyond its region, extrapolates from its members alone. Where a
//! trajectory passes a point several times, the passes between which a query falls may belong
//! to different sets, and only a network on the examples of both can interpolate between them.
//! Such a network may blend two configurations into an impossible figure, so
//! [`crate::SetModel`] keeps its answer only where the figure it draws keeps what every example
//! keeps, as it does for a set's own answers beyond the regions.
//!
//! The network that answers a query is the one on the neighbourhood of the example nearest it:
//! that example and the examples nearest it. The examples are kept in a grid of cells about one
//! example each, in cell order, so that the nearest are found ring by ring around a cell. Each
//! example's neighbourhood, and the columns of its system's inverse that give the cardinal
//! weights, are computed when the model is built, so a query finds one example, evaluates the
//! kernel at its neighbours and multiplies: it allocates nothing. Past [`CACHE_BYTES`] of such
//! columns, each query solves its neighbourhood's system on the stack instead, to the same
//! weights.

use super::squared_distance;
use crate::example::ExampleSeq;
use crate::rbf::simd::blend_rows_with;
use crate::rbf::{Kernel, RbfParams, Tail};
use rayon::prelude::*;

/// How many examples a neighbourhood network holds: an example and those nearest it, with
/// distinct parameters.
///
/// Chosen on the tuning scenes (`docs/measurements.md`), for networks on the examples nearest
/// the query itself: of 8, 16, 32 and 48, the smallest that answers within half a point of
/// the most answered on each of them, with each at most 0.5 % invalid. A model's build grows
/// with the cube of the count, and its memory with the square.
pub(crate) const NEAREST_EXAMPLES: usize = 32;

// A neighbourhood's count is kept in a byte.
const _: () = assert!(NEAREST_EXAMPLES <= u8::MAX as usize);

/// Most parameter dimensions the grid has: answers beyond the regions need validated regions,
/// which are planar or 3-D.
const MAX_DIM: usize = 3;

/// The largest system: the examples and an affine tail's terms.
const MAX_SIZE: usize = NEAREST_EXAMPLES + MAX_DIM + 1;

/// At most this many cells per example, and at most [`MAX_CELLS`] in all: memory stays within a
/// few words per example.
const CELLS_PER_EXAMPLE: usize = 2;

/// See [`CELLS_PER_EXAMPLE`].
const MAX_CELLS: usize = 1 << 22;

/// At most this many bytes of inverse columns are kept, about 9 KB an example; a larger model
/// solves each query's system instead.
const CACHE_BYTES: usize = 256 << 20;

/// A pivot below this fraction of the system's largest entry makes the system singular: the
/// examples are (nearly) repeated or, with an affine tail, (nearly) in one hyperplane.
const PIVOT_REL: f64 = 1e-12;

/// One position's neighbourhood network, but for its inverse's columns.
#[derive(Debug, Clone, Copy, Default)]
struct Local {
    /// Neighbours used; 0 where there is no network (too few neighbours, or a singular
    /// system).
    count: u8,
    /// The tail's coordinate scale: the farthest neighbour's distance.
    scale: f64,
    /// The kernel block's largest entry: the tail's columns are scaled to it, so that the
    /// singularity test compares every pivot with the largest entry, whatever the parameters'
    /// units. The cardinal weights are unchanged (the tail's unknowns take the reciprocal
    /// scale).
    kernel_size: f64,
}

/// Every example's parameter and contour, in a grid for the nearest-neighbour search, each
/// example's neighbourhood network, and the network parameters the sets were learned with.
#[derive(Debug, Clone)]
pub(crate) struct NearestExamples {
    dim: usize,
    /// Numbers per contour (two per point).
    values: usize,
    /// Parameters, `dim` per example, in cell order.
    params: Vec<f64>,
    /// Contours, `values` per example, in the same order.
    shapes: Vec<f64>,
    /// The example at each position.
    index: Vec<u32>,
    /// Each position's neighbourhood network.
    locals: Vec<Local>,
    /// [`NEAREST_EXAMPLES`] positions per position: its neighbours, nearest first (itself, or
    /// an example at the same parameter, first), `locals[p].count` of them used.
    neighbours: Vec<u32>,
    /// Per position, [`Self::stride`] rows of [`NEAREST_EXAMPLES`] numbers: the first columns
    /// of its system's inverse, those of the neighbours' weights, row by row (the weights at a
    /// query are the rows' sum, each weighed by its feature there). `None` past
    /// [`CACHE_BYTES`].
    columns: Option<Vec<f64>>,
    lo: [f64; MAX_DIM],
    /// A cell's side (the same on every axis).
    side: f64,
    /// Cells along each axis (1 past `dim`).
    counts: [usize; MAX_DIM],
    /// Cell `k` (`Σ index_a · stride_a`, the first axis fastest) holds the examples
    /// `start[k]..start[k + 1]`.
    start: Vec<u32>,
    kernel: Kernel,
    tail: Tail,
    smoothing: f64,
    /// Two parameters nearer than this (squared) are the same: only the first is used.
    same2: f64,
}

impl NearestExamples {
    /// The grid over `examples`, for networks of `rbf`; `None` for parameters of more than
    /// three dimensions, too few examples to fit a network, non-finite parameters, or more
    /// examples than a cell index holds.
    pub(crate) fn new(examples: &ExampleSeq, rbf: &RbfParams) -> Option<Self> {
        Self::with_cache(examples, rbf, CACHE_BYTES)
    }

    /// [`Self::new`], keeping inverse columns within `cache_bytes`.
    fn with_cache(examples: &ExampleSeq, rbf: &RbfParams, cache_bytes: usize) -> Option<Self> {
        let dim = examples.param_dim();
        let n = examples.len();
        if !(1..=MAX_DIM).contains(&dim) || n < dim + 2 || u32::try_from(n).is_err() {
            return None;
        }
        let ex = examples.examples();
        let mut lo = [0.0; MAX_DIM];
        let mut hi = [0.0; MAX_DIM];
        for a in 0..dim {
            lo[a] = ex.iter().map(|e| e.param[a]).fold(f64::INFINITY, f64::min);
            hi[a] = ex
                .iter()
                .map(|e| e.param[a])
                .fold(f64::NEG_INFINITY, f64::max);
        }
        if !lo[..dim].iter().chain(&hi[..dim]).all(|v| v.is_finite()) {
            return None;
        }
        let extent: Vec<f64> = (0..dim).map(|a| hi[a] - lo[a]).collect();
        let longest = extent.iter().copied().fold(0.0, f64::max);
        // An extent can overflow between finite bounds.
        if !(longest.is_finite() && longest > 0.0) {
            return None;
        }
        // About one example per cell over the box, but no axis of more cells than examples
        // (a box flat along an axis has no volume to share); the volume relative to the
        // longest side, so that it neither overflows nor underflows.
        let relative: f64 = extent
            .iter()
            .map(|&e| (e / longest).max(1.0 / n as f64))
            .product();
        let mut side = longest * (relative / n as f64).powf(1.0 / dim as f64);
        if !(side.is_finite() && side > 0.0) {
            return None;
        }
        let limit = (CELLS_PER_EXAMPLE * n).min(MAX_CELLS);
        let cells_along = |side: f64| -> [usize; MAX_DIM] {
            let mut counts = [1; MAX_DIM];
            for a in 0..dim {
                // Finite and at most `longest / side + 1`, which the loop below bounds.
                counts[a] = (extent[a] / side).floor().min(1e12) as usize + 1;
            }
            counts
        };
        let product =
            |counts: &[usize; MAX_DIM]| counts.iter().fold(1_usize, |p, &c| p.saturating_mul(c));
        let mut counts = cells_along(side);
        // Ends: once the side exceeds the longest extent, every axis has one cell.
        while product(&counts) > limit {
            side *= 1.5;
            counts = cells_along(side);
        }
        let cells = product(&counts);
        let cell_of = |p: &[f64]| -> usize {
            let mut k = 0;
            let mut stride = 1;
            for a in 0..dim {
                let i = (((p[a] - lo[a]) / side).floor().max(0.0) as usize).min(counts[a] - 1);
                k += i * stride;
                stride *= counts[a];
            }
            k
        };
        let of: Vec<usize> = ex.iter().map(|e| cell_of(&e.param)).collect();
        let mut start = vec![0_u32; cells + 1];
        for &k in &of {
            start[k + 1] += 1;
        }
        for k in 0..cells {
            start[k + 1] += start[k];
        }
        let mut next: Vec<u32> = start[..cells].to_vec();
        let mut order = vec![0_usize; n];
        for (i, &k) in of.iter().enumerate() {
            order[next[k] as usize] = i;
            next[k] += 1;
        }
        let values = 2 * examples.shape_len();
        let mut params = Vec::with_capacity(n * dim);
        let mut shapes = Vec::with_capacity(n * values);
        for &i in &order {
            params.extend_from_slice(&ex[i].param);
            shapes.extend_from_slice(bytemuck::cast_slice::<_, f64>(ex[i].shape.as_slice()));
        }
        // `n` fits a `u32` (checked above).
        let index = order.iter().map(|&i| i as u32).collect();
        let diagonal = extent.iter().map(|e| e * e).sum::<f64>().sqrt();
        let same = crate::example::same_param_distance(diagonal);
        let mut near = Self {
            dim,
            values,
            params,
            shapes,
            index,
            locals: Vec::new(),
            neighbours: Vec::new(),
            columns: None,
            lo,
            side,
            counts,
            start,
            kernel: rbf.kernel(),
            tail: rbf.tail(),
            smoothing: rbf.smoothing(),
            same2: same * same,
        };
        near.build_locals(cache_bytes);
        Some(near)
    }

    /// Rows of a position's inverse columns: the largest system's size.
    fn stride(&self) -> usize {
        NEAREST_EXAMPLES + self.tail.terms(self.dim)
    }

    /// Finds every position's neighbours and, within `cache_bytes`, its inverse columns.
    fn build_locals(&mut self, cache_bytes: usize) {
        let n = self.index.len();
        let stride = self.stride();
        let per = NEAREST_EXAMPLES * stride;
        let mut neighbours = vec![0_u32; n * NEAREST_EXAMPLES];
        let mut locals = vec![Local::default(); n];
        // Checked before anything is allocated for them.
        let mut columns = n
            .checked_mul(per * size_of::<f64>())
            .is_some_and(|bytes| bytes <= cache_bytes)
            .then(|| vec![0.0; n * per]);
        let this = &*self;
        let each = |p: usize, nb: &mut [u32], local: &mut Local, columns: Option<&mut [f64]>| {
            let mut best = [(0.0, 0); NEAREST_EXAMPLES];
            let found = this.nearest_into(this.param(p), f64::INFINITY, &mut best);
            for (slot, &(_, e)) in nb.iter_mut().zip(&best[..found]) {
                *slot = e;
            }
            // Compiled for the CPU's vector instructions, chosen at run time.
            *local = pulp::Arch::new().dispatch(|| this.local(p, &best[..found], columns));
        };
        match columns.as_mut() {
            Some(columns) => neighbours
                .par_chunks_mut(NEAREST_EXAMPLES)
                .zip(locals.par_iter_mut())
                .zip(columns.par_chunks_mut(per))
                .enumerate()
                .for_each(|(p, ((nb, local), r))| each(p, nb, local, Some(r))),
            None => neighbours
                .par_chunks_mut(NEAREST_EXAMPLES)
                .zip(locals.par_iter_mut())
                .enumerate()
                .for_each(|(p, (nb, local))| each(p, nb, local, None)),
        }
        self.neighbours = neighbours;
        self.locals = locals;
        self.columns = columns;
    }

    /// Position `p`'s network on `chosen` (its neighbours, nearest first): its scales and, into
    /// `columns` where given, the first `chosen.len()` columns of its system's inverse. A count
    /// of 0 where it has too few neighbours or its system is singular.
    #[inline(always)]
    fn local(&self, p: usize, chosen: &[(f64, u32)], columns: Option<&mut [f64]>) -> Local {
        let none = Local::default();
        let n = chosen.len();
        if n < self.dim + 2 {
            return none;
        }
        let mut a = [0.0; MAX_SIZE * MAX_SIZE];
        let local = self.system(self.param(p), chosen, &mut a);
        let size = n + self.tail.terms(self.dim);
        let mut perm = [0_usize; MAX_SIZE];
        // Without columns, a query factors the same system again: it fails only where this
        // did, and refuses weights that are not finite, as the kept columns are refused here.
        if !factor_in_place(&mut a[..size * size], size, &mut perm[..size]) {
            return none;
        }
        let Some(columns) = columns else {
            return local;
        };
        // The solutions for the first `n` unit vectors, side by side.
        let columns = &mut columns[..size * NEAREST_EXAMPLES];
        columns.fill(0.0);
        for i in 0..n {
            columns[i * NEAREST_EXAMPLES + i] = 1.0;
        }
        solve_factored_columns(&a[..size * size], size, &perm[..size], columns);
        if crate::rbf::simd::all_finite(columns) {
            local
        } else {
            none
        }
    }

    /// Writes into `a` (row-major, its size `chosen.len()` plus the tail's terms) the system
    /// `[Φ + λI, P; Pᵀ, 0]` of the network on `chosen`, with parameters relative to `origin`
    /// and the tail's coordinates scaled by the farthest of them, and returns its scales.
    fn system(&self, origin: &[f64], chosen: &[(f64, u32)], a: &mut [f64]) -> Local {
        let n = chosen.len();
        let dim = self.dim;
        let terms = self.tail.terms(dim);
        let size = n + terms;
        let mut u = [[0.0; NEAREST_EXAMPLES]; MAX_DIM];
        for (i, &(_, e)) in chosen.iter().enumerate() {
            for (a, (p, q)) in self.param(e as usize).iter().zip(origin).enumerate() {
                u[a][i] = p - q;
            }
        }
        let scale = chosen
            .iter()
            .fold(0.0_f64, |m, &(d2, _)| m.max(d2))
            .sqrt()
            .max(f64::MIN_POSITIVE);
        for i in 0..n {
            let row = &mut a[i * size..i * size + n];
            row.fill(0.0);
            for axis in &u[..dim] {
                let ui = axis[i];
                for (r, &uj) in row.iter_mut().zip(&axis[..n]) {
                    *r += (ui - uj) * (ui - uj);
                }
            }
            self.kernel.phi_sq_in_place(row);
            row[i] += self.smoothing;
        }
        let kernel_size = (0..n)
            .flat_map(|i| a[i * size..i * size + n].iter())
            .fold(0.0_f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        for i in 0..n {
            for t in 0..terms {
                let p = if t == 0 { 1.0 } else { u[t - 1][i] / scale };
                a[i * size + n + t] = p * kernel_size;
                a[(n + t) * size + i] = p * kernel_size;
            }
        }
        for t in 0..terms {
            a[(n + t) * size + n..(n + t + 1) * size].fill(0.0);
        }
        Local {
            count: n as u8,
            scale,
            kernel_size,
        }
    }

    /// The parameter of the example at position `i` (cell order).
    #[inline]
    fn param(&self, i: usize) -> &[f64] {
        &self.params[i * self.dim..(i + 1) * self.dim]
    }

    /// Writes into `best` the positions of the examples nearest `x` (up to `best.len()` of
    /// them, nearest first, only the first of those with the same parameter), and returns how
    /// many — 0 when the nearest lies farther than `reach`.
    fn nearest_into(&self, x: &[f64], reach: f64, best: &mut [(f64, u32)]) -> usize {
        let dim = self.dim;
        let k = best.len();
        if k == 0 || x.len() != dim {
            return 0;
        }
        let mut q = [0_i64; MAX_DIM];
        for a in 0..dim {
            // Far outside the grid a cell index saturates; the rings still start there.
            q[a] = ((x[a] - self.lo[a]) / self.side).floor().clamp(-1e15, 1e15) as i64;
        }
        // The farthest ring with a cell of the grid in it.
        let last = (0..dim)
            .map(|a| q[a].abs().max((q[a] - self.counts[a] as i64 + 1).abs()))
            .max()
            .unwrap_or(0);
        // Rings nearer than the grid hold no cell.
        let first = (0..dim)
            .map(|a| (-q[a]).max(q[a] - self.counts[a] as i64 + 1).max(0))
            .max()
            .unwrap_or(0);
        let mut found = 0;
        let reach2 = reach * reach;
        let same = self.same2.sqrt();
        for r in first..=last {
            self.visit_ring(&q, r, |i| {
                let d2 = squared_distance(self.param(i), x);
                if found == k && d2 >= best[k - 1].0 {
                    return;
                }
                if found > 0 {
                    // Parameters within `same` of each other lie within `same` in distance
                    // from `x` too: only those near `d2` in the sorted list can repeat it.
                    let d = d2.sqrt();
                    let (lo, hi) = ((d - same).max(0.0), d + same);
                    let (lo2, hi2) = (lo * lo, hi * hi);
                    let from = best[..found].partition_point(|b| b.0 < lo2);
                    if best[from..found]
                        .iter()
                        .take_while(|b| b.0 <= hi2)
                        .any(|&(_, j)| {
                            squared_distance(self.param(j as usize), self.param(i)) <= self.same2
                        })
                    {
                        return;
                    }
                }
                let mut at = found.min(k - 1);
                while at > 0 && best[at - 1].0 > d2 {
                    best[at] = best[at - 1];
                    at -= 1;
                }
                best[at] = (d2, i as u32);
                found = (found + 1).min(k);
            });
            // Every example of a farther ring lies at least `r` cells' sides from `x`.
            let beyond = r as f64 * self.side;
            let beyond2 = beyond * beyond;
            if found == k && best[k - 1].0 <= beyond2 {
                break;
            }
            if beyond > reach && (found == 0 || best[0].0 > reach2) {
                return 0;
            }
        }
        if found == 0 || best[0].0 > reach2 {
            return 0;
        }
        found
    }

    /// Calls `f` with the position of every example in the cells at Chebyshev distance `r`
    /// from cell `q` (which may lie outside the grid), cell by cell in index order.
    fn visit_ring(&self, q: &[i64; MAX_DIM], r: i64, mut f: impl FnMut(usize)) {
        let dim = self.dim;
        let mut from = [0_i64; MAX_DIM];
        let mut to = [0_i64; MAX_DIM];
        for a in 0..MAX_DIM {
            if a < dim {
                from[a] = (q[a] - r).max(0);
                to[a] = (q[a] + r).min(self.counts[a] as i64 - 1);
                if from[a] > to[a] {
                    return;
                }
            }
        }
        let stride = [1, self.counts[0], self.counts[0] * self.counts[1]];
        let mut cell = |i: i64, j: i64, k: i64| {
            let index = i as usize * stride[0] + j as usize * stride[1] + k as usize * stride[2];
            for e in self.start[index]..self.start[index + 1] {
                f(e as usize);
            }
        };
        for k in from[2]..=to[2] {
            for j in from[1]..=to[1] {
                // Off the ring along the other axes, a row meets it at its two ends only.
                let inside = (dim < 2 || (j - q[1]).abs() < r) && (dim < 3 || (k - q[2]).abs() < r);
                if inside {
                    for i in [q[0] - r, q[0] + r] {
                        if (from[0]..=to[0]).contains(&i) && (r > 0 || i == q[0] - r) {
                            cell(i, j, k);
                        }
                    }
                } else {
                    for i in from[0]..=to[0] {
                        cell(i, j, k);
                    }
                }
            }
        }
    }

    /// The position of the example nearest `x`, if it lies within `reach` and its
    /// neighbourhood has a network.
    fn local_at(&self, x: &[f64], reach: f64) -> Option<usize> {
        let mut best = [(0.0, 0)];
        if self.nearest_into(x, reach, &mut best) == 0 {
            return None;
        }
        let p = best[0].1 as usize;
        (self.locals[p].count > 0).then_some(p)
    }

    /// Position `p`'s neighbours.
    fn neighbours_of(&self, p: usize) -> &[u32] {
        let from = p * NEAREST_EXAMPLES;
        &self.neighbours[from..from + usize::from(self.locals[p].count)]
    }

    /// The network on the neighbourhood of the example nearest `x`, evaluated at `x`, into
    /// `out` (one contour). Returns `false`, leaving `out` as scratch, when that example lies
    /// beyond `reach`, its neighbourhood has no network, or the contour is not finite.
    pub(crate) fn answer_into(&self, x: &[f64], reach: f64, out: &mut [f64]) -> bool {
        if out.len() != self.values || x.len() != self.dim {
            return false;
        }
        let Some(p) = self.local_at(x, reach) else {
            return false;
        };
        // Compiled for the CPU's vector instructions, chosen at run time.
        pulp::Arch::new().dispatch(Answer {
            near: self,
            p,
            x,
            out,
        })
    }

    #[inline(always)]
    fn answer_dispatched<S: pulp::Simd>(
        &self,
        simd: S,
        p: usize,
        x: &[f64],
        out: &mut [f64],
    ) -> bool {
        let mut w = [0.0; NEAREST_EXAMPLES];
        let neighbours = self.neighbours_of(p);
        let w = &mut w[..neighbours.len()];
        if !self.weights_dispatched(p, x, w) {
            return false;
        }
        let values = self.values;
        let rows = neighbours.iter().map(|&e| {
            let e = e as usize;
            &self.shapes[e * values..(e + 1) * values]
        });
        blend_rows_with(simd, w, rows, out);
        crate::rbf::simd::all_finite(out)
    }

    /// The blend [`Self::answer_into`] makes at `x`: the examples, by their index in the
    /// examples given to [`Self::new`], into `examples`, and their cardinal weights into
    /// `weights`. Returns `false`, with both empty, where it makes none.
    pub(crate) fn weights_into(
        &self,
        x: &[f64],
        reach: f64,
        examples: &mut Vec<usize>,
        weights: &mut Vec<f64>,
    ) -> bool {
        examples.clear();
        weights.clear();
        let Some(p) = self.local_at(x, reach) else {
            return false;
        };
        let neighbours = self.neighbours_of(p);
        weights.resize(neighbours.len(), 0.0);
        // Compiled for the CPU's vector instructions, chosen at run time.
        if !pulp::Arch::new().dispatch(|| self.weights_dispatched(p, x, weights)) {
            weights.clear();
            return false;
        }
        examples.extend(neighbours.iter().map(|&e| self.index[e as usize] as usize));
        true
    }

    /// The cardinal weights at `x` of position `p`'s network, into `weights` (one per
    /// neighbour): from its inverse's columns where kept, else from a solve of its system.
    #[inline(always)]
    fn weights_dispatched(&self, p: usize, x: &[f64], weights: &mut [f64]) -> bool {
        let local = self.locals[p];
        let neighbours = self.neighbours_of(p);
        let n = neighbours.len();
        let dim = self.dim;
        let terms = self.tail.terms(dim);
        let size = n + terms;
        // The right-hand side: the features at `x`, the kernel at each neighbour and the tail
        // (relative to the origin, scaled as its columns).
        let origin = self.param(p);
        let mut b = [0.0; MAX_SIZE];
        for (v, &e) in b.iter_mut().zip(neighbours) {
            *v = squared_distance(self.param(e as usize), x);
        }
        self.kernel.phi_sq_in_place(&mut b[..n]);
        if terms > 0 {
            b[n] = local.kernel_size;
            for a in 0..terms - 1 {
                b[n + 1 + a] = local.kernel_size * (x[a] - origin[a]) / local.scale;
            }
        }
        match &self.columns {
            Some(columns) => {
                // Each weight is the features times its column of the inverse.
                let per = NEAREST_EXAMPLES * self.stride();
                let columns = &columns[p * per..p * per + size * NEAREST_EXAMPLES];
                let mut w = [0.0; NEAREST_EXAMPLES];
                for (row, &v) in columns.chunks_exact(NEAREST_EXAMPLES).zip(&b[..size]) {
                    for (w, &r) in w.iter_mut().zip(row) {
                        *w += v * r;
                    }
                }
                weights.copy_from_slice(&w[..n]);
            }
            None => {
                // The system being symmetric, the solution for the features is the weights.
                let chosen: [(f64, u32); NEAREST_EXAMPLES] = std::array::from_fn(|i| {
                    let e = neighbours.get(i).copied().unwrap_or_default();
                    (squared_distance(self.param(e as usize), origin), e)
                });
                let mut a = [0.0; MAX_SIZE * MAX_SIZE];
                self.system(origin, &chosen[..n], &mut a);
                if !solve_in_place(&mut a[..size * size], &mut b[..size], size) {
                    return false;
                }
                weights.copy_from_slice(&b[..n]);
            }
        }
        crate::rbf::simd::all_finite(weights)
    }
}

/// [`NearestExamples::answer_into`] under `pulp`'s dispatch, every step inlined into it.
struct Answer<'a> {
    near: &'a NearestExamples,
    p: usize,
    x: &'a [f64],
    out: &'a mut [f64],
}

impl pulp::WithSimd for Answer<'_> {
    type Output = bool;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> bool {
        self.near.answer_dispatched(simd, self.p, self.x, self.out)
    }
}

/// Solves `a · w = b` (`a` row-major `size × size`, overwritten; `b` becomes `w`) by Gaussian
/// elimination with partial pivoting. `false` when a pivot falls below [`PIVOT_REL`] of the
/// largest entry, or the solution is not finite.
#[inline(always)]
fn solve_in_place(a: &mut [f64], b: &mut [f64], size: usize) -> bool {
    let mut perm = [0_usize; MAX_SIZE];
    if size > MAX_SIZE || !factor_in_place(a, size, &mut perm[..size]) {
        return false;
    }
    solve_factored(a, size, &perm[..size], b);
    crate::rbf::simd::all_finite(b)
}

/// Factors `a` (row-major `size × size`) in place into `L·U` of its rows permuted, by Gaussian
/// elimination with partial pivoting: `U` on and above the diagonal, `L`'s multipliers below
/// it (its unit diagonal implied), and in `perm[c]` the row swapped with row `c` at step `c`.
/// `false` when a pivot falls below [`PIVOT_REL`] of the largest entry.
#[inline(always)]
fn factor_in_place(a: &mut [f64], size: usize, perm: &mut [usize]) -> bool {
    let largest = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(largest.is_finite() && largest > 0.0) {
        return false;
    }
    let tiny = PIVOT_REL * largest;
    for c in 0..size {
        let (mut p, mut pivot) = (c, a[c * size + c].abs());
        for r in c + 1..size {
            let v = a[r * size + c].abs();
            if v > pivot {
                (p, pivot) = (r, v);
            }
        }
        if pivot.is_nan() || pivot <= tiny {
            return false;
        }
        perm[c] = p;
        if p != c {
            let (top, bottom) = a.split_at_mut(p * size);
            top[c * size..(c + 1) * size].swap_with_slice(&mut bottom[..size]);
        }
        let (upper, lower) = a.split_at_mut((c + 1) * size);
        let row = &upper[c * size + c..(c + 1) * size];
        let inverse = 1.0 / row[0];
        for below in lower.chunks_exact_mut(size) {
            let f = below[c] * inverse;
            below[c] = f;
            for (x, &y) in below[c + 1..].iter_mut().zip(&row[1..]) {
                *x -= f * y;
            }
        }
    }
    true
}

/// Solves `a · w = b` in place of `b`, given `a` and `perm` from [`factor_in_place`].
#[inline(always)]
fn solve_factored(a: &[f64], size: usize, perm: &[usize], b: &mut [f64]) {
    // The rows were swapped whole, multipliers too: `P·a = L·U` for all the swaps in order.
    for (c, &p) in perm.iter().enumerate().take(size) {
        b.swap(c, p);
    }
    for c in 0..size {
        let bc = b[c];
        for (r, br) in b.iter_mut().enumerate().take(size).skip(c + 1) {
            *br -= a[r * size + c] * bc;
        }
    }
    for c in (0..size).rev() {
        let row = &a[c * size..(c + 1) * size];
        let s: f64 = row[c + 1..]
            .iter()
            .zip(&b[c + 1..size])
            .map(|(x, y)| x * y)
            .sum();
        b[c] = (b[c] - s) / row[c];
    }
}

/// [`solve_factored`] for many right-hand sides at once: `x` holds them as its columns, row
/// `r` of every one in `x[r * NEAREST_EXAMPLES..][..NEAREST_EXAMPLES]`, and becomes the
/// solutions.
#[inline(always)]
fn solve_factored_columns(a: &[f64], size: usize, perm: &[usize], x: &mut [f64]) {
    const W: usize = NEAREST_EXAMPLES;
    for (c, &p) in perm.iter().enumerate().take(size) {
        if p != c {
            let (top, bottom) = x.split_at_mut(p * W);
            top[c * W..(c + 1) * W].swap_with_slice(&mut bottom[..W]);
        }
    }
    for c in 0..size {
        let (top, below) = x.split_at_mut((c + 1) * W);
        let xc = &top[c * W..];
        for (r, row) in below.chunks_exact_mut(W).take(size - c - 1).enumerate() {
            let l = a[(c + 1 + r) * size + c];
            for (v, &u) in row.iter_mut().zip(xc) {
                *v -= l * u;
            }
        }
    }
    for c in (0..size).rev() {
        let (top, below) = x.split_at_mut((c + 1) * W);
        let xc = &mut top[c * W..];
        for (k, row) in below.chunks_exact(W).take(size - c - 1).enumerate() {
            let u = a[c * size + c + 1 + k];
            for (v, &r) in xc.iter_mut().zip(row) {
                *v -= u * r;
            }
        }
        let inverse = 1.0 / a[c * size + c];
        for v in xc.iter_mut() {
            *v *= inverse;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::Example;
    use crate::rbf::Rbf;
    use glam::DVec2;

    /// Examples on a jittered lattice, each contour a function of its parameter.
    fn lattice(dim: usize, side: usize) -> ExampleSeq {
        let mut rng = crate::rng::SplitMix64::new(7);
        let total = side.pow(dim as u32);
        let examples = (0..total)
            .map(|mut i| {
                let param: Vec<f64> = (0..dim)
                    .map(|_| {
                        let c = i % side;
                        i /= side;
                        c as f64 + 0.3 * (rng.uniform() - 0.5)
                    })
                    .collect();
                let s: f64 = param.iter().sum();
                let shape = vec![DVec2::new(s.sin(), param[0]), DVec2::new(s * s, 1.0)];
                Example::new(param, shape)
            })
            .collect();
        ExampleSeq::new(examples).unwrap()
    }

    fn brute(examples: &ExampleSeq, x: &[f64], k: usize) -> Vec<f64> {
        let mut d: Vec<f64> = examples
            .examples()
            .iter()
            .map(|e| squared_distance(&e.param, x))
            .collect();
        d.sort_by(f64::total_cmp);
        d.truncate(k);
        d
    }

    #[test]
    fn the_grid_finds_the_nearest_examples_a_full_scan_finds() {
        for dim in [1, 2, 3] {
            let side = [200, 20, 7][dim - 1];
            let examples = lattice(dim, side);
            let near = NearestExamples::new(&examples, &RbfParams::default()).unwrap();
            let mut rng = crate::rng::SplitMix64::new(11);
            for _ in 0..200 {
                // Inside the lattice and up to a few cells beyond it.
                let x: Vec<f64> = (0..dim)
                    .map(|_| (rng.uniform() * 1.4 - 0.2) * side as f64)
                    .collect();
                let mut best = [(0.0, 0); NEAREST_EXAMPLES];
                let found = near.nearest_into(&x, f64::INFINITY, &mut best);
                let expected = brute(&examples, &x, NEAREST_EXAMPLES);
                assert_eq!(found, NEAREST_EXAMPLES, "dim {dim}, x {x:?}");
                for (got, want) in best.iter().zip(&expected) {
                    assert!((got.0 - want).abs() <= 1e-12 * want.max(1.0), "dim {dim}");
                }
            }
        }
    }

    #[test]
    fn a_query_beyond_reach_of_every_example_finds_none() {
        let examples = lattice(2, 10);
        let near = NearestExamples::new(&examples, &RbfParams::default()).unwrap();
        let mut best = [(0.0, 0); 8];
        assert_eq!(near.nearest_into(&[30.0, 4.0], 5.0, &mut best), 0);
        assert_eq!(near.nearest_into(&[12.0, 4.0], 5.0, &mut best), 8);
    }

    #[test]
    fn repeated_parameters_count_once() {
        let mut list: Vec<Example> = lattice(2, 6).examples().to_vec();
        let copies: Vec<Example> = list.iter().take(10).cloned().collect();
        list.extend(copies);
        let examples = ExampleSeq::new(list).unwrap();
        let near = NearestExamples::new(&examples, &RbfParams::default()).unwrap();
        let mut best = [(0.0, 0); NEAREST_EXAMPLES];
        let found = near.nearest_into(&[1.0, 1.0], f64::INFINITY, &mut best);
        assert_eq!(found, NEAREST_EXAMPLES);
        for (i, a) in best.iter().enumerate() {
            for b in &best[..i] {
                assert!(squared_distance(near.param(a.1 as usize), near.param(b.1 as usize)) > 0.0);
            }
        }
    }

    #[test]
    fn the_answer_is_the_network_fitted_on_the_nearest_examples_neighbourhood() {
        // In any units: the singularity test must not depend on them.
        for (dim, scale) in [(2, 1.0), (2, 1e-3), (2, 1e3), (3, 1.0), (3, 1e3)] {
            let examples = lattice(dim, [12, 5][dim - 2]);
            let examples = ExampleSeq::new(
                examples
                    .examples()
                    .iter()
                    .map(|e| {
                        let param = e.param.iter().map(|v| v * scale).collect();
                        Example::new(param, e.shape.clone())
                    })
                    .collect(),
            )
            .unwrap();
            for rbf in [
                RbfParams::default(),
                RbfParams::new(Kernel::Linear).with_tail(Tail::Affine),
                RbfParams::new(Kernel::Linear)
                    .with_tail(Tail::Affine)
                    .with_smoothing(0.01 * scale),
                RbfParams::new(Kernel::ThinPlate).with_tail(Tail::Affine),
                RbfParams::new(Kernel::Cubic).with_tail(Tail::Affine),
                RbfParams::new(Kernel::Gaussian {
                    epsilon: 0.7 / scale,
                })
                .with_tail(Tail::Constant),
            ] {
                // With every example's inverse columns kept, and with none (a solve a query).
                for cache in [CACHE_BYTES, 0] {
                    let near = NearestExamples::with_cache(&examples, &rbf, cache).unwrap();
                    assert_eq!(near.columns.is_some(), cache > 0);
                    for x in [[3.3, 4.1, 1.2], [0.2, 11.5, 0.4], [-1.0, 5.0, 2.5]] {
                        let x: Vec<f64> = x[..dim].iter().map(|v| v * scale).collect();
                        let mut got = vec![0.0; 4];
                        assert!(
                            near.answer_into(&x, f64::INFINITY, &mut got),
                            "{rbf:?} at {x:?}: refused"
                        );
                        let p = near.local_at(&x, f64::INFINITY).unwrap();
                        let neighbours = near.neighbours_of(p);
                        assert_eq!(neighbours.len(), NEAREST_EXAMPLES);
                        assert_eq!(neighbours[0] as usize, p);
                        let params: Vec<&[f64]> =
                            neighbours.iter().map(|&e| near.param(e as usize)).collect();
                        let values: Vec<&[f64]> = neighbours
                            .iter()
                            .map(|&e| &near.shapes[e as usize * 4..(e as usize + 1) * 4])
                            .collect();
                        let want = Rbf::fit(&rbf, &params, &values).unwrap().eval(&x).unwrap();
                        for (g, w) in got.iter().zip(&want) {
                            assert!(
                                (g - w).abs() <= 1e-6 * w.abs().max(1.0),
                                "{rbf:?} at {x:?}: {got:?} against {want:?}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_weights_blend_the_answer_from_the_examples_by_index() {
        let examples = lattice(2, 12);
        let near = NearestExamples::new(&examples, &RbfParams::default()).unwrap();
        let solved = NearestExamples::with_cache(&examples, &RbfParams::default(), 0).unwrap();
        let (mut chosen, mut weights) = (vec![7], Vec::new());
        let (mut again, mut solved_weights) = (Vec::new(), Vec::new());
        for x in [[3.3, 4.1], [0.2, 11.5], [-1.0, 5.0]] {
            assert!(near.weights_into(&x, f64::INFINITY, &mut chosen, &mut weights));
            assert_eq!(chosen.len(), NEAREST_EXAMPLES);
            assert!(solved.weights_into(&x, f64::INFINITY, &mut again, &mut solved_weights));
            assert_eq!(chosen, again);
            let mut blend = vec![0.0; 4];
            for ((&e, &w), &v) in chosen.iter().zip(&weights).zip(&solved_weights) {
                assert!((w - v).abs() <= 1e-9, "{w} against {v}");
                let y: &[f64] = bytemuck::cast_slice(examples.examples()[e].shape.as_slice());
                for (b, y) in blend.iter_mut().zip(y) {
                    *b += w * y;
                }
            }
            let mut got = vec![0.0; 4];
            assert!(near.answer_into(&x, f64::INFINITY, &mut got));
            for (g, b) in got.iter().zip(&blend) {
                assert!((g - b).abs() <= 1e-9, "{got:?} against {blend:?}");
            }
        }
        // Beyond reach: no blend, and the buffers say so.
        assert!(!near.weights_into(&[40.0, 4.0], 5.0, &mut chosen, &mut weights));
        assert!(chosen.is_empty() && weights.is_empty());
    }

    #[test]
    fn at_an_example_the_answer_is_its_contour() {
        let examples = lattice(3, 5);
        let near = NearestExamples::new(&examples, &RbfParams::default()).unwrap();
        let e = &examples.examples()[37];
        let mut got = vec![0.0; 4];
        assert!(near.answer_into(&e.param, 1.0, &mut got));
        let want: &[f64] = bytemuck::cast_slice(e.shape.as_slice());
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-9, "{got:?} against {want:?}");
        }
    }

    #[test]
    fn examples_in_one_line_have_no_affine_network() {
        let examples: Vec<Example> = (0..40)
            .map(|i| {
                let t = f64::from(i);
                Example::new(vec![t, 2.0 * t], vec![DVec2::new(t, 0.0)])
            })
            .collect();
        let examples = ExampleSeq::new(examples).unwrap();
        let affine = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let mut out = vec![0.0; 2];
        for cache in [CACHE_BYTES, 0] {
            let near = NearestExamples::with_cache(&examples, &affine, cache).unwrap();
            assert!(!near.answer_into(&[3.0, 6.5], f64::INFINITY, &mut out));
            // Without a tail the same examples interpolate.
            let near =
                NearestExamples::with_cache(&examples, &RbfParams::default(), cache).unwrap();
            assert!(near.answer_into(&[3.0, 6.5], f64::INFINITY, &mut out));
        }
    }

    #[test]
    fn parameters_at_the_ends_of_the_floats_build_a_grid_or_none() {
        let mut built = 0;
        for (a, b) in [
            (-f64::MAX, f64::MAX),
            (0.0, 1e-300),
            (-1e300, 1e300),
            (1e12, 1e12 + 1.0),
        ] {
            let examples: Vec<Example> = (0..40)
                .map(|i| {
                    let t = f64::from(i) / 39.0;
                    let v = a + t * (b - a) * 0.999;
                    Example::new(vec![v, a * t + b * (1.0 - t)], vec![DVec2::new(t, 0.0)])
                })
                .collect();
            let Ok(examples) = ExampleSeq::new(examples) else {
                continue;
            };
            if let Some(near) = NearestExamples::new(&examples, &RbfParams::default()) {
                let mut best = [(0.0, 0); 8];
                let x = examples.examples()[3].param.clone();
                assert!(
                    near.nearest_into(&x, f64::INFINITY, &mut best) > 0,
                    "{a}, {b}"
                );
                assert_eq!(near.nearest_into(&[1e15, -1e15], 1.0, &mut best), 0);
                built += 1;
            }
        }
        // The tiny and the offset boxes; `ExampleSeq` refuses parameters as large as the
        // others, whose extents would overflow.
        assert_eq!(built, 2);
    }

    #[test]
    fn too_few_examples_or_too_many_dimensions_have_no_grid() {
        let one = |dim: usize, n: usize| {
            let examples: Vec<Example> = (0..n)
                .map(|i| Example::new(vec![i as f64; dim], vec![DVec2::ZERO]))
                .collect();
            NearestExamples::new(&ExampleSeq::new(examples).unwrap(), &RbfParams::default())
        };
        assert!(one(2, 3).is_none());
        assert!(one(4, 50).is_none());
        assert!(one(2, 4).is_some());
    }
}
