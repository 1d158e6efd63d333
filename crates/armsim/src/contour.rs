//! The arm's contour: a fixed number of points in a fixed order, each rigidly attached to a link,
//! so that point `k` of any two poses is the same physical point (dense correspondence).

use std::f64::consts::PI;

use glam::DVec2;

use crate::arm::{Arm, ArmPose};
use crate::error::ArmError;

/// The default number of contour points.
pub const DEFAULT_CONTOUR_POINTS: usize = 64;

/// The fewest contour points a layout accepts (two per link side, one per cap).
pub const MIN_CONTOUR_POINTS: usize = 12;

/// How far outside a link's body (its capsule of half-width `width / 2`) the contour runs,
/// pixels: the renderer's 1-px outline stroke is centred on the body's edge, so half of it,
/// and the antialiased fringe beyond, lie outside the body. The contour encloses them, so the
/// silhouette image synthesis draws holds every pixel the link was drawn on.
pub const CONTOUR_OUTSET_PX: f64 = 1.0;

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

/// Point counts of the segments of the two link outlines.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ContourCounts {
    /// Points on each long side of the upper arm.
    pub upper_side: usize,
    /// Points on each long side of the forearm.
    pub fore_side: usize,
    /// Points on the upper arm's half-circle cap around the shoulder.
    pub shoulder_cap: usize,
    /// Points on the upper arm's half-circle cap around the elbow.
    pub upper_elbow_cap: usize,
    /// Points on the forearm's half-circle cap around the elbow.
    pub fore_elbow_cap: usize,
    /// Points on the forearm's half-circle cap around the hand.
    pub hand_cap: usize,
}

impl ContourCounts {
    /// Points of the upper arm's outline, the first part.
    #[must_use]
    pub fn upper_part(&self) -> usize {
        2 * self.upper_side + self.upper_elbow_cap + self.shoulder_cap
    }

    /// Points of the forearm's outline, the second part.
    #[must_use]
    pub fn fore_part(&self) -> usize {
        2 * self.fore_side + self.hand_cap + self.fore_elbow_cap
    }
}

/// Where every contour point sits on the arm; built once per arm and point count.
///
/// The contour is two parts, in draw order: the outline of the upper arm, then the outline of
/// the forearm (drawn over it). Each is the closed outline of the link's capsule — its rounded
/// caps at both joints included, so neither part ever crosses itself, whatever the pose — at
/// [`CONTOUR_OUTSET_PX`] outside the link's body, clockwise on screen for a link pointing
/// right:
/// 1. side A (the `-y` side, screen-up for a link pointing right), proximal → distal joint;
/// 2. the distal cap, a half circle around the distal joint (elbow, hand);
/// 3. side B, distal → proximal;
/// 4. the proximal cap, a half circle around the proximal joint (shoulder, elbow).
///
/// On a side of `n` points, point `i` sits at fraction `(i + ½) / n` of the link's length; on a
/// cap of `n` points, at angle `π (i + ½) / n` from the side it leaves. Sides get points in
/// proportion to their lengths (at least 2), caps to their radii (at least 1).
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
        let mut out = Vec::with_capacity(points);
        for (link, len, width, side, caps) in [
            (
                Link::Upper,
                arm.upper_len(),
                arm.upper_width(),
                counts.upper_side,
                [counts.upper_elbow_cap, counts.shoulder_cap],
            ),
            (
                Link::Fore,
                arm.fore_len(),
                arm.fore_width(),
                counts.fore_side,
                [counts.hand_cap, counts.fore_elbow_cap],
            ),
        ] {
            capsule_walk(len, width / 2.0 + CONTOUR_OUTSET_PX, side, caps, |local| {
                out.push(LinkPoint { link, local });
            });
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

    /// Points per part in draw order: the upper arm's outline, then the forearm's (for
    /// [`exsets_core::ExampleSeq::with_parts`]).
    #[must_use]
    pub fn parts(&self) -> [usize; 2] {
        [self.counts.upper_part(), self.counts.fore_part()]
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

    /// For each link, the index ranges of its side A (proximal → distal) and side B (distal
    /// → proximal) in the contour: point `start_a + i` and point `end_b - 1 - i` sit at the
    /// same fraction along the link, on either side of its axis.
    pub(crate) fn sides(&self, link: Link) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let c = self.counts;
        let (start, side, cap) = match link {
            Link::Upper => (0, c.upper_side, c.upper_elbow_cap),
            Link::Fore => (c.upper_part(), c.fore_side, c.hand_cap),
        };
        let b = start + side + cap;
        (start..start + side, b..b + side)
    }
}

/// The closed outline of a capsule of length `len` and radius `r` in its link's frame: side
/// A, the distal cap (`distal` points), side B, the proximal cap (`proximal` points).
fn capsule_walk(
    len: f64,
    r: f64,
    side: usize,
    [distal, proximal]: [usize; 2],
    mut push: impl FnMut(DVec2),
) {
    let frac = |i: usize, n: usize| (i as f64 + 0.5) / n as f64;
    for i in 0..side {
        push(DVec2::new(len * frac(i, side), -r));
    }
    for i in 0..distal {
        let a = -PI / 2.0 + PI * frac(i, distal);
        push(DVec2::new(len + r * a.cos(), r * a.sin()));
    }
    for i in 0..side {
        push(DVec2::new(len * (1.0 - frac(i, side)), r));
    }
    for i in 0..proximal {
        let a = PI / 2.0 + PI * frac(i, proximal);
        push(DVec2::new(r * a.cos(), r * a.sin()));
    }
}

