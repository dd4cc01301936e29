//! Anti-aliasing low-pass decimator: a linear-phase FIR (Kaiser-windowed
//! sinc) followed by keeping every `factor`-th sample. General and
//! deterministic, so the simulator can reuse it for its own resampling.
//!
//! Design (Kaiser 1974, as in Oppenheim & Schafer §7.6): cutoff halfway
//! between the passband and stopband edges; the window's β and length from
//! the attenuation A (dB) and the transition width. The passband ripple and
//! the stopband gain are both about δ = 10^(−A/20) (±0.00027 dB and −90 dB
//! for A = 90). Taps are normalised to unit DC gain.
//!
//! Timing: the filter is applied centred (zero-phase) — its group delay of
//! (taps − 1)/2 input samples is compensated — so output sample k is the
//! filtered input at time k / fs_out = k · factor / fs_in exactly. Input
//! beyond the record is taken as zero: the first and last
//! [`Decimator::edge_outputs`] output samples see that truncation.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::sync::Mutex;

use super::error::{Result, require};
use crate::dot::dot;

/// Low-pass FIR plus integer down-sampling. Build with [`lowpass_decimator`].
#[derive(Debug, Clone, PartialEq)]
pub struct Decimator {
    factor: usize,
    input_rate_hz: f64,
    /// Odd number of symmetric taps; `[1.0]` for a pass-through.
    taps: Vec<f64>,
}

/// A decimator from `input_rate_hz` by `factor` (≥ 1) whose low-pass is flat
/// to `passband_hz` and attenuates by ≥ `attenuation_db` (20…150 dB) from
/// `stopband_hz` up (0 < passband < stopband ≤ fs_in/2, all Hz; at most
/// 16 385 taps: a narrower transition is an error). With
/// factor 1 and a stopband at or beyond fs_in/2 there is nothing to remove:
/// the decimator is an exact pass-through (no filtering).
pub fn lowpass_decimator(
    input_rate_hz: f64,
    factor: usize,
    passband_hz: f64,
    stopband_hz: f64,
    attenuation_db: f64,
) -> Result<Decimator> {
    let nyquist = 0.5 * input_rate_hz;
    require(
        input_rate_hz.is_finite() && input_rate_hz > 0.0,
        "fir.input_rate_hz",
        input_rate_hz,
        "finite and > 0 (Hz)",
    )?;
    require(factor >= 1, "fir.factor", factor as f64, "≥ 1")?;
    require(
        passband_hz > 0.0 && passband_hz < nyquist,
        "fir.passband_hz",
        passband_hz,
        "> 0 and < fs_in/2 (Hz)",
    )?;
    let pass_through = factor == 1 && stopband_hz >= nyquist;
    require(
        stopband_hz > passband_hz && (stopband_hz <= nyquist || pass_through),
        "fir.stopband_hz",
        stopband_hz,
        "> passband_hz and ≤ fs_in/2 (Hz); beyond fs_in/2 only with factor 1 (pass-through)",
    )?;
    require(
        (20.0..=150.0).contains(&attenuation_db),
        "fir.attenuation_db",
        attenuation_db,
        "20 to 150 (dB)",
    )?;
    let (passband, stopband) = (passband_hz / input_rate_hz, stopband_hz / input_rate_hz);
    let taps = if pass_through {
        vec![1.0]
    } else {
        require(
            kaiser_order(passband, stopband, attenuation_db) < MAX_TAPS as f64,
            "fir.stopband_hz",
            stopband_hz,
            "far enough above passband_hz for ≤ 16385 taps at this attenuation (decimate in stages)",
        )?;
        designed(passband, stopband, attenuation_db)
    };
    Ok(Decimator {
        factor,
        input_rate_hz,
        taps,
    })
}

/// Designs kept by [`designed`]: a dataset's recordings ask for the same
/// few filters again and again; more distinct ones than this (sample rates
/// drawn per recording) start the store afresh, so it stays small.
const KEPT_DESIGNS: usize = 64;

/// [`kaiser_lowpass`], each design made once per process: the design's
/// check costs ∝ taps² (3.5 % of a healthy recording when made anew each
/// time), and the same edges give the same taps, so nothing else changes.
fn designed(passband: f64, stopband: f64, attenuation_db: f64) -> Vec<f64> {
    type Store = BTreeMap<[u64; 3], Vec<f64>>;
    static DESIGNS: Mutex<Store> = Mutex::new(BTreeMap::new());
    let key = [passband, stopband, attenuation_db].map(f64::to_bits);
    let known = |store: &Store| store.get(&key).cloned();
    if let Some(taps) = DESIGNS.lock().ok().as_deref().and_then(known) {
        return taps;
    }
    let taps = kaiser_lowpass(passband, stopband, attenuation_db);
    if let Ok(mut store) = DESIGNS.lock() {
        if store.len() >= KEPT_DESIGNS {
            store.clear();
        }
        store.insert(key, taps.clone());
    }
    taps
}

/// Longest filter designed. The design check costs ∝ taps² (15 ms at 461
/// taps, seconds at this limit); 16 385 taps reach a factor of about 280
/// with the chain's default 0.4/0.5 fs_out edges and 90 dB. Decimate in
/// stages beyond.
const MAX_TAPS: usize = 16_385;

/// Kaiser's estimate of the filter order (taps − 1) for edges in cycles per
/// sample and attenuation A (dB): (A − 7.95) / (2.285 · 2π Δf).
fn kaiser_order(passband: f64, stopband: f64, attenuation_db: f64) -> f64 {
    (attenuation_db - 7.95) / (2.285 * 2.0 * PI * (stopband - passband))
}

