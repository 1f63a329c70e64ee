//! The planner: what a clinician asks (patient, spine, implant, cup) in the page's and the CLI's
//! units (degrees, mm), validated field by field, turned into a recommendation.
//!
//! This module turns a predicted hip motion into the cup analysis of the paper's §3.4–3.5:
//! θ_AID over the motion for the recommended, the manual and the clinical orientation (Fig. 13),
//! the minimum-AID map over inclination × anteversion with the Lewinnek zone (Fig. 11–12) and the
//! optimum of Eq. (11).

use crate::error::InputError;
use crate::implant::{
    aid_trajectory, optimise_cup, scan_orientations, AidTrajectory, CupOrientation, HipMotion, Implant, OptimiserSettings,
    OrientationGrid,
};
use crate::implant::geometry::STEM_ANTEVERSION_RANGE_DEG;

/// The implant as the user enters it (Table 9, plus stem anteversion), in mm and degrees.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImplantInput {
    pub head_diameter_mm: f64,
    pub neck_diameter_mm: f64,
    /// 180° = hemispherical cup.
    pub cup_opening_deg: f64,
    pub neck_shaft_angle_deg: f64,
    pub stem_flexion_deg: f64,
    pub stem_adduction_deg: f64,
    pub stem_anteversion_deg: f64,
}

impl Default for ImplantInput {
    /// [`Implant::default`]: Table 9 and a stem anteversion of 15° (see docs/implant.md).
    fn default() -> Self {
        ImplantInput::from_implant(&Implant::default())
    }
}

impl ImplantInput {
    /// The implant in the user's units (mm, degrees), as typed: the degrees are rounded to 1e-9
    /// so that 15° comes back as 15, not 14.999999999999998.
    pub fn from_implant(i: &Implant) -> Self {
        let deg = |r: f64| (r.to_degrees() * 1e9).round() / 1e9;
        ImplantInput {
            head_diameter_mm: i.head_diameter_mm,
            neck_diameter_mm: i.neck_diameter_mm,
            cup_opening_deg: deg(i.cup_opening_rad),
            neck_shaft_angle_deg: deg(i.neck_shaft_angle_rad),
            stem_flexion_deg: deg(i.stem_flexion_rad),
            stem_adduction_deg: deg(i.stem_adduction_rad),
            stem_anteversion_deg: deg(i.stem_anteversion_rad),
        }
    }

    /// The validated implant (errors name the field in degrees/mm as the user typed it).
    pub fn to_implant(&self) -> Result<Implant, InputError> {
        let implant = Implant {
            head_diameter_mm: self.head_diameter_mm,
            neck_diameter_mm: self.neck_diameter_mm,
            cup_opening_rad: self.cup_opening_deg.to_radians(),
            neck_shaft_angle_rad: self.neck_shaft_angle_deg.to_radians(),
            stem_flexion_rad: self.stem_flexion_deg.to_radians(),
            stem_adduction_rad: self.stem_adduction_deg.to_radians(),
            stem_anteversion_rad: self.stem_anteversion_deg.to_radians(),
        };
        implant.validate()?;
        Ok(implant)
    }
}

/// What the cup analysis needs besides the motion, in degrees.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CupRequest {
    pub implant: ImplantInput,
    /// The manual (surgeon's) orientation, radiographic (Murray 1993).
    pub cup_inclination_deg: f64,
    pub cup_anteversion_deg: f64,
    /// The clinical inclination range within which Eq. (11) optimises the anteversion.
    pub inclination_min_deg: f64,
    pub inclination_max_deg: f64,
}

/// Vigdorchik et al.'s recommendation for a normal spine, the paper's "clinical" orientation.
pub const CLINICAL_INCLINATION_DEG: f64 = 42.0;
pub const CLINICAL_ANTEVERSION_DEG: f64 = 23.0;
/// Default clinical inclination range for Eq. (11) (paper §3.5, Table 10: 40–45°).
pub const DEFAULT_INCLINATION_RANGE_DEG: (f64, f64) = (40.0, 45.0);
/// The map spans a wider box than the Lewinnek zone so the optimum is visible beside it.
pub const MAP_INCLINATION_RANGE_DEG: (f64, f64) = (20.0, 60.0);
pub const MAP_ANTEVERSION_RANGE_DEG: (f64, f64) = (0.0, 50.0);
pub const MAP_STEP_DEG: f64 = 1.0;

