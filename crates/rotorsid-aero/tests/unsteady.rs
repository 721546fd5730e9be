//! Unsteady attached flow: the Bessel functions and Theodorsen's C(k) against
//! published values and identities, the state-space model in harmonic pitch
//! and plunge against C(k) and Theodorsen's full lift and moment, its step
//! response against Wagner's function, and the quasi-steady limit. The names
//! `theodorsen_*` and `wagner_*` are what `cargo xtask validate` cites.

use std::f64::consts::PI;

use rotorsid_aero::unsteady::theodorsen::{
    SERIES_LIMIT, bessel_asymptotic, bessel_j0_j1_y0_y1, bessel_series, theodorsen, wagner,
    wagner_from_imaginary,
};
use rotorsid_aero::unsteady::{
    self, Data, Model, Params, SectionConstants, SectionInput, SectionOutput,
};
use rotorsid_aero::{Error, Interpolation, Polar};
use rotorsid_integrate::{Rk4Work, System, rk4_step};

/// Flat plate, c = 2 m (b = 1 m), c_lα = 2π, α₀ = 0.
fn plate() -> Model {
    let s = SectionConstants {
        chord: 2.0,
        lift_slope: 2.0 * PI,
        zero_lift_angle: 0.0,
    };
    Model::new(vec![s], Params::jones()).unwrap()
}

/// Free stream [m/s].
const U: f64 = 10.0;

/// A motion of the plate: its input at time t.
struct Driven<'a> {
    model: &'a Model,
    input: Box<dyn Fn(f64) -> SectionInput + 'a>,
}

impl System for Driven<'_> {
    fn dim(&self) -> usize {
        self.model.state_dim()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        unsteady::derivative(self.model, &[(self.input)(t)], x, dxdt);
    }
}

