//! OpenFAST output: text `.out` (title lines, `Time` names line, units line,
//! whitespace or tab separated) and binary `.outb` (every FileID of
//! `WrBinFAST`: 1 with time, 2 without, 3 uncompressed, 4 with name length).

use std::path::Path;

use crate::delimited::{Delimiter, Dialect, build_record, check_time, parse_table};
use crate::{Channel, CsvParams, Error};
use crate::{Location, Record};

/// Parse an OpenFAST text output (`.out`): the lines before the one whose
/// first word is `Time` are the title, then the channel names, the units in
/// parentheses (`(s) (m/s)`), and one row of numbers per output time,
/// separated by tabs or spaces. Times printed to few digits (OpenFAST's
/// `F10.4`) are accepted within half their last digit. `file` is only used
/// in error messages. Never panics, whatever the bytes.
pub fn parse_openfast_out(
    bytes: &[u8],
    file: Option<&Path>,
    params: &CsvParams,
) -> Result<Record, Error> {
    let dialect = Dialect {
        delimiter: Some(Delimiter::Whitespace),
        strict: false,
    };
    parse_table(bytes, file, params, dialect, None)
}

/// The OpenFAST binary file identifiers (`FileFmtID` in `WrBinFAST`).
mod file_id {
    /// Time stored as int32 with a scale and offset; channels int16.
    pub const WITH_TIME: i16 = 1;
    /// First time and increment stored; channels int16.
    pub const WITHOUT_TIME: i16 = 2;
    /// First time and increment stored; channels float64, unscaled.
    pub const NO_COMPRESS_WITHOUT_TIME: i16 = 3;
    /// As 2, with the length of names and units stored after the id.
    pub const CHAN_LEN_IN: i16 = 4;
}

/// Little-endian reader of a byte slice that reports where it ran out.
struct Bytes<'a> {
    bytes: &'a [u8],
    offset: usize,
    file: Option<&'a Path>,
}

impl<'a> Bytes<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], Error> {
        let end = self
            .offset
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(self.error(format!(
                "file ends in {what} ({n} bytes needed, {} left)",
                self.bytes.len() - self.offset
            )));
        };
        let s = &self.bytes[self.offset..end];
        self.offset = end;
        Ok(s)
    }

    fn error(&self, reason: String) -> Error {
        Error::Binary {
            file: self.file.map(Path::to_path_buf),
            offset: self.offset,
            reason,
        }
    }

    fn i16(&mut self, what: &str) -> Result<i16, Error> {
        Ok(i16::from_le_bytes(
            self.take(2, what)?.try_into().expect("2 bytes"),
        ))
    }

    fn i32(&mut self, what: &str) -> Result<i32, Error> {
        Ok(i32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }

    fn f64(&mut self, what: &str) -> Result<f64, Error> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }

    fn f32s(&mut self, n: usize, what: &str) -> Result<Vec<f32>, Error> {
        let b = self.take(n.saturating_mul(4), what)?;
        Ok(b.chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect())
    }

    fn text(&mut self, n: usize, what: &str) -> Result<String, Error> {
        Ok(String::from_utf8_lossy(self.take(n, what)?)
            .trim()
            .to_string())
    }

    /// A count read as int32 that must be ≥ `min`.
    fn count(&mut self, what: &str, min: i32) -> Result<usize, Error> {
        let at = self.offset;
        let n = self.i32(what)?;
        if n < min {
            return Err(Error::Binary {
                file: self.file.map(Path::to_path_buf),
                offset: at,
                reason: format!("{what} = {n} (must be >= {min})"),
            });
        }
        Ok(n as usize)
    }
}

