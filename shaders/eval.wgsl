// Evaluates the lighting model on a buffer of (point, normal) pairs: the GPU side of the
// GPU-vs-CPU tests. Prefixed with lighting.wgsl, so it runs the same functions as mesh.wgsl.

@group(0) @binding(0) var<uniform> u_frame: Frame;
@group(0) @binding(1) var<storage, read> s_lights: array<Light>;
@group(0) @binding(2) var<storage, read> s_material: Material;
// Two vec4 per case: point (xyz), normal (xyz).
@group(0) @binding(3) var<storage, read> s_inputs: array<vec4<f32>>;
// One vec4 per case: the unclamped colour.
@group(0) @binding(4) var<storage, read_write> s_outputs: array<vec4<f32>>;

@compute @workgroup_size(64)
fn cs_evaluate(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&s_outputs) {
        return;
    }
    let p = s_inputs[2u * i].xyz;
    let n = s_inputs[2u * i + 1u].xyz;
    s_outputs[i] = vec4<f32>(shade(s_material, p, n), 1.0);
}
