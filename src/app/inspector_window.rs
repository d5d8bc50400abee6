//! The inspector: every term of the model at the surface point last clicked, in a window on the
//! far side of the view from the point, with the lecture's diagram drawn over the view and the
//! plane-of-incidence inset. "Diagram only" hides the window and keeps the figures.

use std::sync::Arc;

use super::overlay::Palette;
use super::viewport::Viewport;
use super::{diagram, inspector};
use crate::report::Probe;
use crate::scene::{self, Scene};
use crate::shading::Breakdown;

/// Width of the inspector window, in points, where the view is wide enough for it.
const WIDTH: f32 = 540.0;
/// Size of the equation's type, in points.
const BOARD_TEXT: f32 = 18.0;
/// Side of the plane-of-incidence inset in the window, in points, at most.
const INSET_SIDE: f32 = 220.0;
/// How far the window keeps from the inspected point, in points: the diagram's longest arrow
/// and its label.
const DIAGRAM_CLEARANCE: f32 = 140.0;
/// The narrowest the window is made, in points.
const MIN_WIDTH: f32 = 280.0;

/// The inspected point, the scene it was evaluated in, its breakdown and the breakdown as text.
struct Inspection {
    probe: Probe,
    scene: Arc<Scene>,
    breakdown: Breakdown,
    /// The breakdown at full precision, as `eval` prints it.
    text: String,
    /// The readable table (see `inspector::table`).
    table: Vec<String>,
    /// The lecture's sum, r, h and, for a plane, its normal, with the numbers (large type).
    board: Vec<String>,
}

/// The inspector's state: what it shows and how.
#[derive(Default)]
pub struct InspectorWindow {
    inspection: Option<Inspection>,
    /// Whether only the figures show, without the window.
    pub diagram_only: bool,
    /// Whether the plane-of-incidence inset is hidden.
    pub hide_inset: bool,
    /// Whether the equation in large type is hidden.
    pub hide_board: bool,
    /// The point the window was last placed for (a new point places it anew).
    placed_for: Option<Probe>,
    /// The point whose object the panel was last told to select.
    selected_for: Option<Probe>,
}

impl InspectorWindow {
    /// The breakdown on show, if a point is inspected.
    #[must_use]
    pub fn breakdown(&self) -> Option<&Breakdown> {
        self.inspection.as_ref().map(|i| &i.breakdown)
    }

    /// Shows the window for the viewport's inspected point in `drawn`, evaluating it again when
    /// the point or the scene changed; returns the object of a newly clicked point (the panel
    /// selects it). Closing the window ends the inspection.
    pub fn ui(&mut self, ctx: &egui::Context, viewport: &mut Viewport, drawn: &Arc<Scene>) -> Option<usize> {
        let Some(probe) = viewport.inspected else {
            self.inspection = None;
            return None;
        };
        if probe.object >= drawn.objects.len() {
            // Its object was removed.
            (viewport.inspected, self.inspection) = (None, None);
            return None;
        }
        let fresh = self
            .inspection
            .as_ref()
            .is_some_and(|i| i.probe == probe && Arc::ptr_eq(&i.scene, drawn));
        if !fresh {
            self.inspection = Some(evaluate(drawn, probe));
        }
        let new_point = self.placed_for != Some(probe);
        if self.diagram_only {
            self.show_again_button(ctx, viewport);
        } else {
            // Placed for the point once the window shows (a point clicked in "diagram only"
            // places it when it comes back).
            if !self.window(ctx, viewport, new_point) {
                viewport.inspected = None;
            }
            self.placed_for = Some(probe);
        }
        (self.selected_for != Some(probe)).then(|| {
            self.selected_for = Some(probe);
            probe.object
        })
    }

