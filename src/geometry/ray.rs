//! Rays against the surfaces themselves: triangles, the unit sphere and bicubic patches, and
//! the exact surface point a renderer shades where a view ray crosses a tessellated chord.
//! One definition each: the CPU renderer, the ground truth and picking call these, and
//! `shaders/surface.wgsl` mirrors [`exact_sphere_point`] and [`exact_patch_point`].

use glam::{Mat3, Vec2, Vec3};

use super::bezier::inward_sign;
use super::{BicubicPatch, SurfaceDerivatives, body_seed, parametric_normal, teapot_patches};

/// Möller–Trumbore: distance along the ray and barycentrics (u, v) of the hit, if any.
#[must_use]
pub fn ray_triangle(origin: Vec3, direction: Vec3, [a, b, c]: [Vec3; 3]) -> Option<(f32, f32, f32)> {
    let (e1, e2) = (b - a, c - a);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = direction.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some((t, u, v))
}

/// Both roots t0 ≤ t1 of |o + t d| = 1 (the ray meets the unit sphere), if real.
#[must_use]
pub fn ray_unit_sphere(o: Vec3, d: Vec3) -> Option<(f32, f32)> {
    let a = d.dot(d);
    let half_b = o.dot(d);
    let c = o.dot(o) - 1.0;
    let discriminant = half_b * half_b - a * c;
    if !(discriminant >= 0.0 && a > 0.0) {
        return None;
    }
    let root = discriminant.sqrt();
    Some(((-half_b - root) / a, (-half_b + root) / a))
}

/// The last iterate of [`ray_patch`]: the patch's derivatives there, its (u, v) and t.
#[derive(Clone, Copy, Debug)]
pub struct PatchIterate {
    /// The point and partials at `uv`.
    pub at: SurfaceDerivatives,
    /// The parameters.
    pub uv: Vec2,
    /// Where the ray o + t d stands.
    pub t: f32,
}

impl PatchIterate {
    /// |p(u, v) − (o + t d)|: how far the iterate lies from the ray.
    #[must_use]
    pub fn residual(&self, o: Vec3, d: Vec3) -> f32 {
        (self.at.p - (o + self.t * d)).length()
    }
}

/// Newton's method on p(u, v) − (o + t d) = 0 from (`start`, t = 0): up to `steps` steps, the
/// parameters clamped to the patch, leaving after the first once the residual is below
/// `settled` (0: every step is taken). Returns the last iterate, evaluated once for the
/// caller's residual and point together, or `None` when the Jacobian [∂p/∂u, ∂p/∂v, −d] is
/// singular. Only the caller's residual judges the result.
#[must_use]
pub fn ray_patch(
    patch: &BicubicPatch,
    o: Vec3,
    d: Vec3,
    start: Vec2,
    steps: u32,
    settled: f32,
) -> Option<PatchIterate> {
    let uv = start.clamp(Vec2::ZERO, Vec2::ONE);
    let mut iterate = PatchIterate {
        at: patch.evaluate_partials(uv.x, uv.y),
        uv,
        t: 0.0,
    };
    for step in 0..steps {
        let f = iterate.at.p - (o + iterate.t * d);
        if step > 0 && f.length() < settled {
            break;
        }
        let change = newton_step(&iterate.at, d, f)?;
        let uv = (iterate.uv + change.truncate()).clamp(Vec2::ZERO, Vec2::ONE);
        iterate = PatchIterate {
            at: patch.evaluate_partials(uv.x, uv.y),
            uv,
            t: iterate.t + change.z,
        };
    }
    Some(iterate)
}

/// One Newton step on p(u, v) − (o + t d) = 0 where the patch's derivatives are `at` and the
/// residual is `f`: the change of (u, v, t), or `None` where the Jacobian [∂p/∂u, ∂p/∂v, −d]
/// is singular.
fn newton_step(at: &SurfaceDerivatives, d: Vec3, f: Vec3) -> Option<Vec3> {
    let jacobian = Mat3::from_cols(at.du, at.dv, -d);
    (jacobian.determinant().abs() >= 1e-12).then(|| jacobian.inverse() * (-f))
}

/// A surface point and its unit normal, in the shape's own space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point.
    pub position: Vec3,
    /// The unit normal there (outward).
    pub normal: Vec3,
}

/// Where the view ray through `o` (direction `d`, object space) enters the unit sphere, with
/// its gradient normal n = p; `None` where it misses. `o` may lie anywhere on the ray (on a
/// hull around the sphere, or on a chord inside it): the entry is the smaller root.
#[must_use]
pub fn exact_sphere_point(o: Vec3, d: Vec3) -> Option<SurfacePoint> {
    let (t0, _) = ray_unit_sphere(o, d)?;
    let position = o + t0 * d;
    Some(SurfacePoint {
        position,
        normal: position.normalize_or(Vec3::Y),
    })
}

