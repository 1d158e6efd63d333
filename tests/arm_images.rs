//! End to end on the arm world: images synthesized by example sets (shape and texture
//! coupled) against armsim's ground-truth renders, and against the single global network.
//!
//! Quality is PSNR over the window around the true and the synthesized arm
//! ([`armsim::Window::around`]), the synthesized arm composited over the scene without arm:
//! the bench's measure.
//!
//! The scene: the paper preset, 256 × 256, a 500-example rendered walk, ε = 1, two parts,
//! canonical textures of 2 texels per pixel. The floors are issue #17's bars at the examples'
//! own parameters and at held-out hands inside regions (30 and 26 dB) and issue #31's in the
//! margins (26 dB); beyond the regions, answers where asked must beat clamped ones by far, and
//! at the elbow switch the sets must beat the global network, which blends both
//! configurations. What each measured: `docs/measurements.md` ("Images of the arm").

use armsim::{ImageMode, Preset, Scene, WalkSpec};
use exsets_core::{
    ExampleSeq, ImageModel, ImageOptions, ImageSynthesis, LearnParams,
    baseline::GlobalImageRbf,
    learn_trajectory,
    rbf::{Kernel, RbfParams, Tail},
    warp::{BlendWarper, PremulImage, TextureBlend},
};
use std::f64::consts::PI;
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
    let background = scene.backdrop();
    World {
        scene,
        examples: t.seq,
        elbows: t.elbows,
        model,
        background,
    }
}

/// PSNR (dB) of `synth` composited over `background` against `truth`, over the window
/// around both contours ([`armsim::Window::around`]): the bench's measure.
fn psnr(
    truth: &RgbaImage,
    background: &RgbaImage,
    synth: &PremulImage,
    contours: [&[DVec2]; 2],
) -> f64 {
    let image = armsim::composite(background, synth).expect("same size");
    let window = armsim::Window::around(&contours, truth.dimensions());
    armsim::psnr(truth, &image, window).expect("a window")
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
    // Inside the answering set's region; in its margin only (where its error bound, not an
    // example, vouches for it); beyond both (where the figure vouches for it); clamped.
    let (mut region, mut margin, mut beyond) = (Vec::new(), Vec::new(), Vec::new());
    let mut clamped = Vec::new();
    let (mut textures, mut weights, mut from_nearest) = (Vec::new(), Vec::new(), 0);
    for ex in held_out.seq.examples() {
        world
            .model
            .synthesize_into(&ex.param, &mut out)
            .expect("query");
        let s = out.synthesis();
        // The blend a caller that warps on its own asks for is the one the image blended.
        world
            .model
            .texture_blend_into(s, &mut textures, &mut weights)
            .expect("blend");
        assert_eq!(
            (&textures[..], &weights[..]),
            (out.texture_indices(), out.weights())
        );
        from_nearest += usize::from(s.from_nearest);
        let value = truth_psnr(world, &out, hand(&ex.param));
        if s.clamped {
            clamped.push(value);
            continue;
        }
        let set = s.set.expect("a set answers");
        let sets = world.model.set_model();
        if sets.region(set).contains(&ex.param) {
            region.push(value);
        } else if sets.covers(set, &ex.param) {
            margin.push(value);
        } else {
            beyond.push(value);
        }
    }
    let stats = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
        (mean, v.iter().copied().fold(f64::INFINITY, f64::min))
    };
    let ((mean, worst), (margin_mean, margin_worst)) = (stats(&region), stats(&margin));
    let (beyond_mean, beyond_worst) = stats(&beyond);
    let (clamped_mean, _) = stats(&clamped);
    eprintln!(
        "held-out inside regions: {} queries, PSNR mean {mean:.2} dB, worst {worst:.2} dB; \
         in margins: {} queries, mean {margin_mean:.2} dB, worst {margin_worst:.2} dB; \
         beyond: {} queries, mean {beyond_mean:.2} dB, worst {beyond_worst:.2} dB; \
         clamped: {} queries, mean {clamped_mean:.2} dB",
        region.len(),
        margin.len(),
        beyond.len(),
        clamped.len()
    );
    assert!(from_nearest > 0, "no answer from the nearest examples");
    assert!(
        region.len() >= 10,
        "{} held-out queries in regions",
        region.len()
    );
    assert!(mean > 26.0, "mean PSNR {mean:.2} dB");
    assert!(worst > 21.0, "worst PSNR {worst:.2} dB");
    assert!(!margin.is_empty(), "no held-out query in a margin");
    assert!(
        margin_mean > 26.0,
        "mean PSNR in margins {margin_mean:.2} dB"
    );
    // Beyond the regions, answered where asked, the figure is far nearer the truth there than
    // a clamped one.
    assert!(
        !beyond.is_empty(),
        "no held-out query answered beyond a region"
    );
    assert!(
        beyond_mean > 21.0 && beyond_mean > clamped_mean + 6.0,
        "mean PSNR beyond the regions {beyond_mean:.2} dB, clamped {clamped_mean:.2} dB"
    );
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
    assert!(mean > 30.0, "mean PSNR {mean:.2} dB");
    assert!(worst > 21.0, "worst PSNR {worst:.2} dB");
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

