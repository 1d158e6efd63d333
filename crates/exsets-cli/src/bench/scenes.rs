//! The benchmark's scenes: the three that defaults may be chosen on, and held-out ones that no
//! default is chosen on.

use anyhow::{Context, Result};
use armsim::{
    ArmSpec, ImageMode, LissajousSpec, Obstacle, Preset, Scene, SceneSpec, Trajectory, WalkSpec,
};
use exsets_core::ExampleSeq;
use glam::DVec2;

use super::mocap::{Recorded, Recording, TRIAL_141_16, TRIAL_141_30};
use armsim::{Rail, RailWalkSpec};

/// Who may look at a scene's results when defaults are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Role {
    /// Defaults were chosen on it.
    Tuning,
    /// No default was chosen on it: it reports how the defaults carry over.
    HeldOut,
}

/// The figure a scene shows.
pub(crate) enum World {
    /// An armsim scene: the parameter is the hand position.
    Arm(Scene),
    /// The arm with its shoulder on a rail: a 3-D parameter.
    Rail(Rail),
    /// An arm of a motion-capture recording: the parameter is its wrist's position.
    Recorded(Recorded),
}

/// One scene and its example trajectory.
pub(crate) struct Case {
    pub(crate) name: &'static str,
    pub(crate) role: Role,
    pub(crate) world: World,
    pub(crate) examples: ExampleSeq,
    /// The sets' ε: just below the scene's validity threshold, in its contour's units.
    pub(crate) epsilon: f64,
}

impl Case {
    /// The unit of the scene's parameter and contours: `cm` for a recorded arm, else `px`.
    pub(crate) fn unit(&self) -> &'static str {
        match self.world {
            World::Recorded(_) => "cm",
            World::Arm(_) | World::Rail(_) => "px",
        }
    }
}

/// ε of the arm scenes, pixels: just below the validity threshold of the paper's arm (0.02
/// upper-arm lengths, RMS).
const ARM_EPSILON: f64 = 1.0;

fn walk(scene: &Scene, samples: usize, seed: u64, step_px: f64) -> Result<Trajectory> {
    Ok(scene.random_walk(&WalkSpec {
        samples,
        seed,
        step_px,
        images: ImageMode::None,
        ..WalkSpec::default()
    })?)
}

fn case(name: &'static str, role: Role, scene: Scene, t: Result<Trajectory>) -> Result<Case> {
    let t = t.with_context(|| format!("scene {name}"))?;
    Ok(Case {
        name,
        role,
        world: World::Arm(scene),
        examples: t.seq,
        epsilon: ARM_EPSILON,
    })
}

/// An arm of other proportions (longer upper arm, shorter forearm, shoulder elsewhere) among
/// obstacles laid out unlike any preset's.
fn long_arm() -> Result<Scene> {
    let mut spec: SceneSpec = Preset::Paper.spec();
    spec.arm = ArmSpec {
        base: DVec2::new(76.0, 136.0),
        upper_len: 82.0,
        fore_len: 48.0,
        upper_width: 18.0,
        fore_width: 12.0,
    };
    spec.obstacles = vec![
        Obstacle::Disc {
            center: DVec2::new(150.0, 66.0),
            radius: 13.0,
        },
        Obstacle::Rect {
            center: DVec2::new(196.0, 176.0),
            half_size: DVec2::new(9.0, 18.0),
            angle_rad: -0.4,
        },
    ];
    Ok(spec.check()?)
}

/// A forearm longer than the upper arm, one box below the shoulder.
fn long_forearm() -> Result<Scene> {
    let mut spec: SceneSpec = Preset::Paper.spec();
    spec.arm = ArmSpec {
        base: DVec2::new(96.0, 120.0),
        upper_len: 56.0,
        fore_len: 70.0,
        upper_width: 15.0,
        fore_width: 12.0,
    };
    spec.obstacles = vec![Obstacle::Rect {
        center: DVec2::new(120.0, 196.0),
        half_size: DVec2::new(22.0, 10.0),
        angle_rad: 0.25,
    }];
    Ok(spec.check()?)
}

/// `t`'s examples with those whose parameter lies in any of `holes` (centre, radius in
/// pixels) left out: the walk still passes through the holes, but no example confirms them,
/// as where a recording has gaps or a person's reach visits separate areas.
fn with_holes(t: Result<Trajectory>, holes: &[(DVec2, f64)]) -> Result<Trajectory> {
    let mut t = t?;
    let parts = t.seq.parts().to_vec();
    let keep: Vec<bool> = t
        .seq
        .examples()
        .iter()
        .map(|e| {
            let p = DVec2::new(e.param[0], e.param[1]);
            holes.iter().all(|&(c, r)| p.distance(c) > r)
        })
        .collect();
    let kept = |i: &usize| keep[*i];
    let examples = t.seq.into_examples().into_iter().enumerate();
    let examples: Vec<_> = examples.filter(|(i, _)| kept(i)).map(|(_, e)| e).collect();
    t.seq = ExampleSeq::new(examples)?.with_parts(parts)?;
    let mut flags = keep.iter();
    t.elbows.retain(|_| flags.next() == Some(&true));
    let mut flags = keep.iter();
    t.poses.retain(|_| flags.next() == Some(&true));
    Ok(t)
}

