//! Angles over % motion (0 % sitting … 100 % standing): the paper's Fig. 8, 9 and 13.

use super::*;

/// How a series is stroked: the current patient solid, references dashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum LineKind {
    #[default]
    Solid,
    Dashed,
}

/// One named curve: `values_deg[i]` at `percent_motion[i]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Legend text, e.g. "pelvic tilt, current" or "normal spine (reference)".
    pub name: String,
    /// Time as % of motion, 0 (sitting) … 100 (standing).
    pub percent_motion: Vec<f64>,
    /// The angle in degrees (or the view's y unit).
    pub values_deg: Vec<f64>,
    pub line: LineKind,
    /// Index into [`OKABE_ITO`]; `None` takes the series' position.
    pub colour: Option<usize>,
}

/// A horizontal shaded band, e.g. the impingement region AID ≤ 0 (`y_max_deg = Some(0)`,
/// `y_min_deg = None`). A missing bound extends to the edge of the plot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShadedBand {
    /// Legend text, e.g. "impingement (AID ≤ 0)".
    pub label: String,
    pub y_min_deg: Option<f64>,
    pub y_max_deg: Option<f64>,
}

/// A highlighted point, e.g. the critical instant (minimum AID).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HighlightMarker {
    pub label: String,
    pub percent_motion: f64,
    pub value_deg: f64,
}

/// A time-series view. Default: no series, axis "angle (deg)".
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeSeriesPlot {
    pub title: String,
    /// y-axis title with its unit, e.g. "pelvic tilt (deg)".
    pub y_label: String,
    pub series: Vec<TimeSeries>,
    pub band: Option<ShadedBand>,
    /// The shared scrubber: a vertical line at this % of motion.
    pub cursor_percent: Option<f64>,
    pub highlight: Option<HighlightMarker>,
    /// Fixed y range (low, high) in degrees; `None` fits the data.
    pub y_range_deg: Option<(f64, f64)>,
}

impl Default for TimeSeriesPlot {
    fn default() -> Self {
        TimeSeriesPlot {
            title: String::new(),
            y_label: "angle (deg)".to_string(),
            series: Vec::new(),
            band: None,
            cursor_percent: None,
            highlight: None,
            y_range_deg: None,
        }
    }
}

impl TimeSeriesPlot {
    /// Every number finite, every series' arrays of equal length, a fixed range increasing.
    pub fn validate(&self) -> Result<(), PlotError> {
        for s in &self.series {
            check_same_length(&s.name, s.percent_motion.len(), s.values_deg.len())?;
            check_finite(&s.name, "x", &s.percent_motion)?;
            check_finite(&s.name, "y", &s.values_deg)?;
        }
        if let Some(band) = &self.band {
            let bounds: Vec<f64> = band.y_min_deg.iter().chain(band.y_max_deg.iter()).copied().collect();
            check_finite(&band.label, "y", &bounds)?;
        }
        if let Some(c) = self.cursor_percent {
            check_finite("cursor_percent", "x", &[c])?;
        }
        if let Some(h) = &self.highlight {
            check_finite(&h.label, "x", &[h.percent_motion])?;
            check_finite(&h.label, "y", &[h.value_deg])?;
        }
        if let Some((lo, hi)) = self.y_range_deg {
            check_finite("y_range_deg", "y", &[lo, hi])?;
            if lo >= hi {
                return Err(PlotError::InvalidInput {
                    field: "y_range_deg".into(),
                    message: format!("low must be below high, got ({lo}, {hi})"),
                });
            }
        }
        Ok(())
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let xs = self.series.iter().flat_map(|s| s.percent_motion.iter().copied());
        let x = padded_range(xs.chain([0.0, 100.0]), 0.0);
        let y = self.y_range_deg.unwrap_or_else(|| {
            let ys = self.series.iter().flat_map(|s| s.values_deg.iter().copied());
            let band = self.band.iter().flat_map(|b| b.y_min_deg.into_iter().chain(b.y_max_deg));
            let marker = self.highlight.iter().map(|h| h.value_deg);
            padded_range(ys.chain(band).chain(marker), 0.06)
        });
        (x, y)
    }
}

