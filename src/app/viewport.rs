//! The central viewport: two drawing threads render the scene offscreen and egui shows the
//! latest picture; dragging orbits the camera, scrolling zooms. While anything changes a draft
//! thread draws without multisampling at the resolution the frame budget allows; once the scene
//! has been still for [`SETTLE`], a second thread draws the full-quality frame. The panel never
//! waits for either.

use std::collections::VecDeque;
use std::io::Write as _;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::{Quat, Vec3};

pub use super::drawer::Quality;
use super::drawer::{Drawer, Drawn, Request};
use crate::render::gpu::layout::{GpuFrame, GpuObject};
use crate::render::gpu::{GpuContext, LightingSpecialization, Offscreen};
use crate::scene::{Camera, Projection, Scene};

/// How long the scene must stay unchanged before the full-quality frame is drawn.
pub const SETTLE: Duration = Duration::from_millis(250);
/// Milliseconds a draft frame may take (drawn and read back). On a CPU rasterizer the draft
/// shares the cores with the window, whose own frame sets the rate: with the host busy, at
/// 10 ms a dragged slider on `scenes/sphere.toml` updated as often as an empty viewport (29 a
/// second under Xvfb, drafts at a quarter to 7/8 of the resolution), at 25 ms (sharper
/// drafts) 26, and on `scenes/teapot.toml` 30 against 25 (docs/performance.md, "The viewport"). On a GPU
/// a full-resolution draft fits either budget.
const DRAFT_BUDGET_MS: f64 = 10.0;
/// The smallest fraction of the viewport's resolution a draft is drawn at.
const MIN_DRAFT_SCALE: f32 = 0.25;
/// Draft scales are multiples of this, so the targets are not remade for every small change.
const DRAFT_SCALE_STEP: f32 = 0.125;
/// Weight of the newest draft in the running cost per pixel the draft scale follows: one draft
/// slowed by the window's frame (they share the cores) does not shrink the next one.
const DRAFT_COST_WEIGHT: f64 = 0.25;

/// The picture on show.
struct Shown {
    sequence: u64,
    scene: Arc<Scene>,
    size: [u32; 2],
    quality: Quality,
    uploaded: (Option<GpuFrame>, Vec<GpuObject>),
}

/// What decides whether a finished picture goes on show: what it shows and when it was asked.
struct Picture<'a> {
    scene: &'a Arc<Scene>,
    size: [u32; 2],
    quality: Quality,
    sequence: u64,
}

impl Picture<'_> {
    /// Whether this picture should replace `on_show`: of one scene and size, only the full
    /// picture replaces the draft (a draft asked for after the full frame, at a new draft scale,
    /// must not hide it, whichever comes first); otherwise the one asked for later wins.
    fn replaces(&self, on_show: &Picture<'_>) -> bool {
        if Arc::ptr_eq(self.scene, on_show.scene) && self.size == on_show.size {
            self.quality == Quality::Full && on_show.quality == Quality::Draft
        } else {
            self.sequence > on_show.sequence
        }
    }
}

