//! Image synthesis speed: one frame from an `ImageModel` (set selection, shape network,
//! cardinal weights, texture blend, warp) at 256 × 256 (armsim's canvas) and at 512 × 512
//! (the same world scaled ×2), answered by a set with at most 16 centres, with the default
//! image options (canonical textures of 2 texels per pixel).
//!
//! The world is the warp fixtures' bent two-link strip with armsim's proportions (upper link
//! 70 px, forearm 58 px, 14 px wide at 256 × 256), posed along a serpentine walk over its two
//! joint angles and painted with a smooth pattern; core's benches cannot use armsim itself
//! (armsim depends on core). The `*_two_parts` frames draw the same arm as armsim's figure is
//! drawn: two parts, each link a capsule with its own mesh and textures, the forearm
//! composited over the upper arm.
//!
//! `image_model_paper_walk` builds the image model the viewer starts with: armsim's paper
//! scene, a 1,500-step walk (seed 1), learned with ε = 1 px; each textured example is
//! rendered, warped to the canonical frame per part, and its occluded texels completed.
//! Run with `cargo bench -p exsets-bench --bench synth`.

#[path = "../../exsets-core/tests/warp_support/mod.rs"]
mod warp_support;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use exsets_core::{
    Example, ExampleSeq, ImageModel, ImageOptions, ImageSynthesis, LearnParams, SetModel,
    learn_trajectory,
};
use glam::DVec2;
use warp_support::{PART_POINTS, arm_contour, pattern, render, render_parts, two_part_arm};

const MAX_CENTRES: usize = 16;

/// The arm with armsim's proportions at `scale`, drawn by `figure` ([`arm_contour`] or
/// [`two_part_arm`]).
fn arm(
    figure: fn(DVec2, f64, f64, f64, f64, f64) -> Vec<DVec2>,
    scale: f64,
    a1: f64,
    bend: f64,
) -> Vec<DVec2> {
    figure(
        DVec2::new(64.0, 150.0) * scale,
        70.0 * scale,
        58.0 * scale,
        a1,
        bend,
        14.0 * scale,
    )
}

/// The figure of a bench: one bent strip, or two capsules.
#[derive(Clone, Copy)]
enum Figure {
    Strip,
    TwoParts,
}

/// The model and a query answered by a set with at most [`MAX_CENTRES`] centres.
fn fixture(scale: f64, figure: Figure) -> (ImageModel, Vec<f64>, usize) {
    let side = (256.0 * scale) as u32;
    let (cols, rows) = (12, 10);
    let mut examples = Vec::new();
    for r in 0..rows {
        for k in 0..cols {
            let c = if r % 2 == 0 { k } else { cols - 1 - k };
            let a1 = -0.9 + 0.8 * f64::from(c) / f64::from(cols - 1);
            let bend = 0.2 + 1.2 * f64::from(r) / f64::from(rows - 1);
            let (shape, image) = match figure {
                Figure::Strip => {
                    let shape = arm(arm_contour, scale, a1, bend);
                    let image = render(&shape, (side, side), |p| pattern(p / scale, 11.0));
                    (shape, image)
                }
                Figure::TwoParts => {
                    let shape = arm(two_part_arm, scale, a1, bend);
                    let (upper, fore) = shape.split_at(PART_POINTS);
                    let image = render_parts(&[upper, fore], (side, side), |k, p| {
                        pattern(p / scale, 11.0 + 3.0 * k as f64)
                    });
                    (shape, image)
                }
            };
            examples.push(Example::new(vec![a1, bend], shape).with_image(image));
        }
    }
    let seq = ExampleSeq::new(examples).expect("valid examples");
    let seq = match figure {
        Figure::Strip => seq,
        Figure::TwoParts => seq
            .with_parts(vec![PART_POINTS, PART_POINTS])
            .expect("two parts"),
    };
    let learned = learn_trajectory(&seq, LearnParams::new(0.5 * scale)).expect("learnable");
    let model = ImageModel::new(&seq, &learned, ImageOptions::new()).expect("image model");
    let sets = model.set_model();
    let best = (0..sets.set_count())
        .filter(|&s| sets.centres(s).len() <= MAX_CENTRES)
        .max_by_key(|&s| sets.centres(s).len())
        .or_else(|| (0..sets.set_count()).min_by_key(|&s| sets.centres(s).len()))
        .expect("at least one set");
    let query = learned.sets()[best].median_param().to_vec();
    (model, query, best)
}

fn bench(c: &mut Criterion) {
    for (scale, figure, name) in [
        (1.0, Figure::Strip, "image_frame_256"),
        (2.0, Figure::Strip, "image_frame_512"),
        (1.0, Figure::TwoParts, "image_frame_256_two_parts"),
        (2.0, Figure::TwoParts, "image_frame_512_two_parts"),
    ] {
        let (model, query, set) = fixture(scale, figure);
        let mut out = ImageSynthesis::new();
        model
            .synthesize_into(&query, &mut out)
            .expect("valid query");
        eprintln!(
            "{name}: {} sets, {} of 120 examples textured, query at set {set}'s median answered by set {:?} with {} centres, meshes (vertices, triangles, canonical frame) {:?}",
            model.set_model().set_count(),
            model.textured_examples().len(),
            out.synthesis().set,
            out.weights().len(),
            model
                .parts()
                .iter()
                .map(|p| (
                    p.mesh().vertex_count(),
                    p.mesh().triangles().len(),
                    p.mesh().frame().dimensions()
                ))
                .collect::<Vec<_>>(),
        );
        c.bench_function(name, |b| {
            b.iter(|| {
                model
                    .synthesize_into(black_box(&query), &mut out)
                    .expect("valid query");
            });
        });
    }
}

/// The image model of the viewer's default scene, built from its learned sets.
fn image_model(c: &mut Criterion) {
    let scene = armsim::Preset::Paper.scene();
    let walk = scene
        .random_walk(&armsim::WalkSpec {
            samples: 1500,
            seed: 1,
            ..armsim::WalkSpec::default()
        })
        .expect("a walk");
    let learned = learn_trajectory(&walk.seq, LearnParams::new(1.0)).expect("learnable");
    let sets = std::sync::Arc::new(SetModel::new(&walk.seq, &learned).expect("set model"));
    let build = || {
        ImageModel::from_set_model_with_images(
            std::sync::Arc::clone(&sets),
            &walk.seq,
            &learned,
            ImageOptions::new(),
            |i| Ok(scene.render(&walk.poses[i])),
        )
        .expect("image model")
    };
    eprintln!(
        "image_model_paper_walk: {} examples, {} textured",
        walk.seq.len(),
        build().textured_examples().len()
    );
    let mut group = c.benchmark_group("image_model");
    group.sample_size(10);
    group.bench_function("image_model_paper_walk", |b| b.iter(|| black_box(build())));
    group.finish();
}

criterion_group!(benches, bench, image_model);
criterion_main!(benches);
