//! The one-step scheme that integrates the contact response: Newmark's
//! average acceleration (the paper's, Section 3) or the generalised-α
//! method of Chung and Hulbert (J. Appl. Mech. 60, 1993), which is
//! second-order accurate too but damps the modes whose period the step
//! barely resolves, down to a spectral radius ρ∞ at ωΔt → ∞.
//!
//! In modal coordinates (M = I, C = D(Ω), K = Λ) generalised-α solves
//!
//! ```text
//! (1 − αm) a_{n+1} + αm a_n + (1 − αf)(C v_{n+1} + K q_{n+1})
//!     + αf (C v_n + K q_n) = (1 − αf) F_{n+1} + αf F_n
//! ```
//!
//! with Newmark's relations between q, v and a (β, γ); αm = (2ρ∞ − 1)/(ρ∞ + 1),
//! αf = ρ∞/(ρ∞ + 1), γ = ½ − αm + αf, β = ¼ (1 − αm + αf)². The nonlinear
//! force enters as the weighted sum of its end values (Erlicher, Bonaventura
//! and Bursi, Comput. Mech. 28, 2002). Newmark is αm = αf = 0, β = ¼, γ = ½.

use serde::{Deserialize, Serialize};

/// `[integration] scheme`: how the contact response is stepped.
///
/// ```
/// use rubsim::sim::scheme::SchemeSpec;
/// let spec: SchemeSpec =
///     toml::from_str("kind = \"generalized_alpha\"\nrho_infinity = 0.5").unwrap();
/// assert_eq!(spec, SchemeSpec::GeneralizedAlpha { rho_infinity: 0.5 });
/// assert!(SchemeSpec::default().is_newmark());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SchemeSpec {
    /// Newmark average acceleration (β = ¼, γ = ½): no numerical damping.
    #[default]
    Newmark,
    /// Generalised-α with spectral radius `rho_infinity` (1, 0 to 1) at
    /// ωΔt → ∞: 1 is undamped, 0 annihilates the unresolved modes in one
    /// step.
    GeneralizedAlpha { rho_infinity: f64 },
}

impl SchemeSpec {
    /// Whether this is the default (left out of written scenarios).
    pub fn is_newmark(&self) -> bool {
        *self == SchemeSpec::Newmark
    }
}

/// The scheme's constants at a step Δt.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scheme {
    /// Weight of a_n in the balance (1).
    pub alpha_m: f64,
    /// Weight of the state and force at t_n in the balance (1).
    pub alpha_f: f64,
    /// 1/(βΔt²) (1/s²): a_{n+1} per unit Δq.
    pub c0: f64,
    /// γ/(βΔt) (1/s): v_{n+1} per unit Δq.
    pub c1: f64,
    /// 1/(βΔt) (1/s): a_{n+1} per unit v_n.
    c2: f64,
    /// 1/(2β) − 1 (1): a_{n+1} per unit a_n.
    c3: f64,
    /// 1 − γ/β (1): v_{n+1} per unit v_n.
    ev: f64,
    /// Δt (1 − γ/(2β)) (s): v_{n+1} per unit a_n; 0 for Newmark.
    ea: f64,
    /// Δt/2 (s), for Newmark's two-term history.
    half_dt: f64,
}

impl Scheme {
    /// The constants of `spec` at step `dt` (s).
    pub fn new(spec: SchemeSpec, dt: f64) -> Scheme {
        let (alpha_m, alpha_f) = match spec {
            SchemeSpec::Newmark => (0.0, 0.0),
            SchemeSpec::GeneralizedAlpha { rho_infinity: rho } => {
                ((2.0 * rho - 1.0) / (rho + 1.0), rho / (rho + 1.0))
            }
        };
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        Scheme {
            alpha_m,
            alpha_f,
            c0: 1.0 / (beta * dt * dt),
            c1: gamma / (beta * dt),
            c2: 1.0 / (beta * dt),
            c3: 0.5 / beta - 1.0,
            ev: 1.0 - gamma / beta,
            ea: dt * (1.0 - 0.5 * gamma / beta),
            half_dt: 0.5 * dt,
        }
    }

    /// Whether this is Newmark (no weighting of the end states).
    pub fn is_newmark(&self) -> bool {
        self.alpha_m == 0.0 && self.alpha_f == 0.0
    }

