#!/usr/bin/env python3
"""Generate the fixtures of the properties of scipy's RBFInterpolator test suite, run on exsets.

Writes crates/exsets-core/tests/fixtures/rbf_scipy_suite.json, read by
crates/exsets-core/tests/rbf_scipy_suite.rs. scipy's own tests (scipy/interpolate/tests/
test_rbfinterp.py) are re-stated as properties, not copied: the misfit at the centres for every
kernel, polynomial reproduction, the smoothing limit (huge smoothing gives the least-squares
polynomial), invariance of the scale-invariant kernels under scaling the domain, extreme
domains (shifted and scaled by 1e±8), 1-D and many-output fits, and repeated centres; with
them the six ill-conditioned cases of issue #36, on which a truncated pseudo-inverse had lost
accuracy.

Each case holds the data, scipy's answer at the queries and at the centres, and the exact
interpolant of the same double-precision system (solved with mpmath at 60 digits, evaluated
in it from scipy's double-precision feature vectors): two backward-stable solvers of a system
whose condition is near 1/eps differ from each other by about as much as each differs from
the exact answer, so the test allows a solver the error of scipy's own (times 10). Where a
property names a reference (the polynomial reproduced, the least-squares fit, the fit on the
unscaled domain, the least-squares answer of a singular system), the case holds it too.

Usage: python3 scripts/rbf_scipy_suite.py   (from the repository root; scipy >= 1.9, mpmath)
"""

import json
import pathlib
import warnings

import mpmath
import numpy as np
import scipy
from scipy.interpolate import RBFInterpolator
from scipy.interpolate._rbfinterp_np import (
    _build_evaluation_coefficients,
    _build_system,
    _monomial_powers,
)
from scipy.stats.qmc import Halton

SEED = 36
DIGITS = 60

SHAPE_KERNELS = ["gaussian", "multiquadric", "inverse_multiquadric"]
SCALE_INVARIANT = ["linear", "thin_plate_spline", "cubic"]
KERNELS = SCALE_INVARIANT + SHAPE_KERNELS


def franke(x):
    """Franke's function on [0, 1]², scipy's 2-D test function."""
    x0, x1 = x[:, 0], x[:, 1]
    return (
        0.75 * np.exp(-((9 * x0 - 2) ** 2) / 4 - ((9 * x1 - 2) ** 2) / 4)
        + 0.75 * np.exp(-((9 * x0 + 1) ** 2) / 49 - (9 * x1 + 1) / 10)
        + 0.5 * np.exp(-((9 * x0 - 7) ** 2) / 4 - ((9 * x1 - 3) ** 2) / 4)
        - 0.2 * np.exp(-((9 * x0 - 4) ** 2) - (9 * x1 - 7) ** 2)
    )


def one_d(x):
    """scipy's 1-D test function."""
    t = x[:, 0]
    return 4.26 * (np.exp(-t) - 4 * np.exp(-2 * t) + 3 * np.exp(-3 * t))


def halton(dim, count, skip=0):
    seq = Halton(dim, scramble=False)
    if skip:
        seq.fast_forward(skip)
    return seq.random(count)


def exact(centres, values, queries, kernel, epsilon, degree, smoothing):
    """The exact interpolant of scipy's double-precision system at the queries and centres, or
    None when the system is singular."""
    powers = _monomial_powers(centres.shape[1], degree, np)
    lhs, rhs, shift, scale = _build_system(
        centres, values, np.full(len(centres), float(smoothing)), kernel, float(epsilon),
        powers, np,
    )
    mpmath.mp.dps = DIGITS
    matrix = mpmath.matrix(lhs.tolist())
    try:
        columns = [mpmath.lu_solve(matrix, mpmath.matrix(col.tolist())) for col in rhs.T]
    except ZeroDivisionError:
        return None
    out = []
    for points in (queries, centres):
        features = _build_evaluation_coefficients(
            points, centres, kernel, float(epsilon), powers, shift, scale, np
        )
        rows = []
        for f in features:
            rows.append(
                [
                    float(mpmath.fsum(mpmath.mpf(float(v)) * c[k] for k, v in enumerate(f)))
                    for c in columns
                ]
            )
        out.append(rows)
    return {"at_queries": out[0], "at_centres": out[1]}


