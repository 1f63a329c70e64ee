//! The optimal-control problem of the sit-to-stand (Eq. 8–9) in implicit (inverse-dynamics)
//! form, as [`OcpFunctions`].
//!
//! States `x = (q, q̇, q̈, c)`: 10 joint angles (rad), velocities, accelerations, and one
//! constant `c_k` per fused level (its fused angle, rad; ċ = 0). Controls `(jerk, F_seat)`: the
//! 10 joint jerks (rad/s³) and the vertical seat reaction at the hip point (N). The dynamics are
//! linear (`q̇' = q̈`, `q̈' = jerk`); the active torques come from inverse dynamics:
//!
//! `u = ID(q, q̇, q̈) − passive(q, q̇) − Qseat`, with `Qseat_j = s_j (x_hip − x_j) F_seat`
//! the generalised force of the seat reaction (only the ankle and knee move the hip point).

use crate::model::{kinematics, point_dynamics, Model, FIRST_LUMBAR_JOINT, N_JOINTS};
use crate::spine::disc::{EXTENSION, FLEXION};
use crate::spine::{LumbarLevel, NEUTRAL_ANGLE_RAD};
use crate::scalar::Scalar;
use crate::collocation::OcpFunctions;

const N: usize = N_JOINTS;

/// Rows of the path constraints, in order.
/// (Force rows are divided by the body weight W, torque rows by the strength: all O(1).)
pub const C_TORQUE: usize = 0; // 10 rows: u_i / u_max,i ∈ [−1, 1]
pub const C_COP_HEEL: usize = N; // (M − h·Fx − x_heel·Fy) / W ≥ 0
pub const C_COP_TOE: usize = N + 1; // (x_toe·Fy − (M − h·Fx)) / W ≥ 0
pub const C_GROUND_FY: usize = N + 2; // Fy / W ≥ 0
pub const C_SEAT: usize = N + 3; // (F_seat − cap(t)) / W ≤ 0
pub const C_HIP_HEIGHT: usize = N + 4; // y_hip − y_hip,sit ≥ −compliance
pub const C_SEATED_X: usize = N + 5; // before seat-off: (x_hip − x_hip,sit) ∈ ±compliance
pub const C_SEATED_Y: usize = N + 6; // before seat-off: (y_hip − y_hip,sit) ∈ ±compliance
pub const C_FUSED: usize = N + 7; // q_j − c_k ∈ ±half range, one per fused level

/// Half-width (rad) of the C¹ smoothing of the disc law's kink at the geometric zero: 0.5°.
pub const DISC_KINK_SMOOTHING_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Half-width (N) of the C² smoothing of the slack clamps of the ligaments that can go slack
/// (ALL, PLL, CL: `crate::spine::ligament::ligament_force_smoothed`): 0.01 N. A stiffness-
/// factor-1 ALL carries 4 N/mm at its slack point, so that is 0.0025 mm of elongation; each such
/// force is at most 3·0.01/16 ≈ 0.0019 N (times 1 + f·dε/dt when lengthening) above the model's,
/// and only within 0.01 N of slack.
/// The cohort motion seen to stall on the kink (p0301, docs/sit-to-stand.md, "The ligaments'
/// slack point") converges with 0.001 N (104 iterations) to 1 N (63–70) and stalls with
/// 0.0001 N; 0.01 N is a decade inside that range, and the plan is the same to 0.0003° across it.
pub const LIGAMENT_SLACK_SMOOTHING_N: f64 = 0.01;

