//! The augmented system `[[Φ + λI, P], [Pᵀ, 0]] [C; A] = [D; 0]`: a direct factorisation (LU
//! for small systems; for large ones a Cholesky factorisation on the tail's null space where
//! the kernel makes the system definite there, faer's LBLᵀ otherwise: the system is symmetric)
//! with a condition estimate, checked by its residual and refined where the estimate is large,
//! and a pseudo-inverse where the factorisation fails or its residual is too large ([`solve`]).

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::lblt;
use faer::perm::Perm;
use faer::{Conj, Mat, MatMut, MatRef, Par, Side};
use pulp::{Arch, Simd, WithSimd};

use super::basis::Basis;
use super::error::RbfError;
use super::kernel::{Kernel, Tail};
use super::params::{SolveMethod, Solver, ValidRbfParams};
use super::projected::Projected;
use super::simd::{all_finite, dot_with, lu_solve_rows};

/// Systems up to this size use the allocation-light, single-threaded LU below; larger ones
/// the projected Cholesky factorisation or faer's blocked LBLᵀ.
const SMALL: usize = 160;

/// A factorisation of the system matrix, kept for solves against new right-hand sides.
#[derive(Debug, Clone)]
pub(crate) enum Factor {
    /// Packed row-major LU (unit-lower L below the diagonal, U on and above) with row order
    /// `perm` (row `i` of `LU` is row `perm[i]` of the matrix).
    SmallLu { lu: Vec<f64>, perm: Vec<usize> },
    /// faer's LBLᵀ with Bunch–Kaufman pivoting of the symmetric system: half the work of an
    /// LU. `l` is unit lower triangular, `diag` and `subdiag` the block-diagonal `B`.
    Lblt {
        l: Mat<f64>,
        diag: Diag<f64>,
        subdiag: Diag<f64>,
        perm: Perm<usize>,
    },
    /// Cholesky factorisation on the tail's null space (see [`Projected`]).
    Projected(Box<Projected>),
    /// Row-major symmetric pseudo-inverse.
    Pinv { inv: Vec<f64> },
}

/// A solved system.
#[derive(Debug, Clone)]
pub(crate) struct Solution {
    /// Row-major `(n + q) × m` coefficients.
    pub(crate) coeffs: Vec<f64>,
    pub(crate) factor: Factor,
    pub(crate) condition: f64,
}

/// The row-major system matrix.
fn system_matrix(basis: &Basis, smoothing: f64) -> Vec<f64> {
    let (n, q, size) = (basis.n(), basis.q(), basis.size());
    let kernel = basis.kernel();
    let mut a = vec![0.0; size * size];
    let mut poly = vec![0.0; q];
    for i in 0..n {
        let xi = basis.centre(i);
        for j in 0..i {
            let xj = basis.centre(j);
            let r2: f64 = xi.iter().zip(xj).map(|(a, b)| (a - b) * (a - b)).sum();
            let v = kernel.phi_sq(r2);
            a[i * size + j] = v;
            a[j * size + i] = v;
        }
        a[i * size + i] = kernel.phi_sq(0.0) + smoothing;
        basis.poly_into(xi, &mut poly);
        for (k, &p) in poly.iter().enumerate() {
            a[i * size + n + k] = p;
            a[(n + k) * size + i] = p;
        }
    }
    a
}

/// Largest absolute row sum (= column sum: the matrix is symmetric). Four rows are summed
/// at once, in four independent chains (each row in its own order, as one at a time would).
fn norm1(a: &[f64], size: usize) -> f64 {
    let row_sum = |r: &[f64]| r.iter().map(|v| v.abs()).sum::<f64>();
    let mut quads = a.chunks_exact(4 * size);
    let mut best = 0.0_f64;
    for quad in quads.by_ref() {
        let (r0, rest) = quad.split_at(size);
        let (r1, rest) = rest.split_at(size);
        let (r2, r3) = rest.split_at(size);
        let mut sums = [0.0_f64; 4];
        for (((&v0, &v1), &v2), &v3) in r0.iter().zip(r1).zip(r2).zip(r3) {
            sums[0] += v0.abs();
            sums[1] += v1.abs();
            sums[2] += v2.abs();
            sums[3] += v3.abs();
        }
        best = sums.into_iter().fold(best, f64::max);
    }
    quads
        .remainder()
        .chunks_exact(size)
        .map(row_sum)
        .fold(best, f64::max)
}

/// Refinement steps at most after an ill-conditioned direct solve.
const MAX_REFINEMENTS: usize = 3;

/// The largest residual of the kernel rows (the misfit at the centres, of the smoothed
/// equations when there is smoothing), relative to the largest value, for which an
/// ill-conditioned direct solve is kept. A backward-stable solve leaves a residual of rounding's
/// order times the coefficients' size, so one this large means coefficients near the reciprocal
/// of the machine precision: a system singular to working precision for these values, such as
/// repeated centres with different values, where the pseudo-inverse's least-squares answer is
/// the better one.
const MAX_MISFIT: f64 = 1e-6;