impl Default for CupRequest {
    fn default() -> Self {
        CupRequest {
            implant: ImplantInput::default(),
            cup_inclination_deg: CLINICAL_INCLINATION_DEG,
            cup_anteversion_deg: CLINICAL_ANTEVERSION_DEG,
            inclination_min_deg: DEFAULT_INCLINATION_RANGE_DEG.0,
            inclination_max_deg: DEFAULT_INCLINATION_RANGE_DEG.1,
        }
    }
}

impl CupRequest {
    pub fn validate(&self) -> Result<(), InputError> {
        self.implant.to_implant()?;
        self.manual_cup().validate()?;
        let (lo, hi) = (self.inclination_min_deg, self.inclination_max_deg);
        if lo.is_finite() && hi.is_finite() && lo > hi {
            // both ends are in range: the pair is wrong, not the upper end
            return Err(InputError::new("inclination_range", format!("from ({lo}°) must not be above to ({hi}°)")));
        }
        self.optimiser_settings().validate().map_err(|e| match e.field.as_str() {
            "inclination_min_deg" | "inclination_max_deg" => e,
            _ => InputError::new("inclination_range", e.to_string()),
        })
    }
    pub fn manual_cup(&self) -> CupOrientation {
        CupOrientation::from_degrees(self.cup_inclination_deg, self.cup_anteversion_deg)
    }
    pub fn optimiser_settings(&self) -> OptimiserSettings {
        OptimiserSettings::with_inclination_range_deg(self.inclination_min_deg, self.inclination_max_deg)
    }
}

/// One orientation evaluated over the motion, in degrees.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct OrientationResult {
    pub inclination_deg: f64,
    pub anteversion_deg: f64,
    /// min over the motion of θ_AID (°); ≤ 0 means impingement.
    pub min_aid_deg: f64,
    /// When the minimum happens (% of motion, 0 = sitting).
    pub critical_percent: f64,
    /// "anterior" or "posterior" impingement side of the minimum.
    pub side: String,
    pub impinges: bool,
    /// θ_AID at every sample (°).
    pub aid_deg: Vec<f64>,
    /// The minimum on each side of the rim (°, % of motion), `None` where the neck never
    /// approaches that side: at an optimum the two are balanced, so the overall minimum alone
    /// would name one side by a hair.
    pub anterior_min_deg: Option<f64>,
    pub anterior_percent: Option<f64>,
    pub posterior_min_deg: Option<f64>,
    pub posterior_percent: Option<f64>,
}

impl OrientationResult {
    fn from_trajectory(t: &AidTrajectory) -> Self {
        OrientationResult {
            inclination_deg: t.cup.inclination_deg(),
            anteversion_deg: t.cup.anteversion_deg(),
            min_aid_deg: t.minimum.aid_rad.to_degrees(),
            critical_percent: t.minimum.percent_of_motion,
            side: t.minimum.side.name().to_string(),
            impinges: t.impinges,
            aid_deg: t.aid_rad.iter().map(|a| a.to_degrees()).collect(),
            anterior_min_deg: t.anterior_minimum.as_ref().map(|c| c.aid_rad.to_degrees()),
            anterior_percent: t.anterior_minimum.as_ref().map(|c| c.percent_of_motion),
            posterior_min_deg: t.posterior_minimum.as_ref().map(|c| c.aid_rad.to_degrees()),
            posterior_percent: t.posterior_minimum.as_ref().map(|c| c.percent_of_motion),
        }
    }
}

/// The Lewinnek zone checked against the motion (Fig. 11–12).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LewinnekSummary {
    pub orientations: usize,
    pub impinging: usize,
    /// The worst orientation inside the zone.
    pub worst_inclination_deg: f64,
    pub worst_anteversion_deg: f64,
    pub worst_min_aid_deg: f64,
    pub worst_critical_percent: f64,
}

