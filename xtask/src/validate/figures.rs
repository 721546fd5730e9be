//! The figures of `docs/validation.md`: the reference study's Figs. 3, 4,
//! 5, 6–7, 8, 9 and 14–15 redrawn from the validation run's own data, as
//! small SVG files (`docs/validation/*.svg`, written by
//! [`super::write_outputs`]).
//!
//! The charts are drawn by `rotorsid-plot` (the engine `rotorsid analyze`
//! uses too) in its [`Theme::DOCS`], rendered to SVG strings so that the
//! checks stay free of file I/O and the unit test can inspect them. Long time
//! series are thinned to at most [`MAX_POINTS`] points per series to keep the
//! files small (the thinning is for drawing only; every VAF is computed on
//! the full record).

use anyhow::{Result, bail};
use rotorsid_aeroelastic::study::{ModeDeflection, OperatingPointResult, Study};
use rotorsid_plot::{
    Chart, Deflection, Legend, Response, Series, Style, Theme, mode_shape_chart,
    singular_values_chart,
};

/// At most this many points per drawn series.
pub const MAX_POINTS: usize = 1000;

/// The number of a reference figure (`Fig. 14` → 14), for ordering.
pub fn figure_number(f: &Figure) -> u32 {
    f.reference_figure
        .trim_start_matches("Fig. ")
        .parse()
        .unwrap_or(u32::MAX)
}

/// One figure of the validation document.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem in `docs/validation/` (`fig8_frequencies`).
    pub stem: String,
    /// The reference study's figure, e.g. `Fig. 8`.
    pub reference_figure: String,
    /// The chart's title.
    pub title: String,
    /// What it shows (one sentence).
    pub caption: String,
    /// Ids of the checks it illustrates.
    pub checks: Vec<String>,
    /// The SVG document.
    pub svg: String,
}

fn figure(
    stem: &str,
    reference_figure: &str,
    caption: String,
    checks: &[&str],
    chart: &Chart,
) -> Result<Figure> {
    Ok(Figure {
        stem: stem.into(),
        reference_figure: reference_figure.into(),
        title: chart.title.clone(),
        caption,
        checks: checks.iter().map(|c| c.to_string()).collect(),
        svg: chart.to_svg(&Theme::DOCS)?,
    })
}

/// The free response of the identified model from the record's initial
/// state: (time [s], states sample-major).
fn identified_response(p: &OperatingPointResult) -> Result<(Vec<f64>, Vec<f64>)> {
    let rec = &p.records[0];
    let nk = rec.n_samples();
    let x0: Vec<f64> = p
        .states
        .iter()
        .map(|s| rec.channel(s).map(|c| c[0]))
        .collect::<Result<_, _>>()?;
    let mut sim = vec![0.0; nk * p.states.len()];
    rotorsid_ident::simulate(p.identified.a_d.as_ref(), &x0, &mut sim);
    Ok(((0..nk).map(|k| rec.time(k)).collect(), sim))
}

