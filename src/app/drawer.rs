//! A renderer on a thread and device of its own: the viewport hands it the latest scene and
//! size, it draws offscreen and reads the picture back, so a slow frame never blocks the panel.
//! A request replaced before the thread takes it is never drawn (it was stale before it began).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::Instant;

use crate::render::gpu::layout::{GpuFrame, GpuObject};
use crate::render::gpu::{GpuContext, Offscreen};
use crate::scene::Scene;

/// Which kind of picture a request is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quality {
    /// Drawn while the scene changes: one sample per pixel, maybe at reduced resolution.
    Draft,
    /// The full-quality frame (MSAA when on).
    Full,
}

/// What to draw: a scene at a size in pixels with a number of samples per pixel.
#[derive(Clone, Debug)]
pub struct Request {
    /// Draft or full.
    pub quality: Quality,
    /// The viewport's size in pixels the picture will fill.
    pub viewport: [u32; 2],
    /// Increases with every request the viewport makes, so a newer picture always wins.
    pub sequence: u64,
    /// The scene.
    pub scene: Arc<Scene>,
    /// Width and height in pixels.
    pub size: [u32; 2],
    /// 1, or 4 for MSAA.
    pub samples: u32,
    /// The scene's ground truth instead of the renderer's picture (`analysis::ground_truth`,
    /// on the CPU, one sample per pixel).
    pub truth: bool,
}

/// A finished picture and what it cost.
pub struct Drawn {
    /// What was asked for.
    pub request: Request,
    /// The picture, or why reading it back failed.
    pub image: Result<egui::ColorImage, String>,
    /// Milliseconds from the start of the draw to the picture in memory.
    pub ms: f64,
    /// Triangles drawn.
    pub triangles: usize,
    /// The frame uniforms and object uniforms the shaders received (for tests and the label).
    pub uploaded: Uploaded,
}

#[derive(Default)]
struct Shared {
    /// The next request, and whether its picture is to be kept unseen ([`Drawer::warm`]).
    pending: Mutex<Option<(Request, bool)>>,
    wake: Condvar,
    done: Mutex<Option<Drawn>>,
    drawing: AtomicBool,
    stop: AtomicBool,
}

/// The drawing thread and its mailbox.
pub struct Drawer {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
    /// The largest picture side its device draws.
    max_side: u32,
}

impl Drawer {
    /// Starts the thread; it draws with `context` and asks `repaint` for a frame when a
    /// picture is ready.
    #[must_use]
    pub fn spawn(name: &str, context: GpuContext, repaint: egui::Context) -> Self {
        let shared = Arc::new(Shared::default());
        let max_side = context.max_side();
        let thread = {
            let shared = Arc::clone(&shared);
            std::thread::Builder::new()
                .name(name.to_owned())
                .spawn(move || draw_loop(&shared, &context, &repaint))
                .ok()
        };
        Self {
            shared,
            thread,
            max_side,
        }
    }

    /// The largest picture side the thread's device draws, in pixels.
    #[must_use]
    pub fn max_side(&self) -> u32 {
        self.max_side
    }

    /// Asks for `request`, replacing one not yet begun.
    pub fn request(&self, request: Request) {
        self.ask(request, false);
    }

    /// Asks for a picture that is drawn and never handed over, to build the pipelines a later
    /// request will need while the panel is idle; a request made before the thread takes it
    /// replaces it, so it never holds up a picture that is wanted.
    pub fn warm(&self, request: Request) {
        self.ask(request, true);
    }

    fn ask(&self, request: Request, unseen: bool) {
        *self.shared.pending.lock().unwrap_or_else(PoisonError::into_inner) = Some((request, unseen));
        self.shared.wake.notify_one();
    }

    /// The picture finished since the last call, if any.
    #[must_use]
    pub fn take(&self) -> Option<Drawn> {
        self.shared.done.lock().unwrap_or_else(PoisonError::into_inner).take()
    }

    /// Whether a request is waiting, being drawn, or drawn and not yet taken. The thread marks
    /// a request drawn while it holds the pending one's lock, so under that lock one of the two
    /// shows it (read the other way round, a request taken between them showed as neither).
    #[must_use]
    pub fn busy(&self) -> bool {
        let pending = self.shared.pending.lock().unwrap_or_else(PoisonError::into_inner);
        pending.is_some()
            || self.shared.drawing.load(Ordering::Acquire)
            || self
                .shared
                .done
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .is_some()
    }
}

