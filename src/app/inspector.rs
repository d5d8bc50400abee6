//! The inspector's table: per light and channel the lecture's equation with the numbers the
//! core used substituted, the 8-bit result, and which case of the stability contract applied.
//! Formatting only: every number comes from the scene, the material and the core's breakdown.

use glam::Vec3;

use crate::shading::{Breakdown, Convention, Light, LightKind, LightTerms, Material, Model};

/// A value with 4 significant digits at most, without trailing zeros (0.04, 0.7416, 51.2).
pub fn short(x: f32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let text = format!("{x:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// The specular lobe's cosine and exponent under `model`: v·r and α, or n·h and β.
fn lobe_terms(model: Model, terms: &LightTerms, material: &Material) -> (Option<f32>, f32) {
    match model {
        Model::Phong => (terms.v_dot_r, material.shininess),
        Model::Blinn => (terms.n_dot_h, material.halfway_exponent),
    }
}

/// A dot product with 4 significant digits, or "undefined".
fn dot_text(x: Option<f32>) -> String {
    x.map_or_else(|| "undefined".to_owned(), short)
}

/// Which case of the stability contract (src/shading/mod.rs) decided this light's terms.
fn contract_case(terms: &LightTerms, material: &Material, model: Model) -> Option<&'static str> {
    let (_, exponent) = lobe_terms(model, terms, material);
    if terms.n.is_none() {
        Some("zero-length normal: ambient only")
    } else if terms.l.is_none() {
        Some("the light sits on the point: ambient only")
    } else if terms.v.is_none() {
        Some("the eye sits on the point: ambient only")
    } else if terms.n_dot_l.is_some_and(|c| c <= 0.0) {
        Some("light behind the surface (l·n <= 0): no diffuse, no specular")
    } else if model == Model::Blinn && terms.h.is_none() {
        Some("l = -v: h undefined, n·h taken as 0")
    } else if exponent == 0.0 {
        Some("exponent 0: 0^0 = 1, full specular wherever lit")
    } else {
        None
    }
}

/// The lines of the table for one light: a heading, then per channel the equation with its
/// numbers and the light's contribution.
fn light_lines(
    k: usize,
    light: &Light,
    terms: &LightTerms,
    material: &Material,
    model: Model,
    convention: Convention,
) -> Vec<String> {
    let kind = match light.kind {
        LightKind::Point(p) => format!("point light at ({}, {}, {})", short(p.x), short(p.y), short(p.z)),
        LightKind::Directional(d) => format!(
            "directional light toward ({}, {}, {})",
            short(d.x),
            short(d.y),
            short(d.z)
        ),
    };
    let (cosine, _) = lobe_terms(model, terms, material);
    let lobe = if model == Model::Phong {
        "(v·r)^α"
    } else {
        "(n·h)^β"
    };
    let ambient_factor = match convention {
        Convention::OpenGl => "f(d) k_a I_a",
        Convention::Lecture => "k_a I_a",
    };
    let mut lines = vec![
        format!(
            "light {k}: {kind}; f(d) = {}, l·n = {}, {} = {}",
            short(terms.attenuation),
            dot_text(terms.n_dot_l),
            if model == Model::Phong { "v·r" } else { "n·h" },
            dot_text(cosine)
        ),
        format!("  I = {ambient_factor} + f(d) (k_d I_d max(l·n, 0) + k_s I_s max{lobe})"),
    ];
    if let Some(case) = contract_case(terms, material, model) {
        lines.push(format!("  contract: {case}"));
    }
    for (c, name) in ["R", "G", "B"].iter().enumerate() {
        lines.push(format!(
            "  {name}: {}",
            channel_sum(c, light, terms, material, (model, convention))
        ));
    }
    lines
}

/// Channel `c` of one light's terms with the numbers substituted and summed, in the
/// convention's form: "0.2·0.2 + 1·(0.8·1·0.877 + 0.8·1·0.9985^32) = 0.04 + 0.7016 + 0.7635 =
/// 1.505" (the lecture's), or "1·(0.2·0.2 + 0.8·1·0.877 + …) = …" (OpenGL's, f(d) on k_a I_a).
fn channel_sum(c: usize, light: &Light, terms: &LightTerms, material: &Material, lobe: (Model, Convention)) -> String {
    let (model, convention) = lobe;
    let (cosine, exponent) = lobe_terms(model, terms, material);
    let lit = terms.n_dot_l.is_some_and(|c| c > 0.0);
    let (ka, kd, ks) = (material.ambient[c], material.diffuse[c], material.specular[c]);
    let (ia, id, is) = (light.ambient[c], light.diffuse[c], light.specular[c]);
    let (diffuse_part, specular_part) = if lit {
        (
            format!("{}·{}·{}", short(kd), short(id), dot_text(terms.n_dot_l)),
            format!(
                "{}·{}·{}^{}",
                short(ks),
                short(is),
                dot_text(cosine.map(|c| c.max(0.0))),
                short(exponent)
            ),
        )
    } else {
        ("0".to_owned(), "0".to_owned())
    };
    let (ambient, f) = (format!("{}·{}", short(ka), short(ia)), short(terms.attenuation));
    let sum = match convention {
        Convention::Lecture => format!("{ambient} + {f}·({diffuse_part} + {specular_part})"),
        Convention::OpenGl => format!("{f}·({ambient} + {diffuse_part} + {specular_part})"),
    };
    format!(
        "{sum} = {} + {} + {} = {}",
        short(terms.ambient[c]),
        short(terms.diffuse[c]),
        short(terms.specular[c]),
        short(terms.ambient[c] + terms.diffuse[c] + terms.specular[c])
    )
}

/// The lecture's sum at the point in large type's few lines: the model's equation, then per
/// light its f(d) and cosines and the channels with their numbers (one line where R, G and B
/// agree), and the total with its 8-bit colour.
#[must_use]
pub fn equation(
    lights: &[Light],
    material: &Material,
    global_ambient: Vec3,
    model: Model,
    convention: Convention,
    breakdown: &Breakdown,
) -> Vec<String> {
    let (lobe, name) = match model {
        Model::Phong => ("max(v·r, 0)^α", "v·r"),
        Model::Blinn => ("max(n·h, 0)^β", "n·h"),
    };
    let ambient = match convention {
        Convention::Lecture => "k_a I_a + f(d) (",
        Convention::OpenGl => "f(d) (k_a I_a + ",
    };
    let mut lines = vec![format!(
        "I = e + k_a A + Σ [{ambient}k_d I_d max(l·n, 0) + k_s I_s {lobe})]"
    )];
    for (k, (light, terms)) in lights.iter().zip(&breakdown.lights).enumerate() {
        let (cosine, _) = lobe_terms(model, terms, material);
        lines.push(format!(
            "light {k}: f(d) = {}, l·n = {}, {name} = {}",
            short(terms.attenuation),
            dot_text(terms.n_dot_l),
            dot_text(cosine)
        ));
        let sums: Vec<String> = (0..3)
            .map(|c| channel_sum(c, light, terms, material, (model, convention)))
            .collect();
        if sums.iter().all(|s| *s == sums[0]) {
            lines.push(format!("  R = G = B: {}", sums[0]));
        } else {
            lines.extend(["R", "G", "B"].iter().zip(&sums).map(|(c, s)| format!("  {c}: {s}")));
        }
    }
    let rgb = |v: Vec3| format!("({}, {}, {})", short(v.x), short(v.y), short(v.z));
    let [r, g, b, _] = crate::render::to_rgba8(breakdown.color);
    lines.push(format!(
        "I = {} + Σ = {} -> 8-bit ({r}, {g}, {b})",
        rgb(material.emission + material.ambient * global_ambient),
        rgb(breakdown.unclamped)
    ));
    lines
}

/// Computing Reflection Direction with the numbers: r = 2(l·n)n − l.
#[must_use]
pub fn reflection_line(terms: &LightTerms) -> String {
    match (terms.l, terms.n, terms.n_dot_l, terms.r) {
        (Some(l), Some(n), Some(ln), Some(r)) => format!(
            "r = 2(l·n)n − l = 2·{}·{} − {} = {}",
            short(ln),
            vector_text(Some(n)),
            vector_text(Some(l)),
            vector_text(Some(r))
        ),
        _ => "r = 2(l·n)n − l: undefined here (no l or no n)".to_owned(),
    }
}

/// The Halfway Vector with the numbers: h = (l + v)/|l + v|.
#[must_use]
pub fn halfway_line(terms: &LightTerms) -> String {
    match (terms.l, terms.v, terms.h) {
        (Some(l), Some(v), Some(h)) => format!(
            "h = (l + v)/|l + v| = {}/{} = {}",
            vector_text(Some(l + v)),
            short((l + v).length()),
            vector_text(Some(h))
        ),
        (Some(_), Some(_), None) => "h = (l + v)/|l + v|: l = −v, so l + v = 0 and h is undefined".to_owned(),
        _ => "h = (l + v)/|l + v|: undefined here (no l or no v)".to_owned(),
    }
}

/// Plane Normals with the numbers: three of the plane's corners p0, p1, p2 (world) and
/// n = (p2 − p0) × (p1 − p0)/|…|.
#[must_use]
pub fn plane_normal_lines([p0, p1, p2]: [Vec3; 3]) -> Vec<String> {
    let cross = (p2 - p0).cross(p1 - p0);
    vec![
        format!(
            "p0 = {}, p1 = {}, p2 = {}",
            vector_text(Some(p0)),
            vector_text(Some(p1)),
            vector_text(Some(p2))
        ),
        format!(
            "n = (p2 − p0) × (p1 − p0)/|…| = {} × {}/|…| = {}/{} = {}",
            vector_text(Some(p2 - p0)),
            vector_text(Some(p1 - p0)),
            vector_text(Some(cross)),
            short(cross.length()),
            vector_text(cross.try_normalize())
        ),
    ]
}

/// The lecture's vectors at the point, as the overlay draws them: (kind, name, vector) for n
/// and v, then l, r and h per light (numbered when there are several); `None` where undefined.
#[must_use]
pub fn vectors(breakdown: &Breakdown) -> Vec<(VectorKind, String, Option<Vec3>)> {
    let first = breakdown.lights.first();
    let mut out = vec![
        (VectorKind::N, "n".to_owned(), first.and_then(|t| t.n)),
        (VectorKind::V, "v".to_owned(), first.and_then(|t| t.v)),
    ];
    let several = breakdown.lights.len() > 1;
    for (k, t) in breakdown.lights.iter().enumerate() {
        let index = if several { k.to_string() } else { String::new() };
        out.push((VectorKind::L, format!("l{index}"), t.l));
        out.push((VectorKind::R, format!("r{index}"), t.r));
        out.push((VectorKind::H, format!("h{index}"), t.h));
    }
    out
}

/// Which of the lecture's vectors a row or an arrow shows (each has one colour of the theme's
/// overlay palette, the same in the overlay and the inspector).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorKind {
    /// The normal n.
    N,
    /// Toward the viewer, v.
    V,
    /// Toward a light, l.
    L,
    /// The mirror reflection r of l.
    R,
    /// The halfway vector h.
    H,
}

