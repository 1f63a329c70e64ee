//! What the page and the CLI show, assembled from the model's results: plain data plus the plot
//! descriptions of [`crate::plot`]. Native tests render these to SVG; the wasm layer draws them on
//! canvas. No browser types here.

use crate::plot::{LineKind, MomentRotationCurve, MomentRotationPlot};
use crate::spine::fsu::{self, FsuError, Table7};

/// The "Spine unit" panel: Table 7 at the current stiffness, and the moment–rotation curves of the
/// normal unit (dashed) and of the current one (solid).
#[derive(Clone, Debug, serde::Serialize)]
pub struct SpineUnitView {
    pub stiffness_factor: f64,
    pub table7: Table7View,
    pub plot: MomentRotationPlot,
}

/// Table 7 in the page's words: one row per moment with flexion and extension side by side.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Table7View {
    pub rows: Vec<Table7ViewRow>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Table7ViewRow {
    pub moment_nm: f64,
    pub flexion_deg: f64,
    pub paper_flexion_deg: f64,
    pub experiment_flexion_deg: [f64; 2],
    pub flexion_inside: bool,
    pub extension_deg: f64,
    pub paper_extension_deg: f64,
    pub experiment_extension_deg: [f64; 2],
    pub extension_inside: bool,
}

/// Moments shown on the curve, N·m (Table 7 goes to 10 N·m).
const CURVE_MAX_MOMENT_NM: f64 = 12.0;
const CURVE_POINTS: usize = 25;

fn curve(stiffness_factor: f64, label: String, line: LineKind, colour: usize) -> Result<MomentRotationCurve, FsuError> {
    let points = fsu::moment_rotation_curve(stiffness_factor, CURVE_MAX_MOMENT_NM, CURVE_POINTS)?;
    let (ext, flex): (Vec<&fsu::CurvePoint>, Vec<&fsu::CurvePoint>) = points.iter().partition(|p| p.moment_nm < 0.0);
    Ok(MomentRotationCurve {
        label,
        flexion_rotation_deg: flex.iter().map(|p| p.rotation_deg).collect(),
        flexion_moment_nm: flex.iter().map(|p| p.moment_nm).collect(),
        extension_rotation_deg: ext.iter().map(|p| p.rotation_deg.abs()).collect(),
        extension_moment_nm: ext.iter().map(|p| p.moment_nm.abs()).collect(),
        line,
        colour: Some(colour),
    })
}

fn table7_view(t: &Table7) -> Table7View {
    let rows = t.rows;
    let pair = |flex: usize, ext: usize| Table7ViewRow {
        moment_nm: rows[flex].moment_nm,
        flexion_deg: rows[flex].ours_deg,
        paper_flexion_deg: rows[flex].paper_model_deg,
        experiment_flexion_deg: [rows[flex].experiment_min_deg, rows[flex].experiment_max_deg],
        flexion_inside: rows[flex].inside_experimental_range(),
        extension_deg: rows[ext].ours_deg,
        paper_extension_deg: rows[ext].paper_model_deg,
        experiment_extension_deg: [rows[ext].experiment_min_deg, rows[ext].experiment_max_deg],
        extension_inside: rows[ext].inside_experimental_range(),
    };
    // Table7::rows is ordered flexion 5, flexion 10, extension 5, extension 10.
    Table7View { rows: vec![pair(0, 2), pair(1, 3)] }
}

pub fn spine_unit(stiffness_factor: f64) -> Result<SpineUnitView, FsuError> {
    let table = fsu::table7(stiffness_factor)?;
    let mut curves = vec![curve(1.0, "normal (1.0)".into(), LineKind::Dashed, 0)?];
    if stiffness_factor != 1.0 {
        curves.push(curve(stiffness_factor, format!("stiffness {stiffness_factor:.2}"), LineKind::Solid, 1)?);
    } else {
        curves[0].line = LineKind::Solid;
    }
    let plot = MomentRotationPlot { curves, ..MomentRotationPlot::default() };
    Ok(SpineUnitView { stiffness_factor, table7: table7_view(&table), plot })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spine_unit_view_pairs_flexion_and_extension_by_moment() {
        // the moments and the paper's model values are Table 7's (5 and 10 N·m; flexion 7.3°,
        // extension 5.2° at 5 N·m), typed from the paper
        let v = spine_unit(1.0).unwrap();
        assert_eq!(v.table7.rows.len(), 2);
        assert_eq!(v.table7.rows[0].moment_nm, 5.0);
        assert_eq!(v.table7.rows[1].moment_nm, 10.0);
        assert_eq!(v.table7.rows[0].paper_flexion_deg, 7.3);
        assert_eq!(v.table7.rows[0].paper_extension_deg, 5.2);
        assert_eq!(v.plot.curves.len(), 1);
        let stiff = spine_unit(1.5).unwrap();
        assert_eq!(stiff.plot.curves.len(), 2);
        assert!(stiff.table7.rows[0].flexion_deg < v.table7.rows[0].flexion_deg);
        let svg = crate::plot::render_svg_moment_rotation(&stiff.plot, 640, 360).unwrap();
        assert!(svg.contains("stiffness 1.50"));
    }

    #[test]
    fn spine_unit_view_rejects_bad_stiffness() {
        let e = spine_unit(f64::NAN).unwrap_err().to_string();
        assert!(e.contains("stiffness"), "{e}");
    }
}

