//! `Record` (one uniformly sampled multichannel time series) and its operations.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use ndarray::{Array2, ArrayView1, ArrayView2, Axis, Slice};
use serde::{Deserialize, Serialize};

use crate::Error;

/// One channel of a record: a name and an optional unit.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Channel {
    /// Channel name (non-empty, unique within a record, never `time`).
    pub name: String,
    /// Unit as written in the CSV header (`q1 [rad]` has unit `rad`), if any.
    pub unit: Option<String>,
}

impl Channel {
    /// A channel with a name and a unit.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        let unit = unit.into();
        Channel {
            name: name.into(),
            unit: if unit.is_empty() { None } else { Some(unit) },
        }
    }

    /// A channel without a unit.
    pub fn unitless(name: impl Into<String>) -> Self {
        Channel {
            name: name.into(),
            unit: None,
        }
    }
}

/// Free-form metadata kept beside the samples (written to the JSON sidecar).
pub type Metadata = BTreeMap<String, serde_json::Value>;

/// A uniformly sampled multichannel time series.
///
/// Sample `k` is taken at time `t0 + k dt`. The samples are stored as an
/// `n_samples × n_channels` array in standard (row-major) layout, so that the
/// flat slice [`Record::as_slice`] holds sample 0 (all channels), then
/// sample 1, ...; read as a column-major matrix it is the
/// `n_channels × n_samples` "column-sample" matrix of the identification.
///
/// Invariants (checked by [`Record::new`]): at least one sample and one
/// channel, unique non-empty channel names (none called `time`), a finite
/// sample interval `dt > 0`, a finite `t0` and finite samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    channels: Vec<Channel>,
    dt: f64,
    t0: f64,
    data: Array2<f64>,
    /// Free-form metadata (source, wind speed, ...), kept in the JSON sidecar.
    pub metadata: Metadata,
    source: Option<PathBuf>,
}

/// Check channel names: non-empty, unique, not `time`.
pub(crate) fn check_channel_names(channels: &[Channel]) -> Result<(), String> {
    if channels.is_empty() {
        return Err("no channels".into());
    }
    let mut seen = HashMap::new();
    for (j, c) in channels.iter().enumerate() {
        if c.name.trim().is_empty() {
            return Err(format!("channel {} has an empty name", j + 1));
        }
        if c.name == "time" {
            return Err("a channel may not be called `time`".into());
        }
        if let Some(first) = seen.insert(c.name.as_str(), j) {
            return Err(format!(
                "duplicated channel name `{}` (channels {} and {})",
                c.name,
                first + 1,
                j + 1
            ));
        }
    }
    Ok(())
}

