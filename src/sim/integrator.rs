//! Newmark average-acceleration integration of the response to the rub
//! forces, in a basis of undamped modes, with the rub force implicit
//! (MODEL.md §6).
//!
//! The structure is linear and only the contact force depends on its
//! motion, so a run is the linear response to every other force (unbalance,
//! tones, background: `sim::linear`, in closed form) plus the response to
//! the contact forces, integrated here from rest. In modal coordinates q
//! (u = Φ_r q, Φ_rᵀ M Φ_r = I) each step solves
//! S q_{n+1} = R^T F + (history terms), S = a0 I + a1 D + Λ, with D the
//! projected damping and gyroscopic matrix at the constant speed, so S⁻¹ is
//! formed once. The rub force depends only on the rotor–casing relative
//! displacement, the linear part's d_ext plus the contact part's d = R q,
//! so d = d_pred + H F(d + d_ext, ḋ(d) + ḋ_ext), H = R S⁻¹ Rᵀ (2 × 2),
//! is solved by Newton on 2 unknowns each step, with ḋ tied to d by the
//! Newmark relations: the contact is fully implicit, the linear part never
//! refactorised. With every mode retained this is exactly the full-order
//! Newmark scheme for the contact response.

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use super::SimError;
use super::events::ContactTracker;
use super::linear::{Grid, Output};
use super::scenario::{Quantity, Rub, Scenario};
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
    /// Energy of the contact response ½q̇ᵀq̇ + ½qᵀΛq plus the contact
    /// potential (J), if tracked: the total energy of a run without linear
    /// excitation (no unbalance, tones or background).
    pub energy: Option<Vec<f64>>,
    /// Contact events of every blade.
    pub events: Vec<super::events::ContactEvent>,
    /// Largest Newton iteration count of any step.
    pub max_newton_iterations: usize,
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

/// Relative rotor–casing displacement (m) and velocity (m/s), x and y.
#[derive(Debug, Clone, Copy)]
struct Kinematics {
    displacement: [f64; 2],
    velocity: [f64; 2],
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
    contact: Option<ContactOperator>,
    reduced: &'a ReducedSystem,
}

/// The linear response the contact sees: rotor-minus-casing displacement
/// and velocity (x, y) at every internal step (m, m/s).
struct LinearContact {
    displacement: [Vec<f64>; 2],
    velocity: [Vec<f64>; 2],
}

/// Sums of squares of the contact response of every probe over the first
/// and the last quarter of the recording, for the growth check.
struct Quarters {
    quarter: usize,
    kept: usize,
    first: Vec<f64>,
    last: Vec<f64>,
}

impl Quarters {
    fn new(kept: usize, probes: usize) -> Quarters {
        Quarters {
            quarter: kept / 4,
            kept,
            first: vec![0.0; probes],
            last: vec![0.0; probes],
        }
    }

    fn add(&mut self, sample: usize, probe: usize, value: f64) {
        if sample < self.quarter {
            self.first[probe] += value * value;
        } else if sample >= self.kept - self.quarter {
            self.last[probe] += value * value;
        }
    }

