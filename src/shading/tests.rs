//! Hand-computed lecture examples, the stability contract case by case, and an f64 reference.

// The expected values are written out as computed by hand from the lecture formulas, so they
// keep their digits and are not replaced by library constants.
#![allow(clippy::approx_constant, clippy::excessive_precision)]

use super::*;
use glam::DVec3;
use proptest::prelude::*;

const EPS: f32 = 1e-6;

fn grey(x: f32) -> Vec3 {
    Vec3::splat(x)
}

/// k_a = 0.1, k_d = 0.5, k_s = 0.8 (grey), α = 2, β = 8.
fn plain_material() -> Material {
    Material {
        ambient: grey(0.1),
        diffuse: grey(0.5),
        specular: grey(0.8),
        emission: Vec3::ZERO,
        shininess: 2.0,
        halfway_exponent: 8.0,
    }
}

fn white_light(kind: LightKind) -> Light {
    Light {
        kind,
        ambient: grey(0.2),
        diffuse: grey(1.0),
        specular: grey(1.0),
        attenuation: Vec3::new(1.0, 0.0, 0.0),
    }
}

fn lighting(model: Model, lights: &[Light], viewer: Viewer) -> Lighting<'_> {
    Lighting {
        model,
        convention: Convention::Lecture,
        viewer,
        global_ambient: Vec3::ZERO,
        lights,
    }
}

fn assert_close(actual: Vec3, expected: f32, what: &str) {
    assert!(
        (actual - grey(expected)).abs().max_element() < EPS,
        "{what}: got {actual}, expected {expected} in every channel"
    );
}

/// n = (0,0,1) at the origin, a directional light at 45° in the xz plane, the eye on the normal.
/// n·l = cos 45° = 0.70710678; r = (−0.7071, 0, 0.7071), v·r = 0.70710678, (v·r)^2 = 0.5;
/// h = (sin 22.5°, 0, cos 22.5°), n·h = 0.92387953, (n·h)^8 = 0.53079004.
#[test]
fn lecture_example_45_degree_light_eye_on_normal() {
    let lights = [white_light(LightKind::Directional(Vec3::new(1.0, 0.0, 1.0)))];
    let eye = Viewer::Local(Vec3::new(0.0, 0.0, 5.0));
    let material = plain_material();

    let phong = evaluate(&lighting(Model::Phong, &lights, eye), &material, Vec3::ZERO, Vec3::Z);
    let t = &phong.lights[0];
    assert!((t.n_dot_l.expect("lit") - 0.707_106_78).abs() < EPS);
    assert!((t.v_dot_r.expect("lit") - 0.707_106_78).abs() < EPS);
    assert!((t.n_dot_h.expect("h defined") - 0.923_879_53).abs() < EPS);
    assert!((t.r.expect("lit") - Vec3::new(-0.707_106_78, 0.0, 0.707_106_78)).length() < EPS);
    assert_eq!(t.distance, None);
    assert_eq!(t.attenuation, 1.0);
    assert_close(phong.ambient, 0.02, "k_a I_a = 0.1 * 0.2");
    assert_close(phong.diffuse, 0.353_553_4, "k_d I_d l.n = 0.5 * 0.7071");
    assert_close(phong.specular, 0.4, "k_s I_s (v.r)^2 = 0.8 * 0.5");
    assert_close(phong.color, 0.773_553_4, "Phong total");

    let blinn = evaluate(&lighting(Model::Blinn, &lights, eye), &material, Vec3::ZERO, Vec3::Z);
    assert_close(blinn.specular, 0.424_632_03, "k_s I_s (n.h)^8 = 0.8 * 0.53079");
    assert_close(blinn.color, 0.798_185_4, "Blinn total");
}

