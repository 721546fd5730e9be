//! The kernels: least-squares routes cross-checked, ZOH round trips, Nyquist
//! detection, near-singular data, output matrix, RK4 data, modal analysis,
//! MAC and Hungarian pairing (with property tests).

mod common;

use common::*;
use faer::{Mat, MatRef};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Channel, Recorder};
use rotorsid_ident::*;
use std::f64::consts::PI;

fn states_of(n: usize) -> Vec<String> {
    state_names(n)
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn the_three_least_squares_routes_agree_on_well_conditioned_data() {
    let n = 12;
    let sys = random_system(3, n);
    let rec = decay(&sys, &random_x0(3, n), 5000, 0.0, 0.0, 0);
    let z = MatRef::from_column_major_slice(rec.as_slice(), n, 5000);
    let (x, y) = (z.subcols(0, 4999), z.subcols(1, 4999));
    let mut sols = Vec::new();
    for method in [
        LsqMethod::Qr,
        LsqMethod::Householder,
        LsqMethod::NormalEquations,
    ] {
        let p = LsqParams {
            method,
            max_condition: 1e12,
            rank: None,
        };
        let s = least_squares(x, y, &p).unwrap();
        sols.push(s);
    }
    assert_eq!(sols[0].route, SolveRoute::CholeskyQr2);
    assert_eq!(sols[1].route, SolveRoute::Householder);
    assert_eq!(sols[2].route, SolveRoute::NormalEquations);
    let cond = sols[0].condition_number;
    for s in &sols {
        // Same singular values (of R from three factorizations) to κ·u relative.
        for (a, b) in s.singular_values.iter().zip(&sols[1].singular_values) {
            assert!(
                (a - b).abs() <= 1e-12 * cond * sols[1].singular_values[0],
                "{a} vs {b}"
            );
        }
        // Noise-free data: every route recovers A_d to ≲ κ² u (normal
        // equations) and κ u (QR routes).
        let e = max_abs_diff(s.matrix.as_ref(), sys.a_d.as_ref());
        assert!(
            e < 1e-14 * cond * cond + 1e-12,
            "{:?}: error {e}, κ {cond}",
            s.route
        );
    }
}

#[test]
fn qr_is_more_accurate_than_normal_equations_on_ill_conditioned_data() {
    // Two states nearly proportional: κ(X) ≈ 1e5..1e6 (the study saw 1e4–1e5).
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let n = 4;
    let sys = build(
        vec![(0.5, 0.01), (3.0, 0.02)],
        vec![],
        similarity(&mut rng, n),
        5e-4,
    );
    let rec = decay(&sys, &[1.0, 0.2, -0.4, 0.7], 20_000, 0.0, 0.0, 0);
    let z = MatRef::from_column_major_slice(rec.as_slice(), n, 20_000);
    // Scale-mix the states so that X is ill-conditioned: x' = M x, A' = M A M⁻¹.
    // ε = 3e-5 gives κ ≈ 1.5e5 (CholeskyQR2 range), 3e-6 gives κ ≈ 1.5e6 (Householder).
    for (eps, expected_route) in [
        (3e-5, SolveRoute::CholeskyQr2),
        (3e-6, SolveRoute::Householder),
    ] {
        let m = Mat::<f64>::from_fn(n, n, |i, j| match (i, j) {
            (0, 0) => 1.0,
            (1, 0) => 1.0,
            (1, 1) => eps,
            (i, j) if i == j => 1.0,
            _ => 0.0,
        });
        let zm = &m * z;
        let minv = Mat::<f64>::from_fn(n, n, |i, j| match (i, j) {
            (0, 0) => 1.0,
            (1, 0) => -1.0 / eps,
            (1, 1) => 1.0 / eps,
            (i, j) if i == j => 1.0,
            _ => 0.0,
        });
        let a_true = &m * &sys.a_d * &minv;
        let (x, y) = (
            zm.as_ref().subcols(0, 19_999),
            zm.as_ref().subcols(1, 19_999),
        );
        let solve = |method| {
            let s = least_squares(
                x,
                y,
                &LsqParams {
                    method,
                    max_condition: 1e14,
                    rank: None,
                },
            )
            .unwrap();
            let err = max_abs_diff(s.matrix.as_ref(), a_true.as_ref())
                / max_abs_diff(a_true.as_ref(), Mat::<f64>::zeros(n, n).as_ref());
            (s.condition_number, err, s.route)
        };
        let (cond, e_qr, route) = solve(LsqMethod::Qr);
        let (_, e_hh, _) = solve(LsqMethod::Householder);
        let (_, e_ne, _) = solve(LsqMethod::NormalEquations);
        eprintln!(
            "κ = {cond:.2e}: relative error QR ({route:?}) {e_qr:.2e}, Householder {e_hh:.2e}, normal equations {e_ne:.2e}"
        );
        assert_eq!(route, expected_route);
        assert!(cond > 1e5, "κ {cond}");
        // Stable routes: error ≲ κ u (×100 margin); normal equations ≈ κ² u, much larger.
        assert!(e_qr < 1e-15 * cond * 100.0, "QR error {e_qr}");
        assert!(e_hh < 1e-15 * cond * 100.0, "Householder error {e_hh}");
        assert!(
            e_ne > 10.0 * e_qr.max(e_hh),
            "normal equations {e_ne} vs QR {e_qr}"
        );
    }
}

#[test]
fn cholesky_qr2_hands_over_to_householder_above_its_range() {
    // Equilibrated κ ≈ 1e7 > 1e6: the Qr route must use Householder.
    let n = 3;
    let k = 3000;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let base: Vec<f64> = (0..2 * k).map(|_| rng.random::<f64>() - 0.5).collect();
    let x = Mat::<f64>::from_fn(n, k, |i, j| match i {
        0 => base[j],
        1 => base[k + j],
        _ => base[j] + 1e-7 * base[k + j] * ((j % 7) as f64 - 3.0),
    });
    let a = Mat::<f64>::from_fn(2, n, |i, j| (i + 2 * j) as f64 - 1.5);
    let y = &a * &x;
    let s = least_squares(
        x.as_ref(),
        y.as_ref(),
        &LsqParams {
            method: LsqMethod::Qr,
            max_condition: 1e12,
            rank: None,
        },
    )
    .unwrap();
    assert_eq!(
        s.route,
        SolveRoute::Householder,
        "κ = {:e}",
        s.condition_number
    );
    assert!(
        max_abs_diff(s.matrix.as_ref(), a.as_ref()) < 1e-6,
        "{:?}",
        s.matrix
    );
}

#[test]
fn two_identical_channels_give_a_clear_error_and_truncated_svd_then_works() {
    let n = 4;
    let sys = random_system(21, n);
    let rec = decay(&sys, &random_x0(21, n), 8000, 0.0, 0.0, 0);
    // Add a copy of x2 as channel "x2_copy".
    let mut channels = rec.channels().to_vec();
    channels.push(Channel::unitless("x2_copy"));
    let mut values = Vec::new();
    for k in 0..rec.n_samples() {
        values.extend_from_slice(rec.sample(k));
        values.push(rec.sample(k)[1]);
    }
    let rec2 =
        rotorsid_capture::Record::from_sample_major(channels, rec.dt(), 0.0, values).unwrap();
    let ex = experiments(vec![rec2]);
    let states = ["x1", "x2", "x3", "x4", "x2_copy"];
    let err = identify(&ex, &states, &IdentParams::standard(1e8)).unwrap_err();
    let msg = err.to_string();
    eprintln!("{msg}");
    match &err {
        Error::NearSingular {
            involved,
            condition_number,
            ..
        } => {
            assert!(*condition_number > 1e8);
            let names: Vec<&str> = involved
                .iter()
                .map(|i| i.name.as_deref().unwrap())
                .collect();
            assert_eq!(names, ["x2", "x2_copy"], "{msg}");
            assert!((involved[0].weight - 0.5).abs() < 1e-6);
        }
        other => panic!("expected NearSingular, got {other}"),
    }
    assert!(msg.contains("x2") && msg.contains("x2_copy") && msg.contains("truncated"));
    // Rank 4 (truncated SVD): the minimum-norm solution reproduces the data
    // and keeps every true mode.
    let mut params = IdentParams::standard(1e8);
    params.lsq.rank = Some(4);
    params.zoh.max_eigenvector_condition = 1e12;
    let lsq_only = {
        let z = rotorsid_capture::Record::select(&ex.records()[0], &states).unwrap();
        let zm = MatRef::from_column_major_slice(z.as_slice(), 5, z.n_samples());
        least_squares(zm.subcols(0, 7999), zm.subcols(1, 7999), &params.lsq).unwrap()
    };
    assert_eq!(lsq_only.rank, 4);
    // The reduced-rank A_d has the true eigenvalues plus one eigenvalue 0 (the
    // null direction x2 − x2_copy): check the discrete eigenvalues directly.
    let ev = lsq_only.matrix.eigenvalues().unwrap();
    let mut mags: Vec<f64> = ev.iter().map(|l| l.norm()).collect();
    mags.sort_by(f64::total_cmp);
    assert!(mags[0] < 1e-8, "null eigenvalue {}", mags[0]);
    let truth = sorted_modes(&sys);
    for &(f, z) in &truth {
        let wn = 2.0 * PI * f;
        let l = faer::c64::new(-z * wn, wn * (1.0 - z * z).sqrt());
        let ld = (l * sys.dt).exp();
        let best = ev
            .iter()
            .map(|e| (e - ld).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-9,
            "mode {f} Hz: discrete eigenvalue off by {best}"
        );
    }
}

#[test]
fn zoh_round_trip_and_log_of_exp() {
    for (seed, n) in [(1u64, 2usize), (2, 7), (3, 20), (4, 31)] {
        let sys = random_system(seed, n);
        let c = discrete_to_continuous(sys.a_d.as_ref(), sys.dt, &ZohParams::standard()).unwrap();
        // exp(log A_d) = A_d
        let back = continuous_to_discrete(c.a_c.as_ref(), sys.dt);
        let e = max_abs_diff(back.as_ref(), sys.a_d.as_ref());
        assert!(e < 1e-13, "n = {n}: round trip {e}");
        assert!(c.diagnostics.round_trip_error < 1e-13);
        // log(exp(A_c dt))/dt = A_c (A_d was built from the exact block exponential)
        let ea = max_abs_diff(c.a_c.as_ref(), sys.a_c.as_ref());
        let scale = max_abs_diff(sys.a_c.as_ref(), Mat::<f64>::zeros(n, n).as_ref());
        assert!(ea < 1e-9 * scale, "n = {n}: A_c error {ea} (scale {scale})");
        // Padé exponential vs the exact block exponential
        let ed = max_abs_diff(
            continuous_to_discrete(sys.a_c.as_ref(), sys.dt).as_ref(),
            sys.a_d.as_ref(),
        );
        assert!(ed < 1e-13, "n = {n}: exp error {ed}");
    }
}

#[test]
fn matrix_exp_of_a_rotation_generator_and_of_a_large_norm() {
    // exp([[0, θ], [−θ, 0]]) = [[cos θ, sin θ], [−sin θ, cos θ]], θ = 20 (needs scaling).
    let th = 20.0;
    let a = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => th,
        (1, 0) => -th,
        _ => 0.0,
    });
    let e = matrix_exp(a.as_ref());
    let (s, c) = f64::sin_cos(th);
    for (got, want) in [
        (e[(0, 0)], c),
        (e[(0, 1)], s),
        (e[(1, 0)], -s),
        (e[(1, 1)], c),
    ] {
        assert!((got - want).abs() < 1e-13, "{got} vs {want}");
    }
}

