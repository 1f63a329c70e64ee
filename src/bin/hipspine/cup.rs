//! `aid`, `optimize-cup`, `lewinnek`, `table10`: the impingement analysis of a predicted motion.

use crate::args::{parse_number, Args};
use crate::implant_args::{implant_from_args, implant_json, inputs_line};
use crate::scenario_args::{scenario_from_args, settings_from_args};
use hipspine::implant::{aid_trajectory, classify_patient, optimise_cup, scan_orientations, CupOrientation, OptimiserSettings, OrientationGrid};
use hipspine::sts::{SitToStand, StsResult};

/// Reads the motion options, then refuses any option left unread (before the solve, so a typo
/// costs no time), then solves.
/// Returns the result and the seat (knee flexion seated, deg) it was solved from.
fn simulate(args: &Args) -> Result<(StsResult, f64), String> {
    let scenario = scenario_from_args(args)?;
    let settings = settings_from_args(args)?;
    args.finish()?;
    let mut sts = SitToStand::new();
    let solution = sts.solve(&scenario, &settings).map_err(|e| e.to_string())?;
    if solution.result.status != "converged" {
        eprintln!("warning: the sit-to-stand solve ended `{}`; the numbers below come from its last iterate", solution.result.status);
    }
    Ok((solution.result, settings.sitting_knee_deg))
}

fn json(v: &impl serde::Serialize) -> Result<(), String> {
    println!("{}", serde_json::to_string_pretty(v).map_err(|e| e.to_string())?);
    Ok(())
}

/// `hipspine aid`: θ_AID over the motion for one orientation.
pub fn run_aid(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let inc = args.number("inclination", 42.0, 0.0, 90.0, "°")?;
    let ant = args.number("anteversion", 23.0, -45.0, 70.0, "°")?;
    let as_json = args.flag("json");
    let implant = implant_from_args(&args)?;
    let (r, knee) = simulate(&args)?;
    let motion = r.hip_motion().map_err(|e| e.to_string())?;
    let t = aid_trajectory(&implant, &CupOrientation::from_degrees(inc, ant), &motion).map_err(|e| e.to_string())?;
    let aid_deg: Vec<f64> = t.aid_rad.iter().map(|a| a.to_degrees()).collect();
    if as_json {
        return json(&serde_json::json!({
            "scenario": r.scenario.name, "status": r.status,
            "sitting_knee_deg": knee, "implant": implant_json(&implant),
            "inclination_deg": inc, "anteversion_deg": ant,
            "percent_motion": r.percent_motion, "aid_deg": aid_deg,
            "min_aid_deg": t.minimum.aid_rad.to_degrees(), "critical_percent": t.minimum.percent_of_motion,
            "critical_side": t.minimum.side.name(), "impinges": t.impinges,
        }));
    }
    println!("θ_AID over the sit-to-stand, scenario {} ({}), cup {inc}°/{ant}° (radiographic)", r.scenario.name, r.status);
    println!("{}", inputs_line(&implant, knee));
    println!("{:>8} {:>12} {:>10}", "% motion", "hip flex (°)", "AID (°)");
    for (i, a) in aid_deg.iter().enumerate() {
        println!("{:>8.1} {:>12.1} {:>10.2}", r.percent_motion[i], r.hip_flexion_deg[i], a);
    }
    println!(
        "minimum {:.2}° at {:.0} % of the motion ({}){}",
        t.minimum.aid_rad.to_degrees(),
        t.minimum.percent_of_motion,
        t.minimum.side.name(),
        if t.impinges { ": IMPINGES" } else { "" }
    );
    Ok(())
}

