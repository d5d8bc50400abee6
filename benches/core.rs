//! Benchmarks: shading evaluations per second, teapot tessellation per level, a CPU render.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use shading_explorer::geometry::teapot;
use shading_explorer::render::cpu::{SphereMode, render};
use shading_explorer::scene::{self, Scene};
use shading_explorer::shading::{Model, shade};

/// Points and normals spread over a hemisphere facing the light.
fn samples(count: usize) -> Vec<(Vec3, Vec3)> {
    (0..count)
        .map(|i| {
            let t = i as f32 / count as f32;
            let (theta, phi) = (1.5 * t, 37.0 * t);
            let n = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            (n, n)
        })
        .collect()
}

fn shading(c: &mut Criterion) {
    let points = samples(4096);
    let mut group = c.benchmark_group("shade");
    group.throughput(Throughput::Elements(points.len() as u64));
    for model in [Model::Phong, Model::Blinn] {
        let scene = Scene {
            model,
            ..Scene::default()
        };
        let lights = scene.lights();
        let lighting = scene.lighting(&lights);
        let material = scene.objects[0].material();
        group.bench_function(format!("{model:?}"), |b| {
            b.iter(|| {
                points
                    .iter()
                    .fold(Vec3::ZERO, |sum, &(p, n)| sum + shade(&lighting, &material, p, n))
            })
        });
    }
    group.finish();
}

fn tessellation(c: &mut Criterion) {
    let mut group = c.benchmark_group("teapot_tessellation");
    for level in [4u32, 8, 16, 32] {
        group.bench_with_input(BenchmarkId::from_parameter(level), &level, |b, &level| {
            b.iter(|| teapot(black_box(level)))
        });
    }
    group.finish();
}

fn cpu_render(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml");
    let scene = scene::load(&path).expect("shipped scene is valid");
    let mut group = c.benchmark_group("cpu_render_1024");
    group.sample_size(10);
    group.bench_function("sphere_exact", |b| {
        b.iter(|| render(&scene, 1024, 1024, SphereMode::Exact))
    });
    group.bench_function("sphere_tessellated", |b| {
        b.iter(|| render(&scene, 1024, 1024, SphereMode::Tessellated))
    });
    group.finish();
}

criterion_group!(benches, shading, tessellation, cpu_render);
criterion_main!(benches);
