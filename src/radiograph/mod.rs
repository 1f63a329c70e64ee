//! The patient's own spinopelvic parameters, as measured on a standing and a relaxed-seated
//! lateral radiograph, mapped onto the model and fitted (issue #14).
//!
//! Conventions (the radiology papers'; `docs/conventions.md`):
//! - **PI**, pelvic incidence: the angle between the normal to the S1 endplate at its midpoint
//!   and the line from the hip axis (the femoral heads' centre) to that midpoint. A shape: the
//!   same standing and seated.
//! - **SS**, sacral slope: the angle between the S1 endplate and the horizontal (positive when
//!   the endplate faces anteriorly up, as in standing).
//! - **PT**, pelvic tilt: the angle between the vertical and the line hip axis → S1 midpoint,
//!   positive when the S1 midpoint lies behind the hip axis (posterior tilt). PI = PT + SS.
//! - **LL**, lumbar lordosis: the Cobb angle between the upper endplate of S1 and the upper
//!   endplate of L1, positive in lordosis. (The model's LL is S1 to the lower endplate of T12,
//!   the same angle up to the T12–L1 disc, which the model lumps into its L1–T12 joint.)
//! - **PFA**, pelvic–femoral angle seated: the angle at the hip axis between the line to the S1
//!   midpoint and the femoral shaft (hip → knee).
//!
//! Mapping onto the model: PI is the pelvis's shape (`model::SpinopelvicShape`), the standing PT
//! the pelvis's reference tilt (the frame of the radiographic cup angles), the standing LL the
//! neutral lordosis of the lumbar joints; the seated PT and LL come out of the sitting mechanism
//! (`sts::sitting_posture`) with the spine's stiffness factor fitted to the measured change.
//! See `docs/conventions.md` and [`fit`].

pub mod batch;
pub mod fit;
pub mod frames;
pub mod groups;

pub use fit::{fit_radiographs, Comparison, MobilityMeasure, RadiographFit};
pub use groups::{hip_spine_group, HipSpineGroup, RuleRecommendation};

use crate::error::InputError;
use crate::model::{kinematics, Model};
use crate::sts::{sitting_posture, standing_posture, StsSettings};

/// The measurements a clinician enters (degrees), each optional.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Radiographs {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pi_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ss_standing_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pt_standing_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ll_standing_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ss_sitting_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pt_sitting_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ll_sitting_deg: Option<f64>,
    /// Seated pelvic–femoral angle (the hip's flexion seated, read on the seated radiograph).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pfa_sitting_deg: Option<f64>,
    /// The pelvic tilt (PT convention) of the operating-table or navigation reference, for the
    /// cup target in that frame; not a measurement of the spine.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_tilt_deg: Option<f64>,
}

/// PI = PT + SS: when all three are entered (or PI and both seated angles), they must agree
/// within this (deg). 6° is the largest measurement error reported for PI, PT and SS on
/// lateral radiographs, as quoted by Janusz et al. 2016 (Eur Spine J 25:3622, "≥ 6°, the
/// highest reported error of measurement of these parameters"); a triple further off than that
/// has a typing or landmark error, not a measurement error.
pub const CLOSURE_TOLERANCE_DEG: f64 = 6.0;

