//! Engineering plots (PNG and SVG, through plotters): line and marker charts
//! with axis labels carrying units, a legend, and optionally a logarithmic
//! y axis. Every figure of `rotorsid analyze` (Campbell frequencies and
//! damping against wind speed, responses against identified responses,
//! singular values, mode shapes along the span) is one [`Chart`].
//!
//! Files are written atomically: drawn to a temporary file beside the target,
//! then renamed, so a failure leaves no partial figure.

use std::path::{Path, PathBuf};
use std::sync::Once;

use anyhow::{Context, Result, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line.
    Line,
    /// Markers only (e.g. identified values).
    Markers,
    /// A line with markers.
    LineMarkers,
    /// A dashed line (e.g. the exact reference).
    Dashed,
    /// Hollow markers (e.g. identified values whose verdict is not good).
    HollowMarkers,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// Index into the palette (series with the same colour belong together,
    /// e.g. a mode's identified markers and exact line).
    pub color: usize,
}

/// A chart: title, axis labels (with units) and series.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit, e.g. `wind speed [m/s]`.
    pub x_label: String,
    /// y-axis label with unit, e.g. `frequency [Hz]`.
    pub y_label: String,
    /// Logarithmic y axis (all y must then be > 0).
    pub log_y: bool,
    /// The data.
    pub series: Vec<Series>,
}

/// A colour-blind-safe palette (Okabe & Ito 2008), cycled.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // Without a registered font the bitmap backend cannot draw text.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The plotted range of the data, padded by 5 % (a degenerate range is widened).
fn range(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return None;
    }
    if log {
        return Some((lo / 2.0, hi * 2.0));
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        let w = lo.abs().max(1.0) * 0.1;
        return Some((lo - w, hi + w));
    }
    let pad = 0.05 * (hi - lo);
    Some((lo - pad, hi + pad))
}

impl Chart {
    fn ranges(&self) -> Result<((f64, f64), (f64, f64))> {
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        let x = range(pts().map(|p| p.0), false);
        let y = range(pts().map(|p| p.1), self.log_y);
        match (x, y) {
            (Some(x), Some(y)) => Ok((x, y)),
            _ => bail!("chart `{}` has no finite points to draw", self.title),
        }
    }

