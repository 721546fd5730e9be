//! `rotorsid identify`: identify a time-invariant linear model from CSV records and print its modes.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, bail};
use rotorsid_capture::{
    CsvParams, DecimateParams, Detrend, Experiments, Record, read_record_with, write_atomic,
};
use rotorsid_ident::{
    BootstrapParams, BootstrapUnit, IdentParams, ModeSpread, OutputModel, PairParams,
    TimeInvariantModel, bootstrap, identify, identify_outputs,
};
use serde::Serialize;
use serde::ser::SerializeMap;

/// Arguments of `rotorsid identify`.
#[derive(Debug, Clone, clap::Args)]
pub struct IdentifyArgs {
    /// CSV records (`time,<name> [unit],...`), one experiment each; pairs
    /// (x_k, x_k+1) never span two files.
    #[arg(required = true, value_name = "FILE.csv")]
    pub files: Vec<PathBuf>,
    /// State channels, comma separated (default: every channel but `time`
    /// and the outputs).
    #[arg(long, value_delimiter = ',', value_name = "a,b,...")]
    pub states: Vec<String>,
    /// Output channels y = C x to identify, comma separated.
    #[arg(long, value_delimiter = ',', value_name = "c,d,...")]
    pub outputs: Vec<String>,
    /// A named group of states for mode labels, `name=ch,ch` (repeatable).
    #[arg(long = "groups", value_name = "NAME=CH,CH")]
    pub groups: Vec<String>,
    /// The displacement states, on which mode shapes are normalized
    /// (default: all states).
    #[arg(long, value_delimiter = ',', value_name = "q1,q2,...")]
    pub displacements: Vec<String>,
    /// Subtract each record's mean from every channel first (perturbations
    /// about the steady state).
    #[arg(long)]
    pub remove_mean: bool,
    /// Remove from every channel of each record its mean (`mean`, the same
    /// as `--remove-mean`) or its least-squares straight line in time
    /// (`linear`: a drifting sensor or a slowly changing operating point).
    #[arg(long, value_enum, value_name = "mean|linear")]
    pub detrend: Option<DetrendArg>,
    /// Decimate each record by the factor Q ≥ 2 after a zero-phase
    /// anti-alias low-pass filter (Kaiser FIR, 70 dB stopband, passband to
    /// 0.8 of the new Nyquist frequency); with `--blades`, after the
    /// multi-blade transform. Not with the periodic options (one A_k per
    /// azimuth step needs the record's own sampling).
    #[arg(long, value_name = "Q")]
    pub decimate: Option<usize>,
    /// Fail when the condition number of the state data exceeds this.
    #[arg(long, default_value_t = 1e8, value_name = "X")]
    pub max_condition: f64,
    /// Solve by truncated SVD keeping R singular values instead of failing
    /// on near-singular data.
    #[arg(long, value_name = "R")]
    pub rank: Option<usize>,
    /// Bootstrap resamples for the standard deviations of f and ζ (0: none).
    /// `state`: over records with 4 or more files, else over moving blocks
    /// of 50 one-step residuals (default 0). `era` / `ssi-cov`: over moving
    /// blocks of fit residuals / of samples (default 100).
    #[arg(long, value_name = "N")]
    pub bootstrap: Option<usize>,
    /// Seed of the bootstrap.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Relative tolerance of the CSV time step.
    #[arg(long, default_value_t = 1e-3)]
    pub time_tolerance: f64,
    /// Write the model summary as JSON to this file (atomically).
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Periodic identification (one A_k per azimuth step) and Floquet analysis.
    #[command(flatten)]
    pub periodic: crate::cmd_identify_periodic::PeriodicOptions,
    /// The method, and the options of the output-only methods.
    #[command(flatten)]
    pub oma: crate::cmd_identify_oma::OmaOptions,
}

/// Below this VAF [%] of a state's free response the channels are not the
/// state of a linear system (e.g. positions without velocities).
const MIN_STATE_VAF_PERCENT: f64 = 50.0;

/// A map serialized in the given order.
struct Ordered<'a>(&'a [(String, f64)]);

impl Serialize for Ordered<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

