//! ERA and SSI-COV against exactly sampled linear systems with known modes; the shape-complexity measures; typed errors.

mod common;

use common::{Comparison, ModalSystem, compare, describe, experiments, five_modes};
use rotorsid_capture::{Channel, Record};
use rotorsid_ident::C64;
use rotorsid_oma::{
    BootstrapParams, Error, OmaParams, OmaResult, Selection, era, mpc, mpd_deg, ssi_cov,
};

fn three_modes() -> ModalSystem {
    ModalSystem::new(
        vec![(0.8, 0.01), (2.1, 0.04), (3.3, 0.02)],
        vec![vec![1.0, 0.7, -0.4], vec![0.5, -1.0, 0.9]],
        0.02,
    )
}

/// Noise-free decays are realized exactly at the true order (round-off
/// only): f, ζ to 1e-6 relative, the exact shapes to MAC 1 − 1e-9. Two
/// channels see three modes (the block rows make up for the missing
/// sensors); one record of displacements, then two records of velocities.
#[test]
fn era_is_exact_on_noise_free_free_decays() {
    for velocity in [false, true] {
        let mut sys = three_modes();
        sys.velocity = velocity;
        let records = if velocity {
            vec![
                sys.free_decay(&[1.0, 0.0, 0.3], 1500, 0.0, 1),
                sys.free_decay(&[0.0, 1.0, 1.0], 1500, 0.0, 2),
            ]
        } else {
            vec![sys.free_decay(&[1.0, 0.8, 0.6], 1500, 0.0, 1)]
        };
        let ex = experiments(records);
        let mut params = OmaParams::standard(12, 2);
        params.selection = Selection::Order(6);
        params.bootstrap = BootstrapParams::none();
        let result = era(&ex, &["y1", "y2"], &params).unwrap();
        // Above order 6 the singular values are round-off (below
        // RANK_RATIO): the diagram stops at the true order.
        assert_eq!(result.diagram.orders.last(), Some(&6));
        let cmp = compare(&result, &sys);
        let text = describe(&result, &sys);
        assert!(cmp.missing.is_empty() && cmp.spurious.is_empty(), "{text}");
        for &(_, _, df, dz, mac) in &cmp.matched {
            assert!(df < 1e-6 && dz < 1e-6 && mac > 1.0 - 1e-9, "{text}");
        }
    }
}

/// The target: two free decays with 1 % noise (σ = 1 % of each channel's
/// RMS) of the 5-mode system seen by 3 displacement sensors, 60 s at 50 Hz:
/// f within 0.1 %, ζ within 3 % (relative), at most one spurious mode.
#[test]
fn era_recovers_five_modes_from_two_noisy_free_decays() {
    let sys = five_modes();
    let ex = experiments(vec![
        sys.free_decay(&[1.0, 0.8, -0.6, 0.5, 0.4], 3000, 0.01, 11),
        sys.free_decay(&[-0.5, 1.0, 0.7, -0.6, 0.5], 3000, 0.01, 12),
    ]);
    let result = era(&ex, &["y1", "y2", "y3"], &OmaParams::standard(40, 3)).unwrap();
    let cmp = compare(&result, &sys);
    let text = describe(&result, &sys);
    assert!(cmp.missing.is_empty(), "{text}");
    assert!(cmp.spurious.len() <= 1, "{text}");
    for &(_, _, df, dz, mac) in &cmp.matched {
        assert!(df < 1e-3 && dz < 0.03 && mac > 0.99, "{text}");
    }
    assert_errors_within_bootstrap(&result, &sys, &cmp);
}

/// The target: one hour at 50 Hz of white-noise response with 2 % noise:
/// f within 0.5 %, ζ within 25 %, at most one spurious mode; every mode
/// carries a bootstrap σ.
#[test]
fn ssi_cov_recovers_five_modes_from_one_hour_of_ambient_response() {
    let sys = five_modes();
    let ex = experiments(vec![sys.ambient(180_000, 0.02, 21)]);
    let result = ssi_cov(&ex, &["y1", "y2", "y3"], &[], &OmaParams::standard(40, 3)).unwrap();
    let cmp = compare(&result, &sys);
    let text = describe(&result, &sys);
    assert!(cmp.missing.is_empty(), "{text}");
    assert!(cmp.spurious.len() <= 1, "{text}");
    for &(_, i, df, dz, mac) in &cmp.matched {
        assert!(df < 5e-3 && dz < 0.25 && mac > 0.95, "{text}");
        let m = &result.modes[i];
        assert!(
            m.std_frequency_hz.is_some() && m.std_damping_ratio.is_some(),
            "{text}"
        );
    }
    assert_errors_within_bootstrap(&result, &sys, &cmp);
}

