//! Parity with `scipy.interpolate.RBFInterpolator` (fixtures from `scripts/rbf_fixtures.py`).

use exsets_core::rbf::{Kernel, Rbf, RbfParams, SolveMethod, Tail};
use serde_json::Value;

/// Maximum error relative to the case's largest expected magnitude (at least 1).
const REL_TOL: f64 = 1e-9;

fn matrix(v: &Value) -> Vec<Vec<f64>> {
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

fn params(case: &Value) -> RbfParams {
    let eps = case["epsilon"].as_f64();
    let kernel = match case["kernel"].as_str().expect("well-formed fixture") {
        "linear" => Kernel::Linear,
        "thin_plate_spline" => Kernel::ThinPlate,
        "cubic" => Kernel::Cubic,
        "gaussian" => Kernel::Gaussian {
            epsilon: eps.expect("well-formed fixture"),
        },
        "multiquadric" => Kernel::Multiquadric {
            epsilon: eps.expect("well-formed fixture"),
        },
        "inverse_multiquadric" => Kernel::InverseMultiquadric {
            epsilon: eps.expect("well-formed fixture"),
        },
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

fn max_rel_err(rbf: &Rbf, queries: &[Vec<f64>], expected: &[Vec<f64>]) -> f64 {
    let scale = expected
        .iter()
        .flatten()
        .fold(1.0_f64, |a, b| a.max(b.abs()));
    let batch = rbf.eval_batch(queries).expect("well-formed fixture");
    let m = rbf.n_outputs();
    let mut worst = 0.0_f64;
    for (k, (q, e)) in queries.iter().zip(expected).enumerate() {
        let ours = rbf.eval(q).expect("well-formed fixture");
        for j in 0..m {
            worst = worst.max((ours[j] - e[j]).abs() / scale);
            worst = worst.max((batch[k * m + j] - e[j]).abs() / scale);
        }
    }
    worst
}

#[test]
fn matches_scipy_rbf_interpolator() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/rbf_scipy.json"
    ))
    .expect("well-formed fixture");
    let doc: Value = serde_json::from_str(&text).expect("well-formed fixture");
    let cases = doc["cases"].as_array().expect("well-formed fixture");
    assert!(cases.len() >= 60, "fixture holds {} cases", cases.len());
    let mut seen_smoothing = false;
    let mut seen_dims = [false; 3];
    for (i, case) in cases.iter().enumerate() {
        let centres = matrix(&case["centres"]);
        let values = matrix(&case["values"]);
        let queries = matrix(&case["queries"]);
        let expected = matrix(&case["expected"]);
        let at_centres = matrix(&case["at_centres"]);
        seen_smoothing |= case["smoothing"].as_f64().expect("well-formed fixture") > 0.0;
        seen_dims[centres[0].len() - 1] = true;
        for method in [SolveMethod::Auto, SolveMethod::PseudoInverse] {
            let p = params(case).with_method(method);
            let rbf = Rbf::fit(&p, &centres, &values).expect("well-formed fixture");
            let err = max_rel_err(&rbf, &queries, &expected).max(max_rel_err(
                &rbf,
                &centres,
                &at_centres,
            ));
            assert!(
                err <= REL_TOL,
                "case {i} ({} degree {} smoothing {} dim {}) {method:?}: relative error {err:e}",
                case["kernel"],
                case["degree"],
                case["smoothing"],
                centres[0].len()
            );
        }
    }
    assert!(seen_smoothing && seen_dims.iter().all(|&d| d));
}
