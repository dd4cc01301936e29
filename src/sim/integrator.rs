//! Newmark average-acceleration integration of the response to the rub
//! forces, in a basis of undamped modes, with the rub force implicit
//! (Wang et al. 2019 integrate with Newmark too, Section 3); generalised-α
//! (`sim::scheme`) is the dissipative option, stepped the same way with
//! its own constants.
//!
//! The structure is linear and only the contact force depends on its
//! motion, so a run is the linear response to every other force (unbalance,
//! tones, background: `sim::linear`, in closed form) plus the response to
//! the contact forces, integrated here from rest: Newmark in the complex
//! modes (`sim::contact_modes`, O(modes) a step), any scheme in modal
//! coordinates q (u = Φ_r q, Φ_rᵀ M Φ_r = I), where each step solves
//! S q_{n+1} = R^T F + (history terms), S = a0 I + a1 D + Λ, with D the
//! projected damping and gyroscopic matrix at the speed, so S⁻¹ is formed
//! once at a constant speed and once per speed segment
//! (`propagate::segments`) under a speed profile ([`ContactResponse`]
//! is what the two forms share). The rub force depends only on the
//! rotor–casing relative displacement, the linear part's d_ext plus the
//! contact part's d = R q, so d = d_pred + H F(d + d_ext, ḋ(d) + ḋ_ext),
//! H = R S⁻¹ Rᵀ (2 × 2),
//! is solved by Newton on 2 unknowns each step, with ḋ tied to d by the
//! Newmark relations: the contact is fully implicit, the linear part never
//! refactorised. With every mode retained this is exactly the full-order
//! Newmark scheme for the contact response.

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use super::SimError;
use super::contact_modes::ContactModes;
use super::events::ContactEvent;
use super::events::ContactTracker;
use super::linear::{Grid, Output};
use super::looseness::LooseMount;
use super::propagate::{ModeTrack, Segment, segments};
use super::scenario::{Quantity, Rub, Scenario};
use super::scheme::Scheme;
use super::speed::SpoolSpeeds;
use crate::dot::dot;
use crate::modal::ReducedSystem;
use crate::model::DOF_PER_NODE;
use crate::rub::{BladeAngle, BladeForce};

/// Relative displacement above which a run counts as blown up (m): two
/// orders of magnitude beyond any blade-tip clearance.
const BLOW_UP_DISPLACEMENT: f64 = 1.0;
/// Newton iterations allowed per step.
const MAX_NEWTON: usize = 50;
/// Newton tolerance on the relative displacement (m).
const NEWTON_TOL: f64 = 1e-13;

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
            .map(|beta| 2.0 * beta / top_speed(s, pad) / g.steps_per_dent as f64);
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

/// The highest inner speed Ω1 (rad/s) over a run with `pad` (s) before
/// and after: it sets the step that resolves the blades' passage through a
/// dent (the scenario's speed when it is constant).
fn top_speed(s: &Scenario, pad: f64) -> f64 {
    top_speeds(s, pad)[0]
}

