//! A figure of stacked panels, the layout of a drawn chart, and the rendering to SVG, PNG and files.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::chart::{Chart, Error, Legend, Theme, figure_paths, register_font};

/// A pixel rectangle `(left, top, right, bottom)` in the image [px].
pub type Rect = (i32, i32, i32, i32);

/// Where a drawn chart put things: for tests and callers that check a
/// figure (the legend does not cover the data, the axis holds the data).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The plotting area (inside the axes) [px].
    pub plot: Rect,
    /// The legend box, when one was drawn [px].
    pub legend: Option<Rect>,
    /// The x-axis range (data units).
    pub x_range: (f64, f64),
    /// The y-axis range (data units).
    pub y_range: (f64, f64),
}

/// Whether two pixel rectangles share a pixel.
pub fn overlaps(a: Rect, b: Rect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Panels stacked top to bottom under one title, each a [`Chart`] with its
/// own axes, scale and legend (e.g. strongly and lightly damped modes, a
/// response and its residual).
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title above the panels.
    pub title: String,
    /// The panels, top first; each panel's `title` is its sub-title.
    pub panels: Vec<Chart>,
}

/// Draw into an SVG document of `size`; the document and what `draw` returns.
pub(crate) fn render_svg<T>(
    title: &str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<T, Error>,
) -> Result<(String, T), Error> {
    register_font();
    let fail = |e: &dyn std::fmt::Debug| Error::Draw {
        title: title.to_string(),
        message: format!("{e:?}"),
    };
    let mut svg = String::new();
    let out = {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let out = draw(&root)?;
        root.present().map_err(|e| fail(&e))?;
        out
    };
    Ok((svg, out))
}

/// Draw into an RGB bitmap of `size` and encode it as a PNG file's bytes.
pub(crate) fn render_png<T>(
    title: &str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<T, Error>,
) -> Result<Vec<u8>, Error> {
    use image::ImageEncoder;
    register_font();
    let fail = |e: &dyn std::fmt::Debug| Error::Draw {
        title: title.to_string(),
        message: format!("{e:?}"),
    };
    let (w, h) = size;
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        draw(&root)?;
        root.present().map_err(|e| fail(&e))?;
    }
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| Error::Encode {
            title: title.to_string(),
            message: e.to_string(),
        })?;
    Ok(png)
}

/// Write `<stem>.png` and `<stem>.svg`, each atomically; both paths.
pub(crate) fn write_both(stem: &Path, png: &[u8], svg: &str) -> Result<[PathBuf; 2], Error> {
    let [png_path, svg_path] = figure_paths(stem);
    rotorsid_capture::write_atomic(&png_path, png)?;
    rotorsid_capture::write_atomic(&svg_path, svg.as_bytes())?;
    Ok([png_path, svg_path])
}

impl Figure {
    /// A chart as a figure: one panel, or two when some colour groups (a
    /// mode's identified and exact series share a colour) stay below
    /// `threshold` in |y| at every point and others do not: the others on
    /// top (`high_title`), those below on a scale of their own
    /// (`low_title`), where a common axis would flatten them to zero.
    pub fn split_by_magnitude(
        chart: Chart,
        threshold: f64,
        high_title: &str,
        low_title: &str,
    ) -> Figure {
        let small = |c: usize| {
            chart
                .series
                .iter()
                .filter(|s| s.color == c)
                .flat_map(|s| s.points.iter())
                .all(|p| p.1.abs() < threshold)
        };
        let (low, high): (Vec<_>, Vec<_>) =
            chart.series.iter().cloned().partition(|s| small(s.color));
        let title = chart.title.clone();
        if low.is_empty() || high.is_empty() {
            let panels = vec![Chart {
                title: String::new(),
                ..chart
            }];
            return Figure { title, panels };
        }
        let panel = |title: &str, series| Chart {
            title: title.to_string(),
            series,
            ..chart.clone()
        };
        Figure {
            title,
            panels: vec![panel(high_title, high), panel(low_title, low)],
        }
    }

    /// The image size: the theme's width; one panel the theme's height,
    /// several panels 60 % of it each plus the title [px].
    pub fn size(&self, theme: &Theme) -> (u32, u32) {
        let (w, h) = theme.size;
        match self.panels.len() {
            0 | 1 => (w, h),
            n => (w, title_height(theme) + n as u32 * (h * 3 / 5)),
        }
    }

    fn check(&self) -> Result<(), Error> {
        if self.panels.is_empty() {
            return Err(Error::NoData {
                title: self.title.clone(),
            });
        }
        self.panels.iter().try_for_each(|p| p.ranges().map(|_| ()))
    }

