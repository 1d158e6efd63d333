//! Radial kernels and polynomial tails.

use super::error::RbfError;

/// The radial basis function `f(r)` of an RBF network, `r = |x − x_i|`.
///
/// Kernels with a shape parameter scale the distance first, exactly as
/// `scipy.interpolate.RBFInterpolator` does with its `epsilon`: the kernel is evaluated at `ε·r`.
/// Linear, thin-plate and cubic kernels are scale invariant and have none (scipy's ε = 1).
///
/// # Sign convention
///
/// Inside the linear system each kernel enters with scipy's sign: `φ = −r` for
/// [`Kernel::Linear`] and `φ = −sqrt(1 + (εr)²)` for [`Kernel::Multiquadric`], the others as
/// written. Without smoothing the sign does not change the interpolant at all (the coefficients
/// flip with it); with smoothing λ > 0 it is the sign for which `Φ + λI` is a penalty on the
/// coefficients, so λ means exactly what scipy's `smoothing` means.
///
/// # Conditional positive definiteness
///
/// Linear and multiquadric kernels are conditionally positive definite of order 1: the system
/// is guaranteed solvable with at least a [`Tail::Constant`]. Thin-plate and cubic kernels
/// are of order 2 and need [`Tail::Affine`]. Gaussian and inverse multiquadric kernels are
/// positive definite and need no tail. These are scipy's minimum degrees. Other combinations
/// (such as the paper's linear kernel with no tail) usually work, and when the system is
/// singular the pseudo-inverse still returns the minimum-norm answer.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum Kernel {
    /// `f(r) = r`, the paper's choice (Darrell 1998, after Beymer & Poggio) and the default.
    #[default]
    Linear,
    /// `f(r) = r² ln r` (0 at r = 0).
    ThinPlate,
    /// `f(r) = r³`.
    Cubic,
    /// `f(r) = exp(−(εr)²)`.
    Gaussian {
        /// Shape parameter ε > 0.
        epsilon: f64,
    },
    /// `f(r) = sqrt(1 + (εr)²)` (enters the system as its negative, see above).
    Multiquadric {
        /// Shape parameter ε > 0.
        epsilon: f64,
    },
    /// `f(r) = 1 / sqrt(1 + (εr)²)`.
    InverseMultiquadric {
        /// Shape parameter ε > 0.
        epsilon: f64,
    },
}

impl Kernel {
    /// The kernel's name, as scipy spells it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::ThinPlate => "thin_plate_spline",
            Self::Cubic => "cubic",
            Self::Gaussian { .. } => "gaussian",
            Self::Multiquadric { .. } => "multiquadric",
            Self::InverseMultiquadric { .. } => "inverse_multiquadric",
        }
    }

    /// The shape parameter ε, if the kernel has one.
    #[must_use]
    pub fn epsilon(self) -> Option<f64> {
        match self {
            Self::Linear | Self::ThinPlate | Self::Cubic => None,
            Self::Gaussian { epsilon }
            | Self::Multiquadric { epsilon }
            | Self::InverseMultiquadric { epsilon } => Some(epsilon),
        }
    }

    /// The smallest tail for which scipy considers this kernel well posed (see the type docs).
    #[must_use]
    pub fn minimum_tail(self) -> Tail {
        match self {
            Self::Gaussian { .. } | Self::InverseMultiquadric { .. } => Tail::None,
            Self::Linear | Self::Multiquadric { .. } => Tail::Constant,
            Self::ThinPlate | Self::Cubic => Tail::Affine,
        }
    }

    /// Checks the shape parameter.
    pub(crate) fn check(self) -> Result<(), RbfError> {
        match self.epsilon() {
            Some(e) if !(e.is_finite() && e > 0.0) => Err(RbfError::InvalidShape {
                kernel: self.name(),
                value: e,
            }),
            _ => Ok(()),
        }
    }

    /// The signed kernel `φ` (see the sign convention) as a function of the squared distance.
    #[inline(always)]
    pub(crate) fn phi_sq(self, r2: f64) -> f64 {
        match self {
            Self::Linear => -r2.sqrt(),
            Self::ThinPlate => {
                if r2 > 0.0 {
                    0.5 * r2 * r2.ln()
                } else {
                    0.0
                }
            }
            Self::Cubic => r2 * r2.sqrt(),
            Self::Gaussian { epsilon } => (-(epsilon * epsilon) * r2).exp(),
            Self::Multiquadric { epsilon } => -(1.0 + epsilon * epsilon * r2).sqrt(),
            Self::InverseMultiquadric { epsilon } => 1.0 / (1.0 + epsilon * epsilon * r2).sqrt(),
        }
    }

    /// [`Self::phi_sq`] of every squared distance in `v`, in place: one loop per kernel, without
    /// a branch, so that it vectorises (a kernel built on a square root runs on full vectors),
    /// with the values of [`Self::phi_sq`] one by one.
    #[inline(always)]
    pub(crate) fn phi_sq_in_place(self, v: &mut [f64]) {
        #[inline(always)]
        fn each(v: &mut [f64], phi: impl Fn(f64) -> f64) {
            for r2 in v.iter_mut() {
                *r2 = phi(*r2);
            }
        }
        match self {
            Self::Linear => each(v, |r2| Self::Linear.phi_sq(r2)),
            Self::ThinPlate => each(v, |r2| Self::ThinPlate.phi_sq(r2)),
            Self::Cubic => each(v, |r2| Self::Cubic.phi_sq(r2)),
            Self::Gaussian { epsilon } => each(v, |r2| Self::Gaussian { epsilon }.phi_sq(r2)),
            Self::Multiquadric { epsilon } => {
                each(v, |r2| Self::Multiquadric { epsilon }.phi_sq(r2));
            }
            Self::InverseMultiquadric { epsilon } => {
                each(v, |r2| Self::InverseMultiquadric { epsilon }.phi_sq(r2));
            }
        }
    }

    /// The largest `|φ|` over the squared distances `0 ..= r2_max` (+∞ for a non-finite
    /// `r2_max`). Every kernel's `|φ|` is monotone in the distance but the thin-plate spline's,
    /// which dips to `−1/(2e)` at `r = e^(−1/2)` between its zeros at 0 and 1.
    pub(crate) fn max_abs_phi_sq(self, r2_max: f64) -> f64 {
        if !r2_max.is_finite() {
            return f64::INFINITY;
        }
        let ends = self.phi_sq(0.0).abs().max(self.phi_sq(r2_max).abs());
        match self {
            Self::ThinPlate if r2_max > (-1.0_f64).exp() => ends.max(0.5 / std::f64::consts::E),
            _ => ends,
        }
    }
}

