//! Where the frames of a recorded run are drawn and written: the renderer of the whole
//! view, the bundle inset of the [`crate::view::rig_scene::CameraPreset::Side`] layout, the MP4
//! writer and the PNG snapshots ([`FrameSink`]), either on the run's thread or on a
//! render thread of their own behind a one-frame queue ([`SinkThread`]), so that the
//! physics of the next frame runs while this one renders (on GL, wgpu draws and reads
//! back inside `submit`, so only another thread overlaps it).

use std::path::PathBuf;
use std::sync::mpsc::{SyncSender, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::error::{Result, TestbedError};
use crate::view::rig_scene::SIDE_FRACTION;
use hydromuscle_render::overlay::OverlayPainter;
use hydromuscle_render::{Camera, Image, Overlay, RenderSettings, Renderer, Scene, VideoWriter};

/// The bundle close-up of the [`crate::view::rig_scene::CameraPreset::Side`] layout and where the overlay goes.
pub(crate) struct Inset {
    pub(crate) renderer: Renderer,
    pub(crate) image: Image,
    /// Top-left corner of the inset in the frame, pixels.
    pub(crate) at: (u32, u32),
    /// The region under the inset that holds the overlay: x, y, width, height.
    pub(crate) overlay_region: [u32; 4],
    painter: OverlayPainter,
    region: Image,
}

impl Inset {
    /// The layout for a `width` x `height` frame (`None`: too small for an inset).
    pub(crate) fn new(width: u32, height: u32, msaa: u32, fxaa: bool) -> Result<Option<Self>> {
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

    /// Renders the close-up of `scene` (its overlay replaced by a label) with `camera`
    /// and pastes it, framed, into `frame`; then paints `overlay` into the region under it.
    pub(crate) fn compose(
        &mut self,
        mut scene: hydromuscle_render::Scene,
        camera: &Camera,
        overlay: &Overlay,
        frame: &mut Image,
    ) -> Result<()> {
        scene.overlay = Overlay {
            lines: vec!["bundle close-up".into()],
            ..Overlay::default()
        };
        self.renderer.render_into(&scene, camera, &mut self.image)?;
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
        self.painter
            .paint(&mut self.region, overlay, scene.pressure_scale.max_pa);
        for y in 0..rh {
            let s = ((ry + y) as usize * fw + rx as usize) * 4;
            let d = (y * rw * 4) as usize;
            frame.rgba[s..s + (rw * 4) as usize]
                .copy_from_slice(&self.region.rgba[d..d + (rw * 4) as usize]);
        }
        Ok(())
    }
}

/// One frame to draw: its scene, cameras and outputs.
pub(crate) struct Job {
    /// The scene of the rig (its overlay painted under the inset in the side layout).
    pub(crate) scene: Scene,
    /// The whole view's camera.
    pub(crate) camera: Camera,
    /// The inset's camera (side layout).
    pub(crate) inset_camera: Option<Camera>,
    /// Hand the frame to the MP4.
    pub(crate) encode: bool,
    /// Write the frame to this PNG.
    pub(crate) png: Option<PathBuf>,
}

/// The renderers, the last frame and its outputs.
pub(crate) struct FrameSink {
    pub(crate) renderer: Renderer,
    pub(crate) inset: Option<Inset>,
    pub(crate) image: Image,
    pub(crate) writer: Option<VideoWriter>,
    pub(crate) pngs: Vec<PathBuf>,
    /// Keep the frame after it goes to the MP4 (for [`crate::view::recorder::VideoRecorder::last_frame`]):
    /// the pixels are copied to the encoder; otherwise they move there and the next frame
    /// is drawn into a recycled buffer ([`VideoWriter::push_owned`]), one copy of the frame
    /// less per frame on the render thread.
    pub(crate) keep_last: bool,
    /// Time rendering and composing, and handing frames to the encoder and PNGs.
    pub(crate) render: Duration,
    pub(crate) output: Duration,
}

impl FrameSink {
    /// Draws `job` into the last frame and writes it where it asks.
    pub(crate) fn draw(&mut self, mut job: Job) -> Result<()> {
        let t0 = Instant::now();
        match (&mut self.inset, &job.inset_camera) {
            (Some(inset), Some(camera)) => {
                let overlay = std::mem::take(&mut job.scene.overlay);
                self.renderer
                    .render_into(&job.scene, &job.camera, &mut self.image)?;
                inset.compose(job.scene, camera, &overlay, &mut self.image)?;
            }
            _ => self
                .renderer
                .render_into(&job.scene, &job.camera, &mut self.image)?,
        }
        let t1 = Instant::now();
        self.render += t1 - t0;
        if let Some(path) = job.png {
            self.image.write_png(&path)?;
            self.pngs.push(path);
        }
        if job.encode
            && let Some(w) = &mut self.writer
        {
            if self.keep_last {
                w.push(&self.image)?;
            } else {
                w.push_owned(&mut self.image)?;
            }
        }
        self.output += t1.elapsed();
        Ok(())
    }

    /// Time the renderers waited for the rasteriser.
    pub(crate) fn wait_time(&self) -> Duration {
        self.renderer.stats().wait_time
            + self
                .inset
                .as_ref()
                .map(|i| i.renderer.stats().wait_time)
                .unwrap_or_default()
    }
}

/// A [`FrameSink`] on its own thread, fed through a one-frame queue.
pub(crate) struct SinkThread {
    jobs: Option<SyncSender<Job>>,
    worker: Option<JoinHandle<Result<FrameSink>>>,
}

impl SinkThread {
    /// Moves `sink` onto a render thread.
    pub(crate) fn start(mut sink: FrameSink) -> Result<SinkThread> {
        let (tx, rx) = sync_channel::<Job>(1);
        let worker = std::thread::Builder::new()
            .name("render".into())
            .spawn(move || {
                for job in rx {
                    sink.draw(job)?;
                }
                Ok(sink)
            })
            .map_err(|e| TestbedError::invalid("render thread", e, "could not be started"))?;
        Ok(SinkThread {
            jobs: Some(tx),
            worker: Some(worker),
        })
    }

    /// Queues `job` (blocks while the thread is a frame behind); the thread's error if it
    /// stopped.
    pub(crate) fn send(&mut self, job: Job) -> Result<()> {
        let sent = self.jobs.as_ref().is_some_and(|tx| tx.send(job).is_ok());
        if sent {
            return Ok(());
        }
        match self.finish() {
            Err(e) => Err(e),
            Ok(_) => Err(TestbedError::invalid(
                "render thread",
                "stopped",
                "ended before the run",
            )),
        }
    }

    /// Waits for the queued frames and hands the sink back.
    pub(crate) fn finish(&mut self) -> Result<FrameSink> {
        self.jobs.take();
        match self.worker.take() {
            Some(h) => h
                .join()
                .map_err(|_| TestbedError::invalid("render thread", "panicked", "stopped"))?,
            None => Err(TestbedError::invalid(
                "render thread",
                "finished",
                "already joined",
            )),
        }
    }
}

impl Drop for SinkThread {
    fn drop(&mut self) {
        if self.worker.is_some() {
            let _ = self.finish();
        }
    }
}