def case(name, prop, centres, values, queries, kernel, epsilon=None, degree=1, smoothing=0.0,
         reference=None, singular=False):
    values = values.reshape(len(centres), -1)
    eps = 1.0 if epsilon is None else epsilon
    scipy_answer = None
    scipy_error = None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            interp = RBFInterpolator(
                centres, values, kernel=kernel, epsilon=eps, degree=degree, smoothing=smoothing
            )
        scipy_answer = {
            "at_queries": interp(queries).tolist(),
            "at_centres": interp(centres).tolist(),
        }
    except np.linalg.LinAlgError as e:
        scipy_error = str(e)
    if singular:
        # LAPACK's LU of an exactly singular system may meet a rounding-sized pivot rather than
        # a zero one, and answer with meaningless numbers: not a reference.
        scipy_answer, scipy_error = None, "singular system: no reference"
    powers = _monomial_powers(centres.shape[1], degree, np)
    lhs, _, _, _ = _build_system(
        centres, values, np.full(len(centres), float(smoothing)), kernel, float(eps), powers, np
    )
    return {
        "name": name,
        "property": prop,
        "kernel": kernel,
        "epsilon": epsilon,
        "degree": degree,
        "smoothing": smoothing,
        "condition_1norm": float(np.linalg.cond(lhs, 1)),
        "centres": centres.tolist(),
        "values": values.tolist(),
        "queries": queries.tolist(),
        "scipy": scipy_answer,
        "scipy_error": scipy_error,
        "exact": exact(centres, values, queries, kernel, eps, degree, smoothing),
        "reference": reference,
    }


def least_squares(centres, values, queries, degree, normalise=True):
    """The least-squares polynomial of `degree` (0 or 1) at the queries."""
    lo, hi = centres.min(axis=0), centres.max(axis=0)
    shift, scale = (lo + hi) / 2, np.where(hi > lo, (hi - lo) / 2, 1.0)

    def design(p):
        p = (p - shift) / scale if normalise else p
        cols = [np.ones(len(p))] + ([p[:, k] for k in range(p.shape[1])] if degree == 1 else [])
        return np.column_stack(cols)

    coef, *_ = np.linalg.lstsq(design(centres), values.reshape(len(centres), -1), rcond=None)
    return (design(queries) @ coef).tolist()