#[derive(Serialize)]
struct JsonIdentifiedMode<'a> {
    frequency_hz: f64,
    damping_ratio: f64,
    /// Continuous-time eigenvalue [re, im] [1/s].
    eigenvalue: [f64; 2],
    /// Damped frequency ω_d/2π [Hz].
    damped_frequency_hz: f64,
    /// Discrete-time eigenvalue exp(λ dt) [re, im] (of the identified A_d).
    discrete_eigenvalue: [f64; 2],
    label: String,
    /// Participation fraction of each group, summing to 1 (empty without groups).
    participation: Ordered<'a>,
    shape: Vec<[f64; 2]>,
    std_frequency_hz: Option<f64>,
    std_damping_ratio: Option<f64>,
    /// The verdict from the data alone (participation, bootstrap σ,
    /// early/late shift) with its numbers.
    quality: Option<&'a rotorsid_ident::ModeQuality>,
}

#[derive(Serialize)]
struct JsonRealMode<'a> {
    eigenvalue: f64,
    /// Discrete-time eigenvalue exp(λ dt).
    discrete_eigenvalue: f64,
    label: String,
    participation: Ordered<'a>,
}

#[derive(Serialize)]
struct JsonOutputs<'a> {
    names: &'a [String],
    c: Vec<Vec<f64>>,
    vaf_percent: Ordered<'a>,
    vaf_simulated_percent: Ordered<'a>,
}

#[derive(Serialize)]
struct JsonIdentifiedModel<'a> {
    kind: &'static str,
    dt: f64,
    states: &'a [String],
    singular_values: &'a [f64],
    /// σ_1/σ_R over the R singular values the solution used (R = the
    /// number of states unless `--rank`).
    condition_number: f64,
    modes: Vec<JsonIdentifiedMode<'a>>,
    real_modes: Vec<JsonRealMode<'a>>,
    vaf_percent: Ordered<'a>,
    nrmse_fit_percent: Ordered<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outputs: Option<JsonOutputs<'a>>,
}

fn parse_group(text: &str) -> anyhow::Result<(String, Vec<String>)> {
    let Some((name, members)) = text.split_once('=') else {
        bail!("--groups `{text}`: expected NAME=ch,ch");
    };
    let members: Vec<String> = members
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    if name.trim().is_empty() || members.is_empty() {
        bail!("--groups `{text}`: expected NAME=ch,ch");
    }
    Ok((name.trim().to_string(), members))
}

/// Every `--groups` option, refusing a group name given twice and a channel
/// in two groups (either would label modes by whichever group came last).
fn parse_groups(texts: &[String]) -> anyhow::Result<Vec<(String, Vec<String>)>> {
    let mut groups: Vec<(String, Vec<String>)> = Vec::with_capacity(texts.len());
    for text in texts {
        let (name, members) = parse_group(text)?;
        if groups.iter().any(|(n, _)| *n == name) {
            bail!("--groups `{text}`: the group `{name}` is given twice");
        }
        for m in &members {
            if let Some((other, _)) = groups.iter().find(|(_, ms)| ms.contains(m)) {
                bail!("--groups `{text}`: the channel `{m}` is already in the group `{other}`");
            }
        }
        groups.push((name, members));
    }
    Ok(groups)
}

/// Everything `identify` computes, for printing and JSON.
pub struct Outcome {
    /// The model.
    pub model: TimeInvariantModel,
    /// Bootstrap spreads, one per mode (when asked).
    pub spread: Option<Vec<ModeSpread>>,
    /// The output model (when asked).
    pub outputs: Option<OutputModel>,
    /// The verdict on every mode from the data alone (None: a
    /// rank-truncated model, which the assessment does not take).
    pub quality: Option<Vec<rotorsid_ident::ModeQuality>>,
    /// Number of records.
    pub n_records: usize,
}

/// How `--detrend` removes a level or a trend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum DetrendArg {
    /// The mean of each channel.
    Mean,
    /// The least-squares straight line `a + b t` of each channel.
    Linear,
}

/// The records of `args.files`, each read by format (`read_record_with`,
/// with `--time-tolerance`) and preprocessed ([`preprocess`]).
pub fn read_records(args: &IdentifyArgs) -> anyhow::Result<Vec<Record>> {
    let csv = CsvParams {
        time_tolerance: args.time_tolerance,
    };
    let mut records = Vec::with_capacity(args.files.len());
    for f in &args.files {
        records.push(read_record_with(f, &csv)?);
    }
    preprocess_records(args, records)
}

/// [`preprocess`] on every record.
pub fn preprocess_records(
    args: &IdentifyArgs,
    records: Vec<Record>,
) -> anyhow::Result<Vec<Record>> {
    records.into_iter().map(|r| preprocess(args, r)).collect()
}