#[test]
fn a_mode_above_nyquist_is_detected() {
    // 1010 Hz sampled at 2 kHz aliases to 990 Hz with the discrete eigenvalue
    // at angle ≈ 0.99 π: reported, not turned into a wrong 990 Hz mode.
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let sys = build(
        vec![(3.0, 0.02), (1010.0, 0.001)],
        vec![],
        similarity(&mut rng, 4),
        5e-4,
    );
    let rec = decay(&sys, &random_x0(8, 4), 4000, 0.0, 0.0, 0);
    let nm = states_of(4);
    let err = identify(
        &experiments(vec![rec]),
        &refs(&nm),
        &IdentParams::standard(1e8),
    )
    .unwrap_err();
    match err {
        Error::AboveNyquist {
            fraction,
            nyquist_hz,
            ..
        } => {
            assert!(fraction > 0.98 && fraction < 1.0, "{fraction}");
            assert_eq!(nyquist_hz, 1000.0);
        }
        other => panic!("expected AboveNyquist, got {other}"),
    }
    // Exactly at Nyquist: a real negative discrete eigenvalue.
    let a_d = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => -0.9,
        (1, 1) => 0.99,
        _ => 0.0,
    });
    assert!(matches!(
        discrete_to_continuous(a_d.as_ref(), 5e-4, &ZohParams::standard()),
        Err(Error::AboveNyquist { .. })
    ));
    // A zero eigenvalue has no logarithm.
    let a_d = Mat::<f64>::from_fn(2, 2, |i, j| if i == 0 && j == 0 { 0.5 } else { 0.0 });
    assert!(matches!(
        discrete_to_continuous(a_d.as_ref(), 5e-4, &ZohParams::standard()),
        Err(Error::ZeroEigenvalue { .. })
    ));
    // A defective A_d (Jordan block) trips the eigenvector guard.
    let a_d = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) | (1, 1) => 0.99,
        (0, 1) => 1.0,
        _ => 0.0,
    });
    assert!(matches!(
        discrete_to_continuous(a_d.as_ref(), 5e-4, &ZohParams::standard()),
        Err(Error::LogarithmUnreliable { .. })
    ));
}

