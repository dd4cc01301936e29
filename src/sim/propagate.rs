//! The linear part of a run under a changing speed: the closed form of
//! `sim::linear` needs one speed, so here the response is propagated step
//! by step in the complex state-space modes of the reduced system
//! (`ComplexModes`: diagonal). The speed is taken piecewise constant: the
//! run is cut into [`Segment`]s over which Ω1 (and Ω2, when the outer
//! spool has its own profile) stays within a tolerance of the segment's
//! reference speed, the modes are re-derived at each
//! (continued from the last decomposition while they can be:
//! `modal::continuation`), and the state crosses from one set of modes to
//! the next through the physical state z = [S q, q̇] (η' = V'⁻¹ V η). The
//! free part of the response is kept per conjugate pair of modes
//! ([`Lanes`]).
//!
//! Speed-locked forces (unbalance with its angular-acceleration term,
//! tones, bows, static loads) are e^{iν(t − t_s)} S(t): ν the force's
//! frequency at the segment's speed, S its slowly varying complex amplitude
//! (the phase left after ν), sampled at knots ([`KNOT_SPACING_S`] apart
//! and at the profile's kinks) and linear between them, so exact at a
//! constant speed. Their modal response is the particular one of a linear
//! S plus a free part that only decays: a step costs O(modes + forces) per
//! output, a knot O(forces × modes). The state starts on the steady orbit
//! at the first step's speed, so there is no start-up transient, or at
//! rest (`integration.initial_state`).

use nalgebra::Complex;

use super::SimError;
use super::excitation::{ForceDirection, Phasor, SpoolRef};
use super::linear::{Grid, Output};
use super::scenario::{InitialState, Quantity, Scenario};
use super::speed::{SpeedProfile, SpoolSpeeds};
use std::cell::RefCell;
use std::sync::Arc;

use crate::modal::{Anchor, Modes, NearModes, ReducedSystem};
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
    /// Reference outer speed Ω2 (rad/s): κ × `speed` with the outer spool
    /// locked to the inner, else its own mean as for `speed`.
    pub outer_speed: f64,
}

impl Segment {
    /// The reference speeds (Ω1, Ω2) (rad/s).
    pub fn speeds(&self) -> [f64; 2] {
        [self.speed, self.outer_speed]
    }
}

/// Cuts the steps of `grid` (step k from `first_time + (k − 1) dt` to
/// `first_time + k dt`, s) into segments whose spool speeds span at most
/// 2 × their `tolerance` (rad/s; inner, outer): every step's speed is
/// within 2 × the tolerance of its segment's reference, and within it on a
/// steady ramp. A locked outer spool moves with the inner (its tolerance
/// is not used).
///
/// ```
/// use rubsim::sim::linear::Grid;
/// use rubsim::sim::propagate::segments;
/// use rubsim::sim::speed::{SpeedProfile, SpoolSpeeds};
/// // 100 → 200 rad/s over 1 s in 1 ms steps, re-derived every 1 rad/s.
/// let ramp = SpeedProfile::table(vec![(0.0, 100.0), (1.0, 200.0)]);
/// let grid = Grid { first_time: 0.001, dt: 0.001, len: 1000 };
/// let cut = segments(&SpoolSpeeds::at_ratio(ramp.clone(), 1.5), grid, [0.5, 0.75]);
/// assert_eq!(cut.len(), 100);
/// assert!((cut[0].speed - 100.5).abs() < 1e-9);
/// assert!((cut[0].outer_speed - 150.75).abs() < 1e-9);
/// // The outer spool held at 150 rad/s: it never cuts, the inner does.
/// let held = SpoolSpeeds::free(ramp, SpeedProfile::table(vec![(0.0, 150.0)]));
/// assert_eq!(segments(&held, grid, [0.5, 0.75]).len(), 100);
/// ```
pub fn segments(speeds: &SpoolSpeeds, grid: Grid, tolerance: [f64; 2]) -> Vec<Segment> {
    let spools = speeds.independent();
    // Per spool, step k's start and middle speeds, k = 0, 1, … (the start
    // of step k is the end of step k − 1).
    let on = |offset: f64| -> Vec<_> {
        let first = grid.first_time - offset * grid.dt;
        (spools.iter())
            .map(|p| p.states_on(first, grid.dt).map(|s| s.1))
            .collect()
    };
    let (mut starts, mut mids) = (on(1.0), on(0.5));
    let mut w: Vec<f64> = starts
        .iter_mut()
        .map(|s| s.next().expect("an endless grid"))
        .collect();
    // Per spool: the lowest and highest speed so far and the sum of the
    // mid-step speeds.
    let open = |w: &[f64]| -> Vec<(f64, f64, f64)> { w.iter().map(|&w| (w, w, 0.0)).collect() };
    let segment = |first: usize, end: usize, spans: &[(f64, f64, f64)]| {
        let mean = |s: usize| spans[s].2 / (end - first).max(1) as f64;
        let speed = mean(0);
        Segment {
            first_step: first,
            speed,
            outer_speed: match speeds.locked_ratio {
                Some(ratio) => ratio * speed,
                None => mean(1),
            },
        }
    };
    let mut out = Vec::new();
    let (mut first, mut spans) = (0, open(&w));
    for k in 0..grid.len {
        let start = std::mem::take(&mut w);
        w = starts
            .iter_mut()
            .map(|s| s.next().expect("an endless grid"))
            .collect();
        let wide = (spans.iter().zip(&w).zip(tolerance))
            .any(|((&(lo, hi, _), &w), tol)| w.max(hi) - w.min(lo) > 2.0 * tol);
        if wide && k > first {
            out.push(segment(first, k, &spans));
            (first, spans) = (k, open(&start));
        }
        for ((span, &w), mid) in spans.iter_mut().zip(&w).zip(&mut mids) {
            *span = (
                span.0.min(w),
                span.1.max(w),
                span.2 + mid.next().expect("an endless grid"),
            );
        }
    }
    out.push(segment(first, grid.len, &spans));
    out
}

