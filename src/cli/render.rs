//! `render`: a scene to a PNG file, on the GPU (default) or the CPU reference renderer.

use std::path::PathBuf;

use super::{parse_size, scene_or_default};
use crate::render::cpu::{SphereMode, render as cpu_render};
use crate::render::gpu::Offscreen;

/// Which renderer draws the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// The wgpu renderer (what the app shows).
    Gpu,
    /// The CPU reference renderer.
    Cpu,
}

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
    /// Renderer [default: gpu, falling back to cpu with a note when there is no GPU adapter].
    #[arg(long, value_enum)]
    pub backend: Option<Backend>,
    /// Ray-cast spheres exactly instead of tessellating them (CPU only): the ground truth.
    #[arg(long)]
    pub exact_spheres: bool,
}

/// Renders and writes the PNG; nothing is written on failure.
pub fn render(args: &RenderArgs) -> anyhow::Result<String> {
    let scene = scene_or_default(args.scene.as_deref())?;
    let (width, height) = args.size;
    if args.exact_spheres && args.backend == Some(Backend::Gpu) {
        anyhow::bail!("--exact-spheres ray-casts on the CPU; use it with --backend cpu");
    }
    let use_gpu = !args.exact_spheres && args.backend != Some(Backend::Cpu);
    let gpu = if use_gpu {
        match Offscreen::new() {
            Ok(gpu) => Some(gpu),
            Err(e) if args.backend == Some(Backend::Gpu) => return Err(e.into()),
            Err(e) => {
                eprintln!("note: {e}; rendering on the CPU instead");
                None
            }
        }
    } else {
        None
    };
    let (image, backend) = match gpu {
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
    write_png(&image, &args.output)?;
    Ok(format!("wrote {} ({width}x{height}, {backend})", args.output.display()))
}

/// Encodes `image` as PNG and writes it through a temporary file and a rename.
pub fn write_png(image: &image::RgbaImage, path: &std::path::Path) -> anyhow::Result<()> {
    let mut bytes = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| anyhow::anyhow!("cannot encode the PNG: {e}"))?;
    crate::scene::write_atomically(path, &bytes).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
}
