//! What learning made, at a glance: each set's size and error, coverage and compression.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::learned::LearnedSets;
use crate::example::ExampleSeq;
use crate::region::{Hull, Region};

impl LearnedSets {
    /// A summary of the learned model.
    ///
    /// `area_samples` is the side of the grid over the examples' bounding box on which the
    /// covered area is estimated (2-D parameters only; 0 skips it).
    #[must_use]
    pub fn report(&self, examples: &ExampleSeq, area_samples: usize) -> LearnReport {
        let n = examples.len();
        let mut covered = vec![false; n];
        let mut used = vec![false; n];
        for set in &self.sets {
            for &m in set.covered() {
                if let Some(c) = covered.get_mut(m) {
                    *c = true;
                }
            }
            for &m in set.centres(self.params.centres) {
                if let Some(u) = used.get_mut(m) {
                    *u = true;
                }
            }
        }
        let used_examples = used.iter().filter(|&&u| u).count();
        LearnReport {
            sets: self
                .sets
                .iter()
                .map(|s| SetSummary {
                    members: s.members().len(),
                    hull_members: s.hull_members().len(),
                    interior_error: s.interior_error(),
                })
                .collect(),
            examples: n,
            covered_examples: covered.iter().filter(|&&c| c).count(),
            used_examples,
            compression: used_examples as f64 / n as f64,
            area_fraction: self.area_fraction(examples, area_samples),
        }
    }

    /// Fraction of the examples' convex hull covered by the union of the sets' regions and
    /// margins, estimated on a `samples × samples` grid over the examples' bounding box.
    fn area_fraction(&self, examples: &ExampleSeq, samples: usize) -> Option<f64> {
        if examples.param_dim() != 2 || samples == 0 {
            return None;
        }
        let points: Vec<&[f64]> = examples
            .examples()
            .iter()
            .map(|e| e.param.as_slice())
            .collect();
        let hull = Hull::try_new(&points).ok()?;
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        // Each set's box (its region's and margin's, with their tolerance): a sample is
        // tested against the sets whose box holds it only, and a column of samples against
        // the sets whose box spans its abscissa. A region of another dimension (possible in
        // deserialized sets) covers nothing; `contains` would assert on it in debug builds.
        let boxes: Vec<(usize, [f64; 2], [f64; 2])> = self
            .sets
            .iter()
            .enumerate()
            .filter(|(_, s)| s.region().dim() == 2 && s.margin().is_none_or(|m| m.dim() == 2))
            .map(|(k, s)| {
                let mut b = [[f64::INFINITY, f64::NEG_INFINITY]; 2];
                let margin = s.margin().cloned().map(Region::Support);
                for r in std::iter::once(s.region()).chain(margin.as_ref()) {
                    let tol = r.tolerance();
                    for (b, [lo, hi]) in b.iter_mut().zip(r.bounds()) {
                        *b = [b[0].min(lo - tol), b[1].max(hi + tol)];
                    }
                }
                (k, b[0], b[1])
            })
            .collect();
        let at = |k: usize, axis: usize| {
            lo[axis] + (hi[axis] - lo[axis]) * (k as f64 + 0.5) / samples as f64
        };
        let (inside, covered) = (0..samples)
            .into_par_iter()
            .map(|i| {
                let x = at(i, 0);
                let column: Vec<(usize, [f64; 2])> = boxes
                    .iter()
                    .filter(|(_, bx, _)| bx[0] <= x && x <= bx[1])
                    .map(|&(k, _, by)| (k, by))
                    .collect();
                let (mut inside, mut covered) = (0_usize, 0_usize);
                for j in 0..samples {
                    let q = [x, at(j, 1)];
                    if hull.contains(&q) {
                        inside += 1;
                        if column.iter().any(|&(k, by)| {
                            by[0] <= q[1] && q[1] <= by[1] && self.sets[k].covers(&q)
                        }) {
                            covered += 1;
                        }
                    }
                }
                (inside, covered)
            })
            .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        (inside > 0).then(|| covered as f64 / inside as f64)
    }
}

/// Summary of one set in a [`LearnReport`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetSummary {
    /// Number of members.
    pub members: usize,
    /// Number of hull members, `|H_x(s)|`.
    pub hull_members: usize,
    /// `E_I(s)`, appearance units.
    pub interior_error: f64,
}

/// A learned model at a glance: its sets, coverage and compression.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnReport {
    /// One summary per set.
    pub sets: Vec<SetSummary>,
    /// Examples given.
    pub examples: usize,
    /// Examples that belong to at least one set, or to a region grown over all examples
    /// ([`crate::sets::ExampleSet::region_examples`]).
    pub covered_examples: usize,
    /// Examples synthesis needs: the union of the sets' interpolation centres.
    pub used_examples: usize,
    /// `used_examples / examples`: the paper's compression claim.
    pub compression: f64,
    /// Fraction of the examples' convex hull covered by the union of valid regions and their
    /// margins (2-D only): where a query is answered without clamping.
    pub area_fraction: Option<f64>,
}

#[cfg(test)]
mod tests {
    use crate::region::Hull;
    use crate::sets::{LearnParams, learn_trajectory};
    use crate::testutil::{toy_examples, walk};

    /// The area estimate tests each sample against the sets whose box holds it: the same
    /// count as testing it against every set.
    #[test]
    fn the_area_estimate_counts_as_testing_every_set() {
        let examples = toy_examples(&walk(400, 0.4, 2), 5.0);
        let learned = learn_trajectory(&examples, LearnParams::new(0.05)).unwrap();
        assert!(learned.sets().len() >= 2);
        let samples = 48;
        let points: Vec<&[f64]> = examples
            .examples()
            .iter()
            .map(|e| e.param.as_slice())
            .collect();
        let hull = Hull::try_new(&points).unwrap();
        let (lo, hi) = crate::region::bbox_of(2, points.iter().copied());
        let (mut inside, mut covered) = (0, 0);
        for i in 0..samples {
            for j in 0..samples {
                let at = |k: usize, a: usize| {
                    lo[a] + (hi[a] - lo[a]) * (k as f64 + 0.5) / samples as f64
                };
                let q = [at(i, 0), at(j, 1)];
                if hull.contains(&q) {
                    inside += 1;
                    covered += usize::from(learned.sets().iter().any(|s| s.covers(&q)));
                }
            }
        }
        assert!(covered > 0 && covered < inside, "{covered} of {inside}");
        let report = learned.report(&examples, samples);
        assert_eq!(report.area_fraction, Some(covered as f64 / inside as f64));
    }
}
