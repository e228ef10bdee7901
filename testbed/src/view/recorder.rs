//! Rendering a run while it goes: [`VideoRecorder`] watches a scenario run
//! ([`crate::run::observer::RunObserver`]) and, once every 1/fps s of simulated time, builds the
//! scene of the rig ([`crate::view::rig_scene::SceneBuilder`]), renders it off-screen and pushes it
//! to an H.264 MP4 (encoded on its own thread) and/or writes PNG snapshots.
//!
//! The default camera ([`CameraPreset::Side`]) composes three parts: the whole rig in the
//! left [`crate::view::rig_scene::SIDE_FRACTION`] of the frame, a close-up of the bundle rendered by a
//! second renderer into the right column (so the fibers, their swelling and buckling read
//! clearly: at 720p the fibers take ~190 x 270 px there, ~70 x 145 px in the whole-rig
//! view), and the overlay under the inset, off the rig (its font down to 80 % where the
//! column is narrow). A frame too small for the overlay's lines to fit that column even
//! so (at 16:9, 320 x 180) gets the [`CameraPreset::Wide`] view instead: one whole-rig
//! view, the overlay top left.
//!
//! With [`VideoOptions::overlap`] (the command line's default) the renderers, the MP4
//! writer and the PNGs move onto a render thread behind a one-frame queue
//! (the private `frame_sink` module): the next frame's physics runs while this one renders. Without
//! it each frame is drawn on the run's thread and [`VideoRecorder::last_frame`] is the
//! frame just pushed.

use crate::error::{Result, TestbedError};
use crate::rig::Rig;
use crate::run::observer::{RunObserver, StepView};
use crate::view::frame_sink::{FrameSink, Inset, Job, SinkThread};
use crate::view::rig_scene::{CameraPreset, FrameInfo, SceneBuilder};
use hydromuscle_render::{
    Antialiasing, Image, RenderSettings, Renderer, VideoSettings, VideoStats, VideoWriter,
};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// What to render during a run.
#[derive(Clone, Debug, PartialEq)]
pub struct VideoOptions {
    /// MP4 file to write (none: PNG snapshots only).
    pub video: Option<PathBuf>,
    /// Frames per second of simulated time.
    pub fps: f64,
    /// Image width, pixels (even).
    pub width: u32,
    /// Image height, pixels (even).
    pub height: u32,
    /// MSAA samples, 1 or 4 (default 1: see [`Antialiasing`]).
    pub msaa: u32,
    /// FXAA pass on the GPU (default on: with `msaa: 1`, edge anti-aliasing at a fraction
    /// of MSAA's cost on CPU renderers).
    pub fxaa: bool,
    /// Overlap rendering with the run (see the module docs): frames are drawn on a render
    /// thread while the next one is simulated. Off by default in the library (the last
    /// frame is then the one just pushed); on in the command line.
    pub overlap: bool,
    /// Camera.
    pub camera: CameraPreset,
    /// Folder for PNG snapshots `frame_<k>.png` (k: frame number).
    pub frames_dir: Option<PathBuf>,
    /// Simulated time between PNG snapshots, s (none: every frame when `frames_dir` is
    /// set). The first frame is always written.
    pub png_every: Option<f64>,
}

impl Default for VideoOptions {
    fn default() -> Self {
        Self {
            video: None,
            fps: 30.0,
            width: 1280,
            height: 720,
            msaa: Antialiasing::default().msaa_samples(),
            fxaa: Antialiasing::default().fxaa(),
            overlap: false,
            camera: CameraPreset::Side,
            frames_dir: None,
            png_every: None,
        }
    }
}

impl VideoOptions {
    /// Sets the anti-aliasing to `aa` (`msaa` and `fxaa`).
    pub fn with_antialiasing(mut self, aa: Antialiasing) -> Self {
        self.msaa = aa.msaa_samples();
        self.fxaa = aa.fxaa();
        self
    }

