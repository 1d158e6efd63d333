//! A fitted RBF network `ŷ(x) = Σ_i c_i f(|x − x_i|) + p(x)`.

use rayon::prelude::*;

use super::basis::{Basis, check_rows};
use super::error::RbfError;
use super::kernel::{Kernel, Tail};
use super::params::{RbfParams, Solver, ValidRbfParams};
use super::simd::{Coefficient, all_finite};
use super::solve::{Factor, solve};

mod bordered;
mod leave_out;

pub(crate) use bordered::Bordered;

/// Queries per block in batch evaluation. Fixed, so a batch's result does not depend on the
/// number of threads.
const BATCH_BLOCK: usize = 128;

/// Batches with at least this many multiply-adds are spread over rayon's threads.
const PARALLEL_WORK: usize = 1 << 20;

/// A fitted RBF network: the paper's `C = D R⁺` (Darrell 1998, §2), optionally with a
/// polynomial tail and smoothing.
///
/// Coefficients are stored row-major, one contiguous row of `m` outputs per centre and then
/// per tail term, so evaluation is the streaming sum `out = Σ_k v_k(x) · C_k` with
/// `v(x) = [f(|x − x_1|), …, f(|x − x_n|), 1, x…]`.
///
/// ```
/// use exsets_core::rbf::{Kernel, Rbf, RbfParams, Tail};
/// let centres = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
/// let values = [[0.0], [1.0], [2.0], [4.0]];
/// let rbf = Rbf::fit(&RbfParams::new(Kernel::Linear).with_tail(Tail::Affine), &centres, &values)?;
/// assert!((rbf.eval(&[1.0, 0.0])?[0] - 1.0).abs() < 1e-12);
/// # Ok::<(), exsets_core::rbf::RbfError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Rbf {
    params: ValidRbfParams,
    basis: Basis,
    coeffs: Vec<f64>,
    m: usize,
    factor: Factor,
    condition: f64,
}

impl Rbf {
    /// Fits a network to `values[i]` at `centres[i]`.
    ///
    /// # Errors
    ///
    /// Any parameter error of [`RbfParams::check`]; [`RbfError::NoCentres`],
    /// [`RbfError::ZeroDimension`], [`RbfError::CentreDimension`], [`RbfError::ValueCount`],
    /// [`RbfError::ZeroWidth`], [`RbfError::ValueWidth`] and [`RbfError::NonFinite`] for
    /// malformed data; [`RbfError::TooFewCentres`] and [`RbfError::TailRankDeficient`] when
    /// the centres do not determine the tail; [`RbfError::SolveFailed`] if the
    /// eigendecomposition behind the pseudo-inverse does not converge; [`RbfError::NonFiniteFit`]
    /// when the values or kernel values are too large for finite coefficients.
    pub fn fit<P, V>(params: &RbfParams, centres: &[P], values: &[V]) -> Result<Self, RbfError>
    where
        P: AsRef<[f64]>,
        V: AsRef<[f64]>,
    {
        let params = params.validate()?;
        let basis = Basis::new(params.kernel(), params.tail(), centres)?;
        if values.len() != centres.len() {
            return Err(RbfError::ValueCount {
                expected: centres.len(),
                found: values.len(),
            });
        }
        let m = check_rows(values, "values")?;
        let mut rhs = vec![0.0; basis.size() * m];
        for (row, v) in rhs.chunks_exact_mut(m).zip(values) {
            row.copy_from_slice(v.as_ref());
        }
        Self::from_rhs(params, basis, rhs, m)
    }

    /// Fits to a right-hand side already laid out row-major `(n + q) × m`.
    pub(crate) fn from_rhs(
        params: ValidRbfParams,
        basis: Basis,
        rhs: Vec<f64>,
        m: usize,
    ) -> Result<Self, RbfError> {
        let q = basis.q();
        if q > 0 {
            let rank = basis.tail_rank()?;
            if rank < q {
                return Err(RbfError::TailRankDeficient {
                    tail: basis.tail(),
                    rank,
                    needed: q,
                });
            }
        }
        let sol = solve(&basis, &params, rhs, m)?;
        if !all_finite(&sol.coeffs) {
            return Err(RbfError::NonFiniteFit);
        }
        Ok(Self {
            params,
            basis,
            coeffs: sol.coeffs,
            m,
            factor: sol.factor,
            condition: sol.condition,
        })
    }

