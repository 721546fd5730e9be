//! CSV reading and writing (`time,<name> [unit],...`) with a JSON sidecar.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::error::Location;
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
    let mut record = parse_csv_with(&bytes, Some(path), params, sidecar.as_ref().map(|s| s.dt))?;
    if let Some(sc) = sidecar {
        record.metadata = sc.metadata;
    }
    Ok(record)
}

/// Parse CSV bytes into a record; `file` is only used in error messages.
///
/// Never panics, whatever the bytes.
pub fn parse_csv(bytes: &[u8], file: Option<&Path>, params: &CsvParams) -> Result<Record, Error> {
    parse_csv_with(bytes, file, params, None)
}

fn split_fields(line: &str) -> impl Iterator<Item = &str> {
    line.split(',').map(str::trim)
}

/// Parse `name [unit]`.
fn parse_header_field(field: &str, at: &Location) -> Result<Channel, Error> {
    let bad = || Error::BadUnit {
        at: at.clone(),
        field: field.to_string(),
    };
    match (field.find('['), field.find(']')) {
        (None, None) => Ok(Channel::unitless(field)),
        (Some(open), Some(close)) => {
            if close != field.len() - 1 || close < open || field[open + 1..].contains('[') {
                return Err(bad());
            }
            let name = field[..open].trim();
            let unit = field[open + 1..close].trim();
            Ok(Channel::new(name, unit))
        }
        _ => Err(bad()),
    }
}

fn parse_csv_with(
    bytes: &[u8],
    file: Option<&Path>,
    params: &CsvParams,
    fallback_dt: Option<f64>,
) -> Result<Record, Error> {
    if !(params.time_tolerance.is_finite() && params.time_tolerance >= 0.0) {
        return Err(Error::InvalidParams {
            reason: format!(
                "time_tolerance = {} must be finite and >= 0",
                params.time_tolerance
            ),
        });
    }
    let file_buf = file.map(Path::to_path_buf);
    let at = |line: usize, column: usize| Location {
        file: file_buf.clone(),
        line,
        column,
    };
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut lines = bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix(b"\r").unwrap_or(l)));
    let as_text = |line_no: usize, l: &[u8]| -> Result<String, Error> {
        match std::str::from_utf8(l) {
            Ok(s) => Ok(s.to_string()),
            Err(e) => {
                let column = 1 + l[..e.valid_up_to()].iter().filter(|&&b| b == b',').count();
                Err(Error::NotUtf8 {
                    at: at(line_no, column),
                })
            }
        }
    };

    // Header.
    let (header_line, header) = loop {
        match lines.next() {
            None => return Err(Error::EmptyFile { file: file_buf }),
            Some((no, l)) => {
                let text = as_text(no, l)?;
                if !text.trim().is_empty() {
                    break (no, text);
                }
            }
        }
    };
    let mut fields = split_fields(&header);
    let time_field = fields.next().unwrap_or("");
    let time_ok = match parse_header_field(time_field, &at(header_line, 1)) {
        Ok(c) => c.name == "time" && c.unit.as_deref().is_none_or(|u| u == "s"),
        Err(_) => false,
    };
    if !time_ok {
        return Err(Error::MissingTime {
            at: at(header_line, 1),
            found: time_field.to_string(),
        });
    }
    let mut channels = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    seen.insert("time".to_string(), 1);
    for (j, field) in fields.enumerate() {
        let column = j + 2;
        let loc = at(header_line, column);
        let channel = parse_header_field(field, &loc)?;
        if channel.name.is_empty() {
            return Err(Error::EmptyChannelName { at: loc });
        }
        if let Some(&first_column) = seen.get(&channel.name) {
            return Err(Error::DuplicateChannel {
                at: loc,
                name: channel.name,
                first_column,
            });
        }
        seen.insert(channel.name.clone(), column);
        channels.push(channel);
    }
    if channels.is_empty() {
        return Err(Error::NoChannels {
            at: at(header_line, 1),
        });
    }
    let n_fields = channels.len() + 1;

    // Rows.
    let mut times: Vec<f64> = Vec::new();
    let mut row_lines: Vec<usize> = Vec::new();
    let mut values: Vec<f64> = Vec::new();
    for (no, l) in lines {
        let text = as_text(no, l)?;
        if text.trim().is_empty() {
            continue;
        }
        let found = text.split(',').count();
        if found != n_fields {
            return Err(Error::Ragged {
                at: at(no, found.min(n_fields) + 1),
                expected: n_fields,
                found,
            });
        }
        for (j, field) in split_fields(&text).enumerate() {
            let v: f64 = field.parse().map_err(|_| Error::NotNumeric {
                at: at(no, j + 1),
                text: field.to_string(),
            })?;
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    at: at(no, j + 1),
                    text: field.to_string(),
                });
            }
            if j == 0 {
                times.push(v);
            } else {
                values.push(v);
            }
        }
        row_lines.push(no);
    }
    if times.is_empty() {
        return Err(Error::NoSamples { file: file_buf });
    }

    // Uniform time.
    let n = times.len();
    let dt = if n >= 2 {
        let dt1 = times[1] - times[0];
        if !(dt1 > 0.0) {
            return Err(Error::NonIncreasingTime {
                at: at(row_lines[1], 1),
                previous: times[0],
                found: times[1],
            });
        }
        for k in 2..n {
            let step = times[k] - times[k - 1];
            if !((step - dt1).abs() <= params.time_tolerance * dt1) {
                return Err(Error::NonUniformTime {
                    at: at(row_lines[k], 1),
                    expected: dt1,
                    found: step,
                    tolerance: params.time_tolerance,
                });
            }
        }
        (times[n - 1] - times[0]) / (n - 1) as f64
    } else {
        match fallback_dt {
            Some(dt) => dt,
            None => {
                return Err(Error::InvalidRecord {
                    file: file_buf,
                    reason: "a single sample and no `dt` in a JSON sidecar".into(),
                });
            }
        }
    };
    Record::from_sample_major(channels, dt, times[0], values)
        .map(|r| r.with_source(file_buf.clone()))
        .map_err(|e| match e {
            Error::InvalidRecord { reason, .. } => Error::InvalidRecord {
                file: file_buf.clone(),
                reason,
            },
            other => other,
        })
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
    let sidecar = Sidecar {
        channels: record.channels().to_vec(),
        dt: record.dt(),
        t0: record.t0(),
        n_samples: record.n_samples(),
        metadata: record.metadata.clone(),
    };
    let mut json = serde_json::to_string_pretty(&sidecar).map_err(|e| Error::InvalidRecord {
        file: Some(side.clone()),
        reason: e.to_string(),
    })?;
    json.push('\n');
    write_atomic(&side, json.as_bytes())
}
