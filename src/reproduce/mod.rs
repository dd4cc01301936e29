//! `rubsim reproduce`: every case of Section 3 of Wang, Liu, Jiang and
//! Behdinan, *MSSP* 118 (2019) 61–77, run with the default model, and each
//! claim of the paper judged against rubsim's numbers.
//!
//! One module per part of the paper: [`modal`] (Sec. 3.1, Table 2 and
//! Fig. 8), [`speed_ratio`] (Sec. 3.2, Figs. 9–15 and Table 3),
//! [`eccentricity`] (Sec. 3.3, Fig. 16), [`stiffness`] (Sec. 3.4,
//! Fig. 17). [`run`] gathers them into a [`Reproduction`]: the claims with
//! their numbers and verdicts, and the figures; [`report`] writes it as
//! `report.md`, `numbers.json` and PNG files. Every number is
//! deterministic: the same build gives the same `numbers.json`.
//!
//! The modal part alone is cheap (about a second in release):
//!
//! ```
//! let claims = rubsim::reproduce::modal::table2().unwrap();
//! assert_eq!(claims[0].id, "T2.1");
//! // Table 2's first frequency, 48.6424 Hz, within 1 % after calibration.
//! assert!((claims[0].numbers[0].value / 48.6424 - 1.0).abs() < 0.01);
//! ```
//!
//! The whole reproduction simulates about 20 runs (tens of seconds):
//!
//! ```no_run
//! let r = rubsim::reproduce::run().unwrap();
//! r.write(std::path::Path::new("docs/reproduction")).unwrap();
//! ```

pub mod cases;
pub mod claim;
pub mod eccentricity;
pub mod figures;
pub mod measure;
pub mod modal;
pub mod report;
pub mod speed_ratio;
pub mod stiffness;

pub use claim::{Claim, Number, Verdict};
pub use figures::Plot;

/// One part of the paper's Section 3: its claims and figures.
pub struct Section {
    /// Heading (`3.1 Modal validation: Table 2 and Fig. 8`).
    pub title: String,
    /// What was run, and the choices where the paper is silent.
    pub notes: Vec<String>,
    /// The claims, in the paper's order.
    pub claims: Vec<Claim>,
    /// (file name, caption, figure).
    pub figures: Vec<(String, String, Plot)>,
}

/// The whole reproduction: the sections in the paper's order.
pub struct Reproduction {
    /// Sections 3.1–3.4.
    pub sections: Vec<Section>,
}

/// Runs every case of the paper's Section 3 (the runs of a section in
/// parallel; each run is deterministic, so the order does not matter).
pub fn run() -> anyhow::Result<Reproduction> {
    let (first, rest) = rayon::join(
        || -> anyhow::Result<Vec<Section>> {
            Ok(vec![modal::section()?, speed_ratio::section(1.6)?])
        },
        || -> anyhow::Result<Vec<Section>> {
            Ok(vec![
                speed_ratio::section(1.1)?,
                eccentricity::section()?,
                stiffness::section()?,
            ])
        },
    );
    let mut sections = first?;
    sections.extend(rest?);
    Ok(Reproduction { sections })
}