/// Kaiser-windowed sinc low-pass, edges in cycles per sample. Kaiser's
/// length formula is an estimate (it can miss by a fraction of a dB): the
/// design is checked on a grid of 64 points per 1/len over the stopband and
/// lengthened by 2 taps until the gain there is ≤ 0.97 δ (the margin covers
/// lobe peaks between grid points: 16 points per 1/len missed the first
/// sidelobe's peak by 4 %, 64 points by ≈ 0.3 %).
fn kaiser_lowpass(passband: f64, stopband: f64, attenuation_db: f64) -> Vec<f64> {
    let a = attenuation_db;
    let beta = if a > 50.0 {
        0.1102 * (a - 8.7)
    } else {
        0.5842 * (a - 21.0).max(0.0).powf(0.4) + 0.07886 * (a - 21.0).max(0.0)
    };
    let delta = 10f64.powf(-a / 20.0);
    let cutoff = 0.5 * (passband + stopband);
    let estimate = kaiser_order(passband, stopband, a).ceil() as usize;
    let mut half = estimate.div_ceil(2).max(1);
    loop {
        let taps = kaiser_sinc(half, cutoff, beta);
        // Bounded: Kaiser's estimate is within a few taps for 20…150 dB.
        if max_gain(&taps, stopband, 0.5) <= 0.97 * delta || half > 2 * estimate {
            return taps;
        }
        half += 1;
    }
}

/// 2·half + 1 taps of the sinc with `cutoff` (cycles/sample) under a Kaiser
/// window of shape `beta`, normalised to unit DC gain; symmetric bit for
/// bit (each tap computed at |m|), which [`Decimator::process`] relies on.
fn kaiser_sinc(half: usize, cutoff: f64, beta: f64) -> Vec<f64> {
    let i0_beta = bessel_i0(beta);
    let mut taps: Vec<f64> = (0..=2 * half)
        .map(|n| {
            let m = (n as f64 - half as f64).abs();
            let r = m / half as f64;
            let window = bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta;
            let sinc = if m == 0.0 {
                2.0 * cutoff
            } else {
                (2.0 * PI * cutoff * m).sin() / (PI * m)
            };
            sinc * window
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    taps.iter_mut().for_each(|t| *t /= sum);
    taps
}

/// Largest |H(f)| of symmetric `taps` over [from, to] (cycles/sample), on a
/// grid of 64 points per 1/len. The zero-phase response is the cosine
/// series H = h_c + 2 Σ_m h_(c+m) cos(m ω), summed by Clenshaw's recurrence
/// (no cosine per term: 15× faster than the direct sum here, error ~ len · ε).
fn max_gain(taps: &[f64], from: f64, to: f64) -> f64 {
    let half = taps.len() / 2;
    let points = ((to - from) * 64.0 * taps.len() as f64).ceil() as usize;
    (0..=points)
        .map(|i| {
            let x = (2.0 * PI * (from + (to - from) * i as f64 / points.max(1) as f64)).cos();
            let (mut b1, mut b2) = (0.0, 0.0);
            for t in taps[half + 1..].iter().rev() {
                (b1, b2) = (2.0 * t + 2.0 * x * b1 - b2, b1);
            }
            (taps[half] + x * b1 - b2).abs()
        })
        .fold(0.0, f64::max)
}

/// Modified Bessel function of the first kind, order 0, by its power series
/// Σ ((x/2)^k / k!)², summed until a term no longer changes the sum.
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term, mut k) = (1.0, 1.0, 1.0);
    loop {
        term *= (0.5 * x / k) * (0.5 * x / k);
        if term <= sum * f64::EPSILON {
            return sum;
        }
        sum += term;
        k += 1.0;
    }
}

impl Decimator {
    /// Low-pass filters `input` (centred: delay compensated) and keeps every
    /// `factor`-th sample, starting with sample 0: ⌈len/factor⌉ outputs,
    /// output k at time k / fs_out.
    pub fn process(&self, input: &[f64]) -> Vec<f64> {
        let (len, half) = (self.taps.len(), self.taps.len() / 2);
        (0..input.len().div_ceil(self.factor))
            .map(|k| {
                let centre = k * self.factor;
                match (centre.checked_sub(half), centre + half < input.len()) {
                    // The taps are symmetric, so y[c] = Σ_j h[j] x[c − half + j]:
                    // a dot product over the record (eight partial sums).
                    (Some(from), true) => dot(&self.taps, &input[from..from + len]),
                    // y[c] = Σ_j h[j] x[c + half − j], over the j that stay in the record.
                    _ => {
                        let first = (centre + half + 1).saturating_sub(input.len());
                        let last = (centre + half).min(len - 1);
                        (first..=last)
                            .map(|j| self.taps[j] * input[centre + half - j])
                            .sum()
                    }
                }
            })
            .collect()
    }

    /// The decimation factor fs_in / fs_out.
    pub fn factor(&self) -> usize {
        self.factor
    }

    /// The output rate fs_in / factor (Hz).
    pub fn output_rate_hz(&self) -> f64 {
        self.input_rate_hz / self.factor as f64
    }

    /// The filter taps (symmetric, odd count, unit sum).
    pub fn taps(&self) -> &[f64] {
        &self.taps
    }

    /// Group delay of the FIR as a causal filter, (taps − 1)/2 / fs_in (s):
    /// the delay [`Decimator::process`] compensates. Zero for a pass-through.
    pub fn group_delay_s(&self) -> f64 {
        (self.taps.len() / 2) as f64 / self.input_rate_hz
    }

    /// Output samples at each end of a record that see the zero padding
    /// beyond it (the filter's half-length, in output samples, rounded up).
    pub fn edge_outputs(&self) -> usize {
        (self.taps.len() / 2).div_ceil(self.factor)
    }
}
