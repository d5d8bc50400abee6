// The mesh pipeline: lighting per vertex (Gouraud) or per fragment (interpolated normals,
// renormalized). Prefixed with lighting.wgsl when the module is built.

// Keep in sync with GpuObject in src/render/gpu/layout.rs.
struct Object {
    world_from_object: mat4x4<f32>,
    // The inverse transpose of world_from_object's upper 3×3, in the upper 3×3.
    normal_matrix: mat4x4<f32>,
    material: Material,
}

@group(0) @binding(0) var<uniform> u_frame: Frame;
@group(0) @binding(1) var<storage, read> s_lights: array<Light>;
// The object of this draw (a dynamic offset picks it).
@group(0) @binding(2) var<uniform> u_object: Object;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

// Per-fragment lighting: what gets interpolated (the normal is renormalized by `shade`).
struct FragmentIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
}

// Per-vertex (Gouraud) lighting: only the colour is interpolated.
struct ColorIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

fn to_world(vertex: VertexIn) -> FragmentIn {
    let world = u_object.world_from_object * vec4<f32>(vertex.position, 1.0);
    var out: FragmentIn;
    out.clip = u_frame.clip_from_world * world;
    out.world_position = world.xyz;
    let n = safe_normalize((u_object.normal_matrix * vec4<f32>(vertex.normal, 0.0)).xyz);
    out.world_normal = select(vertex.normal, n.xyz, n.w != 0.0);
    return out;
}

@vertex
fn vs_fragment_lit(vertex: VertexIn) -> FragmentIn {
    return to_world(vertex);
}

@vertex
fn vs_vertex_lit(vertex: VertexIn) -> ColorIn {
    let world = to_world(vertex);
    let c = shade(u_object.material, world.world_position, world.world_normal);
    return ColorIn(world.clip, clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)));
}

@fragment
fn fs_fragment_lit(in: FragmentIn) -> @location(0) vec4<f32> {
    let c = shade(u_object.material, in.world_position, in.world_normal);
    return vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}

@fragment
fn fs_vertex_lit(in: ColorIn) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}
