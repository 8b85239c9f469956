//! Line charts as inline SVG (the `plotters` crate's SVG backend: pure Rust, no fonts read,
//! no files, no network).
//!
//! A chart is described as data ([`LineChart`]: lines, dashed lines, lines through dots,
//! single marked points; a linear or a logarithmic x axis) and drawn by [`svg`]; the SVG it
//! returns carries the chart's title as its accessible `<title>` element, so a page can be
//! checked for its plots by title.

use crate::text::{fixed_point, xml_escape, NumberStyle};
use crate::{Error, Result};
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Colours of successive series (colour-blind-safe, after Okabe & Ito).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// Default size of a chart in pixels (width, height).
pub const CHART_SIZE: (u32, u32) = (560, 340);

/// Radius (pixels) of the dots of [`Style::LineAndDots`].
const DOT_RADIUS: i32 = 3;

/// Radius (pixels) of a [`Style::Marker`] point.
pub const MARKER_RADIUS: i32 = 7;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid line (the first arm of a comparison).
    Solid,
    /// A dashed line (the second arm of a comparison, a reference level).
    Dashed,
    /// A solid line with a dot on every point (a curve of a few computed points).
    LineAndDots,
    /// A large filled circle with a black rim on every point, no line (a point singled out,
    /// e.g. the chosen design on a trade-off curve).
    Marker,
}

/// One line of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points in drawing order; non-finite points (and, on a logarithmic x axis, points
    /// with x ≤ 0) are left out.
    pub points: Vec<(f64, f64)>,
    /// Index into the palette (taken modulo its length).
    pub color: usize,
    /// How it is drawn.
    pub style: Style,
}

/// A line chart: title, axis labels and its series.
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    /// Caption above the plot and the SVG's `<title>`.
    pub title: String,
    /// Label of the horizontal axis (with its unit).
    pub x_label: String,
    /// Label of the vertical axis (with its unit).
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// A logarithmic x axis (for values spanning decades); linear when false.
    pub log_x: bool,
}

/// A number for an axis tick: the page's fixed-point form ([`NumberStyle::PAGE`]), outside
/// its range a short exponent form with 3 significant digits (ticks are narrow).
fn tick(x: f64) -> String {
    fixed_point(x, NumberStyle::PAGE).unwrap_or_else(|| format!("{x:.2e}"))
}

/// The range [lo, hi] of the finite values, widened so that a flat line sits in a band of
/// ±0.1 % of its size (or ±1e-12) instead of magnifying rounding noise.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let scale = lo.abs().max(hi.abs());
    let span = (hi - lo).max(2e-3 * scale).max(2e-12);
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span * 1.08;
    (mid - half, mid + half)
}

/// The range of the positive finite values for a logarithmic axis, widened by 25 % of their
/// span in decades at both ends (at least a factor 1.5): a point never sits on the frame.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return (0.1, 1.0);
    }
    let pad = ((hi / lo).log10() * 0.25).max(1.5f64.log10());
    (lo / 10f64.powf(pad), hi * 10f64.powf(pad))
}

/// Draw `chart` as a standalone `<svg>` element of `size` pixels.
///
/// # Errors
/// [`Error::Output`] naming the chart when the drawing fails (it does not for finite data).
///
/// ```
/// use denoc::report::plots::{svg, LineChart, Series, Style, CHART_SIZE};
/// let chart = LineChart {
///     title: "A sine".into(),
///     x_label: "t (s)".into(),
///     y_label: "y".into(),
///     series: vec![Series {
///         label: "sin t".into(),
///         points: (0..50).map(|k| (k as f64 * 0.1, (k as f64 * 0.1).sin())).collect(),
///         color: 0,
///         style: Style::Solid,
///     }],
///     log_x: false,
/// };
/// let text = svg(&chart, CHART_SIZE).unwrap();
/// assert!(text.starts_with("<svg") && text.contains("<title>A sine</title>"));
/// ```
pub fn svg(chart: &LineChart, size: (u32, u32)) -> Result<String> {
    let mut out = String::new();
    let failed = |reason: String| Error::Output { what: format!("the chart '{}'", chart.title), reason };
    draw(chart, size, &mut out).map_err(|e| failed(e.to_string()))?;
    // the accessible title right after the opening tag
    let body = out.trim_start();
    let body = body.strip_prefix("<?xml version=\"1.0\" encoding=\"UTF-8\"?>").unwrap_or(body).trim_start();
    let close = body.find('>').ok_or_else(|| failed("no SVG was drawn".into()))?;
    let (open, rest) = body.split_at(close);
    Ok(format!("{open} role=\"img\"><title>{}</title>{}", xml_escape(&chart.title), &rest[1..]))
}

