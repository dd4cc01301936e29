//! Section 3.2 of the paper, the effect of the speed ratio: κ = 1.6
//! (Figs. 9–12) and κ = 1.1 (Figs. 13–15, Table 3), each healthy and with
//! the rub (Ω1 = 2400 rpm, kc = 4e7 N/m^1.5, e1 = 0.2 mm), started on the
//! steady orbit as the repository's scenarios are, and again from rest so
//! that the lightly damped modes ring down at their whirl frequencies.

use rayon::prelude::*;

use crate::modal::Mode;
use crate::sim::Response;
use crate::sim::scenario::{Direction, ProbeSpec, Quantity};

use super::cases::{self, FIG09, FIG10, FIG12_NODES, FIG13, FIG14};
use super::claim::{Claim, Verdict, percent_off};
use super::figures::{self, FULL_HZ, Trace, ZOOM_A_HZ, ZOOM_B_HZ};
use super::measure::{self, Lines, PRESENT_DB, db};
use super::{Plot, Section, modal};

/// Inner-spool frequency f1 of every response case (Hz): 2400 rpm.
pub const F1_HZ: f64 = 40.0;
/// Blades N: the impact frequency is N·f1 = 240 Hz.
pub const BLADES: f64 = 6.0;
/// Recorded duration of the runs started from rest (s), from t = 0: the
/// whirl lines (ζ ≈ 0.8 %, decay time ≈ 0.4 s) are gone after ~2 s.
pub const FROM_REST_S: f64 = 2.0;
/// Orbit content above this frequency (Hz) counts as roughness: above
/// every rotor line and combination below 150 Hz.
pub const ROUGHNESS_HZ: f64 = 150.0;
/// A beat is present when the per-revolution peaks vary by more than this
/// depth (1).
pub const BEAT_DEPTH: f64 = 0.1;
/// A whirl line matches the paper's within this relative distance (%).
pub const WHIRL_LIMIT_PERCENT: f64 = 5.0;

const CASING: &str = "node44_y_acceleration";
const ROTOR: &str = "node4_y_acceleration";

/// The four runs of one speed ratio.
struct Runs {
    ratio: f64,
    settle_s: f64,
    healthy: Response,
    rub: Response,
    healthy_rest: Response,
    rub_rest: Response,
}

/// The y accelerations of Fig. 12's casing nodes besides node 44.
fn fig12_probes() -> Vec<ProbeSpec> {
    (FIG12_NODES.iter().filter(|&&n| n != 44))
        .map(|&node| ProbeSpec {
            node,
            direction: Direction::Y,
            quantity: Quantity::Acceleration,
        })
        .collect()
}

fn runs(ratio: f64) -> anyhow::Result<Runs> {
    let (healthy, rub) = if ratio == 1.6 {
        (FIG09, FIG10)
    } else {
        (FIG13, FIG14)
    };
    let probes = cases::rotor_and_casing();
    let with_probes = |extra: Vec<ProbeSpec>| {
        let mut p = probes.clone();
        p.extend(extra);
        p
    };
    let scenarios = [
        cases::scenario(healthy, |f| f.outputs = probes.clone())?,
        cases::scenario(rub, |f| f.outputs = with_probes(fig12_probes()))?,
        cases::scenario(healthy, |f| {
            f.outputs = probes.clone();
            cases::from_rest(f, FROM_REST_S);
        })?,
        cases::scenario(rub, |f| {
            f.outputs = probes.clone();
            cases::from_rest(f, FROM_REST_S);
        })?,
    ];
    let settle_s = scenarios[0].integration.settle;
    let out: Vec<Response> = scenarios
        .par_iter()
        .map(cases::run_ok)
        .collect::<anyhow::Result<_>>()?;
    let [healthy, rub, healthy_rest, rub_rest]: [Response; 4] = out
        .try_into()
        .map_err(|_| anyhow::anyhow!("four runs expected"))?;
    Ok(Runs {
        ratio,
        settle_s,
        healthy,
        rub,
        healthy_rest,
        rub_rest,
    })
}

/// The paper's figure numbers for one speed ratio.
struct Figs {
    healthy: &'static str,
    rub: &'static str,
    zoom: &'static str,
}