/// The highest inner and outer speeds (rad/s) over a run with `pad` (s)
/// before and after: the tolerances of the speed segments scale with them.
fn top_speeds(s: &Scenario, pad: f64) -> [f64; 2] {
    let g = &s.integration;
    let margin = pad + 1.0 / g.output_rate_hz;
    let speeds = s.speeds();
    [&speeds.inner, &speeds.outer].map(|p| p.range(-g.settle - margin, g.duration + margin).1)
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

/// A relative displacement (m) and velocity (m/s), x and y.
#[derive(Debug, Clone, Copy, Default)]
struct Kinematics {
    displacement: [f64; 2],
    velocity: [f64; 2],
}

/// Most nonlinear elements one run may have (rub plus loose mounts).
const MAX_ELEMENTS: usize = 4;

/// A force that depends on the motion: the blade-casing contact, or a
/// loose mount's stop.
#[derive(Clone, Copy)]
enum Law<'a> {
    Rub(&'a Rub),
    Mount(&'a LooseMount),
}

/// A nonlinear element in modal coordinates: its force F acts on the
/// 2-component displacement d = R q (rotor minus casing for the rub, the
/// mount node's for a mount) as Rᵀ F.
struct Element<'a> {
    law: Law<'a>,
    /// R: the rows of Φ_r giving d.
    rel: [Vec<f64>; 2],
}

/// The effective matrix of the step at one speed and what follows from it.
struct Effective {
    /// S⁻¹, S = A I + B D(Ω) + E Λ (`Scheme::effective`), r × r row-major.
    s_inv: Vec<f64>,
    /// (1 − αf) S⁻¹ Rᵀ of each element: the modal response to a unit new
    /// force in x and y.
    response: Vec<[Vec<f64>; 2]>,
    /// H = (1 − αf) R S⁻¹ Rᵀ of all elements stacked (m/N), (2m)² row-major.
    compliance: Vec<f64>,
}

impl Effective {
    /// Forms S at inner speed Ω1 (rad/s) and ratio κ and inverts it.
    fn at(
        reduced: &ReducedSystem,
        scheme: Scheme,
        elements: &[Element],
        [inner, outer]: [f64; 2],
    ) -> Effective {
        let r = reduced.size();
        let d = reduced.damping_at_speeds(inner, outer);
        let omega_sq = reduced.omega_squared();
        let (mass, damping, stiffness) = scheme.effective();
        let s = DMatrix::from_fn(r, r, |i, j| {
            damping * d[(i, j)]
                + if i == j {
                    mass + stiffness * omega_sq[i]
                } else {
                    0.0
                }
        });
        let s_inv = s
            .try_inverse()
            .expect("the effective matrix A I + B D + E Λ is regular");
        // The new force enters with weight 1 − αf (1 for Newmark).
        let weight = 1.0 - scheme.alpha_f;
        let response: Vec<[Vec<f64>; 2]> = (elements.iter())
            .map(|e| {
                [0, 1].map(|dir| {
                    (0..r)
                        .map(|i| {
                            weight * (0..r).map(|j| s_inv[(i, j)] * e.rel[dir][j]).sum::<f64>()
                        })
                        .collect::<Vec<f64>>()
                })
            })
            .collect();
        let n = 2 * elements.len();
        let compliance = (0..n * n)
            .map(|k| {
                let (a, b) = (k / n, k % n);
                dot(&elements[a / 2].rel[a % 2], &response[b / 2][b % 2])
            })
            .collect();
        Effective {
            s_inv: (0..r * r).map(|k| s_inv[(k / r, k % r)]).collect(),
            response,
            compliance,
        }
    }
}

/// The structure's response to the nonlinear forces, one scheme's steps:
/// each step predicts the elements' response without the new forces,
/// solves them (`Integrator::solve`, through the compliance H) and closes.
pub(crate) trait ContactResponse {
    /// Enters speed segment `k` before its first step.
    fn enter(&mut self, k: usize) -> Result<(), SimError>;
    /// Starts a step: the state without the new forces; returns each
    /// element's predicted response d (m).
    fn predict(&mut self) -> Vec<[f64; 2]>;
    /// H: the elements' response to unit new forces, (2m)² row-major (m/N).
    fn compliance(&self) -> &[f64];
    /// Ends the step with the new forces (N).
    fn close(&mut self, forces: &[[f64; 2]]);
    /// Probe `k` now (its SI unit).
    fn probe(&self, k: usize) -> f64;
    /// ½q̇ᵀq̇ + ½qᵀΛq now (J).
    fn energy(&self) -> f64;
}

/// The step in the modal coordinates q, q̇, q̈: a dense product with S⁻¹
/// a step; any [`Scheme`].
struct Physical<'i, 'a> {
    it: &'i Integrator<'a>,
    effective: Option<Effective>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    q_new: Vec<f64>,
    /// The step's history terms (`Scheme::history`).
    hist: Vec<f64>,
    rhs: Vec<f64>,
    /// Each element's force at the previous step: generalised-α weighs it
    /// by αf in the balance.
    force_n: Vec<[f64; 2]>,
}

impl<'i, 'a> Physical<'i, 'a> {
    fn new(it: &'i Integrator<'a>) -> Physical<'i, 'a> {
        let r = it.reduced.size();
        Physical {
            it,
            effective: None,
            q: vec![0.0; r],
            v: vec![0.0; r],
            a: vec![0.0; r],
            q_new: vec![0.0; r],
            hist: vec![0.0; r],
            rhs: vec![0.0; r],
            force_n: vec![[0.0; 2]; it.elements.len()],
        }
    }

    fn effective(&self) -> &Effective {
        self.effective
            .as_ref()
            .expect("a segment entered before stepping")
    }
}

impl ContactResponse for Physical<'_, '_> {
    fn enter(&mut self, k: usize) -> Result<(), SimError> {
        self.effective = Some(self.it.effective(k));
        Ok(())
    }

    fn predict(&mut self) -> Vec<[f64; 2]> {
        let (scheme, r) = (self.it.scheme, self.q.len());
        // q' = h + S⁻¹ (g + αf Rᵀ F_n) + (1 − αf) S⁻¹ Rᵀ F_{n+1}, the
        // damping matrix eliminated from the history (`Scheme::history`;
        // no external force: the nonlinear response only): one dense
        // product per step.
        for i in 0..r {
            (self.hist[i], self.rhs[i]) =
                scheme.history(self.it.omega_sq[i], self.q[i], self.v[i], self.a[i]);
        }
        if scheme.alpha_f != 0.0 {
            for (e, f) in self.it.elements.iter().zip(&self.force_n) {
                for (dir, fd) in f.iter().enumerate().filter(|(_, f)| **f != 0.0) {
                    for (x, row) in self.rhs.iter_mut().zip(&e.rel[dir]) {
                        *x += scheme.alpha_f * fd * row;
                    }
                }
            }
        }
        let effective = self
            .effective
            .as_ref()
            .expect("a segment entered before stepping");
        matvec(&effective.s_inv, &self.rhs, &mut self.q_new);
        for (q, h) in self.q_new.iter_mut().zip(&self.hist) {
            *q += h;
        }
        (self.it.elements.iter())
            .map(|e| [dot(&e.rel[0], &self.q_new), dot(&e.rel[1], &self.q_new)])
            .collect()
    }

    fn compliance(&self) -> &[f64] {
        &self.effective().compliance
    }

    fn close(&mut self, forces: &[[f64; 2]]) {
        let scheme = self.it.scheme;
        let effective = self
            .effective
            .as_ref()
            .expect("a segment entered before stepping");
        for (response, f) in effective.response.iter().zip(forces) {
            for ((qi, rx), ry) in self.q_new.iter_mut().zip(&response[0]).zip(&response[1]) {
                *qi += rx * f[0] + ry * f[1];
            }
        }
        self.force_n = forces.to_vec();
        for i in 0..self.q.len() {
            let dq = self.q_new[i] - self.q[i];
            let a_new = scheme.acceleration(dq, self.v[i], self.a[i]);
            self.v[i] = scheme.velocity(dq, self.v[i], self.a[i]);
            self.a[i] = a_new;
            self.q[i] = self.q_new[i];
        }
    }

    fn probe(&self, k: usize) -> f64 {
        let state = match self.it.scenario.outputs[k].quantity {
            Quantity::Displacement => &self.q,
            Quantity::Velocity => &self.v,
            Quantity::Acceleration => &self.a,
        };
        dot(&self.it.probe_rows[k], state)
    }

    fn energy(&self) -> f64 {
        let kinetic: f64 = self.v.iter().map(|x| 0.5 * x * x).sum();
        let strain: f64 = (self.q.iter().zip(&self.it.omega_sq))
            .map(|(x, w2)| 0.5 * w2 * x * x)
            .sum();
        kinetic + strain
    }
}

/// Where the contact response is stepped: Newmark in the complex modes
/// (`sim::contact_modes`: O(modes) a step), any scheme in the modal
/// coordinates (a dense product a step; generalised-α has no diagonal
/// form there).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stepping {
    Modes,
    Physical,
}

