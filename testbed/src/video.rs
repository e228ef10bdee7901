//! Rendering a run while it goes: [`VideoRecorder`] watches a scenario run
//! ([`crate::observer::RunObserver`]) and, once every 1/fps s of simulated time, builds the
//! scene of the rig ([`crate::scene::SceneBuilder`]), renders it off-screen and pushes it
//! to an H.264 MP4 (encoded on its own thread) and/or writes PNG snapshots.
//!
//! The default camera ([`CameraPreset::Side`]) composes three parts: the whole rig in the
//! left [`crate::scene::SIDE_FRACTION`] of the frame, a close-up of the bundle rendered by a
//! second renderer into the right column (so the fibers, their swelling and buckling read
//! clearly: at 720p the fibers take ~190 x 270 px there, ~70 x 145 px in the whole-rig
//! view), and the overlay under the inset, off the rig (its font down to 80 % where the
//! column is narrow). A frame too small for the overlay's lines to fit that column even
//! so (at 16:9, 320 x 180) gets the [`CameraPreset::Wide`] view instead: one whole-rig
//! view, the overlay top left.
//!
//! With [`VideoOptions::overlap`] (the command line's default) a frame is submitted to the
//! renderers and collected (read back, composed, encoded) at the next frame, so the
//! rasteriser draws it while the physics runs on ([`hydromuscle_render::Renderer::submit`]);
//! without it each frame is finished before the run goes on and [`VideoRecorder::last_frame`]
//! is the frame just pushed.

use crate::error::{Result, TestbedError};
use crate::observer::{RunObserver, StepView};
use crate::rig::Rig;
use crate::scene::{CameraPreset, FrameInfo, SIDE_FRACTION, SceneBuilder};
use hydromuscle_render::overlay::OverlayPainter;
use hydromuscle_render::{
    Antialiasing, Image, Overlay, RenderSettings, Renderer, VideoSettings, VideoStats, VideoWriter,
};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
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
    /// Overlap rendering with the run (see the module docs): a frame is read back,
    /// composed and encoded while the next one is simulated. Off by default in the
    /// library (the last frame is then the one just pushed); on in the command line.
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
    renderer: Renderer,
    builder: Option<SceneBuilder>,
    supply_pa: f64,
    writer: Option<VideoWriter>,
    image: Image,
    next_frame: f64,
    next_png: f64,
    frames: u64,
    pngs: Vec<PathBuf>,
    started: Instant,
    render: Duration,
    output: Duration,
    chords: Vec<crate::rig::Chord>,
    inset: Option<Inset>,
    /// The camera drawn: the options' own, but [`CameraPreset::Wide`] for a `side` frame
    /// too small for its inset and overlay column.
    camera: CameraPreset,
    /// Frames submitted to the renderers and not yet composed, oldest first.
    pending: VecDeque<Pending>,
}

/// A frame submitted to the renderers and not yet composed and written.
struct Pending {
    /// The overlay painted under the inset (`side` layout; otherwise the renderer paints
    /// the scene's own) and the top of its colour bar, Pa.
    overlay: Overlay,
    max_pa: f32,
    /// Where its PNG goes, when one is due.
    png: Option<PathBuf>,
}

/// The bundle close-up of the [`CameraPreset::Side`] layout and where the overlay goes.
struct Inset {
    renderer: Renderer,
    image: Image,
    /// Top-left corner of the inset in the frame, pixels.
    at: (u32, u32),
    /// The region under the inset that holds the overlay: x, y, width, height.
    overlay_region: [u32; 4],
    painter: OverlayPainter,
    region: Image,
}

