//! Example trajectories through the scene: ordered example sequences whose parameter is the
//! hand position.

use std::f64::consts::TAU;

use exsets_core::{Example, ExampleSeq};
use glam::DVec2;

use crate::arm::{ArmPose, Elbow};
use crate::error::{ArmError, finite, positive};
use crate::scene::Scene;
use exsets_core::rng::SplitMix64;

/// Whether trajectory examples carry rendered images (rendering thousands is slow).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImageMode {
    /// Shapes only.
    #[default]
    None,
    /// Each example also carries [`Scene::render`] of its pose.
    Render,
}

/// An ordered example sequence and what was left out of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The examples: parameter `[hand.x, hand.y]` (pixels), the contour, maybe the image.
    pub seq: ExampleSeq,
    /// Configuration of each example, in order (ground truth for evaluation).
    pub elbows: Vec<Elbow>,
    /// Pose of each example, in order.
    pub poses: Vec<ArmPose>,
    /// Hand positions visited, emitted or not.
    pub visited: usize,
    /// Visited positions outside the reachable annulus (skipped).
    pub out_of_reach: usize,
    /// Visited positions where both configurations collide (skipped).
    pub blocked: usize,
}

impl Trajectory {
    /// The examples' parameters (hand positions), in order.
    #[must_use]
    pub fn params(&self) -> Vec<Vec<f64>> {
        self.seq
            .examples()
            .iter()
            .map(|e| e.param.clone())
            .collect()
    }
}

/// A smooth random walk of the hand with momentum, like a filmed arm wandering over its
/// workspace; see [`Scene::random_walk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkSpec {
    /// Hand positions to visit (≥ 1).
    pub samples: usize,
    /// RNG seed.
    pub seed: u64,
    /// Typical distance between consecutive samples, pixels (> 0).
    pub step_px: f64,
    /// Velocity memory per step, in `[0, 1)`: 0 is a plain random walk, near 1 long straight
    /// runs.
    pub momentum: f64,
    /// The hand stays this far inside the canvas, pixels (≥ 0).
    pub margin_px: f64,
    /// Whether to render images.
    pub images: ImageMode,
}

impl Default for WalkSpec {
    /// 2,000 samples, seed 1, 3 px steps, momentum 0.95, 8 px margin, no images.
    fn default() -> Self {
        Self {
            samples: 2_000,
            seed: 1,
            step_px: 3.0,
            momentum: 0.95,
            margin_px: 8.0,
            images: ImageMode::None,
        }
    }
}

/// A Lissajous curve `center + (ax sin(fx t + phase), ay sin(fy t))`, `t` over one period,
/// sampled evenly; closed for integer frequencies. See [`Scene::lissajous`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LissajousSpec {
    /// Number of samples over the period (≥ 1).
    pub samples: usize,
    /// Centre, pixels.
    pub center: DVec2,
    /// Amplitudes along x and y, pixels (≥ 0).
    pub amplitude: DVec2,
    /// Angular frequencies along x and y (≥ 1).
    pub frequency: [u32; 2],
    /// Phase of the x component, radians.
    pub phase_rad: f64,
    /// Whether to render images.
    pub images: ImageMode,
}

impl Default for LissajousSpec {
    /// A 3:2 curve over the right half of the presets' workspace, crossing the paper preset's
    /// switch boundary; 1,000 samples.
    fn default() -> Self {
        Self {
            samples: 1_000,
            center: DVec2::new(130.0, 150.0),
            amplitude: DVec2::new(50.0, 60.0),
            frequency: [3, 2],
            phase_rad: 0.5,
            images: ImageMode::None,
        }
    }
}

/// A regular grid of hand positions, visited row by row in alternating directions (a
/// serpentine, so consecutive samples are neighbours). See [`Scene::grid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// Columns (≥ 1).
    pub columns: usize,
    /// Rows (≥ 1).
    pub rows: usize,
    /// Top-left grid point, pixels.
    pub min: DVec2,
    /// Bottom-right grid point, pixels.
    pub max: DVec2,
    /// Whether to render images.
    pub images: ImageMode,
}