/// A prepared integration of one scenario.
pub struct Integrator<'a> {
    scenario: &'a Scenario,
    plan: StepPlan,
    scheme: Scheme,
    omega_sq: Vec<f64>,
    probe_rows: Vec<Vec<f64>>,
    elements: Vec<Element<'a>>,
    /// The spools' speeds against time.
    speeds: SpoolSpeeds,
    /// Where the speed is re-sampled (one segment at a constant speed).
    segments: Vec<Segment>,
    reduced: &'a ReducedSystem,
    /// Blade b's angle ahead of the shaft's, 2π (b + 1)/N (rad), with a rub.
    blade_offsets: Vec<BladeAngle>,
}

/// The linear response each element sees: its displacement and velocity
/// (x, y) at every internal step (m, m/s).
struct LinearPart {
    displacement: [Vec<f64>; 2],
    velocity: [Vec<f64>; 2],
}

/// Shortest stationary stretch the growth check reads (s): shorter, a
/// quarter holds too few periods of the slowest lines to compare RMS.
const MIN_GROWTH_SPAN_S: f64 = 0.5;

/// The largest RMS ratio, last quarter over first, of the contact
/// response of any probe over its stationary stretch `from..` (samples):
/// 1 for a steady response, > 1 for a growing one; `None` when the stretch
/// is too short or the response is zero at first.
fn contact_growth(contact: &[Vec<f64>], from: usize, min_len: usize) -> Option<f64> {
    let mean_square = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    (contact.iter())
        .filter_map(|series| {
            let x = series.get(from..).filter(|x| x.len() >= min_len)?;
            let quarter = x.len() / 4;
            let (first, last) = (
                mean_square(&x[..quarter]),
                mean_square(&x[x.len() - quarter..]),
            );
            (first > 0.0).then(|| (last / first).sqrt())
        })
        .reduce(f64::max)
}

