//! Monodromy matrices: from a sequence of discrete `A_k`, or from a continuous periodic `ẋ = A(t) x`.
//!
//! Discrete: `x(k+1) = A_k x(k)`, `A_{k+N} = A_k`, the state-transition
//! matrices are `Φ(0) = I`, `Φ(k+1) = A_k Φ(k)`, and the monodromy is
//! `Φ(N) = A_{N−1} ··· A_1 A_0`.
//!
//! Continuous: the fundamental matrix `Ψ̇ = A(t) Ψ`, `Ψ(0) = I`, integrated by
//! classical RK4 (`rotorsid_integrate::rk4_step`) over one period `T`; the
//! monodromy is `Ψ(T)`. The step is halved until two successive results agree
//! to a caller-set tolerance (Richardson estimate for a fourth-order method:
//! error of the finer ≈ change / 15).

use faer::{Accum, Mat, MatMut, MatRef, Par};
use rotorsid_integrate::{Rk4Work, System, rk4_step};

use crate::Error;

/// A continuous linear time-periodic system `ẋ = A(t) x`, `A(t + T) = A(t)`.
pub trait PeriodicLinearSystem {
    /// Number of states `n`.
    fn dim(&self) -> usize;
    /// Period `T` [s] (or [rad] of azimuth when the time variable is ψ).
    fn period(&self) -> f64;
    /// Fill `a` (row-major `n × n`, `a[i * n + j] = A_ij`) with `A(t)`.
    /// Must not allocate: it is called four times per RK4 step.
    fn state_matrix(&mut self, t: f64, a: &mut [f64]);
}

impl<S: PeriodicLinearSystem + ?Sized> PeriodicLinearSystem for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn period(&self) -> f64 {
        (**self).period()
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        (**self).state_matrix(t, a)
    }
}

/// The matrix ODE `Ψ̇ = A(t) Ψ` as a flat first-order [`System`] of `n²`
/// states (`Ψ` column-major: column `j` is the response to `x(0) = e_j`).
struct FundamentalMatrix<'s, S: ?Sized> {
    system: &'s mut S,
    n: usize,
    /// `A(t)` row-major (scratch, filled by the system).
    a: Vec<f64>,
}

impl<S: PeriodicLinearSystem + ?Sized> System for FundamentalMatrix<'_, S> {
    fn dim(&self) -> usize {
        self.n * self.n
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let n = self.n;
        self.system.state_matrix(t, &mut self.a);
        let a = MatRef::from_row_major_slice(&self.a, n, n);
        let psi = MatRef::from_column_major_slice(x, n, n);
        let dpsi = MatMut::from_column_major_slice_mut(dxdt, n, n);
        faer::linalg::matmul::matmul(dpsi, Accum::Replace, a, psi, 1.0, Par::Seq);
    }
}

/// Knobs of [`monodromy_continuous`]; no silent defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct MonodromyParams {
    /// RK4 steps per period of the first (coarsest) integration.
    pub n_steps: usize,
    /// Accept when the estimated error of the finer of two successive
    /// integrations, `max|Φ_h − Φ_2h| / 15 / max(1, max|Φ_h|)`, is at most this.
    pub tolerance: f64,
    /// Give up after this many step halvings.
    pub max_halvings: usize,
}

/// A converged continuous monodromy and how it was obtained.
#[derive(Debug, Clone)]
pub struct ContinuousMonodromy {
    /// The monodromy matrix `Φ = Ψ(T)`.
    pub monodromy: Mat<f64>,
    /// RK4 steps per period of the accepted (finest) integration.
    pub n_steps: usize,
    /// Richardson error estimate of the accepted result (relative, max norm).
    pub error_estimate: f64,
    /// Observed order of convergence `log2(change_{h}/change_{h/2})` from the
    /// last three levels (`None` with only two levels); ≈ 4 for RK4.
    pub observed_order: Option<f64>,
}

