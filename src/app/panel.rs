//! The side panel: every parameter of the lecture's model, each shown with its symbol.

use glam::Vec3;

use super::dialog::Purpose;
use super::{ExplorerApp, LAYOUTS, Replacement};
use crate::geometry::NormalMethod;
use crate::scene::{
    self, LightSpec, LightTermSwitches, MAX_LIGHTS, MAX_OBJECTS, MAX_TESSELLATION, MIN_TESSELLATION, MaterialSpec,
    ObjectSpec, Scene, ShadingFrequency, Shape, Terms, Tessellation, ViewerMode,
};
use crate::shading::{Convention, Model, attenuation};

/// The whole panel.
pub fn parameters_ui(app: &mut ExplorerApp, ui: &mut egui::Ui) {
    file_ui(app, ui);
    if !app.status.is_empty() {
        ui.colored_label(ui.visuals().warn_fg_color, &app.status);
    }
    if let Err(e) = app.scene.validate() {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!("not a valid scene: {e} (drawn as the core's contract handles it; saving waits until it is fixed)"),
        );
    }
    ui.separator();
    let clean = std::sync::Arc::clone(&app.clean.0);
    // Both are shared, so the panel takes them without copying a string or a scene a frame.
    let path = app.scene_file.clone();
    let file = path.as_deref().map(|p| FileScene {
        scene: &clean,
        name: file_name(p),
    });
    // In the lecture's order: the model and its terms, the material, the lights; the rest
    // under "More". Each section remembers whether it was open (egui keeps it with the window).
    model_ui(&mut app.scene, ui);
    ui.separator();
    egui::CollapsingHeader::new("Material")
        .default_open(true)
        .show(ui, |ui| selected_material_ui(app, ui, file));
    egui::CollapsingHeader::new("Lights")
        .default_open(true)
        .show(ui, |ui| lights_ui(app, ui, file));
    egui::CollapsingHeader::new("More").default_open(false).show(ui, |ui| {
        scene_settings_ui(&mut app.scene, ui, file);
        ui.separator();
        studies_ui(app, ui);
        ui.separator();
        objects_ui(app, ui);
    });
}

fn file_ui(app: &mut ExplorerApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let label = ui.label("Scene file");
        // A fixed width: a field that fills the row would push the panel wider every frame.
        ui.add(egui::TextEdit::singleline(&mut app.file_path).desired_width(150.0))
            .labelled_by(label.id);
        let mut chosen = None;
        ui.add_enabled_ui(!app.recent.is_empty(), |ui| {
            egui::ComboBox::from_label("recent")
                .selected_text("open…")
                .show_ui(ui, |ui| {
                    for path in &app.recent {
                        if ui.selectable_label(false, path.as_str()).clicked() {
                            chosen = Some(path.clone());
                        }
                    }
                });
        });
        if let Some(path) = chosen {
            // The file box takes the path once it loads (a cancelled question leaves it be).
            app.replace(Replacement::File(path.into()));
        }
    });
    ui.horizontal(|ui| {
        dialog_buttons(app, ui);
        if ui
            .button("Load")
            .on_hover_text("Ctrl+O: the file box's path; or drop a .toml file on the window")
            .clicked()
        {
            app.load_file();
        }
        if ui
            .button("Save")
            .on_hover_text("Ctrl+S: to the file box's path")
            .clicked()
        {
            app.save_file();
        }
    });
    ui.horizontal(|ui| {
        let (can_undo, can_redo) = (app.history.can_undo(&app.drawn), app.history.can_redo(&app.drawn));
        if ui
            .add_enabled(can_undo, egui::Button::new("Undo"))
            .on_hover_text("Ctrl+Z")
            .clicked()
        {
            app.act(super::editing::Action::Undo, ui.ctx());
        }
        if ui
            .add_enabled(can_redo, egui::Button::new("Redo"))
            .on_hover_text("Ctrl+Shift+Z or Ctrl+Y")
            .clicked()
        {
            app.act(super::editing::Action::Redo, ui.ctx());
        }
        if ui.button("Help").on_hover_text("F1: the keyboard shortcuts").clicked() {
            app.help_open = true;
        }
        let button = ui.button("Screenshot").on_hover_text("F12");
        if button.clicked() {
            app.act(super::editing::Action::Screenshot, ui.ctx());
        }
        ui.add(egui::TextEdit::singleline(&mut app.screenshot_path).desired_width(110.0))
            .labelled_by(button.id);
    });
}

/// "Open…" and "Save as…": the native dialogs, or why there are none here.
fn dialog_buttons(app: &mut ExplorerApp, ui: &mut egui::Ui) {
    let enabled = app.dialogs_available && !app.dialogs.is_open();
    let why = if app.dialogs_available {
        "a dialog is open"
    } else {
        "no file dialog on this system (it needs an XDG desktop portal or zenity): type the path in the file box, or drop a file on the window"
    };
    for (label, purpose, what) in [
        ("Open…", Purpose::Open, "choose a scene file to load"),
        ("Save as…", Purpose::Save, "choose where to save the scene"),
    ] {
        let button = ui
            .add_enabled(enabled, egui::Button::new(label))
            .on_hover_text(what)
            .on_disabled_hover_text(why);
        if button.clicked() {
            app.dialogs.open(purpose, app.file_path.clone().into(), ui.ctx());
        }
    }
}

