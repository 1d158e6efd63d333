#!/usr/bin/env python3
"""Generate scipy RBFInterpolator parity fixtures for exsets-core's RBF module.

Writes crates/exsets-core/tests/fixtures/rbf_scipy.json: random centres/values/queries (fixed
seed) for every kernel and every polynomial degree scipy accepts for it (its minimum degree and
up, within -1/0/1; plus the paper's linear kernel with degree -1, which scipy accepts with a
warning), in dimensions 1-3, output widths 1-3, with smoothing 0 and > 0.

Usage: python3 scripts/rbf_fixtures.py   (from the repository root; scipy >= 1.9)
"""

import json
import pathlib
import warnings

import numpy as np
import scipy
from scipy.interpolate import RBFInterpolator

# (scipy kernel name, epsilon or None, degrees). Degrees below scipy's minimum are left out,
# except linear with -1 (the paper's network), which scipy solves after a UserWarning.
KERNELS = [
    ("linear", None, [-1, 0, 1]),
    ("thin_plate_spline", None, [1]),
    ("cubic", None, [1]),
    ("multiquadric", 3.0, [0, 1]),
    ("gaussian", 3.0, [-1, 0, 1]),
    ("inverse_multiquadric", 3.0, [-1, 0, 1]),
]

# Data are redrawn until the system's 1-norm condition is below this, so that two different
# backward-stable solvers (scipy's LAPACK LU, ours) must agree to far better than 1e-9.
MAX_CONDITION = 1e6


def condition(centres, kernel, epsilon, degree, smoothing):
    from scipy.interpolate._rbfinterp_np import _build_system, _monomial_powers

    n, dim = centres.shape
    powers = _monomial_powers(dim, degree, np)
    lhs, _, _, _ = _build_system(
        centres, np.zeros((n, 1)), np.full(n, smoothing), kernel, float(epsilon), powers, np
    )
    return float(np.linalg.cond(lhs, 1))


def main() -> None:
    rng = np.random.default_rng(19980101)
    cases = []
    for kernel, epsilon, degrees in KERNELS:
        for degree in degrees:
            for dim in (1, 2, 3):
                for smoothing in (0.0, 0.05):
                    if kernel == "linear" and degree == -1 and smoothing > 0:
                        continue
                    n = int(rng.integers(8, 14))
                    width = int(rng.integers(1, 4))
                    eps = 1.0 if epsilon is None else epsilon
                    while True:
                        centres = rng.uniform(-1.0, 1.0, size=(n, dim))
                        cond = condition(centres, kernel, eps, degree, smoothing)
                        if cond < MAX_CONDITION:
                            break
                    values = rng.normal(size=(n, width))
                    queries = rng.uniform(-1.2, 1.2, size=(5, dim))
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", UserWarning)
                        interp = RBFInterpolator(
                            centres,
                            values,
                            kernel=kernel,
                            epsilon=eps,
                            degree=degree,
                            smoothing=smoothing,
                        )
                    expected = interp(queries)
                    cases.append(
                        {
                            "kernel": kernel,
                            "epsilon": epsilon,
                            "degree": degree,
                            "smoothing": smoothing,
                            "condition_1norm": cond,
                            "centres": centres.tolist(),
                            "values": values.tolist(),
                            "queries": queries.tolist(),
                            "expected": expected.tolist(),
                            "at_centres": interp(centres).tolist(),
                        }
                    )
    root = pathlib.Path(__file__).resolve().parent.parent
    out = root / "crates" / "exsets-core" / "tests" / "fixtures" / "rbf_scipy.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = {"scipy_version": scipy.__version__, "seed": 19980101, "cases": cases}
    out.write_text(json.dumps(doc, separators=(",", ":")) + "\n")
    print(f"wrote {len(cases)} cases, {out.stat().st_size} bytes to {out}")


if __name__ == "__main__":
    main()