/// Complex multiply.
fn cmul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// Complex divide.
fn cdiv(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

fn cabs(a: (f64, f64)) -> f64 {
    a.0.hypot(a.1)
}

/// |a − b| / |b|.
fn crel(a: (f64, f64), b: (f64, f64)) -> f64 {
    cabs((a.0 - b.0, a.1 - b.1)) / cabs(b)
}

/// Harmonic response: integrate the plate driven at reduced frequency k
/// (ω = kU/b) from rest until the slowest pole has decayed by e⁻²⁵, then
/// return the complex amplitudes Ŷ (y = Re(Ŷ e^{iωt})) of each output
/// channel over two periods (a whole number of RK4 steps of at most 0.01 s,
/// λ dt ≤ 0.03 for the fast pole: RK4's error about 1e-8; the sum over
/// whole periods is exact for the harmonics).
fn harmonic(
    k: f64,
    input: impl Fn(f64, f64) -> SectionInput,
    channels: &[fn(&SectionOutput) -> f64],
) -> Vec<(f64, f64)> {
    let model = plate();
    let omega = k * U / 1.0;
    let period = 2.0 * PI / omega;
    let n_per = ((period / 0.01).ceil() as usize).max(256);
    let dt = period / n_per as f64;
    // slowest pole: b1 · 2U/c = 0.455 1/s
    let settle = 25.0 / (Params::jones().b1 * U);
    let n_settle = (settle / period).ceil() as usize * n_per;
    let mut sys = Driven {
        model: &model,
        input: Box::new(|t| input(omega, t)),
    };
    let mut work = Rk4Work::new(2);
    let mut x = [0.0; 2];
    let mut data = Data::new(&model);
    let mut acc = vec![(0.0, 0.0); channels.len()];
    for step in 0..n_settle + 2 * n_per {
        let t = step as f64 * dt;
        if step >= n_settle {
            unsteady::outputs(&model, &mut data, &[input(omega, t)], &x);
            let (s, c) = (omega * t).sin_cos();
            for (a, ch) in acc.iter_mut().zip(channels) {
                let y = ch(&data.sections[0]);
                a.0 += y * c;
                a.1 -= y * s;
            }
        }
        rk4_step(&mut sys, &mut work, t, dt, &mut x);
    }
    let scale = 2.0 / (2 * n_per) as f64;
    acc.iter().map(|a| (a.0 * scale, a.1 * scale)).collect()
}

/// Pitch about the quarter chord, α = α̂ cos ωt, through the blade-plane
/// constructor (θ = −α, U_t = U, U_n = 0).
const ALPHA_HAT: f64 = 1e-4;
fn pitch(omega: f64, t: f64) -> SectionInput {
    let (s, c) = (omega * t).sin_cos();
    let theta = -ALPHA_HAT * c;
    let theta_rate = ALPHA_HAT * omega * s;
    let theta_acc = ALPHA_HAT * omega * omega * c;
    SectionInput::from_blade_plane([U, 0.0], [0.0, 0.0], theta, theta_rate, theta_acc)
}

/// Plunge h = ĥ cos ωt (down): the air moves up relative to the plate, U_n = ḣ.
const H_HAT: f64 = 1e-4;
fn plunge(omega: f64, t: f64) -> SectionInput {
    let (s, c) = (omega * t).sin_cos();
    let h_rate = -H_HAT * omega * s;
    let h_acc = -H_HAT * omega * omega * c;
    SectionInput::from_blade_plane([U, h_rate], [0.0, h_acc], 0.0, 0.0, 0.0)
}

/// The reduced frequencies of the harmonic tests (a wind-turbine blade's
/// torsion and flap modes span about 0.02–1).
const KS: [f64; 7] = [0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0];

/// The error of Jones' closed-form C_J(k) against Theodorsen's C(k), a
/// property of the two-pole fit, not of our code (whose states are checked
/// against C_J itself to 1e-6): over k = 10⁻³…10 the largest |C_J − C|/|C|
/// is 2.33 % (at k ≈ 0.5; magnitude at most 2.1 %, phase at most
/// 0.023 rad = 1.3°), the "few per cent" Jones' fit is known for (Leishman,
/// *Principles of Helicopter Aerodynamics*, 2006, sec. 8.7). 2.5 % bounds it.
const JONES_TOL: f64 = 0.025;

#[test]
fn theodorsen_bessel_functions_match_published_values_and_the_wronskian() {
    // A&S Table 9.1 (10 digits)
    let cases = [
        (
            1.0,
            [
                0.765_197_686_6,
                0.440_050_585_7,
                0.088_256_964_2,
                -0.781_212_821_3,
            ],
        ),
        (
            5.0,
            [
                -0.177_596_771_3,
                -0.327_579_137_6,
                -0.308_517_625_2,
                0.147_863_143_4,
            ],
        ),
    ];
    for (x, want) in cases {
        let got = bessel_j0_j1_y0_y1(x);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-9, "x = {x}: {got:?} vs {want:?}");
        }
    }
    // Wronskian J1 Y0 − J0 Y1 = 2/(πx) on both branches
    for x in [0.01, 0.3, 2.0, 7.5, 11.9, 12.1, 30.0, 300.0] {
        let [j0, j1, y0, y1] = bessel_j0_j1_y0_y1(x);
        let w = j1 * y0 - j0 * y1;
        assert!(
            (w * PI * x / 2.0 - 1.0).abs() < 1e-10,
            "x = {x}: Wronskian {w}"
        );
    }
    // the two algorithms agree where they meet
    for x in [10.0, SERIES_LIMIT, 14.0] {
        let (s, a) = (bessel_series(x), bessel_asymptotic(x));
        for (p, q) in s.iter().zip(a) {
            assert!((p - q).abs() < 1e-9, "x = {x}: {s:?} vs {a:?}");
        }
    }
}

