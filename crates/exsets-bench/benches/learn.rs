//! Set learning speed on realistic arm trajectories, planar and with a 3-D parameter (the arm
//! with its shoulder on a rail); run with `RAYON_NUM_THREADS=1` for the one-core figure:
//! `cargo bench -p exsets-bench --bench learn`

use std::hint::black_box;

use armsim::{Preset, Rail, RailWalkSpec, WalkSpec};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use exsets_core::{LearnParams, RegionRule, learn_trajectory};

fn learn(c: &mut Criterion) {
    let scene = Preset::Paper.scene();
    let mut group = c.benchmark_group("learn_trajectory");
    group.sample_size(10);
    for samples in [500, 2000, 8000] {
        let examples = scene
            .random_walk(&WalkSpec {
                samples,
                ..WalkSpec::default()
            })
            .expect("walk")
            .seq;
        for (name, validity) in [
            ("convex hull", RegionRule::ConvexHull),
            ("support", RegionRule::Support { max_edge: 12.0 }),
            ("validated, no margin", RegionRule::ValidatedCore),
            ("validated", RegionRule::Validated),
        ] {
            let params = LearnParams::new(1.0).with_validity(validity);
            group.bench_with_input(BenchmarkId::new(name, samples), &examples, |b, ex| {
                b.iter(|| learn_trajectory(black_box(ex), params.clone()).expect("learn"));
            });
        }
    }
    group.finish();
    // The bench's `rail_walk_3d` walk, at its ε.
    let rail = Rail::new();
    let mut group = c.benchmark_group("learn_trajectory_3d");
    group.sample_size(10);
    for samples in [500, 1000] {
        let examples = rail
            .walk(&RailWalkSpec {
                samples,
                seed: 11,
                ..RailWalkSpec::default()
            })
            .expect("rail walk");
        let params = LearnParams::new(1.0);
        group.bench_with_input(
            BenchmarkId::new("rail, validated", samples),
            &examples,
            |b, ex| {
                b.iter(|| learn_trajectory(black_box(ex), params.clone()).expect("learn"));
            },
        );
    }
    group.finish();
}

criterion_group!(benches, learn);
criterion_main!(benches);