impl Inset {
    /// The layout for a `width` x `height` frame (`None`: too small for an inset).
    fn new(width: u32, height: u32, msaa: u32, fxaa: bool) -> Result<Option<Self>> {
        let m = ((height as f32 / 720.0 * 16.0).round() as u32).max(6);
        let x0 = (width as f32 * SIDE_FRACTION).round() as u32 + m / 2;
        let col_w = width.saturating_sub(x0 + m);
        // the overlay's size: its usual lines (title, time, seven rows, colour bar) at the
        // widths the scene's overlay reaches ("efficiency so far" and "none (constant
        // tensions)" or "8.27 / 8.27 / 8.27 bar", a scenario name of 24 characters), in
        // the frame's overlay font or down to 80 % of it where the column is narrow
        let sample = Overlay {
            lines: vec!["x".repeat(24), "t =   0.000 s".into()],
            rows: (0..7)
                .map(|_| {
                    (
                        "efficiency so far".into(),
                        "none (constant tensions)".into(),
                    )
                })
                .collect(),
            legend: Some("unit pressure (0 .. 8.27 bar)".into()),
        };
        let fitting = [1.0f32, 0.95, 0.9, 0.85, 0.8]
            .into_iter()
            .find_map(|scale| {
                let painter = OverlayPainter::new((height as f32 * scale).round() as u32);
                let [_, _, w, h] = painter.layout(&sample, u32::MAX / 2, height)?;
                (w + painter.font_px() as u32 <= col_w).then_some((painter, h))
            });
        // none: its lines would be cut, no room for the side layout
        let Some((painter, needed_h)) = fitting else {
            return Ok(None);
        };
        let overlay_h = needed_h + 2 * (painter.font_px() as u32);
        let inset_h = height.saturating_sub(overlay_h + 2 * m) & !1;
        let inset_w = col_w & !1;
        if inset_w < 64 || inset_h < 64 {
            return Ok(None);
        }
        let renderer = Renderer::new(RenderSettings {
            width: inset_w,
            height: inset_h,
            msaa_samples: msaa,
            fxaa,
            fxaa_stage: hydromuscle_render::FxaaStage::Auto,
        })?;
        let region_y = m + inset_h;
        let region = [x0, region_y, col_w, height - region_y];
        Ok(Some(Self {
            renderer,
            image: Image::new(inset_w, inset_h),
            at: (x0, m),
            overlay_region: region,
            painter,
            region: Image::new(region[2], region[3]),
        }))
    }

    /// Submits the close-up of `scene` (its overlay replaced by a label) to the inset's
    /// renderer.
    fn submit(
        &mut self,
        builder: &SceneBuilder,
        mut scene: hydromuscle_render::Scene,
        time: f64,
    ) -> Result<()> {
        scene.overlay = Overlay {
            lines: vec!["bundle close-up".into()],
            ..Overlay::default()
        };
        let (w, h) = (self.image.width, self.image.height);
        let camera = builder.camera(CameraPreset::Bundle, time, w as f32 / h as f32);
        self.renderer.submit(&scene, &camera)?;
        Ok(())
    }

