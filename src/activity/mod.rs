//! Activities beyond the sit-to-stand: other daily motions in which a hip impinges, each
//! *predicted* by the same 10-DoF model with the same spine and solved by the same collocation
//! engine as the sit-to-stand ([`crate::sts`]), with its own boundary postures and task rows
//! (no motion capture). See `docs/activities.md` for every task setting and its source.
//!
//! - `sit-to-stand`: the paper's motion ([`crate::sts::build_problem`]).
//! - `stand-to-sit`: its own problem (not a replay): quiet standing at rest → the sitting posture
//!   at rest, the seat carrying weight (and holding the hip point) from seat contact on.
//! - `seated-reach`: relaxed sitting → the hands within reach of the floor beside the feet, held
//!   over the middle of the motion → relaxed sitting; the seat loaded throughout.
//! - `pick-up`: quiet standing → the hands at an object on the floor in front of the toes, knees
//!   free to bend (stoop or squat is the optimiser's choice) → quiet standing; no seat.
//! - `low-chair`: the sit-to-stand from a lower seat ([`TaskSettings::low_chair_knee_deg`]).
//!
//! The model has no arms (their mass rides folded on the upper trunk, `docs/model.md`): the hands
//! are a shoulder point fixed in the upper trunk plus a free arm of anthropometric length
//! ([`crate::sts::problem::ReachTask`]). Every activity is solved by [`SitToStand`] with its own
//! problem builder, so it gets the same cold attempt, grid continuation, polish and warm starts,
//! and the same checks (forward-dynamics replay, centre of pressure, fused levels).

pub mod cup;
pub mod table;
pub mod view;

use crate::collocation::{Guess, OcpProblem};
use crate::error::InputError;
use crate::model::{kinematics, Model, N_JOINTS};
use crate::sts::problem::{HamstringLimit, ReachTask};
use crate::sts::{
    build_problem, mesh_convergence_with, sitting_posture, standing_posture, ConvergenceRow, Scenario, SitToStand,
    SolveStatus, StsFunctions, StsResult, StsSettings, StsSolution,
};

const N: usize = N_JOINTS;

/// A motion the cup must survive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Activity {
    SitToStand,
    StandToSit,
    SeatedReach,
    PickUp,
    LowChair,
}

impl Activity {
    /// Every activity, in the order of the issue.
    pub const ALL: [Activity; 5] = [Activity::SitToStand, Activity::StandToSit, Activity::SeatedReach, Activity::PickUp, Activity::LowChair];

    /// The activity's name as the CLI and the page write it.
    pub fn name(self) -> &'static str {
        match self {
            Activity::SitToStand => "sit-to-stand",
            Activity::StandToSit => "stand-to-sit",
            Activity::SeatedReach => "seated-reach",
            Activity::PickUp => "pick-up",
            Activity::LowChair => "low-chair",
        }
    }

    /// The activity called `name`; the error names `field` and every accepted name.
    pub fn parse(field: &str, name: &str) -> Result<Activity, InputError> {
        Activity::ALL.into_iter().find(|a| a.name() == name.trim()).ok_or_else(|| {
            let names: Vec<&str> = Activity::ALL.iter().map(|a| a.name()).collect();
            InputError::new(field, format!("unknown activity `{}`, expected one of {}", name.trim(), names.join(", ")))
        })
    }

    /// A comma-separated list of distinct activities, at least one.
    pub fn parse_list(field: &str, list: &str) -> Result<Vec<Activity>, InputError> {
        let mut out: Vec<Activity> = Vec::new();
        for item in list.split(',').filter(|s| !s.trim().is_empty()) {
            let a = Activity::parse(field, item)?;
            if out.contains(&a) {
                return Err(InputError::new(field, format!("activity `{}` is listed twice", a.name())));
            }
            out.push(a);
        }
        if out.is_empty() {
            return Err(InputError::new(field, "must name at least one activity"));
        }
        Ok(out)
    }

    /// Whether the motion goes between sitting and standing (its ΔSS and ΔLL, standing −
    /// sitting, are those of its ends); the seated reach and the pick-up end where they start.
    pub fn changes_posture(self) -> bool {
        matches!(self, Activity::SitToStand | Activity::StandToSit | Activity::LowChair)
    }

    /// Whether the motion starts or ends on the seat with the seat loaded (sit-to-stand,
    /// stand-to-sit, seated reach, low chair): these use the sitting posture.
    pub fn uses_seat(self) -> bool {
        self != Activity::PickUp
    }
}

/// The task settings of the activities. Every value says where it comes from
/// (`docs/activities.md`); none was tuned towards a published hip angle.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TaskSettings {
    /// Duration of the stand-to-sit (s).
    pub stand_to_sit_duration_s: f64,
    /// Seat contact of the stand-to-sit as a fraction of the motion (0.2–0.8).
    pub seat_contact_fraction: f64,
    /// Duration of the seated reach, sitting → hands at the floor → sitting (s).
    pub seated_reach_duration_s: f64,
    /// Duration of the pick-up, standing → hands at the object → standing (s).
    pub pick_up_duration_s: f64,
    /// The hands stay within reach of the target over this part of the motion (fractions).
    pub reach_window: (f64, f64),
    /// Shoulder-to-fingertip length as a fraction of the standing height.
    pub arm_length_fraction: f64,
    /// Vertex-to-shoulder distance as a fraction of the standing height, along the upper
    /// trunk's axis.
    pub shoulder_below_vertex_fraction: f64,
    /// Pick-up: the object lies this far in front of the toe tips, on the floor (m, at 176 cm;
    /// scaled with the height).
    pub pick_up_target_ahead_of_toes_m: f64,
    /// Low chair: knee flexion when seated (deg, 60–120).
    pub low_chair_knee_deg: f64,
    /// Pick-up: the hamstrings' largest hip flexion with the knee extended (deg, 40–110; the
    /// straight-leg raise), the limit's line keeping Gajdosik et al.'s slope (a tighter or looser
    /// hamstring is a shorter or longer muscle, not other moment arms; [`HamstringLimit`]).
    /// (Absent from a serialized older `TaskSettings`: the default.)
    #[serde(default = "default_hamstring_hip_deg")]
    pub hamstring_hip_at_straight_knee_deg: f64,
}

fn default_hamstring_hip_deg() -> f64 {
    crate::sts::problem::HAMSTRING_HIP_AT_STRAIGHT_KNEE_DEG
}

/// Default durations (s). Stand-to-sit: 1.6 s, the sit-to-stand's (the brief's 1.5–2 s of a
/// self-selected rise; no measured stand-to-sit duration was read in this session), so the two
/// motions differ by their problems, not by their speed. Seated reach and pick-up: 3.0 s there
/// and back (chosen: about twice one controlled movement of the trunk; no measured duration was
/// read in this session). The sensitivity of the peak hip flexion to these is in
/// docs/activities.md.
pub const DEFAULT_STAND_TO_SIT_S: f64 = 1.6;
pub const DEFAULT_REACH_DURATION_S: f64 = 3.0;

