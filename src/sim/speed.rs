//! Spool speed against time: constant (a steady operating point), a linear
//! ramp or a piecewise-linear table (run-up, coast-down), or a slow
//! band-limited random drift around a set point. Each gives the speed
//! Ω(t) (rad/s), its rate Ω̇(t) (rad/s²) and the shaft angle
//! θ(t) = ∫₀ᵗ Ω dt (rad) in closed form, so blade positions, speed-locked
//! forces and tach pulses follow the same exact angle at any time.

use std::f64::consts::TAU;

use rand::{RngExt, SeedableRng, rngs::StdRng};
use serde::{Deserialize, Serialize};

use crate::input::{Checker, InputError};
use crate::units::{rad_per_s_from_rpm, rpm_from_rad_per_s};

/// Sinusoids summed into a drift: enough that the drift looks random over
/// a recording, few enough that evaluating it every step stays cheap.
const DRIFT_COMPONENTS: usize = 16;
/// Largest drift (percent of the set point, RMS): with 16 components the
/// speed stays within 1 ± 5.7 × this, so ≤ 10 % keeps it positive.
const MAX_DRIFT_PERCENT: f64 = 10.0;

/// A speed profile as written in a scenario (`[operating.profile]`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ProfileSpec {
    /// From `from_rpm` to `to_rpm` linearly over [`start_s`, `end_s`] (s),
    /// held before and after.
    Ramp {
        /// Speed before `start_s` (rpm).
        from_rpm: f64,
        /// Speed after `end_s` (rpm).
        to_rpm: f64,
        /// Start of the ramp (s; recording time, 0 = its first sample).
        start_s: f64,
        /// End of the ramp (s), after `start_s`.
        end_s: f64,
    },
    /// Piecewise linear through `points` = [[t (s), speed (rpm)], …], times
    /// strictly increasing, held before the first and after the last.
    Table {
        /// [t (s), speed (rpm)] points.
        points: Vec<[f64; 2]>,
    },
    /// Random drift around `operating.speed_rpm`: a sum of 16 sinusoids of
    /// random phase at frequencies spread over (0, `bandwidth_hz`], of
    /// total RMS `percent` % of the set point; same `seed`, same drift.
    Drift {
        /// RMS of the drift (percent of the set point, 0 < p ≤ 10).
        percent: f64,
        /// Highest drift frequency (Hz, > 0).
        bandwidth_hz: f64,
        /// Seed of the phases and frequencies.
        seed: u64,
    },
}

/// One sinusoid of a drift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    /// Amplitude relative to the set point (1).
    pub amplitude: f64,
    /// Angular frequency (rad/s).
    pub omega: f64,
    /// Phase at t = 0 (rad).
    pub phase: f64,
}

/// Steps between exact phasors in [`GridStates`]: the rounding of the
/// rotations between them stays below 1e-13 of a wave.
const GRID_ANCHOR: usize = 64;

/// The states of a profile on a uniform time grid
/// ([`SpeedProfile::states_on`]).
#[derive(Debug, Clone)]
pub struct GridStates<'a> {
    profile: &'a SpeedProfile,
    first: f64,
    dt: f64,
    k: usize,
    /// Per drift wave: (sin, cos) of its phase ω t_k + φ.
    phasors: Vec<(f64, f64)>,
    /// Per drift wave: (sin, cos) of ω dt.
    turns: Vec<(f64, f64)>,
    /// Per drift wave: sin φ.
    phase_sines: Vec<f64>,
}

impl Iterator for GridStates<'_> {
    type Item = (f64, f64, f64);

    fn next(&mut self) -> Option<(f64, f64, f64)> {
        let t = self.first + self.k as f64 * self.dt;
        let exact = self.k.is_multiple_of(GRID_ANCHOR);
        self.k += 1;
        let SpeedProfile::Drift { mean, waves } = self.profile else {
            return Some(self.profile.state(t));
        };
        let turned = (waves.iter().zip(&mut self.phasors).zip(&self.turns)).map(
            |((w, phasor), &(ts, tc))| {
                *phasor = if exact {
                    (w.omega * t + w.phase).sin_cos()
                } else {
                    let (s, c) = *phasor;
                    (s * tc + c * ts, c * tc - s * ts)
                };
                *phasor
            },
        );
        let phase_sines = self.phase_sines.iter().copied();
        Some(drift_state(*mean, t, waves, turned, phase_sines))
    }
}

