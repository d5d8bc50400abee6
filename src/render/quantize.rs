//! Quantization of colours to the 8 bits a picture stores.

use glam::Vec3;

/// Converts a colour in [0, 1] to 8 bits, rounding to nearest (no gamma curve).
#[must_use]
pub fn to_rgba8(color: Vec3) -> [u8; 4] {
    let c = crate::shading::clamp_color(color) * 255.0;
    [c.x.round() as u8, c.y.round() as u8, c.z.round() as u8, 255]
}
