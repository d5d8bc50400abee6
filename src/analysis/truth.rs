//! Ground truth: what an exact renderer would show, per pixel.
//!
//! Spheres: the CPU ray-cast with exact normals. Teapots: the Bezier patches themselves, by
//! ray/patch intersection: a fine tessellation gives each pixel its patch and a starting (u, v),
//! then Newton's method solves p(u, v) = o + t d on that patch, and the pixel is shaded with the
//! exact normal from the partials. Where Newton does not converge (grazing silhouette pixels)
//! the tessellated value stays; those pixels are silhouettes and are reported apart.

use glam::{Vec2, Vec3};

use crate::geometry::{TEAPOT_OUTWARD, TEAPOT_PATCH_COUNT, patch_point, ray_patch, teapot, teapot_patches};
use crate::render::cpu::{FrameBuffer, SphereMode, rasterize_attribute, render};
use crate::render::{View, to_rgba8};
use crate::scene::{Scene, Shape, Tessellation};
use crate::shading::shade;

/// Level of the tessellation that seeds the patch intersection.
const SEED_LEVEL: u32 = 32;

/// The ground-truth frame of `scene` at `width` × `height`.
#[must_use]
pub fn ground_truth(scene: &Scene, width: u32, height: u32) -> FrameBuffer {
    let mut seeded = scene.clone();
    for object in &mut seeded.objects {
        if object.shape == Shape::Teapot {
            object.tessellation = Tessellation::Level(i64::from(SEED_LEVEL));
        }
    }
    let mut frame = render(&seeded, width, height, SphereMode::Exact);
    let view = View::new(scene, width, height);
    let lights = scene.lights();
    let lighting = scene.lighting(&lights);
    let patches = teapot_patches();
    let object_mesh = teapot(SEED_LEVEL);
    for (index, object) in scene.objects.iter().enumerate() {
        if object.shape != Shape::Teapot {
            continue;
        }
        let transform = object.transform();
        let world_from_object = transform.world_from_object();
        let object_from_world = world_from_object.inverse();
        let normal_matrix = transform.normal_matrix();
        let material = scene.material(index);
        let seeds = rasterize_attribute(&view, &object_mesh.transformed(&transform), &object_mesh.surface);
        for y in 0..height {
            for x in 0..width {
                let i = (y * width + x) as usize;
                let (Some(seed), true) = (seeds[i], frame.objects[i] == index as u32) else {
                    continue;
                };
                let patch = (seed.z.round() as usize).min(TEAPOT_PATCH_COUNT - 1);
                let (origin, direction) = view.ray(x as f32 + 0.5, y as f32 + 0.5);
                let o = object_from_world.transform_point3(origin);
                let d = object_from_world.transform_vector3(direction);
                let Some(hit) = intersect_patch(&patches[patch], o, d, Vec2::new(seed.x, seed.y)) else {
                    continue;
                };
                let point = patch_point(&patches[patch], hit, TEAPOT_OUTWARD);
                let position = world_from_object.transform_point3(point.position);
                let color = scene.displayed(shade(&lighting, &material, position, normal_matrix * point.normal));
                frame.pixels[i] = to_rgba8(color);
            }
        }
    }
    frame
}

/// Newton's method on p(u, v) = o + t d from `start` (t starting at the seed's projection on
/// the ray), 12 steps; the (u, v) of the hit if it converges to 1e-5 inside the patch.
fn intersect_patch(patch: &crate::geometry::BicubicPatch, o: Vec3, d: Vec3, start: Vec2) -> Option<Vec2> {
    let t = (patch.evaluate(start.x, start.y).p - o).dot(d) / d.length_squared();
    let o = o + t * d;
    ray_patch(patch, o, d, start, 12)
        .filter(|&(uv, t)| (patch.evaluate(uv.x, uv.y).p - (o + t * d)).length() < 1e-5)
        .map(|(uv, _)| uv)
}
