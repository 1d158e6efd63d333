//! Rough timings of the costs the benchmark cares about (run in release):
//! `cargo run -p armsim --release --example timing`.

use std::time::Instant;

use armsim::{Elbow, Preset, WalkSpec};

#[expect(clippy::print_stdout, reason = "a command-line report")]
fn main() -> Result<(), armsim::ArmError> {
    let scene = Preset::Paper.scene();

    let t0 = Instant::now();
    let walk = scene.random_walk(&WalkSpec {
        samples: 20_000,
        ..WalkSpec::default()
    })?;
    let walk_s = t0.elapsed().as_secs_f64();
    println!(
        "random walk, 20000 samples, no images: {:.1} ms ({} emitted, {} blocked)",
        walk_s * 1e3,
        walk.seq.len(),
        walk.blocked
    );

    // Validity on true contours and on elbow-up/down averages (the hard case for the fit).
    let contours: Vec<_> = walk
        .seq
        .examples()
        .iter()
        .map(|e| e.shape.clone())
        .collect();
    let t0 = Instant::now();
    let mut valid = 0;
    for c in &contours {
        valid += usize::from(scene.validity(c)?.is_valid);
    }
    let per = t0.elapsed().as_secs_f64() / contours.len() as f64;
    println!(
        "validity, true contours: {:.1} us/contour ({valid}/{} valid)",
        per * 1e6,
        contours.len()
    );
    let mut mixed = Vec::new();
    for ex in walk.seq.examples().iter().step_by(4) {
        let hand = glam::DVec2::new(ex.param[0], ex.param[1]);
        let up = scene.contour(&scene.arm().inverse(hand, Elbow::Up)?);
        let down = scene.contour(&scene.arm().inverse(hand, Elbow::Down)?);
        mixed.push(
            up.iter()
                .zip(&down)
                .map(|(a, b)| (*a + *b) / 2.0)
                .collect::<Vec<_>>(),
        );
    }
    let t0 = Instant::now();
    let mut invalid = 0;
    for c in &mixed {
        invalid += usize::from(!scene.validity(c)?.is_valid);
    }
    let per = t0.elapsed().as_secs_f64() / mixed.len() as f64;
    println!(
        "validity, up/down averages: {:.1} us/contour ({invalid}/{} invalid)",
        per * 1e6,
        mixed.len()
    );

    let t0 = Instant::now();
    let pose = walk.poses[0];
    let n = 200;
    for _ in 0..n {
        std::hint::black_box(scene.render(&pose));
    }
    println!(
        "render 256x256: {:.2} ms/image",
        t0.elapsed().as_secs_f64() * 1e3 / f64::from(n)
    );
    Ok(())
}
