//! Linear steady-state unbalance response, the initial state of every run:
//! per unbalance, (Λ − ω² I + iω D) Q̂ = F̂ in the modal basis, so a healthy
//! run starts on its periodic orbit and has no start-up transient at all.

use nalgebra::{Complex, DMatrix, DVector};

use super::scenario::Scenario;
use crate::modal::ReducedSystem;
use crate::model::DOF_PER_NODE;

/// The steady response to one unbalance: modal q(t) = Re(Q̂ e^{iωt}).
#[derive(Debug, Clone)]
pub struct Harmonic {
    /// Unbalance frequency ω (rad/s).
    pub omega: f64,
    /// Q̂ (modal amplitude, phase at t = 0).
    pub amplitude: Vec<Complex<f64>>,
}

/// The steady response to every unbalance of `s` in `reduced`.
pub fn harmonics(s: &Scenario, reduced: &ReducedSystem) -> Vec<Harmonic> {
    let r = reduced.size();
    let phi = reduced.basis();
    let d = reduced.damping_at(s.spin, s.ratio);
    let w2 = reduced.omega_squared();
    (s.unbalance.iter())
        .map(|u| {
            let w = u.speed_factor * s.spin;
            let dynamic = DMatrix::from_fn(r, r, |i, j| {
                Complex::new(if i == j { w2[i] - w * w } else { 0.0 }, w * d[(i, j)])
            });
            // f(t) = Re(F̂ e^{iωt}), F̂ = m e ω² (e_x − i e_y) e^{iφ}.
            let (x, y) = (DOF_PER_NODE * u.node, DOF_PER_NODE * u.node + 1);
            let phase = Complex::from_polar(u.moment * w * w, u.phase);
            let force = DVector::from_fn(r, |j, _| phase * Complex::new(phi[(x, j)], -phi[(y, j)]));
            let amplitude = dynamic
                .lu()
                .solve(&force)
                .expect("the dynamic stiffness of a damped system is regular");
            Harmonic {
                omega: w,
                amplitude: amplitude.iter().copied().collect(),
            }
        })
        .collect()
}

/// Modal displacement, velocity and acceleration at time t (s).
pub fn steady_state(
    s: &Scenario,
    reduced: &ReducedSystem,
    t: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let r = reduced.size();
    let (mut q, mut v, mut a) = (vec![0.0; r], vec![0.0; r], vec![0.0; r]);
    for h in harmonics(s, reduced) {
        let rotation = Complex::from_polar(1.0, h.omega * t);
        for (j, amp) in h.amplitude.iter().enumerate() {
            let z = amp * rotation;
            q[j] += z.re;
            v[j] += (Complex::new(0.0, h.omega) * z).re;
            a[j] += (-h.omega * h.omega * z).re;
        }
    }
    (q, v, a)
}
