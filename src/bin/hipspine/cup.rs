//! `aid`, `optimize-cup`, `lewinnek`, `table10`: the impingement analysis of a predicted motion.

use crate::activity_args::{activities_from_args, task_from_args};
use crate::args::Args;
use hipspine::planner::answer::strained_sentence;
use hipspine::planner::schema::InputSchema;
use crate::implant_args::{implant_from_args, implant_json, inputs_line};
use crate::placement_args::placement_from_args;
use crate::scenario_args::{motion_line, scenario_from_args, settings_from_args};
use hipspine::implant::uncertainty::risk_sentence;
use hipspine::implant::{
    aid_trajectory, analyse_placement, classify_patient, optimise_cup, placement_risk, scan_orientations, CupOrientation, OptimiserSettings,
    OrientationGrid,
};
use crate::radiograph_args::{fit_from_args, fit_json, fit_line};
use hipspine::activity::cup::{optimise_cup_for_activities, union_motion, ActivityInstant};
use hipspine::activity::table::{activity_table, motions as activity_motions, solve_all};
use hipspine::activity::{delta_ss_deg, Activity};
use hipspine::implant::{CupRecommendation, Implant};
use hipspine::model::Model;
use hipspine::radiograph::{hip_spine_group, model_parameters, RadiographFit, SpinopelvicParameters};
use hipspine::sts::{Scenario, SitToStand, StsResult, StsSettings};
use hipspine::table10::default_threads;

/// Reads the motion options, then refuses any option left unread (before the solve, so a typo
/// costs no time), then solves.
/// Returns the result and the seat (knee flexion seated, deg) it was solved from.
fn simulate(args: &Args, schema: &InputSchema) -> Result<(StsResult, f64, Option<RadiographFit>), String> {
    let scenario = scenario_from_args(args, schema)?;
    let settings = settings_from_args(args, schema)?;
    let fit = fit_from_args(args, &scenario, &settings)?;
    args.finish()?;
    let (scenario, settings) = match &fit {
        Some(f) => (f.scenario.clone(), f.settings.clone()),
        None => (scenario, settings),
    };
    let mut sts = SitToStand::new();
    let solution = sts.solve(&scenario, &settings).map_err(|e| e.to_string())?;
    if !solution.result.status.is_converged() {
        crate::not_converged("the sit-to-stand solve", solution.result.status);
    }
    Ok((solution.result, settings.sitting_knee_deg, fit))
}

/// The model's spinopelvic parameters of the solved scenario (with or without radiographs).
pub fn parameters_of(r: &StsResult, fit: &Option<RadiographFit>, knee: f64) -> Result<SpinopelvicParameters, String> {
    if let Some(f) = fit {
        return Ok(f.model);
    }
    let settings = StsSettings::with_sitting_knee(knee).map_err(|e| e.to_string())?;
    let model = Model::with_shape(&r.scenario.patient(), &r.scenario.spine(), &r.scenario.shape()).map_err(|e| e.to_string())?;
    Ok(model_parameters(&model, &settings))
}

/// Whether a motion is strained (`sts::STRAIN_SHARE`), as every JSON output gives it: the most
/// loaded joint and its peak share (`peak_strength_joint`, `peak_strength_share`: the batch's
/// columns), `strained`, and the strained joints with their shares.
pub fn strain_json(r: &hipspine::sts::StsResult) -> serde_json::Map<String, serde_json::Value> {
    let (joint, share) = r.peak_strength();
    let v = serde_json::json!({"peak_strength_joint": joint, "peak_strength_share": share, "strained": r.is_strained(), "strained_joints": r.strained_joints()});
    v.as_object().expect("an object").clone()
}

fn json(v: &impl serde::Serialize) -> Result<(), String> {
    println!("{}", serde_json::to_string_pretty(v).map_err(|e| e.to_string())?);
    Ok(())
}