/// `--decimate` (anti-alias filter, then every Q-th sample), then
/// `--detrend` / `--remove-mean`, in that order.
pub fn preprocess(args: &IdentifyArgs, record: Record) -> anyhow::Result<Record> {
    let mut r = match args.decimate {
        Some(q) if q < 2 => bail!("--decimate {q}: the factor must be at least 2"),
        Some(q) => record
            .decimate(&DecimateParams::new(q))
            .with_context(|| format!("--decimate {q}"))?,
        None => record,
    };
    match (args.detrend, args.remove_mean) {
        (Some(DetrendArg::Linear), true) => {
            bail!("--remove-mean and --detrend linear: choose one")
        }
        (Some(DetrendArg::Linear), false) => {
            r.detrend(Detrend::Linear);
        }
        (Some(DetrendArg::Mean), _) | (None, true) => {
            r.remove_mean();
        }
        (None, false) => {}
    }
    Ok(r)
}

/// Read the records and identify (no printing).
pub fn compute(args: &IdentifyArgs) -> anyhow::Result<Outcome> {
    compute_records(args, read_records(args)?)
}

/// Identify from records already read (no printing); `args.files` is not read.
pub fn compute_records(args: &IdentifyArgs, records: Vec<Record>) -> anyhow::Result<Outcome> {
    let Some(first) = records.first() else {
        bail!("no records");
    };
    let states: Vec<String> = if args.states.is_empty() {
        first
            .channel_names()
            .into_iter()
            .filter(|c| !args.outputs.iter().any(|o| o == c))
            .map(str::to_string)
            .collect()
    } else {
        args.states.clone()
    };
    let state_refs: Vec<&str> = states.iter().map(String::as_str).collect();
    let output_refs: Vec<&str> = args.outputs.iter().map(String::as_str).collect();
    // Keep only the channels used, so that records may carry other channels.
    let mut used = state_refs.clone();
    used.extend(output_refs.iter().copied());
    let records = records
        .iter()
        .map(|r| r.select(&used))
        .collect::<Result<Vec<_>, _>>()?;
    refuse_constant_channels(&records, &used)?;
    let n_records = records.len();
    let experiments = Experiments::new(records)?;
    let mut params = IdentParams::standard(args.max_condition);
    params.lsq.rank = args.rank;
    if !args.displacements.is_empty() {
        params.displacements = Some(args.displacements.clone());
    } else {
        params.displacements = default_displacements(&states);
    }
    params.groups = parse_groups(&args.groups)?;
    let model = identify(&experiments, &state_refs, &params)?;
    check_truncation(&model)?;
    let worst = worst_vaf(&model);
    if let Some((name, vaf)) = worst
        && vaf < MIN_STATE_VAF_PERCENT
    {
        bail!(
            "the channels are not the full state: the identified model's free response explains \
             VAF {vaf:.1} % of `{name}` (below {MIN_STATE_VAF_PERCENT} %); `--method state` needs every \
             q and q̇ as a channel. With only some outputs (displacements, strains, accelerations) use \
             an output-only method: `--method era` for free decays, `--method ssi-cov` for ambient response"
        );
    }
    let quality = rotorsid_ident::assess_modes(
        &experiments,
        &model,
        &params,
        &rotorsid_ident::QualityParams {
            seed: args.seed,
            ..rotorsid_ident::QualityParams::standard()
        },
    )
    .ok();
    let n_boot = args.bootstrap.unwrap_or(0);
    let spread = if n_boot > 0 {
        let unit = if n_records >= 4 {
            BootstrapUnit::Records
        } else {
            BootstrapUnit::ResidualBlocks { block_len: 50 }
        };
        let b = bootstrap(
            &experiments,
            &model,
            &params,
            &BootstrapParams {
                n_resamples: n_boot,
                unit,
                seed: args.seed,
                pair: PairParams {
                    frequency_weight: 1.0,
                },
                min_mac: 0.5,
            },
        )?;
        Some(b.modes)
    } else {
        None
    };
    let outputs = if output_refs.is_empty() {
        None
    } else {
        Some(identify_outputs(
            &experiments,
            &model,
            &output_refs,
            &params.lsq,
        )?)
    };
    Ok(Outcome {
        model,
        spread,
        quality,
        outputs,
        n_records,
    })
}

