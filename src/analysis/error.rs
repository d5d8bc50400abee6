//! The error of a render against its ground truth, in units of one 8-bit step (1/255).

use crate::render::cpu::FrameBuffer;

/// Error figures of one render.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct ErrorStats {
    /// Root mean square difference per channel over interior object pixels.
    pub rmse: f64,
    /// Largest difference in any channel over interior object pixels.
    pub max: u8,
    /// RMSE over silhouette pixels.
    pub silhouette_rmse: f64,
    /// Largest difference over silhouette pixels.
    pub silhouette_max: u8,
    /// Largest difference, over objects, between the brightest pixel of the truth and of the render.
    pub peak: f64,
    /// Interior object pixels measured.
    pub pixels: usize,
    /// Silhouette pixels measured.
    pub silhouette_pixels: usize,
}

/// Largest depth difference (normalized device depth) between neighbours on one surface, at
/// the sizes the error figures are measured at (a smaller step takes smooth grazing parts of
/// the teapot for edges there).
pub const DEPTH_STEP: f32 = 0.01;

/// Whether pixel (x, y) of `frame` is on a silhouette, where visibility rather than shading
/// decides the colour: its 3×3 neighbourhood holds more than one object id (background
/// included) or a depth step of more than `depth_step` (a part of an object in front of
/// another, such as the handle over the body; the error figures use [`DEPTH_STEP`]). The one
/// rule the error figures and the GPU-against-CPU tests use.
#[must_use]
pub fn on_silhouette(frame: &FrameBuffer, x: u32, y: u32, depth_step: f32) -> bool {
    let (w, h) = (i64::from(frame.width), i64::from(frame.height));
    let at = |x: i64, y: i64| (y * w + x) as usize;
    let here = at(x.into(), y.into());
    let (id, depth) = (frame.objects[here], frame.depth[here]);
    (-1..=1).any(|dy| {
        (-1..=1).any(|dx| {
            let (nx, ny) = (i64::from(x) + dx, i64::from(y) + dy);
            nx < 0
                || ny < 0
                || nx >= w
                || ny >= h
                || frame.objects[at(nx, ny)] != id
                || (frame.depth[at(nx, ny)] - depth).abs() > depth_step
        })
    })
}

/// [`on_silhouette`] in the truth, or where the render shows another object than the truth.
fn is_silhouette(truth: &FrameBuffer, test: &FrameBuffer, x: u32, y: u32) -> bool {
    let here = (y * truth.width + x) as usize;
    test.objects[here] != truth.objects[here] || on_silhouette(truth, x, y, DEPTH_STEP)
}

fn brightness(p: [u8; 4]) -> f64 {
    (f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2])) / 3.0
}

/// Measures `test` against `truth` (same size).
#[must_use]
pub fn measure(test: &FrameBuffer, truth: &FrameBuffer) -> ErrorStats {
    let mut stats = ErrorStats::default();
    let (mut sum, mut silhouette_sum) = (0.0f64, 0.0f64);
    let mut peaks: std::collections::HashMap<u32, (f64, f64)> = std::collections::HashMap::new();
    for y in 0..truth.height {
        for x in 0..truth.width {
            let i = (y * truth.width + x) as usize;
            let id = truth.objects[i];
            let (a, b) = (test.pixels[i], truth.pixels[i]);
            if id != FrameBuffer::BACKGROUND {
                let peak = peaks.entry(id).or_default();
                peak.1 = peak.1.max(brightness(b));
            }
            if test.objects[i] != FrameBuffer::BACKGROUND {
                let peak = peaks.entry(test.objects[i]).or_default();
                peak.0 = peak.0.max(brightness(a));
            }
            if id == FrameBuffer::BACKGROUND && test.objects[i] == FrameBuffer::BACKGROUND {
                continue;
            }
            let d = [0, 1, 2].map(|k| a[k].abs_diff(b[k]));
            let squares: f64 = d.iter().map(|&e| f64::from(e) * f64::from(e)).sum();
            let worst = d.into_iter().max().unwrap_or(0);
            if is_silhouette(truth, test, x, y) {
                silhouette_sum += squares;
                stats.silhouette_pixels += 1;
                stats.silhouette_max = stats.silhouette_max.max(worst);
            } else {
                sum += squares;
                stats.pixels += 1;
                stats.max = stats.max.max(worst);
            }
        }
    }
    stats.rmse = (sum / (3 * stats.pixels.max(1)) as f64).sqrt();
    stats.silhouette_rmse = (silhouette_sum / (3 * stats.silhouette_pixels.max(1)) as f64).sqrt();
    stats.peak = peaks
        .values()
        .map(|(test, truth)| (test - truth).abs())
        .fold(0.0, f64::max);
    stats
}