/// `hipspine aid`: θ_AID over the motion for one orientation.
pub fn run_aid(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let schema = InputSchema::current();
    let inc = args.field(&schema, "cup_inclination_deg", schema.clinical.inclination_deg)?;
    let ant = args.field(&schema, "cup_anteversion_deg", schema.clinical.anteversion_deg)?;
    let as_json = args.flag("json");
    let implant = implant_from_args(&args, &schema)?;
    let placement = placement_from_args(&args, &schema)?;
    let (r, knee, fit) = simulate(&args, &schema)?;
    let motion = r.hip_motion().map_err(|e| e.to_string())?;
    let cup = CupOrientation::from_degrees(inc, ant);
    let t = aid_trajectory(&implant, &cup, &motion).map_err(|e| e.to_string())?;
    let aid_deg: Vec<f64> = t.aid_rad.iter().map(|a| a.to_degrees()).collect();
    let risk = match &placement {
        Some(p) => Some(placement_risk(&implant, &motion, &cup, &p.error, p.percentile_pct).map_err(|e| e.to_string())?),
        None => None,
    };
    if as_json {
        let mut out = serde_json::json!({
            "scenario": r.scenario.name, "scenario_inputs": r.scenario, "status": r.status,
            "sitting_knee_deg": knee, "implant": implant_json(&implant),
            "inclination_deg": inc, "anteversion_deg": ant,
            "percent_motion": r.percent_motion, "aid_deg": aid_deg,
            "min_aid_deg": t.minimum.aid_rad.to_degrees(), "critical_percent": round9(t.minimum.percent_of_motion),
            "critical_side": t.minimum.side.name(), "impinges": t.impinges,
        });
        if let (Some(p), Some(k)) = (&placement, &risk) {
            let o = out.as_object_mut().expect("an object");
            o.insert("technique".into(), p.technique.name().into());
            o.insert("placement_error".into(), serde_json::to_value(&p.error).map_err(|e| e.to_string())?);
            o.insert("impingement_probability".into(), k.probability.into());
            o.insert("probability_error".into(), k.probability_error.into());
            o.insert("percentile".into(), p.percentile_pct.into());
            o.insert("margin_deg".into(), k.margin_rad.to_degrees().into());
        }
        return json(&out);
    }
    println!("θ_AID over the sit-to-stand, scenario {} ({}), cup {inc}°/{ant}° (radiographic)", r.scenario.name, r.status);
    if let Some(f) = &fit {
        println!("{}", fit_line(f));
    }
    println!("{}", inputs_line(&implant, knee));
    println!("Motion: {}", motion_line(&r.scenario));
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
    if let (Some(p), Some(k)) = (&placement, &risk) {
        println!(
            "Placement error ({}): impinges in {:.2} % of placements (± {:.2} %); {} % of placements have a minimum AID below {:.2}°",
            p.technique.name(),
            100.0 * k.probability,
            100.0 * k.probability_error,
            p.percentile_pct,
            k.margin_rad.to_degrees()
        );
    }
    Ok(())
}

/// `--inclination-range LO,HI`: the schema's two fields sharing that flag, each in its range,
/// `LO ≤ HI` (their rule); absent, their defaults.
fn inclination_range(args: &Args, schema: &InputSchema) -> Result<(f64, f64), String> {
    let (min, max) = (schema.field("inclination_min_deg").expect("in the schema"), schema.field("inclination_max_deg").expect("in the schema"));
    let Some(s) = args.string(min.flag) else { return Ok((min.default, max.default)) };
    let Some((a, b)) = s.split_once(',') else {
        return Err(format!("`--{}` must be two numbers `LO,HI` in degrees, got `{s}`", min.flag));
    };
    let lo = min.parse_cli(a, schema, &|_| None)?;
    let hi = max.parse_cli(b, schema, &|_| None)?;
    if hi < lo {
        return Err(format!("`--{}` is `LO,HI` with LO ≤ HI, got {lo},{hi}", min.flag));
    }
    Ok((lo, hi))
}