    /// Collects the oldest close-up in flight and pastes it, framed, into `frame`; then
    /// paints `overlay` into the region under it.
    fn compose(&mut self, overlay: &Overlay, max_pa: f32, frame: &mut Image) -> Result<()> {
        if !self.renderer.collect(&mut self.image)? {
            return Err(TestbedError::invalid(
                "inset",
                "none in flight",
                "a close-up must be submitted with its frame",
            ));
        }
        let (w, h) = (self.image.width, self.image.height);
        let (ax, ay) = self.at;
        let fw = frame.width as usize;
        for y in 0..h {
            let src = &self.image.rgba[(y * w * 4) as usize..((y + 1) * w * 4) as usize];
            let start = ((ay + y) as usize * fw + ax as usize) * 4;
            frame.rgba[start..start + src.len()].copy_from_slice(src);
        }
        // a 2 px frame round the inset
        let border = [90u8, 96, 110, 255];
        for y in ay.saturating_sub(2)..(ay + h + 2).min(frame.height) {
            for x in ax.saturating_sub(2)..(ax + w + 2).min(frame.width) {
                if y < ay || y >= ay + h || x < ax || x >= ax + w {
                    let i = (y as usize * fw + x as usize) * 4;
                    frame.rgba[i..i + 4].copy_from_slice(&border);
                }
            }
        }
        // the overlay: painted on a copy of the region under the inset, copied back
        let [rx, ry, rw, rh] = self.overlay_region;
        for y in 0..rh {
            let s = ((ry + y) as usize * fw + rx as usize) * 4;
            let d = (y * rw * 4) as usize;
            self.region.rgba[d..d + (rw * 4) as usize]
                .copy_from_slice(&frame.rgba[s..s + (rw * 4) as usize]);
        }
        self.painter.paint(&mut self.region, overlay, max_pa);
        for y in 0..rh {
            let s = ((ry + y) as usize * fw + rx as usize) * 4;
            let d = (y * rw * 4) as usize;
            frame.rgba[s..s + (rw * 4) as usize]
                .copy_from_slice(&self.region.rgba[d..d + (rw * 4) as usize]);
        }
        Ok(())
    }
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
        let camera = match (options.camera, &inset) {
            (CameraPreset::Side, None) => CameraPreset::Wide,
            (c, _) => c,
        };
        Ok(Self {
            image: Image::new(options.width, options.height),
            options,
            renderer,
            builder: None,
            supply_pa,
            writer,
            next_frame: 0.0,
            next_png: 0.0,
            frames: 0,
            pngs: Vec::new(),
            started: Instant::now(),
            render: Duration::ZERO,
            output: Duration::ZERO,
            chords: Vec::new(),
            inset,
            camera,
            pending: VecDeque::with_capacity(hydromuscle_render::FRAMES_IN_FLIGHT),
        })
    }

    /// The adapter the renderer uses (name and backend).
    pub fn adapter(&self) -> String {
        self.renderer.adapter()
    }

    /// The renderer (for its settings, statistics and overlay placement).
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The camera the frames are drawn with: the options' camera, except a
    /// [`CameraPreset::Side`] frame too small for its inset, drawn [`CameraPreset::Wide`].
    pub fn camera(&self) -> CameraPreset {
        self.camera
    }

    /// Where the [`CameraPreset::Side`] layout puts the bundle inset (x, y, width,
    /// height in pixels) and the overlay region under it; `None` for other cameras.
    pub fn inset_layout(&self) -> Option<([u32; 4], [u32; 4])> {
        self.inset.as_ref().map(|i| {
            (
                [i.at.0, i.at.1, i.image.width, i.image.height],
                i.overlay_region,
            )
        })
    }

    /// The last composed frame (with [`VideoOptions::overlap`], the frame before the one
    /// last pushed until [`VideoRecorder::finish`] or [`VideoRecorder::render_frame`]).
    pub fn last_frame(&self) -> &Image {
        &self.image
    }

    /// Renders the rig now (bypassing the frame clock), e.g. before a run; frames still
    /// in flight are written first.
    pub fn render_frame(
        &mut self,
        rig: &Rig,
        chords: &[crate::rig::Chord],
        outputs: &[crate::driver::FiberOutput],
        info: &FrameInfo,
    ) -> Result<&Image> {
        self.drain()?;
        self.submit_frame(rig, chords, outputs, info, None)?;
        self.collect_frame()?;
        Ok(&self.image)
    }

    /// Builds the scene of the rig and submits it to the renderer(s).
    fn submit_frame(
        &mut self,
        rig: &Rig,
        chords: &[crate::rig::Chord],
        outputs: &[crate::driver::FiberOutput],
        info: &FrameInfo,
        png: Option<PathBuf>,
    ) -> Result<()> {
        if self.builder.is_none() {
            self.builder = Some(SceneBuilder::new(rig, self.supply_pa)?);
        }
        let builder = self.builder.as_ref().expect("set above");
        let mut scene = builder.scene(rig, chords, outputs, info)?;
        let aspect = self.options.width as f32 / self.options.height as f32;
        let camera = builder.camera(self.camera, info.time, aspect);
        let max_pa = scene.pressure_scale.max_pa;
        let overlay = match &mut self.inset {
            None => {
                self.renderer.submit(&scene, &camera)?;
                Overlay::default()
            }
            Some(inset) => {
                let overlay = std::mem::take(&mut scene.overlay);
                self.renderer.submit(&scene, &camera)?;
                inset.submit(builder, scene, info.time)?;
                overlay
            }
        };
        self.pending.push_back(Pending {
            overlay,
            max_pa,
            png,
        });
        Ok(())
    }

    /// Collects the oldest frame in flight into the last frame (composed with its inset
    /// and overlay); `None` when none is in flight.
    fn collect_frame(&mut self) -> Result<Option<Pending>> {
        let Some(p) = self.pending.pop_front() else {
            return Ok(None);
        };
        self.renderer.collect(&mut self.image)?;
        if let Some(inset) = &mut self.inset {
            inset.compose(&p.overlay, p.max_pa, &mut self.image)?;
        }
        Ok(Some(p))
    }

    /// Hands the last frame to the MP4 and writes its PNG if one is due.
    fn output_frame(&mut self, p: Pending) -> Result<()> {
        if let Some(w) = &mut self.writer {
            w.push(&self.image)?;
        }
        if let Some(path) = p.png {
            self.image.write_png(&path)?;
            self.pngs.push(path);
        }
        Ok(())
    }

    /// Collects and writes every frame in flight.
    fn drain(&mut self) -> Result<()> {
        loop {
            let t0 = Instant::now();
            let ready = self.collect_frame()?;
            let t1 = Instant::now();
            self.render += t1 - t0;
            let Some(p) = ready else {
                return Ok(());
            };
            self.output_frame(p)?;
            self.output += t1.elapsed();
        }
    }

    /// Finishes the MP4 and returns what was written.
    pub fn finish(mut self) -> Result<VideoSummary> {
        self.drain()?;
        let wait = self.renderer.stats().wait_time
            + self
                .inset
                .as_ref()
                .map(|i| i.renderer.stats().wait_time)
                .unwrap_or_default();
        let stats: Option<VideoStats> = match self.writer.take() {
            Some(w) => Some(w.finish()?),
            None => None,
        };
        let wall = self.started.elapsed().as_secs_f64();
        Ok(VideoSummary {
            frames: self.frames,
            pngs: self.pngs,
            video: self.options.video.clone(),
            video_frames: stats.map(|s| s.frames).unwrap_or(0),
            video_duration_s: stats.map(|s| s.duration_s).unwrap_or(0.0),
            video_bytes: stats.map(|s| s.bytes).unwrap_or(0),
            width: self.options.width,
            height: self.options.height,
            msaa: self.options.msaa,
            fxaa: self.options.fxaa,
            adapter: self.renderer.adapter(),
            wall_s: wall,
            pipeline_fps: self.frames as f64 / wall.max(1e-9),
            render_s: self.render.as_secs_f64(),
            render_wait_s: wait.as_secs_f64(),
            output_s: self.output.as_secs_f64(),
        })
    }
}

