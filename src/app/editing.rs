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
        same_edit(&self.0, &other.0)
    }
}

/// Whether `a` and `b` differ only in their camera (orbit and zoom are not edits).
#[must_use]
pub fn same_edit(a: &Scene, b: &Scene) -> bool {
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
    } = a;
    *model == b.model
        && *shading == b.shading
        && *convention == b.convention
        && *viewer == b.viewer
        && *background == b.background
        && *global_ambient == b.global_ambient
        && *lights == b.lights
        && *objects == b.objects
        && *terms == b.terms
        && *exposure == b.exposure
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

/// A shortcut with no modifier.
const fn plain(key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(Modifiers::NONE, key)
}

/// A shortcut with Ctrl (Cmd on a Mac).
const fn command(key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(Modifiers::COMMAND, key)
}

/// Every shortcut, the action, and whether it still applies while a text field has the
/// keyboard (plain letters then type into the field). Ctrl+Shift+Z comes before Ctrl+Z, which
/// would otherwise consume it.
pub const SHORTCUTS: [(KeyboardShortcut, Action, bool); 12] = [
    (
        KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z),
        Action::Redo,
        true,
    ),
    (command(Key::Z), Action::Undo, true),
    (command(Key::Y), Action::Redo, true),
    (command(Key::O), Action::Open, true),
    (command(Key::S), Action::Save, true),
    (plain(Key::Home), Action::ResetView, false),
    (plain(Key::M), Action::SwitchModel, false),
    (plain(Key::V), Action::SwitchShading, false),
    (plain(Key::F12), Action::Screenshot, true),
    (plain(Key::P), Action::TogglePanel, false),
    (plain(Key::F11), Action::Presentation, true),
    (plain(Key::F1), Action::Help, true),
];

/// The actions whose shortcuts were pressed this frame (each consumed, so a text field does
/// not also get it); no allocation unless one was.
pub fn pressed(ctx: &egui::Context) -> Vec<Action> {
    let typing = ctx.egui_wants_keyboard_input();
    SHORTCUTS
        .iter()
        .filter(|(_, _, while_typing)| *while_typing || !typing)
        .filter(|(keys, ..)| ctx.input_mut(|i| i.consume_shortcut(keys)))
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
        Action::Presentation => "presentation mode: large UI, light theme, caption, panel hidden (P shows it)",
        Action::Help => "this window",
    };
    let mut lines: Vec<String> = SHORTCUTS
        .iter()
        .map(|(keys, action, _)| {
            let keys = keys.format(&egui::ModifierNames::NAMES, false);
            format!("{keys:<14} {}", what(*action))
        })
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
