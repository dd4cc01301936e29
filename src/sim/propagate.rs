//! The linear part of a run under a changing speed: the closed form of
//! `sim::linear` needs one speed, so here the response is propagated step
//! by step in the complex state-space modes of the reduced system
//! (`ComplexModes`: diagonal, so a step costs O(2r) per force). The speed
//! is taken piecewise constant: the run is cut into [`Segment`]s over which
//! Ω1 stays within a tolerance of the segment's reference speed, the modes
//! are re-derived at each, and the state crosses from one set of modes to
//! the next through the physical state z = [S q, q̇] (η' = V'⁻¹ V η).
//!
//! Speed-locked forces (unbalance with its angular-acceleration term,
//! tones, bows, static loads) are integrated per step exactly for a force
//! e^{iνs}(G_n + (G̃_{n+1} − G_n) s/h): ν the force's frequency at the
//! segment's speed, G its slowly varying complex amplitude times the phase
//! left after ν (linear across the step, so exact at constant speed). The
//! state starts on the steady orbit at the first step's speed, so there is
//! no start-up transient, or at rest (`integration.initial_state`).

use nalgebra::Complex;

use super::SimError;
use super::excitation::{ForceDirection, Phasor};
use super::linear::{Grid, Output};
use super::scenario::{InitialState, Quantity, Scenario};
use super::speed::SpeedProfile;
use crate::modal::{ComplexModes, ReducedSystem};
use crate::model::DOF_PER_NODE;

type C = Complex<f64>;

/// A stretch of steps run with the modes (and Newmark matrix) at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// First step of the segment (0-based: step k ends at grid sample k).
    pub first_step: usize,
    /// Reference inner speed Ω1 (rad/s): the mean of the segment's steps'
    /// mid-step speeds, so a segment of a steady ramp is centred and a long
    /// hold is run at its own speed.
    pub speed: f64,
}

/// Cuts the steps of `grid` (step k from `first_time + (k − 1) dt` to
/// `first_time + k dt`, s) into segments whose inner speeds span at most
/// 2 × `tolerance` (rad/s): every step's speed is within 2 × `tolerance`
/// of its segment's reference, and within `tolerance` on a steady ramp.
///
/// ```
/// use rubsim::sim::linear::Grid;
/// use rubsim::sim::propagate::segments;
/// use rubsim::sim::speed::SpeedProfile;
/// // 100 → 200 rad/s over 1 s in 1 ms steps, re-derived every 1 rad/s.
/// let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
/// let grid = Grid { first_time: 0.001, dt: 0.001, len: 1000 };
/// let cut = segments(&ramp, grid, 0.5);
/// assert_eq!(cut.len(), 100);
/// assert!((cut[0].speed - 100.5).abs() < 1e-9);
/// ```
pub fn segments(profile: &SpeedProfile, grid: Grid, tolerance: f64) -> Vec<Segment> {
    let width = 2.0 * tolerance;
    let at = |k: usize| profile.speed(grid.first_time + (k as f64 - 1.0) * grid.dt);
    let mid = |k: usize| profile.speed(grid.first_time + (k as f64 - 0.5) * grid.dt);
    let mut out = Vec::new();
    let (mut first, mut lo, mut hi, mut sum) = (0, at(0), at(0), 0.0);
    for k in 0..grid.len {
        let w = at(k + 1);
        if w.max(hi) - w.min(lo) > width && k > first {
            out.push(Segment {
                first_step: first,
                speed: sum / (k - first) as f64,
            });
            (first, lo, hi, sum) = (k, at(k), at(k), 0.0);
        }
        (lo, hi, sum) = (lo.min(w), hi.max(w), sum + mid(k));
    }
    out.push(Segment {
        first_step: first,
        speed: sum / (grid.len - first).max(1) as f64,
    });
    out
}

