//! The lumbar spine: passive elements (ligaments, Eq. 1–3; intervertebral discs, Eq. 4–6), the
//! vertebra geometry with ligament insertion points, the functional spine unit (FSU) under a pure
//! moment (Table 7), and the spine condition (stiffness factor, fused levels) of a patient.
//!
//! Sign convention: a spinal joint angle is positive in flexion (the upper vertebra rotates
//! anteriorly relative to the lower one), in radians. The angle passed to
//! [`joint_passive_torque`] is measured from the joint's **neutral posture**, the unloaded
//! equilibrium of its passive elements ([`NEUTRAL_ANGLE_RAD`]): Table 2's ligaments are
//! pretensioned (F_k(0) > 0), so the geometric zero of the insertion points is not unloaded.
//! See `docs/spine.md` for the reading of Table 2.

use crate::error::InputError;
use crate::scalar::Scalar;

pub mod disc;
pub mod fsu;
pub mod geometry;
pub mod ligament;

/// The six lumbar joints that carry discs and ligaments, from caudal to cranial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
pub enum LumbarLevel {
    S1L5,
    L5L4,
    L4L3,
    L3L2,
    L2L1,
    L1T12,
}

impl LumbarLevel {
    pub const ALL: [LumbarLevel; 6] = [
        LumbarLevel::S1L5,
        LumbarLevel::L5L4,
        LumbarLevel::L4L3,
        LumbarLevel::L3L2,
        LumbarLevel::L2L1,
        LumbarLevel::L1T12,
    ];
    /// The levels that may be fused (paper §2.5; L2–L1 added as the spec allows).
    pub const FUSABLE: [LumbarLevel; 5] = [
        LumbarLevel::S1L5,
        LumbarLevel::L5L4,
        LumbarLevel::L4L3,
        LumbarLevel::L3L2,
        LumbarLevel::L2L1,
    ];

    /// The name used in the CLI, JSON and the page: "S1-L5", "L5-L4", …
    pub fn name(self) -> &'static str {
        match self {
            LumbarLevel::S1L5 => "S1-L5",
            LumbarLevel::L5L4 => "L5-L4",
            LumbarLevel::L4L3 => "L4-L3",
            LumbarLevel::L3L2 => "L3-L2",
            LumbarLevel::L2L1 => "L2-L1",
            LumbarLevel::L1T12 => "L1-T12",
        }
    }

    /// Parses a fusable level name; accepts "S1-L5", "S1–L5" (en dash) and "s1l5".
    pub fn parse_fusable(field: &str, s: &str) -> Result<LumbarLevel, InputError> {
        let norm: String = s.trim().chars().filter(|c| c.is_ascii_alphanumeric()).collect::<String>().to_ascii_uppercase();
        for l in LumbarLevel::FUSABLE {
            let n: String = l.name().chars().filter(|c| c.is_ascii_alphanumeric()).collect();
            if n == norm {
                return Ok(l);
            }
        }
        let names: Vec<&str> = LumbarLevel::FUSABLE.iter().map(|l| l.name()).collect();
        Err(InputError::new(field, format!("unknown level `{s}`, expected one of {}", names.join(", "))))
    }

    pub fn index(self) -> usize {
        self as usize
    }
}

/// Bounds of the continuous stiffness factor a user enters (1.0 = Table 2, 1.5 = Table 6): the
/// page's slider, `--stiffness`, the FSU panel.
pub const STIFFNESS_RANGE: (f64, f64) = (1.0, 3.0);

/// Bounds of the stiffness factor the model accepts: [`STIFFNESS_RANGE`] widened below 1 so that
/// a factor fitted to a hypermobile patient's radiographs (`crate::radiograph`) can be
/// represented. The lower limit is where the seated posture stops being identifiable: below it
/// the least mobile level (L1–T12: 8° of flexion, White & Panjabi 1990 via
/// `anthropometry::JOINT_RANGE_DEG`) is pushed to its physiological flexion bound under the
/// common sitting load of `sts::sitting_lumbar_flexion`, and a smaller factor no longer moves it:
/// the ranges of motion, not the factor, then decide the seated posture. 0.6 (to 0.01:
/// `radiograph::fit` tests `the_lower_factor_limit_is_where_a_level_reaches_its_range`); at it the
/// spine flexes 46.6° seated under the load that flexes the normal spine 16.6°, so ΔLL and ΔSS
/// of hypermobile spines (> 30°) are inside.
pub const MODEL_STIFFNESS_RANGE: (f64, f64) = (MIN_MODEL_STIFFNESS_FACTOR, 3.0);
/// See [`MODEL_STIFFNESS_RANGE`].
pub const MIN_MODEL_STIFFNESS_FACTOR: f64 = 0.6;

/// The condition of a patient's spine.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpineCondition {
    /// Multiplies the stiffness parameters a, c (ligaments) and p1, p3 (discs); 1.0 … 3.0.
    pub stiffness_factor: f64,
    /// Fused levels, each held within a 1–2° range of motion around its posture.
    pub fused: Vec<LumbarLevel>,
}

