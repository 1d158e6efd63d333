//! Incremental learning: examples arrive one at a time.

use serde::{Deserialize, Serialize};

use super::error::SetError;
use super::learned::LearnedSets;
use super::params::{LearnParams, ValidLearnParams};
use super::problem::{Candidate, Problem};
use super::trajectory;
use crate::example::{DataError, Example, ExampleSeq};

/// What became of an example given to [`Learner::push`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Pushed {
    /// It lies in the valid region of set `set` and is predicted there within `ε`: synthesis
    /// does not need it (the paper's "can be safely ignored").
    Redundant {
        /// Index of the open or closed set that already explains it.
        set: usize,
    },
    /// It extended `count` open sets.
    Extended {
        /// Number of sets it joined.
        count: usize,
    },
    /// No open set could take it; a new set was seeded on the latest examples, with it.
    Seeded,
    /// No set takes it yet (a later example may seed one with it).
    Unassigned,
}

/// Learns example sets while examples arrive in trajectory order.
///
/// Sets that the latest example extended stay *open*; a set that cannot take an example is
/// closed. An example no open set takes seeds a new set on the last `max_seed_len` examples
/// around it. Redundant examples are kept in the sequence (so indices match the caller's) but
/// join no set. [`Learner::finish`] removes subsets as batch learning does. A learner is given
/// examples, not an [`ExampleSeq`](crate::ExampleSeq) with its parts, so validated regions
/// check the figure's sizes ([`RegionRule::Validated`](super::RegionRule::Validated)) as if its
/// shape were one part: across its parts too, where batch learning checks within each part.
#[derive(Debug, Clone)]
pub struct Learner {
    params: ValidLearnParams,
    problem: Option<Problem>,
    points: usize,
    sets: Vec<Candidate>,
    open: Vec<usize>,
    redundant: Vec<usize>,
}

impl Learner {
    /// A learner with no example yet.
    ///
    /// # Errors
    /// Invalid parameters.
    pub fn new(params: LearnParams) -> Result<Self, SetError> {
        Ok(Self {
            params: params.validate()?,
            problem: None,
            points: 0,
            sets: Vec::new(),
            open: Vec::new(),
            redundant: Vec::new(),
        })
    }

    /// Adds the next example of the trajectory.
    ///
    /// # Errors
    /// An example whose parameter dimension or shape length differs from the first's, or with
    /// non-finite values; a first example of more than [`LearnParams::MAX_PARAM_DIM`]
    /// components.
    pub fn push(&mut self, example: &Example) -> Result<Pushed, SetError> {
        let seq = ExampleSeq::new(vec![example.clone()])?;
        let problem = match &mut self.problem {
            Some(p) => {
                if seq.param_dim() != p.dim() {
                    return Err(SetError::NewExampleDimension {
                        expected: p.dim(),
                        found: seq.param_dim(),
                    });
                }
                if seq.shape_len() != self.points {
                    return Err(SetError::Data(DataError::ShapeLength {
                        index: p.len(),
                        expected: self.points,
                        found: seq.shape_len(),
                    }));
                }
                p.push(&example.param, &example.shape_flat());
                p
            }
            None => {
                if seq.param_dim() > LearnParams::MAX_PARAM_DIM {
                    return Err(SetError::ParamDimension {
                        found: seq.param_dim(),
                        max: LearnParams::MAX_PARAM_DIM,
                    });
                }
                self.points = seq.shape_len();
                self.problem.insert(Problem::new(&seq))
            }
        };
        let i = problem.len() - 1;
        let epsilon = self.params.params().epsilon;
        let rbf = &self.params.params().rbf;

        let mut scratch = vec![0.0; problem.width()];
        for (s, set) in self.sets.iter().enumerate() {
            if set.hull.contains(problem.param(i)) {
                set.network.net.eval_into(problem.param(i), &mut scratch)?;
                if problem.distance(&scratch, problem.appearance(i)) < epsilon {
                    self.redundant.push(i);
                    return Ok(Pushed::Redundant { set: s });
                }
            }
        }

        let mut still_open = Vec::new();
        for &s in &self.open {
            if let Some(proposal) = problem.propose(rbf, &self.sets[s], i, epsilon)? {
                proposal.apply(&mut self.sets[s]);
                still_open.push(s);
            }
        }
        self.open = still_open;
        if !self.open.is_empty() {
            return Ok(Pushed::Extended {
                count: self.open.len(),
            });
        }
        if problem.len() < problem.dim() + 2 {
            return Ok(Pushed::Unassigned);
        }
        match trajectory::grow_seed(problem, &self.params, i, problem.len())? {
            Some(c) => {
                self.open.push(self.sets.len());
                self.sets.push(c);
                Ok(Pushed::Seeded)
            }
            None => Ok(Pushed::Unassigned),
        }
    }

