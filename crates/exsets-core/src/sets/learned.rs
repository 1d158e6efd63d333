//! Learning entry points and the learned sets with their adjacency graph.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::constants::{CONSTANT_SLACK_OF_EPSILON, FigureRanges};
use super::error::SetError;
use super::example_set::{ExampleSet, RegionBuilder};
use super::mesh::ExampleMesh;
use super::params::{LearnParams, ValidLearnParams};
use super::problem::{Candidate, Problem};
use super::{trajectory, unordered};
use crate::example::ExampleSeq;

/// Example sets learned from one example sequence, with their adjacency graph.
///
/// Set indices are positions in [`LearnedSets::sets`]; member indices are positions in the
/// example sequence the sets were learned from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LearnedSets {
    pub(super) params: LearnParams,
    examples: usize,
    pub(super) sets: Vec<ExampleSet>,
    adjacency: Vec<Vec<usize>>,
    diagnostics: LearnDiagnostics,
}

/// What happened during learning, for callers who get fewer sets than they hoped.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct LearnDiagnostics {
    /// Seeds tried.
    pub seeds: usize,
    /// Seeds around which no interval with a non-empty interior had `E_I < ε`.
    pub seeds_without_set: usize,
    /// Sets removed because they were a subset of (or equal to) another.
    pub subsets_removed: usize,
    /// Examples left out of learning because an earlier example has the same parameter
    /// (within 1e-9 of the diagonal of the parameters' bounding box) and an appearance within
    /// `ε` of theirs: a figure that pauses repeats its parameter. Examples at one parameter
    /// whose appearances differ by more are all kept, and never share a set.
    #[serde(default)]
    pub duplicates_merged: usize,
}

/// Learns example sets by growing them along the trajectory (paper §3).
///
/// `examples` must be in observation order. A trajectory on which no set can be formed gives
/// an empty result whose [`LearnedSets::diagnostics`] say why, not an error.
///
/// Repeated parameters are data, not an error: see [`LearnDiagnostics::duplicates_merged`].
///
/// # Errors
/// Invalid parameters, fewer than `d + 2` examples.
pub fn learn_trajectory(
    examples: &ExampleSeq,
    params: LearnParams,
) -> Result<LearnedSets, SetError> {
    learn_with(examples, params, |problem, params, seed| {
        trajectory::grow_seed(problem, params, seed, problem.len())
    })
}

/// Learns example sets from examples in no particular order: each seed grows by the nearest
/// neighbours in appearance space (paper §3).
///
/// # Errors
/// As [`learn_trajectory`].
pub fn learn_unordered(
    examples: &ExampleSeq,
    params: LearnParams,
) -> Result<LearnedSets, SetError> {
    learn_with(examples, params, unordered::grow_seed)
}

/// Checks, grows every seed in parallel with `grow` (results in seed order, so identical
/// whatever the thread count) and assembles the sets.
fn learn_with(
    examples: &ExampleSeq,
    params: LearnParams,
    grow: impl Fn(&Problem, &ValidLearnParams, usize) -> Result<Option<Candidate>, SetError> + Sync,
) -> Result<LearnedSets, SetError> {
    let params = params.validate()?;
    let full = prepare(examples, &params)?;
    let same = merge_duplicates(&full, params.params().epsilon);
    let problem = match &same {
        Some(kept) => full.subset(kept),
        None => full,
    };
    let seeds = params.seed_indices(problem.len());
    let grown: Vec<Option<Candidate>> = seeds
        .par_iter()
        .map(|&seed| grow(&problem, &params, seed))
        .collect::<Result<_, _>>()?;
    let learned = LearnedSets::from_candidates(&problem, &params, seeds.len(), grown)?;
    Ok(match same {
        Some(kept) => learned.renumbered(&kept, examples.len()),
        None => learned,
    })
}

