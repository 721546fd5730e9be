//! Ready-made charts of an identification study, built from plain numbers: the singular values of the data matrix (Fig. 3), a record against a model's response (Figs. 4, 5, 14–15) and a mode shape along the span (Figs. 6–7), drawn alike by `rotorsid analyze` and `cargo xtask validate`.

use crate::chart::{Chart, Legend, Series, Style, thinned};

/// The singular values of the data matrix (Fig. 3) on a log axis against
/// their index (from 1): one line with markers per set, coloured in order.
/// Each set is its legend entry and its values, largest first.
pub fn singular_values_chart(sets: Vec<(String, &[f64])>, legend: Legend) -> Chart {
    let series = sets
        .into_iter()
        .enumerate()
        .map(|(c, (name, values))| Series {
            name,
            points: values
                .iter()
                .enumerate()
                .map(|(i, &s)| ((i + 1) as f64, s))
                .collect(),
            style: Style::LineMarkers,
            color: c,
        })
        .collect();
    Chart {
        title: "Singular values of the data matrix".into(),
        x_label: "index [-]".into(),
        y_label: "singular value [-]".into(),
        log_y: true,
        legend,
        series,
    }
}

/// A record (simulated or measured) against a model's response to the same
/// start, sample by sample: [`Response::chart`] draws the original as a
/// solid line (colour 0) and the model over it (colour 1), each thinned to
/// at most `max_points` points.
#[derive(Debug, Clone)]
pub struct Response<'a> {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit (`time [s]`).
    pub x_label: String,
    /// y-axis label with unit (`hinge angle − steady [rad]`).
    pub y_label: String,
    /// Legend corner.
    pub legend: Legend,
    /// x of every sample.
    pub x: &'a [f64],
    /// Legend entry of the original.
    pub original_name: String,
    /// The original, one value per `x`.
    pub original: &'a [f64],
    /// Legend entry of the model's response.
    pub model_name: String,
    /// The model's response, one value per `x`.
    pub model: &'a [f64],
    /// How the model is drawn over the original ([`Style::Dashed`] for a
    /// short window, [`Style::Thin`] over a long oscillating record).
    pub model_style: Style,
    /// At most this many points per series.
    pub max_points: usize,
}

impl Response<'_> {
    /// The chart.
    pub fn chart(self) -> Chart {
        Chart {
            title: self.title,
            x_label: self.x_label,
            y_label: self.y_label,
            log_y: false,
            legend: self.legend,
            series: vec![
                Series {
                    name: self.original_name,
                    points: thinned(self.x, self.original, self.max_points),
                    style: Style::Line,
                    color: 0,
                },
                Series {
                    name: self.model_name,
                    points: thinned(self.x, self.model, self.max_points),
                    style: self.model_style,
                    color: 1,
                },
            ],
        }
    }
}

/// A mode shape drawn as the blade's deflection: per point along the span
/// its radius [m] and its flapwise and lagwise deflection [m], and the
/// flap/lag coupling [%].
#[derive(Debug, Clone, Copy)]
pub struct Deflection<'a> {
    /// Radius of each point [m].
    pub radius: &'a [f64],
    /// Flapwise deflection of each point [m].
    pub flap: &'a [f64],
    /// Lagwise deflection of each point [m].
    pub lag: &'a [f64],
    /// The flap/lag coupling of the shape [%].
    pub coupling_percent: f64,
}

impl<'a> Deflection<'a> {
    /// The deflection of points at `radius` [m]: `flap` and `lag` [m], one
    /// per point, with the shape's flap/lag coupling [%].
    pub fn new(radius: &'a [f64], flap: &'a [f64], lag: &'a [f64], coupling_percent: f64) -> Self {
        Self {
            radius,
            flap,
            lag,
            coupling_percent,
        }
    }
}

