//! The 10-DoF sagittal skeletal model (paper §2.3, Table 3, Eq. 7) and its dynamics.
//!
//! A serial chain rooted at the fixed feet: 10 revolute joints about z, in this order (the index
//! is the generalised coordinate):
//!
//! | q | joint | child body | positive | child z-rotation relative to parent |
//! |---|-------|------------|----------|-------------------------------------|
//! | 0 | ankle | shanks | dorsiflexion | `−q0` |
//! | 1 | knee | thighs | flexion | `+q1` |
//! | 2 | hip | pelvis | flexion (thigh relative to pelvis) | `PT_ref − q2` |
//! | 3 | S1–L5 | L5 | flexion | `−PI + λ(S1–L5) − q3` |
//! | 4…8 | L5–L4 … L1–T12 | L4, L3, L2, L1, thorax | flexion | `λ(level) − q` |
//! | 9 | T6–T5 | upper trunk (T5–head, arms) | flexion | `−κ/2 − q9` |
//!
//! with PT_ref the standing pelvic tilt, PI the pelvic incidence, λ the neutral segmental
//! lordosis and κ the thorax kyphosis (see [`anthropometry`]). Frames: x anterior, y superior,
//! z = x × y; a positive z-rotation turns +x toward +y. Angles in radians, lengths in metres.
//!
//! Algorithms are free functions over a constant [`Model`] ([`dynamics`]): `kinematics`,
//! `inverse_dynamics` (recursive Newton–Euler), `mass_matrix` (composite rigid body),
//! `bias_forces`, `forward_dynamics`, `passive_torques`, `ground_reaction`, and
//! `residual_jacobian` (exact first derivatives by dual numbers). All are generic over
//! [`crate::scalar::Scalar`] where derivatives are needed, and allocate nothing.

pub mod anthropometry;
pub mod dynamics;

pub use dynamics::{
    bias_forces, forward_dynamics, gravity_forces, ground_reaction, inverse_dynamics, kinematics,
    kinetic_energy, mass_matrix, mass_matrix_generic, passive_torques, point_dynamics, potential_energy, residual,
    residual_jacobian, GroundReaction, Kinematics, PointDynamics, ResidualJacobian,
};

use crate::error::InputError;
use crate::spine::{LumbarLevel, SpineCondition};
use anthropometry as a;

/// Number of joints (generalised coordinates) and of moving bodies.
pub const N_JOINTS: usize = 10;

/// Joint names in the order of the generalised coordinates.
pub const JOINT_NAMES: [&str; N_JOINTS] =
    ["ankle", "knee", "hip", "S1-L5", "L5-L4", "L4-L3", "L3-L2", "L2-L1", "L1-T12", "T6-T5"];

/// What a positive angle means at each joint (ISB).
pub const JOINT_POSITIVE: [&str; N_JOINTS] = [
    "dorsiflexion",
    "flexion",
    "flexion (thigh relative to pelvis)",
    "flexion",
    "flexion",
    "flexion",
    "flexion",
    "flexion",
    "flexion",
    "flexion",
];

/// Index of the first lumbar joint (S1–L5); the six lumbar joints are `3..9`.
pub const FIRST_LUMBAR_JOINT: usize = 3;

/// The six lumbar levels' ranges of motion (rad, (lower, upper), in [`LumbarLevel::ALL`] order)
/// at stiffness factor `k` when a range is read under a reference moment: each end of the
/// in-vivo range of [`anthropometry::JOINT_RANGE_DEG`] moved by
/// [`crate::spine::range_under_reference_moment`] (unchanged for `k` ≤ 1). The ranges of
/// [`crate::sts::StsSettings::stiffness_scaled_ranges`].
pub fn lumbar_ranges_under_reference_moment(k: f64) -> [(f64, f64); 6] {
    std::array::from_fn(|i| {
        let (lo, hi) = a::JOINT_RANGE_DEG[FIRST_LUMBAR_JOINT + i];
        let level = LumbarLevel::ALL[i];
        (
            crate::spine::range_under_reference_moment(level, lo.to_radians(), k),
            crate::spine::range_under_reference_moment(level, hi.to_radians(), k),
        )
    })
}

/// A patient: height and body mass.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Patient {
    /// Standing height (cm), 100–230.
    pub height_cm: f64,
    /// Body mass (kg), 20–250.
    pub mass_kg: f64,
}

