//! CSV reading and writing (`time,<name> [unit],...`) with a JSON sidecar.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::delimited::{Dialect, parse_table};
use crate::{Channel, Error, Metadata, Record};

/// Knobs of CSV reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvParams {
    /// Largest accepted relative deviation of a time step from the first
    /// step, `|Δt_k − Δt_1| ≤ tol · Δt_1`. Files written by rotorsid carry
    /// full precision; files with times printed to few digits may need a
    /// larger value.
    pub time_tolerance: f64,
}

impl CsvParams {
    /// An error unless the tolerance is finite and non-negative.
    pub(crate) fn check(&self) -> Result<(), Error> {
        if self.time_tolerance.is_finite() && self.time_tolerance >= 0.0 {
            Ok(())
        } else {
            Err(Error::InvalidParams {
                reason: format!(
                    "time_tolerance = {} must be finite and >= 0",
                    self.time_tolerance
                ),
            })
        }
    }
}

impl Default for CsvParams {
    /// `time_tolerance = 1e-3` (a time printed to 4 significant digits of
    /// the step would still pass).
    fn default() -> Self {
        CsvParams {
            time_tolerance: 1e-3,
        }
    }
}

/// The JSON sidecar written beside a CSV file (`run.csv` → `run.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sidecar {
    /// Channels with units.
    pub channels: Vec<Channel>,
    /// Sample interval [s].
    pub dt: f64,
    /// Time of the first sample [s].
    pub t0: f64,
    /// Number of samples.
    pub n_samples: usize,
    /// Free-form metadata.
    #[serde(default)]
    pub metadata: Metadata,
}

/// The sidecar path of a CSV file: the same path with extension `json`.
pub fn sidecar_path(csv_path: &Path) -> PathBuf {
    csv_path.with_extension("json")
}

/// Read a record from a CSV file, and its metadata from the JSON sidecar
/// beside it when that exists.
pub fn read_csv(path: &Path, params: &CsvParams) -> Result<Record, Error> {
    let bytes = std::fs::read(path).map_err(|error| Error::Io {
        file: path.to_path_buf(),
        error,
    })?;
    let side = sidecar_path(path);
    let sidecar = if side != path && side.is_file() {
        let text = std::fs::read(&side).map_err(|error| Error::Io {
            file: side.clone(),
            error,
        })?;
        let sc: Sidecar = serde_json::from_slice(&text).map_err(|e| Error::Metadata {
            file: side.clone(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        Some(sc)
    } else {
        None
    };
    let mut record = parse_table(
        &bytes,
        Some(path),
        params,
        Dialect::ROTORSID,
        sidecar.as_ref().map(|s| s.dt),
    )?;
    if let Some(sc) = sidecar {
        record.metadata = sc.metadata;
    }
    Ok(record)
}

/// Parse CSV bytes into a record; `file` is only used in error messages.
///
/// Fields may be quoted (`"q1 [rad]"`, `"a ""b"""`); lines end in `\n` or
/// `\r\n`. Never panics, whatever the bytes.
pub fn parse_csv(bytes: &[u8], file: Option<&Path>, params: &CsvParams) -> Result<Record, Error> {
    parse_table(bytes, file, params, Dialect::ROTORSID, None)
}

/// Format a number so that it reads back to the same bits (shortest
/// round-trip representation; exponent form for very small or large values).
pub fn format_value(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The CSV text of a record: header `time,<name> [unit],...`, `\n` line ends,
/// times `t0 + k dt`.
pub fn to_csv_string(record: &Record) -> String {
    let mut out = String::with_capacity(record.n_samples() * (record.n_channels() + 1) * 12);
    out.push_str("time");
    for c in record.channels() {
        out.push(',');
        out.push_str(&c.name);
        if let Some(u) = &c.unit {
            out.push_str(" [");
            out.push_str(u);
            out.push(']');
        }
    }
    out.push('\n');
    for k in 0..record.n_samples() {
        out.push_str(&format_value(record.time(k)));
        for &v in record.sample(k) {
            out.push(',');
            out.push_str(&format_value(v));
        }
        out.push('\n');
    }
    out
}

/// Write a record as CSV to `path` and its [`Sidecar`] to
/// [`sidecar_path`]`(path)`, each atomically.
pub fn write_csv(record: &Record, path: &Path) -> Result<(), Error> {
    let side = sidecar_path(path);
    if side == path {
        return Err(Error::InvalidRecord {
            file: Some(path.to_path_buf()),
            reason: "a CSV file may not have the extension .json (its sidecar's)".into(),
        });
    }
    write_atomic(path, to_csv_string(record).as_bytes())?;
    write_sidecar(&Sidecar::of(record), &side)
}

impl Sidecar {
    /// The sidecar of a record: its channels, sampling and metadata.
    pub fn of(record: &Record) -> Sidecar {
        Sidecar {
            channels: record.channels().to_vec(),
            dt: record.dt(),
            t0: record.t0(),
            n_samples: record.n_samples(),
            metadata: record.metadata.clone(),
        }
    }
}

/// Write a sidecar as pretty-printed JSON to `side`, atomically.
pub(crate) fn write_sidecar(sidecar: &Sidecar, side: &Path) -> Result<(), Error> {
    let mut json = serde_json::to_string_pretty(sidecar).map_err(|e| Error::InvalidRecord {
        file: Some(side.to_path_buf()),
        reason: e.to_string(),
    })?;
    json.push('\n');
    write_atomic(side, json.as_bytes())
}
