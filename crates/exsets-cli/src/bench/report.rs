//! The bench's report.json schema: per scene, every method's scores; the scaling table; the
//! machine it ran on.

use serde::Serialize;

use super::images::ImageReport;
use super::scenes::Role;
use super::score::MethodScore;

#[derive(Debug, Serialize)]
pub(crate) struct SceneReport {
    pub(crate) name: String,
    pub(crate) role: Role,
    pub(crate) examples: usize,
    pub(crate) queries: usize,
    pub(crate) queries_in_hull: usize,
    pub(crate) support_max_edge_px: f64,
    /// Every method at ε = 1 px.
    pub(crate) methods: Vec<MethodScore>,
    /// The set methods at the other ε of the sweep (the frontier adds `methods`).
    pub(crate) sweep: Vec<MethodScore>,
    /// Synthesized images against the true renders (arm scenes).
    pub(crate) images: Option<ImageReport>,
}

#[derive(Debug, Serialize)]
pub(crate) struct ScalingRow {
    /// The walk's scene: `paper` (2-D hand parameter) or `rail` (3-D).
    pub(crate) scene: &'static str,
    pub(crate) examples: usize,
    pub(crate) validity: String,
    pub(crate) learn_time_s: f64,
    pub(crate) sets: usize,
}

#[derive(Debug, Serialize)]
pub(crate) struct Report {
    pub(crate) quick: bool,
    pub(crate) command: String,
    /// Rayon's worker threads in this run.
    pub(crate) threads: usize,
    /// The machine: CPU model (from `/proc/cpuinfo` where there is one) and logical CPUs.
    pub(crate) machine: String,
    pub(crate) scenes: Vec<SceneReport>,
    pub(crate) scaling: Vec<ScalingRow>,
}

/// The CPU model and the number of logical CPUs, for the report.
pub(crate) fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned());
    let cpus = std::thread::available_parallelism().map_or(0, std::num::NonZero::get);
    format!("{model}, {cpus} logical CPUs")
}