/// Without `--displacements`: the states that are not the rate of another
/// state (`X_dot`, `Xdot`, `X_rate` beside `X`, `qdN` beside `qN`), so that
/// a mode's shape is normalized on, and labelled by, a displacement and
/// never a velocity channel. None (every state) when no state is a rate.
fn default_displacements(states: &[String]) -> Option<Vec<String>> {
    let is_rate = |s: &str| {
        states.iter().any(|d| {
            let d = d.as_str();
            s.strip_prefix(d)
                .is_some_and(|rest| ["_dot", "dot", "_rate"].contains(&rest))
                || (d.starts_with('q') && s.starts_with("qd") && s[2..] == d[1..])
        })
    };
    let displacements: Vec<String> = states.iter().filter(|s| !is_rate(s)).cloned().collect();
    (displacements.len() < states.len()).then_some(displacements)
}

/// σ_1/σ_R of the state data over the R singular values the solution
/// used: the full condition number unless `--rank` truncated it.
fn used_condition_number(m: &TimeInvariantModel) -> f64 {
    m.lsq.singular_values[0] / m.lsq.singular_values[m.lsq.rank - 1]
}

/// Refuse a channel that is constant over every sample of every record: it
/// carries no dynamics, makes the state data singular (or adds a pole at
/// zero), and its VAF `100 (1 − var(y − ŷ)/var(y))` divides by zero.
pub(crate) fn refuse_constant_channels(records: &[Record], names: &[&str]) -> anyhow::Result<()> {
    for &name in names {
        let mut range = (f64::INFINITY, f64::NEG_INFINITY);
        for r in records {
            for &v in r.channel(name)? {
                range = (range.0.min(v), range.1.max(v));
            }
        }
        if range.0 == range.1 {
            bail!(
                "channel `{name}` is {} in every sample of every record: a constant channel has no \
                 dynamics to identify and no VAF (its variance is zero); leave it out of \
                 --states/--outputs",
                range.0
            );
        }
    }
    Ok(())
}

/// With `--rank R`: refuse an R above the rank of the data, and say on
/// stderr which directions the model leaves out.
fn check_truncation(m: &TimeInvariantModel) -> anyhow::Result<()> {
    let (rank, n) = (m.lsq.rank, m.states.len());
    if rank >= n {
        return Ok(());
    }
    let s = &m.lsq.singular_values;
    if !(s[rank - 1] > 0.0) {
        bail!(
            "--rank {rank}: the state data has a smaller rank (singular value {rank} is {}); \
             choose --rank below it",
            s[rank - 1]
        );
    }
    let v = &m.lsq.singular_vectors;
    // The states that carry the dropped directions (weight ≥ 10 % of the largest).
    let weights: Vec<f64> = (0..n)
        .map(|i| (rank..n).map(|j| v[(i, j)] * v[(i, j)]).sum())
        .collect();
    let top = weights.iter().copied().fold(0.0, f64::max);
    let carried: Vec<&str> = (0..n)
        .filter(|&i| weights[i] >= 0.1 * top)
        .map(|i| m.states[i].as_str())
        .collect();
    eprintln!(
        "warning: --rank {rank} of {n} states: the model is identified in the {rank} strongest \
         directions of the state data; the other {} (singular values {:.3e} .. {:.3e}, mostly \
         {}) are left out, so {} of the {n} eigenvalues are not identified",
        n - rank,
        s[rank],
        s[n - 1],
        carried.join(", "),
        n - rank
    );
    Ok(())
}

/// The state with the lowest VAF of the model's free response.
fn worst_vaf(model: &TimeInvariantModel) -> Option<(String, f64)> {
    model
        .states
        .iter()
        .zip(&model.fit.vaf_percent)
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(n, &v)| (n.clone(), v))
}