/// A force locked to the spools' angles: Re(F̂ a(t) e^{i(n1 θ1(t) + n2
/// θ2(t))}) on a set of DOF, with a(t) = ω² − iω̇ (ω = n1 Ω1 + n2 Ω2) for
/// an unbalance (its centrifugal and angular-acceleration parts:
/// m e (ω² (cos φ, sin φ) + ω̇ (sin φ, −cos φ)) for a mass at angle φ) and
/// a = 1 otherwise. With the outer spool locked to the inner (θ2 = κ θ1)
/// every force is written on θ1 alone (n2 = 0).
#[derive(Debug, Clone)]
pub(crate) struct LockedForce {
    /// (global DOF, F̂ (N, or kg·m for an unbalance)) pairs.
    pub forces: Vec<(usize, C)>,
    /// Multiples (n1, n2) of the inner and outer spools' angles (1).
    pub orders: [f64; 2],
    /// Whether a(t) = ω² − iω̇ (an unbalance).
    pub inertial: bool,
}

impl LockedForce {
    /// a(t) e^{i(n1 θ1 + n2 θ2 − shift)} (1/s² for an unbalance, else 1),
    /// from each spool's (θ, Ω, Ω̇) at t ([`SpeedProfile::state`]) and a
    /// phase `shift` (rad) taken off in the same sine and cosine.
    fn amplitude(&self, states: &SpoolStates, shift: f64) -> C {
        let [(a1, w1, d1), (a2, w2, d2)] = *states;
        let [n1, n2] = self.orders;
        let phase = C::from_polar(1.0, n1 * a1 + n2 * a2 - shift);
        if self.inertial {
            let w = n1 * w1 + n2 * w2;
            phase * C::new(w * w, -(n1 * d1 + n2 * d2))
        } else {
            phase
        }
    }

    /// Its frequency ν (rad/s) at inner and outer speeds Ω1, Ω2 (rad/s).
    fn frequency(&self, [w1, w2]: [f64; 2]) -> f64 {
        self.orders[0] * w1 + self.orders[1] * w2
    }
}

/// Each spool's (θ, Ω, Ω̇) at one time (rad, rad/s, rad/s²); a locked outer
/// spool's are not used (0).
type SpoolStates = [(f64, f64, f64); 2];

/// Every speed-locked force of `s`: the unbalances, the tones (and their
/// sidebands), the loose mounts' static loads (order 0) and the bows. With
/// the outer spool locked to the inner at κ an outer-spool force turns
/// with κ θ1, else with its own spool's angle.
pub(crate) fn locked_forces(s: &Scenario) -> Vec<LockedForce> {
    let locked = s.speeds().locked_ratio;
    let on = |spool: SpoolRef| match locked {
        Some(ratio) => [spool.factor(ratio), 0.0],
        None => spool.orders(1.0),
    };
    let plain = |p: Phasor, orders| LockedForce {
        orders,
        forces: p.forces,
        inertial: false,
    };
    let unbalance = s.unbalance.iter().map(|u| LockedForce {
        inertial: true,
        ..plain(
            Phasor::new(u.node, 0.0, u.moment, u.phase, ForceDirection::Forward),
            on(u.spool),
        )
    });
    let tones = (s.tones.iter()).flat_map(|t| {
        let phasors = t.phasors(1.0, s.ratio);
        // At unit inner speed a phasor's ω is its order on θ1.
        let orders: Vec<[f64; 2]> = match locked {
            Some(_) => phasors.iter().map(|p| [p.omega, 0.0]).collect(),
            None => t.spool_orders(),
        };
        phasors.into_iter().zip(orders).map(|(p, n)| plain(p, n))
    });
    let preloads = (s.loose_mounts.iter())
        .filter(|m| m.preload != [0.0; 2])
        .map(|m| LockedForce {
            forces: (0..2)
                .map(|d| (DOF_PER_NODE * m.node + d, C::new(m.preload[d], 0.0)))
                .collect(),
            orders: [0.0; 2],
            inertial: false,
        });
    let bows = (s.bows.iter()).map(|b| plain(b.phasor(&s.model, 0.0), on(b.spool)));
    unbalance.chain(tones).chain(preloads).chain(bows).collect()
}

/// Spacing (s) of the knots at which the speed-locked forces' slow
/// amplitudes are sampled (and at every kink of the speed profile):
/// between knots a force is e^{iν(t − t_s)} times an amplitude linear in t.
/// Exact at a constant speed (the amplitude is constant); under a changing
/// speed the error is second order in the spacing, measured against a knot
/// at every step: 7e-8 of the RMS of the clean casing signals of a
/// drifting default recording (4e-7 at 2.5e-4 s); on a 0.5 s ramp to
/// 4800 rpm it leaves the error against a fine Newmark integration
/// unchanged (9.6e-5 of the peak, the speed tolerance's).
const KNOT_SPACING_S: f64 = 1e-4;

/// ε² per unit of `integration.speed_tolerance`, for the largest mixing
/// coefficient ε up to which a segment's modes are continued from the last
/// decomposition (`modal::continuation`) rather than decomposed anew. The
/// continued eigenvalues are off by O(ε³) of the gaps between modes, the
/// eigenvectors (and the response) by O(ε²); the frozen speed of a segment
/// errs in proportion to the tolerance, so ε² ∝ tolerance keeps the
/// continuation's share of the error fixed: ε = 0.0032 at the default
/// tolerance. Measured on a 0.5 s ramp through the critical speed in a
/// 10-mode basis (`tests/speed_profile.rs`, the fast-ramp test): against a
/// fine Newmark integration, ε = 0.01 adds 2e-4 of the peak to the
/// tolerance's 9.6e-5, ε = 0.005 adds 5e-5, ε = 0.003 1e-5; in the
/// 92-mode basis of a 20 s run-up ε = 0.01 already adds less than 1 % to
/// the tolerance's error (docs/simulation.md).
pub(crate) const MIXING_SQUARED_PER_TOLERANCE: f64 = 0.02;

