//! `rotorsid-aeroelastic`: the coupled aero-elastic blade — the only crate
//! that knows both the structure (`rotorsid-multibody`) and the aerodynamics
//! (`rotorsid-aero`).
//!
//! Built so far:
//! * [`structure`]: distributed structural properties along the span, the
//!   OpenFAST readers (ElastoDyn and BeamDyn blade files) and mass integrals;
//! * [`nm80`]: the derivation of the NM80-class blade's distributions from the
//!   NREL 5-MW blade, calibrated to the NM80's public facts.
//!
//! The coupled `[q, q̇, a]` system, steady state, free-decay experiments and
//! exact linearization follow with their issue.
//!
//! # Example
//!
//! The NREL 5-MW blade from its OpenFAST files has the published mass:
//!
//! ```
//! use rotorsid_aeroelastic::structure::{read_beamdyn_blade, read_elastodyn_blade, table_from_openfast};
//!
//! let ed = read_elastodyn_blade(
//!     include_str!("../../../data/nrel5mw/NRELOffshrBsline5MW_Blade.dat"), "Blade.dat").unwrap();
//! let bd = read_beamdyn_blade(
//!     include_str!("../../../data/nrel5mw/NRELOffshrBsline5MW_BeamDyn_Blade.dat"), "BeamDyn.dat").unwrap();
//! // 17,740 kg published (ElastoDyn's node integration); see `table_from_openfast`.
//! let blade = table_from_openfast(&ed, &bd, 61.5, 17_740.0 / 16_845.0 / 1.04536, "NREL 5-MW").unwrap();
//! let mass = blade.mass_integrals().mass_kg;
//! assert!((mass - 17_740.0).abs() < 2.0);
//! ```

pub mod blade;
pub mod experiment;
pub mod file;
pub mod flaplag;
pub mod linear;
pub mod nm80;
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
