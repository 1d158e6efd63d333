//! The properties of scipy's `RBFInterpolator` test suite, run on [`Rbf`] and compared with
//! scipy on the same data (fixtures from `scripts/rbf_scipy_suite.py`): the misfit at the
//! centres for every kernel, polynomial reproduction, the smoothing limit, invariance under
//! scaling the domain, extreme domains, 1-D and many-output fits, repeated centres, and the
//! ill-conditioned cases of issue #36.
//!
//! Each case is held to three things, all relative to the values' scale (their range, or their
//! largest magnitude where that is larger):
//!
//! * scipy's answer at the queries and the centres, within `1e-8` plus ten times scipy's own
//!   distance from the exact interpolant of the same system (60-digit solve): where the system
//!   is so ill-conditioned that scipy is itself off, an equally accurate solver may be off by as
//!   much in another direction;
//! * without smoothing, a misfit at the centres at most ten times scipy's (or rounding's);
//! * the property's reference (the polynomial, the least-squares fit, the unscaled fit) within
//!   the tolerance the case names.

mod scipy_fixture;

use exsets_core::rbf::{Rbf, SolveMethod, Solver};
use scipy_fixture::{matrix, params};
use serde_json::Value;

/// Agreement with scipy beyond ten times scipy's own error.
const PARITY: f64 = 1e-8;
/// A misfit this small (relative) is rounding, whatever scipy's.
const MISFIT_FLOOR: f64 = 1e-13;

/// The largest absolute difference between two equally shaped matrices.
fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| {
            assert_eq!(x.len(), y.len());
            x.iter().zip(y).map(|(p, q)| (p - q).abs())
        })
        .fold(0.0, f64::max)
}

/// The network's answers at `points`, one row each: one query at a time, then the batch.
fn answers(rbf: &Rbf, points: &[Vec<f64>]) -> [Vec<Vec<f64>>; 2] {
    let single = points
        .iter()
        .map(|x| rbf.eval(x).expect("finite answers"))
        .collect();
    let batch = rbf.eval_batch(points).expect("finite answers");
    let batch = batch
        .chunks_exact(rbf.n_outputs())
        .map(<[f64]>::to_vec)
        .collect();
    [single, batch]
}

/// The largest difference of either of `ours` from `theirs`.
fn worst(ours: &[Vec<Vec<f64>>; 2], theirs: &[Vec<f64>]) -> f64 {
    max_diff(&ours[0], theirs).max(max_diff(&ours[1], theirs))
}

fn fixture() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/rbf_scipy_suite.json"
    ))
    .expect("well-formed fixture");
    serde_json::from_str(&text).expect("well-formed fixture")
}

/// What one case measured, relative to the values' scale.
struct Measured {
    name: String,
    solver: Solver,
    condition: f64,
    vs_scipy: Option<f64>,
    allowed_vs_scipy: Option<f64>,
    misfit: f64,
    scipy_misfit: Option<f64>,
    vs_reference: Option<(f64, f64)>,
}

fn measure(case: &Value) -> Measured {
    let centres = matrix(&case["centres"]);
    let values = matrix(&case["values"]);
    let queries = matrix(&case["queries"]);
    let flat = values.iter().flatten();
    let (lo, hi) = flat
        .clone()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let scale = (hi - lo).max(flat.fold(0.0_f64, |a, v| a.max(v.abs())));
    let smoothing = case["smoothing"].as_f64().expect("well-formed fixture");
    let rbf = Rbf::fit(&params(case), &centres, &values).expect("the fixture's systems fit");
    let at_queries = answers(&rbf, &queries);
    let at_centres = answers(&rbf, &centres);
    let misfit = worst(&at_centres, &values) / scale;
    let mut measured = Measured {
        name: case["name"]
            .as_str()
            .expect("well-formed fixture")
            .to_owned(),
        solver: rbf.solver(),
        condition: rbf.condition_estimate(),
        vs_scipy: None,
        allowed_vs_scipy: None,
        misfit,
        scipy_misfit: None,
        vs_reference: None,
    };
    if case["scipy"].is_object() {
        let scipy_q = matrix(&case["scipy"]["at_queries"]);
        let scipy_c = matrix(&case["scipy"]["at_centres"]);
        let scipy_error = if case["exact"].is_object() {
            let exact_q = matrix(&case["exact"]["at_queries"]);
            let exact_c = matrix(&case["exact"]["at_centres"]);
            max_diff(&scipy_q, &exact_q).max(max_diff(&scipy_c, &exact_c)) / scale
        } else {
            0.0
        };
        measured.vs_scipy =
            Some(worst(&at_queries, &scipy_q).max(worst(&at_centres, &scipy_c)) / scale);
        measured.allowed_vs_scipy = Some(PARITY + 10.0 * scipy_error);
        if smoothing == 0.0 {
            measured.scipy_misfit = Some(max_diff(&scipy_c, &values) / scale);
        }
    }
    if case["reference"].is_object() {
        let reference = matrix(&case["reference"]["at_queries"]);
        let tolerance = case["reference"]["tolerance"]
            .as_f64()
            .expect("well-formed fixture");
        measured.vs_reference = Some((worst(&at_queries, &reference) / scale, tolerance));
    }
    measured
}

