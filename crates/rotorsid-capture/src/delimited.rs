//! Delimited text on the `csv` crate: the row reader every text format shares
//! (quoted fields, `\n`/`\r\n`, any delimiter, 1-based line and field in every
//! error) and the generic reader of `time`-first tables (comma, tab,
//! semicolon or whitespace; units in brackets, parentheses or a units row).

use std::borrow::Cow;
use std::collections::HashMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use crate::error::Location;
use crate::{Channel, CsvParams, Error, Record};

/// How the fields of a delimited-text line are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delimiter {
    /// One byte (`b','`, `b'\t'`, `b';'`): two in a row delimit an empty field.
    Byte(u8),
    /// Runs of spaces and tabs (OpenFAST `.out`, HAWC2 ASCII `.dat`): no
    /// field is empty.
    Whitespace,
}

impl Delimiter {
    /// The delimiter of a header line: a comma if it has one, else a tab,
    /// else a semicolon, else whitespace.
    pub fn detect(header_line: &[u8]) -> Delimiter {
        for b in [b',', b'\t', b';'] {
            if header_line.contains(&b) {
                return Delimiter::Byte(b);
            }
        }
        Delimiter::Whitespace
    }
}

/// A reader of the non-blank rows of delimited text, each as trimmed UTF-8
/// fields with the 1-based line it starts on.
pub(crate) struct Rows<'a> {
    reader: csv::Reader<Cursor<Cow<'a, [u8]>>>,
    record: csv::ByteRecord,
    whitespace: bool,
    line_offset: usize,
    file: Option<PathBuf>,
    /// 1-based line of the current row.
    pub line: usize,
    /// The trimmed fields of the current row.
    pub fields: Vec<String>,
}

impl<'a> Rows<'a> {
    /// Rows of `bytes` (a leading UTF-8 byte-order mark is skipped) from
    /// line `first_line` (1-based; the bytes before it are not read).
    pub fn new(
        bytes: &'a [u8],
        delimiter: Delimiter,
        file: Option<&Path>,
        first_line: usize,
    ) -> Self {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let start = line_start(bytes, first_line);
        let bytes = &bytes[start..];
        let (text, byte) = match delimiter {
            Delimiter::Byte(b) => (Cow::Borrowed(bytes), b),
            Delimiter::Whitespace => (
                Cow::Owned(
                    bytes
                        .iter()
                        .map(|&b| if b == b'\t' { b' ' } else { b })
                        .collect(),
                ),
                b' ',
            ),
        };
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .delimiter(byte)
            .from_reader(Cursor::new(text));
        Rows {
            reader,
            record: csv::ByteRecord::new(),
            whitespace: delimiter == Delimiter::Whitespace,
            line_offset: first_line.max(1) - 1,
            file: file.map(Path::to_path_buf),
            line: 0,
            fields: Vec::new(),
        }
    }

    /// A location in this text.
    pub fn at(&self, line: usize, column: usize) -> Location {
        Location {
            file: self.file.clone(),
            line,
            column,
        }
    }

    /// Move to the next non-blank row; `Ok(false)` at the end of the text.
    pub fn advance(&mut self) -> Result<bool, Error> {
        loop {
            let more = self
                .reader
                .read_byte_record(&mut self.record)
                .map_err(|e| Error::InvalidRecord {
                    file: self.file.clone(),
                    reason: e.to_string(),
                })?;
            if !more {
                return Ok(false);
            }
            self.line = self.line_offset + self.record.position().map_or(1, |p| p.line() as usize);
            self.fields.clear();
            for field in self.record.iter() {
                if self.whitespace && field.is_empty() {
                    continue;
                }
                let text = std::str::from_utf8(field).map_err(|_| Error::NotUtf8 {
                    at: Location {
                        file: self.file.clone(),
                        line: self.line,
                        column: self.fields.len() + 1,
                    },
                })?;
                self.fields.push(text.trim().to_string());
            }
            let blank = self.fields.iter().all(String::is_empty)
                && (self.whitespace || self.fields.len() <= 1);
            if !blank {
                return Ok(true);
            }
        }
    }
}

/// Byte offset of the start of 1-based line `line`.
fn line_start(bytes: &[u8], line: usize) -> usize {
    if line <= 1 {
        return 0;
    }
    bytes
        .iter()
        .enumerate()
        .filter(|&(_, &b)| b == b'\n')
        .nth(line - 2)
        .map_or(bytes.len(), |(i, _)| i + 1)
}