/// The bootstrap σ is calibrated: every error of f and ζ within 4σ (for a
/// calibrated Gaussian estimate each fails with probability 6e-5, all ten
/// pass with 99.9 %; a σ underestimated 4× would fail most of them).
fn assert_errors_within_bootstrap(result: &OmaResult, sys: &ModalSystem, cmp: &Comparison) {
    for &(e, i, _, _, _) in &cmp.matched {
        let m = &result.modes[i];
        let (f, z) = sys.modes[e];
        let (sf, sz) = (m.std_frequency_hz.unwrap(), m.std_damping_ratio.unwrap());
        assert!(
            (m.frequency_hz - f).abs() < 4.0 * sf && (m.damping_ratio - z).abs() < 4.0 * sz,
            "{}",
            describe(result, sys)
        );
    }
}

/// SSI-COV is consistent: at the true order the error falls as the record
/// grows. Squared relative errors of f and ζ summed over the 5 modes fall
/// like 1/N; over a 16× longer record the expected ratio is 16, and a ratio
/// below 8 has a probability of about 0.1 % (F(10, 10) distribution); the
/// long record is within a quarter of the targets' tolerances.
#[test]
fn ssi_cov_converges_to_the_exact_modes_as_the_record_grows() {
    let sys = five_modes();
    let error = |minutes: usize, seed: u64| {
        let n = minutes * 60 * 50;
        let ex = experiments(vec![sys.ambient(n, 0.02, seed)]);
        let mut params = OmaParams::standard(10, 3);
        params.selection = Selection::Order(10);
        params.bootstrap = BootstrapParams::none();
        let result = ssi_cov(&ex, &["y1", "y2", "y3"], &[], &params).unwrap();
        let cmp = compare(&result, &sys);
        assert!(cmp.missing.is_empty(), "{}", describe(&result, &sys));
        let e: f64 = cmp
            .matched
            .iter()
            .map(|&(_, _, df, dz, _)| (df / 5e-3).powi(2) + (dz / 0.25).powi(2))
            .sum();
        (e, cmp)
    };
    let (short, _) = error(4, 31);
    let (long, cmp) = error(64, 32);
    assert!(long < short / 8.0, "short {short:.4}, long {long:.4}");
    for &(_, _, df, dz, _) in &cmp.matched {
        assert!(df < 5e-3 && dz < 0.25, "df {df:.2e} dz {dz:.3}");
    }
}

/// MPC and MPD of shapes whose complexity is known: a real shape (any
/// complex scaling) is 1 and 0°; a circular one (φ = [1, i]) is 0 and 45°
/// (each entry 45° off the best line).
#[test]
fn mpc_and_mpd_of_real_and_circular_shapes() {
    let rot = C64::new(0.6, 0.8);
    let real: Vec<C64> = [1.0, -0.5, 0.25].iter().map(|&v| rot * v).collect();
    assert!((mpc(&real) - 1.0).abs() < 1e-12);
    assert!(mpd_deg(&real).abs() < 1e-9);
    let circular = [C64::new(1.0, 0.0), C64::new(0.0, 1.0)];
    assert!(mpc(&circular).abs() < 1e-12);
    assert!((mpd_deg(&circular) - 45.0).abs() < 1e-9);
}

fn record(values: Vec<f64>) -> Record {
    Record::from_sample_major(
        vec![Channel::new("a", "m"), Channel::new("b", "m")],
        0.02,
        0.0,
        values,
    )
    .unwrap()
}