/// `hipspine optimize-cup`: Eq. (11) and the two-angle optimum.
pub fn run_optimize_cup(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let schema = InputSchema::current();
    let (lo, hi) = inclination_range(&args, &schema)?;
    let as_json = args.flag("json");
    let implant = implant_from_args(&args, &schema)?;
    let placement = placement_from_args(&args, &schema)?;
    if let Some(list) = activities_from_args(&args, &schema)? {
        return optimize_cup_for_activities(&args, &schema, &list, &implant, (lo, hi), placement.as_ref(), as_json);
    }
    let (r, knee, fit) = simulate(&args, &schema)?;
    let motion = r.hip_motion().map_err(|e| e.to_string())?;
    let settings = OptimiserSettings::with_inclination_range_deg(lo, hi);
    let rec = optimise_cup(&implant, &motion, &settings).map_err(|e| e.to_string())?;
    let analysis = match &placement {
        Some(p) => Some(analyse_placement(&implant, &motion, &settings, None, p).map_err(|e| e.to_string())?),
        None => None,
    };
    let two = optimise_cup(&implant, &motion, &OptimiserSettings::two_angle_clinical_box()).map_err(|e| e.to_string())?;
    let category = classify_patient(&r.scenario.spine(), r.delta_ss_deg.to_radians()).map_err(|e| e.to_string())?;
    let params = parameters_of(&r, &fit, knee)?;
    let seated = rec.cup.tilted((params.pt_sitting_deg - params.pt_standing_deg).to_radians());
    let reference_tilt = fit.as_ref().and_then(|f| f.reference_tilt_deg);
    let reference = reference_tilt.map(|t| rec.cup.tilted((t - params.pt_standing_deg).to_radians()));
    if as_json {
        let mut v = serde_json::json!({
            "scenario": r.scenario.name, "scenario_inputs": r.scenario, "status": r.status,
            "iterations": r.iterations, "nlp_tolerance": r.nlp_tolerance, "mesh": r.transcription,
            "sitting_knee_deg": knee, "implant": implant_json(&implant),
            "category": category.label_with_sacrum(),
            "delta_ss_deg": r.delta_ss_deg, "peak_hip_flexion_deg": r.peak_hip_flexion_deg,
        });
        let o = v.as_object_mut().expect("an object");
        o.extend(strain_json(&r));
        o.extend(recommendation_json(&rec, &two, (lo, hi), rec.critical.percent_of_motion, rec.critical.side.name()));
        o.insert("functional_sitting_anteversion_deg".into(), serde_json::json!(seated.anteversion_deg()));
        o.insert("functional_sitting_inclination_deg".into(), serde_json::json!(seated.inclination_deg()));
        o.insert("reference_tilt_deg".into(), serde_json::json!(reference_tilt));
        o.insert("reference_anteversion_deg".into(), serde_json::json!(reference.map(|c| c.anteversion_deg())));
        o.insert("reference_inclination_deg".into(), serde_json::json!(reference.map(|c| c.inclination_deg())));
        o.extend(parameters_json(&params));
        match &fit {
            Some(f) => o.extend(fit_json(f, Some(rec.cup.anteversion_deg()))),
            None => {
                let g = hip_spine_group(&params, None, None);
                o.insert("fitted_stiffness_factor".into(), serde_json::Value::Null);
                o.insert("hip_spine_group".into(), serde_json::json!(g.group));
                o.insert("hip_spine".into(), serde_json::to_value(&g).expect("plain data"));
                o.insert("rule_anteversion_departure_deg".into(), serde_json::json!(g.anteversion_departure_deg(rec.cup.anteversion_deg())));
                o.insert("radiographs".into(), serde_json::json!({}));
            }
        }
        if let Some(a) = &analysis {
            placement_json(o, a)?;
        }
        return json(&v);
    }
    println!("Scenario {} ({}), patient category {}", r.scenario.name, r.status, category.label_with_sacrum());
    if let Some(f) = &fit {
        println!("{}", fit_line(f));
    }
    println!("{}", inputs_line(&implant, knee));
    println!("Motion: {}", motion_line(&r.scenario));
    if !r.transcription.is_paper() {
        println!("Mesh: {} (Hermite–Simpson, the grid split at seat-off, NLP tolerance 1e-6; docs/sit-to-stand.md)", r.transcription.name());
    }
    let at = format!(" at {:.0} % of the motion ({} side)", rec.critical.percent_of_motion, rec.critical.side.name());
    print_recommendation("Recommended cup (Eq. 11", (lo, hi), &rec, &at, &[], &two);
    println!("Motion: peak hip flexion {:.1}°, ΔSS {:.1}°, ΔLL {:.1}°", r.peak_hip_flexion_deg, r.delta_ss_deg, r.delta_ll_deg);
    if let Some(t) = strained_sentence(&r.strained_joints()) {
        println!("{t}");
    }
    println!(
        "Functional orientation seated (pelvis {:+.1}° against standing): inclination {:.1}°, anteversion {:.1}°",
        params.pt_sitting_deg - params.pt_standing_deg,
        seated.inclination_deg(),
        seated.anteversion_deg()
    );
    if let (Some(t), Some(c)) = (reference_tilt, reference) {
        println!("In the reference frame (pelvic tilt {t}°): inclination {:.1}°, anteversion {:.1}°", c.inclination_deg(), c.anteversion_deg());
    }
    if let Some(a) = &analysis {
        print_placement(a);
    }
    Ok(())
}

