//! Scoring synthesized contours with armsim's validity metric: invalid, valid but off, and
//! answered.

use std::time::Instant;

use anyhow::{Context, Result};
use armsim::Scene;
use exsets_core::{Synthesis, Synthesizer};
use glam::DVec2;
use serde::Serialize;

/// A query is *answered* when the synthesized figure is valid and the hand of the nearest
/// valid arm lies within this distance of the query, in pixels.
pub(crate) const ANSWERED_HAND_PX: f64 = 1.5;

/// What one query got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// A valid figure with its hand where it was asked.
    Answered,
    /// A valid figure whose hand is more than [`ANSWERED_HAND_PX`] away (clamped, or
    /// interpolated off).
    ValidOff,
    /// An impossible figure.
    Invalid,
    /// No figure: the method refused the query.
    Refused,
}

/// What a figure's judge says of one synthesized contour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Verdict {
    /// Whether the contour is a physically valid figure.
    pub(crate) valid: bool,
    /// RMS distance to the nearest valid figure, in upper-arm lengths.
    pub(crate) rms_upper_arm: f64,
    /// Distance from the query to the parameter read back from that nearest figure (for the
    /// arm, its hand), pixels.
    pub(crate) off_px: f64,
}

/// Scores contours synthesized for a figure's parameters (armsim's validity metric, for the
/// arm of the parameter).
pub(crate) trait Judge {
    /// The verdict on `shape` synthesized for parameter `q`.
    ///
    /// # Errors
    /// A contour that cannot be scored (wrong length, non-finite).
    fn judge(&self, q: &[f64], shape: &[DVec2]) -> Result<Verdict>;

    /// A valid figure is answered when its parameter read back lies within this distance of
    /// the query ([`Verdict::off_px`]'s units).
    fn answered_within(&self) -> f64 {
        ANSWERED_HAND_PX
    }

    /// The true error of `shape` as the figure at parameter `p`: the RMS distance, over
    /// corresponding points, to the nearest of the true figures at `p` (for the arm, either
    /// elbow where it does not hit an obstacle), in pixels. `None` where no figure has that
    /// parameter (out of reach, blocked).
    ///
    /// # Errors
    /// A figure the world cannot build.
    fn true_error_px(&self, p: &[f64], shape: &[DVec2]) -> Result<Option<f64>>;
}

/// [`Judge::true_error_px`] of `scene`'s arm with its hand at `hand`.
pub(crate) fn arm_true_error_px(scene: &Scene, hand: DVec2, shape: &[DVec2]) -> Option<f64> {
    [armsim::Elbow::Up, armsim::Elbow::Down]
        .into_iter()
        .filter_map(|elbow| scene.arm().inverse(hand, elbow).ok())
        .filter(|pose| !scene.collides(pose, armsim::PENETRATION_TOLERANCE_PX))
        .map(|pose| {
            let truth = scene.contour(&pose);
            let squares: f64 = truth
                .iter()
                .zip(shape)
                .map(|(a, b)| a.distance_squared(*b))
                .sum();
            (squares / truth.len().max(1) as f64).sqrt()
        })
        .reduce(f64::min)
}

impl Judge for Scene {
    /// `q` is the hand position.
    fn judge(&self, q: &[f64], shape: &[DVec2]) -> Result<Verdict> {
        let v = self
            .validity(shape)
            .context("validity of a synthesized contour")?;
        let hand = self.arm().forward(&v.fitted).hand;
        Ok(Verdict {
            valid: v.is_valid,
            rms_upper_arm: v.rms_upper_arm,
            off_px: hand.distance(DVec2::new(q[0], q[1])),
        })
    }

    fn true_error_px(&self, p: &[f64], shape: &[DVec2]) -> Result<Option<f64>> {
        Ok(arm_true_error_px(self, DVec2::new(p[0], p[1]), shape))
    }
}

/// The queries of a scene, and which of them lie inside the examples' convex hull.
pub(crate) struct Queries {
    pub(crate) params: Vec<Vec<f64>>,
    pub(crate) in_hull: Vec<bool>,
}

impl Queries {
    pub(crate) fn in_hull_count(&self) -> usize {
        self.in_hull.iter().filter(|&&h| h).count()
    }
}

