// The mesh pipeline: lighting per vertex (Gouraud), per fragment with interpolated normals
// (renormalized), or per fragment on the exact surface (normals = "exact": the point where the
// fragment's view ray meets the sphere or the patch). Prefixed with lighting.wgsl and
// surface.wgsl when the module is built.

// Keep in sync with GpuObject in src/render/gpu/layout.rs.
struct Object {
    world_from_object: mat4x4<f32>,
    // The inverse transpose of world_from_object's upper 3×3, in the upper 3×3.
    normal_matrix: mat4x4<f32>,
    // The inverse of world_from_object.
    object_from_world: mat4x4<f32>,
    // object_from_world times the inverse of clip_from_world: the deferred colour pass's object
    // points from their depth.
    object_from_clip: mat4x4<f32>,
    // The eye in the object's space: w = 1 the eye point, w = 0 the direction toward a viewer
    // at infinity (View::eye_in).
    eye: vec4<f32>,
    // x: how far vs_join moves a join triangle's vertices toward the eye (join_shift).
    join_shift: vec4<f32>,
    material: Material,
    // x: the object's index + 1, which the surface pass writes for the deferred colour pass.
    key: vec4<u32>,
}

@group(0) @binding(0) var<uniform> u_frame: Frame;
// The lights and the patches are uniforms, not storage: lavapipe reads a storage buffer lane by
// lane in a loop with a branch per lane and component, even at an index every fragment shares,
// and a uniform at worst by an unrolled gather (its fragment shaders gather every uniform, its
// vertex shaders load one that every vertex shares once). From storage the plate's frame took
// about 30 % longer.
@group(0) @binding(1) var<uniform> u_lights: array<Light, MAX_LIGHTS>;
// The object of this draw (a dynamic offset picks it).
@group(0) @binding(2) var<uniform> u_object: Object;
// The teapot's patches, 16 control points each (object space, row-major).
@group(0) @binding(3) var<uniform> u_patches: array<vec4<f32>, TEAPOT_CONTROL_POINTS>;


struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // (u, v, patch) on the teapot; zero elsewhere.
    @location(2) surface: vec3<f32>,
}

// A colour as shown: times the exposure, clamped to [0, 1] (Scene::displayed).
fn displayed(c: vec3<f32>) -> vec3<f32> {
    return clamp(u_frame.display.x * c, vec3<f32>(0.0), vec3<f32>(1.0));
}

// 1 for shading = "normals": fragments show their normal as a colour instead of being lit.
override NORMALS_VIEW: u32 = 0u;

// What a fragment with point p and normal n shows: its lit colour, or in the normals view the
// false colour (n̂ + 1)/2, mid grey for a zero normal (scene::normal_colour).
fn fragment_colour(material: Material, p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    if NORMALS_VIEW == 1u {
        let unit = safe_normalize(n);
        return select(vec3<f32>(0.5), 0.5 * (unit.xyz + vec3<f32>(1.0)), unit.w != 0.0);
    }
    return displayed(shade(material, p, n));
}

// Per-fragment lighting: what gets interpolated (the normal is renormalized by `shade`).
struct FragmentIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) surface: vec3<f32>,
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
    out.surface = vertex.surface;
    return out;
}

// The view ray's direction through the world point p (View::ray_direction).
fn ray_direction(p: vec3<f32>) -> vec3<f32> {
    if u_frame.eye.w == 1.0 {
        return p - u_frame.eye.xyz;
    }
    return u_frame.forward.xyz;
}

// World point and normal of an object-space surface point.
fn to_world_point(point: SurfacePoint) -> SurfacePoint {
    let position = (u_object.world_from_object * vec4<f32>(point.position, 1.0)).xyz;
    let normal = (u_object.normal_matrix * vec4<f32>(point.normal, 0.0)).xyz;
    return SurfacePoint(position, normal);
}

@vertex
fn vs_fragment_lit(vertex: VertexIn) -> FragmentIn {
    return to_world(vertex);
}

