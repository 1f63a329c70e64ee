//! The predictive sit-to-stand (paper §2.4–2.5, Eq. 8–9) for normal, stiff and fused spines.
//!
//! ```text
//!   min  ∫₀ᵀ Σᵢ (uᵢ/uᵢmax)² + Σᵢ wᵢ·jerkᵢ² dt                     Eq. (9)
//!   s.t. u = ID(q, q̇, q̈) − passive(q, q̇) − Qseat(q, F_seat)      Eq. (7), implicit form
//!        |uᵢ| ≤ uᵢmax, q within the joint ranges, F_seat ≥ 0 and 0 after seat-off,
//!        x_heel·Fy ≤ M − h·Fx ≤ x_toe·Fy, Fy ≥ 0                  centre of pressure in the foot
//!        hip point at or above its sitting height,
//!        |q_fused − c_k| ≤ 0.75° (c_k the fused angle of level k; the sitting posture puts
//!        a fused level at neutral, so c_k stays within ±0.75° of it),
//!        sitting (t = 0) → quiet standing (t = T), zero velocity and acceleration,
//!        the whole-body COM over the feet at T.
//! ```
//!
//! Solved by direct collocation ([`crate::collocation`], trapezoidal by default, Hermite–Simpson
//! selectable) with the Gauss–Newton Hessian; cold solves at 1e-4 polished to 5e-5. With
//! [`Transcription::Converged`]: Hermite–Simpson with junctions at seat-off, the gn-constraints
//! Hessian, one cold run to 1e-6. See `docs/sit-to-stand.md` for every modelling choice and source.

pub mod compare;
pub mod problem;
pub mod scenario;

use std::collections::BTreeMap;

pub use problem::StsFunctions;
pub use scenario::{Scenario, StsSettings, Transcription, CONVERGED_NLP_TOLERANCE, DEFAULT_JOINT_STRENGTH_NM, DEFAULT_SITTING_KNEE_DEG, SCENARIO_NAMES, SEGMENTS_RANGE};

use crate::collocation::{
    Bounds, BoxBounds, CollocationOptions, CollocationSolver, Guess, HessianMode, Interval, Method, OcpProblem,
    OcpSolution,
};
use crate::error::InputError;
use crate::model::anthropometry::{FUSED_HALF_RANGE_DEG, JOINT_RANGE_DEG};
use crate::model::{forward_dynamics, kinematics, Model, FIRST_LUMBAR_JOINT, JOINT_NAMES, N_JOINTS};
use crate::nlp::{IterationInfo, MuStrategy, SolverOptions, SolverStatus};
use crate::spine::{bisect, LumbarLevel, SpineCondition};
use problem::*;

const N: usize = N_JOINTS;

/// Largest joint speed allowed (rad/s) and acceleration (rad/s²): loose numerical bounds.
const SPEED_BOUND: f64 = 15.0;
const ACCELERATION_BOUND: f64 = 300.0;
const JERK_BOUND: f64 = 1.0e4;

/// A motion is *strained* when a joint's peak active torque reaches this share of its strength
/// (`StsSettings::joint_strength_nm`, the bound |uᵢ| ≤ uᵢmax of Eq. 9). A detection threshold, not
/// a modelling value (no published one was found): it sits in the gap between the two groups the
/// planned motions of a generated cohort fall into (docs/sit-to-stand.md, "Strained motions"), and
/// the sensitivity to it is given there.
pub const STRAIN_SHARE: f64 = 0.5;

/// Iteration cap of a first cold attempt before [`SitToStand::solve`] falls back to grid
/// continuation. Converged cold solves of the eight scenarios take 23–60 iterations on 15–40
/// segments (one 176).
pub const COLD_ATTEMPT_ITERATIONS: usize = 100;

/// A first cold attempt is abandoned as stalled after [`STALL_STEPS`] outer iterations in a row
/// with a line-search step below this. Measured on the eight scenarios at 15, 20, 25, 30 and 40
/// segments: every solve that converged kept its steps above 1e-3; three of the four that failed
/// took two such steps in a row by iteration 25–28 and made no progress after.
pub const STALL_STEP: f64 = 1e-3;
/// See [`STALL_STEP`].
pub const STALL_STEPS: usize = 2;

/// Iteration cap of the warm start from one grid to the next in [`mesh_convergence`]; a warm
/// start that does not converge within it is re-solved cold.
pub const CONVERGENCE_WARM_ITERATIONS: usize = 100;
/// The stall detector watches from this iteration on (short steps are normal early, while the
/// fraction-to-the-boundary rule holds the iterates off the bounds; the stalls measured began at
/// 25–28).
pub const STALL_ARMED_FROM: usize = 10;

/// Iteration cap of the polish of a cold solution to the final tolerance ([`SitToStand::solve`]).
/// Measured on the eight scenarios on 25 segments: 6–23 iterations (fusion-L4-L3-L2
/// does not converge in 100 and keeps its 1e-4 cold solution).
pub const POLISH_ITERATIONS: usize = 60;

/// Iteration cap of a first cold attempt with [`Transcription::Converged`] (one run to the
/// tight tolerance, no polish). Measured on the eight Table 10 spines at 25 segments: 62–131
/// iterations cold (stiff 131, fusion-S1-L5-L4 116) and 52–145 after a stiffness step of +0.1;
/// the paper's cap of 100 stopped two of them, and the grid continuation that followed gave the
/// stiff spine another answer (docs/sit-to-stand.md, "The converged mesh in the planner").
pub const CONVERGED_COLD_ATTEMPT_ITERATIONS: usize = 200;

/// [`Transcription::Converged`]: iterations a warm re-solve gets with the exact Hessian
/// (`HessianMode::ExactTape`) before it is run again from the same start with the cold solve's
/// Hessian. Measured: 2–3 iterations after a stiffness step on the eight Table 10 spines, 2 along
/// a stiffness walk, 15 for a radiograph edit's normal-spine reference; the one failure seen
/// (the pick-up on this transcription, normal spine, +0.1: the iteration limit of 500) converges
/// in 36 with the Gauss–Newton-plus-constraints Hessian (docs/sit-to-stand.md).
pub const EXACT_WARM_START_ITERATIONS: usize = 20;

/// [`Transcription::Converged`]: iteration cap of the exact restart of a cold solve
/// ([`SitToStand::solve`]): a first cold attempt that ends unconverged (stalled, or at its cap) is
/// restarted primal–dual from its last iterate with the exact Hessian (`HessianMode::ExactTape`)
/// before the adaptive-μ restart. Measured on the 1,000-patient cohort (docs/sit-to-stand.md,
/// "The exact restart"): those it finishes take 1–10 iterations (1–6 for the 8 it rescued from
/// an unconverged end); 20, as for the warm re-solve's exact attempt ([`EXACT_WARM_START_ITERATIONS`]).
pub const EXACT_RESTART_ITERATIONS: usize = 20;

/// [`Transcription::Converged`]: iterations one exact Hessian serves in that warm re-solve
/// (`nlp::SolverOptions::hessian_reuse`): evaluated at the warm start and at every third iterate
/// after it (afresh after a shortened or corrected step, a restoration or a watchdog return,
/// and before a failure counts). The tape's Hessian is 43 % of a native warm
/// re-solve, more than its three factorisations; after a stiffness step of +0.1 the eight Table 10
/// spines converge in the same 2–3 iterations, 1.13–1.27× faster, the peak hip flexion within
/// 0.0005° (`cargo run --release --example warm_hessian_reuse`; docs/solver.md, "Hessian reuse in
/// the warm re-solve").
pub const WARM_HESSIAN_REUSE: usize = 3;

/// The iteration cap of a first cold attempt (and of each neighbouring grid and continuation)
/// of [`SitToStand::solve`] with `settings`' transcription.
pub fn cold_attempt_iterations(settings: &StsSettings) -> usize {
    match settings.transcription {
        Transcription::Paper => COLD_ATTEMPT_ITERATIONS,
        Transcription::Converged => CONVERGED_COLD_ATTEMPT_ITERATIONS,
    }
}

/// The sitting posture q (rad) of `settings` for `model`: ankle and knee as set; the lumbar levels
/// at [`sitting_lumbar_flexion`]; hip flexion such that the thorax leans back by
/// `sitting_thorax_recline_deg` against its standing reference, i.e. the pelvic tilt is
/// PT_stand + recline + Σ lumbar flexion. Without `passive_sitting_spine`: the pelvis at
/// `sitting_pelvic_tilt_deg` and the spine at its neutral angles (the optimiser frees them).
pub fn sitting_posture(model: &Model, settings: &StsSettings) -> [f64; N] {
    let mut q = [0.0; N];
    q[0] = settings.sitting_ankle_deg.to_radians();
    q[1] = settings.sitting_knee_deg.to_radians();
    let pelvic_tilt = if settings.passive_sitting_spine {
        let flexion = sitting_lumbar_flexion(model, settings);
        q[FIRST_LUMBAR_JOINT..FIRST_LUMBAR_JOINT + 6].copy_from_slice(&flexion);
        settings.standing_pelvic_tilt_deg.to_radians()
            + settings.sitting_thorax_recline_deg.to_radians()
            + flexion.iter().sum::<f64>()
    } else {
        settings.sitting_pelvic_tilt_deg.to_radians()
    };
    q[2] = hip_flexion_for_pelvic_tilt(model, &q, pelvic_tilt);
    q
}

