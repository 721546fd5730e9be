//! Time-domain tests: pendulum period, conservation, RK4 order and the
//! adaptive reference, the two forms' trajectories, RK4's own dissipation.

use std::f64::consts::PI;

use rotorsid_integrate::{
    AdaptiveMethod, AdaptiveParams, Rk4Params, Rk4Work, integrate_adaptive, rk4_integrate,
};
use rotorsid_multibody::*;

use crate::common::*;

/// Complete elliptic integral of the first kind K(k) by the arithmetic–geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        a = an;
        b = bn;
    }
    PI / (2.0 * a)
}

/// A uniform rod pendulum released from rest at θ₀ = 2.6 rad (149°):
/// period 4 √(I_O/(m g d)) K(sin(θ₀/2)) with I_O = m l²/3 (+ the rod's tiny
/// axial inertia does not enter), d = l/2. RK4 at 0.5 ms has a period error
/// ~1e-12; zero crossings are linearly interpolated where q̈ = 0 (error
/// ~dt³): tolerance 1e-9 relative.
#[test]
fn large_amplitude_pendulum_period_matches_elliptic_integral() {
    let (l, m, g): (f64, f64, f64) = (1.3, 2.0, 9.81);
    let model = rod_chain(1, l, m, g);
    let theta0: f64 = 2.6;
    let exact =
        4.0 * ((m * l * l / 3.0) / (m * g * l / 2.0)).sqrt() * elliptic_k((theta0 / 2.0).sin());
    for form in [StateForm::Hamiltonian, StateForm::SecondOrder] {
        let mut sim = Sim::new(&model, form);
        let mut x = to_hamiltonian(&model, 0.0, &[theta0, 0.0]);
        if form == StateForm::SecondOrder {
            x = vec![theta0, 0.0];
        }
        let dt = 5e-4;
        let mut work = Rk4Work::new(2);
        let mut crossings = Vec::new();
        let mut prev = (0.0, x[0]);
        rk4_integrate(
            &mut sim,
            &mut work,
            &Rk4Params {
                dt,
                n_steps: 40_000,
                observe_every: 1,
                bound: None,
            },
            0.0,
            &mut x,
            |_, _, t, x| {
                if prev.1 < 0.0 && x[0] >= 0.0 {
                    crossings.push(prev.0 + dt * (-prev.1) / (x[0] - prev.1));
                }
                prev = (t, x[0]);
            },
        )
        .unwrap();
        assert!(crossings.len() >= 3);
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let e = (period - exact).abs() / exact;
        eprintln!("pendulum {form:?}: period {period:.12} s, exact {exact:.12} s, rel {e:.1e}");
        assert!(e < 1e-9);
    }
}

fn double_pendulum(spin: bool) -> Model {
    let m = rod_chain(2, 0.8, 1.5, 9.81);
    if spin {
        // spinning about the shaft with gravity along the shaft: the Jacobi
        // integral is conserved
        m.with_hub(Hub::spinning(2.0))
            .unwrap()
            .with_gravity(nalgebra::Vector3::new(-9.81, 0.0, 0.0))
            .unwrap()
    } else {
        m
    }
}

/// Double pendulum, dt = 0.5 ms, 40 s, Hamiltonian form: the energy (hub at
/// rest) and the Jacobi integral (hub spinning at 2 rad/s, gravity along the
/// shaft) drift less than 1e-9 relative. The highest frequency here is a few
/// rad/s, so RK4's (ωh)⁶/72 loss is ~1e-18 per step; what remains is the
/// O(h⁴) error of the nonlinear flow.
#[test]
fn double_pendulum_conserves_jacobi_integral_over_40_s() {
    for spin in [false, true] {
        let model = double_pendulum(spin);
        let mut sim = Sim::new(&model, StateForm::Hamiltonian);
        let mut x = to_hamiltonian(&model, 0.0, &[1.2, -0.8, 0.5, 1.0]);
        let h0 = sim.jacobi(0.0, &x);
        let mut work = Rk4Work::new(4);
        let mut worst: f64 = 0.0;
        let mut hs = Vec::new();
        rk4_integrate(
            &mut sim,
            &mut work,
            &Rk4Params {
                dt: 5e-4,
                n_steps: 80_000,
                observe_every: 400,
                bound: None,
            },
            0.0,
            &mut x,
            |_, _, t, x| hs.push((t, x.to_vec())),
        )
        .unwrap();
        let scale = h0.abs().max(kinetic_scale(&model));
        for (t, x) in hs {
            worst = worst.max((sim.jacobi(t, &x) - h0).abs() / scale);
        }
        eprintln!("double pendulum spin={spin}: max relative drift {worst:.2e}");
        assert!(worst < 1e-9);
    }
}