/// Integrate the fundamental matrix of `system` over `[t0, t1]` in `n_steps`
/// RK4 steps, starting from the identity: the state-transition matrix
/// `Φ(t1, t0)`.
pub fn transition_continuous<S: PeriodicLinearSystem + ?Sized>(
    system: &mut S,
    t0: f64,
    t1: f64,
    n_steps: usize,
) -> Result<Mat<f64>, Error> {
    let n = system.dim();
    let mut work = FundamentalWork::new(n);
    transition_into(system, &mut work, t0, t1, n_steps)?;
    Ok(Mat::from_fn(n, n, |i, j| work.psi[j * n + i]))
}

/// Scratch of the fundamental-matrix integration.
struct FundamentalWork {
    psi: Vec<f64>,
    a: Vec<f64>,
    rk4: Rk4Work,
}

impl FundamentalWork {
    fn new(n: usize) -> Self {
        Self {
            psi: vec![0.0; n * n],
            a: vec![0.0; n * n],
            rk4: Rk4Work::new(n * n),
        }
    }
}

fn transition_into<S: PeriodicLinearSystem + ?Sized>(
    system: &mut S,
    work: &mut FundamentalWork,
    t0: f64,
    t1: f64,
    n_steps: usize,
) -> Result<(), Error> {
    let n = system.dim();
    if n_steps == 0 {
        return Err(Error::InvalidParams("n_steps must be >= 1".into()));
    }
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(Error::InvalidParams(format!(
            "interval [{t0}, {t1}] must be finite with t1 > t0"
        )));
    }
    work.psi.iter_mut().for_each(|v| *v = 0.0);
    for i in 0..n {
        work.psi[i * n + i] = 1.0;
    }
    let a = std::mem::take(&mut work.a);
    let mut fm = FundamentalMatrix { system, n, a };
    let dt = (t1 - t0) / n_steps as f64;
    for step in 0..n_steps {
        let t = t0 + step as f64 * dt;
        rk4_step(&mut fm, &mut work.rk4, t, dt, &mut work.psi);
    }
    work.a = fm.a;
    if let Some(idx) = work.psi.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFiniteTransition {
            t_end: t1,
            row: idx % n,
            col: idx / n,
        });
    }
    Ok(())
}

/// Monodromy of a continuous periodic system by RK4 integration of the
/// fundamental matrix over one period, halving the step until converged.
///
/// Errors: [`Error::InvalidParams`], [`Error::NonFiniteTransition`],
/// [`Error::MonodromyNotConverged`] (with the last error estimate).
pub fn monodromy_continuous<S: PeriodicLinearSystem + ?Sized>(
    system: &mut S,
    params: &MonodromyParams,
) -> Result<ContinuousMonodromy, Error> {
    let n = system.dim();
    let period = system.period();
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::InvalidParams(format!(
            "period = {period} must be finite and > 0"
        )));
    }
    if !(params.tolerance > 0.0) {
        return Err(Error::InvalidParams(format!(
            "tolerance = {} must be > 0",
            params.tolerance
        )));
    }
    let mut work = FundamentalWork::new(n);
    let mut n_steps = params.n_steps;
    transition_into(system, &mut work, 0.0, period, n_steps)?;
    let mut coarse = work.psi.clone();
    let mut last_change: Option<f64> = None;
    let mut error_estimate = f64::INFINITY;
    for _ in 0..params.max_halvings {
        n_steps *= 2;
        transition_into(system, &mut work, 0.0, period, n_steps)?;
        let scale = work.psi.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let change = work
            .psi
            .iter()
            .zip(&coarse)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / scale;
        // RK4: e_h ≈ C h⁴, so Φ_h − Φ_2h ≈ 15 e_h.
        error_estimate = change / 15.0;
        let observed_order = last_change.map(|prev| (prev / change).log2());
        if error_estimate <= params.tolerance {
            return Ok(ContinuousMonodromy {
                monodromy: Mat::from_fn(n, n, |i, j| work.psi[j * n + i]),
                n_steps,
                error_estimate,
                observed_order,
            });
        }
        last_change = Some(change);
        std::mem::swap(&mut coarse, &mut work.psi);
    }
    Err(Error::MonodromyNotConverged {
        n_steps,
        error_estimate,
        tolerance: params.tolerance,
    })
}