    /// The window; placed on the far side of the view when the point is new (it keeps its
    /// place, size and collapsed state across orbits and zooms). Returns whether it stays open.
    fn window(&mut self, ctx: &egui::Context, viewport: &Viewport, new_point: bool) -> bool {
        let Some(Inspection {
            text,
            table,
            breakdown,
            probe,
            board,
            ..
        }) = &self.inspection
        else {
            return true;
        };
        let view = viewport.rect().unwrap_or_else(|| ctx.content_rect());
        let at = viewport.screen_position(probe.position).unwrap_or(view.center());
        let (corner, width) = far_side(view, at);
        let mut open = true;
        let mut window = egui::Window::new("Inspector")
            .open(&mut open)
            .default_width(width)
            .max_width(width)
            .resizable([true, false]);
        if new_point {
            window = window.current_pos(corner);
        }
        let palette = Palette::current(ctx);
        let (diagram_only, hide_inset, hide_board) =
            (&mut self.diagram_only, &mut self.hide_inset, &mut self.hide_board);
        window.show(ctx, |ui| {
            ui.horizontal(|ui| {
                ui.checkbox(diagram_only, "diagram only")
                    .on_hover_text("Hide this window and keep the arrows and the inset on the view");
                let mut inset = !*hide_inset;
                ui.checkbox(&mut inset, "plane inset")
                    .on_hover_text("The plane of incidence as the lecture draws it, in the view's corner");
                *hide_inset = !inset;
                let mut shown = !*hide_board;
                ui.checkbox(&mut shown, "equation")
                    .on_hover_text("The lecture's sum, r and h at the point with the numbers, in large type");
                *hide_board = !shown;
            });
            // Everything below the switches scrolls: the window never runs past the view.
            egui::ScrollArea::vertical()
                .max_height(0.85 * view.height())
                .show(ui, |ui| {
                    if !*hide_inset {
                        let side = INSET_SIDE.min(ui.available_width());
                        let (rect, _) =
                            ui.allocate_exact_size(egui::vec2(ui.available_width(), side), egui::Sense::hover());
                        let square = egui::Rect::from_center_size(rect.center(), egui::vec2(side, side));
                        diagram::paint_inset(ui.painter(), &palette, square, breakdown);
                    }
                    if !*hide_board {
                        for line in board {
                            ui.label(egui::RichText::new(line).size(BOARD_TEXT).color(palette.ink));
                        }
                        ui.separator();
                    }
                    ui.label("The lighting model at the clicked point (click the view to move it)");
                    for (kind, name, vector) in inspector::vectors(breakdown) {
                        let row = format!("{name} = {}", inspector::vector_text(vector));
                        ui.label(egui::RichText::new(row).monospace().color(palette.vector(kind)));
                    }
                    ui.collapsing("every term, per light and channel", |ui| {
                        for line in table {
                            ui.monospace(line.as_str());
                        }
                    });
                    ui.collapsing("full precision (as eval prints it)", |ui| ui.monospace(text.as_str()));
                });
        });
        open
    }

    /// In "diagram only", a button in the view's top corner away from the point that brings the
    /// window back.
    fn show_again_button(&mut self, ctx: &egui::Context, viewport: &Viewport) {
        let (Some(view), Some(inspection)) = (viewport.rect(), self.inspection.as_ref()) else {
            return;
        };
        let at = viewport
            .screen_position(inspection.probe.position)
            .unwrap_or(view.center());
        let (corner, offset) = if at.x > view.center().x {
            (egui::Align2::LEFT_TOP, egui::vec2(8.0, 8.0))
        } else {
            (egui::Align2::RIGHT_TOP, egui::vec2(-8.0, 8.0))
        };
        let anchor = if at.x > view.center().x {
            view.left_top()
        } else {
            view.right_top()
        };
        egui::Area::new(egui::Id::unique("inspector: show the table"))
            .fixed_pos(anchor + offset)
            .pivot(corner)
            .show(ctx, |ui| {
                if ui.button("Inspector: show the table").clicked() {
                    self.diagram_only = false;
                }
            });
    }

    /// The figures over the view: the arrows at the point and the plane-of-incidence inset.
    pub fn paint(&self, ctx: &egui::Context, viewport: &Viewport) {
        let Some(inspection) = &self.inspection else { return };
        let origin = inspection.probe.position;
        diagram::paint_on_view(ctx, viewport, &inspection.breakdown, origin, self.hide_inset);
        // With the window shown the inset is in it.
        let in_view = self.diagram_only && !self.hide_inset;
        if let (true, Some(view), Some(at)) = (in_view, viewport.rect(), viewport.screen_position(origin)) {
            diagram::paint_inset_on_view(ctx, view, at, &inspection.breakdown);
        }
    }
}