/// A drift's (θ, Ω, Ω̇) at t (s) from each wave's (sin, cos) of ω t + φ
/// and its sin φ: θ = Ω̄ (t + Σ a/ω (sin(ω t + φ) − sin φ)),
/// Ω = Ω̄ (1 + Σ a cos(ω t + φ)), Ω̇ = −Ω̄ Σ a ω sin(ω t + φ).
fn drift_state(
    mean: f64,
    t: f64,
    waves: &[Wave],
    phasors: impl Iterator<Item = (f64, f64)>,
    phase_sines: impl Iterator<Item = f64>,
) -> (f64, f64, f64) {
    let (mut angle, mut speed, mut acceleration) = (t, 1.0, 0.0);
    for ((w, (sin, cos)), sin_phase) in waves.iter().zip(phasors).zip(phase_sines) {
        angle += w.amplitude / w.omega * (sin - sin_phase);
        speed += w.amplitude * cos;
        acceleration -= w.amplitude * w.omega * sin;
    }
    (mean * angle, mean * speed, mean * acceleration)
}

/// A checked speed profile of one spool.
///
/// ```
/// use rubsim::sim::speed::SpeedProfile;
/// // 0 → 100 rad/s over 10 s: after the ramp the shaft has turned 500 rad.
/// let p = SpeedProfile::table(vec![(0.0, 0.0), (10.0, 100.0)]);
/// assert!((p.angle(10.0) - 500.0).abs() < 1e-9);
/// assert_eq!(p.speed(20.0), 100.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedProfile {
    /// Ω (rad/s) at all times.
    Constant(f64),
    /// Piecewise linear through (t (s), Ω (rad/s)) points, held outside;
    /// `angles` holds θ at each point.
    Table {
        /// (t, Ω) points, t strictly increasing.
        points: Vec<(f64, f64)>,
        /// θ(t_i) (rad).
        angles: Vec<f64>,
    },
    /// Ω̄ (1 + Σ a_k cos(ω_k t + φ_k)).
    Drift {
        /// Set point Ω̄ (rad/s).
        mean: f64,
        /// The sinusoids.
        waves: Vec<Wave>,
    },
}

impl SpeedProfile {
    /// Piecewise linear through (t (s), Ω (rad/s)) points (t strictly
    /// increasing, at least one point), held before the first and after
    /// the last.
    pub fn table(points: Vec<(f64, f64)>) -> SpeedProfile {
        // θ from the first point on; shifted so θ(0) = 0 below.
        let mut angles = vec![0.0];
        for w in points.windows(2) {
            let ((ta, wa), (tb, wb)) = (w[0], w[1]);
            angles.push(angles[angles.len() - 1] + 0.5 * (wa + wb) * (tb - ta));
        }
        let mut p = SpeedProfile::Table { points, angles };
        let at_zero = p.angle(0.0);
        if let SpeedProfile::Table { angles, .. } = &mut p {
            angles.iter_mut().for_each(|a| *a -= at_zero);
        }
        p
    }

    /// The largest relative excursion |Ω/Ω̄ − 1| (1) of any drift of RMS
    /// `relative` (1), whatever its seed: its sinusoids all in phase,
    /// √(2 × 16) × `relative` (5.7 × the RMS).
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let drift = SpeedProfile::drift(300.0, 0.005, 2.0, 7);
    /// let peak = SpeedProfile::drift_peak(0.005);
    /// assert!((peak - 0.005 * 32f64.sqrt()).abs() < 1e-15);
    /// assert!((0..20_000).all(|k| (drift.speed(k as f64 * 1e-3) / 300.0 - 1.0).abs() <= peak));
    /// ```
    pub fn drift_peak(relative: f64) -> f64 {
        relative * (2.0 * DRIFT_COMPONENTS as f64).sqrt()
    }