/// Solves the system for right-hand side `rhs` (row-major `(n + q) × m`, tail rows zero).
///
/// With [`SolveMethod::Auto`], the direct factorisation ([`small_lu`] up to [`SMALL`]
/// unknowns, [`solve_large`] above) is kept
///
/// * when its condition estimate is at most `0.1 / tolerance`: the pseudo-inverse would then
///   discard no eigenvalue, and would give the same answer to rounding;
/// * above that estimate, when the solve is backward stable for these values: the residual of
///   the kernel rows, after up to [`MAX_REFINEMENTS`] steps of iterative refinement (each kept
///   only while it halves that residual), at most [`MAX_MISFIT`] of the largest value. LU with
///   partial pivoting (scipy's solver) stays accurate where the condition number of a smoothed,
///   badly scaled or flat-kernel system is large but the interpolant is not sensitive to it,
///   which a truncated pseudo-inverse is not.
///
/// The pseudo-inverse runs where the factorisation fails (a zero or non-finite pivot, as with
/// repeated centres), its coefficients are not finite, or its residual exceeds that bound.
pub(crate) fn solve(
    basis: &Basis,
    params: &ValidRbfParams,
    rhs: Vec<f64>,
    m: usize,
) -> Result<Solution, RbfError> {
    let size = basis.size();
    if params.method() != SolveMethod::Auto {
        let a = system_matrix(basis, params.smoothing());
        // Kernel values that overflow (a huge shape parameter) leave nothing to factor.
        if !all_finite(&a) {
            return Err(RbfError::NonFiniteFit);
        }
        return pseudo_inverse(&a, size, params.tolerance(), &rhs, m);
    }
    let direct = if size > SMALL {
        solve_large(basis, params, &rhs, m)?
    } else {
        solve_small(basis, params, &rhs, m)?
    };
    // The factorisation overwrote the matrix: what follows has it built again (the same
    // numbers), which costs less than a copy kept on every fit for the few that need it.
    let Some(solution) = direct else {
        return pseudo_inverse(
            &system_matrix(basis, params.smoothing()),
            size,
            params.tolerance(),
            &rhs,
            m,
        );
    };
    if solution.condition <= 0.1 / params.tolerance() {
        return Ok(solution);
    }
    let a = system_matrix(basis, params.smoothing());
    match refine(&a, solution, &rhs, basis.n(), m) {
        Some(solution) => Ok(solution),
        None => pseudo_inverse(&a, size, params.tolerance(), &rhs, m),
    }
}

/// The direct path of a system up to [`SMALL`] unknowns: our LU, its condition estimate and
/// the solve. `None` when the LU meets a zero or non-finite pivot or the coefficients are not
/// finite; `Err` when the kernel values are not finite.
fn solve_small(
    basis: &Basis,
    params: &ValidRbfParams,
    rhs: &[f64],
    m: usize,
) -> Result<Option<Solution>, RbfError> {
    let size = basis.size();
    let a = system_matrix(basis, params.smoothing());
    // Kernel values that overflow (a huge shape parameter) leave nothing to factor.
    if !all_finite(&a) {
        return Err(RbfError::NonFiniteFit);
    }
    let norm = norm1(&a, size);
    let Some(factor) = small_lu(a, size) else {
        return Ok(None);
    };
    let condition = norm * inverse_norm1_estimate(&factor, size);
    let coeffs = factor.solve_rows_to_vec(rhs, size, m);
    Ok(all_finite(&coeffs).then_some(Solution {
        coeffs,
        factor,
        condition,
    }))
}

/// Iterative refinement of a direct solution against the system matrix `a` (row-major):
/// `x ← x + A⁻¹ (b − A x)` with the kept factorisation, each step kept while it halves the
/// largest residual of the first `n` (kernel) rows, at most [`MAX_REFINEMENTS`] of them. The
/// solution, if that residual ends at most [`MAX_MISFIT`] of the largest value; `None`
/// otherwise.
fn refine(a: &[f64], mut solution: Solution, rhs: &[f64], n: usize, m: usize) -> Option<Solution> {
    let size = rhs.len() / m;
    let largest = rhs[..n * m].iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    let mut residual = vec![0.0; size * m];
    let mut misfit = residual_into(a, size, &solution.coeffs, rhs, &mut residual, n);
    let mut candidate = vec![0.0; size * m];
    let mut next = vec![0.0; size * m];
    for _ in 0..MAX_REFINEMENTS {
        // Nothing to refine (or a NaN, which the bound below refuses).
        if misfit.is_nan() || misfit <= 0.0 {
            break;
        }
        solution.factor.solve_rows_split(&mut residual, size, m);
        for ((c, x), d) in candidate.iter_mut().zip(&solution.coeffs).zip(&residual) {
            *c = x + d;
        }
        let refined = residual_into(a, size, &candidate, rhs, &mut next, n);
        if refined.is_nan() || refined >= misfit || !all_finite(&candidate) {
            break;
        }
        std::mem::swap(&mut solution.coeffs, &mut candidate);
        std::mem::swap(&mut residual, &mut next);
        let halved = refined <= 0.5 * misfit;
        misfit = refined;
        if !halved {
            break;
        }
    }
    (misfit <= MAX_MISFIT * largest).then_some(solution)
}

