//! `rotorsid floquet --case flaplag`: the reference flap–lag rotor, periodic identification against its exact monodromy.

use std::path::PathBuf;

use anyhow::{Context, bail};
use rotorsid_aeroelastic::flaplag::{
    ExperimentParams, FlapLagParams, STATE_NAMES, exact_monodromy, identify_flaplag,
};
use rotorsid_capture::write_atomic;
use rotorsid_floquet::FloquetParams;
use serde_json::{Value, json};
use std::f64::consts::TAU;

/// The built-in cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Case {
    /// The rigid flap–lag blade of the reference study (Eggleston & Stoddard p. 211).
    Flaplag,
}

/// Arguments of `rotorsid floquet`.
#[derive(Debug, Clone, clap::Args)]
pub struct FloquetArgs {
    /// The built-in case.
    #[arg(long, value_enum)]
    pub case: Case,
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
    print!("{text}");
    if let Some(path) = &args.json {
        let s = serde_json::to_string_pretty(&doc)? + "\n";
        write_atomic(path, s.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

fn analyse(args: &FloquetArgs) -> anyhow::Result<(Value, String)> {
    use std::fmt::Write;
    let Case::Flaplag = args.case;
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
    if args.samples_per_rev < 8 || args.steps_per_sample == 0 || args.revolutions == 0 {
        bail!("--samples-per-rev must be >= 8, --steps-per-sample and --revolutions >= 1");
    }
    if !(args.perturbation.is_finite() && args.perturbation > 0.0) {
        bail!(
            "--perturbation {} must be finite and > 0",
            args.perturbation
        );
    }
    let d = args.perturbation;
    let deltas = [
        [d, 0.0, 0.0, 0.0],
        [0.0, d, 0.0, 0.0],
        [0.0, 0.0, d, 0.0],
        [0.0, 0.0, 0.0, d],
    ];
    let ex = ExperimentParams {
        samples_per_revolution: args.samples_per_rev,
        steps_per_sample: args.steps_per_sample,
        revolutions: args.revolutions,
        settle_revolutions: 5,
    };
    let fp = FloquetParams {
        n_harmonics: 2,
        marginal_tolerance: 1e-6,
        keep_periodic_shapes: false,
    };
    let (steady, id) = identify_flaplag(&p, &deltas, &ex, &fp)?;
    let exact = exact_monodromy(&p, 400, 1e-12, 8)?;
    let mut exact_mu = exact
        .monodromy
        .eigenvalues()
        .map_err(|e| anyhow::anyhow!("eigenvalues of the exact monodromy: {e:?}"))?;
    exact_mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(a.im.total_cmp(&b.im)));
    let exact_rho = exact_mu.first().map_or(0.0, |m| m.norm());

    let mut text = String::new();
    let _ = writeln!(
        text,
        "flap-lag rotor: periodic steady state by shooting, residual {:.2e} ({} Newton \
         iterations); beta0 = {:.6} rad, zeta0 = {:.6} rad at psi = 0",
        steady.residual, steady.iterations, steady.x0[0], steady.x0[1]
    );
    let _ = writeln!(
        text,
        "identified from 4 perturbation records of {} revolutions, N = {} per revolution",
        args.revolutions, args.samples_per_rev
    );
    let _ = writeln!(
        text,
        "{:>4} {:>10} {:>12} {:>9} {:>4} {:>8}",
        "mode", "|mu|", "f [/rev]", "zeta [%]", "h*", "share"
    );
    for (i, m) in id.floquet.modes.iter().enumerate() {
        let _ = writeln!(
            text,
            "{:>4} {:>10.6} {:>12.6} {:>9.4} {:>4} {:>8.4}",
            i + 1,
            m.multiplier.norm(),
            m.frequency_hz * TAU,
            100.0 * m.damping_ratio,
            m.dominant_harmonic,
            m.dominant_participation
        );
    }
    let max_dist = id
        .floquet
        .multipliers
        .iter()
        .map(|a| {
            exact_mu
                .iter()
                .map(|b| (a - b).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    let _ = writeln!(
        text,
        "spectral radius: identified {:.8}, exact {:.8} ({} RK4 steps/rev, error estimate \
         {:.1e}); max |mu_id - mu_exact| = {:.2e}; {:?}",
        id.floquet.spectral_radius,
        exact_rho,
        exact.steps_per_revolution,
        exact.error_estimate,
        max_dist,
        id.floquet.verdict
    );
    let vaf: Vec<String> = STATE_NAMES
        .iter()
        .zip(&id.vaf_percent)
        .map(|(s, v)| format!("{s} {v:.4}"))
        .collect();
    let _ = writeln!(text, "VAF [%]: {}", vaf.join(", "));

    let states: Vec<String> = STATE_NAMES.iter().map(|s| s.to_string()).collect();
    let mut doc = crate::cmd_identify_periodic::document(
        &id.floquet,
        &states,
        &id.vaf_percent,
        TAU / args.samples_per_rev as f64,
        id.model.max_condition_number(),
    );
    if let Some(modes) = doc["floquet"]["modes"].as_array_mut() {
        for (m, fm) in modes.iter_mut().zip(&id.floquet.modes) {
            m["frequency_per_rev"] = json!(fm.frequency_hz * TAU);
        }
    }
    doc["time"] = json!("azimuth psi [rad]: dt in rad, frequency_hz in cycles per radian");
    doc["case"] = json!("flaplag");
    doc["params"] = serde_json::to_value(&p)?;
    doc["steady_state"] = json!({
        "x0": steady.x0,
        "residual": steady.residual,
        "newton_iterations": steady.iterations,
    });
    doc["exact"] = json!({
        "multipliers": exact_mu.iter().map(|c| json!([c.re, c.im])).collect::<Vec<_>>(),
        "spectral_radius": exact_rho,
        "steps_per_revolution": exact.steps_per_revolution,
        "error_estimate": exact.error_estimate,
    });
    Ok((doc, text))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(params: Vec<String>, json: Option<PathBuf>) -> FloquetArgs {
        FloquetArgs {
            case: Case::Flaplag,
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
    }
}