/// The passive joint torques of the model (N·m) with the kinks of the disc law and of the
/// ligaments' slack clamps smoothed.
///
/// Table 2's disc law has a linear term p3·|φ| whose slope differs between the branches
/// (flexion −1.523, extension 23.622 N·m/rad): the torque's slope jumps by 25 N·m/rad at the
/// geometric zero (4.2° of flexion from the neutral posture), where Newton-type solvers cycle.
/// Here p3·|φ| is read as its even part ½(p3f − p3e)·|φ| plus the odd, smooth ½(p3f + p3e)·φ,
/// and |φ| in the even part is replaced by √(φ² + ε²) − ε with ε = 0.5°: the torque changes by
/// at most ½·25.1·ε·k ≈ 0.11·k N·m (k the stiffness factor), at φ = 0 only.
///
/// A ligament that can go slack (c < 0 in Table 2: ALL, PLL, CL) carries F = max(0, F_k): its
/// slope in the elongation jumps from 0 to about 4 N/mm (ALL) where it goes slack, another kink
/// Newton's method cycles on when the optimum puts a ligament there. That slack clamp is a
/// C² ramp of half-width [`LIGAMENT_SLACK_SMOOTHING_N`] here (`crate::spine::passive_torques_smoothed`).
pub fn smooth_passive_torques<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N]) -> [S; N] {
    let mut t = [S::zero(); N];
    let b = 0.5 * (FLEXION.p3 - EXTENSION.p3) * model.spine.stiffness_factor;
    let eps = DISC_KINK_SMOOTHING_RAD;
    for (k, level) in LumbarLevel::ALL.iter().enumerate() {
        let j = FIRST_LUMBAR_JOINT + k;
        t[j] = crate::spine::passive_torques_smoothed(*level, q[j], qd[j], model.spine.stiffness_factor, LIGAMENT_SLACK_SMOOTHING_N).total();
        let phi = q[j] + NEUTRAL_ANGLE_RAD[level.index()];
        let smooth_abs = (phi * phi + eps * eps).sqrt() - eps;
        // the disc torque enters the passive torque with a minus sign (it resists)
        t[j] -= (smooth_abs - phi.abs()) * b;
    }
    t
}

/// The sit-to-stand as an optimal-control problem (see the module docs).
#[derive(Clone, Debug)]
pub struct StsFunctions {
    pub model: Model,
    /// Joint index of each fused level.
    pub fused_joints: Vec<usize>,
    /// 1 / u_max per joint (1/(N·m)).
    pub inv_strength: [f64; N],
    /// √wᵢ (s³).
    pub sqrt_jerk_weight: [f64; N],
    /// Seat-off time (s): the seat force must vanish from then on.
    pub seat_off_time_s: f64,
    /// Seat-contact time (s): the seat carries weight, and holds the hip point, from this time
    /// until `seat_off_time_s`. 0 for the sit-to-stand (seated from the start); later for a
    /// motion that sits down (`crate::activity`). `f64::INFINITY` for a motion without a seat.
    pub seat_on_time_s: f64,
    /// A hand-reach task ([`ReachTask`]): one more path-constraint row, after the fused rows.
    /// `None` for the sit-to-stand.
    pub reach: Option<ReachTask>,
    /// The two-joint hamstrings' limit on hip flexion with the knee extended
    /// ([`HamstringLimit`]): one more path-constraint row, after the reach row. `None` for the
    /// sit-to-stand (and every activity but the pick-up; docs/model.md says why).
    pub hamstring: Option<HamstringLimit>,
    /// Largest seat force before seat-off (N).
    pub seat_cap_n: f64,
    /// Body weight (N), the scale of the force rows.
    pub weight_n: f64,
    /// Height of the hip point in sitting (m, from the ankle).
    pub sitting_hip_height_m: f64,
    /// Horizontal position of the hip point in sitting (m, from the ankle).
    pub sitting_hip_x_m: f64,
}

/// A reach of the hands for a model without arms: the shoulder is a point fixed in the upper
/// trunk (body 9), the arm a free length, and the hands reach `target_m` when the target lies
/// within `arm_length_m` of the shoulder. Enforced over the time window `window_s` (the hands
/// held at the target), by the path-constraint row [`C_FUSED`] + n_fused:
/// `w(t)·|shoulder − target|²/L² ≤ 1`, w = 1 inside the window and 1e-6 outside it (then the
/// row allows 1000 arm lengths, i.e. is inactive, with the same sparsity at every point).
#[derive(Clone, Debug, PartialEq)]
pub struct ReachTask {
    /// The shoulder in the upper-trunk frame (m, from the T6–T5 joint).
    pub shoulder_local_m: [f64; 2],
    /// The point the hands reach (m, from the ankle; the floor is at y = −ankle height).
    pub target_m: [f64; 2],
    /// Shoulder-to-hand length (m).
    pub arm_length_m: f64,
    /// The time window (s) over which the hands stay within reach of the target.
    pub window_s: (f64, f64),
}