impl Figs {
    fn of(ratio: f64) -> Figs {
        if ratio == 1.6 {
            Figs {
                healthy: "9",
                rub: "10",
                zoom: "11",
            }
        } else {
            Figs {
                healthy: "13",
                rub: "14",
                zoom: "15",
            }
        }
    }
}

/// Section 3.2 for one speed ratio (1.6 or 1.1).
pub fn section(ratio: f64) -> anyhow::Result<Section> {
    let r = runs(ratio)?;
    let figs = Figs::of(ratio);
    let modes = modal::whirl_modes(ratio, 140.0)?;
    let mut claims = Vec::new();
    claims.extend(amplitude_claims(&r, &figs)?);
    claims.extend(spectrum_claims(&r, &figs, &modes)?);
    if ratio == 1.6 {
        claims.extend(fig12_claims(&r)?);
    }
    let f2 = ratio * F1_HZ;
    Ok(Section {
        title: format!(
            "3.2 Speed ratio κ = {ratio} (f1 = {F1_HZ} Hz, f2 = {f2} Hz): Figs. {}–{}{}",
            figs.healthy,
            if ratio == 1.6 { "12" } else { figs.zoom },
            if ratio == 1.6 { "" } else { " and Table 3" }
        ),
        notes: vec![
            format!(
                "Runs: healthy and rub (`scenarios/paper_fig{:0>2}_*.toml`, `paper_fig{}_*.toml`): \
                 1 s of settling on the steady orbit, 4 s recorded at 25.6 kHz (0.25 Hz bins, \
                 Hann window); the same two started from rest and recorded from t = 0 for 2 s \
                 (0.5 Hz bins) for the whirl lines. Spectra are of the y acceleration (the \
                 radial direction at the dent, θ0 = 90°) of the casing node 44 unless a claim \
                 names node 4.",
                figs.healthy, figs.rub
            ),
            format!(
                "A line is present when it is a local maximum within one bin and stands at \
                 least {PRESENT_DB} dB above the median amplitude within ±10 Hz (its local floor)."
            ),
        ],
        claims,
        figures: section_figures(&r, &figs)?,
    })
}