/// A held-out scene of the recorded arm of `recording`, asked in `dims` coordinates: every
/// recorded frame is an example, whatever `quick` says (the recordings are short).
fn recorded(name: &'static str, recording: Recording, dims: usize) -> Result<Case> {
    let arm = Recorded::new(recording, dims).with_context(|| format!("scene {name}"))?;
    Ok(Case {
        name,
        role: Role::HeldOut,
        examples: arm.examples().with_context(|| format!("scene {name}"))?,
        epsilon: super::mocap::EPSILON_CM,
        world: World::Recorded(arm),
    })
}

/// Every scene, tuning scenes first. `quick` shortens the trajectories.
pub(crate) fn cases(quick: bool) -> Result<Vec<Case>> {
    let walk_len = if quick { 600 } else { 2000 };
    let paper = Preset::Paper.scene();
    let cluttered = Preset::Cluttered.scene();
    let lissajous = |scene: &Scene, samples, frequency, center, amplitude, phase_rad| {
        Ok(scene.lissajous(&LissajousSpec {
            samples,
            center,
            amplitude,
            frequency,
            phase_rad,
            images: ImageMode::None,
        })?)
    };
    let long_arm = long_arm()?;
    let long_forearm = long_forearm()?;
    Ok(vec![
        case(
            "paper_walk",
            Role::Tuning,
            paper.clone(),
            walk(&paper, walk_len, 1, 3.0),
        )?,
        case(
            "paper_lissajous",
            Role::Tuning,
            paper.clone(),
            lissajous(
                &paper,
                if quick { 400 } else { 1000 },
                LissajousSpec::default().frequency,
                LissajousSpec::default().center,
                LissajousSpec::default().amplitude,
                LissajousSpec::default().phase_rad,
            ),
        )?,
        case(
            "cluttered_walk",
            Role::Tuning,
            cluttered.clone(),
            walk(&cluttered, walk_len, 1, 3.0),
        )?,
        case(
            "long_arm_walk",
            Role::HeldOut,
            long_arm.clone(),
            walk(&long_arm, walk_len, 7, 3.0),
        )?,
        case(
            "long_forearm_walk",
            Role::HeldOut,
            long_forearm.clone(),
            walk(&long_forearm, if quick { 500 } else { 1200 }, 3, 4.0),
        )?,
        case(
            "paper_lissajous_5_4",
            Role::HeldOut,
            paper.clone(),
            lissajous(
                &paper,
                if quick { 500 } else { 1400 },
                [5, 4],
                DVec2::new(124.0, 146.0),
                DVec2::new(62.0, 70.0),
                0.3,
            ),
        )?,
        case(
            "cluttered_sparse_walk",
            Role::HeldOut,
            cluttered.clone(),
            walk(&cluttered, 240, 5, 8.0),
        )?,
        case(
            "paper_walk_with_holes",
            Role::HeldOut,
            paper.clone(),
            with_holes(
                walk(&paper, walk_len, 13, 3.0),
                &[
                    (DVec2::new(92.0, 96.0), 24.0),
                    (DVec2::new(170.0, 170.0), 28.0),
                    (DVec2::new(60.0, 190.0), 20.0),
                ],
            ),
        )?,
        case(
            "long_arm_sparse_lissajous_3_4",
            Role::HeldOut,
            long_arm.clone(),
            lissajous(
                &long_arm,
                200,
                [3, 4],
                DVec2::new(140.0, 136.0),
                DVec2::new(50.0, 60.0),
                0.5,
            ),
        )?,
        recorded("recorded_arm", TRIAL_141_16, 2)?,
        recorded("recorded_arm_3d", TRIAL_141_16, 3)?,
        recorded("recorded_arm_141_30", TRIAL_141_30, 2)?,
        recorded("recorded_arm_141_30_3d", TRIAL_141_30, 3)?,
        {
            let rail = Rail::new();
            let examples = rail
                .walk(&RailWalkSpec {
                    samples: if quick { 500 } else { 1000 },
                    seed: 11,
                    ..RailWalkSpec::default()
                })
                .context("scene rail_walk_3d")?;
            Case {
                name: "rail_walk_3d",
                role: Role::HeldOut,
                world: World::Rail(rail),
                examples,
                epsilon: ARM_EPSILON,
            }
        },
    ])
}