    /// Indices of the examples found redundant so far.
    #[must_use]
    pub fn redundant(&self) -> &[usize] {
        &self.redundant
    }

    /// The sets learned from the examples pushed so far.
    ///
    /// # Errors
    /// A set's region cannot be built (only with invalid internal state).
    pub fn finish(&self) -> Result<LearnedSets, SetError> {
        let Some(problem) = &self.problem else {
            return LearnedSets::from_candidates(&Problem::empty(), &self.params, 0, Vec::new());
        };
        let grown = self.sets.iter().cloned().map(Some).collect();
        LearnedSets::from_candidates(problem, &self.params, self.sets.len(), grown)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{toy_examples, walk};

    #[test]
    fn revisited_examples_are_redundant_and_sets_stay_within_epsilon() {
        // A walk that goes back and forth over one smooth region: once sets cover it, later
        // examples inside them are explained and ignored.
        let mut pts = walk(150, 0.4, 11);
        let back: Vec<[f64; 2]> = pts
            .iter()
            .rev()
            .map(|p| [p[0] + 0.013, p[1] - 0.007])
            .collect();
        pts.extend(back);
        let examples = toy_examples(&pts, 100.0);
        // The paper's compression holds for regions of the members; validated regions (the
        // default) interpolate from the examples they admit too.
        let params = LearnParams::new(0.5)
            .with_validity(crate::RegionRule::SupportRelative { step_multiple: 4.0 });
        let mut learner = Learner::new(params).unwrap();
        let mut outcomes = Vec::new();
        for ex in examples.examples() {
            outcomes.push(learner.push(ex).unwrap());
        }
        let redundant = outcomes
            .iter()
            .filter(|o| matches!(o, Pushed::Redundant { .. }))
            .count();
        assert_eq!(redundant, learner.redundant().len());
        assert!(
            redundant > 100,
            "{redundant} of {} redundant",
            outcomes.len()
        );
        assert!(outcomes.iter().any(|o| matches!(o, Pushed::Seeded)));
        let learned = learner.finish().unwrap();
        assert_eq!(learned.example_count(), examples.len());
        assert!(!learned.sets().is_empty());
        for set in learned.sets() {
            assert!(set.interior_error() < 0.5);
            for &r in learner.redundant() {
                assert!(
                    set.members().binary_search(&r).is_err(),
                    "redundant {r} joined a set"
                );
            }
        }
        let report = learned.report(&examples, 0);
        assert!(report.compression < 0.2, "{report:?}");
    }

    #[test]
    fn mismatched_examples_are_rejected() {
        let examples = toy_examples(&walk(5, 0.4, 1), 100.0);
        let mut learner = Learner::new(LearnParams::new(0.5)).unwrap();
        learner.push(&examples.examples()[0]).unwrap();
        let mut wrong = examples.examples()[1].clone();
        wrong.param.push(1.0);
        assert_eq!(
            learner.push(&wrong).unwrap_err(),
            SetError::NewExampleDimension {
                expected: 2,
                found: 3
            }
        );
        let mut short = examples.examples()[1].clone();
        short.shape.pop();
        assert!(matches!(
            learner.push(&short),
            Err(SetError::Data(DataError::ShapeLength { .. }))
        ));
        assert!(Learner::new(LearnParams::new(0.0)).is_err());
        assert!(
            Learner::new(LearnParams::new(1.0))
                .unwrap()
                .finish()
                .unwrap()
                .sets()
                .is_empty()
        );
    }
}