/// The rules of one text format of `time`-first tables.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dialect {
    /// Field delimiter; `None`: detected from the header line.
    pub delimiter: Option<Delimiter>,
    /// rotorsid's own CSV: the first non-blank line is the header, its
    /// first field exactly `time` or `time [s]`, units only in brackets, no
    /// units row, and every time step within the tolerance of the first.
    /// Otherwise: title lines before the header are skipped (the header is
    /// the first line whose first field is `time`, any case), units may be
    /// `[u]`, `(u)`, `_[u]` or a units row, and each time lies on the
    /// uniform grid within the tolerance plus its printed precision.
    pub strict: bool,
}

impl Dialect {
    /// rotorsid's own CSV.
    pub const ROTORSID: Dialect = Dialect {
        delimiter: Some(Delimiter::Byte(b',')),
        strict: true,
    };
    /// Any `time`-first table, delimiter detected.
    pub const GENERIC: Dialect = Dialect {
        delimiter: None,
        strict: false,
    };
}

/// Parse a `time`-first delimited table into a record; `file` is only used
/// in error messages; `fallback_dt` is the sample interval of a
/// one-sample table (from a sidecar). Never panics, whatever the bytes.
pub(crate) fn parse_table(
    bytes: &[u8],
    file: Option<&Path>,
    params: &CsvParams,
    dialect: Dialect,
    fallback_dt: Option<f64>,
) -> Result<Record, Error> {
    params.check()?;
    let file_buf = file.map(Path::to_path_buf);
    let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let (header_line, delimiter) = if dialect.strict {
        (1, dialect.delimiter.unwrap_or(Delimiter::Byte(b',')))
    } else {
        match find_time_header(body) {
            Some((line, text)) => (line, dialect.delimiter.unwrap_or(Delimiter::detect(text))),
            // No `time` header: report the first non-blank line.
            None => (1, dialect.delimiter.unwrap_or(Delimiter::Byte(b','))),
        }
    };
    let mut rows = Rows::new(bytes, delimiter, file, header_line);

    // Header.
    if !rows.advance()? {
        return Err(Error::EmptyFile { file: file_buf });
    }
    let header_line = rows.line;
    let mut header = std::mem::take(&mut rows.fields);
    if delimiter == Delimiter::Whitespace {
        // `Time [s] a [m]`: a bracketed unit is part of the name before it.
        header = header
            .into_iter()
            .fold(Vec::new(), |mut acc: Vec<String>, f| {
                match acc.last_mut() {
                    Some(prev) if f.starts_with(['[', '(']) => {
                        prev.push(' ');
                        prev.push_str(&f);
                    }
                    _ => acc.push(f),
                }
                acc
            });
    }
    let time_field = header.first().map_or("", String::as_str);
    let time_ok = match parse_header_field(time_field, &rows.at(header_line, 1), dialect.strict) {
        Ok(c) if dialect.strict => c.name == "time" && c.unit.as_deref().is_none_or(|u| u == "s"),
        Ok(c) => {
            c.name.eq_ignore_ascii_case("time")
                && c.unit.as_deref().is_none_or(|u| {
                    ["s", "sec", "seconds"]
                        .iter()
                        .any(|s| u.eq_ignore_ascii_case(s))
                })
        }
        Err(_) => false,
    };
    if !time_ok {
        return Err(Error::MissingTime {
            at: rows.at(header_line, 1),
            found: time_field.to_string(),
        });
    }
    let mut channels = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    seen.insert("time".to_string(), 1);
    for (j, field) in header.iter().enumerate().skip(1) {
        let column = j + 1;
        let loc = rows.at(header_line, column);
        let channel = parse_header_field(field, &loc, dialect.strict)?;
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
            at: rows.at(header_line, 1),
        });
    }
    let n_fields = channels.len() + 1;

    // Rows (the first may be a units row).
    let mut times: Vec<f64> = Vec::new();
    let mut row_lines: Vec<usize> = Vec::new();
    let mut values: Vec<f64> = Vec::new();
    let mut resolution = 0.0f64;
    let mut first = true;
    while rows.advance()? {
        let no = rows.line;
        let found = rows.fields.len();
        if found != n_fields {
            return Err(Error::Ragged {
                at: rows.at(no, found.min(n_fields) + 1),
                expected: n_fields,
                found,
            });
        }
        if std::mem::take(&mut first)
            && !dialect.strict
            && rows.fields.iter().all(|f| f.parse::<f64>().is_err())
        {
            for (c, unit) in channels.iter_mut().zip(&rows.fields[1..]) {
                let unit = strip_unit_brackets(unit);
                if c.unit.is_none() && !unit.is_empty() {
                    c.unit = Some(unit.to_string());
                }
            }
            continue;
        }
        for (j, field) in rows.fields.iter().enumerate() {
            let v = parse_number(field, &rows.at(no, j + 1))?;
            if j == 0 {
                times.push(v);
                resolution = resolution.max(half_last_digit(field));
            } else {
                values.push(v);
            }
        }
        row_lines.push(no);
    }
    if times.is_empty() {
        return Err(Error::NoSamples { file: file_buf });
    }
    let at_row = |k: usize| rows.at(row_lines[k], 1);
    let dt = if times.len() >= 2 {
        let resolution = (!dialect.strict).then_some(resolution);
        check_time(&times, params.time_tolerance, resolution)
            .map_err(|e| e.located(at_row(e.index)))?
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
    build_record(channels, dt, times[0], values, file_buf)
}

