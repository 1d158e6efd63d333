//! Validated regions ([`RegionRule::Validated`](super::RegionRule::Validated)): the
//! simplices (triangles in 2-D, tetrahedra in 3-D) of all examples on which a set's network
//! holds.

use std::ops::ControlFlow;

use super::bound::ErrorBound;
use super::constants::FigureRanges;
use super::error::SetError;
use super::mesh::ExampleMesh;
use super::problem::Problem;
use crate::rbf::{Rbf, RbfParams};
use crate::region::lexicographic;
use crate::select::squared_distance;

mod margin;

use margin::{compact, keeping_figure, margin, vouched_margin};

/// A set's validated region before it becomes a [`crate::region::SupportRegion`]: the examples it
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
    /// The examples the set interpolates from, ascending: its members (one per parameter, see
    /// [`member_centres`]) and the admitted examples.
    pub(crate) centres: Vec<usize>,
    /// The region's margin: its points (not examples' parameters)...
    pub(crate) margin_points: Vec<Vec<f64>>,
    /// ...and its simplices over them (`arity` indices into `margin_points` each, flat).
    pub(crate) margin_simplices: Vec<usize>,
}

/// The set a region grows from.
#[derive(Debug, Clone)]
pub(crate) struct Origin<'a> {
    /// The set's members, ascending.
    pub(crate) members: &'a [usize],
    /// Its hull members, ascending.
    pub(crate) hull_members: &'a [usize],
    /// The network fitted on `hull_members` in that order, when there is one already.
    pub(crate) net: Option<Rbf>,
}

/// What every set's region grows over: the examples, their triangulation, the median step
/// between consecutive examples, and what the figure keeps across them (none: unchecked).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ground<'a> {
    pub(crate) problem: &'a Problem,
    pub(crate) mesh: &'a ExampleMesh,
    pub(crate) median_step: f64,
    pub(crate) figure: Option<&'a FigureRanges>,
}

/// Most examples a validated region admits beyond the set's members: with
/// [`MAX_INTERIOR_CENTRES`], bounds each set's network (its centres: the set's members and the
/// admitted examples) and so the cost of fitting it and of a query.
pub(crate) const MAX_ADMITTED: usize = 96;

