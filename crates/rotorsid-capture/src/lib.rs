//! `rotorsid-capture`: uniformly sampled multichannel records.
//!
//! The one concept is the [`Record`]: channels (each a name and a unit)
//! sampled every `dt` seconds from `t0`,
//!
//! ```text
//! x_k = x(t0 + k dt),   k = 0 .. n_samples − 1,
//! ```
//!
//! stored as an `n_samples × n_channels` array (row-major: one sample after
//! the other), with free-form serde metadata. A record knows nothing of where
//! it came from: rotorsid's own simulations (filled by a [`Recorder`] in the
//! integrator's observer), OpenFAST or HAWC2 output, or measurements.
//!
//! Operations make the perturbation records the identification needs:
//! [`Record::remove_mean`], [`Record::subtract`] (a steady state or a
//! reference response at the same times), [`Record::subtract_periodic`] (a
//! periodic steady response at the same azimuths), [`Record::trim`],
//! [`Record::select`], and [`Experiments`] (stacking several records so
//! that no `(x_k, x_{k+1})` pair spans two records).
//!
//! Files: [`read_csv`] / [`write_csv`] use the header
//! `time,<name> [unit],...` (units optional, `\n` or `\r\n` line ends) and a
//! JSON sidecar (`run.csv` → `run.json`, [`Sidecar`]) for the metadata.
//! Writes are atomic ([`write_atomic`], [`write_atomic_with`]: fsync, a
//! unique temporary name, a directory refused), the one writer every
//! rotorsid command uses. Malformed input gives an [`Error`]
//! naming file, line and column (the 1-based CSV field); parsing never
//! panics, whatever the bytes.
//!
//! Parquet ([`write_parquet`], [`read_parquet`], [`to_parquet_bytes`],
//! [`parse_parquet`]): one `DOUBLE` column per channel after `time`,
//! lossless (BYTE_STREAM_SPLIT + zstd: about 1.5 times smaller than the raw
//! f64 values of a decay record, 4 times smaller than its CSV, and written
//! about 10 times faster), the units and metadata in the file's key-value
//! metadata and in the same JSON sidecar; pandas (`pd.read_parquet`),
//! polars and MATLAB (`parquetread`) read it directly. The `parquet` crate
//! (Apache Arrow's Rust implementation, well kept) is used through its
//! low-level column API only, without arrow, with zstd its one codec.
//!
//! Other tools' files, read into the same [`Record`] by one entry point,
//! [`read_record`], which chooses by extension and content ([`detect_format`]):
//!
//! - OpenFAST text `.out` ([`parse_openfast_out`]): title lines, the channel
//!   names on the line starting with `Time`, the units line `(s) (m) ...`,
//!   whitespace or tab separated;
//! - OpenFAST binary `.outb` ([`parse_openfast_outb`]), every FileID of
//!   `WrBinFAST` (1 with an int32 time, 2 without, 3 uncompressed float64,
//!   4 with long names), int16 channels scaled back by `ColScl`/`ColOff`;
//! - HAWC2 `.sel` with its `.dat` ([`read_hawc2`]), ASCII or binary (int16
//!   times the `.sel`'s scale factors);
//! - generic delimited text ([`parse_delimited`]): comma, tab, semicolon
//!   or whitespace, title lines skipped up to a `Time`/`time [s]` header,
//!   units in brackets, parentheses or a units row, quoted fields.
//!
//! Other tools print or quantize their times coarsely, so their time
//! column must lie on the uniform grid within the tolerance plus that
//! precision; a skipped sample is an error naming its line. Nothing is
//! resampled.
//!
//! OMA preprocessing ([`Record::detrend`], [`Record::decimate`] with a
//! zero-phase Kaiser FIR anti-alias filter, [`Record::select_matching`] by
//! glob) prepares measured records for output-only identification.
//!
//! External crates: `ndarray` holds the samples (a plain 2-D array other
//! crates can view without copying), `serde`/`serde_json` the metadata and
//! sidecar, `thiserror` the error type, `csv` (BurntSushi's, the standard
//! Rust CSV reader, well kept) splits delimited text: quoted fields, `\n` or
//! `\r\n`, any delimiter, and the line each record starts on, so that every
//! error still names file, line and field.
//!
//! # Example
//!
//! ```
//! use rotorsid_capture::{parse_csv, CsvParams};
//!
//! let text = "time,q1 [rad],q2\n0,1,2\n0.5,3,4\r\n1.0,5,6\n";
//! let mut record = parse_csv(text.as_bytes(), None, &CsvParams::default()).unwrap();
//! assert_eq!(record.channel_names(), ["q1", "q2"]);
//! assert_eq!(record.channels()[0].unit.as_deref(), Some("rad"));
//! assert_eq!(record.dt(), 0.5);
//! let means = record.remove_mean();
//! assert_eq!(means, [3.0, 4.0]);
//! assert_eq!(record.sample(0), [-2.0, -2.0]);
//!
//! let bad = "time,q1\n0,1\n0.5,x\n";
//! let err = parse_csv(bad.as_bytes(), None, &CsvParams::default()).unwrap_err();
//! assert_eq!(err.to_string(), "<input>:3:2: not a number: `x`");
//!
//! // Another tool's table: title line, `Time`, a units row, tabs.
//! use rotorsid_capture::{Detrend, parse_delimited};
//! let text = "Run 7\nTime\tTipDxc1\tTipDyc1\n(s)\t(m)\t(m)\n0.0\t1.0\t0.5\n0.1\t2.0\t0.5\n0.2\t3.0\t0.5\n";
//! let mut r = parse_delimited(text.as_bytes(), None, &CsvParams::default()).unwrap();
//! assert_eq!(r.channels()[0].unit.as_deref(), Some("m"));
//! let fit = r.detrend(Detrend::Linear);
//! assert!((fit[0].1 - 10.0).abs() < 1e-12); // slope 10 m/s removed
//! let tip = r.select_matching(&["Tip?xc*"]).unwrap();
//! assert_eq!(tip.channel_names(), ["TipDxc1"]);
//! ```

mod atomic;
mod columnar;
mod csv;
mod delimited;
mod error;
mod hawc2;
mod openfast;
mod preprocess;
mod read;
mod record;
mod recorder;

pub use crate::atomic::{write_atomic, write_atomic_with};
pub use crate::columnar::{
    PARQUET_MAGIC, is_parquet, parse_parquet, read_parquet, to_parquet_bytes, write_parquet,
};
pub use crate::csv::{
    CsvParams, Sidecar, format_value, parse_csv, read_csv, sidecar_path, to_csv_string, write_csv,
};
pub use crate::delimited::{Delimiter, parse_delimited, parse_delimited_with};
pub use error::{Error, Location};
pub use hawc2::{Hawc2Sel, parse_hawc2_dat, parse_hawc2_sel, read_hawc2};
pub use openfast::{parse_openfast_out, parse_openfast_outb};
pub use preprocess::{DecimateParams, Detrend, glob_match};
pub use read::{
    Format, detect_format, is_parquet_path, read_record, read_record_with, write_record,
    write_records,
};
pub use record::{Channel, Experiments, Metadata, Record};
pub use recorder::Recorder;