/// The modes along a run's segments: continued from the last
/// decomposition while they can be ([`MIXING_SQUARED_PER_TOLERANCE`]),
/// else decomposed anew at the segment's speeds. The linear part and the
/// contact response (`sim::contact_modes`) walk the same segments and so
/// get the same modes.
pub(crate) struct ModeTrack<'a> {
    reduced: &'a ReducedSystem,
    /// κ with the outer spool locked to the inner, else `None`.
    locked_ratio: Option<f64>,
    /// Speeds the modes move with: 1 (locked) or 2.
    spools: usize,
    /// Largest mixing coefficient continued.
    mixing_limit: f64,
    anchor: Option<Arc<Anchor>>,
    /// The scenario's name, for errors.
    name: &'a str,
}

impl<'a> ModeTrack<'a> {
    /// The track of `s`'s runs in `reduced`.
    pub(crate) fn new(s: &'a Scenario, reduced: &'a ReducedSystem) -> ModeTrack<'a> {
        let speeds = s.speeds();
        ModeTrack {
            reduced,
            locked_ratio: speeds.locked_ratio,
            spools: speeds.independent().len(),
            mixing_limit: (s.integration.speed_tolerance() * MIXING_SQUARED_PER_TOLERANCE).sqrt(),
            anchor: None,
            name: &s.name,
        }
    }

    /// The modes at inner and outer speeds Ω1, Ω2 (rad/s).
    pub(crate) fn at(&mut self, at: [f64; 2]) -> Result<NearModes, SimError> {
        let coordinates = &at[..self.spools];
        if let Some(near) =
            (self.anchor.as_ref()).and_then(|a| Anchor::near(a, coordinates, self.mixing_limit))
        {
            return Ok(near);
        }
        let fresh = match self.locked_ratio {
            Some(ratio) => Anchor::new(self.reduced, at[0], ratio),
            None => Anchor::free(self.reduced, at),
        }
        .map_err(|e| SimError::Modal(format!("scenario {}: {e}", self.name)))?;
        let fresh = Arc::new(fresh);
        let modes = Anchor::itself(&fresh);
        self.anchor = Some(fresh);
        Ok(modes)
    }
}

/// One segment's modes and per-force coefficients.
struct Stage {
    modes: NearModes,
    /// e^{λh} per kept mode of the free part ([`Lanes`]).
    decay: Lanes,
    /// Per force: its frequency ν at the segment's speed (rad/s) and per
    /// mode b/(iν − λ) and b/(iν − λ)² (b its participation): the
    /// particular response to e^{iντ} (S + S' τ) is
    /// b e^{iντ} (S/(iν − λ) − S'/(iν − λ)²).
    kernels: Vec<Kernel>,
    /// Per force, its turn in a step, e^{iνh}.
    turns: Lanes,
    /// Per output: its observation per kept mode of the free part
    /// (acceleration: c V_vel λ).
    observation: Vec<Lanes>,
    /// Per output, per force: Σ_k c_k b_k/(iν − λ_k) and Σ_k c_k b_k/(iν − λ_k)²,
    /// the output's particular response per unit amplitude and slope.
    transfer: Vec<Vec<(C, C)>>,
}

/// A speed-locked force's coefficients in one segment's modes.
struct Kernel {
    nu: f64,
    first: Split,
    second: Split,
}

/// A complex vector held as its real and imaginary parts, so that a
/// multiply-add over it vectorises; the arithmetic is `Complex`'s, term by
/// term, so the results are the same to the bit.
struct Split {
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Split {
    fn zeros(n: usize) -> Split {
        Split {
            re: vec![0.0; n],
            im: vec![0.0; n],
        }
    }

    fn push(&mut self, v: C) {
        self.re.push(v.re);
        self.im.push(v.im);
    }

    fn iter(&self) -> impl Iterator<Item = C> + '_ {
        (self.re.iter().zip(&self.im)).map(|(&re, &im)| C::new(re, im))
    }

    /// self += b s, element by element (`Complex`'s product b · s).
    fn add_scaled(&mut self, b: &Split, s: C) {
        for ((xr, xi), (br, bi)) in
            (self.re.iter_mut().zip(self.im.iter_mut())).zip(b.re.iter().zip(&b.im))
        {
            *xr += br * s.re - bi * s.im;
            *xi += br * s.im + bi * s.re;
        }
    }
}

impl Stage {
    fn new(
        modes: NearModes,
        forces: &[(Vec<f64>, Vec<f64>)],
        locked: &[LockedForce],
        outputs: &[Output],
        speeds: [f64; 2],
        h: f64,
    ) -> Stage {
        let lambda = modes.eigenvalues().to_vec();
        let kernels: Vec<Kernel> = (forces.iter().zip(locked))
            .map(|((re, im), l)| {
                let nu = l.frequency(speeds);
                let participation = modes.participation_of_phasor(re, im);
                let (mut first, mut second) = (Split::zeros(0), Split::zeros(0));
                for (l, b) in lambda.iter().zip(participation) {
                    let inverse = 1.0 / (C::new(0.0, nu) - l);
                    first.push(b * inverse);
                    second.push(b * inverse * inverse);
                }
                Kernel { nu, first, second }
            })
            .collect();
        let observation: Vec<Vec<C>> = outputs.iter().map(|o| o.observation(&modes)).collect();
        let sum = |c: &[C], x: &Split| c.iter().zip(x.iter()).map(|(c, x)| c * x).sum::<C>();
        let kept = |per_mode: &dyn Fn(usize) -> C| {
            Lanes::of(modes.pairs().iter().map(|&(k, _)| per_mode(k)))
        };
        let transfer = (observation.iter())
            .map(|c| {
                (kernels.iter())
                    .map(|k| (sum(c, &k.first), sum(c, &k.second)))
                    .collect()
            })
            .collect();
        Stage {
            turns: Lanes::of(kernels.iter().map(|k| C::from_polar(1.0, k.nu * h))),
            decay: kept(&|k| (lambda[k] * h).exp()),
            observation: (observation.iter()).map(|c| kept(&|k| c[k])).collect(),
            modes,
            kernels,
            transfer,
        }
    }