#[test]
fn theodorsen_c_of_k_matches_the_published_table_and_limits() {
    // Bisplinghoff, Ashley & Halfman (1955), Table 5-1 (4 digits)
    for (k, f, g) in [
        (0.1, 0.8319, -0.1723),
        (0.2, 0.7276, -0.1886),
        (0.5, 0.5979, -0.1507),
        (1.0, 0.5394, -0.1003),
    ] {
        let (cf, cg) = theodorsen(k);
        assert!(
            (cf - f).abs() < 1e-4 && (cg - g).abs() < 1e-4,
            "k = {k}: ({cf}, {cg}) vs ({f}, {g})"
        );
    }
    assert_eq!(theodorsen(0.0), (1.0, 0.0));
    let (f, g) = theodorsen(1e3);
    assert!(
        (f - 0.5).abs() < 1e-6 && g.abs() < 1e-3,
        "C(1000) = {f} {g}"
    );
}

#[test]
fn theodorsen_jones_transfer_fits_c_of_k_within_its_known_error() {
    let p = Params::jones();
    let mut worst: f64 = 0.0;
    for i in 0..=200 {
        let k = 10f64.powf(-3.0 + 4.0 * i as f64 / 200.0);
        worst = worst.max(crel(p.transfer(k), theodorsen(k)));
    }
    assert!(worst < JONES_TOL, "max |C_J − C|/|C| = {worst}");
    // k → 0: both tend to 1 (quasi-steady), C_J within k Σ A_i/b_i
    let bound = p.a1 / p.b1 + p.a2 / p.b2;
    for k in [1e-3, 1e-4, 1e-6] {
        let (re, im) = p.transfer(k);
        assert!(cabs((re - 1.0, im)) <= bound * k, "C_J({k}) = {re} {im}");
        let (f, g) = theodorsen(k);
        assert!(cabs((f - 1.0, g)) < 10.0 * k * k.ln().abs(), "C({k})");
    }
}

fn alpha_eff(o: &SectionOutput) -> f64 {
    o.alpha_eff
}
fn alpha_34(o: &SectionOutput) -> f64 {
    o.alpha_34
}
fn cl_attached(o: &SectionOutput) -> f64 {
    o.cl_attached
}
fn cm_added_mass(o: &SectionOutput) -> f64 {
    o.cm_added_mass
}

#[test]
fn theodorsen_pitch_c_of_k_magnitude_and_phase() {
    let p = Params::jones();
    for k in KS {
        let y = harmonic(k, pitch, &[alpha_eff, alpha_34]);
        let measured = cdiv(y[0], y[1]);
        // the states integrate to their own transfer function
        assert!(
            crel(measured, p.transfer(k)) < 1e-6,
            "k = {k}: {measured:?}"
        );
        // and α₃/₄ = α + (c/2W) α̇ = α̂ (1 + ik)
        assert!(crel(y[1], (ALPHA_HAT, ALPHA_HAT * k)) < 1e-6, "k = {k}");
        let exact = theodorsen(k);
        let (mag, mag_exact) = (cabs(measured), cabs(exact));
        let phase = measured.1.atan2(measured.0) - exact.1.atan2(exact.0);
        assert!(
            (mag / mag_exact - 1.0).abs() < JONES_TOL,
            "k = {k}: |C_J| = {mag}, |C| = {mag_exact}"
        );
        // phase error ≤ the relative error (|Δ arg| ≤ asin(|ΔC|/|C|))
        assert!(phase.abs() < JONES_TOL, "k = {k}: phase error {phase} rad");
    }
}

#[test]
fn theodorsen_plunge_c_of_k_magnitude_and_phase() {
    let p = Params::jones();
    for k in KS {
        let y = harmonic(k, plunge, &[alpha_eff, alpha_34]);
        // α₃/₄ = ḣ/U: Ĥ iω/U = i k ĥ/b
        assert!(crel(y[1], (0.0, k * H_HAT)) < 1e-6, "k = {k}: {:?}", y[1]);
        let measured = cdiv(y[0], y[1]);
        assert!(
            crel(measured, p.transfer(k)) < 1e-6,
            "k = {k}: {measured:?}"
        );
        let exact = theodorsen(k);
        let phase = measured.1.atan2(measured.0) - exact.1.atan2(exact.0);
        assert!(
            (cabs(measured) / cabs(exact) - 1.0).abs() < JONES_TOL && phase.abs() < JONES_TOL,
            "k = {k}: C_J = {measured:?}, C = {exact:?}"
        );
    }
}