    /// Evaluates the network at `x` into `out` (length [`Rbf::n_outputs`]), without allocating.
    ///
    /// # Errors
    ///
    /// [`RbfError::QueryDimension`] or [`RbfError::NonFinite`] for a bad query,
    /// [`RbfError::OutputLength`] when `out` has the wrong length, [`RbfError::NonFiniteOutput`]
    /// when the output overflows (`out` then holds it as computed).
    pub fn eval_into(&self, x: &[f64], out: &mut [f64]) -> Result<(), RbfError> {
        self.eval_with(&self.coeffs, x, out)
    }

    /// [`Rbf::eval_into`] with `coeffs` in place of the network's own (laid out alike, in
    /// double or single precision).
    pub(crate) fn eval_with<C: Coefficient>(
        &self,
        coeffs: &[C],
        x: &[f64],
        out: &mut [f64],
    ) -> Result<(), RbfError> {
        debug_assert_eq!(coeffs.len(), self.coeffs.len());
        self.basis.check_input(x, 0)?;
        if out.len() != self.m {
            return Err(RbfError::OutputLength {
                buffer: "out",
                expected: self.m,
                found: out.len(),
            });
        }
        self.basis.combine(x, coeffs, out);
        if all_finite(out) {
            Ok(())
        } else {
            Err(RbfError::NonFiniteOutput)
        }
    }

    /// [`Rbf::eval_into`] at four queries at once, `out` row-major `4 × m`: each output bit for
    /// bit what `eval_into` gives it, with the coefficients read once for all four.
    ///
    /// # Errors
    ///
    /// As [`Rbf::eval_into`]; [`RbfError::QueryDimension`] and [`RbfError::NonFinite`] name
    /// the first bad query.
    pub(crate) fn eval4_into(&self, xs: [&[f64]; 4], out: &mut [f64]) -> Result<(), RbfError> {
        for (index, x) in xs.iter().enumerate() {
            self.basis.check_input(x, index)?;
        }
        if out.len() != 4 * self.m {
            return Err(RbfError::OutputLength {
                buffer: "out",
                expected: 4 * self.m,
                found: out.len(),
            });
        }
        self.basis.combine4(xs, &self.coeffs, out);
        if all_finite(out) {
            Ok(())
        } else {
            Err(RbfError::NonFiniteOutput)
        }
    }

    /// Evaluates the network at `x`.
    ///
    /// # Errors
    ///
    /// As [`Rbf::eval_into`].
    pub fn eval(&self, x: &[f64]) -> Result<Vec<f64>, RbfError> {
        let mut out = vec![0.0; self.m];
        self.eval_into(x, &mut out)?;
        Ok(out)
    }

    /// Evaluates the network at every query; the result is row-major `queries.len() × m`.
    ///
    /// Large batches run in parallel (rayon) as blocked matrix products of the feature
    /// matrix with the coefficients; the result is identical whatever the thread count, and
    /// equals [`Rbf::eval`] per query to rounding.
    ///
    /// # Errors
    ///
    /// [`RbfError::QueryDimension`] or [`RbfError::NonFinite`] naming the first bad query,
    /// [`RbfError::NonFiniteOutput`] when an output overflows.
    pub fn eval_batch<P: AsRef<[f64]> + Sync>(&self, queries: &[P]) -> Result<Vec<f64>, RbfError> {
        let mut out = vec![0.0; queries.len() * self.m];
        self.eval_batch_into(queries, &mut out)?;
        Ok(out)
    }

    /// [`Rbf::eval_batch`] into a caller buffer of length `queries.len() × m`.
    ///
    /// # Errors
    ///
    /// As [`Rbf::eval_batch`], and [`RbfError::OutputLength`] for a wrong-sized `out`.
    pub fn eval_batch_into<P: AsRef<[f64]> + Sync>(
        &self,
        queries: &[P],
        out: &mut [f64],
    ) -> Result<(), RbfError> {
        let expected = queries.len() * self.m;
        if out.len() != expected {
            return Err(RbfError::OutputLength {
                buffer: "out",
                expected,
                found: out.len(),
            });
        }
        for (index, x) in queries.iter().enumerate() {
            self.basis.check_input(x.as_ref(), index)?;
        }
        let size = self.basis.size();
        let work = queries.len() * size * self.m;
        let block = |(qs, os): (&[P], &mut [f64])| self.eval_block(qs, os);
        if work >= PARALLEL_WORK {
            queries
                .par_chunks(BATCH_BLOCK)
                .zip(out.par_chunks_mut(BATCH_BLOCK * self.m))
                .for_each(block);
        } else {
            queries
                .chunks(BATCH_BLOCK)
                .zip(out.chunks_mut(BATCH_BLOCK * self.m))
                .for_each(block);
        }
        if all_finite(out) {
            Ok(())
        } else {
            Err(RbfError::NonFiniteOutput)
        }
    }

