//! Statistics of a run of timed frames (what `bench` and `chart` report), not GPU code.

/// Milliseconds per frame over a run of frames.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Frames measured.
    pub frames: usize,
    /// Mean.
    pub mean_ms: f64,
    /// Median.
    pub median_ms: f64,
    /// 95th percentile.
    pub p95_ms: f64,
}

impl Timing {
    /// Statistics of `samples` (milliseconds).
    #[must_use]
    pub fn from_samples(mut samples: Vec<f64>) -> Self {
        samples.sort_by(f64::total_cmp);
        let n = samples.len().max(1);
        let at = |q: f64| {
            samples
                .get(((n - 1) as f64 * q).round() as usize)
                .copied()
                .unwrap_or(0.0)
        };
        Self {
            frames: samples.len(),
            mean_ms: samples.iter().sum::<f64>() / n as f64,
            median_ms: at(0.5),
            p95_ms: at(0.95),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Timing;

    #[test]
    fn median_and_p95_are_the_nearest_ranked_samples() {
        let samples: Vec<f64> = (1..=20).rev().map(f64::from).collect();
        let t = Timing::from_samples(samples);
        // Sorted 1..=20: the median rank round(19 · 0.5) = 10 holds 11, the p95 rank 18 holds 19.
        assert_eq!((t.frames, t.mean_ms, t.median_ms, t.p95_ms), (20, 10.5, 11.0, 19.0));
        assert_eq!(Timing::from_samples(Vec::new()).frames, 0, "no samples, no panic");
    }
}
