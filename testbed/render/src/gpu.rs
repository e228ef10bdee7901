//! Headless wgpu device: no surface, no window, no display server.
//!
//! Adapter choice: a real GPU (discrete, then integrated, then virtual) on any enabled
//! backend; without one, Mesa's CPU renderers, preferring the GL backend on llvmpipe
//! through EGL surfaceless (measured faster here than Vulkan on lavapipe). The
//! `WGPU_BACKEND` environment variable (`gl`, `vulkan`, or a comma list) restricts the
//! backends, as in every wgpu program.

use crate::error::{RenderError, Result};

/// A device and queue with a description of the adapter behind them.
#[derive(Debug)]
pub struct GpuContext {
    /// The wgpu device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter, kept for format capability queries.
    pub adapter: wgpu::Adapter,
    /// Adapter name, driver and backend.
    pub info: wgpu::AdapterInfo,
}

/// The backends this build can use.
pub const BUILD_BACKENDS: wgpu::Backends = wgpu::Backends::VULKAN.union(wgpu::Backends::GL);

fn score(info: &wgpu::AdapterInfo) -> u32 {
    use wgpu::{Backend, DeviceType};
    let base = match info.device_type {
        DeviceType::DiscreteGpu => 40,
        DeviceType::IntegratedGpu => 30,
        DeviceType::VirtualGpu => 20,
        DeviceType::Cpu | DeviceType::Other => 10,
    };
    // On a real GPU prefer Vulkan; on Mesa's CPU renderers GL (llvmpipe) is faster.
    let cpu = base == 10;
    let backend = match (info.backend, cpu) {
        (Backend::Vulkan, false) | (Backend::Gl, true) => 2,
        (Backend::Gl, false) | (Backend::Vulkan, true) => 1,
        _ => 0,
    };
    base + backend
}

impl GpuContext {
    /// Opens the best adapter (see the module docs) and a device with default limits.
    pub fn new() -> Result<GpuContext> {
        GpuContext::with_backends(wgpu::Backends::from_env().unwrap_or(BUILD_BACKENDS))
    }

    /// Opens the best adapter among `backends` (intersected with [`BUILD_BACKENDS`]),
    /// ignoring `WGPU_BACKEND`.
    pub fn with_backends(backends: wgpu::Backends) -> Result<GpuContext> {
        let env = std::env::var("WGPU_BACKEND").unwrap_or_else(|_| "unset".to_string());
        let backends = backends & BUILD_BACKENDS;
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let adapters = pollster::block_on(instance.enumerate_adapters(backends));
        let adapter = adapters
            .into_iter()
            .max_by_key(|a| score(&a.get_info()))
            .ok_or_else(|| RenderError::NoAdapter {
                backends: format!("{backends:?}"),
                env: env.clone(),
            })?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("hydromuscle-render"),
            required_features: wgpu::Features::empty(),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::MemoryUsage,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|source| RenderError::Device {
            adapter: format!("{} ({:?})", info.name, info.backend),
            source,
        })?;
        Ok(GpuContext {
            device,
            queue,
            adapter,
            info,
        })
    }

    /// One line naming the adapter, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) on Gl (Cpu)`.
    pub fn describe(&self) -> String {
        format!(
            "{} on {:?} ({:?}, driver {} {})",
            self.info.name,
            self.info.backend,
            self.info.device_type,
            self.info.driver,
            self.info.driver_info
        )
    }
}
