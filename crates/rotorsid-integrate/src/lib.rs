//! Time integration of first-order systems `ẋ = f(t, x)` over flat state vectors.
//!
//! This crate owns one concept: stepping a state in time. It knows nothing of
//! multibody dynamics, aerodynamics or identification; anything that can fill
//! `dxdt` from `(t, x)` is a [`System`].
//!
//! * [`rk4_step`] is the classical fourth-order Runge–Kutta step (the
//!   integrator of the reference study: 40 s in 80,000 steps of 0.5 ms),
//!   working in caller-owned scratch ([`Rk4Work`]) so that the step loop
//!   never allocates;
//! * [`rk4_integrate`] runs a fixed number of steps, calls an observer every
//!   `observe_every` steps (capture at 2 kHz from a 0.5 ms step is
//!   `observe_every = 1`), and stops with [`Error::BlowUp`] naming the time
//!   and the state index as soon as a state is non-finite or beyond a bound;
//! * [`rk4_integrate_evaluated`] is the same run with an observer that sees
//!   the system just after it evaluated `f(t, x)` at the sampled state (the
//!   next step's first stage): a capture of loads or kinematics held in the
//!   system's scratch costs no extra evaluation;
//! * [`jacobian_central`] linearizes any system by central differences
//!   (used as an independent cross-check of analytic linearizations).
//!
//! The governing update, with `h` the step:
//!
//! ```text
//! k1 = f(t, x)            k2 = f(t + h/2, x + h/2 k1)
//! k3 = f(t + h/2, x + h/2 k2)     k4 = f(t + h, x + h k3)
//! x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! # Example
//!
//! A harmonic oscillator `q̈ = −ω² q` integrated for one period returns to
//! its initial state to RK4 accuracy:
//!
//! ```
//! use rotorsid_integrate::{rk4_integrate, Rk4Params, Rk4Work, System};
//!
//! struct Oscillator { omega: f64 }
//! impl System for Oscillator {
//!     fn dim(&self) -> usize { 2 }
//!     fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
//!         dxdt[0] = x[1];
//!         dxdt[1] = -self.omega * self.omega * x[0];
//!     }
//! }
//!
//! let omega = 2.0 * std::f64::consts::PI; // 1 Hz
//! let mut system = Oscillator { omega };
//! let mut work = Rk4Work::new(2);
//! let params = Rk4Params { dt: 1e-3, n_steps: 1000, observe_every: 100, bound: None };
//! let mut x = [1.0, 0.0];
//! let mut n_samples = 0;
//! rk4_integrate(&mut system, &mut work, &params, 0.0, &mut x, |_, _, _, _| n_samples += 1)
//!     .unwrap();
//! assert_eq!(n_samples, 11); // t = 0, 0.1, ..., 1.0
//! assert!((x[0] - 1.0).abs() < 1e-9 && x[1].abs() < 1e-8);
//! ```

mod reference;

pub use reference::{AdaptiveMethod, AdaptiveParams, integrate_adaptive};

/// A first-order system `ẋ = f(t, x)` with a flat state of fixed length.
///
/// `derivative` takes `&mut self` so that the system may keep preallocated
/// scratch (a `Data` in the Model/Data convention) and fill it without
/// allocating.
pub trait System {
    /// Length of the state vector.
    fn dim(&self) -> usize;
    /// Fill `dxdt` with `f(t, x)`. Both slices have length [`System::dim`].
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]);
}

impl<S: System + ?Sized> System for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        (**self).derivative(t, x, dxdt)
    }
}

/// Errors of the time integration: numerical trouble found while stepping.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A state became non-finite or left the caller's bound.
    #[error(
        "integration blew up at t = {time} s (step {step}): state {state_index} = {value} \
         (bound {bound})"
    )]
    BlowUp {
        /// Time at the end of the failing step [s].
        time: f64,
        /// Index of the step that produced the bad state (1-based).
        step: usize,
        /// Index of the first offending entry of the state vector.
        state_index: usize,
        /// Its value (non-finite, or beyond `bound`).
        value: f64,
        /// The bound in force (`inf` when only finiteness is checked).
        bound: f64,
    },
    /// The integration parameters are not usable.
    #[error("invalid integration parameters: {0}")]
    InvalidParams(String),
    /// The adaptive reference integrator failed (step size underflow, too many steps).
    #[error("adaptive integration failed at t = {time} s: {reason}")]
    AdaptiveFailed {
        /// Time reached [s].
        time: f64,
        /// The solver's explanation.
        reason: String,
    },
}

