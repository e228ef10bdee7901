//! The off-screen renderer: draws a [`Scene`] (into a multisampled texture resolved on
//! the GPU with 4x MSAA; into the input of the GPU FXAA pass, [`crate::fxaa`], with FXAA;
//! or straight into the read-back texture), copies the frame into one of two mappable
//! buffers (rows padded to 256 bytes) and reads back RGBA8, then paints the overlay.
//!
//! [`Renderer::render_into`] does one frame at a time. [`Renderer::submit`] and
//! [`Renderer::collect`] pipeline them: up to [`FRAMES_IN_FLIGHT`] frames are in flight,
//! so frame N+1 is drawn while frame N's buffer maps and is copied out (the private `readback` module).
//!
//! All GPU buffers and textures are created once per resolution and reused; vertex and
//! index buffers grow (doubling) only when a scene needs more room, so a long render
//! does not allocate per frame (see [`RenderStats`]).

use std::time::{Duration, Instant};

use glam::Vec3;
use wgpu::util::DeviceExt;

use crate::antialiasing::{Antialiasing, FxaaStage};
use crate::camera::Camera;
use crate::colormap::pressure_colour;
use crate::error::{Result, invalid};
use crate::fxaa::{ENCODED_FORMAT, FxaaPass};
use crate::fxaa_cpu::CpuFxaa;
use crate::gpu::GpuContext;
use crate::image::Image;
use crate::mesh::{LevelOfDetail, MeshBuilder, Vertex};
use crate::overlay::OverlayPainter;
pub use crate::readback::FRAMES_IN_FLIGHT;
use crate::readback::{Readback, copy_rows};
use crate::scene::{FiberColour, Scene, Srgb};

/// Colour format of the render target: 8-bit sRGB, so lighting is done in linear
/// light and the read-back bytes are ready for PNG and video.
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Image size and anti-aliasing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// MSAA sample count (1 or 4; 4 falls back to 1 where the adapter lacks it).
    pub msaa_samples: u32,
    /// FXAA pass after the scene (with or without MSAA): edge anti-aliasing at a
    /// fraction of 4x MSAA's cost on CPU rasterisers, before the overlay is painted (see
    /// [`crate::fxaa`]).
    pub fxaa: bool,
    /// Where FXAA runs ([`FxaaStage::Auto`]: on the GPU, but on the CPU for a CPU
    /// rasteriser); [`Renderer::settings`] gives it resolved.
    pub fxaa_stage: FxaaStage,
}

impl RenderSettings {
    /// 1280 x 720 with 4x MSAA.
    pub const HD: RenderSettings = RenderSettings {
        width: 1280,
        height: 720,
        msaa_samples: 4,
        fxaa: false,
        fxaa_stage: FxaaStage::Auto,
    };

    /// `width` x `height` with the anti-aliasing `aa`.
    pub fn new(width: u32, height: u32, aa: Antialiasing) -> RenderSettings {
        RenderSettings {
            width,
            height,
            msaa_samples: aa.msaa_samples(),
            fxaa: aa.fxaa(),
            fxaa_stage: FxaaStage::Auto,
        }
    }
}

/// Counters that show whether rendering reuses its resources.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    /// Frames rendered.
    pub frames: u64,
    /// GPU buffers created since the renderer was made (uniform, readback, vertex and
    /// index buffers, including regrowth).
    pub buffer_allocations: u64,
    /// Triangles drawn in the last frame.
    pub last_triangles: u64,
    /// Time spent in [`Renderer::submit`]: meshes built, uploaded, passes recorded and
    /// submitted (CPU, this thread).
    pub submit_time: Duration,
    /// Time [`Renderer::collect`] waited for frames: the rasteriser drawing (and the FXAA
    /// pass) until the read-back buffer mapped. Zero where the frame was done already.
    pub wait_time: Duration,
    /// Time copying mapped frames out (unpadding rows), the CPU FXAA pass (where FXAA
    /// runs on the CPU) and painting the overlays.
    pub copy_time: Duration,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    /// Unit vector towards the light (world space).
    to_light: [f32; 4],
    eye: [f32; 4],
}