#[test]
fn output_matrix_is_recovered_exactly() {
    let n = 6;
    let sys = random_system(33, n);
    let rec = decay(&sys, &random_x0(33, n), 6000, 0.0, 0.0, 0);
    // Outputs y = C x (3 "hinge positions").
    let c_true = Mat::<f64>::from_fn(3, n, |i, j| {
        ((i * 7 + j * 3) % 5) as f64 - 2.0 + 0.1 * j as f64
    });
    let mut channels = rec.channels().to_vec();
    for name in ["px", "py", "pz"] {
        channels.push(Channel::new(name, "m"));
    }
    let mut values = Vec::new();
    for k in 0..rec.n_samples() {
        let x = rec.sample(k);
        values.extend_from_slice(x);
        for i in 0..3 {
            values.push((0..n).map(|j| c_true[(i, j)] * x[j]).sum());
        }
    }
    let full =
        rotorsid_capture::Record::from_sample_major(channels, rec.dt(), 0.0, values).unwrap();
    let ex = experiments(vec![full]);
    let nm = states_of(n);
    let model = identify(&ex, &refs(&nm), &IdentParams::standard(1e8)).unwrap();
    let out = identify_outputs(&ex, &model, &["px", "py", "pz"], &LsqParams::qr(1e8)).unwrap();
    let e = max_abs_diff(out.c.as_ref(), c_true.as_ref());
    assert!(e < 1e-12, "C error {e}");
    for (&v, &vs) in out.vaf_percent.iter().zip(&out.vaf_simulated_percent) {
        assert!(v > 99.9999999 && vs > 99.999, "VAF {v}, simulated {vs}");
    }
}

