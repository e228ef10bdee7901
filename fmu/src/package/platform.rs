//! The platforms the archives carry a binary for, and the folder under `binaries/` each
//! FMI version names them by.
//!
//! FMI 3.0 (sec 2.5.1.4.1) names every platform by its tuple `<arch>-<sys>`. FMI 2.0.4
//! (sec 2.3) standardises `win64` and `linux64` for 64-bit x86 and, "for any other
//! platforms", the FMI 3.0 platform tuples: Linux ARM64 is `aarch64-linux` in both.

use crate::types::FmiVersion;

/// A platform of the archives' binaries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    /// Linux on 64-bit x86 (glibc).
    X86_64Linux,
    /// Windows on 64-bit x86.
    X86_64Windows,
    /// Linux on 64-bit ARM (glibc).
    Aarch64Linux,
}

impl Platform {
    /// Every platform the archives are built for, in the order they are listed.
    pub const ALL: [Platform; 3] = [
        Platform::X86_64Linux,
        Platform::X86_64Windows,
        Platform::Aarch64Linux,
    ];

    /// The FMI 3 platform tuple (`x86_64-linux`, `x86_64-windows`, `aarch64-linux`).
    pub fn tuple(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "x86_64-linux",
            Platform::X86_64Windows => "x86_64-windows",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The platform with FMI 3 tuple `tuple`.
    pub fn from_tuple(tuple: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.tuple() == tuple)
    }

    /// The folder under `binaries/` that holds this platform's library in an archive of
    /// `version`.
    pub fn folder(self, version: FmiVersion) -> &'static str {
        match (version, self) {
            (FmiVersion::Fmi2, Platform::X86_64Linux) => "linux64",
            (FmiVersion::Fmi2, Platform::X86_64Windows) => "win64",
            _ => self.tuple(),
        }
    }

    /// File name extension of the shared library, with the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Platform::X86_64Windows => ".dll",
            Platform::X86_64Linux | Platform::Aarch64Linux => ".so",
        }
    }

    /// The Rust target that builds the library (scripts/build-fmu.sh).
    pub fn rust_target(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "x86_64-unknown-linux-gnu",
            Platform::X86_64Windows => "x86_64-pc-windows-gnu",
            Platform::Aarch64Linux => "aarch64-unknown-linux-gnu",
        }
    }

    /// Name for people: "Linux x86-64", "Windows x86-64", "Linux ARM64".
    pub fn description(self) -> &'static str {
        match self {
            Platform::X86_64Linux => "Linux x86-64",
            Platform::X86_64Windows => "Windows x86-64",
            Platform::Aarch64Linux => "Linux ARM64",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_are_the_ones_each_version_prescribes() {
        let folders = |v| Platform::ALL.map(|p| p.folder(v));
        assert_eq!(
            folders(FmiVersion::Fmi2),
            ["linux64", "win64", "aarch64-linux"]
        );
        assert_eq!(
            folders(FmiVersion::Fmi3),
            ["x86_64-linux", "x86_64-windows", "aarch64-linux"]
        );
        for p in Platform::ALL {
            assert_eq!(Platform::from_tuple(p.tuple()), Some(p));
        }
        assert_eq!(Platform::from_tuple("x86_64-darwin"), None);
    }
}
