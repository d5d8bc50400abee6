//! The report of a breakdown at one surface point, as text: what `eval` prints and the app's
//! inspector shows in full. Formatting only; the numbers come from `shading::evaluate`.

use std::fmt::Write as _;

use glam::Vec3;

use crate::scene::Scene;
use crate::shading::{Breakdown, Convention, Light, LightKind, Material, Model};

fn vec(v: Vec3) -> String {
    format!("({:.6}, {:.6}, {:.6})", v.x, v.y, v.z)
}

fn maybe_vec(v: Option<Vec3>) -> String {
    v.map_or_else(|| "undefined".to_owned(), vec)
}

fn maybe(x: Option<f32>) -> String {
    x.map_or_else(|| "undefined".to_owned(), |x| format!("{x:.6}"))
}

/// Where a breakdown was evaluated: the point, the normal and the object whose material it used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// Surface point.
    pub position: Vec3,
    /// Surface normal as given.
    pub normal: Vec3,
    /// Object index.
    pub object: usize,
}

/// The breakdown as text, every term named as in the lecture (`eval` and the app's inspector).
#[must_use]
pub fn to_text(scene: &Scene, lights: &[Light], m: &Material, args: &Probe, b: &Breakdown) -> String {
    let mut s = String::new();
    let (exponent, term) = match scene.model {
        Model::Phong => (format!("α = {}", m.shininess), "S = max(v·r, 0)^α"),
        Model::Blinn => (format!("β = {}", m.halfway_exponent), "S = max(n·h, 0)^β"),
    };
    let _ = writeln!(s, "point p = {}  normal {}", vec(args.position), vec(args.normal));
    let _ = writeln!(
        s,
        "model {:?} ({term}), convention {:?}, viewer {:?}",
        scene.model, scene.convention, scene.viewer
    );
    let preset = scene
        .objects
        .get(args.object)
        .and_then(|o| o.material.preset.as_deref())
        .map_or_else(String::new, |name| format!(" ({name})"));
    let _ = writeln!(
        s,
        "material of object {}{preset}: k_a {} k_d {} k_s {} emission {} {exponent}",
        args.object,
        vec(m.ambient),
        vec(m.diffuse),
        vec(m.specular),
        vec(m.emission)
    );
    let _ = writeln!(
        s,
        "emission + k_a·A = {}",
        vec(m.emission + m.ambient * scene.lit_global_ambient())
    );
    for (i, (light, t)) in lights.iter().zip(&b.lights).enumerate() {
        let place = match light.kind {
            LightKind::Point(p) => format!("point light at {}", vec(p)),
            LightKind::Directional(d) => format!("directional light toward {}", vec(d)),
        };
        let _ = writeln!(s, "light {i}: {place}");
        let _ = writeln!(
            s,
            "  l = {}  v = {}  n = {}",
            maybe_vec(t.l),
            maybe_vec(t.v),
            maybe_vec(t.n)
        );
        let _ = writeln!(
            s,
            "  r = 2(l·n)n − l = {}  h = (l+v)/|l+v| = {}",
            maybe_vec(t.r),
            maybe_vec(t.h)
        );
        let _ = writeln!(s, "  d = {}  f(d) = {:.6}", maybe(t.distance), t.attenuation);
        let _ = writeln!(
            s,
            "  l·n = {}  v·r = {}  n·h = {}",
            maybe(t.n_dot_l),
            maybe(t.v_dot_r),
            maybe(t.n_dot_h)
        );
        let _ = writeln!(
            s,
            "  ambient  k_a I_a{}         = {}",
            if scene.convention == Convention::OpenGl {
                " f(d)"
            } else {
                ""
            },
            vec(t.ambient)
        );
        let _ = writeln!(s, "  diffuse  f(d) k_d I_d max(l·n,0) = {}", vec(t.diffuse));
        let _ = writeln!(s, "  specular f(d) k_s I_s S          = {}", vec(t.specular));
    }
    let _ = writeln!(s, "ambient total  {}", vec(b.ambient));
    let _ = writeln!(s, "diffuse total  {}", vec(b.diffuse));
    let _ = writeln!(s, "specular total {}", vec(b.specular));
    let _ = writeln!(s, "unclamped      {}", vec(b.unclamped));
    let rgb = crate::render::to_rgba8(b.color);
    let _ = write!(
        s,
        "colour         {}  = 8-bit ({}, {}, {})",
        vec(b.color),
        rgb[0],
        rgb[1],
        rgb[2]
    );
    s
}