#[test]
fn theodorsen_full_lift_and_moment_of_pitch_about_the_quarter_chord() {
    let p = Params::jones();
    for k in KS {
        let y = harmonic(k, pitch, &[cl_attached, cm_added_mass]);
        let cl = (y[0].0 / ALPHA_HAT, y[0].1 / ALPHA_HAT);
        // Theodorsen, a = −1/2: C_L/α̂ = π(ik − k²/2) + 2π C(k)(1 + ik)
        let full = |c: (f64, f64)| {
            let circ = cmul(c, (2.0 * PI, 2.0 * PI * k));
            (circ.0 - PI * k * k / 2.0, circ.1 + PI * k)
        };
        assert!(crel(cl, full(p.transfer(k))) < 1e-6, "k = {k}: {cl:?}");
        // the added mass does not carry the approximation's error: the whole
        // lift is within the C(k) tolerance of Theodorsen's
        assert!(
            crel(cl, full(theodorsen(k))) < JONES_TOL,
            "k = {k}: {cl:?} vs {:?}",
            full(theodorsen(k))
        );
        // moment about the quarter chord (non-circulatory only):
        // C_M/α̂ = −(π/4)(2ik − 3k²/4); exact, no approximation involved
        let cm = (y[1].0 / ALPHA_HAT, y[1].1 / ALPHA_HAT);
        let want = (PI / 4.0 * 0.75 * k * k, -PI / 2.0 * k);
        assert!(crel(cm, want) < 1e-6, "k = {k}: {cm:?} vs {want:?}");
    }
}

#[test]
fn theodorsen_full_lift_of_plunge() {
    let p = Params::jones();
    for k in KS {
        let y = harmonic(k, plunge, &[cl_attached]);
        let cl = (y[0].0 / H_HAT, y[0].1 / H_HAT); // per ĥ/b, b = 1 m
        // C_L/(ĥ/b) = −πk² + 2π C(k) ik
        let full = |c: (f64, f64)| {
            let circ = cmul(c, (0.0, 2.0 * PI * k));
            (circ.0 - PI * k * k, circ.1)
        };
        assert!(crel(cl, full(p.transfer(k))) < 1e-6, "k = {k}: {cl:?}");
        assert!(crel(cl, full(theodorsen(k))) < JONES_TOL, "k = {k}: {cl:?}");
    }
}

/// The check points of Wagner's function [half chords]. There the sine and
/// cosine forms agree to 1.1e-6 (measured), within their truncation at
/// k = 400 (about 10⁻⁶ for the sine form).
const WAGNER_S: [f64; 10] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 15.0, 30.0, 45.0, 60.0];

#[test]
fn wagner_exact_by_two_transforms_of_c_of_k() {
    // the two halves of C(k) give the same φ(s)
    for s in WAGNER_S {
        let (a, b) = (wagner(s), wagner_from_imaginary(s));
        assert!((a - b).abs() < 1e-5, "s = {s}: {a} vs {b}");
    }
    // φ(0) = 1/2 from the cosine form (the sine form has it by construction)
    assert!((wagner_from_imaginary(0.0) - 0.5).abs() < 5e-4);
    // monotone rise towards 1
    let mut prev = 0.5;
    for s in WAGNER_S {
        let phi = wagner(s);
        assert!(phi > prev && phi < 1.0, "φ({s}) = {phi}");
        prev = phi;
    }
    assert!(wagner(60.0) > 0.98);
}

/// Largest |φ_Jones − φ_Wagner| at WAGNER_S: measured 0.0083 (at s = 60,
/// where the exact φ still approaches 1 algebraically and Jones' exponentials
/// have converged; 0.0064 at s = 1). Jones' fit is known to be within about
/// 1 % of Wagner's function (Leishman 2006, sec. 8.7).
const WAGNER_TOL: f64 = 0.01;

