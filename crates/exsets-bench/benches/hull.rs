//! Hull and region benchmarks: 2-D build, containment and nearest point per query.
//!
//! `cargo bench -p exsets-bench --bench hull`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use exsets_core::region::{Hull, SupportRegion};

/// Deterministic points in `[-1, 1]²` (fixed-seed LCG).
fn points(seed: u64, n: usize) -> Vec<[f64; 2]> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n).map(|_| [next(), next()]).collect()
}

fn build(c: &mut Criterion) {
    let mut g = c.benchmark_group("hull_build_2d");
    for n in [10, 50, 1000] {
        let pts = points(1, n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &pts, |b, pts| {
            b.iter(|| Hull::try_new(black_box(pts)));
        });
    }
    g.finish();
    let mut g = c.benchmark_group("support_build_2d");
    for n in [10, 50, 1000] {
        let pts = points(1, n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &pts, |b, pts| {
            b.iter(|| SupportRegion::try_new(black_box(pts), 0.3));
        });
    }
    g.finish();
}

fn queries(c: &mut Criterion) {
    // Queries in [-1.5, 1.5]²: about half inside a 50-point hull.
    let qs: Vec<[f64; 2]> = points(9, 1024)
        .iter()
        .map(|q| [1.5 * q[0], 1.5 * q[1]])
        .collect();
    for n in [10, 50, 1000] {
        let pts = points(1, n);
        let hull = Hull::try_new(&pts).unwrap_or_else(|e| panic!("{e}"));
        let support = SupportRegion::try_new(&pts, 0.3).unwrap_or_else(|e| panic!("{e}"));
        let mut g = c.benchmark_group(format!("query_2d_n{n}"));
        let mut i = 0;
        g.bench_function("hull_contains", |b| {
            b.iter(|| {
                i = (i + 1) & 1023;
                hull.contains(black_box(&qs[i]))
            });
        });
        let mut out = [0.0; 2];
        g.bench_function("hull_nearest", |b| {
            b.iter(|| {
                i = (i + 1) & 1023;
                hull.nearest_point_into(black_box(&qs[i]), &mut out)
            });
        });
        g.bench_function("support_contains", |b| {
            b.iter(|| {
                i = (i + 1) & 1023;
                support.contains(black_box(&qs[i]))
            });
        });
        g.bench_function("support_nearest", |b| {
            b.iter(|| {
                i = (i + 1) & 1023;
                support.nearest_point_into(black_box(&qs[i]), &mut out)
            });
        });
        g.finish();
    }
}

/// The query-time pattern: 30 small sets (12 points each, spread over the plane), test every
/// set, clamp to the nearest when none contains the query.
fn select_30(c: &mut Criterion) {
    let sets: Vec<Hull> = (0..30_u32)
        .map(|k| {
            let centre = [f64::from(k % 6) - 2.5, f64::from(k / 6) - 2.0];
            let pts: Vec<[f64; 2]> = points(100 + u64::from(k), 12)
                .iter()
                .map(|p| [centre[0] + 0.7 * p[0], centre[1] + 0.7 * p[1]])
                .collect();
            Hull::try_new(&pts).unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    let qs: Vec<[f64; 2]> = points(5, 1024)
        .iter()
        .map(|q| [3.5 * q[0], 3.0 * q[1]])
        .collect();
    let mut i = 0;
    c.bench_function("select_30_sets_contains_then_nearest", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let q = black_box(&qs[i]);
            if let Some(k) = sets.iter().position(|h| h.contains(q)) {
                return (k, 0.0);
            }
            let mut out = [0.0; 2];
            let mut best = (usize::MAX, f64::INFINITY);
            for (k, h) in sets.iter().enumerate() {
                let d = h.nearest_point_into(q, &mut out);
                if d < best.1 {
                    best = (k, d);
                }
            }
            best
        });
    });
    c.bench_function("select_30_sets_contains_all", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let q = black_box(&qs[i]);
            sets.iter().filter(|h| h.contains(q)).count()
        });
    });
}

criterion_group!(benches, build, queries, select_30);
criterion_main!(benches);
