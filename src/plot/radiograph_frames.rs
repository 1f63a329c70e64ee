//! The patient's two radiograph postures, standing and seated, side by side as stick figures,
//! with the spinopelvic angles drawn as a radiologist draws them: the vertical through the hip
//! axis and the line hip axis → S1 endplate midpoint (PT), the S1 endplate and the horizontal
//! (SS); each angle's value, the model's beside the measured one, listed in the panel.

use super::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One angle of a posture: the model's value and, when entered, the measured one (deg).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AngleMark {
    /// "PT", "SS", "LL", "PI", "PFA".
    pub name: String,
    pub model_deg: f64,
    pub measured_deg: Option<f64>,
}

/// One posture: the body, and the landmarks the angles are drawn from (metres).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PostureFrame {
    /// The body (its `title` names the posture: "Standing", "Seated").
    pub figure: StickFigurePlot,
    pub hip_m: [f64; 2],
    pub s1_midpoint_m: [f64; 2],
    /// The S1 endplate's posterior and anterior ends.
    pub s1_endplate_m: [[f64; 2]; 2],
    pub angles: Vec<AngleMark>,
}

/// The standing and seated frames, drawn left to right.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct RadiographFramesPlot {
    pub frames: Vec<PostureFrame>,
}

impl RadiographFramesPlot {
    pub fn validate(&self) -> Result<(), PlotError> {
        for (i, f) in self.frames.iter().enumerate() {
            f.figure.validate()?;
            let name = format!("frames[{i}]");
            check_finite(&name, "value", &[f.hip_m[0], f.hip_m[1], f.s1_midpoint_m[0], f.s1_midpoint_m[1]])?;
            check_finite(&name, "value", &f.s1_endplate_m.concat())?;
            for a in &f.angles {
                check_finite(&a.name, "value", &[a.model_deg, a.measured_deg.unwrap_or(0.0)])?;
            }
        }
        Ok(())
    }
}

/// "PT 31.8° (measured 30.0°)" or "PT 31.8° (model)".
pub fn angle_text(a: &AngleMark) -> String {
    match a.measured_deg {
        Some(m) => format!("{} {:.1}° (measured {:.1}°)", a.name, a.model_deg, m),
        None => format!("{} {:.1}° (model)", a.name, a.model_deg),
    }
}

/// Draws the frames side by side; the layout returned is the first frame's.
pub fn draw_radiograph_frames<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &RadiographFramesPlot) -> Result<PlotLayout, PlotError> {
    plot.validate()?;
    if !prepare_area(area)? || plot.frames.is_empty() {
        return Ok(PlotLayout::empty());
    }
    let panels = area.split_evenly((1, plot.frames.len()));
    let mut first = None;
    for (panel, frame) in panels.iter().zip(&plot.frames) {
        let layout = draw_stick_figure(panel, &frame.figure)?;
        if layout.is_empty() {
            first.get_or_insert(layout);
            continue;
        }
        // the layout is in backend pixels; the panel draws relative to its own corner
        let (ox, oy) = (panel.get_pixel_range().0.start as f64, panel.get_pixel_range().1.start as f64);
        let px = |p: [f64; 2]| {
            let (x, y) = layout.data_to_pixel(p[0], p[1]);
            ((x - ox).round() as i32, (y - oy).round() as i32)
        };
        let pt_line = OKABE_ITO[2].stroke_width(2);
        let ss_line = OKABE_ITO[3].stroke_width(3);
        let guide = RGBColor(120, 120, 120).stroke_width(1);
        let hip = frame.hip_m;
        let mid = frame.s1_midpoint_m;
        let radius = ((mid[0] - hip[0]).powi(2) + (mid[1] - hip[1]).powi(2)).sqrt();
        // PT: the vertical through the hip axis and the line to the S1 midpoint
        panel.draw(&PathElement::new(vec![px(hip), px([hip[0], hip[1] + 1.15 * radius])], guide))?;
        panel.draw(&PathElement::new(vec![px(hip), px(mid)], pt_line))?;
        // SS: the endplate and the horizontal through its posterior end
        let [post, ant] = frame.s1_endplate_m;
        let len = ((ant[0] - post[0]).powi(2) + (ant[1] - post[1]).powi(2)).sqrt();
        panel.draw(&PathElement::new(vec![px(post), px([post[0] + 1.4 * len, post[1]])], guide))?;
        panel.draw(&PathElement::new(vec![px(post), px(ant)], ss_line))?;
        panel.draw(&Circle::new(px(hip), 5, OKABE_ITO[2].filled()))?;
        // the values, top left of the plotting area
        let (left, top) = ((layout.left_px as f64 - ox) as i32 + 6, (layout.top_px as f64 - oy) as i32 + 4);
        for (k, a) in frame.angles.iter().enumerate() {
            let colour = match a.name.as_str() {
                "PT" => OKABE_ITO[2],
                "SS" => OKABE_ITO[3],
                _ => BLACK,
            };
            panel.draw(&Text::new(
                angle_text(a),
                (left, top + k as i32 * (LABEL_PX as i32 + 3)),
                ("sans-serif", LABEL_PX).into_font().color(&colour).pos(Pos::new(HPos::Left, VPos::Top)),
            ))?;
        }
        first.get_or_insert(layout);
    }
    Ok(first.unwrap_or_else(PlotLayout::empty))
}

/// [`draw_radiograph_frames`] into an SVG string of `width` × `height` pixels.
pub fn render_svg_radiograph_frames(plot: &RadiographFramesPlot, width: u32, height: u32) -> Result<String, PlotError> {
    render_svg_with(width, height, |area| draw_radiograph_frames(area, plot))
}
