//! The Utah teapot: Newell's 32 bicubic patches, turned y-up and fitted into [−1, 1]³.

use glam::{Vec2, Vec3};

use super::teapot_data::{PATCHES, VERTICES};
use super::{BicubicPatch, Mesh, patch_point};

/// Number of patches in the classic data set.
pub const TEAPOT_PATCH_COUNT: usize = PATCHES.len();

/// +1 if ∂p/∂u × ∂p/∂v points out of the teapot for this data set's patch order, −1 if in.
pub const TEAPOT_OUTWARD: f32 = 1.0;

/// The patches whose points may lie behind the body where they meet it, the handle (12–15)
/// and the spout's root (16, 17): their fragments test the body in front of them
/// ([`super::body_point_in_front`]), since at the joins the two surfaces meet at so shallow an
/// angle that the chords' depth cannot tell which is nearer.
pub const JOIN_PATCHES: std::ops::Range<usize> = 12..18;

/// The body's first upper and first lower patch (4–7 above, 8–11 below, a quarter turn each).
const UPPER_BODY: usize = 4;
const LOWER_BODY: usize = 8;

/// How far outside the body (teapot units; it spans 2), beyond its own longest edge, a
/// triangle of the handle or the spout may lie and still test the body in front of its
/// fragments: farther out the body's chords are nearer by more than any chord's sag.
const JOIN_MARGIN: f32 = 0.02;

/// The body's axis (x, z), and the heights of its top rim, of the rim between its upper and
/// lower patches and of its bottom rim, read from the patches' corners.
fn body_frame() -> (Vec2, [f32; 3]) {
    let patches = teapot_patches();
    let upper = &patches[UPPER_BODY].control;
    let heights = [upper[0][0].y, upper[3][0].y, patches[LOWER_BODY].control[3][0].y];
    (Vec2::new(upper[0][3].x, upper[0][0].z), heights)
}

/// The body patch under the point `p` (teapot space) and a starting (u, v) on it for Newton's
/// method: u from p's angle about the body's axis (a quarter turn per patch, u running against
/// Newell's angle), v from its height between the rows' rims. The axis and the heights are
/// read from the patches' corners, as `body_seed` in `shaders/surface.wgsl` reads them.
#[must_use]
pub fn body_seed(p: Vec3) -> (usize, Vec2) {
    let (axis, [top, middle, bottom]) = body_frame();
    let q = Vec2::new(p.x, p.z) - axis;
    let turns = q.y.atan2(q.x) / std::f32::consts::FRAC_PI_2;
    let turns = turns - 4.0 * (turns / 4.0).floor();
    let quadrant = turns.floor().min(3.0);
    let (first, v) = if p.y >= middle {
        (UPPER_BODY, (top - p.y) / (top - middle))
    } else {
        (LOWER_BODY, (middle - p.y) / (middle - bottom))
    };
    (
        first + quadrant as usize,
        Vec2::new(turns - quadrant, v).clamp(Vec2::ZERO, Vec2::ONE),
    )
}

/// The body's profile, (radius about the axis, height) from its top rim down to its bottom
/// rim, 64 segments along the patches' u = 0 edge. Built once.
fn body_profile() -> &'static [Vec2] {
    static PROFILE: std::sync::OnceLock<Vec<Vec2>> = std::sync::OnceLock::new();
    PROFILE.get_or_init(|| {
        let (axis, _) = body_frame();
        let patches = teapot_patches();
        [UPPER_BODY, LOWER_BODY]
            .iter()
            .flat_map(|&index| (0..32).map(move |k| (index, k as f32 / 32.0)))
            .chain(std::iter::once((LOWER_BODY, 1.0)))
            .map(|(index, v)| {
                let p = patches[index].evaluate(0.0, v).p;
                Vec2::new((Vec2::new(p.x, p.z) - axis).length(), p.y)
            })
            .collect()
    })
}

/// How far `p` lies outside the body's surface of revolution, across the axis (negative
/// inside); infinite above or below the body.
fn distance_outside_body(p: Vec3) -> f32 {
    let (axis, _) = body_frame();
    let radial = (Vec2::new(p.x, p.z) - axis).length();
    body_profile()
        .windows(2)
        .find(|w| (w[1].y..=w[0].y).contains(&p.y))
        .map_or(f32::INFINITY, |w| {
            let s = (w[0].y - p.y) / (w[0].y - w[1].y).max(f32::MIN_POSITIVE);
            radial - (w[0].x + s * (w[1].x - w[0].x))
        })
}