/// The hip flexion q₂ (rad) that puts the pelvis at `pelvic_tilt` (rad) over the shank and thigh
/// of `q`: PT = θ_thigh + PT_ref − q₂ with θ_thigh = s₀q₀ + s₁q₁.
fn hip_flexion_for_pelvic_tilt(model: &Model, q: &[f64; N], pelvic_tilt: f64) -> f64 {
    let thigh = model.joint_sign[0] * q[0] + model.joint_sign[1] * q[1];
    thigh + model.joint_offset_rad[2] - pelvic_tilt
}

/// The sitting flexion (rad, from the neutral standing angle) of the six lumbar levels S1–L5 …
/// L1–T12: each level bends until its passive tissues (discs and ligaments at rest, with the
/// model's stiffness factor) carry a common sitting flexion moment M, and a fused level stays at
/// its neutral angle (fused in standing lordosis). M is the moment at which the *normal* spine
/// (factor 1, no fusion) flexes by `sitting_pelvic_tilt_deg − standing_pelvic_tilt_deg −
/// sitting_thorax_recline_deg` in all (16.6° by default, Endo et al. 2012), so a stiffer or fused
/// spine under the same sitting load flexes less and its pelvis reclines less.
pub fn sitting_lumbar_flexion(model: &Model, settings: &StsSettings) -> [f64; 6] {
    lumbar_flexion_under(&model.spine, sitting_moment_nm(settings))
}

/// The common sitting flexion moment M (N·m) of `settings`: the moment under which the normal
/// spine (factor 1, nothing fused) flexes by `sitting_pelvic_tilt_deg − standing_pelvic_tilt_deg
/// − sitting_thorax_recline_deg` in all (see [`sitting_lumbar_flexion`]).
pub fn sitting_moment_nm(settings: &StsSettings) -> f64 {
    let target = (settings.sitting_pelvic_tilt_deg - settings.standing_pelvic_tilt_deg - settings.sitting_thorax_recline_deg)
        .to_radians()
        .max(0.0);
    // a pure function of `target`, solved by 60-odd bisections of six level equilibria: cached
    // per thread (a cohort re-solves it for every patient and every problem built)
    thread_local! {
        static CACHE: std::cell::RefCell<Vec<(u64, f64)>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    let key = target.to_bits();
    if let Some(m) = CACHE.with(|c| c.borrow().iter().find(|(k, _)| *k == key).map(|(_, m)| *m)) {
        return m;
    }
    let normal = SpineCondition { stiffness_factor: 1.0, fused: Vec::new() };
    let m = bisect(0.0, 200.0, |m| lumbar_flexion_under(&normal, m).iter().sum::<f64>() - target);
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() >= 64 {
            c.remove(0);
        }
        c.push((key, m));
    });
    m
}

/// The sitting flexion (rad) of each lumbar level of `spine` under the sitting moment `moment_nm`
/// ([`sitting_moment_nm`]): the level's first passive equilibrium from neutral, 0 when fused,
/// its flexion bound when the moment exceeds what its tissues carry within its range.
pub fn lumbar_flexion_under_moment(spine: &SpineCondition, moment_nm: f64) -> [f64; 6] {
    lumbar_flexion_under(spine, moment_nm)
}

/// Flexion of each lumbar level (rad) at which its passive torque at rest first equals −`moment`
/// (N·m), going up from the neutral angle; fused levels 0; capped at the level's flexion bound.
///
/// The first crossing, because the passive law is not monotone everywhere: with Table 2's
/// negative linear disc term in flexion the torque's magnitude dips again between about 4.2° and
/// 4.9° of flexion at every level, where a moment of about 2 N·m has three equilibria. The settings
/// keep the normal spine's calibration below that region ([`MAX_SITTING_LUMBAR_FLEXION_DEG`]).
fn lumbar_flexion_under(spine: &SpineCondition, moment: f64) -> [f64; 6] {
    lumbar_flexion_scanned_from(spine, moment, [0; 6]).0
}

/// [`lumbar_flexion_under_moment`], the scan of each level's 0.05° steps started at step
/// `from[k]` instead of 0, with the step of each level's crossing (the steps scanned before it:
/// `usize::MAX` for a fused level, the number of steps to the bound when it has no crossing).
///
/// The caller vouches that the torque is positive at every step before `from[k]`, which is so
/// when `from` is the crossing of the same level with a stiffer factor and the same moment: the
/// passive torque is k·P(θ) with P(θ) < 0 in flexion wherever it can cross, so it falls as k
/// rises, and a step positive at the stiffer factor is positive at this one. Then the scan
/// reaches the same step by the same sums and the bisection inside it is the same: the result
/// is the full scan's, bit for bit (tests/warm_reference.rs compares them). The radiograph fit
/// (`radiograph::fit`) bisects the factor and starts each scan at the stiffer end's crossing.
pub fn lumbar_flexion_scanned_from(spine: &SpineCondition, moment: f64, from: [usize; 6]) -> ([f64; 6], [usize; 6]) {
    let mut phi = [0.0; 6];
    let mut steps = [usize::MAX; 6];
    for (k, level) in LumbarLevel::ALL.iter().enumerate() {
        if spine.is_fused(*level) {
            continue;
        }
        let hi = JOINT_RANGE_DEG[FIRST_LUMBAR_JOINT + k].1.to_radians();
        let torque = |x: f64| crate::spine::joint_passive_torque(*level, x, 0.0, spine.stiffness_factor) + moment;
        // scan up in 0.05° steps for the first sign change, then bisect inside that step
        let step = 0.05f64.to_radians();
        let mut lo = 0.0;
        let mut n = 0;
        // the steps before `from[k]`: the same sums as the scan makes, without the torques
        while n < from[k] && lo < hi {
            lo = (lo + step).min(hi);
            n += 1;
        }
        phi[k] = hi;
        while lo < hi {
            let up = (lo + step).min(hi);
            if torque(up) <= 0.0 {
                phi[k] = bisect(lo, up, torque);
                break;
            }
            lo = up;
            n += 1;
        }
        steps[k] = n;
    }
    (phi, steps)
}

/// The largest sitting lumbar flexion of the normal spine the settings accept (deg): six levels
/// at 4° each, below the non-monotone stretch of the disc law (see `lumbar_flexion_under`).
pub const MAX_SITTING_LUMBAR_FLEXION_DEG: f64 = 24.0;

/// The standing posture q (rad): ankle and knee as set, hip flexion such that the pelvis stands
/// at the standing pelvic tilt; spine at its neutral angles.
pub fn standing_posture(model: &Model, settings: &StsSettings) -> [f64; N] {
    let mut q = [0.0; N];
    q[0] = settings.standing_ankle_deg.to_radians();
    q[1] = settings.standing_knee_deg.to_radians();
    q[2] = hip_flexion_for_pelvic_tilt(model, &q, settings.standing_pelvic_tilt_deg.to_radians());
    q
}

