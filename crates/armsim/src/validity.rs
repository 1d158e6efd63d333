//! The validity metric: how far a contour is from any physically valid arm of the scene.

use glam::DVec2;

use crate::arm::{ArmPose, Elbow, wrap_angle};
use crate::contour::{CONTOUR_OUTSET_PX, Link};
use crate::error::ArmError;
use crate::scene::Scene;

/// A contour is invalid when its RMS distance to the nearest valid arm contour exceeds this
/// fraction of the upper-arm length (2 %: 1.4 px for the presets' 70 px upper arm).
pub const VALIDITY_THRESHOLD_UPPER_ARM: f64 = 0.02;

/// Depth, in pixels, by which the body behind a contour point or the fitted arm may enter an
/// obstacle before it counts as penetrating (half a pixel: invisible at the canvas
/// resolution). Contour points run [`CONTOUR_OUTSET_PX`] outside the body, so a point counts
/// as inside when it is deeper than the sum of the two.
pub const PENETRATION_TOLERANCE_PX: f64 = 0.5;

/// How physically valid a contour is; see [`Scene::validity`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Validity {
    /// RMS distance, pixels, from the contour to the contour of the fitted arm (point `k` to
    /// point `k`).
    pub rms_px: f64,
    /// `rms_px` in upper-arm lengths.
    pub rms_upper_arm: f64,
    /// The pose of the nearest arm (angles in `(-π, π]`).
    pub fitted: ArmPose,
    /// The configuration of the fitted pose.
    pub fitted_elbow: Elbow,
    /// Contour points deeper than [`PENETRATION_TOLERANCE_PX`] + [`CONTOUR_OUTSET_PX`] inside
    /// an obstacle.
    pub points_inside: usize,
    /// `points_inside` over the number of points.
    pub inside_fraction: f64,
    /// Deepest penetration of the body behind a contour point into an obstacle: the point's
    /// depth less [`CONTOUR_OUTSET_PX`], pixels (0 when none is inside).
    pub max_penetration_px: f64,
    /// Whether the fitted arm overlaps an obstacle by more than [`PENETRATION_TOLERANCE_PX`].
    pub fitted_collides: bool,
    /// `points_inside > 0 || fitted_collides`.
    pub penetrates: bool,
    /// `rms_upper_arm <= VALIDITY_THRESHOLD_UPPER_ARM && !penetrates`.
    pub is_valid: bool,
}

/// Levenberg–Marquardt iterations per start.
const MAX_ITERATIONS: usize = 40;

/// An RMS error below this (pixels) is an exact fit: no further start is tried.
const EXACT_FIT_PX: f64 = 1e-9;

/// Angle steps below this (radians) end a start's refinement.
const STEP_TOLERANCE_RAD: f64 = 1e-10;

impl Scene {
    /// The validity of `contour`: fits the two joint angles of the scene's arm (base and link
    /// sizes fixed) to the contour by Levenberg–Marquardt from several starts — the link
    /// directions read off the contour's side pairs, the elbow-up and elbow-down inverse
    /// kinematics at the hand the contour implies, and four fixed elbow angles — keeps the best
    /// fit, and checks the contour and the fitted arm against the obstacles.
    ///
    /// A contour is *valid* when the RMS error is at most [`VALIDITY_THRESHOLD_UPPER_ARM`]
    /// upper-arm lengths and it does not penetrate an obstacle.
    ///
    /// # Errors
    /// [`ArmError::ContourLength`] when `contour.len() != self.contour_points()`,
    /// [`ArmError::NonFinite`] (field `"contour"`) for a NaN/infinite coordinate.
    pub fn validity(&self, contour: &[DVec2]) -> Result<Validity, ArmError> {
        let (fitted, rms_px) = self.fit_pose(contour)?;
        let n = contour.len();
        let mut points_inside = 0;
        let mut max_penetration_px = 0.0_f64;
        for p in contour {
            let depth = self
                .obstacles()
                .iter()
                .map(|o| -o.signed_distance(*p) - CONTOUR_OUTSET_PX)
                .fold(0.0, f64::max);
            max_penetration_px = max_penetration_px.max(depth);
            if depth > PENETRATION_TOLERANCE_PX {
                points_inside += 1;
            }
        }
        let fitted_collides = self.collides(&fitted, PENETRATION_TOLERANCE_PX);
        let penetrates = points_inside > 0 || fitted_collides;
        let rms_upper_arm = rms_px / self.upper_len();
        Ok(Validity {
            rms_px,
            rms_upper_arm,
            fitted,
            fitted_elbow: Elbow::of_pose(&fitted),
            points_inside,
            inside_fraction: points_inside as f64 / n as f64,
            max_penetration_px,
            fitted_collides,
            penetrates,
            is_valid: rms_upper_arm <= VALIDITY_THRESHOLD_UPPER_ARM && !penetrates,
        })
    }

