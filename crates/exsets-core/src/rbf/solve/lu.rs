//! Our LU with partial pivoting for small systems: the factorisation and its solves.

use pulp::{Arch, Simd, WithSimd};

use super::Factor;
use crate::rbf::simd::{dot_with, lu_solve_rows};

/// In-place LU with partial pivoting; `None` on a zero or non-finite pivot.
pub(super) fn small_lu(mut a: Vec<f64>, size: usize) -> Option<Factor> {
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

/// [`Factor::solve_vec`] with the packed LU of [`Factor::SmallLu`], for `pulp`'s dispatch.
pub(super) struct LuSolveVec<'a> {
    pub(super) lu: &'a [f64],
    pub(super) perm: &'a [usize],
    pub(super) b: &'a mut [f64],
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
pub(super) fn small_lu_solve(
    lu: &[f64],
    perm: &[usize],
    b: &[f64],
    size: usize,
    m: usize,
) -> Vec<f64> {
    let mut x = vec![0.0; size * m];
    for (row, &p) in x.chunks_exact_mut(m).zip(perm) {
        row.copy_from_slice(&b[p * m..(p + 1) * m]);
    }
    lu_solve_rows(lu, &mut x, size, m);
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::solve::tests::{augmented, matrix};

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
}
