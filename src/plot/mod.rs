//! Plots drawn with plotters, generic over the drawing backend (SVG natively, canvas in the page).
//!
//! The module knows nothing about the model: every view takes a plain, serde-serialisable data
//! struct defined here, validates it (no NaN or infinity ever reaches a drawing call) and draws it
//! on any [`DrawingArea`]. Each `draw_*` function returns a [`PlotLayout`]: the pixel rectangle of
//! the plotting area and its data ranges, so the page can turn a click into data coordinates
//! ([`PlotLayout::pixel_to_data`]). The `render_svg_*` helpers draw into an SVG string (tests,
//! CLI, reports).
//!
//! Views (models: the paper's Fig. 8, 9, 11–13):
//! - [`draw_moment_rotation`]: spine-unit moment–rotation curves against Table 7.
//! - [`draw_time_series`]: angles over % motion (0 % sitting … 100 % standing), cursor, band.
//! - [`draw_aid_map`]: heat map of the minimum AID over inclination × anteversion.
//! - [`draw_stick_figure`]: the body at one instant, equal aspect ratio.
//! - [`draw_radiograph_frames`]: the standing and seated radiograph postures with PT and SS drawn.
//!
//! Look: white background, 13 px labels, 14 px titles, the Okabe–Ito palette (colour-blind safe),
//! the current patient solid and references dashed. Text uses the backend's own font
//! (`sans-serif`), no font files.

mod aid_map;
mod moment_rotation;
mod radiograph_frames;
mod stick_figure;
mod time_series;

pub use aid_map::{
    contour_segments, draw_aid_map, render_svg_aid_map, AidMapPlot, CupOrientation, ProbabilityContours, DEFAULT_PROBABILITY_LEVELS, LEWINNEK_ZONE,
};
pub use moment_rotation::{
    draw_moment_rotation, render_svg_moment_rotation, BendingDirection, MomentRotationCurve, MomentRotationPlot,
    RomRange, RomValue, TABLE7_EXPERIMENTAL_ROM, TABLE7_MODEL_ROM,
};
pub use radiograph_frames::{angle_text, draw_radiograph_frames, render_svg_radiograph_frames, AngleMark, PostureFrame, RadiographFramesPlot};
pub use stick_figure::{draw_stick_figure, render_svg_stick_figure, BodyPoint, Bone, ChairOutline, StickFigurePlot};
pub use time_series::{
    draw_time_series, legend_placement, render_svg_time_series, Corner, HighlightMarker, LineKind, ShadedBand,
    TimeSeries, TimeSeriesPlot,
};

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a plot could not be drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum PlotError {
    /// A value is NaN or infinite: `series` names the series (or field), `coordinate` which of its
    /// arrays (`x`, `y`, `value`), `index` the position in that array.
    NonFiniteValue { series: String, coordinate: &'static str, index: usize, value: f64 },
    /// Two arrays of one series differ in length.
    LengthMismatch { series: String, expected: usize, got: usize },
    /// Any other bad input (unknown point name, decreasing grid, …): field and message.
    InvalidInput { field: String, message: String },
    /// The drawing backend failed (message of the backend's error).
    Backend(String),
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::NonFiniteValue { series, coordinate, index, value } => {
                write!(f, "series `{series}`: {coordinate}[{index}] is {value}, expected a finite number")
            }
            PlotError::LengthMismatch { series, expected, got } => {
                write!(f, "series `{series}`: expected {expected} values, got {got}")
            }
            PlotError::InvalidInput { field, message } => write!(f, "`{field}`: {message}"),
            PlotError::Backend(message) => write!(f, "drawing failed: {message}"),
        }
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Backend(error.to_string())
    }
}

/// Where a view put its plotting area and which data it spans, so that the page can map clicks.
///
/// Pixels are backend pixels of the drawing area's backend (canvas pixels, not CSS pixels), origin
/// top-left, y downwards. `left..=right` and `top..=bottom` are the plotting area's first and last
/// pixel columns and rows, as plotters maps them: data `x_range.0` → `left`, `x_range.1` → `right`,
/// `y_range.0` → `bottom`, `y_range.1` → `top` (linear in between; plotters floors when drawing).
/// A view too small to draw returns a layout with an empty rectangle (every click maps to `None`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlotLayout {
    pub left_px: i32,
    pub top_px: i32,
    pub right_px: i32,
    pub bottom_px: i32,
    /// Data range along x (the view's unit, e.g. inclination in degrees), low to high.
    pub x_range: (f64, f64),
    /// Data range along y (the view's unit), low to high.
    pub y_range: (f64, f64),
}

