//! `rotorsid-floquet`: stability of linear time-periodic systems — monodromy, Floquet multipliers and exponents, principal frequencies.
//!
//! A rotor in gravity, shear, yaw or crossflow is, around its periodic steady
//! state, a linear time-periodic (LTP) system `ẋ = A(t) x`, `A(t + T) = A(t)`,
//! or sampled at `N` azimuth steps per revolution, `x(k+1) = A_k x(k)` with
//! `A_{k+N} = A_k` (the `A_k` identified by `rotorsid_ident::identify_periodic`).
//! Floquet theory reduces its stability to one matrix, the **monodromy**
//!
//! ```text
//! Φ = A_{N−1} ··· A_1 A_0          (discrete)      Φ = Ψ(T),  Ψ̇ = A(t) Ψ,  Ψ(0) = I   (continuous)
//! ```
//!
//! whose eigenvalues are the **Floquet multipliers** `μ_j`; the system is
//! asymptotically stable iff the spectral radius `ρ = max |μ_j| < 1`. The
//! **characteristic exponents** `η_j = ln(μ_j) / T` give damping and
//! frequency, but the frequency `Im η_j` is defined only modulo the rotor
//! frequency `Ω = 2π/T`. This crate resolves it by the harmonic content of
//! the periodic mode shape `p_j(t) = e^{−η_j t} Φ(t) v_j` (Skjoldan & Hansen
//! 2009; Bottasso & Cacciola 2015; docs/theory.md): the principal exponent is
//! `η_j + i h* Ω` with `h*` the Fourier harmonic of `p_j` holding the most
//! energy.
//!
//! * [`monodromy_discrete`], [`transition_matrices`]: products of the `A_k`;
//! * [`PeriodicLinearSystem`], [`monodromy_continuous`] (RK4 fundamental
//!   matrix with a step-halving convergence check), [`discretize_periodic`]
//!   (the exact one-sample maps `A_k` a sampled record of the system obeys);
//! * [`floquet_analysis`]: multipliers, exponents, principal frequencies,
//!   damping, harmonic participation, periodic mode shapes, stability verdict
//!   with its margin ([`FloquetAnalysis`], [`FloquetMode`]).
//!
//! External crates: `faer` for the matrix products and the general
//! eigendecomposition with complex eigenvectors (`Mat::eigen`);
//! `rotorsid-integrate` for the RK4 step; `thiserror` for [`Error`]; `serde`
//! for the serializable [`Verdict`].
//!
//! # Example
//!
//! The damped Mathieu equation `q̈ + c q̇ + (δ + ε cos t) q = 0` (period
//! `T = 2π`) inside its first instability tongue (`δ ≈ 1/4`) is unstable; the
//! monodromy's determinant is `e^{−cT}` (Liouville), and the multipliers of a
//! period-doubling instability are real and negative.
//!
//! ```
//! use rotorsid_floquet::{
//!     discretize_periodic, floquet_analysis, FloquetParams, PeriodicLinearSystem,
//! };
//!
//! struct Mathieu { delta: f64, epsilon: f64, c: f64 }
//! impl PeriodicLinearSystem for Mathieu {
//!     fn dim(&self) -> usize { 2 }
//!     fn period(&self) -> f64 { 2.0 * std::f64::consts::PI }
//!     fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
//!         a.copy_from_slice(&[0.0, 1.0, -(self.delta + self.epsilon * t.cos()), -self.c]);
//!     }
//! }
//!
//! let mut sys = Mathieu { delta: 0.25, epsilon: 0.1, c: 0.01 };
//! let a_k = discretize_periodic(&mut sys, 64, 16).unwrap(); // 64 samples per period
//! let params = FloquetParams { n_harmonics: 2, marginal_tolerance: 1e-9, keep_periodic_shapes: false };
//! let fl = floquet_analysis(&a_k, sys.period() / 64.0, &params).unwrap();
//! assert!(!fl.stable && fl.spectral_radius > 1.0);
//! let det = fl.multipliers[0] * fl.multipliers[1];
//! assert!((det.re - (-0.01 * 2.0 * std::f64::consts::PI).exp()).abs() < 1e-8);
//! assert!(fl.multipliers[0].re < 0.0 && fl.multipliers[0].im.abs() < 1e-9);
//! // The resolved frequency is Ω/2 = 0.5 rad/s, i.e. 1/(4π) Hz.
//! assert!((fl.modes[0].frequency_hz - 0.25 / std::f64::consts::PI).abs() < 1e-9);
//! ```

/// The `faer` this crate's public API uses (`Mat<f64>`, `c64`), re-exported so
/// that callers build matrices of the same version without a direct dependency.
pub use faer;

mod analysis;
mod dft;
mod monodromy;
#[cfg(test)]
mod tests;

pub use analysis::{
    FloquetAnalysis, FloquetMode, FloquetParams, Verdict, floquet_analysis, multiplier_distance,
};
pub use monodromy::{
    ContinuousMonodromy, MonodromyParams, PeriodicLinearSystem, discretize_periodic,
    monodromy_continuous, monodromy_discrete, transition_continuous, transition_matrices,
};

/// Errors of the Floquet analysis: bad input matrices or numerical trouble.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// No `A_k` given.
    #[error("empty sequence of state matrices: a period needs at least one A_k")]
    EmptySequence,
    /// An `A_k` is not square of the common size.
    #[error("A_{index} is {rows}x{cols}, expected {expected}x{expected}")]
    ShapeMismatch {
        /// Azimuth step `k`.
        index: usize,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
        /// The size of `A_0`.
        expected: usize,
    },
    /// An `A_k` has a NaN or infinite entry.
    #[error("A_{index} has a non-finite entry at ({row}, {col})")]
    NonFiniteEntry {
        /// Azimuth step `k`.
        index: usize,
        /// Row.
        row: usize,
        /// Column.
        col: usize,
    },
    /// Parameters not usable (a step count of zero, a non-positive period ...).
    #[error("invalid parameters: {0}")]
    InvalidParams(String),
    /// The fundamental matrix became non-finite.
    #[error("fundamental matrix non-finite at t = {t_end}: entry ({row}, {col})")]
    NonFiniteTransition {
        /// End of the integrated interval.
        t_end: f64,
        /// Row of the first bad entry.
        row: usize,
        /// Column of the first bad entry.
        col: usize,
    },
    /// Step halving did not reach the tolerance.
    #[error(
        "monodromy not converged: error estimate {error_estimate:e} > tolerance {tolerance:e} \
         with {n_steps} RK4 steps per period"
    )]
    MonodromyNotConverged {
        /// Steps per period of the last integration.
        n_steps: usize,
        /// Its Richardson error estimate.
        error_estimate: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The eigendecomposition of the monodromy failed.
    #[error("eigendecomposition of the monodromy failed: {reason}")]
    EigenFailed {
        /// faer's reason.
        reason: String,
    },
    /// A multiplier is zero (a singular `A_k`): its exponent `ln μ / T` does not exist.
    #[error(
        "Floquet multiplier {index} is zero (|mu| = {modulus:e}): some A_k is singular, \
         the exponent ln(mu)/T does not exist"
    )]
    ZeroMultiplier {
        /// Index of the multiplier (eigenvalue order of the decomposition).
        index: usize,
        /// Its modulus.
        modulus: f64,
    },
}
