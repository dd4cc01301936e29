//! The linear excitations of a run besides the unbalance, as written in
//! scenario files and as checked for the solver: engine tones (harmonic
//! forces locked to a spool's speed: blade-pass, 2×/3× spool harmonics,
//! gear mesh) and the engine background (stationary random forces with a
//! given power spectral density). Every one acts on the x and y DOF of one
//! node; the structure's response to them is linear and is computed in
//! closed form (`sim::linear`), the same in every class of recording.

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

use super::psd::PsdShape;
use crate::input::{Checker, InputError};
use crate::model::{DOF_PER_NODE, Model};

/// The spool whose speed a frequency follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpoolRef {
    /// Ω1.
    Inner,
    /// Ω2 = κ Ω1.
    Outer,
}

impl SpoolRef {
    /// The spool of a model's rotor.
    pub fn of_spool(spool: crate::model::Spool) -> SpoolRef {
        match spool {
            crate::model::Spool::Inner => SpoolRef::Inner,
            crate::model::Spool::Outer => SpoolRef::Outer,
        }
    }

    /// The spool a node turns with, `None` off the rotors.
    pub fn of_node(model: &Model, node: usize) -> Option<SpoolRef> {
        model.component_of(node).spool.map(SpoolRef::of_spool)
    }

    /// `order` times this spool's angle as multiples of (θ1, θ2).
    pub fn orders(self, order: f64) -> [f64; 2] {
        match self {
            SpoolRef::Inner => [order, 0.0],
            SpoolRef::Outer => [0.0, order],
        }
    }

    /// Speed of this spool relative to Ω1 (1): 1 or κ.
    pub fn factor(self, ratio: f64) -> f64 {
        match self {
            SpoolRef::Inner => 1.0,
            SpoolRef::Outer => ratio,
        }
    }
}

/// How a tone's force vector moves in the x–y plane.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ToneDirection {
    /// Rotating with the spin (+z), like an unbalance.
    Forward,
    /// Rotating against the spin.
    Backward,
    /// Along a fixed direction at this angle from x towards y (degrees):
    /// a pressure load on the casing at one station.
    FixedDeg(f64),
}

/// Amplitude modulation of a tone by a spool harmonic:
/// A (1 + m cos(order·Ω t + ψ)) — a carrier with two sidebands at
/// ± order·Ω, as blade-pass tones show when the rotor's orbit modulates the
/// tip clearance once per revolution.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModulationSpec {
    /// Modulation depth m (0 ≤ m ≤ 1).
    pub depth: f64,
    /// Spool of the modulating speed.
    pub spool: SpoolRef,
    /// Multiple of that spool's speed (> 0; default 1).
    #[serde(default = "one")]
    pub order: f64,
    /// Phase ψ at t = 0 (degrees).
    #[serde(default)]
    pub phase_deg: f64,
}

fn one() -> f64 {
    1.0
}

fn forward() -> ToneDirection {
    ToneDirection::Forward
}

/// A harmonic force locked to a spool: frequency order × Ω_spool,
/// amplitude `amplitude` (N, peak), on the x and y DOF of `node`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ToneSpec {
    /// Name, for messages and labels.
    pub name: String,
    /// Node (1-based).
    pub node: usize,
    /// Spool whose speed sets the frequency.
    pub spool: SpoolRef,
    /// Multiple of the spool's speed (> 0): e.g. a stage's blade count times
    /// the harmonic number for a blade-pass tone.
    pub order: f64,
    /// Peak force (N).
    pub amplitude: f64,
    /// Phase at t = 0 (degrees).
    #[serde(default)]
    pub phase_deg: f64,
    /// Rotating or fixed (default: forward rotating).
    #[serde(default = "forward")]
    pub direction: ToneDirection,
    /// Optional amplitude modulation.
    #[serde(default)]
    pub modulation: Option<ModulationSpec>,
}

/// A stationary Gaussian random force on the x and y DOF of a node, the two
/// directions independent, each with the one-sided power spectral density
/// of `shape_db` scaled to RMS `rms` (N): aerodynamic and combustion
/// pressure, rotor–stator interaction broadband.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BackgroundSpec {
    /// Name, for messages and labels.
    pub name: String,
    /// Node (1-based).
    pub node: usize,
    /// The PSD's shape: [frequency (Hz), level (dB)] breakpoints, ascending
    /// in frequency, joined linearly in dB over log frequency (power laws);
    /// zero outside the first and last frequency. Only level differences
    /// matter: `rms` sets the scale.
    pub shape_db: Vec<[f64; 2]>,
    /// RMS of the force in each direction (N) over the band.
    pub rms: f64,
    /// Seed of the realisation.
    pub seed: u64,
}

