//! The linear part of a run, in closed form: the steady response of the
//! structure to every excitation that does not depend on its motion —
//! unbalance and engine tones (harmonic: one complex solve
//! (Λ − ω² I + iω D) Q̂ = Φᵀ F̂ per component) and the engine background
//! (periodic random forces: H(f_k) X_k bin by bin through the complex
//! modes), and transient forces (impacts, unbalance steps, bearing
//! defects: their histories transformed on the same grid). The response of
//! a healthy run is exactly this; a rub run adds
//! the response to the contact forces (`integrator`), by superposition.

use nalgebra::{Complex, DMatrix, DVector};

use super::SimError;
use super::background::{ForceSpectra, InverseBuffers};
use super::excitation::{ForceDirection, Phasor};
use super::scenario::{InitialState, Quantity, Scenario};
use crate::modal::{ComplexModes, Modes, ReducedSystem};
use crate::model::DOF_PER_NODE;

/// One signal to evaluate: a row of the modal basis (physical DOF or a
/// combination of them, e.g. rotor minus casing), its quantity, and the
/// first grid sample wanted.
#[derive(Debug, Clone)]
pub struct Output {
    /// c with signal = c · q (r values).
    pub row: Vec<f64>,
    /// Displacement, velocity or acceleration of c · q.
    pub quantity: Quantity,
    /// Samples `from..len` of the grid are returned.
    pub from: usize,
}

impl Output {
    /// Its share of each complex mode of `modes`: c S⁻¹ V_top for a
    /// displacement, c V_vel for a velocity, c V_vel λ for an acceleration
    /// (without the direct part of a force).
    pub(crate) fn observation(&self, modes: &impl Modes) -> Vec<Complex<f64>> {
        match self.quantity {
            Quantity::Displacement => modes.observation_of(&self.row),
            Quantity::Velocity => modes.velocity_observation_of(&self.row),
            Quantity::Acceleration => (modes.velocity_observation_of(&self.row).iter())
                .zip(modes.eigenvalues())
                .map(|(v, l)| v * l)
                .collect(),
        }
    }
}

/// A uniform grid: sample k at `first_time + k · dt` (s), k < `len`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Time of sample 0 (s).
    pub first_time: f64,
    /// Step (s).
    pub dt: f64,
    /// Samples.
    pub len: usize,
}

/// Samples between exact re-evaluations of a rotating phasor (the
/// recurrence in between drifts by ~1e-16 per sample).
const REANCHOR: usize = 1024;

/// Every harmonic force of `s`: the unbalances (forward, m e Ω²), the
/// tones' components, the loose mounts' static loads and the bows' elastic
/// forces.
pub fn phasors(s: &Scenario) -> Vec<Phasor> {
    let unbalance = s.unbalance.iter().map(|u| {
        let w = u.spool.factor(s.ratio) * s.spin;
        Phasor::new(
            u.node,
            w,
            u.moment * w * w,
            u.phase,
            ForceDirection::Forward,
        )
    });
    let tones = s.tones.iter().flat_map(|t| t.phasors(s.spin, s.ratio));
    // A loose mount's static load: a force at ω = 0.
    let preloads = (s.loose_mounts.iter())
        .filter(|m| m.preload != [0.0; 2])
        .map(|m| Phasor {
            omega: 0.0,
            forces: (0..2)
                .map(|d| (DOF_PER_NODE * m.node + d, Complex::new(m.preload[d], 0.0)))
                .collect(),
        });
    let bows = s
        .bows
        .iter()
        .map(|b| b.phasor(&s.model, b.spool.factor(s.ratio) * s.spin));
    unbalance.chain(tones).chain(preloads).chain(bows).collect()
}

/// The rows of Φ_r of a node's x and y DOF.
fn node_rows(reduced: &ReducedSystem, node: usize) -> [Vec<f64>; 2] {
    let phi = reduced.basis();
    [0, 1].map(|d| {
        let dof = DOF_PER_NODE * node + d;
        (0..reduced.size()).map(|j| phi[(dof, j)]).collect()
    })
}

/// The steady modal response Q̂ to one harmonic force.
pub fn modal_amplitude(s: &Scenario, reduced: &ReducedSystem, p: &Phasor) -> Vec<Complex<f64>> {
    let r = reduced.size();
    let d = reduced.damping_at(s.spin, s.ratio);
    let w2 = reduced.omega_squared();
    let w = p.omega;
    let dynamic = DMatrix::from_fn(r, r, |i, j| {
        Complex::new(if i == j { w2[i] - w * w } else { 0.0 }, w * d[(i, j)])
    });
    let phi = reduced.basis();
    let force = DVector::from_fn(r, |j, _| {
        (p.forces.iter())
            .map(|(dof, f)| f * phi[(*dof, j)])
            .sum::<Complex<f64>>()
    });
    dynamic
        .lu()
        .solve(&force)
        .expect("the dynamic stiffness of a damped system is regular")
        .iter()
        .copied()
        .collect()
}

