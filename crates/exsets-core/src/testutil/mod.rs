//! The unit tests' fixtures: synthetic worlds, a smooth one and one with an appearance
//! discontinuity, and (in [`image`]) a textured figure for the image model's tests.

use glam::DVec2;

use crate::example::{Example, ExampleSeq};

pub(crate) mod image;

/// A smooth random walk with momentum inside `[0, 10]²`, steps of about `step`.
pub(crate) fn walk(n: usize, step: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = crate::rng::SplitMix64::new(seed);
    let mut p = [5.0, 5.0];
    let mut heading = rng.uniform() * std::f64::consts::TAU;
    (0..n)
        .map(|_| {
            heading += (rng.uniform() - 0.5) * 0.8;
            let mut next = [p[0] + step * heading.cos(), p[1] + step * heading.sin()];
            if !(0.5..9.5).contains(&next[0]) || !(0.5..9.5).contains(&next[1]) {
                heading += std::f64::consts::PI * (0.5 + 0.5 * rng.uniform());
                next = [
                    (p[0] + step * heading.cos()).clamp(0.5, 9.5),
                    (p[1] + step * heading.sin()).clamp(0.5, 9.5),
                ];
            }
            p = next;
            p
        })
        .collect()
}

/// The toy figure: 8 points around `x`, mirrored when `x₀ ≥ split` (a jump of several units
/// across the line `x₀ = split`), with a gentle nonlinear bend.
pub(crate) fn toy_shape(x: [f64; 2], split: f64) -> Vec<DVec2> {
    let flip = if x[0] >= split { -1.0 } else { 1.0 };
    (0..8)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 8.0;
            let bend = 0.2 * (0.3 * x[1]).sin();
            DVec2::new(x[0] + flip * 3.0 * a.cos() + bend, x[1] + 3.0 * a.sin())
        })
        .collect()
}

/// The RMS distance between corresponding points of two contours (the unit of `ε`).
pub(crate) fn rms_distance(a: &[DVec2], b: &[DVec2]) -> f64 {
    let squares: f64 = a.iter().zip(b).map(|(p, q)| p.distance_squared(*q)).sum();
    (squares / a.len().max(1) as f64).sqrt()
}

/// Examples along `params` of the toy figure.
pub(crate) fn toy_examples(params: &[[f64; 2]], split: f64) -> ExampleSeq {
    let examples = params
        .iter()
        .map(|&x| Example::new(x.to_vec(), toy_shape(x, split)))
        .collect();
    ExampleSeq::new(examples).expect("toy examples are valid")
}

/// Two overlapping blocks of grid examples, visited one after the other: block A over
/// `x₀ ∈ [1, 6]` with the figure one way, block B over `x₀ ∈ [4.25, 9.25]` mirrored — the same
/// parameter, two appearances, as elbow up and elbow down.
pub(crate) fn two_blocks() -> ExampleSeq {
    let mut examples = Vec::new();
    for (offset, split) in [(0.0, 100.0), (3.25, -100.0)] {
        for i in 0..6 {
            for j in 0..9 {
                let j = if i % 2 == 0 { j } else { 8 - j };
                let x = [1.0 + offset + f64::from(i), 1.0 + f64::from(j)];
                examples.push(Example::new(x.to_vec(), toy_shape(x, split)));
            }
        }
    }
    ExampleSeq::new(examples).expect("valid")
}

/// A planar two-link arm (upper arm 3, forearm 2, shoulder at the origin) asked by its hand,
/// always elbow-up: each link is a part, the four corners of a bar 0.4 wide.
pub(crate) fn toy_arm(hand: [f64; 2]) -> Vec<DVec2> {
    let (l1, l2) = (3.0, 2.0);
    let h = DVec2::from(hand);
    let d = h.length().clamp(l1 - l2 + 1e-9, l1 + l2 - 1e-9);
    let cos_elbow = (d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    let elbow_angle = cos_elbow.clamp(-1.0, 1.0).acos();
    let shoulder_angle =
        h.y.atan2(h.x) - (l2 * elbow_angle.sin()).atan2(l1 + l2 * elbow_angle.cos());
    let elbow = DVec2::from_angle(shoulder_angle) * l1;
    let hand = elbow + DVec2::from_angle(shoulder_angle + elbow_angle) * l2;
    let bar = |a: DVec2, b: DVec2| {
        let n = (b - a).perp().normalize() * 0.2;
        [a + n, b + n, b - n, a - n]
    };
    let mut shape = bar(DVec2::ZERO, elbow).to_vec();
    shape.extend(bar(elbow, hand));
    shape
}

/// Examples of [`toy_arm`], a part per link, along a [`walk`] of `n` steps of about `step` (in
/// the walk's square) mapped over the arm's reach: hands 1.3 to 4.7 from the shoulder, at
/// angles 0 to 3.5 radians.
pub(crate) fn toy_arm_walk(n: usize, step: f64, seed: u64) -> ExampleSeq {
    let examples = walk(n, step, seed)
        .into_iter()
        .map(|[a, b]| {
            let (r, t) = (1.3 + 0.34 * a, 0.35 * b);
            let hand = [r * t.cos(), r * t.sin()];
            Example::new(hand.to_vec(), toy_arm(hand))
        })
        .collect();
    ExampleSeq::new(examples)
        .and_then(|seq| seq.with_parts(vec![4, 4]))
        .expect("toy arm examples are valid")
}

/// The distances between the corners of each link of a [`toy_arm`] contour, link by link:
/// the same for every arm.
pub(crate) fn toy_arm_sizes(shape: &[DVec2]) -> Vec<f64> {
    let mut out = Vec::new();
    for part in shape.chunks_exact(4) {
        for i in 0..4 {
            for j in i + 1..4 {
                out.push(part[i].distance(part[j]));
            }
        }
    }
    out
}
