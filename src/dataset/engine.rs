//! The engine's own excitation in a dataset scenario (`[engine]`): tone
//! families — blade-pass forcing of further stages, 2×/3× spool harmonics,
//! gear mesh — with levels drawn per engine build, and background sources
//! (broadband aerodynamic and combustion forcing) whose level and
//! realisation are drawn per recording. Every one becomes a force in the
//! simulation (`sim::excitation`), so the structure colours it as it
//! colours the rub.

use std::collections::BTreeMap;

use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};

use super::param::Param;
use crate::input::{Checker, InputError};
use crate::model::Model;
use crate::sim::excitation::{
    BackgroundSpec, ModulationSpec, SpoolRef, ToneDirection, ToneSpec, check_band,
};

/// `[engine]`: what the engine adds besides unbalance and rub.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EngineDraw {
    /// Tone families, drawn per build.
    #[serde(default)]
    pub tones: Vec<ToneFamilyDraw>,
    /// Background sources, drawn per recording.
    #[serde(default)]
    pub background: Vec<BackgroundDraw>,
}

/// How the forces of a tone family move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FamilyDirection {
    /// Rotating with the spin (e.g. 2× from misalignment).
    Forward,
    /// Rotating against the spin.
    Backward,
    /// A fixed direction, its angle drawn uniformly per build (a pressure
    /// load on the casing at one station).
    Fixed,
}

/// A family of tones at harmonics h = 1 … `harmonics` of `order` × the
/// spool's speed: a stage of B blades has order B (blade-pass frequency
/// and its rotor–stator harmonics) — given as `order`, or as `blade_row`,
/// a blade row of the model whose count it takes (the rubbing row's own
/// aerodynamic blade-pass tone sits at N·f1 in a healthy engine too); a
/// gear mesh has order teeth × the gear's speed relative to its spool; 2×
/// and 3× spool forcing have order 2 or 3 with one harmonic.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ToneFamilyDraw {
    /// Name (letters, digits, `_`), unique: parameter keys are
    /// `engine.<name>.*`.
    pub name: String,
    /// Node the forces act on (1-based).
    pub node: usize,
    /// Spool whose speed sets the frequencies.
    pub spool: SpoolRef,
    /// Order of harmonic 1 (multiple of the spool speed, > 0); or
    /// `blade_row` instead.
    #[serde(default)]
    pub order: Option<f64>,
    /// A blade row of the model: its blade count is the order.
    #[serde(default)]
    pub blade_row: Option<String>,
    /// Number of harmonics (1 to 64).
    #[serde(default = "one")]
    pub harmonics: usize,
    /// Peak force of harmonic 1 (N), drawn per build.
    pub amplitude_n: Param,
    /// Amplitude of harmonic h + 1 over harmonic h (1), drawn per build.
    #[serde(default = "half")]
    pub harmonic_ratio: Param,
    /// Rotating or fixed.
    pub direction: FamilyDirection,
    /// Depth of amplitude modulation by the spool's 1× (0 … 1), drawn per
    /// build: sidebands at ± 1× around every harmonic, as the rotor's orbit
    /// modulates the tip clearance once per revolution. Absent: none.
    #[serde(default)]
    pub modulation_depth: Option<Param>,
}

fn one() -> usize {
    1
}

fn half() -> Param {
    Param::Fixed(0.5)
}

/// A background source: independent x and y random forces on a node with
/// PSD shape `shape_db` (see `sim::excitation::BackgroundSpec`) and RMS
/// `rms_n` drawn per recording.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BackgroundDraw {
    /// Name (letters, digits, `_`), unique: parameter keys are
    /// `engine.<name>.*`.
    pub name: String,
    /// Node (1-based).
    pub node: usize,
    /// PSD shape: [frequency (Hz), level (dB)] breakpoints.
    pub shape_db: Vec<[f64; 2]>,
    /// RMS force per direction (N), drawn per recording.
    pub rms_n: Param,
}

/// Checks `[engine]`; every band must lie below `nyquist_hz` (Hz).
pub(crate) fn check(
    c: &Checker,
    e: &EngineDraw,
    model: &Model,
    nyquist_hz: f64,
) -> Result<(), InputError> {
    let tone_names =
        (e.tones.iter().enumerate()).map(|(i, t)| (format!("engine.tones[{i}].name"), &t.name));
    let background_names = (e.background.iter().enumerate())
        .map(|(i, b)| (format!("engine.background[{i}].name"), &b.name));
    let mut seen: Vec<&String> = Vec::new();
    for (field, name) in tone_names.chain(background_names) {
        if name.is_empty()
            || !name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
        {
            return Err(c.fail(&field, &format!("\"{name}\""), "letters, digits and _ only"));
        }
        if seen.contains(&name) {
            return Err(c.fail(&field, name, "a name no other engine source has"));
        }
        seen.push(name);
    }
    for (i, t) in e.tones.iter().enumerate() {
        let at = format!("engine.tones[{i}]");
        c.node(&format!("{at}.node"), t.node, model.node_count())?;
        let order = family_order(c, &at, t, model)?;
        if !(1..=64).contains(&t.harmonics) {
            return Err(c.fail(
                &format!("{at}.harmonics"),
                &t.harmonics.to_string(),
                "an integer from 1 to 64",
            ));
        }
        let p = |name: &str| format!("{at}.{name}");
        t.amplitude_n
            .check(c, &p("amplitude_n"), 0.0, 1e6, "0 ≤ force ≤ 1e6 (N)")?;
        t.harmonic_ratio
            .check(c, &p("harmonic_ratio"), 0.0, 10.0, "0 ≤ ratio ≤ 10")?;
        if let Some(m) = &t.modulation_depth {
            m.check(c, &p("modulation_depth"), 0.0, 1.0, "0 ≤ depth ≤ 1")?;
            if order <= 1.0 {
                return Err(c.fail(
                    &p("order"),
                    &order.to_string(),
                    "> 1 with a modulation by the spool's 1× (the sideband must stay above 0 Hz)",
                ));
            }
        }
    }
    for (i, b) in e.background.iter().enumerate() {
        let at = format!("engine.background[{i}]");
        c.node(&format!("{at}.node"), b.node, model.node_count())?;
        check_band(c, &format!("{at}.shape_db"), &b.shape_db, nyquist_hz)?;
        b.rms_n
            .check(c, &format!("{at}.rms_n"), 0.0, 1e6, "0 ≤ RMS ≤ 1e6 (N)")?;
    }
    Ok(())
}

