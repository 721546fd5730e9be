//! Dynamic inflow: step responses against the models' time constants, the Øye
//! filter against its closed-form response, and a coupled pitch step.

use std::f64::consts::PI;

use rotorsid_aero::dynamic_inflow::{
    self, DynamicInflowModel, inverse_time_constant, state_dim, steady_state,
};
use rotorsid_aero::{
    AxialInduction, BladeInput, Data, InductionLayout, Interpolation, LoadFrame, LoadParams, Model,
    OperatingPoint, SolveParams, bem_solve, blade_loads, builtin,
};
use rotorsid_integrate::{Rk4Work, System, rk4_step};

/// The filter alone, driven by a constant quasi-steady induction.
struct Filter<'a> {
    model: &'a Model,
    inflow: DynamicInflowModel,
    wind: f64,
    a_qs: f64,
}

impl System for Filter<'_> {
    fn dim(&self) -> usize {
        state_dim(self.model, &self.inflow, InductionLayout::Uniform)
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        dynamic_inflow::derivative(
            self.model,
            &self.inflow,
            InductionLayout::Uniform,
            self.wind,
            &[self.a_qs],
            x,
            dxdt,
        );
    }
}

fn run<S: System>(
    sys: &mut S,
    x: &mut [f64],
    dt: f64,
    n: usize,
    mut observe: impl FnMut(f64, &[f64]),
) {
    let mut work = Rk4Work::new(sys.dim());
    for k in 0..n {
        rk4_step(sys, &mut work, k as f64 * dt, dt, x);
        observe((k + 1) as f64 * dt, x);
    }
}

#[test]
fn linearised_pitt_peters_time_constant_is_4_over_3pi_r_over_v_1_minus_2a() {
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let (r, v) = (63.0, 8.0);
    for a in [0.0, 0.2, 0.3, 0.38] {
        let tau = 4.0 / (3.0 * PI) * r / (v * (1.0 - 2.0 * a));
        // from the non-linear equation (16/(3π))(R/V) da/dt + 4a(1 − a) = C_T:
        // d/da of 4a(1 − a) is 4(1 − 2a), so τ = (16/(3π))(R/V)/(4(1 − 2a))
        let inv = inverse_time_constant(&DynamicInflowModel::PittPetersLinearized, a, r, v);
        assert!((inv * tau - 1.0).abs() < 1e-14, "a = {a}");
        let inv = inverse_time_constant(&DynamicInflowModel::Oye, a, r, v);
        assert!((inv * 1.1 / (1.0 - 1.3 * a) * r / v - 1.0).abs() < 1e-14);
    }
    // zero wind: no relaxation, not NaN
    assert_eq!(
        inverse_time_constant(&DynamicInflowModel::Oye, 0.3, r, 0.0),
        0.0
    );
    let _ = model;
}

#[test]
fn small_step_responses_have_the_model_time_constants() {
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let (wind, a0, step) = (8.0, 0.3, 1e-4);
    for inflow in [
        DynamicInflowModel::PittPeters,
        DynamicInflowModel::PittPetersLinearized,
        DynamicInflowModel::Oye,
    ] {
        let tau = 1.0 / inverse_time_constant(&inflow, a0, 63.0, wind);
        let mut sys = Filter {
            model: &model,
            inflow,
            wind,
            a_qs: a0 + step,
        };
        let mut x = vec![a0];
        let dt = tau / 400.0;
        let mut at = Vec::new();
        run(&mut sys, &mut x, dt, 1200, |t, x| at.push((t, x[0])));
        // e(t) = step·exp(−t/τ): measure τ from e(τ) and e(3τ). The time constant
        // changes by |dτ/da|·step ≈ 5e-4 relative over the step; RK4 error at
        // τ/400 is 1e-12: tolerance 1e-3
        for &(t, a) in [at[399], at[1199]].iter() {
            let measured = t / (step / (a0 + step - a)).ln();
            assert!(
                (measured / tau - 1.0).abs() < 1e-3,
                "{inflow:?}: τ {measured} vs {tau}"
            );
        }
    }
}

#[test]
fn oye_two_time_constant_filter_follows_its_closed_form_step_response() {
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let (k, s) = (0.6, 0.7);
    let inflow = DynamicInflowModel::OyeTwoTimeConstant {
        k,
        uniform_radius_fraction: s,
    };
    dynamic_inflow::validate(&inflow).unwrap();
    let (wind, a0, step) = (10.0, 0.25, 1e-4);
    let tau1 = 1.0 / inverse_time_constant(&inflow, a0, 63.0, wind);
    let tau2 = (0.39 - 0.26 * s * s) * tau1;
    let mut x = vec![0.0; 2];
    steady_state(&inflow, &[a0], &mut x);
    assert!((x[1] - (1.0 - k) * a0).abs() < 1e-15);
    let mut sys = Filter {
        model: &model,
        inflow,
        wind,
        a_qs: a0 + step,
    };
    let dt = tau2 / 200.0;
    // e = a − a1 = C e^{−t/τ2} + D e^{−t/τ1}, D = −(1 − k) Δ τ1/(τ1 − τ2), C = −Δ − D
    let d = -(1.0 - k) * step * tau1 / (tau1 - tau2);
    let c = -step - d;
    let mut worst: f64 = 0.0;
    run(&mut sys, &mut x, dt, 2000, |t, x| {
        let exact = a0 + step + c * (-t / tau2).exp() + d * (-t / tau1).exp();
        worst = worst.max((x[0] - exact).abs());
    });
    // τ1 varies by 1.3·Δ/(1 − 1.3 a) ≈ 2e-4 relative over the step: error ≤ 1e-3 Δ
    assert!(
        worst < 1e-3 * step,
        "worst deviation {worst} of a step {step}"
    );
    // k > 0: the filtered a responds faster at first than a single lag of τ1
    let single = 1.0 - (-(50.0 * dt) / tau1).exp();
    let mut x = vec![0.0; 2];
    steady_state(&inflow, &[a0], &mut x);
    run(&mut sys, &mut x, dt, 50, |_, _| {});
    assert!((x[0] - a0) / step > single);
}