#[test]
fn wagner_step_response_of_the_states() {
    let model = plate();
    let alpha = 0.01;
    let input = SectionInput::steady(U, alpha);
    let mut sys = Driven {
        model: &model,
        input: Box::new(move |_| input),
    };
    let mut work = Rk4Work::new(2);
    let mut x = [0.0; 2];
    let mut data = Data::new(&model);
    // s = 2Ut/c = 10 t; steps of ds = 0.01
    let dt = 0.001;
    let mut worst: f64 = 0.0;
    let mut next = 0;
    for step in 0..=60_000 {
        let t = step as f64 * dt;
        let s = U * t;
        if next < WAGNER_S.len() && (s - WAGNER_S[next]).abs() < 1e-9 {
            unsteady::outputs(&model, &mut data, &[input], &x);
            let phi = data.sections[0].alpha_eff / alpha;
            assert!(
                (phi - model.params().indicial(s)).abs() < 1e-9,
                "s = {s}: {phi}"
            );
            worst = worst.max((phi - wagner(s)).abs());
            next += 1;
        }
        rk4_step(&mut sys, &mut work, t, dt, &mut x);
    }
    assert_eq!(next, WAGNER_S.len());
    assert!(worst < WAGNER_TOL, "max |φ_J − φ| = {worst}");
}

#[test]
fn quasi_steady_limit_is_exactly_the_steady_polar() {
    let model = plate();
    let mut data = Data::new(&model);
    for (w, alpha) in [(10.0, 0.05), (60.0, -0.2), (0.5, 0.1)] {
        let input = [SectionInput::steady(w, alpha)];
        let mut x = [0.0; 2];
        unsteady::steady_state(&model, &input, &mut x);
        let mut dx = [1.0; 2];
        unsteady::derivative(&model, &input, &x, &mut dx);
        assert!(dx.iter().all(|d| d.abs() < 1e-14), "{dx:?}");
        unsteady::outputs(&model, &mut data, &input, &x);
        let o = data.sections[0];
        // the polar is evaluated at α itself and nothing is added
        assert_eq!(o.alpha_34, alpha);
        assert!(o.cl_lag.abs() < 1e-15 && o.cl_added_mass == 0.0 && o.cm_added_mass == 0.0);
    }
    // a slow harmonic pitch (k = 0.002): lift within k Σ A_i/b_i of quasi-steady
    let y = harmonic(0.002, pitch, &[alpha_eff, alpha_34]);
    let c = cdiv(y[0], y[1]);
    let p = Params::jones();
    assert!(cabs((c.0 - 1.0, c.1)) <= 0.002 * (p.a1 / p.b1 + p.a2 / p.b2));
}

#[test]
fn blade_plane_normal_velocity_rate_is_the_derivative_in_the_chord_frame() {
    // U_t, U_n, θ moving; W sin α = U_n cos θ − U_t sin θ differentiated by
    // central differences
    let state = |t: f64| {
        let v = [50.0 + 3.0 * t, 4.0 - 2.0 * t * t];
        let dv = [3.0, -4.0 * t];
        let th = 0.1 + 0.3 * t;
        (v, dv, th, 0.3)
    };
    let normal = |t: f64| {
        let (v, _, th, _) = state(t);
        v[1] * th.cos() - v[0] * th.sin()
    };
    let t = 0.7;
    let (v, dv, th, dth) = state(t);
    let input = SectionInput::from_blade_plane(v, dv, th, dth, 0.0);
    let h = 1e-5;
    let fd = (normal(t + h) - normal(t - h)) / (2.0 * h);
    assert!((input.normal_velocity_rate - fd).abs() < 1e-6 * fd.abs().max(1.0));
    assert!((input.speed * input.alpha.sin() - normal(t)).abs() < 1e-12);
    assert_eq!(input.pitch_rate, -dth);
}