impl PlotLayout {
    /// From a plotting area's pixel range (end-exclusive, as `DrawingArea::get_pixel_range`
    /// gives it); plotters maps the data range onto the first..last pixel.
    fn from_ranges(
        pixels: (std::ops::Range<i32>, std::ops::Range<i32>),
        x_range: (f64, f64),
        y_range: (f64, f64),
    ) -> Self {
        PlotLayout {
            left_px: pixels.0.start,
            right_px: pixels.0.end - 1,
            top_px: pixels.1.start,
            bottom_px: pixels.1.end - 1,
            x_range,
            y_range,
        }
    }

    fn empty() -> Self {
        PlotLayout { left_px: 0, top_px: 0, right_px: 0, bottom_px: 0, x_range: (0.0, 1.0), y_range: (0.0, 1.0) }
    }

    /// True when the plotting area has no pixels (canvas too small).
    pub fn is_empty(&self) -> bool {
        self.right_px <= self.left_px || self.bottom_px <= self.top_px
    }

    /// Data point → pixel (fractional; plotters floors it when drawing).
    pub fn data_to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        let tx = (x - self.x_range.0) / (self.x_range.1 - self.x_range.0);
        let ty = (y - self.y_range.0) / (self.y_range.1 - self.y_range.0);
        (
            self.left_px as f64 + tx * (self.right_px - self.left_px) as f64,
            self.bottom_px as f64 - ty * (self.bottom_px - self.top_px) as f64,
        )
    }

    /// Pixel → data point, `None` outside the plotting area (or for a non-finite pixel).
    pub fn pixel_to_data(&self, px: f64, py: f64) -> Option<(f64, f64)> {
        if self.is_empty() || !px.is_finite() || !py.is_finite() {
            return None;
        }
        let inside_x = px >= self.left_px as f64 && px <= self.right_px as f64;
        let inside_y = py >= self.top_px as f64 && py <= self.bottom_px as f64;
        if !(inside_x && inside_y) {
            return None;
        }
        let tx = (px - self.left_px as f64) / (self.right_px - self.left_px) as f64;
        let ty = (self.bottom_px as f64 - py) / (self.bottom_px - self.top_px) as f64;
        Some((
            self.x_range.0 + tx * (self.x_range.1 - self.x_range.0),
            self.y_range.0 + ty * (self.y_range.1 - self.y_range.0),
        ))
    }
}

/// Okabe & Ito (2008, "Color universal design") colour-blind-safe palette, in the order series
/// take them: blue, orange, bluish green, reddish purple, sky blue, black, vermillion, yellow.
pub const OKABE_ITO: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(213, 94, 0),
    RGBColor(240, 228, 66),
];

/// Okabe–Ito vermillion: impingement, critical instants.
pub(crate) const ALERT: RGBColor = RGBColor(213, 94, 0);

/// ColorBrewer RdBu red (Brewer 2003): the impingement region, on the map and the AID plot.
pub(crate) const IMPINGEMENT_RED: RGBColor = RGBColor(0xb2, 0x18, 0x2b);

/// Below this width or height (pixels) a view draws only its white background.
pub const MIN_VIEW_SIZE_PX: u32 = 60;

pub(crate) const LABEL_PX: u32 = 13;
pub(crate) const TITLE_PX: u32 = 14;

pub(crate) fn palette(index: usize) -> RGBColor {
    OKABE_ITO[index % OKABE_ITO.len()]
}

pub(crate) fn label_style() -> TextStyle<'static> {
    ("sans-serif", LABEL_PX).into_font().color(&BLACK)
}

pub(crate) fn title_style() -> TextStyle<'static> {
    ("sans-serif", TITLE_PX).into_font().style(FontStyle::Bold).color(&BLACK)
}

