//! Evaluates the lighting model on the GPU for a batch of points: what the tests compare with
//! the Rust core. Runs `shaders/eval.wgsl`, which shares `lighting.wgsl` with the mesh pipeline.

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt as _;

use super::layout::{GpuFrame, GpuLight, GpuMaterial};
use super::{EVAL_WGSL, GpuContext, GpuError, LIGHTING_WGSL};
use crate::scene::Scene;
use crate::shading::Material;

/// The compute pipeline for [`Evaluator::evaluate`].
pub struct Evaluator {
    pipeline: wgpu::ComputePipeline,
}

impl Evaluator {
    /// Builds the pipeline on `context`'s device.
    #[must_use]
    pub fn new(context: &GpuContext) -> Self {
        let module = context.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("eval.wgsl"),
            source: wgpu::ShaderSource::Wgsl(format!("{LIGHTING_WGSL}\n{EVAL_WGSL}").into()),
        });
        let pipeline = context
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("evaluate"),
                layout: None,
                module: &module,
                entry_point: Some("cs_evaluate"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                cache: None,
            });
        Self { pipeline }
    }

    /// The unclamped colour at each (point, normal) under `scene`'s model, viewer and lights,
    /// with `material`.
    pub fn evaluate(
        &self,
        context: &GpuContext,
        scene: &Scene,
        material: &Material,
        cases: &[(Vec3, Vec3)],
    ) -> Result<Vec<Vec3>, GpuError> {
        let device = &context.device;
        let storage = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let frame = GpuFrame::new(scene, Mat4::IDENTITY, scene.lights.len());
        let mut lights: Vec<GpuLight> = scene.lights.iter().map(|l| GpuLight::new(&l.to_light())).collect();
        if lights.is_empty() {
            lights.push(bytemuck::Zeroable::zeroed());
        }
        let inputs: Vec<[f32; 4]> = cases
            .iter()
            .flat_map(|(p, n)| [p.extend(0.0).to_array(), n.extend(0.0).to_array()])
            .collect();
        let size = (cases.len() * 16) as u64;
        let frame_buffer = storage("frame", bytemuck::bytes_of(&frame), wgpu::BufferUsages::UNIFORM);
        let light_buffer = storage("lights", bytemuck::cast_slice(&lights), wgpu::BufferUsages::STORAGE);
        let material_buffer = storage(
            "material",
            bytemuck::bytes_of(&GpuMaterial::new(material)),
            wgpu::BufferUsages::STORAGE,
        );
        let input_buffer = storage("inputs", bytemuck::cast_slice(&inputs), wgpu::BufferUsages::STORAGE);
        let output_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("outputs"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let buffers = [
            &frame_buffer,
            &light_buffer,
            &material_buffer,
            &input_buffer,
            &output_buffer,
        ];
        let entries: Vec<wgpu::BindGroupEntry<'_>> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("evaluate"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("evaluate"),
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups((cases.len() as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output_buffer, 0, &readback, 0, size);
        context.queue.submit([encoder.finish()]);
        let mut out = Vec::with_capacity(cases.len());
        super::read_buffer(device, &readback, |mapped| {
            let values: &[[f32; 4]] = bytemuck::cast_slice(mapped);
            out.extend(values.iter().map(|v| Vec3::new(v[0], v[1], v[2])));
        })?;
        Ok(out)
    }
}
