//! The augmented system solved on the tail's null space: a Cholesky factorisation where the
//! kernel makes the system definite there.
//!
//! With the tail matrix `P` (`n × q`, full column rank) and its QR factorisation
//! `P = Q [R; 0]`, the side conditions `Pᵀ c = 0` say `c = Q [0; z]`, and the system
//! `[[K, P], [Pᵀ, 0]]` becomes, in the rotated coordinates `W = Qᵀ K Q`,
//!
//! ```text
//! [[W₁₁, W₁₂, R], [W₂₁, S, 0], [Rᵀ, 0, 0]]   with S = W₂₂.
//! ```
//!
//! Every kernel in its sign convention is conditionally positive definite of an order its
//! minimum tail covers ([`super::Kernel::minimum_tail`]), so `S` is symmetric positive definite
//! for distinct centres, and smoothing `λ ≥ 0` keeps it so: `S = L Lᵀ` costs a third of the
//! flops of an LU of the whole system and half of Bunch–Kaufman's LBLᵀ, without pivoting.
//! `Q` is a product of `q` Householder reflections, applied to `K` from both sides in
//! `O(q n²)`. A Cholesky factorisation that meets a non-positive pivot (repeated centres, a
//! kernel without its minimum tail) leaves the system to the pivoted solvers.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::matmul;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Conj, Mat, MatMut, Par};

use super::solve::cholesky::cholesky_in_place;

/// Householder reflections `H_k = I − τ_k v_k v_kᵀ` (`v_k` zero above row `k`, 1 at row `k`).
#[derive(Debug, Clone)]
struct Reflections {
    /// `n × q`: column `k` is `v_k`.
    v: Mat<f64>,
    tau: Vec<f64>,
}

/// `x ← H x` for every column of `x`, `H = I − τ v vᵀ` with `v` given from row `k` on (it is
/// zero above).
fn reflect(v: &[f64], tau: f64, k: usize, mut x: MatMut<'_, f64>) {
    for j in 0..x.ncols() {
        let col = x.rb_mut().col_mut(j);
        let col = &mut col
            .try_as_col_major_mut()
            .expect("a column of a Mat")
            .as_slice_mut()[k..];
        let s = tau * v.iter().zip(col.iter()).map(|(a, b)| a * b).sum::<f64>();
        for (c, vi) in col.iter_mut().zip(v) {
            *c -= s * vi;
        }
    }
}

impl Reflections {
    /// `v_k` from row `k` on.
    fn vector(&self, k: usize) -> &[f64] {
        &self
            .v
            .col(k)
            .try_as_col_major()
            .expect("a column of a Mat")
            .as_slice()[k..]
    }

    /// `x ← Qᵀ x = H_{q−1} ⋯ H_0 x`.
    fn apply_qt(&self, mut x: MatMut<'_, f64>) {
        for k in 0..self.tau.len() {
            reflect(self.vector(k), self.tau[k], k, x.rb_mut());
        }
    }

    /// `x ← Q x = H_0 ⋯ H_{q−1} x`.
    fn apply_q(&self, mut x: MatMut<'_, f64>) {
        for k in (0..self.tau.len()).rev() {
            reflect(self.vector(k), self.tau[k], k, x.rb_mut());
        }
    }
}

/// The factorisation: reflections, `R`, and the lower triangle of `W` with its trailing
/// `(n − q)²` block overwritten by `L`.
#[derive(Debug, Clone)]
pub(crate) struct Projected {
    n: usize,
    reflections: Reflections,
    /// `q × q`, upper triangular.
    r: Mat<f64>,
    /// `(n + q) × (n + q)` as the system was built; its leading `n × n` block is used.
    w: Mat<f64>,
}

