//! Checking sets against the examples they were learned from: the one check of a loaded
//! model, which keeps deserialized sets from indexing out of bounds or answering beyond `ε`.

use super::error::SelectError;
use crate::example::ExampleSeq;
use crate::rbf::Rbf;
use crate::rbf::query::QueryRbf;
use crate::region::{Region, SupportRegion, Tolerance, bbox_of, box_scale};
use crate::sets::LearnedSets;

/// A set's network answers from single-precision coefficients where rounding them moves no
/// output in the set's box by more than this fraction of the learning's error bound `ε`
/// ([`QueryRbf`]).
pub(super) const ROUNDING_OF_EPSILON: f64 = 1e-3;

/// Checks that set `s`'s network answers within `epsilon` at its own centres (`params`, whose
/// appearances are `values`; at most [`REPRODUCED_CENTRES`] of them, spread over the list),
/// as the method promises of a set: one that misses a centre by more was fitted with other
/// learning parameters than its sets were learned with (a file's `smoothing` of 1e300 with no
/// tail turns every contour into a point). Returns the largest miss.
pub(super) fn check_reproduces(
    net: &QueryRbf,
    params: &[&[f64]],
    values: &[Vec<f64>],
    epsilon: f64,
    s: usize,
) -> Result<f64, SelectError> {
    let mut worst = 0.0_f64;
    let mut out = vec![0.0; values.first().map_or(0, Vec::len)];
    let step = params.len().div_ceil(REPRODUCED_CENTRES).max(1);
    for (x, want) in params.iter().zip(values).step_by(step) {
        net.eval_into(x, &mut out)?;
        let rms = rms_over_points(&out, want);
        // NaN fails too.
        if rms.is_nan() || rms > epsilon {
            return Err(SelectError::SetInconsistent {
                set: s,
                field: "learned.params",
                problem: "do not give a network that answers within ε at the set's own \
                          examples: the sets were learned with other parameters",
            });
        }
        worst = worst.max(rms);
    }
    Ok(worst)
}

/// The members of a set that its network does not interpolate (not among `centres`, in any
/// order), at most [`WITNESSES`] of them spread over the list, each with its parameter and
/// the network's RMS error there: evidence for [`ErrorBound::estimate`] beyond the leave-outs.
pub(super) fn witnesses<'a>(
    net: &Rbf,
    examples: &'a ExampleSeq,
    members: &[usize],
    centres: &[usize],
) -> Result<Vec<(&'a [f64], f64)>, SelectError> {
    let mut sorted = centres.to_vec();
    sorted.sort_unstable();
    let others: Vec<usize> = members
        .iter()
        .copied()
        .filter(|m| sorted.binary_search(m).is_err())
        .collect();
    let step = others.len().div_ceil(WITNESSES).max(1);
    let mut out = vec![0.0; 2 * examples.shape_len()];
    let mut witnesses = Vec::with_capacity(others.len().min(WITNESSES));
    for &m in others.iter().step_by(step) {
        let ex = &examples.examples()[m];
        net.eval_into(&ex.param, &mut out)?;
        let want: &[f64] = bytemuck::cast_slice(ex.shape.as_slice());
        witnesses.push((ex.param.as_slice(), rms_over_points(&out, want)));
    }
    Ok(witnesses)
}

/// The RMS distance between two flat contours (`[x0, y0, x1, y1, …]`) over their points: the
/// unit of `ε`.
fn rms_over_points(a: &[f64], b: &[f64]) -> f64 {
    let squares: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    (squares / (a.len() / 2).max(1) as f64).sqrt()
}

/// Most members beyond its centres at which [`witnesses`] measures a set's network.
const WITNESSES: usize = 64;

/// How many of a set's centres [`check_reproduces`] evaluates: learning parameters that do
/// not match the sets miss them all.
const REPRODUCED_CENTRES: usize = 8;

