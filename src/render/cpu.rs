//! The CPU reference renderer: analytic ray-cast spheres (the ground truth) and a z-buffered
//! rasterizer for meshes, per-vertex (Gouraud) or per-fragment, deterministic and parallel over rows.

use glam::{Mat4, Vec3, Vec4};
use rayon::prelude::*;

use super::{DrawObject, ExactSurface, View, draw_objects, join_depth, to_rgba8};
use crate::scene::{Scene, ShadingFrequency, Shape};
use crate::shading::{Lighting, Material, shade};

/// How the CPU renderer draws spheres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SphereMode {
    /// Tessellated like every other mesh (what the GPU renderer draws).
    #[default]
    Tessellated,
    /// Ray-cast against the exact (transformed) sphere, shaded per pixel with the exact normal.
    Exact,
}

/// A rendered frame buffer: 8-bit colours and, per pixel, the object index and depth drawn
/// there (named apart from the shaders' `Frame`, their per-frame uniforms).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameBuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8 pixels, row 0 at the top.
    pub pixels: Vec<[u8; 4]>,
    /// Object index per pixel; [`FrameBuffer::BACKGROUND`] where nothing was drawn.
    pub objects: Vec<u32>,
    /// Normalized device depth per pixel (0 near, 1 far); infinity where nothing was drawn.
    pub depth: Vec<f32>,
}

impl FrameBuffer {
    /// Marks a background pixel in [`FrameBuffer::objects`].
    pub const BACKGROUND: u32 = u32::MAX;

    /// The frame as an image.
    #[must_use]
    pub fn to_image(&self) -> image::RgbaImage {
        let bytes = self.pixels.iter().flatten().copied().collect();
        image::RgbaImage::from_raw(self.width, self.height, bytes).expect("width × height RGBA pixels")
    }

    /// The pixel at column `x`, row `y`.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// A vertex after the vertex stage: clip position and what gets interpolated.
#[derive(Clone, Copy, Debug)]
struct ClipVertex {
    clip: Vec4,
    position: Vec3,
    normal: Vec3,
    color: Vec3,
    /// (u, v, patch) on the teapot, for exact shading.
    surface: Vec3,
}

impl ClipVertex {
    fn lerp(&self, other: &ClipVertex, t: f32) -> ClipVertex {
        ClipVertex {
            clip: self.clip.lerp(other.clip, t),
            position: self.position.lerp(other.position, t),
            normal: self.normal.lerp(other.normal, t),
            color: self.color.lerp(other.color, t),
            surface: self.surface.lerp(other.surface, t),
        }
    }
}

/// A vertex on screen: pixel coordinates, depth, 1/w and attributes divided by w.
#[derive(Clone, Copy, Debug)]
struct ScreenVertex {
    x: f32,
    y: f32,
    depth: f32,
    inv_w: f32,
    position: Vec3,
    normal: Vec3,
    color: Vec3,
    surface: Vec3,
}

/// A triangle ready to rasterize.
#[derive(Clone, Copy, Debug)]
struct ScreenTriangle {
    /// Corners, counter-clockwise on screen (y down).
    v: [ScreenVertex; 3],
    /// Twice the screen area, positive.
    area: f32,
    object: u32,
    rows: (u32, u32),
    /// One of the object's join triangles ([`DrawObject::join`]), which test the body in front.
    on_join: bool,
}

/// One pixel a triangle covers: barycentric weights, depth and 1/w there.
struct Coverage<'a> {
    v: &'a [ScreenVertex; 3],
    b: [f32; 3],
    depth: f32,
    inv_w: f32,
}

impl Coverage<'_> {
    /// The perspective-correct interpolation of a per-vertex attribute (stored divided by w).
    fn interpolate(&self, f: fn(&ScreenVertex) -> Vec3) -> Vec3 {
        let [v0, v1, v2] = self.v;
        (self.b[0] * f(v0) + self.b[1] * f(v1) + self.b[2] * f(v2)) / self.inv_w
    }
}

