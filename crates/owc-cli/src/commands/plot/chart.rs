//! Drawing: line charts (one or more stacked panels) and heat maps, rendered to SVG text with
//! plotters.
//!
//! A line panel is laid out before it is drawn: its axes may become logarithmic ([`LogAxes`]),
//! their ticks are computed here (`ticks`), and its legend, drawn by this module with a sample
//! of each series, is placed where its box meets no drawn line segment or marker, or right of
//! the axes (`place_legend`; docs/PLOTS.md, "Conventions").

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::CliError;

/// Size of every figure, in SVG user units (pixels).
const SIZE: (u32, u32) = (960, 600);
/// Height of one panel of a stacked figure.
const PANEL_HEIGHT: u32 = 260;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line with a dot at every point (frequency-domain results, samples).
    Solid,
    /// A dashed line with a cross at every point (time-domain results).
    Dashed,
    /// No line: a filled triangle at every point (measured data, `validation.csv`).
    Points,
    /// No line: a hollow circle around every point (results beyond the linear range, drawn over
    /// their curve).
    Rings,
}

/// One curve: its legend label, its points (a `None` ordinate is a gap in the line, never a
/// zero), its colour index and stroke.
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend text; empty for a series that shares the entry of the one before it (the
    /// time-domain rings of a model share its frequency-domain rings' entry).
    pub label: String,
    /// (x, y) points in the order drawn.
    pub points: Vec<(f64, Option<f64>)>,
    /// Index into the palette.
    pub colour: usize,
    /// Line style.
    pub stroke: Stroke,
    /// Whether to mark every point (false for dense time series, and for any series thinned).
    pub markers: bool,
}

impl Series {
    /// A series of `points`, thinned when dense ([`thin`]): a thinned series is drawn without
    /// markers, which would merge into a band.
    pub fn new(label: String, points: Vec<(f64, Option<f64>)>, colour: usize, stroke: Stroke, markers: bool) -> Series {
        let count = points.len();
        let points = thin(points);
        Series {
            label,
            markers: markers && points.len() == count,
            points,
            colour,
            stroke,
        }
    }

    /// Whether the series has at least one point to draw.
    pub fn has_values(&self) -> bool {
        self.points.iter().any(|(_, y)| y.is_some())
    }
}

/// One set of axes.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The abscissa: quantity and unit.
    pub x_label: String,
    /// The ordinate: quantity and unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Which axes may be logarithmic (they are when their values span widely).
    pub log: LogAxes,
}

/// Which axes of a panel are drawn logarithmic when their values span widely: x when every
/// abscissa is > 0 and the largest is [`LOG_X_RATIO`] times the smallest, y when the positive
/// ordinates span [`LOG_Y_RATIO`] (an ordinate ≤ 0 is then a gap).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LogAxes {
    /// The abscissa may be logarithmic.
    pub x: bool,
    /// The ordinate may be logarithmic.
    pub y: bool,
}

/// The span (largest over smallest) beyond which an abscissa that may be is logarithmic.
pub const LOG_X_RATIO: f64 = 8.0;
/// The span beyond which an ordinate that may be is logarithmic: three decades.
pub const LOG_Y_RATIO: f64 = 1e3;

/// A panel as drawn: on a logarithmic axis each value is replaced by its log10 (an ordinate ≤ 0
/// by a gap), with which axes are logarithmic.
fn scaled(panel: &Panel) -> (Panel, Scales) {
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let span = |v: &[f64]| {
        let (low, high) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
        (v.len() >= 2 && low > 0.0).then(|| high / low)
    };
    let xs: Vec<f64> = points().filter(|p| p.1.is_some()).map(|p| p.0).collect();
    let x = panel.log.x && xs.iter().all(|&x| x > 0.0) && span(&xs).is_some_and(|r| r >= LOG_X_RATIO);
    let ys: Vec<f64> = points().filter_map(|p| p.1).filter(|&y| y > 0.0).collect();
    let y = panel.log.y && span(&ys).is_some_and(|r| r >= LOG_Y_RATIO);
    let mut drawn = panel.clone();
    for series in &mut drawn.series {
        for point in &mut series.points {
            if x {
                point.0 = point.0.log10();
            }
            if y {
                point.1 = point.1.filter(|&v| v > 0.0).map(f64::log10);
            }
        }
    }
    (drawn, Scales { x, y })
}

/// Which axes of a drawn panel are logarithmic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Scales {
    x: bool,
    y: bool,
}

/// A figure of one or more panels stacked vertically, sharing the title.
#[derive(Debug, Clone)]
pub struct LineFigure {
    /// The title (names the seed figure where one is reproduced).
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Caption lines under the panels (sources of measured data), none if empty.
    pub caption: Vec<String>,
}

/// A heat map over a grid of bin centres: `values[row][column]` at (`x[column]`, `y[row]`).
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// The title.
    pub title: String,
    /// The abscissa: quantity and unit.
    pub x_label: String,
    /// The ordinate: quantity and unit.
    pub y_label: String,
    /// Bin centres along x, increasing.
    pub x: Vec<f64>,
    /// Bin centres along y, increasing.
    pub y: Vec<f64>,
    /// The value of each bin; `None` where there is none (drawn grey, marked "-").
    pub values: Vec<Vec<Option<f64>>>,
}

/// The palette of the curves (colour-blind-safe Okabe–Ito order, its yellow replaced).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    // Okabe–Ito's yellow (240, 228, 66) does not read on white: a dark wine instead.
    RGBColor(136, 34, 85),
];

