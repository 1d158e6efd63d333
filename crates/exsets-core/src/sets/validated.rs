//! Validated regions ([`ValidityMode::Validated`](super::ValidityMode::Validated)): the
//! simplices (triangles in 2-D, tetrahedra in 3-D) of all examples on which a set's network
//! holds.

use super::error::SetError;
use super::mesh::ExampleMesh;
use super::problem::Problem;
use crate::rbf::RbfParams;

/// A set's validated region before it becomes a [`crate::SupportRegion`]: the examples it
/// admitted (its network's centres) and its simplices over them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Validated {
    /// Example indices, ascending: the members and every example admitted (the region's
    /// points).
    pub(crate) examples: Vec<usize>,
    /// Vertices per simplex (3 or 4).
    pub(crate) arity: usize,
    /// Kept simplices, flat (`arity` indices into `examples` each).
    pub(crate) simplices: Vec<usize>,
    /// The examples the set interpolates from, ascending: its hull members and the admitted
    /// examples.
    pub(crate) centres: Vec<usize>,
}

/// Most examples a validated region admits beyond the set's members: bounds each set's
/// network (its centres: the set's hull members and the admitted examples) and so the cost of
/// fitting it and of a query.
pub(crate) const MAX_ADMITTED: usize = 96;

/// Grows the region of a set across the examples' triangulation by online cross-validation —
/// the paper's `E_E(s, p) < ε` test, on examples of any set and any pass of the trajectory.
/// In rounds: every example sharing a simplex with a newly admitted one (at first, with a
/// member) is predicted by the set's network, and joins when the prediction is within
/// `epsilon` of its appearance; then the network is refitted on the set's hull members and all
/// examples admitted so far. Growth stops when a round admits nothing or [`MAX_ADMITTED`] are
/// in (the best predicted first). The region is the simplices whose vertices are all members
/// or admitted, plus the members; the set then interpolates from its hull members and the
/// admitted examples.
///
/// An example on the other side of an appearance discontinuity is predicted far off and never
/// joins, so no kept simplex straddles the discontinuity.
///
/// # Errors
/// [`SetError::Rbf`] when the network cannot be evaluated.
pub(crate) fn grow(
    problem: &Problem,
    mesh: &ExampleMesh,
    rbf: &RbfParams,
    members: &[usize],
    hull_members: &[usize],
    epsilon: f64,
) -> Result<Validated, SetError> {
    let n = problem.len();
    let mut inside = vec![false; n];
    for &m in members {
        inside[m] = true;
    }
    let fit = |centres: &[usize]| problem.fit(rbf, centres);
    let mut centres: Vec<usize> = hull_members.to_vec();
    let mut net = fit(&centres)?;
    let mut scratch = vec![0.0; problem.width()];
    let mut fresh: Vec<usize> = members.to_vec();
    let mut proposed = vec![usize::MAX; n];
    let mut admitted = 0;
    let mut round = 0;
    while !fresh.is_empty() && admitted < MAX_ADMITTED {
        let mut frontier = Vec::new();
        for &m in &fresh {
            for &t in mesh.incident(m) {
                for &v in mesh.simplex(t) {
                    if !inside[v] && proposed[v] != round {
                        proposed[v] = round;
                        frontier.push(v);
                    }
                }
            }
        }
        frontier.sort_unstable();
        let mut passed = Vec::new();
        for v in frontier {
            net.eval_into(problem.param(v), &mut scratch)?;
            let e = problem.distance(&scratch, problem.appearance(v));
            if e < epsilon {
                passed.push((e, v));
            }
        }
        passed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        passed.truncate(MAX_ADMITTED - admitted);
        fresh = passed.iter().map(|&(_, v)| v).collect();
        if fresh.is_empty() {
            break;
        }
        let before = centres.len();
        centres.extend_from_slice(&fresh);
        match fit(&centres) {
            Ok(refit) => net = refit,
            Err(_) => {
                // The new centres do not determine a network: keep the last one and its region.
                centres.truncate(before);
                break;
            }
        }
        for &v in &fresh {
            inside[v] = true;
        }
        admitted += fresh.len();
        round += 1;
    }
    let centres = {
        centres.sort_unstable();
        centres
    };
    let within: Vec<usize> = (0..n).filter(|&i| inside[i]).collect();
    let mut candidates: Vec<usize> = within
        .iter()
        .flat_map(|&m| mesh.incident(m).iter().copied())
        .filter(|&t| mesh.simplex(t).iter().all(|&v| inside[v]))
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    // A simplex's inside is interpolated, not checked at any example: keep it only where the
    // network agrees within ε with the plain blend of its vertices at its centroid, so the
    // appearance is near-linear over it. A simplex spanning a gap over which appearance bends
    // (a far pass, a fold of the figure) is dropped; a small one between near examples always
    // passes.
    let mut kept = Vec::with_capacity(candidates.len());
    let mut centroid = vec![0.0; problem.dim()];
    let mut blend = vec![0.0; problem.width()];
    for t in candidates {
        let v = mesh.simplex(t);
        let share = 1.0 / v.len() as f64;
        for (k, c) in centroid.iter_mut().enumerate() {
            *c = v.iter().map(|&i| problem.param(i)[k]).sum::<f64>() * share;
        }
        for (k, b) in blend.iter_mut().enumerate() {
            *b = v.iter().map(|&i| problem.appearance(i)[k]).sum::<f64>() * share;
        }
        net.eval_into(&centroid, &mut scratch)?;
        if problem.distance(&scratch, &blend) < epsilon {
            kept.push(t);
        }
    }
    let examples = within;
    let mut local = vec![usize::MAX; n];
    for (k, &i) in examples.iter().enumerate() {
        local[i] = k;
    }
    let simplices = kept
        .iter()
        .flat_map(|&t| mesh.simplex(t).iter().map(|&i| local[i]))
        .collect();
    Ok(Validated {
        examples,
        arity: mesh.arity(),
        simplices,
        centres,
    })
}