/// `hipspine optimize-cup --activities LIST`: Eq. (11) over the union of the activities' motions,
/// the binding activity and instant on each rim side, and each activity's own optimum; with
/// `--technique`, the placement-error analysis on that union motion (the cup must survive every
/// chosen activity, so P(impingement) counts a placement as impinging if any activity impinges).
fn optimize_cup_for_activities(
    args: &Args,
    schema: &InputSchema,
    list: &[Activity],
    implant: &Implant,
    (lo, hi): (f64, f64),
    placement: Option<&hipspine::implant::PlacementRequest>,
    as_json: bool,
) -> Result<(), String> {
    let task = task_from_args(args, schema)?;
    let (scenario, settings, _fit) = crate::simulate::fitted_from_args(args, schema)?;
    args.finish()?;
    let jobs: Vec<(Activity, Scenario)> = list.iter().map(|a| (*a, scenario.clone())).collect();
    let solved = solve_all(&jobs, &settings, &task, default_threads());
    let mut sols = Vec::with_capacity(solved.len());
    for s in solved {
        let s = s.map_err(|e| e.to_string())?;
        if !s.result.result.status.is_converged() {
            crate::not_converged(&format!("the {} solve", s.result.activity.name()), s.result.result.status);
        }
        sols.push(s);
    }
    let motions = activity_motions(&sols).map_err(|e| e.to_string())?;
    let err = |e: hipspine::InputError| e.to_string();
    let u = optimise_cup_for_activities(implant, &motions, &OptimiserSettings::with_inclination_range_deg(lo, hi)).map_err(err)?;
    let analysis = match placement {
        Some(p) => {
            let (union, _) = union_motion(&motions).map_err(err)?;
            Some(analyse_placement(implant, &union, &OptimiserSettings::with_inclination_range_deg(lo, hi), None, p).map_err(err)?)
        }
        None => None,
    };
    let two = optimise_cup_for_activities(implant, &motions, &OptimiserSettings::two_angle_clinical_box()).map_err(err)?;
    let delta_ss = delta_ss_deg(&scenario, &settings).map_err(err)?;
    let category = classify_patient(&scenario.spine(), delta_ss.to_radians()).map_err(err)?;
    let rec = &u.recommendation;
    let status = sols.iter().map(|s| s.result.result.status).find(|s| !s.is_converged()).unwrap_or(hipspine::sts::SolveStatus::Converged);
    let peak = sols.iter().map(|s| s.result.result.peak_hip_flexion_deg).fold(f64::NEG_INFINITY, f64::max);
    let names: Vec<&str> = list.iter().map(|a| a.name()).collect();
    let result_of = |a: Activity| &sols.iter().find(|s| s.result.activity == a).expect("every activity solved").result.result;
    let strained: Vec<&str> = list.iter().filter(|a| result_of(**a).is_strained()).map(|a| a.name()).collect();
    let instant_json = |i: &Option<ActivityInstant>| {
        i.as_ref().map(|i| {
            serde_json::json!({"activity": i.activity, "percent_of_motion": round9(i.percent_of_motion), "time_s": i.time_s,
                "aid_deg": i.aid_deg, "hip_flexion_deg": i.hip_flexion_deg, "side": i.side.name()})
        })
    };
    if as_json {
        let per: Vec<serde_json::Value> = u
            .per_activity
            .iter()
            .map(|p| {
                let mut v = serde_json::json!({"activity": p.activity, "recommended_anteversion_deg": p.recommended_anteversion_deg,
                    "recommended_inclination_deg": p.recommended_inclination_deg, "min_aid_deg": p.min_aid_deg,
                    "min_aid_on_union_deg": p.min_aid_on_union_deg, "peak_hip_flexion_deg": p.peak_hip_flexion_deg, "status": p.status});
                v.as_object_mut().expect("an object").extend(strain_json(result_of(p.activity)));
                v
            })
            .collect();
        let mut v = serde_json::json!({
            "activities": names, "scenario": scenario.name, "scenario_inputs": scenario, "status": status,
            "sitting_knee_deg": settings.sitting_knee_deg, "mesh": settings.transcription, "task": task, "implant": implant_json(implant),
            "binding_activity": u.binding.activity,
            "binding": instant_json(&Some(u.binding.clone())),
            "binding_anterior": instant_json(&u.anterior),
            "binding_posterior": instant_json(&u.posterior),
            "category": category.label_with_sacrum(),
            "delta_ss_deg": delta_ss, "peak_hip_flexion_deg": peak,
            "per_activity": per,
            "strained_activities": strained,
        });
        let o = v.as_object_mut().expect("an object");
        o.extend(recommendation_json(rec, &two.recommendation, (lo, hi), u.binding.percent_of_motion, u.binding.side.name()));
        if let Some(a) = &analysis {
            placement_json(o, a)?;
        }
        return json(&v);
    }
    println!("Activities {} for scenario {} ({status}), patient category {}", names.join(", "), scenario.name, category.label_with_sacrum());
    println!("{}", inputs_line(implant, settings.sitting_knee_deg));
    println!("Motion: {}", motion_line(&scenario));
    let at = format!(", binding: {} at {:.0} % of its motion ({} side)", u.binding.activity.name(), u.binding.percent_of_motion, u.binding.side.name());
    let rims: Vec<String> = [("anterior", &u.anterior), ("posterior", &u.posterior)]
        .iter()
        .map(|(side, i)| match i {
            Some(i) => format!("  {side} rim: {:.2}° in {} at {:.0} % (hip flexion {:.1}°)", i.aid_deg, i.activity.name(), i.percent_of_motion, i.hip_flexion_deg),
            None => format!("  {side} rim: not approached"),
        })
        .collect();
    print_recommendation("Recommended cup for all of them (Eq. 11 over the union", (lo, hi), rec, &at, &rims, &two.recommendation);
    println!("Each activity alone:");
    println!("  {:<14} {:>8} {:>8} {:>12} {:>10}  status", "activity", "ant °", "AID °", "on union °", "peak hip °");
    for p in &u.per_activity {
        println!(
            "  {:<14} {:>8.1} {:>8.2} {:>12.2} {:>10.1}  {}",
            p.activity.name(),
            p.recommended_anteversion_deg,
            p.min_aid_deg,
            p.min_aid_on_union_deg,
            p.peak_hip_flexion_deg,
            p.status
        );
    }
    println!("(on union: that activity's own optimum evaluated over all the chosen activities)");
    for a in list {
        if let Some(t) = strained_sentence(&result_of(*a).strained_joints()) {
            println!("{}: {t}", a.name());
        }
    }
    if let Some(a) = &analysis {
        println!("\nPlacement error over the union of the activities (a placement impinges if any activity impinges):");
        print_placement(a);
    }
    Ok(())
}

