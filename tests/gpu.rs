//! The GPU held to the CPU core: struct layouts against naga's reflection of the WGSL, the
//! compute evaluator against `shading::evaluate`, and GPU renders against CPU renders.
//!
//! Without an adapter these tests skip with a message, unless SHADING_EXPLORER_REQUIRE_GPU=1
//! (set by .ci/run), which makes a missing adapter a failure.

use glam::Vec3;
use shading_explorer::geometry::{
    FRAGMENT_NEWTON_SETTLED, FRAGMENT_NEWTON_STEPS, FRAGMENT_NEWTON_TOLERANCE, JOIN_NEWTON_STEPS, JOIN_PATCHES,
    NormalMethod, SurfacePoint, TEAPOT_OUTWARD, body_point_in_front, body_seed, exact_patch_point, exact_sphere_point,
    patch_point, ray_patch, silhouette_cap_point, teapot_patches,
};
use shading_explorer::render::cpu::{FrameBuffer, SphereMode, render as cpu_render};
use shading_explorer::render::gpu::compute::ExactCase;
use shading_explorer::render::gpu::compute::{Evaluator, eval_shader_source};
use shading_explorer::render::gpu::layout::{GpuFlags, GpuFrame, GpuLight, GpuMaterial, GpuObject};
use shading_explorer::render::gpu::{GpuContext, GpuError, LightingSpecialization, Offscreen, mesh_shader_source};
use shading_explorer::scene::{
    self, LightSpec, MaterialSpec, ObjectSpec, Scene, ShadingFrequency, Shape, Tessellation,
};
use shading_explorer::shading::{Convention, Model, clamp_color, evaluate};

/// The GPU, or `None` (after saying why) when there is none and none is required.
fn gpu<T>(make: impl FnOnce() -> Result<T, shading_explorer::render::gpu::GpuError>) -> Option<T> {
    shading_explorer::render::gpu::or_skip(make())
}

/// A naga type as WGSL spells it, for the kinds the mirrors use (vectors, matrices, structs).
fn wgsl_type_name(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
    let scalar = |s: &naga::Scalar| match (s.kind, s.width) {
        (naga::ScalarKind::Float, 4) => "f32",
        (naga::ScalarKind::Uint, 4) => "u32",
        (naga::ScalarKind::Sint, 4) => "i32",
        _ => "other scalar",
    };
    match &module.types[ty].inner {
        naga::TypeInner::Scalar(s) => scalar(s).to_owned(),
        naga::TypeInner::Vector { size, scalar: s } => format!("vec{}<{}>", *size as u8, scalar(s)),
        naga::TypeInner::Matrix {
            columns,
            rows,
            scalar: s,
        } => {
            format!("mat{}x{}<{}>", *columns as u8, *rows as u8, scalar(s))
        }
        naga::TypeInner::Struct { .. } => module.types[ty].name.clone().unwrap_or_default(),
        other => format!("{other:?}"),
    }
}

/// The WGSL type a field of a Rust mirror stands for (the bytemuck structs hold arrays).
fn mirrored_type(field: &dyn std::any::Any) -> &'static str {
    if field.is::<[f32; 4]>() {
        "vec4<f32>"
    } else if field.is::<[u32; 4]>() {
        "vec4<u32>"
    } else if field.is::<u32>() {
        "u32"
    } else if field.is::<GpuFlags>() {
        "Flags"
    } else if field.is::<[[f32; 4]; 4]>() {
        "mat4x4<f32>"
    } else if field.is::<GpuMaterial>() {
        "Material"
    } else {
        "a type no WGSL struct uses"
    }
}

/// Size, and name, offset and type of each member, of a WGSL struct from naga's reflection.
fn wgsl_layout(module: &naga::Module, name: &str) -> (u32, Vec<(String, u32, String)>) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .expect("struct exists");
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{name} is not a struct")
    };
    (
        *span,
        members
            .iter()
            .map(|m| {
                (
                    m.name.clone().unwrap_or_default(),
                    m.offset,
                    wgsl_type_name(module, m.ty),
                )
            })
            .collect(),
    )
}

/// A struct's name, Rust size, and Rust field names, offsets and the WGSL types they mirror.
type RustLayout<'a> = (&'a str, usize, Vec<(&'a str, usize, &'static str)>);

/// The value of a module-scope WGSL constant, as f64.
fn wgsl_constant(module: &naga::Module, name: &str) -> f64 {
    let constant = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))
        .map(|(_, c)| c.init);
    // An override (a pipeline may set it) is checked at its default.
    let default = || {
        module
            .overrides
            .iter()
            .find(|(_, o)| o.name.as_deref() == Some(name))
            .and_then(|(_, o)| o.init)
    };
    let init = constant
        .or_else(default)
        .unwrap_or_else(|| panic!("WGSL constant {name}"));
    match module.global_expressions[init] {
        naga::Expression::Literal(naga::Literal::F32(v)) => f64::from(v),
        naga::Expression::Literal(naga::Literal::U32(v)) => f64::from(v),
        ref other => panic!("{name} is {other:?}"),
    }
}