/// Every case, with a line each (`--nocapture` shows them) and the failures named together.
#[test]
fn exsets_is_as_accurate_as_scipy_on_its_test_suites_properties() {
    let doc = fixture();
    let cases = doc["cases"].as_array().expect("well-formed fixture");
    assert!(cases.len() >= 70, "fixture holds {} cases", cases.len());
    let mut failures = Vec::new();
    for case in cases {
        let m = measure(case);
        let fmt = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.1e}"));
        eprintln!(
            "{:52} {:?} cond {:.1e}: vs scipy {} (allowed {}), misfit {:.1e} (scipy {}), \
             vs reference {}",
            m.name,
            m.solver,
            m.condition,
            fmt(m.vs_scipy),
            fmt(m.allowed_vs_scipy),
            m.misfit,
            fmt(m.scipy_misfit),
            fmt(m.vs_reference.map(|r| r.0)),
        );
        if let (Some(d), Some(allowed)) = (m.vs_scipy, m.allowed_vs_scipy)
            && (d.is_nan() || d > allowed)
        {
            failures.push(format!("{}: {d:.1e} from scipy", m.name));
        }
        if let Some(theirs) = m.scipy_misfit
            && (m.misfit.is_nan() || m.misfit > (10.0 * theirs).max(MISFIT_FLOOR))
        {
            failures.push(format!(
                "{}: misfit {:.1e}, scipy's {theirs:.1e}",
                m.name, m.misfit
            ));
        }
        if let Some((d, tolerance)) = m.vs_reference
            && (d.is_nan() || d > tolerance)
        {
            failures.push(format!("{}: {d:.1e} from the reference", m.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Issue #36's cases keep the direct factorisation, which the pseudo-inverse had replaced; a
/// singular system (repeated centres with different values) still falls back to it.
#[test]
fn ill_conditioned_systems_keep_the_lu_and_singular_ones_fall_back() {
    let doc = fixture();
    let cases = doc["cases"].as_array().expect("well-formed fixture");
    let named = |name: &str| {
        cases
            .iter()
            .find(|c| c["name"] == name)
            .unwrap_or_else(|| panic!("fixture has {name}"))
    };
    for name in [
        "issue36_gaussian_eps1",
        "issue36_multiquadric_eps1",
        "issue36_inverse_multiquadric_eps1",
        "issue36_thin_plate_smoothing_1e12",
        "issue36_thin_plate_spline_scaled_1000",
        "issue36_cubic_scaled_0.001",
        "issue36_cubic_scaled_1000",
    ] {
        let m = measure(named(name));
        assert_eq!(m.solver, Solver::Lu, "{name}");
        // The condition estimate that had sent them to the pseudo-inverse is still reported.
        assert!(m.condition > 1e11, "{name}: {:e}", m.condition);
    }
    let m = measure(named("repeated_centres_linear"));
    assert_eq!(m.solver, Solver::PseudoInverse);
    // The smoothed system is regular: the LU.
    assert_eq!(
        measure(named("repeated_centres_linear_smoothed")).solver,
        Solver::Lu
    );
}

/// Many outputs fitted together are each output fitted alone (scipy's `test_vector_data`).
#[test]
fn many_outputs_fit_as_each_would_alone() {
    let doc = fixture();
    let cases = doc["cases"].as_array().expect("well-formed fixture");
    let many: Vec<&Value> = cases
        .iter()
        .filter(|c| c["property"] == "many_outputs")
        .collect();
    assert!(!many.is_empty());
    for case in many {
        let centres = matrix(&case["centres"]);
        let values = matrix(&case["values"]);
        let queries = matrix(&case["queries"]);
        for method in [SolveMethod::Auto, SolveMethod::PseudoInverse] {
            let p = params(case).with_method(method);
            let together = Rbf::fit(&p, &centres, &values).expect("the fixture's systems fit");
            for j in 0..values[0].len() {
                let column: Vec<[f64; 1]> = values.iter().map(|v| [v[j]]).collect();
                let alone = Rbf::fit(&p, &centres, &column).expect("the fixture's systems fit");
                for q in &queries {
                    let (a, b) = (
                        together.eval(q).expect("finite")[j],
                        alone.eval(q).expect("finite")[0],
                    );
                    assert!(
                        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                        "{}: {a} vs {b}",
                        case["name"]
                    );
                }
            }
        }
    }
}
