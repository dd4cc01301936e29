//! Issue 2, check 1: the Timoshenko element against closed-form beams.
//!
//! A uniform solid steel beam, 40 elements, free–free and pinned–pinned.
//! Every bending frequency appears twice (x–θb and y–θa planes).

use crate::common;

use common::{E, NU, RHO, euler_bernoulli_beam, hollow_beam, rel, undamped_hz, uniform_beam};
use rubsim::fe::beam::{BeamEffects, BeamSection};
use std::f64::consts::PI;

const ELEMENTS: usize = 40;
const DIAMETER: f64 = 0.05;

/// Free–free Euler–Bernoulli roots β_n L of cos βL cosh βL = 1.
const FREE_FREE_BETA_L: [f64; 4] = [4.730_040_745, 7.853_204_624, 10.995_607_84, 14.137_165_49];

/// Pinned ends: stiff translational springs to ground at both end nodes.
/// 1e6 × the beam's midspan stiffness 48EI/L³ shifts the frequencies by
/// O(1e-6), far below the tolerances.
fn pinned_supports(length: f64) -> String {
    let k = 1e6 * 48.0 * E * PI * DIAMETER.powi(4) / 64.0 / length.powi(3);
    format!(
        "[[supports]]\nname = \"pin0\"\nnode = 1\nstiffness = {k:e}\ndamping = 0.0\n\
         [[supports]]\nname = \"pin1\"\nnode = {}\nstiffness = {k:e}\ndamping = 0.0\n",
        ELEMENTS + 1
    )
}

struct Section {
    area: f64,
    inertia: f64,
    shear_area: f64,
    shear_modulus: f64,
}

fn section() -> Section {
    let s = BeamSection {
        length: 1.0,
        outer_diameter: DIAMETER,
        inner_diameter: 0.0,
        youngs_modulus: E,
        shear_modulus: E / (2.0 * (1.0 + NU)),
        density: RHO,
        effects: BeamEffects::TIMOSHENKO,
    };
    Section {
        area: s.area(),
        inertia: s.second_moment(),
        shear_area: s.shear_coefficient() * s.area(),
        shear_modulus: s.shear_modulus,
    }
}

/// Euler–Bernoulli: f = (βL)² / (2π L²) √(EI/ρA).
fn euler_bernoulli_hz(beta_l: f64, length: f64) -> f64 {
    let s = section();
    beta_l * beta_l / (2.0 * PI * length * length) * (E * s.inertia / (RHO * s.area)).sqrt()
}

/// Timoshenko pinned–pinned, mode n, of the solid beam.
fn timoshenko_pinned_hz(n: usize, length: f64) -> f64 {
    pinned_hz(&section(), n, length)
}