/// The first line (1-based) whose first field, without its unit, is `time`
/// (any case), and its bytes.
fn find_time_header(bytes: &[u8]) -> Option<(usize, &[u8])> {
    bytes.split(|&b| b == b'\n').enumerate().find_map(|(i, l)| {
        let first = l
            .split(|b| b" \t,;\r".contains(b))
            .find(|t| !t.is_empty())?;
        let first = std::str::from_utf8(first).ok()?.trim_matches('"');
        let name = first
            .split(['[', '('])
            .next()
            .unwrap_or("")
            .trim_end_matches('_');
        name.eq_ignore_ascii_case("time").then_some((i + 1, l))
    })
}

/// Parse a header field into a channel: `name [unit]`; and, unless strict,
/// `name (unit)`, `name_[unit]`, `name_(unit)`.
pub(crate) fn parse_header_field(
    field: &str,
    at: &Location,
    strict: bool,
) -> Result<Channel, Error> {
    let bad = || Error::BadUnit {
        at: at.clone(),
        field: field.to_string(),
    };
    let pairs: &[(char, char)] = if strict {
        &[('[', ']')]
    } else {
        &[('[', ']'), ('(', ')')]
    };
    for &(open_c, close_c) in pairs {
        match (field.find(open_c), field.find(close_c)) {
            (None, None) => continue,
            (Some(open), Some(close)) => {
                if close != field.len() - 1 || close < open || field[open + 1..].contains(open_c) {
                    return Err(bad());
                }
                let mut name = field[..open].trim();
                if !strict {
                    name = name.trim_end_matches('_').trim_end();
                }
                let unit = field[open + 1..close].trim();
                return Ok(Channel::new(name, unit));
            }
            _ => return Err(bad()),
        }
    }
    Ok(Channel::unitless(field))
}

/// A unit from a units row: `(m/s)`, `[m/s]` or `m/s`.
pub(crate) fn strip_unit_brackets(unit: &str) -> &str {
    let u = unit.trim();
    for (o, c) in [('(', ')'), ('[', ']')] {
        if let Some(inner) = u.strip_prefix(o).and_then(|s| s.strip_suffix(c)) {
            return inner.trim();
        }
    }
    u
}

/// A finite number, or an error naming where.
pub(crate) fn parse_number(field: &str, at: &Location) -> Result<f64, Error> {
    let v: f64 = field.parse().map_err(|_| Error::NotNumeric {
        at: at.clone(),
        text: field.to_string(),
    })?;
    if !v.is_finite() {
        return Err(Error::NonFinite {
            at: at.clone(),
            text: field.to_string(),
        });
    }
    Ok(v)
}

/// Half a unit in the last printed digit of a decimal number (`0.0125` →
/// 5e-5, `1.250E-02` → 5e-6, `3` → 0.5): how far the printed value may be
/// from the value that was printed. 0 when the text is not of that form.
pub(crate) fn half_last_digit(text: &str) -> f64 {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    let decimals = mantissa.find('.').map_or(0, |i| mantissa.len() - i - 1) as i32;
    let p = exponent.saturating_sub(decimals).clamp(-330, 300);
    0.5 * 10f64.powi(p)
}

/// A time column that is not uniform: the 0-based sample, what was found,
/// and the rule it breaks.
pub(crate) struct TimeFault {
    /// 0-based sample index.
    pub index: usize,
    kind: TimeFaultKind,
}

enum TimeFaultKind {
    NotIncreasing {
        previous: f64,
        found: f64,
    },
    Step {
        expected: f64,
        found: f64,
        tolerance: f64,
    },
    OffGrid {
        expected: f64,
        found: f64,
        allowed: f64,
    },
}

impl TimeFault {
    /// The typed error at `at`.
    pub fn located(&self, at: Location) -> Error {
        match self.kind {
            TimeFaultKind::NotIncreasing { previous, found } => Error::NonIncreasingTime {
                at,
                previous,
                found,
            },
            TimeFaultKind::Step {
                expected,
                found,
                tolerance,
            } => Error::NonUniformTime {
                at,
                expected,
                found,
                tolerance,
            },
            TimeFaultKind::OffGrid {
                expected,
                found,
                allowed,
            } => Error::OffGridTime {
                at,
                expected,
                found,
                allowed,
            },
        }
    }
}