/// The Rust mirrors of the WGSL structs have the same size and the same members at the same
/// offsets with the same types; both modules pass naga's validator; the constants both sides
/// define agree.
#[test]
fn gpu_layout_matches_wgsl() {
    use std::mem::{offset_of, size_of};
    let module = naga::front::wgsl::parse_str(&mesh_shader_source()).expect("mesh shader parses");
    let eval = naga::front::wgsl::parse_str(&eval_shader_source()).expect("eval shader parses");
    for (what, m) in [("mesh", &module), ("eval", &eval)] {
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
            .validate(m)
            .unwrap_or_else(|e| panic!("{what} shader does not validate: {e:?}"));
    }
    let constants = [
        ("MAX_ATTENUATION", f64::from(shading_explorer::shading::MAX_ATTENUATION)),
        (
            "DEGENERATE_RATIO",
            f64::from(shading_explorer::geometry::DEGENERATE_RATIO),
        ),
        ("FRAGMENT_NEWTON_STEPS", f64::from(FRAGMENT_NEWTON_STEPS)),
        ("FRAGMENT_NEWTON_TOLERANCE", f64::from(FRAGMENT_NEWTON_TOLERANCE)),
        ("FRAGMENT_NEWTON_SETTLED", f64::from(FRAGMENT_NEWTON_SETTLED)),
        ("TEAPOT_OUTWARD", f64::from(TEAPOT_OUTWARD)),
        // The sizes of the uniform arrays u_lights and u_patches.
        ("MAX_LIGHTS", scene::MAX_LIGHTS as f64),
        ("TEAPOT_PATCHES", shading_explorer::geometry::TEAPOT_PATCH_COUNT as f64),
        ("TEAPOT_CONTROL_POINTS", (16 * teapot_patches().len()) as f64),
    ];
    for (name, rust) in constants {
        assert_eq!(wgsl_constant(&module, name), rust, "{name}");
    }
    // The deferred teapot's surface buffer packs key, patch and depth into one word: every
    // object's key (index + 1) and every patch must fit, and the fields must not overlap.
    let [key_shift, patch_shift, patch_mask, depth_mask] =
        ["KEY_SHIFT", "PATCH_SHIFT", "PATCH_MASK", "DEPTH_MASK"].map(|n| wgsl_constant(&module, n) as u64);
    assert!(
        (shading_explorer::scene::MAX_OBJECTS as u64) < 1 << (32 - key_shift),
        "keys overflow"
    );
    assert!(
        shading_explorer::geometry::TEAPOT_PATCH_COUNT as u64 <= patch_mask + 1,
        "patches overflow"
    );
    assert!(
        patch_shift + (patch_mask + 1).ilog2() as u64 <= key_shift,
        "patch bits reach the key"
    );
    assert_eq!(depth_mask, (1 << patch_shift) - 1, "depth bits reach the patch");
    let (light, material, frame, object): (GpuLight, GpuMaterial, GpuFrame, GpuObject) = bytemuck::Zeroable::zeroed();
    let flags = frame.flags;
    let cases: [RustLayout<'_>; 5] = [
        (
            "Light",
            size_of::<GpuLight>(),
            vec![
                ("place", offset_of!(GpuLight, place), mirrored_type(&light.place)),
                ("ambient", offset_of!(GpuLight, ambient), mirrored_type(&light.ambient)),
                ("diffuse", offset_of!(GpuLight, diffuse), mirrored_type(&light.diffuse)),
                (
                    "specular",
                    offset_of!(GpuLight, specular),
                    mirrored_type(&light.specular),
                ),
                (
                    "attenuation",
                    offset_of!(GpuLight, attenuation),
                    mirrored_type(&light.attenuation),
                ),
            ],
        ),
        (
            "Material",
            size_of::<GpuMaterial>(),
            vec![
                (
                    "ambient",
                    offset_of!(GpuMaterial, ambient),
                    mirrored_type(&material.ambient),
                ),
                (
                    "diffuse",
                    offset_of!(GpuMaterial, diffuse),
                    mirrored_type(&material.diffuse),
                ),
                (
                    "specular",
                    offset_of!(GpuMaterial, specular),
                    mirrored_type(&material.specular),
                ),
                (
                    "emission",
                    offset_of!(GpuMaterial, emission),
                    mirrored_type(&material.emission),
                ),
                (
                    "exponents",
                    offset_of!(GpuMaterial, exponents),
                    mirrored_type(&material.exponents),
                ),
            ],
        ),
        (
            "Frame",
            size_of::<GpuFrame>(),
            vec![
                (
                    "clip_from_world",
                    offset_of!(GpuFrame, clip_from_world),
                    mirrored_type(&frame.clip_from_world),
                ),
                ("viewer", offset_of!(GpuFrame, viewer), mirrored_type(&frame.viewer)),
                (
                    "global_ambient",
                    offset_of!(GpuFrame, global_ambient),
                    mirrored_type(&frame.global_ambient),
                ),
                ("flags", offset_of!(GpuFrame, flags), mirrored_type(&frame.flags)),
                ("eye", offset_of!(GpuFrame, eye), mirrored_type(&frame.eye)),
                ("forward", offset_of!(GpuFrame, forward), mirrored_type(&frame.forward)),
                ("display", offset_of!(GpuFrame, display), mirrored_type(&frame.display)),
                (
                    "viewport",
                    offset_of!(GpuFrame, viewport),
                    mirrored_type(&frame.viewport),
                ),
            ],
        ),
        (
            "Flags",
            size_of::<GpuFlags>(),
            vec![
                ("model", offset_of!(GpuFlags, model), mirrored_type(&flags.model)),
                (
                    "convention",
                    offset_of!(GpuFlags, convention),
                    mirrored_type(&flags.convention),
                ),
                (
                    "light_count",
                    offset_of!(GpuFlags, light_count),
                    mirrored_type(&flags.light_count),
                ),
                ("viewer", offset_of!(GpuFlags, viewer), mirrored_type(&flags.viewer)),
            ],
        ),
        (
            "Object",
            size_of::<GpuObject>(),
            vec![
                (
                    "world_from_object",
                    offset_of!(GpuObject, world_from_object),
                    mirrored_type(&object.world_from_object),
                ),
                (
                    "normal_matrix",
                    offset_of!(GpuObject, normal_matrix),
                    mirrored_type(&object.normal_matrix),
                ),
                (
                    "object_from_world",
                    offset_of!(GpuObject, object_from_world),
                    mirrored_type(&object.object_from_world),
                ),
                (
                    "object_from_clip",
                    offset_of!(GpuObject, object_from_clip),
                    mirrored_type(&object.object_from_clip),
                ),
                ("eye", offset_of!(GpuObject, eye), mirrored_type(&object.eye)),
                (
                    "join_shift",
                    offset_of!(GpuObject, join_shift),
                    mirrored_type(&object.join_shift),
                ),
                (
                    "material",
                    offset_of!(GpuObject, material),
                    mirrored_type(&object.material),
                ),
                ("key", offset_of!(GpuObject, key), mirrored_type(&object.key)),
            ],
        ),
    ];
    for (name, size, fields) in cases {
        let (span, members) = wgsl_layout(&module, name);
        assert_eq!(span as usize, size, "size of {name}");
        let rust: Vec<(String, u32, String)> = fields
            .iter()
            .map(|(n, o, t)| ((*n).to_owned(), *o as u32, (*t).to_owned()))
            .collect();
        assert_eq!(members, rust, "members of {name}");
    }
}