/// Rejects NaN and infinities with the series, the array and the index.
pub(crate) fn check_finite(series: &str, coordinate: &'static str, values: &[f64]) -> Result<(), PlotError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => {
            Err(PlotError::NonFiniteValue { series: series.to_string(), coordinate, index, value: values[index] })
        }
        None => Ok(()),
    }
}

pub(crate) fn check_same_length(series: &str, expected: usize, got: usize) -> Result<(), PlotError> {
    if expected == got {
        Ok(())
    } else {
        Err(PlotError::LengthMismatch { series: series.to_string(), expected, got })
    }
}

/// Low–high range of finite values, padded by `pad_fraction` of the span. Empty input gives
/// `(0, 1)`; a constant value `v` gives `v ± max(1, |v|·0.05)`.
pub(crate) fn padded_range(values: impl IntoIterator<Item = f64>, pad_fraction: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let half = (lo.abs() * 0.05).max(1.0);
        return (lo - half, hi + half);
    }
    (lo - pad_fraction * span, hi + pad_fraction * span)
}

/// Tick text with as few decimals as the axis span needs (0 for spans ≥ 10, 1 for ≥ 1, …).
pub(crate) fn tick_label(value: f64, span: f64) -> String {
    let decimals = if span >= 10.0 { 0 } else { (1.0 - span.max(1e-9).log10().floor()).clamp(1.0, 6.0) as usize };
    let text = format!("{value:.decimals$}");
    // No "-0".
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// Round tick values (steps of 1, 2 or 5 × 10^k) covering `low..=high`, always including 0
/// when it lies inside.
pub(crate) fn nice_ticks(low: f64, high: f64, target_count: usize) -> Vec<f64> {
    let span = high - low;
    if !(span > 0.0) {
        return vec![low];
    }
    let raw = span / target_count.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(10.0 * magnitude);
    let first = (low / step).ceil() as i64;
    let last = (high / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// How much furniture a view of a given size can hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Detail {
    /// Below 160 × 120 px: data only (no title, tick labels, axis titles or legend).
    Minimal,
    /// Below 300 × 200 px: axes and title, no legend.
    Compact,
    Full,
}

pub(crate) fn detail_for(area_px: (u32, u32)) -> Detail {
    let (w, h) = area_px;
    if w < 160 || h < 120 {
        Detail::Minimal
    } else if w < 300 || h < 200 {
        Detail::Compact
    } else {
        Detail::Full
    }
}

/// Margins and label-area sizes for a view: (margin, x label area, y label area); no label areas
/// for a minimal view.
fn frame_sizes(area_px: (u32, u32)) -> (u32, u32, u32) {
    let (w, h) = area_px;
    let margin = (w.min(h) / 40).clamp(2, 12);
    if detail_for(area_px) == Detail::Minimal {
        return (margin, 0, 0);
    }
    let x_label = (h / 6).clamp(36, 44);
    let y_label = (w / 8).clamp(50, 58);
    (margin, x_label, y_label)
}

/// The chart frame every view uses: margins and label areas scaled to the area, room on the right
/// for the last x tick label (centred on the edge), linear axes over `x` and `y`.
/// Extra margin on the right of a framed chart (px): room for the last x tick label.
const RIGHT_EXTRA_PX: u32 = 12;

/// The size (px) of the plotting rectangle [`framed_chart`] leaves on an area of `area_px`.
pub(crate) fn plotting_size(area_px: (u32, u32)) -> (u32, u32) {
    let (margin, x_label, y_label) = frame_sizes(area_px);
    (area_px.0.saturating_sub(2 * margin + RIGHT_EXTRA_PX + y_label), area_px.1.saturating_sub(2 * margin + x_label))
}

pub(crate) fn framed_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
) -> Result<ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>, PlotError> {
    let (margin, x_label, y_label) = frame_sizes(area.dim_in_pixel());
    Ok(ChartBuilder::on(area)
        .margin(margin)
        .margin_right(margin + RIGHT_EXTRA_PX)
        .x_label_area_size(x_label)
        .y_label_area_size(y_label)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?)
}

/// White background; `false` when the area is too small to hold a plot.
pub(crate) fn prepare_area<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> Result<bool, PlotError> {
    area.fill(&WHITE)?;
    let (w, h) = area.dim_in_pixel();
    Ok(w >= MIN_VIEW_SIZE_PX && h >= MIN_VIEW_SIZE_PX)
}

/// The area below a title (the title is skipped when the area is short).
pub(crate) fn titled_area<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let (_, h) = area.dim_in_pixel();
    if title.is_empty() || detail_for(area.dim_in_pixel()) == Detail::Minimal || h < 3 * MIN_VIEW_SIZE_PX / 2 {
        return Ok(area.clone());
    }
    Ok(area.titled(title, title_style())?)
}