/// Every pose of a 64 × 64 grid over both joint angles, each part of the true contour warped
/// through its canonical mesh: no triangle folds, and no pixel of either link's body is left
/// open where the parts meet (the single outline's self-intersection at the inner elbow used
/// to open a sliver there).
#[test]
fn no_fold_or_sliver_at_any_pose() {
    let world = world();
    let scene = &world.scene;
    let arm = scene.arm();
    let parts = world.model.parts();
    let size = world.model.image_size();
    let mut warper = BlendWarper::new();
    let mut layers = [
        PremulImage::new(size.0, size.1).expect("size"),
        PremulImage::new(size.0, size.1).expect("size"),
    ];
    let mut vertices = Vec::new();
    let (mut folded, mut open, mut body) = (0, 0, 0);
    for i in 0..64 {
        for k in 0..64 {
            let pose = armsim::ArmPose::new(
                -PI + 2.0 * PI * f64::from(i) / 64.0,
                -PI + 2.0 * PI * f64::from(k) / 64.0,
            );
            let contour = scene.contour(&pose);
            for (part, layer) in parts.iter().zip(&mut layers) {
                part.mesh()
                    .vertices_for(&contour[part.points()], &mut vertices)
                    .expect("vertices");
                let stats = warper
                    .warp_into(
                        part.mesh(),
                        TextureBlend::chosen(part.textures(), &[0], &[1.0]),
                        &vertices,
                        layer,
                    )
                    .expect("warp");
                folded += stats.folded;
            }
            // Pixels a pixel or more inside either link's body must be covered.
            let j = arm.forward(&pose);
            let links = [
                (j.shoulder, j.elbow, arm.upper_width() / 2.0),
                (j.elbow, j.hand, arm.fore_width() / 2.0),
            ];
            let (lo, hi) = contour.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), p| (lo.min(*p), hi.max(*p)),
            );
            let (x0, y0) = (lo.x.max(0.0) as u32, lo.y.max(0.0) as u32);
            let (x1, y1) = (
                (hi.x.ceil() as u32).min(size.0),
                (hi.y.ceil() as u32).min(size.1),
            );
            for y in y0..y1 {
                for x in x0..x1 {
                    let c = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
                    let inside = links
                        .iter()
                        .any(|&(a, b, r)| segment_distance(c, a, b) <= r - 1.0);
                    if !inside {
                        continue;
                    }
                    body += 1;
                    let covered = layers
                        .iter()
                        .any(|l| l.get(x, y).is_some_and(|p| p[3] == 255));
                    open += usize::from(!covered);
                }
            }
        }
    }
    assert!(body > 4096 * 1000, "{body} body pixels");
    assert_eq!((folded, open), (0, 0), "folded triangles, open body pixels");
}

fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// The round trip of an example's image through its canonical textures (example → canonical
/// frame → synthesized at its own shape, weight 1): what texture resolution alone costs.
/// Measured: 26.6 dB mean at 1 texel per pixel, 31.0 at the default 2, 33.2 at 3, 34.4 at 4,
/// 36.1 at 8 (two bilinear resamplings; the rest is the silhouette's antialiasing).
#[test]
fn the_round_trip_keeps_an_examples_image() {
    let world = world();
    let learned = learn_trajectory(&world.examples, LearnParams::new(1.0)).expect("learn");
    let round_trip = |texels_per_px: u32| {
        let options = ImageOptions::new().with_texels_per_px(texels_per_px);
        let model = ImageModel::new(&world.examples, &learned, options).expect("image model");
        let size = model.image_size();
        let mut warper = BlendWarper::new();
        let mut layer = PremulImage::new(size.0, size.1).expect("size");
        let mut vertices = Vec::new();
        let mut values = Vec::new();
        for (t, &i) in model.textured_examples().iter().enumerate().step_by(5) {
            let ex = &world.examples.examples()[i];
            let mut image = world.background.clone();
            for part in model.parts() {
                part.mesh()
                    .vertices_for(&ex.shape[part.points()], &mut vertices)
                    .expect("vertices");
                warper
                    .warp_into(
                        part.mesh(),
                        TextureBlend::chosen(part.textures(), &[t], &[1.0]),
                        &vertices,
                        &mut layer,
                    )
                    .expect("warp");
                image = armsim::composite(&image, &layer).expect("size");
            }
            let window = armsim::Window::around(&[&ex.shape], size);
            values.push(
                armsim::psnr(ex.image.as_ref().expect("image"), &image, window).expect("window"),
            );
        }
        values.iter().sum::<f64>() / values.len() as f64
    };
    let (coarse, default) = (
        round_trip(1),
        round_trip(exsets_core::warp::DEFAULT_TEXELS_PER_PX),
    );
    eprintln!("round trip: {coarse:.2} dB at 1 texel per pixel, {default:.2} dB by default");
    assert!(default > 30.0, "{default:.2} dB");
    assert!(default > coarse + 3.0, "{default:.2} vs {coarse:.2} dB");
}
