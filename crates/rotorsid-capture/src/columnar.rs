//! Parquet records: one `DOUBLE` column per channel after `time`, lossless
//! (BYTE_STREAM_SPLIT + zstd), the record's units and metadata in the file's
//! key-value metadata, readable by pandas, polars and MATLAB directly.
//!
//! The layout a reader of another tool sees:
//!
//! - one row group per record (per 1 M samples), columns `time [s]` then the
//!   channels in record order, each named by its bare channel name (`q1`,
//!   `qd1`, `a`): `df["q1"]` in pandas, `T.q1` in MATLAB's `parquetread`;
//! - every column `REQUIRED DOUBLE`, encoded BYTE_STREAM_SPLIT (the eight
//!   bytes of each value in eight streams, so that the slowly varying sign,
//!   exponent and leading mantissa bytes compress) and compressed with zstd
//!   level 1; no dictionary;
//! - key-value metadata: `rotorsid.record` (the [`Sidecar`] JSON: channels
//!   with units, `dt`, `t0`, `n_samples`, free-form metadata) and
//!   `rotorsid.dt` / `rotorsid.t0` (the exact sample interval and start
//!   time as shortest round-trip decimals, which Rust parses exactly).
//!
//! The JSON sidecar is also written beside the file (`run.parquet` →
//! `run.json`), as for CSV, so `jq` or a text editor sees the metadata.
//!
//! Reading ([`parse_parquet`], [`read_parquet`]) accepts any Parquet file
//! with a `time` column (any case, `time [s]`) and `DOUBLE` or `FLOAT`
//! channel columns, `REQUIRED` or `OPTIONAL` without nulls, in any number of
//! row groups (pandas' and polars' defaults); a pandas index column
//! (`__index_level_0__`) is skipped. Channel names `name [unit]` give units
//! as in CSV. The time column is checked as rotorsid's CSV times are (every
//! step within `time_tolerance` of the first); with rotorsid's key-value
//! metadata the exact `dt` and `t0` are taken from it. Errors name the
//! file, the column and the 1-based row (as `file:row:column`), or the byte
//! offset for a file that is not Parquet; never a panic.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, Repetition, Type as PhysicalType, ZstdLevel};
use parquet::column::reader::ColumnReader;
use parquet::data_type::DoubleType;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::atomic::write_atomic;
use crate::csv::{sidecar_path, write_sidecar};
use crate::delimited::{build_record, check_time, parse_header_field};
use crate::read::read_bytes;
use crate::{CsvParams, Error, Location, Record, Sidecar};

/// The four bytes every Parquet file starts and ends with.
pub const PARQUET_MAGIC: &[u8; 4] = b"PAR1";

/// Key of the record's [`Sidecar`] JSON in the key-value metadata.
const KEY_RECORD: &str = "rotorsid.record";
/// Key of the exact sample interval [s].
const KEY_DT: &str = "rotorsid.dt";
/// Key of the exact start time [s].
const KEY_T0: &str = "rotorsid.t0";
/// Name of the time column written.
const TIME_COLUMN: &str = "time";
/// Samples per row group written (pandas and polars read any number).
const ROW_GROUP_SAMPLES: usize = 1 << 20;

/// Whether bytes are a Parquet file: `PAR1` at both ends.
pub fn is_parquet(bytes: &[u8]) -> bool {
    bytes.len() >= 8 && bytes.starts_with(PARQUET_MAGIC) && bytes.ends_with(PARQUET_MAGIC)
}

fn invalid(file: Option<&Path>, reason: impl Into<String>) -> Error {
    Error::InvalidRecord {
        file: file.map(Path::to_path_buf),
        reason: reason.into(),
    }
}