/// The largest excursion of the rotor towards the casing along the
/// direction at angle θ (rad) that the steady harmonic response (unbalance,
/// tones) can reach at the rub: Σ |ρ̂_h|, ρ̂_h the amplitude of the
/// rotor-minus-casing displacement along e_r(θ) of component h (m) — the
/// peak of a sum of sinusoids, reached when their phases align, as they
/// nearly do over many revolutions of incommensurate speeds. 0 without a
/// rub.
pub fn radial_reach(s: &Scenario, reduced: &ReducedSystem, angle: f64) -> f64 {
    let Some(rub) = &s.rub else {
        return 0.0;
    };
    let ([rx, ry], [cx, cy]) = (
        node_rows(reduced, rub.rotor_node),
        node_rows(reduced, rub.casing_node),
    );
    let (c, sn) = (angle.cos(), angle.sin());
    let row: Vec<f64> = (0..reduced.size())
        .map(|j| c * (rx[j] - cx[j]) + sn * (ry[j] - cy[j]))
        .collect();
    phasors(s)
        .iter()
        .map(|p| {
            let q = modal_amplitude(s, reduced, p);
            row.iter()
                .zip(&q)
                .map(|(r, q)| q * *r)
                .sum::<Complex<f64>>()
                .norm()
        })
        .sum()
}

/// (1, iω, −ω²): displacement → the quantity, at ω (rad/s).
fn quantity_factor(q: Quantity, omega: f64) -> Complex<f64> {
    match q {
        Quantity::Displacement => Complex::new(1.0, 0.0),
        Quantity::Velocity => Complex::new(0.0, omega),
        Quantity::Acceleration => Complex::new(-omega * omega, 0.0),
    }
}

/// The linear response of `s` at `outputs` on `grid`: one series per output
/// (its samples `from..len`), in the outputs' SI units.
pub fn response(
    s: &Scenario,
    reduced: &ReducedSystem,
    grid: Grid,
    outputs: &[Output],
) -> Result<Vec<Vec<f64>>, SimError> {
    let mut series: Vec<Vec<f64>> = outputs
        .iter()
        .map(|o| vec![0.0; grid.len.saturating_sub(o.from)])
        .collect();
    let mut steady = Vec::new();
    for p in phasors(s) {
        let q = modal_amplitude(s, reduced, &p);
        for (o, out) in outputs.iter().zip(series.iter_mut()) {
            let at: Complex<f64> = o.row.iter().zip(&q).map(|(c, q)| q * *c).sum();
            add_phasor(
                out,
                at * quantity_factor(o.quantity, p.omega),
                p.omega,
                grid,
                o.from,
            );
        }
        steady.push((p.omega, q));
    }
    if s.integration.initial_state == InitialState::Rest {
        add_free_response(s, reduced, grid, outputs, &mut series, &steady)?;
    }
    add_spectral_response(s, reduced, grid, outputs, (s.spin, s.ratio), &mut series)?;
    Ok(series)
}

/// Adds the free response that takes the steady orbit of the phasors
/// (`steady`: each one's ω (rad/s) and modal amplitude q̂) back to rest at
/// the run's start t0 = `grid.first_time` − `grid.dt`: the state there,
/// z0 = [S q(t0), q̇(t0)] with q(t) = Re Σ q̂ e^{iωt}, decays as
/// −V e^{Λ(t − t0)} V⁻¹ z0 in the complex modes, so the sum starts at
/// rest and every mode rings down at its damped frequency.
fn add_free_response(
    s: &Scenario,
    reduced: &ReducedSystem,
    grid: Grid,
    outputs: &[Output],
    series: &mut [Vec<f64>],
    steady: &[(f64, Vec<Complex<f64>>)],
) -> Result<(), SimError> {
    let t0 = grid.first_time - grid.dt;
    let r = reduced.size();
    let mut z = vec![0.0; 2 * r];
    for (omega, q) in steady {
        let turn = Complex::from_polar(1.0, omega * t0);
        for (j, q) in q.iter().enumerate() {
            z[j] += reduced.state_scale()[j] * (q * turn).re;
            z[r + j] += (Complex::new(0.0, *omega) * q * turn).re;
        }
    }
    let modes = ComplexModes::new(reduced, s.spin, s.ratio)
        .map_err(|e| SimError::Modal(format!("scenario {}: {e}", s.name)))?;
    let w = modes.state_inverse();
    let eta: Vec<Complex<f64>> = (0..2 * r)
        .map(|k| (0..2 * r).map(|i| w[(k, i)] * z[i]).sum())
        .collect();
    let lambda = modes.eigenvalues();
    let steps: Vec<Complex<f64>> = lambda.iter().map(|l| (l * grid.dt).exp()).collect();
    for (o, out) in outputs.iter().zip(series.iter_mut()) {
        let weights: Vec<Complex<f64>> = (o.observation(&modes).iter().zip(&eta))
            .map(|(c, e)| -c * e)
            .collect();
        for (block, chunk) in out.chunks_mut(REANCHOR).enumerate() {
            // Steps from t0 to the block's first sample, exact at each block.
            let k0 = (o.from + block * REANCHOR + 1) as f64;
            let mut terms: Vec<Complex<f64>> = (weights.iter().zip(lambda))
                .map(|(a, l)| a * (l * k0 * grid.dt).exp())
                .collect();
            for x in chunk {
                *x += terms.iter().map(|t| t.re).sum::<f64>();
                terms.iter_mut().zip(&steps).for_each(|(t, e)| *t *= e);
            }
        }
    }
    Ok(())
}

