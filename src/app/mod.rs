//! The explorer app: a side panel that edits every parameter of the scene, and a viewport drawn
//! by the wgpu renderer. The UI edits the [`Scene`]; it never does lighting.

mod ab;
mod diagram;
mod dialog;
mod drawer;
mod editing;
mod event_loop;
mod hedgehog;
mod inspector;
mod inspector_window;
mod overlay;
mod panel;
mod picture;
mod saved;
mod studies;
mod viewport;

use std::path::PathBuf;
use std::sync::Arc;

use crate::scene::{self, Scene};
pub use ab::{AbMode, AbView, BSource, b_scene};
pub use dialog::{FileDialogs, Purpose};
pub use studies::{CompareWindow, SpeedWindow};
pub use viewport::{Quality, SETTLE, Viewport, orbit};

/// A scene to put in place of the one being edited.
pub enum Replacement {
    /// The scene file at this path.
    File(PathBuf),
    /// A built-in scene (a layout or a gallery case), opened untitled.
    Untitled {
        /// The scene.
        scene: Scene,
        /// What it is called in the panel ("Teapot", a gallery case's name).
        name: String,
        /// The gallery's one-line explanation, if it is a case.
        explanation: String,
    },
}

impl Replacement {
    /// How the question over unsaved edits names it.
    #[must_use]
    pub fn describe(&self) -> String {
        match self {
            Replacement::File(path) => path.display().to_string(),
            Replacement::Untitled { name, .. } => format!("\"{name}\""),
        }
    }
}

/// Key under which the scene is persisted (as scene-file TOML).
const STORAGE_KEY: &str = "scene";
/// The app's name for eframe: its window and its data folder.
const APP_ID: &str = "shading-explorer";

/// How the app was started.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Scene file to open.
    pub scene: Option<PathBuf>,
    /// Write a screenshot of the viewport here after the first frames, then exit.
    pub screenshot: Option<PathBuf>,
    /// Ignore and do not write the persisted state (tests, screenshots).
    pub ephemeral: bool,
    /// Append a line per picture the viewport puts on show to this file (seconds since start,
    /// draft or full, size, milliseconds) and one per UI frame: how the viewport's update rate
    /// is measured.
    pub frame_log: Option<PathBuf>,
    /// Set when the `--screenshot` could not be written, so the command exits non-zero.
    pub screenshot_failed: std::sync::Arc<std::sync::atomic::AtomicBool>,
    /// Folder of the session's scene file (default: eframe's data folder for the app).
    pub state_dir: Option<PathBuf>,
    /// A note for the status line from before the window opened (eframe's state refused).
    pub start_note: String,
}

/// Built-in layouts the objects section offers.
pub const LAYOUTS: [(&str, &str); 4] = [
    ("Sphere", include_str!("../../scenes/sphere.toml")),
    ("Teapot", include_str!("../../scenes/teapot.toml")),
    ("Both", ""),
    ("Red Book plate", include_str!("../../scenes/redbook-teapots.toml")),
];