/// `hipspine optimize-cup`: Eq. (11) and the two-angle optimum.
pub fn run_optimize_cup(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let (lo, hi) = match args.string("inclination-range") {
        None => (40.0, 45.0),
        Some(s) => {
            let Some((a, b)) = s.split_once(',') else {
                return Err(format!("`--inclination-range` must be two numbers `LO,HI` in degrees, got `{s}`"));
            };
            let lo = parse_number("inclination-range", a, 0.0, 90.0, "°")?;
            let hi = parse_number("inclination-range", b, lo, 90.0, "°")?;
            (lo, hi)
        }
    };
    let as_json = args.flag("json");
    let implant = implant_from_args(&args)?;
    let (r, knee) = simulate(&args)?;
    let motion = r.hip_motion().map_err(|e| e.to_string())?;
    let rec = optimise_cup(&implant, &motion, &OptimiserSettings::with_inclination_range_deg(lo, hi)).map_err(|e| e.to_string())?;
    let two = optimise_cup(&implant, &motion, &OptimiserSettings::two_angle_clinical_box()).map_err(|e| e.to_string())?;
    let category = classify_patient(&r.scenario.spine(), r.delta_ss_deg.to_radians()).map_err(|e| e.to_string())?;
    if as_json {
        return json(&serde_json::json!({
            "scenario": r.scenario.name, "status": r.status,
            "sitting_knee_deg": knee, "implant": implant_json(&implant),
            "inclination_range_deg": [lo, hi],
            "recommended_inclination_deg": rec.cup.inclination_deg(),
            "recommended_anteversion_deg": rec.cup.anteversion_deg(),
            "min_aid_deg": rec.min_aid_rad.to_degrees(),
            "critical_percent": rec.critical.percent_of_motion,
            "critical_side": rec.critical.side.name(),
            "anteversion_at_bound": rec.anteversion_at_bound,
            "two_angle_inclination_deg": two.cup.inclination_deg(),
            "two_angle_anteversion_deg": two.cup.anteversion_deg(),
            "two_angle_min_aid_deg": two.min_aid_rad.to_degrees(),
            "category": category.label_with_sacrum(),
            "delta_ss_deg": r.delta_ss_deg, "peak_hip_flexion_deg": r.peak_hip_flexion_deg,
        }));
    }
    println!("Scenario {} ({}), patient category {}", r.scenario.name, r.status, category.label_with_sacrum());
    println!("{}", inputs_line(&implant, knee));
    println!(
        "Recommended cup (Eq. 11, inclination {lo}–{hi}°): inclination {:.1}°, anteversion {:.1}°",
        rec.cup.inclination_deg(),
        rec.cup.anteversion_deg()
    );
    println!(
        "  minimum AID {:.2}° at {:.0} % of the motion ({} side){}",
        rec.min_aid_rad.to_degrees(),
        rec.critical.percent_of_motion,
        rec.critical.side.name(),
        if rec.anteversion_at_bound { "; the anteversion sits on its search bound" } else { "" }
    );
    println!(
        "Two-angle optimum (inclination 30–50°): {:.1}° / {:.1}°, minimum AID {:.2}°",
        two.cup.inclination_deg(),
        two.cup.anteversion_deg(),
        two.min_aid_rad.to_degrees()
    );
    println!("Motion: peak hip flexion {:.1}°, ΔSS {:.1}°, ΔLL {:.1}°", r.peak_hip_flexion_deg, r.delta_ss_deg, r.delta_ll_deg);
    Ok(())
}

