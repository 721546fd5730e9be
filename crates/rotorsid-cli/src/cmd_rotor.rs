//! `rotorsid linearize --rotor ... --mbc`: the B-blade rotor's fixed-frame
//! modes (multi-blade coordinates, `rotorsid-rotor`) as a table and as JSON
//! in the `identify` modes schema, labelled "1st flap BW".

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use rotorsid_aero::{OperatingPoint, Wake};
use rotorsid_aeroelastic::steady::SteadyParams;
use rotorsid_aeroelastic::system::StructureParams;
use rotorsid_rotor::{RotorModes, RotorParams, rotor_modes};
use serde::Serialize;

use crate::args::load_blade_damped;
use crate::cmd_blade::{AeroArg, JsonOperatingPoint, coupling, operating_point, rpm};
use crate::cmd_linearize::LinearizeArgs;

/// The most azimuths `--mbc-azimuths` takes (OpenFAST's MBC3 examples use 36).
const MAX_AZIMUTHS: usize = 360;

#[derive(Debug, Serialize)]
struct JsonRotorMode {
    frequency_hz: f64,
    damping_ratio: f64,
    /// Continuous-time eigenvalue [re, im] [1/s] of the fixed-frame model.
    eigenvalue: [f64; 2],
    /// Damped frequency ω_d/2π [Hz].
    damped_frequency_hz: f64,
    /// "1st flap BW", "1st flap collective", "1st edge FW", ...
    label: String,
    /// The blade family ("1st flap") and the whirl tag ("BW").
    family: String,
    whirl: String,
    /// (E_FW − E_BW) / E_blades: +1 forward, −1 backward, 0 collective.
    whirl_direction: f64,
    /// MAC of the mode's blade pattern with its family's rotating-frame shape.
    family_mac: f64,
    /// Shape over `states` (multi-blade coordinates), largest displacement 1.
    shape: Vec<[f64; 2]>,
}

#[derive(Debug, Serialize)]
struct JsonRealMode {
    eigenvalue: f64,
    label: &'static str,
}

#[derive(Debug, Serialize)]
struct JsonRotatingMode {
    frequency_hz: f64,
    damping_ratio: f64,
    eigenvalue: [f64; 2],
    label: String,
}

#[derive(Debug, Serialize)]
struct JsonRotor {
    kind: &'static str,
    blade: String,
    n_blades: usize,
    #[serde(flatten)]
    point: JsonOperatingPoint,
    /// Azimuths of the MBC average and max |A_NR(ψ_k) − Ā| / max |Ā|.
    n_azimuths: usize,
    periodicity: f64,
    /// The multi-blade coordinates of the fixed-frame state.
    states: Vec<String>,
    modes: Vec<JsonRotorMode>,
    real_modes: Vec<JsonRealMode>,
    /// The single blade's rotating-frame modes.
    rotating_modes: Vec<JsonRotatingMode>,
}

/// The rotor, its operating point and its fixed-frame modes.
struct RotorRun {
    blade: String,
    n_blades: usize,
    wind: Option<f64>,
    op: OperatingPoint,
    aero: bool,
    modes: RotorModes,
}

fn compute(args: &LinearizeArgs, spec: &str) -> Result<RotorRun> {
    let blade = load_blade_damped(spec, args.blade.common.structural_damping)?;
    let lin = &args.blade;
    let aero = lin.aero == AeroArg::On;
    if args.mbc_azimuths == 0 || args.mbc_azimuths > MAX_AZIMUTHS {
        bail!(
            "--mbc-azimuths {}: must be in 1..={MAX_AZIMUTHS}",
            args.mbc_azimuths
        );
    }
    let (wind, omega, pitch) = operating_point(&blade, lin, aero)?;
    if !(omega > 0.0) {
        bail!("--rotor: rotor speed {omega} rad/s: multi-blade coordinates need a turning rotor");
    }
    let op = OperatingPoint::axial(wind.unwrap_or(0.0), omega, pitch);
    let params = RotorParams {
        coupling: coupling(&lin.common, aero),
        structure: StructureParams::REFERENCE,
        steady: SteadyParams::TIGHT,
        n_azimuths: args.mbc_azimuths,
    };
    let modes = rotor_modes(&blade, op, &params)
        .with_context(|| format!("rotor `{spec}` at {} rpm", rpm(omega)))?;
    Ok(RotorRun {
        blade: blade.name.clone(),
        n_blades: blade.aero.n_blades(),
        wind,
        op,
        aero,
        modes,
    })
}