/// The JSON summary (the shape documented in the README).
pub fn to_json(outcome: &Outcome) -> anyhow::Result<String> {
    let m = &outcome.model;
    let vaf: Vec<(String, f64)> = m
        .states
        .iter()
        .cloned()
        .zip(m.fit.vaf_percent.iter().copied())
        .collect();
    let nrmse: Vec<(String, f64)> = m
        .states
        .iter()
        .cloned()
        .zip(m.fit.nrmse_fit_percent.iter().copied())
        .collect();
    type Named = Vec<(String, f64)>;
    let (out_vaf, out_vaf_sim): (Named, Named) = match &outcome.outputs {
        Some(o) => (
            o.outputs
                .iter()
                .cloned()
                .zip(o.vaf_percent.iter().copied())
                .collect(),
            o.outputs
                .iter()
                .cloned()
                .zip(o.vaf_simulated_percent.iter().copied())
                .collect(),
        ),
        None => (Vec::new(), Vec::new()),
    };
    let json = JsonIdentifiedModel {
        kind: "time-invariant",
        dt: m.dt,
        states: &m.states,
        singular_values: &m.lsq.singular_values,
        condition_number: used_condition_number(m),
        modes: m
            .modal
            .modes
            .iter()
            .enumerate()
            .map(|(i, mode)| {
                let s = outcome.spread.as_ref().map(|s| s[i]);
                let mu = (mode.eigenvalue * m.dt).exp();
                JsonIdentifiedMode {
                    frequency_hz: mode.frequency_hz,
                    damping_ratio: mode.damping_ratio,
                    eigenvalue: [mode.eigenvalue.re, mode.eigenvalue.im],
                    damped_frequency_hz: mode.damped_frequency_hz,
                    discrete_eigenvalue: [mu.re, mu.im],
                    label: mode.label.clone(),
                    participation: Ordered(&mode.participation),
                    shape: mode.shape.iter().map(|c| [c.re, c.im]).collect(),
                    std_frequency_hz: s.and_then(|s| s.std_frequency_hz),
                    std_damping_ratio: s.and_then(|s| s.std_damping_ratio),
                    quality: outcome.quality.as_ref().map(|q| &q[i]),
                }
            })
            .collect(),
        real_modes: m
            .modal
            .real_modes
            .iter()
            .map(|r| JsonRealMode {
                eigenvalue: r.eigenvalue,
                discrete_eigenvalue: (r.eigenvalue * m.dt).exp(),
                label: r.label.clone(),
                participation: Ordered(&r.participation),
            })
            .collect(),
        vaf_percent: Ordered(&vaf),
        nrmse_fit_percent: Ordered(&nrmse),
        outputs: outcome.outputs.as_ref().map(|o| JsonOutputs {
            names: &o.outputs,
            c: (0..o.c.nrows())
                .map(|i| (0..o.c.ncols()).map(|j| o.c[(i, j)]).collect())
                .collect(),
            vaf_percent: Ordered(&out_vaf),
            vaf_simulated_percent: Ordered(&out_vaf_sim),
        }),
    };
    Ok(crate::json::to_text(&json)? + "\n")
}

/// The modal table and fit as printed.
pub fn to_table(outcome: &Outcome) -> String {
    let m = &outcome.model;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "time-invariant model: {} record(s), {} sample pairs, dt = {} s, {} states",
        outcome.n_records,
        m.lsq.n_samples,
        crate::args::number(m.dt),
        m.states.len()
    );
    let _ = writeln!(
        s,
        "singular values {:.3e} .. {:.3e}, condition number {:.3e} ({:?}{})",
        m.lsq.singular_values[0],
        m.lsq.singular_values[m.lsq.singular_values.len() - 1],
        used_condition_number(m),
        m.lsq.route,
        if m.lsq.rank < m.states.len() {
            format!(", truncated to rank {}", m.lsq.rank)
        } else {
            String::new()
        }
    );
    let _ = writeln!(s);
    let boot = outcome.spread.is_some();
    let _ = write!(
        s,
        "{:>4}  {:>10}  {:>9}  {:<12}",
        "mode", "f [Hz]", "ζ [%]", "label"
    );
    if boot {
        let _ = write!(s, "  {:>10}  {:>9}", "σ f [Hz]", "σ ζ [%]");
    }
    if outcome.quality.is_some() {
        let _ = write!(s, "  {:<9}  reasons", "verdict");
    }
    let _ = writeln!(s);
    for (i, mode) in m.modal.modes.iter().enumerate() {
        let _ = write!(
            s,
            "{:>4}  {:>10.4}  {:>9.3}  {:<12}",
            i + 1,
            mode.frequency_hz,
            100.0 * mode.damping_ratio,
            mode.label
        );
        if let Some(sp) = &outcome.spread {
            let f = sp[i]
                .std_frequency_hz
                .map(|v| format!("{v:.4}"))
                .unwrap_or("-".into());
            let z = sp[i]
                .std_damping_ratio
                .map(|v| format!("{:.3}", 100.0 * v))
                .unwrap_or("-".into());
            let _ = write!(s, "  {f:>10}  {z:>9}");
        }
        if let Some(q) = &outcome.quality {
            let _ = write!(
                s,
                "  {:<9}  {}",
                q[i].verdict.name(),
                q[i].reasons.join("; ")
            );
        }
        let _ = writeln!(s);
    }
    for r in &m.modal.real_modes {
        let _ = writeln!(
            s,
            "real  λ = {:.4} 1/s (time constant {:.4} s)  {}",
            r.eigenvalue,
            -1.0 / r.eigenvalue,
            r.label
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:<12}  {:>10}  {:>14}",
        "channel", "VAF [%]", "NRMSE fit [%]"
    );
    for (i, name) in m.states.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:<12}  {:>10.4}  {:>14.4}",
            name, m.fit.vaf_percent[i], m.fit.nrmse_fit_percent[i]
        );
    }
    if let Some(o) = &outcome.outputs {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{:<12}  {:>10}  {:>14}",
            "output", "VAF [%]", "simulated [%]"
        );
        for (i, name) in o.outputs.iter().enumerate() {
            let _ = writeln!(
                s,
                "{:<12}  {:>10.4}  {:>14.4}",
                name, o.vaf_percent[i], o.vaf_simulated_percent[i]
            );
        }
    }
    s
}

