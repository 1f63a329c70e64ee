//! Kinematics and dynamics of the planar chain: Eq. (7), u = M(q) q̈ + C(q, q̇) + G(q).
//!
//! Every function works on fixed-size arrays (no heap allocation) and, where derivatives are
//! needed, is generic over [`Scalar`] so that the same code gives values (`f64`) and exact first
//! derivatives ([`Dual`]).
//!
//! Notation: body `i` (0…9) hangs on joint `i`; its global angle is
//! θᵢ = θᵢ₋₁ + offsetᵢ + signᵢ·qᵢ (θ₋₁ = 0, the ground); pᵢ is the position of joint `i`
//! (p₀ = ankle = origin), cᵢ the COM of body `i`.

use super::{Model, FIRST_LUMBAR_JOINT, N_JOINTS};
use crate::scalar::{Dual, Scalar};
use crate::spine::{joint_passive_torque, LumbarLevel};

const N: usize = N_JOINTS;

/// Positions (m, origin at the ankle, x anterior, y superior) and the clinical angles (rad).
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<S> {
    /// Joint positions p₀ (ankle) … p₉ (T6–T5).
    pub joint_positions: [[S; 2]; N],
    /// The vertex of the head (tip of the upper trunk).
    pub vertex: [S; 2],
    /// COM of each body (shanks … upper trunk).
    pub com_positions: [[S; 2]; N],
    /// Global angle of each body frame (rad, positive z: the top of an upright body moves back).
    pub body_angles: [S; N],
    /// Whole-body COM, feet included.
    pub whole_body_com: [S; 2],
    /// Pelvic tilt (rad): angle from the vertical of the line hip axis → middle of the S1 endplate,
    /// posterior tilt positive (the hip axis in front of the S1 endplate). Zero: that line vertical.
    pub pelvic_tilt: S,
    /// Lumbar lordosis (rad): the angle between the S1 endplate and the lower endplate of T12,
    /// = Σ over S1–L5 … L1–T12 of (neutral lordosis − q); grows with lordosis (extension).
    pub lumbar_lordosis: S,
    /// Hip flexion (rad): thigh relative to the pelvis, = q₂ (0 with a vertical thigh and the pelvis
    /// at its standing tilt).
    pub hip_flexion: S,
    /// Sacral slope (rad): SS = PI − PT, the S1 endplate's angle to the horizontal.
    pub sacral_slope: S,
}

#[inline]
fn rot<S: Scalar>(c: S, s: S, v: [f64; 2]) -> [S; 2] {
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

#[inline]
fn cross<S: Scalar>(a: [S; 2], b: [S; 2]) -> S {
    a[0] * b[1] - a[1] * b[0]
}

/// Global body angles, their cosines and sines, joint positions and COM offsets.
struct Frames<S> {
    angle: [S; N],
    /// Global vector from joint i to joint i+1 (to the vertex for i = 9).
    link: [[S; 2]; N],
    /// Global vector from joint i to COM i.
    com: [[S; 2]; N],
}

#[inline]
#[allow(clippy::needless_range_loop)] // three arrays indexed together
fn frames<S: Scalar>(model: &Model, q: &[S; N]) -> Frames<S> {
    let z = S::zero();
    let mut f = Frames { angle: [z; N], link: [[z; 2]; N], com: [[z; 2]; N] };
    let mut th = z;
    for i in 0..N {
        th = th + q[i] * model.joint_sign[i] + model.joint_offset_rad[i];
        let (c, s) = (th.cos(), th.sin());
        f.angle[i] = th;
        f.link[i] = rot(c, s, model.segments[i].tip_m);
        f.com[i] = rot(c, s, model.segments[i].com_m);
    }
    f
}

/// Joint positions from the frames: the ankle at the origin, each joint at the tip of the link
/// below it.
#[inline]
fn joint_positions<S: Scalar>(f: &Frames<S>) -> [[S; 2]; N] {
    let mut p = [[S::zero(); 2]; N];
    for i in 1..N {
        p[i] = [p[i - 1][0] + f.link[i - 1][0], p[i - 1][1] + f.link[i - 1][1]];
    }
    p
}

/// Positions of every joint and COM, whole-body COM, pelvic tilt, lumbar lordosis, hip flexion
/// and sacral slope at posture `q` (rad).
pub fn kinematics<S: Scalar>(model: &Model, q: &[S; N]) -> Kinematics<S> {
    let f = frames(model, q);
    let z = S::zero();
    let p = joint_positions(&f);
    let mut c = [[z; 2]; N];
    let mut acc = [z; 2];
    for i in 0..N {
        c[i] = [p[i][0] + f.com[i][0], p[i][1] + f.com[i][1]];
        let m = model.segments[i].mass_kg;
        acc = [acc[0] + c[i][0] * m, acc[1] + c[i][1] * m];
    }
    let fm = model.feet.mass_kg;
    let total = model.total_mass_kg();
    let whole = [(acc[0] + fm * model.feet.com_m[0]) / total, (acc[1] + fm * model.feet.com_m[1]) / total];
    let vertex = [p[N - 1][0] + f.link[N - 1][0], p[N - 1][1] + f.link[N - 1][1]];
    let pelvic_tilt = f.angle[2];
    let mut ll = z;
    for k in 0..6 {
        ll += S::cst(model.neutral_lordosis_rad[k]) - q[FIRST_LUMBAR_JOINT + k];
    }
    Kinematics {
        joint_positions: p,
        vertex,
        com_positions: c,
        body_angles: f.angle,
        whole_body_com: whole,
        pelvic_tilt,
        lumbar_lordosis: ll,
        hip_flexion: q[2],
        sacral_slope: S::cst(model.pelvic_incidence_rad) - pelvic_tilt,
    }
}

/// Recursive Newton–Euler (planar, fixed base with gravity as a base acceleration). Returns the
/// joint torques and the force and moment (about the ankle) that the feet exert on the shanks.
#[inline]
fn rnea<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N], qdd: &[S; N], gravity: f64) -> ([S; N], [S; 2], S) {
    rnea_in(model, &frames(model, q), qd, qdd, gravity)
}

