//! Geometry: triangle meshes, the unit sphere, the Utah teapot, their normals and transforms.
//!
//! Winding rule: triangles are stored counter-clockwise as seen from outside (OpenGL's default
//! front face). The lecture writes the plane normal as n = (p2 − p0) × (p1 − p0) for points seen
//! clockwise; for our counter-clockwise order the same vector is (p1 − p0) × (p2 − p0).

mod bezier;
mod plane;
mod ray;
mod sphere;
mod teapot;
mod teapot_data;
mod transform;

pub use bezier::{BicubicPatch, DEGENERATE_RATIO, SurfaceDerivatives, parametric_normal, partials_degenerate};
pub use plane::{PLANE_CORNERS, plane, plane_normal};
pub use ray::{
    FRAGMENT_NEWTON_SETTLED, FRAGMENT_NEWTON_STEPS, FRAGMENT_NEWTON_TOLERANCE, JOIN_NEWTON_STEPS, PatchIterate,
    SurfacePoint, body_point_in_front, exact_patch_point, exact_sphere_point, patch_point, ray_patch, ray_triangle,
    ray_unit_sphere, sphere_fragment_point,
};
pub use sphere::{cap_sees_sphere, silhouette_cap, silhouette_cap_point, sphere, sphere_derivatives};
pub use teapot::{
    JOIN_PATCHES, TEAPOT_OUTWARD, TEAPOT_PATCH_COUNT, body_seed, join_indices, mesh_chord_sag, mesh_surface_distance,
    outline_grids, teapot, teapot_chord_sag, teapot_outline, teapot_patches,
};
pub use transform::Transform;

use glam::Vec3;

/// How an object's normals are found (the scene format's `normals`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalMethod {
    /// The surface itself at every shaded point: per fragment, where the view ray through the
    /// fragment meets the exact sphere (ray/sphere) or patch (Newton on ray/patch), with the
    /// gradient or patch-partial normal there; per vertex, the gradient or partials.
    #[default]
    Exact,
    /// At the vertices, interpolated between them: for the sphere the gradient of the implicit
    /// form f(p) = p·p − 1, n = p (lecture, "Normal to Sphere"); for the teapot the cross
    /// product of the patch partials.
    Gradient,
    /// Sphere: cross product of the parametric partials, with the limit normal at the poles.
    Parametric,
    /// Sphere and teapot: area-weighted average of the faces around each vertex.
    Averaged,
    /// Sphere and teapot: each face's plane normal (flat shading).
    Face,
}

/// A triangle mesh with one normal per vertex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit normals, one per position.
    pub normals: Vec<Vec3>,
    /// Three indices per triangle, counter-clockwise from outside.
    pub indices: Vec<u32>,
    /// Per vertex on a patched surface (the teapot): (u, v, patch index), so a renderer can
    /// evaluate the surface itself between the vertices. Empty for other meshes.
    pub surface: Vec<Vec3>,
}

/// Below this ratio of |(p1 − p0) × (p2 − p0)| to the longest edge squared, a triangle counts
/// as degenerate: its corners are collinear or coincide up to rounding.
const DEGENERATE_TRIANGLE: f32 = 1e-6;

/// Unit plane normal of the triangle p0, p1, p2 (counter-clockwise from the front):
/// n = (p1 − p0) × (p2 − p0), normalized; `None` for a degenerate triangle (zero area up to
/// rounding, see [`DEGENERATE_TRIANGLE`]), whose normal would be noise or NaN.
#[must_use]
pub fn face_normal(p0: Vec3, p1: Vec3, p2: Vec3) -> Option<Vec3> {
    let cross = (p1 - p0).cross(p2 - p0);
    let longest = (p1 - p0)
        .length_squared()
        .max((p2 - p0).length_squared())
        .max((p2 - p1).length_squared());
    if cross.length() <= DEGENERATE_TRIANGLE * longest {
        return None;
    }
    crate::math::safe_normalize(cross)
}

