//! `rotorsid identify --method era|ssi-cov`: output-only modal analysis of records (rotorsid-oma), with the stabilization diagram as data and figure.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use rotorsid_capture::{Experiments, Record, write_atomic};
use rotorsid_mbc::{BladeChannels, RecordAzimuth, mbc_record, record_shape_label};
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
    /// Output channels for `era` / `ssi-cov`, comma separated, each a name
    /// or a glob pattern (`'TipD*'`, `'Spn?ALxb1'`; default: every channel
    /// but `time`).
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
    /// Rotating records: one quantity on every blade, `[NAME=]B1,B2,B3`
    /// (repeatable; blade 1 first), transformed to the multi-blade
    /// (Coleman) channels `NAME_coll`, `NAME_cos`, `NAME_sin` before the
    /// output-only method, so that the modes come out in the fixed frame,
    /// labelled `NAME collective|BW|FW`. NAME defaults to the blade
    /// channels' name without the blade number (`OoPDefl1,OoPDefl2,OoPDefl3`
    /// → `OoPDefl`). Needs `--azimuth`.
    #[arg(long = "blades", value_name = "[NAME=]B1,B2,B3", requires = "azimuth")]
    pub blades: Vec<String>,
    /// The azimuth channel of blade 1 for `--blades` (OpenFAST `Azimuth`),
    /// in degrees or radians as its unit says (`deg`, `rad`).
    #[arg(long, value_name = "CHANNEL", requires = "blades")]
    pub azimuth: Option<String>,
    /// The azimuth channel's unit when its unit string says neither.
    #[arg(long, value_enum, value_name = "deg|rad", requires = "azimuth")]
    pub azimuth_unit: Option<AngleUnit>,
}

/// The unit of an azimuth channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AngleUnit {
    /// Degrees.
    Deg,
    /// Radians.
    Rad,
}

impl AngleUnit {
    /// The unit a channel's unit string names (`deg`, `degree(s)`, `°`;
    /// `rad`, `radian(s)`), case-insensitive; `None` for any other.
    fn from_unit(unit: &str) -> Option<Self> {
        match unit.trim().to_ascii_lowercase().as_str() {
            "deg" | "degree" | "degrees" | "°" => Some(AngleUnit::Deg),
            "rad" | "radian" | "radians" => Some(AngleUnit::Rad),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            AngleUnit::Deg => "deg",
            AngleUnit::Rad => "rad",
        }
    }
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
            (!self.blades.is_empty(), "--blades"),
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
    /// The multi-blade transform (`--blades`): the modes are in the fixed frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    multi_blade: Option<&'a MultiBlade>,
}

/// The JSON summary: the modes schema of `--method state` plus each mode's
/// order, complexity and quality verdict (and the multi-blade transform,
/// when one was applied).
pub fn to_json(result: &OmaResult, multi_blade: Option<&MultiBlade>) -> anyhow::Result<String> {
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
        multi_blade,
    };
    Ok(crate::json::to_text(&json)? + "\n")
}

/// The line that says what the multi-blade transform did.
fn multi_blade_note(mb: &MultiBlade) -> String {
    let groups: Vec<String> = mb
        .groups
        .iter()
        .map(|g| format!("{} → {}", g.blade_channels.join(","), g.channels.join(",")))
        .collect();
    format!(
        "multi-blade (Coleman) coordinates: {}; azimuth `{}` in {} (from the {}); modes in the fixed frame\n",
        groups.join("; "),
        mb.azimuth,
        mb.azimuth_unit,
        mb.azimuth_unit_from
    )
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
        crate::args::number(result.dt),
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
    let text = crate::json::to_text(&result.diagram)? + "\n";
    write_atomic(&stem.with_extension("json"), text.as_bytes())
        .with_context(|| "writing the stabilization diagram data")?;
    diagram_chart(result)
        .write(&Theme::REPORT, &stem)
        .with_context(|| "drawing the stabilization diagram")?;
    Ok(())
}

/// The multi-blade transform of `--blades` / `--azimuth`, as applied.
#[derive(Debug, Clone, Serialize)]
pub struct MultiBlade {
    /// The groups: name and blade channels, blade 1 first.
    groups: Vec<MultiBladeGroup>,
    /// The azimuth channel of blade 1.
    azimuth: String,
    /// Its unit (`deg` or `rad`) ...
    azimuth_unit: &'static str,
    /// ... and where that came from (`channel unit` or `--azimuth-unit`).
    azimuth_unit_from: &'static str,
}

#[derive(Debug, Clone, Serialize)]
struct MultiBladeGroup {
    name: String,
    blade_channels: Vec<String>,
    channels: Vec<String>,
}