/// The optimal-control problem of `scenario` (validated) with `settings`.
pub fn build_problem(scenario: &Scenario, settings: &StsSettings) -> Result<OcpProblem<StsFunctions>, InputError> {
    scenario.validate()?;
    settings.validate()?;
    let model = Model::with_shape(&scenario.patient(), &scenario.spine(), &scenario.shape())?;
    let fused_joints: Vec<usize> = LumbarLevel::ALL
        .iter()
        .enumerate()
        .filter(|(_, l)| scenario.fused_levels.contains(l))
        .map(|(k, _)| FIRST_LUMBAR_JOINT + k)
        .collect();
    let nf = fused_joints.len();
    let weight_n = model.total_mass_kg() * model.gravity_m_s2;
    let q_sit = sitting_posture(&model, settings);
    // The sitting pelvis depends on the spine: check the posture against the joint ranges here,
    // so that a setting that puts one spine's hip out of range is named, not a bound deep inside.
    for (j, (lo, hi)) in JOINT_RANGE_DEG.iter().enumerate().take(FIRST_LUMBAR_JOINT + 6) {
        let v = q_sit[j].to_degrees();
        if v < *lo - 1e-9 || v > *hi + 1e-9 {
            return Err(InputError::new(
                "sitting_posture",
                format!(
                    "the sitting {} angle of this spine would be {v:.1}° (range {lo:.1} to {hi:.1}°); change sitting_knee_deg, sitting_ankle_deg or the sitting pelvic tilt",
                    JOINT_NAMES[j]
                ),
            ));
        }
    }
    let hip_sit = kinematics(&model, &q_sit).joint_positions[2];
    let t_final = scenario.duration_s;
    let functions = StsFunctions {
        model: model.clone(),
        fused_joints: fused_joints.clone(),
        inv_strength: settings.joint_strength_nm.map(|s| 1.0 / s),
        sqrt_jerk_weight: settings.jerk_weight_s6.map(f64::sqrt),
        seat_off_time_s: settings.seat_off_fraction * t_final,
        seat_on_time_s: 0.0,
        reach: None,
        hamstring: None,
        seat_cap_n: 2.0 * weight_n,
        weight_n,
        sitting_hip_height_m: hip_sit[1],
        sitting_hip_x_m: hip_sit[0],
    };
    let nx = 3 * N + nf;
    let mut b = Bounds::new(&functions, 0.0, t_final);
    b.initial_time = Interval::fixed(0.0);
    b.final_time = Interval::fixed(t_final);
    // state bounds: physiological ranges (fused levels are limited by the path constraint)
    let range: Vec<(f64, f64)> = JOINT_RANGE_DEG.iter().map(|(l, h)| (l.to_radians(), h.to_radians())).collect();
    let half = FUSED_HALF_RANGE_DEG.to_radians();
    let mut state = BoxBounds::free(nx);
    for (i, r) in range.iter().enumerate() {
        state.lower[i] = r.0;
        state.upper[i] = r.1;
        state.lower[N + i] = -SPEED_BOUND;
        state.upper[N + i] = SPEED_BOUND;
        state.lower[2 * N + i] = -ACCELERATION_BOUND;
        state.upper[2 * N + i] = ACCELERATION_BOUND;
    }
    if settings.stiffness_scaled_ranges && scenario.stiffness_factor > 1.0 {
        let scaled = crate::model::lumbar_ranges_under_reference_moment(scenario.stiffness_factor);
        for (k, &(lo, hi)) in scaled.iter().enumerate() {
            let j = FIRST_LUMBAR_JOINT + k;
            if !fused_joints.contains(&j) {
                state.lower[j] = lo;
                state.upper[j] = hi;
            }
        }
    }
    for (k, &j) in fused_joints.iter().enumerate() {
        state.lower[3 * N + k] = range[j].0 + half;
        state.upper[3 * N + k] = range[j].1 - half;
    }
    b.state = state.clone();
    // sitting: ankle, knee, hip and (with the passive sitting spine) the lumbar levels fixed;
    // T6–T5 free; at rest
    let mut init = state.clone();
    let fixed = if settings.passive_sitting_spine { FIRST_LUMBAR_JOINT + 6 } else { 3 };
    init.lower[..fixed].copy_from_slice(&q_sit[..fixed]);
    init.upper[..fixed].copy_from_slice(&q_sit[..fixed]);
    for i in N..3 * N {
        init.lower[i] = 0.0;
        init.upper[i] = 0.0;
    }
    b.initial_state = init;
    // standing: ankle, knee and hip fixed (the pelvis at its standing tilt); spine free; at rest
    let mut fin = state.clone();
    let q_stand = standing_posture(&model, settings);
    fin.lower[..3].copy_from_slice(&q_stand[..3]);
    fin.upper[..3].copy_from_slice(&q_stand[..3]);
    for i in N..3 * N {
        fin.lower[i] = 0.0;
        fin.upper[i] = 0.0;
    }
    b.final_state = fin;
    let mut control = BoxBounds::uniform(N + 1, -JERK_BOUND, JERK_BOUND);
    control.lower[N] = 0.0;
    control.upper[N] = functions.seat_cap_n;
    b.control = control;
    let nc = C_FUSED + nf;
    let mut pc = BoxBounds::free(nc);
    for i in 0..N {
        pc.lower[C_TORQUE + i] = -1.0;
        pc.upper[C_TORQUE + i] = 1.0;
    }
    pc.lower[C_COP_HEEL] = 0.0;
    pc.lower[C_COP_TOE] = 0.0;
    pc.lower[C_GROUND_FY] = 0.0;
    pc.upper[C_SEAT] = 0.0;
    pc.lower[C_HIP_HEIGHT] = -settings.seat_compliance_m;
    for row in [C_SEATED_X, C_SEATED_Y] {
        pc.lower[row] = -settings.seat_compliance_m;
        pc.upper[row] = settings.seat_compliance_m;
    }
    for k in 0..nf {
        pc.lower[C_FUSED + k] = -half;
        pc.upper[C_FUSED + k] = half;
    }
    b.path_constraint = pc;
    b.boundary_constraint = BoxBounds { lower: vec![model.feet.heel_x_m], upper: vec![model.feet.toe_x_m] };

    let guess = smooth_guess(&q_sit, &q_stand, t_final, nf, settings.seat_off_fraction, weight_n);
    let converged = settings.transcription == Transcription::Converged;
    let options = CollocationOptions {
        method: if settings.hermite_simpson || converged { Method::HermiteSimpson } else { Method::Trapezoidal },
        segments: scenario.segments,
        hessian: if converged { HessianMode::GaussNewtonConstraints } else { HessianMode::GaussNewton },
        curvature_threshold: CollocationOptions::default().curvature_threshold,
        jump_quadrature: false,
        junctions: converged,
        nlp: sts_nlp_options(settings),
    };
    Ok(OcpProblem { functions, bounds: b, guess, options })
}

/// The NLP settings of the sit-to-stand. Four line-search settings differ from the solver's
/// (Ipopt-like) defaults: one second-order correction with the uncorrected λ step, backtracking
/// to 1e-14 before restoration, no watchdog. Measured on normal, fusion-L3-L2 and
/// fusion-L4-L3-L2 at 25 segments (issue #17, docs/solver.md): with the defaults the cold solve
/// of the normal spine cycles near feasibility with the Gauss–Newton Hessian (dual
/// infeasibility 0.3–1.1 from iteration 29 on, restoration at θ = 3e-8, iteration limit at
/// 100); with these it converges in 28 iterations as before the solver rework. Re-measured on
/// every grid from 10 to 200 (`hipspine convergence --table10 --direct --nlp defaults`,
/// docs/sit-to-stand.md "Mesh study"): with the defaults one cold run ends at the iteration limit
/// in 15 of the 80 trapezoid cases, so these settings stay.
pub fn sts_nlp_options(settings: &StsSettings) -> SolverOptions {
    SolverOptions {
        tolerance: settings.nlp_tolerance(),
        max_iterations: settings.max_iterations,
        max_soc: 1,
        soc_corrected_multipliers: false,
        backtrack_to_tiny_steps: true,
        watchdog_trigger: 0,
        // The converged mesh solves its KKT systems to Ipopt's accuracy (docs/solver.md,
        // "Against Ipopt": plain refinement leaves residuals the size of the near-active
        // slacks); the paper's mesh keeps plain refinement, its numbers bit for bit.
        exact_refinement: settings.transcription == Transcription::Converged,
        // A warm start at Ipopt's last barrier parameter, tolerance/10 (Wächter & Biegler 2006,
        // Eq. 7): at μ = tolerance the barrier problem's own solution already passes the
        // termination test, 0.1–0.25° from the optimum on the converged mesh (docs/sit-to-stand.md,
        // "Warm re-solves on the converged mesh"). The paper's mesh keeps 1e-6, bit for bit.
        warm_start_mu: if settings.transcription == Transcription::Converged {
            0.1 * settings.nlp_tolerance()
        } else {
            SolverOptions::default().warm_start_mu
        },
        // Ipopt's filter reset on the converged mesh, cold and warm (measured: the cold solves
        // of the eight spines' five activities come out byte for byte, the warm re-solves take
        // far fewer iterations, docs/solver.md "The filter reset"); the paper's mesh keeps its
        // numbers bit for bit without it.
        max_filter_resets: if settings.transcription == Transcription::Converged { SolverOptions::default().max_filter_resets } else { 0 },
        ..Default::default()
    }
}

/// A minimum-jerk path from sitting to standing with a forward lean of the trunk at the hip
/// (30°·sin²(πs)); ankle and knee start at seat-off, the seat force falling linearly to seat-off.
fn smooth_guess(q0: &[f64; N], qf: &[f64; N], t_final: f64, nf: usize, seat_off: f64, weight_n: f64) -> Guess {
    let n_t = 41;
    let nx = 3 * N + nf;
    let mut state = vec![vec![0.0; n_t]; nx];
    let mut control = vec![vec![0.0; n_t]; N + 1];
    let mut time = vec![0.0; n_t];
    let lean = 30f64.to_radians();
    let pi = std::f64::consts::PI;
    for k in 0..n_t {
        let s = k as f64 / (n_t - 1) as f64;
        time[k] = s * t_final;
        // knee and ankle wait for seat-off; the rest moves over the whole motion
        let profile = |start: f64| -> [f64; 4] {
            let d = (1.0 - start) * t_final;
            let r = ((s - start) / (1.0 - start)).clamp(0.0, 1.0);
            [
                10.0 * r.powi(3) - 15.0 * r.powi(4) + 6.0 * r.powi(5),
                (30.0 * r.powi(2) - 60.0 * r.powi(3) + 30.0 * r.powi(4)) / d,
                (60.0 * r - 180.0 * r.powi(2) + 120.0 * r.powi(3)) / d.powi(2),
                (60.0 - 360.0 * r + 360.0 * r.powi(2)) / d.powi(3) * if s >= start { 1.0 } else { 0.0 },
            ]
        };
        let p_all = profile(0.0);
        let p_legs = profile(seat_off);
        let w = 2.0 * pi * s;
        let bump = [
            lean * 0.5 * (1.0 - w.cos()),
            lean * pi * w.sin() / t_final,
            lean * 2.0 * pi * pi * w.cos() / t_final.powi(2),
            -lean * 4.0 * pi.powi(3) * w.sin() / t_final.powi(3),
        ];
        for i in 0..N {
            let d = qf[i] - q0[i];
            let extra = if i == 2 { 1.0 } else { 0.0 };
            let p = if i < 2 { p_legs } else { p_all };
            state[i][k] = q0[i] + d * p[0] + extra * bump[0];
            state[N + i][k] = d * p[1] + extra * bump[1];
            state[2 * N + i][k] = d * p[2] + extra * bump[2];
            control[i][k] = d * p[3] + extra * bump[3];
        }
        control[N][k] = if s < seat_off { weight_n * 0.8 * (1.0 - s / seat_off) } else { 0.0 };
    }
    Guess { time, state, control }
}