/// [`rnea`] on frames already computed.
#[inline]
fn rnea_in<S: Scalar>(model: &Model, f: &Frames<S>, qd: &[S; N], qdd: &[S; N], gravity: f64) -> ([S; N], [S; 2], S) {
    let z = S::zero();
    // forward pass: angular velocity/acceleration, COM accelerations
    let mut w = z;
    let mut al = z;
    let mut a_joint = [z, S::cst(gravity)]; // base accelerates upward at g (gravity trick)
    let mut a_com = [[z; 2]; N];
    let mut alpha = [z; N];
    for i in 0..N {
        let sg = model.joint_sign[i];
        w += qd[i] * sg;
        al += qdd[i] * sg;
        alpha[i] = al;
        let w2 = w * w;
        let r = f.com[i];
        a_com[i] = [a_joint[0] - al * r[1] - w2 * r[0], a_joint[1] + al * r[0] - w2 * r[1]];
        let l = f.link[i];
        a_joint = [a_joint[0] - al * l[1] - w2 * l[0], a_joint[1] + al * l[0] - w2 * l[1]];
    }
    // backward pass: force F (from parent on body i) and moment Nm about joint i
    let mut tau = [z; N];
    let mut force = [z; 2];
    let mut moment = z;
    for i in (0..N).rev() {
        let seg = &model.segments[i];
        let fi = [a_com[i][0] * seg.mass_kg, a_com[i][1] * seg.mass_kg];
        // moment about joint i: I α + r_c × m a_c + link × F_{i+1} + N_{i+1}
        moment = alpha[i] * seg.inertia_kg_m2 + cross(f.com[i], fi) + cross(f.link[i], force) + moment;
        force = [fi[0] + force[0], fi[1] + force[1]];
        tau[i] = moment * model.joint_sign[i];
    }
    (tau, force, moment)
}

/// Joint torques (N·m) that produce the motion (q, q̇, q̈) (rad, rad/s, rad/s²), passive elements
/// excluded: the right-hand side M q̈ + C + G of Eq. (7).
pub fn inverse_dynamics<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N], qdd: &[S; N]) -> [S; N] {
    rnea(model, q, qd, qdd, model.gravity_m_s2).0
}

/// C(q, q̇) + G(q) of Eq. (7) (N·m): inverse dynamics at zero acceleration.
pub fn bias_forces<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N]) -> [S; N] {
    inverse_dynamics(model, q, qd, &[S::zero(); N])
}

/// G(q) of Eq. (7) (N·m): the torques that hold posture `q` still.
pub fn gravity_forces<S: Scalar>(model: &Model, q: &[S; N]) -> [S; N] {
    let z = [S::zero(); N];
    inverse_dynamics(model, q, &z, &z)
}

/// Passive joint torques (N·m, generalised forces along +q): the lumbar discs and ligaments at the
/// six lumbar joints (`crate::spine::joint_passive_torque` with the patient's stiffness factor);
/// zero at the ankle, knee, hip and T6–T5.
pub fn passive_torques<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N]) -> [S; N] {
    let mut t = [S::zero(); N];
    for (k, level) in LumbarLevel::ALL.iter().enumerate() {
        let j = FIRST_LUMBAR_JOINT + k;
        t[j] = joint_passive_torque(*level, q[j], qd[j], model.spine.stiffness_factor);
    }
    t
}

