//! The studies behind charts 2 to 5: matching β to α, the sphere's normal methods, Gouraud
//! shading missing the highlight, and the specular lobes. Each returns the chart and its CSV.

use glam::Vec3;

use plotters::prelude::*;

use super::chart::{LEVELS, Series, SeriesStyle, draw_legend, draw_log_chart, legend_width, palette};
use super::{font, ground_truth, measure};
use crate::geometry::{NormalMethod, sphere, sphere_derivatives};
use crate::render::cpu::{SphereMode, render};
use crate::scene::{LightSpec, MaterialSpec, ObjectSpec, Scene, ShadingFrequency, Tessellation, ViewerMode};
use crate::shading::{
    Convention, Light, LightKind, Lighting, Material, Model, Viewer, halfway, reflect, shade, specular_power,
};

/// α values of the β study.
const ALPHAS: [f32; 10] = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0];

/// Specular-only samples of the unit sphere seen along +z: one normal per pixel of a grid.
fn sphere_normals(resolution: u32) -> Vec<Vec3> {
    let mut out = Vec::new();
    for j in 0..resolution {
        for i in 0..resolution {
            let x = 2.0 * (i as f32 + 0.5) / resolution as f32 - 1.0;
            let y = 2.0 * (j as f32 + 0.5) / resolution as f32 - 1.0;
            let r2 = x * x + y * y;
            if r2 < 1.0 {
                out.push(Vec3::new(x, y, (1.0 - r2).sqrt()));
            }
        }
    }
    out
}

/// The specular image (k_s = I_s = 1, no other term) under `model` with exponent `e`.
fn specular_image(normals: &[Vec3], light: Vec3, model: Model, e: f32) -> Vec<f32> {
    let lights = [Light {
        kind: LightKind::Directional(light),
        ambient: Vec3::ZERO,
        diffuse: Vec3::ZERO,
        specular: Vec3::ONE,
        attenuation: Vec3::X,
    }];
    let lighting = Lighting {
        model,
        convention: Convention::Lecture,
        viewer: Viewer::Infinite(Vec3::Z),
        global_ambient: Vec3::ZERO,
        lights: &lights,
    };
    let material = Material {
        ambient: Vec3::ZERO,
        diffuse: Vec3::ZERO,
        specular: Vec3::ONE,
        emission: Vec3::ZERO,
        shininess: e,
        halfway_exponent: e,
    };
    normals.iter().map(|&n| shade(&lighting, &material, n, n).x).collect()
}

fn rmse(a: &[f32], b: &[f32]) -> f64 {
    let sum: f64 = a.iter().zip(b).map(|(x, y)| f64::from(x - y).powi(2)).sum();
    (sum / a.len().max(1) as f64).sqrt()
}

/// The β minimizing the RMSE between Blinn(β) and Phong(α), by golden-section search on log β.
fn best_beta(normals: &[Vec3], light: Vec3, alpha: f32) -> (f32, f64) {
    let phong = specular_image(normals, light, Model::Phong, alpha);
    let cost = |log_beta: f32| rmse(&specular_image(normals, light, Model::Blinn, log_beta.exp()), &phong);
    let (mut lo, mut hi) = ((0.5 * alpha).ln(), (16.0 * alpha).ln());
    let ratio = 0.618_034_f32;
    for _ in 0..40 {
        let (a, b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if cost(a) < cost(b) { hi = b } else { lo = a }
    }
    let beta = (0.5 * (lo + hi)).exp();
    (beta, cost(beta.ln()))
}

/// Chart 2: best-matching β against α, for a light near the eye and a light far to the side.
pub fn beta_chart(size: (u32, u32)) -> Result<(image::RgbImage, String), String> {
    let normals = sphere_normals(96);
    let configurations = [
        (
            "light 20° from the eye",
            Vec3::new(20f32.to_radians().sin(), 0.0, 20f32.to_radians().cos()),
        ),
        (
            "light 75° from the eye",
            Vec3::new(0.0, 75f32.to_radians().sin(), 75f32.to_radians().cos()),
        ),
        (
            "light 140° from the eye (grazing)",
            Vec3::new(140f32.to_radians().sin(), 0.0, 140f32.to_radians().cos()),
        ),
    ];
    let mut csv = String::from("configuration,alpha,best_beta,beta_over_alpha,rmse\n");
    let mut series = Vec::new();
    for (k, (label, light)) in configurations.iter().enumerate() {
        let mut points = Vec::new();
        for &alpha in &ALPHAS {
            let (beta, error) = best_beta(&normals, *light, alpha);
            csv.push_str(&format!("{label},{alpha},{beta:.3},{:.3},{error:.5}\n", beta / alpha));
            points.push((f64::from(alpha), f64::from(beta)));
        }
        series.push(Series {
            label: (*label).to_owned(),
            points,
            color: k,
            style: SeriesStyle::Line,
        });
    }
    let rule = ALPHAS.iter().map(|&a| (f64::from(a), 4.0 * f64::from(a))).collect();
    series.push(Series {
        label: "β = 4α".to_owned(),
        points: rule,
        color: 8,
        style: SeriesStyle::Dashed,
    });
    let chart = draw_log_chart(
        "β whose Blinn image best matches Phong's α (specular only, unit sphere)",
        ("α", "best β"),
        &series,
        size,
    )?;
    Ok((chart, csv))
}

/// Largest angle (radians) between mesh normals and the exact normal p, and the mean.
fn normal_errors(bands: u32, method: NormalMethod) -> (usize, f64, f64) {
    let mesh = sphere(bands, method);
    let angles: Vec<f64> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(p, n)| f64::from(p.normalize().cross(*n).length().atan2(p.normalize().dot(*n))))
        .collect();
    let max = angles.iter().copied().fold(0.0, f64::max);
    (
        mesh.triangle_count(),
        max,
        angles.iter().sum::<f64>() / angles.len().max(1) as f64,
    )
}

