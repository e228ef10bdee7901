//! Off-screen rendering of the hydromuscle arm rig with wgpu, to PNG frames and H.264
//! MP4 video, on machines with no GPU and no display (Mesa's llvmpipe through EGL
//! surfaceless, or lavapipe), using a real GPU when there is one.
//!
//! The testbed fills a plain [`Scene`] (rigid bodies, fibers as tubes along their true
//! shape coloured by pressure, floor, overlay text) each frame; [`demo`] builds one of
//! the thesis rig without physics.
//!
//! ```no_run
//! use hydromuscle_render::{Camera, RenderSettings, Renderer, VideoSettings, VideoWriter, demo};
//! let mut r = Renderer::new(RenderSettings::HD)?;
//! let mut video = VideoWriter::create("lift.mp4", VideoSettings::hd(30.0))?;
//! for k in 0..120 {
//!     let scene = demo::demo_scene(&demo::demo_animation(k as f32 / 30.0, 4.0));
//!     let frame = r.render(&scene, &Camera::side_view())?;
//!     if k == 0 { frame.write_png("first.png")?; }
//!     video.push(&frame)?;
//! }
//! video.finish()?;
//! # Ok::<(), hydromuscle_render::RenderError>(())
//! ```
#![warn(missing_docs)]

pub mod antialiasing;
pub mod camera;
pub mod colormap;
pub mod demo;
pub mod error;
pub mod fxaa;
pub mod fxaa_cpu;
pub mod gpu;
pub mod image;
pub mod mesh;
pub mod overlay;
mod readback;
pub mod renderer;
pub mod runtime_dir;
pub mod scene;
pub mod video;

pub use antialiasing::{Antialiasing, FxaaStage};
pub use camera::Camera;
pub use error::{RenderError, Result};
pub use gpu::GpuContext;
pub use image::Image;
pub use renderer::{FRAMES_IN_FLIGHT, RenderSettings, RenderStats, Renderer};
pub use runtime_dir::prepare_runtime_dir;
pub use scene::{
    Body, Fiber, FiberColour, FiberRadius, Floor, Overlay, Pose, PressureScale, Scene, Shape, Srgb,
};
pub use video::{VideoSettings, VideoStats, VideoWriter};
/// The wgpu version this crate renders with (for callers that pick backends).
pub use wgpu;
