//! The lighting model of the lecture, pure and GPU-free: the reference every renderer is held to.
//!
//! Phong: I = e + k_a·A + Σ_lights [ k_a I_a + f(d) (k_d I_d max(l·n,0) + k_s I_s S) ],
//! with S = max(v·r,0)^α (Phong) or max(n·h,0)^β (modified Phong, Blinn), per RGB channel.
//! Under [`Convention::OpenGl`] f(d) multiplies the per-light ambient term too (GL 2.1 §2.14.1).
//!
//! # Stability contract
//! Every finite input gives a finite output, and:
//! - light behind the surface (l·n ≤ 0): diffuse and specular are 0, for Phong and Blinn alike
//!   (no light leaks through Blinn's n·h > 0);
//! - l + v = 0 (h undefined): n·h is taken as 0, so Blinn's specular is 0 for β > 0 and k_s I_s
//!   for β = 0; Phong's r is defined there and follows the formula;
//! - 0^0 = 1 where the surface is lit, as the GL spec says (Mesa deviates for attenuated lights);
//! - a negative base never reaches `powf`: the cosines are clamped to [0, 1] first;
//! - zero-length n, l or v (degenerate normal, eye or light at the point): that light contributes
//!   its ambient term only;
//! - f(d) is capped at [`MAX_ATTENUATION`], so it stays finite when a = 0 and d → 0;
//! - exponents from 0 to 10,000 and beyond give finite results.

mod vectors;

pub use vectors::{halfway, reflect, safe_length, safe_normalize};

use glam::Vec3;

/// Largest value of the distance term f(d), reached only when a + b d + c d² < 1e-6.
pub const MAX_ATTENUATION: f32 = 1.0e6;

/// Which specular term the model uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Phong's max(v·r, 0)^α.
    Phong,
    /// Modified Phong (Blinn): max(n·h, 0)^β.
    #[default]
    Blinn,
}

/// Which rule attenuates the per-light ambient term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// The lecture: f(d) multiplies diffuse and specular only.
    #[default]
    Lecture,
    /// Fixed-function OpenGL 2.1: f(d) multiplies the per-light ambient term as well.
    #[serde(rename = "opengl")]
    OpenGl,
}

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// A point light at this world position; attenuated by f(d).
    Point(Vec3),
    /// A light at infinity, in this direction from every point (need not be unit length).
    Directional(Vec3),
}

/// One light: its place and nine intensities (I_a, I_d, I_s, each RGB).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Point or directional.
    pub kind: LightKind,
    /// I_a, ambient intensity.
    pub ambient: Vec3,
    /// I_d, diffuse intensity.
    pub diffuse: Vec3,
    /// I_s, specular intensity.
    pub specular: Vec3,
    /// (a, b, c) of f(d) = 1/(a + b d + c d²); ignored for directional lights.
    pub attenuation: Vec3,
}

/// A material: nine reflection coefficients, emission and the two exponents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// k_a, ambient reflection coefficients.
    pub ambient: Vec3,
    /// k_d, diffuse reflection coefficients.
    pub diffuse: Vec3,
    /// k_s, specular reflection coefficients.
    pub specular: Vec3,
    /// Emitted colour, added unlit.
    pub emission: Vec3,
    /// α, Phong's exponent on v·r.
    pub shininess: f32,
    /// β, Blinn's exponent on n·h.
    pub halfway_exponent: f32,
}

/// How v is found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewer {
    /// Local viewer: v points from the surface point to this eye position.
    Local(Vec3),
    /// Infinite viewer: v is this constant direction toward the camera (need not be unit length).
    Infinite(Vec3),
}

/// Everything but the surface point and material: the model, its convention, viewer and lights.
#[derive(Clone, Copy, Debug)]
pub struct Lighting<'a> {
    /// Phong or Blinn.
    pub model: Model,
    /// Lecture or OpenGL attenuation of the ambient term.
    pub convention: Convention,
    /// Local or infinite viewer.
    pub viewer: Viewer,
    /// A, the global ambient light, reflected by k_a.
    pub global_ambient: Vec3,
    /// The lights that exist; each is evaluated once.
    pub lights: &'a [Light],
}