    /// Draw on any plotters backend.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let ((x0, x1), (y0, y1)) = self.ranges()?;
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&self.title, ("sans-serif", 26))
            .margin(18)
            .x_label_area_size(55)
            .y_label_area_size(80);
        if self.log_y {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .label_style(("sans-serif", 16))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            self.draw_series(&mut chart)?;
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        } else {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .label_style(("sans-serif", 16))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            self.draw_series(&mut chart)?;
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
        root.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
        Ok(())
    }

    fn draw_series<'a, DB, CT>(&self, chart: &mut ChartContext<'a, DB, CT>) -> Result<()>
    where
        DB: DrawingBackend + 'a,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        for s in &self.series {
            let color = PALETTE[s.color % PALETTE.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let err = |e| anyhow::anyhow!("{e:?}");
            match s.style {
                Style::Line | Style::LineMarkers => {
                    chart
                        .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                        .map_err(err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                        });
                    if s.style == Style::LineMarkers {
                        chart
                            .draw_series(pts.iter().map(|p| Circle::new(*p, 4, color.filled())))
                            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                    }
                }
                Style::Markers => {
                    chart
                        .draw_series(pts.iter().map(|p| Circle::new(*p, 5, color.filled())))
                        .map_err(err)?
                        .label(&s.name)
                        .legend(move |(x, y)| Circle::new((x + 11, y), 5, color.filled()));
                }
                Style::HollowMarkers => {
                    chart
                        .draw_series(
                            pts.iter()
                                .map(|p| Circle::new(*p, 6, color.stroke_width(2))),
                        )
                        .map_err(err)?
                        .label(&s.name)
                        .legend(move |(x, y)| Circle::new((x + 11, y), 6, color.stroke_width(2)));
                }
                Style::Dashed => {
                    chart
                        .draw_series(DashedLineSeries::new(
                            pts.clone(),
                            8,
                            5,
                            color.stroke_width(2),
                        ))
                        .map_err(err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(1))
                        });
                }
            }
        }
        Ok(())
    }

    /// Write `<stem>.png` and `<stem>.svg` atomically; returns both paths.
    pub fn write(&self, stem: &Path) -> Result<[PathBuf; 2]> {
        register_font();
        let png = stem.with_extension("png");
        let svg = stem.with_extension("svg");
        let tmp = |p: &Path, ext: &str| p.with_extension(format!("tmp.{ext}"));
        let (png_tmp, svg_tmp) = (tmp(&png, "png"), tmp(&svg, "svg"));
        let size = (1100, 720);
        let result = (|| -> Result<()> {
            self.draw(&BitMapBackend::new(&png_tmp, size).into_drawing_area())?;
            self.draw(&SVGBackend::new(&svg_tmp, size).into_drawing_area())?;
            std::fs::rename(&png_tmp, &png).with_context(|| png.display().to_string())?;
            std::fs::rename(&svg_tmp, &svg).with_context(|| svg.display().to_string())?;
            Ok(())
        })();
        if result.is_err() {
            let _ = std::fs::remove_file(&png_tmp);
            let _ = std::fs::remove_file(&svg_tmp);
        }
        result.with_context(|| format!("drawing `{}` to {}", self.title, stem.display()))?;
        Ok([png, svg])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn campbell() -> Chart {
        let winds = [7.0, 10.0, 13.0, 16.0, 19.0];
        Chart {
            title: "Campbell diagram".into(),
            x_label: "wind speed [m/s]".into(),
            y_label: "frequency [Hz]".into(),
            log_y: false,
            series: vec![
                Series {
                    name: "1st flap, identified".into(),
                    points: winds.iter().map(|&w| (w, 0.98 + 0.001 * w)).collect(),
                    style: Style::Markers,
                    color: 0,
                },
                Series {
                    name: "1st flap, exact".into(),
                    points: winds.iter().map(|&w| (w, 0.98 + 0.001 * w)).collect(),
                    style: Style::Dashed,
                    color: 0,
                },
            ],
        }
    }

    #[test]
    fn png_and_svg_are_written_with_labels_and_legend() {
        let dir = tempfile::tempdir().unwrap();
        let [png, svg] = campbell().write(&dir.path().join("campbell")).unwrap();
        let png_bytes = std::fs::read(&png).unwrap();
        assert_eq!(&png_bytes[1..4], b"PNG");
        let svg_text = std::fs::read_to_string(&svg).unwrap();
        for label in [
            "wind speed [m/s]",
            "frequency [Hz]",
            "1st flap, identified",
            "Campbell diagram",
        ] {
            assert!(svg_text.contains(label), "SVG lacks `{label}`");
        }
        // No temporary files are left behind.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn log_axis_and_empty_charts() {
        let dir = tempfile::tempdir().unwrap();
        let sv = Chart {
            title: "singular values".into(),
            x_label: "index [-]".into(),
            y_label: "singular value [-]".into(),
            log_y: true,
            series: vec![Series {
                name: "σ".into(),
                points: (0..30)
                    .map(|i| (i as f64, 10f64.powf(-0.2 * i as f64)))
                    .collect(),
                style: Style::LineMarkers,
                color: 1,
            }],
        };
        sv.write(&dir.path().join("sv")).unwrap();
        let empty = Chart {
            series: vec![],
            ..campbell()
        };
        let e = empty.write(&dir.path().join("empty")).unwrap_err();
        assert!(format!("{e:#}").contains("no finite points"), "{e:#}");
        assert!(!dir.path().join("empty.png").exists());
    }
}