/// Free vibration of a 2-DOF spring–mass–damper chain, integrated with RK4.
struct TwoDof;
impl rotorsid_integrate::System for TwoDof {
    fn dim(&self) -> usize {
        4
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        let (k1, k2, c) = (400.0, 900.0, 0.6);
        dxdt[0] = x[2];
        dxdt[1] = x[3];
        dxdt[2] = -(k1 + k2) * x[0] + k2 * x[1] - c * x[2];
        dxdt[3] = k2 * x[0] - k2 * x[1] - c * x[3];
    }
}

#[test]
fn rk4_decay_recorded_by_the_recorder_gives_the_rk4_eigenvalues() {
    // Identification of RK4 output recovers the RK4 map, whose eigenvalues
    // are R(λ h) with R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 (exact linear data).
    use rotorsid_integrate::{Rk4Params, Rk4Work, jacobian_central, rk4_integrate};
    let mut sys = TwoDof;
    let h = 5e-4;
    let n_steps = 8000;
    let mut rec = Recorder::new(
        ["q1", "q2", "q1dot", "q2dot"]
            .iter()
            .map(|s| Channel::unitless(*s))
            .collect(),
        h,
        0.0,
        n_steps + 1,
    )
    .unwrap();
    let mut x = [0.01, -0.02, 0.0, 0.1];
    let mut work = Rk4Work::new(4);
    let params = Rk4Params {
        dt: h,
        n_steps,
        observe_every: 1,
        bound: None,
    };
    rk4_integrate(&mut sys, &mut work, &params, 0.0, &mut x, |_, _, t, x| {
        rec.push(t, x)
    })
    .unwrap();
    let record = rec.finish().unwrap();
    assert_eq!(record.n_samples(), n_steps + 1);
    let ex = experiments(vec![record]);
    let mut p = IdentParams::standard(1e8);
    p.displacements = Some(vec!["q1".into(), "q2".into()]);
    p.groups = vec![
        ("left".into(), vec!["q1".into()]),
        ("right".into(), vec!["q2".into()]),
    ];
    let model = identify(&ex, &["q1", "q2", "q1dot", "q2dot"], &p).unwrap();
    let jac = jacobian_central(&mut sys, 0.0, &[0.0; 4], 1e-6);
    let a_c = Mat::<f64>::from_fn(4, 4, |i, j| jac[i * 4 + j]);
    let exact = modal_analysis(a_c.as_ref(), &ModalParams::named(vec![])).unwrap();
    let r = |z: faer::c64| {
        let one = faer::c64::new(1.0, 0.0);
        one + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0
    };
    for (m, e) in model.modal.modes.iter().zip(&exact.modes) {
        let want = r(e.eigenvalue * h);
        let got = (m.eigenvalue * h).exp();
        assert!((got - want).norm() < 1e-10, "{got} vs {want}");
        // And close to the exact continuous mode (RK4 error (ωh)⁴-small).
        assert!((m.frequency_hz - e.frequency_hz).abs() / e.frequency_hz < 1e-7);
        // Mode shape: displacement part largest entry 1 at zero phase.
        let d = m.shape[m.dominant_state];
        assert!((d.re - 1.0).abs() < 1e-12 && d.im.abs() < 1e-12);
        assert!(m.dominant_state < 2);
        let total: f64 = m.participation.iter().map(|p| p.1).sum();
        assert!((total - 1.0).abs() < 1e-12);
        assert_eq!(
            m.label,
            m.participation
                .iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap()
                .0
        );
        // Shapes agree with the exact Jacobian's (MAC = 1).
        assert!(mac(&m.shape, &e.shape) > 1.0 - 1e-8);
    }
    assert!(model.fit.vaf_percent.iter().all(|&v| v > 99.99999));
}

