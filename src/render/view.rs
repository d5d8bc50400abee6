//! The camera of one image: matrices, rays and projected sizes.

use glam::{Mat4, Vec3, Vec4};

use super::cull::shape_radius;
use crate::scene::{Projection, Scene};

/// The aspect a scene's camera is framed for: a narrower picture widens its field of view
/// until it shows across as much of the objects as a picture of this aspect would.
pub const DESIGN_ASPECT: f32 = 4.0 / 3.0;

/// The half height of the view (the tangent of half the vertical field of view, or half the
/// orthographic height) for a picture of `aspect`: the camera's `half`, widened where the
/// picture is narrower than [`DESIGN_ASPECT`] and the objects reach past its sides, so that
/// it shows across what a picture of the design aspect shows of them, and never more.
fn fitted_half_height(scene: &Scene, view_from_world: Mat4, half: f32, aspect: f32) -> f32 {
    if aspect >= DESIGN_ASPECT {
        return half;
    }
    let perspective = scene.camera.projection == Projection::Perspective;
    let mut across = 0.0f32;
    for object in &scene.objects {
        let radius = shape_radius(object.shape) * object.transform().max_scale();
        let centre = view_from_world.transform_point3(object.translate);
        let depth = -centre.z;
        if perspective && depth <= radius {
            continue;
        }
        let reach = centre.x.abs() + radius;
        across = across.max(if perspective { reach / (depth - radius) } else { reach });
    }
    half.max(across.min(half * DESIGN_ASPECT) / aspect)
}

/// The camera for one image: matrices, and the numbers the level of detail needs.
#[derive(Clone, Copy, Debug)]
pub struct View {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Eye position.
    pub eye: Vec3,
    /// Unit view direction.
    pub forward: Vec3,
    /// clip_from_world = projection · view (wgpu depth range [0, 1]).
    pub clip_from_world: Mat4,
    /// Its inverse.
    pub world_from_clip: Mat4,
    /// Orthographic or perspective.
    pub projection: Projection,
    /// Pixels per world unit at depth 1 (perspective) or at any depth (orthographic).
    pub pixels_per_unit: f32,
}

impl View {
    /// The view of `scene` at `width` × `height`, near and far planes fitted around its objects.
    #[must_use]
    pub fn new(scene: &Scene, width: u32, height: u32) -> View {
        let camera = &scene.camera;
        let forward = (camera.target - camera.eye).normalize();
        let (mut near, mut far) = (f32::INFINITY, 0.0f32);
        for object in &scene.objects {
            let radius = shape_radius(object.shape) * object.transform().max_scale();
            let depth = (object.translate - camera.eye).dot(forward);
            near = near.min(depth - radius);
            far = far.max(depth + radius);
        }
        if far <= 0.0 {
            (near, far) = (0.1, 100.0);
        }
        far *= 1.01;
        let aspect = width as f32 / height.max(1) as f32;
        let view_from_world = Mat4::look_at_rh(camera.eye, camera.target, camera.up);
        let (clip_from_view, pixels_per_unit) = match camera.projection {
            Projection::Perspective => {
                let near = near.max(far * 1e-4) * 0.99;
                let half = (0.5 * camera.fov_y_deg.to_radians()).tan();
                let half = fitted_half_height(scene, view_from_world, half, aspect);
                let fov = 2.0 * half.atan();
                (Mat4::perspective_rh(fov, aspect, near, far), 0.5 * height as f32 / half)
            }
            Projection::Orthographic => {
                let half_h = fitted_half_height(scene, view_from_world, 0.5 * camera.ortho_height, aspect);
                let half_w = half_h * aspect;
                let near = near - 0.01 * (far - near).abs() - 1e-3;
                (
                    Mat4::orthographic_rh(-half_w, half_w, -half_h, half_h, near, far),
                    0.5 * height as f32 / half_h,
                )
            }
        };
        let clip_from_world = clip_from_view * view_from_world;
        View {
            width,
            height,
            eye: camera.eye,
            forward,
            clip_from_world,
            world_from_clip: clip_from_world.inverse(),
            projection: camera.projection,
            pixels_per_unit,
        }
    }

