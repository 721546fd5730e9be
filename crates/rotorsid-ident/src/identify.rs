//! The time-invariant identification pipeline: records → `A_d` → `A_c` → modes, fit, output matrix, bootstrap.

use faer::{Mat, MatRef};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Experiments, Record};

use crate::fit::{FitAccumulator, dense_col_major, matvec};
use crate::{
    Continuous, Error, Fit, Group, LeastSquares, LsqParams, ModalAnalysis, ModalParams, PairParams,
    ZohParams, discrete_to_continuous, fit, least_squares_segments, modes_from_eigen, pair_modes,
};

/// Knobs of the time-invariant identification.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentParams {
    /// The least-squares solve.
    pub lsq: LsqParams,
    /// The ZOH conversion and its guards.
    pub zoh: ZohParams,
    /// Names of the displacement states (mode shapes are normalized on
    /// them); `None`: every state.
    pub displacements: Option<Vec<String>>,
    /// Named groups of states for mode labels: `(group, state names)`.
    pub groups: Vec<(String, Vec<String>)>,
    /// An eigenvalue is real when `|Im λ| ≤ real_tolerance |λ|`.
    pub real_tolerance: f64,
}

impl IdentParams {
    /// Stable QR solve failing above `max_condition`, the standard ZOH
    /// guards, all states displacements, no groups, real tolerance 1e-9.
    pub fn standard(max_condition: f64) -> Self {
        IdentParams {
            lsq: LsqParams::qr(max_condition),
            zoh: ZohParams::standard(),
            displacements: None,
            groups: Vec::new(),
            real_tolerance: 1e-9,
        }
    }
}

/// An identified time-invariant model `x_{k+1} = A_d x_k`, `ẋ = A_c x`.
#[derive(Debug, Clone)]
pub struct TimeInvariantModel {
    /// Sample interval [s].
    pub dt: f64,
    /// State names, in state order.
    pub states: Vec<String>,
    /// Discrete state matrix (dimensionless).
    pub a_d: Mat<f64>,
    /// The least-squares solve (singular values, condition number, ...).
    pub lsq: LeastSquares,
    /// The continuous model and its eigendecomposition.
    pub continuous: Continuous,
    /// The modes.
    pub modal: ModalAnalysis,
    /// VAF and NRMSE per state, of the free response from each record's initial state.
    pub fit: Fit,
}

/// An identified output matrix `y = C x`.
#[derive(Debug, Clone)]
pub struct OutputModel {
    /// Output names.
    pub outputs: Vec<String>,
    /// `C` (`p × n`).
    pub c: Mat<f64>,
    /// The least-squares solve.
    pub lsq: LeastSquares,
    /// VAF per output [%] of `C x` with the measured states.
    pub vaf_percent: Vec<f64>,
    /// VAF per output [%] of `C x̂` with the states simulated by the model.
    pub vaf_simulated_percent: Vec<f64>,
}

/// A record's selected channels as a column-sample matrix (a view, without
/// a copy, when the selection is a run of consecutive channels in order).
pub(crate) enum StateData<'a> {
    View(MatRef<'a, f64>),
    Owned(Mat<f64>),
}

impl StateData<'_> {
    pub(crate) fn mat(&self) -> MatRef<'_, f64> {
        match self {
            StateData::View(m) => *m,
            StateData::Owned(m) => m.as_ref(),
        }
    }
}

pub(crate) fn state_data<'a>(record: &'a Record, names: &[&str]) -> Result<StateData<'a>, Error> {
    let cols = names
        .iter()
        .map(|n| record.channel_index(n))
        .collect::<Result<Vec<_>, _>>()?;
    let nc = record.n_channels();
    let m = record.n_samples();
    let first = cols.first().copied().unwrap_or(0);
    if cols.iter().enumerate().all(|(i, &c)| c == first + i) {
        // sample-major storage: sample k of channel c at k·nc + c, so the
        // channels first..first+len are rows of a column-major view with
        // column stride nc
        return Ok(StateData::View(
            MatRef::from_column_major_slice_with_stride(
                &record.as_slice()[first..],
                cols.len(),
                m,
                nc,
            ),
        ));
    }
    let data = record.as_slice();
    Ok(StateData::Owned(Mat::<f64>::from_fn(
        cols.len(),
        m,
        |i, k| data[k * nc + cols[i]],
    )))
}