/// The minimum-AID map over inclination × anteversion (°), grid ordered by anteversion:
/// `min_aid_deg[j * inclination_deg.len() + i]`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AidMap {
    pub inclination_deg: Vec<f64>,
    pub anteversion_deg: Vec<f64>,
    pub min_aid_deg: Vec<f64>,
}

/// The recommendation with another stem anteversion: the femoral component is the input the
/// answer depends on most after the motion (docs/implant.md, Widmer's combined version).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StemAlternative {
    pub stem_anteversion_deg: f64,
    pub recommended_anteversion_deg: f64,
    pub min_aid_deg: f64,
}

/// How far either side of the entered stem anteversion the page shows the recommendation (°).
pub const STEM_SENSITIVITY_STEP_DEG: f64 = 5.0;

/// Everything the page and the CLI show about the cup for one motion.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CupAnalysis {
    /// Eq. (11): best anteversion with the inclination in the requested range.
    pub recommended: OrientationResult,
    /// Whether the recommendation sits on a bound of its search box (then the box limits it).
    pub recommended_at_bound: bool,
    /// The two-angle optimum over the clinical box (inclination 30–50°).
    pub two_angle: OrientationResult,
    pub manual: OrientationResult,
    /// Vigdorchik's normal-spine recommendation (42°/23°).
    pub clinical: OrientationResult,
    pub lewinnek: LewinnekSummary,
    pub map: AidMap,
    /// The recommendation with the stem anteversion [`STEM_SENSITIVITY_STEP_DEG`] lower and
    /// higher than entered (each side only inside the accepted stem range).
    pub stem_alternatives: Vec<StemAlternative>,
}

