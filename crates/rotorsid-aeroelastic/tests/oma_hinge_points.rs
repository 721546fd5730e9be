//! Output-only identification (ERA, `rotorsid-oma`) of rotorsid's own blade decays seen only through hinge-point positions, against the exact linearization (issue 14 item 5).

use rotorsid_aero::Wake;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::excitation::{Excitation, plan_records, run_records};
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{StudyOptions, hinge_point_jacobian, operating_model};
use rotorsid_capture::Experiments;
use rotorsid_ident::{C64, mac};
use rotorsid_oma::{BootstrapParams, OmaParams, era};

/// The NM80-class blade at 7 m/s (frozen wake): five free decays, each
/// released along one of the first five exact modes (the default
/// excitation) at amplitude scale 0.05, 3 s at most, sampled at 100 Hz
/// (every 20th RK4 step; the five modes are below 6.4 Hz, the next ones
/// are not excited). Only the hub-frame x and y of the hinge points and
/// the tip are given to ERA (18 channels; the root hinge point does not
/// move), no angles, no rates. ERA finds exactly the five modes, and each
/// matches its exact mode within 5e-5 in f and 2e-3 in ζ (relative), MAC
/// ≥ 0.9999 against the exact shape mapped to the channels by the
/// linearized kinematics (`hinge_point_jacobian`).
///
/// The tolerances: what remains is the blade's non-linearity, not the
/// method. Measured at amplitude scales 0.025, 0.05, 0.1 the largest
/// errors (both on the heavily damped 1st flap, ζ = 0.33) were
/// 6.1e-6 / 1.2e-5 / 2.4e-5 in f and 2.0e-4 / 4.1e-4 / 8.2e-4 in ζ:
/// proportional to the amplitude, so the exact (zero-amplitude) modes are
/// the limit; the bounds are 4–5× the errors at 0.05. RK4's own error at
/// 0.5 ms is (ωh)⁴/120 ≈ 1e-9 at 6.4 Hz.
#[test]
fn era_on_hinge_point_positions_gives_the_exact_linearization_modes() {
    let b = catalogue::nm80().unwrap();
    let mut o = StudyOptions::standard(Wake::Frozen);
    o.decay.sample_rate = 100.0;
    o.decay.amplitude_scale = 0.05;
    o.decay.hinge_points = true;
    let Excitation::ModeShapes(p) = &mut o.excitation else {
        unreachable!("the standard excitation is the mode shapes")
    };
    p.max_duration = 3.0;
    let m = operating_model(&b, 7.0, &o).unwrap();
    let st = steady_state(&m, &o.steady).unwrap();
    let lin = linearize(&m, &st).unwrap();
    let plan = plan_records(&m, &st, &lin, &o.excitation, &o.decay).unwrap();
    let runs = run_records(&m, &st, &plan, &o.decay, |_, _| {}).unwrap();

    // The x, y channels of every hinge point that moves, with their row of
    // the linearized kinematics.
    let jac = hinge_point_jacobian(&m, &st);
    let (rows, names): (Vec<usize>, Vec<String>) = m
        .layout
        .hinge_points
        .iter()
        .enumerate()
        .flat_map(|(k, p)| [(3 * k, format!("{p}_x")), (3 * k + 1, format!("{p}_y"))])
        .filter(|(row, _)| jac[*row].iter().any(|v| v.abs() > 1e-9))
        .unzip();
    assert_eq!(names.len(), 18, "{names:?}");
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let records = runs
        .iter()
        .map(|r| r.record.select(&refs).unwrap())
        .collect::<Vec<_>>();
    let ex = Experiments::new(records).unwrap();
    let mut params = OmaParams::standard(20, refs.len());
    params.bootstrap = BootstrapParams::none();
    let res = era(&ex, &refs, &params).unwrap();

    let exact = &lin.modes[..5];
    assert_eq!(res.modes.len(), 5, "{:#?}", res.modes);
    for (id, e) in res.modes.iter().zip(exact) {
        let shape: Vec<C64> = rows
            .iter()
            .map(|&row| {
                e.shape
                    .iter()
                    .zip(&jac[row])
                    .map(|(s, j)| C64::new(s.0, s.1) * *j)
                    .sum()
            })
            .collect();
        let df = id.frequency_hz / e.frequency_hz - 1.0;
        let dz = id.damping_ratio / e.damping_ratio - 1.0;
        let mac = mac(&id.shape_complex(), &shape);
        assert!(
            df.abs() < 5e-5 && dz.abs() < 2e-3 && mac > 0.9999,
            "{}: f {} against {} (Δf/f {df:.2e}), ζ {} against {} (Δζ/ζ {dz:.2e}), MAC {mac}",
            e.label,
            id.frequency_hz,
            e.frequency_hz,
            id.damping_ratio,
            e.damping_ratio
        );
    }
}
