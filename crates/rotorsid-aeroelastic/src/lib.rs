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
//! * [`structure`]: distributed structural tables, ElastoDyn/BeamDyn readers, mass integrals;
//! * [`nm80`]: the NM80-class derivation from the NREL 5-MW blade (docs/nm80-blade.md);
//! * [`blade`]: [`blade::Blade`] (structure + rigid rotor + schedule), the
//!   built-in `nm80` and `nrel5mw` blades, the schedule rule, strip-centre sections;
//! * [`file`]: the blade TOML file (docs/blade-file.md) with located errors;
//! * [`system`]: [`system::AeroelasticModel`] and the RK4 [`system::AeroelasticSystem`];
//! * [`steady`], [`linear`], [`experiment`];
//! * [`flaplag`]: the periodic rigid flap–lag rotor of the reference study's section 5;
//! * [`rigid_rotor`]: the same physics through the general crates (multibody + aero).
//!
//! # Example: steady state and exact modes of the NM80-class blade at 7 m/s
//!
//! ```
//! use rotorsid_aeroelastic::{blade, linear, steady, system::*};
//!
//! let b = blade::nm80().unwrap();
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
//! * `toml` (with `serde`): the blade file, with spans for line numbers;
//! * `serde_json`: record metadata; `serde`: serialisable results;
//! * `thiserror`: the typed [`Error`].

pub mod blade;
pub mod excitation;
pub mod experiment;
pub mod file;
pub mod flaplag;
pub mod linear;
pub mod nm80;
pub mod rigid_rotor;
pub mod steady;
pub mod structure;
pub mod study;
pub mod system;

/// Errors of blade descriptions, files and calibrations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A malformed line in a text file.
    #[error("{file}:{line}: field `{field}`: {rule}")]
    Parse {
        /// The file.
        file: String,
        /// 1-based line number.
        line: usize,
        /// The field or column concerned.
        field: String,
        /// The rule broken.
        rule: String,
    },
    /// A structural table breaks a physical rule.
    #[error("{source_name}: station {station}: field `{field}`: {rule}")]
    Structure {
        /// Where the table came from.
        source_name: String,
        /// 0-based station index.
        station: usize,
        /// The field concerned.
        field: &'static str,
        /// The rule broken.
        rule: String,
    },
    /// The aerodynamic model rejected a description or failed.
    #[error("aerodynamics: {0}")]
    Aero(String),
    /// The structural (multibody) model rejected a description or failed.
    #[error("structure: {0}")]
    Multibody(rotorsid_multibody::Error),
    /// Structure and aerodynamics do not describe the same blade.
    #[error("blade `{blade}`: {why}")]
    Mismatch {
        /// The blade.
        blade: String,
        /// What does not match.
        why: String,
    },
    /// The operating point is not supported.
    #[error("operating point: {0}")]
    Operating(String),
    /// The schedule could not give an operating point.
    #[error("schedule at {wind_speed} m/s: {why}")]
    Schedule {
        /// Wind speed [m/s].
        wind_speed: f64,
        /// Why.
        why: String,
    },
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
    /// The eigen-solver failed.
    #[error("eigen-decomposition: {0}")]
    Eigen(String),
    /// The time simulation failed (blow-up).
    #[error("simulation: {0}")]
    Simulation(String),
    /// A calibration could not meet its target.
    #[error("calibration of the {what} failed: {why}")]
    Calibration {
        /// What was being calibrated.
        what: String,
        /// Why it failed.
        why: String,
    },
}
