//! Identification of the rotor's small-amplitude free decay equals its exact
//! linearization: the NREL 5-MW rotor at 8 m/s, 9 rpm, pitch 0, frozen
//! wake, blade 1 released from a small multiple `s` of the single blade's
//! reference perturbation (the others at rest in the steady state: one
//! blade excites the collective and both cyclic coordinates); the
//! rotating-frame record is transformed to multi-blade coordinates
//! (`rotorsid_mbc::mbc_record`, rates by `ż = D q̇ − Ω D C′ z`), identified
//! by least squares on `[z, ż]` (`rotorsid-ident`, all 90 states), and its
//! 1st flap BW / collective / FW and 1st edge BW / FW modes compared with
//! `rotor_modes`' exact ones.
//!
//! Why they agree: the rotor is isotropic (no gravity, shear, tilt), so in
//! multi-blade coordinates it is time-invariant, `ż = A_NR z`; a sampled
//! free response of a linear time-invariant system satisfies
//! `z_{k+1} = e^{A_NR Δt} z_k` exactly (no input: the zero-order hold is
//! exact at any sample rate below which the compared modes do not alias),
//! so the least squares on noise-free data recovers `e^{A_NR Δt}` up to the
//! RK4 truncation (`(λ dt)⁵` per step, < 1e-9 for these modes at
//! dt = 0.5 ms) and the non-linearity of the response, which is of first
//! order in the amplitude `s` (the blade is pre-deflected, so the
//! quadratic terms of the equations give a linear shift). Asserted: (a) the
//! error is linear in `s`: from `s` = 1e-3 to 1e-4 every compared error
//! shrinks by 10 within ±30 % (measured 9.3–11.1 for the flap modes,
//! 10.0 for the edge modes), so it vanishes in the small-amplitude limit
//! and no floor of another origin is above 1e-7; (b) at `s` = 1e-4 the
//! frequencies within 1e-4 (relative) and the damping ratios within 1e-4
//! (measured ≤ 1.5e-5 and ≤ 3.9e-5, the flap collective and FW), fifty
//! times inside the single blade's acceptance (0.5 %, 0.005).

use rotorsid_aero::{OperatingPoint, Wake};
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::DecayParams;
use rotorsid_aeroelastic::steady::SteadyParams;
use rotorsid_aeroelastic::system::{CouplingParams, StructureParams};
use rotorsid_ident::Mode;
use rotorsid_rotor::{
    RotorModel, RotorModes, RotorParams, RotorSteady, identify_rotor_decay, perturb_blade,
    rotor_free_decay, rotor_modes,
};

/// Record length [s]: the 1st flap modes (ζ ≈ 0.4–0.6) are gone after 2 s,
/// and 8 s hold 8 cycles of the 1st edge BW mode.
const DURATION: f64 = 8.0;
/// Sample rate [Hz]: 40 RK4 steps of 0.5 ms per sample; the compared modes
/// (0.6–1.3 Hz) lie far below the 25 Hz Nyquist frequency (the torsion
/// modes above it alias, and are not compared).
const SAMPLE_RATE: f64 = 50.0;

const LABELS: [&str; 5] = [
    "1st flap BW",
    "1st flap collective",
    "1st flap FW",
    "1st edge BW",
    "1st edge FW",
];

/// The (Δf / f, Δζ) of the identified mode nearest (in λ) to each exact
/// mode of [`LABELS`], from a decay of amplitude scale `scale`.
fn errors(
    model: &RotorModel,
    steady: &RotorSteady,
    exact: &RotorModes,
    scale: f64,
) -> Vec<[f64; 2]> {
    let mut decay = DecayParams::reference(scale);
    decay.duration = DURATION;
    decay.sample_rate = SAMPLE_RATE;
    let x0 = perturb_blade(model, steady, 0, &decay.perturbation, decay.amplitude_scale);
    let run = rotor_free_decay(model, steady, x0, &decay).unwrap();
    let id = identify_rotor_decay(model, &run.record, 1e14).unwrap();
    println!(
        "s = {scale:e}: condition number {:.2e}",
        id.lsq.condition_number
    );
    LABELS
        .iter()
        .map(|label| {
            let e = exact
                .modes
                .iter()
                .find(|m| m.label == *label)
                .unwrap_or_else(|| panic!("no exact {label}"));
            let d = |m: &Mode| (m.eigenvalue.re - e.eigenvalue.0).hypot(m.eigenvalue.im - e.eigenvalue.1);
            let best = id.modal.modes.iter().min_by(|a, b| d(a).total_cmp(&d(b))).unwrap();
            let df = best.frequency_hz / e.frequency_hz - 1.0;
            let dz = best.damping_ratio - e.damping_ratio;
            println!(
                "  {label:20} exact f {:.5} Hz ζ {:.5} | identified f {:.5} Hz ζ {:.5} | Δf {df:+.2e} Δζ {dz:+.2e}",
                e.frequency_hz, e.damping_ratio, best.frequency_hz, best.damping_ratio
            );
            [df, dz]
        })
        .collect()
}

