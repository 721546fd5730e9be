//! Static equilibrium in the rotating frame (Newton iteration), linearization
//! of the state derivative (central differences with Richardson
//! extrapolation; never in the step loop) and modal analysis (faer).

use crate::data::Data;
use crate::dynamics::{
    hamiltonian_rates, kinematics, kinematics_hamiltonian, kinematics_second_order,
    second_order_rates_crba, update_mass_matrix,
};
use crate::model::{Error, Model};

/// Knobs of the equilibrium search.
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumParams {
    /// Converged when the residual's max norm is below this [N m].
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Central-difference step of the residual Jacobian [rad] (e.g. 1e-6).
    pub fd_step: f64,
}

/// A static equilibrium `q̇ = 0, ṗ = 0` in the rotating hub frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Equilibrium hinge angles [rad].
    pub q: Vec<f64>,
    /// Generalized momenta there (`p = b(q)`, the hub-induced part) [kg m²/s].
    pub p: Vec<f64>,
    /// Max-norm of the residual generalized force at `q` [N m].
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// Residual generalized force at rest, `M q̈(q, q̇ = 0)` [N m]: centrifugal,
/// hub-acceleration and gravity loads, springs and the caller's loads.
pub fn static_residual<F: FnMut(&Model, &mut Data)>(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    loads: &mut F,
    out: &mut [f64],
) {
    let n = model.n_dof();
    let zeros = vec![0.0; n];
    kinematics(model, data, t, q, &zeros);
    loads(model, data);
    let mut dx = vec![0.0; 2 * n];
    // The mass-matrix route: M is needed for the residual anyway.
    second_order_rates_crba(model, data, &mut dx);
    // M q̈ = residual
    let m = data.mass_matrix();
    for i in 0..n {
        out[i] = (0..n).map(|j| m[i * n + j] * dx[n + j]).sum();
    }
}

