//! `rotorsid linearize`: static equilibrium of a multibody model file in the
//! rotating frame and its exact modes, as modal JSON.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use rotorsid_multibody::{
    Data, EquilibriumParams, LinearizeParams, StateForm, linearize, modes, static_equilibrium,
};
use serde::Serialize;

use rotorsid_capture::write_atomic;

/// Arguments of `rotorsid linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// The model file (TOML).
    #[arg(long, required_unless_present = "blade", conflicts_with = "blade")]
    pub model: Option<PathBuf>,
    /// The aero-elastic blade instead of a model file (module cmd_blade).
    #[command(flatten)]
    pub blade: crate::cmd_blade::BladeLinArgs,
    /// Output JSON file (required with --model).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Time of the linearization [s] (matters only with yaw or gravity off the shaft).
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
    /// Newton tolerance on the residual generalized force [N m].
    #[arg(long, default_value_t = 1e-8)]
    pub tolerance: f64,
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
    let file = rotorsid_multibody::read_model_file(model_path)?;
    let model = &file.model;
    let n = model.n_dof();
    let mut data = Data::new(model);
    let eq = static_equilibrium(
        model,
        &mut data,
        args.time,
        &file.initial_q,
        &EquilibriumParams {
            tolerance: args.tolerance,
            max_iterations: 50,
            fd_step: 1e-6,
        },
        |_, _| {},
    )?;
    let mut x = eq.q.clone();
    x.extend(std::iter::repeat_n(0.0, n));
    let a = linearize(
        model,
        &mut data,
        args.time,
        &x,
        &LinearizeParams {
            form: StateForm::SecondOrder,
            q_step: 1e-3,
        },
        |_, _| {},
    );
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
            args.model
                .as_deref()
                .into_iter()
                .chain(args.blade.common.blade.as_deref().map(std::path::Path::new)),
        )?;
    }
    if args.blade.common.blade.is_some() {
        return crate::cmd_blade::linearize_blade(&args.blade, args.json.as_ref());
    }
    let model_path = args
        .model
        .clone()
        .context("--model or --blade is required")?;
    let json_path = args
        .json
        .clone()
        .context("--json OUT.json is required with --model")?;
    let out = model_document(&args, &model_path)?;
    let text = serde_json::to_string_pretty(&out)?;
    write_atomic(&json_path, text.as_bytes())?;
    eprintln!(
        "equilibrium residual {:.2e} N m after {} iterations; {} modes written to {}",
        out.equilibrium.residual,
        out.equilibrium.iterations,
        out.modes.len(),
        json_path.display()
    );
    Ok(())
}