/// Whether triangle `t` of a teapot `mesh` tests the body in front of its fragments: it lies on
/// [`JOIN_PATCHES`] with a corner inside the body or within its longest edge and
/// [`JOIN_MARGIN`] outside.
pub(super) fn tests_the_body(mesh: &Mesh, t: &[u32]) -> bool {
    let on_join = mesh
        .surface
        .get(t[0] as usize)
        .is_some_and(|s| JOIN_PATCHES.contains(&(s.z.round() as usize)));
    let corners = [0, 1, 2].map(|k| mesh.positions[t[k] as usize]);
    let longest = (0..3)
        .map(|k| corners[k].distance(corners[(k + 1) % 3]))
        .fold(0.0, f32::max);
    on_join
        && corners
            .iter()
            .map(|&p| distance_outside_body(p))
            .fold(f32::INFINITY, f32::min)
            <= longest + JOIN_MARGIN
}

/// Moves the triangles of `mesh` that test the body ([`tests_the_body`]) to the end of its
/// indices, in their order, so that they are drawn apart in one range ([`join_indices`]).
fn join_last(mesh: &mut Mesh) {
    let (mut rest, mut joins) = (Vec::new(), Vec::new());
    for t in mesh.indices.chunks_exact(3) {
        if tests_the_body(mesh, t) { &mut joins } else { &mut rest }.extend_from_slice(t);
    }
    rest.append(&mut joins);
    mesh.indices = rest;
}

/// The indices at the end of `mesh` whose triangles test the body ([`tests_the_body`]): on
/// the outline mesh, all of them ([`teapot_outline`] puts them last); empty where there are
/// none or the mesh carries no (u, v, patch) (the facet-normal meshes).
#[must_use]
pub fn join_indices(mesh: &Mesh) -> std::ops::Range<usize> {
    let count = mesh
        .indices
        .chunks_exact(3)
        .rev()
        .take_while(|t| tests_the_body(mesh, t))
        .count();
    mesh.indices.len() - 3 * count..mesh.indices.len()
}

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
    teapot_with_grids(&[[level, level]; TEAPOT_PATCH_COUNT])
}

/// The teapot's outline mesh at `level`: each patch cut along u and along v only as finely as
/// that direction's own curvature asks, so that no chord lies farther from the surface than
/// the uniform grid's worst chord sag at `level` ([`outline_grids`]). For shading that does
/// not come from the triangles (exact normals per fragment), where they carry only the
/// outline and the depth. The triangles that test the body in front of them come last
/// ([`join_indices`]).
#[must_use]
pub fn teapot_outline(level: u32) -> Mesh {
    let mut mesh = teapot_with_grids(&outline_grids(level.max(1)));
    join_last(&mut mesh);
    mesh
}

/// Per patch, the segments along u and along v of the outline mesh at `level`, within the
/// sag the level-of-detail rule allows there, S (8 / level)², S being the uniform grid's
/// largest sag at 8 ([`teapot_chord_sag`]; sag falls as 1/n²). A chord's sag here is its
/// distance across the surface ([`mesh_surface_distance`]; below level 9 also its seeds'
/// distance, see `SURFACE_DISTANCE_LEVEL`), which is what moves the outline: where the
/// patch's parameters run unevenly (the lid's knob, the bottom's rim), the patch point at a
/// chord point's (u, v) lies mostly beside it, and counting that, as
/// [`mesh_chord_sag`] does, cut those patches about twice as finely as the outline needs
/// (and, through the edges they share, the rings of the body). Each direction starts at
/// ⌈level √(s / S)⌉ for its own chords' sag s at 8 segments, and the direction whose chords
/// sag most gains a segment until the patch's triangles (diagonals included) are within; edges
/// two patches share then take the larger count, so the grids meet without cracks. Computed
/// once per level.
#[must_use]
pub fn outline_grids(level: u32) -> Vec<[u32; 2]> {
    type Cache = std::sync::Mutex<std::collections::HashMap<u32, Vec<[u32; 2]>>>;
    static GRIDS: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
    let cache = GRIDS.get_or_init(Cache::default);
    let mut grids = cache.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    grids.entry(level).or_insert_with(|| graded_grids(level)).clone()
}

/// From this level up the outline mesh is cut by its chords' distance across the surface
/// alone. Below it, where fragments refine coarse seeds with two Newton steps, the seeds'
/// distance from their patch points counts too ([`mesh_chord_sag`]): without it the plate at
/// level 4 went from 2.2 to 7.3 steps RMS inside, at the lid's rim, where the solves from
/// seeds that far off missed.
const SURFACE_DISTANCE_LEVEL: u32 = 9;

