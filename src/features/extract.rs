//! The top-level extractor: every feature of one channel record, in a fixed
//! order, as a [`FeatureSet`] (one CSV row).

use super::band_choice::{line_prominence, prominent_band};
use super::bands::{SidebandEnergyRatio, SidebandFamily};
use super::envelope::envelope_spectrum;
use super::error::{Result, check_count, check_positive, check_signal};
use super::feature_set::FeatureSet;
use super::filter_bank::FilterBank;
use super::framing::Framing;
use super::impact::{harmonic_lines, impact_frequency};
use super::kurtogram::fast_kurtogram;
use super::octave_bands::octave_indicators;
use super::order_tracking::{AngleSignal, ShaftAngle};
use super::orders::{Order, SpoolSpeed};
use super::spectrum::{FrequencyBand, Spectrum};
use super::time_domain::TimeFeatures;
use super::welch::{Psd, WelchConfig};
use super::window::Window;

/// Orders kept by the angular resampling of the order features, over the
/// highest order read: room for the search band and the low-pass edge.
const ORDER_HEADROOM: f64 = 1.5;

/// What is known about the machine and how to analyse. All optional: each
/// missing item drops the features that need it (the column set depends on
/// which items are given, never on the signal values).
#[derive(Debug, Clone, PartialEq)]
pub struct Context {
    /// Blade count N.
    pub blade_count: Option<usize>,
    /// Inner (low-pressure) spool frequency f1 (Hz).
    pub inner_spool_hz: Option<f64>,
    /// Outer (high-pressure) spool frequency f2 (Hz).
    pub outer_spool_hz: Option<f64>,
    /// Once-per-revolution pulse times of the inner spool (s, from the
    /// record's first sample).
    pub inner_tach_s: Option<Vec<f64>>,
    /// Same for the outer spool.
    pub outer_tach_s: Option<Vec<f64>>,
    /// Unit of the signal, e.g. "m" (FE displacement) or "m/s^2".
    pub signal_unit: String,
    pub settings: Settings,
}

impl Default for Context {
    fn default() -> Self {
        Self {
            blade_count: None,
            inner_spool_hz: None,
            outer_spool_hz: None,
            inner_tach_s: None,
            outer_tach_s: None,
            signal_unit: "m".into(),
            settings: Settings::default(),
        }
    }
}

/// Analysis settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Window of the amplitude spectrum and envelope spectrum.
    pub window: Window,
    pub welch: WelchConfig,
    /// Harmonics K of the impact frequency (impact lines and sideband family).
    pub harmonics: usize,
    /// Sidebands M on each side of each carrier.
    pub sidebands: usize,
    /// Half-width of the band around k·F_imp, as a fraction of F_imp.
    pub harmonic_band_fraction: f64,
    /// Envelope band; None chooses it: with N and f1 known, the tree band in
    /// which the lines k·N·f1 stand out most ([`super::band_choice`]), else
    /// the fast kurtogram's most impulsive band.
    pub envelope_band: Option<FrequencyBand>,
    /// Finest kurtogram level (2^level bands).
    pub kurtogram_max_level: u32,
    /// Highest frequency a kurtogram band may reach, as a fraction of the
    /// sample rate: 0.5 (Nyquist) by default; 0.4 for data behind an
    /// anti-alias filter flat to 0.4 fs, like rubsim's sensor chain.
    pub kurtogram_top_fraction: f64,
    /// Where to look for the impact frequency; None: with N and f1, f2 given,
    /// [N·min(f)/2, 1.5·N·max(f)], else [10 Hz, min(2 kHz, fs / (2(K+1)))].
    pub impact_search: Option<FrequencyBand>,
    /// Half-width (Hz) of the band in which an order line is sought.
    pub order_half_width_hz: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            window: Window::Hann,
            welch: WelchConfig::default(),
            harmonics: 4,
            sidebands: 3,
            harmonic_band_fraction: 0.05,
            envelope_band: None,
            kurtogram_max_level: 6,
            kurtogram_top_fraction: 0.5,
            impact_search: None,
            order_half_width_hz: 1.0,
        }
    }
}

impl Settings {
    /// The settings for rubsim recordings: their sensor chains are flat to
    /// 0.4 f_out (anti-alias filter), so the kurtogram searches that
    /// passband only; above it the filter's transition band holds
    /// attenuated impulsive remnants that would otherwise win.
    pub fn for_recordings() -> Settings {
        Settings {
            kurtogram_top_fraction: 0.4,
            ..Settings::default()
        }
    }
}