/// Checks that every set of `learned` names only examples of `examples`, has their dimension,
/// and is adjacent only to sets that exist.
pub(super) fn check_sets(examples: &ExampleSeq, learned: &LearnedSets) -> Result<(), SelectError> {
    let (n, dim, sets) = (examples.len(), examples.param_dim(), learned.sets().len());
    let extent = Extent::of(examples);
    if learned.adjacency_lists() != sets {
        return Err(SelectError::SetInconsistent {
            // The first set without a list, or the last set where there are too many.
            set: learned.adjacency_lists().min(sets - 1),
            field: "adjacency",
            problem: "does not hold one list per set",
        });
    }
    for (s, set) in learned.sets().iter().enumerate() {
        if let Some(&index) = set
            .members()
            .iter()
            .chain(set.hull_members())
            .chain(set.region_examples())
            .chain(set.centres(learned.params().centres))
            .find(|&&m| m >= n)
        {
            return Err(SelectError::MemberIndex {
                set: s,
                index,
                examples: n,
            });
        }
        if let Some(found) = [set.region().dim(), set.median_param().len()]
            .into_iter()
            .chain(set.margin().map(SupportRegion::dim))
            .find(|&d| d != dim)
        {
            return Err(SelectError::SetDimension {
                set: s,
                expected: dim,
                found,
            });
        }
        if let Some(&adjacent) = learned.adjacent(s).iter().find(|&&a| a >= sets) {
            return Err(SelectError::AdjacentIndex {
                set: s,
                adjacent,
                sets,
            });
        }
        check_set_consistency(examples, learned, s, &extent)?;
    }
    Ok(())
}

/// A region's absolute tolerance may be at most this fraction of the examples' parameter
/// extent (learning uses `1e-9` of the region's own extent).
const MAX_TOLERANCE_OF_EXTENT: f64 = 1e-6;

/// The examples' parameter box, and the largest tolerance a region over them may have.
struct Extent {
    /// The lowest and highest value of each parameter component.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// [`MAX_TOLERANCE_OF_EXTENT`] of the parameters' extent, resolved as a relative
    /// [`Tolerance`] is (the bounding-box diagonal, or the largest magnitude when that is 0).
    max_tolerance: f64,
}

impl Extent {
    fn of(examples: &ExampleSeq) -> Self {
        let (lo, hi) = bbox_of(
            examples.param_dim(),
            examples.examples().iter().map(|e| e.param.as_slice()),
        );
        let (diag, max_abs) = box_scale(&lo, &hi);
        let max_tolerance = Tolerance::Relative(MAX_TOLERANCE_OF_EXTENT).resolve(diag, max_abs);
        Self {
            lo,
            hi,
            max_tolerance,
        }
    }

    /// Whether a region's tolerance is below the bound (NaN-proof: NaN is not).
    fn allows_tolerance(&self, tolerance: f64) -> bool {
        tolerance.partial_cmp(&self.max_tolerance) == Some(std::cmp::Ordering::Less)
    }

    /// Whether `p` lies in the parameter box, grown by the largest tolerance.
    fn holds(&self, p: &[f64]) -> bool {
        let t = self.max_tolerance;
        p.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .all(|(&v, (&l, &h))| v >= l - t && v <= h + t)
    }
}

