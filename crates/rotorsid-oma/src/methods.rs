//! The two methods over stacked records: ERA on free decays / impulse responses, SSI-COV on ambient response, and their result.

use faer::linalg::solvers::SolveLstsq;
use faer::{Mat, MatRef};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Experiments, Record};
use serde::Serialize;

use crate::modes::finish;
use crate::realization::{product, realize_by};
use crate::{
    BootstrapParams, BootstrapSummary, ClusterParams, Error, OmaMode, QualityParams, Realization,
    Selection, StabilizationDiagram, StabilizationParams, realize, stabilization_diagram,
};

/// The identification method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Eigensystem realization of free decays / impulse responses.
    Era,
    /// Covariance-driven stochastic subspace identification.
    SsiCov,
}

/// Knobs shared by ERA and SSI-COV.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmaParams {
    /// Block rows `i` of the Hankel matrix (ERA: `p·i` rows and
    /// `Σ (N_r − i)` columns; SSI-COV: `p·i × r·i`, lags 1 … 2i). The largest
    /// usable order is `p·i` (ERA) or `min(p, r)·i` (SSI-COV).
    pub block_rows: usize,
    /// The stabilization diagram.
    pub diagram: StabilizationParams,
    /// The clustering of its poles.
    pub cluster: ClusterParams,
    /// Which poles are reported.
    pub selection: Selection,
    /// The bootstrap of f and ζ.
    pub bootstrap: BootstrapParams,
    /// The verdict's thresholds.
    pub quality: QualityParams,
}

impl OmaParams {
    /// The standard diagram up to `max_order`, clusters as modes, the
    /// standard bootstrap and verdict, and `block_rows = ⌈2·max_order / q⌉`
    /// with `q` the smaller of the channel and reference counts (twice the
    /// rows the largest order needs: the extra rows average the noise).
    pub fn standard(max_order: usize, q: usize) -> Self {
        OmaParams {
            block_rows: (2 * max_order).div_ceil(q.max(1)).max(2),
            diagram: StabilizationParams::standard(max_order),
            cluster: ClusterParams::standard(),
            selection: Selection::Clusters,
            bootstrap: BootstrapParams::standard(),
            quality: QualityParams::standard(),
        }
    }
}

/// The result of an output-only identification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmaResult {
    /// The method.
    pub method: Method,
    /// The output channels, in shape order.
    pub channels: Vec<String>,
    /// The reference channels (ERA: empty).
    pub references: Vec<String>,
    /// Sample interval [s].
    pub dt: f64,
    /// Block rows of the Hankel matrix.
    pub block_rows: usize,
    /// Samples used, over all records.
    pub n_samples: usize,
    /// Singular values of the Hankel matrix, largest first.
    pub singular_values: Vec<f64>,
    /// The order with the largest singular-value gap (a first guess).
    pub order_from_gap: usize,
    /// The stabilization diagram as data.
    pub diagram: StabilizationDiagram,
    /// The identified modes, by frequency.
    pub modes: Vec<OmaMode>,
    /// What the bootstrap did.
    pub bootstrap: BootstrapSummary,
}

fn record_name(r: &Record, i: usize) -> String {
    r.source()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| format!("record {}", i + 1))
}

