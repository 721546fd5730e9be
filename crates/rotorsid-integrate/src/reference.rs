//! Adaptive reference integration (Dormand–Prince 5(4) and 8(5,3)) through
//! `ode_solvers`, on the same [`System`] trait, for checking fixed-step runs
//! against a tight-tolerance solution in tests.
//!
//! `ode_solvers` is built on its own nalgebra (0.34) and takes `&self`; its
//! types stay inside this module (copied through slices), and the system's
//! `&mut` scratch is reached through a `RefCell`.

use std::cell::RefCell;

use ode_solvers::{DVector, Dop853, Dopri5, OutputType};

use crate::{Error, System};

/// Which embedded Runge–Kutta pair to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdaptiveMethod {
    /// Dormand–Prince 5(4).
    Dopri5,
    /// Dormand–Prince 8(5,3).
    Dop853,
}

/// Tolerances of the adaptive reference integration.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveParams {
    /// The embedded pair.
    pub method: AdaptiveMethod,
    /// Relative tolerance per step.
    pub rtol: f64,
    /// Absolute tolerance per step (in the state's units).
    pub atol: f64,
}

/// ode_solvers tests for stiffness every `n_stiff` accepted steps and aborts
/// when its heuristic fires; at the tight tolerances of a reference solution
/// that heuristic misfires on smooth time-dependent systems (seen on a yawing
/// hub with Dop853), so the test is never run: the step count is the guard.
const NO_STIFFNESS_TEST: u32 = u32::MAX;

struct Adapter<'a, S: System + ?Sized> {
    system: RefCell<&'a mut S>,
    x_buf: RefCell<(Vec<f64>, Vec<f64>)>,
}

impl<S: System + ?Sized> ode_solvers::System<f64, DVector<f64>> for Adapter<'_, S> {
    fn system(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) {
        let mut bufs = self.x_buf.borrow_mut();
        let (x, dxdt) = &mut *bufs;
        x.copy_from_slice(y.as_slice());
        self.system.borrow_mut().derivative(t, x, dxdt);
        dy.as_mut_slice().copy_from_slice(dxdt);
    }
}