    /// A modal vector over every mode (the free part ξ, or a part of it)
    /// folded onto the kept modes ([`NearModes::fold`]), added to `free`.
    fn add_folded(&self, free: &mut Lanes, full: &[C]) {
        for (i, v) in self.modes.fold(full).into_iter().enumerate() {
            free.re[i] += v.re;
            free.im[i] += v.im;
        }
    }

    /// `full` folded onto the kept modes.
    fn fold(&self, full: &[C]) -> Lanes {
        let mut free = Lanes::zeros(self.modes.pairs().len());
        self.add_folded(&mut free, full);
        free
    }

    /// The modal state over every mode of the real physical state that the
    /// kept modes hold as `free` ([`NearModes::unfold`]).
    fn unfold(&self, free: &Lanes) -> Vec<C> {
        let kept: Vec<C> = (0..self.modes.pairs().len()).map(|i| free.at(i)).collect();
        self.modes.unfold(&kept)
    }

    /// The particular modal state of the forces whose current values are
    /// `value` (e^{iντ} S) and slopes `slope` (e^{iντ} S', 1/s).
    fn particular(&self, value: &[C], slope: &[C]) -> Vec<C> {
        let mut eta = vec![C::new(0.0, 0.0); self.modes.eigenvalues().len()];
        for ((k, v), d) in self.kernels.iter().zip(value).zip(slope) {
            for ((e, a), b) in eta.iter_mut().zip(k.first.iter()).zip(k.second.iter()) {
                *e += a * v - b * d;
            }
        }
        eta
    }

    /// η carried into `next`'s modes: V'⁻¹ V η.
    fn carry(&self, next: &Stage, eta: &[C]) -> Vec<C> {
        self.modes.carry(&next.modes, eta)
    }
}

/// The linear response of `s` at `outputs` on `grid`, under the spools'
/// speed profiles (`Scenario::speeds`), in `segments`: one series per output (its
/// samples `from..len`), in SI units; a non-finite sample is a blow-up
/// (nothing is written). Speed-locked forces are propagated; the engine
/// background (a stationary force whatever the speed) and the transient
/// forces (their timing and rotation from the speed profile) are added as
/// their periodic response with the modes frozen at the run's mean speeds
/// ([`background_speed`] of each spool).
pub(crate) fn response(
    s: &Scenario,
    reduced: &ReducedSystem,
    grid: Grid,
    outputs: &[Output],
    segments: &[Segment],
) -> Result<Vec<Vec<f64>>, SimError> {
    let knot_steps = ((KNOT_SPACING_S / grid.dt).floor() as usize).max(1);
    let mut series = locked_response(s, reduced, grid, outputs, segments, knot_steps)?;
    let speeds = s.speeds();
    let spin = background_speed(&speeds.inner, grid);
    let ratio = match speeds.locked_ratio {
        Some(ratio) => ratio,
        None => background_speed(&speeds.outer, grid) / spin,
    };
    super::linear::add_spectral_response(s, reduced, grid, outputs, (spin, ratio), &mut series)?;
    Ok(series)
}