struct Growable {
    buffer: wgpu::Buffer,
    capacity: u64,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl Growable {
    fn new(
        device: &wgpu::Device,
        label: &'static str,
        usage: wgpu::BufferUsages,
        capacity: u64,
        stats: &mut RenderStats,
    ) -> Growable {
        stats.buffer_allocations += 1;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: capacity,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Growable {
            buffer,
            capacity,
            usage,
            label,
        }
    }

    fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
        stats: &mut RenderStats,
    ) {
        let needed = (bytes.len() as u64).max(4).next_multiple_of(4);
        if needed > self.capacity {
            *self = Growable::new(
                device,
                self.label,
                self.usage,
                needed.next_power_of_two(),
                stats,
            );
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
    }
}

/// Renders scenes off-screen at one resolution.
pub struct Renderer {
    gpu: GpuContext,
    settings: RenderSettings,
    pipeline: wgpu::RenderPipeline,
    floor_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    msaa_view: Option<wgpu::TextureView>,
    fxaa: Option<FxaaPass>,
    cpu_fxaa: Option<CpuFxaa>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: Readback,
    vertices: Growable,
    indices: Growable,
    mesh: MeshBuilder,
    /// Where the floor's triangles start in the mesh's indices (it is drawn last).
    floor_start: usize,
    overlay: OverlayPainter,
    stats: RenderStats,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.gpu.describe())
            .field("settings", &self.settings)
            .field("stats", &self.stats)
            .finish()
    }
}

impl Renderer {
    /// Opens the headless device ([`GpuContext::new`]) and sets up a renderer.
    pub fn new(settings: RenderSettings) -> Result<Renderer> {
        Renderer::with_context(GpuContext::new()?, settings)
    }

    /// Sets up a renderer on an existing device.
    pub fn with_context(gpu: GpuContext, settings: RenderSettings) -> Result<Renderer> {
        let settings = checked_settings(&gpu, settings)?;
        let gpu_fxaa = settings.fxaa && settings.fxaa_stage == FxaaStage::Gpu;
        let device = &gpu.device;
        let mut stats = RenderStats::default();
        // with FXAA the scene is drawn as encoded values into the pass's UNORM input and
        // the pass writes the UNORM read-back texture; otherwise the hardware encodes
        let target_format = if gpu_fxaa {
            ENCODED_FORMAT
        } else {
            COLOUR_FORMAT
        };
        let pipelines = Pipelines::new(device, &settings, target_format, gpu_fxaa, &mut stats);
        let targets = Targets::new(device, &settings, target_format);
        stats.buffer_allocations += Readback::BUFFERS;
        let readback = Readback::new(device, settings.width, settings.height);
        let vertices = Growable::new(
            device,
            "vertices",
            wgpu::BufferUsages::VERTEX,
            1 << 20,
            &mut stats,
        );
        let indices = Growable::new(
            device,
            "indices",
            wgpu::BufferUsages::INDEX,
            1 << 19,
            &mut stats,
        );
        let overlay = OverlayPainter::new(settings.height);
        let fxaa = gpu_fxaa.then(|| FxaaPass::new(device, settings.width, settings.height));
        let cpu_fxaa = (settings.fxaa && !gpu_fxaa).then(CpuFxaa::default);
        Ok(Renderer {
            gpu,
            settings,
            pipeline: pipelines.scene,
            floor_pipeline: pipelines.floor,
            globals: pipelines.globals,
            bind_group: pipelines.bind_group,
            msaa_view: targets.msaa_view,
            fxaa,
            cpu_fxaa,
            resolve: targets.resolve,
            resolve_view: targets.resolve_view,
            depth_view: targets.depth_view,
            readback,
            vertices,
            indices,
            mesh: MeshBuilder::default(),
            floor_start: 0,
            overlay,
            stats,
        })
    }

    /// The settings in use (MSAA may have fallen back to 1; the FXAA stage resolved).
    pub fn settings(&self) -> RenderSettings {
        self.settings
    }

    /// Resource counters.
    pub fn stats(&self) -> RenderStats {
        self.stats
    }

    /// The adapter in words.
    pub fn adapter(&self) -> String {
        self.gpu.describe()
    }

