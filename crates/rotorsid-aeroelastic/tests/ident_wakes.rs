//! Identification from simulated free decays against the exact
//! linearization with the wake and induction options beyond those of
//! `tests/identify.rs` (frozen wake and dynamic inflow, both with uniform
//! induction): (a) quasi-steady wake with uniform induction, (b) frozen wake
//! with annular induction, (c) dynamic inflow with annular induction, the
//! induction of every section an identified state. NM80-class blade at
//! 7 m/s, small amplitude scale (linear responses); the acceptance:
//! the first five modes within 0.5 % in frequency and 0.005 in damping ratio,
//! VAF of every hinge above 99.9 %.
//!
//! Record length: 10 s instead of the reference study's 40 s. The records
//! are noise-free, so what the least squares needs is a data matrix of full
//! rank, not averaging: 10 s at 2 kHz is 20,000 samples for at most 51
//! states; the 1st flap mode (ζ ≈ 0.3) has decayed to nothing after 2 s
//! whatever the length, and 10 s hold 15 cycles of the 1st lag mode and 54
//! of the 2nd lag mode. Measured (these checks
//! run at 10 s and at 40 s): (a) 1st-flap errors 1.8e-5 against
//! 3.3e-5 in f, every other mode below 3e-6; the lengths are
//! indistinguishable at this tolerance, and the 10 s runs keep the file at a
//! few seconds.

mod common;
use common::{first_oscillatory, nearest};

use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::{
    DecayParams, free_decay, hinge_angle_channel, hinge_rate_channel, identified_states,
    perturbed_state,
};
use rotorsid_aeroelastic::linear::{Linearization, linearize};
use rotorsid_aeroelastic::steady::{SteadyParams, SteadyState, steady_state};
use rotorsid_aeroelastic::study::{
    StudyOptions, decay_ident_params, exact_as_mode, identify_decay, operating_model,
};
use rotorsid_aeroelastic::system::{AeroelasticModel, AeroelasticSystem};
use rotorsid_capture::{Channel, Record};
use rotorsid_ident::{C64, TimeInvariantModel, mac};
use rotorsid_integrate::{Rk4Work, rk4_integrate};

/// Record length [s] (see the file's doc).
const DURATION: f64 = 10.0;

/// The coupled NM80-class model at 7 m/s on its schedule, its steady state
/// and its exact linearization.
fn setup(wake: Wake, induction: InductionLayout) -> (AeroelasticModel, SteadyState, Linearization) {
    let b = catalogue::nm80().unwrap();
    let mut options = StudyOptions::reference(wake);
    options.induction = induction;
    let m = operating_model(&b, 7.0, &options).unwrap();
    let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let exact = linearize(&m, &st).unwrap();
    (m, st, exact)
}

/// Identify `record` of `model` over `states` (displacements `q1..qn`).
fn identify_states(
    model: &AeroelasticModel,
    record: Record,
    states: &[String],
) -> TimeInvariantModel {
    identify_decay(record, states, &decay_ident_params(model, 1e12), 7.0)
        .unwrap()
        .0
}

