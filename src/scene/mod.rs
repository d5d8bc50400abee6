//! The scene format (TOML): what the app saves and loads and the CLI renders.
//!
//! Every field has a default, so a file names only what it changes; unknown keys are errors.
//! [`load`] reads and validates a file; [`Scene::to_toml`] writes one back.

mod gallery;
mod load;
mod presets;
mod validate;

pub use gallery::{GALLERY, explanation, gallery_scene};
pub use load::{MAX_SCENE_BYTES, PathStep, SceneError, field_path, load, parse, save, shorten_quoted, shortened};
pub use presets::{DEFAULT_PRESET, preset_material, preset_names, red_book_names};
pub use validate::{
    FieldError, MAX_ATTENUATION_COEFFICIENT, MAX_COORDINATE, MAX_EXPONENT, MAX_EXPOSURE, MAX_HALFWAY_RATIO,
    MAX_INTENSITY, MAX_LIGHTS, MAX_OBJECTS, MAX_SCALE, MAX_TESSELLATION, MIN_EXPOSURE, MIN_HALFWAY_RATIO, MIN_SCALE,
    MIN_TESSELLATION,
};

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::geometry::{NormalMethod, Transform};
use crate::shading::{Convention, Light, LightKind, Lighting, Material, Model, Viewer};

/// Where lighting is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShadingFrequency {
    /// Per fragment: interpolated normals, renormalized, lit per pixel.
    #[default]
    Fragment,
    /// Per vertex (Gouraud): lit at the vertices, colours interpolated.
    Vertex,
    /// Per fragment, unlit: the normal each fragment would be shaded with, as the false colour
    /// (n + 1)/2 (x red, y green, z blue; a zero normal shows mid grey).
    Normals,
}

impl ShadingFrequency {
    /// Whether each fragment finds its own point and normal (lit or shown as colour).
    #[must_use]
    pub fn per_fragment(self) -> bool {
        self != Self::Vertex
    }
}

/// The false colour (n̂ + 1)/2 of a normal, mid grey where it has no direction.
#[must_use]
pub fn normal_colour(n: Vec3) -> Vec3 {
    crate::shading::safe_normalize(n).map_or(Vec3::splat(0.5), |n| 0.5 * (n + Vec3::ONE))
}

/// How v is found: toward the eye, or one constant direction (OpenGL's default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ViewerMode {
    /// v points from each surface point to the eye.
    #[default]
    Local,
    /// v is the constant unit vector from the target toward the eye.
    Infinite,
}

/// Camera projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// Perspective with vertical field of view `fov_y_deg`.
    #[default]
    Perspective,
    /// Orthographic showing `ortho_height` world units vertically.
    Orthographic,
}

/// A vector of the file: exactly three numbers `[x, y, z]` (glam's own reading would take the
/// first three of a longer array and drop the rest).
fn three_numbers<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Vec3, D::Error> {
    let numbers = Vec::<f32>::deserialize(deserializer)?;
    <[f32; 3]>::try_from(numbers.as_slice())
        .map(Vec3::from)
        .map_err(|_| serde::de::Error::invalid_length(numbers.len(), &"exactly three numbers [x, y, z]"))
}

/// An optional vector of the file (absent: `None`; see [`three_numbers`]).
fn some_three_numbers<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Option<Vec3>, D::Error> {
    three_numbers(deserializer).map(Some)
}

/// A look-at camera.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Camera {
    /// Eye position.
    #[serde(deserialize_with = "three_numbers")]
    pub eye: Vec3,
    /// Point looked at.
    #[serde(deserialize_with = "three_numbers")]
    pub target: Vec3,
    /// Up direction (not parallel to the view direction).
    #[serde(deserialize_with = "three_numbers")]
    pub up: Vec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_deg: f32,
    /// Visible height in world units (orthographic).
    pub ortho_height: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            eye: Vec3::new(0.0, 0.0, 5.5),
            target: Vec3::ZERO,
            up: Vec3::Y,
            projection: Projection::Perspective,
            fov_y_deg: 45.0,
            ortho_height: 6.0,
        }
    }
}

