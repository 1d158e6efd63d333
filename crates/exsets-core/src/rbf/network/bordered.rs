//! A network grown by one centre without a new factorisation: the bordered system
//! `[[A, b], [bᵀ, c]]` solved from `A⁻¹` ([`Rbf::bordered`]).
//!
//! With `z = A⁻¹ b` and the pivot `σ = c − bᵀ z`, the grown system's inverse is
//! `[[A⁻¹ + z zᵀ / σ, −z / σ], [−zᵀ / σ, 1 / σ]]`, and its coefficients are the old ones less
//! `z wᵀ`, with `w = (y − bᵀ C) / σ` the new centre's own: `O(size · (size + m))` instead of a
//! factorisation and a solve of `m` right-hand sides. The tail keeps the old network's
//! normalisation (a new fit would take the grown box's), so the interpolant is the one a new
//! fit gives, to rounding, not its coefficients.

use super::super::params::SolveMethod;
use super::super::simd::all_finite;
use super::super::solve::{Factor, SMALL, system_matrix};
use super::Rbf;

/// Most unknowns a bordered system may have: where a new fit's single-threaded LU is the fast
/// path ([`SMALL`]), so the kept inverse stays small.
const MAX_SIZE: usize = SMALL;

/// Most centres bordered onto one factorisation before a new fit is asked for: rounding in
/// the kept inverse grows with every step.
const MAX_STEPS: usize = 32;

/// Largest 1-norm condition number of a bordered system: beyond it the kept inverse loses
/// digits that a new fit, which refines or falls back to the pseudo-inverse, would keep.
const MAX_CONDITION: f64 = 1e8;

/// The smallest pivot `|σ|` kept, relative to the terms it is the difference of.
const MIN_PIVOT: f64 = 1e-10;

/// What a network grown one centre at a time keeps for the next step, beside its
/// [`Factor::Pinv`], which is then its system matrix's exact inverse: the matrix's column sums
/// of magnitudes, and the centres bordered since the last factorisation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Bordered {
    column_sums: Vec<f64>,
    steps: usize,
}

impl Bordered {
    /// Centres bordered since the network's last factorisation.
    #[cfg(test)]
    fn steps(&self) -> usize {
        self.steps
    }
}