fn studies_ui(app: &mut ExplorerApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let mut chosen = None;
        egui::ComboBox::from_label("failure gallery")
            .selected_text("choose a case")
            .show_ui(ui, |ui| {
                for (i, (name, _)) in scene::GALLERY.iter().enumerate() {
                    if ui.selectable_label(false, *name).clicked() {
                        chosen = Some(i);
                    }
                }
            });
        if let Some(i) = chosen {
            match scene::gallery_scene(i) {
                Ok(scene) => app.replace(Replacement::Untitled {
                    scene,
                    name: scene::GALLERY[i].0.to_owned(),
                    explanation: scene::explanation(scene::GALLERY[i].1).to_owned(),
                }),
                Err(e) => app.status = e,
            }
        }
    });
    if !app.explanation.is_empty() {
        ui.label(egui::RichText::new(&app.explanation).italics());
    }
    ui.horizontal(|ui| {
        if ui.button("Compare parameters…").clicked() {
            app.compare.open = true;
        }
        if ui.button("Speed vs accuracy…").clicked() {
            app.speed.open = true;
        }
        if ui.button("Specular lobe…").clicked() {
            app.lobe.open = true;
        }
    });
}

/// A swatch of `color` (each channel clamped to [0, 1]): shown, not edited (egui's picker
/// popup needs glyphs the shipped font lacks; the numbers beside it edit the value).
fn swatch(ui: &mut egui::Ui, color: Vec3, tooltip: &str) {
    let [r, g, b] = color
        .clamp(Vec3::ZERO, Vec3::ONE)
        .to_array()
        .map(|c| (c * 255.0).round() as u8);
    let (rect, response) = ui.allocate_exact_size(egui::vec2(28.0, 16.0), egui::Sense::hover());
    ui.painter().rect_filled(rect, 3.0, egui::Color32::from_rgb(r, g, b));
    ui.painter().rect_stroke(
        rect,
        3.0,
        egui::Stroke::new(1.0, egui::Color32::GRAY),
        egui::StrokeKind::Inside,
    );
    response.on_hover_text(tooltip);
}

/// The scene file the panel's fields can be reset to: the scene as last loaded or saved.
#[derive(Clone, Copy)]
struct FileScene<'a> {
    scene: &'a Scene,
    name: &'a str,
}

/// What a field resets to: its default, and the value in the scene file where it has one.
#[derive(Clone, Copy)]
struct Reset<'a> {
    default: Vec3,
    file: Option<(Vec3, &'a str)>,
}

impl<'a> Reset<'a> {
    fn to(default: Vec3) -> Self {
        Self { default, file: None }
    }

    /// Also to the value `pick` finds in `file`, if it finds one.
    fn or_file(self, file: Option<FileScene<'a>>, pick: impl FnOnce(&Scene) -> Option<Vec3>) -> Self {
        let file = file.and_then(|f| pick(f.scene).map(|v| (v, f.name)));
        Self { file, ..self }
    }
}

/// The short name of a scene file path, for menus.
fn file_name(path: &str) -> &str {
    std::path::Path::new(path)
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or(path)
}

/// R, G and B of `value` as three numbers in [0, `max`] (the validator's range), with a swatch;
/// double-clicking the label resets the value to its default, and its right-click menu to the
/// default or to the value in the scene file.
fn channels_ui(ui: &mut egui::Ui, label: &str, value: &mut Vec3, max: f32, tooltip: &str, reset: Reset<'_>) {
    ui.horizontal(|ui| {
        let name = ui.add(egui::Label::new(label).sense(egui::Sense::click()));
        let default = reset.default;
        let reset_text = format!("Reset to the default ({}, {}, {})", default.x, default.y, default.z);
        if name.double_clicked() {
            *value = default;
        }
        name.clone()
            .on_hover_text(format!("{tooltip}\n(double-click or right-click: reset)"))
            .context_menu(|ui| {
                if ui.button(&reset_text).clicked() {
                    *value = default;
                    ui.close();
                }
                if let Some((v, file)) = reset.file {
                    let text = format!("Reset to {file}'s value ({}, {}, {})", v.x, v.y, v.z);
                    if ui.button(text).clicked() {
                        *value = v;
                        ui.close();
                    }
                }
            });
        swatch(ui, *value / value.max_element().max(1.0), tooltip);
        for (c, channel) in [&mut value.x, &mut value.y, &mut value.z]
            .into_iter()
            .zip(["R", "G", "B"])
        {
            ui.add(egui::DragValue::new(c).speed(0.005).range(0.0..=max).max_decimals(3))
                .labelled_by(name.id)
                .on_hover_text(format!("{label} {channel}, in [0, {max}]"));
        }
    });
}

