//! The pseudo-inverse path: the system's eigendecomposition, small eigenvalues discarded.

use faer::{Mat, MatMut, MatRef, Par, Side};

use super::{Factor, SMALL, Solution};
use crate::rbf::error::RbfError;

/// `out = a · b`, all row-major: `a` is `r × k`, `b` is `k × c`.
pub(super) fn matmul_rows(a: &[f64], b: &[f64], out: &mut [f64], r: usize, k: usize, c: usize) {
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

/// The pseudo-inverse path: eigendecomposition of the symmetric system, eigenvalues below
/// `tolerance · max |λ|` discarded.
pub(super) fn pseudo_inverse(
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
