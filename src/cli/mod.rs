//! Command-line commands. `main.rs` parses the arguments and calls one of these.

mod bench;
mod chart;
mod compare;
mod eval;
mod gallery;
mod render;

pub use bench::{BenchArgs, bench};
pub use chart::{ChartArgs, ChartKind, chart};
pub use compare::{CompareArgs, compare};
pub use eval::{EvalArgs, eval};
pub use gallery::{GalleryArgs, gallery};
pub use render::{RenderArgs, render, render_image};

use std::path::Path;

use glam::Vec3;

use crate::render::gpu::Offscreen;
use crate::scene::Scene;

/// Which renderer draws the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// The wgpu renderer (what the app shows).
    Gpu,
    /// The CPU reference renderer.
    Cpu,
}

/// `--backend`, shared by the commands that draw with either renderer. (`--size` is not shared:
/// each command has its own default.)
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct BackendChoice {
    /// Renderer [default: gpu, falling back to cpu with a note when there is no GPU adapter].
    #[arg(long, value_enum)]
    pub backend: Option<Backend>,
}

impl BackendChoice {
    /// The GPU renderer, or `None` for the CPU: asked for with `cpu`, or (saying so) when no
    /// adapter is there and `gpu` was not asked for.
    pub fn open(self) -> anyhow::Result<Option<Offscreen>> {
        if self.backend == Some(Backend::Cpu) {
            return Ok(None);
        }
        match Offscreen::new() {
            Ok(gpu) => Ok(Some(gpu)),
            Err(e) if self.backend == Some(Backend::Gpu) => Err(e.into()),
            Err(e) => {
                eprintln!("note: {e}; rendering on the CPU instead");
                Ok(None)
            }
        }
    }
}

/// Parses `X,Y,Z` into a vector (for clap).
pub fn parse_vec3(text: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!(
            "expected three numbers X,Y,Z, got \"{}\"",
            crate::scene::shortened(text)
        ));
    };
    let number = |s: &str| match s.parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("\"{}\" is not a finite number", crate::scene::shortened(s))),
    };
    Ok(Vec3::new(number(x)?, number(y)?, number(z)?))
}

/// Largest image side the commands accept.
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// Parses `WxH` into an image size, each side in [1, 8192] (for clap).
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| {
        format!(
            "expected WxH such as 800x600, got \"{}\"",
            crate::scene::shortened(text)
        )
    })?;
    let side = |s: &str| match s.trim().parse::<u32>() {
        Ok(v) if (1..=MAX_IMAGE_SIDE).contains(&v) => Ok(v),
        _ => Err(format!(
            "\"{}\" must be a whole number in [1, {MAX_IMAGE_SIDE}]",
            crate::scene::shortened(s)
        )),
    };
    Ok((side(w)?, side(h)?))
}

/// The scene in `path`, or the built-in default scene.
pub fn scene_or_default(path: Option<&Path>) -> anyhow::Result<Scene> {
    match path {
        Some(path) => Ok(crate::scene::load(path)?),
        None => Ok(Scene::default()),
    }
}
