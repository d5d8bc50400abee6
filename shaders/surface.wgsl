// The surfaces themselves, the WGSL twin of src/geometry/bezier.rs and src/geometry/ray.rs:
// bicubic patches with their partials and limit normal, ray/patch Newton steps and ray/sphere,
// and the exact point a fragment shades. Same names, same order of operations; the compute
// parity test in tests/gpu.rs holds them to the Rust functions. A patch is evaluated from its
// ControlNet, loaded once per fragment by load_net from u_patches (16 control points per patch,
// row-major, xyz; every module that includes this file declares it, a uniform array of
// TEAPOT_CONTROL_POINTS): every Newton step then reads registers, not the buffer, which
// lavapipe's fragment shaders gather lane by lane.

// The teapot's patches and their control points (teapot_patches in teapot.rs).
const TEAPOT_PATCHES: u32 = 32u;
const TEAPOT_CONTROL_POINTS: u32 = TEAPOT_PATCHES * 16u;
// +1 where ∂p/∂u × ∂p/∂v points out of the teapot (TEAPOT_OUTWARD).
const TEAPOT_OUTWARD: f32 = 1.0;

// The 16 control points of a patch, row-major: row i goes with v, column j with u.
alias ControlNet = array<vec3<f32>, 16>;

// The control net of patch `patch_index` (written out: a loop filled it through scratch memory).
fn load_net(patch_index: u32) -> ControlNet {
    let first = patch_index * 16u;
    return ControlNet(
        u_patches[first + 0u].xyz,
        u_patches[first + 1u].xyz,
        u_patches[first + 2u].xyz,
        u_patches[first + 3u].xyz,
        u_patches[first + 4u].xyz,
        u_patches[first + 5u].xyz,
        u_patches[first + 6u].xyz,
        u_patches[first + 7u].xyz,
        u_patches[first + 8u].xyz,
        u_patches[first + 9u].xyz,
        u_patches[first + 10u].xyz,
        u_patches[first + 11u].xyz,
        u_patches[first + 12u].xyz,
        u_patches[first + 13u].xyz,
        u_patches[first + 14u].xyz,
        u_patches[first + 15u].xyz,
    );
}

struct SurfaceDerivatives {
    p: vec3<f32>,
    du: vec3<f32>,
    dv: vec3<f32>,
    duv: vec3<f32>,
}

struct SurfacePoint {
    position: vec3<f32>,
    normal: vec3<f32>,
}

// Below this ratio |∂p/∂u × ∂p/∂v| / max(|∂p/∂u|, |∂p/∂v|)², the cross product counts as zero.
const DEGENERATE_RATIO: f32 = 1.0e-5;
// The residual that counts as a fragment's solve converged (FRAGMENT_NEWTON_TOLERANCE in
// ray.rs), and the Newton steps it takes: the most, FRAGMENT_NEWTON_STEPS, by default; one on
// meshes from level 9 up (teapot_newton_steps: the mesh pipelines set it per object).
override FRAGMENT_NEWTON_STEPS: u32 = 2u;
const FRAGMENT_NEWTON_TOLERANCE: f32 = 1.0e-3;
// The residual at which a fragment's solve stops before its last step (FRAGMENT_NEWTON_SETTLED).
const FRAGMENT_NEWTON_SETTLED: f32 = 3.0e-5;

// The cubic Bernstein polynomials B0..B3 at t.
fn bernstein(t: f32) -> vec4<f32> {
    let s = 1.0 - t;
    return vec4<f32>(s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t);
}

// dB0/dt..dB3/dt at t.
fn bernstein_derivative(t: f32) -> vec4<f32> {
    let s = 1.0 - t;
    return vec4<f32>(-3.0 * s * s, 3.0 * s * (s - 2.0 * t), 3.0 * t * (2.0 * s - t), 3.0 * t * t);
}

// w.x c0 + w.y c1 + w.z c2 + w.w c3: one row of the net weighted by Bernstein values.
fn weighted(c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, w: vec4<f32>) -> vec3<f32> {
    return w.x * c0 + w.y * c1 + w.z * c2 + w.w * c3;
}

// Each row of the net weighted by w (w.x c0 + w.y c1 + w.z c2 + w.w c3), one column per row.
fn rows_weighted(net: ControlNet, w: vec4<f32>) -> mat4x3<f32> {
    return mat4x3<f32>(
        weighted(net[0], net[1], net[2], net[3], w),
        weighted(net[4], net[5], net[6], net[7], w),
        weighted(net[8], net[9], net[10], net[11], w),
        weighted(net[12], net[13], net[14], net[15], w),
    );
}