/// Scores of one method on one scene.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct MethodScore {
    pub(crate) method: String,
    /// ε of the sets (`None` for the RBF baselines).
    pub(crate) epsilon: Option<f64>,
    pub(crate) queries: usize,
    /// Answered queries over all queries.
    pub(crate) answered_fraction: f64,
    /// Answered queries over the queries inside the examples' convex hull.
    pub(crate) answered_in_hull_fraction: f64,
    /// Valid but off over all queries.
    pub(crate) valid_off_fraction: f64,
    pub(crate) invalid_fraction: f64,
    /// Invalid over the queries inside the examples' convex hull.
    pub(crate) invalid_in_hull_fraction: f64,
    /// Refused (no figure) over all queries: 0 but for a method that refuses.
    pub(crate) refused_fraction: f64,
    pub(crate) validity_error_mean: f64,
    pub(crate) validity_error_p95: f64,
    pub(crate) validity_error_max: f64,
    pub(crate) endpoint_error_mean_px: f64,
    pub(crate) endpoint_error_p95_px: f64,
    /// Queries answered without clamping (the RBF baselines never clamp).
    pub(crate) coverage: f64,
    pub(crate) fit_time_s: Option<f64>,
    pub(crate) median_query_us: Option<f64>,
    pub(crate) sets: Option<usize>,
    /// Of the answers that carry an error bound, the fraction whose true error (the RMS
    /// distance to the true figure at the parameter used, [`Judge::true_error_px`]) exceeds
    /// it; `None` for the methods that give no bound.
    pub(crate) bound_exceeded_fraction: Option<f64>,
    /// The median and the 95th percentile of the answers' bounds, pixels.
    pub(crate) bound_median_px: Option<f64>,
    pub(crate) bound_p95_px: Option<f64>,
    /// Per query, for the maps.
    #[serde(skip)]
    pub(crate) outcomes: Vec<Outcome>,
    /// Per answer with a bound and a true figure: (bound, true error), pixels, for the
    /// calibration figure.
    #[serde(skip)]
    pub(crate) calibration: Vec<(f64, f64)>,
}

pub(crate) fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// `part / whole`, 0 for an empty whole.
fn fraction(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        part as f64 / whole as f64
    }
}

/// Scores synthesized contours: validity error, endpoint error (hand of the fitted pose to the
/// query), and each query's outcome. An empty contour is a refused query: no figure, neither
/// answered nor invalid, and left out of the error statistics.
///
/// # Errors
/// A contour armsim cannot score (wrong length, non-finite).
pub(crate) fn score_shapes(
    judge: &dyn Judge,
    method: String,
    queries: &Queries,
    shapes: &[Vec<DVec2>],
    clamped: &[bool],
) -> Result<MethodScore> {
    let n = queries.params.len();
    let mut errors = Vec::with_capacity(n);
    let mut endpoint = Vec::with_capacity(n);
    let mut outcomes = Vec::with_capacity(n);
    let within = judge.answered_within();
    for (q, shape) in queries.params.iter().zip(shapes) {
        if shape.is_empty() {
            outcomes.push(Outcome::Refused);
            continue;
        }
        let v = judge.judge(q, shape)?;
        let off = v.off_px;
        endpoint.push(off);
        errors.push(v.rms_upper_arm);
        outcomes.push(if !v.valid {
            Outcome::Invalid
        } else if off <= within {
            Outcome::Answered
        } else {
            Outcome::ValidOff
        });
    }
    let count = |o: Outcome, hull_only: bool| {
        outcomes
            .iter()
            .zip(&queries.in_hull)
            .filter(|(x, h)| **x == o && (**h || !hull_only))
            .count()
    };
    let in_hull = queries.in_hull_count();
    let mut sorted = errors.clone();
    sorted.sort_by(f64::total_cmp);
    let mut ep_sorted = endpoint.clone();
    ep_sorted.sort_by(f64::total_cmp);
    Ok(MethodScore {
        method,
        epsilon: None,
        queries: n,
        answered_fraction: fraction(count(Outcome::Answered, false), n),
        answered_in_hull_fraction: fraction(count(Outcome::Answered, true), in_hull),
        valid_off_fraction: fraction(count(Outcome::ValidOff, false), n),
        invalid_fraction: fraction(count(Outcome::Invalid, false), n),
        invalid_in_hull_fraction: fraction(count(Outcome::Invalid, true), in_hull),
        refused_fraction: fraction(count(Outcome::Refused, false), n),
        validity_error_mean: mean(&errors),
        validity_error_p95: percentile(&sorted, 0.95),
        validity_error_max: sorted.last().copied().unwrap_or(0.0),
        endpoint_error_mean_px: mean(&endpoint),
        endpoint_error_p95_px: percentile(&ep_sorted, 0.95),
        coverage: fraction(clamped.iter().filter(|c| !**c).count(), n),
        fit_time_s: None,
        median_query_us: None,
        sets: None,
        bound_exceeded_fraction: None,
        bound_median_px: None,
        bound_p95_px: None,
        outcomes,
        calibration: Vec::new(),
    })
}