impl Default for GridSpec {
    /// 32 × 32 points over the presets' 256 × 256 canvas, 8 px inside its edges.
    fn default() -> Self {
        Self {
            columns: 32,
            rows: 32,
            min: DVec2::splat(8.0),
            max: DVec2::splat(248.0),
            images: ImageMode::None,
        }
    }
}

pub(crate) fn at_least_one(field: &'static str, found: usize) -> Result<(), ArmError> {
    if found == 0 {
        Err(ArmError::TooFew {
            field,
            min: 1,
            found,
        })
    } else {
        Ok(())
    }
}

fn finite_point(field_x: &'static str, field_y: &'static str, p: DVec2) -> Result<(), ArmError> {
    finite(field_x, p.x)?;
    finite(field_y, p.y)?;
    Ok(())
}

/// Accumulates examples, skipping unreachable hands.
struct Builder<'a> {
    scene: &'a Scene,
    images: ImageMode,
    examples: Vec<Example>,
    elbows: Vec<Elbow>,
    poses: Vec<ArmPose>,
    visited: usize,
    out_of_reach: usize,
    blocked: usize,
}

impl<'a> Builder<'a> {
    fn new(scene: &'a Scene, images: ImageMode) -> Self {
        Self {
            scene,
            images,
            examples: Vec::new(),
            elbows: Vec::new(),
            poses: Vec::new(),
            visited: 0,
            out_of_reach: 0,
            blocked: 0,
        }
    }

    fn visit(&mut self, hand: DVec2) {
        self.visited += 1;
        match self.scene.configure(hand) {
            Ok(c) => {
                let mut ex = Example::new(vec![hand.x, hand.y], self.scene.contour(&c.pose));
                if self.images == ImageMode::Render {
                    ex = ex.with_image(self.scene.render(&c.pose));
                }
                self.examples.push(ex);
                self.elbows.push(c.elbow);
                self.poses.push(c.pose);
            }
            Err(ArmError::Blocked { .. }) => self.blocked += 1,
            // Hands are finite here, so the only other outcome is out of reach.
            Err(_) => self.out_of_reach += 1,
        }
    }

    fn finish(self) -> Result<Trajectory, ArmError> {
        if self.examples.is_empty() {
            return Err(ArmError::NoReachableSample {
                skipped: self.visited,
            });
        }
        Ok(Trajectory {
            seq: ExampleSeq::new(self.examples)?
                .with_parts(self.scene.layout().parts().to_vec())?,
            elbows: self.elbows,
            poses: self.poses,
            visited: self.visited,
            out_of_reach: self.out_of_reach,
            blocked: self.blocked,
        })
    }
}

