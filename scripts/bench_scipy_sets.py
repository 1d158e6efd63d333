#!/usr/bin/env python3
"""SciPy baselines for `exsets bench`.

Reads the examples and queries that `exsets bench` exports (examples.json, queries.json in its
output directory), fits scipy's RBFInterpolator with the paper's linear kernel and an affine
tail (degree 1) -- once globally and once with neighbors=12 -- and writes the synthesized
contours as an `exsets-external` file that `exsets bench --score-external FILE` scores with
armsim's validity metric into the same table:

    cargo run --release -p exsets-cli -- bench --out bench-out
    python3 scripts/bench_scipy_sets.py bench-out bench-out/scipy.json
    cargo run --release -p exsets-cli -- bench --out bench-out --score-external bench-out/scipy.json

A comparison script only; nothing in the project depends on it at run time.
"""

import json
import sys
import time

import numpy as np
from scipy.interpolate import RBFInterpolator


def load(path, fmt, field, versions=(1,)):
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != fmt or doc.get("version") not in versions:
        sys.exit(f"{path}: expected format {fmt!r} version {' or '.join(map(str, versions))}")
    return doc[field]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: bench_scipy_sets.py BENCH_OUT_DIR OUTPUT.json")
    out_dir, output = sys.argv[1], sys.argv[2]
    examples = load(f"{out_dir}/examples.json", "exsets-examples", "examples", versions=(1, 2))
    queries = np.asarray(load(f"{out_dir}/queries.json", "exsets-queries", "queries"), dtype=float)
    params = np.asarray([e["param"] for e in examples], dtype=float)
    shapes = np.asarray([np.asarray(e["shape"], dtype=float).ravel() for e in examples])
    points = shapes.shape[1] // 2
    methods = []
    for name, neighbors in [("scipy RBFInterpolator, global", None),
                            ("scipy RBFInterpolator, neighbors = 12", 12)]:
        start = time.perf_counter()
        rbf = RBFInterpolator(params, shapes, kernel="linear", degree=1, neighbors=neighbors)
        fit = time.perf_counter() - start
        out = rbf(queries).reshape(len(queries), points, 2)
        methods.append({"name": name, "fit_time_s": fit, "shapes": out.tolist()})
        print(f"{name}: fit {fit:.3f} s", file=sys.stderr)
    with open(output, "w") as f:
        json.dump({"format": "exsets-external", "version": 1, "methods": methods}, f)


if __name__ == "__main__":
    main()