impl Drop for Drawer {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        self.shared.wake.notify_one();
        if let Some(thread) = self.thread.take() {
            thread.join().ok();
        }
    }
}

/// The uniforms a frame's shaders received: the frame's and the objects'.
pub type Uploaded = (Option<GpuFrame>, Vec<GpuObject>);

/// The picture `request` asks for, the triangles drawn and the uniforms uploaded: the
/// renderer's on an offscreen target per sample count, or the ground truth, which the CPU
/// ray-casts (no triangles, no uniforms, no target).
fn draw(
    request: &Request,
    offscreens: &mut HashMap<u32, Offscreen>,
    context: &GpuContext,
) -> (Result<image::RgbaImage, String>, usize, Uploaded) {
    let [width, height] = request.size;
    if request.truth {
        let truth = crate::analysis::ground_truth(&request.scene, width, height).to_image();
        return (Ok(truth), 0, (None, Vec::new()));
    }
    let offscreen = offscreens
        .entry(request.samples)
        .or_insert_with(|| Offscreen::with_samples(context.clone(), request.samples));
    let image = offscreen
        .render(&request.scene, width, height)
        .map_err(|e| e.to_string());
    let renderer = offscreen.renderer();
    let (frame, _, objects) = renderer.uploaded();
    (image, renderer.triangle_count(), (frame, objects.to_vec()))
}

/// Waits for a request, draws it, hands the picture over; until told to stop.
fn draw_loop(shared: &Shared, context: &GpuContext, repaint: &egui::Context) {
    let mut offscreens: HashMap<u32, Offscreen> = HashMap::new();
    loop {
        let (request, unseen) = {
            let mut pending = shared.pending.lock().unwrap_or_else(PoisonError::into_inner);
            loop {
                if shared.stop.load(Ordering::Acquire) {
                    return;
                }
                if let Some(next) = pending.take() {
                    shared.drawing.store(true, Ordering::Release);
                    break next;
                }
                pending = shared.wake.wait(pending).unwrap_or_else(PoisonError::into_inner);
            }
        };
        let start = Instant::now();
        let (image, triangles, uploaded) = draw(&request, &mut offscreens, context);
        if unseen {
            shared.drawing.store(false, Ordering::Release);
            continue;
        }
        let [width, height] = request.size;
        let image = image
            .map(|image| egui::ColorImage::from_rgba_unmultiplied([width as usize, height as usize], image.as_raw()));
        let drawn = Drawn {
            request,
            image,
            ms: start.elapsed().as_secs_f64() * 1e3,
            triangles,
            uploaded,
        };
        *shared.done.lock().unwrap_or_else(PoisonError::into_inner) = Some(drawn);
        shared.drawing.store(false, Ordering::Release);
        repaint.request_repaint();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn draft(scene: &Arc<Scene>, sequence: u64) -> Request {
        Request {
            quality: Quality::Draft,
            viewport: [64, 48],
            sequence,
            scene: Arc::clone(scene),
            size: [32, 24],
            samples: 1,
            truth: false,
        }
    }

    #[test]
    fn a_warm_up_is_drawn_unseen_and_the_next_request_is_handed_over() {
        let Some(context) = crate::render::gpu::or_skip(GpuContext::new()) else {
            return;
        };
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/teapot.toml");
        let scene = Arc::new(crate::scene::load(&path).expect("the shipped scene loads"));
        let drawer = Drawer::spawn("warm-up test", context, egui::Context::default());
        let deadline = Instant::now() + std::time::Duration::from_secs(60);
        let idle = || {
            while drawer.busy() {
                assert!(Instant::now() < deadline, "the drawer never went idle");
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        };
        // A warm-up handed over would keep the drawer busy until taken.
        drawer.warm(draft(&scene, 1));
        idle();
        assert!(drawer.take().is_none(), "the warm-up was handed over");
        drawer.request(draft(&scene, 2));
        let drawn = loop {
            if let Some(drawn) = drawer.take() {
                break drawn;
            }
            assert!(Instant::now() < deadline, "no picture within a minute");
            std::thread::sleep(std::time::Duration::from_millis(1));
        };
        assert_eq!(drawn.request.sequence, 2, "the picture handed over is the request's");
        assert!(drawn.image.is_ok());
        idle();
        assert!(drawer.take().is_none(), "nothing else was handed over");
    }
}
