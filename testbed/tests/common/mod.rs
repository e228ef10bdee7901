//! What the command-line tests share: the binary, a scratch folder, a command's output
//! as text, a refused command's stderr and a shipped scenario file. Each test file uses
//! some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary under test.
pub fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hydromuscle-testbed"))
}

/// An empty scratch folder `name` under the target's test folder.
pub fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("testbed-cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A command's stdout and stderr as text.
pub fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Runs `cmd`, asserts that it fails and returns its stderr.
pub fn refused(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    let (_, stderr) = text(&out);
    assert!(!out.status.success(), "it ran: {stderr}");
    stderr
}

/// The text of the shipped scenario file `name`.
pub fn shipped(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios")
            .join(name),
    )
    .unwrap()
}

/// The buckling demo (constant tensions: no archive needed) with `duration` and `name`.
pub fn demo(dir: &Path, file: &str, name: &str, duration: f64) -> PathBuf {
    let p = dir.join(file);
    std::fs::write(
        &p,
        shipped("buckling_demo_constant.toml")
            .replace("duration = 2.0", &format!("duration = {duration:?}"))
            .replace(
                "name = \"buckling_demo_constant\"",
                &format!("name = \"{name}\""),
            ),
    )
    .unwrap();
    p
}