impl ReachTask {
    /// The shoulder position (m, from the ankle) at posture `q`, given the T6–T5 joint position
    /// `t6t5` of the same posture: the upper trunk's global angle is Σᵢ (offsetᵢ + signᵢ·qᵢ).
    pub fn shoulder<S: Scalar>(&self, model: &Model, q: &[S], t6t5: [S; 2]) -> [S; 2] {
        let mut th = S::zero();
        for i in 0..N {
            th = th + q[i] * model.joint_sign[i] + model.joint_offset_rad[i];
        }
        let (c, s) = (th.cos(), th.sin());
        let [lx, ly] = self.shoulder_local_m;
        [t6t5[0] + c * lx - s * ly, t6t5[1] + s * lx + c * ly]
    }

    /// 1 inside the reach window, 1e-6 outside.
    pub fn weight(&self, t: f64) -> f64 {
        if t >= self.window_s.0 - 1e-9 && t <= self.window_s.1 + 1e-9 {
            1.0
        } else {
            1e-6
        }
    }
}

/// The passive hip-flexion limit of the two-joint hamstrings: with the knee extended the hip
/// flexes only as far as the hamstrings stretch (a straight-leg raise), with the knee flexed to
/// the one-joint range (120°, the hip's state bound). With constant moment arms the hamstrings'
/// length is linear in the hip and knee angles, so a fixed largest length is the line
/// `hip ≤ hip_at_straight_knee + slope · knee` (Gajdosik et al. 1993; docs/model.md, "Hamstrings"),
/// and with the state bound the hip's upper limit is `min(120°, that line)`
/// ([`HamstringLimit::hip_max_rad`]). The row is the line alone,
/// `(q_hip − slope · q_knee) ≤ hip_at_straight_knee` (rad): linear, so smooth, with the same
/// sparsity everywhere; the min with 120° is the state bound, not smoothed (a corner of the
/// feasible set, exact on both sides).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HamstringLimit {
    /// Largest hip flexion with the knee fully extended (rad).
    pub hip_at_straight_knee_rad: f64,
    /// Hip flexion gained per unit of knee flexion at the limit (rad/rad): the hamstrings' knee
    /// moment arm over their hip moment arm.
    pub slope: f64,
}

/// Passive straight-leg raise, pelvis and opposite thigh strapped: 61° ± 6.7° (30 men;
/// Gajdosik, Rieck, Sullivan & Wightman, J Orthop Sports Phys Ther 1993;18(5):614–618).
pub const HAMSTRING_HIP_AT_STRAIGHT_KNEE_DEG: f64 = 61.0;
/// Passive knee extension with the hip at 90°: the knee stops 31° ± 7.5° short of extension
/// (the same 30 men, the same paper).
pub const HAMSTRING_KNEE_AT_HIP_90_DEG: f64 = 31.0;

impl HamstringLimit {
    /// The line through Gajdosik et al.'s two mean limits: (knee 0°, hip 61°) and (knee 31°,
    /// hip 90°), slope 29/31 = 0.935; it meets the hip's 120° at knee 63.1°.
    pub fn gajdosik_1993() -> Self {
        Self::through(HAMSTRING_HIP_AT_STRAIGHT_KNEE_DEG, (HAMSTRING_KNEE_AT_HIP_90_DEG, 90.0))
    }

    /// The line through (knee 0°, hip `hip_at_straight_knee_deg`) and (knee, hip) = `point_deg`.
    pub fn through(hip_at_straight_knee_deg: f64, point_deg: (f64, f64)) -> Self {
        let slope = (point_deg.1 - hip_at_straight_knee_deg) / point_deg.0;
        HamstringLimit { hip_at_straight_knee_rad: hip_at_straight_knee_deg.to_radians(), slope }
    }

    /// The row's value at hip flexion `hip` and knee flexion `knee` (rad): ≤ the bound
    /// `hip_at_straight_knee_rad` when the hamstrings allow the posture.
    pub fn row<S: Scalar>(&self, hip: S, knee: S) -> S {
        hip - knee * self.slope
    }

