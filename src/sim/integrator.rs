//! Newmark average-acceleration integration in a basis of undamped modes,
//! with the rub force implicit (MODEL.md §6).
//!
//! In modal coordinates q (u = Φ_r q, Φ_rᵀ M Φ_r = I) each step solves
//! S q_{n+1} = f + (history terms), S = a0 I + a1 D + Λ, with D the projected
//! damping and gyroscopic matrix at the constant speed, so S⁻¹ is formed
//! once. The rub force depends only on the rotor–casing relative
//! displacement d = R q (2 components), so
//! d = d_lin + H F(d, ḋ(d)), H = R S⁻¹ Rᵀ (2 × 2),
//! is solved by Newton on 2 unknowns each step, with ḋ tied to d by the
//! Newmark relations: the contact is fully implicit, the linear part never
//! refactorised. With every mode retained this is exactly the full-order
//! Newmark scheme (the scheme is invariant under a change of basis).

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};

use super::SimError;
use super::events::ContactTracker;
use super::scenario::{Quantity, Rub, Scenario};
use super::steady::{harmonics, steady_state};
use crate::modal::ReducedSystem;
use crate::model::DOF_PER_NODE;
use crate::rub::BladeForce;

/// Relative displacement above which a run counts as blown up (m): two
/// orders of magnitude beyond any blade-tip clearance.
const BLOW_UP_DISPLACEMENT: f64 = 1.0;
/// Newton iterations allowed per step.
const MAX_NEWTON: usize = 50;
/// Newton tolerance on the relative displacement (m).
const NEWTON_TOL: f64 = 1e-13;

/// Newmark constants for β = 1/4, γ = 1/2 (trapezoidal rule).
#[derive(Debug, Clone, Copy)]
struct Newmark {
    a0: f64,
    a1: f64,
    a2: f64,
}

impl Newmark {
    fn new(dt: f64) -> Newmark {
        Newmark {
            a0: 4.0 / (dt * dt),
            a1: 2.0 / dt,
            a2: 4.0 / dt,
        }
    }
}

/// Time grid of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    /// Internal step Δt (s).
    pub time_step: f64,
    /// Internal steps per output sample (integer, ≥ 1).
    pub oversampling: usize,
    /// Time of the first integrated state (s); the recording starts at 0.
    pub start: f64,
    /// Steps from `start` to the end of the recording.
    pub steps: usize,
}

impl StepPlan {
    /// Chooses Δt: the blade passage through the narrowest dent (2β/Ω1)
    /// in `steps_per_dent` steps, and at least two steps per output sample
    /// (so the output can be low-pass filtered before decimation); then
    /// shortened so an integer number of steps makes one output sample.
    /// A fixed `time_step` overrides the dent rule. `pad` (s) is integrated
    /// before and after the recording for the resampling filter.
    pub fn for_scenario(s: &Scenario, pad: f64) -> StepPlan {
        let g = &s.integration;
        let output_period = 1.0 / g.output_rate_hz;
        let dent_step = s
            .rub
            .as_ref()
            .and_then(|r| r.clearance.narrowest_half_width())
            .map(|beta| 2.0 * beta / s.spin / g.steps_per_dent as f64);
        let max_step = g
            .time_step
            .or(dent_step)
            .unwrap_or(f64::INFINITY)
            .min(output_period / 2.0);
        let oversampling = (output_period / max_step).ceil().max(1.0) as usize;
        let time_step = output_period / oversampling as f64;
        let pre = (g.settle + pad) / time_step;
        let start = -pre.ceil() * time_step;
        let steps = ((g.duration + pad - start) / time_step).ceil() as usize;
        StepPlan {
            time_step,
            oversampling,
            start,
            steps,
        }
    }
}

/// What a run produced, at the internal rate.
#[derive(Debug, Clone)]
pub struct RawOutput {
    /// The grid.
    pub plan: StepPlan,
    /// Time of sample k is `plan.start + (k + 1) Δt`, for k ≥ `first`.
    pub first_step: usize,
    /// One series per probe (SI units of the probe).
    pub probes: Vec<Vec<f64>>,
    /// Total rub force on the rotor, x and y (N).
    pub rub_force: [Vec<f64>; 2],
    /// Total energy ½q̇ᵀq̇ + ½qᵀΛq + contact potential (J), if tracked.
    pub energy: Option<Vec<f64>>,
    /// Contact events of every blade.
    pub events: Vec<super::events::ContactEvent>,
    /// Largest Newton iteration count of any step.
    pub max_newton_iterations: usize,
}

