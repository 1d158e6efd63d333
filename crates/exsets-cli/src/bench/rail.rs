//! A held-out figure with a 3-D parameter: the paper's arm with its shoulder on a horizontal
//! rail. The parameter is `(hand x, hand y, shoulder x)` in pixels; at each parameter the arm
//! is the scene's with the shoulder moved there, configured by the scene's rule (elbow up
//! unless that hits the obstacle). Appearance varies with all three coordinates, and the
//! elbow switch is a surface in the 3-D parameter space.

use anyhow::{Context, Result};
use armsim::{Preset, Scene, SceneSpec};
use exsets_core::rng::SplitMix64;
use exsets_core::{Example, ExampleSeq, region::Hull};
use glam::DVec2;

use super::score::{Judge, Queries, Verdict};

/// The rail: the paper scene, and the shoulder's range along x.
#[derive(Debug, Clone)]
pub(crate) struct Rail {
    spec: SceneSpec,
    shoulder: [f64; 2],
}

/// A standard normal by Box–Muller from two of `rng`'s uniforms.
fn normal(rng: &mut SplitMix64) -> f64 {
    let u = rng.uniform().max(f64::MIN_POSITIVE);
    let v = rng.uniform();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// The hand stays this far inside the canvas, pixels.
const MARGIN_PX: f64 = 8.0;

impl Rail {
    /// The paper scene with the shoulder free over ±24 px of its place.
    pub(crate) fn new() -> Self {
        let spec = Preset::Paper.spec();
        let x = spec.arm.base.x;
        Self {
            spec,
            shoulder: [x - 24.0, x + 24.0],
        }
    }

    /// The scene with the shoulder at `x`.
    pub(crate) fn scene_at(&self, x: f64) -> Result<Scene> {
        let mut spec = self.spec.clone();
        spec.arm.base.x = x;
        Ok(spec.check()?)
    }

    /// The true contour at parameter `p`, when the hand is on the canvas, within reach and
    /// not blocked.
    fn truth(&self, p: [f64; 3]) -> Result<Option<Vec<DVec2>>> {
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

    /// A smooth seeded random walk of `samples` parameters with momentum (steps of about
    /// `step_px`, the shoulder moving a quarter as fast as the hand), turning back where the
    /// hand leaves the canvas or reach or the arm is blocked.
    pub(crate) fn walk(&self, samples: usize, seed: u64, step_px: f64) -> Result<ExampleSeq> {
        let mut rng = SplitMix64::new(seed);
        let (w, h) = (f64::from(self.spec.width), f64::from(self.spec.height));
        let mut start = None;
        for _ in 0..10_000 {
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
        let (mut p, mut contour) = start.context("no reachable start on the rail")?;
        let scale = [1.0, 1.0, 0.25];
        let momentum = 0.95_f64;
        let noise = (1.0 - momentum * momentum).sqrt();
        let mut v = [normal(&mut rng), normal(&mut rng), normal(&mut rng)];
        let mut examples = Vec::with_capacity(samples);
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

    /// The hands of a `side × side` canvas grid at `layers` shoulder positions across the
    /// rail, where the arm reaches unblocked, and which lie inside the examples' hull.
    pub(crate) fn queries(&self, seq: &ExampleSeq, side: usize, layers: usize) -> Result<Queries> {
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
                        params.push(q.to_vec());
                    }
                }
            }
        }
        let points: Vec<&[f64]> = seq.examples().iter().map(|e| e.param.as_slice()).collect();
        let hull = Hull::try_new(&points)?;
        let in_hull = params.iter().map(|q| hull.contains(q)).collect();
        Ok(Queries { params, in_hull })
    }
}

/// The shoulder positions tried first when reading a contour's shoulder back, and the
/// golden-section steps that refine the best of them.
const COARSE_STEPS: usize = 13;
const GOLDEN_STEPS: usize = 24;

impl Rail {
    /// The shoulder position on the rail whose arm fits `shape` best, and that fit's verdict
    /// for a query with the hand at `hand`: a coarse scan of the rail, then a golden-section
    /// search around the best sample.
    fn read_back(&self, hand: DVec2, shape: &[DVec2]) -> Result<(f64, Verdict)> {
        let [lo, hi] = self.shoulder;
        let rms = |x: f64| -> Result<f64> {
            Ok(self
                .scene_at(x)?
                .validity(shape)
                .context("validity of a synthesized contour")?
                .rms_px)
        };
        let step = (hi - lo) / (COARSE_STEPS - 1) as f64;
        let mut best = (lo, f64::INFINITY);
        for i in 0..COARSE_STEPS {
            let x = lo + step * i as f64;
            let e = rms(x)?;
            if e < best.1 {
                best = (x, e);
            }
        }
        let (mut a, mut b) = ((best.0 - step).max(lo), (best.0 + step).min(hi));
        let g = 0.5 * (5.0_f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (rms(c)?, rms(d)?);
        for _ in 0..GOLDEN_STEPS {
            if fc < fd {
                (b, d, fd) = (d, c, fc);
                c = b - g * (b - a);
                fc = rms(c)?;
            } else {
                (a, c, fc) = (c, d, fd);
                d = a + g * (b - a);
                fd = rms(d)?;
            }
        }
        let x = if fc < fd { c } else { d };
        let x = if best.1 < fc.min(fd) { best.0 } else { x };
        let verdict = self.scene_at(x)?.judge(&[hand.x, hand.y], shape)?;
        Ok((x, verdict))
    }
}

impl Judge for Rail {
    /// Valid when the contour is a valid arm with its shoulder anywhere on the rail; the
    /// parameter read back is that arm's hand and shoulder, and the offset is its distance
    /// from `q` in the 3-D parameter (pixels).
    fn judge(&self, q: &[f64], shape: &[DVec2]) -> Result<Verdict> {
        let (x, v) = self.read_back(DVec2::new(q[0], q[1]), shape)?;
        Ok(Verdict {
            off_px: v.off_px.hypot(x - q[2]),
            ..v
        })
    }

    fn true_error_px(&self, p: &[f64], shape: &[DVec2]) -> Result<Option<f64>> {
        if !(self.shoulder[0]..=self.shoulder[1]).contains(&p[2]) {
            return Ok(None);
        }
        let scene = self.scene_at(p[2])?;
        Ok(super::score::arm_true_error_px(
            &scene,
            DVec2::new(p[0], p[1]),
            shape,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rail_walk_moves_the_shoulder_and_its_truth_is_answered() {
        let rail = Rail::new();
        let seq = rail.walk(300, 2, 3.0).unwrap();
        assert_eq!(seq.len(), 300);
        let xs: Vec<f64> = seq.examples().iter().map(|e| e.param[2]).collect();
        let spread = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - xs.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread > 5.0, "{spread}");
        // Each example is the true arm at its parameter: answered, its shoulder read back;
        // asked with the shoulder 6 px away, it is valid but off.
        for e in seq.examples().iter().step_by(37) {
            let v = rail.judge(&e.param, &e.shape).unwrap();
            assert!(v.valid && v.off_px < 0.05, "{v:?}");
            let moved = [e.param[0], e.param[1], e.param[2] + 6.0];
            let v = rail.judge(&moved, &e.shape).unwrap();
            assert!(v.valid && (v.off_px - 6.0).abs() < 0.05, "{v:?}");
        }
        let q = rail.queries(&seq, 8, 3).unwrap();
        assert!(!q.params.is_empty() && q.params.iter().all(|p| p.len() == 3));
    }
}
