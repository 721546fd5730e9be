//! Tests of the coupled blade: NM80 derivation, NREL 5-MW structure,
//! schedule, steady state, aero-off equivalence, linearization against the
//! non-linear simulation.

use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_aero::{InductionModel, OperatingPoint, SolveParams, bem_solve};
use rotorsid_aeroelastic::Error;
use rotorsid_aeroelastic::catalogue::{self, derive_nm80_structure, standstill_frequencies};
use rotorsid_aeroelastic::experiment::{
    DecayParams, free_decay, hinge_angle_channel, perturbed_state,
};
use rotorsid_aeroelastic::linear::{linearize, structural_modes};
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};
use rotorsid_blade::structure_csv;
use rotorsid_blade::{Blade, Schedule, Station};

fn nm80_op(b: &Blade, u: f64) -> OperatingPoint {
    let s = b.schedule.at(&b.aero, u).unwrap();
    OperatingPoint::axial(u, s.point.rotor_speed, s.point.pitch)
}

fn model(b: &Blade, u: f64, wake: Wake) -> AeroelasticModel {
    AeroelasticModel::reference(b, nm80_op(b, u), wake).unwrap()
}

#[test]
fn committed_nm80_structure_is_the_derivation_and_meets_the_facts() {
    let d = derive_nm80_structure().unwrap();
    // The committed CSV is the derivation's output, digit for digit (the CSV
    // writes shortest round-trip floats).
    let committed = catalogue::nm80_structure().unwrap();
    let again =
        rotorsid_blade::parse_structure_csv(&structure_csv(&d.table, "x"), "re-derived").unwrap();
    assert_eq!(committed.stations(), again.stations());
    let m = committed.mass_integrals();
    assert!((m.mass_kg - 9590.0).abs() < 1e-6, "{m:?}");
    assert!((m.second_moment_kg_m2 / 2.0e6 - 1.0).abs() < 1e-9, "{m:?}");
    // First flap 0.955 Hz by construction with the same 3-element model
    // (f ∝ sqrt(k) exactly for uncoupled families: 1e-9 is round-off).
    let f = standstill_frequencies(&committed, 1.24, 3).unwrap();
    assert!((f.flap_hz - 0.955).abs() < 1e-9, "{f:?}");
    let n = d.nrel_frequencies;
    assert!((f.edge_hz / f.flap_hz - n.edge_hz / n.flap_hz).abs() < 1e-9);
    assert!((f.torsion_hz / f.flap_hz - n.torsion_hz / n.flap_hz).abs() < 1e-9);
    println!(
        "NM80 derivation: {d:?}",
        d = (
            d.span_scale,
            d.mass_exponent,
            d.mass_factor,
            d.stiffness_factors,
            d.nrel_frequencies,
            f
        )
    );
}

#[test]
fn nrel5mw_from_openfast_files_has_published_frequencies_and_stiffens_with_speed() {
    let b = catalogue::nrel5mw().unwrap();
    let f = standstill_frequencies(&b.structure, b.root_radius(), 3).unwrap();
    // Jonkman et al. 2009 / FAST modal data: first flap 0.68 Hz, first edge 1.09 Hz;
    // the issue asks for 5 %.
    assert!((f.flap_hz / 0.68 - 1.0).abs() < 0.05, "{f:?}");
    assert!((f.edge_hz / 1.09 - 1.0).abs() < 0.05, "{f:?}");
    let m0 = structural_modes(&b.structure, 1.5, 3, 0.0, 0.0, 0.0).unwrap();
    let m1 = structural_modes(
        &b.structure,
        1.5,
        3,
        12.1 * std::f64::consts::PI / 30.0,
        0.0,
        0.0,
    )
    .unwrap();
    let flap = |m: &[rotorsid_aeroelastic::linear::ExactMode]| {
        m.iter()
            .find(|x| x.label == "1st flap")
            .unwrap()
            .frequency_hz
    };
    // centrifugal stiffening: a few per cent at 12.1 rpm (Southwell)
    assert!(
        flap(&m1) > 1.01 * flap(&m0),
        "{} vs {}",
        flap(&m1),
        flap(&m0)
    );
}