/// A coefficient k in [0, 1] per channel.
fn rgb_ui(ui: &mut egui::Ui, label: &str, value: &mut Vec3, tooltip: &str, reset: Reset<'_>) {
    channels_ui(ui, label, value, 1.0, tooltip, reset);
}

/// An intensity I: R, G and B in [0, MAX_INTENSITY], with a swatch of its hue.
fn intensity_ui(ui: &mut egui::Ui, label: &str, value: &mut Vec3, tooltip: &str, reset: Reset<'_>) {
    channels_ui(ui, label, value, scene::MAX_INTENSITY, tooltip, reset);
}

fn vec3_ui(ui: &mut egui::Ui, label: &str, value: &mut Vec3, speed: f64, tooltip: &str) {
    ui.horizontal(|ui| {
        let name = ui.label(label);
        name.clone().on_hover_text(tooltip);
        for c in [&mut value.x, &mut value.y, &mut value.z] {
            ui.add(egui::DragValue::new(c).speed(speed).max_decimals(3))
                .labelled_by(name.id);
        }
    });
}

/// The model, the shading frequency, the terms and the exposure: the lecture's first switches.
fn model_ui(scene: &mut Scene, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label("Model");
        ui.radio_value(&mut scene.model, Model::Phong, "Phong (v·r)^α")
            .on_hover_text("S = max(v·r, 0)^α, with the mirror direction r = 2(l·n)n − l");
        ui.radio_value(&mut scene.model, Model::Blinn, "Blinn (n·h)^β")
            .on_hover_text("modified Phong: S = max(n·h, 0)^β, with the halfway vector h = (l + v)/|l + v|");
    });
    ui.horizontal(|ui| {
        ui.label("Shading");
        ui.radio_value(&mut scene.shading, ShadingFrequency::Vertex, "per vertex (Gouraud)")
            .on_hover_text("I is computed at the vertices and interpolated across each triangle");
        ui.radio_value(&mut scene.shading, ShadingFrequency::Fragment, "per fragment")
            .on_hover_text("I is computed at every pixel, from the normal the method gives there");
        ui.radio_value(&mut scene.shading, ShadingFrequency::Normals, "normals")
            .on_hover_text("each fragment's normal n as the colour (n + 1)/2: x red, y green, z blue");
    });
    terms_ui(ui, &mut scene.terms);
    ui.horizontal(|ui| {
        let label = ui.label("exposure");
        ui.add(
            egui::Slider::new(&mut scene.exposure, scene::MIN_EXPOSURE..=scene::MAX_EXPOSURE)
                .logarithmic(true)
                .max_decimals(3),
        )
        .labelled_by(label.id)
        .on_hover_text("a display aid: every colour times this before clamping, so dim terms show (1 = off; eval never applies it)");
    });
}

/// The scene's settings beyond the model: the convention, the viewer, the global ambient and
/// the background.
fn scene_settings_ui(scene: &mut Scene, ui: &mut egui::Ui, file: Option<FileScene<'_>>) {
    ui.horizontal(|ui| {
        ui.label("Convention");
        ui.radio_value(&mut scene.convention, Convention::Lecture, "lecture")
            .on_hover_text("I = k_a I_a + f(d) (k_d I_d max(l·n, 0) + k_s I_s S)");
        ui.radio_value(&mut scene.convention, Convention::OpenGl, "OpenGL (f(d) on k_a I_a)")
            .on_hover_text("I = f(d) (k_a I_a + k_d I_d max(l·n, 0) + k_s I_s S), as fixed-function OpenGL");
    });
    ui.horizontal(|ui| {
        ui.label("Viewer");
        ui.radio_value(&mut scene.viewer, ViewerMode::Local, "local")
            .on_hover_text("v points from each surface point to the eye");
        ui.radio_value(&mut scene.viewer, ViewerMode::Infinite, "infinite")
            .on_hover_text("v is the one direction toward the eye at every point (GL_LIGHT_MODEL_LOCAL_VIEWER off)");
    });
    intensity_ui(
        ui,
        "A (global ambient)",
        &mut scene.global_ambient,
        "A: the global ambient light, added as k_a A to every object",
        Reset::to(scene::DEFAULT_GLOBAL_AMBIENT).or_file(file, |f| Some(f.global_ambient)),
    );
    rgb_ui(
        ui,
        "background",
        &mut scene.background,
        "the colour where no object is",
        Reset::to(scene::DEFAULT_BACKGROUND).or_file(file, |f| Some(f.background)),
    );
}

