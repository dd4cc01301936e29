//! Octave-band condition indicators: for each nominal octave band of
//! IEC 61260 (centres 63 Hz … 8 kHz, edges at centre · 2^(±1/2)), the
//! band's mean square, its spectral kurtosis and a burst ratio.
//!
//! Why per band: a casing signal's power sits in its lowest kilohertz
//! (shaft orders, engine tones, aerodynamic noise), so whole-record RMS and
//! kurtosis are blind to a few light impacts; in the octaves above, where
//! the impacts ring the casing and the background is weaker, the same
//! impacts raise the kurtosis (impulsive) and the burst ratio (they come
//! in one stretch of the record, as an intermittent rub does). The
//! kurtogram's single most impulsive band, by contrast, is often won by
//! tone beats in a low, narrow band.

use super::band_choice::median;
use super::filter_bank::FilterBank;
use super::spectrum::FrequencyBand;

/// Nominal octave-band centres (Hz), IEC 61260.
pub const OCTAVE_CENTRES_HZ: [f64; 8] = [63.0, 125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0];

/// Shortest frame of the burst ratio (s): a blade-passing impact and its
/// ring-down (≈ 1–5 ms here) fit in one frame.
const MIN_FRAME_S: f64 = 0.01;
/// Independent envelope samples per frame (≈ bandwidth × frame length):
/// fewer and the frame energies of a stationary band scatter so much that
/// their maximum over median says nothing.
const SAMPLES_PER_FRAME: f64 = 16.0;

/// The indicators of one band; NaN where the band lies above the usable
/// top frequency or the record holds fewer than 4 frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandIndicators {
    /// Mean square of the band-passed record (signal unit²).
    pub power: f64,
    /// Spectral kurtosis E|z|⁴ / (E|z|²)² − 2 of the band's analytic
    /// signal z (1; 0 for Gaussian noise, > 0 for impulsive content).
    pub kurtosis: f64,
    /// ln(max / median) of the band's energy in consecutive frames of
    /// max(10 ms, 16 / bandwidth) (1; near 0 for a stationary band).
    pub burst: f64,
}

/// The octave band of nominal centre `centre_hz`, its upper edge cut at
/// `top_hz`; `None` if nothing of it lies below `top_hz`.
pub fn octave_band(centre_hz: f64, top_hz: f64) -> Option<FrequencyBand> {
    let low_hz = centre_hz / std::f64::consts::SQRT_2;
    let high_hz = (centre_hz * std::f64::consts::SQRT_2).min(top_hz);
    (high_hz > low_hz).then_some(FrequencyBand { low_hz, high_hz })
}

/// The indicators of `band` of the record in `bank`.
///
/// ```
/// use rubsim::features::filter_bank::FilterBank;
/// use rubsim::features::octave_bands::{band_indicators, octave_band};
/// use rubsim::features::synthetic::add_white_noise;
/// // Unit white noise: its 2 kHz octave holds 1414 Hz of the 5 kHz
/// // Nyquist band, is Gaussian (kurtosis 0) and stationary (no burst).
/// let fs = 10_000.0;
/// let mut noise = vec![0.0; 20_000];
/// add_white_noise(&mut noise, 1.0, 1);
/// let bank = FilterBank::new(&noise, fs).unwrap();
/// let b = band_indicators(&bank, &octave_band(2000.0, 0.5 * fs).unwrap());
/// assert!((b.power / (1414.2 / 5000.0) - 1.0).abs() < 0.05);
/// assert!(b.kurtosis.abs() < 0.15 && b.burst < 0.8);
/// ```
pub fn band_indicators(bank: &FilterBank, band: &FrequencyBand) -> BandIndicators {
    let (envelope, rate) = bank.envelope(band, 0.0);
    let frame = (rate * MIN_FRAME_S.max(SAMPLES_PER_FRAME / band.width_hz())).round() as usize;
    let frame = frame.max(1);
    let n = envelope.len() as f64;
    let m2 = envelope.iter().map(|e| e * e).sum::<f64>() / n;
    let m4 = envelope.iter().map(|e| e.powi(4)).sum::<f64>() / n;
    let mut energies: Vec<f64> = envelope
        .chunks_exact(frame)
        .map(|c| c.iter().map(|e| e * e).sum::<f64>())
        .collect();
    let burst = if energies.len() >= 4 {
        let peak = energies.iter().copied().fold(0.0, f64::max);
        (peak / median(&mut energies)).ln()
    } else {
        f64::NAN
    };
    BandIndicators {
        // |x_a|² = x² + H(x)²: twice the band signal's mean square.
        power: 0.5 * m2,
        kurtosis: m4 / (m2 * m2) - 2.0,
        burst,
    }
}

/// The indicators of every octave band of [`OCTAVE_CENTRES_HZ`], bands
/// above `top_hz` all NaN.
pub fn octave_indicators(bank: &FilterBank, top_hz: f64) -> Vec<(f64, BandIndicators)> {
    OCTAVE_CENTRES_HZ
        .iter()
        .map(|&c| {
            let b = octave_band(c, top_hz).map_or(
                BandIndicators {
                    power: f64::NAN,
                    kurtosis: f64::NAN,
                    burst: f64::NAN,
                },
                |band| band_indicators(bank, &band),
            );
            (c, b)
        })
        .collect()
}
