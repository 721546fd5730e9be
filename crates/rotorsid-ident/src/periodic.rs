//! Periodic identification: one discrete state matrix `A_k` per azimuth step (reference study, eqs. 3–5).
//!
//! A linear time-periodic system sampled `N` times per period obeys
//! `x(k+1+iN) = A_k x(k+iN)`, `k = 0..N−1`. For each azimuth step `k` the
//! columns of every period `i` of every record (experiment) are gathered:
//!
//! ```text
//! X̄_k = [x(k), x(k+N), ..., x(k+nN)]      Ȳ_k = [x(k+1), x(k+1+N), ..., x(k+1+nN)]
//! Ȳ_k = A_k X̄_k    ⇒    A_k = Ȳ_k X̄_kᵀ (X̄_k X̄_kᵀ)⁻¹      (least squares)
//! ```
//!
//! solved stably by the workspace's one least-squares kernel
//! ([`crate::least_squares_segments`]: a QR of the data `X̄_kᵀ`, never the
//! explicit inverse of `X̄_k X̄_kᵀ`), on strided views of the records (no
//! copy of the data). Each `A_k` needs at least as many
//! independent columns as there are states; too little data is an error that
//! says how many periods per record, or how many records, are needed.
//! Records need not start at azimuth step 0 ([`PeriodicSeries::first_azimuth_step`],
//! found with [`period_from_azimuth`] from an azimuth channel), and no
//! `(x(k), x(k+1))` pair spans two records.

use faer::{Mat, MatRef};

use rotorsid_capture::Record;

use crate::{LeastSquares, LsqParams, SolveRoute, least_squares_segments};

/// One record (experiment) of state samples for periodic identification.
#[derive(Debug, Clone, Copy)]
pub struct PeriodicSeries<'a> {
    /// State samples, sample-major: `samples[s * n_states + i]` is state `i` at sample `s`.
    pub samples: &'a [f64],
    /// Azimuth step `k` (in `0..N`) of the first sample.
    pub first_azimuth_step: usize,
}

/// Knobs of [`identify_periodic`]; no silent defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicParams {
    /// Samples per period `N`.
    pub period_samples: usize,
    /// The least-squares solve of every `A_k` (method, the largest acceptable
    /// condition number of `X̄_k`, an optional truncated-SVD rank).
    pub lsq: LsqParams,
}

/// An identified discrete periodic model `x(k+1) = A_k x(k)`.
#[derive(Debug, Clone)]
pub struct PeriodicModel {
    /// `A_k` for `k = 0..N` (each `n × n`).
    pub a: Vec<Mat<f64>>,
    /// State names, in state order.
    pub states: Vec<String>,
    /// Number of columns (period pairs) used for each `A_k`.
    pub columns: Vec<usize>,
    /// Condition number of each `X̄_k`.
    pub condition_numbers: Vec<f64>,
    /// Smallest singular value of each `X̄_k`.
    pub min_singular_values: Vec<f64>,
    /// The solve route taken for each `A_k`.
    pub routes: Vec<SolveRoute>,
}

impl PeriodicModel {
    /// Samples per period `N`.
    pub fn period_samples(&self) -> usize {
        self.a.len()
    }
    /// Number of states `n`.
    pub fn n_states(&self) -> usize {
        self.states.len()
    }
    /// Largest condition number over the azimuth steps.
    pub fn max_condition_number(&self) -> f64 {
        self.condition_numbers
            .iter()
            .fold(0.0, |m: f64, &c| m.max(c))
    }
}

/// The period of a record found from its azimuth channel.
#[derive(Debug, Clone, PartialEq)]
pub struct AzimuthPeriod {
    /// Samples per revolution `N` (rounded).
    pub period_samples: usize,
    /// `2π / Δψ` before rounding.
    pub samples_per_revolution: f64,
    /// Azimuth step of the first sample (`round(ψ(0) / Δψ) mod N`).
    pub first_azimuth_step: usize,
}

