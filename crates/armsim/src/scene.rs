//! A scene: the arm, its obstacles, the canvas, and the rule that picks the elbow configuration.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::arm::{Arm, ArmPose, ArmSpec, Elbow, Joints};
use crate::contour::{ContourLayout, DEFAULT_CONTOUR_POINTS};
use crate::error::{ArmError, positive};
use crate::obstacle::Obstacle;
use crate::render::MAX_CANVAS_SIDE;

/// The plain, unchecked description of a scene; [`SceneSpec::check`] turns it into a [`Scene`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneSpec {
    /// The arm.
    pub arm: ArmSpec,
    /// Obstacles (any number, possibly none).
    pub obstacles: Vec<Obstacle>,
    /// Canvas width, pixels.
    pub width: u32,
    /// Canvas height, pixels.
    pub height: u32,
    /// Background colour, straight RGBA.
    pub background: [u8; 4],
    /// Number of contour points of every pose.
    #[serde(default = "default_contour_points")]
    pub contour_points: usize,
}

fn default_contour_points() -> usize {
    DEFAULT_CONTOUR_POINTS
}

impl SceneSpec {
    /// Validates the spec and builds the contour layout.
    ///
    /// # Errors
    /// [`ArmError::EmptyCanvas`] for a zero width or height, [`ArmError::CanvasTooLarge`] above
    /// [`crate::MAX_CANVAS_SIDE`], the arm's errors
    /// ([`ArmSpec::check`]), [`ArmError::InvalidObstacle`], [`ArmError::TooFew`] for fewer than
    /// [`crate::MIN_CONTOUR_POINTS`] contour points.
    pub fn check(&self) -> Result<Scene, ArmError> {
        if self.width == 0 || self.height == 0 {
            return Err(ArmError::EmptyCanvas {
                width: self.width,
                height: self.height,
            });
        }
        if self.width > MAX_CANVAS_SIDE || self.height > MAX_CANVAS_SIDE {
            return Err(ArmError::CanvasTooLarge {
                width: self.width,
                height: self.height,
                max: MAX_CANVAS_SIDE,
            });
        }
        let arm = self.arm.check()?;
        for (index, obstacle) in self.obstacles.iter().enumerate() {
            obstacle.check(index)?;
        }
        let layout = ContourLayout::new(&arm, self.contour_points)?;
        Ok(Scene {
            spec: self.clone(),
            arm,
            layout,
        })
    }
}

/// Which elbow configuration reaches a hand position under the scene's rule, and the pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// The configuration chosen.
    pub elbow: Elbow,
    /// The pose.
    pub pose: ArmPose,
}

/// A validated arm world: arm, obstacles, canvas and contour layout.
///
/// **Configuration rule.** A hand position is reached elbow-up ([`Elbow::Up`]) unless that pose
/// collides with an obstacle, then elbow-down; it is unreachable when both poses collide
/// ([`ArmError::Blocked`]) or it lies outside the annulus ([`ArmError::OutOfReach`]). A pose
/// collides when either link, a capsule of the link's width around its axis, overlaps an
/// obstacle. Where an obstacle starts to block the elbow-up pose, appearance jumps from elbow-up
/// to elbow-down: the discontinuity of the paper's Fig. 1.
///
/// Serializes as its [`SceneSpec`]; deserializing validates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "SceneSpec", try_from = "SceneSpec")]
pub struct Scene {
    spec: SceneSpec,
    arm: Arm,
    layout: ContourLayout,
}

impl From<Scene> for SceneSpec {
    fn from(scene: Scene) -> Self {
        scene.spec
    }
}

impl TryFrom<SceneSpec> for Scene {
    type Error = ArmError;
    fn try_from(spec: SceneSpec) -> Result<Self, ArmError> {
        spec.check()
    }
}

impl Scene {
    /// The scene's description.
    #[must_use]
    pub fn spec(&self) -> &SceneSpec {
        &self.spec
    }

