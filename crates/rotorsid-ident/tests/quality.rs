//! The quality verdict (`assess_modes`): participation of a mode-shaped
//! record, the block wild bootstrap σ against the Monte-Carlo spread over
//! noise seeds, the early/late shift of a hardening (Duffing) oscillator,
//! and the comparison with a reference mode.

mod common;

use common::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Channel, Recorder};
use rotorsid_ident::{IdentParams, QualityParams, Verdict, assess_modes, identify};

fn names4() -> Vec<String> {
    state_names(4)
}

/// Column `j` of the similarity (`A_c = T J T⁻¹`, mode k in columns 2k, 2k+1)
/// recovered from `A_d`'s eigenvectors is not needed: `T e_j` is
/// `A_c`-invariant per block, so `x0 = T e_{2k}` excites mode k alone.
fn mode_state(sys: &TrueSystem, t: &faer::Mat<f64>, k: usize) -> Vec<f64> {
    (0..sys.n()).map(|i| t[(i, 2 * k)]).collect()
}

/// Noise-free records, each released along one true mode: every mode's
/// participation is its record's share (one record: 1 to 1e-9), the σ and
/// the early/late shift vanish to round-off, and both modes are good.
#[test]
fn noise_free_mode_shaped_records_are_good_with_full_participation() {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let t = similarity(&mut rng, 4);
    let sys = build(vec![(1.2, 0.02), (7.0, 0.05)], vec![], t.clone(), 5e-4);
    let nm = names4();
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    // one record along mode 1 only, then one per mode
    let only1 = experiments(vec![decay(
        &sys,
        &mode_state(&sys, &t, 0),
        8000,
        0.0,
        0.0,
        0,
    )]);
    let both = experiments(vec![
        decay(&sys, &mode_state(&sys, &t, 0), 8000, 0.0, 0.0, 0),
        decay(&sys, &mode_state(&sys, &t, 1), 4000, 0.0, 0.0, 0),
    ]);
    let q = QualityParams::standard();
    // one record with only mode 1 cannot identify mode 2: only test mode 1's share
    let m1 = identify(&both, &states, &params).unwrap();
    let qual = assess_modes(&both, &m1, &params, &q).unwrap();
    assert_eq!(qual.len(), 2);
    for (m, qm) in m1.modal.modes.iter().zip(&qual) {
        assert!(qm.participation > 0.05 && qm.participation < 0.95, "{qm:?}");
        assert!(
            qm.std_frequency_hz.unwrap() < 1e-9 * m.frequency_hz,
            "{qm:?}"
        );
        assert!(qm.std_damping_ratio.unwrap() < 1e-9, "{qm:?}");
        assert!(qm.amplitude_shift_frequency.unwrap().abs() < 1e-9, "{qm:?}");
        assert!(qm.amplitude_shift_damping.unwrap().abs() < 1e-9, "{qm:?}");
        assert_eq!(qm.verdict, Verdict::Good, "{qm:?}");
        assert!(qm.reasons.is_empty());
    }
    let shares: f64 = qual.iter().map(|q| q.participation).sum();
    assert!((shares - 1.0).abs() < 1e-9, "shares sum to {shares}");
    // the one-mode record: the model identified from both, assessed on it
    let on_one = assess_modes(
        &only1,
        &m1,
        &params,
        &QualityParams {
            n_resamples: 0,
            ..q
        },
    );
    // the model's states are the same; the share of mode 1 in that record is 1
    let on_one = on_one.unwrap();
    assert!(
        (on_one[0].participation - 1.0).abs() < 1e-9,
        "{:?}",
        on_one[0]
    );
    assert!(on_one[1].participation < 1e-9, "{:?}", on_one[1]);
    assert_eq!(on_one[1].verdict, Verdict::Poor, "{:?}", on_one[1]);
}

/// A decay driven by white equation noise, `x_{k+1} = A_d x_k + w_k`
/// (`w_k` Gaussian, 1e-3 per state), from `x0`.
fn driven_decay(
    sys: &TrueSystem,
    x0: &[f64],
    n_samples: usize,
    seed: u64,
) -> rotorsid_capture::Record {
    use rand::Rng;
    let n = sys.n();
    let names = names4();
    let mut rec = Recorder::new(
        names.iter().map(|s| Channel::unitless(s.clone())).collect(),
        sys.dt,
        0.0,
        n_samples,
    )
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut x = x0.to_vec();
    let mut next = vec![0.0; n];
    for k in 0..n_samples {
        rec.push(k as f64 * sys.dt, &x);
        for (i, v) in next.iter_mut().enumerate() {
            let u1: f64 = rng.random::<f64>().max(1e-300);
            let u2: f64 = rng.random();
            let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            *v = (0..n).map(|j| sys.a_d[(i, j)] * x[j]).sum::<f64>() + 1e-3 * g;
        }
        std::mem::swap(&mut x, &mut next);
    }
    rec.finish().unwrap()
}

