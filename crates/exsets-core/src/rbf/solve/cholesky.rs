//! A blocked Cholesky factorisation `A = L Lᵀ` whose panel solves and trailing updates run on
//! every rayon thread, with the same bits on any thread count.
//!
//! Right-looking, by panels of [`PANEL`] columns: the panel's diagonal block is factored
//! (faer's Cholesky), the rows below it solved against that factor, and the trailing lower
//! triangle updated by `A₂₂ ← A₂₂ − L₂₁ L₂₁ᵀ`. The solve is split into fixed blocks of rows
//! and the update into fixed blocks of columns, each a task computed by one sequential kernel:
//! what a thread computes does not depend on how many there are. A single-threaded
//! factorisation leaves the second core idle for the bulk of a large fit's time.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, MatMut, Par};
use rayon::prelude::*;

/// Columns per panel.
const PANEL: usize = 96;

/// Rows per task of a panel's solve, and columns per task of the trailing update.
const TASK: usize = 96;

/// Factors the symmetric matrix whose lower triangle `a` holds into `L`, in that lower
/// triangle (faer's factorisation of the diagonal blocks writes into the strict upper one,
/// which is not read). False when a pivot is not positive (the matrix is not numerically
/// positive definite); `a` is then partly overwritten.
pub(crate) fn cholesky_in_place(mut a: MatMut<'_, f64>) -> bool {
    let n = a.nrows();
    debug_assert_eq!(n, a.ncols());
    let mut mem = MemBuffer::new(llt::factor::cholesky_in_place_scratch::<f64>(
        PANEL.min(n),
        Par::Seq,
        Default::default(),
    ));
    let mut k0 = 0;
    while k0 < n {
        let kb = PANEL.min(n - k0);
        let rest = n - k0 - kb;
        let (_, tail) = a.rb_mut().split_at_col_mut(k0);
        let (_, tail) = tail.split_at_row_mut(k0);
        let (panel, trailing) = tail.split_at_col_mut(kb);
        let (mut a11, mut a21) = panel.split_at_row_mut(kb);
        if llt::factor::cholesky_in_place(
            a11.rb_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .is_err()
        {
            return false;
        }
        if rest == 0 {
            break;
        }
        // L₂₁ = A₂₁ L₁₁⁻ᵀ, that is L₁₁ L₂₁ᵀ = A₂₁ᵀ, by blocks of columns of A₂₁ᵀ (of rows
        // of A₂₁).
        let l11 = a11.rb();
        col_blocks(a21.rb_mut().transpose_mut())
            .into_par_iter()
            .for_each(|(_, block)| solve_lower_triangular_in_place(l11, block, Par::Seq));
        // A₂₂ ← A₂₂ − L₂₁ L₂₁ᵀ on the lower triangle, by blocks of columns: block `j` updates
        // its diagonal square (lower triangle) and the rows below it.
        let l21 = a21.rb();
        let (_, a22) = trailing.split_at_row_mut(kb);
        col_blocks(a22).into_par_iter().for_each(|(j, block)| {
            let w = block.ncols();
            let (_, below) = block.split_at_row_mut(j);
            let (square, under) = below.split_at_row_mut(w);
            let top = l21.subrows(j, w);
            triangular::matmul(
                square,
                BlockStructure::TriangularLower,
                Accum::Add,
                top,
                BlockStructure::Rectangular,
                top.transpose(),
                BlockStructure::Rectangular,
                -1.0,
                Par::Seq,
            );
            if under.nrows() > 0 {
                matmul(
                    under,
                    Accum::Add,
                    l21.subrows(j + w, rest - j - w),
                    top.transpose(),
                    -1.0,
                    Par::Seq,
                );
            }
        });
        k0 += kb;
    }
    true
}

/// `m` cut into blocks of [`TASK`] columns, each with its first column.
fn col_blocks(mut m: MatMut<'_, f64>) -> Vec<(usize, MatMut<'_, f64>)> {
    let mut blocks = Vec::with_capacity(m.ncols().div_ceil(TASK));
    let mut first = 0;
    while m.ncols() > 0 {
        let cols = TASK.min(m.ncols());
        let (block, rest) = m.split_at_col_mut(cols);
        first += block.ncols();
        blocks.push((first - block.ncols(), block));
        m = rest;
    }
    blocks
}

#[cfg(test)]
mod tests {
    use faer::Mat;

    use super::*;

    /// A symmetric positive definite `n × n` matrix (a Gram matrix plus the identity), only
    /// its lower triangle filled; the upper holds a marker, which is never read.
    fn spd(n: usize) -> Mat<f64> {
        let mut s = 1u64;
        let mut next = move || {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let b = Mat::from_fn(n, n, |_, _| next());
        let g = &b * b.transpose();
        Mat::from_fn(n, n, |i, j| {
            if i >= j {
                g[(i, j)] + if i == j { 1.0 } else { 0.0 }
            } else {
                7.0
            }
        })
    }

    fn factor(a: &Mat<f64>, threads: usize) -> Option<Mat<f64>> {
        let mut l = a.clone();
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| cholesky_in_place(l.as_mut()))
            .then_some(l)
    }

    #[test]
    fn the_factor_reproduces_the_matrix_on_any_thread_count() {
        for n in [1, 5, PANEL, PANEL + 1, 2 * PANEL + 17, 400] {
            let a = spd(n);
            let one = factor(&a, 1).expect("positive definite");
            let two = factor(&a, 2).expect("positive definite");
            assert_eq!(one, two, "n = {n}");
            let l = Mat::from_fn(n, n, |i, j| if i >= j { one[(i, j)] } else { 0.0 });
            let llt = &l * l.transpose();
            let scale = (0..n).map(|i| a[(i, i)]).fold(0.0, f64::max);
            for j in 0..n {
                for i in j..n {
                    assert!(
                        (llt[(i, j)] - a[(i, j)]).abs() <= 1e-12 * scale,
                        "n = {n}, ({i}, {j})"
                    );
                }
            }
        }
    }

    #[test]
    fn the_strict_upper_triangle_is_not_read() {
        let n = 2 * PANEL + 17;
        let a = spd(n);
        let mut b = a.clone();
        for j in 0..n {
            for i in 0..j {
                b[(i, j)] = f64::NAN;
            }
        }
        let (fa, fb) = (factor(&a, 2).unwrap(), factor(&b, 2).unwrap());
        for j in 0..n {
            for i in j..n {
                assert_eq!(fa[(i, j)].to_bits(), fb[(i, j)].to_bits(), "({i}, {j})");
            }
        }
    }

    #[test]
    fn an_indefinite_matrix_is_refused() {
        for n in [3, 2 * PANEL + 5] {
            let mut a = spd(n);
            // A pivot late in the matrix turns negative.
            a[(n - 2, n - 2)] = -1e6;
            assert!(factor(&a, 2).is_none(), "n = {n}");
        }
    }
}