/// The viewport's GPU state.
pub struct Viewport {
    /// On eframe's device, for screenshots and the comparison window's cells (4x MSAA).
    offscreen: Offscreen,
    /// Without multisampling, for screenshots while MSAA is off (made on first use).
    single_sample: Option<Offscreen>,
    context: GpuContext,
    draft: Drawer,
    full: Drawer,
    /// The picture on show (drawn by [`super::picture::PictureCallback`]).
    picture: Option<Arc<egui::ColorImage>>,
    shown: Option<Shown>,
    /// The last request to each drawer: the scene, the viewport size it was for, and the draft
    /// scale or whether MSAA was on.
    asked_draft: Option<(Arc<Scene>, [u32; 2], f32)>,
    asked_full: Option<(Arc<Scene>, [u32; 2], bool)>,
    /// The lighting of the last scene whose smallest draft the draft thread drew unseen
    /// ([`Viewport::warm_drafts`]): pipelines are built per lighting.
    warmed: Option<LightingSpecialization>,
    sequence: u64,
    /// When the scene or the size last changed.
    changed_at: Instant,
    last_seen: Option<(Arc<Scene>, [u32; 2])>,
    /// Running milliseconds per pixel of the drafts (see [`DRAFT_COST_WEIGHT`]); the draft
    /// scale follows from it and the viewport's size ([`draft_scale`]).
    draft_cost: Option<f64>,
    /// When recent pictures were put on show (for the updates-per-second label).
    updates: VecDeque<Instant>,
    /// Draw the full-quality frame with 4x MSAA.
    pub msaa: bool,
    /// The user's switch for the caption under the view (presentation mode shows it anyway).
    pub caption_switch: bool,
    /// Whether each object's material name is written under it (as `render --labels` does).
    pub labels: bool,
    /// The caption under the view this frame, if shown (the app sets it before [`Viewport::ui`]).
    pub caption: Option<String>,
    /// Milliseconds the last picture took (drawn and read back) on its thread.
    pub frame_ms: f64,
    triangles: usize,
    /// The surface point last clicked, for the inspector.
    pub inspected: Option<crate::report::Probe>,
    log: Option<(std::fs::File, Instant)>,
    /// Why the last picture could not be read back, if it could not.
    error: Option<String>,
    /// The last error eframe's device reported (a window over its largest texture fails the
    /// window's surface), shown in the status line instead of wgpu's panic.
    device_error: Arc<std::sync::Mutex<Option<String>>>,
    /// Why the scene is not drawn at all: it asks for more triangles than a frame's budget
    /// (the CLI's `check_frame_budget`), checked when the scene or the size changes.
    over_budget: Option<String>,
    /// Where the view was last laid out, in points.
    rect: Option<egui::Rect>,
    /// The renderer's view of the scene on show at that size, made once per frame.
    view: Option<crate::render::View>,
    /// The point light being dragged, if a drag began on its marker.
    dragged_light: Option<usize>,
    /// The last full-quality picture put on show, and its scene (the A/B view compares it).
    last_full: Option<(Arc<Scene>, Arc<egui::ColorImage>)>,
}

/// Size of the caption's text under the view, in points.
const CAPTION_TEXT: f32 = 26.0;
/// Height of the caption's band under the view, in points.
const CAPTION_BAND: f32 = 1.5 * CAPTION_TEXT + 8.0;

/// The caption `text` in large type, centred in `band` on the overlay's plate (cut with "…"
/// where the view is too narrow for it).
fn caption_band(ui: &mut egui::Ui, text: &str, band: egui::Rect) {
    let palette = super::overlay::Palette::current(ui.ctx());
    ui.painter().rect_filled(band, 0.0, palette.plate);
    let caption = egui::RichText::new(text).size(CAPTION_TEXT).color(palette.ink);
    ui.put(band, egui::Label::new(caption).truncate());
}

/// Radius of a point light's marker, in points.
const LIGHT_MARKER_RADIUS: f32 = 7.0;