/// Which terms of the model are lit, for the whole scene (lecture, "Adding up the Components"):
/// the `[terms]` table. All on by default; `ambient = false` drops the global ambient k_a A and
/// every light's k_a I_a.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Terms {
    /// k_a A and every k_a I_a.
    pub ambient: bool,
    /// Every k_d I_d max(l·n, 0).
    pub diffuse: bool,
    /// Every k_s I_s S.
    pub specular: bool,
    /// Every material's emission e.
    pub emission: bool,
}

impl Default for Terms {
    fn default() -> Self {
        Self {
            ambient: true,
            diffuse: true,
            specular: true,
            emission: true,
        }
    }
}

impl Terms {
    /// Whether every term is on (the default, not written to files).
    #[must_use]
    pub fn all_on(&self) -> bool {
        *self == Self::default()
    }
}

/// Which of one light's terms are lit: a light's optional `terms` table. All on by default.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightTermSwitches {
    /// k_a I_a.
    pub ambient: bool,
    /// k_d I_d max(l·n, 0).
    pub diffuse: bool,
    /// k_s I_s S.
    pub specular: bool,
}

impl Default for LightTermSwitches {
    fn default() -> Self {
        Self {
            ambient: true,
            diffuse: true,
            specular: true,
        }
    }
}

/// A light as the file writes it: exactly one of `position` (point) or `direction` (directional).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightSpec {
    /// Position of a point light.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "some_three_numbers")]
    pub position: Option<Vec3>,
    /// Direction toward a light at infinity.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "some_three_numbers")]
    pub direction: Option<Vec3>,
    /// I_a.
    #[serde(deserialize_with = "three_numbers")]
    pub ambient: Vec3,
    /// I_d.
    #[serde(deserialize_with = "three_numbers")]
    pub diffuse: Vec3,
    /// I_s.
    #[serde(deserialize_with = "three_numbers")]
    pub specular: Vec3,
    /// (a, b, c) of f(d) = 1/(a + b d + c d²).
    #[serde(deserialize_with = "three_numbers")]
    pub attenuation: Vec3,
    /// Which of this light's terms are lit (all when absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub terms: Option<LightTermSwitches>,
}

impl Default for LightSpec {
    /// A white light with neither position nor direction: a file must give one of them.
    fn default() -> Self {
        Self {
            position: None,
            direction: None,
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            attenuation: Vec3::new(1.0, 0.0, 0.0),
            terms: None,
        }
    }
}

impl LightSpec {
    /// A white point light at `position`.
    #[must_use]
    pub fn point(position: Vec3) -> Self {
        Self {
            position: Some(position),
            ..Self::default()
        }
    }

    /// The shading core's light (a valid spec has exactly one of position and direction).
    #[must_use]
    pub fn to_light(&self) -> Light {
        let kind = match (self.position, self.direction) {
            (_, Some(direction)) => LightKind::Directional(direction),
            (Some(position), None) => LightKind::Point(position),
            (None, None) => LightKind::Directional(Vec3::Z),
        };
        Light {
            kind,
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            attenuation: self.attenuation,
        }
    }
}

/// Shapes an object can have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// The unit sphere.
    #[default]
    Sphere,
    /// The Utah teapot, fitted into [−1, 1]³.
    Teapot,
    /// The square [−1, 1]² in the object's x–z plane, facing +y.
    Plane,
}

impl Shape {
    /// Whether the shape is drawn with its front faces only (back-face culling, OpenGL's
    /// `GL_CULL_FACE`): a closed surface's back faces lie behind its front faces, so drawing
    /// them only costs time (a third of the plate's frame on lavapipe). The teapot is closed
    /// but for its spout's mouth, which then shows what lies behind; the plane has two sides.
    #[must_use]
    pub fn front_faces_only(self) -> bool {
        self != Shape::Plane
    }

