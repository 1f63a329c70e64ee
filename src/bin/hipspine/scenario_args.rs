//! The scenario options shared by every command that simulates a sit-to-stand.

use crate::args::Args;
use hipspine::spine::LumbarLevel;
use hipspine::sts::{Scenario, StsSettings};

pub const HELP: &str = "                       --scenario NAME  normal, stiff, fusion-S1-L5-L4, fusion-L5-L4-L3,
                                        fusion-L4-L3-L2, fusion-S1-L5, fusion-L3-L2,
                                        fused-stiff-S1-L5-L4 (default normal)
                       --stiffness F    stiffness factor 1.0 … 3.0 (overrides the scenario's)
                       --fused LIST     fused levels, e.g. S1-L5,L5-L4 (overrides; `none` for none)
                       --height-cm H    100 … 230 (default 176)   --mass-kg M   20 … 250 (default 61.62)
                       --duration-s T   0.8 … 4.0 (default 1.6)   --grid N      segments 8 … 200
                       --sitting-knee D knee flexion when seated, 60 … 120° (default 95: the
                                        paper's Table 8; a higher seat is a smaller angle)
";

/// The sit-to-stand settings with the command line's overrides (the seat).
pub fn settings_from_args(args: &Args) -> Result<StsSettings, String> {
    let knee = args.number("sitting-knee", StsSettings::default().sitting_knee_deg, 60.0, 120.0, "°")?;
    StsSettings::with_sitting_knee(knee).map_err(|e| e.to_string())
}

/// A named scenario with any of its fields overridden by the command line.
pub fn scenario_from_args(args: &Args) -> Result<Scenario, String> {
    let name = args.string("scenario").unwrap_or_else(|| "normal".into());
    let mut s = Scenario::named(&name).map_err(|e| format!("`--scenario`: {}", e.message))?;
    let named = s.clone();
    if args.string("stiffness").is_some() {
        s.stiffness_factor = args.number("stiffness", 1.0, 1.0, 3.0, "")?;
    }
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
    s.height_cm = args.number("height-cm", s.height_cm, 100.0, 230.0, "cm")?;
    s.mass_kg = args.number("mass-kg", s.mass_kg, 20.0, 250.0, "kg")?;
    s.duration_s = args.number("duration-s", s.duration_s, 0.8, 4.0, "s")?;
    s.segments = args.integer("grid", s.segments, 8, 200)?;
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