/// Winter (2009, Fig. 4.1, after Drillis & Contini 1966), segment lengths as fractions of the
/// height H: upper arm 0.186 H, forearm 0.146 H, hand 0.108 H; shoulder (glenohumeral) height
/// 0.818 H standing.
pub const WINTER_UPPER_ARM: f64 = 0.186;
pub const WINTER_FOREARM: f64 = 0.146;
pub const WINTER_HAND: f64 = 0.108;
pub const WINTER_SHOULDER_HEIGHT: f64 = 0.818;

impl Default for TaskSettings {
    /// - stand-to-sit 1.6 s, seat contact at 60 % (the mirror of the sit-to-stand's seat-off at
    ///   40 %, the middle of the brief's 35–45 %; chosen);
    /// - seated reach and pick-up 3.0 s, the hands held at the target over 45–55 % of the motion
    ///   (a short dwell to grasp; chosen);
    /// - arm 0.440 H shoulder to fingertip (Winter's 0.186 + 0.146 + 0.108), the shoulder 0.182 H
    ///   below the vertex (Winter's shoulder height 0.818 H);
    /// - the pick-up object 10 cm in front of the toes on the floor (the task: "in front of the
    ///   feet"; chosen);
    /// - low chair: 110° of knee flexion seated (15° more than the standard seat's 95°; chosen,
    ///   an input);
    /// - the pick-up's hamstrings: 61° straight-leg raise (Gajdosik et al. 1993, [`HamstringLimit`]).
    fn default() -> Self {
        TaskSettings {
            stand_to_sit_duration_s: DEFAULT_STAND_TO_SIT_S,
            seat_contact_fraction: 0.6,
            seated_reach_duration_s: DEFAULT_REACH_DURATION_S,
            pick_up_duration_s: DEFAULT_REACH_DURATION_S,
            reach_window: (0.45, 0.55),
            arm_length_fraction: WINTER_UPPER_ARM + WINTER_FOREARM + WINTER_HAND,
            shoulder_below_vertex_fraction: 1.0 - WINTER_SHOULDER_HEIGHT,
            pick_up_target_ahead_of_toes_m: 0.10,
            low_chair_knee_deg: 110.0,
            hamstring_hip_at_straight_knee_deg: crate::sts::problem::HAMSTRING_HIP_AT_STRAIGHT_KNEE_DEG,
        }
    }
}

/// Accepted duration of an activity (s): the sit-to-stand's range.
pub const ACTIVITY_DURATION_RANGE_S: (f64, f64) = crate::sts::scenario::DURATION_RANGE_S;

/// Accepted straight-leg raise of the pick-up's hamstring limit (deg): 40–110°, wider than
/// healthy adults' (Gajdosik et al. 1993: 61° ± 6.7°) on both sides.
pub const HAMSTRING_HIP_RANGE_DEG: (f64, f64) = (40.0, 110.0);

/// Accepted knee flexion of the low chair (deg): the seat's range.
pub const LOW_CHAIR_KNEE_RANGE_DEG: (f64, f64) = crate::sts::scenario::SITTING_KNEE_RANGE_DEG;

impl TaskSettings {
    /// Every field checked; the error names the field, the accepted range and the value.
    pub fn validate(&self) -> Result<(), InputError> {
        let (lo, hi) = ACTIVITY_DURATION_RANGE_S;
        InputError::check_range("stand_to_sit_duration_s", self.stand_to_sit_duration_s, lo, hi, "s")?;
        InputError::check_range("seat_contact_fraction", self.seat_contact_fraction, 0.2, 0.8, "")?;
        InputError::check_range("seated_reach_duration_s", self.seated_reach_duration_s, lo, hi, "s")?;
        InputError::check_range("pick_up_duration_s", self.pick_up_duration_s, lo, hi, "s")?;
        InputError::check_range("reach_window.0", self.reach_window.0, 0.1, 0.9, "")?;
        InputError::check_range("reach_window.1", self.reach_window.1, self.reach_window.0, 0.9, "")?;
        InputError::check_range("arm_length_fraction", self.arm_length_fraction, 0.3, 0.55, "")?;
        InputError::check_range("shoulder_below_vertex_fraction", self.shoulder_below_vertex_fraction, 0.1, 0.3, "")?;
        InputError::check_range("pick_up_target_ahead_of_toes_m", self.pick_up_target_ahead_of_toes_m, 0.0, 0.5, "m")?;
        let (klo, khi) = LOW_CHAIR_KNEE_RANGE_DEG;
        InputError::check_range("low_chair_knee_deg", self.low_chair_knee_deg, klo, khi, "deg")?;
        let (hlo, hhi) = HAMSTRING_HIP_RANGE_DEG;
        InputError::check_range("hamstring_hip_at_straight_knee_deg", self.hamstring_hip_at_straight_knee_deg, hlo, hhi, "deg")
    }

    /// The pick-up's hamstring limit of these settings: the straight-leg raise
    /// `hamstring_hip_at_straight_knee_deg`, Gajdosik et al.'s slope.
    pub fn hamstring(&self) -> HamstringLimit {
        let g = HamstringLimit::gajdosik_1993();
        HamstringLimit { hip_at_straight_knee_rad: self.hamstring_hip_at_straight_knee_deg.to_radians(), ..g }
    }

    /// The scenario of `activity`: the sit-to-stand and the low chair keep the scenario's
    /// duration; the other activities take theirs from these settings.
    pub fn scenario_for(&self, activity: Activity, scenario: &Scenario) -> Scenario {
        let duration_s = match activity {
            Activity::SitToStand | Activity::LowChair => scenario.duration_s,
            Activity::StandToSit => self.stand_to_sit_duration_s,
            Activity::SeatedReach => self.seated_reach_duration_s,
            Activity::PickUp => self.pick_up_duration_s,
        };
        Scenario { duration_s, ..scenario.clone() }
    }

    /// The sit-to-stand settings of `activity`: the low chair's seat replaces the sitting knee.
    /// Every activity is solved on the settings' transcription (the planner's mesh: converged by
    /// default), so the union of a plan compares motions of one mesh (docs/activities.md, "On
    /// the converged transcription").
    pub fn settings_for(&self, activity: Activity, settings: &StsSettings) -> StsSettings {
        match activity {
            Activity::LowChair => StsSettings { sitting_knee_deg: self.low_chair_knee_deg, ..settings.clone() },
            _ => settings.clone(),
        }
    }
}

/// The shoulder in the upper-trunk frame (m, from the T6–T5 joint): on the frame's axis,
/// `shoulder_below_vertex_fraction`·H below the vertex.
pub fn shoulder_local(model: &Model, task: &TaskSettings) -> [f64; 2] {
    let tip = model.segments[N - 1].tip_m;
    let h = model.patient.height_cm / 100.0;
    let len = (tip[0] * tip[0] + tip[1] * tip[1]).sqrt();
    let d = len - task.shoulder_below_vertex_fraction * h;
    [tip[0] / len * d, tip[1] / len * d]
}

/// The floor height in the model's frame (m, from the ankle).
pub fn floor_y(model: &Model) -> f64 {
    -model.feet.ankle_height_m
}