/// A reference energy scale (m g l) so the relative drift is meaningful when H₀ ≈ 0.
fn kinetic_scale(model: &Model) -> f64 {
    model.bodies().iter().map(|b| b.mass * 9.81 * 0.8).sum()
}

/// RK4 on the (chaotic-range) double pendulum on a yawing hub: the error
/// against a Dopri5 reference (rtol 1e-13) over 2 s falls with order
/// 4.0 ± 0.1 when the step is halved (dt = 4, 2, 1 ms); the two forms'
/// trajectories agree within the RK4 error at 0.5 ms.
#[test]
fn rk4_order_four_and_agreement_with_adaptive_reference() {
    let model = double_pendulum(false)
        .with_hub(Hub {
            yaw_rate: 0.3,
            ..Hub::spinning(1.0)
        })
        .unwrap();
    let x0 = to_hamiltonian(&model, 0.0, &[1.0, -0.5, 0.3, 0.8]);
    let t_end = 2.0;
    let mut reference = x0.clone();
    let mut sim = Sim::new(&model, StateForm::Hamiltonian);
    integrate_adaptive(
        &mut sim,
        // Dop853 of ode_solvers 0.6 reports false stiffness on this
        // time-dependent (yawing) system after a few dozen steps; Dopri5 does not.
        &AdaptiveParams {
            method: AdaptiveMethod::Dopri5,
            rtol: 1e-13,
            atol: 1e-13,
        },
        0.0,
        t_end,
        &mut reference,
    )
    .unwrap();
    let mut errs = Vec::new();
    for dt in [4e-3, 2e-3, 1e-3] {
        let mut x = x0.clone();
        let n_steps = (t_end / dt).round() as usize;
        rk4_to_end(&mut sim, &mut x, dt, n_steps);
        errs.push(max_diff(&x, &reference));
    }
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        eprintln!("RK4 errors {errs:?}, observed order {order:.3}");
        assert!((order - 4.0).abs() < 0.1, "order {order}");
    }
    // Both forms at 0.5 ms against the reference: q within 1e-9 rad
    // (RK4 error at 0.5 ms ≈ errs[2]/16).
    for form in [StateForm::Hamiltonian, StateForm::SecondOrder] {
        let mut s = Sim::new(&model, form);
        let mut x = if form == StateForm::Hamiltonian {
            x0.clone()
        } else {
            vec![1.0, -0.5, 0.3, 0.8]
        };
        let mut work = Rk4Work::new(4);
        rk4_integrate(
            &mut s,
            &mut work,
            &Rk4Params {
                dt: 5e-4,
                n_steps: 4000,
                observe_every: 4000,
                bound: None,
            },
            0.0,
            &mut x,
            |_, _, _, _| {},
        )
        .unwrap();
        let dq = max_diff(&x[..2], &reference[..2]);
        eprintln!("{form:?}: |q − q_ref| = {dq:.2e}");
        assert!(dq < 1e-9);
    }
}

