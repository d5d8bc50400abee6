//! Named materials: the 24 of the OpenGL Red Book's teapots plate, and a few plain ones.
//!
//! Red Book figures from SGI's `teapots.c` (1993–2003), with GL_SHININESS = table value × 128;
//! that GL exponent is used here as α, and β defaults to 4α (see `MaterialSpec`).

use glam::Vec3;

use crate::shading::Material;

/// One preset: its name, k_a, k_d, k_s and α.
struct Preset {
    name: &'static str,
    ambient: [f32; 3],
    diffuse: [f32; 3],
    specular: [f32; 3],
    shininess: f32,
}

const fn preset(name: &'static str, ambient: [f32; 3], diffuse: [f32; 3], specular: [f32; 3], shine: f32) -> Preset {
    Preset {
        name,
        ambient,
        diffuse,
        specular,
        shininess: shine * 128.0,
    }
}

/// The teapots plate in its order: columns left to right, each column top to bottom.
const RED_BOOK: [Preset; 24] = [
    preset(
        "emerald",
        [0.0215, 0.1745, 0.0215],
        [0.07568, 0.61424, 0.07568],
        [0.633, 0.727811, 0.633],
        0.6,
    ),
    preset("jade", [0.135, 0.2225, 0.1575], [0.54, 0.89, 0.63], [0.316228; 3], 0.1),
    preset(
        "obsidian",
        [0.05375, 0.05, 0.06625],
        [0.18275, 0.17, 0.22525],
        [0.332741, 0.328634, 0.346435],
        0.3,
    ),
    preset(
        "pearl",
        [0.25, 0.20725, 0.20725],
        [1.0, 0.829, 0.829],
        [0.296648; 3],
        0.088,
    ),
    preset(
        "ruby",
        [0.1745, 0.01175, 0.01175],
        [0.61424, 0.04136, 0.04136],
        [0.727811, 0.626959, 0.626959],
        0.6,
    ),
    preset(
        "turquoise",
        [0.1, 0.18725, 0.1745],
        [0.396, 0.74151, 0.69102],
        [0.297254, 0.30829, 0.306678],
        0.1,
    ),
    preset(
        "brass",
        [0.329412, 0.223529, 0.027451],
        [0.780392, 0.568627, 0.113725],
        [0.992157, 0.941176, 0.807843],
        0.217_948_72,
    ),
    preset(
        "bronze",
        [0.2125, 0.1275, 0.054],
        [0.714, 0.4284, 0.18144],
        [0.393548, 0.271906, 0.166721],
        0.2,
    ),
    preset("chrome", [0.25; 3], [0.4; 3], [0.774597; 3], 0.6),
    preset(
        "copper",
        [0.19125, 0.0735, 0.0225],
        [0.7038, 0.27048, 0.0828],
        [0.256777, 0.137622, 0.086014],
        0.1,
    ),
    preset(
        "gold",
        [0.24725, 0.1995, 0.0745],
        [0.75164, 0.60648, 0.22648],
        [0.628281, 0.555802, 0.366065],
        0.4,
    ),
    preset("silver", [0.19225; 3], [0.50754; 3], [0.508273; 3], 0.4),
    preset("black_plastic", [0.0; 3], [0.01; 3], [0.5; 3], 0.25),
    preset(
        "cyan_plastic",
        [0.0, 0.1, 0.06],
        [0.0, 0.509_803_9, 0.509_803_9],
        [0.501_960_78; 3],
        0.25,
    ),
    preset("green_plastic", [0.0; 3], [0.1, 0.35, 0.1], [0.45, 0.55, 0.45], 0.25),
    preset("red_plastic", [0.0; 3], [0.5, 0.0, 0.0], [0.7, 0.6, 0.6], 0.25),
    preset("white_plastic", [0.0; 3], [0.55; 3], [0.7; 3], 0.25),
    preset("yellow_plastic", [0.0; 3], [0.5, 0.5, 0.0], [0.6, 0.6, 0.5], 0.25),
    preset("black_rubber", [0.02; 3], [0.01; 3], [0.4; 3], 0.078125),
    preset(
        "cyan_rubber",
        [0.0, 0.05, 0.05],
        [0.4, 0.5, 0.5],
        [0.04, 0.7, 0.7],
        0.078125,
    ),
    preset(
        "green_rubber",
        [0.0, 0.05, 0.0],
        [0.4, 0.5, 0.4],
        [0.04, 0.7, 0.04],
        0.078125,
    ),
    preset(
        "red_rubber",
        [0.05, 0.0, 0.0],
        [0.5, 0.4, 0.4],
        [0.7, 0.04, 0.04],
        0.078125,
    ),
    preset("white_rubber", [0.05; 3], [0.5; 3], [0.7; 3], 0.078125),
    preset(
        "yellow_rubber",
        [0.05, 0.05, 0.0],
        [0.5, 0.5, 0.4],
        [0.7, 0.7, 0.04],
        0.078125,
    ),
];

/// Plain materials for teaching: a white plastic, a matte grey, and Angel's WebGL sphere.
const PLAIN: [Preset; 3] = [
    Preset {
        name: "plain",
        ambient: [0.2; 3],
        diffuse: [0.8; 3],
        specular: [0.5; 3],
        shininess: 32.0,
    },
    Preset {
        name: "matte",
        ambient: [0.2; 3],
        diffuse: [0.8; 3],
        specular: [0.0; 3],
        shininess: 1.0,
    },
    Preset {
        name: "angel",
        ambient: [1.0, 0.0, 1.0],
        diffuse: [1.0, 0.8, 0.0],
        specular: [1.0; 3],
        shininess: 20.0,
    },
];

/// The preset a material starts from when it names none.
pub const DEFAULT_PRESET: &str = "plain";

fn all() -> impl Iterator<Item = &'static Preset> {
    PLAIN.iter().chain(RED_BOOK.iter())
}

/// Every preset name: the plain ones first, then the Red Book's in plate order.
pub fn preset_names() -> impl Iterator<Item = &'static str> {
    all().map(|p| p.name)
}

/// The Red Book plate's 24 names, columns left to right, each column top to bottom.
pub fn red_book_names() -> impl Iterator<Item = &'static str> {
    RED_BOOK.iter().map(|p| p.name)
}

/// The named material (β = 4α), or `None` for an unknown name.
#[must_use]
pub fn preset_material(name: &str) -> Option<Material> {
    all().find(|p| p.name == name).map(|p| Material {
        ambient: Vec3::from(p.ambient),
        diffuse: Vec3::from(p.diffuse),
        specular: Vec3::from(p.specular),
        emission: Vec3::ZERO,
        shininess: p.shininess,
        halfway_exponent: 4.0 * p.shininess,
    })
}