// The sphere's silhouette cap: each vertex of the hemisphere toward +z moved onto the part of
// the sphere the eye sees, the rim on the outline (place_cap in src/render/mod.rs).
@vertex
fn vs_sphere_cap(vertex: VertexIn) -> FragmentIn {
    let p = silhouette_cap_point(vertex.position, u_object.eye);
    return to_world(VertexIn(p, p, vertex.surface));
}

// The object-space point p moved `shift` toward the eye along its view ray: where it lands on
// screen stays, only its depth comes nearer (join_moved in src/render/mod.rs).
fn join_moved(p: vec3<f32>, eye: vec4<f32>, shift: f32) -> vec3<f32> {
    var toward_eye = eye.xyz;
    if eye.w == 1.0 {
        toward_eye = eye.xyz - p;
    }
    let n = safe_normalize(toward_eye);
    return p + shift * select(vec3<f32>(0.0), n.xyz, n.w != 0.0);
}

// The join triangles (fs_fragment_exact_join): each vertex's depth taken from the vertex
// moved toward the eye by the object's join_shift, so that a join fragment wins a near-tie
// with the body's chords, which lie inside the body, and the body test decides which is in
// front. Only the depth changes: x, y and w stay those of to_world, so the join triangles
// cover the pixels their neighbours' shared edges leave, without a crack (join_depth in
// src/render/mod.rs).
@vertex
fn vs_join(vertex: VertexIn) -> FragmentIn {
    var out = to_world(vertex);
    let moved = join_moved(vertex.position, u_object.eye, u_object.join_shift.x);
    let nearer = u_frame.clip_from_world * (u_object.world_from_object * vec4<f32>(moved, 1.0));
    out.clip.z = nearer.z / nearer.w * out.clip.w;
    return out;
}

@vertex
fn vs_vertex_lit(vertex: VertexIn) -> ColorIn {
    let world = to_world(vertex);
    let c = shade(u_object.material, world.world_position, world.world_normal);
    return ColorIn(world.clip, displayed(c));
}

@fragment
fn fs_fragment_lit(in: FragmentIn) -> @location(0) vec4<f32> {
    return vec4<f32>(fragment_colour(u_object.material, in.world_position, in.world_normal), 1.0);
}

// The patch point a teapot fragment's view ray hits, refined from the interpolated (u, v),
// in object space, with the ray's direction there; where the solve fails, the patch normal at
// the interpolated (u, v) in `exact.point.normal` (exact_patch_point).
struct TeapotFragment {
    exact: SurfaceHit,
    d: vec3<f32>,
}

fn teapot_fragment(in: FragmentIn) -> TeapotFragment {
    let o = (u_object.object_from_world * vec4<f32>(in.world_position, 1.0)).xyz;
    let d = (u_object.object_from_world * vec4<f32>(ray_direction(in.world_position), 0.0)).xyz;
    return TeapotFragment(teapot_exact(o, d, in.surface), d);
}

// The patch point the view ray through the object point o (direction d) hits, refined from
// the seed (u, v, patch) `surface` (exact_patch_point).
fn teapot_exact(o: vec3<f32>, d: vec3<f32>, surface: vec3<f32>) -> SurfaceHit {
    let patch_index = min(u32(max(round(surface.z), 0.0)), TEAPOT_PATCHES - 1u);
    return exact_patch_point(load_net(patch_index), o, d, surface.xy, TEAPOT_OUTWARD);
}

// What a teapot fragment shows: the exact point, or where the solve failed the chord point
// with the patch normal at the interpolated (u, v) (ExactSurface::point).
fn teapot_colour(in: FragmentIn, exact: SurfaceHit) -> vec4<f32> {
    return lit_teapot(u_object.material, upper_3x3(u_object.normal_matrix), in.world_position, exact);
}

// The upper 3×3 of m.
fn upper_3x3(m: mat4x4<f32>) -> mat3x3<f32> {
    return mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
}

// teapot_colour with the object's material and normal matrix given.
fn lit_teapot(material: Material, normal_matrix: mat3x3<f32>, chord: vec3<f32>, exact: SurfaceHit) -> vec4<f32> {
    let position = select(chord, (u_object.world_from_object * vec4<f32>(exact.point.position, 1.0)).xyz, exact.hit);
    return vec4<f32>(fragment_colour(material, position, normal_matrix * exact.point.normal), 1.0);
}

