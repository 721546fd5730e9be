//! From a stabilization diagram to physical modes: selection, bootstrap uncertainty of f and ζ, and the quality verdict from the data alone.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rotorsid_ident::{C64, ModalParams, Verdict, mac};
use serde::Serialize;

use crate::stabilization::mean_std;
use crate::{Error, Pole, Realization, StabilizationDiagram};

/// Which poles become the reported modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// The clusters of the stabilization diagram (order chosen by the diagram).
    Clusters,
    /// Every physical pole (hard criteria) of the realization at this order.
    Order(usize),
}

/// Knobs of the bootstrap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BootstrapParams {
    /// Number of resamples (0: no bootstrap).
    pub n_resamples: usize,
    /// Number of blocks the data are cut into (ERA: moving blocks of the
    /// noise estimate of each record; SSI-COV: contiguous blocks of samples
    /// of each record).
    pub n_blocks: usize,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// A resampled pole matches a mode when `|Δf|/f` is at most this ...
    pub max_frequency_difference: f64,
    /// ... and its MAC with the mode at least this.
    pub min_mac: f64,
}

impl BootstrapParams {
    /// 100 resamples of 20 blocks, seed 1, matching within 5 % in f and MAC ≥ 0.8.
    pub fn standard() -> Self {
        BootstrapParams {
            n_resamples: 100,
            n_blocks: 20,
            seed: 1,
            max_frequency_difference: 0.05,
            min_mac: 0.8,
        }
    }

    /// No bootstrap.
    pub fn none() -> Self {
        BootstrapParams {
            n_resamples: 0,
            ..Self::standard()
        }
    }
}

/// Thresholds of the output-only quality verdict (the criteria a
/// stabilization diagram and its bootstrap can check; the state-space
/// assessment of `rotorsid_ident::quality` has its own knobs,
/// `rotorsid_ident::QualityParams`). Both give the one [`Verdict`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QualityParams {
    /// Good needs a bootstrap `σ_f / f` at most this (e.g. 0.01).
    pub max_relative_std_frequency: f64,
    /// Good needs a bootstrap `σ_ζ / ζ` at most this (e.g. 0.3).
    pub max_relative_std_damping: f64,
    /// Good needs the mode in at least this fraction of the orders (e.g. 0.5).
    pub min_order_fraction: f64,
    /// Good needs a match in at least this fraction of the resamples (e.g. 0.9).
    pub min_matched_fraction: f64,
}

impl QualityParams {
    /// σ_f/f ≤ 1 %, σ_ζ/ζ ≤ 30 %, in half the orders, matched in 90 % of the resamples.
    pub fn standard() -> Self {
        QualityParams {
            max_relative_std_frequency: 0.01,
            max_relative_std_damping: 0.3,
            min_order_fraction: 0.5,
            min_matched_fraction: 0.9,
        }
    }
}

/// The quality of one mode from what the data alone say, with the numbers behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Quality {
    /// The verdict, in the one verdict type of the workspace
    /// ([`rotorsid_ident::Verdict`]): good when every criterion is met,
    /// uncertain when one is missed by less than a factor 3 (or there is no
    /// bootstrap), poor when one is missed by a factor 3 or more.
    pub verdict: Verdict,
    /// Bootstrap `σ_f / f` (`None` without bootstrap).
    pub relative_std_frequency: Option<f64>,
    /// Bootstrap `σ_ζ / |ζ|` (`None` without bootstrap).
    pub relative_std_damping: Option<f64>,
    /// Fraction of the diagram's orders in which the mode is stable.
    pub order_fraction: f64,
    /// Fraction of the resamples in which the mode was found (`None` without bootstrap).
    pub matched_fraction: Option<f64>,
    /// Modal phase collinearity of the shape (1: real mode).
    pub mpc: f64,
    /// Why the verdict is not good, one phrase per missed criterion.
    pub reasons: Vec<String>,
}