/// The app: the scene being edited and what draws it.
pub struct ExplorerApp {
    /// The scene the panel edits.
    pub scene: Scene,
    /// The scene as last drawn; replaced (not cloned per frame) when `scene` changes.
    drawn: Arc<Scene>,
    /// The camera to go back to on "reset view".
    pub home_camera: scene::Camera,
    /// Index of the object the material and transform editors show.
    pub selected_object: usize,
    /// Index of the light whose editor is open.
    pub selected_light: usize,
    /// Path in the save/load box.
    pub file_path: String,
    /// Path in the screenshot box.
    pub screenshot_path: String,
    /// The last message for the user (load errors, saved files).
    pub status: String,
    /// The GPU viewport, `None` without a wgpu render state.
    pub viewport: Option<Viewport>,
    /// The comparison-grid window.
    pub compare: CompareWindow,
    /// The "Speed vs accuracy" window.
    pub speed: SpeedWindow,
    /// The one-line explanation of the gallery case on show, if any.
    pub explanation: String,
    /// The specular lobe plot's light angle and its cached best β.
    pub lobe: LobeView,
    /// The A/B view: B beside the scene, by a wipe or as a difference.
    pub ab: ab::AbView,
    /// The hedgehog overlay of the selected object's vertex normals.
    pub hedgehog: hedgehog::HedgehogView,
    /// The inspector's window and figures.
    pub inspector: inspector_window::InspectorWindow,
    options: Options,
    frames: u64,
    /// The session's scene file, `None` when ephemeral.
    saved: Option<saved::SavedScene>,
    /// The scene as the session began, to tell an edited scene from the one shown at start.
    initial_scene: Scene,
    /// Undo and redo of scene edits.
    history: editing::History,
    /// The scene as last loaded or saved, for the title's unsaved mark.
    clean: editing::Edit,
    /// The file the scene was last loaded from or saved to.
    scene_file: Option<Arc<str>>,
    /// The title last sent to the window.
    title: String,
    /// A scene replacement that waits for the user to discard unsaved edits.
    pending: Option<Replacement>,
    /// The native Open and Save dialogs.
    pub dialogs: dialog::FileDialogs,
    /// Whether this system can show them (checked once at start).
    pub dialogs_available: bool,
    /// Whether the side panel shows (P).
    pub panel_shown: bool,
    /// Presentation mode (F11): large UI, light theme, the caption, the panel hidden (P shows it).
    pub presentation: bool,
    /// Whether the panel showed when presentation mode began (it shows again when it ends).
    panel_before_presentation: bool,
    /// Whether the shortcuts window is open (F1).
    pub help_open: bool,
    /// Scene files last loaded or saved, newest first (kept in eframe's store).
    pub recent: Vec<String>,
}

/// eframe's storage key for the recent files, one path a line.
const RECENT_KEY: &str = "recent files";
/// How many recent files the panel offers.
const MAX_RECENT: usize = 8;

/// The specular lobe plot's state: its light angle from the normal, and the best-matching β
/// last computed (for which α and angle), so the study runs only when they change.
#[derive(Clone, Debug)]
pub struct LobeView {
    /// Whether its window is open.
    pub open: bool,
    /// The light's angle from n, in degrees.
    pub light_deg: f32,
    /// A β the window asked to set on the selected material ("Set β to the best").
    pub chosen: Option<f32>,
    best: Option<(f32, f32, f32)>,
}

impl Default for LobeView {
    fn default() -> Self {
        Self {
            open: false,
            light_deg: 30.0,
            chosen: None,
            best: None,
        }
    }
}

impl LobeView {
    /// The β whose lobes match `alpha`'s best on the two slices the window plots, for the current
    /// light angle (cached).
    pub fn best_beta(&mut self, alpha: f32) -> f32 {
        match self.best {
            Some((a, angle, beta)) if a == alpha && angle == self.light_deg => beta,
            _ => {
                let beta = crate::analysis::studies::best_beta_on_slices(alpha, self.light_deg);
                self.best = Some((alpha, self.light_deg, beta));
                beta
            }
        }
    }
}

/// The scene the app opens with, and a note for the user: the `--scene` file if given, else
/// the saved state of the last session, else the default scene. A file or saved state that
/// cannot be read gives the default scene and a note saying why.
#[must_use]
pub fn starting_scene(file: Option<&std::path::Path>, saved: Option<&str>) -> (Scene, String) {
    match (file, saved) {
        (Some(path), _) => scene::load(path).map_or_else(
            |e| (Scene::default(), format!("{e}; showing the default scene")),
            |scene| (scene, String::new()),
        ),
        (None, Some(text)) => scene::parse(text, "<saved state>").map_or_else(
            |e| {
                let note = format!("the saved state could not be read ({e}); showing the default scene");
                (Scene::default(), note)
            },
            |scene| (scene, String::new()),
        ),
        (None, None) => (Scene::default(), String::new()),
    }
}