/// The 15-DOF super-element blade on a hub at 1.7 rad/s, every mode excited
/// at ~1e-4 rad, 4 s of RK4 in the Hamiltonian form: the observed change of
/// the Jacobi integral equals RK4's own dissipation predicted mode by mode,
/// ΔH = Σ E_m (|R(iω_m h)|^{2N} − 1), |R(iy)|² = 1 − y⁶/72 + y⁸/576, with the
/// modal energies E_m and frequencies ω_m from the linearization (tolerance
/// 0.1 % of ΔH, observed ~2e-6: nonlinear energy exchange at this amplitude is ~1e-4, the
/// modal energies add to the total to < 1e-3); and the drift falls at least
/// 16-fold when dt is halved from 0.5 to 0.25 ms (asymptotically 32 = 2⁵).
#[test]
fn spinning_15_dof_blade_drift_is_rk4_dissipation() {
    let (model, _) = nm80_like_beam(3);
    let n = model.n_dof();
    assert_eq!(n, 15);
    let mut data = Data::new(&model);
    let newton = EquilibriumParams {
        tolerance: 1e-6,
        max_iterations: 20,
        fd_step: 1e-6,
    };
    let straight = vec![0.0; n];
    let (eq, a) =
        linearize_at_equilibrium(&model, &mut data, 0.0, &straight, &newton, 1e-3).unwrap();
    let mut x_eq = eq.q.clone();
    x_eq.extend(vec![0.0; n]);
    let ms = modes(&a, 2 * n, 2 * n).unwrap();
    assert_eq!(ms.len(), n);
    let top_hz = ms[n - 1].frequency_hz;
    eprintln!(
        "15-DOF blade: modes {:.2?} Hz",
        ms.iter().map(|m| m.frequency_hz).collect::<Vec<_>>()
    );
    assert!(top_hz > 60.0 && top_hz < 90.0, "highest mode {top_hz} Hz");
    let mut h2 = Sim::new(&model, StateForm::SecondOrder);
    let h_eq = h2.jacobi(0.0, &x_eq);
    let mut x0 = x_eq.clone();
    let mut modal = Vec::new();
    for m in &ms {
        let w = 2.0 * PI * m.frequency_hz;
        let re: Vec<f64> = m.shape.iter().map(|z| z.0).collect();
        let amp = (0..n)
            .map(|i| re[i].abs().max(re[i + n].abs() / w))
            .fold(0.0, f64::max);
        let dx: Vec<f64> = re.iter().map(|v| 1e-4 * v / amp).collect();
        let xm: Vec<f64> = x_eq.iter().zip(&dx).map(|(a, b)| a + b).collect();
        modal.push((w, h2.jacobi(0.0, &xm) - h_eq));
        for i in 0..2 * n {
            x0[i] += dx[i];
        }
    }
    let e0 = h2.jacobi(0.0, &x0) - h_eq;
    let e_sum: f64 = modal.iter().map(|m| m.1).sum();
    assert!(
        (e0 - e_sum).abs() < 1e-3 * e0,
        "modal energies {e_sum} vs total {e0}"
    );
    let xh0 = to_hamiltonian(&model, 0.0, &x0);
    let t_end: f64 = 4.0;
    let mut drifts = Vec::new();
    for dt in [1e-3_f64, 5e-4, 2.5e-4] {
        let n_steps = (t_end / dt).round() as usize;
        let mut sim = Sim::new(&model, StateForm::Hamiltonian);
        let mut x = xh0.clone();
        rk4_to_end(&mut sim, &mut x, dt, n_steps);
        let obs = sim.jacobi(t_end, &x) - sim.jacobi(0.0, &xh0);
        let pred: f64 = modal
            .iter()
            .map(|(w, e)| {
                let y = w * dt;
                let r2 = 1.0 - y.powi(6) / 72.0 + y.powi(8) / 576.0;
                e * (r2.powf(n_steps as f64) - 1.0)
            })
            .sum();
        eprintln!(
            "dt {dt}: ΔH observed {obs:.6e} J, predicted {pred:.6e} J ({:.3} % of E0 = {e0:.4e} J; {:.3} %/s)",
            100.0 * obs / e0,
            100.0 * obs / e0 / t_end
        );
        assert!(
            (obs - pred).abs() < 1e-3 * pred.abs(),
            "dt {dt}: observed {obs} vs predicted {pred}"
        );
        drifts.push(obs);
    }
    let r1 = drifts[0] / drifts[1];
    let r2 = drifts[1] / drifts[2];
    eprintln!("drift ratio per halving: 1→0.5 ms {r1:.1}, 0.5→0.25 ms {r2:.1}");
    assert!(r2 >= 16.0);
}
