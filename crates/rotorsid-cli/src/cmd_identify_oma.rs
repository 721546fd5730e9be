//! `rotorsid identify --method era|ssi-cov`: output-only modal analysis of records (rotorsid-oma), with the stabilization diagram as data and figure.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use rotorsid_capture::{Experiments, Record, write_atomic};
use rotorsid_oma::{OmaParams, OmaResult, Selection, Stability, era, ssi_cov};
use serde::Serialize;

use crate::cmd_identify::IdentifyArgs;
use rotorsid_plot::{Chart, Legend, Series, Style, Theme};

/// The identification method of `rotorsid identify`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum IdentifyMethod {
    /// Least squares on the full state (every q and q̇ as a channel).
    #[default]
    State,
    /// Eigensystem realization of free decays / impulse responses (any outputs).
    Era,
    /// Covariance-driven stochastic subspace identification of ambient response.
    SsiCov,
}

/// The options of the output-only methods.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct OmaOptions {
    /// Identification method: `state` (full-state least squares), `era`
    /// (free decays, impulse responses) or `ssi-cov` (ambient response).
    #[arg(long, value_enum, default_value_t = IdentifyMethod::State)]
    pub method: IdentifyMethod,
    /// Output channels for `era` / `ssi-cov`, comma separated (default:
    /// every channel but `time`).
    #[arg(long, value_delimiter = ',', value_name = "a,b,...")]
    pub channels: Vec<String>,
    /// Reference channels for `ssi-cov` (a subset of the channels; default: all).
    #[arg(long, value_delimiter = ',', value_name = "a,b,...")]
    pub references: Vec<String>,
    /// Report the physical poles of this model order instead of the
    /// clusters of the stabilization diagram.
    #[arg(long, value_name = "N", conflicts_with = "max_order")]
    pub order: Option<usize>,
    /// Highest order of the stabilization diagram (default 40, or `--order`).
    #[arg(long, value_name = "N")]
    pub max_order: Option<usize>,
    /// Block rows of the Hankel matrix (default ⌈2·max order / channels⌉).
    #[arg(long, value_name = "I")]
    pub block_rows: Option<usize>,
    /// Draw the stabilization diagram to OUT.png (+ .svg beside it) and
    /// write its data to OUT.json.
    #[arg(long, value_name = "OUT.png")]
    pub stabilization: Option<PathBuf>,
}

impl OmaOptions {
    /// True for `era` and `ssi-cov`.
    pub fn is_output_only(&self) -> bool {
        self.method != IdentifyMethod::State
    }

    /// The output-only options given, for the error when `state` is used with them.
    pub fn given(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        let flags = [
            (!self.channels.is_empty(), "--channels"),
            (!self.references.is_empty(), "--references"),
            (self.order.is_some(), "--order"),
            (self.max_order.is_some(), "--max-order"),
            (self.block_rows.is_some(), "--block-rows"),
            (self.stabilization.is_some(), "--stabilization"),
        ];
        for (on, name) in flags {
            if on {
                v.push(name);
            }
        }
        v
    }
}

#[derive(Serialize)]
struct JsonOmaMode<'a> {
    frequency_hz: f64,
    damping_ratio: f64,
    /// Continuous-time eigenvalue [re, im] [1/s].
    eigenvalue: [f64; 2],
    damped_frequency_hz: f64,
    /// exp(λ dt) [re, im].
    discrete_eigenvalue: [f64; 2],
    label: &'a str,
    shape: &'a [[f64; 2]],
    std_frequency_hz: Option<f64>,
    std_damping_ratio: Option<f64>,
    order: usize,
    mpc: f64,
    mpd_deg: f64,
    spread_frequency_hz: Option<f64>,
    spread_damping_ratio: Option<f64>,
    quality: &'a rotorsid_oma::Quality,
}

#[derive(Serialize)]
struct JsonOma<'a> {
    kind: &'static str,
    method: rotorsid_oma::Method,
    dt: f64,
    channels: &'a [String],
    references: &'a [String],
    block_rows: usize,
    n_samples: usize,
    singular_values: &'a [f64],
    order_from_gap: usize,
    orders: &'a [usize],
    modes: Vec<JsonOmaMode<'a>>,
    bootstrap: rotorsid_oma::BootstrapSummary,
}

