//! [`LearnConfig`]: what the viewer learns its model from, as the side panel edits it.

use armsim::Preset;
use exsets_core::{
    LearnParams, RegionRule,
    rbf::{Kernel, Tail},
    sets::Seeds,
};

/// The built-in scene, walk and learning parameters a model is learned from.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnConfig {
    /// The arm scene.
    pub preset: Preset,
    /// Length of the realistic walk the examples come from.
    pub samples: usize,
    /// The walk's seed.
    pub seed: u64,
    /// Set learning (ε, seeds, kernel and tail, region rule, centres).
    pub params: LearnParams,
    /// Render the examples and build the image model (the textured arm and PNG export).
    pub images: bool,
}

impl Default for LearnConfig {
    /// The paper's Fig. 1 scene, a 1,500-example walk (seed 1), ε = 1 px and the library's
    /// other defaults, with images.
    fn default() -> Self {
        Self {
            preset: Preset::Paper,
            samples: 1500,
            seed: 1,
            params: LearnParams::new(1.0),
            images: true,
        }
    }
}

/// The kernels offered in the side panel, by name; shape parameters are edited separately.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum KernelChoice {
    Linear,
    ThinPlate,
    Cubic,
    Gaussian,
    Multiquadric,
    InverseMultiquadric,
}

impl KernelChoice {
    pub(crate) const ALL: [Self; 6] = [
        Self::Linear,
        Self::ThinPlate,
        Self::Cubic,
        Self::Gaussian,
        Self::Multiquadric,
        Self::InverseMultiquadric,
    ];

    pub(crate) fn of(kernel: Kernel) -> Self {
        match kernel {
            Kernel::ThinPlate => Self::ThinPlate,
            Kernel::Cubic => Self::Cubic,
            Kernel::Gaussian { .. } => Self::Gaussian,
            Kernel::Multiquadric { .. } => Self::Multiquadric,
            Kernel::InverseMultiquadric { .. } => Self::InverseMultiquadric,
            _ => Self::Linear,
        }
    }

    /// The kernel, with shape parameter `epsilon` where it takes one.
    pub(crate) fn kernel(self, epsilon: f64) -> Kernel {
        match self {
            Self::Linear => Kernel::Linear,
            Self::ThinPlate => Kernel::ThinPlate,
            Self::Cubic => Kernel::Cubic,
            Self::Gaussian => Kernel::Gaussian { epsilon },
            Self::Multiquadric => Kernel::Multiquadric { epsilon },
            Self::InverseMultiquadric => Kernel::InverseMultiquadric { epsilon },
        }
    }

    pub(crate) fn has_shape(self) -> bool {
        matches!(
            self,
            Self::Gaussian | Self::Multiquadric | Self::InverseMultiquadric
        )
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear r",
            Self::ThinPlate => "thin plate r² ln r",
            Self::Cubic => "cubic r³",
            Self::Gaussian => "gaussian",
            Self::Multiquadric => "multiquadric",
            Self::InverseMultiquadric => "inverse multiquadric",
        }
    }
}

/// The kernel's shape parameter, or `None` for kernels without one.
pub(crate) fn kernel_shape(kernel: Kernel) -> Option<f64> {
    match kernel {
        Kernel::Gaussian { epsilon }
        | Kernel::Multiquadric { epsilon }
        | Kernel::InverseMultiquadric { epsilon } => Some(epsilon),
        _ => None,
    }
}

pub(crate) fn tail_name(tail: Tail) -> &'static str {
    match tail {
        Tail::None => "none",
        Tail::Constant => "constant",
        Tail::Affine => "affine",
        _ => "other",
    }
}

/// The region rules offered in the panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ValidityChoice {
    ConvexHull,
    Support,
    SupportRelative,
    Validated,
    ValidatedCore,
}

impl ValidityChoice {
    pub(crate) const ALL: [Self; 5] = [
        Self::Validated,
        Self::ValidatedCore,
        Self::SupportRelative,
        Self::Support,
        Self::ConvexHull,
    ];

    pub(crate) fn of(mode: RegionRule) -> Self {
        match mode {
            RegionRule::ConvexHull => Self::ConvexHull,
            RegionRule::Support { .. } => Self::Support,
            RegionRule::Validated => Self::Validated,
            RegionRule::ValidatedCore => Self::ValidatedCore,
            _ => Self::SupportRelative,
        }
    }

    /// The mode, with `value` as its edge length or step multiple.
    pub(crate) fn mode(self, value: f64) -> RegionRule {
        match self {
            Self::ConvexHull => RegionRule::ConvexHull,
            Self::Validated => RegionRule::Validated,
            Self::ValidatedCore => RegionRule::ValidatedCore,
            Self::Support => RegionRule::Support { max_edge: value },
            Self::SupportRelative => RegionRule::SupportRelative {
                step_multiple: value,
            },
        }
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::ConvexHull => "convex hull (paper)",
            Self::Validated => "validated (default)",
            Self::ValidatedCore => "validated, no margin",
            Self::Support => "support, edge in px",
            Self::SupportRelative => "support, edge in steps",
        }
    }
}

/// The edge length or step multiple of a region rule (`None` for the convex hull and the
/// validated regions).
pub(crate) fn validity_value(mode: RegionRule) -> Option<f64> {
    match mode {
        RegionRule::Support { max_edge } => Some(max_edge),
        RegionRule::SupportRelative { step_multiple } => Some(step_multiple),
        _ => None,
    }
}

/// The seeding's spacing: `Every(n)` as `n`, `Count(k)` turned into the spacing it gives.
pub(crate) fn seed_spacing(seeds: Seeds, samples: usize) -> usize {
    match seeds {
        Seeds::Count(k) => (samples / k.max(1)).max(1),
        Seeds::Every(n) => n,
        _ => 8,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_choices_round_trip() {
        for c in KernelChoice::ALL {
            let k = c.kernel(0.5);
            assert_eq!(KernelChoice::of(k), c);
            assert_eq!(kernel_shape(k).is_some(), c.has_shape());
        }
    }

    #[test]
    fn validity_choices_round_trip() {
        for c in ValidityChoice::ALL {
            let m = c.mode(6.0);
            assert_eq!(ValidityChoice::of(m), c);
            let valued = !matches!(
                c,
                ValidityChoice::ConvexHull
                    | ValidityChoice::Validated
                    | ValidityChoice::ValidatedCore
            );
            assert_eq!(validity_value(m).is_some(), valued);
        }
        assert_eq!(seed_spacing(Seeds::Count(10), 1500), 150);
        assert_eq!(seed_spacing(Seeds::Every(8), 1500), 8);
    }
}