/// The sphere point a fragment on the sphere's mesh shades: where its view ray through the
/// chord point `o` enters the unit sphere ([`exact_sphere_point`]); the chord lies inside the
/// sphere, so the ray meets it, and where rounding says it misses (at the rim) the chord
/// point pushed out to the sphere.
#[must_use]
pub fn sphere_fragment_point(o: Vec3, d: Vec3) -> SurfacePoint {
    exact_sphere_point(o, d).unwrap_or_else(|| {
        let n = o.normalize_or(Vec3::Y);
        SurfacePoint { position: n, normal: n }
    })
}

/// The most Newton steps a fragment spends on the ray/patch equation: the solve's steps where
/// its seed lies on chords coarser than level 9's (`render::teapot_newton_steps` chooses).
pub const FRAGMENT_NEWTON_STEPS: u32 = 2;
/// The residual (object units) at which a fragment's solve stops before its last step. The
/// first is always taken: a seed that close lies beside the ray, not on it, and where the
/// surface turns sharply its normal is not the hit's. One step from a seed on level 9's chords
/// mostly lands below it, with the normal the two-step solve's within 4 × 10⁻⁵ radians on
/// average and 1.3 × 10⁻³ at worst (at the lid's rim); from level 9 up the renderers take that
/// one step only.
pub const FRAGMENT_NEWTON_SETTLED: f32 = 3e-5;
/// Largest residual (object units, the teapot spans 2) at which a fragment's Newton solve
/// counts as converged: it only tells a solve that found the surface from one that left the
/// patch or diverged, so it sits far above rounding and far below a pixel.
pub const FRAGMENT_NEWTON_TOLERANCE: f32 = 1e-3;

/// The point of the patch that the view ray through the chord point `o` (direction `d`,
/// object space) hits, by up to `steps` Newton steps (1 or [`FRAGMENT_NEWTON_STEPS`]) from the
/// interpolated parameters `seed` (after the first, none more once the residual is below
/// [`FRAGMENT_NEWTON_SETTLED`]: each step costs an evaluation of the patch), and the patch
/// normal there (limit normal at collapsed edges, `outward` = +1 or −1 for the data's
/// orientation), both from the Bernstein sums. `None` where the solve leaves the patch, does
/// not converge or meets a singular Jacobian: the renderers then shade the chord point with
/// the patch normal at `seed` (never a NaN, never a hole).
#[must_use]
pub fn exact_patch_point(
    patch: &BicubicPatch,
    o: Vec3,
    d: Vec3,
    seed: Vec2,
    outward: f32,
    steps: u32,
) -> Option<SurfacePoint> {
    let last = ray_patch(patch, o, d, seed, steps, FRAGMENT_NEWTON_SETTLED)?;
    (last.residual(o, d) < FRAGMENT_NEWTON_TOLERANCE).then(|| point_from(&last.at, last.uv, outward))
}

/// Newton steps a join fragment spends on the body in front of it (from a seed read off its
/// angle and height, farther than the interpolated seed of its own patch).
pub const JOIN_NEWTON_STEPS: u32 = 4;

/// The body's point on the view ray through `p` (a point of the handle or the spout, direction
/// `d`, teapot space) where the body lies in front of `p` (nearer the eye, t < 0 on p + t d),
/// by [`JOIN_NEWTON_STEPS`] Newton steps from [`body_seed`]; `None` where the body is behind
/// or the solve does not find it. Any point of the surface on the ray in front of `p` hides it,
/// so a fragment whose point has one is discarded: where the spout and handle meet the body,
/// the patches decide which is in front, not the chords.
#[must_use]
pub fn body_point_in_front(p: Vec3, d: Vec3) -> Option<Vec3> {
    let (index, seed) = body_seed(p);
    let body = &teapot_patches()[index];
    let last = ray_patch(body, p, d, seed, JOIN_NEWTON_STEPS, 0.0)?;
    (last.t < 0.0 && last.residual(p, d) < FRAGMENT_NEWTON_TOLERANCE).then_some(last.at.p)
}

/// The patch's point and unit normal at `uv` (limit normal at collapsed edges).
#[must_use]
pub fn patch_point(patch: &BicubicPatch, uv: Vec2, outward: f32) -> SurfacePoint {
    point_from(&patch.evaluate(uv.x, uv.y), uv, outward)
}

/// The point and unit normal from the derivatives `d` at `uv`.
fn point_from(d: &SurfaceDerivatives, uv: Vec2, outward: f32) -> SurfacePoint {
    let inward = Vec2::new(inward_sign(uv.x), inward_sign(uv.y));
    SurfacePoint {
        position: d.p,
        normal: parametric_normal(d, inward).map_or(Vec3::Y, |n| outward * n),
    }
}
