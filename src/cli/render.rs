//! `render`: a scene to a PNG file, on the GPU (default) or the CPU reference renderer.

use std::path::PathBuf;

use super::{Backend, BackendChoice, parse_size, scene_or_default};
use crate::render::cpu::{SphereMode, render as cpu_render};
use crate::render::gpu::Offscreen;

/// Arguments of `render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Scene file (default: the built-in scene).
    pub scene: Option<PathBuf>,
    /// Output PNG file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image size, WxH.
    #[arg(long, value_parser = parse_size, default_value = "800x600")]
    pub size: (u32, u32),
    #[command(flatten)]
    pub renderer: BackendChoice,
    /// Ray-cast spheres exactly instead of tessellating them (CPU only): the ground truth.
    #[arg(long)]
    pub exact_spheres: bool,
    /// Multisample anti-aliasing on the GPU (off by default, so pixels compare with the CPU's).
    #[arg(long)]
    pub msaa: bool,
    /// Write each object's material name (its preset) under it, as the Red Book plate does.
    #[arg(long)]
    pub labels: bool,
}

/// Renders and writes the PNG; nothing is written on failure.
pub fn render(args: &RenderArgs) -> anyhow::Result<String> {
    let scene_file = args.scene.as_deref().map(|path| ("the scene", path));
    crate::io::refuse_same_files(scene_file.as_slice(), &[("-o", &args.output)])?;
    let scene = scene_or_default(args.scene.as_deref())?;
    let (width, height) = args.size;
    crate::render::check_frame_budget(&scene, width, height).map_err(anyhow::Error::msg)?;
    if args.exact_spheres && args.renderer.backend == Some(Backend::Gpu) {
        anyhow::bail!("--exact-spheres ray-casts on the CPU; use it with --backend cpu");
    }
    if args.msaa && (args.renderer.backend == Some(Backend::Cpu) || args.exact_spheres) {
        anyhow::bail!("--msaa is a GPU option; the CPU renderer samples each pixel once");
    }
    let gpu = if args.exact_spheres {
        None
    } else {
        args.renderer.open()?
    };
    let gpu = match gpu {
        Some(gpu) if args.msaa => Some(Offscreen::with_samples(gpu.context, 4)),
        other => other,
    };
    let (mut image, backend) = match gpu {
        Some(mut gpu) => (
            gpu.render(&scene, width, height)?,
            format!("gpu: {}", gpu.context.describe()),
        ),
        None => {
            let spheres = if args.exact_spheres {
                SphereMode::Exact
            } else {
                SphereMode::Tessellated
            };
            (cpu_render(&scene, width, height, spheres).to_image(), "cpu".to_owned())
        }
    };
    if args.labels {
        crate::analysis::compare::label_objects(&mut image, &scene);
    }
    crate::io::write_png(&image, &args.output)?;
    Ok(format!("wrote {} ({width}x{height}, {backend})", args.output.display()))
}

/// Renders one image on the GPU if there is one, else on the CPU (tessellated spheres).
pub fn render_image(
    gpu: Option<&mut Offscreen>,
    scene: &crate::scene::Scene,
    width: u32,
    height: u32,
) -> anyhow::Result<image::RgbaImage> {
    Ok(match gpu {
        Some(gpu) => gpu.render(scene, width, height)?,
        None => cpu_render(scene, width, height, SphereMode::Tessellated).to_image(),
    })
}
