//! The wgpu renderer: the same pixels for the app's viewport, `render --backend gpu` and `bench`.
//!
//! [`MeshRenderer`] owns the pipelines and buffers. Each frame, [`MeshRenderer::prepare`] uploads
//! only what changed (uniforms when a parameter changes, a mesh when a shape or level is new) and
//! [`MeshRenderer::paint`] records the draws. [`Offscreen`] wraps it with a texture and readback.

pub mod compute;
pub mod layout;
mod offscreen;

pub use offscreen::Offscreen;

use std::collections::HashMap;
use std::ops::Range;

use wgpu::util::DeviceExt as _;

use crate::geometry::{FRAGMENT_NEWTON_STEPS, Mesh, NormalMethod, join_indices};
use crate::render::{
    View, join_shift, object_in_view, object_mesh, outline_only, silhouette_cap_eye, teapot_newton_steps,
    tessellation_level,
};
use crate::scene::{MAX_LIGHTS, Scene, ShadingFrequency, Shape};
use layout::{GpuFlags, GpuFrame, GpuLight, GpuObject};

/// The lighting functions, shared by every shader module that lights anything.
pub const LIGHTING_WGSL: &str = include_str!("../../../shaders/lighting.wgsl");
/// The surfaces themselves (patches, ray/patch, ray/sphere), for exact shading.
pub const SURFACE_WGSL: &str = include_str!("../../../shaders/surface.wgsl");
/// The mesh pipeline's entry points.
pub const MESH_WGSL: &str = include_str!("../../../shaders/mesh.wgsl");
/// The compute shader that evaluates the model on a buffer of points.
pub const EVAL_WGSL: &str = include_str!("../../../shaders/eval.wgsl");
/// Depth buffer format of every pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Format of the surface buffer the deferred exact teapot's surface pass writes (`surface_seed`
/// in mesh.wgsl: the seed; the key, the patch and the depth). 8 bytes a pixel: with 16 (the
/// interpolated normal kept for the fallback, the depth in full) the plate took 15–20 % longer.
pub const SURFACE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Uint;

/// The mesh shader module's source: the lighting and surface functions, then the pipeline.
#[must_use]
pub fn mesh_shader_source() -> String {
    format!("{LIGHTING_WGSL}\n{SURFACE_WGSL}\n{MESH_WGSL}")
}

/// The teapot's control points as the shaders read them: 16 per patch, row-major.
#[must_use]
pub fn patch_control_points() -> Vec<[f32; 4]> {
    crate::geometry::teapot_patches()
        .iter()
        .flat_map(|patch| patch.control.iter().flatten().map(|p| p.extend(1.0).to_array()))
        .collect()
}

/// Whether the test suites must have a GPU adapter (SHADING_EXPLORER_REQUIRE_GPU=1, set by
/// `.ci/run`): then a missing one fails a test instead of skipping it. The one place the rule
/// lives; every GPU test goes through [`or_skip`].
#[must_use]
pub fn gpu_required() -> bool {
    std::env::var_os("SHADING_EXPLORER_REQUIRE_GPU").is_some_and(|v| v == "1")
}

/// Keeps freed memory for reuse instead of handing the top of the heap back to the system at
/// once (glibc's M_TRIM_THRESHOLD, 64 MB). Lavapipe frees about 13 MB of bins after every frame
/// of the plate at 1280x720; at glibc's default the heap was trimmed each frame and faulted back
/// in, 3,400 fresh pages a frame on the thread that feeds the rasterizer, a quarter of the
/// frame. 32 MB was enough to stop it; 64 leaves room for larger frames.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn keep_freed_memory() {
    const KEPT_FREED_BYTES: libc::c_int = 64 << 20;
    // SAFETY: mallopt takes no pointers and only changes glibc's settings, under its own lock.
    let accepted = unsafe { libc::mallopt(libc::M_TRIM_THRESHOLD, KEPT_FREED_BYTES) };
    if accepted == 0 {
        eprintln!("warning: glibc refused M_TRIM_THRESHOLD; frames may fault freed memory back in");
    }
}

/// Keeps freed memory for reuse (nothing to do where the allocator is not glibc's).
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn keep_freed_memory() {}

