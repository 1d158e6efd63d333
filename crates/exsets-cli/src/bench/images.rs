//! Images: the example sets' and the global network's synthesized images against armsim's
//! true renders, at eight queries of an arm scene — at examples' own parameters, held out
//! between consecutive examples, and where the trajectory switches configuration — with
//! PSNR and SSIM, and the figure `images_<scene>.png`.

use anyhow::{Context, Result};
use armsim::{ArmPose, Elbow, Scene, Window};
use exsets_core::{
    ExampleSeq, ImageModel, ImageOptions, ImageSynthesis, LearnedSets, SetModel, SynthError,
    baseline::GlobalImageRbf, rbf::RbfParams,
};
use glam::DVec2;
use image::RgbaImage;
use serde::Serialize;

use crate::{draw, plot};

/// Queries per kind: at examples, held out, at switches (held out again where a trajectory
/// switches fewer times).
const PER_KIND: [usize; 3] = [3, 3, 2];

/// Side of each cell of the figure, pixels: a crop of the scene around the true arm (room for
/// an outstretched arm of the presets).
const CELL_PX: u32 = 160;

/// Where a query lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Kind {
    /// An example's own parameter (one some set interpolates from).
    AtExample,
    /// Halfway between two consecutive examples of one configuration.
    HeldOut,
    /// Halfway between consecutive examples of different configurations.
    Switch,
}

impl Kind {
    pub(crate) fn label(self) -> &'static str {
        match self {
            Self::AtExample => "at an example",
            Self::HeldOut => "held out",
            Self::Switch => "at a switch",
        }
    }
}

/// PSNR and SSIM of one synthesized image against the truth.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct Quality {
    pub(crate) psnr_db: f64,
    pub(crate) ssim: f64,
}

/// One query of the figure.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ImageRow {
    pub(crate) kind: Kind,
    pub(crate) query: [f64; 2],
    /// Example sets (validated regions, ε = 1 px), with their clamping.
    pub(crate) sets: Quality,
    pub(crate) sets_clamped: bool,
    /// The single global network.
    pub(crate) global: Quality,
}

/// The image figures of a scene.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ImageReport {
    pub(crate) rows: Vec<ImageRow>,
    /// Canonical texels per pixel.
    pub(crate) texels_per_px: u32,
}

/// Scores the image models built on `sets` (learned as `learned` on `seq`) and on one global
/// network against `scene`'s renders; returns the report and the figure (under a header
/// naming the columns, one row per query, titled by its kind and place: truth, sets, global).
pub(crate) fn images(
    scene: &Scene,
    seq: &ExampleSeq,
    sets: &SetModel,
    learned: &LearnedSets,
    rbf: &RbfParams,
) -> Result<(ImageReport, RgbaImage)> {
    let options = ImageOptions::new();
    // The examples' poses, fitted once for their images and their configurations.
    let poses = seq
        .examples()
        .iter()
        .map(|e| Ok(scene.fit_pose(&e.shape)?.0))
        .collect::<Result<Vec<ArmPose>, armsim::ArmError>>()?;
    let render = |i: usize| -> Result<RgbaImage, SynthError> { Ok(scene.render(&poses[i])) };
    let model = ImageModel::from_set_model_with_images(sets.clone(), seq, learned, options, render)
        .context("the sets' image model")?;
    let global = GlobalImageRbf::with_images(seq, rbf, options, render)
        .context("the global network's image model")?;
    let backdrop = scene.backdrop();
    let mut rows = Vec::new();
    let header = ["truth", "sets, validated", "global RBF"]
        .map(|title| plot::strip(CELL_PX, title))
        .into_iter()
        .collect::<Result<Vec<_>>>()?;
    let mut cells = vec![draw::side_by_side(&header, 4)];
    let mut out = ImageSynthesis::new();
    for (kind, q) in queries(scene, seq, &poses, &model) {
        let truth = scene.truth(q).context("a query's truth")?;
        let truth_image = scene.render(&truth.pose);
        let mut score = |synth: &dyn Fn(&mut ImageSynthesis) -> Result<(), SynthError>| {
            synth(&mut out)?;
            let Some(image) = out.image() else {
                anyhow::bail!("no image synthesized");
            };
            let composed = armsim::composite(&backdrop, image).context("image size")?;
            let window = Window::around(
                &[&truth.contour, &out.synthesis().shape],
                truth_image.dimensions(),
            );
            let quality = Quality {
                psnr_db: armsim::psnr(&truth_image, &composed, window).context("PSNR")?,
                ssim: armsim::ssim(&truth_image, &composed, window).context("SSIM")?,
            };
            Ok((quality, composed, out.synthesis().clamped))
        };
        let p = [q.x, q.y];
        let (by_sets, sets_image, sets_clamped) = score(&|o| model.synthesize_into(&p, o))?;
        let (by_global, global_image, _) = score(&|o| global.synthesize_into(&p, o))?;
        let (lo, hi) = truth.contour.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let centre = (lo + hi) / 2.0;
        let row = draw::side_by_side(
            &[
                crop(&truth_image, centre),
                crop(&sets_image, centre),
                crop(&global_image, centre),
            ],
            4,
        );
        let title = format!("{}: query ({:.0}, {:.0}) px", kind.label(), q.x, q.y);
        cells.push(plot::titled(&row, &title)?);
        rows.push(ImageRow {
            kind,
            query: p,
            sets: by_sets,
            sets_clamped,
            global: by_global,
        });
    }
    Ok((
        ImageReport {
            rows,
            texels_per_px: options.texels_per_px(),
        },
        draw::stacked(&cells, 4),
    ))
}