/// Merges repeated parameters — a figure that pauses gives them — into the first example at
/// that parameter: an example within [`crate::example::SAME_PARAM_RELATIVE`] of an earlier
/// kept one whose appearance lies within `epsilon` of it adds nothing and is left out of
/// learning (it is answered as its representative is). One whose appearance differs by more
/// is the paper's "same parameter, two appearances" and stays: the set criterion keeps the
/// two apart, since no network reproduces both. Returns the examples learning sees, ascending; `None` when
/// nothing merges.
fn merge_duplicates(problem: &Problem, epsilon: f64) -> Option<Vec<usize>> {
    let tol = crate::example::same_param_distance(problem.param_diagonal());
    let pairs = problem.near_pairs(tol);
    if pairs.is_empty() {
        return None;
    }
    let n = problem.len();
    let mut kept = vec![true; n];
    // Pairs are ascending by their later example: each example looks back at the earlier
    // ones it repeats, once those are settled.
    let mut by_later = pairs;
    by_later.sort_unstable_by_key(|&(i, j)| (j, i));
    for (i, j) in by_later {
        if kept[j]
            && kept[i]
            && problem.distance(problem.appearance(i), problem.appearance(j)) < epsilon
        {
            kept[j] = false;
        }
    }
    let kept: Vec<usize> = (0..n).filter(|&i| kept[i]).collect();
    (kept.len() < n).then_some(kept)
}

pub(crate) fn prepare(
    examples: &ExampleSeq,
    params: &ValidLearnParams,
) -> Result<Problem, SetError> {
    if examples.param_dim() > LearnParams::MAX_PARAM_DIM {
        return Err(SetError::ParamDimension {
            found: examples.param_dim(),
            max: LearnParams::MAX_PARAM_DIM,
        });
    }
    let problem = Problem::new(examples);
    let needed = problem.dim() + 2;
    if problem.len() < needed {
        return Err(SetError::TooFewExamples {
            needed,
            found: problem.len(),
        });
    }
    if params.params().max_seed_len < needed {
        return Err(SetError::MaxSeedLen {
            min: needed,
            found: params.params().max_seed_len,
        });
    }
    Ok(problem)
}

impl LearnedSets {
    pub(crate) fn from_candidates(
        problem: &Problem,
        params: &ValidLearnParams,
        seeds: usize,
        grown: Vec<Option<Candidate>>,
    ) -> Result<Self, SetError> {
        let seeds_without_set = grown.iter().filter(|c| c.is_none()).count();
        let validated = params.params().validity.is_validated();
        let mesh = if validated && ExampleMesh::supports(problem.dim()) && problem.len() > 0 {
            Some(ExampleMesh::new(problem)?)
        } else {
            None
        };
        // What the figure keeps across its examples, which validated regions check.
        let figure = mesh.is_some().then(|| {
            FigureRanges::new(problem, CONSTANT_SLACK_OF_EPSILON * params.params().epsilon)
        });
        let build = RegionBuilder {
            params,
            median_step: problem.median_step(),
            mesh: mesh.as_ref(),
            figure: figure.as_ref(),
        };
        let mut all: Vec<Candidate> = grown.into_iter().flatten().collect();
        for c in &mut all {
            c.members.sort_unstable();
        }
        let before = all.len();
        // Subsets are dropped before their regions are built: a region depends only on its own
        // set, and growing one (validated regions) costs far more than the test.
        let keep = subset_free(&all);
        let sets: Vec<ExampleSet> = all
            .into_par_iter()
            .zip(keep)
            .filter_map(|(c, k)| k.then_some(c))
            .map(|c| ExampleSet::from_candidate(problem, c, &build))
            .collect::<Result<_, _>>()?;
        let adjacency = adjacency(problem, &sets, params.params().epsilon);
        Ok(Self {
            params: params.params().clone(),
            examples: problem.len(),
            diagnostics: LearnDiagnostics {
                seeds,
                seeds_without_set,
                subsets_removed: before - sets.len(),
                duplicates_merged: 0,
            },
            sets,
            adjacency,
        })
    }

    /// The sets learned on the examples `kept` of a sequence of `examples`, their indices
    /// turned into the sequence's; the others were left out as repeats.
    fn renumbered(mut self, kept: &[usize], examples: usize) -> Self {
        for set in &mut self.sets {
            set.renumber(kept);
        }
        self.examples = examples;
        self.diagnostics.duplicates_merged = examples - kept.len();
        self
    }

    /// The sets.
    #[must_use]
    pub fn sets(&self) -> &[ExampleSet] {
        &self.sets
    }

    /// The settings the sets were learned with.
    #[must_use]
    pub fn params(&self) -> &LearnParams {
        &self.params
    }

    /// Number of examples the sets were learned from.
    #[must_use]
    pub fn example_count(&self) -> usize {
        self.examples
    }

