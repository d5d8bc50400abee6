//! A/B in the main view: the scene (A) against a snapshot or a variant of it (B), split by a
//! draggable wipe or shown as |A − B| in 8-bit steps. B is drawn on a thread of its own at the
//! size and samples of A's full frame, once the view is still, so the two line up pixel for
//! pixel.

use std::sync::Arc;

use super::drawer::{Drawer, Quality, Request};
use super::overlay::{self, Palette};
use super::viewport::Viewport;
use crate::analysis::error::{DifferenceScore, HEAT_BINS, difference_score, difference_steps, heat_label};
use crate::scene::{Scene, ShadingFrequency};
use crate::shading::Model;

/// The heat map on show: the two pictures it was made from, its texture and its score.
struct Heat {
    a: Arc<egui::ColorImage>,
    b: Arc<egui::ColorImage>,
    texture: egui::TextureHandle,
    score: Option<DifferenceScore>,
}

/// Size of the A/B view's labels, in points.
const LABEL_TEXT: f32 = 15.0;

/// What B is.
#[derive(Clone, Debug, PartialEq)]
pub enum BSource {
    /// A scene kept as it was (seen with A's camera).
    Snapshot(Box<Scene>),
    /// A with Phong and Blinn switched.
    SwitchedModel,
    /// A with per-vertex and per-fragment shading switched.
    SwitchedShading,
    /// A's ground truth: the exact surfaces, ray-cast on the CPU (`analysis::ground_truth`).
    Truth,
}

/// How A and B share the view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AbMode {
    /// A alone.
    Off,
    /// A left of the wipe, B right of it.
    Wipe,
    /// |A − B| per pixel as a heat map.
    Difference,
}

/// The heat map's colour for a difference of `steps` ([`crate::analysis::error::heat_color`]).
fn heat_color(steps: u8) -> egui::Color32 {
    let [r, g, b] = crate::analysis::error::heat_color(steps);
    egui::Color32::from_rgb(r, g, b)
}

/// The A/B view's state.
pub struct AbView {
    /// How A and B share the view.
    pub mode: AbMode,
    /// What B is.
    pub source: BSource,
    /// Where B begins, as a fraction of the view's width.
    pub wipe: f32,
    drawer: Option<Drawer>,
    /// B's scene for the A it was made from (remade when A changes).
    b_for: Option<(Arc<Scene>, Arc<Scene>)>,
    /// The last request: B's scene, size and samples.
    asked: Option<(Arc<Scene>, [u32; 2], u32)>,
    sequence: u64,
    /// B's picture on show: its scene and the image.
    shown: Option<(Arc<Scene>, Arc<egui::ColorImage>)>,
    texture: Option<egui::TextureHandle>,
    /// The heat map and the two pictures it was made from.
    heat: Option<Heat>,
}

impl Default for AbView {
    fn default() -> Self {
        Self {
            mode: AbMode::Off,
            source: BSource::SwitchedModel,
            wipe: 0.5,
            drawer: None,
            b_for: None,
            asked: None,
            sequence: 0,
            shown: None,
            texture: None,
            heat: None,
        }
    }
}

/// A's scene with what `source` changes.
#[must_use]
pub fn b_scene(source: &BSource, a: &Scene) -> Scene {
    match source {
        BSource::Snapshot(snapshot) => Scene {
            camera: a.camera,
            ..(**snapshot).clone()
        },
        BSource::SwitchedModel => Scene {
            model: match a.model {
                Model::Phong => Model::Blinn,
                Model::Blinn => Model::Phong,
            },
            ..a.clone()
        },
        BSource::SwitchedShading => Scene {
            shading: match a.shading {
                ShadingFrequency::Vertex => ShadingFrequency::Fragment,
                ShadingFrequency::Fragment | ShadingFrequency::Normals => ShadingFrequency::Vertex,
            },
            ..a.clone()
        },
        BSource::Truth => a.clone(),
    }
}

/// "Blinn, fragment": what tells A and B apart in their labels.
fn describe(scene: &Scene) -> String {
    format!("{:?}, {:?}", scene.model, scene.shading).to_lowercase()
}

impl AbView {
    /// Whether B is still being drawn (the UI tests wait for it).
    #[must_use]
    pub fn busy(&self) -> bool {
        self.drawer.as_ref().is_some_and(Drawer::busy)
    }

