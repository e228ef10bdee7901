//! `hydromuscle-testbed render`: a finished run rendered afterwards from its run folder.

use super::{Ended, print_video};
use crate::error::Result;
use crate::run::progress::Progress;
use crate::view::recorder::VideoOptions;

/// Renders a run folder afterwards and prints the render figures.
pub fn render(run: &std::path::Path, mut options: VideoOptions, quiet: bool) -> Result<Ended> {
    if options.video.is_none() && options.frames_dir.is_none() && options.png_every.is_none() {
        options.video = Some(run.join("video.mp4"));
    }
    if run.join(crate::run::frames::FRAMES_FILE).is_file()
        && let Some(w) = crate::run::folder::folder_status(run).warning(run)
    {
        eprintln!("warning: {w}");
    }
    let progress = Progress::new(quiet, 1);
    let name = run.file_name().map(|n| n.to_string_lossy().into_owned());
    let mut bar = None;
    let v = crate::view::replay::render_run_with(run, options, &mut |done, total| {
        bar.get_or_insert_with(|| progress.frames(name.as_deref().unwrap_or("render"), total))
            .set_position(done as u64);
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let v = v?;
    print_video(&v, "");
    if crate::run::interrupt::requested() {
        eprintln!(
            "interrupted: the render stopped after {} frames; the MP4 holds them",
            v.frames
        );
        return Ok(Ended::Interrupted);
    }
    Ok(Ended::Done)
}
