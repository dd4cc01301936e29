//! Impact (impulse repetition) frequency from the signal alone: a harmonic
//! sum over the envelope spectrum picks the fundamental on a grid, then each
//! harmonic's interpolated line refines it by weighted least squares,
//! f = Σ w_k k f_k / Σ w_k k² with w_k = A_k² (harmonic k's frequency error
//! falls with its amplitude, and k·f spreads the error over k).

use super::error::{Result, check_count, check_positive};
use super::spectrum::{FrequencyBand, Peak, Spectrum};

/// Estimated impact frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactEstimate {
    /// Refined fundamental (Hz).
    pub frequency_hz: f64,
    /// Σ of envelope amplitudes at k · f on the best grid point (signal unit).
    pub harmonic_sum: f64,
}

/// A harmonic k · f of the impact frequency read from a spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicLine {
    pub order: usize,
    /// Interpolated line near k · f (Hz, signal unit).
    pub peak: Peak,
    /// Power (unit²) in k · f ± the half-width.
    pub band_power: f64,
}

/// Estimate the impact frequency in `search` from an envelope spectrum,
/// using `harmonics` (≥ 1) harmonics; those above the spectrum's top are
/// left out.
pub fn impact_frequency(
    envelope: &Spectrum,
    search: &FrequencyBand,
    harmonics: usize,
) -> Result<ImpactEstimate> {
    check_count("harmonics", harmonics, 1)?;
    let df = envelope.resolution_hz();
    let amplitudes = envelope.amplitudes();
    let top = (amplitudes.len() - 1) as f64 * df;
    check_positive("impact search low_hz", search.low_hz)?;
    // Grid fine enough that the k-th harmonic lands within half a bin.
    let step = df / harmonics as f64;
    let points = ((search.high_hz - search.low_hz) / step).floor() as usize + 1;
    let (mut best_f, mut best_sum) = (search.low_hz, f64::NEG_INFINITY);
    for i in 0..points {
        let f = search.low_hz + i as f64 * step;
        let sum: f64 = (1..=harmonics)
            .map(|k| k as f64 * f / df)
            .take_while(|&x| x < (amplitudes.len() - 1) as f64)
            .map(|x| {
                let j = x as usize;
                let t = x - j as f64;
                amplitudes[j] * (1.0 - t) + amplitudes[j + 1] * t
            })
            .sum();
        if sum > best_sum {
            (best_f, best_sum) = (f, sum);
        }
    }
    let (mut num, mut den) = (0.0, 0.0);
    for k in (1..=harmonics).take_while(|&k| (k as f64 * best_f + 2.0 * df) <= top) {
        let kf = k as f64 * best_f;
        let peak = envelope.peak(&FrequencyBand {
            low_hz: kf - 2.0 * df,
            high_hz: kf + 2.0 * df,
        });
        let w = peak.amplitude * peak.amplitude;
        num += w * k as f64 * peak.frequency_hz;
        den += w * (k * k) as f64;
    }
    let frequency_hz = if den > 0.0 { num / den } else { best_f };
    Ok(ImpactEstimate {
        frequency_hz,
        harmonic_sum: best_sum,
    })
}

/// Lines at k · `fundamental_hz`, k = 1 ..= `harmonics`, each the largest
/// within ± `half_width_hz`, with the band power there. Every band must lie
/// below the spectrum's Nyquist frequency.
pub fn harmonic_lines(
    spectrum: &Spectrum,
    fundamental_hz: f64,
    harmonics: usize,
    half_width_hz: f64,
) -> Result<Vec<HarmonicLine>> {
    check_count("harmonics", harmonics, 1)?;
    (1..=harmonics)
        .map(|order| {
            let band = FrequencyBand::centred(
                &format!("band around harmonic {order} of {fundamental_hz} Hz"),
                order as f64 * fundamental_hz,
                half_width_hz,
                spectrum.sample_rate_hz(),
            )?;
            Ok(HarmonicLine {
                order,
                peak: spectrum.peak(&band),
                band_power: spectrum.band_power(&band),
            })
        })
        .collect()
}
