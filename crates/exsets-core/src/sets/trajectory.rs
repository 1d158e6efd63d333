//! The paper's set growing along the example trajectory (§3).

use super::error::SetError;
use super::params::ValidLearnParams;
use super::problem::{Candidate, HullNetwork, Problem};
use crate::rbf::RbfParams;
use crate::region::Hull;

/// Grows the set of `seed`: the smallest trajectory interval that contains it, has a
/// non-empty interior and `E_I < ε`, then grown one example at a time at either end while
/// `E(s, p) < ε`. Among intervals of the same length the one centred closest on the seed wins
/// (then the earlier one); at each step the end whose candidate has the smaller `E` grows
/// (the later end on a tie). Growing stops when neither end passes.
///
/// `limit` bounds the interval to `[0, limit)` (the examples known so far).
pub(crate) fn grow_seed(
    problem: &Problem,
    params: &ValidLearnParams,
    seed: usize,
    limit: usize,
) -> Result<Option<Candidate>, SetError> {
    let epsilon = params.params().epsilon;
    let rbf: &RbfParams = &params.params().rbf;
    let Some(mut set) = seed_interval(problem, params, seed, limit)? else {
        return Ok(None);
    };
    let (mut lo, mut hi) = interval_of(&set);
    loop {
        let right = if hi < limit {
            problem.propose(rbf, &set, hi, epsilon)?
        } else {
            None
        };
        let left = if lo > 0 {
            problem.propose(rbf, &set, lo - 1, epsilon)?
        } else {
            None
        };
        let (chosen, grows_right) = match (right, left) {
            (None, None) => break,
            (Some(r), None) => (r, true),
            (None, Some(l)) => (l, false),
            (Some(r), Some(l)) => {
                if l.error() < r.error() {
                    (l, false)
                } else {
                    (r, true)
                }
            }
        };
        chosen.apply(&mut set);
        if grows_right {
            hi += 1;
        } else {
            lo -= 1;
        }
    }
    Ok(Some(set))
}

/// The smallest interval around `seed` with a non-empty interior and `E_I < ε`.
///
/// With a parameter of 3 or more dimensions, where a hull is built by testing each point,
/// each start's interval keeps its hull for the next length, which only appends a point:
/// [`Hull::extended`] then tests only its vertices and the new point, and gives the hull a
/// build from scratch gives. It keeps the network on the hull's vertices too, which the next
/// length borders where the hull only gains the new point ([`Problem::network_on`]). At most
/// `max_seed_len` hulls and networks of at most as many points are kept.
fn seed_interval(
    problem: &Problem,
    params: &ValidLearnParams,
    seed: usize,
    limit: usize,
) -> Result<Option<Candidate>, SetError> {
    let epsilon = params.params().epsilon;
    let rbf = &params.params().rbf;
    let shortest = problem.dim() + 2;
    let longest = params.params().max_seed_len.min(limit);
    let keep_hulls = problem.dim() >= 3;
    // (start, hull of the interval of the previous length from that start, and the network
    // on its vertices where one was made)
    let mut hulls: Vec<(usize, Hull, Option<HullNetwork>)> = Vec::new();
    for len in shortest..=longest {
        let first = (seed + 1).saturating_sub(len);
        let last = seed.min(limit - len);
        let mut starts: Vec<usize> = (first..=last).collect();
        // Centred on the seed first: |(2a + len − 1) − 2·seed|, then the earlier start.
        starts.sort_by_key(|&a| ((2 * a + len - 1).abs_diff(2 * seed), a));
        let mut kept = Vec::new();
        for a in starts {
            let members: Vec<usize> = (a..a + len).collect();
            let (shorter, previous) = match hulls.iter().find(|(s, ..)| *s == a) {
                Some((_, h, n)) => (Some(h), n.as_ref()),
                None => (None, None),
            };
            let hull = problem.hull_of(&members, shorter)?;
            // No network where the hull has no interior: `E_I` is not defined there.
            let network = if hull.interior().is_empty() {
                None
            } else {
                problem.network_on(rbf, &members, &hull, previous)?
            };
            let accepted = match &network {
                Some(n) => problem.interior_error(n, &members, &hull, epsilon)?,
                None => None,
            };
            match (accepted, network) {
                (Some(e), Some(n)) => return Ok(Some(Candidate::new(members, hull, n, e))),
                (_, network) => kept.extend(keep_hulls.then_some((a, hull, network))),
            }
        }
        hulls = kept;
    }
    Ok(None)
}

