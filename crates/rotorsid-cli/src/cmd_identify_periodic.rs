//! `rotorsid identify FILE.csv ... --period-samples N`: periodic identification and the Floquet table.
//!
//! The periodic path of `rotorsid identify`: when `--period-samples`,
//! `--azimuth-channel` or `--rotor-frequency-hz` is given, `cmd_identify`
//! hands its arguments to [`run_from`]
//! (the options of this path are [`PeriodicOptions`], flattened into the
//! `identify` arguments). One `A_k` per azimuth step is identified from all
//! periods of all files, the monodromy is analysed (multipliers, principal
//! frequencies by harmonic content, damping, stability) and a table is
//! printed; `--json` writes the `"kind": "periodic"` document.

use std::path::PathBuf;

use anyhow::{Context, bail};
use rotorsid_capture::{CsvParams, Record, read_csv, write_atomic};
use rotorsid_floquet::{FloquetAnalysis, FloquetParams, floquet_analysis};
use rotorsid_ident::{
    LsqParams, PeriodSource, PeriodicModel, PeriodicParams, identify_periodic, prepare_periodic,
    reconstruction_vaf,
};
use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::Value;

/// The options of the periodic path of `rotorsid identify`.
#[derive(Debug, Clone, clap::Args)]
pub struct PeriodicOptions {
    /// Samples per rotor revolution N: identify one A_k per azimuth step
    /// (periodic identification; every file starts at azimuth step 0).
    #[arg(long, value_name = "N")]
    pub period_samples: Option<usize>,
    /// Find N and each file's starting azimuth step from this channel
    /// (unit deg/degree/° for degrees, otherwise radians).
    #[arg(long, value_name = "NAME")]
    pub azimuth_channel: Option<String>,
    /// Rotor frequency [Hz]: checked against N·dt (or gives N when neither
    /// --period-samples nor --azimuth-channel is given).
    #[arg(long, value_name = "F")]
    pub rotor_frequency_hz: Option<f64>,
    /// Harmonics −H..H listed in each mode's harmonic participation.
    #[arg(long, value_name = "H", default_value_t = 2)]
    pub harmonics: usize,
    /// Also write each mode's periodic shape p(k) at every azimuth step
    /// (`periodic_shape` in the JSON, for plotting).
    #[arg(long)]
    pub periodic_shapes: bool,
}

impl Default for PeriodicOptions {
    /// No periodic option given; two harmonics listed (as on the command line).
    fn default() -> Self {
        Self {
            period_samples: None,
            azimuth_channel: None,
            rotor_frequency_hz: None,
            harmonics: 2,
            periodic_shapes: false,
        }
    }
}

impl PeriodicOptions {
    /// Whether the periodic path was asked for.
    pub fn is_periodic(&self) -> bool {
        self.period_samples.is_some()
            || self.azimuth_channel.is_some()
            || self.rotor_frequency_hz.is_some()
    }
}

/// The inputs `identify` shares with its periodic path.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// CSV files, one record (experiment) each.
    pub files: Vec<PathBuf>,
    /// State channels (default: every channel but `time` and the azimuth channel).
    pub states: Option<Vec<String>>,
    /// Subtract each channel's mean first.
    pub remove_mean: bool,
    /// Largest accepted condition number of any X̄_k.
    pub max_condition: f64,
    /// Truncated-SVD rank for every A_k (instead of failing on near-singular data).
    pub rank: Option<usize>,
    /// Write the JSON result here.
    pub json: Option<PathBuf>,
    /// Relative tolerance of the CSV time step.
    pub time_tolerance: f64,
}

