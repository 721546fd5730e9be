//! The crate's typed errors: bad polar files, invalid rotor descriptions, numerical trouble.

use std::path::PathBuf;

/// Everything that can go wrong in `rotorsid-aero` without being a programming error.
///
/// Errors that come from a file carry the file (or the label the caller gave the
/// text, e.g. the embedded file name) and the 1-based line.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    ///
    /// The operating-system error is part of the message, so it is not also
    /// chained as a `source` (an `anyhow` chain would repeat it).
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        error: std::io::Error,
    },
    /// A value could not be parsed as a number (or an integer where one is needed).
    #[error("{source_name}:{line}: field `{field}`: cannot parse {text:?} as a number")]
    Parse {
        /// File name or label of the text.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// Column or key being read.
        field: String,
        /// The offending text.
        text: String,
    },
    /// A required column (CSV header or data row) is missing.
    #[error("{source_name}:{line}: missing column `{column}`")]
    MissingColumn {
        /// File name or label of the text.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// The column that is missing.
        column: String,
    },
    /// A required key of an AeroDyn file (e.g. `NumAlf`) was not found.
    #[error("{source_name}: key `{key}` not found")]
    MissingKey {
        /// File name or label of the text.
        source_name: String,
        /// The key.
        key: String,
    },
    /// The table ends before the announced number of rows.
    #[error("{source_name}:{line}: table ends after {found} of {expected} rows")]
    Truncated {
        /// File name or label of the text.
        source_name: String,
        /// 1-based line where the text ended.
        line: usize,
        /// Rows announced (`NumAlf`).
        expected: usize,
        /// Rows found.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("{source_name}:{line}: column `{column}` is not finite ({value})")]
    NonFinite {
        /// File name or label of the text.
        source_name: String,
        /// 1-based line (row index + 1 for tables built in code).
        line: usize,
        /// The column.
        column: String,
        /// The value.
        value: f64,
    },
    /// Angles of attack are not strictly increasing.
    #[error(
        "{source_name}:{line}: angle of attack {alpha_deg} deg does not increase (previous {previous_deg} deg)"
    )]
    NotIncreasing {
        /// File name or label of the text.
        source_name: String,
        /// 1-based line of the offending row.
        line: usize,
        /// Its angle [deg].
        alpha_deg: f64,
        /// The previous angle [deg].
        previous_deg: f64,
    },
    /// A table has fewer than two rows.
    #[error("{source_name}: table has {n_rows} rows, needs at least 2")]
    TooFewRows {
        /// File name or label of the text.
        source_name: String,
        /// Rows found.
        n_rows: usize,
    },
    /// The table does not cover the range a rotor model needs (−180°…180°);
    /// extend it first (e.g. with [`crate::viterna_extend`]).
    #[error(
        "polar `{name}`: covers {alpha_min_deg}..{alpha_max_deg} deg, needs {needed_min_deg}..{needed_max_deg} deg (extend it, e.g. Viterna)"
    )]
    RangeNotCovered {
        /// Polar name.
        name: String,
        /// First angle of the table [deg].
        alpha_min_deg: f64,
        /// Last angle of the table [deg].
        alpha_max_deg: f64,
        /// Needed lower bound [deg].
        needed_min_deg: f64,
        /// Needed upper bound [deg].
        needed_max_deg: f64,
    },
    /// The Viterna extension cannot start from this table end.
    #[error("polar `{name}`: cannot Viterna-extend from alpha = {alpha_deg} deg: {reason}")]
    CannotExtend {
        /// Polar name.
        name: String,
        /// The table end used as stall point [deg].
        alpha_deg: f64,
        /// Why.
        reason: String,
    },
    /// A rotor description is invalid.
    #[error("invalid rotor: {what} = {value}: {reason}")]
    InvalidRotor {
        /// The offending field (e.g. `tip_radius`).
        what: String,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: String,
    },
    /// A section of a rotor description is invalid.
    #[error("invalid rotor: section {section}: {what} = {value}: {reason}")]
    InvalidSection {
        /// 0-based section index.
        section: usize,
        /// The offending field.
        what: String,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: String,
    },
    /// Solver parameters are unusable.
    #[error("invalid parameters: {0}")]
    InvalidParams(String),
    /// The uniform-induction momentum balance C_T(a) = 4a(1−a) (Buhl) found no root.
    #[error(
        "uniform induction did not converge after {iterations} iterations: best a = {a}, residual C_T,blade - C_T,momentum = {residual}"
    )]
    UniformNotConverged {
        /// Best axial induction found.
        a: f64,
        /// Thrust-coefficient residual at that a.
        residual: f64,
        /// Iterations spent.
        iterations: usize,
    },
}