/// Figs. 3, 4, 6, 7, 8 and 9 from the frozen-wake study at amplitude scale 1
/// (`n_modes` tracked modes in Figs. 8–9).
pub fn study_figures(base: &Study, n_modes: usize) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    let winds = || {
        base.points
            .iter()
            .map(|p| format!("{}", p.wind_speed))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Figs. 8 and 9
    // modes followed by their exact labels (as the checks do), not by the
    // study's MAC tracks: the labels of the first wind speed's first modes
    let labels: Vec<String> = base
        .points
        .first()
        .map(|p| p.exact_labels.iter().take(n_modes).cloned().collect())
        .unwrap_or_default();
    type Value = fn(&rotorsid_ident::Mode) -> f64;
    /// (stem, reference figure, title, y label, plotted value, checks)
    type Case<'a> = (&'a str, &'a str, &'a str, &'a str, Value, &'a [&'a str]);
    let cases: [Case<'_>; 2] = [
        (
            "fig8_frequencies",
            "Fig. 8",
            "Natural frequencies against wind speed",
            "frequency [Hz]",
            |m| m.frequency_hz,
            &["study/mode_order", "study/frequencies_nearly_constant"],
        ),
        (
            "fig9_damping",
            "Fig. 9",
            "Damping ratios against wind speed",
            "damping ratio ζ [%]",
            |m| 100.0 * m.damping_ratio,
            &[
                "study/flap_damping_dip_at_rated",
                "study/lag_damping_small",
                "study/lag_damping_negative_13_19",
            ],
        ),
    ];
    for (stem, fig, title, y_label, value, checks) in cases {
        let mut series = Vec::new();
        for (c, label) in labels.iter().enumerate() {
            let (mut id, mut ex) = (Vec::new(), Vec::new());
            for p in &base.points {
                if let Some(e) = p.exact_labels.iter().position(|l| l == label) {
                    ex.push((p.wind_speed, value(&p.exact_modes[e])));
                    if let Some((m, _)) = p.identified_for_exact(e) {
                        id.push((p.wind_speed, value(m)));
                    }
                }
            }
            series.push(Series {
                name: label.clone(),
                points: id,
                style: Style::Markers,
                color: c,
            });
            series.push(Series {
                name: String::new(),
                points: ex,
                style: Style::Dashed,
                color: c,
            });
        }
        let chart = Chart {
            title: format!("{title}: identified (markers), exact (dashed)"),
            x_label: "wind speed [m/s]".into(),
            y_label: y_label.into(),
            log_y: false,
            legend: Legend::MiddleRight,
            series,
        };
        out.push(figure(
            stem,
            fig,
            format!(
                "{title} of the first {} modes (by the exact linearization's labels): identified \
                 (markers) and exact linearization (dashed), frozen wake, amplitude scale 1, at \
                 {} m/s.",
                labels.len(),
                winds()
            ),
            checks,
            &chart,
        )?);
    }
    // Fig. 3
    let sets = base
        .points
        .iter()
        .map(|p| {
            let name = format!(
                "{} m/s (condition {:.2e})",
                p.wind_speed, p.condition_number
            );
            (name, &p.singular_values[..])
        })
        .collect();
    let chart = singular_values_chart(sets, Legend::UpperRight);
    out.push(figure(
        "fig3_singular_values",
        "Fig. 3",
        format!(
            "Singular values of the data matrix [q, q̇] of each free decay (frozen wake, \
             amplitude scale 1) at {} m/s; their ratio is the condition number.",
            winds()
        ),
        &["study/condition_number"],
        &chart,
    )?);
    let Some(p) = base.points.first() else {
        return Ok(out);
    };
    // Fig. 4: the first three hinges at the first wind speed (7 m/s, as the
    // reference), the first 5 s (the 1st flap mode is over in 2 s; 5 s at
    // 200 points per second still resolve the 3rd flap mode), one panel each
    let (t, sim) = identified_response(p)?;
    let ns = p.states.len();
    let k_end = t.len().min((5.0 / p.records[0].dt()).round() as usize + 1);
    let u = p.wind_speed;
    for i in 0..3.min(p.model.n_dof()) {
        let name = &p.states[i];
        let orig: Vec<f64> = p.records[0]
            .channel(name)?
            .iter()
            .map(|v| v.to_degrees())
            .collect();
        let idv: Vec<f64> = (0..t.len()).map(|k| sim[k * ns + i].to_degrees()).collect();
        let vaf = p.vaf_percent[i].1;
        let hinge = p.model.layout.dof_name(i);
        let chart = Response {
            title: format!("{name} ({hinge} hinge) at {u} m/s: VAF {vaf:.2} %"),
            x_label: "time [s]".into(),
            y_label: "hinge angle − steady [deg]".into(),
            legend: Legend::UpperRight,
            x: &t[..k_end],
            original_name: "original (simulation)".into(),
            original: &orig[..k_end],
            model_name: "identified model".into(),
            model: &idv[..k_end],
            model_style: Style::Thin,
            max_points: MAX_POINTS,
        }
        .chart();
        out.push(figure(
            &format!("fig4_response_{name}"),
            "Fig. 4",
            format!(
                "Hinge {name} ({hinge}) at {u} m/s, amplitude scale 1: the simulated free decay \
                 against the free response of the identified model (VAF {vaf:.2} %)."
            ),
            &[
                "study/vaf_above_99_most_hinges",
                "study/vaf_lowest_outboard_lag_torsion",
            ],
            &chart,
        )?);
    }
    // Figs. 6–7: first flap and first lag mode shapes at the first wind speed
    for (stem, fig, want) in [
        ("fig6_first_flap", "Fig. 6", "1st flap"),
        ("fig7_first_lag", "Fig. 7", "1st lag"),
    ] {
        let Some(e) = p.exact_labels.iter().position(|l| l == want) else {
            bail!("no exact `{want}` mode at {u} m/s");
        };
        fn deflection(d: &ModeDeflection) -> Deflection<'_> {
            Deflection::new(&d.radius, &d.flap, &d.lag, d.coupling_percent)
        }
        let (ex, id) = p.deflections_of_exact(e);
        let mac_text = id
            .as_ref()
            .map_or("no identified partner".into(), |(_, mac)| {
                format!("MAC {mac:.4}")
            });
        let chart = mode_shape_chart(
            format!(
                "{want} mode at {u} m/s ({:.3} Hz), tip deflection 1 m",
                p.exact_modes[e].frequency_hz
            ),
            Legend::UpperLeft,
            deflection(&ex),
            id.as_ref().map(|(d, mac)| (deflection(d), *mac)),
        );
        out.push(figure(
            stem,
            fig,
            format!(
                "The {want} mode at {u} m/s drawn as the deflection of the hinge points along \
                 the span, scaled to 1 m at the tip; exact and identified ({mac_text}), with the \
                 flap/lag coupling."
            ),
            &["study/mode_order"],
            &chart,
        )?);
    }
    Ok(out)
}