/// Keeps a successful command's stderr free of libwayland's "error: XDG_RUNTIME_DIR is invalid
/// or not set in the environment." (printed twice per command where the variable is missing).
/// wgpu enables the Vulkan Wayland surface extension even without a window, and then Mesa's
/// device-select layer asks libwayland for a display to rank the GPUs by, which can only fail
/// there: with no XDG_RUNTIME_DIR (and no absolute WAYLAND_DISPLAY or a WAYLAND_SOCKET) no
/// socket can be found. In that case the layer is turned off (`NODEVICE_SELECT=1`, its own
/// switch) unless the user set it up (`MESA_VK_DEVICE_SELECT`, `DRI_PRIME`, `NODEVICE_SELECT`).
///
/// # Safety
/// Changes the environment: call it before any other thread starts (first in `main`).
pub unsafe fn quiet_wayland_probe() {
    let set = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    let absolute = |name: &str| std::env::var_os(name).is_some_and(|v| v.to_string_lossy().starts_with('/'));
    let wayland_reachable = absolute("XDG_RUNTIME_DIR") || absolute("WAYLAND_DISPLAY") || set("WAYLAND_SOCKET");
    let layer_chosen = ["MESA_VK_DEVICE_SELECT", "DRI_PRIME", "NODEVICE_SELECT"]
        .iter()
        .any(|name| std::env::var_os(name).is_some());
    if !wayland_reachable && !layer_chosen {
        // SAFETY: the caller runs this before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}

/// For test suites: what `made` holds, or `None` after saying why the test skips; panics
/// instead when [`gpu_required`].
pub fn or_skip<T>(made: Result<T, GpuError>) -> Option<T> {
    match made {
        Ok(value) => Some(value),
        Err(e) if gpu_required() => panic!("SHADING_EXPLORER_REQUIRE_GPU=1 but {e}"),
        Err(e) => {
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

/// Why no GPU renderer could be made.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter (no driver, or none that wgpu accepts).
    #[error(
        "no GPU adapter found ({0}); install Mesa's Vulkan driver (Debian: mesa-vulkan-drivers) or use --backend cpu"
    )]
    NoAdapter(String),
    /// The adapter refused a device.
    #[error("the GPU adapter gave no device: {0}")]
    NoDevice(String),
    /// Reading the rendered image back failed.
    #[error("reading the image back from the GPU failed: {0}")]
    Readback(String),
    /// An image side over the device's largest texture.
    #[error("{width}x{height} is larger than this GPU draws: its largest texture side is {limit} pixels")]
    TooLarge {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        limit: u32,
    },
}

/// A headless device and queue, with the adapter's description.
#[derive(Clone)]
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Adapter name and backend, for `bench` and error messages.
    pub adapter: wgpu::AdapterInfo,
}

impl GpuContext {
    /// The largest texture side the device draws, in pixels.
    #[must_use]
    pub fn max_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Opens the default adapter without a window (honours `WGPU_BACKEND`).
    pub fn new() -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))
            .map_err(|e| GpuError::NoDevice(e.to_string()))?;
        Ok(Self {
            device,
            queue,
            adapter: adapter.get_info(),
        })
    }

    /// "name (backend, device type)".
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter.name, self.adapter.backend, self.adapter.device_type
        )
    }
}

/// Maps `buffer` (MAP_READ, its copy submitted), waits for the GPU, hands its bytes to `read`,
/// and unmaps it again.
pub(crate) fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    read: impl FnOnce(&[u8]),
) -> Result<(), GpuError> {
    let failed = |e: &dyn std::fmt::Display| GpuError::Readback(e.to_string());
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        sender.send(result).ok();
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| failed(&e))?;
    receiver.recv().map_err(|e| failed(&e))?.map_err(|e| failed(&e))?;
    read(&slice.get_mapped_range().map_err(|e| failed(&e))?);
    buffer.unmap();
    Ok(())
}

/// Which mesh a draw uses: meshes are shared by every object with the same key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct MeshKey {
    shape: Shape,
    level: u32,
    normals: NormalMethod,
    /// The teapot's outline mesh ([`crate::render::outline_only`]).
    outline: bool,
    /// The sphere's silhouette cap ([`crate::render::silhouette_cap_eye`]), placed for the eye
    /// by the vertex shader.
    cap: bool,
}

/// A mesh on the GPU.
struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// The indices on the teapot's [`crate::geometry::JOIN_PATCHES`] (empty for other shapes).
    join: Range<u32>,
    last_used: u64,
}

