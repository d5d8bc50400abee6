// The lighting model of the lecture, the WGSL twin of src/shading/mod.rs: same names, same
// argument order, same stability contract. Keep in sync with the Rust mirror; the GPU-vs-CPU
// tests in tests/gpu.rs hold the two to the same numbers.
//
// I = e + k_a·A + Σ_lights [ k_a I_a + f(d) (k_d I_d max(l·n,0) + k_s I_s S) ]
// S = max(v·r,0)^α (Phong) or max(n·h,0)^β (Blinn); OpenGL convention: f(d) also on k_a I_a.
// Guards use select/if, never multiplication by 0 (NaN · 0 = NaN).

// Most lights a scene may have: every module that includes this file declares u_lights, a
// uniform array of this many (MAX_LIGHTS in src/scene/validate.rs).
const MAX_LIGHTS: u32 = 16u;

// Keep in sync with GpuLight in src/render/gpu/layout.rs.
struct Light {
    // xyz: position (w = 1, point light) or direction toward the light (w = 0).
    place: vec4<f32>,
    ambient: vec4<f32>,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    // a, b, c of f(d) = 1/(a + b d + c d²).
    attenuation: vec4<f32>,
}

// Keep in sync with GpuMaterial in src/render/gpu/layout.rs.
struct Material {
    ambient: vec4<f32>,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    emission: vec4<f32>,
    // x: α (Phong), y: β (Blinn).
    exponents: vec4<f32>,
}

// The switches of the lighting, one word each. Keep in sync with GpuFlags in
// src/render/gpu/layout.rs.
struct Flags {
    // 0 Phong, 1 Blinn.
    model: u32,
    // 0 the lecture's, 1 OpenGL's.
    convention: u32,
    // How many of the lights buffer's entries are lit.
    light_count: u32,
    // 0 infinite, 1 local.
    viewer: u32,
}

// Keep in sync with GpuFrame in src/render/gpu/layout.rs.
struct Frame {
    clip_from_world: mat4x4<f32>,
    // xyz: eye position (local viewer) or direction toward the camera (infinite viewer).
    viewer: vec4<f32>,
    global_ambient: vec4<f32>,
    flags: Flags,
    // xyz: the eye; w: 1 perspective, 0 orthographic (view rays for exact surfaces).
    eye: vec4<f32>,
    // The unit view direction (the orthographic view ray).
    forward: vec4<f32>,
    // x: the exposure every displayed colour is multiplied by before clamping.
    display: vec4<f32>,
    // xy: the image's width and height in pixels.
    viewport: vec4<f32>,
}

const MAX_ATTENUATION: f32 = 1.0e6;

// Pipeline-overridable specializations. 0 or 1 fixes the model (Phong, Blinn), the convention
// (lecture, OpenGL) or the viewer (infinite, local) for a pipeline, so the branches on it fold
// away (the mesh pipelines: 16 % fewer instructions per frame for the plate at level 4 on
// lavapipe); 2, the default, reads Frame.flags at run time (the compute shader, which
// evaluates every combination).
override MODEL: u32 = 2u;
override CONVENTION: u32 = 2u;
override VIEWER: u32 = 2u;
// The same for the lights' kinds: 0 every light directional, 1 every light a point light
// (the plate's one directional light: 10 % of its exact frame on lavapipe, which runs both
// sides of a branch that varies), 2 each light's place.w.
override LIGHTS: u32 = 2u;

// The number of lights the mesh pipelines are built for, or NO_LIGHT_COUNT (the default, the
// compute shader) to read Frame.flags.light_count. A loop bounded by a uniform in a vertex
// shader leaked about 8 bytes a triangle every frame in lavapipe's vertex stage (the Gouraud
// plate at level 24: 7 MB a frame); a bound fixed when the pipeline is built does not, and
// unrolls.
const NO_LIGHT_COUNT: u32 = 4294967295u;
override LIGHT_COUNT: u32 = NO_LIGHT_COUNT;

fn light_count() -> u32 {
    return select(LIGHT_COUNT, u_frame.flags.light_count, LIGHT_COUNT == NO_LIGHT_COUNT);
}

// Whether `light` is directional: fixed by LIGHTS, or read from place.w.
fn is_directional(light: Light) -> bool {
    return select(LIGHTS == 0u, light.place.w == 0.0, LIGHTS == 2u);
}

// The fixed value of a specialization, or the run-time flag where it is 2.
fn specialized(fixed: u32, flag: u32) -> u32 {
    return select(fixed, flag, fixed == 2u);
}