impl Mesh {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The three corner positions of every triangle.
    pub fn triangles(&self) -> impl Iterator<Item = [Vec3; 3]> + '_ {
        self.indices
            .chunks_exact(3)
            .map(|t| [0, 1, 2].map(|k| self.positions[t[k] as usize]))
    }

    /// Appends a triangle unless it is degenerate; returns whether it was kept.
    pub fn push_triangle(&mut self, a: u32, b: u32, c: u32) -> bool {
        let [pa, pb, pc] = [a, b, c].map(|i| self.positions[i as usize]);
        let kept = face_normal(pa, pb, pc).is_some();
        if kept {
            self.indices.extend_from_slice(&[a, b, c]);
        }
        kept
    }

    /// Appends the two triangles of every quad of a grid of `rows` × `columns` quads whose
    /// (rows + 1) × (columns + 1) vertices start at `first`, row by row: (a, b, c) and (a, c, d)
    /// with b below a and d beside it, or the reverse winding; degenerate ones are dropped.
    pub fn push_grid(&mut self, first: u32, rows: u32, columns: u32, reversed: bool) {
        let row = columns + 1;
        for i in 0..rows {
            for j in 0..columns {
                let a = first + i * row + j;
                let (b, c, d) = (a + row, a + row + 1, a + 1);
                if reversed {
                    self.push_triangle(a, c, b);
                    self.push_triangle(a, d, c);
                } else {
                    self.push_triangle(a, b, c);
                    self.push_triangle(a, c, d);
                }
            }
        }
    }

    /// The same surface with unshared vertices, each carrying its face's plane normal (flat shading).
    #[must_use]
    pub fn with_face_normals(&self) -> Mesh {
        let mut flat = Mesh::default();
        for [p0, p1, p2] in self.triangles() {
            let Some(n) = face_normal(p0, p1, p2) else { continue };
            let first = flat.positions.len() as u32;
            flat.positions.extend_from_slice(&[p0, p1, p2]);
            flat.normals.extend_from_slice(&[n; 3]);
            flat.indices.extend_from_slice(&[first, first + 1, first + 2]);
        }
        flat
    }

    /// Replaces every normal by the area-weighted average of the face normals around its
    /// position (vertices at the same position, such as a seam or a pole, are averaged together).
    pub fn average_face_normals(&mut self) {
        let mut sums: std::collections::HashMap<[u32; 3], Vec3> = std::collections::HashMap::new();
        let key = |p: Vec3| p.to_array().map(f32::to_bits);
        for [p0, p1, p2] in self.triangles() {
            let area_weighted = (p1 - p0).cross(p2 - p0);
            for p in [p0, p1, p2] {
                *sums.entry(key(p)).or_default() += area_weighted;
            }
        }
        for (p, n) in self.positions.iter().zip(self.normals.iter_mut()) {
            if let Some(average) = sums.get(&key(*p)).copied().and_then(crate::math::safe_normalize) {
                *n = average;
            }
        }
    }

    /// The same mesh with the vertex normals `method` asks for, where they are not the ones it
    /// was built with: averaged or face normals from its triangles; any other method keeps them.
    #[must_use]
    pub fn with_normals(mut self, method: NormalMethod) -> Mesh {
        match method {
            NormalMethod::Averaged => {
                self.average_face_normals();
                self
            }
            NormalMethod::Face => self.with_face_normals(),
            NormalMethod::Exact | NormalMethod::Gradient | NormalMethod::Parametric => self,
        }
    }

    /// The mesh carried to world space: positions by the matrix, normals by its inverse transpose.
    #[must_use]
    pub fn transformed(&self, transform: &Transform) -> Mesh {
        self.transformed_by(transform.world_from_object(), transform.normal_matrix())
    }

    /// The mesh carried by `world_from_object`, its normals by `normal_matrix` (renormalized).
    #[must_use]
    pub fn transformed_by(&self, world_from_object: glam::Mat4, normal_matrix: glam::Mat3) -> Mesh {
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|&p| world_from_object.transform_point3(p))
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|&n| crate::math::safe_normalize(normal_matrix * n).unwrap_or(n))
                .collect(),
            indices: self.indices.clone(),
            surface: self.surface.clone(),
        }
    }

    /// Smallest and largest corner of the axis-aligned box around the positions.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            })
    }
}

#[cfg(test)]
mod tests;