/// Frames a mesh stays cached after its last use (zooming back and forth reuses it).
const MESH_CACHE_FRAMES: u64 = 300;

/// The lights in a uniform buffer of [`MAX_LIGHTS`] (WGSL `u_lights`), and what it last held;
/// the shaders read only the first `light_count`.
struct LightUniforms {
    buffer: wgpu::Buffer,
    contents: Vec<GpuLight>,
}

impl LightUniforms {
    fn new(device: &wgpu::Device) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lights"),
            size: (MAX_LIGHTS * size_of::<GpuLight>()) as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            contents: Vec::with_capacity(MAX_LIGHTS),
        }
    }

    /// Uploads `lights` (at most [`MAX_LIGHTS`], as scenes are validated) if they differ from
    /// what the buffer holds.
    fn update(&mut self, queue: &wgpu::Queue, lights: &[GpuLight]) {
        let lights = &lights[..lights.len().min(MAX_LIGHTS)];
        if lights == self.contents.as_slice() {
            return;
        }
        if !lights.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytemuck::cast_slice(lights));
        }
        self.contents.clear();
        self.contents.extend_from_slice(lights);
    }
}

/// One [`GpuObject`] per scene object in a uniform buffer, each at its own aligned offset: a
/// draw binds its object with a dynamic offset, so the shaders read the transform and the
/// material at one address for every vertex and fragment of the draw. (Read from a storage
/// array by a flat-interpolated index, lavapipe gathered them lane by lane: frames took 15 %
/// longer on the plate at level 4, 1280x720.)
struct ObjectUniforms {
    buffer: wgpu::Buffer,
    stride: u64,
    capacity: usize,
    contents: Vec<GpuObject>,
    bytes: Vec<u8>,
}

impl ObjectUniforms {
    fn new(device: &wgpu::Device, capacity: usize) -> Self {
        let alignment = u64::from(device.limits().min_uniform_buffer_offset_alignment);
        let stride = (size_of::<GpuObject>() as u64).div_ceil(alignment) * alignment;
        let capacity = capacity.max(1);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("objects"),
            size: capacity as u64 * stride,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            stride,
            capacity,
            contents: Vec::new(),
            bytes: Vec::new(),
        }
    }

    /// The dynamic offset of object `index`.
    fn offset(&self, index: usize) -> u32 {
        (index as u64 * self.stride) as u32
    }

    /// Uploads `items` if they differ from what the buffer holds; returns whether the buffer was replaced.
    fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, items: &[GpuObject]) -> bool {
        if items == self.contents.as_slice() {
            return false;
        }
        let grown = items.len() > self.capacity;
        if grown {
            *self = Self::new(device, items.len().next_power_of_two());
        }
        self.bytes.clear();
        self.bytes.resize(items.len() * self.stride as usize, 0);
        for (chunk, item) in self.bytes.chunks_exact_mut(self.stride as usize).zip(items) {
            chunk[..size_of::<GpuObject>()].copy_from_slice(bytemuck::bytes_of(item));
        }
        if !items.is_empty() {
            queue.write_buffer(&self.buffer, 0, &self.bytes);
        }
        self.contents.clear();
        self.contents.extend_from_slice(items);
        grown
    }
}

/// Pipelines, buffers and cached meshes for drawing scenes.
pub struct MeshRenderer {
    layout: wgpu::BindGroupLayout,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    samples: u32,
    /// Pipelines built so far, one per specialization (built on first use).
    pipelines: HashMap<Specialization, wgpu::RenderPipeline>,
    frame: wgpu::Buffer,
    frame_contents: Option<GpuFrame>,
    lights: LightUniforms,
    objects: ObjectUniforms,
    patches: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    meshes: HashMap<MeshKey, GpuMesh>,
    /// The draws of the last prepared frame's colour pass (after its resolves).
    draws: Vec<Draw>,
    /// The same for its surface pass (the deferred exact teapots), and their colour pass's
    /// resolves, one per object.
    surface_draws: Vec<Draw>,
    resolves: Vec<Resolve>,
    /// The surface buffer's binding (group 1) and the layout of the pipelines that read it.
    surface_layout: wgpu::BindGroupLayout,
    resolve_pipeline_layout: wgpu::PipelineLayout,
    surface_binding: Option<wgpu::BindGroup>,
    scratch_lights: Vec<GpuLight>,
    scratch_objects: Vec<GpuObject>,
    /// Each object's tessellation level in the last prepared frame.
    scratch_levels: Vec<u32>,
    background: wgpu::Color,
    triangles: usize,
    frame_number: u64,
}