impl ScreenTriangle {
    /// Calls `visit` for every pixel centre in `rows` × [0, `width`) inside the triangle, with
    /// the top-left fill rule so a centre on a shared edge belongs to one triangle only.
    fn for_each_pixel(&self, rows: std::ops::Range<u32>, width: u32, mut visit: impl FnMut(u32, u32, &Coverage<'_>)) {
        let (y0, y1) = (self.rows.0.max(rows.start), self.rows.1.min(rows.end));
        let v = &self.v;
        let p = v.map(|s| (s.x, s.y));
        let x_min = p.iter().map(|q| q.0).fold(f32::INFINITY, f32::min).max(0.0).floor() as u32;
        let x_max = (p.iter().map(|q| q.0).fold(f32::NEG_INFINITY, f32::max).ceil().max(0.0) as u32).min(width);
        let owns = [owns_edge(p[1], p[2]), owns_edge(p[2], p[0]), owns_edge(p[0], p[1])];
        for y in y0..y1 {
            for x in x_min..x_max {
                let c = (x as f32 + 0.5, y as f32 + 0.5);
                let e = [edge(p[1], p[2], c), edge(p[2], p[0], c), edge(p[0], p[1], c)];
                if !(0..3).all(|k| e[k] > 0.0 || (e[k] == 0.0 && owns[k])) {
                    continue;
                }
                let b = e.map(|w| w / self.area);
                let depth = b[0] * v[0].depth + b[1] * v[1].depth + b[2] * v[2].depth;
                let inv_w = b[0] * v[0].inv_w + b[1] * v[1].inv_w + b[2] * v[2].inv_w;
                visit(x, y, &Coverage { v, b, depth, inv_w });
            }
        }
    }
}

/// Renders `scene` at `width` × `height`.
#[must_use]
pub fn render(scene: &Scene, width: u32, height: u32, spheres: SphereMode) -> FrameBuffer {
    let view = View::new(scene, width, height);
    let lights = scene.lights();
    let lighting = scene.lighting(&lights);
    let objects = draw_objects(scene, &view);
    let rasterized: Vec<&DrawObject> = objects
        .iter()
        .filter(|o| !(spheres == SphereMode::Exact && scene.objects[o.index].shape == Shape::Sphere))
        .collect();
    let triangles = screen_triangles(&rasterized, &view, &lighting, scene);
    let exact_spheres: Vec<(usize, Mat4, Material)> = match spheres {
        SphereMode::Tessellated => Vec::new(),
        SphereMode::Exact => objects
            .iter()
            .filter(|o| scene.objects[o.index].shape == Shape::Sphere)
            .map(|o| {
                (
                    o.index,
                    scene.objects[o.index].transform().world_from_object(),
                    o.material,
                )
            })
            .collect(),
    };
    let shading = Shading {
        view: &view,
        lighting: &lighting,
        materials: (0..scene.objects.len()).map(|i| scene.material(i)).collect(),
        exact: (0..scene.objects.len())
            .map(|i| ExactSurface::of(scene, i, &view))
            .collect(),
        scene,
    };
    let background = to_rgba8(scene.background);
    let size = (width * height) as usize;
    let mut pixels = vec![background; size];
    let mut ids = vec![FrameBuffer::BACKGROUND; size];
    let mut depth = vec![f32::INFINITY; size];
    const BAND: usize = 8;
    let band_len = BAND * width as usize;
    pixels
        .par_chunks_mut(band_len)
        .zip(ids.par_chunks_mut(band_len))
        .zip(depth.par_chunks_mut(band_len))
        .enumerate()
        .for_each(|(band, ((pixels, ids), depth))| {
            let mut target = Band {
                width,
                first_row: (band * BAND) as u32,
                pixels,
                ids,
                depth,
            };
            for (index, world_from_object, material) in &exact_spheres {
                target.ray_cast_sphere(&shading, *index as u32, world_from_object, material);
            }
            for triangle in &triangles {
                target.rasterize(triangle, &shading);
            }
        });
    FrameBuffer {
        width,
        height,
        pixels,
        objects: ids,
        depth,
    }
}

/// Vertex stage and clipping: every triangle of every object, on screen.
fn screen_triangles(
    objects: &[&DrawObject],
    view: &View,
    lighting: &Lighting<'_>,
    scene: &Scene,
) -> Vec<ScreenTriangle> {
    let mut out = Vec::new();
    for object in objects {
        let mesh = &object.mesh;
        let vertices: Vec<ClipVertex> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .enumerate()
            .map(|(i, (&position, &normal))| ClipVertex {
                clip: view.clip(position),
                position,
                normal,
                surface: mesh.surface.get(i).copied().unwrap_or(Vec3::ZERO),
                color: match scene.shading {
                    ShadingFrequency::Vertex => scene.displayed(shade(lighting, &object.material, position, normal)),
                    ShadingFrequency::Fragment | ShadingFrequency::Normals => Vec3::ZERO,
                },
            })
            .collect();
        let front_faces_only = scene.objects[object.index].shape.front_faces_only();
        let moved = |v: ClipVertex, i: usize| ClipVertex {
            clip: join_depth(v.clip, view.clip(object.join_positions[i])),
            ..v
        };
        for (k, t) in mesh.indices.chunks_exact(3).enumerate() {
            let on_join = object.join.contains(&(3 * k));
            let corners = [0, 1, 2].map(|c| {
                let i = t[c] as usize;
                if on_join { moved(vertices[i], i) } else { vertices[i] }
            });
            for triangle in clip_near(corners) {
                if let Some(s) = to_screen(&triangle, view, object.index as u32, front_faces_only) {
                    out.push(ScreenTriangle { on_join, ..s });
                }
            }
        }
    }
    out
}

/// Clips a triangle against the near plane z ≥ 0 (clip space): 0, 1 or 2 triangles, without
/// touching the heap (this runs once per triangle).
fn clip_near(v: [ClipVertex; 3]) -> impl Iterator<Item = [ClipVertex; 3]> {
    let mut polygon = [v[0]; 4];
    let mut len = 0;
    for k in 0..3 {
        let (a, b) = (&v[k], &v[(k + 1) % 3]);
        if a.clip.z >= 0.0 {
            polygon[len] = *a;
            len += 1;
        }
        if (a.clip.z >= 0.0) != (b.clip.z >= 0.0) {
            polygon[len] = a.lerp(b, a.clip.z / (a.clip.z - b.clip.z));
            len += 1;
        }
    }
    (1..len.saturating_sub(1)).map(move |k| [polygon[0], polygon[k], polygon[k + 1]])
}

/// The triangle on screen, or `None` where it covers no area, lies above or below the frame,
/// or faces away while `front_faces_only` (counter-clockwise in normalized device coordinates
/// is the front, as the GPU's default; the screen's y runs down, so a front face's signed area
/// is negative there).
fn to_screen(v: &[ClipVertex; 3], view: &View, object: u32, front_faces_only: bool) -> Option<ScreenTriangle> {
    let s = v.map(|c| {
        let inv_w = 1.0 / c.clip.w;
        ScreenVertex {
            x: (c.clip.x * inv_w + 1.0) * 0.5 * view.width as f32,
            y: (1.0 - c.clip.y * inv_w) * 0.5 * view.height as f32,
            depth: c.clip.z * inv_w,
            inv_w,
            position: c.position * inv_w,
            normal: c.normal * inv_w,
            color: c.color * inv_w,
            surface: c.surface * inv_w,
        }
    });
    let mut s = s;
    let area = edge((s[0].x, s[0].y), (s[1].x, s[1].y), (s[2].x, s[2].y));
    if area == 0.0 || !area.is_finite() || (front_faces_only && area > 0.0) {
        return None;
    }
    if area < 0.0 {
        s.swap(1, 2);
    }
    let (y_min, y_max) = s.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p.y), hi.max(p.y))
    });
    if y_max < 0.0 || y_min > view.height as f32 {
        return None;
    }
    let rows = (y_min.max(0.0).floor() as u32, (y_max.ceil() as u32).min(view.height));
    Some(ScreenTriangle {
        v: s,
        area: area.abs(),
        object,
        rows,
        on_join: false,
    })
}

