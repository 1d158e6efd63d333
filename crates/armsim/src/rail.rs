//! A figure with a 3-D parameter: the paper's arm with its shoulder on a horizontal rail
//! ([`Rail`]).

use exsets_core::rng::SplitMix64;
use exsets_core::{Example, ExampleSeq};
use glam::DVec2;

use crate::error::{finite, positive};
use crate::trajectory::at_least_one;
use crate::{ArmError, Preset, Scene, SceneSpec};

/// The hand stays this far inside the canvas, pixels.
const MARGIN_PX: f64 = 8.0;

/// How far the shoulder moves along the rail each side of its place in the paper scene,
/// pixels.
const SHOULDER_TRAVEL_PX: f64 = 24.0;

/// A smooth random walk along the rail; see [`Rail::walk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailWalkSpec {
    /// Parameters to visit (≥ 1).
    pub samples: usize,
    /// RNG seed.
    pub seed: u64,
    /// Typical distance the hand moves between consecutive samples, pixels (> 0).
    pub step_px: f64,
}

impl Default for RailWalkSpec {
    /// 1,000 samples, seed 1, 3 px steps.
    fn default() -> Self {
        Self {
            samples: 1_000,
            seed: 1,
            step_px: 3.0,
        }
    }
}

/// The paper's arm with its shoulder free along a horizontal rail.
///
/// The parameter is `(hand x, hand y, shoulder x)` in pixels. At each parameter the arm is
/// the paper scene's with the shoulder moved there, configured by the scene's rule (elbow up
/// unless that hits the obstacle). Appearance varies with all three coordinates, and the
/// elbow switch is a surface in the 3-D parameter space.
///
/// ```
/// use armsim::{Rail, RailWalkSpec};
///
/// let rail = Rail::new();
/// let walk = rail.walk(&RailWalkSpec { samples: 50, seed: 1, ..RailWalkSpec::default() })?;
/// assert_eq!((walk.len(), walk.param_dim()), (50, 3));
/// let queries = rail.lattice(6, 2)?;
/// assert!(queries.iter().all(|q| rail.truth(*q).is_ok_and(|t| t.is_some())));
/// # Ok::<(), armsim::ArmError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Rail {
    spec: SceneSpec,
    shoulder: [f64; 2],
}

impl Default for Rail {
    fn default() -> Self {
        Self::new()
    }
}

