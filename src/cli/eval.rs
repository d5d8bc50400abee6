//! `eval`: the lighting model at one point, term by term, for checking a hand calculation.

use std::path::PathBuf;

use glam::Vec3;

use super::{parse_vec3, scene_or_default};
use crate::report::{Probe, to_text};
use crate::shading::{Breakdown, Convention, Model, evaluate};

/// Arguments of `eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// Scene file (default: the built-in scene).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Surface point, X,Y,Z in world space.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, required_unless_present = "pixel")]
    pub position: Option<Vec3>,
    /// Surface normal, X,Y,Z (need not be unit length).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, required_unless_present = "pixel")]
    pub normal: Option<Vec3>,
    /// Index of the object whose material is used.
    #[arg(long, default_value_t = 0)]
    pub object: usize,
    /// Instead of --position and --normal: the surface under pixel X,Y (row 0 at the top) of a
    /// render at --size, with the point, normal and object the renderers shade there.
    #[arg(long, value_parser = parse_pixel, conflicts_with_all = ["position", "normal", "object"])]
    pub pixel: Option<(f32, f32)>,
    /// Image size for --pixel, WxH.
    #[arg(long, value_parser = super::parse_size, default_value = "800x600", requires = "pixel")]
    pub size: (u32, u32),
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Override the scene's model.
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Override the scene's convention.
    #[arg(long, value_enum)]
    pub convention: Option<ConventionArg>,
}

/// `--model` values.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ModelArg {
    /// (v·r)^α.
    Phong,
    /// (n·h)^β.
    Blinn,
}

/// `--convention` values.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ConventionArg {
    /// f(d) on diffuse and specular.
    Lecture,
    /// f(d) on the per-light ambient term too.
    Opengl,
}

/// Runs `eval` and returns what to print.
pub fn eval(args: &EvalArgs) -> anyhow::Result<String> {
    let mut scene = scene_or_default(args.scene.as_deref())?;
    if let Some(model) = args.model {
        scene.model = match model {
            ModelArg::Phong => Model::Phong,
            ModelArg::Blinn => Model::Blinn,
        };
    }
    if let Some(convention) = args.convention {
        scene.convention = match convention {
            ConventionArg::Lecture => Convention::Lecture,
            ConventionArg::Opengl => Convention::OpenGl,
        };
    }
    let (index, position, normal) = match args.pixel {
        Some((x, y)) => picked(&scene, args.size, x, y)?,
        None => (
            args.object,
            args.position.expect("clap requires --position without --pixel"),
            args.normal.expect("clap requires --normal without --pixel"),
        ),
    };
    let count = scene.objects.len();
    if count == 0 {
        anyhow::bail!(
            "--object {}: the scene has no objects, so there is no material to evaluate",
            args.object
        );
    }
    if index >= count {
        anyhow::bail!(
            "--object {} does not exist: the scene has {count} objects (indices 0 to {})",
            args.object,
            count - 1
        );
    }
    let material = scene.material(index);
    let lights = scene.lights();
    let breakdown = evaluate(&scene.lighting(&lights), &material, position, normal);
    Ok(if args.json {
        let json = EvalJson {
            object: index,
            position,
            normal,
            breakdown: &breakdown,
        };
        serde_json::to_string(&json)?
    } else {
        let probe = Probe {
            position,
            normal,
            object: index,
        };
        to_text(&scene, &lights, &material, &probe, &breakdown)
    })
}

/// Parses `X,Y` into a pixel position (for clap).
fn parse_pixel(text: &str) -> Result<(f32, f32), String> {
    let (x, y) = text.split_once(',').ok_or_else(|| {
        format!(
            "expected a pixel X,Y such as 400,300, got \"{}\"",
            crate::scene::shortened(text)
        )
    })?;
    let number = |s: &str| match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "\"{}\" is not a pixel coordinate (a number ≥ 0)",
            crate::scene::shortened(s)
        )),
    };
    Ok((number(x)?, number(y)?))
}

/// The object, point and normal the renderers shade under pixel (x, y) of a `size` render
/// (the pixel's centre).
fn picked(scene: &crate::scene::Scene, (w, h): (u32, u32), x: f32, y: f32) -> anyhow::Result<(usize, Vec3, Vec3)> {
    if x >= w as f32 || y >= h as f32 {
        anyhow::bail!("--pixel {x},{y} lies outside the {w}x{h} image");
    }
    crate::render::check_frame_budget(scene, w, h).map_err(anyhow::Error::msg)?;
    let view = crate::render::View::new(scene, w, h);
    crate::render::pick(scene, &view, x.floor() + 0.5, y.floor() + 0.5)
        .ok_or_else(|| anyhow::anyhow!("--pixel {x},{y}: no surface there (background) in the {w}x{h} image"))
}

/// What `eval --json` prints: the point and object, and every term of the breakdown. serde_json
/// writes each f32 with its own shortest digits (0.04945, not 0.04945000261068344), vectors as
/// [x, y, z] and undefined vectors and dot products as null.
#[derive(serde::Serialize)]
struct EvalJson<'a> {
    object: usize,
    position: Vec3,
    normal: Vec3,
    #[serde(flatten)]
    breakdown: &'a Breakdown,
}
