//! The envelope band chosen by how far the expected impact lines stand out
//! of the envelope spectrum, rather than by spectral kurtosis alone.
//!
//! Why: with the engine's tones and broadband background in the signal, the
//! fast kurtogram's most impulsive band is often a 0–800 Hz band of shaft
//! and tone beats, or a narrow band between tones; on a 100-recording
//! default dataset its band gave the impact line within 1 % of N·f1 on 14
//! of 208 rub rows (docs/features.md). Rub impacts repeat at N·f1 (N
//! blades of the inner rotor meeting the casing), so the band in which
//! their envelope lines k·N·f1 stand highest above the local envelope
//! background is the one that carries them, whatever the speed, κ, dent
//! count or contact stiffness; with the whitened comb search of
//! [`super::impact`] that band gave 198 of 208.

use super::envelope::envelope_spectrum;
use super::error::Result;
use super::filter_bank::FilterBank;
use super::kurtogram::tree_bands;
use super::spectrum::{FrequencyBand, Spectrum};
use super::window::Window;

/// Fewest harmonics a prominence is taken over: one line alone may be a
/// beat of two tones; a comb of lines at f0, 2 f0 is what impacts give.
const MIN_HARMONICS: usize = 2;

/// Half-width (bins) of the window in which a line's amplitude is sought
/// around k·f0: the line itself spreads over ± 1 bin (Hann), and a speed
/// read as the mean of a 10 Hz series may be off by a fraction of a bin.
const LINE_HALF_WIDTH_BINS: usize = 2;

/// The chosen band and how far its lines stand out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProminentBand {
    pub band: FrequencyBand,
    /// [`line_prominence`] of the band's envelope spectrum (1: natural log).
    pub prominence: f64,
}

/// Prominence of the lines k·`f0_hz` (k = 1 ..= `harmonics`) of an envelope
/// spectrum whose band is `band_width_hz` wide: the mean over k of
/// ln(A_k / m_k), where A_k is the largest amplitude within ± 2 bins of
/// k·f0 and m_k the median amplitude over k·f0 ± f0/2 (the local envelope
/// background). Only harmonics with k·f0 + f0/2 inside the band width count
/// (an envelope holds no modulation faster than its band is wide); None
/// when fewer than two do. Noise gives about 0.9 (the largest of five
/// Rayleigh-distributed bins over their median); the rubs of the default
/// dataset 1.5 … 6.
pub fn line_prominence(
    envelope: &Spectrum,
    f0_hz: f64,
    harmonics: usize,
    band_width_hz: f64,
) -> Option<f64> {
    let a = envelope.amplitudes();
    let df = envelope.resolution_hz();
    let mut scratch = Vec::new();
    let ratios: Vec<f64> = (1..=harmonics)
        .map(|k| k as f64 * f0_hz)
        .take_while(|&f| {
            f + 0.5 * f0_hz <= band_width_hz && (f + 0.5 * f0_hz) / df < a.len() as f64
        })
        .map(|f| {
            let centre = (f / df).round() as usize;
            let line = a
                [centre.saturating_sub(LINE_HALF_WIDTH_BINS)..=centre + LINE_HALF_WIDTH_BINS]
                .iter()
                .fold(0.0, |m: f64, &v| m.max(v));
            let lo = ((f - 0.5 * f0_hz) / df).ceil() as usize;
            let hi = ((f + 0.5 * f0_hz) / df).floor() as usize;
            scratch.clear();
            scratch.extend_from_slice(&a[lo..=hi]);
            (line / median(&mut scratch)).ln()
        })
        .collect();
    (ratios.len() >= MIN_HARMONICS).then(|| ratios.iter().sum::<f64>() / ratios.len() as f64)
}

/// The band of the 1/3-binary tree (levels 0 ..= `max_level`, ending at or
/// below `top_hz`) whose envelope spectrum has the largest
/// [`line_prominence`] at `f0_hz`; None when no band is wide enough for two
/// harmonics (2.5 f0).
pub fn prominent_band(
    bank: &FilterBank,
    f0_hz: f64,
    harmonics: usize,
    max_level: u32,
    top_hz: f64,
    window: Window,
) -> Result<Option<ProminentBand>> {
    let df = bank.resolution_hz();
    let highest_hz = (harmonics as f64 + 0.5) * f0_hz + (LINE_HALF_WIDTH_BINS + 1) as f64 * df;
    let mut best: Option<ProminentBand> = None;
    for (bins, _) in tree_bands(bank.bin_count() - 1, max_level, top_hz / df) {
        let band = FrequencyBand {
            low_hz: bins.start as f64 * df,
            high_hz: bins.end as f64 * df,
        };
        if band.width_hz() < (MIN_HARMONICS as f64 + 0.5) * f0_hz {
            continue;
        }
        // Only lines within the band's width count, so the envelope needs
        // to reach no higher: its rate then follows the band, not the
        // harmonics (a quarter of the samples in a 1 kHz band).
        let reach_hz = highest_hz.min(band.width_hz() + (LINE_HALF_WIDTH_BINS + 1) as f64 * df);
        let envelope = envelope_spectrum(bank, &band, window, reach_hz)?;
        let Some(prominence) = line_prominence(&envelope, f0_hz, harmonics, band.width_hz()) else {
            continue;
        };
        // 0/0 (a band without content) says nothing.
        if prominence.is_nan() {
            continue;
        }
        if best.is_none_or(|b| prominence > b.prominence) {
            best = Some(ProminentBand { band, prominence });
        }
    }
    Ok(best)
}

/// Median of `values` (reordered); 0 for none.
pub(crate) fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mid = values.len() / 2;
    *values.select_nth_unstable_by(mid, f64::total_cmp).1
}
