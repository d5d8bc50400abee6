//! What the app draws over the view: arrows, labels, markers, legends and the caption. Every
//! mark takes its colours from the theme's [`Palette`] and lies on a plate of the theme's
//! window colour (a halo under a line, a box under text), so the picture behind it, a dark
//! background or a white highlight, never decides whether it can be read: each ink has a
//! contrast of at least 4.5:1 with its plate (WCAG 2's AA level for text).

use egui::{Color32, Pos2, Vec2};

use super::inspector::{VectorKind, short};
use crate::scene::{Scene, ShadingFrequency};
use crate::shading::Model;

/// Points of plate around a line, each side.
const HALO: f32 = 1.5;

/// Points of plate around a label's text.
const LABEL_PADDING: f32 = 3.0;

/// The overlay's colours for one theme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    /// What every mark is drawn on: the theme's window colour.
    pub plate: Color32,
    /// Text and neutral marks.
    pub ink: Color32,
    /// The lecture's vectors n, v, l, r and h.
    pub n: Color32,
    /// v, toward the eye.
    pub v: Color32,
    /// l, toward the light.
    pub l: Color32,
    /// r, the reflection of l.
    pub r: Color32,
    /// h, the halfway vector.
    pub h: Color32,
    /// Degenerate points and warnings.
    pub flag: Color32,
    /// What the raw formula gives at a degenerate point.
    pub raw: Color32,
    /// The hedgehog's quill colours: exact, half the scale off, and off by the full scale.
    pub scale: [Color32; 3],
}

impl Palette {
    /// The palette of the theme `visuals` belong to.
    #[must_use]
    pub fn of(visuals: &egui::Visuals) -> Self {
        let plate = visuals.window_fill;
        if visuals.dark_mode {
            Self {
                plate,
                ink: Color32::from_gray(240),
                n: Color32::WHITE,
                v: Color32::from_rgb(90, 220, 255),
                l: Color32::from_rgb(255, 220, 60),
                r: Color32::from_rgb(255, 120, 220),
                h: Color32::from_rgb(110, 240, 110),
                flag: Color32::from_rgb(255, 150, 40),
                raw: Color32::from_rgb(255, 80, 255),
                scale: [
                    Color32::from_rgb(60, 230, 60),
                    Color32::from_rgb(245, 230, 60),
                    Color32::from_rgb(255, 70, 60),
                ],
            }
        } else {
            Self {
                plate,
                ink: Color32::from_gray(20),
                n: Color32::BLACK,
                v: Color32::from_rgb(0, 90, 170),
                l: Color32::from_rgb(150, 80, 0),
                r: Color32::from_rgb(170, 0, 130),
                h: Color32::from_rgb(0, 120, 0),
                flag: Color32::from_rgb(170, 60, 0),
                raw: Color32::from_rgb(130, 0, 170),
                scale: [
                    Color32::from_rgb(0, 120, 0),
                    Color32::from_rgb(125, 100, 0),
                    Color32::from_rgb(200, 0, 0),
                ],
            }
        }
    }

    /// The palette of the theme `ctx` shows now.
    #[must_use]
    pub fn current(ctx: &egui::Context) -> Self {
        Self::of(&ctx.global_style().visuals)
    }

    /// The colour of one of the lecture's vectors.
    #[must_use]
    pub fn vector(&self, kind: VectorKind) -> Color32 {
        match kind {
            VectorKind::N => self.n,
            VectorKind::V => self.v,
            VectorKind::L => self.l,
            VectorKind::R => self.r,
            VectorKind::H => self.h,
        }
    }

    /// The quill colour at `t` of the error scale (0 exact, 1 the full scale and beyond),
    /// blended between the scale's three colours.
    #[must_use]
    pub fn on_scale(&self, t: f32) -> Color32 {
        let t = t.clamp(0.0, 1.0);
        let (from, to, s) = if t < 0.5 {
            (self.scale[0], self.scale[1], 2.0 * t)
        } else {
            (self.scale[1], self.scale[2], 2.0 * t - 1.0)
        };
        let mix = |a: u8, b: u8| (f32::from(a) + s * (f32::from(b) - f32::from(a))).round() as u8;
        Color32::from_rgb(mix(from.r(), to.r()), mix(from.g(), to.g()), mix(from.b(), to.b()))
    }
}

/// A line of `width` points in `color` on a halo of the plate.
pub fn line(painter: &egui::Painter, palette: &Palette, points: [Pos2; 2], width: f32, color: Color32) {
    painter.line_segment(points, egui::Stroke::new(width + 2.0 * HALO, palette.plate));
    painter.line_segment(points, egui::Stroke::new(width, color));
}

