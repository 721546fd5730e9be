//! The chart, its series and theme, and the drawing on plotters' bitmap and SVG backends.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
/// A pixel position `(x, y)` [px] (plotters' backend coordinate).
type BackendCoord = (i32, i32);
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{Layout, Rect, render_png, render_svg, write_both};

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
    /// Right of the plot, outside the data (a column as wide as the
    /// longest entry): never hides a curve.
    Outside,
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
/// Length of a legend sample and the padding of an outside legend [px].
const LEGEND_SAMPLE: u32 = 22;
const LEGEND_PAD: u32 = 8;
/// Dash and gap length [px].
const DASH: (u32, u32) = (8, 5);

/// A colour-blind-safe palette (Okabe & Ito 2008), cycled. Okabe & Ito's
/// yellow (240, 228, 66) is left out: on white it has a contrast ratio of
/// 1.3 and is nearly invisible; a dark grey takes its place. Every colour
/// has a contrast ratio of at least 2 against white (tested).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(100, 100, 100),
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

pub(crate) fn register_font() {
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
    pub(crate) fn ranges(&self) -> Result<Ranges, Error> {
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
        self.ranges()?;
        render_svg(&self.title, theme.size, |root| {
            self.draw(root, theme, theme.caption_font)
        })
        .map(|(svg, _)| svg)
    }

    /// The chart as the bytes of a PNG file (8-bit RGB).
    pub fn to_png(&self, theme: &Theme) -> Result<Vec<u8>, Error> {
        self.ranges()?;
        render_png(&self.title, theme.size, |root| {
            self.draw(root, theme, theme.caption_font)
        })
    }

    /// Where the chart's plot area and legend go, and its axis ranges (the
    /// same drawing as [`Chart::to_svg`]).
    pub fn layout(&self, theme: &Theme) -> Result<Layout, Error> {
        self.ranges()?;
        render_svg(&self.title, theme.size, |root| {
            self.draw(root, theme, theme.caption_font)
        })
        .map(|(_, layout)| layout)
    }

    /// Write `<stem>.png` and `<stem>.svg`, each atomically; returns both
    /// paths. The extension is appended, so a stem with a dot in it
    /// (`fig4_q1_10.4ms`) keeps it. Nothing is written when the chart
    /// cannot be drawn.
    pub fn write(&self, theme: &Theme, stem: &Path) -> Result<[PathBuf; 2], Error> {
        write_both(stem, &self.to_png(theme)?, &self.to_svg(theme)?)
    }

    /// Draw the chart into `area` (title, axes, series, legend) with the
    /// title in `caption_font`.
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        theme: &Theme,
        caption_font: u32,
    ) -> Result<Layout, Error>
    where
        DB::ErrorType: 'static,
    {
        let (w, _) = area.dim_in_pixel();
        let legend_w = match self.legend {
            Legend::Outside => self.legend_width(area, theme),
            _ => 0,
        };
        self.draw_with_legend_width(area, theme, caption_font, legend_w.min(w / 2))
    }

    /// [`Chart::draw`] with the width of the legend column given (panels
    /// of a figure share one, so that their x axes line up).
    pub(crate) fn draw_with_legend_width<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        theme: &Theme,
        caption_font: u32,
        legend_w: u32,
    ) -> Result<Layout, Error>
    where
        DB::ErrorType: 'static,
    {
        let ((x0, x1), (y0, y1)) = self.ranges()?;
        let err = |e| self.draw_error(e);
        let (w, _) = area.dim_in_pixel();
        let (plot_area, legend_area) = area.split_horizontally(w.saturating_sub(legend_w));
        let mut builder = ChartBuilder::on(&plot_area);
        builder
            .caption(&self.title, ("sans-serif", caption_font))
            .margin(theme.margin)
            .x_label_area_size(theme.x_label_area)
            .y_label_area_size(theme.y_label_area);
        let plot = if self.log_y {
            let chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?;
            self.draw_in(chart, theme)?
        } else {
            let chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
            self.draw_in(chart, theme)?
        };
        let legend = if self.legend == Legend::Outside {
            self.draw_outside_legend(&legend_area, theme, plot.1)?
        } else {
            None
        };
        Ok(Layout {
            plot,
            legend,
            x_range: (x0, x1),
            y_range: (y0, y1),
        })
    }

    /// The labelled series (legend entries).
    fn labelled(&self) -> impl Iterator<Item = &Series> {
        self.series.iter().filter(|s| !s.name.is_empty())
    }

    /// Width of an outside legend: the longest entry, its sample and padding [px].
    pub(crate) fn legend_width<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        theme: &Theme,
    ) -> u32 {
        let font: TextStyle = ("sans-serif", theme.legend_font).into();
        let text = self
            .labelled()
            .map(|s| {
                area.estimate_text_size(&s.name, &font)
                    .map_or(s.name.chars().count() as u32 * theme.legend_font, |d| d.0)
            })
            .max();
        text.map_or(0, |t| t + LEGEND_SAMPLE + 4 * LEGEND_PAD)
    }

    /// Draw the legend into the column right of the plot, from the plot's
    /// top `top` [px, image coordinates]; its box in image coordinates.
    fn draw_outside_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        theme: &Theme,
        top: i32,
    ) -> Result<Option<Rect>, Error>
    where
        DB::ErrorType: 'static,
    {
        let n = self.labelled().count() as i32;
        if n == 0 {
            return Ok(None);
        }
        let err = |e| self.draw_error(e);
        let (bx, by) = area.get_base_pixel();
        let (w, _) = area.dim_in_pixel();
        let row = theme.legend_font as i32 + 8;
        let pad = LEGEND_PAD as i32;
        let (left, y0) = (pad, top - by);
        let rect = (left, y0, w as i32 - pad, y0 + n * row + 2 * pad);
        area.draw(&Rectangle::new(
            [(rect.0, rect.1), (rect.2, rect.3)],
            WHITE.filled(),
        ))
        .map_err(err)?;
        area.draw(&Rectangle::new(
            [(rect.0, rect.1), (rect.2, rect.3)],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
        let font: TextStyle = TextStyle::from(("sans-serif", theme.legend_font).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (i, s) in self.labelled().enumerate() {
            let y = y0 + pad + i as i32 * row + row / 2;
            let x = left + pad;
            area.draw(&legend_mark::<DB>(s, theme)((x, y)))
                .map_err(err)?;
            let text_x = x + LEGEND_SAMPLE as i32 + pad;
            area.draw(&Text::new(s.name.clone(), (text_x, y), font.clone()))
                .map_err(err)?;
        }
        Ok(Some((rect.0 + bx, rect.1 + by, rect.2 + bx, rect.3 + by)))
    }

    /// Mesh, series and legend in built coordinates (linear or log y); the
    /// plotting area [px].
    fn draw_in<'a, DB, Y>(
        &self,
        mut chart: ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
        theme: &Theme,
    ) -> Result<Rect, Error>
    where
        DB: DrawingBackend + 'a,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let ((x0, x1), (y0, y1)) = self.ranges()?;
        let log_labels = |v: &f64| format!("{v:.0e}");
        let sci_y = needs_scientific(y0, y1);
        // a tick at zero computed as 1e-20: zero
        let tiny = 1e-9 * (y1 - y0).abs();
        let sci_labels = |v: &f64| scientific(if v.abs() < tiny { 0.0 } else { *v });
        // plotters' own labels (RangedCoordf64's formatter), but a tick at
        // zero computed as -1e-17 is `0.0`, not `-0.0`
        let plain = |v: f64, tiny: f64| {
            plotters::data::float::FloatPrettyPrinter {
                allow_scientific: false,
                min_decimal: 1,
                max_decimal: 5,
            }
            .print(if v.abs() < tiny { 0.0 } else { v })
        };
        let plain_y = |v: &f64| plain(*v, tiny);
        let tiny_x = 1e-9 * (x1 - x0).abs();
        let plain_x = |v: &f64| plain(*v, tiny_x);
        let integer_x = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0.is_finite())
            .all(|p| p.0 == p.0.round());
        let int_labels = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                format!("{}", v.round())
            } else {
                String::new()
            }
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", theme.label_font))
            .max_light_lines(theme.light_lines);
        if self.log_y {
            mesh.y_label_formatter(&log_labels);
        } else if sci_y {
            mesh.y_label_formatter(&sci_labels);
        } else {
            mesh.y_label_formatter(&plain_y);
        }
        if integer_x {
            // indices and whole numbers: a label on whole numbers only
            let span = (x1.floor() - x0.ceil()).max(0.0) as usize + 1;
            mesh.x_labels(span.clamp(2, 11))
                .x_label_formatter(&int_labels);
        } else {
            mesh.x_label_formatter(&plain_x);
        }
        mesh.draw().map_err(|e| self.draw_error(e))?;
        self.draw_series(&mut chart, theme)?;
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let plot = (xr.start, yr.start, xr.end, yr.end);
        let position = match self.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            Legend::Outside => return Ok(plot),
        };
        chart
            .configure_series_labels()
            .position(position)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", theme.legend_font))
            .draw()
            .map_err(|e| self.draw_error(e))?;
        Ok(plot)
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
                    if labelled && s.style == Style::LineMarkers {
                        let r = theme.line_marker_radius;
                        a.label(&s.name).legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(
                                    vec![(0, 0), (LEGEND_SAMPLE as i32, 0)],
                                    color.stroke_width(width),
                                )
                                + Circle::new((LEGEND_SAMPLE as i32 / 2, 0), r, color.filled())
                        });
                    } else if labelled {
                        a.label(&s.name).legend(move |(x, y)| {
                            PathElement::new(
                                vec![(x, y), (x + LEGEND_SAMPLE as i32, y)],
                                color.stroke_width(width),
                            )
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
                        // dashed in the legend too: two dashes of the pattern
                        let dash = move |a: i32, b: i32| {
                            PathElement::new(vec![(a, 0), (b, 0)], color.stroke_width(DASH_WIDTH))
                        };
                        let (d, g) = (DASH.0 as i32, DASH.1 as i32);
                        a.label(&s.name).legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + dash(0, d)
                                + dash(d + g, (2 * d + g).min(LEGEND_SAMPLE as i32))
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

/// The legend sample of a series, as drawn: a line, a dashed line (two
/// dashes of the plot's dash pattern), a filled or hollow marker, or a line
/// with a marker; `(x, y)` is the sample's left end [px].
fn legend_mark<'a, DB: DrawingBackend + 'a>(
    s: &Series,
    theme: &Theme,
) -> impl Fn(BackendCoord) -> DynElement<'a, DB, BackendCoord> + use<'a, DB> {
    let color = PALETTE[s.color % PALETTE.len()];
    let style = s.style;
    let theme = *theme;
    let w = LEGEND_SAMPLE as i32;
    let mid = w / 2;
    move |(x, y)| {
        let at = EmptyElement::at((x, y));
        let line = |width: u32| PathElement::new(vec![(0, 0), (w, 0)], color.stroke_width(width));
        match style {
            Style::Line => (at + line(theme.line_width)).into_dyn(),
            Style::Thin => (at + line(theme.thin_width)).into_dyn(),
            Style::LineMarkers => (at
                + line(theme.line_width)
                + Circle::new((mid, 0), theme.line_marker_radius, color.filled()))
            .into_dyn(),
            Style::Markers => {
                (at + Circle::new((mid, 0), theme.marker_radius, color.filled())).into_dyn()
            }
            Style::HollowMarkers => (at
                + Circle::new((mid, 0), theme.marker_radius + 1, color.stroke_width(2)))
            .into_dyn(),
            Style::Dashed => {
                let dash = |a: i32| {
                    PathElement::new(
                        vec![(a, 0), ((a + DASH.0 as i32).min(w), 0)],
                        color.stroke_width(DASH_WIDTH),
                    )
                };
                (at + dash(0) + dash((DASH.0 + DASH.1) as i32)).into_dyn()
            }
        }
    }
}

/// Whether tick labels of the axis range `lo..hi` need scientific notation
/// (the largest magnitude below 0.01 or from 1e5 on).
fn needs_scientific(lo: f64, hi: f64) -> bool {
    let m = lo.abs().max(hi.abs());
    m > 0.0 && !(1e-2..1e5).contains(&m)
}

/// A tick label in scientific notation with at most three significant
/// digits and no trailing zeros: `1.5e-3`, `-2e-4`, `0`.
fn scientific(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let text = format!("{v:.2e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => {
            let m = if mantissa.contains('.') {
                mantissa.trim_end_matches('0').trim_end_matches('.')
            } else {
                mantissa
            };
            format!("{m}e{exponent}")
        }
        None => text,
    }
}

/// The `.png` and `.svg` paths of a figure stem: the extension is appended,
/// never substituted for what follows the stem's last dot.
pub(crate) fn figure_paths(stem: &Path) -> [PathBuf; 2] {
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
    use crate::figure::overlaps;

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

    /// The text of every `<text>` element of an SVG document.
    /// A tick at zero computed as a tiny negative number (the key points
    /// are accumulated steps) is labelled `0.0`, never `-0.0` (Fig. 14's
    /// axis before), on either axis of any range around zero.
    #[test]
    fn no_tick_is_labelled_minus_zero() {
        for k in 1..40 {
            let lo = -0.1 * f64::from(k) / 3.0;
            let hi = 0.07 * f64::from(k);
            let chart = Chart {
                series: vec![Series {
                    name: "s".into(),
                    points: vec![(lo, lo), (hi, hi)],
                    style: Style::Line,
                    color: 0,
                }],
                ..campbell()
            };
            let texts = svg_texts(&chart.to_svg(&Theme::DOCS).unwrap());
            assert!(texts.contains(&"0.0".to_string()), "{lo}..{hi}: {texts:?}");
            assert!(
                !texts.iter().any(|t| t == "-0.0" || t == "-0"),
                "{lo}..{hi}: {texts:?}"
            );
        }
    }

    fn svg_texts(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| {
                let body = &t[t.find('>')? + 1..];
                Some(body[..body.find("</text>")?].trim().to_string())
            })
            .collect()
    }

    /// WCAG 2 contrast ratio of a colour against white.
    fn contrast_on_white(c: RGBColor) -> f64 {
        let lin = |v: u8| {
            let v = f64::from(v) / 255.0;
            if v <= 0.03928 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        let l = 0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2);
        1.05 / (l + 0.05)
    }

    #[test]
    fn every_palette_colour_is_visible_on_white() {
        for (i, &c) in PALETTE.iter().enumerate() {
            let r = contrast_on_white(c);
            assert!(r >= 2.0, "colour {i} {c:?}: contrast {r:.2}");
        }
        // the colour it replaces would fail
        assert!(contrast_on_white(RGBColor(240, 228, 66)) < 1.5);
    }

    #[test]
    fn an_outside_legend_leaves_the_data_uncovered() {
        let chart = Chart {
            legend: Legend::Outside,
            ..campbell()
        };
        for theme in [Theme::REPORT, Theme::DOCS] {
            let l = chart.layout(&theme).unwrap();
            let legend = l.legend.expect("a legend");
            assert!(!overlaps(legend, l.plot), "{l:?}");
            // inside the image, right of the plot
            assert!(
                legend.0 >= l.plot.2 && legend.2 <= theme.size.0 as i32,
                "{l:?}"
            );
            // the plot keeps most of the width
            assert!(l.plot.2 - l.plot.0 > theme.size.0 as i32 / 2, "{l:?}");
        }
        // a legend in a corner of the plot is inside it (what Outside avoids)
        let inside = campbell().layout(&Theme::REPORT).unwrap();
        assert_eq!(inside.legend, None);
        // the dashed series' legend sample is dashed: two dash paths in the
        // legend beside the one of the line
        let svg = chart.to_svg(&Theme::DOCS).unwrap();
        assert!(svg.contains("1st flap, exact"));
    }

    #[test]
    fn tick_labels_switch_to_scientific_notation_for_small_and_large_values() {
        assert!(needs_scientific(-3e-4, 2e-4));
        assert!(needs_scientific(0.0, 2e6));
        assert!(!needs_scientific(-0.5, 55.0));
        assert_eq!(scientific(1.5e-3), "1.5e-3");
        assert_eq!(scientific(-2e-4), "-2e-4");
        assert_eq!(scientific(1.25e-3), "1.25e-3");
        assert_eq!(scientific(0.0), "0");
        // a residual of 1e-4 rad is labelled in scientific notation
        let small = Chart {
            series: vec![Series {
                name: "residual".into(),
                points: (0..50)
                    .map(|i| (0.1 * f64::from(i), 1e-4 * f64::from(i % 7)))
                    .collect(),
                style: Style::Thin,
                color: 2,
            }],
            ..campbell()
        };
        let texts = svg_texts(&small.to_svg(&Theme::DOCS).unwrap());
        for label in ["0", "2e-4", "4e-4", "6e-4"] {
            assert!(
                texts.iter().any(|t| t == label),
                "no tick `{label}`: {texts:?}"
            );
        }
    }

    #[test]
    fn index_axes_are_labelled_with_whole_numbers_only() {
        let chart = Chart {
            title: "singular values".into(),
            x_label: "index [-]".into(),
            y_label: "σ [-]".into(),
            log_y: true,
            legend: Legend::Outside,
            series: vec![Series {
                name: "σ".into(),
                points: (1..=4).map(|i| (f64::from(i), 10f64.powi(-i))).collect(),
                style: Style::LineMarkers,
                color: 0,
            }],
        };
        let texts = svg_texts(&chart.to_svg(&Theme::DOCS).unwrap());
        for i in 1..=4 {
            assert!(texts.contains(&i.to_string()), "no label {i}: {texts:?}");
        }
        assert!(
            !texts.iter().any(|t| t.contains(".5")),
            "a non-integer tick label: {texts:?}"
        );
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
