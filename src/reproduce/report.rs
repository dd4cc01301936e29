//! The reproduction written out: `report.md` (the claims, rubsim's
//! numbers, the verdicts and the figures), `numbers.json` (every number
//! the report prints, at full precision, by key) and the PNG figures.
//! Every file is written atomically; every target is checked before the
//! first is written, so a bad target leaves the folder as it was.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;

use super::{Reproduction, Verdict};
use crate::atomic;

/// The report's file name.
pub const REPORT: &str = "report.md";
/// The numbers' file name.
pub const NUMBERS: &str = "numbers.json";

impl Reproduction {
    /// The summary counts the report opens with: claims, then verdicts.
    pub fn summary(&self) -> [(&'static str, usize); 5] {
        let claims: Vec<_> = self.sections.iter().flat_map(|s| &s.claims).collect();
        let count = |f: fn(&Verdict) -> bool| claims.iter().filter(|c| f(&c.verdict)).count();
        [
            ("summary.claims", claims.len()),
            ("summary.reproduced", count(|v| *v == Verdict::Reproduced)),
            (
                "summary.reproduced_within",
                count(|v| matches!(v, Verdict::ReproducedWithin { .. })),
            ),
            ("summary.in_part", count(|v| *v == Verdict::InPart)),
            ("summary.deviation", count(|v| *v == Verdict::Deviation)),
        ]
    }

    /// Every number the report prints, by key (sorted): the summary
    /// counts and every number of every claim.
    pub fn numbers(&self) -> BTreeMap<String, f64> {
        let summary = self.summary().map(|(k, n)| (k.to_string(), n as f64));
        (self.sections.iter().flat_map(|s| &s.claims))
            .flat_map(|c| &c.numbers)
            .map(|n| (n.key.clone(), n.value))
            .chain(summary)
            .collect()
    }

    /// `numbers.json`: the claims (id, source, verdict, their numbers with
    /// units) and the flat key → value map.
    pub fn numbers_json(&self) -> serde_json::Value {
        let claims: Vec<_> = (self.sections.iter().flat_map(|s| &s.claims))
            .map(|c| {
                json!({
                    "id": c.id,
                    "source": c.source,
                    "verdict": c.verdict.text(),
                    "reason": c.reason,
                    "numbers": c.numbers.iter().map(|n| json!({
                        "key": n.key, "value": n.value, "unit": n.unit,
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        json!({
            "paper": "Wang, Liu, Jiang, Behdinan, Mechanical Systems and Signal Processing 118 (2019) 61-77, Section 3",
            "claims": claims,
            "numbers": self.numbers(),
        })
    }

    /// `report.md`.
    pub fn markdown(&self) -> String {
        let mut md = String::new();
        let [claims, reproduced, within, in_part, deviation] = self.summary().map(|(_, n)| n);
        let _ = writeln!(
            md,
            "# Reproduction of Wang et al. (2019), Section 3\n\n\
             Wang, Liu, Jiang and Behdinan, *Casing vibration response prediction of \
             dual-rotor-blade-casing system with blade-casing rubbing*, Mechanical \
             Systems and Signal Processing 118 (2019) 61–77: every claim of its Section 3 \
             (Table 2, the critical speeds of Fig. 8, Figs. 9–17, Table 3) beside rubsim's \
             number or figure, with a verdict. Written by `rubsim reproduce --out \
             docs/reproduction` with the default model (`scenarios/models/drbc.toml`; its gap \
             choices and calibration: docs/model.md). Every number here is in `numbers.json` \
             at full precision; the run is deterministic.\n\n\
             Verdicts: **reproduced** (the claim holds as stated), **reproduced within X %** \
             (a value of the paper, matched to X %), **reproduced in part** (the reason says \
             what does not hold), **deviation** (it does not hold; the reason says why).\n\n\
             Summary: {} claims; {} reproduced, {} reproduced within a stated error, {} in \
             part, {} deviations.\n\n\
             Choices where the paper is silent: Fig. 8's speed ratio κ = 1.6 (its main case); \
             the five casing nodes of Fig. 12 (42, 44, 50, 60, 62: the casing's bearing and \
             mount nodes); the enlargements A and B of Figs. 11 and 15 (0–160 Hz, holding \
             every combination of Table 3, and 200–280 Hz around 240 Hz); the waveforms over \
             1.9–2.0 s of the run as the paper's figures show, the orbits over 1.5–2.0 s; the \
             whirl lines from runs started at rest (a run started on the steady orbit has \
             none); what counts as a line (a local maximum 6 dB above the median within \
             ±10 Hz, that floor held at least 200 dB below the spectrum's largest line, below \
             which only rounding residue lies); for Fig. 17, the inner rotor's Rayleigh \
             damping doubled (the paper gives no damping values; the default diverges at \
             kc = 2e8 N/m^1.5, reported as a deviation).\n",
            claims, reproduced, within, in_part, deviation
        );
        for s in &self.sections {
            let _ = writeln!(md, "## {}\n", s.title);
            for n in &s.notes {
                let _ = writeln!(md, "{n}\n");
            }
            let _ = writeln!(
                md,
                "| id | source | the paper's claim | paper | rubsim | verdict | why |\n\
                 | --- | --- | --- | --- | --- | --- | --- |"
            );
            for c in &s.claims {
                let numbers: Vec<String> = c.numbers.iter().map(|n| n.text()).collect();
                let figs: Vec<String> = (c.figures.iter())
                    .map(|f| format!("[{}]({f})", f.trim_end_matches(".png")))
                    .collect();
                let rubsim = if figs.is_empty() {
                    numbers.join("; ")
                } else {
                    format!("{} ({})", numbers.join("; "), figs.join(", "))
                };
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {} | {} | {} | {} |",
                    c.id,
                    c.source,
                    c.statement,
                    c.paper,
                    rubsim,
                    c.verdict.text(),
                    c.reason
                );
            }
            let _ = writeln!(md);
            for (file, caption, _) in &s.figures {
                let _ = writeln!(md, "![{caption}]({file})\n\n*{caption}.*\n");
            }
        }
        md
    }

    /// The names of every file [`write`](Reproduction::write) writes.
    pub fn files(&self) -> Vec<String> {
        let mut files = vec![REPORT.to_string(), NUMBERS.to_string()];
        files.extend(
            (self.sections.iter().flat_map(|s| &s.figures)).map(|(name, _, _)| name.clone()),
        );
        files
    }

    /// Writes the report, the numbers and the figures into `dir` (created
    /// if missing), each file atomically, after checking every target.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        for f in self.files() {
            atomic::check_target(&dir.join(f))?;
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("{}: cannot create: {e}", dir.display()))?;
        for (name, _, plot) in self.sections.iter().flat_map(|s| &s.figures) {
            plot.save(&dir.join(name))?;
        }
        let json = serde_json::to_string_pretty(&self.numbers_json())? + "\n";
        atomic::write_bytes(&dir.join(NUMBERS), json.as_bytes())?;
        atomic::write_bytes(&dir.join(REPORT), self.markdown().as_bytes())?;
        Ok(())
    }
}