/// The bytes of a Parquet file holding `record` (the layout of the module
/// documentation). The same record gives the same bytes.
pub fn to_parquet_bytes(record: &Record) -> Result<Vec<u8>, Error> {
    let pq = |e: parquet::errors::ParquetError| invalid(None, format!("Parquet writer: {e}"));
    let column = |name: &str| {
        Type::primitive_type_builder(name, PhysicalType::DOUBLE)
            .with_repetition(Repetition::REQUIRED)
            .build()
            .map(Arc::new)
    };
    let mut fields = vec![column(TIME_COLUMN).map_err(pq)?];
    for c in record.channels() {
        fields.push(column(&c.name).map_err(pq)?);
    }
    let schema = Type::group_type_builder("record")
        .with_fields(fields)
        .build()
        .map_err(pq)?;
    let sidecar = serde_json::to_string(&Sidecar::of(record))
        .map_err(|e| invalid(None, format!("record metadata: {e}")))?;
    let key_values = vec![
        KeyValue::new(KEY_RECORD.into(), sidecar),
        KeyValue::new(KEY_DT.into(), format!("{}", record.dt())),
        KeyValue::new(KEY_T0.into(), format!("{}", record.t0())),
    ];
    let zstd = ZstdLevel::try_new(1).map_err(pq)?;
    let props = WriterProperties::builder()
        .set_created_by(format!("rotorsid {}", env!("CARGO_PKG_VERSION")))
        .set_compression(Compression::ZSTD(zstd))
        .set_encoding(Encoding::BYTE_STREAM_SPLIT)
        .set_dictionary_enabled(false)
        .set_statistics_enabled(EnabledStatistics::Chunk)
        .set_max_row_group_row_count(Some(ROW_GROUP_SAMPLES))
        .set_key_value_metadata(Some(key_values))
        .build();
    let mut bytes = Vec::new();
    let mut writer =
        SerializedFileWriter::new(&mut bytes, Arc::new(schema), Arc::new(props)).map_err(pq)?;
    let (n, nc) = (record.n_samples(), record.n_channels());
    let values = record.as_slice();
    let mut buffer = Vec::with_capacity(n.min(ROW_GROUP_SAMPLES));
    for start in (0..n).step_by(ROW_GROUP_SAMPLES) {
        let end = n.min(start + ROW_GROUP_SAMPLES);
        let mut group = writer.next_row_group().map_err(pq)?;
        for j in 0..=nc {
            buffer.clear();
            if j == 0 {
                buffer.extend((start..end).map(|k| record.time(k)));
            } else {
                buffer.extend((start..end).map(|k| values[k * nc + j - 1]));
            }
            let mut col = group
                .next_column()
                .map_err(pq)?
                .ok_or_else(|| invalid(None, "Parquet writer: fewer columns than the schema"))?;
            col.typed::<DoubleType>()
                .write_batch(&buffer, None, None)
                .map_err(pq)?;
            col.close().map_err(pq)?;
        }
        group.close().map_err(pq)?;
    }
    writer.close().map_err(pq)?;
    Ok(bytes)
}

/// Write `record` as Parquet to `path` and its [`Sidecar`] to
/// [`sidecar_path`]`(path)`, each atomically (the sidecar second: a
/// reader needs only the Parquet file).
pub fn write_parquet(record: &Record, path: &Path) -> Result<(), Error> {
    let side = sidecar_path(path);
    if side == path {
        return Err(invalid(
            Some(path),
            "a Parquet record may not have the extension .json (its sidecar's)",
        ));
    }
    let bytes = to_parquet_bytes(record).map_err(|e| match e {
        Error::InvalidRecord { reason, .. } => invalid(Some(path), reason),
        other => other,
    })?;
    write_atomic(path, &bytes)?;
    write_sidecar(&Sidecar::of(record), &side)
}

/// Read a Parquet record from `path` (see [`parse_parquet`]).
pub fn read_parquet(path: &Path, params: &CsvParams) -> Result<Record, Error> {
    let bytes = read_bytes(path)?;
    parse_parquet(bytes, Some(path), params)
}

/// One column of a file being read: its name and values.
struct Column {
    name: String,
    values: Vec<f64>,
}