/// A vector with 4 significant digits per component, or "undefined".
#[must_use]
pub fn vector_text(v: Option<Vec3>) -> String {
    v.map_or_else(
        || "undefined".to_owned(),
        |v| format!("({}, {}, {})", short(v.x), short(v.y), short(v.z)),
    )
}

/// The whole table: emission and global ambient, every light, and the sum with its 8-bit colour.
#[must_use]
pub fn table(
    lights: &[Light],
    material: &Material,
    global_ambient: Vec3,
    model: Model,
    convention: Convention,
    breakdown: &Breakdown,
) -> Vec<String> {
    let mut lines = Vec::new();
    let unlit = material.emission + material.ambient * global_ambient;
    let rgb = |v: Vec3| format!("({}, {}, {})", short(v.x), short(v.y), short(v.z));
    lines.push(format!("e + k_a A = {}", rgb(unlit)));
    for (k, (light, terms)) in lights.iter().zip(&breakdown.lights).enumerate() {
        lines.extend(light_lines(k, light, terms, material, model, convention));
    }
    let [r, g, b, _] = crate::render::to_rgba8(breakdown.color);
    lines.push(format!(
        "I = {} -> clamped {} -> 8-bit ({r}, {g}, {b})",
        rgb(breakdown.unclamped),
        rgb(breakdown.color)
    ));
    lines
}

