//! The arm's contour: a fixed number of points in a fixed order, each rigidly attached to a link,
//! so that point `k` of any two poses is the same physical point (dense correspondence).

use std::f64::consts::PI;

use glam::DVec2;

use crate::arm::{Arm, ArmPose};
use crate::error::ArmError;

/// The default number of contour points.
pub const DEFAULT_CONTOUR_POINTS: usize = 64;

/// The fewest contour points a layout accepts (two per link side, one per cap, and room).
pub const MIN_CONTOUR_POINTS: usize = 12;

/// The link a contour point is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Link {
    /// Shoulder to elbow.
    Upper,
    /// Elbow to hand.
    Fore,
}

/// One contour point: its link and its position in that link's frame (x along the link from
/// its proximal joint, y across it; +y is the screen-down side of a link pointing right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkPoint {
    pub(crate) link: Link,
    pub(crate) local: DVec2,
}

/// Point counts of the six segments of the outline walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ContourCounts {
    /// Points on each long side of the upper arm.
    pub upper_side: usize,
    /// Points on each long side of the forearm.
    pub fore_side: usize,
    /// Points on the half-circle cap around the hand.
    pub hand_cap: usize,
    /// Points on the half-circle cap around the shoulder.
    pub shoulder_cap: usize,
}

/// Where every contour point sits on the arm; built once per arm and point count.
///
/// The walk, clockwise on screen for an arm pointing right:
/// 1. upper arm side A (the `-y` side of the link, screen-up for a link pointing right),
///    shoulder → elbow;
/// 2. forearm side A, elbow → hand;
/// 3. the hand cap, a half circle of radius `fore_width / 2` around the hand;
/// 4. forearm side B, hand → elbow;
/// 5. upper arm side B, elbow → shoulder;
/// 6. the shoulder cap, a half circle of radius `upper_width / 2` around the shoulder.
///
/// On a side of `n` points, point `i` sits at fraction `(i + ½) / n` of the link's length; on a
/// cap of `n` points, at angle `π (i + ½) / n` from the side it leaves. Segment counts are
/// proportional to the segments' lengths (sides at least 2 points, caps at least 1).
#[derive(Debug, Clone, PartialEq)]
pub struct ContourLayout {
    points: Vec<LinkPoint>,
    counts: ContourCounts,
}

impl ContourLayout {
    /// The layout of `points` contour points on `arm`.
    ///
    /// # Errors
    /// [`ArmError::TooFew`] when `points < MIN_CONTOUR_POINTS`.
    pub fn new(arm: &Arm, points: usize) -> Result<Self, ArmError> {
        if points < MIN_CONTOUR_POINTS {
            return Err(ArmError::TooFew {
                field: "contour_points",
                min: MIN_CONTOUR_POINTS,
                found: points,
            });
        }
        let counts = allocate(arm, points);
        let (l1, l2) = (arm.upper_len(), arm.fore_len());
        let (r1, r2) = (arm.upper_width() / 2.0, arm.fore_width() / 2.0);
        let frac = |i: usize, n: usize| (i as f64 + 0.5) / n as f64;
        let mut out = Vec::with_capacity(points);
        let mut push = |link, local| out.push(LinkPoint { link, local });
        let ContourCounts {
            upper_side,
            fore_side,
            hand_cap,
            shoulder_cap,
        } = counts;
        for i in 0..upper_side {
            push(Link::Upper, DVec2::new(l1 * frac(i, upper_side), -r1));
        }
        for i in 0..fore_side {
            push(Link::Fore, DVec2::new(l2 * frac(i, fore_side), -r2));
        }
        for i in 0..hand_cap {
            let a = -PI / 2.0 + PI * frac(i, hand_cap);
            push(Link::Fore, DVec2::new(l2 + r2 * a.cos(), r2 * a.sin()));
        }
        for i in 0..fore_side {
            push(Link::Fore, DVec2::new(l2 * (1.0 - frac(i, fore_side)), r2));
        }
        for i in 0..upper_side {
            push(
                Link::Upper,
                DVec2::new(l1 * (1.0 - frac(i, upper_side)), r1),
            );
        }
        for i in 0..shoulder_cap {
            let a = PI / 2.0 + PI * frac(i, shoulder_cap);
            push(Link::Upper, DVec2::new(r1 * a.cos(), r1 * a.sin()));
        }
        debug_assert_eq!(out.len(), points);
        Ok(Self {
            points: out,
            counts,
        })
    }

    /// Number of contour points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always `false`: a layout has at least [`MIN_CONTOUR_POINTS`] points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Points per segment of the walk.
    #[must_use]
    pub fn counts(&self) -> ContourCounts {
        self.counts
    }

    pub(crate) fn link_points(&self) -> &[LinkPoint] {
        &self.points
    }

