//! The two radiograph postures of a fitted patient as a plot description
//! ([`crate::plot::RadiographFramesPlot`]): the model's standing and seated postures (the ones
//! whose PT, SS and LL the fit compares with the measurements), with the landmarks of PT and SS.

use super::{RadiographFit, SpinopelvicParameters};
use crate::error::InputError;
use crate::model::{kinematics, Model};
use crate::planner::FIGURE_POINTS;
use crate::plot::{AngleMark, BodyPoint, Bone, ChairOutline, PostureFrame, RadiographFramesPlot, StickFigurePlot};
use crate::sts::{sitting_posture, standing_posture};

/// Half the drawn S1 endplate (m): a drawing mark for the angle, not a measurement.
const ENDPLATE_HALF_M: f64 = 0.02;

/// The S1 endplate midpoint in the pelvis frame (m): the frame's y axis runs from the hip axis to
/// it, and the pelvis's tip (the S1–L5 joint) lies half the L5–S1 disc beyond it along the
/// endplate's normal, which is y turned anteriorly by PI (`Model::with_shape`).
fn s1_midpoint_local(model: &Model) -> [f64; 2] {
    let tip = model.segments[2].tip_m;
    let pi = model.pelvic_incidence_rad;
    let half_disc = tip[0] / pi.sin();
    [0.0, tip[1] - half_disc * pi.cos()]
}

fn frame(model: &Model, q: &[f64; crate::model::N_JOINTS], title: &str, seated: bool, angles: Vec<AngleMark>) -> PostureFrame {
    let k = kinematics(model, q);
    let mut xy: Vec<[f64; 2]> = k.joint_positions.to_vec();
    xy.push(k.vertex);
    let points: Vec<BodyPoint> = xy.iter().zip(FIGURE_POINTS).map(|(p, name)| BodyPoint { name: name.into(), x_m: p[0], y_m: p[1] }).collect();
    let bones = FIGURE_POINTS.windows(2).map(|w| Bone { from: w[0].into(), to: w[1].into(), highlighted: w[0] == "hip" }).collect();
    let (hip, knee) = (xy[2], xy[1]);
    let chair = seated.then(|| ChairOutline { seat_height_m: hip[1] - 0.02, seat_front_x_m: knee[0] - 0.1, seat_back_x_m: hip[0] - 0.3 });
    let (c, s) = (k.pelvic_tilt.cos(), k.pelvic_tilt.sin());
    let rot = |v: [f64; 2]| [c * v[0] - s * v[1], s * v[0] + c * v[1]];
    let local = s1_midpoint_local(model);
    let m = rot(local);
    let mid = [hip[0] + m[0], hip[1] + m[1]];
    let pi = model.pelvic_incidence_rad;
    // along the endplate, anteriorly: the normal (sin PI, cos PI) turned by −90°
    let t = rot([pi.cos(), -pi.sin()]);
    let post = [mid[0] - ENDPLATE_HALF_M * t[0], mid[1] - ENDPLATE_HALF_M * t[1]];
    let ant = [mid[0] + ENDPLATE_HALF_M * t[0], mid[1] + ENDPLATE_HALF_M * t[1]];
    PostureFrame {
        figure: StickFigurePlot { title: title.into(), points, bones, ground_y_m: -model.feet.ankle_height_m, chair, critical: false },
        hip_m: hip,
        s1_midpoint_m: mid,
        s1_endplate_m: [post, ant],
        angles,
    }
}

/// The standing and seated frames of `fit`, each angle the model's beside the measured one.
pub fn posture_frames(fit: &RadiographFit, measured: &dyn Fn(&str) -> Option<f64>) -> Result<RadiographFramesPlot, InputError> {
    let model = Model::with_shape(&fit.scenario.patient(), &fit.scenario.spine(), &fit.scenario.shape())?;
    let p: &SpinopelvicParameters = &fit.model;
    let mark = |name: &str, field: &str| AngleMark { name: name.into(), model_deg: p.get(field).unwrap_or(f64::NAN), measured_deg: measured(field) };
    let standing = vec![mark("PT", "pt_standing_deg"), mark("SS", "ss_standing_deg"), mark("LL", "ll_standing_deg"), mark("PI", "pi_deg")];
    let seated = vec![mark("PT", "pt_sitting_deg"), mark("SS", "ss_sitting_deg"), mark("LL", "ll_sitting_deg"), mark("PFA", "pfa_sitting_deg")];
    Ok(RadiographFramesPlot {
        frames: vec![
            frame(&model, &standing_posture(&model, &fit.settings), "Standing", false, standing),
            frame(&model, &sitting_posture(&model, &fit.settings), "Seated", true, seated),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiograph::{fit_radiographs, Radiographs};
    use crate::sts::{Scenario, StsSettings};

    #[test]
    fn the_drawn_landmarks_give_the_models_angles() {
        let r = Radiographs {
            pi_deg: Some(60.0),
            pt_standing_deg: Some(20.0),
            ll_standing_deg: Some(50.0),
            ll_sitting_deg: Some(38.0),
            ..Default::default()
        };
        let fit = fit_radiographs(&Scenario::default(), &StsSettings::default(), &r).unwrap();
        let plot = posture_frames(&fit, &|n| r.get(n)).unwrap();
        for f in &plot.frames {
            let pt = f.angles.iter().find(|a| a.name == "PT").unwrap().model_deg;
            let ss = f.angles.iter().find(|a| a.name == "SS").unwrap().model_deg;
            let (h, m) = (f.hip_m, f.s1_midpoint_m);
            // PT: the S1 midpoint behind the hip axis by PT from the vertical
            assert!(((h[0] - m[0]).atan2(m[1] - h[1]).to_degrees() - pt).abs() < 1e-9, "{}", f.figure.title);
            // SS: the endplate, posterior to anterior, falls by SS against the horizontal
            let [p, a] = f.s1_endplate_m;
            assert!(((p[1] - a[1]).atan2(a[0] - p[0]).to_degrees() - ss).abs() < 1e-9);
            // the pelvic radius is the model's, scaled with the patient
            assert!((((m[0] - h[0]).powi(2) + (m[1] - h[1]).powi(2)).sqrt() - 0.11).abs() < 1e-9);
        }
        assert_eq!(plot.frames[0].angles[0].measured_deg, Some(20.0));
        assert_eq!(plot.frames[1].angles[0].measured_deg, None);
        // it draws
        let svg = crate::plot::render_svg_radiograph_frames(&plot, 720, 360).unwrap();
        assert!(svg.contains("PT 20.0° (measured 20.0°)") && svg.contains("Seated"), "{}", &svg[..200.min(svg.len())]);
    }
}
