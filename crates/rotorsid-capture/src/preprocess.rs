//! OMA preprocessing of a record: detrending (mean or linear), decimation
//! with a zero-phase Kaiser-windowed FIR anti-alias filter, and channel
//! selection by glob pattern.

use crate::{Error, Record};

/// What [`Record::detrend`] removes from each channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detrend {
    /// The mean.
    Mean,
    /// The least-squares straight line in time (offset and slope).
    Linear,
}

/// Knobs of [`Record::decimate`]'s anti-alias filter.
///
/// The filter is a linear-phase FIR, `h_k = 2 f_c/f_s · sinc(2 f_c/f_s ·
/// (k − M)) · w_k`, `k = 0 .. 2M`, with a Kaiser window `w` (β from the
/// attenuation, Kaiser 1974: β = 0.1102 (A − 8.7) for A > 50 dB), scaled to
/// unit gain at 0 Hz and applied centred, so that it delays nothing (zero
/// phase). The passband ends at `passband · f_N'` and the stopband starts at
/// the new Nyquist frequency `f_N' = f_s/(2 q)`; the cut-off `f_c` is their
/// middle, and the length follows from Kaiser's formula `2M ≥ (A − 7.95) /
/// (2.285 Δω)` with the transition width `Δω` [rad/sample]. The windowed
/// design keeps the passband gain within `10^(−A/20)` of 1 and the stopband
/// below `10^(−A/20)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecimateParams {
    /// Decimation factor q ≥ 2: every q-th sample is kept.
    pub factor: usize,
    /// Stopband attenuation A [dB] (> 50).
    pub attenuation_db: f64,
    /// End of the passband as a fraction of the new Nyquist frequency (in (0, 1)).
    pub passband: f64,
}

impl DecimateParams {
    /// Decimation by `factor` with A = 70 dB (passband ripple 3e-4) and the
    /// passband up to 0.8 of the new Nyquist frequency.
    pub fn new(factor: usize) -> Self {
        DecimateParams {
            factor,
            attenuation_db: 70.0,
            passband: 0.8,
        }
    }

    /// The filter taps `h_0 .. h_2M` (odd length, symmetric, sum 1).
    pub fn taps(&self) -> Result<Vec<f64>, Error> {
        let q = self.factor;
        let a = self.attenuation_db;
        if !(q >= 2 && a > 50.0 && a.is_finite() && self.passband > 0.0 && self.passband < 1.0) {
            return Err(Error::InvalidParams {
                reason: format!(
                    "decimation factor {q} must be >= 2, attenuation {a} dB > 50, passband {} in (0, 1)",
                    self.passband
                ),
            });
        }
        // Frequencies as fractions of the sampling frequency.
        let nyquist = 0.5 / q as f64;
        let (pass, stop) = (self.passband * nyquist, nyquist);
        let fc = 0.5 * (pass + stop);
        let d_omega = 2.0 * std::f64::consts::PI * (stop - pass);
        let m = ((a - 7.95) / (2.285 * d_omega) / 2.0).ceil() as usize;
        let beta = 0.1102 * (a - 8.7);
        let i0_beta = bessel_i0(beta);
        let mut h: Vec<f64> = (0..=2 * m)
            .map(|k| {
                let x = k as f64 - m as f64;
                let r = x / m as f64;
                let w = bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0_beta;
                let arg = 2.0 * fc * x;
                let sinc = if x == 0.0 {
                    1.0
                } else {
                    (std::f64::consts::PI * arg).sin() / (std::f64::consts::PI * arg)
                };
                2.0 * fc * sinc * w
            })
            .collect();
        let sum: f64 = h.iter().sum();
        for v in &mut h {
            *v /= sum;
        }
        Ok(h)
    }
}

/// The modified Bessel function I₀(x) by its power series (converges for
/// every x; terms fall below 1e-17 of the sum).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term, half) = (1.0, 1.0, 0.5 * x);
    for k in 1..500 {
        term *= (half / k as f64) * (half / k as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Whether `name` matches the glob `pattern` (`*` any run, `?` any one
/// character, everything else literally, case-sensitive).
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // Iterative matching with one backtrack point for the last `*`.
    let (mut i, mut j) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some((i, j));
            i += 1;
        } else if let Some((si, sj)) = star {
            i = si + 1;
            j = sj + 1;
            star = Some((si, sj + 1));
        } else {
            return false;
        }
    }
    p[i..].iter().all(|&c| c == '*')
}