    /// The contour of `arm` in `pose`, in pixels.
    #[must_use]
    pub fn contour(&self, arm: &Arm, pose: &ArmPose) -> Vec<DVec2> {
        let base = arm.base();
        let upper = DVec2::from_angle(pose.shoulder_rad);
        let fore = DVec2::from_angle(pose.forearm_rad());
        let elbow = base + arm.upper_len() * upper;
        self.points
            .iter()
            .map(|p| match p.link {
                Link::Upper => base + upper.rotate(p.local),
                Link::Fore => elbow + fore.rotate(p.local),
            })
            .collect()
    }
}

/// Splits `n` points over the six segments in proportion to their lengths.
fn allocate(arm: &Arm, n: usize) -> ContourCounts {
    let (l1, l2) = (arm.upper_len(), arm.fore_len());
    let (r1, r2) = (arm.upper_width() / 2.0, arm.fore_width() / 2.0);
    let perimeter = 2.0 * l1 + 2.0 * l2 + PI * (r1 + r2);
    let share = |len: f64| (n as f64 * len / perimeter).round() as usize;
    let mut upper_side = share(l1).max(2);
    let mut fore_side = share(l2).max(2);
    // Leave at least one point for each cap.
    while n < 2 * (upper_side + fore_side) + 2 {
        if upper_side >= fore_side && upper_side > 2 {
            upper_side -= 1;
        } else if fore_side > 2 {
            fore_side -= 1;
        } else {
            upper_side -= 1;
        }
    }
    let caps = n - 2 * (upper_side + fore_side);
    let hand_cap = ((caps as f64 * r2 / (r1 + r2)).round() as usize).clamp(1, caps - 1);
    ContourCounts {
        upper_side,
        fore_side,
        hand_cap,
        shoulder_cap: caps - hand_cap,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm() -> Arm {
        Arm::new(DVec2::new(70.0, 160.0), 70.0, 58.0, 16.0, 12.0).unwrap()
    }

    #[test]
    fn counts_add_up_for_every_size() {
        let arm = arm();
        for n in MIN_CONTOUR_POINTS..300 {
            let layout = ContourLayout::new(&arm, n).unwrap();
            let c = layout.counts();
            assert_eq!(layout.len(), n);
            assert_eq!(
                2 * (c.upper_side + c.fore_side) + c.hand_cap + c.shoulder_cap,
                n
            );
            assert!(c.upper_side >= 2 && c.fore_side >= 2, "{n}: {c:?}");
            assert!(c.hand_cap >= 1 && c.shoulder_cap >= 1, "{n}: {c:?}");
        }
        let c = ContourLayout::new(&arm, 64).unwrap().counts();
        assert_eq!(
            c,
            ContourCounts {
                upper_side: 15,
                fore_side: 12,
                hand_cap: 4,
                shoulder_cap: 6,
            }
        );
        assert_eq!(
            ContourLayout::new(&arm, 11),
            Err(ArmError::TooFew {
                field: "contour_points",
                min: 12,
                found: 11
            })
        );
    }

    #[test]
    fn points_lie_on_the_outline() {
        let arm = arm();
        let layout = ContourLayout::new(&arm, 64).unwrap();
        let pose = ArmPose::new(-0.4, 1.1);
        let j = arm.forward(&pose);
        let contour = layout.contour(&arm, &pose);
        let (r1, r2) = (8.0, 6.0);
        for (k, p) in contour.iter().enumerate() {
            let du = crate::obstacle::point_segment_distance(*p, j.shoulder, j.elbow);
            let df = crate::obstacle::point_segment_distance(*p, j.elbow, j.hand);
            let on_upper = (du - r1).abs() < 1e-9;
            let on_fore = (df - r2).abs() < 1e-9;
            assert!(on_upper || on_fore, "point {k} at {p}: {du} {df}");
        }
        // The walk starts on side A of the upper arm, near the shoulder, and is ordered.
        let a_side = DVec2::from_angle(pose.shoulder_rad).perp() * -r1;
        assert!((contour[0] - (j.shoulder + a_side)).length() < 70.0 / 15.0);
    }

    #[test]
    fn point_k_moves_continuously_with_the_pose() {
        let arm = arm();
        let layout = ContourLayout::new(&arm, 64).unwrap();
        let mut prev = layout.contour(&arm, &ArmPose::new(0.0, 0.0));
        for step in 1..=200 {
            let t = step as f64 * 0.01;
            let next = layout.contour(&arm, &ArmPose::new(-t, 1.5 * t));
            // A 0.01 rad shoulder step and 0.015 rad elbow step move no point more than
            // (0.01 + 0.015) * (reach + width) px.
            let bound = 0.025 * (128.0 + 8.0);
            for (a, b) in prev.iter().zip(&next) {
                assert!((*a - *b).length() <= bound, "step {step}");
            }
            prev = next;
        }
    }
}