pub fn analyse_cup(request: &CupRequest, motion: &HipMotion) -> Result<CupAnalysis, InputError> {
    request.validate()?;
    let implant = request.implant.to_implant()?;
    let rec = optimise_cup(&implant, motion, &request.optimiser_settings())?;
    let two = optimise_cup(&implant, motion, &OptimiserSettings::two_angle_clinical_box())?;
    let manual = aid_trajectory(&implant, &request.manual_cup(), motion)?;
    let clinical =
        aid_trajectory(&implant, &CupOrientation::from_degrees(CLINICAL_INCLINATION_DEG, CLINICAL_ANTEVERSION_DEG), motion)?;

    let zone = scan_orientations(&implant, motion, &OrientationGrid::lewinnek(1f64.to_radians()))?;
    let lewinnek = LewinnekSummary {
        orientations: zone.min_aid_rad.len(),
        impinging: zone.impinging.len(),
        worst_inclination_deg: zone.worst.cup.inclination_deg(),
        worst_anteversion_deg: zone.worst.cup.anteversion_deg(),
        worst_min_aid_deg: zone.worst.critical.aid_rad.to_degrees(),
        worst_critical_percent: zone.worst.critical.percent_of_motion,
    };

    let grid = OrientationGrid {
        anteversion_min_rad: MAP_ANTEVERSION_RANGE_DEG.0.to_radians(),
        anteversion_max_rad: MAP_ANTEVERSION_RANGE_DEG.1.to_radians(),
        inclination_min_rad: MAP_INCLINATION_RANGE_DEG.0.to_radians(),
        inclination_max_rad: MAP_INCLINATION_RANGE_DEG.1.to_radians(),
        step_rad: MAP_STEP_DEG.to_radians(),
    };
    let scan = scan_orientations(&implant, motion, &grid)?;
    let (ni, nj) = (scan.inclination_rad.len(), scan.anteversion_rad.len());
    let mut min_aid_deg = vec![0.0; ni * nj];
    for j in 0..nj {
        for i in 0..ni {
            min_aid_deg[j * ni + i] = scan.min_aid(i, j).to_degrees();
        }
    }
    let map = AidMap {
        inclination_deg: scan.inclination_rad.iter().map(|r| r.to_degrees()).collect(),
        anteversion_deg: scan.anteversion_rad.iter().map(|r| r.to_degrees()).collect(),
        min_aid_deg,
    };
    let mut stem_alternatives = Vec::new();
    for step in [-STEM_SENSITIVITY_STEP_DEG, STEM_SENSITIVITY_STEP_DEG] {
        let stem_deg = request.implant.stem_anteversion_deg + step;
        if !(STEM_ANTEVERSION_RANGE_DEG.0..=STEM_ANTEVERSION_RANGE_DEG.1).contains(&stem_deg) {
            continue;
        }
        let other = Implant { stem_anteversion_rad: stem_deg.to_radians(), ..implant.clone() };
        let r = optimise_cup(&other, motion, &request.optimiser_settings())?;
        stem_alternatives.push(StemAlternative {
            stem_anteversion_deg: stem_deg,
            recommended_anteversion_deg: r.cup.anteversion_deg(),
            min_aid_deg: r.min_aid_rad.to_degrees(),
        });
    }
    Ok(CupAnalysis {
        recommended: OrientationResult::from_trajectory(&rec.trajectory),
        recommended_at_bound: rec.anteversion_at_bound,
        two_angle: OrientationResult::from_trajectory(&two.trajectory),
        manual: OrientationResult {
            // Report the orientation exactly as entered (no degree → radian → degree round trip).
            inclination_deg: request.cup_inclination_deg,
            anteversion_deg: request.cup_anteversion_deg,
            ..OrientationResult::from_trajectory(&manual)
        },
        clinical: OrientationResult::from_trajectory(&clinical),
        lewinnek,
        map,
        stem_alternatives,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flexion_motion(peak_deg: f64) -> HipMotion {
        let n = 51;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.03).collect();
        // Sitting at 80°, a peak of `peak_deg` at 30 %, standing at 0°.
        let hip: Vec<f64> = (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                let d = if s < 0.3 { 80.0 + (peak_deg - 80.0) * (s / 0.3) } else { peak_deg * (1.0 - (s - 0.3) / 0.7) };
                d.to_radians()
            })
            .collect();
        HipMotion::from_hip_flexion(time, hip).unwrap()
    }

    #[test]
    fn recommendation_beats_manual_and_clinical_and_moves_with_peak_flexion() {
        let req = CupRequest::default();
        let a = analyse_cup(&req, &flexion_motion(95.0)).unwrap();
        assert!(a.recommended.min_aid_deg >= a.manual.min_aid_deg - 1e-9);
        assert!(a.recommended.min_aid_deg >= a.clinical.min_aid_deg - 1e-9);
        assert!(a.two_angle.min_aid_deg >= a.recommended.min_aid_deg - 1e-9);
        assert!((40.0..=45.0).contains(&a.recommended.inclination_deg));
        assert_eq!(a.lewinnek.orientations, 21 * 21);
        assert_eq!(a.map.min_aid_deg.len(), a.map.inclination_deg.len() * a.map.anteversion_deg.len());
        // the stem either side: more stem anteversion, less cup (about 0.8° per degree)
        let [lower, higher] = &a.stem_alternatives[..] else { panic!("{:?}", a.stem_alternatives) };
        assert_eq!((lower.stem_anteversion_deg, higher.stem_anteversion_deg), (10.0, 20.0));
        assert!(lower.recommended_anteversion_deg > a.recommended.anteversion_deg + 2.5);
        assert!(higher.recommended_anteversion_deg < a.recommended.anteversion_deg - 2.5);
        let mut edge = req.clone();
        edge.implant.stem_anteversion_deg = STEM_ANTEVERSION_RANGE_DEG.1;
        let e = analyse_cup(&edge, &flexion_motion(95.0)).unwrap();
        assert_eq!(e.stem_alternatives.len(), 1, "only the side inside the stem range");
        // each side's minimum: the overall one is the smaller; at the max–min optimum the anterior
        // contact at peak flexion and the posterior one standing are balanced
        let r = &a.recommended;
        let (ant, post) = (r.anterior_min_deg.unwrap(), r.posterior_min_deg.unwrap());
        assert!((ant.min(post) - r.min_aid_deg).abs() < 1e-12, "{ant} {post} {}", r.min_aid_deg);
        assert!((ant - post).abs() < 0.05, "not balanced: anterior {ant}°, posterior {post}°");
        assert!((r.anterior_percent.unwrap() - 30.0).abs() < 3.0 && r.posterior_percent.unwrap() > 90.0);
        // a cup far from the optimum is limited by one side only
        let m = &a.manual;
        assert!(m.anterior_min_deg.unwrap() < m.posterior_min_deg.unwrap() - 1.0);
        let deeper = analyse_cup(&req, &flexion_motion(110.0)).unwrap();
        assert!(deeper.recommended.anteversion_deg > a.recommended.anteversion_deg + 3.0);
        assert!(deeper.clinical.min_aid_deg < a.clinical.min_aid_deg);
    }

    #[test]
    fn bad_cup_requests_name_the_field() {
        let motion = flexion_motion(95.0);
        let mut req = CupRequest::default();
        req.implant.head_diameter_mm = 10.0;
        let e = analyse_cup(&req, &motion).unwrap_err();
        assert_eq!(e.field, "head_diameter_mm");
        let mut req = CupRequest::default();
        req.cup_anteversion_deg = f64::NAN;
        assert_eq!(analyse_cup(&req, &motion).unwrap_err().field, "cup_anteversion_deg");
        let mut req = CupRequest::default();
        req.inclination_min_deg = 50.0;
        req.inclination_max_deg = 40.0;
        assert_eq!(analyse_cup(&req, &motion).unwrap_err().field, "inclination_range");
        req.inclination_max_deg = 95.0;
        assert_eq!(analyse_cup(&req, &motion).unwrap_err().field, "inclination_max_deg");
    }
}

