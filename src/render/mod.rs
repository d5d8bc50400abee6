//! Renderers and what they share: the view, the level of detail, and the meshes to draw.
//!
//! Data flows one way: a [`Scene`] gives a [`View`] and one [`DrawObject`] per object (world mesh
//! + material); a renderer turns those into pixels. Renderers never change the scene.

pub mod cpu;
mod cull;
pub mod gpu;
mod lod;
mod pick;
mod quantize;
mod timing;
mod view;

pub use cull::{in_view, object_in_view};
pub use lod::{
    MAX_FRAME_TRIANGLES, auto_bands, check_frame_budget, teapot_level_sag, teapot_newton_steps, tessellation_level,
    triangle_estimate,
};
pub use pick::pick;
pub use quantize::to_rgba8;
pub use timing::Timing;
pub use view::View;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use crate::geometry::{
    Mesh, NormalMethod, TEAPOT_OUTWARD, body_point_in_front, cap_sees_sphere, exact_patch_point, join_indices,
    patch_point, plane, silhouette_cap, silhouette_cap_point, sphere, sphere_fragment_point, teapot, teapot_outline,
    teapot_patches,
};
use crate::scene::{Scene, Shape};
use crate::shading::Material;

/// The object's mesh in its own space at `level`: the sphere's silhouette cap where `cap` (the
/// object has a [`silhouette_cap_eye`]; its vertices are then placed for the eye by
/// [`place_cap`] or the vertex shader), the teapot's outline mesh where it is shaded on its
/// exact surface ([`outline_only`]), else the uniform grid of [`vertex_mesh`].
#[must_use]
pub fn object_mesh(scene: &Scene, index: usize, level: u32, cap: bool) -> Mesh {
    let object = &scene.objects[index];
    if cap {
        return silhouette_cap(level);
    }
    if outline_only(scene, index) {
        return teapot_outline(level);
    }
    vertex_mesh(object.shape, object.normals, level)
}

/// The eye in object `index`'s own space (w = 1 a point, w = 0 the direction toward a viewer
/// at infinity) where the object is a sphere shaded per fragment on its exact surface and the
/// eye is outside it: its triangles then carry only the outline and the depth, so it is drawn
/// on the part the eye sees, a [`silhouette_cap`] whose rim is the outline.
#[must_use]
pub fn silhouette_cap_eye(scene: &Scene, index: usize, view: &View) -> Option<Vec4> {
    if scene.objects[index].shape != Shape::Sphere {
        return None;
    }
    let eye = view.eye_in(ExactSurface::of(scene, index, view)?.object_from_world);
    cap_sees_sphere(eye).then_some(eye)
}

/// The cap's vertices moved to where `eye` sees them ([`silhouette_cap_point`]), with the
/// sphere's normal n = p.
#[must_use]
pub fn place_cap(mut cap: Mesh, eye: Vec4) -> Mesh {
    for (p, n) in cap.positions.iter_mut().zip(&mut cap.normals) {
        *p = silhouette_cap_point(*p, eye);
        *n = *p;
    }
    cap
}

/// Whether object `index`'s triangles carry only its outline and depth: a teapot shaded per
/// fragment on its exact surface, drawn on [`teapot_outline`] (each patch direction cut only as
/// finely as its own curvature asks), which has about 60 % of the uniform grid's triangles.
#[must_use]
pub fn outline_only(scene: &Scene, index: usize) -> bool {
    scene.objects[index].shape == Shape::Teapot && exact_normals(scene, index)
}

/// Whether object `index` is shaded per fragment on its exact surface ([`ExactSurface`]).
fn exact_normals(scene: &Scene, index: usize) -> bool {
    scene.objects[index].normals == NormalMethod::Exact && scene.shading.per_fragment()
}

