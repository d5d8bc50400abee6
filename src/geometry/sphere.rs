//! The unit sphere from its parametric form, with three ways to find its normals.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::{Vec2, Vec3, Vec4};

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

/// The part of the unit sphere a viewer sees, as a cap around the axis toward the eye whose
/// rim is the outline: what exact per-fragment shading draws, since only the outline and the
/// depth come from its triangles. Built as the hemisphere a viewer far along +z sees (polar
/// angle θ from +z, angle φ around it, evaluated in f64); [`silhouette_cap_point`] moves each
/// vertex to where an eye sees it.
///
/// `level` is the sphere's bands: the rim has the 2·level segments of the UV sphere's equator,
/// ⌈level/2⌉ rings step by at most π/level along the meridians, as the bands do, and a ring of
/// radius sin θ takes 2·level·√(sin θ) segments, as a half-pixel chord asks of a circle of that
/// radius (segments ∝ √radius). Rings of different counts are zipped together, sharing every
/// vertex, so there are no cracks.
#[must_use]
pub fn silhouette_cap(level: u32) -> Mesh {
    let level = level.max(2);
    let rings = level.div_ceil(2);
    let mut mesh = Mesh::default();
    let push = |mesh: &mut Mesh, theta: f64, phi: f64| {
        let p = Vec3::new(
            (theta.sin() * phi.cos()) as f32,
            (theta.sin() * phi.sin()) as f32,
            theta.cos() as f32,
        );
        mesh.positions.push(p);
        mesh.normals.push(p);
    };
    push(&mut mesh, 0.0, 0.0);
    let mut previous = (0u32, 1u32);
    for k in 1..=rings {
        let theta = FRAC_PI_2 * f64::from(k) / f64::from(rings);
        let segments = (f64::from(2 * level) * theta.sin().sqrt()).ceil().max(3.0) as u32;
        let first = mesh.positions.len() as u32;
        for j in 0..segments {
            push(&mut mesh, theta, 2.0 * PI * f64::from(j) / f64::from(segments));
        }
        zip_rings(&mut mesh, previous, (first, segments));
        previous = (first, segments);
    }
    mesh
}

/// Triangles between an inner ring and the next outer one, each given as (first vertex,
/// count) with its vertices evenly spaced from φ = 0, counter-clockwise from outside: the next
/// triangle advances whichever ring's next vertex comes first around the axis.
fn zip_rings(mesh: &mut Mesh, (inner, n_inner): (u32, u32), (outer, n_outer): (u32, u32)) {
    let (mut i, mut j) = (0, 0);
    while i < n_inner || j < n_outer {
        let (a, b) = (inner + i % n_inner, outer + j % n_outer);
        // (j + 1)/n_outer ≤ (i + 1)/n_inner, in integers.
        if j < n_outer && (i == n_inner || (j + 1) * n_inner <= (i + 1) * n_outer) {
            mesh.push_triangle(a, b, outer + (j + 1) % n_outer);
            j += 1;
        } else {
            mesh.push_triangle(a, b, inner + (i + 1) % n_inner);
            i += 1;
        }
    }
}

/// Where the vertex `q` of [`silhouette_cap`] (the hemisphere toward +z) goes for an `eye` in
/// the sphere's space: w = 1 the eye point (outside the sphere), w = 0 the direction toward a
/// viewer at infinity. The eye sees the cap p·a ≥ c around a = eye/|eye|, with c = 1/|eye|
/// (where the tangent cone touches) or 0; each vertex keeps its angle around the axis and
/// takes the height p·a = c + (1 − c) q·z, so the rim (q·z = 0) lands on the outline. Square
/// roots only, no trigonometry: lavapipe's acos strayed by 1e-4 from Rust's.
#[must_use]
pub fn silhouette_cap_point(q: Vec3, eye: Vec4) -> Vec3 {
    let distance = eye.truncate().length();
    let axis = eye.truncate() / distance;
    let c = if eye.w == 1.0 { 1.0 / distance } else { 0.0 };
    let height = c + (1.0 - c) * q.z;
    let around = q.truncate().length();
    let spread = if around > 0.0 {
        (1.0 - height * height).max(0.0).sqrt() / around
    } else {
        0.0
    };
    let (t1, t2) = orthonormal_basis(axis);
    spread * (q.x * t1 + q.y * t2) + height * axis
}

/// Two unit vectors that make a right-handed orthonormal basis (t1, t2, n) with unit `n`,
/// without a branch on n's direction (Duff et al., "Building an Orthonormal Basis, Revisited").
fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// Whether a [`silhouette_cap`] can show the sphere to `eye` (as in [`silhouette_cap_point`]):
/// a viewer at infinity along a direction, or an eye point clear of the surface (inside it,
/// the eye sees the whole sphere and the UV sphere is drawn instead).
#[must_use]
pub fn cap_sees_sphere(eye: Vec4) -> bool {
    let distance = eye.truncate().length();
    if eye.w == 1.0 {
        distance > 1.0 + CAP_EYE_CLEARANCE
    } else {
        distance > 0.0 && distance.is_finite()
    }
}

/// How far outside the unit sphere an eye point must be for [`cap_sees_sphere`]: closer, the
/// cap it sees shrinks toward a point (its heights c + (1 − c) q·z all near 1) and f32 can no
/// longer tell its rings apart.
const CAP_EYE_CLEARANCE: f32 = 1e-3;
