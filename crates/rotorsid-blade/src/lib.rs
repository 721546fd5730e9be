//! `rotorsid-blade`: blade data — what a blade *is*, before anything couples
//! it to a structure solver or runs it.
//!
//! # The one concept
//! A [`Blade`] is a distributed structural table along the span
//! ([`StructuralTable`], span 0 at the rotor's hub radius), the rigid
//! aerodynamic rotor it belongs to (`rotorsid_aero::Model`: sections,
//! polars, hub and tip radius, cone) and its operating schedule
//! ([`Schedule`]: wind speed → rotor speed and pitch). Everything here is
//! data and its validation; no equations of motion (those are in
//! `rotorsid-multibody` and `rotorsid-aeroelastic`).
//!
//! # Modules
//! * [`structure`]: distributed structural tables, the OpenFAST ElastoDyn
//!   and BeamDyn blade readers, mass integrals, the structure CSV;
//! * [`blade`]: [`Blade`], [`Schedule`] (the variable-speed rule or a table),
//!   the strip-centre resampling of the sections ([`strip_centre_model`]);
//! * [`file`]: the blade TOML file (`docs/blade-file.md`) and its sections
//!   CSV, with errors naming file, line and field.
//!
//! The built-in blades (`nm80`, `nrel5mw`) and the NM80-class derivation,
//! which needs a frequency oracle from the structural model, live above this
//! crate, in `rotorsid_aeroelastic::catalogue`.
//!
//! # Example: a structural table from its CSV, its mass integrals
//!
//! ```
//! use rotorsid_blade::{STRUCTURE_CSV_HEADER, parse_structure_csv};
//!
//! let text = format!(
//!     "{STRUCTURE_CSV_HEADER}\r\n0,100,1e9,2e9,1e8,1,2\r\n10,100,1e9,2e9,1e8,1,2\r\n"
//! );
//! let table = parse_structure_csv(&text, "uniform.csv").unwrap();
//! let m = table.mass_integrals();
//! assert!((m.mass_kg - 1000.0).abs() < 1e-9); // 100 kg/m over 10 m
//! assert!((m.first_moment_kg_m - 5000.0).abs() < 1e-9); // ∫ μ s ds = μ L²/2
//!
//! let bad = parse_structure_csv(&format!("{STRUCTURE_CSV_HEADER}\n0,x,1,1,1,1,1\n"), "bad.csv");
//! assert_eq!(
//!     bad.unwrap_err().to_string(),
//!     "bad.csv:2: field `mass_per_length_kg_m`: `x` is not a finite number"
//! );
//! ```
//!
//! # External crates
//! * `toml` (with `serde`): the blade file, with spans for line numbers;
//! * `csv`: the structure and sections CSV (quoted fields, CRLF line ends),
//!   the workspace's one delimited-text reader, well kept (BurntSushi);
//! * `thiserror`: the typed [`Error`].

pub mod blade;
mod delimited;
pub mod file;
pub mod structure;

pub use blade::{Blade, Schedule, SchedulePoint, ScheduledPoint, strip_centre_model};
pub use file::{
    RowAirfoil, SECTIONS_CSV_COLUMNS, SectionRow, parse_blade, parse_sections_csv, read_blade_file,
};
pub use structure::{
    ElastoDynBlade, MassIntegrals, STRUCTURE_CSV_HEADER, Station, StructuralTable,
    parse_structure_csv, read_beamdyn_blade, read_elastodyn_blade, read_structure_csv,
    structure_csv, table_from_openfast,
};

/// Errors of blade descriptions and files.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A malformed line in a text file (`field` empty: the file's syntax,
    /// not one field).
    #[error("{file}:{line}: {}{rule}", field_prefix(field))]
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
    /// The aerodynamic model rejected a description.
    #[error(transparent)]
    Aero(#[from] rotorsid_aero::Error),
    /// Structure and aerodynamics do not describe the same blade.
    #[error("blade `{blade}`: {why}")]
    Mismatch {
        /// The blade.
        blade: String,
        /// What does not match.
        why: String,
    },
    /// The schedule could not give an operating point.
    #[error("schedule at {wind_speed} m/s: {why}")]
    Schedule {
        /// Wind speed [m/s].
        wind_speed: f64,
        /// Why.
        why: String,
    },
    /// The schedule's steady BEM evaluation of the rigid rotor failed.
    #[error("schedule at {wind_speed} m/s: BEM failed")]
    ScheduleBem {
        /// Wind speed [m/s].
        wind_speed: f64,
        /// The aerodynamic error.
        #[source]
        source: rotorsid_aero::Error,
    },
}

/// `field `NAME`: ` before a rule, nothing for a syntax error (no field).
fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("field `{field}`: ")
    }
}
