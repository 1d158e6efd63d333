//! Condition estimates: the system's 1-norm, and Hager–Higham's estimate of its inverse's.

use faer::Mat;

use super::Factor;

/// Largest absolute row sum (= column sum: the matrix is symmetric). Four rows are summed
/// at once, in four independent chains (each row in its own order, as one at a time would).
pub(super) fn norm1(a: &[f64], size: usize) -> f64 {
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

/// The 1-norm (largest column sum) of the symmetric matrix whose lower triangle `l` holds; not
/// finite when an entry is not. Column `j` adds its entries below the diagonal to the sums of
/// their rows' columns, and their sum to its own, in eight lanes so that both loops vectorise.
pub(super) fn lower_norm1(l: &Mat<f64>) -> f64 {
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

/// Hager–Higham estimate of `‖A⁻¹‖₁` (LAPACK's `dlacon`, using `A = Aᵀ`); infinite when a
/// solve produces non-finite numbers.
pub(super) fn inverse_norm1_estimate(factor: &Factor, size: usize) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::solve::lu::small_lu;
    use crate::rbf::solve::tests::matrix;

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
}