// The teapot's exact surface: the patch point the fragment's view ray hits, refined from the
// interpolated (u, v), or the interpolated point where that fails (ExactSurface::point in
// src/render/mod.rs).
@fragment
fn fs_fragment_exact(in: FragmentIn) -> @location(0) vec4<f32> {
    return teapot_colour(in, teapot_fragment(in).exact);
}

// Whether the body lies in front of a join fragment's exact point (body_point_in_front).
fn hidden_by_body(fragment: TeapotFragment) -> bool {
    return fragment.exact.hit && body_point_in_front(fragment.exact.point.position, fragment.d).w != 0.0;
}

// The triangles of the handle and the spout's root near the body (join_indices in
// teapot.rs), drawn apart so that no other fragment pays for it: as fs_fragment_exact, but a
// fragment with the body in front of its point is discarded, so the patches decide which is
// nearer where they meet the body, not the chords.
@fragment
fn fs_fragment_exact_join(in: FragmentIn) -> @location(0) vec4<f32> {
    let fragment = teapot_fragment(in);
    if hidden_by_body(fragment) {
        discard;
    }
    return teapot_colour(in, fragment.exact);
}

// The exact sphere on its silhouette cap (or its UV sphere, from inside): the fragment's view
// ray against the unit sphere in object space gives the point and normal to shade; the depth
// is the mesh's, within half a pixel of the outline (writing the hit's depth leaked memory on
// lavapipe and cost twice the time).
@fragment
fn fs_sphere_exact(in: FragmentIn) -> @location(0) vec4<f32> {
    let o = (u_object.object_from_world * vec4<f32>(in.world_position, 1.0)).xyz;
    let d = (u_object.object_from_world * vec4<f32>(ray_direction(in.world_position), 0.0)).xyz;
    let point = to_world_point(sphere_fragment_point(o, d));
    return vec4<f32>(fragment_colour(u_object.material, point.position, point.normal), 1.0);
}

@fragment
fn fs_vertex_lit(in: ColorIn) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}

// The deferred exact teapot (a renderer without multisampling): the surface pass writes, for
// each pixel a teapot covers, what its solve starts from (surface_seed), and the colour pass
// solves and shades each such pixel once (fs_resolve_teapot). Forward, lavapipe shaded each
// 4x4 block a small triangle touched for that triangle, so the blocks along the outline
// mesh's edges were solved several times over. The surface buffer, read by the colour pass:
@group(1) @binding(0) var t_surface: texture_2d<u32>;

// How the surface buffer's y packs the object's key (7 bits: at most 64 objects), the patch
// (5 bits: the teapot's 32) and the depth (20 bits; the colour pass's point comes back from
// it, and only a failed solve shades that point: the solve's (u, v) do not depend on where
// along the view ray it starts).
const KEY_SHIFT: u32 = 25u;
const PATCH_SHIFT: u32 = 20u;
const PATCH_MASK: u32 = 31u;
const DEPTH_MASK: u32 = 1048575u;

// What the colour pass needs of a teapot fragment: x the seed (u, v) in 16-bit fractions, y the
// object's key, the patch and the depth (KEY_SHIFT).
fn surface_seed(in: SurfaceIn) -> vec2<u32> {
    let patch_index = min(u32(max(round(in.surface.z), 0.0)), PATCH_MASK);
    let depth = u32(round(clamp(in.clip.z, 0.0, 1.0) * f32(DEPTH_MASK)));
    return vec2<u32>(pack2x16unorm(in.surface.xy), (u_object.key.x << KEY_SHIFT) | (patch_index << PATCH_SHIFT) | depth);
}

// What the surface pass interpolates: no world point (the colour pass has it from the depth).
struct SurfaceIn {
    @builtin(position) clip: vec4<f32>,
    @location(2) surface: vec3<f32>,
}

@vertex
fn vs_surface(vertex: VertexIn) -> SurfaceIn {
    let lit = to_world(vertex);
    return SurfaceIn(lit.clip, lit.surface);
}

@fragment
fn fs_surface_seed(in: SurfaceIn) -> @location(0) vec2<u32> {
    return surface_seed(in);
}

