//! Scenarios (who stands up: patient, spine condition, duration, grid) and the settings of the
//! optimal-control problem (joint strengths, jerk weights, postures, seat-off).

use crate::error::InputError;
use crate::model::{Patient, SpinopelvicShape, HEIGHT_RANGE_CM, MASS_RANGE_KG, N_JOINTS};
use crate::spine::{LumbarLevel, SpineCondition, MODEL_STIFFNESS_RANGE};

/// The eight scenarios of the paper's Table 10, by name.
pub const SCENARIO_NAMES: [&str; 8] = [
    "normal",
    "stiff",
    "fusion-S1-L5-L4",
    "fusion-L5-L4-L3",
    "fusion-L4-L3-L2",
    "fusion-S1-L5",
    "fusion-L3-L2",
    "fused-stiff-S1-L5-L4",
];

/// Accepted motion duration (s).
pub const DURATION_RANGE_S: (f64, f64) = (0.8, 4.0);
/// Accepted seat: knee flexion when seated (deg), from a high stool to a low chair.
pub const SITTING_KNEE_RANGE_DEG: (f64, f64) = (60.0, 120.0);
/// Accepted number of grid segments.
pub const SEGMENTS_RANGE: (usize, usize) = (8, 200);

/// One sit-to-stand case: patient, spine and discretisation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scenario {
    /// A label (a Table 10 name or "custom").
    pub name: String,
    /// Multiplies the spinal passive stiffness, 1.0 … 3.0 as entered (1.5 = the paper's stiff
    /// spine); a factor fitted to radiographs may be as low as `spine::MIN_MODEL_STIFFNESS_FACTOR`.
    pub stiffness_factor: f64,
    /// Fused levels, any of S1–L5, L5–L4, L4–L3, L3–L2, L2–L1.
    pub fused_levels: Vec<LumbarLevel>,
    /// Standing height (cm), 100–230.
    pub height_cm: f64,
    /// Body mass (kg), 20–250.
    pub mass_kg: f64,
    /// Motion duration, sitting to standing (s), 0.8–4.0. Fixed final time.
    pub duration_s: f64,
    /// Number of collocation segments, 8–200.
    pub segments: usize,
    /// The patient's own spinopelvic shape (from radiographs, `crate::radiograph`); `None`: the
    /// model's reference shape (PI 53°, standing PT 13.5°, LL 60°). Left out of the JSON when
    /// `None`, so a scenario without radiographs serialises as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<SpinopelvicShape>,
}

/// Default motion duration (s): sit-to-stand at a self-selected speed takes about 1.5–2 s in
/// healthy adults (the range given in the project brief; e.g. Schenkman et al. 1990 report
/// durations of this order). Chosen value, not fitted.
pub const DEFAULT_DURATION_S: f64 = 1.6;
/// Default number of collocation segments (see `hipspine convergence`).
pub const DEFAULT_SEGMENTS: usize = 25;

impl Default for Scenario {
    /// The normal spine of the default patient (176 cm, 61.62 kg), 1.6 s, 25 segments.
    fn default() -> Self {
        let p = Patient::default();
        Scenario {
            name: "normal".into(),
            stiffness_factor: 1.0,
            fused_levels: Vec::new(),
            height_cm: p.height_cm,
            mass_kg: p.mass_kg,
            duration_s: DEFAULT_DURATION_S,
            segments: DEFAULT_SEGMENTS,
            shape: None,
        }
    }
}

impl Scenario {
    /// A Table 10 scenario by name (see [`SCENARIO_NAMES`]).
    pub fn named(name: &str) -> Result<Scenario, InputError> {
        use LumbarLevel::*;
        let (stiffness, fused): (f64, Vec<LumbarLevel>) = match name {
            "normal" => (1.0, vec![]),
            "stiff" => (1.5, vec![]),
            "fusion-S1-L5-L4" => (1.0, vec![S1L5, L5L4]),
            "fusion-L5-L4-L3" => (1.0, vec![L5L4, L4L3]),
            "fusion-L4-L3-L2" => (1.0, vec![L4L3, L3L2]),
            "fusion-S1-L5" => (1.0, vec![S1L5]),
            "fusion-L3-L2" => (1.0, vec![L3L2]),
            "fused-stiff-S1-L5-L4" => (1.5, vec![S1L5, L5L4]),
            other => {
                return Err(InputError::new(
                    "scenario",
                    format!("unknown scenario `{other}`, expected one of {}", SCENARIO_NAMES.join(", ")),
                ))
            }
        };
        Ok(Scenario { name: name.into(), stiffness_factor: stiffness, fused_levels: fused, ..Default::default() })
    }

