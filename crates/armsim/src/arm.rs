//! The planar two-link arm: geometry, forward and inverse kinematics.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{ArmError, finite, positive};

/// Which of the two inverse-kinematic solutions to take.
///
/// Angles and sides are in image coordinates (x right, y **down**), so a positive angle turns
/// clockwise on screen.
///
/// * [`Elbow::Up`]: the elbow angle is ≥ 0, i.e. the forearm turns clockwise (on screen) from
///   the upper arm, and the elbow lies on the **left** of the directed line shoulder → hand as
///   seen on screen. For a hand to the right of the shoulder (the presets' workspace) that puts
///   the elbow *above* the line, at smaller `y`.
/// * [`Elbow::Down`]: the mirror solution, elbow angle ≤ 0, elbow on the right of shoulder → hand.
///
/// Each branch is a smooth function of the hand position inside the reachable annulus; the two
/// meet where the arm is straight or fully folded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Elbow {
    /// Elbow angle ≥ 0: elbow on screen-left of shoulder → hand (above it for a hand to the right).
    Up,
    /// Elbow angle ≤ 0: the mirror image of [`Elbow::Up`].
    Down,
}

impl Elbow {
    /// The other configuration.
    #[must_use]
    pub fn flipped(self) -> Self {
        match self {
            Self::Up => Self::Down,
            Self::Down => Self::Up,
        }
    }

    /// The configuration a pose is in, from the sign of its elbow angle (0 counts as up).
    #[must_use]
    pub fn of_pose(pose: &ArmPose) -> Self {
        if wrap_angle(pose.elbow_rad) >= 0.0 {
            Self::Up
        } else {
            Self::Down
        }
    }
}

/// Joint angles of the arm, in radians, image coordinates (positive = clockwise on screen).
///
/// `shoulder_rad` is the upper arm's direction from the +x axis; `elbow_rad` is the forearm's
/// direction relative to the upper arm.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ArmPose {
    /// Upper-arm angle from the +x axis.
    pub shoulder_rad: f64,
    /// Forearm angle relative to the upper arm.
    pub elbow_rad: f64,
}

impl ArmPose {
    /// A pose from its two angles.
    #[must_use]
    pub fn new(shoulder_rad: f64, elbow_rad: f64) -> Self {
        Self {
            shoulder_rad,
            elbow_rad,
        }
    }

    /// The forearm's absolute direction, `shoulder_rad + elbow_rad`.
    #[must_use]
    pub fn forearm_rad(&self) -> f64 {
        self.shoulder_rad + self.elbow_rad
    }

    /// The same pose with both angles wrapped to `(-π, π]`.
    #[must_use]
    pub fn wrapped(&self) -> Self {
        Self::new(wrap_angle(self.shoulder_rad), wrap_angle(self.elbow_rad))
    }

    /// `Ok(self)` when both angles are finite.
    ///
    /// # Errors
    /// [`ArmError::NonFinite`] naming the angle.
    pub fn check(&self) -> Result<Self, ArmError> {
        finite("pose.shoulder_rad", self.shoulder_rad)?;
        finite("pose.elbow_rad", self.elbow_rad)?;
        Ok(*self)
    }
}

/// Positions of the three joints of a posed arm, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joints {
    /// The shoulder (the arm's fixed base).
    pub shoulder: DVec2,
    /// The elbow.
    pub elbow: DVec2,
    /// The hand (end of the forearm's axis).
    pub hand: DVec2,
}

/// The plain, unchecked description of an arm; [`ArmSpec::check`] turns it into an [`Arm`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArmSpec {
    /// Shoulder position, pixels.
    pub base: DVec2,
    /// Upper-arm length `l1` (shoulder to elbow axis), pixels.
    pub upper_len: f64,
    /// Forearm length `l2` (elbow to hand axis), pixels.
    pub fore_len: f64,
    /// Upper-arm width (capsule diameter), pixels.
    pub upper_width: f64,
    /// Forearm width (capsule diameter), pixels.
    pub fore_width: f64,
}

impl ArmSpec {
    /// Validates the spec.
    ///
    /// # Errors
    /// [`ArmError::NonFinite`] for a NaN/infinite field, [`ArmError::NonPositive`] for a length
    /// or width ≤ 0; both name the field.
    pub fn check(&self) -> Result<Arm, ArmError> {
        finite("base.x", self.base.x)?;
        finite("base.y", self.base.y)?;
        positive("upper_len", self.upper_len)?;
        positive("fore_len", self.fore_len)?;
        positive("upper_width", self.upper_width)?;
        positive("fore_width", self.fore_width)?;
        Ok(Arm { spec: *self })
    }
}