fn draw_error(figure: &str) -> impl Fn(String) -> CliError + '_ {
    move |reason| CliError::Draw {
        figure: figure.to_string(),
        reason,
    }
}

/// Renders a line figure to SVG text. `name` names the figure in errors.
pub fn render_lines(name: &str, figure: &LineFigure) -> Result<String, CliError> {
    let mut svg = String::new();
    let height = if figure.panels.len() == 1 {
        SIZE.1
    } else {
        40 + PANEL_HEIGHT * figure.panels.len() as u32
    };
    {
        let root = SVGBackend::with_string(&mut svg, (SIZE.0, height)).into_drawing_area();
        draw_lines(&root, figure).map_err(draw_error(name))?;
        root.present().map_err(|e| draw_error(name)(e.to_string()))?;
    }
    Ok(svg)
}

fn draw_lines(root: &DrawingArea<SVGBackend<'_>, Shift>, figure: &LineFigure) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = root
        .titled(&figure.title, ("sans-serif", title_size(root, &figure.title)?))
        .map_err(|e| e.to_string())?;
    // The caption's strip at the bottom, 20 px a line: the sources of what the legend names
    // shortly, so that no legend entry runs out of its box; a line wider than the figure is
    // wrapped at spaces, so that none runs out of it either.
    let (width, height) = area.dim_in_pixel();
    let lines = wrap_caption(&area, &figure.caption, width as i32 - 2 * CAPTION_LEFT)?;
    let strip = 20 * lines.len() as i32;
    let (plots, caption) = area.split_vertically(height as i32 - strip);
    for (k, line) in lines.iter().enumerate() {
        // SVG collapses leading spaces: an indented line (a continuation, a further source) is
        // moved right instead.
        let text = line.trim_start();
        let indent = 4 * (line.len() - text.len()) as i32;
        caption
            .draw(&Text::new(
                text,
                (CAPTION_LEFT + indent, 2 + 20 * k as i32),
                caption_font(),
            ))
            .map_err(|e| e.to_string())?;
    }
    let panels = plots.split_evenly((figure.panels.len(), 1));
    // Stacked panels share their width: if one's legend goes right of its axes, all make room,
    // so that their time or period axes stay aligned.
    let drawn: Vec<(Panel, Scales)> = figure.panels.iter().map(scaled).collect();
    let mut right_margin = MARGIN;
    for ((panel, scales), area) in drawn.iter().zip(panels.iter()) {
        right_margin = right_margin.max(panel_layout(area, panel, *scales, MARGIN)?.right_margin);
    }
    for ((panel, scales), area) in drawn.iter().zip(panels.iter()) {
        draw_panel(area, panel, *scales, right_margin)?;
    }
    Ok(())
}

/// Where caption lines start, and the margin they keep on the right, px.
const CAPTION_LEFT: i32 = 60;

fn caption_font() -> TextStyle<'static> {
    ("sans-serif", 13).into_font().into()
}

/// The font size of a title: 20, or less (down to 13) if the title would run out of the figure.
fn title_size(area: &DrawingArea<SVGBackend<'_>, Shift>, title: &str) -> Result<f64, String> {
    let available = f64::from(area.dim_in_pixel().0) - 24.0;
    let (width, _) = area
        .estimate_text_size(title, &("sans-serif", 20).into_font().into())
        .map_err(|e| e.to_string())?;
    let width = f64::from(width) * TEXT_WIDTH_SLACK;
    Ok(if width > available {
        (20.0 * available / width).floor().max(13.0)
    } else {
        20.0
    })
}

/// Text widths are estimated with plotters' approximate metrics; viewers' sans-serif fonts
/// (DejaVu Sans, the widest common one) run up to this much wider.
const TEXT_WIDTH_SLACK: f64 = 1.08;

/// The caption's lines, each wrapped at spaces to `width` px (a continuation indented).
fn wrap_caption(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    caption: &[String],
    width: i32,
) -> Result<Vec<String>, String> {
    let font = caption_font();
    let fits = |text: &str| -> Result<bool, String> {
        let (w, _) = area.estimate_text_size(text, &font).map_err(|e| e.to_string())?;
        Ok(f64::from(w) * TEXT_WIDTH_SLACK <= f64::from(width))
    };
    let mut lines = Vec::new();
    for line in caption {
        let body = line.trim_start();
        let indent = &line[..line.len() - body.len()];
        let mut current = indent.to_string();
        for word in body.split(' ') {
            let candidate = if current.trim().is_empty() {
                format!("{current}{word}")
            } else {
                format!("{current} {word}")
            };
            if current.trim().is_empty() || fits(&candidate)? {
                current = candidate;
            } else {
                lines.push(std::mem::take(&mut current));
                current = format!("{indent}    {word}");
            }
        }
        lines.push(current);
    }
    Ok(lines)
}

/// How an axis writes its ticks: plainly, or in exponent form when the values are so small or
/// large that a fixed number of decimals would show them all as `0.0` or as long strings.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TickFormat {
    Plain,
    Exponent,
    /// A logarithmic axis: the tick at v is 10^v.
    Decades,
}

impl TickFormat {
    fn for_axis(range: &std::ops::Range<f64>, log: bool) -> TickFormat {
        if log {
            TickFormat::Decades
        } else {
            TickFormat::for_range(range)
        }
    }

    fn for_range(range: &std::ops::Range<f64>) -> TickFormat {
        let scale = range.start.abs().max(range.end.abs());
        if scale > 0.0 && !(1e-2..1e5).contains(&scale) {
            TickFormat::Exponent
        } else {
            TickFormat::Plain
        }
    }