impl ExplorerApp {
    /// Builds the app from eframe's creation context.
    #[must_use]
    pub fn new(cc: &eframe::CreationContext<'_>, options: Options) -> Self {
        let dir = (!options.ephemeral)
            .then(|| options.state_dir.clone().or_else(|| eframe::storage_dir(APP_ID)))
            .flatten();
        let (saved, restored) = dir.as_deref().map(saved::SavedScene::open).unzip();
        let restored = restored.unwrap_or_default();
        // Before the session file existed, eframe's own store held the scene.
        let legacy = (!options.ephemeral)
            .then(|| cc.storage.and_then(|s| s.get_string(STORAGE_KEY)))
            .flatten();
        let (scene, note) = match (options.scene.as_deref(), restored.scene) {
            (None, Some(scene)) => (scene, String::new()),
            (file, _) => starting_scene(file, legacy.as_deref()),
        };
        let mut status = [options.start_note.clone()]
            .into_iter()
            .chain(restored.note)
            .chain([note])
            .filter(|n| !n.is_empty())
            .collect::<Vec<_>>()
            .join("; ");
        let log = options
            .frame_log
            .as_ref()
            .and_then(|path| match std::fs::File::create(path) {
                Ok(file) => Some(file),
                Err(e) => {
                    status = format!("cannot write the frame log {}: {e}", path.display());
                    None
                }
            });
        let viewport = cc
            .wgpu_render_state
            .as_ref()
            .map(|state| Viewport::new(state, &cc.egui_ctx, log));
        if viewport.is_none() {
            status = "no wgpu render state: the viewport cannot draw (is a GPU driver installed?)".to_owned();
        }
        let file_path = options
            .scene
            .as_ref()
            .map_or_else(|| "scene.toml".to_owned(), |p| p.display().to_string());
        Self {
            home_camera: scene.camera,
            drawn: Arc::new(scene.clone()),
            initial_scene: scene.clone(),
            history: editing::History::default(),
            clean: editing::Edit(Arc::new(scene.clone())),
            scene_file: options.scene.as_ref().map(|p| Arc::from(p.display().to_string())),
            title: String::new(),
            pending: None,
            dialogs: dialog::FileDialogs::default(),
            dialogs_available: dialog::available(),
            panel_shown: true,
            presentation: false,
            panel_before_presentation: true,
            help_open: false,
            recent: (!options.ephemeral)
                .then(|| cc.storage.and_then(|s| s.get_string(RECENT_KEY)))
                .flatten()
                .map(|text| text.lines().map(str::to_owned).collect())
                .unwrap_or_default(),
            saved,
            scene,
            selected_object: 0,
            selected_light: 0,
            file_path,
            screenshot_path: "screenshot.png".to_owned(),
            status,
            viewport,
            compare: CompareWindow::default(),
            speed: SpeedWindow::default(),
            explanation: String::new(),
            lobe: LobeView::default(),
            hedgehog: hedgehog::HedgehogView::default(),
            ab: ab::AbView::default(),
            inspector: inspector_window::InspectorWindow::default(),
            options,
            frames: 0,
        }
    }

    /// Replaces the scene (after loading a file or a layout) and its home camera, and puts the
    /// view aids (the hedgehog, the inspected point, the A/B view) back to off: they were
    /// about the scene that went.
    pub fn set_scene(&mut self, scene: Scene) {
        self.explanation.clear();
        self.home_camera = scene.camera;
        self.scene = scene;
        self.selected_object = 0;
        self.selected_light = 0;
        self.hedgehog.shown = false;
        self.hedgehog.raw = false;
        self.ab.mode = AbMode::Off;
        if let Some(viewport) = self.viewport.as_mut() {
            viewport.inspected = None;
        }
    }

    /// Loads the scene in the file box; a bad file leaves the current scene and shows why.
    /// With unsaved edits it first asks whether to discard them.
    pub fn load_file(&mut self) {
        self.replace(Replacement::File(PathBuf::from(&self.file_path)));
    }

