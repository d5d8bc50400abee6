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

/// The glyphs of `text` at `scaled`, each with its pen offset from the start (kerned), and the
/// width of the whole line.
fn lay_out<F: ab_glyph::Font>(scaled: &ab_glyph::PxScaleFont<F>, text: &str) -> (Vec<(ab_glyph::GlyphId, f32)>, f32) {
    use ab_glyph::ScaleFont as _;
    let mut caret = 0.0;
    let mut previous = None;
    let glyphs = text
        .chars()
        .map(|c| {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                caret += scaled.kern(p, id);
            }
            let at = caret;
            caret += scaled.h_advance(id);
            previous = Some(id);
            (id, at)
        })
        .collect();
    (glyphs, caret)
}

/// Width in pixels of `text` at `px` pixels per em.
#[must_use]
pub fn text_width(text: &str, px: f32) -> f32 {
    use ab_glyph::Font as _;
    lay_out(&caption_font().as_scaled(px), text).1
}

/// Draws `text` with its top-left corner at (x, y), `px` pixels per em, blending `color` in
/// by the glyphs' coverage (kerned and antialiased by ab_glyph).
pub fn draw_text(image: &mut image::RgbImage, text: &str, (x, y): (f32, f32), px: f32, color: [u8; 3]) {
    use ab_glyph::{Font as _, ScaleFont as _};
    let font = caption_font();
    let scaled = font.as_scaled(px);
    for (id, offset) in lay_out(&scaled, text).0 {
        let glyph = id.with_scale_and_position(px, ab_glyph::point(x + offset, y + scaled.ascent()));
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

#[cfg(test)]
mod tests {
    use super::{draw_text, text_width};

    /// The columns that `draw_text` inks, as (first, last).
    fn inked_columns(text: &str, px: f32) -> (u32, u32) {
        let mut image = image::RgbImage::from_pixel(400, 40, image::Rgb([255, 255, 255]));
        draw_text(&mut image, text, (10.0, 5.0), px, [0, 0, 0]);
        let inked: Vec<u32> = (0..image.width())
            .filter(|&x| (0..image.height()).any(|y| image.get_pixel(x, y).0[0] < 200))
            .collect();
        (inked[0], *inked.last().expect("the text inks something"))
    }

    /// The drawn line ends where `text_width` says (less the last glyph's side bearing): both lay
    /// the glyphs out the same way.
    #[test]
    fn drawn_text_spans_its_measured_width() {
        for text in ["Phong α = 8", "AVA WAVE", "Blinn β = 32"] {
            let width = text_width(text, 20.0);
            let (first, last) = inked_columns(text, 20.0);
            assert!((10..=13).contains(&first), "{text}: starts at {first}");
            let end = 10.0 + width;
            // The last glyph's right side bearing leaves up to a few pixels uninked.
            assert!(
                (end - 4.0..=end + 1.0).contains(&(last as f32)),
                "{text}: ink ends at {last}, the measured width at {end}"
            );
        }
    }

    /// Widths add up glyph by glyph, and grow with the size.
    #[test]
    fn width_scales_with_size() {
        let (small, large) = (text_width("Gouraud", 10.0), text_width("Gouraud", 20.0));
        assert!((large - 2.0 * small).abs() < 1e-3, "{small} at 10 px, {large} at 20 px");
        assert_eq!(text_width("", 20.0), 0.0);
    }
}
