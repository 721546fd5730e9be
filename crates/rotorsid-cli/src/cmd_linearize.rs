//! `rotorsid linearize`: static equilibrium of a multibody model file in the
//! rotating frame and its exact modes, as modal JSON.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use rotorsid_multibody::{Data, EquilibriumParams, linearize_at_equilibrium, modes};
use serde::Serialize;

/// Arguments of `rotorsid linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// The model file (TOML).
    #[arg(long, required_unless_present_any = ["blade", "rotor"], conflicts_with = "blade")]
    pub model: Option<PathBuf>,
    /// The B-blade rotor of a blade (`nm80`, `nrel5mw` or a blade file;
    /// `--wind`, `--rotor-speed`, `--pitch`, `--wake`, `--induction` as for
    /// `--blade`): its fixed-frame modes, with `--mbc`.
    #[arg(long, conflicts_with_all = ["model", "blade"], requires = "mbc")]
    pub rotor: Option<String>,
    /// Multi-blade coordinates (Coleman/MBC3): the rotor's fixed-frame modes
    /// labelled collective/BW/FW ("1st flap BW").
    #[arg(long, requires = "rotor")]
    pub mbc: bool,
    /// Azimuths of the MBC average, equally spaced (OpenFAST's way; for
    /// this rotor without gravity, shear or tilt one is exact).
    #[arg(long, default_value_t = 1)]
    pub mbc_azimuths: usize,
    /// The aero-elastic blade instead of a model file (module cmd_blade).
    #[command(flatten)]
    pub blade: crate::cmd_blade::BladeLinArgs,
    /// Also write the equilibrium, the state matrix and the modes as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Time of the linearization [s] (matters only with yaw or gravity off
    /// the shaft; `--model` only).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        conflicts_with = "blade"
    )]
    pub time: f64,
    /// Newton tolerance on the residual generalized force [N m], in
    /// [1e-15, 1e3] (`--model` only; the blade's steady state has its own).
    #[arg(
        long,
        default_value_t = 1e-8,
        allow_negative_numbers = true,
        conflicts_with = "blade"
    )]
    pub tolerance: f64,
}

/// The Newton tolerances [N m] `--tolerance` accepts: below 1e-15 is under
/// the rounding of a unit generalized force (Newton would never stop), above
/// 1e3 the "equilibrium" is not one.
const TOLERANCE_RANGE: std::ops::RangeInclusive<f64> = 1e-15..=1e3;

/// Above this many DOF the cost is said on stderr before the work starts.
const ANNOUNCE_DOF: usize = 100;

/// The most DOF `linearize --model` takes (estimated about a minute; a
/// chain of 500 bodies would take about two).
const MAX_DOF: usize = 400;

/// The estimated time [s] of equilibrium and linearization of `n` DOF:
/// measured on two cores (dev profile) for a chain of hinged bodies,
/// 0.78 s at 100 DOF and 6.46 s at 200, so ∝ n^3.05.
fn estimated_seconds(n: usize) -> f64 {
    0.78 * (n as f64 / 100.0).powf(3.05)
}

#[derive(Debug, Serialize)]
struct ModeJson {
    frequency_hz: f64,
    damping_ratio: f64,
    eigenvalue: [f64; 2],
    shape: Vec<[f64; 2]>,
}

#[derive(Debug, Serialize)]
struct EquilibriumJson {
    q: Vec<f64>,
    residual: f64,
    iterations: usize,
}

#[derive(Debug, Serialize)]
pub(crate) struct LinearizeJson {
    source: String,
    method: &'static str,
    states: Vec<String>,
    equilibrium: EquilibriumJson,
    /// Row-major state matrix of `[q, q̇]`.
    a: Vec<Vec<f64>>,
    modes: Vec<ModeJson>,
}

