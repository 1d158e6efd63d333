//! RBF fit and evaluation speed. Compare with `python3 scripts/bench_scipy_rbf.py`, which times
//! scipy's `RBFInterpolator` on bit-identical problems (same splitmix64 data).
//!
//! Run: `cargo bench -p exsets-bench --bench rbf`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use exsets_core::rbf::{CardinalRbf, Kernel, Rbf, RbfParams, Tail};
use exsets_core::rng::SplitMix64;

/// `rows` × `cols` uniforms from splitmix64 (mirrored in the Python script, so both sides see
/// the same numbers).
fn matrix(rng: &mut SplitMix64, rows: usize, cols: usize) -> Vec<Vec<f64>> {
    (0..rows)
        .map(|_| (0..cols).map(|_| rng.uniform()).collect())
        .collect()
}

/// Centres, values and queries of one problem.
type Problem = (Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<Vec<f64>>);

/// One problem, seeded by its size.
fn problem(n: usize, m: usize, queries: usize) -> Problem {
    let mut rng = SplitMix64::new(n as u64 * 1_000_003 + m as u64);
    let centres = matrix(&mut rng, n, 2);
    let values = matrix(&mut rng, n, m);
    let qs = matrix(&mut rng, queries, 2);
    (centres, values, qs)
}

fn params() -> RbfParams {
    // scipy's default degree for the linear kernel is 0: a constant tail.
    RbfParams::new(Kernel::Linear).with_tail(Tail::Constant)
}

fn benches(c: &mut Criterion) {
    let p = params();

    let (centres, values, _) = problem(1000, 128, 0);
    c.bench_function("a_fit_n1000_m128", |b| {
        b.iter(|| {
            Rbf::fit(&p, black_box(&centres), black_box(&values))
                .expect("benchmark problem is well posed")
        });
    });

    // Around the size where the fit switches to every rayon thread, and below it.
    for n in [250, 4000] {
        let (centres, values, _) = problem(n, 128, 0);
        let mut group = c.benchmark_group("a_fit_sizes");
        group.sample_size(10);
        group.bench_function(format!("n{n}_m128"), |b| {
            b.iter(|| {
                Rbf::fit(&p, black_box(&centres), black_box(&values))
                    .expect("benchmark problem is well posed")
            });
        });
        group.finish();
    }

    let (centres, values, queries) = problem(1000, 128, 1000);
    let rbf = Rbf::fit(&p, &centres, &values).expect("benchmark problem is well posed");
    eprintln!(
        "n=1000: solver {:?}, condition estimate {:.3e}",
        rbf.solver(),
        rbf.condition_estimate()
    );
    c.bench_function("b_eval_batch_1000q_n1000_m128", |b| {
        b.iter(|| {
            rbf.eval_batch(black_box(&queries))
                .expect("benchmark problem is well posed")
        });
    });

    let (centres, values, queries) = problem(33, 128, 1);
    let rbf = Rbf::fit(&p, &centres, &values).expect("benchmark problem is well posed");
    let mut out = vec![0.0; 128];
    c.bench_function("c_eval_one_n33_m128", |b| {
        b.iter(|| {
            rbf.eval_into(black_box(&queries[0]), &mut out)
                .expect("benchmark problem is well posed")
        });
    });
    let card = CardinalRbf::fit(&p, &centres).expect("benchmark problem is well posed");
    let mut w = vec![0.0; 33];
    c.bench_function("c2_cardinal_weights_n33", |b| {
        b.iter(|| {
            card.weights_into(black_box(&queries[0]), &mut w)
                .expect("benchmark problem is well posed")
        });
    });

    for n in [4, 20, 60, 120] {
        let (centres, values, _) = problem(n, 128, 0);
        c.bench_function(&format!("d_fit_small_n{n}_m128"), |b| {
            b.iter(|| {
                Rbf::fit(&p, black_box(&centres), black_box(&values))
                    .expect("benchmark problem is well posed")
            });
        });
    }
}

criterion_group!(rbf, benches);
criterion_main!(rbf);
