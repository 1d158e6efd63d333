#!/usr/bin/env python3
"""Time scipy.interpolate.RBFInterpolator on the problems of crates/exsets-bench/benches/rbf.rs.

The data are bit-identical to the Rust benchmark's (same splitmix64 stream). Prints the median
of several timed repeats per problem.

Usage: python3 scripts/bench_scipy_rbf.py
"""

import statistics
import time

import numpy as np
import scipy
from scipy.interpolate import RBFInterpolator

MASK = (1 << 64) - 1


class SplitMix:
    def __init__(self, seed: int) -> None:
        self.state = seed & MASK

    def next_f64(self) -> float:
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        z ^= z >> 31
        return (z >> 11) / float(1 << 53)

    def matrix(self, rows: int, cols: int) -> np.ndarray:
        return np.array([[self.next_f64() for _ in range(cols)] for _ in range(rows)]).reshape(
            rows, cols
        )


def problem(n: int, m: int, queries: int):
    rng = SplitMix(n * 1_000_003 + m)
    return rng.matrix(n, 2), rng.matrix(n, m), rng.matrix(queries, 2)


def median_time(fn, repeats: int, inner: int) -> float:
    fn()
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        samples.append((time.perf_counter() - t0) / inner)
    return statistics.median(samples)


def fit(c, v):
    return RBFInterpolator(c, v, kernel="linear", degree=0)


def show(name: str, seconds: float) -> None:
    if seconds >= 1e-3:
        print(f"{name:34s} {seconds * 1e3:10.3f} ms")
    else:
        print(f"{name:34s} {seconds * 1e6:10.3f} us")


def main() -> None:
    print(f"scipy {scipy.__version__}, numpy {np.__version__}")
    c, v, _ = problem(1000, 128, 0)
    show("a_fit_n1000_m128", median_time(lambda: fit(c, v), 15, 1))

    for n in (250, 4000):
        c, v, _ = problem(n, 128, 0)
        show(f"a_fit_sizes/n{n}_m128", median_time(lambda: fit(c, v), 7 if n > 1000 else 15, 1))

    c, v, q = problem(1000, 128, 1000)
    interp = fit(c, v)
    show("b_eval_batch_1000q_n1000_m128", median_time(lambda: interp(q), 15, 1))

    c, v, q = problem(33, 128, 1)
    interp = fit(c, v)
    show("c_eval_one_n33_m128", median_time(lambda: interp(q), 15, 2000))

    for n in (4, 20, 60, 120):
        c, v, _ = problem(n, 128, 0)
        show(f"d_fit_small_n{n}_m128", median_time(lambda: fit(c, v), 15, 200))


if __name__ == "__main__":
    main()
