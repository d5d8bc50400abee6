//! The Utah teapot: Newell's 32 bicubic patches, turned y-up and fitted into [−1, 1]³.

use glam::{Vec2, Vec3};

use super::teapot_data::{PATCHES, VERTICES};
use super::{BicubicPatch, Mesh, patch_point};

/// Number of patches in the classic data set.
pub const TEAPOT_PATCH_COUNT: usize = PATCHES.len();

/// +1 if ∂p/∂u × ∂p/∂v points out of the teapot for this data set's patch order, −1 if in.
pub const TEAPOT_OUTWARD: f32 = 1.0;

/// The data's z-up point turned y-up by a proper rotation: (x, y, z) → (x, z, −y).
fn y_up(p: [f32; 3]) -> Vec3 {
    Vec3::new(p[0], p[2], -p[1])
}

/// The 32 patches, y-up, centred and uniformly scaled so the control net fits [−1, 1]³
/// (the surface lies inside its control net's convex hull, so it fits too). Built once.
#[must_use]
pub fn teapot_patches() -> &'static [BicubicPatch] {
    static PATCHES_FITTED: std::sync::OnceLock<Vec<BicubicPatch>> = std::sync::OnceLock::new();
    PATCHES_FITTED.get_or_init(fitted_patches)
}

fn fitted_patches() -> Vec<BicubicPatch> {
    let (lo, hi) = VERTICES
        .iter()
        .map(|&p| y_up(p))
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        });
    let centre = 0.5 * (lo + hi);
    let half_extent = 0.5 * (hi - lo).max_element();
    PATCHES
        .iter()
        .map(|indices| BicubicPatch {
            control: std::array::from_fn(|row| {
                std::array::from_fn(|col| (y_up(VERTICES[indices[row * 4 + col] as usize]) - centre) / half_extent)
            }),
        })
        .collect()
}

/// The teapot tessellated into a `level` × `level` grid of quads per patch, with normals from
/// the patch partials (the limit normal at the collapsed lid-top and bottom-centre points).
/// Degenerate triangles at the collapsed points are dropped.
#[must_use]
pub fn teapot(level: u32) -> Mesh {
    let level = level.max(1);
    let mut mesh = Mesh::default();
    for (index, patch) in teapot_patches().iter().enumerate() {
        let first = mesh.positions.len() as u32;
        for i in 0..=level {
            let v = i as f32 / level as f32;
            for j in 0..=level {
                let u = j as f32 / level as f32;
                let point = patch_point(patch, Vec2::new(u, v), TEAPOT_OUTWARD);
                mesh.positions.push(point.position);
                mesh.normals.push(point.normal);
                mesh.surface.push(Vec3::new(u, v, index as f32));
            }
        }
        mesh.push_grid(first, level, level, TEAPOT_OUTWARD > 0.0);
    }
    mesh
}

/// The largest distance, over the triangles of the `level` tessellation, between a point of a
/// triangle (its centroid and edge midpoints) and the patch point at the same (u, v): the chord
/// sag, in the teapot's own units. It falls as 1/level² (measured in the tests).
#[must_use]
pub fn teapot_chord_sag(level: u32) -> f32 {
    let mesh = teapot(level);
    let patches = teapot_patches();
    let weights = [[1.0, 1.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 1.0]];
    let mut sag = 0.0f32;
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
        for w in weights {
            let total = w[0] + w[1] + w[2];
            let blend = |v: &[Vec3]| (w[0] * v[a] + w[1] * v[b] + w[2] * v[c]) / total;
            let (chord, surface) = (blend(&mesh.positions), blend(&mesh.surface));
            let patch = &patches[surface.z.round() as usize];
            sag = sag.max((patch.evaluate(surface.x, surface.y).p - chord).length());
        }
    }
    sag
}
