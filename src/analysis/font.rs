//! The font for captions and chart labels: Ubuntu Light, shipped by `epaint_default_fonts`
//! (the font egui itself draws with), registered with plotters once.

use std::sync::Once;

/// The family name to ask plotters for.
pub const FAMILY: &str = "sans-serif";

/// Registers the font with plotters (idempotent).
pub fn ensure_registered() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(
            FAMILY,
            plotters::style::FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        )
        .ok();
    });
}

/// The font for captions drawn straight onto images.
fn caption_font() -> ab_glyph::FontRef<'static> {
    ab_glyph::FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).expect("the font egui ships parses")
}

/// Width in pixels of `text` at `px` pixels per em.
#[must_use]
pub fn text_width(text: &str, px: f32) -> f32 {
    use ab_glyph::{Font as _, ScaleFont as _};
    let font = caption_font();
    let scaled = font.as_scaled(px);
    let mut width = 0.0;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            width += scaled.kern(p, id);
        }
        width += scaled.h_advance(id);
        previous = Some(id);
    }
    width
}

/// Draws `text` with its top-left corner at (x, y), `px` pixels per em, blending `color` in
/// by the glyphs' coverage (kerned and antialiased by ab_glyph).
pub fn draw_text(image: &mut image::RgbImage, text: &str, (x, y): (f32, f32), px: f32, color: [u8; 3]) {
    use ab_glyph::{Font as _, ScaleFont as _};
    let font = caption_font();
    let scaled = font.as_scaled(px);
    let mut caret = x;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(px, ab_glyph::point(caret, y + scaled.ascent()));
        caret += scaled.h_advance(id);
        previous = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let (px_x, px_y) = (bounds.min.x as i64 + i64::from(gx), bounds.min.y as i64 + i64::from(gy));
            if px_x < 0 || px_y < 0 || px_x >= i64::from(image.width()) || px_y >= i64::from(image.height()) {
                return;
            }
            let pixel = image.get_pixel_mut(px_x as u32, px_y as u32);
            for (channel, &ink) in pixel.0.iter_mut().zip(&color) {
                let blended = f32::from(*channel) * (1.0 - coverage) + f32::from(ink) * coverage;
                *channel = blended.round() as u8;
            }
        });
    }
}