/// Parse the bytes of a Parquet file into a record; `file` is only used in
/// error messages. Never panics, whatever the bytes.
pub fn parse_parquet(
    bytes: Vec<u8>,
    file: Option<&Path>,
    params: &CsvParams,
) -> Result<Record, Error> {
    params.check()?;
    let owned = file.map(Path::to_path_buf);
    if !is_parquet(&bytes) {
        let at_start = bytes.starts_with(PARQUET_MAGIC);
        return Err(Error::Binary {
            file: owned,
            offset: if at_start {
                bytes.len().saturating_sub(4)
            } else {
                0
            },
            reason: "not a Parquet file (no `PAR1` magic at both ends)".into(),
        });
    }
    let n_bytes = bytes.len();
    let bad = |reason: String| Error::Binary {
        file: owned.clone(),
        offset: n_bytes.saturating_sub(8),
        reason,
    };
    let reader = SerializedFileReader::new(bytes::Bytes::from(bytes))
        .map_err(|e| bad(format!("Parquet footer: {e}")))?;
    let meta = reader.metadata();
    let schema = meta.file_metadata().schema_descr();
    let mut columns = Vec::new();
    for (j, descr) in schema.columns().iter().enumerate() {
        let name = descr.path().string();
        if name.starts_with("__index_level_") {
            continue;
        }
        if descr.max_rep_level() > 0 {
            return Err(column_error(&owned, j, &name, "a repeated (list) column"));
        }
        match descr.physical_type() {
            PhysicalType::DOUBLE | PhysicalType::FLOAT => {}
            other => {
                return Err(column_error(
                    &owned,
                    j,
                    &name,
                    &format!("type {other} (channels must be DOUBLE or FLOAT)"),
                ));
            }
        }
        columns.push((j, name));
    }
    let mut data: Vec<Column> = columns
        .iter()
        .map(|(_, name)| Column {
            name: name.clone(),
            values: Vec::new(),
        })
        .collect();
    for g in 0..reader.num_row_groups() {
        let group = reader
            .get_row_group(g)
            .map_err(|e| bad(format!("row group {g}: {e}")))?;
        let n_rows = usize::try_from(meta.row_group(g).num_rows()).unwrap_or(0);
        for ((j, name), out) in columns.iter().zip(data.iter_mut()) {
            let first_row = out.values.len();
            let col = group
                .get_column_reader(*j)
                .map_err(|e| column_error(&owned, *j, name, &e.to_string()))?;
            read_column(col, n_rows, &mut out.values)
                .map_err(|(row, why)| cell_error(&owned, first_row + row, *j, name, &why))?;
        }
    }
    assemble(data, &reader, owned, params)
}

/// Append the `n_rows` values of one column chunk to `out`; an error is the
/// 0-based row in the chunk and why.
fn read_column(
    col: ColumnReader,
    n_rows: usize,
    out: &mut Vec<f64>,
) -> Result<(), (usize, String)> {
    let mut levels = Vec::new();
    let start = out.len();
    let (records, values) = match col {
        ColumnReader::DoubleColumnReader(mut r) => {
            let (records, values, _) = r
                .read_records(n_rows, Some(&mut levels), None, out)
                .map_err(|e| (0, e.to_string()))?;
            (records, values)
        }
        ColumnReader::FloatColumnReader(mut r) => {
            let mut floats = Vec::new();
            let (records, values, _) = r
                .read_records(n_rows, Some(&mut levels), None, &mut floats)
                .map_err(|e| (0, e.to_string()))?;
            out.extend(floats.iter().map(|&v| f64::from(v)));
            (records, values)
        }
        _ => return Err((0, "not a DOUBLE or FLOAT column".into())),
    };
    if values < records {
        let row = levels.iter().position(|&l| l == 0).unwrap_or(values);
        return Err((row, "a null value (channels may not have gaps)".into()));
    }
    if records != n_rows || out.len() - start != n_rows {
        return Err((
            records.min(out.len() - start),
            format!("{n_rows} rows in the row group, {records} read"),
        ));
    }
    Ok(())
}

