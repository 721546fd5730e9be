//! Identification from simulated free decays against the exact
//! linearization (the reference study's experiment, section 4.2).

mod common;
use common::{first_oscillatory, nearest};

use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::{DecayParams, free_decay, identified_states};
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::study::{
    StudyOptions, decay_ident_params, identify_decay, operating_model,
};

fn check(wake: Wake, with_a: bool) {
    let b = catalogue::nm80().unwrap();
    let m = operating_model(&b, 7.0, &StudyOptions::reference(wake)).unwrap();
    let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let exact = linearize(&m, &st).unwrap();
    let params = DecayParams::reference(0.01);
    let t0 = std::time::Instant::now();
    let run = free_decay(&m, &st, &params).unwrap();
    let sim_time = t0.elapsed();
    let states = identified_states(&m, with_a);
    let (id, _) = identify_decay(run.record, &states, &decay_ident_params(&m, 1e12), 7.0).unwrap();
    println!(
        "{wake:?} a-state {with_a}: simulation {sim_time:?}, condition {:.2e}",
        id.lsq.condition_number
    );
    // the first five exact modes (frozen: all oscillatory; dynamic inflow:
    // skip the real inflow eigenvalue)
    let exact_osc = first_oscillatory(&exact, 5);
    for e in &exact_osc {
        let best = nearest(&id, e);
        let df = best.frequency_hz / e.frequency_hz - 1.0;
        let dz = best.damping_ratio - e.damping_ratio;
        println!(
            "  {:11} exact f {:.5} Hz ζ {:.5} | identified f {:.5} Hz ζ {:.5} | Δf {:+.2e} Δζ {:+.2e}",
            e.label, e.frequency_hz, e.damping_ratio, best.frequency_hz, best.damping_ratio, df, dz
        );
        // the acceptance: 0.5 % in frequency, 0.005 in damping ratio
        assert!(
            df.abs() < 5e-3 && dz.abs() < 5e-3,
            "{}: Δf {df}, Δζ {dz}",
            e.label
        );
    }
    let worst = id
        .fit
        .vaf_percent
        .iter()
        .take(m.n_dof())
        .fold(f64::INFINITY, |a, &v| a.min(v));
    println!("  lowest hinge VAF {worst:.5} %");
    // linear response at scale 0.01: VAF of every hinge above 99.9 %
    assert!(worst > 99.9, "VAF {:?}", id.fit.vaf_percent);
}

#[test]
fn identified_matches_exact_frozen_wake_7_m_s() {
    check(Wake::Frozen, false);
}

#[test]
fn identified_matches_exact_dynamic_inflow_with_a_state_7_m_s() {
    check(Wake::DynamicInflow(DynamicInflowModel::PittPeters), true);
}