    /// One block of checked queries.
    fn eval_block<P: AsRef<[f64]>>(&self, queries: &[P], out: &mut [f64]) {
        let size = self.basis.size();
        let m = self.m;
        if size < 48 || queries.len() < 8 {
            for (x, o) in queries.iter().zip(out.chunks_exact_mut(m)) {
                self.basis.combine(x.as_ref(), &self.coeffs, o);
            }
            return;
        }
        let mut features = vec![0.0; queries.len() * size];
        for (x, f) in queries.iter().zip(features.chunks_exact_mut(size)) {
            self.basis.features_into(x.as_ref(), f);
        }
        faer::linalg::matmul::matmul(
            faer::MatMut::from_row_major_slice_mut(out, queries.len(), m),
            faer::Accum::Replace,
            faer::MatRef::from_row_major_slice(&features, queries.len(), size),
            faer::MatRef::from_row_major_slice(&self.coeffs, size, m),
            1.0,
            faer::Par::Seq,
        );
    }

    /// The cardinal weights `b(x)` at `x`: `ŷ(x) = Σ_i b_i(x) y_i` for this network's values
    /// `y_i` (one solve against the kept factorisation, O(n²)). For many queries against large
    /// outputs prefer [`crate::rbf::CardinalRbf`], which precomputes them.
    ///
    /// # Errors
    ///
    /// [`RbfError::QueryDimension`] or [`RbfError::NonFinite`] for a bad query.
    pub fn weights(&self, x: &[f64]) -> Result<Vec<f64>, RbfError> {
        self.basis.check_input(x, 0)?;
        let mut v = vec![0.0; self.basis.size()];
        self.basis.features_into(x, &mut v);
        // b = (A⁻¹ v)[..n] because A is symmetric.
        self.factor.solve_vec(&mut v);
        v.truncate(self.basis.n());
        Ok(v)
    }

    /// The centres, kernel and tail.
    pub(crate) fn basis(&self) -> &Basis {
        &self.basis
    }

    /// Number of centres `n`.
    #[must_use]
    pub fn n_centres(&self) -> usize {
        self.basis.n()
    }