fn document(args: &LinearizeArgs, r: &RotorRun) -> JsonRotor {
    let m = &r.modes;
    JsonRotor {
        kind: "rotor-mbc-linearization",
        blade: r.blade.clone(),
        n_blades: r.n_blades,
        point: JsonOperatingPoint::new(
            r.wind,
            r.op.rotor_speed,
            r.op.pitch,
            args.blade.common.wake,
            args.blade.common.induction,
            r.aero,
        ),
        n_azimuths: m.n_azimuths,
        periodicity: m.periodicity,
        states: m.state_names.clone(),
        modes: m
            .modes
            .iter()
            .map(|x| JsonRotorMode {
                frequency_hz: x.frequency_hz,
                damping_ratio: x.damping_ratio,
                eigenvalue: [x.eigenvalue.0, x.eigenvalue.1],
                damped_frequency_hz: x.damped_frequency_hz,
                label: x.label.clone(),
                family: x.family.clone(),
                whirl: x.whirl.tag(),
                whirl_direction: x.whirl_direction,
                family_mac: x.family_mac,
                shape: x.shape.iter().map(|z| [z.0, z.1]).collect(),
            })
            .collect(),
        real_modes: m
            .real_eigenvalues
            .iter()
            .map(|&e| JsonRealMode {
                eigenvalue: e,
                label: if matches!(args.blade.common.wake, Wake::DynamicInflow(_)) {
                    "inflow"
                } else {
                    "aperiodic"
                },
            })
            .collect(),
        rotating_modes: m
            .rotating
            .iter()
            .filter(|x| x.eigenvalue.1 > 0.0)
            .map(|x| JsonRotatingMode {
                frequency_hz: x.frequency_hz,
                damping_ratio: x.damping_ratio,
                eigenvalue: [x.eigenvalue.0, x.eigenvalue.1],
                label: x.label.clone(),
            })
            .collect(),
    }
}

/// `rotorsid linearize --rotor SPEC --mbc`: print the fixed-frame modes,
/// write them as JSON with `--json`.
pub fn run(args: &LinearizeArgs, spec: &str, json: Option<&PathBuf>) -> Result<()> {
    let r = compute(args, spec)?;
    let m = &r.modes;
    outln!(
        "{}: {} blades, {:.2} rpm, pitch {:.2}°, wind {}; MBC over {} azimuth(s), periodicity {:.1e}",
        r.blade,
        r.n_blades,
        rpm(r.op.rotor_speed),
        r.op.pitch.to_degrees(),
        r.wind
            .map(|u| format!("{u} m/s"))
            .unwrap_or_else(|| "none".into()),
        m.n_azimuths,
        m.periodicity
    );
    outln!(
        "{:>4} {:>10} {:>9} {:>7}  label",
        "mode",
        "f [Hz]",
        "ζ [%]",
        "whirl"
    );
    for (k, x) in m.modes.iter().enumerate() {
        outln!(
            "{:>4} {:>10.4} {:>9.3} {:>+7.2}  {}",
            k + 1,
            x.frequency_hz,
            100.0 * x.damping_ratio,
            x.whirl_direction,
            x.label
        );
    }
    for e in &m.real_eigenvalues {
        outln!("real eigenvalue {e:.4} 1/s");
    }
    if let Some(path) = json {
        crate::json::write_json(path, &document(args, &r))?;
        outln!("modes written to {}", path.display());
    }
    Ok(())
}