/// `residual = b − A x` for the row-major `a` (`size × size`), `x` and `b` (`size × m`), on one
/// thread (the same bits on any thread count); returns the largest magnitude over its first
/// `n` rows (NaN propagates as not finite: the caller's comparisons fail on it).
fn residual_into(
    a: &[f64],
    size: usize,
    x: &[f64],
    b: &[f64],
    residual: &mut [f64],
    n: usize,
) -> f64 {
    let m = b.len() / size;
    residual.copy_from_slice(b);
    faer::linalg::matmul::matmul(
        MatMut::from_row_major_slice_mut(residual, size, m),
        faer::Accum::Add,
        MatRef::from_row_major_slice(a, size, size),
        MatRef::from_row_major_slice(x, size, m),
        -1.0,
        Par::Seq,
    );
    residual[..n * m]
        .iter()
        .try_fold(0.0_f64, |s, v| v.is_finite().then(|| s.max(v.abs())))
        .unwrap_or(f64::NAN)
}

/// The fast path of a system larger than [`SMALL`]: the lower triangle built in faer's
/// column-major order on every rayon thread (no row-major copy: the pseudo-inverse builds its
/// own if it is needed), LBLᵀ, then the condition estimate and the solve at once, the solve in
/// two halves of the right-hand side. `None` when the factorisation fails or the coefficients
/// are not finite; `Err` when the kernel values are not finite.
fn solve_large(
    basis: &Basis,
    params: &ValidRbfParams,
    rhs: &[f64],
    m: usize,
) -> Result<Option<Solution>, RbfError> {
    let size = basis.size();
    let l = lower_system(basis, params.smoothing());
    let norm = lower_norm1(&l);
    if !norm.is_finite() {
        return Err(RbfError::NonFiniteFit);
    }
    let factor = if definite_on_tail(basis.kernel(), basis.tail()) {
        match Projected::factor(l, basis.n(), basis.q()) {
            Some(projected) => Some(Factor::Projected(Box::new(projected))),
            // A non-positive pivot (repeated centres) leaves the system to LBLᵀ, built again.
            None => lblt_in_place(lower_system(basis, params.smoothing()), size),
        }
    } else {
        lblt_in_place(l, size)
    };
    let Some(factor) = factor else {
        return Ok(None);
    };
    let (condition, coeffs) = rayon::join(
        || norm * inverse_norm1_estimate(&factor, size),
        || {
            let mut coeffs = rhs.to_vec();
            factor.solve_rows_split(&mut coeffs, size, m);
            coeffs
        },
    );
    Ok(all_finite(&coeffs).then_some(Solution {
        coeffs,
        factor,
        condition,
    }))
}

/// The 1-norm (largest column sum) of the symmetric matrix whose lower triangle `l` holds; not
/// finite when an entry is not. Column `j` adds its entries below the diagonal to the sums of
/// their rows' columns, and their sum to its own, in eight lanes so that both loops vectorise.
fn lower_norm1(l: &Mat<f64>) -> f64 {
    let size = l.nrows();
    let mut sums = vec![0.0; size];
    for j in 0..size {
        let column = l.col(j);
        let column = &column
            .try_as_col_major()
            .expect("a column of a Mat")
            .as_slice()[j..];
        let (diagonal, below) = column.split_first().expect("row j is in the column");
        let mut lanes = [0.0; 8];
        let mut rest = below.chunks_exact(8);
        let mut targets = sums[j + 1..].chunks_exact_mut(8);
        for (chunk, target) in (&mut rest).zip(&mut targets) {
            for ((lane, t), v) in lanes.iter_mut().zip(target).zip(chunk) {
                *lane += v.abs();
                *t += v.abs();
            }
        }
        let mut own = diagonal.abs() + lanes.iter().sum::<f64>();
        for (t, v) in targets.into_remainder().iter_mut().zip(rest.remainder()) {
            own += v.abs();
            *t += v.abs();
        }
        sums[j] += own;
    }
    sums.iter()
        .try_fold(0.0_f64, |max, &s| s.is_finite().then(|| max.max(s)))
        .unwrap_or(f64::INFINITY)
}

/// Whether `kernel` is conditionally positive definite of an order that `tail` covers (its
/// minimum tail or more), so that the system is definite on the tail's null space.
fn definite_on_tail(kernel: Kernel, tail: Tail) -> bool {
    let degree = |t: Tail| match t {
        Tail::None => 0,
        Tail::Constant => 1,
        Tail::Affine => 2,
    };
    degree(tail) >= degree(kernel.minimum_tail())
}