/// The JSON summary: the modes schema of `--method state` plus each mode's
/// order, complexity and quality verdict.
pub fn to_json(result: &OmaResult) -> anyhow::Result<String> {
    let modes = result
        .modes
        .iter()
        .map(|m| {
            let lambda = rotorsid_ident::C64::new(m.eigenvalue[0], m.eigenvalue[1]);
            let mu = (lambda * result.dt).exp();
            JsonOmaMode {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                eigenvalue: m.eigenvalue,
                damped_frequency_hz: m.damped_frequency_hz,
                discrete_eigenvalue: [mu.re, mu.im],
                label: &m.label,
                shape: &m.shape,
                std_frequency_hz: m.std_frequency_hz,
                std_damping_ratio: m.std_damping_ratio,
                order: m.order,
                mpc: m.quality.mpc,
                mpd_deg: m.mpd_deg,
                spread_frequency_hz: m.spread_frequency_hz,
                spread_damping_ratio: m.spread_damping_ratio,
                quality: &m.quality,
            }
        })
        .collect();
    let json = JsonOma {
        kind: "output-only",
        method: result.method,
        dt: result.dt,
        channels: &result.channels,
        references: &result.references,
        block_rows: result.block_rows,
        n_samples: result.n_samples,
        singular_values: &result.singular_values,
        order_from_gap: result.order_from_gap,
        orders: &result.diagram.orders,
        modes,
        bootstrap: result.bootstrap,
    };
    let mut text = serde_json::to_string_pretty(&json)?;
    text.push('\n');
    Ok(text)
}

/// The modal table as printed.
pub fn to_table(result: &OmaResult, n_records: usize) -> String {
    let mut s = String::new();
    let method = match result.method {
        rotorsid_oma::Method::Era => "ERA",
        rotorsid_oma::Method::SsiCov => "SSI-COV",
    };
    let _ = writeln!(
        s,
        "{method}: {n_records} record(s), {} samples, dt = {} s, channels {}, {} block rows",
        result.n_samples,
        result.dt,
        result.channels.join(","),
        result.block_rows
    );
    let _ = writeln!(
        s,
        "stabilization diagram: orders {}..{}, {} poles, {} physical modes by clustering; \
         largest singular-value gap at order {}",
        result.diagram.orders.first().copied().unwrap_or(0),
        result.diagram.orders.last().copied().unwrap_or(0),
        result.diagram.poles.len(),
        result.diagram.clusters.len(),
        result.order_from_gap
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{:>4}  {:>10}  {:>9}  {:>10}  {:>9}  {:>5}  {:>5}  {:<9}  {:<12}",
        "mode", "f [Hz]", "ζ [%]", "σ f [Hz]", "σ ζ [%]", "order", "MPC", "quality", "label"
    );
    for (i, m) in result.modes.iter().enumerate() {
        let f = m
            .std_frequency_hz
            .map(|v| format!("{v:.4}"))
            .unwrap_or("-".into());
        let z = m
            .std_damping_ratio
            .map(|v| format!("{:.3}", 100.0 * v))
            .unwrap_or("-".into());
        let verdict = m.quality.verdict.name();
        let _ = writeln!(
            s,
            "{:>4}  {:>10.4}  {:>9.3}  {f:>10}  {z:>9}  {:>5}  {:>5.2}  {verdict:<9}  {:<12}",
            i + 1,
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.order,
            m.quality.mpc,
            m.label
        );
    }
    let reasons: Vec<String> = result
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.quality.reasons.is_empty())
        .map(|(i, m)| format!("mode {}: {}", i + 1, m.quality.reasons.join("; ")))
        .collect();
    if !reasons.is_empty() {
        let _ = writeln!(s);
        for r in reasons {
            let _ = writeln!(s, "{r}");
        }
    }
    s
}

/// The stabilization diagram as a chart: poles by frequency and order,
/// one series per class.
fn diagram_chart(result: &OmaResult) -> Chart {
    let classes: [(&str, usize); 4] = [
        ("physical mode (cluster)", 0),
        ("stable in f, ζ, MAC", 2),
        ("stable in f", 4),
        ("new or rejected", 6),
    ];
    let mut points = vec![Vec::new(); classes.len()];
    for p in &result.diagram.poles {
        let class = if p.cluster.is_some() {
            0
        } else if p.physical && p.stability == Stability::Stable {
            1
        } else if p.physical && p.stability != Stability::New {
            2
        } else {
            3
        };
        points[class].push((p.frequency_hz, p.order as f64));
    }
    Chart {
        title: "Stabilization diagram".into(),
        x_label: "frequency [Hz]".into(),
        y_label: "model order [-]".into(),
        log_y: false,
        legend: Legend::UpperRight,
        series: classes
            .iter()
            .zip(points)
            .filter(|(_, pts)| !pts.is_empty())
            .map(|(&(name, color), pts)| Series {
                name: name.into(),
                points: pts,
                style: Style::Markers,
                color,
            })
            .collect(),
    }
}