impl Default for SpineCondition {
    /// The normal spine: Table 2 stiffness, nothing fused.
    fn default() -> Self {
        SpineCondition { stiffness_factor: 1.0, fused: Vec::new() }
    }
}

impl SpineCondition {
    pub fn validate(&self) -> Result<(), InputError> {
        InputError::check_range("stiffness_factor", self.stiffness_factor, MODEL_STIFFNESS_RANGE.0, MODEL_STIFFNESS_RANGE.1, "")?;
        for (i, l) in self.fused.iter().enumerate() {
            if !LumbarLevel::FUSABLE.contains(l) {
                return Err(InputError::new(format!("fused_levels[{i}]"), format!("level `{}` cannot be fused", l.name())));
            }
            if self.fused[..i].contains(l) {
                return Err(InputError::new(format!("fused_levels[{i}]"), format!("level `{}` is listed twice", l.name())));
            }
        }
        Ok(())
    }
    /// Whether the sacrum is engaged (S1–L5 among the fused levels).
    pub fn sacrum_involved(&self) -> bool {
        self.fused.contains(&LumbarLevel::S1L5)
    }
    pub fn is_fused(&self, level: LumbarLevel) -> bool {
        self.fused.contains(&level)
    }
}

/// The neutral posture of each joint in [`LumbarLevel::ALL`] order: the angle (rad, from the
/// geometric zero of [`geometry::level_geometry`]; negative = extension) at which disc and
/// ligaments are in equilibrium with no load. It does not depend on the stiffness factor (every
/// elastic term is proportional to it). Checked by `neutral_angles_are_unloaded_equilibria`.
pub const NEUTRAL_ANGLE_RAD: [f64; 6] = [
    -7.31235298092368091e-2, // S1–L5
    -7.34628406531168121e-2, // L5–L4
    -7.34597396300949446e-2, // L4–L3
    -7.31202109648374510e-2, // L3–L2
    -7.27646248130233708e-2, // L2–L1
    -7.20093227203521258e-2, // L1–T12
];

/// The passive torques of one joint, split by element (N·m, flexion positive; resisting).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassiveTorques<S> {
    /// Disc, Eq. (4)–(6).
    pub disc: S,
    /// Ligaments, Eq. (1)–(3), in [`ligament::Ligament::ALL`] order, each about the COR.
    pub ligaments: [S; 6],
}

impl<S: Scalar> PassiveTorques<S> {
    pub fn total(&self) -> S {
        let mut t = self.disc;
        for l in self.ligaments {
            t += l;
        }
        t
    }
}

/// Passive torques of `level` at `theta_rad` measured from the **geometric zero** (not the
/// neutral posture), rate `rate_rad_s`, stiffness factor `stiffness_factor`.
pub fn passive_torques_geometric<S: Scalar>(level: LumbarLevel, theta_rad: S, rate_rad_s: S, stiffness_factor: f64) -> PassiveTorques<S> {
    passive_torques_with(level, theta_rad, rate_rad_s, stiffness_factor, None)
}

/// [`passive_torques`] with the slack clamps of the ligaments that can go slack smoothed over
/// `slack_width_n` (N, [`ligament::ligament_force_smoothed`]): the ligament law of the
/// optimal-control problem (`crate::sts::problem::smooth_passive_torques`).
pub fn passive_torques_smoothed<S: Scalar>(level: LumbarLevel, angle_rad: S, rate_rad_s: S, stiffness_factor: f64, slack_width_n: f64) -> PassiveTorques<S> {
    passive_torques_with(level, angle_rad + NEUTRAL_ANGLE_RAD[level.index()], rate_rad_s, stiffness_factor, Some(slack_width_n))
}

/// [`passive_torques_geometric`], its ligaments' slack clamps exact (`None`) or smoothed.
fn passive_torques_with<S: Scalar>(level: LumbarLevel, theta_rad: S, rate_rad_s: S, stiffness_factor: f64, slack_width_n: Option<f64>) -> PassiveTorques<S> {
    let g = geometry::level_geometry(level);
    let mut ligaments = [S::zero(); 6];
    let (sin, cos) = (theta_rad.sin(), theta_rad.cos());
    for (slot, path) in ligaments.iter_mut().zip(g.paths.iter()) {
        let p = path.ligament.params().scaled(stiffness_factor);
        let geometry::Stretch { upper_mm: u, lower_to_upper_mm: [dx, dy], length_mm: len, elongation_mm: elongation, dlength_dtheta_mm } = path.stretched(sin, cos);
        let rate = dlength_dtheta_mm * rate_rad_s; // mm/s
        let force = match slack_width_n {
            None => ligament::ligament_force(&p, elongation, rate),
            Some(w) => ligament::ligament_force_smoothed(&p, elongation, rate, w),
        };
        // Force on the upper vertebra, from its insertion toward the lower one: −F·(dx, dy)/len.
        // Moment about z (N·mm) = u × f; the flexion component is its negative.
        let fx = -(force * dx) / len;
        let fy = -(force * dy) / len;
        let m_z = u[0] * fy - u[1] * fx;
        *slot = m_z * (-1.0 / 1000.0);
    }
    PassiveTorques { disc: -disc::disc_torque(theta_rad, rate_rad_s, stiffness_factor), ligaments }
}