/// The hand target of a reaching activity (m, from the ankle), or `None`.
pub fn hand_target(activity: Activity, model: &Model, task: &TaskSettings) -> Option<[f64; 2]> {
    let scale = model.patient.height_cm / crate::model::anthropometry::DEFAULT_HEIGHT_CM;
    match activity {
        // beside the feet: at mid-foot, on the floor
        Activity::SeatedReach => Some([0.5 * (model.feet.heel_x_m + model.feet.toe_x_m), floor_y(model)]),
        Activity::PickUp => Some([model.feet.toe_x_m + task.pick_up_target_ahead_of_toes_m * scale, floor_y(model)]),
        _ => None,
    }
}

/// The optimal-control problem of `activity` for `scenario` (its duration already the
/// activity's, [`TaskSettings::scenario_for`]) and `settings` (the low chair's seat already in,
/// [`TaskSettings::settings_for`]). Built on [`build_problem`]: the same states, controls, cost,
/// bounds and rows, with the boundary postures, the seat schedule and the reach row changed.
pub fn build_activity_problem(
    activity: Activity,
    task: &TaskSettings,
    scenario: &Scenario,
    settings: &StsSettings,
) -> Result<OcpProblem<StsFunctions>, InputError> {
    build_activity_problem_from(activity, task, scenario, settings, ReachStart::Reach)
}

/// Where the cold solve of a reaching activity starts. The seated reach and the pick-up have
/// several local optima (for the pick-up a crouch and a stoop with the hip at its limit), and
/// which one a solve finds depends on its start (docs/activities.md, "Several starts");
/// [`ActivitySolver::solve`] tries each of [`ReachStart::ALL`] and keeps the cheapest. The other
/// activities' guesses do not depend on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReachStart {
    /// Through the least lean (seated reach) or crouch (pick-up) that reaches the target: the
    /// hip, spine and (pick-up) knees and ankles flexed in fixed proportions, scaled by bisection.
    Reach,
    /// Through the hip 1° short of its range with every free spinal level 1° short of its
    /// flexion end; for the pick-up with straight knees (a stoop, the ankles 10° plantar-flexed
    /// to keep the body over the feet).
    HipLimit,
    /// A continuation: the task with its reach window widened to twice its length about the same
    /// middle ([`wide_reach_window`], 40–60 % by default) solved cold from [`ReachStart::Reach`],
    /// then the task warm-started from it. Measured: on the default grid this finds the normal
    /// spine's pick-up as a stoop with the hip at its limit, objective 0.1972, 9 % below the
    /// crouch (0.2171) that the other two starts find (docs/activities.md, "Several starts").
    /// The reach rows are slack in that stoop (the hands pass 0.23 m below the target), so it is
    /// also an optimum of the task's own window: the warm start ends there in 1 iteration. Not
    /// in [`ReachStart::ALL`] (see there); for studies (`examples/reach_starts.rs`).
    WideWindow,
}

impl ReachStart {
    /// The starts [`ActivitySolver::solve`] tries, in this order. [`ReachStart::WideWindow`] is
    /// not among them: it finds, for the normal spine's pick-up, a straight-knee stoop with the
    /// hip at its 120° limit and the pelvis tilted 99° forward, which the model allows only
    /// because its hip range does not depend on the knee (no hamstrings), and which the cup
    /// analysis refuses (pelvic tilt beyond ±90°); docs/activities.md, "Several starts".
    pub const ALL: [ReachStart; 2] = [ReachStart::Reach, ReachStart::HipLimit];
    /// Every start, for studies.
    pub const EVERY: [ReachStart; 3] = [ReachStart::Reach, ReachStart::HipLimit, ReachStart::WideWindow];

    pub fn name(self) -> &'static str {
        match self {
            ReachStart::Reach => "reach",
            ReachStart::HipLimit => "hip-limit",
            ReachStart::WideWindow => "wide-window",
        }
    }
}

/// The reach window of [`ReachStart::WideWindow`]'s first solve: twice as long about the same
/// middle, within the accepted 10–90 %.
pub fn wide_reach_window(window: (f64, f64)) -> (f64, f64) {
    let half = 0.5 * (window.1 - window.0);
    ((window.0 - half).max(0.1), (window.1 + half).min(0.9))
}

/// [`build_activity_problem`] with the guess of `start` (the reaching activities; the others
/// ignore it).
pub fn build_activity_problem_from(
    activity: Activity,
    task: &TaskSettings,
    scenario: &Scenario,
    settings: &StsSettings,
    start: ReachStart,
) -> Result<OcpProblem<StsFunctions>, InputError> {
    task.validate()?;
    let mut p = build_problem(scenario, settings)?;
    if matches!(activity, Activity::SitToStand | Activity::LowChair) {
        return Ok(p);
    }
    let t = scenario.duration_s;
    let model = p.functions.model.clone();
    let q_sit = sitting_posture(&model, settings);
    let q_stand = standing_posture(&model, settings);
    let sitting = p.bounds.initial_state.clone();
    let standing = p.bounds.final_state.clone();
    let weight = p.functions.weight_n;
    let nf = p.functions.n_fused();
    // the whole-body COM over the feet at the end: kept for a standing end, released (±100 m)
    // for a seated one (the row stays, so the problem keeps its shape)
    let free_boundary = || crate::collocation::BoxBounds { lower: vec![-100.0], upper: vec![100.0] };
    match activity {
        Activity::StandToSit => {
            p.bounds.initial_state = standing;
            p.bounds.final_state = sitting;
            p.bounds.boundary_constraint = free_boundary();
            let on = task.seat_contact_fraction;
            p.functions.seat_on_time_s = on * t;
            p.functions.seat_off_time_s = f64::INFINITY;
            let seat = move |s: f64| if s >= on { weight * 0.8 * (s - on) / (1.0 - on) } else { 0.0 };
            p.guess = activity_guess(&q_stand, &q_sit, None, t, nf, (0.0, on), &seat);
        }
        Activity::SeatedReach => {
            p.bounds.final_state = sitting;
            p.bounds.boundary_constraint = free_boundary();
            p.functions.seat_on_time_s = 0.0;
            p.functions.seat_off_time_s = f64::INFINITY;
            // the guess passes through a lean that just reaches the target: the hip, lumbar and
            // upper-trunk flexion added in fixed proportions, scaled by bisection
            let lean = |x: f64| {
                let mut v = q_sit;
                v[2] += x * 50f64.to_radians();
                for j in 3..N {
                    v[j] += x * 3f64.to_radians();
                }
                clamp_to_ranges(v)
            };
            let via = match start {
                // the wide window's first solve starts from the reach guess
                ReachStart::Reach | ReachStart::WideWindow => reaching_posture(&model, task, activity, required_reach_m(activity, &p, task), lean),
                ReachStart::HipLimit => hip_limit_posture(&p, q_sit),
            };
            let seat = move |_s: f64| weight * 0.7;
            p.guess = activity_guess(&q_sit, &q_sit, Some(&via), t, nf, (0.0, 1.0), &seat);
        }
        Activity::PickUp => {
            p.bounds.initial_state = standing;
            // a fused level is fused in standing lordosis (its neutral angle, as the sitting
            // posture has it): pinned there at the start, the fused angle c then within ±0.75°
            for &j in &p.functions.fused_joints {
                p.bounds.initial_state.lower[j] = 0.0;
                p.bounds.initial_state.upper[j] = 0.0;
            }
            // no seat: the seat force is held at 0 (cap 0 at every time), the seated rows are
            // inactive and the hip may go below the seat's height
            p.functions.seat_on_time_s = f64::INFINITY;
            p.functions.seat_off_time_s = 0.0;
            p.bounds.path_constraint.lower[crate::sts::problem::C_HIP_HEIGHT] = -100.0;
            // the guess passes through a crouch that just reaches the object (ankle, knee, hip
            // and spine flexed in fixed proportions, scaled by bisection)
            let crouch = |x: f64| {
                let mut v = q_stand;
                v[0] += x * 30f64.to_radians();
                v[1] += x * 130f64.to_radians();
                v[2] += x * 115f64.to_radians();
                for j in 3..N {
                    v[j] += x * 5f64.to_radians();
                }
                clamp_to_ranges(v)
            };
            let via = match start {
                ReachStart::Reach | ReachStart::WideWindow => reaching_posture(&model, task, activity, required_reach_m(activity, &p, task), crouch),
                ReachStart::HipLimit => {
                    // a stoop: knees straight, the ankles plantar-flexed (the shanks lean back)
                    let mut v = q_stand;
                    v[0] = -10f64.to_radians();
                    v[1] = 0.0;
                    let mut v = hip_limit_posture(&p, v);
                    // the hip 1° short of its limit with the knee straight: the hamstrings'
                    let h = task.hamstring();
                    v[2] = v[2].min(h.hip_max_rad(v[1], p.bounds.state.upper[2]) - 1f64.to_radians());
                    v
                }
            };
            p.guess = activity_guess(&q_stand, &q_stand, Some(&via), t, nf, (0.0, 1.0), &|_| 0.0);
        }
        Activity::SitToStand | Activity::LowChair => unreachable!("returned above"),
    }
    if let Some(target_m) = hand_target(activity, &model, task) {
        p.functions.reach = Some(ReachTask {
            shoulder_local_m: shoulder_local(&model, task),
            target_m,
            arm_length_m: required_reach_m(activity, &p, task),
            window_s: (task.reach_window.0 * t, task.reach_window.1 * t),
        });
        p.bounds.path_constraint.lower.push(f64::NEG_INFINITY);
        p.bounds.path_constraint.upper.push(1.0);
    }
    if activity == Activity::PickUp {
        // the hamstrings: the only activity whose motion can reach a straight-knee hip flexion
        // beyond the straight-leg raise (the others keep the knee flexed near the seat; their
        // problems are left as they were: docs/model.md, "Hamstrings")
        let h = task.hamstring();
        p.functions.hamstring = Some(h);
        debug_assert_eq!(p.functions.hamstring_row(), p.bounds.path_constraint.lower.len());
        p.bounds.path_constraint.lower.push(f64::NEG_INFINITY);
        p.bounds.path_constraint.upper.push(h.hip_at_straight_knee_rad);
    }
    Ok(p)
}