impl<'a> Integrator<'a> {
    /// Precomputes the projections and the speed segments of the run.
    pub fn new(
        scenario: &'a Scenario,
        reduced: &'a ReducedSystem,
        plan: StepPlan,
    ) -> Integrator<'a> {
        let r = reduced.size();
        let phi = reduced.basis();
        let row = |dof: usize| -> Vec<f64> { (0..r).map(|j| phi[(dof, j)]).collect() };
        let difference = |a: Vec<f64>, b: Vec<f64>| -> Vec<f64> {
            a.iter().zip(&b).map(|(x, y)| x - y).collect()
        };
        let rub = scenario.rub.iter().map(|rub| {
            let rel = [0, 1].map(|dir| {
                difference(
                    row(DOF_PER_NODE * rub.rotor_node + dir),
                    row(DOF_PER_NODE * rub.casing_node + dir),
                )
            });
            Element {
                law: Law::Rub(rub),
                rel,
            }
        });
        let mounts = (scenario.loose_mounts.iter()).map(|m| Element {
            law: Law::Mount(m),
            rel: [0, 1].map(|dir| row(DOF_PER_NODE * m.node + dir)),
        });
        let mut integrator = Integrator {
            scenario,
            plan,
            scheme: Scheme::new(scenario.integration.scheme, plan.time_step),
            probe_rows: scenario.outputs.iter().map(|p| row(p.dof())).collect(),
            omega_sq: reduced.omega_squared().to_vec(),
            elements: rub.chain(mounts).collect(),
            speeds: scenario.speeds(),
            segments: vec![Segment {
                first_step: 0,
                speed: scenario.spin,
                outer_speed: scenario.ratio * scenario.spin,
            }],
            reduced,
            blade_offsets: (scenario.rub.iter())
                .flat_map(|r| {
                    (0..r.blades).map(|b| BladeAngle::new(TAU * (b + 1) as f64 / r.blades as f64))
                })
                .collect(),
        };
        if !integrator.speeds.is_constant() {
            let tolerance =
                top_speeds(scenario, 0.0).map(|w| scenario.integration.speed_tolerance() * w);
            integrator.segments = segments(&integrator.speeds, integrator.grid(), tolerance);
        }
        integrator
    }

    /// The effective matrix of segment `k`.
    fn effective(&self, k: usize) -> Effective {
        Effective::at(
            self.reduced,
            self.scheme,
            &self.elements,
            self.segments[k].speeds(),
        )
    }

    /// The speed segments of the run: one at a constant speed, else where
    /// the modes and the Newmark matrix are re-derived.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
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
        let stepping = match self.scheme.is_newmark() {
            true => Stepping::Modes,
            false => Stepping::Physical,
        };
        self.run_stepped(record_from, track_energy, stepping)
    }

    /// [`Self::run`] with the contact response stepped as `stepping` says.
    fn run_stepped(
        &self,
        record_from: f64,
        track_energy: bool,
        stepping: Stepping,
    ) -> Result<RawOutput, SimError> {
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
        for e in &self.elements {
            for quantity in [Quantity::Displacement, Quantity::Velocity] {
                outputs.extend(e.rel.iter().map(|row| Output {
                    row: row.clone(),
                    quantity,
                    from: 0,
                }));
            }
        }
        let mut linear = if self.speeds.is_constant() {
            super::linear::response(self.scenario, self.reduced, self.grid(), &outputs)?
        } else {
            super::propagate::response(
                self.scenario,
                self.reduced,
                self.grid(),
                &outputs,
                &self.segments,
            )?
        };
        let mut rest = linear.split_off(self.probe_rows.len()).into_iter();
        let parts: Vec<LinearPart> = (self.elements.iter())
            .map(|_| {
                let mut next = || rest.next().expect("four series per element");
                let displacement = [next(), next()];
                LinearPart {
                    displacement,
                    velocity: [next(), next()],
                }
            })
            .collect();
        let mut out = RawOutput {
            plan: self.plan,
            first_step,
            probes: linear,
            rub_force: [vec![0.0; kept], vec![0.0; kept]],
            energy: track_energy.then(|| Vec::with_capacity(kept)),
            events: Vec::new(),
            max_newton_iterations: 0,
        };
        if !self.elements.is_empty() {
            let probes = outputs[..self.probe_rows.len()].to_vec();
            self.integrate_nonlinear(&mut out, &parts, probes, (stepping, track_energy))?;
        }
        Ok(out)
    }

    /// Integrates the response to the nonlinear forces from rest and adds
    /// it to the probes of `out` (`probes`: their outputs of the modal
    /// state); fills the rub force, events and energy.
    fn integrate_nonlinear(
        &self,
        out: &mut RawOutput,
        lin: &[LinearPart],
        probes: Vec<Output>,
        (stepping, track_energy): (Stepping, bool),
    ) -> Result<(), SimError> {
        if stepping == Stepping::Physical {
            return self.integrate_with(out, lin, Physical::new(self));
        }
        let rows = (self.elements.iter())
            .flat_map(|e| e.rel.iter().map(Vec::as_slice))
            .collect();
        let modes = ContactModes::new(
            ModeTrack::new(self.scenario, self.reduced),
            &self.segments,
            self.plan.time_step,
            rows,
            probes,
            (&self.omega_sq, track_energy),
        );
        self.integrate_with(out, lin, modes)
    }

    /// [`Self::integrate_nonlinear`] with the structure stepped by `structure`.
    fn integrate_with(
        &self,
        out: &mut RawOutput,
        lin: &[LinearPart],
        mut structure: impl ContactResponse,
    ) -> Result<(), SimError> {
        let dt = self.plan.time_step;
        let scheme = self.scheme;
        let m = self.elements.len();
        let first_step = out.first_step;
        let kept = self.plan.steps - first_step;
        let mut response = vec![vec![0.0; kept]; self.probe_rows.len()];
        let rub = self.scenario.rub.as_ref();
        let mut tracker = rub.map(|rb| ContactTracker::new(rb.blades));
        let mut previous = vec![Kinematics::default(); m];
        let mut accel_n = vec![[0.0; 2]; m];
        structure.enter(0)?;
        let mut next_segment = 1;
        // The inner spool at the end of each step, for the blades' angles.
        let mut inner = rub.map(|_| (self.speeds.inner).states_on(self.plan.start + dt, dt));
        for step in 0..self.plan.steps {
            if (self.segments.get(next_segment)).is_some_and(|sg| sg.first_step == step) {
                structure.enter(next_segment)?;
                next_segment += 1;
            }
            let t = self.plan.start + (step + 1) as f64 * dt;
            let predicted = structure.predict();
            let external: Vec<Kinematics> = (lin.iter())
                .map(|l| Kinematics {
                    displacement: [0, 1].map(|k| l.displacement[k][step]),
                    velocity: [0, 1].map(|k| l.velocity[k][step]),
                })
                .collect();
            let step_state = Step {
                t,
                inner: (inner.as_mut().and_then(Iterator::next))
                    .map(|(turned, spin, _)| (BladeAngle::new(turned), spin)),
                predicted: &predicted,
                previous: &previous,
                previous_acceleration: &accel_n,
                external: &external,
            };
            let (d, forces, iters) =
                self.solve(&step_state, structure.compliance(), &mut tracker)?;
            out.max_newton_iterations = out.max_newton_iterations.max(iters);
            structure.close(&forces);
            for k in 0..m {
                let total = [0, 1].map(|i| d[k][i] + external[k].displacement[i]);
                if total[0].hypot(total[1]).partial_cmp(&BLOW_UP_DISPLACEMENT)
                    != Some(std::cmp::Ordering::Less)
                {
                    return Err(self.blow_up(
                        t,
                        format!(
                            "{} displacement {:.3e} m",
                            self.elements[k].what(),
                            total[0].hypot(total[1])
                        ),
                    ));
                }
                let p = previous[k];
                let dd = [0, 1].map(|i| d[k][i] - p.displacement[i]);
                let pa = accel_n[k];
                let dv = [0, 1].map(|i| scheme.velocity(dd[i], p.velocity[i], pa[i]));
                let da = [0, 1].map(|i| scheme.acceleration(dd[i], p.velocity[i], pa[i]));
                previous[k] = Kinematics {
                    displacement: d[k],
                    velocity: dv,
                };
                accel_n[k] = da;
            }
            if let Some(tr) = tracker.as_mut() {
                tr.advance(t, dt);
            }
            if step < first_step {
                continue;
            }
            let sample = step - first_step;
            for (k, p) in self.scenario.outputs.iter().enumerate() {
                let value = structure.probe(k);
                if !value.is_finite() {
                    return Err(self.blow_up(t, format!("{} = {value}", p.name())));
                }
                response[k][sample] = value;
                out.probes[k][sample] += value;
            }
            if let Some(k) = self
                .elements
                .iter()
                .position(|e| matches!(e.law, Law::Rub(_)))
            {
                out.rub_force[0][sample] = forces[k][0];
                out.rub_force[1][sample] = forces[k][1];
            }
            if let Some(e) = out.energy.as_mut() {
                let stops: f64 = (self.elements.iter().zip(&d))
                    .map(|(el, d)| match el.law {
                        Law::Mount(mount) => mount.potential(*d),
                        Law::Rub(_) => 0.0,
                    })
                    .sum();
                let contact = tracker.as_ref().map_or(0.0, |tr| tr.potential(rub));
                e.push(structure.energy() + stops + contact);
            }
        }
        let events =
            tracker.map_or_else(Vec::new, |tr| tr.finish(self.scenario.integration.duration));
        self.check_growth(&response, &events)?;
        out.events = events;
        Ok(())
    }

    /// A linear, damped response cannot grow; the nonlinear response can
    /// (friction feeds energy into a mode): it must be steady where it is
    /// meant to be — after the clearance has stopped changing and the first
    /// contact has happened.
    /// Under a changing speed the response is not meant to be steady (it
    /// follows the speed through resonances), so there only the blow-up
    /// checks hold.
    fn check_growth(&self, response: &[Vec<f64>], events: &[ContactEvent]) -> Result<(), SimError> {
        if !self.speeds.is_constant() {
            return Ok(());
        }
        let dt = self.plan.time_step;
        let kept = response.first().map_or(0, Vec::len);
        let first_contact = match self.scenario.rub {
            Some(_) => events.first().map_or(f64::INFINITY, |e| e.start_s),
            None => 0.0,
        };
        let settled = (self.scenario.rub.as_ref())
            .and_then(|r| r.closure.settled_from())
            .unwrap_or(0.0);
        let steady_from = settled.max(first_contact).max(0.0);
        let from = ((steady_from / dt).ceil() as usize).min(kept);
        let min_len = (MIN_GROWTH_SPAN_S / dt) as usize;
        let limit = self.scenario.integration.max_rms_growth;
        match contact_growth(response, from, min_len).filter(|&r| r > limit) {
            Some(ratio) => Err(SimError::SelfExcited {
                scenario: self.scenario.name.clone(),
                growth: ratio,
                limit,
            }),
            None => Ok(()),
        }
    }

    fn blow_up(&self, t: f64, detail: String) -> SimError {
        SimError::BlowUp {
            scenario: self.scenario.name.clone(),
            time_s: t,
            detail,
        }
    }

    /// Total rub force of every blade at the end of step `s` for relative
    /// displacement d (m) and velocity ḋ (m/s), with its total derivative
    /// dF/dd = ∂F/∂d + a1 ∂F/∂ḋ (the Newmark ḋ(d)) in `d_force_d_disp`;
    /// each blade's evaluation is staged in the tracker.
    fn contact_force(
        &self,
        rub: &Rub,
        tracker: &mut ContactTracker,
        s: &Step,
        d: [f64; 2],
        dv: [f64; 2],
    ) -> BladeForce {
        let (shaft, spin) = s.inner.expect("a rub's step has the spool's state");
        let t = s.t;
        let a1 = self.scheme.c1;
        let mut total = BladeForce::default();
        for (blade, offset) in self.blade_offsets.iter().enumerate() {
            let bf = rub.law.blade_force(
                &rub.tip_gap(blade, t),
                &shaft.turned(offset),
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

    /// An element's force (N) and its total derivative dF/dd (N/m) at the
    /// end of step `s` for its total displacement d (m) and velocity ḋ (m/s).
    fn element_force(
        &self,
        law: Law,
        tracker: &mut Option<ContactTracker>,
        s: &Step,
        d: [f64; 2],
        dv: [f64; 2],
    ) -> ([f64; 2], [[f64; 2]; 2]) {
        match law {
            Law::Rub(rub) => {
                let tr = tracker.as_mut().expect("a rub has its contact tracker");
                let f = self.contact_force(rub, tr, s, d, dv);
                (f.force, f.d_force_d_disp)
            }
            Law::Mount(mount) => mount.force(d),
        }
    }

    /// Newton on the elements' responses, stacked: d = d_pred + H F(d +
    /// d_ext, ḋ(d) + ḋ_ext), d_pred the response predicted without the new
    /// forces and d_ext the linear part; returns d (the elements' own
    /// response), F and the iterations.
    fn solve(
        &self,
        s: &Step,
        compliance: &[f64],
        tracker: &mut Option<ContactTracker>,
    ) -> Result<Solved, SimError> {
        let scheme = self.scheme;
        let m = self.elements.len();
        let n = 2 * m;
        let h = |a: usize, b: usize| compliance[a * n + b];
        let mut d = s.predicted.to_vec();
        let total = |k: usize, d: [f64; 2]| {
            let (p, pa, e) = (s.previous[k], s.previous_acceleration[k], s.external[k]);
            let rate = [0, 1].map(|i| {
                scheme.velocity(d[i] - p.displacement[i], p.velocity[i], pa[i]) + e.velocity[i]
            });
            ([0, 1].map(|i| d[i] + e.displacement[i]), rate)
        };
        let evaluate = |d: &[[f64; 2]], tracker: &mut Option<ContactTracker>| {
            (0..m)
                .map(|k| {
                    let (disp, rate) = total(k, d[k]);
                    self.element_force(self.elements[k].law, tracker, s, disp, rate)
                })
                .collect::<Vec<_>>()
        };
        for iter in 1..=MAX_NEWTON {
            let forces = evaluate(&d, tracker);
            if forces.iter().all(|(f, _)| *f == [0.0; 2]) {
                return Ok((d, forces.into_iter().map(|(f, _)| f).collect(), iter));
            }
            let f = |b: usize| forces[b / 2].0[b % 2];
            // J = I − H dF/dd, dF/dd block-diagonal (each element's own).
            let mut jac = [[0.0; 2 * MAX_ELEMENTS]; 2 * MAX_ELEMENTS];
            let mut g = [0.0; 2 * MAX_ELEMENTS];
            for a in 0..n {
                g[a] = d[a / 2][a % 2]
                    - s.predicted[a / 2][a % 2]
                    - (0..n).map(|b| h(a, b) * f(b)).sum::<f64>();
                for (b, entry) in jac[a].iter_mut().enumerate().take(n) {
                    let (k, j) = (b / 2, b % 2);
                    let hj: f64 = (0..2).map(|i| h(a, 2 * k + i) * forces[k].1[i][j]).sum();
                    *entry = f64::from(u8::from(a == b)) - hj;
                }
            }
            let step = solve_small(&mut jac, &mut g, n)
                .ok_or_else(|| self.blow_up(s.t, "singular contact Jacobian".into()))?;
            let mut size = 0.0_f64;
            let mut reach = 0.0_f64;
            for a in 0..n {
                d[a / 2][a % 2] -= step[a];
                size = size.hypot(step[a]);
            }
            if !size.is_finite() {
                return Err(self.blow_up(s.t, "singular contact Jacobian".into()));
            }
            for (k, dk) in d.iter().enumerate() {
                let (disp, _) = total(k, *dk);
                reach = reach.max(disp[0].hypot(disp[1]));
            }
            if size < NEWTON_TOL + 1e-9 * reach {
                let forces = evaluate(&d, tracker);
                return Ok((d, forces.into_iter().map(|(f, _)| f).collect(), iter));
            }
        }
        Err(SimError::NoConvergence {
            scenario: self.scenario.name.clone(),
            time_s: s.t,
        })
    }
}

/// What the Newton solve gives: each element's own response d (m), its
/// force F (N), and the iterations taken.
type Solved = (Vec<[f64; 2]>, Vec<[f64; 2]>, usize);

/// One step's kinematics for the Newton solve.
struct Step<'s> {
    /// Time at the end of the step (s).
    t: f64,
    /// The inner spool's angle and speed (rad/s) then, with a rub:
    /// evaluated once a step, not per Newton iteration.
    inner: Option<(BladeAngle, f64)>,
    /// Each element's response predicted without the new forces (m).
    predicted: &'s [[f64; 2]],
    /// Each element's response at the previous step.
    previous: &'s [Kinematics],
    /// Each element's response acceleration at the previous step (m/s²).
    previous_acceleration: &'s [[f64; 2]],
    /// Each element's linear part at the end of the step.
    external: &'s [Kinematics],
}

impl Element<'_> {
    /// What the element's displacement is, for messages.
    fn what(&self) -> &'static str {
        match self.law {
            Law::Rub(_) => "rotor–casing",
            Law::Mount(_) => "loose-mount",
        }
    }
}