    /// A drift around Ω̄ (rad/s) of RMS `relative` (1) over (0,
    /// `bandwidth_hz`], from `seed`: frequencies one per equal sub-band at
    /// a random place in it, phases uniform.
    pub fn drift(mean: f64, relative: f64, bandwidth_hz: f64, seed: u64) -> SpeedProfile {
        let mut rng = StdRng::seed_from_u64(seed);
        let amplitude = relative * (2.0 / DRIFT_COMPONENTS as f64).sqrt();
        let waves = (0..DRIFT_COMPONENTS)
            .map(|k| {
                let place: f64 = rng.random();
                let phase: f64 = rng.random();
                Wave {
                    amplitude,
                    omega: TAU * bandwidth_hz * (k as f64 + 1.0 - place) / DRIFT_COMPONENTS as f64,
                    phase: TAU * phase,
                }
            })
            .collect();
        SpeedProfile::Drift { mean, waves }
    }

    /// The same profile with every speed times `factor` (1): the outer
    /// spool at a constant ratio κ.
    pub fn scaled(&self, factor: f64) -> SpeedProfile {
        match self {
            SpeedProfile::Constant(w) => SpeedProfile::Constant(factor * w),
            SpeedProfile::Table { points, angles } => SpeedProfile::Table {
                points: points.iter().map(|(t, w)| (*t, factor * w)).collect(),
                angles: angles.iter().map(|a| factor * a).collect(),
            },
            SpeedProfile::Drift { mean, waves } => SpeedProfile::Drift {
                mean: factor * mean,
                waves: waves.clone(),
            },
        }
    }

    /// Whether the speed never changes.
    pub fn is_constant(&self) -> bool {
        matches!(self, SpeedProfile::Constant(_))
    }