// p, ∂p/∂u, ∂p/∂v and ∂²p/∂u∂v at (u, v) from the Bernstein sums alone, for the Newton steps
// and the shaded point (BicubicPatch::evaluate_partials). The rows are written out, not looped
// over: an array indexed by a loop counter went to scratch memory on lavapipe (exact frames
// 8 % slower).
fn evaluate_partials(net: ControlNet, u: f32, v: f32) -> SurfaceDerivatives {
    let bu = bernstein(u);
    let du = bernstein_derivative(u);
    let bv = bernstein(v);
    let dv = bernstein_derivative(v);
    let along_u = rows_weighted(net, du);
    let across = rows_weighted(net, bu);
    return SurfaceDerivatives(
        weighted(across[0], across[1], across[2], across[3], bv),
        weighted(along_u[0], along_u[1], along_u[2], along_u[3], bv),
        weighted(across[0], across[1], across[2], across[3], dv),
        weighted(along_u[0], along_u[1], along_u[2], along_u[3], dv),
    );
}

// +1 at the low end of the parameter domain, −1 at the high end (inward_sign).
fn inward_sign(t: f32) -> f32 {
    return select(1.0, -1.0, t >= 1.0);
}

// Unit normal along ∂p/∂u × ∂p/∂v, with the limit normal where the cross product vanishes
// (parametric_normal); w = 0 when no derivative helps. The direction is chosen first and
// normalized once: lavapipe runs every side of a branch that varies across a block.
fn parametric_normal(d: SurfaceDerivatives, inward: vec2<f32>) -> vec4<f32> {
    let cross_product = cross(d.du, d.dv);
    let scale = max(dot(d.du, d.du), dot(d.dv, d.dv));
    let limit = select(inward.y * cross(d.duv, d.dv), inward.x * cross(d.du, d.duv), dot(d.dv, d.dv) < dot(d.du, d.du));
    return safe_normalize(select(limit, cross_product, length(cross_product) > DEGENERATE_RATIO * scale));
}

// The point and unit normal from the derivatives d at uv (point_from).
fn point_from(d: SurfaceDerivatives, uv: vec2<f32>, outward: f32) -> SurfacePoint {
    let n = parametric_normal(d, vec2<f32>(inward_sign(uv.x), inward_sign(uv.y)));
    return SurfacePoint(d.p, select(vec3<f32>(0.0, 1.0, 0.0), outward * n.xyz, n.w != 0.0));
}

// An iterate of the ray/patch solve: the derivatives there, its (u, v) and t; found = false
// where the Jacobian was singular (PatchIterate in ray.rs).
struct PatchIterate {
    at: SurfaceDerivatives,
    uv: vec2<f32>,
    t: f32,
    found: bool,
}

// |p(u, v) − (o + t d)|: how far the iterate lies from the ray (PatchIterate::residual).
fn residual(last: PatchIterate, o: vec3<f32>, d: vec3<f32>) -> f32 {
    return length(last.at.p - (o + last.t * d));
}

// One Newton step on p(u, v) − (o + t d) = 0 where the patch's derivatives are s and the
// residual f: xyz the change of (u, v, t), w = 0 where the Jacobian is singular (newton_step).
fn newton_step(s: SurfaceDerivatives, d: vec3<f32>, f: vec3<f32>) -> vec4<f32> {
    // The inverse of [∂p/∂u, ∂p/∂v, −d] by cross products, as glam's Mat3::inverse.
    let c = -d;
    let r0 = cross(s.dv, c);
    let r1 = cross(c, s.du);
    let r2 = cross(s.du, s.dv);
    let det = dot(c, r2);
    if abs(det) < 1.0e-12 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(vec3<f32>(dot(r0, -f), dot(r1, -f), dot(r2, -f)) * (1.0 / det), 1.0);
}

// The solve's start: the patch at `seed` clamped to it, t = 0.
fn start_iterate(net: ControlNet, seed: vec2<f32>) -> PatchIterate {
    let uv = clamp(seed, vec2<f32>(0.0), vec2<f32>(1.0));
    return PatchIterate(evaluate_partials(net, uv.x, uv.y), uv, 0.0, true);
}

