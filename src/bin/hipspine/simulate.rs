//! `hipspine simulate` and `hipspine convergence`: the predictive sit-to-stand from the command
//! line (summary, JSON, CSV) and its mesh-convergence table.

use crate::activity_args::{activity_from_args, task_from_args};
use crate::args::Args;
use crate::scenario_args::{scenario_from_args, settings_from_args};
use hipspine::planner::schema::InputSchema;
use hipspine::activity::view::describe;
use hipspine::activity::{ActivityResult, ActivitySolver};
use hipspine::model::JOINT_NAMES;
use hipspine::sts::compare::{compare, parse_measured_csv};
use hipspine::radiograph::RadiographFit;
use hipspine::sts::{Scenario, SitToStand, StsResult, StsSettings};
use std::time::Instant;

/// `hipspine simulate [--activity NAME] [--scenario NAME] [--json | --csv] [custom options]`.
pub fn run_simulate(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json", "csv"])?;
    let activity = activity_from_args(&args)?;
    let task = task_from_args(&args, &InputSchema::current())?;
    let (scenario, settings, fit) = fitted_from_args(&args, &InputSchema::current())?;
    let (json, csv) = (args.flag("json"), args.flag("csv"));
    args.finish()?;
    if json && csv {
        return Err("choose one of --json and --csv".into());
    }
    let t = Instant::now();
    let mut solver = ActivitySolver::new(activity, &task).map_err(|e| e.to_string())?;
    let sol = solver.solve(&scenario, &settings).map_err(|e| e.to_string())?;
    let mut a = sol.result;
    a.result.solve_ms = t.elapsed().as_secs_f64() * 1e3;
    if !a.result.status.is_converged() {
        crate::not_converged(&format!("the {} solve", activity.name()), a.result.status);
    }
    if json {
        // today's JSON with the activity's fields, then the spinopelvic fields appended
        let text = serde_json::to_string(&a).map_err(|e| e.to_string())?;
        let params = crate::cup::parameters_of(&a.result, &fit, settings.sitting_knee_deg)?;
        let mut extra = crate::cup::parameters_json(&params);
        extra.insert("mesh".into(), serde_json::json!(a.result.transcription));
        extra.extend(crate::cup::strain_json(&a.result));
        match &fit {
            Some(f) => extra.extend(crate::radiograph_args::fit_json(f, None)),
            None => {
                let g = hipspine::radiograph::hip_spine_group(&params, None, None);
                extra.insert("fitted_stiffness_factor".into(), serde_json::Value::Null);
                extra.insert("hip_spine_group".into(), serde_json::json!(g.group));
                extra.insert("radiographs".into(), serde_json::json!({}));
            }
        }
        let tail = serde_json::to_string(&serde_json::Value::Object(extra)).map_err(|e| e.to_string())?;
        println!("{},{}", text.strip_suffix('}').expect("an object"), tail.strip_prefix('{').expect("an object"));
    } else if csv {
        print!("{}", to_csv(&a.result));
    } else {
        print!("{}", summary(&a));
        if let (Some(w), Some(m)) = (a.reach_window_percent, a.reach_margin_m) {
            println!("hands within reach of the target over {:.0}–{:.0} % (largest shoulder distance − arm length {:+.3} m)", w[0], w[1], m);
        }
    }
    Ok(())
}

/// The scenario and settings of the command line, fitted to its radiographs when any are given.
pub fn fitted_from_args(args: &Args, schema: &InputSchema) -> Result<(Scenario, StsSettings, Option<RadiographFit>), String> {
    let scenario = scenario_from_args(args, schema)?;
    let settings = settings_from_args(args, schema)?;
    Ok(match crate::radiograph_args::fit_from_args(args, &scenario, &settings)? {
        Some(f) => (f.scenario.clone(), f.settings.clone(), Some(f)),
        None => (scenario, settings, None),
    })
}