impl Record {
    /// Remove the mean or the least-squares line `a + b (t − t̄)` from every
    /// channel in place; returns `(a, b)` per channel (`b` [unit/s], 0 for
    /// [`Detrend::Mean`]).
    pub fn detrend(&mut self, how: Detrend) -> Vec<(f64, f64)> {
        let n = self.n_samples();
        let k_mean = (n as f64 - 1.0) / 2.0;
        // Σ (k − k̄)² = n (n² − 1)/12
        let skk = n as f64 * ((n * n) as f64 - 1.0) / 12.0;
        let dt = self.dt();
        let mut data = self.data_mut();
        data.columns_mut()
            .into_iter()
            .map(|mut col| {
                let a = col.sum() / n as f64;
                let b = match how {
                    Detrend::Mean => 0.0,
                    Detrend::Linear if n >= 2 => {
                        col.iter()
                            .enumerate()
                            .map(|(k, &x)| (k as f64 - k_mean) * x)
                            .sum::<f64>()
                            / skk
                    }
                    Detrend::Linear => 0.0,
                };
                for (k, x) in col.iter_mut().enumerate() {
                    *x -= a + b * (k as f64 - k_mean);
                }
                (a, b / dt)
            })
            .collect()
    }

    /// Low-pass filter (zero phase, [`DecimateParams`]) and keep every q-th
    /// sample from sample 0: a record with `dt·q`, the same `t0` and
    /// `⌈n/q⌉` samples. The ends are padded by odd reflection about the
    /// first and last samples (as scipy's `filtfilt`), so a level and a
    /// slope pass unchanged; the first and last `M/q` output samples (`M` =
    /// half the filter length) see the padding. The record needs more than
    /// `M` samples.
    pub fn decimate(&self, params: &DecimateParams) -> Result<Record, Error> {
        let h = params.taps()?;
        let m = h.len() / 2;
        let n = self.n_samples();
        if n <= m {
            return Err(Error::InvalidParams {
                reason: format!(
                    "decimation by {} needs more than {m} samples (the filter's half length), the record has {n}",
                    params.factor
                ),
            });
        }
        let q = params.factor;
        let n_out = n.div_ceil(q);
        let nc = self.n_channels();
        let x = self.as_slice();
        // Sample i of the padded signal, for i in −M .. n − 1 + M.
        let at = |i: isize, j: usize| -> f64 {
            let last = n as isize - 1;
            if i < 0 {
                2.0 * x[j] - x[(-i) as usize * nc + j]
            } else if i > last {
                2.0 * x[last as usize * nc + j] - x[(2 * last - i) as usize * nc + j]
            } else {
                x[i as usize * nc + j]
            }
        };
        let mut values = vec![0.0; n_out * nc];
        for (r, row) in values.chunks_exact_mut(nc).enumerate() {
            let centre = (r * q) as isize;
            for (j, out) in row.iter_mut().enumerate() {
                *out = h
                    .iter()
                    .enumerate()
                    .map(|(k, &hk)| hk * at(centre + k as isize - m as isize, j))
                    .sum();
            }
        }
        let mut out = Record::from_sample_major(
            self.channels().to_vec(),
            self.dt() * q as f64,
            self.t0(),
            values,
        )?
        .with_source(self.source().map(Into::into));
        out.metadata = self.metadata.clone();
        Ok(out)
    }

    /// The channels whose names match any of the glob `patterns`
    /// (`*TipDxc*`, `Tip??c1`), in pattern order and within a pattern in
    /// record order, each once. A pattern matching no channel is an
    /// [`Error::UnknownChannel`].
    pub fn select_matching(&self, patterns: &[&str]) -> Result<Record, Error> {
        let names = self.channel_names();
        let mut picked: Vec<&str> = Vec::new();
        for p in patterns {
            let before = picked.len();
            for &name in &names {
                if glob_match(p, name) && !picked.contains(&name) {
                    picked.push(name);
                }
            }
            if picked.len() == before && !names.iter().any(|n| glob_match(p, n)) {
                return Err(Error::UnknownChannel {
                    file: self.source().map(Into::into),
                    name: (*p).to_string(),
                    available: names.iter().map(|s| s.to_string()).collect(),
                });
            }
        }
        self.select(&picked)
    }
}
