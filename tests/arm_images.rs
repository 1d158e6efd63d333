//! End to end on the arm world: images synthesized by example sets (shape and texture
//! coupled) against armsim's ground-truth renders, and against the single global network.
//!
//! Quality is PSNR over the union of the true and synthesized arm's bounding boxes (plus
//! 3 px), the synthesized arm composited over the scene without arm.
//!
//! Measured (paper preset, 256 × 256, 500-example rendered walk, ε = 1): about 17–18.5 dB mean,
//! 14.5–16 dB worst, even at an example's own parameter. The ceiling is the sleeve texture
//! and the renderer, not the interpolation: the sleeve's 1-px dark rings and the dark outline
//! stroke (half of it outside the contour, so outside the silhouette the warp draws) are
//! blurred or lost by bilinear resampling to the canonical frame and back, and where the
//! forearm overlaps the upper arm at the elbow one silhouette cannot layer two links. The
//! floors below sit about 1 dB under the measured values.

use armsim::{ImageMode, Preset, Scene, WalkSpec};
use exsets_core::{
    ExampleSeq, GlobalImageRbf, ImageModel, ImageOptions, ImageSynthesis, Kernel, LearnParams,
    PremulImage, RbfParams, Tail, learn_trajectory,
};
use std::sync::OnceLock;

use glam::DVec2;
use image::RgbaImage;

const SAMPLES: usize = 500;

fn walk(scene: &Scene, samples: usize, seed: u64, images: ImageMode) -> armsim::Trajectory {
    scene
        .random_walk(&WalkSpec {
            samples,
            seed,
            images,
            ..WalkSpec::default()
        })
        .expect("walk")
}

struct World {
    scene: Scene,
    examples: ExampleSeq,
    elbows: Vec<armsim::Elbow>,
    model: ImageModel,
    background: RgbaImage,
}

fn world() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(build_world)
}

fn build_world() -> World {
    let scene = Preset::Paper.scene();
    let t = walk(&scene, SAMPLES, 1, ImageMode::Render);
    let learned = learn_trajectory(&t.seq, LearnParams::new(1.0)).expect("learn");
    let model = ImageModel::new(&t.seq, &learned, ImageOptions::new()).expect("image model");
    let background = scene.render_poses(&[], 1.0);
    World {
        scene,
        examples: t.seq,
        elbows: t.elbows,
        model,
        background,
    }
}

/// PSNR (dB) of `synth` composited over `background` against `truth`, over the bounding box
/// of both contours plus 3 px.
fn psnr(
    truth: &RgbaImage,
    background: &RgbaImage,
    synth: &PremulImage,
    contours: [&[DVec2]; 2],
) -> f64 {
    let (w, h) = truth.dimensions();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in contours.iter().flat_map(|c| c.iter()) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let x0 = (lo.x - 3.0).floor().max(0.0) as u32;
    let y0 = (lo.y - 3.0).floor().max(0.0) as u32;
    let x1 = ((hi.x + 3.0).ceil() as u32).min(w);
    let y1 = ((hi.y + 3.0).ceil() as u32).min(h);
    let (mut sum, mut n) = (0.0, 0usize);
    for y in y0..y1 {
        for x in x0..x1 {
            let s = synth.get(x, y).expect("in the image");
            let bg = background.get_pixel(x, y).0;
            let t = truth.get_pixel(x, y).0;
            let a = f64::from(s[3]) / 255.0;
            for c in 0..3 {
                let v = f64::from(s[c]) + f64::from(bg[c]) * (1.0 - a);
                let d = v - f64::from(t[c]);
                sum += d * d;
                n += 1;
            }
        }
    }
    let mse = (sum / n as f64).max(1e-12);
    10.0 * (255.0 * 255.0 / mse).log10()
}

fn hand(p: &[f64]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

fn truth_psnr(world: &World, out: &ImageSynthesis, at: DVec2) -> f64 {
    let truth = world.scene.truth(at).expect("reachable");
    let image = world.scene.render(&truth.pose);
    psnr(
        &image,
        &world.background,
        out.image().expect("an image"),
        [&truth.contour, &out.synthesis().shape],
    )
}

#[test]
fn set_images_match_the_true_render_inside_set_regions() {
    let world = world();
    let held_out = walk(&world.scene, 400, 2, ImageMode::None);
    let mut out = ImageSynthesis::new();
    let mut values = Vec::new();
    for ex in held_out.seq.examples() {
        world
            .model
            .synthesize_into(&ex.param, &mut out)
            .expect("query");
        if out.synthesis().clamped {
            continue;
        }
        values.push(truth_psnr(world, &out, hand(&ex.param)));
    }
    assert!(
        values.len() >= 10,
        "{} unclamped held-out queries",
        values.len()
    );
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let worst = values.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!(
        "held-out inside regions: {} queries, PSNR mean {mean:.2} dB, worst {worst:.2} dB",
        values.len()
    );
    assert!(mean > 16.5, "mean PSNR {mean:.2} dB");
    assert!(worst > 13.5, "worst PSNR {worst:.2} dB");
}

#[test]
fn at_an_examples_own_parameter_its_image_comes_back() {
    let world = world();
    let mut out = ImageSynthesis::new();
    let mut values = Vec::new();
    for &i in world.model.textured_examples().iter().step_by(5) {
        let ex = &world.examples.examples()[i];
        world
            .model
            .synthesize_into(&ex.param, &mut out)
            .expect("query");
        values.push(psnr(
            ex.image.as_ref().expect("rendered"),
            &world.background,
            out.image().expect("an image"),
            [&ex.shape, &out.synthesis().shape],
        ));
    }
    let worst = values.iter().copied().fold(f64::INFINITY, f64::min);
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    eprintln!(
        "examples' own parameters: {} examples, PSNR mean {mean:.2} dB, worst {worst:.2} dB",
        values.len()
    );
    assert!(mean > 17.5, "mean PSNR {mean:.2} dB");
    assert!(worst > 14.5, "worst PSNR {worst:.2} dB");
}

#[test]
fn near_the_elbow_boundary_sets_beat_the_global_network() {
    let world = world();
    let rbf = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
    let global = GlobalImageRbf::new(&world.examples, &rbf, ImageOptions::new()).expect("global");
    // Hands where the walk switched configuration: midpoints of consecutive examples with
    // different elbows, where the truth is still defined.
    let ex = world.examples.examples();
    let mut queries = Vec::new();
    for i in 1..ex.len() {
        if world.elbows[i] != world.elbows[i - 1] {
            let mid = (hand(&ex[i].param) + hand(&ex[i - 1].param)) / 2.0;
            if world.scene.truth(mid).is_ok() {
                queries.push(mid);
            }
        }
    }
    assert!(queries.len() >= 3, "{} boundary crossings", queries.len());
    let (mut sets, mut single) = (Vec::new(), Vec::new());
    let mut out = ImageSynthesis::new();
    for q in &queries {
        world
            .model
            .synthesize_into(&[q.x, q.y], &mut out)
            .expect("query");
        sets.push(truth_psnr(world, &out, *q));
        global
            .synthesize_into(&[q.x, q.y], &mut out)
            .expect("query");
        single.push(truth_psnr(world, &out, *q));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    eprintln!(
        "elbow boundary: {} queries, PSNR sets {:.2} dB vs global {:.2} dB",
        queries.len(),
        mean(&sets),
        mean(&single)
    );
    assert!(
        mean(&sets) > mean(&single) + 1.0,
        "sets {:.2} dB vs global {:.2} dB",
        mean(&sets),
        mean(&single)
    );
}
