//! The hedgehog overlay: the selected object's vertex normals drawn as quills over the view,
//! coloured by their angle to the exact normal, with the degenerate points flagged and, on
//! request, what the raw formula gives there.

use glam::Vec3;

use super::overlay::{self, Palette};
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
        let palette = Palette::current(ctx);
        let stride = quills.len().div_ceil(MAX_QUILLS).max(1);
        let facing = |q: &Quill| view.ray_direction(q.position).dot(q.normal) < 0.0;
        // The degenerate points' marks go on after every quill: the many quills that share a
        // pole would otherwise lay their halos over them.
        let mut raws: Vec<[egui::Pos2; 2]> = Vec::new();
        let mut flagged: Vec<(egui::Pos2, Vec3)> = Vec::new();
        for (k, q) in quills.iter().enumerate() {
            if !(facing(q) && (k % stride == 0 || q.raw.is_some())) {
                continue;
            }
            let Some(foot) = viewport.screen_position(q.position) else {
                continue;
            };
            if let Some(tip) = viewport.screen_position(q.position + length * q.normal) {
                let color = palette.on_scale(q.error_deg / FULL_SCALE_DEG);
                overlay::line(&painter, &palette, [foot, tip], 1.5, color);
            }
            let Some(cross) = q.raw else { continue };
            if raw
                && let Some(tip) = cross
                    .try_normalize()
                    .and_then(|d| viewport.screen_position(q.position + length * d))
            {
                raws.push([foot, tip]);
            }
            if flagged.iter().all(|(p, _)| p.distance(foot) > 3.0) {
                flagged.push((foot, q.position));
            }
        }
        // The labels' plates first, so that the raw directions they meet stay on top.
        for &(foot, position) in &flagged {
            let text = if raw {
                raw_label(quills, position)
            } else {
                "degenerate: limit normal".to_owned()
            };
            let at = foot + egui::vec2(8.0, -8.0);
            overlay::label(
                &painter,
                &palette,
                at,
                egui::Align2::LEFT_BOTTOM,
                text,
                14.0,
                palette.flag,
            );
        }
        for points in raws {
            overlay::line(&painter, &palette, points, 2.5, palette.raw);
        }
        for (foot, _) in flagged {
            overlay::ring(&painter, &palette, foot, 6.0, 2.0, palette.flag);
        }
        legend(&painter, &palette, rect);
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

/// The colour scale in the view's lower left corner, on a plate.
fn legend(painter: &egui::Painter, palette: &Palette, rect: egui::Rect) {
    let (width, height, size) = (140.0, 12.0, 14.0);
    let row = 1.4 * size;
    let plate = egui::Rect::from_min_size(
        rect.left_bottom() + egui::vec2(8.0, -(2.0 * row + height + 14.0)),
        egui::vec2(width + 12.0, 2.0 * row + height + 6.0),
    );
    painter.rect_filled(plate, 3.0, palette.plate);
    let origin = plate.left_top() + egui::vec2(6.0, 3.0);
    let font = egui::FontId::proportional(size);
    painter.text(
        origin,
        egui::Align2::LEFT_TOP,
        "normal error vs exact",
        font.clone(),
        palette.ink,
    );
    let steps = 20;
    for k in 0..steps {
        let x = origin.x + width * k as f32 / steps as f32;
        let cell = egui::Rect::from_min_size(
            egui::pos2(x, origin.y + row),
            egui::vec2(width / steps as f32 + 0.5, height),
        );
        painter.rect_filled(cell, 0.0, palette.on_scale((k as f32 + 0.5) / steps as f32));
    }
    let below = origin.y + row + height + 2.0;
    painter.text(
        egui::pos2(origin.x, below),
        egui::Align2::LEFT_TOP,
        "0°",
        font.clone(),
        palette.ink,
    );
    painter.text(
        egui::pos2(origin.x + width, below),
        egui::Align2::RIGHT_TOP,
        format!(">= {FULL_SCALE_DEG}°"),
        font,
        palette.ink,
    );
}