/// The acceptance for the first five oscillatory exact modes, each
/// paired with the identified mode nearest in frequency; `q_scale[i]` undoes
/// a scaling of the hinge channel `q{i+1}` in the identified shapes.
fn check(case: &str, exact: &Linearization, id: &TimeInvariantModel, n: usize, q_scale: &[f64]) {
    println!("{case}: condition number {:.2e}", id.lsq.condition_number);
    // oscillatory modes only (the real ones are the inflow relaxations)
    let exact_osc = first_oscillatory(exact, 5);
    assert_eq!(exact_osc.len(), 5, "{case}: five oscillatory exact modes");
    for e in &exact_osc {
        let best = nearest(id, e);
        let df = best.frequency_hz / e.frequency_hz - 1.0;
        let dz = best.damping_ratio - e.damping_ratio;
        let shape: Vec<C64> = best.shape[..n]
            .iter()
            .zip(q_scale)
            .map(|(&v, &s)| v * s)
            .collect();
        let m = mac(&exact_as_mode(e).shape, &shape);
        println!(
            "  {:11} exact f {:.5} Hz ζ {:.5} | identified f {:.5} Hz ζ {:.5} | Δf {:+.2e} Δζ {:+.2e} MAC {:.6}",
            e.label,
            e.frequency_hz,
            e.damping_ratio,
            best.frequency_hz,
            best.damping_ratio,
            df,
            dz,
            m
        );
        // the acceptance: 0.5 % in frequency, 0.005 in damping ratio
        assert!(
            df.abs() < 5e-3 && dz.abs() < 5e-3,
            "{case}: {}: Δf {df}, Δζ {dz}",
            e.label
        );
        // and the pairing is the same physical mode: the measured MACs are
        // above 0.9999; 0.99 still separates every pair of these modes
        assert!(m > 0.99, "{case}: {}: MAC {m}", e.label);
    }
    let vaf = &id.fit.vaf_percent;
    let worst = vaf[..n].iter().fold(f64::INFINITY, |a, &v| a.min(v));
    let others = vaf[n..].iter().fold(f64::INFINITY, |a, &v| a.min(v));
    println!("  lowest hinge VAF {worst:.5} %, lowest other state VAF {others:.5} %");
    // linear responses: VAF of every hinge above 99.9 % (the issue)
    assert!(worst > 99.9, "{case}: VAF {vaf:?}");
}

/// (a) and (b): the study's record of `free_decay`, states `q`, `q̇`.
fn check_structural_states(case: &str, wake: Wake, induction: InductionLayout) {
    let (m, st, exact) = setup(wake, induction);
    let mut params = DecayParams::reference(0.01);
    params.duration = DURATION;
    let t = std::time::Instant::now();
    let record = free_decay(&m, &st, &params).unwrap().record;
    println!("{case}: simulation {:?}", t.elapsed());
    let n = m.n_dof();
    let id = identify_states(&m, record, &identified_states(&m, false));
    check(case, &exact, &id, n, &vec![1.0; n]);
}

/// (a) Quasi-steady wake (a in momentum equilibrium at every evaluation),
/// uniform induction: the state is [q, q̇]; the exact Jacobian goes through
/// the secant solve of the induction. Its 1st flap damping (ζ ≈ 0.25) is far
/// from the frozen wake's (ζ ≈ 0.33), so the check tells the wakes apart.
#[test]
fn identified_matches_exact_quasi_steady_wake_uniform_induction_7_m_s() {
    check_structural_states(
        "quasi-steady, uniform",
        Wake::QuasiSteady,
        InductionLayout::Uniform,
    );
}

/// (b) Frozen wake with annular induction (one a per section, fixed at its
/// steady value): the state is [q, q̇].
#[test]
fn identified_matches_exact_frozen_wake_annular_induction_7_m_s() {
    check_structural_states("frozen, annular", Wake::Frozen, InductionLayout::Annular);
}

