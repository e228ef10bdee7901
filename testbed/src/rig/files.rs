//! The files a rig is built from ([`RigFiles`]), and the rig opened from them or, without
//! any, from the thesis's arm compiled in ([`Rig::open`]).

use super::bodies::Rig;
use super::options::RigOptions;
use crate::error::Result;
use std::path::PathBuf;

/// A robot's URDF and its muscle sidecar, as files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RigFiles {
    /// The URDF.
    pub urdf: PathBuf,
    /// The muscle sidecar.
    pub muscles: PathBuf,
}

impl Rig {
    /// The rig of `files`, or the thesis's arm ([`Rig::thesis`]) for `None`.
    pub fn open(files: Option<&RigFiles>, options: RigOptions) -> Result<Self> {
        match files {
            None => Self::thesis(options),
            Some(f) => Self::from_files(&f.urdf, &f.muscles, options),
        }
    }
}