/// Draws the time series on `area`; returns the plotting rectangle and ranges (x in % motion,
/// y in degrees).
pub fn draw_time_series<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plot: &TimeSeriesPlot,
) -> Result<PlotLayout, PlotError> {
    plot.validate()?;
    if !prepare_area(area)? {
        return Ok(PlotLayout::empty());
    }
    let area = titled_area(area, &plot.title)?;
    let (x_range, y_range) = plot.ranges();
    let detail = detail_for(area.dim_in_pixel());
    // the legend's box as fractions of the plotting area, from its entries and their text
    let (plot_w, plot_h) = plotting_size(area.dim_in_pixel());
    let (plot_w, plot_h) = (plot_w.max(1) as f64, plot_h.max(1) as f64);
    let labels: Vec<&str> = plot.series.iter().map(|s| s.name.as_str())
        .chain(plot.band.iter().map(|b| b.label.as_str()))
        .chain(plot.highlight.iter().map(|h| h.label.as_str()))
        .collect();
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    // plotters' legend: a row of about the font size plus spacing per entry, a swatch and
    // padding, set off from the corner by a margin (measured on the page's canvases)
    let box_w = ((longest * 0.6 * LABEL_PX as f64 + 60.0) / plot_w).clamp(0.1, 0.9);
    let box_h = ((labels.len() as f64 * (LABEL_PX as f64 + 9.0) + 30.0) / plot_h).clamp(0.1, 0.9);
    let (corner, y_range) = if detail == Detail::Full && plot.y_range_deg.is_none() {
        legend_placement(plot, x_range, y_range, box_w, box_h)
    } else {
        (Corner::UpperLeft, y_range)
    };
    let mut chart = framed_chart(&area, x_range, y_range)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225))
        .label_style(label_style())
        .axis_desc_style(label_style())
        .x_label_formatter(&|v| tick_label(*v, x_range.1 - x_range.0))
        .y_label_formatter(&|v| tick_label(*v, y_range.1 - y_range.0))
        .x_desc("motion (%): 0 sitting, 100 standing")
        .y_desc(plot.y_label.as_str())
        .x_labels(6)
        .y_labels(6)
        .draw()?;

    if let Some(band) = &plot.band {
        let lo = band.y_min_deg.unwrap_or(y_range.0).max(y_range.0);
        let hi = band.y_max_deg.unwrap_or(y_range.1).min(y_range.1);
        if lo < hi {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x_range.0, lo), (x_range.1, hi)],
                    IMPINGEMENT_RED.mix(0.25).filled(),
                )))?
                .label(band.label.as_str())
                .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], IMPINGEMENT_RED.mix(0.25).filled()));
        }
    }

    for (i, s) in plot.series.iter().enumerate() {
        let colour = palette(s.colour.unwrap_or(i));
        let style = colour.stroke_width(2);
        let points: Vec<(f64, f64)> = s.percent_motion.iter().copied().zip(s.values_deg.iter().copied()).collect();
        let annotation = match s.line {
            LineKind::Solid => chart.draw_series(LineSeries::new(points, style))?,
            LineKind::Dashed => chart.draw_series(DashedLineSeries::new(points, 7, 5, style))?,
        };
        let line = s.line;
        annotation.label(s.name.as_str()).legend(move |c| line_swatch!(line, style, c));
    }

    if let Some(c) = plot.cursor_percent {
        let c = c.clamp(x_range.0, x_range.1);
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(c, y_range.0), (c, y_range.1)],
            RGBColor(90, 90, 90).stroke_width(1),
        )))?;
    }

    if let Some(h) = &plot.highlight {
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((h.percent_motion, h.value_deg))
                    + Circle::new((0, 0), 6, ALERT.filled())
                    + Circle::new((0, 0), 6, BLACK.stroke_width(1)),
            ))?
            .label(h.label.as_str())
            .legend(|(x, y)| Circle::new((x + 10, y), 5, ALERT.filled()));
    }

    if plot.series.is_empty() && detail != Detail::Minimal {
        chart.plotting_area().draw(&Text::new(
            "no data",
            ((x_range.0 + x_range.1) / 2.0, (y_range.0 + y_range.1) / 2.0),
            label_style().pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            )),
        ))?;
    }
    if detail == Detail::Full && !plot.series.is_empty() {
        chart
            .configure_series_labels()
            .position(corner.position())
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(label_style())
            .draw()?;
    }

    Ok(PlotLayout::from_ranges(chart.plotting_area().get_pixel_range(), x_range, y_range))
}

/// [`draw_time_series`] into an SVG string of `width` × `height` pixels.
pub fn render_svg_time_series(plot: &TimeSeriesPlot, width: u32, height: u32) -> Result<String, PlotError> {
    render_svg_with(width, height, |area| draw_time_series(area, plot))
}

/// A corner of the plotting area for the legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    UpperLeft,
    UpperRight,
    LowerRight,
    LowerLeft,
}

impl Corner {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }
}

/// Where the legend goes, as fractions `box_w`, `box_h` of the plotting area: the corner whose box
/// covers the fewest data points (the highlighted marker counts as many), the first in the order
/// upper left, upper right, lower right, lower left on a tie; when every corner covers some, the
/// y range is raised by the box's height and the legend sits in the upper right above the data.
/// A fixed corner hid the start of every motion curve, where the sitting values are.
pub fn legend_placement(
    plot: &TimeSeriesPlot,
    x_range: (f64, f64),
    y_range: (f64, f64),
    box_w: f64,
    box_h: f64,
) -> (Corner, (f64, f64)) {
    let (corner, covered) = corner_counts(plot, x_range, y_range, box_w, box_h);
    if covered == 0 {
        return (corner, y_range);
    }
    let raised = y_range.0 + (y_range.1 - y_range.0) / (1.0 - box_h.min(0.6));
    (Corner::UpperRight, (y_range.0, raised))
}

fn corner_counts(plot: &TimeSeriesPlot, x_range: (f64, f64), y_range: (f64, f64), box_w: f64, box_h: f64) -> (Corner, usize) {
    let corners = [Corner::UpperLeft, Corner::UpperRight, Corner::LowerRight, Corner::LowerLeft];
    let (w, h) = (x_range.1 - x_range.0, y_range.1 - y_range.0);
    let inside = |c: Corner, x: f64, y: f64| {
        let left = x <= x_range.0 + box_w * w;
        let right = x >= x_range.1 - box_w * w;
        let top = y >= y_range.1 - box_h * h;
        let bottom = y <= y_range.0 + box_h * h;
        match c {
            Corner::UpperLeft => left && top,
            Corner::UpperRight => right && top,
            Corner::LowerRight => right && bottom,
            Corner::LowerLeft => left && bottom,
        }
    };
    let count = |c: Corner| {
        let points = plot.series.iter().flat_map(|s| s.percent_motion.iter().zip(&s.values_deg)).filter(|(x, y)| inside(c, **x, **y)).count();
        let marker = plot.highlight.iter().filter(|m| inside(c, m.percent_motion, m.value_deg)).count();
        points + 1000 * marker
    };
    let mut best = (corners[0], usize::MAX);
    for c in corners {
        let n = count(c);
        if n < best.1 {
            best = (c, n);
        }
    }
    best
}