#[cfg(test)]
mod tests {
    use crate::select::Synthesizer;
    use crate::sets::{LearnParams, Seeds, ValidityMode, learn_trajectory};
    use crate::testutil::{toy_examples, toy_shape, two_blocks};
    use crate::{Region, SetModel};

    /// Two passes of a serpentine a long way apart, three rows each.
    fn two_passes() -> Vec<[f64; 2]> {
        let mut params = Vec::new();
        for (row, y) in [1.0, 1.5, 2.0, 6.0, 6.5, 7.0].into_iter().enumerate() {
            for i in 0..=40 {
                let i = if row % 2 == 0 { i } else { 40 - i };
                params.push([0.5 + 0.2 * f64::from(i), y]);
            }
        }
        params
    }

    #[test]
    fn a_region_reaches_across_passes_where_the_examples_confirm_it() {
        let params = two_passes();
        let examples = toy_examples(&params, 100.0);
        let learn = |validity| {
            let p = LearnParams::new(0.3)
                .with_seeds(Seeds::Count(4))
                .with_validity(validity);
            let learned = learn_trajectory(&examples, p).unwrap();
            SetModel::new(&examples, &learned).unwrap()
        };
        // Midway between the two passes: no example within 2 units.
        let q = [4.5, 4.0];
        let support = learn(ValidityMode::SupportRelative { step_multiple: 4.0 });
        assert!(support.synthesize(&q).unwrap().clamped);
        let validated = learn(ValidityMode::Validated);
        let out = validated.synthesize(&q).unwrap();
        assert!(!out.clamped, "clamped by {}", out.clamp_distance);
        let truth = toy_shape(q, 100.0);
        let worst = out
            .shape
            .iter()
            .zip(&truth)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f64::max);
        assert!(worst < 0.3, "{worst}");
    }

    /// A figure over a 3-D parameter: the toy figure at `(x₀, x₁)`, shifted and stretched with
    /// `x₂`, mirrored for `x₀ ≥ split`.
    fn toy_examples_3d(params: &[[f64; 3]], split: f64) -> crate::ExampleSeq {
        let examples = params
            .iter()
            .map(|&[a, b, c]| {
                let shape = toy_shape([a, b], split)
                    .into_iter()
                    .map(|p| glam::DVec2::new(p.x + 0.5 * c, p.y * (1.0 + 0.05 * c)))
                    .collect();
                crate::Example::new(vec![a, b, c], shape)
            })
            .collect();
        crate::ExampleSeq::new(examples).unwrap()
    }

    /// A serpentine over two layers of rows a long way apart in `x₂`.
    fn two_layers() -> Vec<[f64; 3]> {
        let mut params = Vec::new();
        for (layer, z) in [0.0, 4.0].into_iter().enumerate() {
            for (row, y) in [1.0, 2.0, 3.0, 4.0].into_iter().enumerate() {
                for i in 0..=16 {
                    let i = if (row + layer) % 2 == 0 { i } else { 16 - i };
                    params.push([0.5 + 0.5 * f64::from(i), y, z]);
                }
            }
        }
        params
    }

    #[test]
    fn a_3d_region_is_made_of_tetrahedra_and_reaches_between_layers() {
        let params = two_layers();
        let examples = toy_examples_3d(&params, 100.0);
        let learned = learn_trajectory(
            &examples,
            LearnParams::new(0.3)
                .with_seeds(Seeds::Count(4))
                .with_validity(ValidityMode::Validated),
        )
        .unwrap();
        let Region::Support(region) = learned.sets()[0].region() else {
            panic!("a validated region is a support region");
        };
        assert!(!region.tetrahedra().is_empty() && region.volume().unwrap() > 0.0);
        assert!(region.hull().is_none(), "not the convex-hull fallback");
        let model = SetModel::new(&examples, &learned).unwrap();
        // Between the layers, over the rows: no example within 2 units.
        let q = [4.0, 2.5, 2.0];
        let out = model.synthesize(&q).unwrap();
        assert!(!out.clamped, "clamped by {}", out.clamp_distance);
        let truth = toy_examples_3d(&[q], 100.0).examples()[0].shape.clone();
        let worst = out
            .shape
            .iter()
            .zip(&truth)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f64::max);
        assert!(worst < 0.3, "{worst}");
        // Outside the examples' extent it clamps.
        assert!(model.synthesize(&[4.0, 2.5, 9.0]).unwrap().clamped);
        // The region survives a round trip through serde.
        let json = serde_json::to_string(&learned).unwrap();
        let back: crate::LearnedSets = serde_json::from_str(&json).unwrap();
        let Region::Support(again) = back.sets()[0].region() else {
            panic!("the variant is kept");
        };
        assert_eq!(again.tetrahedra(), region.tetrahedra());
    }

    #[test]
    fn a_3d_region_stops_at_an_appearance_switch() {
        // The figure mirrors at x₀ = 4.2: no region may hold examples of both sides.
        let params = two_layers();
        let examples = toy_examples_3d(&params, 4.2);
        let learned = learn_trajectory(
            &examples,
            LearnParams::new(0.5).with_validity(ValidityMode::Validated),
        )
        .unwrap();
        for (s, set) in learned.sets().iter().enumerate() {
            let side = |i: usize| params[i][0] >= 4.2;
            let first = side(set.region_examples()[0]);
            assert!(
                set.region_examples().iter().all(|&i| side(i) == first),
                "set {s} straddles the switch"
            );
        }
    }

    #[test]
    fn no_region_takes_in_an_example_of_the_other_appearance() {
        // Two blocks overlapping in x₀ ∈ [4.25, 6] with mirrored figures: the same parameter,
        // two appearances.
        let examples = two_blocks();
        let learned = learn_trajectory(
            &examples,
            LearnParams::new(0.5)
                .with_seeds(Seeds::Count(2))
                .with_validity(ValidityMode::Validated),
        )
        .unwrap();
        assert_eq!(learned.sets().len(), 2);
        let model = SetModel::new(&examples, &learned).unwrap();
        let half = examples.len() / 2;
        for (s, set) in learned.sets().iter().enumerate() {
            let block_of = |i: usize| i < half;
            let block = block_of(set.members()[0]);
            assert!(
                set.members().iter().all(|&m| block_of(m) == block),
                "set {s}: {:?}",
                set.members()
            );
            assert!(
                set.region_examples().iter().all(|&i| block_of(i) == block),
                "set {s} admitted an example of the other block"
            );
            assert!(set.region_examples().len() >= set.members().len());
            let Region::Support(region) = set.region() else {
                panic!("a validated region is a support region");
            };
            assert_eq!(region.len(), set.region_examples().len());
            // Every region example is reproduced within ε by the set's network.
            for &i in set.region_examples() {
                let ex = &examples.examples()[i];
                let mut out = crate::Synthesis::with_sizes(model.shape_len(), 2);
                out.param_used.copy_from_slice(&ex.param);
                model.eval_set(s, &mut out).unwrap();
                let rms = (out
                    .shape
                    .iter()
                    .zip(&ex.shape)
                    .map(|(a, b)| a.distance_squared(*b))
                    .sum::<f64>()
                    / ex.shape.len() as f64)
                    .sqrt();
                assert!(rms < 0.5, "set {s}, example {i}: {rms}");
            }
        }
    }
}