def main() -> None:
    rng = np.random.default_rng(SEED)
    cases = []

    # Issue #36, cases 1-3: 50 points uniform in [0,1]², y = sin 3x₀ + x₁², ε = 1, affine tail.
    x = rng.uniform(0, 1, (50, 2))
    y = np.sin(3 * x[:, 0]) + x[:, 1] ** 2
    xq = rng.uniform(0, 1, (50, 2))
    for kernel in SHAPE_KERNELS:
        cases.append(case(f"issue36_{kernel}_eps1", "misfit", x, y, xq, kernel, 1.0))

    # Issue #36, case 4: thin-plate with smoothing 1e12 tends to the least-squares plane.
    x = rng.uniform(0, 1, (60, 2))
    y = x[:, 0] + 2 * x[:, 1] + 0.1 * np.sin(17 * x[:, 0])
    xq = rng.uniform(0, 1, (50, 2))
    cases.append(
        case("issue36_thin_plate_smoothing_1e12", "smoothing_limit", x, y, xq,
             "thin_plate_spline", smoothing=1e12,
             reference={"name": "least_squares_plane",
                        "at_queries": least_squares(x, y, xq, 1), "tolerance": 1e-6})
    )

    # Issue #36, cases 5-6: 40 points in [0,1]², scaled; the unscaled fit is the reference.
    x = rng.uniform(0, 1, (40, 2))
    y = np.sin(3 * x[:, 0]) + x[:, 1] ** 2
    xq = rng.uniform(0, 1, (30, 2))
    for kernel, factor in [("thin_plate_spline", 1e3), ("cubic", 1e-3), ("cubic", 1e3)]:
        base = RBFInterpolator(x, y[:, None], kernel=kernel, degree=1)(xq)
        cases.append(
            case(f"issue36_{kernel}_scaled_{factor:g}", "scale_invariance", x * factor, y,
                 xq * factor, kernel,
                 reference={"name": "unscaled_fit", "at_queries": base.tolist(),
                            "tolerance": 1e-8})
        )

    # scipy: test_interpolation_misfit_2d (every kernel, ε = 5) and _1d.
    x2, xq2 = halton(2, 50), halton(2, 40, skip=50)
    x1 = np.linspace(0, 1, 12)[:, None]
    xq1 = np.linspace(-0.1, 1.1, 17)[:, None]
    for kernel in KERNELS:
        eps = 5.0 if kernel in SHAPE_KERNELS else None
        cases.append(case(f"misfit_2d_{kernel}", "misfit", x2, franke(x2), xq2, kernel, eps))
        cases.append(case(f"misfit_1d_{kernel}", "misfit", x1, one_d(x1), xq1, kernel, eps))

    # scipy: test_polynomial_reproduction (degrees 0 and 1, the tails exsets has).
    xp, xqp = halton(2, 30, skip=100), rng.uniform(-0.5, 1.5, (20, 2))
    a = rng.normal(size=3)
    for kernel in KERNELS:
        eps = 3.0 if kernel in SHAPE_KERNELS else None
        for degree in ([0, 1] if kernel not in ("thin_plate_spline", "cubic") else [1]):
            f = lambda p: a[0] + (a[1] * p[:, 0] + a[2] * p[:, 1] if degree == 1 else 0 * p[:, 0])
            cases.append(
                case(f"polynomial_degree{degree}_{kernel}", "polynomial_reproduction", xp, f(xp),
                     xqp, kernel, eps, degree,
                     reference={"name": "polynomial", "at_queries": f(xqp)[:, None].tolist(),
                                "tolerance": 1e-8})
            )

    # scipy: test_smoothing_limit_1d/_2d: huge smoothing gives the least-squares polynomial.
    for kernel in KERNELS:
        eps = 3.0 if kernel in SHAPE_KERNELS else None
        for dim, (xs, ys, qs) in [(1, (x1, one_d(x1), xq1)), (2, (x2, franke(x2), xq2))]:
            cases.append(
                case(f"smoothing_limit_{dim}d_{kernel}", "smoothing_limit", xs, ys, qs, kernel,
                     eps, 1, 1e10,
                     reference={"name": "least_squares_polynomial",
                                "at_queries": least_squares(xs, ys, qs, 1), "tolerance": 1e-6})
            )

    # Scale invariance (scipy's test_scale_invariance, restated for kernels without ε).
    xs, qs = halton(2, 40, skip=200), halton(2, 20, skip=240)
    for kernel in SCALE_INVARIANT:
        base = RBFInterpolator(xs, franke(xs)[:, None], kernel=kernel, degree=1)(qs)
        for factor in (1e-3, 1e3):
            cases.append(
                case(f"scale_invariance_{kernel}_{factor:g}", "scale_invariance", xs * factor,
                     franke(xs), qs * factor, kernel,
                     reference={"name": "unscaled_fit", "at_queries": base.tolist(),
                                "tolerance": 1e-8})
            )

    # scipy: test_extreme_domains, at 1e±8: the fit on x·s + t equals the fit on x (ε / s).
    for kernel in KERNELS:
        eps = 5.0 if kernel in SHAPE_KERNELS else None
        base = RBFInterpolator(xs, franke(xs)[:, None], kernel=kernel, epsilon=eps or 1.0,
                               degree=1)(qs)
        for s, t in [(1e8, 1e8), (1e8, 1e13), (1e-8, 1e-8), (1e-8, 1e-3)]:
            cases.append(
                case(f"extreme_domain_{kernel}_scale{s:g}_shift{t:g}", "scale_invariance",
                     xs * s + t, franke(xs), qs * s + t, kernel,
                     None if eps is None else eps / s,
                     reference={"name": "unscaled_fit", "at_queries": base.tolist(),
                                "tolerance": 1e-8})
            )

    # scipy: test_vector_data: many outputs fit as each would alone.
    many = np.column_stack([franke(x2), np.sin(4 * x2[:, 0]), x2[:, 0] * x2[:, 1], -franke(x2)])
    for kernel in ("thin_plate_spline", "gaussian"):
        eps = 5.0 if kernel == "gaussian" else None
        cases.append(case(f"many_outputs_{kernel}", "many_outputs", x2, many, xq2, kernel, eps))

    # Repeated centres: two exact repeats (one with another value), without smoothing (singular:
    # the least-squares answer of the pseudo-inverse is the reference) and with smoothing
    # (regular: scipy's answer).
    xd = np.vstack([halton(2, 28, skip=300), halton(2, 1, skip=305), halton(2, 1, skip=310)])
    yd = franke(xd)
    yd[-1] += 0.5
    qd = halton(2, 20, skip=400)
    powers = _monomial_powers(2, 1, np)
    lhs, rhs, shift, scale = _build_system(xd, yd[:, None], np.zeros(len(xd)), "linear", 1.0,
                                           powers, np)
    coeffs, *_ = np.linalg.lstsq(lhs, rhs, rcond=1e-12)
    features = _build_evaluation_coefficients(qd, xd, "linear", 1.0, powers, shift, scale, np)
    cases.append(
        case("repeated_centres_linear", "repeated_centres", xd, yd, qd, "linear", singular=True,
             reference={"name": "minimum_norm_least_squares",
                        "at_queries": (features @ coeffs).tolist(), "tolerance": 1e-8})
    )
    cases.append(
        case("repeated_centres_linear_smoothed", "repeated_centres", xd, yd, qd, "linear",
             smoothing=1e-3)
    )

    root = pathlib.Path(__file__).resolve().parent.parent
    out = root / "crates" / "exsets-core" / "tests" / "fixtures" / "rbf_scipy_suite.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        "scipy_version": scipy.__version__,
        "numpy_version": np.__version__,
        "mpmath_version": mpmath.__version__,
        "seed": SEED,
        "cases": cases,
    }
    out.write_text(json.dumps(doc, separators=(",", ":")) + "\n")
    print(f"wrote {len(cases)} cases, {out.stat().st_size} bytes to {out}")


if __name__ == "__main__":
    main()
