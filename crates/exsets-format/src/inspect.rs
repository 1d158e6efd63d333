//! The learning report `exsets inspect --json` prints: a model's sets at a glance, with each
//! set's error bound, as one JSON document on standard output.

use std::io::{self, Write};

use exsets_core::LearnParams;
use exsets_core::sets::{BoundSource, ErrorBound, LearnDiagnostics, LearnReport};
use serde::Serialize;

/// What `exsets inspect --json` prints of a model.
#[derive(Debug, Serialize)]
pub struct InspectReport {
    /// Sets, coverage and compression.
    pub report: LearnReport,
    /// The learning parameters the model was learned with.
    pub params: LearnParams,
    /// Mean number of sets adjacent to a set.
    pub adjacency_mean_degree: f64,
    /// Most sets adjacent to one set.
    pub adjacency_max_degree: usize,
    /// What happened during learning.
    pub diagnostics: LearnDiagnostics,
    /// Per set, its error bound.
    pub bounds: Vec<BoundSummary>,
}

/// One set's [`ErrorBound`] in an [`InspectReport`].
#[derive(Debug, Serialize)]
pub struct BoundSummary {
    /// At the set's own examples.
    pub floor: f64,
    /// Growth `rate · d^power` at a distance `d` from the nearest example the set
    /// interpolates from; `null` for a set of one example.
    pub rate: Option<f64>,
    /// The power of the distance in the growth.
    pub power: f64,
    /// Growth `slope · h` at a distance `h` off the hull of the examples around the nearest
    /// one: the steepest change of the figure per unit of parameter between neighbours.
    pub slope: f64,
    /// The most the bound can be.
    pub ceiling: f64,
    /// The distance from the nearest example at which the bound reaches ε, amid the examples
    /// (`null`: never).
    pub reach_of_epsilon: Option<f64>,
    /// `leave_one_out`, or `cautious` where the leave-outs could not all be computed.
    pub estimate: &'static str,
}

impl BoundSummary {
    /// The summary of `bound` for a model learned at `epsilon`.
    #[must_use]
    pub fn of(bound: &ErrorBound, epsilon: f64) -> Self {
        let reach = bound.reach(epsilon);
        Self {
            floor: bound.floor(),
            rate: bound.rate(),
            power: bound.power(),
            slope: bound.slope(),
            ceiling: bound.ceiling(),
            reach_of_epsilon: reach.is_finite().then_some(reach),
            estimate: match bound.source() {
                BoundSource::LeaveOneOut => "leave_one_out",
                BoundSource::Cautious => "cautious",
            },
        }
    }
}

/// Writes `report` to `out` as pretty-printed JSON and a newline.
///
/// # Errors
/// The writer's error (a closed pipe, say), or a value JSON cannot represent (none is
/// expected: non-finite numbers are written as `null`).
pub fn write_inspect_json(mut out: impl Write, report: &InspectReport) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut out, report).map_err(io::Error::from)?;
    writeln!(out)
}
