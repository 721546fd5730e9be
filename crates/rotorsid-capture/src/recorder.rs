//! `Recorder`: fill a [`Record`] from a running simulation, one sample per call.

use crate::record::check_channel_names;
use crate::{Channel, Error, Record};

/// Collects samples from a running simulation into a [`Record`].
///
/// The buffer is reserved from the expected number of samples, so `push`
/// does not allocate until that number is exceeded (and then grows
/// amortized). Meant for the observer closure of
/// `rotorsid_integrate::rk4_integrate`:
///
/// ```
/// use rotorsid_capture::{Channel, Recorder};
///
/// let dt = 1e-3;
/// let mut recorder = Recorder::new(vec![Channel::new("q", "rad")], dt, 0.0, 11).unwrap();
/// for k in 0..11 {
///     let t = k as f64 * dt;
///     recorder.push(t, &[(10.0 * t).cos()]);
/// }
/// let record = recorder.finish().unwrap();
/// assert_eq!(record.n_samples(), 11);
/// ```
#[derive(Debug, Clone)]
pub struct Recorder {
    channels: Vec<Channel>,
    dt: f64,
    t0: f64,
    values: Vec<f64>,
}

impl Recorder {
    /// A recorder for `channels` sampled every `dt` [s] from `t0` [s],
    /// reserving room for `expected_samples` samples.
    pub fn new(
        channels: Vec<Channel>,
        dt: f64,
        t0: f64,
        expected_samples: usize,
    ) -> Result<Self, Error> {
        check_channel_names(&channels)
            .map_err(|reason| Error::InvalidRecord { file: None, reason })?;
        if !(dt.is_finite() && dt > 0.0 && t0.is_finite()) {
            return Err(Error::InvalidRecord {
                file: None,
                reason: format!("dt = {dt} must be finite and > 0 and t0 = {t0} finite"),
            });
        }
        let values = Vec::with_capacity(expected_samples * channels.len());
        Ok(Recorder {
            channels,
            dt,
            t0,
            values,
        })
    }

    /// Number of samples pushed so far.
    pub fn len(&self) -> usize {
        self.values.len() / self.channels.len()
    }

    /// Whether no sample was pushed yet.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    fn check_time(&self, t: f64) {
        let expected = self.t0 + self.len() as f64 * self.dt;
        assert!(
            (t - expected).abs() <= 1e-6 * self.dt + 1e-12 * expected.abs(),
            "Recorder: sample {} pushed at t = {t} s, expected {expected} s (dt = {} s)",
            self.len(),
            self.dt
        );
    }

    /// Append one sample taken at time `t` [s] (must be `t0 + len·dt`;
    /// checked); `x` holds one value per channel.
    pub fn push(&mut self, t: f64, x: &[f64]) {
        assert_eq!(
            x.len(),
            self.channels.len(),
            "Recorder::push: {} values for {} channels",
            x.len(),
            self.channels.len()
        );
        self.check_time(t);
        self.values.extend_from_slice(x);
    }

    /// Append one sample taken at time `t` [s], letting `fill` write the
    /// values into the new row (e.g. a selection of states, or outputs
    /// computed from the state) without a temporary buffer.
    pub fn push_with(&mut self, t: f64, fill: impl FnOnce(&mut [f64])) {
        self.check_time(t);
        let start = self.values.len();
        self.values.resize(start + self.channels.len(), 0.0);
        fill(&mut self.values[start..]);
    }

    /// The record (fails on a non-finite value or no sample).
    pub fn finish(self) -> Result<Record, Error> {
        Record::from_sample_major(self.channels, self.dt, self.t0, self.values)
    }
}