fn summary(a: &ActivityResult) -> String {
    let r = &a.result;
    let mut s = String::new();
    s += &format!("{}: ", a.activity.name());
    // the scenario's line names the motion itself: here the activity's name above does
    s += crate::scenario_args::motion_line(&r.scenario).trim_start_matches("sit-to-stand ");
    s += "\n";
    s += &format!(
        "status {} (NLP tolerance {}) after {} iterations in {:.0} ms; objective {:.4} (torques {:.4}, jerk {:.4})\n",
        r.status, crate::cup::tolerance_text(r.nlp_tolerance), r.iterations, r.solve_ms, r.objective, r.torque_cost, r.jerk_cost
    );
    let n = r.time_s.len();
    s += &format!(
        "pelvic tilt {:.1}° → {:.1}° (mid-motion 30–50 %: {:.1}°), lumbar lordosis {:.1}° → {:.1}°\n",
        r.pelvic_tilt_deg[0],
        r.pelvic_tilt_deg[n - 1],
        r.mid_motion_pelvic_tilt_deg(),
        r.lumbar_lordosis_deg[0],
        r.lumbar_lordosis_deg[n - 1]
    );
    // the activity's own wording: a rise names its seat-off, a lowering its seat contact, a
    // reach where the hands went (hipspine::activity::view::describe)
    if a.activity.changes_posture() {
        s += &format!("ΔSS {:.1}°, ΔLL {:.1}° (standing − sitting); {}\n", r.delta_ss_deg, r.delta_ll_deg, describe(a));
    } else {
        s += &format!("{}\n", describe(a));
    }
    if let Some(t) = hipspine::planner::answer::strained_sentence(&r.strained_joints()) {
        s += &format!("{t}\n");
    }
    if !r.fused_angles_deg.is_empty() {
        let a: Vec<String> = r.fused_angles_deg.iter().map(|v| format!("{v:.1}°")).collect();
        s += &format!("fused angles (caudal to cranial): {}\n", a.join(", "));
    }
    s += "\n   %    PT     LL    hip  ankle   knee  seat N  COP m\n";
    let step = (n / 10).max(1);
    for p in (0..n).step_by(step).chain(std::iter::once(n - 1)) {
        s += &format!(
            "{:4.0} {:5.1} {:6.1} {:6.1} {:6.1} {:6.1} {:7.0} {:6.3}\n",
            r.percent_motion[p],
            r.pelvic_tilt_deg[p],
            r.lumbar_lordosis_deg[p],
            r.hip_flexion_deg[p],
            r.joint_angles_deg["ankle"][p],
            r.joint_angles_deg["knee"][p],
            r.seat_force_n[p],
            r.cop_x_m[p]
        );
    }
    s
}

fn to_csv(r: &StsResult) -> String {
    let mut head = vec![
        "time_s".to_string(),
        "percent_motion".into(),
        "pelvic_tilt_deg".into(),
        "lumbar_lordosis_deg".into(),
        "hip_flexion_deg".into(),
        "seat_force_n".into(),
        "cop_x_m".into(),
    ];
    for j in JOINT_NAMES {
        head.push(format!("{j}_angle_deg"));
    }
    for j in JOINT_NAMES {
        head.push(format!("{j}_torque_nm"));
    }
    let mut s = head.join(",") + "\n";
    for p in 0..r.time_s.len() {
        let mut row = vec![
            r.time_s[p],
            r.percent_motion[p],
            r.pelvic_tilt_deg[p],
            r.lumbar_lordosis_deg[p],
            r.hip_flexion_deg[p],
            r.seat_force_n[p],
            r.cop_x_m[p],
        ];
        row.extend(JOINT_NAMES.iter().map(|j| r.joint_angles_deg[*j][p]));
        row.extend(JOINT_NAMES.iter().map(|j| r.joint_torques_nm[*j][p]));
        let cells: Vec<String> = row.iter().map(|v| format!("{v:.6}")).collect();
        s += &(cells.join(",") + "\n");
    }
    s
}

/// The grids of `hipspine convergence` (segments), each warm-started from the one before.
const CONVERGENCE_GRIDS: [usize; 8] = [10, 15, 20, 25, 30, 40, 50, 60];

