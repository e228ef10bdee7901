//! What a reader sees of a run: the rig drawn and charts plotted.
//!
//! - `rig_scene.rs`: the renderer's [`hydromuscle_render::Scene`] built from the rig's
//!   state ([`rig_scene::SceneBuilder`]; the render crate's `scene.rs` is the scene
//!   description itself);
//! - `recorder.rs`: [`recorder::VideoRecorder`], a run observer that renders the rig while
//!   it runs to an MP4 and PNGs (the render crate's `video.rs` is the MP4 encoder it
//!   feeds); `frame_sink.rs`: where its frames are drawn and written;
//! - `replay.rs`: a finished run rendered afterwards from its `frames.csv`;
//! - `rerun_recording.rs`: a run folder as a Rerun recording (`view`, `run --rerun`);
//! - `plot.rs`: PNG line charts in the thesis's style (`glyphs.rs`: their text, each glyph
//!   at its bearing); `palette.rs`: one colour per thing.

mod frame_sink;
mod glyphs;
pub mod palette;
pub mod plot;
pub mod recorder;
pub mod replay;
pub mod rerun_recording;
pub mod rig_scene;
