//! The figures of `rotorsid analyze`: Figs. 3–9 of a study (singular
//! values, responses with their residual, induction, mode shapes,
//! frequencies and damping against wind speed), drawn by `rotorsid-plot`
//! (Figs. 14–15 of the periodic flap–lag rotor: `analyze_flaplag`).

use std::path::{Path, PathBuf};

use anyhow::Result;
use rotorsid_aeroelastic::study::{ModeDeflection, Study};
use rotorsid_plot::{
    Chart, Deflection, Figure, LIGHT_DAMPING_PERCENT, Legend, Response, Series, Style, Theme,
    mode_shape_chart, singular_values_chart, thinned,
};

/// The zoomed window of Fig. 4 [s].
const FIG4_ZOOM_S: f64 = 2.0;

/// Draw the figures of a study into `out`.
pub fn draw_figures(study: &Study, out: &Path, n_modes: usize) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let tracks: Vec<_> = study.tracks.iter().take(n_modes).collect();
    // Figs. 8 and 9: frequency and damping against wind speed
    for (stem, title, y_label, value) in [
        (
            "fig8_frequencies",
            "Natural frequencies against wind speed",
            "frequency [Hz]",
            (|m: &rotorsid_ident::Mode| m.frequency_hz) as fn(&rotorsid_ident::Mode) -> f64,
        ),
        (
            "fig9_damping",
            "Damping ratios against wind speed",
            "damping ratio ζ [%]",
            |m: &rotorsid_ident::Mode| 100.0 * m.damping_ratio,
        ),
    ] {
        let mut series = Vec::new();
        for (c, t) in tracks.iter().enumerate() {
            let mut id = Vec::new();
            let mut flagged = Vec::new();
            let mut ex = Vec::new();
            for (s, p) in study.points.iter().enumerate() {
                if let Some(e) = t.exact[s] {
                    ex.push((p.wind_speed, value(&p.exact_modes[e])));
                    if let Some((m, _)) = p.identified_for_exact(e) {
                        let good = p
                            .quality_for_exact(e)
                            .is_some_and(|q| q.verdict == rotorsid_ident::Verdict::Good);
                        if good { &mut id } else { &mut flagged }.push((p.wind_speed, value(m)));
                    }
                }
            }
            series.push(Series {
                name: format!("{} {} identified", t.number, t.label),
                points: id,
                style: Style::Markers,
                color: c,
            });
            if !flagged.is_empty() {
                series.push(Series {
                    name: format!("{} {} identified, not good", t.number, t.label),
                    points: flagged,
                    style: Style::HollowMarkers,
                    color: c,
                });
            }
            series.push(Series {
                name: format!("{} {} exact", t.number, t.label),
                points: ex,
                style: Style::Dashed,
                color: c,
            });
        }
        let chart = Chart {
            title: title.into(),
            x_label: "wind speed [m/s]".into(),
            y_label: y_label.into(),
            log_y: false,
            legend: Legend::Outside,
            series,
        };
        let stem = out.join(stem);
        written.extend(if y_label.starts_with("damping") {
            let light = format!("lightly damped modes (|ζ| < {LIGHT_DAMPING_PERCENT} %)");
            Figure::split_by_magnitude(
                chart,
                LIGHT_DAMPING_PERCENT,
                "strongly damped modes",
                &light,
            )
            .write(&Theme::REPORT, &stem)?
        } else {
            chart.write(&Theme::REPORT, &stem)?
        });
    }
    // Fig. 3: singular values of the data matrix
    let sets = study
        .points
        .iter()
        .map(|p| {
            let name = format!("{} m/s (cond {:.2e})", p.wind_speed, p.condition_number);
            (name, &p.singular_values[..])
        })
        .collect();
    let chart = singular_values_chart(sets, Legend::Outside);
    written.extend(chart.write(&Theme::REPORT, &out.join("fig3_singular_values"))?);
    for p in &study.points {
        let u = p.wind_speed;
        let rec = &p.records[0];
        let ns = p.states.len();
        let nk = rec.n_samples();
        let x0: Vec<f64> = p
            .states
            .iter()
            .map(|s| rec.channel(s).map(|c| c[0]))
            .collect::<Result<_, _>>()?;
        let mut sim = vec![0.0; nk * ns];
        rotorsid_ident::simulate(p.identified.a_d.as_ref(), &x0, &mut sim);
        let t: Vec<f64> = (0..nk).map(|k| rec.time(k)).collect();
        let col = |i: usize| -> Vec<f64> { (0..nk).map(|k| sim[k * ns + i]).collect() };
        // Fig. 4: the first three hinges, original against identified, one
        // figure each (their amplitudes differ by an order of magnitude): a
        // zoomed window, where the curves can be told apart, and the
        // residual over the first 10 s; in rad, as the records
        let k_end = nk.min((10.0 / rec.dt()).round() as usize + 1);
        let k_zoom = nk.min((FIG4_ZOOM_S / rec.dt()).round() as usize + 1);
        for i in 0..3.min(p.model.n_dof()) {
            let name = &p.states[i];
            let orig = rec.channel(name)?.to_vec();
            let idv = col(i);
            let residual: Vec<f64> = orig.iter().zip(&idv).map(|(a, b)| a - b).collect();
            let vaf = p.vaf_percent[i].1;
            let hinge = p.model.layout.dof_name(i);
            let y_label = "hinge angle − steady [rad]";
            let zoom = Response {
                title: format!("first {:.1} s", rec.time(k_zoom - 1) - rec.t0()),
                x_label: "time [s]".into(),
                y_label: y_label.into(),
                legend: Legend::Outside,
                x: &t[..k_zoom],
                original_name: "original (simulation)".into(),
                original: &orig[..k_zoom],
                model_name: "identified model".into(),
                model: &idv[..k_zoom],
                model_style: Style::Dashed,
                max_points: 4000,
            }
            .chart();
            let rest = Chart {
                title: format!("residual, first {:.1} s", rec.time(k_end - 1) - rec.t0()),
                x_label: "time [s]".into(),
                y_label: "original − identified [rad]".into(),
                log_y: false,
                legend: Legend::Outside,
                series: vec![Series {
                    name: "residual".into(),
                    points: thinned(&t[..k_end], &residual[..k_end], 4000),
                    style: Style::Thin,
                    color: 2,
                }],
            };
            let figure = Figure {
                title: format!("{name} ({hinge} hinge) at {u} m/s: VAF {vaf:.2} %"),
                panels: vec![zoom, rest],
            };
            written.extend(figure.write(
                &Theme::REPORT,
                &out.join(format!("fig4_response_{name}_{u}ms")),
            )?);
        }
        // Fig. 5: the induction factor (when identified)
        if let Some(ia) = p.states.iter().position(|s| s == "a") {
            let orig: Vec<f64> = rec.channel("a")?.to_vec();
            let vaf = p.vaf_percent[ia].1;
            let chart = Response {
                title: format!("Axial induction factor at {u} m/s"),
                x_label: "time [s]".into(),
                y_label: "a − steady a [-]".into(),
                legend: Legend::Outside,
                x: &t,
                original_name: "original".into(),
                original: &orig,
                model_name: format!("identified (VAF {vaf:.1} %)"),
                model: &col(ia),
                model_style: Style::Dashed,
                max_points: 4000,
            }
            .chart();
            written
                .extend(chart.write(&Theme::REPORT, &out.join(format!("fig5_induction_{u}ms")))?);
        }
    }
    // Figs. 6–7: first flap and first lag mode shapes at the first wind speed
    if let Some(p) = study.points.first() {
        for (fig, want) in [
            ("fig6_first_flap", "1st flap"),
            ("fig7_first_lag", "1st lag"),
        ] {
            let Some(e) = p.exact_labels.iter().position(|l| l == want) else {
                continue;
            };
            fn deflection(d: &ModeDeflection) -> Deflection<'_> {
                Deflection::new(&d.radius, &d.flap, &d.lag, d.coupling_percent)
            }
            let (ex, id) = p.deflections_of_exact(e);
            let chart = mode_shape_chart(
                format!(
                    "{want} mode at {} m/s ({:.3} Hz), tip deflection 1 m",
                    p.wind_speed, p.exact_modes[e].frequency_hz
                ),
                Legend::Outside,
                deflection(&ex),
                id.as_ref().map(|(d, mac)| (deflection(d), *mac)),
            );
            written.extend(chart.write(&Theme::REPORT, &out.join(fig))?);
        }
    }
    Ok(written)
}