/// The static equilibrium and exact modes of a model file: the document of
/// `linearize --model --json` (no printing, no writing).
pub(crate) fn model_document(args: &LinearizeArgs, model_path: &Path) -> Result<LinearizeJson> {
    if !args.time.is_finite() {
        bail!(
            "--time {}: must be a finite time [s]",
            crate::args::number(args.time)
        );
    }
    if !TOLERANCE_RANGE.contains(&args.tolerance) {
        bail!(
            "--tolerance {}: must be in [{:e}, {:e}] N m",
            crate::args::number(args.tolerance),
            TOLERANCE_RANGE.start(),
            TOLERANCE_RANGE.end()
        );
    }
    let file = rotorsid_multibody::read_model_file(model_path)?;
    let model = &file.model;
    let n = model.n_dof();
    if n > MAX_DOF {
        bail!(
            "{}: {n} DOF: linearize takes at most {MAX_DOF} (the cost grows as n^3: about {:.0} s \
             here, {:.0} s at {MAX_DOF})",
            model_path.display(),
            estimated_seconds(n),
            estimated_seconds(MAX_DOF)
        );
    }
    if n > ANNOUNCE_DOF {
        eprintln!(
            "note: {n} DOF: equilibrium and linearization take about {:.0} s (∝ n^3)",
            estimated_seconds(n)
        );
    }
    let mut data = Data::new(model);
    let (eq, a) = linearize_at_equilibrium(
        model,
        &mut data,
        args.time,
        &file.initial_q,
        &EquilibriumParams {
            tolerance: args.tolerance,
            max_iterations: 50,
            fd_step: 1e-6,
        },
        1e-3,
    )?;
    let ms = modes(&a, 2 * n, n).context("modal analysis")?;
    let mut states: Vec<String> = model.bodies().iter().map(|b| b.name.clone()).collect();
    states.extend(model.bodies().iter().map(|b| format!("{}_dot", b.name)));
    Ok(LinearizeJson {
        source: model_path.display().to_string(),
        method: "multibody linearization (central differences, Richardson) at the static equilibrium",
        states,
        equilibrium: EquilibriumJson {
            q: eq.q.clone(),
            residual: eq.residual,
            iterations: eq.iterations,
        },
        a: a.chunks(2 * n).map(<[f64]>::to_vec).collect(),
        modes: ms
            .iter()
            .map(|m| ModeJson {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                eigenvalue: [m.eigenvalue.0, m.eigenvalue.1],
                shape: m.shape.iter().map(|z| [z.0, z.1]).collect(),
            })
            .collect(),
    })
}

/// Run `rotorsid linearize`.
pub fn run(args: LinearizeArgs) -> Result<()> {
    if let Some(json) = &args.json {
        crate::args::refuse_output_that_is_an_input(
            "--json",
            json,
            crate::args::model_and_blade_inputs(
                args.model.as_deref(),
                args.blade.common.blade.as_deref(),
            )
            .chain(args.rotor.as_deref().map(std::path::Path::new)),
        )?;
    }
    if args.blade.common.blade.is_some() {
        return crate::cmd_blade::linearize_blade(&args.blade, args.json.as_ref());
    }
    if let Some(spec) = &args.rotor {
        return crate::cmd_rotor::run(&args, spec, args.json.as_ref());
    }
    let model_path = args
        .model
        .clone()
        .context("--model or --blade is required")?;
    let out = model_document(&args, &model_path)?;
    let n = out.equilibrium.q.len();
    let eq = &out.equilibrium;
    outln!(
        "{}: {n} DOF; static equilibrium: residual {:.2e} N m after {} iterations",
        model_path.display(),
        eq.residual,
        eq.iterations
    );
    outln!("{:>4} {:>10} {:>9}", "mode", "f [Hz]", "ζ [%]");
    for (k, m) in out.modes.iter().enumerate() {
        outln!(
            "{:>4} {:>10.4} {:>9.3}",
            k + 1,
            m.frequency_hz,
            100.0 * m.damping_ratio
        );
    }
    if let Some(path) = &args.json {
        crate::json::write_json(path, &out)?;
        outln!("modes written to {}", path.display());
    }
    Ok(())
}