/// A small deterministic generator (xorshift) so the cases are the same on every run. Kept by
/// hand: ten lines, and the cases are plain loops, not proptest strategies (they run on the GPU
/// in batches, where shrinking would not help).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }

    fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
}

/// A random scene: 1 to 4 lights, point or directional, either model, convention and viewer.
fn random_scene(rng: &mut Rng) -> Scene {
    let mut scene = Scene::default();
    scene.model = if rng.next() < 0.5 { Model::Phong } else { Model::Blinn };
    scene.convention = if rng.next() < 0.5 {
        Convention::Lecture
    } else {
        Convention::OpenGl
    };
    scene.viewer = if rng.next() < 0.5 {
        scene::ViewerMode::Local
    } else {
        scene::ViewerMode::Infinite
    };
    scene.camera.eye = rng.vec(-6.0, 6.0);
    scene.global_ambient = rng.vec(0.0, 0.3);
    scene.lights = (0..1 + (rng.next() * 3.99) as usize)
        .map(|_| {
            let place = rng.vec(-5.0, 5.0);
            let mut light = if rng.next() < 0.5 {
                LightSpec::point(place)
            } else {
                LightSpec {
                    direction: Some(place),
                    ..LightSpec::default()
                }
            };
            light.ambient = rng.vec(0.0, 0.5);
            light.diffuse = rng.vec(0.0, 2.0);
            light.specular = rng.vec(0.0, 2.0);
            light.attenuation = Vec3::new(rng.range(0.2, 1.0), rng.range(0.0, 0.3), rng.range(0.0, 0.1));
            light
        })
        .collect();
    scene
}

/// Every case of the stability contract, at the origin with n = z.
fn contract_cases(scene: &mut Scene) -> Vec<(Vec3, Vec3)> {
    scene.camera.eye = Vec3::new(0.0, 0.0, 5.0);
    scene.lights = vec![
        LightSpec::point(Vec3::new(0.0, 0.0, 0.0)),
        LightSpec {
            direction: Some(Vec3::new(0.6, 0.0, 0.8)),
            ..LightSpec::default()
        },
        // f(d) = 1/0: capped at MAX_ATTENUATION on both sides.
        LightSpec {
            attenuation: Vec3::ZERO,
            ..LightSpec::point(Vec3::new(0.0, 0.0, 1.0))
        },
    ];
    vec![
        (Vec3::ZERO, Vec3::Z),                                  // light on the point
        (Vec3::ZERO, Vec3::ZERO),                               // zero normal
        (Vec3::new(0.0, 0.0, 5.0), Vec3::Z),                    // eye on the point (local viewer)
        (Vec3::ZERO, -Vec3::Z),                                 // light behind the surface
        (Vec3::new(1.0, 0.0, 0.0), Vec3::new(-0.6, 0.0, -0.8)), // l = -v possible under some viewers
        (Vec3::new(1e20, 0.0, 0.0), Vec3::new(1e-30, 0.0, 1e-30)),
    ]
}

/// The lighting shader against the core on 10,752 cases, each evaluated twice: with the model,
/// convention, viewer and lights read at run time, and specialized for the scene as the mesh
/// pipelines are (their branches folded away).
#[test]
fn compute_shader_matches_core_on_ten_thousand_cases() {
    let Some(context) = gpu(GpuContext::new) else { return };
    let evaluator = Evaluator::new(&context);
    let mut rng = Rng(0x5eed_1234_abcd_ef01);
    let mut total = 0;
    let (mut worst_clamped, mut worst_relative) = (0.0f32, 0.0f32);
    for batch in 0..48 {
        let mut scene = random_scene(&mut rng);
        let mut cases: Vec<(Vec3, Vec3)> = (0..224).map(|_| (rng.vec(-2.0, 2.0), rng.vec(-1.0, 1.0))).collect();
        let mut material =
            scene::preset_material(scene::red_book_names().nth(batch % 24).expect("24 presets")).expect("known");
        material.shininess = [0.0, 1.0, 12.8, 76.8, 1000.0, 10_000.0][batch % 6];
        material.halfway_exponent = [0.0, 4.0, 51.2, 307.2, 4000.0, 40_000.0][(batch / 6) % 6];
        if batch % 8 == 0 {
            cases.extend(contract_cases(&mut scene));
        }
        let runtime = evaluator
            .evaluate(&context, &scene, &material, &cases)
            .expect("GPU evaluation");
        let specialized = Evaluator::specialized(&context, &LightingSpecialization::of(&scene))
            .evaluate(&context, &scene, &material, &cases)
            .expect("GPU evaluation, specialized as the mesh pipelines are");
        let lights = scene.lights();
        let lighting = scene.lighting(&lights);
        let both = cases.iter().zip(&runtime).chain(cases.iter().zip(&specialized));
        for ((p, n), g) in both {
            let cpu = evaluate(&lighting, &material, *p, *n);
            assert!(g.is_finite(), "GPU NaN/inf at p {p} n {n}: {g}");
            let clamped = (clamp_color(*g) - cpu.color).abs().max_element();
            let relative = (*g - cpu.unclamped).abs().max_element() / cpu.unclamped.abs().max_element().max(1.0);
            worst_clamped = worst_clamped.max(clamped);
            worst_relative = worst_relative.max(relative);
            assert!(
                clamped <= 1e-5,
                "clamped colours differ by {clamped} at p {p} n {n}: GPU {g}, CPU {}",
                cpu.unclamped
            );
            assert!(
                relative <= 1e-5,
                "unclamped values differ by {relative} (relative) at p {p} n {n}"
            );
        }
        total += cases.len();
    }
    assert!(total >= 10_000, "{total} cases");
    eprintln!("{total} cases: worst clamped difference {worst_clamped:e}, worst relative {worst_relative:e}");
}

