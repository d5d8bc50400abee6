//! The app's analysis windows: the failure gallery, comparison grids and "Speed vs accuracy".
//! They read the scene and call `analysis`; the measurement runs on its own thread.

use std::sync::mpsc;

use crate::analysis::chart::{Point, Setup, measure_scene, pareto_front};
use crate::analysis::compare::{Vary, render_grid};
use crate::render::gpu::{GpuContext, Offscreen};
use crate::scene::{Scene, Shape};

/// State of the comparison window.
pub struct CompareWindow {
    /// Whether it is open.
    pub open: bool,
    /// The `--vary` texts, one per line (one or two).
    pub varies: String,
    /// Where "Save" writes the grid.
    pub path: String,
    grid: Option<(image::RgbaImage, egui::TextureHandle)>,
    message: String,
}

impl Default for CompareWindow {
    fn default() -> Self {
        Self {
            open: false,
            varies: "objects[0].material.shininess=8,32,128\nmodel=phong,blinn".to_owned(),
            path: "compare.png".to_owned(),
            grid: None,
            message: String::new(),
        }
    }
}

impl CompareWindow {
    /// The window; `gpu` renders the cells.
    pub fn ui(&mut self, ctx: &egui::Context, scene: &Scene, gpu: Option<&mut Offscreen>) {
        let mut open = self.open;
        egui::Window::new("Compare parameters")
            .open(&mut open)
            .default_width(700.0)
            .show(ctx, |ui| {
                let label =
                    ui.label("One KEY=V1,V2,... per line (a path into the scene format); the first runs along columns");
                ui.text_edit_multiline(&mut self.varies).labelled_by(label.id);
                self.key_picker(ui, scene);
                // Tiles as wide as the window allows, two to four columns of them.
                let width = ((ui.available_width() - 16.0) / 3.0).clamp(120.0, 480.0) as u32;
                ui.horizontal(|ui| {
                    if ui.button("Render grid").clicked() {
                        self.message = match self.render(ctx, scene, gpu, (width, width * 3 / 4)) {
                            Ok(()) => String::new(),
                            Err(e) => {
                                // A grid of other values must not stand beside this error.
                                self.grid = None;
                                e.strip_prefix("--vary ").map_or(e.clone(), str::to_owned)
                            }
                        };
                    }
                    let label = ui.label("save to");
                    ui.text_edit_singleline(&mut self.path).labelled_by(label.id);
                    if ui.add_enabled(self.grid.is_some(), egui::Button::new("Save")).clicked()
                        && let Some((grid, _)) = &self.grid
                    {
                        self.message = match crate::io::write_png(grid, std::path::Path::new(&self.path)) {
                            Ok(()) => format!("wrote {}", self.path),
                            Err(e) => format!("{e:#}"),
                        };
                    }
                });
                if !self.message.is_empty() {
                    ui.colored_label(ui.visuals().warn_fg_color, &self.message);
                }
                if let Some((_, texture)) = &self.grid {
                    egui::ScrollArea::both().show(ui, |ui| ui.image(texture));
                }
            });
        self.open = open;
    }

    /// A menu of the scene's keys worth varying; a choice adds its line, with example values.
    fn key_picker(&mut self, ui: &mut egui::Ui, scene: &Scene) {
        let mut keys: Vec<(String, &str)> = vec![
            ("model".to_owned(), "phong,blinn"),
            ("shading".to_owned(), "vertex,fragment"),
            ("convention".to_owned(), "lecture,opengl"),
            ("viewer".to_owned(), "local,infinite"),
            ("terms.specular".to_owned(), "true,false"),
            ("exposure".to_owned(), "1,4,16"),
        ];
        for k in 0..scene.objects.len().min(4) {
            keys.push((format!("objects[{k}].material.shininess"), "8,32,128"));
            keys.push((format!("objects[{k}].material.halfway_ratio"), "1,2,4"));
            keys.push((format!("objects[{k}].tessellation"), "4,8,16"));
            keys.push((format!("objects[{k}].normals"), "exact,gradient,face"));
        }
        for k in 0..scene.lights.len().min(2) {
            keys.push((format!("lights[{k}].attenuation"), "[1,0,0],[1,0.3,0],[1,0,0.1]"));
        }
        egui::ComboBox::from_label("add a key")
            .selected_text("choose…")
            .show_ui(ui, |ui| {
                for (key, values) in &keys {
                    if ui.selectable_label(false, key.as_str()).clicked() {
                        if !self.varies.is_empty() && !self.varies.ends_with('\n') {
                            self.varies.push('\n');
                        }
                        self.varies.push_str(&format!("{key}={values}"));
                    }
                }
            });
    }

    fn render(
        &mut self,
        ctx: &egui::Context,
        scene: &Scene,
        gpu: Option<&mut Offscreen>,
        (w, h): (u32, u32),
    ) -> Result<(), String> {
        let varies = self
            .varies
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(str::parse)
            .collect::<Result<Vec<Vary>, _>>()?;
        let gpu = gpu.ok_or("no GPU renderer")?;
        let (grid, _) = render_grid(scene, "current scene", &varies, (w, h), |cell, w, h| {
            gpu.render(cell, w, h).map_err(|e| e.to_string())
        })?;
        let size = [grid.width() as usize, grid.height() as usize];
        let rgba = image::DynamicImage::ImageRgb8(grid).to_rgba8();
        let texture = ctx.load_texture(
            "compare grid",
            egui::ColorImage::from_rgba_unmultiplied(size, rgba.as_raw()),
            egui::TextureOptions::LINEAR,
        );
        self.grid = Some((rgba, texture));
        Ok(())
    }
}