    fn format(self, value: f64) -> String {
        match self {
            TickFormat::Decades => {
                // Three significant digits of 10^v: 0.002, 50, 2e-5.
                let t: f64 = format!("{:.2e}", 10f64.powf(value)).parse().unwrap_or(f64::NAN);
                if (1e-3..1e5).contains(&t) {
                    format!("{t}")
                } else {
                    format!("{t:e}")
                }
            }
            TickFormat::Exponent if value == 0.0 => "0".into(),
            TickFormat::Exponent => format!("{value:.2e}"),
            // Four significant digits of the axis' scale, trailing zeros dropped.
            TickFormat::Plain => {
                let text = format!("{value:.4}");
                let text = text.trim_end_matches('0').trim_end_matches('.');
                if text == "-0" {
                    "0".into()
                } else {
                    text.to_string()
                }
            }
        }
    }
}

/// The coordinate of an axis: its range with the ticks of [`ticks`] (plotters' `WithKeyPoints`
/// would do, but loses the default formatting the mesh needs).
struct Axis {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Axis {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }
}

fn axis(range: &std::ops::Range<f64>, log: bool) -> Axis {
    let (bold, light) = ticks(range, log);
    Axis {
        inner: range.clone().into(),
        bold,
        light,
    }
}

/// The labelled and the light ticks of an axis. Linear: multiples of the first of 1, 2, 5 × 10^k
/// that is at least a tenth of the range (4 to 10 labels), light lines at a fifth of that. On a
/// logarithmic axis (`range` in log10): every decade (or every k-th, for more than 8) labelled,
/// and 2 and 5 times it too over fewer than 3 decades; light lines at 2–9 times each decade.
fn ticks(range: &std::ops::Range<f64>, log: bool) -> (Vec<f64>, Vec<f64>) {
    let (start, end) = (range.start, range.end);
    let multiples = |step: f64| -> Vec<f64> {
        if !(step > 0.0 && step.is_finite()) {
            return vec![start, end];
        }
        let (first, last) = ((start / step).ceil() as i64, (end / step).floor() as i64);
        (first..=last).map(|k| k as f64 * step).collect()
    };
    if !log {
        let raw = (0.5 * end - 0.5 * start) / 5.0;
        let magnitude = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * magnitude)
            .find(|&s| s >= raw)
            .unwrap_or(10.0 * magnitude);
        return (multiples(step), multiples(step / 5.0));
    }
    let decades = (end - start).max(0.0);
    let every = (decades / 8.0).ceil().max(1.0);
    let (low, high) = (start.floor() as i64, end.ceil() as i64);
    let inside = |v: &f64| (start..=end).contains(v);
    let mantissas: &[f64] = if decades < 3.0 { &[1.0, 2.0, 5.0] } else { &[1.0] };
    let bold: Vec<f64> = (low..=high)
        .filter(|d| (*d as f64 / every).fract() == 0.0)
        .flat_map(|d| mantissas.iter().map(move |m| d as f64 + m.log10()))
        .filter(inside)
        .collect();
    let light: Vec<f64> = if every > 1.0 {
        (low..=high).map(|d| d as f64).filter(inside).collect()
    } else {
        (low..=high)
            .flat_map(|d| (1..10).map(move |m| d as f64 + f64::from(m).log10()))
            .filter(inside)
            .collect()
    };
    (bold, light)
}

/// The range of `values` with a 5 % margin; a single value gets a range around it. Computed on
/// halves so that it cannot overflow; `None` when there is no value, or when the range is not
/// finite (values beyond ±[`LARGEST_PLOTTED_MAGNITUDE`](super::table::LARGEST_PLOTTED_MAGNITUDE)
/// are refused when read, so this does not happen).
fn padded_range(values: impl Iterator<Item = f64>) -> Option<std::ops::Range<f64>> {
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    if !low.is_finite() || !high.is_finite() {
        return None;
    }
    let half_span = 0.5 * high - 0.5 * low;
    let margin = if half_span > 0.0 {
        0.1 * half_span
    } else if low != 0.0 {
        0.1 * low.abs()
    } else {
        1.0
    };
    let range = low - margin..high + margin;
    (range.start.is_finite() && range.end.is_finite() && (range.end - range.start).is_finite()).then_some(range)
}

/// The padded range of a panel's axis, or why it cannot be drawn (a finite range is what keeps
/// the tick search of plotters from looping).
fn axis_range(values: impl Iterator<Item = f64>, axis: &str) -> Result<std::ops::Range<f64>, String> {
    let mut values = values.peekable();
    if values.peek().is_none() {
        return Ok(0.0..1.0);
    }
    padded_range(values).ok_or_else(|| format!("the {axis} axis has no finite range"))
}

/// The margin around a chart's axes, px (on the right, more where the legend goes there).
const MARGIN: i32 = 12;

/// A panel's chart and legend: its axes with `right_margin` px on their right, the legend's box
/// ([`place_legend`]; if it goes right of the axes and the margin is too narrow, the margin is
/// widened) and the margin used.
struct PanelLayout<'a, 'b> {
    chart: ChartContext<'a, SVGBackend<'b>, Cartesian2d<Axis, Axis>>,
    legend: Option<PixelBox>,
    right_margin: i32,
    x_range: std::ops::Range<f64>,
    y_range: std::ops::Range<f64>,
    entries: Vec<LegendEntry>,
}