/// Chord points near each surface and view directions toward it, with the failure cases of the
/// solve: seeds on collapsed edges and outside the patch, rays grazing or along the surface,
/// zero directions, points outside the sphere.
fn exact_cases(rng: &mut Rng) -> Vec<ExactCase> {
    let patches = teapot_patches();
    let mut cases = Vec::new();
    for k in 0..4000 {
        let patch = k % patches.len();
        let seed = glam::Vec2::new(rng.range(-0.05, 1.05), rng.range(-0.05, 1.05));
        let on = patches[patch]
            .evaluate(seed.x.clamp(0.0, 1.0), seed.y.clamp(0.0, 1.0))
            .p;
        let o = on + rng.vec(-0.02, 0.02);
        let d = match k % 50 {
            0 => Vec3::ZERO,
            1 => patches[patch].evaluate(0.5, 0.5).du,
            _ => rng.vec(-1.0, 1.0),
        };
        let seed = match k % 37 {
            0 => glam::Vec2::new(seed.x, 0.0),
            1 => glam::Vec2::new(1.0, seed.y),
            _ => seed,
        };
        cases.push(ExactCase::Patch { patch, o, d, seed });
    }
    for k in 0..2000 {
        let o = rng.vec(-1.0, 1.0) * if k % 10 == 0 { 2.0 } else { 0.99 };
        let d = if k % 97 == 0 { Vec3::ZERO } else { rng.vec(-1.0, 1.0) };
        cases.push(ExactCase::Sphere { o, d });
    }
    for k in 0..1000 {
        let direction = rng.vec(-1.0, 1.0);
        let eye = match k % 2 {
            0 => (direction.normalize() * rng.range(1.01, 30.0)).extend(1.0),
            _ => direction.extend(0.0),
        };
        let (theta, phi) = (
            if k % 5 == 0 {
                1.5707964
            } else {
                rng.range(0.0, 1.5707964)
            },
            rng.range(0.0, 6.3),
        );
        let q = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        cases.push(ExactCase::Cap { eye, q });
    }
    for k in 0..2000 {
        let patch = JOIN_PATCHES.start + k % JOIN_PATCHES.len();
        let p = patches[patch].evaluate(rng.range(0.0, 1.0), rng.range(0.0, 1.0)).p;
        let eye = rng.vec(-1.0, 1.0).normalize_or(Vec3::X) * rng.range(2.0, 6.0);
        cases.push(ExactCase::Body { p, d: p - eye });
    }
    cases
}

/// Whether f32 rounding may carry the GPU's answer away from the Rust one: a patch solve of
/// `steps` that ends within a factor of 2 of the convergence tolerance (falling back or not), a
/// ray within 0.2 of tangent to the patch at the seed (the Jacobian is ill-conditioned there:
/// the outline), or a ray that passes within 1e-4 of the sphere's outline (hit or miss).
fn borderline(case: &ExactCase, steps: u32) -> bool {
    let (patch, o, d, seed) = match *case {
        ExactCase::Sphere { o, d } => {
            let closest = (o - o.dot(d) / d.length_squared().max(1e-30) * d).length();
            return (closest - 1.0).abs() < 1e-4;
        }
        ExactCase::Cap { .. } => return false,
        ExactCase::Body { p, d } => return borderline_body(p, d),
        ExactCase::Patch { patch, o, d, seed } => (patch, o, d, seed),
    };
    let patch = &teapot_patches()[patch];
    let seed = seed.clamp(glam::Vec2::ZERO, glam::Vec2::ONE);
    let normal = patch_point(patch, seed, TEAPOT_OUTWARD).normal;
    let grazing = normal.dot(d.normalize_or_zero()).abs() < 0.2;
    // The residual after each step: near the settling threshold before the last step, one side
    // may stop where the other steps on; near the tolerance after the last, one may fall back
    // where the other does not.
    let near = |taken: u32, limit: f32| {
        ray_patch(patch, o, d, seed, taken, 0.0)
            .is_some_and(|last| (0.5 * limit..2.0 * limit).contains(&last.residual(o, d)))
    };
    grazing || (1..steps).any(|taken| near(taken, FRAGMENT_NEWTON_SETTLED)) || near(steps, FRAGMENT_NEWTON_TOLERANCE)
}

/// [`borderline`] for the body in front of `p`: a solve that ends within a factor of 2 of the
/// tolerance, a body point within 1e-4 of `p` (in front or behind is then rounding), or a seed
/// within 1e-3 of a patch's edge, where lavapipe's `atan2` may pick the patch beside it.
fn borderline_body(p: Vec3, d: Vec3) -> bool {
    let (index, seed) = body_seed(p);
    let near_edge = seed.min_element() < 1e-3 || seed.max_element() > 1.0 - 1e-3;
    let body = &teapot_patches()[index];
    let solved = ray_patch(body, p, d, seed, JOIN_NEWTON_STEPS, 0.0);
    near_edge
        || solved.is_some_and(|last| {
            (last.t * d).length() < 1e-4
                || (0.5 * FRAGMENT_NEWTON_TOLERANCE..2.0 * FRAGMENT_NEWTON_TOLERANCE).contains(&last.residual(p, d))
        })
}

/// Largest difference of a unit normal component: the points agree to 1e-5 (measured 4e-7),
/// the normals to 2e-5 (measured 1.1e-5), since the cross product of the partials magnifies
/// their rounding where they are short, near a patch's corners.
const NORMAL_TOLERANCE: f32 = 2e-5;

/// Largest difference of a silhouette cap vertex, placed with square roots only.
const CAP_TOLERANCE: f32 = 1e-5;

#[test]
fn exact_surface_shader_matches_geometry() {
    let Some(context) = gpu(GpuContext::new) else { return };
    // Both step counts the mesh pipelines set (render::teapot_newton_steps).
    for steps in [1, FRAGMENT_NEWTON_STEPS] {
        exact_surface_matches_geometry(&context, steps);
    }
}