    /// The largest RMS ratio, last quarter over first, of the probes whose
    /// contact response is not zero at first.
    fn growth(&self) -> Option<f64> {
        (self.first.iter().zip(&self.last))
            .filter(|(f, _)| **f > 0.0 && self.quarter > 0)
            .map(|(f, l)| (l / f).sqrt())
            .reduce(f64::max)
    }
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
            omega_sq,
            contact,
            reduced,
        }
    }

    /// The internal grid: sample k is the state after step k.
    fn grid(&self) -> Grid {
        Grid {
            first_time: self.plan.start + self.plan.time_step,
            dt: self.plan.time_step,
            len: self.plan.steps,
        }
    }

    /// Runs from `plan.start` to the end; `record_from` (s) is the first
    /// time whose samples are kept. The response is the linear one
    /// (`sim::linear`: unbalance, tones, background, in closed form) plus,
    /// with a rub, the response to the contact forces, integrated from rest
    /// at `plan.start` (superposition: the structure is linear, only the
    /// contact force depends on the motion, through the total rotor–casing
    /// displacement and velocity).
    pub fn run(&self, record_from: f64, track_energy: bool) -> Result<RawOutput, SimError> {
        let dt = self.plan.time_step;
        let first_step = ((record_from - self.plan.start) / dt).round().max(1.0) as usize - 1;
        let kept = self.plan.steps - first_step;
        let mut outputs: Vec<Output> = (self.probe_rows.iter().zip(&self.scenario.outputs))
            .map(|(row, p)| Output {
                row: row.clone(),
                quantity: p.quantity,
                from: first_step,
            })
            .collect();
        if let Some(op) = &self.contact {
            for quantity in [Quantity::Displacement, Quantity::Velocity] {
                outputs.extend(op.rel.iter().map(|row| Output {
                    row: row.clone(),
                    quantity,
                    from: 0,
                }));
            }
        }
        let mut linear =
            super::linear::response(self.scenario, self.reduced, self.grid(), &outputs)?;
        let contact = (self.contact.is_some()).then(|| {
            let mut rel = linear.split_off(self.probe_rows.len());
            let velocity = [rel.remove(2), rel.remove(2)];
            LinearContact {
                displacement: [rel.remove(0), rel.remove(0)],
                velocity,
            }
        });
        let mut out = RawOutput {
            plan: self.plan,
            first_step,
            probes: linear,
            rub_force: [vec![0.0; kept], vec![0.0; kept]],
            energy: track_energy.then(|| Vec::with_capacity(kept)),
            events: Vec::new(),
            max_newton_iterations: 0,
        };
        if let (Some(lin), Some(op), Some(rub)) = (contact, &self.contact, &self.scenario.rub) {
            self.integrate_contact(&mut out, &lin, op, rub)?;
        }
        Ok(out)
    }

    /// Integrates the response to the contact forces from rest and adds it
    /// to the probes of `out`; fills the rub force, events and energy.
    fn integrate_contact(
        &self,
        out: &mut RawOutput,
        lin: &LinearContact,
        op: &ContactOperator,
        rub: &Rub,
    ) -> Result<(), SimError> {
        let r = self.reduced.size();
        let dt = self.plan.time_step;
        let nm = self.newmark;
        let first_step = out.first_step;
        let mut quarters = Quarters::new(self.plan.steps - first_step, self.probe_rows.len());
        let mut tracker = ContactTracker::new(rub.blades);
        let (mut q, mut v, mut a) = (vec![0.0; r], vec![0.0; r], vec![0.0; r]);
        let (mut d_n, mut dv_n, mut da_n) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let (mut hist, mut rhs, mut q_new) = (vec![0.0; r], vec![0.0; r], vec![0.0; r]);
        let (half_dt, two_over_dt) = (0.5 * dt, 2.0 / dt);
        for step in 0..self.plan.steps {
            let t = self.plan.start + (step + 1) as f64 * dt;
            // S q' = a + a0 q + a2 v + D w with w = a1 q + v (no external
            // force: the contact response only). Since
            // D = (S − a0 I − Λ)/a1, S⁻¹ D w = w/a1 − S⁻¹ (a0 I + Λ) w/a1, so
            // q' = q + (Δt/2) v + S⁻¹ g, g = a + (2/Δt) v − Λ (q + (Δt/2) v):
            // one dense product per step (β = 1/4, γ = 1/2).
            for i in 0..r {
                hist[i] = q[i] + half_dt * v[i];
                rhs[i] = a[i] + two_over_dt * v[i] - self.omega_sq[i] * hist[i];
            }
            matvec(&self.s_inv, &rhs, &mut q_new);
            for i in 0..r {
                q_new[i] += hist[i];
            }
            let predicted = [dot(&op.rel[0], &q_new), dot(&op.rel[1], &q_new)];
            let external = Kinematics {
                displacement: [0, 1].map(|k| lin.displacement[k][step]),
                velocity: [0, 1].map(|k| lin.velocity[k][step]),
            };
            let previous = Kinematics {
                displacement: d_n,
                velocity: dv_n,
            };
            let (d, force, iters) =
                self.solve_contact(op, rub, &mut tracker, t, predicted, previous, external)?;
            out.max_newton_iterations = out.max_newton_iterations.max(iters);
            for ((qi, rx), ry) in q_new.iter_mut().zip(&op.response[0]).zip(&op.response[1]) {
                *qi += rx * force[0] + ry * force[1];
            }
            let dv = [0, 1].map(|k| nm.a1 * (d[k] - d_n[k]) - dv_n[k]);
            let da = [0, 1].map(|k| nm.a0 * (d[k] - d_n[k]) - nm.a2 * dv_n[k] - da_n[k]);
            let total = [0, 1].map(|k| d[k] + external.displacement[k]);
            let blown = total[0].hypot(total[1]).partial_cmp(&BLOW_UP_DISPLACEMENT)
                != Some(std::cmp::Ordering::Less);
            if blown {
                return Err(self.blow_up(
                    t,
                    format!(
                        "rotor–casing displacement {:.3e} m",
                        total[0].hypot(total[1])
                    ),
                ));
            }
            tracker.advance(t, dt);
            (d_n, dv_n, da_n) = (d, dv, da);
            for i in 0..r {
                let a_new = nm.a0 * (q_new[i] - q[i]) - nm.a2 * v[i] - a[i];
                v[i] = nm.a1 * (q_new[i] - q[i]) - v[i];
                a[i] = a_new;
                q[i] = q_new[i];
            }
            if step < first_step {
                continue;
            }
            let sample = step - first_step;
            for (k, (row, p)) in self
                .probe_rows
                .iter()
                .zip(&self.scenario.outputs)
                .enumerate()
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
                quarters.add(sample, k, value);
                out.probes[k][sample] += value;
            }
            out.rub_force[0][sample] = force[0];
            out.rub_force[1][sample] = force[1];
            if let Some(e) = out.energy.as_mut() {
                let kinetic: f64 = v.iter().map(|x| 0.5 * x * x).sum();
                let strain: f64 = q
                    .iter()
                    .zip(&self.omega_sq)
                    .map(|(x, w2)| 0.5 * w2 * x * x)
                    .sum();
                e.push(kinetic + strain + tracker.potential(Some(rub)));
            }
        }
        // A linear, damped response cannot grow; the contact response can
        // (friction feeds energy into a mode): it must be steady.
        let limit = self.scenario.integration.max_rms_growth;
        if let Some(ratio) = quarters.growth().filter(|&r| r > limit) {
            return Err(SimError::SelfExcited {
                scenario: self.scenario.name.clone(),
                growth: ratio,
                limit,
            });
        }
        out.events = tracker.finish(self.scenario.integration.duration);
        Ok(())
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

    /// Newton on the contact response d = d_pred + H F(d + d_ext, ḋ(d) + ḋ_ext),
    /// with d_pred the contact response predicted without the new force and
    /// d_ext the linear response; returns d (contact part), F and the
    /// iterations.
    #[allow(clippy::too_many_arguments)]
    fn solve_contact(
        &self,
        op: &ContactOperator,
        rub: &Rub,
        tracker: &mut ContactTracker,
        t: f64,
        predicted: [f64; 2],
        previous: Kinematics,
        external: Kinematics,
    ) -> Result<([f64; 2], [f64; 2], usize), SimError> {
        let nm = self.newmark;
        let h = op.compliance;
        let mut d = predicted;
        let total = |d: [f64; 2]| {
            let rate = [0, 1].map(|k| {
                nm.a1 * (d[k] - previous.displacement[k]) - previous.velocity[k]
                    + external.velocity[k]
            });
            ([0, 1].map(|k| d[k] + external.displacement[k]), rate)
        };
        for iter in 1..=MAX_NEWTON {
            let (disp, rate) = total(d);
            let force = self.contact_force(rub, tracker, t, disp, rate);
            if force.force == [0.0; 2] {
                return Ok((d, force.force, iter));
            }
            let g = [0, 1]
                .map(|i| d[i] - predicted[i] - h[i][0] * force.force[0] - h[i][1] * force.force[1]);
            // J = I − H dF/dd (total derivative through ḋ(d)).
            let hj = |i: usize, j: usize| {
                h[i][0] * force.d_force_d_disp[0][j] + h[i][1] * force.d_force_d_disp[1][j]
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
            let (disp, rate) = total(d);
            if step[0].hypot(step[1]) < NEWTON_TOL + 1e-9 * disp[0].hypot(disp[1]) {
                let force = self.contact_force(rub, tracker, t, disp, rate).force;
                return Ok((d, force, iter));
            }
        }
        Err(SimError::NoConvergence {
            scenario: self.scenario.name.clone(),
            time_s: t,
        })
    }
}
