//! The central viewport: the wgpu renderer draws into a texture that egui shows; dragging orbits
//! the camera, scrolling zooms. Draws only when the scene or the size changed.

use std::sync::Arc;
use std::time::Instant;

use glam::{Quat, Vec3};

use crate::render::gpu::{GpuContext, MeshRenderer, Offscreen};
use crate::scene::{Camera, Projection, Scene};

/// The viewport's GPU state.
pub struct Viewport {
    offscreen: Offscreen,
    render_state: eframe::egui_wgpu::RenderState,
    texture: Option<egui::TextureId>,
    drawn: Option<(Arc<Scene>, [u32; 2])>,
    /// Milliseconds the last frame took on the GPU (drawn and waited on).
    pub frame_ms: f64,
    /// The surface point last clicked, for the inspector.
    pub inspected: Option<crate::cli::Probe>,
}

impl Viewport {
    /// Builds the renderer on eframe's device.
    #[must_use]
    pub fn new(render_state: &eframe::egui_wgpu::RenderState) -> Self {
        let context = GpuContext {
            device: render_state.device.clone(),
            queue: render_state.queue.clone(),
            adapter: render_state.adapter.get_info(),
        };
        Self {
            offscreen: Offscreen::with_samples(context, 4),
            render_state: render_state.clone(),
            texture: None,
            drawn: None,
            frame_ms: 0.0,
            inspected: None,
        }
    }

    /// The renderer, for the uniforms it last received.
    #[must_use]
    pub fn renderer(&self) -> &MeshRenderer {
        self.offscreen.renderer()
    }

    /// The offscreen renderer (the comparison window renders its cells with it).
    pub fn offscreen_mut(&mut self) -> &mut Offscreen {
        &mut self.offscreen
    }

    /// The device the viewport draws with, for work on other threads.
    #[must_use]
    pub fn context(&self) -> GpuContext {
        self.offscreen.context.clone()
    }

    /// Renders `scene` offscreen at the viewport's last size and reads it back.
    pub fn capture(&mut self, scene: &Scene) -> anyhow::Result<image::RgbaImage> {
        let [w, h] = self.drawn.as_ref().map_or([800, 600], |d| d.1);
        let image = self.offscreen.render(scene, w, h)?;
        self.drawn = None;
        Ok(image)
    }

    /// Shows the viewport; edits `scene.camera` when the user orbits or zooms.
    pub fn ui(&mut self, ui: &mut egui::Ui, scene: &mut Scene, drawn: &Arc<Scene>, home: &Camera) {
        ui.horizontal(|ui| {
            ui.label(format!(
                "{:.1} ms per frame · {} triangles · {}",
                self.frame_ms,
                self.renderer().triangle_count(),
                self.offscreen.context.adapter.name
            ));
            if ui.button("Reset view").clicked() {
                scene.camera = *home;
            }
        });
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        let before = scene.camera;
        if response.dragged() {
            let delta = response.drag_delta();
            orbit(&mut scene.camera, -0.01 * delta.x, -0.01 * delta.y);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                zoom(&mut scene.camera, (-0.002 * scroll).exp());
            }
        }
        if scene.camera != before {
            ui.ctx().request_repaint();
        }
        let pixels = rect.size() * ui.ctx().pixels_per_point();
        if response.clicked()
            && let Some(at) = response.interact_pointer_pos()
        {
            let local = (at - rect.min) * ui.ctx().pixels_per_point();
            let view = crate::render::View::new(drawn, pixels.x.max(1.0) as u32, pixels.y.max(1.0) as u32);
            self.inspected = crate::render::pick(drawn, &view, local.x, local.y).map(|(object, position, normal)| {
                crate::cli::Probe {
                    position,
                    normal,
                    object,
                }
            });
        }
        let size = [pixels.x.round().max(1.0) as u32, pixels.y.round().max(1.0) as u32];
        let stale = self
            .drawn
            .as_ref()
            .is_none_or(|(s, sz)| !Arc::ptr_eq(s, drawn) || *sz != size);
        if stale {
            self.draw(drawn, size);
        }
        if let Some(texture) = self.texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(texture, rect, uv, egui::Color32::WHITE);
        }
    }

    fn draw(&mut self, scene: &Arc<Scene>, size: [u32; 2]) {
        let start = Instant::now();
        let resized = self.offscreen.draw(scene, size[0], size[1]);
        self.frame_ms = start.elapsed().as_secs_f64() * 1e3;
        let Some(view) = self.offscreen.color_view() else {
            return;
        };
        let mut renderer = self.render_state.renderer.write();
        match self.texture {
            Some(id) if resized => {
                renderer.update_egui_texture_from_wgpu_texture(
                    &self.render_state.device,
                    view,
                    wgpu::FilterMode::Linear,
                    id,
                );
            }
            Some(_) => {}
            None => {
                self.texture =
                    Some(renderer.register_native_texture(&self.render_state.device, view, wgpu::FilterMode::Linear));
            }
        }
        self.drawn = Some((Arc::clone(scene), size));
    }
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