/// How a sit-to-stand solve ended: one enum, with a stable string form (its serde name, the
/// same in the CLI's JSON, the page's `PlanView` and [`SolveStatus::as_str`]). The page reads the
/// view's `converged` and `message` beside it and compares no status string of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolveStatus {
    Converged,
    IterationLimit,
    Infeasible,
    NumericalError,
    InvalidProblem,
    /// The progress callback stopped the solver.
    Stopped,
    /// A first attempt stopped by the stall detector, with no neighbouring grid converging.
    Stalled,
    /// The NLP met only its "acceptable" tolerance level (Ipopt's acceptable termination), not the
    /// requested one: reported, and not counted as converged.
    Acceptable,
    /// The feasibility restoration phase could not reduce the constraint violation.
    RestorationFailed,
}

impl SolveStatus {
    pub const ALL: [SolveStatus; 9] = [
        SolveStatus::Converged,
        SolveStatus::IterationLimit,
        SolveStatus::Infeasible,
        SolveStatus::NumericalError,
        SolveStatus::InvalidProblem,
        SolveStatus::Stopped,
        SolveStatus::Stalled,
        SolveStatus::Acceptable,
        SolveStatus::RestorationFailed,
    ];

    /// The stable string form ("converged", "iteration-limit", …).
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStatus::Converged => "converged",
            SolveStatus::IterationLimit => "iteration-limit",
            SolveStatus::Infeasible => "infeasible",
            SolveStatus::NumericalError => "numerical-error",
            SolveStatus::InvalidProblem => "invalid-problem",
            SolveStatus::Stopped => "stopped",
            SolveStatus::Stalled => "stalled",
            SolveStatus::Acceptable => "acceptable",
            SolveStatus::RestorationFailed => "restoration-failed",
        }
    }

    pub fn is_converged(self) -> bool {
        self == SolveStatus::Converged
    }

    /// Plain words for a solve that did not converge (empty when it did).
    pub fn message(self) -> &'static str {
        match self {
            SolveStatus::Converged => "",
            SolveStatus::IterationLimit => {
                "the solver stopped at its iteration limit; try a longer duration, fewer fused levels or a neighbouring setting"
            }
            SolveStatus::Infeasible => {
                "no motion satisfies the constraints (balance, joint ranges, fusion); try a longer duration or fewer fused levels"
            }
            SolveStatus::Stalled => "the solver stopped making progress (also on neighbouring grids); try a neighbouring setting or another grid",
            SolveStatus::InvalidProblem => "the problem could not be set up for these inputs",
            SolveStatus::Acceptable => "the solver reached only its acceptable tolerance, not the requested one; the numbers are close but not converged",
            SolveStatus::RestorationFailed => {
                "the solver could not restore feasibility (balance, joint ranges, fusion); try a longer duration or fewer fused levels"
            }
            SolveStatus::NumericalError | SolveStatus::Stopped => "the solver ran into numerical trouble; try a neighbouring setting",
        }
    }
}

impl std::fmt::Display for SolveStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `status == "converged"` in tests and messages reads as the string form.
impl PartialEq<&str> for SolveStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// How the NLP solver's end reads as a sit-to-stand status.
pub fn status_name(status: &SolverStatus) -> SolveStatus {
    match status {
        SolverStatus::Solved => SolveStatus::Converged,
        SolverStatus::Acceptable => SolveStatus::Acceptable,
        SolverStatus::MaxIterations => SolveStatus::IterationLimit,
        SolverStatus::RestorationFailed => SolveStatus::RestorationFailed,
        SolverStatus::Infeasible => SolveStatus::Infeasible,
        SolverStatus::NumericalError => SolveStatus::NumericalError,
        SolverStatus::InvalidProblem(_) => SolveStatus::InvalidProblem,
        SolverStatus::UserStop => SolveStatus::Stopped,
    }
}

/// The outputs of one sit-to-stand solve, sampled at the collocation points. Angles in degrees,
/// torques in N·m, forces in N, lengths in m.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct StsResult {
    pub scenario: Scenario,
    /// The transcription solved ([`Transcription`]); left out of the JSON when it is the
    /// paper's, so a default result serialises as before.
    #[serde(default, skip_serializing_if = "Transcription::is_paper")]
    pub transcription: Transcription,
    pub status: SolveStatus,
    pub iterations: usize,
    /// The NLP tolerance the reported solution meets (the settings' `tolerance`, or the cold
    /// phase's `cold_tolerance` when the polish did not converge); `None` when it did not converge.
    pub nlp_tolerance: Option<f64>,
    /// Wall-clock solve time (ms), filled in by the caller (the library has no clock).
    pub solve_ms: f64,
    /// Eq. (9) at the optimum, and its torque and jerk parts.
    pub objective: f64,
    pub torque_cost: f64,
    pub jerk_cost: f64,
    pub time_s: Vec<f64>,
    /// 0 % sitting, 100 % standing.
    pub percent_motion: Vec<f64>,
    /// Seat-off instant (% motion).
    pub seat_off_percent: f64,
    /// Per joint name (`JOINT_NAMES`): angle (deg, ISB signs of `docs/model.md`).
    pub joint_angles_deg: BTreeMap<String, Vec<f64>>,
    pub joint_velocities_deg_s: BTreeMap<String, Vec<f64>>,
    /// Active (muscle) torques u = ID − passive − Qseat (N·m).
    pub joint_torques_nm: BTreeMap<String, Vec<f64>>,
    /// Per joint name: the peak |active torque| over the motion as a share of the joint's
    /// strength in the model, `StsSettings::joint_strength_nm` (1: the bound |u| ≤ u_max is
    /// reached). For the trunk levels that bound is the cost's 250·√6 N·m per level, not the
    /// 250 N·m of the trunk extensors as one group, so their share understates the trunk's load
    /// (docs/sit-to-stand.md, "Strained motions"). See [`StsResult::strained_joints`]. Empty in
    /// results serialised before it existed (read back as unstrained).
    #[serde(default)]
    pub peak_strength_shares: BTreeMap<String, f64>,
    /// Pelvic tilt (deg, posterior positive).
    pub pelvic_tilt_deg: Vec<f64>,
    /// Lumbar lordosis (deg): angle between the S1 endplate and the lower endplate of T12.
    pub lumbar_lordosis_deg: Vec<f64>,
    /// Hip flexion of the model (deg): q₂, 0 with a vertical thigh and the pelvis at its
    /// standing tilt of 13.5°.
    pub hip_flexion_deg: Vec<f64>,
    /// Sacral slope (deg) = PI − PT.
    pub sacral_slope_deg: Vec<f64>,
    /// Seat reaction (N) and centre of pressure (m from the ankle).
    pub seat_force_n: Vec<f64>,
    pub cop_x_m: Vec<f64>,
    /// Whole-body COM (m from the ankle).
    pub com_m: Vec<[f64; 2]>,
    /// Stick figure per sample: joint positions ankle … T6–T5 and the vertex (m).
    pub joint_positions_m: Vec<Vec<[f64; 2]>>,
    /// Sitting → standing changes (deg): ΔSS = SS(stand) − SS(sit), ΔLL = LL(stand) − LL(sit).
    pub delta_ss_deg: f64,
    pub delta_ll_deg: f64,
    pub peak_hip_flexion_deg: f64,
    /// Fused angle of each fused level (deg), in the order of `scenario.fused_levels` sorted
    /// caudal to cranial.
    pub fused_angles_deg: Vec<f64>,
}

impl StsResult {
    /// The hip motion for the implant analysis. The radiographic cup angles are read on a
    /// standing radiograph, so the cup's pelvis frame is the pelvis at its standing reference
    /// tilt (axes then aligned with the body's): in that frame the femur's flexion is q₂ itself
    /// (0 with a vertical thigh under a pelvis at its standing tilt). See docs/sit-to-stand.md.
    pub fn hip_motion(&self) -> Result<crate::implant::motion::HipMotion, InputError> {
        crate::implant::motion::HipMotion::new(
            self.time_s.clone(),
            self.hip_flexion_deg.iter().map(|d| d.to_radians()).collect(),
            self.pelvic_tilt_deg.iter().map(|d| d.to_radians()).collect(),
        )
    }

    /// The joint with the largest peak torque as a share of its strength, and that share
    /// ([`StsResult::peak_strength_shares`]; the first joint by name among equals; ("", 0) for a
    /// result without torques).
    pub fn peak_strength(&self) -> (String, f64) {
        self.peak_strength_shares
            .iter()
            .fold((String::new(), 0.0), |best, (j, s)| if *s > best.1 { (j.clone(), *s) } else { best })
    }

    /// Whether a joint's peak torque reaches [`STRAIN_SHARE`] of its strength.
    pub fn is_strained(&self) -> bool {
        self.peak_strength().1 >= STRAIN_SHARE
    }

    /// The joints whose peak torque reaches [`STRAIN_SHARE`] of their strength, with that share,
    /// largest first (empty for the eight Table 10 spines: docs/sit-to-stand.md, "Strained
    /// motions").
    pub fn strained_joints(&self) -> Vec<(String, f64)> {
        let mut strained: Vec<(String, f64)> =
            self.peak_strength_shares.iter().filter(|(_, s)| **s >= STRAIN_SHARE).map(|(j, s)| (j.clone(), *s)).collect();
        strained.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        strained
    }

    /// Mean pelvic tilt over 30–50 % of the motion (deg).
    pub fn mid_motion_pelvic_tilt_deg(&self) -> f64 {
        let v: Vec<f64> = self
            .percent_motion
            .iter()
            .zip(&self.pelvic_tilt_deg)
            .filter(|(p, _)| **p >= 30.0 - 1e-9 && **p <= 50.0 + 1e-9)
            .map(|(_, v)| *v)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    }
}