/// Integrate from `(t0, x)` to `t_end` adaptively; `x` is overwritten with
/// the state at `t_end`. Returns the number of accepted steps.
pub fn integrate_adaptive<S: System + ?Sized>(
    system: &mut S,
    params: &AdaptiveParams,
    t0: f64,
    t_end: f64,
    x: &mut [f64],
) -> Result<usize, Error> {
    let n = system.dim();
    assert_eq!(
        x.len(),
        n,
        "integrate_adaptive: state length {} != system dim {n}",
        x.len()
    );
    if !(params.rtol > 0.0 && params.atol > 0.0) {
        return Err(Error::InvalidParams(format!(
            "rtol = {} and atol = {} must be > 0",
            params.rtol, params.atol
        )));
    }
    if !(t_end > t0) {
        return Err(Error::InvalidParams(format!(
            "t_end = {t_end} must exceed t0 = {t0}"
        )));
    }
    let adapter = Adapter {
        system: RefCell::new(system),
        x_buf: RefCell::new((vec![0.0; n], vec![0.0; n])),
    };
    let y0 = DVector::from_column_slice(x);
    // Sparse output (one entry per accepted step; the last is at `t_end`):
    // the dense-output path of ode_solvers 0.6 mis-handles a single span.
    let span = t_end - t0;
    let n_max = 100_000_000;
    let fail = |reason: String| Error::AdaptiveFailed { time: t0, reason };
    let (last, steps) = match params.method {
        AdaptiveMethod::Dopri5 => {
            // Hairer's defaults: safety 0.9, beta 0.04, factors 0.2..10.
            let mut s = Dopri5::from_param(
                adapter,
                t0,
                t_end,
                span,
                y0,
                params.rtol,
                params.atol,
                0.9,
                0.04,
                0.2,
                10.0,
                span,
                0.0,
                n_max,
                NO_STIFFNESS_TEST,
                OutputType::Sparse,
            );
            let stats = s.integrate().map_err(|e| fail(e.to_string()))?;
            (s.y_out().last().cloned(), stats.accepted_steps)
        }
        AdaptiveMethod::Dop853 => {
            // Hairer's defaults: safety 0.9, beta 0, factors 1/3..6.
            let mut s = Dop853::from_param(
                adapter,
                t0,
                t_end,
                span,
                y0,
                params.rtol,
                params.atol,
                0.9,
                0.0,
                0.333,
                6.0,
                span,
                0.0,
                n_max,
                NO_STIFFNESS_TEST,
                OutputType::Sparse,
            );
            let stats = s.integrate().map_err(|e| fail(e.to_string()))?;
            (s.y_out().last().cloned(), stats.accepted_steps)
        }
    };
    let last = last.ok_or_else(|| fail("no output produced".into()))?;
    x.copy_from_slice(last.as_slice());
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Error::BlowUp {
            time: t_end,
            step: steps as usize,
            state_index: i,
            value: x[i],
            bound: f64::INFINITY,
        });
    }
    Ok(steps as usize)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Rk4Params, Rk4Work, rk4_integrate};

    /// Van der Pol oscillator (μ = 1): non-linear, no closed form.
    struct VanDerPol;
    impl System for VanDerPol {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&mut self, _t: f64, x: &[f64], d: &mut [f64]) {
            d[0] = x[1];
            d[1] = (1.0 - x[0] * x[0]) * x[1] - x[0];
        }
    }

    #[test]
    fn rk4_agrees_with_dop853_within_its_truncation_error() {
        let mut reference = [2.0, 0.0];
        let p = AdaptiveParams {
            method: AdaptiveMethod::Dop853,
            rtol: 1e-13,
            atol: 1e-13,
        };
        integrate_adaptive(&mut VanDerPol, &p, 0.0, 10.0, &mut reference).unwrap();
        let mut dopri = [2.0, 0.0];
        let p5 = AdaptiveParams {
            method: AdaptiveMethod::Dopri5,
            rtol: 1e-12,
            atol: 1e-12,
        };
        integrate_adaptive(&mut VanDerPol, &p5, 0.0, 10.0, &mut dopri).unwrap();
        // The two adaptive pairs agree far below RK4's error at h = 1e-3.
        assert!(
            (dopri[0] - reference[0]).abs() < 1e-9,
            "{dopri:?} {reference:?}"
        );
        let mut errs = Vec::new();
        for n in [5_000usize, 10_000] {
            let mut x = [2.0, 0.0];
            let mut w = Rk4Work::new(2);
            let rp = Rk4Params {
                dt: 10.0 / n as f64,
                n_steps: n,
                observe_every: n,
                bound: None,
            };
            rk4_integrate(&mut VanDerPol, &mut w, &rp, 0.0, &mut x, |_, _, _, _| {}).unwrap();
            errs.push(((x[0] - reference[0]).powi(2) + (x[1] - reference[1]).powi(2)).sqrt());
        }
        // Global error O(h^4): halving h divides it by ~16, and it is small.
        let ratio = errs[0] / errs[1];
        assert!((ratio - 16.0).abs() < 1.6, "ratio {ratio}, errors {errs:?}");
        assert!(errs[0] < 1e-10, "{errs:?}");
    }

    #[test]
    fn bad_tolerances_are_errors() {
        let mut x = [2.0, 0.0];
        let p = AdaptiveParams {
            method: AdaptiveMethod::Dopri5,
            rtol: 0.0,
            atol: 1e-9,
        };
        assert!(matches!(
            integrate_adaptive(&mut VanDerPol, &p, 0.0, 1.0, &mut x),
            Err(Error::InvalidParams(_))
        ));
    }
}