impl Scene {
    /// A smooth random walk of the hand.
    ///
    /// The walk lives in the reachable annulus intersected with the canvas shrunk by
    /// `margin_px`; it starts at a random reachable point and moves with velocity
    /// `v ← m v + √(1 − m²) · step_px · ξ` (ξ standard normal, `m` the momentum), the speed
    /// kept within `[step_px / 4, 2 step_px]`, and it bounces off the domain's edges. Positions
    /// inside the domain where both configurations collide are visited but skipped (counted in
    /// [`Trajectory::blocked`]); the walk passes behind obstacles like a track through an
    /// occlusion.
    ///
    /// Hand positions use only IEEE-754 basic arithmetic and square roots on a [SplitMix64]
    /// stream, so a seed gives bit-identical hand positions on every platform (contours go
    /// through `sin`/`cos`, identical to within the platform's libm rounding).
    ///
    /// [SplitMix64]: https://prng.di.unimi.it/splitmix64.c
    ///
    /// # Errors
    /// [`ArmError::TooFew`] for no samples, [`ArmError::NonPositive`] / [`ArmError::NonFinite`]
    /// for `step_px`, [`ArmError::OutOfRange`] for `momentum` outside `[0, 1)` or a negative
    /// margin, [`ArmError::NoReachableSample`] when no reachable start is found.
    pub fn random_walk(&self, spec: &WalkSpec) -> Result<Trajectory, ArmError> {
        at_least_one("samples", spec.samples)?;
        let step = positive("step_px", spec.step_px)?;
        let m = finite("momentum", spec.momentum)?;
        if !(0.0..1.0).contains(&m) {
            return Err(ArmError::OutOfRange {
                field: "momentum",
                min: 0.0,
                max: 1.0,
                value: m,
            });
        }
        let margin = finite("margin_px", spec.margin_px)?;
        let (w, h) = self.size();
        let (w, h) = (f64::from(w), f64::from(h));
        if margin < 0.0 || 2.0 * margin >= w.min(h) {
            return Err(ArmError::OutOfRange {
                field: "margin_px",
                min: 0.0,
                max: w.min(h) / 2.0,
                value: margin,
            });
        }
        let (lo, hi) = self.arm().reach_px();
        let base = self.arm().base();
        let (min, max) = (DVec2::splat(margin), DVec2::new(w - margin, h - margin));
        let inside = |p: DVec2| {
            let r = (p - base).length();
            p.cmpge(min).all() && p.cmple(max).all() && r >= lo && r <= hi
        };
        let mut rng = SplitMix64::new(spec.seed);
        let uniform_point = |rng: &mut SplitMix64| {
            DVec2::new(
                min.x + (max.x - min.x) * rng.uniform(),
                min.y + (max.y - min.y) * rng.uniform(),
            )
        };
        let mut start = None;
        for _ in 0..10_000 {
            let p = uniform_point(&mut rng);
            if inside(p) && self.configure(p).is_ok() {
                start = Some(p);
                break;
            }
        }
        let Some(mut p) = start else {
            return Err(ArmError::NoReachableSample { skipped: 0 });
        };
        let noise = (1.0 - m * m).sqrt() * step;
        let mut v = DVec2::new(rng.normal(), rng.normal()) * step;
        let mut builder = Builder::new(self, spec.images);
        builder.visit(p);
        for _ in 1..spec.samples {
            v = m * v + noise * DVec2::new(rng.normal(), rng.normal());
            let speed = v.length();
            if speed > 0.0 {
                v *= speed.clamp(0.25 * step, 2.0 * step) / speed;
            } else {
                v = DVec2::new(0.25 * step, 0.0);
            }
            let mut next = p + v;
            if !inside(next) {
                // Bounce: mirror the velocity on the edge that was crossed.
                if next.x < min.x || next.x > max.x {
                    v.x = -v.x;
                }
                if next.y < min.y || next.y > max.y {
                    v.y = -v.y;
                }
                let r = next - base;
                let rl = r.length();
                if (rl < lo || rl > hi) && rl > 0.0 {
                    let n = r / rl;
                    v -= 2.0 * v.dot(n) * n;
                }
                next = p + v;
                if !inside(next) {
                    v = -v;
                    next = p + v;
                    if !inside(next) {
                        next = p;
                    }
                }
            }
            p = next;
            builder.visit(p);
        }
        builder.finish()
    }

    /// A Lissajous curve of hand positions (see [`LissajousSpec`]); out-of-reach and blocked
    /// samples are skipped and counted.
    ///
    /// # Errors
    /// [`ArmError::TooFew`] for no samples or a zero frequency, [`ArmError::NonFinite`] for a
    /// NaN/infinite centre, amplitude or phase, [`ArmError::OutOfRange`] for a negative
    /// amplitude, [`ArmError::NoReachableSample`] when every sample is skipped.
    pub fn lissajous(&self, spec: &LissajousSpec) -> Result<Trajectory, ArmError> {
        at_least_one("samples", spec.samples)?;
        at_least_one("frequency[0]", spec.frequency[0] as usize)?;
        at_least_one("frequency[1]", spec.frequency[1] as usize)?;
        finite_point("center.x", "center.y", spec.center)?;
        finite_point("amplitude.x", "amplitude.y", spec.amplitude)?;
        finite("phase_rad", spec.phase_rad)?;
        for (field, value) in [
            ("amplitude.x", spec.amplitude.x),
            ("amplitude.y", spec.amplitude.y),
        ] {
            if value < 0.0 {
                return Err(ArmError::OutOfRange {
                    field,
                    min: 0.0,
                    max: f64::INFINITY,
                    value,
                });
            }
        }
        let mut builder = Builder::new(self, spec.images);
        let [fx, fy] = spec.frequency.map(f64::from);
        for i in 0..spec.samples {
            let t = TAU * i as f64 / spec.samples as f64;
            let offset = DVec2::new(
                spec.amplitude.x * (fx * t + spec.phase_rad).sin(),
                spec.amplitude.y * (fy * t).sin(),
            );
            builder.visit(spec.center + offset);
        }
        builder.finish()
    }