/// The residual r = ID(q, q̇, q̈) − passive(q, q̇): the active (muscle) torque u (N·m).
/// With `with_passive = false`, r = ID.
pub fn residual<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N], qdd: &[S; N], with_passive: bool) -> [S; N] {
    let mut r = inverse_dynamics(model, q, qd, qdd);
    if with_passive {
        let p = passive_torques(model, q, qd);
        for i in 0..N {
            r[i] -= p[i];
        }
    }
    r
}

/// M(q) of Eq. (7) (kg·m²) by the composite-rigid-body method:
/// Mᵢⱼ = sᵢsⱼ Σ_{k ≥ max(i,j)} [I_k + m_k (c_k − pᵢ)·(c_k − pⱼ)].
pub fn mass_matrix_generic<S: Scalar>(model: &Model, q: &[S; N]) -> [[S; N]; N] {
    let kin = kinematics(model, q);
    let z = S::zero();
    let p = kin.joint_positions;
    let mut m = [[z; N]; N];
    // composite of bodies i..N: mass, first moment Σ m c, inertia about joint i
    let mut mass = 0.0;
    let mut first = [z; 2];
    let mut sum_i = z; // Σ I_k + m_k |c_k|² (about the origin)
    for i in (0..N).rev() {
        let seg = &model.segments[i];
        let c = kin.com_positions[i];
        mass += seg.mass_kg;
        first = [first[0] + c[0] * seg.mass_kg, first[1] + c[1] * seg.mass_kg];
        sum_i = sum_i + (c[0] * c[0] + c[1] * c[1]) * seg.mass_kg + seg.inertia_kg_m2;
        // J_i = Σ I + m |c − pᵢ|² = sum_i − 2 pᵢ·first + mass |pᵢ|²
        let pi = p[i];
        let jii = sum_i - (pi[0] * first[0] + pi[1] * first[1]) * 2.0 + (pi[0] * pi[0] + pi[1] * pi[1]) * mass;
        // h = Σ m (c − pᵢ) = first − mass pᵢ
        let h = [first[0] - pi[0] * mass, first[1] - pi[1] * mass];
        let si = model.joint_sign[i];
        m[i][i] = jii;
        for j in 0..i {
            // Σ_{k≥i} m (c−pᵢ)·(c−pⱼ) + I = J_i + (pᵢ − pⱼ)·h
            let d = [pi[0] - p[j][0], pi[1] - p[j][1]];
            let v = (jii + d[0] * h[0] + d[1] * h[1]) * (si * model.joint_sign[j]);
            m[i][j] = v;
            m[j][i] = v;
        }
    }
    m
}

/// M(q) of Eq. (7) (kg·m²), symmetric positive definite.
pub fn mass_matrix(model: &Model, q: &[f64; N]) -> [[f64; N]; N] {
    mass_matrix_generic(model, q)
}

/// Forward dynamics: q̈ solving M q̈ = u + passive − C − G, with `u` the active joint torques
/// (N·m). `None` if M is not positive definite (only for non-finite input).
pub fn forward_dynamics(model: &Model, q: &[f64; N], qd: &[f64; N], u: &[f64; N], with_passive: bool) -> Option<[f64; N]> {
    let m = mass_matrix(model, q);
    let b = bias_forces(model, q, qd);
    let p = if with_passive { passive_torques(model, q, qd) } else { [0.0; N] };
    let mm = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| m[i][j]);
    let rhs = nalgebra::SVector::<f64, N>::from_fn(|i, _| u[i] + p[i] - b[i]);
    let chol = nalgebra::Cholesky::new(mm)?;
    let x = chol.solve(&rhs);
    let out: [f64; N] = std::array::from_fn(|i| x[i]);
    if out.iter().all(|v| v.is_finite()) {
        Some(out)
    } else {
        None
    }
}

/// Kinetic energy ½ q̇ᵀ M q̇ (J).
pub fn kinetic_energy(model: &Model, q: &[f64; N], qd: &[f64; N]) -> f64 {
    let m = mass_matrix(model, q);
    let mut e = 0.0;
    for i in 0..N {
        for j in 0..N {
            e += 0.5 * qd[i] * m[i][j] * qd[j];
        }
    }
    e
}

/// Gravitational potential energy Σ m g y_c of the moving bodies (J, zero at the ankle height).
pub fn potential_energy(model: &Model, q: &[f64; N]) -> f64 {
    let k = kinematics(model, q);
    (0..N).map(|i| model.segments[i].mass_kg * model.gravity_m_s2 * k.com_positions[i][1]).sum()
}

