//! The hedgehog: an object's vertex normals as quills, each coloured by its angle to the exact
//! normal, with the degenerate points of the parametrization flagged (lecture, "Normals").

use glam::{Vec2, Vec3};

use crate::geometry::{
    NormalMethod, SurfaceDerivatives, TEAPOT_OUTWARD, TEAPOT_PATCH_COUNT, face_normal, partials_degenerate,
    patch_point, plane_normal, sphere_derivatives, teapot_patches,
};
use crate::render::vertex_mesh;
use crate::scene::{ObjectSpec, Shape};

/// One vertex normal of an object, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quill {
    /// The vertex.
    pub position: Vec3,
    /// The unit normal the object's method gives there.
    pub normal: Vec3,
    /// Its angle to the exact normal at that point, in degrees.
    pub error_deg: f32,
    /// At a degenerate point (the sphere's poles, the teapot's collapsed edges): the raw
    /// formula's ∂p/∂u × ∂p/∂v there (zero or rounding noise), which `normal` replaces.
    pub raw: Option<Vec3>,
}

/// The vertex normals of `object` at tessellation `level` by its normal method
/// (exact means the gradient or the partials at the vertices; face normals stand one per face,
/// at its centroid), against the exact normal at each foot: the gradient p for the sphere, the
/// patch partials (limit normal at collapsed edges) for the teapot, the cross product for the
/// plane.
#[must_use]
pub fn hedgehog(object: &ObjectSpec, level: u32) -> Vec<Quill> {
    let (world_from_object, normal_matrix) = (object.transform().world_from_object(), object.normal_matrix());
    let to_world = |n: Vec3| (normal_matrix * n).normalize_or_zero();
    let quill = |p: Vec3, n: Vec3, exact: Vec3, derivatives: Option<SurfaceDerivatives>| {
        let (normal, exact) = (to_world(n), to_world(exact));
        Quill {
            position: world_from_object.transform_point3(p),
            normal,
            error_deg: normal.angle_between(exact).to_degrees(),
            raw: derivatives
                .filter(partials_degenerate)
                .map(|d| normal_matrix * d.du.cross(d.dv)),
        }
    };
    // The gradient mesh has the exact normal at every vertex, in the order every other
    // method's vertex mesh has its vertices.
    let reference = vertex_mesh(object.shape, NormalMethod::Gradient, level);
    if object.normals == NormalMethod::Face {
        return reference
            .indices
            .chunks_exact(3)
            .filter_map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
                let [pa, pb, pc] = [a, b, c].map(|i| reference.positions[i]);
                let n = face_normal(pa, pb, pc)?;
                let centroid = (pa + pb + pc) / 3.0;
                let surface = reference
                    .surface
                    .get(a)
                    .map(|&s| (s + reference.surface[b] + reference.surface[c]) / 3.0);
                Some(quill(centroid, n, exact_normal(object.shape, centroid, surface), None))
            })
            .collect();
    }
    let shown = vertex_mesh(object.shape, object.normals, level);
    (0..reference.positions.len())
        .map(|i| {
            let p = reference.positions[i];
            let derivatives = partials(object.shape, p, reference.surface.get(i).copied());
            quill(p, shown.normals[i], reference.normals[i], derivatives)
        })
        .collect()
}

/// The patch of a teapot vertex's (u, v, patch).
fn patch_of(surface: Vec3) -> &'static crate::geometry::BicubicPatch {
    &teapot_patches()[(surface.z.round().max(0.0) as usize).min(TEAPOT_PATCH_COUNT - 1)]
}

/// The exact unit normal of `shape` at `p` (object space; for the teapot at its (u, v, patch)).
fn exact_normal(shape: Shape, p: Vec3, surface: Option<Vec3>) -> Vec3 {
    match (shape, surface) {
        (Shape::Teapot, Some(s)) => patch_point(patch_of(s), Vec2::new(s.x, s.y), TEAPOT_OUTWARD).normal,
        (Shape::Sphere, _) => p.normalize_or_zero(),
        _ => plane_normal(),
    }
}