/// An arrow from `from` to `to`, its shaft `width` points wide and its head a filled
/// triangle, on a halo of the plate.
pub fn arrow(painter: &egui::Painter, palette: &Palette, from: Pos2, to: Pos2, width: f32, color: Color32) {
    let along = to - from;
    let length = along.length();
    if length < f32::EPSILON {
        return;
    }
    let unit = along / length;
    let head = (4.0 * width).min(0.6 * length);
    let base = to - head * unit;
    let side = 0.5 * head * unit.rot90();
    let triangle = |grow: f32| {
        let (grow_along, grow_side) = (grow * unit, grow * unit.rot90());
        vec![
            to + 2.0 * grow_along,
            base + side + grow_side - grow_along,
            base - side - grow_side - grow_along,
        ]
    };
    painter.line_segment([from, base], egui::Stroke::new(width + 2.0 * HALO, palette.plate));
    painter.add(egui::Shape::convex_polygon(
        triangle(HALO),
        palette.plate,
        egui::Stroke::NONE,
    ));
    painter.line_segment([from, base], egui::Stroke::new(width, color));
    painter.add(egui::Shape::convex_polygon(triangle(0.0), color, egui::Stroke::NONE));
}

/// A ring of `radius` points, its line `width` wide, on a halo of the plate.
pub fn ring(painter: &egui::Painter, palette: &Palette, center: Pos2, radius: f32, width: f32, color: Color32) {
    painter.circle_stroke(center, radius, egui::Stroke::new(width + 2.0 * HALO, palette.plate));
    painter.circle_stroke(center, radius, egui::Stroke::new(width, color));
}

/// `text` at `size` points in `color` on a box of the plate, placed at `at` by `align`;
/// returns the box.
pub fn label(
    painter: &egui::Painter,
    palette: &Palette,
    at: Pos2,
    align: egui::Align2,
    text: impl ToString,
    size: f32,
    color: Color32,
) -> egui::Rect {
    let galley = painter.layout_no_wrap(text.to_string(), egui::FontId::proportional(size), color);
    let rect = align.anchor_size(at, galley.size());
    let plate = rect.expand(LABEL_PADDING);
    painter.rect_filled(plate, 3.0, palette.plate);
    painter.galley(rect.min, galley, color);
    plate
}

/// Where a label beside the tip of an arrow pointing along `direction` goes: past the tip, on
/// the side it points to, so the text never lies on the shaft.
#[must_use]
pub fn beyond_tip(tip: Pos2, direction: Vec2) -> (Pos2, egui::Align2) {
    let unit = direction.normalized();
    let horizontal = if unit.x >= 0.0 {
        egui::Align::Min
    } else {
        egui::Align::Max
    };
    let vertical = if unit.y >= 0.0 {
        egui::Align::Min
    } else {
        egui::Align::Max
    };
    (tip + 6.0 * unit, egui::Align2([horizontal, vertical]))
}