    /// The arm.
    #[must_use]
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// The obstacles.
    #[must_use]
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.spec.obstacles
    }

    /// Canvas `(width, height)` in pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.spec.width, self.spec.height)
    }

    /// The contour layout (point count and placement).
    #[must_use]
    pub fn layout(&self) -> &ContourLayout {
        &self.layout
    }

    /// Number of points of every contour.
    #[must_use]
    pub fn contour_points(&self) -> usize {
        self.layout.len()
    }

    /// The upper-arm length, the unit of the validity threshold.
    #[must_use]
    pub fn upper_len(&self) -> f64 {
        self.arm.upper_len()
    }

    /// The same scene with `points` contour points.
    ///
    /// # Errors
    /// [`ArmError::TooFew`] for fewer than [`crate::MIN_CONTOUR_POINTS`].
    pub fn with_contour_points(&self, points: usize) -> Result<Self, ArmError> {
        SceneSpec {
            contour_points: points,
            ..self.spec.clone()
        }
        .check()
    }

    /// The same scene with every length, position and the canvas multiplied by `factor`
    /// (canvas sides rounded to whole pixels).
    ///
    /// # Errors
    /// [`ArmError::NonPositive`] / [`ArmError::NonFinite`] for a bad factor,
    /// [`ArmError::EmptyCanvas`] when the canvas rounds to nothing.
    pub fn scaled(&self, factor: f64) -> Result<Self, ArmError> {
        positive("factor", factor)?;
        let a = self.spec.arm;
        let side = |s: u32| {
            (f64::from(s) * factor)
                .round()
                .clamp(0.0, f64::from(u32::MAX)) as u32
        };
        SceneSpec {
            arm: ArmSpec {
                base: a.base * factor,
                upper_len: a.upper_len * factor,
                fore_len: a.fore_len * factor,
                upper_width: a.upper_width * factor,
                fore_width: a.fore_width * factor,
            },
            obstacles: self
                .spec
                .obstacles
                .iter()
                .map(|o| o.scaled(factor))
                .collect(),
            width: side(self.spec.width),
            height: side(self.spec.height),
            ..self.spec.clone()
        }
        .check()
    }

    /// Whether the arm in `pose` overlaps any obstacle by more than `tolerance_px`.
    #[must_use]
    pub fn collides(&self, pose: &ArmPose, tolerance_px: f64) -> bool {
        let j = self.arm.forward(pose);
        self.joints_collide(&j, tolerance_px)
    }

    pub(crate) fn joints_collide(&self, j: &Joints, tolerance_px: f64) -> bool {
        let (r1, r2) = (self.arm.upper_width() / 2.0, self.arm.fore_width() / 2.0);
        self.spec.obstacles.iter().any(|o| {
            o.hits_capsule(j.shoulder, j.elbow, r1, tolerance_px)
                || o.hits_capsule(j.elbow, j.hand, r2, tolerance_px)
        })
    }

    /// Applies the configuration rule (see [`Scene`]) at `hand`.
    ///
    /// # Errors
    /// [`ArmError::NonFinite`], [`ArmError::OutOfReach`], [`ArmError::Blocked`].
    pub fn configure(&self, hand: DVec2) -> Result<Configuration, ArmError> {
        for elbow in [Elbow::Up, Elbow::Down] {
            let pose = self.arm.inverse(hand, elbow)?;
            if !self.collides(&pose, 0.0) {
                return Ok(Configuration { elbow, pose });
            }
        }
        Err(ArmError::Blocked {
            x: hand.x,
            y: hand.y,
        })
    }

    /// The contour of the arm in `pose`, [`Scene::contour_points`] points in the walk order of
    /// [`ContourLayout`].
    #[must_use]
    pub fn contour(&self, pose: &ArmPose) -> Vec<DVec2> {
        self.layout.contour(&self.arm, pose)
    }

    /// The ground truth at `hand`: configuration, pose and contour (the image is
    /// [`Scene::true_image`]).
    ///
    /// # Errors
    /// As [`Scene::configure`].
    pub fn truth(&self, hand: DVec2) -> Result<Truth, ArmError> {
        let Configuration { elbow, pose } = self.configure(hand)?;
        Ok(Truth {
            hand,
            elbow,
            pose,
            contour: self.contour(&pose),
        })
    }

    /// The true image at `hand`: [`Scene::render`] of the pose the rule picks.
    ///
    /// # Errors
    /// As [`Scene::configure`].
    pub fn true_image(&self, hand: DVec2) -> Result<image::RgbaImage, ArmError> {
        Ok(self.render(&self.configure(hand)?.pose))
    }

    /// The configuration at every pixel centre of the canvas, row-major (`None` where unreachable).
    #[must_use]
    pub fn elbow_map(&self) -> Vec<Option<Elbow>> {
        let (w, h) = self.size();
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let hand = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
                self.configure(hand).ok().map(|c| c.elbow)
            })
            .collect()
    }
}