/// Splits `n` points over the eight segments: sides in proportion to their lengths, caps to
/// their radii (the body's, so that a scaled arm keeps its counts).
fn allocate(arm: &Arm, n: usize) -> ContourCounts {
    let (l1, l2) = (arm.upper_len(), arm.fore_len());
    let (r1, r2) = (arm.upper_width() / 2.0, arm.fore_width() / 2.0);
    let perimeter = 2.0 * (l1 + l2) + 2.0 * PI * (r1 + r2);
    let share = |len: f64| (n as f64 * len / perimeter).round() as usize;
    let mut upper_side = share(l1).max(2);
    let mut fore_side = share(l2).max(2);
    // Leave at least one point for each of the four caps.
    while n < 2 * (upper_side + fore_side) + 4 {
        if upper_side >= fore_side && upper_side > 2 {
            upper_side -= 1;
        } else if fore_side > 2 {
            fore_side -= 1;
        } else {
            upper_side -= 1;
        }
    }
    // The four caps share what is left in proportion to their radii (largest remainders
    // first, the shoulder's on a tie), at least one point each.
    let caps = n - 2 * (upper_side + fore_side);
    let radii = [r1, r1, r2, r2];
    let quota = |k: usize| (caps - 4) as f64 * radii[k] / (2.0 * (r1 + r2));
    let mut cap = [1usize; 4];
    for (k, c) in cap.iter_mut().enumerate() {
        *c += quota(k).floor() as usize;
    }
    let mut order = [0, 1, 2, 3];
    order.sort_by(|&a, &b| {
        (quota(b).fract())
            .total_cmp(&quota(a).fract())
            .then(a.cmp(&b))
    });
    let mut left = caps - cap.iter().sum::<usize>();
    for &k in order.iter().cycle() {
        if left == 0 {
            break;
        }
        cap[k] += 1;
        left -= 1;
    }
    let [shoulder_cap, upper_elbow_cap, fore_elbow_cap, hand_cap] = cap;
    ContourCounts {
        upper_side,
        fore_side,
        shoulder_cap,
        upper_elbow_cap,
        fore_elbow_cap,
        hand_cap,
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
            assert_eq!(c.upper_part() + c.fore_part(), n);
            assert_eq!(layout.parts(), [c.upper_part(), c.fore_part()]);
            assert!(c.upper_side >= 2 && c.fore_side >= 2, "{n}: {c:?}");
            let caps = [
                c.shoulder_cap,
                c.upper_elbow_cap,
                c.fore_elbow_cap,
                c.hand_cap,
            ];
            assert!(caps.iter().all(|&k| k >= 1), "{n}: {c:?}");
            // Caps of one link differ by at most one point.
            assert!(
                c.shoulder_cap.abs_diff(c.upper_elbow_cap) <= 1,
                "{n}: {c:?}"
            );
            assert!(c.hand_cap.abs_diff(c.fore_elbow_cap) <= 1, "{n}: {c:?}");
        }
        let c = ContourLayout::new(&arm, 64).unwrap().counts();
        assert_eq!(
            c,
            ContourCounts {
                upper_side: 13,
                fore_side: 11,
                shoulder_cap: 4,
                upper_elbow_cap: 4,
                fore_elbow_cap: 4,
                hand_cap: 4,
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
        let (r1, r2) = (8.0 + CONTOUR_OUTSET_PX, 6.0 + CONTOUR_OUTSET_PX);
        let [upper, _] = layout.parts();
        for (k, p) in contour.iter().enumerate() {
            let (d, r) = if k < upper {
                let d = crate::obstacle::point_segment_distance(*p, j.shoulder, j.elbow);
                (d, r1)
            } else {
                let d = crate::obstacle::point_segment_distance(*p, j.elbow, j.hand);
                (d, r2)
            };
            assert!((d - r).abs() < 1e-9, "point {k} at {p}: {d} vs {r}");
        }
        // The walk starts on side A of the upper arm, near the shoulder, and is ordered.
        let a_side = DVec2::from_angle(pose.shoulder_rad).perp() * -r1;
        assert!((contour[0] - (j.shoulder + a_side)).length() < 70.0 / 15.0);
    }

    #[test]
    fn no_part_crosses_itself_at_any_pose() {
        // Each part is a capsule's outline: convex, one turn, at every pose of a dense grid.
        for arm in [
            arm(),
            Arm::new(DVec2::new(70.0, 160.0), 40.0, 90.0, 24.0, 6.0).unwrap(),
        ] {
            for n in [MIN_CONTOUR_POINTS, 31, 64, 200] {
                let layout = ContourLayout::new(&arm, n).unwrap();
                let [upper, _] = layout.parts();
                for i in 0..64 {
                    for k in 0..64 {
                        let pose = ArmPose::new(
                            -PI + 2.0 * PI * i as f64 / 64.0,
                            -PI + 2.0 * PI * k as f64 / 64.0,
                        );
                        let contour = layout.contour(&arm, &pose);
                        for part in [&contour[..upper], &contour[upper..]] {
                            let m = part.len();
                            let mut turn = 0.0;
                            for q in 0..m {
                                let (a, b, c) = (part[q], part[(q + 1) % m], part[(q + 2) % m]);
                                // Points along a side are collinear: zero up to rounding.
                                let cross = (b - a).perp_dot(c - b);
                                assert!(cross > -1e-9, "{n} points, pose {pose:?}: not convex");
                                turn += (b - a).angle_to(c - b);
                            }
                            assert!((turn - 2.0 * PI).abs() < 1e-6, "{n}: turns {turn}");
                        }
                    }
                }
            }
        }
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