/// What is on show, for the caption under the view: the model and the selected object's
/// exponent, the shading frequency, the terms switched off and the exposure when it is not 1,
/// e.g. "Phong · α = 32 · per fragment · specular off · exposure 8×".
#[must_use]
pub fn caption(scene: &Scene, selected: usize) -> String {
    let material = (selected < scene.objects.len()).then(|| scene.material(selected));
    let mut parts = vec![match scene.model {
        Model::Phong => "Phong".to_owned(),
        Model::Blinn => "Blinn (modified Phong)".to_owned(),
    }];
    if let Some(m) = material {
        parts.push(match scene.model {
            Model::Phong => format!("α = {}", short(m.shininess)),
            Model::Blinn => format!("β = {}", short(m.halfway_exponent)),
        });
    }
    parts.push(
        match scene.shading {
            ShadingFrequency::Fragment => "per fragment",
            ShadingFrequency::Vertex => "per vertex (Gouraud)",
            ShadingFrequency::Normals => "normals as colour",
        }
        .to_owned(),
    );
    let terms = &scene.terms;
    let switched = [
        (terms.ambient, "ambient"),
        (terms.diffuse, "diffuse"),
        (terms.specular, "specular"),
        (terms.emission, "emission"),
    ];
    parts.extend(
        switched
            .iter()
            .filter(|(on, _)| !on)
            .map(|(_, name)| format!("{name} off")),
    );
    if scene.exposure != 1.0 {
        parts.push(format!("exposure {}×", short(scene.exposure)));
    }
    parts.join(" · ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The least contrast ratio of an ink with the plate it is drawn on.
    const MIN_CONTRAST: f32 = 4.5;

    /// The contrast ratio of two opaque colours, (L1 + 0.05) / (L2 + 0.05) of their relative
    /// luminances (WCAG 2), from 1 (the same) to 21 (black on white).
    fn contrast(a: Color32, b: Color32) -> f32 {
        let (la, lb) = (luminance(a), luminance(b));
        (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
    }

    /// Relative luminance of an sRGB colour (WCAG 2).
    fn luminance(c: Color32) -> f32 {
        let linear = |v: u8| {
            let s = f32::from(v) / 255.0;
            if s <= 0.040_45 {
                s / 12.92
            } else {
                ((s + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * linear(c.r()) + 0.7152 * linear(c.g()) + 0.0722 * linear(c.b())
    }

    /// Every ink that is drawn on the plate, named (for the contrast test).
    fn inks(palette: &Palette) -> Vec<(&'static str, Color32)> {
        let mut inks = vec![
            ("ink", palette.ink),
            ("n", palette.n),
            ("v", palette.v),
            ("l", palette.l),
            ("r", palette.r),
            ("h", palette.h),
            ("flag", palette.flag),
            ("raw", palette.raw),
        ];
        inks.extend((0..=20).map(|k| ("scale", palette.on_scale(k as f32 / 20.0))));
        inks
    }

    #[test]
    fn the_caption_says_the_model_exponent_frequency_terms_off_and_exposure() {
        let mut scene = Scene {
            model: Model::Phong,
            exposure: 8.0,
            ..Scene::default()
        };
        scene.objects[0].material.shininess = Some(32.0);
        scene.terms.specular = false;
        assert_eq!(
            caption(&scene, 0),
            "Phong · α = 32 · per fragment · specular off · exposure 8×"
        );
        scene.model = Model::Blinn;
        scene.objects[0].material.halfway_exponent = Some(128.0);
        scene.shading = ShadingFrequency::Vertex;
        scene.terms = crate::scene::Terms::default();
        scene.exposure = 1.0;
        assert_eq!(
            caption(&scene, 0),
            "Blinn (modified Phong) · β = 128 · per vertex (Gouraud)"
        );
        assert_eq!(
            caption(&scene, 7),
            "Blinn (modified Phong) · per vertex (Gouraud)",
            "no object selected: no exponent"
        );
    }

    #[test]
    fn contrast_is_one_for_equal_colours_and_twenty_one_for_black_on_white() {
        assert!((contrast(Color32::WHITE, Color32::WHITE) - 1.0).abs() < 1e-6);
        assert!((contrast(Color32::BLACK, Color32::WHITE) - 21.0).abs() < 1e-3);
        assert!((contrast(Color32::WHITE, Color32::BLACK) - 21.0).abs() < 1e-3);
        // sRGB 119 is the grey with 4.5:1 on white (WCAG's worked example: #777 gives 4.48).
        let grey = contrast(Color32::from_gray(119), Color32::WHITE);
        assert!((grey - 4.48).abs() < 0.01, "{grey}");
    }

    #[test]
    fn every_ink_reads_on_its_plate_in_both_themes() {
        for visuals in [egui::Visuals::dark(), egui::Visuals::light()] {
            let palette = Palette::of(&visuals);
            assert_eq!(palette.plate, visuals.window_fill);
            for (name, ink) in inks(&palette) {
                let ratio = contrast(ink, palette.plate);
                assert!(
                    ratio >= MIN_CONTRAST,
                    "{name} {ink:?} on {:?} ({} theme): {ratio:.2}",
                    palette.plate,
                    if visuals.dark_mode { "dark" } else { "light" }
                );
            }
        }
    }

    #[test]
    fn a_label_past_the_tip_extends_away_from_the_shaft() {
        let tip = Pos2::new(100.0, 100.0);
        let (at, align) = beyond_tip(tip, Vec2::new(3.0, -4.0));
        assert!((at - Pos2::new(103.6, 95.2)).length() < 1e-4, "{at:?}");
        assert_eq!(
            align,
            egui::Align2::LEFT_BOTTOM,
            "up and right: the text grows up and right"
        );
        let (_, align) = beyond_tip(tip, Vec2::new(-1.0, 1.0));
        assert_eq!(align, egui::Align2::RIGHT_TOP);
    }
}
