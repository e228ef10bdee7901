//! What the command line's subcommands do and print (`hydromuscle-testbed run`,
//! `render`, `list`, `hold`; `bench` is [`crate::bench`]):
//!
//! - `run.rs`: scenario files run, several in parallel, or one rendered while it runs;
//! - `render.rs`: a run folder rendered afterwards;
//! - `list.rs`: the scenarios of a folder;
//! - `hold.rs`: the equilibrium tension at each thesis load and angle against m g L / R;
//! - `view.rs`: a run folder's Rerun recording, opened in the native or web viewer.

mod hold;
mod list;
mod render;
mod run;
mod view;

pub use hold::hold;
pub use list::list;
pub use render::render;
pub use run::{load_scenarios, record_runs, run_set, run_video};
pub use view::{ViewOptions, record_run, view, web_command};

use crate::scenario::RunSummary;
use crate::view::recorder::VideoSummary;

/// What a finished `run` or `render` tells the shell: success, or stopped by a signal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// It ran to the end.
    Done,
    /// SIGINT / SIGTERM stopped it.
    Interrupted,
}

/// Prints the stderr notice of an interrupted run.
fn say_interrupted(s: &RunSummary, out: &std::path::Path) {
    eprintln!(
        "interrupted: {} stopped at t = {:.3} s of {} s; {} holds the run so far \
         (summary.json: \"status\": \"interrupted\")",
        s.name,
        s.simulated_time,
        s.duration,
        out.join(&s.name).display()
    );
}

/// Prints the figures of a render (`rate` says what its frame rate covers).
fn print_video(v: &VideoSummary, rate: &str) {
    println!(
        "video: {} frames {}x{} {} on {}: {:.1} s wall, {:.1} frames/s{rate}, render {:.1} \
         ms/frame, encoder hand-off and PNGs {:.1} ms/frame",
        v.frames,
        v.width,
        v.height,
        v.antialiasing(),
        v.adapter,
        v.wall_s,
        v.pipeline_fps,
        1e3 * v.render_s / v.frames.max(1) as f64,
        1e3 * v.output_s / v.frames.max(1) as f64,
    );
    if let Some(p) = &v.video {
        println!(
            "  {}: {} frames, {:.2} s, {:.1} MB",
            p.display(),
            v.video_frames,
            v.video_duration_s,
            v.video_bytes as f64 / 1e6
        );
    }
    if let Some(first) = v.pngs.first() {
        println!("  {} PNG frames, first {}", v.pngs.len(), first.display());
    }
}