#[cfg(test)]
mod tests {
    use super::{equation, halfway_line, plane_normal_lines, reflection_line, short, table};
    use crate::shading::{Convention, Light, LightKind, LightTerms, Lighting, Material, Model, Viewer, evaluate};
    use glam::Vec3;

    /// The table for one directional light toward `toward`, the eye along +z, the normal +z.
    fn table_for(toward: Vec3, model: Model, shininess: f32) -> Vec<String> {
        let lights = [Light {
            kind: LightKind::Directional(toward),
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            attenuation: Vec3::X,
        }];
        let lighting = Lighting {
            model,
            convention: Convention::Lecture,
            viewer: Viewer::Infinite(Vec3::Z),
            global_ambient: Vec3::ZERO,
            lights: &lights,
        };
        let material = Material {
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::splat(0.5),
            specular: Vec3::splat(0.8),
            emission: Vec3::ZERO,
            shininess,
            halfway_exponent: 4.0 * shininess,
        };
        let breakdown = evaluate(&lighting, &material, Vec3::ZERO, Vec3::Z);
        table(&lights, &material, Vec3::ZERO, model, Convention::Lecture, &breakdown)
    }

    #[test]
    fn the_table_substitutes_the_numbers_and_names_the_contract_case() {
        let lit = table_for(Vec3::new(0.0, 1.0, 1.0), Model::Phong, 2.0);
        // l·n = v·r = cos 45°: I_R = 0.1·0.2 + 1·(0.5·1·0.7071 + 0.8·1·0.7071^2).
        assert!(
            lit.iter()
                .any(|l| l.contains("R: 0.1·0.2 + 1·(0.5·1·0.7071 + 0.8·1·0.7071^2) = 0.02 + 0.3536 + 0.4 = 0.7736")),
            "{lit:#?}"
        );
        assert!(lit.iter().all(|l| !l.contains("contract")), "no special case: {lit:#?}");
        assert!(
            lit.last().is_some_and(|l| l.ends_with("8-bit (197, 197, 197)")),
            "{lit:#?}"
        );
        let behind = table_for(-Vec3::Z, Model::Phong, 2.0);
        assert!(
            behind.iter().any(|l| l.contains("light behind the surface")),
            "{behind:#?}"
        );
        let opposite = table_for(-Vec3::Z, Model::Blinn, 2.0);
        assert!(
            opposite.iter().any(|l| l.contains("light behind")),
            "l = -v is also behind here: {opposite:#?}"
        );
        let flat = table_for(Vec3::new(0.0, 1.0, 1.0), Model::Phong, 0.0);
        assert!(flat.iter().any(|l| l.contains("0^0 = 1")), "{flat:#?}");
    }