/// Per pixel, the largest difference over R, G and B between two RGBA8 pictures of one size,
/// in 8-bit steps (|A − B| as the A/B view's heat map shows it); `None` when the sizes differ.
#[must_use]
pub fn difference_steps(a: &[u8], b: &[u8]) -> Option<Vec<u8>> {
    (a.len() == b.len() && a.len() % 4 == 0).then(|| {
        a.chunks_exact(4)
            .zip(b.chunks_exact(4))
            .map(|(p, q)| (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap_or(0))
            .collect()
    })
}

/// How far apart two pictures are over their objects, in 8-bit steps of the largest channel
/// difference per pixel: the RMS and the largest, over the pixels where either picture is
/// not the background colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DifferenceScore {
    /// √(mean of the squared steps).
    pub rms: f64,
    /// The largest step.
    pub max: u8,
    /// How many pixels were counted.
    pub pixels: usize,
}

/// The [`DifferenceScore`] of two RGBA8 pictures of one size whose backgrounds are
/// `backgrounds` (RGB, A's then B's); `None` when the sizes differ or neither shows an object.
#[must_use]
pub fn difference_score(a: &[u8], b: &[u8], backgrounds: [[u8; 3]; 2]) -> Option<DifferenceScore> {
    if a.len() != b.len() || a.len() % 4 != 0 {
        return None;
    }
    let (mut sum, mut max, mut pixels) = (0.0f64, 0u8, 0usize);
    for (p, q) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        if p[..3] == backgrounds[0] && q[..3] == backgrounds[1] {
            continue;
        }
        let step = (0..3).map(|k| p[k].abs_diff(q[k])).max().unwrap_or(0);
        sum += f64::from(step).powi(2);
        max = max.max(step);
        pixels += 1;
    }
    (pixels > 0).then(|| DifferenceScore {
        rms: (sum / pixels as f64).sqrt(),
        max,
        pixels,
    })
}

/// The heat map's bins: the smallest difference in 8-bit steps each starts at, and its colour
/// (the A/B view's |A − B| and `bench --error-map` draw with these).
pub const HEAT_BINS: [(u8, [u8; 3]); 7] = [
    (0, [0, 0, 0]),
    (1, [40, 40, 170]),
    (2, [30, 150, 210]),
    (4, [50, 200, 60]),
    (8, [230, 200, 40]),
    (16, [240, 100, 30]),
    (32, [255, 255, 255]),
];

/// The heat map's colour for a difference of `steps`.
#[must_use]
pub fn heat_color(steps: u8) -> [u8; 3] {
    HEAT_BINS
        .iter()
        .rev()
        .find(|(from, _)| steps >= *from)
        .map_or([0; 3], |&(_, c)| c)
}

/// The label of heat bin `k`: "1", "2-3", …, "32+".
#[must_use]
pub fn heat_label(k: usize) -> String {
    let from = HEAT_BINS[k].0;
    match HEAT_BINS.get(k + 1) {
        Some(&(next, _)) if next == from + 1 => format!("{from}"),
        Some(&(next, _)) => format!("{from}-{}", next - 1),
        None => format!("{from}+"),
    }
}

/// Brightness of the outline pixels' heat in [`error_map`], against the interior's full colour.
const OUTLINE_DIMMING: f32 = 0.4;
/// [`error_map`]'s colour for an object pixel without difference, so the objects show.
const NO_DIFFERENCE: [u8; 3] = [48, 48, 48];
/// Height of one row of [`error_map`]'s legend below the picture, in pixels.
const LEGEND_ROW: u32 = 22;
/// Text size of the legend, in pixels per em.
const LEGEND_PX: f32 = 13.0;