/// The elastic force F_k (N, Eq. 2) of each of `level`'s ligaments that can go slack (c < 0 in
/// Table 2: ALL, PLL, CL), in the order of [`geometry::LevelGeometry::paths`], at `angle_rad`
/// from the neutral posture (the model's joint angle) on a spine of `stiffness_factor`. Where one
/// of them is 0 the model's tension-only law has its kink (docs/sit-to-stand.md, "The ligaments'
/// slack point").
pub fn slack_able_elastic_forces(level: LumbarLevel, angle_rad: f64, stiffness_factor: f64) -> Vec<(ligament::Ligament, f64)> {
    let theta = angle_rad + NEUTRAL_ANGLE_RAD[level.index()];
    geometry::level_geometry(level)
        .paths
        .iter()
        .filter_map(|path| {
            let p = path.ligament.params().scaled(stiffness_factor);
            p.can_go_slack().then(|| (path.ligament, ligament::elastic_force(&p, path.elongation_mm(theta))))
        })
        .collect()
}

/// Passive torques of `level` at `angle_rad` from the neutral posture (see [`joint_passive_torque`]).
pub fn passive_torques<S: Scalar>(level: LumbarLevel, angle_rad: S, rate_rad_s: S, stiffness_factor: f64) -> PassiveTorques<S> {
    passive_torques_geometric(level, angle_rad + NEUTRAL_ANGLE_RAD[level.index()], rate_rad_s, stiffness_factor)
}

/// Passive flexion torque (N·m, resisting: negative when the joint is flexed) of all the passive
/// elements of one lumbar joint at angle `angle_rad` (flexion positive) and rate `rate_rad_s`.
///
/// This is the function the multibody model calls at every lumbar joint. `angle_rad` is measured
/// from the neutral posture [`NEUTRAL_ANGLE_RAD`] (so the elastic torque is zero at 0); the sum
/// of the disc (Eq. 4–6) and the six ligaments (Eq. 1–3) with their moment arms about the centre
/// of rotation. `stiffness_factor` multiplies a, c, p1, p3 (1.0 = Table 2, 1.5 = Table 6); it is
/// not validated here (see [`SpineCondition::validate`]). No allocation.
pub fn joint_passive_torque<S: Scalar>(level: LumbarLevel, angle_rad: S, rate_rad_s: S, stiffness_factor: f64) -> S {
    passive_torques(level, angle_rad, rate_rad_s, stiffness_factor).total()
}

/// The end of `level`'s range at stiffness factor `k` when a range is read as the rotation under
/// a fixed moment: the angle (rad, from the neutral posture; the side of `bound_rad`) at which the
/// factor-`k` unit carries the elastic moment that the factor-1 unit carries at `bound_rad`. In
/// vitro ranges of motion are measured that way, under a set moment (e.g. Panjabi's pure-moment
/// protocol); the model's ranges (`JOINT_RANGE_DEG`, White & Panjabi 1990) are in vivo and do not
/// depend on the factor. Used only by [`crate::sts::StsSettings::stiffness_scaled_ranges`], a
/// sensitivity setting (docs/activities.md). For `k` ≤ 1 it returns `bound_rad` (the ranges are
/// not widened).
pub fn range_under_reference_moment(level: LumbarLevel, bound_rad: f64, k: f64) -> f64 {
    if k <= 1.0 || bound_rad == 0.0 {
        return bound_rad;
    }
    let reference: f64 = joint_passive_torque(level, bound_rad, 0.0, 1.0);
    // the elastic torque falls monotonically with the angle (a stable joint) and is k times the
    // factor-1 torque, so for k > 1 it reaches `reference` between the neutral posture and the bound
    let (lo, hi) = if bound_rad < 0.0 { (bound_rad, 0.0) } else { (0.0, bound_rad) };
    bisect(lo, hi, |x| joint_passive_torque::<f64>(level, x, 0.0, k) - reference)
}

/// Computes the neutral posture of `level` (rad from the geometric zero) by bisection of the
/// elastic torque on [−0.5, 0.5] rad; the source of [`NEUTRAL_ANGLE_RAD`].
pub fn compute_neutral_angle(level: LumbarLevel) -> f64 {
    // the torque is decreasing (a stable joint): positive in extension, negative in flexion
    bisect(-0.5, 0.5, |x| passive_torques_geometric(level, x, 0.0, 1.0).total())
}

/// A root of the monotone `f` on [lo, hi] by bisection (f(lo) and f(hi) of opposite signs, or
/// the end where |f| is smaller): 100 halvings, past the resolution of an f64 on any bracket
/// this crate uses. Also the sitting calibration's solver (`crate::sts::sitting_lumbar_flexion`).
pub(crate) fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let rising = f(hi) > f(lo);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            // the bracket is two neighbouring floats: further halvings change nothing
            break;
        }
        if (f(mid) > 0.0) == rising {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}
