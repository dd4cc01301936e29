//! Section 3.1 of the paper: the natural frequencies at rest (Table 2),
//! the Campbell diagram and its critical speeds (Fig. 8), and the model's
//! whirl frequencies at the response cases' 2400 rpm, which the whirl
//! lines of Figs. 9–15 are compared with.

use crate::fe::SystemMatrices;
use crate::modal::{
    Campbell, DEFAULT_BASIS, DEFAULT_BRANCHES, Mode, ReducedSystem, UndampedModes, Whirl,
};
use crate::model::Model;
use crate::units::rad_per_s_from_rpm;

use super::claim::{Claim, Verdict, percent_off};

/// Table 2, beam-based model: the first four natural frequencies (Hz).
pub const TABLE2_HZ: [f64; 4] = [48.6424, 123.6543, 221.7833, 306.6804];
/// Fig. 8: critical speeds A1, A2, A3 excited by the inner rotor (rpm).
pub const FIG8_RPM: [f64; 3] = [3112.0, 7894.0, 13702.0];
/// The paper does not state Fig. 8's speed ratio; its main case is 1.6
/// (the critical speeds move < 1 % between κ = 1.0 and 2.0).
pub const FIG8_RATIO: f64 = 1.6;
/// Fig. 8's speed range (rpm) and the speeds computed over it.
pub const FIG8_RPM_RANGE: (f64, f64, usize) = (0.0, 15000.0, 100);
/// Agreement asked of the calibrated model (%): Table 2 within 1 %, the
/// critical speeds within 5 % (they were never calibrated).
pub const TABLE2_LIMIT_PERCENT: f64 = 1.0;
/// See [`TABLE2_LIMIT_PERCENT`].
pub const FIG8_LIMIT_PERCENT: f64 = 5.0;

/// The built-in DRBC model.
pub fn drbc() -> anyhow::Result<Model> {
    Ok(Model::from_toml(
        crate::cli::DEFAULT_MODEL,
        std::path::Path::new("scenarios/models/drbc.toml (built in)"),
    )?)
}

/// The first four distinct natural frequencies at rest (Hz): each is a
/// pair, one per bending plane, so every second undamped frequency.
pub fn first_four_hz(model: &Model) -> anyhow::Result<[f64; 4]> {
    let s = SystemMatrices::assemble(model);
    let hz = UndampedModes::new(&s.mass, &s.stiffness)?.frequencies_hz();
    anyhow::ensure!(hz.len() >= 8, "fewer than 8 modes");
    Ok(std::array::from_fn(|k| hz[2 * k]))
}

/// Table 2: one claim per natural frequency.
///
/// ```
/// let claims = rubsim::reproduce::modal::table2().unwrap();
/// assert_eq!(claims.len(), 4);
/// assert!(claims.iter().all(|c| c.verdict.text().starts_with("reproduced")));
/// ```
pub fn table2() -> anyhow::Result<Vec<Claim>> {
    let hz = first_four_hz(&drbc()?)?;
    Ok((0..4)
        .map(|k| {
            let error = percent_off(hz[k], TABLE2_HZ[k]);
            Claim::new(
                &format!("T2.{}", k + 1),
                "Sec. 3.1, Table 2",
                &format!("natural frequency {} at rest (beam-based model)", k + 1),
                &format!("{} Hz", TABLE2_HZ[k]),
            )
            .number("frequency", "f", hz[k], "Hz", 3)
            .number("error", "error", error, "%", 2)
            .verdict(
                Verdict::within(&[error], TABLE2_LIMIT_PERCENT),
                "calibrated against Table 2 (docs/model.md: shaft diameters and disk 2's node)",
            )
        })
        .collect())
}

