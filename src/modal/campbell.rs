//! Campbell diagram: whirl frequencies against inner-spool speed, with
//! branches followed from speed to speed by mode-shape correlation (MAC),
//! and critical speeds where a branch meets a spool's 1× line.

use faer::c64;
use serde::Serialize;

use super::ModalError;
use super::reduced::{Mode, ReducedSystem, mac};
use super::whirl::Whirl;
use crate::units::{hz_from_rpm, rad_per_s_from_rpm};

/// Extra modes solved beyond the tracked branches, so a branch that
/// crosses a higher one is still found among the candidates.
const SPARE_MODES: usize = 6;

/// At rest every whirl pair is degenerate and its eigenvectors arbitrary:
/// the first speed is solved this fraction of the range higher, which
/// splits each pair into a backward and a forward circular mode (and moves
/// the frequencies by ~1e-7) so that every branch starts well defined.
const START_OFFSET: f64 = 1e-6;

/// Secant refinements of each critical speed.
const CRITICAL_ITERATIONS: usize = 4;

/// One speed point of a branch.
#[derive(Debug, Clone, Serialize)]
pub struct BranchPoint {
    /// Inner-spool speed (rpm).
    pub speed_rpm: f64,
    /// Damped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Damping ratio (dimensionless).
    pub damping_ratio: f64,
    /// Whirl direction at this speed.
    pub whirl: Whirl,
}

/// A mode followed over the speed range.
#[derive(Debug, Clone, Serialize)]
pub struct Branch {
    /// Index by frequency at the first speed (0 = lowest).
    pub index: usize,
    /// Forward or backward, whichever most speeds show (mixed points, as
    /// at rest, do not count); mixed only if no point is either.
    pub whirl: Whirl,
    /// The branch at each speed.
    pub points: Vec<BranchPoint>,
}

/// Which 1× line a branch crosses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Excitation {
    /// The inner spool's 1× line, f = Ω1/2π.
    Inner1x,
    /// The outer spool's 1× line, f = κ Ω1/2π.
    Outer1x,
}

/// A speed where a branch frequency equals a spool's rotation frequency.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalSpeed {
    /// Inner-spool speed (rpm).
    pub speed_rpm: f64,
    /// Whirl frequency there (Hz).
    pub frequency_hz: f64,
    /// The crossing 1× line.
    pub excitation: Excitation,
    /// The branch crossing it.
    pub branch: usize,
    /// Its whirl direction.
    pub whirl: Whirl,
}

/// A whole Campbell diagram.
#[derive(Debug, Clone, Serialize)]
pub struct Campbell {
    /// Speed ratio κ = Ω2/Ω1 (dimensionless).
    pub ratio: f64,
    /// Inner-spool speeds (rpm).
    pub speeds_rpm: Vec<f64>,
    /// Tracked branches.
    pub branches: Vec<Branch>,
    /// Critical speeds, ascending.
    pub critical_speeds: Vec<CriticalSpeed>,
}

impl Campbell {
    /// Sweeps `speeds_rpm` at ratio κ and follows the `branches` lowest modes.
    pub fn compute(
        system: &ReducedSystem,
        speeds_rpm: &[f64],
        ratio: f64,
        branches: usize,
    ) -> Result<Campbell, ModalError> {
        let candidates = branches + SPARE_MODES;
        let mut tracked: Vec<Vec<Mode>> = Vec::with_capacity(speeds_rpm.len());
        let range = speeds_rpm.last().unwrap_or(&0.0) - speeds_rpm.first().unwrap_or(&0.0);
        for (k, &rpm) in speeds_rpm.iter().enumerate() {
            let solve_rpm = if k == 0 {
                rpm + START_OFFSET * range
            } else {
                rpm
            };
            let modes = system.modes_at(rad_per_s_from_rpm(solve_rpm), ratio, candidates)?;
            let wanted = tracked.last().map_or(branches, Vec::len);
            if modes.len() < wanted {
                return Err(ModalError::TooFewModes {
                    speed_rpm: rpm,
                    found: modes.len(),
                    branches: wanted,
                });
            }
            let next = match tracked.last() {
                None => modes.into_iter().take(branches).collect(),
                Some(previous) => follow(previous, modes),
            };
            tracked.push(next);
        }
        let branch_count = tracked.first().map_or(0, Vec::len);
        let branches: Vec<Branch> = (0..branch_count)
            .map(|b| {
                let points: Vec<BranchPoint> = speeds_rpm
                    .iter()
                    .zip(&tracked)
                    .map(|(&rpm, modes)| BranchPoint {
                        speed_rpm: rpm,
                        frequency_hz: modes[b].frequency_hz,
                        damping_ratio: modes[b].damping_ratio,
                        whirl: modes[b].whirl,
                    })
                    .collect();
                Branch {
                    index: b,
                    whirl: majority_whirl(&points),
                    points,
                }
            })
            .collect();
        let mut critical_speeds = Vec::new();
        for excitation in [Excitation::Inner1x, Excitation::Outer1x] {
            let order = match excitation {
                Excitation::Inner1x => 1.0,
                Excitation::Outer1x => ratio,
            };
            for branch in &branches {
                for k in 1..speeds_rpm.len() {
                    let gap = |i: usize| {
                        branch.points[i].frequency_hz - order * hz_from_rpm(speeds_rpm[i])
                    };
                    if gap(k - 1).signum() != gap(k).signum() {
                        let reference = &tracked[k - 1][branch.index].coords;
                        let (rpm, mode) = refine_crossing(
                            system,
                            ratio,
                            order,
                            (speeds_rpm[k - 1], gap(k - 1)),
                            (speeds_rpm[k], gap(k)),
                            reference,
                            candidates,
                        )?;
                        critical_speeds.push(CriticalSpeed {
                            speed_rpm: rpm,
                            frequency_hz: mode.frequency_hz,
                            excitation,
                            branch: branch.index,
                            whirl: mode.whirl,
                        });
                    }
                }
            }
        }
        critical_speeds.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
        Ok(Campbell {
            ratio,
            speeds_rpm: speeds_rpm.to_vec(),
            branches,
            critical_speeds,
        })
    }

