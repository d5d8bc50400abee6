//! `compare`: a labelled grid of renders, one per combination of parameter values.

use std::path::PathBuf;

use super::{Backend, open_gpu, parse_size, render_image, scene_or_default};
use crate::analysis::compare::{Vary, cells, grid_image, heading};

/// Arguments of `compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Scene file (default: the built-in scene).
    pub scene: Option<PathBuf>,
    /// KEY=V1,V2,...: a path into the scene format and its values; the first runs along
    /// columns, a second along rows (e.g. `--vary objects[0].material.shininess=8,32,128`).
    #[arg(long, required = true)]
    pub vary: Vec<Vary>,
    /// Output PNG file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Size of each cell, WxH.
    #[arg(long, value_parser = parse_size, default_value = "320x240")]
    pub size: (u32, u32),
    /// Renderer [default: gpu, falling back to cpu].
    #[arg(long, value_enum)]
    pub backend: Option<Backend>,
}

/// Renders every cell and writes the grid; nothing is written on failure.
pub fn compare(args: &CompareArgs) -> anyhow::Result<String> {
    let scene = scene_or_default(args.scene.as_deref())?;
    let (columns, cells) = cells(&scene, &args.vary).map_err(anyhow::Error::msg)?;
    let mut gpu = open_gpu(args.backend)?;
    let (w, h) = args.size;
    let images = cells
        .iter()
        .map(|(cell, _)| render_image(gpu.as_mut(), cell, w, h))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let captions: Vec<String> = cells.into_iter().map(|(_, c)| c).collect();
    let name = args
        .scene
        .as_ref()
        .map_or_else(|| "built-in scene".to_owned(), |p| p.display().to_string());
    let grid =
        grid_image(&images, &captions, columns, &heading(&scene, &name, &args.vary)).map_err(anyhow::Error::msg)?;
    let rgba = image::DynamicImage::ImageRgb8(grid).to_rgba8();
    crate::io::write_png(&rgba, &args.output)?;
    Ok(format!("wrote {} ({} cells)", args.output.display(), images.len()))
}