    /// Parameter dimension `d`.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.basis.dim()
    }

    /// Output width `m`.
    #[must_use]
    pub fn n_outputs(&self) -> usize {
        self.m
    }

    /// The kernel.
    #[must_use]
    pub fn kernel(&self) -> Kernel {
        self.basis.kernel()
    }

    /// The polynomial tail.
    #[must_use]
    pub fn tail(&self) -> Tail {
        self.basis.tail()
    }

    /// The parameters this network was fitted with.
    #[must_use]
    pub fn params(&self) -> RbfParams {
        self.params.into()
    }

    /// The centres, row-major `n × d`.
    #[must_use]
    pub fn centres(&self) -> &[f64] {
        self.basis.centres()
    }

    /// The coefficients, row-major `(n + q) × m`: rows `0..n` multiply the signed kernel φ
    /// (see [`Kernel`]), then the tail rows (constant, then one per coordinate, normalised as
    /// `(x − shift) / scale` over the centres' bounding box, as scipy does).
    #[must_use]
    pub fn coefficients(&self) -> &[f64] {
        &self.coeffs
    }

    /// Which solver the fit used: the direct factorisation unless it failed or its residual
    /// was too large for the values (see [`crate::rbf::SolveMethod::Auto`]).
    #[must_use]
    pub fn solver(&self) -> Solver {
        self.factor.solver()
    }

    /// Condition estimate of the system matrix: the 1-norm estimate `‖A‖₁ · est(‖A⁻¹‖₁)`
    /// (Hager–Higham) after a direct factorisation, or the exact 2-norm condition
    /// `max |λ| / min |λ|` after the pseudo-inverse (infinite for a singular system).
    ///
    /// A large estimate with a direct [`Rbf::solver`] is not an inaccurate fit: the
    /// factorisation was kept because its residual showed the solve backward stable (see
    /// [`crate::rbf::SolveMethod::Auto`]); it is the coefficients, not the interpolant, that
    /// are then sensitive to rounding.
    #[must_use]
    pub fn condition_estimate(&self) -> f64 {
        self.condition
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::params::SolveMethod;

    fn grid(k: usize) -> Vec<[f64; 2]> {
        (0..k * k)
            .map(|i| {
                [
                    (i % k) as f64 / k as f64,
                    (i / k) as f64 / k as f64 + 0.01 * (i % 3) as f64,
                ]
            })
            .collect()
    }

    fn values(centres: &[[f64; 2]], m: usize) -> Vec<Vec<f64>> {
        centres
            .iter()
            .map(|c| {
                (0..m)
                    .map(|j| (c[0] * (j + 1) as f64).sin() + c[1] * c[1])
                    .collect()
            })
            .collect()
    }

    #[test]
    fn input_errors_name_the_field() {
        let p = RbfParams::default();
        let none: [[f64; 2]; 0] = [];
        assert_eq!(Rbf::fit(&p, &none, &none).unwrap_err(), RbfError::NoCentres);
        let c = [vec![0.0, 0.0], vec![1.0]];
        assert_eq!(
            Rbf::fit(&p, &c, &[[1.0], [2.0]]).unwrap_err(),
            RbfError::CentreDimension {
                index: 1,
                expected: 2,
                found: 1
            }
        );
        let c = [[0.0, 0.0], [1.0, f64::NAN]];
        assert!(matches!(
            Rbf::fit(&p, &c, &[[1.0], [2.0]]).unwrap_err(),
            RbfError::NonFinite {
                field: "centres",
                index: 1,
                component: 1,
                ..
            }
        ));
        let c = [[0.0, 0.0], [1.0, 0.0]];
        assert_eq!(
            Rbf::fit(&p, &c, &[[1.0]]).unwrap_err(),
            RbfError::ValueCount {
                expected: 2,
                found: 1
            }
        );
        assert!(matches!(
            Rbf::fit(&p, &c, &[vec![1.0], vec![f64::INFINITY]]).unwrap_err(),
            RbfError::NonFinite {
                field: "values",
                index: 1,
                component: 0,
                ..
            }
        ));
        assert_eq!(
            Rbf::fit(&p, &c, &[vec![1.0], vec![1.0, 2.0]]).unwrap_err(),
            RbfError::ValueWidth {
                index: 1,
                expected: 1,
                found: 2
            }
        );
        let empty: [Vec<f64>; 2] = [vec![], vec![]];
        assert_eq!(
            Rbf::fit(&p, &empty, &[[1.0], [2.0]]).unwrap_err(),
            RbfError::ZeroDimension { index: 0 }
        );
        let bad = RbfParams::new(Kernel::Gaussian { epsilon: 0.0 });
        assert!(matches!(
            Rbf::fit(&bad, &c, &[[1.0], [2.0]]),
            Err(RbfError::InvalidShape { .. })
        ));

        let rbf = Rbf::fit(&p, &c, &[[1.0], [2.0]]).unwrap();
        assert_eq!(
            rbf.eval(&[0.0]).unwrap_err(),
            RbfError::QueryDimension {
                index: 0,
                expected: 2,
                found: 1
            }
        );
        assert!(matches!(
            rbf.eval(&[0.0, f64::NAN]),
            Err(RbfError::NonFinite { field: "query", .. })
        ));
        let mut out = [0.0; 2];
        assert_eq!(
            rbf.eval_into(&[0.0, 0.0], &mut out).unwrap_err(),
            RbfError::OutputLength {
                buffer: "out",
                expected: 1,
                found: 2
            }
        );
        assert_eq!(
            rbf.eval_batch(&[vec![0.0, 0.0], vec![1.0]]).unwrap_err(),
            RbfError::QueryDimension {
                index: 1,
                expected: 2,
                found: 1
            }
        );
    }

    #[test]
    fn tail_needs_enough_independent_centres() {
        let p = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let two = [[0.0, 0.0], [1.0, 0.0]];
        assert_eq!(
            Rbf::fit(&p, &two, &[[1.0], [2.0]]).unwrap_err(),
            RbfError::TooFewCentres {
                tail: Tail::Affine,
                dim: 2,
                needed: 3,
                found: 2
            }
        );
        let collinear = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]];
        assert_eq!(
            Rbf::fit(&p, &collinear, &[[1.0], [2.0], [0.0], [1.0]]).unwrap_err(),
            RbfError::TailRankDeficient {
                tail: Tail::Affine,
                rank: 2,
                needed: 3
            }
        );
        // A constant tail is fine on the same centres.
        let p = RbfParams::new(Kernel::Linear).with_tail(Tail::Constant);
        assert!(Rbf::fit(&p, &collinear, &[[1.0], [2.0], [0.0], [1.0]]).is_ok());
    }

    /// The regressions: values near `f64::MAX` fitted "successfully" and then gave NaN, and a
    /// finite network could overflow at a far query. Neither leaves the library as a number.
    #[test]
    fn nothing_non_finite_leaves_a_fit_or_a_query() {
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let centres = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        // A multiquadric of shape 1e160: its kernel values overflow at every distance.
        let steep = RbfParams::new(Kernel::Multiquadric { epsilon: 1e160 }).with_tail(Tail::Affine);
        let values = [[1.0], [2.0], [3.0], [4.0]];
        assert_eq!(
            Rbf::fit(&steep, &centres, &values).unwrap_err(),
            RbfError::NonFiniteFit
        );
        // Values near f64::MAX fit, but no query gives a non-finite number.
        let huge = [[1.2e308], [-1.2e308], [1.2e308], [-1.2e308]];
        if let Ok(net) = Rbf::fit(&params, &centres, &huge) {
            let mut out = [0.0];
            for q in [[0.5, 0.5], [3.0, -2.0], [1e6, 1e6]] {
                match net.eval_into(&q, &mut out) {
                    Ok(()) => assert!(out[0].is_finite()),
                    Err(e) => assert_eq!(e, RbfError::NonFiniteOutput),
                }
            }
        }
        let big = [[1e300], [-1e300], [-1e300], [1e300]];
        let net = Rbf::fit(&params, &centres, &big).unwrap();
        let mut out = [0.0];
        assert!(net.eval_into(&[0.5, 0.5], &mut out).is_ok() && out[0].is_finite());
        let far = [1e140, -1e140];
        assert_eq!(
            net.eval_into(&far, &mut out).unwrap_err(),
            RbfError::NonFiniteOutput
        );
        assert_eq!(
            net.eval_batch(&[[0.5, 0.5], far]).unwrap_err(),
            RbfError::NonFiniteOutput
        );
    }

    #[test]
    fn duplicate_centres_fall_back_to_the_pseudo_inverse() {
        let c = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let v = [[0.0], [1.0], [3.0], [2.0]];
        let rbf = Rbf::fit(&RbfParams::default(), &c, &v).unwrap();
        assert_eq!(rbf.solver(), Solver::PseudoInverse);
        assert!(rbf.condition_estimate() > 1e12);
        // Least squares averages the duplicate's two values.
        assert!((rbf.eval(&[1.0, 0.0]).unwrap()[0] - 2.0).abs() < 1e-9);
        assert!((rbf.eval(&[0.0, 1.0]).unwrap()[0] - 2.0).abs() < 1e-9);
    }

    /// Issue #36: the solve's residual, not the condition estimate, sends a fit to the
    /// pseudo-inverse. A centre 1e-13 from another makes the estimate huge; with the same value
    /// the LU is backward stable and kept, with another value no solve fits both and the
    /// pseudo-inverse averages them.
    #[test]
    fn nearly_repeated_centres_keep_the_lu_unless_their_values_differ() {
        let mut c = grid(5);
        c.push([c[7][0] + 1e-13, c[7][1]]);
        let mut v = values(&c[..25], 2);
        v.push(v[7].clone());
        let p = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let rbf = Rbf::fit(&p, &c, &v).unwrap();
        assert_eq!(rbf.solver(), Solver::Lu);
        assert!(
            rbf.condition_estimate() > 1e11,
            "{}",
            rbf.condition_estimate()
        );
        for (ci, vi) in c.iter().zip(&v) {
            let y = rbf.eval(ci).unwrap();
            assert!(y.iter().zip(vi).all(|(a, b)| (a - b).abs() < 1e-12));
        }
        v[25][0] += 1.0;
        let rbf = Rbf::fit(&p, &c, &v).unwrap();
        assert_eq!(rbf.solver(), Solver::PseudoInverse);
        let y = rbf.eval(&c[7]).unwrap();
        assert!(
            (y[0] - (v[7][0] + 0.5)).abs() < 1e-6,
            "{} vs {}",
            y[0],
            v[7][0] + 0.5
        );
        assert!((y[1] - v[7][1]).abs() < 1e-6);
    }

    /// Issue #36: huge smoothing gives the least-squares polynomial (here affine data, so the
    /// plane itself) through the direct factorisation, small and large, although its condition
    /// estimate is far beyond the pseudo-inverse's cut, which had lost the plane.
    #[test]
    fn huge_smoothing_keeps_the_direct_solve_and_gives_the_plane() {
        let plane = |x: &[f64; 2]| 1.0 + 2.0 * x[0] - x[1];
        for (k, direct) in [(5, Solver::Lu), (14, Solver::ProjectedCholesky)] {
            let c = grid(k);
            let v: Vec<[f64; 1]> = c.iter().map(|x| [plane(x)]).collect();
            let p = RbfParams::new(Kernel::ThinPlate)
                .with_tail(Tail::Affine)
                .with_smoothing(1e12);
            let rbf = Rbf::fit(&p, &c, &v).unwrap();
            assert_eq!(rbf.solver(), direct);
            assert!(
                rbf.condition_estimate() > 1e11,
                "{}",
                rbf.condition_estimate()
            );
            for x in [[0.33, 0.71], [0.05, 0.9], [1.2, -0.1]] {
                let y = rbf.eval(&x).unwrap()[0];
                assert!(
                    (y - plane(&x)).abs() < 1e-9,
                    "k = {k}: {y} vs {}",
                    plane(&x)
                );
            }
        }
    }

    #[test]
    fn lu_and_pseudo_inverse_agree_small_and_large() {
        // k = 14: 196 centres, above the small-LU threshold: the projected Cholesky where the
        // kernel has its minimum tail (or is positive definite), LBLᵀ where it lacks it.
        let gaussian = Kernel::Gaussian { epsilon: 15.0 };
        for (k, kernel, tail, direct) in [
            (4, Kernel::Linear, Tail::Constant, Solver::Lu),
            (
                14,
                Kernel::Linear,
                Tail::Constant,
                Solver::ProjectedCholesky,
            ),
            (
                14,
                Kernel::ThinPlate,
                Tail::Affine,
                Solver::ProjectedCholesky,
            ),
            (14, gaussian, Tail::None, Solver::ProjectedCholesky),
            (14, Kernel::Linear, Tail::None, Solver::Lblt),
        ] {
            let c = grid(k);
            let v = values(&c, 5);
            let p = RbfParams::new(kernel).with_tail(tail);
            let lu = Rbf::fit(&p, &c, &v).unwrap();
            let pinv = Rbf::fit(&p.with_method(SolveMethod::PseudoInverse), &c, &v).unwrap();
            assert_eq!(lu.solver(), direct, "{kernel:?}, {tail:?}");
            assert_eq!(pinv.solver(), Solver::PseudoInverse);
            assert!(lu.condition_estimate().is_finite() && lu.condition_estimate() >= 1.0);
            for x in [[0.33, 0.71], [0.05, 0.9], [1.2, -0.1]] {
                let (a, b) = (lu.eval(&x).unwrap(), pinv.eval(&x).unwrap());
                for (p, q) in a.iter().zip(&b) {
                    assert!((p - q).abs() < 1e-8, "{kernel:?}: {p} vs {q}");
                }
                let (wa, wb) = (lu.weights(&x).unwrap(), pinv.weights(&x).unwrap());
                for (p, q) in wa.iter().zip(&wb) {
                    assert!((p - q).abs() < 1e-8, "k={k}: weight {p} vs {q}");
                }
            }
            for (ci, vi) in c.iter().zip(&v) {
                let y = lu.eval(ci).unwrap();
                assert!((y[0] - vi[0]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_large_fit_is_the_same_on_one_thread_or_two_and_falls_back_on_a_repeated_centre() {
        // 196 centres + an affine tail: the large path (the projected Cholesky, the solve in two
        // halves).
        let c = grid(14);
        let p = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        for m in [1, 2, 7] {
            let v = values(&c, m);
            let fit = |threads| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap()
                    .install(|| Rbf::fit(&p, &c, &v).unwrap())
            };
            let (one, two) = (fit(1), fit(2));
            assert_eq!(one.solver(), Solver::ProjectedCholesky);
            assert_eq!(one.coeffs, two.coeffs, "m = {m}");
            assert_eq!(one.condition_estimate(), two.condition_estimate());
            for (ci, vi) in c.iter().zip(&v) {
                let y = one.eval(ci).unwrap();
                assert!(
                    y.iter().zip(vi).all(|(a, b)| (a - b).abs() < 1e-9),
                    "m = {m}"
                );
            }
        }
        let mut repeated = c.clone();
        repeated.push(c[7]);
        let mut v = values(&c, 3);
        v.push(vec![5.0; 3]);
        let rbf = Rbf::fit(&p, &repeated, &v).unwrap();
        assert_eq!(rbf.solver(), Solver::PseudoInverse);
    }

    #[test]
    fn batch_matches_single_and_ignores_thread_count() {
        let c = grid(8);
        let v = values(&c, 40);
        let rbf = Rbf::fit(
            &RbfParams::new(Kernel::ThinPlate).with_tail(Tail::Affine),
            &c,
            &v,
        )
        .unwrap();
        let queries: Vec<[f64; 2]> = (0..700)
            .map(|i| [(i as f64 * 0.618).fract(), (i as f64 * 0.377).fract()])
            .collect();
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| rbf.eval_batch(&queries).unwrap())
        };
        let one = run(1);
        assert_eq!(one, run(3));
        for (q, row) in queries.iter().zip(one.chunks_exact(40)) {
            let single = rbf.eval(q).unwrap();
            for (a, b) in single.iter().zip(row) {
                assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()));
            }
        }
    }

    #[test]
    fn four_queries_at_once_are_four_single_queries_bit_for_bit() {
        // More centres than one feature chunk, outputs that are not a whole number of vectors.
        let c = grid(9);
        for (kernel, tail, m) in [
            (Kernel::Linear, Tail::Constant, 128),
            (Kernel::ThinPlate, Tail::Affine, 37),
            (Kernel::Gaussian { epsilon: 2.0 }, Tail::None, 3),
        ] {
            let v = values(&c, m);
            let p = RbfParams::new(kernel).with_tail(tail);
            let rbf = Rbf::fit(&p, &c, &v).unwrap();
            let qs = [[0.1, 0.9], [0.5, 0.5], [0.33, 0.02], [1.2, -0.3]];
            let mut four = vec![0.0; 4 * m];
            rbf.eval4_into([&qs[0][..], &qs[1][..], &qs[2][..], &qs[3][..]], &mut four)
                .unwrap();
            for (q, row) in qs.iter().zip(four.chunks_exact(m)) {
                let single = rbf.eval(q).unwrap();
                assert!(
                    single
                        .iter()
                        .zip(row)
                        .all(|(a, b)| a.to_bits() == b.to_bits())
                );
            }
            let bad = [&qs[0][..], &qs[1][..], &[f64::NAN, 0.0][..], &qs[3][..]];
            assert!(matches!(
                rbf.eval4_into(bad, &mut four),
                Err(RbfError::NonFinite { index: 2, .. })
            ));
            assert!(matches!(
                rbf.eval4_into(
                    [&qs[0][..], &qs[1][..], &qs[2][..], &qs[3][..]],
                    &mut four[..m]
                ),
                Err(RbfError::OutputLength { .. })
            ));
        }
    }

    #[test]
    fn weights_blend_values_like_eval() {
        let c = grid(5);
        let v = values(&c, 3);
        let rbf = Rbf::fit(
            &RbfParams::new(Kernel::Gaussian { epsilon: 2.0 }).with_smoothing(0.01),
            &c,
            &v,
        )
        .unwrap();
        let x = [0.41, 0.27];
        let b = rbf.weights(&x).unwrap();
        assert_eq!(b.len(), 25);
        let y = rbf.eval(&x).unwrap();
        for j in 0..3 {
            let blended: f64 = b.iter().zip(&v).map(|(w, vi)| w * vi[j]).sum();
            assert!((blended - y[j]).abs() < 1e-10);
        }
    }

    #[test]
    fn wide_outputs_and_one_dimension() {
        let c: Vec<[f64; 1]> = (0..7).map(|i| [i as f64 * 0.3]).collect();
        let v: Vec<Vec<f64>> = c
            .iter()
            .map(|x| (0..1000).map(|j| x[0] * j as f64).collect())
            .collect();
        let rbf = Rbf::fit(
            &RbfParams::new(Kernel::Cubic).with_tail(Tail::Affine),
            &c,
            &v,
        )
        .unwrap();
        // Linear data with an affine tail: exact everywhere.
        let y = rbf.eval(&[0.77]).unwrap();
        for (j, yj) in y.iter().enumerate() {
            assert!((yj - 0.77 * j as f64).abs() < 1e-9 * (1.0 + j as f64));
        }
        assert_eq!(rbf.n_outputs(), 1000);
        assert_eq!(rbf.dim(), 1);
        assert_eq!(rbf.n_centres(), 7);
        assert_eq!(rbf.coefficients().len(), (7 + 2) * 1000);
    }

    #[test]
    fn left_out_runs_are_missed_as_refits_without_them_miss() {
        use crate::rbf::{Kernel, Tail};
        let centres = grid(5);
        let values = values(&centres, 3);
        // Runs follow a shuffled order, as a trajectory's would.
        let order: Vec<usize> = (0..centres.len())
            .map(|i| (i * 7) % centres.len())
            .collect();
        for (kernel, tail) in [
            (Kernel::Linear, Tail::Affine),
            (Kernel::ThinPlate, Tail::Affine),
            (Kernel::Cubic, Tail::Constant),
            (Kernel::Gaussian { epsilon: 2.0 }, Tail::None),
        ] {
            let params = RbfParams::new(kernel).with_tail(tail);
            let net = Rbf::fit(&params, &centres, &values).unwrap();
            let runs = net.leave_runs_out_residuals(&order, &[1, 3, 25, 26, 0]);
            assert_eq!(
                runs.iter().map(Vec::len).collect::<Vec<_>>(),
                [25, 23, 1, 0, 0]
            );
            // Width 1 is the single leave-out; the run of every centre leaves nothing to fit.
            for (s, run) in runs[0].iter().enumerate() {
                let single = net.leave_one_out_residuals()[order[s]].unwrap();
                let r = run.as_ref().unwrap()[0];
                assert!(
                    (r - single).abs() <= 1e-9 * single.max(1.0),
                    "{s}: {r} {single}"
                );
            }
            assert_eq!(runs[2], [None]);
            for s in [0, 4, 11, 22] {
                let run = &order[s..s + 3];
                let keep: Vec<usize> = (0..centres.len()).filter(|j| !run.contains(j)).collect();
                let c: Vec<[f64; 2]> = keep.iter().map(|&j| centres[j]).collect();
                let v: Vec<&[f64]> = keep.iter().map(|&j| values[j].as_slice()).collect();
                let refit = Rbf::fit(&params, &c, &v).unwrap();
                let got = runs[1][s].as_ref().unwrap();
                for (&k, &r) in run.iter().zip(got) {
                    let y = refit.eval(&centres[k]).unwrap();
                    let want = y
                        .iter()
                        .zip(&values[k])
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum::<f64>()
                        .sqrt();
                    assert!(
                        (r - want).abs() <= 1e-7 * want.max(1.0),
                        "{kernel:?} run {s}, centre {k}: {r} against {want}"
                    );
                }
            }
        }
        // An order that is not a permutation of the centres gives no runs.
        let net = Rbf::fit(&RbfParams::default(), &centres, &values).unwrap();
        assert!(
            net.leave_runs_out_residuals(&[0, 0, 1], &[1])
                .iter()
                .all(Vec::is_empty)
        );
        assert!(
            net.leave_runs_out_residuals(&order[1..], &[2])
                .iter()
                .all(Vec::is_empty)
        );
    }

    #[test]
    fn a_run_that_leaves_the_tail_undetermined_has_no_residual() {
        use crate::rbf::{Kernel, Tail};
        // Four centres with an affine tail: leaving two out leaves two, which do not
        // determine a plane.
        let centres = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        let values = values(&centres, 2);
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let net = Rbf::fit(&params, &centres, &values).unwrap();
        let runs = net.leave_runs_out_residuals(&[0, 1, 2, 3], &[1, 2]);
        assert!(runs[0].iter().all(Option::is_some));
        assert!(runs[1].iter().all(Option::is_none));
    }
}