impl Viewport {
    /// Builds the renderers: one on eframe's device, and two drawing threads each with a device
    /// of its own (eframe's when no other can be opened). `log`, if given, gets a line per
    /// picture put on show (seconds since start, quality, size, milliseconds) and one per UI
    /// frame (seconds since start, `Ui`).
    #[must_use]
    pub fn new(
        render_state: &eframe::egui_wgpu::RenderState,
        repaint: &egui::Context,
        log: Option<std::fs::File>,
    ) -> Self {
        let context = GpuContext {
            device: render_state.device.clone(),
            queue: render_state.queue.clone(),
            adapter: render_state.adapter.get_info(),
        };
        let own_device = || GpuContext::new().unwrap_or_else(|_| context.clone());
        let device_error = Arc::new(std::sync::Mutex::new(None));
        let reported = Arc::clone(&device_error);
        // wgpu's default handler panics on the main thread: a window dragged wider than the
        // device's largest texture would end the app at egui-wgpu's surface configuration.
        render_state.device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let first_line = e
                .to_string()
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("")
                .to_owned();
            *reported.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(format!("{first_line} ({e:?})"));
        }));
        super::picture::PictureResources::install(render_state);
        Self {
            offscreen: Offscreen::with_samples(context.clone(), 4),
            single_sample: None,
            draft: Drawer::spawn("viewport draft", own_device(), repaint.clone()),
            full: Drawer::spawn("viewport full", own_device(), repaint.clone()),
            context,
            picture: None,
            shown: None,
            asked_draft: None,
            asked_full: None,
            warmed: None,
            sequence: 0,
            changed_at: Instant::now(),
            last_seen: None,
            draft_cost: None,
            updates: VecDeque::new(),
            msaa: true,
            caption_switch: false,
            labels: false,
            caption: None,
            frame_ms: 0.0,
            triangles: 0,
            inspected: None,
            log: log.map(|file| (file, Instant::now())),
            error: None,
            device_error,
            over_budget: None,
            rect: None,
            view: None,
            dragged_light: None,
            last_full: None,
        }
    }

    /// The uniforms behind the picture on show: the frame and the objects.
    #[must_use]
    pub fn uploaded(&self) -> Option<(Option<GpuFrame>, &[GpuObject])> {
        self.shown.as_ref().map(|s| (s.uploaded.0, s.uploaded.1.as_slice()))
    }

    /// The quality of the picture on show, and whether it shows `scene`.
    #[must_use]
    pub fn showing(&self, scene: &Scene) -> Option<(Quality, bool)> {
        self.shown.as_ref().map(|s| (s.quality, *s.scene == *scene))
    }

    /// Whether either drawing thread still has work (the UI tests wait for it).
    #[must_use]
    pub fn busy(&self) -> bool {
        self.draft.busy() || self.full.busy()
    }

    /// Where the world point `p` lies on screen (points), projected with the view the renderer
    /// uses for the scene on show at the viewport's size; `None` behind the eye or before the
    /// first layout.
    #[must_use]
    pub fn screen_position(&self, p: Vec3) -> Option<egui::Pos2> {
        let (rect, view) = (self.rect?, self.view.as_ref()?);
        let pixel = view.pixel(p)?;
        Some(
            rect.min
                + egui::vec2(
                    pixel.x / view.width as f32 * rect.width(),
                    pixel.y / view.height as f32 * rect.height(),
                ),
        )
    }

    /// The last full-quality picture put on show, and the scene it shows.
    #[must_use]
    pub fn full_picture(&self) -> Option<(&Arc<Scene>, &Arc<egui::ColorImage>)> {
        self.last_full.as_ref().map(|(s, i)| (s, i))
    }

    /// Whether the full frame is drawn with 4x MSAA.
    #[must_use]
    pub fn full_samples(&self) -> u32 {
        if self.msaa { 4 } else { 1 }
    }

    /// The view the renderer uses for the scene on show at the viewport's size.
    #[must_use]
    pub fn view(&self) -> Option<&crate::render::View> {
        self.view.as_ref()
    }

    /// The size in pixels the viewport's full frame is drawn at: the view's, fitted within the
    /// drawing devices' largest texture.
    #[must_use]
    pub fn drawn_size(&self) -> Option<[u32; 2]> {
        let size = self.last_seen.as_ref()?.1;
        Some(fit_side(size, self.draft.max_side().min(self.full.max_side())))
    }

    /// Whether the scene is over the frame budget (and so not drawn).
    #[must_use]
    pub fn over_budget(&self) -> bool {
        self.over_budget.is_some()
    }

    /// The view's area on screen, once laid out.
    #[must_use]
    pub fn rect(&self) -> Option<egui::Rect> {
        self.rect
    }

    /// The offscreen renderer (the comparison window renders its cells with it).
    pub fn offscreen_mut(&mut self) -> &mut Offscreen {
        &mut self.offscreen
    }

    /// The device the viewport draws with, for work on other threads.
    #[must_use]
    pub fn context(&self) -> GpuContext {
        self.context.clone()
    }

    /// Renders `scene` offscreen at the viewport's last size and reads it back, with MSAA when
    /// the viewport's full frame has it.
    pub fn capture(&mut self, scene: &Scene) -> anyhow::Result<image::RgbaImage> {
        let [w, h] = self.last_seen.as_ref().map_or([800, 600], |d| d.1);
        let [w, h] = fit_side([w, h], self.context.max_side());
        crate::render::check_frame_budget(scene, w, h).map_err(anyhow::Error::msg)?;
        let offscreen = if self.msaa {
            &mut self.offscreen
        } else {
            let context = &self.context;
            self.single_sample
                .get_or_insert_with(|| Offscreen::with_samples(context.clone(), 1))
        };
        Ok(offscreen.render(scene, w, h)?)
    }

    /// Shows the viewport; edits `scene.camera` when the user orbits or zooms.
    pub fn ui(&mut self, ui: &mut egui::Ui, scene: &mut Scene, drawn: &Arc<Scene>, home: &Camera) {
        // The view takes the panel's width as it is before the status line: a line that
        // widened the panel with its text would change the view's size with every picture,
        // and a view whose size keeps changing never counts as still.
        let width = ui.available_width();
        ui.horizontal(|ui| {
            if ui.button("Reset view").clicked() {
                scene.camera = *home;
            }
            ui.checkbox(&mut self.msaa, "MSAA")
                .on_hover_text("4x multisampling for the still frame (never while dragging)");
            ui.checkbox(&mut self.caption_switch, "caption")
                .on_hover_text("What is on show, in large type under the view (always on in presentation mode)");
            ui.checkbox(&mut self.labels, "labels")
                .on_hover_text("Each object's material under it, as the Red Book plate names its teapots");
            ui.add(egui::Label::new(self.label()).truncate());
        });
        let band = if self.caption.is_some() { CAPTION_BAND } else { 0.0 };
        let (rect, response) = ui.allocate_exact_size(
            egui::vec2(width, (ui.available_height() - band).max(1.0)),
            egui::Sense::click_and_drag(),
        );
        if let Some(text) = &self.caption {
            caption_band(
                ui,
                text,
                egui::Rect::from_min_size(rect.left_bottom(), egui::vec2(width, band)),
            );
        }
        let pixels = rect.size() * ui.ctx().pixels_per_point();
        let size = [pixels.x.round().max(1.0) as u32, pixels.y.round().max(1.0) as u32];
        self.rect = Some(rect);
        let view = *self.view.insert(crate::render::View::new(drawn, size[0], size[1]));
        if response.drag_started() {
            self.dragged_light = ui
                .input(|i| i.pointer.press_origin())
                .and_then(|at| self.light_under(drawn, at));
        }
        if response.dragged() {
            match (self.dragged_light, response.interact_pointer_pos()) {
                (Some(k), Some(at)) => self.move_light(scene, drawn, k, at),
                _ => {
                    let delta = response.drag_delta();
                    orbit(&mut scene.camera, -0.01 * delta.x, -0.01 * delta.y);
                }
            }
        }
        if response.drag_stopped() {
            self.dragged_light = None;
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                zoom(&mut scene.camera, (-0.002 * scroll).exp());
            }
        }
        if response.clicked()
            && let Some(at) = response.interact_pointer_pos()
        {
            let local = (at - rect.min) * ui.ctx().pixels_per_point();
            self.inspected = crate::render::pick(drawn, &view, local.x, local.y).map(|(object, position, normal)| {
                crate::report::Probe {
                    position,
                    normal,
                    object,
                }
            });
        }
        let pointer_down = ui.input(|i| i.pointer.any_down());
        self.schedule(ui.ctx(), drawn, size, pointer_down);
        if let Some((file, start)) = &mut self.log {
            writeln!(file, "{:.4} Ui", start.elapsed().as_secs_f64()).ok();
        }
        if let Some(picture) = &self.picture {
            ui.painter().add(eframe::egui_wgpu::Callback::new_paint_callback(
                rect,
                super::picture::PictureCallback {
                    picture: Arc::clone(picture),
                },
            ));
        }
        self.light_markers(ui, drawn, rect);
        if self.labels {
            self.material_labels(ui, drawn, rect);
        }
    }

    /// Each object's material (its preset, or "object k") written under it, as `render
    /// --labels` writes the Red Book plate's.
    fn material_labels(&self, ui: &egui::Ui, scene: &Scene, rect: egui::Rect) {
        let painter = ui.painter().with_clip_rect(rect);
        let palette = super::overlay::Palette::current(ui.ctx());
        let down = -scene.camera.up.normalize_or_zero();
        for (k, object) in scene.objects.iter().enumerate() {
            let reach = object.label_drop();
            let Some(at) = self.screen_position(object.translate + reach * down) else {
                continue;
            };
            let name = object.label(k);
            super::overlay::label(
                &painter,
                &palette,
                at,
                egui::Align2::CENTER_TOP,
                name,
                13.0,
                palette.ink,
            );
        }
    }

    /// A marker at every point light in view, filled with its diffuse colour and labelled with
    /// its index (drag one to move it).
    fn light_markers(&self, ui: &egui::Ui, scene: &Scene, rect: egui::Rect) {
        let painter = ui.painter().with_clip_rect(rect);
        let palette = super::overlay::Palette::current(ui.ctx());
        for (k, light) in scene.lights.iter().enumerate() {
            let Some(at) = light.position.and_then(|p| self.screen_position(p)) else {
                continue;
            };
            painter.circle_filled(at, LIGHT_MARKER_RADIUS, light_color(light.diffuse));
            super::overlay::ring(&painter, &palette, at, LIGHT_MARKER_RADIUS, 2.0, palette.ink);
            let beside = at + egui::vec2(LIGHT_MARKER_RADIUS + 5.0, 0.0);
            let text = format!("light {k}");
            super::overlay::label(
                &painter,
                &palette,
                beside,
                egui::Align2::LEFT_CENTER,
                text,
                14.0,
                palette.ink,
            );
        }
    }

    /// The point light whose marker lies under `at` (points), if any.
    fn light_under(&self, scene: &Scene, at: egui::Pos2) -> Option<usize> {
        scene.lights.iter().position(|light| {
            light
                .position
                .and_then(|p| self.screen_position(p))
                .is_some_and(|marker| (marker - at).length() <= LIGHT_MARKER_RADIUS + 4.0)
        })
    }

    /// Moves point light `k` of `scene` under the pointer at `at`, in the screen plane at its
    /// depth (as `drawn` sees it).
    fn move_light(&self, scene: &mut Scene, drawn: &Scene, k: usize, at: egui::Pos2) {
        let (Some(rect), Some(view), Some(position)) = (
            self.rect,
            self.view.as_ref(),
            drawn.lights.get(k).and_then(|l| l.position),
        ) else {
            return;
        };
        let clip = view.clip(position);
        if clip.w <= 0.0 {
            return;
        }
        let local = at - rect.min;
        let ndc = Vec3::new(
            2.0 * local.x / rect.width() - 1.0,
            1.0 - 2.0 * local.y / rect.height(),
            clip.z / clip.w,
        );
        let moved = view.world_from_clip.project_point3(ndc);
        if let Some(light) = scene.lights.get_mut(k)
            && moved.is_finite()
        {
            let limit = Vec3::splat(crate::scene::MAX_COORDINATE);
            light.position = Some(moved.clamp(-limit, limit));
        }
    }

    /// While changing: "31 updates/s · draft at 50 % · 12.3 ms · 224 triangles · adapter"; when
    /// still: "full frame, MSAA · 93.0 ms · ...". The rate is shown only while pictures keep
    /// coming (every picture repaints the label), so it is never stale.
    fn label(&self) -> String {
        if let Some(e) = self
            .device_error
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .as_ref()
        {
            return format!("the GPU refused the window: {e}");
        }
        if let Some(e) = &self.over_budget {
            return format!("not drawn: {e}");
        }
        if let Some(e) = &self.error {
            return format!("the last frame could not be read back: {e}");
        }
        let quality = match self.shown.as_ref().map(|s| s.quality) {
            Some(Quality::Draft) => format!(
                "{} updates/s · draft at {:.0} %",
                self.updates.len(),
                100.0 * self.shown_scale()
            ),
            Some(Quality::Full) => {
                let msaa = if self.msaa { ", MSAA" } else { "" };
                match self.picture.as_ref().map(|p| p.size) {
                    Some([w, h]) if self.shown_scale() < 1.0 => format!(
                        "full frame{msaa} at {w}x{h}, scaled up: the GPU draws no side over {} pixels",
                        self.draft.max_side().min(self.full.max_side())
                    ),
                    _ => format!("full frame{msaa}"),
                }
            }
            None => "drawing…".to_owned(),
        };
        format!(
            "{quality} · {:.1} ms · {} triangles · {}",
            self.frame_ms, self.triangles, self.context.adapter.name
        )
    }

    /// The width of the picture on show over the viewport's it was drawn for (the draft scale
    /// it was drawn at, not the one the next draft will take).
    fn shown_scale(&self) -> f32 {
        match (&self.picture, &self.shown) {
            (Some(picture), Some(shown)) => picture.size[0] as f32 / shown.size[0].max(1) as f32,
            _ => 1.0,
        }
    }

    /// Takes finished pictures and asks for the next ones: a draft whenever the picture on show
    /// is not of the current scene and size, the full frame once they have been still.
    fn schedule(&mut self, ctx: &egui::Context, scene: &Arc<Scene>, size: [u32; 2], pointer_down: bool) {
        let now = Instant::now();
        let same = self
            .last_seen
            .as_ref()
            .is_some_and(|(s, sz)| Arc::ptr_eq(s, scene) && *sz == size);
        let fitted = fit_side(size, self.draft.max_side().min(self.full.max_side()));
        if !same {
            *self
                .device_error
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner) = None;
            self.changed_at = now;
            self.last_seen = Some((Arc::clone(scene), size));
            self.over_budget = crate::render::check_frame_budget(scene, fitted[0], fitted[1]).err();
            if self.over_budget.is_some() {
                // The last scene's picture would show under the new scene's marks.
                (self.picture, self.shown) = (None, None);
            }
        }
        for drawn in [self.draft.take(), self.full.take()].into_iter().flatten() {
            self.receive(drawn, now);
        }
        if self.over_budget.is_some() {
            return;
        }
        while self.updates.front().is_some_and(|t| now - *t > Duration::from_secs(1)) {
            self.updates.pop_front();
        }
        let current = self
            .shown
            .as_ref()
            .is_some_and(|s| Arc::ptr_eq(&s.scene, scene) && s.size == size);
        let scale = self.draft_cost.map_or(1.0, |cost| draft_scale(cost, fitted));
        let asked_draft = self
            .asked_draft
            .as_ref()
            .is_some_and(|(s, sz, asked)| Arc::ptr_eq(s, scene) && *sz == size && *asked == scale);
        if !current && !asked_draft {
            let draft = draft_size(fitted, scale);
            self.sequence += 1;
            self.draft.request(Request {
                quality: Quality::Draft,
                viewport: size,
                sequence: self.sequence,
                scene: Arc::clone(scene),
                size: draft,
                samples: 1,
                truth: false,
            });
            self.asked_draft = Some((Arc::clone(scene), size, scale));
        }
        let still = now - self.changed_at >= SETTLE && !pointer_down;
        let full_shown = current && self.shown.as_ref().is_some_and(|s| s.quality == Quality::Full);
        let asked_full = self
            .asked_full
            .as_ref()
            .is_some_and(|(s, sz, msaa)| Arc::ptr_eq(s, scene) && *sz == size && *msaa == self.msaa);
        if still && !full_shown && !asked_full {
            self.sequence += 1;
            self.full.request(Request {
                quality: Quality::Full,
                viewport: size,
                sequence: self.sequence,
                scene: Arc::clone(scene),
                size: fitted,
                samples: self.full_samples(),
                truth: false,
            });
            self.asked_full = Some((Arc::clone(scene), size, self.msaa));
        }
        if full_shown {
            self.warm_drafts(scene, size, fitted);
        }
        if !still {
            ctx.request_repaint_after(SETTLE.saturating_sub(now - self.changed_at) + Duration::from_millis(5));
        }
    }

    /// Once a full frame is on show, for each lighting the first time, has the draft thread
    /// draw the smallest draft unseen, so that the pipelines small drafts need are built before
    /// the next drag: an exact teapot takes one Newton step on meshes from level 9 up and two
    /// below, each a pipeline of its own (`render::teapot_newton_steps`), and building the
    /// other at the plate's first drag showed its first draft 0.4–0.5 s late (an empty Mesa
    /// shader cache).
    fn warm_drafts(&mut self, scene: &Arc<Scene>, size: [u32; 2], fitted: [u32; 2]) {
        let lighting = LightingSpecialization::of(scene);
        if self.warmed == Some(lighting) {
            return;
        }
        self.warmed = Some(lighting);
        self.draft.warm(Request {
            quality: Quality::Draft,
            viewport: size,
            sequence: self.sequence,
            scene: Arc::clone(scene),
            size: draft_size(fitted, MIN_DRAFT_SCALE),
            samples: 1,
            truth: false,
        });
    }

    /// Puts a finished picture on show unless a newer one, or the full picture of the same
    /// scene, already is; updates the drafts' running cost.
    fn receive(&mut self, drawn: Drawn, now: Instant) {
        let quality = drawn.request.quality;
        if quality == Quality::Draft {
            let [w, h] = drawn.request.size;
            let cost = drawn.ms / (f64::from(w) * f64::from(h)).max(1.0);
            self.draft_cost = Some(running_cost(self.draft_cost, cost));
        }
        let replaces = self.shown.as_ref().is_none_or(|s| {
            let on_show = Picture {
                scene: &s.scene,
                size: s.size,
                quality: s.quality,
                sequence: s.sequence,
            };
            let incoming = Picture {
                scene: &drawn.request.scene,
                size: drawn.request.viewport,
                quality,
                sequence: drawn.request.sequence,
            };
            incoming.replaces(&on_show)
        });
        if !replaces {
            return;
        }
        let image = match drawn.image {
            Ok(image) => image,
            Err(e) => {
                self.error = Some(e);
                return;
            }
        };
        self.error = None;
        // One picture in memory: the texture and the A/B view share it, uncopied.
        let image = Arc::new(image);
        if quality == Quality::Full {
            self.last_full = Some((Arc::clone(&drawn.request.scene), Arc::clone(&image)));
        }
        self.picture = Some(image);
        self.frame_ms = drawn.ms;
        self.triangles = drawn.triangles;
        self.updates.push_back(now);
        if let Some((file, start)) = &mut self.log {
            let [w, h] = drawn.request.size;
            writeln!(
                file,
                "{:.4} {quality:?} {w}x{h} {:.2}",
                (now - *start).as_secs_f64(),
                drawn.ms
            )
            .ok();
        }
        self.shown = Some(Shown {
            sequence: drawn.request.sequence,
            scene: drawn.request.scene,
            size: drawn.request.viewport,
            quality,
            uploaded: drawn.uploaded,
        });
    }
}

