//! Line and scatter charts with vertical error bars, as PNG files: measured values against a
//! reference (xtask's equation-of-state and accuracy figures).
//!
//! ```no_run
//! use pm_render::plot::{Chart, Series, SeriesStyle, line_chart};
//! let measured = Series::new("measured", SeriesStyle::Points, vec![(1.0, 2.1, 0.1), (2.0, 3.9, 0.2)]);
//! let exact = Series::new("p = 2 rho", SeriesStyle::Line, vec![(1.0, 2.0, 0.0), (2.0, 4.0, 0.0)]);
//! line_chart("eos.png".as_ref(), &Chart::new("EOS", "rho", "p"), &[measured, exact]).unwrap();
//! ```

use crate::picture::{PALETTE, Picture, PictureError, draw_error, rgb};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;
use thiserror::Error;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A line through the points (a reference curve); error bars if any are nonzero.
    Line,
    /// Markers with error bars (measurements).
    Points,
    /// Both.
    LinePoints,
}

/// One named series of `(x, y, y error)` points; the error is a half-width (0: no bar).
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// How it is drawn.
    pub style: SeriesStyle,
    /// The points `(x, y, yerr)`.
    pub points: Vec<(f64, f64, f64)>,
}

impl Series {
    /// A series.
    pub fn new(name: &str, style: SeriesStyle, points: Vec<(f64, f64, f64)>) -> Self {
        Self {
            name: name.to_owned(),
            style,
            points,
        }
    }
}

/// Title, axes and size of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// Title above the chart.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Logarithmic horizontal axis.
    pub log_x: bool,
    /// Logarithmic vertical axis.
    pub log_y: bool,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Chart {
    /// A linear chart of 800 x 600 pixels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            log_x: false,
            log_y: false,
            width: 800,
            height: 600,
        }
    }
}

/// A chart that cannot be drawn.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PlotError {
    /// No series has a point.
    #[error("chart {title:?} has no points")]
    NoPoints {
        /// The chart's title.
        title: String,
    },
    /// A point or error is NaN or infinite, or an error is negative.
    #[error("series {series:?}, point {index}: ({x}, {y} +- {yerr}) must be finite with yerr >= 0")]
    BadPoint {
        /// The series.
        series: String,
        /// Index of the point.
        index: usize,
        /// x.
        x: f64,
        /// y.
        y: f64,
        /// Error of y.
        yerr: f64,
    },
    /// A coordinate is not positive on a logarithmic axis.
    #[error(
        "series {series:?}, point {index}: {axis} = {value} cannot be drawn on a logarithmic axis"
    )]
    NotPositive {
        /// The series.
        series: String,
        /// Index of the point.
        index: usize,
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// The coordinate.
        value: f64,
    },
    /// Drawing or writing failed.
    #[error(transparent)]
    Picture(#[from] PictureError),
}

/// Draws the chart and writes it as a PNG of `chart.width` x `chart.height` pixels.
pub fn line_chart(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), PlotError> {
    Ok(chart_picture(chart, series)?.write_png(path)?)
}

/// Draws the chart into a picture.
pub fn chart_picture(chart: &Chart, series: &[Series]) -> Result<Picture, PlotError> {
    check(chart, series)?;
    let x = padded(
        series.iter().flat_map(|s| &s.points).map(|p| p.0),
        chart.log_x,
    );
    // Error bars count in the range, except lower ends at or below 0 on a log axis
    // (those bars are cut at the axis).
    let y = padded(
        series
            .iter()
            .flat_map(|s| &s.points)
            .flat_map(|&(_, y, e)| [y - e, y, y + e])
            .filter(|&v| !chart.log_y || v > 0.0),
        chart.log_y,
    );
    let mut picture = Picture::new(chart.width, chart.height);
    {
        let root = picture.backend().into_drawing_area();
        match (chart.log_x, chart.log_y) {
            (false, false) => draw(&root, chart, series, x, y)?,
            (true, false) => draw(&root, chart, series, x.log_scale(), y)?,
            (false, true) => draw(&root, chart, series, x, y.log_scale())?,
            (true, true) => draw(&root, chart, series, x.log_scale(), y.log_scale())?,
        }
    }
    Ok(picture)
}

fn check(chart: &Chart, series: &[Series]) -> Result<(), PlotError> {
    if series.iter().all(|s| s.points.is_empty()) {
        return Err(PlotError::NoPoints {
            title: chart.title.clone(),
        });
    }
    for s in series {
        for (index, &(x, y, yerr)) in s.points.iter().enumerate() {
            if !(x.is_finite() && y.is_finite() && yerr.is_finite() && yerr >= 0.0) {
                return Err(PlotError::BadPoint {
                    series: s.name.clone(),
                    index,
                    x,
                    y,
                    yerr,
                });
            }
            for (axis, log, value) in [("x", chart.log_x, x), ("y", chart.log_y, y)] {
                if log && value <= 0.0 {
                    return Err(PlotError::NotPositive {
                        series: s.name.clone(),
                        index,
                        axis,
                        value,
                    });
                }
            }
        }
    }
    Ok(())
}

/// The range of the values widened by 5% on each side (of the logarithms on a log axis);
/// a single value gets a range around it.
fn padded(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = if b > a { 0.05 * (b - a) } else { 0.5 };
        10f64.powf(a - pad)..10f64.powf(b + pad)
    } else {
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            0.1 * lo.abs().max(1.0)
        };
        lo - pad..hi + pad
    }
}

