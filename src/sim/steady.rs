//! Linear steady-state unbalance response, the initial state of every run:
//! per unbalance, (Λ − ω² I + iω D) Q̂ = F̂ in the modal basis, so a healthy
//! run starts on its periodic orbit and has no start-up transient at all.

use nalgebra::{Complex, DMatrix, DVector};

use super::scenario::Scenario;
use crate::modal::ReducedSystem;
use crate::model::DOF_PER_NODE;

/// Modal displacement, velocity and acceleration at time t (s).
pub fn steady_state(
    s: &Scenario,
    reduced: &ReducedSystem,
    t: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let r = reduced.size();
    let phi = reduced.basis();
    let d = reduced.damping_at(s.spin, s.ratio);
    let w2 = reduced.omega_squared();
    let (mut q, mut v, mut a) = (vec![0.0; r], vec![0.0; r], vec![0.0; r]);
    for u in &s.unbalance {
        let w = u.speed_factor * s.spin;
        let dynamic = DMatrix::from_fn(r, r, |i, j| {
            Complex::new(if i == j { w2[i] - w * w } else { 0.0 }, w * d[(i, j)])
        });
        // f(t) = Re(F̂ e^{iωt}), F̂ = m e ω² (e_x − i e_y) e^{iφ}.
        let (x, y) = (DOF_PER_NODE * u.node, DOF_PER_NODE * u.node + 1);
        let phase = Complex::from_polar(u.moment * w * w, u.phase + w * t);
        let force = DVector::from_fn(r, |j, _| phase * Complex::new(phi[(x, j)], -phi[(y, j)]));
        let amp = dynamic
            .lu()
            .solve(&force)
            .expect("the dynamic stiffness of a damped system is regular");
        for j in 0..r {
            q[j] += amp[j].re;
            v[j] += (Complex::new(0.0, w) * amp[j]).re;
            a[j] += (-w * w * amp[j]).re;
        }
    }
    (q, v, a)
}
