//! Renderers and what they share: the view, the level of detail, and the meshes to draw.
//!
//! Data flows one way: a [`Scene`] gives a [`View`] and one [`DrawObject`] per object (world mesh
//! + material); a renderer turns those into pixels. Renderers never change the scene.

pub mod cpu;
pub mod gpu;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use crate::geometry::{
    Mesh, NormalMethod, TEAPOT_OUTWARD, exact_patch_point, plane, ray_triangle, sphere, sphere_fragment_point, teapot,
    teapot_chord_sag, teapot_patches,
};
use crate::scene::{MAX_TESSELLATION, MIN_TESSELLATION, Projection, Scene, Shape, Tessellation};
use crate::shading::Material;

/// Radius of the sphere around an object's unit-sized shape ([−1, 1]³ for the teapot).
fn shape_radius(shape: Shape) -> f32 {
    match shape {
        Shape::Sphere => 1.0,
        Shape::Teapot => 3f32.sqrt(),
        Shape::Plane => 2f32.sqrt(),
    }
}

/// Radius of curvature that sets the tessellation: the sphere's radius; for the teapot's
/// shading rules, its body (half its depth, 0.61 in the fitted units), whose patches each turn
/// a quarter circle (its outline follows the measured chord sag instead); for the plane, its
/// half-width (it has no curvature: only Gouraud's highlight asks it for cells).
fn curvature_radius(shape: Shape) -> f32 {
    match shape {
        Shape::Sphere | Shape::Plane => 1.0,
        Shape::Teapot => 0.61,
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

    /// The direction of the view ray through the world point `p`: from the eye (perspective)
    /// or along the view (orthographic).
    #[must_use]
    pub fn ray_direction(&self, p: Vec3) -> Vec3 {
        match self.projection {
            Projection::Perspective => p - self.eye,
            Projection::Orthographic => self.forward,
        }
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

/// The tessellation level for an object: its fixed level, or for `"auto"` the coarsest that
/// models no more than the picture needs. Counted in sphere bands (π/bands radians of normal
/// per quad). A teapot body patch turns a quarter circle, so for geometry its level is half
/// the bands; the rim's lip turns a half circle within one patch, so for shading the level is
/// the full bands (measured on `scenes/teapot.toml`: RMS 1.3 steps at half, 0.4 at full).
///
/// - Geometry: an arc of radius r pixels cut into chords of angle Δ deviates by
///   r(1 − cos(Δ/2)); requiring ≤ 0.5 px gives Δ_geo = 2 acos(1 − 0.5/r), with r the sphere's
///   radius on screen. For the teapot the chord sag is measured on the mesh itself (the largest
///   over all triangles, at level 8, falling as 1/level²): see [`teapot_outline_level`].
/// - Shading, measured as the RMS error over the object's pixels (what `chart` reports), kept
///   at 0.7 of an 8-bit step. With the lobe S(φ) = cos^e φ ≈ exp(−eφ²/2) of exponent e (α for
///   Phong, β for Blinn), strength k = max k_s I_s, and m = 2 for Phong (v·r turns twice as fast
///   as n) or 1 for Blinn:
///   - per vertex (Gouraud), linear interpolation of S across mΔ errs by k e (mΔ)²/8, so
///     Δ_vertex = √(C_V/(k e))/m (the highlight must span several triangles);
///   - per fragment, the interpolated normal errs by about Δ²/8, and the lobe's slope is at
///     most 0.61√e (the diffuse cosine's 1), so Δ_fragment = √(C_F/(k m √e + k_d I_d));
///   - face normals err to first order, Δ_face = C_FACE/(k m √e + k_d I_d);
///   - the shapes are the error formulas; the constants are fitted on `scenes/sphere.toml`
///     (α = 32, 480x360), where RMS = 0.93 at 64 bands per vertex and 0.82 at 16 per fragment.
/// - No finer than edges of 2 pixels (π r / 2 bands): beyond that the pixels sample the
///   shading themselves, so the shading bound gives way to the pixel grid.
/// - Exact normals per fragment (`normals = "exact"`) shade the surface itself, so only the
///   geometric rule applies: the triangles carry the outline and the depth, not the shading.
///
/// sphere bands = max(⌈π/Δ_geo⌉, min(⌈π/Δ_shading⌉, ⌈π r/2⌉)); teapot level = max(outline
/// level, min(⌈π/Δ_shading⌉, ⌈π r/2⌉)) with r the body's radius (0.61 units) on screen; at
/// least 8 (4 for the teapot's outline), at most the largest level.
#[must_use]
pub fn tessellation_level(scene: &Scene, index: usize, view: &View) -> u32 {
    let object = &scene.objects[index];
    let level = match object.tessellation {
        Tessellation::Level(level) => level,
        Tessellation::Auto => {
            let radius = curvature_radius(object.shape) * object.transform().max_scale();
            let pixels = view.projected_radius(object.translate, radius).max(1.0);
            let faceted = object.shape == Shape::Sphere && object.normals == crate::geometry::NormalMethod::Face;
            let (geometric, mut shading) = auto_bands(scene, &scene.material(index), faceted, pixels);
            if object.normals == NormalMethod::Exact && scene.shading.per_fragment() {
                shading = 0;
            }
            match object.shape {
                Shape::Sphere => geometric.max(shading),
                Shape::Teapot => {
                    let pixels_per_unit = view.projected_radius(object.translate, object.transform().max_scale());
                    teapot_outline_level(pixels_per_unit).max(shading)
                }
                Shape::Plane if scene.shading.per_fragment() => 1,
                Shape::Plane => shading,
            }
        }
    };
    level.clamp(MIN_TESSELLATION, MAX_TESSELLATION) as u32
}

/// Level at which the teapot's chord sag was measured for [`teapot_outline_level`].
const SAG_REFERENCE_LEVEL: u32 = 8;

/// The coarsest teapot level whose largest chord sag stays within half a pixel at
/// `pixels_per_unit` (pixels per unit of the teapot's own space), from the sag measured once at
/// [`SAG_REFERENCE_LEVEL`] and its 1/level² fall. Measured on the mesh, it covers the handle's
/// and spout's tight bends, which a model of the body alone misses (that model asked for level 5
/// on the plate at 1280x720, and the handles showed their chords).
fn teapot_outline_level(pixels_per_unit: f32) -> i64 {
    static SAG: std::sync::OnceLock<f32> = std::sync::OnceLock::new();
    let sag = *SAG.get_or_init(|| teapot_chord_sag(SAG_REFERENCE_LEVEL));
    let level = SAG_REFERENCE_LEVEL as f32 * (sag * pixels_per_unit / 0.5).sqrt();
    (level.ceil() as i64).max(4)
}

/// Fitted constant of the per-vertex rule (RMS 0.7 step).
const C_VERTEX: f32 = 0.19;
/// Fitted constant of the per-fragment rule (RMS 0.7 step).
const C_FRAGMENT: f32 = 0.33;
/// Fitted constant of the face-normal rule (RMS 0.7 step).
const C_FACE: f32 = 0.02;

/// The sphere bands the `"auto"` rule asks for geometry and for shading (capped by the pixel
/// grid), for a curvature radius of `pixels` on screen.
#[must_use]
pub fn auto_bands(scene: &Scene, material: &Material, faceted: bool, pixels: f32) -> (i64, i64) {
    use std::f32::consts::PI;
    let geometric = PI / (2.0 * (1.0 - 0.5 / pixels).max(-1.0).acos());
    let strength = |k: Vec3, i: fn(&crate::scene::LightSpec) -> Vec3| {
        scene
            .lights
            .iter()
            .map(|l| (k * i(l)).max_element())
            .fold(0.0f32, f32::max)
    };
    let specular = strength(material.specular, |l| l.specular).max(1e-6);
    let diffuse = strength(material.diffuse, |l| l.diffuse);
    let (exponent, m) = match scene.model {
        crate::shading::Model::Phong => (material.shininess, 2.0),
        crate::shading::Model::Blinn => (material.halfway_exponent, 1.0),
    };
    let exponent = exponent.max(1.0);
    let step = if faceted {
        C_FACE / (specular * m * exponent.sqrt() + diffuse)
    } else if scene.shading == crate::scene::ShadingFrequency::Vertex {
        (C_VERTEX / (specular * exponent)).sqrt() / m
    } else {
        (C_FRAGMENT / (specular * m * exponent.sqrt() + diffuse)).sqrt()
    };
    let shading = (PI / step).min(PI * pixels / 2.0);
    ((geometric.ceil() as i64).max(8), shading.ceil() as i64)
}

/// Whether a sphere of `radius` around `centre` can show in the view (a conservative test
/// against the clip-space frustum of its bounding box corners).
#[must_use]
pub fn in_view(view: &View, centre: Vec3, radius: f32) -> bool {
    let clips: [Vec4; 8] = std::array::from_fn(|k| {
        let sign = Vec3::new(
            if k & 1 == 0 { -1.0 } else { 1.0 },
            if k & 2 == 0 { -1.0 } else { 1.0 },
            if k & 4 == 0 { -1.0 } else { 1.0 },
        );
        view.clip(centre + radius * sign)
    });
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

/// The object's mesh in its own space at `level` (see [`vertex_mesh`]).
#[must_use]
pub fn object_mesh(scene: &Scene, index: usize, level: u32) -> Mesh {
    let object = &scene.objects[index];
    vertex_mesh(object.shape, object.normals, level)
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

/// Most triangles one frame may draw (a teapot at level 128 has about a million; 64 of them
/// took 13 GB): a scene past it is refused with the numbers before anything is built.
pub const MAX_FRAME_TRIANGLES: usize = 8_000_000;

/// The triangles object `index` is drawn with at `level`, counted without building the mesh
/// (an upper bound: the teapot's collapsed edges drop a few).
#[must_use]
pub fn triangle_estimate(shape: Shape, level: u32) -> usize {
    let l = level.max(2) as usize;
    match shape {
        Shape::Sphere => 4 * l * l - 4 * l,
        Shape::Teapot => crate::geometry::TEAPOT_PATCH_COUNT * 2 * l * l,
        Shape::Plane => 2 * l * l,
    }
}

/// Whether `scene` at `width` × `height` fits one frame's budget: the triangles of the objects
/// in view at their levels within [`MAX_FRAME_TRIANGLES`]; the error gives the numbers.
pub fn check_frame_budget(scene: &Scene, width: u32, height: u32) -> Result<usize, String> {
    let view = View::new(scene, width, height);
    let total: usize = (0..scene.objects.len())
        .filter(|&i| object_in_view(scene, i, &view))
        .map(|i| triangle_estimate(scene.objects[i].shape, tessellation_level(scene, i, &view)))
        .sum();
    if total > MAX_FRAME_TRIANGLES {
        return Err(format!(
            "the scene asks for {total} triangles at {width}x{height}, over the budget of {MAX_FRAME_TRIANGLES} \
             a frame; lower the objects' tessellation levels or use \"auto\""
        ));
    }
    Ok(total)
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

/// Every object of the scene that can show in `view`, as a world-space mesh at its level.
#[must_use]
pub fn draw_objects(scene: &Scene, view: &View) -> Vec<DrawObject> {
    (0..scene.objects.len())
        .filter(|&index| object_in_view(scene, index, view))
        .map(|index| {
            let level = tessellation_level(scene, index, view);
            let object = &scene.objects[index];
            DrawObject {
                index,
                mesh: object_mesh(scene, index, level)
                    .transformed_by(object.transform().world_from_object(), object.normal_matrix()),
                material: scene.material(index),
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
}

impl ExactSurface {
    /// The exact surface of object `index`, or `None` unless it is shaded per fragment with
    /// exact normals (and for a plane, whose mesh is its surface).
    #[must_use]
    pub fn of(scene: &Scene, index: usize) -> Option<Self> {
        let object = &scene.objects[index];
        let curved = object.shape != Shape::Plane;
        (curved && object.normals == NormalMethod::Exact && scene.shading.per_fragment()).then(|| {
            let world_from_object = object.transform().world_from_object();
            Self {
                shape: object.shape,
                world_from_object,
                object_from_world: world_from_object.inverse(),
                normal_matrix: object.normal_matrix(),
            }
        })
    }

    /// The world point and normal to shade where the view ray through the mesh point `chord`
    /// (world space) meets the surface: the sphere by ray/sphere, the teapot's patch refined
    /// from the interpolated (u, v, patch) `surface`. See [`sphere_fragment_point`] and
    /// [`exact_patch_point`].
    #[must_use]
    pub fn point(&self, view: &View, chord: Vec3, surface: Vec3) -> (Vec3, Vec3) {
        let o = self.object_from_world.transform_point3(chord);
        let d = self.object_from_world.transform_vector3(view.ray_direction(chord));
        let point = match self.shape {
            Shape::Sphere => sphere_fragment_point(o, d),
            Shape::Teapot => {
                let patches = teapot_patches();
                let patch = &patches[(surface.z.round().max(0.0) as usize).min(patches.len() - 1)];
                exact_patch_point(patch, o, d, Vec2::new(surface.x, surface.y), TEAPOT_OUTWARD)
            }
            Shape::Plane => crate::geometry::SurfacePoint {
                position: o,
                normal: crate::geometry::plane_normal(),
            },
        };
        (
            self.world_from_object.transform_point3(point.position),
            self.normal_matrix * point.normal,
        )
    }
}

/// Converts a colour in [0, 1] to 8 bits, rounding to nearest (no gamma curve).
#[must_use]
pub fn to_rgba8(color: Vec3) -> [u8; 4] {
    let c = crate::shading::clamp_color(color) * 255.0;
    [c.x.round() as u8, c.y.round() as u8, c.z.round() as u8, 255]
}

/// The nearest surface under pixel (x, y) of `view`: the object index, and the world point and
/// normal per-fragment shading uses there (the meshes at their current level; for
/// `normals = "exact"` the point on the surface itself, as the renderers find it).
#[must_use]
pub fn pick(scene: &Scene, view: &View, x: f32, y: f32) -> Option<(usize, Vec3, Vec3)> {
    let (origin, direction) = view.ray(x, y);
    let mut best: Option<(f32, usize, Vec3, Vec3, Vec3)> = None;
    for object in draw_objects(scene, view) {
        let mesh = &object.mesh;
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
            let Some((distance, u, v)) = ray_triangle(
                origin,
                direction,
                [mesh.positions[a], mesh.positions[b], mesh.positions[c]],
            ) else {
                continue;
            };
            if best.is_none_or(|(d, ..)| distance < d) {
                let weights = [1.0 - u - v, u, v];
                let blend = |values: &[Vec3]| {
                    [a, b, c]
                        .iter()
                        .zip(weights)
                        .map(|(&i, w)| w * values.get(i).copied().unwrap_or(Vec3::ZERO))
                        .sum::<Vec3>()
                };
                let (normal, surface) = (blend(&mesh.normals), blend(&mesh.surface));
                best = Some((distance, object.index, origin + distance * direction, normal, surface));
            }
        }
    }
    let (_, index, point, normal, surface) = best?;
    let (position, normal) = match ExactSurface::of(scene, index) {
        Some(exact) => exact.point(view, point, surface),
        None => (point, normal),
    };
    Some((index, position, normal))
}