/// Chart 3: angular error of each normal method against triangles, including the raw cross
/// product at the poles (it vanishes there; rounded, it points inward: 180°).
pub fn normals_chart(size: (u32, u32)) -> Result<(image::RgbImage, String), String> {
    let mut csv = String::from("method,bands,triangles,max_error_rad,mean_error_rad\n");
    let mut series = Vec::new();
    let methods = [
        ("gradient n = p", NormalMethod::Gradient),
        ("parametric ∂p/∂u × ∂p/∂v, limit at poles", NormalMethod::Parametric),
        ("averaged faces", NormalMethod::Averaged),
        ("face (flat)", NormalMethod::Face),
    ];
    for (k, (label, method)) in methods.iter().enumerate() {
        let mut points = Vec::new();
        for &bands in &LEVELS {
            let (triangles, max, mean) = normal_errors(bands, *method);
            csv.push_str(&format!("{label},{bands},{triangles},{max:.3e},{mean:.3e}\n"));
            points.push((triangles as f64, max + 1e-7));
        }
        series.push(Series {
            label: format!("{label} (max)"),
            points,
            color: k,
            style: SeriesStyle::Line,
        });
    }
    // The raw cross product ∂p/∂v × ∂p/∂u = cos u · p at the pole, with u = π/2 rounded to
    // f32 as an f32 implementation computes it: cos u is −4.4e-8, so the normal flips inward.
    let mut raw = Vec::new();
    for &bands in &LEVELS {
        let pole = sphere_derivatives(f64::from(std::f32::consts::FRAC_PI_2), 0.0);
        let error = pole
            .dv
            .cross(pole.du)
            .try_normalize()
            .map_or(std::f64::consts::FRAC_PI_2, |n| {
                f64::from(n.cross(Vec3::Y).length().atan2(n.dot(Vec3::Y)))
            });
        let triangles = 4 * bands * bands - 4 * bands;
        csv.push_str(&format!(
            "raw cross product at the poles,{bands},{triangles},{error:.3e},\n"
        ));
        raw.push((f64::from(triangles), error + 1e-7));
    }
    series.push(Series {
        label: "raw cross product at the poles (flips inward)".to_owned(),
        points: raw,
        color: 5,
        style: SeriesStyle::Dashed,
    });
    let chart = draw_log_chart(
        "Sphere normals: angular error against triangles",
        ("triangles", "max angle error + 1e-7 (rad)"),
        &series,
        size,
    )?;
    Ok((chart, csv))
}

/// A lit sphere for the Gouraud study: Phong, one point light, white highlight on red.
fn gouraud_scene(alpha: f32, shading: ShadingFrequency, level: u32) -> Scene {
    let mut scene = Scene {
        model: Model::Phong,
        shading,
        viewer: ViewerMode::Local,
        ..Scene::default()
    };
    scene.camera.eye = Vec3::new(0.0, 0.0, 4.0);
    scene.lights = vec![LightSpec::point(Vec3::new(2.0, 3.0, 4.0))];
    scene.objects = vec![ObjectSpec {
        tessellation: Tessellation::Level(i64::from(level)),
        material: MaterialSpec {
            ambient: Some(Vec3::new(0.2, 0.05, 0.05)),
            diffuse: Some(Vec3::new(0.7, 0.15, 0.15)),
            specular: Some(Vec3::splat(0.8)),
            shininess: Some(alpha),
            ..MaterialSpec::default()
        },
        ..ObjectSpec::default()
    }];
    scene
}