    /// The ray through the point (x, y) in pixels (row 0 at the top): origin on the near plane, direction.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let ndc_x = 2.0 * x / self.width as f32 - 1.0;
        let ndc_y = 1.0 - 2.0 * y / self.height as f32;
        let near = self.world_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = self.world_from_clip.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize())
    }

    /// The direction of the view ray through the world point `p`: from the eye (perspective)
    /// or along the view (orthographic).
    #[must_use]
    pub fn ray_direction(&self, p: Vec3) -> Vec3 {
        match self.projection {
            Projection::Perspective => p - self.eye,
            Projection::Orthographic => self.forward,
        }
    }

    /// The eye in the space `object_from_world` maps the world to: w = 1 the eye point
    /// (perspective), w = 0 the direction toward a viewer at infinity (orthographic).
    #[must_use]
    pub fn eye_in(&self, object_from_world: Mat4) -> Vec4 {
        match self.projection {
            Projection::Perspective => object_from_world.transform_point3(self.eye).extend(1.0),
            Projection::Orthographic => (-object_from_world.transform_vector3(self.forward)).extend(0.0),
        }
    }

    /// The clip-space position of a world point.
    #[must_use]
    pub fn clip(&self, p: Vec3) -> Vec4 {
        self.clip_from_world * p.extend(1.0)
    }

    /// Where the world point `p` lies in the image, in pixels (row 0 at the top, as
    /// [`View::ray`] takes them); `None` behind the eye.
    #[must_use]
    pub fn pixel(&self, p: Vec3) -> Option<glam::Vec2> {
        let clip = self.clip(p);
        (clip.w > 0.0).then(|| {
            let ndc = clip.truncate().truncate() / clip.w;
            glam::Vec2::new(0.5 * (ndc.x + 1.0), 0.5 * (1.0 - ndc.y))
                * glam::Vec2::new(self.width as f32, self.height as f32)
        })
    }

    /// Radius in pixels of a sphere of `radius` around `centre`.
    #[must_use]
    pub fn projected_radius(&self, centre: Vec3, radius: f32) -> f32 {
        match self.projection {
            Projection::Orthographic => radius * self.pixels_per_unit,
            Projection::Perspective => {
                let depth = (centre - self.eye).dot(self.forward).max(radius).max(1e-3);
                radius * self.pixels_per_unit / depth
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest |x| in normalized device coordinates that any object's bounding sphere
    /// reaches (its centre plus its radius across, projected at the centre's depth).
    fn widest_reach(scene: &Scene, view: &View) -> f32 {
        let right = view.forward.cross(scene.camera.up).normalize();
        scene
            .objects
            .iter()
            .map(|o| {
                let radius = shape_radius(o.shape) * o.transform().max_scale();
                [-radius, radius]
                    .iter()
                    .map(|r| view.clip_from_world.project_point3(o.translate + *r * right).x.abs())
                    .fold(0.0f32, f32::max)
            })
            .fold(0.0, f32::max)
    }

    #[test]
    fn a_narrow_picture_widens_the_view_until_the_objects_fit_across() {
        let mut scene = Scene::default();
        // Far enough back that every object's bounding sphere fits across at 4:3.
        scene.camera.eye = Vec3::new(0.0, 0.0, 8.0);
        let reach = widest_reach(&scene, &View::new(&scene, 800, 600));
        assert!(reach < 1.0, "the scene fits across at 4:3: {reach}");
        for (w, h) in [(584, 683), (400, 800), (300, 1000)] {
            let reach = widest_reach(&scene, &View::new(&scene, w, h));
            assert!(reach < 1.0, "at {w}x{h} an object reaches {reach} across");
        }
        // The default camera is closer: the teapot's bounding sphere reaches past the sides at
        // 4:3 too, and a narrow picture shows across as much as 4:3 does.
        let scene = Scene::default();
        let design = widest_reach(&scene, &View::new(&scene, 800, 600));
        let narrow = widest_reach(&scene, &View::new(&scene, 584, 683));
        assert!((narrow - design).abs() < 1e-3, "{narrow} against {design} at 4:3");
    }

    #[test]
    fn a_picture_at_the_design_aspect_or_wider_keeps_the_cameras_view() {
        let scene = Scene::default();
        for (w, h) in [(800, 600), (1280, 720), (2000, 500)] {
            let view = View::new(&scene, w, h);
            let half = (0.5 * scene.camera.fov_y_deg.to_radians()).tan();
            let expected = 0.5 * h as f32 / half;
            assert!((view.pixels_per_unit - expected).abs() < 1e-3 * expected, "{w}x{h}");
        }
    }

    #[test]
    fn a_close_up_is_never_widened_past_what_the_design_aspect_shows() {
        let mut scene = Scene::default();
        // Close enough that the objects reach past the sides even at 4:3.
        scene.camera.eye = Vec3::new(0.0, 0.0, 2.5);
        let (w, h) = (500, 750);
        let view = View::new(&scene, w, h);
        let half = (0.5 * scene.camera.fov_y_deg.to_radians()).tan();
        let widest = half * DESIGN_ASPECT / (w as f32 / h as f32);
        let shown = 0.5 * h as f32 / view.pixels_per_unit;
        assert!((shown - widest).abs() < 1e-4, "shows across {shown}, at most {widest}");
    }
}
