//! Identification with measurement noise: smooth error growth, and bootstrap coverage.

mod common;

use common::*;
use rotorsid_ident::{
    BootstrapParams, BootstrapUnit, IdentParams, PairParams, bootstrap, identify,
};

fn errors(sys: &TrueSystem, noise: f64, seed: u64) -> (f64, f64) {
    let rec = decay(sys, &[1.0, -0.5, 0.3, 0.8], 20_000, 0.0, noise, seed);
    let nm = state_names(4);
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let model = identify(
        &experiments(vec![rec]),
        &states,
        &IdentParams::standard(1e8),
    )
    .unwrap();
    let mut ef: f64 = 0.0;
    let mut ez: f64 = 0.0;
    for (m, &(f, z)) in model.modal.modes.iter().zip(&sorted_modes(sys)) {
        ef = ef.max((m.frequency_hz - f).abs() / f);
        ez = ez.max((m.damping_ratio - z).abs());
    }
    (ef, ez)
}

#[test]
fn errors_grow_smoothly_with_the_noise_level() {
    let sys = two_mode_system();
    let levels = [1e-6, 1e-5, 1e-4, 1e-3];
    // Mean over 4 noise seeds of the worst mode error at each level.
    let mean = |noise: f64| {
        let v: Vec<(f64, f64)> = (0..4).map(|s| errors(&sys, noise, s)).collect();
        (
            v.iter().map(|e| e.0).sum::<f64>() / 4.0,
            v.iter().map(|e| e.1).sum::<f64>() / 4.0,
        )
    };
    let e: Vec<(f64, f64)> = levels.iter().map(|&l| mean(l)).collect();
    eprintln!("noise levels {levels:?}: (rel f error, ζ error) {e:?}");
    for w in e.windows(2) {
        // Each tenfold noise increase raises the error by a factor between
        // ~3 (random part, ∝ noise) and ~300 (bias part, ∝ noise²) — smooth,
        // monotone growth, no jump.
        for (a, b) in [(w[0].0, w[1].0), (w[0].1, w[1].1)] {
            let ratio = b / a;
            assert!(
                (2.0..=300.0).contains(&ratio),
                "error ratio {ratio} between levels: {e:?}"
            );
        }
    }
    // Small noise, small error: 1e-6 noise gives ζ within 1e-5.
    assert!(e[0].1 < 1e-5, "{e:?}");
}

fn coverage(unit: BootstrapUnit) -> (usize, usize, usize) {
    let sys = two_mode_system();
    let truth = sorted_modes(&sys);
    let nm = state_names(4);
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    let boot = BootstrapParams {
        n_resamples: 40,
        unit,
        seed: 1,
        pair: PairParams {
            frequency_weight: 1.0,
        },
        min_mac: 0.5,
    };
    let n_seeds = 20;
    let (mut covered, mut covered_1sigma, mut total) = (0, 0, 0);
    for seed in 0..n_seeds {
        let rec = decay(&sys, &[1.0, -0.5, 0.3, 0.8], 20_000, 0.0, 1e-3, 1000 + seed);
        let ex = experiments(vec![rec]);
        let model = identify(&ex, &states, &params).unwrap();
        let b = bootstrap(&ex, &model, &params, &boot).unwrap();
        assert_eq!(b.n_ok + b.n_failed, boot.n_resamples);
        assert!(
            b.n_ok * 10 >= boot.n_resamples * 9,
            "{} of {} resamples failed",
            b.n_failed,
            boot.n_resamples
        );
        for ((m, s), &(f, z)) in model.modal.modes.iter().zip(&b.modes).zip(&truth) {
            let (sf, sz) = (s.std_frequency_hz.unwrap(), s.std_damping_ratio.unwrap());
            let (ef, ez) = ((m.frequency_hz - f).abs(), (m.damping_ratio - z).abs());
            total += 2;
            covered += usize::from(ef <= 2.0 * sf) + usize::from(ez <= 2.0 * sz);
            covered_1sigma += usize::from(ef <= sf) + usize::from(ez <= sz);
        }
    }
    eprintln!(
        "{unit:?}: bootstrap ±2σ covered the true f and ζ in {covered} of {total} cases (±1σ: {covered_1sigma})"
    );
    (covered, covered_1sigma, total)
}

#[test]
fn bootstrap_standard_deviations_cover_the_true_values() {
    // 20 noise seeds × 2 modes × (f, ζ); 0.1 % RMS measurement noise.
    // "Most seeds": at least 75 % within ±2σ (an unbiased Gaussian estimate
    // would give ~95 %; noise on the regressor biases least squares).
    for unit in [
        BootstrapUnit::Blocks { per_record: 8 },
        BootstrapUnit::ResidualBlocks { block_len: 50 },
    ] {
        let (covered, _, total) = coverage(unit);
        assert!(
            covered * 4 >= total * 3,
            "{unit:?}: covered {covered} of {total}"
        );
    }
}

#[test]
fn bootstrap_is_deterministic_for_a_seed() {
    let sys = two_mode_system();
    let rec = decay(&sys, &[1.0, -0.5, 0.3, 0.8], 4000, 0.0, 1e-3, 5);
    let ex = experiments(vec![rec]);
    let nm = state_names(4);
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    let model = identify(&ex, &states, &params).unwrap();
    let boot = BootstrapParams {
        n_resamples: 10,
        unit: BootstrapUnit::Blocks { per_record: 5 },
        seed: 9,
        pair: PairParams {
            frequency_weight: 1.0,
        },
        min_mac: 0.5,
    };
    let a = bootstrap(&ex, &model, &params, &boot).unwrap();
    let b = bootstrap(&ex, &model, &params, &boot).unwrap();
    assert_eq!(a, b);
    let c = bootstrap(&ex, &model, &params, &BootstrapParams { seed: 10, ..boot }).unwrap();
    assert_ne!(a, c);
    // One resample gives no standard deviation: refused, not a silent `None`.
    for n_resamples in [0, 1] {
        let err = bootstrap(
            &ex,
            &model,
            &params,
            &BootstrapParams {
                n_resamples,
                ..boot
            },
        )
        .unwrap_err();
        assert!(matches!(err, rotorsid_ident::Error::Invalid(_)), "{err}");
    }
}
