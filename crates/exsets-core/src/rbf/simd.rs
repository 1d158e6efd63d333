//! The hot loops of RBF evaluation and of the small solves, vectorised with `pulp`'s runtime
//! dispatch: `out (+)= Σ_k w_k · row_k` over contiguous rows, register-blocked; the
//! substitutions of a small LU solve built on it; a dot product and a finiteness check.

use pulp::{Arch, Simd, WithSimd};

/// [`combine_rows_with`] under its own dispatch.
#[cfg(test)]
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

#[cfg(test)]
struct Combine<'a> {
    w: &'a [f64],
    rows: &'a [f64],
    out: &'a mut [f64],
    accumulate: bool,
}

#[cfg(test)]
impl WithSimd for Combine<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        combine_rows_with(simd, self.w, self.rows, self.out, self.accumulate);
    }
}

/// Accumulators per block: 8 vectors (32 doubles with AVX2) keep 8 independent FMA chains.
const BLOCK: usize = 8;

/// `out = Σ_k w[k] · rows[k]` (or `out += …` when `accumulate`), where row `k` is
/// `rows[k * m .. (k + 1) * m]` and `m = out.len()`, inside an already dispatched SIMD
/// context.
///
/// The summation order over `k` is fixed (ascending), whatever the caller or the CPU's vector
/// width, so a result depends only on its inputs and on whether the CPU fuses multiply-adds.
#[inline(always)]
pub(crate) fn combine_rows_with<S: Simd>(
    simd: S,
    w: &[f64],
    rows: &[f64],
    out: &mut [f64],
    accumulate: bool,
) {
    let m = out.len();
    // No outputs, nothing to sum (and rows of width 0 cannot be chunked).
    if m == 0 {
        return;
    }
    sum_rows_with::<S, true>(simd, w, rows.chunks_exact(m), out, accumulate);
}

/// `out = Σ_k w[k] · rows[k]` over `rows` of `out.len()` values each, wherever they lie,
/// inside an already dispatched SIMD context: each product rounded before it is added, over
/// `k` ascending, so that every output is bit for bit what the plain loop `out[j] += w[k] *
/// rows[k][j]` from zero gives it; register-blocked as [`combine_rows_with`].
#[inline(always)]
pub(crate) fn blend_rows_with<'r, S: Simd>(
    simd: S,
    w: &[f64],
    rows: impl Iterator<Item = &'r [f64]> + Clone,
    out: &mut [f64],
) {
    sum_rows_with::<S, false>(simd, w, rows, out, false);
}

/// `out (+)= Σ_k w[k] · rows[k]` (each row at least `out.len()` long, as many terms as
/// both `w` and `rows` have), `k` ascending, in register blocks of [`BLOCK`] vectors, then
/// single vectors, then single values: with `FUSED`, each term a multiply-add (fused on CPUs
/// with FMA, the scalar remainder always), else a product rounded, then added.
#[inline(always)]
fn sum_rows_with<'r, S: Simd, const FUSED: bool>(
    simd: S,
    w: &[f64],
    rows: impl Iterator<Item = &'r [f64]> + Clone,
    out: &mut [f64],
    accumulate: bool,
) {
    let term = |ws: S::f64s, rv: S::f64s, acc: S::f64s| {
        if FUSED {
            simd.mul_add_e_f64s(ws, rv, acc)
        } else {
            simd.add_f64s(acc, simd.mul_f64s(ws, rv))
        }
    };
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
        for (row, &wk) in rows.clone().zip(w) {
            let ws = simd.splat_f64s(wk);
            let (r, _) = S::as_simd_f64s(&row[j0..j0 + width]);
            for (a, &rv) in acc.iter_mut().zip(r) {
                *a = term(ws, rv, *a);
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
        for (row, &wk) in rows.clone().zip(w) {
            let ws = simd.splat_f64s(wk);
            acc = term(ws, S::as_simd_f64s(&row[j0..j0 + lanes]).0[0], acc);
        }
        S::as_mut_simd_f64s(&mut out[j0..j0 + lanes]).0[0] = acc;
        j0 += lanes;
    }
    // Single values.
    for (j, o) in out.iter_mut().enumerate().skip(j0) {
        let mut acc = if accumulate { *o } else { 0.0 };
        for (row, &wk) in rows.clone().zip(w) {
            let r = row[j];
            acc = if FUSED {
                wk.mul_add(r, acc)
            } else {
                acc + wk * r
            };
        }
        *o = acc;
    }
}

/// How a network's coefficients are stored: double precision as fitted, or rounded to single
/// precision for queries ([`crate::rbf::query`]). Either way the sums are in double precision.
pub(crate) trait Coefficient: Copy {
    /// `out = Σ_k w[k] · rows[k]` (or `out += …` when `accumulate`), row `k` being
    /// `rows[k * m .. (k + 1) * m]` with `m = out.len()`, inside a dispatched SIMD context.
    fn combine_rows<S: Simd>(simd: S, w: &[f64], rows: &[Self], out: &mut [f64], accumulate: bool);
}

impl Coefficient for f64 {
    #[inline(always)]
    fn combine_rows<S: Simd>(simd: S, w: &[f64], rows: &[f64], out: &mut [f64], accumulate: bool) {
        combine_rows_with(simd, w, rows, out, accumulate);
    }
}

impl Coefficient for f32 {
    #[inline(always)]
    fn combine_rows<S: Simd>(_simd: S, w: &[f64], rows: &[f32], out: &mut [f64], accumulate: bool) {
        // `pulp`'s portable vectors cannot widen f32 to f64, so the x86-64 path names AVX2.
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            combine_single_rows_v3(simd, w, rows, out, accumulate);
            return;
        }
        combine_single_columns(w, rows, out, out.len(), 0, accumulate);
    }
}