/// The plotters part of [`svg`].
fn draw(chart: &LineChart, size: (u32, u32), out: &mut String) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let xs = || chart.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (y0, y1) = padded_range(chart.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let root = SVGBackend::with_string(out, size).into_drawing_area();
    root.fill(&WHITE)?;
    let mut builder = ChartBuilder::on(&root);
    builder.caption(&chart.title, ("sans-serif", 16)).margin(8).x_label_area_size(38).y_label_area_size(64);
    if chart.log_x {
        let (x0, x1) = log_range(xs());
        let unit = |x: f64| (x / x0).log10() / (x1 / x0).log10();
        let corner = legend_corner(chart, size, &|x, y| (unit(x), (y - y0) / (y1 - y0)));
        draw_on(builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?, chart, 0.0, y1 - y0, corner)?;
    } else {
        let (x0, x1) = padded_range(xs());
        let corner = legend_corner(chart, size, &|x, y| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0)));
        draw_on(builder.build_cartesian_2d(x0..x1, y0..y1)?, chart, x1 - x0, y1 - y0, corner)?;
    }
    root.present()?;
    Ok(())
}

/// The corner of the plot for the legend: the one of upper right, upper left, lower left and
/// lower right (preferred in that order) whose legend box — its size estimated from the
/// labelled series and their longest label, as a fraction of a plot area of `size` pixels —
/// the series cross least (each segment sampled at 16 points); `unit` maps a point to
/// [0, 1]² of the plot area.
fn legend_corner(chart: &LineChart, size: (u32, u32), unit: &dyn Fn(f64, f64) -> (f64, f64)) -> SeriesLabelPosition {
    const SAMPLES: usize = 16;
    let labelled: Vec<&Series> = chart.series.iter().filter(|s| !s.label.is_empty()).collect();
    let (width, height) = ((size.0 as f64 - 88.0).max(1.0), (size.1 as f64 - 84.0).max(1.0));
    let longest = labelled.iter().map(|s| s.label.chars().count()).max().unwrap_or(0) as f64;
    let (w, h) = (((longest * 6.5 + 44.0) / width).min(0.9), ((labelled.len() as f64 * 17.0 + 12.0) / height).min(0.9));
    let mut points = Vec::new();
    for s in &chart.series {
        let shown: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!chart.log_x || *x > 0.0))
            .map(|(x, y)| unit(*x, *y))
            .collect();
        points.extend(shown.first().copied());
        for pair in shown.windows(2) {
            let ((u0, v0), (u1, v1)) = (pair[0], pair[1]);
            points.extend((1..=SAMPLES).map(|k| {
                let f = k as f64 / SAMPLES as f64;
                (u0 + f * (u1 - u0), v0 + f * (v1 - v0))
            }));
        }
    }
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerLeft, false, false),
        (SeriesLabelPosition::LowerRight, true, false),
    ];
    let inside = |(u, v): (f64, f64), right: bool, upper: bool| {
        (if right { u > 1.0 - w } else { u < w }) && (if upper { v > 1.0 - h } else { v < h })
    };
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (position, right, upper) in corners {
        let n = points.iter().filter(|p| inside(**p, right, upper)).count();
        if n < best.0 {
            best = (n, position);
        }
    }
    best.1
}

