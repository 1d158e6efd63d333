//! The paper's set growing along the example trajectory (§3).

use super::error::SetError;
use super::params::ValidLearnParams;
use super::problem::{Candidate, Problem};
use crate::rbf::RbfParams;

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
    for len in shortest..=longest {
        let first = (seed + 1).saturating_sub(len);
        let last = seed.min(limit - len);
        let mut starts: Vec<usize> = (first..=last).collect();
        // Centred on the seed first: |(2a + len − 1) − 2·seed|, then the earlier start.
        starts.sort_by_key(|&a| ((2 * a + len - 1).abs_diff(2 * seed), a));
        for a in starts {
            if let Some(c) = problem.evaluate(rbf, (a..a + len).collect(), epsilon)? {
                return Ok(Some(c));
            }
        }
    }
    Ok(None)
}

/// `[lo, hi)` of a set that is a trajectory interval.
fn interval_of(set: &Candidate) -> (usize, usize) {
    let lo = set.members.iter().copied().min().unwrap_or(0);
    let hi = set.members.iter().copied().max().map_or(0, |m| m + 1);
    (lo, hi)
}