    /// The normal methods this shape takes (the first is the default). The teapot's partials
    /// are its gradient; on a plane every method gives the one cross-product normal.
    #[must_use]
    pub fn normal_methods(self) -> &'static [NormalMethod] {
        match self {
            Shape::Sphere | Shape::Plane => &[
                NormalMethod::Exact,
                NormalMethod::Gradient,
                NormalMethod::Parametric,
                NormalMethod::Averaged,
                NormalMethod::Face,
            ],
            Shape::Teapot => &[
                NormalMethod::Exact,
                NormalMethod::Gradient,
                NormalMethod::Averaged,
                NormalMethod::Face,
            ],
        }
    }
}

/// How finely an object is tessellated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tessellation {
    /// Chosen per frame from the object's size on screen.
    #[default]
    Auto,
    /// Latitude bands (sphere) or quads per patch side (teapot).
    Level(i64),
}

impl Serialize for Tessellation {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Tessellation::Auto => serializer.serialize_str("auto"),
            Tessellation::Level(level) => serializer.serialize_i64(*level),
        }
    }
}

impl<'de> Deserialize<'de> for Tessellation {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Level(i64),
            Word(String),
        }
        match Raw::deserialize(deserializer) {
            Ok(Raw::Level(level)) => Ok(Tessellation::Level(level)),
            Ok(Raw::Word(word)) if word == "auto" => Ok(Tessellation::Auto),
            _ => Err(serde::de::Error::custom(format!(
                "tessellation must be \"auto\" or a whole number in [{MIN_TESSELLATION}, {MAX_TESSELLATION}]"
            ))),
        }
    }
}

/// A material as the file writes it: an optional preset, and fields that override it.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialSpec {
    /// Preset to start from ([`preset_names`]); [`DEFAULT_PRESET`] when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// k_a.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "some_three_numbers")]
    pub ambient: Option<Vec3>,
    /// k_d.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "some_three_numbers")]
    pub diffuse: Option<Vec3>,
    /// k_s.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "some_three_numbers")]
    pub specular: Option<Vec3>,
    /// Emission.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "some_three_numbers")]
    pub emission: Option<Vec3>,
    /// α.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shininess: Option<f32>,
    /// β; when absent, β = `halfway_ratio` × α ("match α").
    #[serde(skip_serializing_if = "Option::is_none")]
    pub halfway_exponent: Option<f32>,
    /// β/α while β follows α; when absent, 4 (the coplanar match of the halfway angle: it is
    /// half the r–v angle). `chart --kind beta` shows other light angles want other ratios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub halfway_ratio: Option<f32>,
}

/// β/α while β follows α and the file gives no `halfway_ratio`.
pub const DEFAULT_HALFWAY_RATIO: f32 = 4.0;

impl MaterialSpec {
    /// The material: the preset's values with this spec's fields on top; `None` for an unknown preset.
    #[must_use]
    pub fn resolve(&self) -> Option<Material> {
        let base = preset_material(self.preset.as_deref().unwrap_or(DEFAULT_PRESET))?;
        let shininess = self.shininess.unwrap_or(base.shininess);
        Some(Material {
            ambient: self.ambient.unwrap_or(base.ambient),
            diffuse: self.diffuse.unwrap_or(base.diffuse),
            specular: self.specular.unwrap_or(base.specular),
            emission: self.emission.unwrap_or(base.emission),
            shininess,
            halfway_exponent: self
                .halfway_exponent
                .unwrap_or(self.halfway_ratio.unwrap_or(DEFAULT_HALFWAY_RATIO) * shininess),
        })
    }

    /// A spec that names `preset` and nothing else.
    #[must_use]
    pub fn from_preset(preset: &str) -> Self {
        Self {
            preset: Some(preset.to_owned()),
            ..Self::default()
        }
    }
}

/// How an object's normals are carried to world space.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalMatrix {
    /// The inverse transpose of the upper 3×3 (right under any scale).
    #[default]
    InverseTranspose,
    /// The plain upper 3×3 (wrong under non-uniform scale; for showing why).
    Plain,
}

