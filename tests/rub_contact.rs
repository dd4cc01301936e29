//! Issue 3, check 6 (pure part): the contact law's friction is tangential
//! and dissipative, grazing contacts stay bounded, and the Newton
//! derivatives are the true derivatives.

use std::f64::consts::{PI, TAU};

use rubsim::rub::{BladeAngle, Clearance, ContactLaw, DampingRate, Dent, DentProfile, TipGap};

fn law() -> ContactLaw {
    ContactLaw {
        stiffness: 4e7,
        restitution: 0.9,
        friction: 0.3,
        min_impact_velocity: 0.01,
        damping_rate: DampingRate::Penetration,
    }
}

fn plain(gap: f64) -> Clearance {
    Clearance {
        nominal: gap,
        dents: vec![],
    }
}

#[test]
fn friction_is_tangential_and_opposes_the_blade_tip_at_every_angle() {
    let (law, gap) = (law(), plain(1e-3));
    for k in 0..72 {
        let theta = TAU * k as f64 / 72.0;
        let (er, et) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
        let disp = [1.2e-3 * er[0], 1.2e-3 * er[1]];
        let f = law.blade_force(
            &TipGap::fixed(&gap),
            &BladeAngle::new(theta),
            250.0,
            disp,
            [0.0; 2],
            Some(1.0),
        );
        assert!(f.normal > 0.0);
        // Friction = total force minus the inward normal part −F_N e_r.
        let friction = [f.force[0] + f.normal * er[0], f.force[1] + f.normal * er[1]];
        let radial = friction[0] * er[0] + friction[1] * er[1];
        let tangential = friction[0] * et[0] + friction[1] * et[1];
        assert!(
            radial.abs() < 1e-12 * f.normal,
            "radial friction at {theta}"
        );
        assert!(
            (tangential + law.friction * f.normal).abs() < 1e-12 * f.normal,
            "μ F_N against +e_θ at {theta}"
        );
    }
}

#[test]
fn friction_work_per_revolution_is_negative() {
    // One revolution at 2400 rpm with the rotor whirling 0.3 mm forward at
    // 64 Hz inside the dent's reach; the work of friction on the sliding
    // blade tip (tip speed Ω1 R plus the rotor's own velocity) must be
    // negative, and equal −μ ∫ F_N v_t dt.
    let law = law();
    let clearance = Clearance {
        nominal: 7.5e-3,
        dents: vec![Dent {
            centre: PI / 2.0,
            half_width: 5f64.to_radians(),
            depth: 1e-2,
            profile: DentProfile::Cosine,
        }],
    };
    let (spin, whirl, radius, tip) = (TAU * 40.0, TAU * 64.0, 3e-4, 0.1075);
    let (n, mut work, mut expected, mut onset) = (200_000, 0.0, 0.0, None);
    let dt = 1.0 / 40.0 / n as f64;
    for k in 0..n {
        let t = k as f64 * dt;
        let theta = PI / 2.0 + spin * (t - 0.5 / 40.0);
        let disp = [radius * (whirl * t).cos(), radius * (whirl * t).sin()];
        let vel = [
            -radius * whirl * (whirl * t).sin(),
            radius * whirl * (whirl * t).cos(),
        ];
        let f = law.blade_force(
            &TipGap::fixed(&clearance),
            &BladeAngle::new(theta),
            spin,
            disp,
            vel,
            onset,
        );
        onset = if f.penetration > 0.0 {
            onset.or(Some(f.rate))
        } else {
            None
        };
        let et = [-theta.sin(), theta.cos()];
        let sliding = [spin * tip * et[0] + vel[0], spin * tip * et[1] + vel[1]];
        let er = [theta.cos(), theta.sin()];
        let friction = [f.force[0] + f.normal * er[0], f.force[1] + f.normal * er[1]];
        work += (friction[0] * sliding[0] + friction[1] * sliding[1]) * dt;
        expected -= law.friction * f.normal * (sliding[0] * et[0] + sliding[1] * et[1]) * dt;
    }
    println!("friction work per revolution: {work:.4} J");
    assert!(work < -1.0, "friction must dissipate: {work} J");
    assert!((work - expected).abs() < 1e-9 * work.abs());
}

#[test]
fn grazing_contacts_give_a_bounded_force() {
    // Onset rates from 1e-12 to 1 m/s with the rate well above them: the
    // force never exceeds the elastic force times (1 + 3(1 − ce²)/4).
    let law = law();
    let delta: f64 = 1e-6;
    let bound = law.stiffness * delta.powf(1.5) * (1.0 + law.hysteresis());
    for onset in [1e-12, 1e-9, 1e-6, 1e-3, 1.0] {
        for rate in [1e-6, 1e-3, 1.0, 40.0] {
            let (f, _, _) = law.normal_force(delta, rate, onset);
            assert!(
                f <= bound * (1.0 + 1e-12) && f > 0.0,
                "onset {onset}, rate {rate}: {f} N > {bound} N"
            );
        }
    }
}

#[test]
fn the_normal_force_is_never_negative() {
    let law = law();
    for rate in [-1e3, -40.0, -1.0, 0.0, 1.0] {
        let (f, _, _) = law.normal_force(1e-4, rate, 1.0);
        assert!(f >= 0.0, "rate {rate}: {f}");
    }
    assert_eq!(law.normal_force(-1e-4, 1.0, 1.0).0, 0.0);
}

/// For both damping rates: the penetration rate δ̇ and the disk's radial
/// velocity (0.1 m/s here, so the rate term is live in both).
#[test]
fn force_derivatives_match_finite_differences() {
    for damping_rate in [DampingRate::Penetration, DampingRate::Disk] {
        derivatives_match(ContactLaw {
            damping_rate,
            ..law()
        });
    }
}

fn derivatives_match(law: ContactLaw) {
    let gap = plain(1e-3);
    let (theta, spin, onset): (f64, f64, Option<f64>) = (0.7, 250.0, Some(5.0));
    let disp = [1.1e-3 * theta.cos() + 1e-5, 1.1e-3 * theta.sin()];
    let vel = [0.3, -0.2];
    let force = |d: [f64; 2], v: [f64; 2]| {
        law.blade_force(
            &TipGap::fixed(&gap),
            &BladeAngle::new(theta),
            spin,
            d,
            v,
            onset,
        )
    };
    let base = force(disp, vel);
    for j in 0..2 {
        let h = 1e-9;
        let (mut dp, mut vp) = (disp, vel);
        dp[j] += h;
        vp[j] += 1e-6;
        let fd = force(dp, vel);
        let fv = force(disp, vp);
        for i in 0..2 {
            let num_d = (fd.force[i] - base.force[i]) / h;
            let num_v = (fv.force[i] - base.force[i]) / 1e-6;
            assert!(
                (num_d - base.d_force_d_disp[i][j]).abs()
                    < 1e-4 * base.d_force_d_disp[i][j].abs().max(1.0),
                "∂F{i}/∂d{j} ({:?})",
                law.damping_rate
            );
            assert!(
                (num_v - base.d_force_d_vel[i][j]).abs()
                    < 1e-4 * base.d_force_d_vel[i][j].abs().max(1.0),
                "∂F{i}/∂ḋ{j} ({:?})",
                law.damping_rate
            );
        }
    }
}
