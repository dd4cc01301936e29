//! Newmark's average-acceleration step of the response to the nonlinear
//! forces (rub, loose mounts), taken in the complex modes of the reduced
//! system instead of its modal coordinates.
//!
//! Average acceleration is the trapezoidal rule on the first-order form
//! ż = A z + [0, u] (z = [S q, q̇], u = Rᵀ F the modal force): with
//! acceleration at equilibrium, q_{n+1} − q_n = h v_n + h²/4 (a_n + a_{n+1})
//! = h/2 (v_n + v_{n+1}). In the modes A = V diag(λ) V⁻¹ the rule is
//! diagonal,
//!
//! ```text
//! η_{n+1} = μ η_n + ρ (β_n + β_{n+1}),  μ = (1 + λh/2)/(1 − λh/2),  ρ = (h/2)/(1 − λh/2),
//! ```
//!
//! β = V⁻¹ [0, u] the participation of the force, so a step costs O(modes)
//! where the physical form costs a dense r × r product, and the response
//! is the same to rounding at one speed. The real response is carried by
//! half the modes (one per conjugate pair, `NearModes::fold`). Under a
//! speed profile the modes are the linear part's own, segment by segment
//! (`propagate::ModeTrack`), and the state crosses between segments as the
//! linear part's does (η' = V'⁻¹ V η); there the step differs from the
//! physical form's only in that it takes the acceleration at a switch from
//! the new segment's equilibrium, where the physical form keeps the old
//! one's (a difference of the speed tolerance's order, once per segment).

use nalgebra::Complex;

use super::SimError;
use super::linear::Output;
use super::propagate::{ModeTrack, Segment};
use super::scenario::Quantity;
use crate::modal::{Modes, NearModes};

type C = Complex<f64>;

/// Re Σ c_k ζ_k, in the order of the modes.
fn real_dot(c: &[C], zeta: &[C]) -> f64 {
    c.iter()
        .zip(zeta)
        .map(|(c, z)| c.re * z.re - c.im * z.im)
        .sum()
}

/// One segment's per-mode coefficients, over the kept modes.
struct Coefficients {
    modes: NearModes,
    /// μ per kept mode.
    decay: Vec<C>,
    /// ρ β per unit force of each element's x and y, stacked (element e,
    /// direction d at 2e + d).
    kick: Vec<Vec<C>>,
    /// Each element's displacement observation, stacked as `kick`.
    element: Vec<Vec<C>>,
    /// Each probe's observation.
    probe: Vec<Vec<C>>,
    /// H = R (the new force's response), (2m)² row-major (m/N).
    compliance: Vec<f64>,
    /// With energy tracked: the observations of every modal displacement
    /// q_i and velocity q̇_i.
    coordinates: Option<Coordinates>,
}

/// Per modal coordinate i, its displacement's and its velocity's
/// observation over the kept modes.
struct Coordinates {
    displacement: Vec<Vec<C>>,
    velocity: Vec<Vec<C>>,
}

/// The response to the nonlinear forces, stepped in complex modes.
pub(crate) struct ContactModes<'a> {
    track: ModeTrack<'a>,
    segments: &'a [Segment],
    h: f64,
    /// R: each element's rows of Φ_r, stacked (x, y per element).
    rows: Vec<&'a [f64]>,
    /// The probes as outputs of the modal state.
    probes: Vec<Output>,
    /// Per probe, c · Rᵀ per stacked force component for an acceleration
    /// (its direct part q̈ = … + u), else none.
    direct: Vec<Option<Vec<f64>>>,
    /// Λ's diagonal (rad²/s²), for the energy.
    omega_sq: &'a [f64],
    track_energy: bool,
    now: Option<Coefficients>,
    /// The folded modal state ζ.
    zeta: Vec<C>,
    /// The forces of the last step, stacked (N).
    forces: Vec<f64>,
}

impl<'a> ContactModes<'a> {
    /// At rest, before the first segment; `rows` are the elements' x and y
    /// rows of Φ_r, stacked, `probes` the probes (their `from` unused).
    pub(crate) fn new(
        track: ModeTrack<'a>,
        segments: &'a [Segment],
        h: f64,
        rows: Vec<&'a [f64]>,
        probes: Vec<Output>,
        (omega_sq, track_energy): (&'a [f64], bool),
    ) -> ContactModes<'a> {
        let direct = (probes.iter())
            .map(|p| {
                (p.quantity == Quantity::Acceleration)
                    .then(|| (rows.iter()).map(|r| crate::dot::dot(&p.row, r)).collect())
            })
            .collect();
        let n = rows.len();
        ContactModes {
            track,
            segments,
            h,
            rows,
            probes,
            direct,
            omega_sq,
            track_energy,
            now: None,
            zeta: Vec::new(),
            forces: vec![0.0; n],
        }
    }

