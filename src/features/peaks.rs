//! The strongest spectral lines of a record: local maxima of the amplitude
//! spectrum, refined to sub-bin frequency and amplitude by the window's
//! own response (see [`Spectrum::peak`]).

use serde::Serialize;

use super::error::Result;
use super::spectrum::{FrequencyBand, Spectrum};

/// One spectral line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Line {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Amplitude (signal unit, peak).
    pub amplitude: f64,
}

/// The `count` largest local maxima between `low_hz` and `high_hz`
/// (Hz), largest first. A local maximum is a bin above both neighbours.
pub fn strongest_lines(
    spectrum: &Spectrum,
    sample_rate_hz: f64,
    low_hz: f64,
    high_hz: f64,
    count: usize,
) -> Result<Vec<Line>> {
    let band = FrequencyBand::new("peak search", low_hz, high_hz, sample_rate_hz)?;
    let a = spectrum.amplitudes();
    let df = spectrum.resolution_hz();
    let bins = spectrum.bins(&band);
    let mut maxima: Vec<usize> = bins
        .filter(|&k| k > 0 && k + 1 < a.len() && a[k] > a[k - 1] && a[k] >= a[k + 1])
        .collect();
    maxima.sort_by(|&p, &q| a[q].total_cmp(&a[p]));
    maxima.truncate(count);
    maxima
        .into_iter()
        .map(|k| {
            let f = k as f64 * df;
            let around = FrequencyBand::new(
                "line",
                (f - 1.5 * df).max(0.0),
                f + 1.5 * df,
                sample_rate_hz,
            )?;
            let p = spectrum.peak(&around);
            Ok(Line {
                frequency_hz: p.frequency_hz,
                amplitude: p.amplitude,
            })
        })
        .collect()
}