/// `hipspine lewinnek`: the minimum AID over the Lewinnek zone and the impinging orientations.
pub fn run_lewinnek(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let step = args.number("step", 1.0, 0.2, 5.0, "°")?; // 0.2°: 101 × 101 cups, within the scan's limit
    let as_json = args.flag("json");
    let implant = implant_from_args(&args)?;
    let (r, knee) = simulate(&args)?;
    let motion = r.hip_motion().map_err(|e| e.to_string())?;
    let scan = scan_orientations(&implant, &motion, &OrientationGrid::lewinnek(step.to_radians())).map_err(|e| e.to_string())?;
    let incs: Vec<f64> = scan.inclination_rad.iter().map(|v| v.to_degrees()).collect();
    let ants: Vec<f64> = scan.anteversion_rad.iter().map(|v| v.to_degrees()).collect();
    let grid: Vec<Vec<f64>> = (0..incs.len()).map(|i| (0..ants.len()).map(|j| scan.min_aid(i, j).to_degrees()).collect()).collect();
    let impinging: Vec<[f64; 2]> = scan.impinging.iter().map(|o| [o.cup.inclination_deg(), o.cup.anteversion_deg()]).collect();
    if as_json {
        return json(&serde_json::json!({
            "scenario": r.scenario.name, "status": r.status,
            "sitting_knee_deg": knee, "implant": implant_json(&implant),
            "inclination_deg": incs, "anteversion_deg": ants, "min_aid_deg": grid,
            "impinging": impinging,
            "worst": {"inclination_deg": scan.worst.cup.inclination_deg(), "anteversion_deg": scan.worst.cup.anteversion_deg(),
                      "min_aid_deg": scan.worst.critical.aid_rad.to_degrees(), "critical_percent": scan.worst.critical.percent_of_motion},
        }));
    }
    println!("Minimum AID over the motion (°) inside the Lewinnek zone, scenario {} ({})", r.scenario.name, r.status);
    println!("{}", inputs_line(&implant, knee));
    print!("{:>10}", "inc \\ ant");
    for a in &ants {
        print!("{a:>6.0}");
    }
    println!();
    for (i, inc) in incs.iter().enumerate() {
        print!("{inc:>10.0}");
        for v in &grid[i] {
            print!("{v:>6.1}");
        }
        println!();
    }
    println!(
        "worst: {:.0}°/{:.0}° with {:.2}° at {:.0} % of the motion; {} of {} orientations impinge (AID ≤ 0)",
        scan.worst.cup.inclination_deg(),
        scan.worst.cup.anteversion_deg(),
        scan.worst.critical.aid_rad.to_degrees(),
        scan.worst.critical.percent_of_motion,
        impinging.len(),
        incs.len() * ants.len()
    );
    Ok(())
}

/// `hipspine table10`: our Table 10 beside the paper's, and the paper's findings checked.
pub fn run_table10(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let grid = match args.string("grid") {
        None => None,
        Some(_) => Some(args.integer("grid", 30, 8, 200)?),
    };
    let as_json = args.flag("json");
    let implant = implant_from_args(&args)?;
    let settings = settings_from_args(&args)?;
    args.finish()?;
    let t = hipspine::table10::reproduce(&settings, &implant, grid).map_err(|e| e.to_string())?;
    if as_json {
        return json(&t.rows);
    }
    println!("Table 10: optimal cup anteversion (Eq. 11, inclination 40–45°) and minimum AID, ours beside the paper's (°)");
    println!("{}", inputs_line(&implant, settings.sitting_knee_deg));
    println!(
        "{:<22} {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>8} {:>7} {:>6} | {:<14} {}",
        "scenario", "ant", "paper", "diff", "AID", "paper", "diff", "clin AID", "paper", "lit", "category", "status"
    );
    for r in &t.rows {
        println!(
            "{:<22} {:>6.1} {:>6.1} {:>+6.1} | {:>6.1} {:>6.1} {:>+6.1} | {:>8.1} {:>7.1} {:>6.1} | {:<14} {}",
            r.scenario,
            r.optimal_anteversion_deg,
            r.paper_anteversion_deg,
            r.anteversion_difference_deg,
            r.min_aid_deg,
            r.paper_min_aid_deg,
            r.min_aid_difference_deg,
            r.clinical_min_aid_deg,
            r.paper_clinical_aid_deg,
            r.literature_min_aid_deg,
            r.category,
            format!("{} ({}, {} it.)", r.status, tolerance_text(r.nlp_tolerance), r.iterations)
        );
    }
    println!("clin AID: minimum AID with 42°/23° (Vigdorchik); lit: with the category's literature orientation.");
    println!("status: the solver's end, the NLP tolerance the motion meets, its interior-point iterations.");
    println!("\nThe paper's findings on our numbers:");
    for f in &t.findings {
        println!("  [{}] {} ({})", if f.holds { "holds" } else { "FAILS" }, f.finding, f.detail);
    }
    Ok(())
}

/// "5e-5", or "—" for a solve that did not converge.
pub fn tolerance_text(t: Option<f64>) -> String {
    t.map(|v| format!("{v:.0e}")).unwrap_or_else(|| "—".into())
}
