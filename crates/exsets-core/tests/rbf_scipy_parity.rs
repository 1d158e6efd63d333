//! Parity with `scipy.interpolate.RBFInterpolator` (fixtures from `scripts/rbf_fixtures.py`).

mod scipy_fixture;

use exsets_core::rbf::{Rbf, SolveMethod};
use scipy_fixture::{matrix, params};
use serde_json::Value;

/// Maximum error relative to the case's largest expected magnitude (at least 1).
const REL_TOL: f64 = 1e-9;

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