/// The figure's queries, in order of [`Kind`], spread along the trajectory (`poses`: the
/// examples' poses).
fn queries(
    scene: &Scene,
    seq: &ExampleSeq,
    poses: &[ArmPose],
    model: &ImageModel,
) -> Vec<(Kind, DVec2)> {
    let ex = seq.examples();
    let hand = |i: usize| DVec2::new(ex[i].param[0], ex[i].param[1]);
    let elbows: Vec<Elbow> = poses.iter().map(Elbow::of_pose).collect();
    let reachable = |q: DVec2| scene.truth(q).is_ok();
    let textured = model.textured_examples();
    let at: Vec<DVec2> = textured.iter().map(|&i| hand(i)).collect();
    let (mut held, mut switch) = (Vec::new(), Vec::new());
    for i in 1..ex.len() {
        let mid = (hand(i - 1) + hand(i)) / 2.0;
        if !reachable(mid) {
            continue;
        }
        if elbows[i] == elbows[i - 1] {
            held.push(mid);
        } else {
            switch.push(mid);
        }
    }
    let [n_at, n_held, n_switch] = PER_KIND;
    let n_switch = n_switch.min(switch.len());
    let n_held = n_held + (PER_KIND[2] - n_switch);
    let mut out: Vec<(Kind, DVec2)> = spread(&at, n_at)
        .into_iter()
        .map(|q| (Kind::AtExample, q))
        .collect();
    out.extend(
        spread(&held, n_held)
            .into_iter()
            .map(|q| (Kind::HeldOut, q)),
    );
    out.extend(
        spread(&switch, n_switch)
            .into_iter()
            .map(|q| (Kind::Switch, q)),
    );
    out
}

/// `n` of `items`, evenly spaced (all of them when there are at most `n`).
fn spread<T: Copy>(items: &[T], n: usize) -> Vec<T> {
    if items.len() <= n {
        return items.to_vec();
    }
    (0..n)
        .map(|k| items[(2 * k + 1) * items.len() / (2 * n)])
        .collect()
}

/// The [`CELL_PX`] square of `image` centred on `centre` (shifted to stay inside it).
fn crop(image: &RgbaImage, centre: DVec2) -> RgbaImage {
    let (w, h) = image.dimensions();
    let side = CELL_PX.min(w).min(h);
    let start = |c: f64, len: u32| {
        let max = f64::from(len - side);
        (c - f64::from(side) / 2.0).round().clamp(0.0, max) as u32
    };
    image::imageops::crop_imm(image, start(centre.x, w), start(centre.y, h), side, side).to_image()
}

#[cfg(test)]
mod tests {
    use super::*;
    use armsim::{Preset, WalkSpec};
    use exsets_core::{
        LearnParams, learn_trajectory,
        rbf::{Kernel, Tail},
    };

    #[test]
    fn a_scene_gets_eight_scored_queries_and_a_figure() {
        let scene = Preset::Paper.scene();
        let t = scene
            .random_walk(&WalkSpec {
                samples: 300,
                seed: 1,
                ..WalkSpec::default()
            })
            .unwrap();
        let learned = learn_trajectory(&t.seq, LearnParams::new(1.0)).unwrap();
        let sets = SetModel::new(&t.seq, &learned).unwrap();
        let rbf = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let (report, figure) = images(&scene, &t.seq, &sets, &learned, &rbf).unwrap();
        assert_eq!(report.rows.len(), 8);
        assert_eq!(report.rows[0].kind, Kind::AtExample);
        // A header naming the columns, then each query's row under its title.
        let strip = plot::STRIP_PX;
        assert_eq!(figure.height(), strip + 8 * (strip + CELL_PX) + 8 * 4);
        assert_eq!(figure.width(), 3 * CELL_PX + 2 * 4);
        for row in &report.rows {
            for q in [row.sets, row.global] {
                assert!(q.psnr_db.is_finite() && q.psnr_db > 5.0, "{row:?}");
                assert!(q.ssim > 0.0 && q.ssim <= 1.0, "{row:?}");
            }
        }
        // At an example's own parameter the sets give its image back closely.
        let at = &report.rows[0];
        assert!(at.sets.psnr_db > 22.0 && at.sets.ssim > 0.8, "{at:?}");
    }
}