/// The selected channels of every record as `p × N` column-sample matrices,
/// checked (not constant over all records; `Record` guarantees finite
/// values), optionally with each
/// record's mean removed.
fn channel_data(
    experiments: &Experiments,
    channels: &[&str],
    remove_mean: bool,
) -> Result<Vec<Mat<f64>>, Error> {
    if channels.is_empty() {
        return Err(Error::Invalid("no channels chosen".into()));
    }
    for (i, a) in channels.iter().enumerate() {
        if channels[..i].contains(a) {
            return Err(Error::Invalid(format!("channel `{a}` chosen twice")));
        }
    }
    let first = &experiments.records()[0];
    let cols = channels
        .iter()
        .map(|c| first.channel_index(c))
        .collect::<Result<Vec<_>, _>>()?;
    let mut spread = vec![0.0f64; cols.len()];
    let mut out = Vec::with_capacity(experiments.len());
    for r in experiments.records() {
        let nc = r.n_channels();
        let data = r.as_slice();
        let mut y = Mat::<f64>::from_fn(cols.len(), r.n_samples(), |i, k| data[k * nc + cols[i]]);
        for i in 0..channels.len() {
            let row = y.row(i);
            let (lo, hi) = (0..row.ncols()).fold((f64::INFINITY, f64::NEG_INFINITY), |a, k| {
                (a.0.min(row[k]), a.1.max(row[k]))
            });
            spread[i] = spread[i].max(hi - lo);
            if remove_mean {
                let mean = (0..row.ncols()).map(|k| row[k]).sum::<f64>() / row.ncols() as f64;
                for k in 0..y.ncols() {
                    y[(i, k)] -= mean;
                }
            }
        }
        out.push(y);
    }
    if let Some(i) = spread.iter().position(|&s| !(s > 0.0)) {
        return Err(Error::ConstantChannel {
            record: if experiments.len() == 1 {
                record_name(first, 0)
            } else {
                "every record".into()
            },
            channel: channels[i].to_string(),
        });
    }
    Ok(out)
}

fn check_length(experiments: &Experiments, needed: usize, block_rows: usize) -> Result<(), Error> {
    for (i, r) in experiments.records().iter().enumerate() {
        if r.n_samples() < needed {
            return Err(Error::TooShort {
                record: record_name(r, i),
                samples: r.n_samples(),
                needed,
                block_rows,
            });
        }
    }
    Ok(())
}

fn check_params(params: &OmaParams, q: usize) -> Result<(), Error> {
    if params.block_rows < 2 {
        return Err(Error::Invalid(format!(
            "block_rows = {}: at least 2 needed",
            params.block_rows
        )));
    }
    if params.bootstrap.n_resamples > 0 && params.bootstrap.n_blocks < 2 {
        return Err(Error::Invalid(format!(
            "bootstrap over {} block(s): at least 2 needed",
            params.bootstrap.n_blocks
        )));
    }
    let largest = q * params.block_rows;
    if params.diagram.max_order > largest {
        return Err(Error::Invalid(format!(
            "max order {} above the {largest} that {} block rows × {q} channels allow: \
             raise block_rows to at least {}",
            params.diagram.max_order,
            params.block_rows,
            params.diagram.max_order.div_ceil(q)
        )));
    }
    Ok(())
}

/// Diagram, selection, bootstrap: the common tail of both methods.
fn conclude(
    method: Method,
    nominal: &Realization,
    channels: &[&str],
    references: &[&str],
    n_samples: usize,
    params: &OmaParams,
    resample: impl FnMut(&mut ChaCha8Rng, usize) -> Result<Realization, Error>,
) -> Result<OmaResult, Error> {
    let names: Vec<String> = channels.iter().map(|s| s.to_string()).collect();
    let diagram = stabilization_diagram(nominal, &names, &params.diagram, &params.cluster)?;
    let (modes, bootstrap) = finish(
        &diagram,
        &names,
        params.selection,
        &params.bootstrap,
        &params.quality,
        resample,
    )?;
    Ok(OmaResult {
        method,
        channels: names,
        references: references.iter().map(|s| s.to_string()).collect(),
        dt: nominal.dt,
        block_rows: params.block_rows,
        n_samples,
        order_from_gap: nominal.order_from_gap(),
        singular_values: nominal.singular_values.clone(),
        diagram,
        modes,
        bootstrap,
    })
}

/// Cut `0..n` into `k` contiguous blocks of nearly equal length.
fn blocks(n: usize, k: usize) -> Vec<std::ops::Range<usize>> {
    (0..k).map(|b| b * n / k..(b + 1) * n / k).collect()
}