#[test]
fn modal_analysis_of_a_known_matrix() {
    // One oscillator (2 Hz, ζ = 0.05) in [q, q̇] plus a real inflow-like mode −3 1/s.
    let wn = 2.0 * PI * 2.0;
    let z = 0.05;
    let a = Mat::<f64>::from_fn(3, 3, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, 0) => -wn * wn,
        (1, 1) => -2.0 * z * wn,
        (2, 2) => -3.0,
        (2, 0) => 0.5,
        _ => 0.0,
    });
    let mut p = ModalParams::named(vec!["q".into(), "qdot".into(), "a".into()]);
    p.displacements = Some(vec![0]);
    let m = modal_analysis(a.as_ref(), &p).unwrap();
    assert_eq!(m.modes.len(), 1);
    assert_eq!(m.real_modes.len(), 1);
    let mode = &m.modes[0];
    assert!((mode.frequency_hz - 2.0).abs() < 1e-12);
    assert!((mode.damping_ratio - z).abs() < 1e-12);
    assert!((mode.damped_frequency_hz - 2.0 * (1.0 - z * z).sqrt()).abs() < 1e-12);
    assert_eq!(mode.label, "q");
    // q̇ = λ q for the shape normalized on q.
    assert!((mode.shape[1] - mode.eigenvalue).norm() < 1e-9);
    assert!((m.real_modes[0].eigenvalue + 3.0).abs() < 1e-12);
    assert_eq!(m.real_modes[0].label, "a");
}