#[test]
fn invalid_sections_and_constants_are_typed_errors() {
    let good = SectionConstants {
        chord: 1.0,
        lift_slope: 6.0,
        zero_lift_angle: -0.03,
    };
    let bad_chord = SectionConstants {
        chord: -1.0,
        ..good
    };
    match Model::new(vec![good, bad_chord], Params::jones()) {
        Err(Error::InvalidSection { section, what, .. }) => {
            assert_eq!((section, what.as_str()), (1, "chord"))
        }
        other => panic!("{other:?}"),
    }
    let nan_slope = SectionConstants {
        lift_slope: f64::NAN,
        ..good
    };
    assert!(matches!(
        Model::new(vec![nan_slope], Params::jones()),
        Err(Error::InvalidSection { section: 0, .. })
    ));
    let p = Params {
        a1: 0.7,
        ..Params::jones()
    };
    assert!(matches!(
        Model::new(vec![good], p),
        Err(Error::InvalidParams(_))
    ));
}

#[test]
fn section_constants_from_a_polar_recover_its_attached_line() {
    // linear (cl = 5.9 (α + 2°)) from −10° to 10°, stalled outside
    let deg: Vec<f64> = (-20..=20).map(|d| f64::from(d).to_radians()).collect();
    let (slope, a0) = (5.9, -2f64.to_radians());
    let cl: Vec<f64> = deg
        .iter()
        .map(|&a| {
            if a.abs() <= 10f64.to_radians() + 1e-12 {
                slope * (a - a0)
            } else {
                0.8
            }
        })
        .collect();
    let n = deg.len();
    let polar = Polar::new("line", deg, cl, vec![0.01; n], vec![0.0; n]).unwrap();
    for interp in [Interpolation::Linear, Interpolation::Smooth] {
        let s = SectionConstants::from_polar(
            1.5,
            &polar,
            interp,
            -5f64.to_radians(),
            5f64.to_radians(),
        )
        .unwrap();
        assert!((s.lift_slope - slope).abs() < 1e-9, "{s:?}");
        assert!((s.zero_lift_angle - a0).abs() < 1e-12, "{s:?}");
        assert_eq!(s.chord, 1.5);
    }
    // past the stall (lift falling from 1.24 at 10° to the plateau) there
    // is no attached line: a typed error
    assert!(matches!(
        SectionConstants::from_polar(
            1.5,
            &polar,
            Interpolation::Linear,
            9f64.to_radians(),
            19f64.to_radians()
        ),
        Err(Error::InvalidParams(_))
    ));
}

#[test]
fn evaluate_is_derivative_and_outputs_bit_for_bit() {
    let sections: Vec<SectionConstants> = (0..5)
        .map(|i| SectionConstants {
            chord: 1.0 + 0.3 * f64::from(i),
            lift_slope: 6.0,
            zero_lift_angle: -0.02,
        })
        .collect();
    let model = Model::new(sections, Params::jones()).unwrap();
    let inputs: Vec<SectionInput> = (0..5)
        .map(|i| SectionInput {
            speed: 0.4 + 9.0 * f64::from(i), // the first below the speed floor
            alpha: 0.1 - 0.03 * f64::from(i),
            normal_velocity_rate: 0.7,
            pitch_rate: -0.2,
            pitch_acceleration: 1.5,
        })
        .collect();
    let x: Vec<f64> = (0..10).map(|j| 0.003 * f64::from(j) - 0.01).collect();
    let (mut d1, mut d2) = (vec![0.0; 10], vec![0.0; 10]);
    let (mut a, mut b) = (Data::new(&model), Data::new(&model));
    unsteady::evaluate(&model, &mut a, &inputs, &x, &mut d1);
    unsteady::derivative(&model, &inputs, &x, &mut d2);
    unsteady::outputs(&model, &mut b, &inputs, &x);
    assert_eq!(d1, d2);
    assert_eq!(a, b);
    assert!(a.sections.iter().all(|o| o.cl_attached.is_finite()));
}

mod stall {
    use super::*;
    use rotorsid_aero::unsteady::stall::{self, separation_point};

