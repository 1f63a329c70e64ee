//! The radiograph options shared by every motion and cup command (`--pi D --ss-standing D …`):
//! the patient's measured spinopelvic parameters, fitted into the scenario and its postures.

use crate::args::Args;
use hipspine::planner::schema::{cli_help, InputSchema};
use hipspine::planner::RADIOGRAPHS;
use hipspine::radiograph::{fit_radiographs, hip_spine_group, RadiographFit, Radiographs};
use hipspine::sts::{Scenario, StsSettings};

/// The lines of `hipspine --help` for the radiograph options: each one's flag, range and help
/// from the schema.
pub fn help(schema: &InputSchema) -> String {
    let names: Vec<&str> = schema.fields.iter().filter(|f| f.path == RADIOGRAPHS).map(|f| f.name).collect();
    format!(
        "                     Radiograph options of every motion and cup command (degrees, any subset;\n                     docs/conventions.md):\n{}",
        cli_help(schema, &names, 23)
    )
}

/// The measurements given on the command line (each checked against its schema field).
pub fn radiographs_from_args(args: &Args) -> Result<Radiographs, String> {
    let schema = InputSchema::current();
    let mut r = Radiographs::default();
    for f in schema.fields.iter().filter(|f| f.path == RADIOGRAPHS) {
        if let Some(text) = args.string(f.flag) {
            r.set(f.name, Some(f.parse_cli(&text, &schema, &|_| None)?));
        }
    }
    Ok(r)
}

/// The scenario and postures fitted to the command line's radiographs; `None` without any.
pub fn fit_from_args(args: &Args, scenario: &Scenario, settings: &StsSettings) -> Result<Option<RadiographFit>, String> {
    let r = radiographs_from_args(args)?;
    if r.is_blank() {
        return Ok(None);
    }
    let flag = |name: &str| InputSchema::current().field(name).map(|f| f.flag).unwrap_or(name).to_string();
    let fit = fit_radiographs(scenario, settings, &r).map_err(|e| format!("{} (`--{}`)", e, flag(&e.field)))?;
    Ok(Some(fit))
}

/// The JSON fields every fitted command adds: the factor, what it was fitted to, the Hip–Spine
/// group with its rule, and each measurement beside the model's.
pub fn fit_json(fit: &RadiographFit, recommended_anteversion_deg: Option<f64>) -> serde_json::Map<String, serde_json::Value> {
    let group = hip_spine_group(&fit.model, fit.measured_pi_minus_ll_deg, fit.measured_delta_ss_deg);
    let mut radiographs = serde_json::Map::new();
    for c in &fit.comparisons {
        radiographs.insert(c.parameter.clone(), serde_json::json!({"measured": c.measured, "model": c.model, "residual": c.residual}));
    }
    let mut m = serde_json::Map::new();
    m.insert("fitted_stiffness_factor".into(), serde_json::json!(fit.fitted_stiffness_factor));
    m.insert("fitted_from".into(), serde_json::json!(fit.fitted_from));
    m.insert("hip_spine_group".into(), serde_json::json!(group.group));
    m.insert("hip_spine".into(), serde_json::to_value(&group).expect("plain data"));
    if let Some(a) = recommended_anteversion_deg {
        m.insert("rule_anteversion_departure_deg".into(), serde_json::json!(group.anteversion_departure_deg(a)));
    }
    m.insert("radiographs".into(), serde_json::Value::Object(radiographs));
    m.insert("sitting_lumbar_flexion_deg".into(), serde_json::json!(fit.sitting_lumbar_flexion_deg));
    m
}

/// One line for the text output.
pub fn fit_line(fit: &RadiographFit) -> String {
    let group = hip_spine_group(&fit.model, fit.measured_pi_minus_ll_deg, fit.measured_delta_ss_deg);
    let factor = match (fit.fitted_stiffness_factor, fit.fitted_from) {
        (Some(k), Some(m)) => format!("stiffness factor {k:.3} fitted to {}", if m.name() == "delta_ll" { "ΔLL" } else { "ΔSS" }),
        _ => "stiffness factor not fitted (no seated measurement)".into(),
    };
    let cmp: Vec<String> = fit
        .comparisons
        .iter()
        .map(|c| format!("{} {:.1} (model {:.1}, {:+.1})", c.parameter.trim_end_matches("_deg"), c.measured, c.model, c.residual))
        .collect();
    format!("Radiographs: {factor}; Hip–Spine group {} ({}); {}", group.group, group.rule.text, cmp.join(", "))
}
