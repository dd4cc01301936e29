//! Fast kurtogram (Antoni, MSSP 21, 2007): spectral kurtosis over a 1/3-binary
//! tree of bands, to find the band where impacts stand out of the noise.
//!
//! Implemented with the FFT filter bank rather than Antoni's quasi-analytic
//! FIR tree: level l splits [0, fs/2] into 2^l equal bands, level l + 0.585
//! into 3·2^(l−1) (Antoni's "l.6"); each band's complex baseband signal c
//! gives K = ⟨|c|⁴⟩ / ⟨|c|²⟩² − 2, which is 0 for Gaussian noise and grows
//! with impulsiveness. The band with the largest K wins.

use std::ops::Range;

use rustfft::num_complex::Complex;

use super::error::{FeatureError, Result};
use super::filter_bank::FilterBank;
use super::spectrum::FrequencyBand;

/// Fewest bins (complex samples) a band may have: fewer give a kurtosis too
/// noisy to compare.
const MIN_BAND_BINS: usize = 16;

/// The most impulsive band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KurtogramPeak {
    /// The band (Hz); its centre and width are the feature values.
    pub band: FrequencyBand,
    /// Tree level: log2 of the band count, so l.585 for the 1/3 levels.
    pub level: f64,
    /// Spectral kurtosis K of the band (0 for Gaussian noise).
    pub kurtosis: f64,
}

/// Scan levels 0 ..= `max_level` of the tree over the record in `bank`,
/// keeping only bands that end at or below `top_hz` (Hz): content above a
/// data-acquisition passband is attenuated, not absent, and its (impulsive)
/// remnants must not win the search.
pub fn fast_kurtogram(bank: &FilterBank, max_level: u32, top_hz: f64) -> Result<KurtogramPeak> {
    if max_level > 20 {
        return Err(FeatureError::InvalidParameter {
            name: "kurtogram max_level",
            value: max_level as f64,
            allowed: "must be <= 20".into(),
        });
    }
    let half = bank.bin_count() - 1;
    let finest = 1usize << max_level;
    if half / finest < MIN_BAND_BINS {
        return Err(FeatureError::TooShort {
            name: "signal (for the kurtogram's finest level)",
            len: bank.len(),
            min: 2 * MIN_BAND_BINS * finest,
        });
    }
    let df = bank.resolution_hz();
    let mut best: Option<KurtogramPeak> = None;
    let mut buffer = Vec::new();
    for (bins, level) in tree_bands(half, max_level, top_hz / df) {
        bank.baseband(bins.clone(), &mut buffer);
        let kurtosis = complex_kurtosis(&buffer);
        if best.is_none_or(|b| kurtosis > b.kurtosis) {
            best = Some(KurtogramPeak {
                band: FrequencyBand {
                    low_hz: bins.start as f64 * df,
                    high_hz: bins.end as f64 * df,
                },
                level,
                kurtosis,
            });
        }
    }
    best.ok_or(FeatureError::InvalidParameter {
        name: "kurtogram max_level",
        value: max_level as f64,
        allowed: "must leave at least one band".into(),
    })
}

/// The bands of the 1/3-binary tree over `half` one-sided bins, levels
/// 0 ..= `max_level` (band counts 1, 2, 3, 4, 6, 8, 12, …), as bin ranges
/// with their level, keeping only those that end at or below bin `top_bin`.
/// The kurtogram and the envelope band choice ([`super::band_choice`])
/// search the same bands.
pub(crate) fn tree_bands(
    half: usize,
    max_level: u32,
    top_bin: f64,
) -> impl Iterator<Item = (Range<usize>, f64)> {
    band_counts(max_level).flat_map(move |(bands, level)| {
        let width = half / bands;
        (0..bands)
            .map(move |i| (i * width..(i + 1) * width, level))
            .filter(move |(bins, _)| bins.end as f64 <= top_bin * (1.0 + 1e-12))
    })
}

/// (band count, level) of the 1/3-binary tree: 1, 2, 3, 4, 6, 8, 12, …
fn band_counts(max_level: u32) -> impl Iterator<Item = (usize, f64)> {
    (0..=max_level).flat_map(move |l| {
        let dyadic = (1usize << l, l as f64);
        let third =
            (l >= 1 && l < max_level).then(|| (3usize << (l - 1), l as f64 + 3f64.log2() - 1.0));
        std::iter::once(dyadic).chain(third)
    })
}

/// ⟨|c|⁴⟩ / ⟨|c|²⟩² − 2; 0 for an all-zero band.
fn complex_kurtosis(c: &[Complex<f64>]) -> f64 {
    let (m2, m4) = c.iter().fold((0.0, 0.0), |(m2, m4), z| {
        let p = z.norm_sqr();
        (m2 + p, m4 + p * p)
    });
    if m2 > 0.0 {
        c.len() as f64 * m4 / (m2 * m2) - 2.0
    } else {
        0.0
    }
}
