//! The predictive sit-to-stand: physical checks, warm start, bad input, and the paper's
//! findings (Fig. 9, §3.3).

use std::sync::OnceLock;

use hipspine::model::{kinematics, JOINT_NAMES};
use hipspine::scalar::{Dual, Scalar};
use hipspine::spine::{LumbarLevel, NEUTRAL_ANGLE_RAD};
use hipspine::sts::problem::{smooth_passive_torques, StsFunctions};
use hipspine::sts::*;
use hipspine::sts::problem;

fn solve(name: &str) -> StsSolution {
    SitToStand::new().solve(&Scenario::named(name).unwrap(), &StsSettings::default()).unwrap()
}

fn normal() -> &'static StsSolution {
    static S: OnceLock<StsSolution> = OnceLock::new();
    S.get_or_init(|| solve("normal"))
}

fn fused() -> &'static StsSolution {
    static S: OnceLock<StsSolution> = OnceLock::new();
    S.get_or_init(|| solve("fusion-S1-L5-L4"))
}

fn stiff() -> &'static StsSolution {
    static S: OnceLock<StsSolution> = OnceLock::new();
    S.get_or_init(|| solve("stiff"))
}

#[test]
fn normal_scenario_converges_from_sitting_to_standing() {
    let r = &normal().result;
    assert_eq!(r.status, "converged");
    let n = r.time_s.len();
    // boundary postures: knee 95° → 0°, hip flexion sitting → 0°, at rest at both ends
    assert!((r.joint_angles_deg["knee"][0] - DEFAULT_SITTING_KNEE_DEG).abs() < 1e-6);
    assert!(r.joint_angles_deg["knee"][n - 1].abs() < 1e-6);
    assert!((r.pelvic_tilt_deg[0] - 31.8).abs() < 1e-6 && (r.pelvic_tilt_deg[n - 1] - 13.5).abs() < 1e-6);
    for name in JOINT_NAMES {
        assert!(r.joint_velocities_deg_s[name][0].abs() < 1e-6 && r.joint_velocities_deg_s[name][n - 1].abs() < 1e-6);
    }
    assert!((r.delta_ss_deg - 18.3).abs() < 1e-6, "ΔSS follows from the two pelvic tilts");
    // the lumbar levels sit at their passive sitting angles: lordosis 60° − 16.6° (Endo 2012)
    assert!((r.lumbar_lordosis_deg[0] - (60.0 - 16.6)).abs() < 1e-6, "{}", r.lumbar_lordosis_deg[0]);
}

fn model_of(name: &str) -> hipspine::model::Model {
    let s = Scenario::named(name).unwrap();
    hipspine::model::Model::new(&s.patient(), &s.spine()).unwrap()
}

#[test]
fn sitting_lumbar_flexion_is_the_passive_response_to_one_calibrated_moment() {
    let settings = StsSettings::default();
    let normal = sitting_lumbar_flexion(&model_of("normal"), &settings);
    // calibration: the normal spine flexes by ΔPT − thorax recline = 18.3° − 1.7° in all
    let total: f64 = normal.iter().sum::<f64>().to_degrees();
    assert!((total - 16.6).abs() < 1e-6, "{total}");
    // one moment: every level's passive torque at rest is the same (equilibrium of a chain
    // under a common bending moment), and it is a flexion load (torque < 0 at flexion > 0)
    let torque = |m: &hipspine::model::Model, k: usize, phi: f64| {
        hipspine::spine::joint_passive_torque(LumbarLevel::ALL[k], phi, 0.0, m.spine.stiffness_factor)
    };
    let nm = model_of("normal");
    let t0 = torque(&nm, 0, normal[0]);
    assert!(t0 < 0.0);
    for k in 0..6 {
        assert!(normal[k] > 0.0);
        assert!((torque(&nm, k, normal[k]) - t0).abs() < 1e-6 * t0.abs(), "level {k}");
    }
    // the same moment flexes a stiffer spine less, at every level
    let sm = model_of("stiff");
    let stiff = sitting_lumbar_flexion(&sm, &settings);
    for k in 0..6 {
        assert!(stiff[k] < normal[k] - 1e-3, "level {k}: {} vs {}", stiff[k], normal[k]);
        assert!((torque(&sm, k, stiff[k]) - t0).abs() < 1e-6 * t0.abs(), "level {k}");
    }
    // a fused level stays at its (standing) neutral angle; the others take the same moment
    let fm = model_of("fusion-S1-L5-L4");
    let fused = sitting_lumbar_flexion(&fm, &settings);
    assert_eq!((fused[0], fused[1]), (0.0, 0.0));
    for k in 2..6 {
        assert!((fused[k] - normal[k]).abs() < 1e-9);
    }
}

