//! Editing habits: undo and redo of scene edits (a slider drag is one step; orbiting is not
//! an edit), keyboard shortcuts and their help window, presentation mode for a lecture hall,
//! the window title with the scene's name and an unsaved mark, and `.toml` files dropped on
//! the window.

use std::sync::Arc;

use egui::{Key, KeyboardShortcut, Modifiers};

use crate::scene::Scene;

/// A scene as an undo step: equal when everything but the camera is (orbit and zoom are views,
/// not edits). The `Arc` is the one the viewport draws, so feeding it costs no copy.
#[derive(Clone)]
pub struct Edit(pub Arc<Scene>);

impl PartialEq for Edit {
    fn eq(&self, other: &Self) -> bool {
        // Spelled out so that a new scene field must be placed here (or the build fails).
        let Scene {
            model,
            shading,
            convention,
            viewer,
            background,
            global_ambient,
            camera: _,
            lights,
            objects,
            terms,
            exposure,
        } = &*self.0;
        let o = &*other.0;
        *model == o.model
            && *shading == o.shading
            && *convention == o.convention
            && *viewer == o.viewer
            && *background == o.background
            && *global_ambient == o.global_ambient
            && *lights == o.lights
            && *objects == o.objects
            && *terms == o.terms
            && *exposure == o.exposure
    }
}

/// Seconds a scene must stay unchanged before it becomes an undo step (so one drag is one).
const STABLE_SECONDS: f32 = 0.5;

/// The undo history.
pub struct History {
    undoer: egui::util::undoer::Undoer<Edit>,
}

impl Default for History {
    fn default() -> Self {
        Self {
            undoer: egui::util::undoer::Undoer::with_settings(egui::util::undoer::Settings {
                max_undos: 200,
                stable_time: STABLE_SECONDS,
                auto_save_interval: 10.0,
            }),
        }
    }
}

impl History {
    /// Records `scene` as it is at `time` (seconds); call once per frame.
    pub fn feed(&mut self, time: f64, scene: &Arc<Scene>) {
        self.undoer.feed_state(time, &Edit(Arc::clone(scene)));
    }

    /// The scene before the last edit of `current`, keeping `current`'s camera.
    pub fn undo(&mut self, current: &Arc<Scene>) -> Option<Scene> {
        let camera = current.camera;
        self.undoer.undo(&Edit(Arc::clone(current))).map(|edit| Scene {
            camera,
            ..(*edit.0).clone()
        })
    }

    /// The scene the last undo went back from, keeping `current`'s camera.
    pub fn redo(&mut self, current: &Arc<Scene>) -> Option<Scene> {
        let camera = current.camera;
        self.undoer.redo(&Edit(Arc::clone(current))).map(|edit| Scene {
            camera,
            ..(*edit.0).clone()
        })
    }

    /// Whether there is an edit to undo from `current`.
    #[must_use]
    pub fn can_undo(&self, current: &Arc<Scene>) -> bool {
        self.undoer.has_undo(&Edit(Arc::clone(current)))
    }

    /// Whether there is an undone edit to redo from `current`.
    #[must_use]
    pub fn can_redo(&self, current: &Arc<Scene>) -> bool {
        self.undoer.has_redo(&Edit(Arc::clone(current)))
    }
}

/// What a shortcut asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Ctrl+Z.
    Undo,
    /// Ctrl+Shift+Z or Ctrl+Y.
    Redo,
    /// Ctrl+O: load the file named in the panel's box.
    Open,
    /// Ctrl+S: save to it.
    Save,
    /// Home: the camera back to where the scene put it.
    ResetView,
    /// M: Phong and Blinn.
    SwitchModel,
    /// V: per vertex and per fragment.
    SwitchShading,
    /// F12: a screenshot to the panel's screenshot path.
    Screenshot,
    /// P: hide or show the panel.
    TogglePanel,
    /// F11: presentation mode.
    Presentation,
    /// F1: the help window.
    Help,
}

/// Every shortcut: its keys as the help window writes them, the action, and when a text
/// field has the keyboard, whether it still applies (plain letters then type into the field).
pub const SHORTCUTS: [(&str, Action, bool); 12] = [
    ("Ctrl+Z", Action::Undo, true),
    ("Ctrl+Shift+Z", Action::Redo, true),
    ("Ctrl+Y", Action::Redo, true),
    ("Ctrl+O", Action::Open, true),
    ("Ctrl+S", Action::Save, true),
    ("Home", Action::ResetView, false),
    ("M", Action::SwitchModel, false),
    ("V", Action::SwitchShading, false),
    ("F12", Action::Screenshot, true),
    ("P", Action::TogglePanel, false),
    ("F11", Action::Presentation, true),
    ("F1", Action::Help, true),
];