/// Grows the region of a set across the examples' triangulation by online cross-validation —
/// the paper's `E_E(s, p) < ε` test, on examples of any set and any pass of the trajectory.
/// In rounds: every example sharing a simplex with a newly admitted one (at first, with a
/// member) is predicted by the set's network, and joins when the prediction is within
/// `epsilon` of its appearance; then the network is refitted on the set's members
/// ([`member_centres`]) and all examples admitted so far. Growth stops when a round admits
/// nothing or [`MAX_ADMITTED`] are in (the best predicted first). The region is the simplices
/// whose vertices are all members or admitted, plus the members; the set then interpolates from
/// its members and the admitted examples, so at each of them it returns that example.
///
/// An example on the other side of an appearance discontinuity is predicted far off and never
/// joins, so no kept simplex straddles the discontinuity. With `with_margin`, the region's
/// [`margin`] is built too. Where the figure is given, a simplex of the region or the margin is
/// kept only where the network's figure at its centroid keeps the examples' distances
/// ([`FigureRanges`]); regions then reach [`VOUCHED_STEPS_SIZED`] from their centres where
/// every part of the figure has a size to check, else [`VOUCHED_STEPS`].
///
/// # Errors
/// [`SetError::Rbf`] when the network cannot be evaluated.
pub(crate) fn grow(
    ground: Ground<'_>,
    rbf: &RbfParams,
    origin: Origin<'_>,
    epsilon: f64,
    with_margin: bool,
) -> Result<Validated, SetError> {
    let Ground {
        problem,
        mesh,
        median_step,
        figure,
    } = ground;
    let Origin {
        members,
        hull_members,
        net: seed_net,
    } = origin;
    // Everything here is local to the set: no array over all examples, so a set costs the
    // same however many examples there are.
    let mut inside = Inside::new(members);
    let fit = |centres: &[usize]| problem.fit(rbf, centres);
    let mut centres = member_centres(problem, members, hull_members);
    let mut net = match seed_net {
        Some(net) if centres == hull_members => net,
        _ => fit(&centres)?,
    };
    let mut fresh: Vec<usize> = members.to_vec();
    // The errors of the last round's frontier, and whether `net` is still the network that
    // predicted them.
    let mut last: Vec<(usize, f64)> = Vec::new();
    let mut last_is_current = false;
    let mut admitted = 0;
    let mut frontier = Vec::new();
    while !fresh.is_empty() && admitted < MAX_ADMITTED {
        frontier.clear();
        for &m in &fresh {
            for &t in mesh.incident(m) {
                frontier.extend(
                    mesh.simplex(t)
                        .iter()
                        .copied()
                        .filter(|&v| !inside.contains(v)),
                );
            }
        }
        frontier.sort_unstable();
        frontier.dedup();
        last.clear();
        let mut passed = Vec::new();
        let at = |k: usize| (problem.param(frontier[k]), problem.appearance(frontier[k]));
        problem.for_each_error(&net, frontier.len(), at, |k, e| {
            let v = frontier[k];
            last.push((v, e));
            if e < epsilon {
                passed.push((e, v));
            }
            ControlFlow::Continue(())
        })?;
        last_is_current = true;
        passed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        passed.truncate(MAX_ADMITTED - admitted);
        fresh = passed.iter().map(|&(_, v)| v).collect();
        if fresh.is_empty() {
            break;
        }
        let before = centres.len();
        centres.extend_from_slice(&fresh);
        match fit(&centres) {
            Ok(refit) => {
                net = refit;
                last_is_current = false;
            }
            Err(_) => {
                // The new centres do not determine a network: keep the last one and its region.
                centres.truncate(before);
                break;
            }
        }
        inside.insert(&fresh);
        admitted += fresh.len();
    }
    // How far the final network may be off, by the distance to its nearest centre (in the
    // order it was fitted: `centres` before sorting).
    let bound = {
        let values: Vec<&[f64]> = centres.iter().map(|&i| problem.appearance(i)).collect();
        ErrorBound::estimate(&net, &values, &centres, &[], 0.0, f64::INFINITY)
    };
    let centres = {
        centres.sort_unstable();
        centres
    };
    let within = inside.sorted;
    let inside = |v: usize| within.binary_search(&v).is_ok();
    let mut candidates: Vec<usize> = within
        .iter()
        .flat_map(|&m| mesh.incident(m).iter().copied())
        .filter(|&t| mesh.simplex(t).iter().all(|&v| inside(v)))
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    // A simplex's inside is interpolated, not checked at any example: keep it only where the
    // network agrees within ε with the plain blend of its vertices at its centroid, so the
    // appearance is near-linear over it. A simplex spanning a gap over which appearance bends
    // (a far pass, a fold of the figure) is dropped; a small one between near examples always
    // passes. The figure drawn there must also keep what every example keeps (`figure`): a
    // blend of two configurations, linear or not, draws parts of sizes no example has.
    let (dim, width) = (problem.dim(), problem.width());
    let mut centroids = vec![0.0; candidates.len() * dim];
    let mut blends = vec![0.0; candidates.len() * width];
    for ((&t, centroid), blend) in candidates
        .iter()
        .zip(centroids.chunks_exact_mut(dim))
        .zip(blends.chunks_exact_mut(width))
    {
        let v = mesh.simplex(t);
        let share = 1.0 / v.len() as f64;
        for (k, c) in centroid.iter_mut().enumerate() {
            *c = v.iter().map(|&i| problem.param(i)[k]).sum::<f64>() * share;
        }
        for (k, b) in blend.iter_mut().enumerate() {
            *b = v.iter().map(|&i| problem.appearance(i)[k]).sum::<f64>() * share;
        }
    }
    let mut kept = Vec::with_capacity(candidates.len());
    let at = |k: usize| {
        (
            &centroids[k * dim..(k + 1) * dim],
            &blends[k * width..(k + 1) * width],
        )
    };
    problem.for_each_prediction(
        &net,
        candidates.len(),
        |k| at(k).0,
        |k, y| {
            if problem.distance(y, at(k).1) < epsilon && figure.is_none_or(|f| f.holds(y)) {
                kept.push(candidates[k]);
            }
            ControlFlow::Continue(())
        },
    )?;
    // ...and only where the examples vouch for its inside: a simplex whose inside lies far
    // from every centre, compared with the gaps the leave-outs bridged, may hide what no
    // example shows, though its vertices and its centroid agree.
    let mut corners: Vec<&[f64]> = Vec::with_capacity(dim + 1);
    let vouch = Vouch {
        bound: &bound,
        centres: net.centres(),
        within: epsilon * VOUCHED_BOUND_OF_EPSILON,
        reach: median_step
            * if figure.is_some_and(FigureRanges::sizes_every_part) {
                VOUCHED_STEPS_SIZED
            } else {
                VOUCHED_STEPS
            },
    };
    kept.retain(|&t| {
        corners.clear();
        corners.extend(mesh.simplex(t).iter().map(|&i| problem.param(i)));
        vouch.holds(&corners)
    });
    let local = |i: usize| within.binary_search(&i).unwrap_or(usize::MAX);
    let simplices = kept
        .iter()
        .flat_map(|&t| mesh.simplex(t).iter().map(|&i| local(i)))
        .collect();
    let (margin_points, margin_simplices) = if with_margin {
        let known = if last_is_current { &last[..] } else { &[] };
        let (points, simplices) = margin(problem, mesh, &net, &within, known, epsilon)?;
        let simplices = vouched_margin(&vouch, &points, &simplices, mesh.arity());
        let simplices = match figure {
            Some(f) => keeping_figure(problem, &net, f, &points, simplices, mesh.arity())?,
            None => simplices,
        };
        compact(points, simplices)
    } else {
        (Vec::new(), Vec::new())
    };
    Ok(Validated {
        examples: within,
        arity: mesh.arity(),
        simplices,
        centres,
        margin_points,
        margin_simplices,
    })
}