    /// Every field checked; the error names the field, the accepted range and the value.
    pub fn validate(&self) -> Result<(), InputError> {
        InputError::check_range("stiffness_factor", self.stiffness_factor, MODEL_STIFFNESS_RANGE.0, MODEL_STIFFNESS_RANGE.1, "")?;
        self.spine().validate()?;
        InputError::check_range("height_cm", self.height_cm, HEIGHT_RANGE_CM.0, HEIGHT_RANGE_CM.1, "cm")?;
        InputError::check_range("mass_kg", self.mass_kg, MASS_RANGE_KG.0, MASS_RANGE_KG.1, "kg")?;
        InputError::check_range("duration_s", self.duration_s, DURATION_RANGE_S.0, DURATION_RANGE_S.1, "s")?;
        if self.segments < SEGMENTS_RANGE.0 || self.segments > SEGMENTS_RANGE.1 {
            return Err(InputError::new(
                "segments",
                format!("must be between {} and {}, got {}", SEGMENTS_RANGE.0, SEGMENTS_RANGE.1, self.segments),
            ));
        }
        if let Some(shape) = &self.shape {
            shape.validate()?;
        }
        Ok(())
    }

    pub fn patient(&self) -> Patient {
        Patient { height_cm: self.height_cm, mass_kg: self.mass_kg }
    }

    /// The spinopelvic shape (the reference shape when none was given).
    pub fn shape(&self) -> SpinopelvicShape {
        self.shape.unwrap_or_default()
    }

    pub fn spine(&self) -> SpineCondition {
        SpineCondition { stiffness_factor: self.stiffness_factor, fused: self.fused_levels.clone() }
    }
}

/// Settings of the optimal-control problem. Every number says where it comes from.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StsSettings {
    /// Joint strength u_max per joint (N·m), the normalisation of Eq. (9) and the torque bound.
    pub joint_strength_nm: [f64; N_JOINTS],
    /// Jerk weights wᵢ of Eq. (9) (s⁶).
    pub jerk_weight_s6: [f64; N_JOINTS],
    /// Seat-off instant as a fraction of the motion (0.2–0.7).
    pub seat_off_fraction: f64,
    /// Sitting: ankle dorsiflexion (deg).
    pub sitting_ankle_deg: f64,
    /// Sitting: knee flexion (deg).
    pub sitting_knee_deg: f64,
    /// Sitting: pelvic tilt (deg, posterior positive) of a *normal* spine. With
    /// `passive_sitting_spine` it calibrates the sitting load (see [`crate::sts::sitting_posture`])
    /// and each spine then finds its own sitting tilt; without it, every spine sits at this tilt.
    pub sitting_pelvic_tilt_deg: f64,
    /// Sitting: how far the thorax leans back against its standing reference (deg).
    pub sitting_thorax_recline_deg: f64,
    /// Sitting: the lumbar levels take the angles their passive tissues reach under a common
    /// sitting flexion moment (true), or are left free for the optimiser with the pelvis at
    /// `sitting_pelvic_tilt_deg` for every spine (false, the earlier formulation).
    pub passive_sitting_spine: bool,
    /// Standing: knee flexion (deg).
    pub standing_knee_deg: f64,
    /// Standing: ankle dorsiflexion (deg).
    pub standing_ankle_deg: f64,
    /// Standing: pelvic tilt (deg, posterior positive).
    pub standing_pelvic_tilt_deg: f64,
    /// How far the hip point may sink below its sitting height (m): the seat cushion.
    pub seat_compliance_m: f64,
    /// Collocation method: Hermite–Simpson (true) or trapezoidal (false).
    pub hermite_simpson: bool,
    /// NLP tolerance of the reported solution.
    pub tolerance: f64,
    /// NLP tolerance of the cold phase of a cold solve, which is then polished to `tolerance`
    /// (`SitToStand::solve`): looser, because cold solves at tight tolerances were measured to
    /// stall or wander more often.
    pub cold_tolerance: f64,
    /// NLP iteration limit.
    pub max_iterations: usize,
    /// How the motion is transcribed into an NLP ([`Transcription`]): the paper's coarse
    /// trapezoid (the default) or the mesh-converged configuration. Absent from old JSON (it
    /// reads as [`Transcription::Paper`]) and left out of the JSON when it is the default, so
    /// settings written before it serialise as before.
    #[serde(default, skip_serializing_if = "Transcription::is_paper")]
    pub transcription: Transcription,
    /// A sensitivity setting, off by default: the lumbar levels' ranges of motion shrink with a
    /// stiffness factor above 1, each to the rotation under the moment that brings the factor-1
    /// level to its range ([`crate::spine::range_under_reference_moment`]). Off, the ranges are
    /// the in-vivo ones for every factor, as in the paper's model (docs/activities.md, "A stiff
    /// spine with smaller ranges"). Left out of the JSON when off.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stiffness_scaled_ranges: bool,
}

