//! The hedgehog overlay: the selected object's vertex normals drawn as quills over the view,
//! coloured by their angle to the exact normal, with the degenerate points flagged and, on
//! request, what the raw formula gives there.

use glam::Vec3;

use super::viewport::Viewport;
use crate::analysis::hedgehog::{Quill, hedgehog};
use crate::render::tessellation_level;
use crate::scene::{ObjectSpec, Scene};

/// At most this many quills are drawn (every n-th vertex beyond it; degenerate points always).
const MAX_QUILLS: usize = 1500;

/// Angle to the exact normal, in degrees, at which a quill's colour reaches full red.
const FULL_SCALE_DEG: f32 = 10.0;

/// The overlay's switches and the quills last computed (for which object and level: orbiting
/// or editing a material leaves them be).
#[derive(Default)]
pub struct HedgehogView {
    /// Whether the quills are drawn.
    pub shown: bool,
    /// Whether degenerate points also show the raw formula's direction.
    pub raw: bool,
    cache: Option<(ObjectSpec, u32, Vec<Quill>)>,
}

/// Colour of a quill `error_deg` off the exact normal: green at 0, yellow at half the full
/// scale, red from [`FULL_SCALE_DEG`] on.
#[must_use]
pub fn error_color(error_deg: f32) -> egui::Color32 {
    let t = (error_deg / FULL_SCALE_DEG).clamp(0.0, 1.0);
    let (r, g) = if t < 0.5 {
        (2.0 * t, 1.0)
    } else {
        (1.0, 2.0 * (1.0 - t))
    };
    egui::Color32::from_rgb((60.0 + 195.0 * r) as u8, (60.0 + 170.0 * g) as u8, 60)
}

/// Colour of the raw formula's direction at a degenerate point.
const RAW_COLOR: egui::Color32 = egui::Color32::from_rgb(255, 80, 255);

impl HedgehogView {
    /// The quills of `object` at `level`, the level the renderer draws it at in the viewport
    /// (recomputed only when either changes).
    fn quills(&mut self, object: &ObjectSpec, level: u32) -> &[Quill] {
        let fresh = self.cache.as_ref().is_some_and(|(o, l, _)| *l == level && o == object);
        if !fresh {
            self.cache = Some((object.clone(), level, hedgehog(object, level)));
        }
        self.cache.as_ref().map_or(&[], |c| &c.2)
    }

    /// Draws the quills of the selected object that face the eye, and the colour legend.
    pub fn paint(&mut self, ctx: &egui::Context, viewport: &Viewport, scene: &Scene, index: usize) {
        let (Some(rect), Some(view)) = (viewport.rect(), viewport.view()) else {
            return;
        };
        if !self.shown || index >= scene.objects.len() {
            return;
        }
        let view = *view;
        let length = 0.12 * scene.objects[index].transform().max_scale();
        let raw = self.raw;
        let quills = self.quills(&scene.objects[index], tessellation_level(scene, index, &view));
        let painter = ctx.layer_painter(egui::LayerId::background()).with_clip_rect(rect);
        let stride = quills.len().div_ceil(MAX_QUILLS).max(1);
        let facing = |q: &Quill| view.ray_direction(q.position).dot(q.normal) < 0.0;
        let mut flagged: Vec<egui::Pos2> = Vec::new();
        for (k, q) in quills.iter().enumerate() {
            if !(facing(q) && (k % stride == 0 || q.raw.is_some())) {
                continue;
            }
            let Some(foot) = viewport.screen_position(q.position) else {
                continue;
            };
            if let Some(tip) = viewport.screen_position(q.position + length * q.normal) {
                painter.line_segment([foot, tip], egui::Stroke::new(1.5, error_color(q.error_deg)));
            }
            let Some(cross) = q.raw else { continue };
            if raw
                && let Some(tip) = cross
                    .try_normalize()
                    .and_then(|d| viewport.screen_position(q.position + length * d))
            {
                painter.line_segment([foot, tip], egui::Stroke::new(1.0, RAW_COLOR));
            }
            if flagged.iter().all(|p| p.distance(foot) > 3.0) {
                flagged.push(foot);
                painter.circle_stroke(foot, 6.0, egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 150, 40)));
                let text = if raw {
                    raw_label(quills, q.position)
                } else {
                    "degenerate: limit normal".to_owned()
                };
                painter.text(
                    foot + egui::vec2(8.0, -8.0),
                    egui::Align2::LEFT_BOTTOM,
                    text,
                    egui::FontId::proportional(13.0),
                    egui::Color32::from_rgb(255, 150, 40),
                );
            }
        }
        legend(&painter, rect);
    }
}

/// What the raw cross product gives at the degenerate point `at`: its largest length over the
/// vertices there, and whether it has any direction at all.
fn raw_label(quills: &[Quill], at: Vec3) -> String {
    let largest = quills
        .iter()
        .filter(|q| q.position == at)
        .filter_map(|q| q.raw)
        .map(Vec3::length)
        .fold(0.0f32, f32::max);
    if largest == 0.0 {
        "raw dp/du × dp/dv = 0: normalizing gives NaN".to_owned()
    } else {
        format!("raw |dp/du × dp/dv| <= {largest:.1e}: its direction is rounding noise")
    }
}

/// The colour scale in the view's lower left corner.
fn legend(painter: &egui::Painter, rect: egui::Rect) {
    let origin = rect.left_bottom() + egui::vec2(12.0, -14.0);
    let steps = 20;
    let width = 120.0;
    for k in 0..steps {
        let x = origin.x + width * k as f32 / steps as f32;
        let cell = egui::Rect::from_min_size(
            egui::pos2(x, origin.y - 10.0),
            egui::vec2(width / steps as f32 + 0.5, 10.0),
        );
        painter.rect_filled(cell, 0.0, error_color(FULL_SCALE_DEG * (k as f32 + 0.5) / steps as f32));
    }
    let font = egui::FontId::proportional(13.0);
    let white = egui::Color32::WHITE;
    painter.text(
        origin + egui::vec2(0.0, -12.0),
        egui::Align2::LEFT_BOTTOM,
        "normal error vs exact",
        font.clone(),
        white,
    );
    painter.text(
        origin + egui::vec2(0.0, 2.0),
        egui::Align2::LEFT_TOP,
        "0°",
        font.clone(),
        white,
    );
    painter.text(
        origin + egui::vec2(width, 2.0),
        egui::Align2::RIGHT_TOP,
        format!(">= {FULL_SCALE_DEG}°"),
        font,
        white,
    );
}