    /// Kirchhoff's lift with a prescribed separation point f(α): attached
    /// below 8°, linear to fully separated at 24°.
    fn f_of(alpha: f64) -> f64 {
        let d = alpha.abs().to_degrees();
        (1.0 - (d - 8.0) / 16.0).clamp(0.0, 1.0)
    }
    const SLOPE: f64 = 6.0;
    const A0: f64 = -0.03;
    fn kirchhoff(alpha: f64) -> f64 {
        let f = f_of(alpha);
        SLOPE * (alpha - A0) * (0.5 * (1.0 + f.sqrt())).powi(2)
    }
    fn model() -> Model {
        let s = SectionConstants {
            chord: 1.5,
            lift_slope: SLOPE,
            zero_lift_angle: A0,
        };
        Model::new(vec![s], Params::jones()).unwrap()
    }

    #[test]
    fn stall_steady_flow_is_exactly_the_polar() {
        let model = model();
        let mut data = Data::new(&model);
        for deg in [-30.0, -12.0, 0.0, 5.0, 10.0, 16.0, 23.0, 40.0] {
            let alpha = f64::to_radians(deg);
            let input = [stall::Input {
                speed: 20.0,
                alpha,
                cl_steady: kirchhoff(alpha),
            }];
            let mut f = [0.0];
            stall::steady_state(&model, &input, &mut f);
            // Kirchhoff's relation inverted
            assert!((f[0] - f_of(alpha)).abs() < 1e-12, "{deg}: {}", f[0]);
            let mut df = [1.0];
            stall::derivative(&model, &stall::Params::oye(), &input, &f, &mut df);
            assert_eq!(df[0], 0.0);
            stall::outputs(&model, &mut data, &input, &f);
            assert_eq!(data.stall[0].cl, input[0].cl_steady, "{deg}");
        }
        // a polar above its attached line (f clipped to 1) is still exact
        assert_eq!(separation_point(1.2, 1.0), 1.0);
        assert_eq!(separation_point(0.2, 1.0), 0.0);
    }

    #[test]
    fn stall_separation_point_relaxes_with_oye_time_constant() {
        let model = model();
        let params = stall::Params::oye();
        let alpha = 16f64.to_radians(); // f_st = 0.5
        let input = stall::Input {
            speed: 30.0,
            alpha,
            cl_steady: kirchhoff(alpha),
        };
        struct Lag<'a>(&'a Model, stall::Params, [stall::Input; 1]);
        impl System for Lag<'_> {
            fn dim(&self) -> usize {
                1
            }
            fn derivative(&mut self, _t: f64, x: &[f64], d: &mut [f64]) {
                stall::derivative(self.0, &self.1, &self.2, x, d);
            }
        }
        let mut sys = Lag(&model, params, [input]);
        let tau = params.time_constant_chords * 1.5 / 30.0; // A c/W = 0.2 s
        let n = 2000;
        let dt = tau / n as f64;
        let mut f = [1.0]; // attached before the step
        let mut work = Rk4Work::new(1);
        for i in 0..n {
            rk4_step(&mut sys, &mut work, i as f64 * dt, dt, &mut f);
        }
        let f_st = f_of(alpha);
        let want = f_st + (1.0 - f_st) * (-1.0f64).exp();
        assert!((f[0] - want).abs() < 1e-12, "f(τ) = {} vs {want}", f[0]);
        // the lift is f c_l,inv + (1 − f) c_l,fs (Øye's form)
        let mut data = Data::new(&model);
        stall::outputs(&model, &mut data, &[input], &f);
        let cl_inv = SLOPE * (alpha - A0);
        let cl_fs = (input.cl_steady - f_st * cl_inv) / (1.0 - f_st);
        let direct = f[0] * cl_inv + (1.0 - f[0]) * cl_fs;
        assert!((data.stall[0].cl - direct).abs() < 1e-12);
        // and lies above the steady polar while separation lags
        assert!(data.stall[0].cl > input.cl_steady);
        assert!(
            stall::Params {
                time_constant_chords: 0.0
            }
            .validate()
            .is_err()
        );
    }
}
