//! Envelope (demodulation) analysis: band-pass → Hilbert envelope → mean
//! removal → window → amplitude spectrum. Impacts that excite a resonance
//! show their repetition rate as lines of the envelope spectrum.

use super::error::Result;
use super::filter_bank::FilterBank;
use super::spectrum::{FrequencyBand, Spectrum};
use super::window::Window;

/// Amplitude spectrum (signal unit) of the mean-removed envelope of the
/// record in `bank`, band-passed to `band`, up to at least
/// `max_frequency_hz` (the envelope is computed at the lowest rate that
/// holds it: see [`FilterBank::envelope`]).
pub fn envelope_spectrum(
    bank: &FilterBank,
    band: &FrequencyBand,
    window: Window,
    max_frequency_hz: f64,
) -> Result<Spectrum> {
    let (mut envelope, sample_rate_hz) = bank.envelope(band, max_frequency_hz);
    let mean = envelope.iter().sum::<f64>() / envelope.len() as f64;
    for e in &mut envelope {
        *e -= mean;
    }
    Spectrum::new(&envelope, sample_rate_hz, window)
}