/// The lower triangle (diagonal included) of the system matrix, column-major; the strict
/// upper triangle is zero. Each entry is computed as [`system_matrix`] computes it.
fn lower_system(basis: &Basis, smoothing: f64) -> Mat<f64> {
    use rayon::prelude::*;
    let (n, q, size) = (basis.n(), basis.q(), basis.size());
    let kernel = basis.kernel();
    let mut l = Mat::<f64>::zeros(size, size);
    l.as_mut()
        .par_col_iter_mut()
        .enumerate()
        .take(n)
        .for_each(|(j, column)| {
            let column = column
                .try_as_col_major_mut()
                .expect("a column of a Mat")
                .as_slice_mut();
            column[j] = kernel.phi_sq(0.0) + smoothing;
            basis.radial_below_into(j, &mut column[j + 1..n]);
            basis.poly_into(basis.centre(j), &mut column[n..n + q]);
        });
    l
}

/// In-place LU with partial pivoting; `None` on a zero or non-finite pivot.
fn small_lu(mut a: Vec<f64>, size: usize) -> Option<Factor> {
    let mut perm: Vec<usize> = (0..size).collect();
    // Compiled for the CPU's widest vectors: the row updates (most of the work) vectorise.
    // They stay a multiply and a subtraction, so the factors do not depend on the CPU.
    let factored = Arch::new().dispatch(SmallLu {
        a: &mut a,
        perm: &mut perm,
        size,
    });
    factored.then_some(Factor::SmallLu { lu: a, perm })
}

/// [`small_lu`]'s elimination, for `pulp`'s dispatch: `false` on a zero or non-finite pivot.
struct SmallLu<'a> {
    a: &'a mut [f64],
    perm: &'a mut [usize],
    size: usize,
}

impl WithSimd for SmallLu<'_> {
    type Output = bool;

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> bool {
        let Self { a, perm, size } = self;
        lu_in_place(a, perm, size)
    }
}

/// Partial pivoting at column `k`: swaps the row with the largest `|a[i][k]|`, `i ≥ k` (the
/// first of equals), into row `k` and records it in `perm`. False when that pivot is 0 or not
/// finite.
#[inline(always)]
fn pivot_in(a: &mut [f64], perm: &mut [usize], size: usize, k: usize) -> bool {
    let mut p = k;
    let mut best = a[k * size + k].abs();
    for i in k + 1..size {
        let v = a[i * size + k].abs();
        if v > best {
            best = v;
            p = i;
        }
    }
    if !(best > 0.0 && best.is_finite()) {
        return false;
    }
    if p != k {
        for j in 0..size {
            a.swap(k * size + j, p * size + j);
        }
        perm.swap(k, p);
    }
    true
}

/// Columns eliminated together by [`lu_in_place`].
const PANEL: usize = 4;

/// Right-looking LU with partial pivoting, [`PANEL`] columns at a time: the panel is
/// eliminated, then the rows of `U` beside it, then the trailing rows take the panel's four
/// updates in one pass (a quarter of the loads and stores of one column at a time). Every
/// element takes the same updates in the same order as column-at-a-time elimination, each a
/// multiply and a subtraction, so the factors are the same, bit for bit.
#[inline(always)]
fn lu_in_place(a: &mut [f64], perm: &mut [usize], size: usize) -> bool {
    let mut k0 = 0;
    while k0 < size {
        let end = (k0 + PANEL).min(size);
        for k in k0..end {
            if !pivot_in(a, perm, size, k) {
                return false;
            }
            let (top, bottom) = a.split_at_mut((k + 1) * size);
            let row_k = &top[k * size..];
            let pivot = row_k[k];
            for row in bottom.chunks_exact_mut(size) {
                let l = row[k] / pivot;
                row[k] = l;
                if l != 0.0 {
                    for (x, &u) in row[k + 1..end].iter_mut().zip(&row_k[k + 1..end]) {
                        *x -= l * u;
                    }
                }
            }
        }
        if end == size {
            break;
        }
        // The panel's rows of U, right of the panel.
        for r in k0 + 1..end {
            let (top, rest) = a.split_at_mut(r * size);
            let row = &mut rest[..size];
            for k in k0..r {
                let l = row[k];
                if l != 0.0 {
                    for (x, &u) in row[end..]
                        .iter_mut()
                        .zip(&top[k * size + end..(k + 1) * size])
                    {
                        *x -= l * u;
                    }
                }
            }
        }
        // The trailing rows, written out for a whole panel (`end < size` means
        // `end = k0 + PANEL`, and `PANEL` is 4).
        let (top, bottom) = a.split_at_mut(end * size);
        let u = |k: usize| &top[k * size + end..(k + 1) * size];
        let (u0, u1, u2, u3) = (u(k0), u(k0 + 1), u(k0 + 2), u(k0 + 3));
        for row in bottom.chunks_exact_mut(size) {
            let l = [row[k0], row[k0 + 1], row[k0 + 2], row[k0 + 3]];
            let trailing = &mut row[end..];
            if l.iter().all(|&v| v != 0.0) {
                for ((((x, &a0), &a1), &a2), &a3) in
                    trailing.iter_mut().zip(u0).zip(u1).zip(u2).zip(u3)
                {
                    *x = *x - l[0] * a0 - l[1] * a1 - l[2] * a2 - l[3] * a3;
                }
            } else {
                for (&lk, uk) in l.iter().zip([u0, u1, u2, u3]) {
                    if lk != 0.0 {
                        for (x, &v) in trailing.iter_mut().zip(uk) {
                            *x -= lk * v;
                        }
                    }
                }
            }
        }
        k0 = end;
    }
    true
}