/// Eigensystem realization (Juang & Pappa 1985) of free decays or impulse
/// responses: every record is one column block of the Hankel matrix
///
/// ```text
/// H₀ = [ y(t) ; y(t+1) ; … ; y(t+i−1) ]  for t = 0 … N_r − i − 1 of every record r
/// H₁ = the same, one sample later
/// ```
///
/// so several records (several initial conditions or inputs) are realized
/// together. Channels are used as recorded (a free decay about a non-zero
/// equilibrium needs its equilibrium removed first). The bootstrap is over
/// residuals: the free response of the realized model (at the largest
/// order of the reported modes) fitted to each record, plus moving blocks
/// (Künsch 1989) of the noise (the residuals of the same model fitted
/// over short windows, one initial state each, scaled for the states
/// fitted), realized again.
pub fn era(
    experiments: &Experiments,
    channels: &[&str],
    params: &OmaParams,
) -> Result<OmaResult, Error> {
    let y = channel_data(experiments, channels, false)?;
    let p = channels.len();
    let i = params.block_rows;
    check_params(params, p)?;
    check_length(experiments, 2 * i, i)?;
    let (h0, h1) = era_hankel(&y, i);
    let dt = experiments.dt();
    let nominal = realize(h0.as_ref(), h1.as_ref(), p, dt, params.diagram.max_order)?;
    let n_samples = y.iter().map(|y| y.ncols()).sum();
    // Residual bootstrap: the realized model's free response ŷ = C Aᵗ x̂₀ of
    // each record (x̂₀ by least squares), plus moving blocks of its residuals.
    // (order, fitted free responses, residuals), computed at the first resample.
    type Fitted = (usize, Vec<Mat<f64>>, Vec<Mat<f64>>);
    let mut fitted: Option<Fitted> = None;
    let n_blocks = params.bootstrap.n_blocks;
    let resample = |rng: &mut ChaCha8Rng, order: usize| {
        if fitted.as_ref().is_none_or(|f| f.0 != order) {
            let (a, c) = nominal.matrices(order)?;
            // The replicates are the realized model's free response over
            // each whole record (a system of exactly this order with the
            // nominal poles) plus resampled noise. The noise is estimated
            // with one initial state per short window of each record: over
            // a whole record a pole off by its estimation error Δλ misfits
            // by ~|Δλ| t · amplitude, above the noise in a lightly damped
            // decay, and those residuals would carry signal into every
            // replicate (measured: σ 1.2–3.9× the spread over noise seeds;
            // with windows of 8·order/p samples 0.82–1.37×, the test
            // `era_and_ssi_cov_bootstrap_sigma_match_the_spread_over_noise_seeds`).
            // The `order` states per window absorb the share
            // `states / (p · N)` of the noise variance, given back by
            // scaling the residuals (the least-squares degrees of freedom).
            let overflow = || Error::NoConvergence {
                what: "free response of the realized model (A^t overflows)",
            };
            let mut yhat = Vec::with_capacity(y.len());
            let mut res = Vec::with_capacity(y.len());
            // windows of `8·order/p` samples: 8 data per free state
            let window = (8 * order).div_ceil(p).max(1);
            let n_windows = |n: usize| n.div_ceil(window);
            let data: usize = y.iter().map(|y| p * y.ncols()).sum();
            let states: usize = y.iter().map(|y| order * n_windows(y.ncols())).sum();
            let scale = if states < data {
                (data as f64 / (data - states) as f64).sqrt()
            } else {
                1.0
            };
            for y in &y {
                yhat.push(
                    free_response_fit(a.as_ref(), c.as_ref(), y.as_ref()).ok_or_else(overflow)?,
                );
                let mut e = Mat::<f64>::zeros(p, y.ncols());
                for r in blocks(y.ncols(), n_windows(y.ncols())) {
                    let part = y.subcols(r.start, r.len());
                    let fit =
                        free_response_fit(a.as_ref(), c.as_ref(), part).ok_or_else(overflow)?;
                    e.as_mut()
                        .subcols_mut(r.start, r.len())
                        .copy_from(&((part - &fit) * faer::Scale(scale)));
                }
                res.push(e);
            }
            fitted = Some((order, yhat, res));
        }
        let (_, yhat, res) = fitted.as_ref().expect("just fitted");
        let star: Vec<Mat<f64>> = yhat
            .iter()
            .zip(res)
            .map(|(f, e)| {
                let n = f.ncols();
                let len = n.div_ceil(n_blocks).max(1);
                let mut out = f.clone();
                let mut t = 0;
                while t < n {
                    let start = rng.random_range(0..=n - len);
                    for k in 0..len.min(n - t) {
                        for c in 0..p {
                            out[(c, t + k)] += e[(c, start + k)];
                        }
                    }
                    t += len;
                }
                out
            })
            .collect();
        let (b0, b1) = era_hankel(&star, i);
        realize_by(b0.as_ref(), b1.as_ref(), p, dt, order, true)
    };
    conclude(
        Method::Era,
        &nominal,
        channels,
        &[],
        n_samples,
        params,
        resample,
    )
}

