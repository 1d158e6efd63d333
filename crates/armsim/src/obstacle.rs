//! Obstacles in the arm's world and the geometry to test the arm against them.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::ArmError;

/// A solid obstacle, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Obstacle {
    /// A disc.
    Disc {
        /// Centre.
        center: DVec2,
        /// Radius (> 0).
        radius: f64,
    },
    /// A rectangle rotated by `angle_rad` (clockwise on screen) about its centre.
    Rect {
        /// Centre.
        center: DVec2,
        /// Half width and half height before rotation (both > 0).
        half_size: DVec2,
        /// Rotation, radians; 0 is axis-aligned.
        angle_rad: f64,
    },
}

impl Obstacle {
    /// Checks that positions are finite and sizes finite and > 0.
    ///
    /// # Errors
    /// [`ArmError::InvalidObstacle`] naming `index` and the field.
    pub fn check(&self, index: usize) -> Result<(), ArmError> {
        let bad = |field: &'static str, value: f64| ArmError::InvalidObstacle {
            index,
            field,
            value,
        };
        let finite = |field, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(bad(field, v))
            }
        };
        let size = |field, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(field, v))
            }
        };
        match *self {
            Self::Disc { center, radius } => {
                finite("center.x", center.x)?;
                finite("center.y", center.y)?;
                size("radius", radius)
            }
            Self::Rect {
                center,
                half_size,
                angle_rad,
            } => {
                finite("center.x", center.x)?;
                finite("center.y", center.y)?;
                size("half_size.x", half_size.x)?;
                size("half_size.y", half_size.y)?;
                finite("angle_rad", angle_rad)
            }
        }
    }

    /// The same obstacle with every position and size multiplied by `factor`.
    #[must_use]
    pub fn scaled(&self, factor: f64) -> Self {
        match *self {
            Self::Disc { center, radius } => Self::Disc {
                center: center * factor,
                radius: radius * factor,
            },
            Self::Rect {
                center,
                half_size,
                angle_rad,
            } => Self::Rect {
                center: center * factor,
                half_size: half_size * factor,
                angle_rad,
            },
        }
    }

    /// Signed distance from `p` to the obstacle's boundary: negative inside, positive outside.
    #[must_use]
    pub fn signed_distance(&self, p: DVec2) -> f64 {
        match *self {
            Self::Disc { center, radius } => (p - center).length() - radius,
            Self::Rect {
                center,
                half_size,
                angle_rad,
            } => {
                let q = to_box_frame(p, center, angle_rad).abs() - half_size;
                q.max(DVec2::ZERO).length() + q.x.max(q.y).min(0.0)
            }
        }
    }

    /// Whether `p` lies strictly inside the obstacle.
    #[must_use]
    pub fn contains(&self, p: DVec2) -> bool {
        self.signed_distance(p) < 0.0
    }

    /// Distance from the segment `a`–`b` to the obstacle (0 when they intersect).
    #[must_use]
    pub fn distance_to_segment(&self, a: DVec2, b: DVec2) -> f64 {
        match *self {
            Self::Disc { center, radius } => {
                (point_segment_distance(center, a, b) - radius).max(0.0)
            }
            Self::Rect {
                center,
                half_size,
                angle_rad,
            } => {
                let (a, b) = (
                    to_box_frame(a, center, angle_rad),
                    to_box_frame(b, center, angle_rad),
                );
                if segment_hits_box(a, b, half_size) {
                    return 0.0;
                }
                let aabb = |p: DVec2| (p.abs() - half_size).max(DVec2::ZERO).length();
                let h = half_size;
                let corners = [
                    DVec2::new(-h.x, -h.y),
                    DVec2::new(h.x, -h.y),
                    DVec2::new(h.x, h.y),
                    DVec2::new(-h.x, h.y),
                ];
                corners
                    .iter()
                    .map(|&c| point_segment_distance(c, a, b))
                    .fold(aabb(a).min(aabb(b)), f64::min)
            }
        }
    }

    /// Whether a capsule (segment `a`–`b` swept by a disc of `radius`) overlaps the obstacle by
    /// more than `tolerance_px`.
    #[must_use]
    pub fn hits_capsule(&self, a: DVec2, b: DVec2, radius: f64, tolerance_px: f64) -> bool {
        self.distance_to_segment(a, b) < radius - tolerance_px
    }
}

