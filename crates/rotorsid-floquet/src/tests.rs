//! Tests of the Floquet analysis against analytic results, Liouville's formula, and periodic identification.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, c64};
use rotorsid_ident::{PeriodicParams, PeriodicSeries, identify_periodic, reconstruction_vaf};
use rotorsid_integrate::{Rk4Work, System, rk4_step};
use std::f64::consts::TAU;

use crate::*;

/// Damped Mathieu equation `q̈ + c q̇ + (δ + ε cos t) q = 0`, state `[q, q̇]`, `T = 2π`.
#[derive(Clone)]
struct Mathieu {
    delta: f64,
    epsilon: f64,
    c: f64,
}

impl PeriodicLinearSystem for Mathieu {
    fn dim(&self) -> usize {
        2
    }
    fn period(&self) -> f64 {
        TAU
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        a.copy_from_slice(&[0.0, 1.0, -(self.delta + self.epsilon * t.cos()), -self.c]);
    }
}

/// Two oscillators with periodic stiffness, periodic coupling and periodic
/// damping, `T = 2π`; state `[q1, q2, q̇1, q̇2]`. The trace of `A(t)` is
/// `−(c1 + c2) − c3 cos t`, so `det Φ = e^{−(c1+c2) T}` (Liouville).
#[derive(Clone)]
struct Coupled4 {
    c1: f64,
    c2: f64,
    c3: f64,
    w1: f64,
    w2: f64,
    a1: f64,
    a2: f64,
    b: f64,
}

impl Coupled4 {
    fn reference() -> Self {
        Self {
            c1: 0.05,
            c2: 0.08,
            c3: 0.04,
            w1: 0.7,
            w2: 1.6,
            a1: 0.1,
            a2: 0.15,
            b: 0.2,
        }
    }
}

impl PeriodicLinearSystem for Coupled4 {
    fn dim(&self) -> usize {
        4
    }
    fn period(&self) -> f64 {
        TAU
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        let (s, c) = t.sin_cos();
        #[rustfmt::skip]
        let m = [
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -(self.w1 * self.w1 + self.a1 * c), -self.b * s, -self.c1 - self.c3 * c, 0.0,
            -self.b * c, -(self.w2 * self.w2 + self.a2 * s), 0.0, -self.c2,
        ];
        a.copy_from_slice(&m);
    }
}

/// `ẋ = A(t) x` as an integrable [`System`].
struct AsSystem<S> {
    ltp: S,
    a: Vec<f64>,
}

impl<S: PeriodicLinearSystem> System for AsSystem<S> {
    fn dim(&self) -> usize {
        self.ltp.dim()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let n = x.len();
        self.ltp.state_matrix(t, &mut self.a);
        for i in 0..n {
            dxdt[i] = (0..n).map(|j| self.a[i * n + j] * x[j]).sum();
        }
    }
}

/// A noise-free free-decay record: `periods · N + 1` samples, RK4 with
/// `steps_per_sample` steps between samples, sample-major.
fn simulate<S: PeriodicLinearSystem + Clone>(
    ltp: &S,
    x0: &[f64],
    n_per: usize,
    periods: usize,
    steps_per_sample: usize,
) -> Vec<f64> {
    let n = ltp.dim();
    let mut sys = AsSystem {
        ltp: ltp.clone(),
        a: vec![0.0; n * n],
    };
    let mut work = Rk4Work::new(n);
    let dt = ltp.period() / (n_per * steps_per_sample) as f64;
    let mut x = x0.to_vec();
    let mut out = Vec::with_capacity((periods * n_per + 1) * n);
    out.extend_from_slice(&x);
    let mut step = 0usize;
    for _ in 0..periods * n_per {
        for _ in 0..steps_per_sample {
            // Time from the step count: no accumulated round-off, A(t) exactly periodic.
            rk4_step(&mut sys, &mut work, step as f64 * dt, dt, &mut x);
            step += 1;
        }
        out.extend_from_slice(&x);
    }
    out
}

fn params() -> FloquetParams {
    FloquetParams {
        n_harmonics: 3,
        marginal_tolerance: 1e-9,
        keep_periodic_shapes: true,
    }
}

