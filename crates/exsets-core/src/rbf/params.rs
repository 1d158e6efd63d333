//! Fitting parameters: unchecked builder and its validated form.

use super::error::RbfError;
use super::kernel::{Kernel, Tail};

/// How the linear system is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum SolveMethod {
    /// The direct factorisation ([`Solver::Lu`] up to 160 unknowns, [`Solver::ProjectedCholesky`]
    /// or [`Solver::Lblt`] above) wherever it is backward stable for the data, the
    /// pseudo-inverse elsewhere. The default.
    ///
    /// The factorisation is kept outright when its condition estimate is at most
    /// `0.1 / tolerance` (the pseudo-inverse would discard nothing there, and would give the
    /// same answer to rounding). Above that estimate its residual is measured and iteratively
    /// refined, and the factorisation is kept when the residual of the equations at the centres
    /// ends within a millionth of the largest value: smoothed, badly scaled and flat-kernel
    /// systems have huge condition numbers and yet interpolants that a backward-stable solve
    /// (scipy's LU) finds accurately, where a truncated pseudo-inverse would not. The
    /// pseudo-inverse runs where the factorisation meets a zero or non-finite pivot or leaves
    /// a larger residual: a system singular for its values, as repeated centres with
    /// different values make it.
    #[default]
    Auto,
    /// Always the pseudo-inverse (symmetric eigendecomposition), the paper's `C = D R⁺`.
    PseudoInverse,
}

/// The solver a fit actually used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Solver {
    /// LU with partial pivoting (the fast path for systems up to 160 unknowns).
    Lu,
    /// LBLᵀ with Bunch–Kaufman pivoting (the fast path for larger systems, which are
    /// symmetric: half the work of an LU) where the kernel lacks its minimum tail, or the
    /// projected Cholesky factorisation met a non-positive pivot.
    Lblt,
    /// Cholesky factorisation of the system on the tail's null space (the fast path for
    /// larger systems whose kernel has at least its minimum tail: a third of the work of an
    /// LU, without pivoting).
    ProjectedCholesky,
    /// Pseudo-inverse: eigenvalues below `tolerance · max |λ|` in magnitude are discarded.
    /// [`SolveMethod::Auto`] uses it only where the direct factorisation fails or its residual
    /// is too large (see there).
    PseudoInverse,
}

/// RBF parameters, as set; [`RbfParams::check`] validates them (every network checks them
/// when it is fitted).
///
/// The default is the paper's network: [`Kernel::Linear`], no tail, no smoothing.
///
/// ```
/// use exsets_core::rbf::{Kernel, RbfParams, Tail};
/// let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
/// assert!(params.check().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RbfParams {
    kernel: Kernel,
    tail: Tail,
    smoothing: f64,
    tolerance: f64,
    method: SolveMethod,
}

/// Default relative tolerance of the pseudo-inverse.
const DEFAULT_TOLERANCE: f64 = 1e-12;

impl Default for RbfParams {
    fn default() -> Self {
        Self::new(Kernel::Linear)
    }
}

impl RbfParams {
    /// Parameters for `kernel`, with no tail, no smoothing and the default solver.
    #[must_use]
    pub fn new(kernel: Kernel) -> Self {
        Self {
            kernel,
            tail: Tail::None,
            smoothing: 0.0,
            tolerance: DEFAULT_TOLERANCE,
            method: SolveMethod::Auto,
        }
    }

    /// Sets the kernel, keeping the other settings.
    #[must_use]
    pub fn with_kernel(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel;
        self
    }

    /// The kernel (as set; [`Self::check`] validates it).
    #[must_use]
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// The polynomial tail.
    #[must_use]
    pub fn tail(&self) -> Tail {
        self.tail
    }

    /// The smoothing λ (as set).
    #[must_use]
    pub fn smoothing(&self) -> f64 {
        self.smoothing
    }

    /// Sets the polynomial tail.
    #[must_use]
    pub fn with_tail(mut self, tail: Tail) -> Self {
        self.tail = tail;
        self
    }

    /// Sets the smoothing λ ≥ 0 added to the kernel matrix's diagonal (scipy's `smoothing`);
    /// 0 interpolates exactly.
    #[must_use]
    pub fn with_smoothing(mut self, smoothing: f64) -> Self {
        self.smoothing = smoothing;
        self
    }

