//! The measurements the claims are judged by, on one channel of a
//! response: line amplitudes, how far a line stands above its local
//! floor, RMS and crest factor, and the share of an orbit above the rotor
//! lines. Spectra use a Hann window over the whole record (0.25 Hz bins
//! for 4 s), as `rubsim simulate` does.

use crate::features::peaks::strongest_lines;
use crate::features::spectrum::{FrequencyBand, Spectrum};
use crate::features::time_domain::TimeFeatures;
use crate::features::window::Window;
use crate::sim::{Channel, Response};

/// A line counts as present when it is a local maximum within one bin of
/// its frequency and stands this far above the local floor (dB): twice
/// the floor's amplitude, well clear of the Hann window's bin-to-bin noise.
pub const PRESENT_DB: f64 = 6.0;

/// Half-width of the band whose median amplitude is a line's local floor
/// (Hz): wide enough to hold ~80 bins at 0.25 Hz, narrow enough to stay
/// below the next 8 Hz combination grid's neighbours mostly.
pub const FLOOR_HALF_WIDTH_HZ: f64 = 10.0;

/// 20 log10(x): decibels re 1 of the signal unit.
pub fn db(x: f64) -> f64 {
    20.0 * x.max(1e-300).log10()
}

/// The channel `name` of a response (probes, then the rub force).
pub fn channel<'a>(r: &'a Response, name: &str) -> anyhow::Result<&'a Channel> {
    (r.channels.iter().chain(&r.rub_force))
        .find(|c| c.name == name)
        .ok_or_else(|| anyhow::anyhow!("scenario {}: no channel {name}", r.scenario))
}

/// The lowest floor, as a share of the spectrum's largest amplitude
/// (−200 dB). The steady rub responses repeat exactly within the record
/// (every line on a bin), so between the lines the spectrum holds only
/// rounding residue, which differs between CPUs (SIMD paths): a floor
/// there is held at this level, so that the numbers judged against it
/// are the same on every machine. Every line a claim names stands above it.
pub const NOISE_RANGE: f64 = 1e-10;

/// The smallest RMS share [`orbit_roughness`] reports (1): below it the
/// share is rounding residue (a linear response has no content above its
/// lines), held at this level for the same reason as [`NOISE_RANGE`].
pub const NOISE_SHARE: f64 = 1e-6;

/// The spectrum of one channel, with the measurements on it.
pub struct Lines {
    spectrum: Spectrum,
    rate_hz: f64,
    /// The lowest floor (signal unit): [`NOISE_RANGE`] × the largest line.
    noise: f64,
}

impl Lines {
    /// Hann amplitude spectrum of channel `name` of `r`.
    pub fn of(r: &Response, name: &str) -> anyhow::Result<Lines> {
        let c = channel(r, name)?;
        let spectrum = Spectrum::new(&c.samples, r.sample_rate_hz, Window::Hann)?;
        let largest = spectrum.amplitudes().iter().copied().fold(0.0, f64::max);
        Ok(Lines {
            spectrum,
            rate_hz: r.sample_rate_hz,
            noise: NOISE_RANGE * largest,
        })
    }

    /// The spectrum itself.
    pub fn spectrum(&self) -> &Spectrum {
        &self.spectrum
    }

    fn bin(&self, f: f64) -> usize {
        (f / self.spectrum.resolution_hz()).round() as usize
    }

    /// Amplitude of the line at `f` (Hz): the window-corrected peak within
    /// 1.5 bins (signal unit, peak).
    pub fn amplitude(&self, f: f64) -> anyhow::Result<f64> {
        let df = self.spectrum.resolution_hz();
        let band = FrequencyBand::centred("line", f, 1.5 * df, self.rate_hz)?;
        Ok(self.spectrum.peak(&band).amplitude)
    }