/// Fills `score`'s bound fields from each answer's bound and the true error at the
/// parameter it used.
fn score_bounds(
    judge: &dyn Judge,
    score: &mut MethodScore,
    answers: &[(Vec<f64>, Option<f64>)],
    shapes: &[Vec<DVec2>],
) -> Result<()> {
    let mut bounds = Vec::new();
    for ((param, bound), shape) in answers.iter().zip(shapes) {
        // Refused queries carry no bound.
        let Some(bound) = *bound else { continue };
        bounds.push(bound);
        if let Some(error) = judge.true_error_px(param, shape)? {
            score.calibration.push((bound, error));
        }
    }
    if bounds.is_empty() {
        return Ok(());
    }
    bounds.sort_by(f64::total_cmp);
    let exceeded = score.calibration.iter().filter(|(b, e)| e > b).count();
    // Where no true figure is known (a recording), nothing is calibrated.
    score.bound_exceeded_fraction =
        (!score.calibration.is_empty()).then(|| fraction(exceeded, score.calibration.len()));
    score.bound_median_px = Some(percentile(&bounds, 0.5));
    score.bound_p95_px = Some(percentile(&bounds, 0.95));
    Ok(())
}

/// Synthesizes every query (timing each, after a warm-up pass) and scores the results. The
/// queries `refuses` says the method refuses get no figure ([`Outcome::Refused`]).
///
/// # Errors
/// A failed synthesis or an unscorable contour.
pub(crate) fn evaluate(
    judge: &dyn Judge,
    s: &dyn Synthesizer,
    name: &str,
    queries: &Queries,
    fit_time_s: f64,
    sets: Option<usize>,
    refuses: &dyn Fn(&[f64]) -> bool,
) -> Result<MethodScore> {
    let mut out = Synthesis::with_sizes(s.shape_len(), s.param_dim());
    for q in queries.params.iter().take(64) {
        s.synthesize_into(q, &mut out)?;
    }
    let n = queries.params.len();
    let mut times = Vec::with_capacity(n);
    let mut shapes = Vec::with_capacity(n);
    let mut clamped = Vec::with_capacity(n);
    let mut answers = Vec::with_capacity(n);
    for q in &queries.params {
        if refuses(q) {
            shapes.push(Vec::new());
            // Not answered unclamped: refused queries count against the coverage.
            clamped.push(true);
            answers.push((q.clone(), None));
            continue;
        }
        let t = Instant::now();
        s.synthesize_into(q, &mut out)?;
        times.push(t.elapsed().as_secs_f64() * 1e6);
        shapes.push(out.shape.clone());
        clamped.push(out.clamped);
        answers.push((out.param_used.clone(), out.bound));
    }
    times.sort_by(f64::total_cmp);
    let mut score = score_shapes(judge, name.to_owned(), queries, &shapes, &clamped)?;
    score_bounds(judge, &mut score, &answers, &shapes)?;
    score.fit_time_s = Some(fit_time_s);
    score.median_query_us = Some(percentile(&times, 0.5));
    score.sets = sets;
    Ok(score)
}

#[cfg(test)]
mod tests {
    use super::*;
    use armsim::Preset;

    #[test]
    fn percentiles_pick_sorted_elements() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!((percentile(&v, 0.5) - 3.0).abs() < 1e-12);
        assert!((percentile(&v, 1.0) - 5.0).abs() < 1e-12);
        assert!((percentile(&[], 0.5)).abs() < 1e-12);
    }

    /// The reach metric where the answer is known: the true arm at the query is answered, the
    /// true arm of a hand 4 px away is valid but off, and the other elbow's arm, which
    /// penetrates the obstacle, is invalid.
    #[test]
    fn the_reach_metric_tells_answered_from_off_and_invalid() {
        let scene = Preset::Paper.scene();
        // A hand whose other elbow configuration hits the obstacle, with a reachable hand
        // 4 px to its right.
        let flipped = |q: DVec2| {
            let truth = scene.truth(q).ok()?;
            let other = scene.arm().inverse(q, truth.elbow.flipped()).ok()?;
            let collides = scene.collides(&other, 2.0 * armsim::PENETRATION_TOLERANCE_PX);
            let off = scene.truth(q + DVec2::new(4.0, 0.0)).ok()?;
            collides.then_some((q, truth, off, other))
        };
        let (q, truth, off, other) = (0..256 * 256)
            .find_map(|i| flipped(DVec2::new(f64::from(i % 256), f64::from(i / 256))))
            .unwrap();
        let queries = Queries {
            params: vec![vec![q.x, q.y]; 3],
            in_hull: vec![true, true, false],
        };
        let shapes = vec![truth.contour, off.contour, scene.contour(&other)];
        let score =
            score_shapes(&scene, "known".to_owned(), &queries, &shapes, &[false; 3]).unwrap();
        assert_eq!(
            score.outcomes,
            [Outcome::Answered, Outcome::ValidOff, Outcome::Invalid]
        );
        assert!((score.answered_fraction - 1.0 / 3.0).abs() < 1e-12);
        assert!((score.answered_in_hull_fraction - 0.5).abs() < 1e-12);
        assert!((score.invalid_in_hull_fraction).abs() < 1e-12);
        assert!((score.valid_off_fraction - 1.0 / 3.0).abs() < 1e-12);
    }
}