// ------------------------------------------------------------------ the whole plan

use crate::implant::{classify_patient, PatientCategory};
use crate::spine::LumbarLevel;
use crate::sts::{Scenario, SitToStand, StsResult, StsSettings, StsSolution};
use crate::views::{planner_plots, MotionSeries, PlannerPlots};

/// The patient as entered.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatientInput {
    pub height_cm: f64,
    pub mass_kg: f64,
}

/// The spine as entered: stiffness factor and fused level names ("S1-L5", …).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpineInput {
    pub stiffness_factor: f64,
    pub fused: Vec<String>,
}

/// The motion settings as entered.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionInput {
    pub duration_s: f64,
    /// Collocation segments (the "grid" of the page's advanced settings).
    pub segments: f64,
    /// Knee flexion when seated (deg), 60–120: the seat height (default 95°, the paper's Table 8;
    /// a higher seat is a smaller angle). A request without it was written when the seat was
    /// fixed at 100° and reads as [`LEGACY_SITTING_KNEE_DEG`], so it still means what it meant.
    #[serde(default = "legacy_sitting_knee_deg")]
    pub sitting_knee_deg: f64,
}

/// The seat of requests written before the seat was an input (knee 100°, thigh horizontal).
pub const LEGACY_SITTING_KNEE_DEG: f64 = 100.0;

fn legacy_sitting_knee_deg() -> f64 {
    LEGACY_SITTING_KNEE_DEG
}

/// Everything the page sends: one plan request.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    pub patient: PatientInput,
    pub spine: SpineInput,
    pub motion: MotionInput,
    pub cup: CupRequest,
}

impl Default for PlanRequest {
    /// The paper's participant 2 with a normal spine, the default motion and implant.
    fn default() -> Self {
        let s = Scenario::default();
        PlanRequest {
            patient: PatientInput { height_cm: s.height_cm, mass_kg: s.mass_kg },
            spine: SpineInput { stiffness_factor: 1.0, fused: Vec::new() },
            motion: MotionInput { duration_s: s.duration_s, segments: s.segments as f64, sitting_knee_deg: StsSettings::default().sitting_knee_deg },
            cup: CupRequest::default(),
        }
    }
}

impl PlanRequest {
    /// The sit-to-stand settings of this request (the seat), validated.
    pub fn settings(&self) -> Result<StsSettings, InputError> {
        StsSettings::with_sitting_knee(self.motion.sitting_knee_deg)
    }

