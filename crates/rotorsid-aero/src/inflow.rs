//! Dynamic inflow: the axial induction as a continuous state relaxing towards
//! its quasi-steady value, τ da/dt = a_qs − a (Pitt–Peters/Johnson, Øye), with
//! a derivative function the coupled system calls inside its RK4.
//!
//! # State layout
//! With n induction elements (1 for uniform induction, one per section for
//! annular induction) the state is `x = [a_0 … a_{n−1}]`, and for Øye's
//! two-time-constant filter `x = [a_0 … a_{n−1}, y_0 … y_{n−1}]` where
//! y = W_int − k a_qs is the shifted intermediate state. The induction the
//! loads use is always `x[..n]`.

use crate::Error;
use crate::choice::InductionLayout;
use crate::momentum::{thrust_coefficient, thrust_coefficient_slope};
use crate::rotor::Model;

/// The dynamic-inflow model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DynamicInflowModel {
    /// Pitt–Peters/Johnson, non-linear: (16/(3π))(R/V) da/dt = C_T,qs − C_T(a),
    /// with C_T(a) = 4a(1 − a) (Buhl above a = 0.4) and C_T,qs = C_T(a_qs).
    PittPeters,
    /// Pitt–Peters/Johnson linearised about the current a:
    /// τ = (16/(3π)) (R/V) / C_T′(a), = (4/(3π)) R/(V(1 − 2a)) for a ≤ 0.4
    /// (Buhl's slope above, so τ stays finite).
    PittPetersLinearized,
    /// Øye's single time constant τ₁ = 1.1/(1 − 1.3 min(a, 0.5)) · R/V.
    Oye,
    /// Øye's two-time-constant filter:
    /// W_int + τ₁ dW_int/dt = a_qs + k τ₁ da_qs/dt, a + τ₂ da/dt = W_int,
    /// τ₂ = (0.39 − 0.26 (r/R)²) τ₁.
    OyeTwoTimeConstant {
        /// Øye's k (0.6 in Snel & Schepers 1995).
        k: f64,
        /// r/R used for τ₂ with uniform induction (one element) [-].
        uniform_radius_fraction: f64,
    },
}

/// Number of induction elements of a layout.
pub fn n_elements(model: &Model, layout: InductionLayout) -> usize {
    match layout {
        InductionLayout::Uniform => 1,
        InductionLayout::Annular => model.n_sections(),
    }
}

/// Length of the dynamic-inflow state.
pub fn state_dim(model: &Model, inflow: &DynamicInflowModel, layout: InductionLayout) -> usize {
    let n = n_elements(model, layout);
    match inflow {
        DynamicInflowModel::OyeTwoTimeConstant { .. } => 2 * n,
        _ => n,
    }
}

/// Check the model's knobs.
pub fn validate(inflow: &DynamicInflowModel) -> Result<(), Error> {
    if let DynamicInflowModel::OyeTwoTimeConstant {
        k,
        uniform_radius_fraction,
    } = *inflow
        && !((0.0..1.0).contains(&k) && (0.0..=1.0).contains(&uniform_radius_fraction))
    {
        return Err(Error::InvalidParams(format!(
            "Øye filter: k = {k} must be in [0, 1), r/R = {uniform_radius_fraction} in [0, 1]"
        )));
    }
    Ok(())
}

/// The inverse time constant 1/τ of the first-order relaxation [1/s] at
/// induction `a`, rotor radius `radius` [m] and axial wind `wind_speed` [m/s]
/// (written as V/R·g(a), so it is 0, not NaN, at zero wind). For
/// [`DynamicInflowModel::PittPeters`] this is the linearised rate; for the
/// two-time-constant filter it is 1/τ₁.
pub fn inverse_time_constant(
    inflow: &DynamicInflowModel,
    a: f64,
    radius: f64,
    wind_speed: f64,
) -> f64 {
    let v_over_r = wind_speed.abs() / radius;
    match inflow {
        DynamicInflowModel::PittPeters | DynamicInflowModel::PittPetersLinearized => {
            v_over_r
                * (3.0 * std::f64::consts::PI / 16.0)
                * thrust_coefficient_slope(a, 1.0).max(0.0)
        }
        DynamicInflowModel::Oye | DynamicInflowModel::OyeTwoTimeConstant { .. } => {
            v_over_r * (1.0 - 1.3 * a.clamp(0.0, 0.5)) / 1.1
        }
    }
}

/// The equilibrium state for quasi-steady inductions `a_qs` (length n): a = a_qs
/// and, for Øye's filter, y = (1 − k) a_qs.
pub fn steady_state(inflow: &DynamicInflowModel, a_qs: &[f64], x: &mut [f64]) {
    let n = a_qs.len();
    x[..n].copy_from_slice(a_qs);
    if let DynamicInflowModel::OyeTwoTimeConstant { k, .. } = *inflow {
        assert_eq!(x.len(), 2 * n, "steady_state: Øye state has 2n entries");
        for i in 0..n {
            x[n + i] = (1.0 - k) * a_qs[i];
        }
    } else {
        assert_eq!(x.len(), n, "steady_state: state has n entries");
    }
}

/// dx/dt of the dynamic-inflow state (layout in the module docs) given the
/// quasi-steady inductions `a_qs` implied by the current loads (from
/// [`crate::blade_loads`]: `a_qs_uniform` or the sections' `a_qs`).
/// `wind_speed` is the rotor's axial wind V_ax [m/s]. Allocation-free.
///
/// # Panics
/// If slice lengths do not match `layout` (a programming error).
pub fn derivative(
    model: &Model,
    inflow: &DynamicInflowModel,
    layout: InductionLayout,
    wind_speed: f64,
    a_qs: &[f64],
    x: &[f64],
    dxdt: &mut [f64],
) {
    let n = n_elements(model, layout);
    let dim = state_dim(model, inflow, layout);
    assert!(
        a_qs.len() == n && x.len() == dim && dxdt.len() == dim,
        "dynamic_inflow::derivative: a_qs needs {n}, x and dxdt {dim} entries"
    );
    let radius = model.tip_radius();
    let v_over_r = wind_speed.abs() / radius;
    match *inflow {
        DynamicInflowModel::PittPeters => {
            let c = v_over_r * 3.0 * std::f64::consts::PI / 16.0;
            for i in 0..n {
                dxdt[i] = c * (thrust_coefficient(a_qs[i], 1.0) - thrust_coefficient(x[i], 1.0));
            }
        }
        DynamicInflowModel::PittPetersLinearized | DynamicInflowModel::Oye => {
            for i in 0..n {
                dxdt[i] =
                    inverse_time_constant(inflow, x[i], radius, wind_speed) * (a_qs[i] - x[i]);
            }
        }
        DynamicInflowModel::OyeTwoTimeConstant {
            k,
            uniform_radius_fraction,
        } => {
            for i in 0..n {
                let a = x[i];
                let y = x[n + i];
                let inv_tau1 = inverse_time_constant(inflow, a, radius, wind_speed);
                let rr = match layout {
                    InductionLayout::Uniform => uniform_radius_fraction,
                    InductionLayout::Annular => model.sections()[i].radius / radius,
                };
                let inv_tau2 = inv_tau1 / (0.39 - 0.26 * rr * rr);
                let w_int = y + k * a_qs[i];
                dxdt[n + i] = inv_tau1 * ((1.0 - k) * a_qs[i] - y);
                dxdt[i] = inv_tau2 * (w_int - a);
            }
        }
    }
}