    /// Coefficients (mass, damping, stiffness) of the effective matrix
    /// S = (1 − αm) c0 I + (1 − αf) c1 D + (1 − αf) Λ.
    pub fn effective(&self) -> (f64, f64, f64) {
        let w = 1.0 - self.alpha_f;
        ((1.0 - self.alpha_m) * self.c0, w * self.c1, w)
    }

    /// a_{n+1} from the displacement increment Δq, v_n and a_n.
    pub fn acceleration(&self, dq: f64, v: f64, a: f64) -> f64 {
        self.c0 * dq - self.c2 * v - self.c3 * a
    }

    /// v_{n+1} from the displacement increment Δq, v_n and a_n.
    pub fn velocity(&self, dq: f64, v: f64, a: f64) -> f64 {
        let x = self.c1 * dq + self.ev * v;
        if self.ea == 0.0 { x } else { x + self.ea * a }
    }

    /// The history of one mode of squared frequency `omega_sq` (rad²/s²)
    /// from (q, v, a) at t_n: `(h, g)` with q_{n+1} = h + [S⁻¹ (g + forces)],
    /// the damping matrix eliminated (S⁻¹ D w = (w − S⁻¹ (A + E Λ) w)/B for
    /// S = A I + B D + E Λ) so a step costs one dense product.
    pub fn history(&self, omega_sq: f64, q: f64, v: f64, a: f64) -> (f64, f64) {
        if self.is_newmark() {
            // Newmark in its two-term form: h = q + (Δt/2) v,
            // g = a + (2/Δt) v − Λ h (the byte-stable form of the paper's scheme).
            let h = q + self.half_dt * v;
            return (h, a + self.c1 * v - omega_sq * h);
        }
        let (big_a, big_b, big_e) = self.effective();
        let w = (1.0 - self.alpha_f) * (self.c1 * q - self.ev * v - self.ea * a) - self.alpha_f * v;
        let g = (1.0 - self.alpha_m) * (self.c0 * q + self.c2 * v + self.c3 * a)
            - self.alpha_m * a
            - self.alpha_f * omega_sq * q
            - (big_a + big_e * omega_sq) * w / big_b;
        (w / big_b, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps a free single-mode oscillator (ω, ζ = 0) with the
    /// scheme's own history; returns |q| after `n` steps from q = 1.
    fn free_decay(spec: SchemeSpec, omega: f64, dt: f64, n: usize) -> f64 {
        let s = Scheme::new(spec, dt);
        let (big_a, _, big_e) = s.effective();
        let stiffness = big_a + big_e * omega * omega;
        let (mut q, mut v, mut a) = (1.0, 0.0, -omega * omega);
        for _ in 0..n {
            let (h, g) = s.history(omega * omega, q, v, a);
            let q_new = h + g / stiffness;
            let dq = q_new - q;
            let a_new = s.acceleration(dq, v, a);
            v = s.velocity(dq, v, a);
            (q, a) = (q_new, a_new);
        }
        (q * q + (v / omega).powi(2)).sqrt()
    }

    #[test]
    fn newmark_conserves_and_generalised_alpha_damps_to_rho_infinity() {
        let newmark = free_decay(SchemeSpec::Newmark, 1.0, 0.5, 400);
        assert!((newmark - 1.0).abs() < 1e-12, "{newmark}");
        // Far above the step's resolution the amplitude falls by ρ∞ per step.
        let rho = 0.5;
        let spec = SchemeSpec::GeneralizedAlpha { rho_infinity: rho };
        let ratio = free_decay(spec, 1e4, 1.0, 201) / free_decay(spec, 1e4, 1.0, 200);
        assert!((ratio - rho).abs() < 1e-2 * rho, "{ratio}");
        // Well resolved the damping is third order in ωΔt (second-order
        // accuracy): the loss over one period grows 8× when the step doubles
        // (1.2e-7 per period at ωΔt = 0.01).
        let loss_per_period = |dt: f64| {
            let steps = (std::f64::consts::TAU / dt).round() as usize;
            1.0 - free_decay(spec, 1.0, dt, steps)
        };
        let (fine, coarse) = (loss_per_period(0.01), loss_per_period(0.02));
        assert!(fine > 0.0 && fine < 1e-6, "{fine}");
        assert!((coarse / fine - 8.0).abs() < 0.2, "{}", coarse / fine);
    }
}