fn panel_layout<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    panel: &Panel,
    scales: Scales,
    right_margin: i32,
) -> Result<PanelLayout<'a, 'b>, String> {
    let x_range = axis_range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(|p| p.1.is_some()).map(|p| p.0)),
        "x",
    )?;
    let y_range = axis_range(
        panel.series.iter().flat_map(|s| s.points.iter().filter_map(|p| p.1)),
        "y",
    )?;
    let build = |right_margin: i32| {
        ChartBuilder::on(area)
            .margin(MARGIN)
            .margin_right(right_margin)
            .x_label_area_size(44)
            .y_label_area_size(84)
            .build_cartesian_2d(axis(&x_range, scales.x), axis(&y_range, scales.y))
            .map_err(|e| e.to_string())
    };
    let entries = legend_entries(panel);
    let size = legend_size(area, &entries)?;
    let mut chart = build(right_margin)?;
    let mut right_margin = right_margin;
    let placement = place_legend(
        plot_box(&chart),
        size,
        &data_shapes(panel, |p| chart.backend_coord(p)),
        area.dim_in_pixel().0 as i32,
    );
    let legend = match placement {
        Placement::Inside(legend) => Some(legend),
        Placement::Outside => {
            // Every place inside hides data: the legend goes on the axes' right.
            if right_margin < MARGIN + size.0 + LEGEND_GAP {
                right_margin = MARGIN + size.0 + LEGEND_GAP;
                chart = build(right_margin)?;
            }
            let plot = plot_box(&chart);
            Some(PixelBox {
                left: plot.right + LEGEND_GAP,
                top: plot.top,
                right: plot.right + LEGEND_GAP + size.0,
                bottom: plot.top + size.1,
            })
        }
        Placement::None => None,
    };
    Ok(PanelLayout {
        chart,
        legend,
        right_margin,
        x_range,
        y_range,
        entries,
    })
}

fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    panel: &Panel,
    scales: Scales,
    right_margin: i32,
) -> Result<(), String> {
    let PanelLayout {
        mut chart,
        legend,
        x_range,
        y_range,
        entries,
        ..
    } = panel_layout(area, panel, scales, right_margin)?;
    let (x_ticks, y_ticks) = (
        TickFormat::for_axis(&x_range, scales.x),
        TickFormat::for_axis(&y_range, scales.y),
    );
    let x_format = |v: &f64| x_ticks.format(*v);
    let y_format = |v: &f64| y_ticks.format(*v);
    chart
        .configure_mesh()
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for series in panel.series.iter().filter(|s| s.has_values()) {
        let style = series_style(series);
        for segment in segments(&series.points) {
            match series.stroke {
                Stroke::Solid => {
                    let size = if series.markers { SOLID_MARKER } else { 0 };
                    chart
                        .draw_series(LineSeries::new(segment.clone(), style).point_size(size))
                        .map_err(|e| e.to_string())?;
                }
                Stroke::Points => {
                    chart
                        .draw_series(
                            segment
                                .iter()
                                .map(|&p| TriangleMarker::new(p, TRIANGLE, style.filled())),
                        )
                        .map_err(|e| e.to_string())?;
                }
                Stroke::Rings => {
                    chart
                        .draw_series(segment.iter().map(|&p| Circle::new(p, RING, style)))
                        .map_err(|e| e.to_string())?;
                }
                Stroke::Dashed => {
                    if series.markers {
                        chart
                            .draw_series(segment.iter().map(|&p| Cross::new(p, CROSS, style)))
                            .map_err(|e| e.to_string())?;
                    }
                    chart
                        .draw_series(DashedLineSeries::new(segment.clone(), 8, 5, style))
                        .map_err(|e| e.to_string())?;
                }
            }
        }
    }
    if let Some(legend) = legend {
        draw_legend(area, legend, &entries)?;
    }
    Ok(())
}

/// Marker sizes (radius, px): the dots of solid lines, the crosses of dashed ones, measured
/// triangles, rings of rows beyond the linear range.
const SOLID_MARKER: u32 = 3;
const CROSS: u32 = 4;
const TRIANGLE: u32 = 6;
const RING: u32 = 7;

/// The legend's geometry, px: a row per entry, the sample's width, the gaps around it, the
/// distance kept from the axes and from any drawn datum.
const LEGEND_ROW: i32 = 20;
const LEGEND_SAMPLE: i32 = 30;
const LEGEND_PADDING: i32 = 8;
const LEGEND_GAP: i32 = 12;
const LEGEND_CLEARANCE: i32 = 3;

/// The colour of the legend's frame (tests find the legend by it).
pub const LEGEND_FRAME: RGBColor = RGBColor(160, 160, 160);

fn series_style(series: &Series) -> ShapeStyle {
    ShapeStyle::from(PALETTE[series.colour % PALETTE.len()]).stroke_width(2)
}

/// One row of a legend: what its sample draws and its text.
#[derive(Debug, Clone)]
struct LegendEntry {
    label: String,
    style: ShapeStyle,
    stroke: Stroke,
    markers: bool,
}

/// The legend rows of a panel: one per series with values and a label (a series with an empty
/// label shares the entry of the one before it).
fn legend_entries(panel: &Panel) -> Vec<LegendEntry> {
    panel
        .series
        .iter()
        .filter(|s| s.has_values() && !s.label.is_empty())
        .map(|s| LegendEntry {
            label: s.label.clone(),
            style: series_style(s),
            stroke: s.stroke,
            markers: s.markers,
        })
        .collect()
}

fn legend_font() -> TextStyle<'static> {
    ("sans-serif", 14).into_font().into()
}