    /// Times (s) where the acceleration jumps: a table's points (none for
    /// a constant speed or a drift, whose acceleration is smooth).
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let ramp = SpeedProfile::table(vec![(0.5, 100.0), (2.0, 200.0)]);
    /// assert_eq!(ramp.kinks().collect::<Vec<_>>(), [0.5, 2.0]);
    /// assert_eq!(SpeedProfile::Constant(100.0).kinks().count(), 0);
    /// ```
    pub fn kinks(&self) -> impl Iterator<Item = f64> + '_ {
        let points = match self {
            SpeedProfile::Table { points, .. } => points.as_slice(),
            _ => &[],
        };
        points.iter().map(|p| p.0)
    }

    /// The table segment holding t: `None` before the first point, else
    /// the index of the point at or before t.
    fn segment(points: &[(f64, f64)], t: f64) -> Option<usize> {
        points.iter().rposition(|p| p.0 <= t)
    }

    /// Ω(t) (rad/s).
    pub fn speed(&self, t: f64) -> f64 {
        match self {
            SpeedProfile::Constant(w) => *w,
            SpeedProfile::Table { points, .. } => match Self::segment(points, t) {
                None => points[0].1,
                Some(k) if k + 1 == points.len() => points[k].1,
                Some(k) => {
                    let ((ta, wa), (tb, wb)) = (points[k], points[k + 1]);
                    wa + (wb - wa) * (t - ta) / (tb - ta)
                }
            },
            SpeedProfile::Drift { mean, waves } => {
                mean * (1.0
                    + (waves.iter())
                        .map(|w| w.amplitude * (w.omega * t + w.phase).cos())
                        .sum::<f64>())
            }
        }
    }

    /// Ω̇(t) (rad/s²); at a table point, the rate of the segment after it.
    pub fn acceleration(&self, t: f64) -> f64 {
        match self {
            SpeedProfile::Constant(_) => 0.0,
            SpeedProfile::Table { points, .. } => Self::rate(points, Self::segment(points, t)),
            SpeedProfile::Drift { mean, waves } => {
                -mean
                    * (waves.iter())
                        .map(|w| w.amplitude * w.omega * (w.omega * t + w.phase).sin())
                        .sum::<f64>()
            }
        }
    }

    /// Ω̇ just before t (rad/s²): at a table point, the rate of the segment
    /// ending there (where [`Self::acceleration`] gives the one after).
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let ramp = SpeedProfile::table(vec![(0.0, 100.0), (2.0, 200.0)]);
    /// assert_eq!((ramp.acceleration_before(2.0), ramp.acceleration(2.0)), (50.0, 0.0));
    /// ```
    pub fn acceleration_before(&self, t: f64) -> f64 {
        match self {
            SpeedProfile::Table { points, .. } => {
                Self::rate(points, points.iter().rposition(|p| p.0 < t))
            }
            _ => self.acceleration(t),
        }
    }

    /// The rate (rad/s²) of table segment `k` (from point k to k + 1); 0
    /// before the first point and after the last.
    fn rate(points: &[(f64, f64)], k: Option<usize>) -> f64 {
        match k {
            Some(k) if k + 1 < points.len() => {
                let ((ta, wa), (tb, wb)) = (points[k], points[k + 1]);
                (wb - wa) / (tb - ta)
            }
            _ => 0.0,
        }
    }

    /// θ(t) = ∫₀ᵗ Ω dt (rad), exact.
    pub fn angle(&self, t: f64) -> f64 {
        match self {
            SpeedProfile::Constant(w) => w * t,
            SpeedProfile::Table { points, angles } => {
                let k = Self::segment(points, t).unwrap_or(0);
                let (ta, wa) = points[k];
                angles[k] + 0.5 * (wa + self.speed(t)) * (t - ta)
            }
            SpeedProfile::Drift { mean, waves } => {
                mean * (t
                    + (waves.iter())
                        .map(|w| {
                            w.amplitude / w.omega * ((w.omega * t + w.phase).sin() - w.phase.sin())
                        })
                        .sum::<f64>())
            }
        }
    }

    /// θ(t) (rad), Ω(t) (rad/s) and Ω̇(t) (rad/s²) together: for a drift,
    /// one sine and cosine per wave instead of one per wave for each.
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let drift = SpeedProfile::drift(300.0, 0.01, 2.0, 7);
    /// let (theta, omega, alpha) = drift.state(0.3);
    /// assert!((theta - drift.angle(0.3)).abs() < 1e-12);
    /// assert!((omega - drift.speed(0.3)).abs() < 1e-12);
    /// assert!((alpha - drift.acceleration(0.3)).abs() < 1e-12);
    /// ```
    pub fn state(&self, t: f64) -> (f64, f64, f64) {
        match self {
            SpeedProfile::Drift { mean, waves } => {
                let phasors = waves.iter().map(|w| (w.omega * t + w.phase).sin_cos());
                drift_state(
                    *mean,
                    t,
                    waves,
                    phasors,
                    waves.iter().map(|w| w.phase.sin()),
                )
            }
            _ => (self.angle(t), self.speed(t), self.acceleration(t)),
        }
    }

    /// (θ, Ω, Ω̇) as [`SpeedProfile::state`] at t_k = `first` + k `dt`
    /// (s), k = 0, 1, …: for a drift each wave's phasor is turned by its
    /// fixed rotation e^{iω dt} per step and taken exactly every
    /// [`GRID_ANCHOR`] steps, a complex product per wave a step instead of
    /// a sine and a cosine (within 1e-13 of `state`: rounding over at most
    /// 64 products).
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let drift = SpeedProfile::drift(300.0, 0.01, 2.0, 7);
    /// for (k, (theta, omega, alpha)) in drift.states_on(0.1, 1e-5).take(1000).enumerate() {
    ///     let (a, w, b) = drift.state(0.1 + k as f64 * 1e-5);
    ///     assert!((theta - a).abs() < 1e-12 && (omega - w).abs() < 1e-12 && (alpha - b).abs() < 1e-10);
    /// }
    /// ```
    pub fn states_on(&self, first: f64, dt: f64) -> GridStates<'_> {
        let (turns, phase_sines) = match self {
            SpeedProfile::Drift { waves, .. } => (
                (waves.iter()).map(|w| (w.omega * dt).sin_cos()).collect(),
                (waves.iter()).map(|w| w.phase.sin()).collect(),
            ),
            _ => (Vec::new(), Vec::new()),
        };
        GridStates {
            profile: self,
            first,
            dt,
            k: 0,
            phasors: vec![(0.0, 0.0); turns.len()],
            turns,
            phase_sines,
        }
    }

    /// Ω at `count` samples k / `rate_hz` (s), in rpm: a speed channel.
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let ramp = SpeedProfile::table(vec![(0.0, 0.0), (1.0, 2.0 * std::f64::consts::PI)]);
    /// let rpm = ramp.rpm_samples(2.0, 3);
    /// assert!(rpm.iter().zip([0.0, 30.0, 60.0]).all(|(a, b)| (a - b).abs() < 1e-12));
    /// ```
    pub fn rpm_samples(&self, rate_hz: f64, count: usize) -> Vec<f64> {
        (0..count)
            .map(|k| rpm_from_rad_per_s(self.speed(k as f64 / rate_hz)))
            .collect()
    }

    /// The time (s) at which the angle has grown by `turn` (rad, > 0) from
    /// its value at `t` (s): Newton's method on θ(t') − θ(t) − turn from
    /// t + turn / Ω(t) (one step at a constant speed).
    ///
    /// ```
    /// use rubsim::sim::speed::SpeedProfile;
    /// let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
    /// let t = ramp.time_after(0.2, 30.0);
    /// assert!((ramp.angle(t) - ramp.angle(0.2) - 30.0).abs() < 1e-9);
    /// ```
    pub fn time_after(&self, t: f64, turn: f64) -> f64 {
        let target = self.angle(t) + turn;
        let mut next = t + turn / self.speed(t);
        for _ in 0..16 {
            let miss = self.angle(next) - target;
            if miss.abs() <= 1e-13 * target.abs().max(1.0) {
                break;
            }
            next -= miss / self.speed(next);
        }
        next
    }

    /// An upper bound of |Ω̇| over all time (rad/s²): the steepest table
    /// segment, or Ω̄ Σ a_k ω_k for a drift.
    pub fn max_acceleration(&self) -> f64 {
        match self {
            SpeedProfile::Constant(_) => 0.0,
            SpeedProfile::Table { points, .. } => (points.windows(2))
                .map(|w| ((w[1].1 - w[0].1) / (w[1].0 - w[0].0)).abs())
                .fold(0.0, f64::max),
            SpeedProfile::Drift { mean, waves } => {
                mean * waves.iter().map(|w| w.amplitude * w.omega).sum::<f64>()
            }
        }
    }

    /// The lowest and highest speed over [from, to] (s) (rad/s): exact for
    /// constant and table profiles, sampled at 1/64 of the fastest drift
    /// period for a drift.
    pub fn range(&self, from: f64, to: f64) -> (f64, f64) {
        let samples: Vec<f64> = match self {
            SpeedProfile::Constant(w) => vec![*w],
            SpeedProfile::Table { points, .. } => (points.iter())
                .filter(|p| p.0 > from && p.0 < to)
                .map(|p| p.1)
                .chain([self.speed(from), self.speed(to)])
                .collect(),
            SpeedProfile::Drift { waves, .. } => {
                let fastest = waves.iter().map(|w| w.omega).fold(0.0, f64::max);
                let dt = TAU / fastest / 64.0;
                let n = ((to - from) / dt).ceil().max(1.0) as usize;
                (0..=n)
                    .map(|k| self.speed(from + (to - from) * k as f64 / n as f64))
                    .collect()
            }
        };
        samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), w| {
                (lo.min(*w), hi.max(*w))
            })
    }
}

