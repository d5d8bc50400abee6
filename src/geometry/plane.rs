//! The plane: the square [−1, 1]² in the object's x–z plane, facing +y (a floor).

use glam::Vec3;

use super::{Mesh, face_normal};

/// The three corners p0, p1, p2 of the square that the plane's normal is taken from, seen
/// clockwise from the front.
pub const PLANE_CORNERS: [Vec3; 3] = [
    Vec3::new(-1.0, 0.0, -1.0),
    Vec3::new(1.0, 0.0, -1.0),
    Vec3::new(-1.0, 0.0, 1.0),
];

/// The plane's unit normal from three of its corners by the lecture's cross product,
/// n = (p2 − p0) × (p1 − p0) for p0, p1, p2 seen clockwise from the front.
#[must_use]
pub fn plane_normal() -> Vec3 {
    let [p0, p1, p2] = PLANE_CORNERS;
    face_normal(p0, p2, p1).expect("three corners of the square are not collinear")
}

/// The square [−1, 1]² at y = 0 cut into `cells` × `cells` quads (2·cells² triangles, at least
/// one cell), every vertex carrying [`plane_normal`]. Subdivision changes nothing for
/// per-fragment shading; it gives Gouraud shading vertices to sample a highlight and f(d) at.
#[must_use]
pub fn plane(cells: u32) -> Mesh {
    let cells = cells.max(1);
    let normal = plane_normal();
    let mut mesh = Mesh::default();
    for i in 0..=cells {
        let z = -1.0 + 2.0 * i as f32 / cells as f32;
        for j in 0..=cells {
            let x = -1.0 + 2.0 * j as f32 / cells as f32;
            mesh.positions.push(Vec3::new(x, 0.0, z));
            mesh.normals.push(normal);
        }
    }
    mesh.push_grid(0, cells, cells, false);
    mesh
}