/// The exact-surface shader against `geometry` on random cases, the fragment solve taking
/// `steps` Newton steps.
fn exact_surface_matches_geometry(context: &GpuContext, steps: u32) {
    let evaluator = Evaluator::with_newton_steps(context, steps);
    let cases = exact_cases(&mut Rng(0x0dd_ba11_5eed_cafe));
    let gpu = evaluator.exact_points(context, &cases).expect("GPU evaluation");
    let (mut worst, mut worst_normal, mut worst_cap, mut skipped) = (0.0f32, 0.0f32, 0.0f32, 0);
    let mut body_in_front = [0; 2];
    for (case, g) in cases.iter().zip(&gpu) {
        let cpu = match *case {
            ExactCase::Sphere { o, d } => exact_sphere_point(o, d),
            ExactCase::Patch { patch, o, d, seed } => {
                exact_patch_point(&teapot_patches()[patch], o, d, seed, TEAPOT_OUTWARD, steps)
            }
            ExactCase::Cap { eye, q } => {
                let p = silhouette_cap_point(q, eye);
                Some(SurfacePoint { position: p, normal: p })
            }
            ExactCase::Body { p, d } => body_point_in_front(p, d).map(|position| SurfacePoint {
                position,
                normal: Vec3::ZERO,
            }),
        };
        let body = matches!(case, ExactCase::Body { .. });
        if body {
            body_in_front[usize::from(cpu.is_some())] += 1;
        }
        if let (Some(g), false) = (g, body) {
            assert!(g.position.is_finite() && g.normal.is_finite(), "{case:?}: GPU {g:?}");
            assert!(
                (g.normal.length() - 1.0).abs() < 1e-4,
                "{case:?}: GPU normal {}",
                g.normal
            );
        }
        if borderline(case, steps) {
            skipped += 1;
            continue;
        }
        let (Some(cpu), Some(g)) = (cpu, g) else {
            assert_eq!(
                cpu.is_some(),
                g.is_some(),
                "{case:?}: hit on one side only: {cpu:?} {g:?}"
            );
            continue;
        };
        let position = (g.position - cpu.position).abs().max_element();
        let normal = (g.normal - cpu.normal).abs().max_element();
        if let ExactCase::Cap { .. } = case {
            worst_cap = worst_cap.max(position);
            assert!(
                position <= CAP_TOLERANCE,
                "{case:?}: GPU {g:?} against geometry {cpu:?} ({position:e})"
            );
            continue;
        }
        worst = worst.max(position);
        worst_normal = worst_normal.max(normal);
        if body {
            assert!(
                position <= 1e-5,
                "{case:?}: GPU {g:?} against geometry {cpu:?} ({position:e})"
            );
            continue;
        }
        assert!(
            position <= 1e-5 && normal <= NORMAL_TOLERANCE,
            "{case:?}: GPU {g:?} against geometry {cpu:?} (point {position:e}, normal {normal:e})"
        );
    }
    assert!(
        skipped < cases.len() / 5,
        "{skipped} borderline cases of {}",
        cases.len()
    );
    let [behind, in_front] = body_in_front;
    assert!(
        behind > 200 && in_front > 200,
        "body behind {behind}, in front {in_front}: both must be tried"
    );
    eprintln!(
        "{steps} step(s), {} cases ({skipped} borderline; the body behind {behind}, in front {in_front}): worst point difference {worst:e}, normal {worst_normal:e}, cap vertex {worst_cap:e}",
        cases.len()
    );
}

/// Silhouette pixels, where coverage rather than shading decides the colour. The GPU and the
/// CPU may cover a pixel differently wherever the depth steps by more than 2e-3 at these
/// small test images, a tighter step than the error figures' `analysis::error::DEPTH_STEP`.
fn silhouette(frame: &FrameBuffer, x: u32, y: u32) -> bool {
    shading_explorer::analysis::error::on_silhouette(frame, x, y, 2e-3)
}

fn one_object_scene(shape: Shape, model: Model, shading: ShadingFrequency) -> Scene {
    let mut scene = Scene {
        model,
        shading,
        ..Scene::default()
    };
    scene.camera.eye = Vec3::new(0.3, 0.8, 3.5);
    scene.objects = vec![ObjectSpec {
        shape,
        tessellation: Tessellation::Level(if shape == Shape::Sphere { 24 } else { 10 }),
        material: MaterialSpec::from_preset("gold"),
        ..ObjectSpec::default()
    }];
    scene
}

/// The scene in the lecture's convention with a local viewer, or in OpenGL's with an infinite
/// viewer; the light's distance term and ambient part make the convention show.
fn with_conventions(mut scene: Scene, opengl: bool) -> Scene {
    for light in &mut scene.lights {
        light.attenuation = Vec3::new(1.0, 0.2, 0.05);
        light.ambient = Vec3::splat(0.4);
    }
    if opengl {
        scene.convention = Convention::OpenGl;
        scene.viewer = scene::ViewerMode::Infinite;
    }
    scene
}

#[test]
fn gpu_renders_match_cpu_renders() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let (w, h) = (160, 120);
    let cases = [Shape::Sphere, Shape::Teapot].into_iter().flat_map(|shape| {
        [NormalMethod::Exact, NormalMethod::Gradient]
            .into_iter()
            .map(move |normals| (shape, normals))
    });
    for (shape, normals) in cases {
        for model in [Model::Phong, Model::Blinn] {
            for shading in [ShadingFrequency::Vertex, ShadingFrequency::Fragment] {
                let make = |opengl| {
                    let mut scene = with_conventions(one_object_scene(shape, model, shading), opengl);
                    scene.objects[0].normals = normals;
                    scene
                };
                let lecture = cpu_render(&make(false), w, h, SphereMode::Tessellated);
                for opengl in [false, true] {
                    let scene = make(opengl);
                    let cpu = cpu_render(&scene, w, h, SphereMode::Tessellated);
                    let what = format!("{shape:?} {normals:?} {model:?} {shading:?} OpenGL/infinite {opengl}");
                    assert_eq!(
                        cpu.pixels != lecture.pixels,
                        opengl,
                        "{what}: the conventions and viewers must give different pictures"
                    );
                    compare_with_cpu(&cpu, &gpu.render(&scene, w, h).expect("GPU render"), &what);
                }
            }
        }
    }
}

