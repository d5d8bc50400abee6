//! Normals, tessellation and transforms, checked against the exact surfaces.

use super::*;
use glam::Vec3;

/// Angle between two vectors, accurate near 0 (atan2 of |a × b| and a·b, not acos).
fn angle(a: Vec3, b: Vec3) -> f32 {
    let (a, b) = (a.normalize(), b.normalize());
    a.cross(b).length().atan2(a.dot(b))
}

fn assert_unit(n: Vec3, what: &str) {
    assert!(
        n.is_finite() && (n.length() - 1.0).abs() < 1e-5,
        "{what}: {n} is not unit length"
    );
}

#[test]
fn plane_normal_follows_counter_clockwise_winding() {
    let n = face_normal(Vec3::ZERO, Vec3::X, Vec3::Y).expect("proper triangle");
    assert_eq!(n, Vec3::Z);
    let flipped = face_normal(Vec3::ZERO, Vec3::Y, Vec3::X).expect("proper triangle");
    assert_eq!(flipped, -Vec3::Z);
    assert_eq!(face_normal(Vec3::ZERO, Vec3::X, 2.0 * Vec3::X), None, "collinear");
    assert_eq!(face_normal(Vec3::ONE, Vec3::ONE, Vec3::ONE), None, "a point");
}

/// Largest angle between the mesh normals and the sphere's exact normal p.
fn sphere_normal_error(bands: u32, method: NormalMethod) -> f32 {
    let mesh = sphere(bands, method);
    mesh.normals.iter().for_each(|&n| assert_unit(n, "sphere normal"));
    mesh.positions
        .iter()
        .zip(&mesh.normals)
        .map(|(&p, &n)| angle(p, n))
        .fold(0.0, f32::max)
}

#[test]
fn sphere_gradient_and_parametric_normals_are_exact_including_poles() {
    for bands in [2, 3, 8, 17, 64] {
        assert!(
            sphere_normal_error(bands, NormalMethod::Gradient) < 1e-5,
            "gradient, {bands} bands"
        );
        assert!(
            sphere_normal_error(bands, NormalMethod::Parametric) < 1e-5,
            "parametric, {bands} bands"
        );
    }
}

#[test]
fn sphere_pole_cross_product_vanishes_and_limit_normal_is_used() {
    let pole = sphere_derivatives(std::f64::consts::FRAC_PI_2, 0.7);
    assert!(
        pole.du.cross(pole.dv).length() < 1e-6,
        "∂p/∂u × ∂p/∂v is zero at the pole"
    );
    let n = parametric_normal(&pole, glam::Vec2::new(-1.0, 1.0)).expect("limit normal");
    assert!((-n - Vec3::Y).length() < 1e-6, "outward limit normal is +y, got {}", -n);
}

#[test]
fn sphere_averaged_and_face_normal_errors_shrink_with_tessellation() {
    for bands in [4u32, 8, 16, 32, 64] {
        let step = std::f32::consts::PI / bands as f32;
        let averaged = sphere_normal_error(bands, NormalMethod::Averaged);
        let face = sphere_normal_error(bands, NormalMethod::Face);
        assert!(averaged < 0.2 * step, "averaged {averaged} rad at {bands} bands");
        assert!(
            face < 0.75 * step && face > 0.6 * step,
            "face {face} rad at {bands} bands"
        );
    }
}

#[test]
fn sphere_triangle_count_drops_degenerate_pole_triangles() {
    for bands in [2u32, 5, 16] {
        let mesh = sphere(bands, NormalMethod::Gradient);
        assert_eq!(mesh.triangle_count() as u32, 4 * bands * bands - 4 * bands);
        assert!(mesh.triangles().all(|[a, b, c]| face_normal(a, b, c).is_some()));
        for [a, b, c] in mesh.triangles() {
            let n = face_normal(a, b, c).expect("no degenerate triangles");
            assert!(n.dot(a + b + c) > 0.0, "counter-clockwise from outside");
        }
    }
}

/// Does the ray o + t d (t > 1e-4) cross the triangle?
fn ray_hits(o: Vec3, d: Vec3, triangle: [Vec3; 3]) -> bool {
    super::ray_triangle(o, d, triangle).is_some_and(|(t, ..)| t > 1e-4)
}