/// The axes, series and legend (at `corner`) of [`draw`] on a linear or logarithmic x axis;
/// `x_span` and `y_span` are the axes' extents (a tick within 1e-9 of them from 0 is written
/// 0; no snapping for a span of 0).
fn draw_on<'a, X>(
    mut plot: ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, RangedCoordf64>>,
    chart: &LineChart,
    x_span: f64,
    y_span: f64,
    corner: SeriesLabelPosition,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    // a tick within rounding of zero is zero (not -2.02e-28 on a symmetric axis)
    let snap = |v: f64, span: f64| if v.abs() < 1e-9 * span { 0.0 } else { v };
    plot.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .x_label_formatter(&|x| tick(snap(*x, x_span)))
        .y_label_formatter(&|y| tick(snap(*y, y_span)))
        .x_labels(6)
        .y_labels(6)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for s in &chart.series {
        let color = PALETTE[s.color % PALETTE.len()];
        let line = color.stroke_width(2);
        let points: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!chart.log_x || *x > 0.0))
            .collect();
        let label = s.label.as_str();
        match s.style {
            Style::Solid => {
                let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 18, y)], line);
                let drawn = plot.draw_series(LineSeries::new(points, line))?;
                if !label.is_empty() {
                    drawn.label(label).legend(legend);
                }
            }
            Style::Dashed => {
                // legend mark: two dashes
                let legend = move |(x, y): (i32, i32)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (7, 0)], line)
                        + PathElement::new(vec![(11, 0), (18, 0)], line)
                };
                let drawn = plot.draw_series(DashedLineSeries::new(points, 6, 4, line))?;
                if !label.is_empty() {
                    drawn.label(label).legend(legend);
                }
            }
            Style::LineAndDots => {
                plot.draw_series(LineSeries::new(points.clone(), line))?;
                let legend = move |(x, y): (i32, i32)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (18, 0)], line)
                        + Circle::new((9, 0), DOT_RADIUS, color.filled())
                };
                let drawn = plot.draw_series(points.into_iter().map(|p| Circle::new(p, DOT_RADIUS, color.filled())))?;
                if !label.is_empty() {
                    drawn.label(label).legend(legend);
                }
            }
            Style::Marker => {
                let rim = BLACK.stroke_width(2);
                let marker = move |p| {
                    EmptyElement::at(p)
                        + Circle::new((0, 0), MARKER_RADIUS, color.filled())
                        + Circle::new((0, 0), MARKER_RADIUS, rim)
                };
                let legend = move |(x, y): (i32, i32)| {
                    EmptyElement::at((x + 9, y)) + Circle::new((0, 0), 5, color.filled()) + Circle::new((0, 0), 5, rim)
                };
                let drawn = plot.draw_series(points.into_iter().map(marker))?;
                if !label.is_empty() {
                    drawn.label(label).legend(legend);
                }
            }
        }
    }
    if chart.series.iter().any(|s| !s.label.is_empty()) {
        plot.configure_series_labels()
            .position(corner)
            .background_style(WHITE.mix(0.8))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(points: Vec<(f64, f64)>, dashed: bool) -> LineChart {
        LineChart {
            title: "x < y & \"z\"".into(),
            x_label: "q (rad)".into(),
            y_label: "i (kg·m²)".into(),
            series: vec![Series {
                label: "first".into(),
                points,
                color: 1,
                style: if dashed { Style::Dashed } else { Style::Solid },
            }],
            log_x: false,
        }
    }

    #[test]
    fn ticks_keep_four_significant_digits() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(0.015432), "0.01543");
        assert_eq!(tick(-1.23456), "-1.235");
        assert_eq!(tick(12345.0), "12345");
        assert_eq!(tick(2.5e-7), "2.50e-7");
    }

    #[test]
    fn flat_lines_get_a_band_instead_of_noise() {
        let (lo, hi) = padded_range([0.5, 0.5 + 1e-17].into_iter());
        assert!(hi - lo > 1e-3 * 0.5 && lo < 0.5 && hi > 0.5);
        let (lo, hi) = padded_range([0.0, 0.0].into_iter());
        assert!(hi > lo);
        assert_eq!(padded_range([f64::NAN].into_iter()), (0.0, 1.0));
    }

    #[test]
    fn svg_has_escaped_title_and_one_root_element() {
        let text = svg(&chart(vec![(0.0, 1.0), (1.0, 2.0), (2.0, f64::NAN)], true), CHART_SIZE).unwrap();
        assert!(text.starts_with("<svg "));
        assert!(text.contains("<title>x &lt; y &amp; &quot;z&quot;</title>"));
        assert_eq!(text.matches("<svg").count(), 1);
        assert!(text.trim_end().ends_with("</svg>"));
        assert!(!text.contains("NaN"));
    }

    #[test]
    fn dots_and_a_marker_are_drawn_on_a_log_axis_and_unlabelled_lines_stay_out_of_the_legend() {
        let curve: Vec<(f64, f64)> = [1.0, 0.1, 0.01, 0.001].iter().map(|t: &f64| (*t, -t.log10())).collect();
        let chart = LineChart {
            title: "trade-off".into(),
            x_label: "tolerance".into(),
            y_label: "mass".into(),
            series: vec![
                Series { label: "curve".into(), points: curve, color: 0, style: Style::LineAndDots },
                Series { label: String::new(), points: vec![(0.0, 1.0), (-1.0, 2.0)], color: 2, style: Style::Solid },
                Series { label: "chosen".into(), points: vec![(0.01, 2.0)], color: 1, style: Style::Marker },
            ],
            log_x: true,
        };
        let text = svg(&chart, CHART_SIZE).unwrap();
        // 4 dots and their legend mark; the marker and its legend mark, each a filled disc and a rim
        assert_eq!(text.matches(&format!("r=\"{DOT_RADIUS}\"")).count(), 5, "{text}");
        assert_eq!(text.matches(&format!("r=\"{MARKER_RADIUS}\"")).count(), 2, "{text}");
        assert!(text.contains("#D55E00"));
        let texts: Vec<&str> = text
            .split("<text")
            .skip(1)
            .map(|t| t.split_once('>').and_then(|(_, rest)| rest.split_once("</text>")).map_or("", |(c, _)| c.trim()))
            .collect();
        // a log axis from below 0.001 to above 1: decade ticks
        assert!(texts.contains(&"0.001") && texts.contains(&"0.1"), "{texts:?}");
        // the legend holds the labelled series only: no empty text
        assert!(texts.contains(&"curve") && texts.contains(&"chosen"), "{texts:?}");
        assert!(texts.iter().all(|t| !t.is_empty()), "{texts:?}");
        // the legend goes where the series leave room: the curve rises to the upper left
        let corner = legend_corner(&chart, CHART_SIZE, &|x, y| (((x / 1e-3).log10() / 3.0), y / 3.0));
        assert!(matches!(corner, SeriesLabelPosition::UpperRight | SeriesLabelPosition::LowerLeft));
    }

    #[test]
    fn solid_and_dashed_lines_are_drawn() {
        let pts: Vec<(f64, f64)> = (0..20).map(|k| (k as f64, (k * k) as f64)).collect();
        let solid = svg(&chart(pts.clone(), false), CHART_SIZE).unwrap();
        let dashed = svg(&chart(pts, true), CHART_SIZE).unwrap();
        // the series colour (213, 94, 0) is used for the line and its legend mark
        assert!(solid.contains("#D55E00") && dashed.contains("#D55E00"));
        assert!(dashed.matches("#D55E00").count() > solid.matches("#D55E00").count());
    }
}