/// A shape's mesh at `level` with the vertex normals of method `normals` (exact means the
/// gradient or the partials at the vertices): what per-vertex shading draws.
#[must_use]
pub fn vertex_mesh(shape: Shape, normals: NormalMethod, level: u32) -> Mesh {
    match shape {
        Shape::Sphere => sphere(level, normals),
        Shape::Teapot => teapot(level).with_normals(normals),
        Shape::Plane => plane(level),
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
    /// The indices of the triangles that test the body in front ([`join_indices`]), drawn with
    /// their vertices at [`DrawObject::join_positions`]; empty for other objects.
    pub join: std::ops::Range<usize>,
    /// World-space positions of the mesh's vertices moved toward the eye ([`join_moved`]), for
    /// the triangles in [`DrawObject::join`]; empty where there are none.
    pub join_positions: Vec<Vec3>,
}

/// How far (in the teapot's own units) the vertices of its join triangles move toward the eye
/// along their view rays: twice the chord sag at `level`, so that a join fragment wins a
/// near-tie with the body's chords, which lie up to that sag inside the body, and the body
/// test ([`body_point_in_front`]) decides where the body is truly in front.
#[must_use]
pub fn join_shift(level: u32) -> f32 {
    2.0 * teapot_level_sag(level)
}

/// The clip position `clip` with the depth of `nearer`, the clip position of the same vertex
/// moved toward the eye ([`join_moved`]): x, y and w stay, so coverage is the unmoved
/// triangle's (no crack against its neighbours), and only the depth comes nearer. As `vs_join`
/// in `shaders/mesh.wgsl`.
#[must_use]
pub fn join_depth(clip: Vec4, nearer: Vec4) -> Vec4 {
    Vec4::new(clip.x, clip.y, nearer.z / nearer.w * clip.w, clip.w)
}

/// The object-space point `p` moved `shift` toward `eye` (the eye in the object's space: w = 1
/// a point, w = 0 the direction toward a viewer at infinity) along its view ray: where it
/// lands on screen stays, only its depth comes nearer. As `join_moved` in `shaders/mesh.wgsl`.
#[must_use]
pub fn join_moved(p: Vec3, eye: Vec4, shift: f32) -> Vec3 {
    let toward_eye = if eye.w == 1.0 {
        eye.truncate() - p
    } else {
        eye.truncate()
    };
    p + shift * crate::math::safe_normalize(toward_eye).unwrap_or(Vec3::ZERO)
}

/// The triangles the CPU renderer draws for `scene` in `view` (the objects in view at their
/// levels, degenerate ones dropped): what `bench` and `chart` report for it.
#[must_use]
pub fn drawn_triangles(scene: &Scene, view: &View) -> usize {
    draw_objects(scene, view).iter().map(|o| o.mesh.triangle_count()).sum()
}

/// Every object of the scene that can show in `view`, as a world-space mesh at its level.
#[must_use]
pub fn draw_objects(scene: &Scene, view: &View) -> Vec<DrawObject> {
    (0..scene.objects.len())
        .filter(|&index| object_in_view(scene, index, view))
        .map(|index| {
            let level = tessellation_level(scene, index, view);
            let object = &scene.objects[index];
            let eye = silhouette_cap_eye(scene, index, view);
            let mesh = object_mesh(scene, index, level, eye.is_some());
            let mesh = match eye {
                Some(eye) => place_cap(mesh, eye),
                None => mesh,
            };
            let world_from_object = object.transform().world_from_object();
            let join = if outline_only(scene, index) {
                join_indices(&mesh)
            } else {
                0..0
            };
            let join_positions = if join.is_empty() {
                Vec::new()
            } else {
                let eye = view.eye_in(world_from_object.inverse());
                let shift = join_shift(level);
                let moved = |&p: &Vec3| world_from_object.transform_point3(join_moved(p, eye, shift));
                mesh.positions.iter().map(moved).collect()
            };
            DrawObject {
                index,
                mesh: mesh.transformed_by(world_from_object, object.normal_matrix()),
                material: scene.material(index),
                join,
                join_positions,
            }
        })
        .collect()
}

/// What an object with `normals = "exact"` needs to shade the surface itself: its shape and
/// the matrices between its space and the world.
#[derive(Clone, Copy, Debug)]
pub struct ExactSurface {
    shape: Shape,
    world_from_object: Mat4,
    object_from_world: Mat4,
    normal_matrix: Mat3,
    /// The teapot's Newton steps per fragment ([`teapot_newton_steps`]; 0 for other shapes).
    newton_steps: u32,
}

impl ExactSurface {
    /// The exact surface of object `index` seen in `view`, or `None` unless it is shaded per
    /// fragment with exact normals (a plane's is its mesh: the chord point and the
    /// cross-product normal).
    #[must_use]
    pub fn of(scene: &Scene, index: usize, view: &View) -> Option<Self> {
        let object = &scene.objects[index];
        exact_normals(scene, index).then(|| {
            let world_from_object = object.transform().world_from_object();
            Self {
                shape: object.shape,
                world_from_object,
                object_from_world: world_from_object.inverse(),
                normal_matrix: object.normal_matrix(),
                // Only the teapot's solve has steps; the sphere's level is not worked out for it.
                newton_steps: if object.shape == Shape::Teapot {
                    teapot_newton_steps(tessellation_level(scene, index, view))
                } else {
                    0
                },
            }
        })
    }

    /// The world point and normal to shade where the view ray through the mesh point `chord`
    /// (world space) meets the surface: the sphere by ray/sphere, the teapot's patch refined
    /// from the interpolated (u, v, patch) `surface`, or where that solve fails the chord point
    /// with the patch normal at the interpolated (u, v) (so no renderer needs the interpolated
    /// normal: the GPU's deferred teapot does not keep it); `None` where the fragment is
    /// hidden, a point of a join triangle (`on_join`: in [`DrawObject::join`], the only ones
    /// the GPU tests) with the body in front of it. See [`sphere_fragment_point`],
    /// [`exact_patch_point`] and [`body_point_in_front`].
    #[must_use]
    pub fn point(&self, view: &View, chord: Vec3, surface: Vec3, on_join: bool) -> Option<(Vec3, Vec3)> {
        let o = self.object_from_world.transform_point3(chord);
        let d = self.object_from_world.transform_vector3(view.ray_direction(chord));
        let point = match self.shape {
            Shape::Sphere => sphere_fragment_point(o, d),
            Shape::Teapot => {
                let patches = teapot_patches();
                let index = (surface.z.round().max(0.0) as usize).min(patches.len() - 1);
                let seed = Vec2::new(surface.x, surface.y);
                match exact_patch_point(&patches[index], o, d, seed, TEAPOT_OUTWARD, self.newton_steps) {
                    Some(point) if on_join && body_point_in_front(point.position, d).is_some() => return None,
                    Some(point) => point,
                    None => {
                        let at_seed = patch_point(&patches[index], seed.clamp(Vec2::ZERO, Vec2::ONE), TEAPOT_OUTWARD);
                        return Some((chord, self.normal_matrix * at_seed.normal));
                    }
                }
            }
            Shape::Plane => crate::geometry::SurfacePoint {
                position: o,
                normal: crate::geometry::plane_normal(),
            },
        };
        Some((
            self.world_from_object.transform_point3(point.position),
            self.normal_matrix * point.normal,
        ))
    }
}
