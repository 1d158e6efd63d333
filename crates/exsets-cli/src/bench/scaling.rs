//! The bench's scaling table: set-learning time and set count against walk length.

use std::time::Instant;

use anyhow::Result;
use armsim::{Preset, Rail, RailWalkSpec};
use exsets_core::{LearnParams, RegionRule, learn_trajectory};

use super::report::ScalingRow;
use crate::TrajectoryKind;
use crate::commands::trajectory;

/// Learning time and set count against trajectory length, for the paper's convex hulls and
/// the validated regions.
pub(crate) fn scaling(quick: bool, bar: &indicatif::ProgressBar) -> Result<Vec<ScalingRow>> {
    let scene = Preset::Paper.scene();
    let sizes: &[usize] = if quick {
        &[500, 1000, 2000]
    } else {
        &[500, 1000, 2000, 5000, 10_000, 20_000]
    };
    let rail = Rail::new();
    let rail_sizes: &[usize] = if quick { &[500] } else { &[500, 2000] };
    let walks = sizes
        .iter()
        .map(|&n| ("paper", n))
        .chain(rail_sizes.iter().map(|&n| ("rail", n)));
    let mut rows = Vec::new();
    for (name, n) in walks {
        let seq = if name == "rail" {
            rail.walk(&RailWalkSpec {
                samples: n,
                seed: 1,
                ..RailWalkSpec::default()
            })?
        } else {
            trajectory(&scene, TrajectoryKind::Walk, n, 1, armsim::ImageMode::None)?.seq
        };
        for (label, mode) in [
            ("convex hull", RegionRule::ConvexHull),
            ("validated", RegionRule::Validated),
        ] {
            bar.set_message(format!("scaling: {name}, {n} examples, {label}"));
            let t = Instant::now();
            let learned = learn_trajectory(&seq, LearnParams::new(1.0).with_validity(mode))?;
            rows.push(ScalingRow {
                scene: name,
                examples: seq.len(),
                validity: label.to_owned(),
                learn_time_s: t.elapsed().as_secs_f64(),
                sets: learned.sets().len(),
            });
        }
        bar.inc(1);
    }
    Ok(rows)
}