/// A force locked to the inner spool's angle: Re(F̂ a(t) e^{i·order·θ1(t)})
/// on a set of DOF, with a(t) = ω² − iω̇ (ω = order Ω1) for an unbalance
/// (its centrifugal and angular-acceleration parts:
/// m e (ω² (cos φ, sin φ) + ω̇ (sin φ, −cos φ)) for a mass at angle φ) and
/// a = 1 otherwise.
#[derive(Debug, Clone)]
pub(crate) struct LockedForce {
    /// (global DOF, F̂ (N, or kg·m for an unbalance)) pairs.
    pub forces: Vec<(usize, C)>,
    /// Multiple of the inner spool's angle (1).
    pub order: f64,
    /// Whether a(t) = ω² − iω̇ (an unbalance).
    pub inertial: bool,
}

impl LockedForce {
    /// a(t) e^{i·order·θ1(t)} (1/s² for an unbalance, else 1), from
    /// (θ1, Ω1, Ω̇1) at t ([`SpeedProfile::state`]).
    fn amplitude(&self, (angle, speed, acceleration): (f64, f64, f64)) -> C {
        let phase = C::from_polar(1.0, self.order * angle);
        if self.inertial {
            let w = self.order * speed;
            phase * C::new(w * w, -self.order * acceleration)
        } else {
            phase
        }
    }
}

/// Every speed-locked force of `s`, its speed ratio κ constant: the
/// unbalances, the tones (and their sidebands), the loose mounts' static
/// loads (order 0) and the bows.
pub(crate) fn locked_forces(s: &Scenario) -> Vec<LockedForce> {
    let plain = |p: Phasor| LockedForce {
        order: p.omega,
        forces: p.forces,
        inertial: false,
    };
    let unbalance = s.unbalance.iter().map(|u| LockedForce {
        inertial: true,
        ..plain(Phasor::new(
            u.node,
            u.speed_factor,
            u.moment,
            u.phase,
            ForceDirection::Forward,
        ))
    });
    // At unit inner speed a phasor's ω is its order.
    let tones = (s.tones.iter()).flat_map(|t| t.phasors(1.0, s.ratio).into_iter().map(plain));
    let preloads = (s.loose_mounts.iter())
        .filter(|m| m.preload != [0.0; 2])
        .map(|m| LockedForce {
            forces: (0..2)
                .map(|d| (DOF_PER_NODE * m.node + d, C::new(m.preload[d], 0.0)))
                .collect(),
            order: 0.0,
            inertial: false,
        });
    let bows = (s.bows.iter()).map(|b| plain(b.phasor(&s.model, 1.0)));
    unbalance.chain(tones).chain(preloads).chain(bows).collect()
}

/// The step integrals of a mode λ under a force e^{iνs} (1, s/h) over a
/// step h (s): ∫₀ʰ e^{λ(h−s)} e^{iνs} (1, s/h) ds, written with
/// e^{λh} eˣ = e^{iνh} (x = (iν − λ)h) so neither overflows, and by their
/// series near x = 0 where the closed forms cancel.
fn step_integrals(lambda: C, nu: f64, h: f64) -> (C, C) {
    let x = (C::new(0.0, nu) - lambda) * h;
    let decay = (lambda * h).exp();
    if x.norm() < 1e-3 {
        (
            decay * h * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x / 24.0))),
            decay * h * (0.5 + x * (1.0 / 3.0 + x * (0.125 + x / 30.0))),
        )
    } else {
        let turn = C::from_polar(1.0, nu * h);
        (
            h * (turn - decay) / x,
            h * (turn * (x - 1.0) + decay) / (x * x),
        )
    }
}

/// One segment's modes and per-step coefficients.
struct Stage {
    modes: ComplexModes,
    /// e^{λh} per mode.
    decay: Vec<C>,
    /// Per force: its frequency ν at the segment's speed (rad/s), and per
    /// mode b I0 and b I1/h (b its participation).
    kernels: Vec<(f64, Vec<C>, Vec<C>)>,
    /// Per output: its observation per mode (acceleration: c V_vel λ).
    observation: Vec<Vec<C>>,
}