/// The ERA Hankel pair of the records (`p × N` each) with `i` block rows.
fn era_hankel(y: &[Mat<f64>], i: usize) -> (Mat<f64>, Mat<f64>) {
    let p = y[0].nrows();
    let columns: usize = y.iter().map(|y| y.ncols() - i).sum();
    let mut h0 = Mat::<f64>::zeros(p * i, columns);
    let mut h1 = Mat::<f64>::zeros(p * i, columns);
    let mut col = 0;
    for y in y {
        for t in 0..y.ncols() - i {
            for a in 0..i {
                for c in 0..p {
                    h0[(a * p + c, col)] = y[(c, t + a)];
                    h1[(a * p + c, col)] = y[(c, t + a + 1)];
                }
            }
            col += 1;
        }
    }
    (h0, h1)
}

/// The free response `C Aᵗ x̂₀` (`p × N`) closest to `y` in least squares.
/// `None` when the powers `Aᵗ` overflow (a strongly unstable noise pole).
fn free_response_fit(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    y: MatRef<'_, f64>,
) -> Option<Mat<f64>> {
    let (p, n, m) = (c.nrows(), a.nrows(), y.ncols());
    // Observability matrix O = [C; CA; …] (p·m × n) and the stacked data.
    let mut o = Mat::<f64>::zeros(p * m, n);
    let mut ca = c.to_owned();
    for t in 0..m {
        o.as_mut().subrows_mut(t * p, p).copy_from(&ca);
        ca = product(ca.as_ref(), a);
    }
    if !(0..n).all(|j| o.col(j).iter().all(|v| v.is_finite())) {
        return None;
    }
    let rhs = Mat::<f64>::from_fn(p * m, 1, |r, _| y[(r % p, r / p)]);
    let x0 = o.qr().solve_lstsq(&rhs);
    let fit = product(o.as_ref(), x0.as_ref());
    Some(Mat::<f64>::from_fn(p, m, |c, t| fit[(t * p + c, 0)]))
}

/// Output covariances `R_k = E[y_{t+k} r_tᵀ]` for `k = 1 … n_lags`, summed
/// (not divided) over the samples of `y` (`p × N`), with the number of
/// products of each lag.
fn covariance_sums(
    y: MatRef<'_, f64>,
    refs: &[usize],
    n_lags: usize,
    sums: &mut [Mat<f64>],
    counts: &mut [f64],
) {
    let n = y.ncols();
    let r = Mat::<f64>::from_fn(refs.len(), n, |i, k| y[(refs[i], k)]);
    for k in 1..=n_lags {
        if k >= n {
            break;
        }
        let prod = product(
            y.subcols(k, n - k),
            r.as_ref().subcols(0, n - k).transpose(),
        );
        sums[k - 1] += &prod;
        counts[k - 1] += (n - k) as f64;
    }
}

fn toeplitz_pair(sums: &[Mat<f64>], counts: &[f64], i: usize) -> (Mat<f64>, Mat<f64>) {
    let (p, r) = (sums[0].nrows(), sums[0].ncols());
    let lag = |k: usize, c: usize, d: usize| sums[k - 1][(c, d)] / counts[k - 1];
    let h = |shift: usize| {
        Mat::<f64>::from_fn(p * i, r * i, |row, col| {
            lag(row / p + col / r + shift, row % p, col % r)
        })
    };
    (h(1), h(2))
}

