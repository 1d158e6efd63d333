//! Set growing without a trajectory: candidates are the nearest neighbours in appearance
//! space (paper §3).

use super::error::SetError;
use super::params::ValidLearnParams;
use super::problem::{Candidate, Problem};

/// Consecutive rejected candidates after which a set stops growing.
pub(crate) const MAX_REJECTIONS: usize = 8;

/// Grows the set of `seed`: the smallest group of the seed's nearest appearance neighbours
/// with a non-empty interior and `E_I < ε`; then, repeatedly, the non-member nearest in
/// appearance to any member is proposed and added when `E(s, p) < ε`. Growing stops after
/// [`MAX_REJECTIONS`] consecutive rejections or when no example is left.
pub(crate) fn grow_seed(
    problem: &Problem,
    params: &ValidLearnParams,
    seed: usize,
) -> Result<Option<Candidate>, SetError> {
    let epsilon = params.params().epsilon;
    let rbf = &params.params().rbf;
    let n = problem.len();
    let seed_app = problem.appearance(seed);
    // Distance of every example to the set so far (the seed alone).
    let mut to_set: Vec<f64> = (0..n)
        .map(|i| problem.distance(problem.appearance(i), seed_app))
        .collect();
    let mut by_distance: Vec<usize> = (0..n).collect();
    by_distance.sort_by(|&a, &b| to_set[a].total_cmp(&to_set[b]).then(a.cmp(&b)));

    let shortest = problem.dim() + 2;
    let longest = params.params().max_seed_len.min(n);
    let mut set = None;
    // With a parameter of 3 or more dimensions, each group's hull is grown from the one
    // before, which lacks only its last member ([`Problem::hull_of`]).
    let keep_hull = problem.dim() >= 3;
    let mut shorter = None;
    for len in shortest..=longest {
        let members = by_distance[..len].to_vec();
        let hull = problem.hull_of(&members, shorter.as_ref())?;
        let kept = keep_hull.then(|| hull.clone());
        if let Some(c) = problem.evaluate_hull(rbf, members, hull, epsilon)? {
            set = Some(c);
            break;
        }
        shorter = kept;
    }
    let Some(mut set) = set else {
        return Ok(None);
    };
    let mut excluded = vec![false; n];
    for &m in &set.members {
        excluded[m] = true;
        absorb(problem, &mut to_set, m);
    }
    let mut rejections = 0;
    while rejections < MAX_REJECTIONS {
        let next = (0..n)
            .filter(|&i| !excluded[i])
            .min_by(|&a, &b| to_set[a].total_cmp(&to_set[b]).then(a.cmp(&b)));
        let Some(p) = next else { break };
        excluded[p] = true;
        match problem.propose(rbf, &set, p, epsilon)? {
            Some(proposal) => {
                proposal.apply(&mut set);
                absorb(problem, &mut to_set, p);
                rejections = 0;
            }
            None => rejections += 1,
        }
    }
    Ok(Some(set))
}

/// Lowers every example's distance to the set by the new member `m`.
fn absorb(problem: &Problem, to_set: &mut [f64], m: usize) {
    let app = problem.appearance(m);
    for (i, d) in to_set.iter_mut().enumerate() {
        *d = d.min(problem.distance(problem.appearance(i), app));
    }
}