/// Messages from the measuring thread.
enum Progress {
    /// The share done and the points measured so far.
    Share(f32, Vec<Point>),
    /// Every point.
    Done(Vec<Point>),
}

/// State of the "Speed vs accuracy" window.
#[derive(Default)]
pub struct SpeedWindow {
    /// Whether it is open.
    pub open: bool,
    running: Option<mpsc::Receiver<Progress>>,
    share: f32,
    points: Vec<Point>,
    spheres: bool,
    /// Cost axis: median milliseconds (noisy while the app draws too) instead of triangles.
    by_time: bool,
}

impl SpeedWindow {
    /// Starts measuring `scene` on a thread of its own, with its own renderer on `context`'s device.
    pub fn start(&mut self, scene: &Scene, context: Option<GpuContext>) {
        let (sender, receiver) = mpsc::channel();
        let scene = scene.clone();
        let spheres = scene.objects.iter().any(|o| o.shape == Shape::Sphere);
        std::thread::spawn(move || {
            let mut gpu = context.map(Offscreen::with_context);
            let progress = sender.clone();
            let setup = Setup {
                size: (320, 240),
                frames: 5,
                gpu: gpu.as_mut(),
            };
            let points = measure_scene(&scene, setup, |share, so_far| {
                progress.send(Progress::Share(share, so_far.to_vec())).ok();
            });
            sender.send(Progress::Done(points)).ok();
        });
        self.running = Some(receiver);
        self.share = 0.0;
        self.points.clear();
        self.spheres = spheres;
    }

    /// The window; the measurement times on the viewport's device when there is one.
    pub fn ui(&mut self, ctx: &egui::Context, scene: &Scene, viewport: Option<&super::Viewport>) {
        if let Some(receiver) = &self.running {
            for message in receiver.try_iter() {
                match message {
                    // Points show as they are measured, method by method.
                    Progress::Share(s, so_far) => {
                        self.share = s;
                        self.points = so_far;
                    }
                    Progress::Done(points) => {
                        self.points = points;
                        self.share = 1.0;
                    }
                }
            }
            if self.share >= 1.0 {
                self.running = None;
            } else {
                ctx.request_repaint_after(std::time::Duration::from_millis(100));
            }
        }
        let mut open = self.open;
        egui::Window::new("Speed vs accuracy")
            .open(&mut open)
            .default_size([720.0, 480.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    let idle = self.running.is_none();
                    if ui.add_enabled(idle, egui::Button::new("Measure this scene")).clicked() {
                        self.start(scene, viewport.map(super::Viewport::context));
                    }
                    if !idle {
                        ui.add(egui::ProgressBar::new(self.share).show_percentage());
                    }
                });
                ui.horizontal(|ui| {
                    ui.label("Cost axis");
                    ui.radio_value(&mut self.by_time, false, "triangles");
                    ui.radio_value(&mut self.by_time, true, "median ms (shares the CPU with the app)");
                });
                ui.label("Error (RMSE in 1/255 steps) against cost, both log; circles: the auto level of detail");
                self.plot_ui(ui);
            });
        self.open = open;
    }

    fn plot_ui(&self, ui: &mut egui::Ui) {
        let by_time = self.by_time;
        let log = |p: &Point| {
            let cost = if by_time { p.median_ms } else { p.triangles as f64 };
            [cost.max(1e-3).log10(), (p.error.rmse + 0.01).log10()]
        };
        let power =
            |mark: egui_plot::GridMark, _: &std::ops::RangeInclusive<f64>| format!("{:.3}", 10f64.powf(mark.value));
        egui_plot::Plot::new("speed vs accuracy")
            .legend(egui_plot::Legend::default())
            .x_axis_label(if by_time { "median ms per frame" } else { "triangles" })
            .y_axis_label("RMSE + 0.01")
            .x_axis_formatter(power)
            .y_axis_formatter(power)
            .show(ui, |plot| {
                let mut labels: Vec<String> = Vec::new();
                for p in &self.points {
                    let label = p.method.label(self.spheres);
                    if !labels.contains(&label) {
                        labels.push(label);
                    }
                }
                for label in &labels {
                    let pts: Vec<[f64; 2]> = self
                        .points
                        .iter()
                        .filter(|p| !p.auto && &p.method.label(self.spheres) == label)
                        .map(log)
                        .collect();
                    plot.line(egui_plot::Line::new(label.clone(), pts));
                }
                let front: Vec<[f64; 2]> =
                    pareto_front(&self.points, |p| if by_time { p.median_ms } else { p.triangles as f64 })
                        .into_iter()
                        .map(log)
                        .collect();
                plot.points(egui_plot::Points::new("Pareto front", front).radius(3.0));
                let auto: Vec<[f64; 2]> = self.points.iter().filter(|p| p.auto).map(log).collect();
                plot.points(
                    egui_plot::Points::new("auto", auto)
                        .radius(7.0)
                        .shape(egui_plot::MarkerShape::Circle)
                        .filled(false),
                );
            });
    }
}
