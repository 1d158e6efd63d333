//! Leave-out residuals of a fitted network, single centres and runs of them, from its kept
//! factorisation (Rippa's identity and its block form).

use super::Rbf;
use crate::rbf::basis::Basis;

/// The Gram matrix `PᵀP` of a basis's polynomial tail, to tell whether the tail is still
/// determined with some centres left out.
struct TailGram<'a> {
    basis: &'a Basis,
    gram: Vec<f64>,
    trace: f64,
}

impl<'a> TailGram<'a> {
    fn new(basis: &'a Basis) -> Self {
        let q = basis.q();
        let mut gram = vec![0.0; q * q];
        let mut row = vec![0.0; q];
        for i in 0..basis.n() {
            basis.poly_into(basis.centre(i), &mut row);
            for a in 0..q {
                for b in 0..q {
                    gram[a * q + b] += row[a] * row[b];
                }
            }
        }
        let trace = (0..q).map(|a| gram[a * q + a]).sum();
        Self { basis, gram, trace }
    }

    /// Whether the tail's `P` keeps full column rank without the centres `left_out`: every
    /// pivot of the Cholesky factorisation of `PᵀP − Σ_k p_k p_kᵀ` above `10⁻⁸ tr(PᵀP)`.
    fn determined_without(&self, left_out: impl IntoIterator<Item = usize>) -> bool {
        let q = self.basis.q();
        if q == 0 {
            return true;
        }
        let mut row = vec![0.0; q];
        let mut g = self.gram.clone();
        for k in left_out {
            self.basis.poly_into(self.basis.centre(k), &mut row);
            for a in 0..q {
                for b in 0..q {
                    g[a * q + b] -= row[a] * row[b];
                }
            }
        }
        // In-place Cholesky, lower triangle.
        for j in 0..q {
            let pivot = g[j * q + j] - (0..j).map(|l| g[j * q + l] * g[j * q + l]).sum::<f64>();
            // NaN fails too.
            if pivot.partial_cmp(&(1e-8 * self.trace)) != Some(std::cmp::Ordering::Greater) {
                return false;
            }
            let root = pivot.sqrt();
            g[j * q + j] = root;
            for i in j + 1..q {
                let v = g[i * q + j] - (0..j).map(|l| g[i * q + l] * g[j * q + l]).sum::<f64>();
                g[i * q + j] = v / root;
            }
        }
        true
    }
}

/// Solves `A X = B` in place by Gaussian elimination with partial pivoting (`A` row-major
/// `w × w`, `B` `w × m`; `X` overwrites `B`); `None` when a pivot is not above `tiny`, or not
/// finite.
fn solve_in_place(a: &mut [f64], b: &mut [f64], w: usize, m: usize, tiny: f64) -> Option<()> {
    for col in 0..w {
        let pivot =
            (col..w).max_by(|&i, &j| a[i * w + col].abs().total_cmp(&a[j * w + col].abs()))?;
        let p = a[pivot * w + col];
        // NaN fails too.
        if !p.is_finite() || p.abs().partial_cmp(&tiny) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        if pivot != col {
            for c in 0..w {
                a.swap(pivot * w + c, col * w + c);
            }
            for c in 0..m {
                b.swap(pivot * m + c, col * m + c);
            }
        }
        for r in col + 1..w {
            let f = a[r * w + col] / p;
            if f == 0.0 {
                continue;
            }
            for c in col..w {
                a[r * w + c] -= f * a[col * w + c];
            }
            for c in 0..m {
                b[r * m + c] -= f * b[col * m + c];
            }
        }
    }
    for col in (0..w).rev() {
        let p = a[col * w + col];
        for c in 0..m {
            let mut v = b[col * m + c];
            for k in col + 1..w {
                v -= a[col * w + k] * b[k * m + c];
            }
            b[col * m + c] = v / p;
        }
    }
    Some(())
}

/// Columns of `M⁻¹` computed at once by [`Rbf::leave_runs_out_residuals`].
const LOO_BLOCK: usize = 64;

impl Rbf {
    /// The leave-one-out residuals of the fit, one per centre: the Euclidean norm, over the
    /// outputs, of `y_k − ŷ₋ₖ(x_k)`, where `ŷ₋ₖ` is the network fitted on every centre but
    /// `k` (with the same kernel, tail and smoothing). Rippa's identity gives all of them from
    /// the kept factorisation of the augmented system `M`: `y_k − ŷ₋ₖ(x_k) = c_k / (M⁻¹)_kk`,
    /// with `c_k` the coefficients' row `k` — one solve against the identity's first `n`
    /// columns, `O(n² (n + q))`. The runs of one centre of
    /// [`Self::leave_runs_out_residuals`].
    ///
    /// `None` for a centre whose residual the system does not determine (a diagonal entry of
    /// `M⁻¹` that is zero, not finite or below rounding, as when leaving the centre out would
    /// leave the tail undetermined), and for every centre when the fit has a single centre.
    #[must_use]
    pub fn leave_one_out_residuals(&self) -> Vec<Option<f64>> {
        let order: Vec<usize> = (0..self.basis.n()).collect();
        let mut runs = self.leave_runs_out_residuals(&order, &[1]);
        runs.pop()
            .unwrap_or_default()
            .into_iter()
            .map(|run| run.map(|r| r[0]))
            .collect()
    }