fn column_error(file: &Option<PathBuf>, j: usize, name: &str, why: &str) -> Error {
    Error::BadHeader {
        at: Location {
            file: file.clone(),
            line: 1,
            column: j + 1,
        },
        reason: format!("Parquet column `{name}`: {why}"),
    }
}

fn cell_error(file: &Option<PathBuf>, row: usize, j: usize, name: &str, why: &str) -> Error {
    Error::BadHeader {
        at: Location {
            file: file.clone(),
            line: row + 1,
            column: j + 1,
        },
        reason: format!("Parquet column `{name}`, row {}: {why}", row + 1),
    }
}

/// The record from its columns: the time column checked, rotorsid's
/// metadata applied when the file has it.
fn assemble(
    mut data: Vec<Column>,
    reader: &SerializedFileReader<bytes::Bytes>,
    file: Option<PathBuf>,
    params: &CsvParams,
) -> Result<Record, Error> {
    let header = |column: usize, reason: String| Error::BadHeader {
        at: Location {
            file: file.clone(),
            line: 1,
            column,
        },
        reason,
    };
    let is_time = |n: &str| {
        let base = n.split([' ', '[', '(']).next().unwrap_or("");
        base.eq_ignore_ascii_case("time")
    };
    let Some(ti) = data.iter().position(|c| is_time(&c.name)) else {
        return Err(header(
            1,
            "no `time` column in the Parquet file (columns: ".to_string()
                + &data
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
                + ")",
        ));
    };
    let time = data.remove(ti).values;
    if time.len() < 2 {
        return Err(Error::NoSamples { file });
    }
    if data.is_empty() {
        return Err(Error::NoChannels {
            at: Location {
                file,
                line: 1,
                column: 0,
            },
        });
    }
    if let Some(k) = time.iter().position(|t| !t.is_finite()) {
        return Err(cell_error(&file, k, ti, "time", "a non-finite time"));
    }
    let mut dt = check_time(&time, params.time_tolerance, None).map_err(|fault| {
        fault.located(Location {
            file: file.clone(),
            line: fault.index + 1,
            column: ti + 1,
        })
    })?;
    let mut t0 = time[0];
    let kv = reader.metadata().file_metadata().key_value_metadata();
    let value = |key: &str| {
        kv.and_then(|kv| kv.iter().find(|e| e.key == key))
            .and_then(|e| e.value.as_deref())
    };
    let mut channels = Vec::with_capacity(data.len());
    let mut metadata = Default::default();
    if let Some(json) = value(KEY_RECORD) {
        let sidecar: Sidecar = serde_json::from_str(json).map_err(|e| {
            header(
                0,
                format!("key-value metadata `{KEY_RECORD}`: {e} (line {})", e.line()),
            )
        })?;
        let names: Vec<&str> = data.iter().map(|c| c.name.as_str()).collect();
        let listed: Vec<&str> = sidecar.channels.iter().map(|c| c.name.as_str()).collect();
        if names != listed || sidecar.n_samples != time.len() {
            return Err(header(
                0,
                format!(
                    "key-value metadata `{KEY_RECORD}` lists {} channels and {} samples, \
                     the columns are {} channels and {} samples",
                    listed.len(),
                    sidecar.n_samples,
                    names.len(),
                    time.len()
                ),
            ));
        }
        let exact = |key: &str, fallback: f64| -> Result<f64, Error> {
            match value(key) {
                Some(text) => text.parse::<f64>().map_err(|_| {
                    header(
                        0,
                        format!("key-value metadata `{key}` = `{text}` is not a number"),
                    )
                }),
                None => Ok(fallback),
            }
        };
        dt = exact(KEY_DT, sidecar.dt)?;
        t0 = exact(KEY_T0, sidecar.t0)?;
        channels = sidecar.channels;
        metadata = sidecar.metadata;
    } else {
        for (j, c) in data.iter().enumerate() {
            let at = Location {
                file: file.clone(),
                line: 1,
                column: j + 2,
            };
            channels.push(parse_header_field(&c.name, &at, false)?);
        }
    }
    let nc = data.len();
    let n = time.len();
    if let Some((j, c)) = data.iter().enumerate().find(|(_, c)| c.values.len() != n) {
        return Err(header(
            j + 2,
            format!(
                "column `{}` has {} values, `time` {n}",
                c.name,
                c.values.len()
            ),
        ));
    }
    let mut values = vec![0.0; n * nc];
    for (j, c) in data.iter().enumerate() {
        for (k, &v) in c.values.iter().enumerate() {
            values[k * nc + j] = v;
        }
    }
    let mut record = build_record(channels, dt, t0, values, file)?;
    record.metadata = metadata;
    Ok(record)
}