    /// Replaces the scene by `replacement`, first asking whether to discard unsaved edits.
    pub fn replace(&mut self, replacement: Replacement) {
        if self.unsaved() {
            self.pending = Some(replacement);
        } else {
            self.replace_now(replacement);
        }
    }

    /// Replaces the scene at once: a file is loaded and named; a built-in scene comes untitled,
    /// so that Save never writes it over the file that was open (or a shipped one).
    fn replace_now(&mut self, replacement: Replacement) {
        match replacement {
            Replacement::File(path) => self.load_now(&path),
            Replacement::Untitled {
                scene,
                name,
                explanation,
            } => {
                self.file_path.clear();
                self.scene_file = None;
                self.clean = editing::Edit(Arc::new(scene.clone()));
                self.set_scene(scene);
                self.explanation = explanation;
                self.status = format!("{name}, untitled: \"Save as…\" or a name in the file box keeps it");
            }
        }
    }

    /// Loads `path` at once.
    fn load_now(&mut self, path: &std::path::Path) {
        match scene::load(path) {
            Ok(scene) => {
                self.file_path = path.display().to_string();
                self.clean = editing::Edit(Arc::new(scene.clone()));
                self.scene_file = Some(Arc::from(self.file_path.as_str()));
                self.remember(self.file_path.clone());
                self.set_scene(scene);
                self.status = format!("loaded {}", self.file_path);
            }
            Err(e) => self.status = e.to_string(),
        }
    }

    /// Loads or saves the file a dialog chose, once it has answered.
    fn dialog_answered(&mut self) {
        match self.dialogs.answer() {
            Some((dialog::Purpose::Open, Some(path))) => self.replace(Replacement::File(path)),
            Some((dialog::Purpose::Save, Some(path))) => {
                self.file_path = path.display().to_string();
                self.save_file();
            }
            Some((_, None)) => self.status = "no file chosen".to_owned(),
            None => {}
        }
    }

    /// Puts `path` first among the recent files.
    fn remember(&mut self, path: String) {
        self.recent.retain(|p| *p != path);
        self.recent.insert(0, path);
        self.recent.truncate(MAX_RECENT);
    }

    /// Whether the scene has edits not in the file it came from (the camera aside).
    #[must_use]
    pub fn unsaved(&self) -> bool {
        !editing::same_edit(&self.clean.0, &self.scene)
    }

    /// Carries out a shortcut's action.
    fn act(&mut self, action: editing::Action, ctx: &egui::Context) {
        use editing::Action;
        match action {
            Action::Undo => {
                if let Some(scene) = self.history.undo(&self.drawn) {
                    self.scene = scene;
                }
            }
            Action::Redo => {
                if let Some(scene) = self.history.redo(&self.drawn) {
                    self.scene = scene;
                }
            }
            Action::Open => self.load_file(),
            Action::Save => self.save_file(),
            Action::ResetView => self.scene.camera = self.home_camera,
            Action::SwitchModel => {
                self.scene.model = match self.scene.model {
                    crate::shading::Model::Phong => crate::shading::Model::Blinn,
                    crate::shading::Model::Blinn => crate::shading::Model::Phong,
                };
            }
            Action::SwitchShading => {
                self.scene.shading = match self.scene.shading {
                    scene::ShadingFrequency::Vertex => scene::ShadingFrequency::Fragment,
                    _ => scene::ShadingFrequency::Vertex,
                };
            }
            Action::Screenshot => {
                let path = PathBuf::from(&self.screenshot_path);
                self.status = match self.screenshot(&path) {
                    Ok(()) => format!("wrote {}", path.display()),
                    Err(e) => format!("{e:#}"),
                };
            }
            Action::TogglePanel => self.panel_shown = !self.panel_shown,
            Action::Presentation => {
                self.presentation = !self.presentation;
                // The panel hides for the room and comes back as it was; P shows it meanwhile.
                if self.presentation {
                    self.panel_before_presentation = self.panel_shown;
                    self.panel_shown = false;
                } else {
                    self.panel_shown = self.panel_before_presentation;
                }
                editing::set_presentation(ctx, self.presentation);
            }
            Action::Help => self.help_open = !self.help_open,
        }
    }

