//! Structural damping of the blade (issue 16 item 3): the per-mode ratio
//! on the non-rotating modes, in the exact linearization and through the
//! identification of a free decay.

mod common;
use common::{first_oscillatory, nearest};

use rotorsid_aero::{OperatingPoint, Wake};
use rotorsid_aeroelastic::catalogue::{self, NREL5MW_STRUCTURAL_DAMPING};
use rotorsid_aeroelastic::experiment::{
    DecayParams, Perturbation, free_decay_from, identified_states,
};
use rotorsid_aeroelastic::linear::{Linearization, linearize};
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::study::{decay_ident_params, identify_decay};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};
use rotorsid_blade::Blade;

/// The structure alone (aerodynamics off) at standstill: its modes are the
/// non-rotating modes the damping matrix is built on.
fn standstill_structure(blade: &Blade) -> AeroelasticModel {
    let mut c = CouplingParams::reference(Wake::Frozen);
    c.aerodynamics = false;
    AeroelasticModel::new(
        blade,
        OperatingPoint::axial(0.0, 0.0, 0.0),
        c,
        StructureParams::REFERENCE,
    )
    .unwrap()
}

fn exact(m: &AeroelasticModel) -> Linearization {
    let st = steady_state(m, &SteadyParams::TIGHT).unwrap();
    linearize(m, &st).unwrap()
}

/// M q̈ + C q̇ + K q = 0 with C = M Φ diag(2ζω) Φᵀ M decouples into
/// η̈ + 2ζω η̇ + ω² η = 0 per mode: every mode of the standstill structure
/// has the prescribed ratio, an identity up to the round-off of the
/// linearization's central differences (ε/h ≈ 2e-11 relative at h = 1e-5);
/// without damping every mode is undamped to the same round-off. The
/// frequencies are those of the undamped modes times √(1 − ζ²).
#[test]
fn every_non_rotating_mode_gets_exactly_the_prescribed_damping_ratio() {
    let damped = catalogue::nrel5mw().unwrap();
    assert_eq!(damped.structural_damping, NREL5MW_STRUCTURAL_DAMPING);
    let undamped = damped.clone().with_structural_damping(0.0).unwrap();
    let md = standstill_structure(&damped);
    let mu = standstill_structure(&undamped);
    assert!(mu.structural_damping.is_empty());
    assert_eq!(md.structural_damping.len(), md.n_dof() * md.n_dof());
    let (ld, lu) = (exact(&md), exact(&mu));
    assert_eq!(ld.modes.len(), lu.modes.len());
    let zeta = NREL5MW_STRUCTURAL_DAMPING;
    let mut worst = (0.0_f64, 0.0_f64);
    for (d, u) in ld.modes.iter().zip(&lu.modes) {
        assert!(d.eigenvalue.1 > 0.0 && u.eigenvalue.1 > 0.0, "{d:?}");
        worst.0 = worst.0.max((d.damping_ratio - zeta).abs());
        worst.1 = worst.1.max(u.damping_ratio.abs());
        // ω_d = ω √(1 − ζ²), |λ| = ω
        let omega_d = d.eigenvalue.1;
        let omega = u.eigenvalue.1;
        assert!(
            (omega_d / (omega * (1.0 - zeta * zeta).sqrt()) - 1.0).abs() < 1e-9,
            "{}: ω_d {omega_d} against ω {omega}",
            d.label
        );
    }
    println!(
        "{} modes, {:.2} to {:.1} Hz: |ζ − {zeta}| ≤ {:.1e}, undamped |ζ| ≤ {:.1e}",
        ld.modes.len(),
        ld.modes[0].frequency_hz,
        ld.modes.last().unwrap().frequency_hz,
        worst.0,
        worst.1
    );
    assert!(worst.0 < 1e-10 && worst.1 < 1e-10, "{worst:?}");
}

/// The identification path sees the same ratio: a free decay of the
/// structure-only blade at standstill, identified by least squares from its
/// hinge records, gives the first five modes' damping ratio 0.477465 % and
/// their exact frequencies. The records are noise-free and the RK4 step
/// (0.5 ms against periods of 0.2 s and longer) errs by 1e-8 relative, so
/// what remains is the structure's geometric non-linearity: measured
/// Δζ/ζ 2.6e-3 and 7.7e-3 on the flap modes at 1 mrad, ≤ 8e-5 at the
/// 10 µrad used here (Δf ≤ 1e-6); asserted: Δζ/ζ < 1e-3, Δf < 1e-5.
#[test]
fn the_identified_free_decay_has_the_structural_damping_ratio() {
    let blade = catalogue::nrel5mw().unwrap();
    let m = standstill_structure(&blade);
    let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let lin = linearize(&m, &st).unwrap();
    // at standstill the steady deflection is zero: the reference's
    // perturbation pattern as absolute hinge angles of 10 µrad
    let pattern = Perturbation::reference();
    let mut x = st.x.clone();
    let l = &m.layout;
    for (idx, fr) in [
        (&l.flap, &pattern.flap),
        (&l.lag, &pattern.lag),
        (&l.torsion, &pattern.torsion),
    ] {
        for (j, &i) in idx.iter().enumerate() {
            x[i] = 1e-5 * fr[j % fr.len()];
        }
    }
    let run = free_decay_from(&m, &st, x, &DecayParams::reference(1.0), |_, _| {}).unwrap();
    let states = identified_states(&m, false);
    let (id, _) = identify_decay(run.record, &states, &decay_ident_params(&m, 1e12), 0.0).unwrap();
    for e in first_oscillatory(&lin, 5) {
        let best = nearest(&id, e);
        let df = best.frequency_hz / e.frequency_hz - 1.0;
        let dz = best.damping_ratio / NREL5MW_STRUCTURAL_DAMPING - 1.0;
        println!(
            "{:11} exact {:.5} Hz | identified {:.5} Hz ζ {:.6} % | Δf {df:+.1e}, Δζ/ζ {dz:+.1e}",
            e.label,
            e.frequency_hz,
            best.frequency_hz,
            100.0 * best.damping_ratio
        );
        assert!(
            df.abs() < 1e-5 && dz.abs() < 1e-3,
            "{}: Δf {df}, Δζ/ζ {dz}",
            e.label
        );
    }
}