/// The exact sphere drawn on its silhouette cap, seen orthographically, squashed and turned,
/// from close by and from inside: the GPU draws what the CPU draws, and the cap's outline
/// covers what the ray-cast sphere covers but for pixels along the rim (its chords lie within
/// half a pixel of the outline).
#[test]
fn silhouette_cap_matches_on_gpu_and_cpu_and_covers_the_sphere() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let (w, h) = (160, 120);
    let base = || {
        let mut scene = one_object_scene(Shape::Sphere, Model::Blinn, ShadingFrequency::Fragment);
        scene.objects[0].tessellation = Tessellation::Auto;
        scene
    };
    let mut orthographic = base();
    orthographic.camera.projection = scene::Projection::Orthographic;
    orthographic.camera.ortho_height = 2.6;
    let mut squashed = base();
    squashed.objects[0].scale = Vec3::new(1.3, 0.6, 0.9);
    squashed.objects[0].rotate_deg = Vec3::new(20.0, 35.0, -10.0);
    let mut close = base();
    close.camera.eye = Vec3::new(0.2, 0.3, 1.6);
    for (what, scene) in [("orthographic", orthographic), ("squashed", squashed), ("close", close)] {
        let view = shading_explorer::render::View::new(&scene, w, h);
        assert!(
            shading_explorer::render::silhouette_cap_eye(&scene, 0, &view).is_some(),
            "{what}: on its cap"
        );
        let cpu = cpu_render(&scene, w, h, SphereMode::Tessellated);
        compare_with_cpu(&cpu, &gpu.render(&scene, w, h).expect("GPU render"), what);
        let exact = cpu_render(&scene, w, h, SphereMode::Exact);
        let drawn = |frame: &FrameBuffer| frame.objects.iter().filter(|&&o| o != FrameBuffer::BACKGROUND).count();
        let differing = cpu.objects.iter().zip(&exact.objects).filter(|(a, b)| a != b).count();
        assert!(
            differing * 50 < drawn(&exact),
            "{what}: {differing} pixels covered differently from the ray-cast sphere's {}",
            drawn(&exact)
        );
    }
    let mut inside = base();
    inside.camera.eye = Vec3::new(0.1, 0.0, 0.5);
    let view = shading_explorer::render::View::new(&inside, w, h);
    assert_eq!(
        shading_explorer::render::silhouette_cap_eye(&inside, 0, &view),
        None,
        "an eye inside sees the whole sphere: the UV sphere is drawn"
    );
    compare_with_cpu_anywhere(
        &cpu_render(&inside, w, h, SphereMode::Tessellated),
        &gpu.render(&inside, w, h).expect("GPU render"),
    );
}

/// The same pixels within 1/255 everywhere (for pictures with no object to cover the image).
fn compare_with_cpu_anywhere(cpu: &FrameBuffer, image: &image::RgbaImage) {
    let worst = image
        .enumerate_pixels()
        .map(|(x, y, _)| pixel_difference(cpu, image, x, y))
        .max();
    assert!(worst <= Some(1), "off by {worst:?}/255");
}

/// The largest channel difference at (x, y) between the CPU frame and the GPU image.
fn pixel_difference(cpu: &FrameBuffer, image: &image::RgbaImage, x: u32, y: u32) -> u8 {
    let (c, g) = (cpu.pixel(x, y), image.get_pixel(x, y).0);
    (0..3).map(|k| c[k].abs_diff(g[k])).max().unwrap_or(0)
}

/// Where the spout meets the body in `scenes/teapot.toml` at 256x256 (ten pixels of column
/// 170), the GPU's join pipeline hides the spout behind the body as the CPU does: before it,
/// the chords' depth showed the spout there, up to 95 steps off.
#[test]
fn teapot_join_matches_on_gpu_and_cpu() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/teapot.toml");
    let scene = scene::load(&path).expect("shipped");
    let cpu = cpu_render(&scene, 256, 256, SphereMode::Tessellated);
    let image = gpu.render(&scene, 256, 256).expect("GPU render");
    compare_with_cpu(&cpu, &image, "teapot.toml");
    let join = (146..=158).map(|y| pixel_difference(&cpu, &image, 170, y)).max();
    assert!(join <= Some(1), "the join column is off by {join:?}/255");
}

/// The mesh pipelines specialized for no lights, directional lights only, point lights only, a
/// mix and the most a scene may have (the LIGHTS and LIGHT_COUNT overrides) draw what the CPU
/// draws, on the teapot and the sphere, per fragment on the exact surface and per vertex.
#[test]
fn light_kind_specializations_match_cpu_renders() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let directional = LightSpec {
        position: None,
        direction: Some(Vec3::new(-0.3, 1.0, 0.6)),
        ..LightSpec::default()
    };
    let point = with_conventions(Scene::default(), false).lights[0];
    let sixteen: Vec<LightSpec> = (0..16)
        .map(|k| {
            let mut light = if k % 2 == 0 { point } else { directional };
            light.diffuse = Vec3::splat(0.06);
            light.specular = Vec3::splat(0.05);
            light
        })
        .collect();
    let mixes = [
        vec![],
        vec![directional],
        vec![point],
        vec![point, directional],
        sixteen,
    ];
    let shaded = [Shape::Teapot, Shape::Sphere]
        .into_iter()
        .flat_map(|shape| [ShadingFrequency::Fragment, ShadingFrequency::Vertex].map(|f| (shape, f)));
    for (shape, frequency) in shaded {
        for lights in &mixes {
            let mut scene = one_object_scene(shape, Model::Blinn, frequency);
            scene.lights.clone_from(lights);
            let cpu = cpu_render(&scene, 160, 120, SphereMode::Tessellated);
            let what = format!(
                "{shape:?} {frequency:?} with {} lights ({} directional)",
                lights.len(),
                lights.iter().filter(|l| l.direction.is_some()).count()
            );
            compare_with_cpu(&cpu, &gpu.render(&scene, 160, 120).expect("GPU render"), &what);
        }
    }
}