fn graded_grids(level: u32) -> Vec<[u32; 2]> {
    type Sags = [Vec<[f32; 2]>; 2];
    static SAGS: std::sync::OnceLock<(Sags, f32)> = std::sync::OnceLock::new();
    let (all_sags, worst) = SAGS.get_or_init(|| {
        let patches = teapot_patches();
        let sags = |seeds: bool| {
            patches
                .iter()
                .map(|p| [0, 1].map(|d| direction_sag(p, d, 8, seeds)))
                .collect()
        };
        ([sags(false), sags(true)], teapot_chord_sag(8))
    });
    let seeds = level < SURFACE_DISTANCE_LEVEL;
    let sags = &all_sags[usize::from(seeds)];
    let allowed = worst * (8.0 / level as f32).powi(2);
    let mut counts: Vec<u32> = Vec::with_capacity(2 * sags.len());
    for (index, sag) in sags.iter().enumerate() {
        let mut grid = sag.map(|s| ((level as f32 * (s / worst).sqrt()).ceil() as u32).clamp(1, level));
        while grid.iter().any(|&n| n < level) && patch_sag(index, grid, seeds) > allowed {
            let coarser = if sag[0] / (grid[0] * grid[0]) as f32 >= sag[1] / (grid[1] * grid[1]) as f32 {
                0
            } else {
                1
            };
            let d = if grid[coarser] < level { coarser } else { 1 - coarser };
            grid[d] += 1;
        }
        counts.extend(grid);
    }
    for class in shared_edge_classes() {
        let most = class.iter().map(|&node| counts[node]).max().unwrap_or(1);
        for &node in &class {
            counts[node] = most;
        }
    }
    counts.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}

/// The largest distance across the surface of patch `index`'s chords cut into `grid` (see
/// [`mesh_surface_distance`]), or with `seeds` the larger of that and their seeds' distance
/// ([`mesh_chord_sag`]).
fn patch_sag(index: usize, grid: [u32; 2], seeds: bool) -> f32 {
    let mut mesh = Mesh::default();
    push_patch(&mut mesh, index, grid);
    let across = mesh_surface_distance(&mesh);
    if seeds {
        across.max(mesh_chord_sag(&mesh))
    } else {
        across
    }
}

/// The largest distance across the surface of `patch`'s lines along `direction` (0: u, 1: v)
/// cut into `segments`, over 17 lines across the other direction: the chord's midpoint against
/// the curve's ([`distance_across`]); with `seeds`, or their distance apart, if larger.
fn direction_sag(patch: &BicubicPatch, direction: usize, segments: u32, seeds: bool) -> f32 {
    let uv = |t: f32, across: f32| {
        if direction == 0 {
            Vec2::new(t, across)
        } else {
            Vec2::new(across, t)
        }
    };
    let at = |t: f32, across: f32| {
        let point = uv(t, across);
        patch.evaluate(point.x, point.y).p
    };
    let mut sag = 0.0f32;
    for line in 0..=16 {
        let across = line as f32 / 16.0;
        for k in 0..segments {
            let (a, b) = (k as f32 / segments as f32, (k + 1) as f32 / segments as f32);
            let chord = 0.5 * (at(a, across) + at(b, across));
            let middle = uv(0.5 * (a + b), across);
            let apart = if seeds {
                (patch.evaluate(middle.x, middle.y).p - chord).length()
            } else {
                0.0
            };
            sag = sag.max(distance_across(patch, middle, chord)).max(apart);
        }
    }
    sag
}

/// How far the chord point `chord` lies from the surface across it: its distance from the
/// tangent plane at the patch point of (u, v) `uv` (the limit normal's at collapsed edges).
fn distance_across(patch: &BicubicPatch, uv: Vec2, chord: Vec3) -> f32 {
    let point = patch_point(patch, uv, TEAPOT_OUTWARD);
    (point.position - chord).dot(point.normal).abs()
}

