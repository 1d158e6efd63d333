//! Query-time speed on a paper-scale arm model: one query (selection + shape network), a
//! session step, and a parallel batch; and one query and a session step with a 3-D parameter
//! (the arm with its shoulder on a rail, the bench's `rail_walk_3d`).
//!
//! `cargo bench -p exsets-bench --bench query`

use std::hint::black_box;

use armsim::{GridSpec, Preset, Rail, RailWalkSpec, WalkSpec};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use exsets_core::{
    LearnParams, RegionRule, Session, SetModel, Synthesis, Synthesizer, learn_trajectory,
    sets::Seeds,
};

/// One stateless query of `model` (cycling through `queries`) and one session step (along
/// `path`), into `group`.
fn one_query_and_session<Q: AsRef<[f64]>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    model: &SetModel,
    queries: &[Q],
    path: &[&[f64]],
) {
    let mut out = Synthesis::with_sizes(model.shape_len(), model.param_dim());
    let mut i = 0;
    group.bench_function("set model, one query", |b| {
        b.iter(|| {
            i = (i + 1) % queries.len();
            model
                .synthesize_into(black_box(queries[i].as_ref()), &mut out)
                .expect("query");
        });
    });
    let mut session = Session::new(model);
    let mut j = 0;
    group.bench_function("session, one step along the trajectory", |b| {
        b.iter(|| {
            j = (j + 1) % path.len();
            session
                .synthesize_into(black_box(path[j]), &mut out)
                .expect("query");
        });
    });
}

fn query(c: &mut Criterion) {
    let scene = Preset::Paper.scene();
    let examples = scene
        .random_walk(&WalkSpec {
            samples: 400,
            ..WalkSpec::default()
        })
        .expect("walk")
        .seq;
    // 32 × 32 hand positions over the canvas.
    let queries = scene.grid(&GridSpec::default()).expect("grid").params();
    let path: Vec<&[f64]> = examples
        .examples()
        .iter()
        .map(|e| e.param.as_slice())
        .collect();
    for (name, validity) in [
        ("support", RegionRule::Support { max_edge: 12.0 }),
        ("validated, no margin", RegionRule::ValidatedCore),
        ("validated", RegionRule::Validated),
    ] {
        let params = LearnParams::new(2.0)
            .with_seeds(Seeds::Every(8))
            .with_validity(validity);
        let learned = learn_trajectory(&examples, params).expect("learn");
        let model = SetModel::new(&examples, &learned).expect("model");
        let centres: usize = (0..model.set_count()).map(|s| model.centres(s).len()).sum();
        eprintln!(
            "{name}: {} examples, {} sets, {:.1} centres a set, {} contour points",
            examples.len(),
            model.set_count(),
            centres as f64 / model.set_count() as f64,
            model.shape_len()
        );
        let mut group = c.benchmark_group(format!("query/{name}"));
        one_query_and_session(&mut group, &model, &queries, &path);
        group.bench_function("set model, 1024-query batch (rayon)", |b| {
            b.iter(|| model.synthesize_batch(black_box(&queries)).expect("batch"));
        });
        group.finish();
    }
}

/// The bench's `rail_walk_3d` at full size: 1,000 examples, its ε, and its query lattice
/// (a 30 × 30 canvas grid at 5 shoulder positions), mostly outside the examples' hull.
fn query_3d(c: &mut Criterion) {
    let rail = Rail::new();
    let examples = rail
        .walk(&RailWalkSpec {
            samples: 1000,
            seed: 11,
            ..RailWalkSpec::default()
        })
        .expect("rail walk");
    let queries = rail.lattice(30, 5).expect("lattice");
    let path: Vec<&[f64]> = examples
        .examples()
        .iter()
        .map(|e| e.param.as_slice())
        .collect();
    let learned = learn_trajectory(&examples, LearnParams::new(1.0)).expect("learn");
    let model = SetModel::new(&examples, &learned).expect("model");
    eprintln!(
        "rail: {} examples, {} sets, {} queries",
        examples.len(),
        model.set_count(),
        queries.len()
    );
    let mut group = c.benchmark_group("query_3d/rail, validated");
    one_query_and_session(&mut group, &model, &queries, &path);
    group.finish();
}

criterion_group!(benches, query, query_3d);
criterion_main!(benches);
