//! faer's LBLᵀ (Bunch–Kaufman) of the symmetric system, for large systems, and its solves.

#[cfg(test)]
use faer::MatRef;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::lblt;
use faer::perm::Perm;
use faer::{Conj, Mat, MatMut, Par};

use super::Factor;

/// The factorisation and its solves run on one thread: on the sizes sets reach, faer's parallel
/// LBLᵀ spends more on synchronisation than a second core gives back (`docs/measurements.md`,
/// "faer's parallel LBLᵀ").
const PAR: Par = Par::Seq;

/// The LBLᵀ factorisation (Bunch–Kaufman) of the symmetric row-major `a`, in faer's column
/// major order (the same numbers, `a` being symmetric). A singular system is left for the
/// condition estimate and the solve's finiteness check to refuse.
#[cfg(test)]
pub(super) fn faer_lblt(a: &[f64], size: usize) -> Option<Factor> {
    let mut l = Mat::<f64>::zeros(size, size);
    l.copy_from_triangular_lower(MatRef::from_column_major_slice(a, size, size));
    lblt_in_place(l, size)
}

/// [`faer_lblt`] of the symmetric matrix whose lower triangle `l` holds, overwriting it.
pub(super) fn lblt_in_place(mut l: Mat<f64>, size: usize) -> Option<Factor> {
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
pub(super) fn lblt_solve_in_place(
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
