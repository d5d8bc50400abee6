//! Picking: the surface point under a pixel, as the renderers shade it.

use glam::Vec3;

use super::{ExactSurface, View, draw_objects};
use crate::geometry::ray_triangle;
use crate::scene::Scene;

/// A triangle the pick ray meets: what a fragment there would interpolate.
struct Hit {
    distance: f32,
    object: usize,
    chord: Vec3,
    normal: Vec3,
    /// (u, v, patch) on the teapot.
    surface: Vec3,
    /// One of the object's join triangles ([`super::DrawObject::join`]).
    on_join: bool,
}

/// The nearest surface under pixel (x, y) of `view`, as the renderers draw it (back faces culled
/// where they cull them): the object index, and the world point and normal per-fragment shading uses there (the meshes at their current level; for
/// `normals = "exact"` the point on the surface itself, as the renderers find it).
#[must_use]
pub fn pick(scene: &Scene, view: &View, x: f32, y: f32) -> Option<(usize, Vec3, Vec3)> {
    let (origin, direction) = view.ray(x, y);
    let mut hits: Vec<Hit> = Vec::new();
    for object in draw_objects(scene, view) {
        let mesh = &object.mesh;
        let front_faces_only = scene.objects[object.index].shape.front_faces_only();
        for (k, t) in mesh.indices.chunks_exact(3).enumerate() {
            let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
            // Join triangles are drawn with the depth of their vertices moved toward the eye
            // (DrawObject::join): the moved triangle has the same footprint, and its distance.
            let on_join = object.join.contains(&(3 * k));
            let positions = if on_join {
                &object.join_positions
            } else {
                &mesh.positions
            };
            let corners = [positions[a], positions[b], positions[c]];
            let faces_away = (corners[1] - corners[0]).cross(corners[2] - corners[0]).dot(direction) > 0.0;
            if front_faces_only && faces_away {
                continue;
            }
            let Some((distance, u, v)) = ray_triangle(origin, direction, corners) else {
                continue;
            };
            let weights = [1.0 - u - v, u, v];
            let blend = |values: &[Vec3]| {
                [a, b, c]
                    .iter()
                    .zip(weights)
                    .map(|(&i, w)| w * values.get(i).copied().unwrap_or(Vec3::ZERO))
                    .sum::<Vec3>()
            };
            hits.push(Hit {
                distance,
                object: object.index,
                chord: origin + distance * direction,
                normal: blend(&mesh.normals),
                surface: blend(&mesh.surface),
                on_join,
            });
        }
    }
    // Nearest first; a fragment the renderers discard (the handle or the spout behind the
    // body, `ExactSurface::point`) gives way to the next hit, as it does on screen.
    hits.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    hits.into_iter().find_map(|hit| {
        let (position, normal) = match ExactSurface::of(scene, hit.object, view) {
            Some(exact) => exact.point(view, hit.chord, hit.surface, hit.on_join)?,
            None => (hit.chord, hit.normal),
        };
        Some((hit.object, position, normal))
    })
}
