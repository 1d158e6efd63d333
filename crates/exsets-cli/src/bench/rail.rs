//! The held-out figure with a 3-D parameter ([`armsim::Rail`]: the paper's arm with its
//! shoulder on a horizontal rail), scored: its queries, and a synthesized contour judged by
//! the arm that fits it best anywhere on the rail.

use anyhow::{Context, Result};
use armsim::Rail;
use exsets_core::{ExampleSeq, region::Hull};
use glam::DVec2;

use super::score::{Judge, Queries, Verdict};

/// The rail's query lattice ([`Rail::lattice`]: a `side × side` canvas grid at `layers`
/// shoulder positions), each marked by whether it lies inside the examples' hull.
pub(crate) fn queries(
    rail: &Rail,
    seq: &ExampleSeq,
    side: usize,
    layers: usize,
) -> Result<Queries> {
    let params: Vec<Vec<f64>> = rail
        .lattice(side, layers)
        .context("the rail's query lattice")?
        .into_iter()
        .map(|q| q.to_vec())
        .collect();
    let points: Vec<&[f64]> = seq.examples().iter().map(|e| e.param.as_slice()).collect();
    let hull = Hull::try_new(&points)?;
    let in_hull = params.iter().map(|q| hull.contains(q)).collect();
    Ok(Queries { params, in_hull })
}

/// The shoulder positions tried first when reading a contour's shoulder back, and the
/// golden-section steps that refine the best of them.
const COARSE_STEPS: usize = 13;
const GOLDEN_STEPS: usize = 24;

/// The shoulder position on the rail whose arm fits `shape` best, and that fit's verdict for
/// a query with the hand at `hand`: a coarse scan of the rail, then a golden-section search
/// around the best sample.
fn read_back(rail: &Rail, hand: DVec2, shape: &[DVec2]) -> Result<(f64, Verdict)> {
    let [lo, hi] = rail.shoulder_range();
    let rms = |x: f64| -> Result<f64> {
        Ok(rail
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
    let verdict = rail.scene_at(x)?.judge(&[hand.x, hand.y], shape)?;
    Ok((x, verdict))
}

impl Judge for Rail {
    /// Valid when the contour is a valid arm with its shoulder anywhere on the rail; the
    /// parameter read back is that arm's hand and shoulder, and the offset is its distance
    /// from `q` in the 3-D parameter (pixels).
    fn judge(&self, q: &[f64], shape: &[DVec2]) -> Result<Verdict> {
        let (x, v) = read_back(self, DVec2::new(q[0], q[1]), shape)?;
        Ok(Verdict {
            off_px: v.off_px.hypot(x - q[2]),
            ..v
        })
    }

    fn true_error_px(&self, p: &[f64], shape: &[DVec2]) -> Result<Option<f64>> {
        let [lo, hi] = self.shoulder_range();
        if !(lo..=hi).contains(&p[2]) {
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
    use armsim::RailWalkSpec;

    #[test]
    fn the_rail_walks_examples_are_answered_with_their_shoulder_read_back() {
        let rail = Rail::new();
        let seq = rail
            .walk(&RailWalkSpec {
                samples: 300,
                seed: 2,
                ..RailWalkSpec::default()
            })
            .unwrap();
        // (That the walk moves the shoulder is armsim's test.) Each example is the true arm at
        // its parameter: answered, its shoulder read back; asked with the shoulder 6 px away,
        // it is valid but off.
        for e in seq.examples().iter().step_by(37) {
            let v = rail.judge(&e.param, &e.shape).unwrap();
            assert!(v.valid && v.off_px < 0.05, "{v:?}");
            let moved = [e.param[0], e.param[1], e.param[2] + 6.0];
            let v = rail.judge(&moved, &e.shape).unwrap();
            assert!(v.valid && (v.off_px - 6.0).abs() < 0.05, "{v:?}");
        }
        let q = queries(&rail, &seq, 8, 3).unwrap();
        assert!(!q.params.is_empty() && q.params.iter().all(|p| p.len() == 3));
    }
}