/// The legend's width and height, px (0 × 0 without entries).
fn legend_size(area: &DrawingArea<SVGBackend<'_>, Shift>, entries: &[LegendEntry]) -> Result<(i32, i32), String> {
    if entries.is_empty() {
        return Ok((0, 0));
    }
    let mut text = 0;
    for entry in entries {
        let (w, _) = area
            .estimate_text_size(&entry.label, &legend_font())
            .map_err(|e| e.to_string())?;
        text = text.max((f64::from(w) * TEXT_WIDTH_SLACK).ceil() as i32);
    }
    Ok((
        2 * LEGEND_PADDING + LEGEND_SAMPLE + LEGEND_PADDING + text,
        2 * LEGEND_PADDING + LEGEND_ROW * entries.len() as i32 - 4,
    ))
}

/// A rectangle in the figure's pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct PixelBox {
    left: i32,
    top: i32,
    right: i32,
    bottom: i32,
}

impl PixelBox {
    /// Whether two boxes share more than an edge.
    fn overlaps(&self, other: &PixelBox) -> bool {
        self.left < other.right && other.left < self.right && self.top < other.bottom && other.top < self.bottom
    }

    fn inflated(&self, by: i32) -> PixelBox {
        PixelBox {
            left: self.left - by,
            top: self.top - by,
            right: self.right + by,
            bottom: self.bottom + by,
        }
    }

    fn contains(&self, other: &PixelBox) -> bool {
        other.left >= self.left && other.right <= self.right && other.top >= self.top && other.bottom <= self.bottom
    }

    /// The bounding box of a line segment.
    fn of_segment(a: (i32, i32), b: (i32, i32)) -> PixelBox {
        PixelBox {
            left: a.0.min(b.0),
            top: a.1.min(b.1),
            right: a.0.max(b.0),
            bottom: a.1.max(b.1),
        }
    }

    /// The box of a marker of `radius` around `centre`.
    fn of_marker(centre: (i32, i32), radius: u32) -> PixelBox {
        PixelBox::of_segment(centre, centre).inflated(radius as i32)
    }
}

/// The plotting area of a chart (inside the axes), in the figure's pixels.
fn plot_box<X: Ranged, Y: Ranged>(chart: &ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>) -> PixelBox {
    let (x, y) = chart.plotting_area().get_pixel_range();
    PixelBox {
        left: x.start,
        top: y.start,
        right: x.end,
        bottom: y.end,
    }
}

/// The bounding box of every drawn datum of a panel: each line segment between consecutive
/// points, and each marker. `to_pixel` maps data to the figure's pixels.
fn data_shapes(panel: &Panel, to_pixel: impl Fn(&(f64, f64)) -> (i32, i32)) -> Vec<PixelBox> {
    let mut shapes = Vec::new();
    for series in panel.series.iter().filter(|s| s.has_values()) {
        for segment in segments(&series.points) {
            let pixels: Vec<(i32, i32)> = segment.iter().map(&to_pixel).collect();
            if matches!(series.stroke, Stroke::Solid | Stroke::Dashed) {
                shapes.extend(pixels.windows(2).map(|w| PixelBox::of_segment(w[0], w[1])));
                if pixels.len() == 1 {
                    shapes.push(PixelBox::of_marker(pixels[0], SOLID_MARKER));
                }
            }
            let marker = match series.stroke {
                Stroke::Solid if series.markers => Some(SOLID_MARKER),
                Stroke::Dashed if series.markers => Some(CROSS),
                Stroke::Points => Some(TRIANGLE),
                Stroke::Rings => Some(RING),
                _ => None,
            };
            if let Some(radius) = marker {
                shapes.extend(pixels.iter().map(|&p| PixelBox::of_marker(p, radius)));
            }
        }
    }
    shapes
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Placement {
    /// Inside the axes, in this box, which hides no datum.
    Inside(PixelBox),
    /// Right of the axes (every place inside hides a datum).
    Outside,
    /// No legend (no entry).
    None,
}

/// The legend's place: the first of the axes' upper right, upper left, lower right, lower left
/// corners, upper and lower centre, right and left middle, then of a grid over the axes, whose box (kept [`LEGEND_CLEARANCE`] px from every datum)
/// hides no line segment or marker; else right of the axes when the legend is narrower than a
/// third of the figure; else the place that hides the fewest.
fn place_legend(plot: PixelBox, size: (i32, i32), shapes: &[PixelBox], figure_width: i32) -> Placement {
    let (w, h) = size;
    if w == 0 {
        return Placement::None;
    }
    let inset = 8;
    let (left, right) = (plot.left + inset, plot.right - inset - w);
    let (top, bottom) = (plot.top + inset, plot.bottom - inset - h);
    let (centre, middle) = ((plot.left + plot.right - w) / 2, (plot.top + plot.bottom - h) / 2);
    let candidates = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (centre, top),
        (centre, bottom),
        (right, middle),
        (left, middle),
    ]
    .into_iter()
    // Then any free place on a grid of eighths of the room the legend has, row by row from the
    // top: the space between two curves.
    .chain((0..=8).flat_map(|j| (0..=8).map(move |i| (left + (right - left) * i / 8, top + (bottom - top) * j / 8))))
    .map(|(x, y)| PixelBox {
        left: x,
        top: y,
        right: x + w,
        bottom: y + h,
    });
    let hidden = |b: &PixelBox| {
        let b = b.inflated(LEGEND_CLEARANCE);
        shapes.iter().filter(|s| s.overlaps(&b)).count()
    };
    let fitting: Vec<PixelBox> = candidates.filter(|b| plot.contains(b)).collect();
    if let Some(free) = fitting.iter().find(|b| hidden(b) == 0) {
        return Placement::Inside(*free);
    }
    if 3 * w < figure_width || fitting.is_empty() {
        return Placement::Outside;
    }
    let mut best = fitting[0];
    for b in &fitting[1..] {
        if hidden(b) < hidden(&best) {
            best = *b;
        }
    }
    Placement::Inside(best)
}