/// The shoulder-to-target distance the task asks for in `problem` (m): the arm's length, or,
/// for a seated reach that this spine cannot make within the problem's bounds, the closest the
/// shoulder can come to the target with the hip [`REACH_HIP_MARGIN_DEG`] short of its range
/// ([`closest_seated_reach_m`]): the spine then leans as far as its ranges allow, the hip within
/// that margin of its limit (the shortfall is reported as `ActivityResult::reach_shortfall_m`).
pub fn required_reach_m(activity: Activity, problem: &OcpProblem<StsFunctions>, task: &TaskSettings) -> f64 {
    let model = &problem.functions.model;
    let arm = task.arm_length_fraction * model.patient.height_cm / 100.0;
    match activity {
        Activity::SeatedReach => arm.max(closest_seated_reach_m(problem, task)),
        _ => arm,
    }
}

/// How far below its range the hip stays in the closest seated reach (deg): 1°, so that the
/// reach a spine that cannot touch the floor is asked for is met by more than the one posture
/// with every joint on its bound. With every spinal level at its most flexed angle, one degree
/// of hip flexion moves the shoulder about 7 mm closer to the target (fusion S1-L5-L4: 0.8695 m
/// at 119°, 0.8625 m at 120°; docs/activities.md).
pub const REACH_HIP_MARGIN_DEG: f64 = 1.0;

/// The most flexed angle (rad) each joint can take in `problem`: its state bound; for a fused
/// level also what its fused row allows from the start (q(0) ≤ its initial bound, |q(0) − c| and
/// |q − c| within the row's bounds, so q ≤ q(0) + 2 × 0.75° for a fused level pinned at the
/// start; the 10 joints).
pub fn most_flexed_angles(problem: &OcpProblem<StsFunctions>) -> [f64; N] {
    let b = &problem.bounds;
    let mut q: [f64; N] = std::array::from_fn(|j| b.state.upper[j]);
    for (k, &j) in problem.functions.fused_joints.iter().enumerate() {
        let row = crate::sts::problem::C_FUSED + k;
        let (lo, hi) = (b.path_constraint.lower[row], b.path_constraint.upper[row]);
        let c_max = b.state.upper[3 * N + k].min(b.initial_state.upper[j] - lo);
        q[j] = q[j].min(c_max + hi);
    }
    q
}

