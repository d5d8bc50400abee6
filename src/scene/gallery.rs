//! The failure gallery: one shipped scene per case where a method breaks, each with its
//! one-line explanation (the scene's first line, `# why: ...`).

use super::{Scene, parse};

/// The failure gallery: name, scene text (its first line is `# why: ...`).
pub const GALLERY: [(&str, &str); 9] = [
    (
        "Light behind the surface",
        include_str!("../../scenes/gallery/light-behind.toml"),
    ),
    ("l = −v", include_str!("../../scenes/gallery/opposite-light-view.toml")),
    ("Exponent 0", include_str!("../../scenes/gallery/exponent-zero.toml")),
    (
        "Exponent 10,000",
        include_str!("../../scenes/gallery/exponent-10000.toml"),
    ),
    (
        "Parametric normals at the poles",
        include_str!("../../scenes/gallery/parametric-poles.toml"),
    ),
    (
        "Teapot's collapsed patch points",
        include_str!("../../scenes/gallery/teapot-collapsed-points.toml"),
    ),
    (
        "Attenuation a = 0 near the light",
        include_str!("../../scenes/gallery/attenuation-a0.toml"),
    ),
    (
        "Gouraud at 8 bands, α = 200",
        include_str!("../../scenes/gallery/gouraud-8-alpha200.toml"),
    ),
    (
        "Non-uniform scale, plain matrix",
        include_str!("../../scenes/gallery/nonuniform-scale.toml"),
    ),
];

/// The one-line explanation of a gallery scene.
#[must_use]
pub fn explanation(text: &str) -> &str {
    text.lines()
        .next()
        .and_then(|l| l.strip_prefix("# why: "))
        .unwrap_or_default()
}

/// A gallery scene, parsed (the shipped texts are valid; a broken one reports why).
pub fn gallery_scene(index: usize) -> Result<Scene, String> {
    let (name, text) = GALLERY[index.min(GALLERY.len() - 1)];
    parse(text, name).map_err(|e| e.to_string())
}