    /// The shortcuts window, the question before a load discards edits, and the title.
    fn editing_windows(&mut self, ctx: &egui::Context) {
        let mut open = self.help_open;
        egui::Window::new("Keyboard shortcuts").open(&mut open).show(ctx, |ui| {
            for line in editing::help_lines() {
                ui.monospace(line);
            }
        });
        self.help_open = open;
        if let Some(pending) = self.pending.take() {
            let mut answer = None;
            egui::Window::new("Discard unsaved edits?")
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label(format!(
                        "Opening {} replaces the scene, whose edits are not saved.",
                        pending.describe()
                    ));
                    ui.horizontal(|ui| {
                        if ui.button("Discard and open").clicked() {
                            answer = Some(true);
                        }
                        if ui.button("Cancel").clicked() {
                            answer = Some(false);
                        }
                    });
                });
            match answer {
                Some(true) => self.replace_now(pending),
                Some(false) => {}
                None => self.pending = Some(pending),
            }
        }
        let title = editing::title(self.scene_file.as_deref(), self.unsaved());
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// The window's title as last set (the scene's name and the unsaved mark).
    #[must_use]
    pub fn window_title(&self) -> &str {
        &self.title
    }

    /// Writes the session file once an edit has settled ([`saved::SETTLE_SECONDS`] without a
    /// change), asking for a frame then, so an edit survives a `kill` even when no event
    /// follows it.
    fn save_session_soon(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        match self.saved.as_mut().and_then(|saved| saved.pending(&self.scene, now)) {
            Some(wait) if wait <= 0.0 => self.save_session(),
            Some(wait) => ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait)),
            None => {}
        }
    }

    /// Writes the scene for the next session (soon after each edit, and when eframe asks: on
    /// exit and every 30 s); a failure shows in the status line and on stderr, and the last
    /// good session file stays.
    pub fn save_session(&mut self) {
        let edited = self.scene != self.initial_scene;
        if let Some(saved) = self.saved.as_mut()
            && let Err(e) = saved.write(&self.scene, edited)
        {
            self.status = format!("cannot keep the scene for the next session: {e}");
            eprintln!("error: {}", self.status);
        }
    }

    /// Saves the scene to the file box's path.
    pub fn save_file(&mut self) {
        if self.file_path.trim().is_empty() {
            self.status =
                "not saved: the scene is untitled; type a file name in the Scene file box or use \"Save as…\""
                    .to_owned();
            return;
        }
        if let Err(e) = self.scene.validate() {
            self.status = format!("not saved: {e}");
            return;
        }
        self.status = match scene::save(&self.scene, std::path::Path::new(&self.file_path)) {
            Ok(()) => {
                self.clean = editing::Edit(Arc::new(self.scene.clone()));
                self.scene_file = Some(Arc::from(self.file_path.as_str()));
                self.remember(self.file_path.clone());
                format!("saved {}", self.file_path)
            }
            Err(e) => format!("cannot save {}: {e}", self.file_path),
        };
    }

    /// Writes the viewport, re-rendered offscreen at its size, to `path`.
    pub fn screenshot(&mut self, path: &std::path::Path) -> anyhow::Result<()> {
        let viewport = self
            .viewport
            .as_mut()
            .ok_or_else(|| anyhow::anyhow!("no GPU viewport to capture"))?;
        let image = viewport.capture(&self.scene)?;
        crate::io::write_png(&image, path)
    }

    /// The specular lobe window, for the selected object's material.
    fn lobe_window(&mut self, ctx: &egui::Context) {
        if !self.lobe.open || self.selected_object >= self.scene.objects.len() {
            return;
        }
        let material = self.scene.material(self.selected_object);
        let mut open = true;
        egui::Window::new("Specular lobe")
            .open(&mut open)
            .default_width(460.0)
            .show(ctx, |ui| panel::lobe_ui(&mut self.lobe, ui, &material));
        self.lobe.open = open;
        if let Some(beta) = self.lobe.chosen.take()
            && let Some(object) = self.scene.objects.get_mut(self.selected_object)
        {
            object.material.halfway_exponent = Some(beta.min(4.0 * scene::MAX_EXPONENT));
        }
    }
}