    fn coefficients(&self, modes: NearModes) -> Coefficients {
        let lambda = modes.eigenvalues();
        let kept: Vec<usize> = modes.pairs().iter().map(|p| p.0).collect();
        let half = 0.5 * self.h;
        let denominator: Vec<C> = kept.iter().map(|&k| 1.0 - lambda[k] * half).collect();
        let decay = (kept.iter().zip(&denominator))
            .map(|(&k, d)| (1.0 + lambda[k] * half) / d)
            .collect();
        let at_kept = |full: Vec<C>| -> Vec<C> { kept.iter().map(|&k| full[k]).collect() };
        let zeros = vec![0.0; self.rows.first().map_or(0, |r| r.len())];
        let kick: Vec<Vec<C>> = (self.rows.iter())
            .map(|row| {
                let beta = modes.fold(&modes.participation_of_phasor(row, &zeros));
                beta.iter()
                    .zip(&denominator)
                    .map(|(b, d)| b * half / d)
                    .collect()
            })
            .collect();
        let element: Vec<Vec<C>> = (self.rows.iter())
            .map(|row| at_kept(modes.observation_of(row)))
            .collect();
        let compliance = (element.iter())
            .flat_map(|c| kick.iter().map(move |k| real_dot(c, k)))
            .collect();
        let coordinates = self.track_energy.then(|| {
            let unit = |i: usize| -> Vec<f64> {
                (0..zeros.len())
                    .map(|j| f64::from(u8::from(i == j)))
                    .collect()
            };
            let of = |velocity: bool| -> Vec<Vec<C>> {
                (0..zeros.len())
                    .map(|i| {
                        at_kept(match velocity {
                            false => modes.observation_of(&unit(i)),
                            true => modes.velocity_observation_of(&unit(i)),
                        })
                    })
                    .collect()
            };
            Coordinates {
                displacement: of(false),
                velocity: of(true),
            }
        });
        Coefficients {
            probe: (self.probes.iter())
                .map(|p| at_kept(p.observation(&modes)))
                .collect(),
            modes,
            decay,
            kick,
            element,
            compliance,
            coordinates,
        }
    }

    fn now(&self) -> &Coefficients {
        self.now
            .as_ref()
            .expect("a segment entered before stepping")
    }

    /// ζ += Σ F_b (ρ β)_b over the stacked force components.
    fn add_kicks(zeta: &mut [C], kicks: &[Vec<C>], forces: &[f64]) {
        for (kick, f) in kicks.iter().zip(forces).filter(|(_, f)| **f != 0.0) {
            for (z, k) in zeta.iter_mut().zip(kick) {
                *z += k * *f;
            }
        }
    }
}

impl super::integrator::ContactResponse for ContactModes<'_> {
    /// Segment `k`'s modes and coefficients; the state carried into them.
    fn enter(&mut self, k: usize) -> Result<(), SimError> {
        let modes = self.track.at(self.segments[k].speeds())?;
        self.zeta = match self.now.take() {
            Some(old) => {
                let eta = old.modes.unfold(&self.zeta);
                modes.fold(&old.modes.carry(&modes, &eta))
            }
            None => vec![C::new(0.0, 0.0); modes.pairs().len()],
        };
        self.now = Some(self.coefficients(modes));
        Ok(())
    }

    fn predict(&mut self) -> Vec<[f64; 2]> {
        let now = self
            .now
            .as_ref()
            .expect("a segment entered before stepping");
        for (z, m) in self.zeta.iter_mut().zip(&now.decay) {
            *z *= m;
        }
        Self::add_kicks(&mut self.zeta, &now.kick, &self.forces);
        (now.element.chunks_exact(2))
            .map(|c| [real_dot(&c[0], &self.zeta), real_dot(&c[1], &self.zeta)])
            .collect()
    }

    fn compliance(&self) -> &[f64] {
        &self.now().compliance
    }

    fn close(&mut self, forces: &[[f64; 2]]) {
        for (stacked, f) in self.forces.iter_mut().zip(forces.iter().flatten()) {
            *stacked = *f;
        }
        let now = self
            .now
            .as_ref()
            .expect("a segment entered before stepping");
        Self::add_kicks(&mut self.zeta, &now.kick, &self.forces);
    }

    fn probe(&self, k: usize) -> f64 {
        let modal = real_dot(&self.now().probe[k], &self.zeta);
        match &self.direct[k] {
            Some(d) => modal + crate::dot::dot(d, &self.forces),
            None => modal,
        }
    }

    fn energy(&self) -> f64 {
        let c = (self.now().coordinates.as_ref()).expect("energy tracked");
        let at = |rows: &[Vec<C>]| -> Vec<f64> {
            rows.iter().map(|c| real_dot(c, &self.zeta)).collect()
        };
        let (q, v) = (at(&c.displacement), at(&c.velocity));
        let kinetic: f64 = v.iter().map(|x| 0.5 * x * x).sum();
        let strain: f64 = (q.iter().zip(self.omega_sq))
            .map(|(x, w2)| 0.5 * w2 * x * x)
            .sum();
        kinetic + strain
    }
}
