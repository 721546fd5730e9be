//! The Campbell diagram: tracked modes' frequencies with the per-revolution
//! excitation lines (1P, 3P, 6P, ...) on one panel, their damping on another.

use crate::chart::{Chart, Legend, Series, Style};
use crate::figure::Figure;

/// The number of palette colours the tracks cycle through: the first six
/// of [`crate::PALETTE`]; its black and dark grey draw the `nP` lines.
const TRACK_COLORS: usize = 6;

/// The style and palette colour of the k-th `nP` line: thin grey, dashed
/// grey, dashed black, then again.
fn harmonic_style(k: usize) -> (Style, usize) {
    [(Style::Thin, 7), (Style::Dashed, 7), (Style::Dashed, 6)][k % 3]
}

/// Damping ratios [%] below which a track is drawn on the panel of the
/// lightly damped modes (as `rotorsid analyze`'s Fig. 9: a 0–70 % axis
/// would flatten them to zero).
pub const LIGHT_DAMPING_PERCENT: f64 = 2.0;

/// One tracked mode of a Campbell diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellTrack {
    /// Legend entry, e.g. `1 1st flap`.
    pub label: String,
    /// Per operating point where the track has a member: x (the diagram's
    /// abscissa), natural frequency [Hz], damping ratio [%] and whether the
    /// tracking is flagged there (the step into this point matched the
    /// shape poorly).
    pub points: Vec<CampbellPoint>,
}

/// One member of a [`CampbellTrack`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CampbellPoint {
    /// Abscissa (wind speed [m/s] or rotor speed [rpm]).
    pub x: f64,
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Damping ratio [%].
    pub damping_percent: f64,
    /// The tracking is not trusted here (drawn as a hollow marker).
    pub flagged: bool,
}

/// What a Campbell diagram shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Campbell {
    /// The figure's title.
    pub title: String,
    /// The abscissa's label with its unit, e.g. `wind speed [m/s]`.
    pub x_label: String,
    /// The rotor's rotation frequency `Ω/2π` [Hz] at each abscissa, as
    /// `(x, Ω/2π)`.
    pub rotor_frequency_hz: Vec<(f64, f64)>,
    /// The multiples of the rotation frequency drawn as lines (e.g. 1, 3, 6).
    pub harmonics: Vec<u32>,
    /// The tracked modes.
    pub tracks: Vec<CampbellTrack>,
}