    /// Whether B's picture on show is of B for `a` as it is now.
    #[must_use]
    pub fn current(&self, a: &Arc<Scene>) -> bool {
        match (&self.b_for, &self.shown) {
            (Some((for_a, b)), Some((shown, _))) => Arc::ptr_eq(for_a, a) && Arc::ptr_eq(b, shown),
            _ => false,
        }
    }

    /// Whether B's picture on show is of B for a scene equal to `a` (for callers that hold a
    /// copy of A rather than the viewport's own).
    #[must_use]
    pub fn current_for(&self, a: &Scene) -> bool {
        self.shown
            .as_ref()
            .is_some_and(|(shown, _)| **shown == b_scene(&self.source, a))
    }

    /// The mode switches and the buttons that set B; "swap" edits `scene` (A).
    pub fn controls(&mut self, ui: &mut egui::Ui, scene: &mut Scene) {
        ui.horizontal_wrapped(|ui| {
            ui.label("A/B:");
            ui.selectable_value(&mut self.mode, AbMode::Off, "off")
                .on_hover_text("The scene alone");
            ui.selectable_value(&mut self.mode, AbMode::Wipe, "wipe")
                .on_hover_text("A left of the line, B right of it; drag the line");
            ui.selectable_value(&mut self.mode, AbMode::Difference, "|A - B|")
                .on_hover_text("The largest channel difference per pixel, in 8-bit steps");
            let mut set = |source: BSource, mode: &mut AbMode| {
                // A new B: the one asked for or on show is no longer it, even where A is unchanged.
                if self.source != source {
                    (self.b_for, self.asked, self.shown) = (None, None, None);
                }
                self.source = source;
                if *mode == AbMode::Off {
                    *mode = AbMode::Wipe;
                }
            };
            if ui
                .button("Snapshot as B")
                .on_hover_text("Keep the scene as it is now as B")
                .clicked()
            {
                set(BSource::Snapshot(Box::new(scene.clone())), &mut self.mode);
            }
            if ui
                .button("B: Phong/Blinn")
                .on_hover_text("B = A with the model switched")
                .clicked()
            {
                set(BSource::SwitchedModel, &mut self.mode);
            }
            if ui
                .button("B: vertex/fragment")
                .on_hover_text("B = A with per-vertex and per-fragment shading switched")
                .clicked()
            {
                set(BSource::SwitchedShading, &mut self.mode);
            }
            if ui
                .button("B: ground truth")
                .on_hover_text(
                    "B = A's exact picture: every sphere and patch ray-cast on the CPU, one sample per pixel \
                     (outlines differ where coverage decides, more with MSAA on); slow on large views",
                )
                .clicked()
            {
                set(BSource::Truth, &mut self.mode);
            }
            let swappable = self.source != BSource::Truth;
            if ui
                .add_enabled(swappable, egui::Button::new("swap"))
                .on_hover_text("Exchange A and B")
                .on_disabled_hover_text("The ground truth is no scene to edit")
                .clicked()
            {
                self.swap(scene);
            }
        });
    }

    /// Exchanges A and B: a snapshot becomes A (with A's camera) and A the snapshot; a variant
    /// is applied to A, so B shows the A that was.
    fn swap(&mut self, scene: &mut Scene) {
        let b = b_scene(&self.source, scene);
        if let BSource::Snapshot(snapshot) = &mut self.source {
            **snapshot = scene.clone();
        }
        *scene = b;
    }

    /// Asks for B once A's full frame is on show, takes B's picture, and paints B over the
    /// viewport (right of the wipe, or the heat map), with the wipe's handle and the labels.
    pub fn ui(&mut self, ui: &mut egui::Ui, viewport: &Viewport, a: &Arc<Scene>) {
        // B is drawn at the size A's full frame is: the view's, fitted to the device.
        let (Some(rect), Some(size)) = (viewport.rect(), viewport.drawn_size()) else {
            return;
        };
        if self.mode == AbMode::Off || viewport.over_budget() {
            return;
        }
        if !self.b_for.as_ref().is_some_and(|(for_a, _)| Arc::ptr_eq(for_a, a)) {
            self.b_for = Some((Arc::clone(a), Arc::new(b_scene(&self.source, a))));
        }
        let Some((_, b)) = self.b_for.clone() else { return };
        self.request(ui.ctx(), viewport, &b, size);
        self.receive(ui.ctx());
        let painter = ui.painter().with_clip_rect(rect);
        let palette = Palette::current(ui.ctx());
        let note = if self.current(a) { "" } else { " (drawing…)" };
        let b_label = match self.source {
            BSource::Snapshot(_) => format!("snapshot, {}{note}", describe(&b)),
            BSource::Truth => format!("ground truth{note}"),
            _ => format!("{}{note}", describe(&b)),
        };
        match self.mode {
            AbMode::Wipe => self.paint_wipe(ui, &palette, rect, &describe(a), &b_label),
            AbMode::Difference => {
                self.paint_heat(ui.ctx(), &painter, &palette, rect, viewport, a);
                let title = format!("|A - B|: A {} against B {b_label}", describe(a));
                let at = rect.left_top() + egui::vec2(8.0, 8.0);
                overlay::label(
                    &painter,
                    &palette,
                    at,
                    egui::Align2::LEFT_TOP,
                    title,
                    LABEL_TEXT,
                    palette.ink,
                );
            }
            AbMode::Off => {}
        }
    }