/// A solve: the user-facing result and the collocation solution (for warm starts and checks).
#[derive(Clone, Debug)]
pub struct StsSolution {
    /// Every NLP run behind this solution, in order (cold attempt, neighbouring grids, warm
    /// continuation, polish): what the solve went through.
    pub attempts: Vec<SolveAttempt>,
    pub result: StsResult,
    pub ocp: OcpSolution,
    pub problem: OcpProblem<StsFunctions>,
}

impl StsSolution {
    /// KKT factorisations over every attempt.
    pub fn factorizations(&self) -> usize {
        self.attempts.iter().map(|a| a.factorizations).sum()
    }

    /// Lagrangian Hessian evaluations over every attempt.
    pub fn hessian_evaluations(&self) -> usize {
        self.attempts.iter().map(|a| a.hessian_evaluations).sum()
    }

    /// Filter resets over every attempt.
    pub fn filter_resets(&self) -> usize {
        self.attempts.iter().map(|a| a.filter_resets).sum()
    }
}

/// One NLP run of a solve.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveAttempt {
    /// "cold", "exact restart", "adaptive-mu restart", "neighbour grid", "continuation", "resume", "polish",
    /// "warm", "exact warm" (the converged mesh's exact-Hessian warm start that did not finish)
    /// or "warm from the exact attempt" (its fallback, from where it stopped).
    pub kind: &'static str,
    pub segments: usize,
    pub tolerance: f64,
    /// The run's own iteration limit (its cap within the solve's budget).
    pub iteration_limit: usize,
    /// The Hessian the run used (the cold solve's, or the exact one of the restarts and warm starts).
    pub hessian: HessianMode,
    /// As in [`StsResult::status`] (stalled for a first attempt stopped by the stall detector).
    pub status: SolveStatus,
    pub iterations: usize,
    /// KKT factorisations of the run, as `nlp::Solution::factorizations` counts them (one per
    /// iteration, more where the inertia was corrected).
    pub factorizations: usize,
    /// Lagrangian Hessians the run evaluated (`nlp::Solution::hessian_evaluations`: one per
    /// iteration, fewer with [`WARM_HESSIAN_REUSE`]).
    pub hessian_evaluations: usize,
    /// Times the run emptied its filter (`nlp::Solution::filter_resets`).
    pub filter_resets: usize,
}

impl SolveAttempt {
    fn of(kind: &'static str, problem: &OcpProblem<StsFunctions>, ocp: &OcpSolution) -> SolveAttempt {
        let status = if ocp.status == SolverStatus::UserStop { SolveStatus::Stalled } else { status_name(&ocp.status) };
        SolveAttempt {
            kind,
            segments: problem.options.segments,
            tolerance: problem.options.nlp.tolerance,
            iteration_limit: problem.options.nlp.max_iterations,
            hessian: problem.options.hessian,
            status,
            iterations: ocp.iterations,
            factorizations: ocp.nlp.factorizations,
            hessian_evaluations: ocp.nlp.hessian_evaluations,
            filter_resets: ocp.nlp.filter_resets,
        }
    }
}