/// One light's share of the colour at a point, with every quantity the lecture names.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LightTerms {
    /// l, unit vector toward the light; `None` when the light sits on the point.
    pub l: Option<Vec3>,
    /// v, unit vector toward the eye; `None` when the eye sits on the point.
    pub v: Option<Vec3>,
    /// n, the unit normal; `None` for a zero-length normal.
    pub n: Option<Vec3>,
    /// r = 2(l·n)n − l; `None` when l or n is undefined.
    pub r: Option<Vec3>,
    /// h = (l + v)/|l + v|; `None` when l = −v or either is undefined.
    pub h: Option<Vec3>,
    /// d, the distance to a point light; `None` for a directional light.
    pub distance: Option<f32>,
    /// f(d) = 1/(a + b d + c d²), 1 for a directional light.
    pub attenuation: f32,
    /// l·n, unclamped.
    pub n_dot_l: Option<f32>,
    /// v·r, unclamped.
    pub v_dot_r: Option<f32>,
    /// n·h, unclamped.
    pub n_dot_h: Option<f32>,
    /// k_a I_a (times f(d) under the OpenGL convention).
    pub ambient: Vec3,
    /// f(d) k_d I_d max(l·n, 0).
    pub diffuse: Vec3,
    /// f(d) k_s I_s S.
    pub specular: Vec3,
}

impl LightTerms {
    /// Sum of the light's ambient, diffuse and specular terms.
    #[must_use]
    pub fn total(&self) -> Vec3 {
        self.ambient + self.diffuse + self.specular
    }
}

/// The full evaluation at one point: totals per term, the colour and every light's terms.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Breakdown {
    /// Emission + k_a·A + Σ per-light ambient.
    pub ambient: Vec3,
    /// Σ per-light diffuse.
    pub diffuse: Vec3,
    /// Σ per-light specular.
    pub specular: Vec3,
    /// ambient + diffuse + specular, before clamping.
    pub unclamped: Vec3,
    /// The colour clamped to [0, 1] per channel.
    pub color: Vec3,
    /// One entry per light, in order.
    pub lights: Vec<LightTerms>,
}

/// Distance term f(d) = 1/(a + b d + c d²) (lecture, "Distance Terms"), capped at [`MAX_ATTENUATION`].
#[inline]
#[must_use]
pub fn attenuation(coefficients: Vec3, d: f32) -> f32 {
    let denominator = coefficients.x + coefficients.y * d + coefficients.z * d * d;
    if denominator.is_nan() {
        return 0.0;
    }
    1.0 / denominator.max(1.0 / MAX_ATTENUATION)
}

/// cosine^exponent for a cosine clamped to [0, 1], with 0^0 = 1 (GL spec §2.1).
#[inline]
#[must_use]
pub fn specular_power(cosine: f32, exponent: f32) -> f32 {
    if exponent == 0.0 {
        return 1.0;
    }
    let base = cosine.clamp(0.0, 1.0);
    if base == 0.0 { 0.0 } else { base.powf(exponent) }
}

/// Diffuse term k_d I_d max(l·n, 0) (lecture, "Adding up the Components").
#[inline]
#[must_use]
pub fn diffuse_term(k_d: Vec3, i_d: Vec3, n_dot_l: f32) -> Vec3 {
    k_d * i_d * n_dot_l.max(0.0)
}

/// Specular term k_s I_s S, where S is the (guarded) power of v·r or n·h.
#[inline]
#[must_use]
pub fn specular_term(k_s: Vec3, i_s: Vec3, s: f32) -> Vec3 {
    k_s * i_s * s
}

/// Ambient term k_a I_a (lecture, "Ambient Light").
#[inline]
#[must_use]
pub fn ambient_term(k_a: Vec3, i_a: Vec3) -> Vec3 {
    k_a * i_a
}

/// l, d and f(d) for one light seen from `point`.
fn light_vector(light: &Light, point: Vec3) -> (Option<Vec3>, Option<f32>, f32) {
    match light.kind {
        LightKind::Directional(direction) => (safe_normalize(direction), None, 1.0),
        LightKind::Point(position) => {
            let to_light = position - point;
            let d = safe_length(to_light);
            (safe_normalize(to_light), Some(d), attenuation(light.attenuation, d))
        }
    }
}