/// Parse an OpenFAST binary output (`.outb`, little-endian), as written by
/// OpenFAST's `WrBinFAST` and read by openfast_toolbox's
/// `load_binary_output`:
///
/// ```text
/// int16 FileID                       1, 2, 3 or 4
/// int16 LenName                      only FileID 4 (else 10)
/// int32 NumOutChans, int32 NT
/// f64 TimeScl, f64 TimeOff           FileID 1: time = (int32 − TimeOff)/TimeScl
/// f64 TimeOut1, f64 TimeIncr         otherwise: time = TimeOut1 + k TimeIncr
/// f32 ColScl[n], f32 ColOff[n]       not for FileID 3
/// int32 LenDesc, u8 DescStr[LenDesc]
/// u8 ChanName[n+1][LenName]          `Time` first
/// u8 ChanUnit[n+1][LenName]          `(s)`, `(m)`, ...
/// int32 PackedTime[NT]               only FileID 1
/// int16 data[NT][n]                  value = (int16 − ColOff)/ColScl
/// f64 data[NT][n]                    FileID 3, unscaled
/// ```
///
/// A FileID 1 time column must be uniform within the tolerance plus half a
/// quantization step (1/(2 TimeScl)). A channel whose scale and offset are
/// both NaN (OpenFAST's division by a zero range) reads as zeros. The
/// description is kept in the metadata (`description`). Never panics,
/// whatever the bytes.
pub fn parse_openfast_outb(
    bytes: &[u8],
    file: Option<&Path>,
    params: &CsvParams,
) -> Result<Record, Error> {
    params.check()?;
    let mut r = Bytes {
        bytes,
        offset: 0,
        file,
    };
    let id = r.i16("FileID")?;
    let known = [
        file_id::WITH_TIME,
        file_id::WITHOUT_TIME,
        file_id::NO_COMPRESS_WITHOUT_TIME,
        file_id::CHAN_LEN_IN,
    ];
    if !known.contains(&id) {
        return Err(Error::Binary {
            file: file.map(Path::to_path_buf),
            offset: 0,
            reason: format!("FileID {id} is not an OpenFAST binary output (1, 2, 3 or 4)"),
        });
    }
    let len_name = if id == file_id::CHAN_LEN_IN {
        let at = r.offset;
        let n = r.i16("LenName")?;
        if n < 1 {
            return Err(Error::Binary {
                file: file.map(Path::to_path_buf),
                offset: at,
                reason: format!("LenName = {n} (must be >= 1)"),
            });
        }
        n as usize
    } else {
        10
    };
    let n_ch = r.count("NumOutChans", 1)?;
    let nt = r.count("NT", 1)?;
    let (a, b) = (
        r.f64("time scale or first time")?,
        r.f64("time offset or increment")?,
    );
    // (FileID 3 stores no scaling; nothing is allocated before the bytes
    // that justify it have been seen.)
    let (scl, off) = if id == file_id::NO_COMPRESS_WITHOUT_TIME {
        (Vec::new(), Vec::new())
    } else {
        (r.f32s(n_ch, "ColScl")?, r.f32s(n_ch, "ColOff")?)
    };
    let len_desc = r.count("LenDesc", 0)?;
    let description = r.text(len_desc, "DescStr")?;
    let names = (0..=n_ch)
        .map(|_| r.text(len_name, "ChanName"))
        .collect::<Result<Vec<_>, _>>()?;
    let units = (0..=n_ch)
        .map(|_| r.text(len_name, "ChanUnit"))
        .collect::<Result<Vec<_>, _>>()?;
    let (t0, dt) = if id == file_id::WITH_TIME {
        let raw = r.take(nt.saturating_mul(4), "PackedTime")?;
        if !(a.is_finite() && a > 0.0 && b.is_finite()) {
            return Err(r.error(format!("TimeScl = {a}, TimeOff = {b}: not a usable scale")));
        }
        let times: Vec<f64> = raw
            .chunks_exact(4)
            .map(|c| (i32::from_le_bytes(c.try_into().expect("4 bytes")) as f64 - b) / a)
            .collect();
        let dt = if nt >= 2 {
            check_time(&times, params.time_tolerance, Some(0.5 / a)).map_err(|e| {
                e.located(Location {
                    file: file.map(Path::to_path_buf),
                    line: e.index + 1,
                    column: 1,
                })
            })?
        } else {
            return Err(r.error("a single time step: no sample interval".into()));
        };
        (times[0], dt)
    } else {
        (a, b)
    };
    let n_values = nt.saturating_mul(n_ch);
    let values: Vec<f64> = if id == file_id::NO_COMPRESS_WITHOUT_TIME {
        r.take(n_values.saturating_mul(8), "channel data")?
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect()
    } else {
        r.take(n_values.saturating_mul(2), "channel data")?
            .chunks_exact(2)
            .enumerate()
            .map(|(i, c)| {
                let j = i % n_ch;
                let v = i16::from_le_bytes(c.try_into().expect("2 bytes")) as f64;
                let (s, o) = (scl[j] as f64, off[j] as f64);
                if s.is_nan() && o.is_nan() {
                    0.0
                } else {
                    (v - o) / s
                }
            })
            .collect()
    };
    let channels: Vec<Channel> = names[1..]
        .iter()
        .zip(&units[1..])
        .map(|(n, u)| Channel::new(n.clone(), crate::delimited::strip_unit_brackets(u)))
        .collect();
    let mut record = build_record(channels, dt, t0, values, file.map(Path::to_path_buf))?;
    record
        .metadata
        .insert("description".into(), serde_json::Value::String(description));
    record
        .metadata
        .insert("openfast_file_id".into(), serde_json::Value::from(id));
    Ok(record)
}