/// A mode shape along the span (Figs. 6–7): the exact shape's flapwise
/// (colour 0) and lagwise (colour 1) deflection dashed, and the identified
/// one's, with its MAC against the exact one, as lines with markers.
pub fn mode_shape_chart(
    title: String,
    legend: Legend,
    exact: Deflection<'_>,
    identified: Option<(Deflection<'_>, f64)>,
) -> Chart {
    let along = |d: &[f64], r: &[f64]| r.iter().copied().zip(d.iter().copied()).collect();
    let mut series = vec![
        Series {
            name: format!("exact flapwise (coupling {:.1} %)", exact.coupling_percent),
            points: along(exact.flap, exact.radius),
            style: Style::Dashed,
            color: 0,
        },
        Series {
            name: "exact lagwise".into(),
            points: along(exact.lag, exact.radius),
            style: Style::Dashed,
            color: 1,
        },
    ];
    if let Some((id, mac)) = identified {
        series.push(Series {
            name: format!(
                "identified flapwise (coupling {:.1} %, MAC {mac:.3})",
                id.coupling_percent
            ),
            points: along(id.flap, id.radius),
            style: Style::LineMarkers,
            color: 0,
        });
        series.push(Series {
            name: "identified lagwise".into(),
            points: along(id.lag, id.radius),
            style: Style::LineMarkers,
            color: 1,
        });
    }
    Chart {
        title,
        x_label: "radius [m]".into(),
        y_label: "deflection [m]".into(),
        log_y: false,
        legend,
        series,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Theme;

    /// The singular values sit at indices 1..n on a log axis, one colour per
    /// set; the response thins both series to the same x and keeps the
    /// model's style; the mode shape has its identified pair only when
    /// given. Each renders.
    #[test]
    fn the_study_charts_carry_their_data() {
        let (a, b) = ([10.0, 1.0, 0.1], [5.0, 0.5]);
        let c = singular_values_chart(
            vec![("7 m/s".into(), &a[..]), ("10 m/s".into(), &b[..])],
            Legend::Outside,
        );
        assert!(c.log_y);
        assert_eq!(c.series[0].points, [(1.0, 10.0), (2.0, 1.0), (3.0, 0.1)]);
        assert_eq!((c.series[1].color, c.series[1].points.len()), (1, 2));
        assert!(c.to_svg(&Theme::DOCS).unwrap().contains("10 m/s"));

        let t: Vec<f64> = (0..5000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t.iter().map(|t| (7.0 * t).sin()).collect();
        let z: Vec<f64> = y.iter().map(|v| 0.99 * v).collect();
        let r = Response {
            title: "q1".into(),
            x_label: "time [s]".into(),
            y_label: "q1 [rad]".into(),
            legend: Legend::UpperRight,
            x: &t,
            original_name: "original".into(),
            original: &y,
            model_name: "model".into(),
            model: &z,
            model_style: Style::Thin,
            max_points: 1000,
        }
        .chart();
        let (o, m) = (&r.series[0], &r.series[1]);
        assert!(o.points.len() <= 1000 && o.points.len() == m.points.len());
        assert!(o.points.iter().zip(&m.points).all(|(p, q)| p.0 == q.0));
        assert_eq!((o.style, m.style, m.color), (Style::Line, Style::Thin, 1));

        let d = Deflection {
            radius: &[0.0, 20.0, 40.0],
            flap: &[0.0, 0.3, 1.0],
            lag: &[0.0, 0.01, 0.02],
            coupling_percent: 2.0,
        };
        let exact_only = mode_shape_chart("1st flap".into(), Legend::UpperLeft, d, None);
        assert_eq!(exact_only.series.len(), 2);
        assert_eq!(exact_only.series[0].points[2], (40.0, 1.0));
        let both = mode_shape_chart("1st flap".into(), Legend::UpperLeft, d, Some((d, 0.999)));
        assert_eq!(both.series.len(), 4);
        assert!(both.series[2].name.contains("MAC 0.999"));
        assert!(both.to_png(&Theme::REPORT).is_ok());
    }
}