/// RMS of the last quarter of `series` over that of its first quarter: 1
/// for a steady (periodic or quasi-periodic) response over many periods,
/// > 1 for a growing one; None for a series too short or zero at first.
fn rms_growth(series: &[f64]) -> Option<f64> {
    let quarter = series.len() / 4;
    let mean_square = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    let first = mean_square(&series[..quarter]);
    let last = mean_square(&series[series.len() - quarter..]);
    (quarter > 0 && first > 0.0).then(|| (last / first).sqrt())
}

/// Row-major dense r × r matrix–vector product y = A x.
fn matvec(a: &[f64], x: &[f64], y: &mut [f64]) {
    let r = x.len();
    for (yi, row) in y.iter_mut().zip(a.chunks_exact(r)) {
        *yi = dot(row, x);
    }
}

/// Dot product with eight independent partial sums: the hot loop of every
/// step, written so the compiler can keep it in vector registers (a single
/// running sum is one long dependency chain). Deterministic: the summation
/// order depends only on the length.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// The contact operators in modal coordinates.
struct ContactOperator {
    /// R: rows of Φ_r giving d = (x_rotor − x_casing, y_rotor − y_casing).
    rel: [Vec<f64>; 2],
    /// S⁻¹ Rᵀ, the modal response to a unit rub force in x and y.
    response: [Vec<f64>; 2],
    /// H = R S⁻¹ Rᵀ (m/N).
    compliance: [[f64; 2]; 2],
}

/// A prepared integration of one scenario.
pub struct Integrator<'a> {
    scenario: &'a Scenario,
    plan: StepPlan,
    newmark: Newmark,
    omega_sq: Vec<f64>,
    s_inv: Vec<f64>,
    probe_rows: Vec<Vec<f64>>,
    unbalance_rows: Vec<[Vec<f64>; 2]>,
    contact: Option<ContactOperator>,
    reduced: &'a ReducedSystem,
}

