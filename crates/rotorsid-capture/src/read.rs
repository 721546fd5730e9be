//! `read_record`: one entry point for every record file, the format chosen by
//! extension and content.

use std::path::{Path, PathBuf};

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
    /// Parquet, rotorsid's own or another tool's ([`crate::read_parquet`]).
    Parquet,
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

/// The format of the file at `path` with content `bytes`: `PAR1` magic
/// bytes at both ends (or `.parquet`) → Parquet; `.outb` or
/// binary content with an OpenFAST FileID → OpenFAST binary; `.sel`, or a
/// `.dat` with a `.sel` beside it → HAWC2; `.out` → OpenFAST text; a `.csv`
/// with a JSON sidecar → rotorsid's CSV; any other text → delimited.
pub fn detect_format(path: &Path, bytes: &[u8]) -> Format {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if crate::columnar::is_parquet(bytes) {
        return Format::Parquet;
    }
    match ext.as_str() {
        "parquet" => Format::Parquet,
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

/// Whether `path` names a Parquet file by its extension (`.parquet`, any case).
pub fn is_parquet_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

/// Write a record in the format its extension names: `.parquet` →
/// [`crate::write_parquet`], anything else → [`crate::write_csv`]; each
/// with its JSON sidecar, atomically.
pub fn write_record(record: &Record, path: &Path) -> Result<(), Error> {
    if is_parquet_path(path) {
        crate::write_parquet(record, path)
    } else {
        crate::write_csv(record, path)
    }
}

/// Write several records, each to its path in the format its extension
/// names ([`write_record`]), on up to `threads` threads. Each file is
/// written whole by one thread, so its bytes do not depend on the thread
/// count; on failure the error of the first failed job (in `jobs` order).
pub fn write_records(jobs: &[(PathBuf, &Record)], threads: usize) -> Result<(), Error> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let failed = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, jobs.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((path, record)) = jobs.get(i) else {
                        break;
                    };
                    if let Err(e) = write_record(record, path) {
                        failed
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .push((i, e));
                    }
                }
            });
        }
    });
    let mut failed = failed.into_inner().unwrap_or_else(|p| p.into_inner());
    failed.sort_by_key(|(i, _)| *i);
    match failed.into_iter().next() {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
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
        Format::Parquet => crate::parse_parquet(bytes, file, params),
    }
}