/// The closest the shoulder comes to the seated reach's target (m) in `problem` (its bounds, its
/// fused rows and its model): seated (ankle and knee at the start's, so the seat holds the hip
/// point), every spinal level (lumbar, fused or not, and T6–T5) at its most flexed angle
/// ([`most_flexed_angles`]), over hip flexions from the start's up to [`REACH_HIP_MARGIN_DEG`]
/// below the hip's bound (the trunk then leans farthest forward and down).
pub fn closest_seated_reach_m(problem: &OcpProblem<StsFunctions>, task: &TaskSettings) -> f64 {
    let model = &problem.functions.model;
    let Some(target) = hand_target(Activity::SeatedReach, model, task) else { return f64::INFINITY };
    let r = ReachTask { shoulder_local_m: shoulder_local(model, task), target_m: target, arm_length_m: 1.0, window_s: (0.0, 0.0) };
    let far = most_flexed_angles(problem);
    let mut q: [f64; N] = std::array::from_fn(|j| problem.bounds.initial_state.upper[j]);
    q[3..N].copy_from_slice(&far[3..N]);
    let (h0, h1) = (q[2], far[2] - REACH_HIP_MARGIN_DEG.to_radians());
    (0..=100)
        .map(|k| {
            let mut v = q;
            v[2] = h0 + (h1 - h0) * k as f64 / 100.0;
            let sh = r.shoulder(model, &v, kinematics(model, &v).joint_positions[N - 1]);
            ((sh[0] - target[0]).powi(2) + (sh[1] - target[1]).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

/// `base` with the hip 1° short of its bound in `problem` and every free spinal level 1° short
/// of its most flexed angle ([`most_flexed_angles`]); a fused level keeps its angle in `base`.
fn hip_limit_posture(problem: &OcpProblem<StsFunctions>, base: [f64; N]) -> [f64; N] {
    let far = most_flexed_angles(problem);
    let margin = 1f64.to_radians();
    let mut v = base;
    for j in 2..N {
        if !problem.functions.fused_joints.contains(&j) {
            v[j] = far[j] - margin;
        }
    }
    v
}

/// Each joint angle inside its physiological range, 1° from its ends.
fn clamp_to_ranges(mut q: [f64; N]) -> [f64; N] {
    let margin = 1f64.to_radians();
    for (j, (lo, hi)) in crate::model::anthropometry::JOINT_RANGE_DEG.iter().enumerate() {
        q[j] = q[j].clamp(lo.to_radians() + margin, hi.to_radians() - margin);
    }
    q
}

/// The posture of the family `posture(x)`, x ∈ [0, 1], with the smallest x whose shoulder is
/// within 98 % of the arm's length of the activity's hand target (bisection; `posture(1)` if
/// none reaches): the mid-motion posture of the guess.
fn reaching_posture(model: &Model, task: &TaskSettings, activity: Activity, arm: f64, posture: impl Fn(f64) -> [f64; N]) -> [f64; N] {
    let Some(target) = hand_target(activity, model, task) else { return posture(0.0) };
    let r = ReachTask { shoulder_local_m: shoulder_local(model, task), target_m: target, arm_length_m: arm, window_s: (0.0, 0.0) };
    let short = |x: f64| {
        let q = posture(x);
        let sh = r.shoulder(model, &q, kinematics(model, &q).joint_positions[N - 1]);
        ((sh[0] - target[0]).powi(2) + (sh[1] - target[1]).powi(2)).sqrt() - 0.98 * arm
    };
    if short(1.0) > 0.0 {
        return posture(1.0);
    }
    posture(crate::spine::bisect(0.0, 1.0, short))
}

/// A smooth guess from `q0` to `qf` (rad) over `t_final`: minimum-jerk profiles (the legs, ankle
/// and knee, over the fraction window `legs`, the rest over the whole motion) plus, with `via`,
/// a sin²(πs) bump that passes through `via` at mid-motion; the seat force `seat(s)` (N) at
/// fraction s. States (q, q̇, q̈, fused angles 0) and controls (jerk, seat) consistent with each
/// other.
fn activity_guess(
    q0: &[f64; N],
    qf: &[f64; N],
    via: Option<&[f64; N]>,
    t_final: f64,
    nf: usize,
    legs: (f64, f64),
    seat: &dyn Fn(f64) -> f64,
) -> Guess {
    let n_t = 41;
    let mut state = vec![vec![0.0; n_t]; 3 * N + nf];
    let mut control = vec![vec![0.0; n_t]; N + 1];
    let mut time = vec![0.0; n_t];
    let pi = std::f64::consts::PI;
    // minimum jerk over [a, b] (fractions): value and time derivatives 1–3
    let profile = |s: f64, a: f64, b: f64| -> [f64; 4] {
        let d = (b - a) * t_final;
        if s <= a || s >= b {
            return [if s >= b { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0];
        }
        let r = (s - a) / (b - a);
        [
            10.0 * r.powi(3) - 15.0 * r.powi(4) + 6.0 * r.powi(5),
            (30.0 * r.powi(2) - 60.0 * r.powi(3) + 30.0 * r.powi(4)) / d,
            (60.0 * r - 180.0 * r.powi(2) + 120.0 * r.powi(3)) / d.powi(2),
            (60.0 - 360.0 * r + 360.0 * r.powi(2)) / d.powi(3),
        ]
    };
    for k in 0..n_t {
        let s = k as f64 / (n_t - 1) as f64;
        time[k] = s * t_final;
        let w = 2.0 * pi * s;
        let bump = [
            0.5 * (1.0 - w.cos()),
            pi * w.sin() / t_final,
            2.0 * pi * pi * w.cos() / t_final.powi(2),
            -4.0 * pi.powi(3) * w.sin() / t_final.powi(3),
        ];
        let p_all = profile(s, 0.0, 1.0);
        let p_legs = profile(s, legs.0, legs.1);
        for i in 0..N {
            let d = qf[i] - q0[i];
            let p = if i < 2 { p_legs } else { p_all };
            // the bump's height: via minus the straight path's mid-point
            let e = via.map_or(0.0, |v| v[i] - (q0[i] + 0.5 * d));
            state[i][k] = q0[i] + d * p[0] + e * bump[0];
            state[N + i][k] = d * p[1] + e * bump[1];
            state[2 * N + i][k] = d * p[2] + e * bump[2];
            control[i][k] = d * p[3] + e * bump[3];
        }
        control[N][k] = seat(s);
    }
    Guess { time, state, control }
}

/// One activity's solve: the sit-to-stand result of its motion with what makes it this activity.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ActivityResult {
    pub activity: Activity,
    /// When the seat carries weight (% of the motion, from, to); `None` without a seat.
    pub seat_contact_percent: Option<[f64; 2]>,
    /// The reach window (% of the motion) and the hand target (m, from the ankle), if any.
    pub reach_window_percent: Option<[f64; 2]>,
    pub hand_target_m: Option<[f64; 2]>,
    /// Over the reach window, the largest shoulder-to-target distance minus the required reach
    /// (m): ≤ 0 when the task's reach is met throughout the window.
    pub reach_margin_m: Option<f64>,
    /// How far the hands stay from the target because this spine cannot reach it within its joint
    /// ranges (m; 0 when the arm reaches it): the required reach minus the arm's length.
    pub reach_shortfall_m: Option<f64>,
    /// A reaching activity's cold solve: every start tried ([`ReachStart`]) and what each gave;
    /// the motion is the converged one of lowest objective (empty for a warm solve and for the
    /// other activities).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub starts: Vec<StartOutcome>,
    /// The motion (angles, torques, seat force, COP, stick figure, …) as for the sit-to-stand.
    #[serde(flatten)]
    pub result: StsResult,
}

/// Two starts whose objectives differ by less than this fraction found the same optimum: the
/// first is kept (measured: on the default grid the normal spine's two starts agree to 2e-8).
pub const START_TIE_RELATIVE: f64 = 1e-6;

/// One start of a reaching activity's cold solve ([`ActivitySolver::solve`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StartOutcome {
    pub start: ReachStart,
    pub status: SolveStatus,
    pub iterations: usize,
    pub objective: f64,
    pub peak_hip_flexion_deg: f64,
    /// This start's motion is the result.
    pub chosen: bool,
}

/// An activity's solve with the collocation solution (warm starts, checks).
#[derive(Clone, Debug)]
pub struct ActivitySolution {
    pub result: ActivityResult,
    pub solution: StsSolution,
}

/// Solves one activity; keeps the NLP solver between solves (the page's warm starts).
pub struct ActivitySolver {
    pub activity: Activity,
    pub task: TaskSettings,
    sts: SitToStand,
    /// The start the problem builder gives its guess (set for each start of a cold solve, the
    /// default [`ReachStart::Reach`] otherwise).
    start: std::rc::Rc<std::cell::Cell<ReachStart>>,
}

impl ActivitySolver {
    /// The solver of `activity` with `task` (validated).
    pub fn new(activity: Activity, task: &TaskSettings) -> Result<ActivitySolver, InputError> {
        task.validate()?;
        let t = task.clone();
        let start = std::rc::Rc::new(std::cell::Cell::new(ReachStart::Reach));
        let s = start.clone();
        let sts = SitToStand::with_builder(Box::new(move |sc: &Scenario, st: &StsSettings| build_activity_problem_from(activity, &t, sc, st, s.get())));
        Ok(ActivitySolver { activity, task: task.clone(), sts, start })
    }

    /// As [`SitToStand::set_warm_variants`].
    pub fn set_warm_variants(&mut self, warm: crate::sts::WarmVariants) {
        self.sts.set_warm_variants(warm);
    }

    /// Sets (or clears) the progress callback (iteration numbers).
    pub fn set_progress(&mut self, progress: Option<Box<dyn FnMut(usize)>>) {
        self.sts.set_progress(progress);
    }

    /// Cold solve. The seated reach and the pick-up are solved from every [`ReachStart`]
    /// ([`Self::solve_from`] each) and the converged motion of lowest objective is kept (the
    /// first start's on a tie within [`START_TIE_RELATIVE`], or when none converges); their iterations are summed and each
    /// start's outcome listed in `ActivityResult::starts`. The other activities have one start.
    /// Deterministic: the starts run in [`ReachStart::ALL`]'s order, each from its own guess.
    pub fn solve(&mut self, scenario: &Scenario, settings: &StsSettings) -> Result<ActivitySolution, InputError> {
        if !matches!(self.activity, Activity::SeatedReach | Activity::PickUp) {
            return self.solve_from(ReachStart::Reach, scenario, settings);
        }
        let mut tried = Vec::new();
        for start in ReachStart::ALL {
            tried.push((start, self.solve_from(start, scenario, settings)?));
        }
        let converged = |s: &ActivitySolution| s.result.result.status.is_converged();
        let mut best = 0;
        for (i, (_, s)) in tried.iter().enumerate() {
            let b = &tried[best].1;
            // a later start replaces the best only when it is cheaper by more than the solver's
            // noise (two starts that find the same optimum agree to ~1e-8 relative)
            if converged(s) && (!converged(b) || s.result.result.objective < b.result.result.objective * (1.0 - START_TIE_RELATIVE)) {
                best = i;
            }
        }
        let starts: Vec<StartOutcome> = tried
            .iter()
            .enumerate()
            .map(|(i, (start, s))| StartOutcome {
                start: *start,
                status: s.result.result.status,
                iterations: s.result.result.iterations,
                objective: s.result.result.objective,
                peak_hip_flexion_deg: s.result.result.peak_hip_flexion_deg,
                chosen: i == best,
            })
            .collect();
        let spent: usize = starts.iter().map(|o| o.iterations).sum();
        let mut attempts = Vec::new();
        for (_, s) in &tried {
            attempts.extend(s.solution.attempts.iter().cloned());
        }
        let (_, mut sol) = tried.swap_remove(best);
        sol.result.result.iterations = spent;
        sol.solution.result.iterations = spent;
        sol.solution.attempts = attempts;
        sol.result.starts = starts;
        Ok(sol)
    }

    /// Cold solve from `start` alone (the sit-to-stand's strategy: cold attempt, grid continuation,
    /// polish). If that does not converge for a stiff or fused spine, the same patient's normal
    /// spine is solved cold and this spine warm-started from its motion (continuation in the
    /// spine); every attempt is listed in `solution.attempts` and counted in the iterations.
    pub fn solve_from(&mut self, start: ReachStart, scenario: &Scenario, settings: &StsSettings) -> Result<ActivitySolution, InputError> {
        if start == ReachStart::WideWindow {
            let wide_task = TaskSettings { reach_window: wide_reach_window(self.task.reach_window), ..self.task.clone() };
            let mut wide = ActivitySolver::new(self.activity, &wide_task)?;
            let first = wide.solve_from(ReachStart::Reach, scenario, settings)?;
            let mut sol = self.solve_warm(scenario, settings, &first)?;
            let mut attempts: Vec<crate::sts::SolveAttempt> =
                first.solution.attempts.iter().map(|a| crate::sts::SolveAttempt { kind: "wide reach window", ..a.clone() }).collect();
            attempts.extend(sol.solution.attempts.iter().map(|a| crate::sts::SolveAttempt { kind: "window continuation", ..a.clone() }));
            sol.solution.attempts = attempts;
            sol.result.result.iterations += first.result.result.iterations;
            sol.solution.result.iterations = sol.result.result.iterations;
            return Ok(sol);
        }
        self.start.set(start);
        let solved = self.solve_strategy(scenario, settings);
        self.start.set(ReachStart::Reach);
        solved
    }

    fn solve_strategy(&mut self, scenario: &Scenario, settings: &StsSettings) -> Result<ActivitySolution, InputError> {
        let (sc, st) = (self.task.scenario_for(self.activity, scenario), self.task.settings_for(self.activity, settings));
        let sol = self.sts.solve(&sc, &st)?;
        Ok(self.wrap(sol))
    }

    /// Warm solve from a neighbouring solution of the same activity.
    pub fn solve_warm(&mut self, scenario: &Scenario, settings: &StsSettings, previous: &ActivitySolution) -> Result<ActivitySolution, InputError> {
        let (sc, st) = (self.task.scenario_for(self.activity, scenario), self.task.settings_for(self.activity, settings));
        let sol = self.sts.solve_warm(&sc, &st, &previous.solution)?;
        Ok(self.wrap(sol))
    }

    /// Mesh convergence of this activity on the grids `segments` (each warm-started from the
    /// previous one), as [`crate::sts::mesh_convergence`].
    pub fn mesh_convergence(&mut self, scenario: &Scenario, settings: &StsSettings, segments: &[usize]) -> Result<Vec<ConvergenceRow>, InputError> {
        let (sc, st) = (self.task.scenario_for(self.activity, scenario), self.task.settings_for(self.activity, settings));
        mesh_convergence_with(&mut self.sts, &sc, &st, segments)
    }

    fn wrap(&self, mut sol: StsSolution) -> ActivitySolution {
        let f = &sol.problem.functions;
        let tf = sol.problem.bounds.final_time.upper;
        let pct = |t: f64| (100.0 * t / tf).clamp(0.0, 100.0);
        // the sit-to-stand's seat-off field, clamped to the motion (100: never leaves the seat;
        // 0: never on it)
        sol.result.seat_off_percent = pct(f.seat_off_time_s.min(tf));
        // ΔSS and ΔLL are standing − sitting: the sit-to-stand's end − start, the stand-to-sit's
        // start − end
        if self.activity == Activity::StandToSit {
            sol.result.delta_ss_deg = -sol.result.delta_ss_deg;
            sol.result.delta_ll_deg = -sol.result.delta_ll_deg;
        }
        let seat_contact_percent = (f.seat_on_time_s < tf && f.seat_off_time_s > 0.0).then(|| [pct(f.seat_on_time_s), pct(f.seat_off_time_s.min(tf))]);
        let (mut reach_window_percent, mut hand_target_m, mut reach_margin_m, mut reach_shortfall_m) = (None, None, None, None);
        if let Some(r) = &f.reach {
            let arm = self.task.arm_length_fraction * f.model.patient.height_cm / 100.0;
            reach_shortfall_m = Some((r.arm_length_m - arm).max(0.0));
            reach_window_percent = Some([pct(r.window_s.0), pct(r.window_s.1)]);
            hand_target_m = Some(r.target_m);
            let mut worst = f64::NEG_INFINITY;
            for p in 0..sol.ocp.time.len() {
                if r.weight(sol.ocp.time[p]) < 1.0 {
                    continue;
                }
                let q: [f64; N] = std::array::from_fn(|i| sol.ocp.state[i][p]);
                let kin = kinematics(&f.model, &q);
                let sh = r.shoulder(&f.model, &q, kin.joint_positions[N - 1]);
                let d = ((sh[0] - r.target_m[0]).powi(2) + (sh[1] - r.target_m[1]).powi(2)).sqrt();
                worst = worst.max(d - r.arm_length_m);
            }
            reach_margin_m = worst.is_finite().then_some(worst);
        }
        ActivitySolution {
            result: ActivityResult {
                activity: self.activity,
                seat_contact_percent,
                reach_window_percent,
                hand_target_m,
                reach_margin_m,
                reach_shortfall_m,
                starts: Vec::new(),
                result: sol.result.clone(),
            },
            solution: sol,
        }
    }
}

/// ΔSS (deg) of the spine and seat: the sacral slope standing minus sitting, from the boundary
/// postures every seated activity shares (the patient category of Fig. 14 reads it).
pub fn delta_ss_deg(scenario: &Scenario, settings: &StsSettings) -> Result<f64, InputError> {
    let model = Model::with_shape(&scenario.patient(), &scenario.spine(), &scenario.shape())?;
    let sit = kinematics(&model, &sitting_posture(&model, settings));
    let stand = kinematics(&model, &standing_posture(&model, settings));
    Ok((stand.sacral_slope - sit.sacral_slope).to_degrees())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_bad_lists_are_refused_by_name() {
        for a in Activity::ALL {
            assert_eq!(Activity::parse("activity", a.name()).unwrap(), a);
            assert_eq!(serde_json::to_value(a).unwrap(), serde_json::json!(a.name()));
        }
        let l = Activity::parse_list("activities", "sit-to-stand, pick-up").unwrap();
        assert_eq!(l, vec![Activity::SitToStand, Activity::PickUp]);
        let e = Activity::parse_list("activities", "sit-to-stand,sit-to-stand").unwrap_err();
        assert!(e.message.contains("twice"));
        let e = Activity::parse("activity", "jump").unwrap_err();
        assert_eq!(e.field, "activity");
        assert!(e.message.contains("seated-reach"));
        assert!(Activity::parse_list("activities", " , ").is_err());
    }

    /// The hamstring limit: Gajdosik et al.'s two means on the line, the hip's 120° beyond the
    /// knee where they meet; the pick-up's row is `q_hip − slope·q_knee` with the straight-leg
    /// raise as its upper bound, and its derivative (dual numbers, as the solver sees it) agrees
    /// with central finite differences of the f64 row in every state and control (only hip and
    /// knee non-zero). The other activities have no such row (their problems are unchanged).
    #[test]
    fn the_hamstring_limit_and_its_row_with_derivatives_against_finite_differences() {
        use crate::collocation::OcpFunctions;
        use crate::scalar::{Dual, Scalar};
        let h = HamstringLimit::gajdosik_1993();
        let cap = 120f64.to_radians();
        let max_deg = |k: f64| h.hip_max_rad(k.to_radians(), cap).to_degrees();
        assert!((max_deg(0.0) - 61.0).abs() < 1e-9 && (max_deg(31.0) - 90.0).abs() < 1e-9);
        assert!((h.slope - 29.0 / 31.0).abs() < 1e-15);
        let meet = 59.0 / h.slope; // 63.1°
        assert!((meet - 63.07).abs() < 0.01);
        assert!(max_deg(meet - 0.1) < 119.95 && (max_deg(meet + 0.1) - 120.0).abs() < 1e-9 && (max_deg(90.0) - 120.0).abs() < 1e-9);
        // d hip_max / d knee: the slope below the meeting knee, 0 above (FD, 1e-6 rad)
        for (k, want) in [(10.0, h.slope), (50.0, h.slope), (80.0, 0.0)] {
            let k = f64::to_radians(k);
            let fd = (h.hip_max_rad(k + 1e-6, cap) - h.hip_max_rad(k - 1e-6, cap)) / 2e-6;
            assert!((fd - want).abs() < 1e-6, "{k}: {fd} vs {want}");
        }
        let scenario = Scenario::default();
        let settings = StsSettings::default();
        let task = TaskSettings::default();
        let p = build_activity_problem(Activity::PickUp, &task, &scenario, &settings).unwrap();
        let f = &p.functions;
        let row = f.hamstring_row();
        assert_eq!(f.hamstring, Some(h));
        assert_eq!(row + 1, f.n_path_constraints());
        assert_eq!(p.bounds.path_constraint.upper[row], 61f64.to_radians());
        assert_eq!(p.bounds.path_constraint.lower[row], f64::NEG_INFINITY);
        let (nx, nu, nc) = (f.n_states(), f.n_controls(), f.n_path_constraints());
        let mid = p.guess.time.len() / 2;
        let t = p.guess.time[mid];
        let mut z: Vec<f64> = (0..nx).map(|i| p.guess.state[i][mid]).collect();
        z.extend((0..nu).map(|i| p.guess.control[i][mid]));
        z[1] += 0.2; // off the guess, the knee 11° more flexed
        let eval = |z: &[f64]| {
            let mut c = vec![0.0; nc];
            f.path_constraints(t, &z[..nx], &z[nx..], &mut c);
            c[row]
        };
        assert!((eval(&z) - (z[2] - h.slope * z[1])).abs() < 1e-15);
        const M: usize = 1;
        for j in 0..nx + nu {
            let zd: Vec<Dual<M>> = z.iter().enumerate().map(|(i, &v)| if i == j { Dual::var(v, 0) } else { Dual::cst(v) }).collect();
            let mut c = vec![Dual::<M>::zero(); nc];
            f.path_constraints(t, &zd[..nx], &zd[nx..], &mut c);
            let ad = c[row].eps[0];
            let e = 1e-6 * (1.0 + z[j].abs());
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[j] += e;
            zm[j] -= e;
            let fd = (eval(&zp) - eval(&zm)) / (2.0 * e);
            assert!((ad - fd).abs() < 1e-6, "column {j}: dual {ad} vs FD {fd}");
            let want = match j {
                1 => -h.slope,
                2 => 1.0,
                _ => 0.0,
            };
            assert!((ad - want).abs() < 1e-12, "column {j}: {ad} vs {want}");
        }
        for a in [Activity::SitToStand, Activity::StandToSit, Activity::SeatedReach, Activity::LowChair] {
            let q = build_activity_problem(a, &task, &scenario, &settings).unwrap();
            assert_eq!(q.functions.hamstring, None, "{a:?}");
        }
        // the setting: a parallel shift of the line, range-checked by name
        let loose = TaskSettings { hamstring_hip_at_straight_knee_deg: 71.0, ..Default::default() }.hamstring();
        assert!((loose.hip_at_straight_knee_rad.to_degrees() - 71.0).abs() < 1e-12 && loose.slope == h.slope);
        let e = TaskSettings { hamstring_hip_at_straight_knee_deg: 130.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "hamstring_hip_at_straight_knee_deg");
    }

    #[test]
    fn task_settings_are_checked_by_name() {
        TaskSettings::default().validate().unwrap();
        let e = TaskSettings { reach_window: (0.6, 0.5), ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "reach_window.1");
        let e = TaskSettings { low_chair_knee_deg: 130.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "low_chair_knee_deg");
    }

    #[test]
    fn the_shoulder_sits_at_winters_height_when_standing() {
        // standing, the shoulder is 0.818 H above the floor to within the forward lean of the
        // upper trunk (its axis leans by the model's thoracic kyphosis)
        let model = Model::default_patient();
        let task = TaskSettings::default();
        let q = standing_posture(&model, &StsSettings::default());
        let kin = kinematics(&model, &q);
        let r = ReachTask { shoulder_local_m: shoulder_local(&model, &task), target_m: [0.0; 2], arm_length_m: 1.0, window_s: (0.0, 1.0) };
        let sh = r.shoulder(&model, &q, kin.joint_positions[N - 1]);
        let h = 1.76;
        let height = sh[1] - floor_y(&model);
        let vertex = kin.vertex[1] - floor_y(&model);
        // the vertex-to-shoulder distance is 0.182 H along the axis, so vertically at most that
        let drop = vertex - height;
        assert!(drop <= 0.182 * h + 1e-12 && drop > 0.95 * 0.182 * h, "vertex {vertex}, shoulder {height}");
    }

    #[test]
    fn the_reach_row_is_the_shoulder_distance_over_the_arm_length_in_its_window_only() {
        let model = Model::default_patient();
        let q = standing_posture(&model, &StsSettings::default());
        let kin = kinematics(&model, &q);
        let r = ReachTask { shoulder_local_m: [0.02, 0.05], target_m: [0.3, -0.07], arm_length_m: 0.7, window_s: (1.0, 2.0) };
        let sh = r.shoulder(&model, &q, kin.joint_positions[N - 1]);
        // independent: the upper trunk's frame from the body angle of the kinematics
        let th = kin.body_angles[N - 1];
        let p = kin.joint_positions[N - 1];
        let ex = [p[0] + th.cos() * 0.02 - th.sin() * 0.05, p[1] + th.sin() * 0.02 + th.cos() * 0.05];
        assert!((sh[0] - ex[0]).abs() < 1e-12 && (sh[1] - ex[1]).abs() < 1e-12);
        assert_eq!(r.weight(1.5), 1.0);
        assert_eq!(r.weight(0.5), 1e-6);
        assert_eq!(r.weight(2.5), 1e-6);
    }

    #[test]
    fn the_closest_seated_reach_uses_the_problems_own_bounds_and_fused_rows() {
        // fusion S1-L5-L4: the fused levels start at neutral (0) and their rows let them flex by
        // 2 x 0.75 deg (the fused angle within 0.75 deg of the start, the level within 0.75 deg
        // of it); the free levels and T6-T5 reach their range's flexion end, the hip its 120 deg
        let sc = Scenario::named("fusion-S1-L5-L4").unwrap();
        let task = TaskSettings::default();
        let st = StsSettings::default();
        let p = build_activity_problem(Activity::SeatedReach, &task, &task.scenario_for(Activity::SeatedReach, &sc), &st).unwrap();
        let far = most_flexed_angles(&p);
        let range = crate::model::anthropometry::JOINT_RANGE_DEG;
        for j in 2..N {
            let expected = if p.functions.fused_joints.contains(&j) { 2.0 * crate::model::anthropometry::FUSED_HALF_RANGE_DEG } else { range[j].1 };
            assert!((far[j].to_degrees() - expected).abs() < 1e-9, "joint {j}: {} vs {expected}", far[j].to_degrees());
        }
        // the closest reach is the shoulder distance of that posture with the hip 1 deg short of
        // its range (the distance falls monotonically with the hip flexion here)
        let model = &p.functions.model;
        let target = hand_target(Activity::SeatedReach, model, &task).unwrap();
        let mut q = sitting_posture(model, &st);
        q[3..N].copy_from_slice(&far[3..N]);
        q[2] = (range[2].1 - REACH_HIP_MARGIN_DEG).to_radians();
        let r = ReachTask { shoulder_local_m: shoulder_local(model, &task), target_m: target, arm_length_m: 1.0, window_s: (0.0, 0.0) };
        let sh = r.shoulder(model, &q, kinematics(model, &q).joint_positions[N - 1]);
        let d = ((sh[0] - target[0]).powi(2) + (sh[1] - target[1]).powi(2)).sqrt();
        assert!((closest_seated_reach_m(&p, &task) - d).abs() < 1e-12);
        // docs/activities.md: 0.8695 m, and the last degree of hip flexion about 7 mm of reach
        assert!((d - 0.8695).abs() < 5e-4, "{d}");
        q[2] = range[2].1.to_radians();
        let sh = r.shoulder(model, &q, kinematics(model, &q).joint_positions[N - 1]);
        let d120 = ((sh[0] - target[0]).powi(2) + (sh[1] - target[1]).powi(2)).sqrt();
        assert!((d - d120 - 0.007).abs() < 1e-3, "{d} at 119 deg, {d120} at 120 deg");
        // more than the arm: this spine cannot reach the floor, and is asked for exactly that
        let arm = task.arm_length_fraction * 1.76;
        assert!(d > arm + 0.05);
        assert_eq!(p.functions.reach.as_ref().unwrap().arm_length_m, d);
        // the normal spine reaches the floor with its arm
        let p = build_activity_problem(Activity::SeatedReach, &task, &task.scenario_for(Activity::SeatedReach, &Scenario::default()), &st).unwrap();
        assert!(closest_seated_reach_m(&p, &task) < arm);
        assert!((p.functions.reach.as_ref().unwrap().arm_length_m - arm).abs() < 1e-12);
    }

    #[test]
    fn every_activity_builds_a_valid_problem_with_its_rows() {
        let sc = Scenario::named("fusion-S1-L5-L4").unwrap();
        let task = TaskSettings::default();
        for a in Activity::ALL {
            let (s, st) = (task.scenario_for(a, &sc), task.settings_for(a, &StsSettings::default()));
            let p = build_activity_problem(a, &task, &s, &st).unwrap();
            p.validate().unwrap();
            let reach = p.functions.reach.is_some();
            assert_eq!(reach, matches!(a, Activity::SeatedReach | Activity::PickUp), "{a:?}");
            assert!((p.bounds.final_time.upper - s.duration_s).abs() < 1e-12);
        }
        // every activity takes the settings' transcription (one mesh for the whole union)
        for transcription in crate::sts::Transcription::ALL {
            let st = StsSettings { transcription, ..StsSettings::default() };
            for a in Activity::ALL {
                assert_eq!(task.settings_for(a, &st).transcription, transcription, "{a:?}");
            }
        }
        // the low chair is the sit-to-stand from its own seat
        let p = build_activity_problem(Activity::LowChair, &task, &sc, &task.settings_for(Activity::LowChair, &StsSettings::default())).unwrap();
        let q = p.bounds.initial_state.lower[1].to_degrees();
        assert!((q - 110.0).abs() < 1e-9);
    }
}
