//! `compare`: a labelled grid of renders, one per combination of parameter values.

use std::path::PathBuf;

use super::{Backend, open_gpu, parse_size, render_image, scene_or_default};
use crate::analysis::compare::{Vary, cells, grid_image, heading};

/// Most pixels a comparison grid may hold (cells times cell size): 64 million, about 450 MB
/// with the cells' own images.
pub const MAX_GRID_PIXELS: u64 = 64 << 20;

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
    let (w, h) = args.size;
    let pixels = cells.len() as u64 * u64::from(w) * u64::from(h);
    if pixels > MAX_GRID_PIXELS {
        anyhow::bail!(
            "{} cells of {w}x{h} make {pixels} pixels, over the grid's budget of {MAX_GRID_PIXELS}; \
             use fewer values or a smaller --size",
            cells.len()
        );
    }
    for (cell, caption) in &cells {
        crate::render::check_frame_budget(cell, w, h).map_err(|e| anyhow::anyhow!("cell \"{caption}\": {e}"))?;
    }
    let mut gpu = open_gpu(args.backend)?;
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