/// Draws the legend in `legend` (figure pixels): a framed white box, a row per entry with its
/// sample (line, dashes, marker, as the series is drawn) and its text.
fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    legend: PixelBox,
    entries: &[LegendEntry],
) -> Result<(), String> {
    let (dx, dy) = area.get_base_pixel();
    let at = |x: i32, y: i32| (x - dx, y - dy);
    let corners = [at(legend.left, legend.top), at(legend.right, legend.bottom)];
    let fail = |e: DrawingAreaErrorKind<_>| e.to_string();
    area.draw(&Rectangle::new(corners, WHITE.filled())).map_err(fail)?;
    area.draw(&Rectangle::new(corners, ShapeStyle::from(LEGEND_FRAME).stroke_width(1)))
        .map_err(fail)?;
    for (k, entry) in entries.iter().enumerate() {
        let y = legend.top + LEGEND_PADDING + LEGEND_ROW * k as i32 + (LEGEND_ROW - 4) / 2;
        let x = legend.left + LEGEND_PADDING;
        let centre = at(x + LEGEND_SAMPLE / 2, y);
        let style = entry.style;
        match entry.stroke {
            Stroke::Solid => {
                area.draw(&PathElement::new(vec![at(x, y), at(x + LEGEND_SAMPLE, y)], style))
                    .map_err(fail)?;
                if entry.markers {
                    area.draw(&Circle::new(centre, SOLID_MARKER, style)).map_err(fail)?;
                }
            }
            Stroke::Dashed => {
                for start in [0, 11, 22] {
                    area.draw(&PathElement::new(vec![at(x + start, y), at(x + start + 8, y)], style))
                        .map_err(fail)?;
                }
                if entry.markers {
                    area.draw(&Cross::new(centre, CROSS, style)).map_err(fail)?;
                }
            }
            Stroke::Points => area
                .draw(&TriangleMarker::new(centre, TRIANGLE, style.filled()))
                .map_err(fail)?,
            Stroke::Rings => area.draw(&Circle::new(centre, RING, style)).map_err(fail)?,
        }
        let font = legend_font().pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(
            entry.label.as_str(),
            at(x + LEGEND_SAMPLE + LEGEND_PADDING, y),
            font,
        ))
        .map_err(fail)?;
    }
    Ok(())
}

/// The runs of consecutive points that have an ordinate: a gap splits the line.
fn segments(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for &(x, y) in points {
        match y {
            Some(y) => current.push((x, y)),
            None if !current.is_empty() => runs.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

/// Bins of x a dense curve is thinned over: one per column of pixels, beyond which a line gains
/// nothing visible.
const POINTS_PER_WIDTH: usize = SIZE.0 as usize;

/// The most points a series keeps: at most 5 per bin of [`POINTS_PER_WIDTH`] (see [`thin`]).
pub const MAXIMUM_POINTS_PER_SERIES: usize = 5 * POINTS_PER_WIDTH;

/// Thins a dense series (more than 4 points per bin on average): over `POINTS_PER_WIDTH` equal
/// bins of x, each run of consecutive points in one bin keeps its first point, its smallest and
/// largest ordinate, its last point and its first gap, in order, so that the drawn envelope and
/// the breaks of the line are the same but the SVG does not hold every row. Frequency-domain
/// curves are thinned as time series are; x may decrease (a period axis). Should that leave more
/// than [`MAXIMUM_POINTS_PER_SERIES`] (x going back and forth), the points are decimated evenly
/// to that bound, first and last kept.
pub fn thin(points: Vec<(f64, Option<f64>)>) -> Vec<(f64, Option<f64>)> {
    if points.len() <= 4 * POINTS_PER_WIDTH {
        return points;
    }
    let (x0, x1) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| (l.min(p.0), h.max(p.0)));
    let half_span = 0.5 * x1 - 0.5 * x0;
    let bin = |x: f64| {
        if half_span > 0.0 {
            ((0.5 * x - 0.5 * x0) / half_span * POINTS_PER_WIDTH as f64) as usize
        } else {
            0
        }
        .min(POINTS_PER_WIDTH - 1)
    };
    let mut thinned = Vec::with_capacity(MAXIMUM_POINTS_PER_SERIES);
    let mut start = 0;
    while start < points.len() {
        let current = bin(points[start].0);
        let mut end = start;
        while end < points.len() && bin(points[end].0) == current {
            end += 1;
        }
        let run = &points[start..end];
        // (index, ordinate) of the smallest and largest ordinate, and the index of the first gap.
        let mut low: Option<(usize, f64)> = None;
        let mut high: Option<(usize, f64)> = None;
        let mut gap = None;
        for (i, p) in run.iter().enumerate() {
            match p.1 {
                Some(y) => {
                    if low.is_none_or(|(_, l)| y < l) {
                        low = Some((i, y));
                    }
                    if high.is_none_or(|(_, h)| y > h) {
                        high = Some((i, y));
                    }
                }
                None => {
                    gap.get_or_insert(i);
                }
            }
        }
        let mut keep: Vec<usize> = [Some(0), low.map(|l| l.0), high.map(|h| h.0), gap, Some(run.len() - 1)]
            .into_iter()
            .flatten()
            .collect();
        keep.sort_unstable();
        keep.dedup();
        thinned.extend(keep.into_iter().map(|i| run[i]));
        start = end;
    }
    if thinned.len() > MAXIMUM_POINTS_PER_SERIES {
        let last = points[points.len() - 1];
        let stride = points.len().div_ceil(MAXIMUM_POINTS_PER_SERIES - 1);
        thinned = points.into_iter().step_by(stride).collect();
        thinned.push(last);
    }
    thinned
}

/// Renders a heat map to SVG text: each bin a rectangle coloured by its value (viridis-like
/// ramp from the smallest to the largest value) with the value written in it; the title says
/// what the value is.
pub fn render_heat_map(name: &str, map: &HeatMap) -> Result<String, CliError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        draw_heat_map(&root, map).map_err(draw_error(name))?;
        root.present().map_err(|e| draw_error(name)(e.to_string()))?;
    }
    Ok(svg)
}