impl Radiographs {
    /// Every field by its JSON name (the schema's name), in the struct's order.
    fn slots(&mut self) -> [(&'static str, &mut Option<f64>); 9] {
        [
            ("pi_deg", &mut self.pi_deg),
            ("ss_standing_deg", &mut self.ss_standing_deg),
            ("pt_standing_deg", &mut self.pt_standing_deg),
            ("ll_standing_deg", &mut self.ll_standing_deg),
            ("ss_sitting_deg", &mut self.ss_sitting_deg),
            ("pt_sitting_deg", &mut self.pt_sitting_deg),
            ("ll_sitting_deg", &mut self.ll_sitting_deg),
            ("pfa_sitting_deg", &mut self.pfa_sitting_deg),
            ("reference_tilt_deg", &mut self.reference_tilt_deg),
        ]
    }

    /// The fields' names, in the struct's (and the schema's) order.
    pub fn names() -> [&'static str; 9] {
        Radiographs::default().slots().map(|(n, _)| n)
    }

    /// The value of the field called `name` (`None`: not entered, or no such field).
    pub fn get(&self, name: &str) -> Option<f64> {
        self.clone().slots().into_iter().find(|(n, _)| *n == name).and_then(|(_, v)| *v)
    }

    /// Sets the field called `name`; `false` for an unknown name.
    pub fn set(&mut self, name: &str, value: Option<f64>) -> bool {
        match self.slots().into_iter().find(|(n, _)| *n == name) {
            Some((_, slot)) => {
                *slot = value;
                true
            }
            None => false,
        }
    }

    /// No measurement of the patient at all (the reference tilt does not count: it is about the
    /// operating room, not the spine).
    pub fn is_empty(&self) -> bool {
        Radiographs { reference_tilt_deg: None, ..self.clone() }.is_blank()
    }

    /// Nothing entered at all, not even the reference tilt.
    pub fn is_blank(&self) -> bool {
        *self == Radiographs::default()
    }

    /// Each given value against its field of the input schema (`planner::schema`, the one place
    /// the ranges are written): finite and within its range; the error names the field, the range
    /// and the value.
    pub fn validate(&self) -> Result<(), InputError> {
        let schema = crate::planner::schema::InputSchema::current();
        for (name, v) in self.clone().slots() {
            let field = schema.field(name).unwrap_or_else(|| panic!("`{name}` is a field of the schema (planner::schema_radiograph)"));
            if let Some(v) = *v {
                field.check(v, &|_| None)?;
            }
        }
        Ok(())
    }
}

/// The model's spinopelvic parameters (degrees) in the radiographic conventions above, read off
/// its standing and sitting postures (`sts::standing_posture`, `sts::sitting_posture`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SpinopelvicParameters {
    pub pi_deg: f64,
    pub ss_standing_deg: f64,
    pub pt_standing_deg: f64,
    pub ll_standing_deg: f64,
    pub ss_sitting_deg: f64,
    pub pt_sitting_deg: f64,
    pub ll_sitting_deg: f64,
    pub pfa_sitting_deg: f64,
    /// Standing − seated posture (positive for a normal spine). Named `posture_…` in JSON: the
    /// motion's own `delta_ss_deg`, `delta_ll_deg` (`StsResult`) run to the motion's last instant.
    #[serde(rename = "posture_delta_ss_deg")]
    pub delta_ss_deg: f64,
    #[serde(rename = "posture_delta_ll_deg")]
    pub delta_ll_deg: f64,
}

impl SpinopelvicParameters {
    /// The value of a radiograph field by its name (`None` for the reference tilt, which the model
    /// has not).
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "pi_deg" => self.pi_deg,
            "ss_standing_deg" => self.ss_standing_deg,
            "pt_standing_deg" => self.pt_standing_deg,
            "ll_standing_deg" => self.ll_standing_deg,
            "ss_sitting_deg" => self.ss_sitting_deg,
            "pt_sitting_deg" => self.pt_sitting_deg,
            "ll_sitting_deg" => self.ll_sitting_deg,
            "pfa_sitting_deg" => self.pfa_sitting_deg,
            _ => return None,
        })
    }
}

/// The angle (deg, 0…180) between two plane vectors.
fn angle_between_deg(a: [f64; 2], b: [f64; 2]) -> f64 {
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.abs().atan2(dot).to_degrees()
}