/// Errors of the periodic identification.
#[derive(Debug, thiserror::Error)]
pub enum PeriodicError {
    /// No states or no records.
    #[error("periodic identification needs at least one state and one record")]
    Empty,
    /// Parameters not usable.
    #[error("invalid periodic-identification parameters: {0}")]
    InvalidParams(String),
    /// A record's sample count is not a multiple of the number of states.
    #[error("record {record}: {len} values is not a whole number of samples of {n_states} states")]
    RaggedRecord {
        /// Record index.
        record: usize,
        /// Length of its sample slice.
        len: usize,
        /// States per sample.
        n_states: usize,
    },
    /// A non-finite sample.
    #[error("record {record}: state '{state}' at sample {sample} is not finite ({value})")]
    NonFinite {
        /// Record index.
        record: usize,
        /// Sample index.
        sample: usize,
        /// State name.
        state: String,
        /// The value.
        value: f64,
    },
    /// Fewer columns than states for some azimuth step.
    #[error(
        "too little data for periodic identification: azimuth step {azimuth_step} has {columns} \
         column(s) from {n_records} record(s) but {n_states} states need at least {n_states}; \
         {advice}"
    )]
    InsufficientData {
        /// The first azimuth step short of columns.
        azimuth_step: usize,
        /// Its column count.
        columns: usize,
        /// Number of states.
        n_states: usize,
        /// Number of records given.
        n_records: usize,
        /// Samples per period.
        period_samples: usize,
        /// Complete periods each record needs with the present number of records
        /// (a record of `P N + 1` samples gives `P` columns to every azimuth step).
        periods_needed_per_record: usize,
        /// Records needed with the present (shortest) record length; `None`
        /// when the shortest record is not longer than one period.
        records_needed: Option<usize>,
        /// The sentence that says it.
        advice: String,
    },
    /// The least-squares solve of some `A_k` failed (near-singular data, naming the states).
    #[error("azimuth step {azimuth_step}: {source}; add records with different initial conditions")]
    LeastSquares {
        /// The azimuth step.
        azimuth_step: usize,
        /// The kernel's error.
        source: crate::Error,
    },
    /// The azimuth channel does not give a usable period.
    #[error("azimuth channel: {0}")]
    Azimuth(String),
    /// A record problem (unknown channel ...), with the file where known.
    #[error(transparent)]
    Capture(#[from] rotorsid_capture::Error),
}

/// Where the period of the records comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PeriodSource<'a> {
    /// `N` samples per period, every record starting at azimuth step 0.
    Samples(usize),
    /// Found from an azimuth channel of each record (unit `deg`, `degree`,
    /// `degrees` or `°` for degrees, otherwise radians), which also gives each
    /// record's starting azimuth step; `N = 2π/Δψ` must be a whole number to
    /// within `integer_tolerance` (relative).
    Azimuth {
        /// Name of the azimuth channel.
        channel: &'a str,
        /// Relative tolerance on the whole number of samples per revolution.
        integer_tolerance: f64,
    },
}

/// Records prepared for [`identify_periodic`]: the state channels selected,
/// the period and each record's starting azimuth step.
#[derive(Debug, Clone)]
pub struct PeriodicRecords {
    /// The records reduced to the state channels, in state order.
    pub records: Vec<Record>,
    /// Samples per period `N`.
    pub period_samples: usize,
    /// Azimuth step of each record's first sample.
    pub first_azimuth_steps: Vec<usize>,
    /// Sample interval shared by the records [s].
    pub dt: f64,
}

impl PeriodicRecords {
    /// The records as [`PeriodicSeries`] views.
    pub fn series(&self) -> Vec<PeriodicSeries<'_>> {
        self.records
            .iter()
            .zip(&self.first_azimuth_steps)
            .map(|(r, &k0)| PeriodicSeries {
                samples: r.as_slice(),
                first_azimuth_step: k0,
            })
            .collect()
    }
}