/// A standard normal by Box–Muller from two of `rng`'s uniforms.
fn normal(rng: &mut SplitMix64) -> f64 {
    let u = rng.uniform().max(f64::MIN_POSITIVE);
    let v = rng.uniform();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

impl Rail {
    /// The paper scene with the shoulder free over ±24 px of its place.
    #[must_use]
    pub fn new() -> Self {
        let spec = Preset::Paper.spec();
        let x = spec.arm.base.x;
        Self {
            spec,
            shoulder: [x - SHOULDER_TRAVEL_PX, x + SHOULDER_TRAVEL_PX],
        }
    }

    /// The shoulder's range along x, `[lo, hi]`, pixels.
    #[must_use]
    pub fn shoulder_range(&self) -> [f64; 2] {
        self.shoulder
    }

    /// The scene with the shoulder at `x`.
    ///
    /// # Errors
    /// [`ArmError::NonFinite`] for a non-finite `x`.
    pub fn scene_at(&self, x: f64) -> Result<Scene, ArmError> {
        let mut spec = self.spec.clone();
        spec.arm.base.x = finite("shoulder_x", x)?;
        spec.check()
    }

    /// The true contour at parameter `p`; `None` where the shoulder is off the rail (or not
    /// finite) or the hand is off the canvas (by an 8 px margin), out of reach or blocked.
    ///
    /// # Errors
    /// Those of [`Rail::scene_at`], which a shoulder on the rail never gives.
    pub fn truth(&self, p: [f64; 3]) -> Result<Option<Vec<DVec2>>, ArmError> {
        if !(self.shoulder[0]..=self.shoulder[1]).contains(&p[2]) {
            return Ok(None);
        }
        let scene = self.scene_at(p[2])?;
        let (w, h) = scene.size();
        let hand = DVec2::new(p[0], p[1]);
        let on_canvas = hand.x >= MARGIN_PX
            && hand.y >= MARGIN_PX
            && hand.x <= f64::from(w) - MARGIN_PX
            && hand.y <= f64::from(h) - MARGIN_PX;
        if !on_canvas || !scene.arm().can_reach(hand) {
            return Ok(None);
        }
        Ok(scene.truth(hand).ok().map(|t| t.contour))
    }

    /// A smooth seeded random walk of `spec.samples` parameters with momentum (steps of about
    /// `spec.step_px`, the shoulder moving a quarter as fast as the hand), turning back where the
    /// next step would leave the rail, the canvas or the arm's reach, or be blocked; where the
    /// way back is closed too, the walk stays put for a step (a repeated example, as recorded
    /// motion pauses). Each example is the true contour at its parameter. A seed gives the same
    /// walk on every run; across platforms, to within their `ln` and `cos` rounding.
    ///
    /// # Errors
    /// [`ArmError::TooFew`] for no samples, [`ArmError::NonPositive`] or
    /// [`ArmError::NonFinite`] for `step_px`, [`ArmError::NoReachableSample`] when none of
    /// its random starts is reachable.
    pub fn walk(&self, spec: &RailWalkSpec) -> Result<ExampleSeq, ArmError> {
        let samples = spec.samples;
        at_least_one("samples", samples)?;
        let step_px = positive("step_px", spec.step_px)?;
        let mut rng = SplitMix64::new(spec.seed);
        let (w, h) = (f64::from(self.spec.width), f64::from(self.spec.height));
        const TRIES: usize = 10_000;
        let mut start = None;
        for _ in 0..TRIES {
            let p = [
                w * rng.uniform(),
                h * rng.uniform(),
                self.shoulder[0] + (self.shoulder[1] - self.shoulder[0]) * rng.uniform(),
            ];
            if let Some(c) = self.truth(p)? {
                start = Some((p, c));
                break;
            }
        }
        let (mut p, mut contour) = start.ok_or(ArmError::NoReachableSample { skipped: TRIES })?;
        let scale = [1.0, 1.0, 0.25];
        let momentum = 0.95_f64;
        let noise = (1.0 - momentum * momentum).sqrt();
        let mut v = [normal(&mut rng), normal(&mut rng), normal(&mut rng)];
        // The examples' memory grows with the walk; a huge `samples` is not reserved up front.
        let mut examples = Vec::with_capacity(samples.min(1 << 16));
        examples.push(Example::new(p.to_vec(), contour.clone()));
        while examples.len() < samples {
            for x in &mut v {
                *x = momentum * *x + noise * normal(&mut rng);
            }
            let speed = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
            let unit = v.map(|x| x / speed);
            let next =
                |sign: f64| std::array::from_fn(|k| p[k] + sign * step_px * scale[k] * unit[k]);
            if let Some(c) = self.truth(next(1.0))? {
                (p, contour) = (next(1.0), c);
            } else {
                // Turn back.
                v = v.map(|x| -x);
                if let Some(c) = self.truth(next(-1.0))? {
                    (p, contour) = (next(-1.0), c);
                }
            }
            examples.push(Example::new(p.to_vec(), contour.clone()));
        }
        let parts = self.scene_at(self.spec.arm.base.x)?.layout().parts();
        Ok(ExampleSeq::new(examples)?.with_parts(parts.to_vec())?)
    }

    /// The parameters of a `side × side` grid over the canvas (by the 8 px margin) at `layers`
    /// shoulder positions evenly across the rail, where the arm reaches unblocked; layer by
    /// layer, rows of x.
    ///
    /// # Errors
    /// [`ArmError::TooFew`] for a `side` or `layers` below 2.
    pub fn lattice(&self, side: usize, layers: usize) -> Result<Vec<[f64; 3]>, ArmError> {
        for (field, found) in [("side", side), ("layers", layers)] {
            if found < 2 {
                return Err(ArmError::TooFew {
                    field,
                    min: 2,
                    found,
                });
            }
        }
        let (w, h) = (f64::from(self.spec.width), f64::from(self.spec.height));
        let at = |i: usize, n: usize, lo: f64, hi: f64| lo + (hi - lo) * i as f64 / (n - 1) as f64;
        let mut params = Vec::new();
        for l in 0..layers {
            let s = at(l, layers, self.shoulder[0], self.shoulder[1]);
            for j in 0..side {
                for i in 0..side {
                    let q = [
                        at(i, side, MARGIN_PX, w - MARGIN_PX),
                        at(j, side, MARGIN_PX, h - MARGIN_PX),
                        s,
                    ];
                    if self.truth(q)?.is_some() {
                        params.push(q);
                    }
                }
            }
        }
        Ok(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_walk_moves_the_shoulder_and_each_example_is_the_truth() {
        let rail = Rail::new();
        let seq = rail
            .walk(&RailWalkSpec {
                samples: 300,
                seed: 2,
                ..RailWalkSpec::default()
            })
            .unwrap();
        assert_eq!(seq.len(), 300);
        let xs: Vec<f64> = seq.examples().iter().map(|e| e.param[2]).collect();
        let spread = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - xs.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread > 5.0, "{spread}");
        for e in seq.examples().iter().step_by(29) {
            let p = [e.param[0], e.param[1], e.param[2]];
            assert_eq!(rail.truth(p).unwrap().as_deref(), Some(e.shape.as_slice()));
        }
        // The same seed, the same walk.
        assert_eq!(
            rail.walk(&RailWalkSpec {
                samples: 300,
                seed: 2,
                ..RailWalkSpec::default()
            })
            .unwrap(),
            seq
        );
    }

    #[test]
    fn off_the_rail_or_canvas_there_is_no_truth() {
        let rail = Rail::new();
        let [lo, hi] = rail.shoulder_range();
        let base = Preset::Paper.spec().arm.base;
        let hand = [base.x + 40.0, base.y - 30.0];
        assert!(rail.truth([hand[0], hand[1], lo]).unwrap().is_some());
        assert!(rail.truth([hand[0], hand[1], hi + 0.5]).unwrap().is_none());
        assert!(rail.truth([2.0, hand[1], lo]).unwrap().is_none());
        // A NaN shoulder is no position on the rail.
        assert!(rail.truth([hand[0], hand[1], f64::NAN]).unwrap().is_none());
        assert!(matches!(
            rail.scene_at(f64::INFINITY),
            Err(ArmError::NonFinite { .. })
        ));
    }

    #[test]
    fn bad_walks_and_lattices_are_errors_naming_the_field() {
        let rail = Rail::new();
        assert!(matches!(
            rail.walk(&RailWalkSpec {
                samples: 0,
                seed: 1,
                ..RailWalkSpec::default()
            }),
            Err(ArmError::TooFew {
                field: "samples",
                min: 1,
                found: 0
            })
        ));
        for step in [0.0, -1.0] {
            assert!(matches!(
                rail.walk(&RailWalkSpec {
                    samples: 10,
                    seed: 1,
                    step_px: step
                }),
                Err(ArmError::NonPositive {
                    field: "step_px",
                    ..
                })
            ));
        }
        for step in [f64::NAN, f64::INFINITY] {
            assert!(matches!(
                rail.walk(&RailWalkSpec {
                    samples: 10,
                    seed: 1,
                    step_px: step
                }),
                Err(ArmError::NonFinite {
                    field: "step_px",
                    ..
                })
            ));
        }
        assert!(matches!(
            rail.lattice(1, 3),
            Err(ArmError::TooFew { field: "side", .. })
        ));
        assert!(matches!(
            rail.lattice(3, 1),
            Err(ArmError::TooFew {
                field: "layers",
                ..
            })
        ));
        let q = rail.lattice(8, 3).unwrap();
        assert!(!q.is_empty() && q.len() <= 8 * 8 * 3);
        assert!(q.iter().all(|p| rail.truth(*p).unwrap().is_some()));
    }

    #[test]
    fn the_walk_is_the_one_the_bench_has_always_scored() {
        // `rail_walk_3d`'s walk, as the bench drew it before the rail moved here: its
        // scores and figures depend on these examples.
        let seq = Rail::new()
            .walk(&RailWalkSpec {
                samples: 1000,
                seed: 11,
                ..RailWalkSpec::default()
            })
            .unwrap();
        let expected = [
            (
                0,
                [
                    80.958_564_587_752_5,
                    67.165_478_854_071_86,
                    70.626_032_416_880_73,
                ],
            ),
            (
                499,
                [
                    100.833_605_171_780_38,
                    63.021_529_373_864_76,
                    60.369_997_019_255_65,
                ],
            ),
            (
                999,
                [
                    185.141_142_270_707_2,
                    135.050_755_185_073_54,
                    83.200_389_534_482_64,
                ],
            ),
        ];
        for (i, p) in expected {
            let got = &seq.examples()[i].param;
            assert!(
                got.iter().zip(p).all(|(a, b)| (a - b).abs() < 1e-9),
                "example {i}: {got:?}"
            );
        }
    }
}