/// Caller-owned scratch of [`rk4_step`]: the four stages and a trial state.
#[derive(Debug, Clone)]
pub struct Rk4Work {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    trial: Vec<f64>,
}

impl Rk4Work {
    /// Scratch for a state of length `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            trial: vec![0.0; n],
        }
    }

    /// The state length this scratch was made for.
    pub fn dim(&self) -> usize {
        self.k1.len()
    }
}

/// One classical RK4 step of length `dt` from `(t, x)`; `x` is overwritten
/// with the state at `t + dt`. Never allocates.
///
/// # Panics
/// If `x` or `work` do not match `system.dim()` (a programming error).
pub fn rk4_step<S: System + ?Sized>(
    system: &mut S,
    work: &mut Rk4Work,
    t: f64,
    dt: f64,
    x: &mut [f64],
) {
    let n = system.dim();
    assert_eq!(
        x.len(),
        n,
        "rk4_step: state length {} != system dim {n}",
        x.len()
    );
    assert_eq!(
        work.dim(),
        n,
        "rk4_step: scratch made for {} states, system has {n}",
        work.dim()
    );
    system.derivative(t, x, &mut work.k1);
    rk4_finish_step(system, work, t, dt, x);
}

/// The stages 2–4 and the update of an RK4 step whose first stage
/// `work.k1 = f(t, x)` has already been evaluated.
fn rk4_finish_step<S: System + ?Sized>(
    system: &mut S,
    work: &mut Rk4Work,
    t: f64,
    dt: f64,
    x: &mut [f64],
) {
    let n = x.len();
    let Rk4Work {
        k1,
        k2,
        k3,
        k4,
        trial,
    } = work;
    let half = 0.5 * dt;
    for i in 0..n {
        trial[i] = x[i] + half * k1[i];
    }
    system.derivative(t + half, trial, k2);
    for i in 0..n {
        trial[i] = x[i] + half * k2[i];
    }
    system.derivative(t + half, trial, k3);
    for i in 0..n {
        trial[i] = x[i] + dt * k3[i];
    }
    system.derivative(t + dt, trial, k4);
    let sixth = dt / 6.0;
    for i in 0..n {
        x[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

/// Knobs of a fixed-step run; no silent defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Rk4Params {
    /// Step length [s] (the reference study: 0.5e-3).
    pub dt: f64,
    /// Number of steps (the reference study: 80,000).
    pub n_steps: usize,
    /// Call the observer every this many steps (and at step 0); must be ≥ 1.
    pub observe_every: usize,
    /// Stop with [`Error::BlowUp`] when any |x_i| exceeds this bound;
    /// non-finite states are always caught.
    pub bound: Option<f64>,
}

/// What a completed run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Rk4Summary {
    /// Time at the end of the run [s].
    pub t_end: f64,
    /// Steps taken.
    pub n_steps: usize,
    /// Times the observer was called.
    pub n_observed: usize,
}

/// Integrate `n_steps` RK4 steps from `(t0, x)`, overwriting `x` with the
/// final state.
///
/// The observer is called as `observer(system, sample_idx, t, x)` at step 0
/// and after every `observe_every`-th step, so a run of `n_steps` with
/// `n_steps % observe_every == 0` yields `n_steps / observe_every + 1`
/// samples. Times are computed as `t0 + step·dt` (no accumulated round-off).
pub fn rk4_integrate<S, F>(
    system: &mut S,
    work: &mut Rk4Work,
    params: &Rk4Params,
    t0: f64,
    x: &mut [f64],
    mut observer: F,
) -> Result<Rk4Summary, Error>
where
    S: System + ?Sized,
    F: FnMut(&mut S, usize, f64, &[f64]),
{
    check_params(params)?;
    check_state(x, params.bound, t0, 0)?;
    let mut n_observed = 0;
    observer(system, n_observed, t0, x);
    n_observed += 1;
    for step in 1..=params.n_steps {
        let t = t0 + (step - 1) as f64 * params.dt;
        rk4_step(system, work, t, params.dt, x);
        let t_new = t0 + step as f64 * params.dt;
        check_state(x, params.bound, t_new, step)?;
        if step % params.observe_every == 0 {
            observer(system, n_observed, t_new, x);
            n_observed += 1;
        }
    }
    Ok(Rk4Summary {
        t_end: t0 + params.n_steps as f64 * params.dt,
        n_steps: params.n_steps,
        n_observed,
    })
}

/// [`rk4_integrate`] with an observer that sees the system right after it
/// evaluated `f(t, x)` at the sampled state: the observer is called as
/// `observer(system, sample_idx, t, x, dxdt)` with `dxdt = f(t, x)`, and the
/// system's scratch (kinematics, loads, ...) is that of this very evaluation.
///
/// Every sample but the last is the first stage `k1 = f(t_n, x_n)` of the
/// next step, so observing costs no extra evaluation; only the final sample
/// (after step `n_steps`, if it is a sampling step) evaluates `f` once more.
/// Samples, times and the trajectory are bit for bit those of
/// [`rk4_integrate`] (the same arithmetic in the same order), provided `f`
/// depends on `(t, x)` only.
pub fn rk4_integrate_evaluated<S, F>(
    system: &mut S,
    work: &mut Rk4Work,
    params: &Rk4Params,
    t0: f64,
    x: &mut [f64],
    mut observer: F,
) -> Result<Rk4Summary, Error>
where
    S: System + ?Sized,
    F: FnMut(&mut S, usize, f64, &[f64], &[f64]),
{
    check_params(params)?;
    let n = system.dim();
    assert_eq!(
        x.len(),
        n,
        "rk4_integrate_evaluated: state length {} != system dim {n}",
        x.len()
    );
    assert_eq!(
        work.dim(),
        n,
        "rk4_integrate_evaluated: scratch made for {} states, system has {n}",
        work.dim()
    );
    check_state(x, params.bound, t0, 0)?;
    let mut n_observed = 0;
    for step in 1..=params.n_steps {
        let t = t0 + (step - 1) as f64 * params.dt;
        system.derivative(t, x, &mut work.k1);
        if (step - 1).is_multiple_of(params.observe_every) {
            observer(system, n_observed, t, x, &work.k1);
            n_observed += 1;
        }
        rk4_finish_step(system, work, t, params.dt, x);
        check_state(x, params.bound, t0 + step as f64 * params.dt, step)?;
    }
    let t_end = t0 + params.n_steps as f64 * params.dt;
    if params.n_steps.is_multiple_of(params.observe_every) {
        system.derivative(t_end, x, &mut work.k1);
        observer(system, n_observed, t_end, x, &work.k1);
        n_observed += 1;
    }
    Ok(Rk4Summary {
        t_end,
        n_steps: params.n_steps,
        n_observed,
    })
}

fn check_params(params: &Rk4Params) -> Result<(), Error> {
    if !(params.dt.is_finite() && params.dt > 0.0) {
        return Err(Error::InvalidParams(format!(
            "dt = {} must be finite and > 0",
            params.dt
        )));
    }
    if params.observe_every == 0 {
        return Err(Error::InvalidParams("observe_every must be >= 1".into()));
    }
    if let Some(b) = params.bound
        && !(b > 0.0)
    {
        return Err(Error::InvalidParams(format!("bound = {b} must be > 0")));
    }
    Ok(())
}

fn check_state(x: &[f64], bound: Option<f64>, time: f64, step: usize) -> Result<(), Error> {
    let limit = bound.unwrap_or(f64::INFINITY);
    if let Some((state_index, &value)) = x
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && v.abs() <= limit))
    {
        return Err(Error::BlowUp {
            time,
            step,
            state_index,
            value,
            bound: limit,
        });
    }
    Ok(())
}