/// Claims on the waveforms and orbits.
fn amplitude_claims(r: &Runs, figs: &Figs) -> anyhow::Result<Vec<Claim>> {
    let tf = measure::time_features;
    let (h4, h44) = (tf(&r.healthy, ROTOR)?, tf(&r.healthy, CASING)?);
    let (r4, r44) = (tf(&r.rub, ROTOR)?, tf(&r.rub, CASING)?);
    let (h, b) = (figs.healthy, figs.rub);
    let mut claims = Vec::new();
    if r.ratio == 1.6 {
        claims.push(
            Claim::new(
                &format!("F{h}.rotor_above_casing"),
                &format!("Sec. 3.2, Fig. {h}(a, b)"),
                "healthy: node 4's amplitude exceeds node 44's",
                "node 4 > node 44",
            )
            .number("rms_node4", "RMS node 4", h4.rms, "m/s²", 3)
            .number("rms_node44", "RMS node 44", h44.rms, "m/s²", 3)
            .verdict(
                Verdict::holds(h4.rms > h44.rms),
                "y acceleration RMS over the 4 s record",
            )
            .figures(&[
                &format!("fig{h:0>2}_waveform_node4.png"),
                &format!("fig{h:0>2}_waveform_node44.png"),
            ]),
        );
        let (ratio_h, ratio_r) = (h4.rms / h44.rms, r4.rms / r44.rms);
        claims.push(
            Claim::new(
                &format!("F{b}.difference_narrows"),
                &format!("Sec. 3.2, Fig. {b}(a, b)"),
                "rubbing narrows the difference between node 4's and node 44's amplitudes",
                "ratio node 4 / node 44 falls",
            )
            .number("ratio_healthy", "RMS ratio healthy", ratio_h, "1", 3)
            .number("ratio_rub", "rub", ratio_r, "1", 3)
            .verdict(
                Verdict::holds(ratio_r < ratio_h),
                if ratio_r < 1.0 {
                    "with the rub the casing's impulses exceed the rotor's: the ratio falls below 1"
                } else {
                    "y acceleration RMS ratio"
                },
            )
            .figures(&[
                &format!("fig{b:0>2}_waveform_node4.png"),
                &format!("fig{b:0>2}_waveform_node44.png"),
            ]),
        );
    }
    let grows = r4.rms > h4.rms && r44.rms > h44.rms && r44.crest_factor > h44.crest_factor;
    claims.push(
        Claim::new(
            &format!("F{b}.impulses"),
            &format!("Sec. 3.2, Fig. {b}(a, b)"),
            "rubbing: periodic impulses in the waveforms, the amplitudes obviously increase",
            "amplitudes increase, impulses",
        )
        .number(
            "rms_gain_node4",
            "RMS rub/healthy node 4",
            r4.rms / h4.rms,
            "1",
            2,
        )
        .number("rms_gain_node44", "node 44", r44.rms / h44.rms, "1", 1)
        .number(
            "crest_healthy_node44",
            "crest factor node 44 healthy",
            h44.crest_factor,
            "1",
            2,
        )
        .number("crest_rub_node44", "rub", r44.crest_factor, "1", 2)
        .verdict(Verdict::holds(grows), "y acceleration over the 4 s record")
        .figures(&[
            &format!("fig{b:0>2}_waveform_node4.png"),
            &format!("fig{b:0>2}_waveform_node44.png"),
        ]),
    );
    let rough = |resp: &Response| {
        measure::orbit_roughness(
            resp,
            "node4_x_displacement",
            "node4_y_displacement",
            ROUGHNESS_HZ,
        )
    };
    let (rh, rr) = (rough(&r.healthy)?, rough(&r.rub)?);
    claims.push(
        Claim::new(
            &format!("F{b}.orbit"),
            &format!("Sec. 3.2, Figs. {h}(c), {b}(c)"),
            "node 4's orbit is smoother under normal condition than with the rub",
            "smoother healthy",
        )
        .number(
            "roughness_healthy",
            "orbit RMS share above 150 Hz, healthy",
            100.0 * rh,
            "%",
            4,
        )
        .number("roughness_rub", "rub", 100.0 * rr, "%", 3)
        .verdict(
            Verdict::holds(rr > rh),
            "roughness: RMS share of node 4's x–y displacement above every rotor line",
        )
        .figures(&[
            &format!("fig{h:0>2}_orbit.png"),
            &format!("fig{b:0>2}_orbit.png"),
        ]),
    );
    if r.ratio != 1.6 {
        let period = 1.0 / F1_HZ;
        let (dh, dr) = (
            measure::beat_depth(&r.healthy, ROTOR, period)?,
            measure::beat_depth(&r.rub, ROTOR, period)?,
        );
        let (ch, cr) = (
            measure::beat_depth(&r.healthy, CASING, period)?,
            measure::beat_depth(&r.rub, CASING, period)?,
        );
        claims.push(
            Claim::new(
                &format!("F{h}.beat"),
                &format!("Sec. 3.2, Fig. {h}(a, b)"),
                "healthy: the waveforms of the inner rotor and the casing beat (f2 − f1 = 4 Hz)",
                "beat vibration",
            )
            .number("depth_node4", "beat depth node 4", dh, "1", 3)
            .number("depth_node44", "node 44", ch, "1", 3)
            .verdict(
                Verdict::holds(dh > BEAT_DEPTH && ch > BEAT_DEPTH),
                "depth (max − min)/(max + min) of the per-revolution peaks; a beat: > 0.1",
            )
            .figures(&[
                &format!("fig{h:0>2}_waveform_node4.png"),
                &format!("fig{h:0>2}_waveform_node44.png"),
            ]),
        );
        claims.push(
            Claim::new(
                &format!("F{b}.beat_weakens"),
                &format!("Sec. 3.2, Fig. {b}(a, b)"),
                "with the rub the periodic impacts dominate and the beat weakens",
                "beat weakened",
            )
            .number("depth_node4", "beat depth node 4", dr, "1", 3)
            .number("depth_node44", "node 44", cr, "1", 3)
            .verdict(
                Verdict::holds(dr < dh && cr < ch),
                "same measure as the healthy beat",
            )
            .figures(&[
                &format!("fig{b:0>2}_waveform_node4.png"),
                &format!("fig{b:0>2}_waveform_node44.png"),
            ]),
        );
    }
    Ok(claims)
}

