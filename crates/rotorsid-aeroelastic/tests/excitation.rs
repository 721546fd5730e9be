//! The excitation design at the reference's amplitudes (issue 13): at
//! 13 m/s, dynamic wake, uniform induction, amplitude scale 1, the
//! mode-shape records identify the first five exact modes of the NM80-class
//! blade within 1.5 % in f, 0.12 ζ + 0.002 in ζ with MAC ≥ 0.9, each with a
//! `good` verdict, while the reference's single record misses the 1st flap
//! mode and its verdict says so. 13 m/s is where the reference record fails
//! worst (1st flap 2.30 Hz against 1.05 Hz, issue 13); its records are
//! shortened to 10 s (the 1st flap is gone within 2 s, the first 10 s carry
//! the failure) to keep the test fast.

use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::excitation::{Excitation, plan_records};
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{StudyOptions, operating_model, run_operating_point};
use rotorsid_ident::Verdict;

fn options(excitation: Excitation) -> StudyOptions {
    let mut o = StudyOptions::standard(Wake::DynamicInflow(DynamicInflowModel::PittPeters));
    o.excitation = excitation;
    o
}

#[test]
fn mode_records_identify_the_first_five_modes_at_scale_1_and_the_reference_record_is_flagged() {
    let b = catalogue::nm80().unwrap();
    let o = options(Excitation::standard());
    let p = run_operating_point(&b, 13.0, &o, |_, _, _| {}).unwrap();
    assert_eq!(p.records.len(), 5);
    for e in 0..5 {
        let ex = &p.exact_modes[e];
        let (m, mac) = p.identified_for_exact(e).unwrap();
        let q = p.quality_for_exact(e).unwrap();
        let df = m.frequency_hz / ex.frequency_hz - 1.0;
        let dz = m.damping_ratio - ex.damping_ratio;
        assert!(df.abs() <= 0.015, "{}: Δf/f {df}", p.exact_labels[e]);
        assert!(
            dz.abs() <= 0.12 * ex.damping_ratio + 0.002,
            "{}: Δζ {dz}",
            p.exact_labels[e]
        );
        assert!(mac >= 0.9, "{}: MAC {mac}", p.exact_labels[e]);
        assert_eq!(q.verdict, Verdict::Good, "{}: {q:?}", p.exact_labels[e]);
    }

    let mut r = options(Excitation::Reference);
    r.decay.duration = 10.0;
    let p = run_operating_point(&b, 13.0, &r, |_, _, _| {}).unwrap();
    assert_eq!(p.records.len(), 1);
    let flap = p.exact_labels.iter().position(|l| l == "1st flap").unwrap();
    let q = p.quality_for_exact(flap).unwrap();
    assert_eq!(q.verdict, Verdict::Poor, "{q:?}");
}

/// The mode records carry the reference perturbation's spring energy: the
/// initial hinge angles of each record, weighed by the hinge stiffness, sum
/// to the reference's `Σ k Δq²` (to round-off), and each record's
/// duration lies in the design's 2–12 s.
#[test]
fn mode_records_have_the_reference_spring_energy() {
    let b = catalogue::nm80().unwrap();
    let o = options(Excitation::standard());
    let m = operating_model(&b, 7.0, &o).unwrap();
    let st = steady_state(&m, &o.steady).unwrap();
    let lin = linearize(&m, &st).unwrap();
    let k = rotorsid_aeroelastic::linear::stiffnesses(&m.structure);
    let energy = |x: &[f64]| -> f64 {
        (0..m.n_dof())
            .map(|i| k[i] * (x[i] - st.x[i]).powi(2))
            .sum()
    };
    let reference = plan_records(&m, &st, &lin, &Excitation::Reference, &o.decay).unwrap();
    let e_ref = energy(&reference[0].x_initial);
    let plan = plan_records(&m, &st, &lin, &o.excitation, &o.decay).unwrap();
    assert_eq!(plan.len(), 5);
    assert_eq!(plan[0].name, "1st flap");
    for r in &plan {
        let e = energy(&r.x_initial);
        assert!(
            (e / e_ref - 1.0).abs() < 1e-12,
            "{}: {e} against {e_ref}",
            r.name
        );
        assert!(
            (2.0..=12.0).contains(&r.duration),
            "{}: {} s",
            r.name,
            r.duration
        );
    }
}