impl eframe::App for ExplorerApp {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.frames += 1;
        let ctx = ui.ctx().clone();
        for action in editing::pressed(&ctx) {
            self.act(action, &ctx);
        }
        // Undo, redo and the A/B swap replace the lists the selections index.
        self.selected_object = self.selected_object.min(self.scene.objects.len().saturating_sub(1));
        self.selected_light = self.selected_light.min(self.scene.lights.len().saturating_sub(1));
        if let Some(path) = editing::dropped_scene(&ctx) {
            // The file box takes the path once it loads: a cancelled question must not leave
            // it naming the file, which Ctrl+S would then write over.
            self.replace(Replacement::File(path));
        }
        self.dialog_answered();
        self.save_session_soon(&ctx);
        // Neither panel is filled: the window's clear colour is the panel colour already, and
        // lavapipe would shade those pixels again (the view's panel under the picture, too).
        let unfilled = |frame: egui::Frame| frame.fill(egui::Color32::TRANSPARENT);
        if self.panel_shown {
            egui::Panel::left("parameters")
                .frame(unfilled(egui::Frame::side_top_panel(ui.style())))
                .resizable(true)
                .default_size(330.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
                        .show(ui, |ui| panel::parameters_ui(self, ui));
                });
        }
        egui::CentralPanel::default()
            .frame(unfilled(egui::Frame::central_panel(ui.style())))
            .show(ui, |ui| {
                if *self.drawn != self.scene {
                    self.drawn = Arc::new(self.scene.clone());
                }
                self.history.feed(ui.input(|i| i.time), &self.drawn);
                match self.viewport.as_mut() {
                    Some(viewport) => {
                        let caption = self.presentation || viewport.caption_switch;
                        viewport.caption = caption.then(|| overlay::caption(&self.drawn, self.selected_object));
                        self.ab.controls(ui, &mut self.scene);
                        viewport.ui(ui, &mut self.scene, &self.drawn, &self.home_camera);
                        self.ab.ui(ui, viewport, &self.drawn);
                    }
                    None => {
                        ui.centered_and_justified(|ui| ui.label(&self.status));
                    }
                }
            });
        self.editing_windows(&ctx);
        if let Some(viewport) = self.viewport.as_mut()
            && let Some(object) = self.inspector.ui(&ctx, viewport, &self.drawn)
        {
            self.selected_object = object;
        }
        if let Some(viewport) = self.viewport.as_ref() {
            self.inspector.paint(&ctx, viewport);
        }
        if let Some(viewport) = self.viewport.as_ref() {
            self.hedgehog.paint(&ctx, viewport, &self.drawn, self.selected_object);
        }
        self.compare
            .ui(&ctx, &self.scene, self.viewport.as_mut().map(Viewport::offscreen_mut));
        self.speed.ui(&ctx, &self.scene, self.viewport.as_ref());
        self.lobe_window(&ctx);
        if let Some(path) = self.options.screenshot.clone()
            && self.frames == 4
        {
            match self.screenshot(&path) {
                Ok(()) => println!("wrote {}", path.display()),
                Err(e) => {
                    eprintln!("error: {e:#}");
                    self.options
                        .screenshot_failed
                        .store(true, std::sync::atomic::Ordering::Relaxed);
                }
            }
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        } else if self.options.screenshot.is_some() {
            ui.ctx().request_repaint();
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.save_session();
        if !self.options.ephemeral {
            storage.set_string(RECENT_KEY, self.recent.join("\n"));
        }
    }
}

/// Whether a window can be opened at all.
fn display_available() -> bool {
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
}

