//! The fuzz targets: one function per target, dispatched by [`Target`].

mod files;
mod input;
mod rbf;
mod regions;
mod sets;
mod warp;

use arbitrary::Unstructured;

/// One fuzz target. The instrumented binary of `fuzz/fuzz_targets/<name>.rs` calls
/// [`Target::run`] on every input the fuzzer makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Target {
    /// An examples file through the command line's loader; save → load → save is checked to
    /// be byte-identical.
    ExamplesFile,
    /// A model file (a learned model, mutated) through the command line's loader, and its
    /// `learned` part straight into [`exsets_core::SetModel::new`]; loaded models answer
    /// queries and round-trip byte-identically.
    ModelFile,
    /// RBF and cardinal-RBF fits and evaluations on arbitrary finite and non-finite inputs.
    Rbf,
    /// Convex hulls and support regions: construction, containment and nearest points.
    Hull,
    /// Set learning (trajectory, unordered, incremental) on small arbitrary sequences, then
    /// queries on the model.
    Sets,
    /// Canonical meshes, textures and warps on arbitrary contours, meshes and images.
    Warp,
}

impl Target {
    /// Every target, in the order the README lists them.
    pub const ALL: [Self; 6] = [
        Self::ExamplesFile,
        Self::ModelFile,
        Self::Rbf,
        Self::Hull,
        Self::Sets,
        Self::Warp,
    ];

    /// The target's name: its binary under `fuzz/fuzz_targets/` and its folder under
    /// `fuzz/regressions/`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::ExamplesFile => "examples_file",
            Self::ModelFile => "model_file",
            Self::Rbf => "rbf",
            Self::Hull => "hull",
            Self::Sets => "sets",
            Self::Warp => "warp",
        }
    }

    /// The target with this [`Target::name`].
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == name)
    }

    /// Runs the target on one input.
    ///
    /// # Panics
    /// When the code under test panics or an invariant it promises does not hold: that is
    /// what the fuzzer looks for.
    pub fn run(self, data: &[u8]) {
        let mut u = Unstructured::new(data);
        // Running out of bytes ends an input early; that is not a finding.
        let _ = match self {
            Self::ExamplesFile => files::examples_file(&mut u),
            Self::ModelFile => files::model_file(&mut u),
            Self::Rbf => rbf::rbf(&mut u),
            Self::Hull => regions::hull(&mut u),
            Self::Sets => sets::sets(&mut u),
            Self::Warp => warp::warp(&mut u),
        };
    }
}
