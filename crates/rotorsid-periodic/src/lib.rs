//! `rotorsid-periodic`: rigid periodic rotors — the reference study's
//! flap–lag equations and the multibody rigid rotor on one periodic kernel.
//!
//! # The one concept
//! A rigid blade on a flap and a lag hinge whose equations have coefficients
//! periodic in the azimuth (gravity, yaw, shear, cross-flow),
//!
//! ẋ = f(t, x),  f(t + T, x) = f(t, x),  x = [β, ζ, β̇, ζ̇],
//!
//! and what is asked of it: the periodic steady state (settling or shooting,
//! Newton on the period map `P(x0) = x0`), the exact monodromy `Φ(T)` of the
//! variational equations `Ψ̇ = J(t, x) Ψ` (converged by step halving), and the
//! reference study's perturbation experiment, identified with one `A_k` per
//! azimuth step and analysed by Floquet theory. That is written once, in
//! [`kernel`]; a model supplies only its equations through the
//! [`PeriodicRotor`] trait. The state order `[β, ζ, β̇, ζ̇]` (rates in the
//! model's own time) and its names [`STATE_NAMES`] are defined once, in
//! [`kernel`].
//!
//! # Modules
//! * [`kernel`]: [`PeriodicRotor`], [`PeriodicSystem`], [`rk4_revolution`],
//!   [`period_map_with_jacobian`], [`settle_periodic`], [`shooting`],
//!   [`exact_monodromy`], [`perturbation_record`], [`unit_perturbations`],
//!   [`identify_rotor`];
//! * [`flaplag`]: the reference flap–lag equations (Eggleston & Stoddard
//!   1987; reference study §5) in the azimuth ψ, with an analytic Jacobian
//!   and the reference study's finite-difference scheme;
//! * [`rigid_rotor`]: the same blade built with `rotorsid-multibody` and
//!   loaded by `rotorsid-aero` in time t [s], Jacobian by central differences,
//!   and the map to the reference equations' parameters.
//!
//! # Example: the reference rotor's exact Floquet multipliers
//!
//! ```
//! use rotorsid_periodic::{PeriodicRotor, exact_monodromy, flaplag::FlapLagParams};
//!
//! let p = FlapLagParams::typical();
//! let exact = exact_monodromy(&p, 200, 1e-10, 6).unwrap();
//! assert!(exact.periodic.residual <= FlapLagParams::SHOOTING_TOLERANCE);
//! let mu = exact.multipliers().unwrap();
//! // Stable: every multiplier inside the unit circle; the lag pair, lightly
//! // damped, is the largest (|μ| = e^{−π C_ζ}).
//! assert!(mu[0].norm() < 1.0 && mu[0].norm() > 0.9);
//! ```
//!
//! # External crates
//! * `nalgebra`: the multibody crate's small vectors and rotations (section frames);
//! * `serde`: serialisable parameters and results; `thiserror`: the typed [`Error`].

pub mod flaplag;
pub mod kernel;
pub mod rigid_rotor;

pub use kernel::{
    ExactMonodromy, ExperimentParams, FLOQUET_PARAMS, PeriodicIdentification, PeriodicRotor,
    PeriodicState, PeriodicSystem, STATE_NAMES, TimeAxis, exact_monodromy, identify_rotor,
    jacobian, period_map_with_jacobian, perturbation_record, rk4_revolution, settle_periodic,
    shooting, unit_perturbations,
};

/// Errors of the periodic rotors: their descriptions, the periodic steady
/// state, the monodromy and the identification.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter out of range.
    #[error("{model} parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The model (`flap-lag`, `rigid rotor`).
        model: &'static str,
        /// Field name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// A `--param` name of the reference equations that does not exist.
    #[error(
        "unknown flap-lag parameter '{0}' (known: gamma, K, K2, B, K1, V0, U0, q, q_prime, \
         theta_p, lambda, A4, cd_over_a, zeta_s)"
    )]
    UnknownParameter(String),
    /// The blade's catalogue or frequency oracle failed.
    #[error(transparent)]
    Blade(#[from] rotorsid_aeroelastic::Error),
    /// The blade data (structure table, sections) were rejected.
    #[error(transparent)]
    BladeData(#[from] rotorsid_blade::Error),
    /// The multibody model rejected the structure.
    #[error("structure: {0}")]
    Multibody(rotorsid_multibody::Error),
    /// The aerodynamic model or the steady BEM failed.
    #[error("aerodynamics: {0}")]
    Aero(rotorsid_aero::Error),
    /// Integration until periodic did not reach the tolerance.
    #[error(
        "no periodic steady state after {revolutions} revolutions: one-revolution change \
         {change:e} > tolerance {tolerance:e}"
    )]
    NotPeriodic {
        /// Revolutions integrated.
        revolutions: usize,
        /// Last scaled one-revolution change.
        change: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// Newton on the period map did not converge.
    #[error("shooting did not converge in {iterations} iterations: residual {residual:e}")]
    ShootingFailed {
        /// Iterations made.
        iterations: usize,
        /// Last scaled residual max |P(x0) − x0|.
        residual: f64,
    },
    /// The state became non-finite (an unstable rotor or bad parameters).
    #[error("the state became non-finite at {variable} = {at} {unit}")]
    BlowUp {
        /// The independent variable (`ψ`, `t`).
        variable: &'static str,
        /// Its unit (`rad`, `s`).
        unit: &'static str,
        /// Where it was reached.
        at: f64,
    },
    /// The exact monodromy did not converge by step halving.
    #[error(
        "exact monodromy not converged: error estimate {error_estimate:e} > {tolerance:e} with \
         {steps_per_revolution} steps per revolution"
    )]
    MonodromyNotConverged {
        /// Steps per revolution of the last integration.
        steps_per_revolution: usize,
        /// Its error estimate.
        error_estimate: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// Identification failed.
    #[error(transparent)]
    Identification(#[from] rotorsid_ident::PeriodicError),
    /// Floquet analysis failed.
    #[error(transparent)]
    Floquet(#[from] rotorsid_floquet::Error),
}