impl MeshRenderer {
    /// Builds the pipelines for a colour target of `format` and a [`DEPTH_FORMAT`] depth
    /// buffer, both with `samples` samples per pixel (1: no multisampling).
    #[must_use]
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(mesh_shader_source().into()),
        });
        let entry = |binding, ty, has_dynamic_offset| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mesh bindings"),
            entries: &[
                entry(0, wgpu::BufferBindingType::Uniform, false),
                entry(1, wgpu::BufferBindingType::Uniform, false),
                entry(2, wgpu::BufferBindingType::Uniform, true),
                entry(3, wgpu::BufferBindingType::Uniform, false),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let surface_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("surface buffer"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let resolve_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh resolve"),
            bind_group_layouts: &[Some(&layout), Some(&surface_layout)],
            immediate_size: 0,
        });
        let frame = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: size_of::<GpuFrame>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let lights = LightUniforms::new(device);
        let objects = ObjectUniforms::new(device, 32);
        let patches = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("teapot patches"),
            contents: bytemuck::cast_slice(&patch_control_points()),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind_group = Self::bind(device, &layout, [&frame, &lights.buffer, &objects.buffer, &patches]);
        Self {
            layout,
            module,
            pipeline_layout,
            format,
            samples,
            pipelines: HashMap::new(),
            frame,
            frame_contents: None,
            lights,
            objects,
            patches,
            bind_group,
            meshes: HashMap::new(),
            draws: Vec::new(),
            surface_draws: Vec::new(),
            resolves: Vec::new(),
            surface_layout,
            resolve_pipeline_layout,
            surface_binding: None,
            scratch_lights: Vec::new(),
            scratch_objects: Vec::new(),
            scratch_levels: Vec::new(),
            background: wgpu::Color::BLACK,
            triangles: 0,
            frame_number: 0,
        }
    }

    /// The bind group of the frame uniforms, lights, objects and patches.
    fn bind(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, buffers: [&wgpu::Buffer; 4]) -> wgpu::BindGroup {
        let [frame, lights, objects, patches] = buffers;
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("mesh bindings"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: lights.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: objects,
                        offset: 0,
                        size: wgpu::BufferSize::new(size_of::<GpuObject>() as u64),
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: patches.as_entire_binding(),
                },
            ],
        })
    }

    /// Triangles drawn by the last prepared frame.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles
    }

    /// The clear colour of the last prepared frame.
    #[must_use]
    pub fn background(&self) -> wgpu::Color {
        self.background
    }

    /// The uniforms the shaders receive for the last prepared frame (for tests and the inspector).
    #[must_use]
    pub fn uploaded(&self) -> (Option<GpuFrame>, &[GpuLight], &[GpuObject]) {
        (self.frame_contents, &self.lights.contents, &self.objects.contents)
    }

    /// Uploads what changed since the last frame and makes sure every needed mesh exists.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene, view: &View) {
        self.frame_number += 1;
        self.scratch_lights.clear();
        self.scratch_lights
            .extend(scene.lights.iter().map(|l| GpuLight::new(&scene.light(l))));
        self.scratch_levels.clear();
        self.scratch_levels
            .extend((0..scene.objects.len()).map(|i| tessellation_level(scene, i, view)));
        self.scratch_objects.clear();
        self.scratch_objects
            .extend(self.scratch_levels.iter().enumerate().map(|(i, &level)| {
                let shift = if outline_only(scene, i) { join_shift(level) } else { 0.0 };
                GpuObject::new((i, &scene.objects[i]), scene.material(i), view, shift)
            }));
        let frame = GpuFrame::for_view(scene, view, scene.lights.len());
        if self.frame_contents != Some(frame) {
            queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&frame));
            self.frame_contents = Some(frame);
        }
        self.lights.update(queue, &self.scratch_lights);
        if self.objects.update(device, queue, &self.scratch_objects) {
            self.bind_group = Self::bind(
                device,
                &self.layout,
                [&self.frame, &self.lights.buffer, &self.objects.buffer, &self.patches],
            );
        }
        self.draws.clear();
        self.surface_draws.clear();
        self.resolves.clear();
        self.triangles = 0;
        let lighting = LightingSpecialization::of(scene);
        for (index, object) in scene.objects.iter().enumerate() {
            if !object_in_view(scene, index, view) {
                continue;
            }
            let level = self.scratch_levels[index];
            // Meshes are shared by every object that would build the same one: the plane's
            // does not depend on the method, and exact normals draw the gradient mesh.
            let normals = match (object.shape, object.normals) {
                (Shape::Plane, _) | (_, NormalMethod::Exact) => NormalMethod::Gradient,
                (_, n) => n,
            };
            let key = MeshKey {
                shape: object.shape,
                level,
                normals,
                outline: outline_only(scene, index),
                cap: silhouette_cap_eye(scene, index, view).is_some(),
            };
            let frame_number = self.frame_number;
            let mesh = self
                .meshes
                .entry(key)
                .or_insert_with(|| upload_mesh(device, &object_mesh(scene, index, level, key.cap), key.shape));
            mesh.last_used = frame_number;
            self.triangles += mesh.index_count as usize / 3;
            let surface = match (scene.shading, object.normals, object.shape) {
                _ if key.cap => Surface::ExactSphereCap,
                (f, NormalMethod::Exact, Shape::Sphere) if f.per_fragment() => Surface::ExactSphere,
                (f, NormalMethod::Exact, Shape::Teapot) if f.per_fragment() => Surface::ExactTeapot,
                _ => Surface::Interpolated,
            };
            let specialization = Specialization {
                frequency: scene.shading,
                lighting,
                surface,
                front_faces_only: object.shape.front_faces_only(),
                newton_steps: if surface.solves_patch() {
                    teapot_newton_steps(level)
                } else {
                    FRAGMENT_NEWTON_STEPS
                },
            };
            let (count, join) = (mesh.index_count, mesh.join.clone());
            let deferred = self.samples == 1 && surface == Surface::ExactTeapot;
            let layouts = [&self.pipeline_layout, &self.resolve_pipeline_layout];
            let (module, format, samples) = (&self.module, self.format, self.samples);
            let mut build = |key: Specialization| {
                self.pipelines
                    .entry(key)
                    .or_insert_with_key(|key| build_pipeline(device, module, layouts, format, samples, key));
            };
            for (specialization, indices) in split_at_joins(specialization, count, join) {
                if deferred {
                    let seeded = specialization.on(specialization.surface.seeded());
                    build(seeded);
                    self.surface_draws.push((key, index, seeded, indices));
                } else {
                    build(specialization);
                    self.draws.push((key, index, specialization, indices));
                }
            }
            if deferred {
                let resolve = Specialization {
                    front_faces_only: false,
                    ..specialization.on(Surface::ExactTeapotResolve)
                };
                build(resolve);
                self.resolves.push(Resolve {
                    object: index,
                    specialization: resolve,
                    scissor: object_scissor(scene, index, view),
                });
            }
        }
        let frame_number = self.frame_number;
        self.meshes
            .retain(|_, m| frame_number - m.last_used < MESH_CACHE_FRAMES);
        let [r, g, b] = scene.background.to_array().map(f64::from);
        self.background = wgpu::Color { r, g, b, a: 1.0 };
    }

    /// Whether the last prepared frame has a surface pass ([`MeshRenderer::paint_surfaces`]
    /// before [`MeshRenderer::paint`]): deferred exact teapots, drawn without multisampling.
    #[must_use]
    pub fn has_surface_pass(&self) -> bool {
        !self.surface_draws.is_empty()
    }

    /// Binds the surface buffer the colour pass reads (a [`SURFACE_FORMAT`] texture of the
    /// frame's size, which the surface pass draws into); call it when that texture is made.
    pub fn bind_surface_buffer(&mut self, device: &wgpu::Device, view: &wgpu::TextureView) {
        self.surface_binding = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("surface buffer"),
            layout: &self.surface_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(view),
            }],
        }));
    }

    /// Records the surface pass of the last prepared frame: into a [`SURFACE_FORMAT`] target
    /// (not cleared: the resolves read only where this pass drew) and a cleared depth buffer
    /// that the colour pass then loads.
    pub fn paint_surfaces(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.paint_draws(pass, &self.surface_draws);
    }

    /// Records the colour pass of the last prepared frame: the deferred teapots' resolves
    /// (reading the buffer [`MeshRenderer::bind_surface_buffer`] bound), then the other draws.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        if let Some(surface) = &self.surface_binding {
            pass.set_bind_group(1, surface, &[]);
            for resolve in &self.resolves {
                let Some(pipeline) = self.pipelines.get(&resolve.specialization) else {
                    continue;
                };
                let [x, y, width, height] = resolve.scissor;
                if width == 0 || height == 0 {
                    continue;
                }
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &self.bind_group, &[self.objects.offset(resolve.object)]);
                pass.set_scissor_rect(x, y, width, height);
                pass.draw(0..3, 0..1);
            }
        }
        if let (Some(frame), false) = (self.frame_contents, self.resolves.is_empty()) {
            let [width, height, ..] = frame.viewport;
            pass.set_scissor_rect(0, 0, width as u32, height as u32);
        }
        self.paint_draws(pass, &self.draws);
    }

    fn paint_draws(&self, pass: &mut wgpu::RenderPass<'_>, draws: &[Draw]) {
        // One draw per object, its transform and material bound by a dynamic offset; objects
        // that share a mesh or a pipeline share it, bound again only when it changes.
        let mut bound: Option<&MeshKey> = None;
        let mut bound_pipeline: Option<&Specialization> = None;
        for (key, index, specialization, indices) in draws {
            let (Some(mesh), Some(pipeline)) = (self.meshes.get(key), self.pipelines.get(specialization)) else {
                continue;
            };
            if bound_pipeline != Some(specialization) {
                pass.set_pipeline(pipeline);
                bound_pipeline = Some(specialization);
            }
            if bound != Some(key) {
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                bound = Some(key);
            }
            pass.set_bind_group(0, &self.bind_group, &[self.objects.offset(*index)]);
            pass.draw_indexed(indices.clone(), 0, 0..1);
        }
    }
}