// One Newton step from `last`, the parameters clamped to the patch: the next iterate,
// evaluated. Where the Jacobian is singular the step is zero, so the iterate stays where it
// was, with found = false.
fn newton_iterate(net: ControlNet, o: vec3<f32>, d: vec3<f32>, last: PatchIterate) -> PatchIterate {
    let step = newton_step(last.at, d, last.at.p - (o + last.t * d));
    let uv = clamp(last.uv + step.xy, vec2<f32>(0.0), vec2<f32>(1.0));
    return PatchIterate(evaluate_partials(net, uv.x, uv.y), uv, last.t + step.z, step.w != 0.0);
}

// Up to `steps` Newton steps on p(u, v) − (o + t d) = 0 from `start`, none more once the
// residual is below `settled` (0: every step is taken) or the Jacobian was singular. Lavapipe
// leaves the loop once every fragment of a block has stopped.
fn newton_steps(net: ControlNet, o: vec3<f32>, d: vec3<f32>, start: PatchIterate, steps: u32, settled: f32) -> PatchIterate {
    var last = start;
    for (var k = 0u; k < steps; k = k + 1u) {
        if !last.found || residual(last, o, d) < settled {
            break;
        }
        last = newton_iterate(net, o, d, last);
    }
    return last;
}

// ray_patch from `start` with FRAGMENT_NEWTON_STEPS steps and FRAGMENT_NEWTON_SETTLED: the
// first step written out and the rest looped over only where there are more. A loop, even one
// lavapipe leaves at once, cost the plate's frame about 7 %.
fn fragment_ray_patch(net: ControlNet, o: vec3<f32>, d: vec3<f32>, start: PatchIterate) -> PatchIterate {
    let first = newton_iterate(net, o, d, start);
    if FRAGMENT_NEWTON_STEPS == 1u {
        return first;
    }
    return newton_steps(net, o, d, first, FRAGMENT_NEWTON_STEPS - 1u, FRAGMENT_NEWTON_SETTLED);
}

// A surface point, and whether the ray found it (a miss or a failed solve: hit = false).
struct SurfaceHit {
    point: SurfacePoint,
    hit: bool,
}

// The patch point the view ray through chord point o (direction d, object space) hits, by
// fragment_ray_patch from seed, and its normal, both from the Bernstein sums (exact_patch_point).
// Where the solve fails, hit = false and the point and normal are the patch's at the seed,
// taken from the solve's start: the caller shades the chord point with that normal
// (ExactSurface::point), and no fragment evaluates the patch a third time for it. The iterate
// is chosen before its normal is taken: lavapipe took both normals (3 % more of the colour
// pass's instructions).
fn exact_patch_point(net: ControlNet, o: vec3<f32>, d: vec3<f32>, seed: vec2<f32>, outward: f32) -> SurfaceHit {
    let start = start_iterate(net, seed);
    let last = fragment_ray_patch(net, o, d, start);
    let hit = last.found && residual(last, o, d) < FRAGMENT_NEWTON_TOLERANCE;
    let at = SurfaceDerivatives(
        select(start.at.p, last.at.p, hit),
        select(start.at.du, last.at.du, hit),
        select(start.at.dv, last.at.dv, hit),
        select(start.at.duv, last.at.duv, hit),
    );
    return SurfaceHit(point_from(at, select(start.uv, last.uv, hit), outward), hit);
}

// Newton steps a join fragment spends on the body in front of it (JOIN_NEWTON_STEPS in ray.rs).
const JOIN_NEWTON_STEPS: u32 = 4u;
// The body's first upper and first lower patch, a quarter turn each (teapot.rs).
const UPPER_BODY: u32 = 4u;
const LOWER_BODY: u32 = 8u;
const HALF_PI: f32 = 1.5707963267948966;

// A body patch and a starting (u, v) on it.
struct BodySeed {
    index: u32,
    uv: vec2<f32>,
}

// The body patch under p (teapot space) and a starting (u, v): u from p's angle about the
// body's axis, v from its height between the rows' rims, both read from the patches' corners
// (body_seed in teapot.rs).
fn body_seed(p: vec3<f32>) -> BodySeed {
    let corner = u_patches[UPPER_BODY * 16u].xyz;
    let quarter = u_patches[UPPER_BODY * 16u + 3u].xyz;
    let top = corner.y;
    let middle = u_patches[UPPER_BODY * 16u + 12u].y;
    let bottom = u_patches[LOWER_BODY * 16u + 12u].y;
    let q = vec2<f32>(p.x - quarter.x, p.z - corner.z);
    var turns = atan2(q.y, q.x) / HALF_PI;
    turns = turns - 4.0 * floor(turns / 4.0);
    let quadrant = min(floor(turns), 3.0);
    var first = LOWER_BODY;
    var v = (middle - p.y) / (middle - bottom);
    if p.y >= middle {
        first = UPPER_BODY;
        v = (top - p.y) / (top - middle);
    }
    return BodySeed(first + u32(quadrant), clamp(vec2<f32>(turns - quadrant, v), vec2<f32>(0.0), vec2<f32>(1.0)));
}