    /// The hip's upper limit (rad) at knee flexion `knee` (rad) with the hip's one-joint bound
    /// `hip_bound` (rad): min(hip_bound, hip_at_straight_knee + slope · knee).
    pub fn hip_max_rad(&self, knee: f64, hip_bound: f64) -> f64 {
        hip_bound.min(self.hip_at_straight_knee_rad + self.slope * knee)
    }
}

/// Everything the constraints and residuals need at one point.
pub struct PointQuantities<S> {
    /// Active joint torques u (N·m).
    pub torques: [S; N],
    /// Ground reaction on the feet with the seat carrying `F_seat` (N).
    pub ground_force: [S; 2],
    /// Ground moment about the ankle (N·m).
    pub ground_moment: S,
    /// Hip point (m).
    pub hip: [S; 2],
    /// Joint positions (m), ankle … T6–T5.
    pub joint_positions: [[S; 2]; N],
}

impl StsFunctions {
    pub fn n_fused(&self) -> usize {
        self.fused_joints.len()
    }

    /// The row of the hamstring limit (meaningful when `hamstring` is set): after the reach row.
    pub fn hamstring_row(&self) -> usize {
        C_FUSED + self.n_fused() + usize::from(self.reach.is_some())
    }

    fn split<S: Scalar>(x: &[S]) -> ([S; N], [S; N], [S; N]) {
        let q: [S; N] = std::array::from_fn(|i| x[i]);
        let qd: [S; N] = std::array::from_fn(|i| x[N + i]);
        let qdd: [S; N] = std::array::from_fn(|i| x[2 * N + i]);
        (q, qd, qdd)
    }

    /// Active torques, ground reaction (seat force included) and hip position at state `x`
    /// with seat force `seat_n` (N).
    pub fn quantities<S: Scalar>(&self, x: &[S], seat_n: S) -> PointQuantities<S> {
        let m = &self.model;
        let (q, qd, qdd) = Self::split(x);
        let d = point_dynamics(m, &q, &qd, &qdd);
        let mut tau = d.torques;
        let passive = smooth_passive_torques(m, &q, &qd);
        for i in 0..N {
            tau[i] -= passive[i];
        }
        let hip = d.joint_positions[2];
        for (j, t) in tau.iter_mut().enumerate().take(2) {
            let p = d.joint_positions[j];
            *t -= (hip[0] - p[0]) * seat_n * m.joint_sign[j];
        }
        // The seat carries F_seat upward at the hip point: the ground supplies the rest.
        let ground_force = [d.ground_force[0], d.ground_force[1] - seat_n];
        let ground_moment = d.ground_moment - hip[0] * seat_n;
        PointQuantities { torques: tau, ground_force, ground_moment, hip, joint_positions: d.joint_positions }
    }

    /// Whether the seat carries weight at time `t`: from seat contact (`seat_on_time_s`, 0 for
    /// the sit-to-stand) until seat-off.
    pub fn on_seat(&self, t: f64) -> bool {
        t >= self.seat_on_time_s - 1e-9 && t < self.seat_off_time_s - 1e-9
    }

    /// 1 while seated (before seat-off), 1e-6 from seat-off on: the seated rows then allow
    /// ±1 km, i.e. they are inactive, but keep the same sparsity at every point (the
    /// transcription probes the structure once, at a few times).
    pub fn seated(&self, t: f64) -> f64 {
        if self.on_seat(t) {
            1.0
        } else {
            1e-6
        }
    }

    /// The seat-force cap at time `t` (N): `seat_cap_n` before seat-off, 0 from then on.
    pub fn seat_cap(&self, t: f64) -> f64 {
        if self.on_seat(t) {
            self.seat_cap_n
        } else {
            0.0
        }
    }
}

