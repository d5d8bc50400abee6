//! The lecture's figures at the inspected point: n, v, and per light l, r and h as arrows on
//! the view (projected with the renderer's view, so they follow orbit and zoom), and an inset of
//! the plane of incidence as the slides draw it: n up, l on the left, r mirrored on the right,
//! v and h laid into that plane, with the angles θ (l to n, n to r), φ (r to v) and ψ (n to h).
//! Drawing only: every vector comes from the core's breakdown.

use glam::{Vec2, Vec3};

use super::inspector::{VectorKind, vectors};
use super::overlay::{self, Palette};
use super::viewport::Viewport;
use crate::shading::Breakdown;

/// Length of the diagram's longest arrow on the view, in points.
const ARROW_POINTS: f32 = 110.0;
/// Width of the diagram's arrows, in points (pixels at 1x; they scale with the UI zoom).
const ARROW_WIDTH: f32 = 3.0;
/// A vector whose projected arrow is shorter than this, in points, is drawn as seen head-on.
const HEAD_ON_POINTS: f32 = 14.0;
/// Size of the diagram's labels, in points.
const DIAGRAM_TEXT: f32 = 17.0;
/// Side of the plane-of-incidence inset, in points, at most.
const INSET_SIDE: f32 = 240.0;
/// A vector further out of the plane of incidence than this, in degrees, is said to be laid in.
const IN_PLANE_DEG: f32 = 0.5;

/// The arrows over the view at `origin` (world), the longest of them [`ARROW_POINTS`] long on
/// screen whatever the zoom, and with `angles` the angles r to v and n to h of the first light
/// beside the point (the inset shows them otherwise).
pub fn paint_on_view(ctx: &egui::Context, viewport: &Viewport, breakdown: &Breakdown, origin: Vec3, angles: bool) {
    let (Some(rect), Some(at)) = (viewport.rect(), viewport.screen_position(origin)) else {
        return;
    };
    let length = world_length(viewport, breakdown, origin, at);
    // On the panels' layer, after the view's picture: under every window (the inspector).
    let painter = ctx.layer_painter(egui::LayerId::background()).with_clip_rect(rect);
    let palette = Palette::current(ctx);
    let mut labels: Vec<egui::Rect> = Vec::new();
    for (kind, name, vector) in vectors(breakdown) {
        let Some(tip) = vector.and_then(|d| viewport.screen_position(origin + length * d)) else {
            continue;
        };
        let color = palette.vector(kind);
        if (tip - at).length() < HEAD_ON_POINTS {
            // Seen along its own line: the drafting sign for a vector toward the viewer.
            overlay::ring(&painter, &palette, at, 9.0, ARROW_WIDTH, color);
            painter.circle_filled(at, 2.5, color);
            let beside = (
                at + egui::vec2(12.0, -12.0),
                egui::Align2::LEFT_BOTTOM,
                egui::vec2(0.0, -1.0),
            );
            let text = format!("{name} (toward you)");
            place_label(&painter, &palette, &mut labels, beside, &text, DIAGRAM_TEXT, color);
            continue;
        }
        overlay::arrow(&painter, &palette, at, tip, ARROW_WIDTH, color);
        let (near, align) = overlay::beyond_tip(tip, tip - at);
        let away = (tip - at).normalized();
        place_label(
            &painter,
            &palette,
            &mut labels,
            (near, align, away),
            &name,
            DIAGRAM_TEXT,
            color,
        );
    }
    painter.circle_filled(at, 4.0, palette.ink);
    if let (true, Some(t)) = (angles, breakdown.lights.first()) {
        let text = match (degrees(t.v_dot_r), degrees(t.n_dot_h)) {
            (Some(rv), Some(nh)) => format!("φ = angle(r, v) = {rv:.1}°   ψ = angle(n, h) = {nh:.1}°"),
            _ => "r or h undefined here".to_owned(),
        };
        // Below the point, toward the middle of the view, so it stays inside.
        let (below, align) = if at.x > rect.center().x {
            (at + egui::vec2(-12.0, 12.0), egui::Align2::RIGHT_TOP)
        } else {
            (at + egui::vec2(12.0, 12.0), egui::Align2::LEFT_TOP)
        };
        let down = egui::vec2(0.0, 1.0);
        place_label(
            &painter,
            &palette,
            &mut labels,
            (below, align, down),
            &text,
            DIAGRAM_TEXT,
            palette.ink,
        );
    }
}