/// What a simplex needs for its inside to be vouched for by the examples: at every point of
/// its barycentric lattice of order [`VOUCH_LATTICE`], the nearest of the set's centres lies
/// within `reach`, and the set's error bound stays within `within`.
struct Vouch<'a> {
    bound: &'a ErrorBound,
    /// The set's network's centres, row-major.
    centres: &'a [f64],
    within: f64,
    reach: f64,
}

impl Vouch<'_> {
    fn holds(&self, corners: &[&[f64]]) -> bool {
        let dim = corners.first().map_or(0, |c| c.len());
        let mut x = vec![0.0; dim];
        let mut holds = true;
        // The centre that vouched for the last point, where the next one's search starts.
        let mut hint = 0;
        for_each_lattice_point(corners.len(), VOUCH_LATTICE, |weights| {
            for (k, v) in x.iter_mut().enumerate() {
                *v = corners.iter().zip(weights).map(|(c, &w)| c[k] * w).sum();
            }
            holds = self.holds_at(&x, &mut hint);
            holds
        });
        holds
    }

    /// Whether the nearest centre to `x` lies within `reach` and the bound there within
    /// `within`: what the test on the nearest centre's distance says, found sooner where a
    /// centre near enough turns up first. The search starts at centre `hint`, and leaves
    /// there the centre that vouched.
    fn holds_at(&self, x: &[f64], hint: &mut usize) -> bool {
        let passes = |d: f64| d <= self.reach && self.bound.at_distance(d) <= self.within;
        let dim = x.len();
        let count = self.centres.len().checked_div(dim).unwrap_or(0);
        // Every centre this near vouches (the bound grows with the distance); confirmed by
        // the test itself, so rounding in `reach` changes nothing.
        let enough = self.reach.min(self.bound.reach(self.within));
        let enough2 = enough * enough;
        let mut nearest2 = f64::INFINITY;
        for j in (*hint..count).chain(0..(*hint).min(count)) {
            let d2 = squared_distance(&self.centres[j * dim..(j + 1) * dim], x);
            if d2 <= enough2 && passes(d2.sqrt()) {
                *hint = j;
                return true;
            }
            nearest2 = nearest2.min(d2);
        }
        passes(nearest2.sqrt())
    }
}

/// A simplex whose inside lies farther than this many median steps between consecutive
/// examples from every centre of its set bridges a gap no example confirms ([`Vouch`]).
/// Chosen on the tuning scenes: the smallest of 2, 3 and 5 that keeps their dense walks'
/// reach within 3 points of what it was without the rule.
pub(crate) const VOUCHED_STEPS: f64 = 3.0;

