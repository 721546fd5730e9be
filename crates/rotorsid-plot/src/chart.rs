//! The chart, its series and theme, and the drawing on plotters' bitmap and SVG backends.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line ([`Theme::line_width`]).
    Line,
    /// Markers only (e.g. identified values).
    Markers,
    /// A line with markers.
    LineMarkers,
    /// A dashed line (e.g. the exact reference; for a few points only: every
    /// dash is an SVG element).
    Dashed,
    /// A thin solid line drawn over a [`Style::Line`] (a model's response
    /// over the simulated one: compact where a dashed line over a long
    /// oscillating record would be thousands of dashes).
    Thin,
    /// Hollow markers (values flagged as not trustworthy, e.g. identified
    /// modes whose verdict is not `good`).
    HollowMarkers,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry (empty: no legend entry).
    pub name: String,
    /// The points, in drawing order (non-finite points are skipped).
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// Index into [`PALETTE`], cycled (series with the same colour belong
    /// together, e.g. a mode's identified markers and exact line).
    pub color: usize,
}

/// Where the legend goes (where the data leave room).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    /// Upper left.
    UpperLeft,
    /// Upper right.
    UpperRight,
    /// Middle right (plotters' default).
    MiddleRight,
}

/// A chart: title, axis labels (with units), legend corner and series.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x-axis label with unit, e.g. `wind speed [m/s]`.
    pub x_label: String,
    /// y-axis label with unit, e.g. `frequency [Hz]`.
    pub y_label: String,
    /// Logarithmic y axis (only y > 0 are then drawn).
    pub log_y: bool,
    /// Legend corner.
    pub legend: Legend,
    /// The data.
    pub series: Vec<Series>,
}

/// Every drawing size of a chart [px, or font size in px].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Theme {
    /// Image width and height [px].
    pub size: (u32, u32),
    /// Title font size.
    pub caption_font: u32,
    /// Tick-label and axis-label font size.
    pub label_font: u32,
    /// Legend font size.
    pub legend_font: u32,
    /// Margin around the plot [px].
    pub margin: u32,
    /// Height of the x-label area [px].
    pub x_label_area: u32,
    /// Width of the y-label area [px].
    pub y_label_area: u32,
    /// At most this many light grid lines between two labelled ones (0: none).
    pub light_lines: usize,
    /// Width of [`Style::Line`] and [`Style::LineMarkers`] [px].
    pub line_width: u32,
    /// Width of [`Style::Thin`] [px].
    pub thin_width: u32,
    /// Marker radius of [`Style::LineMarkers`] [px].
    pub line_marker_radius: u32,
    /// Marker radius of [`Style::Markers`] [px].
    pub marker_radius: u32,
}

impl Theme {
    /// The figures of `rotorsid analyze`: 1100 × 720 PNG and SVG.
    pub const REPORT: Theme = Theme {
        size: (1100, 720),
        caption_font: 26,
        label_font: 16,
        legend_font: 15,
        margin: 18,
        x_label_area: 55,
        y_label_area: 80,
        light_lines: 10,
        line_width: 2,
        thin_width: 1,
        line_marker_radius: 4,
        marker_radius: 5,
    };

    /// The figures of `docs/validation.md`: 900 × 560 SVG without light grid lines.
    pub const DOCS: Theme = Theme {
        size: (900, 560),
        caption_font: 22,
        label_font: 14,
        legend_font: 13,
        margin: 14,
        x_label_area: 48,
        y_label_area: 72,
        light_lines: 0,
        line_width: 3,
        thin_width: 1,
        line_marker_radius: 3,
        marker_radius: 4,
    };
}

/// Width of a dashed line and of a dashed series' legend sample [px].
const DASH_WIDTH: u32 = 2;
const DASH_LEGEND_WIDTH: u32 = 1;
/// Dash and gap length [px].
const DASH: (u32, u32) = (8, 5);