/// Solves a x = b for the leading n × n block by Gaussian elimination with
/// partial pivoting (n ≤ 2 · MAX_ELEMENTS); `None` if singular.
fn solve_small(
    a: &mut [[f64; 2 * MAX_ELEMENTS]; 2 * MAX_ELEMENTS],
    b: &mut [f64; 2 * MAX_ELEMENTS],
    n: usize,
) -> Option<[f64; 2 * MAX_ELEMENTS]> {
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col] == 0.0 || !a[pivot][col].is_finite() {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let (top, below) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for (row, r) in below.iter_mut().enumerate().take(n - col - 1) {
            let factor = r[col] / pivot_row[col];
            for (x, p) in r[col..n].iter_mut().zip(&pivot_row[col..n]) {
                *x -= factor * p;
            }
            b[col + 1 + row] -= factor * b[col];
        }
    }
    let mut x = [0.0; 2 * MAX_ELEMENTS];
    for row in (0..n).rev() {
        let rest: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - rest) / a[row][row];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rub response stepped in complex modes against the same Newmark
    /// scheme in modal coordinates: the paper's κ = 1.6 rub case (0.3 s,
    /// 30 ms settling), at constant speed and under a 1 %, 2 Hz drift.
    /// Returns the largest RMS difference over the probes and the rub
    /// force, relative to each series' RMS.
    fn modes_against_physical(drift: bool) -> f64 {
        let mut text = std::fs::read_to_string("scenarios/paper_fig10_rub_k1.6.toml").unwrap();
        if drift {
            text = text.replacen(
                "ratio = 1.6",
                "ratio = 1.6\n\n[operating.profile]\nkind = \"drift\"\npercent = 1.0\n\
                 bandwidth_hz = 2.0\nseed = 3",
                1,
            );
        }
        let path = std::env::temp_dir().join(format!("rubsim_contact_modes_{drift}.toml"));
        std::fs::write(&path, text).unwrap();
        let mut s = Scenario::load(&path).unwrap();
        s.integration.settle = 0.03;
        s.integration.duration = 0.3;
        let reduced = crate::sim::default_basis(&s).unwrap();
        let integrator = Integrator::new(&s, &reduced, StepPlan::for_scenario(&s, 0.0));
        assert_eq!(integrator.segments().len() > 1, drift);
        let run = |stepping| integrator.run_stepped(0.0, false, stepping).unwrap();
        let (modes, physical) = (run(Stepping::Modes), run(Stepping::Physical));
        assert!(
            modes.events.len() > 10,
            "{} contact events",
            modes.events.len()
        );
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let series = |r: &RawOutput| -> Vec<Vec<f64>> {
            r.probes.iter().chain(&r.rub_force).cloned().collect()
        };
        (series(&modes).iter().zip(&series(&physical)))
            .map(|(a, b)| {
                let difference: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
                rms(&difference) / rms(b)
            })
            .fold(0.0, f64::max)
    }

    /// At one speed the two forms are one scheme: the same response to
    /// rounding. The physical form's acceleration, 4/h² (Δq − h q̇) − q̈,
    /// carries the rounding of q amplified by 4/(ω h)², 4.5e5 for the
    /// lowest mode (48 Hz) at this run's 9.8 µs step: 1e-9 is 10 × 2.2e-16
    /// × 4/(ω h)² (measured 7.1e-10 on the casing x acceleration, ≤ 5e-12
    /// on every other series).
    #[test]
    fn contact_modes_equal_the_physical_step_at_constant_speed() {
        let difference = modes_against_physical(false);
        assert!(difference < 1e-9, "{difference:e}");
    }

    /// Under a drift the modes are the linear part's, continued between
    /// decompositions: their eigenvectors are those of a matrix within
    /// O(ε²) of the segment's, ε² = `MIXING_SQUARED_PER_TOLERANCE` × the
    /// speed tolerance = 1e-5 at the default, the bound here (measured
    /// 1.0e-6 on the rotor x displacement, 8e-8 on the rub force).
    #[test]
    fn contact_modes_follow_the_physical_step_under_drift() {
        let difference = modes_against_physical(true);
        let bound = crate::sim::propagate::MIXING_SQUARED_PER_TOLERANCE
            * crate::sim::scenario::DEFAULT_SPEED_TOLERANCE;
        assert!(difference < bound, "{difference:e} against {bound:e}");
    }
}