#[test]
fn identified_rotor_decay_converges_to_the_exact_fixed_frame_modes_nrel5mw_8_m_s() {
    let blade = catalogue::nrel5mw().unwrap();
    let op = OperatingPoint::axial(8.0, 9.0 * std::f64::consts::PI / 30.0, 0.0);
    let params = RotorParams {
        coupling: CouplingParams::reference(Wake::Frozen),
        structure: StructureParams::REFERENCE,
        steady: SteadyParams::TIGHT,
        n_azimuths: 1,
    };
    let exact = rotor_modes(&blade, op, &params).unwrap();
    let model = RotorModel::new(&blade, op, params.coupling, params.structure).unwrap();
    let steady = model.steady_state(&params.steady).unwrap();
    let coarse = errors(&model, &steady, &exact, 1e-3);
    let fine = errors(&model, &steady, &exact, 1e-4);
    for ((label, c), f) in LABELS.iter().zip(&coarse).zip(&fine) {
        for (what, c, f) in [("f", c[0], f[0]), ("ζ", c[1], f[1])] {
            let ratio = c.abs() / f.abs();
            println!("{label:20} {what}: error ratio {ratio:.3}");
            // (a) first order in the amplitude
            assert!(
                (7.0..=13.0).contains(&ratio),
                "{label} {what}: {c:e} / {f:e}"
            );
        }
        // (b) small at s = 1e-4
        assert!(
            f[0].abs() < 1e-4 && f[1].abs() < 1e-4,
            "{label}: Δf {}, Δζ {}",
            f[0],
            f[1]
        );
    }
}

/// The record starts at the initial state minus the steady state, and the
/// unperturbed rotor stays in its steady state (an equilibrium: every
/// recorded deviation is RK4 rounding, below 1e-12 rad after 0.2 s);
/// knobs whose sample rate does not divide the step give the typed error.
#[test]
fn decay_record_starts_at_the_perturbation_and_the_steady_rotor_stays_put() {
    let (b, op) = {
        let b = catalogue::nm80().unwrap();
        let s = b.schedule.at(&b.aero, 7.0).unwrap();
        let op = OperatingPoint::axial(7.0, s.point.rotor_speed, s.point.pitch);
        (b, op)
    };
    let structure = StructureParams {
        n_elements: 2,
        ..StructureParams::REFERENCE
    };
    let coupling = CouplingParams::reference(Wake::Frozen);
    let model = RotorModel::new(&b, op, coupling, structure).unwrap();
    let steady = model.steady_state(&SteadyParams::TIGHT).unwrap();
    let mut p = DecayParams::reference(1.0);
    p.duration = 0.2;
    p.sample_rate = 100.0;
    let x0 = perturb_blade(&model, &steady, 1, &p.perturbation, 1.0);
    let run = rotor_free_decay(&model, &steady, x0.clone(), &p).unwrap();
    assert_eq!(run.record.n_samples(), 21);
    assert_eq!(run.record.channel_names(), model.state_names());
    let n = model.n_blade_dof();
    for (j, (x, s)) in x0.iter().zip(&steady.x).enumerate() {
        let v = run.record.sample(0)[j];
        assert_eq!(v, x - s, "channel {j}");
        // only blade 2's angles are perturbed
        if !(n..2 * n).contains(&j) {
            assert_eq!(v, 0.0, "channel {j}");
        }
    }
    let still = rotor_free_decay(&model, &steady, steady.x.clone(), &p).unwrap();
    let worst = (0..still.record.n_samples())
        .flat_map(|k| still.record.sample(k)[..model.n_dof()].to_vec())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst < 1e-12, "steady rotor drifts by {worst:e} rad");
    p.sample_rate = 300.0;
    let e = rotor_free_decay(&model, &steady, x0, &p).unwrap_err();
    assert!(e.to_string().contains("300"), "{e}");
}