/// Householder QR of the `n × q` tail matrix held in rows `n..n + q` of `system` (as its
/// transpose, the lower triangle being stored). `None` when a column is zero or not finite.
fn tail_qr(system: &Mat<f64>, n: usize, q: usize) -> Option<(Reflections, Mat<f64>)> {
    let mut p = Mat::from_fn(n, q, |i, k| system[(n + k, i)]);
    let mut v = Mat::<f64>::zeros(n, q);
    let mut tau = vec![0.0; q];
    for k in 0..q {
        let x0 = p[(k, k)];
        let norm = (k..n).map(|i| p[(i, k)] * p[(i, k)]).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        // LAPACK's dlarfg: H x = β e₁ with β = −sign(x₀)‖x‖, v₀ = 1.
        let beta = if x0 >= 0.0 { -norm } else { norm };
        let scale = 1.0 / (x0 - beta);
        v[(k, k)] = 1.0;
        for i in k + 1..n {
            v[(i, k)] = p[(i, k)] * scale;
        }
        tau[k] = (beta - x0) / beta;
        let vk = &v
            .col(k)
            .try_as_col_major()
            .expect("a column of a Mat")
            .as_slice()[k..];
        reflect(vk, tau[k], k, p.as_mut().subcols_mut(k, q - k));
    }
    let r = Mat::from_fn(q, q, |i, k| if i <= k { p[(i, k)] } else { 0.0 });
    Some((Reflections { v, tau }, r))
}

/// `K ← H K H` for the symmetric `K` whose lower triangle is the leading `n × n` block of `w`:
/// `K − v yᵀ − y vᵀ` with `y = τ K v − ½ τ² (vᵀ K v) v`.
fn reflect_both_sides(w: &mut Mat<f64>, n: usize, v: &[f64], tau: f64) {
    // y = K v from the lower triangle: column j gives y[j] its dot product with v below the
    // diagonal, and y[j + 1..] its multiple of v[j].
    let mut y = vec![0.0; n];
    for j in 0..n {
        let col = &w
            .col(j)
            .try_as_col_major()
            .expect("a column of a Mat")
            .as_slice()[j..n];
        let below = &v[j..];
        y[j] += col.iter().zip(below).map(|(a, b)| a * b).sum::<f64>();
        let vj = v[j];
        if vj != 0.0 {
            for (yi, a) in y[j + 1..].iter_mut().zip(&col[1..]) {
                *yi += a * vj;
            }
        }
    }
    let vy: f64 = v.iter().zip(&y).map(|(a, b)| a * b).sum();
    let half = 0.5 * tau * tau * vy;
    for (yi, vi) in y.iter_mut().zip(v) {
        *yi = tau * *yi - half * vi;
    }
    for j in 0..n {
        let col = &mut w
            .col_mut(j)
            .try_as_col_major_mut()
            .expect("a column of a Mat")
            .as_slice_mut()[j..n];
        let (vj, yj) = (v[j], y[j]);
        for ((a, vi), yi) in col.iter_mut().zip(&v[j..]).zip(&y[j..]) {
            *a -= vi * yj + yi * vj;
        }
    }
}

impl Projected {
    /// Factors the system whose lower triangle (tail rows included) `system` holds, consuming
    /// it. `None` when the tail has a zero column or `S` is not numerically positive definite.
    pub(crate) fn factor(mut system: Mat<f64>, n: usize, q: usize) -> Option<Self> {
        let (reflections, r) = tail_qr(&system, n, q)?;
        for k in 0..q {
            let v = reflections.v.col(k);
            let v = v.try_as_col_major().expect("a column of a Mat").as_slice();
            reflect_both_sides(&mut system, n, v, reflections.tau[k]);
        }
        let s = n - q;
        if !cholesky_in_place(system.as_mut().submatrix_mut(q, q, s, s)) {
            return None;
        }
        let l = system.as_ref().submatrix(q, q, s, s);
        if !(0..s).all(|i| l[(i, i)].is_finite()) {
            return None;
        }
        Some(Self {
            n,
            reflections,
            r,
            w: system,
        })
    }