fn write_diagram(result: &OmaResult, out: &Path) -> anyhow::Result<()> {
    let stem = out.with_extension("");
    let mut text = serde_json::to_string_pretty(&result.diagram)?;
    text.push('\n');
    write_atomic(&stem.with_extension("json"), text.as_bytes())
        .with_context(|| "writing the stabilization diagram data")?;
    diagram_chart(result)
        .write(&Theme::REPORT, &stem)
        .with_context(|| "drawing the stabilization diagram")?;
    Ok(())
}

/// Read the records and run the output-only method (no printing).
pub fn compute(args: &IdentifyArgs) -> anyhow::Result<(OmaResult, usize)> {
    refuse_state_options(args)?;
    compute_records(args, crate::cmd_identify::read_records(args)?)
}

/// The options of `--method state` given to an output-only method are an error.
fn refuse_state_options(args: &IdentifyArgs) -> anyhow::Result<()> {
    let o = &args.oma;
    let mut wrong: Vec<&str> = Vec::new();
    for (on, name) in [
        (!args.states.is_empty(), "--states"),
        (!args.outputs.is_empty(), "--outputs"),
        (!args.groups.is_empty(), "--groups"),
        (!args.displacements.is_empty(), "--displacements"),
        (args.rank.is_some(), "--rank"),
        (args.periodic.is_periodic(), "the periodic options"),
    ] {
        if on {
            wrong.push(name);
        }
    }
    if !wrong.is_empty() {
        bail!(
            "{} belong to --method state; the output-only methods take --channels (and --references)",
            wrong.join(", ")
        );
    }
    if o.method == IdentifyMethod::Era && !o.references.is_empty() {
        bail!("--references belong to --method ssi-cov (ERA uses every record as a reference)");
    }
    Ok(())
}

/// Run the output-only method on records already read (no printing);
/// `args.files` is not read.
pub fn compute_records(
    args: &IdentifyArgs,
    records: Vec<Record>,
) -> anyhow::Result<(OmaResult, usize)> {
    refuse_state_options(args)?;
    let o = &args.oma;
    let Some(first) = records.first() else {
        bail!("no records");
    };
    let channels: Vec<String> = if o.channels.is_empty() {
        first
            .channel_names()
            .into_iter()
            .map(str::to_string)
            .collect()
    } else {
        o.channels.clone()
    };
    let refs: Vec<&str> = channels.iter().map(String::as_str).collect();
    let records = records
        .iter()
        .map(|r| r.select(&refs))
        .collect::<Result<Vec<_>, _>>()?;
    let n_records = records.len();
    let experiments = Experiments::new(records)?;
    let references: Vec<&str> = o.references.iter().map(String::as_str).collect();
    let max_order = o.max_order.or(o.order).unwrap_or(40);
    let q = if references.is_empty() {
        refs.len()
    } else {
        refs.len().min(references.len())
    };
    let mut params = OmaParams::standard(max_order, q);
    if let Some(i) = o.block_rows {
        params.block_rows = i;
    }
    if let Some(n) = o.order {
        params.selection = Selection::Order(n);
    }
    params.bootstrap.n_resamples = args.bootstrap.unwrap_or(100);
    params.bootstrap.seed = args.seed;
    let result = match o.method {
        IdentifyMethod::Era => era(&experiments, &refs, &params)?,
        IdentifyMethod::SsiCov => ssi_cov(&experiments, &refs, &references, &params)?,
        IdentifyMethod::State => unreachable!("the state method is run by cmd_identify"),
    };
    Ok((result, n_records))
}

/// Run `rotorsid identify --method era|ssi-cov`.
pub fn run(args: &IdentifyArgs) -> anyhow::Result<()> {
    let (result, n_records) = compute(args)?;
    out!("{}", to_table(&result, n_records));
    if let Some(path) = &args.json {
        write_atomic(path, to_json(&result)?.as_bytes())
            .with_context(|| "writing the JSON summary")?;
    }
    if let Some(path) = &args.oma.stabilization {
        write_diagram(&result, path)?;
    }
    Ok(())
}