/// The factorisation and its solves run on one thread. Measured on 2 cores
/// (`cargo bench -p exsets-core --bench rbf`, N = 250 / 1,000 / 4,000, m = 128): faer's
/// parallel LBLᵀ took 2.9 ms / 43 ms / 1.28 s against 1.6 ms / 30 ms / 1.16 s on one thread,
/// the synchronisation costing more than the second core gives back.
const PAR: Par = Par::Seq;

/// The LBLᵀ factorisation (Bunch–Kaufman) of the symmetric row-major `a`, in faer's column
/// major order (the same numbers, `a` being symmetric). A singular system is left for the
/// condition estimate and the solve's finiteness check to refuse.
#[cfg(test)]
fn faer_lblt(a: &[f64], size: usize) -> Option<Factor> {
    let mut l = Mat::<f64>::zeros(size, size);
    l.copy_from_triangular_lower(MatRef::from_column_major_slice(a, size, size));
    lblt_in_place(l, size)
}

/// [`faer_lblt`] of the symmetric matrix whose lower triangle `l` holds, overwriting it.
fn lblt_in_place(mut l: Mat<f64>, size: usize) -> Option<Factor> {
    let mut subdiag = Diag::<f64>::zeros(size);
    let mut forward = vec![0usize; size];
    let mut inverse = vec![0usize; size];
    let mut mem = MemBuffer::new(lblt::factor::cholesky_in_place_scratch::<usize, f64>(
        size,
        PAR,
        Default::default(),
    ));
    lblt::factor::cholesky_in_place(
        l.as_mut(),
        subdiag.as_mut(),
        &mut forward,
        &mut inverse,
        PAR,
        MemStack::new(&mut mem),
        Default::default(),
    );
    let mut diag = Diag::<f64>::zeros(size);
    diag.as_mut()
        .column_vector_mut()
        .copy_from(l.diagonal().column_vector());
    if !diag
        .column_vector()
        .iter()
        .chain(subdiag.column_vector().iter())
        .all(|v| v.is_finite())
    {
        return None;
    }
    for j in 0..size {
        l[(j, j)] = 1.0;
        for i in 0..j {
            l[(i, j)] = 0.0;
        }
    }
    let perm = Perm::new_checked(forward.into_boxed_slice(), inverse.into_boxed_slice(), size);
    Some(Factor::Lblt {
        l,
        diag,
        subdiag,
        perm,
    })
}

/// Solves `A X = B` in place for the columns of `x`, `A` given by its LBLᵀ factors.
fn lblt_solve_in_place(
    l: &Mat<f64>,
    diag: &Diag<f64>,
    subdiag: &Diag<f64>,
    perm: &Perm<usize>,
    x: MatMut<'_, f64>,
) {
    let mut mem = MemBuffer::new(lblt::solve::solve_in_place_scratch::<usize, f64>(
        l.nrows(),
        x.ncols(),
        PAR,
    ));
    lblt::solve::solve_in_place_with_conj(
        l.as_ref(),
        diag.as_ref(),
        subdiag.as_ref(),
        Conj::No,
        perm.as_ref(),
        x,
        PAR,
        MemStack::new(&mut mem),
    );
}

/// Copies `x` into the row-major `b` of its shape.
fn copy_to_rows(x: &Mat<f64>, b: &mut [f64]) {
    let m = x.ncols();
    for i in 0..x.nrows() {
        for j in 0..m {
            b[i * m + j] = x[(i, j)];
        }
    }
}

impl Factor {
    /// The solver this factorisation stands for.
    pub(crate) fn solver(&self) -> Solver {
        match self {
            Self::SmallLu { .. } => Solver::Lu,
            Self::Lblt { .. } => Solver::Lblt,
            Self::Projected(_) => Solver::ProjectedCholesky,
            Self::Pinv { .. } => Solver::PseudoInverse,
        }
    }

    /// `A⁻¹ B` for `B` row-major `size × m`, into a new buffer.
    pub(crate) fn solve_rows_to_vec(&self, b: &[f64], size: usize, m: usize) -> Vec<f64> {
        match self {
            Self::SmallLu { lu, perm } => small_lu_solve(lu, perm, b, size, m),
            Self::Lblt { .. } | Self::Projected(_) | Self::Pinv { .. } => {
                let mut x = b.to_vec();
                self.solve_rows(&mut x, size, m);
                x
            }
        }
    }

