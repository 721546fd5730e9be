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

#[test]
fn stacked_short_records_recover_the_modes() {
    // Eight records of 0.3 s (600 samples) each from different initial
    // states: too short to see the slow modes move much, but together they
    // span the state space. No pair spans two records (checked by the exact
    // recovery: a pair across records would not satisfy x_{k+1} = A_d x_k).
    for (seed, &n) in [4usize, 11, 24, 40].iter().enumerate() {
        let seed = 100 + seed as u64;
        let sys = random_system(seed, n);
        let records: Vec<_> = (0..8)
            .map(|r| {
                decay(
                    &sys,
                    &random_x0(seed * 31 + r, n),
                    600,
                    r as f64 * 10.0,
                    0.0,
                    0,
                )
            })
            .collect();
        let ex = experiments(records);
        assert_eq!(ex.pair_count(), 8 * 599);
        let nm = names(n);
        let states: Vec<&str> = nm.iter().map(String::as_str).collect();
        let model = identify(&ex, &states, &IdentParams::standard(1e8)).unwrap();
        for (m, &(f, z)) in model.modal.modes.iter().zip(&sorted_modes(&sys)) {
            assert!(
                (m.frequency_hz - f).abs() / f < 1e-6,
                "n = {n}: f {} vs {f}",
                m.frequency_hz
            );
            assert!(
                (m.damping_ratio - z).abs() < 1e-6,
                "n = {n}: ζ {} vs {z}",
                m.damping_ratio
            );
        }
        assert!(
            model.fit.vaf_percent.iter().all(|&v| v > 99.999),
            "{:?}",
            model.fit.vaf_percent
        );
    }
}

#[test]
fn concatenating_records_into_one_would_break_the_fit() {
    // Guard of the stacking rule: the same data glued into one record (a
    // jump between experiments) gives a visibly worse model.
    let n = 6;
    let sys = random_system(7, n);
    let a = decay(&sys, &random_x0(1, n), 400, 0.0, 0.0, 0);
    let b = decay(&sys, &random_x0(2, n), 400, 0.0, 0.0, 0);
    let nm = names(n);
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let stacked = identify(
        &experiments(vec![a.clone(), b.clone()]),
        &states,
        &IdentParams::standard(1e8),
    )
    .unwrap();
    let mut glued = a.as_slice().to_vec();
    glued.extend_from_slice(b.as_slice());
    let glued =
        rotorsid_capture::Record::from_sample_major(a.channels().to_vec(), a.dt(), 0.0, glued)
            .unwrap();
    let glued = identify(
        &experiments(vec![glued]),
        &states,
        &IdentParams::standard(1e8),
    )
    .unwrap();
    let err =
        |m: &rotorsid_ident::TimeInvariantModel| max_abs_diff(m.a_d.as_ref(), sys.a_d.as_ref());
    assert!(err(&stacked) < 1e-10, "stacked error {}", err(&stacked));
    assert!(err(&glued) > 1e-4, "glued error {}", err(&glued));
}

/// A selection that is a run of consecutive channels is read as a strided
/// view of the record (no copy); a scattered one is gathered. The two
/// paths give the same model bit for bit: the least squares sees the same
/// numbers in the same order, only their addresses differ.
#[test]
fn a_consecutive_channel_view_and_a_gathered_copy_identify_the_same_bits() {
    use rotorsid_capture::{Channel, Record};
    let n = 8;
    let sys = random_system(11, n);
    let rec = decay(&sys, &random_x0(11, n), 4_000, 0.0, 0.0, 0);
    let nm = names(n);
    // [pre, x1..x8, post] (a view of rows 1..9) and [x1..x4, mid, x5..x8] (a gather)
    let widen = |layout: &[Option<usize>]| {
        let channels = layout
            .iter()
            .enumerate()
            .map(|(j, c)| match c {
                Some(i) => Channel::unitless(nm[*i].clone()),
                None => Channel::unitless(format!("extra{j}")),
            })
            .collect();
        let mut values = Vec::with_capacity(rec.n_samples() * layout.len());
        for k in 0..rec.n_samples() {
            let s = rec.sample(k);
            values.extend(layout.iter().map(|c| c.map_or(0.5 * k as f64, |i| s[i])));
        }
        Record::from_sample_major(channels, rec.dt(), rec.t0(), values).unwrap()
    };
    let run: Vec<Option<usize>> = std::iter::once(None)
        .chain((0..n).map(Some))
        .chain(std::iter::once(None))
        .collect();
    let scattered: Vec<Option<usize>> = (0..4)
        .map(Some)
        .chain(std::iter::once(None))
        .chain((4..n).map(Some))
        .collect();
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    let a = identify(&experiments(vec![widen(&run)]), &states, &params).unwrap();
    let b = identify(&experiments(vec![widen(&scattered)]), &states, &params).unwrap();
    let c = identify(&experiments(vec![rec]), &states, &params).unwrap();
    for other in [&b, &c] {
        assert_eq!(a.a_d, other.a_d);
        assert_eq!(a.lsq.singular_values, other.lsq.singular_values);
        assert_eq!(a.fit.vaf_percent, other.fit.vaf_percent);
    }
}
