//! A band-limited power spectral density shape given by breakpoints
//! (frequency, dB) joined by power laws: linear in dB over log frequency,
//! as PSD specifications are written (e.g. "flat to 2 kHz, then −6 dB per
//! octave"). Zero outside its first and last breakpoint.

use crate::input::{Checker, InputError};

/// A checked shape: at least two breakpoints, frequencies > 0 strictly
/// increasing, levels finite.
#[derive(Debug, Clone, PartialEq)]
pub struct PsdShape {
    /// (f (Hz), level (dB)) breakpoints.
    points: Vec<(f64, f64)>,
    /// ∫ of the relative density over the band (Hz).
    integral: f64,
}

impl PsdShape {
    /// Checks the breakpoints written as `field` in a scenario file.
    pub fn check(c: &Checker, field: &str, points: &[[f64; 2]]) -> Result<PsdShape, InputError> {
        if points.len() < 2 {
            return Err(c.fail(
                field,
                &format!("{} breakpoints", points.len()),
                "at least two [frequency_hz, level_db] breakpoints",
            ));
        }
        for (i, [f, db]) in points.iter().enumerate() {
            c.positive(&format!("{field}[{i}][0]"), *f, "Hz")?;
            c.finite(&format!("{field}[{i}][1]"), *db)?;
            if i > 0 && *f <= points[i - 1][0] {
                return Err(c.fail(
                    &format!("{field}[{i}][0]"),
                    &f.to_string(),
                    &format!(
                        "a frequency above the previous one ({} Hz)",
                        points[i - 1][0]
                    ),
                ));
            }
        }
        Ok(PsdShape::new(
            points.iter().map(|[f, db]| (*f, *db)).collect(),
        ))
    }

    fn new(points: Vec<(f64, f64)>) -> PsdShape {
        let integral = points
            .windows(2)
            .map(|w| segment_integral(w[0], w[1]))
            .sum();
        PsdShape { points, integral }
    }

    /// The band [first, last breakpoint] (Hz).
    pub fn band_hz(&self) -> (f64, f64) {
        (self.points[0].0, self.points[self.points.len() - 1].0)
    }

    /// The shape's density at f: 10^(dB(f)/10), 0 outside the band (1).
    pub fn relative_density(&self, f_hz: f64) -> f64 {
        let (lo, hi) = self.band_hz();
        if !(lo..=hi).contains(&f_hz) {
            return 0.0;
        }
        let k = self
            .points
            .partition_point(|p| p.0 <= f_hz)
            .clamp(1, self.points.len() - 1);
        let ((fa, da), (fb, db)) = (self.points[k - 1], self.points[k]);
        let db_at = da + (db - da) * (f_hz / fa).ln() / (fb / fa).ln();
        10f64.powf(db_at / 10.0)
    }

    /// ∫ relative density df over the band (Hz): the scale that turns the
    /// shape into a PSD of a given RMS.
    pub fn integral(&self) -> f64 {
        self.integral
    }
}

/// Exact ∫ of the power law through (fa, da) and (fb, db) from fa to fb:
/// S = Sa (f/fa)^p, p = (db − da) / (10 log10(fb/fa)).
fn segment_integral((fa, da): (f64, f64), (fb, db): (f64, f64)) -> f64 {
    let sa = 10f64.powf(da / 10.0);
    let ratio = fb / fa;
    let p = (db - da) / (10.0 * ratio.log10());
    if (p + 1.0).abs() < 1e-12 {
        sa * fa * ratio.ln()
    } else {
        sa * fa * (ratio.powf(p + 1.0) - 1.0) / (p + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_integral_is_exact_for_flat_and_sloped_segments() {
        // Flat 0 dB from 100 to 1100 Hz: 1000 Hz.
        let flat = PsdShape::new(vec![(100.0, 0.0), (1100.0, 0.0)]);
        assert!((flat.integral() - 1000.0).abs() < 1e-9);
        // −10 dB/decade (S ∝ 1/f) from 10 to 1000 Hz: 10 ln(100).
        let pink = PsdShape::new(vec![(10.0, 0.0), (1000.0, -20.0)]);
        assert!((pink.integral() - 10.0 * 100f64.ln()).abs() < 1e-9);
        // A trapezoid sum on a fine log grid agrees with the closed form.
        let s = PsdShape::new(vec![
            (50.0, -20.0),
            (300.0, 0.0),
            (2000.0, 3.0),
            (9000.0, -12.0),
        ]);
        let n = 200_000;
        let (lo, hi) = s.band_hz();
        let f: Vec<f64> = (0..=n)
            .map(|k| lo * (hi / lo).powf(k as f64 / n as f64))
            .collect();
        let sum: f64 = f
            .windows(2)
            .map(|w| 0.5 * (s.relative_density(w[0]) + s.relative_density(w[1])) * (w[1] - w[0]))
            .sum();
        assert!(
            (sum / s.integral() - 1.0).abs() < 1e-6,
            "{sum} vs {}",
            s.integral()
        );
        assert_eq!(s.relative_density(49.0), 0.0);
        assert!((s.relative_density(300.0) - 1.0).abs() < 1e-12);
    }
}