    /// The sit-to-stand scenario of this request, validated (every error names its field).
    pub fn scenario(&self) -> Result<Scenario, InputError> {
        let mut fused = Vec::with_capacity(self.spine.fused.len());
        for (i, name) in self.spine.fused.iter().enumerate() {
            let level = LumbarLevel::parse_fusable(&format!("fused_levels[{i}]"), name)?;
            if fused.contains(&level) {
                return Err(InputError::new(format!("fused_levels[{i}]"), format!("level `{name}` is listed twice")));
            }
            fused.push(level);
        }
        let seg = self.motion.segments;
        let (lo, hi) = crate::sts::scenario::SEGMENTS_RANGE;
        if !(seg.is_finite() && seg.fract() == 0.0 && seg >= lo as f64 && seg <= hi as f64) {
            return Err(InputError::new("segments", format!("must be a whole number between {lo} and {hi}, got {seg}")));
        }
        let named = crate::sts::SCENARIO_NAMES
            .iter()
            .filter_map(|n| Scenario::named(n).ok())
            .find(|s| {
                let mut a = s.fused_levels.clone();
                let mut b = fused.clone();
                a.sort();
                b.sort();
                a == b && s.stiffness_factor == self.spine.stiffness_factor
            })
            .map(|s| s.name)
            .unwrap_or_else(|| "custom".to_string());
        let scenario = Scenario {
            name: named,
            stiffness_factor: self.spine.stiffness_factor,
            fused_levels: fused,
            height_cm: self.patient.height_cm,
            mass_kg: self.patient.mass_kg,
            duration_s: self.motion.duration_s,
            segments: seg as usize,
        };
        scenario.validate()?;
        Ok(scenario)
    }

    pub fn validate(&self) -> Result<(), InputError> {
        self.scenario()?;
        self.cup.validate()
    }
}

/// The solver's account of the motion solve, and the motion's clinical numbers.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SimulationView {
    pub scenario: String,
    /// "converged", "iteration limit", "infeasible", "numerical trouble", …
    pub status: String,
    pub converged: bool,
    /// A plain-words explanation when not converged.
    pub message: String,
    pub iterations: usize,
    /// The NLP tolerance the motion meets (`None`: it did not converge).
    pub nlp_tolerance: Option<f64>,
    pub solve_ms: f64,
    pub warm_started: bool,
    /// True when only the cup inputs changed and the previous motion was reused.
    pub reused_motion: bool,
    pub segments: usize,
    pub objective: f64,
    pub time_s: Vec<f64>,
    pub percent_motion: Vec<f64>,
    pub pelvic_tilt_deg: Vec<f64>,
    pub lumbar_lordosis_deg: Vec<f64>,
    pub hip_flexion_deg: Vec<f64>,
    pub delta_ss_deg: f64,
    pub delta_ll_deg: f64,
    pub peak_hip_flexion_deg: f64,
}

/// The stick figure: a template (bones, ground, chair) and the point positions at every sample.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FramesView {
    pub template: crate::plot::StickFigurePlot,
    pub points: Vec<Vec<crate::plot::BodyPoint>>,
}

/// Everything the page shows for one plan.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlanView {
    pub simulation: SimulationView,
    pub cup: CupAnalysis,
    pub category: PatientCategory,
    pub plots: PlannerPlots,
    pub frames: FramesView,
    /// The full trajectories as CSV (the page's export).
    pub csv: String,
}

/// Names of the stick-figure points, in the order of [`StsResult::joint_positions_m`].
pub const FIGURE_POINTS: [&str; 11] = ["ankle", "knee", "hip", "S1", "L5", "L4", "L3", "L2", "L1", "T6", "head"];

fn motion_series(r: &StsResult) -> MotionSeries {
    MotionSeries {
        percent_motion: r.percent_motion.clone(),
        pelvic_tilt_deg: r.pelvic_tilt_deg.clone(),
        lumbar_lordosis_deg: r.lumbar_lordosis_deg.clone(),
        hip_flexion_deg: r.hip_flexion_deg.clone(),
    }
}

fn frames(r: &StsResult, ankle_height_m: f64) -> FramesView {
    use crate::plot::{BodyPoint, Bone, ChairOutline, StickFigurePlot};
    let bones = FIGURE_POINTS
        .windows(2)
        .map(|w| Bone { from: w[0].into(), to: w[1].into(), highlighted: w[0] == "hip" })
        .collect();
    let points: Vec<Vec<BodyPoint>> = r
        .joint_positions_m
        .iter()
        .map(|fig| fig.iter().zip(FIGURE_POINTS).map(|(p, name)| BodyPoint { name: name.into(), x_m: p[0], y_m: p[1] }).collect())
        .collect();
    let (hip0, knee0) = r.joint_positions_m.first().map(|f| (f[2], f[1])).unwrap_or(([0.0, 0.5], [0.3, 0.5]));
    let template = StickFigurePlot {
        title: String::new(),
        points: Vec::new(),
        bones,
        ground_y_m: -ankle_height_m,
        chair: Some(ChairOutline { seat_height_m: hip0[1] - 0.02, seat_front_x_m: knee0[0] - 0.1, seat_back_x_m: hip0[0] - 0.3 }),
        critical: false,
    };
    FramesView { template, points }
}