    /// The score of the |A − B| view on show: RMS and max in 8-bit steps over the objects.
    #[must_use]
    pub fn score(&self) -> Option<DifferenceScore> {
        self.heat.as_ref().and_then(|h| h.score)
    }

    /// Asks for B at A's full-frame size and samples, once A's full frame of `a` is on show.
    fn request(&mut self, ctx: &egui::Context, viewport: &Viewport, b: &Arc<Scene>, size: [u32; 2]) {
        let samples = viewport.full_samples();
        let asked = self
            .asked
            .as_ref()
            .is_some_and(|(s, sz, n)| Arc::ptr_eq(s, b) && *sz == size && *n == samples);
        let a_still = viewport.full_picture().is_some_and(|(s, image)| {
            viewport.showing(s) == Some((Quality::Full, true)) && image.size == [size[0] as usize, size[1] as usize]
        });
        if asked || !a_still {
            return;
        }
        let drawer = self
            .drawer
            .get_or_insert_with(|| Drawer::spawn("A/B view", viewport.context(), ctx.clone()));
        self.sequence += 1;
        drawer.request(Request {
            quality: Quality::Full,
            viewport: size,
            sequence: self.sequence,
            scene: Arc::clone(b),
            size,
            samples,
            truth: self.source == BSource::Truth,
        });
        self.asked = Some((Arc::clone(b), size, samples));
    }

    /// Puts B's finished picture on show.
    fn receive(&mut self, ctx: &egui::Context) {
        let Some(drawn) = self.drawer.as_ref().and_then(Drawer::take) else {
            return;
        };
        let Ok(image) = drawn.image else { return };
        let image = Arc::new(image);
        match &mut self.texture {
            Some(texture) => texture.set(Arc::clone(&image), egui::TextureOptions::LINEAR),
            None => {
                self.texture = Some(ctx.load_texture("A/B view B", Arc::clone(&image), egui::TextureOptions::LINEAR));
            }
        }
        self.shown = Some((drawn.request.scene, image));
    }

    /// B right of the wipe, the line and its handle (dragging it moves the wipe), and labels.
    fn paint_wipe(&mut self, ui: &mut egui::Ui, palette: &Palette, rect: egui::Rect, a: &str, b: &str) {
        let x = rect.min.x + self.wipe.clamp(0.0, 1.0) * rect.width();
        let painter = ui.painter().with_clip_rect(rect);
        if let Some(texture) = &self.texture {
            let right = egui::Rect::from_min_max(egui::pos2(x, rect.min.y), rect.max);
            let uv = egui::Rect::from_min_max(egui::pos2(self.wipe.clamp(0.0, 1.0), 0.0), egui::pos2(1.0, 1.0));
            painter.image(texture.id(), right, uv, egui::Color32::WHITE);
        }
        let handle = egui::Rect::from_center_size(egui::pos2(x, rect.center().y), egui::vec2(14.0, rect.height()));
        let response = ui
            .interact(handle, egui::Id::unique("A/B wipe"), egui::Sense::drag())
            .on_hover_cursor(egui::CursorIcon::ResizeHorizontal);
        if response.dragged()
            && let Some(at) = response.interact_pointer_pos()
        {
            self.wipe = ((at.x - rect.min.x) / rect.width()).clamp(0.0, 1.0);
        }
        let top = rect.min.y + 8.0;
        overlay::line(
            &painter,
            palette,
            [egui::pos2(x, rect.min.y), egui::pos2(x, rect.max.y)],
            2.0,
            palette.ink,
        );
        let handle = egui::pos2(x, rect.center().y);
        painter.circle_filled(handle, 8.0, palette.plate);
        overlay::ring(&painter, palette, handle, 8.0, 2.0, palette.ink);
        let (left, right) = (egui::Align2::RIGHT_TOP, egui::Align2::LEFT_TOP);
        overlay::label(
            &painter,
            palette,
            egui::pos2(x - 8.0, top),
            left,
            format!("A: {a}"),
            LABEL_TEXT,
            palette.ink,
        );
        overlay::label(
            &painter,
            palette,
            egui::pos2(x + 8.0, top),
            right,
            format!("B: {b}"),
            LABEL_TEXT,
            palette.ink,
        );
    }