/// One object of the scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObjectSpec {
    /// Sphere or teapot.
    pub shape: Shape,
    /// Translation.
    #[serde(deserialize_with = "three_numbers")]
    pub translate: Vec3,
    /// Scale along the object's axes, each in [0.001, 1000].
    #[serde(deserialize_with = "three_numbers")]
    pub scale: Vec3,
    /// Rotation about x, then y, then z, in degrees.
    #[serde(deserialize_with = "three_numbers")]
    pub rotate_deg: Vec3,
    /// `"auto"` or a level.
    pub tessellation: Tessellation,
    /// How normals are found: `exact` (default), or for teaching the interpolated vertex normals
    /// (`gradient`; spheres also `parametric`, `averaged`, `face`).
    pub normals: NormalMethod,
    /// How normals are carried to world space.
    pub normal_matrix: NormalMatrix,
    /// The material.
    pub material: MaterialSpec,
}

impl Default for ObjectSpec {
    fn default() -> Self {
        Self {
            shape: Shape::Sphere,
            translate: Vec3::ZERO,
            scale: Vec3::ONE,
            rotate_deg: Vec3::ZERO,
            tessellation: Tessellation::Auto,
            normals: NormalMethod::Exact,
            normal_matrix: NormalMatrix::InverseTranspose,
            material: MaterialSpec::default(),
        }
    }
}

impl ObjectSpec {
    /// The object's transform.
    #[must_use]
    pub fn transform(&self) -> Transform {
        Transform {
            translate: self.translate,
            scale: self.scale,
            rotate_deg: self.rotate_deg,
        }
    }

    /// How a picture names this object, the `index`-th, under it: its material's preset with
    /// spaces ("black plastic"), or "object k".
    #[must_use]
    pub fn label(&self, index: usize) -> String {
        self.material
            .preset
            .as_ref()
            .map_or_else(|| format!("object {index}"), |p| p.replace('_', " "))
    }

    /// How far below its centre the object's label goes, in world units: past a unit shape
    /// scaled by its height.
    #[must_use]
    pub fn label_drop(&self) -> f32 {
        0.55 * self.scale.y
    }

    /// The matrix that carries this object's normals to world space.
    #[must_use]
    pub fn normal_matrix(&self) -> glam::Mat3 {
        match self.normal_matrix {
            NormalMatrix::InverseTranspose => self.transform().normal_matrix(),
            NormalMatrix::Plain => glam::Mat3::from_mat4(self.transform().world_from_object()),
        }
    }

    /// The resolved material; the default preset if the spec names an unknown one (validation
    /// rejects such files, so this happens only for hand-built scenes).
    #[must_use]
    pub fn material(&self) -> Material {
        self.material
            .resolve()
            .or_else(|| preset_material(DEFAULT_PRESET))
            .expect("the default preset exists")
    }
}

/// The background of a scene that names none.
pub const DEFAULT_BACKGROUND: Vec3 = Vec3::splat(0.08);
/// The global ambient A of a scene that names none.
pub const DEFAULT_GLOBAL_AMBIENT: Vec3 = Vec3::ZERO;

/// A whole scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// Phong or Blinn.
    pub model: Model,
    /// Per fragment or per vertex.
    pub shading: ShadingFrequency,
    /// Lecture or OpenGL attenuation of the per-light ambient term.
    pub convention: Convention,
    /// Local or infinite viewer.
    pub viewer: ViewerMode,
    /// Background colour.
    #[serde(deserialize_with = "three_numbers")]
    pub background: Vec3,
    /// Global ambient light A.
    #[serde(deserialize_with = "three_numbers")]
    pub global_ambient: Vec3,
    /// The camera.
    pub camera: Camera,
    /// The lights, at most [`MAX_LIGHTS`].
    pub lights: Vec<LightSpec>,
    /// The objects, at most [`MAX_OBJECTS`].
    pub objects: Vec<ObjectSpec>,
    /// Which terms of the model are lit (all when absent).
    #[serde(skip_serializing_if = "Terms::all_on")]
    pub terms: Terms,
    /// A display aid: every rendered colour is multiplied by this before it is clamped, so dim
    /// terms become visible (1, the default, is off). Never applied by `eval`.
    #[serde(skip_serializing_if = "is_one")]
    pub exposure: f32,
}

