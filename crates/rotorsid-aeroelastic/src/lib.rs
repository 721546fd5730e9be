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
//! The coupled `[q, p, a]` system, steady state, free-decay experiments and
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

pub mod flaplag;
pub mod nm80;
pub mod structure;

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
    /// A calibration could not meet its target.
    #[error("calibration of the {what} failed: {why}")]
    Calibration {
        /// What was being calibrated.
        what: String,
        /// Why it failed.
        why: String,
    },
}
