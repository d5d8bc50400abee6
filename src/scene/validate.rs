//! Scene validation: every value a renderer relies on, checked with the field path and range.

use glam::Vec3;

use super::{Camera, LightSpec, MaterialSpec, ObjectSpec, Projection, Scene, Tessellation, preset_names};

/// Most lights a scene may have.
pub const MAX_LIGHTS: usize = 16;
/// Most objects a scene may have.
pub const MAX_OBJECTS: usize = 64;
/// Coarsest fixed tessellation level.
pub const MIN_TESSELLATION: i64 = 2;
/// Finest fixed tessellation level: a teapot at 128 has about a million triangles.
pub const MAX_TESSELLATION: i64 = 128;
/// Largest intensity of a light or of the global ambient.
pub const MAX_INTENSITY: f32 = 100.0;
/// Largest exponent α (β may go to 4α).
pub const MAX_EXPONENT: f32 = 10_000.0;
/// Largest attenuation coefficient.
pub const MAX_ATTENUATION_COEFFICIENT: f32 = 1.0e6;
/// Smallest scale along an object's axis.
pub const MIN_SCALE: f32 = 1e-3;
/// Largest scale along an object's axis.
pub const MAX_SCALE: f32 = 1e3;
/// Largest coordinate of a position.
pub const MAX_COORDINATE: f32 = 1.0e5;

/// A bad value: where it is (`objects[1].material.shininess`) and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct FieldError {
    /// Path of the field in the file's structure.
    pub path: String,
    /// What is wrong and what is allowed.
    pub message: String,
    /// The bad number as `message` writes it and, in a vector, its component: a loader puts
    /// the file's own text in its place.
    pub number: Option<(String, Option<usize>)>,
}

type Check = Result<(), FieldError>;

/// The error at `path`.
fn fail(path: &str, message: String) -> Check {
    Err(FieldError {
        path: path.to_owned(),
        message,
        number: None,
    })
}

/// The error at `path` about the number `x` (component `component` of a vector), which
/// `message` writes before any other number.
fn fail_number(path: &str, x: f32, component: Option<usize>, message: String) -> Check {
    Err(FieldError {
        path: path.to_owned(),
        message,
        number: Some((x.to_string(), component)),
    })
}

/// Smallest β/α while β follows α.
pub const MIN_HALFWAY_RATIO: f32 = 0.25;
/// Largest β/α while β follows α (the largest β is 4 times the largest α).
pub const MAX_HALFWAY_RATIO: f32 = 4.0;

/// Smallest and largest view exposure.
pub const MIN_EXPOSURE: f32 = 1.0 / 64.0;
/// Largest view exposure.
pub const MAX_EXPOSURE: f32 = 64.0;

fn number_in(path: &str, x: f32, lo: f32, hi: f32) -> Check {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(())
    } else {
        fail_number(path, x, None, format!("{x} is outside the allowed range [{lo}, {hi}]"))
    }
}

fn vector_in(path: &str, v: Vec3, lo: f32, hi: f32) -> Check {
    for (k, x) in v.to_array().into_iter().enumerate() {
        if !(x.is_finite() && (lo..=hi).contains(&x)) {
            return fail_number(
                path,
                x,
                Some(k),
                format!("{x}, component {k}, is outside the allowed range [{lo}, {hi}]"),
            );
        }
    }
    Ok(())
}

fn direction(path: &str, v: Vec3) -> Check {
    vector_in(path, v, -MAX_COORDINATE, MAX_COORDINATE)?;
    if crate::shading::safe_normalize(v).is_none() {
        return fail(path, "must be a non-zero direction".to_owned());
    }
    Ok(())
}

impl Scene {
    /// Checks every field; the first bad one is reported.
    pub fn validate(&self) -> Result<(), FieldError> {
        vector_in("background", self.background, 0.0, 1.0)?;
        vector_in("global_ambient", self.global_ambient, 0.0, MAX_INTENSITY)?;
        number_in("exposure", self.exposure, MIN_EXPOSURE, MAX_EXPOSURE)?;
        self.camera.validate()?;
        if self.lights.len() > MAX_LIGHTS {
            return fail(
                "lights",
                format!("{} lights; at most {MAX_LIGHTS} are allowed", self.lights.len()),
            );
        }
        if self.objects.len() > MAX_OBJECTS {
            return fail(
                "objects",
                format!("{} objects; at most {MAX_OBJECTS} are allowed", self.objects.len()),
            );
        }
        for (i, light) in self.lights.iter().enumerate() {
            light.validate(&format!("lights[{i}]"))?;
        }
        for (i, object) in self.objects.iter().enumerate() {
            object.validate(&format!("objects[{i}]"))?;
        }
        Ok(())
    }
}