/// out[k − from] += Re(c e^{iω t_k}) for k in from..len.
fn add_phasor(out: &mut [f64], c: Complex<f64>, omega: f64, grid: Grid, from: usize) {
    let step = Complex::from_polar(1.0, omega * grid.dt);
    for (block, chunk) in out.chunks_mut(REANCHOR).enumerate() {
        let k0 = from + block * REANCHOR;
        let mut z = c * Complex::from_polar(1.0, omega * (grid.first_time + k0 as f64 * grid.dt));
        for x in chunk {
            *x += z.re;
            z *= step;
        }
    }
}

/// The smallest 2^a 3^b 5^c ≥ n: an FFT length rustfft handles fast.
fn smooth_length(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut k = m;
            for p in [2, 3, 5] {
                while k.is_multiple_of(p) {
                    k /= p;
                }
            }
            k == 1
        })
        .expect("smooth numbers are unbounded")
}

/// Adds the response to the background and transient forces, if any, to
/// `series` (one per output, its samples `from..len`): drawn (or
/// transformed) on a periodic grid of a smooth length ≥ `grid.len` at
/// `grid.dt` (its sample 0 at grid sample 0), so it is their exact periodic
/// steady state, bin by bin Y(f_k) = Σ_j H_j(f_k) X_j,k with H from the
/// complex modes at inner speed Ω1 (rad/s) and ratio κ `spin`.
/// Transients are kept up to the output Nyquist frequency (the recording
/// holds nothing above it); a transient's response that runs past the end
/// of the grid wraps to its start, inside the settling.
pub(crate) fn add_spectral_response(
    s: &Scenario,
    reduced: &ReducedSystem,
    grid: Grid,
    outputs: &[Output],
    (spin, ratio): (f64, f64),
    series: &mut [Vec<f64>],
) -> Result<(), SimError> {
    if s.background.is_empty() && s.transients.is_empty() {
        return Ok(());
    }
    let len = smooth_length(grid.len);
    let mut bins = ForceSpectra::band(&s.background, len, grid.dt);
    if !s.transients.is_empty() {
        let nyquist = 0.5 * s.integration.output_rate_hz * len as f64 * grid.dt;
        bins = 1..(nyquist.floor() as usize).min(len.saturating_sub(1) / 2) + 1;
    }
    let mut spectra = ForceSpectra::new(len, grid.dt, bins);
    spectra.add_background(&s.background);
    let speeds = s.speeds();
    for t in &s.transients {
        for (dof, series) in t.forces(&speeds, grid.first_time, grid.dt, len) {
            spectra.add_series(dof, &series);
        }
    }
    let modes = ComplexModes::new(reduced, spin, ratio)
        .map_err(|e| SimError::Modal(format!("scenario {}: {e}", s.name)))?;
    let phi = reduced.basis();
    let participation: Vec<Vec<Complex<f64>>> = (spectra.inputs.iter())
        .map(|input| {
            let row: Vec<f64> = (0..reduced.size()).map(|j| phi[(input.dof, j)]).collect();
            modes.participation_of(&row)
        })
        .collect();
    let observation: Vec<Vec<Complex<f64>>> = outputs
        .iter()
        .map(|o| modes.observation_of(&o.row))
        .collect();
    let split = |v: &[Complex<f64>]| -> [Vec<f64>; 2] {
        [
            v.iter().map(|c| c.re).collect(),
            v.iter().map(|c| c.im).collect(),
        ]
    };
    let participation: Vec<[Vec<f64>; 2]> = participation.iter().map(|p| split(p)).collect();
    let observation: Vec<[Vec<f64>; 2]> = observation.iter().map(|o| split(o)).collect();
    let [lambda_re, lambda_im] = split(modes.eigenvalues());
    let mut spectra_out = vec![vec![Complex::new(0.0, 0.0); spectra.bins.len()]; outputs.len()];
    pulp::Arch::new().dispatch(BinResponses {
        spectra: &spectra,
        participation: &participation,
        observation: &observation,
        lambda: [&lambda_re, &lambda_im],
        outputs,
        out: &mut spectra_out,
    });
    let mut buffers = InverseBuffers::default();
    for ((o, y), out) in outputs.iter().zip(&spectra_out).zip(series) {
        let response = &spectra.series_in(y, &mut buffers)[o.from..grid.len];
        out.iter_mut().zip(response).for_each(|(x, y)| *x += y);
    }
    Ok(())
}