/// Back faces are culled for closed shapes on both renderers: from inside a tessellated
/// sphere nothing shows, while a plane seen from below still does (it has two sides).
#[test]
fn back_faces_are_culled_alike_on_gpu_and_cpu() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let (w, h) = (64, 48);
    let drawn = |frame: &FrameBuffer| {
        frame
            .objects
            .iter()
            .filter(|&&id| id != FrameBuffer::BACKGROUND)
            .count()
    };
    let mut inside = one_object_scene(Shape::Sphere, Model::Blinn, ShadingFrequency::Fragment);
    inside.objects[0].normals = NormalMethod::Gradient;
    inside.camera.eye = Vec3::new(0.0, 0.0, 0.2);
    inside.camera.target = Vec3::new(0.0, 0.0, -1.0);
    let background = [0, 1, 2].map(|k| (inside.background[k] * 255.0).round() as u8);
    assert_eq!(
        drawn(&cpu_render(&inside, w, h, SphereMode::Tessellated)),
        0,
        "inside the sphere, CPU"
    );
    let image = gpu.render(&inside, w, h).expect("GPU render");
    assert!(
        image.pixels().all(|p| p.0[..3] == background),
        "inside the sphere the GPU shows only the background"
    );
    let mut below = one_object_scene(Shape::Plane, Model::Blinn, ShadingFrequency::Fragment);
    below.camera.eye = Vec3::new(0.0, -3.0, 2.0);
    let cpu = cpu_render(&below, 160, 120, SphereMode::Tessellated);
    assert!(drawn(&cpu) > 2000, "the plane from below, CPU: {} pixels", drawn(&cpu));
    compare_with_cpu(
        &cpu,
        &gpu.render(&below, 160, 120).expect("GPU render"),
        "the plane from below",
    );
}

/// At least 99.5 % of pixels within 1/255 per channel, none off by more than 3/255 away from
/// silhouettes, and the object covering the image.
fn compare_with_cpu(cpu: &FrameBuffer, image: &image::RgbaImage, what: &str) {
    let (w, h) = image.dimensions();
    let (mut within_one, mut interior, mut worst_interior) = (0, 0, 0u8);
    for y in 0..h {
        for x in 0..w {
            let d = pixel_difference(cpu, image, x, y);
            within_one += usize::from(d <= 1);
            if !silhouette(cpu, x, y) {
                interior += 1;
                worst_interior = worst_interior.max(d);
            }
        }
    }
    let share = within_one as f64 / f64::from(w * h);
    assert!(
        share >= 0.995,
        "{what}: only {:.3}% of pixels within 1/255",
        100.0 * share
    );
    assert!(
        worst_interior <= 3,
        "{what}: an interior pixel is off by {worst_interior}/255"
    );
    assert!(interior > 2000, "{what}: the object covers the image");
}

#[test]
fn renderer_uploads_what_the_scene_says() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let mut scene = Scene::default();
    gpu.draw(&scene, 64, 48);
    let (frame, lights, objects) = gpu.renderer().uploaded();
    let flags = GpuFlags {
        model: 0,
        convention: 0,
        light_count: 1,
        viewer: 1,
    };
    assert_eq!(
        frame.expect("uploaded").flags,
        flags,
        "Phong, lecture, one light, local viewer"
    );
    assert_eq!(lights.len(), 1);
    assert_eq!(objects.len(), 2);
    assert!((objects[0].material.exponents[0] - 51.2).abs() < 1e-4, "gold α");
    scene.model = Model::Phong;
    scene.lights.push(LightSpec::point(Vec3::ONE));
    gpu.draw(&scene, 64, 48);
    let (frame, lights, _) = gpu.renderer().uploaded();
    let flags = GpuFlags {
        model: 0,
        light_count: 2,
        ..flags
    };
    assert_eq!(frame.expect("uploaded").flags, flags, "Phong, two lights");
    assert_eq!(lights.len(), 2);
}

/// A change made to a scene, for tables of variants.
type SceneEdit = fn(&mut Scene);

#[test]
fn term_switches_and_exposure_match_on_gpu_and_cpu() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let (w, h) = (160, 120);
    let mut base = with_conventions(
        one_object_scene(Shape::Teapot, Model::Blinn, ShadingFrequency::Fragment),
        false,
    );
    base.global_ambient = Vec3::splat(0.2);
    base.objects[0].material.emission = Some(Vec3::new(0.1, 0.0, 0.05));
    let all_on = cpu_render(&base, w, h, SphereMode::Tessellated);
    let variants: [(&str, SceneEdit); 6] = [
        ("specular off", |s| s.terms.specular = false),
        ("diffuse alone", |s| {
            s.terms = scene::Terms {
                ambient: false,
                diffuse: true,
                specular: false,
                emission: false,
            }
        }),
        ("ambient off", |s| s.terms.ambient = false),
        ("emission off", |s| s.terms.emission = false),
        ("exposure 4", |s| s.exposure = 4.0),
        ("the light's specular off", |s| {
            s.lights[0].terms = Some(scene::LightTermSwitches {
                specular: false,
                ..scene::LightTermSwitches::default()
            })
        }),
    ];
    for (what, switch) in variants {
        let mut scene = base.clone();
        switch(&mut scene);
        let cpu = cpu_render(&scene, w, h, SphereMode::Tessellated);
        assert_ne!(cpu.pixels, all_on.pixels, "{what}: the picture changes");
        compare_with_cpu(&cpu, &gpu.render(&scene, w, h).expect("GPU render"), what);
    }
}