/// The periodic path of `rotorsid identify`, from its arguments.
pub fn run_from(args: &crate::cmd_identify::IdentifyArgs) -> anyhow::Result<()> {
    for (given, flag) in [
        (!args.outputs.is_empty(), "--outputs"),
        (!args.groups.is_empty(), "--groups"),
        (!args.displacements.is_empty(), "--displacements"),
        (args.bootstrap.is_some_and(|n| n > 0), "--bootstrap"),
    ] {
        if given {
            bail!(
                "{flag} is not supported with periodic identification (--period-samples, --azimuth-channel, --rotor-frequency-hz)"
            );
        }
    }
    let inputs = Inputs {
        files: args.files.clone(),
        states: (!args.states.is_empty()).then(|| args.states.clone()),
        remove_mean: args.remove_mean,
        max_condition: args.max_condition,
        rank: args.rank,
        json: args.json.clone(),
        time_tolerance: args.time_tolerance,
    };
    run(&inputs, &args.periodic)
}

/// Relative tolerance on a whole number of samples per revolution.
const INTEGER_TOLERANCE: f64 = 1e-6;

/// A multiplier modulus within this of 1 is marginal (neither decaying nor
/// growing at the precision of an identified monodromy).
const MARGINAL_TOLERANCE: f64 = 1e-6;