/// [`error_map`]'s colour for a difference of `steps`: the heat map's, but grey for none.
fn map_color(steps: u8) -> [u8; 3] {
    if steps == 0 { NO_DIFFERENCE } else { heat_color(steps) }
}

/// Where `test` differs from `truth` (same size), for the eye: each pixel's largest channel
/// difference in the heat map's colours ([`heat_color`]; grey for none), at full brightness
/// inside the objects and dimmed on the outline (where [`measure`] counts it apart), black
/// where both show the background; the bins' legend below, in as many rows as the width asks.
#[must_use]
pub fn error_map(test: &FrameBuffer, truth: &FrameBuffer) -> image::RgbImage {
    let (w, h) = (truth.width, truth.height);
    let legend = legend_layout(w);
    let rows = legend.last().map_or(0, |item| item.1 + 1);
    let mut map = image::RgbImage::new(w, h + rows * LEGEND_ROW);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            if truth.objects[i] == FrameBuffer::BACKGROUND && test.objects[i] == FrameBuffer::BACKGROUND {
                continue;
            }
            let (a, b) = (test.pixels[i], truth.pixels[i]);
            let steps = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
            let dim = if is_silhouette(truth, test, x, y) {
                OUTLINE_DIMMING
            } else {
                1.0
            };
            let color = map_color(steps).map(|c| (f32::from(c) * dim).round() as u8);
            map.put_pixel(x, y, image::Rgb(color));
        }
    }
    for (item, row, x) in legend {
        draw_legend_item(&mut map, item, (x, h + row * LEGEND_ROW));
    }
    map
}

/// The legend's items: the heading (`None`) then each heat bin, with the row and column each
/// starts at, wrapped within `width`.
fn legend_layout(width: u32) -> Vec<(Option<usize>, u32, f32)> {
    let item_width = |item: Option<usize>| match item {
        None => super::font::text_width(LEGEND_HEADING, LEGEND_PX) + 10.0,
        Some(k) => 15.0 + super::font::text_width(&heat_label(k), LEGEND_PX) + 8.0,
    };
    let (mut row, mut x) = (0, 4.0);
    let items = std::iter::once(None).chain((0..HEAT_BINS.len()).map(Some));
    items
        .map(|item| {
            if x > 4.0 && x + item_width(item) > width as f32 {
                (row, x) = (row + 1, 4.0);
            }
            let at = (item, row, x);
            x += item_width(item);
            at
        })
        .collect()
}

/// The legend's heading.
const LEGEND_HEADING: &str = "steps (1/255); dim: outline";