/// A validated planar 2-DOF arm: a fixed shoulder and two links drawn as capsules.
///
/// Serializes as its [`ArmSpec`]; deserializing validates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(into = "ArmSpec", try_from = "ArmSpec")]
pub struct Arm {
    spec: ArmSpec,
}

impl From<Arm> for ArmSpec {
    fn from(arm: Arm) -> Self {
        arm.spec
    }
}

impl TryFrom<ArmSpec> for Arm {
    type Error = ArmError;
    fn try_from(spec: ArmSpec) -> Result<Self, ArmError> {
        spec.check()
    }
}

impl Arm {
    /// An arm from its fields; see [`ArmSpec`].
    ///
    /// # Errors
    /// As [`ArmSpec::check`].
    pub fn new(
        base: DVec2,
        upper_len: f64,
        fore_len: f64,
        upper_width: f64,
        fore_width: f64,
    ) -> Result<Self, ArmError> {
        ArmSpec {
            base,
            upper_len,
            fore_len,
            upper_width,
            fore_width,
        }
        .check()
    }

    /// The arm's description.
    #[must_use]
    pub fn spec(&self) -> &ArmSpec {
        &self.spec
    }

    /// Shoulder position, pixels.
    #[must_use]
    pub fn base(&self) -> DVec2 {
        self.spec.base
    }

    /// Upper-arm length `l1`, pixels.
    #[must_use]
    pub fn upper_len(&self) -> f64 {
        self.spec.upper_len
    }

    /// Forearm length `l2`, pixels.
    #[must_use]
    pub fn fore_len(&self) -> f64 {
        self.spec.fore_len
    }

    /// Upper-arm width, pixels.
    #[must_use]
    pub fn upper_width(&self) -> f64 {
        self.spec.upper_width
    }

    /// Forearm width, pixels.
    #[must_use]
    pub fn fore_width(&self) -> f64 {
        self.spec.fore_width
    }

    /// Inner and outer radius of the reachable annulus around the shoulder: `|l1 − l2|`, `l1 + l2`.
    #[must_use]
    pub fn reach_px(&self) -> (f64, f64) {
        let (l1, l2) = (self.spec.upper_len, self.spec.fore_len);
        ((l1 - l2).abs(), l1 + l2)
    }

    /// Whether the hand position lies in the closed reachable annulus (ignoring obstacles).
    #[must_use]
    pub fn can_reach(&self, hand: DVec2) -> bool {
        let (lo, hi) = self.reach_px();
        let d = (hand - self.spec.base).length();
        d >= lo && d <= hi
    }

    /// Forward kinematics: where the joints are for `pose`.
    #[must_use]
    pub fn forward(&self, pose: &ArmPose) -> Joints {
        let shoulder = self.spec.base;
        let elbow = shoulder + self.spec.upper_len * DVec2::from_angle(pose.shoulder_rad);
        let hand = elbow + self.spec.fore_len * DVec2::from_angle(pose.forearm_rad());
        Joints {
            shoulder,
            elbow,
            hand,
        }
    }