/// The label of a grid line. On a log axis spanning a decade or more (grid lines at 1, 2,
/// .., 9 times powers of ten) only 1, 2 and 5 times a power of ten are labelled
/// (`every_line` false).
fn axis_tick(v: f64, every_line: bool) -> String {
    if !every_line {
        let mantissa = v / 10f64.powf(v.log10().floor());
        let labelled = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .any(|m| (mantissa - m).abs() < 1e-6 * m);
        if !labelled {
            return String::new();
        }
    }
    tick(v)
}

/// A tick label: three significant digits, trailing zeros dropped; scientific notation
/// outside `1e-3 <= |v| < 1e5`.
fn tick(v: f64) -> String {
    let magnitude = v.abs();
    if magnitude == 0.0 {
        return "0".to_owned();
    }
    if !(1e-3..1e5).contains(&magnitude) {
        let text = format!("{v:.2e}");
        let (mantissa, exponent) = text.split_once('e').expect("scientific format");
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    let decimals = (2 - magnitude.log10().floor() as i32).max(0) as usize;
    trim_zeros(&format!("{v:.decimals$}")).to_owned()
}

fn trim_zeros(number: &str) -> &str {
    if number.contains('.') {
        number.trim_end_matches('0').trim_end_matches('.')
    } else {
        number
    }
}

fn draw<X, Y>(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    chart: &Chart,
    series: &[Series],
    x: X,
    y: Y,
) -> Result<(), PlotError>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let font = f64::from(chart.height.min(chart.width)) / 30.0;
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 1.4 * font))
        .margin(font as u32)
        .x_label_area_size((3.0 * font) as u32)
        .y_label_area_size((4.5 * font) as u32)
        .build_cartesian_2d(x, y)
        .map_err(draw_error("the axes"))?;
    let (xr, yr) = (ctx.x_range(), ctx.y_range());
    let x_every = !chart.log_x || xr.end < 10.0 * xr.start;
    let y_every = !chart.log_y || yr.end < 10.0 * yr.start;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", font))
        .x_labels(if chart.log_x { 10 } else { 8 })
        .y_labels(if chart.log_y { 10 } else { 8 })
        .x_label_formatter(&|v| axis_tick(*v, x_every))
        .y_label_formatter(&|v| axis_tick(*v, y_every))
        .axis_desc_style(("sans-serif", 1.15 * font))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(draw_error("the axes"))?;
    let y_floor = ctx.y_range().start;
    let marker = (font / 3.0).max(2.0) as i32;
    for (k, s) in series.iter().enumerate() {
        let colour = rgb(PALETTE[k % PALETTE.len()]);
        let line = colour.stroke_width(2);
        let has_line = s.style != SeriesStyle::Points;
        let has_markers = s.style != SeriesStyle::Line;
        let xy = s.points.iter().map(|&(x, y, _)| (x, y));
        let drawn = if has_line {
            ctx.draw_series(LineSeries::new(xy.clone(), line))
                .map_err(draw_error("a series"))?
        } else {
            ctx.draw_series(xy.clone().map(|p| Circle::new(p, marker, colour.filled())))
                .map_err(draw_error("a series"))?
        };
        let hidden = ShapeStyle::from(&TRANSPARENT);
        let legend_line = if has_line { line } else { hidden };
        let legend_marker = if has_markers { colour.filled() } else { hidden };
        drawn.label(&s.name).legend(move |(lx, ly)| {
            EmptyElement::at((lx, ly))
                + PathElement::new([(0, 0), (20, 0)], legend_line)
                + Circle::new((10, 0), marker, legend_marker)
        });
        if has_markers && has_line {
            ctx.draw_series(xy.map(|p| Circle::new(p, marker, colour.filled())))
                .map_err(draw_error("a series"))?;
        }
        let bars = s.points.iter().filter(|p| p.2 > 0.0).map(|&(x, y, e)| {
            let low = if chart.log_y && y - e <= 0.0 {
                y_floor
            } else {
                y - e
            };
            ErrorBar::new_vertical(
                x,
                low,
                y,
                y + e,
                colour.stroke_width(1),
                (2 * marker) as u32,
            )
        });
        ctx.draw_series(bars).map_err(draw_error("error bars"))?;
    }
    ctx.configure_series_labels()
        .label_font(("sans-serif", font))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(draw_error("the legend"))?;
    root.present().map_err(draw_error("the chart"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{axis_tick, tick};

    #[test]
    fn ticks_have_three_significant_digits() {
        let cases = [
            (0.0, "0"),
            (0.000600000001, "6e-4"),
            (0.00123, "0.00123"),
            (0.0123456, "0.0123"),
            (2.5, "2.5"),
            (12.0, "12"),
            (-3.45678, "-3.46"),
            (12345.0, "12345"),
            (1e-4, "1e-4"),
            (2.5e7, "2.5e7"),
        ];
        for (v, text) in cases {
            assert_eq!(tick(v), text, "{v}");
        }
        assert_eq!(axis_tick(0.002, false), "0.002");
        assert_eq!(axis_tick(5e-5, false), "5e-5");
        assert_eq!(axis_tick(0.003, false), "", "unlabelled grid line");
        assert_eq!(axis_tick(0.003, true), "0.003");
    }
}