impl Camera {
    fn validate(&self) -> Check {
        vector_in("camera.eye", self.eye, -MAX_COORDINATE, MAX_COORDINATE)?;
        vector_in("camera.target", self.target, -MAX_COORDINATE, MAX_COORDINATE)?;
        direction("camera.up", self.up)?;
        let Some(forward) = crate::shading::safe_normalize(self.target - self.eye) else {
            return fail("camera.target", "must differ from camera.eye".to_owned());
        };
        let up = self.up.normalize();
        if forward.cross(up).length() < 1e-4 {
            return fail(
                "camera.up",
                "must not be parallel to the view direction (target − eye)".to_owned(),
            );
        }
        match self.projection {
            Projection::Perspective if !(self.fov_y_deg > 0.0 && self.fov_y_deg < 180.0) => fail_number(
                "camera.fov_y_deg",
                self.fov_y_deg,
                None,
                format!("{} must be inside (0, 180)", self.fov_y_deg),
            ),
            Projection::Orthographic => number_in("camera.ortho_height", self.ortho_height, 1e-3, MAX_COORDINATE),
            Projection::Perspective => Ok(()),
        }
    }
}

impl LightSpec {
    fn validate(&self, path: &str) -> Check {
        match (self.position, self.direction) {
            (Some(_), Some(_)) => return fail(path, "has both position and direction; give exactly one".to_owned()),
            (None, None) => return fail(path, "has neither position nor direction; give exactly one".to_owned()),
            (Some(p), None) => vector_in(&format!("{path}.position"), p, -MAX_COORDINATE, MAX_COORDINATE)?,
            (None, Some(d)) => direction(&format!("{path}.direction"), d)?,
        }
        vector_in(&format!("{path}.ambient"), self.ambient, 0.0, MAX_INTENSITY)?;
        vector_in(&format!("{path}.diffuse"), self.diffuse, 0.0, MAX_INTENSITY)?;
        vector_in(&format!("{path}.specular"), self.specular, 0.0, MAX_INTENSITY)?;
        let at = format!("{path}.attenuation");
        vector_in(&at, self.attenuation, 0.0, MAX_ATTENUATION_COEFFICIENT)?;
        if self.attenuation == Vec3::ZERO {
            return fail(
                &at,
                "a, b and c are all 0, so 1/(a + b d + c d²) is infinite; make one positive".to_owned(),
            );
        }
        Ok(())
    }
}

impl ObjectSpec {
    fn validate(&self, path: &str) -> Check {
        vector_in(
            &format!("{path}.translate"),
            self.translate,
            -MAX_COORDINATE,
            MAX_COORDINATE,
        )?;
        vector_in(&format!("{path}.scale"), self.scale, MIN_SCALE, MAX_SCALE)?;
        vector_in(&format!("{path}.rotate_deg"), self.rotate_deg, -36_000.0, 36_000.0)?;
        if let Tessellation::Level(level) = self.tessellation
            && !(MIN_TESSELLATION..=MAX_TESSELLATION).contains(&level)
        {
            return fail(
                &format!("{path}.tessellation"),
                format!("{level} is outside the allowed range [{MIN_TESSELLATION}, {MAX_TESSELLATION}] (or \"auto\")"),
            );
        }
        let methods = self.shape.normal_methods();
        if !methods.contains(&self.normals) {
            let names: Vec<String> = methods.iter().map(|&m| format!("\"{}\"", toml_name(m))).collect();
            return fail(
                &format!("{path}.normals"),
                format!(
                    "\"{}\" does not apply to a {}; it takes {}",
                    toml_name(self.normals),
                    toml_name(self.shape),
                    names.join(", ")
                ),
            );
        }
        self.material.validate(&format!("{path}.material"))
    }
}

impl MaterialSpec {
    fn validate(&self, path: &str) -> Check {
        if let Some(name) = &self.preset
            && crate::scene::preset_material(name).is_none()
        {
            let names: Vec<&str> = preset_names().collect();
            return fail(
                &format!("{path}.preset"),
                format!(
                    "unknown preset \"{}\"; known: {}",
                    super::shortened(name),
                    names.join(", ")
                ),
            );
        }
        let colours = [
            ("ambient", self.ambient),
            ("diffuse", self.diffuse),
            ("specular", self.specular),
            ("emission", self.emission),
        ];
        for (name, value) in colours {
            if let Some(v) = value {
                vector_in(&format!("{path}.{name}"), v, 0.0, 1.0)?;
            }
        }
        if let Some(alpha) = self.shininess {
            number_in(&format!("{path}.shininess"), alpha, 0.0, MAX_EXPONENT)?;
        }
        if let Some(ratio) = self.halfway_ratio {
            number_in(
                &format!("{path}.halfway_ratio"),
                ratio,
                MIN_HALFWAY_RATIO,
                MAX_HALFWAY_RATIO,
            )?;
        }
        if let Some(beta) = self.halfway_exponent {
            number_in(&format!("{path}.halfway_exponent"), beta, 0.0, 4.0 * MAX_EXPONENT)?;
        }
        Ok(())
    }
}

/// The scene-file spelling of a unit enum value (a normal method, a shape).
fn toml_name(value: impl std::fmt::Debug) -> String {
    format!("{value:?}").to_lowercase()
}
