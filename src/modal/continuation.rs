//! The complex modes at speeds near one already decomposed, without a new
//! decomposition. The reduced state matrix is affine in the inner speed,
//! A(Ω) = A(Ω₀) + δ A₁ with δ = Ω − Ω₀ and A₁ = [[0, 0], [0, −G]]
//! (G = G_inner + κ G_outer), so in the modes V₀ at Ω₀ it reads
//! Λ₀ + δ C with C = V₀⁻¹ A₁ V₀: diagonal plus a small coupling. With the
//! outer spool on its own profile the matrix is affine in both speeds,
//! δ C = δ₁ C₁ + δ₂ C₂ (C₁ of G_inner, C₂ of G_outer). Its
//! eigenvalues to second order and eigenvectors to first order in δ,
//! W = I + P with P_ji = δ C_ji / (D_i − D_j) (D = Λ₀ + δ diag C), cost
//! O(n²) where a decomposition costs O(n³) (12 ms at 184 states). The
//! modes so made are those of a matrix within O(ε² |D_i − D_j|) of A(Ω)
//! (ε = max |P_ji|): a run-up re-derives its modes hundreds of times a few
//! rad/s apart, and [`Anchor::near`] declines (the caller decomposes anew)
//! once ε passes a limit.

use std::sync::Arc;

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

use super::{ComplexModes, ReducedSystem, StateSpaceError};

/// What [`Output`](crate::sim::linear::Output)s and the propagator read of
/// a set of complex modes, decomposed or continued.
pub trait Modes {
    /// λ_k (rad/s).
    fn eigenvalues(&self) -> &[c64];
    /// The participation of a complex modal force vector f_re + i f_im
    /// (r values each, N/kg).
    fn participation_of_phasor(&self, re: &[f64], im: &[f64]) -> Vec<c64>;
    /// A modal output row's share of each mode's displacement.
    fn observation_of(&self, modal_row: &[f64]) -> Vec<c64>;
    /// A modal output row's share of each mode's velocity.
    fn velocity_observation_of(&self, modal_row: &[f64]) -> Vec<c64>;
}

impl Modes for ComplexModes {
    fn eigenvalues(&self) -> &[c64] {
        ComplexModes::eigenvalues(self)
    }
    fn participation_of_phasor(&self, re: &[f64], im: &[f64]) -> Vec<c64> {
        let (pr, pi) = (self.participation_of(re), self.participation_of(im));
        (pr.iter().zip(pi))
            .map(|(r, i)| r + c64::new(0.0, 1.0) * i)
            .collect()
    }
    fn observation_of(&self, modal_row: &[f64]) -> Vec<c64> {
        ComplexModes::observation_of(self, modal_row)
    }
    fn velocity_observation_of(&self, modal_row: &[f64]) -> Vec<c64> {
        ComplexModes::velocity_observation_of(self, modal_row)
    }
}

/// A decomposition at one speed and its coupling C = V₀⁻¹ A₁ V₀, from
/// which the modes at nearby speeds are continued.
#[derive(Debug)]
pub struct Anchor {
    modes: ComplexModes,
    /// The speeds the modes move with (rad/s) at the anchor: Ω₀ with the
    /// outer spool locked to it, (Ω1₀, Ω2₀) with each spool its own.
    speeds: Vec<f64>,
    /// C per speed of `speeds` (2r × 2r, per rad/s of its δ, 1/s per rad/s).
    couplings: Vec<Mat<c64>>,
    /// Each complex pair's upper member with its conjugate's index, and
    /// each real mode alone.
    pairs: Vec<(usize, Option<usize>)>,
}

