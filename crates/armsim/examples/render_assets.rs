//! Writes the crate's figures into the workspace's `assets/` folder:
//!
//! * `assets/sleeve.png` — the sleeve texture ([`armsim::sleeve_texture`]);
//! * `assets/fig1-scene.png` — the paper preset: hand positions tinted by configuration (blue
//!   elbow-up, orange elbow-down), the obstacle, a hand path crossing the switch boundary and
//!   arms posed along it;
//! * `assets/cluttered-scene.png` — the same for the cluttered preset.
//!
//! Run with `cargo run -p armsim --example render_assets`. Output is deterministic.

use std::path::{Path, PathBuf};

use armsim::{Preset, Scene};
use glam::DVec2;

fn assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

/// Hands on an arc around the shoulder, from below-right to above-right.
fn arc(scene: &Scene, radius: f64, from_rad: f64, to_rad: f64, n: usize) -> Vec<DVec2> {
    let base = scene.arm().base();
    (0..n)
        .map(|i| {
            let a = from_rad + (to_rad - from_rad) * i as f64 / (n - 1) as f64;
            base + radius * DVec2::from_angle(a)
        })
        .collect()
}

/// Arms along `path`: its two ends, and the two neighbouring hand positions on either side of
/// each switch of configuration ("very close in parameter space, but far in appearance space").
fn figure(scene: &Scene, path: &[DVec2]) -> Result<image::RgbaImage, String> {
    let reachable: Vec<_> = path
        .iter()
        .filter_map(|h| scene.configure(*h).ok())
        .collect();
    let (Some(first), Some(last)) = (reachable.first(), reachable.last()) else {
        return Err("the figure's path has no reachable hand position".into());
    };
    let mut poses = vec![first.pose];
    for pair in reachable.windows(2) {
        if pair[0].elbow != pair[1].elbow {
            poses.extend([pair[0].pose, pair[1].pose]);
        }
    }
    if poses.len() == 1 {
        return Err("the figure's path crosses no switch boundary".into());
    }
    poses.push(last.pose);
    Ok(scene.render_figure(&poses, path))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = assets_dir();
    std::fs::create_dir_all(&dir)?;
    armsim::sleeve_texture().save(dir.join("sleeve.png"))?;

    let paper = Preset::Paper.scene();
    let path = arc(&paper, 100.0, 0.9, -1.3, 400);
    figure(&paper, &path)?.save(dir.join("fig1-scene.png"))?;

    let cluttered = Preset::Cluttered.scene();
    let path = arc(&cluttered, 95.0, 1.6, -1.4, 400);
    figure(&cluttered, &path)?.save(dir.join("cluttered-scene.png"))?;

    eprintln!(
        "wrote sleeve.png, fig1-scene.png, cluttered-scene.png to {}",
        dir.display()
    );
    Ok(())
}