/// Rows summed in single precision before each partial sum is added, widened, to the
/// double-precision total: single-precision arithmetic reads and multiplies twice the values an
/// instruction does, and widening only partial sums keeps conversions few. The rounding bound
/// grows with the run ([`crate::rbf::query`]).
pub(crate) const SINGLE_RUN: usize = 8;

/// `out (+)= Σ_k w[k] · rows[k]` over rows stored in single precision, with AVX2 and FMA: runs
/// of [`SINGLE_RUN`] rows (over `k` ascending) summed in f32 with `w[k]` rounded to f32, each
/// run's sum widened and added to the f64 total. Register blocks of 32 outputs, then of 8, then
/// single columns.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn combine_single_rows_v3(
    simd: pulp::x86::V3,
    w: &[f64],
    rows: &[f32],
    out: &mut [f64],
    accumulate: bool,
) {
    let m = out.len();
    let mut j0 = 0;
    while j0 + 32 <= m {
        single_block_v3::<4>(simd, w, rows, &mut out[j0..j0 + 32], j0, m, accumulate);
        j0 += 32;
    }
    while j0 + 8 <= m {
        single_block_v3::<1>(simd, w, rows, &mut out[j0..j0 + 8], j0, m, accumulate);
        j0 += 8;
    }
    combine_single_columns(w, rows, &mut out[j0..], m, j0, accumulate);
}

/// Columns `first .. first + 8V` of [`combine_single_rows_v3`], `V` vectors of eight partial
/// sums kept in registers (a length known at compile time, so the loops unroll).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn single_block_v3<const V: usize>(
    simd: pulp::x86::V3,
    w: &[f64],
    rows: &[f32],
    out: &mut [f64],
    first: usize,
    m: usize,
    accumulate: bool,
) {
    use pulp::x86::V3;
    use pulp::{f32x4, f32x8};
    let zero = simd.splat_f64s(0.0);
    let mut total = [[zero; 2]; V];
    if accumulate {
        for (t, o) in total
            .iter_mut()
            .zip(V3::as_simd_f64s(out).0.chunks_exact(2))
        {
            *t = [o[0], o[1]];
        }
    }
    for (run, run_w) in rows.chunks(SINGLE_RUN * m).zip(w.chunks(SINGLE_RUN)) {
        let mut part = [simd.splat_f32s(0.0); V];
        for (row, &wk) in run.chunks_exact(m).zip(run_w) {
            let ws = simd.splat_f32s(wk as f32);
            let (values, _) = V3::as_simd_f32s(&row[first..first + 8 * V]);
            for (p, &v) in part.iter_mut().zip(values) {
                *p = simd.mul_add_f32s(ws, v, *p);
            }
        }
        for (t, &f32x8(a, b, c, d, e, f, g, h)) in total.iter_mut().zip(&part) {
            t[0] = simd.add_f64s(t[0], simd.convert_f32x4_to_f64x4(f32x4(a, b, c, d)));
            t[1] = simd.add_f64s(t[1], simd.convert_f32x4_to_f64x4(f32x4(e, f, g, h)));
        }
    }
    for (o, t) in V3::as_mut_simd_f64s(out).0.chunks_exact_mut(2).zip(&total) {
        o.copy_from_slice(t);
    }
}