/// `[lo, hi)` of a set that is a trajectory interval.
fn interval_of(set: &Candidate) -> (usize, usize) {
    let lo = set.members.iter().copied().min().unwrap_or(0);
    let hi = set.members.iter().copied().max().map_or(0, |m| m + 1);
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::{Example, ExampleSeq};
    use crate::sets::LearnParams;
    use glam::DVec2;

    /// The seed search as it was before hulls were kept between lengths: every interval's hull
    /// built from scratch.
    fn seed_interval_from_scratch(
        problem: &Problem,
        params: &ValidLearnParams,
        seed: usize,
        limit: usize,
    ) -> Option<Candidate> {
        let epsilon = params.params().epsilon;
        let rbf = &params.params().rbf;
        for len in problem.dim() + 2..=params.params().max_seed_len.min(limit) {
            let first = (seed + 1).saturating_sub(len);
            let last = seed.min(limit - len);
            let mut starts: Vec<usize> = (first..=last).collect();
            starts.sort_by_key(|&a| ((2 * a + len - 1).abs_diff(2 * seed), a));
            for a in starts {
                if let Some(c) = problem
                    .evaluate(rbf, (a..a + len).collect(), epsilon)
                    .unwrap()
                {
                    return Some(c);
                }
            }
        }
        None
    }

    /// A walk along a space curve, where nearly every example is a vertex of its interval's
    /// hull, so seeds need long intervals; a smooth contour with a kink across one plane.
    fn space_curve(n: usize) -> ExampleSeq {
        let examples = (0..n)
            .map(|i| {
                let t = i as f64 * 0.11;
                let x = [
                    t.cos() * (2.0 + 0.3 * (3.0 * t).sin()),
                    t.sin() * 2.0,
                    0.4 * t,
                ];
                let shape = (0..6)
                    .map(|k| {
                        let a = f64::from(k);
                        let kink = if x[2] > 2.0 { 0.8 } else { 0.0 };
                        DVec2::new(x[0] + a + kink * x[2], x[1] * a - x[2] + kink)
                    })
                    .collect();
                Example::new(x.to_vec(), shape)
            })
            .collect();
        ExampleSeq::new(examples).unwrap()
    }

    #[test]
    fn kept_hulls_find_the_seed_intervals_a_search_from_scratch_finds() {
        let examples = space_curve(80);
        let problem = Problem::new(&examples);
        let (mut longer, mut none) = (0, 0);
        // A tolerant ε, which long intervals pass, and one that none does.
        for epsilon in [0.5, 1e-9] {
            let params = LearnParams::new(epsilon).validate().unwrap();
            for seed in (0..examples.len()).step_by(7) {
                let kept = seed_interval(&problem, &params, seed, examples.len()).unwrap();
                let scratch = seed_interval_from_scratch(&problem, &params, seed, examples.len());
                match (kept, scratch) {
                    (Some(a), Some(b)) => {
                        assert_eq!(a.members, b.members, "seed {seed}, ε {epsilon}");
                        let at = format!("seed {seed}, ε {epsilon}");
                        assert_eq!(a.network.hull_members, b.network.hull_members, "{at}");
                        // To rounding: the kept search borders the networks it keeps.
                        let (e, f) = (a.interior_error, b.interior_error);
                        assert!((e - f).abs() <= 1e-9 * (1.0 + f), "{at}: {e} / {f}");
                        longer += usize::from(a.members.len() > problem.dim() + 2);
                    }
                    (None, None) => none += 1,
                    (a, b) => panic!(
                        "seed {seed}, ε {epsilon}: {:?} / {:?}",
                        a.is_some(),
                        b.is_some()
                    ),
                }
            }
        }
        // Seeds that needed more than the shortest interval, and seeds that found none.
        assert!(longer >= 10 && none >= 5, "{longer} longer, {none} none");
    }
}