/// The speeds of both spools: the outer locked to the inner at a
/// constant ratio κ (the paper's Ω2 = κ Ω1), or on a profile of its own.
///
/// ```
/// use rubsim::sim::speed::{SpeedProfile, SpoolSpeeds};
/// use rubsim::sim::excitation::SpoolRef;
/// let s = SpoolSpeeds::at_ratio(SpeedProfile::Constant(100.0), 1.5);
/// assert_eq!(s.speed(SpoolRef::Outer, 3.0), 150.0);
/// // The outer spool held at 150 rad/s while the inner runs up: κ falls.
/// let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
/// let s = SpoolSpeeds::free(ramp, SpeedProfile::Constant(150.0));
/// assert_eq!(s.locked_ratio, None);
/// assert_eq!(s.speed(SpoolRef::Outer, 1.0) / s.speed(SpoolRef::Inner, 1.0), 0.75);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SpoolSpeeds {
    /// Inner spool Ω1(t).
    pub inner: SpeedProfile,
    /// Outer spool Ω2(t).
    pub outer: SpeedProfile,
    /// κ (1) when the outer spool is locked to the inner (Ω2 = κ Ω1 at
    /// every t): then the modes depend on Ω1 alone and an outer-spool
    /// force is a multiple κ of the inner angle. `None`: its own profile.
    pub locked_ratio: Option<f64>,
}

impl SpoolSpeeds {
    /// The outer spool at the constant ratio κ = Ω2/Ω1 (1).
    pub fn at_ratio(inner: SpeedProfile, ratio: f64) -> SpoolSpeeds {
        SpoolSpeeds {
            outer: inner.scaled(ratio),
            inner,
            locked_ratio: Some(ratio),
        }
    }