impl Anchor {
    /// Decomposes `reduced` at inner speed Ω₀ (rad/s) and ratio κ (one
    /// thread, [`ComplexModes::new_sequential`]) and forms its coupling.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use rubsim::fe::SystemMatrices;
    /// use rubsim::modal::{Anchor, Basis, ComplexModes, Modes, ReducedSystem};
    /// let model = rubsim::model::Model::from_toml(
    ///     rubsim::cli::DEFAULT_MODEL, std::path::Path::new("drbc.toml")).unwrap();
    /// let reduced = ReducedSystem::new(&SystemMatrices::assemble(&model), Basis::Cutoff(500.0)).unwrap();
    /// let anchor = Arc::new(Anchor::new(&reduced, 300.0, 1.6).unwrap());
    /// // 1 rad/s on, the continued eigenvalues match a new decomposition.
    /// let near = Anchor::near(&anchor, &[301.0], 0.05).unwrap();
    /// let exact = ComplexModes::new(&reduced, 301.0, 1.6).unwrap();
    /// for l in near.eigenvalues() {
    ///     let closest = exact.eigenvalues().iter().map(|e| (e - l).norm()).fold(f64::MAX, f64::min);
    ///     assert!(closest < 1e-6 * l.norm());
    /// }
    /// ```
    pub fn new(reduced: &ReducedSystem, speed: f64, ratio: f64) -> Result<Anchor, StateSpaceError> {
        let modes = ComplexModes::new_sequential(reduced, speed, ratio)?;
        let coupling = coupling(reduced, &modes, &reduced.gyroscopic(ratio));
        Ok(Anchor {
            pairs: conjugate_pairs(modes.eigenvalues()),
            modes,
            speeds: vec![speed],
            couplings: vec![coupling],
        })
    }

    /// Decomposes `reduced` at inner and outer speeds Ω1, Ω2 (rad/s),
    /// each spool its own, and forms the couplings of both.
    ///
    /// ```
    /// use std::sync::Arc;
    /// use rubsim::fe::SystemMatrices;
    /// use rubsim::modal::{Anchor, Basis, ComplexModes, Modes, ReducedSystem};
    /// let model = rubsim::model::Model::from_toml(
    ///     rubsim::cli::DEFAULT_MODEL, std::path::Path::new("drbc.toml")).unwrap();
    /// let reduced = ReducedSystem::new(&SystemMatrices::assemble(&model), Basis::Cutoff(500.0)).unwrap();
    /// let anchor = Arc::new(Anchor::free(&reduced, [300.0, 480.0]).unwrap());
    /// // The outer spool 2 rad/s faster, the inner 1 rad/s slower.
    /// let near = Anchor::near(&anchor, &[299.0, 482.0], 0.05).unwrap();
    /// let exact = ComplexModes::new_sequential_at_speeds(&reduced, 299.0, 482.0).unwrap();
    /// for l in near.eigenvalues() {
    ///     let closest = exact.eigenvalues().iter().map(|e| (e - l).norm()).fold(f64::MAX, f64::min);
    ///     assert!(closest < 1e-6 * l.norm());
    /// }
    /// ```
    pub fn free(reduced: &ReducedSystem, speeds: [f64; 2]) -> Result<Anchor, StateSpaceError> {
        let modes = ComplexModes::new_sequential_at_speeds(reduced, speeds[0], speeds[1])?;
        let couplings = (reduced.gyroscopic_per_spool().iter())
            .map(|g| coupling(reduced, &modes, g))
            .collect();
        Ok(Anchor {
            pairs: conjugate_pairs(modes.eigenvalues()),
            modes,
            speeds: speeds.to_vec(),
            couplings,
        })
    }