/// The model's PI, SS, PT, LL standing and sitting and the seated PFA for `model` and
/// `settings`, from the kinematics of the two boundary postures. PT is the pelvis frame's angle
/// (the frame's y axis is the line hip axis → S1 midpoint), SS = PI − PT, LL the sum of the
/// lumbar joints' lordosis; the PFA is measured from the joint positions (hip → knee against the
/// pelvis's y axis).
pub fn model_parameters(model: &Model, settings: &StsSettings) -> SpinopelvicParameters {
    let stand = kinematics(model, &standing_posture(model, settings));
    let q_sit = sitting_posture(model, settings);
    let sit = kinematics(model, &q_sit);
    let hip = sit.joint_positions[2];
    let knee = sit.joint_positions[1];
    let femur = [knee[0] - hip[0], knee[1] - hip[1]];
    let pelvis_y = [-sit.pelvic_tilt.sin(), sit.pelvic_tilt.cos()];
    let d = |r: f64| r.to_degrees();
    SpinopelvicParameters {
        pi_deg: d(model.pelvic_incidence_rad),
        ss_standing_deg: d(stand.sacral_slope),
        pt_standing_deg: d(stand.pelvic_tilt),
        ll_standing_deg: d(stand.lumbar_lordosis),
        ss_sitting_deg: d(sit.sacral_slope),
        pt_sitting_deg: d(sit.pelvic_tilt),
        ll_sitting_deg: d(sit.lumbar_lordosis),
        pfa_sitting_deg: angle_between_deg(pelvis_y, femur),
        delta_ss_deg: d(stand.sacral_slope - sit.sacral_slope),
        delta_ll_deg: d(stand.lumbar_lordosis - sit.lumbar_lordosis),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Patient, SpinopelvicShape};
    use crate::spine::SpineCondition;

    #[test]
    fn the_default_model_has_the_documented_parameters() {
        let p = model_parameters(&Model::default_patient(), &StsSettings::default());
        // PI 53, standing PT 13.5 (Mac-Thiong 2011), SS = PI − PT, LL = 24+16+10+6+3+1;
        // seated: PT 13.5 + 18.3 (Endo 2012 ΔPT), LL 60 − 16.6 (Endo's ΔLL)
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(close(p.pi_deg, 53.0) && close(p.pt_standing_deg, 13.5) && close(p.ss_standing_deg, 39.5));
        assert!(close(p.ll_standing_deg, 60.0));
        assert!(close(p.pt_sitting_deg, 31.8), "{}", p.pt_sitting_deg);
        assert!(close(p.ss_sitting_deg, 21.2) && close(p.ll_sitting_deg, 43.4));
        assert!(close(p.delta_ss_deg, 18.3) && close(p.delta_ll_deg, 16.6));
        // seated PFA: 180° − thigh angle + PT = 180 − (95 − 10) + 31.8 (the seat: knee 95°,
        // shank 10° forward)
        assert!((p.pfa_sitting_deg - 126.8).abs() < 1e-9, "{}", p.pfa_sitting_deg);
    }

    #[test]
    fn the_s1_endplate_follows_the_entered_pelvic_incidence() {
        // From joint positions only: with the S1–L5 joint at zero segmental lordosis the line
        // S1–L5 joint → L5–L4 joint is the S1 endplate's normal; the S1 midpoint is half the
        // L5–S1 disc below the S1–L5 joint along it. Its angle to the line hip → S1 midpoint is PI,
        // its angle to the vertical is SS, and that line's angle to the vertical is PT.
        for (pi, pt) in [(53.0, 13.5), (40.0, 5.0), (70.0, 25.0)] {
            let shape = SpinopelvicShape { pelvic_incidence_deg: pi, standing_pelvic_tilt_deg: pt, standing_lordosis_deg: 60.0 };
            let m = Model::with_shape(&Patient::default(), &SpineCondition::default(), &shape).unwrap();
            let mut q = standing_posture(&m, &StsSettings { standing_pelvic_tilt_deg: pt, ..Default::default() });
            q[3] = m.neutral_lordosis_rad[0];
            let k = kinematics(&m, &q);
            let (hip, s1l5, l5l4) = (k.joint_positions[2], k.joint_positions[3], k.joint_positions[4]);
            let len = ((l5l4[0] - s1l5[0]).powi(2) + (l5l4[1] - s1l5[1]).powi(2)).sqrt();
            let n = [(l5l4[0] - s1l5[0]) / len, (l5l4[1] - s1l5[1]) / len];
            let half_disc = crate::model::anthropometry::DISC_HEIGHT_M[0] / 2.0;
            let mid = [s1l5[0] - half_disc * n[0], s1l5[1] - half_disc * n[1]];
            let radius = [mid[0] - hip[0], mid[1] - hip[1]];
            assert!((angle_between_deg(n, radius) - pi).abs() < 1e-9, "PI {pi}");
            // SS: the normal's angle from the vertical (it leans anteriorly, +x)
            assert!((n[0].atan2(n[1]).to_degrees() - (pi - pt)).abs() < 1e-9);
            // PT: the midpoint behind the hip axis (−x) by PT
            assert!(((-radius[0]).atan2(radius[1]).to_degrees() - pt).abs() < 1e-9);
            // and the pelvic radius is the model's 0.11 m
            assert!(((radius[0].powi(2) + radius[1].powi(2)).sqrt() - 0.11).abs() < 1e-12);
            let p = model_parameters(&m, &StsSettings { standing_pelvic_tilt_deg: pt, ..Default::default() });
            assert!((p.pi_deg - pi).abs() < 1e-9 && (p.ss_standing_deg - (pi - pt)).abs() < 1e-9);
        }
    }

    #[test]
    fn the_standing_lordosis_scales_the_neutral_levels() {
        let shape = SpinopelvicShape { standing_lordosis_deg: 45.0, ..Default::default() };
        let l = shape.neutral_lordosis_deg();
        assert!((l.iter().sum::<f64>() - 45.0).abs() < 1e-12);
        assert!((l[0] - 24.0 * 0.75).abs() < 1e-12);
        assert_eq!(SpinopelvicShape::default().neutral_lordosis_deg(), crate::model::anthropometry::NEUTRAL_LORDOSIS_DEG);
        let m = Model::with_shape(&Patient::default(), &SpineCondition::default(), &shape).unwrap();
        assert!((model_parameters(&m, &StsSettings::default()).ll_standing_deg - 45.0).abs() < 1e-9);
    }

    #[test]
    fn bad_measurements_are_refused_by_name() {
        let r = Radiographs { pi_deg: Some(120.0), ..Default::default() };
        let e = r.validate().unwrap_err();
        assert_eq!(e.to_string(), "`pi_deg`: must be between 20 and 100 deg, got 120");
        let r = Radiographs { ll_sitting_deg: Some(f64::NAN), ..Default::default() };
        assert_eq!(r.validate().unwrap_err().field, "ll_sitting_deg");
        assert!(Radiographs::default().is_empty());
        assert!(Radiographs { reference_tilt_deg: Some(5.0), ..Default::default() }.is_empty());
        let mut r = Radiographs::default();
        assert!(r.set("ss_sitting_deg", Some(20.0)) && !r.set("nope", None));
        assert_eq!(r.ss_sitting_deg, Some(20.0));
        assert_eq!(r.get("ss_sitting_deg"), Some(20.0));
        // the struct's fields are the schema's radiograph fields, in its order
        let schema = crate::planner::schema::InputSchema::current();
        let in_schema: Vec<&str> = schema.fields.iter().filter(|f| f.path == crate::planner::RADIOGRAPHS).map(|f| f.name).collect();
        assert_eq!(in_schema, Radiographs::names());
    }
}