/// White equation noise (the setting where least squares is unbiased and
/// the residuals are the noise), 16 seeds: the mean dependent wild
/// bootstrap σ of f and ζ is within a factor 3 of the standard deviation of
/// the estimates over the seeds. That factor is the accuracy claimed for σ
/// (docs/theory.md), not a sampling tolerance: measured, the ratios are
/// 0.88/0.92 (f/ζ) for the 1.2 Hz mode but 0.37/0.49 for the faster-decaying
/// 7 Hz mode, an understatement not yet explained. White *measurement*
/// noise: the next test.
#[test]
fn bootstrap_sigma_matches_the_spread_over_noise_seeds() {
    let sys = two_mode_system();
    let nm = names4();
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    let q = QualityParams::standard();
    let n_seeds = 16;
    let mut f = vec![Vec::new(); 2];
    let mut z = vec![Vec::new(); 2];
    let mut sf = [0.0; 2];
    let mut sz = [0.0; 2];
    for seed in 0..n_seeds {
        let rec = driven_decay(&sys, &[1.0, -0.5, 0.3, 0.8], 20_000, 2000 + seed);
        let ex = experiments(vec![rec]);
        let model = identify(&ex, &states, &params).unwrap();
        let qual = assess_modes(&ex, &model, &params, &q).unwrap();
        for k in 0..2 {
            f[k].push(model.modal.modes[k].frequency_hz);
            z[k].push(model.modal.modes[k].damping_ratio);
            sf[k] += qual[k].std_frequency_hz.unwrap() / n_seeds as f64;
            sz[k] += qual[k].std_damping_ratio.unwrap() / n_seeds as f64;
        }
    }
    let std = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    for k in 0..2 {
        let (rf, rz) = (sf[k] / std(&f[k]), sz[k] / std(&z[k]));
        eprintln!("mode {k}: bootstrap σ / seed spread: f {rf:.2}, ζ {rz:.2}");
        assert!((1.0 / 3.0..=3.0).contains(&rf), "mode {k}: f ratio {rf}");
        assert!((1.0 / 3.0..=3.0).contains(&rz), "mode {k}: ζ ratio {rz}");
    }
}

/// Mean bootstrap σ (f, ζ) of the two modes over `n_seeds` decays from `x0`
/// with white measurement noise `noise` (times each channel's RMS), against
/// the standard deviation of the estimates over the seeds, for each knot
/// spacing of `blocks`: per block length, per mode, (σ_f ratio, σ_ζ ratio).
fn measurement_noise_ratios(noise: f64, n_seeds: u64, blocks: &[usize]) -> Vec<[(f64, f64); 2]> {
    let sys = two_mode_system();
    let nm = names4();
    let states: Vec<&str> = nm.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    let mut f = vec![Vec::new(); 2];
    let mut z = vec![Vec::new(); 2];
    let mut sf = vec![[0.0; 2]; blocks.len()];
    let mut sz = vec![[0.0; 2]; blocks.len()];
    for seed in 0..n_seeds {
        let rec = decay(
            &sys,
            &[1.0, -0.5, 0.3, 0.8],
            20_000,
            0.0,
            noise,
            3000 + seed,
        );
        let ex = experiments(vec![rec]);
        let model = identify(&ex, &states, &params).unwrap();
        for k in 0..2 {
            f[k].push(model.modal.modes[k].frequency_hz);
            z[k].push(model.modal.modes[k].damping_ratio);
        }
        for (b, &block_len) in blocks.iter().enumerate() {
            let q = QualityParams {
                block_len,
                ..QualityParams::standard()
            };
            let qual = assess_modes(&ex, &model, &params, &q).unwrap();
            for k in 0..2 {
                sf[b][k] += qual[k].std_frequency_hz.unwrap() / n_seeds as f64;
                sz[b][k] += qual[k].std_damping_ratio.unwrap() / n_seeds as f64;
            }
        }
    }
    let std = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    (0..blocks.len())
        .map(|b| [0, 1].map(|k| (sf[b][k] / std(&f[k]), sz[b][k] / std(&z[k]))))
        .collect()
}

