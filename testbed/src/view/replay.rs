//! Rendering a run afterwards from its run folder: the frame log `frames.csv`
//! ([`crate::run::frames`]) gives each frame's elbow angle and carriage coordinate, from which
//! the thesis rig (URDF + sidecar) is posed; the chords follow from the posed end caps,
//! the buckled shapes of slack fibers from the recorded own lengths ([`crate::rig::buckling`]),
//! and the overlay from the recorded figures. The frames match those a live `--video`
//! run renders at the same instants.

use crate::error::Result;
use crate::rig::{Chord, Rig};
use crate::run::frames::FrameRecord;
use crate::run::recorded::RecordedRun;
use crate::view::recorder::{VideoOptions, VideoRecorder, VideoSummary};
use std::path::Path;

/// A recorded run with the rig it is drawn on.
pub struct Replay {
    /// The frame log.
    pub run: RecordedRun,
    rig: Rig,
    chords: Vec<Chord>,
}

impl Replay {
    /// Reads `<run_dir>/frames.csv` and builds the run's rig.
    pub fn open(run_dir: &Path) -> Result<Self> {
        let run = RecordedRun::read(run_dir)?;
        let rig = run.rig()?;
        Ok(Self {
            run,
            rig,
            chords: Vec::new(),
        })
    }

    /// Poses the rig as recorded in frame `index` and returns it, its chords and the record.
    pub fn pose(&mut self, index: usize) -> Result<(&Rig, &[Chord], &FrameRecord)> {
        let record = self.run.frames.get(index).ok_or_else(|| {
            crate::error::TestbedError::invalid(
                "frame index",
                index,
                format!("the log holds {} frames", self.run.frames.len()),
            )
        })?;
        self.rig.set_pose(record.angle, record.carriage)?;
        self.rig.chords(&mut self.chords);
        Ok((&self.rig, &self.chords, record))
    }

    /// Renders the recorded frames `picks` (from [`RecordedRun::frames_for`]) into
    /// `recorder` (MP4 and/or PNGs as its options say), calling `on_frame(done, total)`
    /// after each; stops early on SIGINT / SIGTERM ([`crate::run::interrupt`]), leaving the
    /// recorder to finish the MP4 with the frames so far.
    pub fn render(
        &mut self,
        recorder: &mut VideoRecorder,
        picks: &[usize],
        on_frame: &mut dyn FnMut(usize, usize),
    ) -> Result<()> {
        for (k, &i) in picks.iter().enumerate() {
            if crate::run::interrupt::requested() {
                break;
            }
            let (rig, chords, record) = self.pose(i)?;
            recorder.push_frame(rig, chords, &record.outputs, &record.info)?;
            on_frame(k + 1, picks.len());
        }
        Ok(())
    }
}

/// Renders the run in `run_dir` as `options` say (PNG frames default to
/// `<run_dir>/frames/` when only `png_every` is given) and returns what was written.
pub fn render_run(run_dir: &Path, options: VideoOptions) -> Result<VideoSummary> {
    render_run_with(run_dir, options, &mut |_, _| {})
}

/// As [`render_run`], calling `on_frame(done, total)` after each frame (a progress bar).
pub fn render_run_with(
    run_dir: &Path,
    mut options: VideoOptions,
    on_frame: &mut dyn FnMut(usize, usize),
) -> Result<VideoSummary> {
    let mut replay = Replay::open(run_dir)?;
    if options.frames_dir.is_none() && (options.png_every.is_some() || options.video.is_none()) {
        options.frames_dir = Some(run_dir.join("frames"));
    }
    // a frame rate the log cannot give is refused before any file is made
    options.validate()?;
    let picks = replay.run.frames_for(options.fps)?;
    let mut recorder = VideoRecorder::new(options, replay.run.meta.supply_pressure)?;
    replay.render(&mut recorder, &picks, on_frame)?;
    recorder.finish()
}