/// The partial derivatives of `shape`'s parametrization at the vertex `p`: the sphere's
/// latitude and longitude, the teapot's patch; `None` for the plane.
fn partials(shape: Shape, p: Vec3, surface: Option<Vec3>) -> Option<SurfaceDerivatives> {
    match (shape, surface) {
        (Shape::Sphere, _) => Some(sphere_derivatives(
            f64::from(p.y.clamp(-1.0, 1.0).asin()),
            f64::from(p.x.atan2(p.z)),
        )),
        (Shape::Teapot, Some(s)) => Some(patch_of(s).evaluate(s.x, s.y)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Tessellation;

    fn one(shape: Shape, normals: NormalMethod) -> ObjectSpec {
        ObjectSpec {
            shape,
            normals,
            tessellation: Tessellation::Auto,
            ..ObjectSpec::default()
        }
    }

    fn worst(quills: &[Quill]) -> f32 {
        quills.iter().map(|q| q.error_deg).fold(0.0, f32::max)
    }

    #[test]
    fn sphere_quills_measure_each_method_and_flag_the_poles() {
        let bands = 8;
        let exact = hedgehog(&one(Shape::Sphere, NormalMethod::Exact), bands);
        assert!(worst(&exact) < 0.01, "gradient normals are exact: {}", worst(&exact));
        let poles: Vec<&Quill> = exact.iter().filter(|q| q.raw.is_some()).collect();
        assert_eq!(
            poles.len(),
            2 * (2 * bands as usize + 1),
            "every vertex of both pole rows"
        );
        assert!(
            poles
                .iter()
                .all(|q| q.position.y.abs() == 1.0 && q.raw.is_some_and(|r| r.length() < 1e-5))
        );
        // Face normals lean by up to 0.71·π/bands at the facet corners (geometry::sphere), less
        // at the centroids where their quills stand, and least on a fine grid.
        let face = |bands| worst(&hedgehog(&one(Shape::Sphere, NormalMethod::Face), bands));
        let bound = (0.71 * std::f32::consts::PI / bands as f32).to_degrees();
        assert!(
            face(bands) > 0.1 * bound && face(bands) < bound,
            "face {}°, bound {bound}°",
            face(bands)
        );
        assert!(face(4 * bands) < 0.5 * face(bands));
    }

    #[test]
    fn teapot_quills_flag_the_collapsed_edges_and_face_normals_lean() {
        let exact = hedgehog(&one(Shape::Teapot, NormalMethod::Exact), 6);
        assert!(worst(&exact) < 0.01, "{}", worst(&exact));
        let flagged: Vec<&Quill> = exact.iter().filter(|q| q.raw.is_some()).collect();
        assert!(!flagged.is_empty(), "the lid top and the bottom centre collapse");
        // Both lie on the teapot's axis (off x = 0: the fit centres the spout and handle too).
        let axis = flagged[0].position;
        assert!(
            flagged
                .iter()
                .all(|q| (q.position.x - axis.x).abs() < 1e-5 && q.position.z.abs() < 1e-5),
            "{flagged:?}"
        );
        assert!(flagged.iter().any(|q| q.position.y > 0.4) && flagged.iter().any(|q| q.position.y < -0.4));
        assert!(
            flagged.iter().all(|q| q.normal.y.abs() > 0.999),
            "the limit normal is vertical there"
        );
        let face = hedgehog(&one(Shape::Teapot, NormalMethod::Face), 6);
        assert!(worst(&face) > 5.0, "{}", worst(&face));
    }

    #[test]
    fn plane_quills_are_its_normal_with_no_error() {
        let quills = hedgehog(&one(Shape::Plane, NormalMethod::Exact), 3);
        assert_eq!(quills.len(), 16);
        assert!(
            quills
                .iter()
                .all(|q| q.normal == Vec3::Y && q.error_deg == 0.0 && q.raw.is_none())
        );
    }
}