/// The sample interval of a time column, `(t_last − t_0)/(n − 1)`, once the
/// times are checked (at least two times).
///
/// `resolution: None` is rotorsid's rule: every step within `tol`
/// (relative) of the first step Δt_1. `Some(r)` is the rule for other
/// tools' times, stored to a resolution `r` (half the last printed digit,
/// half a quantization step: the largest error of each stored time): first
/// every step within `tol·Δt_1 + 4r` of Δt_1 (two stored times in each, so a
/// skipped or doubled sample is named where it happens); then every time
/// within `tol·dt + 2r` of `t_0 + k dt` (the stored t_0 and t_last move the
/// grid by at most one r, the time itself by one more), so that no slow
/// drift passes either.
pub(crate) fn check_time(
    times: &[f64],
    tol: f64,
    resolution: Option<f64>,
) -> Result<f64, TimeFault> {
    let n = times.len();
    let dt1 = times[1] - times[0];
    if !(dt1 > 0.0) {
        return Err(TimeFault {
            index: 1,
            kind: TimeFaultKind::NotIncreasing {
                previous: times[0],
                found: times[1],
            },
        });
    }
    let scale = times[0].abs().max(times[n - 1].abs());
    let slack = 4.0 * f64::EPSILON * scale;
    let step_allowed = match resolution {
        None => tol * dt1,
        Some(r) => tol * dt1 + 4.0 * r + slack,
    };
    for k in 2..n {
        let step = times[k] - times[k - 1];
        if !((step - dt1).abs() <= step_allowed) {
            let kind = match resolution {
                None => TimeFaultKind::Step {
                    expected: dt1,
                    found: step,
                    tolerance: tol,
                },
                Some(_) => TimeFaultKind::OffGrid {
                    expected: times[k - 1] + dt1,
                    found: times[k],
                    allowed: step_allowed,
                },
            };
            return Err(TimeFault { index: k, kind });
        }
    }
    let Some(resolution) = resolution else {
        return Ok((times[n - 1] - times[0]) / (n - 1) as f64);
    };
    let dt = (times[n - 1] - times[0]) / (n - 1) as f64;
    let allowed = tol * dt + 2.0 * resolution + slack;
    for (k, &t) in times.iter().enumerate() {
        let expected = times[0] + k as f64 * dt;
        if !((t - expected).abs() <= allowed) {
            return Err(TimeFault {
                index: k,
                kind: TimeFaultKind::OffGrid {
                    expected,
                    found: t,
                    allowed,
                },
            });
        }
    }
    Ok(dt)
}

/// A record from sample-major values, naming `file` in its errors.
pub(crate) fn build_record(
    channels: Vec<Channel>,
    dt: f64,
    t0: f64,
    values: Vec<f64>,
    file: Option<PathBuf>,
) -> Result<Record, Error> {
    Record::from_sample_major(channels, dt, t0, values)
        .map(|r| r.with_source(file.clone()))
        .map_err(|e| match e {
            Error::InvalidRecord { reason, .. } => Error::InvalidRecord { file, reason },
            other => other,
        })
}

/// Parse a `time`-first delimited table (comma, tab, semicolon or
/// whitespace, detected from the header line): title lines before the
/// header are skipped, the first field of the header is `time` in any case
/// (`Time`, `time [s]`, `Time_[s]`, `Time (s)`), units are in brackets or
/// parentheses after the names or in a units row under the header (`(s)
/// (m)`), fields may be quoted (`"a, b [m]"`). Each time must lie on the
/// uniform grid `t_0 + k dt` to within `time_tolerance·dt` plus its printed
/// precision (an error names the line otherwise). `file` is only used in
/// error messages. Never panics, whatever the bytes.
pub fn parse_delimited(
    bytes: &[u8],
    file: Option<&Path>,
    params: &CsvParams,
) -> Result<Record, Error> {
    parse_table(bytes, file, params, Dialect::GENERIC, None)
}

/// [`parse_delimited`] with a given delimiter (e.g. `Delimiter::Byte(b';')`
/// for a table whose header has no semicolon but whose rows do).
pub fn parse_delimited_with(
    bytes: &[u8],
    file: Option<&Path>,
    params: &CsvParams,
    delimiter: Delimiter,
) -> Result<Record, Error> {
    let dialect = Dialect {
        delimiter: Some(delimiter),
        ..Dialect::GENERIC
    };
    parse_table(bytes, file, params, dialect, None)
}