/// The placement keys of `optimize-cup --json` (the same with and without `--activities`).
fn placement_json(o: &mut serde_json::Map<String, serde_json::Value>, a: &hipspine::implant::PlacementAnalysis) -> Result<(), String> {
    o.insert("technique".into(), a.technique.name().into());
    o.insert("impingement_probability".into(), a.nominal.impingement_probability.into());
    o.insert("robust_inclination_deg".into(), a.robust.inclination_deg.into());
    o.insert("robust_anteversion_deg".into(), a.robust.anteversion_deg.into());
    o.insert("robust_impingement_probability".into(), a.robust.impingement_probability.into());
    o.insert("placement".into(), serde_json::to_value(a).map_err(|e| e.to_string())?);
    Ok(())
}

/// The recommendation's JSON fields, the same for one motion and for a union of activities
/// (`critical`: where the minimum binds, % of that motion and rim side).
fn recommendation_json(
    rec: &CupRecommendation,
    two: &CupRecommendation,
    (lo, hi): (f64, f64),
    critical_percent: f64,
    critical_side: &str,
) -> serde_json::Map<String, serde_json::Value> {
    let v = serde_json::json!({
        "inclination_range_deg": [lo, hi],
        "recommended_inclination_deg": rec.cup.inclination_deg(),
        "recommended_anteversion_deg": rec.cup.anteversion_deg(),
        "min_aid_deg": rec.min_aid_rad.to_degrees(),
        "critical_percent": round9(critical_percent),
        "critical_side": critical_side,
        "anteversion_at_bound": rec.anteversion_at_bound,
        "two_angle_inclination_deg": two.cup.inclination_deg(),
        "two_angle_anteversion_deg": two.cup.anteversion_deg(),
        "two_angle_min_aid_deg": two.min_aid_rad.to_degrees(),
        "two_angle_inclination_at_bound": two.inclination_at_bound,
        "two_angle_anteversion_at_bound": two.anteversion_at_bound,
    });
    match v {
        serde_json::Value::Object(m) => m,
        _ => unreachable!("an object"),
    }
}