/// The background's response bin by bin, Y = C diag(1/(iω − λ)) P X, as
/// dispatched code: compiled for the CPU's widest vectors and its FMA
/// ([`pulp`]), every product-sum one `f64::mul_add` (the same bits on
/// every CPU). Real and imaginary parts apart, so the passes over the
/// modes vectorise.
struct BinResponses<'a> {
    spectra: &'a ForceSpectra,
    /// Per input, its participations (real, imaginary).
    participation: &'a [[Vec<f64>; 2]],
    /// Per output, its observations (real, imaginary).
    observation: &'a [[Vec<f64>; 2]],
    /// λ (real, imaginary).
    lambda: [&'a [f64]; 2],
    outputs: &'a [Output],
    /// Per output, its response per bin.
    out: &'a mut [Vec<Complex<f64>>],
}

impl pulp::WithSimd for BinResponses<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let n = self.lambda[0].len();
        let (mut g_re, mut g_im) = (vec![0.0; n], vec![0.0; n]);
        for (b, k) in self.spectra.bins.clone().enumerate() {
            let omega = std::f64::consts::TAU * self.spectra.frequency_hz(k);
            g_re.fill(0.0);
            g_im.fill(0.0);
            for (input, [p_re, p_im]) in self.spectra.inputs.iter().zip(self.participation) {
                let f = input.spectrum[b];
                for (((gr, gi), pr), pi) in
                    (g_re.iter_mut().zip(g_im.iter_mut())).zip(p_re).zip(p_im)
                {
                    *gr = (-pi).mul_add(f.im, pr.mul_add(f.re, *gr));
                    *gi = pi.mul_add(f.re, pr.mul_add(f.im, *gi));
                }
            }
            // g / (iω − λ) = g (a − ic) / (a² + c²), a = −Re λ, c = ω − Im λ.
            for (((gr, gi), lr), li) in (g_re.iter_mut().zip(g_im.iter_mut()))
                .zip(self.lambda[0])
                .zip(self.lambda[1])
            {
                let (a, c) = (-lr, omega - li);
                let scale = 1.0 / a.mul_add(a, c * c);
                (*gr, *gi) = (
                    gr.mul_add(a, *gi * c) * scale,
                    gi.mul_add(a, -(*gr * c)) * scale,
                );
            }
            for ((o, [c_re, c_im]), y) in self
                .outputs
                .iter()
                .zip(self.observation)
                .zip(self.out.iter_mut())
            {
                let (mut re, mut im) = ([0.0; 4], [0.0; 4]);
                let lanes =
                    (c_re.chunks(4).zip(c_im.chunks(4))).zip(g_re.chunks(4).zip(g_im.chunks(4)));
                for ((cr, ci), (gr, gi)) in lanes {
                    for l in 0..cr.len() {
                        re[l] = (-ci[l]).mul_add(gi[l], cr[l].mul_add(gr[l], re[l]));
                        im[l] = ci[l].mul_add(gr[l], cr[l].mul_add(gi[l], im[l]));
                    }
                }
                let at = Complex::new(
                    (re[0] + re[1]) + (re[2] + re[3]),
                    (im[0] + im[1]) + (im[2] + im[3]),
                );
                y[b] = at * quantity_factor(o.quantity, omega);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::smooth_length;

    #[test]
    fn smooth_lengths_have_only_small_factors() {
        assert_eq!(smooth_length(1), 1);
        assert_eq!(smooth_length(7), 8);
        assert_eq!(smooth_length(1001), 1024);
        assert_eq!(smooth_length(215_041), 216_000);
    }
}