fn random_shape(rng: &mut ChaCha8Rng, n: usize) -> Vec<faer::c64> {
    (0..n)
        .map(|_| faer::c64::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5))
        .collect()
}

fn brute_force_min(cost: &Mat<f64>) -> f64 {
    // rows ≤ cols, all injective maps
    fn rec(cost: &Mat<f64>, row: usize, used: &mut Vec<bool>) -> f64 {
        if row == cost.nrows() {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for j in 0..cost.ncols() {
            if !used[j] {
                used[j] = true;
                best = best.min(cost[(row, j)] + rec(cost, row + 1, used));
                used[j] = false;
            }
        }
        best
    }
    rec(cost, 0, &mut vec![false; cost.ncols()])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn hungarian_is_optimal(seed in 0u64..10_000, rows in 1usize..6, extra in 0usize..3) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let cols = rows + extra;
        let cost = Mat::<f64>::from_fn(rows, cols, |_, _| rng.random::<f64>());
        let assign = hungarian(cost.as_ref());
        let mut used = vec![false; cols];
        let mut total = 0.0;
        for (i, j) in assign.iter().enumerate() {
            let j = j.unwrap();
            prop_assert!(!used[j]);
            used[j] = true;
            total += cost[(i, j)];
        }
        prop_assert!((total - brute_force_min(&cost)).abs() < 1e-12);
        // Transposed (more rows than columns): same optimum.
        let t = cost.transpose().to_owned();
        let assign_t = hungarian(t.as_ref());
        let total_t: f64 = assign_t.iter().enumerate().filter_map(|(i, j)| j.map(|j| t[(i, j)])).sum();
        prop_assert!((total_t - total).abs() < 1e-12);
    }

    #[test]
    fn mac_is_a_normalized_invariant(seed in 0u64..10_000, n in 1usize..12, re in -3.0f64..3.0, im in -3.0f64..3.0) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let a = random_shape(&mut rng, n);
        let b = random_shape(&mut rng, n);
        let m = mac(&a, &b);
        prop_assert!((0.0..=1.0 + 1e-12).contains(&m));
        prop_assert!((m - mac(&b, &a)).abs() < 1e-12);
        let s = faer::c64::new(re, im);
        prop_assume!(s.norm() > 1e-3);
        let scaled: Vec<_> = a.iter().map(|&v| v * s).collect();
        prop_assert!((mac(&a, &scaled) - 1.0).abs() < 1e-12);
        prop_assert!((mac(&scaled, &b) - m).abs() < 1e-9);
    }

    #[test]
    fn pairing_recovers_a_shuffled_mode_set(seed in 0u64..10_000, n in 2usize..7) {
        let sys = random_system(seed, 2 * n);
        let p = ModalParams::named(vec![]);
        let a = modal_analysis(sys.a_c.as_ref(), &p).unwrap().modes;
        let mut b = a.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 1);
        for i in (1..b.len()).rev() {
            b.swap(i, rng.random_range(0..=i));
        }
        for pair in pair_modes(&a, &b, &PairParams { frequency_weight: 1.0 }) {
            prop_assert_eq!(a[pair.a].frequency_hz, b[pair.b].frequency_hz);
            prop_assert!((pair.mac - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn modes_are_invariant_under_a_change_of_state_coordinates(seed in 0u64..10_000, n in 2usize..9) {
        // A_c and T A_c T⁻¹ have the same f and ζ; ZOH commutes with similarity.
        let sys = random_system(seed, n);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 77);
        let t = similarity(&mut rng, n);
        let t_inv = faer::linalg::solvers::DenseSolveCore::inverse(&t.partial_piv_lu());
        let a2 = &t * &sys.a_c * &t_inv;
        let p = ModalParams::named(vec![]);
        let m1 = modal_analysis(sys.a_c.as_ref(), &p).unwrap();
        let m2 = modal_analysis(a2.as_ref(), &p).unwrap();
        prop_assert_eq!(m1.modes.len(), m2.modes.len());
        for (x, y) in m1.modes.iter().zip(&m2.modes) {
            prop_assert!((x.frequency_hz - y.frequency_hz).abs() < 1e-9 * x.frequency_hz);
            prop_assert!((x.damping_ratio - y.damping_ratio).abs() < 1e-9);
        }
        let ad2 = &t * &sys.a_d * &t_inv;
        let c = discrete_to_continuous(ad2.as_ref(), sys.dt, &ZohParams::standard()).unwrap();
        let e = max_abs_diff(c.a_c.as_ref(), a2.as_ref());
        let scale = max_abs_diff(a2.as_ref(), Mat::<f64>::zeros(n, n).as_ref());
        prop_assert!(e < 1e-8 * scale, "A_c error {} of {}", e, scale);
    }

    #[test]
    fn least_squares_recovers_random_maps(seed in 0u64..10_000, n in 1usize..10, p in 1usize..6) {
        // B X = Y exactly, X random: every route recovers B.
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let k = 3 * n + 5;
        let x = Mat::<f64>::from_fn(n, k, |_, _| rng.random::<f64>() - 0.5);
        let b = Mat::<f64>::from_fn(p, n, |_, _| rng.random::<f64>() - 0.5);
        let y = &b * &x;
        for method in [LsqMethod::Qr, LsqMethod::Householder, LsqMethod::NormalEquations] {
            let s = least_squares(x.as_ref(), y.as_ref(), &LsqParams { method, max_condition: 1e10, rank: None }).unwrap();
            prop_assert!(max_abs_diff(s.matrix.as_ref(), b.as_ref()) < 1e-8 * s.condition_number.max(1.0));
            prop_assert!(s.singular_values.windows(2).all(|w| w[0] >= w[1]));
        }
    }
}

#[test]
fn a_condition_limit_below_one_is_an_invalid_request() {
    // Well-conditioned data (a rotation): any limit >= 1 that is above κ works;
    // a limit below 1 or NaN can never be met and is refused as a request.
    let x = Mat::<f64>::from_fn(2, 20, |i, k| ((k as f64) * 0.3 + i as f64 * 1.1).sin());
    let y = Mat::<f64>::from_fn(2, 20, |i, k| x[(1 - i, k)]);
    assert!(least_squares(x.as_ref(), y.as_ref(), &LsqParams::qr(1e8)).is_ok());
    for limit in [0.5, 0.0, -1.0, f64::NAN] {
        let err = least_squares(x.as_ref(), y.as_ref(), &LsqParams::qr(limit)).unwrap_err();
        assert!(
            matches!(err, Error::Invalid(_)) && err.to_string().contains("max_condition"),
            "{limit}: {err}"
        );
    }
}
