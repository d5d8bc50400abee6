//! Renderers and what they share: the view, the level of detail, and the meshes to draw.
//!
//! Data flows one way: a [`Scene`] gives a [`View`] and one [`DrawObject`] per object (world mesh
//! + material); a renderer turns those into pixels. Renderers never change the scene.

pub mod cpu;
pub mod gpu;

use glam::{Mat4, Vec3, Vec4};

use crate::geometry::{Mesh, sphere, teapot};
use crate::scene::{MAX_TESSELLATION, MIN_TESSELLATION, Projection, Scene, Shape, Tessellation};
use crate::shading::Material;

/// Radius of the sphere around an object's unit-sized shape ([−1, 1]³ for the teapot).
fn shape_radius(shape: Shape) -> f32 {
    match shape {
        Shape::Sphere => 1.0,
        Shape::Teapot => 3f32.sqrt(),
    }
}

/// The camera for one image: matrices, and the numbers the level of detail needs.
#[derive(Clone, Copy, Debug)]
pub struct View {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Eye position.
    pub eye: Vec3,
    /// Unit view direction.
    pub forward: Vec3,
    /// clip_from_world = projection · view (wgpu depth range [0, 1]).
    pub clip_from_world: Mat4,
    /// Its inverse.
    pub world_from_clip: Mat4,
    /// Orthographic or perspective.
    pub projection: Projection,
    /// Pixels per world unit at depth 1 (perspective) or at any depth (orthographic).
    pub pixels_per_unit: f32,
}

impl View {
    /// The view of `scene` at `width` × `height`, near and far planes fitted around its objects.
    #[must_use]
    pub fn new(scene: &Scene, width: u32, height: u32) -> View {
        let camera = &scene.camera;
        let forward = (camera.target - camera.eye).normalize();
        let (mut near, mut far) = (f32::INFINITY, 0.0f32);
        for object in &scene.objects {
            let radius = shape_radius(object.shape) * object.transform().max_scale();
            let depth = (object.translate - camera.eye).dot(forward);
            near = near.min(depth - radius);
            far = far.max(depth + radius);
        }
        if far <= 0.0 {
            (near, far) = (0.1, 100.0);
        }
        far *= 1.01;
        let aspect = width as f32 / height.max(1) as f32;
        let view_from_world = Mat4::look_at_rh(camera.eye, camera.target, camera.up);
        let (clip_from_view, pixels_per_unit) = match camera.projection {
            Projection::Perspective => {
                let near = near.max(far * 1e-4) * 0.99;
                let fov = camera.fov_y_deg.to_radians();
                (
                    Mat4::perspective_rh(fov, aspect, near, far),
                    0.5 * height as f32 / (0.5 * fov).tan(),
                )
            }
            Projection::Orthographic => {
                let (half_h, half_w) = (0.5 * camera.ortho_height, 0.5 * camera.ortho_height * aspect);
                let near = near - 0.01 * (far - near).abs() - 1e-3;
                (
                    Mat4::orthographic_rh(-half_w, half_w, -half_h, half_h, near, far),
                    height as f32 / camera.ortho_height,
                )
            }
        };
        let clip_from_world = clip_from_view * view_from_world;
        View {
            width,
            height,
            eye: camera.eye,
            forward,
            clip_from_world,
            world_from_clip: clip_from_world.inverse(),
            projection: camera.projection,
            pixels_per_unit,
        }
    }

    /// The ray through the point (x, y) in pixels (row 0 at the top): origin on the near plane, direction.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let ndc_x = 2.0 * x / self.width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * y / self.height as f32;
        let near = self.world_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = self.world_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize())
    }

    /// The clip-space position of a world point.
    #[must_use]
    pub fn clip(&self, p: Vec3) -> Vec4 {
        self.clip_from_world * p.extend(1.0)
    }

    /// Radius in pixels of a sphere of `radius` around `centre`.
    #[must_use]
    pub fn projected_radius(&self, centre: Vec3, radius: f32) -> f32 {
        match self.projection {
            Projection::Orthographic => radius * self.pixels_per_unit,
            Projection::Perspective => {
                let depth = (centre - self.eye).dot(self.forward).max(radius).max(1e-3);
                radius * self.pixels_per_unit / depth
            }
        }
    }
}

/// The tessellation level for an object: its fixed level, or for `"auto"` the coarsest whose
/// chords stay within half a pixel of the true surface on screen.
///
/// A sphere of r pixels cut into arcs of angle θ deviates by r(1 − cos(θ/2)) at the chord
/// middle; requiring ≤ 0.5 px gives θ = 2 acos(1 − 0.5/r) and `bands` = ⌈π/θ⌉. A teapot patch
/// spans about a quarter turn of the body, so its level is half the sphere's bands.
#[must_use]
pub fn tessellation_level(scene: &Scene, index: usize, view: &View) -> u32 {
    let object = &scene.objects[index];
    let level = match object.tessellation {
        Tessellation::Level(level) => level,
        Tessellation::Auto => {
            let radius = shape_radius(object.shape) * object.transform().max_scale();
            let pixels = view.projected_radius(object.translate, radius).max(1.0);
            let theta = 2.0 * (1.0 - 0.5 / pixels).max(-1.0).acos();
            let bands = (std::f32::consts::PI / theta).ceil() as i64;
            match object.shape {
                Shape::Sphere => bands.max(8),
                Shape::Teapot => (bands / 2).max(4),
            }
        }
    };
    level.clamp(MIN_TESSELLATION, MAX_TESSELLATION) as u32
}

/// The object's mesh in its own space at `level`.
#[must_use]
pub fn object_mesh(scene: &Scene, index: usize, level: u32) -> Mesh {
    let object = &scene.objects[index];
    match object.shape {
        Shape::Sphere => sphere(level, object.normals),
        Shape::Teapot => teapot(level),
    }
}

/// One object ready to draw: its world-space mesh and its material.
#[derive(Clone, Debug)]
pub struct DrawObject {
    /// Index in the scene's objects.
    pub index: usize,
    /// World-space mesh.
    pub mesh: Mesh,
    /// Resolved material.
    pub material: Material,
}

/// Every object of the scene as a world-space mesh at its level for `view`.
#[must_use]
pub fn draw_objects(scene: &Scene, view: &View) -> Vec<DrawObject> {
    (0..scene.objects.len())
        .map(|index| {
            let level = tessellation_level(scene, index, view);
            let object = &scene.objects[index];
            DrawObject {
                index,
                mesh: object_mesh(scene, index, level).transformed(&object.transform()),
                material: object.material(),
            }
        })
        .collect()
}

/// Converts a colour in [0, 1] to 8 bits, rounding to nearest (no gamma curve).
#[must_use]
pub fn to_rgba8(color: Vec3) -> [u8; 4] {
    let c = crate::shading::clamp_color(color) * 255.0;
    [c.x.round() as u8, c.y.round() as u8, c.z.round() as u8, 255]
}