/// Select the state channels of every record and find the period.
///
/// Errors: an unknown channel (naming the file and the channels there are),
/// records with different sample intervals, an azimuth channel without a
/// whole number of samples per revolution, or records whose azimuth channels
/// disagree on `N`.
pub fn prepare_periodic(
    records: &[Record],
    states: &[&str],
    source: PeriodSource<'_>,
) -> Result<PeriodicRecords, PeriodicError> {
    let first = records.first().ok_or(PeriodicError::Empty)?;
    if states.is_empty() {
        return Err(PeriodicError::Empty);
    }
    let dt = first.dt();
    let name = |r: &Record| {
        r.source()
            .map_or_else(|| "<record>".to_string(), |p| p.display().to_string())
    };
    for r in records {
        if ((r.dt() - dt) / dt).abs() > 1e-9 {
            return Err(PeriodicError::InvalidParams(format!(
                "{}: sample interval {} s differs from {} s of {}",
                name(r),
                r.dt(),
                dt,
                name(first)
            )));
        }
    }
    let (period_samples, first_azimuth_steps) = match source {
        PeriodSource::Samples(n) => {
            if n < 2 {
                return Err(PeriodicError::InvalidParams(format!(
                    "period_samples = {n} must be >= 2"
                )));
            }
            (n, vec![0; records.len()])
        }
        PeriodSource::Azimuth {
            channel,
            integer_tolerance,
        } => {
            let mut n_per = None;
            let mut steps = Vec::with_capacity(records.len());
            for r in records {
                let j = r.channel_index(channel)?;
                let unit = r.channels()[j].unit.as_deref().unwrap_or("rad");
                let scale = match unit.trim().to_ascii_lowercase().as_str() {
                    "deg" | "degree" | "degrees" | "°" => std::f64::consts::PI / 180.0,
                    _ => 1.0,
                };
                let psi: Vec<f64> = r.channel(channel)?.iter().map(|v| v * scale).collect();
                let p = period_from_azimuth(&psi, integer_tolerance).map_err(|e| match e {
                    PeriodicError::Azimuth(m) => {
                        PeriodicError::Azimuth(format!("{} channel '{channel}': {m}", name(r)))
                    }
                    other => other,
                })?;
                match n_per {
                    None => n_per = Some(p.period_samples),
                    Some(n) if n != p.period_samples => {
                        return Err(PeriodicError::Azimuth(format!(
                            "{}: {} samples per revolution, but {} in {}",
                            name(r),
                            p.period_samples,
                            n,
                            name(first)
                        )));
                    }
                    Some(_) => {}
                }
                steps.push(p.first_azimuth_step);
            }
            (n_per.expect("at least one record"), steps)
        }
    };
    let selected = records
        .iter()
        .map(|r| r.select(states))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PeriodicRecords {
        records: selected,
        period_samples,
        first_azimuth_steps,
        dt,
    })
}

/// Indices `s` (sample of the pair `(s, s+1)`) of one record that belong to azimuth step `k`.
fn pair_indices(
    n_samples: usize,
    first: usize,
    n_per: usize,
    k: usize,
) -> impl Iterator<Item = usize> {
    let s0 = (k + n_per - first % n_per) % n_per;
    (s0..n_samples.saturating_sub(1)).step_by(n_per)
}