/// Classes of grid counts that must be equal: node 2k is patch k's count along u (its v = 0
/// and v = 1 edges run along u), node 2k + 1 its count along v (the u = 0 and u = 1 edges). Two
/// nodes share a class when their edges coincide, forwards or backwards; edges collapsed to a
/// point join nothing.
fn shared_edge_classes() -> Vec<Vec<usize>> {
    let patches = teapot_patches();
    let edges: Vec<(usize, [Vec3; 4])> = patches
        .iter()
        .enumerate()
        .flat_map(|(k, p)| {
            let c = &p.control;
            let column = |j: usize| [c[0][j], c[1][j], c[2][j], c[3][j]];
            [
                (2 * k, c[0]),
                (2 * k, c[3]),
                (2 * k + 1, column(0)),
                (2 * k + 1, column(3)),
            ]
        })
        .filter(|(_, e)| e.iter().any(|&p| p != e[0]))
        .collect();
    let mut class: Vec<usize> = (0..2 * patches.len()).collect();
    for (i, (a, edge_a)) in edges.iter().enumerate() {
        for (b, edge_b) in &edges[i + 1..] {
            let mut reversed = *edge_b;
            reversed.reverse();
            if edge_a == edge_b || *edge_a == reversed {
                let (from, to) = (class[*a], class[*b]);
                class.iter_mut().filter(|c| **c == from).for_each(|c| *c = to);
            }
        }
    }
    let mut classes: Vec<Vec<usize>> = Vec::new();
    for label in 0..class.len() {
        let members: Vec<usize> = (0..class.len()).filter(|&n| class[n] == label).collect();
        if members.len() > 1 {
            classes.push(members);
        }
    }
    classes
}

/// The teapot with patch k cut into `grids[k]` = [segments along u, along v].
fn teapot_with_grids(grids: &[[u32; 2]]) -> Mesh {
    let mut mesh = Mesh::default();
    for (index, &grid) in grids.iter().enumerate() {
        push_patch(&mut mesh, index, grid);
    }
    mesh
}

/// Appends patch `index` cut into `[columns, rows]` quads (along u, along v) to `mesh`.
fn push_patch(mesh: &mut Mesh, index: usize, [columns, rows]: [u32; 2]) {
    let patch = &teapot_patches()[index];
    let first = mesh.positions.len() as u32;
    for i in 0..=rows {
        let v = i as f32 / rows as f32;
        for j in 0..=columns {
            let u = j as f32 / columns as f32;
            let point = patch_point(patch, Vec2::new(u, v), TEAPOT_OUTWARD);
            mesh.positions.push(point.position);
            mesh.normals.push(point.normal);
            mesh.surface.push(Vec3::new(u, v, index as f32));
        }
    }
    mesh.push_grid(first, rows, columns, TEAPOT_OUTWARD > 0.0);
}

/// The largest distance, over the triangles of the `level` tessellation, between a point of a
/// triangle (its centroid and edge midpoints) and the patch point at the same (u, v): the chord
/// sag, in the teapot's own units. It falls as 1/level² (measured in the tests).
#[must_use]
pub fn teapot_chord_sag(level: u32) -> f32 {
    mesh_chord_sag(&teapot(level))
}

/// The largest chord sag of a teapot `mesh` (see [`teapot_chord_sag`]): how far an
/// interpolated (u, v) puts the patch point from the chord point, the distance a fragment's
/// Newton steps start from.
#[must_use]
pub fn mesh_chord_sag(mesh: &Mesh) -> f32 {
    largest_over_chords(mesh, &CHORD_POINTS, |patch, uv, chord| {
        (patch.evaluate(uv.x, uv.y).p - chord).length()
    })
}

/// The largest distance of a teapot `mesh`'s chords across the surface, at the same points as
/// [`mesh_chord_sag`] ([`distance_across`]): how far the mesh's outline lies inside the
/// surface's.
#[must_use]
pub fn mesh_surface_distance(mesh: &Mesh) -> f32 {
    largest_over_chords(mesh, &CHORD_POINTS, distance_across)
}

/// Where the chord sags are measured on each triangle, as weights of its corners: the centroid
/// and the edge midpoints.
const CHORD_POINTS: [[f32; 3]; 4] = [[1.0, 1.0, 1.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 1.0]];

/// The largest `distance(patch, (u, v), chord point)` over the points of each triangle of a
/// teapot `mesh` that `weights` (of its corners) name, with (u, v) interpolated as the chord
/// point is.
pub(super) fn largest_over_chords(
    mesh: &Mesh,
    weights: &[[f32; 3]],
    distance: impl Fn(&BicubicPatch, Vec2, Vec3) -> f32,
) -> f32 {
    let patches = teapot_patches();
    let mut largest = 0.0f32;
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
        for w in weights {
            let total = w[0] + w[1] + w[2];
            let blend = |v: &[Vec3]| (w[0] * v[a] + w[1] * v[b] + w[2] * v[c]) / total;
            let (chord, surface) = (blend(&mesh.positions), blend(&mesh.surface));
            let patch = &patches[surface.z.round() as usize];
            largest = largest.max(distance(patch, Vec2::new(surface.x, surface.y), chord));
        }
    }
    largest
}
