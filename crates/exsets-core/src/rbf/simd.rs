//! The one hot loop of RBF evaluation and of the small solves: `out (+)= Σ_k w_k · row_k`
//! over contiguous rows, register-blocked and vectorised with `pulp`'s runtime dispatch.

use pulp::{Arch, Simd, WithSimd};

/// `out = Σ_k w[k] · rows[k]` (or `out += …` when `accumulate`), where row `k` is
/// `rows[k * m .. (k + 1) * m]` and `m = out.len()`.
///
/// The summation order over `k` is fixed (ascending), whatever the caller or the CPU's vector
/// width, so a result depends only on its inputs and on whether the CPU fuses multiply-adds.
#[inline]
pub(crate) fn combine_rows(w: &[f64], rows: &[f64], out: &mut [f64], accumulate: bool) {
    assert_eq!(
        rows.len(),
        w.len() * out.len(),
        "combine_rows: row block size"
    );
    Arch::new().dispatch(Combine {
        w,
        rows,
        out,
        accumulate,
    });
}

struct Combine<'a> {
    w: &'a [f64],
    rows: &'a [f64],
    out: &'a mut [f64],
    accumulate: bool,
}

impl WithSimd for Combine<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        combine_rows_with(simd, self.w, self.rows, self.out, self.accumulate);
    }
}

/// Accumulators per block: 8 vectors (32 doubles with AVX2) keep 8 independent FMA chains.
const BLOCK: usize = 8;

/// [`combine_rows`] inside an already dispatched SIMD context.
#[inline(always)]
pub(crate) fn combine_rows_with<S: Simd>(
    simd: S,
    w: &[f64],
    rows: &[f64],
    out: &mut [f64],
    accumulate: bool,
) {
    let m = out.len();
    let lanes = size_of::<S::f64s>() / size_of::<f64>();
    let zero = simd.splat_f64s(0.0);
    let mut j0 = 0;
    // Register blocks of BLOCK vectors.
    while j0 + BLOCK * lanes <= m {
        let width = BLOCK * lanes;
        let mut acc = [zero; BLOCK];
        if accumulate {
            let (o, _) = S::as_simd_f64s(&out[j0..j0 + width]);
            acc.copy_from_slice(o);
        }
        for (row, &wk) in rows.chunks_exact(m).zip(w) {
            let ws = simd.splat_f64s(wk);
            let (r, _) = S::as_simd_f64s(&row[j0..j0 + width]);
            for (a, &rv) in acc.iter_mut().zip(r) {
                *a = simd.mul_add_e_f64s(ws, rv, *a);
            }
        }
        let (o, _) = S::as_mut_simd_f64s(&mut out[j0..j0 + width]);
        o.copy_from_slice(&acc);
        j0 += width;
    }
    // Single vectors.
    while j0 + lanes <= m {
        let mut acc = if accumulate {
            S::as_simd_f64s(&out[j0..j0 + lanes]).0[0]
        } else {
            zero
        };
        for (row, &wk) in rows.chunks_exact(m).zip(w) {
            let ws = simd.splat_f64s(wk);
            acc = simd.mul_add_e_f64s(ws, S::as_simd_f64s(&row[j0..j0 + lanes]).0[0], acc);
        }
        S::as_mut_simd_f64s(&mut out[j0..j0 + lanes]).0[0] = acc;
        j0 += lanes;
    }
    // Scalar remainder (fused like the vector body on CPUs with FMA).
    for j in j0..m {
        let mut acc = if accumulate { out[j] } else { 0.0 };
        for (row, &wk) in rows.chunks_exact(m).zip(w) {
            acc = wk.mul_add(row[j], acc);
        }
        out[j] = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combine_matches_naive_sum_for_all_widths() {
        for m in [1, 3, 4, 7, 16, 31, 32, 33, 64, 100, 129] {
            for k in [0, 1, 2, 5, 33] {
                let w: Vec<f64> = (0..k).map(|i| 0.5 - 0.1 * i as f64).collect();
                let rows: Vec<f64> = (0..k * m)
                    .map(|i| ((i * 7919) % 101) as f64 / 17.0)
                    .collect();
                let base: Vec<f64> = (0..m).map(|j| j as f64).collect();
                let mut naive = vec![0.0; m];
                for (kk, &wk) in w.iter().enumerate() {
                    for j in 0..m {
                        naive[j] += wk * rows[kk * m + j];
                    }
                }
                let mut out = vec![f64::NAN; m];
                combine_rows(&w, &rows, &mut out, false);
                let mut acc = base.clone();
                combine_rows(&w, &rows, &mut acc, true);
                for j in 0..m {
                    assert!((out[j] - naive[j]).abs() <= 1e-12, "m={m} k={k} j={j}");
                    assert!(
                        (acc[j] - base[j] - naive[j]).abs() <= 1e-12,
                        "m={m} k={k} j={j}"
                    );
                }
            }
        }
    }
}