    #[test]
    fn the_equation_sums_each_channel_once_where_they_agree() {
        let lights = [Light {
            kind: LightKind::Directional(Vec3::new(0.0, 1.0, 1.0)),
            ambient: Vec3::splat(0.2),
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            attenuation: Vec3::X,
        }];
        let lighting = Lighting {
            model: Model::Phong,
            convention: Convention::Lecture,
            viewer: Viewer::Infinite(Vec3::Z),
            global_ambient: Vec3::ZERO,
            lights: &lights,
        };
        let mut material = Material {
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::splat(0.5),
            specular: Vec3::splat(0.8),
            emission: Vec3::ZERO,
            shininess: 2.0,
            halfway_exponent: 8.0,
        };
        let grey = evaluate(&lighting, &material, Vec3::ZERO, Vec3::Z);
        let lines = equation(&lights, &material, Vec3::ZERO, Model::Phong, Convention::Lecture, &grey);
        assert_eq!(
            lines[0],
            "I = e + k_a A + Σ [k_a I_a + f(d) (k_d I_d max(l·n, 0) + k_s I_s max(v·r, 0)^α)]"
        );
        assert_eq!(lines[1], "light 0: f(d) = 1, l·n = 0.7071, v·r = 0.7071");
        assert_eq!(
            lines[2],
            "  R = G = B: 0.1·0.2 + 1·(0.5·1·0.7071 + 0.8·1·0.7071^2) = 0.02 + 0.3536 + 0.4 = 0.7736"
        );
        assert_eq!(
            lines[3],
            "I = (0, 0, 0) + Σ = (0.7736, 0.7736, 0.7736) -> 8-bit (197, 197, 197)"
        );
        let opengl = equation(&lights, &material, Vec3::ZERO, Model::Phong, Convention::OpenGl, &grey);
        assert!(
            opengl[2].starts_with("  R = G = B: 1·(0.1·0.2 + 0.5·1·0.7071 + 0.8·1·0.7071^2) = "),
            "OpenGL puts f(d) on k_a I_a too: {opengl:#?}"
        );
        material.diffuse.x = 1.0;
        let red = evaluate(&lighting, &material, Vec3::ZERO, Vec3::Z);
        let lines = equation(&lights, &material, Vec3::ZERO, Model::Phong, Convention::Lecture, &red);
        assert!(lines[2].starts_with("  R: 0.1·0.2 + 1·(1·1·0.7071"), "{lines:#?}");
        assert!(lines[3].starts_with("  G: 0.1·0.2 + 1·(0.5·1·0.7071"), "{lines:#?}");
    }