/// Fig. 8: the Campbell diagram and its claims (A1–A3, and forward
/// branches rising while backward branches fall).
pub fn fig8() -> anyhow::Result<(Campbell, Vec<Claim>)> {
    let model = drbc()?;
    let reduced = ReducedSystem::new(&SystemMatrices::assemble(&model), DEFAULT_BASIS)?;
    let (from, to, steps) = FIG8_RPM_RANGE;
    let speeds: Vec<f64> = (0..steps)
        .map(|k| from + (to - from) * k as f64 / (steps - 1) as f64)
        .collect();
    let campbell = Campbell::compute(&reduced, &speeds, FIG8_RATIO, DEFAULT_BRANCHES)?;
    let crit = campbell.inner_forward_critical_rpm();
    anyhow::ensure!(crit.len() >= 3, "fewer than 3 critical speeds: {crit:?}");
    let mut claims: Vec<Claim> = (0..3)
        .map(|k| {
            let error = percent_off(crit[k], FIG8_RPM[k]);
            Claim::new(
                &format!("F8.A{}", k + 1),
                "Sec. 3.1, Fig. 8",
                &format!("critical speed A{} excited by the inner rotor", k + 1),
                &format!("{} rpm", FIG8_RPM[k]),
            )
            .number("speed", "Ω1", crit[k], "rpm", 0)
            .number("error", "error", error, "%", 2)
            .verdict(
                Verdict::within(&[error], FIG8_LIMIT_PERCENT),
                "forward branch crossing the inner 1× line, κ = 1.6 (the paper does not state κ)",
            )
            .figures(&["fig08_campbell.png"])
        })
        .collect();
    let (mut rising, mut total) = (0usize, 0usize);
    for b in &campbell.branches {
        let (first, last) = match (b.points.first(), b.points.last()) {
            (Some(f), Some(l)) => (f.frequency_hz, l.frequency_hz),
            _ => continue,
        };
        total += 1;
        if (last > first) == (b.whirl == Whirl::Forward) {
            rising += 1;
        }
    }
    claims.push(
        Claim::new(
            "F8.whirl",
            "Sec. 3.1, Fig. 8",
            "forward whirl frequencies rise and backward whirl frequencies fall with speed",
            "all branches",
        )
        .number("agreeing", "branches that agree", rising as f64, "1", 0)
        .number("branches", "of", total as f64, "1", 0)
        .verdict(
            Verdict::holds(rising == total),
            "the 16 lowest branches, followed by MAC over 0–15 000 rpm",
        )
        .figures(&["fig08_campbell.png"]),
    );
    Ok((campbell, claims))
}

/// The model's damped modes below `below_hz` at Ω1 = 2400 rpm and `ratio`.
pub fn whirl_modes(ratio: f64, below_hz: f64) -> anyhow::Result<Vec<Mode>> {
    let reduced = ReducedSystem::new(&SystemMatrices::assemble(&drbc()?), DEFAULT_BASIS)?;
    let modes = reduced.modes_at(rad_per_s_from_rpm(2400.0), ratio, 12)?;
    Ok(modes
        .into_iter()
        .filter(|m| m.frequency_hz < below_hz)
        .collect())
}

/// Section 3.1: Table 2, Fig. 8 and the Campbell diagram.
pub fn section() -> anyhow::Result<super::Section> {
    let mut claims = table2()?;
    let (campbell, fig8_claims) = fig8()?;
    claims.extend(fig8_claims);
    Ok(super::Section {
        title: "3.1 Modal validation: Table 2 and Fig. 8".into(),
        notes: vec![
            "Natural frequencies of the default model at rest (undamped, full model); \
             Campbell diagram in the reduced basis of the modes up to 5 kHz, the 16 lowest \
             branches over 0–15 000 rpm at κ = 1.6, critical speeds where a forward branch \
             crosses the inner 1× line. The paper's ANSYS solid-model column of Table 2 is \
             not a claim about the beam model and is not compared."
                .into(),
        ],
        claims,
        figures: vec![(
            "fig08_campbell.png".into(),
            "Fig. 8: Campbell diagram, κ = 1.6, critical speeds marked (forward whirl on a 1× line)"
                .into(),
            super::Plot::Campbell(Box::new(campbell), "default DRBC model".into()),
        )],
    })
}