fn check_states(names: &[&str]) -> Result<(), Error> {
    if names.is_empty() {
        return Err(Error::Invalid("no states chosen".into()));
    }
    for (i, a) in names.iter().enumerate() {
        if names[..i].contains(a) {
            return Err(Error::Invalid(format!("state `{a}` chosen twice")));
        }
    }
    Ok(())
}

fn index_of(states: &[String], name: &str, what: &str) -> Result<usize, Error> {
    states.iter().position(|s| s == name).ok_or_else(|| {
        Error::Invalid(format!(
            "{what} `{name}` is not a state (states: {})",
            states.join(", ")
        ))
    })
}

pub(crate) fn modal_params(states: &[String], params: &IdentParams) -> Result<ModalParams, Error> {
    let displacements = match &params.displacements {
        Some(d) => Some(
            d.iter()
                .map(|n| index_of(states, n, "displacement"))
                .collect::<Result<Vec<_>, _>>()?,
        ),
        None => None,
    };
    let groups = params
        .groups
        .iter()
        .map(|(g, names)| {
            Ok(Group {
                name: g.clone(),
                states: names
                    .iter()
                    .map(|n| index_of(states, n, &format!("group `{g}` member")))
                    .collect::<Result<Vec<_>, Error>>()?,
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(ModalParams {
        state_names: states.to_vec(),
        displacements,
        groups,
        real_tolerance: params.real_tolerance,
    })
}

/// Identify `A_d` from every `(x_k, x_{k+1})` pair within each record of
/// `experiments` (state channels `states`, in that order), convert to
/// continuous time, and analyse modes and fit.
pub fn identify(
    experiments: &Experiments,
    states: &[&str],
    params: &IdentParams,
) -> Result<TimeInvariantModel, Error> {
    check_states(states)?;
    let state_names: Vec<String> = states.iter().map(|s| s.to_string()).collect();
    let modal_params = modal_params(&state_names, params)?;
    let data = experiments
        .records()
        .iter()
        .map(|r| state_data(r, states))
        .collect::<Result<Vec<_>, _>>()?;
    let views: Vec<MatRef<'_, f64>> = data.iter().map(|d| d.mat()).collect();
    let segments: Vec<(MatRef<'_, f64>, MatRef<'_, f64>)> = views
        .iter()
        .map(|z| {
            let m = z.ncols();
            (z.subcols(0, m - 1), z.subcols(1, m - 1))
        })
        .collect();
    let lsq =
        least_squares_segments(&segments, &params.lsq).map_err(|e| e.with_state_names(states))?;
    let a_d = lsq.matrix.clone();
    let dt = experiments.dt();
    let continuous = to_continuous(&lsq, dt, &params.zoh)?;
    let modal = modes_from_eigen(
        &continuous.eigenvalues,
        continuous.eigenvectors.as_ref(),
        &modal_params,
    )?;
    let fit = fit(a_d.as_ref(), &views);
    Ok(TimeInvariantModel {
        dt,
        states: state_names,
        a_d,
        lsq,
        continuous,
        modal,
        fit,
    })
}

/// Identify the output matrix `C` of `y = C x` for the output channels
/// `outputs` over all samples of `experiments`, with the VAF of each output
/// (with measured and with simulated states).
pub fn identify_outputs(
    experiments: &Experiments,
    model: &TimeInvariantModel,
    outputs: &[&str],
    lsq: &LsqParams,
) -> Result<OutputModel, Error> {
    check_states(outputs)?;
    let states: Vec<&str> = model.states.iter().map(String::as_str).collect();
    let xs = experiments
        .records()
        .iter()
        .map(|r| state_data(r, &states))
        .collect::<Result<Vec<_>, _>>()?;
    let ys = experiments
        .records()
        .iter()
        .map(|r| state_data(r, outputs))
        .collect::<Result<Vec<_>, _>>()?;
    let segments: Vec<_> = xs
        .iter()
        .zip(&ys)
        .map(|(x, y)| (x.mat(), y.mat()))
        .collect();
    let sol = least_squares_segments(&segments, lsq).map_err(|e| e.with_state_names(&states))?;
    let c = sol.matrix.clone();
    let (n, p) = (states.len(), outputs.len());
    let c_dense = dense_col_major(c.as_ref());
    let a = dense_col_major(model.a_d.as_ref());
    let first = |m: MatRef<'_, f64>| (0..m.nrows()).map(|i| m[(i, 0)]).collect::<Vec<f64>>();
    let mut acc = FitAccumulator::new(first(ys[0].mat()));
    let mut acc_sim = FitAccumulator::new(first(ys[0].mat()));
    let (mut x, mut xh, mut next) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut y, mut yh) = (vec![0.0; p], vec![0.0; p]);
    let cx = |x: &[f64], out: &mut [f64]| {
        out.fill(0.0);
        for (j, &xj) in x.iter().enumerate() {
            for (o, &cij) in out.iter_mut().zip(&c_dense[j * p..(j + 1) * p]) {
                *o += cij * xj;
            }
        }
    };
    for (xd, yd) in xs.iter().zip(&ys) {
        let (xm, ym) = (xd.mat(), yd.mat());
        for i in 0..n {
            xh[i] = xm[(i, 0)];
        }
        for k in 0..xm.ncols() {
            for i in 0..n {
                x[i] = xm[(i, k)];
            }
            for i in 0..p {
                y[i] = ym[(i, k)];
            }
            cx(&x, &mut yh);
            acc.add(&y, &yh);
            cx(&xh, &mut yh);
            acc_sim.add(&y, &yh);
            matvec(&a, &xh, &mut next);
            std::mem::swap(&mut xh, &mut next);
        }
    }
    Ok(OutputModel {
        outputs: outputs.iter().map(|s| s.to_string()).collect(),
        c,
        lsq: sol,
        vaf_percent: acc.fit().vaf_percent,
        vaf_simulated_percent: acc_sim.fit().vaf_percent,
    })
}

/// What the bootstrap resamples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BootstrapUnit {
    /// Whole records, with replacement.
    Records,
    /// Contiguous blocks of sample pairs, `per_record` of them from each
    /// record, with replacement. Suits long, roughly stationary records; in
    /// a single transient decay a resample that misses the first block loses
    /// a strongly damped mode (probability ≈ 1/e), and its spread explodes.
    Blocks {
        /// Blocks per record.
        per_record: usize,
    },
    /// Moving blocks of the one-step residuals `e_k = x_{k+1} − A_d x_k`
    /// (fixed regressors): each resample is `y*_k = A_d x_k + e*_k` with
    /// `e*` glued from randomly chosen residual blocks of `block_len` pairs.
    /// Keeps the excitation of every mode; suits single decays.
    ResidualBlocks {
        /// Residual block length in sample pairs (e.g. 50).
        block_len: usize,
    },
}

/// Knobs of the bootstrap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BootstrapParams {
    /// Number of resamples (at least 2).
    pub n_resamples: usize,
    /// What is resampled.
    pub unit: BootstrapUnit,
    /// Seed of the (ChaCha8) random generator: same seed, same result.
    pub seed: u64,
    /// How resampled modes are matched to the nominal ones; only matches
    /// with MAC ≥ `min_mac` count.
    pub pair: PairParams,
    /// Smallest MAC of a counted match (e.g. 0.5).
    pub min_mac: f64,
}

/// Spread of one mode over the bootstrap resamples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeSpread {
    /// Sample standard deviation of the natural frequency [Hz] (`None` with < 2 matches).
    pub std_frequency_hz: Option<f64>,
    /// Sample standard deviation of the damping ratio (`None` with < 2 matches).
    pub std_damping_ratio: Option<f64>,
    /// Number of resamples in which the mode was matched.
    pub n_matched: usize,
}