    /// Sets the pseudo-inverse's relative tolerance in (0, 1) (default `1e-12`); with
    /// [`SolveMethod::Auto`], `0.1 / tolerance` is also the condition estimate up to which the
    /// direct factorisation is kept without measuring its residual.
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// Sets the solve method.
    #[must_use]
    pub fn with_method(mut self, method: SolveMethod) -> Self {
        self.method = method;
        self
    }

    /// Checks the parameters.
    ///
    /// # Errors
    ///
    /// [`RbfError::InvalidShape`] for a shape parameter that is not positive and finite,
    /// [`RbfError::InvalidSmoothing`] for a negative or non-finite smoothing,
    /// [`RbfError::InvalidTolerance`] for a tolerance outside (0, 1).
    pub fn check(&self) -> Result<(), RbfError> {
        self.validate().map(drop)
    }

    /// [`Self::check`], keeping the proof: what the networks are built from.
    pub(crate) fn validate(&self) -> Result<ValidRbfParams, RbfError> {
        self.kernel.check()?;
        if !(self.smoothing.is_finite() && self.smoothing >= 0.0) {
            return Err(RbfError::InvalidSmoothing {
                value: self.smoothing,
            });
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(RbfError::InvalidTolerance {
                value: self.tolerance,
            });
        }
        Ok(ValidRbfParams(*self))
    }
}

/// Checked RBF parameters; made by [`RbfParams::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ValidRbfParams(RbfParams);

impl ValidRbfParams {
    /// The kernel.
    #[must_use]
    pub(crate) fn kernel(&self) -> Kernel {
        self.0.kernel
    }

    /// The polynomial tail.
    #[must_use]
    pub(crate) fn tail(&self) -> Tail {
        self.0.tail
    }

    /// The smoothing λ.
    #[must_use]
    pub(crate) fn smoothing(&self) -> f64 {
        self.0.smoothing
    }

    /// The pseudo-inverse's relative tolerance.
    #[must_use]
    pub(crate) fn tolerance(&self) -> f64 {
        self.0.tolerance
    }

    /// The solve method.
    #[must_use]
    pub(crate) fn method(&self) -> SolveMethod {
        self.0.method
    }
}

impl From<ValidRbfParams> for RbfParams {
    fn from(valid: ValidRbfParams) -> Self {
        valid.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_the_papers_network() {
        let p = RbfParams::default().validate().unwrap();
        assert_eq!(p.kernel(), Kernel::Linear);
        assert_eq!(p.tail(), Tail::None);
        assert_eq!(p.smoothing(), 0.0);
        assert_eq!(p.method(), SolveMethod::Auto);
    }

    #[test]
    fn bad_parameters_are_named() {
        let p = RbfParams::default().with_smoothing(-1.0);
        assert_eq!(p.check(), Err(RbfError::InvalidSmoothing { value: -1.0 }));
        let p = RbfParams::default().with_tolerance(0.0);
        assert_eq!(p.check(), Err(RbfError::InvalidTolerance { value: 0.0 }));
        let p = RbfParams::default().with_tolerance(f64::NAN);
        assert!(matches!(p.check(), Err(RbfError::InvalidTolerance { .. })));
        let p = RbfParams::new(Kernel::InverseMultiquadric { epsilon: -2.0 });
        assert!(matches!(p.check(), Err(RbfError::InvalidShape { value, .. }) if value == -2.0));
    }

    #[test]
    fn builder_sets_fields() {
        let p = RbfParams::new(Kernel::Cubic)
            .with_tail(Tail::Affine)
            .with_smoothing(0.5)
            .with_tolerance(1e-9)
            .with_method(SolveMethod::PseudoInverse)
            .validate()
            .unwrap();
        assert_eq!(p.tail(), Tail::Affine);
        assert_eq!(p.smoothing(), 0.5);
        assert_eq!(p.tolerance(), 1e-9);
        assert_eq!(p.method(), SolveMethod::PseudoInverse);
        assert_eq!(RbfParams::from(p).validate(), Ok(p));
    }
}