impl<'a> Integrator<'a> {
    /// Precomputes S⁻¹ and the projections for the scenario's speed.
    pub fn new(
        scenario: &'a Scenario,
        reduced: &'a ReducedSystem,
        plan: StepPlan,
    ) -> Integrator<'a> {
        let r = reduced.size();
        let phi = reduced.basis();
        let row = |dof: usize| -> Vec<f64> { (0..r).map(|j| phi[(dof, j)]).collect() };
        let d = reduced.damping_at(scenario.spin, scenario.ratio);
        let newmark = Newmark::new(plan.time_step);
        let omega_sq = reduced.omega_squared().to_vec();
        let s = DMatrix::from_fn(r, r, |i, j| {
            newmark.a1 * d[(i, j)]
                + if i == j {
                    newmark.a0 + omega_sq[i]
                } else {
                    0.0
                }
        });
        let s_inv = s
            .try_inverse()
            .expect("the Newmark effective matrix a0 I + a1 D + Λ is regular");
        let s_inv_rows: Vec<f64> = (0..r * r).map(|k| s_inv[(k / r, k % r)]).collect();
        let contact = scenario.rub.as_ref().map(|rub| {
            let rel = [0, 1].map(|dir| {
                let (a, b) = (
                    row(DOF_PER_NODE * rub.rotor_node + dir),
                    row(DOF_PER_NODE * rub.casing_node + dir),
                );
                a.iter().zip(&b).map(|(x, y)| x - y).collect::<Vec<f64>>()
            });
            let response = [0, 1].map(|dir| {
                (0..r)
                    .map(|i| (0..r).map(|j| s_inv[(i, j)] * rel[dir][j]).sum())
                    .collect::<Vec<f64>>()
            });
            let compliance = [0, 1].map(|i| [0, 1].map(|j| dot(&rel[i], &response[j])));
            ContactOperator {
                rel,
                response,
                compliance,
            }
        });
        Integrator {
            scenario,
            plan,
            newmark,
            s_inv: s_inv_rows,
            probe_rows: scenario.outputs.iter().map(|p| row(p.dof())).collect(),
            unbalance_rows: scenario
                .unbalance
                .iter()
                .map(|u| [row(DOF_PER_NODE * u.node), row(DOF_PER_NODE * u.node + 1)])
                .collect(),
            omega_sq,
            contact,
            reduced,
        }
    }

    /// Modal unbalance force at time t (s) into `f`.
    fn unbalance_force(&self, t: f64, f: &mut [f64]) {
        f.fill(0.0);
        for (u, rows) in self.scenario.unbalance.iter().zip(&self.unbalance_rows) {
            let w = u.speed_factor * self.scenario.spin;
            let amp = u.moment * w * w;
            let (c, s) = ((w * t + u.phase).cos(), (w * t + u.phase).sin());
            for ((fi, x), y) in f.iter_mut().zip(&rows[0]).zip(&rows[1]) {
                *fi += amp * (c * x + s * y);
            }
        }
    }

    /// Integrates from the linear steady state at `plan.start` to the end;
    /// `record_from` (s) is the first time whose samples are kept.
    pub fn run(&self, record_from: f64, track_energy: bool) -> Result<RawOutput, SimError> {
        let r = self.reduced.size();
        let dt = self.plan.time_step;
        let nm = self.newmark;
        let first_step = ((record_from - self.plan.start) / dt).round().max(1.0) as usize - 1;
        let kept = self.plan.steps - first_step;
        if self.contact.is_none() && !track_energy {
            return Ok(self.linear_steady_state(first_step));
        }
        let (mut q, mut v, mut a) = steady_state(self.scenario, self.reduced, self.plan.start);
        let mut out = RawOutput {
            plan: self.plan,
            first_step,
            probes: vec![Vec::with_capacity(kept); self.probe_rows.len()],
            rub_force: [Vec::with_capacity(kept), Vec::with_capacity(kept)],
            energy: track_energy.then(|| Vec::with_capacity(kept)),
            events: Vec::new(),
            max_newton_iterations: 0,
        };
        let rub = self.scenario.rub.as_ref();
        let mut tracker = rub.map(|rb| ContactTracker::new(rb.blades));
        let rel_of = |x: &[f64]| -> [f64; 2] {
            self.contact
                .as_ref()
                .map_or([0.0; 2], |c| [dot(&c.rel[0], x), dot(&c.rel[1], x)])
        };
        let (mut d_n, mut dv_n, mut da_n) = (rel_of(&q), rel_of(&v), rel_of(&a));
        let (mut f, mut hist, mut rhs, mut q_new) =
            (vec![0.0; r], vec![0.0; r], vec![0.0; r], vec![0.0; r]);
        let (half_dt, two_over_dt) = (0.5 * dt, 2.0 / dt);
        for step in 0..self.plan.steps {
            let t = self.plan.start + (step + 1) as f64 * dt;
            self.unbalance_force(t, &mut f);
            // S q' = f + a + a0 q + a2 v + D w with w = a1 q + v. Since
            // D = (S − a0 I − Λ)/a1, S⁻¹ D w = w/a1 − S⁻¹ (a0 I + Λ) w/a1, so
            // q' = q + (Δt/2) v + S⁻¹ g, g = f + a + (2/Δt) v − Λ (q + (Δt/2) v):
            // one dense product per step instead of two, and no large
            // a0 q terms to cancel (β = 1/4, γ = 1/2).
            for i in 0..r {
                hist[i] = q[i] + half_dt * v[i];
                rhs[i] = f[i] + a[i] + two_over_dt * v[i] - self.omega_sq[i] * hist[i];
            }
            matvec(&self.s_inv, &rhs, &mut q_new);
            for i in 0..r {
                q_new[i] += hist[i];
            }
            let mut force = [0.0; 2];
            if let (Some(op), Some(rb), Some(tr)) = (&self.contact, rub, tracker.as_mut()) {
                let d_lin = [dot(&op.rel[0], &q_new), dot(&op.rel[1], &q_new)];
                let (d, fr, iters) = self.solve_contact(op, rb, tr, t, d_lin, d_n, dv_n)?;
                out.max_newton_iterations = out.max_newton_iterations.max(iters);
                force = fr;
                for ((qi, rx), ry) in q_new.iter_mut().zip(&op.response[0]).zip(&op.response[1]) {
                    *qi += rx * force[0] + ry * force[1];
                }
                let dv = [0, 1].map(|k| nm.a1 * (d[k] - d_n[k]) - dv_n[k]);
                let da = [0, 1].map(|k| nm.a0 * (d[k] - d_n[k]) - nm.a2 * dv_n[k] - da_n[k]);
                let blown = d[0].hypot(d[1]).partial_cmp(&BLOW_UP_DISPLACEMENT)
                    != Some(std::cmp::Ordering::Less);
                if blown {
                    return Err(self.blow_up(
                        t,
                        format!("rotor–casing displacement {:.3e} m", d[0].hypot(d[1])),
                    ));
                }
                tr.advance(t, dt);
                (d_n, dv_n, da_n) = (d, dv, da);
            }
            for i in 0..r {
                let a_new = nm.a0 * (q_new[i] - q[i]) - nm.a2 * v[i] - a[i];
                v[i] = nm.a1 * (q_new[i] - q[i]) - v[i];
                a[i] = a_new;
                q[i] = q_new[i];
            }
            if step >= first_step {
                for (series, (row, p)) in out
                    .probes
                    .iter_mut()
                    .zip(self.probe_rows.iter().zip(&self.scenario.outputs))
                {
                    let state = match p.quantity {
                        Quantity::Displacement => &q,
                        Quantity::Velocity => &v,
                        Quantity::Acceleration => &a,
                    };
                    let value = dot(row, state);
                    if !value.is_finite() {
                        return Err(self.blow_up(t, format!("{} = {value}", p.name())));
                    }
                    series.push(value);
                }
                out.rub_force[0].push(force[0]);
                out.rub_force[1].push(force[1]);
                if let Some(e) = out.energy.as_mut() {
                    let kinetic: f64 = v.iter().map(|x| 0.5 * x * x).sum();
                    let strain: f64 = q
                        .iter()
                        .zip(&self.omega_sq)
                        .map(|(x, w2)| 0.5 * w2 * x * x)
                        .sum();
                    e.push(kinetic + strain + tracker.as_ref().map_or(0.0, |tr| tr.potential(rub)));
                }
            }
        }
        // A linear, damped run cannot grow; a rub run can (friction feeds
        // energy into a mode): every written probe must be steady.
        let limit = self.scenario.integration.max_rms_growth;
        let growth = rub.and_then(|_| {
            out.probes
                .iter()
                .filter_map(|p| rms_growth(p))
                .reduce(f64::max)
        });
        if let Some(ratio) = growth.filter(|&r| r > limit) {
            return Err(SimError::SelfExcited {
                scenario: self.scenario.name.clone(),
                growth: ratio,
                limit,
            });
        }
        if let Some(tr) = tracker {
            out.events = tr.finish(self.scenario.integration.duration);
        }
        Ok(out)
    }

    /// A run without rub is linear and starts on its steady orbit, so it
    /// stays there: its probes are the closed-form steady state at every
    /// internal step, Σ Re(row · Q̂ (1, iω, −ω²) e^{iωt}) per unbalance,
    /// instead of integrated (Newmark approximates the same orbit to
    /// O((ωΔt)²): 2e-5 at 25.6 kHz, `tests/rub_transient.rs`).
    fn linear_steady_state(&self, first_step: usize) -> RawOutput {
        let lines = harmonics(self.scenario, self.reduced);
        let (start, dt) = (self.plan.start, self.plan.time_step);
        let probes = (self.probe_rows.iter().zip(&self.scenario.outputs))
            .map(|(row, p)| {
                let phasors: Vec<(f64, Complex<f64>)> = (lines.iter())
                    .map(|h| {
                        let at_probe: Complex<f64> =
                            row.iter().zip(&h.amplitude).map(|(r, q)| q * *r).sum();
                        let factor = match p.quantity {
                            Quantity::Displacement => Complex::new(1.0, 0.0),
                            Quantity::Velocity => Complex::new(0.0, h.omega),
                            Quantity::Acceleration => Complex::new(-h.omega * h.omega, 0.0),
                        };
                        (h.omega, factor * at_probe)
                    })
                    .collect();
                (first_step..self.plan.steps)
                    .map(|step| {
                        let t = start + (step + 1) as f64 * dt;
                        (phasors.iter())
                            .map(|(w, c)| (c * Complex::from_polar(1.0, w * t)).re)
                            .sum()
                    })
                    .collect()
            })
            .collect();
        let kept = self.plan.steps - first_step;
        RawOutput {
            plan: self.plan,
            first_step,
            probes,
            rub_force: [vec![0.0; kept], vec![0.0; kept]],
            energy: None,
            events: Vec::new(),
            max_newton_iterations: 0,
        }
    }

    fn blow_up(&self, t: f64, detail: String) -> SimError {
        SimError::BlowUp {
            scenario: self.scenario.name.clone(),
            time_s: t,
            detail,
        }
    }

    /// Total rub force of every blade at time t (s) for relative
    /// displacement d (m) and velocity ḋ (m/s), with its total derivative
    /// dF/dd = ∂F/∂d + a1 ∂F/∂ḋ (the Newmark ḋ(d)) in `d_force_d_disp`;
    /// each blade's evaluation is staged in the tracker.
    fn contact_force(
        &self,
        rub: &Rub,
        tracker: &mut ContactTracker,
        t: f64,
        d: [f64; 2],
        dv: [f64; 2],
    ) -> BladeForce {
        let (a1, spin) = (self.newmark.a1, self.scenario.spin);
        let mut total = BladeForce::default();
        for blade in 0..rub.blades {
            let angle = TAU * (blade + 1) as f64 / rub.blades as f64 + spin * t;
            let bf = rub.law.blade_force(
                &rub.clearance,
                angle,
                spin,
                d,
                dv,
                tracker.onset_rate(blade),
            );
            tracker.stage(blade, bf);
            for i in 0..2 {
                total.force[i] += bf.force[i];
                for j in 0..2 {
                    total.d_force_d_disp[i][j] +=
                        bf.d_force_d_disp[i][j] + a1 * bf.d_force_d_vel[i][j];
                }
            }
        }
        total
    }

    /// Newton on d = d_lin + H F(d, ḋ(d)); returns d, F and the iterations.
    #[allow(clippy::too_many_arguments)]
    fn solve_contact(
        &self,
        op: &ContactOperator,
        rub: &Rub,
        tracker: &mut ContactTracker,
        t: f64,
        d_lin: [f64; 2],
        d_n: [f64; 2],
        dv_n: [f64; 2],
    ) -> Result<([f64; 2], [f64; 2], usize), SimError> {
        let nm = self.newmark;
        let h = op.compliance;
        let mut d = d_lin;
        let rate = |d: [f64; 2]| [0, 1].map(|k| nm.a1 * (d[k] - d_n[k]) - dv_n[k]);
        for iter in 1..=MAX_NEWTON {
            let total = self.contact_force(rub, tracker, t, d, rate(d));
            if total.force == [0.0; 2] {
                return Ok((d, total.force, iter));
            }
            let g = [0, 1]
                .map(|i| d[i] - d_lin[i] - h[i][0] * total.force[0] - h[i][1] * total.force[1]);
            // J = I − H dF/dd (total derivative through ḋ(d)).
            let hj = |i: usize, j: usize| {
                h[i][0] * total.d_force_d_disp[0][j] + h[i][1] * total.d_force_d_disp[1][j]
            };
            let jac = [[1.0 - hj(0, 0), -hj(0, 1)], [-hj(1, 0), 1.0 - hj(1, 1)]];
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            let step = [
                -(jac[1][1] * g[0] - jac[0][1] * g[1]) / det,
                -(-jac[1][0] * g[0] + jac[0][0] * g[1]) / det,
            ];
            d = [d[0] + step[0], d[1] + step[1]];
            if !(step[0].is_finite() && step[1].is_finite()) {
                return Err(self.blow_up(t, "singular contact Jacobian".into()));
            }
            if step[0].hypot(step[1]) < NEWTON_TOL + 1e-9 * d[0].hypot(d[1]) {
                let force = self.contact_force(rub, tracker, t, d, rate(d)).force;
                return Ok((d, force, iter));
            }
        }
        Err(SimError::NoConvergence {
            scenario: self.scenario.name.clone(),
            time_s: t,
        })
    }
}