/// v seen from `point`.
fn view_vector(viewer: Viewer, point: Vec3) -> Option<Vec3> {
    match viewer {
        Viewer::Local(eye) => safe_normalize(eye - point),
        Viewer::Infinite(toward_eye) => safe_normalize(toward_eye),
    }
}

/// One light's terms at `point` with surface normal `normal` (any length; zero is allowed).
#[must_use]
pub fn light_terms(
    light: &Light,
    lighting: &Lighting<'_>,
    material: &Material,
    point: Vec3,
    normal: Vec3,
) -> LightTerms {
    let (l, distance, f) = light_vector(light, point);
    let v = view_vector(lighting.viewer, point);
    let n = safe_normalize(normal);
    let ambient_scale = match lighting.convention {
        Convention::Lecture => 1.0,
        Convention::OpenGl => f,
    };
    let mut terms = LightTerms {
        l,
        v,
        n,
        r: None,
        h: None,
        distance,
        attenuation: f,
        n_dot_l: None,
        v_dot_r: None,
        n_dot_h: None,
        ambient: ambient_term(material.ambient, light.ambient) * ambient_scale,
        diffuse: Vec3::ZERO,
        specular: Vec3::ZERO,
    };
    let (Some(l), Some(v), Some(n)) = (l, v, n) else {
        return terms;
    };
    let n_dot_l = l.dot(n);
    let r = reflect(l, n);
    let h = halfway(l, v);
    terms.r = Some(r);
    terms.h = h;
    terms.n_dot_l = Some(n_dot_l);
    terms.v_dot_r = Some(v.dot(r));
    terms.n_dot_h = h.map(|h| n.dot(h));
    if n_dot_l <= 0.0 {
        return terms;
    }
    let s = match lighting.model {
        Model::Phong => specular_power(v.dot(r), material.shininess),
        Model::Blinn => specular_power(terms.n_dot_h.unwrap_or(0.0), material.halfway_exponent),
    };
    terms.diffuse = f * diffuse_term(material.diffuse, light.diffuse, n_dot_l);
    terms.specular = f * specular_term(material.specular, light.specular, s);
    terms
}

/// The unlit part of the colour: emission + k_a·A.
#[inline]
#[must_use]
pub fn unlit_term(lighting: &Lighting<'_>, material: &Material) -> Vec3 {
    material.emission + ambient_term(material.ambient, lighting.global_ambient)
}

/// Unclamped colour at a point: the sum of [`Breakdown`] without building it (no allocation).
#[must_use]
pub fn shade(lighting: &Lighting<'_>, material: &Material, point: Vec3, normal: Vec3) -> Vec3 {
    lighting
        .lights
        .iter()
        .fold(unlit_term(lighting, material), |sum, light| {
            sum + light_terms(light, lighting, material, point, normal).total()
        })
}

/// Clamps a colour to [0, 1] per channel (GL: "results clamped to [0,1] after lighting").
#[inline]
#[must_use]
pub fn clamp_color(color: Vec3) -> Vec3 {
    color.clamp(Vec3::ZERO, Vec3::ONE)
}

/// The full breakdown at a point: what the inspector, `eval` and the tests read.
#[must_use]
pub fn evaluate(lighting: &Lighting<'_>, material: &Material, point: Vec3, normal: Vec3) -> Breakdown {
    let lights: Vec<LightTerms> = lighting
        .lights
        .iter()
        .map(|light| light_terms(light, lighting, material, point, normal))
        .collect();
    let ambient = lights
        .iter()
        .fold(unlit_term(lighting, material), |sum, t| sum + t.ambient);
    let diffuse = lights.iter().fold(Vec3::ZERO, |sum, t| sum + t.diffuse);
    let specular = lights.iter().fold(Vec3::ZERO, |sum, t| sum + t.specular);
    let unclamped = ambient + diffuse + specular;
    Breakdown {
        ambient,
        diffuse,
        specular,
        unclamped,
        color: clamp_color(unclamped),
        lights,
    }
}

#[cfg(test)]
mod tests;