fn exact_monodromy<S: PeriodicLinearSystem>(sys: &mut S) -> ContinuousMonodromy {
    monodromy_continuous(
        sys,
        &MonodromyParams {
            n_steps: 200,
            tolerance: 1e-13,
            max_halvings: 8,
        },
    )
    .unwrap()
}

fn det(m: &Mat<f64>) -> f64 {
    m.determinant()
}

/// Multipliers of a monodromy, sorted by modulus then argument.
fn multipliers_of(phi: &Mat<f64>) -> Vec<c64> {
    let mut mu = phi.eigenvalues().unwrap();
    mu.sort_by(|a, b| {
        b.norm()
            .total_cmp(&a.norm())
            .then(a.im.atan2(a.re).total_cmp(&b.im.atan2(b.re)))
    });
    mu
}

/// Identify the periodic model of `ltp` from `initial.len()` free decays of
/// `periods` periods at `n_per` samples per period.
fn identify<S: PeriodicLinearSystem + Clone>(
    ltp: &S,
    initial: &[Vec<f64>],
    n_per: usize,
    periods: usize,
    steps_per_sample: usize,
) -> (rotorsid_ident::PeriodicModel, Vec<f64>) {
    let data: Vec<Vec<f64>> = initial
        .iter()
        .map(|x0| simulate(ltp, x0, n_per, periods, steps_per_sample))
        .collect();
    let series: Vec<PeriodicSeries> = data
        .iter()
        .map(|d| PeriodicSeries::at_step_zero(d))
        .collect();
    let names: Vec<String> = (0..ltp.dim()).map(|i| format!("x{i}")).collect();
    let model = identify_periodic(
        &series,
        &names,
        &PeriodicParams {
            period_samples: n_per,
            lsq: rotorsid_ident::LsqParams::qr(1e10),
        },
    )
    .unwrap();
    let vaf = reconstruction_vaf(&model, &series);
    (model, vaf)
}

#[test]
fn fundamental_matrix_converges_at_fourth_order_and_obeys_liouville() {
    let mut m = Mathieu {
        delta: 0.6,
        epsilon: 0.3,
        c: 0.1,
    };
    let res = exact_monodromy(&mut m);
    let order = res.observed_order.unwrap();
    // RK4 is fourth order; the observed ratio of successive changes is 2^4 up to
    // higher-order terms and round-off.
    assert!((order - 4.0).abs() < 0.3, "observed order {order}");
    assert!(res.error_estimate <= 1e-13);
    // Liouville: det Φ = exp(∫ tr A) = e^{−cT}.
    let d = det(&res.monodromy);
    assert!((d - (-0.1 * TAU).exp()).abs() < 1e-12, "det {d}");

    let mut c4 = Coupled4::reference();
    let res = exact_monodromy(&mut c4);
    let d = det(&res.monodromy);
    let expected = (-(c4.c1 + c4.c2) * TAU).exp();
    assert!((d - expected).abs() < 1e-12, "det {d} vs {expected}");
    assert!((res.observed_order.unwrap() - 4.0).abs() < 0.3);
}

#[test]
fn discrete_product_of_one_sample_maps_equals_the_continuous_monodromy() {
    let mut c4 = Coupled4::reference();
    let exact = exact_monodromy(&mut c4);
    let a_k = discretize_periodic(&mut c4, 100, 40).unwrap();
    let phi = monodromy_discrete(&a_k).unwrap();
    let tm = transition_matrices(&a_k).unwrap();
    assert_eq!(tm.len(), 101);
    let mut err = 0.0f64;
    for i in 0..4 {
        for j in 0..4 {
            err = err.max((phi[(i, j)] - exact.monodromy[(i, j)]).abs());
            assert_eq!(phi[(i, j)], tm[100][(i, j)]);
        }
    }
    // 4000 RK4 steps per period (h = 1.6e-3): global error ~ h⁴ ≈ 1e-11.
    assert!(err < 1e-10, "error {err:e}");
}

