//! Cardinal weights: an RBF fitted on centres alone.

use super::basis::Basis;
use super::error::RbfError;
use super::network::Rbf;
use super::params::{RbfParams, Solver};

/// Cardinal weights of an RBF network: for a query `x`, the `n` weights `b(x)` with
/// `ŷ(x) = Σ_i b_i(x) y_i` for *any* values `y_i` at the centres.
///
/// Fitted on centres only, it blends outputs too large to fit a coefficient matrix for
/// (textures of 10⁵–10⁶ numbers): compute `b(x)` once per query, then blend the examples.
/// It is the network fitted to the identity (value `i` is the `i`-th unit vector), so the
/// weights are exactly what [`Rbf`] would interpolate, and with a [`crate::rbf::Tail::Constant`]
/// or [`crate::rbf::Tail::Affine`] tail they sum to 1.
///
/// ```
/// use exsets_core::rbf::{CardinalRbf, Kernel, RbfParams, Tail};
/// let centres = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
/// let card = CardinalRbf::fit(&RbfParams::new(Kernel::Linear).with_tail(Tail::Constant), &centres)?;
/// let mut b = [0.0; 3];
/// card.weights_into(&[0.2, 0.3], &mut b)?;
/// assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-12);
/// # Ok::<(), exsets_core::rbf::RbfError>(())
/// ```
#[derive(Debug, Clone)]
pub struct CardinalRbf {
    inner: Rbf,
}

impl CardinalRbf {
    /// Fits the cardinal weights of `centres`.
    ///
    /// # Errors
    ///
    /// As [`Rbf::fit`], without the value errors.
    pub fn fit<P: AsRef<[f64]>>(params: &RbfParams, centres: &[P]) -> Result<Self, RbfError> {
        let params = params.validate()?;
        let basis = Basis::new(params.kernel(), params.tail(), centres)?;
        let n = basis.n();
        let mut rhs = vec![0.0; basis.size() * n];
        for i in 0..n {
            rhs[i * n + i] = 1.0;
        }
        Ok(Self {
            inner: Rbf::from_rhs(params, basis, rhs, n)?,
        })
    }

    /// The weights at `x` into `out` (length [`CardinalRbf::n_centres`]), without allocating.
    ///
    /// # Errors
    ///
    /// [`RbfError::QueryDimension`] or [`RbfError::NonFinite`] for a bad query,
    /// [`RbfError::OutputLength`] when `out` has the wrong length, [`RbfError::NonFiniteOutput`]
    /// when the weights overflow there (a kernel or shape too steep for `f64`).
    pub fn weights_into(&self, x: &[f64], out: &mut [f64]) -> Result<(), RbfError> {
        self.inner.eval_into(x, out).map_err(|e| match e {
            RbfError::OutputLength {
                expected, found, ..
            } => RbfError::OutputLength {
                buffer: "weights",
                expected,
                found,
            },
            other => other,
        })
    }

    /// The weights at `x`.
    ///
    /// # Errors
    ///
    /// As [`CardinalRbf::weights_into`].
    pub fn weights(&self, x: &[f64]) -> Result<Vec<f64>, RbfError> {
        self.inner.eval(x)
    }

    /// Weights for many queries, row-major `queries.len() × n` (see [`Rbf::eval_batch`]).
    ///
    /// # Errors
    ///
    /// As [`Rbf::eval_batch`].
    pub fn weights_batch<P: AsRef<[f64]> + Sync>(
        &self,
        queries: &[P],
    ) -> Result<Vec<f64>, RbfError> {
        self.inner.eval_batch(queries)
    }

    /// Number of centres `n` (the number of weights).
    #[must_use]
    pub fn n_centres(&self) -> usize {
        self.inner.n_centres()
    }

    /// Parameter dimension `d`.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// Which solver the fit used.
    #[must_use]
    pub fn solver(&self) -> Solver {
        self.inner.solver()
    }

    /// Condition estimate of the system matrix (see [`Rbf::condition_estimate`]).
    #[must_use]
    pub fn condition_estimate(&self) -> f64 {
        self.inner.condition_estimate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::kernel::{Kernel, Tail};

    #[test]
    fn cardinal_weights_reproduce_the_fitted_network() {
        let centres: Vec<[f64; 2]> = (0..30)
            .map(|i| [(i as f64 * 0.618).fract(), (i as f64 * 0.411).fract()])
            .collect();
        let values: Vec<Vec<f64>> = centres
            .iter()
            .map(|c| vec![c[0].sin(), c[1] * c[0], 3.0])
            .collect();
        let params =
            RbfParams::new(Kernel::Multiquadric { epsilon: 6.0 }).with_tail(Tail::Constant);
        let card = CardinalRbf::fit(&params, &centres).unwrap();
        let rbf = Rbf::fit(&params, &centres, &values).unwrap();
        let x = [0.52, 0.13];
        let mut b = vec![0.0; 30];
        card.weights_into(&x, &mut b).unwrap();
        let sum: f64 = b.iter().sum();
        assert!(
            (sum - 1.0).abs() < 1e-10,
            "sum {sum}, solver {:?} cond {:e}",
            card.solver(),
            card.condition_estimate()
        );
        let y = rbf.eval(&x).unwrap();
        for j in 0..3 {
            let blended: f64 = b.iter().zip(&values).map(|(w, v)| w * v[j]).sum();
            assert!((blended - y[j]).abs() < 1e-10, "{blended} vs {}", y[j]);
        }
        let from_rbf = rbf.weights(&x).unwrap();
        for (p, q) in b.iter().zip(&from_rbf) {
            assert!((p - q).abs() < 1e-10);
        }
        // At a centre the weights are the unit vector.
        let at = card.weights(&centres[7]).unwrap();
        for (i, w) in at.iter().enumerate() {
            assert!((w - f64::from(i == 7)).abs() < 1e-9);
        }
        let batch = card.weights_batch(&[x, centres[7]]).unwrap();
        assert_eq!(batch.len(), 60);
        assert!(
            batch[..30]
                .iter()
                .zip(&b)
                .all(|(p, q)| (p - q).abs() < 1e-12)
        );
    }

    #[test]
    fn weights_buffer_is_checked() {
        let card = CardinalRbf::fit(&RbfParams::default(), &[[0.0], [1.0]]).unwrap();
        let mut b = [0.0; 3];
        assert_eq!(
            card.weights_into(&[0.5], &mut b).unwrap_err(),
            RbfError::OutputLength {
                buffer: "weights",
                expected: 2,
                found: 3
            }
        );
        assert_eq!(card.n_centres(), 2);
        assert_eq!(card.dim(), 1);
        assert_eq!(card.solver(), Solver::Lu);
        assert!(card.condition_estimate().is_finite());
    }
}