#[test]
fn teapot_normals_are_finite_unit_and_outward() {
    let mesh = teapot(8);
    mesh.normals.iter().for_each(|&n| assert_unit(n, "teapot normal"));
    let (lo, hi) = mesh.bounds();
    assert!(
        lo.cmpge(Vec3::splat(-1.0)).all() && hi.cmple(Vec3::splat(1.0)).all(),
        "fits [-1,1]³: {lo} {hi}"
    );
    // A ray leaving along an outward normal crosses the surface an even number of times
    // (usually none). The teapot is not closed (lid gap, spout mouth) and its handle and spout
    // run into the body untrimmed, so a few points fail; a flipped patch fails nearly everywhere.
    let triangles: Vec<[Vec3; 3]> = mesh.triangles().collect();
    let per_patch = mesh.positions.len() / TEAPOT_PATCH_COUNT;
    for patch in 0..TEAPOT_PATCH_COUNT {
        let samples: Vec<usize> = (patch * per_patch..(patch + 1) * per_patch).step_by(3).collect();
        let inward = samples
            .iter()
            .filter(|&&i| {
                let (p, n) = (mesh.positions[i], mesh.normals[i]);
                triangles.iter().filter(|&&t| ray_hits(p + 1e-3 * n, n, t)).count() % 2 == 1
            })
            .count();
        assert!(
            inward * 3 < samples.len(),
            "patch {patch}: {inward} of {} normals point inward",
            samples.len()
        );
    }
    for [a, b, c] in mesh.triangles() {
        let face = face_normal(a, b, c).expect("degenerate triangles dropped");
        let i = mesh.positions.iter().position(|&p| p == a).expect("corner exists");
        assert!(face.dot(mesh.normals[i]) > -0.5, "winding agrees with the normals");
    }
}

#[test]
fn teapot_collapsed_points_get_limit_normals() {
    let mesh = teapot(6);
    let (lo, hi) = mesh.bounds();
    for (&p, &n) in mesh.positions.iter().zip(&mesh.normals) {
        if p.x.abs() < 1e-6 && p.z.abs() < 1e-6 {
            let up = if (p.y - hi.y).abs() < 1e-5 { Vec3::Y } else { -Vec3::Y };
            assert!(
                (p.y - hi.y).abs() < 1e-5 || (p.y - lo.y).abs() < 1e-5,
                "on the axis only at lid top and bottom"
            );
            assert!(angle(n, up) < 1e-3, "normal {n} at {p}");
        }
    }
}

