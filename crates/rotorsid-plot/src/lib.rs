//! `rotorsid-plot`: engineering charts, the one chart engine of rotorsid.
//!
//! # The one concept
//! A [`Chart`] is a title, two axis labels carrying units, an optional
//! logarithmic y axis, a legend corner and named [`Series`] of (x, y)
//! points, each drawn in a [`Style`] and a palette colour (the
//! colour-blind-safe palette of Okabe & Ito 2008, [`PALETTE`]). A [`Theme`]
//! holds every drawing size (image, fonts, margins, line widths, markers):
//! [`Theme::REPORT`] for the figures of `rotorsid analyze`, [`Theme::DOCS`]
//! for the smaller SVG figures of `docs/validation.md` (`cargo xtask
//! validate`). The same chart in the same theme gives the same bytes.
//!
//! # Main functions
//! - [`Chart::to_svg`]: the SVG document as a string.
//! - [`Chart::to_png`]: the PNG file's bytes (RGB, drawn in memory, encoded
//!   as plotters would save it).
//! - [`Chart::write`]: `<stem>.png` and `<stem>.svg`, each written atomically
//!   by `rotorsid_capture::write_atomic` (the project's one writer).
//! - [`Figure`]: panels stacked under one title, each a chart with its own
//!   scale and legend ([`Figure::split_by_magnitude`]: lightly damped modes
//!   on a panel of their own); [`Chart::layout`] / [`Figure::layout`] say
//!   where the plot and legend went ([`Layout`]), for checks.
//! - [`Legend::Outside`]: the legend in a column right of the plot, never
//!   over the data. Dashed series are dashed in the legend too; tick labels
//!   switch to scientific notation below 0.01 and from 1e5 on; an x axis of
//!   whole numbers only (indices) is labelled with whole numbers only.
//! - The charts of a study from plain numbers, one builder each for
//!   `rotorsid analyze` and `cargo xtask validate`:
//!   [`singular_values_chart`] (Fig. 3), [`Response`] (a record against a
//!   model's response: Figs. 4, 5, 14–15), [`mode_shape_chart`] with
//!   [`Deflection`] (Figs. 6–7).
//! - [`Campbell::figure`]: the Campbell diagram (tracked modes' frequencies
//!   with the `nP` lines of the rotation frequency, and their damping;
//!   flagged tracking as hollow markers).
//! - [`thinned`]: at most n evenly strided points of a long time series (for
//!   drawing only).
//!
//! Data that cannot be drawn is an [`Error`], never a blank figure: a chart
//! with no finite point (on a log axis, no positive one) is refused.
//!
//! # Example
//! ```
//! use rotorsid_plot::{Chart, Legend, Series, Style, Theme};
//!
//! let winds = [7.0, 10.0, 13.0];
//! let chart = Chart {
//!     title: "Campbell diagram".into(),
//!     x_label: "wind speed [m/s]".into(),
//!     y_label: "frequency [Hz]".into(),
//!     log_y: false,
//!     legend: Legend::MiddleRight,
//!     series: vec![Series {
//!         name: "1st flap".into(),
//!         points: winds.iter().map(|&w| (w, 0.98 + 0.001 * w)).collect(),
//!         style: Style::Markers,
//!         color: 0,
//!     }],
//! };
//! let svg = chart.to_svg(&Theme::DOCS).unwrap();
//! assert!(svg.starts_with("<svg") && svg.contains("wind speed [m/s]"));
//! let png = chart.to_png(&Theme::REPORT).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```
//!
//! # External crates
//! - `plotters` (bitmap and SVG backends): the drawing; `dejavu`: the font
//!   its text layout needs (no system font is looked up).
//! - `image` (PNG only; the version plotters itself uses): encodes the drawn
//!   bitmap in memory, so the file goes through the atomic writer instead of
//!   plotters' own non-atomic save.
//! - `thiserror`: the typed [`Error`].

mod campbell;
mod chart;
mod charts;
mod figure;

pub use campbell::{Campbell, CampbellPoint, CampbellTrack, LIGHT_DAMPING_PERCENT};

pub use chart::{Chart, Error, Legend, PALETTE, Series, Style, Theme, thinned};
pub use charts::{Deflection, Response, mode_shape_chart, singular_values_chart};
pub use figure::{Figure, Layout, Rect, overlaps};