// The join triangles' surface pass: as fs_fragment_exact_join, a fragment with the body in
// front of its point is discarded, so the patches decide which is nearer.
@fragment
fn fs_surface_seed_join(in: FragmentIn) -> @location(0) vec2<u32> {
    if hidden_by_body(teapot_fragment(in)) {
        discard;
    }
    return surface_seed(SurfaceIn(in.clip, in.surface));
}

// What the colour pass reads of its object, passed on by vs_resolve as flat varyings: a vertex
// shader on lavapipe loads a uniform once, a fragment shader gathers it lane by lane.
struct ResolveIn {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) object_from_clip_0: vec4<f32>,
    @location(1) @interpolate(flat) object_from_clip_1: vec4<f32>,
    @location(2) @interpolate(flat) object_from_clip_2: vec4<f32>,
    @location(3) @interpolate(flat) object_from_clip_3: vec4<f32>,
    @location(4) @interpolate(flat) eye: vec4<f32>,
    @location(5) @interpolate(flat) normal_0: vec3<f32>,
    @location(6) @interpolate(flat) normal_1: vec3<f32>,
    @location(7) @interpolate(flat) normal_2: vec3<f32>,
    @location(8) @interpolate(flat) ambient: vec4<f32>,
    @location(9) @interpolate(flat) diffuse: vec4<f32>,
    @location(10) @interpolate(flat) specular: vec4<f32>,
    @location(11) @interpolate(flat) emission: vec4<f32>,
    @location(12) @interpolate(flat) exponents: vec4<f32>,
}

// The colour pass's triangle over the whole image at the far plane: its depth test (greater)
// passes only where the surface pass drew, its object's scissor keeps it to the object.
@vertex
fn vs_resolve(@builtin(vertex_index) k: u32) -> ResolveIn {
    let corner = vec2<f32>(f32((k << 1u) & 2u), f32(k & 2u));
    let m = u_object.object_from_clip;
    let n = u_object.normal_matrix;
    let material = u_object.material;
    return ResolveIn(
        vec4<f32>(2.0 * corner - 1.0, 1.0, 1.0),
        m[0], m[1], m[2], m[3],
        u_object.eye,
        n[0].xyz, n[1].xyz, n[2].xyz,
        material.ambient, material.diffuse, material.specular, material.emission, material.exponents,
    );
}

// The exact teapot from its surface seed: the fragment's point in the object's space from the
// depth and its view ray from the object's eye (View::eye_in: o − eye, or the direction
// toward a viewer at infinity reversed), then as fs_fragment_exact. Pixels of other objects
// are discarded.
@fragment
fn fs_resolve_teapot(resolve: ResolveIn) -> @location(0) vec4<f32> {
    let pixel = resolve.clip;
    let seed = textureLoad(t_surface, vec2<i32>(pixel.xy), 0);
    if (seed.y >> KEY_SHIFT) != u_object.key.x {
        discard;
    }
    let ndc = vec2<f32>(2.0 * pixel.x / u_frame.viewport.x - 1.0, 1.0 - 2.0 * pixel.y / u_frame.viewport.y);
    let depth = f32(seed.y & DEPTH_MASK) / f32(DEPTH_MASK);
    let object_from_clip = mat4x4<f32>(resolve.object_from_clip_0, resolve.object_from_clip_1, resolve.object_from_clip_2, resolve.object_from_clip_3);
    let object = object_from_clip * vec4<f32>(ndc, depth, 1.0);
    let o = object.xyz / object.w;
    let eye = resolve.eye;
    let d = select(o - eye.xyz, -eye.xyz, eye.w == 0.0);
    let surface = vec3<f32>(unpack2x16unorm(seed.x), f32((seed.y >> PATCH_SHIFT) & PATCH_MASK));
    let material = Material(resolve.ambient, resolve.diffuse, resolve.specular, resolve.emission, resolve.exponents);
    let normal_matrix = mat3x3<f32>(resolve.normal_0, resolve.normal_1, resolve.normal_2);
    let chord = (u_object.world_from_object * vec4<f32>(o, 1.0)).xyz;
    return lit_teapot(material, normal_matrix, chord, teapot_exact(o, d, surface));
}