/// The egui shortcut of a `SHORTCUTS` entry.
fn keys(text: &str) -> KeyboardShortcut {
    let (modifiers, key) = match text {
        "Ctrl+Z" => (Modifiers::COMMAND, Key::Z),
        "Ctrl+Shift+Z" => (Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
        "Ctrl+Y" => (Modifiers::COMMAND, Key::Y),
        "Ctrl+O" => (Modifiers::COMMAND, Key::O),
        "Ctrl+S" => (Modifiers::COMMAND, Key::S),
        "Home" => (Modifiers::NONE, Key::Home),
        "M" => (Modifiers::NONE, Key::M),
        "V" => (Modifiers::NONE, Key::V),
        "F12" => (Modifiers::NONE, Key::F12),
        "P" => (Modifiers::NONE, Key::P),
        "F11" => (Modifiers::NONE, Key::F11),
        _ => (Modifiers::NONE, Key::F1),
    };
    KeyboardShortcut::new(modifiers, key)
}

/// The actions whose shortcuts were pressed this frame (each consumed, so a text field does
/// not also get it). Ctrl+Shift+Z is tested before Ctrl+Z, which it contains.
pub fn pressed(ctx: &egui::Context) -> Vec<Action> {
    let typing = ctx.egui_wants_keyboard_input();
    let mut order: Vec<&(&str, Action, bool)> = SHORTCUTS.iter().collect();
    order.sort_by_key(|(text, ..)| std::cmp::Reverse(text.len()));
    order
        .into_iter()
        .filter(|(_, _, while_typing)| *while_typing || !typing)
        .filter(|(text, ..)| ctx.input_mut(|i| i.consume_shortcut(&keys(text))))
        .map(|&(_, action, _)| action)
        .collect()
}

/// The help window's text: every shortcut, and how to zoom the UI.
#[must_use]
pub fn help_lines() -> Vec<String> {
    let what = |action: Action| match action {
        Action::Undo => "undo the last edit (a slider drag is one)",
        Action::Redo => "redo",
        Action::Open => "load the scene file named in the panel",
        Action::Save => "save the scene to that file",
        Action::ResetView => "reset the view",
        Action::SwitchModel => "switch Phong / Blinn",
        Action::SwitchShading => "switch per vertex / per fragment",
        Action::Screenshot => "screenshot to the panel's path",
        Action::TogglePanel => "hide or show the panel",
        Action::Presentation => "presentation mode: large UI, light theme, no panel",
        Action::Help => "this window",
    };
    let mut lines: Vec<String> = SHORTCUTS
        .iter()
        .map(|&(keys, action, _)| format!("{keys:<14} {}", what(action)))
        .collect();
    lines.push("Ctrl+Plus / Ctrl+Minus / Ctrl+0   zoom the whole UI in, out, back".to_owned());
    lines.push("drag the view: orbit; scroll: zoom; click: inspect; drop a .toml: open it".to_owned());
    lines
}

/// UI zoom in presentation mode (a projector at the back of a hall).
pub const PRESENTATION_ZOOM: f32 = 1.6;

/// Presentation mode: on, a large UI and a light theme; off, back to the zoom and theme of
/// before.
pub fn set_presentation(ctx: &egui::Context, on: bool) {
    ctx.set_zoom_factor(if on { PRESENTATION_ZOOM } else { 1.0 });
    ctx.set_theme(if on { egui::Theme::Light } else { egui::Theme::Dark });
}

/// The window title: the scene's file name (or "untitled") and a `*` while it has unsaved
/// edits.
#[must_use]
pub fn title(file: Option<&str>, unsaved: bool) -> String {
    let name = file
        .and_then(|f| std::path::Path::new(f).file_name())
        .map_or_else(|| "untitled".to_owned(), |n| n.to_string_lossy().into_owned());
    format!("{name}{} - shading-explorer", if unsaved { " *" } else { "" })
}

/// The first `.toml` file dropped on the window this frame, if any.
#[must_use]
pub fn dropped_scene(ctx: &egui::Context) -> Option<std::path::PathBuf> {
    ctx.input(|i| {
        i.raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_path_buf())
            .find(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")))
    })
}
