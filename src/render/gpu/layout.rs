//! The GPU mirrors of the shader structs (`shaders/lighting.wgsl`, `shaders/mesh.wgsl`).
//!
//! Every field is a vec4 or a mat4x4, so the WGSL layout has no hidden padding; the test
//! `gpu_layout_matches_wgsl` in tests/gpu.rs compares sizes and offsets with naga's reflection.
//! Keep in sync with the WGSL structs of the same names.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use crate::render::View;
use crate::scene::{ObjectSpec, Scene, ViewerMode};
use crate::shading::{Convention, Light, LightKind, Material, Model};

/// WGSL `Light`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuLight {
    /// xyz: position (w = 1) or direction toward the light (w = 0).
    pub place: [f32; 4],
    /// I_a.
    pub ambient: [f32; 4],
    /// I_d.
    pub diffuse: [f32; 4],
    /// I_s.
    pub specular: [f32; 4],
    /// a, b, c.
    pub attenuation: [f32; 4],
}

/// WGSL `Material`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuMaterial {
    /// k_a.
    pub ambient: [f32; 4],
    /// k_d.
    pub diffuse: [f32; 4],
    /// k_s.
    pub specular: [f32; 4],
    /// Emission.
    pub emission: [f32; 4],
    /// x: α, y: β.
    pub exponents: [f32; 4],
}

/// WGSL `Frame`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuFrame {
    /// clip_from_world, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position (local) or direction toward the camera (infinite).
    pub viewer: [f32; 4],
    /// A.
    pub global_ambient: [f32; 4],
    /// Which model, convention, light count and viewer the lighting uses.
    pub flags: GpuFlags,
    /// xyz: the eye; w: 1 perspective, 0 orthographic (view rays for exact surfaces).
    pub eye: [f32; 4],
    /// The unit view direction (the orthographic view ray).
    pub forward: [f32; 4],
    /// x: the exposure every displayed colour is multiplied by before clamping.
    pub display: [f32; 4],
    /// xy: the image's width and height in pixels.
    pub viewport: [f32; 4],
}

/// WGSL `Flags`: the switches of the lighting, one word each.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct GpuFlags {
    /// 0 Phong, 1 Blinn.
    pub model: u32,
    /// 0 the lecture's, 1 OpenGL's.
    pub convention: u32,
    /// How many of the lights buffer's entries are lit.
    pub light_count: u32,
    /// 0 infinite, 1 local.
    pub viewer: u32,
}

/// WGSL `Object`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct GpuObject {
    /// world_from_object, column-major.
    pub world_from_object: [[f32; 4]; 4],
    /// Inverse transpose of the upper 3×3, in the upper 3×3.
    pub normal_matrix: [[f32; 4]; 4],
    /// The inverse of world_from_object (view rays into the object's space).
    pub object_from_world: [[f32; 4]; 4],
    /// object_from_world times the view's world_from_clip: the deferred colour pass's object
    /// points from their depth.
    pub object_from_clip: [[f32; 4]; 4],
    /// The eye in the object's space: w = 1 the eye point, w = 0 the direction toward a viewer
    /// at infinity ([`crate::render::View::eye_in`]; where a silhouette cap is placed from).
    pub eye: [f32; 4],
    /// x: how far `vs_join` moves a join triangle's vertices toward the eye, in the object's
    /// units ([`crate::render::join_shift`]; 0 where the object has none).
    pub join_shift: [f32; 4],
    /// The object's material.
    pub material: GpuMaterial,
    /// x: the object's index + 1, which the surface pass writes for the deferred colour pass.
    pub key: [u32; 4],
}

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    v.extend(w).to_array()
}

impl GpuLight {
    /// The light as the shader reads it.
    #[must_use]
    pub fn new(light: &Light) -> Self {
        let place = match light.kind {
            LightKind::Point(p) => v4(p, 1.0),
            LightKind::Directional(d) => v4(d, 0.0),
        };
        Self {
            place,
            ambient: v4(light.ambient, 0.0),
            diffuse: v4(light.diffuse, 0.0),
            specular: v4(light.specular, 0.0),
            attenuation: v4(light.attenuation, 0.0),
        }
    }
}

impl GpuMaterial {
    /// The material as the shader reads it.
    #[must_use]
    pub fn new(m: &Material) -> Self {
        Self {
            ambient: v4(m.ambient, 0.0),
            diffuse: v4(m.diffuse, 0.0),
            specular: v4(m.specular, 0.0),
            emission: v4(m.emission, 0.0),
            exponents: [m.shininess, m.halfway_exponent, 0.0, 0.0],
        }
    }
}

impl GpuFrame {
    /// Per-frame values of `scene` seen through `view`, with `light_count` lights.
    #[must_use]
    pub fn new(scene: &Scene, clip_from_world: Mat4, light_count: usize) -> Self {
        let perspective = scene.camera.projection == crate::scene::Projection::Perspective;
        let forward = (scene.camera.target - scene.camera.eye).normalize_or_zero();
        let viewer = match scene.viewer {
            ViewerMode::Local => scene.camera.eye,
            ViewerMode::Infinite => scene.camera.eye - scene.camera.target,
        };
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            viewer: v4(viewer, 0.0),
            global_ambient: v4(scene.lit_global_ambient(), 0.0),
            flags: GpuFlags::new(scene, light_count),
            eye: v4(scene.camera.eye, if perspective { 1.0 } else { 0.0 }),
            forward: v4(forward, 0.0),
            display: [scene.exposure, 0.0, 0.0, 0.0],
            viewport: [0.0; 4],
        }
    }

    /// The frame for `view`.
    #[must_use]
    pub fn for_view(scene: &Scene, view: &View, light_count: usize) -> Self {
        Self {
            viewport: [view.width as f32, view.height as f32, 0.0, 0.0],
            ..Self::new(scene, view.clip_from_world, light_count)
        }
    }
}

impl GpuFlags {
    /// The switches of `scene`'s lighting, with `light_count` lights.
    #[must_use]
    pub fn new(scene: &Scene, light_count: usize) -> Self {
        Self {
            model: u32::from(scene.model == Model::Blinn),
            convention: u32::from(scene.convention == Convention::OpenGl),
            light_count: light_count as u32,
            viewer: u32::from(scene.viewer == ViewerMode::Local),
        }
    }
}

impl GpuObject {
    /// Object `index`'s transform, `material` (resolved by the scene), the eye of `view` in its
    /// space and its join triangles' `join_shift`, as the shader reads them.
    #[must_use]
    pub fn new(
        (index, object): (usize, &ObjectSpec),
        material: Material,
        view: &crate::render::View,
        join_shift: f32,
    ) -> Self {
        let transform = object.transform();
        let object_from_world = transform.world_from_object().inverse();
        Self {
            world_from_object: transform.world_from_object().to_cols_array_2d(),
            normal_matrix: Mat4::from_mat3(object.normal_matrix()).to_cols_array_2d(),
            object_from_world: object_from_world.to_cols_array_2d(),
            object_from_clip: (object_from_world * view.world_from_clip).to_cols_array_2d(),
            eye: view.eye_in(object_from_world).to_array(),
            join_shift: [join_shift, 0.0, 0.0, 0.0],
            material: GpuMaterial::new(&material),
            key: [index as u32 + 1, 0, 0, 0],
        }
    }
}