/// Where a per-fragment pipeline takes its point and normal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
enum Surface {
    /// Interpolated from the vertices.
    #[default]
    Interpolated,
    /// The exact sphere: each fragment's view ray against the sphere (`fs_sphere_exact`).
    ExactSphere,
    /// The exact sphere on its silhouette cap, placed for the eye by `vs_sphere_cap`.
    ExactSphereCap,
    /// The exact teapot patch, by ray/patch Newton steps (`fs_fragment_exact`).
    ExactTeapot,
    /// The exact teapot patch on the handle's and the spout root's triangles near the body
    /// ([`crate::geometry::join_indices`]), hidden where the body is in front
    /// (`fs_fragment_exact_join`).
    ExactTeapotJoin,
    /// The deferred exact teapot's surface pass: its seed into the surface buffer
    /// (`fs_surface_seed`).
    ExactTeapotSeed,
    /// The same on the join triangles, hidden where the body is in front (`fs_surface_seed_join`).
    ExactTeapotJoinSeed,
    /// The deferred exact teapot's colour pass: each pixel of the object solved and shaded
    /// from the surface buffer, once (`fs_resolve_teapot`).
    ExactTeapotResolve,
}

impl Surface {
    /// The surface pass's twin of a forward exact teapot surface (itself for any other).
    fn seeded(self) -> Self {
        match self {
            Surface::ExactTeapot => Surface::ExactTeapotSeed,
            Surface::ExactTeapotJoin => Surface::ExactTeapotJoinSeed,
            other => other,
        }
    }