/// The one printer of a recommendation, for one motion and for a union of activities:
/// `title` opens the first line ("Recommended cup (Eq. 11"), `at` says where the minimum binds,
/// `extra` lines follow it (the union's rim sides), then the two-angle optimum.
fn print_recommendation(title: &str, (lo, hi): (f64, f64), rec: &CupRecommendation, at: &str, extra: &[String], two: &CupRecommendation) {
    println!("{title}, inclination {lo}–{hi}°): inclination {:.1}°, anteversion {:.1}°", rec.cup.inclination_deg(), rec.cup.anteversion_deg());
    println!(
        "  minimum AID {:.2}°{at}{}",
        rec.min_aid_rad.to_degrees(),
        if rec.anteversion_at_bound { "; the anteversion sits on its search bound" } else { "" }
    );
    for line in extra {
        println!("{line}");
    }
    let two_bounds = match (two.inclination_at_bound, two.anteversion_at_bound) {
        (true, true) => "; both angles sit on their search bounds",
        (true, false) => "; the inclination sits on its search bound",
        (false, true) => "; the anteversion sits on its search bound",
        (false, false) => "",
    };
    println!(
        "Two-angle optimum (inclination 30–50°): {:.1}° / {:.1}°, minimum AID {:.2}°{two_bounds}",
        two.cup.inclination_deg(),
        two.cup.anteversion_deg(),
        two.min_aid_rad.to_degrees()
    );
}

/// The placement-error part of `optimize-cup`'s text output.
fn print_placement(a: &hipspine::implant::PlacementAnalysis) {
    let e = &a.error;
    println!(
        "\nPlacement error ({}): SD inclination {}°, anteversion {}°, stem {}°; bias {}°/{}°; correlation {}",
        a.technique.name(),
        e.sd_inclination_deg,
        e.sd_anteversion_deg,
        e.sd_stem_deg,
        e.bias_inclination_deg,
        e.bias_anteversion_deg,
        e.correlation
    );
    println!("{}", risk_sentence(a));
    for (name, c) in [("recommended (Eq. 11)", &a.nominal), ("robust", &a.robust)] {
        println!(
            "  {name:<21} {:.1}°/{:.1}°: P(impingement) {:.2} % (± {:.2} %), {} %-ile min AID {:.2}°; cup + stem {:.1}° ({} Dorr's 25–45°), cup + 0.7 stem {:.1}° (Widmer 37.3°)",
            c.inclination_deg,
            c.anteversion_deg,
            100.0 * c.impingement_probability,
            100.0 * c.probability_error,
            a.percentile_pct,
            c.margin_deg,
            c.combined.combined_deg,
            if c.combined.in_dorr_zone { "inside" } else { "outside" },
            c.combined.widmer_deg
        );
    }
    println!("  the two cups are {:.1}° apart{}", a.distance_deg, if a.robust_at_bound { "; the robust cup sits on a bound of the box" } else { "" });
    println!("Femur first (stem known, cup error of the technique): the recommended cup per achieved stem anteversion");
    println!("  {:>6} {:>10} {:>10} {:>10} {:>10} {:>10}", "stem", "cup inc", "cup ant", "min AID", "P(imp) %", "Widmer");
    for row in &a.femur_first {
        println!(
            "  {:>6.1} {:>10.1} {:>10.1} {:>10.2} {:>10.2} {:>10.1}",
            row.stem_anteversion_deg,
            row.cup_inclination_deg,
            row.cup_anteversion_deg,
            row.min_aid_deg,
            100.0 * row.impingement_probability,
            row.widmer_cup_anteversion_deg
        );
    }
}