/// Whether an exposure is the default 1 (not written to files; serde passes a reference).
fn is_one(x: &f32) -> bool {
    *x == 1.0
}

impl Default for Scene {
    /// The built-in scene: a gold sphere and a teapot, one white point light, under Phong's
    /// model, where the lecture begins.
    fn default() -> Self {
        Self {
            model: Model::Phong,
            shading: ShadingFrequency::Fragment,
            convention: Convention::Lecture,
            viewer: ViewerMode::Local,
            background: DEFAULT_BACKGROUND,
            global_ambient: DEFAULT_GLOBAL_AMBIENT,
            camera: Camera::default(),
            lights: vec![LightSpec::point(Vec3::new(5.0, 5.0, 5.0))],
            objects: vec![
                ObjectSpec {
                    translate: Vec3::new(-1.25, 0.0, 0.0),
                    material: MaterialSpec::from_preset("gold"),
                    ..ObjectSpec::default()
                },
                ObjectSpec {
                    shape: Shape::Teapot,
                    translate: Vec3::new(1.3, -0.1, 0.0),
                    scale: Vec3::splat(1.2),
                    rotate_deg: Vec3::new(0.0, -30.0, 0.0),
                    material: MaterialSpec::from_preset("plain"),
                    ..ObjectSpec::default()
                },
            ],
            terms: Terms::default(),
            exposure: 1.0,
        }
    }
}

impl Scene {
    /// The shading core's lights.
    #[must_use]
    pub fn lights(&self) -> Vec<Light> {
        self.lights.iter().map(|spec| self.light(spec)).collect()
    }

    /// One light as the shading core sees it, with the terms that are switched off (for the
    /// scene or for this light) given zero intensity, so every renderer and `eval` drop them.
    #[must_use]
    pub fn light(&self, spec: &LightSpec) -> Light {
        let own = spec.terms.unwrap_or_default();
        let on = |scene: bool, light: bool, intensity: Vec3| if scene && light { intensity } else { Vec3::ZERO };
        Light {
            ambient: on(self.terms.ambient, own.ambient, spec.ambient),
            diffuse: on(self.terms.diffuse, own.diffuse, spec.diffuse),
            specular: on(self.terms.specular, own.specular, spec.specular),
            ..spec.to_light()
        }
    }

    /// A rendered colour as shown: multiplied by the exposure and clamped to [0, 1].
    #[must_use]
    pub fn displayed(&self, color: Vec3) -> Vec3 {
        crate::shading::clamp_color(self.exposure * color)
    }

    /// The global ambient A, or zero when the ambient term is off.
    #[must_use]
    pub fn lit_global_ambient(&self) -> Vec3 {
        if self.terms.ambient {
            self.global_ambient
        } else {
            Vec3::ZERO
        }
    }

    /// The resolved material of object `index`, its emission dropped when that term is off.
    #[must_use]
    pub fn material(&self, index: usize) -> crate::shading::Material {
        let mut material = self.objects[index].material();
        if !self.terms.emission {
            material.emission = Vec3::ZERO;
        }
        material
    }

    /// The viewer as the shading core sees it.
    #[must_use]
    pub fn viewer(&self) -> Viewer {
        match self.viewer {
            ViewerMode::Local => Viewer::Local(self.camera.eye),
            ViewerMode::Infinite => Viewer::Infinite(self.camera.eye - self.camera.target),
        }
    }

    /// Model, convention, viewer and global ambient over the given lights.
    #[must_use]
    pub fn lighting<'a>(&self, lights: &'a [Light]) -> Lighting<'a> {
        Lighting {
            model: self.model,
            convention: self.convention,
            viewer: self.viewer(),
            global_ambient: self.lit_global_ambient(),
            lights,
        }
    }

    /// The scene as TOML text in the file format.
    #[must_use]
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("every scene field serializes to TOML");
        format!(
            "# A scene written by shading-explorer {}: the format is in README.md, \"Scene files\".\n{body}",
            env!("CARGO_PKG_VERSION")
        )
    }
}

#[cfg(test)]
mod tests;