/// Edge function: twice the signed area of (a, b, p).
fn edge(a: (f32, f32), b: (f32, f32), p: (f32, f32)) -> f32 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

/// Top-left fill rule: a pixel centre exactly on an edge belongs to one triangle only.
fn owns_edge(a: (f32, f32), b: (f32, f32)) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    dy < 0.0 || (dy == 0.0 && dx > 0.0)
}

/// What the fragment stage needs, per frame and per object.
struct Shading<'a> {
    view: &'a View,
    lighting: &'a Lighting<'a>,
    materials: Vec<Material>,
    /// Per object, its exact surface when its normals are `exact`.
    exact: Vec<Option<ExactSurface>>,
    /// The scene, for its shading frequency and how colours are displayed.
    scene: &'a Scene,
}

impl Shading<'_> {
    /// What a fragment with point p and normal n shows: its lit colour, or in the normals view
    /// the false colour (n̂ + 1)/2.
    fn fragment_colour(&self, material: &Material, p: Vec3, n: Vec3) -> Vec3 {
        match self.scene.shading {
            ShadingFrequency::Normals => crate::scene::normal_colour(n),
            _ => self.scene.displayed(shade(self.lighting, material, p, n)),
        }
    }
}

/// A band of rows of the frame, owned by one thread.
struct Band<'a> {
    width: u32,
    first_row: u32,
    pixels: &'a mut [[u8; 4]],
    ids: &'a mut [u32],
    depth: &'a mut [f32],
}