// ------------------------------------------------------------------ the planner's plots

use crate::implant::CupAnalysis;
use crate::plot::{AidMapPlot, CupOrientation as PlotCup, HighlightMarker, ShadedBand, TimeSeries, TimeSeriesPlot};

/// The clinical time series of one predicted motion, in degrees over % motion.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MotionSeries {
    pub percent_motion: Vec<f64>,
    pub pelvic_tilt_deg: Vec<f64>,
    pub lumbar_lordosis_deg: Vec<f64>,
    pub hip_flexion_deg: Vec<f64>,
}

/// The plot descriptions of the planner page (drawn by [`crate::plot`] on any backend).
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlannerPlots {
    pub pelvic_tilt: TimeSeriesPlot,
    pub lumbar_lordosis: TimeSeriesPlot,
    pub hip_flexion: TimeSeriesPlot,
    pub aid: TimeSeriesPlot,
    pub map: AidMapPlot,
}

fn motion_plot(title: &str, y_label: &str, current: (&[f64], &[f64]), reference: Option<(&[f64], &[f64])>) -> TimeSeriesPlot {
    let mut series = vec![TimeSeries {
        name: "this patient".into(),
        percent_motion: current.0.to_vec(),
        values_deg: current.1.to_vec(),
        line: LineKind::Solid,
        colour: Some(1),
    }];
    if let Some((p, v)) = reference {
        series.push(TimeSeries {
            name: "normal spine".into(),
            percent_motion: p.to_vec(),
            values_deg: v.to_vec(),
            line: LineKind::Dashed,
            colour: Some(0),
        });
    }
    TimeSeriesPlot { title: title.into(), y_label: y_label.into(), series, ..TimeSeriesPlot::default() }
}

pub fn planner_plots(motion: &MotionSeries, reference: Option<&MotionSeries>, cup: &CupAnalysis) -> PlannerPlots {
    let p = &motion.percent_motion;
    let r = |f: fn(&MotionSeries) -> &Vec<f64>| reference.map(|m| (m.percent_motion.as_slice(), f(m).as_slice()));
    let pelvic_tilt =
        motion_plot("Pelvic tilt", "pelvic tilt (°, posterior +)", (p, &motion.pelvic_tilt_deg), r(|m| &m.pelvic_tilt_deg));
    let lumbar_lordosis =
        motion_plot("Lumbar lordosis", "lumbar lordosis (°)", (p, &motion.lumbar_lordosis_deg), r(|m| &m.lumbar_lordosis_deg));
    let hip_flexion = motion_plot("Hip flexion", "hip flexion (°)", (p, &motion.hip_flexion_deg), r(|m| &m.hip_flexion_deg));

    let rec = &cup.recommended;
    let man = &cup.manual;
    let mut aid_series = vec![TimeSeries {
        name: format!("recommended {:.1}°/{:.1}°", rec.inclination_deg, rec.anteversion_deg),
        percent_motion: p.clone(),
        values_deg: rec.aid_deg.clone(),
        line: LineKind::Solid,
        colour: Some(2),
    }];
    aid_series.push(TimeSeries {
        name: format!("manual {:.1}°/{:.1}°", man.inclination_deg, man.anteversion_deg),
        percent_motion: p.clone(),
        values_deg: man.aid_deg.clone(),
        line: LineKind::Dashed,
        colour: Some(1),
    });
    let aid = TimeSeriesPlot {
        title: "Angular impingement distance".into(),
        y_label: "θ_AID (°)".into(),
        series: aid_series,
        band: Some(ShadedBand { label: "impingement (θ ≤ 0)".into(), y_min_deg: None, y_max_deg: Some(0.0) }),
        highlight: Some(HighlightMarker {
            label: format!("critical {:.0} %", rec.critical_percent),
            percent_motion: rec.critical_percent,
            value_deg: rec.min_aid_deg,
        }),
        ..TimeSeriesPlot::default()
    };
    let map = AidMapPlot {
        title: "Minimum AID over the motion".into(),
        inclination_deg: cup.map.inclination_deg.clone(),
        anteversion_deg: cup.map.anteversion_deg.clone(),
        min_aid_deg: cup.map.min_aid_deg.clone(),
        show_lewinnek: true,
        optimum: Some(PlotCup { inclination_deg: rec.inclination_deg, anteversion_deg: rec.anteversion_deg }),
        manual: Some(PlotCup { inclination_deg: man.inclination_deg, anteversion_deg: man.anteversion_deg }),
        probability: None,
        robust: None,
    };
    PlannerPlots { pelvic_tilt, lumbar_lordosis, hip_flexion, aid, map }
}