impl VideoRecorder {
    /// Renders one frame of the rig in its present pose and hands it to the MP4 and the
    /// PNG folder (a PNG when one is due at `info.time`): the frame clock's work, shared
    /// by a live run and a render from a run folder ([`crate::replay`]). With
    /// [`VideoOptions::overlap`] the frame is submitted and the one before it written.
    pub fn push_frame(
        &mut self,
        rig: &Rig,
        chords: &[crate::rig::Chord],
        outputs: &[crate::driver::FiberOutput],
        info: &FrameInfo,
    ) -> Result<()> {
        let half_step = 0.5 * rig.dt();
        let t0 = Instant::now();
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
        self.submit_frame(rig, chords, outputs, info, png)?;
        let in_flight = if self.options.overlap {
            hydromuscle_render::FRAMES_IN_FLIGHT
        } else {
            1
        };
        let ready = if self.pending.len() >= in_flight {
            self.collect_frame()?
        } else {
            None
        };
        let t1 = Instant::now();
        self.render += t1 - t0;
        if let Some(p) = ready {
            self.output_frame(p)?;
        }
        self.output += t1.elapsed();
        self.frames += 1;
        self.next_frame = self.frames as f64 / self.options.fps;
        Ok(())
    }

    /// Frames rendered so far.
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