    /// The pose whose contour is nearest `contour` (least squares, point `k` to point `k`) and
    /// the RMS distance in pixels; the fit of [`Scene::validity`].
    ///
    /// # Errors
    /// As [`Scene::validity`].
    pub fn fit_pose(&self, contour: &[DVec2]) -> Result<(ArmPose, f64), ArmError> {
        let expected = self.contour_points();
        if contour.len() != expected {
            return Err(ArmError::ContourLength {
                expected,
                found: contour.len(),
            });
        }
        if let Some(&value) = contour
            .iter()
            .flat_map(|p| [p.x, p.y])
            .find(|v| !v.is_finite())
            .as_ref()
        {
            return Err(ArmError::NonFinite {
                field: "contour",
                value,
            });
        }
        let mut best = (ArmPose::default(), f64::INFINITY);
        let mut tried: Vec<ArmPose> = Vec::new();
        for start in self.starts(contour) {
            // Starts that coincide with one already refined would converge to the same fit.
            let seen = tried.iter().any(|t| {
                (wrap_angle(t.shoulder_rad - start.shoulder_rad)).abs() < 1e-3
                    && (wrap_angle(t.elbow_rad - start.elbow_rad)).abs() < 1e-3
            });
            if seen {
                continue;
            }
            tried.push(start);
            let (pose, cost) = self.refine(contour, start);
            if cost < best.1 {
                best = (pose, cost);
            }
            // An exact fit cannot be improved on.
            if best.1 <= EXACT_FIT_PX * EXACT_FIT_PX * expected as f64 {
                break;
            }
        }
        let (pose, cost) = best;
        Ok((pose.wrapped(), (cost / expected as f64).sqrt()))
    }

    /// Starting poses for the fit.
    fn starts(&self, contour: &[DVec2]) -> Vec<ArmPose> {
        let arm = self.arm();
        let base = arm.base();
        let layout = self.layout();
        let (upper_a, upper_b) = layout.sides(Link::Upper);
        let (fore_a, fore_b) = layout.sides(Link::Fore);
        let (nu, nf) = (upper_a.len(), fore_a.len());
        // Axis points: the mean of the two sides at the same fraction along a link.
        let upper_dir: DVec2 = (0..nu)
            .map(|i| (contour[upper_a.start + i] + contour[upper_b.end - 1 - i]) / 2.0 - base)
            .sum();
        let fore_axis = |i: usize| (contour[fore_a.start + i] + contour[fore_b.end - 1 - i]) / 2.0;
        let (first, last) = (fore_axis(0), fore_axis(nf - 1));
        let fore_dir = last - first;
        let shoulder = upper_dir.y.atan2(upper_dir.x);
        let forearm = fore_dir.y.atan2(fore_dir.x);
        let mut starts = vec![ArmPose::new(shoulder, wrap_angle(forearm - shoulder))];
        // The hand the contour implies: the forearm axis extended to the end of the link.
        let along = fore_dir.normalize_or_zero();
        let first_at = arm.fore_len() * 0.5 / nf as f64;
        let hand = first + (arm.fore_len() - first_at) * along;
        let (lo, hi) = arm.reach_px();
        let offset = hand - base;
        let r = offset.length();
        let hand = if r > 0.0 {
            base + offset * (r.clamp(lo, hi) / r)
        } else {
            hand
        };
        for elbow in [Elbow::Up, Elbow::Down] {
            if let Ok(pose) = arm.inverse(hand, elbow) {
                starts.push(pose);
            }
        }
        for elbow_rad in [-2.4, -1.0, 1.0, 2.4] {
            starts.push(ArmPose::new(shoulder, elbow_rad));
        }
        starts
    }