/// The response to the speed-locked forces, knots every `knot_steps`
/// steps. Within a segment (modes at one speed, a force at frequency ν)
/// each force is e^{iν(t − t_s)} S(t), S linear between knots; its modal
/// response is the particular one, b e^{iν(t − t_s)} (S/(iν − λ) −
/// S'/(iν − λ)²), plus a free part ξ that only decays (ξ_k ← e^{λh} ξ_k) and
/// takes up the particular response's jump where S' changes at a knot. A
/// step then costs O(modes + forces) per output, and O(forces × modes) only
/// at a knot; with `knot_steps` = 1 it is the exact step-by-step
/// integration of a force linear across each step.
fn locked_response(
    s: &Scenario,
    reduced: &ReducedSystem,
    grid: Grid,
    outputs: &[Output],
    segments: &[Segment],
    knot_steps: usize,
) -> Result<Vec<Vec<f64>>, SimError> {
    let speeds = s.speeds();
    let spools = speeds.independent();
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
    // c Φᵀ F̂ per force of each acceleration output: its direct part
    // (q̈ = … + Φᵀ f).
    let direct: Vec<Option<Vec<C>>> = (outputs.iter())
        .map(|o| {
            (o.quantity == Quantity::Acceleration).then(|| {
                (forces.iter())
                    .map(|(re, im)| {
                        let dot = |x: &[f64]| o.row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
                        C::new(dot(re), dot(im))
                    })
                    .collect()
            })
        })
        .collect();
    // Each spool's (θ, Ω, Ω̇) at t, the acceleration just before t when
    // `before` (at a kink); a locked outer spool's are not used (0).
    let states = |t: f64, before: bool| -> SpoolStates {
        let mut out = [(0.0, 0.0, 0.0); 2];
        for (state, p) in out.iter_mut().zip(&spools) {
            *state = p.state(t);
            if before {
                state.2 = p.acceleration_before(t);
            }
        }
        out
    };
    let mut series: Vec<Vec<f64>> = (outputs.iter())
        .map(|o| vec![0.0; grid.len.saturating_sub(o.from)])
        .collect();
    let track = RefCell::new(ModeTrack::new(s, reduced));
    let stage_at = |at: [f64; 2]| -> Result<Stage, SimError> {
        Ok(Stage::new(
            track.borrow_mut().at(at)?,
            &forces,
            &locked,
            outputs,
            at,
            h,
        ))
    };
    // Time at the start of step k.
    let time = |k: usize| grid.first_time + (k as f64 - 1.0) * h;
    let segment_end = |i: usize| segments.get(i + 1).map_or(grid.len, |sg| sg.first_step);
    let mut stage = stage_at(segments[0].speeds())?;
    let start = time(0);
    // Step-start indices of the profiles' kinks: a knot at each (at the
    // first step start at or after it, a kink within 1e-6 steps of a step
    // start counted on it), so the amplitude S is smooth between knots.
    let mut kink_times: Vec<f64> = spools.iter().flat_map(|p| p.kinks()).collect();
    kink_times.sort_by(f64::total_cmp);
    kink_times.dedup();
    let kink_at: Vec<(usize, f64)> = (kink_times.into_iter())
        .map(|tk| (((tk - start) / h - 1e-6).ceil().max(0.0) as usize, tk))
        .collect();
    // Non-decreasing: the times are sorted.
    let kinks: Vec<usize> = kink_at.iter().map(|k| k.0).collect();
    let is_kink = |k: usize| kinks.binary_search(&k).is_ok();
    // The time (s) forces are read at for step start `k`: a kink's own
    // time when `k` is on it, so its side is taken from the profile's
    // exact point, not from the grid's rounding.
    let read_time = |k: usize| {
        let t = time(k);
        (kink_at.iter())
            .find(|(b, tk)| *b == k && (t - tk).abs() <= 1e-6 * h)
            .map_or(t, |k| k.1)
    };
    // The knot after step-start `k` in segment `segment`.
    let next_knot = |k: usize, segment: usize| {
        let kink = kinks.get(kinks.partition_point(|&b| b <= k)).copied();
        let regular = (k + knot_steps).min(segment_end(segment));
        kink.map_or(regular, |b| b.min(regular))
    };
    // The spools' states at step start `k`, and at a knot's end (just
    // before it at a kink).
    let states_at = |k: usize| states(read_time(k), false);
    let states_before = |k: usize| states(read_time(k), is_kink(k));
    let mut knot_end = next_knot(0, 0);
    let mut knots = Knots::open(
        &stage,
        h,
        (start, states_at(0)),
        (time(knot_end), states_before(knot_end)),
        (&locked, &direct),
    );
    let eta = match s.integration.initial_state {
        InitialState::Steady => steady_start(
            (&stage, segments[0].speeds()),
            &knots,
            speeds.reference(start),
            &stage_at,
        )?,
        InitialState::Rest => vec![C::new(0.0, 0.0); stage.modes.eigenvalues().len()],
    };
    let mut free = stage.fold(&knots.free_part(&stage, eta));
    // Per output: the free part and the forced part (the particular
    // response and an acceleration's direct part), this step.
    let (mut sums, mut forced) = (vec![0.0; outputs.len()], vec![0.0; outputs.len()]);
    let mut segment = 0;
    for k in 0..grid.len {
        let t_start = time(k);
        if segment_end(segment) == k {
            let eta = knots.total(&stage, &free);
            segment += 1;
            let next = stage_at(segments[segment].speeds())?;
            let eta = stage.carry(&next, &eta);
            stage = next;
            knot_end = next_knot(k, segment);
            let (from, until) = (states_at(k), states_before(knot_end));
            knots = Knots::open(
                &stage,
                h,
                (t_start, from),
                (time(knot_end), until),
                (&locked, &direct),
            );
            free = stage.fold(&knots.free_part(&stage, eta));
        } else if k == knot_end {
            let restart = is_kink(k).then(|| states_at(k));
            knot_end = next_knot(k, segment);
            let end = states_before(knot_end);
            knots.next(&stage, &mut free, (t_start, restart), (time(knot_end), end));
        }
        knots.step_and_observe(&stage, &mut forced);
        free.step(&stage.decay, Observed::Plain(&stage.observation), &mut sums);
        let t = t_start + h;
        // A sample on a kink reads the force after it (a profile's state at
        // a table point is the segment's after it); the modal state is
        // continuous there, only the direct part of an acceleration jumps.
        if is_kink(k + 1) {
            let (after, now) = (knots.forces(&states_at(k + 1)), knots.value());
            for (forced, d) in forced.iter_mut().zip(&direct) {
                for ((d, a), v) in d.iter().flatten().zip(&after).zip(&now) {
                    *forced += (d * (a - v)).re;
                }
            }
        }
        for ((o, (free, forced)), out) in (outputs.iter().zip(sums.iter().zip(&forced)))
            .zip(series.iter_mut())
            .filter(|(o, _)| k >= o.0.from)
        {
            let y = free + forced;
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
    Ok(series)
}

/// The modal state, in the first segment's modes (`stage` at `speed`,
/// Ω1 and Ω2 in rad/s; its knots `knots`), of the steady orbit at the
/// run's start speeds `spin` (rad/s): the particular response of the start's forces and slopes
/// in the modes at `spin` itself, carried into the segment's. (The
/// segment's modes sit at its mean speed: a steady state taken in them
/// started a run-up off its orbit by a transient first order in the speed
/// tolerance, which a lightly damped mode carries for seconds.)
fn steady_start(
    (stage, speed): (&Stage, [f64; 2]),
    knots: &Knots,
    spin: [f64; 2],
    stage_at: &impl Fn([f64; 2]) -> Result<Stage, SimError>,
) -> Result<Vec<C>, SimError> {
    if spin == speed {
        return Ok(stage.particular(&knots.value(), &knots.slope()));
    }
    let at_start = stage_at(spin)?;
    // The same forces written about the start speed's frequencies: the
    // value unchanged at the start (the phase origin), the slope
    // S' + i(ν_s − ν₀) S.
    let value = knots.value();
    let slope: Vec<C> = (knots.slope().iter().zip(&value))
        .zip(stage.kernels.iter().zip(&at_start.kernels))
        .map(|((d, v), (seg, start))| d + C::new(0.0, seg.nu - start.nu) * v)
        .collect();
    let eta = at_start.particular(&value, &slope);
    Ok(at_start.carry(stage, &eta))
}

/// A complex vector with its real and imaginary parts held apart and
/// padded to whole groups of [`LANES`], so that a step over it vectorises.
/// It holds the free part ξ of the modal state kept per conjugate pair
/// (`NearModes::pairs`): ζ_k = ξ_k + conj(ξ_k̄) for a pair's upper member
/// k, ξ_k for a real mode. A real output Re Σ_k c_k ξ_k is Σ Re(c_k ζ_k)
/// over the kept modes (c_k̄ = conj c_k) and ζ_k decays as e^{λ_k t}, so a
/// step touches half the modes. It also holds the per-mode factors of a
/// step (e^{λh}) and an output's observation, and per force its phasor
/// e^{iν(t − origin)}, its turn per step and an output's coefficients
/// ([`Knots`]).
struct Lanes {
    re: Vec<f64>,
    im: Vec<f64>,
}

impl Lanes {
    /// Zeros over `n` entries, padded to whole groups of [`LANES`] (the
    /// padding's factors and coefficients are 0, so it stays 0).
    fn zeros(n: usize) -> Lanes {
        let n = n.div_ceil(LANES) * LANES;
        Lanes {
            re: vec![0.0; n],
            im: vec![0.0; n],
        }
    }

    /// `values`, padded.
    fn of(values: impl ExactSizeIterator<Item = C>) -> Lanes {
        let mut lanes = Lanes::zeros(values.len());
        for (i, v) in values.enumerate() {
            (lanes.re[i], lanes.im[i]) = (v.re, v.im);
        }
        lanes
    }

    /// Entry `i`.
    fn at(&self, i: usize) -> C {
        C::new(self.re[i], self.im[i])
    }

    /// ζ ← `by` ζ, entry by entry, each product with one fused rounding
    /// per part (`f64::mul_add`: the same bits on every CPU).
    #[inline(always)]
    fn turn(&mut self, by: &Lanes) {
        let groups = (self
            .re
            .chunks_exact_mut(LANES)
            .zip(self.im.chunks_exact_mut(LANES)))
        .zip(by.re.chunks_exact(LANES).zip(by.im.chunks_exact(LANES)));
        for ((zr, zi), (dr, di)) in groups {
            for l in 0..LANES {
                let re = zr[l].mul_add(dr[l], -(zi[l] * di[l]));
                zi[l] = zr[l].mul_add(di[l], zi[l] * dr[l]);
                zr[l] = re;
            }
        }
    }

    /// Σ Re((x + τ y)_k ζ_k), [`LANES`] entries at a time with the partial
    /// sums in registers, in a fixed order (the same bytes on every
    /// machine and thread count); `y` = `None` for y = 0.
    #[inline(always)]
    fn observe(&self, x: &Lanes, y: Option<(&Lanes, f64)>) -> f64 {
        let mut lane = [0.0; LANES];
        let z = self.re.chunks_exact(LANES).zip(self.im.chunks_exact(LANES));
        let x = x.re.chunks_exact(LANES).zip(x.im.chunks_exact(LANES));
        match y {
            None => {
                for ((re, im), (cr, ci)) in z.zip(x) {
                    for l in 0..LANES {
                        lane[l] = (-ci[l]).mul_add(im[l], cr[l].mul_add(re[l], lane[l]));
                    }
                }
            }
            Some((y, tau)) => {
                let y = y.re.chunks_exact(LANES).zip(y.im.chunks_exact(LANES));
                for (((re, im), (xr, xi)), (yr, yi)) in z.zip(x).zip(y) {
                    for l in 0..LANES {
                        let (cr, ci) = (tau.mul_add(yr[l], xr[l]), tau.mul_add(yi[l], xi[l]));
                        lane[l] = (-ci).mul_add(im[l], cr.mul_add(re[l], lane[l]));
                    }
                }
            }
        }
        (lane[0] + lane[1]) + (lane[2] + lane[3])
    }

    /// One step: ζ ← `by` ζ, then each observation's sum ([`Lanes::observe`])
    /// into `sums`, compiled for the CPU's widest vectors and its FMA
    /// ([`pulp`]). The free part (ζ ← e^{λh} ζ) and the forces' phasors
    /// (ζ ← e^{iνh} ζ) both step so.
    fn step(&mut self, by: &Lanes, observed: Observed, sums: &mut [f64]) {
        pulp::Arch::new().dispatch(Step {
            z: self,
            by,
            observed,
            sums,
        })
    }
}

/// What [`Lanes::step`] sums after its turn: per output, Σ Re(c_k ζ_k), or
/// Σ Re((x + τ y)_k ζ_k) of coefficient pairs (x, y) at τ.
#[derive(Clone, Copy)]
enum Observed<'a> {
    Plain(&'a [Lanes]),
    Ramped(&'a [(Lanes, Lanes)], f64),
}

/// [`Lanes::step`] as dispatched code (a closure would not be inlined into
/// the CPU-specific function, and its `mul_add`s would become library
/// calls).
struct Step<'a> {
    z: &'a mut Lanes,
    by: &'a Lanes,
    observed: Observed<'a>,
    sums: &'a mut [f64],
}

impl pulp::WithSimd for Step<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        self.z.turn(self.by);
        match self.observed {
            Observed::Plain(cs) => {
                for (sum, c) in self.sums.iter_mut().zip(cs) {
                    *sum = self.z.observe(c, None);
                }
            }
            Observed::Ramped(pairs, tau) => {
                for (sum, (x, y)) in self.sums.iter_mut().zip(pairs) {
                    *sum = self.z.observe(x, Some((y, tau)));
                }
            }
        }
    }
}