    #[test]
    fn reflection_halfway_and_plane_normal_show_their_numbers() {
        let (n, l, v) = (Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::Z);
        let terms = LightTerms {
            l: Some(l),
            v: Some(v),
            n: Some(n),
            n_dot_l: Some(0.8),
            r: Some(2.0 * 0.8 * n - l),
            h: Some((l + v).normalize()),
            distance: None,
            attenuation: 1.0,
            v_dot_r: None,
            n_dot_h: None,
            ambient: Vec3::ZERO,
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
        };
        // r = 1.6·(0, 0, 1) − (0.6, 0, 0.8) = (−0.6, 0, 0.8); l + v = (0.6, 0, 1.8), |l + v| = 1.897.
        assert_eq!(
            reflection_line(&terms),
            "r = 2(l·n)n − l = 2·0.8·(0, 0, 1) − (0.6, 0, 0.8) = (-0.6, 0, 0.8)"
        );
        assert_eq!(
            halfway_line(&terms),
            "h = (l + v)/|l + v| = (0.6, 0, 1.8)/1.897 = (0.3162, 0, 0.9487)"
        );
        let opposite = LightTerms {
            l: Some(-v),
            v: Some(v),
            h: None,
            ..terms
        };
        assert!(
            halfway_line(&opposite).contains("l = −v"),
            "{}",
            halfway_line(&opposite)
        );
        // The floor's corners (−1, 0, −1), (1, 0, −1), (−1, 0, 1): (0, 0, 2) × (2, 0, 0) = (0, 4, 0).
        let lines = plane_normal_lines([
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(-1.0, 0.0, 1.0),
        ]);
        assert_eq!(
            lines[1],
            "n = (p2 − p0) × (p1 − p0)/|…| = (0, 0, 2) × (2, 0, 0)/|…| = (0, 4, 0)/4 = (0, 1, 0)"
        );
    }

    #[test]
    fn values_keep_four_significant_digits() {
        assert_eq!(short(0.741_352), "0.7414");
        assert_eq!(short(0.04), "0.04");
        assert_eq!(short(51.2), "51.2");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(1234.567), "1235");
        assert_eq!(short(0.0), "0");
    }
}