/// The transcription of the sit-to-stand into an NLP: collocation method, grid split,
/// Hessian approximation and NLP tolerance, chosen together (`build_problem` maps it; the
/// number of segments stays the scenario's).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Transcription {
    /// The paper's: the settings' method (`hermite_simpson`, trapezoidal by default) on a uniform
    /// grid, the Gauss–Newton Hessian, the settings' tolerances (cold 1e-4, polished to 5e-5).
    /// On the default 25 segments the peak hip flexion is about 5.6° and the recommended
    /// anteversion about 2.4° below the converged answer (normal spine, docs/sit-to-stand.md).
    #[default]
    Paper,
    /// Mesh-converged on 25 segments (docs/sit-to-stand.md, "Junctions, and the NLP tolerance"):
    /// Hermite–Simpson, the grid split at seat contact and seat-off into phases
    /// (`CollocationOptions::junctions`), the Gauss–Newton Hessian plus the constraints'
    /// curvature (`HessianMode::GaussNewtonConstraints`), NLP tolerance
    /// [`CONVERGED_NLP_TOLERANCE`] (or the settings' when tighter), one cold run to it.
    Converged,
}

/// The NLP tolerance of [`Transcription::Converged`]: 1e-6 was measured tight enough (the
/// normal spine's peak hip flexion 104.43° on 25 and 50 segments, 104.45–104.47° at 1e-7;
/// 1e-5 is not, 104.32°/104.15°), docs/sit-to-stand.md.
pub const CONVERGED_NLP_TOLERANCE: f64 = 1e-6;

impl Transcription {
    /// Both, in the order the page and the CLI list them.
    pub const ALL: [Transcription; 2] = [Transcription::Paper, Transcription::Converged];

    /// The stable word (its serde name): the request's `motion.mesh`, the CLI's `--mesh`.
    pub fn name(self) -> &'static str {
        match self {
            Transcription::Paper => "paper",
            Transcription::Converged => "converged",
        }
    }

    /// The transcription called `name` (the error names `field` and the accepted words).
    pub fn parse(field: &str, name: &str) -> Result<Transcription, InputError> {
        Transcription::ALL.into_iter().find(|t| t.name() == name.trim()).ok_or_else(|| {
            let words: Vec<&str> = Transcription::ALL.iter().map(|t| t.name()).collect();
            InputError::new(field, format!("must be one of {}, got `{name}`", words.join(", ")))
        })
    }

    pub fn is_paper(&self) -> bool {
        *self == Transcription::Paper
    }
}

/// Accepted thorax recline seated against standing (deg). The default posture's is 1.7° (Endo
/// et al. 2012's ΔPT − ΔLL); a radiograph fit sets it to the patient's ΔPT − ΔLL
/// (`crate::radiograph`), which varies between people by more than the ±10° first accepted here,
/// so ±20°: a guard against a posture no one sits in, not a measured limit.
pub const THORAX_RECLINE_RANGE_DEG: (f64, f64) = (-20.0, 20.0);

/// Trunk extensor strength (N·m): ≈ 250 N·m isometric lumbar extension (order of magnitude of
/// lumbar-extension dynamometry in healthy adults, e.g. Graves et al. 1990; a round value, not
/// read off a table in this session).
pub const TRUNK_EXTENSION_STRENGTH_NM: f64 = 250.0;

/// Joint strengths (N·m), both legs where the model carries both. Magnitudes of maximal
/// voluntary isometric torques in healthy young adults, one leg: ankle plantarflexion ≈ 150,
/// knee extension ≈ 200, hip extension ≈ 200 N·m (order of the values of Anderson et al. 2007,
/// J Biomech 40:3105, and Hussain & Frey-Law 2016 for the ankle; round magnitudes, not read off
/// a table in this session); doubled for the two legs.
///
/// The seven trunk joints (S1–L5 … L1–T12, T6–T5) are driven by one muscle group, the trunk
/// extensors, whose strength [`TRUNK_EXTENSION_STRENGTH_NM`] is measured as one joint. Eq. (9)
/// sums (u/u_max)² over joints, so giving every level the full group strength would count the
/// effort of holding the trunk seven times against once at the hip (the optimum then keeps the
/// trunk upright and tips only the pelvis, peak hip flexion on its 120° bound). Each trunk joint
/// gets u_max = 250·√6 ≈ 612 N·m, so that the six lumbar levels together weigh like one joint
/// of 250 N·m carrying the same moment. A modelling choice for the cost, stated in
/// docs/sit-to-stand.md; not fitted to any result.
pub const DEFAULT_JOINT_STRENGTH_NM: [f64; N_JOINTS] = {
    let t = TRUNK_EXTENSION_STRENGTH_NM * 2.449_489_742_783_178; // √6
    [300.0, 400.0, 400.0, t, t, t, t, t, t, t]
};

