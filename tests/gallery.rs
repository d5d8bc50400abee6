//! The failure gallery: each shipped case gives finite output, its documented value, and the
//! same pixels on the GPU as on the CPU.

use std::path::Path;

use glam::Vec3;
use shading_explorer::analysis::{ground_truth, measure};
use shading_explorer::geometry::NormalMethod;
use shading_explorer::render::cpu::{FrameBuffer, SphereMode, render};
use shading_explorer::render::gpu::Offscreen;
use shading_explorer::render::to_rgba8;
use shading_explorer::scene::{self, NormalMatrix, Scene, ShadingFrequency};
use shading_explorer::shading::{attenuation, evaluate};

const SIZE: (u32, u32) = (160, 120);

fn gallery(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/gallery")
        .join(format!("{name}.toml"));
    scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn cpu(scene: &Scene) -> FrameBuffer {
    render(scene, SIZE.0, SIZE.1, SphereMode::Tessellated)
}

const NAMES: [&str; 9] = [
    "light-behind",
    "opposite-light-view",
    "exponent-zero",
    "exponent-10000",
    "parametric-poles",
    "teapot-collapsed-points",
    "attenuation-a0",
    "gouraud-8-alpha200",
    "nonuniform-scale",
];

#[test]
fn every_case_of_the_apps_list_has_a_one_line_explanation_and_a_file() {
    assert_eq!(
        scene::GALLERY.len(),
        NAMES.len(),
        "every shipped case is in the app's list"
    );
    for (name, text) in scene::GALLERY {
        let why = scene::explanation(text);
        assert!(why.len() > 40, "{name}: {why}");
        assert!(
            NAMES.iter().any(|file| std::fs::read_to_string(
                Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/gallery/{file}.toml"))
            )
            .is_ok_and(|t| t == text)),
            "{name} is a shipped file"
        );
    }
}

#[test]
fn every_case_renders_the_same_on_gpu_and_cpu() {
    let Some(mut gpu) = shading_explorer::render::gpu::or_skip(Offscreen::new()) else {
        return;
    };
    for (k, (name, _)) in scene::GALLERY.iter().enumerate() {
        let scene = scene::gallery_scene(k).expect("shipped cases are valid");
        let frame = cpu(&scene);
        let image = gpu.render(&scene, SIZE.0, SIZE.1).expect("GPU render");
        // Every pixel within 1/255 but on a silhouette, where coverage may differ: a GPU that
        // drew no highlight fails here.
        for (i, p) in frame.pixels.iter().enumerate() {
            let g = &image.as_raw()[4 * i..4 * i + 3];
            let d = (0..3).map(|c| p[c].abs_diff(g[c])).max().unwrap_or(0);
            assert!(
                d <= 1
                    || shading_explorer::analysis::error::on_silhouette(
                        &frame,
                        i as u32 % SIZE.0,
                        i as u32 / SIZE.0,
                        shading_explorer::analysis::error::DEPTH_STEP,
                    ),
                "{name}: pixel ({}, {}) off by {d}/255 inside an object",
                i as u32 % SIZE.0,
                i as u32 / SIZE.0
            );
        }
    }
}

fn centre_pixel(frame: &FrameBuffer) -> [u8; 4] {
    frame.pixel(SIZE.0 / 2, SIZE.1 / 2)
}

#[test]
fn light_behind_leaves_only_ambient_facing_the_eye() {
    let scene = gallery("light-behind");
    let material = scene.objects[0].material();
    let ambient_only = to_rgba8(material.ambient * scene.lights[0].ambient);
    assert_eq!(
        centre_pixel(&cpu(&scene)),
        ambient_only,
        "n = z faces away from the light"
    );
}

#[test]
fn opposite_light_and_view_give_ambient_only_and_no_nan() {
    let scene = gallery("opposite-light-view");
    let lights = scene.lights();
    let b = evaluate(
        &scene.lighting(&lights),
        &scene.objects[0].material(),
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, -1.0),
    );
    assert!(b.lights[0].h.is_none() && b.specular == Vec3::ZERO && b.unclamped.is_finite());
    let frame = cpu(&scene);
    let ambient = to_rgba8(scene.objects[0].material().ambient * scene.lights[0].ambient);
    let drawn: Vec<&[u8; 4]> = frame
        .pixels
        .iter()
        .zip(&frame.objects)
        .filter(|(_, o)| **o != FrameBuffer::BACKGROUND)
        .map(|(p, _)| p)
        .collect();
    assert!(drawn.len() > 1000);
    assert!(
        drawn.iter().all(|p| (0..3).all(|k| p[k] <= ambient[k] + 1)),
        "only ambient reaches the eye"
    );
}