    /// Solves the whole system `[[K, P], [Pᵀ, 0]] [c; a] = [d; e]` in place for the columns of
    /// `x` (`n + q` rows: `d` then `e`; `c` then `a` on return).
    pub(crate) fn solve_in_place(&self, x: MatMut<'_, f64>) {
        let (n, q) = (self.n, self.reflections.tau.len());
        let s = n - q;
        let m = x.ncols();
        let (mut d, mut e) = x.split_at_row_mut(n);
        // t = Qᵀ d; t₁ is kept for the tail coefficients.
        self.reflections.apply_qt(d.rb_mut());
        let t1 = d.rb().subrows(0, q).to_owned();
        // y₁ = R⁻ᵀ e, into the first q rows of d.
        for j in 0..m {
            for i in 0..q {
                let dot: f64 = (0..i).map(|k| self.r[(k, i)] * d[(k, j)]).sum();
                d[(i, j)] = (e[(i, j)] - dot) / self.r[(i, i)];
            }
        }
        let (y1, mut t2) = d.rb_mut().split_at_row_mut(q);
        let w21 = self.w.as_ref().submatrix(q, 0, s, q);
        // S y₂ = t₂ − W₂₁ y₁.
        if q > 0 {
            matmul(t2.rb_mut(), Accum::Add, w21, y1.rb(), -1.0, Par::Seq);
        }
        llt::solve::solve_in_place_with_conj(
            self.w.as_ref().submatrix(q, q, s, s),
            Conj::No,
            t2.rb_mut(),
            Par::Seq,
            MemStack::new(&mut MemBuffer::new(StackReq::EMPTY)),
        );
        // R a = t₁ − W₁₁ y₁ − W₁₂ y₂, with W₁₂ = W₂₁ᵀ and W₁₁ from its lower triangle.
        let mut a = t1;
        if q > 0 {
            matmul(
                a.as_mut(),
                Accum::Add,
                w21.transpose(),
                t2.rb(),
                -1.0,
                Par::Seq,
            );
            for j in 0..m {
                for i in 0..q {
                    let dot: f64 = (0..q)
                        .map(|k| {
                            let w11 = if k <= i {
                                self.w[(i, k)]
                            } else {
                                self.w[(k, i)]
                            };
                            w11 * y1[(k, j)]
                        })
                        .sum();
                    a[(i, j)] -= dot;
                }
                for i in (0..q).rev() {
                    let dot: f64 = (i + 1..q).map(|k| self.r[(i, k)] * a[(k, j)]).sum();
                    a[(i, j)] = (a[(i, j)] - dot) / self.r[(i, i)];
                }
            }
        }
        e.copy_from(&a);
        // c = Q [y₁; y₂].
        self.reflections.apply_q(d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lower triangle of a linear-kernel system with an affine tail over `n` scattered 2-D
    /// centres, and its dense symmetric form.
    fn system(n: usize) -> (Mat<f64>, Mat<f64>) {
        let x = |i: usize| [(i as f64 * 0.7).sin() * 3.0, (i as f64 * 1.3).cos() * 2.0];
        let size = n + 3;
        let mut full = Mat::<f64>::zeros(size, size);
        for i in 0..n {
            for j in 0..n {
                let (p, q) = (x(i), x(j));
                full[(i, j)] = -((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            }
            for (k, v) in [1.0, x(i)[0], x(i)[1]].into_iter().enumerate() {
                full[(n + k, i)] = v;
                full[(i, n + k)] = v;
            }
        }
        let lower = Mat::from_fn(size, size, |i, j| if i >= j { full[(i, j)] } else { 0.0 });
        (lower, full)
    }

    #[test]
    fn solves_the_whole_system_with_a_nonzero_tail_right_hand_side() {
        let n = 40;
        let (lower, full) = system(n);
        let f = Projected::factor(lower, n, 3).expect("definite on the tail's null space");
        let b = Mat::from_fn(n + 3, 4, |i, j| ((i * 5 + j) as f64).sin());
        let mut x = b.clone();
        f.solve_in_place(x.as_mut());
        let residual = &full * &x - &b;
        let worst = (0..n + 3)
            .flat_map(|i| (0..4).map(move |j| (i, j)))
            .map(|(i, j)| residual[(i, j)].abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-10, "residual {worst}");
    }

    #[test]
    fn a_kernel_without_its_minimum_tail_is_refused() {
        // The linear kernel with no tail: the distance matrix has a positive eigenvalue.
        let n = 30;
        let (lower, _) = system(n);
        let kernel_only = lower.as_ref().submatrix(0, 0, n, n).to_owned();
        assert!(Projected::factor(kernel_only, n, 0).is_none());
    }
}