/// A claim that the line at `f` (Hz) is present in `lines`.
fn line_claim(id: &str, source: &str, name: &str, f: f64, lines: &Lines) -> anyhow::Result<Claim> {
    let above = lines.above_floor_db(f)?;
    let present = lines.present(f)?;
    Ok(Claim::new(
        id,
        source,
        &format!("line at {f} Hz ({name})"),
        &format!("{f} Hz"),
    )
    .number(
        "amplitude",
        "amplitude",
        db(lines.amplitude(f)?),
        "dB re 1 m/s²",
        1,
    )
    .number("above_floor", "above floor", above, "dB", 1)
    .verdict(
        Verdict::holds(present),
        if present {
            ""
        } else {
            "not a line: no local maximum standing above the floor"
        },
    ))
}

/// The whirl line nearest the paper's `paper_hz` in a run started from
/// rest: the model's nearest damped mode below 140 Hz, its line within
/// ±1 Hz (less where a rotor line is nearer) and how far it stands above
/// the floor.
fn whirl_claim(
    id: &str,
    source: &str,
    paper_hz: f64,
    run: &Response,
    modes: &[Mode],
    rotor_lines: &[f64],
) -> anyhow::Result<Claim> {
    let mode = modes
        .iter()
        .min_by(|a, b| {
            (a.frequency_hz - paper_hz)
                .abs()
                .total_cmp(&(b.frequency_hz - paper_hz).abs())
        })
        .ok_or_else(|| anyhow::anyhow!("no mode below 140 Hz"))?;
    let f = mode.frequency_hz;
    let gap = rotor_lines
        .iter()
        .map(|l| (l - f).abs())
        .fold(f64::INFINITY, f64::min);
    let half = (gap - 0.5).clamp(0.25, 1.0);
    let lines = Lines::of(run, CASING)?;
    let band =
        crate::features::spectrum::FrequencyBand::centred("whirl", f, half, run.sample_rate_hz)?;
    let peak = lines.spectrum().peak(&band);
    let above = lines.above_floor_db(peak.frequency_hz)?;
    let error = percent_off(peak.frequency_hz, paper_hz);
    let present = above >= PRESENT_DB;
    let verdict = if present {
        Verdict::within(&[error], WHIRL_LIMIT_PERCENT)
    } else {
        Verdict::Deviation
    };
    let reason = match (present, verdict) {
        (false, _) => "no line above the floor near the model's nearest whirl mode".to_string(),
        (true, Verdict::Deviation) => {
            "the model's nearest whirl mode lies farther from the paper's line (the model is \
             calibrated to Table 2 at rest, not to the whirl frequencies at speed)"
                .to_string()
        }
        _ => "the ring-down of the model's nearest whirl mode, run started from rest (a run \
              started on the steady orbit has no whirl lines)"
            .to_string(),
    };
    Ok(Claim::new(
        id,
        source,
        &format!("a whirl line at about {paper_hz} Hz"),
        &format!("{paper_hz} Hz"),
    )
    .number("mode", "model's damped mode", f, "Hz", 2)
    .number("damping", "ζ", 100.0 * mode.damping_ratio, "%", 2)
    .number("line", "line at", peak.frequency_hz, "Hz", 2)
    .number("above_floor", "above floor", above, "dB", 1)
    .number("error", "from the paper's", error, "%", 1)
    .verdict(verdict, reason))
}