    /// Each spool on its own profile.
    pub fn free(inner: SpeedProfile, outer: SpeedProfile) -> SpoolSpeeds {
        SpoolSpeeds {
            inner,
            outer,
            locked_ratio: None,
        }
    }

    /// The profiles the modes move with: the inner alone when the outer
    /// spool is locked to it, else both (inner, outer).
    pub fn independent(&self) -> Vec<&SpeedProfile> {
        match self.locked_ratio {
            Some(_) => vec![&self.inner],
            None => vec![&self.inner, &self.outer],
        }
    }

    /// Both speeds (Ω1, Ω2) at t (s) (rad/s), a locked outer spool's as κ
    /// Ω1 (the product the modes at Ω1 and κ take, not its own profile's
    /// rounding).
    pub fn reference(&self, t: f64) -> [f64; 2] {
        let inner = self.inner.speed(t);
        match self.locked_ratio {
            Some(ratio) => [inner, ratio * inner],
            None => [inner, self.outer.speed(t)],
        }
    }

    /// Whether neither spool's speed changes.
    pub fn is_constant(&self) -> bool {
        self.inner.is_constant() && self.outer.is_constant()
    }

    /// The profile of a spool.
    pub fn of(&self, spool: super::excitation::SpoolRef) -> &SpeedProfile {
        match spool {
            super::excitation::SpoolRef::Inner => &self.inner,
            super::excitation::SpoolRef::Outer => &self.outer,
        }
    }

    /// Ω of a spool at t (s) (rad/s).
    pub fn speed(&self, spool: super::excitation::SpoolRef, t: f64) -> f64 {
        self.of(spool).speed(t)
    }
}