/// Columns `first .. first + out.len()` of rows of width `m`, summed as
/// [`combine_single_rows_v3`] sums them (multiply-adds not fused): the same runs of
/// [`SINGLE_RUN`] rows in f32, each widened into the f64 total. The whole sum on CPUs without
/// a path of their own, and the columns left over by the register blocks.
#[inline(always)]
fn combine_single_columns(
    w: &[f64],
    rows: &[f32],
    out: &mut [f64],
    m: usize,
    first: usize,
    accumulate: bool,
) {
    if !accumulate {
        out.fill(0.0);
    }
    for (j, o) in (first..).zip(out.iter_mut()) {
        for (run, run_w) in rows.chunks(SINGLE_RUN * m).zip(w.chunks(SINGLE_RUN)) {
            let part = run
                .chunks_exact(m)
                .zip(run_w)
                .fold(0.0_f32, |p, (row, &wk)| p + wk as f32 * row[j]);
            *o += f64::from(part);
        }
    }
}

/// Whether every value is finite: one pass without a branch per value, so it vectorises
/// (`iter().all(..)` stops at the first failure and so runs one value at a time).
#[inline]
pub(crate) fn all_finite(v: &[f64]) -> bool {
    // `|x| ≤ MAX` is false exactly for infinities and NaN: a float comparison, which the
    // baseline x86-64 vector instructions have (a 64-bit integer one they lack).
    v.iter().fold(true, |ok, x| ok & (x.abs() <= f64::MAX))
}

/// `Σ a_k b_k` over equal-length slices, in four vector accumulators (so in an order that
/// depends on the CPU's vector width).
#[inline(always)]
pub(crate) fn dot_with<S: Simd>(simd: S, a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let (a_head, a_tail) = S::as_simd_f64s(a);
    let (b_head, b_tail) = S::as_simd_f64s(b);
    let mut acc = [simd.splat_f64s(0.0); 4];
    let mut blocks_a = a_head.chunks_exact(4);
    let mut blocks_b = b_head.chunks_exact(4);
    for (x, y) in blocks_a.by_ref().zip(blocks_b.by_ref()) {
        for k in 0..4 {
            acc[k] = simd.mul_add_e_f64s(x[k], y[k], acc[k]);
        }
    }
    for (&x, &y) in blocks_a.remainder().iter().zip(blocks_b.remainder()) {
        acc[0] = simd.mul_add_e_f64s(x, y, acc[0]);
    }
    let sum = simd.add_f64s(simd.add_f64s(acc[0], acc[1]), simd.add_f64s(acc[2], acc[3]));
    simd.reduce_sum_f64s(sum) + a_tail.iter().zip(b_tail).map(|(x, y)| x * y).sum::<f64>()
}

/// `A⁻¹ X` in place, for the packed row-major LU `lu` of the `size × size` matrix `A` (unit
/// lower triangle below the diagonal, `U` on and above) and the row-major `size × m` block `x`
/// already in the LU's row order: forward substitution, `x_i -= Σ_{k<i} l_ik · x_k` for `i`
/// ascending, then back substitution, `x_i = (x_i - Σ_{k>i} u_ik · x_k) / u_ii` for `i`
/// descending.
///
/// Bit for bit what [`combine_rows_with`] gives row by row (each output sums over `k` ascending,
/// fused alike), but the forward substitution takes four rows at a time: each row of `x`
/// loaded serves four outputs, so it is no longer bound by loads.
pub(crate) fn lu_solve_rows(lu: &[f64], x: &mut [f64], size: usize, m: usize) {
    assert_eq!(lu.len(), size * size, "lu_solve_rows: factor size");
    assert_eq!(x.len(), size * m, "lu_solve_rows: block size");
    Arch::new().dispatch(LuSolve { lu, x, size, m });
}

struct LuSolve<'a> {
    lu: &'a [f64],
    x: &'a mut [f64],
    size: usize,
    m: usize,
}