/// What the page shows about a plan fitted to radiographs: the fit (factor, what it was fitted
/// to, each measurement beside the model's, the seated flexion per level), the Hip–Spine group
/// with its rule and the recommended cup in the seated and the reference frames.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RadiographView {
    pub fit: RadiographFit,
    pub hip_spine: HipSpineGroup,
    pub rule_anteversion_departure_deg: Option<f64>,
    pub functional_sitting_inclination_deg: f64,
    pub functional_sitting_anteversion_deg: f64,
    pub reference_inclination_deg: Option<f64>,
    pub reference_anteversion_deg: Option<f64>,
    /// The standing and seated postures with PT and SS drawn (`plot::draw_radiograph_frames`).
    pub frames: crate::plot::RadiographFramesPlot,
    /// The names of the levels of `fit.sitting_lumbar_flexion_deg` ("S1-L5" … "L1-T12").
    pub lumbar_levels: Vec<&'static str>,
}

impl RadiographView {
    /// The view of `fit` to the `measured` radiographs for the recommended cup `recommended`
    /// (radiographic, standing pelvis).
    pub fn new(fit: RadiographFit, measured: &Radiographs, recommended: &crate::implant::CupOrientation) -> Result<RadiographView, InputError> {
        let m = &fit.model;
        let seated = recommended.tilted((m.pt_sitting_deg - m.pt_standing_deg).to_radians());
        let reference = fit.reference_tilt_deg.map(|t| recommended.tilted((t - m.pt_standing_deg).to_radians()));
        let hip_spine = hip_spine_group(m, fit.measured_pi_minus_ll_deg, fit.measured_delta_ss_deg);
        Ok(RadiographView {
            frames: frames::posture_frames(&fit, &|name| measured.get(name))?,
            lumbar_levels: crate::spine::LumbarLevel::ALL.iter().map(|l| l.name()).collect(),
            rule_anteversion_departure_deg: hip_spine.anteversion_departure_deg(recommended.anteversion_deg()),
            hip_spine,
            functional_sitting_inclination_deg: seated.inclination_deg(),
            functional_sitting_anteversion_deg: seated.anteversion_deg(),
            reference_inclination_deg: reference.map(|c| c.inclination_deg()),
            reference_anteversion_deg: reference.map(|c| c.anteversion_deg()),
            fit,
        })
    }
}
