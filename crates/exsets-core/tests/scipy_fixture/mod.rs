//! Reading the scipy fixtures (`scripts/rbf_fixtures.py`, `scripts/rbf_scipy_suite.py`)
//! shared by the parity tests.

use exsets_core::rbf::{Kernel, RbfParams, Tail};
use serde_json::Value;

/// A fixture's matrix: an array of rows of numbers.
pub(crate) fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("well-formed fixture")
        .iter()
        .map(|row| {
            row.as_array()
                .expect("well-formed fixture")
                .iter()
                .map(|x| x.as_f64().expect("well-formed fixture"))
                .collect()
        })
        .collect()
}

/// A fixture case's kernel, tail (scipy's degree) and smoothing.
pub(crate) fn params(case: &Value) -> RbfParams {
    let eps = || case["epsilon"].as_f64().expect("well-formed fixture");
    let kernel = match case["kernel"].as_str().expect("well-formed fixture") {
        "linear" => Kernel::Linear,
        "thin_plate_spline" => Kernel::ThinPlate,
        "cubic" => Kernel::Cubic,
        "gaussian" => Kernel::Gaussian { epsilon: eps() },
        "multiquadric" => Kernel::Multiquadric { epsilon: eps() },
        "inverse_multiquadric" => Kernel::InverseMultiquadric { epsilon: eps() },
        other => panic!("unknown kernel {other}"),
    };
    let tail = match case["degree"].as_i64().expect("well-formed fixture") {
        -1 => Tail::None,
        0 => Tail::Constant,
        1 => Tail::Affine,
        other => panic!("unsupported degree {other}"),
    };
    RbfParams::new(kernel)
        .with_tail(tail)
        .with_smoothing(case["smoothing"].as_f64().expect("well-formed fixture"))
}