/// The trajectories as CSV: one row per sample.
pub fn trajectories_csv(r: &StsResult, cup: &CupAnalysis) -> String {
    let mut header = vec!["time_s".to_string(), "percent_motion".into(), "pelvic_tilt_deg".into(), "lumbar_lordosis_deg".into(), "hip_flexion_deg".into()];
    for k in r.joint_angles_deg.keys() {
        header.push(format!("{k}_angle_deg"));
    }
    for k in r.joint_torques_nm.keys() {
        header.push(format!("{k}_torque_nm"));
    }
    header.push("aid_recommended_deg".into());
    header.push("aid_manual_deg".into());
    let mut out = header.join(",");
    out.push('\n');
    for i in 0..r.time_s.len() {
        let mut row = vec![r.time_s[i], r.percent_motion[i], r.pelvic_tilt_deg[i], r.lumbar_lordosis_deg[i], r.hip_flexion_deg[i]];
        row.extend(r.joint_angles_deg.values().map(|v| v[i]));
        row.extend(r.joint_torques_nm.values().map(|v| v[i]));
        row.push(cup.recommended.aid_deg[i]);
        row.push(cup.manual.aid_deg[i]);
        out.push_str(&row.iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(","));
        out.push('\n');
    }
    out
}

/// Plain words for a solve that did not converge.
pub fn status_message(status: &str) -> String {
    match status {
        "converged" => String::new(),
        "iteration-limit" => {
            "the solver stopped at its iteration limit; try a longer duration, fewer fused levels or a neighbouring setting".into()
        }
        "infeasible" => {
            "no motion satisfies the constraints (balance, joint ranges, fusion); try a longer duration or fewer fused levels".into()
        }
        "stalled" => "the solver stopped making progress (also on neighbouring grids); try a neighbouring setting or another grid".into(),
        "invalid-problem" => "the problem could not be set up for these inputs".into(),
        _ => "the solver ran into numerical trouble; try a neighbouring setting".into(),
    }
}

/// Iterations a warm start may take before the session falls back to a cold start.
pub const WARM_START_ITERATION_CAP: usize = 60;

/// A planning session: keeps the last solution (warm starts for slider moves) and the normal-spine
/// reference of the current patient.
pub struct PlannerSession {
    sts: SitToStand,
    settings: StsSettings,
    /// The last converged solution (reused as is when only the cup inputs change).
    last: Option<(Scenario, StsSolution)>,
    /// The last converged solution, cold or warm: the source of the next warm start. Measured
    /// on a stiffness walk 1.0 → 2.0 → 1.0 in steps of 0.05 (polished solves, 5e-5): every warm
    /// start converged in 1–52 iterations and agreed with a cold solve of the same setting to
    /// 0.08° of peak hip flexion (one cold solve was the outlier, by 1.7°), back at 1.05 to
    /// 0.002°. (Chained warm starts had wandered with the earlier 1e-4 cold anchors.)
    anchor: Option<StsSolution>,
    reference: Option<(Scenario, StsResult)>,
}

impl Default for PlannerSession {
    fn default() -> Self {
        PlannerSession { sts: SitToStand::new(), settings: StsSettings::default(), last: None, anchor: None, reference: None }
    }
}

impl PlannerSession {
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets (or clears) a callback called with the solver's iteration number during a plan.
    pub fn set_progress(&mut self, progress: Option<Box<dyn FnMut(usize)>>) {
        self.sts.set_progress(progress);
    }

