//! Impact (impulse repetition) frequency from the signal alone: a comb
//! search over the whitened envelope spectrum picks the fundamental on a
//! grid, then each harmonic's interpolated line refines it by weighted
//! least squares, f = Σ w_k k f_k / Σ w_k k² with w_k = A_k² (harmonic k's
//! frequency error falls with its amplitude, and k·f spreads the error
//! over k).
//!
//! Why whitened and logarithmic: an envelope spectrum falls with frequency
//! and holds isolated strong lines (beats of shaft orders and engine tones);
//! a plain sum of amplitudes at k·f is won by whichever comb starts lowest
//! or hits one strong line. Dividing by the local median (the envelope
//! background) and summing ln(ratio) rewards a comb whose every harmonic
//! stands out, which is what a train of impacts gives.

use super::band_choice::median;
use super::error::{Result, check_count, check_positive};
use super::spectrum::{FrequencyBand, Peak, Spectrum};

/// Floor of a whitened amplitude before its logarithm: one empty bin must
/// not veto a comb (ln 1e-3 = -6.9, the weight of a few missing lines).
const WHITENED_FLOOR: f64 = 1e-3;

/// Share of the best comb score a sub-multiple f/2 or f/3 must reach to be
/// taken instead (measured on the default dataset: 0.9 turned the one
/// doubled estimate of 208 rub rows into the right one and made no new
/// error; 0.75 made 8 estimates fall to N·f1/2).
const SUBMULTIPLE_SHARE: f64 = 0.9;

/// Estimated impact frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactEstimate {
    /// Refined fundamental (Hz).
    pub frequency_hz: f64,
    /// Σ ln(amplitude / local median) at k · f of the chosen grid point (1).
    pub comb_score: f64,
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
/// left out. The spectrum is whitened by its running median over ± a
/// quarter of the search's lowest frequency (wide enough for a robust
/// background, narrow enough never to hold two comb lines).
pub fn impact_frequency(
    envelope: &Spectrum,
    search: &FrequencyBand,
    harmonics: usize,
) -> Result<ImpactEstimate> {
    check_count("harmonics", harmonics, 1)?;
    check_positive("impact search low_hz", search.low_hz)?;
    let df = envelope.resolution_hz();
    let amplitudes = envelope.amplitudes();
    let top = (amplitudes.len() - 1) as f64 * df;
    let whitened = whiten(amplitudes, ((0.25 * search.low_hz / df) as usize).max(3));
    let score = |f: f64| -> f64 {
        (1..=harmonics)
            .map(|k| k as f64 * f / df)
            .take_while(|&x| x < (whitened.len() - 1) as f64)
            .map(|x| {
                let j = x as usize;
                let t = x - j as f64;
                (whitened[j] * (1.0 - t) + whitened[j + 1] * t)
                    .max(WHITENED_FLOOR)
                    .ln()
            })
            .sum()
    };
    // Grid fine enough that the k-th harmonic lands within half a bin.
    let step = df / harmonics as f64;
    let best_on = |low: f64, high: f64| -> (f64, f64) {
        let points = ((high - low) / step).floor() as usize + 1;
        (0..points)
            .map(|i| low + i as f64 * step)
            .map(|f| (f, score(f)))
            .fold(
                (low, f64::NEG_INFINITY),
                |b, c| if c.1 > b.1 { c } else { b },
            )
    };
    let (mut best_f, best_score) = best_on(search.low_hz, search.high_hz);
    // A comb at f also scores at 2f and 3f when its higher lines stand out
    // more (a wide band's low envelope lines sit among dense shaft-order
    // beats): the lowest sub-multiple that keeps SUBMULTIPLE_SHARE of the
    // score is the repetition rate.
    if best_score > 0.0 {
        let top_f = best_f;
        for m in [2.0, 3.0] {
            let g = top_f / m;
            if g - df >= search.low_hz {
                let (f, s) = best_on(g - df, g + df);
                if s >= SUBMULTIPLE_SHARE * best_score {
                    best_f = f;
                }
            }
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
        comb_score: score(best_f),
    })
}

/// `amplitudes` divided by their running median over ± `half_width` bins
/// (clipped at the ends); 1 where that median is 0 (no evidence either
/// way). The median is taken every half_width / 4 bins and interpolated
/// linearly between: the background varies slowly, and this costs a few
/// hundred sorts of a window instead of one per bin.
fn whiten(amplitudes: &[f64], half_width: usize) -> Vec<f64> {
    let n = amplitudes.len();
    let stride = (half_width / 4).max(1);
    let mut scratch = Vec::with_capacity(2 * half_width + 1);
    let knots: Vec<f64> = (0..n)
        .step_by(stride)
        .map(|c| {
            scratch.clear();
            scratch.extend_from_slice(
                &amplitudes[c.saturating_sub(half_width)..(c + half_width + 1).min(n)],
            );
            median(&mut scratch)
        })
        .collect();
    (0..n)
        .map(|j| {
            let (i, t) = (j / stride, (j % stride) as f64 / stride as f64);
            let m = match knots.get(i + 1) {
                Some(&next) => knots[i] + t * (next - knots[i]),
                None => knots[i],
            };
            if m > 0.0 { amplitudes[j] / m } else { 1.0 }
        })
        .collect()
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