    /// Median amplitude within ±[`FLOOR_HALF_WIDTH_HZ`] of `f`, at least
    /// [`NOISE_RANGE`] × the largest line.
    pub fn floor(&self, f: f64) -> f64 {
        let a = self.spectrum.amplitudes();
        let lo = self.bin((f - FLOOR_HALF_WIDTH_HZ).max(0.0));
        let hi = self.bin(f + FLOOR_HALF_WIDTH_HZ).min(a.len() - 1);
        let mut v = a[lo..=hi].to_vec();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2].max(self.noise)
    }

    /// How far the line at `f` stands above its local floor (dB).
    pub fn above_floor_db(&self, f: f64) -> anyhow::Result<f64> {
        Ok(db(self.amplitude(f)?) - db(self.floor(f)))
    }

    /// A local maximum within one bin of `f`.
    pub fn local_max(&self, f: f64) -> bool {
        let a = self.spectrum.amplitudes();
        let k = self.bin(f);
        (k.max(2) - 1..=(k + 1).min(a.len() - 2)).any(|p| a[p] > a[p - 1] && a[p] > a[p + 1])
    }

    /// A line at `f`: a local maximum [`PRESENT_DB`] above the floor.
    pub fn present(&self, f: f64) -> anyhow::Result<bool> {
        Ok(self.local_max(f) && self.above_floor_db(f)? >= PRESENT_DB)
    }

    /// Frequency of the strongest line between `lo` and `hi` (Hz).
    pub fn strongest(&self, lo: f64, hi: f64) -> anyhow::Result<f64> {
        let lines = strongest_lines(&self.spectrum, self.rate_hz, lo, hi, 1)?;
        Ok(lines.first().map_or(f64::NAN, |l| l.frequency_hz))
    }

    /// The lines between `lo` and `hi` (Hz) that are present and at least
    /// `min_amplitude` (signal unit): how many components a spectrum shows.
    pub fn count_present(&self, lo: f64, hi: f64, min_amplitude: f64) -> anyhow::Result<usize> {
        let lines = strongest_lines(&self.spectrum, self.rate_hz, lo, hi, usize::MAX)?;
        let mut n = 0;
        for l in lines.iter().filter(|l| l.amplitude >= min_amplitude) {
            if self.above_floor_db(l.frequency_hz)? >= PRESENT_DB {
                n += 1;
            }
        }
        Ok(n)
    }

    /// Mean-square power above `f` (Hz) and over the whole band (unit²).
    pub fn power_above(&self, f: f64) -> anyhow::Result<(f64, f64)> {
        let nyquist = 0.5 * self.rate_hz;
        let band = |lo: f64| FrequencyBand::new("power", lo, nyquist, self.rate_hz);
        Ok((
            self.spectrum.band_power(&band(f)?),
            self.spectrum.band_power(&band(0.0)?),
        ))
    }
}

/// RMS share (1) of an orbit's motion above `f` (Hz): the x and y
/// displacement channels `x`, `y` together. A smooth orbit, made of the
/// rotor lines only, has ≈ 0; rub impulses raise it.
pub fn orbit_roughness(r: &Response, x: &str, y: &str, f: f64) -> anyhow::Result<f64> {
    let (hx, ax) = Lines::of(r, x)?.power_above(f)?;
    let (hy, ay) = Lines::of(r, y)?.power_above(f)?;
    Ok(((hx + hy) / (ax + ay)).sqrt().max(NOISE_SHARE))
}

/// RMS, peak and crest factor of channel `name`.
pub fn time_features(r: &Response, name: &str) -> anyhow::Result<TimeFeatures> {
    Ok(TimeFeatures::new(&channel(r, name)?.samples)?)
}

/// Beat depth (max − min)/(max + min) of the per-revolution peaks |x| of
/// channel `name` (blocks of one inner-spool revolution `period_s`): 0 for
/// a steady amplitude, → 1 when two close lines of equal size beat.
pub fn beat_depth(r: &Response, name: &str, period_s: f64) -> anyhow::Result<f64> {
    let x = &channel(r, name)?.samples;
    let block = ((period_s * r.sample_rate_hz).round() as usize).max(1);
    let peaks: Vec<f64> = x
        .chunks_exact(block)
        .map(|b| b.iter().fold(0.0_f64, |m, v| m.max(v.abs())))
        .collect();
    let (lo, hi) = peaks
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), p| (a.min(*p), b.max(*p)));
    Ok((hi - lo) / (hi + lo))
}