/// What the output-only path computed.
pub struct OmaOutcome {
    /// The identification.
    pub result: OmaResult,
    /// Number of records.
    pub n_records: usize,
    /// The multi-blade transform, when `--blades` was given.
    pub multi_blade: Option<MultiBlade>,
}

/// The name of a blade triplet without its blade number: the channels'
/// common prefix and suffix (`OoPDefl1,OoPDefl2,OoPDefl3` → `OoPDefl`,
/// `b1_flap,b2_flap,b3_flap` → `b_flap`), separators at the seam trimmed.
fn triplet_name(channels: &[String]) -> Option<String> {
    let first = channels.first()?.as_bytes();
    let prefix = channels.iter().fold(first.len(), |n, c| {
        n.min(
            first
                .iter()
                .zip(c.as_bytes())
                .take_while(|(a, b)| a == b)
                .count(),
        )
    });
    let suffix = channels.iter().fold(first.len() - prefix, |n, c| {
        let c = c.as_bytes();
        n.min(c.len().saturating_sub(prefix)).min(
            first
                .iter()
                .rev()
                .zip(c.iter().rev())
                .take_while(|(a, b)| a == b)
                .count(),
        )
    });
    let head = channels[0][..prefix].trim_end_matches(['_', '-', '.', ' ']);
    let tail = channels[0][channels[0].len() - suffix..].trim_start_matches(['_', '-', '.', ' ']);
    let name = match (head.is_empty(), tail.is_empty()) {
        (false, false) => format!("{head}_{tail}"),
        _ => format!("{head}{tail}"),
    };
    (!name.is_empty()).then_some(name)
}

/// `--blades [NAME=]B1,B2,B3` as groups of the multi-blade transform.
fn blade_groups(specs: &[String]) -> anyhow::Result<Vec<BladeChannels>> {
    specs
        .iter()
        .map(|spec| {
            let (name, list) = match spec.split_once('=') {
                Some((n, l)) => (Some(n.trim().to_string()), l),
                None => (None, spec.as_str()),
            };
            let channels: Vec<String> = list.split(',').map(|c| c.trim().to_string()).collect();
            if channels.iter().any(String::is_empty) {
                bail!("--blades `{spec}`: an empty channel name");
            }
            let name = match name {
                Some(n) if !n.is_empty() => n,
                Some(_) => bail!("--blades `{spec}`: an empty group name before `=`"),
                None => triplet_name(&channels).with_context(|| {
                    format!(
                        "--blades `{spec}`: the channels share no name to call the group by; \
                         name it: --blades NAME={list}"
                    )
                })?,
            };
            let refs: Vec<&str> = channels.iter().map(String::as_str).collect();
            Ok(BladeChannels::new(name, &refs))
        })
        .collect()
}

/// The record in multi-blade coordinates (`rotorsid_mbc::mbc_record`),
/// the azimuth channel converted to radians first when it is in degrees.
fn to_multi_blade(
    record: &Record,
    groups: &[BladeChannels],
    azimuth: &str,
    unit_flag: Option<AngleUnit>,
) -> anyhow::Result<(Record, AngleUnit, &'static str)> {
    let where_ = record
        .source()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "the record".into());
    let j = record.channel_index(azimuth)?;
    let unit_text = record.channels()[j].unit.as_deref().unwrap_or("");
    let stated = AngleUnit::from_unit(unit_text);
    let (unit, from) = match (unit_flag, stated) {
        (Some(f), Some(s)) if f != s => bail!(
            "{where_}: --azimuth-unit {} contradicts the unit `{unit_text}` of azimuth channel `{azimuth}`",
            f.name()
        ),
        (Some(f), _) => (f, "--azimuth-unit"),
        (None, Some(s)) => (s, "channel unit"),
        (None, None) => bail!(
            "{where_}: azimuth channel `{azimuth}` has the unit `{unit_text}`, neither deg nor rad: \
             say which with --azimuth-unit deg|rad"
        ),
    };
    let converted;
    let source = if unit == AngleUnit::Deg {
        let nc = record.n_channels();
        let mut values = record.as_slice().to_vec();
        for v in values.iter_mut().skip(j).step_by(nc) {
            *v = v.to_radians();
        }
        let mut channels = record.channels().to_vec();
        channels[j].unit = Some("rad".into());
        let mut r = Record::from_sample_major(channels, record.dt(), record.t0(), values)?;
        r.metadata = record.metadata.clone();
        converted = r.with_source(record.source().map(Path::to_path_buf));
        &converted
    } else {
        record
    };
    let azimuth = RecordAzimuth::Channels {
        azimuth: azimuth.to_string(),
        speed: None,
    };
    let mbc = mbc_record(source, groups, &azimuth).with_context(|| {
        format!("{where_}: the multi-blade (Coleman) transform of the --blades channels")
    })?;
    Ok((mbc, unit, from))
}