/// The attempts and iterations of a solve that did not converge (`first`) followed by two
/// steps of a continuation, each step's attempts relabelled with its kind.
fn continued(first: &StsSolution, steps: [(&StsSolution, &'static str); 2]) -> (Vec<SolveAttempt>, usize) {
    let mut attempts = first.attempts.clone();
    let mut iterations = first.result.iterations;
    for (step, kind) in steps {
        attempts.extend(step.attempts.iter().map(|a| SolveAttempt { kind, ..a.clone() }));
        iterations += step.result.iterations;
    }
    (attempts, iterations)
}

/// `solution` reporting the attempts and iterations of [`continued`].
fn with_history(mut solution: StsSolution, (attempts, iterations): (Vec<SolveAttempt>, usize)) -> StsSolution {
    solution.attempts = attempts;
    solution.result.iterations = iterations;
    solution
}

/// Builds the optimal-control problem of a scenario with its settings: [`build_problem`] for the
/// sit-to-stand; another motion of the same model (`crate::activity`) brings its own.
pub type ProblemBuilder = dyn Fn(&Scenario, &StsSettings) -> Result<OcpProblem<StsFunctions>, InputError>;

/// Earlier ways of the converged mesh's warm re-solve, kept to be measured side by side with the
/// planner's (every field `false`, the default): the benchmark, the tests' references and
/// `examples/warm_filter_reset.rs`, `examples/warm_hessian_reuse.rs`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WarmVariants {
    /// The exact warm start evaluates its Hessian at every iterate, as before
    /// [`WARM_HESSIAN_REUSE`].
    pub fresh_hessians: bool,
    /// No filter reset (`nlp::SolverOptions::max_filter_resets` = 0), as before it (the paper's
    /// mesh has none anyway).
    pub no_filter_reset: bool,
    /// The exact warm start's fallback starts from the warm start again, as before it could go
    /// on from where the exact attempt stopped when that reduced the optimality error.
    pub fallback_from_warm_start: bool,
}

/// Solves sit-to-stand scenarios; keeps the NLP solver between solves.
#[derive(Default)]
pub struct SitToStand {
    solver: CollocationSolver,
    /// Called with the iteration number during a solve (the page's progress indicator).
    progress: Option<Box<dyn FnMut(usize)>>,
    /// The problem of another motion, solved by the same cold, continuation, polish and warm
    /// strategy (`None`: the sit-to-stand of [`build_problem`]).
    builder: Option<Box<ProblemBuilder>>,
    /// How warm re-solves run where they differ from the planner's (the side-by-sides).
    warm: WarmVariants,
    /// max(violation, scaled dual infeasibility) at the first and at the last iterate of the last
    /// NLP run, outside restoration (NaN when the run had none; (0, 0) before any run).
    run_errors: (f64, f64),
}

impl SitToStand {
    pub fn new() -> SitToStand {
        SitToStand::default()
    }

    /// A solver of the motion that `builder` describes (same strategy as the sit-to-stand).
    pub fn with_builder(builder: Box<ProblemBuilder>) -> SitToStand {
        SitToStand { builder: Some(builder), ..SitToStand::default() }
    }

    fn build(&self, scenario: &Scenario, settings: &StsSettings) -> Result<OcpProblem<StsFunctions>, InputError> {
        match &self.builder {
            Some(b) => b(scenario, settings),
            None => build_problem(scenario, settings),
        }
    }

    /// Cold solve from the smooth guess. A first attempt gets at most
    /// [`COLD_ATTEMPT_ITERATIONS`]; if it does not converge, the scenario is solved cold on a
    /// neighbouring grid (6/5, then 4/5 of the segments) and the requested grid is warm-started
    /// from the first of those that converges (grid continuation), within what is left of
    /// `settings.max_iterations`. A first attempt whose line search stalls ([`STALL_STEP`]) is
    /// abandoned early. If no neighbour leads to an answer, the first attempt is resumed from its
    /// last iterate with the iterations left (without the stall detector when it had stalled).
    /// The result counts the iterations of every attempt; a solve that still fails
    /// says so in its status ("stalled" when the first attempt stalled and no neighbour converged).
    ///
    /// The cold phase runs at the looser, robust `settings.cold_tolerance`; its solution is then
    /// polished to `settings.tolerance` by a primal–dual warm start on the same problem (at most
    /// [`POLISH_ITERATIONS`]). Cold solves stopped at 1e-4 were measured to leave up to 1.5° of
    /// peak hip flexion unresolved along a flat valley of the objective (docs/sit-to-stand.md,
    /// Numerics); the polished ones agree with 1e-8 solves to 0.1°. If the polish does not
    /// converge, the cold solution is returned and `StsResult::nlp_tolerance` says which tolerance
    /// it meets.
    ///
    /// With [`Transcription::Converged`] the cold phase runs straight to the final tolerance (no
    /// polish; [`StsSettings::cold_nlp_tolerance`]), its first attempt capped at
    /// [`CONVERGED_COLD_ATTEMPT_ITERATIONS`], and a first attempt that ends unconverged is
    /// restarted primal–dual from its last iterate, first with the exact Hessian (at most
    /// [`EXACT_RESTART_ITERATIONS`], on top of the budget), then with the adaptive barrier update,
    /// before any neighbouring grid.
    ///
    /// If all that leaves the scenario unconverged, two continuations follow (listed in the
    /// attempts and counted in the iterations: the grid's when it converges, the spine's whenever
    /// its anchor does; a failed grid continuation is not counted): on a grid finer than the default, the same spine
    /// solved on the default grid ("default-grid anchor") and this grid warm-started from it
    /// ("grid continuation"); then, for a stiff or fused spine, the same patient's normal spine
    /// solved ("normal-spine anchor") and this spine warm-started from it ("spine
    /// continuation"). Every command and the page solve through here, so they give the same
    /// answer for the same inputs (these steps were the activities' own until 2026-12-24, when
    /// `optimize-cup` stalled on patients that `simulate` solved: docs/sit-to-stand.md,
    /// "Continuations").
    pub fn solve(&mut self, scenario: &Scenario, settings: &StsSettings) -> Result<StsSolution, InputError> {
        let sol = self.solve_alone(scenario, settings)?;
        if sol.result.status.is_converged() {
            return Ok(sol);
        }
        // a grid finer than the default: continuation in the grid (measured: the low chair of
        // fusion S1-L5 stalled cold on 50 segments, docs/activities.md)
        let default_segments = scenario::DEFAULT_SEGMENTS;
        if scenario.segments > default_segments {
            let coarse = self.solve_alone(&Scenario { segments: default_segments, ..scenario.clone() }, settings)?;
            if coarse.result.status.is_converged() {
                let fine = self.solve_warm(scenario, settings, &coarse)?;
                if fine.result.status.is_converged() {
                    let history = continued(&sol, [(&coarse, "default-grid anchor"), (&fine, "grid continuation")]);
                    return Ok(with_history(fine, history));
                }
            }
        }
        if scenario.stiffness_factor == 1.0 && scenario.fused_levels.is_empty() {
            return Ok(sol);
        }
        // continuation in the spine, from the same patient's normal spine
        let normal = Scenario { stiffness_factor: 1.0, fused_levels: Vec::new(), name: "normal".into(), ..scenario.clone() };
        let anchor = self.solve_alone(&normal, settings)?;
        if !anchor.result.status.is_converged() {
            return Ok(sol);
        }
        let warm = self.solve_warm(scenario, settings, &anchor)?;
        let history = continued(&sol, [(&anchor, "normal-spine anchor"), (&warm, "spine continuation")]);
        // the continued motion if it converged, else the first solve's, with the whole history
        Ok(with_history(if warm.result.status.is_converged() { warm } else { sol }, history))
    }

    /// [`Self::solve`] without its two continuations: the cold phase and the polish.
    fn solve_alone(&mut self, scenario: &Scenario, settings: &StsSettings) -> Result<StsSolution, InputError> {
        let cold_tolerance = settings.cold_nlp_tolerance();
        let cold = self.solve_cold_phase(scenario, settings, cold_tolerance)?;
        let spent = cold.result.iterations;
        if !cold.result.status.is_converged() || settings.nlp_tolerance() >= cold_tolerance || spent >= settings.max_iterations {
            return Ok(cold);
        }
        let mut problem = self.build(scenario, settings)?;
        problem.options.nlp.max_iterations = POLISH_ITERATIONS.min(settings.max_iterations - spent);
        let mut polished = self.run(&problem, Some(&cold.ocp))?;
        let mut attempts = cold.attempts.clone();
        attempts.push(SolveAttempt::of("polish", &problem, &polished));
        polished.iterations += spent;
        if polished.status == SolverStatus::Solved {
            return Ok(finish_with(scenario, settings, problem, polished, attempts));
        }
        let mut cold = cold;
        cold.result.iterations = polished.iterations;
        cold.attempts = attempts;
        Ok(cold)
    }

    /// The cold phase of [`Self::solve`] at the NLP tolerance `tolerance`.
    fn solve_cold_phase(&mut self, scenario: &Scenario, settings: &StsSettings, tolerance: f64) -> Result<StsSolution, InputError> {
        let build = |sts: &Self, sc: &Scenario| -> Result<OcpProblem<StsFunctions>, InputError> {
            let mut p = sts.build(sc, settings)?;
            p.options.nlp.tolerance = tolerance;
            Ok(p)
        };
        let mut problem = build(self, scenario)?;
        let mut budget = settings.max_iterations;
        let cap = cold_attempt_iterations(settings);
        problem.options.nlp.max_iterations = budget.min(cap);
        let first = self.run_with(&problem, None, true)?;
        let mut attempts = vec![SolveAttempt::of("cold", &problem, &first)];
        let mut spent = first.iterations;
        if first.status != SolverStatus::Solved && settings.transcription == Transcription::Converged && spent < budget {
            // A cold run can stall or reach its cap close to an optimum, its iterates cycling
            // there (measured: three iterates repeating at μ = 1e-7, the dual infeasibility not
            // falling below 1e-5). The Gauss–Newton-plus-constraints Hessian lacks the curvature
            // of the cost's residuals; Newton's method with the exact Hessian from the last
            // iterate (primal–dual, as a warm start) finishes most of the unstrained ones in a
            // few iterations (docs/sit-to-stand.md, "The exact restart"). A restart that does not
            // finish within its cap extends the budget by its own iterations, so the adaptive-μ
            // restart and everything after it run as they did without it.
            let mut exact = problem.clone();
            exact.options.hessian = HessianMode::ExactTape;
            exact.options.nlp.max_iterations = EXACT_RESTART_ITERATIONS;
            let before = spent;
            if let Some(ocp) = self.attempt("exact restart", &exact, Some(&first), false, &mut attempts, &mut spent)? {
                return Ok(finish_with(scenario, settings, exact, ocp, attempts));
            }
            budget += spent - before;
            // the converged transcription's cold run can end in a cycle near the optimum (one
            // spine of the eight, fused-stiff-S1-L5-L4: three iterates repeating at μ = 1e-7,
            // dual infeasibility 3.5e-6 … 1.8e-2, to the iteration limit); a primal–dual restart
            // from its last iterate with the adaptive barrier update finishes it (103
            // iterations), where a monotone restart cycles on. docs/sit-to-stand.md.
            let mut rescue = problem.clone();
            rescue.options.nlp.mu_strategy = MuStrategy::Adaptive;
            rescue.options.nlp.max_iterations = budget - spent;
            if let Some(ocp) = self.attempt("adaptive-mu restart", &rescue, Some(&first), false, &mut attempts, &mut spent)? {
                return Ok(finish_with(scenario, settings, problem, ocp, attempts));
            }
        }
        let n = scenario.segments;
        let neighbours = [(n * 6 / 5).max(n + 1), (n * 4 / 5).max(SEGMENTS_RANGE.0)];
        if first.status != SolverStatus::Solved {
            for m in neighbours.into_iter().filter(|&m| m != n && m <= SEGMENTS_RANGE.1) {
                if spent >= budget {
                    break;
                }
                let mut near = build(self, &Scenario { segments: m, ..scenario.clone() })?;
                near.options.nlp.max_iterations = (budget - spent).min(cap);
                let near_ocp = self.run(&near, None)?;
                attempts.push(SolveAttempt::of("neighbour grid", &near, &near_ocp));
                spent += near_ocp.iterations;
                if near_ocp.status == SolverStatus::Solved && spent < budget {
                    problem.options.nlp.max_iterations = (budget - spent).min(cap);
                    if let Some(ocp) = self.attempt("continuation", &problem, Some(&near_ocp), false, &mut attempts, &mut spent)? {
                        return Ok(finish_with(scenario, settings, problem, ocp, attempts));
                    }
                }
            }
        }
        // No neighbouring grid led to an answer: resume the first attempt from its last iterate
        // (primal–dual) with the budget left; after a stall, without the stall detector. On the
        // paper's trapezoid the caps, not the solver, ended the fine grids: one uncapped run at
        // 140 segments converges in 147 iterations (docs/sit-to-stand.md, "The paper's
        // trapezoid, cold and warm"). Tried last, so every solve the earlier steps converge is
        // unchanged.
        if matches!(first.status, SolverStatus::MaxIterations | SolverStatus::UserStop) && spent < budget {
            let mut resume = problem.clone();
            resume.options.nlp.max_iterations = budget - spent;
            let watch_stalls = first.status == SolverStatus::MaxIterations;
            if let Some(ocp) = self.attempt("resume", &resume, Some(&first), watch_stalls, &mut attempts, &mut spent)? {
                return Ok(finish_with(scenario, settings, problem, ocp, attempts));
            }
        }
        // the first attempt's status as recorded ("stalled" when the stall detector stopped it)
        let status = attempts[0].status;
        let mut sol = finish_with(scenario, settings, problem, first, attempts);
        sol.result.iterations = spent;
        sol.result.status = status;
        Ok(sol)
    }


    /// One cold NLP run from the smooth guess at `settings.tolerance` with
    /// `settings.max_iterations`: no stall detector, no grid continuation, no polish. What the
    /// interior-point method does on its own (the mesh study of `hipspine convergence --table10
    /// --direct`, docs/sit-to-stand.md); `nlp` replaces the NLP options when given (its
    /// tolerance and iteration limit are taken from `settings`).
    pub fn solve_direct(
        &mut self,
        scenario: &Scenario,
        settings: &StsSettings,
        nlp: Option<SolverOptions>,
    ) -> Result<StsSolution, InputError> {
        let mut problem = self.build(scenario, settings)?;
        if let Some(o) = nlp {
            problem.options.nlp = SolverOptions { tolerance: settings.nlp_tolerance(), max_iterations: settings.max_iterations, ..o };
        }
        let ocp = self.run(&problem, None)?;
        let attempts = vec![SolveAttempt::of("direct", &problem, &ocp)];
        Ok(finish_with(scenario, settings, problem, ocp, attempts))
    }

    /// The warm re-solves' variant from now on ([`WarmVariants::default`]: the planner's).
    pub fn set_warm_variants(&mut self, warm: WarmVariants) {
        self.warm = warm;
    }

    /// Sets (or clears) the progress callback, called with the iteration number of each solve.
    pub fn set_progress(&mut self, progress: Option<Box<dyn FnMut(usize)>>) {
        self.progress = progress;
    }

    fn run(&mut self, problem: &OcpProblem<StsFunctions>, warm: Option<&OcpSolution>) -> Result<OcpSolution, InputError> {
        self.run_with(problem, warm, false)
    }

    /// One fallback run of a cold solve ([`Self::run_with`]): recorded in `attempts` as `kind`,
    /// its iterations added to `spent`; if it converged, its solution, counting every iteration
    /// the solve has spent so far.
    fn attempt(
        &mut self,
        kind: &'static str,
        problem: &OcpProblem<StsFunctions>,
        warm: Option<&OcpSolution>,
        watch_stalls: bool,
        attempts: &mut Vec<SolveAttempt>,
        spent: &mut usize,
    ) -> Result<Option<OcpSolution>, InputError> {
        let mut ocp = self.run_with(problem, warm, watch_stalls)?;
        attempts.push(SolveAttempt::of(kind, problem, &ocp));
        *spent += ocp.iterations;
        if ocp.status != SolverStatus::Solved {
            return Ok(None);
        }
        ocp.iterations = *spent;
        Ok(Some(ocp))
    }

    /// One NLP run with the progress callback: cold, or warm from `warm` on the same grid
    /// (primal–dual) or on another (interpolated as the guess), so the page's iteration counter
    /// also runs through a grid continuation. With `watch_stalls` it stops early when the line
    /// search stalls: [`STALL_STEPS`] outer iterations in a row with a step below [`STALL_STEP`]
    /// (status `UserStop`).
    fn run_with(&mut self, problem: &OcpProblem<StsFunctions>, warm: Option<&OcpSolution>, watch_stalls: bool) -> Result<OcpSolution, InputError> {
        let progress = &mut self.progress;
        let mut small = 0usize;
        let errors = &mut self.run_errors;
        *errors = (f64::NAN, f64::NAN);
        let mut callback = |info: &IterationInfo| {
            if let Some(p) = progress.as_mut() {
                p(info.iteration);
            }
            if !info.restoration {
                let e = info.constraint_violation.max(info.dual_infeasibility);
                if errors.0.is_nan() {
                    errors.0 = e;
                }
                errors.1 = e;
            }
            small = if info.iteration >= STALL_ARMED_FROM && info.step < STALL_STEP { small + 1 } else { 0 };
            !watch_stalls || small < STALL_STEPS
        };
        match warm {
            Some(previous) => self.solver.solve_warm_with_callback(problem, previous, &mut callback),
            None => self.solver.solve_with_callback(problem, None, &mut callback),
        }
    }

    /// Warm solve from a neighbouring scenario's solution (the slider case). Same fused levels
    /// and grid: primal–dual warm start; otherwise the previous trajectory (its joint motion)
    /// is the guess.
    pub fn solve_warm(
        &mut self,
        scenario: &Scenario,
        settings: &StsSettings,
        previous: &StsSolution,
    ) -> Result<StsSolution, InputError> {
        let mut problem = self.build(scenario, settings)?;
        // (the filter reset is in the mesh's options, `sts_nlp_options`; off here only for the
        // side by side of examples/warm_filter_reset.rs)
        if self.warm.no_filter_reset {
            problem.options.nlp.max_filter_resets = 0;
        }
        let same_structure = previous.problem.functions.fused_joints == problem.functions.fused_joints
            && (previous.problem.bounds.final_time.upper - problem.bounds.final_time.upper).abs() < 1e-12;
        let (ocp, attempts) = if same_structure && settings.transcription == Transcription::Converged {
            // Near the solution Newton's local convergence is what a warm re-solve needs: the
            // exact Hessian (docs/sit-to-stand.md, "Warm re-solves on the converged mesh"), for
            // at most EXACT_WARM_START_ITERATIONS; if that does not converge, a run with the cold
            // solve's Hessian in the iterations left: from where the exact attempt stopped if it
            // reduced the optimality error there (docs/sit-to-stand.md, "Where the fallback
            // starts"), else from the same warm start again.
            let limit = problem.options.nlp.max_iterations;
            let mut exact = problem.clone();
            exact.options.hessian = HessianMode::ExactTape;
            exact.options.nlp.max_iterations = EXACT_WARM_START_ITERATIONS.min(limit);
            exact.options.nlp.hessian_reuse = if self.warm.fresh_hessians { 1 } else { WARM_HESSIAN_REUSE };
            let first = self.run(&exact, Some(&previous.ocp))?;
            if first.status == SolverStatus::Solved || first.iterations >= limit {
                problem = exact;
                let attempts = vec![SolveAttempt::of("warm", &problem, &first)];
                (first, attempts)
            } else {
                problem.options.nlp.max_iterations = limit - first.iterations;
                let (start_error, end_error) = self.run_errors;
                let onward = !self.warm.fallback_from_warm_start && first.status == SolverStatus::MaxIterations && end_error < start_error;
                let mut second = self.run(&problem, Some(if onward { &first } else { &previous.ocp }))?;
                // each attempt its own iterations; the solution counts both
                let kind = if onward { "warm from the exact attempt" } else { "warm" };
                let attempts = vec![SolveAttempt::of("exact warm", &exact, &first), SolveAttempt::of(kind, &problem, &second)];
                second.iterations += first.iterations;
                (second, attempts)
            }
        } else if same_structure {
            let ocp = self.run(&problem, Some(&previous.ocp))?;
            let attempts = vec![SolveAttempt::of("warm", &problem, &ocp)];
            (ocp, attempts)
        } else {
            // carry the joint motion over (rescaled in time), rebuild the fused-angle rows
            let g = previous.ocp.as_guess(2 * problem.options.method.n_points(problem.options.segments));
            let scale = problem.bounds.final_time.upper / previous.problem.bounds.final_time.upper;
            let nf = problem.functions.n_fused();
            let mut state: Vec<Vec<f64>> = g.state[..3 * N].to_vec();
            for (i, row) in state.iter_mut().enumerate() {
                let p = (i / N) as i32; // derivative order
                row.iter_mut().for_each(|v| *v /= scale.powi(p));
            }
            for &j in &problem.functions.fused_joints {
                let mean = g.state[j].iter().sum::<f64>() / g.state[j].len() as f64;
                state.push(vec![mean; g.time.len()]);
            }
            debug_assert_eq!(state.len(), 3 * N + nf);
            let mut control = g.control.clone();
            for row in control.iter_mut().take(N) {
                row.iter_mut().for_each(|v| *v /= scale.powi(3));
            }
            problem.guess = Guess { time: g.time.iter().map(|t| t * scale).collect(), state, control };
            let ocp = self.run(&problem, None)?;
            let attempts = vec![SolveAttempt::of("warm", &problem, &ocp)];
            (ocp, attempts)
        };
        Ok(finish_with(scenario, settings, problem, ocp, attempts))
    }
}

fn deg(v: f64) -> f64 {
    v.to_degrees()
}

/// [`finish`] with the NLP runs behind the solution, the problem's iteration limit back at the
/// settings' (a solve's attempts run under smaller caps).
fn finish_with(scenario: &Scenario, settings: &StsSettings, mut problem: OcpProblem<StsFunctions>, ocp: OcpSolution, attempts: Vec<SolveAttempt>) -> StsSolution {
    problem.options.nlp.max_iterations = settings.max_iterations;
    let mut sol = finish(scenario, settings, problem, ocp);
    sol.attempts = attempts;
    sol
}

fn finish(scenario: &Scenario, settings: &StsSettings, problem: OcpProblem<StsFunctions>, ocp: OcpSolution) -> StsSolution {
    let f = &problem.functions;
    let m = &f.model;
    let np = ocp.time.len();
    let tf = problem.bounds.final_time.upper;
    let mut angles = vec![vec![0.0; np]; N];
    let mut speeds = vec![vec![0.0; np]; N];
    let mut torques = vec![vec![0.0; np]; N];
    let mut r = StsResult {
        scenario: scenario.clone(),
        transcription: settings.transcription,
        status: status_name(&ocp.status),
        iterations: ocp.iterations,
        nlp_tolerance: (ocp.status == SolverStatus::Solved).then_some(problem.options.nlp.tolerance),
        solve_ms: 0.0,
        objective: ocp.objective,
        torque_cost: 0.0,
        jerk_cost: 0.0,
        time_s: ocp.time.clone(),
        percent_motion: ocp.time.iter().map(|t| 100.0 * t / tf).collect(),
        seat_off_percent: 100.0 * f.seat_off_time_s / tf,
        joint_angles_deg: BTreeMap::new(),
        joint_velocities_deg_s: BTreeMap::new(),
        joint_torques_nm: BTreeMap::new(),
        peak_strength_shares: BTreeMap::new(),
        pelvic_tilt_deg: Vec::with_capacity(np),
        lumbar_lordosis_deg: Vec::with_capacity(np),
        hip_flexion_deg: Vec::with_capacity(np),
        sacral_slope_deg: Vec::with_capacity(np),
        seat_force_n: Vec::with_capacity(np),
        cop_x_m: Vec::with_capacity(np),
        com_m: Vec::with_capacity(np),
        joint_positions_m: Vec::with_capacity(np),
        delta_ss_deg: 0.0,
        delta_ll_deg: 0.0,
        peak_hip_flexion_deg: f64::NEG_INFINITY,
        fused_angles_deg: (0..f.n_fused()).map(|k| deg(ocp.state[3 * N + k][0])).collect(),
    };
    let weights = quadrature_weights(&ocp);
    for p in 0..np {
        let x: Vec<f64> = ocp.state.iter().map(|row| row[p]).collect();
        let seat = ocp.control[N][p];
        let pq = f.quantities(&x, seat);
        let q: [f64; N] = std::array::from_fn(|i| x[i]);
        let kin = kinematics(m, &q);
        for i in 0..N {
            angles[i][p] = deg(x[i]);
            speeds[i][p] = deg(x[N + i]);
            torques[i][p] = pq.torques[i];
            r.torque_cost += weights[p] * (pq.torques[i] * f.inv_strength[i]).powi(2);
            r.jerk_cost += weights[p] * (ocp.control[i][p] * f.sqrt_jerk_weight[i]).powi(2);
        }
        r.pelvic_tilt_deg.push(deg(kin.pelvic_tilt));
        r.lumbar_lordosis_deg.push(deg(kin.lumbar_lordosis));
        r.hip_flexion_deg.push(deg(kin.hip_flexion));
        r.sacral_slope_deg.push(deg(kin.sacral_slope));
        r.seat_force_n.push(seat);
        let [fx, fy] = pq.ground_force;
        r.cop_x_m.push((pq.ground_moment - fx * m.feet.ankle_height_m) / fy);
        r.com_m.push(kin.whole_body_com);
        let mut fig: Vec<[f64; 2]> = kin.joint_positions.to_vec();
        fig.push(kin.vertex);
        r.joint_positions_m.push(fig);
        r.peak_hip_flexion_deg = r.peak_hip_flexion_deg.max(deg(kin.hip_flexion));
    }
    r.delta_ss_deg = r.sacral_slope_deg[np - 1] - r.sacral_slope_deg[0];
    r.delta_ll_deg = r.lumbar_lordosis_deg[np - 1] - r.lumbar_lordosis_deg[0];
    for i in 0..N {
        r.joint_angles_deg.insert(JOINT_NAMES[i].into(), std::mem::take(&mut angles[i]));
        r.joint_velocities_deg_s.insert(JOINT_NAMES[i].into(), std::mem::take(&mut speeds[i]));
        let peak = torques[i].iter().fold(0.0f64, |m, u| m.max(u.abs()));
        r.peak_strength_shares.insert(JOINT_NAMES[i].into(), peak * f.inv_strength[i]);
        r.joint_torques_nm.insert(JOINT_NAMES[i].into(), std::mem::take(&mut torques[i]));
    }
    StsSolution { attempts: Vec::new(), result: r, ocp, problem }
}

/// Quadrature weights (s) of the solution's points: ∫ L dt ≈ Σ w_p L_p.
fn quadrature_weights(ocp: &OcpSolution) -> Vec<f64> {
    let np = ocp.time.len();
    let t = ocp.time[np - 1] - ocp.time[0];
    let k = ocp.segments as f64;
    let mut w = vec![0.0; np];
    if !ocp.uniform {
        // segments of their own lengths (junctions at seat-off)
        let nodes = ocp.node_indices();
        for s in 0..ocp.segments {
            let h = ocp.time[nodes[s + 1]] - ocp.time[nodes[s]];
            match ocp.method {
                Method::Trapezoidal => {
                    w[s] += 0.5 * h;
                    w[s + 1] += 0.5 * h;
                }
                Method::HermiteSimpson => {
                    w[2 * s] += h / 6.0;
                    w[2 * s + 1] += 4.0 * h / 6.0;
                    w[2 * s + 2] += h / 6.0;
                }
            }
        }
        return w;
    }
    match ocp.method {
        Method::Trapezoidal => {
            for s in 0..ocp.segments {
                w[s] += 0.5 * t / k;
                w[s + 1] += 0.5 * t / k;
            }
        }
        Method::HermiteSimpson => {
            for s in 0..ocp.segments {
                w[2 * s] += t / (6.0 * k);
                w[2 * s + 1] += 4.0 * t / (6.0 * k);
                w[2 * s + 2] += t / (6.0 * k);
            }
        }
    }
    w
}

/// The forward-dynamics check. The optimal active torques (u(t) = ID − passive − Qseat along
/// the collocation interpolant) and the seat force are fed to forward dynamics,
/// M q̈ = u + passive + Qseat − C − G, and integrated with classical RK4 (`steps_per_segment`
/// steps per collocation segment). The standing-up body is an unstable chain (an inverted
/// pendulum with time constant ≈ 0.3 s), so an open-loop integration over the whole motion
/// amplifies any small difference exponentially; the check therefore restarts from the
/// collocated state at every grid node and integrates across one segment (multiple shooting).
/// Returns the largest joint-angle error (rad) and joint-speed error (rad/s) at the segment ends.
pub fn forward_simulation_error(solution: &StsSolution, steps_per_segment: usize) -> (f64, f64) {
    let ocp = &solution.ocp;
    let nodes = ocp.node_indices();
    let (mut eq, mut eqd) = (0.0f64, 0.0f64);
    for k in 0..ocp.segments {
        let (t0, t1) = (ocp.time[nodes[k]], ocp.time[nodes[k + 1]]);
        let (a, b) = integrate_forward(solution, t0, t1, steps_per_segment);
        eq = eq.max(a);
        eqd = eqd.max(b);
    }
    (eq, eqd)
}

/// Open-loop RK4 of the optimal torques from the collocated state at `t_start` to `t_end`
/// (`steps` steps); largest joint-angle (rad) and joint-speed (rad/s) error along the way.
pub fn integrate_forward(solution: &StsSolution, t_start: f64, t_end: f64, steps: usize) -> (f64, f64) {
    let f = &solution.problem.functions;
    let m = &f.model;
    let ocp = &solution.ocp;
    let h = (t_end - t_start) / steps.max(1) as f64;
    let accel = |t: f64, q: &[f64; N], qd: &[f64; N]| -> [f64; N] {
        let (x, u) = ocp.interpolate(t);
        let mut tau = f.quantities(&x, u[N]).torques;
        let seat = u[N];
        let kin = kinematics(m, q);
        let hip = kin.joint_positions[2];
        for (j, tj) in tau.iter_mut().enumerate().take(2) {
            *tj += (hip[0] - kin.joint_positions[j][0]) * seat * m.joint_sign[j];
        }
        // the optimal torques were computed with the smoothed passive law: add it back
        let p_smooth = problem::smooth_passive_torques(m, q, qd);
        let p_model = crate::model::passive_torques(m, q, qd);
        for i in 0..N {
            tau[i] += p_smooth[i] - p_model[i];
        }
        forward_dynamics(m, q, qd, &tau, true).unwrap_or([f64::NAN; N])
    };
    let (x0, _) = ocp.interpolate(t_start);
    let mut q: [f64; N] = std::array::from_fn(|i| x0[i]);
    let mut qd: [f64; N] = std::array::from_fn(|i| x0[N + i]);
    let (mut err_q, mut err_qd) = (0.0f64, 0.0f64);
    let add = |a: &[f64; N], b: &[f64; N], s: f64| -> [f64; N] { std::array::from_fn(|i| a[i] + s * b[i]) };
    for k in 0..steps.max(1) {
        let t = t_start + k as f64 * h;
        let k1a = accel(t, &q, &qd);
        let (q2, v2) = (add(&q, &qd, h / 2.0), add(&qd, &k1a, h / 2.0));
        let k2a = accel(t + h / 2.0, &q2, &v2);
        let (q3, v3) = (add(&q, &v2, h / 2.0), add(&qd, &k2a, h / 2.0));
        let k3a = accel(t + h / 2.0, &q3, &v3);
        let (q4, v4) = (add(&q, &v3, h), add(&qd, &k3a, h));
        let k4a = accel(t + h, &q4, &v4);
        let v1 = qd;
        for i in 0..N {
            q[i] += h / 6.0 * (v1[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            qd[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
        }
        let (x, _) = ocp.interpolate(t + h);
        for i in 0..N {
            err_q = err_q.max((q[i] - x[i]).abs());
            err_qd = err_qd.max((qd[i] - x[N + i]).abs());
        }
    }
    (err_q, err_qd)
}

/// One row of the mesh-convergence report.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ConvergenceRow {
    pub segments: usize,
    pub status: SolveStatus,
    pub iterations: usize,
    pub peak_hip_flexion_deg: f64,
    /// max − min of the pelvic tilt over the motion (deg).
    pub pelvic_tilt_range_deg: f64,
    pub objective: f64,
}

/// Solves `scenario` on each grid of `segments` (each warm-started from the previous one's
/// trajectory; a warm start that fails is re-solved cold) and reports the key outputs.
pub fn mesh_convergence(
    scenario: &Scenario,
    settings: &StsSettings,
    segments: &[usize],
) -> Result<Vec<ConvergenceRow>, InputError> {
    mesh_convergence_with(&mut SitToStand::new(), scenario, settings, segments)
}

/// [`mesh_convergence`] with the given solver (and so its motion, [`SitToStand::with_builder`]).
pub fn mesh_convergence_with(
    sts: &mut SitToStand,
    scenario: &Scenario,
    settings: &StsSettings,
    segments: &[usize],
) -> Result<Vec<ConvergenceRow>, InputError> {
    let mut rows = Vec::new();
    let mut prev: Option<StsSolution> = None;
    for &n in segments {
        let sc = Scenario { segments: n, ..scenario.clone() };
        // warm from the previous grid; a warm start that does not converge falls back to the
        // cold solve (with its grid continuation), and both attempts' iterations are counted
        let sol = match &prev {
            Some(p) => {
                let capped = StsSettings { max_iterations: settings.max_iterations.min(CONVERGENCE_WARM_ITERATIONS), ..settings.clone() };
                let warm = sts.solve_warm(&sc, &capped, p)?;
                if warm.result.status.is_converged() {
                    warm
                } else {
                    let mut cold = sts.solve(&sc, settings)?;
                    cold.result.iterations += warm.result.iterations;
                    cold
                }
            }
            None => sts.solve(&sc, settings)?,
        };
        let r = &sol.result;
        let pt_max = r.pelvic_tilt_deg.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let pt_min = r.pelvic_tilt_deg.iter().cloned().fold(f64::INFINITY, f64::min);
        rows.push(ConvergenceRow {
            segments: n,
            status: r.status,
            iterations: r.iterations,
            peak_hip_flexion_deg: r.peak_hip_flexion_deg,
            pelvic_tilt_range_deg: pt_max - pt_min,
            objective: r.objective,
        });
        prev = Some(sol);
    }
    Ok(rows)
}