#[test]
fn teapot_shared_patch_edges_match_exactly() {
    let patches = teapot_patches();
    // Control-point indices along each side: v = 0 (row 0), u = 1 (column 3), v = 1 (row 3), u = 0 (column 0).
    let side_indices = |k: usize, side: usize| -> [u16; 4] {
        let p = super::teapot_data::PATCHES[k];
        [
            [p[0], p[1], p[2], p[3]],
            [p[3], p[7], p[11], p[15]],
            [p[12], p[13], p[14], p[15]],
            [p[0], p[4], p[8], p[12]],
        ][side]
    };
    let edge = |k: usize, side: usize, t: f32| {
        let (u, v) = [(t, 0.0), (1.0, t), (t, 1.0), (0.0, t)][side];
        patches[k].evaluate(u, v).p
    };
    let edge_points = |k: usize, side: usize| [0.0, 0.5, 1.0].map(|t| edge(k, side, t));
    let mut shared = 0;
    for a in 0..patches.len() {
        for b in a + 1..patches.len() {
            for sa in 0..4 {
                for sb in 0..4 {
                    let (ia, ib) = (side_indices(a, sa), side_indices(b, sb));
                    let mut ib_reversed = ib;
                    ib_reversed.reverse();
                    let collapsed = ia.iter().all(|&i| i == ia[0]);
                    if !collapsed && (ia == ib || ia == ib_reversed) {
                        shared += 1;
                        let reversed = ia != ib;
                        let (pa, pb) = (edge_points(a, sa), edge_points(b, sb));
                        assert!(
                            pa[0] == if reversed { pb[2] } else { pb[0] },
                            "edge ends of {a} and {b} are bit-identical"
                        );
                        for t in [0.1f32, 0.25, 0.5, 0.75, 0.9] {
                            let tb = if reversed { 1.0 - t } else { t };
                            assert!(
                                (edge(a, sa, t) - edge(b, sb, tb)).length() < 1e-6,
                                "crack between patches {a} and {b}"
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(shared >= 48, "found {shared} shared edges");
}

#[test]
fn teapot_level_sets_the_grid() {
    for level in [2u32, 4, 10] {
        let mesh = teapot(level);
        assert_eq!(mesh.positions.len() as u32, 32 * (level + 1) * (level + 1));
        // 8 collapsed-edge patches lose one triangle per column on that edge.
        assert_eq!(mesh.triangle_count() as u32, 32 * 2 * level * level - 8 * level);
    }
}

#[test]
fn scaled_sphere_normals_follow_ellipsoid_gradient() {
    let transform = Transform {
        translate: Vec3::new(1.0, -2.0, 0.5),
        scale: Vec3::new(2.0, 0.5, 1.0),
        rotate_deg: Vec3::ZERO,
    };
    let mesh = sphere(12, NormalMethod::Gradient).transformed(&transform);
    let (a, b, c) = (2.0f32, 0.5f32, 1.0f32);
    for (&p, &n) in mesh.positions.iter().zip(&mesh.normals) {
        let q = p - transform.translate;
        assert!(
            ((q.x / a).powi(2) + (q.y / b).powi(2) + (q.z / c).powi(2) - 1.0).abs() < 1e-5,
            "on the ellipsoid"
        );
        let gradient = Vec3::new(q.x / (a * a), q.y / (b * b), q.z / (c * c));
        assert!(angle(n, gradient) < 1e-4, "normal {n} vs gradient {gradient}");
    }
    let naive = transform
        .world_from_object()
        .transform_vector3(Vec3::new(1.0, 1.0, 0.0).normalize());
    // At p = (1, 1, 0)/√2 the true normal is along (1/a, 1/b, 0); the plain matrix gives (a, b, 0).
    assert!(
        angle(naive, Vec3::new(1.0 / a, 1.0 / b, 0.0)) > 0.5,
        "the plain matrix is wrong"
    );
}

#[test]
fn rotation_turns_normals_with_the_object() {
    let transform = Transform {
        rotate_deg: Vec3::new(0.0, 90.0, 0.0),
        ..Transform::default()
    };
    let n = transform.normal_matrix() * Vec3::Z;
    assert!(
        (n - Vec3::X).length() < 1e-6,
        "rotating +z by 90° about y gives +x, got {n}"
    );
}

#[test]
fn exact_sphere_point_is_where_the_ray_enters() {
    // From a chord point inside the sphere and from a hull point outside it, along one ray.
    let d = Vec3::new(0.3, -0.2, -1.0);
    for o in [Vec3::new(0.1, 0.2, 0.9), Vec3::new(0.1, 0.2, 0.9) - 0.5 * d] {
        let hit = exact_sphere_point(o, d).expect("the ray meets the sphere");
        assert!(
            (hit.position.length() - 1.0).abs() < 1e-6,
            "on the sphere: {}",
            hit.position
        );
        assert!(hit.normal.dot(d) < 0.0, "the entry faces the ray");
        let along = (hit.position - o).cross(d).length();
        assert!(along < 1e-5, "on the ray: {along}");
    }
    assert_eq!(exact_sphere_point(Vec3::new(2.0, 0.0, 0.0), Vec3::Z), None, "a miss");
    // A fragment of the mesh whose ray rounding misses shades the chord pushed out radially.
    let rim = sphere_fragment_point(Vec3::new(2.0, 0.0, 0.0), Vec3::Z);
    assert_eq!((rim.position, rim.normal), (Vec3::X, Vec3::X));
    let inside = sphere_fragment_point(Vec3::new(0.1, 0.2, 0.9), d);
    assert_eq!(
        Some(inside),
        exact_sphere_point(Vec3::new(0.1, 0.2, 0.9), d),
        "a hit is the entry"
    );
}

#[test]
fn a_solve_that_settles_early_lands_where_the_full_solve_does() {
    // Seeds on the level-9 mesh (the plate's auto level): most two-step solves stop after one, below
    // FRAGMENT_NEWTON_SETTLED; their points are the two-step solve's within twice that and
    // their normals within 2e-3 radians (measured 1.3e-3 at the lid's rim, where the surface
    // turns sharply; 3.6e-5 on average; with 1e-4 for the threshold, 7.4e-3 and 1.7e-4).
    let (mut settled, mut tried, mut worst_angle, mut total_angle) = (0, 0, 0.0f32, 0.0f32);
    let (mut one_step_tried, mut one_step_worst, mut one_step_total) = (0, 0.0f32, 0.0f32);
    for (patch, chord, d, seed) in oblique_solves(&teapot(9)) {
        let (Some(early), Some(two)) = (
            exact_patch_point(patch, chord, d, seed, TEAPOT_OUTWARD, FRAGMENT_NEWTON_STEPS),
            ray_patch(patch, chord, d, seed, FRAGMENT_NEWTON_STEPS, 0.0),
        ) else {
            continue;
        };
        tried += 1;
        let one = ray_patch(patch, chord, d, seed, 1, 0.0).expect("the full solve took this step");
        settled += usize::from(one.residual(chord, d) < FRAGMENT_NEWTON_SETTLED);
        let full = patch_point(patch, two.uv, TEAPOT_OUTWARD);
        assert!(
            (early.position - full.position).length() < 2.0 * FRAGMENT_NEWTON_SETTLED,
            "{early:?} against {full:?}"
        );
        worst_angle = worst_angle.max(early.normal.angle_between(full.normal));
        total_angle += early.normal.angle_between(full.normal);
        if let Some(single) = exact_patch_point(patch, chord, d, seed, TEAPOT_OUTWARD, 1) {
            one_step_tried += 1;
            let angle = single.normal.angle_between(full.normal);
            one_step_worst = one_step_worst.max(angle);
            one_step_total += angle;
        }
    }
    // One step alone: measured 5.8e-4 rad on average and 0.057 at worst, at the lid's rim;
    // every solve found the surface.
    assert_eq!(one_step_tried, tried, "one step found the surface as often");
    assert!(
        one_step_worst < 0.1 && one_step_total / (one_step_tried as f32) < 1e-3,
        "one step's normals apart by {one_step_worst} rad at most, {} on average",
        one_step_total / one_step_tried as f32
    );
    let mean_angle = total_angle / tried as f32;
    assert!(
        worst_angle < 2e-3 && mean_angle < 1e-4,
        "normals apart by {worst_angle} rad at most, {mean_angle} on average"
    );
    assert!(
        settled * 2 > tried,
        "{settled} of {tried} solves settled after one step"
    );
}

/// A ray through each fifth triangle's centroid of a teapot `mesh`, oblique to the surface (the
/// normal at the seed tilted by 0.4), with the patch, the chord point and the interpolated
/// (u, v) seed.
fn oblique_solves(mesh: &Mesh) -> Vec<(&'static BicubicPatch, Vec3, Vec3, glam::Vec2)> {
    let patches = teapot_patches();
    mesh.indices
        .chunks_exact(3)
        .step_by(5)
        .map(|t| {
            let corners = [0, 1, 2].map(|j| t[j] as usize);
            let chord = corners.iter().map(|&i| mesh.positions[i]).sum::<Vec3>() / 3.0;
            let seed = corners.iter().map(|&i| mesh.surface[i]).sum::<Vec3>() / 3.0;
            let patch = &patches[seed.z.round() as usize];
            let seed = glam::Vec2::new(seed.x, seed.y);
            let normal = patch_point(patch, seed, TEAPOT_OUTWARD).normal;
            (patch, chord, -(normal + 0.4 * normal.any_orthonormal_vector()), seed)
        })
        .collect()
}

#[test]
fn one_newton_step_from_the_outline_meshs_seeds_finds_the_surface_almost_always() {
    // What the renderers take at level 9 (render::teapot_newton_steps). Cut by its chords'
    // distance across the surface, the outline mesh puts some seeds up to 0.024 units beside
    // their hit where the parameters run unevenly (the uniform grid: 0.0076), and from such
    // seeds on these oblique rays one step missed 9 of 412 solves (the fragment then shades the
    // seed's normal), the rest within 0.026 rad of the full solve's normal, 1.2e-3 on average.
    let (mut tried, mut found, mut worst, mut total) = (0, 0, 0.0f32, 0.0f32);
    for (patch, chord, d, seed) in oblique_solves(&teapot_outline(9)) {
        let Some(full) = ray_patch(patch, chord, d, seed, 8, 0.0) else {
            continue;
        };
        tried += 1;
        if let Some(single) = exact_patch_point(patch, chord, d, seed, TEAPOT_OUTWARD, 1) {
            found += 1;
            let angle = single
                .normal
                .angle_between(patch_point(patch, full.uv, TEAPOT_OUTWARD).normal);
            worst = worst.max(angle);
            total += angle;
        }
    }
    assert!(found * 100 >= tried * 97, "one step found {found} of {tried}");
    let mean = total / found as f32;
    assert!(
        worst < 0.1 && mean < 2e-3,
        "normals {worst} rad apart at most, {mean} on average"
    );
}

#[test]
fn exact_patch_point_finds_the_hit_from_a_chord_seed() {
    let patches = teapot_patches();
    let mesh = teapot(6);
    let mut converged = 0;
    for (k, t) in mesh.indices.chunks_exact(3).enumerate().step_by(7) {
        // The centroid of a triangle: a chord point, its interpolated (u, v) the seed.
        let corners = [0, 1, 2].map(|j| t[j] as usize);
        let chord = corners.iter().map(|&i| mesh.positions[i]).sum::<Vec3>() / 3.0;
        let seed = corners.iter().map(|&i| mesh.surface[i]).sum::<Vec3>() / 3.0;
        let patch = &patches[seed.z.round() as usize];
        let normal = patch_point(patch, glam::Vec2::new(seed.x, seed.y), TEAPOT_OUTWARD).normal;
        // A view ray 30° off the normal, through the chord point.
        let tangent = normal.any_orthonormal_vector();
        let d = -(normal + 0.577 * tangent);
        let Some(point) = exact_patch_point(
            patch,
            chord,
            d,
            glam::Vec2::new(seed.x, seed.y),
            TEAPOT_OUTWARD,
            FRAGMENT_NEWTON_STEPS,
        ) else {
            continue;
        };
        assert!(
            point.position.is_finite() && (point.normal.length() - 1.0).abs() < 1e-4,
            "{k}: {point:?}"
        );
        let off_ray = (point.position - chord).cross(d.normalize()).length();
        assert!(
            off_ray < FRAGMENT_NEWTON_TOLERANCE,
            "{k}: a solve that converged lies on the ray, {off_ray} off"
        );
        converged += 1;
    }
    let tried = mesh.triangle_count().div_ceil(7);
    assert!(converged * 10 >= tried * 9, "{converged} of {tried} solves converged");
}

#[test]
fn body_seed_finds_the_body_patch_under_its_own_points() {
    for (index, patch) in teapot_patches().iter().enumerate().take(12).skip(4) {
        for (u, v) in [(0.1, 0.1), (0.5, 0.5), (0.9, 0.3), (0.3, 0.9)] {
            let p = patch.evaluate(u, v).p;
            let (found, seed) = body_seed(p);
            assert_eq!(found, index, "({u}, {v}) of patch {index}");
            // u follows the angle closely; v the height, less so along the curved profile.
            assert!(
                (seed.x - u).abs() < 0.05 && (seed.y - v).abs() < 0.2,
                "({u}, {v}) of {index}: {seed}"
            );
        }
    }
}

#[test]
fn body_point_in_front_is_found_before_a_point_and_not_behind_it() {
    let mut found = 0;
    let tried = 8 * 9;
    for (index, patch) in teapot_patches().iter().enumerate().take(12).skip(4) {
        for (u, v) in (1..=3).flat_map(|i| (1..=3).map(move |j| (0.25 * i as f32, 0.25 * j as f32))) {
            let point = patch_point(patch, glam::Vec2::new(u, v), TEAPOT_OUTWARD);
            // A view ray 30° off the inward normal, through the body point.
            let d = -(point.normal + 0.577 * point.normal.any_orthonormal_vector());
            let behind = point.position + 0.05 * d;
            assert_eq!(
                body_point_in_front(point.position - 0.05 * d, d),
                None,
                "({u}, {v}) of {index}: the body is behind a point in front of it"
            );
            let Some(hit) = body_point_in_front(behind, d) else {
                continue;
            };
            assert!(
                (hit - point.position).length() < 1e-3,
                "({u}, {v}) of {index}: found {hit}, the ray enters at {}",
                point.position
            );
            found += 1;
        }
    }
    assert!(found * 10 >= tried * 9, "{found} of {tried} found");
}

#[test]
fn outline_mesh_draws_the_triangles_that_test_the_body_last_and_only_them() {
    for level in [4, 9, 18] {
        let mesh = teapot_outline(level);
        let join = join_indices(&mesh);
        let (mut on_join_patches, mut tested) = (0, 0);
        for (k, t) in mesh.indices.chunks_exact(3).enumerate() {
            let patch = mesh.surface[t[0] as usize].z.round() as usize;
            let in_range = join.contains(&(3 * k));
            assert_eq!(
                in_range,
                teapot::tests_the_body(&mesh, t),
                "level {level}, triangle {k}"
            );
            assert!(
                !in_range || JOIN_PATCHES.contains(&patch),
                "level {level}: patch {patch} tests the body"
            );
            on_join_patches += usize::from(JOIN_PATCHES.contains(&patch));
            tested += usize::from(in_range);
        }
        eprintln!("level {level}: {tested} of the join patches' {on_join_patches} triangles test the body");
        assert!(
            tested > 0 && tested < on_join_patches,
            "level {level}: {tested} of {on_join_patches}"
        );
    }
}

#[test]
fn teapot_chord_sag_falls_as_the_square_of_the_level() {
    let sags: Vec<f32> = [4, 8, 16, 32].iter().map(|&l| teapot_chord_sag(l)).collect();
    eprintln!("chord sag at levels 4, 8, 16, 32: {sags:?}");
    for pair in sags.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (3.0..5.0).contains(&ratio),
            "doubling the level divides the sag by {ratio}, not about 4"
        );
    }
}

#[test]
fn plane_normal_is_the_lectures_cross_product_and_every_cell_faces_it() {
    // By hand: p0 = (−1, 0, −1), p1 = (1, 0, −1), p2 = (−1, 0, 1); p2 − p0 = (0, 0, 2),
    // p1 − p0 = (2, 0, 0), (0, 0, 2) × (2, 0, 0) = (0·0 − 2·0, 2·2 − 0·0, 0·0 − 0·2) = (0, 4, 0).
    assert_eq!(plane_normal(), Vec3::Y);
    for cells in [1, 3, 8] {
        let mesh = plane(cells);
        assert_eq!(mesh.triangle_count(), (2 * cells * cells) as usize, "{cells} cells");
        assert!(mesh.normals.iter().all(|&n| n == Vec3::Y), "{cells} cells");
        for [a, b, c] in mesh.triangles() {
            assert_eq!(face_normal(a, b, c), Some(Vec3::Y), "counter-clockwise from above");
        }
        let (lo, hi) = mesh.bounds();
        assert_eq!((lo, hi), (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0)));
    }
}

#[test]
fn teapot_face_and_averaged_normals_come_from_its_triangles() {
    let faces = teapot(6).with_normals(NormalMethod::Face);
    assert_eq!(faces.triangle_count(), teapot(6).triangle_count());
    for (t, [a, b, c]) in faces.indices.chunks_exact(3).zip(faces.triangles()) {
        let n = face_normal(a, b, c).expect("degenerate triangles were dropped");
        assert!(t.iter().all(|&i| faces.normals[i as usize] == n));
    }
    // Averaged normals lean from the partials' normal, more on a coarse grid than a fine one,
    // and stay finite and unit length at the collapsed points.
    let lean = |level: u32| {
        let exact = teapot(level);
        let averaged = exact.clone().with_normals(NormalMethod::Averaged);
        averaged
            .normals
            .iter()
            .for_each(|&n| assert_unit(n, "averaged teapot normal"));
        let angles: Vec<f32> = exact
            .normals
            .iter()
            .zip(&averaged.normals)
            .map(|(&e, &a)| angle(e, a))
            .collect();
        angles.iter().sum::<f32>() / angles.len() as f32
    };
    let (coarse, fine) = (lean(4), lean(16));
    assert!(
        fine < 0.5 * coarse && coarse > 0.0,
        "mean lean {coarse} at 4, {fine} at 16"
    );
}

/// The outline mesh's chords lie no farther from the surface than the sag the level-of-detail
/// rule allows at its level (or the uniform grid's own, where that is larger), measured across
/// the surface and, at more points, by each point's nearest surface point; with at most two
/// thirds of the uniform grid's triangles.
#[test]
fn outline_mesh_sags_no_more_than_the_uniform_grid_with_fewer_triangles() {
    for level in [4, 6, 9, 12, 24] {
        let (outline, uniform) = (teapot_outline(level), teapot(level));
        let allowed = (teapot_chord_sag(8) * (8.0 / level as f32).powi(2)).max(teapot_chord_sag(level));
        let across = mesh_surface_distance(&outline);
        assert!(
            across <= allowed,
            "level {level}: {across} across the surface, over {allowed}"
        );
        let nearest = nearest_surface_distance(&outline);
        assert!(
            nearest <= allowed,
            "level {level}: {nearest} from the nearest point, over {allowed}"
        );
        assert!(
            outline.triangle_count() * 3 < uniform.triangle_count() * 2,
            "level {level}: {} triangles against {}",
            outline.triangle_count(),
            uniform.triangle_count()
        );
    }
}

/// The largest distance from a point of a teapot mesh's triangles (13 per triangle) to the
/// nearest point of its patch, found by Gauss-Newton steps on |p(u, v) − point|² from the
/// interpolated (u, v).
fn nearest_surface_distance(mesh: &Mesh) -> f32 {
    let weights = [
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 1.0],
        [1.0, 0.0, 1.0],
        [4.0, 1.0, 1.0],
        [1.0, 4.0, 1.0],
        [1.0, 1.0, 4.0],
        [3.0, 1.0, 0.0],
        [1.0, 3.0, 0.0],
        [0.0, 3.0, 1.0],
        [0.0, 1.0, 3.0],
        [3.0, 0.0, 1.0],
        [1.0, 0.0, 3.0],
    ];
    teapot::largest_over_chords(mesh, &weights, |patch, seed, point| {
        let mut uv = seed;
        for _ in 0..8 {
            let e = patch.evaluate(uv.x, uv.y);
            let r = e.p - point;
            let (a11, a12, a22) = (e.du.dot(e.du), e.du.dot(e.dv), e.dv.dot(e.dv));
            let det = a11 * a22 - a12 * a12;
            if det.abs() < 1e-12 {
                break;
            }
            let (b1, b2) = (-r.dot(e.du), -r.dot(e.dv));
            let step = glam::Vec2::new(b1 * a22 - b2 * a12, a11 * b2 - a12 * b1) / det;
            uv = (uv + step).clamp(glam::Vec2::ZERO, glam::Vec2::ONE);
        }
        (patch.evaluate(uv.x, uv.y).p - point).length()
    })
}

/// Total length of the edges that only one triangle uses, with vertices matched by position.
fn open_edge_length(mesh: &Mesh) -> f32 {
    let key = |p: Vec3| (p * 1e5).round().to_array().map(|c| c as i64);
    let mut uses: std::collections::HashMap<([i64; 3], [i64; 3]), (u32, f32)> = std::collections::HashMap::new();
    for [a, b, c] in mesh.triangles() {
        for (p, q) in [(a, b), (b, c), (c, a)] {
            let (kp, kq) = (key(p), key(q));
            let entry = uses
                .entry(if kp < kq { (kp, kq) } else { (kq, kp) })
                .or_insert((0, p.distance(q)));
            entry.0 += 1;
        }
    }
    uses.values().filter(|(n, _)| *n == 1).map(|(_, length)| length).sum()
}

/// Where patches meet, the outline mesh's grids meet without cracks: its open edges are only
/// the spout's mouth and the lid's and rim's free edges, chords of those curves, so no longer
/// than the curves themselves (a fine uniform grid's open edges), where a crack would open
/// both of its sides, and not much shorter (none is missing).
#[test]
fn outline_mesh_has_no_cracks() {
    let curves = open_edge_length(&teapot(64));
    for level in [4, 9] {
        let outline = open_edge_length(&teapot_outline(level));
        assert!(
            outline <= 1.001 * curves && outline >= 0.95 * curves,
            "level {level}: open edges {outline} against the free edges' {curves}"
        );
    }
}

#[test]
fn silhouette_cap_is_the_visible_hemisphere_facing_out_without_cracks() {
    for level in [2, 8, 18, 40] {
        let cap = silhouette_cap(level);
        for [a, b, c] in cap.triangles() {
            let n = face_normal(a, b, c).expect("no degenerate triangle is kept");
            assert!(
                n.dot(a + b + c) > 0.0,
                "level {level}: a triangle faces into the sphere"
            );
            assert!(
                a.z >= -1e-6 && b.z >= -1e-6 && c.z >= -1e-6,
                "level {level}: past the outline"
            );
        }
        cap.positions.iter().for_each(|&p| assert_unit(p, "cap vertex"));
        let rim = cap.positions.iter().filter(|p| p.z.abs() < 1e-6).count() as u32;
        assert_eq!(
            rim,
            2 * level.max(2),
            "level {level}: the rim, on the outline, has the equator's segments"
        );
        // Every edge is shared by exactly two triangles except the rim's: closed up to the rim.
        let mut edges = std::collections::HashMap::new();
        for t in cap.indices.chunks_exact(3) {
            for (i, j) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((i.min(j), i.max(j))).or_insert(0) += 1;
            }
        }
        let open = edges.values().filter(|&&n| n == 1).count() as u32;
        assert!(
            edges.values().all(|&n| n <= 2),
            "level {level}: an edge with three triangles"
        );
        assert_eq!(
            open,
            2 * level.max(2),
            "level {level}: open edges other than the rim (a crack)"
        );
    }
    assert_eq!(
        silhouette_cap(18).triangle_count(),
        496,
        "a few hundred where the UV sphere has 1,224"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

    #[test]
    fn silhouette_cap_points_lie_where_the_eye_sees_the_sphere_and_the_rim_on_its_outline(
        x in -1.0f32..1.0, y in -1.0f32..1.0, z in -1.0f32..1.0, distance in 1.01f32..30.0,
        point in proptest::prelude::any::<bool>(), rim in proptest::prelude::any::<bool>(),
        theta in 0.0f32..=std::f32::consts::FRAC_PI_2, phi in 0.0f32..std::f32::consts::TAU,
    ) {
        let direction = Vec3::new(x, y, z);
        proptest::prop_assume!(direction.length() > 1e-3);
        let eye = if point { (direction.normalize() * distance).extend(1.0) } else { direction.extend(0.0) };
        proptest::prop_assert!(cap_sees_sphere(eye));
        let theta = if rim { std::f32::consts::FRAC_PI_2 } else { theta };
        let at = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let p = silhouette_cap_point(at, eye);
        proptest::prop_assert!((p.length() - 1.0).abs() < 1e-5, "{p} is off the sphere");
        // Seen: p·(e − p) ≥ 0 for an eye point (p·e ≥ 1), p·d ≥ 0 toward a viewer at infinity;
        // on the rim the view ray is tangent (equality).
        let facing = if point { p.dot(eye.truncate()) - 1.0 } else { p.dot(direction.normalize()) };
        proptest::prop_assert!(facing > -1e-4, "{eye} {at}: {p} faces away by {facing}");
        if rim {
            proptest::prop_assert!(facing.abs() < 1e-4, "{eye}: rim point {p} off the outline by {facing}");
        }
    }
}

#[test]
fn an_eye_inside_the_sphere_or_without_a_direction_gets_no_cap() {
    assert!(
        !cap_sees_sphere(Vec3::new(0.0, 0.0, 0.5).extend(1.0)),
        "an eye inside sees it all"
    );
    assert!(
        !cap_sees_sphere(Vec3::new(0.0, 0.0, 1.0005).extend(1.0)),
        "too close for f32"
    );
    assert!(!cap_sees_sphere(glam::Vec4::ZERO), "no direction");
    assert!(cap_sees_sphere(Vec3::new(0.0, 0.0, 1.01).extend(1.0)));
}
