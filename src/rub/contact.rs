//! Hunt–Crossley normal force with Lankarani–Nikravesh damping and Coulomb
//! friction for one blade tip against the casing (paper eqs. 1–8).
//!
//! Kinematics: with d = (x_r − x_c, y_r − y_c) the displacement of rotor
//! node (disk 1) relative to casing node, and blade angle θ, the radial
//! relative position is ρ = d·e_r, e_r = (cos θ, sin θ), and the penetration
//! δ = ρ − c(θ) + s, s the blade's tip offset plus the clearance closure
//! ([`TipGap`]). Its rate, with θ̇ = Ω1, is
//! δ̇ = ḋ·e_r + Ω1 d·e_θ − c'(θ) Ω1 + ṡ, e_θ = (−sin θ, cos θ): the
//! dent sweeping past the blade, −c'(θ) Ω1, dominates at speed.
//!
//! Force on the rotor: F = −F_N (e_r + μ e_θ); the casing gets −F. The
//! normal force pushes the blade inward and friction opposes the blade-tip
//! motion, which is +e_θ for spin about +z.
//!
//! Gaps of the paper, decided here:
//! - the onset rate δ̇* (impact velocity at the start of each contact) is
//!   floored at `min_impact_velocity`, so a grazing contact (δ̇* → 0) keeps
//!   a finite damping coefficient;
//! - the rate ratio δ̇/δ̇* is capped at 1, so the dissipative part never
//!   exceeds 3(1 − ce²)/4 of the elastic part: the force is bounded by
//!   (1 + 3(1 − ce²)/4) kc δ^{3/2}, never a spike;
//! - the normal force is never negative (no adhesion): below zero it is 0.

use super::Clearance;

/// The gap a blade tip sees: the casing profile, less how much closer the
/// tip is at this instant — its own tip offset plus the clearance closure
/// (m) — which changes at `closing_rate` (m/s).
#[derive(Debug, Clone, Copy)]
pub struct TipGap<'a> {
    /// The casing profile c(θ).
    pub clearance: &'a Clearance,
    /// Tip offset plus closure (m): the gap is c(θ) minus this.
    pub closing: f64,
    /// d closing / dt (m/s).
    pub closing_rate: f64,
}

impl<'a> TipGap<'a> {
    /// The profile alone: a nominal blade, no closure.
    pub fn fixed(clearance: &'a Clearance) -> TipGap<'a> {
        TipGap {
            clearance,
            closing: 0.0,
            closing_rate: 0.0,
        }
    }
}

/// The rate in the contact's damping term, (1 + χ ṙ/ṙ*).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingRate {
    /// The penetration rate δ̇ (default): at speed dominated by the dent
    /// sweeping past the blade, −c'(θ) Ω1, so the damping follows the
    /// casing's shape more than the rotor's motion.
    #[default]
    Penetration,
    /// The disk's radial velocity ḋ·e_r, the paper's "velocity of the
    /// disk" (Wang et al. 2019, eq. 3): the damping then depends on the
    /// rotor's state alone, and may turn negative within a contact (the
    /// disk receding), where the force is cut at 0.
    Disk,
}

/// A blade's angle θ (rad) with its cosine and sine. A rotor's blades sit
/// fixed angles apart, so theirs follow from the shaft's by a fixed
/// rotation ([`BladeAngle::turned`]): one sine and cosine per evaluation of
/// the rub, not one per blade.
///
/// ```
/// use rubsim::rub::BladeAngle;
/// let blade = BladeAngle::new(1.9).turned(&BladeAngle::new(0.4));
/// let exact = BladeAngle::new(2.3);
/// assert!((blade.cos - exact.cos).abs() < 1e-15 && (blade.sin - exact.sin).abs() < 1e-15);
/// assert_eq!(blade.angle, 1.9 + 0.4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeAngle {
    /// θ (rad).
    pub angle: f64,
    /// cos θ.
    pub cos: f64,
    /// sin θ.
    pub sin: f64,
}

impl BladeAngle {
    /// The angle θ (rad) with its cosine and sine.
    pub fn new(angle: f64) -> BladeAngle {
        let (sin, cos) = angle.sin_cos();
        BladeAngle { angle, cos, sin }
    }

    /// θ + `by`.θ, its cosine and sine by the angle-addition formulas.
    pub fn turned(&self, by: &BladeAngle) -> BladeAngle {
        BladeAngle {
            angle: self.angle + by.angle,
            cos: self.cos * by.cos - self.sin * by.sin,
            sin: self.sin * by.cos + self.cos * by.sin,
        }
    }
}

/// Material and friction constants of the blade-casing contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Rubbing stiffness kc (N/m^1.5).
    pub stiffness: f64,
    /// Coefficient of restitution ce (dimensionless, 0 < ce ≤ 1).
    pub restitution: f64,
    /// Coulomb friction coefficient μ (dimensionless).
    pub friction: f64,
    /// Floor of the onset rate ṙ* (m/s).
    pub min_impact_velocity: f64,
    /// Which rate ṙ the damping term reads.
    pub damping_rate: DampingRate,
}