/// Bin edges around increasing centres: midway between neighbours, the end bins symmetric.
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        let half = if centres[0] != 0.0 { 0.1 * centres[0].abs() } else { 0.5 };
        return vec![centres[0] - half, centres[0] + half];
    }
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for pair in centres.windows(2) {
        edges.push(0.5 * (pair[0] + pair[1]));
    }
    edges.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    edges
}

/// A colour on a five-stop viridis ramp, `t` in [0, 1].
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw_heat_map(root: &DrawingArea<SVGBackend<'_>, Shift>, map: &HeatMap) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let area = root.titled(&map.title, ("sans-serif", 20)).map_err(|e| e.to_string())?;
    let (x_edges, y_edges) = (edges(&map.x), edges(&map.y));
    let (x0, x1) = (x_edges[0], x_edges[x_edges.len() - 1]);
    let (y0, y1) = (y_edges[0], y_edges[y_edges.len() - 1]);
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(84)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label.as_str())
        .y_desc(map.y_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(|e| e.to_string())?;
    let finite = map.values.iter().flatten().filter_map(|v| *v);
    let (low, high) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    for (row, values) in map.values.iter().enumerate() {
        for (column, value) in values.iter().enumerate() {
            let corners = [(x_edges[column], y_edges[row]), (x_edges[column + 1], y_edges[row + 1])];
            let (fill, text) = match value {
                Some(v) => {
                    let t = if high > low { (v - low) / (high - low) } else { 1.0 };
                    (ramp(t), format!("{}", Significant(*v)))
                }
                None => (RGBColor(200, 200, 200), "-".to_string()),
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(corners, fill.filled())))
                .map_err(|e| e.to_string())?;
            let luminance = 0.299 * f64::from(fill.0) + 0.587 * f64::from(fill.1) + 0.114 * f64::from(fill.2);
            let ink = if luminance > 140.0 { BLACK } else { WHITE };
            let style = TextStyle::from(("sans-serif", 15).into_font()).color(&ink).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ),
            );
            let centre = (map.x[column], map.y[row]);
            chart
                .draw_series(std::iter::once(Text::new(text, centre, style)))
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// A number with four significant digits, no exponent for values of ordinary size.
struct Significant(f64);