    /// Calls `visit(start, cols, block)` for the first `n` columns of `M⁻¹`, `cols` at a time
    /// from column `start`: `block` holds them row-major (`size × cols`), from `M X = I` over
    /// those columns, so that the scratch stays `size × LOO_BLOCK` however many centres there
    /// are.
    fn for_each_inverse_block(&self, mut visit: impl FnMut(usize, usize, &[f64])) {
        let (n, size) = (self.basis.n(), self.basis.size());
        let mut block = Vec::new();
        for start in (0..n).step_by(LOO_BLOCK) {
            let cols = LOO_BLOCK.min(n - start);
            block.clear();
            block.resize(size * cols, 0.0);
            for j in 0..cols {
                block[(start + j) * cols + j] = 1.0;
            }
            self.factor.solve_rows(&mut block, size, cols);
            visit(start, cols, &block);
        }
    }

    /// The residuals of leaving out runs of consecutive centres: `order` lists the centres
    /// (indices into the network's centres, each once) in the order that runs follow, a
    /// trajectory's for instance. For each width `w` of `widths` and each run
    /// `order[s..s + w]`, `s` in `0..=n − w`, the Euclidean norm over the outputs of
    /// `y_k − ŷ₋ₛ(x_k)` at each centre `k` of the run (in the run's order), where `ŷ₋ₛ` is
    /// the network fitted on the other centres. The block form of Rippa's identity gives them
    /// all from the kept factorisation: `Y_S − Ŷ₋ₛ(X_S) = ((M⁻¹)_SS)⁻¹ C_S`, with `C_S` the
    /// run's rows of the coefficients, which needs only the entries of `M⁻¹` between centres
    /// less than the widest run apart in `order`: `O(n² (n + q) + n · w · m)` in all. A width
    /// of 1 gives [`Self::leave_one_out_residuals`].
    ///
    /// `None` for a run whose residuals the system does not determine (a block of `M⁻¹`
    /// singular to rounding, or a tail the other centres leave undetermined, as when the run
    /// is every centre). No runs for a width of 0 or above `n`, and none at all when `order`
    /// is not a permutation of the centres.
    #[must_use]
    pub fn leave_runs_out_residuals(
        &self,
        order: &[usize],
        widths: &[usize],
    ) -> Vec<Vec<Option<Vec<f64>>>> {
        let (n, m) = (self.basis.n(), self.m);
        let mut position = vec![usize::MAX; n];
        let permutation = order.len() == n
            && order
                .iter()
                .enumerate()
                .all(|(p, &k)| k < n && std::mem::replace(&mut position[k], p) == usize::MAX);
        let runs = |w: usize| {
            if permutation && w >= 1 {
                (n + 1).saturating_sub(w)
            } else {
                0
            }
        };
        let widest = widths
            .iter()
            .copied()
            .filter(|&w| runs(w) > 0)
            .max()
            .unwrap_or(0);
        if widest == 0 {
            return widths.iter().map(|_| Vec::new()).collect();
        }
        // `M⁻¹` between centres at positions `p` and `q` of `order`, `|p − q| ≤ reach`, at
        // `p · span + reach + q − p`.
        let reach = widest - 1;
        let span = 2 * reach + 1;
        let mut band = vec![0.0; n * span];
        self.for_each_inverse_block(|start, cols, block| {
            for j in start..start + cols {
                let p = position[j];
                for q in p.saturating_sub(reach)..(p + reach + 1).min(n) {
                    band[q * span + reach + p - q] = block[order[q] * cols + j - start];
                }
            }
        });
        let inverse = |p: usize, q: usize| band[p * span + reach + q - p];
        // The coefficient rows' dot products over the same band: a run's residuals are
        // `X C_S` with `X = ((M⁻¹)_SS)⁻¹`, so their squared norms are `diag(X G_S Xᵀ)`.
        let mut gram = vec![0.0; n * span];
        for p in 0..n {
            let a = &self.coeffs[order[p] * m..(order[p] + 1) * m];
            for q in p..(p + reach + 1).min(n) {
                let b = &self.coeffs[order[q] * m..(order[q] + 1) * m];
                let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
                gram[p * span + reach + q - p] = dot;
                gram[q * span + reach + p - q] = dot;
            }
        }
        let dot = |p: usize, q: usize| gram[p * span + reach + q - p];
        // The scale below which a pivot is rounding: the largest diagonal entry of M⁻¹.
        let largest = (0..n).map(|p| inverse(p, p).abs()).fold(0.0_f64, f64::max);
        let tail = TailGram::new(&self.basis);
        widths
            .iter()
            .map(|&w| {
                let mut a = vec![0.0; w * w];
                let mut x = vec![0.0; w * w];
                (0..runs(w))
                    .map(|s| {
                        let run = &order[s..s + w];
                        if n <= w || !tail.determined_without(run.iter().copied()) {
                            return None;
                        }
                        for r in 0..w {
                            for c in 0..w {
                                a[r * w + c] = inverse(s + r, s + c);
                                x[r * w + c] = if r == c { 1.0 } else { 0.0 };
                            }
                        }
                        solve_in_place(&mut a, &mut x, w, w, largest * 1e-12)?;
                        let norms: Vec<f64> = (0..w)
                            .map(|r| {
                                let row = &x[r * w..(r + 1) * w];
                                let mut squared = 0.0;
                                for (i, xi) in row.iter().enumerate() {
                                    for (j, xj) in row.iter().enumerate() {
                                        squared += xi * xj * dot(s + i, s + j);
                                    }
                                }
                                squared.max(0.0).sqrt()
                            })
                            .collect();
                        norms.iter().all(|v| v.is_finite()).then_some(norms)
                    })
                    .collect()
            })
            .collect()
    }
}
