//! Vector helpers shared by the shading core and the geometry, below both (they import
//! nothing else of ours).

use glam::Vec3;

/// Unit vector along `v`, or `None` when `v` is zero, not finite, or too small to have a direction.
///
/// Scales by the largest component first, so vectors whose squared length would overflow or
/// underflow f32 (|v| near 1e20 or 1e-20) still normalize correctly.
#[inline]
#[must_use]
pub fn safe_normalize(v: Vec3) -> Option<Vec3> {
    let largest = v.abs().max_element();
    if !(largest > 0.0 && v.is_finite()) {
        return None;
    }
    let scaled = v / largest;
    Some(scaled / scaled.length())
}
