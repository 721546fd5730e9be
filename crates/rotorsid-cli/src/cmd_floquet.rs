//! `rotorsid floquet --case flaplag | --blade B`: the reference flap–lag rotor, or a blade made rigid through the general crates; periodic identification against the exact monodromy.

use std::path::PathBuf;

use crate::cmd_identify_periodic::{ExactBlock, PeriodicDocument, VacuumFrequencies, pair};
use anyhow::{Context, bail};
use rotorsid_capture::write_atomic;
use rotorsid_floquet::multiplier_distance;
use rotorsid_periodic::flaplag::FlapLagParams;
use rotorsid_periodic::rigid_rotor::{FrozenInduction, RigidOperation, RigidRotorModel, Springs};
use rotorsid_periodic::{
    ExperimentParams, FLOQUET_PARAMS, PeriodicRotor, STATE_NAMES, exact_monodromy, identify_rotor,
    unit_perturbations,
};

use crate::args::load_blade;

/// The built-in cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Case {
    /// The rigid flap–lag blade of the reference study (Eggleston & Stoddard p. 211).
    Flaplag,
}

/// Gravity on or off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OnOff {
    /// On (9.81 m/s²).
    On,
    /// Off.
    Off,
}

/// Arguments of `rotorsid floquet`.
#[derive(Debug, Clone, clap::Args)]
pub struct FloquetArgs {
    /// The built-in case.
    #[arg(
        long,
        value_enum,
        required_unless_present = "blade",
        conflicts_with = "blade"
    )]
    pub case: Option<Case>,
    /// A blade made rigid (lag + flap hinge at its root, springs from its
    /// first flap and edge frequencies): `nm80`, `nrel5mw` or a blade file.
    #[arg(long)]
    pub blade: Option<String>,
    /// Wind speed at hub height [m/s] (with --blade; rotor speed and pitch from the blade's schedule).
    #[arg(long, requires = "blade", allow_negative_numbers = true)]
    pub wind: Option<f64>,
    /// Yaw misalignment [deg].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub yaw: f64,
    /// Prescribed yaw rate [deg/s].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub yaw_rate: f64,
    /// Power-law wind shear exponent [-].
    #[arg(long, default_value_t = 0.0)]
    pub shear: f64,
    /// Hub height [m] for shear (default: the blade's; the built-in nm80 has none).
    #[arg(long)]
    pub hub_height: Option<f64>,
    /// Extra in-plane cross-flow `VY[,VZ]` [m/s] (horizontal, vertical).
    #[arg(long, value_name = "VY[,VZ]", allow_negative_numbers = true)]
    pub crossflow: Option<String>,
    /// Gravity.
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub gravity: OnOff,
    /// Instead of the blade's frequencies, hinge springs giving these rotating
    /// flap and lag frequencies² `K,K2` [per rev²] (the reference equations' K, K2).
    #[arg(long, value_name = "K,K2")]
    pub per_rev_squared: Option<String>,
    /// Override a parameter of the typical set, e.g. `--param gamma=6 --param K=1.2`
    /// (names: gamma, K, K2, B, K1, V0, U0, q, q_prime, theta_p, lambda, A4, cd_over_a, zeta_s).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// Samples per revolution N of the identification.
    #[arg(long, default_value_t = 400)]
    pub samples_per_rev: usize,
    /// RK4 steps between samples.
    #[arg(long, default_value_t = 2)]
    pub steps_per_sample: usize,
    /// Revolutions recorded after each perturbation.
    #[arg(long, default_value_t = 4)]
    pub revolutions: usize,
    /// Size of the perturbation of each state [rad, rad/rad].
    #[arg(long, default_value_t = 1e-6)]
    pub perturbation: f64,
    /// Write the JSON result here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Run the case and print the identified and exact Floquet tables.