    /// Solves `A X = B` in place, `B` row-major `size × m`.
    pub(crate) fn solve_rows(&self, b: &mut [f64], size: usize, m: usize) {
        match self {
            Self::SmallLu { lu, perm } => {
                let x = small_lu_solve(lu, perm, b, size, m);
                b.copy_from_slice(&x);
            }
            Self::Lblt { .. } | Self::Projected(_) => {
                let mut x = Mat::from_fn(size, m, |i, j| b[i * m + j]);
                self.solve_columns(x.as_mut());
                copy_to_rows(&x, b);
            }
            Self::Pinv { inv } => {
                let x = b.to_vec();
                matmul_rows(inv, &x, b, size, size, m);
            }
        }
    }

    /// Solves `A X = B` in place for the columns of `x`, with faer's factorisations; the
    /// others through their row-major solve.
    fn solve_columns(&self, mut x: MatMut<'_, f64>) {
        match self {
            Self::Lblt {
                l,
                diag,
                subdiag,
                perm,
            } => lblt_solve_in_place(l, diag, subdiag, perm, x),
            Self::Projected(projected) => projected.solve_in_place(x),
            Self::SmallLu { .. } | Self::Pinv { .. } => {
                let (size, m) = (x.nrows(), x.ncols());
                let mut b: Vec<f64> = (0..size * m).map(|k| x[(k / m, k % m)]).collect();
                self.solve_rows(&mut b, size, m);
                x.copy_from(MatRef::from_row_major_slice(&b, size, m));
            }
        }
    }

    /// [`Factor::solve_rows`] in two halves of the columns of `b`, on two rayon threads when
    /// there are. The halves are fixed, so the result does not depend on the thread count.
    pub(crate) fn solve_rows_split(&self, b: &mut [f64], size: usize, m: usize) {
        if matches!(self, Self::SmallLu { .. } | Self::Pinv { .. }) {
            self.solve_rows(b, size, m);
            return;
        }
        let mut x = Mat::from_fn(size, m, |i, j| b[i * m + j]);
        let (left, right) = x.as_mut().split_at_col_mut(m / 2);
        rayon::join(|| self.solve_columns(left), || self.solve_columns(right));
        copy_to_rows(&x, b);
    }

    /// Solves `A x = b` for one vector in place.
    pub(crate) fn solve_vec(&self, b: &mut [f64]) {
        let size = b.len();
        match self {
            Self::SmallLu { lu, perm } => Arch::new().dispatch(LuSolveVec { lu, perm, b }),
            Self::Lblt { .. } | Self::Projected(_) | Self::Pinv { .. } => {
                self.solve_rows(b, size, 1);
            }
        }
    }
}

/// [`Factor::solve_vec`] with the packed LU of [`Factor::SmallLu`], for `pulp`'s dispatch.
struct LuSolveVec<'a> {
    lu: &'a [f64],
    perm: &'a [usize],
    b: &'a mut [f64],
}

impl WithSimd for LuSolveVec<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let Self { lu, perm, b } = self;
        let size = b.len();
        let mut x: Vec<f64> = perm.iter().map(|&p| b[p]).collect();
        for i in 0..size {
            let s = dot_with(simd, &lu[i * size..i * size + i], &x[..i]);
            x[i] -= s;
        }
        for i in (0..size).rev() {
            let s = dot_with(simd, &lu[i * size + i + 1..(i + 1) * size], &x[i + 1..]);
            x[i] = (x[i] - s) / lu[i * size + i];
        }
        b.copy_from_slice(&x);
    }
}

/// Forward and back substitution with the packed LU of [`Factor::SmallLu`]: `A⁻¹ B`, `B`
/// row-major `size × m`.
fn small_lu_solve(lu: &[f64], perm: &[usize], b: &[f64], size: usize, m: usize) -> Vec<f64> {
    let mut x = vec![0.0; size * m];
    for (row, &p) in x.chunks_exact_mut(m).zip(perm) {
        row.copy_from_slice(&b[p * m..(p + 1) * m]);
    }
    lu_solve_rows(lu, &mut x, size, m);
    x
}

/// `out = a · b`, all row-major: `a` is `r × k`, `b` is `k × c`.
fn matmul_rows(a: &[f64], b: &[f64], out: &mut [f64], r: usize, k: usize, c: usize) {
    let par = if r * k * c > 1 << 22 {
        Par::rayon(0)
    } else {
        Par::Seq
    };
    faer::linalg::matmul::matmul(
        MatMut::from_row_major_slice_mut(out, r, c),
        faer::Accum::Replace,
        MatRef::from_row_major_slice(a, r, k),
        MatRef::from_row_major_slice(b, k, c),
        1.0,
        par,
    );
}

