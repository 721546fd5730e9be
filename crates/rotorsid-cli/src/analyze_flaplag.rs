//! `rotorsid analyze`'s flap–lag figures (the reference study's Figs. 14–15):
//! the periodic flap–lag rotor identified and reconstructed, with the numbers
//! behind the figures in `flaplag.json`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::Result;
use rotorsid_plot::{Chart, Legend, Series, Style, Theme};
use serde::Serialize;

use crate::json::write_json;

/// `flaplag.json`: the numbers behind Figs. 14–15 (keys in alphabetical order).
#[derive(Debug, Serialize)]
struct FlapLagSummary {
    case: &'static str,
    /// VAF [%] of each state of the identification records.
    identification_vaf_percent: BTreeMap<String, f64>,
    /// VAF [%] of the reconstruction of the combined perturbation (`beta`, `zeta`).
    reconstruction_vaf_percent: BTreeMap<&'static str, f64>,
    samples_per_revolution: usize,
    spectral_radius: SpectralRadius,
}

/// Spectral radius of the identified and the exact monodromy [-].
#[derive(Debug, Serialize)]
struct SpectralRadius {
    exact: f64,
    exact_error_estimate: f64,
    identified: f64,
}

/// Figs. 14–15: the periodic flap–lag rotor (Eggleston & Stoddard's typical
/// parameters): the periodic model identified from four unit-perturbation
/// records, its reconstruction of a fifth (combined) perturbation against
/// the simulation, flap β and lag ζ over four revolutions.
pub fn draw_flaplag(out: &Path) -> Result<Vec<PathBuf>> {
    use rotorsid_periodic::flaplag::FlapLagParams;
    use rotorsid_periodic::{
        ExperimentParams, FLOQUET_PARAMS, STATE_NAMES, exact_monodromy, identify_rotor,
        perturbation_record, unit_perturbations,
    };
    let p = FlapLagParams::typical();
    let ex = ExperimentParams {
        samples_per_revolution: 200,
        steps_per_sample: 2,
        revolutions: 4,
        settle_revolutions: 5,
    };
    let d = 1e-6;
    let id = identify_rotor(&p, &unit_perturbations(&p, d), &ex, &FLOQUET_PARAMS)?;
    let delta = [d, -0.5 * d, 0.3 * d, 0.0];
    let sim = perturbation_record(&p, &id.steady, delta, &ex)?;
    let n_samples = sim.len() / 4;
    let rec = rotorsid_ident::simulate_periodic(&id.model, &delta, 0, n_samples);
    let psi: Vec<f64> = (0..n_samples)
        .map(|k| k as f64 / ex.samples_per_revolution as f64)
        .collect();
    let mut written = Vec::new();
    let mut reconstruction = BTreeMap::new();
    for (stem, i, name) in [
        ("fig14_flaplag_flap", 0, "flap β"),
        ("fig15_flaplag_lag", 1, "lag ζ"),
    ] {
        let col = |v: &[f64]| -> Vec<(f64, f64)> {
            psi.iter()
                .enumerate()
                .map(|(k, &x)| (x, v[4 * k + i] / d))
                .collect()
        };
        let (a, b) = (col(&sim), col(&rec));
        let y = |v: &[(f64, f64)]| -> Vec<f64> { v.iter().map(|p| p.1).collect() };
        let vaf = rotorsid_ident::vaf_percent(&y(&a), &y(&b));
        reconstruction.insert(if i == 0 { "beta" } else { "zeta" }, vaf);
        let chart = Chart {
            title: format!("Periodic flap–lag rotor: {name}, reconstructed (VAF {vaf:.4} %)"),
            x_label: "azimuth ψ / 2π [revolutions]".into(),
            y_label: format!("{name} − periodic steady state [× 1e-6 rad]"),
            log_y: false,
            legend: Legend::MiddleRight,
            series: vec![
                Series {
                    name: "simulated (RK4)".into(),
                    points: a,
                    style: Style::Line,
                    color: 0,
                },
                Series {
                    name: "reconstructed (identified periodic model)".into(),
                    points: b,
                    style: Style::Dashed,
                    color: 1,
                },
            ],
        };
        written.extend(chart.write(&Theme::REPORT, &out.join(stem))?);
    }
    // the numbers behind the figures: reconstruction VAF and the spectral
    // radius identified against the exact monodromy
    let exact = exact_monodromy(&p, 2 * ex.samples_per_revolution, 1e-10, 6)?;
    let exact_radius = exact
        .multipliers()?
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let doc = FlapLagSummary {
        case: "flaplag (typical parameters)",
        identification_vaf_percent: STATE_NAMES
            .iter()
            .zip(&id.vaf_percent)
            .map(|(n, v)| (n.to_string(), *v))
            .collect(),
        reconstruction_vaf_percent: reconstruction,
        samples_per_revolution: ex.samples_per_revolution,
        spectral_radius: SpectralRadius {
            exact: exact_radius,
            exact_error_estimate: exact.error_estimate,
            identified: id.floquet.spectral_radius,
        },
    };
    let path = out.join("flaplag.json");
    write_json(&path, &doc)?;
    written.push(path);
    Ok(written)
}