/// The order of a family's harmonic 1: its `order`, or its blade row's
/// blade count; exactly one of the two.
fn family_order(
    c: &Checker,
    at: &str,
    t: &ToneFamilyDraw,
    model: &Model,
) -> Result<f64, InputError> {
    match (t.order, &t.blade_row) {
        (Some(order), None) => {
            c.within(
                &format!("{at}.order"),
                order,
                1e-6,
                1e4,
                "0 < order ≤ 10000",
            )?;
            Ok(order)
        }
        (None, Some(row)) => blade_row_count(model, row).ok_or_else(|| {
            let names: Vec<&str> = model.blade_rows.iter().map(|b| b.name.as_str()).collect();
            c.fail(
                &format!("{at}.blade_row"),
                &format!("\"{row}\""),
                &format!("one of the model's blade rows [{}]", names.join(", ")),
            )
        }),
        _ => Err(c.fail(
            &format!("{at}.order"),
            "both or neither of order and blade_row",
            "exactly one of order (a multiple of the spool speed) and blade_row",
        )),
    }
}

/// The blade count of the model's blade row `name` (1).
fn blade_row_count(model: &Model, name: &str) -> Option<f64> {
    (model.blade_rows.iter())
        .find(|b| b.name == name)
        .map(|b| b.count as f64)
}

/// Draws the tones of a build from its engine stream, recording every
/// value in `params`; `model` gives blade rows' counts.
pub(crate) fn draw_tones(
    e: &EngineDraw,
    model: &Model,
    rng: &mut StdRng,
    params: &mut BTreeMap<String, String>,
) -> Vec<ToneSpec> {
    let mut put = |k: String, v: f64| {
        params.insert(k, format!("{v}"));
        v
    };
    let uniform_angle = Param::Drawn(super::param::Dist::Uniform([0.0, 360.0]));
    let mut tones = Vec::new();
    for t in &e.tones {
        let order = (t.order)
            .or_else(|| blade_row_count(model, t.blade_row.as_deref()?))
            .expect("checked: an order or a known blade row");
        let key = |what: &str| format!("engine.{}.{what}", t.name);
        let amplitude = put(key("amplitude_n"), t.amplitude_n.draw(rng));
        let ratio = put(key("harmonic_ratio"), t.harmonic_ratio.draw(rng));
        let direction = match t.direction {
            FamilyDirection::Forward => ToneDirection::Forward,
            FamilyDirection::Backward => ToneDirection::Backward,
            FamilyDirection::Fixed => {
                ToneDirection::FixedDeg(put(key("direction_deg"), uniform_angle.draw(rng)))
            }
        };
        let depth =
            (t.modulation_depth.as_ref()).map(|m| put(key("modulation_depth"), m.draw(rng)));
        for h in 1..=t.harmonics {
            let phase_deg = put(key(&format!("h{h}.phase_deg")), uniform_angle.draw(rng));
            let modulation = depth.map(|depth| ModulationSpec {
                depth,
                spool: t.spool,
                order: 1.0,
                phase_deg: put(
                    key(&format!("h{h}.modulation_phase_deg")),
                    uniform_angle.draw(rng),
                ),
            });
            tones.push(ToneSpec {
                name: format!("{}_h{h}", t.name),
                node: t.node,
                spool: t.spool,
                order: order * h as f64,
                amplitude: amplitude * ratio.powi(h as i32 - 1),
                phase_deg,
                direction,
                modulation,
            });
        }
    }
    tones
}

/// Draws the background of a recording from its background stream: each
/// source's RMS and realisation seed.
pub(crate) fn draw_background(
    e: &EngineDraw,
    rng: &mut StdRng,
    params: &mut BTreeMap<String, String>,
) -> Vec<BackgroundSpec> {
    e.background
        .iter()
        .map(|b| {
            let rms = b.rms_n.draw(rng);
            params.insert(format!("engine.{}.rms_n", b.name), format!("{rms}"));
            BackgroundSpec {
                name: b.name.clone(),
                node: b.node,
                shape_db: b.shape_db.clone(),
                rms,
                seed: rand::RngExt::random(rng),
            }
        })
        .collect()
}
