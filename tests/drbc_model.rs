//! Issue 2, checks 3, 4 and the reduced-basis claim of check 6: the default
//! DRBC model against the paper, under mesh refinement, and the reduced
//! modal solve against the full one and against an independent QZ solve.

use crate::common;

use std::path::Path;

use common::rel;
use faer::Mat;
use rubsim::fe::SystemMatrices;
use rubsim::modal::reduced::MAX_DAMPING_RATIO;
use rubsim::modal::{
    Basis, Campbell, DEFAULT_BASIS, DEFAULT_BRANCHES, ReducedSystem, UndampedModes, Whirl,
};
use rubsim::model::Model;
use rubsim::units::rad_per_s_from_rpm;

const TABLE2_HZ: [f64; 4] = [48.6424, 123.6543, 221.7833, 306.6804];
const FIG8_RPM: [f64; 3] = [3112.0, 7894.0, 13702.0];
/// The paper's main case; Fig. 8 does not state its κ.
const RATIO: f64 = 1.6;

fn drbc() -> Model {
    Model::load(Path::new("scenarios/models/drbc.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// First four distinct undamped frequencies at rest (each is a plane pair).
fn first_four_hz(model: &Model) -> [f64; 4] {
    let s = SystemMatrices::assemble(model);
    let hz = UndampedModes::new(&s.mass, &s.stiffness)
        .unwrap()
        .frequencies_hz();
    std::array::from_fn(|k| {
        assert!(rel(hz[2 * k], hz[2 * k + 1]).abs() < 1e-9, "pair {k}");
        hz[2 * k]
    })
}

fn speeds(steps: usize) -> Vec<f64> {
    (0..steps)
        .map(|k| 15000.0 * k as f64 / (steps - 1) as f64)
        .collect()
}

#[test]
fn default_model_has_the_papers_layout() {
    let m = drbc();
    assert_eq!(m.node_count(), 62);
    assert_eq!(m.dof_count(), 248);
    let ranges: Vec<_> = m
        .components
        .iter()
        .map(|c| (c.nodes().start + 1, c.nodes().end))
        .collect();
    assert_eq!(ranges, vec![(1, 28), (29, 41), (42, 62)]);
    let disk_nodes: Vec<_> = m
        .disks
        .iter()
        .map(|d| (d.name.as_str(), d.node + 1))
        .collect();
    assert!(
        disk_nodes.contains(&("disk1", 4))
            && disk_nodes.contains(&("disk4", 24))
            && disk_nodes.contains(&("disk3", 35))
    );
    assert_eq!(m.blade_rows[0].count, 6);
    assert_eq!(m.blade_rows[0].node + 1, 4);
}

#[test]
fn natural_frequencies_at_rest_match_table_2() {
    // Issue tolerance 3 %; the calibration (tools/calibrate_drbc.py) reached
    // < 1 % on all four, which is what this test holds.
    let hz = first_four_hz(&drbc());
    for k in 0..4 {
        println!(
            "mode {}: {:.3} Hz vs Table 2 {:.3} Hz ({:+.2} %)",
            k + 1,
            hz[k],
            TABLE2_HZ[k],
            100.0 * rel(hz[k], TABLE2_HZ[k])
        );
        assert!(rel(hz[k], TABLE2_HZ[k]).abs() < 0.01);
    }
}

#[test]
fn critical_speeds_match_fig_8() {
    let reduced = ReducedSystem::new(&SystemMatrices::assemble(&drbc()), DEFAULT_BASIS).unwrap();
    let c = Campbell::compute(&reduced, &speeds(100), RATIO, 8).unwrap();
    let crit = c.inner_forward_critical_rpm();
    assert!(crit.len() >= 3, "critical speeds: {crit:?}");
    for k in 0..3 {
        println!(
            "critical {}: {:.0} rpm vs Fig. 8 {:.0} rpm ({:+.2} %), κ = {RATIO}",
            k + 1,
            crit[k],
            FIG8_RPM[k],
            100.0 * rel(crit[k], FIG8_RPM[k])
        );
        assert!(rel(crit[k], FIG8_RPM[k]).abs() < 0.05);
    }
}

#[test]
fn forward_branches_rise_and_backward_branches_fall() {
    let reduced = ReducedSystem::new(&SystemMatrices::assemble(&drbc()), DEFAULT_BASIS).unwrap();
    let c = Campbell::compute(&reduced, &speeds(60), RATIO, DEFAULT_BRANCHES).unwrap();
    let forward = c
        .branches
        .iter()
        .filter(|b| b.whirl == Whirl::Forward)
        .count();
    assert_eq!(
        2 * forward,
        DEFAULT_BRANCHES,
        "as many forward as backward branches"
    );
    for b in &c.branches {
        let f: Vec<f64> = b.points.iter().map(|p| p.frequency_hz).collect();
        let rises = f[f.len() - 1] > f[0];
        assert_eq!(
            rises,
            b.whirl == Whirl::Forward,
            "branch {}: {:?} {} -> {} Hz",
            b.index,
            b.whirl,
            f[0],
            f[f.len() - 1]
        );
        assert!(
            b.points[1..].iter().all(|p| p.whirl == b.whirl),
            "branch {} keeps its whirl",
            b.index
        );
        // The four lowest pairs (Table 2's modes) are rotor modes and move
        // monotonically, to 1e-4 Hz: the outer-rotor mode barely moves.
        // Higher, casing-dominated branches may wobble by mHz through coupling.
        if b.index < 8 {
            for w in f.windows(2) {
                match b.whirl {
                    Whirl::Forward => {
                        assert!(w[1] >= w[0] - 1e-4, "branch {} forward: {w:?}", b.index)
                    }
                    _ => assert!(w[1] <= w[0] + 1e-4, "branch {} backward: {w:?}", b.index),
                }
            }
        }
    }
}

#[test]
fn reduced_basis_matches_full_solve_on_every_plotted_branch() {
    let system = SystemMatrices::assemble(&drbc());
    let (reduced, full) = (
        ReducedSystem::new(&system, DEFAULT_BASIS).unwrap(),
        ReducedSystem::new(&system, Basis::Full).unwrap(),
    );
    let s = speeds(100);
    let (cr, cf) = (
        Campbell::compute(&reduced, &s, RATIO, DEFAULT_BRANCHES).unwrap(),
        Campbell::compute(&full, &s, RATIO, DEFAULT_BRANCHES).unwrap(),
    );
    let mut worst: f64 = 0.0;
    for (br, bf) in cr.branches.iter().zip(&cf.branches) {
        for (pr, pf) in br.points.iter().zip(&bf.points) {
            worst = worst.max(rel(pr.frequency_hz, pf.frequency_hz).abs());
        }
    }
    println!(
        "reduced ({} modes) vs full: worst branch deviation {:.2e}",
        reduced.size(),
        worst
    );
    assert!(worst < 1e-3);
}

#[test]
fn full_solve_matches_independent_qz_solve() {
    // Generalized eigenproblem of the raw second-order pencil,
    // [0 I; −K −C(Ω)] z = λ [I 0; 0 M] z, by faer's QZ: no modal transform.
    let system = SystemMatrices::assemble(&drbc());
    let omega = rad_per_s_from_rpm(6000.0);
    let n = system.dof_count();
    let c = system.damping_at(omega, RATIO);
    let a = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(j - n == i),
        (false, true) => -system.stiffness[(i - n, j)],
        (false, false) => -c[(i - n, j - n)],
    });
    let b = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => f64::from(i == j),
        (false, false) => system.mass[(i - n, j - n)],
        _ => 0.0,
    });
    let gevd = a.generalized_eigen(&b).expect("QZ converges");
    let (alpha, beta) = (gevd.S_a().column_vector(), gevd.S_b().column_vector());
    let mut qz: Vec<f64> = (0..2 * n)
        .filter_map(|k| {
            let lambda = alpha[k] / beta[k];
            let underdamped = lambda.im > 0.0 && -lambda.re < MAX_DAMPING_RATIO * lambda.norm();
            (underdamped && lambda.is_finite()).then_some(lambda.im / std::f64::consts::TAU)
        })
        .collect();
    qz.sort_by(f64::total_cmp);
    let full = ReducedSystem::new(&system, Basis::Full)
        .unwrap()
        .modes_at(omega, RATIO, 8)
        .unwrap();
    for (k, m) in full.iter().enumerate() {
        println!(
            "mode {}: modal {:.6} Hz, QZ {:.6} Hz",
            k + 1,
            m.frequency_hz,
            qz[k]
        );
        assert!(rel(m.frequency_hz, qz[k]).abs() < 1e-6);
    }
}

#[test]
fn halving_every_element_moves_the_first_four_by_less_than_half_a_percent() {
    let m = drbc();
    let (coarse, fine) = (first_four_hz(&m), first_four_hz(&m.refined(2)));
    assert_eq!(m.refined(2).node_count(), 2 * 62 - 3);
    for k in 0..4 {
        println!(
            "mode {}: {:.4} Hz -> {:.4} Hz ({:+.4} %)",
            k + 1,
            coarse[k],
            fine[k],
            100.0 * rel(fine[k], coarse[k])
        );
        assert!(rel(fine[k], coarse[k]).abs() < 5e-3);
    }
}