    /// A serpentine grid of hand positions (see [`GridSpec`]); out-of-reach and blocked points
    /// are skipped and counted.
    ///
    /// # Errors
    /// [`ArmError::TooFew`] for zero rows or columns, [`ArmError::NonFinite`] for a NaN/infinite
    /// corner, [`ArmError::NoReachableSample`] when every point is skipped.
    pub fn grid(&self, spec: &GridSpec) -> Result<Trajectory, ArmError> {
        at_least_one("columns", spec.columns)?;
        at_least_one("rows", spec.rows)?;
        finite_point("min.x", "min.y", spec.min)?;
        finite_point("max.x", "max.y", spec.max)?;
        let coord = |lo: f64, hi: f64, i: usize, n: usize| {
            if n == 1 {
                (lo + hi) / 2.0
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        };
        let mut builder = Builder::new(self, spec.images);
        for row in 0..spec.rows {
            let y = coord(spec.min.y, spec.max.y, row, spec.rows);
            for k in 0..spec.columns {
                let col = if row % 2 == 0 {
                    k
                } else {
                    spec.columns - 1 - k
                };
                let x = coord(spec.min.x, spec.max.x, col, spec.columns);
                builder.visit(DVec2::new(x, y));
            }
        }
        builder.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Preset;

    fn params(t: &Trajectory) -> Vec<DVec2> {
        t.seq
            .examples()
            .iter()
            .map(|e| DVec2::new(e.param[0], e.param[1]))
            .collect()
    }

    #[test]
    fn walks_are_deterministic_per_seed() {
        let scene = Preset::Paper.scene();
        let spec = WalkSpec::default();
        let a = scene.random_walk(&spec).unwrap();
        let b = scene.random_walk(&spec).unwrap();
        assert_eq!(a, b);
        let c = scene.random_walk(&WalkSpec { seed: 2, ..spec }).unwrap();
        assert_ne!(params(&a), params(&c));
        let first = params(&a)[0];
        assert_eq!(a.visited, spec.samples);
        assert_eq!(a.seq.len() + a.blocked + a.out_of_reach, a.visited);
        // Hand positions use only basic arithmetic and square roots, so they are pinned exactly.
        assert_eq!(first, DVec2::new(143.9747780413474, 186.98762174304827));
        assert_eq!(
            params(&a)[1000],
            DVec2::new(84.0016587997256, 47.30868599157335)
        );
        assert_eq!(a.seq.len(), 1916);
    }

    #[test]
    fn walk_is_smooth_covers_the_workspace_and_crosses_the_boundary() {
        let scene = Preset::Paper.scene();
        let t = scene
            .random_walk(&WalkSpec {
                samples: 20_000,
                ..WalkSpec::default()
            })
            .unwrap();
        assert_eq!(t.out_of_reach, 0);
        let ps = params(&t);
        let mut switches = 0;
        let mut steps = Vec::new();
        for k in 1..ps.len() {
            let d = (ps[k] - ps[k - 1]).length();
            // Consecutive examples are a few px apart except across a skipped (blocked) gap.
            if t.elbows[k] != t.elbows[k - 1] && d < 10.0 {
                switches += 1;
            }
            steps.push(d);
        }
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        assert!((1.0..=6.0).contains(&median), "{median}");
        assert!(switches >= 20, "only {switches} elbow switches");
        // Coverage: the walk visits most 16 px cells of the reachable workspace.
        let map = scene.elbow_map();
        let mut reachable = std::collections::BTreeSet::new();
        for (i, e) in map.iter().enumerate() {
            let (x, y) = (i % 256, i / 256);
            if e.is_some() && (8..248).contains(&x) && (8..248).contains(&y) {
                reachable.insert((x / 16, y / 16));
            }
        }
        let visited: std::collections::BTreeSet<_> = ps
            .iter()
            .map(|p| (p.x as usize / 16, p.y as usize / 16))
            .collect();
        let covered = reachable.intersection(&visited).count();
        assert!(
            covered * 10 >= reachable.len() * 8,
            "{covered} of {}",
            reachable.len()
        );
    }

    #[test]
    fn every_trajectory_example_is_reachable_and_valid() {
        let scene = Preset::Cluttered.scene();
        let walk = scene.random_walk(&WalkSpec::default()).unwrap();
        let liss = scene.lissajous(&LissajousSpec::default()).unwrap();
        let grid = scene.grid(&GridSpec::default()).unwrap();
        assert!(
            grid.out_of_reach > 0 && grid.blocked > 0,
            "{} {}",
            grid.out_of_reach,
            grid.blocked
        );
        assert_eq!(grid.visited, 32 * 32);
        for t in [&walk, &liss, &grid] {
            assert_eq!(t.seq.param_dim(), 2);
            assert_eq!(t.seq.shape_len(), 64);
            assert_eq!(t.elbows.len(), t.seq.len());
            for (k, ex) in t.seq.examples().iter().enumerate() {
                let hand = DVec2::new(ex.param[0], ex.param[1]);
                let truth = scene.truth(hand).unwrap();
                assert_eq!(truth.elbow, t.elbows[k]);
                assert_eq!(truth.contour, ex.shape);
                let v = scene.validity(&ex.shape).unwrap();
                assert!(v.is_valid, "example {k} at {hand}: {v:?}");
            }
        }
    }

    #[test]
    fn lissajous_is_closed_and_grid_is_a_serpentine() {
        let scene = Preset::Free.scene();
        let l = scene.lissajous(&LissajousSpec::default()).unwrap();
        let ps = params(&l);
        assert_eq!(l.visited, 1000);
        let close = (ps[0] - ps[ps.len() - 1]).length();
        assert!(close < 3.0, "{close}");
        // The default curve crosses the paper preset's switch boundary.
        let paper = Preset::Paper
            .scene()
            .lissajous(&LissajousSpec::default())
            .unwrap();
        assert!(paper.elbows.contains(&Elbow::Up) && paper.elbows.contains(&Elbow::Down));
        let g = scene
            .grid(&GridSpec {
                columns: 3,
                rows: 2,
                min: DVec2::new(100.0, 120.0),
                max: DVec2::new(140.0, 160.0),
                images: ImageMode::Render,
            })
            .unwrap();
        let xs: Vec<f64> = params(&g).iter().map(|p| p.x).collect();
        assert_eq!(xs, vec![100.0, 120.0, 140.0, 140.0, 120.0, 100.0]);
        assert_eq!(g.seq.image_size(), Some((256, 256)));
    }

    #[test]
    fn bad_specs_are_named() {
        let scene = Preset::Paper.scene();
        let spec = WalkSpec::default();
        assert!(matches!(
            scene.random_walk(&WalkSpec { samples: 0, ..spec }),
            Err(ArmError::TooFew {
                field: "samples",
                ..
            })
        ));
        assert!(matches!(
            scene.random_walk(&WalkSpec {
                momentum: 1.0,
                ..spec
            }),
            Err(ArmError::OutOfRange {
                field: "momentum",
                ..
            })
        ));
        assert!(matches!(
            scene.random_walk(&WalkSpec {
                step_px: f64::NAN,
                ..spec
            }),
            Err(ArmError::NonFinite {
                field: "step_px",
                ..
            })
        ));
        assert!(matches!(
            scene.grid(&GridSpec {
                min: DVec2::splat(300.0),
                max: DVec2::splat(400.0),
                ..GridSpec::default()
            }),
            Err(ArmError::NoReachableSample { skipped: 1024 })
        ));
        assert!(matches!(
            scene.lissajous(&LissajousSpec {
                frequency: [0, 1],
                ..LissajousSpec::default()
            }),
            Err(ArmError::TooFew {
                field: "frequency[0]",
                ..
            })
        ));
    }
}