    /// Sum of squared point distances and, when asked, the gradient and Hessian of half of it:
    /// `[H11, H12, H22, g1, g2]`. The Hessian is the exact one (Gauss–Newton term plus the
    /// residual-weighted second derivatives, which for rotations are `-(p - pivot)`), so the
    /// refinement converges quadratically even where the residual is large.
    fn residuals(&self, contour: &[DVec2], pose: &ArmPose, derivatives: bool) -> (f64, [f64; 5]) {
        let arm = self.arm();
        let base = arm.base();
        let upper = DVec2::from_angle(pose.shoulder_rad);
        let fore = DVec2::from_angle(pose.forearm_rad());
        let elbow = base + arm.upper_len() * upper;
        let mut cost = 0.0;
        let mut sums = [0.0; 5];
        for (lp, target) in self.layout().link_points().iter().zip(contour) {
            let (p, from_elbow) = match lp.link {
                Link::Upper => (base + upper.rotate(lp.local), None),
                Link::Fore => {
                    let from_elbow = fore.rotate(lp.local);
                    (elbow + from_elbow, Some(from_elbow))
                }
            };
            let r = p - *target;
            cost += r.length_squared();
            if derivatives {
                // The whole chain turns about the shoulder with the shoulder angle.
                let from_base = p - base;
                let d1 = from_base.perp();
                sums[0] += d1.length_squared() - r.dot(from_base);
                sums[3] += d1.dot(r);
                if let Some(e) = from_elbow {
                    let d2 = e.perp();
                    let second = r.dot(e);
                    sums[1] += d1.dot(d2) - second;
                    sums[2] += d2.length_squared() - second;
                    sums[4] += d2.dot(r);
                }
            }
        }
        (cost, sums)
    }