/// Entries handled at once by [`Lanes`].
const LANES: usize = 4;

/// The speed-locked forces between two knots of a segment started at
/// `origin` (s): force f is e^{iν(t − origin)} (S + S' (t − T)) from knot
/// T to the next, S continuous across knots.
struct Knots<'a> {
    origin: f64,
    /// The knot's time T and the next's (s).
    from: f64,
    until: f64,
    /// Step (s) and steps taken since T.
    h: f64,
    steps: usize,
    /// Per force: S at T and at the next knot, and S' (1/s).
    start: Vec<C>,
    end: Vec<C>,
    rate: Vec<C>,
    /// Per force at the current time t: e^{iν(t − origin)}.
    turn: Lanes,
    /// The forces.
    locked: &'a [LockedForce],
    /// Per output, Some(c Φᵀ F̂ per force) for an acceleration: its direct
    /// part (q̈ = … + Φᵀ f).
    direct: &'a [Option<Vec<C>>],
    /// Per output, its forced part's coefficients X, Y over the forces
    /// between this knot and the next: y = Re Σ_f e^{iν_f(t − origin)}
    /// (X_f + Y_f τ), τ = t − T, the particular response to S + S'τ
    /// (`Stage::transfer`) plus an acceleration's direct part.
    forced: Vec<(Lanes, Lanes)>,
}