/// Static equilibrium in the rotating frame by Newton iteration from
/// `q_guess`, with the caller's loads (`loads` is called after the
/// kinematics of each trial configuration: add point loads or generalized
/// forces there; it may depend on the state). The residual Jacobian is taken
/// by central differences; steps are halved while they do not reduce the residual.
pub fn static_equilibrium<F: FnMut(&Model, &mut Data)>(
    model: &Model,
    data: &mut Data,
    t: f64,
    q_guess: &[f64],
    params: &EquilibriumParams,
    mut loads: F,
) -> Result<Equilibrium, Error> {
    let n = model.n_dof();
    assert_eq!(q_guess.len(), n, "static_equilibrium: q_guess length");
    let fail = |iterations, residual, reason: String| Error::EquilibriumNotConverged {
        iterations,
        residual,
        tolerance: params.tolerance,
        reason,
    };
    let mut q = q_guess.to_vec();
    let mut r = vec![0.0; n];
    let mut rp = vec![0.0; n];
    let mut rm = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let norm = |v: &[f64]| v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    static_residual(model, data, t, &q, &mut loads, &mut r);
    let mut res = norm(&r);
    let mut it = 0;
    while res > params.tolerance || !res.is_finite() {
        if !res.is_finite() {
            return Err(fail(it, res, "the residual is not finite".into()));
        }
        if it == params.max_iterations {
            return Err(fail(it, res, "iteration limit reached".into()));
        }
        it += 1;
        for j in 0..n {
            let h = params.fd_step * q[j].abs().max(1.0);
            let q0 = q[j];
            q[j] = q0 + h;
            static_residual(model, data, t, &q, &mut loads, &mut rp);
            q[j] = q0 - h;
            static_residual(model, data, t, &q, &mut loads, &mut rm);
            q[j] = q0;
            for i in 0..n {
                jac[i * n + j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let mut dq: Vec<f64> = r.iter().map(|v| -v).collect();
        if !lu_solve(&mut jac, &mut dq, n) {
            return Err(fail(it, res, "the residual Jacobian is singular".into()));
        }
        let mut step = 1.0;
        let mut trial = vec![0.0; n];
        loop {
            for i in 0..n {
                trial[i] = q[i] + step * dq[i];
            }
            static_residual(model, data, t, &trial, &mut loads, &mut rp);
            let rn = norm(&rp);
            if rn < res || step < 1e-3 {
                q.copy_from_slice(&trial);
                r.copy_from_slice(&rp);
                res = rn;
                break;
            }
            step *= 0.5;
        }
    }
    let zeros = vec![0.0; n];
    kinematics(model, data, t, &q, &zeros);
    let p = data.p().to_vec();
    Ok(Equilibrium {
        q,
        p,
        residual: res,
        iterations: it,
    })
}

/// Solve the dense `n × n` system `a x = b` by Gaussian elimination with
/// partial pivoting (for Newton steps of equilibrium searches, not for the
/// step loop). `a` (row-major) is destroyed and `b` is overwritten with the
/// solution. Returns false if a pivot falls below 1e-14 of the largest
/// entry (numerically singular) or the solution is not finite.
pub fn lu_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    assert!(
        a.len() == n * n && b.len() == n,
        "lu_solve: a is {} long, b {}, n = {n}",
        a.len(),
        b.len()
    );
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for k in 0..n {
        let piv = (k..n)
            .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
            .unwrap_or(k);
        if !(a[piv * n + k].abs() > 1e-14 * scale) {
            return false;
        }
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            b.swap(k, piv);
        }
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            if f != 0.0 {
                for j in k..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
    b.iter().all(|v| v.is_finite())
}

/// Which state layout a linearization or simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateForm {
    /// `x = [q, p]`: hinge angles [rad] and generalized momenta [kg m²/s].
    Hamiltonian,
    /// `x = [q, q̇]`: hinge angles [rad] and rates [rad/s].
    SecondOrder,
}

/// Knobs of [`linearize`].
#[derive(Debug, Clone, PartialEq)]
pub struct LinearizeParams {
    /// The state layout of the Jacobian.
    pub form: StateForm,
    /// Base step for the angles [rad] (e.g. 1e-3; Richardson extrapolation
    /// from h and h/2 makes the truncation error O(h⁴)). Rates and momenta
    /// use the same relative step on their own scale; the derivative is
    /// exactly quadratic in them, so the central difference is exact there.
    pub q_step: f64,
}

impl LinearizeParams {
    /// The second-order layout `[q, q̇]` (the coupled blade's) with base
    /// angle step `q_step` [rad].
    pub const fn second_order(q_step: f64) -> Self {
        Self {
            form: StateForm::SecondOrder,
            q_step,
        }
    }
}

/// The Jacobian `A = ∂f/∂x` (2n×2n, row-major) of the state derivative at
/// `(t, x)` without external loads (add loads through `loads`, called after
/// the kinematics of every evaluation, as in the step loop).
pub fn linearize<F: FnMut(&Model, &mut Data)>(
    model: &Model,
    data: &mut Data,
    t: f64,
    x: &[f64],
    params: &LinearizeParams,
    mut loads: F,
) -> Vec<f64> {
    let n = model.n_dof();
    let ns = 2 * n;
    assert_eq!(x.len(), ns, "linearize: state length");
    let mut f = |x: &[f64], out: &mut [f64], data: &mut Data| match params.form {
        StateForm::Hamiltonian => {
            kinematics_hamiltonian(model, data, t, x);
            loads(model, data);
            hamiltonian_rates(model, data, out);
        }
        StateForm::SecondOrder => {
            // Off the step loop: the mass-matrix route (CRBA + Cholesky),
            // equal to the articulated-body solve of the simulations to
            // round-off (tested to 1e-12) and independent of it.
            kinematics_second_order(model, data, t, x);
            loads(model, data);
            second_order_rates_crba(model, data, out);
        }
    };
    // Scales of the second half: rates 1 rad/s; momenta diag(M)·1 rad/s.
    let mut x_rest = x.to_vec();
    x_rest[n..].iter_mut().for_each(|v| *v = 0.0);
    kinematics_second_order(model, data, t, &x_rest);
    update_mass_matrix(model, data);
    let mdiag: Vec<f64> = (0..n).map(|i| data.mass_matrix()[i * n + i]).collect();
    let mut jac = vec![0.0; ns * ns];
    let mut xp = x.to_vec();
    let mut fp = vec![0.0; ns];
    let mut fm = vec![0.0; ns];
    let mut d1 = vec![0.0; ns];
    for j in 0..ns {
        let scale = if j < n {
            1.0
        } else {
            match params.form {
                StateForm::SecondOrder => 1.0,
                StateForm::Hamiltonian => mdiag[j - n],
            }
        };
        let h = params.q_step * x[j].abs().max(scale);
        for (pass, hh) in [h, 0.5 * h].into_iter().enumerate() {
            xp[j] = x[j] + hh;
            f(&xp, &mut fp, data);
            xp[j] = x[j] - hh;
            f(&xp, &mut fm, data);
            xp[j] = x[j];
            let two_h = (x[j] + hh) - (x[j] - hh);
            for i in 0..ns {
                let d = (fp[i] - fm[i]) / two_h;
                if pass == 0 {
                    d1[i] = d;
                } else {
                    jac[i * ns + j] = (4.0 * d - d1[i]) / 3.0;
                }
            }
        }
    }
    jac
}

/// One mode of a linear system `ẋ = A x`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Eigenvalue `(re, im)` [1/s], `im ≥ 0`.
    pub eigenvalue: (f64, f64),
    /// Undamped natural frequency `|λ|/(2π)` [Hz].
    pub frequency_hz: f64,
    /// Damping ratio `−re λ/|λ|` [-].
    pub damping_ratio: f64,
    /// Eigenvector restricted to the first `n_shape` states (the hinge
    /// angles), scaled so its largest entry is `1 + 0i`.
    pub shape: Vec<(f64, f64)>,
}

/// The unloaded static equilibrium from `q_guess` (at time `t`) and the
/// second-order Jacobian `A` (`2n×2n`, row-major, state `[q, q̇]`) about
/// `x = [q_eq, 0]` with angle step `q_step`: the free-vibration linearization
/// (e.g. a blade at standstill or spinning in vacuum, without aerodynamics).
pub fn linearize_at_equilibrium(
    model: &Model,
    data: &mut Data,
    t: f64,
    q_guess: &[f64],
    params: &EquilibriumParams,
    q_step: f64,
) -> Result<(Equilibrium, Vec<f64>), Error> {
    let eq = static_equilibrium(model, data, t, q_guess, params, |_, _| {})?;
    let mut x = eq.q.clone();
    x.extend(std::iter::repeat_n(0.0, model.n_dof()));
    let a = linearize(
        model,
        data,
        t,
        &x,
        &LinearizeParams::second_order(q_step),
        |_, _| {},
    );
    Ok((eq, a))
}

/// Error of [`modes`]: the eigen-solver failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("eigen-decomposition failed: {0}")]
pub struct EigenError(pub String);

/// Modes of `ẋ = A x` (`a` row-major `ns×ns`), one per complex-conjugate pair
/// (and one per real eigenvalue), sorted by frequency; `shape` keeps the
/// first `n_shape` states.
pub fn modes(a: &[f64], ns: usize, n_shape: usize) -> Result<Vec<Mode>, EigenError> {
    assert_eq!(a.len(), ns * ns, "modes: matrix size");
    let m = faer::Mat::<f64>::from_fn(ns, ns, |i, j| a[i * ns + j]);
    let e = m.eigen().map_err(|e| EigenError(format!("{e:?}")))?;
    let s = e.S();
    let u = e.U();
    let mut out = Vec::new();
    for k in 0..ns {
        let lam = s.column_vector()[k];
        if lam.im < 0.0 {
            continue;
        }
        let mag = (lam.re * lam.re + lam.im * lam.im).sqrt();
        // normalize on the largest entry among the shape states
        let mut best = (0.0, 0.0);
        let mut best_abs = -1.0;
        for i in 0..n_shape.min(ns) {
            let z = u[(i, k)];
            let ab = z.re * z.re + z.im * z.im;
            if ab > best_abs {
                best_abs = ab;
                best = (z.re, z.im);
            }
        }
        let shape = (0..n_shape.min(ns))
            .map(|i| {
                let z = u[(i, k)];
                let d = best.0 * best.0 + best.1 * best.1;
                if d == 0.0 {
                    (0.0, 0.0)
                } else {
                    (
                        (z.re * best.0 + z.im * best.1) / d,
                        (z.im * best.0 - z.re * best.1) / d,
                    )
                }
            })
            .collect();
        out.push(Mode {
            eigenvalue: (lam.re, lam.im),
            frequency_hz: mag / (2.0 * std::f64::consts::PI),
            damping_ratio: if mag > 0.0 { -lam.re / mag } else { 0.0 },
            shape,
        });
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(out)
}
