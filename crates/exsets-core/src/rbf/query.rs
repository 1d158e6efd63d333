//! A fitted network prepared for queries in a known box: its coefficients rounded to single
//! precision, and summed in it, where that provably moves no output there by more than a
//! tolerance.
//!
//! A query reads every coefficient once (`(n + q) × m` of them) and multiplies each once.
//! Single precision halves the bytes read and doubles the values each vector instruction
//! multiplies; runs of [`SINGLE_RUN`] rows are summed in f32 and each run's sum is added to a
//! double-precision total, so the rounding error grows with the run, not with the number of
//! centres. It is bounded in advance over the box ([`rounding_bound`]).

use super::error::RbfError;
use super::network::Rbf;
use super::simd::SINGLE_RUN;

/// The unit roundoff of f32: rounding to nearest errs by at most this fraction of the value…
const F32_UNIT: f64 = 1.0 / (1u64 << 24) as f64;

/// …or, in f32's subnormal range, by at most half its smallest step, 2⁻¹⁵⁰.
const F32_ABSOLUTE: f64 = f32::MIN_POSITIVE as f64 / (1u64 << 24) as f64;

/// The double-precision sums (the run sums' total, and the fitted network's own sum it is
/// compared with) err by at most this per term and per unit of the terms' magnitude.
const F64_PER_TERM: f64 = 1.0 / (1u64 << 51) as f64;

/// The largest magnitude the f32 sums may reach: f32's largest finite value, with room for
/// the roundings on the way.
const F32_RANGE: f64 = f32::MAX as f64 / 2.0;

/// Room for the rounding of the bound's own computation.
const BOUND_SLACK: f64 = 1.0 + 1e-6;

/// [`Rbf`] for queries, answering from coefficients rounded to f32 (and sums partly in f32) in
/// a box where that provably moves no output by more than a tolerance; elsewhere, and when
/// the bound exceeds the tolerance, as the network as fitted.
#[derive(Debug, Clone)]
pub(crate) struct QueryRbf {
    net: Rbf,
    single: Option<Single>,
    /// [`rounding_bound`] over the box where `single` answers; 0 without it.
    rounding: f64,
}