/// eframe's wgpu setup, asking for everything the adapter can do: eframe's default asks a GL
/// adapter (the fallback where Vulkan is missing) for WebGL 2's limits, which allow no storage
/// buffers, so the viewport's renderer could not be built on it.
fn wgpu_options() -> eframe::egui_wgpu::WgpuConfiguration {
    use eframe::egui_wgpu::{WgpuSetup, WgpuSetupCreateNew};
    let setup = WgpuSetupCreateNew {
        device_descriptor: std::sync::Arc::new(|adapter| wgpu::DeviceDescriptor {
            label: Some("shading-explorer window device"),
            required_limits: adapter.limits(),
            ..wgpu::DeviceDescriptor::default()
        }),
        ..WgpuSetupCreateNew::without_display_handle()
    };
    eframe::egui_wgpu::WgpuConfiguration {
        wgpu_setup: WgpuSetup::CreateNew(setup),
        ..eframe::egui_wgpu::WgpuConfiguration::default()
    }
}

/// Largest eframe state file (`app.ron`: the window, egui's memory, the recent files) read.
const MAX_STATE_BYTES: u64 = 16 << 20;
/// The file that reads as empty and takes any write.
const NULL_DEVICE: &str = if cfg!(windows) { "NUL" } else { "/dev/null" };

/// Why eframe's state file must not be read, if so: a FIFO would hang the start (and its
/// write at exit), and a device or a huge file would be read without end. The file is left as
/// it is; the note says what is not kept.
fn refused_state() -> Option<String> {
    let path = eframe::storage_dir(APP_ID)?.join("app.ron");
    let why = crate::io::check_regular(&path, MAX_STATE_BYTES).err()?;
    Some(format!(
        "the window's state {} is not read ({why}) and left as it is: the window's size, the recent files and the panel's layout are not kept this session",
        path.display()
    ))
}

/// Opens the window; returns an error (for one line on stderr) when there is no display.
pub fn run(options: Options) -> anyhow::Result<()> {
    let scene_file = options.scene.as_deref().map(|path| ("--scene", path));
    let outputs: Vec<_> = [
        ("--screenshot", &options.screenshot),
        ("--frame-log", &options.frame_log),
    ]
    .into_iter()
    .filter_map(|(flag, path)| Some((flag, path.as_deref()?)))
    .collect();
    crate::io::refuse_same_files(scene_file.as_slice(), &outputs)?;
    // A screenshot is a script's request: a scene that cannot be read fails it, rather than
    // a picture of the default scene (the window itself shows the note instead).
    if options.screenshot.is_some()
        && let Some(path) = &options.scene
    {
        scene::load(path)?;
    }
    if !display_available() {
        anyhow::bail!(
            "no display (DISPLAY is not set); render images without a window with `shading-explorer render SCENE -o OUT.png`"
        );
    }
    let ephemeral = options.ephemeral || options.screenshot.is_some();
    let state_note = refused_state();
    let options = Options {
        ephemeral,
        start_note: state_note.clone().unwrap_or_default(),
        ..options
    };
    let native = eframe::NativeOptions {
        // eframe reads its state with no check: refused, it reads and writes the null device.
        persistence_path: state_note.map(|_| PathBuf::from(NULL_DEVICE)),
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("shading-explorer"),
        persist_window: !ephemeral,
        wgpu_options: wgpu_options(),
        ..eframe::NativeOptions::default()
    };
    let failed = std::sync::Arc::clone(&options.screenshot_failed);
    event_loop::run(
        APP_ID,
        native,
        Box::new(move |cc| Ok(Box::new(ExplorerApp::new(cc, options)))),
    )
    .map_err(|e| {
        anyhow::anyhow!(
            "cannot open the window: {e}; the app draws with Vulkan, so a driver must be installed \
             (without a GPU, Mesa's lavapipe: `apt-get install mesa-vulkan-drivers`); \
             `shading-explorer render SCENE -o OUT.png` works without a window"
        )
    })?;
    if failed.load(std::sync::atomic::Ordering::Relaxed) {
        anyhow::bail!("the screenshot was not written");
    }
    Ok(())
}