// The body's point on the view ray through p (handle or spout, direction d, teapot space),
// w = 1 where the body lies in front of p (t < 0 on p + t d) by JOIN_NEWTON_STEPS Newton steps
// from body_seed, w = 0 where it is behind or not found (body_point_in_front in ray.rs).
fn body_point_in_front(p: vec3<f32>, d: vec3<f32>) -> vec4<f32> {
    let seed = body_seed(p);
    let net = load_net(seed.index);
    let last = newton_steps(net, p, d, start_iterate(net, seed.uv), JOIN_NEWTON_STEPS, 0.0);
    let in_front = last.found && last.t < 0.0 && residual(last, p, d) < FRAGMENT_NEWTON_TOLERANCE;
    return vec4<f32>(last.at.p, select(0.0, 1.0, in_front));
}

// Both roots t0 ≤ t1 of |o + t d| = 1 in xy, z = 0 when they are not real (ray_unit_sphere).
fn ray_unit_sphere(o: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    let a = dot(d, d);
    let half_b = dot(o, d);
    let c = dot(o, o) - 1.0;
    let discriminant = half_b * half_b - a * c;
    if !(discriminant >= 0.0 && a > 0.0) {
        return vec3<f32>(0.0);
    }
    let root = sqrt(discriminant);
    return vec3<f32>((-half_b - root) / a, (-half_b + root) / a, 1.0);
}

// v normalized, or `fallback` when it has no direction (glam's normalize_or).
fn normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let n = safe_normalize(v);
    return select(fallback, n.xyz, n.w != 0.0);
}

// Where the view ray through o (direction d, object space) enters the unit sphere, with the
// gradient normal n = p; hit = false where it misses (exact_sphere_point).
fn exact_sphere_point(o: vec3<f32>, d: vec3<f32>) -> SurfaceHit {
    let roots = ray_unit_sphere(o, d);
    let position = o + roots.x * d;
    let point = SurfacePoint(position, normalize_or(position, vec3<f32>(0.0, 1.0, 0.0)));
    return SurfaceHit(point, roots.z != 0.0);
}

// The sphere point a fragment on the sphere's mesh shades: the ray's entry, or where rounding
// says it misses (at the rim) the chord point pushed out to the sphere (sphere_fragment_point).
fn sphere_fragment_point(o: vec3<f32>, d: vec3<f32>) -> SurfacePoint {
    let hit = exact_sphere_point(o, d);
    if hit.hit {
        return hit.point;
    }
    let n = normalize_or(o, vec3<f32>(0.0, 1.0, 0.0));
    return SurfacePoint(n, n);
}

// Two unit vectors that make a right-handed orthonormal basis (t1, t2, n) with unit n
// (orthonormal_basis in sphere.rs).
fn orthonormal_basis(n: vec3<f32>) -> mat2x3<f32> {
    let sign = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    return mat2x3<f32>(
        vec3<f32>(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        vec3<f32>(b, sign + n.y * n.y * a, -n.y),
    );
}

// Where the silhouette cap's vertex q (the hemisphere toward +z) goes for an eye in the
// sphere's space (w = 1 a point, w = 0 the direction toward a viewer at infinity): same angle
// around the axis toward the eye, height c + (1 − c) q.z along it, the rim on the outline
// (silhouette_cap_point in sphere.rs).
fn silhouette_cap_point(q: vec3<f32>, eye: vec4<f32>) -> vec3<f32> {
    let distance = length(eye.xyz);
    let axis = eye.xyz / distance;
    let c = select(0.0, 1.0 / distance, eye.w == 1.0);
    let height = c + (1.0 - c) * q.z;
    let around = length(q.xy);
    let spread = select(0.0, sqrt(max(1.0 - height * height, 0.0)) / around, around > 0.0);
    let basis = orthonormal_basis(axis);
    return spread * (q.x * basis[0] + q.y * basis[1]) + height * axis;
}