    /// Title, then each panel in its band; each panel's layout.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        theme: &Theme,
    ) -> Result<Vec<Layout>, Error>
    where
        DB::ErrorType: 'static,
    {
        let area = root
            .titled(&self.title, ("sans-serif", theme.caption_font))
            .map_err(|e| Error::Draw {
                title: self.title.clone(),
                message: format!("{e:?}"),
            })?;
        let bands = area.split_evenly((self.panels.len(), 1));
        let sub_font = theme.caption_font * 3 / 4;
        let (w, _) = area.dim_in_pixel();
        let legend_w = self
            .panels
            .iter()
            .filter(|p| p.legend == Legend::Outside)
            .map(|p| p.legend_width(&area, theme))
            .max()
            .unwrap_or(0)
            .min(w / 2);
        self.panels
            .iter()
            .zip(&bands)
            .map(|(p, band)| {
                let lw = if p.legend == Legend::Outside {
                    legend_w
                } else {
                    0
                };
                p.draw_with_legend_width(band, theme, sub_font, lw)
            })
            .collect()
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self, theme: &Theme) -> Result<String, Error> {
        self.check()?;
        render_svg(&self.title, self.size(theme), |root| self.draw(root, theme)).map(|(s, _)| s)
    }

    /// The figure as the bytes of a PNG file (8-bit RGB).
    pub fn to_png(&self, theme: &Theme) -> Result<Vec<u8>, Error> {
        self.check()?;
        render_png(&self.title, self.size(theme), |root| self.draw(root, theme))
    }

    /// Each panel's layout, top first (the same drawing as [`Figure::to_svg`]).
    pub fn layout(&self, theme: &Theme) -> Result<Vec<Layout>, Error> {
        self.check()?;
        render_svg(&self.title, self.size(theme), |root| self.draw(root, theme)).map(|(_, l)| l)
    }

    /// Write `<stem>.png` and `<stem>.svg` (see [`Chart::write`]).
    pub fn write(&self, theme: &Theme, stem: &Path) -> Result<[PathBuf; 2], Error> {
        write_both(stem, &self.to_png(theme)?, &self.to_svg(theme)?)
    }
}

/// Height of a figure's title band [px] (the caption font and a margin).
fn title_height(theme: &Theme) -> u32 {
    theme.caption_font + 2 * theme.margin
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Series, Style};

    #[test]
    fn figure_panels_have_their_own_scales() {
        // damping [%]: a strongly damped mode and a lag mode at 0.01-0.8 %
        let winds = [7.0, 10.0, 13.0, 16.0, 19.0];
        let line = |v: &[f64], c: usize| Series {
            name: format!("mode {c}"),
            points: winds.iter().copied().zip(v.iter().copied()).collect(),
            style: Style::Markers,
            color: c,
        };
        let top = Chart {
            title: "strongly damped".into(),
            x_label: "wind speed [m/s]".into(),
            y_label: "damping ratio [%]".into(),
            log_y: false,
            series: vec![line(&[30.0, 40.0, 50.0, 52.0, 55.0], 0)],
            legend: Legend::Outside,
        };
        let lag = [0.01, 0.1, 0.3, 0.6, 0.8];
        let bottom = Chart {
            series: vec![line(&lag, 1)],
            ..top.clone()
        };
        let fig = Figure {
            title: "Damping ratios".into(),
            panels: vec![top, bottom],
        };
        let layouts = fig.layout(&Theme::REPORT).unwrap();
        assert_eq!(layouts.len(), 2);
        let (lo, hi) = layouts[1].y_range;
        // the lag panel holds its data with a margin and no more than 5 %
        // of its height on each side
        let span = 0.8 - 0.01;
        assert!(lo < 0.01 && hi > 0.8, "{lo} {hi}");
        assert!(
            0.01 - lo <= 0.051 * span && hi - 0.8 <= 0.051 * span,
            "{lo} {hi}"
        );
        // panels stacked: the second plot below the first, no overlap, and
        // their x axes aligned (one legend width for both)
        assert!(layouts[1].plot.1 >= layouts[0].plot.3, "{layouts:?}");
        assert_eq!(layouts[0].plot.0, layouts[1].plot.0);
        assert_eq!(layouts[0].plot.2, layouts[1].plot.2);
        for l in &layouts {
            assert!(!overlaps(l.legend.unwrap(), l.plot));
        }
        let png = fig.to_png(&Theme::REPORT).unwrap();
        let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
        assert_eq!((be(16), be(20)), fig.size(&Theme::REPORT));
        assert!(fig.size(&Theme::REPORT).1 > Theme::REPORT.size.1);
        // the same split from one chart: by the magnitude of each colour group
        let one = Chart {
            series: fig.panels.iter().flat_map(|p| p.series.clone()).collect(),
            ..fig.panels[0].clone()
        };
        let split = Figure::split_by_magnitude(one.clone(), 2.0, "strong", "light");
        assert_eq!(split.panels.len(), 2);
        assert_eq!(
            split.panels[1].series[0].points,
            fig.panels[1].series[0].points
        );
        assert_eq!(split.panels[1].title, "light");
        // all below (or all above) the threshold: one panel
        assert_eq!(
            Figure::split_by_magnitude(one, 100.0, "", "").panels.len(),
            1
        );
    }
}