/// Chart 4: the highlight-peak error of per-vertex shading against tessellation, for several α
/// (per-fragment at the largest α for reference).
pub fn gouraud_chart(render_size: (u32, u32), size: (u32, u32)) -> Result<(image::RgbImage, String), String> {
    let (w, h) = render_size;
    let mut csv = String::from("alpha,shading,level,triangles,peak_error,rmse\n");
    let mut series = Vec::new();
    let cases = [
        (8.0, ShadingFrequency::Vertex),
        (32.0, ShadingFrequency::Vertex),
        (128.0, ShadingFrequency::Vertex),
        (512.0, ShadingFrequency::Vertex),
        (512.0, ShadingFrequency::Fragment),
    ];
    for (k, (alpha, shading)) in cases.into_iter().enumerate() {
        let truth = ground_truth(&gouraud_scene(alpha, shading, 8), w, h);
        let mut points = Vec::new();
        for &level in &LEVELS {
            let scene = gouraud_scene(alpha, shading, level);
            let error = measure(&render(&scene, w, h, SphereMode::Tessellated), &truth);
            let triangles = 4 * level * level - 4 * level;
            csv.push_str(&format!(
                "{alpha},{shading:?},{level},{triangles},{:.2},{:.3}\n",
                error.peak, error.rmse
            ));
            points.push((f64::from(triangles), error.peak + 0.1));
        }
        series.push(Series {
            label: format!("α = {alpha}, per {shading:?}").to_lowercase(),
            points,
            color: k,
            style: SeriesStyle::Line,
        });
    }
    let chart = draw_log_chart(
        "Gouraud misses the highlight: peak error against tessellation",
        ("triangles", "highlight-peak error + 0.1 (1/255 steps)"),
        &series,
        size,
    )?;
    Ok((chart, csv))
}

/// The specular lobes in the plane of l and n (lecture, "Modified Phong Model"): S against the
/// view angle θ_v from n (degrees, −90 to 90, negative on the far side from the light, where
/// the mirror direction r lies), for a light θ_l from n.
#[derive(Clone, Debug, PartialEq)]
pub struct Lobes {
    /// Phong's max(v·r, 0)^α.
    pub phong: Vec<(f64, f64)>,
    /// Blinn's max(n·h, 0)^β.
    pub blinn: Vec<(f64, f64)>,
}

/// The point at `degrees` from n toward +x in the plane of l and n (n = +y).
fn in_plane(degrees: f32) -> Vec3 {
    let (s, c) = degrees.to_radians().sin_cos();
    Vec3::new(s, c, 0.0)
}

/// Both lobes for exponents `alpha` and `beta` and a light `light_deg` from n, one sample per
/// degree, each computed by the shading core's `reflect`, `halfway` and `specular_power`.
#[must_use]
pub fn lobes(alpha: f32, beta: f32, light_deg: f32) -> Lobes {
    lobes_along(alpha, beta, light_deg, |_, view_deg| in_plane(view_deg))
}

/// Both lobes for a light `light_deg` from n (n = +y, l in the xy plane) at the view directions
/// `view(r, angle)` gives for angles from −90° to 90°, one sample per degree.
fn lobes_along(alpha: f32, beta: f32, light_deg: f32, view: impl Fn(Vec3, f32) -> Vec3) -> Lobes {
    let n = Vec3::Y;
    let l = in_plane(light_deg);
    let r = reflect(l, n);
    let mut out = Lobes {
        phong: Vec::with_capacity(181),
        blinn: Vec::with_capacity(181),
    };
    for step in 0..=180u8 {
        let angle = f32::from(step) - 90.0;
        let v = view(r, angle);
        let n_dot_h = halfway(l, v).map_or(0.0, |h| n.dot(h));
        out.phong
            .push((f64::from(angle), f64::from(specular_power(v.dot(r), alpha))));
        out.blinn
            .push((f64::from(angle), f64::from(specular_power(n_dot_h, beta))));
    }
    out
}

/// Both lobes across the plane of l and n, through the mirror direction r: v = cos t r + sin t z
/// with z the plane's normal (v turned `t` degrees out of the plane, about the in-plane axis
/// r × z), for t from −90° to 90°, one sample per degree. Out of
/// the plane h no longer halves the angle between r and v, so β = 4α no longer matches.
#[must_use]
pub fn lobes_across(alpha: f32, beta: f32, light_deg: f32) -> Lobes {
    lobes_along(alpha, beta, light_deg, |r, t| {
        let (s, c) = t.to_radians().sin_cos();
        c * r + s * Vec3::Z
    })
}