impl Band<'_> {
    fn rows(&self) -> std::ops::Range<u32> {
        self.first_row..self.first_row + (self.ids.len() as u32 / self.width)
    }

    /// Depth test and write.
    fn write(&mut self, x: u32, y: u32, depth: f32, object: u32, color: Vec3) {
        let i = ((y - self.first_row) * self.width + x) as usize;
        if depth < self.depth[i] && (0.0..=1.0).contains(&depth) {
            self.depth[i] = depth;
            self.ids[i] = object;
            self.pixels[i] = to_rgba8(color);
        }
    }

    fn rasterize(&mut self, t: &ScreenTriangle, shading: &Shading<'_>) {
        let material = &shading.materials[t.object as usize];
        let exact = shading.exact[t.object as usize];
        t.for_each_pixel(self.rows(), self.width, |x, y, pixel| {
            let depth = pixel.depth;
            let color = match shading.scene.shading {
                ShadingFrequency::Vertex => pixel.interpolate(|s| s.color),
                ShadingFrequency::Fragment | ShadingFrequency::Normals => {
                    let chord = pixel.interpolate(|s| s.position);
                    let normal = pixel.interpolate(|s| s.normal);
                    let shaded = match &exact {
                        Some(surface) => {
                            surface.point(shading.view, chord, pixel.interpolate(|s| s.surface), t.on_join)
                        }
                        None => Some((chord, normal)),
                    };
                    let Some((position, normal)) = shaded else {
                        return;
                    };
                    shading.fragment_colour(material, position, normal)
                }
            };
            self.write(x, y, depth, t.object, color);
        });
    }

    /// Ray-casts the exact sphere world_from_object · (unit sphere) into this band.
    fn ray_cast_sphere(&mut self, shading: &Shading<'_>, object: u32, world_from_object: &Mat4, material: &Material) {
        let view = shading.view;
        let object_from_world = world_from_object.inverse();
        let normal_matrix = object_from_world.transpose();
        for y in self.rows() {
            for x in 0..self.width {
                let (origin, direction) = view.ray(x as f32 + 0.5, y as f32 + 0.5);
                let o = object_from_world.transform_point3(origin);
                let d = object_from_world.transform_vector3(direction);
                let Some(t) = crate::geometry::ray_unit_sphere(o, d)
                    .and_then(|(t0, t1)| [t0, t1].into_iter().find(|&t| t >= 0.0))
                else {
                    continue;
                };
                let p_object = o + t * d;
                let position = world_from_object.transform_point3(p_object);
                let normal = normal_matrix.transform_vector3(p_object);
                let clip = view.clip(position);
                let color = shading.fragment_colour(material, position, normal);
                self.write(x, y, clip.z / clip.w, object, color);
            }
        }
    }
}

