//! `chart`: speed against accuracy, measured on a scene and drawn with plotters.

use std::path::PathBuf;

use super::{BackendChoice, parse_size, scene_or_default};
use crate::analysis::chart::{Setup, measure_scene, methods_chart, to_csv};
use crate::analysis::studies;
use crate::scene::Shape;

/// Which chart to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ChartKind {
    /// Error against cost for every method on the scene, Pareto front and auto choice marked.
    Methods,
    /// For α from 1 to 1000, the β whose Blinn image is closest to the Phong image.
    Beta,
    /// Angular error of the sphere's normal methods against triangle count.
    Normals,
    /// Gouraud's highlight-peak error against tessellation for several α.
    Gouraud,
    /// The specular lobes of Phong and Blinn in the plane of l and n, for the scene's first
    /// object and a light `--light-angle` from the normal, with the best-matching β.
    Lobe,
}

/// Arguments of `chart`.
#[derive(Debug, clap::Args)]
pub struct ChartArgs {
    /// Scene file (default: the built-in scene); used by the methods chart.
    pub scene: Option<PathBuf>,
    /// Output PNG file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write every measured point as CSV here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Which chart.
    #[arg(long, value_enum, default_value = "methods")]
    pub kind: ChartKind,
    /// Size of the renders measured, WxH.
    #[arg(long, value_parser = parse_size, default_value = "480x360")]
    pub size: (u32, u32),
    /// Frames timed per configuration on the GPU.
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub frames: u32,
    #[command(flatten)]
    pub renderer: BackendChoice,
    /// For the lobe chart: the light's angle from the normal, in degrees [0, 89].
    #[arg(long, default_value_t = 30.0, value_parser = parse_light_angle)]
    pub light_angle: f32,
}

/// Parses a light angle in degrees, in [0, 89] (for clap).
fn parse_light_angle(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(v) if (0.0..=89.0).contains(&v) => Ok(v),
        _ => Err(format!(
            "\"{}\" must be an angle in degrees in [0, 89]",
            crate::scene::shortened(text)
        )),
    }
}

const CHART_SIZE: (u32, u32) = (960, 640);

/// Measures and draws the chart; writes the PNG (and CSV) only when everything worked.
pub fn chart(args: &ChartArgs) -> anyhow::Result<String> {
    let scene_file = args.scene.as_deref().map(|path| ("the scene", path));
    let outputs: Vec<_> = std::iter::once(("-o", args.output.as_path()))
        .chain(args.csv.as_deref().map(|path| ("--csv", path)))
        .collect();
    crate::io::refuse_same_files(scene_file.as_slice(), &outputs)?;
    if args.scene.is_some() && matches!(args.kind, ChartKind::Beta | ChartKind::Normals | ChartKind::Gouraud) {
        anyhow::bail!(
            "--kind {} measures the lecture's own unit-sphere study and reads no scene; leave the scene out \
             (the methods and lobe charts read one)",
            format!("{:?}", args.kind).to_lowercase()
        );
    }
    let (image, csv) = match args.kind {
        ChartKind::Methods => {
            let scene = scene_or_default(args.scene.as_deref())?;
            if scene.objects.is_empty() {
                anyhow::bail!(
                    "the methods chart measures the error of the scene's objects, and the scene has none; \
                     add an [[objects]] entry"
                );
            }
            let mut gpu = args.renderer.open()?;
            let backend = gpu
                .as_ref()
                .map_or_else(|| "CPU".to_owned(), |g| g.context.adapter.name.clone());
            let setup = Setup {
                size: args.size,
                frames: args.frames as usize,
                gpu: gpu.as_mut(),
            };
            let points = measure_scene(&scene, setup, |_, _| {});
            let spheres = scene.objects.iter().any(|o| o.shape == Shape::Sphere);
            let name = args
                .scene
                .as_ref()
                .map_or_else(|| "built-in scene".to_owned(), |p| p.display().to_string());
            let title = format!(
                "{name}: error against cost ({}x{}, {backend})",
                args.size.0, args.size.1
            );
            (
                methods_chart(&title, &points, spheres, CHART_SIZE).map_err(anyhow::Error::msg)?,
                to_csv(&points, spheres),
            )
        }
        ChartKind::Beta => studies::beta_chart(CHART_SIZE).map_err(anyhow::Error::msg)?,
        ChartKind::Normals => studies::normals_chart(CHART_SIZE).map_err(anyhow::Error::msg)?,
        ChartKind::Gouraud => studies::gouraud_chart(args.size, CHART_SIZE).map_err(anyhow::Error::msg)?,
        ChartKind::Lobe => {
            let scene = scene_or_default(args.scene.as_deref())?;
            if scene.objects.is_empty() {
                anyhow::bail!("the lobe chart uses the scene's first object, and the scene has none");
            }
            studies::lobe_chart(&scene.material(0), args.light_angle, CHART_SIZE).map_err(anyhow::Error::msg)?
        }
    };
    // Both files are written in full beside their places first, then put in place, so a CSV
    // that cannot be written leaves no chart behind (and the reverse).
    let png = crate::io::png_bytes(&image::DynamicImage::ImageRgb8(image).to_rgba8())?;
    let chart = crate::io::stage(&args.output, &png).map_err(|e| crate::io::cannot_write(&args.output, &e))?;
    let csv = match &args.csv {
        Some(path) => {
            let staged = crate::io::stage(path, csv.as_bytes()).map_err(|e| crate::io::cannot_write(path, &e))?;
            Some((staged, path))
        }
        None => None,
    };
    chart.commit().map_err(|e| crate::io::cannot_write(&args.output, &e))?;
    if let Some((staged, path)) = csv {
        staged.commit().map_err(|e| crate::io::cannot_write(path, &e))?;
    }
    Ok(format!("wrote {}", args.output.display()))
}