    /// The modes at `speeds` (rad/s: as many as the anchor's, Ω1 or (Ω1,
    /// Ω2)) continued from `anchor`, or `None` when the largest mixing
    /// coefficient ε = max |P_ji| would pass `limit` (or two modes the step
    /// couples share an eigenvalue): then decompose anew.
    pub fn near(anchor: &Arc<Anchor>, speeds: &[f64], limit: f64) -> Option<NearModes> {
        let deltas: Vec<f64> = (speeds.iter().zip(&anchor.speeds))
            .map(|(s, s0)| s - s0)
            .collect();
        let lambda = anchor.modes.eigenvalues();
        let n = lambda.len();
        let cs = &anchor.couplings;
        // δ C_ji summed over the speeds (one term when locked).
        let step = |j: usize, i: usize| -> c64 {
            let mut e = cs[0][(j, i)] * deltas[0];
            for (c, delta) in cs.iter().zip(&deltas).skip(1) {
                e += c[(j, i)] * delta;
            }
            e
        };
        let d: Vec<c64> = (0..n).map(|i| lambda[i] + step(i, i)).collect();
        let mut mixing = vec![c64::new(0.0, 0.0); n * n];
        let bound = limit * limit;
        for (i, column) in mixing.chunks_exact_mut(n).enumerate() {
            for (j, p) in column.iter_mut().enumerate().filter(|&(j, _)| j != i) {
                let e = step(j, i);
                if e != c64::new(0.0, 0.0) {
                    *p = e / (d[i] - d[j]);
                    // A NaN (equal eigenvalues) declines too.
                    if p.norm_sqr().is_nan() || p.norm_sqr() > bound {
                        return None;
                    }
                }
            }
        }
        // μ_i = D_i + Σ_j E_ij E_ji / (D_i − D_j) = D_i + Σ_j E_ij P_ji,
        // E = Σ δ C.
        let eigenvalues = (0..n)
            .map(|i| {
                let column = &mixing[i * n..(i + 1) * n];
                let along = |c: &Mat<c64>| (0..n).map(|j| c[(i, j)] * column[j]).sum::<c64>();
                let mut shift = along(&cs[0]) * deltas[0];
                for (c, delta) in cs.iter().zip(&deltas).skip(1) {
                    shift += along(c) * delta;
                }
                d[i] + shift
            })
            .collect();
        Some(NearModes {
            anchor: Arc::clone(anchor),
            eigenvalues,
            mixing,
        })
    }

    /// The anchor's own modes as [`NearModes`] (no mixing).
    pub fn itself(anchor: &Arc<Anchor>) -> NearModes {
        let n = anchor.modes.eigenvalues().len();
        NearModes {
            anchor: Arc::clone(anchor),
            eigenvalues: anchor.modes.eigenvalues().to_vec(),
            mixing: vec![c64::new(0.0, 0.0); n * n],
        }
    }
}

/// C = V₀⁻¹ A₁ V₀ of the modes `modes` for the gyroscopic direction `g`
/// (A₁ = [[0, 0], [0, −g]]).
fn coupling(reduced: &ReducedSystem, modes: &ComplexModes, g: &Mat<f64>) -> Mat<c64> {
    let r = reduced.size();
    let n = 2 * r;
    let (v, w) = (modes.state_vectors(), modes.state_inverse());
    // A₁ V₀ has rows −g V₀_vel in its velocity half, so
    // C = −(V₀⁻¹)_{·,vel} g V₀_vel.
    let g_v = Mat::<c64>::from_fn(r, n, |i, k| {
        (0..r).map(|j| v[(r + j, k)] * g[(i, j)]).sum::<c64>()
    });
    let w_vel = w.get(.., r..n);
    -(w_vel * &g_v)
}

/// The conjugate pairs of a real system's eigenvalues as
/// [`ComplexModes::new_sequential`] orders them (a pair's upper member
/// first, its conjugate next); a real eigenvalue stands alone.
fn conjugate_pairs(lambda: &[c64]) -> Vec<(usize, Option<usize>)> {
    let mut pairs = Vec::with_capacity(lambda.len() / 2 + 1);
    let mut k = 0;
    while k < lambda.len() {
        if lambda[k].im > 0.0 && lambda.get(k + 1) == Some(&lambda[k].conj()) {
            pairs.push((k, Some(k + 1)));
            k += 2;
        } else {
            pairs.push((k, None));
            k += 1;
        }
    }
    pairs
}

/// Modes continued from an [`Anchor`]: eigenvalues μ and eigenvectors
/// V₀ (I + P) in the anchor's.
#[derive(Debug, Clone)]
pub struct NearModes {
    anchor: Arc<Anchor>,
    eigenvalues: Vec<c64>,
    /// P (2r × 2r, zero diagonal), column-major: P_ji at `i · 2r + j`.
    mixing: Vec<c64>,
}