/// Knee flexion when seated (deg): 95°, the knee's range of motion in the paper's sit-to-stand
/// (its Table 8, subject 2, the table of its prediction against motion capture), taking the
/// standing knee as straight, as our standing posture does (an assumption: the paper gives no
/// standing knee angle); its stool gave "about 90° knee flexion" (§2.3.2), and the SPEC asks for
/// ≈ 90°. With it the model's peak hip flexion for the normal spine is 98.8° on 25 segments
/// (101.8° on 60), against Table 8's hip range of 98° (`tests/sit_to_stand.rs`, docs/results.md). The knee was 100° (thigh horizontal, no source)
/// before this was compared; the seat is an input of the page and the CLI.
pub const DEFAULT_SITTING_KNEE_DEG: f64 = 95.0;

impl Default for StsSettings {
    /// - strengths [`DEFAULT_JOINT_STRENGTH_NM`];
    /// - jerk weights 1e-5 s⁶ at every joint: a smoothing term, about a third of the optimal
    ///   objective for the normal scenario (its share is in `StsResult::jerk_cost`); 1e-4 made
    ///   the jerk term dominate the torques and the solver slow (docs/sit-to-stand.md);
    /// - seat-off at 40 % of the motion (brief: 35–45 % in STS studies; middle value);
    /// - sitting: shank inclined 10° forward (ankle dorsiflexion 10°, the middle of the three foot
    ///   placements 0°, 10°, 20° of the STS experiment of PMC4122698, J Neurophysiol 2014),
    ///   knee [`DEFAULT_SITTING_KNEE_DEG`] (95°, the knee range of the paper's validated motion,
    ///   its Table 8; its stool gave "about 90°" of knee flexion); pelvic tilt
    ///   13.5° + 18.3° = 31.8°, the standing tilt of the model plus the mean standing-to-sitting
    ///   change of PT of Endo et al. 2012 (J Orthop Sci 17:682, 50 healthy adults: ΔPT +18.3°,
    ///   ΔSS −18.7°, ΔLL −16.6°) for the normal spine; the thorax 1.7° more reclined than
    ///   standing (Endo's ΔPT − |ΔLL| = 18.3° − 16.6°); the lumbar levels at the angles of a common
    ///   sitting flexion moment, calibrated so that the normal spine flexes by 16.6° in all
    ///   (docs/sit-to-stand.md): a stiffer or fused spine flexes less and sits with a less
    ///   reclined pelvis;
    /// - standing: knee 0°, ankle 0° (shank vertical), pelvic tilt 13.5° (Mac-Thiong et al. 2011,
    ///   the model's reference standing tilt), so hip flexion 0;
    /// - seat compliance 1 mm; trapezoidal collocation (Hermite–Simpson converges more slowly
    ///   on this problem, docs/sit-to-stand.md); cold phase at NLP tolerance 1e-4, polished to
    ///   5e-5: the polished peak hip flexion agrees with 1e-8 solves to 0.1° on the eight
    ///   scenarios, the 1e-4 cold one only to 1.5° (docs/sit-to-stand.md, Numerics); 500 iterations.
    fn default() -> Self {
        StsSettings {
            joint_strength_nm: DEFAULT_JOINT_STRENGTH_NM,
            jerk_weight_s6: [1e-5; N_JOINTS],
            seat_off_fraction: 0.4,
            sitting_ankle_deg: 10.0,
            sitting_knee_deg: DEFAULT_SITTING_KNEE_DEG,
            sitting_pelvic_tilt_deg: 13.5 + 18.3,
            sitting_thorax_recline_deg: 18.3 - 16.6,
            passive_sitting_spine: true,
            standing_knee_deg: 0.0,
            standing_ankle_deg: 0.0,
            standing_pelvic_tilt_deg: 13.5,
            seat_compliance_m: 0.001,
            hermite_simpson: false,
            tolerance: 5e-5,
            cold_tolerance: 1e-4,
            max_iterations: 500,
            transcription: Transcription::Paper,
            stiffness_scaled_ranges: false,
        }
    }
}