/// A bowed rotor: its unstressed elastic line is a half-sine of peak
/// `amplitude` (m) at mid-length, turning with the shaft; the shaft's own
/// stiffness then pulls on it with F = K_shaft u_bow, a 1× force
/// distributed along the rotor (a residual bow from thermal or assembly
/// distortion; with misalignment, the classic 1× and 2× signature).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BowSpec {
    /// A rotor component of the model.
    pub component: String,
    /// Peak bow at mid-length (m).
    pub amplitude: f64,
    /// Its angle at t = 0 (degrees).
    #[serde(default)]
    pub phase_deg: f64,
}

/// A bow, checked: its elastic force phasor turns with its rotor's spool.
#[derive(Debug, Clone, PartialEq)]
pub struct Bow {
    /// Component index.
    pub component: usize,
    /// Peak bow (m).
    pub amplitude: f64,
    /// Phase (rad).
    pub phase: f64,
    /// The spool of the bowed rotor.
    pub spool: SpoolRef,
}

impl Bow {
    /// The bow's 1× force: Re(F̂ e^{iΩt}) on every DOF of its rotor, F̂ =
    /// K_shaft û with û = a sin(π (z − z0)/L) e^{iφ} (x), −i times that
    /// (y, a forward-turning bow) and the matching rotations (θb = dx/dz,
    /// θa = −dy/dz in this model's convention), Ω = `omega` (rad/s, its
    /// spool's speed).
    pub fn phasor(&self, model: &Model, omega: f64) -> Phasor {
        let comp = &model.components[self.component];
        let nodes: Vec<usize> = comp.nodes().collect();
        let (z0, z1) = (
            model.node_z[nodes[0]],
            model.node_z[*nodes.last().unwrap_or(&0)],
        );
        let length = z1 - z0;
        let e = Complex::from_polar(self.amplitude, self.phase);
        let shape = |n: usize| {
            let x = std::f64::consts::PI * (model.node_z[n] - z0) / length;
            (x.sin(), std::f64::consts::PI / length * x.cos())
        };
        let bow = |n: usize| -> [Complex<f64>; 4] {
            let (s, ds) = shape(n);
            let i = Complex::new(0.0, 1.0);
            [e * s, -i * e * s, i * e * ds, e * ds]
        };
        let mut force = vec![Complex::new(0.0, 0.0); DOF_PER_NODE * model.node_count()];
        for (k, element) in comp.elements.iter().enumerate() {
            let ke = element.stiffness();
            let (a, b) = (nodes[k], nodes[k + 1]);
            let u: Vec<Complex<f64>> = bow(a).into_iter().chain(bow(b)).collect();
            let first = DOF_PER_NODE * a;
            for i in 0..8 {
                force[first + i] += (0..8).map(|j| u[j] * ke[(i, j)]).sum::<Complex<f64>>();
            }
        }
        Phasor {
            omega,
            forces: force
                .into_iter()
                .enumerate()
                .filter(|(_, f)| f.norm() > 0.0)
                .collect(),
        }
    }
}

/// Checks the `[[bows]]` of a scenario.
pub(crate) fn check_bows(
    c: &Checker,
    specs: &[BowSpec],
    model: &Model,
) -> Result<Vec<Bow>, InputError> {
    specs
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let at = format!("bows[{i}]");
            let rotors: Vec<&str> = (model.components.iter())
                .filter(|c| c.spool.is_some())
                .map(|c| c.name.as_str())
                .collect();
            let (component, spool) = (model.components.iter().enumerate())
                .find_map(|(k, comp)| (comp.name == b.component).then_some((k, comp.spool)))
                .and_then(|(k, spool)| Some((k, spool?)))
                .ok_or_else(|| {
                    c.fail(
                        &format!("{at}.component"),
                        &format!("\"{}\"", b.component),
                        &format!("one of the rotors [{}]", rotors.join(", ")),
                    )
                })?;
            c.within(
                &format!("{at}.amplitude"),
                b.amplitude,
                0.0,
                0.01,
                "0 to 0.01 (m)",
            )?;
            c.finite(&format!("{at}.phase_deg"), b.phase_deg)?;
            Ok(Bow {
                component,
                amplitude: b.amplitude,
                phase: b.phase_deg.to_radians(),
                spool: SpoolRef::of_spool(spool),
            })
        })
        .collect()
}