/// Where the window goes for a point at `at` in `view`, and how wide it is: in the top corner
/// of the side the point is not on, clear of the diagram around the point by
/// [`DIAGRAM_CLEARANCE`] where the view is wide enough (never narrower than [`MIN_WIDTH`]).
fn far_side(view: egui::Rect, at: egui::Pos2) -> (egui::Pos2, f32) {
    // Frame and margins: the window's outer rectangle is this much wider than its content.
    const FRAME: f32 = 24.0;
    let on_left = at.x > view.center().x;
    let room = if on_left {
        at.x - DIAGRAM_CLEARANCE - view.left() - FRAME
    } else {
        view.right() - (at.x + DIAGRAM_CLEARANCE) - FRAME
    };
    let width = WIDTH.min(room).max(MIN_WIDTH);
    let x = if on_left {
        view.left() + 8.0
    } else {
        view.right() - width - FRAME
    };
    (egui::pos2(x.max(view.left()), view.top() + 8.0), width)
}

/// Evaluates the model at `probe` in `scene`: the breakdown, its text as `eval` prints it and
/// the readable table headed by the object, its preset, the model and the convention.
fn evaluate(scene: &Arc<Scene>, probe: Probe) -> Inspection {
    let material = scene.material(probe.object);
    let lights = scene.lights();
    let breakdown = crate::shading::evaluate(&scene.lighting(&lights), &material, probe.position, probe.normal);
    let text = crate::report::to_text(scene, &lights, &material, &probe, &breakdown);
    let mut table = inspector::table(
        &lights,
        &material,
        scene.lit_global_ambient(),
        scene.model,
        scene.convention,
        &breakdown,
    );
    let preset = scene.objects[probe.object].material.preset.as_deref();
    table.insert(
        0,
        format!(
            "object {} ({}), {:?} model, {:?} convention",
            probe.object,
            preset.unwrap_or(scene::DEFAULT_PRESET),
            scene.model,
            scene.convention
        ),
    );
    let board = board(scene, &lights, &material, probe.object, &breakdown);
    Inspection {
        probe,
        scene: Arc::clone(scene),
        breakdown,
        text,
        table,
        board,
    }
}

/// The equation's lines: the sum, then for the first light r and h, then for a plane the
/// three corners and their cross product, each with the numbers.
fn board(
    scene: &Scene,
    lights: &[crate::shading::Light],
    material: &crate::shading::Material,
    object: usize,
    breakdown: &Breakdown,
) -> Vec<String> {
    let ambient = scene.lit_global_ambient();
    let mut lines = inspector::equation(lights, material, ambient, scene.model, scene.convention, breakdown);
    if let Some(t) = breakdown.lights.first() {
        lines.push(inspector::reflection_line(t));
        lines.push(inspector::halfway_line(t));
    }
    let spec = &scene.objects[object];
    if spec.shape == scene::Shape::Plane {
        let world = spec.transform().world_from_object();
        let corners = crate::geometry::PLANE_CORNERS.map(|p| world.transform_point3(p));
        lines.extend(inspector::plane_normal_lines(corners));
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_goes_to_the_half_the_point_is_not_in() {
        let view = egui::Rect::from_min_size(egui::pos2(300.0, 40.0), egui::vec2(700.0, 500.0));
        // Right of the centre: the window on the left, ending 140 + 24 points short of it.
        assert_eq!(
            far_side(view, egui::pos2(900.0, 100.0)),
            (egui::pos2(308.0, 48.0), 436.0)
        );
        assert_eq!(
            far_side(view, egui::pos2(400.0, 100.0)),
            (egui::pos2(540.0, 48.0), 436.0)
        );
        // Just left of the centre the window keeps clear of the diagram, narrower.
        let wide = egui::Rect::from_min_size(egui::pos2(300.0, 40.0), egui::vec2(1000.0, 500.0));
        let (corner, width) = far_side(wide, egui::pos2(760.0, 100.0));
        assert_eq!(width, 376.0);
        assert!(corner.x >= 760.0 + DIAGRAM_CLEARANCE, "{corner:?}");
        // No room either side: the narrowest window, in the far corner.
        let narrow = egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(400.0, 300.0));
        assert_eq!(far_side(narrow, egui::pos2(190.0, 100.0)).1, MIN_WIDTH);
    }
}