/// What learning guarantees of set `s`, checked for sets that come from elsewhere (a file):
/// ascending lists without repeats, hull members among the members, centres among the
/// region's examples, a region built from exactly the points learning builds it from,
/// tolerances below the examples' bound ([`Extent`]), a margin only around a validated region
/// and inside the examples' box, a finite median, and an adjacency without self-loops that is
/// symmetric. Indices are known to be in range.
fn check_set_consistency(
    examples: &ExampleSeq,
    learned: &LearnedSets,
    s: usize,
    extent: &Extent,
) -> Result<(), SelectError> {
    let set = &learned.sets()[s];
    let bad = |field: &'static str, problem: &'static str| SelectError::SetInconsistent {
        set: s,
        field,
        problem,
    };
    let check_tolerance = |field: &'static str, tolerance: f64| {
        if extent.allows_tolerance(tolerance) {
            Ok(())
        } else {
            Err(bad(
                field,
                "is not below 1e-6 of the examples' parameter extent",
            ))
        }
    };
    let ascending = |list: &[usize]| list.windows(2).all(|w| w[0] < w[1]);
    let within =
        |part: &[usize], whole: &[usize]| part.iter().all(|m| whole.binary_search(m).is_ok());
    if set.members().is_empty() {
        return Err(bad("members", "is empty"));
    }
    for (field, list) in [
        ("members", set.members()),
        ("hull_members", set.hull_members()),
        ("region_examples", set.region_examples()),
        ("region_centres", set.region_centres()),
    ] {
        if !ascending(list) {
            return Err(bad(field, "is not ascending without repeats"));
        }
    }
    if set.hull_members().is_empty() || !within(set.hull_members(), set.members()) {
        return Err(bad("hull_members", "are not a non-empty subset of members"));
    }
    let validated = !set.region_examples().is_empty();
    if validated {
        if !within(set.members(), set.region_examples()) {
            return Err(bad("region_examples", "do not include every member"));
        }
        if !within(set.region_centres(), set.region_examples())
            || !within(set.hull_members(), set.region_centres())
        {
            return Err(bad(
                "region_centres",
                "are not hull members and region examples",
            ));
        }
    } else if !set.region_centres().is_empty() {
        return Err(bad("region_centres", "are given without region_examples"));
    }
    if let Some(margin) = set.margin() {
        if !validated {
            return Err(bad("margin", "is given without region_examples"));
        }
        // A margin lies in simplices of the examples: inside their bounding box.
        if !(0..margin.len())
            .filter_map(|k| margin.point(k))
            .all(|p| extent.holds(p))
        {
            return Err(bad(
                "margin",
                "has a point outside the examples' parameter bounds",
            ));
        }
        check_tolerance("margin.tolerance", margin.tolerance())?;
    }
    // The region's points are the parameters of the examples learning builds it from.
    let from = match set.region() {
        Region::ConvexHull(_) => set.hull_members(),
        Region::Support(_) if validated => set.region_examples(),
        Region::Support(_) => set.members(),
    };
    let region = set.region();
    let same_points = region.point_count() == from.len()
        && from
            .iter()
            .enumerate()
            .all(|(k, &i)| region.point(k) == examples.examples()[i].param.as_slice());
    if !same_points {
        return Err(bad(
            "region",
            "is not built from the parameters of the set's examples",
        ));
    }
    check_tolerance("region.tolerance", region.tolerance())?;
    if !set.median_param().iter().all(|v| v.is_finite()) {
        return Err(bad("median_param", "is not finite"));
    }
    if !(set.interior_error().is_finite() && set.interior_error() >= 0.0) {
        return Err(bad("interior_error", "is not a finite error ≥ 0"));
    }
    let adjacent = learned.adjacent(s);
    if !ascending(adjacent) || adjacent.contains(&s) {
        return Err(bad(
            "adjacency",
            "is not ascending, or names the set itself",
        ));
    }
    if adjacent
        .iter()
        .any(|&a| learned.adjacent(a).binary_search(&s).is_err())
    {
        return Err(bad("adjacency", "is not symmetric"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::model::tests::block_model;
    use super::*;
    use crate::SetModel;
    use crate::sets::{LearnParams, Seeds, SetError, learn_trajectory};
    use crate::testutil::two_blocks;

    #[test]
    fn a_model_needs_sets_and_its_own_examples() {
        let examples = two_blocks();
        let learned = learn_trajectory(&examples, LearnParams::new(1e-9)).unwrap();
        assert!(learned.sets().is_empty());
        assert_eq!(
            SetModel::new(&examples, &learned).unwrap_err(),
            SelectError::NoSets
        );
        let learned = learn_trajectory(&examples, LearnParams::new(0.5)).unwrap();
        let fewer = ExampleSeq::new(examples.examples()[..10].to_vec()).unwrap();
        assert!(matches!(
            SetModel::new(&fewer, &learned),
            Err(SelectError::ExampleCount { .. })
        ));
    }

    /// Regression (fuzz target `model_file`, `fuzz/regressions/model_file/`): deserialized sets
    /// naming examples, sets or dimensions that do not exist made `SetModel::new` index out of
    /// bounds (and a session over such a model, later).
    #[test]
    fn deserialized_sets_that_do_not_fit_the_examples_are_errors() {
        let (examples, model) = block_model();
        assert_eq!(model.set_count(), 2);
        let learned =
            learn_trajectory(&examples, LearnParams::new(0.5).with_seeds(Seeds::Count(2))).unwrap();
        let edited = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = serde_json::to_value(&learned).unwrap();
            edit(&mut v);
            let bad: LearnedSets = serde_json::from_value(v).unwrap();
            SetModel::new(&examples, &bad).unwrap_err()
        };
        let n = examples.len();
        assert_eq!(
            edited(&|v| v["sets"][1]["hull_members"][0] = n.into()),
            SelectError::MemberIndex {
                set: 1,
                index: n,
                examples: n
            }
        );
        assert_eq!(
            edited(&|v| v["sets"][0]["members"][2] = (n + 7).into()),
            SelectError::MemberIndex {
                set: 0,
                index: n + 7,
                examples: n
            }
        );
        assert_eq!(
            edited(&|v| v["adjacency"][1] = serde_json::json!([0, 2])),
            SelectError::AdjacentIndex {
                set: 1,
                adjacent: 2,
                sets: 2
            }
        );
        let err = edited(&|v| v["sets"][0]["median_param"] = serde_json::json!([1.0]));
        assert_eq!(
            err,
            SelectError::SetDimension {
                set: 0,
                expected: 2,
                found: 1
            }
        );
        assert_eq!(
            err.to_string(),
            "set 0 has dimension 1, the examples' parameters have 2"
        );
        // The stored learning parameters are checked as learning checks them.
        assert_eq!(
            edited(&|v| v["params"]["epsilon"] = (-1.0).into()),
            SelectError::Params(SetError::Epsilon(-1.0))
        );
        // A margin reaching past the examples would answer queries no example is near.
        let with_margin = (0..learned.sets().len())
            .find(|&s| learned.sets()[s].margin().is_some())
            .expect("a validated set with a margin");
        let err = edited(&|v| v["sets"][with_margin]["margin"]["points"][0][0] = 1e6.into());
        assert!(
            matches!(&err, SelectError::SetInconsistent { set, field: "margin", .. } if *set == with_margin),
            "{err:?}"
        );
        // Learning parameters that give other networks than the sets were learned with: a
        // smoothing that turns every contour into a point. (With the affine tail it would give
        // the least-squares plane, which reproduces these contours, affine in the parameters,
        // within ε: no other network at the centres.)
        let err = edited(&|v| {
            v["params"]["rbf"]["smoothing"] = 1e300.into();
            v["params"]["rbf"]["tail"] = "None".into();
        });
        assert!(
            matches!(
                &err,
                SelectError::SetInconsistent {
                    field: "learned.params",
                    ..
                }
            ),
            "{err:?}"
        );
        let err = edited(&|v| v["sets"][1]["interior_error"] = (-5.0).into());
        assert_eq!(
            err,
            SelectError::SetInconsistent {
                set: 1,
                field: "interior_error",
                problem: "is not a finite error ≥ 0"
            }
        );
        // An adjacency cut short: one list per set, or the sets past it would have none.
        let err = edited(&|v| {
            v["adjacency"].as_array_mut().unwrap().truncate(1);
            v["adjacency"][0] = serde_json::json!([]);
        });
        assert_eq!(
            err,
            SelectError::SetInconsistent {
                set: 1,
                field: "adjacency",
                problem: "does not hold one list per set"
            }
        );
        // A margin belongs to a region grown over all examples.
        let err = edited(&|v| {
            let set = v["sets"][with_margin].as_object_mut().unwrap();
            set.remove("region_examples");
            set.remove("region_centres");
        });
        assert!(
            matches!(
                &err,
                SelectError::SetInconsistent {
                    field: "margin",
                    ..
                }
            ),
            "{err:?}"
        );
    }
}