impl OcpFunctions for StsFunctions {
    fn n_states(&self) -> usize {
        3 * N + self.n_fused()
    }
    fn n_controls(&self) -> usize {
        N + 1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], xdot: &mut [S]) {
        for i in 0..N {
            xdot[i] = x[N + i];
            xdot[N + i] = x[2 * N + i];
            xdot[2 * N + i] = u[i];
        }
        for k in 0..self.n_fused() {
            xdot[3 * N + k] = S::zero();
        }
    }
    fn n_path_residuals(&self) -> usize {
        2 * N
    }
    /// Eq. (9): (uᵢ/uᵢmax) and √wᵢ·jerkᵢ.
    fn path_residuals<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], r: &mut [S]) {
        self.residuals_from(&self.quantities(x, u[N]), u, r);
    }
    fn n_path_constraints(&self) -> usize {
        C_FUSED + self.n_fused() + usize::from(self.reach.is_some()) + usize::from(self.hamstring.is_some())
    }
    fn path_constraints<S: Scalar>(&self, t: f64, x: &[S], u: &[S], c: &mut [S]) {
        self.constraints_from(&self.quantities(x, u[N]), t, x, u, c);
    }
    /// One [`StsFunctions::quantities`] for both: the model pass is most of the work.
    fn path_residuals_and_constraints<S: Scalar>(&self, t: f64, x: &[S], u: &[S], r: &mut [S], c: &mut [S]) {
        let pq = self.quantities(x, u[N]);
        self.residuals_from(&pq, u, r);
        self.constraints_from(&pq, t, x, u, c);
    }
    /// Seat contact and seat-off: the seat force may jump there (to 0 at seat-off), and with it
    /// every torque of the cost. Infinite or out-of-motion times are dropped by the transcription.
    fn jump_times(&self) -> Vec<f64> {
        [self.seat_on_time_s, self.seat_off_time_s].into_iter().filter(|t| t.is_finite()).collect()
    }
    fn n_boundary_constraints(&self) -> usize {
        1
    }
    /// The whole-body COM over the feet when standing.
    fn boundary_constraints<S: Scalar>(&self, _x0: &[S], xf: &[S], c: &mut [S]) {
        let q: [S; N] = std::array::from_fn(|i| xf[i]);
        c[0] = kinematics(&self.model, &q).whole_body_com[0];
    }
}

impl StsFunctions {
    /// Eq. (9)'s residuals from the point quantities.
    fn residuals_from<S: Scalar>(&self, pq: &PointQuantities<S>, u: &[S], r: &mut [S]) {
        for i in 0..N {
            r[i] = pq.torques[i] * self.inv_strength[i];
            r[N + i] = u[i] * self.sqrt_jerk_weight[i];
        }
    }

    /// The path constraints from the point quantities.
    fn constraints_from<S: Scalar>(&self, pq: &PointQuantities<S>, t: f64, x: &[S], u: &[S], c: &mut [S]) {
        let seat = u[N];
        for i in 0..N {
            c[C_TORQUE + i] = pq.torques[i] * self.inv_strength[i];
        }
        let h = self.model.feet.ankle_height_m;
        let w = 1.0 / self.weight_n;
        let [fx, fy] = pq.ground_force;
        let num = pq.ground_moment - fx * h; // x_cop · Fy
        c[C_COP_HEEL] = (num - fy * self.model.feet.heel_x_m) * w;
        c[C_COP_TOE] = (fy * self.model.feet.toe_x_m - num) * w;
        c[C_GROUND_FY] = fy * w;
        c[C_SEAT] = (seat - self.seat_cap(t)) * w;
        c[C_HIP_HEIGHT] = pq.hip[1] - self.sitting_hip_height_m;
        let seated = self.seated(t);
        c[C_SEATED_X] = (pq.hip[0] - self.sitting_hip_x_m) * seated;
        c[C_SEATED_Y] = (pq.hip[1] - self.sitting_hip_height_m) * seated;
        for (k, &j) in self.fused_joints.iter().enumerate() {
            c[C_FUSED + k] = x[j] - x[3 * N + k];
        }
        if let Some(reach) = &self.reach {
            let sh = reach.shoulder(&self.model, &x[..N], pq.joint_positions[N - 1]);
            let (dx, dy) = (sh[0] - reach.target_m[0], sh[1] - reach.target_m[1]);
            let l2 = reach.arm_length_m * reach.arm_length_m;
            c[C_FUSED + self.n_fused()] = (dx * dx + dy * dy) * (reach.weight(t) / l2);
        }
        if let Some(h) = &self.hamstring {
            c[self.hamstring_row()] = h.row(x[2], x[1]);
        }
    }
}
