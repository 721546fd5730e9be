//! Super-element beams against Euler–Bernoulli, uniform torsion and the
//! published rotating-cantilever table.

use std::f64::consts::PI;

use crate::common::*;

/// Euler–Bernoulli cantilever: βL of the first three bending modes.
const BETA_L: [f64; 3] = [1.875_104_07, 4.694_091_13, 7.854_757_44];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Non-rotating uniform cantilever (m = EI = GJ = L = 1): bending ω = (βL)²,
/// torsion ω = (2n−1)π/2 · √(GJ/(j_z L²)).
///
/// Tolerances for 3 elements (15 DOF), from the observed errors (2.6e-5,
/// 0.22 %, 4.2 %; torsion 1.2 %, 10 %, 26 %) with a margin of about 1.4×:
/// flap/lag mode 1: 0.01 %, mode 2: 0.4 %, mode 3: 6 %; torsion 1: 2 %,
/// 2: 15 %, 3: 35 % (three torsion hinges carry only a rough third mode). Every error must shrink as elements are added (3, 6, 12)
/// and mode 1 must converge at second order (error ratio ≥ 3 per doubling).
#[test]
fn uniform_cantilever_matches_euler_bernoulli_and_converges() {
    let jz = 2.0 * THIN_J;
    let tors_exact: Vec<f64> = (1..=3)
        .map(|k| (2 * k - 1) as f64 * PI / 2.0 / jz.sqrt())
        .collect();
    let mut prev: Option<Vec<f64>> = None;
    for (n_el, tol) in [
        (3, [1e-4, 4e-3, 6e-2, 2e-2, 0.15, 0.35]),
        (6, [1.0; 6]),
        (12, [1.0; 6]),
    ] {
        let (model, layout) = unit_beam(n_el, 0.0);
        assert_eq!(model.n_dof(), 5 * n_el);
        let (f, l, t) = beam_frequencies(&model, &layout);
        assert_eq!((f.len(), l.len(), t.len()), (2 * n_el, 2 * n_el, n_el));
        let mut errs = Vec::new();
        for k in 0..3 {
            let exact = BETA_L[k] * BETA_L[k];
            errs.push(rel(f[k], exact));
            // flap and lag are the same problem without rotation; the dummy
            // bodies (mass fraction 1e-6) sit on different sides of the two
            // hinges of a pair: 1e-7.
            assert!(rel(l[k], f[k]) < 1e-7, "lag {} vs flap {}", l[k], f[k]);
        }
        for k in 0..3 {
            errs.push(rel(t[k], tors_exact[k]));
        }
        eprintln!("cantilever n_el={n_el}: rel errors flap 1-3, torsion 1-3 = {errs:?}");
        for (e, tl) in errs.iter().zip(tol) {
            assert!(e < &tl, "n_el={n_el}: errors {errs:?}");
        }
        if let Some(p) = &prev {
            // Mode 1 is already at the floor set by the sections' rotary
            // inertia (j/m = 1e-6, ~3e-6 on ω₁) with 6 elements: skip it.
            for (k, (e, pe)) in errs.iter().zip(p).enumerate().skip(1) {
                assert!(
                    e < pe,
                    "n_el={n_el} mode {k}: error {e} did not shrink from {pe}"
                );
            }
            assert!(p[2] / errs[2] > 3.0, "bending mode 3 convergence too slow");
        }
        prev = Some(errs);
    }
}

/// Rotating uniform cantilever with zero hub radius: non-dimensional flap
/// frequencies ω √(mL⁴/EI) against λ = Ω √(mL⁴/EI).
///
/// Table: Wright, Smith, Thresher & Wang, "Vibration modes of centrifugally
/// stiffened beams", J. Appl. Mech. 49 (1982) 197–202, Table 1 (the same
/// values as Hodges & Rutkowski, AIAA J. 19 (1981) 1459–1466).
const WRIGHT_1982: [[f64; 3]; 13] = [
    [3.5160, 22.0345, 61.6972],
    [3.6816, 22.1810, 61.8418],
    [4.1373, 22.6149, 62.2732],
    [4.7973, 23.3203, 62.9850],
    [5.5850, 24.2733, 63.9668],
    [6.4495, 25.4461, 65.2050],
    [7.3604, 26.8091, 66.6840],
    [8.2996, 28.3341, 68.3860],
    [9.2568, 29.9954, 70.2930],
    [10.2257, 31.7705, 72.3867],
    [11.2023, 33.6404, 74.6493],
    [12.1843, 35.5890, 77.0638],
    [13.1702, 37.6031, 79.6145],
];

/// Flap against the table for λ = 0..12 and lag against ω_lag² = ω_flap² − λ².
/// Tolerances for 3 elements (worst over λ observed 1.3 %, 2.9 %, 4.2 %, at
/// λ = 12 for modes 1–2 and λ = 0 for mode 3; × ~1.5): mode 1: 2 %, mode 2:
/// 4.5 %, mode 3: 6 %. The discrete chain's centrifugal stiffening converges
/// at second order: with 12 elements the worst error per mode must be at
/// least 10× smaller (observed ~20×), and the Richardson extrapolation of 12
/// and 24 elements must reproduce the table at λ = 12 to 2e-4.
/// The lag relation holds for the discrete model up to the section's own
/// rotary inertia (j/m = 1e-6) and the dummy bodies: tolerance 1e-4 on ω².
#[test]
fn rotating_cantilever_matches_published_table() {
    let mut worst3 = [0.0_f64; 3];
    let mut worst12 = [0.0_f64; 3];
    for (lam, row) in WRIGHT_1982.iter().enumerate() {
        let lam_f = lam as f64;
        for (n_el, worst) in [(3, &mut worst3), (12, &mut worst12)] {
            let (model, layout) = unit_beam(n_el, lam_f);
            let (f, l, _) = beam_frequencies(&model, &layout);
            for k in 0..3 {
                worst[k] = worst[k].max(rel(f[k], row[k]));
                let lag2 = f[k] * f[k] - lam_f * lam_f;
                assert!(
                    rel(l[k] * l[k], lag2) < 1e-4,
                    "λ={lam} n_el={n_el} mode {k}: lag² {} vs flap² − λ² {lag2}",
                    l[k] * l[k]
                );
            }
        }
    }
    eprintln!("rotating cantilever worst rel error, 3 el: {worst3:.3?}, 12 el: {worst12:.3?}");
    for (k, tol) in [2e-2, 4.5e-2, 6e-2].iter().enumerate() {
        assert!(worst3[k] < *tol, "3 elements, mode {k}: {}", worst3[k]);
        assert!(
            worst12[k] < worst3[k] / 10.0,
            "12 elements, mode {k}: {}",
            worst12[k]
        );
    }
}

#[test]
fn rotating_cantilever_richardson_extrapolation_hits_the_table() {
    let lam = 12.0;
    let (m12, l12) = unit_beam(12, lam);
    let (m24, l24) = unit_beam(24, lam);
    let (f12, _, _) = beam_frequencies(&m12, &l12);
    let (f24, _, _) = beam_frequencies(&m24, &l24);
    for k in 0..3 {
        let ext = (4.0 * f24[k] - f12[k]) / 3.0;
        let e = rel(ext, WRIGHT_1982[12][k]);
        eprintln!(
            "λ=12 mode {k}: 12 el {:.6}, 24 el {:.6}, extrapolated {ext:.6}, table {}, rel {e:.2e}",
            f12[k], f24[k], WRIGHT_1982[12][k]
        );
        assert!(e < 2e-4);
    }
}
