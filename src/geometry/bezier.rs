//! Bicubic Bezier patches and parametric normals n = ∂p/∂u × ∂p/∂v (lecture, "Parametric Form").

use glam::{Vec2, Vec3};

/// p and its partial derivatives at one parameter point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceDerivatives {
    /// p(u, v).
    pub p: Vec3,
    /// ∂p/∂u.
    pub du: Vec3,
    /// ∂p/∂v.
    pub dv: Vec3,
    /// ∂²p/∂u∂v, used for the limit normal where an edge collapses to a point.
    pub duv: Vec3,
}

/// Below this ratio |∂p/∂u × ∂p/∂v| / max(|∂p/∂u|, |∂p/∂v|)², the cross product is treated as zero.
pub const DEGENERATE_RATIO: f32 = 1e-5;

/// Whether ∂p/∂u × ∂p/∂v vanishes at `d` (see [`DEGENERATE_RATIO`]): a collapsed edge, where
/// the raw formula gives no direction and [`parametric_normal`] takes the limit normal.
#[must_use]
pub fn partials_degenerate(d: &SurfaceDerivatives) -> bool {
    let scale = d.du.length_squared().max(d.dv.length_squared());
    d.du.cross(d.dv).length() <= DEGENERATE_RATIO * scale
}

/// Unit normal along ∂p/∂u × ∂p/∂v, with the limit normal where the cross product vanishes.
///
/// Where an edge collapses to a point (the sphere's poles, the teapot's lid top and bottom
/// centre) one partial is zero along the edge. If ∂p/∂v = 0 along u = u0, then near the edge
/// ∂p/∂v(u0 + t, v) ≈ t ∂²p/∂u∂v, so the normal tends to sign(t) · ∂p/∂u × ∂²p/∂u∂v; likewise
/// sign(t) · ∂²p/∂u∂v × ∂p/∂v where ∂p/∂u = 0. `inward` gives sign(t) for u and v: +1 at the
/// low end of the parameter domain, −1 at the high end. `None` only if no derivative helps.
#[must_use]
pub fn parametric_normal(d: &SurfaceDerivatives, inward: Vec2) -> Option<Vec3> {
    if !partials_degenerate(d) {
        return crate::math::safe_normalize(d.du.cross(d.dv));
    }
    let limit = if d.dv.length_squared() < d.du.length_squared() {
        inward.x * d.du.cross(d.duv)
    } else {
        inward.y * d.duv.cross(d.dv)
    };
    crate::math::safe_normalize(limit)
}

/// The point at t on the cubic Bezier curve with control points `c`, by repeated interpolation.
/// Each step is exact at t = 0, at t = 1 and between equal points.
fn de_casteljau(c: [Vec3; 4], t: f32) -> Vec3 {
    let lerp = |a: Vec3, b: Vec3| if a == b { a } else { a * (1.0 - t) + b * t };
    let (a, b, d) = (lerp(c[0], c[1]), lerp(c[1], c[2]), lerp(c[2], c[3]));
    let (e, f) = (lerp(a, b), lerp(b, d));
    lerp(e, f)
}

/// The cubic Bernstein polynomials B0..B3 at t.
fn bernstein(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

/// Derivatives dB0/dt..dB3/dt at t.
fn bernstein_derivative(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [
        -3.0 * s * s,
        3.0 * s * (s - 2.0 * t),
        3.0 * t * (2.0 * s - t),
        3.0 * t * t,
    ]
}

/// A bicubic Bezier patch p(u, v) = Σ_i Σ_j B_i(v) B_j(u) P_ij, u along a row, v down the rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BicubicPatch {
    /// Control points, `control[row][column]`: row i goes with v, column j with u.
    pub control: [[Vec3; 4]; 4],
}

impl BicubicPatch {
    /// p, ∂p/∂u, ∂p/∂v and ∂²p/∂u∂v at (u, v) in [0, 1]².
    ///
    /// p comes from de Casteljau's construction, which reproduces a row of equal control points
    /// exactly, so a collapsed edge evaluates to one point and its triangles are exactly degenerate.
    #[must_use]
    pub fn evaluate(&self, u: f32, v: f32) -> SurfaceDerivatives {
        let (bu, du) = (bernstein(u), bernstein_derivative(u));
        let (bv, dv) = (bernstein(v), bernstein_derivative(v));
        let mut rows = [Vec3::ZERO; 4];
        let mut out = SurfaceDerivatives {
            p: Vec3::ZERO,
            du: Vec3::ZERO,
            dv: Vec3::ZERO,
            duv: Vec3::ZERO,
        };
        for (i, row) in self.control.iter().enumerate() {
            rows[i] = de_casteljau(*row, u);
            let along_u = du[0] * row[0] + du[1] * row[1] + du[2] * row[2] + du[3] * row[3];
            let across = bu[0] * row[0] + bu[1] * row[1] + bu[2] * row[2] + bu[3] * row[3];
            out.du += bv[i] * along_u;
            out.dv += dv[i] * across;
            out.duv += dv[i] * along_u;
        }
        out.p = de_casteljau(rows, v);
        out
    }
}

impl BicubicPatch {
    /// p, ∂p/∂u, ∂p/∂v and ∂²p/∂u∂v at (u, v) from the Bernstein sums alone: what a Newton
    /// step and the shaded point need, for about half the work of [`BicubicPatch::evaluate`]
    /// (p rounds differently from de Casteljau's by an ulp or so; collapsed edges are not
    /// exactly one point, which only the mesh's degenerate triangles need).
    #[must_use]
    pub fn evaluate_partials(&self, u: f32, v: f32) -> SurfaceDerivatives {
        let (bu, du) = (bernstein(u), bernstein_derivative(u));
        let (bv, dv) = (bernstein(v), bernstein_derivative(v));
        let mut out = SurfaceDerivatives {
            p: Vec3::ZERO,
            du: Vec3::ZERO,
            dv: Vec3::ZERO,
            duv: Vec3::ZERO,
        };
        for (i, row) in self.control.iter().enumerate() {
            let along_u = du[0] * row[0] + du[1] * row[1] + du[2] * row[2] + du[3] * row[3];
            let across = bu[0] * row[0] + bu[1] * row[1] + bu[2] * row[2] + bu[3] * row[3];
            out.p += bv[i] * across;
            out.du += bv[i] * along_u;
            out.dv += dv[i] * across;
            out.duv += dv[i] * along_u;
        }
        out
    }
}

/// Sign of the step into [0, 1] from t: +1 at the low end, −1 at the high end.
#[must_use]
pub fn inward_sign(t: f32) -> f32 {
    if t >= 1.0 { -1.0 } else { 1.0 }
}