impl Default for Patient {
    /// Participant 2 of the paper (Table 3, Table 4): 176 cm, 61.62 kg.
    fn default() -> Self {
        Patient { height_cm: a::DEFAULT_HEIGHT_CM, mass_kg: a::DEFAULT_MASS_KG }
    }
}

/// Accepted patient height (cm).
pub const HEIGHT_RANGE_CM: (f64, f64) = (100.0, 230.0);
/// Accepted patient mass (kg).
pub const MASS_RANGE_KG: (f64, f64) = (20.0, 250.0);

impl Patient {
    /// Rejects heights outside 100–230 cm and masses outside 20–250 kg (and NaN).
    pub fn validate(&self) -> Result<(), InputError> {
        InputError::check_range("height_cm", self.height_cm, HEIGHT_RANGE_CM.0, HEIGHT_RANGE_CM.1, "cm")?;
        InputError::check_range("mass_kg", self.mass_kg, MASS_RANGE_KG.0, MASS_RANGE_KG.1, "kg")
    }
}

/// The spinopelvic shape of a patient (degrees): what the lateral radiographs give the model.
/// The default is the model's reference shape (Mac-Thiong et al. 2011 means; `anthropometry`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpinopelvicShape {
    /// Pelvic incidence PI (deg): the angle between the S1 endplate's normal and the line from
    /// the hip axis to the endplate's midpoint.
    pub pelvic_incidence_deg: f64,
    /// Pelvic tilt of the standing reference (deg, posterior positive): hip flexion 0 with a
    /// vertical thigh, and the frame of the radiographic cup angles.
    pub standing_pelvic_tilt_deg: f64,
    /// Lumbar lordosis of the neutral (standing) spine, S1 to the lower endplate of T12 (deg):
    /// the neutral segmental lordosis of `anthropometry` scaled level by level to this total.
    pub standing_lordosis_deg: f64,
}

/// Accepted pelvic incidence (deg): wider than the span of adult pelvises (Mac-Thiong et al.
/// 2011, 709 asymptomatic adults: mean ± 2 SD = 32°–74°, `anthropometry`), so that only an
/// impossible value is refused.
pub const PELVIC_INCIDENCE_RANGE_DEG: (f64, f64) = (20.0, 100.0);
/// Accepted reference standing pelvic tilt (deg), the range of `StsSettings::standing_pelvic_tilt_deg`.
pub const STANDING_PELVIC_TILT_RANGE_DEG: (f64, f64) = (-10.0, 40.0);
/// Accepted standing lumbar lordosis L1–S1 (deg): a flat back (0°) to a lordosis far deeper than
/// the model's 60° reference; only an impossible value is refused.
pub const STANDING_LORDOSIS_RANGE_DEG: (f64, f64) = (0.0, 100.0);

impl Default for SpinopelvicShape {
    /// PI 53°, standing PT 13.5°, LL 60° (`anthropometry`).
    fn default() -> Self {
        SpinopelvicShape {
            pelvic_incidence_deg: a::PELVIC_INCIDENCE_DEG,
            standing_pelvic_tilt_deg: a::STANDING_PELVIC_TILT_DEG,
            standing_lordosis_deg: a::NEUTRAL_LORDOSIS_DEG.iter().sum(),
        }
    }
}

impl SpinopelvicShape {
    pub fn validate(&self) -> Result<(), InputError> {
        let (lo, hi) = PELVIC_INCIDENCE_RANGE_DEG;
        InputError::check_range("pi_deg", self.pelvic_incidence_deg, lo, hi, "deg")?;
        let (lo, hi) = STANDING_PELVIC_TILT_RANGE_DEG;
        InputError::check_range("pt_standing_deg", self.standing_pelvic_tilt_deg, lo, hi, "deg")?;
        let (lo, hi) = STANDING_LORDOSIS_RANGE_DEG;
        InputError::check_range("ll_standing_deg", self.standing_lordosis_deg, lo, hi, "deg")
    }

    /// The neutral segmental lordosis S1–L5 … L1–T12 (deg): `anthropometry`'s, scaled to
    /// [`SpinopelvicShape::standing_lordosis_deg`] (exactly `anthropometry`'s for the default).
    pub fn neutral_lordosis_deg(&self) -> [f64; 6] {
        let total: f64 = a::NEUTRAL_LORDOSIS_DEG.iter().sum();
        if self.standing_lordosis_deg == total {
            return a::NEUTRAL_LORDOSIS_DEG;
        }
        a::NEUTRAL_LORDOSIS_DEG.map(|l| l * self.standing_lordosis_deg / total)
    }
}