/// Rigid uniform-induction rotor with a Pitt–Peters state: x = [a].
struct Rotor<'a> {
    model: &'a Model,
    data: Data,
    op: OperatingPoint,
    input: BladeInput,
    a_prime: Vec<f64>,
    inflow: DynamicInflowModel,
}

impl Rotor<'_> {
    fn a_qs(&mut self, a: f64) -> f64 {
        let p = LoadParams {
            tip_loss: false,
            hub_loss: false,
            drag_in_induction: true,
            frame: LoadFrame::Blade,
        };
        blade_loads(
            self.model,
            &mut self.data,
            &self.op,
            &self.input,
            AxialInduction::Uniform(a),
            &self.a_prime,
            &p,
        )
        .a_qs_uniform
    }
}

impl System for Rotor<'_> {
    fn dim(&self) -> usize {
        1
    }
    fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        let a_qs = self.a_qs(x[0]);
        let v = self.op.axial_wind_speed(self.model);
        dynamic_inflow::derivative(
            self.model,
            &self.inflow,
            InductionLayout::Uniform,
            v,
            &[a_qs],
            x,
            dxdt,
        );
    }
}

#[test]
fn coupled_pitch_step_decays_with_the_linearised_time_constant() {
    // After a pitch step the rotor's a relaxes with τ_eff = τ(a*)/(1 − ∂a_qs/∂a):
    // the thrust itself depends on a (more induction, less thrust), which speeds
    // the decay. Measured from the RK4 run, predicted from the quasi-steady map.
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    let op0 = OperatingPoint::axial(8.0, 7.55 * 8.0 / 63.0, 0.0);
    let s = bem_solve(
        &model,
        &mut data,
        &op0,
        &SolveParams::tight(InductionLayout::Uniform, false, false),
    )
    .unwrap();
    let a_prime: Vec<f64> = data.sections.iter().map(|x| x.a_prime).collect();
    let mut op = op0;
    op.pitch = 0.3f64.to_radians();
    let inflow = DynamicInflowModel::PittPetersLinearized;
    let mut rotor = Rotor {
        model: &model,
        data: Data::new(&model),
        op,
        input: BladeInput::new(&model, 0.0),
        a_prime,
        inflow,
    };
    // new equilibrium a* (a′ frozen) by bisection on a_qs(a) − a
    let (mut lo, mut hi) = (s.axial_induction - 0.1, s.axial_induction + 0.05);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rotor.a_qs(mid) > mid {
            lo = mid
        } else {
            hi = mid
        }
    }
    let a_star = 0.5 * (lo + hi);
    let h = 1e-6;
    let slope = (rotor.a_qs(a_star + h) - rotor.a_qs(a_star - h)) / (2.0 * h);
    assert!(slope < 0.0);
    let tau = 1.0 / inverse_time_constant(&inflow, a_star, 63.0, 8.0);
    let tau_eff = tau / (1.0 - slope);
    let dt = tau_eff / 200.0;
    let mut x = vec![s.axial_induction];
    let mut e = Vec::new();
    run(&mut rotor, &mut x, dt, 600, |_, x| e.push(x[0] - a_star));
    // between t = τ_eff and 3τ_eff: e2/e1 = exp(−2); the step moves a by
    // about 0.01, so τ(a) and the slope vary by ~2 % across it: tolerance 2 %
    let measured = 2.0 * tau_eff / (e[199] / e[599]).ln();
    assert!(
        (measured / tau_eff - 1.0).abs() < 0.02,
        "τ_eff measured {measured} vs predicted {tau_eff} (τ = {tau})"
    );
    assert!(
        e[0].signum() == e[599].signum(),
        "first-order: no overshoot"
    );
}

#[test]
fn every_model_and_layout_is_at_rest_at_its_steady_state() {
    let model = builtin::nm80(Interpolation::Linear).unwrap();
    let n = model.n_sections();
    let a_qs: Vec<f64> = (0..n).map(|i| 0.1 + 0.3 * i as f64 / n as f64).collect();
    for inflow in [
        DynamicInflowModel::PittPeters,
        DynamicInflowModel::PittPetersLinearized,
        DynamicInflowModel::Oye,
        DynamicInflowModel::OyeTwoTimeConstant {
            k: 0.6,
            uniform_radius_fraction: 0.7,
        },
    ] {
        for (layout, q) in [
            (InductionLayout::Uniform, &a_qs[..1]),
            (InductionLayout::Annular, &a_qs[..]),
        ] {
            let dim = state_dim(&model, &inflow, layout);
            let mut x = vec![0.0; dim];
            steady_state(&inflow, q, &mut x);
            let mut dx = vec![1.0; dim];
            dynamic_inflow::derivative(&model, &inflow, layout, 9.0, q, &x, &mut dx);
            assert!(
                dx.iter().all(|d| d.abs() < 1e-15),
                "{inflow:?} {layout:?}: {dx:?}"
            );
            // off equilibrium the state moves towards a_qs
            x[0] += 0.01;
            dynamic_inflow::derivative(&model, &inflow, layout, 9.0, q, &x, &mut dx);
            assert!(dx[0] < 0.0);
        }
    }
    let bad = DynamicInflowModel::OyeTwoTimeConstant {
        k: 1.5,
        uniform_radius_fraction: 0.7,
    };
    assert!(dynamic_inflow::validate(&bad).is_err());
}