    /// Forward-whirl critical speeds on the inner spool's 1× line (rpm):
    /// those the inner rotor's unbalance excites.
    pub fn inner_forward_critical_rpm(&self) -> Vec<f64> {
        self.critical_speeds
            .iter()
            .filter(|c| c.excitation == Excitation::Inner1x && c.whirl == Whirl::Forward)
            .map(|c| c.speed_rpm)
            .collect()
    }
}

/// Assigns each previous branch the candidate of highest MAC, greedily from
/// the best-correlated pair down, so no candidate serves two branches
/// (there are at least as many candidates as branches: checked by the
/// caller).
fn follow(previous: &[Mode], candidates: Vec<Mode>) -> Vec<Mode> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (b, p) in previous.iter().enumerate() {
        for (c, m) in candidates.iter().enumerate() {
            pairs.push((mac(&p.coords, &m.coords), b, c));
        }
    }
    pairs.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut chosen: Vec<Option<usize>> = vec![None; previous.len()];
    let mut used = vec![false; candidates.len()];
    for (_, b, c) in pairs {
        if chosen[b].is_none() && !used[c] {
            chosen[b] = Some(c);
            used[c] = true;
        }
    }
    let mut slots: Vec<Option<Mode>> = candidates.into_iter().map(Some).collect();
    chosen
        .into_iter()
        .map(|c| {
            slots[c.expect("more candidates than branches")]
                .take()
                .expect("each candidate once")
        })
        .collect()
}

/// Secant iterations on f_branch(Ω) − order·Ω/2π within a bracket,
/// following the branch by MAC against `reference` at each trial speed.
fn refine_crossing(
    system: &ReducedSystem,
    ratio: f64,
    order: f64,
    mut lo: (f64, f64),
    mut hi: (f64, f64),
    reference: &[c64],
    candidates: usize,
) -> Result<(f64, Mode), ModalError> {
    let mut best = None;
    for _ in 0..CRITICAL_ITERATIONS {
        let rpm = lo.0 - lo.1 * (hi.0 - lo.0) / (hi.1 - lo.1);
        let mode = system
            .modes_at(rad_per_s_from_rpm(rpm), ratio, candidates)?
            .into_iter()
            .max_by(|a, b| mac(reference, &a.coords).total_cmp(&mac(reference, &b.coords)))
            .ok_or(ModalError::TooFewModes {
                speed_rpm: rpm,
                found: 0,
                branches: 1,
            })?;
        let gap = mode.frequency_hz - order * hz_from_rpm(rpm);
        if gap.signum() == lo.1.signum() {
            lo = (rpm, gap);
        } else {
            hi = (rpm, gap);
        }
        best = Some((rpm, mode));
    }
    Ok(best.expect("CRITICAL_ITERATIONS ≥ 1"))
}

/// Forward or backward, whichever most points show.
fn majority_whirl(points: &[BranchPoint]) -> Whirl {
    let count = |w| points.iter().filter(|p| p.whirl == w).count();
    let (forward, backward) = (count(Whirl::Forward), count(Whirl::Backward));
    match forward.cmp(&backward) {
        std::cmp::Ordering::Greater => Whirl::Forward,
        std::cmp::Ordering::Less => Whirl::Backward,
        std::cmp::Ordering::Equal if forward == 0 => Whirl::Mixed,
        std::cmp::Ordering::Equal => Whirl::Forward,
    }
}
