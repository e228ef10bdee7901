//! H.264 MP4 output: frames go through a bounded channel to an encoder thread that
//! converts RGBA to YUV 4:2:0, encodes with OpenH264 (built from its bundled source; its
//! low-complexity preset, real-time camera usage, one thread) and muxes into MP4 with
//! `muxide` (pure Rust, moov before mdat for fast start).
//! Frame buffers travel back on a second channel and are reused.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use openh264::OpenH264API;
use openh264::encoder::{
    BitRate, Complexity, Encoder, EncoderConfig, FrameRate, FrameType, IntraFramePeriod,
    RateControlMode, UsageType,
};
use openh264::formats::{RgbaSliceU8, YUVBuffer};

use crate::error::{RenderError, Result, invalid};
use crate::image::Image;

/// Video options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VideoSettings {
    /// Frame width (even, pixels).
    pub width: u32,
    /// Frame height (even, pixels).
    pub height: u32,
    /// Frames per second.
    pub fps: f32,
    /// Target bit rate (bit/s).
    pub bitrate: u32,
}

impl VideoSettings {
    /// 1280 x 720 at `fps`, 6 Mbit/s.
    pub fn hd(fps: f32) -> VideoSettings {
        VideoSettings {
            width: 1280,
            height: 720,
            fps,
            bitrate: 6_000_000,
        }
    }
}

/// What the encoder wrote.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VideoStats {
    /// Frames written to the file.
    pub frames: u64,
    /// Duration (s).
    pub duration_s: f64,
    /// Size of the MP4 file (bytes).
    pub bytes: u64,
}

/// Writes an MP4 video on a background thread.
pub struct VideoWriter {
    settings: VideoSettings,
    path: PathBuf,
    frames: Option<SyncSender<Vec<u8>>>,
    recycled: Receiver<Vec<u8>>,
    worker: Option<JoinHandle<Result<VideoStats>>>,
}

impl std::fmt::Debug for VideoWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VideoWriter")
            .field("settings", &self.settings)
            .field("path", &self.path)
            .finish()
    }
}

/// Frames that may wait for the encoder before `push` blocks.
const QUEUE: usize = 3;

impl VideoWriter {
    /// Creates the file and starts the encoder thread.
    pub fn create(path: impl AsRef<Path>, settings: VideoSettings) -> Result<VideoWriter> {
        for (name, v) in [
            ("video width", settings.width),
            ("video height", settings.height),
        ] {
            if v < 16 || v % 2 != 0 || v > 4096 {
                return Err(invalid(
                    name,
                    format!("must be even and in 16..=4096 pixels (YUV 4:2:0), got {v}"),
                ));
            }
        }
        if !(settings.fps.is_finite() && settings.fps > 0.0 && settings.fps <= 240.0) {
            return Err(invalid(
                "fps",
                format!("must be in (0, 240], got {}", settings.fps),
            ));
        }
        if settings.bitrate < 10_000 {
            return Err(invalid(
                "bitrate",
                format!("must be at least 10 kbit/s, got {}", settings.bitrate),
            ));
        }
        let path = path.as_ref().to_path_buf();
        let name = path.display().to_string();
        let file = File::create(&path).map_err(|source| RenderError::Io {
            path: name.clone(),
            source,
        })?;
        let (tx, rx) = sync_channel::<Vec<u8>>(QUEUE);
        let (back_tx, back_rx) = sync_channel::<Vec<u8>>(QUEUE + 2);
        let worker = std::thread::Builder::new()
            .name("h264-encoder".into())
            .spawn(move || encode_loop(file, name, settings, rx, back_tx))
            .map_err(|e| RenderError::EncoderThread(e.to_string()))?;
        Ok(VideoWriter {
            settings,
            path,
            frames: Some(tx),
            recycled: back_rx,
            worker: Some(worker),
        })
    }

    /// Queues one frame (blocks while the encoder is `QUEUE` frames behind).
    pub fn push(&mut self, frame: &Image) -> Result<()> {
        if frame.width != self.settings.width || frame.height != self.settings.height {
            return Err(invalid(
                "frame size",
                format!(
                    "{}x{} does not match the video's {}x{}",
                    frame.width, frame.height, self.settings.width, self.settings.height
                ),
            ));
        }
        let mut buf = self.recycled.try_recv().unwrap_or_default();
        buf.clear();
        buf.extend_from_slice(&frame.rgba);
        let sent = self
            .frames
            .as_ref()
            .map(|tx| tx.send(buf).is_ok())
            .unwrap_or(false);
        if !sent {
            // the worker ended early: report its error
            return Err(self
                .join()
                .err()
                .unwrap_or_else(|| RenderError::EncoderThread("stopped".into())));
        }
        Ok(())
    }

    /// Flushes the encoder, finishes the MP4 and returns what was written.
    pub fn finish(mut self) -> Result<VideoStats> {
        self.join()
    }

    fn join(&mut self) -> Result<VideoStats> {
        self.frames.take();
        match self.worker.take() {
            Some(h) => h
                .join()
                .map_err(|_| RenderError::EncoderThread("encoder thread panicked".into()))?,
            None => Err(RenderError::EncoderThread("already finished".into())),
        }
    }
}

impl Drop for VideoWriter {
    fn drop(&mut self) {
        if self.worker.is_some() {
            let _ = self.join();
        }
    }
}

fn encode_loop(
    file: File,
    name: String,
    s: VideoSettings,
    frames: Receiver<Vec<u8>>,
    recycle: SyncSender<Vec<u8>>,
) -> Result<VideoStats> {
    let config = EncoderConfig::new()
        .bitrate(BitRate::from_bps(s.bitrate))
        .max_frame_rate(FrameRate::from_hz(s.fps))
        .rate_control_mode(RateControlMode::Bufferbased)
        .usage_type(UsageType::CameraVideoRealTime)
        .skip_frames(false)
        .num_threads(1)
        // OpenH264's fastest preset: on the demo lift (90 frames at 720p, 6 Mbit/s) 27 %
        // less encoder CPU than its default (Medium) for the same PSNR (31.66 dB against
        // the RGBA frames, both) and a 6 % larger file
        .complexity(Complexity::Low)
        .background_detection(false)
        .intra_frame_period(IntraFramePeriod::from_num_frames(
            (2.0 * s.fps).round().max(1.0) as u32,
        ));
    let mut encoder = Encoder::with_api_config(OpenH264API::from_source(), config)?;
    let mut muxer = muxide::api::MuxerBuilder::new(BufWriter::new(file))
        .video(
            muxide::api::VideoCodec::H264,
            s.width,
            s.height,
            s.fps as f64,
        )
        .build()?;
    let (w, h) = (s.width as usize, s.height as usize);
    let mut yuv = YUVBuffer::new(w, h);
    let mut nal = Vec::new();
    let mut written = 0u64;
    for buf in frames {
        yuv.read_rgba8(RgbaSliceU8::new(&buf, (w, h)));
        let _ = recycle.try_send(buf);
        let bits = encoder.encode(&yuv)?;
        let key = matches!(bits.frame_type(), FrameType::IDR | FrameType::I);
        nal.clear();
        bits.write_vec(&mut nal);
        if nal.is_empty() {
            return Err(RenderError::EncoderThread(format!(
                "encoder produced no data for frame {written}"
            )));
        }
        muxer.write_video(written as f64 / s.fps as f64, &nal, key)?;
        written += 1;
    }
    muxer.finish()?;
    let bytes = std::fs::metadata(&name).map(|m| m.len()).unwrap_or(0);
    Ok(VideoStats {
        frames: written,
        duration_s: written as f64 / s.fps as f64,
        bytes,
    })
}