impl Record {
    /// Build a record from channels, sample interval `dt` [s], start time
    /// `t0` [s] and an `n_samples × n_channels` array.
    pub fn new(channels: Vec<Channel>, dt: f64, t0: f64, data: Array2<f64>) -> Result<Self, Error> {
        let invalid = |reason: String| Error::InvalidRecord { file: None, reason };
        check_channel_names(&channels).map_err(invalid)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid(format!(
                "sample interval dt = {dt} must be finite and > 0"
            )));
        }
        if !t0.is_finite() {
            return Err(invalid(format!("start time t0 = {t0} must be finite")));
        }
        if data.ncols() != channels.len() {
            return Err(invalid(format!(
                "data has {} columns for {} channels",
                data.ncols(),
                channels.len()
            )));
        }
        if data.nrows() == 0 {
            return Err(invalid("no samples".into()));
        }
        if let Some(((k, j), v)) = data.indexed_iter().find(|(_, v)| !v.is_finite()) {
            return Err(invalid(format!(
                "non-finite value {v} at sample {k}, channel `{}`",
                channels[j].name
            )));
        }
        let data = if data.is_standard_layout() {
            data
        } else {
            data.as_standard_layout().into_owned()
        };
        Ok(Record {
            channels,
            dt,
            t0,
            data,
            metadata: Metadata::new(),
            source: None,
        })
    }

    /// Build a record from a flat sample-major buffer (`n_samples * n_channels`
    /// values: sample 0, sample 1, ...).
    pub fn from_sample_major(
        channels: Vec<Channel>,
        dt: f64,
        t0: f64,
        values: Vec<f64>,
    ) -> Result<Self, Error> {
        let n_channels = channels.len().max(1);
        if !values.len().is_multiple_of(n_channels) {
            return Err(Error::InvalidRecord {
                file: None,
                reason: format!(
                    "{} values is not a whole number of samples of {} channels",
                    values.len(),
                    n_channels
                ),
            });
        }
        let n_samples = values.len() / n_channels;
        let data = Array2::from_shape_vec((n_samples, channels.len()), values).map_err(|e| {
            Error::InvalidRecord {
                file: None,
                reason: e.to_string(),
            }
        })?;
        Record::new(channels, dt, t0, data)
    }

    /// The `n_samples × n_channels` samples (standard layout), taking the
    /// record apart without a copy.
    pub fn into_data(self) -> Array2<f64> {
        self.data
    }

    /// The channels, in column order.
    pub fn channels(&self) -> &[Channel] {
        &self.channels
    }

    /// The channel names, in column order.
    pub fn channel_names(&self) -> Vec<&str> {
        self.channels.iter().map(|c| c.name.as_str()).collect()
    }

    /// Sample interval [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of sample 0 [s].
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Time of sample `k` [s]: `t0 + k dt`.
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.dt
    }

    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.data.nrows()
    }

    /// Number of channels.
    pub fn n_channels(&self) -> usize {
        self.data.ncols()
    }

    /// The samples, `n_samples × n_channels`.
    pub fn data(&self) -> ArrayView2<'_, f64> {
        self.data.view()
    }

    /// The samples, mutable (for the preprocessing in place).
    pub(crate) fn data_mut(&mut self) -> ndarray::ArrayViewMut2<'_, f64> {
        self.data.view_mut()
    }

    /// The samples as one flat sample-major slice (sample 0, sample 1, ...).
    pub fn as_slice(&self) -> &[f64] {
        self.data
            .as_slice()
            .expect("Record keeps its data in standard layout")
    }

    /// Sample `k` (all channels).
    pub fn sample(&self, k: usize) -> &[f64] {
        let n = self.n_channels();
        &self.as_slice()[k * n..(k + 1) * n]
    }

    /// The file this record was read from, if any (used in error messages).
    pub fn source(&self) -> Option<&Path> {
        self.source.as_deref()
    }

    /// Set the file this record is said to come from.
    pub fn with_source(mut self, source: Option<PathBuf>) -> Self {
        self.source = source;
        self
    }

    /// Column index of the channel `name`.
    pub fn channel_index(&self, name: &str) -> Result<usize, Error> {
        self.channels
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| Error::UnknownChannel {
                file: self.source.clone(),
                name: name.to_string(),
                available: self.channels.iter().map(|c| c.name.clone()).collect(),
            })
    }

    /// The samples of channel `name`.
    pub fn channel(&self, name: &str) -> Result<ArrayView1<'_, f64>, Error> {
        let j = self.channel_index(name)?;
        Ok(self.data.column(j))
    }

    /// Subtract each channel's mean in place; returns the means removed.
    pub fn remove_mean(&mut self) -> Vec<f64> {
        let means: Vec<f64> = self
            .data
            .mean_axis(Axis(0))
            .expect("a record has at least one sample")
            .to_vec();
        for mut row in self.data.rows_mut() {
            for (v, m) in row.iter_mut().zip(&means) {
                *v -= m;
            }
        }
        means
    }

    /// Map this record's channels to the reference's columns (by name).
    fn reference_columns(&self, reference: &Record) -> Result<Vec<usize>, Error> {
        self.channels
            .iter()
            .map(|c| reference.channel_index(&c.name))
            .collect()
    }

    fn check_same_dt(&self, reference: &Record) -> Result<(), Error> {
        if ((self.dt - reference.dt) / self.dt).abs() > 1e-9 {
            return Err(Error::Mismatch {
                reason: format!(
                    "sample interval {} s differs from the reference's {} s",
                    self.dt, reference.dt
                ),
            });
        }
        Ok(())
    }

    /// The whole number of samples from the reference's start to this
    /// record's (same `dt`, and `t0` on the reference's grid to 1e-6 dt);
    /// `whose` names the reference in the error.
    fn grid_offset(&self, reference: &Record, whose: &str) -> Result<f64, Error> {
        self.check_same_dt(reference)?;
        let offset = (self.t0 - reference.t0) / self.dt;
        let offset_round = offset.round();
        if (offset - offset_round).abs() > 1e-6 {
            return Err(Error::Mismatch {
                reason: format!(
                    "start time {} s is not on the {whose} sample grid (t0 = {} s, dt = {} s)",
                    self.t0, reference.t0, reference.dt
                ),
            });
        }
        Ok(offset_round)
    }

    /// Subtract a reference in place, giving the perturbation `x − x_ref`.
    ///
    /// Channels are matched by name (the reference may have more). A
    /// reference with one sample is a steady state, subtracted from every
    /// sample. Otherwise the reference must have the same `dt` and cover
    /// this record's time span; sample `k` (time `t`) has the reference
    /// sample at the same time subtracted (times must fall on the same grid
    /// to within 1e-6 dt).
    pub fn subtract(&mut self, reference: &Record) -> Result<(), Error> {
        let cols = self.reference_columns(reference)?;
        if reference.n_samples() == 1 {
            let r = reference.sample(0);
            for mut row in self.data.rows_mut() {
                for (v, &j) in row.iter_mut().zip(&cols) {
                    *v -= r[j];
                }
            }
            return Ok(());
        }
        let offset_round = self.grid_offset(reference, "reference's")?;
        if offset_round < 0.0 || offset_round as usize + self.n_samples() > reference.n_samples() {
            return Err(Error::Mismatch {
                reason: format!(
                    "reference covers {} s to {} s, record needs {} s to {} s",
                    reference.t0,
                    reference.time(reference.n_samples() - 1),
                    self.t0,
                    self.time(self.n_samples() - 1)
                ),
            });
        }
        let offset = offset_round as usize;
        for (k, mut row) in self.data.rows_mut().into_iter().enumerate() {
            let r = reference.sample(k + offset);
            for (v, &j) in row.iter_mut().zip(&cols) {
                *v -= r[j];
            }
        }
        Ok(())
    }

    /// Subtract a periodic steady response in place.
    ///
    /// `period` holds exactly one period (`P` samples, the first at its
    /// `t0`, same `dt`); the sample of this record at time `t` has the
    /// period sample `round((t − period.t0)/dt) mod P` subtracted, i.e. the
    /// steady response at the same azimuth.
    pub fn subtract_periodic(&mut self, period: &Record) -> Result<(), Error> {
        let cols = self.reference_columns(period)?;
        let offset_round = self.grid_offset(period, "period's")?;
        let p = period.n_samples() as i64;
        let offset = offset_round as i64;
        for (k, mut row) in self.data.rows_mut().into_iter().enumerate() {
            let idx = (offset + k as i64).rem_euclid(p) as usize;
            let r = period.sample(idx);
            for (v, &j) in row.iter_mut().zip(&cols) {
                *v -= r[j];
            }
        }
        Ok(())
    }

    /// The samples with `t_start ≤ t ≤ t_end` [s] (to within half a sample
    /// interval of rounding), as a new record.
    pub fn trim(&self, t_start: f64, t_end: f64) -> Result<Record, Error> {
        let k0 = ((t_start - self.t0) / self.dt - 1e-9).ceil().max(0.0);
        let k1 = ((t_end - self.t0) / self.dt + 1e-9).floor();
        let last = (self.n_samples() - 1) as f64;
        if !(k0 <= k1) || k1 < 0.0 || k0 > last {
            return Err(Error::InvalidRecord {
                file: self.source.clone(),
                reason: format!(
                    "time window [{t_start}, {t_end}] s holds no sample (record spans {} s to {} s)",
                    self.t0,
                    self.time(self.n_samples() - 1)
                ),
            });
        }
        let k0 = k0 as usize;
        let k1 = (k1.min(last)) as usize;
        Ok(Record {
            channels: self.channels.clone(),
            dt: self.dt,
            t0: self.time(k0),
            data: self
                .data
                .slice_axis(Axis(0), Slice::from(k0..k1 + 1))
                .to_owned(),
            metadata: self.metadata.clone(),
            source: self.source.clone(),
        })
    }

    /// The samples `k_start..k_end` (sample indices, end excluded) as a new record.
    pub fn slice_samples(&self, k_start: usize, k_end: usize) -> Record {
        assert!(
            k_start < k_end && k_end <= self.n_samples(),
            "slice_samples({k_start}, {k_end}) out of 0..{}",
            self.n_samples()
        );
        Record {
            channels: self.channels.clone(),
            dt: self.dt,
            t0: self.time(k_start),
            data: self
                .data
                .slice_axis(Axis(0), Slice::from(k_start..k_end))
                .to_owned(),
            metadata: self.metadata.clone(),
            source: self.source.clone(),
        }
    }

    /// The channels `names`, in that order, as a new record.
    pub fn select(&self, names: &[&str]) -> Result<Record, Error> {
        let cols = names
            .iter()
            .map(|n| self.channel_index(n))
            .collect::<Result<Vec<_>, _>>()?;
        let channels: Vec<Channel> = cols.iter().map(|&j| self.channels[j].clone()).collect();
        check_channel_names(&channels).map_err(|reason| Error::InvalidRecord {
            file: self.source.clone(),
            reason,
        })?;
        let n = cols.len();
        let mut values = Vec::with_capacity(self.n_samples() * n);
        for k in 0..self.n_samples() {
            let row = self.sample(k);
            values.extend(cols.iter().map(|&j| row[j]));
        }
        Ok(Record {
            channels,
            dt: self.dt,
            t0: self.t0,
            data: Array2::from_shape_vec((self.n_samples(), n), values)
                .expect("shape matches by construction"),
            metadata: self.metadata.clone(),
            source: self.source.clone(),
        })
    }
}

