//! Time-invariant identification on seeded random systems with known modes.

mod common;

use common::*;
use rotorsid_ident::{IdentParams, identify};

fn names(n: usize) -> Vec<String> {
    state_names(n)
}

#[test]
fn random_stable_systems_are_recovered_to_1e_6() {
    // 2 to 40 states; 20 s at 2 kHz (40,000 samples) of one free decay.
    let sizes = [2usize, 3, 5, 8, 13, 20, 27, 31, 36, 40];
    let mut worst_f: f64 = 0.0;
    let mut worst_z: f64 = 0.0;
    let mut worst_vaf: f64 = 100.0;
    for (seed, &n) in sizes.iter().enumerate() {
        let sys = random_system(seed as u64, n);
        let rec = decay(&sys, &random_x0(seed as u64, n), 40_000, 0.0, 0.0, 0);
        let ex = experiments(vec![rec]);
        let nm = names(n);
        let states: Vec<&str> = nm.iter().map(String::as_str).collect();
        let model = identify(&ex, &states, &IdentParams::standard(1e8)).unwrap();
        let truth = sorted_modes(&sys);
        assert_eq!(model.modal.modes.len(), truth.len(), "n = {n}");
        assert_eq!(model.modal.real_modes.len(), sys.real.len(), "n = {n}");
        for (m, &(f, z)) in model.modal.modes.iter().zip(&truth) {
            let ef = (m.frequency_hz - f).abs() / f;
            let ez = (m.damping_ratio - z).abs();
            worst_f = worst_f.max(ef);
            worst_z = worst_z.max(ez);
            assert!(
                ef < 1e-6,
                "n = {n}: f {} vs {f} (rel {ef:e})",
                m.frequency_hz
            );
            assert!(
                ez < 1e-6,
                "n = {n}: ζ {} vs {z} (abs {ez:e})",
                m.damping_ratio
            );
        }
        for (m, &l) in model.modal.real_modes.iter().zip(&sys.real) {
            assert!(
                (m.eigenvalue - l).abs() < 1e-6 * l.abs(),
                "real mode {} vs {l}",
                m.eigenvalue
            );
        }
        for &v in &model.fit.vaf_percent {
            worst_vaf = worst_vaf.min(v);
            assert!(v > 99.999, "n = {n}: VAF {v}");
        }
    }
    eprintln!("worst rel f error {worst_f:e}, worst ζ error {worst_z:e}, worst VAF {worst_vaf}");
}
