//! `rotorsid simulate --blade` and `rotorsid linearize --blade`: the coupled
//! aero-elastic blade (rotorsid-aeroelastic): free-decay experiments written
//! as capture CSV, and exact modes as the modal JSON of `rotorsid identify`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use rotorsid_aero::{InductionLayout, OperatingPoint, Wake};
use rotorsid_aeroelastic::experiment::{
    DecayParams, DecayRun, Perturbation, free_decay_with_progress, hinge_angle_channel,
    hinge_rate_channel,
};
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::{SteadyParams, SteadyState, steady_state};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};
use serde::Serialize;

use crate::args::{BladeArgs, load_blade_damped};

/// Aerodynamics on/off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AeroArg {
    /// Coupled.
    On,
    /// The structure alone.
    Off,
}

/// `--blade` options of `rotorsid simulate`.
#[derive(Debug, Clone, Args)]
pub struct BladeSimArgs {
    /// The blade, wind and models.
    #[command(flatten)]
    pub common: BladeArgs,
    /// Scale on the reference perturbation (flap 10–20 %, torsion 60 %, lag 80–100 %).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude_scale: f64,
}

/// `--blade` options of `rotorsid linearize`.
#[derive(Debug, Clone, Args)]
pub struct BladeLinArgs {
    /// The blade, wind and models.
    #[command(flatten)]
    pub common: BladeArgs,
    /// Rotor speed [rpm], overriding the schedule.
    #[arg(long)]
    pub rotor_speed: Option<f64>,
    /// Pitch [deg], overriding the schedule.
    #[arg(long, allow_negative_numbers = true)]
    pub pitch: Option<f64>,
    /// `off`: the structure alone (then `--wind` is not needed).
    #[arg(long, value_enum, default_value = "on")]
    pub aero: AeroArg,
}

#[cfg(test)]
impl BladeSimArgs {
    /// No blade (the `--model` path).
    pub fn none() -> Self {
        Self {
            common: BladeArgs::none(),
            amplitude_scale: 1.0,
        }
    }
}

#[cfg(test)]
impl BladeLinArgs {
    /// No blade (the `--model` path).
    pub fn none() -> Self {
        Self {
            common: BladeArgs::none(),
            rotor_speed: None,
            pitch: None,
            aero: AeroArg::On,
        }
    }
}

pub(crate) fn coupling(args: &BladeArgs, aero: bool) -> CouplingParams {
    let mut c = CouplingParams::reference(args.wake);
    c.induction = args.induction;
    c.aerodynamics = aero;
    c.drag_in_induction = args.drag_in_induction.is_on();
    c.unsteady = args.choices.unsteady_params();
    c.feedback = args.choices.induction_feedback;
    c
}

fn check_wind(wind: Option<f64>) -> Result<f64> {
    let u = wind.context("--wind U [m/s] is required with --blade")?;
    if !(u > 0.0 && u.is_finite()) {
        bail!("--wind {} must be > 0", crate::args::number(u));
    }
    Ok(u)
}

pub(crate) fn rpm(rad_s: f64) -> f64 {
    rad_s * 30.0 / std::f64::consts::PI
}

/// The steady state and free decay of `simulate --blade`.
pub struct BladeDecay {
    /// The blade's name.
    pub blade: String,
    /// Wind speed [m/s].
    pub wind: f64,
    /// The operating point on the blade's schedule.
    pub op: OperatingPoint,
    /// The steady state.
    pub steady: SteadyState,
    /// The free decay: its record (steady state subtracted) and RK4 steps.
    pub run: DecayRun,
}