/// The same geometry with a point light at (2, 0, 2): d = 2√2 and f(d) = 1/(1 + 0.5 d + 0.25 d²)
/// = 0.22654092. The lecture leaves k_a I_a alone; OpenGL attenuates it too.
#[test]
fn point_light_attenuation_lecture_and_opengl() {
    let mut light = white_light(LightKind::Point(Vec3::new(2.0, 0.0, 2.0)));
    light.attenuation = Vec3::new(1.0, 0.5, 0.25);
    let lights = [light];
    let mut scene = lighting(Model::Phong, &lights, Viewer::Infinite(Vec3::Z));
    let material = plain_material();

    let lecture = evaluate(&scene, &material, Vec3::ZERO, Vec3::Z);
    let t = &lecture.lights[0];
    assert!((t.distance.expect("point light") - 2.828_427_1).abs() < EPS);
    assert!((t.attenuation - 0.226_540_92).abs() < EPS);
    assert_close(lecture.ambient, 0.02, "lecture: ambient not attenuated");
    assert_close(lecture.diffuse, 0.080_094_31, "f(d) k_d I_d l.n");
    assert_close(lecture.specular, 0.090_616_37, "f(d) k_s I_s (v.r)^2");
    assert_close(lecture.color, 0.190_710_68, "lecture total");

    scene.convention = Convention::OpenGl;
    let opengl = evaluate(&scene, &material, Vec3::ZERO, Vec3::Z);
    assert_close(opengl.ambient, 0.004_530_82, "OpenGL: f(d) k_a I_a");
    assert_close(opengl.color, 0.175_241_5, "OpenGL total");
}

#[test]
fn emission_and_global_ambient_add_unlit() {
    let mut material = plain_material();
    material.emission = Vec3::new(0.1, 0.2, 0.3);
    let scene = Lighting {
        global_ambient: grey(0.5),
        ..lighting(Model::Blinn, &[], Viewer::Infinite(Vec3::Z))
    };
    let b = evaluate(&scene, &material, Vec3::ZERO, Vec3::Z);
    assert!((b.color - Vec3::new(0.15, 0.25, 0.35)).length() < EPS);
    assert!(b.lights.is_empty());
}

#[test]
fn clamps_final_colour_but_keeps_unclamped() {
    let mut light = white_light(LightKind::Directional(Vec3::Z));
    light.diffuse = grey(4.0);
    let lights = [light];
    let b = evaluate(
        &lighting(Model::Blinn, &lights, Viewer::Infinite(Vec3::Z)),
        &plain_material(),
        Vec3::ZERO,
        Vec3::Z,
    );
    assert_close(b.unclamped, 0.02 + 2.0 + 0.8, "unclamped sum");
    assert_close(b.color, 1.0, "clamped");
}

/// θL = 95°, θV = 80° on opposite azimuths (reference-facts §3): n·h = 0.991 and (n·h)^100 = 0.42
/// without the gate; with it, no diffuse and no specular, for both models.
#[test]
fn light_behind_surface_gives_no_diffuse_or_specular() {
    let (l95, v80) = (95f32.to_radians(), 80f32.to_radians());
    let lights = [white_light(LightKind::Directional(Vec3::new(
        l95.sin(),
        0.0,
        l95.cos(),
    )))];
    let viewer = Viewer::Infinite(Vec3::new(-v80.sin(), 0.0, v80.cos()));
    let mut material = plain_material();
    material.halfway_exponent = 100.0;
    material.shininess = 25.0;
    for model in [Model::Phong, Model::Blinn] {
        let b = evaluate(&lighting(model, &lights, viewer), &material, Vec3::ZERO, Vec3::Z);
        let t = &b.lights[0];
        assert!(t.n_dot_l.expect("defined") < 0.0);
        assert!(t.n_dot_h.expect("defined") > 0.99, "the leak the gate must stop");
        assert_eq!(t.diffuse, Vec3::ZERO, "{model:?}");
        assert_eq!(t.specular, Vec3::ZERO, "{model:?}");
        assert_close(b.color, 0.02, "ambient only");
    }
}