/// The scene's term switches (the slide "Adding up the Components"), each with "alone".
fn terms_ui(ui: &mut egui::Ui, terms: &mut Terms) {
    ui.horizontal(|ui| {
        ui.label("Terms");
        ui.checkbox(&mut terms.ambient, "ambient")
            .on_hover_text("k_a A and every light's k_a I_a");
        ui.checkbox(&mut terms.diffuse, "diffuse")
            .on_hover_text("every light's k_d I_d max(l·n, 0)");
        ui.checkbox(&mut terms.specular, "specular")
            .on_hover_text("every light's k_s I_s S");
        ui.checkbox(&mut terms.emission, "emission")
            .on_hover_text("every material's emission e");
    });
    ui.horizontal(|ui| {
        ui.label("alone:");
        let alone = |ambient, diffuse, specular, emission| Terms {
            ambient,
            diffuse,
            specular,
            emission,
        };
        for (label, only) in [
            ("ambient", alone(true, false, false, false)),
            ("diffuse", alone(false, true, false, false)),
            ("specular", alone(false, false, true, false)),
            ("all", Terms::default()),
        ] {
            if ui
                .selectable_label(*terms == only, label)
                .on_hover_text(format!("show {label} only"))
                .clicked()
            {
                *terms = only;
            }
        }
    });
}

/// "Add" (up to `max` items; selects the new one) and "Remove" (the selected one) buttons for a
/// list, and `selected` kept inside it.
fn add_remove_ui<T>(
    ui: &mut egui::Ui,
    items: &mut Vec<T>,
    selected: &mut usize,
    max: usize,
    add_label: &str,
    new_item: impl FnOnce() -> T,
) {
    if ui
        .add_enabled(items.len() < max, egui::Button::new(add_label))
        .clicked()
    {
        items.push(new_item());
        *selected = items.len() - 1;
    }
    if ui.add_enabled(!items.is_empty(), egui::Button::new("Remove")).clicked() {
        items.remove((*selected).min(items.len() - 1));
        *selected = selected.saturating_sub(1);
    }
    *selected = (*selected).min(items.len().saturating_sub(1));
}

fn lights_ui(app: &mut ExplorerApp, ui: &mut egui::Ui, file: Option<FileScene<'_>>) {
    let scene = &mut app.scene;
    ui.horizontal(|ui| {
        ui.strong(format!("Lights ({})", scene.lights.len()));
        add_remove_ui(
            ui,
            &mut scene.lights,
            &mut app.selected_light,
            MAX_LIGHTS,
            "Add",
            || LightSpec::point(Vec3::new(-4.0, 3.0, 4.0)),
        );
    });
    if scene.lights.is_empty() {
        return;
    }
    ui.horizontal_wrapped(|ui| {
        for i in 0..scene.lights.len() {
            ui.selectable_value(&mut app.selected_light, i, format!("light {i}"));
        }
    });
    let distances = object_distances(scene);
    let index = app.selected_light;
    let light = &mut scene.lights[index];
    let mut directional = light.direction.is_some();
    ui.horizontal(|ui| {
        ui.radio_value(&mut directional, false, "point");
        ui.radio_value(&mut directional, true, "directional");
    });
    match (directional, light.position, light.direction) {
        (true, Some(p), None) => (light.position, light.direction) = (None, Some(p)),
        (false, None, Some(d)) => (light.position, light.direction) = (Some(d), None),
        _ => {}
    }
    if let Some(p) = light.position.as_mut() {
        vec3_ui(
            ui,
            "position",
            p,
            0.05,
            "the point light's position; l = (position − p)/|position − p|, d = |position − p|",
        );
    }
    if let Some(d) = light.direction.as_mut() {
        vec3_ui(
            ui,
            "direction (toward the light)",
            d,
            0.02,
            "a light at infinity: l is this direction, normalized, at every point, and f(d) = 1",
        );
    }
    intensity_ui(
        ui,
        "I_a",
        &mut light.ambient,
        "I_a: ambient intensity, lighting k_a I_a",
        Reset::to(LightSpec::default().ambient).or_file(file, |f| f.lights.get(index).map(|l| l.ambient)),
    );
    intensity_ui(
        ui,
        "I_d",
        &mut light.diffuse,
        "I_d: diffuse intensity, lighting k_d I_d max(l·n, 0)",
        Reset::to(LightSpec::default().diffuse).or_file(file, |f| f.lights.get(index).map(|l| l.diffuse)),
    );
    intensity_ui(
        ui,
        "I_s",
        &mut light.specular,
        "I_s: specular intensity, lighting k_s I_s max(v·r, 0)^α",
        Reset::to(LightSpec::default().specular).or_file(file, |f| f.lights.get(index).map(|l| l.specular)),
    );
    let mut switches = light.terms.unwrap_or_default();
    ui.horizontal(|ui| {
        ui.label("this light's terms");
        ui.checkbox(&mut switches.ambient, "ambient").on_hover_text("k_a I_a");
        ui.checkbox(&mut switches.diffuse, "diffuse")
            .on_hover_text("k_d I_d max(l·n, 0)");
        ui.checkbox(&mut switches.specular, "specular")
            .on_hover_text("k_s I_s S");
    });
    light.terms = (switches != LightTermSwitches::default()).then_some(switches);
    if light.position.is_some() {
        attenuation_ui(ui, &mut light.attenuation, distances);
    }
}

/// Nearest and farthest object centre from the lights, for the f(d) plot's range.
fn object_distances(scene: &Scene) -> (f32, f32) {
    let mut range = (f32::INFINITY, 0.0f32);
    for light in &scene.lights {
        let Some(p) = light.position else { continue };
        for object in &scene.objects {
            let d = (object.translate - p).length();
            range = (range.0.min(d), range.1.max(d));
        }
    }
    if range.0.is_finite() { range } else { (0.0, 10.0) }
}