    /// Whether its shader solves the ray/patch equation (reads FRAGMENT_NEWTON_STEPS).
    fn solves_patch(self) -> bool {
        matches!(
            self,
            Surface::ExactTeapot
                | Surface::ExactTeapotJoin
                | Surface::ExactTeapotJoinSeed
                | Surface::ExactTeapotResolve
        )
    }
}

/// One draw: its mesh, the object index, the pipeline and the range of indices.
type Draw = (MeshKey, usize, Specialization, Range<u32>);

/// A deferred teapot's colour pass draw: its object, pipeline and scissor rectangle (x, y,
/// width, height in pixels, around its box's projection, [`object_scissor`]).
struct Resolve {
    object: usize,
    specialization: Specialization,
    scissor: [u32; 4],
}

/// The teapot's box in its own space: its control points' (the surface lies in their hull).
fn teapot_box() -> [glam::Vec3; 2] {
    static BOX: std::sync::OnceLock<[glam::Vec3; 2]> = std::sync::OnceLock::new();
    *BOX.get_or_init(|| {
        let points = crate::geometry::teapot_patches()
            .iter()
            .flat_map(|p| p.control.iter().flatten());
        points.fold([glam::Vec3::INFINITY, glam::Vec3::NEG_INFINITY], |[lo, hi], &p| {
            [lo.min(p), hi.max(p)]
        })
    })
}