#[test]
fn normals_view_matches_on_gpu_and_cpu_and_shows_n() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let (w, h) = (160, 120);
    for shape in [Shape::Sphere, Shape::Teapot] {
        for normals in [NormalMethod::Exact, NormalMethod::Gradient] {
            let mut scene = one_object_scene(shape, Model::Blinn, ShadingFrequency::Normals);
            scene.objects[0].normals = normals;
            let cpu = cpu_render(&scene, w, h, SphereMode::Tessellated);
            compare_with_cpu(
                &cpu,
                &gpu.render(&scene, w, h).expect("GPU render"),
                &format!("normals view {shape:?} {normals:?}"),
            );
        }
    }
    // Seen from +z, the sphere's front faces the eye: (n + 1)/2 there is about (0.5, 0.5, 1).
    let mut scene = one_object_scene(Shape::Sphere, Model::Blinn, ShadingFrequency::Normals);
    scene.camera.eye = Vec3::new(0.0, 0.0, 4.0);
    let frame = cpu_render(&scene, w, h, SphereMode::Tessellated);
    let centre = frame.pixel(w / 2, h / 2);
    assert!(
        centre[0].abs_diff(128) <= 3 && centre[1].abs_diff(128) <= 3 && centre[2] >= 252,
        "{centre:?}"
    );
    let right = frame.pixel(w / 2 + 15, h / 2);
    assert!(right[0] > centre[0] + 20, "x grows to the right: {right:?}");
}

#[test]
fn plane_and_teapot_facet_normals_match_on_gpu_and_cpu() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let (w, h) = (160, 120);
    let plane = scene::load(std::path::Path::new("scenes/plane.toml")).expect("shipped plane scene loads");
    for model in [Model::Phong, Model::Blinn] {
        for shading in [ShadingFrequency::Vertex, ShadingFrequency::Fragment] {
            let scene = Scene {
                model,
                shading,
                ..plane.clone()
            };
            let cpu = cpu_render(&scene, w, h, SphereMode::Tessellated);
            let what = format!("plane {model:?} {shading:?}");
            compare_with_cpu(&cpu, &gpu.render(&scene, w, h).expect("GPU render"), &what);
        }
    }
    for normals in [NormalMethod::Averaged, NormalMethod::Face] {
        for shading in [ShadingFrequency::Vertex, ShadingFrequency::Fragment] {
            let mut scene = one_object_scene(Shape::Teapot, Model::Blinn, shading);
            scene.objects[0].normals = normals;
            let cpu = cpu_render(&scene, w, h, SphereMode::Tessellated);
            let what = format!("teapot {normals:?} {shading:?}");
            compare_with_cpu(&cpu, &gpu.render(&scene, w, h).expect("GPU render"), &what);
        }
    }
}

/// The deferred exact teapot (one sample a pixel: a surface pass, then each pixel solved
/// once) matches the CPU renderer on the plate and on teapot.toml drawn after a view of it
/// moved aside (the surface buffer keeps the last frame where nothing is drawn), and the
/// forward one (what 4x MSAA draws) matches it inside the teapot, away from the outline,
/// where coverage does not decide.
#[test]
fn deferred_and_forward_exact_teapots_match_the_cpu() {
    let Some(mut deferred) = gpu(Offscreen::new) else {
        return;
    };
    let Some(context) = gpu(GpuContext::new) else { return };
    let mut forward = Offscreen::with_samples(context, 4);
    let load = |name: &str| scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name)).expect("shipped");
    let plate = load("scenes/redbook-teapots.toml");
    let cpu = cpu_render(&plate, 400, 480, SphereMode::Tessellated);
    compare_with_cpu(
        &cpu,
        &deferred.render(&plate, 400, 480).expect("GPU render"),
        "the plate, deferred",
    );
    let teapot = load("scenes/teapot.toml");
    // Just over 4:3: the camera's own framing (a square picture would widen it).
    let (w, h) = (342, 256);
    // The surface buffer is not cleared between frames: what the last frame left where nothing
    // is drawn now, its own key included, must not show.
    let mut moved = teapot.clone();
    moved.camera.target += Vec3::new(0.8, 0.5, 0.0);
    deferred.render(&moved, w, h).expect("GPU render");
    let cpu = cpu_render(&teapot, w, h, SphereMode::Tessellated);
    compare_with_cpu(
        &cpu,
        &deferred.render(&teapot, w, h).expect("GPU render"),
        "teapot.toml, deferred",
    );
    let multisampled = forward.render(&teapot, w, h).expect("GPU render");
    let away_from_outline = |x: u32, y: u32| {
        let near = |d: u32| {
            x.checked_sub(d)
                .zip(y.checked_sub(d))
                .is_some_and(|(a, b)| a + 2 * d < w && b + 2 * d < h)
        };
        near(2) && (x - 2..=x + 2).all(|u| (y - 2..=y + 2).all(|v| !silhouette(&cpu, u, v)))
    };
    let (mut inside, mut worst) = (0, 0u8);
    for y in 0..h {
        for x in 0..w {
            if cpu.objects[(y * w + x) as usize] != FrameBuffer::BACKGROUND && away_from_outline(x, y) {
                inside += 1;
                worst = worst.max(pixel_difference(&cpu, &multisampled, x, y));
            }
        }
    }
    assert!(inside > 2_000, "{inside} pixels inside the teapot");
    assert!(worst <= 2, "the forward (MSAA) teapot is off by {worst}/255 inside");
}

#[test]
fn a_picture_over_the_largest_texture_is_refused_and_the_renderer_still_draws() {
    let Some(mut gpu) = gpu(Offscreen::new) else { return };
    let limit = gpu.context.max_side();
    let scene = Scene::default();
    match gpu.render(&scene, limit + 1, 4) {
        Err(GpuError::TooLarge {
            width,
            height,
            limit: said,
        }) => {
            assert_eq!((width, height, said), (limit + 1, 4, limit));
        }
        other => panic!("expected TooLarge, got {:?}", other.map(|image| image.dimensions())),
    }
    let image = gpu.render(&scene, 16, 12).expect("a small picture after the refusal");
    assert_eq!(image.dimensions(), (16, 12));
}