/// Bad requests and records are typed errors naming the channel (a
/// non-finite sample cannot reach the methods: `Record` rejects it).
#[test]
fn bad_records_and_requests_are_typed_errors() {
    let sys = three_modes();
    let good = sys.free_decay(&[1.0, 0.5, 0.5], 600, 0.0, 1);
    let params = OmaParams::standard(8, 2);
    let ex = experiments(vec![record(good.as_slice().to_vec())]);
    assert!(matches!(
        era(&ex, &["a", "c"], &params),
        Err(Error::Capture(_))
    ));
    assert!(matches!(
        ssi_cov(&ex, &["a"], &["b"], &OmaParams::standard(2, 1)),
        Err(Error::Invalid(_))
    ));
    let mut constant = good.as_slice().to_vec();
    for k in 0..600 {
        constant[2 * k] = 3.0;
    }
    assert!(matches!(
        era(&experiments(vec![record(constant)]), &["a", "b"], &params),
        Err(Error::ConstantChannel { channel, .. }) if channel == "a"
    ));
    let short = record(good.as_slice()[..2 * 10].to_vec());
    assert!(matches!(
        era(&experiments(vec![short]), &["a", "b"], &params),
        Err(Error::TooShort { samples: 10, .. })
    ));
    let mut too_high = params.clone();
    too_high.diagram.max_order = 100;
    assert!(matches!(
        era(&ex, &["a", "b"], &too_high),
        Err(Error::Invalid(_))
    ));
}

/// Per exact mode of `sys`: (mean reported bootstrap σ_f, σ_ζ) and
/// (standard deviation of f, ζ over the seeds), `run(seed)` for each seed.
fn calibration(
    sys: &ModalSystem,
    seeds: std::ops::Range<u64>,
    run: impl Fn(u64) -> OmaResult,
) -> Vec<([f64; 2], [f64; 2])> {
    let m = sys.modes.len();
    let mut reported = vec![[0.0; 2]; m];
    let mut values = vec![[Vec::new(), Vec::new()]; m];
    let n = seeds.end - seeds.start;
    for seed in seeds {
        let result = run(seed);
        let cmp = compare(&result, sys);
        assert!(cmp.missing.is_empty(), "{}", describe(&result, sys));
        for &(e, i, _, _, _) in &cmp.matched {
            let md = &result.modes[i];
            reported[e][0] += md.std_frequency_hz.unwrap() / n as f64;
            reported[e][1] += md.std_damping_ratio.unwrap() / n as f64;
            values[e][0].push(md.frequency_hz);
            values[e][1].push(md.damping_ratio);
        }
    }
    let spread = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    reported
        .into_iter()
        .zip(values)
        .map(|(r, v)| (r, [spread(&v[0]), spread(&v[1])]))
        .collect()
}

/// The bootstrap σ is calibrated: over 20 noise seeds (the 3-mode system
/// seen by 2 sensors, 2 % noise; ERA on one 1000-sample free decay,
/// SSI-COV on 5 minutes of ambient response at 50 Hz; the true order, 50
/// resamples each), the mean reported σ_f and σ_ζ of every mode lies
/// within a factor 2 of the standard deviation of f and ζ over the seeds.
/// The band: with 20 seeds the sample standard deviation is within
/// 0.53–1.52 of the true one with probability 99.8 % (χ² with 19 degrees
/// of freedom), so a calibrated σ passes every one of the 12 ratios; the
/// ERA bootstrap before the windowed noise estimate (1.2–3.9×) failed.
/// Measured: ERA 0.82–1.37, SSI-COV 0.83–1.89.
#[test]
fn era_and_ssi_cov_bootstrap_sigma_match_the_spread_over_noise_seeds() {
    let sys = three_modes();
    let params = {
        let mut params = OmaParams::standard(12, 2);
        params.selection = Selection::Order(6);
        params.bootstrap.n_resamples = 50;
        params
    };
    let era_cal = calibration(&sys, 100..120, |seed| {
        let ex = experiments(vec![sys.free_decay(&[1.0, 0.8, 0.6], 1000, 0.02, seed)]);
        era(&ex, &["y1", "y2"], &params).unwrap()
    });
    let ssi_cal = calibration(&sys, 200..220, |seed| {
        let ex = experiments(vec![sys.ambient(15_000, 0.02, seed)]);
        ssi_cov(&ex, &["y1", "y2"], &[], &params).unwrap()
    });
    for (method, cal) in [("ERA", era_cal), ("SSI-COV", ssi_cal)] {
        for (mode, (reported, spread)) in cal.iter().enumerate() {
            for q in 0..2 {
                let ratio = reported[q] / spread[q];
                assert!(
                    (0.5..=2.0).contains(&ratio),
                    "{method} mode {} {}: bootstrap σ {:.3e}, spread over seeds {:.3e} (ratio {ratio:.2})",
                    mode + 1,
                    ["f", "ζ"][q],
                    reported[q],
                    spread[q]
                );
            }
        }
    }
}
