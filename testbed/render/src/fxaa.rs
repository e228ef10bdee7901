//! FXAA as a GPU pass before the read-back (`fxaa.wgsl`, after T. Lottes' FXAA 3.11
//! "console" variant; the CPU reference with the same constants is
//! [`crate::fxaa_cpu::CpuFxaa`]). The scene is drawn into this pass's input texture as
//! sRGB-encoded values in a plain UNORM format (`shader.wgsl` `fs_encoded`); one
//! full-screen triangle reads it (five texel loads per pixel, four bilinear taps along an
//! edge) and writes the anti-aliased frame into the read-back texture, also UNORM, so the
//! bytes read back are sRGB-encoded as with the other modes.
//!
//! Why on the GPU: the CPU pass cost a second trip over every pixel after the read-back
//! (8-14 ms per 720p frame on the 2-core machine); here the rasteriser (a real GPU, or
//! llvmpipe's threads) does it as part of the frame, and the overlay is still painted
//! after the read-back, so its text stays crisp.

/// Format of the FXAA input and output textures: sRGB-encoded values stored as they are.
pub(crate) const ENCODED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The FXAA pass at one resolution: its input texture, sampler and pipeline.
pub(crate) struct FxaaPass {
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    input_view: wgpu::TextureView,
}

impl FxaaPass {
    /// Sets up the pass for `width` x `height` frames.
    pub(crate) fn new(device: &wgpu::Device, width: u32, height: u32) -> FxaaPass {
        let input = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("fxaa input"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: ENCODED_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let input_view = input.create_view(&Default::default());
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("fxaa bilinear"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("fxaa layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fxaa"),
            layout: &bgl,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&input_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fxaa layout"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("fxaa shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("fxaa.wgsl").into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("fxaa pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_full"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_fxaa"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: ENCODED_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        FxaaPass {
            pipeline,
            bind_group,
            input_view,
        }
    }

    /// The texture the scene is drawn (or resolved) into.
    pub(crate) fn input_view(&self) -> &wgpu::TextureView {
        &self.input_view
    }

    /// Records the pass: the input anti-aliased into `output` (every pixel written).
    pub(crate) fn record(&self, encoder: &mut wgpu::CommandEncoder, output: &wgpu::TextureView) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("fxaa"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: output,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    // SAFETY: the full-screen triangle writes every pixel, without
                    // blending, so the undefined previous contents are never read
                    load: wgpu::LoadOp::DontCare(unsafe { wgpu::LoadOpDontCare::enabled() }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