/// One legend item with its top-left corner at `at`: the heading, or heat bin k's swatch
/// (grey rim) and label.
fn draw_legend_item(map: &mut image::RgbImage, item: Option<usize>, (x, top): (f32, u32)) {
    use super::font::draw_text;
    let text_at = |dx: f32| (x + dx, top as f32 + 3.0);
    let Some(k) = item else {
        draw_text(map, LEGEND_HEADING, text_at(0.0), LEGEND_PX, [220, 220, 220]);
        return;
    };
    for dy in 5..17 {
        for dx in 0..12 {
            let (px, py) = (x as u32 + dx, top + dy);
            let rim = dx == 0 || dy == 5 || dx == 11 || dy == 16;
            if px < map.width() && py < map.height() {
                map.put_pixel(
                    px,
                    py,
                    image::Rgb(if rim { [128; 3] } else { map_color(HEAT_BINS[k].0) }),
                );
            }
        }
    }
    draw_text(map, &heat_label(k), text_at(15.0), LEGEND_PX, [220, 220, 220]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `w` × `h` frame of one object (index 0) at depth 0.5 with every pixel `color`.
    fn flat_frame(w: u32, h: u32, color: [u8; 4]) -> FrameBuffer {
        let n = (w * h) as usize;
        FrameBuffer {
            width: w,
            height: h,
            pixels: vec![color; n],
            objects: vec![0; n],
            depth: vec![0.5; n],
        }
    }

    #[test]
    fn error_map_shows_interior_differences_in_full_and_outline_ones_dimmed() {
        let truth = flat_frame(8, 8, [100, 100, 100, 255]);
        let mut test = truth.clone();
        test.pixels[4 * 8 + 4] = [120, 100, 100, 255];
        test.pixels[0] = [100, 105, 100, 255];
        let map = error_map(&test, &truth);
        assert_eq!(map.dimensions().0, 8);
        assert_eq!(
            map.get_pixel(4, 4).0,
            [240, 100, 30],
            "20 steps inside: the 16-31 bin, in full"
        );
        assert_eq!(
            map.get_pixel(0, 0).0,
            [20, 80, 24],
            "5 steps in the 4-7 bin, dimmed: a corner pixel is on the frame's edge, so on the outline"
        );
        assert_eq!(map.get_pixel(3, 4).0, NO_DIFFERENCE, "no difference inside: grey");
        let mut background = truth.clone();
        background.objects.fill(FrameBuffer::BACKGROUND);
        let empty = error_map(&background, &background);
        assert!(
            (0..8).all(|y| (0..8).all(|x| empty.get_pixel(x, y).0 == [0, 0, 0])),
            "background: black"
        );
    }

    #[test]
    fn error_map_legend_wraps_to_the_width_and_keeps_every_bin() {
        let (narrow, wide) = (legend_layout(120), legend_layout(2000));
        assert_eq!(wide.last().map(|item| item.1), Some(0), "one row where it fits");
        assert!(narrow.last().is_some_and(|item| item.1 >= 2), "{narrow:?}");
        for layout in [&narrow, &wide] {
            assert_eq!(layout.len(), HEAT_BINS.len() + 1);
        }
        let frame = flat_frame(120, 10, [0, 0, 0, 255]);
        let rows = narrow.last().map_or(0, |item| item.1 + 1);
        assert_eq!(error_map(&frame, &frame).height(), 10 + rows * LEGEND_ROW);
    }

    #[test]
    fn heat_bins_label_their_ranges() {
        let labels: Vec<String> = (0..HEAT_BINS.len()).map(heat_label).collect();
        assert_eq!(labels, ["0", "1", "2-3", "4-7", "8-15", "16-31", "32+"]);
        assert_eq!(heat_color(0), [0, 0, 0]);
        assert_eq!(heat_color(3), [30, 150, 210]);
        assert_eq!(heat_color(255), [255, 255, 255]);
    }

    #[test]
    fn difference_steps_take_the_largest_channel_per_pixel() {
        let a = [10, 20, 30, 255, 0, 0, 0, 255];
        let b = [13, 12, 30, 0, 0, 0, 1, 255];
        assert_eq!(
            difference_steps(&a, &b),
            Some(vec![8, 1]),
            "|20 − 12| = 8; alpha is ignored"
        );
        assert_eq!(difference_steps(&a, &b[..4]), None);
    }

    #[test]
    fn the_score_counts_only_pixels_where_an_object_is() {
        let bg = [5, 5, 5];
        // Background in both (left out), an object in A only (3 steps), in both (4 steps).
        let a = [5, 5, 5, 255, 8, 5, 5, 255, 100, 100, 100, 255];
        let b = [5, 5, 5, 255, 5, 5, 5, 255, 100, 96, 100, 255];
        let score = difference_score(&a, &b, [bg, bg]).expect("two object pixels");
        assert_eq!((score.pixels, score.max), (2, 4));
        assert!(
            (score.rms - (12.5f64).sqrt()).abs() < 1e-12,
            "√((9 + 16)/2): {}",
            score.rms
        );
        assert_eq!(difference_score(&a[..4], &b[..4], [bg, bg]), None, "only background");
        assert_eq!(difference_score(&a, &b[..4], [bg, bg]), None, "sizes differ");
        // B with a background of its own: each picture's background is its own.
        let b_dark = [0, 0, 0, 255, 0, 0, 0, 255, 100, 96, 100, 255];
        let score = difference_score(&a, &b_dark, [bg, [0, 0, 0]]).expect("object pixels");
        assert_eq!(score.pixels, 2, "the backgrounds' pixel is left out");
    }
}