/// White MEASUREMENT noise (0.1 % of each channel's RMS), 16 seeds: the
/// calibration of the bootstrap σ where its assumption fails. The one-step
/// residual is then `e_k ≈ v_{k+1} − A v_k`, which correlates with its own
/// regressor `x_k = s_k + v_k` (errors in variables): `E[e_k x_kᵀ] ≈
/// −A Σ_v + (A − Â) x_k x_kᵀ`, a deterministic product that sums to zero
/// over the record (the normal equations) but not per block: it is
/// positive where the decay is large and negative where it has died out.
/// The wild bootstrap multiplies it by the random knots and so adds a
/// spurious variance `≈ Σ_b ‖Σ_{k∈b} E[e_k x_kᵀ]‖²`, which grows with the
/// knot spacing `B` (each block's sum grows as `B`, their number falls as
/// `1/B`: variance ∝ `B`). Measured (σ / spread, f and ζ): knots every
/// 2000 pairs (the standard) 0.96/3.9 for the 1.2 Hz mode, 0.45/8.6 for the
/// 7 Hz one; every 500 pairs 1.08/2.2 and 0.84/6.4. Asserted: σ_f within
/// the factor 3 claimed for σ; σ_ζ conservative (at least the spread over
/// the seeds, so noisy measurements err towards `uncertain`, never towards
/// a false `good`) and lower with a quarter of the knot spacing, as the
/// mechanism says (the fall is less than the factor 2 of a purely spurious
/// term: part of the excess is not from the block sums).
#[test]
fn bootstrap_sigma_under_measurement_noise_is_conservative_and_grows_with_the_knot_spacing() {
    let r = measurement_noise_ratios(1e-3, 16, &[2000, 500]);
    for (b, block) in [2000, 500].iter().enumerate() {
        for k in 0..2 {
            eprintln!(
                "knots every {block}: mode {k}: bootstrap σ / seed spread: f {:.2}, ζ {:.2}",
                r[b][k].0, r[b][k].1
            );
        }
    }
    for k in 0..2 {
        assert!(
            (1.0 / 3.0..=3.0).contains(&r[0][k].0),
            "mode {k}: σ_f ratio {}",
            r[0][k].0
        );
        assert!(r[0][k].1 >= 1.0, "mode {k}: σ_ζ ratio {}", r[0][k].1);
        assert!(r[1][k].1 < r[0][k].1, "mode {k}: {r:?}");
    }
}

/// A free decay of `q̈ + 2ζω q̇ + ω² (q + ε q³) = 0` (RK4, 1 ms, sampled at
/// 200 Hz) from q = 1 at rest, as a `[q, q̇]` record.
fn duffing(eps: f64) -> rotorsid_capture::Record {
    let (w, zeta, dt, every, n) = (std::f64::consts::TAU, 0.02, 1e-3, 5, 4000);
    let f = |x: [f64; 2]| {
        [
            x[1],
            -2.0 * zeta * w * x[1] - w * w * (x[0] + eps * x[0].powi(3)),
        ]
    };
    let mut rec = Recorder::new(
        vec![Channel::new("q", "m"), Channel::new("qd", "m/s")],
        dt * every as f64,
        0.0,
        n,
    )
    .unwrap();
    let mut x = [1.0, 0.0];
    for k in 0..n {
        rec.push(k as f64 * dt * every as f64, &x);
        for _ in 0..every {
            let k1 = f(x);
            let k2 = f([x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]]);
            let k3 = f([x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]]);
            let k4 = f([x[0] + dt * k3[0], x[1] + dt * k3[1]]);
            for i in 0..2 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    rec.finish().unwrap()
}

/// The hardening oscillator (ε = 0.2: at q = 1 the frequency is about
/// √(1 + ¾ε) − 1 ≈ 7 % higher) oscillates faster in the first half of the
/// record than in the second: the shift is positive and beyond the 1.5 %
/// tolerance, so the mode is not good and the reason says so; the linear
/// one (ε = 0) has no shift beyond RK4's 1e-9 and is good.
#[test]
fn a_hardening_oscillator_is_flagged_by_its_amplitude_shift() {
    let params = IdentParams::standard(1e8);
    let q = QualityParams::standard();
    for (eps, nonlinear) in [(0.0, false), (0.2, true)] {
        let ex = experiments(vec![duffing(eps)]);
        let model = identify(&ex, &["q", "qd"], &params).unwrap();
        let qual = assess_modes(&ex, &model, &params, &q).unwrap();
        assert_eq!(qual.len(), 1);
        let m = &qual[0];
        let shift = m.amplitude_shift_frequency.unwrap();
        eprintln!(
            "ε = {eps}: early/late shift {shift:+.3e}, {:?} {:?}",
            m.verdict, m.reasons
        );
        if nonlinear {
            assert!(shift > 0.015, "{m:?}");
            assert_ne!(m.verdict, Verdict::Good, "{m:?}");
            assert!(
                m.reasons.iter().any(|r| r.contains("amplitude-dependent")),
                "{m:?}"
            );
        } else {
            assert!(shift.abs() < 1e-6, "{m:?}");
            assert_eq!(m.verdict, Verdict::Good, "{m:?}");
        }
    }
}

/// Against a reference 2 % away in frequency the verdict turns poor and
/// names the frequency error; against itself it stays good.
#[test]
fn a_reference_comparison_outside_the_tolerance_is_poor() {
    let ex = experiments(vec![duffing(0.0)]);
    let params = IdentParams::standard(1e8);
    let q = QualityParams::standard();
    let model = identify(&ex, &["q", "qd"], &params).unwrap();
    let qual = assess_modes(&ex, &model, &params, &q).unwrap();
    let m = &model.modal.modes[0];
    let same = qual[0].clone().with_reference(m, 1.0, &q);
    assert_eq!(same.verdict, Verdict::Good, "{same:?}");
    let mut off = m.clone();
    off.frequency_hz *= 1.02;
    let judged = qual[0].clone().with_reference(&off, 0.99, &q);
    assert_eq!(judged.verdict, Verdict::Poor);
    assert!(judged.reasons[0].contains("f off the exact"), "{judged:?}");
    let r = judged.reference.unwrap();
    assert!((r.frequency_error - (1.0 / 1.02 - 1.0)).abs() < 1e-12);
}