/// Hager–Higham estimate of `‖A⁻¹‖₁` (LAPACK's `dlacon`, using `A = Aᵀ`); infinite when a
/// solve produces non-finite numbers.
fn inverse_norm1_estimate(factor: &Factor, size: usize) -> f64 {
    let norm = |v: &[f64]| v.iter().map(|x| x.abs()).sum::<f64>();
    let mut x = vec![1.0 / size as f64; size];
    factor.solve_vec(&mut x);
    let mut est = norm(&x);
    if size == 1 || !est.is_finite() {
        return if est.is_finite() { est } else { f64::INFINITY };
    }
    let mut sign: Vec<f64> = x
        .iter()
        .map(|v| if *v >= 0.0 { 1.0 } else { -1.0 })
        .collect();
    let mut z = sign.clone();
    factor.solve_vec(&mut z);
    let mut j = argmax_abs(&z);
    for _ in 0..4 {
        let mut e = vec![0.0; size];
        e[j] = 1.0;
        factor.solve_vec(&mut e);
        let new = norm(&e);
        if !new.is_finite() {
            return f64::INFINITY;
        }
        if new <= est {
            break;
        }
        est = new;
        let new_sign: Vec<f64> = e
            .iter()
            .map(|v| if *v >= 0.0 { 1.0 } else { -1.0 })
            .collect();
        if new_sign == sign {
            break;
        }
        sign = new_sign;
        z.copy_from_slice(&sign);
        factor.solve_vec(&mut z);
        let jn = argmax_abs(&z);
        if z[jn].abs() <= z[j].abs() || jn == j {
            break;
        }
        j = jn;
    }
    // Higham's alternating test vector guards against the rare underestimate.
    let mut alt: Vec<f64> = (0..size)
        .map(|i| {
            let s = if i % 2 == 0 { 1.0 } else { -1.0 };
            s * (1.0 + i as f64 / (size - 1) as f64)
        })
        .collect();
    factor.solve_vec(&mut alt);
    let alt = 2.0 * norm(&alt) / (3.0 * size as f64);
    if alt.is_finite() {
        est.max(alt)
    } else {
        f64::INFINITY
    }
}

fn argmax_abs(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, x) in v.iter().enumerate() {
        if x.abs() > v[best].abs() {
            best = i;
        }
    }
    best
}