/// `hipspine lewinnek`: the minimum AID over the Lewinnek zone and the impinging orientations.
pub fn run_lewinnek(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json"])?;
    let schema = InputSchema::current();
    let step = args.number("step", 1.0, 0.2, 5.0, "°")?; // 0.2°: 101 × 101 cups, within the scan's limit
    let as_json = args.flag("json");
    let implant = implant_from_args(&args, &schema)?;
    let (r, knee, fit) = simulate(&args, &schema)?;
    let motion = r.hip_motion().map_err(|e| e.to_string())?;
    let scan = scan_orientations(&implant, &motion, &OrientationGrid::lewinnek(step.to_radians())).map_err(|e| e.to_string())?;
    // grid angles as the step made them: 30, not 29.999999999999996
    let incs: Vec<f64> = scan.inclination_rad.iter().map(|v| round9(v.to_degrees())).collect();
    let ants: Vec<f64> = scan.anteversion_rad.iter().map(|v| round9(v.to_degrees())).collect();
    let grid: Vec<Vec<f64>> = (0..incs.len()).map(|i| (0..ants.len()).map(|j| scan.min_aid(i, j).to_degrees()).collect()).collect();
    let impinging: Vec<[f64; 2]> = scan.impinging.iter().map(|o| [round9(o.cup.inclination_deg()), round9(o.cup.anteversion_deg())]).collect();
    if as_json {
        return json(&serde_json::json!({
            "scenario": r.scenario.name, "scenario_inputs": r.scenario, "status": r.status,
            "sitting_knee_deg": knee, "implant": implant_json(&implant),
            "inclination_deg": incs, "anteversion_deg": ants, "min_aid_deg": grid,
            "impinging": impinging,
            "worst": {"inclination_deg": round9(scan.worst.cup.inclination_deg()), "anteversion_deg": round9(scan.worst.cup.anteversion_deg()),
                      "min_aid_deg": scan.worst.critical.aid_rad.to_degrees(), "critical_percent": round9(scan.worst.critical.percent_of_motion)},
        }));
    }
    println!("Minimum AID over the motion (°) inside the Lewinnek zone, scenario {} ({})", r.scenario.name, r.status);
    if let Some(f) = &fit {
        println!("{}", fit_line(f));
    }
    println!("{}", inputs_line(&implant, knee));
    println!("Motion: {}", motion_line(&r.scenario));
    // whole degrees for a whole-degree step, else one decimal (a 0.7° step would print 6 twice)
    let decimals = if (step - step.round()).abs() < 1e-9 { 0 } else { 1 };
    print!("{:>10}", "inc \\ ant");
    for a in &ants {
        print!("{a:>6.decimals$}");
    }
    println!();
    for (i, inc) in incs.iter().enumerate() {
        print!("{inc:>10.decimals$}");
        for v in &grid[i] {
            print!("{v:>6.1}");
        }
        println!();
    }
    println!(
        "worst: {:.decimals$}°/{:.decimals$}° with {:.2}° at {:.0} % of the motion; {} of {} orientations impinge (AID ≤ 0)",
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
    let schema = InputSchema::current();
    let grid = match args.string("grid") {
        None => None,
        Some(_) => Some(args.field(&schema, "segments", 0.0)? as usize),
    };
    let as_json = args.flag("json");
    let implant = implant_from_args(&args, &schema)?;
    let settings = settings_from_args(&args, &schema)?;
    let activities = activities_from_args(&args, &schema)?;
    let task = task_from_args(&args, &schema)?;
    args.finish()?;
    let t = hipspine::table10::reproduce(&settings, &implant, grid).map_err(|e| e.to_string())?;
    let extra = match &activities {
        Some(list) => Some(activity_table(&settings, &task, &implant, grid, list, default_threads()).map_err(|e| e.to_string())?),
        None => None,
    };
    for r in extra.iter().flatten() {
        for p in r.per_activity.iter().filter(|p| !p.status.is_converged()) {
            crate::not_converged(&format!("the {} solve of `{}`", p.activity.name(), r.scenario), p.status);
        }
    }
    let mut unconverged: Vec<&str> = Vec::new();
    for r in t.rows.iter().filter(|r| !r.status.is_converged()) {
        crate::not_converged(&format!("the sit-to-stand solve of `{}`", r.scenario), r.status);
        unconverged.push(&r.scenario);
    }
    if as_json {
        return match &extra {
            None => json(&t.rows),
            Some(rows) => json(&serde_json::json!({"table10": t.rows, "activities": rows})),
        };
    }
    if let Some(rows) = &extra {
        print_activity_columns(rows);
    }
    println!("Table 10: optimal cup anteversion (Eq. 11, inclination 40–45°) and minimum AID, ours beside the paper's (°)");
    println!("{}", inputs_line(&implant, settings.sitting_knee_deg));
    if !settings.transcription.is_paper() {
        println!("Mesh: {} (Hermite–Simpson, the grid split at seat-off, NLP tolerance 1e-6; docs/sit-to-stand.md)", settings.transcription.name());
    }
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
    if unconverged.is_empty() {
        println!("\nThe paper's findings on our numbers:");
    } else {
        // a finding read from an unconverged motion could hold or fail by the solver's accident
        println!(
            "\nThe paper's findings are not judged: {} of {} solves did not converge ({}); as read from their last iterates:",
            unconverged.len(),
            t.rows.len(),
            unconverged.join(", ")
        );
    }
    for f in &t.findings {
        let verdict = match (unconverged.is_empty(), f.holds) {
            (false, _) => "not judged",
            (true, true) => "holds",
            (true, false) => "FAILS",
        };
        println!("  [{verdict}] {} ({}; margin {:+.2}°)", f.finding, f.detail, f.margin_deg);
    }
    println!(
        "margin: how far a finding is from flipping; below {}° (the solver's resolution) it is not a finding.",
        hipspine::table10::FINDING_RESOLUTION_DEG
    );
    Ok(())
}

/// The activity columns of `table10 --activities`: per scenario the union's cup and binding
/// activity, then each activity's peak hip flexion and own optimum.
fn print_activity_columns(rows: &[hipspine::activity::table::ActivityRow]) {
    let Some(first) = rows.first() else { return };
    println!("Activities (Eq. 11 over the union of their motions; per activity: peak hip flexion ° / own optimal anteversion °)");
    print!("{:<22} {:>7} {:>7} {:<26}", "scenario", "ant", "AID", "binding");
    for p in &first.per_activity {
        print!(" {:>16}", p.activity.name());
    }
    println!();
    for r in rows {
        print!(
            "{:<22} {:>7.1} {:>7.2} {:<26}",
            r.scenario,
            r.union_anteversion_deg,
            r.union_min_aid_deg,
            format!("{} {:.0} % {}", r.binding_activity.name(), r.binding_percent, r.binding_side)
        );
        for p in &r.per_activity {
            let mark = if p.status.is_converged() { "" } else { "*" };
            print!(" {:>16}", format!("{:.1} / {:.1}{mark}", p.peak_hip_flexion_deg, p.recommended_anteversion_deg));
        }
        println!();
    }
    println!("(* the solve did not converge)\n");
}

/// `v` rounded to 1e-9: a grid value or a % of motion as it was meant (40, not 40.00000000000001).
fn round9(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

/// "5e-5", or "—" for a solve that did not converge.
pub fn tolerance_text(t: Option<f64>) -> String {
    t.map(|v| format!("{v:.0e}")).unwrap_or_else(|| "—".into())
}

/// The model's spinopelvic parameters as JSON fields (`pi_deg`, `ss_standing_deg`, …).
pub fn parameters_json(p: &SpinopelvicParameters) -> serde_json::Map<String, serde_json::Value> {
    match serde_json::to_value(p).expect("plain numbers") {
        serde_json::Value::Object(m) => m,
        _ => unreachable!("a struct serialises as an object"),
    }
}