impl<'a> Knots<'a> {
    /// A segment's first knot at `from` (its start, s) with the spools'
    /// states there, the next at `until` with theirs (`end`); the forces
    /// `locked` and the outputs' direct parts `direct`.
    fn open(
        stage: &Stage,
        h: f64,
        (from, start): (f64, SpoolStates),
        (until, end): (f64, SpoolStates),
        (locked, direct): (&'a [LockedForce], &'a [Option<Vec<C>>]),
    ) -> Knots<'a> {
        let n = locked.len();
        let mut knots = Knots {
            origin: from,
            from,
            until,
            h,
            steps: 0,
            end: Vec::new(),
            rate: Vec::new(),
            turn: Lanes::of(std::iter::repeat_n(C::new(1.0, 0.0), n)),
            start: Vec::new(),
            locked,
            direct,
            forced: Vec::new(),
        };
        knots.start = knots.slow(stage, &start, from);
        knots.aim(stage, &end);
        knots
    }

    /// Time since the knot (s).
    fn tau(&self) -> f64 {
        self.steps as f64 * self.h
    }

    /// Per force, its value now, e^{iν(t − origin)} (S + S' τ).
    fn value(&self) -> Vec<C> {
        let tau = self.tau();
        (self.start.iter().zip(&self.rate).enumerate())
            .map(|(f, (s, r))| self.turn.at(f) * (s + r * tau))
            .collect()
    }

    /// Per force, its slope now, e^{iν(t − origin)} S' (1/s).
    fn slope(&self) -> Vec<C> {
        (self.rate.iter().enumerate())
            .map(|(f, r)| self.turn.at(f) * r)
            .collect()
    }

    /// Per force, its value g = a e^{i(n1 θ1 + n2 θ2)} at the spools'
    /// `states`.
    fn forces(&self, states: &SpoolStates) -> Vec<C> {
        (self.locked.iter())
            .map(|l| l.amplitude(states, 0.0))
            .collect()
    }

    /// S = g e^{−iν(t − origin)} at `t` (s) from the spools' states there.
    fn slow(&self, stage: &Stage, states: &SpoolStates, t: f64) -> Vec<C> {
        (self.locked.iter().zip(&stage.kernels))
            .map(|(l, k)| l.amplitude(states, k.nu * (t - self.origin)))
            .collect()
    }

    /// S at the next knot from the spools' states there, S' towards it and
    /// the outputs' coefficients up to it.
    fn aim(&mut self, stage: &Stage, states: &SpoolStates) {
        let span = self.until - self.from;
        self.end = self.slow(stage, states, self.until);
        self.rate = (self.end.iter().zip(&self.start))
            .map(|(e, s)| {
                if span > 0.0 {
                    (e - s) / span
                } else {
                    C::new(0.0, 0.0)
                }
            })
            .collect();
        // Re(P value − Q slope) + Re(d value), value = e (S + S'τ) and
        // slope = e S': Re e ((P S − Q S' + d S) + (P S' + d S') τ).
        let lanes = || Lanes::zeros(self.start.len());
        self.forced
            .resize_with(stage.transfer.len(), || (lanes(), lanes()));
        for ((x, y), (transfer, direct)) in
            (self.forced.iter_mut()).zip(stage.transfer.iter().zip(self.direct))
        {
            for (f, ((p, q), (s, r))) in
                (transfer.iter().zip(self.start.iter().zip(&self.rate))).enumerate()
            {
                let d = direct.as_ref().map_or(C::new(0.0, 0.0), |d| d[f]);
                let (xf, yf) = (p * s - q * r + d * s, p * r + d * r);
                (x.re[f], x.im[f], y.re[f], y.im[f]) = (xf.re, xf.im, yf.re, yf.im);
            }
        }
    }

    /// Moves to the next knot at `from` (= the previous `until`, s), the
    /// one after at `until` with the spools' states there (`end`): the
    /// phases re-anchored exactly; S continuous unless `restart` gives the
    /// states after a kink (where the angular-acceleration force jumps). The particular response's jumps, b e^{iν(t − origin)}
    /// (−ΔS/(iν − λ) + ΔS'/(iν − λ)²), go into the free part ξ.
    fn next(
        &mut self,
        stage: &Stage,
        free: &mut Lanes,
        (from, restart): (f64, Option<SpoolStates>),
        (until, end): (f64, SpoolStates),
    ) {
        (self.from, self.until, self.steps) = (from, until, 0);
        let before = std::mem::take(&mut self.end);
        self.start = match restart {
            Some(states) => self.slow(stage, &states, from),
            None => before.clone(),
        };
        for (f, k) in stage.kernels.iter().enumerate() {
            let turn = C::from_polar(1.0, k.nu * (from - self.origin));
            (self.turn.re[f], self.turn.im[f]) = (turn.re, turn.im);
        }
        let old = std::mem::take(&mut self.rate);
        self.aim(stage, &end);
        let mut jump = Split::zeros(stage.modes.eigenvalues().len());
        for (f, (((k, new), old), (before, start))) in (stage.kernels.iter())
            .zip(&self.rate)
            .zip(&old)
            .zip(before.iter().zip(&self.start))
            .enumerate()
        {
            let turn = self.turn.at(f);
            let (step, bend) = (turn * (before - start), turn * (new - old));
            if step != C::new(0.0, 0.0) {
                jump.add_scaled(&k.first, step);
            }
            if bend != C::new(0.0, 0.0) {
                jump.add_scaled(&k.second, bend);
            }
        }
        let jump: Vec<C> = jump.iter().collect();
        stage.add_folded(free, &jump);
    }

    /// Advances the forces by one step, then each output's forced part
    /// into `sums`.
    fn step_and_observe(&mut self, stage: &Stage, sums: &mut [f64]) {
        self.steps += 1;
        let observed = Observed::Ramped(&self.forced, self.tau());
        self.turn.step(&stage.turns, observed, sums);
    }

    /// ξ = η − the particular state now.
    fn free_part(&self, stage: &Stage, eta: Vec<C>) -> Vec<C> {
        let p = stage.particular(&self.value(), &self.slope());
        eta.into_iter().zip(p).map(|(e, p)| e - p).collect()
    }

    /// The modal state (over every mode, conjugate-symmetric) of the real
    /// physical state now: the free part plus the particular one.
    fn total(&self, stage: &Stage, free: &Lanes) -> Vec<C> {
        let mut total = stage.fold(&stage.particular(&self.value(), &self.slope()));
        (total.re.iter_mut().zip(&free.re)).for_each(|(t, f)| *t += f);
        (total.im.iter_mut().zip(&free.im)).for_each(|(t, f)| *t += f);
        stage.unfold(&total)
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::linear::Output;

    /// Knots 1e-4 s apart against a knot at every step (the exact
    /// integration of a force linear across each step), under a 1 %, 2 Hz
    /// drift with both unbalances and a 26th-order tone: the response moves
    /// by less than 1e-6 of its RMS (measured 5.7e-7 on the casing
    /// accelerations, 8.0e-7 on the rotor displacements; the tone's
    /// amplitude curvature, 26 Ω̇ ≈ 1.2e3 /s², bounds the force's error by
    /// |S̈| H²/8 ≈ 1.5e-6 at its peak).
    #[test]
    fn knots_apart_equal_a_knot_every_step_under_drift() {
        let text = std::fs::read_to_string("scenarios/paper_fig09_healthy_k1.6.toml").unwrap();
        let text = text.replacen(
            "ratio = 1.6",
            "ratio = 1.6\n\n[operating.profile]\nkind = \"drift\"\npercent = 1.0\n\
             bandwidth_hz = 2.0\nseed = 3\n\n[[tones]]\nname = \"stage\"\nnode = 44\n\
             spool = \"inner\"\norder = 26.0\namplitude = 5.0",
            1,
        );
        let path = std::env::temp_dir().join("rubsim_knots_drift.toml");
        std::fs::write(&path, text).unwrap();
        let mut s = Scenario::load(&path).unwrap();
        s.integration.settle = 0.1;
        s.integration.duration = 0.5;
        let reduced = crate::sim::default_basis(&s).unwrap();
        let plan = crate::sim::StepPlan::for_scenario(&s, 0.0);
        let grid = Grid {
            first_time: plan.start + plan.time_step,
            dt: plan.time_step,
            len: plan.steps,
        };
        let tolerance = s.integration.speed_tolerance() * 300.0;
        let cut = segments(&s.speeds(), grid, [tolerance; 2]);
        assert!(cut.len() > 5, "{} segments", cut.len());
        let phi = reduced.basis();
        let outputs: Vec<Output> = (s.outputs.iter())
            .map(|p| Output {
                row: (0..reduced.size()).map(|j| phi[(p.dof(), j)]).collect(),
                quantity: p.quantity,
                from: 0,
            })
            .collect();
        let apart = (KNOT_SPACING_S / grid.dt).floor() as usize;
        assert!(apart >= 4, "{apart} steps between knots");
        let run = |knot_steps| locked_response(&s, &reduced, grid, &outputs, &cut, knot_steps);
        let (every, knotted) = (run(1).unwrap(), run(apart).unwrap());
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        for (a, b) in every.iter().zip(&knotted) {
            let difference: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
            let (scale, diff) = (rms(a), rms(&difference));
            assert!(diff < 1e-6 * scale, "{diff:e} of {scale:e}");
        }
    }
}