/// What the ground applies to the fixed feet, feet's weight included.
#[derive(Clone, Copy, Debug)]
pub struct GroundReaction<S> {
    /// Force (N), x anterior, y superior.
    pub force: [S; 2],
    /// Moment about the ankle (N·m, about +z).
    pub moment_about_ankle: S,
    /// Centre of pressure on the floor, x from the ankle (m); must lie in
    /// [`super::Feet::heel_x_m`, `super::Feet::toe_x_m`] for balance.
    pub cop_x: S,
}

/// Ground reaction under the fixed feet for the motion (q, q̇, q̈): from the RNEA base force, plus
/// the feet's weight. The COP is where the resultant meets the floor (y = −ankle height), with
/// no free moment: x_cop = (M_ankle − h·F_x) / F_y.
pub fn ground_reaction<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N], qdd: &[S; N]) -> GroundReaction<S> {
    let (_, f_shank, n_shank) = rnea(model, q, qd, qdd, model.gravity_m_s2);
    let (force, moment) = ground_from_shank(model, f_shank, n_shank);
    let h = model.feet.ankle_height_m;
    let cop_x = (moment - force[0] * h) / force[1];
    GroundReaction { force, moment_about_ankle: moment, cop_x }
}

/// The ground's force and moment about the ankle from what the feet exert on the shanks, the
/// feet at rest: R − F_shank − m_f g ŷ = 0;  M_R − N_shank + r_f × (−m_f g ŷ) = 0.
#[inline]
fn ground_from_shank<S: Scalar>(model: &Model, f_shank: [S; 2], n_shank: S) -> ([S; 2], S) {
    let wf = model.feet.mass_kg * model.gravity_m_s2;
    ([f_shank[0], f_shank[1] + wf], n_shank + wf * model.feet.com_m[0])
}

/// Inverse dynamics, ground reaction and joint positions at one point, from one pass over the
/// frames: what the sit-to-stand needs at every collocation point.
#[derive(Clone, Copy, Debug)]
pub struct PointDynamics<S> {
    /// [`inverse_dynamics`] (N·m), passive elements excluded.
    pub torques: [S; N],
    /// [`GroundReaction::force`] (N).
    pub ground_force: [S; 2],
    /// [`GroundReaction::moment_about_ankle`] (N·m).
    pub ground_moment: S,
    /// [`Kinematics::joint_positions`] (m).
    pub joint_positions: [[S; 2]; N],
}

/// [`inverse_dynamics`], [`ground_reaction`] (without the COP division) and the joint positions
/// of [`kinematics`] in one pass: the same arithmetic as the three separate calls, the frames
/// and the Newton–Euler recursion done once.
pub fn point_dynamics<S: Scalar>(model: &Model, q: &[S; N], qd: &[S; N], qdd: &[S; N]) -> PointDynamics<S> {
    let f = frames(model, q);
    let (torques, f_shank, n_shank) = rnea_in(model, &f, qd, qdd, model.gravity_m_s2);
    let (ground_force, ground_moment) = ground_from_shank(model, f_shank, n_shank);
    PointDynamics { torques, ground_force, ground_moment, joint_positions: joint_positions(&f) }
}

/// The residual and its full Jacobian with respect to (q, q̇, q̈).
#[derive(Clone, Copy, Debug)]
pub struct ResidualJacobian {
    /// r = ID(q, q̇, q̈) − passive(q, q̇) (N·m).
    pub value: [f64; N],
    /// ∂rᵢ/∂zⱼ with z = (q, q̇, q̈): columns 0–9 q, 10–19 q̇, 20–29 q̈.
    pub jacobian: [[f64; 3 * N]; N],
}

/// The residual r = ID − passive (or ID alone with `with_passive = false`) and its exact 10×30
/// Jacobian: one dual-number pass seeded on (q, q̇) (20 directions), and ∂r/∂q̈ = M(q).
pub fn residual_jacobian(model: &Model, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], with_passive: bool) -> ResidualJacobian {
    type D = Dual<{ 2 * N }>;
    let qx: [D; N] = std::array::from_fn(|i| D::var(q[i], i));
    let qdx: [D; N] = std::array::from_fn(|i| D::var(qd[i], N + i));
    let qddx: [D; N] = std::array::from_fn(|i| D::cst(qdd[i]));
    let r = residual(model, &qx, &qdx, &qddx, with_passive);
    let m = mass_matrix(model, q);
    let mut out = ResidualJacobian { value: [0.0; N], jacobian: [[0.0; 3 * N]; N] };
    for i in 0..N {
        out.value[i] = r[i].re;
        out.jacobian[i][..2 * N].copy_from_slice(&r[i].eps);
        out.jacobian[i][2 * N..].copy_from_slice(&m[i]);
    }
    out
}