    fn solve(&mut self, scenario: &Scenario, now_ms: &dyn Fn() -> f64) -> Result<(StsSolution, bool, f64), InputError> {
        let t0 = now_ms();
        let mut spent = 0;
        if let Some(anchor) = &self.anchor {
            // A warm start is fast when it works but can wander on a perturbed problem: cap it,
            // and fall back to a cold start, which converges reliably and becomes the new anchor.
            let capped = StsSettings { max_iterations: WARM_START_ITERATION_CAP, ..self.settings.clone() };
            let warm = self.sts.solve_warm(scenario, &capped, anchor)?;
            if warm.result.status == "converged" {
                self.anchor = Some(warm.clone());
                return Ok((warm, true, now_ms() - t0));
            }
            spent = warm.result.iterations;
        }
        let mut cold = self.sts.solve(scenario, &self.settings)?;
        if cold.result.status == "converged" {
            self.anchor = Some(cold.clone());
        }
        cold.result.iterations += spent;
        Ok((cold, false, now_ms() - t0))
    }

    /// Plans one request. `now_ms` is the caller's clock (milliseconds; the browser's
    /// `performance.now`, natively `Instant`), used only to report the solve time.
    pub fn plan(&mut self, request: &PlanRequest, now_ms: &dyn Fn() -> f64) -> Result<PlanView, InputError> {
        let scenario = request.scenario()?;
        let settings = request.settings()?;
        request.cup.validate()?;
        if settings != self.settings {
            // a new seat: neither the last motion nor the normal reference applies; the last
            // solution still serves as a warm start
            self.settings = settings;
            self.last = None;
            self.reference = None;
        }
        let reuse = matches!(&self.last, Some((s, sol)) if *s == scenario && sol.result.status == "converged");
        let (solution, warm, ms) = if reuse {
            let (_, sol) = self.last.take().expect("checked");
            (sol, false, 0.0)
        } else {
            self.solve(&scenario, now_ms)?
        };
        let mut result = solution.result.clone();
        if !reuse {
            result.solve_ms = ms;
        }

        // The normal spine of the same patient and motion settings, the reference curves.
        let mut normal = scenario.clone();
        normal.name = "normal".into();
        normal.stiffness_factor = 1.0;
        normal.fused_levels.clear();
        if self.reference.as_ref().map(|(s, _)| s != &normal).unwrap_or(true) {
            let r = if normal == scenario {
                result.clone()
            } else {
                let mut sts = SitToStand::new();
                sts.solve(&normal, &self.settings)?.result
            };
            self.reference = Some((normal, r));
        }
        let reference = self.reference.as_ref().map(|(_, r)| motion_series(r));

        let motion = result.hip_motion()?;
        let cup = analyse_cup(&request.cup, &motion)?;
        let category = classify_patient(&scenario.spine(), result.delta_ss_deg.to_radians())?;
        let series = motion_series(&result);
        let plots = planner_plots(&series, reference.as_ref(), &cup);
        let converged = result.status == "converged";
        let simulation = SimulationView {
            scenario: scenario.name.clone(),
            status: result.status.clone(),
            converged,
            message: status_message(&result.status),
            iterations: result.iterations,
            nlp_tolerance: result.nlp_tolerance,
            solve_ms: result.solve_ms,
            warm_started: warm,
            reused_motion: reuse,
            segments: scenario.segments,
            objective: result.objective,
            time_s: result.time_s.clone(),
            percent_motion: result.percent_motion.clone(),
            pelvic_tilt_deg: result.pelvic_tilt_deg.clone(),
            lumbar_lordosis_deg: result.lumbar_lordosis_deg.clone(),
            hip_flexion_deg: result.hip_flexion_deg.clone(),
            delta_ss_deg: result.delta_ss_deg,
            delta_ll_deg: result.delta_ll_deg,
            peak_hip_flexion_deg: result.peak_hip_flexion_deg,
        };
        let view = PlanView {
            csv: trajectories_csv(&result, &cup),
            frames: frames(&result, crate::model::Model::new(&scenario.patient(), &scenario.spine())?.feet.ankle_height_m),
            simulation,
            cup,
            category,
            plots,
        };
        // Keep a converged solution for the next warm start; after a failure keep the last good one.
        if converged || self.last.is_none() {
            self.last = Some((scenario, solution));
        }
        Ok(view)
    }
}
