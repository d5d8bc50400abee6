//! The vectors of the lecture: l, v, n, r and h, computed without NaN.
//!
//! Convention: every vector here points *away* from the surface point (l toward the light, v
//! toward the eye), as in the lecture. glam's and WGSL's `reflect(i, n)` take an *incident*
//! vector instead, so the lecture's r = 2(l·n)n − l equals `(-l).reflect(n)`; we write the
//! lecture's form out in [`reflect`] and its WGSL twin so that the two read the same.

use glam::Vec3;

pub use crate::math::safe_normalize;

/// Length of `v`, computed without overflow for large finite components.
#[inline]
#[must_use]
pub fn safe_length(v: Vec3) -> f32 {
    let largest = v.abs().max_element();
    if largest > 0.0 && largest.is_finite() {
        largest * (v / largest).length()
    } else {
        largest
    }
}

/// Reflection of l about n: r = 2(l·n)n − l (lecture, "Computing Reflection Direction").
#[inline]
#[must_use]
pub fn reflect(l: Vec3, n: Vec3) -> Vec3 {
    2.0 * l.dot(n) * n - l
}

/// Halfway vector h = (l + v)/|l + v| (lecture, "The Halfway Vector"); `None` when l = −v.
#[inline]
#[must_use]
pub fn halfway(l: Vec3, v: Vec3) -> Option<Vec3> {
    safe_normalize(l + v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_handles_huge_tiny_and_zero_vectors() {
        let huge = safe_normalize(Vec3::new(3e30, 4e30, 0.0)).expect("finite vector");
        assert!((huge - Vec3::new(0.6, 0.8, 0.0)).length() < 1e-6);
        let tiny = safe_normalize(Vec3::new(0.0, 3e-30, 4e-30)).expect("finite vector");
        assert!((tiny - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6);
        assert_eq!(safe_normalize(Vec3::ZERO), None);
        assert_eq!(safe_normalize(Vec3::new(f32::NAN, 1.0, 0.0)), None);
        assert!((safe_length(Vec3::new(3e30, 4e30, 0.0)) - 5e30).abs() < 1e24);
    }

    #[test]
    fn reflect_matches_glam_incident_convention() {
        let n = Vec3::Y;
        let l = Vec3::new(1.0, 1.0, 0.0).normalize();
        let r = reflect(l, n);
        assert!((r - Vec3::new(-1.0, 1.0, 0.0).normalize()).length() < 1e-6);
        assert!((r - (-l).reflect(n)).length() < 1e-6);
    }

    #[test]
    fn halfway_is_undefined_for_opposite_vectors() {
        assert_eq!(halfway(Vec3::X, -Vec3::X), None);
        let h = halfway(Vec3::X, Vec3::Y).expect("not opposite");
        assert!((h - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
    }
}