/// The pseudo-inverse path: eigendecomposition of the symmetric system, eigenvalues below
/// `tolerance · max |λ|` discarded.
fn pseudo_inverse(
    a: &[f64],
    size: usize,
    tolerance: f64,
    rhs: &[f64],
    m: usize,
) -> Result<Solution, RbfError> {
    let mat = MatRef::from_row_major_slice(a, size, size);
    let evd = mat
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| RbfError::SolveFailed {
            reason: "the symmetric eigendecomposition did not converge",
        })?;
    let u = evd.U();
    let s = evd.S().column_vector();
    let lmax = (0..size).map(|i| s[i].abs()).fold(0.0, f64::max);
    let lmin = (0..size).map(|i| s[i].abs()).fold(f64::INFINITY, f64::min);
    if !lmax.is_finite() {
        return Err(RbfError::SolveFailed {
            reason: "the system matrix is not finite",
        });
    }
    let cut = tolerance * lmax;
    // inv = (U · diag(1/λ)) · Uᵀ over the kept eigenvalues.
    let scaled = Mat::from_fn(size, size, |i, k| {
        let l = s[k];
        if l.abs() > cut { u[(i, k)] / l } else { 0.0 }
    });
    let mut inv = vec![0.0; size * size];
    let par = if size > SMALL {
        Par::rayon(0)
    } else {
        Par::Seq
    };
    faer::linalg::matmul::matmul(
        MatMut::from_row_major_slice_mut(&mut inv, size, size),
        faer::Accum::Replace,
        scaled.as_ref(),
        u.transpose(),
        1.0,
        par,
    );
    let mut coeffs = vec![0.0; size * m];
    matmul_rows(&inv, rhs, &mut coeffs, size, size, m);
    let condition = if lmin > 0.0 {
        lmax / lmin
    } else {
        f64::INFINITY
    };
    Ok(Solution {
        coeffs,
        factor: Factor::Pinv { inv },
        condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Column-at-a-time elimination (the same pivoting), the reference for the panel-blocked
    /// [`lu_in_place`].
    fn lu_one_column_at_a_time(a: &mut [f64], perm: &mut [usize], size: usize) -> bool {
        for k in 0..size {
            if !pivot_in(a, perm, size, k) {
                return false;
            }
            for i in k + 1..size {
                let l = a[i * size + k] / a[k * size + k];
                a[i * size + k] = l;
                if l != 0.0 {
                    for j in k + 1..size {
                        a[i * size + j] -= l * a[k * size + j];
                    }
                }
            }
        }
        true
    }

    #[test]
    fn the_panel_blocked_lu_equals_column_at_a_time_bit_for_bit() {
        let sparse = |size: usize| {
            // Zeros below the diagonal leave some multipliers zero (the skipped updates).
            let mut a = matrix(size);
            for i in 0..size {
                for j in 0..size {
                    if (i + 2 * j) % 3 == 0 && i != j {
                        a[i * size + j] = 0.0;
                    }
                }
            }
            a
        };
        for size in [1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 17, 63] {
            let (aug, aug_size) = augmented(size);
            for (a, size) in [(matrix(size), size), (sparse(size), size), (aug, aug_size)] {
                let (mut reference, mut reference_perm): (_, Vec<usize>) =
                    (a.clone(), (0..size).collect());
                let factored = lu_one_column_at_a_time(&mut reference, &mut reference_perm, size);
                let Some(Factor::SmallLu { lu, perm }) = small_lu(a, size) else {
                    // A singular system (the augmented one with too few centres) fails both.
                    assert!(!factored, "size {size}: not factored");
                    continue;
                };
                assert!(factored, "size {size}");
                assert_eq!(perm, reference_perm, "size {size}");
                let same = lu
                    .iter()
                    .zip(&reference)
                    .all(|(x, r)| x.to_bits() == r.to_bits());
                assert!(same, "size {size}");
            }
        }
    }

    /// A well-conditioned symmetric test matrix.
    fn matrix(size: usize) -> Vec<f64> {
        let mut a = vec![0.0; size * size];
        for i in 0..size {
            for j in 0..size {
                a[i * size + j] =
                    1.0 / (1.0 + (i as f64 - j as f64).abs()) + if i == j { 2.0 } else { 0.0 };
            }
        }
        a
    }

    /// A symmetric indefinite matrix like the augmented RBF system: a kernel block bordered by
    /// a polynomial block with zeros in the corner, so Bunch–Kaufman needs 2 × 2 pivots.
    fn augmented(n: usize) -> (Vec<f64>, usize) {
        let size = n + 3;
        let mut a = vec![0.0; size * size];
        let x = |i: usize| [(i as f64 * 0.7).sin() * 3.0, (i as f64 * 1.3).cos() * 2.0];
        for i in 0..n {
            for j in 0..n {
                let (p, q) = (x(i), x(j));
                a[i * size + j] = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            }
            for (k, v) in [1.0, x(i)[0], x(i)[1]].into_iter().enumerate() {
                a[i * size + n + k] = v;
                a[(n + k) * size + i] = v;
            }
        }
        (a, size)
    }

    /// Our LU and faer's LBLᵀ on the same systems: a positive definite matrix (to 1e-12) and
    /// an RBF system with an affine tail, indefinite (to 1e-9 relative, residuals 1e-9).
    #[test]
    fn small_lu_and_lblt_solve_alike() {
        let (tailed, tailed_size) = augmented(20);
        for (a, size, definite) in [(matrix(12), 12, true), (tailed, tailed_size, false)] {
            let close = |p: f64, q: f64| {
                if definite {
                    (p - q).abs() < 1e-12
                } else {
                    (p - q).abs() < 1e-9 * (1.0 + p.abs())
                }
            };
            let b: Vec<f64> = (0..size * 3).map(|i| (i as f64).sin()).collect();
            let small = small_lu(a.clone(), size).unwrap();
            let big = faer_lblt(&a, size).unwrap();
            let (mut x1, mut x2) = (b.clone(), b.clone());
            small.solve_rows(&mut x1, size, 3);
            big.solve_rows(&mut x2, size, 3);
            for (p, q) in x1.iter().zip(&x2) {
                assert!(close(*p, *q), "{p} vs {q}");
            }
            // A x = b, for both.
            let residual = if definite { 1e-12 } else { 1e-9 };
            for x in [&x1, &x2] {
                for i in 0..size {
                    for j in 0..3 {
                        let ax: f64 = (0..size).map(|k| a[i * size + k] * x[k * 3 + j]).sum();
                        let want = b[i * 3 + j];
                        assert!((ax - want).abs() < residual, "{ax} vs {want}");
                    }
                }
            }
            let mut v: Vec<f64> = (0..size).map(|i| i as f64).collect();
            let mut w = v.clone();
            small.solve_vec(&mut v);
            big.solve_vec(&mut w);
            assert!(v.iter().zip(&w).all(|(p, q)| close(*p, *q)));
        }
    }

    #[test]
    fn condition_estimate_brackets_the_true_one_norm_condition() {
        let size = 10;
        let a = matrix(size);
        let factor = small_lu(a.clone(), size).unwrap();
        // Exact ‖A⁻¹‖₁ from the explicit inverse.
        let mut inv = vec![0.0; size * size];
        for i in 0..size {
            inv[i * size + i] = 1.0;
        }
        factor.solve_rows(&mut inv, size, size);
        let exact = norm1(&inv, size);
        let est = inverse_norm1_estimate(&factor, size);
        assert!(
            est <= exact * (1.0 + 1e-12) && est >= exact / 3.0,
            "{est} vs {exact}"
        );
    }

    #[test]
    fn singular_matrix_has_no_lu_and_an_infinite_condition() {
        let a = vec![1.0, 2.0, 2.0, 4.0];
        assert!(small_lu(a.clone(), 2).is_none());
        // LBLᵀ leaves the zero pivot for the condition estimate to refuse.
        match faer_lblt(&a, 2) {
            None => {}
            Some(f) => assert!(!inverse_norm1_estimate(&f, 2).is_finite()),
        }
    }
}