/// Claims on the spectra: rotor lines, impact lines, whirl lines,
/// combinations (Table 3) and sidebands.
fn spectrum_claims(r: &Runs, figs: &Figs, modes: &[Mode]) -> anyhow::Result<Vec<Claim>> {
    let (h, b, z) = (figs.healthy, figs.rub, figs.zoom);
    let f2 = r.ratio * F1_HZ;
    let healthy = Lines::of(&r.healthy, CASING)?;
    let rub = Lines::of(&r.rub, CASING)?;
    let mut claims = Vec::new();
    let (p1, p2) = (healthy.present(F1_HZ)?, healthy.present(f2)?);
    let healthy_lines = healthy.count_present(FULL_HZ.0 + 0.5, FULL_HZ.1, 1e-3)?;
    claims.push(
        Claim::new(
            &format!("F{h}.rotor_lines"),
            &format!("Sec. 3.2, Fig. {h}(d)"),
            &if r.ratio == 1.6 {
                "healthy: the rotating frequencies f1 and f2 are excited".to_string()
            } else {
                "healthy: only the rotating frequencies (40 and 44 Hz) and the whirl \
                 frequencies appear"
                    .to_string()
            },
            &format!("{F1_HZ} and {f2} Hz"),
        )
        .number("f1", "f1", db(healthy.amplitude(F1_HZ)?), "dB re 1 m/s²", 1)
        .number("f2", "f2", db(healthy.amplitude(f2)?), "dB re 1 m/s²", 1)
        .number(
            "lines",
            "lines ≥ 1e-3 m/s² in 0.5–1200 Hz",
            healthy_lines as f64,
            "1",
            0,
        )
        .verdict(
            Verdict::holds(p1 && p2),
            "steady-start run: the healthy model is linear, so only f1 and f2 (the whirl \
             lines need a start from rest, below)",
        )
        .figures(&[&format!("fig{h:0>2}_spectra.png")]),
    );
    // The impact line and its multiples.
    let impact = BLADES * F1_HZ;
    let lead_near = rub.strongest(150.0, 360.0)?;
    let lead_all = rub.strongest(150.0, FULL_HZ.1)?;
    let multiples = [2.0, 3.0, 4.0].map(|k| k * impact);
    let mut present = 0;
    for f in multiples {
        present += rub.present(f)? as usize;
    }
    let df = rub.spectrum().resolution_hz();
    let leads_near = (lead_near - impact).abs() <= df;
    let leads_all = (lead_all - impact).abs() <= df;
    let verdict = match (leads_near && present == 3, leads_all) {
        (true, true) => Verdict::Reproduced,
        (true, false) => Verdict::InPart,
        _ => Verdict::Deviation,
    };
    claims.push(
        Claim::new(
            &format!("F{b}.impact"),
            &format!("Sec. 3.2, Fig. {b}(d)"),
            "rubbing: the impact frequency N·f1 = 240 Hz and its multiples (480, 720, 960 Hz) \
             are prominent",
            "240 Hz and multiples",
        )
        .number(
            "line",
            "240 Hz",
            db(rub.amplitude(impact)?),
            "dB re 1 m/s²",
            1,
        )
        .number(
            "strongest_150_360",
            "strongest 150–360 Hz",
            lead_near,
            "Hz",
            2,
        )
        .number("multiples", "multiples present", present as f64, "1", 0)
        .number(
            "strongest_150_1200",
            "strongest 150–1200 Hz",
            lead_all,
            "Hz",
            2,
        )
        .number(
            "strongest_amplitude",
            "at",
            db(rub.amplitude(lead_all)?),
            "dB re 1 m/s²",
            1,
        )
        .verdict(
            verdict,
            if verdict == Verdict::InPart {
                "240 Hz leads its neighbourhood, but the strongest casing line is an N·f1 \
                 harmonic next to a lightly damped casing-on-mounts mode: the short contact \
                 pulses have harmonics flat to kHz, and the casing acceleration weights them by \
                 ω² (docs/model.md, engine mount 2: where mount 2 sits decides which harmonic)"
            } else {
                ""
            },
        )
        .figures(&[&format!("fig{b:0>2}_spectra.png")]),
    );
    // Whirl lines, from runs started at rest.
    let rotor_lines = [F1_HZ, f2, 2.0 * F1_HZ, F1_HZ + f2, 2.0 * f2, 3.0 * F1_HZ];
    let whirl = |id: &str, source: &str, paper: f64, run: &Response| {
        whirl_claim(id, source, paper, run, modes, &rotor_lines)
            .map(|c| c.figures(&[&format!("fig{h:0>2}_whirl_from_rest.png")]))
    };
    if r.ratio == 1.6 {
        let src = "Sec. 3.2, Fig. 9(d): the same components under both conditions";
        claims.push(whirl("F9.whirl_48", src, 48.0, &r.healthy_rest)?);
        claims.push(whirl("F9.whirl_113", src, 113.0, &r.healthy_rest)?);
        claims.push(whirl(
            "F11.whirl_48",
            "Sec. 3.2, Fig. 11(a)",
            48.0,
            &r.rub_rest,
        )?);
        claims.push(whirl(
            "F11.whirl_113",
            "Sec. 3.2, Fig. 11(a)",
            113.0,
            &r.rub_rest,
        )?);
        for (f, name) in [
            (80.0, "2f1"),
            (96.0, "1.5f2"),
            (112.0, "2f1 + f2/2"),
            (136.0, "5f1 − f2"),
        ] {
            claims.push(
                line_claim(
                    &format!("F11.comb_{f}"),
                    "Sec. 3.2, Fig. 11(a)",
                    name,
                    f,
                    &rub,
                )?
                .figures(&["fig11_enlargements.png"]),
            );
        }
    } else {
        claims.push(whirl(
            "F13.whirl_47.33",
            "Sec. 3.2, Fig. 13(d)",
            47.33,
            &r.healthy_rest,
        )?);
        claims.push(whirl(
            "F13.whirl_113",
            "Sec. 3.2, Fig. 13(d)",
            113.0,
            &r.healthy_rest,
        )?);
        claims.push(whirl(
            "F15.whirl_47.33",
            "Sec. 3.2, Fig. 15(a)",
            47.33,
            &r.rub_rest,
        )?);
        for (f, name) in TABLE3 {
            claims.push(
                line_claim(
                    &format!("T3.{f}"),
                    "Sec. 3.2, Table 3, Fig. 15(a)",
                    name,
                    f,
                    &rub,
                )?
                .figures(&["fig15_enlargements.png"]),
            );
        }
    }
    claims.push(sideband_claim(r.ratio, z, &rub)?);
    Ok(claims)
}