/// `p` in the frame of a box centred at `center` and rotated by `angle_rad`.
fn to_box_frame(p: DVec2, center: DVec2, angle_rad: f64) -> DVec2 {
    DVec2::from_angle(-angle_rad).rotate(p - center)
}

/// Distance from `p` to the segment `a`–`b`.
pub(crate) fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + t * ab - p).length()
}

/// Whether the segment `a`–`b` meets the closed box `[-h, h]` (Liang–Barsky clipping).
fn segment_hits_box(a: DVec2, b: DVec2, h: DVec2) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-d.x, a.x + h.x),
        (d.x, h.x - a.x),
        (-d.y, a.y + h.y),
        (d.y, h.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> Obstacle {
        Obstacle::Rect {
            center: DVec2::new(10.0, 20.0),
            half_size: DVec2::new(4.0, 2.0),
            angle_rad: 0.0,
        }
    }

    #[test]
    fn signed_distances() {
        let disc = Obstacle::Disc {
            center: DVec2::new(0.0, 0.0),
            radius: 5.0,
        };
        assert!((disc.signed_distance(DVec2::new(8.0, 0.0)) - 3.0).abs() < 1e-12);
        assert!((disc.signed_distance(DVec2::ZERO) + 5.0).abs() < 1e-12);
        let r = rect();
        assert!((r.signed_distance(DVec2::new(10.0, 20.0)) + 2.0).abs() < 1e-12);
        assert!((r.signed_distance(DVec2::new(17.0, 20.0)) - 3.0).abs() < 1e-12);
        assert!((r.signed_distance(DVec2::new(17.0, 26.0)) - 5.0).abs() < 1e-12);
        assert!(r.contains(DVec2::new(13.9, 21.9)));
        assert!(!r.contains(DVec2::new(14.1, 20.0)));
        let turned = Obstacle::Rect {
            center: DVec2::new(10.0, 20.0),
            half_size: DVec2::new(4.0, 2.0),
            angle_rad: std::f64::consts::FRAC_PI_2,
        };
        assert!(turned.contains(DVec2::new(10.0, 23.5)));
        assert!(!turned.contains(DVec2::new(13.5, 20.0)));
    }

    #[test]
    fn segment_distances() {
        let r = rect();
        // Passes straight through.
        assert_eq!(
            r.distance_to_segment(DVec2::new(0.0, 20.0), DVec2::new(30.0, 20.0)),
            0.0
        );
        // Parallel above the top edge (y = 18) by 3.
        let d = r.distance_to_segment(DVec2::new(0.0, 15.0), DVec2::new(30.0, 15.0));
        assert!((d - 3.0).abs() < 1e-12, "{d}");
        // A diagonal that misses the corner (14, 18): distance from the corner to the line.
        let d = r.distance_to_segment(DVec2::new(14.0, 10.0), DVec2::new(22.0, 18.0));
        assert!((d - 8.0 / 2f64.sqrt()).abs() < 1e-12, "{d}");
        let disc = Obstacle::Disc {
            center: DVec2::new(0.0, 0.0),
            radius: 2.0,
        };
        let d = disc.distance_to_segment(DVec2::new(-5.0, 5.0), DVec2::new(5.0, 5.0));
        assert!((d - 3.0).abs() < 1e-12);
        assert!(disc.hits_capsule(DVec2::new(-5.0, 5.0), DVec2::new(5.0, 5.0), 3.5, 0.0));
        assert!(!disc.hits_capsule(DVec2::new(-5.0, 5.0), DVec2::new(5.0, 5.0), 2.5, 0.0));
    }

    #[test]
    fn invalid_obstacles_are_named() {
        let disc = Obstacle::Disc {
            center: DVec2::ZERO,
            radius: -1.0,
        };
        assert_eq!(
            disc.check(3),
            Err(ArmError::InvalidObstacle {
                index: 3,
                field: "radius",
                value: -1.0
            })
        );
        let r = Obstacle::Rect {
            center: DVec2::new(f64::NAN, 0.0),
            half_size: DVec2::ONE,
            angle_rad: 0.0,
        };
        assert!(matches!(
            r.check(0),
            Err(ArmError::InvalidObstacle {
                field: "center.x",
                ..
            })
        ));
        assert_eq!(rect().check(0), Ok(()));
    }
}