/// Every feature of `signal` (one channel) sampled at `sample_rate_hz`.
pub fn extract(signal: &[f64], sample_rate_hz: f64, ctx: &Context) -> Result<FeatureSet> {
    check_positive("sample_rate_hz", sample_rate_hz)?;
    check_signal("signal", signal, 64)?;
    let s = &ctx.settings;
    check_count("harmonics", s.harmonics, 1)?;
    check_positive("harmonic_band_fraction", s.harmonic_band_fraction)?;
    let unit = ctx.signal_unit.as_str();
    let mut out = FeatureSet::new();
    push_time(&mut out, signal, unit)?;
    let spectrum = Spectrum::new(signal, sample_rate_hz, s.window)?;
    push_spectrum(&mut out, signal, sample_rate_hz, &spectrum, ctx)?;
    let bank = FilterBank::new(signal, sample_rate_hz)?;
    push_octaves(
        &mut out,
        &bank,
        s.kurtogram_top_fraction * sample_rate_hz,
        unit,
    );
    let impact_hz = push_envelope_and_impact(&mut out, &bank, &spectrum, ctx)?;
    push_sidebands(&mut out, sample_rate_hz, &spectrum, ctx, impact_hz)?;
    push_orders(&mut out, &bank, ctx)?;
    Ok(out)
}

/// [`extract`] on each frame of `signal`: one feature set per frame.
pub fn extract_frames(
    signal: &[f64],
    sample_rate_hz: f64,
    ctx: &Context,
    framing: &Framing,
) -> Result<Vec<FeatureSet>> {
    framing
        .frames(signal)?
        .map(|frame| extract(frame, sample_rate_hz, ctx))
        .collect()
}

fn push_time(out: &mut FeatureSet, signal: &[f64], unit: &str) -> Result<()> {
    let t = TimeFeatures::new(signal)?;
    out.push("mean", unit, "mean value", t.mean);
    out.push("rms", unit, "root mean square, sqrt(mean(x^2))", t.rms);
    out.push("peak", unit, "max |x|", t.peak);
    out.push("peak_to_peak", unit, "max x - min x", t.peak_to_peak);
    out.push("crest_factor", "1", "peak / rms", t.crest_factor);
    out.push(
        "kurtosis",
        "1",
        "m4 / m2^2, central moments (Gaussian 3)",
        t.kurtosis,
    );
    out.push("skewness", "1", "m3 / m2^1.5, central moments", t.skewness);
    out.push("impulse_factor", "1", "peak / mean|x|", t.impulse_factor);
    out.push("shape_factor", "1", "rms / mean|x|", t.shape_factor);
    out.push(
        "clearance_factor",
        "1",
        "peak / mean(sqrt|x|)^2",
        t.clearance_factor,
    );
    Ok(())
}

fn push_spectrum(
    out: &mut FeatureSet,
    signal: &[f64],
    fs: f64,
    spectrum: &Spectrum,
    ctx: &Context,
) -> Result<()> {
    let unit = ctx.signal_unit.as_str();
    let above_dc = FrequencyBand::new(
        "spectrum search band",
        spectrum.resolution_hz(),
        0.5 * fs,
        fs,
    )?;
    let peak = spectrum.peak(&above_dc);
    out.push(
        "spectrum_peak_frequency",
        "Hz",
        "frequency of the largest spectral line above DC",
        peak.frequency_hz,
    );
    out.push(
        "spectrum_peak_amplitude",
        unit,
        "amplitude of the largest spectral line above DC",
        peak.amplitude,
    );
    let psd = Psd::welch(signal, fs, &ctx.settings.welch)?;
    out.push(
        "psd_total_power",
        crate::units::squared(unit),
        "integral of the Welch PSD (mean square)",
        psd.total_power(),
    );
    Ok(())
}

/// Pushes each octave band's mean square, spectral kurtosis and burst
/// ratio, bands reaching above `top_hz` (Hz) cut there.
fn push_octaves(out: &mut FeatureSet, bank: &FilterBank, top_hz: f64, unit: &str) {
    for (centre, b) in octave_indicators(bank, top_hz) {
        let name = format!("octave_{centre}hz");
        out.push(
            format!("{name}_power"),
            crate::units::squared(unit),
            format!("mean square in the octave band centred on {centre} Hz"),
            b.power,
        );
        out.push(
            format!("{name}_kurtosis"),
            "1",
            "spectral kurtosis of that band's analytic signal (Gaussian 0)",
            b.kurtosis,
        );
        out.push(
            format!("{name}_burst"),
            "1",
            "ln(max / median) of that band's energy over frames of max(10 ms, 16 / bandwidth)",
            b.burst,
        );
    }
}

