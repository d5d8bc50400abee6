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

#[cfg(test)]
mod tests {
    use super::*;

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
}
