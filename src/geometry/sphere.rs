//! The unit sphere from its parametric form, with three ways to find its normals.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::{Vec2, Vec3};

use super::{Mesh, NormalMethod, SurfaceDerivatives, parametric_normal};

/// The lecture's parametric sphere with y and z swapped so the poles sit on the up axis:
/// p(u, v) = (cos u sin v, sin u, cos u cos v), latitude u in [−π/2, π/2], longitude v in [0, 2π].
/// Evaluated in f64 and rounded, so seam and pole positions come out exactly equal.
#[must_use]
pub fn sphere_derivatives(u: f64, v: f64) -> SurfaceDerivatives {
    let (su, cu) = u.sin_cos();
    let (sv, cv) = v.sin_cos();
    let f = |x: f64, y: f64, z: f64| Vec3::new(x as f32, y as f32, z as f32);
    SurfaceDerivatives {
        p: f(cu * sv, su, cu * cv),
        du: f(-su * sv, cu, -su * cv),
        dv: f(cu * cv, 0.0, -cu * sv),
        duv: f(-su * cv, 0.0, su * sv),
    }
}

/// The unit sphere with `bands` latitude bands and 2·`bands` longitude segments
/// (4·bands² − 4·bands triangles: the pole rows drop their degenerate triangles).
///
/// Normal error against the exact normal p: gradient and parametric are exact to f32 rounding
/// (the parametric cross product is cos u · p, so at the poles the limit normal ±y is used);
/// averaged normals are exact at the poles and lean by up to 0.2·π/bands radians elsewhere
/// (measured: 0.19 at 4 bands, 0.17 at 64); face normals are off by up to 0.71·π/bands, at the
/// facet corners.
#[must_use]
pub fn sphere(bands: u32, normals: NormalMethod) -> Mesh {
    let bands = bands.max(2);
    let segments = 2 * bands;
    let mut mesh = Mesh::default();
    for i in 0..=bands {
        let u = FRAC_PI_2 - PI * f64::from(i) / f64::from(bands);
        let inward = Vec2::new(if i == 0 { -1.0 } else { 1.0 }, 1.0);
        for j in 0..=segments {
            let v = 2.0 * PI * f64::from(j % segments) / f64::from(segments);
            let mut d = sphere_derivatives(u, v);
            if i == 0 || i == bands {
                d.p = Vec3::new(0.0, d.p.y.signum(), 0.0);
            }
            let n = match normals {
                NormalMethod::Parametric => parametric_normal(&d, inward).map_or(d.p, |n| -n),
                _ => d.p,
            };
            mesh.positions.push(d.p);
            mesh.normals.push(n);
        }
    }
    mesh.push_grid(0, bands, segments, false);
    match normals {
        NormalMethod::Averaged => mesh.average_face_normals(),
        NormalMethod::Face => mesh = mesh.with_face_normals(),
        NormalMethod::Exact | NormalMethod::Gradient | NormalMethod::Parametric => {}
    }
    mesh
}