fn attenuation_ui(ui: &mut egui::Ui, abc: &mut Vec3, (near, far): (f32, f32)) {
    ui.horizontal(|ui| {
        let name = ui.label("f(d) = 1/(a + b d + c d²)").id;
        ui.add(
            egui::DragValue::new(&mut abc.x)
                .prefix("a ")
                .speed(0.01)
                .range(0.0..=scene::MAX_ATTENUATION_COEFFICIENT),
        )
        .labelled_by(name)
        .on_hover_text(format!(
            "a: the constant part of the denominator, in [0, {}] (a = b = c = 0: f(d) is capped at {})",
            scene::MAX_ATTENUATION_COEFFICIENT,
            crate::shading::MAX_ATTENUATION
        ));
        ui.add(
            egui::DragValue::new(&mut abc.y)
                .prefix("b ")
                .speed(0.005)
                .range(0.0..=scene::MAX_ATTENUATION_COEFFICIENT),
        )
        .labelled_by(name)
        .on_hover_text(format!(
            "b: the part that grows with the distance d to the light, in [0, {}]",
            scene::MAX_ATTENUATION_COEFFICIENT
        ));
        ui.add(
            egui::DragValue::new(&mut abc.z)
                .prefix("c ")
                .speed(0.002)
                .range(0.0..=scene::MAX_ATTENUATION_COEFFICIENT),
        )
        .labelled_by(name)
        .on_hover_text(format!(
            "c: the part that grows with d² (the inverse-square law), in [0, {}]",
            scene::MAX_ATTENUATION_COEFFICIENT
        ));
    });
    let d_max = (far * 1.5).max(1.0);
    let points: Vec<[f64; 2]> = (0..=64)
        .map(|i| {
            let d = d_max * i as f32 / 64.0;
            [f64::from(d), f64::from(attenuation(*abc, d))]
        })
        .collect();
    // Scaled to the curve's own range from 0, so a flat f = 1 reads as 1.
    let top = points.iter().map(|p| p[1]).fold(0.0, f64::max).max(1e-6) * 1.15;
    let near_f = f64::from(attenuation(*abc, near));
    let far_f = f64::from(attenuation(*abc, far));
    egui_plot::Plot::new("attenuation")
        .height(100.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_y(0.0)
        .include_y(top)
        .include_x(0.0)
        .include_x(f64::from(d_max))
        .x_axis_label("d")
        .y_axis_label("f(d)")
        .show(ui, |plot| {
            plot.line(egui_plot::Line::new("f(d)", egui_plot::PlotPoints::from(points)));
            // One label where the nearest and farthest objects coincide; otherwise one each,
            // at two heights so that close marks do not run their labels together.
            let marks: &[(&str, f32, f64, egui::Align2, f64)] = if far - near < 0.05 * d_max {
                &[("objects", near, near_f, egui::Align2::LEFT_TOP, 0.98)]
            } else {
                &[
                    ("nearest", near, near_f, egui::Align2::RIGHT_TOP, 0.98),
                    ("farthest", far, far_f, egui::Align2::LEFT_TOP, 0.7),
                ]
            };
            for &(name, d, f, anchor, height) in marks {
                plot.vline(egui_plot::VLine::new(format!("{name} object"), f64::from(d)));
                plot.text(
                    egui_plot::Text::new(
                        name,
                        egui_plot::PlotPoint::new(f64::from(d), top * height),
                        format!("{name}: f = {f:.2}"),
                    )
                    .anchor(anchor),
                );
            }
        });
}

/// The selected object's material, with the object picker where there are several.
fn selected_material_ui(app: &mut ExplorerApp, ui: &mut egui::Ui, file: Option<FileScene<'_>>) {
    if app.scene.objects.is_empty() {
        ui.label("no objects (add one under More)");
        return;
    }
    if app.scene.objects.len() > 1 {
        object_picker(app, ui, "material's object");
    }
    let index = app.selected_object;
    let in_file = file
        .and_then(|f| f.scene.objects.get(index))
        .and_then(|o| o.material.resolve());
    material_ui(
        ui,
        &mut app.scene.objects[index].material,
        in_file.map(|m| (m, file.map_or("", |f| f.name))),
    );
}

/// A menu of the scene's objects that sets the selected one; `salt` tells its copies apart.
fn object_picker(app: &mut ExplorerApp, ui: &mut egui::Ui, salt: &str) {
    ui.horizontal(|ui| {
        let label = ui.label("object");
        egui::ComboBox::from_id_salt(salt)
            .selected_text(object_name(
                &app.scene.objects[app.selected_object],
                app.selected_object,
            ))
            .show_ui(ui, |ui| {
                for (i, o) in app.scene.objects.iter().enumerate() {
                    ui.selectable_value(&mut app.selected_object, i, object_name(o, i));
                }
            })
            .response
            .labelled_by(label.id);
    });
}

/// The objects: the built-in layouts, adding and removing, and the selected one's shape,
/// tessellation, normal method, hedgehog and transform.
fn objects_ui(app: &mut ExplorerApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        ui.strong("Objects");
        for (name, text) in LAYOUTS {
            if ui.button(name).clicked() {
                let layout = if text.is_empty() {
                    Ok(Scene::default())
                } else {
                    scene::parse(text, name)
                };
                match layout {
                    Ok(scene) => app.replace(Replacement::Untitled {
                        scene,
                        name: name.to_owned(),
                        explanation: String::new(),
                    }),
                    Err(e) => app.status = e.to_string(),
                }
            }
        }
    });
    let scene = &mut app.scene;
    ui.horizontal(|ui| {
        add_remove_ui(
            ui,
            &mut scene.objects,
            &mut app.selected_object,
            MAX_OBJECTS,
            "Add sphere",
            ObjectSpec::default,
        );
    });
    if scene.objects.is_empty() {
        return;
    }
    object_picker(app, ui, "object");
    let object = &mut app.scene.objects[app.selected_object];
    ui.horizontal(|ui| {
        ui.radio_value(&mut object.shape, Shape::Sphere, "sphere");
        ui.radio_value(&mut object.shape, Shape::Teapot, "teapot");
        ui.radio_value(&mut object.shape, Shape::Plane, "plane");
    });
    tessellation_ui(ui, object);
    let methods = object.shape.normal_methods();
    if !methods.contains(&object.normals) {
        object.normals = NormalMethod::Exact;
    }
    let shape = object.shape;
    if shape == Shape::Plane {
        ui.label(format!("normals: {}", normal_label(shape, object.normals)));
    } else {
        egui::ComboBox::from_label("normals")
            .selected_text(normal_label(shape, object.normals))
            .show_ui(ui, |ui| {
                for &n in methods {
                    ui.selectable_value(&mut object.normals, n, normal_label(shape, n));
                }
            });
    }
    ui.horizontal(|ui| {
        ui.checkbox(&mut app.hedgehog.shown, "hedgehog")
            .on_hover_text("Draw this object's vertex normals as quills, coloured by their angle to the exact normal; degenerate points (the sphere's poles, the teapot's collapsed edges) are ringed");
        ui.add_enabled(app.hedgehog.shown, egui::Checkbox::new(&mut app.hedgehog.raw, "raw formula"))
            .on_hover_text("At degenerate points also draw what the raw n = dp/du × dp/dv gives (zero or rounding noise) beside the handled limit normal");
    });
    vec3_ui(
        ui,
        "translate",
        &mut object.translate,
        0.02,
        "T of the object's T·R·S; normals are carried by the inverse transpose of R·S",
    );
    ui.horizontal(|ui| {
        let name = ui.label("scale");
        for (c, axis) in [&mut object.scale.x, &mut object.scale.y, &mut object.scale.z]
            .into_iter()
            .zip(["x", "y", "z"])
        {
            ui.add(
                egui::DragValue::new(c)
                    .speed(0.01)
                    .range(scene::MIN_SCALE..=scene::MAX_SCALE)
                    .max_decimals(3),
            )
            .labelled_by(name.id)
            .on_hover_text(format!(
                "S along {axis}, in [{}, {}]: unequal scales show why normals need the inverse transpose",
                scene::MIN_SCALE,
                scene::MAX_SCALE
            ));
        }
    });
    vec3_ui(
        ui,
        "rotate °",
        &mut object.rotate_deg,
        0.5,
        "R of T·R·S: rotations about x, then y, then z, in degrees",
    );
}

