//! `rotorsid._rotorsid`: the native half of the Python package `rotorsid`.
//!
//! Every function takes the command's options as the CLI's own flags
//! (`["--wind=8.0", ...]`, built by `rotorsid/__init__.py` from keyword
//! arguments), parses them with the CLI's clap definitions and returns the
//! JSON text that `rotorsid <command> --json` writes, computed by the same
//! code (`rotorsid_cli::api`): the Python dicts are the CLI's documents,
//! number for number. Records come in as numpy columns and go out as one
//! numpy array that owns the Rust buffer (no copy).
//!
//! The GIL is released while a command computes. Errors: `OSError` when a
//! file could not be read or written, `ValueError` for everything else, with
//! the CLI's message (the chain of causes joined by ": ").

use std::path::PathBuf;

use numpy::{PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use rotorsid_capture::{Channel, CsvParams, Record};

/// The Python exception for an error of the CLI: `OSError` when its cause is
/// an operating-system error on a file, else `ValueError`.
fn to_py_err(e: anyhow::Error) -> PyErr {
    let msg = format!("{e:#}");
    let io = e.chain().any(|c| {
        c.is::<std::io::Error>()
            || matches!(
                c.downcast_ref::<rotorsid_capture::Error>(),
                Some(rotorsid_capture::Error::Io { .. })
            )
    });
    if io {
        PyOSError::new_err(msg)
    } else {
        PyValueError::new_err(msg)
    }
}

/// One record from Python: channel names, units (None: none), sample interval dt [s],
/// start time t0 [s] and one 1-D float64 array per channel.
type RecordIn<'py> = (
    Vec<String>,
    Vec<Option<String>>,
    f64,
    f64,
    Vec<PyReadonlyArray1<'py, f64>>,
);

/// A capture record from numpy columns (one copy, into the sample-major
/// layout the identification reads), checked by `Record::new`.
fn record_from_columns(index: usize, input: &RecordIn<'_>) -> PyResult<Record> {
    let (names, units, dt, t0, columns) = input;
    let bad = |reason: String| PyValueError::new_err(format!("record {}: {reason}", index + 1));
    if names.len() != columns.len() || units.len() != columns.len() {
        return Err(bad(format!(
            "{} names and {} units for {} channels",
            names.len(),
            units.len(),
            columns.len()
        )));
    }
    let views: Vec<_> = columns.iter().map(|c| c.as_array()).collect();
    let n_samples = views.first().map_or(0, |v| v.len());
    if let Some((j, v)) = views.iter().enumerate().find(|(_, v)| v.len() != n_samples) {
        return Err(bad(format!(
            "channel `{}` has {} samples, `{}` has {n_samples}",
            names[j],
            v.len(),
            names[0]
        )));
    }
    let mut values = Vec::with_capacity(n_samples * views.len());
    for k in 0..n_samples {
        values.extend(views.iter().map(|v| v[k]));
    }
    let channels = names
        .iter()
        .zip(units)
        .map(|(n, u)| match u {
            Some(u) => Channel::new(n.as_str(), u.as_str()),
            None => Channel::unitless(n.as_str()),
        })
        .collect();
    Record::from_sample_major(channels, *dt, *t0, values).map_err(|e| bad(e.to_string()))
}

/// `rotorsid identify OPTIONS` on records given as numpy columns: the JSON
/// text of `--json`.
#[pyfunction]
fn identify_json(
    py: Python<'_>,
    options: Vec<String>,
    records: Vec<RecordIn<'_>>,
) -> PyResult<String> {
    let records = records
        .iter()
        .enumerate()
        .map(|(i, r)| record_from_columns(i, r))
        .collect::<PyResult<Vec<_>>>()?;
    py.detach(|| rotorsid_cli::api::identify(&options, records))
        .map_err(to_py_err)
}

/// `rotorsid linearize OPTIONS`: the JSON text of `--json`.
#[pyfunction]
fn linearize_json(py: Python<'_>, options: Vec<String>) -> PyResult<String> {
    py.detach(|| rotorsid_cli::api::linearize(&options))
        .map_err(to_py_err)
}

/// `rotorsid bem OPTIONS`: the JSON text of `--json`.
#[pyfunction]
fn bem_json(py: Python<'_>, options: Vec<String>) -> PyResult<String> {
    py.detach(|| rotorsid_cli::api::bem(&options))
        .map_err(to_py_err)
}

/// `rotorsid floquet OPTIONS`: the JSON text of `--json`.
#[pyfunction]
fn floquet_json(py: Python<'_>, options: Vec<String>) -> PyResult<String> {
    py.detach(|| rotorsid_cli::api::floquet(&options))
        .map_err(to_py_err)
}

/// `rotorsid analyze OPTIONS`: the text of its `summary.json`.
#[pyfunction]
fn analyze_json(py: Python<'_>, options: Vec<String>) -> PyResult<String> {
    py.detach(|| rotorsid_cli::api::analyze(&options))
        .map_err(to_py_err)
}

/// A record for Python: channel names, units, dt [s], t0 [s], the
/// `n_samples × n_channels` samples (a numpy array owning the Rust buffer),
/// the metadata as JSON text and the source path.
type RecordOut<'py> = (
    Vec<String>,
    Vec<Option<String>>,
    f64,
    f64,
    Bound<'py, PyArray2<f64>>,
    String,
    Option<String>,
);

/// A record handed to numpy without copying its samples.
fn record_out(py: Python<'_>, record: Record) -> PyResult<RecordOut<'_>> {
    let names = record.channels().iter().map(|c| c.name.clone()).collect();
    let units = record.channels().iter().map(|c| c.unit.clone()).collect();
    let metadata = serde_json::to_string(&record.metadata)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let source = record.source().map(|p| p.display().to_string());
    let (dt, t0) = (record.dt(), record.t0());
    let samples = PyArray2::from_owned_array(py, record.into_data());
    Ok((names, units, dt, t0, samples, metadata, source))
}

/// Read a record file in any format the CLI reads (rotorsid CSV with its
/// JSON sidecar, delimited text, OpenFAST `.out`/`.outb`, HAWC2 `.sel`).
#[pyfunction]
fn read_record(py: Python<'_>, path: PathBuf, time_tolerance: f64) -> PyResult<RecordOut<'_>> {
    let record = py
        .detach(|| rotorsid_capture::read_record_with(&path, &CsvParams { time_tolerance }))
        .map_err(|e| to_py_err(e.into()))?;
    record_out(py, record)
}

/// `rotorsid simulate --blade ... OPTIONS`: the record it writes as CSV.
#[pyfunction]
fn simulate(py: Python<'_>, options: Vec<String>) -> PyResult<RecordOut<'_>> {
    let record = py
        .detach(|| rotorsid_cli::api::simulate(&options))
        .map_err(to_py_err)?;
    record_out(py, record)
}

/// The native module.
#[pymodule]
fn _rotorsid(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(identify_json, m)?)?;
    m.add_function(wrap_pyfunction!(linearize_json, m)?)?;
    m.add_function(wrap_pyfunction!(bem_json, m)?)?;
    m.add_function(wrap_pyfunction!(floquet_json, m)?)?;
    m.add_function(wrap_pyfunction!(analyze_json, m)?)?;
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