impl WithSimd for LuSolve<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let Self { lu, x, size, m } = self;
        let negated = |i: usize, ks: std::ops::Range<usize>, w: &mut Vec<f64>| {
            w.clear();
            w.extend(
                lu[i * size + ks.start..i * size + ks.end]
                    .iter()
                    .map(|v| -v),
            );
        };
        let mut w: [Vec<f64>; 4] = Default::default();
        let mut i = 1;
        while i + 4 <= size {
            let (done, rest) = x.split_at_mut(i * m);
            let (r0, rest) = rest.split_at_mut(m);
            let (r1, rest) = rest.split_at_mut(m);
            let (r2, rest) = rest.split_at_mut(m);
            let r3 = &mut rest[..m];
            for (r, w) in w.iter_mut().enumerate() {
                negated(i + r, 0..i, w);
            }
            combine4_rows_with(
                simd,
                [&w[0], &w[1], &w[2], &w[3]],
                done,
                [r0, r1, r2, r3],
                true,
            );
            // Within the block, each row then takes the rows above it, just solved.
            let block = &mut x[i * m..(i + 4) * m];
            for r in 1..4 {
                negated(i + r, i..i + r, &mut w[0]);
                let (above, row) = block.split_at_mut(r * m);
                combine_rows_with(simd, &w[0], above, &mut row[..m], true);
            }
            i += 4;
        }
        for i in i..size {
            negated(i, 0..i, &mut w[0]);
            let (done, rest) = x.split_at_mut(i * m);
            combine_rows_with(simd, &w[0], done, &mut rest[..m], true);
        }
        for i in (0..size).rev() {
            negated(i, i + 1..size, &mut w[0]);
            let (head, tail) = x.split_at_mut((i + 1) * m);
            let row = &mut head[i * m..];
            combine_rows_with(simd, &w[0], tail, row, true);
            let d = lu[i * size + i];
            for v in row.iter_mut() {
                *v /= d;
            }
        }
    }
}

/// [`combine_rows_with`] for four outputs at once, each with its own weights over the same
/// rows: `out[r] (+)= Σ_k w[r][k] · rows[k]`. Every vector of a row loaded serves all four,
/// and each output is bit for bit what `combine_rows_with` gives it.
#[inline(always)]
pub(crate) fn combine4_rows_with<S: Simd>(
    simd: S,
    w: [&[f64]; 4],
    rows: &[f64],
    out: [&mut [f64]; 4],
    accumulate: bool,
) {
    let m = out[0].len();
    for (w, o) in w.iter().zip(&out) {
        assert!(
            w.len() * m == rows.len() && o.len() == m,
            "combine4_rows_with: block sizes"
        );
    }
    let lanes = size_of::<S::f64s>() / size_of::<f64>();
    let mut out = out;
    // The columns as `combine_rows_with` splits them: vectors (two at a time, then one), then
    // scalars fused like its remainder.
    let mut j0 = 0;
    while j0 + 2 * lanes <= m {
        combine4_vectors::<S, 2>(simd, w, rows, &mut out, j0, accumulate);
        j0 += 2 * lanes;
    }
    while j0 + lanes <= m {
        combine4_vectors::<S, 1>(simd, w, rows, &mut out, j0, accumulate);
        j0 += lanes;
    }
    for (w, o) in w.iter().zip(out) {
        for j in j0..m {
            let mut acc = if accumulate { o[j] } else { 0.0 };
            for (row, &wk) in rows.chunks_exact(m).zip(*w) {
                acc = wk.mul_add(row[j], acc);
            }
            o[j] = acc;
        }
    }
}