/// The pixels teapot `index` of `scene` can cover in `view`, as a scissor rectangle (x, y,
/// width, height): its box's corners projected, widened by a pixel, or the whole image where a
/// corner lies behind the eye.
fn object_scissor(scene: &Scene, index: usize, view: &View) -> [u32; 4] {
    let world_from_object = scene.objects[index].transform().world_from_object();
    let [lo_box, hi_box] = teapot_box();
    let size = glam::Vec2::new(view.width as f32, view.height as f32);
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::INFINITY), glam::Vec2::splat(f32::NEG_INFINITY));
    for corner in crate::render::cull::box_corners(lo_box, hi_box) {
        let Some(pixel) = view.pixel(world_from_object.transform_point3(corner)) else {
            return [0, 0, view.width, view.height];
        };
        lo = lo.min(pixel);
        hi = hi.max(pixel);
    }
    let lo = (lo - 1.0).floor().clamp(glam::Vec2::ZERO, size);
    let hi = (hi + 1.0).ceil().clamp(glam::Vec2::ZERO, size);
    [lo.x as u32, lo.y as u32, (hi.x - lo.x) as u32, (hi.y - lo.y) as u32]
}

/// The draws of a mesh of `count` indices with `specialization`: one, or for the exact teapot
/// three, its `join` indices with the pipeline that tests the body in front
/// ([`Surface::ExactTeapotJoin`]) and the rest with the one that does not, so that no other
/// fragment pays for the test.
fn split_at_joins(
    specialization: Specialization,
    count: u32,
    join: Range<u32>,
) -> impl Iterator<Item = (Specialization, Range<u32>)> {
    let joined = specialization.on(Surface::ExactTeapotJoin);
    let (before, on_join, after) = if specialization.surface == Surface::ExactTeapot {
        (0..join.start, join.clone(), join.end..count)
    } else {
        (0..count, 0..0, 0..0)
    };
    [(specialization, before), (joined, on_join), (specialization, after)]
        .into_iter()
        .filter(|(_, indices)| !indices.is_empty())
}

/// The override constants of `lighting.wgsl` a mesh pipeline for a scene is built with: the
/// model, convention and viewer (the flags of `GpuFrame`), the lights' kinds (LIGHTS: 0 every
/// light directional, 1 every light a point light, 2 mixed) and their number (LIGHT_COUNT, a
/// loop bound fixed at build time; see lighting.wgsl). The branches on them fold away, where
/// lavapipe would run both sides of a branch that varies. The compute shader builds the
/// same ones for the parity tests, or keeps the defaults (read at run time).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LightingSpecialization {
    model: u32,
    convention: u32,
    viewer: u32,
    lights: u32,
    light_count: u32,
}

impl LightingSpecialization {
    /// The specialization for `scene`.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let flags = GpuFlags::new(scene, scene.lights.len());
        let points = scene
            .lights
            .iter()
            .filter(|l| matches!(scene.light(l).kind, crate::shading::LightKind::Point(_)))
            .count();
        Self {
            model: flags.model,
            convention: flags.convention,
            viewer: flags.viewer,
            lights: match points {
                0 => 0,
                p if p == scene.lights.len() => 1,
                _ => 2,
            },
            light_count: flags.light_count,
        }
    }

    /// The override constants by their WGSL names.
    #[must_use]
    pub fn constants(&self) -> [(&'static str, f64); 5] {
        [
            ("MODEL", f64::from(self.model)),
            ("CONVENTION", f64::from(self.convention)),
            ("VIEWER", f64::from(self.viewer)),
            ("LIGHTS", f64::from(self.lights)),
            ("LIGHT_COUNT", f64::from(self.light_count)),
        ]
    }
}