/// Room a slider row leaves beside the slider for its number and its name, in points.
const SLIDER_LABELS: f32 = 90.0;
/// A logarithmic slider for an exponent in [0, `max`] as wide as the panel. Its number box
/// keeps typed entry (double-click) and fine drags: dragged, it moves at the slider's rate at
/// the value, and with Shift held at a tenth of it (egui's own rule).
fn exponent_slider(ui: &mut egui::Ui, value: &mut f32, max: f32, name: &str) -> egui::Response {
    // In a scope of its own: the width must not reach the sliders after it.
    ui.scope(|ui| {
        ui.spacing_mut().slider_width = (ui.available_width() - SLIDER_LABELS).max(100.0);
        ui.add(
            egui::Slider::new(value, 0.0..=max)
                .logarithmic(true)
                .smallest_positive(0.1)
                .text(name),
        )
    })
    .inner
}

/// How the panel names normal `method` on `shape`.
fn normal_label(shape: Shape, method: NormalMethod) -> &'static str {
    match (shape, method) {
        (Shape::Plane, _) => "cross product (p2 - p0) × (p1 - p0)",
        (Shape::Sphere, NormalMethod::Exact) => "exact (ray/sphere per fragment)",
        (Shape::Teapot, NormalMethod::Exact) => "exact (ray/patch per fragment)",
        (Shape::Sphere, NormalMethod::Gradient) => "gradient n = p, interpolated",
        (Shape::Teapot, NormalMethod::Gradient | NormalMethod::Parametric) => "patch partials, interpolated",
        (Shape::Sphere, NormalMethod::Parametric) => "parametric dp/du × dp/dv",
        (_, NormalMethod::Averaged) => "averaged faces",
        (_, NormalMethod::Face) => "face (flat)",
    }
}