/// The `N` vectors of columns from `j0` of [`combine4_rows_with`].
#[inline(always)]
fn combine4_vectors<S: Simd, const N: usize>(
    simd: S,
    w: [&[f64]; 4],
    rows: &[f64],
    out: &mut [&mut [f64]; 4],
    j0: usize,
    accumulate: bool,
) {
    let m = out[0].len();
    let width = N * (size_of::<S::f64s>() / size_of::<f64>());
    let mut acc = [[simd.splat_f64s(0.0); N]; 4];
    if accumulate {
        for (a, o) in acc.iter_mut().zip(out.iter()) {
            a.copy_from_slice(S::as_simd_f64s(&o[j0..j0 + width]).0);
        }
    }
    for (k, row) in rows.chunks_exact(m).enumerate() {
        let (v, _) = S::as_simd_f64s(&row[j0..j0 + width]);
        for (a, w) in acc.iter_mut().zip(w) {
            let ws = simd.splat_f64s(w[k]);
            for (a, &v) in a.iter_mut().zip(v) {
                *a = simd.mul_add_e_f64s(ws, v, *a);
            }
        }
    }
    for (a, o) in acc.iter().zip(out.iter_mut()) {
        S::as_mut_simd_f64s(&mut o[j0..j0 + width])
            .0
            .copy_from_slice(a);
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

    #[test]
    fn a_blend_is_bit_for_bit_the_plain_loop_for_all_widths() {
        struct Blend<'a> {
            w: &'a [f64],
            rows: &'a [Vec<f64>],
            out: &'a mut [f64],
        }
        impl WithSimd for Blend<'_> {
            type Output = ();
            fn with_simd<S: Simd>(self, simd: S) {
                blend_rows_with(simd, self.w, self.rows.iter().map(Vec::as_slice), self.out);
            }
        }
        for m in [1, 3, 4, 7, 16, 31, 32, 33, 64, 100, 129] {
            for k in [0, 1, 2, 5, 33] {
                // Products that round, and sums that cancel.
                let w: Vec<f64> = (0..k).map(|i| 0.3 - 0.1 * i as f64 / 3.0).collect();
                let rows: Vec<Vec<f64>> = (0..k)
                    .map(|r| {
                        (0..m)
                            .map(|j| (((r * m + j) * 7919) % 101) as f64 / 17.0 - 2.9)
                            .collect()
                    })
                    .collect();
                let mut plain = vec![0.0; m];
                for (row, &wk) in rows.iter().zip(&w) {
                    for (o, &v) in plain.iter_mut().zip(row) {
                        *o += wk * v;
                    }
                }
                let mut out = vec![f64::NAN; m];
                Arch::new().dispatch(Blend {
                    w: &w,
                    rows: &rows,
                    out: &mut out,
                });
                for j in 0..m {
                    assert_eq!(out[j].to_bits(), plain[j].to_bits(), "m={m} k={k} j={j}");
                }
            }
        }
    }

    /// The substitutions row by row, each output through `combine_rows`.
    fn lu_solve_row_by_row(lu: &[f64], x: &mut [f64], size: usize, m: usize) {
        for i in 1..size {
            let w: Vec<f64> = lu[i * size..i * size + i].iter().map(|v| -v).collect();
            let (done, rest) = x.split_at_mut(i * m);
            combine_rows(&w, done, &mut rest[..m], true);
        }
        for i in (0..size).rev() {
            let w: Vec<f64> = lu[i * size + i + 1..(i + 1) * size]
                .iter()
                .map(|v| -v)
                .collect();
            let (head, tail) = x.split_at_mut((i + 1) * m);
            let row = &mut head[i * m..];
            combine_rows(&w, tail, row, true);
            for v in row.iter_mut() {
                *v /= lu[i * size + i];
            }
        }
    }

    #[test]
    fn the_blocked_substitutions_equal_row_by_row_bit_for_bit() {
        for size in [1, 2, 3, 4, 5, 7, 8, 9, 13, 40] {
            // Any packed triangle will do: the substitutions do not pivot. Diagonal entries
            // stay away from zero.
            let lu: Vec<f64> = (0..size * size)
                .map(|k| {
                    let (i, j) = (k / size, k % size);
                    let v = ((k * 7919) % 211) as f64 / 97.0 - 1.0;
                    if i == j { 2.0 + v } else { v / size as f64 }
                })
                .collect();
            for m in [1, 3, 4, 5, 8, 9, 31, 128, 130] {
                let b: Vec<f64> = (0..size * m)
                    .map(|k| ((k * 104_729) % 389) as f64 / 55.0 - 3.0)
                    .collect();
                let mut blocked = b.clone();
                lu_solve_rows(&lu, &mut blocked, size, m);
                let mut reference = b.clone();
                lu_solve_row_by_row(&lu, &mut reference, size, m);
                let same = blocked
                    .iter()
                    .zip(&reference)
                    .all(|(a, r)| a.to_bits() == r.to_bits());
                assert!(same, "size {size}, m {m}");
            }
        }
    }

    struct Dot<'a>(&'a [f64], &'a [f64]);

    impl WithSimd for Dot<'_> {
        type Output = f64;

        #[inline(always)]
        fn with_simd<S: Simd>(self, simd: S) -> f64 {
            dot_with(simd, self.0, self.1)
        }
    }

    #[test]
    fn dot_and_finiteness_checks_match_the_plain_loops() {
        for len in [0_usize, 1, 3, 4, 5, 15, 16, 17, 33, 100] {
            let a: Vec<f64> = (0..len).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..len).map(|i| (i as f64 * 0.11).cos()).collect();
            let naive: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let dot = Arch::new().dispatch(Dot(&a, &b));
            assert!((dot - naive).abs() <= 1e-12, "len {len}");
            assert!(all_finite(&a), "len {len}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in [0, len / 2, len.saturating_sub(1)]
                    .into_iter()
                    .filter(|&k| k < len)
                {
                    let mut c = a.clone();
                    c[at] = bad;
                    assert!(!all_finite(&c), "len {len}, {bad} at {at}");
                }
            }
        }
        assert!(all_finite(&[f64::MAX, f64::MIN_POSITIVE, -0.0, 5e-324]));
    }
}
