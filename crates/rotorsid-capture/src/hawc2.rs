//! HAWC2 results: the `.sel` description (scans, channels, duration,
//! format, channel names and units, binary scale factors) with its `.dat`
//! data, ASCII or binary.

use std::path::{Path, PathBuf};

use crate::delimited::{Delimiter, Rows, build_record, check_time, half_last_digit, parse_number};
use crate::{Channel, CsvParams, Error, Location, Record};

/// What a `.sel` file says about its `.dat`.
#[derive(Debug, Clone, PartialEq)]
pub struct Hawc2Sel {
    /// Number of samples (scans).
    pub n_scans: usize,
    /// Channels in file order, with units.
    pub channels: Vec<Channel>,
    /// Simulated duration [s]: sample k (0-based) is at `(k + 1)·duration/n_scans`.
    pub duration: f64,
    /// Binary data (int16 times a scale factor per channel); else ASCII.
    pub binary: bool,
    /// Scale factors per channel (binary only; empty for ASCII).
    pub scale_factors: Vec<f64>,
}

/// Parse a HAWC2 `.sel` file, laid out as HAWC2 writes it (and DTU's
/// Wind Energy Toolbox reads it): line 9 holds `scans channels duration
/// format` (`ASCII` or `BINARY`), line 13 on one line per channel with the
/// name in columns 13–43, the unit in 44–54 and a description after; for
/// binary data, the scale factors one per line from line `15 + channels`. Errors name the line. Never panics, whatever the bytes.
pub fn parse_hawc2_sel(bytes: &[u8], file: Option<&Path>) -> Result<Hawc2Sel, Error> {
    let text = String::from_utf8_lossy(bytes);
    let lines: Vec<&str> = text.lines().collect();
    let at = |line: usize, column: usize| Location {
        file: file.map(Path::to_path_buf),
        line,
        column,
    };
    let bad = |line: usize, column: usize, reason: String| Error::BadHeader {
        at: at(line, column),
        reason,
    };
    let info = lines.get(8).ok_or_else(|| {
        bad(
            lines.len().max(1),
            0,
            "file ends before line 9 (`scans channels time format`)".into(),
        )
    })?;
    let tok: Vec<&str> = info.split_whitespace().collect();
    if tok.len() < 4 {
        return Err(bad(
            9,
            0,
            format!(
                "expected `scans channels time format`, found `{}`",
                info.trim()
            ),
        ));
    }
    let count = |j: usize, what: &str| -> Result<usize, Error> {
        tok[j]
            .parse::<usize>()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| {
                bad(
                    9,
                    j + 1,
                    format!("{what} `{}` is not a positive integer", tok[j]),
                )
            })
    };
    let n_scans = count(0, "scans")?;
    let n_ch = count(1, "channels")?;
    let duration = parse_number(tok[2], &at(9, 3))?;
    if !(duration > 0.0) {
        return Err(bad(9, 3, format!("duration {duration} s must be > 0")));
    }
    let binary = match tok[3].to_ascii_lowercase().as_str() {
        "ascii" => false,
        "binary" => true,
        other => {
            return Err(bad(
                9,
                4,
                format!("format `{other}` is neither ASCII nor BINARY"),
            ));
        }
    };
    let mut channels = Vec::new();
    for i in 0..n_ch {
        let no = 13 + i;
        let line = lines.get(no - 1).ok_or_else(|| {
            bad(
                no,
                0,
                format!("file ends before channel {} of {n_ch}", i + 1),
            )
        })?;
        let name = char_columns(line, 12, 43);
        if name.is_empty() {
            return Err(Error::EmptyChannelName { at: at(no, 13) });
        }
        channels.push(Channel::new(name, char_columns(line, 43, 54)));
    }
    let mut scale_factors = Vec::new();
    if binary {
        for i in 0..n_ch {
            let no = 15 + n_ch + i;
            let line = lines.get(no - 1).ok_or_else(|| {
                bad(
                    no,
                    0,
                    format!("file ends before scale factor {} of {n_ch}", i + 1),
                )
            })?;
            let v = parse_number(line.trim(), &at(no, 1))?;
            scale_factors.push(v);
        }
    }
    Ok(Hawc2Sel {
        n_scans,
        channels,
        duration,
        binary,
        scale_factors,
    })
}