/// A legend swatch is two 20 px-long pieces of line, `(0, first_end)` and `(second_start, 20)`:
/// contiguous for a solid line, with gaps for a dashed one.
pub(crate) fn swatch_pieces(line: LineKind) -> (i32, i32) {
    match line {
        LineKind::Solid => (20, 20),
        LineKind::Dashed => (7, 12),
    }
}

/// Legend swatch for a solid or dashed line (use inside a `.legend(...)` closure).
macro_rules! line_swatch {
    ($line:expr, $style:expr, $at:expr) => {{
        let (first_end, second_start) = $crate::plot::swatch_pieces($line);
        EmptyElement::at($at)
            + PathElement::new(vec![(0, 0), (first_end, 0)], $style)
            + PathElement::new(vec![(second_start, 0), (20, 0)], $style)
    }};
}
pub(crate) use line_swatch;

/// Draws into an SVG string of `width` × `height` pixels.
pub(crate) fn render_svg_with(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<PlotLayout, PlotError>,
) -> Result<String, PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        draw(&root)?;
        root.present()?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_handles_empty_constant_and_spread() {
        assert_eq!(padded_range([], 0.05), (0.0, 1.0));
        assert_eq!(padded_range([3.0, 3.0], 0.05), (2.0, 4.0));
        let (lo, hi) = padded_range([0.0, 10.0, f64::NAN], 0.1);
        assert!((lo + 1.0).abs() < 1e-12 && (hi - 11.0).abs() < 1e-12);
    }

    #[test]
    fn ticks_are_round_and_include_zero() {
        assert_eq!(nice_ticks(-21.0, 25.0, 5), vec![-20.0, -10.0, 0.0, 10.0, 20.0]);
        assert_eq!(nice_ticks(0.0, 1.0, 4), vec![0.0, 0.5, 1.0]);
        assert_eq!(nice_ticks(3.0, 3.0, 4), vec![3.0]);
        assert_eq!(tick_label(12.0, 40.0), "12");
        assert_eq!(tick_label(0.25, 1.0), "0.2");
        assert_eq!(tick_label(-0.0001, 5.0), "0.0");
        assert_eq!(tick_label(0.25, 0.5), "0.25");
    }

    #[test]
    fn check_finite_names_series_and_index() {
        let e = check_finite("pelvic tilt", "y", &[1.0, 2.0, f64::INFINITY]).unwrap_err();
        assert_eq!(e.to_string(), "series `pelvic tilt`: y[2] is inf, expected a finite number");
    }

    #[test]
    fn layout_matches_plotters_mapping() {
        // The layout's data→pixel map agrees with plotters' own coordinate translation.
        let mut svg = String::new();
        let root = SVGBackend::with_string(&mut svg, (400, 300)).into_drawing_area();
        let chart = ChartBuilder::on(&root)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-3.0..17.0, 5.0..45.0)
            .unwrap();
        let layout = PlotLayout::from_ranges(chart.plotting_area().get_pixel_range(), (-3.0, 17.0), (5.0, 45.0));
        for &(x, y) in &[(-3.0, 5.0), (17.0, 45.0), (0.0, 10.0), (12.3, 33.3)] {
            let (px, py) = chart.backend_coord(&(x, y));
            let (lx, ly) = layout.data_to_pixel(x, y);
            assert!((px as f64 - lx).abs() <= 1.0 && (py as f64 - ly).abs() <= 1.0, "{x},{y}: {px},{py} vs {lx},{ly}");
        }
    }
}