impl std::fmt::Display for Significant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if !v.is_finite() {
            return write!(f, "-");
        }
        if v == 0.0 {
            return write!(f, "0");
        }
        let magnitude = v.abs().log10().floor() as i32;
        if (-3..5).contains(&magnitude) {
            let decimals = (3 - magnitude).max(0) as usize;
            write!(f, "{v:.decimals$}")
        } else {
            write!(f, "{v:.3e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_split_a_line_and_never_become_zeros() {
        let points = [
            (0.0, Some(1.0)),
            (1.0, None),
            (2.0, Some(2.0)),
            (3.0, Some(3.0)),
            (4.0, None),
        ];
        assert_eq!(segments(&points), [vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
    }

    #[test]
    fn thinning_keeps_the_ends_and_the_extremes_of_every_bin() {
        let n = 100_000;
        let points: Vec<(f64, Option<f64>)> = (0..n).map(|i| (i as f64, Some((i as f64 * 0.37).sin()))).collect();
        let thinned = thin(points.clone());
        assert!(thinned.len() <= 4 * POINTS_PER_WIDTH, "{}", thinned.len());
        assert_eq!(thinned.first(), points.first());
        assert_eq!(thinned.last(), points.last());
        let max = |p: &[(f64, Option<f64>)]| p.iter().filter_map(|q| q.1).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(max(&thinned), max(&points));
        assert!(thinned.windows(2).all(|w| w[0].0 < w[1].0), "in order of x");
        let short: Vec<(f64, Option<f64>)> = points[..100].to_vec();
        assert_eq!(thin(short.clone()), short);
    }

    #[test]
    fn thinning_keeps_gaps_decreasing_abscissae_and_a_bound() {
        // A period axis (x decreasing) with a gap in every other row.
        let n = 50_000;
        let points: Vec<(f64, Option<f64>)> = (0..n)
            .map(|i| (1.0 / (1.0 + i as f64), (i % 2 == 0).then_some(i as f64)))
            .collect();
        let thinned = thin(points.clone());
        assert!(thinned.len() <= MAXIMUM_POINTS_PER_SERIES, "{}", thinned.len());
        assert!(thinned.len() < n / 10, "{}", thinned.len());
        assert!(thinned.iter().any(|p| p.1.is_none()), "gaps survive");
        assert_eq!(thinned.first(), points.first());
        assert_eq!(thinned.last(), points.last());
        // x going back and forth: decimated to the bound.
        let zigzag: Vec<(f64, Option<f64>)> = (0..n).map(|i| ((i % 2) as f64, Some(i as f64))).collect();
        let thinned = thin(zigzag.clone());
        assert!(thinned.len() <= MAXIMUM_POINTS_PER_SERIES, "{}", thinned.len());
        assert_eq!(thinned.last(), zigzag.last());
    }

    #[test]
    fn axis_ranges_are_finite_for_the_largest_plotted_values() {
        let big = crate::commands::plot::table::LARGEST_PLOTTED_MAGNITUDE;
        for values in [vec![big], vec![-big, big], vec![-big], vec![0.0, big]] {
            let range = padded_range(values.iter().copied()).expect("finite");
            assert!((range.end - range.start).is_finite(), "{values:?}: {range:?}");
            assert!(range.start <= values[0] && range.end >= values[values.len() - 1]);
        }
        assert!(padded_range([-f64::MAX, f64::MAX].into_iter()).is_none());
    }

    #[test]
    fn small_ticks_are_written_in_exponent_form() {
        let small = TickFormat::for_range(&(0.0..2.2e-5));
        assert_eq!(small, TickFormat::Exponent);
        assert_eq!(small.format(1.5e-5), "1.50e-5");
        assert_eq!(small.format(0.0), "0");
        let plain = TickFormat::for_range(&(-0.15..0.15));
        assert_eq!(plain.format(0.05), "0.05");
        assert_eq!(plain.format(-0.0), "0");
        assert_eq!(plain.format(100.0), "100");
    }

    #[test]
    fn the_legend_takes_the_first_free_place_else_goes_right_of_the_axes() {
        let plot = PixelBox {
            left: 100,
            top: 50,
            right: 900,
            bottom: 550,
        };
        let size = (200, 100);
        let across = |y: i32| -> Vec<PixelBox> {
            (0..80)
                .map(|i| PixelBox::of_segment((100 + 10 * i, y), (110 + 10 * i, y)))
                .collect()
        };
        // Data along the top: the lower right corner, 8 px inside the axes.
        match place_legend(plot, size, &across(60), 960) {
            Placement::Inside(b) => assert_eq!((b.left, b.top, b.right, b.bottom), (692, 442, 892, 542)),
            other => panic!("{other:?}"),
        }
        // A marker in the lower right too: the lower left.
        let mut shapes = across(60);
        shapes.push(PixelBox::of_marker((800, 500), RING));
        assert!(
            matches!(place_legend(plot, size, &shapes, 960), Placement::Inside(b) if b.left == 108 && b.bottom == 542)
        );
        // Lines along the top and the bottom: a free place between them.
        let both: Vec<PixelBox> = [60, 540].into_iter().flat_map(across).collect();
        assert!(matches!(place_legend(plot, size, &both, 960), Placement::Inside(b) if b.top > 60 && b.bottom < 540));
        // Lines 50 px apart cover every place inside.
        let everywhere: Vec<PixelBox> = (60..=540).step_by(50).flat_map(across).collect();
        assert_eq!(place_legend(plot, size, &everywhere, 960), Placement::Outside);
        // … unless the legend is too wide to go beside the axes: then the place hiding fewest.
        assert!(matches!(
            place_legend(plot, (400, 100), &everywhere, 960),
            Placement::Inside(_)
        ));
        assert_eq!(place_legend(plot, (0, 0), &everywhere, 960), Placement::None);
    }

    #[test]
    fn ticks_are_round_numbers_and_decades_on_a_logarithmic_axis() {
        // A tenth of 2.0 is 0.2; of 2.4, 0.24: the next round step, 0.5.
        let (bold, light) = ticks(&(-0.1..1.9), false);
        let rounded: Vec<f64> = bold.iter().map(|v| (v * 1e9).round() / 1e9).collect();
        assert_eq!(rounded, [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8]);
        assert_eq!(light.len(), 50, "every 0.04 from -0.08 to 1.88");
        assert_eq!(ticks(&(-0.1..2.3), false).0.len(), 5);
        // A period axis of 0.63–12.6 s in log10: 1, 2, 5 and 10 s labelled.
        let range = 0.63f64.log10()..12.6f64.log10();
        let (bold, light) = ticks(&range, true);
        let labels: Vec<String> = bold.iter().map(|&v| TickFormat::Decades.format(v)).collect();
        assert_eq!(labels, ["1", "2", "5", "10"]);
        assert!(light.len() >= 9 && light.iter().all(|v| range.contains(v)));
        // Eight decades: every decade labelled, in exponent form below 1e-3.
        let (bold, _) = ticks(&(-8.5..-2.5), true);
        let labels: Vec<String> = bold.iter().map(|&v| TickFormat::Decades.format(v)).collect();
        assert_eq!(labels, ["1e-8", "1e-7", "1e-6", "1e-5", "1e-4", "0.001"]);
        // A huge range stays a handful of ticks.
        assert!(ticks(&(-1e300..1e300), false).0.len() <= 11);
        assert!(ticks(&(-300.0..300.0), true).0.len() <= 9);
    }

    #[test]
    fn bin_edges_lie_midway_between_centres() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), [0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[2.0]), [1.8, 2.2]);
    }

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(Significant(1.23456).to_string(), "1.235");
        assert_eq!(Significant(123.456).to_string(), "123.5");
        assert_eq!(Significant(0.0012346).to_string(), "0.001235");
        assert_eq!(Significant(1.5e-6).to_string(), "1.500e-6");
    }
}