/// One identified mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OmaMode {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Damped frequency [Hz].
    pub damped_frequency_hz: f64,
    /// Damping ratio (fraction).
    pub damping_ratio: f64,
    /// Continuous eigenvalue `[Re λ, Im λ]` [1/s].
    pub eigenvalue: [f64; 2],
    /// Shape over the channels `[Re, Im]`, largest entry 1.
    pub shape: Vec<[f64; 2]>,
    /// The channel with the largest shape entry.
    pub label: String,
    /// Model order of the representative pole.
    pub order: usize,
    /// Mean phase deviation [deg].
    pub mpd_deg: f64,
    /// Standard deviation of f over the orders of its cluster [Hz] (`None`: not in a cluster).
    pub spread_frequency_hz: Option<f64>,
    /// Standard deviation of ζ over the orders of its cluster.
    pub spread_damping_ratio: Option<f64>,
    /// Bootstrap standard deviation of f [Hz] (`None` with fewer than 2 matches).
    pub std_frequency_hz: Option<f64>,
    /// Bootstrap standard deviation of ζ.
    pub std_damping_ratio: Option<f64>,
    /// The verdict and its numbers.
    pub quality: Quality,
}

impl OmaMode {
    /// The shape as complex numbers.
    pub fn shape_complex(&self) -> Vec<C64> {
        self.shape.iter().map(|v| C64::new(v[0], v[1])).collect()
    }
}

/// The poles chosen as modes: each with its cluster (if any).
pub(crate) fn select(
    diagram: &StabilizationDiagram,
    selection: Selection,
) -> Result<Vec<(&Pole, Option<usize>)>, Error> {
    match selection {
        Selection::Clusters => Ok(diagram
            .clusters
            .iter()
            .enumerate()
            .map(|(k, c)| (&diagram.poles[c.representative], Some(k)))
            .collect()),
        Selection::Order(n) => {
            if !diagram.orders.contains(&n) {
                return Err(Error::Invalid(format!(
                    "order {n} is not in the stabilization diagram (orders {:?})",
                    diagram.orders
                )));
            }
            Ok(diagram
                .poles
                .iter()
                .filter(|p| p.order == n && p.physical)
                .map(|p| (p, p.cluster))
                .collect())
        }
    }
}

fn std_dev(v: &[f64]) -> Option<f64> {
    (v.len() >= 2).then(|| mean_std(v.iter().copied()).1)
}