/// Characters `a..b` (0-based, end excluded) of a line, trimmed.
fn char_columns(line: &str, a: usize, b: usize) -> String {
    line.chars()
        .skip(a)
        .take(b.saturating_sub(a))
        .collect::<String>()
        .trim()
        .to_string()
}

/// Parse HAWC2 `.dat` data described by `sel`: ASCII (whitespace-separated
/// rows, one per scan) or binary (little-endian int16, channel after
/// channel, each value times its channel's scale factor). A first channel
/// named `Time` is the time column (uniform within the tolerance plus half
/// its printed digit or half its scale factor); otherwise sample k is at
/// `(k + 1)·duration/scans`. Never panics, whatever the bytes.
pub fn parse_hawc2_dat(
    bytes: &[u8],
    file: Option<&Path>,
    sel: &Hawc2Sel,
    params: &CsvParams,
) -> Result<Record, Error> {
    params.check()?;
    let (n, m) = (sel.n_scans, sel.channels.len());
    let file_buf = file.map(Path::to_path_buf);
    // Sample-major values of every channel, and where sample k is (line or index).
    let (values, lines, resolution) = if sel.binary {
        let need = n.saturating_mul(m).saturating_mul(2);
        if bytes.len() != need || sel.scale_factors.len() != m {
            return Err(Error::Binary {
                file: file_buf,
                offset: bytes.len().min(need),
                reason: format!(
                    "{} bytes for {n} scans of {m} int16 channels ({need} bytes expected)",
                    bytes.len()
                ),
            });
        }
        let mut values = vec![0.0; n * m];
        for (i, c) in bytes.chunks_exact(2).enumerate() {
            let (j, k) = (i / n, i % n);
            values[k * m + j] = i16::from_le_bytes([c[0], c[1]]) as f64 * sel.scale_factors[j];
        }
        let resolution = 0.5 * sel.scale_factors[0].abs();
        (values, (1..=n).collect::<Vec<_>>(), resolution)
    } else {
        let mut rows = Rows::new(bytes, Delimiter::Whitespace, file, 1);
        let mut values = Vec::new();
        let mut lines = Vec::new();
        let mut resolution = 0.0f64;
        while rows.advance()? {
            if rows.fields.len() != m {
                return Err(Error::Ragged {
                    at: rows.at(rows.line, rows.fields.len().min(m) + 1),
                    expected: m,
                    found: rows.fields.len(),
                });
            }
            for (j, f) in rows.fields.iter().enumerate() {
                values.push(parse_number(f, &rows.at(rows.line, j + 1))?);
            }
            resolution = resolution.max(half_last_digit(&rows.fields[0]));
            lines.push(rows.line);
        }
        if lines.len() != n {
            return Err(Error::InvalidRecord {
                file: file_buf,
                reason: format!("{} rows, the .sel file says {n} scans", lines.len()),
            });
        }
        (values, lines, resolution)
    };
    let has_time = sel.channels[0].name.eq_ignore_ascii_case("time");
    if !has_time {
        let dt = sel.duration / n as f64;
        return build_record(sel.channels.clone(), dt, dt, values, file_buf);
    }
    if m < 2 {
        return Err(Error::NoChannels {
            at: Location {
                file: file_buf,
                line: 1,
                column: 1,
            },
        });
    }
    let times: Vec<f64> = (0..n).map(|k| values[k * m]).collect();
    let dt = if n >= 2 {
        check_time(&times, params.time_tolerance, Some(resolution)).map_err(|e| {
            e.located(Location {
                file: file_buf.clone(),
                line: lines[e.index],
                column: 1,
            })
        })?
    } else {
        sel.duration / n as f64
    };
    let rest: Vec<f64> = values
        .iter()
        .enumerate()
        .filter(|(i, _)| i % m != 0)
        .map(|(_, &v)| v)
        .collect();
    build_record(sel.channels[1..].to_vec(), dt, times[0], rest, file_buf)
}

/// Read HAWC2 results from `path` (the `.sel` or the `.dat`; the other is
/// the same path with the other extension).
pub fn read_hawc2(path: &Path, params: &CsvParams) -> Result<Record, Error> {
    let sel_path: PathBuf = path.with_extension("sel");
    let dat_path: PathBuf = path.with_extension("dat");
    let sel = parse_hawc2_sel(&crate::read::read_bytes(&sel_path)?, Some(&sel_path))?;
    let dat = crate::read::read_bytes(&dat_path)?;
    parse_hawc2_dat(&dat, Some(&dat_path), &sel, params)
}