/// A force direction, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceDirection {
    /// Rotating with the spin.
    Forward,
    /// Rotating against the spin.
    Backward,
    /// Fixed, at this angle from x (rad).
    Fixed(f64),
}

impl ForceDirection {
    /// The (x, y) phasor factors of a unit force: f(t) = Re(F̂ e^{iωt}) with
    /// F̂ = (x, y) e^{iφ}.
    fn components(self) -> (Complex<f64>, Complex<f64>) {
        match self {
            ForceDirection::Forward => (Complex::new(1.0, 0.0), Complex::new(0.0, -1.0)),
            ForceDirection::Backward => (Complex::new(1.0, 0.0), Complex::new(0.0, 1.0)),
            ForceDirection::Fixed(a) => (Complex::new(a.cos(), 0.0), Complex::new(a.sin(), 0.0)),
        }
    }
}

/// A tone's modulation, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modulation {
    /// Depth m (1).
    pub depth: f64,
    /// Spool of the modulating speed.
    pub spool: SpoolRef,
    /// Multiple of its speed (1).
    pub order: f64,
    /// Phase ψ (rad).
    pub phase: f64,
}

/// A tone, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Tone {
    /// Name.
    pub name: String,
    /// Node (0-based).
    pub node: usize,
    /// Spool whose speed sets the frequency.
    pub spool: SpoolRef,
    /// Multiple of that speed (1).
    pub order: f64,
    /// Peak force (N).
    pub amplitude: f64,
    /// Phase at t = 0 (rad).
    pub phase: f64,
    /// Rotating or fixed.
    pub direction: ForceDirection,
    /// Amplitude modulation.
    pub modulation: Option<Modulation>,
}

/// A background source, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Background {
    /// Name.
    pub name: String,
    /// Node (0-based).
    pub node: usize,
    /// The PSD shape.
    pub shape: PsdShape,
    /// RMS per direction (N).
    pub rms: f64,
    /// Seed of the realisation.
    pub seed: u64,
}

impl Background {
    /// One-sided PSD of each direction's force at f (N²/Hz).
    pub fn density(&self, f_hz: f64) -> f64 {
        self.rms * self.rms * self.shape.relative_density(f_hz) / self.shape.integral()
    }
}

/// One harmonic force component: f(t) = Re(F̂ e^{iωt}) on each of a set of
/// DOF (a node's x and y for a point force; many for a distributed one,
/// such as a bowed shaft's elastic force).
#[derive(Debug, Clone, PartialEq)]
pub struct Phasor {
    /// Angular frequency ω (rad/s).
    pub omega: f64,
    /// (global DOF, F̂ (N or N·m)) pairs.
    pub forces: Vec<(usize, Complex<f64>)>,
}

impl Phasor {
    /// A force of peak `amplitude` (N) and phase `phase` (rad) at ω (rad/s)
    /// on `node` (0-based).
    pub fn new(node: usize, omega: f64, amplitude: f64, phase: f64, d: ForceDirection) -> Phasor {
        let (x, y) = d.components();
        let p = Complex::from_polar(amplitude, phase);
        let dof = DOF_PER_NODE * node;
        Phasor {
            omega,
            forces: vec![(dof, x * p), (dof + 1, y * p)],
        }
    }
}

impl Tone {
    /// The tone's phasors at inner speed Ω1 (rad/s) and ratio κ: one, or
    /// three with a modulation (carrier and the sidebands at ± the
    /// modulating frequency, each of amplitude m A / 2).
    pub fn phasors(&self, spin: f64, ratio: f64) -> Vec<Phasor> {
        let omega = self.order * self.spool.factor(ratio) * spin;
        let carrier = Phasor::new(self.node, omega, self.amplitude, self.phase, self.direction);
        let Some(m) = self.modulation else {
            return vec![carrier];
        };
        let w = m.order * m.spool.factor(ratio) * spin;
        let side = 0.5 * m.depth * self.amplitude;
        vec![
            carrier,
            Phasor::new(
                self.node,
                omega + w,
                side,
                self.phase + m.phase,
                self.direction,
            ),
            Phasor::new(
                self.node,
                omega - w,
                side,
                self.phase - m.phase,
                self.direction,
            ),
        ]
    }