    /// The sets adjacent to set `i`, ascending: two sets are adjacent when at least one hull
    /// member of each are closer than `ε` in appearance (paper §4), or — beyond the paper —
    /// when they share a member: both sets reproduce a shared example within `ε` at its
    /// parameter, so a transition there is seamless, and sets grown along one trajectory
    /// overlap far more often than their hull members happen to be `ε`-close. Regions grown
    /// over all examples ([`crate::RegionRule::Validated`]) count every example of theirs as
    /// shared in this sense ([`ExampleSet::region_examples`]). Empty for an index out of
    /// range.
    #[must_use]
    pub fn adjacent(&self, i: usize) -> &[usize] {
        self.adjacency.get(i).map_or(&[], Vec::as_slice)
    }

    /// How many adjacency lists there are: one per set, in sets learned here (a file may
    /// say otherwise, which `SetModel::new` refuses).
    pub(crate) fn adjacency_lists(&self) -> usize {
        self.adjacency.len()
    }

    /// What happened during learning.
    #[must_use]
    pub fn diagnostics(&self) -> &LearnDiagnostics {
        &self.diagnostics
    }
}

/// Which sets to keep (members ascending in each): not those that are a proper subset of
/// another, nor repeats of an equal set (the first is kept).
fn subset_free(sets: &[Candidate]) -> Vec<bool> {
    // A set can only be a subset of a set that holds its first member: look only there.
    let holding = sets_holding(sets, |c: &Candidate| c.members.as_slice());
    (0..sets.len())
        .map(|i| {
            let mine = &sets[i].members;
            let Some(&first) = mine.first() else {
                return true;
            };
            !holding[first].iter().any(|&j| {
                let other = &sets[j].members;
                j != i && is_subset(mine, other) && (other.len() > mine.len() || j < i)
            })
        })
        .collect()
}

/// Whether the ascending `a` is a subset of (or equal to) the ascending `b`.
fn is_subset(a: &[usize], b: &[usize]) -> bool {
    if a.len() > b.len() {
        return false;
    }
    let mut theirs = b.iter().peekable();
    a.iter().all(|m| {
        while theirs.next_if(|&&t| t < *m).is_some() {}
        theirs.next_if_eq(&m).is_some()
    })
}

/// Per example, the sets whose `list` holds it, ascending.
fn sets_holding<T>(sets: &[T], list: impl Fn(&T) -> &[usize]) -> Vec<Vec<usize>> {
    let n = sets
        .iter()
        .flat_map(|s| list(s).iter().copied())
        .max()
        .map_or(0, |m| m + 1);
    let mut holding = vec![Vec::new(); n];
    for (k, set) in sets.iter().enumerate() {
        for &m in list(set) {
            holding[m].push(k);
        }
    }
    holding
}

