//! What a clinician asks, as the page, the CLI and a JSON request say it (degrees, mm, cm, kg):
//! the request types, their defaults and their validation (every error names its field).

use super::schema::InputSchema;
use crate::error::InputError;
use crate::implant::{CupOrientation, Implant, OptimiserSettings};
use crate::spine::LumbarLevel;
use crate::sts::{Scenario, StsSettings};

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
pub use crate::implant::optimise::DEFAULT_INCLINATION_RANGE_DEG;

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
    /// Every field against the input schema (errors name the field, its range and the value).
    pub fn validate(&self) -> Result<(), InputError> {
        self.validate_with(&InputSchema::current())
    }

    /// [`CupRequest::validate`] against `schema`.
    pub fn validate_with(&self, schema: &InputSchema) -> Result<(), InputError> {
        schema.check(&serde_json::to_value(self).map_err(|e| InputError::new("cup", e.to_string()))?, "cup")?;
        // the core's own checks of the same ranges (from the same constants): what a library
        // caller that builds an `Implant` directly gets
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
    /// The transcription (`super::schema_mesh`: "paper" or "converged"). A request without it
    /// reads as [`super::schema_mesh::PLANNER_MESH`] (converged), which is left out of the JSON.
    /// Requests and links written before that default (when a missing mesh meant the paper's)
    /// now plan on the converged mesh; `"mesh": "paper"` reproduces them.
    #[serde(default = "default_mesh", skip_serializing_if = "is_default_mesh")]
    pub mesh: String,
}

fn default_mesh() -> String {
    super::schema_mesh::PLANNER_MESH.name().to_string()
}

fn is_default_mesh(mesh: &String) -> bool {
    *mesh == default_mesh()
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
    /// The patient's radiographs (degrees, any subset; `crate::radiograph`). Absent or empty:
    /// today's plan, and the request serialises as before.
    #[serde(default, skip_serializing_if = "crate::radiograph::Radiographs::is_blank")]
    pub radiographs: crate::radiograph::Radiographs,
    /// The activities' inputs (docs/activities.md); absent: their defaults, sit-to-stand alone.
    #[serde(default)]
    pub activities: super::schema_activity::ActivityInput,
}

impl Default for PlanRequest {
    /// The paper's participant 2 with a normal spine, the default motion and implant.
    fn default() -> Self {
        let s = Scenario::default();
        PlanRequest {
            patient: PatientInput { height_cm: s.height_cm, mass_kg: s.mass_kg },
            spine: SpineInput { stiffness_factor: 1.0, fused: Vec::new() },
            motion: MotionInput {
                duration_s: s.duration_s,
                segments: s.segments as f64,
                sitting_knee_deg: StsSettings::default().sitting_knee_deg,
                mesh: default_mesh(),
            },
            cup: CupRequest::default(),
            radiographs: Default::default(),
            activities: Default::default(),
        }
    }
}

impl PlanRequest {
    /// The sit-to-stand settings of this request (the seat and the mesh), validated (an unknown
    /// mesh is refused under `mesh`, with the accepted words).
    pub fn settings(&self) -> Result<StsSettings, InputError> {
        let transcription = super::schema_mesh::mesh_choices().parse(&self.motion.mesh)?;
        Ok(StsSettings { transcription, ..StsSettings::with_sitting_knee(self.motion.sitting_knee_deg)? })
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
            shape: None,
        };
        // the factor a user enters (the model accepts lower ones, fitted to radiographs)
        let (lo, hi) = crate::spine::STIFFNESS_RANGE;
        InputError::check_range("stiffness_factor", scenario.stiffness_factor, lo, hi, "")?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Every field against the input schema, then the spine's levels and the scenario.
    pub fn validate(&self) -> Result<(), InputError> {
        self.validate_with(&InputSchema::current())
    }

    /// [`PlanRequest::validate`] against `schema`.
    pub fn validate_with(&self, schema: &InputSchema) -> Result<(), InputError> {
        schema.check(&serde_json::to_value(self).map_err(|e| InputError::new("request", e.to_string()))?, "")?;
        self.scenario()?;
        self.settings()?;
        self.cup.validate_with(schema)
    }
}