/// Run the periodic identification and print the Floquet table.
pub fn run(inputs: &Inputs, opts: &PeriodicOptions) -> anyhow::Result<()> {
    let (doc, table) = analyse(inputs, opts)?;
    out!("{table}");
    if let Some(path) = &inputs.json {
        let text = crate::json::to_text(&doc)? + "\n";
        write_atomic(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The JSON document and the printed table.
fn analyse(inputs: &Inputs, opts: &PeriodicOptions) -> anyhow::Result<(PeriodicDocument, String)> {
    if inputs.files.is_empty() {
        bail!("no input files");
    }
    let records: Vec<Record> = inputs
        .files
        .iter()
        .map(|f| {
            read_csv(
                f,
                &CsvParams {
                    time_tolerance: inputs.time_tolerance,
                },
            )
        })
        .collect::<Result<_, _>>()?;
    let dt = records[0].dt();
    let states: Vec<String> = match &inputs.states {
        Some(s) => s.clone(),
        None => records[0]
            .channel_names()
            .into_iter()
            .filter(|n| Some(*n) != opts.azimuth_channel.as_deref())
            .map(String::from)
            .collect(),
    };
    if let Some(az) = &opts.azimuth_channel
        && states.iter().any(|s| s == az)
    {
        bail!("the azimuth channel '{az}' cannot also be a state");
    }
    let source = match (&opts.azimuth_channel, opts.period_samples) {
        (Some(_), Some(_)) => bail!("give --period-samples or --azimuth-channel, not both"),
        (Some(ch), None) => PeriodSource::Azimuth {
            channel: ch,
            integer_tolerance: INTEGER_TOLERANCE,
        },
        (None, Some(n)) => PeriodSource::Samples(n),
        (None, None) => {
            let f = opts.rotor_frequency_hz.expect("is_periodic");
            PeriodSource::Samples(samples_from_frequency(f, dt)?)
        }
    };
    let state_refs: Vec<&str> = states.iter().map(String::as_str).collect();
    crate::cmd_identify::refuse_constant_channels(&records, &state_refs)?;
    let mut prepared = prepare_periodic(&records, &state_refs, source)?;
    if inputs.remove_mean {
        for r in &mut prepared.records {
            r.remove_mean();
        }
    }
    let n_per = prepared.period_samples;
    if let Some(f) = opts.rotor_frequency_hz {
        let implied = samples_from_frequency(f, dt)?;
        if implied != n_per {
            bail!(
                "--rotor-frequency-hz {f} with dt = {dt} s means {} samples per revolution, \
                 not {n_per}",
                1.0 / (f * dt)
            );
        }
    }
    let lsq = LsqParams {
        rank: inputs.rank,
        ..LsqParams::qr(inputs.max_condition)
    };
    let model = identify_periodic(
        &prepared.series(),
        &states,
        &PeriodicParams {
            period_samples: n_per,
            lsq,
        },
    )?;
    let vaf = reconstruction_vaf(&model, &prepared.series());
    let fl = floquet_analysis(
        &model.a,
        dt,
        &FloquetParams {
            n_harmonics: opts.harmonics,
            marginal_tolerance: MARGINAL_TOLERANCE,
            keep_periodic_shapes: opts.periodic_shapes,
        },
    )?;
    let doc = document(&fl, &model, &vaf, dt);
    let table = table(&fl, &states, &vaf, &inputs.files);
    Ok((doc, table))
}

/// N = 1/(F dt), which must be a whole number.
fn samples_from_frequency(f: f64, dt: f64) -> anyhow::Result<usize> {
    if !(f.is_finite() && f > 0.0) {
        bail!("--rotor-frequency-hz {f} must be finite and > 0");
    }
    let n = 1.0 / (f * dt);
    // Beyond 2⁵³ samples neither the integer test nor usize is meaningful
    // (and no record is that long).
    if !(n < 9.0e15) {
        bail!(
            "--rotor-frequency-hz {f} with dt = {dt} s gives {n:e} samples per revolution: \
             far more than any record holds"
        );
    }
    let r = n.round();
    if r < 2.0 || ((n - r) / r).abs() > INTEGER_TOLERANCE {
        bail!(
            "--rotor-frequency-hz {f} with dt = {dt} s gives {n} samples per revolution, not a \
             whole number: resample the records or give --period-samples"
        );
    }
    Ok(r as usize)
}

/// A complex number as `[re, im]`.
pub fn pair(c: rotorsid_floquet::faer::c64) -> [f64; 2] {
    [c.re, c.im]
}

/// The `"kind": "periodic"` document of `identify --period-samples` and,
/// with its `Option` fields set, of `floquet --json`.
///
/// The fields are declared in alphabetical order, the order the document
/// had when it was a `serde_json::Value` map (both commands' files stay byte
/// for byte what they were); the `floquet`-only fields are left out when
/// `None`. The foreign structs `floquet` adds (`params`, `steady_state`,
/// `operation`, ...) are kept as [`serde_json::Value`] maps, whose keys are
/// sorted, for the same reason.
#[derive(Debug, Serialize)]
pub struct PeriodicDocument {
    /// Per azimuth step, the least-squares diagnostics of its `A_k`.
    pub azimuth_steps: AzimuthSteps,
    /// `floquet --blade`: the blade's name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blade: Option<String>,
    /// `floquet`: `flaplag` or `rigid_blade`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub case: Option<&'static str>,
    /// Sample interval (the records' time unit: s, or rad of azimuth).
    pub dt: f64,
    /// `floquet`: the exact monodromy's multipliers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact: Option<ExactBlock>,
    /// The Floquet analysis of the identified monodromy.
    pub floquet: FloquetBlock,
    /// Always `periodic`.
    pub kind: &'static str,
    /// The worst condition number over the azimuth steps.
    pub max_condition_number: f64,
    /// `floquet --blade`: the operating point (sorted map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub operation: Option<Value>,
    /// `floquet --case flaplag`: the rotor's parameters (sorted map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub params: Option<Value>,
    /// Samples per revolution N.
    pub period_samples: usize,
    /// `floquet --blade`: the equivalent reference flap–lag parameters
    /// (sorted map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_parameters: Option<Value>,
    /// `floquet --blade`: the rigid blade (sorted map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rigid_blade: Option<Value>,
    /// Rotor frequency, 1/(N dt) [1/time unit].
    pub rotor_frequency_hz: f64,
    /// The identified states, in the model's order.
    pub states: Vec<String>,
    /// `floquet`: the periodic steady state by shooting (sorted map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steady_state: Option<Value>,
    /// `floquet`: the time unit of `dt` and `frequency_hz`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<&'static str>,
    /// `floquet --blade`: the rotating flap and lag frequencies² in vacuum
    /// [per rev²].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vacuum_per_rev_squared: Option<VacuumFrequencies>,
    /// Reconstruction VAF of each state [%].
    pub vaf_percent: BTreeMap<String, f64>,
}

/// The least-squares diagnostics of each azimuth step's `A_k`.
#[derive(Debug, Serialize)]
pub struct AzimuthSteps {
    /// Columns of the data `X̄_k` used.
    pub columns: Vec<usize>,
    /// Condition number of `X̄_k`.
    pub condition_numbers: Vec<f64>,
    /// Smallest singular value of `X̄_k`.
    pub min_singular_values: Vec<f64>,
    /// Solve route (`Qr`, ...).
    pub routes: Vec<String>,
}

/// The Floquet analysis of the identified monodromy.
#[derive(Debug, Serialize)]
pub struct FloquetBlock {
    /// Stability margin 1 − ρ.
    pub margin: f64,
    /// The modes, as in the table.
    pub modes: Vec<FloquetModeDoc>,
    /// Multipliers `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// Largest multiplier modulus ρ.
    pub spectral_radius: f64,
    /// Whether ρ < 1.
    pub stable: bool,
    /// The stability verdict.
    pub verdict: rotorsid_floquet::Verdict,
}

/// One Floquet mode.
#[derive(Debug, Serialize)]
pub struct FloquetModeDoc {
    /// Damping ratio (a fraction).
    pub damping_ratio: f64,
    /// The harmonic with the largest participation.
    pub dominant_harmonic: i64,
    /// Floquet exponent `[re, im]` [1/time unit].
    pub exponent: [f64; 2],
    /// Principal frequency [1/time unit].
    pub frequency_hz: f64,
    /// `floquet`: the frequency per revolution.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_per_rev: Option<f64>,
    /// Participation of each listed harmonic.
    pub harmonic_participation: Vec<f64>,
    /// The listed harmonics −H..H.
    pub harmonics: Vec<i64>,
    /// Whether the mode is one of a complex pair.
    pub is_pair: bool,
    /// Multiplier `[re, im]`.
    pub multiplier: [f64; 2],
    /// Its modulus.
    pub multiplier_modulus: f64,
    /// `--periodic-shapes`: p(k) for k = 0..N, one row of `[re, im]` per
    /// state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodic_shape: Option<Vec<Vec<[f64; 2]>>>,
    /// Principal exponent `[re, im]` [1/time unit].
    pub principal_exponent: [f64; 2],
    /// Monodromy eigenvector `[re, im]` per state.
    pub shape: Vec<[f64; 2]>,
}

/// The exact monodromy of `floquet`.
#[derive(Debug, Serialize)]
pub struct ExactBlock {
    /// The error estimate of the converged monodromy.
    pub error_estimate: f64,
    /// Multipliers `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// Largest multiplier modulus.
    pub spectral_radius: f64,
    /// RK4 steps per revolution it converged at.
    pub steps_per_revolution: usize,
}

/// The rotating flap and lag frequencies² in vacuum [per rev²].
#[derive(Debug, Serialize)]
#[allow(non_snake_case)]
pub struct VacuumFrequencies {
    /// Flap, K.
    pub K: f64,
    /// Lag, K2.
    pub K2: f64,
}

/// The `"kind": "periodic"` JSON document ([`PeriodicDocument`] with none
/// of the `floquet` fields).
///
/// Besides the Floquet results it carries the time-invariant fields that make
/// sense per azimuth step: for each `A_k` the condition number and smallest
/// singular value of its data `X̄_k`, the number of columns used and the
/// solve route, and their worst case (`max_condition_number`).
pub fn document(
    fl: &FloquetAnalysis,
    model: &PeriodicModel,
    vaf: &[f64],
    dt: f64,
) -> PeriodicDocument {
    let states = &model.states;
    let n_states = model.states.len();
    let modes = fl
        .modes
        .iter()
        .map(|m| FloquetModeDoc {
            damping_ratio: m.damping_ratio,
            dominant_harmonic: m.dominant_harmonic,
            exponent: pair(m.exponent),
            frequency_hz: m.frequency_hz,
            frequency_per_rev: None,
            harmonic_participation: m.harmonic_participation.clone(),
            harmonics: m.harmonics.clone(),
            is_pair: m.is_pair,
            multiplier: pair(m.multiplier),
            multiplier_modulus: m.multiplier.norm(),
            periodic_shape: (!m.periodic_shape.is_empty()).then(|| {
                m.periodic_shape
                    .chunks(n_states)
                    .map(|row| row.iter().map(|c| pair(*c)).collect())
                    .collect()
            }),
            principal_exponent: pair(m.principal_exponent),
            shape: m.eigenvector.iter().map(|c| pair(*c)).collect(),
        })
        .collect();
    PeriodicDocument {
        azimuth_steps: AzimuthSteps {
            columns: model.columns.clone(),
            condition_numbers: model.condition_numbers.clone(),
            min_singular_values: model.min_singular_values.clone(),
            routes: model.routes.iter().map(|r| format!("{r:?}")).collect(),
        },
        blade: None,
        case: None,
        dt,
        exact: None,
        floquet: FloquetBlock {
            margin: fl.margin,
            modes,
            multipliers: fl.multipliers.iter().map(|c| pair(*c)).collect(),
            spectral_radius: fl.spectral_radius,
            stable: fl.stable,
            verdict: fl.verdict,
        },
        kind: "periodic",
        max_condition_number: model.max_condition_number(),
        operation: None,
        params: None,
        period_samples: fl.period_samples,
        reference_parameters: None,
        rigid_blade: None,
        rotor_frequency_hz: 1.0 / fl.period,
        states: states.clone(),
        steady_state: None,
        time: None,
        vacuum_per_rev_squared: None,
        vaf_percent: states.iter().cloned().zip(vaf.iter().copied()).collect(),
    }
}

/// The per-mode column of the Floquet table, with the verdict's tolerance.
fn mode_stability(modulus: f64) -> &'static str {
    if (modulus - 1.0).abs() <= MARGINAL_TOLERANCE {
        "marginal"
    } else if modulus < 1.0 {
        "yes"
    } else {
        "no"
    }
}

/// The printed Floquet table.
fn table(fl: &FloquetAnalysis, states: &[String], vaf: &[f64], files: &[PathBuf]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "periodic identification: {} file(s), {} states, N = {} samples per revolution \
         (rotor {:.6} Hz)",
        files.len(),
        states.len(),
        fl.period_samples,
        1.0 / fl.period
    );
    let _ = writeln!(
        out,
        "{:>4} {:>10} {:>12} {:>9} {:>4} {:>8} {:>8}",
        "mode", "|mu|", "f [Hz]", "zeta [%]", "h*", "share", "stable"
    );
    for (i, m) in fl.modes.iter().enumerate() {
        let _ = writeln!(
            out,
            "{:>4} {:>10.6} {:>12.6} {:>9.4} {:>4} {:>8.4} {:>8}",
            i + 1,
            m.multiplier.norm(),
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.dominant_harmonic,
            m.dominant_participation,
            mode_stability(m.multiplier.norm())
        );
    }
    let _ = writeln!(
        out,
        "spectral radius {:.6}, margin {:.3e}: {:?}",
        fl.spectral_radius, fl.margin, fl.verdict
    );
    let v: Vec<String> = states
        .iter()
        .zip(vaf)
        .map(|(s, v)| format!("{s} {v:.4}"))
        .collect();
    let _ = writeln!(out, "VAF [%]: {}", v.join(", "));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorsid_capture::{Channel, write_csv};
    use rotorsid_floquet::{PeriodicLinearSystem, discretize_periodic, monodromy_discrete};
    use rotorsid_ident::{SolveRoute, simulate_periodic};
    use serde_json::json;
    use std::path::Path;

    /// Damped Mathieu, T = 1 s (Ω = 2π rad/s): q̈ + c q̇ + (δ + ε cos Ωt) q = 0.
    struct Mathieu;
    impl PeriodicLinearSystem for Mathieu {
        fn dim(&self) -> usize {
            2
        }
        fn period(&self) -> f64 {
            1.0
        }
        fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
            let w = std::f64::consts::TAU;
            a.copy_from_slice(&[0.0, 1.0, -(w * w * (1.7 + 0.1 * (w * t).cos())), -0.3]);
        }
    }

    fn write_records(dir: &Path, n_per: usize, with_azimuth: bool) -> (Vec<PathBuf>, Vec<f64>) {
        let a = discretize_periodic(&mut Mathieu, n_per, 8).unwrap();
        let mut mu = monodromy_discrete(&a).unwrap().eigenvalues().unwrap();
        mu.sort_by(|x, y| x.im.total_cmp(&y.im));
        let model = PeriodicModel {
            states: vec!["q".into(), "dq".into()],
            columns: vec![0; n_per],
            condition_numbers: vec![1.0; n_per],
            min_singular_values: vec![1.0; n_per],
            routes: vec![SolveRoute::Householder; n_per],
            a,
        };
        let dt = 1.0 / n_per as f64;
        let mut files = Vec::new();
        for (r, x0) in [[1.0, 0.0], [0.0, 3.0]].iter().enumerate() {
            // With an azimuth channel the records may start anywhere; without
            // one, --period-samples means every record starts at step 0.
            let k0 = if with_azimuth { 7 * r } else { 0 };
            let d = simulate_periodic(&model, x0, k0, 4 * n_per + 1);
            let mut channels = vec![Channel::new("q", "rad"), Channel::new("dq", "rad/s")];
            let values: Vec<f64> = if with_azimuth {
                channels.push(Channel::new("psi", "deg"));
                d.chunks(2)
                    .enumerate()
                    .flat_map(|(s, c)| {
                        [c[0], c[1], ((k0 + s) % n_per) as f64 * 360.0 / n_per as f64]
                    })
                    .collect()
            } else {
                d
            };
            let rec = Record::from_sample_major(channels, dt, 0.0, values).unwrap();
            let path = dir.join(format!("run{r}.csv"));
            write_csv(&rec, &path).unwrap();
            files.push(path);
        }
        (files, mu.iter().flat_map(|m| [m.re, m.im]).collect())
    }

    fn inputs(files: Vec<PathBuf>, json: Option<PathBuf>) -> Inputs {
        Inputs {
            files,
            states: None,
            remove_mean: false,
            max_condition: 1e10,
            rank: None,
            json,
            time_tolerance: 1e-3,
        }
    }

    /// The typed document keeps the key order of the `serde_json::Value`
    /// map it replaced (alphabetical, so existing files stay byte for
    /// byte), leaves out the `floquet`-only fields, and a non-finite number
    /// in it is refused naming its path instead of being written as `null`
    /// (what `json!` did).
    #[test]
    fn the_periodic_document_is_typed_ordered_and_finite() {
        let dir = tempfile::tempdir().unwrap();
        let (files, _) = write_records(dir.path(), 50, false);
        let opts = PeriodicOptions {
            period_samples: Some(50),
            periodic_shapes: true,
            ..Default::default()
        };
        let (mut doc, _) = analyse(&inputs(files, None), &opts).unwrap();
        let text = crate::json::to_text(&doc).unwrap();
        let top: Vec<&str> = text
            .lines()
            .filter_map(|l| l.strip_prefix("  \"")?.split('"').next())
            .collect();
        assert_eq!(
            top,
            [
                "azimuth_steps",
                "dt",
                "floquet",
                "kind",
                "max_condition_number",
                "period_samples",
                "rotor_frequency_hz",
                "states",
                "vaf_percent"
            ]
        );
        let v: Value = serde_json::from_str(&text).unwrap();
        let mode = v["floquet"]["modes"][0].as_object().unwrap();
        assert!(mode.contains_key("periodic_shape") && !mode.contains_key("frequency_per_rev"));
        doc.vaf_percent.insert("q".into(), f64::NAN);
        let err = crate::json::to_text(&doc).unwrap_err().to_string();
        assert!(err.contains("`vaf_percent.q`"), "{err}");
    }

    #[test]
    fn periodic_identify_writes_the_floquet_json() {
        let dir = tempfile::tempdir().unwrap();
        let (files, mu) = write_records(dir.path(), 50, true);
        let json_path = dir.path().join("out.json");
        let opts = PeriodicOptions {
            azimuth_channel: Some("psi".into()),
            rotor_frequency_hz: Some(1.0),
            periodic_shapes: true,
            ..Default::default()
        };
        run(&inputs(files, Some(json_path.clone())), &opts).unwrap();
        let doc: Value =
            serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
        assert_eq!(doc["kind"], "periodic");
        assert_eq!(doc["period_samples"], 50);
        assert_eq!(doc["states"], json!(["q", "dq"]));
        let m = doc["floquet"]["multipliers"].as_array().unwrap();
        let mut got: Vec<[f64; 2]> = m
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        got.sort_by(|x, y| x[1].total_cmp(&y[1]));
        // Exact data of a known discrete periodic system (CSV round trip at full precision).
        for (g, e) in got.iter().flatten().zip(&mu) {
            assert!((g - e).abs() < 1e-9, "{g} vs {e}");
        }
        assert_eq!(doc["floquet"]["stable"], true);
        let mode = &doc["floquet"]["modes"][0];
        // √1.7 ≈ 1.30 rev⁻¹ resolved above Ω/2 (1 Hz rotor): harmonic 1.
        assert_eq!(mode["dominant_harmonic"], 1);
        let f = mode["frequency_hz"].as_f64().unwrap();
        assert!((f - 1.7f64.sqrt()).abs() < 0.01, "{f}");
        assert_eq!(mode["harmonic_participation"].as_array().unwrap().len(), 5);
        // The periodic shape p(k), k = 0..N, starts at the eigenvector v = p(0).
        let p = mode["periodic_shape"].as_array().unwrap();
        assert_eq!(p.len(), 50);
        let v = mode["shape"].as_array().unwrap();
        for (a, b) in p[0].as_array().unwrap().iter().zip(v) {
            for c in 0..2 {
                let (x, y) = (a[c].as_f64().unwrap(), b[c].as_f64().unwrap());
                assert!((x - y).abs() < 1e-12, "p(0) {x} vs v {y}");
            }
        }
        assert!(doc["vaf_percent"]["q"].as_f64().unwrap() > 99.99);
        // Per-azimuth diagnostics: one entry per A_k, each a usable solve
        // (κ ≥ 1 by definition, below the --max-condition limit 1e10 of `inputs`),
        // and the worst case is their maximum.
        let kappa: Vec<f64> = doc["azimuth_steps"]["condition_numbers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(kappa.len(), 50);
        assert!(kappa.iter().all(|&c| (1.0..1e10).contains(&c)), "{kappa:?}");
        let worst = kappa.iter().fold(0.0f64, |m, &c| m.max(c));
        assert_eq!(doc["max_condition_number"].as_f64().unwrap(), worst);
        let sigma_min = doc["azimuth_steps"]["min_singular_values"]
            .as_array()
            .unwrap();
        assert_eq!(sigma_min.len(), 50);
        assert!(sigma_min.iter().all(|v| v.as_f64().unwrap() > 0.0));
        // Two records of 4 periods, the first starting at step 0 and the
        // second at step 7: every step k has 8 pairs, except those the
        // shifted record's partial periods miss or add (7 or 9), summing
        // to all 2 · 4 · 50 = 400 pairs.
        let columns: Vec<u64> = doc["azimuth_steps"]["columns"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(columns.iter().sum::<u64>(), 400, "{columns:?}");
        assert!(columns.iter().all(|&c| (7..=9).contains(&c)), "{columns:?}");
    }

    #[test]
    fn a_mode_on_the_unit_circle_is_marginal_in_the_table() {
        // The tolerance is the verdict's: |μ| − 1 within 1e-6 is marginal.
        assert_eq!(mode_stability(1.0), "marginal");
        assert_eq!(mode_stability(1.0 - 1e-9), "marginal");
        assert_eq!(mode_stability(1.0 + 1e-9), "marginal");
        assert_eq!(mode_stability(0.99), "yes");
        assert_eq!(mode_stability(1.01), "no");
    }

    #[test]
    fn periodic_identify_errors_are_one_clear_sentence() {
        let dir = tempfile::tempdir().unwrap();
        let (files, _) = write_records(dir.path(), 50, false);
        // Only the first file's first period and a bit: too little data.
        let short = Record::from_sample_major(
            vec![Channel::new("q", "rad"), Channel::new("dq", "rad/s")],
            0.02,
            0.0,
            (0..60).map(|i| (i as f64 * 0.1).sin()).collect(),
        )
        .unwrap();
        let short_path = dir.path().join("short.csv");
        write_csv(&short, &short_path).unwrap();
        let opts = PeriodicOptions {
            period_samples: Some(25),
            ..Default::default()
        };
        let err = analyse(&inputs(vec![short_path], None), &opts).unwrap_err();
        let msg = format!("{err:#}");
        assert!(
            msg.contains("too little data") && msg.contains("complete periods"),
            "{msg}"
        );
        // A rotor frequency that does not match N·dt.
        let opts = PeriodicOptions {
            period_samples: Some(50),
            rotor_frequency_hz: Some(1.1),
            ..Default::default()
        };
        let err = analyse(&inputs(files.clone(), None), &opts).unwrap_err();
        assert!(format!("{err:#}").contains("not a whole number"), "{err:#}");
        // A rotor frequency so low that N would not fit an integer.
        let opts = PeriodicOptions {
            rotor_frequency_hz: Some(1e-300),
            ..Default::default()
        };
        let err = analyse(&inputs(files.clone(), None), &opts).unwrap_err();
        assert!(format!("{err:#}").contains("far more than"), "{err:#}");
        // An unknown azimuth channel names the file.
        let opts = PeriodicOptions {
            azimuth_channel: Some("azimuth".into()),
            ..Default::default()
        };
        let err = analyse(&inputs(files, None), &opts).unwrap_err();
        let msg = format!("{err:#}");
        assert!(msg.contains("azimuth") && msg.contains("run0.csv"), "{msg}");
    }

    #[test]
    fn the_identify_command_line_takes_the_periodic_path() {
        use clap::Parser;
        #[derive(Parser)]
        struct Line {
            #[command(flatten)]
            args: crate::cmd_identify::IdentifyArgs,
        }
        let dir = tempfile::tempdir().unwrap();
        let (files, mu) = write_records(dir.path(), 50, false);
        let out = dir.path().join("p.json");
        let mut argv: Vec<String> = vec!["identify".into()];
        argv.extend(files.iter().map(|f| f.display().to_string()));
        argv.extend(
            [
                "--period-samples",
                "50",
                "--rotor-frequency-hz",
                "1",
                "--json",
            ]
            .map(String::from),
        );
        argv.push(out.display().to_string());
        let line = Line::try_parse_from(&argv).unwrap();
        crate::cmd_identify::run(&line.args).unwrap();
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(doc["kind"], "periodic");
        assert_eq!(doc["period_samples"], 50);
        let mut pairs: Vec<[f64; 2]> = doc["floquet"]["multipliers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        pairs.sort_by(|x, y| x[1].total_cmp(&y[1]));
        for (g, e) in pairs.iter().flatten().zip(&mu) {
            assert!((g - e).abs() < 1e-9, "{g} vs {e}");
        }
        // Unsupported combinations are refused in one sentence.
        argv.push("--bootstrap".into());
        argv.push("5".into());
        let line = Line::try_parse_from(&argv).unwrap();
        let err = crate::cmd_identify::run(&line.args).unwrap_err();
        assert!(
            format!("{err:#}").contains("--bootstrap is not supported"),
            "{err:#}"
        );
    }
}