impl Campbell {
    /// The figure: the frequency panel (tracks as lines with markers, the
    /// `nP` lines in grey and black) above the damping panel (two panels
    /// when some tracks stay below [`LIGHT_DAMPING_PERCENT`] and others do
    /// not); flagged points as hollow markers with their own legend entry;
    /// legends outside the data.
    pub fn figure(&self) -> Figure {
        let mut frequency = Vec::new();
        let mut damping = Vec::new();
        for (c, t) in self.tracks.iter().enumerate() {
            let color = c % TRACK_COLORS;
            for (series, value) in [
                (
                    &mut frequency,
                    (|p: &CampbellPoint| p.frequency_hz) as fn(&CampbellPoint) -> f64,
                ),
                (&mut damping, |p: &CampbellPoint| p.damping_percent),
            ] {
                series.push(Series {
                    name: t.label.clone(),
                    points: t.points.iter().map(|p| (p.x, value(p))).collect(),
                    style: Style::LineMarkers,
                    color,
                });
                let flagged: Vec<(f64, f64)> = t
                    .points
                    .iter()
                    .filter(|p| p.flagged)
                    .map(|p| (p.x, value(p)))
                    .collect();
                if !flagged.is_empty() {
                    series.push(Series {
                        name: format!("{}: tracking uncertain", t.label),
                        points: flagged,
                        style: Style::HollowMarkers,
                        color,
                    });
                }
            }
        }
        for (k, &n) in self.harmonics.iter().enumerate() {
            let (style, color) = harmonic_style(k);
            frequency.push(Series {
                name: format!("{n}P"),
                points: self
                    .rotor_frequency_hz
                    .iter()
                    .map(|&(x, f)| (x, f64::from(n) * f))
                    .collect(),
                style,
                color,
            });
        }
        let panel = |title: &str, y_label: &str, series| Chart {
            title: title.into(),
            x_label: self.x_label.clone(),
            y_label: y_label.into(),
            log_y: false,
            legend: Legend::Outside,
            series,
        };
        let light = format!("lightly damped modes (|ζ| < {LIGHT_DAMPING_PERCENT} %)");
        let damping = Figure::split_by_magnitude(
            panel("damping", "damping ratio ζ [%]", damping),
            LIGHT_DAMPING_PERCENT,
            "damping: strongly damped modes",
            &format!("damping: {light}"),
        );
        let mut panels = vec![panel("natural frequencies", "frequency [Hz]", frequency)];
        panels.extend(damping.panels.into_iter().map(|mut p| {
            if p.title.is_empty() {
                p.title = "damping".into();
            }
            p
        }));
        Figure {
            title: self.title.clone(),
            panels,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Theme, overlaps};

    fn diagram() -> Campbell {
        let rpm = [6.0, 9.0, 12.0];
        let point = |x: f64, f: f64, flagged| CampbellPoint {
            x,
            frequency_hz: f,
            damping_percent: 0.1 * f,
            flagged,
        };
        Campbell {
            title: "Campbell diagram".into(),
            x_label: "rotor speed [rpm]".into(),
            rotor_frequency_hz: rpm.iter().map(|&r| (r, r / 60.0)).collect(),
            harmonics: vec![1, 3, 6],
            tracks: vec![
                CampbellTrack {
                    label: "1 1st flap".into(),
                    points: rpm
                        .iter()
                        .map(|&r| point(r, 0.7 + 0.01 * r, false))
                        .collect(),
                },
                CampbellTrack {
                    label: "2 1st edge".into(),
                    points: vec![point(6.0, 1.1, false), point(12.0, 1.12, true)],
                },
            ],
        }
    }

    /// The nP lines are n times the rotation frequency, a flagged point gets
    /// its own hollow-marker entry, and no legend covers a panel's data.
    #[test]
    fn the_campbell_figure_draws_the_harmonics_and_marks_flagged_points() {
        let d = diagram();
        let fig = d.figure();
        assert_eq!(fig.panels.len(), 2);
        let f = &fig.panels[0];
        let three = f.series.iter().find(|s| s.name == "3P").unwrap();
        let expected: Vec<(f64, f64)> = [6.0, 9.0, 12.0]
            .iter()
            .map(|&r| (r, 3.0 * (r / 60.0)))
            .collect();
        assert_eq!(three.points, expected);
        assert_eq!(three.style, Style::Dashed);
        let flagged: Vec<_> = f
            .series
            .iter()
            .filter(|s| s.style == Style::HollowMarkers)
            .collect();
        assert_eq!(flagged.len(), 1);
        assert_eq!(flagged[0].name, "2 1st edge: tracking uncertain");
        assert_eq!(flagged[0].points, vec![(12.0, 1.12)]);
        // damping in the second panel, with the same flag and no nP line
        let z = &fig.panels[1];
        assert!(z.series.iter().all(|s| !s.name.ends_with('P')));
        assert!(
            z.series
                .iter()
                .any(|s| s.points == vec![(12.0, 0.1 * 1.12)])
        );
        let layout = fig.layout(&Theme::REPORT).unwrap();
        for l in &layout {
            assert!(!overlaps(l.plot, l.legend.unwrap()));
        }
        // the 1P line at 6 rpm (0.1 Hz) and the 6P line at 12 rpm (1.2 Hz)
        // are on the frequency axis; the damping axis holds 0.076–0.112 %
        let (lo, hi) = layout[0].y_range;
        assert!(lo <= 0.1 && hi >= 1.2, "{lo} {hi}");
        let (lo, hi) = layout[1].y_range;
        assert!(lo <= 0.076 && (0.112..0.2).contains(&hi), "{lo} {hi}");
        // a strongly damped track puts the light ones on a panel of their own
        let mut d = d;
        for p in &mut d.tracks[0].points {
            p.damping_percent = 40.0;
        }
        let split = d.figure();
        assert_eq!(split.panels.len(), 3);
        assert!(split.panels[2].title.contains("lightly damped"));
        assert!(
            split.panels[2]
                .series
                .iter()
                .all(|s| s.name.starts_with("2 1st edge"))
        );
        let svg = fig.to_svg(&Theme::REPORT).unwrap();
        assert!(svg.contains("6P") && svg.contains("rotor speed [rpm]"));
    }
}