/// The rounded coefficients and where they may answer.
#[derive(Debug, Clone)]
struct Single {
    coeffs: Vec<f32>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl QueryRbf {
    /// `net`, answering queries in the box `lo ..= hi` (per dimension) from single-precision
    /// coefficients when [`rounding_bound`] there is at most `tolerance`.
    pub(crate) fn new(net: Rbf, lo: &[f64], hi: &[f64], tolerance: f64) -> Self {
        // NaN-proof: a NaN bound or tolerance keeps the fitted coefficients.
        let rounding = rounding_bound(&net, lo, hi);
        let single = (rounding <= tolerance)
            .then(|| {
                net.coefficients()
                    .iter()
                    .map(|&c| c as f32)
                    .collect::<Vec<f32>>()
            })
            .filter(|coeffs| coeffs.iter().all(|c| c.is_finite()))
            .map(|coeffs| Single {
                coeffs,
                lo: lo.to_vec(),
                hi: hi.to_vec(),
            });
        let rounding = if single.is_some() { rounding } else { 0.0 };
        Self {
            net,
            single,
            rounding,
        }
    }

    /// The network as fitted.
    pub(crate) fn fitted(&self) -> &Rbf {
        &self.net
    }

    /// Evaluates at `x` into `out`, as [`Rbf::eval_into`] within the rounding bound
    /// ([`QueryRbf::rounding_bound`]) inside the box, exactly as it outside.
    ///
    /// # Errors
    /// As [`Rbf::eval_into`].
    pub(crate) fn eval_into(&self, x: &[f64], out: &mut [f64]) -> Result<(), RbfError> {
        match &self.single {
            Some(single) if single.holds(x) => self.net.eval_with(&single.coeffs, x, out),
            _ => self.net.eval_into(x, out),
        }
    }

    /// How far an output in the box may lie from the fitted network's: 0 when the fitted
    /// coefficients answer.
    pub(crate) fn rounding_bound(&self) -> f64 {
        self.rounding
    }
}

impl Single {
    /// Whether `x` lies in the box (false for NaN, and for a wrong dimension).
    fn holds(&self, x: &[f64]) -> bool {
        x.len() == self.lo.len()
            && x.iter()
                .zip(self.lo.iter().zip(&self.hi))
                .all(|(v, (lo, hi))| v >= lo && v <= hi)
    }
}

/// The most answering from f32 coefficients ([`QueryRbf`]) can move an output at a query in
/// the box `lo ..= hi` away from the network as fitted, evaluated in double precision.
///
/// With `W_k` the largest `|v_k(x)|` in the box ([`super::basis::Basis::feature_bounds`]),
/// `N` terms and runs of `L` = [`SINGLE_RUN`] rows: rounding a weight and a coefficient to f32
/// moves a term by at most `2u + u²` of `W_k |c_kj|` (`u = 2⁻²⁴`), a run's f32 sum (fused or
/// not) errs by at most `γ_2L ≈ 2L u` of its terms, and the double sums by `N 2⁻⁵¹`:
/// `max_j Σ_k W_k |c_kj| · ((2L + 3) u + N 2⁻⁵¹)`, plus `2⁻¹⁵⁰` for each operation and unit
/// of magnitude that may fall in f32's subnormal range. +∞ where it overflows, or where a
/// weight or a sum may leave f32's range.
pub(crate) fn rounding_bound(net: &Rbf, lo: &[f64], hi: &[f64]) -> f64 {
    let weights = net.basis().feature_bounds(lo, hi);
    let m = net.n_outputs();
    let (mut magnitude, mut coefficient_sum) = (vec![0.0_f64; m], vec![0.0_f64; m]);
    for (row, &w) in net.coefficients().chunks_exact(m).zip(&weights) {
        for ((s, a), &c) in magnitude.iter_mut().zip(&mut coefficient_sum).zip(row) {
            *s += w * c.abs();
            *a += c.abs();
        }
    }
    let weight_sum: f64 = weights.iter().sum();
    let finite = |v: &[f64]| v.iter().all(|s| s.is_finite());
    // `f64::max` would pass over a NaN (an infinite weight times a zero coefficient).
    if !(weight_sum.is_finite() && finite(&magnitude) && finite(&coefficient_sum)) {
        return f64::INFINITY;
    }
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    // A weight, product or run sum beyond f32's range would be infinite (or NaN) in it.
    if max(&weights).max(max(&magnitude)) > F32_RANGE {
        return f64::INFINITY;
    }
    let terms = weights.len() as f64;
    let relative = (2 * SINGLE_RUN + 3) as f64 * F32_UNIT + terms * F64_PER_TERM;
    let absolute = F32_ABSOLUTE * (2.0 * terms + weight_sum + max(&coefficient_sum));
    (relative * max(&magnitude) + absolute) * BOUND_SLACK
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::{Kernel, RbfParams, Tail};
    use crate::rng::SplitMix64;

    /// A network over a jittered grid of `k × k` centres in `[0, 100]²`, with `m` outputs
    /// of smooth functions of the parameter.
    fn network(kernel: Kernel, tail: Tail, k: usize, m: usize) -> Rbf {
        let mut rng = SplitMix64::new(7);
        let mut jitter = |step: f64| (rng.uniform() - 0.5) * 0.4 * step;
        let centres: Vec<[f64; 2]> = (0..k * k)
            .map(|i| {
                let step = 100.0 / (k - 1) as f64;
                [
                    (i % k) as f64 * step + jitter(step),
                    (i / k) as f64 * step + jitter(step),
                ]
            })
            .collect();
        let values: Vec<Vec<f64>> = centres
            .iter()
            .map(|c| {
                (0..m)
                    .map(|j| 200.0 * (c[0] / 30.0 + j as f64).sin() + c[1] * (j as f64 / 7.0))
                    .collect()
            })
            .collect();
        Rbf::fit(&RbfParams::new(kernel).with_tail(tail), &centres, &values).unwrap()
    }

    #[test]
    fn rounded_outputs_stay_within_the_bound_in_the_box_and_are_exact_outside() {
        let kernels = [
            (Kernel::Linear, Tail::Constant),
            (Kernel::Linear, Tail::None),
            (Kernel::ThinPlate, Tail::Affine),
            (Kernel::Cubic, Tail::Affine),
            (Kernel::Gaussian { epsilon: 0.05 }, Tail::None),
            (Kernel::Multiquadric { epsilon: 0.1 }, Tail::Constant),
        ];
        let (lo, hi) = ([-5.0, -5.0], [105.0, 105.0]);
        let mut rng = SplitMix64::new(11);
        for (kernel, tail) in kernels {
            let net = network(kernel, tail, 8, 37);
            let query = QueryRbf::new(net.clone(), &lo, &hi, f64::INFINITY);
            let bound = query.rounding_bound();
            assert!(bound > 0.0 && bound.is_finite(), "{kernel:?}: {bound}");
            let (mut exact, mut rounded) = (vec![0.0; 37], vec![0.0; 37]);
            let mut worst = 0.0_f64;
            for _ in 0..500 {
                let x = [
                    lo[0] + rng.uniform() * (hi[0] - lo[0]),
                    lo[1] + rng.uniform() * (hi[1] - lo[1]),
                ];
                net.eval_into(&x, &mut exact).unwrap();
                query.eval_into(&x, &mut rounded).unwrap();
                for (a, b) in exact.iter().zip(&rounded) {
                    worst = worst.max((a - b).abs());
                }
            }
            // The rounded coefficients answer (they differ somewhere), within the bound.
            assert!(
                worst > 0.0 && worst <= bound,
                "{kernel:?}: {worst} vs {bound}"
            );
            for x in [[-5.5, 50.0], [50.0, 105.01], [f64::MAX, 0.0]] {
                let (a, b) = (
                    net.eval_into(&x, &mut exact),
                    query.eval_into(&x, &mut rounded),
                );
                assert_eq!(a.is_ok(), b.is_ok());
                if a.is_ok() {
                    assert_eq!(exact, rounded, "{kernel:?} at {x:?}: outside the box");
                }
            }
        }
    }

    #[test]
    fn a_bound_above_the_tolerance_keeps_the_fitted_coefficients() {
        let net = network(Kernel::Linear, Tail::Constant, 6, 5);
        let (lo, hi) = ([0.0, 0.0], [100.0, 100.0]);
        let bound = rounding_bound(&net, &lo, &hi);
        let kept = QueryRbf::new(net.clone(), &lo, &hi, bound / 2.0);
        let nan = QueryRbf::new(net.clone(), &lo, &hi, f64::NAN);
        assert_eq!(kept.rounding_bound(), 0.0);
        assert_eq!(nan.rounding_bound(), 0.0);
        let x = [37.0, 61.0];
        assert_eq!(kept.eval_into_vec(&x), net.eval(&x).unwrap());
        let rounded = QueryRbf::new(net.clone(), &lo, &hi, bound);
        assert_eq!(rounded.rounding_bound(), bound);
        assert_ne!(rounded.eval_into_vec(&x), net.eval(&x).unwrap());
        // Bad queries are refused alike.
        assert!(rounded.eval_into(&[1.0], &mut [0.0; 5]).is_err());
        assert!(rounded.eval_into(&[f64::NAN, 1.0], &mut [0.0; 5]).is_err());
    }

    #[test]
    fn the_bound_grows_with_the_box_and_is_infinite_where_it_overflows() {
        let net = network(Kernel::Linear, Tail::Constant, 6, 5);
        let near = rounding_bound(&net, &[0.0, 0.0], &[100.0, 100.0]);
        let far = rounding_bound(&net, &[-1e4, -1e4], &[1e4, 1e4]);
        assert!(near < far, "{near} {far}");
        assert_eq!(
            rounding_bound(&net, &[-1e300, 0.0], &[1e300, 1.0]),
            f64::INFINITY
        );
        // Distances beyond f32's range: finite in f64, not in f32.
        assert_eq!(
            rounding_bound(&net, &[-1e39, 0.0], &[1e39, 1.0]),
            f64::INFINITY
        );
    }

    impl QueryRbf {
        fn eval_into_vec(&self, x: &[f64]) -> Vec<f64> {
            let mut out = vec![0.0; self.net.n_outputs()];
            self.eval_into(x, &mut out).unwrap();
            out
        }
    }
}