    /// Checks the options' domains.
    pub fn validate(&self) -> Result<()> {
        if !(self.fps.is_finite() && self.fps > 0.0 && self.fps <= 240.0) {
            return Err(TestbedError::invalid(
                "fps",
                self.fps,
                "must be in (0, 240]",
            ));
        }
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if !(16..=4096).contains(&v) || v % 2 != 0 {
                return Err(TestbedError::invalid(
                    name,
                    v,
                    "must be even and in 16..=4096 pixels",
                ));
            }
        }
        if self.msaa != 1 && self.msaa != 4 {
            return Err(TestbedError::invalid("msaa", self.msaa, "must be 1 or 4"));
        }
        if let Some(e) = self.png_every {
            crate::error::positive("png_every", e)?;
        }
        if self.video.is_none() && self.frames_dir.is_none() {
            return Err(TestbedError::invalid(
                "video",
                "none",
                "give a video file or a frames folder",
            ));
        }
        Ok(())
    }
}

/// Timings and counts of a recorded run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VideoSummary {
    /// Frames rendered.
    pub frames: u64,
    /// PNG snapshots written.
    pub pngs: Vec<PathBuf>,
    /// The MP4 file, frames and duration the encoder reports.
    pub video: Option<PathBuf>,
    /// Frames in the MP4.
    pub video_frames: u64,
    /// MP4 duration, s.
    pub video_duration_s: f64,
    /// MP4 size, bytes.
    pub video_bytes: u64,
    /// Image size and MSAA.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// MSAA samples.
    pub msaa: u32,
    /// FXAA pass on.
    pub fxaa: bool,
    /// Graphics adapter used.
    pub adapter: String,
    /// Wall time of the whole run (physics + FMU + render + encode), s.
    pub wall_s: f64,
    /// Frames per wall second of the whole pipeline.
    pub pipeline_fps: f64,
    /// Wall time spent building scenes and rendering, s.
    pub render_s: f64,
    /// Of `render_s`: waiting for the rasteriser (draw, FXAA) to finish frames, s.
    pub render_wait_s: f64,
    /// Wall time spent handing frames to the encoder (blocks while it is behind) and
    /// writing PNGs, s.
    pub output_s: f64,
}

impl VideoSummary {
    /// The anti-aliasing in words: `FXAA`, `MSAA 4`, `MSAA 4 + FXAA` or `no AA`.
    pub fn antialiasing(&self) -> String {
        match (self.msaa > 1, self.fxaa) {
            (false, true) => "FXAA".into(),
            (true, false) => format!("MSAA {}", self.msaa),
            (true, true) => format!("MSAA {} + FXAA", self.msaa),
            (false, false) => "no AA".into(),
        }
    }
}

/// Renders frames of a run (see the module docs).
pub struct VideoRecorder {
    options: VideoOptions,
    builder: Option<SceneBuilder>,
    supply_pa: f64,
    next_frame: f64,
    next_png: f64,
    frames: u64,
    started: Instant,
    chords: Vec<crate::rig::Chord>,
    /// The camera drawn: the options' own, but [`CameraPreset::Wide`] for a `side` frame
    /// too small for its inset and overlay column.
    camera: CameraPreset,
    /// The inset and the overlay region under it (side layout), kept here as the
    /// renderers may be on their own thread.
    inset_layout: Option<([u32; 4], [u32; 4])>,
    adapter: String,
    sink: Sink,
}

/// Where the frames are drawn: on this thread, or on a render thread (overlap).
enum Sink {
    Here(Box<FrameSink>),
    Thread(SinkThread),
}