/// What a mesh pipeline is specialized for: the shading frequency and surface (which entry
/// points), the lighting constants and whether back faces are culled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
struct Specialization {
    frequency: ShadingFrequency,
    lighting: LightingSpecialization,
    surface: Surface,
    /// Back faces culled ([`Shape::front_faces_only`]).
    front_faces_only: bool,
    /// The exact teapot's Newton steps per fragment ([`teapot_newton_steps`]); the shader's
    /// default, [`FRAGMENT_NEWTON_STEPS`], for surfaces that do not solve, so that their
    /// pipelines are one whatever the object's level.
    newton_steps: u32,
}

impl Specialization {
    /// The same pipeline drawing `surface`, its Newton steps kept only where that surface
    /// solves the ray/patch equation (the surface pass's plain seed does not).
    fn on(self, surface: Surface) -> Self {
        let newton_steps = if surface.solves_patch() {
            self.newton_steps
        } else {
            FRAGMENT_NEWTON_STEPS
        };
        Self {
            surface,
            newton_steps,
            ..self
        }
    }
}

/// Builds the pipeline for `key`: with `layouts[0]`, or `layouts[1]` (the surface buffer's
/// group added) for the deferred teapots' resolve.
fn build_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layouts: [&wgpu::PipelineLayout; 2],
    format: wgpu::TextureFormat,
    samples: u32,
    key: &Specialization,
) -> wgpu::RenderPipeline {
    let resolve = key.surface == Surface::ExactTeapotResolve;
    let target = match key.surface {
        Surface::ExactTeapotSeed | Surface::ExactTeapotJoinSeed => SURFACE_FORMAT,
        _ => format,
    };
    let (vs, fs) = match (key.frequency, key.surface) {
        (_, Surface::ExactTeapotSeed) => ("vs_surface", "fs_surface_seed"),
        (_, Surface::ExactTeapotJoinSeed) => ("vs_join", "fs_surface_seed_join"),
        (_, Surface::ExactTeapotResolve) => ("vs_resolve", "fs_resolve_teapot"),
        (ShadingFrequency::Vertex, _) => ("vs_vertex_lit", "fs_vertex_lit"),
        (_, Surface::Interpolated) => ("vs_fragment_lit", "fs_fragment_lit"),
        (_, Surface::ExactSphere) => ("vs_fragment_lit", "fs_sphere_exact"),
        (_, Surface::ExactSphereCap) => ("vs_sphere_cap", "fs_sphere_exact"),
        (_, Surface::ExactTeapot) => ("vs_fragment_lit", "fs_fragment_exact"),
        (_, Surface::ExactTeapotJoin) => ("vs_join", "fs_fragment_exact_join"),
    };
    let normals_view = if key.frequency == ShadingFrequency::Normals {
        1.0
    } else {
        0.0
    };
    let mut constants = key.lighting.constants().to_vec();
    constants.push(("NORMALS_VIEW", normals_view));
    constants.push(("FRAGMENT_NEWTON_STEPS", f64::from(key.newton_steps)));
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..wgpu::PipelineCompilationOptions::default()
    };
    let vertices = [Some(wgpu::VertexBufferLayout {
        array_stride: size_of::<[f32; 9]>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
    })];
    // The resolve's triangle at the far plane passes only where the surface pass drew.
    let (depth_write, depth_compare) = if resolve {
        (false, wgpu::CompareFunction::Greater)
    } else {
        (true, wgpu::CompareFunction::Less)
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(vs),
        layout: Some(layouts[usize::from(resolve)]),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: options.clone(),
            buffers: if resolve { &[] } else { &vertices },
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: key.front_faces_only.then_some(wgpu::Face::Back),
            ..wgpu::PrimitiveState::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(depth_write),
            depth_compare: Some(depth_compare),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..wgpu::MultisampleState::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: options,
            targets: &[Some(target.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn upload_mesh(device: &wgpu::Device, mesh: &Mesh, shape: Shape) -> GpuMesh {
    let vertices: Vec<[f32; 9]> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .enumerate()
        .map(|(i, (p, n))| {
            let s = mesh.surface.get(i).copied().unwrap_or(glam::Vec3::ZERO);
            [p.x, p.y, p.z, n.x, n.y, n.z, s.x, s.y, s.z]
        })
        .collect();
    GpuMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: mesh.indices.len() as u32,
        join: match shape {
            Shape::Teapot => {
                let join = join_indices(mesh);
                join.start as u32..join.end as u32
            }
            _ => 0..0,
        },
        last_used: 0,
    }
}
