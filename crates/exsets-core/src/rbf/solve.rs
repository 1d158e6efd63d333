//! The augmented system `[[Φ + λI, P], [Pᵀ, 0]] [C; A] = [D; 0]`: a direct factorisation (LU
//! for small systems; for large ones a Cholesky factorisation on the tail's null space where
//! the kernel makes the system definite there, faer's LBLᵀ otherwise: the system is symmetric)
//! with a condition estimate, checked by its residual and refined where the estimate is large,
//! and a pseudo-inverse where the factorisation fails or its residual is too large ([`solve`]).

use faer::diag::Diag;
use faer::perm::Perm;
use faer::{Mat, MatMut, MatRef, Par};
use pulp::Arch;

use super::basis::Basis;
use super::error::RbfError;
use super::kernel::{Kernel, Tail};
use super::params::{SolveMethod, Solver, ValidRbfParams};
use super::projected::Projected;
use super::simd::all_finite;

pub(super) mod cholesky;
mod condition;
mod lblt;
mod lu;
mod pinv;

use condition::{inverse_norm1_estimate, lower_norm1, norm1};
use lblt::{lblt_in_place, lblt_solve_in_place};
use lu::{LuSolveVec, small_lu, small_lu_solve};
use pinv::{matmul_rows, pseudo_inverse};

/// Systems up to this size use the allocation-light, single-threaded LU below; larger ones
/// the projected Cholesky factorisation or faer's blocked LBLᵀ.
pub(crate) const SMALL: usize = 160;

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
pub(crate) fn system_matrix(basis: &Basis, smoothing: f64) -> Vec<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::solve::lblt::faer_lblt;

    /// A well-conditioned symmetric test matrix.
    pub(super) fn matrix(size: usize) -> Vec<f64> {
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
    pub(super) fn augmented(n: usize) -> (Vec<f64>, usize) {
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