/// `hipspine convergence [--activity NAME] [--scenario NAME] [--grids LIST] [custom options] [--json]`.
pub fn run_convergence(raw: &[String]) -> Result<(), String> {
    if raw.iter().any(|a| a == "--table10") {
        return crate::mesh_study::run(raw);
    }
    let args = Args::parse(raw, &["json"])?;
    if args.string("grid").is_some() {
        return Err("`--grid` is not an option of convergence: it solves on 10, 15, 20, 25, 30, 40, 50 and 60 segments, or on `--grids LIST`".into());
    }
    let grids = crate::mesh_study::grids_from_args(&args, &CONVERGENCE_GRIDS)?;
    let activity = activity_from_args(&args)?;
    let task = task_from_args(&args, &InputSchema::current())?;
    let (scenario, settings, _fit) = fitted_from_args(&args, &InputSchema::current())?;
    let json = args.flag("json");
    args.finish()?;
    let t = Instant::now();
    let mut solver = ActivitySolver::new(activity, &task).map_err(|e| e.to_string())?;
    let rows = solver.mesh_convergence(&scenario, &settings, &grids).map_err(|e| e.to_string())?;
    for r in rows.iter().filter(|r| !r.status.is_converged()) {
        crate::not_converged(&format!("the {}-segment solve", r.segments), r.status);
    }
    if json {
        println!("{}", serde_json::to_string(&rows).map_err(|e| e.to_string())?);
        return Ok(());
    }
    println!(
        "mesh convergence of {} `{}` (each grid warm-started from the previous one; {:.1} s)",
        activity.name(),
        scenario.name,
        t.elapsed().as_secs_f64()
    );
    println!("segments  status           iterations  peak hip flexion °  pelvic-tilt range °  objective");
    let last = rows.last().cloned();
    for r in &rows {
        println!(
            "{:8}  {:15}  {:10}  {:18.2}  {:19.2}  {:9.5}",
            r.segments, r.status, r.iterations, r.peak_hip_flexion_deg, r.pelvic_tilt_range_deg, r.objective
        );
    }
    if let Some(l) = last.as_ref().filter(|l| !l.status.is_converged()) {
        println!("no changes against the finest grid: its solve ({} segments) did not converge", l.segments);
    } else if let Some(l) = last {
        println!("changes against the finest grid ({} segments):", l.segments);
        for r in &rows {
            println!(
                "{:8}  peak hip {:+6.2}°  PT range {:+6.2}°  objective {:+6.2} %",
                r.segments,
                r.peak_hip_flexion_deg - l.peak_hip_flexion_deg,
                r.pelvic_tilt_range_deg - l.pelvic_tilt_range_deg,
                100.0 * (r.objective - l.objective) / l.objective
            );
        }
    }
    Ok(())
}

/// `hipspine compare --measured FILE [scenario options] [--json]`: the prediction against a
/// measured sit-to-stand, joint by joint (paper Eq. 12, Table 8).
pub fn run_compare(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let path = args.string("measured");
    let (scenario, settings, _fit) = fitted_from_args(&args, &InputSchema::current())?;
    let as_json = args.flag("json");
    args.finish()?;
    let Some(path) = path else {
        return Err("`--measured` is required: a CSV with the header `percent,<angle>,…` (see `hipspine --help`)".into());
    };
    let text = std::fs::read_to_string(&path).map_err(|e| format!("`--measured`: cannot read `{path}`: {e}"))?;
    let measured = parse_measured_csv(&text).map_err(|e| format!("`{path}`: {e}"))?;
    let sol = SitToStand::new().solve(&scenario, &settings).map_err(|e| e.to_string())?;
    let r = &sol.result;
    if !r.status.is_converged() {
        crate::not_converged("the sit-to-stand solve", r.status);
    }
    let rows = compare(r, &measured).map_err(|e| format!("`{path}`: {e}"))?;
    if as_json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "scenario": r.scenario.name, "scenario_inputs": r.scenario, "status": r.status, "sitting_knee_deg": settings.sitting_knee_deg,
                "grid_points": r.percent_motion.len(), "comparisons": rows,
            }))
            .map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    println!(
        "Prediction `{}` ({}) against `{path}` at its {} grid points (measured curves interpolated in % motion)",
        r.scenario.name,
        r.status,
        r.percent_motion.len()
    );
    println!("{:<16} {:>10} {:>10} {:>9} {:>9} {:>16}", "angle", "ROM pred", "ROM meas", "Eq. 12", "RMS", "largest |diff|");
    for c in &rows {
        println!(
            "{:<16} {:>9.1}° {:>9.1}° {:>8.2}° {:>8.2}° {:>8.2}° at {:>3.0} %",
            c.name, c.predicted_range_deg, c.measured_range_deg, c.eq12_deg, c.rms_deg, c.max_abs_deg, c.max_abs_percent
        );
    }
    println!("Eq. 12 as printed in the paper, (1/n)·Σ√((q_pred − q_meas)²), is the mean absolute difference; RMS is the root mean square.");
    Ok(())
}
