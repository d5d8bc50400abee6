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