#[test]
fn exponent_zero_gives_full_specular_where_lit() {
    let scene = gallery("exponent-zero");
    let lights = scene.lights();
    let lit = evaluate(
        &scene.lighting(&lights),
        &scene.objects[0].material(),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::Z,
    );
    assert!(
        (lit.specular - Vec3::splat(0.4)).abs().max_element() < 1e-6,
        "0^0 = 1: {}",
        lit.specular
    );
    let unlit = evaluate(
        &scene.lighting(&lights),
        &scene.objects[0].material(),
        Vec3::new(0.0, 0.0, -1.0),
        -Vec3::Z,
    );
    assert_eq!(unlit.specular, Vec3::ZERO, "not lit, no specular");
}

#[test]
fn exponent_ten_thousand_is_a_finite_pinpoint() {
    let scene = gallery("exponent-10000");
    let frame = cpu(&scene);
    let bright = frame.pixels.iter().filter(|p| p[1] > 150).count();
    assert!(bright < 20, "{bright} highlight pixels");
    let mut wide = scene.clone();
    wide.objects[0].material.shininess = Some(50.0);
    assert!(cpu(&wide).pixels.iter().filter(|p| p[1] > 150).count() > 5 * bright.max(1));
}

#[test]
fn parametric_poles_match_gradient_normals() {
    let scene = gallery("parametric-poles");
    let mut gradient = scene.clone();
    gradient.objects[0].normals = NormalMethod::Gradient;
    let (a, b) = (cpu(&scene), cpu(&gradient));
    let worst = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(p, q)| (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap_or(0))
        .max()
        .unwrap_or(0);
    assert!(worst <= 1, "pole limit normal = gradient normal: worst {worst}");
}

#[test]
fn teapot_lid_top_is_lit_like_the_patches() {
    let scene = gallery("teapot-collapsed-points");
    let frame = cpu(&scene);
    let truth = ground_truth(&scene, SIZE.0, SIZE.1);
    let mesh = shading_explorer::geometry::teapot(6);
    let top = mesh
        .positions
        .iter()
        .copied()
        .fold(Vec3::splat(f32::NEG_INFINITY), |a, p| if p.y > a.y { p } else { a });
    let view = shading_explorer::render::View::new(&scene, SIZE.0, SIZE.1);
    let clip = view.clip(scene.objects[0].transform().world_from_object().transform_point3(top));
    let x = ((clip.x / clip.w + 1.0) * 0.5 * SIZE.0 as f32) as u32;
    let y = ((1.0 - clip.y / clip.w) * 0.5 * SIZE.1 as f32) as u32;
    let (a, b) = (frame.pixel(x, y + 1), truth.pixel(x, y + 1));
    assert!(a[0] > 60, "the lid top is lit, not a black NaN spot: {a:?}");
    assert!(
        (0..3).all(|k| a[k].abs_diff(b[k]) <= 8),
        "lid top {a:?} vs patches {b:?}"
    );
}

#[test]
fn attenuation_with_a_zero_saturates_but_stays_finite() {
    let scene = gallery("attenuation-a0");
    assert!(attenuation(scene.lights[0].attenuation, 0.0).is_finite());
    let frame = cpu(&scene);
    assert!(
        frame.pixels.iter().any(|p| p[0] == 255),
        "the spot under the light saturates"
    );
    let lights = scene.lights();
    let b = evaluate(
        &scene.lighting(&lights),
        &scene.objects[0].material(),
        scene.lights[0].position.expect("point"),
        Vec3::Z,
    );
    assert!(b.unclamped.is_finite());
}

#[test]
fn gouraud_at_eight_bands_loses_the_highlight() {
    let scene = gallery("gouraud-8-alpha200");
    let truth = ground_truth(&scene, SIZE.0, SIZE.1);
    let vertex = measure(&cpu(&scene), &truth);
    let fragment = measure(
        &cpu(&Scene {
            shading: ShadingFrequency::Fragment,
            ..scene.clone()
        }),
        &truth,
    );
    assert!(vertex.peak > 40.0, "per-vertex peak error {} steps", vertex.peak);
    assert!(
        fragment.peak < vertex.peak / 4.0,
        "per-fragment recovers it: {}",
        fragment.peak
    );
}

#[test]
fn plain_normal_matrix_is_wrong_under_nonuniform_scale() {
    let scene = gallery("nonuniform-scale");
    assert_eq!(scene.objects[1].normal_matrix, NormalMatrix::Plain);
    let mut right = scene.clone();
    right.objects[1].normal_matrix = NormalMatrix::InverseTranspose;
    let (wrong, fixed) = (cpu(&scene), cpu(&right));
    let differ = |object: u32| {
        (0..SIZE.0)
            .flat_map(|x| (0..SIZE.1).map(move |y| (x, y)))
            .filter(|&(x, y)| fixed.objects[(y * SIZE.0 + x) as usize] == object)
            .filter(|&(x, y)| (0..3).any(|k| wrong.pixel(x, y)[k].abs_diff(fixed.pixel(x, y)[k]) > 10))
            .count()
    };
    assert_eq!(differ(0), 0, "the left ellipsoid is the same");
    assert!(differ(1) > 300, "the right one is visibly wrong");
}
