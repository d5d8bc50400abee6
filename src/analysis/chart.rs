//! Speed against accuracy: every shading method measured on a scene (cost and error), and the
//! chart of error against cost with the Pareto front and the auto level of detail marked.

use std::time::Instant;

use plotters::prelude::*;

use super::{ErrorStats, font, ground_truth, measure};
use crate::geometry::NormalMethod;
use crate::render::Timing;
use crate::render::cpu::{SphereMode, render};
use crate::render::gpu::Offscreen;
use crate::render::{View, tessellation_level};
use crate::scene::{Scene, ShadingFrequency, Shape, Tessellation};
use crate::shading::Model;

/// Fixed levels tried, coarse to fine; the sweep stops early once the picture stops changing.
pub const LEVELS: [u32; 11] = [4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128];

/// The sweep of fixed levels stops after the first level past this many triangles: far beyond
/// an interactive frame on these machines (the plate reaches it at level 32, 1.6 million).
pub const MAX_SWEPT_TRIANGLES: usize = 1_000_000;

/// One way of shading the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Method {
    /// Phong or Blinn.
    pub model: Model,
    /// Per vertex or per fragment.
    pub shading: ShadingFrequency,
    /// Normal method (a teapot takes exact or gradient; a sphere any).
    pub normals: NormalMethod,
}

impl Method {
    /// Short label, e.g. `Blinn fragment gradient`; per vertex on a scene without spheres the
    /// normal method is left out (the teapot's vertex normals are its partials either way).
    #[must_use]
    pub fn label(&self, spheres: bool) -> String {
        let base = format!("{:?} {:?}", self.model, self.shading).to_lowercase();
        if spheres || self.shading == ShadingFrequency::Fragment {
            format!("{base} {:?}", self.normals).to_lowercase()
        } else {
            base
        }
    }
}

/// One measured configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// The method.
    pub method: Method,
    /// Whether this is the `"auto"` choice.
    pub auto: bool,
    /// The level drawn (for auto: the level of the first object).
    pub level: u32,
    /// Triangles drawn.
    pub triangles: usize,
    /// Median milliseconds per frame.
    pub median_ms: f64,
    /// Error against the ground truth.
    pub error: ErrorStats,
}

/// What the measurement renders and times with.
pub struct Setup<'a> {
    /// Image width and height.
    pub size: (u32, u32),
    /// Frames timed per configuration (GPU) after two warm-ups.
    pub frames: usize,
    /// The GPU, or `None` to time the CPU renderer.
    pub gpu: Option<&'a mut Offscreen>,
}

/// `scene` drawn with `method` at `level` (`None`: auto) for every object.
#[must_use]
pub fn configure(scene: &Scene, method: Method, level: Option<u32>) -> Scene {
    let mut s = scene.clone();
    s.model = method.model;
    s.shading = method.shading;
    for object in &mut s.objects {
        object.tessellation = level.map_or(Tessellation::Auto, |l| Tessellation::Level(i64::from(l)));
        if object.shape.normal_methods().contains(&method.normals) {
            object.normals = method.normals;
        }
    }
    s
}

/// Every method the scene can be drawn with (exact normals per fragment only: per vertex
/// they are the gradient's).
#[must_use]
pub fn methods(scene: &Scene) -> Vec<Method> {
    let spheres = scene.objects.iter().any(|o| o.shape == Shape::Sphere);
    let normals: &[NormalMethod] = if spheres {
        &[
            NormalMethod::Exact,
            NormalMethod::Gradient,
            NormalMethod::Parametric,
            NormalMethod::Averaged,
            NormalMethod::Face,
        ]
    } else {
        &[NormalMethod::Exact, NormalMethod::Gradient]
    };
    let mut out = Vec::new();
    for model in [Model::Phong, Model::Blinn] {
        for shading in [ShadingFrequency::Vertex, ShadingFrequency::Fragment] {
            for &n in normals {
                if shading == ShadingFrequency::Vertex && n == NormalMethod::Exact {
                    continue;
                }
                out.push(Method {
                    model,
                    shading,
                    normals: n,
                });
            }
        }
    }
    out
}