/// Steady state and free decay of `simulate --blade` (no printing, no file);
/// `progress` draws a bar on standard error.
pub fn decay(
    args: &BladeSimArgs,
    duration: f64,
    dt: f64,
    sample_rate: f64,
    progress: bool,
) -> Result<BladeDecay> {
    let spec = args.common.blade.as_deref().context("--blade")?;
    let blade = load_blade_damped(spec, args.common.structural_damping)?;
    let u = check_wind(args.common.wind)?;
    if !args.amplitude_scale.is_finite() {
        bail!("--amplitude-scale must be finite");
    }
    crate::args::whole_steps(duration, dt)?;
    let sp = blade.schedule.at(&blade.aero, u)?;
    let op = OperatingPoint::axial(u, sp.point.rotor_speed, sp.point.pitch);
    let model = AeroelasticModel::new(
        &blade,
        op,
        coupling(&args.common, true),
        StructureParams::REFERENCE,
    )?;
    let steady = steady_state(&model, &SteadyParams::TIGHT)?;
    let params = DecayParams {
        duration,
        dt,
        sample_rate,
        amplitude_scale: args.amplitude_scale,
        perturbation: Perturbation::reference(),
        hinge_points: true,
    };
    let bar = progress.then(|| {
        let b = indicatif::ProgressBar::new(100);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% {elapsed} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(format!("{} at {u} m/s", blade.name));
        b
    });
    let mut last = 0;
    let run = free_decay_with_progress(&model, &steady, &params, |k, n| {
        if let Some(b) = &bar {
            let pct = (100 * k / n.max(1)) as u64;
            if pct != last {
                b.set_position(pct);
                last = pct;
            }
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(BladeDecay {
        blade: blade.name,
        wind: u,
        op,
        steady,
        run,
    })
}

/// `rotorsid simulate --blade ...`: steady state, free decay, capture CSV.
pub fn simulate(
    args: &BladeSimArgs,
    duration: f64,
    dt: f64,
    sample_rate: f64,
    out: &Path,
) -> Result<()> {
    let d = decay(
        args,
        duration,
        dt,
        sample_rate,
        std::io::stderr().is_terminal(),
    )?;
    let (op, steady, run, u) = (&d.op, &d.steady, &d.run, d.wind);
    let record = &run.record;
    rotorsid_capture::write_record(record, out)
        .with_context(|| format!("writing {}", out.display()))?;
    outln!(
        "{}: {u} m/s, {:.2} rpm, pitch {:.2}°, steady state in {} iterations (residual {:.1e} N m); \
         {} RK4 steps, {} samples of {} channels written to {} (steady state subtracted)",
        d.blade,
        rpm(op.rotor_speed),
        op.pitch.to_degrees(),
        steady.iterations,
        steady.force_residual,
        run.steps,
        record.n_samples(),
        record.n_channels(),
        out.display()
    );
    Ok(())
}

#[derive(Serialize)]
struct JsonExactMode {
    frequency_hz: f64,
    damping_ratio: f64,
    eigenvalue: [f64; 2],
    label: String,
    shape: Vec<[f64; 2]>,
    participation: [f64; 3],
}

#[derive(Serialize)]
struct JsonRealMode {
    eigenvalue: f64,
    label: String,
}

#[derive(Serialize)]
struct JsonSteady<'a> {
    q: &'a [f64],
    induction: &'a [f64],
    force_residual: f64,
    induction_residual: f64,
    iterations: usize,
    rotor_thrust_n: f64,
    rotor_power_w: f64,
}

/// The operating point and the modelling choices as the `linearize` JSON
/// documents spell them (`--blade` and `--rotor`; flattened into each).
#[derive(Debug, Serialize)]
pub(crate) struct JsonOperatingPoint {
    wind_speed_m_s: Option<f64>,
    rotor_speed_rpm: f64,
    pitch_deg: f64,
    wake: Wake,
    induction: InductionLayout,
    aerodynamics: bool,
}

impl JsonOperatingPoint {
    /// Wind [m/s] (None without one), rotor speed [rad/s], pitch [rad].
    pub(crate) fn new(
        wind: Option<f64>,
        rotor_speed: f64,
        pitch: f64,
        wake: Wake,
        induction: InductionLayout,
        aerodynamics: bool,
    ) -> Self {
        Self {
            wind_speed_m_s: wind,
            rotor_speed_rpm: rpm(rotor_speed),
            pitch_deg: pitch.to_degrees(),
            wake,
            induction,
            aerodynamics,
        }
    }
}

#[derive(Serialize)]
struct JsonExact<'a> {
    kind: &'static str,
    blade: &'a str,
    #[serde(flatten)]
    point: JsonOperatingPoint,
    states: Vec<String>,
    steady_state: JsonSteady<'a>,
    modes: Vec<JsonExactMode>,
    real_modes: Vec<JsonRealMode>,
}

/// Everything `linearize --blade` computes, for the table and the JSON.
pub struct BladeLinearization {
    /// The blade's name.
    pub blade: String,
    /// Wind speed [m/s] (None: no aerodynamics and no `--wind`).
    pub wind: Option<f64>,
    /// Rotor speed [rad/s].
    pub rotor_speed: f64,
    /// Pitch [rad].
    pub pitch: f64,
    /// Aerodynamics coupled.
    pub aero: bool,
    /// The wake model.
    pub wake: Wake,
    /// The induction layout.
    pub induction: InductionLayout,
    /// The state names: hinge angles, hinge rates, inflow states.
    pub states: Vec<String>,
    /// The steady state.
    pub steady: SteadyState,
    /// The exact linearization at the steady state.
    pub lin: rotorsid_aeroelastic::linear::Linearization,
}

/// The operating point of `--wind`, `--rotor-speed` [rpm] and `--pitch`
/// [deg], the blade's schedule where they are not given: wind [m/s] (None
/// without aerodynamics and `--wind`), rotor speed [rad/s], pitch [rad].
pub fn operating_point(
    blade: &rotorsid_blade::Blade,
    args: &BladeLinArgs,
    aero: bool,
) -> Result<(Option<f64>, f64, f64)> {
    let (u, mut omega, mut pitch) = if aero || args.common.wind.is_some() {
        let u = check_wind(args.common.wind)?;
        let sp = blade.schedule.at(&blade.aero, u)?;
        (Some(u), sp.point.rotor_speed, sp.point.pitch)
    } else {
        (None, 0.0, 0.0)
    };
    if let Some(r) = args.rotor_speed {
        if !(r >= 0.0 && r.is_finite()) {
            bail!("--rotor-speed {} must be >= 0", crate::args::number(r));
        }
        omega = r * std::f64::consts::PI / 30.0;
    }
    if let Some(p) = args.pitch {
        if !p.is_finite() {
            bail!("--pitch {} must be finite", crate::args::number(p));
        }
        pitch = p.to_radians();
    }
    Ok((u, omega, pitch))
}

/// The steady state and exact modes of `linearize --blade` (no printing).
pub fn exact(args: &BladeLinArgs) -> Result<BladeLinearization> {
    let spec = args.common.blade.as_deref().context("--blade")?;
    let blade = load_blade_damped(spec, args.common.structural_damping)?;
    let aero = args.aero == AeroArg::On;
    let (u, omega, pitch) = operating_point(&blade, args, aero)?;
    let op = OperatingPoint::axial(u.unwrap_or(0.0), omega, pitch);
    let model = AeroelasticModel::new(
        &blade,
        op,
        coupling(&args.common, aero),
        StructureParams::REFERENCE,
    )?;
    let steady: SteadyState = steady_state(&model, &SteadyParams::TIGHT)?;
    let lin = linearize(&model, &steady)?;
    let n = model.n_dof();
    let mut states: Vec<String> = (0..n).map(hinge_angle_channel).collect();
    states.extend((0..n).map(hinge_rate_channel));
    states.extend((0..model.n_inflow_state()).map(|i| format!("w{}", i + 1)));
    Ok(BladeLinearization {
        blade: blade.name,
        wind: u,
        rotor_speed: omega,
        pitch,
        aero,
        wake: args.common.wake,
        induction: args.common.induction,
        states,
        steady,
        lin,
    })
}

/// The modal JSON document of `linearize --blade --json`.
pub fn exact_document(x: &BladeLinearization) -> impl Serialize + '_ {
    let steady = &x.steady;
    let lin = &x.lin;
    JsonExact {
        kind: "exact-linearization",
        blade: &x.blade,
        point: JsonOperatingPoint::new(x.wind, x.rotor_speed, x.pitch, x.wake, x.induction, x.aero),
        states: x.states.clone(),
        steady_state: JsonSteady {
            q: &steady.q,
            induction: &steady.induction,
            force_residual: steady.force_residual,
            induction_residual: steady.induction_residual,
            iterations: steady.iterations,
            rotor_thrust_n: steady.rotor_thrust,
            rotor_power_w: steady.rotor_power,
        },
        modes: lin
            .modes
            .iter()
            .filter(|m| m.eigenvalue.1 != 0.0)
            .map(|m| JsonExactMode {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                eigenvalue: [m.eigenvalue.0, m.eigenvalue.1],
                label: m.label.clone(),
                shape: m.shape.iter().map(|c| [c.0, c.1]).collect(),
                participation: m.participation,
            })
            .collect(),
        real_modes: lin
            .modes
            .iter()
            .filter(|m| m.eigenvalue.1 == 0.0)
            .map(|m| JsonRealMode {
                eigenvalue: m.eigenvalue.0,
                label: m.label.clone(),
            })
            .collect(),
    }
}

