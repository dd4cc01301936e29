//! Section 3.3 of the paper, the eccentricity of disk 4: e1 = 0.2, 0.25,
//! 0.3, 0.35, 0.4 mm at κ = 1.6, kc = 4e7 N/m^1.5 (Fig. 16): the 40 Hz
//! line and seven combination lines against e1.

use rayon::prelude::*;

use super::cases::{self, FIG10};
use super::claim::{Claim, Verdict, percent_off};
use super::figures::{self, Trace};
use super::measure::{Lines, db};
use super::{Plot, Section};

/// The paper's five eccentricities e1 (m).
pub const E1_M: [f64; 5] = [2.0e-4, 2.5e-4, 3.0e-4, 3.5e-4, 4.0e-4];
/// The combination lines Fig. 16 says grow with e1 (Hz).
pub const GROWING_HZ: [f64; 7] = [120.0, 128.0, 136.0, 144.0, 216.0, 224.0, 232.0];

const CASING: &str = "node44_y_acceleration";

/// How a series of line amplitudes moves with e1.
fn trend_verdict(a: &[f64]) -> (Verdict, &'static str) {
    let rising = a.windows(2).all(|w| w[1] > w[0]);
    let (first, last) = (a[0], a[a.len() - 1]);
    if rising {
        (Verdict::Reproduced, "grows at every step of e1")
    } else if last > first {
        (
            Verdict::InPart,
            "larger at 0.4 mm than at 0.2 mm, but not at every step",
        )
    } else {
        (Verdict::Deviation, "does not grow from 0.2 to 0.4 mm")
    }
}

/// Section 3.3: the five runs, the claims and the trend figure.
pub fn section() -> anyhow::Result<Section> {
    let scenarios = E1_M
        .iter()
        .map(|&e1| {
            cases::scenario(FIG10, |f| {
                f.name = format!("paper_fig16_e1_{:.2}mm", e1 * 1e3);
                f.unbalance[0].eccentricity = e1;
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let runs = scenarios
        .par_iter()
        .map(cases::run_ok)
        .collect::<anyhow::Result<Vec<_>>>()?;
    let lines = runs
        .iter()
        .map(|r| Lines::of(r, CASING))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let mut claims = Vec::new();
    let mut series = Vec::new();
    for (k, f) in std::iter::once(40.0).chain(GROWING_HZ).enumerate() {
        let amps = lines
            .iter()
            .map(|l| l.amplitude(f))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let (verdict, reason) = trend_verdict(&amps);
        let (id, statement) = if k == 0 {
            (
                "F16.40".to_string(),
                "the amplitude of the inner rotor's rotating frequency (40 Hz) grows with e1"
                    .to_string(),
            )
        } else {
            (
                format!("F16.{f}"),
                format!("the combination line at {f} Hz grows with e1"),
            )
        };
        let mut claim = Claim::new(&id, "Sec. 3.3, Fig. 16", &statement, "grows");
        for (e1, a) in E1_M.iter().zip(&amps) {
            claim = claim.number(
                &format!("e1_{:.2}mm", e1 * 1e3),
                &format!("{:.2} mm:", e1 * 1e3),
                *a,
                "m/s²",
                4,
            );
        }
        let growth = percent_off(amps[amps.len() - 1], amps[0]);
        claims.push(
            claim
                .number("growth", "0.2 → 0.4 mm:", growth, "%", 1)
                .verdict(verdict, reason)
                .figures(&["fig16_trend.png"]),
        );
        series.push((
            format!("{f} Hz"),
            E1_M.iter()
                .zip(&amps)
                .map(|(e, a)| (e * 1e3, db(*a)))
                .collect(),
        ));
    }
    let traces: Vec<Trace> = [0, 2, 4]
        .iter()
        .map(|&k| Trace {
            response: &runs[k],
            channel: CASING,
            label: format!("e1 = {:.1} mm", E1_M[k] * 1e3),
            settle_s: scenarios[k].integration.settle,
        })
        .collect();
    let figures: Vec<(String, String, Plot)> = vec![
        (
            "fig16_trend.png".into(),
            "Fig. 16: node 44 line amplitudes against e1 (κ = 1.6, kc = 4e7 N/m^1.5)".into(),
            figures::trend(
                "Fig. 16: node 44 y acceleration lines against e1",
                ("eccentricity e1 (mm)", "line amplitude (dB re 1 m/s²)"),
                (false, false),
                series,
            ),
        ),
        (
            "fig16_spectra.png".into(),
            "Fig. 16: node 44 spectra for e1 = 0.2, 0.3, 0.4 mm, 100–250 Hz".into(),
            figures::spectra(
                "Fig. 16: node 44 y acceleration",
                &traces,
                &[("100–250 Hz", (100.0, 250.0))],
            )?,
        ),
    ];
    Ok(Section {
        title: "3.3 Eccentricity of disk 4: Fig. 16".into(),
        notes: vec![
            "Runs: the κ = 1.6 rub case (`scenarios/paper_fig10_rub_k1.6.toml`) with e1 = 0.2, \
             0.25, 0.3, 0.35, 0.4 mm; amplitudes are the window-corrected line amplitudes of \
             node 44's y acceleration over the 4 s record."
                .into(),
        ],
        claims,
        figures,
    })
}