/// [`NearModes::mix`] as dispatched code (a closure would not be inlined
/// into the CPU-specific function).
struct Mix<'a> {
    mixing: &'a [c64],
    x: &'a [c64],
    y: &'a mut [c64],
}

impl pulp::WithSimd for Mix<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        for (column, x) in self.mixing.chunks_exact(self.x.len()).zip(self.x) {
            for (y, p) in self.y.iter_mut().zip(column) {
                y.re = (-p.im).mul_add(x.im, p.re.mul_add(x.re, y.re));
                y.im = p.im.mul_add(x.re, p.re.mul_add(x.im, y.im));
            }
        }
    }
}

/// Iterations of η ← ζ − P η allowed before [`NearModes::in_these_modes`]
/// solves I + P directly (ε ≤ 0.05 converges to rounding in about 12).
const NEUMANN_ITERATIONS: usize = 40;

impl NearModes {
    /// (I + P) x.
    fn widen(&self, x: &[c64]) -> Vec<c64> {
        let mut y = self.mix(x);
        y.iter_mut().zip(x).for_each(|(y, x)| *y += x);
        y
    }

    /// P x, compiled for the CPU's widest vectors and its FMA ([`pulp`]),
    /// each product-sum one `f64::mul_add`: the same bits on every CPU.
    fn mix(&self, x: &[c64]) -> Vec<c64> {
        let mut y = vec![c64::new(0.0, 0.0); x.len()];
        pulp::Arch::new().dispatch(Mix {
            mixing: &self.mixing,
            x,
            y: &mut y,
        });
        y
    }

    /// x (I + P): a row vector over the anchor's modes into these.
    fn row_widen(&self, x: &[c64]) -> Vec<c64> {
        (self.mixing.chunks_exact(x.len()).zip(x))
            .map(|(column, own)| own + column.iter().zip(x).map(|(p, x)| x * p).sum::<c64>())
            .collect()
    }

    /// The modal state η in these modes of the state the anchor's modes
    /// hold as ζ: the solution of (I + P) η = ζ, to rounding (a carry
    /// between segments must keep the physical state, or its error would
    /// add up over hundreds of segments).
    /// `guess` starts the iteration (the state in the previous segment's
    /// modes is close: fewer iterations).
    fn in_these_modes(&self, zeta: &[c64], guess: &[c64]) -> Vec<c64> {
        let scale = zeta.iter().map(|z| z.norm_sqr()).fold(0.0, f64::max);
        let mut eta = guess.to_vec();
        for _ in 0..NEUMANN_ITERATIONS {
            let next: Vec<c64> = (zeta.iter().zip(self.mix(&eta)))
                .map(|(z, m)| z - m)
                .collect();
            let change = (next.iter().zip(&eta))
                .map(|(a, b)| (a - b).norm_sqr())
                .fold(0.0, f64::max);
            eta = next;
            if change <= 1e-30 * scale {
                return eta;
            }
        }
        let n = zeta.len();
        let w = Mat::<c64>::from_fn(n, n, |i, j| {
            self.mixing[j * n + i] + if i == j { 1.0 } else { 0.0 }
        });
        let rhs = Mat::<c64>::from_fn(n, 1, |i, _| zeta[i]);
        let x = w.partial_piv_lu().solve(rhs);
        (0..n).map(|i| x[(i, 0)]).collect()
    }

    /// Each complex pair's upper member with its conjugate's index, and
    /// each real mode alone: the continued modes keep the anchor's pairs
    /// (C and D are conjugate-symmetric, so P is).
    pub fn pairs(&self) -> &[(usize, Option<usize>)] {
        &self.anchor.pairs
    }

