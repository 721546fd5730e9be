//! The typed errors of `rotorsid-capture`, each naming where the trouble is.

use std::fmt;
use std::path::PathBuf;

/// Where a piece of input came from: a file, a line and a column.
///
/// `line` and `column` are 1-based; `column` is the 1-based CSV field number
/// (the `time` column is column 1). `file` is `None` for in-memory input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file, if the input came from one.
    pub file: Option<PathBuf>,
    /// 1-based line number.
    pub line: usize,
    /// 1-based column (CSV field number); 0 when the whole line is meant.
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(p) => write!(f, "{}:", p.display())?,
            None => write!(f, "<input>:")?,
        }
        write!(f, "{}", self.line)?;
        if self.column > 0 {
            write!(f, ":{}", self.column)?;
        }
        Ok(())
    }
}

fn file_str(file: &Option<PathBuf>) -> String {
    match file {
        Some(p) => p.display().to_string(),
        None => "<input>".to_string(),
    }
}

/// Everything that can be wrong with a record or its files.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or writing a file failed.
    ///
    /// The message already contains the operating-system error, so it is
    /// not also chained as a `source` (an `anyhow` chain would repeat it).
    #[error("{}: {error}", .file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating-system error.
        error: std::io::Error,
    },
    /// Reading parameters that cannot be used (e.g. a negative time tolerance).
    #[error("invalid parameters: {reason}")]
    InvalidParams {
        /// Why.
        reason: String,
    },
    /// The file has no header line at all.
    #[error("{}:1: empty file (expected a header `time,<name> [unit],...`)", file_str(.file))]
    EmptyFile {
        /// The file.
        file: Option<PathBuf>,
    },
    /// A header without any data row.
    #[error("{}:2: no samples after the header", file_str(.file))]
    NoSamples {
        /// The file.
        file: Option<PathBuf>,
    },
    /// Bytes that are not UTF-8.
    #[error("{at}: not valid UTF-8 text")]
    NotUtf8 {
        /// Where.
        at: Location,
    },
    /// The first header field is not `time` (optionally `time [s]`).
    #[error("{at}: first column must be `time`, found `{found}`")]
    MissingTime {
        /// Where.
        at: Location,
        /// What was found instead.
        found: String,
    },
    /// The header has no channel after `time`.
    #[error("{at}: no channels after `time` in the header")]
    NoChannels {
        /// Where.
        at: Location,
    },
    /// A channel name is empty.
    #[error("{at}: empty channel name")]
    EmptyChannelName {
        /// Where.
        at: Location,
    },
    /// A channel name appears twice.
    #[error("{at}: duplicated channel name `{name}` (first in column {first_column})")]
    DuplicateChannel {
        /// Where the second occurrence is.
        at: Location,
        /// The name.
        name: String,
        /// 1-based column of the first occurrence.
        first_column: usize,
    },
    /// A header field `name [unit` with an unclosed or misplaced bracket.
    #[error("{at}: malformed unit in `{field}` (expected `name [unit]`)")]
    BadUnit {
        /// Where.
        at: Location,
        /// The header field.
        field: String,
    },
    /// A data row with the wrong number of fields.
    #[error("{at}: expected {expected} fields, found {found}")]
    Ragged {
        /// Where (the column of the first missing or extra field).
        at: Location,
        /// Number of fields in the header.
        expected: usize,
        /// Number of fields in this row.
        found: usize,
    },
    /// A field that is not a number.
    #[error("{at}: not a number: `{text}`")]
    NotNumeric {
        /// Where.
        at: Location,
        /// The field text.
        text: String,
    },
    /// A NaN or infinite value.
    #[error("{at}: non-finite value `{text}`")]
    NonFinite {
        /// Where.
        at: Location,
        /// The field text.
        text: String,
    },
    /// The time step differs from the first one beyond the tolerance.
    #[error(
        "{at}: non-uniform time step: {found} s after a first step of {expected} s (relative tolerance {tolerance})"
    )]
    NonUniformTime {
        /// Where (the time column of the offending row).
        at: Location,
        /// The first time step [s].
        expected: f64,
        /// This row's time step [s].
        found: f64,
        /// The relative tolerance used.
        tolerance: f64,
    },
    /// A time off the uniform grid `t_0 + k dt` of another tool's file by
    /// more than the tolerance plus the file's time precision.
    #[error(
        "{at}: time {found} s is off the uniform grid (expected {expected} s within {allowed} s)"
    )]
    OffGridTime {
        /// Where (the time column of the offending row).
        at: Location,
        /// The grid time `t_0 + k dt` [s].
        expected: f64,
        /// The time in the file [s].
        found: f64,
        /// The largest accepted deviation [s].
        allowed: f64,
    },
    /// The second time is not after the first.
    #[error("{at}: time {found} s does not increase from {previous} s")]
    NonIncreasingTime {
        /// Where (the time column of the second row).
        at: Location,
        /// The first time [s].
        previous: f64,
        /// The second time [s].
        found: f64,
    },
    /// A binary file that is not of its format, or ends early.
    #[error("{}: byte {offset}: {reason}", file_str(.file))]
    Binary {
        /// The file.
        file: Option<PathBuf>,
        /// 0-based byte offset of the offending field.
        offset: usize,
        /// What is wrong.
        reason: String,
    },
    /// A header (OpenFAST, HAWC2 `.sel`) that is not of its format.
    #[error("{at}: {reason}")]
    BadHeader {
        /// Where.
        at: Location,
        /// What is wrong.
        reason: String,
    },
    /// A requested channel that the record does not have.
    #[error("{}:1: no channel `{name}` (channels: {})", file_str(.file), .available.join(", "))]
    UnknownChannel {
        /// The file the record came from, if any.
        file: Option<PathBuf>,
        /// The requested name.
        name: String,
        /// The channels there are.
        available: Vec<String>,
    },
    /// The JSON metadata file beside the CSV is malformed.
    #[error("{}:{line}:{column}: bad metadata: {message}", .file.display())]
    Metadata {
        /// The JSON file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde_json said.
        message: String,
    },
    /// A record that cannot be built (wrong shape, bad sample interval, ...).
    #[error("invalid record{}: {reason}", .file.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default())]
    InvalidRecord {
        /// The file the record came from, if any.
        file: Option<PathBuf>,
        /// Why.
        reason: String,
    },
    /// Two records that must match (subtraction, stacking) do not.
    #[error("records do not match: {reason}")]
    Mismatch {
        /// Why.
        reason: String,
    },
}

impl Error {
    /// The location in a file this error points at, when there is one.
    pub fn location(&self) -> Option<&Location> {
        match self {
            Error::NotUtf8 { at }
            | Error::MissingTime { at, .. }
            | Error::NoChannels { at }
            | Error::EmptyChannelName { at }
            | Error::DuplicateChannel { at, .. }
            | Error::BadUnit { at, .. }
            | Error::Ragged { at, .. }
            | Error::NotNumeric { at, .. }
            | Error::NonFinite { at, .. }
            | Error::NonUniformTime { at, .. }
            | Error::OffGridTime { at, .. }
            | Error::BadHeader { at, .. }
            | Error::NonIncreasingTime { at, .. } => Some(at),
            _ => None,
        }
    }
}
