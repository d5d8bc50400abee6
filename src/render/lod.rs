//! Level of detail: the tessellation `"auto"` picks per object and frame, and the frame's
//! triangle budget.

use glam::Vec3;

use super::{View, object_in_view};
use crate::geometry::{FRAGMENT_NEWTON_STEPS, NormalMethod, teapot_chord_sag};
use crate::scene::{MAX_TESSELLATION, MIN_TESSELLATION, Scene, Shape, Tessellation};
use crate::shading::Material;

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
///   geometric rule applies: the triangles carry the outline and the depth, not the shading
///   (the sphere is then drawn on its silhouette cap, whose rim has the bands' 2·bands
///   segments: [`crate::geometry::silhouette_cap`]).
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

/// The coarsest level whose chords an exact teapot fragment refines with one Newton step: its
/// largest chord sag is 0.0075 units (level 8's is 0.0095). From seeds on such chords one step
/// finds the surface every time and lands within 0.06 rad of the two-step normal at worst (at
/// the lid's rim, 6 × 10⁻⁴ on average; a geometry test holds it). On coarser chords it does
/// not: with one step, `scenes/teapot.toml` at 256x256 measured 0.19 steps RMS at level 8
/// against 0.056 with two, and the collapsed-points gallery scene at 64x48 (auto level 5) 8.4
/// against 0.23. Pixels do not enter: how far one step lands depends on how far the seed lies
/// from the hit in the teapot's own units, not on screen.
pub const ONE_NEWTON_STEP_LEVEL: u32 = 9;

/// Newton steps an exact teapot fragment takes from its interpolated seed on the outline mesh
/// at `level`: one from [`ONE_NEWTON_STEP_LEVEL`] up (the plate's auto level at 1280x720),
/// else [`FRAGMENT_NEWTON_STEPS`]. On the plate even a second step no fragment of a block
/// took cost about 7 % of the frame on lavapipe (the loop around it).
#[must_use]
pub fn teapot_newton_steps(level: u32) -> u32 {
    if level >= ONE_NEWTON_STEP_LEVEL {
        1
    } else {
        FRAGMENT_NEWTON_STEPS
    }
}

/// Level at which the teapot's chord sag was measured for [`teapot_outline_level`].
const SAG_REFERENCE_LEVEL: u32 = 8;

/// The coarsest teapot level whose largest chord sag stays within half a pixel at
/// `pixels_per_unit` (pixels per unit of the teapot's own space), from the sag measured once at
/// [`SAG_REFERENCE_LEVEL`] and its 1/level² fall. Measured on the mesh, it covers the handle's
/// and spout's tight bends, which a model of the body alone misses (that model asked for level 5
/// on the plate at 1280x720, and the handles showed their chords).
fn teapot_outline_level(pixels_per_unit: f32) -> i64 {
    let level = SAG_REFERENCE_LEVEL as f32 * (reference_sag() * pixels_per_unit / 0.5).sqrt();
    (level.ceil() as i64).max(4)
}

/// The teapot's largest chord sag at [`SAG_REFERENCE_LEVEL`], measured once.
fn reference_sag() -> f32 {
    static SAG: std::sync::OnceLock<f32> = std::sync::OnceLock::new();
    *SAG.get_or_init(|| teapot_chord_sag(SAG_REFERENCE_LEVEL))
}

/// The teapot's largest chord sag at `level` (its own units), from the one measured at
/// [`SAG_REFERENCE_LEVEL`] and its 1/level² fall: what the outline mesh's chords may lie inside
/// the surface.
#[must_use]
pub fn teapot_level_sag(level: u32) -> f32 {
    reference_sag() * (SAG_REFERENCE_LEVEL as f32 / level.max(1) as f32).powi(2)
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