/// Channels as they are written: the bare names (units in the metadata).
#[cfg(test)]
fn written_names(record: &Record) -> Vec<String> {
    std::iter::once(TIME_COLUMN.to_string())
        .chain(record.channels().iter().map(|c| c.name.clone()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Channel;
    use ndarray::Array2;

    /// A decay-like record: noisy, full-mantissa values, an awkward dt.
    fn sample_record(n: usize) -> Record {
        let channels = vec![
            Channel::new("q1", "rad"),
            Channel::new("qd1", "rad/s"),
            Channel::unitless("a"),
        ];
        let dt = 1.0 / 2000.0;
        let data = Array2::from_shape_fn((n, 3), |(k, j)| {
            let t = k as f64 * dt;
            let x = (-0.3 * t).exp() * (7.1 * t + j as f64).sin() * 1e-3;
            x + 1e-9 * ((k * 7919 + j * 104_729) % 1000) as f64
        });
        let mut r = Record::new(channels, dt, 0.1, data).unwrap();
        r.metadata
            .insert("wind_speed_m_s".into(), serde_json::json!(10.4));
        r
    }

    #[test]
    fn a_record_round_trips_bit_exactly() {
        let r = sample_record(5000);
        let bytes = to_parquet_bytes(&r).unwrap();
        assert!(is_parquet(&bytes));
        let back = parse_parquet(bytes.clone(), None, &CsvParams::default()).unwrap();
        assert_eq!(back.channels(), r.channels());
        assert_eq!(back.dt().to_bits(), r.dt().to_bits());
        assert_eq!(back.t0().to_bits(), r.t0().to_bits());
        assert_eq!(back.metadata, r.metadata);
        let bits = |r: &Record| r.as_slice().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&r));
        // deterministic bytes, and compressed below the raw f64 size
        assert_eq!(bytes, to_parquet_bytes(&r).unwrap());
        assert!(bytes.len() < 5000 * 4 * 8, "{} bytes", bytes.len());
        let reader = SerializedFileReader::new(bytes::Bytes::from(bytes)).unwrap();
        let names: Vec<String> = reader
            .metadata()
            .file_metadata()
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect();
        assert_eq!(names, written_names(&r));
    }

    #[test]
    fn written_files_are_read_back_by_read_record() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("decay_10.4ms_1.parquet");
        let r = sample_record(300);
        write_parquet(&r, &path).unwrap();
        assert!(dir.path().join("decay_10.4ms_1.json").is_file());
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(crate::detect_format(&path, &bytes), crate::Format::Parquet);
        // by the magic bytes too, whatever the extension
        let other = dir.path().join("decay.bin");
        std::fs::write(&other, &bytes).unwrap();
        assert_eq!(crate::detect_format(&other, &bytes), crate::Format::Parquet);
        for p in [&path, &other] {
            let back = crate::read_record(p).unwrap();
            assert_eq!(back.as_slice(), r.as_slice());
            assert_eq!(back.source(), Some(p.as_path()));
        }
    }

    #[test]
    fn records_written_in_parallel_are_the_bytes_written_alone() {
        let dir = tempfile::tempdir().unwrap();
        let records: Vec<Record> = (1..=5).map(|k| sample_record(100 * k)).collect();
        let jobs: Vec<(PathBuf, &Record)> = records
            .iter()
            .enumerate()
            .map(|(k, r)| (dir.path().join(format!("r{k}.parquet")), r))
            .collect();
        crate::write_records(&jobs, 3).unwrap();
        for (path, r) in &jobs {
            assert_eq!(std::fs::read(path).unwrap(), to_parquet_bytes(r).unwrap());
        }
        // the first failed job's error, whatever thread ran it
        let mut bad = jobs.clone();
        bad[1].0 = dir.path().join("missing/r1.parquet");
        bad[3].0 = dir.path().join("missing/r3.csv");
        let e = crate::write_records(&bad, 2).unwrap_err();
        assert!(e.to_string().contains("missing/r1.parquet"), "{e}");
    }

    #[test]
    fn foreign_files_have_their_time_checked_and_gaps_refused() {
        // another tool's file: OPTIONAL columns, units in the names, no metadata
        let write = |times: &[f64], values: &[Option<f64>]| -> Vec<u8> {
            let col = |name: &str| {
                Arc::new(
                    Type::primitive_type_builder(name, PhysicalType::DOUBLE)
                        .with_repetition(Repetition::OPTIONAL)
                        .build()
                        .unwrap(),
                )
            };
            let schema = Type::group_type_builder("t")
                .with_fields(vec![col("Time [s]"), col("x [m]")])
                .build()
                .unwrap();
            let mut bytes = Vec::new();
            let props = Arc::new(WriterProperties::builder().build());
            let mut w = SerializedFileWriter::new(&mut bytes, Arc::new(schema), props).unwrap();
            let mut g = w.next_row_group().unwrap();
            let ones = vec![1i16; times.len()];
            let mut c = g.next_column().unwrap().unwrap();
            c.typed::<DoubleType>()
                .write_batch(times, Some(&ones), None)
                .unwrap();
            c.close().unwrap();
            let present: Vec<f64> = values.iter().flatten().copied().collect();
            let defs: Vec<i16> = values.iter().map(|v| i16::from(v.is_some())).collect();
            let mut c = g.next_column().unwrap().unwrap();
            c.typed::<DoubleType>()
                .write_batch(&present, Some(&defs), None)
                .unwrap();
            c.close().unwrap();
            g.close().unwrap();
            w.close().unwrap();
            bytes
        };
        let p = CsvParams::default();
        let ok = write(&[0.0, 0.5, 1.0], &[Some(1.0), Some(2.0), Some(3.0)]);
        let r = parse_parquet(ok, None, &p).unwrap();
        assert_eq!(r.dt(), 0.5);
        assert_eq!(r.channels()[0], Channel::new("x", "m"));
        let gap = write(&[0.0, 0.5, 1.0], &[Some(1.0), None, Some(3.0)]);
        let e = parse_parquet(gap, Some(Path::new("g.parquet")), &p).unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.parquet:2:2: Parquet column `x [m]`, row 2: a null value (channels may not have gaps)"
        );
        let skip = write(&[0.0, 0.5, 1.5], &[Some(1.0), Some(2.0), Some(3.0)]);
        let e = parse_parquet(skip, Some(Path::new("s.parquet")), &p).unwrap_err();
        assert!(matches!(e, Error::NonUniformTime { .. }), "{e}");
        assert!(e.to_string().starts_with("s.parquet:3:1:"), "{e}");
    }

    #[test]
    fn damaged_files_are_errors_not_panics() {
        let good = to_parquet_bytes(&sample_record(200)).unwrap();
        let p = CsvParams::default();
        let e = parse_parquet(b"PAR1 not really".to_vec(), None, &p).unwrap_err();
        assert!(e.to_string().contains("not a Parquet file"), "{e}");
        // every truncation and a sweep of flipped bytes: an error or a record, never a panic
        for cut in (0..good.len()).step_by(97) {
            let _ = parse_parquet(good[..cut].to_vec(), None, &p);
        }
        for at in (0..good.len()).step_by(31) {
            let mut b = good.clone();
            b[at] ^= 0x5a;
            let _ = parse_parquet(b, None, &p);
        }
    }
}