/// One rigid body of the chain, described in its own frame (origin at its proximal joint, the
/// joint nearer the feet).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub name: &'static str,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Moment of inertia about z through the segment's COM (kg·m²).
    pub inertia_kg_m2: f64,
    /// COM in the body frame (m), from the proximal joint.
    pub com_m: [f64; 2],
    /// The distal joint in the body frame (m); for the last body, the vertex of the head.
    pub tip_m: [f64; 2],
}

impl Segment {
    /// Distance from the proximal joint to the distal joint (m).
    pub fn length_m(&self) -> f64 {
        (self.tip_m[0].powi(2) + self.tip_m[1].powi(2)).sqrt()
    }
}

/// The feet: fixed to the ground, not part of the moving chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feet {
    /// Both feet (kg).
    pub mass_kg: f64,
    /// COM of the feet relative to the ankle (m).
    pub com_m: [f64; 2],
    /// Heel and toe tip x relative to the ankle (m): the centre of pressure must lie between.
    pub heel_x_m: f64,
    pub toe_x_m: f64,
    /// Height of the ankle joint above the floor (m).
    pub ankle_height_m: f64,
}

/// The constant description of one patient's skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub patient: Patient,
    pub spine: SpineCondition,
    /// Bodies 0…9: shanks (both), thighs (both), pelvis, L5, L4, L3, L2, L1, thorax (T12–T6),
    /// upper trunk (T5–head with the arms).
    pub segments: [Segment; N_JOINTS],
    /// Child z-rotation relative to parent = `joint_offset_rad[i] + joint_sign[i]·q[i]`.
    pub joint_sign: [f64; N_JOINTS],
    pub joint_offset_rad: [f64; N_JOINTS],
    pub feet: Feet,
    /// Gravity magnitude (m/s²), along −y.
    pub gravity_m_s2: f64,
    /// Pelvic incidence (rad).
    pub pelvic_incidence_rad: f64,
    /// Neutral segmental lordosis of the lumbar joints S1–L5 … L1–T12 (rad).
    pub neutral_lordosis_rad: [f64; 6],
}

impl Model {
    /// Builds the model of `patient` with `spine` (the default patient reproduces Table 3).
    ///
    /// Masses: Table 3 for the default patient, both legs (twice shank and thigh), the L1–T6 row
    /// split between L1 and the thorax, the feet by de Leva's fraction (fixed, in the ground
    /// reaction only), the rest (the arms, 4.21 kg for the default) riding with the upper trunk.
    /// Other patients: shank and thigh mass scaled by the Zatsiorsky–Seluyanov regression ratio,
    /// trunk, arms and feet by mass fraction, then all normalised to the body mass; inertias
    /// scale as mass × height².
    pub fn new(patient: &Patient, spine: &SpineCondition) -> Result<Model, InputError> {
        Model::with_shape(patient, spine, &SpinopelvicShape::default())
    }