/// Several records of the same channels and sample interval (several
/// experiments), identified together.
///
/// Stacking keeps the records apart: the identification pairs
/// `(x_k, x_{k+1})` are taken within each record only
/// ([`Experiments::pair_count`] = Σ (n_samples − 1)), never across the end
/// of one record and the start of the next.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiments {
    records: Vec<Record>,
}

impl Experiments {
    /// Stack records: all must have the same channel names in the same order
    /// and the same `dt` (to 1e-9 relative), and at least two samples each.
    pub fn new(records: Vec<Record>) -> Result<Self, Error> {
        let Some(first) = records.first() else {
            return Err(Error::Mismatch {
                reason: "no records to stack".into(),
            });
        };
        let names = first.channel_names();
        for (i, r) in records.iter().enumerate() {
            let what = r
                .source()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| format!("record {}", i + 1));
            if r.channel_names() != names {
                return Err(Error::Mismatch {
                    reason: format!(
                        "{what} has channels [{}], the first record [{}]",
                        r.channel_names().join(", "),
                        names.join(", ")
                    ),
                });
            }
            if ((r.dt() - first.dt()) / first.dt()).abs() > 1e-9 {
                return Err(Error::Mismatch {
                    reason: format!(
                        "{what} has dt = {} s, the first record {} s",
                        r.dt(),
                        first.dt()
                    ),
                });
            }
            if r.n_samples() < 2 {
                return Err(Error::Mismatch {
                    reason: format!("{what} has {} sample(s): at least 2 needed", r.n_samples()),
                });
            }
        }
        Ok(Experiments { records })
    }

    /// The records.
    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// Number of records.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Always false (an `Experiments` holds at least one record).
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// The common channels.
    pub fn channels(&self) -> &[Channel] {
        self.records[0].channels()
    }

    /// The common sample interval [s] (of the first record).
    pub fn dt(&self) -> f64 {
        self.records[0].dt()
    }

    /// Number of `(x_k, x_{k+1})` pairs: Σ over records of (n_samples − 1).
    pub fn pair_count(&self) -> usize {
        self.records.iter().map(|r| r.n_samples() - 1).sum()
    }

    /// Apply [`Record::select`] to every record.
    pub fn select(&self, names: &[&str]) -> Result<Experiments, Error> {
        Ok(Experiments {
            records: self
                .records
                .iter()
                .map(|r| r.select(names))
                .collect::<Result<_, _>>()?,
        })
    }

    /// Apply [`Record::remove_mean`] to every record (each its own mean).
    pub fn remove_mean(&mut self) {
        for r in &mut self.records {
            r.remove_mean();
        }
    }

    /// Give back the records.
    pub fn into_records(self) -> Vec<Record> {
        self.records
    }
}
