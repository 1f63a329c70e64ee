//! The activities beyond the sit-to-stand (`src/activity/`): each a predicted motion of the same
//! model and spine, with the sit-to-stand's physical checks; the union cup; the CLI.

use hipspine::activity::cup::optimise_cup_for_activities;
use hipspine::activity::table::{motions, solve_all};
use hipspine::activity::{Activity, ActivitySolution, ActivitySolver, ReachStart, TaskSettings};
use hipspine::implant::{aid_trajectory, Implant, OptimiserSettings};
use hipspine::model::anthropometry::FUSED_HALF_RANGE_DEG;
use hipspine::sts::problem::HamstringLimit;
use hipspine::sts::{forward_simulation_error, Scenario, StsSettings, SCENARIO_NAMES};
use std::collections::BTreeMap;
use std::sync::OnceLock;

const REACHING: [Activity; 2] = [Activity::SeatedReach, Activity::PickUp];
const NEW: [Activity; 4] = [Activity::StandToSit, Activity::SeatedReach, Activity::PickUp, Activity::LowChair];

/// Every activity for the normal and the stiff spine, fusion-L3-L2 and fusion-S1-L5-L4, default
/// grid.
fn solved() -> &'static BTreeMap<(Activity, String), ActivitySolution> {
    static S: OnceLock<BTreeMap<(Activity, String), ActivitySolution>> = OnceLock::new();
    S.get_or_init(|| {
        let mut jobs = Vec::new();
        for name in ["normal", "stiff", "fusion-L3-L2", "fusion-S1-L5-L4"] {
            for a in Activity::ALL {
                jobs.push((a, Scenario::named(name).unwrap()));
            }
        }
        let out = solve_all(&jobs, &StsSettings::default(), &TaskSettings::default(), 2);
        jobs.into_iter().zip(out).map(|((a, sc), r)| ((a, sc.name.clone()), r.unwrap())).collect()
    })
}

fn n_last(r: &hipspine::sts::StsResult) -> usize {
    r.time_s.len() - 1
}

fn get(a: Activity, name: &str) -> &'static ActivitySolution {
    &solved()[&(a, name.to_string())]
}

/// The cases that do not converge (docs/activities.md, "Convergence"). The pick-ups of the four
/// longer fusions did not converge on the earlier NLP (the last iterates held the hip on its 120°
/// limit); since the restoration phase and second-order corrections of #17 they do, and they
/// pass every check below like the others. The list stays so that a regression names the case.
const INFEASIBLE: [(Activity, &str); 0] = [];

/// The sit-to-stand's physical checks on one solved activity: converged, COP in the foot, the
/// seat pushing only while in contact, fused levels within their range, the optimal torques
/// reproducing the motion under forward dynamics, at rest at both ends. Every failure, named.
fn physical_check_failures(a: Activity, name: &str, s: &ActivitySolution) -> Vec<String> {
    let mut bad = Vec::new();
    let r = &s.result.result;
    let segs = s.solution.ocp.segments;
    let tag = format!("{} {name} ({segs} segments)", a.name());
    macro_rules! fail {
        ($($t:tt)*) => { bad.push(format!("{tag}: {}", format!($($t)*))) };
    }
    if !r.status.is_converged() {
        fail!("ended {}", r.status);
        return bad;
    }
    let feet = &s.solution.problem.functions.model.feet;
    if let Some((p, cop)) = r.cop_x_m.iter().enumerate().find(|(_, c)| **c < feet.heel_x_m - 1e-6 || **c > feet.toe_x_m + 1e-6) {
        fail!("COP {cop} m outside the foot at sample {p}");
    }
    for (p, f) in r.seat_force_n.iter().enumerate() {
        let on = s.result.seat_contact_percent.is_some_and(|[a, b]| r.percent_motion[p] >= a - 1e-9 && r.percent_motion[p] <= b + 1e-9);
        if *f < -1e-6 || (!on && f.abs() >= 1e-3 * 600.0) {
            fail!("seat force {f} N at sample {p} (in contact: {on})");
            break;
        }
    }
    // fused levels within their ±0.75° around the fused angle
    let f = &s.solution.problem.functions;
    for (k, &j) in f.fused_joints.iter().enumerate() {
        let c = s.solution.ocp.state[3 * 10 + k][0];
        if let Some(q) = s.solution.ocp.state[j].iter().find(|q| (*q - c).abs().to_degrees() > FUSED_HALF_RANGE_DEG + 1e-6) {
            fail!("fused level off by {:.3}°", (q - c).to_degrees());
        }
    }
    // the optimal torques reproduce the motion under forward dynamics (segment by segment),
    // RK4 with steps of at most 1 ms: the stiffest passive lumbar mode (small vertebral
    // inertias on the disc law's steep branch) makes longer steps unstable
    let h = r.time_s[n_last(r)] / segs as f64;
    let (eq, _) = forward_simulation_error(&s.solution, (h / 1e-3).ceil() as usize);
    if eq >= 0.02 {
        fail!("forward-dynamics angle error {eq} rad");
    }
    // at rest at both ends
    let n = r.time_s.len();
    if r.joint_velocities_deg_s.values().any(|v| v[0].abs() >= 1e-6 || v[n - 1].abs() >= 1e-6) {
        fail!("not at rest at both ends");
    }
    bad
}