/// The specular lobe plots: Phong's (v·r)^α and Blinn's (n·h)^β against the view angle in the
/// plane of l and n and across it through r, for the selected material and a light angle of the
/// user's choosing, with the β that matches α best on those two slices beside the current β,
/// both scored, and a button that sets it.
pub fn lobe_ui(lobe: &mut super::LobeView, ui: &mut egui::Ui, material: &crate::shading::Material) {
    use crate::analysis::studies::{lobes, lobes_across, slices_rmse};
    ui.horizontal(|ui| {
        let label = ui.label("light from n");
        ui.add(egui::Slider::new(&mut lobe.light_deg, 0.0..=89.0).suffix("°"))
            .labelled_by(label.id)
            .on_hover_text("the angle between l and n");
    });
    let (alpha, beta) = (material.shininess, material.halfway_exponent);
    let best = lobe.best_beta(alpha);
    let light = lobe.light_deg;
    ui.label(format!(
        "α = {alpha:.4}, β = {beta:.4} (β/α = {:.2}); best β on the two slices plotted: {best:.1} (β/α = {:.2})",
        beta / alpha.max(1e-6),
        best / alpha.max(1e-6)
    ));
    ui.label(format!(
        "RMS difference from Phong over both slices: {:.4} at β = {beta:.1}, {:.4} at the best β",
        slices_rmse(alpha, beta, light),
        slices_rmse(alpha, best, light)
    ));
    if ui
        .button("Set β to the best")
        .on_hover_text("The selected material's β becomes the best one (\"match α\" off)")
        .clicked()
    {
        lobe.chosen = Some(best);
    }
    ui.label(
        "The best β is the one whose lobes are nearest Phong's over both slices below. In the plane of l and n the \
         halfway angle is half the angle between r and v, so β ≈ 4α matches there; across the plane it is not, and \
         at grazing lights β = 4α draws a lobe of another shape.",
    );
    lobe_plot(
        ui,
        "in the plane of l and n: view angle from n",
        (&lobes(alpha, beta, light), &lobes(alpha, best, light)),
        Some(-light),
    );
    lobe_plot(
        ui,
        "across that plane, through r: view angle from r",
        (&lobes_across(alpha, beta, light), &lobes_across(alpha, best, light)),
        None,
    );
}

/// One slice of the lobes: Phong, Blinn at the material's β and at the best β (`curves`, with
/// `own` and `matched` Blinn), against the view angle named by `axis`, in degrees; `mirror`
/// marks r where the slice has it off the centre.
fn lobe_plot(
    ui: &mut egui::Ui,
    axis: &str,
    (own, matched): (&crate::analysis::studies::Lobes, &crate::analysis::studies::Lobes),
    mirror: Option<f32>,
) {
    let line = |name: &str, points: &[(f64, f64)]| {
        egui_plot::Line::new(
            name.to_owned(),
            points
                .iter()
                .map(|&(x, y)| [x, y])
                .collect::<egui_plot::PlotPoints<'_>>(),
        )
    };
    egui_plot::Plot::new(axis)
        .height(170.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_y(0.0)
        .include_y(1.0)
        .x_axis_label(format!("{axis} (°)"))
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| [15.0, 45.0, 90.0]))
        .x_axis_formatter(|mark, _| format!("{}°", mark.value))
        .legend(egui_plot::Legend::default().position(egui_plot::Corner::RightTop))
        .show(ui, |plot| {
            plot.line(line("Phong (v·r)^α", &own.phong));
            plot.line(line("Blinn (n·h)^β", &own.blinn));
            plot.line(line("Blinn at the best β", &matched.blinn));
            if let Some(r) = mirror {
                plot.vline(egui_plot::VLine::new("mirror direction r", f64::from(r)));
            }
        });
}

fn object_name(object: &ObjectSpec, index: usize) -> String {
    let preset = object.material.preset.as_deref().unwrap_or(scene::DEFAULT_PRESET);
    format!("{index}: {:?}, {preset}", object.shape)
}

fn tessellation_ui(ui: &mut egui::Ui, object: &mut ObjectSpec) {
    ui.horizontal(|ui| {
        let mut auto = object.tessellation == Tessellation::Auto;
        let checkbox = ui
            .checkbox(&mut auto, "auto tessellation")
            .on_hover_text("the coarsest level whose outline stays within half a pixel (and, for interpolated normals, whose shading error stays under 0.7 of a step); off: the level beside it")
            .id;
        let mut level = match object.tessellation {
            Tessellation::Level(l) => l,
            Tessellation::Auto => 16,
        };
        let slider = ui
            .add_enabled(
                !auto,
                egui::Slider::new(&mut level, MIN_TESSELLATION..=MAX_TESSELLATION).logarithmic(true),
            )
            .labelled_by(checkbox)
            .on_hover_text(format!(
                "a fixed level in [{MIN_TESSELLATION}, {MAX_TESSELLATION}]: sphere bands, or quads along each side of a teapot patch"
            ));
        object.tessellation = if auto && !slider.changed() {
            Tessellation::Auto
        } else {
            Tessellation::Level(level)
        };
    });
}