/// The reported modes: selection, bootstrap over `resample` (which builds
/// one resampled realization from the generator), quality.
pub(crate) fn finish(
    diagram: &StabilizationDiagram,
    channels: &[String],
    selection: Selection,
    bootstrap: &BootstrapParams,
    quality: &QualityParams,
    mut resample: impl FnMut(&mut ChaCha8Rng, usize) -> Result<Realization, Error>,
) -> Result<(Vec<OmaMode>, BootstrapSummary), Error> {
    let chosen = select(diagram, selection)?;
    let order = chosen.iter().map(|(p, _)| p.order).max().unwrap_or(0);
    let mut freqs = vec![Vec::new(); chosen.len()];
    let mut damps = vec![Vec::new(); chosen.len()];
    let mut n_failed = 0;
    if bootstrap.n_resamples > 0 && order > 0 {
        let mut rng = ChaCha8Rng::seed_from_u64(bootstrap.seed);
        let modal = ModalParams::named(channels.to_vec());
        for _ in 0..bootstrap.n_resamples {
            let analysis = resample(&mut rng, order)
                .and_then(|r| r.modes(order, &modal, diagram.params.nyquist_margin));
            let Ok(analysis) = analysis else {
                n_failed += 1;
                continue;
            };
            for (k, (p, _)) in chosen.iter().enumerate() {
                let best = analysis
                    .modes
                    .iter()
                    .map(|m| {
                        let df = (m.frequency_hz - p.frequency_hz).abs() / p.frequency_hz;
                        (df + 1.0 - mac(&m.shape, &p.shape), df, m)
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                if let Some((_, df, m)) = best
                    && df <= bootstrap.max_frequency_difference
                    && mac(&m.shape, &p.shape) >= bootstrap.min_mac
                {
                    freqs[k].push(m.frequency_hz);
                    damps[k].push(m.damping_ratio);
                }
            }
        }
    }
    let n_ok = bootstrap.n_resamples.min(bootstrap.n_resamples - n_failed);
    let modes = chosen
        .iter()
        .enumerate()
        .map(|(k, &(p, cluster))| {
            let c = cluster.map(|c| &diagram.clusters[c]);
            let std_f = std_dev(&freqs[k]);
            let std_z = std_dev(&damps[k]);
            let matched = (bootstrap.n_resamples > 0)
                .then(|| freqs[k].len() as f64 / bootstrap.n_resamples as f64);
            let q = verdict(
                std_f.map(|s| s / p.frequency_hz),
                std_z.map(|s| s / p.damping_ratio.abs().max(f64::MIN_POSITIVE)),
                c.map_or(0.0, |c| c.order_fraction),
                matched,
                p.mpc,
                quality,
            );
            let lambda = C64::new(p.eigenvalue[0], p.eigenvalue[1]);
            OmaMode {
                frequency_hz: p.frequency_hz,
                damped_frequency_hz: lambda.im / std::f64::consts::TAU,
                damping_ratio: p.damping_ratio,
                eigenvalue: p.eigenvalue,
                shape: p.shape.iter().map(|v| [v.re, v.im]).collect(),
                label: dominant(&p.shape, channels),
                order: p.order,
                mpd_deg: p.mpd_deg,
                spread_frequency_hz: c.map(|c| c.spread_frequency_hz),
                spread_damping_ratio: c.map(|c| c.spread_damping_ratio),
                std_frequency_hz: std_f,
                std_damping_ratio: std_z,
                quality: q,
            }
        })
        .collect();
    Ok((
        modes,
        BootstrapSummary {
            n_resamples: bootstrap.n_resamples,
            n_ok,
            order,
        },
    ))
}

fn dominant(shape: &[C64], channels: &[String]) -> String {
    let i = (0..shape.len())
        .max_by(|&a, &b| shape[a].norm().total_cmp(&shape[b].norm()).then(b.cmp(&a)))
        .unwrap_or(0);
    channels.get(i).cloned().unwrap_or_default()
}

/// What the bootstrap did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct BootstrapSummary {
    /// Resamples asked for.
    pub n_resamples: usize,
    /// Resamples whose realization succeeded.
    pub n_ok: usize,
    /// The order realized in each resample (the largest representative order).
    pub order: usize,
}

fn verdict(
    rel_f: Option<f64>,
    rel_z: Option<f64>,
    order_fraction: f64,
    matched: Option<f64>,
    mpc: f64,
    q: &QualityParams,
) -> Quality {
    let mut reasons = Vec::new();
    let mut worst: f64 = 1.0; // the largest factor by which a criterion is missed
    let mut miss = |missed: bool, text: String, factor: f64| {
        if missed {
            reasons.push(text);
            worst = worst.max(factor);
        }
    };
    match rel_f {
        Some(v) => {
            let lim = q.max_relative_std_frequency;
            miss(
                v > lim,
                format!("bootstrap σ_f/f {v:.2e} above {lim:.2e}"),
                v / lim,
            );
        }
        None => miss(true, "no bootstrap σ_f".into(), 1.0),
    }
    match rel_z {
        Some(v) => {
            let lim = q.max_relative_std_damping;
            miss(
                v > lim,
                format!("bootstrap σ_ζ/ζ {v:.2} above {lim:.2}"),
                v / lim,
            );
        }
        None => miss(true, "no bootstrap σ_ζ".into(), 1.0),
    }
    let lim = q.min_order_fraction;
    miss(
        order_fraction < lim,
        format!("stable in {order_fraction:.2} of the orders, below {lim:.2}"),
        lim / order_fraction.max(1e-12),
    );
    if let Some(m) = matched {
        let lim = q.min_matched_fraction;
        miss(
            m < lim,
            format!("found in {m:.2} of the resamples, below {lim:.2}"),
            lim / m.max(1e-12),
        );
    }
    let verdict = if worst >= 3.0 {
        Verdict::Poor
    } else if reasons.is_empty() {
        Verdict::Good
    } else {
        Verdict::Uncertain
    };
    Quality {
        verdict,
        relative_std_frequency: rel_f,
        relative_std_damping: rel_z,
        order_fraction,
        matched_fraction: matched,
        mpc,
        reasons,
    }
}