/// Fig. 5: the identified against the original induction factor of a
/// dynamic-inflow decay identified with `a` as a state.
pub fn induction_figure(p: &OperatingPointResult) -> Result<Figure> {
    let Some(ia) = p.states.iter().position(|s| s == "a") else {
        bail!("the induction is not an identified state");
    };
    let (t, sim) = identified_response(p)?;
    let ns = p.states.len();
    let orig = p.records[0].channel("a")?.to_vec();
    let idv: Vec<f64> = (0..t.len()).map(|k| sim[k * ns + ia]).collect();
    let vaf = p.vaf_percent[ia].1;
    let u = p.wind_speed;
    let chart = Response {
        title: format!("Axial induction factor at {u} m/s (dynamic inflow)"),
        x_label: "time [s]".into(),
        y_label: "a − steady a [-]".into(),
        legend: Legend::UpperRight,
        x: &t,
        original_name: "original (simulation)".into(),
        original: &orig,
        model_name: format!("identified (VAF {vaf:.1} %)"),
        model: &idv,
        model_style: Style::Thin,
        max_points: MAX_POINTS,
    }
    .chart();
    figure(
        "fig5_induction",
        "Fig. 5",
        format!(
            "The axial induction factor (Pitt–Peters dynamic inflow, uniform induction) of the \
             free decay at {u} m/s, amplitude scale 1, against the identified model's, with `a` \
             as an added state (VAF {vaf:.1} %)."
        ),
        &[
            "study/identified_induction_vaf",
            "study/inflow_state_raises_vaf",
        ],
        &chart,
    )
}

/// Figs. 14–15: simulated against reconstructed flap and lag of the
/// periodic flap–lag rotor; `sim` and `rec` are sample-major `[β, ζ, β̇, ζ̇]`
/// (4 per sample) divided by the perturbation size.
pub fn flaplag_figures(
    sim: &[f64],
    rec: &[f64],
    samples_per_revolution: usize,
) -> Result<Vec<Figure>> {
    let n = sim.len().min(rec.len()) / 4;
    let psi: Vec<f64> = (0..n)
        .map(|k| k as f64 / samples_per_revolution as f64)
        .collect();
    let mut out = Vec::new();
    for (stem, fig, i, name) in [
        ("fig14_flaplag_flap", "Fig. 14", 0, "flap β"),
        ("fig15_flaplag_lag", "Fig. 15", 1, "lag ζ"),
    ] {
        let a: Vec<f64> = (0..n).map(|k| sim[4 * k + i]).collect();
        let b: Vec<f64> = (0..n).map(|k| rec[4 * k + i]).collect();
        let vaf = rotorsid_ident::vaf_percent(&a, &b);
        let chart = Response {
            title: format!("Periodic flap–lag rotor: {name}, reconstructed (VAF {vaf:.4} %)"),
            x_label: "azimuth ψ / 2π [revolutions]".into(),
            y_label: format!("{name} − periodic steady state [per unit perturbation]"),
            legend: Legend::MiddleRight,
            x: &psi,
            original_name: "simulated (RK4)".into(),
            original: &a,
            model_name: "reconstructed (identified periodic model)".into(),
            model: &b,
            model_style: Style::Thin,
            max_points: MAX_POINTS,
        }
        .chart();
        out.push(figure(
            stem,
            fig,
            format!(
                "The periodic flap–lag rotor: {name} after a combined perturbation, simulated \
                 against the reconstruction by the periodic model identified from four other \
                 perturbations (VAF {vaf:.4} %)."
            ),
            &["flaplag/reconstruction_vaf", "flaplag/floquet_multipliers"],
            &chart,
        )?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chart_renders_to_svg_with_its_labels_and_an_empty_one_is_an_error() {
        let chart = Chart {
            title: "Campbell".into(),
            x_label: "wind speed [m/s]".into(),
            y_label: "frequency [Hz]".into(),
            log_y: false,
            legend: Legend::MiddleRight,
            series: vec![Series {
                name: "1st flap exact".into(),
                points: (0..5000).map(|i| (i as f64, (i as f64).sin())).collect(),
                style: Style::Dashed,
                color: 0,
            }],
        };
        let svg = chart.to_svg(&Theme::DOCS).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..40]);
        for label in [
            "Campbell",
            "wind speed [m/s]",
            "frequency [Hz]",
            "1st flap exact",
        ] {
            assert!(svg.contains(label), "SVG lacks `{label}`");
        }
        let e = Chart {
            series: vec![],
            ..chart
        }
        .to_svg(&Theme::DOCS)
        .unwrap_err();
        assert!(e.to_string().contains("no finite points"), "{e}");
        assert!(rotorsid_plot::thinned(&[0.0; 5000], &[1.0; 5000], MAX_POINTS).len() <= MAX_POINTS);
    }
}
