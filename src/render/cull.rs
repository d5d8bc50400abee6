//! Culling: whether an object can show in a view at all.

use glam::{Vec3, Vec4};

use super::View;
use crate::scene::{Scene, Shape};

/// Radius of the sphere around an object's unit-sized shape ([−1, 1]³ for the teapot).
pub(super) fn shape_radius(shape: Shape) -> f32 {
    match shape {
        Shape::Sphere => 1.0,
        Shape::Teapot => 3f32.sqrt(),
        Shape::Plane => 2f32.sqrt(),
    }
}

/// The eight corners of the box from `lo` to `hi`.
#[must_use]
pub fn box_corners(lo: Vec3, hi: Vec3) -> [Vec3; 8] {
    std::array::from_fn(|k| Vec3::select(glam::BVec3::new(k & 1 == 0, k & 2 == 0, k & 4 == 0), lo, hi))
}

/// Whether a sphere of `radius` around `centre` can show in the view (a conservative test
/// against the clip-space frustum of its bounding box corners).
#[must_use]
pub fn in_view(view: &View, centre: Vec3, radius: f32) -> bool {
    let clips: [Vec4; 8] =
        box_corners(centre - Vec3::splat(radius), centre + Vec3::splat(radius)).map(|c| view.clip(c));
    let outside = |test: fn(&Vec4) -> bool| clips.iter().all(test);
    !(outside(|c| c.x > c.w)
        || outside(|c| c.x < -c.w)
        || outside(|c| c.y > c.w)
        || outside(|c| c.y < -c.w)
        || outside(|c| c.z < 0.0)
        || outside(|c| c.z > c.w))
}

/// Whether object `index` of `scene` can show in `view`.
#[must_use]
pub fn object_in_view(scene: &Scene, index: usize, view: &View) -> bool {
    let object = &scene.objects[index];
    in_view(
        view,
        object.translate,
        shape_radius(object.shape) * object.transform().max_scale(),
    )
}