/// The material's preset and fields; `in_file` is the material in the scene file, to reset to.
fn material_ui(ui: &mut egui::Ui, spec: &mut MaterialSpec, in_file: Option<(crate::shading::Material, &str)>) {
    let mut material = spec
        .resolve()
        .unwrap_or_else(|| scene::preset_material(scene::DEFAULT_PRESET).expect("the default preset exists"));
    let current = spec.preset.clone().unwrap_or_else(|| scene::DEFAULT_PRESET.to_owned());
    let mut chosen = current.clone();
    // Modified: a value other than the preset's own (a shipped scene that writes the preset's
    // values out in full is not).
    let modified = scene::preset_material(&current).is_none_or(|preset| preset != material);
    let shown = if modified {
        format!("{current} (modified)")
    } else {
        current.clone()
    };
    let mut reset = false;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("preset")
            .selected_text(shown)
            .show_ui(ui, |ui| {
                for name in scene::preset_names() {
                    ui.selectable_value(&mut chosen, name.to_owned(), name);
                }
            });
        reset = ui
            .add_enabled(modified, egui::Button::new("reset"))
            .on_hover_text(format!("Every field back to {current}'s"))
            .clicked();
    });
    if reset || chosen != current {
        *spec = MaterialSpec::from_preset(&chosen);
        return;
    }
    let before = material;
    let preset = scene::preset_material(&current).unwrap_or(before);
    rgb_ui(
        ui,
        "k_a",
        &mut material.ambient,
        "k_a: ambient reflection, in k_a I_a and k_a A",
        Reset {
            default: preset.ambient,
            file: in_file.map(|(m, name)| (m.ambient, name)),
        },
    );
    rgb_ui(
        ui,
        "k_d",
        &mut material.diffuse,
        "k_d: diffuse reflection, in k_d I_d max(l·n, 0)",
        Reset {
            default: preset.diffuse,
            file: in_file.map(|(m, name)| (m.diffuse, name)),
        },
    );
    rgb_ui(
        ui,
        "k_s",
        &mut material.specular,
        "k_s: specular reflection, in k_s I_s max(v·r, 0)^α",
        Reset {
            default: preset.specular,
            file: in_file.map(|(m, name)| (m.specular, name)),
        },
    );
    rgb_ui(
        ui,
        "emission",
        &mut material.emission,
        "e: light the surface gives off, added unlit",
        Reset {
            default: preset.emission,
            file: in_file.map(|(m, name)| (m.emission, name)),
        },
    );
    exponent_slider(ui, &mut material.shininess, scene::MAX_EXPONENT, "α")
        .on_hover_text("α: Phong's shininess in max(v·r, 0)^α (0^0 = 1); drag the number for fine steps (with Shift finer still), double-click it to type");
    let mut linked = spec.halfway_exponent.is_none();
    let mut ratio = spec.halfway_ratio.unwrap_or(scene::DEFAULT_HALFWAY_RATIO);
    let ratio_before = ratio;
    ui.add_enabled_ui(!linked, |ui| {
        exponent_slider(ui, &mut material.halfway_exponent, 4.0 * scene::MAX_EXPONENT, "β")
            .on_hover_text("β: Blinn's exponent in max(n·h, 0)^β; clear \"match α\" to set it yourself; drag the number for fine steps (Shift: finer)");
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut linked, "match α: β =")
            .on_hover_text("β follows α at this ratio (4: the halfway angle is half the angle between r and v)");
        let drag = ui.add_enabled(
            linked,
            egui::DragValue::new(&mut ratio)
                .range(scene::MIN_HALFWAY_RATIO..=scene::MAX_HALFWAY_RATIO)
                .speed(0.01)
                .max_decimals(2),
        );
        let label = ui.label("α");
        drag.labelled_by(label.id).on_hover_text(format!(
            "β = this ratio times α, in [{}, {}]",
            scene::MIN_HALFWAY_RATIO,
            scene::MAX_HALFWAY_RATIO
        ));
    });
    if linked && ratio != ratio_before {
        material.halfway_exponent = ratio * material.shininess;
    }
    if material != before || linked != spec.halfway_exponent.is_none() || ratio != ratio_before {
        *spec = MaterialSpec {
            preset: spec.preset.clone(),
            ambient: Some(material.ambient),
            diffuse: Some(material.diffuse),
            specular: Some(material.specular),
            emission: Some(material.emission),
            shininess: Some(material.shininess),
            halfway_exponent: (!linked).then_some(material.halfway_exponent),
            halfway_ratio: (ratio != scene::DEFAULT_HALFWAY_RATIO).then_some(ratio),
        };
    }
}