/// Bisection of `f` on `[lo, hi]` (opposite signs) to an interval of `tol`.
fn bisect(mut lo: f64, mut hi: f64, tol: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change on [{lo}, {hi}]");
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if f(mid) * flo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn mathieu_first_tongue_boundaries_match_the_perturbation_series() {
    // Undamped: the boundaries of the first tongue are where tr Φ = −2
    // (a double multiplier −1); Rand, "Lecture notes on nonlinear
    // vibrations" (2012), ch. 6: δ = 1/4 ± ε/2 − ε²/8 ∓ ε³/32 + O(ε⁴).
    let epsilon = 0.05;
    let trace_plus_two = |delta: f64| {
        let mut m = Mathieu {
            delta,
            epsilon,
            c: 0.0,
        };
        let phi = exact_monodromy(&mut m).monodromy;
        phi[(0, 0)] + phi[(1, 1)] + 2.0
    };
    let lower = bisect(0.2, 0.25, 1e-11, trace_plus_two);
    let upper = bisect(0.25, 0.3, 1e-11, trace_plus_two);
    eprintln!("tongue: lower {lower:.10}, upper {upper:.10}");
    let series =
        |s: f64| 0.25 + s * epsilon / 2.0 - epsilon.powi(2) / 8.0 - s * epsilon.powi(3) / 32.0;
    // The neglected O(ε⁴) term: ε⁴ = 6.25e-6; allow one such unit.
    assert!(
        (lower - series(-1.0)).abs() < 6.25e-6,
        "lower {lower} vs {}",
        series(-1.0)
    );
    assert!(
        (upper - series(1.0)).abs() < 6.25e-6,
        "upper {upper} vs {}",
        series(1.0)
    );
}

#[test]
fn time_invariant_system_seen_as_periodic_gives_the_ordinary_frequencies() {
    // Four modes at 0.3, 0.8, 2.3 and 3.7 times the "rotor" frequency Ω = 2π
    // rad/s (T = 1 s): three of them above Ω/2 where ln μ / T folds.
    let ratios: [f64; 4] = [0.3, 0.8, 2.3, 3.7];
    let zetas: [f64; 4] = [0.02, 0.05, 0.01, 0.1];
    let omega = TAU;
    let n = 8;
    let mut d = Mat::<f64>::zeros(n, n);
    for (m, (&r, &z)) in ratios.iter().zip(&zetas).enumerate() {
        let wn = r * omega / (1.0 - z * z).sqrt();
        let (s, w) = (-z * wn, r * omega);
        d[(2 * m, 2 * m)] = s;
        d[(2 * m, 2 * m + 1)] = w;
        d[(2 * m + 1, 2 * m)] = -w;
        d[(2 * m + 1, 2 * m + 1)] = s;
    }
    // Mix by a well-conditioned similarity (deterministic pseudo-random entries).
    let t = Mat::<f64>::from_fn(n, n, |i, j| {
        (if i == j { 1.0 } else { 0.0 }) + 0.3 * ((1.7 * i as f64 + 3.1 * j as f64).sin())
    });
    let tinv = t.partial_piv_lu().inverse();
    let ac = &t * &d * &tinv;

    #[derive(Clone)]
    struct Constant(Mat<f64>);
    impl PeriodicLinearSystem for Constant {
        fn dim(&self) -> usize {
            self.0.nrows()
        }
        fn period(&self) -> f64 {
            1.0
        }
        fn state_matrix(&mut self, _t: f64, a: &mut [f64]) {
            let n = self.0.nrows();
            for i in 0..n {
                for j in 0..n {
                    a[i * n + j] = self.0[(i, j)];
                }
            }
        }
    }
    let n_per = 64;
    let mut sys = Constant(ac);
    let a_k = discretize_periodic(&mut sys, n_per, 64).unwrap();
    let exact = floquet_analysis(&a_k, 1.0 / n_per as f64, &params()).unwrap();
    // Identified from three free decays of 12 periods.
    let initial: Vec<Vec<f64>> = (0..3)
        .map(|r| (0..n).map(|i| ((r * n + i) as f64 * 0.77).cos()).collect())
        .collect();
    let (model, vaf) = identify(&sys, &initial, n_per, 12, 64);
    assert!(vaf.iter().all(|&v| v > 99.99), "{vaf:?}");
    let identified = floquet_analysis(&model.a, 1.0 / n_per as f64, &params()).unwrap();

    for fl in [&exact, &identified] {
        assert_eq!(fl.modes.len(), 4);
        for (mode, (&r, &z)) in fl.modes.iter().zip(ratios.iter().zip(&zetas)) {
            // The one-sample maps are RK4 with 64 steps (h = 2.4e-4 s, |λ|h ≤ 0.006):
            // relative error ~ (λh)⁴/120 per step, far below 1e-9.
            assert!(
                (mode.frequency_hz - r).abs() < 1e-9 * r,
                "{} vs {r}",
                mode.frequency_hz
            );
            assert!(
                (mode.damping_ratio - z).abs() < 1e-9,
                "{} vs {z}",
                mode.damping_ratio
            );
            assert_eq!(mode.dominant_harmonic, (r + 0.5f64).floor() as i64);
            // A constant system's periodic shape is a single harmonic.
            assert!(mode.dominant_participation > 1.0 - 1e-9);
            assert!(mode.is_pair);
        }
        assert!(fl.stable && fl.verdict == Verdict::Stable);
    }
}

#[test]
fn mathieu_frequency_above_half_the_rotor_frequency_is_resolved_not_folded() {
    let (delta, epsilon, c) = (1.7, 0.05, 0.02);
    let mut m = Mathieu { delta, epsilon, c };
    let n_per = 128;
    let a_k = discretize_periodic(&mut m, n_per, 16).unwrap();
    let fl = floquet_analysis(&a_k, TAU / n_per as f64, &params()).unwrap();
    assert_eq!(fl.modes.len(), 1);
    let mode = &fl.modes[0];
    let wd = (delta - c * c / 4.0).sqrt(); // the ε = 0 damped frequency, 1.304 rad/s
    let w = mode.frequency_hz * TAU;
    // The folded value would be wd − 1 = 0.304 rad/s. Away from resonance the
    // parametric term shifts the frequency by O(ε²) ≈ 2.5e-3.
    assert_eq!(mode.dominant_harmonic, 1);
    assert!((w - wd).abs() < 2.5e-3, "ω = {w}, ω_d = {wd}");
    assert!((mode.exponent.im - (wd - 1.0)).abs() < 2.5e-3);
    // Damping: Re η = −c/2 exactly (det Φ = e^{−cT} shared by the pair).
    assert!((mode.principal_exponent.re + c / 2.0).abs() < 1e-10);
    assert!(mode.dominant_participation > 0.99);
    // Participation fractions are fractions of one total.
    let sum: f64 = mode.harmonic_participation.iter().sum();
    assert!(sum <= 1.0 + 1e-12 && sum > 0.999);
    // The periodic shape starts at the eigenvector (normalized to 1 at its largest entry).
    assert_eq!(mode.periodic_shape.len(), n_per * 2);
    assert_eq!(&mode.periodic_shape[..2], &mode.eigenvector[..]);
    let big = mode
        .eigenvector
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    assert!((big - 1.0).abs() < 1e-14);
}

#[test]
fn identified_multipliers_of_mathieu_and_coupled_system_match_the_exact_monodromy() {
    // Data: RK4 with 8 steps per sample (h = 2π/1600 ≈ 3.9e-3); its one-period
    // map differs from the fine-step monodromy by ~ h⁴ T ≈ 1e-9, so the
    // identified multipliers must match the exact ones to 1e-6.
    let n_per = 200;
    let mut mathieu = Mathieu {
        delta: 0.8,
        epsilon: 0.4,
        c: 0.05,
    };
    let exact = exact_monodromy(&mut mathieu);
    let (model, vaf) = identify(&mathieu, &[vec![1.0, 0.0], vec![0.0, 1.0]], n_per, 4, 8);
    assert!(vaf.iter().all(|&v| v > 99.99), "{vaf:?}");
    let fl = floquet_analysis(&model.a, TAU / n_per as f64, &params()).unwrap();
    let mu_exact = multipliers_of(&exact.monodromy);
    let dist = multiplier_distance(&fl.multipliers, &mu_exact);
    eprintln!("Mathieu: identified vs exact multipliers {dist:e}, VAF {vaf:?}");
    assert!(dist < 1e-6, "Mathieu multipliers off by {dist:e}");

    let c4 = Coupled4::reference();
    let exact = exact_monodromy(&mut c4.clone());
    let initial = vec![
        vec![1.0, 0.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.3, 0.0],
        vec![0.2, -0.4, 1.0, 0.5],
        vec![-0.3, 0.1, 0.2, 1.0],
    ];
    let (model, vaf) = identify(&c4, &initial, n_per, 3, 8);
    assert!(vaf.iter().all(|&v| v > 99.99), "{vaf:?}");
    let fl = floquet_analysis(&model.a, TAU / n_per as f64, &params()).unwrap();
    let mu_exact = multipliers_of(&exact.monodromy);
    let dist = multiplier_distance(&fl.multipliers, &mu_exact);
    eprintln!("coupled 4-state: identified vs exact multipliers {dist:e}, VAF {vaf:?}");
    assert!(dist < 1e-6, "coupled multipliers off by {dist:e}");
    // Principal frequencies near the uncoupled ones (0.7 and 1.6 rad/s; the
    // periodic terms shift them by O(0.1)), both pairs resolved above Ω/2.
    assert_eq!(fl.modes.len(), 2);
    let w: Vec<f64> = fl.modes.iter().map(|m| m.frequency_hz * TAU).collect();
    assert!(
        (w[0] - 0.7).abs() < 0.1 && (w[1] - 1.6).abs() < 0.1,
        "{w:?}"
    );
    assert_eq!(fl.modes[1].dominant_harmonic, 2);
}

#[test]
fn stability_crossing_of_the_damped_mathieu_tongue_found_by_identification_and_exactly() {
    let (epsilon, c) = (0.1, 0.02);
    let n_per = 100;
    let exact_rho = |delta: f64| {
        let mut m = Mathieu { delta, epsilon, c };
        let mu = multipliers_of(&exact_monodromy(&mut m).monodromy);
        mu[0].norm() - 1.0
    };
    let identified_rho = |delta: f64| {
        let m = Mathieu { delta, epsilon, c };
        let (model, _) = identify(&m, &[vec![1.0, 0.0], vec![0.0, 1.0]], n_per, 3, 8);
        floquet_analysis(&model.a, TAU / n_per as f64, &params())
            .unwrap()
            .spectral_radius
            - 1.0
    };
    // A sweep of δ across the tongue: both methods give the same verdicts.
    let mut changes = 0;
    let mut prev = None;
    for i in 0..=20 {
        let delta = 0.15 + 0.01 * i as f64;
        let (e, d) = (exact_rho(delta), identified_rho(delta));
        assert_eq!(
            e > 0.0,
            d > 0.0,
            "δ = {delta}: exact {e:e}, identified {d:e}"
        );
        if prev.is_some_and(|p: bool| p != (e > 0.0)) {
            changes += 1;
        }
        prev = Some(e > 0.0);
    }
    assert_eq!(
        changes, 2,
        "the sweep crosses the tongue: stable, unstable, stable"
    );
    // First-order averaging with x = e^{−ct/2} y: the damped tongue is where
    // the undamped growth rate (1/2)√(ε²/4 − Δ²) of y exceeds c/2, with
    // Δ = δ − c²/4 − 1/4 (+ ε²/8 ± ε³/32 from the undamped series): its
    // boundaries lie inside the undamped ones, the tongue is lifted.
    let half_width = (epsilon * epsilon / 4.0 - c * c / 4.0).sqrt();
    let undamped_pred = |s: f64| {
        0.25 + s * epsilon / 2.0
            - epsilon.powi(2) / 8.0
            - s * epsilon.powi(3) / 32.0
            - s * (epsilon / 2.0 - half_width)
            + c * c / 4.0
    };
    for (lo, hi, s) in [(0.18, 0.25, -1.0), (0.25, 0.32, 1.0)] {
        let de = bisect(lo, hi, 1e-10, exact_rho);
        let di = bisect(lo, hi, 1e-10, identified_rho);
        // Identified multipliers carry the ~1e-9 RK4 error of the data; the
        // slope dρ/dδ is O(10) at the crossing, so the crossings agree to ~1e-9.
        eprintln!(
            "crossing: exact {de:.10}, identified {di:.10}, first-order {:.6}",
            undamped_pred(s)
        );
        assert!(
            (de - di).abs() < 1e-7,
            "crossing exact {de} vs identified {di}"
        );
        let undamped =
            0.25 + s * epsilon / 2.0 - epsilon.powi(2) / 8.0 - s * epsilon.powi(3) / 32.0;
        let predicted = undamped - s * (epsilon / 2.0 - half_width) + c * c / 4.0;
        assert!(
            s * (undamped - de) > 5e-4,
            "{de} not inside the undamped boundary {undamped}"
        );
        // The neglected terms are of third order in (ε, c): ~ ε c² ... ≤ 5e-4.
        assert!(
            (de - predicted).abs() < 5e-4,
            "{de} vs first-order {predicted}"
        );
    }
}

#[test]
fn bad_input_and_numerical_trouble_are_typed_errors() {
    assert_eq!(monodromy_discrete(&[]).unwrap_err(), Error::EmptySequence);
    let too_many = FloquetParams {
        n_harmonics: 5,
        marginal_tolerance: 1e-9,
        keep_periodic_shapes: false,
    };
    let four =
        vec![Mat::<f64>::from_fn(2, 2, |i, j| if i == j { 0.9 - 0.4 * i as f64 } else { 0.0 }); 4];
    assert!(matches!(
        floquet_analysis(&four, 0.1, &too_many).unwrap_err(),
        Error::InvalidParams(_)
    ));
    let enough = FloquetParams {
        n_harmonics: 4,
        ..too_many
    };
    assert!(floquet_analysis(&four, 0.1, &enough).is_ok());
    let a = vec![Mat::<f64>::identity(2, 2), Mat::<f64>::zeros(3, 3)];
    assert!(matches!(
        monodromy_discrete(&a).unwrap_err(),
        Error::ShapeMismatch { index: 1, .. }
    ));
    let mut bad = Mat::<f64>::identity(2, 2);
    bad[(1, 0)] = f64::NAN;
    assert!(matches!(
        monodromy_discrete(&[bad]).unwrap_err(),
        Error::NonFiniteEntry {
            index: 0,
            row: 1,
            col: 0
        }
    ));
    // A singular A_k: a zero multiplier has no exponent.
    let mut sing = Mat::<f64>::identity(2, 2);
    sing[(1, 1)] = 0.0;
    let err = floquet_analysis(&[sing], 0.1, &params()).unwrap_err();
    assert!(matches!(err, Error::ZeroMultiplier { .. }), "{err}");
    // A tolerance beyond round-off is never reached.
    let mut m = Mathieu {
        delta: 0.6,
        epsilon: 0.3,
        c: 0.1,
    };
    let err = monodromy_continuous(
        &mut m,
        &MonodromyParams {
            n_steps: 10,
            tolerance: 1e-30,
            max_halvings: 3,
        },
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::MonodromyNotConverged { n_steps: 80, .. }),
        "{err}"
    );
    // Blow-up of the fundamental matrix is caught.
    let mut m = Mathieu {
        delta: -1e4,
        epsilon: 0.0,
        c: 0.0,
    };
    let err = transition_continuous(&mut m, 0.0, 100.0, 100).unwrap_err();
    assert!(matches!(err, Error::NonFiniteTransition { .. }), "{err}");
}

