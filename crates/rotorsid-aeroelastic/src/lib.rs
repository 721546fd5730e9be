//! `rotorsid-aeroelastic`: the coupled aero-elastic blade — the only crate
//! that knows both the structure (`rotorsid-multibody`) and the aerodynamics
//! (`rotorsid-aero`).
//!
//! # The one concept
//! A super-element blade on a hub turning at constant Ω, loaded at strip-centre
//! sections by BEM aerodynamics whose section velocities come from the
//! multibody kinematics:
//!
//! M(q) q̈ = −K q − c(q, q̇) + Q_aero(q, q̇, a, a′),   τ ȧ = a_qs(q, q̇, a) − a (dynamic inflow),
//!
//! one flat state `x = [q, q̇, w]` ([`system`]). Around it: the steady state
//! in the rotating frame with consistent induction (Newton, [`steady`]), the
//! exact linearization and its labelled modes ([`linear`]), and the reference
//! study's free-decay experiment recorded as a capture record ([`experiment`]).
//!
//! # Modules
//! The blade data it couples (structure tables, the `Blade` type, the blade
//! file) are in `rotorsid-blade`.
//! * [`system`]: [`system::AeroelasticModel`] and the RK4 [`system::AeroelasticSystem`];
//! * [`steady`], [`linear`], [`experiment`], [`study`];
//! * [`catalogue`]: the built-in `nm80` and `nrel5mw` blades and the
//!   NM80-class derivation with its frequency oracle (docs/nm80-blade.md).
//!
//! The periodic rigid rotors (the reference study's flap–lag equations and
//! the rigid blade built from multibody + aero) live in `rotorsid-periodic`.
//!
//! # Example: steady state and exact modes of the NM80-class blade at 7 m/s
//!
//! ```
//! use rotorsid_aero::Wake;
//! use rotorsid_aeroelastic::{catalogue, linear, steady, system::*};
//!
//! let b = catalogue::nm80().unwrap();
//! let s = b.schedule.at(&b.aero, 7.0).unwrap();
//! let op = rotorsid_aero::OperatingPoint::axial(7.0, s.point.rotor_speed, s.point.pitch);
//! let model = AeroelasticModel::new(&b, op, CouplingParams::reference(Wake::Frozen),
//!     StructureParams::REFERENCE).unwrap();
//! let st = steady::steady_state(&model, &steady::SteadyParams::TIGHT).unwrap();
//! assert!(st.force_residual < 1e-6);
//! let lin = linear::linearize(&model, &st).unwrap();
//! assert_eq!(lin.modes[0].label, "1st flap");
//! assert!(lin.modes[0].damping_ratio > 0.2); // strong aerodynamic flap damping
//! assert_eq!(lin.modes[1].label, "1st lag");
//! ```
//!
//! # External crates
//! * `nalgebra`: the multibody crate's small vectors and rotations (section frames);
//! * `serde_json`: record metadata; `serde`: serialisable results;
//! * `rayon`: the study's wind speeds in parallel;
//! * `thiserror`: the typed [`Error`], which keeps the lower crates' errors
//!   as its sources (an identification error stays an identification error).

pub mod catalogue;
pub mod damping;
pub mod excitation;
pub mod experiment;
pub mod linear;
pub mod steady;
pub mod study;
pub mod system;

/// Errors of the coupled system, its experiments and the catalogue. The
/// lower crates' errors are kept whole, each in its own variant.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A blade description, file or schedule (`rotorsid-blade`).
    #[error(transparent)]
    Blade(#[from] rotorsid_blade::Error),
    /// The aerodynamic model rejected a description or failed (`rotorsid-aero`).
    #[error(transparent)]
    Aero(#[from] rotorsid_aero::Error),
    /// The structural (multibody) model rejected a description or failed.
    #[error(transparent)]
    Multibody(#[from] rotorsid_multibody::Error),
    /// The eigen-solver of the exact linearization failed.
    #[error(transparent)]
    Eigen(#[from] rotorsid_multibody::EigenError),
    /// The time simulation failed (blow-up; `rotorsid-integrate`).
    #[error(transparent)]
    Simulation(#[from] rotorsid_integrate::Error),
    /// A record could not be made or stacked (`rotorsid-capture`).
    #[error(transparent)]
    Capture(#[from] rotorsid_capture::Error),
    /// The identification at one operating point failed (`rotorsid-ident`:
    /// e.g. a near-singular data matrix, with the channels involved).
    #[error("identification at {wind_speed} m/s")]
    Identification {
        /// Wind speed [m/s].
        wind_speed: f64,
        /// The identification error.
        #[source]
        source: rotorsid_ident::Error,
    },
    /// The modal analysis of the exact linearization over the whole state
    /// failed (the mode-shape excitation needs its eigenvectors).
    #[error("modes of the exact linearization at {wind_speed} m/s")]
    ExactModes {
        /// Wind speed [m/s].
        wind_speed: f64,
        /// The modal-analysis error.
        #[source]
        source: rotorsid_ident::Error,
    },
    /// The study's thread pool could not be built.
    #[error(transparent)]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
    /// The knobs of a free-decay experiment are inconsistent.
    #[error(
        "free decay: dt {dt} s, duration {duration} s, sample rate {sample_rate} Hz: need dt, \
         duration > 0 and a whole number of steps per sample"
    )]
    InvalidDecay {
        /// RK4 step [s].
        dt: f64,
        /// Simulated time [s].
        duration: f64,
        /// Sampling rate [Hz].
        sample_rate: f64,
    },
    /// The operating point is not supported.
    #[error("operating point: {0}")]
    Operating(String),
    /// The steady-state Newton iteration did not converge.
    #[error(
        "steady state at {wind_speed} m/s did not converge after {iterations} iterations \
         (force residual {force_residual:e} N m, induction residual {induction_residual:e}): {why}"
    )]
    SteadyNotConverged {
        /// Wind speed [m/s].
        wind_speed: f64,
        /// Iterations done.
        iterations: usize,
        /// Max-norm generalized-force residual [N m].
        force_residual: f64,
        /// Max-norm induction residual [-].
        induction_residual: f64,
        /// Why it stopped.
        why: String,
    },
    /// A calibration could not meet its target.
    #[error("calibration of the {what} failed: {why}")]
    Calibration {
        /// What was being calibrated.
        what: String,
        /// Why it failed.
        why: String,
    },
}