/// Pushes the envelope band, the impact frequency and its lines; returns the
/// estimated impact frequency (Hz).
fn push_envelope_and_impact(
    out: &mut FeatureSet,
    bank: &FilterBank,
    spectrum: &Spectrum,
    ctx: &Context,
) -> Result<f64> {
    let s = &ctx.settings;
    let unit = ctx.signal_unit.as_str();
    let fs = bank.sample_rate_hz();
    let expected_hz = (ctx.blade_count.zip(ctx.inner_spool_hz)).map(|(n, f1)| n as f64 * f1);
    let band = match s.envelope_band {
        Some(band) => FrequencyBand::new("envelope_band", band.low_hz, band.high_hz, fs)?,
        None => {
            let top_hz = s.kurtogram_top_fraction * fs;
            let k = fast_kurtogram(bank, s.kurtogram_max_level, top_hz)?;
            out.push(
                "kurtogram_centre_frequency",
                "Hz",
                "centre of the most impulsive kurtogram band",
                k.band.centre_hz(),
            );
            out.push(
                "kurtogram_bandwidth",
                "Hz",
                "width of the most impulsive kurtogram band",
                k.band.width_hz(),
            );
            out.push(
                "kurtogram_max_kurtosis",
                "1",
                "spectral kurtosis of that band (Gaussian 0)",
                k.kurtosis,
            );
            let prominent = match expected_hz {
                Some(f0) => prominent_band(
                    bank,
                    f0,
                    s.harmonics,
                    s.kurtogram_max_level,
                    top_hz,
                    s.window,
                )?,
                None => None,
            };
            prominent.map_or(k.band, |p| p.band)
        }
    };
    out.push(
        "envelope_band_low",
        "Hz",
        "lower edge of the envelope band-pass",
        band.low_hz,
    );
    out.push(
        "envelope_band_high",
        "Hz",
        "upper edge of the envelope band-pass",
        band.high_hz,
    );
    let search = match s.impact_search {
        Some(b) => FrequencyBand::new("impact_search", b.low_hz, b.high_hz, fs)?,
        None => default_impact_search(fs, ctx)?,
    };
    // Every harmonic band read below, with the refinement's ± 2 bins.
    let df = bank.resolution_hz();
    let top_hz =
        s.harmonics as f64 * (1.0 + s.harmonic_band_fraction) * (search.high_hz + 2.0 * df);
    let envelope = envelope_spectrum(bank, &band, s.window, top_hz + 2.0 * df)?;
    let impact = impact_frequency(&envelope, &search, s.harmonics)?;
    let f = impact.frequency_hz;
    out.push(
        "impact_frequency",
        "Hz",
        "impulse repetition frequency from the envelope spectrum",
        f,
    );
    if let Some(f0) = expected_hz {
        out.push(
            "impact_line_prominence",
            "1",
            "mean over k of ln(envelope line at k N f1 / its local median), NaN if the band holds < 2",
            line_prominence(&envelope, f0, s.harmonics, band.width_hz()).unwrap_or(f64::NAN),
        );
    }
    for (name, spool) in [("inner", ctx.inner_spool_hz), ("outer", ctx.outer_spool_hz)] {
        if let (Some(n), Some(spool)) = (ctx.blade_count, spool) {
            let expected = n as f64 * spool;
            out.push(
                format!("impact_expected_{name}"),
                "Hz",
                format!("N * f of the {name} spool"),
                expected,
            );
            out.push(
                format!("impact_deviation_{name}"),
                "1",
                format!("(impact_frequency - N f_{name}) / (N f_{name})"),
                (f - expected) / expected,
            );
        }
    }
    let half_width = s.harmonic_band_fraction * f;
    let lines = harmonic_lines(spectrum, f, s.harmonics, half_width)?;
    let envelope_lines = harmonic_lines(&envelope, f, s.harmonics, half_width)?;
    for (line, env) in lines.iter().zip(&envelope_lines) {
        let k = line.order;
        out.push(
            format!("impact_k{k}_amplitude"),
            unit,
            format!(
                "largest spectral line within {k} F_imp +- {} F_imp",
                s.harmonic_band_fraction
            ),
            line.peak.amplitude,
        );
        out.push(
            format!("impact_k{k}_band_power"),
            crate::units::squared(unit),
            format!(
                "spectral power within {k} F_imp +- {} F_imp",
                s.harmonic_band_fraction
            ),
            line.band_power,
        );
        out.push(
            format!("impact_k{k}_envelope_amplitude"),
            unit,
            format!(
                "largest envelope-spectrum line within {k} F_imp +- {} F_imp",
                s.harmonic_band_fraction
            ),
            env.peak.amplitude,
        );
    }
    Ok(f)
}

