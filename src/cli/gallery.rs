//! `gallery`: the failure cases in one grid, each captioned with its name.

use std::path::PathBuf;

use super::{BackendChoice, parse_size, render_image};
use crate::analysis::compare::{check_grid, grid_image};
use crate::scene::{GALLERY, gallery_scene};

/// Arguments of `gallery`.
#[derive(Debug, clap::Args)]
pub struct GalleryArgs {
    /// Output PNG file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Size of each cell, WxH.
    #[arg(long, value_parser = parse_size, default_value = "240x180")]
    pub size: (u32, u32),
    /// Cells per row, 1 to 9.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=9))]
    pub columns: u32,
    #[command(flatten)]
    pub renderer: BackendChoice,
}

/// Renders every case of the app's failure gallery and writes the captioned grid; nothing is
/// written on failure, and a grid over its limits is refused before anything is drawn.
pub fn gallery(args: &GalleryArgs) -> anyhow::Result<String> {
    let scenes = (0..GALLERY.len())
        .map(gallery_scene)
        .collect::<Result<Vec<_>, String>>()
        .map_err(anyhow::Error::msg)?;
    let (w, h) = args.size;
    check_grid(GALLERY.len() as u64, args.columns as usize, (w, h)).map_err(anyhow::Error::msg)?;
    for (scene, (name, _)) in scenes.iter().zip(GALLERY) {
        crate::render::check_frame_budget(scene, w, h).map_err(|e| anyhow::anyhow!("case \"{name}\": {e}"))?;
    }
    let mut gpu = args.renderer.open()?;
    let images = scenes
        .iter()
        .map(|scene| render_image(gpu.as_mut(), scene, w, h))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let captions: Vec<String> = GALLERY.iter().map(|(name, _)| (*name).to_owned()).collect();
    let grid = grid_image(
        &images,
        &captions,
        args.columns as usize,
        "Where methods fail: the failure gallery",
    )
    .map_err(anyhow::Error::msg)?;
    crate::io::write_png(&image::DynamicImage::ImageRgb8(grid).to_rgba8(), &args.output)?;
    Ok(format!("wrote {} ({} cases)", args.output.display(), images.len()))
}