/// Rasterizes a world-space `mesh` carrying one attribute per vertex and calls `visit` with
/// the pixel index, depth and perspective-correct interpolated attribute of every pixel that
/// every front-facing triangle covers: all layers, not only the nearest. The ground truth uses
/// it to try each patch under a pixel of the teapot, whose back faces are culled as the
/// renderers cull them.
pub fn for_each_fragment(
    view: &View,
    mesh: &crate::geometry::Mesh,
    attributes: &[Vec3],
    mut visit: impl FnMut(usize, f32, Vec3),
) {
    for t in mesh.indices.chunks_exact(3) {
        let corners = [0, 1, 2].map(|k| {
            let i = t[k] as usize;
            let position = mesh.positions[i];
            ClipVertex {
                clip: view.clip(position),
                position,
                normal: Vec3::ZERO,
                color: attributes[i],
                surface: Vec3::ZERO,
            }
        });
        for triangle in clip_near(corners) {
            let Some(s) = to_screen(&triangle, view, 0, true) else {
                continue;
            };
            s.for_each_pixel(0..view.height, view.width, |x, y, pixel| {
                if (0.0..=1.0).contains(&pixel.depth) {
                    visit(
                        (y * view.width + x) as usize,
                        pixel.depth,
                        pixel.interpolate(|s| s.color),
                    );
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec3, Vec4};

    use super::{ClipVertex, clip_near, to_screen};
    use crate::render::View;
    use crate::scene::Scene;

    /// A vertex at clip position `clip` carrying `position` as its attribute.
    fn vertex(clip: Vec4, position: Vec3) -> ClipVertex {
        ClipVertex {
            clip,
            position,
            normal: Vec3::Z,
            color: Vec3::ZERO,
            surface: Vec3::ZERO,
        }
    }

    /// The clip position (w = 1) of screen point (x, y) in a `size` × `size` view.
    fn at_screen(x: f32, y: f32, size: f32) -> Vec4 {
        Vec4::new(2.0 * x / size - 1.0, 1.0 - 2.0 * y / size, 0.5, 1.0)
    }

    #[test]
    fn near_plane_clipping_keeps_what_is_in_front() {
        let front = |z: f32| vertex(Vec4::new(0.0, 0.0, z, 1.0), Vec3::splat(z));
        let all_in_front = [front(0.2), front(0.4), front(0.6)];
        assert_eq!(clip_near(all_in_front).count(), 1, "a triangle in front stays whole");
        let all_behind = [front(-0.2), front(-0.4), front(-0.6)];
        assert_eq!(clip_near(all_behind).count(), 0, "a triangle behind is dropped");
        // One corner behind: a quadrilateral in front, two triangles, cut where z = 0 with the
        // attributes interpolated there (z = −0.5 to 0.5 is cut halfway).
        let one_behind = [front(-0.5), front(0.5), front(0.5)];
        let pieces: Vec<[ClipVertex; 3]> = clip_near(one_behind).collect();
        assert_eq!(pieces.len(), 2);
        for corner in pieces.iter().flatten() {
            assert!(corner.clip.z >= 0.0, "{corner:?} behind the near plane");
            if corner.clip.z == 0.0 {
                assert!(corner.position.z.abs() < 1e-6, "the cut interpolates: {corner:?}");
            }
        }
        // Two corners behind: one triangle.
        assert_eq!(clip_near([front(-0.5), front(-0.5), front(0.5)]).count(), 1);
    }

    #[test]
    fn shared_edges_give_every_pixel_to_exactly_one_triangle() {
        let size = 16.0;
        let view = View::new(&Scene::default(), 16, 16);
        // A fan of eight triangles around (8.5, 8.5), corners and midpoints of a square on
        // pixel centres, so that many centres lie exactly on the shared edges.
        let ring = [
            (2.5, 2.5),
            (8.5, 2.5),
            (14.5, 2.5),
            (14.5, 8.5),
            (14.5, 14.5),
            (8.5, 14.5),
            (2.5, 14.5),
            (2.5, 8.5),
        ];
        let centre = vertex(at_screen(8.5, 8.5, size), Vec3::ZERO);
        let mut covered = [[0u32; 16]; 16];
        for k in 0..ring.len() {
            let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
            let corners = [
                centre,
                vertex(at_screen(a.0, a.1, size), Vec3::ZERO),
                vertex(at_screen(b.0, b.1, size), Vec3::ZERO),
            ];
            let triangle = to_screen(&corners, &view, 0, false).expect("on screen");
            triangle.for_each_pixel(0..16, 16, |x, y, _| covered[y as usize][x as usize] += 1);
        }
        // The square's centres run from 2.5 to 14.5: the top-left rule keeps the centres on its
        // top and left edges and drops those on its right and bottom ones, so exactly the
        // 12 × 12 pixels from (2, 2) to (13, 13) are drawn, each once.
        for (y, row) in covered.iter().enumerate() {
            for (x, &count) in row.iter().enumerate() {
                let expected = u32::from((2..=13).contains(&x) && (2..=13).contains(&y));
                assert_eq!(count, expected, "pixel ({x}, {y}) drawn {count} times");
            }
        }
    }

    #[test]
    fn back_faces_are_dropped_only_when_asked() {
        let view = View::new(&Scene::default(), 16, 16);
        // Counter-clockwise in normalized device coordinates (y up): the front, as on the GPU.
        let front = [
            vertex(Vec4::new(-0.5, -0.5, 0.5, 1.0), Vec3::ZERO),
            vertex(Vec4::new(0.5, -0.5, 0.5, 1.0), Vec3::ZERO),
            vertex(Vec4::new(0.0, 0.5, 0.5, 1.0), Vec3::ZERO),
        ];
        let back = [front[0], front[2], front[1]];
        assert!(to_screen(&front, &view, 0, true).is_some(), "a front face is kept");
        assert!(to_screen(&back, &view, 0, true).is_none(), "a back face is culled");
        assert!(
            to_screen(&back, &view, 0, false).is_some(),
            "a back face of a two-sided shape is kept"
        );
    }

    #[test]
    fn attributes_are_interpolated_perspective_correctly() {
        // Corners at depths w = 1, 3 and 6 carrying their own clip x, y and w: at every pixel
        // the interpolated (x, y, w) must project to that pixel's centre, which affine
        // interpolation on screen would miss.
        let view = View::new(&Scene::default(), 32, 32);
        let corner = |x: f32, y: f32, w: f32| vertex(Vec4::new(x * w, y * w, 0.5 * w, w), Vec3::new(x * w, y * w, w));
        let corners = [corner(-0.9, -0.9, 1.0), corner(0.9, -0.8, 3.0), corner(0.0, 0.9, 6.0)];
        let triangle = to_screen(&corners, &view, 0, false).expect("on screen");
        let mut pixels = 0;
        triangle.for_each_pixel(0..32, 32, |x, y, pixel| {
            let a = pixel.interpolate(|s| s.position);
            let ndc = (2.0 * (x as f32 + 0.5) / 32.0 - 1.0, 1.0 - 2.0 * (y as f32 + 0.5) / 32.0);
            assert!(
                (a.x / a.z - ndc.0).abs() < 1e-4 && (a.y / a.z - ndc.1).abs() < 1e-4,
                "pixel ({x}, {y}): {a} projects to ({}, {}), not {ndc:?}",
                a.x / a.z,
                a.y / a.z
            );
            pixels += 1;
        });
        assert!(pixels > 200, "{pixels} pixels covered");
    }
}