/// An isotropic three-bladed rotor: blade flap q_b (rotating frame) at
/// azimuth ψ_b = Ωt + 2πb/3, coupled to a lateral hub mode y (fixed frame)
/// through sin ψ_b; state `[q1, q2, q3, q̇1, q̇2, q̇3, y, ẏ]`, `T = 2π/Ω`.
#[derive(Clone)]
struct ThreeBlades {
    omega: f64,
    wb: f64,
    cb: f64,
    wy: f64,
    cy: f64,
    g: f64,
}

impl ThreeBlades {
    fn psi(&self, t: f64, b: usize) -> f64 {
        self.omega * t + TAU * b as f64 / 3.0
    }

    /// Coleman transformation `x = T(t) z`, `z = [q0, qc, qs, q̇0, q̇c, q̇s, y, ẏ]`,
    /// and its time derivative (row-major 8 × 8 each).
    fn coleman(&self, t: f64) -> (Mat<f64>, Mat<f64>) {
        let w = self.omega;
        let mut tm = Mat::<f64>::zeros(8, 8);
        let mut td = Mat::<f64>::zeros(8, 8);
        for b in 0..3 {
            let (s, c) = self.psi(t, b).sin_cos();
            // q_b = q0 + qc cos ψ_b + qs sin ψ_b
            tm[(b, 0)] = 1.0;
            tm[(b, 1)] = c;
            tm[(b, 2)] = s;
            td[(b, 1)] = -w * s;
            td[(b, 2)] = w * c;
            // q̇_b = q̇0 + q̇c cos ψ_b + q̇s sin ψ_b + Ω(−qc sin ψ_b + qs cos ψ_b)
            tm[(3 + b, 3)] = 1.0;
            tm[(3 + b, 4)] = c;
            tm[(3 + b, 5)] = s;
            tm[(3 + b, 1)] = -w * s;
            tm[(3 + b, 2)] = w * c;
            td[(3 + b, 4)] = -w * s;
            td[(3 + b, 5)] = w * c;
            td[(3 + b, 1)] = -w * w * c;
            td[(3 + b, 2)] = -w * w * s;
        }
        tm[(6, 6)] = 1.0;
        tm[(7, 7)] = 1.0;
        (tm, td)
    }
}