/// Read the records (in multi-blade coordinates with `--blades`) and run
/// the output-only method (no printing).
pub fn compute(args: &IdentifyArgs) -> anyhow::Result<OmaOutcome> {
    refuse_state_options(args)?;
    blade_groups(&args.oma.blades)?;
    // read as they are: compute_records preprocesses (--decimate, --detrend,
    // --remove-mean), after the multi-blade transform with --blades
    let raw = IdentifyArgs {
        remove_mean: false,
        detrend: None,
        decimate: None,
        ..args.clone()
    };
    compute_records(args, crate::cmd_identify::read_records(&raw)?)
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

/// Run the output-only method on records as read (no printing; `args.files`
/// is not read): the multi-blade transform with `--blades`, then the
/// preprocessing (`--decimate`, `--detrend`, `--remove-mean`), then the method.
pub fn compute_records(args: &IdentifyArgs, records: Vec<Record>) -> anyhow::Result<OmaOutcome> {
    refuse_state_options(args)?;
    let o = &args.oma;
    if records.is_empty() {
        bail!("no records");
    }
    let groups = blade_groups(&o.blades)?;
    let (records, multi_blade) = match &o.azimuth {
        Some(azimuth) if !groups.is_empty() => {
            // The means go after the transform: the azimuth keeps its values.
            // So does the decimation: a wrapped azimuth must not be filtered.
            let mut out = Vec::new();
            let mut applied = (AngleUnit::Rad, "");
            for r in &records {
                let (m, unit, from) = to_multi_blade(r, &groups, azimuth, o.azimuth_unit)?;
                applied = (unit, from);
                out.push(crate::cmd_identify::preprocess(args, m)?);
            }
            let info = MultiBlade {
                groups: groups
                    .iter()
                    .map(|g| MultiBladeGroup {
                        name: g.name.clone(),
                        blade_channels: g.blade_channels.clone(),
                        channels: g.mbc_names(),
                    })
                    .collect(),
                azimuth: azimuth.clone(),
                azimuth_unit: applied.0.name(),
                azimuth_unit_from: applied.1,
            };
            (out, Some(info))
        }
        _ => (
            crate::cmd_identify::preprocess_records(args, records)?,
            None,
        ),
    };
    let channels: Vec<String> = if !o.channels.is_empty() {
        o.channels.clone()
    } else if !groups.is_empty() {
        groups.iter().flat_map(BladeChannels::mbc_names).collect()
    } else {
        records[0]
            .channel_names()
            .into_iter()
            .map(str::to_string)
            .collect()
    };
    // Names or glob patterns (`--channels 'TipD*'`), resolved on each record.
    let patterns: Vec<&str> = channels.iter().map(String::as_str).collect();
    let records = records
        .iter()
        .map(|r| r.select_matching(&patterns))
        .collect::<Result<Vec<_>, _>>()?;
    let channels: Vec<String> = records[0]
        .channel_names()
        .into_iter()
        .map(str::to_string)
        .collect();
    let refs: Vec<&str> = channels.iter().map(String::as_str).collect();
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
    if !groups.is_empty() {
        // A whirling mode is complex in multi-blade coordinates by nature
        // (its cos and sin parts 90° apart: MPC 0, MPD 45°), so the
        // complexity criteria, meant for the real modes of a fixed
        // structure, would reject every BW and FW mode.
        params.diagram.min_mpc = 0.0;
        params.diagram.max_mpd_deg = 90.0;
    }
    let mut result = match o.method {
        IdentifyMethod::Era => era(&experiments, &refs, &params)?,
        IdentifyMethod::SsiCov => ssi_cov(&experiments, &refs, &references, &params)?,
        IdentifyMethod::State => unreachable!("the state method is run by cmd_identify"),
    };
    // Fixed-frame labels: the dominant group with its whirl.
    if !groups.is_empty() {
        for m in &mut result.modes {
            m.label = record_shape_label(&m.shape_complex(), &result.channels, &groups)
                .context("labelling the modes in the fixed frame (--blades)")?
                .label;
        }
    }
    Ok(OmaOutcome {
        result,
        n_records,
        multi_blade,
    })
}

/// Run `rotorsid identify --method era|ssi-cov`.
pub fn run(args: &IdentifyArgs) -> anyhow::Result<()> {
    let outcome = compute(args)?;
    let result = &outcome.result;
    if let Some(mb) = &outcome.multi_blade {
        out!("{}", multi_blade_note(mb));
    }
    out!("{}", to_table(result, outcome.n_records));
    if let Some(path) = &args.json {
        write_atomic(
            path,
            to_json(result, outcome.multi_blade.as_ref())?.as_bytes(),
        )
        .with_context(|| "writing the JSON summary")?;
    }
    if let Some(path) = &args.oma.stabilization {
        write_diagram(result, path)?;
    }
    Ok(())
}