fn default_impact_search(fs: f64, ctx: &Context) -> Result<FrequencyBand> {
    match (ctx.blade_count, ctx.inner_spool_hz, ctx.outer_spool_hz) {
        (Some(n), Some(f1), Some(f2)) => {
            let n = n as f64;
            FrequencyBand::new(
                "impact search band from N, f1, f2",
                0.5 * n * f1.min(f2),
                1.5 * n * f1.max(f2),
                fs,
            )
        }
        _ => {
            let high = (0.5 * fs / (ctx.settings.harmonics + 1) as f64).min(2000.0);
            FrequencyBand::new("default impact search band", 10.0, high, fs)
        }
    }
}

/// Sideband families Δ = |f2 − f1|/q for q = 1 and q = N around the
/// carrier N·f1 (the expected impact frequency, so columns keep their
/// meaning on healthy records); without N·f1, around the estimated one.
fn push_sidebands(
    out: &mut FeatureSet,
    fs: f64,
    spectrum: &Spectrum,
    ctx: &Context,
    impact_hz: f64,
) -> Result<()> {
    let (Some(f1), Some(f2)) = (ctx.inner_spool_hz, ctx.outer_spool_hz) else {
        return Ok(());
    };
    let s = &ctx.settings;
    let unit = ctx.signal_unit.as_str();
    let n = ctx.blade_count.unwrap_or(1);
    let carrier = ctx.blade_count.map_or(impact_hz, |n| n as f64 * f1);
    let mut divisors = vec![1, n];
    divisors.dedup();
    for q in divisors {
        let family = SidebandFamily::dual_spool(carrier, f1, f2, q, s.harmonics, s.sidebands)?;
        let metrics = family.metrics(spectrum, fs)?;
        for b in &metrics {
            let (name, label) = (
                format!("band_q{q}_{}", b.index.ascii_label()),
                b.index.label(),
            );
            let what = format!(
                "band {label} (F_imp = {carrier} Hz, Δ = |f2 - f1|/{q} = {} Hz)",
                family.spacing_hz
            );
            out.push(
                format!("{name}_peak_amplitude"),
                unit,
                format!("peak amplitude in {what}"),
                b.peak.amplitude,
            );
            out.push(
                format!("{name}_peak_frequency"),
                "Hz",
                format!("peak frequency in {what}"),
                b.peak.frequency_hz,
            );
            out.push(
                format!("{name}_power"),
                crate::units::squared(unit),
                format!("power in {what}"),
                b.power,
            );
        }
        let ser = SidebandEnergyRatio::new(&metrics);
        for (k, r) in ser.per_harmonic.iter().enumerate() {
            out.push(
                format!("ser_q{q}_k{}", k + 1),
                "1",
                format!(
                    "sum of sideband peak amplitudes^2 / carrier's, harmonic {}, q = {q}",
                    k + 1
                ),
                *r,
            );
        }
        out.push(
            format!("ser_q{q}_total"),
            "1",
            format!("sideband energy ratio over all harmonics, q = {q}"),
            ser.total,
        );
    }
    Ok(())
}

/// Order lines of each spool with a tach, read from the order spectrum of
/// the record resampled to that spool's angle (computed order tracking),
/// so they stay on their bins when the speed drifts; the search half-width
/// is `order_half_width_hz` at the mean speed, in orders.
fn push_orders(out: &mut FeatureSet, bank: &FilterBank, ctx: &Context) -> Result<()> {
    let unit = ctx.signal_unit.as_str();
    let tachs = [("inner", &ctx.inner_tach_s), ("outer", &ctx.outer_tach_s)];
    let orders = Order::standard(ctx.blade_count);
    let highest = orders.iter().map(Order::value).fold(0.0, f64::max);
    for (spool, pulses) in tachs {
        let Some(pulses) = pulses else { continue };
        let name: &'static str = if spool == "inner" {
            "inner_tach_s"
        } else {
            "outer_tach_s"
        };
        let speed = SpoolSpeed::from_pulses(name, pulses)?;
        out.push(
            format!("order_{spool}_speed"),
            "Hz",
            format!("mean {spool} spool speed from the tach"),
            speed.mean_hz,
        );
        out.push(
            format!("order_{spool}_speed_variation"),
            "1",
            format!("std / mean of per-revolution {spool} speeds"),
            speed.variation,
        );
        let angle = ShaftAngle::from_pulses(name, pulses)?;
        let resampled = AngleSignal::from_bank(bank, &angle, ORDER_HEADROOM * highest)?;
        let spectrum = resampled.order_spectrum(ctx.settings.window)?;
        let half_width = ctx.settings.order_half_width_hz / speed.mean_hz;
        for order in &orders {
            let line = spectrum.line(order.value(), half_width)?;
            let label = order.label();
            out.push(
                format!("order_{spool}_{label}_amplitude"),
                unit,
                format!(
                    "amplitude at order {label} of the {spool} spool (order spectrum of the record resampled to its angle)"
                ),
                line.amplitude,
            );
        }
    }
    Ok(())
}
