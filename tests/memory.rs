//! Memory over many frames, in a process of its own: resident memory is the whole process's,
//! so a test beside others (as in tests/gpu.rs, where they run in parallel) would measure
//! their allocations too.

use shading_explorer::render::gpu::Offscreen;
use shading_explorer::scene::{MaterialSpec, ObjectSpec, Scene, ShadingFrequency, Shape, Tessellation};
use shading_explorer::shading::Model;

/// This process's resident memory in MB (Linux's /proc).
fn resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb: f64 = status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()?;
    Some(kb / 1024.0)
}

/// Per-vertex lighting in the vertex stage does not grow the process frame by frame: a light
/// loop bounded by a uniform leaked in lavapipe's vertex stage, 134 MB over these 50 frames
/// of 1.6 million triangles (0.1 MB with the bound fixed when the pipeline is built).
#[test]
fn vertex_lit_frames_do_not_grow_memory() {
    let Some(mut gpu) = shading_explorer::render::gpu::or_skip(Offscreen::new()) else {
        return;
    };
    let mut scene = Scene {
        model: Model::Blinn,
        shading: ShadingFrequency::Vertex,
        ..Scene::default()
    };
    scene.camera.eye = glam::Vec3::new(0.3, 0.8, 3.5);
    let teapot = ObjectSpec {
        shape: Shape::Teapot,
        tessellation: Tessellation::Level(64),
        material: MaterialSpec::from_preset("gold"),
        ..ObjectSpec::default()
    };
    scene.objects = vec![teapot; 6];
    for _ in 0..10 {
        gpu.draw(&scene, 64, 48);
    }
    let Some(before) = resident_mb() else { return };
    for _ in 0..50 {
        gpu.draw(&scene, 64, 48);
    }
    let grown = resident_mb().unwrap_or(before) - before;
    assert!(grown < 40.0, "resident memory grew by {grown:.0} MB over 50 frames");
}