    /// [`Model::new`] with the patient's own spinopelvic shape: the pelvic incidence sets the S1
    /// endplate's orientation against the hip → S1 line (the S1–L5 joint's place and the L5
    /// offset), the standing pelvic tilt is the pelvis's reference (hip flexion 0 with a vertical
    /// thigh), and the neutral lordosis is scaled, level by level, to the standing lordosis.
    /// The default shape gives [`Model::new`] bit for bit.
    pub fn with_shape(patient: &Patient, spine: &SpineCondition, shape: &SpinopelvicShape) -> Result<Model, InputError> {
        patient.validate()?;
        shape.validate()?;
        spine.validate()?;
        let bm = patient.mass_kg;
        let h_m = patient.height_cm / 100.0;
        let s_leva = h_m * 1000.0 / a::DE_LEVA_STATURE_MM; // de Leva lengths (mm → m, scaled)
        let s_spine = h_m / a::SPINE_REFERENCE_HEIGHT_M;
        let m_ratio = bm / a::DEFAULT_MASS_KG;
        let h_ratio2 = (patient.height_cm / a::DEFAULT_HEIGHT_CM).powi(2);

        // --- masses (kg) before normalisation
        let reg = |b: [f64; 3]| {
            a::regression(b, bm, patient.height_cm) / a::regression(b, a::DEFAULT_MASS_KG, a::DEFAULT_HEIGHT_CM)
        };
        let m_shanks = 2.0 * a::TABLE3_SHANK.mass_kg * reg(a::ZS_SHANK_MASS);
        let m_thighs = 2.0 * a::TABLE3_THIGH.mass_kg * reg(a::ZS_THIGH_MASS);
        let trunk_rows = [
            a::TABLE3_PELVIS,
            a::TABLE3_L5,
            a::TABLE3_L4,
            a::TABLE3_L3,
            a::TABLE3_L2,
            a::SPLIT_L1,
            a::TableRow {
                mass_kg: a::TABLE3_L1_T6.mass_kg - a::SPLIT_L1.mass_kg,
                inertia_kg_m2: a::TABLE3_L1_T6.inertia_kg_m2 - a::SPLIT_L1.inertia_kg_m2,
            },
            a::TABLE3_T6_HEAD,
        ];
        let m_feet = 2.0 * a::FOOT_MASS_FRACTION * bm;
        let default_listed: f64 = 2.0 * (a::TABLE3_SHANK.mass_kg + a::TABLE3_THIGH.mass_kg)
            + trunk_rows.iter().map(|r| r.mass_kg).sum::<f64>()
            + 2.0 * a::FOOT_MASS_FRACTION * a::DEFAULT_MASS_KG;
        let arms_fraction = (a::DEFAULT_MASS_KG - default_listed) / a::DEFAULT_MASS_KG;
        let m_arms = arms_fraction * bm;
        let m_trunk: Vec<f64> = trunk_rows.iter().map(|r| r.mass_kg * m_ratio).collect();
        let total = m_shanks + m_thighs + m_trunk.iter().sum::<f64>() + m_feet + m_arms;
        let norm = bm / total; // exactly 1 for the default patient
        // Inertia of a body scales as mass × length²; `mass_scale` is patient mass / Table 3 mass.
        let inertia = |row: a::TableRow, mass_scale: f64| row.inertia_kg_m2 * mass_scale * h_ratio2;

        // --- geometry (m)
        let l_shank = a::DE_LEVA_SHANK_MM * s_leva / 1000.0;
        let l_thigh = a::DE_LEVA_THIGH_MM * s_leva / 1000.0;
        let pi_rad = shape.pelvic_incidence_deg.to_radians();
        let pt_ref = shape.standing_pelvic_tilt_deg.to_radians();
        let disc: [f64; 6] = a::DISC_HEIGHT_M.map(|d| d * s_spine);
        let body_h = a::LUMBAR_BODY_HEIGHT_M * s_spine;
        let r_pelvis = a::PELVIC_RADIUS_M * s_spine;
        let kyph = a::THORAX_KYPHOSIS_DEG.to_radians();

        let mut segments = [Segment { name: "", mass_kg: 0.0, inertia_kg_m2: 0.0, com_m: [0.0; 2], tip_m: [0.0; 2] }; N_JOINTS];
        let ms = m_shanks * norm;
        segments[0] = Segment {
            name: "shanks",
            mass_kg: ms,
            inertia_kg_m2: inertia(a::TABLE3_SHANK, ms / (2.0 * a::TABLE3_SHANK.mass_kg)) * 2.0,
            com_m: [0.0, l_shank * (1.0 - a::DE_LEVA_SHANK_COM_FROM_KNEE)],
            tip_m: [0.0, l_shank],
        };
        let mt = m_thighs * norm;
        segments[1] = Segment {
            name: "thighs",
            mass_kg: mt,
            inertia_kg_m2: inertia(a::TABLE3_THIGH, mt / (2.0 * a::TABLE3_THIGH.mass_kg)) * 2.0,
            com_m: [0.0, l_thigh * (1.0 - a::DE_LEVA_THIGH_COM_FROM_HIP)],
            tip_m: [0.0, l_thigh],
        };
        // Pelvis frame: y from the hip axis to the middle of the S1 endplate. The endplate normal
        // is y turned anteriorly by PI; the S1–L5 joint sits at the centre of the L5–S1 disc.
        let pelvis_com_h = a::DE_LEVA_LOWER_TRUNK_MM * (1.0 - a::DE_LEVA_LOWER_TRUNK_COM_FROM_TOP) * s_leva / 1000.0;
        let mp = trunk_rows[0].mass_kg * m_ratio * norm;
        segments[2] = Segment {
            name: "pelvis",
            mass_kg: mp,
            inertia_kg_m2: inertia(trunk_rows[0], mp / trunk_rows[0].mass_kg),
            // directly above the hip axis when the pelvis is at its standing tilt
            com_m: [pelvis_com_h * pt_ref.sin(), pelvis_com_h * pt_ref.cos()],
            tip_m: [pi_rad.sin() * disc[0] / 2.0, r_pelvis + pi_rad.cos() * disc[0] / 2.0],
        };
        let lumbar_names = ["L5", "L4", "L3", "L2", "L1"];
        for k in 0..5 {
            let row = trunk_rows[1 + k];
            let m = row.mass_kg * m_ratio * norm;
            let below = disc[k] / 2.0;
            let above = disc[k + 1] / 2.0;
            segments[3 + k] = Segment {
                name: lumbar_names[k],
                mass_kg: m,
                inertia_kg_m2: inertia(row, m / row.mass_kg),
                com_m: [a::LUMBAR_SLICE_COM_ANTERIOR_M * s_spine, below + body_h / 2.0],
                tip_m: [0.0, below + body_h + above],
            };
        }
        // Thorax: frame of T12 (y normal to its lower endplate); the chord to the T6–T5 joint
        // leans anteriorly by half the kyphosis.
        let row = trunk_rows[6];
        let mth = row.mass_kg * m_ratio * norm;
        let chord = disc[5] / 2.0 + a::THORAX_LENGTH_M * s_spine;
        let (sh, ch) = (kyph / 2.0).sin_cos();
        let tip = [sh * chord, ch * chord];
        let ant = a::THORAX_COM_ANTERIOR_M * s_spine;
        segments[8] = Segment {
            name: "thorax",
            mass_kg: mth,
            inertia_kg_m2: inertia(row, mth / row.mass_kg),
            com_m: [tip[0] / 2.0 + ant * ch, tip[1] / 2.0 - ant * sh],
            tip_m: tip,
        };
        // Upper trunk (T5 to the vertex) with the arms folded on the chest.
        let row = trunk_rows[7];
        let mut_ = row.mass_kg * m_ratio * norm;
        let l_upper = a::UPPER_THORACIC_LENGTH_M * s_spine;
        let l_head = a::DE_LEVA_HEAD_MM * s_leva / 1000.0;
        let head_share = (a::DE_LEVA_HEAD_MASS_FRACTION * a::DEFAULT_MASS_KG / a::TABLE3_T6_HEAD.mass_kg).min(1.0);
        let head_y = l_upper + l_head * (1.0 - a::DE_LEVA_HEAD_COM_FROM_VERTEX);
        let body_com = [0.0, head_share * head_y + (1.0 - head_share) * l_upper / 2.0];
        let ma = m_arms * norm;
        let arms_com = [a::ARMS_COM_ANTERIOR_M * s_spine, a::ARMS_COM_ABOVE_M * s_spine];
        let m_sum = mut_ + ma;
        let com = [
            (mut_ * body_com[0] + ma * arms_com[0]) / m_sum,
            (mut_ * body_com[1] + ma * arms_com[1]) / m_sum,
        ];
        let d2 = |p: [f64; 2]| (p[0] - com[0]).powi(2) + (p[1] - com[1]).powi(2);
        segments[9] = Segment {
            name: "upper_trunk",
            mass_kg: m_sum,
            // Table 3 I_z about the trunk's own COM, plus the arms as a point mass (parallel axes)
            inertia_kg_m2: inertia(row, mut_ / row.mass_kg) + mut_ * d2(body_com) + ma * d2(arms_com),
            com_m: com,
            tip_m: [0.0, l_upper + l_head],
        };

        let lordosis: [f64; 6] = shape.neutral_lordosis_deg().map(f64::to_radians);
        let joint_sign = [-1.0, 1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0];
        let mut joint_offset_rad = [0.0; N_JOINTS];
        joint_offset_rad[2] = pt_ref;
        joint_offset_rad[3..9].copy_from_slice(&lordosis);
        joint_offset_rad[3] -= pi_rad;
        joint_offset_rad[9] = -kyph / 2.0;

        let l_foot = a::DE_LEVA_FOOT_MM * s_leva / 1000.0;
        let heel = -a::ANKLE_FROM_HEEL_FRACTION * l_foot;
        let ankle_h = a::WINTER_ANKLE_HEIGHT_FRACTION * h_m;
        let feet = Feet {
            mass_kg: m_feet * norm,
            com_m: [heel + a::DE_LEVA_FOOT_COM_FROM_HEEL * l_foot, -ankle_h / 2.0],
            heel_x_m: heel,
            toe_x_m: heel + l_foot,
            ankle_height_m: ankle_h,
        };

        Ok(Model {
            patient: *patient,
            spine: spine.clone(),
            segments,
            joint_sign,
            joint_offset_rad,
            feet,
            gravity_m_s2: a::GRAVITY_M_S2,
            pelvic_incidence_rad: pi_rad,
            neutral_lordosis_rad: lordosis,
        })
    }