    /// Damped Newton (Levenberg–Marquardt on the exact Hessian) from `start`.
    fn refine(&self, contour: &[DVec2], start: ArmPose) -> (ArmPose, f64) {
        let mut pose = start;
        let (mut cost, mut sums) = self.residuals(contour, &pose, true);
        let mut lambda = 1e-3;
        for _ in 0..MAX_ITERATIONS {
            let [h11, h12, h22, g1, g2] = sums;
            // Damping with the diagonal's magnitude keeps the step a descent direction; an
            // indefinite Hessian needs more of it.
            let scale = h11.abs().max(h22.abs()).max(1e-300);
            let (a, d) = (h11 + lambda * scale, h22 + lambda * scale);
            let det = a * d - h12 * h12;
            if !(det > 0.0 && a > 0.0 && det.is_finite()) {
                lambda *= 8.0;
                if lambda > 1e12 {
                    break;
                }
                continue;
            }
            let step1 = -(d * g1 - h12 * g2) / det;
            let step2 = -(a * g2 - h12 * g1) / det;
            if step1.abs().max(step2.abs()) < STEP_TOLERANCE_RAD {
                break;
            }
            let trial = ArmPose::new(pose.shoulder_rad + step1, pose.elbow_rad + step2);
            let (trial_cost, _) = self.residuals(contour, &trial, false);
            if trial_cost < cost {
                pose = trial;
                let converged = (cost - trial_cost) <= 1e-12 * cost;
                (cost, sums) = self.residuals(contour, &pose, true);
                lambda = (lambda / 8.0).max(1e-9);
                if converged {
                    break;
                }
            } else {
                // A rejected step this small is rounding noise at the minimum.
                if step1.abs().max(step2.abs()) < 1e-8 {
                    break;
                }
                lambda *= 8.0;
                if lambda > 1e12 {
                    break;
                }
            }
        }
        (pose, cost)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Preset;

    #[test]
    fn true_contours_are_valid_with_zero_error() {
        for preset in Preset::ALL {
            let scene = preset.scene();
            let mut checked = 0;
            for i in 0..24 {
                for j in 0..24 {
                    let hand = DVec2::new(10.0 + 10.0 * i as f64, 10.0 + 10.0 * j as f64);
                    let Ok(truth) = scene.truth(hand) else {
                        continue;
                    };
                    let v = scene.validity(&truth.contour).unwrap();
                    assert!(v.rms_upper_arm < 1e-6, "{preset} {hand}: {v:?}");
                    assert!(v.is_valid && !v.penetrates, "{preset} {hand}: {v:?}");
                    assert_eq!(v.fitted_elbow, truth.elbow, "{preset} {hand}");
                    checked += 1;
                }
            }
            assert!(checked > 200, "{checked}");
        }
    }

    #[test]
    fn averaging_elbow_up_and_down_is_invalid() {
        let scene = Preset::Free.scene();
        let arm = scene.arm();
        for hand in [
            DVec2::new(150.0, 150.0),
            DVec2::new(120.0, 100.0),
            DVec2::new(100.0, 190.0),
        ] {
            let up = scene.contour(&arm.inverse(hand, Elbow::Up).unwrap());
            let down = scene.contour(&arm.inverse(hand, Elbow::Down).unwrap());
            let mean: Vec<DVec2> = up.iter().zip(&down).map(|(a, b)| (*a + *b) / 2.0).collect();
            let v = scene.validity(&mean).unwrap();
            assert!(!v.is_valid, "{hand}: {v:?}");
            assert!(
                v.rms_upper_arm > 5.0 * VALIDITY_THRESHOLD_UPPER_ARM,
                "{hand}: {v:?}"
            );
        }
    }

    #[test]
    fn small_noise_stays_valid_and_large_noise_does_not() {
        let scene = Preset::Paper.scene();
        let truth = scene.truth(DVec2::new(150.0, 170.0)).unwrap();
        // A deterministic ±0.5 px zig-zag: RMS 0.5 px < 1.4 px.
        let wiggle = |amp: f64| -> Vec<DVec2> {
            truth
                .contour
                .iter()
                .enumerate()
                .map(|(k, p)| *p + DVec2::new(if k % 2 == 0 { amp } else { -amp }, 0.0))
                .collect()
        };
        let v = scene.validity(&wiggle(0.5)).unwrap();
        assert!(v.is_valid, "{v:?}");
        assert!((v.rms_px - 0.5).abs() < 0.05, "{v:?}");
        let v = scene.validity(&wiggle(3.0)).unwrap();
        assert!(!v.is_valid, "{v:?}");
    }

    #[test]
    fn penetrating_contours_are_invalid() {
        // Elbow-up at a hand where the paper scene forces elbow-down: a valid arm shape, but
        // it goes through the disc.
        let scene = Preset::Paper.scene();
        let hand = DVec2::new(170.0, 120.0);
        assert_eq!(scene.configure(hand).unwrap().elbow, Elbow::Down);
        let up = scene.contour(&scene.arm().inverse(hand, Elbow::Up).unwrap());
        let v = scene.validity(&up).unwrap();
        assert!(v.rms_upper_arm < 1e-6, "{v:?}");
        assert!(v.fitted_collides && v.penetrates && !v.is_valid, "{v:?}");
    }

    #[test]
    fn fit_finds_the_global_minimum_of_a_brute_force_search() {
        // On contours that are no arm (averages of up and down, and a scrambled blend), the
        // fit is at least as good as the best pose on a 2-degree grid.
        let scene = Preset::Paper.scene();
        let arm = scene.arm();
        let mut contours = Vec::new();
        for hand in [DVec2::new(150.0, 150.0), DVec2::new(100.0, 100.0)] {
            let up = scene.contour(&arm.inverse(hand, Elbow::Up).unwrap());
            let down = scene.contour(&arm.inverse(hand, Elbow::Down).unwrap());
            contours.push(
                up.iter()
                    .zip(&down)
                    .map(|(a, b)| (*a + *b) / 2.0)
                    .collect::<Vec<_>>(),
            );
            contours.push(
                up.iter()
                    .zip(down.iter().rev())
                    .map(|(a, b)| 0.7 * *a + 0.3 * *b)
                    .collect(),
            );
        }
        for (i, c) in contours.iter().enumerate() {
            let (_, rms) = scene.fit_pose(c).unwrap();
            let mut grid_best = f64::INFINITY;
            for s in 0..180 {
                for e in 0..180 {
                    let pose = ArmPose::new(
                        (f64::from(s) * 2.0 - 180.0).to_radians(),
                        (f64::from(e) * 2.0 - 180.0).to_radians(),
                    );
                    let (cost, _) = scene.residuals(c, &pose, false);
                    grid_best = grid_best.min(cost);
                }
            }
            let grid_rms = (grid_best / 64.0).sqrt();
            assert!(
                rms <= grid_rms + 1e-9,
                "contour {i}: fit {rms} > grid {grid_rms}"
            );
        }
    }

    #[test]
    fn bad_contours_are_rejected() {
        let scene = Preset::Paper.scene();
        assert_eq!(
            scene.validity(&[DVec2::ZERO; 10]),
            Err(ArmError::ContourLength {
                expected: 64,
                found: 10
            })
        );
        let mut c = vec![DVec2::ONE; 64];
        c[5].y = f64::NAN;
        assert!(matches!(
            scene.validity(&c),
            Err(ArmError::NonFinite {
                field: "contour",
                ..
            })
        ));
    }
}