    /// A modal vector over every mode folded onto the kept modes
    /// ([`Self::pairs`]): x_k + conj(x_k̄) on a pair's upper member k, x_k on
    /// a real mode. For the modal state η of a real state, Re Σ_k c_k η_k
    /// over every mode is Re Σ c_k ζ_k over the folded ζ (c_k̄ = conj c_k),
    /// and ζ_k moves as η_k does: half the modes carry a real response.
    pub fn fold(&self, full: &[c64]) -> Vec<c64> {
        (self.pairs().iter())
            .map(|&(k, partner)| full[k] + partner.map_or(c64::new(0.0, 0.0), |j| full[j].conj()))
            .collect()
    }

    /// The modal state over every mode of the real state that the kept
    /// modes hold as `kept` ([`Self::fold`]): conjugate-symmetric, ζ/2 on a
    /// pair's upper member and its conjugate on the other, Re ζ on a real
    /// mode.
    pub fn unfold(&self, kept: &[c64]) -> Vec<c64> {
        let mut full = vec![c64::new(0.0, 0.0); self.eigenvalues.len()];
        for (&(k, partner), z) in self.pairs().iter().zip(kept) {
            match partner {
                Some(j) => {
                    full[k] = c64::new(z.re / 2.0, z.im / 2.0);
                    full[j] = c64::new(z.re / 2.0, -z.im / 2.0);
                }
                None => full[k] = c64::new(z.re, 0.0),
            }
        }
        full
    }

    /// η carried into `next`'s modes: the physical state kept, through the
    /// anchors' V₀ when the two sets stem from different anchors.
    pub fn carry(&self, next: &NearModes, eta: &[c64]) -> Vec<c64> {
        let zeta = self.widen(eta);
        if Arc::ptr_eq(&self.anchor, &next.anchor) {
            return next.in_these_modes(&zeta, eta);
        }
        let (v, w) = (
            self.anchor.modes.state_vectors(),
            next.anchor.modes.state_inverse(),
        );
        let n = eta.len();
        let z: Vec<c64> = (0..n)
            .map(|i| (0..n).map(|k| v[(i, k)] * zeta[k]).sum())
            .collect();
        let zeta: Vec<c64> = (0..n)
            .map(|i| (0..n).map(|k| w[(i, k)] * z[k]).sum())
            .collect();
        next.in_these_modes(&zeta, &zeta)
    }
}

impl Modes for NearModes {
    fn eigenvalues(&self) -> &[c64] {
        &self.eigenvalues
    }

    /// (I + P)⁻¹ applied to the anchor's participation, to second order:
    /// (I − P + P²) g₀.
    fn participation_of_phasor(&self, re: &[f64], im: &[f64]) -> Vec<c64> {
        let g = self.anchor.modes.participation_of_phasor(re, im);
        let once = self.mix(&g);
        let twice = self.mix(&once);
        (g.iter().zip(once).zip(twice))
            .map(|((g, a), b)| g - a + b)
            .collect()
    }

    fn observation_of(&self, modal_row: &[f64]) -> Vec<c64> {
        self.row_widen(&self.anchor.modes.observation_of(modal_row))
    }