/// A colour-blind-safe palette (Okabe & Ito 2008), cycled.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// Why a chart was not drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// No finite point (on a log axis: no positive y) to draw.
    #[error("chart `{title}` has no finite points to draw")]
    NoData {
        /// The chart's title.
        title: String,
    },
    /// plotters failed while drawing.
    #[error("chart `{title}`: drawing failed: {message}")]
    Draw {
        /// The chart's title.
        title: String,
        /// plotters' error.
        message: String,
    },
    /// The drawn bitmap could not be encoded as PNG.
    #[error("chart `{title}`: PNG encoding failed: {message}")]
    Encode {
        /// The chart's title.
        title: String,
        /// The encoder's error.
        message: String,
    },
    /// Writing a file failed (the file and the operating-system error).
    #[error(transparent)]
    Write(#[from] rotorsid_capture::Error),
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // Without a registered font plotters cannot lay out text (ab_glyph).
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The plotted range of the data, padded by 5 % (a degenerate range is
/// widened; on a log axis a factor 2 each way).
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

/// At most `max_points` evenly strided points of `(t, y)` (for drawing a
/// long time series; every statistic belongs on the full data).
pub fn thinned(t: &[f64], y: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let every = t.len().div_ceil(max_points.max(1)).max(1);
    t.iter()
        .zip(y)
        .step_by(every)
        .map(|(&a, &b)| (a, b))
        .collect()
}

type Ranges = ((f64, f64), (f64, f64));

impl Chart {
    fn ranges(&self) -> Result<Ranges, Error> {
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        match (
            range(pts().map(|p| p.0), false),
            range(pts().map(|p| p.1), self.log_y),
        ) {
            (Some(x), Some(y)) => Ok((x, y)),
            _ => Err(Error::NoData {
                title: self.title.clone(),
            }),
        }
    }

    fn draw_error(&self, e: impl std::fmt::Debug) -> Error {
        Error::Draw {
            title: self.title.clone(),
            message: format!("{e:?}"),
        }
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self, theme: &Theme) -> Result<String, Error> {
        register_font();
        let ranges = self.ranges()?;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, theme.size).into_drawing_area();
            self.draw(&root, theme, ranges)?;
        }
        Ok(svg)
    }

    /// The chart as the bytes of a PNG file (8-bit RGB).
    pub fn to_png(&self, theme: &Theme) -> Result<Vec<u8>, Error> {
        use image::ImageEncoder;
        register_font();
        let ranges = self.ranges()?;
        let (w, h) = theme.size;
        let mut rgb = vec![0u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, theme.size).into_drawing_area();
            self.draw(&root, theme, ranges)?;
        }
        let mut png = Vec::new();
        image::codecs::png::PngEncoder::new(&mut png)
            .write_image(&rgb, w, h, image::ColorType::Rgb8)
            .map_err(|e| Error::Encode {
                title: self.title.clone(),
                message: e.to_string(),
            })?;
        Ok(png)
    }

    /// Write `<stem>.png` and `<stem>.svg`, each atomically; returns both
    /// paths. The extension is appended, so a stem with a dot in it
    /// (`fig4_q1_10.4ms`) keeps it. Nothing is written when the chart
    /// cannot be drawn.
    pub fn write(&self, theme: &Theme, stem: &Path) -> Result<[PathBuf; 2], Error> {
        let [png, svg] = figure_paths(stem);
        let (png_bytes, svg_text) = (self.to_png(theme)?, self.to_svg(theme)?);
        rotorsid_capture::write_atomic(&png, &png_bytes)?;
        rotorsid_capture::write_atomic(&svg, svg_text.as_bytes())?;
        Ok([png, svg])
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        theme: &Theme,
        ((x0, x1), (y0, y1)): Ranges,
    ) -> Result<(), Error>
    where
        DB::ErrorType: 'static,
    {
        let err = |e| self.draw_error(e);
        root.fill(&WHITE).map_err(err)?;
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&self.title, ("sans-serif", theme.caption_font))
            .margin(theme.margin)
            .x_label_area_size(theme.x_label_area)
            .y_label_area_size(theme.y_label_area);
        if self.log_y {
            let chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?;
            self.draw_in(chart, theme)?;
        } else {
            let chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
            self.draw_in(chart, theme)?;
        }
        root.present().map_err(err)?;
        Ok(())
    }

    /// Mesh, series and legend in built coordinates (linear or log y).
    fn draw_in<'a, DB, Y>(
        &self,
        mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
        theme: &Theme,
    ) -> Result<(), Error>
    where
        DB: DrawingBackend + 'a,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let log_labels = |v: &f64| format!("{v:.0e}");
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", theme.label_font))
            .max_light_lines(theme.light_lines);
        if self.log_y {
            mesh.y_label_formatter(&log_labels);
        }
        mesh.draw().map_err(|e| self.draw_error(e))?;
        self.draw_series(&mut chart, theme)?;
        chart
            .configure_series_labels()
            .position(match self.legend {
                Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
                Legend::UpperRight => SeriesLabelPosition::UpperRight,
                Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", theme.legend_font))
            .draw()
            .map_err(|e| self.draw_error(e))
    }

    fn draw_series<'a, DB, CT>(
        &self,
        chart: &mut ChartContext<'a, DB, CT>,
        theme: &Theme,
    ) -> Result<(), Error>
    where
        DB: DrawingBackend + 'a,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        let err = |e| self.draw_error(e);
        for s in &self.series {
            let color = PALETTE[s.color % PALETTE.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let labelled = !s.name.is_empty();
            match s.style {
                Style::Line | Style::LineMarkers | Style::Thin => {
                    let width = if s.style == Style::Thin {
                        theme.thin_width
                    } else {
                        theme.line_width
                    };
                    let a = chart
                        .draw_series(LineSeries::new(pts.clone(), color.stroke_width(width)))
                        .map_err(err)?;
                    if labelled {
                        a.label(&s.name).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(width))
                        });
                    }
                    if s.style == Style::LineMarkers {
                        let r = theme.line_marker_radius;
                        chart
                            .draw_series(pts.iter().map(|p| Circle::new(*p, r, color.filled())))
                            .map_err(err)?;
                    }
                }
                Style::Markers => {
                    let r = theme.marker_radius;
                    let a = chart
                        .draw_series(pts.iter().map(|p| Circle::new(*p, r, color.filled())))
                        .map_err(err)?;
                    if labelled {
                        a.label(&s.name)
                            .legend(move |(x, y)| Circle::new((x + 11, y), r, color.filled()));
                    }
                }
                Style::HollowMarkers => {
                    let r = theme.marker_radius + 1;
                    let a = chart
                        .draw_series(
                            pts.iter()
                                .map(|p| Circle::new(*p, r, color.stroke_width(2))),
                        )
                        .map_err(err)?;
                    if labelled {
                        a.label(&s.name).legend(move |(x, y)| {
                            Circle::new((x + 11, y), r, color.stroke_width(2))
                        });
                    }
                }
                Style::Dashed => {
                    let a = chart
                        .draw_series(DashedLineSeries::new(
                            pts,
                            DASH.0,
                            DASH.1,
                            color.stroke_width(DASH_WIDTH),
                        ))
                        .map_err(err)?;
                    if labelled {
                        a.label(&s.name).legend(move |(x, y)| {
                            PathElement::new(
                                vec![(x, y), (x + 22, y)],
                                color.stroke_width(DASH_LEGEND_WIDTH),
                            )
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

/// The `.png` and `.svg` paths of a figure stem: the extension is appended,
/// never substituted for what follows the stem's last dot.
fn figure_paths(stem: &Path) -> [PathBuf; 2] {
    let with = |ext: &str| {
        let mut name = stem.as_os_str().to_owned();
        name.push(ext);
        PathBuf::from(name)
    };
    [with(".png"), with(".svg")]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_names_keep_the_decimals_of_the_stem() {
        let [a, _] = figure_paths(Path::new("out/fig4_q1_10.4ms"));
        let [b, bs] = figure_paths(Path::new("out/fig4_q1_10.6ms"));
        assert_eq!(a, Path::new("out/fig4_q1_10.4ms.png"));
        assert_eq!(b, Path::new("out/fig4_q1_10.6ms.png"));
        assert_eq!(bs, Path::new("out/fig4_q1_10.6ms.svg"));
    }

    fn campbell() -> Chart {
        let winds = [7.0, 10.0, 13.0, 16.0, 19.0];
        Chart {
            title: "Campbell diagram".into(),
            x_label: "wind speed [m/s]".into(),
            y_label: "frequency [Hz]".into(),
            log_y: false,
            legend: Legend::MiddleRight,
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
                Series {
                    name: String::new(),
                    points: winds.iter().map(|&w| (w, 1.5)).collect(),
                    style: Style::Thin,
                    color: 9,
                },
            ],
        }
    }

    fn n_files(dir: &Path) -> usize {
        std::fs::read_dir(dir).unwrap().count()
    }

    #[test]
    fn png_and_svg_are_written_with_labels_and_legend() {
        let dir = tempfile::tempdir().unwrap();
        let [png, svg] = campbell()
            .write(&Theme::REPORT, &dir.path().join("campbell"))
            .unwrap();
        let png_bytes = std::fs::read(&png).unwrap();
        assert_eq!(&png_bytes[..8], b"\x89PNG\r\n\x1a\n");
        // the IHDR chunk carries the theme's size
        let be = |i: usize| u32::from_be_bytes(png_bytes[i..i + 4].try_into().unwrap());
        assert_eq!((be(16), be(20)), Theme::REPORT.size);
        let svg_text = std::fs::read_to_string(&svg).unwrap();
        assert!(svg_text.contains(r#"width="1100" height="720""#));
        for label in [
            "wind speed [m/s]",
            "frequency [Hz]",
            "1st flap, identified",
            "Campbell diagram",
        ] {
            assert!(svg_text.contains(label), "SVG lacks `{label}`");
        }
        // the file is the in-memory document, and no temporary file is left
        assert_eq!(svg_text, campbell().to_svg(&Theme::REPORT).unwrap());
        assert_eq!(n_files(dir.path()), 2);
    }

    #[test]
    fn the_theme_sets_the_drawing_sizes() {
        let docs = campbell().to_svg(&Theme::DOCS).unwrap();
        assert!(docs.contains(r#"width="900" height="560""#));
        assert_ne!(docs, campbell().to_svg(&Theme::REPORT).unwrap());
        // same chart, same theme: the same bytes
        assert_eq!(docs, campbell().to_svg(&Theme::DOCS).unwrap());
    }

    #[test]
    fn log_axis_and_charts_without_drawable_points() {
        let sv = Chart {
            title: "singular values".into(),
            x_label: "index [-]".into(),
            y_label: "singular value [-]".into(),
            log_y: true,
            legend: Legend::UpperRight,
            series: vec![Series {
                name: "σ".into(),
                points: (0..30)
                    .map(|i| (i as f64, 10f64.powf(-0.2 * i as f64)))
                    .collect(),
                style: Style::LineMarkers,
                color: 1,
            }],
        };
        assert!(
            sv.to_svg(&Theme::DOCS)
                .unwrap()
                .contains("singular value [-]")
        );
        let dir = tempfile::tempdir().unwrap();
        let empty = Chart {
            series: vec![],
            ..campbell()
        };
        let e = empty
            .write(&Theme::REPORT, &dir.path().join("empty"))
            .unwrap_err();
        assert!(matches!(e, Error::NoData { .. }), "{e}");
        assert!(e.to_string().contains("no finite points"), "{e}");
        // a log axis with no positive value has nothing to draw either
        let nonpositive = Chart {
            series: vec![Series {
                points: vec![(0.0, 0.0), (1.0, -1.0), (2.0, f64::NAN)],
                ..sv.series[0].clone()
            }],
            ..sv
        };
        assert!(matches!(
            nonpositive.to_png(&Theme::REPORT),
            Err(Error::NoData { .. })
        ));
        assert_eq!(n_files(dir.path()), 0);
    }

    #[test]
    fn thinning_keeps_at_most_the_limit_and_the_first_point() {
        let t: Vec<f64> = (0..5000).map(f64::from).collect();
        let p = thinned(&t, &t, 1000);
        assert_eq!(p.len(), 1000);
        assert_eq!(p[0], (0.0, 0.0));
        assert_eq!(p[1], (5.0, 5.0));
        assert_eq!(thinned(&t[..10], &t[..10], 1000).len(), 10);
        assert_eq!(thinned(&t[..7], &t[..7], 3).len(), 3);
    }
}