    /// The default patient with a normal spine.
    pub fn default_patient() -> Model {
        Model::new(&Patient::default(), &SpineCondition::default()).expect("the default patient is valid")
    }

    /// Total mass of the model, feet included (kg).
    pub fn total_mass_kg(&self) -> f64 {
        self.segments.iter().map(|s| s.mass_kg).sum::<f64>() + self.feet.mass_kg
    }

    /// Joint bounds (rad), (lower, upper) per generalised coordinate: the physiological range of
    /// motion of [`anthropometry::JOINT_RANGE_DEG`]; a fused lumbar level is limited to
    /// ±[`anthropometry::FUSED_HALF_RANGE_DEG`] around its neutral angle (q = 0). A caller that
    /// fuses a level in another posture re-centres that range.
    pub fn joint_bounds(&self) -> [(f64, f64); N_JOINTS] {
        let mut b = a::JOINT_RANGE_DEG.map(|(lo, hi)| (lo.to_radians(), hi.to_radians()));
        for (k, level) in LumbarLevel::ALL.iter().enumerate() {
            if self.spine.is_fused(*level) {
                let h = a::FUSED_HALF_RANGE_DEG.to_radians();
                b[FIRST_LUMBAR_JOINT + k] = (-h, h);
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::approx_constant)] // 6.28 kg is Table 3, not 2π
    fn default_patient_reproduces_table3() {
        let m = Model::default_patient();
        assert!((m.total_mass_kg() - 61.62).abs() < 1e-9);
        assert!((m.segments[0].mass_kg - 2.0 * 5.22).abs() < 1e-9);
        assert!((m.segments[1].mass_kg - 2.0 * 6.28).abs() < 1e-9);
        assert!((m.segments[2].mass_kg - 7.84).abs() < 1e-9);
        assert!((m.segments[2].inertia_kg_m2 - 0.0060).abs() < 1e-12);
        assert!((m.segments[7].mass_kg + m.segments[8].mass_kg - 8.62).abs() < 1e-9);
    }

    #[test]
    fn bad_patients_are_rejected_with_value_and_range() {
        // the ends of each range are accepted, just outside is refused naming the range held in
        // the constant (the message is what the user reads; the numbers are the constant's)
        let (hlo, hhi) = HEIGHT_RANGE_CM;
        let (mlo, mhi) = MASS_RANGE_KG;
        for (h, m) in [(hlo, mlo), (hhi, mhi)] {
            Patient { height_cm: h, mass_kg: m }.validate().unwrap();
        }
        let below = hlo - 0.5;
        let e = Patient { height_cm: below, mass_kg: 60.0 }.validate().unwrap_err();
        assert_eq!(e.to_string(), format!("`height_cm`: must be between {hlo} and {hhi} cm, got {below}"));
        let e = Patient { height_cm: 170.0, mass_kg: mhi + 0.5 }.validate().unwrap_err();
        assert_eq!(e.field, "mass_kg");
        let e = Patient { height_cm: 170.0, mass_kg: f64::NAN }.validate().unwrap_err();
        assert!(e.to_string().contains("mass_kg") && e.to_string().contains(&format!("{mlo} and {mhi} kg")));
    }

    #[test]
    fn fused_levels_get_a_narrow_range() {
        // SPEC: a fused level is limited to 1–2° of motion around its posture; an unfused one
        // keeps its physiological range (White & Panjabi 1990: 12–17° per lumbar level)
        let spine = SpineCondition { stiffness_factor: 1.0, fused: vec![LumbarLevel::L4L3] };
        let m = Model::new(&Patient::default(), &spine).unwrap();
        let b = m.joint_bounds();
        let fused_deg = (b[5].1 - b[5].0).to_degrees();
        assert!((1.0..=2.0).contains(&fused_deg), "{fused_deg}°");
        assert!(b[5].0 < 0.0 && b[5].1 > 0.0, "around the posture (q = 0)");
        assert!(b[4].1 - b[4].0 > 10f64.to_radians());
    }
}