impl StsSettings {
    /// The default settings with the chair of `sitting_knee_deg` (knee flexion when seated, deg),
    /// validated: what the page and the CLI let a user change.
    pub fn with_sitting_knee(sitting_knee_deg: f64) -> Result<StsSettings, InputError> {
        let s = StsSettings { sitting_knee_deg, ..StsSettings::default() };
        s.validate()?;
        Ok(s)
    }

    /// The NLP tolerance of the reported solution: `tolerance`, or with
    /// [`Transcription::Converged`] at most [`CONVERGED_NLP_TOLERANCE`].
    pub fn nlp_tolerance(&self) -> f64 {
        match self.transcription {
            Transcription::Paper => self.tolerance,
            Transcription::Converged => self.tolerance.min(CONVERGED_NLP_TOLERANCE),
        }
    }

    /// The NLP tolerance of the cold phase of `SitToStand::solve`: `cold_tolerance` (never
    /// below [`Self::nlp_tolerance`]); with [`Transcription::Converged`] the reported tolerance
    /// itself (one cold run, no polish).
    pub fn cold_nlp_tolerance(&self) -> f64 {
        match self.transcription {
            Transcription::Paper => self.cold_tolerance.max(self.tolerance),
            Transcription::Converged => self.nlp_tolerance(),
        }
    }

    pub fn validate(&self) -> Result<(), InputError> {
        for i in 0..N_JOINTS {
            InputError::check_range(&format!("joint_strength_nm[{i}]"), self.joint_strength_nm[i], 1.0, 5000.0, "N·m")?;
            InputError::check_range(&format!("jerk_weight_s6[{i}]"), self.jerk_weight_s6[i], 0.0, 1.0, "s⁶")?;
        }
        InputError::check_range("seat_off_fraction", self.seat_off_fraction, 0.2, 0.7, "")?;
        InputError::check_range("sitting_ankle_deg", self.sitting_ankle_deg, -20.0, 30.0, "deg")?;
        InputError::check_range("sitting_knee_deg", self.sitting_knee_deg, SITTING_KNEE_RANGE_DEG.0, SITTING_KNEE_RANGE_DEG.1, "deg")?;
        InputError::check_range("sitting_pelvic_tilt_deg", self.sitting_pelvic_tilt_deg, 0.0, 60.0, "deg")?;
        let (lo, hi) = THORAX_RECLINE_RANGE_DEG;
        InputError::check_range("sitting_thorax_recline_deg", self.sitting_thorax_recline_deg, lo, hi, "deg")?;
        InputError::check_range("standing_knee_deg", self.standing_knee_deg, -5.0, 20.0, "deg")?;
        InputError::check_range("standing_ankle_deg", self.standing_ankle_deg, -20.0, 20.0, "deg")?;
        InputError::check_range("standing_pelvic_tilt_deg", self.standing_pelvic_tilt_deg, -10.0, 40.0, "deg")?;
        let flexion = self.sitting_pelvic_tilt_deg - self.standing_pelvic_tilt_deg - self.sitting_thorax_recline_deg;
        let max = crate::sts::MAX_SITTING_LUMBAR_FLEXION_DEG;
        // (1e-9: the three settings are in degrees and their difference carries round-off)
        if self.passive_sitting_spine && !(-1e-9..=max + 1e-9).contains(&flexion) {
            return Err(InputError::new(
                "sitting_pelvic_tilt_deg",
                format!(
                    "sitting minus standing pelvic tilt minus the thorax recline is the normal spine's sitting lumbar flexion and must be between 0 and {max} deg, got {flexion:.1}"
                ),
            ));
        }
        InputError::check_range("seat_compliance_m", self.seat_compliance_m, 1e-5, 0.05, "m")?;
        InputError::check_range("tolerance", self.tolerance, 1e-10, 1e-2, "")?;
        InputError::check_range("cold_tolerance", self.cold_tolerance, 1e-10, 1e-2, "")?;
        if self.max_iterations == 0 {
            return Err(InputError::new("max_iterations", "must be at least 1, got 0"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table10_name_builds_a_valid_scenario() {
        for n in SCENARIO_NAMES {
            let s = Scenario::named(n).unwrap();
            s.validate().unwrap();
        }
        assert_eq!(Scenario::named("stiff").unwrap().stiffness_factor, 1.5);
        assert!(Scenario::named("fusion-S1-L5").unwrap().spine().sacrum_involved());
        let e = Scenario::named("fusion-L6").unwrap_err();
        assert_eq!(e.field, "scenario");
        assert!(e.message.contains("normal"));
    }

    #[test]
    fn default_settings_are_valid() {
        StsSettings::default().validate().unwrap();
        let e = StsSettings { seat_off_fraction: 0.9, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "seat_off_fraction");
    }
}
