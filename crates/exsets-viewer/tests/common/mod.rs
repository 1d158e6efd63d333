//! Figures of their own for the viewer's tests: armsim's arm as `exsets import` would bring
//! it in (one silhouette traced from each cut-out render, its parameter the hand position in
//! centimetres, y up), so the viewer cannot take it for armsim's arm; and a family of ellipses
//! with a 2-D or 3-D parameter. Each test binary uses some of them.

#![allow(dead_code, reason = "each test binary uses some of the fixtures")]

use std::path::{Path, PathBuf};

use armsim::{Preset, WalkSpec};
use exsets_core::outline::{Mask, TraceOptions, correspond, trace};
use exsets_core::{Example, ExampleSeq};
use exsets_format::ExampleRecord;
use glam::DVec2;

/// Contour points of the imported silhouette.
const POINTS: usize = 64;
/// Centimetres per pixel.
const CM: f64 = 0.5;

/// Writes `samples` examples of a walk (seed 5) to `dir/figure.json`, with the cut-out frames
/// as the examples' images when `images`. Frames whose silhouette is not one region are
/// skipped, as `exsets import --skip-bad` does.
pub(crate) fn imported_figure(dir: &Path, samples: usize, images: bool) -> PathBuf {
    let scene = Preset::Paper.scene();
    let walk = scene
        .random_walk(&WalkSpec {
            samples,
            seed: 5,
            ..WalkSpec::default()
        })
        .expect("walk");
    // Where the forearm folds back over the upper arm it may enclose the background.
    let options = TraceOptions {
        fill_holes: true,
        ..TraceOptions::default()
    };
    let (mut params, mut outlines, mut cut_outs) = (Vec::new(), Vec::new(), Vec::new());
    for (e, pose) in walk.seq.examples().iter().zip(&walk.poses) {
        let cut_out = scene.render_cut_out(pose);
        let mask =
            Mask::from_image(&image::DynamicImage::ImageRgba8(cut_out.clone())).expect("mask");
        // A frame whose silhouette the canvas' edge splits is skipped (`--skip-bad`).
        let Ok(outline) = trace(&mask, options) else {
            continue;
        };
        outlines.push(outline);
        params.push(vec![e.param[0] * CM, (256.0 - e.param[1]) * CM]);
        cut_outs.push(cut_out);
    }
    // Every frame starts at the shoulder, which stays put.
    let anchors = vec![vec![scene.arm().base()]; outlines.len()];
    let shapes = correspond(&outlines, &anchors, POINTS).expect("correspond");
    if images {
        std::fs::create_dir_all(dir.join("frames")).expect("frames folder");
    }
    let records: Vec<ExampleRecord> = params
        .into_iter()
        .zip(&shapes)
        .zip(&cut_outs)
        .enumerate()
        .map(|(i, ((param, shape), img))| {
            let image = images.then(|| {
                let name = format!("frames/{i:04}.png");
                img.save(dir.join(&name)).expect("frame");
                name
            });
            ExampleRecord {
                param,
                shape: shape.iter().map(|p| [p.x, p.y]).collect(),
                image,
            }
        })
        .collect();
    let path = dir.join("figure.json");
    exsets_format::save_examples(&path, &records, &[POINTS]).expect("save");
    path
}

/// An ellipse of 24 points whose semi-axes are the first two parameters (centimetres, 4 px
/// each) and, for `dim` 3, turned by the third (radians, four turns), on a serpentine walk
/// over a grid of 8 × 8 semi-axes per turn.
pub(crate) fn ellipses(dim: usize) -> ExampleSeq {
    let turns: &[f64] = if dim == 3 {
        &[0.0, 0.2, 0.4, 0.6]
    } else {
        &[0.0]
    };
    let mut examples = Vec::new();
    for (k, &turn) in turns.iter().enumerate() {
        for j in 0..8_u8 {
            for i in 0..8_u8 {
                let i = if (usize::from(j) + k) % 2 == 0 {
                    i
                } else {
                    7 - i
                };
                let (a, b) = (5.0 + f64::from(i), 3.0 + f64::from(j) * 0.5);
                let shape = (0..24)
                    .map(|n| {
                        let t = std::f64::consts::TAU * f64::from(n) / 24.0;
                        let p = DVec2::new(a * t.cos(), b * t.sin()) * 4.0;
                        DVec2::new(100.0, 80.0) + DVec2::from_angle(turn).rotate(p)
                    })
                    .collect();
                examples.push(Example::new([a, b, turn][..dim].to_vec(), shape));
            }
        }
    }
    ExampleSeq::new(examples).expect("ellipses")
}

/// [`ellipses`] saved as `dir/ellipses.json`.
pub(crate) fn ellipses_file(dir: &Path, dim: usize) -> PathBuf {
    let path = dir.join("ellipses.json");
    let seq = ellipses(dim);
    let records = exsets_format::records_of(&seq, None);
    exsets_format::save_examples(&path, &records, seq.parts()).expect("save");
    path
}