/// The true appearance of the arm at a hand position.
#[derive(Debug, Clone, PartialEq)]
pub struct Truth {
    /// The hand position asked for.
    pub hand: DVec2,
    /// The configuration chosen by the scene's rule.
    pub elbow: Elbow,
    /// The pose.
    pub pose: ArmPose,
    /// The contour.
    pub contour: Vec<DVec2>,
}

/// Built-in scenes, 256 × 256 px, upper arm 70 px, forearm 58 px, shoulder at (64, 150).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// The paper's Fig. 1: one disc above the workspace blocks the elbow-up arm for hands on its
    /// far side, which switch to elbow-down; hands on the near side stay elbow-up.
    Paper,
    /// Three obstacles (a disc, an axis-aligned box and a rotated box): several switch
    /// boundaries and blocked pockets.
    Cluttered,
    /// No obstacle: always elbow-up, appearance smooth inside the annulus (a control).
    Free,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Self; 3] = [Self::Paper, Self::Cluttered, Self::Free];

    /// The command-line name (`paper`, `cluttered`, `free`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Cluttered => "cluttered",
            Self::Free => "free",
        }
    }

    /// The preset named `name` (as [`Preset::name`]).
    ///
    /// # Errors
    /// [`ArmError::UnknownPreset`].
    pub fn from_name(name: &str) -> Result<Self, ArmError> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| ArmError::UnknownPreset {
                name: name.to_owned(),
            })
    }

    /// The preset's description.
    #[must_use]
    pub fn spec(self) -> SceneSpec {
        let obstacles = match self {
            Self::Paper => vec![Obstacle::Disc {
                center: DVec2::new(130.0, 92.0),
                radius: 16.0,
            }],
            Self::Cluttered => vec![
                Obstacle::Disc {
                    center: DVec2::new(130.0, 92.0),
                    radius: 12.0,
                },
                Obstacle::Rect {
                    center: DVec2::new(100.0, 232.0),
                    half_size: DVec2::new(40.0, 8.0),
                    angle_rad: 0.0,
                },
                Obstacle::Rect {
                    center: DVec2::new(158.0, 196.0),
                    half_size: DVec2::new(12.0, 7.0),
                    angle_rad: 0.6,
                },
            ],
            Self::Free => Vec::new(),
        };
        SceneSpec {
            arm: ArmSpec {
                base: DVec2::new(64.0, 150.0),
                upper_len: 70.0,
                fore_len: 58.0,
                upper_width: 16.0,
                fore_width: 12.0,
            },
            obstacles,
            width: 256,
            height: 256,
            background: [236, 232, 222, 255],
            contour_points: DEFAULT_CONTOUR_POINTS,
        }
    }

    /// The preset's scene.
    #[must_use]
    pub fn scene(self) -> Scene {
        match self.spec().check() {
            Ok(scene) => scene,
            Err(e) => unreachable!("preset {} is invalid: {e}", self.name()),
        }
    }
}

impl std::str::FromStr for Preset {
    type Err = ArmError;
    fn from_str(s: &str) -> Result<Self, ArmError> {
        Self::from_name(s)
    }
}