pub fn run(args: &FloquetArgs) -> anyhow::Result<()> {
    let (doc, text) = analyse(args)?;
    out!("{text}");
    if let Some(path) = &args.json {
        let s = crate::json::to_text(&doc)? + "\n";
        write_atomic(path, s.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The Floquet analysis (no printing): the `--json` document and the tables.
pub fn analyse(args: &FloquetArgs) -> anyhow::Result<(PeriodicDocument, String)> {
    if let Some(b) = &args.blade {
        return analyse_blade(args, b);
    }
    let Some(Case::Flaplag) = args.case else {
        bail!("--case or --blade is required");
    };
    let mut p = FlapLagParams::typical();
    for kv in &args.params {
        let Some((k, v)) = kv.split_once('=') else {
            bail!("--param {kv}: expected NAME=VALUE");
        };
        let value: f64 = v
            .trim()
            .parse()
            .with_context(|| format!("--param {kv}: '{v}' is not a number"))?;
        p.set(k.trim(), value)?;
    }
    p.validate()?;
    check_sizes(args)?;
    let exact = ExactSettings {
        steps_per_revolution: 400,
        tolerance: 1e-12,
        max_halvings: 8,
    };
    let (mut doc, text) = analyse_rotor(&p, args, &exact, "flap-lag rotor: ".into())?;
    doc.time = Some("azimuth psi [rad]: dt in rad, frequency_hz in cycles per radian");
    doc.case = Some("flaplag");
    doc.params = Some(serde_json::to_value(&p)?);
    Ok((doc, text))
}

/// How the exact monodromy of a case is converged.
struct ExactSettings {
    steps_per_revolution: usize,
    tolerance: f64,
    max_halvings: usize,
}

/// The one analysis of both cases: periodic identification from the four
/// unit perturbations against the exact monodromy, printed after `header`
/// (frequencies also in Hz when the rotor's time is in seconds), and the
/// periodic `identify` document with the steady state and the exact block.
fn analyse_rotor<R: PeriodicRotor>(
    rotor: &R,
    args: &FloquetArgs,
    settings: &ExactSettings,
    header: String,
) -> anyhow::Result<(PeriodicDocument, String)> {
    use std::fmt::Write;
    let deltas = unit_perturbations(rotor, args.perturbation);
    let ex = ExperimentParams {
        samples_per_revolution: args.samples_per_rev,
        steps_per_sample: args.steps_per_sample,
        revolutions: args.revolutions,
        settle_revolutions: 5,
    };
    let id = identify_rotor(rotor, &deltas, &ex, &FLOQUET_PARAMS)?;
    let exact = exact_monodromy(
        rotor,
        settings.steps_per_revolution,
        settings.tolerance,
        settings.max_halvings,
    )?;
    let exact_mu = exact.multipliers()?;
    let exact_rho = exact_mu.first().map_or(0.0, |m| m.norm());
    let period = rotor.period();
    let in_seconds = R::TIME.unit == "s";

    let mut text = header;
    let _ = writeln!(
        text,
        "periodic steady state by shooting: residual {:.2e} ({} Newton iterations); beta0 = \
         {:.6} rad, zeta0 = {:.6} rad at psi = 0",
        id.steady.residual, id.steady.iterations, id.steady.x0[0], id.steady.x0[1]
    );
    let _ = writeln!(
        text,
        "identified from 4 perturbation records of {} revolutions, N = {} per revolution",
        args.revolutions, args.samples_per_rev
    );
    if in_seconds {
        let _ = writeln!(
            text,
            "{:>4} {:>10} {:>10} {:>10} {:>9} {:>4} {:>8}",
            "mode", "|mu|", "f [Hz]", "f [/rev]", "zeta [%]", "h*", "share"
        );
    } else {
        let _ = writeln!(
            text,
            "{:>4} {:>10} {:>12} {:>9} {:>4} {:>8}",
            "mode", "|mu|", "f [/rev]", "zeta [%]", "h*", "share"
        );
    }
    for (i, m) in id.floquet.modes.iter().enumerate() {
        let frequency = if in_seconds {
            format!("{:>10.5} {:>10.5}", m.frequency_hz, m.frequency_hz * period)
        } else {
            format!("{:>12.6}", m.frequency_hz * period)
        };
        let _ = writeln!(
            text,
            "{:>4} {:>10.6} {frequency} {:>9.4} {:>4} {:>8.4}",
            i + 1,
            m.multiplier.norm(),
            100.0 * m.damping_ratio,
            m.dominant_harmonic,
            m.dominant_participation
        );
    }
    let max_dist = multiplier_distance(&id.floquet.multipliers, &exact_mu);
    let _ = writeln!(
        text,
        "spectral radius: identified {:.8}, exact {:.8} ({} RK4 steps/rev, error estimate \
         {:.1e}); max |mu_id - mu_exact| = {max_dist:.2e}; {:?}",
        id.floquet.spectral_radius,
        exact_rho,
        exact.steps_per_revolution,
        exact.error_estimate,
        id.floquet.verdict
    );
    let vaf: Vec<String> = STATE_NAMES
        .iter()
        .zip(&id.vaf_percent)
        .map(|(s, v)| format!("{s} {v:.4}"))
        .collect();
    let _ = writeln!(text, "VAF [%]: {}", vaf.join(", "));

    let mut doc = crate::cmd_identify_periodic::document(
        &id.floquet,
        &id.model,
        &id.vaf_percent,
        period / args.samples_per_rev as f64,
    );
    for m in &mut doc.floquet.modes {
        m.frequency_per_rev = Some(m.frequency_hz * period);
    }
    doc.steady_state = Some(serde_json::to_value(&id.steady)?);
    doc.exact = Some(ExactBlock {
        error_estimate: exact.error_estimate,
        multipliers: exact_mu.iter().map(|c| pair(*c)).collect(),
        spectral_radius: exact_rho,
        steps_per_revolution: exact.steps_per_revolution,
    });
    Ok((doc, text))
}

fn numbers(flag: &str, text: &str, min: usize, max: usize) -> anyhow::Result<Vec<f64>> {
    let v: Vec<f64> = text
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .with_context(|| format!("{flag} {text}: '{t}' is not a number"))
        })
        .collect::<anyhow::Result<_>>()?;
    if v.len() < min || v.len() > max {
        bail!("{flag} {text}: expected {min} to {max} comma-separated numbers");
    }
    Ok(v)
}

/// `--blade`: the blade made rigid, identified and exact.
fn analyse_blade(args: &FloquetArgs, spec: &str) -> anyhow::Result<(PeriodicDocument, String)> {
    if !args.params.is_empty() {
        bail!("--param belongs to --case flaplag, not to --blade");
    }
    check_sizes(args)?;
    let Some(wind) = args.wind else {
        bail!("--blade needs --wind U [m/s]");
    };
    if !(wind.is_finite() && wind > 0.0) {
        bail!(
            "--wind {} must be finite and > 0",
            crate::args::number(wind)
        );
    }
    let blade = load_blade(spec)?;
    let sched = blade.schedule.at(&blade.aero, wind)?;
    let mut op = RigidOperation::axial(wind, sched.point.rotor_speed, sched.point.pitch);
    op.yaw = args.yaw.to_radians();
    op.yaw_rate = args.yaw_rate.to_radians();
    op.shear_exponent = args.shear;
    if let Some(c) = &args.crossflow {
        let v = numbers("--crossflow", c, 1, 2)?;
        op.crossflow = [v[0], v.get(1).copied().unwrap_or(0.0)];
    }
    if args.gravity == OnOff::On {
        op.gravity = 9.81;
    }
    let springs = match &args.per_rev_squared {
        Some(t) => {
            let v = numbers("--per-rev-squared", t, 2, 2)?;
            Some(Springs::RotatingPerRevSquared {
                flap: v[0],
                lag: v[1],
            })
        }
        None => None,
    };
    let model = RigidRotorModel::from_blade(
        &blade,
        springs,
        op,
        FrozenInduction::SteadyBem,
        args.hub_height,
    )?;
    let (k, k2) = model.blade.rotating_frequencies_squared(op.rotor_speed);
    let header = format!(
        "rigid {} rotor at {wind} m/s: Omega = {:.4} rad/s, pitch {:.3} deg, vacuum K = {k:.4}, \
         K2 = {k2:.4} per rev^2; yaw {} deg, yaw rate {} deg/s, shear {}, crossflow {:?} m/s, \
         gravity {:?}\n",
        model.name,
        op.rotor_speed,
        op.pitch.to_degrees(),
        args.yaw,
        args.yaw_rate,
        args.shear,
        op.crossflow,
        args.gravity
    );
    let exact = ExactSettings {
        steps_per_revolution: args.samples_per_rev * args.steps_per_sample,
        tolerance: 1e-5,
        max_halvings: 3,
    };
    let (mut doc, text) = analyse_rotor(&model, args, &exact, header)?;
    doc.time = Some("t [s]: dt in s, frequency_hz in Hz");
    doc.case = Some("rigid_blade");
    doc.blade = Some(model.name.clone());
    doc.operation = Some(serde_json::to_value(op)?);
    doc.rigid_blade = Some(serde_json::to_value(&model.blade)?);
    doc.vacuum_per_rev_squared = Some(VacuumFrequencies { K: k, K2: k2 });
    doc.reference_parameters = Some(serde_json::to_value(model.to_flaplag())?);
    Ok((doc, text))
}

fn check_sizes(args: &FloquetArgs) -> anyhow::Result<()> {
    if args.samples_per_rev < 8 || args.steps_per_sample == 0 || args.revolutions == 0 {
        bail!("--samples-per-rev must be >= 8, --steps-per-sample and --revolutions >= 1");
    }
    // Four records of revolutions · N samples, and N one-sample maps: a bound
    // that keeps a typo from asking for terabytes (10⁸ RK4 steps per record
    // take about a minute).
    let steps = args
        .samples_per_rev
        .checked_mul(args.steps_per_sample)
        .and_then(|s| s.checked_mul(args.revolutions));
    if !matches!(steps, Some(s) if s <= MAX_STEPS_PER_RECORD) {
        bail!(
            "--samples-per-rev × --steps-per-sample × --revolutions must be at most \
             {MAX_STEPS_PER_RECORD} RK4 steps per record"
        );
    }
    if !(args.perturbation.is_finite() && args.perturbation > 0.0) {
        bail!(
            "--perturbation {} must be finite and > 0",
            args.perturbation
        );
    }
    Ok(())
}

/// The largest number of RK4 steps of one perturbation record.
const MAX_STEPS_PER_RECORD: usize = 100_000_000;

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    fn args(params: Vec<String>, json: Option<PathBuf>) -> FloquetArgs {
        FloquetArgs {
            case: Some(Case::Flaplag),
            blade: None,
            wind: None,
            yaw: 0.0,
            yaw_rate: 0.0,
            shear: 0.0,
            hub_height: None,
            crossflow: None,
            gravity: OnOff::On,
            per_rev_squared: None,
            params,
            samples_per_rev: 200,
            steps_per_sample: 2,
            revolutions: 4,
            perturbation: 1e-6,
            json,
        }
    }

    #[test]
    fn flaplag_case_writes_identified_and_exact_multipliers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fl.json");
        run(&args(
            vec!["gamma=6".into(), "K=1.2".into()],
            Some(path.clone()),
        ))
        .unwrap();
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_eq!(doc["kind"], "periodic");
        let id = doc["floquet"]["spectral_radius"].as_f64().unwrap();
        let ex = doc["exact"]["spectral_radius"].as_f64().unwrap();
        // Identified from noise-free records: the issue asks for 1e-4.
        assert!((id - ex).abs() < 1e-4, "{id} vs {ex}");
        assert_eq!(doc["exact"]["multipliers"].as_array().unwrap().len(), 4);
        assert!(doc["vaf_percent"]["beta"].as_f64().unwrap() >= 99.9);
    }

    #[test]
    fn bad_params_are_one_line_errors() {
        let err = analyse(&args(vec!["nonsense=1".into()], None)).unwrap_err();
        assert!(format!("{err:#}").contains("unknown flap-lag parameter 'nonsense'"));
        let err = analyse(&args(vec!["K=abc".into()], None)).unwrap_err();
        assert!(format!("{err:#}").contains("not a number"), "{err:#}");
        let err = analyse(&args(vec!["gamma=-1".into()], None)).unwrap_err();
        assert!(format!("{err:#}").contains("lock_number"), "{err:#}");
        let mut huge = args(Vec::new(), None);
        huge.samples_per_rev = 100_000_000_000;
        let err = analyse(&huge).unwrap_err();
        assert!(format!("{err:#}").contains("at most"), "{err:#}");
        huge.samples_per_rev = usize::MAX;
        huge.revolutions = usize::MAX;
        assert!(analyse(&huge).is_err());
    }
}