impl Stage {
    fn new(
        s: &Scenario,
        reduced: &ReducedSystem,
        forces: &[(Vec<f64>, Vec<f64>)],
        locked: &[LockedForce],
        outputs: &[Output],
        speed: f64,
        h: f64,
    ) -> Result<Stage, SimError> {
        let modes = ComplexModes::new_sequential(reduced, speed, s.ratio)
            .map_err(|e| SimError::Modal(format!("scenario {}: {e}", s.name)))?;
        let lambda = modes.eigenvalues().to_vec();
        let kernels = (forces.iter().zip(locked))
            .map(|((re, im), l)| {
                let nu = l.order * speed;
                let (pr, pi) = (modes.participation_of(re), modes.participation_of(im));
                let (mut a, mut b) = (Vec::new(), Vec::new());
                for (k, l) in lambda.iter().enumerate() {
                    let p = pr[k] + C::new(0.0, 1.0) * pi[k];
                    let (i0, i1) = step_integrals(*l, nu, h);
                    a.push(p * i0);
                    b.push(p * i1);
                }
                (nu, a, b)
            })
            .collect();
        let observation = outputs.iter().map(|o| o.observation(&modes)).collect();
        Ok(Stage {
            decay: lambda.iter().map(|l| (l * h).exp()).collect(),
            modes,
            kernels,
            observation,
        })
    }

    /// The steady modal state under forces of complex amplitudes `g` at
    /// frequencies ν (rad/s): η_k = Σ b_k G / (iν − λ_k).
    fn steady(&self, forces: &[(Vec<f64>, Vec<f64>)], g: &[C], nus: &[f64]) -> Vec<C> {
        let lambda = self.modes.eigenvalues();
        let mut eta = vec![C::new(0.0, 0.0); lambda.len()];
        for (((re, im), g), nu) in forces.iter().zip(g).zip(nus) {
            let (pr, pi) = (
                self.modes.participation_of(re),
                self.modes.participation_of(im),
            );
            for (k, l) in lambda.iter().enumerate() {
                eta[k] += (pr[k] + C::new(0.0, 1.0) * pi[k]) * g / (C::new(0.0, *nu) - l);
            }
        }
        eta
    }

    /// η carried into `next`'s modes: V'⁻¹ V η.
    fn carry(&self, next: &Stage, eta: &[C]) -> Vec<C> {
        let (v, w) = (self.modes.state_vectors(), next.modes.state_inverse());
        let n = eta.len();
        let z: Vec<C> = (0..n)
            .map(|i| (0..n).map(|k| v[(i, k)] * eta[k]).sum())
            .collect();
        (0..n)
            .map(|i| (0..n).map(|k| w[(i, k)] * z[k]).sum())
            .collect()
    }
}