/// The drafts' running cost per pixel after one more that cost `cost` (the first sets it).
fn running_cost(previous: Option<f64>, cost: f64) -> f64 {
    previous.map_or(cost, |c| c + DRAFT_COST_WEIGHT * (cost - c))
}

/// A draft's size in pixels: the viewport's `size` at `scale`, at least one pixel a side.
fn draft_size(size: [u32; 2], scale: f32) -> [u32; 2] {
    size.map(|side| ((side as f32 * scale).round() as u32).max(1))
}

/// A light's colour for its marker: its intensity `rgb` scaled so the brightest channel is
/// full (a dim light is still seen), black for a dark one.
fn light_color(rgb: Vec3) -> egui::Color32 {
    let brightest = rgb.max_element();
    let shown = if brightest > 0.0 { rgb / brightest } else { Vec3::ZERO };
    let byte = |v: f32| (255.0 * v.clamp(0.0, 1.0)).round() as u8;
    egui::Color32::from_rgb(byte(shown.x), byte(shown.y), byte(shown.z))
}

/// `size` shrunk, keeping its shape, until no side is over `limit` (the device's largest
/// texture), at least one pixel a side.
fn fit_side(size: [u32; 2], limit: u32) -> [u32; 2] {
    let longest = size[0].max(size[1]);
    if longest <= limit {
        return size;
    }
    let scale = f64::from(limit) / f64::from(longest);
    size.map(|side| ((f64::from(side) * scale).floor() as u32).clamp(1, limit))
}

