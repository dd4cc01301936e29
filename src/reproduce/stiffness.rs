//! Section 3.4 of the paper, the rubbing stiffness: kc = 5e6, 2e7, 2e8
//! N/m^1.5 at e1 = 0.1 mm, κ = 1.6, μ = 0.3 (Fig. 17). With the default
//! damping (ζ = 1 % at 40 Hz and 1 kHz) kc = 2e8 drives a friction-induced
//! whirl that grows without bound; with the inner rotor's Rayleigh damping
//! doubled (the repository's documented calibration) all three complete.
//! Both sweeps are run and reported.

use rayon::prelude::*;

use crate::sim::Response;

use super::cases::{self, FIG17, INNER_DAMPING_SCALE, Outcome};
use super::claim::{Claim, Verdict};
use super::figures::{self, FULL_HZ, Trace, ZOOM_B_HZ};
use super::measure::{self, Lines};
use super::{Plot, Section};

const CASING: &str = "node44_y_acceleration";
const ROTOR: &str = "node4_y_acceleration";
/// Lines counted as "frequency components" are present (6 dB above the
/// floor) and at least this amplitude (m/s²), 0–1200 Hz.
pub const COMPONENT_MIN: f64 = 0.01;

/// kc (N/m^1.5) of a sweep label.
fn kc(label: &str) -> f64 {
    label.parse().unwrap_or(f64::NAN)
}