/// The polynomial tail added to the radial part: `ŷ(x) = Σ c_i f(|x − x_i|) + p(x)`, with the
/// side conditions `Σ c_i q(x_i) = 0` for every polynomial `q` of the tail's degree.
///
/// A tail makes the interpolant reproduce polynomials of its degree exactly, and makes the
/// cardinal weights sum to 1 (constant) or reproduce affine functions (affine).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum Tail {
    /// No polynomial (the paper's plain `C = D R⁺`; scipy's `degree = -1`).
    #[default]
    None,
    /// A constant (scipy's `degree = 0`).
    Constant,
    /// A constant and a linear term per parameter dimension (scipy's `degree = 1`). Needs at
    /// least `d + 1` centres that are not all in one hyperplane.
    Affine,
}

impl Tail {
    /// Number of polynomial terms in dimension `dim`.
    #[must_use]
    pub fn terms(self, dim: usize) -> usize {
        match self {
            Self::None => 0,
            Self::Constant => 1,
            Self::Affine => 1 + dim,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_matches_scipy_definitions() {
        let r: f64 = 0.7;
        let e = 1.3;
        let close = |a: f64, b: f64| assert!((a - b).abs() <= 1e-15 * b.abs().max(1.0), "{a} {b}");
        close(Kernel::Linear.phi_sq(r * r), -r);
        close(Kernel::ThinPlate.phi_sq(r * r), r * r * r.ln());
        close(Kernel::Cubic.phi_sq(r * r), r * r * r);
        close(
            Kernel::Gaussian { epsilon: e }.phi_sq(r * r),
            (-(e * r).powi(2)).exp(),
        );
        close(
            Kernel::Multiquadric { epsilon: e }.phi_sq(r * r),
            -(1.0 + (e * r).powi(2)).sqrt(),
        );
        close(
            Kernel::InverseMultiquadric { epsilon: e }.phi_sq(r * r),
            1.0 / (1.0 + (e * r).powi(2)).sqrt(),
        );
        assert_eq!(Kernel::ThinPlate.phi_sq(0.0), 0.0);
    }

    #[test]
    fn the_largest_kernel_value_bounds_every_distance_up_to_the_limit() {
        let kernels = [
            Kernel::Linear,
            Kernel::ThinPlate,
            Kernel::Cubic,
            Kernel::Gaussian { epsilon: 1.3 },
            Kernel::Multiquadric { epsilon: 0.7 },
            Kernel::InverseMultiquadric { epsilon: 2.0 },
        ];
        for kernel in kernels {
            for r_max in [0.0, 0.3, 0.6, 1.0, 2.5, 40.0] {
                let bound = kernel.max_abs_phi_sq(r_max * r_max);
                let sampled = (0..=1000)
                    .map(|i| kernel.phi_sq((r_max * f64::from(i) / 1000.0).powi(2)).abs())
                    .fold(0.0, f64::max);
                assert!(sampled <= bound, "{kernel:?} {r_max}: {sampled} > {bound}");
                assert!(
                    bound <= sampled * (1.0 + 1e-4) + 1e-12,
                    "{kernel:?} {r_max}: loose"
                );
            }
            assert_eq!(kernel.max_abs_phi_sq(f64::NAN), f64::INFINITY);
        }
    }

    #[test]
    fn shape_parameter_is_checked() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = Kernel::Gaussian { epsilon: bad }.check().unwrap_err();
            assert!(matches!(
                err,
                RbfError::InvalidShape {
                    kernel: "gaussian",
                    ..
                }
            ));
        }
        assert!(Kernel::Multiquadric { epsilon: 2.0 }.check().is_ok());
        assert!(Kernel::Linear.check().is_ok());
    }

    #[test]
    fn tail_terms() {
        assert_eq!(Tail::None.terms(3), 0);
        assert_eq!(Tail::Constant.terms(3), 1);
        assert_eq!(Tail::Affine.terms(3), 4);
        assert_eq!(Kernel::ThinPlate.minimum_tail(), Tail::Affine);
    }
}