/// The exact one-sample maps `A_k = Φ(t_{k+1}, t_k)`, `t_k = k T / N`, of a
/// continuous periodic system, each integrated from the identity with
/// `steps_per_sample` RK4 steps: the discrete periodic system that sampled
/// data of `system` obeys.
pub fn discretize_periodic<S: PeriodicLinearSystem + ?Sized>(
    system: &mut S,
    n_samples: usize,
    steps_per_sample: usize,
) -> Result<Vec<Mat<f64>>, Error> {
    if n_samples == 0 {
        return Err(Error::InvalidParams("n_samples must be >= 1".into()));
    }
    let n = system.dim();
    let period = system.period();
    if !(period.is_finite() && period > 0.0) {
        return Err(Error::InvalidParams(format!(
            "period = {period} must be finite and > 0"
        )));
    }
    let dt = period / n_samples as f64;
    let mut work = FundamentalWork::new(n);
    (0..n_samples)
        .map(|k| {
            let t0 = k as f64 * dt;
            transition_into(system, &mut work, t0, t0 + dt, steps_per_sample)?;
            Ok(Mat::from_fn(n, n, |i, j| work.psi[j * n + i]))
        })
        .collect()
}

/// Check that `a_k` is a non-empty sequence of finite square matrices of one size; return `n`.
pub(crate) fn check_sequence(a_k: &[Mat<f64>]) -> Result<usize, Error> {
    let first = a_k.first().ok_or(Error::EmptySequence)?;
    let n = first.nrows();
    for (k, a) in a_k.iter().enumerate() {
        if a.nrows() != n || a.ncols() != n {
            return Err(Error::ShapeMismatch {
                index: k,
                rows: a.nrows(),
                cols: a.ncols(),
                expected: n,
            });
        }
        for j in 0..n {
            for i in 0..n {
                if !a[(i, j)].is_finite() {
                    return Err(Error::NonFiniteEntry {
                        index: k,
                        row: i,
                        col: j,
                    });
                }
            }
        }
    }
    if n == 0 {
        return Err(Error::ShapeMismatch {
            index: 0,
            rows: 0,
            cols: 0,
            expected: 0,
        });
    }
    Ok(n)
}

/// State-transition matrices `Φ(0) = I, Φ(1) = A_0, ..., Φ(N) = A_{N−1}···A_0`
/// (`N + 1` matrices) of a discrete periodic system.
pub fn transition_matrices(a_k: &[Mat<f64>]) -> Result<Vec<Mat<f64>>, Error> {
    let n = check_sequence(a_k)?;
    let mut out = Vec::with_capacity(a_k.len() + 1);
    out.push(Mat::<f64>::identity(n, n));
    for a in a_k {
        let prev = out.last().unwrap();
        let mut next = Mat::<f64>::zeros(n, n);
        faer::linalg::matmul::matmul(&mut next, Accum::Replace, a, prev, 1.0, Par::Seq);
        out.push(next);
    }
    Ok(out)
}

/// Monodromy `Φ = A_{N−1} ··· A_1 A_0` of a discrete periodic system.
pub fn monodromy_discrete(a_k: &[Mat<f64>]) -> Result<Mat<f64>, Error> {
    let n = check_sequence(a_k)?;
    let mut phi = Mat::<f64>::identity(n, n);
    let mut next = Mat::<f64>::zeros(n, n);
    for a in a_k {
        faer::linalg::matmul::matmul(&mut next, Accum::Replace, a, &phi, 1.0, Par::Seq);
        std::mem::swap(&mut phi, &mut next);
    }
    Ok(phi)
}
