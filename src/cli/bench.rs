//! `bench`: offscreen frames timed one by one (each waited on), summarized on one line.

use std::path::PathBuf;
use std::time::Instant;

use super::{Backend, parse_size, scene_or_default};
use crate::render::cpu::{SphereMode, render as cpu_render};
use crate::render::gpu::{GpuContext, Offscreen, Timing};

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
}

const WARM_UP_FRAMES: u32 = 5;

/// Runs the benchmark and returns its one-line report.
pub fn bench(args: &BenchArgs) -> anyhow::Result<String> {
    let scene = scene_or_default(args.scene.as_deref())?;
    crate::render::check_frame_budget(&scene, args.size.0, args.size.1).map_err(anyhow::Error::msg)?;
    let (width, height) = args.size;
    let mut samples = Vec::with_capacity(args.frames as usize);
    let (triangles, device) = match args.backend {
        Backend::Gpu => {
            let mut gpu = Offscreen::with_samples(GpuContext::new()?, if args.msaa { 4 } else { 1 });
            for frame in 0..WARM_UP_FRAMES + args.frames {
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
            for _ in 0..args.frames {
                let start = Instant::now();
                std::hint::black_box(cpu_render(&scene, width, height, SphereMode::Tessellated));
                samples.push(start.elapsed().as_secs_f64() * 1e3);
            }
            let view = crate::render::View::new(&scene, width, height);
            (
                crate::render::draw_objects(&scene, &view)
                    .iter()
                    .map(|o| o.mesh.triangle_count())
                    .sum(),
                "cpu".to_owned(),
            )
        }
    };
    let t = Timing::from_samples(samples);
    let samples_per_pixel = if args.msaa && args.backend == Backend::Gpu {
        4
    } else {
        1
    };
    Ok(format!(
        "frames {} size {width}x{height} samples {samples_per_pixel} triangles {triangles} device {device} mean {:.2} ms median {:.2} ms p95 {:.2} ms ({:.0} fps at the median)",
        t.frames,
        t.mean_ms,
        t.median_ms,
        t.p95_ms,
        1e3 / t.median_ms
    ))
}