    /// Where the overlay box of `overlay` lands in this renderer's images (x, y, w, h),
    /// `None` when the overlay is empty.
    pub fn overlay_rect(&self, overlay: &crate::scene::Overlay) -> Option<[u32; 4]> {
        self.overlay
            .layout(overlay, self.settings.width, self.settings.height)
    }

    /// The backend in use.
    pub fn backend(&self) -> wgpu::Backend {
        self.gpu.info.backend
    }

    /// Marks a rectangle of the frame (x, y, width, height, pixels) that the caller draws
    /// over after each frame (the testbed's bundle inset): where FXAA runs on the CPU
    /// ([`crate::fxaa_cpu::CpuFxaa::set_covered`]) its pixels are neither copied out of
    /// the read-back buffer nor filtered and keep what `out` held (stale); every other
    /// pixel is the same as without it. Elsewhere it changes nothing. `None`: the whole
    /// frame (the default).
    pub fn set_covered(&mut self, rect: Option<[u32; 4]>) {
        if let Some(f) = &mut self.cpu_fxaa {
            f.set_covered(rect);
        }
    }

    /// Renders a new image.
    pub fn render(&mut self, scene: &Scene, camera: &Camera) -> Result<Image> {
        let mut img = Image::new(self.settings.width, self.settings.height);
        self.render_into(scene, camera, &mut img)?;
        Ok(img)
    }

    /// Renders into `out`, reusing its allocation (resized to the renderer's size): one
    /// frame, start to finish. With frames in flight ([`Renderer::submit`]) it refuses,
    /// as their images would be lost: [`Renderer::collect`] them first.
    pub fn render_into(&mut self, scene: &Scene, camera: &Camera, out: &mut Image) -> Result<()> {
        if self.readback.in_flight() > 0 {
            return Err(invalid(
                "render_into",
                format!(
                    "{} submitted frame(s) not collected: collect them first",
                    self.readback.in_flight()
                ),
            ));
        }
        self.submit(scene, camera)?;
        self.collect(out)?;
        Ok(())
    }

    /// Frames submitted and not yet collected (at most [`FRAMES_IN_FLIGHT`]).
    pub fn in_flight(&self) -> usize {
        self.readback.in_flight()
    }

    /// Draws a frame and starts its read-back without waiting for it: the next
    /// [`Renderer::collect`] returns the oldest frame in flight. Refuses a frame beyond
    /// [`FRAMES_IN_FLIGHT`] (collect one first). The scene's overlay is kept (its
    /// allocations reused) and painted when the frame is collected.
    pub fn submit(&mut self, scene: &Scene, camera: &Camera) -> Result<()> {
        if !self.readback.has_room() {
            return Err(invalid(
                "submit",
                format!("{FRAMES_IN_FLIGHT} frames already in flight: collect one first"),
            ));
        }
        scene.validate()?;
        camera.validate()?;
        let started = Instant::now();
        self.build_mesh(scene, camera);
        let (w, h) = (self.settings.width, self.settings.height);
        self.upload(camera, w, h);
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        self.record_scene_pass(&mut encoder, scene.background);
        if let Some(f) = &self.fxaa {
            f.record(&mut encoder, &self.resolve_view);
        }
        self.readback.record_copy(&mut encoder, &self.resolve);
        let index = queue.submit(Some(encoder.finish()));
        self.readback
            .submitted(index, &scene.overlay, scene.pressure_scale.max_pa);
        self.stats.last_triangles = (self.mesh.indices.len() / 3) as u64;
        self.stats.submit_time += started.elapsed();
        Ok(())
    }