    /// The heat map of |A − B| over the view, with its legend, once both pictures are of one
    /// size (made again only when either picture changes).
    fn paint_heat(
        &mut self,
        ctx: &egui::Context,
        painter: &egui::Painter,
        palette: &Palette,
        rect: egui::Rect,
        viewport: &Viewport,
        a: &Arc<Scene>,
    ) {
        let (Some((a_scene, a_image)), Some((_, b_image))) = (viewport.full_picture(), self.shown.as_ref()) else {
            return;
        };
        if !Arc::ptr_eq(a_scene, a) {
            return;
        }
        let fresh = self
            .heat
            .as_ref()
            .is_some_and(|h| Arc::ptr_eq(&h.a, a_image) && Arc::ptr_eq(&h.b, b_image));
        if !fresh {
            let Some(steps) = difference_steps(a_image.as_raw(), b_image.as_raw()) else {
                return;
            };
            let pixels = steps.into_iter().map(heat_color).collect();
            let image = egui::ColorImage::new(a_image.size, pixels);
            let texture = ctx.load_texture("A/B difference", image, egui::TextureOptions::NEAREST);
            let background = |scene: &Scene| {
                let [r, g, b, _] = crate::render::to_rgba8(scene.background);
                [r, g, b]
            };
            let b_background = self.b_for.as_ref().map_or(background(a), |(_, b)| background(b));
            let score = difference_score(a_image.as_raw(), b_image.as_raw(), [background(a), b_background]);
            self.heat = Some(Heat {
                a: Arc::clone(a_image),
                b: Arc::clone(b_image),
                texture,
                score,
            });
        }
        if let Some(heat) = &self.heat {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            painter.image(heat.texture.id(), rect, uv, egui::Color32::WHITE);
            heat_legend(painter, palette, rect, heat.score);
        }
    }
}

/// The heat map's legend in the view's lower left corner, on a plate: the score over the
/// objects, and one swatch per bin.
fn heat_legend(painter: &egui::Painter, palette: &Palette, rect: egui::Rect, score: Option<DifferenceScore>) {
    let font = egui::FontId::proportional(LABEL_TEXT - 1.0);
    let row = 1.4 * LABEL_TEXT;
    let origin = rect.left_bottom() + egui::vec2(14.0, -(2.0 * row + 10.0));
    // The swatches' row first, to learn how wide the plate must be.
    let mut shapes = Vec::new();
    let mut x = origin.x;
    for (k, &(from, _)) in HEAT_BINS.iter().enumerate() {
        let swatch = egui::Rect::from_min_size(egui::pos2(x, origin.y + row), egui::vec2(14.0, 14.0));
        let galley = painter.layout_no_wrap(heat_label(k), font.clone(), palette.ink);
        let text_at = egui::pos2(swatch.max.x + 4.0, swatch.center().y - 0.5 * galley.size().y);
        x = text_at.x + galley.size().x + 12.0;
        shapes.push((swatch, heat_color(from), text_at, galley));
    }
    let title = match score {
        Some(s) => format!(
            "difference in 8-bit steps (1/255): RMS {:.2}, max {} over the objects ({} px)",
            s.rms, s.max, s.pixels
        ),
        None => "difference in 8-bit steps (1/255): no object on show".to_owned(),
    };
    let title = painter.layout_no_wrap(title, font, palette.ink);
    let width = (x - origin.x).max(title.size().x);
    let plate = egui::Rect::from_min_size(origin, egui::vec2(width, 2.0 * row)).expand(6.0);
    painter.rect_filled(plate, 3.0, palette.plate);
    painter.galley(origin, title, palette.ink);
    for (swatch, color, text_at, galley) in shapes {
        painter.rect_filled(swatch, 0.0, color);
        painter.rect_stroke(
            swatch,
            0.0,
            egui::Stroke::new(1.0, palette.ink),
            egui::StrokeKind::Inside,
        );
        painter.galley(text_at, galley, palette.ink);
    }
}