/// How long the arrows are in the world for the longest to be [`ARROW_POINTS`] on screen: the
/// projection is nearly linear over so short a stretch.
fn world_length(viewport: &Viewport, breakdown: &Breakdown, origin: Vec3, at: egui::Pos2) -> f32 {
    const PROBE: f32 = 1e-2;
    let longest = vectors(breakdown)
        .into_iter()
        .filter_map(|(_, _, d)| viewport.screen_position(origin + PROBE * d?))
        .map(|tip| (tip - at).length())
        .fold(0.0f32, f32::max);
    if longest > 0.0 {
        PROBE * ARROW_POINTS / longest
    } else {
        PROBE
    }
}

/// The angle whose cosine is `cosine`, in degrees.
fn degrees(cosine: Option<f32>) -> Option<f32> {
    cosine.map(|c| c.clamp(-1.0, 1.0).acos().to_degrees())
}

/// Draws a label of `size` points at `at` by `align`, moved along `away` (a unit direction)
/// past any label already placed that it would cover, so l and h pointing the same way keep
/// both names readable; after a few steps it stays where it got to.
fn place_label(
    painter: &egui::Painter,
    palette: &Palette,
    placed: &mut Vec<egui::Rect>,
    (at, align, away): (egui::Pos2, egui::Align2, egui::Vec2),
    text: &str,
    size: f32,
    color: egui::Color32,
) {
    let font = egui::FontId::proportional(size);
    let extent = painter.layout_no_wrap(text.to_owned(), font, color).size();
    let mut at = at;
    for _ in 0..12 {
        let rect = align.anchor_size(at, extent).expand(3.0);
        if !placed.iter().any(|p| p.intersects(rect)) {
            break;
        }
        at += 0.6 * size * away;
    }
    placed.push(overlay::label(painter, palette, at, align, text, size, color));
}

/// The plane of incidence of `n` and `l` as two unit axes (x, y): y = n, and x in the plane
/// pointing away from l's side, so l is drawn up and to the left and r up and to the right.
/// Where l is along n, the plane of n and v; where v is too, any plane through n.
#[must_use]
pub fn incidence_plane(n: Vec3, l: Option<Vec3>, v: Option<Vec3>) -> (Vec3, Vec3) {
    let across = |d: Vec3| (d - d.dot(n) * n).try_normalize().map(|d| -d);
    let x = l
        .and_then(across)
        .or_else(|| v.and_then(across))
        .unwrap_or_else(|| n.any_orthonormal_vector());
    (x, n)
}

/// `d` laid into the plane of axes (x, y): its coordinates there, and how far it lies out of
/// the plane, in degrees.
#[must_use]
pub fn in_plane(d: Vec3, (x, y): (Vec3, Vec3)) -> (Vec2, f32) {
    let out = d.dot(x.cross(y)).clamp(-1.0, 1.0).asin().abs().to_degrees();
    (Vec2::new(d.dot(x), d.dot(y)), out)
}

/// Where the inset goes in `view`: its lower corner on the side away from `point`.
#[must_use]
pub fn inset_rect(view: egui::Rect, point: egui::Pos2) -> egui::Rect {
    let side = INSET_SIDE.min(0.45 * view.width().min(view.height()));
    let margin = 10.0;
    let x = if point.x > view.center().x {
        view.left() + margin
    } else {
        view.right() - margin - side
    };
    egui::Rect::from_min_size(egui::pos2(x, view.bottom() - margin - side), egui::vec2(side, side))
}

/// The plane-of-incidence inset in the view's corner away from the inspected point `point`.
pub fn paint_inset_on_view(ctx: &egui::Context, view: egui::Rect, point: egui::Pos2, breakdown: &Breakdown) {
    let painter = ctx.layer_painter(egui::LayerId::background()).with_clip_rect(view);
    paint_inset(&painter, &Palette::current(ctx), inset_rect(view, point), breakdown);
}