impl std::fmt::Display for Preset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_build_and_round_trip_through_json() {
        for preset in Preset::ALL {
            let scene = preset.scene();
            let json = serde_json::to_string(&scene).unwrap();
            let back: Scene = serde_json::from_str(&json).unwrap();
            assert_eq!(back, scene);
            assert_eq!(Preset::from_name(preset.name()).unwrap(), preset);
            assert_eq!(preset.to_string().parse::<Preset>().unwrap(), preset);
        }
        assert!(matches!(
            Preset::from_name("fig1"),
            Err(ArmError::UnknownPreset { .. })
        ));
    }

    #[test]
    fn deserializing_validates() {
        let mut spec = Preset::Paper.spec();
        spec.arm.upper_len = -1.0;
        let json = serde_json::to_string(&spec).unwrap();
        let err = serde_json::from_str::<Scene>(&json).unwrap_err();
        assert!(err.to_string().contains("upper_len"), "{err}");
        let mut spec = Preset::Paper.spec();
        spec.width = 0;
        assert_eq!(
            spec.check(),
            Err(ArmError::EmptyCanvas {
                width: 0,
                height: 256
            })
        );
        let mut spec = Preset::Paper.spec();
        spec.obstacles.push(Obstacle::Disc {
            center: DVec2::ZERO,
            radius: 0.0,
        });
        assert!(matches!(
            spec.check(),
            Err(ArmError::InvalidObstacle {
                index: 1,
                field: "radius",
                ..
            })
        ));
    }

    #[test]
    fn paper_preset_switches_elbow_across_the_boundary() {
        let scene = Preset::Paper.scene();
        // Walk the hand right along a horizontal line below the disc; the disc blocks the
        // elbow-up arm once the hand is far enough right.
        let y = 130.0;
        let mut switches = Vec::new();
        let mut prev: Option<Truth> = None;
        for i in 0..=280 {
            let hand = DVec2::new(60.0 + 0.5 * f64::from(i), y);
            let Ok(t) = scene.truth(hand) else {
                prev = None;
                continue;
            };
            let up = scene.arm().inverse(hand, Elbow::Up).unwrap();
            // The rule: up when up is free, down otherwise.
            assert_eq!(t.elbow == Elbow::Up, !scene.collides(&up, 0.0), "{hand}");
            if let Some(p) = &prev
                && p.elbow != t.elbow
            {
                // A 0.5 px hand step moves the contour by tens of pixels: the discontinuity.
                let gap = p
                    .contour
                    .iter()
                    .zip(&t.contour)
                    .map(|(a, b)| (*a - *b).length())
                    .fold(0.0, f64::max);
                assert!(gap > 30.0, "{hand}: {gap}");
                switches.push((hand.x, t.elbow));
            }
            prev = Some(t);
        }
        assert_eq!(
            switches.first().map(|s| s.1),
            Some(Elbow::Down),
            "{switches:?}"
        );
        // Elbow-up on the near side of the boundary, elbow-down on the far side.
        let x = switches[0].0;
        assert_eq!(
            scene.configure(DVec2::new(x - 5.0, y)).unwrap().elbow,
            Elbow::Up
        );
        assert_eq!(
            scene.configure(DVec2::new(x + 5.0, y)).unwrap().elbow,
            Elbow::Down
        );
    }

    #[test]
    fn paper_preset_has_both_configurations_in_bulk() {
        let map = Preset::Paper.scene().elbow_map();
        let up = map.iter().filter(|e| **e == Some(Elbow::Up)).count();
        let down = map.iter().filter(|e| **e == Some(Elbow::Down)).count();
        let reachable = up + down;
        assert!(reachable > 20_000, "{reachable}");
        assert!(down * 10 > reachable, "down {down} of {reachable}");
        assert!(up * 10 > reachable * 4, "up {up} of {reachable}");
    }

    #[test]
    fn unreachable_hands_are_typed() {
        let scene = Preset::Paper.scene();
        assert!(matches!(
            scene.configure(DVec2::new(150.0, 62.0)),
            Err(ArmError::Blocked { .. })
        ));
        assert!(matches!(
            scene.configure(DVec2::new(250.0, 250.0)),
            Err(ArmError::OutOfReach { .. })
        ));
        assert!(matches!(
            scene.configure(DVec2::new(f64::NAN, 1.0)),
            Err(ArmError::NonFinite { .. })
        ));
    }

    #[test]
    fn scaling_scales_contours() {
        let scene = Preset::Paper.scene();
        let half = scene.scaled(0.5).unwrap();
        assert_eq!(half.size(), (128, 128));
        let pose = ArmPose::new(-0.5, 1.0);
        // The body scales; the contour's outset around it is fixed in pixels, as the stroke.
        for (p, q) in scene.contour(&pose).iter().zip(half.contour(&pose)) {
            assert!((*p * 0.5 - q).length() <= 0.5 * crate::CONTOUR_OUTSET_PX + 1e-9);
        }
        assert!(matches!(
            scene.scaled(0.0),
            Err(ArmError::NonPositive {
                field: "factor",
                ..
            })
        ));
    }
}
