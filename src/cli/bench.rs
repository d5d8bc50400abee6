//! `bench`: offscreen frames timed one by one (each waited on), summarized on one line.

use std::path::PathBuf;
use std::time::Instant;

use super::{Backend, parse_size, scene_or_default};
use crate::render::Timing;
use crate::render::cpu::{SphereMode, render as cpu_render};
use crate::render::gpu::{GpuContext, Offscreen};

/// Arguments of `bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Scene file (default: the built-in scene).
    pub scene: Option<PathBuf>,
    /// Frame size, WxH.
    #[arg(long, value_parser = parse_size, default_value = "1280x720")]
    pub size: (u32, u32),
    /// Frames to time (after 5 warm-up frames).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub frames: u32,
    /// Renderer.
    #[arg(long, value_enum, default_value = "gpu")]
    pub backend: Backend,
    /// 4x multisampling on the GPU (what the app's viewport draws when still, with MSAA on).
    #[arg(long)]
    pub msaa: bool,
    /// Read every frame back to memory, as the app's viewport does before showing it.
    #[arg(long)]
    pub readback: bool,
    /// Change a parameter every frame (the first object's α, the first light's position), as
    /// a dragged slider does, and report how the resident memory grew after warm-up.
    #[arg(long)]
    pub soak: bool,
    /// Also measure the frame's error against the ground truth (ray-cast spheres, ray/patch
    /// teapots) at the same size, inside and on the outline, and that of the speed peer's
    /// method (per-vertex shading at level 7, as freeglut tessellates the teapot) beside it.
    /// Measured on the CPU reference render of the same scene and method, which knows each
    /// pixel's object and depth; the GPU's frame is held to it within 1/255 by the tests.
    #[arg(long)]
    pub accuracy: bool,
    /// With the accuracy figures, write where the frame differs from the ground truth as a PNG:
    /// each pixel's largest channel difference in the A/B view's heat colours (full inside
    /// the objects, dimmed on the outline, black on the background), a legend below.
    #[arg(long, value_name = "PNG")]
    pub error_map: Option<PathBuf>,
}

/// The tessellation level of the speed peer's method (freeglut's teapot, `glutSolidTeapot`).
const PEER_LEVEL: u32 = 7;

/// The interior and outline RMS of `scene` and of the peer's method against the ground truth
/// at `width` × `height`, in 8-bit steps, as one line; the scene's error map written to
/// `error_map` where given.
fn accuracy(
    scene: &crate::scene::Scene,
    width: u32,
    height: u32,
    error_map: Option<&std::path::Path>,
) -> anyhow::Result<String> {
    use crate::analysis::chart::{Method, configure};
    use crate::analysis::{ground_truth, measure};
    let truth = ground_truth(scene, width, height);
    let render = |scene: &crate::scene::Scene| cpu_render(scene, width, height, SphereMode::Tessellated);
    let own_frame = render(scene);
    let own = measure(&own_frame, &truth);
    let written = match error_map {
        Some(path) => {
            let map = crate::analysis::error::error_map(&own_frame, &truth);
            crate::io::write_png(&image::DynamicImage::ImageRgb8(map).to_rgba8(), path)?;
            format!("; error map written to {}", path.display())
        }
        None => String::new(),
    };
    let peer_method = Method {
        model: scene.model,
        shading: crate::scene::ShadingFrequency::Vertex,
        normals: crate::geometry::NormalMethod::Gradient,
    };
    let peer = measure(&render(&configure(scene, peer_method, Some(PEER_LEVEL))), &truth);
    Ok(format!(
        " error: interior RMS {:.3} (max {}) outline RMS {:.2} over {} and {} pixels; per vertex at level {PEER_LEVEL} (the peer's method): interior RMS {:.3} outline RMS {:.2}{written}",
        own.rmse, own.max, own.silhouette_rmse, own.pixels, own.silhouette_pixels, peer.rmse, peer.silhouette_rmse
    ))
}

/// Frames after which the soak's resident memory is first read (caches and pipelines made).
const SOAK_WARM_UP_FRAMES: u32 = 100;