/// The plane of incidence of the first light's vectors in `rect`, on a plate.
pub fn paint_inset(painter: &egui::Painter, palette: &Palette, rect: egui::Rect, breakdown: &Breakdown) {
    let Some((t, n)) = breakdown.lights.first().and_then(|t| Some((t, t.n?))) else {
        return;
    };
    painter.rect_filled(rect, 6.0, palette.plate);
    painter.rect_stroke(rect, 6.0, egui::Stroke::new(1.0, palette.ink), egui::StrokeKind::Inside);
    let small = 0.75 * DIAGRAM_TEXT;
    let title = if breakdown.lights.len() > 1 {
        "plane of incidence (n, l0)"
    } else {
        "plane of incidence (n, l)"
    };
    let top = rect.center_top() + egui::vec2(0.0, 6.0);
    let title_box = overlay::label(
        painter,
        palette,
        top,
        egui::Align2::CENTER_TOP,
        title,
        small,
        palette.ink,
    );
    let axes = incidence_plane(n, t.l, t.v);
    let origin = rect.center_bottom() - egui::vec2(0.0, 0.22 * rect.height());
    let scale = 0.45 * rect.height();
    let screen = |p: Vec2| origin + scale * egui::vec2(p.x, -p.y);
    surface(painter, palette, origin, 0.42 * rect.width());
    let mut laid_in = false;
    // The title's box first, so that no name covers it.
    let mut placed: Vec<egui::Rect> = vec![title_box];
    for (kind, name, vector) in [
        (VectorKind::N, "n", Some(n)),
        (VectorKind::L, "l", t.l),
        (VectorKind::R, "r", t.r),
        (VectorKind::V, "v", t.v),
        (VectorKind::H, "h", t.h),
    ] {
        let Some(d) = vector else { continue };
        let (p, out) = in_plane(d, axes);
        laid_in |= out > IN_PLANE_DEG;
        let color = palette.vector(kind);
        let tip = screen(p);
        overlay::arrow(painter, palette, origin, tip, 0.8 * ARROW_WIDTH, color);
        let (near, align) = overlay::beyond_tip(tip, tip - origin);
        // Sideways, away from n: the vectors fan out upward, so their names spread across.
        let away = egui::vec2(if p.x < 0.0 { -1.0 } else { 1.0 }, 0.0);
        place_label(painter, palette, &mut placed, (near, align, away), name, small, color);
    }
    let arcs = [
        (Some(n), t.l, "θ", 0.22),
        (Some(n), t.r, "θ", 0.22),
        (t.r, t.v, "φ", 0.34),
        (Some(n), t.h, "ψ", 0.46),
    ];
    for (from, to, name, radius) in arcs {
        if let (Some(a), Some(b)) = (from, to) {
            let (pa, pb) = (in_plane(a, axes).0, in_plane(b, axes).0);
            arc(painter, palette, origin, radius * scale, pa, pb, name);
        }
    }
    let angles = match (degrees(t.n_dot_l), degrees(t.v_dot_r), degrees(t.n_dot_h)) {
        (Some(theta), Some(phi), Some(psi)) => format!("θ = {theta:.1}°  φ = {phi:.1}°  ψ = {psi:.1}°"),
        _ => "l, r or h undefined here".to_owned(),
    };
    let bottom = rect.center_bottom() - egui::vec2(0.0, 6.0);
    let note_at = bottom - egui::vec2(0.0, 1.3 * small);
    overlay::label(
        painter,
        palette,
        bottom,
        egui::Align2::CENTER_BOTTOM,
        angles,
        small,
        palette.ink,
    );
    if laid_in {
        let note = "v and h laid into the plane";
        overlay::label(
            painter,
            palette,
            note_at,
            egui::Align2::CENTER_BOTTOM,
            note,
            small,
            palette.ink,
        );
    }
}

/// The surface line through `origin`, `half` points each side, hatched below.
fn surface(painter: &egui::Painter, palette: &Palette, origin: egui::Pos2, half: f32) {
    let stroke = egui::Stroke::new(1.5, palette.ink);
    painter.line_segment([origin - egui::vec2(half, 0.0), origin + egui::vec2(half, 0.0)], stroke);
    let mut x = -half;
    while x < half {
        let from = origin + egui::vec2(x + 8.0, 0.0);
        painter.line_segment(
            [from, from + egui::vec2(-8.0, 8.0)],
            egui::Stroke::new(1.0, palette.ink),
        );
        x += 10.0;
    }
}

