//! Rendering into a texture and reading it back: `render --backend gpu`, `bench`, screenshots.

use super::{DEPTH_FORMAT, GpuContext, GpuError, MeshRenderer, SURFACE_FORMAT};
use crate::render::View;
use crate::scene::Scene;

/// Colour format of offscreen images: colours as computed, no sRGB curve (like the CPU renderer).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Textures and the readback buffer for one image size.
struct Target {
    width: u32,
    height: u32,
    color: wgpu::TextureView,
    color_texture: wgpu::Texture,
    /// The multisampled colour buffer that resolves into `color` (none without MSAA).
    multisampled: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    /// The deferred exact teapots' surface buffer (none with MSAA, which draws them forward).
    surface: Option<wgpu::TextureView>,
    readback: wgpu::Buffer,
    padded_row: u32,
}

impl Target {
    fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Self {
        let texture = |label, format, usage, sample_count| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color_texture = texture(
            "offscreen colour",
            OFFSCREEN_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            1,
        );
        let multisampled = (samples > 1).then(|| {
            texture(
                "offscreen multisampled colour",
                OFFSCREEN_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
                samples,
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth_texture = texture(
            "offscreen depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            samples,
        );
        let surface = (samples == 1).then(|| {
            texture(
                "surface buffer",
                SURFACE_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
                1,
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        // Rows of a texture-to-buffer copy must be padded to 256 bytes.
        let padded_row = (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self {
            width,
            height,
            color: color_texture.create_view(&wgpu::TextureViewDescriptor::default()),
            color_texture,
            multisampled,
            depth: depth_texture.create_view(&wgpu::TextureViewDescriptor::default()),
            surface,
            readback,
            padded_row,
        }
    }
}

/// A headless GPU renderer with its own device.
pub struct Offscreen {
    /// Device, queue and adapter.
    pub context: GpuContext,
    renderer: MeshRenderer,
    target: Option<Target>,
    samples: u32,
}

impl Offscreen {
    /// Opens the default adapter and builds the pipelines (no multisampling).
    pub fn new() -> Result<Self, GpuError> {
        Ok(Self::with_context(GpuContext::new()?))
    }

    /// Builds the pipelines on an existing device (the app shares eframe's), no multisampling.
    #[must_use]
    pub fn with_context(context: GpuContext) -> Self {
        Self::with_samples(context, 1)
    }

    /// Builds the pipelines with `samples` samples per pixel (1, or 4 for MSAA; pixels then
    /// differ from the CPU renderer's at edges).
    #[must_use]
    pub fn with_samples(context: GpuContext, samples: u32) -> Self {
        let renderer = MeshRenderer::new(&context.device, OFFSCREEN_FORMAT, samples);
        Self {
            context,
            renderer,
            target: None,
            samples,
        }
    }

    /// The colour texture of the last frame (replaced when the size changes).
    #[must_use]
    pub fn color_view(&self) -> Option<&wgpu::TextureView> {
        self.target.as_ref().map(|t| &t.color)
    }

    /// The renderer (for its triangle count and uploaded uniforms).
    #[must_use]
    pub fn renderer(&self) -> &MeshRenderer {
        &self.renderer
    }

    /// Draws one frame of `scene` at `width` × `height` and waits for the GPU to finish it;
    /// returns whether the colour texture was made anew (a new size).
    pub fn draw(&mut self, scene: &Scene, width: u32, height: u32) -> bool {
        self.submit(scene, width, height, false)
    }

    /// Draws one frame and reads it back as an image; a side over the device's largest texture
    /// is refused (wgpu would end the thread at the texture's creation).
    pub fn render(&mut self, scene: &Scene, width: u32, height: u32) -> Result<image::RgbaImage, GpuError> {
        let limit = self.context.max_side();
        if width > limit || height > limit {
            return Err(GpuError::TooLarge { width, height, limit });
        }
        self.submit(scene, width, height, true);
        let target = self.target.as_ref().expect("submit made the target");
        let mut pixels = Vec::with_capacity((4 * width * height) as usize);
        super::read_buffer(&self.context.device, &target.readback, |mapped| {
            for row in mapped.chunks_exact(target.padded_row as usize) {
                pixels.extend_from_slice(&row[..(4 * width) as usize]);
            }
        })?;
        image::RgbaImage::from_raw(width, height, pixels).ok_or_else(|| GpuError::Readback("short image".to_owned()))
    }

    fn submit(&mut self, scene: &Scene, width: u32, height: u32, read_back: bool) -> bool {
        let device = &self.context.device;
        let resized = self
            .target
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (width, height));
        if resized {
            let target = Target::new(device, width, height, self.samples);
            if let Some(surface) = &target.surface {
                self.renderer.bind_surface_buffer(device, surface);
            }
            self.target = Some(target);
        }
        let target = self.target.as_ref().expect("made above");
        let view = View::new(scene, width, height);
        self.renderer.prepare(device, &self.context.queue, scene, &view);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("offscreen"),
        });
        let surface_pass = target.surface.as_ref().filter(|_| self.renderer.has_surface_pass());
        if let Some(surface) = surface_pass {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("offscreen surfaces"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: surface,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        // Not cleared: the colour pass reads only where the surface pass drew
                        // (its depth test), so a clear bought nothing (12 % of the plate's
                        // frame when the buffer held 16 bytes a pixel).
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.renderer.paint_surfaces(&mut pass);
        }
        {
            // After a surface pass, its depth is the colour pass's start.
            let depth_load = if surface_pass.is_some() {
                wgpu::LoadOp::Load
            } else {
                wgpu::LoadOp::Clear(1.0)
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("offscreen"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target.multisampled.as_ref().unwrap_or(&target.color),
                    depth_slice: None,
                    resolve_target: target.multisampled.as_ref().map(|_| &target.color),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(self.renderer.background()),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: depth_load,
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.renderer.paint(&mut pass);
        }
        if read_back {
            encoder.copy_texture_to_buffer(
                target.color_texture.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &target.readback,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(target.padded_row),
                        rows_per_image: Some(height),
                    },
                },
                wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
            );
        }
        self.context.queue.submit([encoder.finish()]);
        if !read_back {
            self.context.device.poll(wgpu::PollType::wait_indefinitely()).ok();
        }
        resized
    }
}