/// l = −v: h is undefined, n·h is taken as 0. n = z, l = (0.6, 0, 0.8), v = −l.
#[test]
fn opposite_light_and_view_take_n_dot_h_zero() {
    let l = Vec3::new(0.6, 0.0, 0.8);
    let lights = [white_light(LightKind::Directional(l))];
    let viewer = Viewer::Infinite(-l);
    let mut material = plain_material();
    let blinn = lighting(Model::Blinn, &lights, viewer);
    let b = evaluate(&blinn, &material, Vec3::ZERO, Vec3::Z);
    assert_eq!(b.lights[0].h, None);
    assert_eq!(b.lights[0].specular, Vec3::ZERO, "β > 0: specular 0");
    assert_close(b.diffuse, 0.4, "diffuse still k_d I_d l.n = 0.5 * 0.8");

    material.halfway_exponent = 0.0;
    let b = evaluate(&blinn, &material, Vec3::ZERO, Vec3::Z);
    assert_close(b.specular, 0.8, "β = 0: 0^0 = 1, specular k_s I_s");

    // Phong's r is defined: r = (−0.6, 0, 0.8), v·r = 0.36 − 0.64 = −0.28, so specular 0.
    let b = evaluate(
        &lighting(Model::Phong, &lights, viewer),
        &plain_material(),
        Vec3::ZERO,
        Vec3::Z,
    );
    assert!((b.lights[0].v_dot_r.expect("defined") + 0.28).abs() < EPS);
    assert_eq!(b.specular, Vec3::ZERO);
}

#[test]
fn zero_exponent_with_zero_base_is_one_where_lit() {
    assert_eq!(specular_power(0.0, 0.0), 1.0);
    assert_eq!(specular_power(-0.5, 0.0), 1.0);
    assert_eq!(specular_power(0.0, 3.0), 0.0);
    assert_eq!(specular_power(-0.5, 3.0), 0.0, "a negative base never reaches powf");
    assert_eq!(specular_power(1.000_001, 10_000.0), 1.0, "cosines clamp to 1");
    // Phong with α = 0 where v·r < 0: max(v·r, 0)^0 = 0^0 = 1.
    let lights = [white_light(LightKind::Directional(Vec3::new(1.0, 0.0, 1.0)))];
    let mut material = plain_material();
    material.shininess = 0.0;
    let viewer = Viewer::Infinite(Vec3::new(1.0, 0.0, 0.2));
    let b = evaluate(&lighting(Model::Phong, &lights, viewer), &material, Vec3::ZERO, Vec3::Z);
    assert!(b.lights[0].v_dot_r.expect("defined") < 0.0);
    assert_close(b.specular, 0.8, "0^0 = 1");
}

#[test]
fn zero_length_vectors_leave_ambient_only() {
    let point = Vec3::new(1.0, 2.0, 3.0);
    let on_point = [white_light(LightKind::Point(point))];
    let far = [white_light(LightKind::Point(Vec3::new(1.0, 2.0, 10.0)))];
    let cases = [
        (
            "light at the point",
            lighting(Model::Blinn, &on_point, Viewer::Local(Vec3::splat(9.0))),
            Vec3::Z,
        ),
        (
            "eye at the point",
            lighting(Model::Phong, &far, Viewer::Local(point)),
            Vec3::Z,
        ),
        (
            "zero normal",
            lighting(Model::Blinn, &far, Viewer::Local(Vec3::splat(9.0))),
            Vec3::ZERO,
        ),
    ];
    for (what, scene, normal) in cases {
        let b = evaluate(&scene, &plain_material(), point, normal);
        assert_close(b.color, 0.02, what);
        assert_eq!(b.lights[0].diffuse, Vec3::ZERO, "{what}");
        assert!(b.lights[0].r.is_none() && b.lights[0].h.is_none(), "{what}");
    }
}

