//! Object transforms: translate, non-uniform scale, rotation, and the normal matrix.

use glam::{EulerRot, Mat3, Mat4, Quat, Vec3};

/// Places an object: world_from_object = T · R · S, with R = Rz · Ry · Rx (x applied first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation.
    pub translate: Vec3,
    /// Scale along the object's own axes (non-uniform allowed).
    pub scale: Vec3,
    /// Rotation about x, then y, then z, in degrees.
    pub rotate_deg: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self {
            translate: Vec3::ZERO,
            scale: Vec3::ONE,
            rotate_deg: Vec3::ZERO,
        }
    }
}

impl Transform {
    /// The rotation part R = Rz · Ry · Rx.
    #[must_use]
    pub fn rotation(&self) -> Quat {
        let r = self.rotate_deg * (std::f32::consts::PI / 180.0);
        Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x)
    }

    /// world_from_object = T · R · S.
    #[must_use]
    pub fn world_from_object(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation(), self.translate)
    }

    /// The normal matrix: the inverse transpose of the upper 3×3 of world_from_object, which is
    /// R · S⁻¹ (normals must not be carried by the plain matrix under non-uniform scale).
    #[must_use]
    pub fn normal_matrix(&self) -> Mat3 {
        Mat3::from_quat(self.rotation()) * Mat3::from_diagonal(self.scale.recip())
    }

    /// The largest factor by which the transform stretches any length.
    #[must_use]
    pub fn max_scale(&self) -> f32 {
        self.scale.abs().max_element()
    }
}
