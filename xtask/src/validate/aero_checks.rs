//! The unsteady attached-flow section checks (`aero/theodorsen*`,
//! `aero/wagner*`): `rotorsid_aero::unsteady` against Theodorsen's C(k) and
//! Wagner's function computed from Bessel functions
//! (`rotorsid_aero::unsteady::theodorsen`). The time-domain harmonic pitch
//! and plunge cases, Theodorsen's full lift and moment and the quasi-steady
//! limit are tests in `crates/rotorsid-aero/tests/unsteady.rs` of the same
//! names.

use rotorsid_aero::unsteady::theodorsen::{theodorsen, wagner, wagner_from_imaginary};
use rotorsid_aero::unsteady::{self, Model, Params, SectionConstants, SectionInput};
use rotorsid_integrate::{Rk4Params, Rk4Work, System, rk4_integrate};

use super::Check;

/// Every aero check.
pub fn aero_checks() -> Vec<Check> {
    vec![
        theodorsen_table(),
        theodorsen_jones_fit(),
        wagner_transforms(),
        wagner_step(),
    ]
}

/// C(k) by Bessel functions against the published 4-digit table.
fn theodorsen_table() -> Check {
    let worst = [
        (0.1, 0.8319, -0.1723),
        (0.2, 0.7276, -0.1886),
        (0.5, 0.5979, -0.1507),
        (1.0, 0.5394, -0.1003),
    ]
    .iter()
    .map(|&(k, f, g)| {
        let (cf, cg) = theodorsen(k);
        (cf - f).abs().max((cg - g).abs())
    })
    .fold(0.0, f64::max);
    Check::near(
        "aero/theodorsen_c_of_k",
        "Theodorsen's C(k) = H1(2)/(H1(2) + i H0(2)) from our J0, J1, Y0, Y1 matches the table at k = 0.1, 0.2, 0.5, 1 (largest |ΔF|, |ΔG|)",
        "Bisplinghoff, Ashley & Halfman (1955), Table 5-1, 4 digits (±5e-5 rounding)",
        0.0,
        worst,
        1e-4,
    )
}

/// Jones' two-pole transfer function against C(k) over k = 10⁻³…10.
fn theodorsen_jones_fit() -> Check {
    let p = Params::jones();
    let worst = (0..=200)
        .map(|i| {
            let k = 10f64.powf(-3.0 + 4.0 * f64::from(i) / 200.0);
            let ((a, b), (c, d)) = (p.transfer(k), theodorsen(k));
            (a - c).hypot(b - d) / c.hypot(d)
        })
        .fold(0.0, f64::max);
    Check::holds(
        "aero/theodorsen_jones_fit",
        "the unsteady states' transfer function C_J(k) (Jones: A = 0.165, 0.335; b = 0.0455, 0.3) fits Theodorsen's C(k) over k = 1e-3…10 (largest |C_J − C|/|C|; the states reproduce C_J to 1e-6 in harmonic pitch and plunge, tests theodorsen_pitch_*, theodorsen_plunge_*)",
        "a few per cent: the known error of Jones' fit (Leishman 2006, sec. 8.7)",
        worst,
        0.025,
        worst <= 0.025,
    )
}

/// Points of Wagner's function [half chords].
const S: [f64; 6] = [0.5, 1.0, 4.0, 15.0, 30.0, 60.0];

/// The two inverse transforms of C(k) give one Wagner function.
fn wagner_transforms() -> Check {
    let worst = S
        .iter()
        .map(|&s| (wagner(s) - wagner_from_imaginary(s)).abs())
        .fold(0.0, f64::max);
    Check::near(
        "aero/wagner_two_transforms",
        "Wagner's φ(s) from Re C(k) (sine transform) equals φ(s) from Im C(k) (cosine transform) at s = 0.5…60",
        "identity (causality of the indicial response); truncation at k = 400 about 1e-6",
        0.0,
        worst,
        1e-5,
    )
}

/// The states' step response (RK4) against Wagner's function.
fn wagner_step() -> Check {
    struct Step(Model, [SectionInput; 1]);
    impl System for Step {
        fn dim(&self) -> usize {
            self.0.state_dim()
        }
        fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
            unsteady::derivative(&self.0, &self.1, x, dxdt);
        }
    }
    let chord = 2.0;
    let speed = 10.0;
    let alpha = 0.01;
    let section = SectionConstants {
        chord,
        lift_slope: 2.0 * std::f64::consts::PI,
        zero_lift_angle: 0.0,
    };
    let model = Model::new(vec![section], Params::jones()).expect("valid plate");
    let mut system = Step(model, [SectionInput::steady(speed, alpha)]);
    let mut data = unsteady::Data::new(&system.0);
    let mut work = Rk4Work::new(2);
    let mut worst: f64 = 0.0;
    let mut t0 = 0.0;
    let mut x = [0.0; 2];
    let dt = 1e-3;
    for s in S {
        // s = 2Ut/c
        let t = s * chord / (2.0 * speed);
        let n_steps = ((t - t0) / dt).round() as usize;
        let params = Rk4Params {
            dt,
            n_steps,
            observe_every: n_steps,
            bound: None,
        };
        rk4_integrate(&mut system, &mut work, &params, t0, &mut x, |_, _, _, _| {})
            .expect("bounded");
        t0 += n_steps as f64 * dt;
        unsteady::outputs(&system.0, &mut data, &system.1, &x);
        worst = worst.max((data.sections[0].alpha_eff / alpha - wagner(s)).abs());
    }
    Check::holds(
        "aero/wagner_step",
        "after a step in angle of attack the states' α_E/α (RK4, 1 ms) follows Wagner's function at s = 0.5…60 (largest |φ_J − φ|)",
        "Wagner's φ(s) by the inverse transform of C(k); Jones' fit within about 1 % (Leishman 2006, sec. 8.7)",
        worst,
        0.01,
        worst <= 0.01,
    )
}