impl PeriodicLinearSystem for ThreeBlades {
    fn dim(&self) -> usize {
        8
    }
    fn period(&self) -> f64 {
        TAU / self.omega
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        a.iter_mut().for_each(|v| *v = 0.0);
        let n = 8;
        for b in 0..3 {
            let s = self.psi(t, b).sin();
            a[b * n + 3 + b] = 1.0;
            a[(3 + b) * n + b] = -self.wb * self.wb;
            a[(3 + b) * n + 3 + b] = -self.cb;
            a[(3 + b) * n + 6] = -self.g * s;
            a[7 * n + b] = -self.g * s;
        }
        a[6 * n + 7] = 1.0;
        a[7 * n + 6] = -self.wy * self.wy;
        a[7 * n + 7] = -self.cy;
    }
}

#[test]
fn isotropic_three_bladed_rotor_agrees_with_the_coleman_transformation() {
    let mut rotor = ThreeBlades {
        omega: 1.3,
        wb: 2.1,
        cb: 0.08,
        wy: 1.7,
        cy: 0.05,
        g: 0.6,
    };
    // Coleman: A_z = T⁻¹ (A T − Ṫ) is constant for an isotropic rotor.
    let a_of = |r: &mut ThreeBlades, t: f64| {
        let mut a = vec![0.0; 64];
        r.state_matrix(t, &mut a);
        Mat::<f64>::from_fn(8, 8, |i, j| a[i * 8 + j])
    };
    let coleman_at = |r: &mut ThreeBlades, t: f64| {
        let (tm, td) = r.coleman(t);
        let a = a_of(r, t);
        tm.partial_piv_lu().inverse() * (&a * &tm - &td)
    };
    let az = coleman_at(&mut rotor, 0.0);
    for t in [0.37, 1.9, 4.0] {
        let other = coleman_at(&mut rotor, t);
        for i in 0..8 {
            for j in 0..8 {
                assert!(
                    (az[(i, j)] - other[(i, j)]).abs() < 1e-12,
                    "A_z not constant"
                );
            }
        }
    }
    let lam = az.eigenvalues().unwrap();
    let n_per = 120;
    let period = rotor.period();
    let a_k = discretize_periodic(&mut rotor, n_per, 16).unwrap();
    let fl = floquet_analysis(&a_k, period / n_per as f64, &params()).unwrap();
    // Every Coleman eigenvalue gives a multiplier e^{λT} (RK4 with h ≈ 3e-3: ~1e-10).
    let mu_coleman: Vec<c64> = lam.iter().map(|l| (l * period).exp()).collect();
    let d = multiplier_distance(&mu_coleman, &fl.multipliers);
    assert!(d < 1e-9, "Coleman vs Floquet multipliers {d:e}");
    // The principal exponents (chosen in the rotating-frame states) are Coleman
    // eigenvalues up to a multiple of iΩ: whirl modes seen from the blades
    // are shifted by ±Ω (Skjoldan & Hansen 2009).
    let omega = rotor.omega;
    for mode in &fl.modes {
        let best = lam
            .iter()
            .map(|l| {
                let m = ((mode.principal_exponent.im - l.im) / omega).round();
                ((mode.principal_exponent - l).im - m * omega).abs()
                    + (mode.principal_exponent.re - l.re).abs()
                    + if m.abs() <= 1.0 { 0.0 } else { 1.0 }
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-9,
            "{} is not a Coleman eigenvalue mod iΩ",
            mode.principal_exponent
        );
    }
    assert_eq!(fl.modes.len(), 4);
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    /// A sequence of N well-conditioned maps I + 0.3 G/√n from flat entries in [−1, 1].
    fn maps(n: usize, n_per: usize, g: &[f64]) -> Vec<Mat<f64>> {
        let s = 0.3 / (n as f64).sqrt();
        (0..n_per)
            .map(|k| {
                Mat::from_fn(n, n, |i, j| {
                    (if i == j { 1.0 } else { 0.0 }) + s * g[(k * n + i) * n + j]
                })
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Starting the period at another azimuth step gives a similar
        /// monodromy (Φ_k = Φ(k) Φ Φ(k)⁻¹): the same multipliers. Their product
        /// is Π det A_k. Participations are fractions of one energy.
        #[test]
        fn multipliers_are_invariant_under_a_shift_of_the_starting_azimuth(
            n in 2usize..6,
            n_per in 3usize..20,
            shift in 1usize..19,
            g in proptest::collection::vec(-1.0f64..1.0, 6 * 6 * 20),
        ) {
            let shift = shift % n_per;
            let a = maps(n, n_per, &g);
            let mut b = a[shift..].to_vec();
            b.extend_from_slice(&a[..shift]);
            let p = FloquetParams { n_harmonics: 2, marginal_tolerance: 0.0, keep_periodic_shapes: false };
            let fa = floquet_analysis(&a, 0.01, &p).unwrap();
            let fb = floquet_analysis(&b, 0.01, &p).unwrap();
            let scale = fa.spectral_radius.max(1.0);
            // Round-off of N products and an eigensolve, relative to ρ; eigenvalue
            // sensitivity of these non-normal maps stays below ~1e3.
            let d = multiplier_distance(&fa.multipliers, &fb.multipliers);
            prop_assert!(d < 1e-9 * scale, "shift {shift}: {d:e}");
            let prod = fa.multipliers.iter().fold(c64::new(1.0, 0.0), |x, y| x * y);
            let dets: f64 = a.iter().map(|m| m.determinant()).product();
            prop_assert!((prod.re - dets).abs() < 1e-9 * dets.abs().max(1.0) && prod.im.abs() < 1e-9 * dets.abs().max(1.0));
            for m in &fa.modes {
                let sum: f64 = m.harmonic_participation.iter().sum();
                prop_assert!(sum <= 1.0 + 1e-12);
                prop_assert!(m.harmonic_participation.iter().all(|&x| x <= m.dominant_participation + 1e-12));
                prop_assert!(!m.is_pair || m.frequency_hz > 0.0);
            }
            // Modes count each conjugate pair once.
            let pairs = fa.modes.iter().filter(|m| m.is_pair).count();
            prop_assert_eq!(2 * pairs + (fa.modes.len() - pairs), n);
        }
    }
}