#[test]
fn every_activity_converges_and_passes_the_physical_checks() {
    let mut bad = Vec::new();
    for ((a, name), s) in solved() {
        if INFEASIBLE.contains(&(*a, name.as_str())) {
            let r = &s.result.result;
            assert!(!r.status.is_converged(), "{a:?} {name} converges now: update docs/activities.md");
            assert!(r.peak_hip_flexion_deg > 119.0, "{a:?} {name}: the last iterate holds the hip near its limit");
            continue;
        }
        bad.extend(physical_check_failures(*a, name, s));
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn the_boundary_postures_and_the_seat_schedule_are_each_activitys_own() {
    let sts = &get(Activity::SitToStand, "normal").result.result;
    let sit_hip = sts.hip_flexion_deg[0];
    let stand_hip = *sts.hip_flexion_deg.last().unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
    // stand-to-sit: standing → sitting, the seat loaded only from contact (60 %) on
    let s = &get(Activity::StandToSit, "normal").result;
    let r = &s.result;
    assert!(close(r.hip_flexion_deg[0], stand_hip) && close(*r.hip_flexion_deg.last().unwrap(), sit_hip));
    let [on, off] = s.seat_contact_percent.unwrap();
    assert!((on - 60.0).abs() < 1e-9 && (off - 100.0).abs() < 1e-9);
    assert!(*r.seat_force_n.last().unwrap() > 100.0, "the seat carries the sitter at the end");
    let before: f64 = r.percent_motion.iter().zip(&r.seat_force_n).filter(|(p, _)| **p < 59.9).map(|(_, f)| f.abs()).fold(0.0, f64::max);
    assert!(before < 1.0, "seat force before contact {before} N");
    // seated reach: sitting → sitting, seat loaded throughout, the hands reach the floor
    let s = &get(Activity::SeatedReach, "normal").result;
    let r = &s.result;
    assert!(close(r.hip_flexion_deg[0], sit_hip) && close(*r.hip_flexion_deg.last().unwrap(), sit_hip));
    assert!(r.seat_force_n.iter().all(|f| *f > 50.0), "the seat stays loaded");
    // pick-up: standing → standing, no seat
    let s = &get(Activity::PickUp, "normal").result;
    let r = &s.result;
    assert!(close(r.hip_flexion_deg[0], stand_hip) && close(*r.hip_flexion_deg.last().unwrap(), stand_hip));
    assert!(s.seat_contact_percent.is_none() && r.seat_force_n.iter().all(|f| f.abs() < 1e-3));
    // the low chair: a deeper seat than the sit-to-stand's
    let r = &get(Activity::LowChair, "normal").result.result;
    assert!((r.joint_angles_deg["knee"][0] - 110.0).abs() < 1e-6);
    assert!(r.hip_flexion_deg[0] > sit_hip);
}

#[test]
fn the_hands_reach_their_target_over_the_window() {
    for a in REACHING {
        for name in ["normal", "stiff", "fusion-L3-L2", "fusion-S1-L5-L4"] {
            if INFEASIBLE.contains(&(a, name)) {
                continue;
            }
            let s = &get(a, name).result;
            let m = s.reach_margin_m.expect("a reaching activity reports its margin");
            assert!(m <= 1e-4, "{a:?} {name}: the hands stay {m} m short of the required reach");
            let short = s.reach_shortfall_m.unwrap();
            // the normal spine's arm reaches the floor; the sacral fusion's cannot, seated
            if name == "normal" {
                assert_eq!(short, 0.0);
            }
            if a == Activity::SeatedReach && name == "fusion-S1-L5-L4" {
                assert!(short > 0.05, "{short}");
            }
            let [w0, w1] = s.reach_window_percent.unwrap();
            assert!((w0 - 45.0).abs() < 1e-9 && (w1 - 55.0).abs() < 1e-9);
        }
    }
    assert!(get(Activity::SitToStand, "normal").result.reach_margin_m.is_none());
}

/// The paper's finding for the sit-to-stand, on the activities that rise from or sink to a seat.
/// (The seated reach and the pick-up do not show it: docs/activities.md, "Plausibility".)
#[test]
fn a_stiff_or_fused_spine_flexes_the_hip_more_when_sitting_down_and_rising_from_a_low_chair() {
    for a in [Activity::SitToStand, Activity::StandToSit, Activity::LowChair] {
        let normal = get(a, "normal").result.result.peak_hip_flexion_deg;
        for name in ["stiff", "fusion-S1-L5-L4"] {
            let other = get(a, name).result.result.peak_hip_flexion_deg;
            assert!(other > normal, "{a:?}: {name} {other:.2}° vs normal {normal:.2}°");
        }
    }
}

/// The seated reach: a fused spine, which cannot reach the floor, leans as far as its bounds
/// allow and flexes the hip more than the normal spine (which reaches the floor at 115.8°), to
/// within 1° of its range (`REACH_HIP_MARGIN_DEG`). The stiff spine flexes it as much as the normal
/// one, not more: both reach the floor with every spinal level at the end of its flexion range
/// (the model's stiffness does not narrow a range), so the geometry, not the stiffness, sets the
/// hip (docs/activities.md, "Plausibility").
#[test]
fn in_the_seated_reach_a_fused_spine_flexes_the_hip_more_and_a_stiff_one_as_much() {
    let a = Activity::SeatedReach;
    let normal = get(a, "normal").result.result.peak_hip_flexion_deg;
    for name in ["fusion-L3-L2", "fusion-S1-L5-L4"] {
        let s = &get(a, name).result;
        let other = s.result.peak_hip_flexion_deg;
        assert!(other > normal + 1.0, "{name} {other:.2}° vs normal {normal:.2}°");
        assert!(other >= 119.0 - 0.05, "{name}: {other:.2}°, leans as far as it can");
        assert!(s.reach_shortfall_m.unwrap() > 0.0);
    }
    let stiff = get(a, "stiff").result.result.peak_hip_flexion_deg;
    assert!((stiff - normal).abs() < 0.2, "stiff {stiff:.2}° vs normal {normal:.2}°");
    let range = hipspine::model::anthropometry::JOINT_RANGE_DEG;
    let names = hipspine::model::JOINT_NAMES;
    for name in ["normal", "stiff"] {
        let r = &get(a, name).result.result;
        let k = r.hip_flexion_deg.iter().enumerate().max_by(|x, y| x.1.total_cmp(y.1)).unwrap().0;
        for j in 3..10 {
            let q = r.joint_angles_deg[names[j]][k];
            assert!(q > range[j].1 - 0.1, "{name}: {} at {q:.2}° of {:.2}°", names[j], range[j].1);
        }
    }
}

/// The sensitivity of docs/activities.md, "A stiff spine with smaller ranges": with the lumbar
/// ranges shrunk with the stiffness factor (`StsSettings::stiffness_scaled_ranges`), the stiff
/// spine flexes the hip more than the normal one in the seated reach and the pick-up, where with
/// the in-vivo ranges (the test above) it flexes it as much; every lumbar level stays inside its
/// shrunk range; the normal spine (factor 1) is solved as without the setting, to the bit.
#[test]
fn with_ranges_that_shrink_with_the_stiffness_a_stiff_spine_flexes_the_hip_more_in_the_reaches() {
    use hipspine::spine::LumbarLevel;
    let scaled = StsSettings { stiffness_scaled_ranges: true, ..StsSettings::default() };
    let task = TaskSettings::default();
    let range = hipspine::model::anthropometry::JOINT_RANGE_DEG;
    let names = hipspine::model::JOINT_NAMES;
    for a in [Activity::SeatedReach, Activity::PickUp] {
        let normal = &get(a, "normal").result.result;
        let again = ActivitySolver::new(a, &task).unwrap().solve(&Scenario::named("normal").unwrap(), &scaled).unwrap();
        assert_eq!(again.result.result.objective.to_bits(), normal.objective.to_bits(), "{a:?}: the normal spine's ranges are unchanged");
        let in_vivo = get(a, "stiff").result.result.peak_hip_flexion_deg;
        let stiff_scenario = Scenario::named("stiff").unwrap();
        let s = ActivitySolver::new(a, &task).unwrap().solve(&stiff_scenario, &scaled).unwrap();
        let r = &s.result.result;
        assert!(r.status.is_converged(), "{a:?}: {}", r.status);
        let (peak, before) = (r.peak_hip_flexion_deg, normal.peak_hip_flexion_deg);
        assert!(peak > before + 0.5 && peak > in_vivo + 0.5, "{a:?}: stiff {peak:.2}° with shrunk ranges, {in_vivo:.2}° with in-vivo ones, normal {before:.2}°");
        let shrunk = hipspine::model::lumbar_ranges_under_reference_moment(stiff_scenario.stiffness_factor);
        for (k, level) in LumbarLevel::ALL.iter().enumerate() {
            let j = hipspine::model::FIRST_LUMBAR_JOINT + k;
            let (lo, hi) = (shrunk[k].0.to_degrees(), shrunk[k].1.to_degrees());
            assert!(hi < range[j].1 - 0.5, "{level:?}: {hi:.2}° shrunk from {:.2}°", range[j].1);
            for &q in &r.joint_angles_deg[names[j]] {
                assert!(q >= lo - 1e-6 && q <= hi + 1e-6, "{a:?} {level:?}: {q:.3}° outside {lo:.2}…{hi:.2}°");
            }
        }
    }
}

/// The reaching activities' cold solve tries every start and keeps the cheapest converged one:
/// its objective is no more than any single start's (each solved again on its own), it
/// converged, and it lists each start's outcome. Fusion S1-L5-L4's seated reach is a case where
/// the starts end on different optima (docs/activities.md, "Several starts").
#[test]
fn a_reaching_activitys_cold_solve_keeps_the_cheapest_of_its_starts() {
    for (a, name) in [(Activity::SeatedReach, "fusion-S1-L5-L4"), (Activity::PickUp, "normal")] {
        let multi = &get(a, name).result;
        let best = multi.result.objective;
        assert!(multi.result.status.is_converged(), "{a:?} {name}");
        assert_eq!(multi.starts.len(), ReachStart::ALL.len());
        assert_eq!(multi.starts.iter().filter(|s| s.chosen).count(), 1);
        let chosen = multi.starts.iter().find(|s| s.chosen).unwrap();
        assert_eq!(chosen.objective, best);
        assert_eq!(multi.result.iterations, multi.starts.iter().map(|s| s.iterations).sum::<usize>());
        let mut solver = ActivitySolver::new(a, &TaskSettings::default()).unwrap();
        for start in ReachStart::ALL {
            let single = solver.solve_from(start, &Scenario::named(name).unwrap(), &StsSettings::default()).unwrap();
            let o = single.result.result.objective;
            assert!(single.result.starts.is_empty());
            assert!(!single.result.result.status.is_converged() || best <= o * (1.0 + 1e-6), "{a:?} {name}: {start:?} alone {o} < multi-start {best}");
            // the listed outcome is that start's solve
            let listed = multi.starts.iter().find(|s| s.start == start).unwrap();
            assert!((listed.objective - o).abs() <= 1e-6 * o, "{a:?} {name} {start:?}: listed {} vs {o}", listed.objective);
        }
    }
    // the other activities have one start
    assert!(get(Activity::SitToStand, "normal").result.starts.is_empty());
}

/// Largest `q_hip − line(q_knee)` over the motion (deg; ≤ 0 when the hamstrings allow every
/// posture): the pick-up's hamstring row (`HamstringLimit`) in degrees.
fn hamstring_excess_deg(r: &hipspine::sts::StsResult) -> f64 {
    let h = HamstringLimit::gajdosik_1993();
    let (hip, knee) = (&r.joint_angles_deg["hip"], &r.joint_angles_deg["knee"]);
    hip.iter().zip(knee).map(|(q, k)| q - h.slope * k - h.hip_at_straight_knee_rad.to_degrees()).fold(f64::NEG_INFINITY, f64::max)
}

/// The hamstrings keep the pick-up off the straight-knee stoop (the hip at 120°, the pelvis
/// tilted 99° forward) that the model found without them, on 20 and 40 segments: converged,
/// every posture within the hamstring limit, the pelvis within the cup analysis's ±90°; and the
/// union cup of sit-to-stand and pick-up on 20 segments, refused before, is planned
/// (docs/activities.md, "Hamstrings").
#[test]
fn the_hamstrings_keep_the_pick_up_off_the_straight_knee_stoop_on_20_and_40_segments() {
    for segments in [20, 40] {
        let jobs: Vec<(Activity, Scenario)> =
            [Activity::SitToStand, Activity::PickUp].iter().map(|&a| (a, Scenario { segments, ..Scenario::default() })).collect();
        let sols: Vec<ActivitySolution> = solve_all(&jobs, &StsSettings::default(), &TaskSettings::default(), 2).into_iter().map(|r| r.unwrap()).collect();
        let r = &sols[1].result.result;
        assert!(r.status.is_converged(), "{segments}: {}", r.status);
        let excess = hamstring_excess_deg(r);
        let tilt = r.pelvic_tilt_deg.iter().cloned().fold(f64::INFINITY, f64::min);
        println!("{segments} segments: peak hip {:.2}°, most forward pelvic tilt {tilt:.1}°, hamstring excess {excess:.4}°", r.peak_hip_flexion_deg);
        assert!(excess < 0.01, "{segments}: the hip passes the hamstring limit by {excess}°");
        assert!(tilt > -90.0, "{segments}: pelvic tilt {tilt}°");
        r.hip_motion().unwrap();
        let ms = motions(&sols).unwrap();
        let u = optimise_cup_for_activities(&Implant::default(), &ms, &OptimiserSettings::default()).unwrap();
        assert!(u.recommendation.min_aid_rad > 0.0);
    }
}

/// `ReachStart::WideWindow` (a continuation from a twice-longer reach window) is not among the
/// cold solve's starts: without the hamstrings it found a cheaper straight-knee stoop the cup
/// analysis refuses; with them it ends where the kept starts end (the normal spine: the same
/// objective within 0.1 %, the same peak within 0.1°, a pelvis within ±90°), so it would cost
/// two more solves for nothing (docs/activities.md, "Several starts"; measured for the eight
/// spines by `examples/reach_starts.rs`).
#[test]
fn the_wide_window_start_ends_on_the_kept_pick_up_now_that_the_hamstrings_limit_the_stoop() {
    let kept = &get(Activity::PickUp, "normal").result.result;
    let mut solver = ActivitySolver::new(Activity::PickUp, &TaskSettings::default()).unwrap();
    let wide = solver.solve_from(ReachStart::WideWindow, &Scenario::default(), &StsSettings::default()).unwrap();
    let r = &wide.result.result;
    assert!(r.status.is_converged());
    assert!((r.objective - kept.objective).abs() < 1e-3 * kept.objective, "wide {} vs kept {}", r.objective, kept.objective);
    assert!((r.peak_hip_flexion_deg - kept.peak_hip_flexion_deg).abs() < 0.1);
    assert!(r.hip_motion().is_ok() && kept.hip_motion().is_ok());
    assert!(hamstring_excess_deg(r) < 0.01);
}

/// The other activities keep the knee flexed wherever the hip flexes far, so the hamstring limit
/// would not bind in them: on the four spines of [`solved`], every posture of the sit-to-stand,
/// stand-to-sit, seated reach and low chair is more than 10° inside it. They are solved without
/// the row (`build_activity_problem`: only the pick-up has it), so their problems are unchanged.
#[test]
fn the_hamstring_limit_is_slack_by_more_than_10_degrees_in_the_other_activities() {
    for name in ["normal", "stiff", "fusion-L3-L2", "fusion-S1-L5-L4"] {
        for a in [Activity::SitToStand, Activity::StandToSit, Activity::SeatedReach, Activity::LowChair] {
            let e = hamstring_excess_deg(&get(a, name).result.result);
            println!("{name} {}: hamstring excess {e:.1}°", a.name());
            assert!(e < -10.0, "{name} {a:?}: {e}°");
        }
    }
}

#[test]
fn the_union_cup_on_predicted_motions_is_never_worse_than_a_single_activity_plan() {
    let implant = Implant::default();
    let s = OptimiserSettings::default();
    for name in ["normal", "fusion-L3-L2"] {
        let sols: Vec<ActivitySolution> = Activity::ALL.iter().map(|a| get(*a, name).clone()).collect();
        let ms = motions(&sols).unwrap();
        let u = optimise_cup_for_activities(&implant, &ms, &s).unwrap();
        let union_min = u.recommendation.min_aid_rad.to_degrees();
        for p in &u.per_activity {
            assert!(union_min >= p.min_aid_on_union_deg - 1e-6, "{name}: {p:?} beats the union ({union_min})");
        }
        // the binding activity is the one whose own minimum at the union's cup is the union's
        let own = ms.iter().find(|m| m.activity == u.binding.activity).unwrap();
        let t = aid_trajectory(&implant, &u.recommendation.cup, &own.motion).unwrap();
        assert!((t.minimum.aid_rad.to_degrees() - union_min).abs() < 1e-9);
    }
}

#[test]
fn warm_start_of_an_activity_after_a_stiffness_change_needs_fewer_iterations() {
    for a in [Activity::StandToSit, Activity::SeatedReach] {
        let prev = get(a, "normal");
        let mut solver = ActivitySolver::new(a, &TaskSettings::default()).unwrap();
        let moved = Scenario { stiffness_factor: 1.1, name: "custom".into(), ..Scenario::default() };
        let warm = solver.solve_warm(&moved, &StsSettings::default(), prev).unwrap();
        assert_eq!(warm.result.result.status, "converged");
        assert!(warm.result.starts.is_empty(), "a warm solve starts from the previous motion only");
        assert!(warm.result.result.iterations < prev.result.result.iterations, "{a:?}: warm {} vs cold {}", warm.result.result.iterations, prev.result.result.iterations);
    }
}

/// The warm re-solve that crawled: the fused-stiff S1–L5–L4 pick-up on the converged mesh after a
/// stiffness step of +0.3 ended at the iteration limit of 500 before the filter reset (its first
/// step raised the barrier function while it cut the violation, and the filter entry it left
/// forbade every later step that raised the violation again; docs/solver.md, "The filter reset").
/// With the reset it converges in a few dozen iterations, the reset having fired, to the
/// motion a cold solve of the stiffer spine finds.
#[test]
fn a_warm_pick_up_that_crawled_to_the_iteration_limit_converges_with_the_filter_reset() {
    let settings = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
    let spine = Scenario::named("fused-stiff-S1-L5-L4").unwrap();
    let moved = Scenario { stiffness_factor: spine.stiffness_factor + 0.3, ..spine.clone() };
    let mut solver = ActivitySolver::new(Activity::PickUp, &TaskSettings::default()).unwrap();
    let cold = solver.solve(&spine, &settings).unwrap();
    let warm = solver.solve_warm(&moved, &settings, &cold).unwrap();
    let r = &warm.result.result;
    let resets = warm.solution.filter_resets();
    eprintln!("warm: {} after {} iterations, {resets} filter resets, {:.4}°, objective {:.8}", r.status, r.iterations, r.peak_hip_flexion_deg, r.objective);
    assert!(r.status.is_converged(), "{}", r.status);
    assert!(r.iterations <= 50, "{} iterations", r.iterations);
    assert!(resets >= 1);
    let mut fresh = ActivitySolver::new(Activity::PickUp, &TaskSettings::default()).unwrap();
    let reference = fresh.solve(&moved, &settings).unwrap().result.result;
    eprintln!("cold: {} after {} iterations, {:.4}°, objective {:.8}", reference.status, reference.iterations, reference.peak_hip_flexion_deg, reference.objective);
    assert!((r.objective - reference.objective).abs() < 1e-6 * reference.objective, "{} vs {}", r.objective, reference.objective);
    assert!((r.peak_hip_flexion_deg - reference.peak_hip_flexion_deg).abs() < 0.01);
}

/// Every new activity for the eight spines on `segments`: every one converges and passes the
/// sit-to-stand's physical checks ([`physical_check_failures`]) but the documented
/// [`INFEASIBLE`] cases, which say so. Prints one line per case (peak hip flexion, iterations).
fn eight_spines_on(segments: usize) {
    eight_spines_with(segments, &StsSettings::default());
}

/// [`eight_spines_on`] with `settings` (its transcription); the solutions, keyed by activity and
/// spine.
fn eight_spines_with(segments: usize, settings: &StsSettings) -> BTreeMap<(Activity, String), ActivitySolution> {
    let mut jobs = Vec::new();
    for name in SCENARIO_NAMES {
        for a in NEW {
            jobs.push((a, Scenario { segments, ..Scenario::named(name).unwrap() }));
        }
    }
    let out = solve_all(&jobs, settings, &TaskSettings::default(), 2);
    let mut wrong = Vec::new();
    let mut solved = BTreeMap::new();
    let mesh = settings.transcription.name();
    for ((a, sc), r) in jobs.iter().zip(out) {
        let r = r.unwrap();
        let res = &r.result.result;
        eprintln!("{segments:3} segments {mesh:9} {:<22} {:<13} {:<10} {:6.2}° ({} it.)", sc.name, a.name(), res.status, res.peak_hip_flexion_deg, res.iterations);
        if INFEASIBLE.contains(&(*a, sc.name.as_str())) {
            if res.status.is_converged() {
                wrong.push(format!("{} {} on {segments} segments converges now", a.name(), sc.name));
            }
            continue;
        }
        wrong.extend(physical_check_failures(*a, &sc.name, &r));
        solved.insert((*a, sc.name.clone()), r);
    }
    assert!(wrong.is_empty(), "unexpected: {wrong:#?}");
    solved
}

/// The planner's default mesh (`Transcription::Converged`, which every activity takes since the
/// union compares motions of one mesh): every new activity converges for the eight spines and
/// passes the physical checks; the lowering keeps the paper's finding (every stiff or fused spine
/// flexes the hip more than the normal one); from the low chair every spine reaches the hip's
/// range; each motion's peak lies at or above
/// the paper's transcription's, as the sit-to-stand's does (docs/activities.md, "On the converged
/// transcription").
#[test]
fn on_the_converged_mesh_every_activity_converges_for_the_eight_spines() {
    let settings = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
    let conv = eight_spines_with(hipspine::sts::scenario::DEFAULT_SEGMENTS, &settings);
    let peak = |a: Activity, name: &str| conv[&(a, name.to_string())].result.result.peak_hip_flexion_deg;
    for name in &SCENARIO_NAMES[1..] {
        let a = Activity::StandToSit;
        assert!(peak(a, name) > peak(a, "normal"), "{a:?}: {name} {:.2}° vs normal {:.2}°", peak(a, name), peak(a, "normal"));
    }
    // from the low chair every spine, the normal one too, rises with the hip at the end of its
    // range (paper's transcription: the normal spine 115.1°), so there the finding cannot show
    let hip = hipspine::model::JOINT_NAMES.iter().position(|n| *n == "hip").unwrap();
    let hip_max = hipspine::model::anthropometry::JOINT_RANGE_DEG[hip].1;
    for name in SCENARIO_NAMES {
        assert!(peak(Activity::LowChair, name) > hip_max - 0.05, "low chair, {name}: {:.2}° of {hip_max}°", peak(Activity::LowChair, name));
    }
    // the summary says when a peak is the model's hip limit, and only then
    for ((a, name), sol) in &conv {
        let text = hipspine::activity::view::describe(&sol.result);
        let at = sol.result.result.peak_hip_flexion_deg >= hip_max - hipspine::activity::view::AT_HIP_LIMIT_DEG;
        assert_eq!(text.contains("hip range limit"), at, "{a:?} {name}: {text}");
    }
    assert!(hipspine::activity::view::describe(&conv[&(Activity::LowChair, "normal".to_string())].result).contains("at the model's hip range limit (120°)"));
    for a in NEW {
        for name in ["normal", "stiff", "fusion-L3-L2", "fusion-S1-L5-L4"] {
            let paper = get(a, name).result.result.peak_hip_flexion_deg;
            // at the hip's 120° bound both meshes agree
            assert!(peak(a, name) > paper - 0.01, "{a:?} {name}: converged {:.2}° vs paper {paper:.2}°", peak(a, name));
        }
    }
}

/// The converged mesh on the twice-finer grid (50 segments): every new activity converges for the
/// eight spines and passes the physical checks.
#[test]
fn on_the_converged_mesh_every_activity_converges_for_the_eight_spines_on_a_twice_finer_grid() {
    let settings = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
    eight_spines_with(2 * hipspine::sts::scenario::DEFAULT_SEGMENTS, &settings);
}

#[test]
fn every_activity_converges_for_the_eight_spines_on_the_default_grid() {
    eight_spines_on(hipspine::sts::scenario::DEFAULT_SEGMENTS);
}

/// The twice-finer grid (50 segments): the same checks. In the ordinary run since 2026-12-17
/// (32 cold solves on 50 segments, the seated reach and the pick-up from two starts each: 253 s
/// on the shared 2-core machine at load average about 8; docs/activities.md, "The twice-finer grid").
#[test]
fn every_activity_converges_for_the_eight_spines_on_a_twice_finer_grid() {
    eight_spines_on(2 * hipspine::sts::scenario::DEFAULT_SEGMENTS);
}

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn cli_simulate_an_activity_reports_it_in_the_json() {
    let (code, out, err) = cli(&["simulate", "--activity", "pick-up", "--scenario", "fusion-L3-L2", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["activity"], "pick-up");
    assert_eq!(v["scenario"]["name"], "fusion-L3-L2");
    assert_eq!(v["status"], "converged");
    assert!(v["hip_flexion_deg"].as_array().unwrap().len() > 10);
    // the example (it did not converge on the earlier NLP; docs/activities.md)
    let (code, out, err) = cli(&["simulate", "--activity", "pick-up", "--scenario", "fusion-S1-L5-L4", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["activity"], "pick-up");
    assert_eq!(v["status"], "converged");
    let (code, _, err) = cli(&["simulate", "--activity", "jump"]);
    assert_eq!(code, 2);
    assert!(err.contains("--activity") && err.contains("seated-reach"), "{err}");
}

#[test]
fn cli_optimize_cup_for_activities_names_the_binding_one_and_each_alone() {
    let (code, out, err) = cli(&["optimize-cup", "--activities", "sit-to-stand,seated-reach,pick-up", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = ["sit-to-stand", "seated-reach", "pick-up"].to_vec();
    assert!(names.contains(&v["binding_activity"].as_str().unwrap()));
    let per = v["per_activity"].as_array().unwrap();
    assert_eq!(per.len(), 3);
    for (p, n) in per.iter().zip(&names) {
        assert_eq!(p["activity"], *n);
        for key in ["recommended_anteversion_deg", "min_aid_deg", "peak_hip_flexion_deg"] {
            assert!(p[key].is_f64(), "{key}");
        }
        assert_eq!(p["status"], "converged");
        // the union is never worse than this activity's own plan on all three
        assert!(v["min_aid_deg"].as_f64().unwrap() >= p["min_aid_on_union_deg"].as_f64().unwrap() - 1e-6);
    }
    for key in ["recommended_anteversion_deg", "recommended_inclination_deg", "min_aid_deg", "category", "two_angle_anteversion_deg"] {
        assert!(!v[key].is_null(), "{key}");
    }
    let (code, _, err) = cli(&["optimize-cup", "--activities", "sit-to-stand,sit-to-stand"]);
    assert_eq!(code, 2);
    assert!(err.contains("--activities") && err.contains("twice"), "{err}");
}

#[test]
fn an_activity_card_says_when_its_motion_is_strained() {
    // Patient p0023 of `python3 scripts/generate_patients.py 1000 14`: its stand-to-sit needs
    // the knee's full strength, as its sit-to-stand does (docs/sit-to-stand.md, "Strained
    // motions"); the default patient's stand-to-sit needs about a third.
    use hipspine::activity::view::ActivitySession;
    use hipspine::planner::PlanRequest;
    use hipspine::radiograph::Radiographs;
    let clock = || 0.0;
    let mut p0023 = PlanRequest::default();
    p0023.radiographs = Radiographs { pi_deg: Some(39.5), pt_standing_deg: Some(21.6), ss_standing_deg: Some(18.0), ll_standing_deg: Some(42.4), pt_sitting_deg: Some(55.5), ss_sitting_deg: Some(-15.9), ll_sitting_deg: Some(14.6), ..Default::default() };
    let strained = ActivitySession::new(Activity::StandToSit).plan(&p0023, &clock).unwrap();
    assert!(strained.converged, "{}", strained.status);
    let text = strained.strained_text.expect("a strained stand-to-sit says so");
    assert!(text.starts_with("Strained motion (peak torque as a share of the joint's strength in the model: knee"), "{text}");
    let plain = ActivitySession::new(Activity::StandToSit).plan(&PlanRequest::default(), &clock).unwrap();
    assert!(plain.converged && plain.strained_text.is_none(), "{:?}", plain.strained_text);
}
