//! Ground truth: what an exact renderer would show, per pixel.
//!
//! Spheres: the CPU ray-cast with exact normals. Teapots: the Bezier patches themselves, by
//! ray/patch intersection: a fine tessellation gives each pixel every patch under it (all
//! layers, not only the nearest) with a starting (u, v), Newton's method solves
//! p(u, v) = o + t d on each, and the nearest hit is shaded with the exact normal from the
//! partials, so the patches decide which part is in front where the spout and handle meet
//! the body, not the tessellation. Where no Newton solve converges (grazing silhouette pixels)
//! the tessellated value stays; those pixels are silhouettes and are reported apart.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use crate::geometry::{
    BicubicPatch, TEAPOT_OUTWARD, TEAPOT_PATCH_COUNT, patch_point, ray_patch, teapot, teapot_patches,
};
use crate::render::cpu::{FrameBuffer, SphereMode, for_each_fragment, render};
use crate::render::{View, to_rgba8};
use crate::scene::{Scene, Shape, Tessellation};
use crate::shading::shade;

/// Level of the tessellation that seeds the patch intersection.
const SEED_LEVEL: u32 = 32;

/// A ray's hit on one patch: distance along the ray, the patch and its (u, v).
#[derive(Clone, Copy)]
struct Hit {
    t: f32,
    patch: usize,
    uv: Vec2,
}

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
        let mut candidates = Vec::new();
        for_each_fragment(
            &view,
            &object_mesh.transformed(&transform),
            &object_mesh.surface,
            |i, _, seed| {
                if frame.objects[i] == index as u32 {
                    candidates.push((i, seed));
                }
            },
        );
        let hits: Vec<(usize, Hit)> = candidates
            .par_iter()
            .filter_map(|&(i, seed)| {
                let (x, y) = ((i as u32 % width) as f32 + 0.5, (i as u32 / width) as f32 + 0.5);
                let (origin, direction) = view.ray(x, y);
                let o = object_from_world.transform_point3(origin);
                let d = object_from_world.transform_vector3(direction);
                let patch = (seed.z.round() as usize).min(TEAPOT_PATCH_COUNT - 1);
                let (uv, t) = intersect_patch(&patches[patch], o, d, Vec2::new(seed.x, seed.y))?;
                Some((i, Hit { t, patch, uv }))
            })
            .collect();
        let mut nearest: Vec<Option<Hit>> = vec![None; frame.pixels.len()];
        for (i, hit) in hits {
            if nearest[i].is_none_or(|best| hit.t < best.t) {
                nearest[i] = Some(hit);
            }
        }
        for (i, hit) in nearest.into_iter().enumerate() {
            let Some(hit) = hit else {
                continue;
            };
            let point = patch_point(&patches[hit.patch], hit.uv, TEAPOT_OUTWARD);
            let position = world_from_object.transform_point3(point.position);
            let clip = view.clip(position);
            let color = scene.displayed(shade(&lighting, &material, position, normal_matrix * point.normal));
            frame.pixels[i] = to_rgba8(color);
            frame.depth[i] = clip.z / clip.w;
        }
    }
    frame
}

/// Newton's method on p(u, v) = o + t d from `start` (t starting at the seed's projection on
/// the ray), 12 steps; the (u, v) and t (along o + t d) of the hit if it converges to 1e-5
/// inside the patch.
fn intersect_patch(patch: &BicubicPatch, o: Vec3, d: Vec3, start: Vec2) -> Option<(Vec2, f32)> {
    let t0 = (patch.evaluate(start.x, start.y).p - o).dot(d) / d.length_squared();
    let near = o + t0 * d;
    ray_patch(patch, near, d, start, 12, 0.0)
        .filter(|last| last.residual(near, d) < 1e-5)
        .map(|last| (last.uv, t0 + last.t))
}