    /// Writes the frame's globals (the camera's projection, the key light, the eye) and
    /// its mesh into their buffers.
    fn upload(&mut self, camera: &Camera, w: u32, h: u32) {
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        let eye = Vec3::from(camera.eye);
        let globals = Globals {
            view_proj: camera.view_proj(w as f32 / h as f32).to_cols_array_2d(),
            // the key light travels along (0.45, 0.75, -0.6), from the upper front left
            to_light: (-Vec3::new(0.45, 0.75, -0.6).normalize())
                .extend(0.0)
                .to_array(),
            eye: eye.extend(1.0).to_array(),
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        self.vertices.write(
            device,
            queue,
            bytemuck::cast_slice(&self.mesh.vertices),
            &mut self.stats,
        );
        self.indices.write(
            device,
            queue,
            bytemuck::cast_slice(&self.mesh.indices),
            &mut self.stats,
        );
    }

    /// Records the scene's pass, cleared to `background`: the rig's shapes, then the
    /// floor.
    fn record_scene_pass(&self, encoder: &mut wgpu::CommandEncoder, background: Srgb) {
        // the clear colour: linear light into an sRGB target, the encoded values into
        // the FXAA pass's UNORM input
        let bg = background;
        let channel = |c: f32| {
            if self.fxaa.is_some() {
                c as f64
            } else {
                crate::mesh::srgb_to_linear(c) as f64
            }
        };
        // where the scene lands: the MSAA texture (resolved into the next stage), the
        // FXAA input, or the read-back texture itself
        let after_scene = match &self.fxaa {
            Some(f) => f.input_view(),
            None => &self.resolve_view,
        };
        let (view, resolve_target) = match &self.msaa_view {
            Some(m) => (m, Some(after_scene)),
            None => (after_scene, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: channel(bg[0]),
                        g: channel(bg[1]),
                        b: channel(bg[2]),
                        a: 1.0,
                    }),
                    // with MSAA the samples are resolved and need not be kept;
                    // without it the pass draws straight into the next stage
                    store: if self.msaa_view.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if !self.mesh.indices.is_empty() {
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.buffer.slice(..));
            pass.set_index_buffer(self.indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
            let (floor, end) = (self.floor_start as u32, self.mesh.indices.len() as u32);
            if floor > 0 {
                pass.set_pipeline(&self.pipeline);
                pass.draw_indexed(0..floor, 0, 0..1);
            }
            if end > floor {
                pass.set_pipeline(&self.floor_pipeline);
                pass.draw_indexed(floor..end, 0, 0..1);
            }
        }
    }

    /// Waits for the oldest frame in flight, copies it into `out` (resized to the
    /// renderer's size, its allocation reused), runs the CPU FXAA pass where FXAA runs on
    /// the CPU and paints the overlay; `false` when no frame is in flight (`out`
    /// untouched).
    pub fn collect(&mut self, out: &mut Image) -> Result<bool> {
        let started = Instant::now();
        // the CPU FXAA pass reads the mapped buffer and writes `out`: the copy and the
        // pass in one
        let cpu_fxaa = &mut self.cpu_fxaa;
        let copy_out = |data: &[u8], stride: usize, img: &mut Image| match cpu_fxaa {
            Some(f) => f.apply_from(data, stride, img),
            None => copy_rows(data, stride, img),
        };
        let Some((overlay, max_pa, waited)) =
            self.readback.collect(&self.gpu.device, out, copy_out)?
        else {
            return Ok(false);
        };
        self.overlay.paint(out, overlay, max_pa);
        self.stats.frames += 1;
        self.stats.wait_time += waited;
        self.stats.copy_time += started.elapsed().saturating_sub(waited);
        Ok(true)
    }

    fn build_mesh(&mut self, scene: &Scene, camera: &Camera) {
        let m = &mut self.mesh;
        m.clear();
        // round shapes with the segments their size in this image needs
        m.lod = Some(LevelOfDetail {
            eye: camera.eye,
            px_per_m: self.settings.height as f32 / (2.0 * (0.5 * camera.fov_y).tan()),
        });
        for b in &scene.bodies {
            m.add_shape(&b.shape, &b.pose, b.colour);
        }
        for f in &scene.fibers {
            let colour = match f.colour {
                FiberColour::Pressure(p) => pressure_colour(p, scene.pressure_scale.max_pa),
                FiberColour::Fixed(c) => c,
            };
            m.add_tube(&f.polyline, |i| f.radius_at(i), colour);
        }
        // the floor last: where the rig stands in front of it, its pixels fail the depth
        // test before they are shaded (early depth) instead of being shaded and overdrawn
        self.floor_start = m.indices.len();
        if let Some(f) = &scene.floor {
            m.add_floor(f.height, f.half_size, f.colour);
        }
    }
}

/// `settings` checked against the device (sizes within its limit, MSAA 1 or 4) and
/// resolved: MSAA 4 falls back to 1 where the colour format cannot take it, the FXAA stage
/// follows the device type.
fn checked_settings(gpu: &GpuContext, mut settings: RenderSettings) -> Result<RenderSettings> {
    let max = gpu.device.limits().max_texture_dimension_2d;
    for (name, v) in [("width", settings.width), ("height", settings.height)] {
        if v == 0 || v > max {
            return Err(invalid(name, format!("must be 1..={max} pixels, got {v}")));
        }
    }
    if !matches!(settings.msaa_samples, 1 | 4) {
        return Err(invalid(
            "msaa_samples",
            format!("must be 1 or 4, got {}", settings.msaa_samples),
        ));
    }
    let features = gpu.adapter.get_texture_format_features(COLOUR_FORMAT);
    if settings.msaa_samples > 1 && !features.flags.sample_count_supported(settings.msaa_samples) {
        settings.msaa_samples = 1;
    }
    settings.fxaa_stage = settings.fxaa_stage.resolve(gpu.info.device_type);
    Ok(settings)
}

/// The scene's and the floor's pipelines and their globals' uniform buffer.
struct Pipelines {
    scene: wgpu::RenderPipeline,
    floor: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl Pipelines {
    fn new(
        device: &wgpu::Device,
        settings: &RenderSettings,
        target_format: wgpu::TextureFormat,
        gpu_fxaa: bool,
        stats: &mut RenderStats,
    ) -> Pipelines {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        stats.buffer_allocations += 1;
        let globals = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("globals"),
            contents: bytemuck::bytes_of(&Globals::zeroed_value()),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene layout"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        // the rig's shapes and the floor (its own, cheaper entry points: `shader.wgsl`)
        let pipeline_of = |label, vs, fs| {
            PipelineSpec {
                label,
                vs,
                fs,
                samples: settings.msaa_samples,
                format: target_format,
            }
            .build(device, &layout, &shader)
        };
        let scene = pipeline_of(
            "scene pipeline",
            "vs_main",
            if gpu_fxaa { "fs_encoded" } else { "fs_main" },
        );
        let floor = pipeline_of(
            "floor pipeline",
            "vs_floor",
            if gpu_fxaa {
                "fs_floor_encoded"
            } else {
                "fs_floor"
            },
        );
        Pipelines {
            scene,
            floor,
            globals,
            bind_group,
        }
    }
}

/// One render pipeline of `shader.wgsl`: its entry points, samples and target format.
struct PipelineSpec<'a> {
    label: &'a str,
    vs: &'a str,
    fs: &'a str,
    samples: u32,
    format: wgpu::TextureFormat,
}

impl PipelineSpec<'_> {
    /// Triangle lists of [`Vertex`], back faces culled, depth-tested, no blending.
    fn build(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::PipelineLayout,
        shader: &wgpu::ShaderModule,
    ) -> wgpu::RenderPipeline {
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: shader,
                entry_point: Some(self.vs),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: self.samples,
                mask: !0,
                alpha_to_coverage_enabled: false,
            },
            fragment: Some(wgpu::FragmentState {
                module: shader,
                entry_point: Some(self.fs),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// The render targets: the MSAA colour (with MSAA), the resolved colour the read-back
/// copies, and the depth.
struct Targets {
    msaa_view: Option<wgpu::TextureView>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl Targets {
    fn new(
        device: &wgpu::Device,
        settings: &RenderSettings,
        target_format: wgpu::TextureFormat,
    ) -> Targets {
        let size = wgpu::Extent3d {
            width: settings.width,
            height: settings.height,
            depth_or_array_layers: 1,
        };
        let texture = |label, samples, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let msaa_view = (settings.msaa_samples > 1).then(|| {
            texture(
                "msaa colour",
                settings.msaa_samples,
                target_format,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&Default::default())
        });
        let resolve = texture(
            "resolved colour",
            1,
            target_format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let resolve_view = resolve.create_view(&Default::default());
        let depth_view = texture(
            "depth",
            settings.msaa_samples,
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&Default::default());
        Targets {
            msaa_view,
            resolve,
            resolve_view,
            depth_view,
        }
    }
}

impl Globals {
    fn zeroed_value() -> Globals {
        bytemuck::Zeroable::zeroed()
    }
}