/// [`VOUCHED_STEPS`] for a figure whose every part has a size the examples keep
/// ([`FigureRanges::sizes_every_part`]): there the figure at every kept simplex's centroid is
/// held to those sizes, so a blend across a gap that breaks the figure there is seen, and
/// regions may reach farther from their centres. Chosen on the tuning scenes by the rule that chose
/// [`VOUCHED_STEPS`], with the check: the smallest of 3, 4 and 5 that keeps their dense walks'
/// reach within 3 points of what it was without either rule.
pub(crate) const VOUCHED_STEPS_SIZED: f64 = 4.0;

/// A simplex is kept where its set's error bound stays within this multiple of `ε`
/// ([`Vouch`]; the bound is conservative: [`crate::sets::BOUND_SAFETY`] times the steepest
/// single leave-out rate, or the steepest run's where larger). Chosen on the tuning scenes
/// with [`VOUCHED_STEPS`]: the smallest of 4, 5 and 6 that keeps their dense walks' reach
/// within 3 points and their invalid answers below 0.5 %.
pub(crate) const VOUCHED_BOUND_OF_EPSILON: f64 = 5.0;

/// The order of the barycentric lattice [`Vouch`] samples a simplex on: its vertices, the
/// points a third of the way along its edges, its faces' and its own centroids (triangles).
const VOUCH_LATTICE: usize = 3;

/// Calls `visit` with the barycentric weights of each point of the order-`order` lattice of
/// a simplex of `corners` vertices, until it returns false.
fn for_each_lattice_point(corners: usize, order: usize, mut visit: impl FnMut(&[f64]) -> bool) {
    let mut counts = vec![0_usize; corners];
    let mut weights = vec![0.0; corners];
    // Counts summing to `order`, in lexicographic order of all but the last.
    fn walk(
        k: usize,
        left: usize,
        order: usize,
        counts: &mut [usize],
        weights: &mut [f64],
        visit: &mut dyn FnMut(&[f64]) -> bool,
    ) -> bool {
        if k + 1 == counts.len() {
            counts[k] = left;
            for (w, &c) in weights.iter_mut().zip(counts.iter()) {
                *w = c as f64 / order as f64;
            }
            return visit(weights);
        }
        (0..=left).all(|c| {
            counts[k] = c;
            walk(k + 1, left - c, order, counts, weights, visit)
        })
    }
    if corners > 0 {
        walk(0, order, order, &mut counts, &mut weights, &mut visit);
    }
}

/// Most members inside a set's hull that its network interpolates from (beyond its hull
/// members): bounds the network of a set whose trajectory lingered, as [`MAX_ADMITTED`] bounds
/// what the region adds.
pub(crate) const MAX_INTERIOR_CENTRES: usize = 96;

/// The members a validated set interpolates from, ascending: its hull members and the members
/// inside its hull, one per parameter (a hull member's where it has one). Repeats of a
/// parameter with the same appearance were merged before learning, but two appearances ε to
/// 2ε apart at one parameter can both be members, and as two centres they would make the
/// network singular; the example mesh keeps one of them too. Beyond [`MAX_INTERIOR_CENTRES`]
/// interior members, evenly spaced ones along the trajectory.
///
/// Every member passed the set's interior test (`E_I < ε`), so each is predicted within ε
/// already; interpolating from it makes the set return that example at its own parameter.
fn member_centres(problem: &Problem, members: &[usize], hull_members: &[usize]) -> Vec<usize> {
    let is_hull = |i: usize| hull_members.binary_search(&i).is_ok();
    // By parameter, then hull members first, then by index: the first of each run of one
    // parameter stays.
    let mut by_param: Vec<usize> = members.to_vec();
    by_param.sort_by(|&a, &b| {
        lexicographic(problem.param(a), problem.param(b))
            .then(is_hull(b).cmp(&is_hull(a)))
            .then(a.cmp(&b))
    });
    by_param.dedup_by(|later, first| problem.param(*later) == problem.param(*first));
    let mut interior: Vec<usize> = by_param.into_iter().filter(|&i| !is_hull(i)).collect();
    interior.sort_unstable();
    if interior.len() > MAX_INTERIOR_CENTRES {
        let n = interior.len();
        interior = (0..MAX_INTERIOR_CENTRES)
            .map(|k| interior[k * n / MAX_INTERIOR_CENTRES])
            .collect();
    }
    let mut centres = hull_members.to_vec();
    centres.extend(interior);
    centres.sort_unstable();
    centres
}