/// The fraction of a viewport of `viewport` pixels a draft is drawn at so that, at `ms_per_pixel`,
/// it takes at most [`DRAFT_BUDGET_MS`]: a multiple of [`DRAFT_SCALE_STEP`] between
/// [`MIN_DRAFT_SCALE`] and 1.
fn draft_scale(ms_per_pixel: f64, viewport: [u32; 2]) -> f32 {
    let full_ms = ms_per_pixel * f64::from(viewport[0]) * f64::from(viewport[1]);
    let scale = (DRAFT_BUDGET_MS / full_ms.max(1e-9)).sqrt() as f32;
    ((scale / DRAFT_SCALE_STEP).floor() * DRAFT_SCALE_STEP).clamp(MIN_DRAFT_SCALE, 1.0)
}

/// Turns the eye around the target: `yaw` about the up axis, `pitch` toward or away from it
/// (stopping short of the poles so up never becomes parallel to the view).
pub fn orbit(camera: &mut Camera, yaw: f32, pitch: f32) {
    let up = camera.up.normalize();
    let offset = camera.eye - camera.target;
    let turned = Quat::from_axis_angle(up, yaw) * offset;
    let right = turned.cross(up).normalize_or_zero();
    let tilted = Quat::from_axis_angle(right, pitch) * turned;
    if right != Vec3::ZERO && tilted.normalize().dot(up).abs() < 0.995 {
        camera.eye = camera.target + tilted;
    } else {
        camera.eye = camera.target + turned;
    }
}

