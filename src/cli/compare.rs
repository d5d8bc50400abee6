//! `compare`: a labelled grid of renders, one per combination of parameter values.

use std::path::PathBuf;

use super::{BackendChoice, parse_size, render_image, scene_or_default};
use crate::analysis::compare::{Vary, render_grid};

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
    #[command(flatten)]
    pub renderer: BackendChoice,
}

/// Renders every cell and writes the grid; nothing is written on failure.
pub fn compare(args: &CompareArgs) -> anyhow::Result<String> {
    let scene_file = args.scene.as_deref().map(|path| ("the scene", path));
    crate::io::refuse_same_files(scene_file.as_slice(), &[("-o", &args.output)])?;
    let scene = scene_or_default(args.scene.as_deref())?;
    let name = args
        .scene
        .as_ref()
        .map_or_else(|| "built-in scene".to_owned(), |p| p.display().to_string());
    // The renderer opens at the first cell, once the grid's budgets have been checked.
    let mut gpu = None;
    let (grid, count) = render_grid(&scene, &name, &args.vary, args.size, |cell, w, h| {
        if gpu.is_none() {
            gpu = Some(args.renderer.open().map_err(|e| e.to_string())?);
        }
        render_image(gpu.as_mut().and_then(Option::as_mut), cell, w, h).map_err(|e| e.to_string())
    })
    .map_err(anyhow::Error::msg)?;
    let rgba = image::DynamicImage::ImageRgb8(grid).to_rgba8();
    crate::io::write_png(&rgba, &args.output)?;
    Ok(format!("wrote {} ({count} cells)", args.output.display()))
}