/// How far Blinn's lobe at `beta` lies from Phong's at `alpha` on the two slices the lobe
/// window plots (in the plane of l and n, and across it through r) for a light `light_deg` from
/// n: the RMS of their difference over every sample of both.
#[must_use]
pub fn slices_rmse(alpha: f32, beta: f32, light_deg: f32) -> f64 {
    let (inside, across) = (lobes(alpha, beta, light_deg), lobes_across(alpha, beta, light_deg));
    let pairs = inside
        .phong
        .iter()
        .zip(&inside.blinn)
        .chain(across.phong.iter().zip(&across.blinn));
    let (sum, count) = pairs.fold((0.0, 0usize), |(sum, count), (p, b)| {
        (sum + (p.1 - b.1).powi(2), count + 1)
    });
    (sum / count.max(1) as f64).sqrt()
}

/// The β of least [`slices_rmse`] for Phong's `alpha` and a light `light_deg` from n, by
/// golden-section search on log β. With α = 0 both lobes are flat and β = 0 matches.
#[must_use]
pub fn best_beta_on_slices(alpha: f32, light_deg: f32) -> f32 {
    if alpha <= 0.0 {
        return 0.0;
    }
    let cost = |log_beta: f32| slices_rmse(alpha, log_beta.exp(), light_deg);
    let (mut lo, mut hi) = ((0.5 * alpha).ln(), (16.0 * alpha).ln());
    let ratio = 0.618_034_f32;
    for _ in 0..40 {
        let (a, b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if cost(a) < cost(b) { hi = b } else { lo = a }
    }
    (0.5 * (lo + hi)).exp()
}

/// The β whose Blinn image best matches Phong's α (the `chart --kind beta` study) for a light
/// `light_deg` from the normal seen along its mirror direction: the study's light then lies
/// 2 `light_deg` from the eye.
/// With α = 0 both lobes are flat (0^0 = 1 wherever lit) and β = 0 matches.
#[must_use]
pub fn best_beta_for_light(alpha: f32, light_deg: f32) -> f32 {
    if alpha <= 0.0 {
        return 0.0;
    }
    let angle = (2.0 * light_deg).to_radians();
    best_beta(&sphere_normals(48), Vec3::new(angle.sin(), 0.0, angle.cos()), alpha).0
}

/// `chart --kind lobe`: both lobes for `material` and a light `light_deg` from n, with Blinn at
/// the best-matching β beside the material's own β.
pub fn lobe_chart(material: &Material, light_deg: f32, size: (u32, u32)) -> Result<(image::RgbImage, String), String> {
    let (alpha, beta) = (material.shininess, material.halfway_exponent);
    let best = best_beta_for_light(alpha, light_deg);
    let (own, matched) = (lobes(alpha, beta, light_deg), lobes(alpha, best, light_deg));
    let mut csv = String::from("view_deg,phong,blinn,blinn_best\n");
    for ((p, b), m) in own.phong.iter().zip(&own.blinn).zip(&matched.blinn) {
        csv.push_str(&format!("{},{:.6},{:.6},{:.6}\n", p.0, p.1, b.1, m.1));
    }
    // Phong's curve is drawn broad under the others, and the best β's dashed: where the curves
    // agree all of them still show.
    const STROKE_WIDTHS: [u32; 3] = [5, 2, 2];
    let series = [
        Series {
            label: format!("Phong (v·r)^α, α = {alpha}"),
            points: own.phong,
            color: 0,
            style: SeriesStyle::Line,
        },
        Series {
            label: format!("Blinn (n·h)^β, β = {beta}"),
            points: own.blinn,
            color: 1,
            style: SeriesStyle::Line,
        },
        Series {
            label: format!("Blinn at the best β = {best:.1}"),
            points: matched.blinn,
            color: 2,
            style: SeriesStyle::Dashed,
        },
    ];
    font::ensure_registered();
    let (w, h) = size;
    let mut buffer = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let title = format!("specular lobes in the plane of l and n, light {light_deg}° from n");
        let root = root.titled(&title, (font::FAMILY, 20)).map_err(|e| e.to_string())?;
        let (plot, legend) = root.split_horizontally(w.saturating_sub(legend_width(&series, w)));
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-90.0..90.0, 0.0..1.05)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("view angle θ_v from n (degrees)")
            .y_desc("S")
            .label_style((font::FAMILY, 14))
            .axis_desc_style((font::FAMILY, 15))
            .draw()
            .map_err(|e| e.to_string())?;
        for (s, width) in series.iter().zip(STROKE_WIDTHS) {
            let style = palette(s.color).stroke_width(width);
            let points = s.points.iter().copied();
            match s.style {
                SeriesStyle::Dashed => chart.draw_series(DashedLineSeries::new(points, 9, 6, style)),
                _ => chart.draw_series(LineSeries::new(points, style)),
            }
            .map_err(|e| e.to_string())?;
        }
        draw_legend(&legend, &series).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    let image = image::RgbImage::from_raw(w, h, buffer).ok_or_else(|| "chart buffer size".to_owned())?;
    Ok((image, csv))
}
