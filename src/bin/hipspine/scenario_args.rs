//! The scenario options shared by every command that simulates a sit-to-stand.

use crate::args::Args;
use hipspine::planner::schema::{cli_help, InputSchema};
use hipspine::spine::LumbarLevel;
use hipspine::sts::{Scenario, StsSettings, Transcription};

/// The scenario options' lines of `hipspine --help`: the presets and the fused levels from the
/// schema, each number's range and default from its field.
pub fn help(schema: &InputSchema) -> String {
    let names: Vec<&str> = schema.presets.iter().map(|p| p.name.as_str()).collect();
    let mut lines = String::new();
    let mut line = String::from("                       --scenario NAME  ");
    for (i, n) in names.iter().enumerate() {
        let item = if i + 1 < names.len() { format!("{n}, ") } else { format!("{n} (default {})", names[0]) };
        if line.len() + item.len() > 100 {
            lines.push_str(line.trim_end());
            lines.push('\n');
            line = " ".repeat(40);
        }
        line.push_str(&item);
    }
    lines.push_str(&line);
    lines.push('\n');
    lines.push_str(&format!(
        "                       --fused LIST     fused levels, comma-separated, of {}\n                                        (overrides the scenario's; `none` for none)\n",
        schema.fusable_levels.join(", ")
    ));
    lines.push_str("                       (each number below overrides the scenario's)\n");
    let fields: Vec<&str> = schema.fields.iter().filter(|f| matches!(f.path, "patient" | "spine" | "motion")).map(|f| f.name).collect();
    lines.push_str(&cli_help(schema, &fields, 23));
    lines.push_str(&mesh_help(schema, 23));
    lines
}

/// The sit-to-stand settings with the command line's overrides (the seat, the mesh).
pub fn settings_from_args(args: &Args, schema: &InputSchema) -> Result<StsSettings, String> {
    let knee = args.field(schema, "sitting_knee_deg", StsSettings::default().sitting_knee_deg)?;
    let mut s = StsSettings::with_sitting_knee(knee).map_err(|e| e.to_string())?;
    s.transcription = mesh_from_args(args, schema)?;
    Ok(s)
}

/// `--mesh paper|converged` (the schema's `mesh` choice; its default, converged, when not given).
pub fn mesh_from_args(args: &Args, schema: &InputSchema) -> Result<Transcription, String> {
    let m = &schema.mesh;
    let word = args.string(m.flag).unwrap_or_else(|| m.default.to_string());
    m.parse(&word).map_err(|e| format!("`--{}` {}", m.flag, e.message))
}

/// The `--mesh` line of `hipspine --help`, from the schema.
pub fn mesh_help(schema: &InputSchema, indent: usize) -> String {
    let m = &schema.mesh;
    let mut s = format!("{}--{} {}  {} (default {})\n", " ".repeat(indent), m.flag, m.words(), m.label, m.default);
    for o in &m.options {
        s += &format!("{}  {}: {}\n", " ".repeat(indent + 2), o.name, o.label);
    }
    s
}

/// A named scenario with any of its fields overridden by the command line.
pub fn scenario_from_args(args: &Args, schema: &InputSchema) -> Result<Scenario, String> {
    let name = args.string("scenario").unwrap_or_else(|| "normal".into());
    let mut s = Scenario::named(&name).map_err(|e| format!("`--scenario`: {}", e.message))?;
    let named = s.clone();
    s.stiffness_factor = args.field(schema, "stiffness_factor", s.stiffness_factor)?;
    if let Some(list) = args.string("fused") {
        s.fused_levels.clear();
        if list.trim() != "none" && !list.trim().is_empty() {
            for item in list.split(',') {
                let level = LumbarLevel::parse_fusable("--fused", item).map_err(|e| format!("`--fused`: {}", e.message))?;
                if s.fused_levels.contains(&level) {
                    return Err(format!("`--fused`: level `{}` is listed twice", level.name()));
                }
                s.fused_levels.push(level);
            }
        }
    }
    s.height_cm = args.field(schema, "height_cm", s.height_cm)?;
    s.mass_kg = args.field(schema, "mass_kg", s.mass_kg)?;
    s.duration_s = args.field(schema, "duration_s", s.duration_s)?;
    s.segments = args.field(schema, "segments", s.segments as f64)? as usize;
    // another spine than the named one is no longer that scenario (the patient, duration and
    // grid are recorded beside the name: `motion_line`, and the JSON's `scenario_inputs`)
    // (a level listed twice is refused above, so equal lengths and containment are set equality)
    let same_fused = s.fused_levels.len() == named.fused_levels.len() && s.fused_levels.iter().all(|l| named.fused_levels.contains(l));
    if s.stiffness_factor != named.stiffness_factor || !same_fused {
        s.name = "custom".into();
    }
    s.validate().map_err(|e| e.to_string())?;
    Ok(s)
}

/// The motion's inputs in one line: what a result must be traced back to.
pub fn motion_line(sc: &Scenario) -> String {
    let fused: Vec<&str> = sc.fused_levels.iter().map(|l| l.name()).collect();
    format!(
        "sit-to-stand `{}`: stiffness ×{}, fused [{}], {} cm, {} kg, {} s, {} segments",
        sc.name,
        sc.stiffness_factor,
        fused.join(", "),
        sc.height_cm,
        sc.mass_kg,
        sc.duration_s,
        sc.segments
    )
}