#[test]
fn a_stiffer_or_fused_spine_sits_with_a_less_reclined_pelvis() {
    let settings = StsSettings::default();
    // through the kinematic chain: the pelvic tilt of the sitting posture, and the thorax (body 8)
    // reclined by the setting against the standing posture
    let sitting = |name: &str, st: &StsSettings| {
        let m = model_of(name);
        let sit = kinematics(&m, &sitting_posture(&m, st));
        let stand = kinematics(&m, &standing_posture(&m, st));
        (sit.pelvic_tilt.to_degrees(), (sit.body_angles[8] - stand.body_angles[8]).to_degrees())
    };
    for name in SCENARIO_NAMES {
        let (_, recline) = sitting(name, &settings);
        assert!((recline - settings.sitting_thorax_recline_deg).abs() < 1e-9, "{name}: {recline}");
    }
    let pt = |name: &str| sitting(name, &settings).0;
    assert!((pt("normal") - 31.8).abs() < 1e-6);
    assert!(pt("stiff") < pt("normal") - 3.0, "{}", pt("stiff"));
    assert!(pt("fused-stiff-S1-L5-L4") < pt("stiff"));
    assert!(pt("fusion-S1-L5-L4") < pt("fusion-S1-L5"));
    // the earlier formulation: every spine at the prescribed sitting tilt, spine at neutral
    let prescribed = StsSettings { passive_sitting_spine: false, ..StsSettings::default() };
    assert!((sitting("stiff", &prescribed).0 - 31.8).abs() < 1e-9);
    // and the solved motion starts there: ΔSS smaller for the stiff spine
    assert!(stiff().result.delta_ss_deg < normal().result.delta_ss_deg - 3.0);
}

#[test]
fn the_sitting_calibration_is_refused_where_the_disc_law_has_several_equilibria() {
    // 30° in all (5° per level) would sit inside the disc law's non-monotone stretch (4.2–4.9°)
    let s = StsSettings { sitting_pelvic_tilt_deg: 13.5 + 1.7 + 30.0, ..StsSettings::default() };
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "sitting_pelvic_tilt_deg");
    assert!(e.message.contains("between 0 and 24"), "{}", e.message);
    // at the limit, the calibration is met
    let s = StsSettings { sitting_pelvic_tilt_deg: 13.5 + 1.7 + 24.0, ..StsSettings::default() };
    s.validate().unwrap();
    let total: f64 = sitting_lumbar_flexion(&model_of("normal"), &s).iter().sum::<f64>().to_degrees();
    assert!((total - 24.0).abs() < 1e-6, "{total}");
}

#[test]
fn a_sitting_posture_out_of_range_names_the_settings() {
    // ankle −20°, knee 120° tips the thigh up: the hip would exceed its 120° flexion bound
    let s = StsSettings { sitting_ankle_deg: -20.0, sitting_knee_deg: 120.0, ..StsSettings::default() };
    let e = SitToStand::new().solve(&Scenario::named("stiff").unwrap(), &s).map(|_| ()).unwrap_err();
    assert_eq!(e.field, "sitting_posture");
    assert!(e.message.contains("hip") && e.message.contains("sitting_knee_deg"), "{}", e.message);
}