/// Timoshenko pinned–pinned, mode n: the lower root of
/// ρAρI ω⁴ − ω² (κGAρA + k²(κGAρI + ρA EI)) + κGA EI k⁴ = 0, k = nπ/L.
fn pinned_hz(s: &Section, n: usize, length: f64) -> f64 {
    let k = n as f64 * PI / length;
    let kga = s.shear_area * s.shear_modulus;
    let (ra, ri) = (RHO * s.area, RHO * s.inertia);
    let a = ra * ri;
    let b = kga * ra + k * k * (kga * ri + ra * E * s.inertia);
    let c = kga * E * s.inertia * k.powi(4);
    let w2 = (b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / (2.0 * PI)
}

/// Timoshenko free–free: zeros of the 4×4 boundary determinant of the
/// exact solution W = c1 cosh αx + c2 sinh αx + c3 cos βx + c4 sin βx,
/// with the section rotation Ψ that goes with each term, and zero moment
/// EIΨ' and shear κGA(W' − Ψ) at both ends. Valid below the cut-off
/// frequency √(κGA/ρI), which the first four modes at L/D = 5 respect.
fn timoshenko_free_free_hz(count: usize, length: f64) -> Vec<f64> {
    let s = section();
    let kga = s.shear_area * s.shear_modulus;
    let ei = E * s.inertia;
    let (ra, ri) = (RHO * s.area, RHO * s.inertia);
    let det = |w: f64| -> f64 {
        let w2 = w * w;
        // κGA·EI s⁴ + ω²(κGA ρI + ρA EI) s² + ρAω²(ρIω² − κGA) = 0 in s².
        let (qa, qb, qc) = (
            kga * ei,
            w2 * (kga * ri + ra * ei),
            ra * w2 * (ri * w2 - kga),
        );
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let alpha = ((-qb + disc) / (2.0 * qa)).sqrt();
        let beta = ((qb + disc) / (2.0 * qa)).sqrt();
        let r = (kga * alpha * alpha + ra * w2) / (kga * alpha);
        let q = (kga * beta * beta - ra * w2) / (kga * beta);
        // Columns: (W, Ψ, Ψ', W' − Ψ) at x for each basis term.
        let col = |x: f64| -> [[f64; 2]; 4] {
            let (ch, sh, c, sn) = (
                (alpha * x).cosh(),
                (alpha * x).sinh(),
                (beta * x).cos(),
                (beta * x).sin(),
            );
            [
                [r * alpha * ch, alpha * sh - r * sh], // cosh: Ψ = r sinh
                [r * alpha * sh, alpha * ch - r * ch], // sinh: Ψ = r cosh
                [-q * beta * c, -beta * sn + q * sn],  // cos:  Ψ = −q sin
                [-q * beta * sn, beta * c - q * c],    // sin:  Ψ = q cos
            ]
        };
        let (a0, a1) = (col(0.0), col(length));
        let m = [
            [a0[0][0], a0[1][0], a0[2][0], a0[3][0]],
            [a0[0][1], a0[1][1], a0[2][1], a0[3][1]],
            [a1[0][0], a1[1][0], a1[2][0], a1[3][0]],
            [a1[0][1], a1[1][1], a1[2][1], a1[3][1]],
        ];
        det4(m)
    };
    let w_eb1 = 2.0 * PI * euler_bernoulli_hz(FREE_FREE_BETA_L[0], length);
    let mut roots = Vec::new();
    let (mut w, dw) = (0.2 * w_eb1, 0.002 * w_eb1);
    let mut prev = det(w);
    while roots.len() < count {
        let next = det(w + dw);
        if prev.signum() != next.signum() {
            let (mut lo, mut hi) = (w, w + dw);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if det(mid).signum() == det(lo).signum() {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            roots.push(0.5 * (lo + hi) / (2.0 * PI));
        }
        w += dw;
        prev = next;
    }
    roots
}

fn det4(m: [[f64; 4]; 4]) -> f64 {
    let minor = |skip_row: usize, skip_col: usize| -> f64 {
        let rows: Vec<usize> = (0..4).filter(|&r| r != skip_row).collect();
        let cols: Vec<usize> = (0..4).filter(|&c| c != skip_col).collect();
        let g = |i: usize, j: usize| m[rows[i]][cols[j]];
        g(0, 0) * (g(1, 1) * g(2, 2) - g(1, 2) * g(2, 1))
            - g(0, 1) * (g(1, 0) * g(2, 2) - g(1, 2) * g(2, 0))
            + g(0, 2) * (g(1, 0) * g(2, 1) - g(1, 1) * g(2, 0))
    };
    (0..4)
        .map(|j| if j % 2 == 0 { 1.0 } else { -1.0 } * m[0][j] * minor(0, j))
        .sum()
}

/// Bending frequencies: skip `rigid` zero modes, take one of each plane
/// pair, whose two members agree within `pair_tol` (equal in exact
/// arithmetic: the planes are mirror images).
fn bending_within(hz: &[f64], rigid: usize, pair_tol: f64) -> Vec<f64> {
    (0..4)
        .map(|k| {
            let (a, b) = (hz[rigid + 2 * k], hz[rigid + 2 * k + 1]);
            assert!(rel(a, b).abs() < pair_tol, "plane pair {a} / {b} Hz");
            a
        })
        .collect()
}

/// [`bending_within`] for Timoshenko beams: pairs equal to 1e-9.
fn bending(hz: &[f64], rigid: usize) -> Vec<f64> {
    bending_within(hz, rigid, 1e-9)
}

#[test]
fn free_free_has_exactly_four_rigid_body_modes() {
    let hz = undamped_hz(&uniform_beam(2.5, DIAMETER, ELEMENTS, ""));
    let first_bending = euler_bernoulli_hz(FREE_FREE_BETA_L[0], 2.5);
    let rigid = hz.iter().filter(|f| **f < 1e-3 * first_bending).count();
    assert_eq!(rigid, 4, "zero modes: {:?}", &hz[..6]);
    assert!(hz[4] > 0.9 * first_bending);
}

#[test]
fn slender_beams_match_euler_bernoulli_and_timoshenko() {
    // L/D = 50. Timoshenko's shear and rotary-inertia correction grows as
    // (βL·r_g/L)²(1 + E/κG)/2: 0.1 %, 0.3 %, 0.6 %, 1.0 % for the four
    // free–free modes. Modes where the theory itself is within 0.3 % of
    // Euler–Bernoulli must agree with it within 0.5 %; every mode must agree
    // with the Timoshenko closed form within 0.1 % (40 elements).
    let l = 50.0 * DIAMETER;
    let free = bending(&undamped_hz(&uniform_beam(l, DIAMETER, ELEMENTS, "")), 4);
    let timo_free = timoshenko_free_free_hz(4, l);
    let pinned = bending(
        &undamped_hz(&uniform_beam(l, DIAMETER, ELEMENTS, &pinned_supports(l))),
        0,
    );
    for k in 0..4 {
        let eb_free = euler_bernoulli_hz(FREE_FREE_BETA_L[k], l);
        let eb_pinned = euler_bernoulli_hz((k + 1) as f64 * PI, l);
        let timo_pinned = timoshenko_pinned_hz(k + 1, l);
        println!(
            "mode {}: free {:.4} Hz (EB {:+.3} %, Timoshenko {:+.4} %), pinned {:.4} Hz (EB {:+.3} %, Timoshenko {:+.4} %)",
            k + 1,
            free[k],
            100.0 * rel(free[k], eb_free),
            100.0 * rel(free[k], timo_free[k]),
            pinned[k],
            100.0 * rel(pinned[k], eb_pinned),
            100.0 * rel(pinned[k], timo_pinned)
        );
        assert!(rel(free[k], timo_free[k]).abs() < 1e-3);
        assert!(rel(pinned[k], timo_pinned).abs() < 1e-3);
        if rel(timo_free[k], eb_free).abs() < 3e-3 {
            assert!(rel(free[k], eb_free).abs() < 5e-3);
        }
        if rel(timo_pinned, eb_pinned).abs() < 3e-3 {
            assert!(rel(pinned[k], eb_pinned).abs() < 5e-3);
        }
    }
}

#[test]
fn the_euler_bernoulli_element_matches_euler_bernoulli_at_l_over_d_50() {
    // The element with shear deformation and rotary inertia switched off is
    // the Euler–Bernoulli beam: the first four frequencies within 0.5 %
    // (Hermite cubics with 40 elements are within ~0.01 %).
    let l = 50.0 * DIAMETER;
    // Without rotary inertia the rotational masses are only the small
    // translational-coupling terms, so M is worse conditioned: pairs agree
    // to ~2e-9 instead of 1e-11.
    let eb = |extra: &str| undamped_hz(&euler_bernoulli_beam(l, DIAMETER, ELEMENTS, extra));
    let free = bending_within(&eb(""), 4, 1e-8);
    let pinned = bending_within(&eb(&pinned_supports(l)), 0, 1e-8);
    for k in 0..4 {
        let (eb_free, eb_pinned) = (
            euler_bernoulli_hz(FREE_FREE_BETA_L[k], l),
            euler_bernoulli_hz((k + 1) as f64 * PI, l),
        );
        println!(
            "mode {}: free {:+.4} %, pinned {:+.4} % against Euler–Bernoulli",
            k + 1,
            100.0 * rel(free[k], eb_free),
            100.0 * rel(pinned[k], eb_pinned)
        );
        assert!(rel(free[k], eb_free).abs() < 5e-3);
        assert!(rel(pinned[k], eb_pinned).abs() < 5e-3);
    }
}

#[test]
fn stubby_beams_match_timoshenko_closed_form() {
    // L/D = 5: shear and rotary inertia lower the frequencies by 10–40 %
    // against Euler–Bernoulli; the element must follow Timoshenko within 1 %.
    let l = 5.0 * DIAMETER;
    let free = bending(&undamped_hz(&uniform_beam(l, DIAMETER, ELEMENTS, "")), 4);
    let timo_free = timoshenko_free_free_hz(4, l);
    let pinned = bending(
        &undamped_hz(&uniform_beam(l, DIAMETER, ELEMENTS, &pinned_supports(l))),
        0,
    );
    for k in 0..4 {
        let timo_pinned = timoshenko_pinned_hz(k + 1, l);
        println!(
            "mode {}: free {:.2} Hz vs {:.2} ({:+.3} %), pinned {:.2} Hz vs {:.2} ({:+.3} %)",
            k + 1,
            free[k],
            timo_free[k],
            100.0 * rel(free[k], timo_free[k]),
            pinned[k],
            timo_pinned,
            100.0 * rel(pinned[k], timo_pinned)
        );
        assert!(rel(free[k], timo_free[k]).abs() < 0.01);
        assert!(rel(pinned[k], timo_pinned).abs() < 0.01);
        assert!(
            free[k] < 0.97 * euler_bernoulli_hz(FREE_FREE_BETA_L[k], l),
            "shear must soften"
        );
    }
}

/// The `cowper` option on a stubby tube (L/D = 5, d/D = 0.6, where
/// Cowper's κ = 0.582 and the paper's 0.528 differ by 10 %): the pinned–
/// pinned frequencies follow the Timoshenko closed form with Cowper's
/// coefficient, written out here from Cowper (1966), within the 0.3 % the
/// 40-element discretisation leaves on the solid stubby beam (above).
#[test]
fn the_cowper_option_matches_the_closed_form_with_cowpers_coefficient() {
    let (l, inner) = (5.0 * DIAMETER, 0.6 * DIAMETER);
    let m2: f64 = 0.36;
    let p = (1.0 + m2).powi(2);
    let cowper = 6.0 * (1.0 + NU) * p / ((7.0 + 6.0 * NU) * p + (20.0 + 12.0 * NU) * m2);
    let area = PI * (DIAMETER.powi(2) - inner.powi(2)) / 4.0;
    let tube = Section {
        area,
        inertia: PI * (DIAMETER.powi(4) - inner.powi(4)) / 64.0,
        shear_area: cowper * area,
        shear_modulus: E / (2.0 * (1.0 + NU)),
    };
    let beam = |option: &str| {
        bending(
            &undamped_hz(&hollow_beam(
                l,
                DIAMETER,
                inner,
                ELEMENTS,
                option,
                &pinned_supports(l),
            )),
            0,
        )
    };
    let (with_cowper, with_paper) = (beam("shear_coefficient = \"cowper\""), beam(""));
    for k in 0..4 {
        let closed = pinned_hz(&tube, k + 1, l);
        println!(
            "mode {}: cowper {:.2} Hz, closed form {:.2} ({:+.3} %); paper coefficient {:+.3} %",
            k + 1,
            with_cowper[k],
            closed,
            100.0 * rel(with_cowper[k], closed),
            100.0 * rel(with_paper[k], closed)
        );
        assert!(rel(with_cowper[k], closed).abs() < 3e-3);
    }
    // The option is what moved them: the paper's coefficient is off the
    // Cowper closed form by more than the tolerance on the fourth mode.
    assert!(rel(with_paper[3], pinned_hz(&tube, 4, l)).abs() > 3e-3);
}

#[test]
fn element_matrices_have_the_right_symmetry() {
    let e = BeamSection {
        length: 0.03,
        outer_diameter: 0.03,
        inner_diameter: 0.022,
        youngs_modulus: E,
        shear_modulus: E / (2.0 * (1.0 + NU)),
        density: RHO,
        effects: BeamEffects::TIMOSHENKO,
    };
    let (k, m, g) = (e.stiffness(), e.mass_matrix(), e.gyroscopic());
    let scale = |a: &nalgebra::SMatrix<f64, 8, 8>| a.abs().max();
    assert!((k - k.transpose()).abs().max() < 1e-12 * scale(&k));
    assert!((m - m.transpose()).abs().max() < 1e-12 * scale(&m));
    assert!((g + g.transpose()).abs().max() < 1e-12 * scale(&g));
    assert!(scale(&g) > 0.0);
    // Positive semi-definite with the rigid-body null space (2 per plane).
    let ek = k.symmetric_eigen().eigenvalues;
    let zero = ek.iter().filter(|v| v.abs() < 1e-9 * scale(&k)).count();
    assert_eq!(zero, 4);
    assert!(ek.iter().all(|v| *v > -1e-9 * scale(&k)));
    assert!(m.symmetric_eigen().eigenvalues.iter().all(|v| *v > 0.0));
}