/// Identify one `A_k` per azimuth step from one or more records.
///
/// `states` names the `n` states (in the order of the samples); `params`
/// gives `N` and the conditioning limit. Errors: [`PeriodicError::InsufficientData`]
/// (with how much data is needed), [`PeriodicError::NearSingular`],
/// [`PeriodicError::NonFinite`], [`PeriodicError::RaggedRecord`].
pub fn identify_periodic(
    series: &[PeriodicSeries<'_>],
    states: &[String],
    params: &PeriodicParams,
) -> Result<PeriodicModel, PeriodicError> {
    let n = states.len();
    if n == 0 || series.is_empty() {
        return Err(PeriodicError::Empty);
    }
    let n_per = params.period_samples;
    if n_per == 0 {
        return Err(PeriodicError::InvalidParams(
            "period_samples must be >= 1".into(),
        ));
    }
    for (r, s) in series.iter().enumerate() {
        if !s.samples.len().is_multiple_of(n) {
            return Err(PeriodicError::RaggedRecord {
                record: r,
                len: s.samples.len(),
                n_states: n,
            });
        }
        if s.first_azimuth_step >= n_per {
            return Err(PeriodicError::InvalidParams(format!(
                "record {r}: first_azimuth_step {} must be < period_samples {n_per}",
                s.first_azimuth_step
            )));
        }
        if let Some(idx) = s.samples.iter().position(|v| !v.is_finite()) {
            return Err(PeriodicError::NonFinite {
                record: r,
                sample: idx / n,
                state: states[idx % n].clone(),
                value: s.samples[idx],
            });
        }
    }

    // Columns per azimuth step, and the data-shortage diagnosis.
    let lens: Vec<usize> = series.iter().map(|s| s.samples.len() / n).collect();
    let columns: Vec<usize> = (0..n_per)
        .map(|k| {
            series
                .iter()
                .zip(&lens)
                .map(|(s, &len)| pair_indices(len, s.first_azimuth_step, n_per, k).count())
                .sum()
        })
        .collect();
    if let Some((k, &c)) = columns.iter().enumerate().find(|&(_, &c)| c < n) {
        let n_records = series.len();
        // Each complete period of a record gives one column per azimuth step;
        // a record of P·N + 1 samples gives P columns for every k.
        let periods_needed_per_record = n.div_ceil(n_records);
        let shortest = lens.iter().copied().min().unwrap_or(0);
        let per_record = shortest.saturating_sub(1) / n_per;
        let records_needed = (per_record > 0).then(|| n.div_ceil(per_record));
        let samples_needed = periods_needed_per_record * n_per + 1;
        let advice = match records_needed {
            Some(r) => format!(
                "record at least {periods_needed_per_record} complete periods \
                 ({samples_needed} samples at {n_per} per period) in each of the {n_records} \
                 record(s), or use at least {r} records of the present length \
                 ({per_record} complete period(s) each)"
            ),
            None => format!(
                "the shortest record ({shortest} samples) is not longer than one period of \
                 {n_per} samples: record at least {periods_needed_per_record} complete periods \
                 ({samples_needed} samples) in each of the {n_records} record(s)"
            ),
        };
        return Err(PeriodicError::InsufficientData {
            azimuth_step: k,
            columns: c,
            n_states: n,
            n_records,
            period_samples: n_per,
            periods_needed_per_record,
            records_needed,
            advice,
        });
    }

    let mut a = Vec::with_capacity(n_per);
    let mut condition_numbers = Vec::with_capacity(n_per);
    let mut min_singular_values = Vec::with_capacity(n_per);
    let mut routes = Vec::with_capacity(n_per);
    let mut segments = Vec::with_capacity(series.len());
    for k in 0..n_per {
        // X̄_k and Ȳ_k of each record as strided views (n × c_r, column stride N·n).
        segments.clear();
        for (s, &len) in series.iter().zip(&lens) {
            let mut idx = pair_indices(len, s.first_azimuth_step, n_per, k);
            let Some(s0) = idx.next() else { continue };
            let c = 1 + idx.count();
            let span = (c - 1) * n_per * n + n;
            let x = MatRef::from_column_major_slice_with_stride(
                &s.samples[s0 * n..s0 * n + span],
                n,
                c,
                n_per * n,
            );
            let y = MatRef::from_column_major_slice_with_stride(
                &s.samples[(s0 + 1) * n..(s0 + 1) * n + span],
                n,
                c,
                n_per * n,
            );
            segments.push((x, y));
        }
        let LeastSquares {
            matrix,
            singular_values,
            condition_number,
            route,
            ..
        } = least_squares_segments(&segments, &params.lsq).map_err(|e| {
            PeriodicError::LeastSquares {
                azimuth_step: k,
                source: e.with_state_names(states),
            }
        })?;
        a.push(matrix);
        condition_numbers.push(condition_number);
        min_singular_values.push(singular_values.last().copied().unwrap_or(0.0));
        routes.push(route);
    }
    Ok(PeriodicModel {
        a,
        states: states.to_vec(),
        columns,
        condition_numbers,
        min_singular_values,
        routes,
    })
}

/// Propagate `x(s+1) = A_{(k0+s) mod N} x(s)` from `x0` (azimuth step `k0`)
/// for `n_samples` samples (including `x0`); sample-major output.
pub fn simulate_periodic(
    model: &PeriodicModel,
    x0: &[f64],
    first_azimuth_step: usize,
    n_samples: usize,
) -> Vec<f64> {
    let n = model.n_states();
    let n_per = model.period_samples();
    assert_eq!(
        x0.len(),
        n,
        "simulate_periodic: x0 has {} entries, model {n} states",
        x0.len()
    );
    assert!(
        first_azimuth_step < n_per,
        "simulate_periodic: first_azimuth_step >= N"
    );
    let mut out = Vec::with_capacity(n_samples * n);
    if n_samples == 0 {
        return out;
    }
    out.extend_from_slice(x0);
    for s in 1..n_samples {
        let a = &model.a[(first_azimuth_step + s - 1) % n_per];
        let base = (s - 1) * n;
        for i in 0..n {
            let mut acc = 0.0;
            for j in 0..n {
                acc += a[(i, j)] * out[base + j];
            }
            out.push(acc);
        }
    }
    out
}

/// Variance accounted for per channel, `VAF = 100 (1 − var(y − ŷ)/var(y))` [%],
/// of sample-major `measured` and `estimated` with `n` channels (the
/// workspace's [`crate::vaf_percent`] applied to each channel).
pub fn vaf_per_channel(measured: &[f64], estimated: &[f64], n: usize) -> Vec<f64> {
    assert_eq!(
        measured.len(),
        estimated.len(),
        "vaf_per_channel: length mismatch"
    );
    assert!(
        n > 0 && measured.len().is_multiple_of(n),
        "vaf_per_channel: ragged data"
    );
    (0..n)
        .map(|i| {
            let y: Vec<f64> = measured.iter().skip(i).step_by(n).copied().collect();
            let e: Vec<f64> = estimated.iter().skip(i).step_by(n).copied().collect();
            crate::vaf_percent(&y, &e)
        })
        .collect()
}

/// Reconstruct every record from its initial state with the identified
/// `A_k`; VAF per channel over all records together [%].
pub fn reconstruction_vaf(model: &PeriodicModel, series: &[PeriodicSeries<'_>]) -> Vec<f64> {
    let n = model.n_states();
    let mut measured = Vec::new();
    let mut estimated = Vec::new();
    for s in series {
        let len = s.samples.len() / n;
        if len == 0 {
            continue;
        }
        measured.extend_from_slice(s.samples);
        estimated.extend(simulate_periodic(
            model,
            &s.samples[..n],
            s.first_azimuth_step,
            len,
        ));
    }
    vaf_per_channel(&measured, &estimated, n)
}

/// Find the period in samples and the starting azimuth step from an azimuth
/// channel `psi` [rad] (wrapped to any 2π interval or unwrapped), sampled
/// uniformly: the azimuth increment per sample is fitted by least squares on
/// the unwrapped angle, and `N = 2π/Δψ` must be an integer to within
/// `integer_tolerance` (e.g. 1e-6 relative).
pub fn period_from_azimuth(
    psi: &[f64],
    integer_tolerance: f64,
) -> Result<AzimuthPeriod, PeriodicError> {
    use std::f64::consts::TAU;
    if psi.len() < 3 {
        return Err(PeriodicError::Azimuth(format!(
            "{} samples: at least 3 are needed",
            psi.len()
        )));
    }
    if let Some(i) = psi.iter().position(|v| !v.is_finite()) {
        return Err(PeriodicError::Azimuth(format!(
            "sample {i} is not finite ({})",
            psi[i]
        )));
    }
    // Unwrap: steps are assumed smaller than π in magnitude.
    let mut un = Vec::with_capacity(psi.len());
    un.push(psi[0]);
    for i in 1..psi.len() {
        let mut d = (psi[i] - psi[i - 1]).rem_euclid(TAU);
        if d > std::f64::consts::PI {
            d -= TAU;
        }
        un.push(un[i - 1] + d);
    }
    let m = un.len() as f64;
    let sbar = (m - 1.0) / 2.0;
    let ybar = un.iter().sum::<f64>() / m;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (s, y) in un.iter().enumerate() {
        let ds = s as f64 - sbar;
        sxy += ds * (y - ybar);
        sxx += ds * ds;
    }
    let slope = sxy / sxx;
    if !(slope.abs() > 0.0) {
        return Err(PeriodicError::Azimuth(
            "the azimuth does not advance".into(),
        ));
    }
    let samples_per_revolution = TAU / slope.abs();
    let n_per = samples_per_revolution.round();
    if n_per < 2.0 || ((samples_per_revolution - n_per) / n_per).abs() > integer_tolerance {
        return Err(PeriodicError::Azimuth(format!(
            "{samples_per_revolution} samples per revolution is not an integer (tolerance \
             {integer_tolerance:e}): resample at a whole number of samples per revolution"
        )));
    }
    let n_per_u = n_per as usize;
    let psi0 = ybar - slope * sbar; // fitted azimuth of sample 0
    let step = (psi0.rem_euclid(TAU) / slope.abs()).round() as usize % n_per_u;
    let first_azimuth_step = if slope > 0.0 {
        step
    } else {
        (n_per_u - step) % n_per_u
    };
    Ok(AzimuthPeriod {
        period_samples: n_per_u,
        samples_per_revolution,
        first_azimuth_step,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64: a seeded, dependency-free generator for test data.
    struct Rng(u64);
    impl Rng {
        fn next_f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("x{i}")).collect()
    }

    /// A well-conditioned random `n × n` map: `0.98 (I + 0.3 G / √n)`.
    fn random_map(rng: &mut Rng, n: usize) -> Mat<f64> {
        let s = 0.3 / (n as f64).sqrt();
        Mat::from_fn(n, n, |i, j| {
            0.98 * (if i == j { 1.0 } else { 0.0 } + s * rng.next_f64())
        })
    }

    /// Propagate `x(s+1) = Φ_{(k0+s) mod N} x(s)`.
    fn propagate(phi: &[Mat<f64>], x0: &[f64], k0: usize, len: usize) -> Vec<f64> {
        let model = PeriodicModel {
            a: phi.to_vec(),
            states: names(x0.len()),
            columns: vec![0; phi.len()],
            condition_numbers: vec![1.0; phi.len()],
            min_singular_values: vec![1.0; phi.len()],
            routes: vec![SolveRoute::Householder; phi.len()],
        };
        simulate_periodic(&model, x0, k0, len)
    }

    fn max_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
        let mut m = 0.0f64;
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                m = m.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        m
    }

    #[test]
    fn every_a_k_of_a_known_discrete_periodic_system_is_recovered() {
        let mut rng = Rng(20261213);
        let (n, n_per) = (5, 24);
        let phi: Vec<Mat<f64>> = (0..n_per).map(|_| random_map(&mut rng, n)).collect();
        // Three experiments starting at different azimuth steps, 3 and a bit periods each.
        let starts = [0usize, 7, 23];
        let data: Vec<Vec<f64>> = starts
            .iter()
            .map(|&k0| {
                let x0: Vec<f64> = (0..n).map(|_| rng.next_f64()).collect();
                propagate(&phi, &x0, k0, 3 * n_per + 5)
            })
            .collect();
        let series: Vec<PeriodicSeries> = data
            .iter()
            .zip(starts)
            .map(|(d, k0)| PeriodicSeries {
                samples: d,
                first_azimuth_step: k0,
            })
            .collect();
        let params = PeriodicParams {
            period_samples: n_per,
            lsq: LsqParams::qr(1e8),
        };
        let model = identify_periodic(&series, &names(n), &params).unwrap();
        assert_eq!(model.period_samples(), n_per);
        // Noise-free data: exact up to round-off, ε times the condition number
        // (≤ 1e3 here) times the data scale: 1e-9 is a wide margin.
        for k in 0..n_per {
            let err = max_diff(&model.a[k], &phi[k]);
            assert!(err < 1e-9, "A_{k} error {err:e}");
            assert!(model.columns[k] >= 9);
        }
        let vaf = reconstruction_vaf(&model, &series);
        assert!(vaf.iter().all(|&v| v > 99.999_999), "{vaf:?}");
    }

    #[test]
    fn too_little_data_says_how_many_periods_or_records_are_needed() {
        let mut rng = Rng(7);
        let (n, n_per) = (4, 10);
        let phi: Vec<Mat<f64>> = (0..n_per).map(|_| random_map(&mut rng, n)).collect();
        // One record of 2 complete periods: 2 columns per azimuth step, 4 states.
        let x0 = [1.0, 0.5, -0.3, 0.2];
        let d = propagate(&phi, &x0, 0, 2 * n_per + 1);
        let series = [PeriodicSeries {
            samples: &d,
            first_azimuth_step: 0,
        }];
        let params = PeriodicParams {
            period_samples: n_per,
            lsq: LsqParams::qr(1e8),
        };
        let err = identify_periodic(&series, &names(n), &params).unwrap_err();
        match &err {
            PeriodicError::InsufficientData {
                azimuth_step,
                columns,
                periods_needed_per_record,
                records_needed,
                ..
            } => {
                assert_eq!((*azimuth_step, *columns), (0, 2));
                assert_eq!(*periods_needed_per_record, 4);
                assert_eq!(*records_needed, Some(2));
            }
            e => panic!("wrong error {e:?}"),
        }
        let msg = err.to_string();
        assert!(
            msg.contains("4 complete periods") && msg.contains("41 samples"),
            "{msg}"
        );
        assert!(msg.contains("at least 2 records"), "{msg}");
        // Shorter than a period: some azimuth steps have no column at all.
        let short = &d[..5 * n];
        let series = [PeriodicSeries {
            samples: short,
            first_azimuth_step: 3,
        }];
        let err = identify_periodic(&series, &names(n), &params).unwrap_err();
        assert!(
            err.to_string().contains("not longer than one period"),
            "{err}"
        );
        // Two records of 2 periods: 4 columns, enough.
        let d2 = propagate(&phi, &[0.1, -1.0, 0.4, 0.9], 0, 2 * n_per + 1);
        let series = [
            PeriodicSeries {
                samples: &d,
                first_azimuth_step: 0,
            },
            PeriodicSeries {
                samples: &d2,
                first_azimuth_step: 0,
            },
        ];
        let model = identify_periodic(&series, &names(n), &params).unwrap();
        for k in 0..n_per {
            assert!(max_diff(&model.a[k], &phi[k]) < 1e-8);
        }
    }

    #[test]
    fn two_identical_channels_are_near_singular_and_named() {
        let mut rng = Rng(11);
        let n_per = 6;
        let phi: Vec<Mat<f64>> = (0..n_per).map(|_| random_map(&mut rng, 2)).collect();
        let mut data = Vec::new();
        for r in 0..3 {
            let x0 = [1.0 + r as f64, -0.5 * r as f64 + 0.2];
            let d = propagate(&phi, &x0, 0, 4 * n_per + 1);
            // states: a, b, and a copy of a
            data.push(
                d.chunks(2)
                    .flat_map(|c| [c[0], c[1], c[0]])
                    .collect::<Vec<f64>>(),
            );
        }
        let series: Vec<PeriodicSeries> = data
            .iter()
            .map(|d| PeriodicSeries {
                samples: d,
                first_azimuth_step: 0,
            })
            .collect();
        let states = vec!["a".to_string(), "b".to_string(), "a_copy".to_string()];
        let params = PeriodicParams {
            period_samples: n_per,
            lsq: LsqParams::qr(1e8),
        };
        let err = identify_periodic(&series, &states, &params).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, PeriodicError::LeastSquares { .. }), "{msg}");
        // The near-singular direction is a − a_copy: half its weight on each.
        assert!(
            msg.contains("a (0.50)") && msg.contains("a_copy (0.50)"),
            "{msg}"
        );
        assert!(!msg.contains(" b ("), "{msg}");
    }

    #[test]
    fn the_period_and_phase_come_from_a_wrapped_azimuth_channel() {
        use std::f64::consts::TAU;
        let n_per = 400;
        for (k0, offset) in [(0usize, 0.0), (37, 0.0), (399, -TAU)] {
            let psi: Vec<f64> = (0..1500)
                .map(|s| ((k0 + s) as f64 * TAU / n_per as f64 + offset).rem_euclid(TAU))
                .collect();
            let p = period_from_azimuth(&psi, 1e-6).unwrap();
            assert_eq!(p.period_samples, n_per);
            assert_eq!(p.first_azimuth_step, k0);
            assert!((p.samples_per_revolution - 400.0).abs() < 1e-9);
        }
        // 2π/Δψ = 400.5: not a whole number of samples per revolution.
        let psi: Vec<f64> = (0..1000).map(|s| s as f64 * TAU / 400.5).collect();
        let err = period_from_azimuth(&psi, 1e-6).unwrap_err();
        assert!(err.to_string().contains("not an integer"), "{err}");
        // A non-finite sample is named.
        let err = period_from_azimuth(&[0.0, 0.1, f64::NAN], 1e-6).unwrap_err();
        assert!(err.to_string().contains("sample 2"), "{err}");
    }

    #[test]
    fn records_with_an_azimuth_channel_in_degrees_give_period_and_phases() {
        use rotorsid_capture::Channel;
        let mut rng = Rng(99);
        let (n, n_per) = (2, 36);
        let phi: Vec<Mat<f64>> = (0..n_per).map(|_| random_map(&mut rng, n)).collect();
        let make = |k0: usize, x0: [f64; 2]| {
            let d = propagate(&phi, &x0, k0, 3 * n_per + 1);
            let values: Vec<f64> = d
                .chunks(2)
                .enumerate()
                .flat_map(|(s, c)| [c[0], c[1], ((k0 + s) % n_per) as f64 * 10.0])
                .collect();
            Record::from_sample_major(
                vec![
                    Channel::new("q", "rad"),
                    Channel::new("dq", "rad/s"),
                    Channel::new("azimuth", "deg"),
                ],
                0.01,
                0.0,
                values,
            )
            .unwrap()
        };
        let records = [make(0, [1.0, 0.0]), make(13, [0.0, 1.0])];
        let source = PeriodSource::Azimuth {
            channel: "azimuth",
            integer_tolerance: 1e-6,
        };
        let prepared = prepare_periodic(&records, &["q", "dq"], source).unwrap();
        assert_eq!(prepared.period_samples, n_per);
        assert_eq!(prepared.first_azimuth_steps, vec![0, 13]);
        let params = PeriodicParams {
            period_samples: prepared.period_samples,
            lsq: LsqParams::qr(1e8),
        };
        let model = identify_periodic(&prepared.series(), &names(n), &params).unwrap();
        for k in 0..n_per {
            assert!(max_diff(&model.a[k], &phi[k]) < 1e-9);
        }
        // An unknown channel is named with the channels there are.
        let err =
            prepare_periodic(&records, &["q", "nope"], PeriodSource::Samples(36)).unwrap_err();
        assert!(err.to_string().contains("nope"), "{err}");
    }

    #[test]
    fn non_finite_samples_and_ragged_records_are_errors() {
        let states = names(2);
        let params = PeriodicParams {
            period_samples: 2,
            lsq: LsqParams::qr(1e8),
        };
        let d = [1.0, 2.0, 3.0];
        let err = identify_periodic(
            &[PeriodicSeries {
                samples: &d,
                first_azimuth_step: 0,
            }],
            &states,
            &params,
        )
        .unwrap_err();
        assert!(matches!(err, PeriodicError::RaggedRecord { len: 3, .. }));
        let d = [1.0, 2.0, 3.0, f64::INFINITY];
        let err = identify_periodic(
            &[PeriodicSeries {
                samples: &d,
                first_azimuth_step: 0,
            }],
            &states,
            &params,
        )
        .unwrap_err();
        assert!(err.to_string().contains("'x1' at sample 1"), "{err}");
    }
}