#[test]
fn attenuation_stays_finite() {
    assert_eq!(attenuation(Vec3::ZERO, 0.0), MAX_ATTENUATION);
    assert_eq!(attenuation(Vec3::new(0.0, 0.0, 1.0), 0.0), MAX_ATTENUATION);
    assert_eq!(attenuation(Vec3::new(0.0, 0.0, 1.0), f32::INFINITY), 0.0);
    assert!((attenuation(Vec3::new(0.0, 0.0, 1.0), 2.0) - 0.25).abs() < EPS);
    assert_eq!(attenuation(Vec3::new(1.0, 1.0, 1.0), f32::NAN), 0.0);
}

#[test]
fn exponents_up_to_ten_thousand_are_finite() {
    let lights = [white_light(LightKind::Directional(Vec3::new(0.3, 0.1, 1.0)))];
    for exponent in [0.0, 1e-6, 0.5, 1.0, 128.0, 1000.0, 10_000.0, 1e6] {
        let mut material = plain_material();
        material.shininess = exponent;
        material.halfway_exponent = exponent;
        for model in [Model::Phong, Model::Blinn] {
            let b = evaluate(
                &lighting(model, &lights, Viewer::Infinite(Vec3::Z)),
                &material,
                Vec3::ZERO,
                Vec3::Z,
            );
            assert!(b.unclamped.is_finite(), "{model:?} exponent {exponent}");
            assert!(b.specular.min_element() >= 0.0);
        }
    }
}

/// An independent f64 evaluation of the same model, for the precision comparison.
fn reference_f64(lighting: &Lighting<'_>, m: &Material, p: Vec3, n: Vec3) -> DVec3 {
    let (p, n) = (p.as_dvec3(), n.as_dvec3());
    let mut sum = (m.emission + m.ambient * lighting.global_ambient).as_dvec3();
    for light in lighting.lights {
        let (l, f) = match light.kind {
            LightKind::Directional(dir) => (dir.as_dvec3().try_normalize(), 1.0),
            LightKind::Point(pos) => {
                let to = pos.as_dvec3() - p;
                let d = to.length();
                let abc = light.attenuation.as_dvec3();
                let denom = abc.x + abc.y * d + abc.z * d * d;
                (to.try_normalize(), 1.0 / denom.max(1.0 / f64::from(MAX_ATTENUATION)))
            }
        };
        let v = match lighting.viewer {
            Viewer::Local(eye) => (eye.as_dvec3() - p).try_normalize(),
            Viewer::Infinite(dir) => dir.as_dvec3().try_normalize(),
        };
        let ambient = (m.ambient * light.ambient).as_dvec3();
        sum += if lighting.convention == Convention::OpenGl {
            ambient * f
        } else {
            ambient
        };
        let (Some(l), Some(v), Some(n)) = (l, v, n.try_normalize()) else {
            continue;
        };
        let n_dot_l = l.dot(n);
        if n_dot_l <= 0.0 {
            continue;
        }
        let (cosine, exponent) = match lighting.model {
            Model::Phong => (v.dot(2.0 * n_dot_l * n - l), f64::from(m.shininess)),
            Model::Blinn => (
                (l + v).try_normalize().map_or(0.0, |h| n.dot(h)),
                f64::from(m.halfway_exponent),
            ),
        };
        let s = if exponent == 0.0 {
            1.0
        } else {
            cosine.clamp(0.0, 1.0).powf(exponent)
        };
        sum += f * ((m.diffuse * light.diffuse).as_dvec3() * n_dot_l + (m.specular * light.specular).as_dvec3() * s);
    }
    sum
}

/// A float spread over many magnitudes: sign × 10^[−20, 20] × [1, 10), or an exact zero.
fn wide() -> impl Strategy<Value = f32> {
    prop_oneof![
        9 => (-20i32..20, 1.0f32..10.0, any::<bool>())
            .prop_map(|(e, m, neg)| if neg { -m } else { m } * 10f32.powi(e)),
        1 => Just(0.0f32),
    ]
}