/// The paper's Table 8 gives the range of motion of its validated sit-to-stand (subject 2, the
/// anthropometry of the default patient): knee 95°, hip 98°. The seat sets the knee range; the
/// hip range is the model's own answer. Its spinal rows (L5 35°, L3 12°, L1 8°, T6 6°) are
/// marker-based and exceed the physiological range of one lumbar joint (White & Panjabi: at
/// most 17°), so they are not joint angles of this model and are only printed.
#[test]
fn the_normal_motion_has_the_knee_and_hip_range_of_the_papers_table_8() {
    let r = &normal().result;
    let range = |name: &str| {
        let v = &r.joint_angles_deg[name];
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    for name in JOINT_NAMES {
        eprintln!("range of motion {name}: {:.1}°", range(name));
    }
    assert!((range("knee") - 95.0).abs() < 1.0, "knee {:.1}°", range("knee"));
    assert!((range("hip") - 98.0).abs() < 3.0, "hip {:.1}° against Table 8's 98°", range("hip"));
    // and the hip's range is its peak flexion: it stands at 0°
    assert!((range("hip") - r.peak_hip_flexion_deg).abs() < 1e-9);
}

#[test]
fn a_stalled_cold_solve_recovers_by_grid_continuation() {
    // fusion-L4-L3-L2 on 25 segments from the 100° seat stalls in the line search from the smooth
    // guess (measured: no progress after iteration 27); the neighbouring 30-segment grid converges
    // and warm-starts it. (From the default 95° seat it converges cold, in 72 iterations.)
    let seat = StsSettings::with_sitting_knee(100.0).unwrap();
    let sol = SitToStand::new().solve(&Scenario::named("fusion-L4-L3-L2").unwrap(), &seat).unwrap();
    assert_eq!(sol.result.status, "converged");
    assert_eq!(sol.ocp.segments, 25);
    let a = &sol.attempts;
    let kinds: Vec<&str> = a.iter().map(|x| x.kind).collect();
    eprintln!("attempts: {:?}", a);
    assert_eq!(&kinds[..3], &["cold", "neighbour grid", "continuation"]);
    assert_eq!(a[0].status, "stalled");
    assert!(a[0].iterations < COLD_ATTEMPT_ITERATIONS, "the stall detector stopped it early: {}", a[0].iterations);
    assert_eq!((a[1].segments, a[1].status.as_str()), (30, "converged"));
    assert_eq!((a[2].segments, a[2].status.as_str()), (25, "converged"));
    // every attempt is counted, and the tolerance met is reported: the polish (if it ran and
    // failed) leaves the 1e-4 solution
    assert_eq!(sol.result.iterations, a.iter().map(|x| x.iterations).sum::<usize>());
    let polished = a.last().map(|x| x.kind == "polish" && x.status == "converged").unwrap_or(false);
    let expected = if polished { seat.tolerance } else { seat.cold_tolerance };
    assert_eq!(sol.result.nlp_tolerance, Some(expected));
}

#[test]
fn a_capped_cold_attempt_that_no_neighbour_grid_rescues_is_resumed() {
    // fusion-S1-L5-L4 on 140 segments of the paper's trapezoid: the first attempt and both
    // neighbouring grids (168, 112) end at their 100-iteration caps; the first attempt resumed
    // from its last iterate converges (measured: in 10 iterations). Before the resume the solve
    // failed after its 300 iterations (docs/sit-to-stand.md, "The paper's trapezoid").
    let paper = StsSettings { transcription: Transcription::Paper, ..StsSettings::default() };
    let sc = Scenario { segments: 140, ..Scenario::named("fusion-S1-L5-L4").unwrap() };
    let sol = SitToStand::new().solve(&sc, &paper).unwrap();
    let a = &sol.attempts;
    eprintln!("attempts: {:?}", a);
    assert_eq!(sol.result.status, "converged");
    assert_eq!(sol.ocp.segments, 140);
    assert_eq!((a[0].kind, a[0].status.as_str(), a[0].iterations), ("cold", "iteration-limit", COLD_ATTEMPT_ITERATIONS));
    let resume = a.iter().position(|x| x.kind == "resume").expect("a resume attempt");
    assert!(a[1..resume].iter().all(|x| x.kind != "continuation" || x.status != "converged"), "no earlier step converged");
    assert_eq!((a[resume].segments, a[resume].status.as_str()), (140, "converged"));
    assert_eq!(sol.result.iterations, a.iter().map(|x| x.iterations).sum::<usize>());
    assert!(sol.result.iterations <= paper.max_iterations);
}

#[test]
fn optimal_torques_reproduce_the_trajectory_under_forward_dynamics() {
    // RK4 (20 steps per segment) of M q̈ = u + passive + Qseat − C − G from every node.
    let (eq, eqd) = forward_simulation_error(normal(), 20);
    eprintln!("forward-dynamics check: max joint-angle error {:.4} rad ({:.2}°), speed {:.3} rad/s", eq, eq.to_degrees(), eqd);
    assert!(eq < 0.02, "joint-angle error {eq} rad over one segment");
    // the error comes from the discretisation: it falls on a finer grid
    let fine = SitToStand::new()
        .solve(&Scenario { segments: 50, ..Scenario::named("normal").unwrap() }, &StsSettings::default())
        .unwrap();
    let (eq_fine, _) = forward_simulation_error(&fine, 20);
    eprintln!("50 segments: {:.4} rad", eq_fine);
    assert!(eq_fine < 0.5 * eq, "{eq_fine} vs {eq}");
}

#[test]
fn centre_of_pressure_stays_inside_the_foot_and_the_body_rises() {
    for sol in [normal(), fused()] {
        let r = &sol.result;
        let feet = sol.problem.functions.model.feet;
        for (p, cop) in r.cop_x_m.iter().enumerate() {
            assert!(*cop >= feet.heel_x_m - 1e-6 && *cop <= feet.toe_x_m + 1e-6, "COP {cop} m at {p}");
        }
        let n = r.com_m.len();
        assert!(r.com_m[n - 1][1] > r.com_m[0][1] + 0.2, "COM rises {:?} → {:?}", r.com_m[0], r.com_m[n - 1]);
        // not falling backwards: standing with the COM over the feet, seat force gone after seat-off
        assert!(r.com_m[n - 1][0] >= feet.heel_x_m && r.com_m[n - 1][0] <= feet.toe_x_m);
        for (p, f) in r.seat_force_n.iter().enumerate() {
            assert!(*f >= -1e-6);
            if r.percent_motion[p] >= r.seat_off_percent {
                assert!(f.abs() < 1e-6, "seat force {f} N after seat-off");
            }
        }
    }
}

#[test]
fn fused_levels_stay_within_their_range_of_motion() {
    let r = &fused().result;
    assert_eq!(r.status, "converged");
    for (k, level) in ["S1-L5", "L5-L4"].iter().enumerate() {
        let c = r.fused_angles_deg[k];
        let a = &r.joint_angles_deg[*level];
        let (lo, hi) = a.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
        assert!(lo >= c - 0.75 - 1e-6 && hi <= c + 0.75 + 1e-6, "{level}: {lo}…{hi} around {c}");
    }
    // an unfused level moves
    let a = &r.joint_angles_deg["L3-L2"];
    let (lo, hi) = a.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    assert!(hi - lo > 2.0);
}

#[test]
fn warm_start_after_a_stiffness_change_needs_fewer_iterations() {
    let mut sts = SitToStand::new();
    let settings = StsSettings::default();
    let base = sts.solve(&Scenario::named("normal").unwrap(), &settings).unwrap();
    let moved = Scenario { stiffness_factor: 1.1, name: "custom".into(), ..Scenario::named("normal").unwrap() };
    let cold = sts.solve(&moved, &settings).unwrap();
    let warm = sts.solve_warm(&moved, &settings, &base).unwrap();
    eprintln!("stiffness 1.0 → 1.1: cold {} iterations, warm {}", cold.result.iterations, warm.result.iterations);
    assert_eq!(warm.result.status, "converged");
    assert!(warm.result.iterations < cold.result.iterations);
    assert!((warm.result.objective - cold.result.objective).abs() < 1e-2 * cold.result.objective);
}

#[test]
fn the_progress_callback_counts_every_iteration_of_a_warm_solve_on_the_same_or_another_grid() {
    use std::sync::{Arc, Mutex};
    let seen = Arc::new(Mutex::new(Vec::<usize>::new()));
    let mut sts = SitToStand::new();
    let sink = seen.clone();
    sts.set_progress(Some(Box::new(move |i| sink.lock().unwrap().push(i))));
    let settings = StsSettings::default();
    let base = normal();
    for segments in [25, 30] {
        // 30 segments: the previous solution is interpolated onto the new grid (the path of a
        // grid continuation), which must report its iterations as the same-grid warm start does
        let moved = Scenario { stiffness_factor: 1.1, segments, name: "custom".into(), ..Scenario::named("normal").unwrap() };
        seen.lock().unwrap().clear();
        let warm = sts.solve_warm(&moved, &settings, base).unwrap();
        let calls = seen.lock().unwrap().clone();
        assert_eq!(warm.result.status, "converged", "{segments} segments");
        assert!(warm.result.iterations > 0);
        assert_eq!(calls.len(), warm.result.iterations, "{segments} segments: callback calls {calls:?}");
        assert_eq!(calls, (0..warm.result.iterations).collect::<Vec<_>>(), "{segments} segments");
    }
}

#[test]
fn bad_scenarios_are_rejected_with_field_and_range() {
    let ok = Scenario::default();
    let cases: Vec<(Scenario, &str)> = vec![
        (Scenario { stiffness_factor: 0.5, ..ok.clone() }, "stiffness_factor"),
        (Scenario { height_cm: 90.0, ..ok.clone() }, "height_cm"),
        (Scenario { mass_kg: f64::NAN, ..ok.clone() }, "mass_kg"),
        (Scenario { duration_s: 10.0, ..ok.clone() }, "duration_s"),
        (Scenario { segments: 2, ..ok.clone() }, "segments"),
        (Scenario { fused_levels: vec![LumbarLevel::L1T12], ..ok.clone() }, "fused_levels[0]"),
        (Scenario { fused_levels: vec![LumbarLevel::S1L5, LumbarLevel::S1L5], ..ok.clone() }, "fused_levels[1]"),
    ];
    for (s, field) in cases {
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert!(SitToStand::new().solve(&s, &StsSettings::default()).is_err());
    }
    let e = Scenario { duration_s: 10.0, ..ok.clone() }.validate().unwrap_err();
    assert_eq!(e.to_string(), "`duration_s`: must be between 0.8 and 4 s, got 10");
    let e = StsSettings { joint_strength_nm: [0.0; 10], ..Default::default() }.validate().unwrap_err();
    assert_eq!(e.field, "joint_strength_nm[0]");
}

/// The seat's generalised force is Q_j = F·∂p_hip/∂q_j (virtual work), checked against central
/// differences of the hip position.
#[test]
fn seat_generalised_force_matches_virtual_work() {
    let f: &StsFunctions = &normal().problem.functions;
    let m = &f.model;
    let x: Vec<f64> = (0..30).map(|i| 0.05 + 0.03 * (i as f64).sin()).collect();
    let seat = 300.0;
    let with = f.quantities(&x, seat).torques;
    let without = f.quantities(&x, 0.0).torques;
    let q: [f64; 10] = std::array::from_fn(|i| x[i]);
    for j in 0..10 {
        let h = 1e-6;
        let (mut qp, mut qm) = (q, q);
        qp[j] += h;
        qm[j] -= h;
        let dy = (kinematics(m, &qp).joint_positions[2][1] - kinematics(m, &qm).joint_positions[2][1]) / (2.0 * h);
        // u = ID − passive − Q: the seat lowers the active torque by Q_j = F·∂y_hip/∂q_j
        let q_j = without[j] - with[j];
        assert!((q_j - seat * dy).abs() < 1e-5 * (1.0 + seat * dy.abs()), "joint {j}: {q_j} vs {}", seat * dy);
    }
}

/// The smoothed passive law differs from the model's by at most ½·|Δp3|·ε·k (the disc) plus
/// 3w/16 N on a 0.1 m arm for each of the three ligaments that can go slack, and has a continuous
/// slope across the disc's branch switch (the geometric zero). (The ligaments' ramps:
/// tests/spine_unit.rs.)
#[test]
fn smoothed_disc_law_is_close_and_has_a_continuous_slope() {
    let m = &normal().problem.functions.model;
    let j = 5; // L4–L3
    let kink = -NEUTRAL_ANGLE_RAD[LumbarLevel::L4L3.index()];
    let slope = |q: f64| {
        let mut qq = [Dual::<1>::cst(0.0); 10];
        qq[j] = Dual::<1>::var(q, 0);
        smooth_passive_torques(m, &qq, &[Dual::<1>::cst(0.0); 10])[j].eps[0]
    };
    let (below, above) = (slope(kink - 1e-7), slope(kink + 1e-7));
    assert!((below - above).abs() < 1e-3, "{below} vs {above}");
    for q in [-0.1, 0.0, kink, 0.1, 0.2] {
        let mut qq = [0.0; 10];
        qq[j] = q;
        let s = smooth_passive_torques(m, &qq, &[0.0; 10])[j];
        let p = hipspine::model::passive_torques(m, &qq, &[0.0; 10])[j];
        let ligaments = 3.0 * 3.0 * problem::LIGAMENT_SLACK_SMOOTHING_N / 16.0 * 0.1;
        assert!((s - p).abs() <= 0.5 * 25.145 * problem::DISC_KINK_SMOOTHING_RAD + ligaments + 1e-12, "{q}: {s} vs {p}");
    }
}

#[test]
fn cup_analysis_gets_hip_flexion_in_the_standing_radiograph_frame() {
    // Radiographic cup angles are read on a standing radiograph: the cup's pelvis frame is the
    // pelvis at its standing tilt, in which a vertical thigh has zero flexion (q₂ = 0).
    let r = &normal().result;
    let motion = r.hip_motion().unwrap();
    for (a, b) in motion.hip_flexion_rad.iter().zip(&r.hip_flexion_deg) {
        assert!((a.to_degrees() - b).abs() < 1e-9);
    }
    // standing ends with the thigh vertical under a pelvis at its standing tilt
    assert!(motion.hip_flexion_rad.last().unwrap().abs() < 1e-6);
}

// --- The paper's findings (Fig. 9, §3.3). See docs/sit-to-stand.md, "Findings": the fused
// findings emerge; the stiff-spine ones do not, and those tests are ignored with the reason.

#[test]
fn a_sacral_fusion_needs_more_hip_flexion_and_a_more_anterior_pelvis_than_the_normal_spine() {
    let (n, f) = (&normal().result, &fused().result);
    eprintln!(
        "peak hip flexion normal {:.1}°, fusion-S1-L5-L4 {:.1}°; mid-motion PT {:.1}° vs {:.1}°",
        n.peak_hip_flexion_deg, f.peak_hip_flexion_deg, n.mid_motion_pelvic_tilt_deg(), f.mid_motion_pelvic_tilt_deg()
    );
    assert!(f.peak_hip_flexion_deg > n.peak_hip_flexion_deg + 1.0);
    assert!(f.mid_motion_pelvic_tilt_deg() < n.mid_motion_pelvic_tilt_deg() - 1.0);
}

#[test]
fn sacrum_involvement_forces_more_hip_flexion_than_the_same_number_of_other_fused_levels() {
    let peak = |name: &str| {
        let s = solve(name);
        assert_eq!(s.result.status, "converged", "{name}");
        s.result.peak_hip_flexion_deg
    };
    let (s1l5, l3l2) = (peak("fusion-S1-L5"), peak("fusion-L3-L2"));
    let l5l4l3 = peak("fusion-L5-L4-L3");
    let s1l5l4 = fused().result.peak_hip_flexion_deg;
    eprintln!("peak hip flexion: S1-L5 {s1l5:.1}° vs L3-L2 {l3l2:.1}°; S1-L5-L4 {s1l5l4:.1}° vs L5-L4-L3 {l5l4l3:.1}°");
    assert!(s1l5 > l3l2 + 1.0);
    assert!(s1l5l4 > l5l4l3 + 1.0);
}

#[test]
fn fusing_upper_lumbar_levels_reduces_the_lordosis_change() {
    let f = solve("fusion-L4-L3-L2");
    eprintln!("ΔLL normal {:.1}°, fusion-L4-L3-L2 {:.1}° ({})", normal().result.delta_ll_deg, f.result.delta_ll_deg, f.result.status);
    assert_eq!(f.result.status, "converged");
    assert!(f.result.delta_ll_deg < normal().result.delta_ll_deg - 1.0);
}

#[test]
fn a_sacral_fusion_changes_its_lordosis_less() {
    assert!(fused().result.delta_ll_deg < normal().result.delta_ll_deg);
}

#[test]
fn stiff_spine_changes_its_lordosis_less() {
    assert!(stiff().result.delta_ll_deg < normal().result.delta_ll_deg);
}

#[test]
fn stiff_spine_tilts_the_pelvis_more_anteriorly_in_mid_motion() {
    assert!(stiff().result.mid_motion_pelvic_tilt_deg() < normal().result.mid_motion_pelvic_tilt_deg());
}

#[test]
fn stiffness_adds_peak_hip_flexion() {
    assert!(stiff().result.peak_hip_flexion_deg > normal().result.peak_hip_flexion_deg);
    let fs = solve("fused-stiff-S1-L5-L4");
    assert!(fs.result.peak_hip_flexion_deg > fused().result.peak_hip_flexion_deg);
}

#[test]
fn the_polished_cold_solve_agrees_with_a_tighter_tolerance() {
    // SitToStand::solve: a cold phase at 1e-4, polished to 5e-5. A further warm solve to 1e-5
    // moves the peak hip flexion by less than 0.2° (measured 0.005°), the objective by < 0.1 %.
    let p = normal();
    assert_eq!(p.result.status, "converged");
    assert_eq!(p.result.nlp_tolerance, Some(StsSettings::default().tolerance));
    let sc = Scenario::named("normal").unwrap();
    let tight = SitToStand::new()
        .solve_warm(&sc, &StsSettings { tolerance: 1e-5, max_iterations: 300, ..Default::default() }, p)
        .unwrap();
    assert_eq!(tight.result.status, "converged");
    let d = (tight.result.peak_hip_flexion_deg - p.result.peak_hip_flexion_deg).abs();
    eprintln!("peak hip flexion at 5e-5 {:.3}°, at 1e-5 {:.3}°", p.result.peak_hip_flexion_deg, tight.result.peak_hip_flexion_deg);
    assert!(d < 0.2, "{d}");
    assert!((tight.result.objective / p.result.objective - 1.0).abs() < 1e-3);
}

// ---------------------------------------------------------------- Eq. (12): against a measured motion

use hipspine::sts::compare::{compare, eq12, parse_measured_csv, rms, MeasuredMotion};

#[test]
fn eq12_as_printed_is_the_mean_absolute_difference() {
    // |1−1| + |2−3| + |3−1| = 0 + 1 + 2 → Eq. (12) = 3/3 = 1; RMS = √((0 + 1 + 4)/3) = √(5/3)
    assert!((eq12(&[1.0, 2.0, 3.0], &[1.0, 3.0, 1.0]).unwrap() - 1.0).abs() < 1e-15);
    assert!((rms(&[1.0, 2.0, 3.0], &[1.0, 3.0, 1.0]).unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    assert_eq!(eq12(&[], &[]).unwrap_err().field, "samples");
    assert_eq!(eq12(&[1.0], &[1.0, 2.0]).unwrap_err().field, "samples");
    assert_eq!(rms(&[f64::NAN], &[1.0]).unwrap_err().field, "samples");
}

#[test]
fn a_measured_motion_is_compared_at_the_grid_points_of_the_prediction() {
    let r = &normal().result;
    let grid = r.percent_motion.clone();
    // the prediction itself, and the hip shifted by 2°, on the prediction's own grid
    let hip_plus_2: Vec<f64> = r.hip_flexion_deg.iter().map(|v| v + 2.0).collect();
    let same = MeasuredMotion {
        percent_motion: grid.clone(),
        curves: vec![("knee".into(), r.joint_angles_deg["knee"].clone()), ("hip".into(), hip_plus_2)],
    };
    let c = compare(r, &same).unwrap();
    assert!(c[0].eq12_deg < 1e-12 && c[0].rms_deg < 1e-12, "{:?}", c[0]);
    assert!((c[1].eq12_deg - 2.0).abs() < 1e-9 && (c[1].rms_deg - 2.0).abs() < 1e-9, "{:?}", c[1]);
    assert!((c[1].predicted_range_deg - c[1].measured_range_deg).abs() < 1e-9);
    // a measured curve on its own, coarser grid is interpolated onto the prediction's: a straight
    // line from 90° at 0 % to 0° at 100 %, given at 0, 50 and 100 %
    let line = MeasuredMotion { percent_motion: vec![0.0, 50.0, 100.0], curves: vec![("hip".into(), vec![90.0, 45.0, 0.0])] };
    let c = compare(r, &line).unwrap();
    let expected: Vec<f64> = grid.iter().map(|p| 90.0 * (1.0 - p / 100.0)).collect();
    let by_hand = r.hip_flexion_deg.iter().zip(&expected).map(|(a, b)| (a - b).abs()).sum::<f64>() / grid.len() as f64;
    assert!((c[0].eq12_deg - by_hand).abs() < 1e-9, "{} vs {by_hand}", c[0].eq12_deg);
    assert!((c[0].measured_range_deg - 90.0).abs() < 1e-12);
    assert!(c[0].max_abs_deg >= c[0].rms_deg && c[0].rms_deg >= c[0].eq12_deg);
}

#[test]
fn a_measured_csv_is_read_or_refused_by_line_column_and_name() {
    let m = parse_measured_csv("# mocap, subject 2\npercent, knee, hip\n0, 95, 66\n\n50, 90, 100\n100, 0, 0\n").unwrap();
    assert_eq!(m.percent_motion, vec![0.0, 50.0, 100.0]);
    assert_eq!(m.curves[1], ("hip".to_string(), vec![66.0, 100.0, 0.0]));
    // a spreadsheet's "CSV UTF-8" starts with a byte-order mark, and may end lines with CR LF
    let bom = parse_measured_csv("\u{feff}percent,knee\r\n0,95\r\n100,0\r\n").unwrap();
    assert_eq!(bom.curves, vec![("knee".to_string(), vec![95.0, 0.0])]);
    for (text, field, words) in [
        ("", "csv", "is empty"),
        ("time,knee\n0,1\n100,2\n", "csv", "line 1: the header must be `percent`"),
        ("percent,knee\n0,95\n50,x\n100,0\n", "csv", "line 3, column 2 (`knee`): `x`"),
        ("percent,knee\n0,95\n50\n100,0\n", "csv", "line 3: expected 2 columns, got 1"),
        ("percent,knees\n0,95\n100,0\n", "knees", "unknown angle; expected one of ankle, knee"),
        ("percent,knee,knee\n0,95,95\n100,0,0\n", "knee", "given twice"),
        ("percent,knee\n0,95\n90,0\n", "percent_motion", "from 0 (sitting) to 100 (standing), got 0 to 90"),
        ("percent,knee\n0,95\n60,40\n50,30\n100,0\n", "percent_motion", "must increase strictly: sample 3 (50) follows 60"),
        ("percent,knee\n0,NaN\n100,0\n", "csv", "is not a finite number"),
        // the header's own line, after a comment
        ("# subject 2\ntime,knee\n0,1\n100,2\n", "csv", "line 2: the header must be `percent`"),
        // not degrees: 9500° is no knee angle
        ("percent,knee\n0,9500\n100,0\n", "knee", "sample 1 is 9500°: angles are in degrees, between -180 and 180"),
    ] {
        let e = parse_measured_csv(text).unwrap_err();
        assert_eq!(e.field, field, "{text:?}: {e}");
        assert!(e.message.contains(words), "{text:?}: {e}");
    }
}

#[test]
fn cli_compare_reports_eq12_per_angle() {
    let r = &normal().result;
    let mut text = String::from("percent,hip,pelvic_tilt\n");
    for i in 0..r.percent_motion.len() {
        text += &format!("{},{},{}\n", r.percent_motion[i], r.hip_flexion_deg[i] - 1.5, r.pelvic_tilt_deg[i]);
    }
    let path = std::env::temp_dir().join(format!("hipspine_measured_{}.csv", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipspine"))
        .args(["compare", "--mesh", "paper", "--measured", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let c = v["comparisons"].as_array().unwrap();
    assert_eq!(c[0]["name"], "hip");
    assert!((c[0]["eq12_deg"].as_f64().unwrap() - 1.5).abs() < 1e-6, "{}", c[0]);
    assert!(c[1]["eq12_deg"].as_f64().unwrap() < 1e-6);
    assert_eq!(v["grid_points"].as_u64(), Some(r.percent_motion.len() as u64));
    // a missing file or flag is named
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(["compare"]).output().unwrap();
    assert!(String::from_utf8(out.stderr).unwrap().contains("`--measured` is required"));
    std::fs::remove_file(&path).ok();
}

#[test]
fn cli_a_solve_that_did_not_converge_says_so_and_exits_3() {
    // a 100 cm, 250 kg patient rising in 0.8 s on 10 segments of the paper's mesh: the solver
    // spends its 300 iterations (about half a second) without converging (the converged mesh,
    // the default, converges it: docs/sit-to-stand.md, "The default mesh")
    let hard = ["--mesh", "paper", "--duration-s", "0.8", "--mass-kg", "250", "--height-cm", "100", "--grid", "10"];
    for cmd in ["simulate", "aid"] {
        let mut args = vec![cmd, "--json"];
        args.extend(hard);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(3), "{cmd}: {}", String::from_utf8_lossy(&out.stderr));
        let e = String::from_utf8(out.stderr).unwrap();
        assert!(e.contains("not converged") && e.contains("last iterate"), "{cmd}: {e}");
        // the numbers are still printed, marked by their status, and finite
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_ne!(v["status"], "converged", "{cmd}");
        assert_eq!(v["scenario_inputs"]["mass_kg"].as_f64().or(v["scenario"]["mass_kg"].as_f64()), Some(250.0), "{cmd}");
    }
    // a converged run exits 0 and records the motion's inputs beside the scenario name
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipspine"))
        .args(["aid", "--scenario", "stiff", "--stiffness", "1.5", "--height-cm", "170", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // the named spine, as named (its own stiffness restated), on another patient
    assert_eq!(v["scenario"], "stiff");
    assert_eq!(v["scenario_inputs"]["stiffness_factor"].as_f64(), Some(1.5));
    assert_eq!(v["scenario_inputs"]["height_cm"].as_f64(), Some(170.0));
}

#[test]
fn solve_direct_is_one_nlp_run_without_stall_detector_continuation_or_polish() {
    // what the mesh study of #17 measures with `--direct`: the wrapper would try the neighbouring
    // grids after a failed first attempt; solve_direct reports the one run as it ended
    let settings = StsSettings { max_iterations: 5, ..StsSettings::default() };
    let sc = Scenario { segments: 10, ..Scenario::named("normal").unwrap() };
    let sol = SitToStand::new().solve_direct(&sc, &settings, None).unwrap();
    assert_eq!(sol.result.status, SolveStatus::IterationLimit);
    assert_eq!(sol.result.iterations, 5);
    assert_eq!(sol.attempts.len(), 1, "{:?}", sol.attempts);
    assert_eq!((sol.attempts[0].kind, sol.attempts[0].segments, sol.attempts[0].tolerance), ("direct", 10, 5e-5));
    // the NLP options given replace the sit-to-stand's, with the settings' tolerance and limit
    let o = hipspine::nlp::SolverOptions { tolerance: 1.0, max_iterations: 1, ..Default::default() };
    let sol = SitToStand::new().solve_direct(&sc, &settings, Some(o)).unwrap();
    assert_eq!(sol.problem.options.nlp.tolerance, 5e-5);
    assert_eq!(sol.problem.options.nlp.max_iterations, 5);
    assert_eq!(sol.problem.options.nlp.max_soc, 4, "the solver default, not sts_nlp_options' 1");
}

/// `hipspine convergence --grids`: the grids given, in their order, each warm-started from the
/// one before (the branch followed), on the paper's mesh, 8 then 10 segments.
#[test]
fn cli_convergence_follows_the_grids_it_is_given() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipspine"))
        .args(["convergence", "--grids", "8,10", "--mesh", "paper", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.iter().map(|r| r["segments"].as_u64().unwrap()).collect::<Vec<_>>(), [8, 10]);
    let direct = hipspine::sts::mesh_convergence(
        &Scenario { segments: 8, ..Scenario::default() },
        &StsSettings::default(),
        &[8, 10],
    )
    .unwrap();
    for (r, d) in rows.iter().zip(&direct) {
        assert_eq!(r["status"], "converged");
        assert_eq!(r["iterations"].as_u64().unwrap() as usize, d.iterations);
        assert!((r["peak_hip_flexion_deg"].as_f64().unwrap() - d.peak_hip_flexion_deg).abs() < 1e-9);
    }
}

#[test]
fn cli_convergence_table10_prints_one_row_per_solve_and_refuses_unknown_methods() {
    let run = |args: &[&str]| std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().unwrap();
    let base = ["convergence", "--table10", "--scenarios", "normal", "--grids", "10", "--methods", "trapezoid", "--direct", "--max-iterations", "3"];
    // a solve that did not converge: its row says so, and so do stderr and the exit code (3)
    let out = run(&[&base[..], &["--json"]].concat());
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of the study's 1 solves"), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0]["method"], "trapezoid");
    assert_eq!(rows[0]["segments"], 10);
    assert_eq!(rows[0]["status"], "iteration-limit");
    assert_eq!(rows[0]["attempts"], "direct@10:iteration-limit/3");
    // the markdown table and the observed-order table
    let out = run(&base);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("| trapezoid | normal | 10 | iteration-limit |") && text.contains("Observed order"), "{text}");
    // the constraint-curvature Hessian through the same command (3 iterations: the option path)
    let out = run(&[&base[..], &["--json", "--hessian", "gn-constraints", "--curvature-threshold", "0"]].concat());
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v[0]["attempts"], "direct@10:iteration-limit/3");
    // a Hessian reused for two iterations reaches the solver: the whole direct solve on 10
    // segments evaluates fewer Hessians than it takes iterations, one per iteration without it
    let full = ["convergence", "--table10", "--scenarios", "normal", "--grids", "10", "--methods", "trapezoid", "--direct", "--json"];
    for k in ["1", "2"] {
        let out = run(&[&full[..], &["--hessian-reuse", k]].concat());
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let (its, resto, h) = (v[0]["iterations"].as_u64().unwrap(), v[0]["restoration_iterations"].as_u64().unwrap(), v[0]["hessian_evaluations"].as_u64().unwrap());
        assert_eq!(v[0]["status"], "converged", "k = {k}");
        if k == "1" {
            assert_eq!(h, its - resto, "k = 1: one Hessian per iteration");
        } else {
            assert!(h < its - resto, "k = 2: {h} Hessians in {its} iterations");
        }
    }
    for (bad, field) in [
        (["--methods", "euler"], "--methods"),
        (["--grids", "5"], "--grids"),
        (["--scenarios", "x"], "--scenarios"),
        (["--hessian", "bfgs"], "--hessian"),
        (["--curvature-threshold", "-1"], "--curvature-threshold"),
        (["--hessian-reuse", "0"], "--hessian-reuse"),
    ] {
        let mut a: Vec<&str> = vec!["convergence", "--table10"];
        a.extend(bad);
        let out = run(&a);
        assert_ne!(out.status.code(), Some(0));
        assert!(String::from_utf8_lossy(&out.stderr).contains(field), "{bad:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
}