/// Bootstrap result.
#[derive(Debug, Clone, PartialEq)]
pub struct Bootstrap {
    /// One entry per mode of `model.modal.modes`.
    pub modes: Vec<ModeSpread>,
    /// Resamples whose identification succeeded.
    pub n_ok: usize,
    /// Resamples whose identification failed (near-singular, guard).
    pub n_failed: usize,
}

/// ZOH conversion of an identified `A_d`. With a truncated rank `R < n` the
/// data live in the span of the first `R` right singular vectors `V_R`, and
/// `A_d` maps the rest to zero (no logarithm): the conversion is done on the
/// reduced matrix `V_Rᵀ A_d V_R` and mapped back, `A_c = V_R log(·)/Δt V_Rᵀ`,
/// eigenvectors `V_R ψ` (R modes).
pub fn to_continuous(lsq: &LeastSquares, dt: f64, zoh: &ZohParams) -> Result<Continuous, Error> {
    let n = lsq.matrix.nrows();
    if lsq.rank == n || lsq.matrix.ncols() != n {
        return discrete_to_continuous(lsq.matrix.as_ref(), dt, zoh);
    }
    let vr = lsq.singular_vectors.as_ref().subcols(0, lsq.rank);
    let reduced = vr.transpose() * &lsq.matrix * vr;
    let c = discrete_to_continuous(reduced.as_ref(), dt, zoh)?;
    let vr_c = Mat::<crate::C64>::from_fn(n, lsq.rank, |i, j| crate::C64::new(vr[(i, j)], 0.0));
    let eigenvectors = &vr_c * &c.eigenvectors;
    let a_c = vr * &c.a_c * vr.transpose();
    Ok(Continuous {
        a_c,
        eigenvectors,
        ..c
    })
}