impl Rbf {
    /// This network with one more centre `x`, of value `value`, after its others (the tail's
    /// terms stay last). `kept` is what the previous bordering left ([`Bordered`]), or `None`
    /// for a network that was fitted, whose inverse is then computed from its factorisation.
    ///
    /// `None` where a new fit should decide instead: a system that would exceed [`MAX_SIZE`]
    /// unknowns or [`MAX_STEPS`] borderings, a network not fitted by a direct factorisation
    /// (a pseudo-inverse, or a solve method other than the default), a pivot that cancels
    /// below [`MIN_PIVOT`], a condition number above [`MAX_CONDITION`] or above what the
    /// default solve keeps without refinement, or an input or result that is not finite.
    pub(crate) fn bordered(
        &self,
        kept: Option<&Bordered>,
        x: &[f64],
        value: &[f64],
    ) -> Option<(Self, Bordered)> {
        let (n, size, m) = (self.basis.n(), self.basis.size(), self.m);
        let grown = size + 1;
        if grown > MAX_SIZE
            || self.params.method() != SolveMethod::Auto
            || x.len() != self.basis.dim()
            || value.len() != m
            || !all_finite(x)
            || !all_finite(value)
            || kept.is_some_and(|k| k.steps >= MAX_STEPS || k.column_sums.len() != size)
        {
            return None;
        }
        let started;
        let (inverse, column_sums, steps) = match (kept, &self.factor) {
            (Some(k), Factor::Pinv { inv }) => (inv.as_slice(), k.column_sums.as_slice(), k.steps),
            (Some(_), _) | (None, Factor::Pinv { .. }) => return None,
            (None, factor) => {
                let mut identity = vec![0.0; size * size];
                for i in 0..size {
                    identity[i * size + i] = 1.0;
                }
                let a = system_matrix(&self.basis, self.params.smoothing());
                let sums = (0..size)
                    .map(|j| (0..size).map(|i| a[i * size + j].abs()).sum())
                    .collect::<Vec<f64>>();
                started = (factor.solve_rows_to_vec(&identity, size, size), sums);
                (started.0.as_slice(), started.1.as_slice(), 0)
            }
        };
        // The new column `b` (the kernel at the old centres, then the tail's terms at `x`, in
        // this network's normalisation) and its diagonal entry `c`.
        let mut b = vec![0.0; size];
        self.basis.features_into(x, &mut b);
        let c = self.params.kernel().phi_sq(0.0) + self.params.smoothing();
        let z: Vec<f64> = inverse
            .chunks_exact(size)
            .map(|row| row.iter().zip(&b).map(|(r, v)| r * v).sum())
            .collect();
        let bz: f64 = b.iter().zip(&z).map(|(u, v)| u * v).sum();
        let terms: f64 = b.iter().zip(&z).map(|(u, v)| (u * v).abs()).sum::<f64>() + c.abs();
        let sigma = c - bz;
        if !(sigma.is_finite() && sigma.abs() > MIN_PIVOT * terms) {
            return None;
        }
        // Old unknown `k` moves to `at(k)`: the new centre goes after the old centres.
        let at = |k: usize| if k < n { k } else { k + 1 };
        let mut grown_inverse = vec![0.0; grown * grown];
        for i in 0..size {
            let zi = z[i] / sigma;
            let row = &mut grown_inverse[at(i) * grown..(at(i) + 1) * grown];
            for (j, (&a, &zj)) in inverse[i * size..(i + 1) * size].iter().zip(&z).enumerate() {
                row[at(j)] = a + zi * zj;
            }
            row[n] = -zi;
        }
        for (j, &zj) in z.iter().enumerate() {
            grown_inverse[n * grown + at(j)] = -zj / sigma;
        }
        grown_inverse[n * grown + n] = 1.0 / sigma;
        let mut sums = vec![0.0; grown];
        for (k, (&s, &bk)) in column_sums.iter().zip(&b).enumerate() {
            sums[at(k)] = s + bk.abs();
        }
        sums[n] = b.iter().map(|v| v.abs()).sum::<f64>() + c.abs();
        let norm = sums.iter().copied().fold(0.0, f64::max);
        let mut inverse_sums = vec![0.0; grown];
        for row in grown_inverse.chunks_exact(grown) {
            for (s, v) in inverse_sums.iter_mut().zip(row) {
                *s += v.abs();
            }
        }
        let condition = norm * inverse_sums.iter().copied().fold(0.0, f64::max);
        let largest = MAX_CONDITION.min(0.1 / self.params.tolerance());
        if condition.is_nan() || condition > largest {
            return None;
        }
        // The coefficients: the new centre's row `w`, the others less `z wᵀ`.
        let old = &self.coeffs;
        let mut w = value.to_vec();
        for (&bk, row) in b.iter().zip(old.chunks_exact(m)) {
            for (wj, &o) in w.iter_mut().zip(row) {
                *wj -= bk * o;
            }
        }
        for wj in &mut w {
            *wj /= sigma;
        }
        let mut coeffs = vec![0.0; grown * m];
        for (k, (&zk, row)) in z.iter().zip(old.chunks_exact(m)).enumerate() {
            let out = &mut coeffs[at(k) * m..(at(k) + 1) * m];
            for ((o, &r), &wj) in out.iter_mut().zip(row).zip(&w) {
                *o = r - zk * wj;
            }
        }
        coeffs[n * m..(n + 1) * m].copy_from_slice(&w);
        if !all_finite(&coeffs) || !all_finite(&grown_inverse) {
            return None;
        }
        Some((
            Self {
                params: self.params,
                basis: self.basis.with_centre(x),
                coeffs,
                m,
                factor: Factor::Pinv { inv: grown_inverse },
                condition,
            },
            Bordered {
                column_sums: sums,
                steps: steps + 1,
            },
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::{Kernel, RbfParams, Tail};

    fn points(n: usize, dim: usize) -> Vec<Vec<f64>> {
        let mut rng = crate::rng::SplitMix64::new(7);
        (0..n)
            .map(|_| (0..dim).map(|_| rng.uniform() * 4.0 - 2.0).collect())
            .collect()
    }

    fn values(xs: &[Vec<f64>], m: usize) -> Vec<Vec<f64>> {
        xs.iter()
            .map(|x| {
                (0..m)
                    .map(|j| (x.iter().sum::<f64>() * (j as f64 + 1.0)).sin() + x[0] * x[0])
                    .collect()
            })
            .collect()
    }

    /// Grown a centre at a time from a fit of the first few, with a new fit wherever
    /// bordering declines, the network answers as a fit of all its centres does, to rounding:
    /// kernels with and without a value at zero, each tail, smoothing. The paper's kernel
    /// declines only at the step limit; the Gaussian's system grows too ill-conditioned.
    #[test]
    fn a_network_grown_a_centre_at_a_time_answers_as_a_new_fit_does() {
        for (kernel, tail, smoothing) in [
            (Kernel::Linear, Tail::Affine, 0.0),
            (Kernel::ThinPlate, Tail::Affine, 0.0),
            (Kernel::Gaussian { epsilon: 0.7 }, Tail::None, 0.0),
            (Kernel::Multiquadric { epsilon: 1.0 }, Tail::Constant, 0.0),
            (Kernel::Linear, Tail::Affine, 1e-3),
        ] {
            let params = RbfParams::new(kernel)
                .with_tail(tail)
                .with_smoothing(smoothing);
            for dim in [2, 3] {
                let xs = points(80, dim);
                let ys = values(&xs, 5);
                let first = 8;
                let mut net = Rbf::fit(&params, &xs[..first], &ys[..first]).unwrap();
                let mut kept: Option<Bordered> = None;
                let (mut bordered, mut declined) = (0, 0);
                for k in first..xs.len() {
                    let steps = kept.as_ref().map_or(0, Bordered::steps);
                    match net.bordered(kept.as_ref(), &xs[k], &ys[k]) {
                        Some((grown, next)) => {
                            assert_eq!(next.steps(), steps + 1);
                            (net, kept) = (grown, Some(next));
                            bordered += 1;
                        }
                        None => {
                            net = Rbf::fit(&params, &xs[..=k], &ys[..=k]).unwrap();
                            kept = None;
                            declined += 1;
                        }
                    }
                }
                let case = format!("{kernel:?} {tail:?} {dim}-D");
                if kernel == Kernel::Linear {
                    assert_eq!(declined, (xs.len() - first) / (MAX_STEPS + 1), "{case}");
                }
                assert!(bordered > 0, "{case}: {declined} declined");
                let fresh = Rbf::fit(&params, &xs, &ys).unwrap();
                assert_eq!(net.centres(), fresh.centres());
                for q in points(25, dim) {
                    let q: Vec<f64> = q.iter().map(|v| 1.2 * v).collect();
                    let (a, b) = (net.eval(&q).unwrap(), fresh.eval(&q).unwrap());
                    for (u, v) in a.iter().zip(&b) {
                        assert!(
                            (u - v).abs() <= 1e-8 * (1.0 + v.abs()),
                            "{case}: {u} against {v}"
                        );
                    }
                }
            }
        }
    }

    /// A repeated centre makes the bordered system singular: no network, a new fit decides.
    #[test]
    fn a_repeated_centre_is_left_to_a_new_fit() {
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let xs = points(10, 2);
        let ys = values(&xs, 3);
        let net = Rbf::fit(&params, &xs, &ys).unwrap();
        assert!(net.bordered(None, &xs[4], &ys[4]).is_none());
        assert!(net.bordered(None, &[f64::NAN, 0.0], &ys[4]).is_none());
        assert!(net.bordered(None, &xs[4][..1], &ys[4]).is_none());
    }
}