/// An arc of `radius` points around `origin` from direction `a` to direction `b` (plane
/// coordinates, y up), named at its middle.
fn arc(painter: &egui::Painter, palette: &Palette, origin: egui::Pos2, radius: f32, a: Vec2, b: Vec2, name: &str) {
    let (start, end) = (a.y.atan2(a.x), b.y.atan2(b.x));
    let mut sweep = end - start;
    if sweep > std::f32::consts::PI {
        sweep -= std::f32::consts::TAU;
    } else if sweep < -std::f32::consts::PI {
        sweep += std::f32::consts::TAU;
    }
    if sweep.abs() < 0.02 {
        return;
    }
    let point = |angle: f32| origin + radius * egui::vec2(angle.cos(), -angle.sin());
    let steps = 24;
    let points: Vec<egui::Pos2> = (0..=steps)
        .map(|k| point(start + sweep * k as f32 / steps as f32))
        .collect();
    painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, palette.ink)));
    let middle = start + 0.5 * sweep;
    let at = origin + (radius + 10.0) * egui::vec2(middle.cos(), -middle.sin());
    let font = egui::FontId::proportional(0.8 * DIAGRAM_TEXT);
    painter.text(at, egui::Align2::CENTER_CENTER, name, font, palette.ink);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plane_puts_l_up_left_and_r_up_right() {
        let n = Vec3::Y;
        let l = Vec3::new(-1.0, 1.0, 0.5).normalize();
        let r = 2.0 * l.dot(n) * n - l;
        let axes = incidence_plane(n, Some(l), None);
        let (pl, out_l) = in_plane(l, axes);
        let (pr, out_r) = in_plane(r, axes);
        assert!(
            out_l < 1e-3 && out_r < 1e-3,
            "l and r lie in their own plane: {out_l} {out_r}"
        );
        assert!(pl.x < 0.0 && pl.y > 0.0, "l up and left: {pl}");
        assert!(
            (pr - Vec2::new(-pl.x, pl.y)).length() < 1e-6,
            "r is l mirrored about n: {pr} {pl}"
        );
        let (pn, _) = in_plane(n, axes);
        assert!((pn - Vec2::Y).length() < 1e-6, "n straight up: {pn}");
    }

    #[test]
    fn a_vector_out_of_the_plane_says_how_far() {
        let axes = incidence_plane(Vec3::Y, Some(Vec3::new(-1.0, 1.0, 0.0).normalize()), None);
        // v tilted 30° out of the xy plane, toward +z (the plane's normal is x × y = z).
        let v = Vec3::new(0.0, 30f32.to_radians().cos(), 30f32.to_radians().sin());
        let (p, out) = in_plane(v, axes);
        assert!((out - 30.0).abs() < 1e-3, "{out}");
        assert!((p - Vec2::new(0.0, 30f32.to_radians().cos())).length() < 1e-6, "{p}");
    }

    #[test]
    fn with_l_along_n_the_plane_is_that_of_n_and_v_and_failing_that_any() {
        let n = Vec3::Z;
        let v = Vec3::new(1.0, 0.0, 1.0).normalize();
        let (x, y) = incidence_plane(n, Some(n), Some(v));
        assert_eq!(y, n);
        assert!(
            (x - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-6,
            "away from v's side: {x}"
        );
        let (x, _) = incidence_plane(n, Some(n), Some(n));
        assert!(
            x.dot(n).abs() < 1e-6 && (x.length() - 1.0).abs() < 1e-6,
            "some unit x across n: {x}"
        );
        let (x, _) = incidence_plane(n, None, None);
        assert!(x.dot(n).abs() < 1e-6, "{x}");
    }

    #[test]
    fn the_inset_sits_in_the_lower_corner_away_from_the_point() {
        let view = egui::Rect::from_min_size(egui::pos2(100.0, 50.0), egui::vec2(800.0, 600.0));
        let right = inset_rect(view, egui::pos2(700.0, 300.0));
        assert_eq!(right.left(), 110.0, "a point on the right: the inset on the left");
        assert_eq!(right.bottom(), 640.0);
        let left = inset_rect(view, egui::pos2(200.0, 300.0));
        assert_eq!(left.right(), 890.0);
        assert_eq!(left.width(), INSET_SIDE);
        let small = inset_rect(
            egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(300.0, 200.0)),
            egui::Pos2::ZERO,
        );
        assert_eq!(small.width(), 90.0, "at most 0.45 of the view's shorter side");
    }
}