/// Section 3.4: both sweeps, the claims and the figures.
pub fn section() -> anyhow::Result<Section> {
    let mut scenarios = Vec::new();
    for calibrated in [false, true] {
        for (label, text) in FIG17 {
            let mut s = cases::scenario(text, |f| f.outputs = cases::rotor_and_casing())?;
            if calibrated {
                cases::scale_damping(&mut s, "inner_rotor", INNER_DAMPING_SCALE)?;
            }
            scenarios.push((calibrated, label, s));
        }
    }
    let outcomes = scenarios
        .par_iter()
        .map(|(_, _, s)| cases::run(s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let settle = scenarios[0].2.integration.settle;
    let labels: Vec<&str> = FIG17.iter().map(|(l, _)| *l).collect();
    let (default, calibrated) = outcomes.split_at(3);
    let done: Vec<&Response> = calibrated
        .iter()
        .map(|o| match o {
            Outcome::Done(r) => Ok(r.as_ref()),
            Outcome::BlowUp(t) => Err(anyhow::anyhow!(
                "Fig. 17 with the inner rotor's damping × {INNER_DAMPING_SCALE}: blow-up at t = {t} s"
            )),
        })
        .collect::<anyhow::Result<_>>()?;
    let rms = |r: &Response, c: &str| measure::time_features(r, c).map(|f| f.rms);
    // A kc's RMS of node 4 and node 44 (m/s²) on a claim.
    let with_rms = |claim: Claim, label: &str, a4: f64, a44: f64| {
        claim
            .number(
                &format!("rms_node4_{label}"),
                &format!("kc = {label}: RMS node 4"),
                a4,
                "m/s²",
                2,
            )
            .number(&format!("rms_node44_{label}"), "node 44", a44, "m/s²", 2)
    };

    // Default damping: the RMS of the runs that complete, the blow-up time.
    let mut claim = Claim::new(
        "F17.amplitudes_default",
        "Sec. 3.4, Fig. 17",
        "the amplitudes of the inner rotor and the casing grow with kc (default damping)",
        "grow with kc",
    );
    let mut blow_up = None;
    let mut default_rms = Vec::new();
    for (label, o) in labels.iter().zip(default) {
        match o {
            Outcome::Done(r) => {
                let (a4, a44) = (rms(r, ROTOR)?, rms(r, CASING)?);
                default_rms.push((kc(label), a4, a44));
                claim = with_rms(claim, label, a4, a44);
            }
            Outcome::BlowUp(t) => {
                blow_up.get_or_insert(*label);
                claim = claim.number(
                    &format!("blow_up_{label}"),
                    &format!("kc = {label}: blow-up at t ="),
                    *t,
                    "s",
                    3,
                );
            }
        }
    }
    let default_claim = match blow_up {
        Some(label) => claim.verdict(
            Verdict::Deviation,
            format!(
                "kc = {label} with μ = 0.3 drives a friction-induced whirl that grows without \
                 bound (t from the start of the recording, after 1 s of settling); the paper \
                 gives no damping values, and numerical damping does not remove it \
                 (generalised-α with ρ∞ = 0 diverges too: docs/simulation.md)"
            ),
        ),
        None => claim.verdict(Verdict::holds(true), ""),
    }
    .figures(&["fig17_trend.png"]);

    // Calibrated damping: all three.
    let mut claim = Claim::new(
        "F17.amplitudes_calibrated",
        "Sec. 3.4, Fig. 17",
        "the amplitudes of the inner rotor and the casing grow with kc (inner rotor's damping × 2)",
        "grow with kc",
    );
    let mut cal = Vec::new();
    for (label, r) in labels.iter().zip(&done) {
        let (a4, a44) = (rms(r, ROTOR)?, rms(r, CASING)?);
        let force = r.events.iter().map(|e| e.peak_force_n).fold(0.0, f64::max);
        cal.push((kc(label), a4, a44));
        claim = with_rms(claim, label, a4, a44).number(
            &format!("peak_force_{label}"),
            "peak rub force",
            force,
            "N",
            0,
        );
    }
    let grows = cal.windows(2).all(|w| w[1].1 > w[0].1 && w[1].2 > w[0].2);
    let calibrated_claim = claim
        .verdict(
            Verdict::holds(grows),
            "with the inner rotor's Rayleigh damping doubled (`damping_scale = 2.0`), the \
             friction-driven whirl at kc = 2e8 is damped and the sweep completes",
        )
        .figures(&["fig17_trend.png", "fig17c_waveforms.png"]);

    // Impulses, node 44's change, the 240 Hz line, more components.
    let crest = |r: &Response, c: &str| measure::time_features(r, c).map(|f| f.crest_factor);
    let mut impulses = Claim::new(
        "F17.impulses_node4",
        "Sec. 3.4, Fig. 17",
        "with kc the periodic impulses of node 4's waveform grow more prominent; at small kc it \
         tends to the smooth healthy curve",
        "impulses grow with kc",
    );
    let mut casing = Claim::new(
        "F17.node44_changes_little",
        "Sec. 3.4, Fig. 17",
        "node 44's waveform changes less with kc than node 4's, with periodic impulses",
        "node 44 changes a little",
    );
    let mut line240 = Claim::new(
        "F17.impact_line",
        "Sec. 3.4, Fig. 17",
        "the impact frequency 240 Hz is clearly present at every kc",
        "240 Hz at every kc",
    );
    let mut components = Claim::new(
        "F17.more_components",
        "Sec. 3.4, Fig. 17",
        "more frequency components are excited as kc grows",
        "more components",
    );
    let (mut c4, mut c44, mut counts, mut all240) = (Vec::new(), Vec::new(), Vec::new(), true);
    for (label, r) in labels.iter().zip(&done) {
        let (k4, k44) = (crest(r, ROTOR)?, crest(r, CASING)?);
        c4.push(k4);
        c44.push(k44);
        impulses = impulses.number(
            &format!("crest_{label}"),
            &format!("kc = {label}: crest factor"),
            k4,
            "1",
            2,
        );
        casing = casing.number(
            &format!("crest_{label}"),
            &format!("kc = {label}: crest factor"),
            k44,
            "1",
            2,
        );
        let lines = Lines::of(r, CASING)?;
        let present = lines.present(240.0)?;
        all240 &= present;
        line240 = line240
            .number(
                &format!("amplitude_{label}"),
                &format!("kc = {label}: 240 Hz"),
                measure::db(lines.amplitude(240.0)?),
                "dB re 1 m/s²",
                1,
            )
            .number(
                &format!("above_floor_{label}"),
                "above floor",
                lines.above_floor_db(240.0)?,
                "dB",
                1,
            );
        let n = lines.count_present(0.5, FULL_HZ.1, COMPONENT_MIN)?;
        counts.push(n);
        components = components.number(
            &format!("count_{label}"),
            &format!("kc = {label}:"),
            n as f64,
            "1",
            0,
        );
    }
    let rising = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
    let change = |v: &[f64]| v[v.len() - 1] / v[0] - 1.0;
    let impulses = impulses
        .verdict(
            Verdict::holds(rising(&c4)),
            "crest factor (peak/RMS) of node 4's y acceleration, inner rotor's damping × 2",
        )
        .figures(&[
            "fig17a_waveforms.png",
            "fig17b_waveforms.png",
            "fig17c_waveforms.png",
        ]);
    let casing = casing
        .number(
            "change_node4",
            "crest change 5e6 → 2e8 node 4",
            100.0 * change(&c4),
            "%",
            1,
        )
        .number("change_node44", "node 44", 100.0 * change(&c44), "%", 1)
        .verdict(
            Verdict::holds(change(&c44).abs() < change(&c4).abs()),
            "relative change of the crest factor from kc = 5e6 to 2e8",
        )
        .figures(&["fig17a_waveforms.png", "fig17c_waveforms.png"]);
    let line240 = line240
        .verdict(Verdict::holds(all240), "node 44, inner rotor's damping × 2")
        .figures(&["fig17_spectra.png"]);
    let components = components
        .verdict(
            Verdict::holds(counts.windows(2).all(|w| w[1] > w[0])),
            "lines of node 44 in 0.5–1200 Hz present and ≥ 0.01 m/s², inner rotor's damping × 2",
        )
        .figures(&["fig17_spectra.png"]);

    let figures = figures_of(&labels, &done, settle, &default_rms, &cal)?;
    Ok(Section {
        title: "3.4 Rubbing stiffness: Fig. 17".into(),
        notes: vec![
            "Runs: `scenarios/paper_fig17_kc_{5e6,2e7,2e8}.toml` (e1 = 0.1 mm, κ = 1.6, μ = 0.3; \
             1 s settling, 4 s recorded), once with the default damping and once with the \
             inner rotor's Rayleigh damping doubled (`damping_scale = 2.0` on its \
             `[[components]]` entry; casing and outer rotor unchanged). The paper gives no \
             damping values; with the default, kc = 2e8 is not computable. The claims on the \
             waveforms and spectra use the calibrated sweep."
                .into(),
        ],
        claims: vec![
            default_claim,
            calibrated_claim,
            impulses,
            casing,
            line240,
            components,
        ],
        figures,
    })
}

/// Waveforms, spectra and the RMS trend of both sweeps.
fn figures_of(
    labels: &[&str],
    done: &[&Response],
    settle: f64,
    default_rms: &[(f64, f64, f64)],
    cal: &[(f64, f64, f64)],
) -> anyhow::Result<Vec<(String, String, Plot)>> {
    let traces = |channel: &'static str| -> Vec<Trace> {
        labels
            .iter()
            .zip(done)
            .map(|(label, r)| Trace {
                response: r,
                channel,
                label: format!("kc = {label} N/m^1.5"),
                settle_s: settle,
            })
            .collect()
    };
    let mn = |v: &[(f64, f64, f64)], pick: fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
        v.iter().map(|p| (p.0 * 1e-6, pick(p))).collect()
    };
    let mut figures = Vec::new();
    for ((label, r), panel) in labels.iter().zip(done).zip(["a", "b", "c"]) {
        let traces: Vec<Trace> = [(ROTOR, "node 4"), (CASING, "node 44")]
            .iter()
            .map(|(channel, node)| Trace {
                response: r,
                channel,
                label: node.to_string(),
                settle_s: settle,
            })
            .collect();
        figures.push((
            format!("fig17{panel}_waveforms.png"),
            format!(
                "Fig. 17({panel}): kc = {label} N/m^1.5, y acceleration of node 4 and node 44, \
                 1.9–2.0 s (inner rotor's damping × 2)"
            ),
            figures::waveforms(
                &format!("Fig. 17({panel}): kc = {label} N/m^1.5, inner rotor's damping × 2"),
                &traces,
            )?,
        ));
    }
    figures.extend([
        (
            "fig17_spectra.png".into(),
            "Fig. 17: node 44 spectra for the three kc (inner rotor's damping × 2)".into(),
            figures::spectra(
                "Fig. 17: node 44, inner rotor's damping × 2",
                &traces(CASING),
                &[("0–1200 Hz", FULL_HZ), ("200–280 Hz", ZOOM_B_HZ)],
            )?,
        ),
        (
            "fig17_trend.png".into(),
            "Fig. 17: RMS of the y accelerations against kc, both dampings (the default's \
             kc = 2e8 blows up)"
                .into(),
            figures::trend(
                "Fig. 17: RMS against rubbing stiffness",
                (
                    "rubbing stiffness kc (MN/m^1.5)",
                    "RMS y acceleration (m/s²)",
                ),
                (true, true),
                vec![
                    ("node 4, inner damping × 2".into(), mn(cal, |p| p.1)),
                    ("node 44, inner damping × 2".into(), mn(cal, |p| p.2)),
                    ("node 4, default damping".into(), mn(default_rms, |p| p.1)),
                    ("node 44, default damping".into(), mn(default_rms, |p| p.2)),
                ],
            ),
        ),
    ]);
    Ok(figures)
}
