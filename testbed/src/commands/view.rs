//! `hydromuscle-testbed view RUN_FOLDER`: the run folder's Rerun recording
//! ([`crate::view::rerun_recording`]; `<run>/recording.rrd` unless `--out`), then opened:
//! in the pinned native viewer where a display exists, in its web viewer served on
//! 127.0.0.1 with `--web` (the address is printed; the page and the data come from this
//! machine only), or sent to a viewer that is already open with `--connect`. `run --rerun`
//! writes the same recording when a run finishes ([`record_run`]).

use super::Ended;
use crate::error::{Result, TestbedError};
use crate::view::rerun_recording::{
    RECORDING_FILE, RecordingTarget, write_recording, writer_python,
};
use std::path::{Path, PathBuf};
use std::process::Command;

/// How `view` shows the recording.
#[derive(Clone, Debug, Default)]
pub struct ViewOptions {
    /// Write the recording here (default `<run>/recording.rrd`).
    pub out: Option<PathBuf>,
    /// Serve the web viewer on 127.0.0.1 instead of opening the native one.
    pub web: bool,
    /// Web viewer's HTTP port (its gRPC server takes the next one).
    pub web_port: u16,
    /// Send the recording to the viewer at this gRPC URL instead.
    pub connect: Option<String>,
    /// Only write the file.
    pub no_open: bool,
}

/// The pinned viewer (`rerun` beside the writer's Python).
fn viewer() -> Result<PathBuf> {
    let python = writer_python()?;
    let rerun = python.with_file_name("rerun");
    if rerun.is_file() {
        Ok(rerun)
    } else {
        Err(TestbedError::Rerun(format!(
            "no viewer: {} not found (rerun-sdk 0.36.3 installs it: ./scripts/setup.sh)",
            rerun.display()
        )))
    }
}

/// The scenario file of the run named `name`, if the shipped scenarios have it.
fn scenario_of(run: &Path) -> Option<PathBuf> {
    let name = run.file_name()?;
    crate::scenario::resolve(Path::new(name)).ok()
}

/// Writes the recording of `run` as `options` say and opens it.
pub fn view(run: &Path, options: &ViewOptions) -> Result<Ended> {
    let file = options
        .out
        .clone()
        .unwrap_or_else(|| run.join(RECORDING_FILE));
    let target = RecordingTarget {
        file: Some(file.clone()),
        connect: options.connect.clone(),
        scenario: scenario_of(run),
    };
    println!("{}", write_recording(run, &target)?);
    if options.no_open || options.connect.is_some() {
        println!("open it with: {} {}", viewer()?.display(), file.display());
        return Ok(Ended::Done);
    }
    if options.web {
        return serve_web(&file, options.web_port);
    }
    let display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|d| !d.is_empty()));
    if !display {
        println!(
            "no display here: serve it in a browser with `hydromuscle-testbed view {} --web`, \
             or open {} where there is one (`rerun {}`)",
            run.display(),
            file.display(),
            file.display()
        );
        return Ok(Ended::Done);
    }
    let status = Command::new(viewer()?)
        .arg(&file)
        .env("RERUN_ANALYTICS", "0")
        .status()
        .map_err(|e| TestbedError::Rerun(format!("the viewer did not start: {e}")))?;
    if !status.success() {
        return Err(TestbedError::Rerun(format!(
            "the viewer ended with {status}"
        )));
    }
    Ok(Ended::Done)
}

/// The command line that serves `file` in the web viewer on 127.0.0.1:`port`.
pub fn web_command(file: &Path, port: u16) -> Result<Command> {
    let mut cmd = Command::new(viewer()?);
    cmd.arg("--serve-web")
        .args(["--bind", "127.0.0.1"])
        .args(["--web-viewer-port", &port.to_string()])
        .args(["--port", &(port + 1).to_string()])
        .arg(file)
        .env("RERUN_ANALYTICS", "0");
    Ok(cmd)
}

/// Serves `file` in the web viewer until the viewer process ends (Ctrl-C).
fn serve_web(file: &Path, port: u16) -> Result<Ended> {
    println!(
        "web viewer: http://127.0.0.1:{port}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{}%2Fproxy \
         (serving {}; Ctrl-C stops it)",
        port + 1,
        file.display()
    );
    let status = web_command(file, port)?
        .status()
        .map_err(|e| TestbedError::Rerun(format!("the web viewer did not start: {e}")))?;
    if crate::run::interrupt::requested() || !status.success() && status.code().is_none() {
        return Ok(Ended::Done);
    }
    if !status.success() {
        return Err(TestbedError::Rerun(format!(
            "the web viewer ended with {status}"
        )));
    }
    Ok(Ended::Done)
}

/// `run --rerun [FILE]`: the recording of the finished run folder `run` (default
/// `<run>/recording.rrd`), of scenario file `scenario`; prints the command that opens it.
pub fn record_run(run: &Path, file: Option<&Path>, scenario: &Path) -> Result<()> {
    let file = file.map_or_else(|| run.join(RECORDING_FILE), Path::to_path_buf);
    let target = RecordingTarget {
        file: Some(file.clone()),
        connect: None,
        scenario: Some(scenario.to_path_buf()),
    };
    println!("{}", write_recording(run, &target)?);
    println!(
        "open it with: hydromuscle-testbed view {} (or {} {})",
        run.display(),
        viewer()?.display(),
        file.display()
    );
    Ok(())
}
