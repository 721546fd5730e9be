//! `read_record`: one entry point for every record file, the format chosen by
//! extension and content.

use std::path::Path;

use crate::csv::sidecar_path;
use crate::{CsvParams, Error, Record};

/// The record file formats [`read_record`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// rotorsid's own CSV with its JSON sidecar ([`crate::read_csv`]).
    RotorsidCsv,
    /// Any `time`-first delimited table ([`crate::parse_delimited`]).
    Delimited,
    /// OpenFAST text output `.out` ([`crate::parse_openfast_out`]).
    OpenFastOut,
    /// OpenFAST binary output `.outb` ([`crate::parse_openfast_outb`]).
    OpenFastOutb,
    /// HAWC2 `.sel` + `.dat` ([`crate::read_hawc2`]).
    Hawc2,
}

/// The bytes of a file, or an I/O error naming it.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, Error> {
    std::fs::read(path).map_err(|error| Error::Io {
        file: path.to_path_buf(),
        error,
    })
}

/// Whether bytes start like an OpenFAST binary output: a FileID 1–4 and a
/// NUL byte among the first 64 (text files have none).
fn looks_like_outb(bytes: &[u8]) -> bool {
    bytes.len() >= 2
        && (1..=4).contains(&i16::from_le_bytes([bytes[0], bytes[1]]))
        && bytes.iter().take(64).any(|&b| b == 0)
}

/// The format of the file at `path` with content `bytes`: `.outb` or
/// binary content with an OpenFAST FileID → OpenFAST binary; `.sel`, or a
/// `.dat` with a `.sel` beside it → HAWC2; `.out` → OpenFAST text; a `.csv`
/// with a JSON sidecar → rotorsid's CSV; any other text → delimited.
pub fn detect_format(path: &Path, bytes: &[u8]) -> Format {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "outb" => Format::OpenFastOutb,
        "sel" => Format::Hawc2,
        "dat" if path.with_extension("sel").is_file() => Format::Hawc2,
        _ if looks_like_outb(bytes) => Format::OpenFastOutb,
        "out" => Format::OpenFastOut,
        "csv" if sidecar_path(path).is_file() => Format::RotorsidCsv,
        _ => Format::Delimited,
    }
}

/// Read a record from any file rotorsid knows (see [`detect_format`]), with
/// the default [`CsvParams`]. Errors name the file, line and field (byte
/// offset for binary files).
pub fn read_record(path: &Path) -> Result<Record, Error> {
    read_record_with(path, &CsvParams::default())
}

/// [`read_record`] with explicit reading parameters.
pub fn read_record_with(path: &Path, params: &CsvParams) -> Result<Record, Error> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("sel"))
    {
        return crate::read_hawc2(path, params);
    }
    let bytes = read_bytes(path)?;
    let file = Some(path);
    match detect_format(path, &bytes) {
        Format::RotorsidCsv => crate::read_csv(path, params),
        Format::Delimited => crate::parse_delimited(&bytes, file, params),
        Format::OpenFastOut => crate::parse_openfast_out(&bytes, file, params),
        Format::OpenFastOutb => crate::parse_openfast_outb(&bytes, file, params),
        Format::Hawc2 => crate::read_hawc2(path, params),
    }
}