/// Force of one blade on the rotor, with its derivatives for Newton.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BladeForce {
    /// Penetration δ (m); contact where positive.
    pub penetration: f64,
    /// Penetration rate δ̇ (m/s).
    pub rate: f64,
    /// The rate ṙ the damping term read (m/s): δ̇, or the disk's radial
    /// velocity ([`DampingRate`]); a new contact's onset rate ṙ*.
    pub damping_rate: f64,
    /// Normal force F_N (N), ≥ 0.
    pub normal: f64,
    /// Force on the rotor (N), x and y.
    pub force: [f64; 2],
    /// ∂force/∂d (N/m), row = force component.
    pub d_force_d_disp: [[f64; 2]; 2],
    /// ∂force/∂ḋ (N·s/m).
    pub d_force_d_vel: [[f64; 2]; 2],
}

impl ContactLaw {
    /// 3(1 − ce²)/4, the Lankarani–Nikravesh hysteresis factor.
    pub fn hysteresis(&self) -> f64 {
        0.75 * (1.0 - self.restitution * self.restitution)
    }

    /// Normal force F_N (N) and its derivatives ∂F_N/∂δ, ∂F_N/∂δ̇ for
    /// penetration δ (m), rate δ̇ (m/s) and onset rate δ̇* (m/s).
    pub fn normal_force(&self, penetration: f64, rate: f64, onset_rate: f64) -> (f64, f64, f64) {
        if penetration <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let chi = self.hysteresis();
        let onset = onset_rate.max(self.min_impact_velocity);
        let ratio = rate / onset;
        let (factor, d_factor_d_rate) = if ratio < 1.0 {
            (1.0 + chi * ratio, chi / onset)
        } else {
            (1.0 + chi, 0.0)
        };
        if factor <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let elastic = self.stiffness * penetration.powf(1.5);
        let d_elastic = 1.5 * self.stiffness * penetration.sqrt();
        (
            elastic * factor,
            d_elastic * factor,
            elastic * d_factor_d_rate,
        )
    }

    /// Force of one blade at `blade`'s angle θ on the rotor, for relative
    /// displacement d (m), velocity ḋ (m/s), spin Ω1 (rad/s), the gap it
    /// sees and onset rate δ̇* (m/s; pass the current rate for a new
    /// contact).
    pub fn blade_force(
        &self,
        gap: &TipGap,
        blade: &BladeAngle,
        spin: f64,
        disp: [f64; 2],
        vel: [f64; 2],
        onset_rate: Option<f64>,
    ) -> BladeForce {
        let (c, s) = (blade.cos, blade.sin);
        let (profile, slope) = gap.clearance.at(blade.angle);
        let radial = disp[0] * c + disp[1] * s;
        let tangential = -disp[0] * s + disp[1] * c;
        let penetration = radial - profile + gap.closing;
        let disk_rate = vel[0] * c + vel[1] * s;
        let rate = disk_rate + spin * tangential - slope * spin + gap.closing_rate;
        // The damping rate and its ∂/∂d: Ω1 e_θ for δ̇, 0 for ḋ·e_r.
        let (damping_rate, rate_spin) = match self.damping_rate {
            DampingRate::Penetration => (rate, spin),
            DampingRate::Disk => (disk_rate, 0.0),
        };
        let mut out = BladeForce {
            penetration,
            rate,
            damping_rate,
            ..BladeForce::default()
        };
        let (fn_, dfn_dpen, dfn_drate) = self.normal_force(
            penetration,
            damping_rate,
            onset_rate.unwrap_or(damping_rate),
        );
        if fn_ == 0.0 {
            return out;
        }
        // A new contact takes its own rate as ṙ*: the ratio is 1, no rate term.
        let dfn_drate = if onset_rate.is_some() { dfn_drate } else { 0.0 };
        let dir = [-(c - self.friction * s), -(s + self.friction * c)];
        // ∂δ/∂d = e_r; ∂ṙ/∂d = Ω1 e_θ (δ̇) or 0 (ḋ·e_r); ∂ṙ/∂ḋ = e_r.
        let d_fn_d_disp = [
            dfn_dpen * c - dfn_drate * rate_spin * s,
            dfn_dpen * s + dfn_drate * rate_spin * c,
        ];
        let d_fn_d_vel = [dfn_drate * c, dfn_drate * s];
        let outer = |v: [f64; 2]| dir.map(|di| v.map(|vj| di * vj));
        out.normal = fn_;
        out.force = dir.map(|di| di * fn_);
        out.d_force_d_disp = outer(d_fn_d_disp);
        out.d_force_d_vel = outer(d_fn_d_vel);
        out
    }
}