/// The linear response of `s` at `outputs` on `grid`, under the inner
/// speed profile `s.profile`, in `segments`: one series per output (its
/// samples `from..len`), in SI units; a non-finite sample is a blow-up
/// (nothing is written). Speed-locked forces are propagated; the engine
/// background (a stationary force whatever the speed) and the transient
/// forces (their timing and rotation from the speed profile) are added as
/// their periodic response with the modes frozen at the run's mean speed
/// ([`background_speed`]).
pub(crate) fn response(
    s: &Scenario,
    reduced: &ReducedSystem,
    grid: Grid,
    outputs: &[Output],
    segments: &[Segment],
) -> Result<Vec<Vec<f64>>, SimError> {
    let speeds = s.speeds();
    let profile = &speeds.inner;
    let h = grid.dt;
    let locked = locked_forces(s);
    let phi = reduced.basis();
    let r = reduced.size();
    // Φᵀ F̂ of each force, real and imaginary parts.
    let forces: Vec<(Vec<f64>, Vec<f64>)> = (locked.iter())
        .map(|l| {
            let modal =
                |j: usize| -> C { l.forces.iter().map(|(dof, f)| f * phi[(*dof, j)]).sum() };
            let m: Vec<C> = (0..r).map(modal).collect();
            (
                m.iter().map(|c| c.re).collect(),
                m.iter().map(|c| c.im).collect(),
            )
        })
        .collect();
    // c Φᵀ F̂: the direct part of an acceleration (q̈ = … + Φᵀ f).
    let feedthrough: Vec<Vec<C>> = (outputs.iter())
        .map(|o| {
            (forces.iter())
                .map(|(re, im)| {
                    let dot = |x: &[f64]| o.row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
                    C::new(dot(re), dot(im))
                })
                .collect()
        })
        .collect();
    let amplitudes = |t: f64| -> Vec<C> {
        let state = profile.state(t);
        locked.iter().map(|l| l.amplitude(state)).collect()
    };
    let mut series: Vec<Vec<f64>> = (outputs.iter())
        .map(|o| vec![0.0; grid.len.saturating_sub(o.from)])
        .collect();
    let stage_at = |speed| Stage::new(s, reduced, &forces, &locked, outputs, speed, h);
    let mut stage = stage_at(segments[0].speed)?;
    let start = grid.first_time - h;
    let mut g = amplitudes(start);
    let nus: Vec<f64> = (locked.iter())
        .map(|l| l.order * profile.speed(start))
        .collect();
    let mut eta = match s.integration.initial_state {
        InitialState::Steady => stage.steady(&forces, &g, &nus),
        InitialState::Rest => vec![C::new(0.0, 0.0); stage.decay.len()],
    };
    let mut next_segment = 1;
    for k in 0..grid.len {
        if segments
            .get(next_segment)
            .is_some_and(|sg| sg.first_step == k)
        {
            let next = stage_at(segments[next_segment].speed)?;
            eta = stage.carry(&next, &eta);
            stage = next;
            next_segment += 1;
        }
        let t = grid.first_time + k as f64 * h;
        let g_next = amplitudes(t);
        for (e, d) in eta.iter_mut().zip(&stage.decay) {
            *e *= d;
        }
        for ((nu, a, b), (g0, g1)) in stage.kernels.iter().zip(g.iter().zip(&g_next)) {
            let delta = g1 * C::from_polar(1.0, -nu * h) - g0;
            for ((e, a), b) in eta.iter_mut().zip(a).zip(b) {
                *e += a * g0 + b * delta;
            }
        }
        g = g_next;
        for (((o, obs), out), direct) in (outputs.iter().zip(&stage.observation))
            .zip(series.iter_mut())
            .zip(&feedthrough)
        {
            if k < o.from {
                continue;
            }
            let mut y: f64 = obs
                .iter()
                .zip(&eta)
                .map(|(c, e)| c.re * e.re - c.im * e.im)
                .sum();
            if o.quantity == Quantity::Acceleration {
                y += direct.iter().zip(&g).map(|(d, g)| (d * g).re).sum::<f64>();
            }
            if !y.is_finite() {
                return Err(SimError::BlowUp {
                    scenario: s.name.clone(),
                    time_s: t,
                    detail: format!("linear response {y}"),
                });
            }
            out[k - o.from] = y;
        }
    }
    if !(s.background.is_empty() && s.transients.is_empty()) {
        let spin = background_speed(profile, grid);
        let background = super::linear::spectral_response(s, reduced, grid, outputs, spin)?;
        for (out, b) in series.iter_mut().zip(background) {
            out.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
    }
    Ok(series)
}

/// The inner speed (rad/s) at which the response to the background and
/// transient forces is taken under a changing speed: the mean over the
/// grid, Δθ / Δt. The forces follow the profile; their transfer to the
/// casing depends on the speed only through the rotor's gyroscopic terms,
/// so the frozen speed is exact at a constant speed and, for a drift of a
/// few percent, off by what a few percent of speed moves the rotor modes
/// (docs/simulation.md gives the measured size); a run-up's background
/// does not follow the critical speeds.
///
/// ```
/// use rubsim::sim::linear::Grid;
/// use rubsim::sim::propagate::background_speed;
/// use rubsim::sim::speed::SpeedProfile;
/// let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
/// let grid = Grid { first_time: 0.0, dt: 0.001, len: 1001 };
/// assert!((background_speed(&ramp, grid) - 150.0).abs() < 1e-9);
/// ```
pub fn background_speed(profile: &SpeedProfile, grid: Grid) -> f64 {
    let (t0, t1) = (
        grid.first_time,
        grid.first_time + (grid.len.max(2) - 1) as f64 * grid.dt,
    );
    (profile.angle(t1) - profile.angle(t0)) / (t1 - t0)
}