/// The change a soak makes before `frame`: α and the first light swept through a cycle.
fn soak_step(scene: &mut crate::scene::Scene, frame: u32) {
    let phase = (frame % 360) as f32;
    if let Some(object) = scene.objects.first_mut() {
        object.material.shininess = Some(2.0 + phase);
    }
    if let Some(p) = scene.lights.first_mut().and_then(|l| l.position.as_mut()) {
        let (s, c) = phase.to_radians().sin_cos();
        *p = glam::Vec3::new(5.0 * c, p.y, 5.0 * s);
    }
}

/// This process's resident memory in kB (Linux's /proc), if it can be read.
fn resident_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

const WARM_UP_FRAMES: u32 = 5;

/// Runs the benchmark and returns its one-line report.
pub fn bench(args: &BenchArgs) -> anyhow::Result<String> {
    let scene_file = args.scene.as_deref().map(|path| ("the scene", path));
    let error_map = args.error_map.as_deref().map(|path| ("--error-map", path));
    crate::io::refuse_same_files(scene_file.as_slice(), error_map.as_slice())?;
    let mut scene = scene_or_default(args.scene.as_deref())?;
    crate::render::check_frame_budget(&scene, args.size.0, args.size.1).map_err(anyhow::Error::msg)?;
    let mut warm_rss = None;
    let (width, height) = args.size;
    // Before the frames: of the scene as given (a soak changes it), and a map that cannot be
    // written fails at once rather than after the timing.
    let accuracy = if args.accuracy || args.error_map.is_some() {
        accuracy(&scene, width, height, args.error_map.as_deref())?
    } else {
        String::new()
    };
    let mut samples = Vec::with_capacity(args.frames as usize);
    let (triangles, device) = match args.backend {
        Backend::Gpu => {
            let mut gpu = Offscreen::with_samples(GpuContext::new()?, if args.msaa { 4 } else { 1 });
            for frame in 0..WARM_UP_FRAMES + args.frames {
                if args.soak {
                    soak_step(&mut scene, frame);
                    if frame == SOAK_WARM_UP_FRAMES {
                        warm_rss = resident_kb();
                    }
                }
                let start = Instant::now();
                if args.readback {
                    std::hint::black_box(gpu.render(&scene, width, height)?);
                } else {
                    gpu.draw(&scene, width, height);
                }
                if frame >= WARM_UP_FRAMES {
                    samples.push(start.elapsed().as_secs_f64() * 1e3);
                }
            }
            (gpu.renderer().triangle_count(), gpu.context.describe())
        }
        Backend::Cpu => {
            for frame in 0..args.frames {
                if args.soak {
                    soak_step(&mut scene, frame);
                    if frame == SOAK_WARM_UP_FRAMES {
                        warm_rss = resident_kb();
                    }
                }
                let start = Instant::now();
                std::hint::black_box(cpu_render(&scene, width, height, SphereMode::Tessellated));
                samples.push(start.elapsed().as_secs_f64() * 1e3);
            }
            let view = crate::render::View::new(&scene, width, height);
            (crate::render::drawn_triangles(&scene, &view), "cpu".to_owned())
        }
    };
    let t = Timing::from_samples(samples);
    let samples_per_pixel = if args.msaa && args.backend == Backend::Gpu {
        4
    } else {
        1
    };
    let soak = match (args.soak, warm_rss, resident_kb()) {
        (false, ..) => String::new(),
        (true, Some(warm), Some(end)) => format!(
            " soak: resident {:.1} MB after {SOAK_WARM_UP_FRAMES} frames, {:.1} MB at the end ({:+} kB)",
            warm as f64 / 1024.0,
            end as f64 / 1024.0,
            end as i64 - warm as i64
        ),
        (true, ..) => format!(" soak: resident memory unknown (fewer than {SOAK_WARM_UP_FRAMES} frames, or no /proc)"),
    };
    Ok(format!(
        "frames {} size {width}x{height} samples {samples_per_pixel} triangles {triangles} device {device} mean {:.2} ms median {:.2} ms p95 {:.2} ms ({:.0} fps at the median){soak}{accuracy}",
        t.frames,
        t.mean_ms,
        t.median_ms,
        t.p95_ms,
        1e3 / t.median_ms
    ))
}