/// Moves the eye toward the target by `factor` (orthographic: shrinks the visible height).
pub fn zoom(camera: &mut Camera, factor: f32) {
    match camera.projection {
        Projection::Perspective => {
            let offset = (camera.eye - camera.target) * factor;
            if offset.length() > 1e-2 && offset.length() < 1e4 {
                camera.eye = camera.target + offset;
            }
        }
        Projection::Orthographic => camera.ortho_height = (camera.ortho_height * factor).clamp(1e-2, 1e4),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(scene: &Arc<Scene>, quality: Quality, sequence: u64) -> Picture<'_> {
        Picture {
            scene,
            size: [640, 480],
            quality,
            sequence,
        }
    }

    #[test]
    fn a_light_marker_takes_its_lights_hue_at_full_brightness() {
        assert_eq!(light_color(Vec3::new(1.0, 1.0, 1.0)), egui::Color32::WHITE);
        assert_eq!(
            light_color(Vec3::new(0.2, 0.1, 0.0)),
            egui::Color32::from_rgb(255, 128, 0)
        );
        assert_eq!(
            light_color(Vec3::new(3.0, 0.0, 1.5)),
            egui::Color32::from_rgb(255, 0, 128)
        );
        assert_eq!(light_color(Vec3::ZERO), egui::Color32::BLACK);
    }

    #[test]
    fn a_viewport_over_the_device_limit_is_drawn_at_its_shape_within_it() {
        assert_eq!(fit_side([1280, 800], 8192), [1280, 800], "within the limit");
        assert_eq!(fit_side([8192, 100], 8192), [8192, 100], "at the limit");
        assert_eq!(fit_side([8700, 800], 8192), [8192, 753], "800 · 8192/8700 = 753.2");
        assert_eq!(fit_side([17000, 17000], 8192), [8192, 8192]);
        assert_eq!(fit_side([100_000, 1], 8192), [8192, 1], "never below one pixel");
    }

    #[test]
    fn the_draft_scale_fits_the_budget_at_the_running_cost() {
        let viewport = [800, 600];
        let at_budget = DRAFT_BUDGET_MS / (800.0 * 600.0);
        assert_eq!(draft_scale(0.0, viewport), 1.0, "free drafts");
        assert_eq!(
            draft_scale(0.9 * at_budget, viewport),
            1.0,
            "a full draft within the budget"
        );
        // 3.5 times the budget: √(1/3.5) = 0.53 of each side, down to a multiple of 1/8.
        assert_eq!(draft_scale(3.5 * at_budget, viewport), 0.5);
        assert_eq!(draft_scale(2.0 * at_budget, viewport), 0.625, "√(1/2) = 0.71");
        assert_eq!(
            draft_scale(1000.0 * at_budget, viewport),
            MIN_DRAFT_SCALE,
            "never below"
        );
    }

    #[test]
    fn one_slow_draft_moves_the_scale_by_one_step_at_most() {
        let viewport = [800, 600];
        // Steady drafts at a cost that asks for 0.8 of the resolution: drawn at 0.75.
        let steady = DRAFT_BUDGET_MS / (0.8f64.powi(2) * 800.0 * 600.0);
        let steady_drafts = |mut running: Option<f64>| {
            for _ in 0..10 {
                running = Some(running_cost(running, steady));
            }
            running.expect("ten drafts")
        };
        let settled = steady_drafts(None);
        assert_eq!(draft_scale(settled, viewport), 0.75);
        // One draft three times as slow (the window's frame took the cores): 0.625, where
        // following that draft alone would give √(1/3) · 0.8 = 0.46, three steps down.
        let after = running_cost(Some(settled), 3.0 * steady);
        assert!(
            (after - 1.5 * steady).abs() < 1e-12 * steady,
            "a quarter of the way: {after}"
        );
        assert_eq!(draft_scale(after, viewport), 0.625);
        // Back to steady drafts, the scale comes back.
        assert_eq!(draft_scale(steady_drafts(Some(after)), viewport), 0.75);
    }

    #[test]
    fn a_later_draft_never_hides_the_full_frame_of_the_same_scene() {
        let scene = Arc::new(Scene::default());
        let full = picture(&scene, Quality::Full, 7);
        let late_draft = picture(&scene, Quality::Draft, 8);
        assert!(!late_draft.replaces(&full), "a draft asked for after the full frame");
        assert!(full.replaces(&late_draft), "the full frame arriving after that draft");
        let early_draft = picture(&scene, Quality::Draft, 6);
        assert!(full.replaces(&early_draft));
        assert!(!early_draft.replaces(&full));
    }

    #[test]
    fn a_picture_of_a_newer_scene_replaces_an_older_one_of_any_quality() {
        let (old, new) = (Arc::new(Scene::default()), Arc::new(Scene::default()));
        let old_full = picture(&old, Quality::Full, 7);
        let new_draft = picture(&new, Quality::Draft, 9);
        assert!(new_draft.replaces(&old_full), "the edit shows at once, as a draft");
        assert!(
            !old_full.replaces(&new_draft),
            "a stale full frame arriving late is dropped"
        );
    }
}