/// With `--method state`: the options of the output-only methods are an error.
pub fn refuse_output_only_options(args: &IdentifyArgs) -> anyhow::Result<()> {
    let given = args.oma.given();
    if !given.is_empty() {
        bail!(
            "{} belong to the output-only methods: add --method era or --method ssi-cov",
            given.join(", ")
        );
    }
    Ok(())
}

/// Run `rotorsid identify`.
pub fn run(args: &IdentifyArgs) -> anyhow::Result<()> {
    if let Some(json) = &args.json {
        crate::args::refuse_output_that_is_an_input(
            "--json",
            json,
            args.files.iter().map(PathBuf::as_path),
        )?;
    }
    if let Some(n) = args.bootstrap
        && n > crate::args::MAX_BOOTSTRAP
    {
        bail!(
            "--bootstrap {n}: at most {} resamples (σ to about 0.7 %; each resample is a full \
             identification)",
            crate::args::MAX_BOOTSTRAP
        );
    }
    if args.oma.is_output_only() {
        return crate::cmd_identify_oma::run(args);
    }
    refuse_output_only_options(args)?;
    if args.periodic.is_periodic() {
        if args.decimate.is_some() || args.detrend == Some(DetrendArg::Linear) {
            bail!(
                "--decimate and --detrend linear are not for the periodic options (one A_k per azimuth step needs the record's own sampling and levels)"
            );
        }
        return crate::cmd_identify_periodic::run_from(args);
    }
    let outcome = compute(args)?;
    out!("{}", to_table(&outcome));
    if let Some(path) = &args.json {
        let text = to_json(&outcome)?;
        write_atomic(path, text.as_bytes()).with_context(|| "writing the JSON summary")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn groups(texts: &[&str]) -> anyhow::Result<Vec<(String, Vec<String>)>> {
        parse_groups(&texts.iter().map(|t| t.to_string()).collect::<Vec<_>>())
    }

    /// Rates are recognized by their names beside their displacement; a
    /// name that only looks like one (`qd` without `q`, `xdot` without `x`)
    /// is a displacement.
    #[test]
    fn default_displacements_leave_out_the_rates_of_other_states() {
        let v = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            default_displacements(&v(&["flap2_4", "lag", "flap2_4_dot", "lag_dot"])),
            Some(v(&["flap2_4", "lag"]))
        );
        assert_eq!(
            default_displacements(&v(&["q1", "q2", "qd1", "qd2", "a", "q1dot"])),
            Some(v(&["q1", "q2", "a"]))
        );
        assert_eq!(default_displacements(&v(&["qd1", "xdot", "y_rate"])), None);
    }

    #[test]
    fn duplicated_or_overlapping_groups_are_errors() {
        let e = groups(&["lag=q1", "lag=q2"]).unwrap_err().to_string();
        assert!(e.contains("`lag` is given twice"), "{e}");
        let e = groups(&["lag=q1", "flap=q2,q1"]).unwrap_err().to_string();
        assert!(e.contains("`q1` is already in the group `lag`"), "{e}");
        let ok = groups(&["lag=q1", "flap=q2"]).unwrap();
        assert_eq!(ok.len(), 2);
        assert_eq!(ok[1], ("flap".to_string(), vec!["q2".to_string()]));
    }
}