// Unit vector along v in xyz and w = 1, or w = 0 when v is zero or not finite. Scales by the
// largest component first so huge and tiny vectors normalize too.
fn safe_normalize(v: vec3<f32>) -> vec4<f32> {
    let largest = max(abs(v.x), max(abs(v.y), abs(v.z)));
    if !(largest > 0.0 && largest <= 3.4e38) {
        return vec4<f32>(0.0);
    }
    let scaled = v / largest;
    return vec4<f32>(scaled / length(scaled), 1.0);
}

// Length of v without overflow for large finite components.
fn safe_length(v: vec3<f32>) -> f32 {
    let largest = max(abs(v.x), max(abs(v.y), abs(v.z)));
    if !(largest > 0.0 && largest <= 3.4e38) {
        return largest;
    }
    return largest * length(v / largest);
}

// r = 2(l·n)n − l (lecture, "Computing Reflection Direction").
fn reflect_lecture(l: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return 2.0 * dot(l, n) * n - l;
}

// h = (l + v)/|l + v| (lecture, "The Halfway Vector"); w = 0 when l = −v.
fn halfway(l: vec3<f32>, v: vec3<f32>) -> vec4<f32> {
    return safe_normalize(l + v);
}

// f(d) = 1/(a + b d + c d²) (lecture, "Distance Terms"), capped at MAX_ATTENUATION.
fn attenuation(coefficients: vec3<f32>, d: f32) -> f32 {
    let denominator = coefficients.x + coefficients.y * d + coefficients.z * d * d;
    if denominator != denominator {
        return 0.0;
    }
    return 1.0 / max(denominator, 1.0 / MAX_ATTENUATION);
}

// cosine^exponent for a cosine clamped to [0, 1], with 0^0 = 1 (GL spec §2.1).
fn specular_power(cosine: f32, exponent: f32) -> f32 {
    if exponent == 0.0 {
        return 1.0;
    }
    let base = clamp(cosine, 0.0, 1.0);
    if base == 0.0 {
        return 0.0;
    }
    return pow(base, exponent);
}

// v at point p: toward the eye (local viewer) or the fixed direction (infinite viewer).
fn view_vector(frame: Frame, p: vec3<f32>) -> vec4<f32> {
    if specialized(VIEWER, frame.flags.viewer) == 1u {
        return safe_normalize(frame.viewer.xyz - p);
    }
    return safe_normalize(frame.viewer.xyz);
}

// One light's ambient + diffuse + specular at point p, with n = safe_normalize(normal) and
// v = view_vector(frame, p) computed once for all lights (they do not depend on the light).
fn light_total(light: Light, frame: Frame, material: Material, p: vec3<f32>, n: vec4<f32>, v: vec4<f32>) -> vec3<f32> {
    var l = vec4<f32>(0.0);
    var f = 1.0;
    if is_directional(light) {
        l = safe_normalize(light.place.xyz);
    } else {
        let to_light = light.place.xyz - p;
        l = safe_normalize(to_light);
        f = attenuation(light.attenuation.xyz, safe_length(to_light));
    }
    var ambient = material.ambient.xyz * light.ambient.xyz;
    if specialized(CONVENTION, frame.flags.convention) == 1u {
        ambient = ambient * f;
    }
    if l.w == 0.0 || v.w == 0.0 || n.w == 0.0 {
        return ambient;
    }
    let n_dot_l = dot(l.xyz, n.xyz);
    if n_dot_l <= 0.0 {
        return ambient;
    }
    var s = 0.0;
    if specialized(MODEL, frame.flags.model) == 0u {
        s = specular_power(dot(v.xyz, reflect_lecture(l.xyz, n.xyz)), material.exponents.x);
    } else {
        let h = halfway(l.xyz, v.xyz);
        var n_dot_h = 0.0;
        if h.w != 0.0 {
            n_dot_h = dot(n.xyz, h.xyz);
        }
        s = specular_power(n_dot_h, material.exponents.y);
    }
    let diffuse = material.diffuse.xyz * light.diffuse.xyz * n_dot_l;
    let specular = material.specular.xyz * light.specular.xyz * s;
    return ambient + f * diffuse + f * specular;
}

// The unclamped colour e + k_a·A + Σ lights at p with normal `normal` (any length), over the
// lights that exist. Reads u_frame and u_lights, which every module that includes this file
// declares (mesh.wgsl, eval.wgsl).
fn shade(material: Material, p: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    let n = safe_normalize(normal);
    let v = view_vector(u_frame, p);
    var sum = material.emission.xyz + material.ambient.xyz * u_frame.global_ambient.xyz;
    for (var i = 0u; i < light_count(); i = i + 1u) {
        sum = sum + light_total(u_lights[i], u_frame, material, p, n, v);
    }
    return sum;
}
