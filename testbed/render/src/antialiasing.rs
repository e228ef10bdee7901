//! The anti-aliasing modes a user picks (`--aa fxaa|msaa4|none`), and what each costs.

use std::fmt;
use std::str::FromStr;

use crate::error::{RenderError, invalid};

/// How edges are anti-aliased.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Antialiasing {
    /// FXAA as a GPU pass before the read-back ([`crate::fxaa`]): the default, as on a
    /// CPU rasteriser (llvmpipe) it costs a fraction of 4x MSAA.
    #[default]
    Fxaa,
    /// 4x multisampling, resolved on the GPU: the smoother edges, cheap on a real GPU and
    /// several times dearer than FXAA on llvmpipe (per-sample depth and colour work).
    Msaa4,
    /// None (hard, stair-stepped edges).
    None,
}

impl Antialiasing {
    /// Every mode, in the order of the command-line help.
    pub const ALL: [Antialiasing; 3] =
        [Antialiasing::Fxaa, Antialiasing::Msaa4, Antialiasing::None];

    /// MSAA samples (1 or 4).
    pub fn msaa_samples(self) -> u32 {
        match self {
            Antialiasing::Msaa4 => 4,
            Antialiasing::Fxaa | Antialiasing::None => 1,
        }
    }

    /// Whether the FXAA pass runs.
    pub fn fxaa(self) -> bool {
        self == Antialiasing::Fxaa
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Antialiasing::Fxaa => "fxaa",
            Antialiasing::Msaa4 => "msaa4",
            Antialiasing::None => "none",
        }
    }
}

/// Where the FXAA pass runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FxaaStage {
    /// On the GPU for a real GPU, on the CPU for a CPU rasteriser (llvmpipe, lavapipe),
    /// where the CPU pass is the cheaper (measured with `render_bench`: a full-screen
    /// shader pays the rasteriser's texel fetches for every pixel, the CPU pass only
    /// touches the edge pixels past a luma test).
    #[default]
    Auto,
    /// A full-screen shader pass before the read-back ([`crate::fxaa`]).
    Gpu,
    /// On the read-back frame, rows split over the cores ([`crate::fxaa_cpu`]).
    Cpu,
}

impl FxaaStage {
    /// `Auto` resolved for an adapter of type `device`.
    pub fn resolve(self, device: wgpu::DeviceType) -> FxaaStage {
        match (self, device) {
            (FxaaStage::Auto, wgpu::DeviceType::Cpu) => FxaaStage::Cpu,
            (FxaaStage::Auto, _) => FxaaStage::Gpu,
            (stage, _) => stage,
        }
    }
}

impl fmt::Display for Antialiasing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Antialiasing {
    type Err = RenderError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Antialiasing::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                invalid(
                    "anti-aliasing",
                    format!("must be fxaa, msaa4 or none, got {s:?}"),
                )
            })
    }
}