#[test]
fn schedule_follows_the_rule_and_holds_rated_power() {
    let b = catalogue::nm80().unwrap();
    let rated = 1140.0 / 66.12 * std::f64::consts::PI / 30.0;
    let Schedule::Rule { rated_power, .. } = b.schedule else {
        panic!("the NM80 schedule is a rule")
    };
    // the project's rule: 2.75 MW rated aerodynamic power
    assert_eq!(rated_power, 2.75e6);
    let mut last_pitch = -1.0;
    for u in [7.0, 10.0, 13.0, 13.5, 16.0, 19.0] {
        let s = b.schedule.at(&b.aero, u).unwrap();
        let omega = (7.6 * u / 40.04_f64).min(rated);
        assert!((s.point.rotor_speed - omega).abs() < 1e-12);
        if s.point.pitch > 0.1f64.to_radians() + 1e-9 {
            // bisection to 1e-10 rad in pitch: power within a few W of rated
            assert!((s.power - rated_power).abs() < 10.0, "{u}: {}", s.power);
        } else {
            assert!(s.power <= rated_power);
        }
        assert!(s.point.pitch >= last_pitch);
        last_pitch = s.point.pitch;
        println!(
            "schedule U {u}: {:.3} rpm, pitch {:.3}°, P {:.4} MW, T {:.1} kN",
            s.point.rotor_speed * 30.0 / std::f64::consts::PI,
            s.point.pitch.to_degrees(),
            s.power / 1e6,
            s.thrust / 1e3
        );
    }
    // rated below 13 m/s: pitched there
    assert!(b.schedule.at(&b.aero, 13.0).unwrap().point.pitch > 0.5f64.to_radians());
    // 7 and 10 m/s below rated (fine pitch), 16 and 19 above
    assert_eq!(
        b.schedule.at(&b.aero, 7.0).unwrap().point.pitch,
        0.1f64.to_radians()
    );
    assert!(b.schedule.at(&b.aero, 16.0).unwrap().point.pitch > 5f64.to_radians());
}

#[test]
fn steady_state_converges_at_all_five_wind_speeds() {
    let b = catalogue::nm80().unwrap();
    let Schedule::Rule { rated_power, .. } = b.schedule else {
        panic!("the NM80 schedule is a rule")
    };
    for induction in [InductionLayout::Uniform, InductionLayout::Annular] {
        for u in [7.0, 10.0, 13.0, 16.0, 19.0] {
            let mut c = CouplingParams::reference(Wake::Frozen);
            c.induction = induction;
            let m =
                AeroelasticModel::new(&b, nm80_op(&b, u), c, StructureParams::REFERENCE).unwrap();
            let s = steady_state(&m, &SteadyParams::TIGHT).unwrap();
            // stated tolerances: 1e-6 N m on generalized forces of order 1e5 N m,
            // 1e-10 on the inductions
            assert!(
                s.force_residual <= 1e-6 && s.induction_residual <= 1e-10,
                "{u}: {s:?}"
            );
            assert!(s.iterations <= 10, "{u}: {} iterations", s.iterations);
            // the schedule holds the annular rigid-rotor power at rated; the
            // uniform induction (lower a than the annular mean) and the
            // deflections give up to ~9 % more (rigid BEM at 13 m/s: 3.42
            // against 3.13 MW)
            assert!(
                s.rotor_power > 0.3e6 && s.rotor_power < 1.15 * rated_power,
                "{u}: {}",
                s.rotor_power
            );
            // the blade bends downwind: every flap hinge inboard of the tip positive
            assert!(s.q[m.layout.flap[0]] > 0.0);
            println!(
                "{induction:?} U {u}: it {}, residual {:.1e} N m / {:.1e}, P {:.3} MW, T {:.1} kN, a {:.4}",
                s.iterations,
                s.force_residual,
                s.induction_residual,
                s.rotor_power / 1e6,
                s.rotor_thrust / 1e3,
                s.induction[0]
            );
        }
    }
}