fn wide_vec() -> impl Strategy<Value = Vec3> {
    (wide(), wide(), wide()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A vector of generic direction and any magnitude: 10^[−20, 20] × a point in [−1, 1]³.
fn scaled_vec() -> impl Strategy<Value = Vec3> {
    (-20i32..20, -1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(e, x, y, z)| Vec3::new(x, y, z) * 10f32.powi(e))
}

fn unit_range_vec(max: f32) -> impl Strategy<Value = Vec3> {
    (0.0..=max, 0.0..=max, 0.0..=max).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

prop_compose! {
    fn any_light()(position in wide_vec(), directional in any::<bool>(), ambient in unit_range_vec(10.0),
                   diffuse in unit_range_vec(10.0), specular in unit_range_vec(10.0),
                   attenuation in unit_range_vec(10.0)) -> Light {
        let kind = if directional { LightKind::Directional(position) } else { LightKind::Point(position) };
        Light { kind, ambient, diffuse, specular, attenuation }
    }
}

prop_compose! {
    fn any_material()(ambient in unit_range_vec(1.0), diffuse in unit_range_vec(1.0), specular in unit_range_vec(1.0),
                      emission in unit_range_vec(1.0), shininess in 0.0f32..10_000.0, beta in 0.0f32..10_000.0) -> Material {
        Material { ambient, diffuse, specular, emission, shininess, halfway_exponent: beta }
    }
}

fn any_model() -> impl Strategy<Value = (Model, Convention)> {
    (any::<bool>(), any::<bool>()).prop_map(|(p, g)| {
        (
            if p { Model::Phong } else { Model::Blinn },
            if g { Convention::OpenGl } else { Convention::Lecture },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn every_finite_input_gives_finite_output(
        lights in proptest::collection::vec(any_light(), 0..4), material in any_material(),
        (model, convention) in any_model(), eye in wide_vec(), local in any::<bool>(),
        point in wide_vec(), normal in wide_vec(),
    ) {
        let viewer = if local { Viewer::Local(eye) } else { Viewer::Infinite(eye) };
        let scene = Lighting { model, convention, viewer, global_ambient: Vec3::splat(0.2), lights: &lights };
        let b = evaluate(&scene, &material, point, normal);
        prop_assert!(b.unclamped.is_finite() && b.color.is_finite());
        prop_assert!(b.color.min_element() >= 0.0 && b.color.max_element() <= 1.0);
        prop_assert!((shade(&scene, &material, point, normal) - b.unclamped).abs().max_element()
            <= 1e-5 * b.unclamped.abs().max_element().max(1.0));
    }

    /// f32 against f64 where the result is not on a knife edge (|n·l| and the cosine of the
    /// specular lobe away from 0, exponents up to 1000): relative difference below 1e-3.
    #[test]
    fn f32_matches_f64_reference(
        lights in proptest::collection::vec(any_light(), 1..4), mut material in any_material(),
        (model, convention) in any_model(), eye in scaled_vec(), point in scaled_vec(), normal in scaled_vec(),
    ) {
        material.shininess = material.shininess.min(1000.0);
        material.halfway_exponent = material.halfway_exponent.min(1000.0);
        let scene = Lighting { model, convention, viewer: Viewer::Local(eye), global_ambient: Vec3::splat(0.2), lights: &lights };
        let b = evaluate(&scene, &material, point, normal);
        let knife_edge = b.lights.iter().any(|t| {
            t.n_dot_l.is_some_and(|x| x.abs() < 1e-3)
                || t.v_dot_r.is_some_and(|x| x.abs() < 1e-3)
                || t.n_dot_h.is_some_and(|x| x.abs() < 1e-3)
                || t.h.is_none() && t.n_dot_l.is_some()
                || t.distance.is_some_and(|d| !(1e-30..=1e30).contains(&d))
        });
        prop_assume!(!knife_edge);
        let reference = reference_f64(&scene, &material, point, normal);
        let err = (b.unclamped.as_dvec3() - reference).abs().max_element();
        prop_assert!(err <= 1e-3 * reference.abs().max_element().max(1.0), "f32 {} f64 {}", b.unclamped, reference);
    }
}