/// The examples a growing region holds, ascending.
struct Inside {
    sorted: Vec<usize>,
}

impl Inside {
    fn new(members: &[usize]) -> Self {
        let mut sorted = members.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        Self { sorted }
    }

    fn contains(&self, v: usize) -> bool {
        self.sorted.binary_search(&v).is_ok()
    }

    fn insert(&mut self, more: &[usize]) {
        self.sorted.extend_from_slice(more);
        self.sorted.sort_unstable();
        self.sorted.dedup();
    }
}

#[cfg(test)]
mod tests {
    use crate::SetModel;
    use crate::region::Region;
    use crate::select::Synthesizer;
    use crate::sets::{LearnParams, RegionRule, Seeds, learn_trajectory};
    use crate::testutil::{toy_examples, toy_shape, two_blocks};

    /// The vouching test's early exit (a centre near enough) and its search from the last
    /// centre that vouched give the verdict of the plain test on the nearest centre.
    #[test]
    fn vouching_from_a_hint_agrees_with_the_nearest_centre() {
        use super::{ErrorBound, Vouch};
        use crate::rbf::{Kernel, Rbf, RbfParams, Tail};
        let centres: Vec<[f64; 2]> = (0..40)
            .map(|i| {
                let t = f64::from(i) * 0.3;
                [t.cos() * (1.0 + 0.1 * t), t.sin() * (1.0 + 0.1 * t)]
            })
            .collect();
        let values: Vec<[f64; 2]> = centres
            .iter()
            .map(|c| [c[0].sin() * 3.0, c[1] * c[0]])
            .collect();
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let net = Rbf::fit(&params, &centres, &values).unwrap();
        let bound = ErrorBound::estimate(&net, &values, &[], &[], 1e-6, 10.0);
        let mut checked = [0_usize; 2];
        for (within, reach) in [(0.05, 0.2), (0.2, 0.1), (1.0, 1.0), (0.0, 1.0)] {
            let vouch = Vouch {
                bound: &bound,
                centres: net.centres(),
                within,
                reach,
            };
            let mut hint = 0;
            for i in 0..400 {
                let t = f64::from(i) * 0.031;
                let x = [2.0 * t.cos() * t.sin(), 1.7 * (1.3 * t).cos()];
                let d = super::super::bound::nearest_distance(net.centres(), &x);
                let plain = d <= reach && bound.at_distance(d) <= within;
                assert_eq!(
                    vouch.holds_at(&x, &mut hint),
                    plain,
                    "{x:?}, within {within}"
                );
                checked[usize::from(plain)] += 1;
            }
        }
        assert!(checked[0] > 100 && checked[1] > 100, "{checked:?}");
    }
    #[test]
    fn a_set_interpolates_from_its_members_once_per_parameter() {
        use super::{MAX_INTERIOR_CENTRES, member_centres};
        use crate::sets::problem::Problem;
        // A square's corners (the hull), its centre four times over, and one more inside point
        // that repeats a corner's parameter.
        let params = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.5],
            [0.5, 0.5],
            [1.0, 1.0],
            [0.5, 0.5],
            [0.0, 1.0],
            [0.5, 0.5],
            [1.0, 0.0],
            [0.25, 0.5],
        ];
        let problem = Problem::new(&toy_examples(&params, 100.0));
        let members: Vec<usize> = (0..params.len()).collect();
        let hull = [0, 4, 6, 8];
        // The corner at (1, 0) is both 1 and 8: the hull member's index stays.
        assert_eq!(
            member_centres(&problem, &members, &hull),
            [0, 2, 4, 6, 8, 9]
        );
        // A trajectory that lingered inside its hull: evenly spaced interior members.
        let mut params = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        params.extend((0..300).map(|k| [1.0 + 0.02 * f64::from(k), 5.0]));
        let problem = Problem::new(&toy_examples(&params, 100.0));
        let members: Vec<usize> = (0..params.len()).collect();
        let centres = member_centres(&problem, &members, &[0, 1, 2, 3]);
        assert_eq!(centres.len(), 4 + MAX_INTERIOR_CENTRES);
        assert_eq!(&centres[..5], [0, 1, 2, 3, 4]);
        assert!(
            centres
                .windows(2)
                .skip(4)
                .all(|w| (3..=4).contains(&(w[1] - w[0])))
        );
    }

    #[test]
    fn at_a_members_own_parameter_a_validated_set_returns_that_example() {
        let params = two_passes();
        let examples = toy_examples(&params, 4.2);
        let learned = learn_trajectory(&examples, LearnParams::new(0.3)).unwrap();
        let model = SetModel::new(&examples, &learned).unwrap();
        let mut interior = 0;
        for (s, set) in learned.sets().iter().enumerate() {
            for &m in set.members() {
                interior += usize::from(set.hull_members().binary_search(&m).is_err());
                let ex = &examples.examples()[m];
                let mut out = crate::Synthesis::with_sizes(model.shape_len(), 2);
                out.param_used.copy_from_slice(&ex.param);
                model.eval_set(s, &mut out).unwrap();
                let worst = out
                    .shape
                    .iter()
                    .zip(&ex.shape)
                    .map(|(a, b)| a.distance(*b))
                    .fold(0.0, f64::max);
                // Exact but for the rounding of the coefficients to f32 (at most ε / 1000).
                let bound = 1e-9 + model.rounding_bound(s);
                assert!(worst <= bound, "set {s}, member {m}: {worst} > {bound}");
            }
        }
        assert!(interior > 0, "no member inside its set's hull");
    }

    /// A validated region keeps a simplex only where its set's figure keeps what every
    /// example keeps: on the toy arm, whose links are rigid, every kept triangle's centroid
    /// and every margin triangle's draws links of the examples' lengths, within the slack.
    #[test]
    fn regions_keep_only_simplices_whose_figure_keeps_the_examples_constants() {
        use crate::sets::constants::CONSTANT_SLACK_OF_EPSILON;
        use crate::testutil::{toy_arm, toy_arm_sizes};
        // A walk over the arm's reach, hands 1.3 to 4.7 from the shoulder.
        let examples = crate::testutil::toy_arm_walk(900, 0.12, 7);
        let epsilon = 0.02;
        let learned = learn_trajectory(&examples, LearnParams::new(epsilon)).unwrap();
        let model = SetModel::new(&examples, &learned).unwrap();
        let truth = toy_arm_sizes(&toy_arm([3.0, 2.0]));
        let slack = CONSTANT_SLACK_OF_EPSILON * epsilon;
        let mut checked = 0;
        for (s, set) in learned.sets().iter().enumerate() {
            let Region::Support(region) = set.region() else {
                panic!("set {s}: not a validated region");
            };
            let margin = set.margin().map(|m| (m.triangles(), m));
            for (triangles, points) in [(region.triangles(), region)].into_iter().chain(margin) {
                for t in triangles {
                    let corner = |k: usize| points.point(t[k]).unwrap();
                    let centroid: Vec<f64> = (0..2)
                        .map(|c| (corner(0)[c] + corner(1)[c] + corner(2)[c]) / 3.0)
                        .collect();
                    let mut out = crate::Synthesis::with_sizes(model.shape_len(), 2);
                    out.param_used.copy_from_slice(&centroid);
                    model.eval_set(s, &mut out).unwrap();
                    for (d, want) in toy_arm_sizes(&out.shape).iter().zip(&truth) {
                        assert!(
                            (d - want).abs() <= slack + 1e-9,
                            "set {s}, triangle {t:?} at {centroid:?}: {d} against {want}"
                        );
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked} triangles");
    }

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
    fn a_region_does_not_reach_across_a_gap_no_example_confirms() {
        let params = two_passes();
        let examples = toy_examples(&params, 100.0);
        let learn = |validity| {
            let p = LearnParams::new(0.3)
                .with_seeds(Seeds::Count(4))
                .with_validity(validity);
            let learned = learn_trajectory(&examples, p).unwrap();
            SetModel::new(&examples, &learned).unwrap()
        };
        // Midway between the two passes, no example within 2 units (10 steps): support
        // regions, which follow one pass, clamp it...
        let gap = [4.5, 4.0];
        let support = learn(RegionRule::SupportRelative { step_multiple: 4.0 });
        assert!(support.synthesize(&gap).unwrap().clamped);
        let validated = learn(RegionRule::Validated);
        // ...and so do the validated regions now: however well
        // the far pass is predicted, nothing there vouches for the figure, so it is clamped.
        let out = validated.synthesize(&gap).unwrap();
        assert!(out.clamped, "answered a gap of 10 steps");
        // Between the rows of one pass (a step from the nearest example) it answers, and
        // well, with a bound that covers its error.
        let q = [4.5, 1.25];
        let out = validated.synthesize(&q).unwrap();
        assert!(!out.clamped, "clamped by {}", out.clamp_distance);
        let truth = toy_shape(q, 100.0);
        let error = crate::testutil::rms_distance(&out.shape, &truth);
        let bound = out.bound.expect("a bound");
        assert!(
            error < 0.3 && error <= bound,
            "error {error}, bound {bound}"
        );
    }

    #[test]
    fn a_margin_reaches_past_the_last_example_only_as_far_as_the_error_bound() {
        // The figure mirrors at x₀ = 4.2, between the examples at 4.1 and 4.3 of each row.
        let split = 4.2;
        let params = two_passes();
        let examples = toy_examples(&params, split);
        let learn = |validity| {
            let p = LearnParams::new(0.3).with_validity(validity);
            learn_trajectory(&examples, p).unwrap()
        };
        let learned = learn(RegionRule::Validated);
        let core = learn(RegionRule::ValidatedCore);
        let model = SetModel::new(&examples, &learned).unwrap();
        let mut margins = 0;
        for (set, without) in learned.sets().iter().zip(core.sets()) {
            // The margin adds to the region, which is the same with or without it.
            assert_eq!(set.region_examples(), without.region_examples());
            assert!(without.margin().is_none());
            let Some(margin) = set.margin() else {
                continue;
            };
            margins += 1;
            let left = params[set.members()[0]][0] < split;
            for k in 0..margin.len() {
                let p = margin.point(k).unwrap();
                // Past the switch the error is the whole mirror image: the cut stays within a
                // small part of the 0.2 gap to the next example.
                if left {
                    assert!(
                        p[0] < split - 0.05,
                        "margin point {p:?} of a set left of the switch"
                    );
                } else {
                    assert!(
                        p[0] > split + 0.05,
                        "margin point {p:?} of a set right of the switch"
                    );
                }
            }
        }
        assert!(margins > 0, "no set has a margin");
        // Just past the last example of a row, short of the switch: the margin answers,
        // unclamped, with the figure of its side.
        let q = [4.11, 1.5];
        let out = model.synthesize(&q).unwrap();
        assert!(!out.clamped, "clamped by {}", out.clamp_distance);
        let truth = toy_shape(q, split);
        let rms = crate::testutil::rms_distance(&out.shape, &truth);
        assert!(rms < 0.3, "{rms}");
        // Without the margin no region covers it; a set answers there only beyond its
        // region, where its figure keeps the examples' sizes, or clamped.
        let core_model = SetModel::new(&examples, &core).unwrap();
        assert!((0..core_model.set_count()).all(|s| !core_model.covers(s, &q)));
        let out = core_model.synthesize(&q).unwrap();
        if out.clamped {
            assert!(
                core_model
                    .region(out.set.unwrap())
                    .contains(&out.param_used)
            );
        } else {
            assert!(crate::testutil::rms_distance(&out.shape, &truth) < 0.3);
        }
        // On the switch itself no region or margin answers. Clamping goes to a region, not a
        // margin; or, beyond the regions, a set answers with the figure of its own side,
        // whose sizes every example keeps, never a blend of the two sides.
        let q = [split, 1.5];
        let out = model.synthesize(&q).unwrap();
        let set = out.set.unwrap();
        assert!((0..model.set_count()).all(|s| !model.covers(s, &q)));
        if out.clamped {
            assert!(model.region(set).contains(&out.param_used));
        } else {
            let left = params[learned.sets()[set].members()[0]][0] < split;
            let own = toy_shape(
                q,
                if left {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                },
            );
            let rms = crate::testutil::rms_distance(&out.shape, &own);
            assert!(rms < 0.3, "{rms} from its own side's figure");
        }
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
                .with_validity(RegionRule::Validated),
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
            LearnParams::new(0.5).with_validity(RegionRule::Validated),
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
                .with_validity(RegionRule::Validated),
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
                let rms = crate::testutil::rms_distance(&out.shape, &ex.shape);
                assert!(rms < 0.5, "set {s}, example {i}: {rms}");
            }
        }
    }
}