fn time_ms(setup: &mut Setup<'_>, scene: &Scene) -> (f64, usize) {
    let (w, h) = setup.size;
    match setup.gpu.as_deref_mut() {
        Some(gpu) => {
            gpu.draw(scene, w, h);
            gpu.draw(scene, w, h);
            let samples = (0..setup.frames)
                .map(|_| {
                    let start = Instant::now();
                    gpu.draw(scene, w, h);
                    start.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            (Timing::from_samples(samples).median_ms, gpu.renderer().triangle_count())
        }
        None => {
            let samples = (0..3)
                .map(|_| {
                    let start = Instant::now();
                    std::hint::black_box(render(scene, w, h, SphereMode::Tessellated));
                    start.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            let view = View::new(scene, w, h);
            (
                Timing::from_samples(samples).median_ms,
                crate::render::drawn_triangles(scene, &view),
            )
        }
    }
}

/// Measures one configuration against `truth`.
fn measure_one(
    setup: &mut Setup<'_>,
    scene: &Scene,
    method: Method,
    level: Option<u32>,
    truth: &crate::render::cpu::FrameBuffer,
) -> (Point, Vec<[u8; 4]>) {
    let configured = configure(scene, method, level);
    let (w, h) = setup.size;
    let frame = render(&configured, w, h, SphereMode::Tessellated);
    let error = measure(&frame, truth);
    let (median_ms, triangles) = time_ms(setup, &configured);
    let view = View::new(&configured, w, h);
    let drawn_level = if configured.objects.is_empty() {
        0
    } else {
        tessellation_level(&configured, 0, &view)
    };
    let point = Point {
        method,
        auto: level.is_none(),
        level: drawn_level,
        triangles,
        median_ms,
        error,
    };
    (point, frame.pixels)
}

/// Measures every method of `scene`: the fixed levels from coarse to the finest that still
/// changes the picture (or the first past [`MAX_SWEPT_TRIANGLES`]), and the auto choice. After
/// each method `progress` gets the share done, in [0, 1], and the points measured so far.
pub fn measure_scene(scene: &Scene, mut setup: Setup<'_>, mut progress: impl FnMut(f32, &[Point])) -> Vec<Point> {
    let methods = methods(scene);
    let (w, h) = setup.size;
    let mut points = Vec::new();
    // The ground truth depends on the model only, not on frequency, level or normal method.
    let truth_for = |model| ground_truth(&Scene { model, ..scene.clone() }, w, h);
    let mut truth: Option<(Model, crate::render::cpu::FrameBuffer)> = None;
    for (k, method) in methods.iter().enumerate() {
        if truth.as_ref().is_none_or(|(model, _)| *model != method.model) {
            truth = Some((method.model, truth_for(method.model)));
        }
        let Some((_, truth)) = truth.as_ref() else { continue };
        let mut previous: Option<Vec<[u8; 4]>> = None;
        for &level in &LEVELS {
            let (point, pixels) = measure_one(&mut setup, scene, *method, Some(level), truth);
            let past_budget = point.triangles > MAX_SWEPT_TRIANGLES;
            points.push(point);
            if past_budget || previous.as_ref() == Some(&pixels) {
                break;
            }
            previous = Some(pixels);
        }
        points.push(measure_one(&mut setup, scene, *method, None, truth).0);
        progress((k + 1) as f32 / methods.len() as f32, &points);
    }
    points
}

/// Points no other point of the same model beats in both `cost` and error (RMSE), cheapest first.
#[must_use]
pub fn pareto_front(points: &[Point], cost: impl Fn(&Point) -> f64) -> Vec<&Point> {
    let mut front: Vec<&Point> = points
        .iter()
        .filter(|p| {
            !points.iter().any(|q| {
                q.method.model == p.method.model
                    && cost(q) <= cost(p)
                    && q.error.rmse <= p.error.rmse
                    && (cost(q) < cost(p) || q.error.rmse < p.error.rmse)
            })
        })
        .collect();
    front.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
    front
}

/// The CSV of every point, one row each.
#[must_use]
pub fn to_csv(points: &[Point], spheres: bool) -> String {
    let mut out = String::from(
        "method,model,shading,normals,level,triangles,median_ms,rmse,max,silhouette_rmse,silhouette_max,peak,pixels\n",
    );
    for p in points {
        let level = if p.auto {
            format!("auto ({})", p.level)
        } else {
            p.level.to_string()
        };
        out.push_str(&format!(
            "{},{:?},{:?},{:?},{},{},{:.4},{:.4},{},{:.4},{},{:.3},{}\n",
            p.method.label(spheres),
            p.method.model,
            p.method.shading,
            p.method.normals,
            level,
            p.triangles,
            p.median_ms,
            p.error.rmse,
            p.error.max,
            p.error.silhouette_rmse,
            p.error.silhouette_max,
            p.error.peak,
            p.error.pixels
        ));
    }
    out
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A solid line with point markers.
    Line,
    /// A dashed line with point markers (the same colour solid is its twin, e.g. Phong's).
    Dashed,
    /// A broad translucent band under the other series: a front that summarises them.
    Front,
    /// Large hollow red circles over everything (the auto level of detail).
    Highlight,
}

/// One named series of points.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points, drawn joined in order.
    pub points: Vec<(f64, f64)>,
    /// Colour index into [`PALETTE`] (wrapping).
    pub color: usize,
    /// How it is drawn.
    pub style: SeriesStyle,
}

/// Nine colours far apart from each other (Tableau's, less its grey).
pub const PALETTE: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of palette entry `k`.
#[must_use]
pub fn palette(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// A log-axis tick label: plain between 0.01 and 10⁵, else in exponent form (1e-6).
fn log_label(value: &f64) -> String {
    if (0.01..1e5).contains(value) {
        let text = format!("{value:.2}");
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{value:.0e}")
    }
}

/// Point size of the legend's labels.
const LEGEND_FONT: f32 = 13.0;

/// Width of the legend beside a chart of width `w`: its longest label, within [120, w/2].
pub(super) fn legend_width(series: &[Series], w: u32) -> u32 {
    let longest = series
        .iter()
        .map(|s| font::text_width(&s.label, LEGEND_FONT))
        .fold(0.0f32, f32::max);
    ((longest + 50.0) as u32).clamp(120, w / 2)
}

/// Draws `series` on log-log axes into an RGB image of `size`, with the legend beside the
/// plot (never over the data): fronts first, under the lines they summarise, highlights last.
pub fn draw_log_chart(
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
    size: (u32, u32),
) -> Result<image::RgbImage, String> {
    font::ensure_registered();
    let (w, h) = size;
    let mut buffer = vec![255u8; (w * h * 3) as usize];
    let positive =
        |s: &Series| -> Vec<(f64, f64)> { s.points.iter().copied().filter(|(x, y)| *x > 0.0 && *y > 0.0).collect() };
    let all: Vec<(f64, f64)> = series.iter().flat_map(positive).collect();
    if all.is_empty() {
        return Err("nothing to chart".to_owned());
    }
    let (x0, x1) = all
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
    let (y0, y1) = all
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root.titled(title, (font::FAMILY, 20)).map_err(|e| e.to_string())?;
        let (plot, legend) = root.split_horizontally(w.saturating_sub(legend_width(series, w)));
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((x0 / 1.3..x1 * 1.3).log_scale(), (y0 / 1.5..y1 * 1.5).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&log_label)
            .y_label_formatter(&log_label)
            .x_labels(20)
            .y_labels(12)
            .max_light_lines(2)
            .label_style((font::FAMILY, 15))
            .axis_desc_style((font::FAMILY, 16))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        for layer in [
            SeriesStyle::Front,
            SeriesStyle::Line,
            SeriesStyle::Dashed,
            SeriesStyle::Highlight,
        ] {
            for s in series.iter().filter(|s| s.style == layer) {
                let pts = positive(s);
                let color = palette(s.color);
                match layer {
                    SeriesStyle::Front => chart.draw_series(LineSeries::new(pts, color.mix(0.3).stroke_width(10))),
                    SeriesStyle::Line => chart.draw_series(LineSeries::new(pts, color.stroke_width(2)).point_size(3)),
                    SeriesStyle::Dashed => {
                        chart
                            .draw_series(DashedLineSeries::new(pts.clone(), 7, 4, color.stroke_width(2)))
                            .map_err(|e| e.to_string())?;
                        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                    }
                    SeriesStyle::Highlight => chart.draw_series(
                        pts.into_iter()
                            .map(|p| Circle::new(p, 9, ShapeStyle::from(&RED).stroke_width(3))),
                    ),
                }
                .map_err(|e| e.to_string())?;
            }
        }
        draw_legend(&legend, series).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    image::RgbImage::from_raw(w, h, buffer).ok_or_else(|| "chart buffer size".to_owned())
}

/// The legend in its own area: one row per series, its sample drawn as the series is.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    series: &[Series],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let row = 19;
    let top = 14;
    for (k, s) in series.iter().enumerate() {
        let y = top + k as i32 * row;
        let color = palette(s.color);
        match s.style {
            SeriesStyle::Front => area.draw(&PathElement::new([(4, y), (30, y)], color.mix(0.3).stroke_width(10)))?,
            SeriesStyle::Line => area.draw(&PathElement::new([(4, y), (30, y)], color.stroke_width(2)))?,
            SeriesStyle::Dashed => {
                area.draw(&PathElement::new([(4, y), (12, y)], color.stroke_width(2)))?;
                area.draw(&PathElement::new([(18, y), (26, y)], color.stroke_width(2)))?;
            }
            SeriesStyle::Highlight => area.draw(&Circle::new((17, y), 7, ShapeStyle::from(&RED).stroke_width(3)))?,
        }
        area.draw(&Text::new(
            s.label.clone(),
            (38, y - 8),
            (font::FAMILY, f64::from(LEGEND_FONT)).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}

/// Error (RMSE + 0.01, so that exact points show on a log axis) against median ms.
fn error_axis(p: &Point) -> (f64, f64) {
    (p.median_ms, p.error.rmse + 0.01)
}

/// Chart 1: error against cost for every method, the Pareto front, and the auto choice.
pub fn methods_chart(
    title: &str,
    points: &[Point],
    spheres: bool,
    size: (u32, u32),
) -> Result<image::RgbImage, String> {
    let mut series = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    for p in points.iter().filter(|p| !p.auto) {
        let label = p.method.label(spheres);
        if !labels.contains(&label) {
            labels.push(label);
        }
    }
    // One colour per shading frequency and normal method, solid for Phong, dashed for Blinn.
    let mut variants: Vec<(ShadingFrequency, NormalMethod)> = Vec::new();
    for label in &labels {
        let Some(method) = points
            .iter()
            .find(|p| &p.method.label(spheres) == label)
            .map(|p| p.method)
        else {
            continue;
        };
        let variant = (method.shading, method.normals);
        let color = variants.iter().position(|v| *v == variant).unwrap_or_else(|| {
            variants.push(variant);
            variants.len() - 1
        });
        let pts = points
            .iter()
            .filter(|p| !p.auto && &p.method.label(spheres) == label)
            .map(error_axis)
            .collect();
        series.push(Series {
            label: label.clone(),
            points: pts,
            color,
            style: if method.model == Model::Phong {
                SeriesStyle::Line
            } else {
                SeriesStyle::Dashed
            },
        });
    }
    for (k, model) in [Model::Phong, Model::Blinn].into_iter().enumerate() {
        let front: Vec<(f64, f64)> = pareto_front(points, |p| p.median_ms)
            .into_iter()
            .filter(|p| p.method.model == model)
            .map(error_axis)
            .collect();
        series.push(Series {
            label: format!("Pareto front, {model:?}"),
            points: front,
            color: 7 * k,
            style: SeriesStyle::Front,
        });
    }
    let auto = points.iter().filter(|p| p.auto).map(error_axis).collect();
    series.push(Series {
        label: "auto level of detail".to_owned(),
        points: auto,
        color: 0,
        style: SeriesStyle::Highlight,
    });
    draw_log_chart(
        title,
        ("median ms per frame", "RMSE + 0.01 (1/255 steps)"),
        &series,
        size,
    )
}