/// Checks the profile `spec` of the file's `field` (`operating.profile`,
/// named in errors); `set_rpm` is the set point a drift varies around
/// (rpm).
pub(crate) fn check_profile(
    c: &Checker,
    field: &str,
    spec: &ProfileSpec,
    set_rpm: f64,
) -> Result<SpeedProfile, InputError> {
    let speed = |at: &str, rpm: f64| {
        c.within(
            &format!("{field}.{at}"),
            rpm,
            0.0,
            f64::MAX,
            "a finite speed ≥ 0 (rpm)",
        )
        .map(|()| rad_per_s_from_rpm(rpm))
    };
    match spec {
        ProfileSpec::Ramp {
            from_rpm,
            to_rpm,
            start_s,
            end_s,
        } => {
            let from = speed("from_rpm", *from_rpm)?;
            let to = speed("to_rpm", *to_rpm)?;
            c.finite(&format!("{field}.start_s"), *start_s)?;
            c.finite(&format!("{field}.end_s"), *end_s)?;
            if end_s <= start_s {
                return Err(c.fail(
                    &format!("{field}.end_s"),
                    &crate::input::number(*end_s),
                    &format!("a time after {field}.start_s = {start_s} s"),
                ));
            }
            Ok(SpeedProfile::table(vec![(*start_s, from), (*end_s, to)]))
        }
        ProfileSpec::Table { points } => {
            if points.is_empty() {
                return Err(c.fail(&format!("{field}.points"), "[]", "at least one point"));
            }
            let mut checked = Vec::with_capacity(points.len());
            for (i, [t, rpm]) in points.iter().enumerate() {
                c.finite(&format!("{field}.points[{i}][0]"), *t)?;
                if i > 0 && *t <= points[i - 1][0] {
                    return Err(c.fail(
                        &format!("{field}.points[{i}][0]"),
                        &crate::input::number(*t),
                        &format!(
                            "a time after the previous point's ({} s): times strictly increasing",
                            points[i - 1][0]
                        ),
                    ));
                }
                checked.push((*t, speed(&format!("points[{i}][1]"), *rpm)?));
            }
            Ok(SpeedProfile::table(checked))
        }
        ProfileSpec::Drift {
            percent,
            bandwidth_hz,
            seed,
        } => {
            c.within(
                &format!("{field}.percent"),
                *percent,
                f64::MIN_POSITIVE,
                MAX_DRIFT_PERCENT,
                "0 < percent ≤ 10 (RMS, % of the set point)",
            )?;
            c.positive(&format!("{field}.bandwidth_hz"), *bandwidth_hz, "Hz")?;
            Ok(SpeedProfile::drift(
                rad_per_s_from_rpm(set_rpm),
                percent / 100.0,
                *bandwidth_hz,
                *seed,
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A recording's worth of rotations (3.2 s at the rub's 9.8 µs step):
    /// the turned phasors stay on the closed form, anchors or not.
    #[test]
    fn grid_states_follow_the_closed_form_over_a_recording() {
        let drift = SpeedProfile::drift(450.0, 0.005, 2.0, 11);
        let (first, dt) = (-1.2, 9.765625e-6);
        let mut worst = [0.0_f64; 3];
        for (k, got) in drift.states_on(first, dt).take(330_000).enumerate() {
            let want = drift.state(first + k as f64 * dt);
            let errors = [got.0 - want.0, got.1 - want.1, got.2 - want.2];
            for (w, e) in worst.iter_mut().zip(errors) {
                *w = w.max(e.abs());
            }
        }
        // Relative to the angle's size (≈ 1400 rad), the speed and the
        // largest acceleration (mean · Σ a ω ≈ 64 rad/s²).
        assert!(worst[0] < 1e-13 * 1400.0, "angle {worst:?}");
        assert!(worst[1] < 1e-13 * 450.0, "speed {worst:?}");
        assert!(worst[2] < 1e-13 * 64.0, "acceleration {worst:?}");
    }

    /// θ by the trapezoidal rule at a fine step, against the closed form.
    fn check_angle(p: &SpeedProfile, from: f64, to: f64) {
        let n = 200_000;
        let h = (to - from) / n as f64;
        let mut theta = p.angle(from);
        for k in 0..n {
            let t = from + k as f64 * h;
            theta += 0.5 * h * (p.speed(t) + p.speed(t + h));
        }
        let scale = p.angle(to).abs().max(1.0);
        assert!(
            (theta - p.angle(to)).abs() < 1e-7 * scale,
            "{theta} vs {}",
            p.angle(to)
        );
    }

    #[test]
    fn angles_are_the_integral_of_the_speed() {
        check_angle(
            &SpeedProfile::table(vec![(-1.0, 10.0), (2.0, 50.0), (3.0, 20.0)]),
            -3.0,
            5.0,
        );
        check_angle(&SpeedProfile::drift(300.0, 0.02, 2.0, 7), -1.0, 10.0);
        let p = SpeedProfile::table(vec![(1.0, 10.0), (2.0, 50.0)]);
        assert_eq!(p.angle(0.0), 0.0);
        assert!((p.angle(3.0) - (10.0 + 30.0 + 50.0)).abs() < 1e-12);
    }

    #[test]
    fn acceleration_is_the_derivative_of_the_speed() {
        let p = SpeedProfile::drift(300.0, 0.05, 3.0, 11);
        let h = 1e-5;
        for t in [0.0, 0.37, 4.2] {
            let numeric = (p.speed(t + h) - p.speed(t - h)) / (2.0 * h);
            assert!((numeric - p.acceleration(t)).abs() < 1e-6 * p.acceleration(t).abs().max(1.0));
        }
        let r = SpeedProfile::table(vec![(0.0, 0.0), (4.0, 100.0)]);
        assert_eq!(r.acceleration(1.0), 25.0);
        assert_eq!(r.acceleration(5.0), 0.0);
    }

    #[test]
    fn a_drift_has_its_rms_and_is_reproducible() {
        let p = SpeedProfile::drift(100.0, 0.03, 1.0, 5);
        assert_eq!(p, SpeedProfile::drift(100.0, 0.03, 1.0, 5));
        assert_ne!(p, SpeedProfile::drift(100.0, 0.03, 1.0, 6));
        // Over 200 s (≥ 12 periods of the slowest wave) the RMS of the
        // relative drift is √(Σ a²/2) = 3 % within the beat of the waves.
        let n = 200_000;
        let ms: f64 = (0..n)
            .map(|k| (p.speed(k as f64 * 1e-3) / 100.0 - 1.0).powi(2))
            .sum::<f64>()
            / n as f64;
        assert!((ms.sqrt() - 0.03).abs() < 0.003, "{}", ms.sqrt());
    }
}
