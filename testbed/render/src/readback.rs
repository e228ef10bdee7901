//! Double-buffered asynchronous read-back: two mappable buffers, so that frame N's buffer
//! maps (and is copied out) while frame N+1 is drawn. Each slot holds what the CPU still
//! has to do for its frame after the copy: the overlay to paint.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::{Duration, Instant};

use crate::error::{RenderError, Result};
use crate::image::Image;
use crate::scene::Overlay;

/// Frames that can be in flight at once (rendered or rendering, not yet collected).
pub const FRAMES_IN_FLIGHT: usize = 2;

const PENDING: u8 = 0;
const MAPPED: u8 = 1;
const FAILED: u8 = 2;

/// One read-back buffer and the frame it holds.
struct Slot {
    buffer: wgpu::Buffer,
    /// Set by the `map_async` callback: `PENDING`, `MAPPED` or `FAILED`.
    state: Arc<AtomicU8>,
    submission: Option<wgpu::SubmissionIndex>,
    /// The frame's overlay and the top of its colour bar, Pa (painted after the copy).
    overlay: Overlay,
    max_pa: f32,
}

/// The read-back buffers of one renderer, used in turn.
pub(crate) struct Readback {
    slots: [Slot; FRAMES_IN_FLIGHT],
    /// Slot the next frame is copied into.
    next: usize,
    /// Frames submitted and not yet collected.
    in_flight: usize,
    padded_row: u32,
    width: u32,
    height: u32,
}

impl Readback {
    /// Buffers for `width` x `height` RGBA8 frames, rows padded to 256 bytes.
    pub(crate) fn new(device: &wgpu::Device, width: u32, height: u32) -> Readback {
        let padded_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let slot = |k: usize| Slot {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(if k == 0 { "readback 0" } else { "readback 1" }),
                size: padded_row as u64 * height as u64,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            state: Arc::new(AtomicU8::new(PENDING)),
            submission: None,
            overlay: Overlay::default(),
            max_pa: 0.0,
        };
        Readback {
            slots: [slot(0), slot(1)],
            next: 0,
            in_flight: 0,
            padded_row,
            width,
            height,
        }
    }

    /// Buffers created (for [`crate::RenderStats`]).
    pub(crate) const BUFFERS: u64 = FRAMES_IN_FLIGHT as u64;

    /// Frames submitted and not yet collected.
    pub(crate) fn in_flight(&self) -> usize {
        self.in_flight
    }

    /// Whether a slot is free for the next frame.
    pub(crate) fn has_room(&self) -> bool {
        self.in_flight < FRAMES_IN_FLIGHT
    }

    /// Records the copy of `texture` into the next slot's buffer.
    pub(crate) fn record_copy(&self, encoder: &mut wgpu::CommandEncoder, texture: &wgpu::Texture) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.slots[self.next].buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// After the submission that holds [`Readback::record_copy`]: asks for the next
    /// slot's buffer to be mapped and keeps the frame's overlay (its allocations reused).
    pub(crate) fn submitted(
        &mut self,
        submission: wgpu::SubmissionIndex,
        overlay: &Overlay,
        max_pa: f32,
    ) {
        let slot = &mut self.slots[self.next];
        slot.state.store(PENDING, Ordering::SeqCst);
        let state = slot.state.clone();
        slot.buffer
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                state.store(if r.is_ok() { MAPPED } else { FAILED }, Ordering::SeqCst)
            });
        slot.submission = Some(submission);
        slot.overlay.clone_from(overlay);
        slot.max_pa = max_pa;
        self.next = (self.next + 1) % FRAMES_IN_FLIGHT;
        self.in_flight += 1;
    }

    /// Waits for the oldest frame in flight, hands its mapped bytes (rows `stride` bytes
    /// apart) and `out` (resized to the frame) to `copy_out`, which fills `out` (the rows
    /// copied, or the CPU FXAA pass reading them: [`copy_rows`]), and returns the frame's
    /// overlay, colour-bar top (Pa) and the time spent waiting for the buffer to map;
    /// `None` when no frame is in flight.
    pub(crate) fn collect(
        &mut self,
        device: &wgpu::Device,
        out: &mut Image,
        copy_out: impl FnOnce(&[u8], usize, &mut Image),
    ) -> Result<Option<(&Overlay, f32, Duration)>> {
        if self.in_flight == 0 {
            return Ok(None);
        }
        let k = (self.next + FRAMES_IN_FLIGHT - self.in_flight) % FRAMES_IN_FLIGHT;
        self.in_flight -= 1;
        let slot = &mut self.slots[k];
        let started = Instant::now();
        let waited = device.poll(wgpu::PollType::Wait {
            submission_index: slot.submission.take(),
            timeout: None,
        });
        let wait = started.elapsed();
        let state = slot.state.load(Ordering::SeqCst);
        if let Err(e) = waited {
            if state == MAPPED {
                slot.buffer.unmap();
            }
            return Err(RenderError::Gpu(format!("poll: {e}")));
        }
        if state != MAPPED {
            return Err(RenderError::Gpu(
                "readback buffer could not be mapped".into(),
            ));
        }
        out.resize(self.width, self.height);
        let copied = match slot.buffer.slice(..).get_mapped_range() {
            Ok(data) => {
                copy_out(&data, self.padded_row as usize, out);
                Ok(())
            }
            Err(e) => Err(RenderError::Gpu(format!("readback mapping: {e:?}"))),
        };
        slot.buffer.unmap();
        copied?;
        Ok(Some((&slot.overlay, slot.max_pa, wait)))
    }
}

/// Copies the rows of a mapped frame (`stride` bytes apart) into `out` (already sized).
pub(crate) fn copy_rows(data: &[u8], stride: usize, out: &mut Image) {
    let row = out.width as usize * 4;
    for (y, dst) in out.rgba.chunks_exact_mut(row).enumerate() {
        dst.copy_from_slice(&data[y * stride..y * stride + row]);
    }
}