/// The Jacobian `∂f/∂x` at `(t, x)` by central differences, row-major
/// (`jac[i * n + j] = ∂f_i/∂x_j`).
///
/// Each column uses the step `h_j = rel_step · max(|x_j|, 1)`; the truncation
/// error is `O(h²)` and the round-off `O(ε/h)`, so `rel_step ≈ ε^(1/3) ≈ 6e-6`
/// balances the two for a smooth `f`. Allocates its result and two buffers:
/// meant for linearization, not for the step loop.
pub fn jacobian_central<S: System + ?Sized>(
    system: &mut S,
    t: f64,
    x: &[f64],
    rel_step: f64,
) -> Vec<f64> {
    let n = system.dim();
    assert_eq!(
        x.len(),
        n,
        "jacobian_central: state length {} != system dim {n}",
        x.len()
    );
    let mut jac = vec![0.0; n * n];
    let mut xp = x.to_vec();
    let mut fp = vec![0.0; n];
    let mut fm = vec![0.0; n];
    for j in 0..n {
        let h = rel_step * x[j].abs().max(1.0);
        xp[j] = x[j] + h;
        system.derivative(t, &xp, &mut fp);
        xp[j] = x[j] - h;
        system.derivative(t, &xp, &mut fm);
        xp[j] = x[j];
        // The step actually represented in floating point.
        let two_h = (x[j] + h) - (x[j] - h);
        for i in 0..n {
            jac[i * n + j] = (fp[i] - fm[i]) / two_h;
        }
    }
    jac
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẋ = λ x, exact solution x0 e^{λt}.
    struct Decay {
        lambda: f64,
    }
    impl System for Decay {
        fn dim(&self) -> usize {
            1
        }
        fn derivative(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
            dxdt[0] = self.lambda * x[0];
        }
    }

    /// Harmonic oscillator with a time-dependent forcing, to exercise `t`.
    struct Forced;
    impl System for Forced {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
            dxdt[0] = x[1];
            dxdt[1] = -4.0 * x[0] + t.cos();
        }
    }

    /// Exact solution of q̈ + 4q = cos t with q(0) = 1, q̇(0) = 0:
    /// q = (2/3) cos 2t + (1/3) cos t.
    fn forced_exact(t: f64) -> f64 {
        2.0 / 3.0 * (2.0 * t).cos() + (t).cos() / 3.0
    }

    fn run(system: &mut impl System, x0: &[f64], dt: f64, n: usize) -> Vec<f64> {
        let mut x = x0.to_vec();
        let mut work = Rk4Work::new(x.len());
        let p = Rk4Params {
            dt,
            n_steps: n,
            observe_every: n.max(1),
            bound: None,
        };
        rk4_integrate(system, &mut work, &p, 0.0, &mut x, |_, _, _, _| {}).unwrap();
        x
    }

    #[test]
    fn one_step_matches_the_taylor_series_to_fourth_order() {
        // For ẋ = λx one RK4 step multiplies by 1 + z + z²/2 + z³/6 + z⁴/24 exactly.
        let lambda = -3.0;
        let h = 0.1;
        let z: f64 = lambda * h;
        let x = run(&mut Decay { lambda }, &[1.0], h, 1);
        let expected = 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        assert!((x[0] - expected).abs() < 1e-15, "{} vs {expected}", x[0]);
    }

    #[test]
    fn observed_order_is_four_by_step_halving() {
        let t_end = 2.0;
        let errors: Vec<f64> = [40, 80, 160, 320]
            .iter()
            .map(|&n| {
                let x = run(&mut Forced, &[1.0, 0.0], t_end / n as f64, n);
                (x[0] - forced_exact(t_end)).abs()
            })
            .collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (order - 4.0).abs() < 0.1,
                "observed order {order}, errors {errors:?}"
            );
        }
    }

    #[test]
    fn observer_sees_every_kth_step_at_exact_times() {
        let mut times = Vec::new();
        let mut x = [1.0];
        let mut work = Rk4Work::new(1);
        let p = Rk4Params {
            dt: 0.25,
            n_steps: 12,
            observe_every: 4,
            bound: None,
        };
        let s = rk4_integrate(
            &mut Decay { lambda: -1.0 },
            &mut work,
            &p,
            1.0,
            &mut x,
            |_, k, t, _| times.push((k, t)),
        )
        .unwrap();
        assert_eq!(times, vec![(0, 1.0), (1, 2.0), (2, 3.0), (3, 4.0)]);
        assert_eq!(s.n_observed, 4);
        assert_eq!(s.t_end, 4.0);
    }

    /// A system that remembers the (t, x) of its last evaluation.
    struct Remembering {
        last: (f64, Vec<f64>),
        calls: usize,
    }
    impl System for Remembering {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
            self.last = (t, x.to_vec());
            self.calls += 1;
            Forced.derivative(t, x, dxdt);
        }
    }

    #[test]
    fn evaluated_observer_sees_a_fresh_evaluation_at_the_sample() {
        for (n_steps, every) in [(12, 1), (12, 4), (13, 4), (0, 3)] {
            let p = Rk4Params {
                dt: 0.05,
                n_steps,
                observe_every: every,
                bound: None,
            };
            // Reference: the plain observer, recording (t, x).
            let mut x_ref = [1.0, 0.0];
            let mut w = Rk4Work::new(2);
            let mut want = Vec::new();
            rk4_integrate(&mut Forced, &mut w, &p, 0.5, &mut x_ref, |_, k, t, x| {
                want.push((k, t, x.to_vec()))
            })
            .unwrap();
            let mut sys = Remembering {
                last: (f64::NAN, vec![]),
                calls: 0,
            };
            let mut x = [1.0, 0.0];
            let mut got = Vec::new();
            let s =
                rk4_integrate_evaluated(&mut sys, &mut w, &p, 0.5, &mut x, |sys, k, t, x, d| {
                    // The system's scratch is that of an evaluation at exactly (t, x) ...
                    assert_eq!(sys.last.0.to_bits(), t.to_bits());
                    assert_eq!(sys.last.1, x);
                    // ... and dxdt equals a fresh evaluation bit for bit.
                    let mut fresh = [0.0; 2];
                    Forced.derivative(t, x, &mut fresh);
                    assert_eq!(d, &fresh[..]);
                    got.push((k, t, x.to_vec()));
                })
                .unwrap();
            // Same samples and trajectory, bit for bit.
            assert_eq!(got, want, "n_steps {n_steps}, every {every}");
            assert_eq!(x, x_ref);
            assert_eq!(s.n_observed, want.len());
            // Four evaluations per step, plus one for a final sample only.
            let extra = usize::from(n_steps % every == 0);
            assert_eq!(sys.calls, 4 * n_steps + extra);
        }
    }

    #[test]
    fn blow_up_is_reported_with_time_and_index() {
        // ẋ = 10x from 1 exceeds 1e3 after ln(1e3)/10 ≈ 0.69 s.
        let mut x = [1.0];
        let mut work = Rk4Work::new(1);
        let p = Rk4Params {
            dt: 0.01,
            n_steps: 1000,
            observe_every: 1,
            bound: Some(1e3),
        };
        let err = rk4_integrate(
            &mut Decay { lambda: 10.0 },
            &mut work,
            &p,
            0.0,
            &mut x,
            |_, _, _, _| {},
        )
        .unwrap_err();
        match err {
            Error::BlowUp {
                time,
                state_index,
                value,
                ..
            } => {
                assert_eq!(state_index, 0);
                assert!(value > 1e3);
                assert!((time - 0.70).abs() < 0.011, "time {time}");
            }
            e => panic!("unexpected {e}"),
        }
        // Non-finite states are caught without a bound.
        let mut x = [f64::MAX / 2.0];
        let p = Rk4Params {
            dt: 1.0,
            n_steps: 10,
            observe_every: 1,
            bound: None,
        };
        let err = rk4_integrate(
            &mut Decay { lambda: 10.0 },
            &mut work,
            &p,
            0.0,
            &mut x,
            |_, _, _, _| {},
        )
        .unwrap_err();
        assert!(matches!(err, Error::BlowUp { step: 1, .. }), "{err}");
    }

    #[test]
    fn bad_params_are_errors_not_panics() {
        let mut x = [1.0];
        let mut work = Rk4Work::new(1);
        for p in [
            Rk4Params {
                dt: 0.0,
                n_steps: 1,
                observe_every: 1,
                bound: None,
            },
            Rk4Params {
                dt: f64::NAN,
                n_steps: 1,
                observe_every: 1,
                bound: None,
            },
            Rk4Params {
                dt: 0.1,
                n_steps: 1,
                observe_every: 0,
                bound: None,
            },
            Rk4Params {
                dt: 0.1,
                n_steps: 1,
                observe_every: 1,
                bound: Some(-1.0),
            },
        ] {
            let r = rk4_integrate(
                &mut Decay { lambda: 1.0 },
                &mut work,
                &p,
                0.0,
                &mut x,
                |_, _, _, _| {},
            );
            assert!(matches!(r, Err(Error::InvalidParams(_))), "{p:?}");
        }
    }

    #[test]
    fn central_jacobian_of_a_linear_system_is_exact() {
        // f(x) = A x + sin(t): Jacobian is A to round-off.
        struct Linear;
        impl System for Linear {
            fn dim(&self) -> usize {
                2
            }
            fn derivative(&mut self, t: f64, x: &[f64], d: &mut [f64]) {
                d[0] = 1.5 * x[0] - 2.0 * x[1] + t.sin();
                d[1] = 0.25 * x[0] + 3.0 * x[1];
            }
        }
        let j = jacobian_central(&mut Linear, 0.3, &[0.7, -1.2], 6e-6);
        let a = [1.5, -2.0, 0.25, 3.0];
        for (ji, ai) in j.iter().zip(a) {
            assert!((ji - ai).abs() < 1e-9, "{j:?}");
        }
    }
}