impl VideoRecorder {
    /// Opens the renderer (and the MP4 file) for a run whose colour map tops out at the
    /// supply pressure `supply_pa` (Pa).
    pub fn new(options: VideoOptions, supply_pa: f64) -> Result<Self> {
        options.validate()?;
        crate::error::positive("supply pressure", supply_pa)?;
        let renderer = Renderer::new(RenderSettings {
            width: options.width,
            height: options.height,
            msaa_samples: options.msaa,
            fxaa: options.fxaa,
            fxaa_stage: hydromuscle_render::FxaaStage::Auto,
        })?;
        if let Some(dir) = &options.frames_dir {
            std::fs::create_dir_all(dir).map_err(TestbedError::write(dir))?;
        }
        let writer = match &options.video {
            Some(path) => {
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(TestbedError::write(dir))?;
                }
                Some(VideoWriter::create(
                    path,
                    VideoSettings {
                        width: options.width,
                        height: options.height,
                        fps: options.fps as f32,
                        // ~6.5 Mbit/s at 720p30, scaled with the pixel rate
                        bitrate: ((options.width * options.height) as f64 * options.fps * 0.24)
                            .max(100e3) as u32,
                    },
                )?)
            }
            None => None,
        };
        let inset = if options.camera == CameraPreset::Side {
            Inset::new(options.width, options.height, options.msaa, options.fxaa)?
        } else {
            None
        };
        // the whole view's pixels under the inset are drawn over: its CPU FXAA skips them
        // (a fifth of a 720p frame's pass; the frames are the same)
        let mut renderer = renderer;
        renderer.set_covered(
            inset
                .as_ref()
                .map(|i| [i.at.0, i.at.1, i.image.width, i.image.height]),
        );
        let camera = match (options.camera, &inset) {
            (CameraPreset::Side, None) => CameraPreset::Wide,
            (c, _) => c,
        };
        let inset_layout = inset.as_ref().map(|i| {
            (
                [i.at.0, i.at.1, i.image.width, i.image.height],
                i.overlay_region,
            )
        });
        let adapter = renderer.adapter();
        let here = FrameSink {
            image: Image::new(options.width, options.height),
            renderer,
            inset,
            writer,
            pngs: Vec::new(),
            keep_last: !options.overlap,
            render: Duration::ZERO,
            output: Duration::ZERO,
        };
        let sink = if options.overlap {
            Sink::Thread(SinkThread::start(here)?)
        } else {
            Sink::Here(Box::new(here))
        };
        Ok(Self {
            options,
            builder: None,
            supply_pa,
            next_frame: 0.0,
            next_png: 0.0,
            frames: 0,
            started: Instant::now(),
            chords: Vec::new(),
            camera,
            inset_layout,
            adapter,
            sink,
        })
    }

    /// The adapter the renderer uses (name and backend).
    pub fn adapter(&self) -> String {
        self.adapter.clone()
    }

    /// The renderer (for its settings, statistics and overlay placement); `None` while
    /// the frames render on their own thread ([`VideoOptions::overlap`]).
    pub fn renderer(&self) -> Option<&Renderer> {
        match &self.sink {
            Sink::Here(s) => Some(&s.renderer),
            Sink::Thread(_) => None,
        }
    }

    /// The camera the frames are drawn with: the options' camera, except a
    /// [`CameraPreset::Side`] frame too small for its inset, drawn [`CameraPreset::Wide`].
    pub fn camera(&self) -> CameraPreset {
        self.camera
    }

    /// Where the [`CameraPreset::Side`] layout puts the bundle inset (x, y, width,
    /// height in pixels) and the overlay region under it; `None` for other cameras.
    pub fn inset_layout(&self) -> Option<([u32; 4], [u32; 4])> {
        self.inset_layout
    }

    /// The last rendered frame; `None` while the frames render on their own thread
    /// ([`VideoOptions::overlap`]).
    pub fn last_frame(&self) -> Option<&Image> {
        match &self.sink {
            Sink::Here(s) => Some(&s.image),
            Sink::Thread(_) => None,
        }
    }

    /// The sink on this thread (a render thread is joined first, its queued frames
    /// written).
    fn here(&mut self) -> Result<&mut FrameSink> {
        if let Sink::Thread(t) = &mut self.sink {
            let mut sink = t.finish()?;
            // from now on `last_frame` can be asked for
            sink.keep_last = true;
            self.sink = Sink::Here(Box::new(sink));
        }
        match &mut self.sink {
            Sink::Here(s) => Ok(s),
            Sink::Thread(_) => unreachable!("joined above"),
        }
    }

    /// The frame of the rig in its present pose: scene and cameras.
    fn job(
        &mut self,
        rig: &Rig,
        chords: &[crate::rig::Chord],
        outputs: &[crate::driver::FiberOutput],
        info: &FrameInfo,
    ) -> Result<Job> {
        if self.builder.is_none() {
            self.builder = Some(SceneBuilder::new(rig, self.supply_pa)?);
        }
        let builder = self.builder.as_ref().expect("set above");
        let scene = builder.scene(rig, chords, outputs, info)?;
        let aspect = self.options.width as f32 / self.options.height as f32;
        let camera = builder.camera(self.camera, info.time, aspect);
        let inset_camera = self.inset_layout.map(|([_, _, w, h], _)| {
            builder.camera(CameraPreset::Bundle, info.time, w as f32 / h as f32)
        });
        Ok(Job {
            scene,
            camera,
            inset_camera,
            encode: false,
            png: None,
        })
    }

    /// Renders the rig now (bypassing the frame clock, not into the MP4), e.g. before a
    /// run; with [`VideoOptions::overlap`] the render thread is joined first and the
    /// frames go on on this thread.
    pub fn render_frame(
        &mut self,
        rig: &Rig,
        chords: &[crate::rig::Chord],
        outputs: &[crate::driver::FiberOutput],
        info: &FrameInfo,
    ) -> Result<&Image> {
        let job = self.job(rig, chords, outputs, info)?;
        let sink = self.here()?;
        sink.draw(job)?;
        Ok(&sink.image)
    }

    /// Finishes the MP4 and returns what was written.
    pub fn finish(mut self) -> Result<VideoSummary> {
        let adapter = self.adapter.clone();
        let sink = self.here()?;
        let stats: Option<VideoStats> = match sink.writer.take() {
            Some(w) => Some(w.finish()?),
            None => None,
        };
        let (render, output, wait) = (sink.render, sink.output, sink.wait_time());
        let pngs = std::mem::take(&mut sink.pngs);
        let wall = self.started.elapsed().as_secs_f64();
        Ok(VideoSummary {
            frames: self.frames,
            pngs,
            video: self.options.video.clone(),
            video_frames: stats.map(|s| s.frames).unwrap_or(0),
            video_duration_s: stats.map(|s| s.duration_s).unwrap_or(0.0),
            video_bytes: stats.map(|s| s.bytes).unwrap_or(0),
            width: self.options.width,
            height: self.options.height,
            msaa: self.options.msaa,
            fxaa: self.options.fxaa,
            adapter,
            wall_s: wall,
            pipeline_fps: self.frames as f64 / wall.max(1e-9),
            render_s: render.as_secs_f64(),
            render_wait_s: wait.as_secs_f64(),
            output_s: output.as_secs_f64(),
        })
    }
}