#[test]
fn steady_state_failure_is_a_clear_error() {
    let b = catalogue::nm80().unwrap();
    let m = model(&b, 7.0, Wake::Frozen);
    let e = steady_state(
        &m,
        &SteadyParams {
            max_iterations: 0,
            ..SteadyParams::TIGHT
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::SteadyNotConverged { iterations: 0, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("iteration limit"), "{e}");
}

/// A much stiffer copy of a blade (deflections ~1e-4 of the real ones).
fn stiff(b: &Blade) -> Blade {
    let t = b
        .structure
        .map("stiff", |s| Station {
            ei_flap_nm2: s.ei_flap_nm2 * 1e4,
            ei_edge_nm2: s.ei_edge_nm2 * 1e4,
            gj_nm2: s.gj_nm2 * 1e4,
            ..s.clone()
        })
        .unwrap();
    Blade::new("stiff", t, b.aero.clone(), b.schedule.clone()).unwrap()
}

#[test]
fn rigid_blade_power_and_thrust_equal_rotorsid_aero() {
    let b = stiff(&catalogue::nm80().unwrap());
    for (induction, model_) in [
        (
            InductionLayout::Uniform,
            InductionModel::Momentum(InductionLayout::Uniform),
        ),
        (
            InductionLayout::Annular,
            InductionModel::Momentum(InductionLayout::Annular),
        ),
    ] {
        for u in [7.0, 13.0, 19.0] {
            let mut c = CouplingParams::reference(Wake::Frozen);
            c.induction = induction;
            let m =
                AeroelasticModel::new(&b, nm80_op(&b, u), c, StructureParams::REFERENCE).unwrap();
            let s = steady_state(&m, &SteadyParams::TIGHT).unwrap();
            let mut data = rotorsid_aero::Data::new(&m.aero);
            let r = bem_solve(
                &m.aero,
                &mut data,
                &m.op,
                &SolveParams::tight(model_, true, true),
            )
            .unwrap();
            // deflections 1e-4 of the real blade's (~1e-2 rad): relative changes of
            // the loads well below 1e-3
            let dp = (s.rotor_power / r.power - 1.0).abs();
            let dt = (s.rotor_thrust / r.thrust - 1.0).abs();
            assert!(
                dp < 1e-3 && dt < 1e-3,
                "{induction:?} {u}: P {} vs {}, T {} vs {}",
                s.rotor_power,
                r.power,
                s.rotor_thrust,
                r.thrust
            );
        }
    }
}

#[test]
fn aerodynamics_off_gives_the_multibody_frequencies() {
    let b = catalogue::nm80().unwrap();
    let op = nm80_op(&b, 13.0);
    let mut c = CouplingParams::reference(Wake::Frozen);
    c.aerodynamics = false;
    let m = AeroelasticModel::new(&b, op, c, StructureParams::REFERENCE).unwrap();
    let s = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let lin = linearize(&m, &s).unwrap();
    let reference = structural_modes(
        &b.structure,
        b.root_radius(),
        3,
        op.rotor_speed,
        op.pitch,
        0.0,
    )
    .unwrap();
    assert_eq!(lin.modes.len(), reference.len());
    for (x, y) in lin.modes.iter().zip(&reference) {
        println!(
            "{} {} {} | {} {} {}",
            x.label, x.frequency_hz, x.damping_ratio, y.label, y.frequency_hz, y.damping_ratio
        );
    }
    for (x, y) in lin.modes.iter().zip(&reference) {
        // two linearizations ([q,p] and [q,q̇], both Richardson): 1e-6 relative
        assert!(
            (x.frequency_hz / y.frequency_hz - 1.0).abs() < 1e-6,
            "{x:?} {y:?}"
        );
        assert!(x.damping_ratio.abs() < 1e-6);
        assert_eq!(x.label, y.label);
    }
    // standstill: the calibrated 0.955 Hz
    let m0 = structural_modes(&b.structure, b.root_radius(), 3, 0.0, 0.0, 0.0).unwrap();
    assert!((m0[0].frequency_hz - 0.955).abs() < 1e-9 && m0[0].label == "1st flap");
    assert_eq!(m0[1].label, "1st lag");
}

#[test]
fn mode_order_and_labels_at_7_m_s() {
    let b = catalogue::nm80().unwrap();
    let m = model(&b, 7.0, Wake::Frozen);
    let s = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let lin = linearize(&m, &s).unwrap();
    let labels: Vec<&str> = lin.modes.iter().take(6).map(|m| m.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "1st flap",
            "1st lag",
            "2nd flap",
            "2nd lag",
            "3rd flap",
            "1st torsion"
        ]
    );
    // aerodynamic damping: flap modes strongly damped, lag weakly
    assert!(lin.modes[0].damping_ratio > 0.1);
    assert!(lin.modes[1].damping_ratio.abs() < 0.02);
}

/// RK4 of ẋ = A x (row-major A) from x0, returning the first `nq` states at
/// every step.
fn linear_response(a: &[f64], x0: &[f64], dt: f64, steps: usize, nq: usize) -> Vec<Vec<f64>> {
    let n = x0.len();
    let f = |x: &[f64], out: &mut [f64]| {
        for i in 0..n {
            out[i] = (0..n).map(|j| a[i * n + j] * x[j]).sum();
        }
    };
    let mut x = x0.to_vec();
    let mut out = vec![x[..nq].to_vec()];
    let (mut k1, mut k2, mut k3, mut k4, mut y) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    for _ in 0..steps {
        f(&x, &mut k1);
        for i in 0..n {
            y[i] = x[i] + 0.5 * dt * k1[i];
        }
        f(&y, &mut k2);
        for i in 0..n {
            y[i] = x[i] + 0.5 * dt * k2[i];
        }
        f(&y, &mut k3);
        for i in 0..n {
            y[i] = x[i] + dt * k3[i];
        }
        f(&y, &mut k4);
        for i in 0..n {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out.push(x[..nq].to_vec());
    }
    out
}

fn vaf(y: &[f64], e: &[f64]) -> f64 {
    let var = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64
    };
    let d: Vec<f64> = y.iter().zip(e).map(|(a, b)| a - b).collect();
    100.0 * (1.0 - var(&d) / var(y))
}

/// The exact linearization predicts the small-amplitude non-linear decay:
/// VAF of every hinge > 99.99 % over 4 s, for every wake model and both
/// induction layouts.
#[test]
fn linearization_reproduces_small_amplitude_decay() {
    let b = catalogue::nm80().unwrap();
    let dynamic =
        Wake::DynamicInflow(rotorsid_aero::dynamic_inflow::DynamicInflowModel::PittPeters);
    for (wake, induction) in [
        (Wake::Frozen, InductionLayout::Uniform),
        (dynamic, InductionLayout::Uniform),
        (Wake::QuasiSteady, InductionLayout::Uniform),
        (dynamic, InductionLayout::Annular),
    ] {
        let mut c = CouplingParams::reference(wake);
        c.induction = induction;
        let m = AeroelasticModel::new(&b, nm80_op(&b, 7.0), c, StructureParams::REFERENCE).unwrap();
        let s = steady_state(&m, &SteadyParams::TIGHT).unwrap();
        let lin = linearize(&m, &s).unwrap();
        let mut p = DecayParams::reference(0.01);
        p.duration = 4.0;
        let run = free_decay(&m, &s, &p).unwrap();
        let x0 = perturbed_state(&m, &s, &p.perturbation, 0.01);
        let dx0: Vec<f64> = x0.iter().zip(&s.x).map(|(a, b)| a - b).collect();
        let n = m.n_dof();
        let lr = linear_response(&lin.a, &dx0, p.dt, run.record.n_samples() - 1, n);
        for i in 0..n {
            let y = run
                .record
                .channel(&hinge_angle_channel(i))
                .unwrap()
                .to_vec();
            let e: Vec<f64> = lr.iter().map(|r| r[i]).collect();
            let v = vaf(&y, &e);
            // the residual non-linearity at scale 0.01 is ~1e-2 of the scale-1
            // one (a few %), so the VAF is above 99.99 %
            assert!(v > 99.99, "{wake:?} {induction:?} q{}: VAF {v}", i + 1);
        }
    }
}
