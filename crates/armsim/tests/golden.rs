//! Rendering against committed golden images.
//!
//! Three poses of the paper preset at half scale (128 × 128), compared per channel with a small
//! tolerance (anti-aliasing and bilinear sampling may round differently on other CPUs).
//! Regenerate after an intended change with
//! `ARMSIM_BLESS=1 cargo test -p armsim --test golden`, then look at the images.

use std::path::{Path, PathBuf};

use armsim::{Elbow, Preset};
use glam::DVec2;
use image::RgbaImage;

/// Largest per-channel difference allowed for any pixel.
const MAX_CHANNEL_DIFF: u8 = 12;
/// Largest fraction of pixels allowed to differ at all.
const MAX_DIFFERING_FRACTION: f64 = 0.01;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Name, hand position in the full-size paper scene, configuration.
const CASES: [(&str, [f64; 2], Elbow); 3] = [
    ("paper-up", [150.0, 190.0], Elbow::Up),
    ("paper-down", [170.0, 120.0], Elbow::Down),
    ("paper-folded", [95.0, 110.0], Elbow::Up),
];

#[test]
fn renders_match_the_golden_images() {
    let full = Preset::Paper.scene();
    let half = full.scaled(0.5).unwrap();
    let bless = std::env::var_os("ARMSIM_BLESS").is_some();
    for (name, [x, y], elbow) in CASES {
        let c = full.configure(DVec2::new(x, y)).unwrap();
        assert_eq!(c.elbow, elbow, "{name}");
        let img = half.render(&c.pose);
        assert_eq!(img.dimensions(), (128, 128));
        let path = golden_dir().join(format!("{name}.png"));
        if bless {
            img.save(&path).unwrap();
            continue;
        }
        let golden: RgbaImage = image::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}; bless with ARMSIM_BLESS=1", path.display()))
            .to_rgba8();
        assert_eq!(golden.dimensions(), img.dimensions(), "{name}");
        let mut differing = 0;
        for (a, b) in img.pixels().zip(golden.pixels()) {
            let diff =
                a.0.iter()
                    .zip(b.0)
                    .map(|(p, q)| p.abs_diff(q))
                    .max()
                    .unwrap();
            assert!(
                diff <= MAX_CHANNEL_DIFF,
                "{name}: channel difference {diff}"
            );
            differing += usize::from(diff > 0);
        }
        let fraction = differing as f64 / f64::from(128 * 128);
        assert!(fraction <= MAX_DIFFERING_FRACTION, "{name}: {fraction}");
    }
}

#[test]
fn golden_images_differ_between_poses() {
    // Guards the comparison itself: the three goldens are far apart, so a renderer that drew
    // the wrong pose could not pass within the tolerance.
    let load = |name: &str| {
        image::open(golden_dir().join(format!("{name}.png")))
            .unwrap()
            .to_rgba8()
    };
    let (a, b) = (load("paper-up"), load("paper-down"));
    let big = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| {
            p.0.iter()
                .zip(q.0)
                .any(|(x, y)| x.abs_diff(y) > MAX_CHANNEL_DIFF)
        })
        .count();
    assert!(big > 500, "{big}");
}

#[test]
fn committed_sleeve_asset_is_the_texture() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/sleeve.png");
    let asset = image::open(&path).unwrap().to_rgba8();
    assert_eq!(
        asset,
        armsim::sleeve_texture(),
        "regenerate with `cargo run -p armsim --example render_assets`"
    );
}