    /// Inverse kinematics: the pose in configuration `elbow` whose hand is at `hand`.
    ///
    /// Angles come back in `(-π, π]`; `Elbow::Up` gives `elbow_rad ∈ [0, π]`, `Elbow::Down`
    /// `elbow_rad ∈ [-π, 0]`.
    ///
    /// # Errors
    /// [`ArmError::NonFinite`] for a NaN/infinite hand, [`ArmError::OutOfReach`] outside the
    /// annulus of [`Arm::reach_px`].
    pub fn inverse(&self, hand: DVec2, elbow: Elbow) -> Result<ArmPose, ArmError> {
        finite("hand.x", hand.x)?;
        finite("hand.y", hand.y)?;
        let (l1, l2) = (self.spec.upper_len, self.spec.fore_len);
        let d = hand - self.spec.base;
        let r2 = d.length_squared();
        let r = r2.sqrt();
        let (lo, hi) = self.reach_px();
        if r < lo || r > hi {
            return Err(ArmError::OutOfReach {
                x: hand.x,
                y: hand.y,
                distance_px: r,
                min_px: lo,
                max_px: hi,
            });
        }
        let cos_elbow = ((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        let magnitude = cos_elbow.acos();
        let elbow_rad = match elbow {
            Elbow::Up => magnitude,
            Elbow::Down => -magnitude,
        };
        let shoulder_rad = d.y.atan2(d.x) - (l2 * elbow_rad.sin()).atan2(l1 + l2 * elbow_rad.cos());
        Ok(ArmPose::new(wrap_angle(shoulder_rad), elbow_rad))
    }
}

/// Wraps an angle to `(-π, π]`.
#[must_use]
pub(crate) fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = a - TAU * (a / TAU).round();
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm() -> Arm {
        Arm::new(DVec2::new(70.0, 160.0), 70.0, 58.0, 16.0, 12.0).unwrap()
    }

    #[test]
    fn inverse_then_forward_round_trips_for_both_elbows() {
        let arm = arm();
        let mut checked = 0;
        for i in 0..40 {
            for j in 0..40 {
                let hand = DVec2::new(i as f64 * 6.5 - 20.0, j as f64 * 6.5 + 20.0);
                if !arm.can_reach(hand) {
                    assert!(matches!(
                        arm.inverse(hand, Elbow::Up),
                        Err(ArmError::OutOfReach { .. })
                    ));
                    continue;
                }
                for elbow in [Elbow::Up, Elbow::Down] {
                    let pose = arm.inverse(hand, elbow).unwrap();
                    let back = arm.forward(&pose).hand;
                    assert!((back - hand).length() < 1e-9, "{hand} {elbow:?} -> {back}");
                    assert_eq!(Elbow::of_pose(&pose), elbow);
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked}");
    }

    #[test]
    fn forward_then_inverse_recovers_the_pose() {
        let arm = arm();
        for k in 0..100 {
            let pose = ArmPose::new(-3.0 + 0.06 * k as f64, 0.1 + 0.029 * k as f64);
            let hand = arm.forward(&pose).hand;
            let back = arm.inverse(hand, Elbow::of_pose(&pose)).unwrap();
            assert!((back.shoulder_rad - wrap_angle(pose.shoulder_rad)).abs() < 1e-9);
            assert!((back.elbow_rad - pose.elbow_rad).abs() < 1e-9);
            let mirrored = ArmPose::new(pose.shoulder_rad, -pose.elbow_rad);
            let hand = arm.forward(&mirrored).hand;
            let back = arm.inverse(hand, Elbow::Down).unwrap();
            assert!((arm.forward(&back).hand - hand).length() < 1e-9);
            assert!((back.elbow_rad + pose.elbow_rad).abs() < 1e-9);
        }
    }

    #[test]
    fn elbow_up_is_above_the_line_for_a_hand_to_the_right() {
        let arm = arm();
        let hand = arm.base() + DVec2::new(100.0, 0.0);
        let up = arm.forward(&arm.inverse(hand, Elbow::Up).unwrap());
        let down = arm.forward(&arm.inverse(hand, Elbow::Down).unwrap());
        assert!(up.elbow.y < arm.base().y - 10.0, "{up:?}");
        assert!(down.elbow.y > arm.base().y + 10.0, "{down:?}");
    }

    #[test]
    fn reach_is_the_annulus() {
        let arm = arm();
        assert_eq!(arm.reach_px(), (12.0, 128.0));
        let b = arm.base();
        assert!(arm.can_reach(b + DVec2::new(128.0, 0.0)));
        assert!(!arm.can_reach(b + DVec2::new(128.001, 0.0)));
        assert!(!arm.can_reach(b + DVec2::new(0.0, 11.9)));
        let err = arm
            .inverse(b + DVec2::new(0.0, 200.0), Elbow::Up)
            .unwrap_err();
        assert!(matches!(err, ArmError::OutOfReach { max_px, .. } if max_px == 128.0));
        assert!(matches!(
            arm.inverse(DVec2::new(f64::NAN, 0.0), Elbow::Up),
            Err(ArmError::NonFinite {
                field: "hand.x",
                ..
            })
        ));
    }

    #[test]
    fn invalid_fields_are_named() {
        let b = DVec2::ZERO;
        assert_eq!(
            Arm::new(b, 0.0, 1.0, 1.0, 1.0),
            Err(ArmError::NonPositive {
                field: "upper_len",
                value: 0.0
            })
        );
        assert_eq!(
            Arm::new(b, 1.0, -2.0, 1.0, 1.0),
            Err(ArmError::NonPositive {
                field: "fore_len",
                value: -2.0
            })
        );
        assert!(matches!(
            Arm::new(b, 1.0, 1.0, f64::NAN, 1.0),
            Err(ArmError::NonFinite {
                field: "upper_width",
                ..
            })
        ));
        assert!(matches!(
            Arm::new(DVec2::new(0.0, f64::INFINITY), 1.0, 1.0, 1.0, 1.0),
            Err(ArmError::NonFinite {
                field: "base.y",
                ..
            })
        ));
        assert_eq!(
            Arm::new(b, 1.0, 1.0, 1.0, 0.0),
            Err(ArmError::NonPositive {
                field: "fore_width",
                value: 0.0
            })
        );
    }

    #[test]
    fn wrap_angle_lands_in_the_half_open_interval() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5 + 4.0 * PI) - 0.5).abs() < 1e-12);
    }
}