impl VideoRecorder {
    /// Renders one frame of the rig in its present pose and hands it to the MP4 and the
    /// PNG folder (a PNG when one is due at `info.time`): the frame clock's work, shared
    /// by a live run and a render from a run folder ([`crate::view::replay`]). With
    /// [`VideoOptions::overlap`] the frame is queued to the render thread.
    pub fn push_frame(
        &mut self,
        rig: &Rig,
        chords: &[crate::rig::Chord],
        outputs: &[crate::driver::FiberOutput],
        info: &FrameInfo,
    ) -> Result<()> {
        let half_step = 0.5 * rig.dt();
        let png = match &self.options.frames_dir {
            Some(dir)
                if self.options.png_every.is_none() || info.time + half_step >= self.next_png =>
            {
                if let Some(e) = self.options.png_every {
                    while self.next_png <= info.time + half_step {
                        self.next_png += e;
                    }
                }
                Some(dir.join(format!("frame_{:05}.png", self.frames)))
            }
            _ => None,
        };
        let job = Job {
            encode: true,
            png,
            ..self.job(rig, chords, outputs, info)?
        };
        match &mut self.sink {
            Sink::Here(s) => s.draw(job)?,
            Sink::Thread(t) => t.send(job)?,
        }
        self.frames += 1;
        self.next_frame = self.frames as f64 / self.options.fps;
        Ok(())
    }

    /// Frames rendered (or queued) so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }
}

impl RunObserver for VideoRecorder {
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        // frame k shows the state at t = k / fps (the step that reaches it)
        let half_step = 0.5 * view.rig.dt();
        if view.time + half_step < self.next_frame {
            return Ok(());
        }
        let info = view.frame_info();
        // the fibers end where the caps are drawn: chords of the pose after the step (the
        // view's are from its start), as a render from the run's frame log rebuilds them
        let mut chords = std::mem::take(&mut self.chords);
        view.rig.chords(&mut chords);
        let result = self.push_frame(view.rig, &chords, view.outputs, &info);
        self.chords = chords;
        result
    }
}