/// Covariance-driven stochastic subspace identification (Peeters & De Roeck
/// 1999) of ambient (white-noise-excited) response: output covariances
/// `R_k = E[y_{t+k} y_ref,tᵀ] = C A^{k−1} G` for `k ≥ 1` (lag 0, which holds
/// the measurement-noise variance, is not used), summed over every record
/// with each record's mean removed, arranged in the block Hankel matrix
/// `H₀[a, b] = R_{a+b+1}`, `H₁[a, b] = R_{a+b+2}` (`a, b = 0 … i−1`) and
/// realized like ERA. `references` (a subset of `channels`; empty: all)
/// shrink the matrix to `p·i × r·i`. The bootstrap resamples contiguous
/// blocks of samples of each record (their covariance sums are computed once).
pub fn ssi_cov(
    experiments: &Experiments,
    channels: &[&str],
    references: &[&str],
    params: &OmaParams,
) -> Result<OmaResult, Error> {
    let y = channel_data(experiments, channels, true)?;
    let refs: Vec<&str> = if references.is_empty() {
        channels.to_vec()
    } else {
        references.to_vec()
    };
    let ref_idx = refs
        .iter()
        .map(|r| {
            channels.iter().position(|c| c == r).ok_or_else(|| {
                Error::Invalid(format!(
                    "reference `{r}` is not one of the channels ({})",
                    channels.join(", ")
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (p, r) = (channels.len(), ref_idx.len());
    let i = params.block_rows;
    check_params(params, p.min(r))?;
    let n_lags = 2 * i;
    let n_blocks = params.bootstrap.n_blocks.max(1);
    // Covariances up to lag 2i need records of at least twice that, and
    // each bootstrap block too.
    let needed = if params.bootstrap.n_resamples > 0 {
        2 * n_lags * n_blocks
    } else {
        2 * n_lags
    };
    check_length(experiments, needed, i)?;
    let zeros = || vec![Mat::<f64>::zeros(p, r); n_lags];
    let mut sums = zeros();
    let mut counts = vec![0.0; n_lags];
    for y in &y {
        covariance_sums(y.as_ref(), &ref_idx, n_lags, &mut sums, &mut counts);
    }
    let (h0, h1) = toeplitz_pair(&sums, &counts, i);
    let dt = experiments.dt();
    let nominal = realize(h0.as_ref(), h1.as_ref(), p, dt, params.diagram.max_order)?;
    let n_samples = y.iter().map(|y| y.ncols()).sum();
    // Block sums for the bootstrap (only when asked for).
    let mut block_sums: Vec<(Vec<Mat<f64>>, Vec<f64>)> = Vec::new();
    if params.bootstrap.n_resamples > 0 {
        for y in &y {
            for range in blocks(y.ncols(), n_blocks) {
                let (mut s, mut c) = (zeros(), vec![0.0; n_lags]);
                covariance_sums(
                    y.as_ref().subcols(range.start, range.len()),
                    &ref_idx,
                    n_lags,
                    &mut s,
                    &mut c,
                );
                block_sums.push((s, c));
            }
        }
    }
    let resample = |rng: &mut ChaCha8Rng, order: usize| {
        let (mut s, mut c) = (zeros(), vec![0.0; n_lags]);
        for _ in 0..block_sums.len() {
            let (bs, bc) = &block_sums[rng.random_range(0..block_sums.len())];
            for k in 0..n_lags {
                s[k] += &bs[k];
                c[k] += bc[k];
            }
        }
        let (h0, h1) = toeplitz_pair(&s, &c, i);
        realize(h0.as_ref(), h1.as_ref(), p, dt, order)
    };
    conclude(
        Method::SsiCov,
        &nominal,
        channels,
        &refs,
        n_samples,
        params,
        resample,
    )
}