fn reidentify(
    segments: &[(MatRef<'_, f64>, MatRef<'_, f64>)],
    dt: f64,
    params: &IdentParams,
    modal_params: &ModalParams,
) -> Result<ModalAnalysis, Error> {
    let lsq = least_squares_segments(segments, &params.lsq)?;
    let c = to_continuous(&lsq, dt, &params.zoh)?;
    modes_from_eigen(&c.eigenvalues, c.eigenvectors.as_ref(), modal_params)
}

fn std_dev(v: &[f64]) -> Option<f64> {
    if v.len() < 2 {
        return None;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    Some((v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt())
}

/// Standard deviations of each mode's frequency and damping by a bootstrap
/// over records or blocks (each resample re-identified with `params`,
/// its modes paired to `model`'s optimally by MAC and frequency).
pub fn bootstrap(
    experiments: &Experiments,
    model: &TimeInvariantModel,
    params: &IdentParams,
    boot: &BootstrapParams,
) -> Result<Bootstrap, Error> {
    if boot.n_resamples < 2 {
        return Err(Error::Invalid(format!(
            "bootstrap with {} resample(s): a standard deviation needs at least 2",
            boot.n_resamples
        )));
    }
    let states: Vec<&str> = model.states.iter().map(String::as_str).collect();
    let modal_params = modal_params(&model.states, params)?;
    let data = experiments
        .records()
        .iter()
        .map(|r| state_data(r, &states))
        .collect::<Result<Vec<_>, _>>()?;
    // Units: (record, first pair, number of pairs).
    let mut units: Vec<(usize, usize, usize)> = Vec::new();
    for (r, d) in data.iter().enumerate() {
        let pairs = d.mat().ncols() - 1;
        match boot.unit {
            BootstrapUnit::Records => units.push((r, 0, pairs)),
            BootstrapUnit::Blocks { per_record } => {
                assert!(per_record >= 1, "bootstrap: per_record must be >= 1");
                let len = pairs / per_record;
                if len == 0 {
                    return Err(Error::Invalid(format!(
                        "record {} has {pairs} pairs: too few for {per_record} blocks",
                        r + 1
                    )));
                }
                for b in 0..per_record {
                    let start = b * len;
                    let end = if b + 1 == per_record {
                        pairs
                    } else {
                        start + len
                    };
                    units.push((r, start, end - start));
                }
            }
            BootstrapUnit::ResidualBlocks { block_len } => {
                assert!(block_len >= 1, "bootstrap: block_len must be >= 1");
                let len = block_len.min(pairs);
                for start in 0..=(pairs - len) {
                    units.push((r, start, len));
                }
            }
        }
    }
    if units.len() < 2 {
        return Err(Error::Invalid(
            "bootstrap needs at least two records or blocks".into(),
        ));
    }
    // Residuals e = Y − A_d X per record (for ResidualBlocks).
    let residuals: Vec<Mat<f64>> = match boot.unit {
        BootstrapUnit::ResidualBlocks { .. } => data
            .iter()
            .map(|d| {
                let z = d.mat();
                let m = z.ncols() - 1;
                let mut e = z.subcols(1, m).to_owned();
                faer::linalg::matmul::matmul(
                    e.as_mut(),
                    faer::Accum::Add,
                    model.a_d.as_ref(),
                    z.subcols(0, m),
                    -1.0,
                    faer::Par::Seq,
                );
                e
            })
            .collect(),
        _ => Vec::new(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(boot.seed);
    let n_modes = model.modal.modes.len();
    let mut freqs: Vec<Vec<f64>> = vec![Vec::new(); n_modes];
    let mut damps: Vec<Vec<f64>> = vec![Vec::new(); n_modes];
    let (mut n_ok, mut n_failed) = (0, 0);
    for _ in 0..boot.n_resamples {
        let result = match boot.unit {
            BootstrapUnit::ResidualBlocks { .. } => {
                // y* = A_d x + e*, e* glued from random residual blocks.
                let ys: Vec<Mat<f64>> = data
                    .iter()
                    .map(|d| {
                        let z = d.mat();
                        let m = z.ncols() - 1;
                        let mut y = Mat::<f64>::zeros(z.nrows(), m);
                        let mut k = 0;
                        while k < m {
                            let (r, s, len) = units[rng.random_range(0..units.len())];
                            let take = len.min(m - k);
                            y.as_mut()
                                .subcols_mut(k, take)
                                .copy_from(residuals[r].as_ref().subcols(s, take));
                            k += take;
                        }
                        faer::linalg::matmul::matmul(
                            y.as_mut(),
                            faer::Accum::Add,
                            model.a_d.as_ref(),
                            z.subcols(0, m),
                            1.0,
                            faer::Par::Seq,
                        );
                        y
                    })
                    .collect();
                let segments: Vec<_> = data
                    .iter()
                    .zip(&ys)
                    .map(|(d, y)| (d.mat().subcols(0, y.ncols()), y.as_ref()))
                    .collect();
                reidentify(&segments, model.dt, params, &modal_params)
            }
            _ => {
                let segments: Vec<_> = (0..units.len())
                    .map(|_| {
                        let (r, s, len) = units[rng.random_range(0..units.len())];
                        let z = data[r].mat();
                        (z.subcols(s, len), z.subcols(s + 1, len))
                    })
                    .collect();
                reidentify(&segments, model.dt, params, &modal_params)
            }
        };
        let Ok(modal) = result else {
            n_failed += 1;
            continue;
        };
        n_ok += 1;
        for pair in pair_modes(&model.modal.modes, &modal.modes, &boot.pair) {
            if pair.mac >= boot.min_mac {
                freqs[pair.a].push(modal.modes[pair.b].frequency_hz);
                damps[pair.a].push(modal.modes[pair.b].damping_ratio);
            }
        }
    }
    Ok(Bootstrap {
        modes: (0..n_modes)
            .map(|i| ModeSpread {
                std_frequency_hz: std_dev(&freqs[i]),
                std_damping_ratio: std_dev(&damps[i]),
                n_matched: freqs[i].len(),
            })
            .collect(),
        n_ok,
        n_failed,
    })
}