/// Table 3: the lines of Fig. 15(a) at κ = 1.1 and their combinations.
pub const TABLE3: [(f64, &str); 15] = [
    (40.0, "f1"),
    (44.0, "f2"),
    (84.0, "f1 + f2"),
    (88.0, "2f2"),
    (92.0, "3f2 − f1"),
    (104.0, "3/2 f1 + f2"),
    (108.0, "1/2 f1 + 2f2"),
    (112.0, "3f2 − 1/2 f1"),
    (116.0, "4f2 − 3/2 f1"),
    (120.0, "3f1"),
    (124.0, "2f1 + f2"),
    (128.0, "f1 + 2f2"),
    (132.0, "3f2"),
    (136.0, "4f2 − f1"),
    (148.0, "3/2 f1 + 2f2"),
];

/// The sideband family spaced 4 Hz around 240 Hz: 240 ± 4k Hz, k = 1…6,
/// the odd k (off the 8 Hz grid) and the even k counted apart.
fn sideband_claim(ratio: f64, zoom_fig: &str, rub: &Lines) -> anyhow::Result<Claim> {
    let impact = BLADES * F1_HZ;
    let (mut odd, mut even) = (Vec::new(), Vec::new());
    let (mut odd_present, mut even_present) = (0, 0);
    for k in 1..=6 {
        for sign in [-1.0, 1.0] {
            let f = impact + sign * 4.0 * k as f64;
            let (above, present) = (rub.above_floor_db(f)?, rub.present(f)?);
            if k % 2 == 1 {
                odd.push(above);
                odd_present += present as usize;
            } else {
                even.push(above);
                even_present += present as usize;
            }
        }
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (verdict, reason) = if odd_present == 6 && even_present == 6 {
        (
            Verdict::Reproduced,
            "all twelve 240 ± 4k Hz lines (k = 1…6) stand above the floor",
        )
    } else if even_present == 6 {
        (
            Verdict::Deviation,
            "lines on an 8 Hz grid only: the forcing (both unbalances, N blades past a fixed \
             dent) repeats every 1/gcd(f1, f2) = 1/8 s, so a steady response has no 4 Hz lines; \
             the paper's family needs a period-doubled response the model does not produce",
        )
    } else {
        (Verdict::Deviation, "the sideband family is incomplete")
    };
    let spacing = if ratio == 1.6 {
        "(f2 − f1)/N = 4 Hz"
    } else {
        "f2 − f1 = 4 Hz"
    };
    Ok(Claim::new(
        &format!("F{zoom_fig}.sidebands"),
        &format!("Sec. 3.2, Fig. {zoom_fig}(b)"),
        &format!("a sideband family spaced {spacing} around 240 Hz and its multiples"),
        "240 ± 4k Hz",
    )
    .number(
        "odd_present",
        "240 ± 4, 12, 20 Hz present",
        odd_present as f64,
        "1",
        0,
    )
    .number("odd_min", "of 6, weakest", min(&odd), "dB", 1)
    .number("odd_max", "strongest", max(&odd), "dB", 1)
    .number(
        "even_present",
        "240 ± 8, 16, 24 Hz present",
        even_present as f64,
        "1",
        0,
    )
    .number("even_min", "of 6, weakest", min(&even), "dB", 1)
    .verdict(verdict, reason)
    .figures(&[&format!("fig{zoom_fig}_enlargements.png")]))
}

/// Fig. 12: the casing nodes compared.
fn fig12_claims(r: &Runs) -> anyhow::Result<Vec<Claim>> {
    let mut biggest = Claim::new(
        "F12.node42_largest",
        "Sec. 3.2, Fig. 12",
        "among the casing nodes, node 42 (at bearing 1, joined to the inner rotor) shows the \
         largest impacts",
        "node 42",
    );
    let mut prominent = Claim::new(
        "F12.impact_everywhere",
        "Sec. 3.2, Fig. 12",
        "the impact frequency is the most prominent line at every casing node",
        "240 Hz at every node",
    );
    let (mut best, mut best_peak) = (0, 0.0);
    let (mut near, mut all) = (0, 0);
    for node in FIG12_NODES {
        let name = format!("node{node}_y_acceleration");
        let peak = measure::time_features(&r.rub, &name)?.peak;
        if peak > best_peak {
            (best, best_peak) = (node, peak);
        }
        biggest = biggest.number(
            &format!("peak_node{node}"),
            &format!("peak node {node}"),
            peak,
            "m/s²",
            0,
        );
        let lines = Lines::of(&r.rub, &name)?;
        let df = lines.spectrum().resolution_hz();
        let impact = BLADES * F1_HZ;
        let lead = lines.strongest(150.0, FULL_HZ.1)?;
        near += ((lines.strongest(150.0, 360.0)? - impact).abs() <= df) as usize;
        all += ((lead - impact).abs() <= df) as usize;
        prominent = prominent.number(
            &format!("strongest_node{node}"),
            &format!("node {node} strongest"),
            lead,
            "Hz",
            1,
        );
    }
    let biggest = biggest
        .number("largest", "largest at node", best as f64, "1", 0)
        .verdict(
            Verdict::holds(best == 42),
            if best == 42 {
                "peak of the y acceleration over 4 s at nodes 42, 44, 50, 60, 62 (the paper \
                 does not list its five nodes; these are the casing's bearing and mount nodes)"
                    .to_string()
            } else {
                format!(
                    "node {best} peaks higher; of the casing's bearing and mount nodes (42, 44, \
                     50, 60, 62: the paper does not list its five), 42 and 62 both carry an \
                     inner-rotor bearing (1 and 4)"
                )
            },
        )
        .figures(&["fig12_casing_nodes.png"]);
    let n = FIG12_NODES.len();
    let verdict = if all == n {
        Verdict::Reproduced
    } else if near == n {
        Verdict::InPart
    } else {
        Verdict::Deviation
    };
    let prominent = prominent
        .number(
            "leads_150_360",
            "nodes where 240 Hz leads 150–360 Hz",
            near as f64,
            "1",
            0,
        )
        .number("leads_150_1200", "leads 150–1200 Hz", all as f64, "1", 0)
        .verdict(
            verdict,
            if verdict == Verdict::Reproduced {
                ""
            } else {
                "240 Hz leads its neighbourhood at every node, but the harmonics near the \
                 casing's lightly damped modes are stronger"
            },
        )
        .figures(&["fig12_spectra.png"]);
    Ok(vec![biggest, prominent])
}

/// The figures of one speed ratio.
fn section_figures(r: &Runs, figs: &Figs) -> anyhow::Result<Vec<(String, String, Plot)>> {
    let (h, b, z) = (figs.healthy, figs.rub, figs.zoom);
    let k = r.ratio;
    fn trace<'a>(resp: &'a Response, channel: &'a str, label: &str, settle: f64) -> Trace<'a> {
        Trace {
            response: resp,
            channel,
            label: label.to_string(),
            settle_s: settle,
        }
    }
    let s = r.settle_s;
    fn pair(resp: &Response, s: f64) -> [Trace<'_>; 2] {
        [
            trace(resp, ROTOR, "node 4", s),
            trace(resp, CASING, "node 44", s),
        ]
    }
    let mut out = Vec::new();
    for (fig, resp, what) in [(h, &r.healthy, "healthy"), (b, &r.rub, "rub")] {
        let title = format!("Fig. {fig}: {what}, κ = {k}");
        for trace in pair(resp, s) {
            let node = trace.label.trim_start_matches("node ").to_string();
            out.push((
                format!("fig{fig:0>2}_waveform_node{node}.png"),
                format!("Fig. {fig}: {what} y acceleration of node {node}, 1.9–2.0 s"),
                figures::waveforms(&format!("{title}: node {node}"), &[trace])?,
            ));
        }
        out.push((
            format!("fig{fig:0>2}_orbit.png"),
            format!("Fig. {fig}(c): {what} orbits of node 4 and node 44, 1.5–2.0 s"),
            figures::orbits(
                &format!("{title}: orbits"),
                &[
                    (
                        trace(resp, "node4_x_displacement", "node 4", s),
                        "node4_y_displacement",
                    ),
                    (
                        trace(resp, "node44_x_displacement", "node 44", s),
                        "node44_y_displacement",
                    ),
                ],
            )?,
        ));
        out.push((
            format!("fig{fig:0>2}_spectra.png"),
            format!("Fig. {fig}(d): {what} spectra of node 4 and node 44, 0–1200 Hz"),
            figures::spectra(
                &format!("{title}: y acceleration"),
                &pair(resp, s),
                &[
                    ("0–1200 Hz", FULL_HZ),
                    ("enlargement A, 0–160 Hz", ZOOM_A_HZ),
                ],
            )?,
        ));
    }
    out.push((
        format!("fig{z}_enlargements.png"),
        format!("Fig. {z}: rub spectra, enlargements A (0–160 Hz) and B (200–280 Hz)"),
        figures::spectra(
            &format!("Fig. {z}: rub, κ = {k}"),
            &pair(&r.rub, s),
            &[("A, 0–160 Hz", ZOOM_A_HZ), ("B, 200–280 Hz", ZOOM_B_HZ)],
        )?,
    ));
    out.push((
        format!("fig{h:0>2}_whirl_from_rest.png"),
        format!(
            "Whirl lines: node 44 spectra of the runs started from rest (2 s from t = 0) against \
             the steady-start healthy run, κ = {k}"
        ),
        figures::spectra(
            &format!("κ = {k}: started from rest, node 44"),
            &[
                trace(&r.healthy_rest, CASING, "healthy from rest", 0.0),
                trace(&r.rub_rest, CASING, "rub from rest", 0.0),
                trace(&r.healthy, CASING, "healthy, steady start", s),
            ],
            &[("0–160 Hz", ZOOM_A_HZ)],
        )?,
    ));
    if k == 1.6 {
        let names: Vec<(usize, String)> = (FIG12_NODES.iter())
            .map(|n| (*n, format!("node{n}_y_acceleration")))
            .collect();
        let nodes: Vec<Trace> = names
            .iter()
            .map(|(n, channel)| Trace {
                response: &r.rub,
                channel,
                label: format!("node {n}"),
                settle_s: s,
            })
            .collect();
        out.push((
            "fig12_casing_nodes.png".into(),
            "Fig. 12: rub, y acceleration of five casing nodes, 1.9–2.0 s".into(),
            figures::waveforms("Fig. 12: rub, κ = 1.6, casing nodes", &nodes)?,
        ));
        out.push((
            "fig12_spectra.png".into(),
            "Fig. 12: rub, spectra of five casing nodes".into(),
            figures::spectra(
                "Fig. 12: rub, κ = 1.6, casing nodes",
                &nodes,
                &[("0–1200 Hz", FULL_HZ)],
            )?,
        ));
    }
    Ok(out)
}