    /// The multiples of (θ1, θ2) each of [`Self::phasors`] turns with:
    /// the carrier's of its spool, a sideband's the carrier's ± the
    /// modulation's (for spools each on its own speed profile).
    pub fn spool_orders(&self) -> Vec<[f64; 2]> {
        let carrier = self.spool.orders(self.order);
        let Some(m) = self.modulation else {
            return vec![carrier];
        };
        let side = m.spool.orders(m.order);
        let (plus, minus) = (
            [carrier[0] + side[0], carrier[1] + side[1]],
            [carrier[0] - side[0], carrier[1] - side[1]],
        );
        vec![carrier, plus, minus]
    }
}

/// Checks the `[[tones]]` of a scenario at speed ratio κ.
pub(crate) fn check_tones(
    c: &Checker,
    specs: &[ToneSpec],
    model: &Model,
    ratio: f64,
) -> Result<Vec<Tone>, InputError> {
    specs
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let at = format!("tones[{i}]");
            let node = c.node(&format!("{at}.node"), t.node, model.node_count())?;
            c.positive(&format!("{at}.order"), t.order, "multiple of the spool speed")?;
            c.non_negative(&format!("{at}.amplitude"), t.amplitude, "N")?;
            c.finite(&format!("{at}.phase_deg"), t.phase_deg)?;
            let direction = match t.direction {
                ToneDirection::Forward => ForceDirection::Forward,
                ToneDirection::Backward => ForceDirection::Backward,
                ToneDirection::FixedDeg(a) => {
                    c.finite(&format!("{at}.direction.fixed_deg"), a)?;
                    ForceDirection::Fixed(a.to_radians())
                }
            };
            let modulation = t
                .modulation
                .map(|m| {
                    c.within(
                        &format!("{at}.modulation.depth"),
                        m.depth,
                        0.0,
                        1.0,
                        "0 ≤ m ≤ 1",
                    )?;
                    c.positive(
                        &format!("{at}.modulation.order"),
                        m.order,
                        "multiple of the spool speed",
                    )?;
                    c.finite(&format!("{at}.modulation.phase_deg"), m.phase_deg)?;
                    let carrier = t.order * t.spool.factor(ratio);
                    let side = m.order * m.spool.factor(ratio);
                    if side >= carrier {
                        return Err(c.fail(
                            &format!("{at}.modulation.order"),
                            &m.order.to_string(),
                            &format!(
                                "a modulating frequency below the tone's ({side} × Ω1 ≥ {carrier} × Ω1)"
                            ),
                        ));
                    }
                    Ok(Modulation {
                        depth: m.depth,
                        spool: m.spool,
                        order: m.order,
                        phase: m.phase_deg.to_radians(),
                    })
                })
                .transpose()?;
            Ok(Tone {
                name: t.name.clone(),
                node,
                spool: t.spool,
                order: t.order,
                amplitude: t.amplitude,
                phase: t.phase_deg.to_radians(),
                direction,
                modulation,
            })
        })
        .collect()
}

/// Checks the background sources; every band must lie below
/// `nyquist_hz` (the output Nyquist frequency): a force the recording
/// cannot carry is an input error, not a silent cut.
pub(crate) fn check_background(
    c: &Checker,
    specs: &[BackgroundSpec],
    model: &Model,
    nyquist_hz: f64,
) -> Result<Vec<Background>, InputError> {
    specs
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let at = format!("background[{i}]");
            let node = c.node(&format!("{at}.node"), b.node, model.node_count())?;
            c.non_negative(&format!("{at}.rms"), b.rms, "N")?;
            let shape = check_band(c, &format!("{at}.shape_db"), &b.shape_db, nyquist_hz)?;
            Ok(Background {
                name: b.name.clone(),
                node,
                shape,
                rms: b.rms,
                seed: b.seed,
            })
        })
        .collect()
}

/// Checks a PSD shape written as `field` whose band must lie below
/// `nyquist_hz` (the output Nyquist frequency, Hz).
pub(crate) fn check_band(
    c: &Checker,
    field: &str,
    points: &[[f64; 2]],
    nyquist_hz: f64,
) -> Result<PsdShape, InputError> {
    let shape = PsdShape::check(c, field, points)?;
    let (_, top) = shape.band_hz();
    if top > nyquist_hz {
        return Err(c.fail(
            field,
            &format!("a band up to {top} Hz"),
            &format!(
                "a band below the output Nyquist frequency {nyquist_hz} Hz (integration.output_rate_hz / 2)"
            ),
        ));
    }
    Ok(shape)
}