/// (c) Pitt–Peters dynamic inflow with annular induction: the state is
/// [q, q̇, a_1..a_s] (22 sections), and the identified model carries the
/// induction of every section as an added state.
///
/// The free-decay record of `experiment` keeps one `a` (at 75 % R), so this
/// test records the whole state itself (the same perturbed initial state,
/// RK4 step and 2 kHz sampling), minus the steady state, with three
/// differences, each needed and none changing what is identified:
/// * a section whose induction never moves is left out: the root section
///   sits on the clamped root piece, its velocity is always zero, so its
///   `a` stays at the steady value (a row of exact zeros in the data matrix;
///   its inflow eigenvalue is uncontrollable and absent from the record);
/// * every channel is divided by its largest magnitude: the channels span
///   orders of magnitude (the second section's `a` moves about 100 times
///   less than the outboard sections'), and unscaled the data matrix's condition number exceeds the 1e12 limit of
///   the solve (measured 1.4e12); a diagonal scaling D is a similarity
///   (D A D⁻¹), so eigenvalues, damping and VAF are unchanged and the MAC
///   is taken after undoing it;
/// * amplitude scale 0.001, not 0.01. Measured (Δf of the 1st flap mode at
///   5, 10, 20, 40 s): scale 0.1: 0.96, 1.6, 0.16, 0.81 %; 0.01: 0.012,
///   0.12, 0.94, 0.096 %; 0.001: 0.001, 0.036, 0.028, 0.005 %. The error
///   falls faster than linearly with the amplitude, so it is the
///   non-linearity of the response, not a bias of the method: the 21 inflow
///   states relax with nearly the same rate (exact eigenvalues −0.21 to
///   −0.26 1/s), their slow responses are nearly collinear (condition
///   number after scaling 5e6–1e7 at scale 0.01 against 8e4 for uniform),
///   and the least squares spends these weak directions on the non-linear
///   residual, which reaches the 1st flap mode (the one coupled to the
///   inflow). At 0.01 the response is not linear enough for this
///   over-parametrised inflow model; at 0.001 it is.
#[test]
fn identified_matches_exact_dynamic_inflow_annular_with_a_states_7_m_s() {
    let (m, st, exact) = setup(
        Wake::DynamicInflow(DynamicInflowModel::PittPeters),
        InductionLayout::Annular,
    );
    let n = m.n_dof();
    let ns = m.state_dim();
    let nw = ns - 2 * n;
    assert_eq!(nw, 22, "one Pitt–Peters state per section");
    let mut params = DecayParams::reference(0.001);
    params.duration = DURATION;
    let mut x = perturbed_state(&m, &st, &params.perturbation, params.amplitude_scale);
    let mut sys = AeroelasticSystem::new(&m, &st.induction, &st.a_prime);
    let rk4 = params.rk4_params().unwrap();
    let every = rk4.observe_every;
    let mut values = Vec::with_capacity((rk4.n_steps / every + 1) * ns);
    let mut work = Rk4Work::new(ns);
    let t = std::time::Instant::now();
    rk4_integrate(&mut sys, &mut work, &rk4, 0.0, &mut x, |_, _, _, x| {
        values.extend(x.iter().zip(&st.x).map(|(v, s)| v - s))
    })
    .unwrap();
    println!("dynamic inflow, annular: simulation {:?}", t.elapsed());
    // channel order of the state: q (n), q̇ (n), a (nw)
    let mut names: Vec<String> = (0..n).map(hinge_angle_channel).collect();
    names.extend((0..n).map(hinge_rate_channel));
    names.extend((1..=nw).map(|i| format!("a{i}")));
    let scale: Vec<f64> = (0..ns)
        .map(|j| values.chunks(ns).map(|r| r[j].abs()).fold(0.0, f64::max))
        .collect();
    let moving: Vec<usize> = (2 * n..ns).filter(|&j| scale[j] > 0.0).collect();
    // only the root section's induction stands still
    assert_eq!(moving.len(), nw - 1, "a scales {:?}", &scale[2 * n..]);
    assert!(scale[..2 * n].iter().all(|&s| s > 0.0));
    for r in values.chunks_mut(ns) {
        for (v, &s) in r.iter_mut().zip(&scale) {
            if s > 0.0 {
                *v /= s;
            }
        }
    }
    let channels = names
        .iter()
        .map(|s| Channel::new(s.clone(), "-".to_string()))
        .collect();
    let record =
        Record::from_sample_major(channels, params.dt * every as f64, 0.0, values).unwrap();
    // identified state order: q, a (moving sections), q̇
    let mut states: Vec<String> = names[..n].to_vec();
    states.extend(moving.iter().map(|&j| names[j].clone()));
    states.extend(names[n..2 * n].iter().cloned());
    let id = identify_states(&m, record, &states);
    check(
        "dynamic inflow, annular, a states",
        &exact,
        &id,
        n,
        &scale[..n],
    );
}