/// `rotorsid linearize --blade ...`: steady state and exact modes.
pub fn linearize_blade(args: &BladeLinArgs, json: Option<&PathBuf>) -> Result<()> {
    let x = exact(args)?;
    let (steady, lin, u) = (&x.steady, &x.lin, x.wind);
    outln!(
        "{}: {} rpm, pitch {:.2}°, wind {}, aerodynamics {}; steady state: {} iterations, residual {:.1e} N m",
        x.blade,
        format_args!("{:.2}", rpm(x.rotor_speed)),
        x.pitch.to_degrees(),
        u.map(|u| format!("{u} m/s"))
            .unwrap_or_else(|| "none".into()),
        if x.aero { "on" } else { "off" },
        steady.iterations,
        steady.force_residual
    );
    outln!("{:>4} {:>10} {:>9}  label", "mode", "f [Hz]", "ζ [%]");
    let mut k = 0;
    for m in lin.modes.iter().filter(|m| m.eigenvalue.1 != 0.0) {
        k += 1;
        outln!(
            "{k:>4} {:>10.4} {:>9.3}  {}",
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.label
        );
    }
    for m in lin.modes.iter().filter(|m| m.eigenvalue.1 == 0.0) {
        outln!("real eigenvalue {:.4} 1/s ({})", m.eigenvalue.0, m.label);
    }
    if let Some(path) = json {
        crate::json::write_json(path, &exact_document(&x))?;
        outln!("modes written to {}", path.display());
    }
    Ok(())
}