/// The adjacency of [`LearnedSets::adjacent`]. Linear in the examples rather than quadratic
/// in the sets: shared examples come from the sets covering each example, and ε-close hull
/// members from a sweep over them sorted along the appearance coordinate of largest spread
/// (a coordinate difference bounds the distance, so the sweep misses no pair).
fn adjacency(problem: &Problem, sets: &[ExampleSet], epsilon: f64) -> Vec<Vec<usize>> {
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for holders in sets_holding(sets, ExampleSet::covered) {
        for (a, &i) in holders.iter().enumerate() {
            pairs.extend(holders[a + 1..].iter().map(|&j| (i, j)));
        }
    }
    // Hull members of every set, as (example, set).
    let mut hull: Vec<(usize, usize)> = sets
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.hull_members().iter().map(move |&m| (m, k)))
        .collect();
    if !hull.is_empty() && problem.width() > 0 {
        let spread = |c: usize| {
            let (lo, hi) =
                hull.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(m, _)| {
                        let v = problem.appearance(m)[c];
                        (lo.min(v), hi.max(v))
                    });
            hi - lo
        };
        let axis = (0..problem.width())
            .max_by(|&a, &b| spread(a).total_cmp(&spread(b)))
            .unwrap_or(0);
        let key = |m: usize| problem.appearance(m)[axis];
        hull.sort_by(|a, b| key(a.0).total_cmp(&key(b.0)).then(a.cmp(b)));
        // The sets of each example, in that order: an example's distances are computed once,
        // not once per set holding it.
        let mut groups: Vec<(usize, &[(usize, usize)])> = Vec::new();
        for run in hull.chunk_by(|a, b| a.0 == b.0) {
            groups.push((run[0].0, run));
        }
        // distance = ‖a − b‖₂ · norm_scale ≥ |a_axis − b_axis| · norm_scale.
        let window = epsilon / problem.distance(&[1.0], &[0.0]).max(f64::MIN_POSITIVE);
        let close = |a: usize, b: usize| {
            problem.is_within(problem.appearance(a), problem.appearance(b), epsilon)
        };
        let cross = |x: usize| {
            let (a, sets_a) = groups[x];
            let mut found = Vec::new();
            let mut both = |sets_b: &[(usize, usize)]| {
                for &(_, i) in sets_a {
                    for &(_, j) in sets_b {
                        if i != j {
                            found.push((i.min(j), i.max(j)));
                        }
                    }
                }
            };
            if close(a, a) {
                both(sets_a);
            }
            for &(b, sets_b) in &groups[x + 1..] {
                if key(b) - key(a) >= window {
                    break;
                }
                if close(a, b) {
                    both(sets_b);
                }
            }
            found
        };
        let found: Vec<Vec<(usize, usize)>> =
            (0..groups.len()).into_par_iter().map(cross).collect();
        pairs.extend(found.into_iter().flatten());
    }
    pairs.sort_unstable();
    pairs.dedup();
    let mut adjacent = vec![Vec::new(); sets.len()];
    for (i, j) in pairs {
        adjacent[i].push(j);
        adjacent[j].push(i);
    }
    for a in &mut adjacent {
        a.sort_unstable();
    }
    adjacent
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::Rbf;
    use crate::sets::{RegionRule, Seeds};
    use crate::testutil::{toy_examples, toy_shape, walk};

    /// The paper-faithful settings.
    fn params(epsilon: f64) -> LearnParams {
        LearnParams::new(epsilon)
            .with_seeds(Seeds::Every(10))
            .with_validity(RegionRule::ConvexHull)
    }

    #[test]
    fn a_smooth_region_forms_one_set() {
        let examples = toy_examples(&walk(200, 0.4, 1), 100.0);
        let learned = learn_trajectory(&examples, params(0.5)).unwrap();
        assert_eq!(learned.sets().len(), 1, "{:?}", learned.diagnostics());
        assert_eq!(learned.sets()[0].members().len(), 200);
        assert!(learned.sets()[0].interior_error() < 0.5);
        let report = learned.report(&examples, 64);
        assert_eq!(report.covered_examples, 200);
        assert!(report.used_examples < 40, "{report:?}");
        assert!(report.area_fraction.unwrap() > 0.99);
    }

    fn straddles(examples: &ExampleSeq, set: &ExampleSet) -> bool {
        let side = |i: usize| examples.examples()[i].param[0] >= 5.0;
        set.members()
            .iter()
            .any(|&i| side(i) != side(set.members()[0]))
    }

    #[test]
    fn no_set_with_a_real_interior_straddles_a_discontinuity() {
        let examples = toy_examples(&walk(400, 0.4, 2), 5.0);
        let learned = learn_trajectory(&examples, params(0.05)).unwrap();
        assert!(learned.sets().len() >= 2);
        // A thin sliver of a few nearly collinear examples can pass the paper's criterion
        // across the jump (its one interior member sits between two hull members of its own
        // side); anything with a real interior cannot.
        for set in learned.sets().iter().filter(|s| s.members().len() > 8) {
            assert!(
                !straddles(&examples, set),
                "set {:?} straddles",
                set.members()
            );
        }
        let big = learned
            .sets()
            .iter()
            .filter(|s| s.members().len() > 8)
            .count();
        assert!(big >= 2, "{big} sets with more than 8 members");
    }

    #[test]
    fn every_interior_member_is_within_epsilon() {
        let examples = toy_examples(&walk(300, 0.5, 3), 5.0);
        let epsilon = 0.05;
        let learned = learn_trajectory(&examples, params(epsilon)).unwrap();
        let ex = examples.examples();
        for set in learned.sets() {
            let centres: Vec<&[f64]> = set
                .hull_members()
                .iter()
                .map(|&i| ex[i].param.as_slice())
                .collect();
            let values: Vec<Vec<f64>> = set
                .hull_members()
                .iter()
                .map(|&i| ex[i].shape_flat())
                .collect();
            let net = Rbf::fit(&learned.params().rbf, &centres, &values).unwrap();
            for &m in set.members() {
                let y = net.eval(&ex[m].param).unwrap();
                let err = (y
                    .iter()
                    .zip(ex[m].shape_flat())
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    / 8.0)
                    .sqrt();
                assert!(err < epsilon, "member {m}: {err}");
            }
        }
    }

    #[test]
    fn learning_is_deterministic_whatever_the_thread_count() {
        let examples = toy_examples(&walk(300, 0.5, 4), 5.0);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| learn_trajectory(&examples, params(0.05)).unwrap())
        };
        let members = |l: &LearnedSets| -> Vec<Vec<usize>> {
            l.sets().iter().map(|s| s.members().to_vec()).collect()
        };
        let (a, b) = (run(1), run(2));
        assert_eq!(members(&a), members(&b));
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
    }

    #[test]
    fn subsets_and_repeats_are_removed() {
        let examples = toy_examples(&walk(200, 0.4, 1), 100.0);
        // Many seeds grow to the same set: only one copy survives.
        let learned = learn_trajectory(&examples, params(0.5)).unwrap();
        assert_eq!(learned.diagnostics().seeds, 20);
        assert_eq!(learned.diagnostics().subsets_removed, 19);
    }

    #[test]
    fn sets_across_a_boundary_are_not_adjacent_but_neighbours_on_one_side_are() {
        let examples = toy_examples(&walk(400, 0.4, 2), 5.0);
        let learned = learn_trajectory(&examples, params(0.3)).unwrap();
        let side = |s: &ExampleSet| examples.examples()[s.members()[0]].param[0] >= 5.0;
        let mut same_side_edges = 0;
        for (i, a) in learned.sets().iter().enumerate() {
            for &j in learned.adjacent(i) {
                let b = &learned.sets()[j];
                if !straddles(&examples, a) && !straddles(&examples, b) {
                    assert_eq!(side(a), side(b), "sets {i} and {j}");
                    same_side_edges += 1;
                }
                assert!(learned.adjacent(j).contains(&i));
            }
        }
        assert!(same_side_edges > 0);
    }

    #[test]
    fn support_regions_follow_the_examples() {
        let examples = toy_examples(&walk(200, 0.4, 1), 100.0);
        let hull = learn_trajectory(&examples, params(0.5)).unwrap();
        let support = learn_trajectory(
            &examples,
            params(0.5).with_validity(RegionRule::Support { max_edge: 1.5 }),
        )
        .unwrap();
        let area = |l: &LearnedSets| l.report(&examples, 64).area_fraction.unwrap();
        assert!(area(&support) < area(&hull));
        let relative = learn_trajectory(
            &examples,
            params(0.5).with_validity(RegionRule::SupportRelative {
                step_multiple: 3.75,
            }),
        )
        .unwrap();
        // The walk's steps are 0.4 long: 3.75 steps is the same 1.5 bound.
        assert_eq!(area(&relative), area(&support));
        for (i, set) in support.sets().iter().enumerate() {
            for &m in set.members() {
                assert!(
                    set.region().contains(&examples.examples()[m].param),
                    "set {i} member {m}"
                );
            }
        }
    }

    #[test]
    fn unordered_growing_separates_the_two_sides() {
        let mut params_list = walk(300, 0.5, 5);
        // Shuffle deterministically: the order carries no information.
        let mut rng = crate::rng::SplitMix64::new(9);
        for i in (1..params_list.len()).rev() {
            let j = (rng.uniform() * (i + 1) as f64) as usize;
            params_list.swap(i, j.min(i));
        }
        let examples = toy_examples(&params_list, 5.0);
        let learned = learn_unordered(&examples, params(0.05)).unwrap();
        assert!(!learned.sets().is_empty());
        for set in learned.sets() {
            let sides: Vec<bool> = set
                .members()
                .iter()
                .map(|&i| examples.examples()[i].param[0] >= 5.0)
                .collect();
            assert!(sides.iter().all(|&s| s == sides[0]));
        }
        let biggest = learned
            .sets()
            .iter()
            .map(|s| s.members().len())
            .max()
            .unwrap();
        assert!(biggest > 50, "biggest set {biggest}");
    }

    #[test]
    fn bad_input_is_reported() {
        let examples = toy_examples(&walk(3, 0.5, 1), 5.0);
        assert_eq!(
            learn_trajectory(&examples, params(0.05)).unwrap_err(),
            SetError::TooFewExamples {
                needed: 4,
                found: 3
            }
        );
        let examples = toy_examples(&walk(20, 0.5, 1), 5.0);
        assert_eq!(
            learn_trajectory(&examples, params(-1.0)).unwrap_err(),
            SetError::Epsilon(-1.0)
        );
        // Parameters of more components than learning takes, refused before any work, by
        // every learner.
        let wide = |dim: usize| {
            let examples: Vec<crate::Example> = (0..40)
                .map(|i| {
                    let param: Vec<f64> = (0..dim).map(|k| ((i * (k + 3)) % 17) as f64).collect();
                    crate::Example::new(param, vec![glam::DVec2::new(i as f64, 0.0); 3])
                })
                .collect();
            ExampleSeq::new(examples).unwrap()
        };
        let too_wide = SetError::ParamDimension {
            found: LearnParams::MAX_PARAM_DIM + 1,
            max: LearnParams::MAX_PARAM_DIM,
        };
        let examples = wide(LearnParams::MAX_PARAM_DIM + 1);
        assert_eq!(
            learn_trajectory(&examples, params(1.0)).unwrap_err(),
            too_wide
        );
        assert_eq!(
            learn_unordered(&examples, params(1.0)).unwrap_err(),
            too_wide
        );
        let mut incremental = crate::sets::Learner::new(params(1.0)).unwrap();
        assert_eq!(
            incremental.push(&examples.examples()[0]).unwrap_err(),
            too_wide
        );
        let examples = wide(LearnParams::MAX_PARAM_DIM);
        assert!(!matches!(
            learn_trajectory(&examples, params(1.0)),
            Err(SetError::ParamDimension { .. })
        ));
    }

    #[test]
    fn repeated_parameters_are_merged_or_kept_apart() {
        // A pause: examples 40..44 repeat example 39 exactly, and 70 repeats 20 to within
        // rounding. Learning merges them and answers as before.
        let mut pts = walk(120, 0.4, 3);
        for k in 40..44 {
            pts[k] = pts[39];
        }
        pts[70] = [pts[20][0] + 1e-12, pts[20][1]];
        let paused = toy_examples(&pts, 100.0);
        let learned = learn_trajectory(&paused, params(0.1)).unwrap();
        assert_eq!(learned.diagnostics().duplicates_merged, 5);
        assert_eq!(learned.example_count(), 120);
        let merged = [40, 41, 42, 43, 70];
        for set in learned.sets() {
            for list in [set.members(), set.hull_members(), set.region_examples()] {
                assert!(list.iter().all(|m| !merged.contains(m)), "{list:?}");
                assert!(list.windows(2).all(|w| w[0] < w[1]) && list.iter().all(|&m| m < 120));
            }
        }
        let model = crate::SetModel::new(&paused, &learned).unwrap();
        let out = crate::Synthesizer::synthesize(&model, &pts[41]).unwrap();
        assert!(!out.clamped);
        // The same parameter, two appearances: example 60 gets the mirrored figure at
        // example 10's parameter. Both stay; no set holds both.
        let mut examples: Vec<crate::Example> =
            toy_examples(&walk(120, 0.4, 3), 100.0).examples().to_vec();
        examples[60] = crate::Example::new(
            examples[10].param.clone(),
            toy_shape([examples[10].param[0], examples[10].param[1]], -100.0),
        );
        let two = ExampleSeq::new(examples).unwrap();
        let learned = learn_trajectory(&two, params(0.1)).unwrap();
        assert_eq!(learned.diagnostics().duplicates_merged, 0);
        for set in learned.sets() {
            let m = set.members();
            assert!(!(m.contains(&10) && m.contains(&60)), "{m:?}");
        }
    }

    #[test]
    fn an_impossible_trajectory_gives_an_empty_result_with_a_diagnostic() {
        // Every other example is mirrored: nothing interpolates within a tiny epsilon.
        let pts = walk(60, 0.5, 6);
        let examples = ExampleSeq::new(
            pts.iter()
                .enumerate()
                .map(|(i, &x)| {
                    crate::Example::new(
                        x.to_vec(),
                        toy_shape(x, if i % 2 == 0 { 100.0 } else { -100.0 }),
                    )
                })
                .collect(),
        )
        .unwrap();
        let learned = learn_trajectory(&examples, params(1e-3)).unwrap();
        assert!(learned.sets().is_empty());
        assert_eq!(
            learned.diagnostics().seeds_without_set,
            learned.diagnostics().seeds
        );
    }
}
