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

use crate::geometry::{Mesh, NormalMethod, join_indices};
use crate::render::{
    View, join_shift, object_in_view, object_mesh, outline_only, silhouette_cap_eye, tessellation_level,
};
use crate::scene::{Scene, ShadingFrequency, Shape};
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
}

/// Why `device` cannot run the mesh pipelines, if it cannot: they read the lights and the
/// teapot's control points from two storage buffers in the vertex and fragment stages, which
/// WebGL 2's limits (a GL device made with them) do not allow.
#[must_use]
pub fn unsupported(device: &wgpu::Device) -> Option<String> {
    let limit = device.limits().max_storage_buffers_per_shader_stage;
    (limit < 2).then(|| format!("the GPU device allows {limit} storage buffers per shader stage; the renderer needs 2"))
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

/// A storage buffer that grows as needed and remembers what it last held.
struct Storage<T> {
    buffer: wgpu::Buffer,
    capacity: usize,
    contents: Vec<T>,
}

impl<T: bytemuck::Pod + PartialEq> Storage<T> {
    fn new(device: &wgpu::Device, label: &str, capacity: usize) -> Self {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: (capacity.max(1) * size_of::<T>()) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            buffer,
            capacity: capacity.max(1),
            contents: Vec::new(),
        }
    }

    /// Uploads `items` if they differ from what the buffer holds; returns whether the buffer was replaced.
    fn update(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, label: &str, items: &[T]) -> bool {
        if items == self.contents.as_slice() {
            return false;
        }
        let grown = items.len() > self.capacity;
        if grown {
            *self = Self::new(device, label, items.len().next_power_of_two());
        }
        if !items.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytemuck::cast_slice(items));
        }
        self.contents.clear();
        self.contents.extend_from_slice(items);
        grown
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
    lights: Storage<GpuLight>,
    objects: ObjectUniforms,
    patches: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    meshes: HashMap<MeshKey, GpuMesh>,
    /// The mesh, the object index, the pipeline and the indices of each draw of the last
    /// prepared frame.
    draws: Vec<(MeshKey, usize, Specialization, Range<u32>)>,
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
                entry(1, wgpu::BufferBindingType::Storage { read_only: true }, false),
                entry(2, wgpu::BufferBindingType::Uniform, true),
                entry(3, wgpu::BufferBindingType::Storage { read_only: true }, false),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mesh"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let frame = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame"),
            size: size_of::<GpuFrame>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let lights = Storage::new(device, "lights", 8);
        let objects = ObjectUniforms::new(device, 32);
        let patches = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("teapot patches"),
            contents: bytemuck::cast_slice(&patch_control_points()),
            usage: wgpu::BufferUsages::STORAGE,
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
                GpuObject::new(&scene.objects[i], scene.material(i), view, shift)
            }));
        let frame = GpuFrame::for_view(scene, view, scene.lights.len());
        if self.frame_contents != Some(frame) {
            queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&frame));
            self.frame_contents = Some(frame);
        }
        let grown_lights = self.lights.update(device, queue, "lights", &self.scratch_lights);
        let grown_objects = self.objects.update(device, queue, &self.scratch_objects);
        if grown_lights || grown_objects {
            self.bind_group = Self::bind(
                device,
                &self.layout,
                [&self.frame, &self.lights.buffer, &self.objects.buffer, &self.patches],
            );
        }
        self.draws.clear();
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
            };
            let (count, join) = (mesh.index_count, mesh.join.clone());
            for (specialization, indices) in split_at_joins(specialization, count, join) {
                let (module, layout, format, samples) =
                    (&self.module, &self.pipeline_layout, self.format, self.samples);
                self.pipelines
                    .entry(specialization)
                    .or_insert_with_key(|key| build_pipeline(device, module, layout, format, samples, key));
                self.draws.push((key, index, specialization, indices));
            }
        }
        let frame_number = self.frame_number;
        self.meshes
            .retain(|_, m| frame_number - m.last_used < MESH_CACHE_FRAMES);
        let [r, g, b] = scene.background.to_array().map(f64::from);
        self.background = wgpu::Color { r, g, b, a: 1.0 };
    }

    /// Records the draws of the last prepared frame.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        // One draw per object, its transform and material bound by a dynamic offset; objects
        // that share a mesh or a pipeline share it, bound again only when it changes.
        let mut bound: Option<&MeshKey> = None;
        let mut bound_pipeline: Option<&Specialization> = None;
        for (key, index, specialization, indices) in &self.draws {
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
    let joined = Specialization {
        surface: Surface::ExactTeapotJoin,
        ..specialization
    };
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
}

fn build_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    samples: u32,
    key: &Specialization,
) -> wgpu::RenderPipeline {
    let (vs, fs) = match (key.frequency, key.surface) {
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
    let options = wgpu::PipelineCompilationOptions {
        constants: &constants,
        ..wgpu::PipelineCompilationOptions::default()
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(vs),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: options.clone(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<[f32; 9]>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
            })],
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: key.front_faces_only.then_some(wgpu::Face::Back),
            ..wgpu::PrimitiveState::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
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
            targets: &[Some(format.into())],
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