    fn velocity_observation_of(&self, modal_row: &[f64]) -> Vec<c64> {
        self.row_widen(&self.anchor.modes.velocity_observation_of(modal_row))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::SystemMatrices;
    use crate::modal::DEFAULT_BASIS;

    fn reduced() -> ReducedSystem {
        let model = crate::model::Model::from_toml(
            crate::cli::DEFAULT_MODEL,
            std::path::Path::new("drbc.toml"),
        )
        .unwrap();
        ReducedSystem::new(&SystemMatrices::assemble(&model), DEFAULT_BASIS).unwrap()
    }

    /// The largest distance of a set of eigenvalues from the nearest of
    /// `exact`'s, relative to its decay rate |Re λ| (what sets a
    /// resonance's height).
    fn eigenvalue_error(of: &[c64], exact: &ComplexModes) -> f64 {
        (of.iter())
            .map(|l| {
                let closest = (exact.eigenvalues().iter())
                    .map(|e| (e - l).norm())
                    .fold(f64::MAX, f64::min);
                closest / l.re.abs()
            })
            .fold(0.0, f64::max)
    }

    /// Continued from 330 rad/s (the default basis, κ = 1.6), the
    /// eigenvalues match a new decomposition to third order in the step:
    /// 5 and 15 rad/s on they are off by 2.7e-7 and 7.3e-6 of their decay
    /// rates (a ratio of 27 = 3³), where the anchor's own are off by 0.15
    /// and 0.46.
    #[test]
    fn continued_eigenvalues_are_third_order_in_the_step() {
        let reduced = reduced();
        let anchor = Arc::new(Anchor::new(&reduced, 330.0, 1.6).unwrap());
        let error = |delta: f64| {
            let near = Anchor::near(&anchor, &[330.0 + delta], 0.01).unwrap();
            let exact = ComplexModes::new(&reduced, 330.0 + delta, 1.6).unwrap();
            let frozen = eigenvalue_error(anchor.modes.eigenvalues(), &exact);
            (eigenvalue_error(near.eigenvalues(), &exact), frozen)
        };
        let ((near, _), (far, frozen)) = (error(5.0), error(15.0));
        println!("5 rad/s: {near:.2e}; 15 rad/s: {far:.2e} (frozen {frozen:.2e})");
        assert!(far < 1e-5 && frozen > 0.1, "{far:e}, frozen {frozen:e}");
        assert!((20.0..34.0).contains(&(far / near)), "{:.1}", far / near);
    }

    /// The continued modes give the frequency response of the inner
    /// rotor's disk-1 node and of the casing's rub node to a force on the
    /// inner turbine disk at the 12 lowest modes' resonances to second
    /// order in the step: 5 and 15 rad/s on, off by at most 1.0e-5 and
    /// 9.4e-5 of a new decomposition's (a ratio near 9 = 3²), where the
    /// frozen modes are off by more than 10 %: the eigenvectors are right
    /// too.
    #[test]
    fn continued_modes_give_the_frequency_response() {
        let reduced = reduced();
        let phi = reduced.basis();
        let row = |dof: usize| -> Vec<f64> { (0..reduced.size()).map(|j| phi[(dof, j)]).collect() };
        let dof = |node: usize, d: usize| crate::model::DOF_PER_NODE * node + d;
        let force = row(dof(24, 0));
        let zero = vec![0.0; reduced.size()];
        let anchor = Arc::new(Anchor::new(&reduced, 330.0, 1.6).unwrap());
        let response = |m: &dyn Modes, out: &[f64], w: f64| -> c64 {
            let (o, p) = (
                m.observation_of(out),
                m.participation_of_phasor(&force, &zero),
            );
            (m.eigenvalues().iter().zip(o).zip(p))
                .map(|((l, o), p)| o * p / (c64::new(0.0, w) - l))
                .sum()
        };
        let error = |delta: f64| {
            let near = Anchor::near(&anchor, &[330.0 + delta], 0.01).unwrap();
            let exact = ComplexModes::new(&reduced, 330.0 + delta, 1.6).unwrap();
            let mut peaks: Vec<f64> = (exact.eigenvalues().iter())
                .filter(|l| l.im > 0.0)
                .map(|l| l.im)
                .collect();
            peaks.sort_by(f64::total_cmp);
            let (mut worst, mut frozen) = (0.0_f64, 0.0_f64);
            for out in [row(dof(4, 0)), row(dof(44, 1))] {
                for &w in &peaks[..12] {
                    let truth = response(&exact, &out, w);
                    let off = |m: &dyn Modes| (response(m, &out, w) - truth).norm() / truth.norm();
                    worst = worst.max(off(&near));
                    frozen = frozen.max(off(&anchor.modes));
                }
            }
            (worst, frozen)
        };
        let ((near, _), (far, frozen)) = (error(5.0), error(15.0));
        println!("response error 5 rad/s: {near:.2e}; 15 rad/s: {far:.2e} (frozen {frozen:.2e})");
        assert!(far < 2e-4 && frozen > 0.1, "{far:e}, frozen {frozen:e}");
        assert!((6.0..13.0).contains(&(far / near)), "{:.1}", far / near);
    }
}
