//! The implant options shared by `aid`, `optimize-cup`, `lewinnek` and `table10` (paper Table 9).

use crate::args::Args;
use hipspine::implant::geometry::{
    CUP_OPENING_RANGE_DEG, HEAD_DIAMETER_RANGE_MM, NECK_SHAFT_ANGLE_RANGE_DEG, STEM_ADDUCTION_RANGE_DEG, STEM_ANTEVERSION_RANGE_DEG,
    STEM_FLEXION_RANGE_DEG,
};
use hipspine::implant::Implant;
use hipspine::planner::ImplantInput;

pub const HELP: &str = "                     Implant options of aid, optimize-cup, lewinnek, table10 (default Table 9):
                       --head-mm D 22 … 40 (28)   --neck-mm D < head (12)   --cup-opening D 140 … 200° (180)
                       --neck-shaft D 110 … 150° (130)   --stem-flexion D −15 … 15° (3)
                       --stem-adduction D −15 … 15° (5)  --stem-anteversion D −30 … 45° (15)
";

/// The implant with the command line's overrides; every error names the flag and its range.
pub fn implant_from_args(args: &Args) -> Result<Implant, String> {
    let d = Implant::default();
    // An option not given keeps the default's exact value (no degree round trip).
    let deg = |name: &str, default_rad: f64, range: (f64, f64)| -> Result<f64, String> {
        match args.string(name) {
            None => Ok(default_rad),
            Some(_) => Ok(args.number(name, 0.0, range.0, range.1, "°")?.to_radians()),
        }
    };
    let head = args.number("head-mm", d.head_diameter_mm, HEAD_DIAMETER_RANGE_MM.0, HEAD_DIAMETER_RANGE_MM.1, "mm")?;
    let neck_error = |given: &str| format!("`--neck-mm` must be greater than 0 and less than the head ({head} mm), got {given}");
    let neck = match args.string("neck-mm") {
        None => d.neck_diameter_mm,
        Some(s) => match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 && v < head => v,
            _ => return Err(neck_error(&s)),
        },
    };
    let implant = Implant {
        head_diameter_mm: head,
        neck_diameter_mm: neck,
        cup_opening_rad: deg("cup-opening", d.cup_opening_rad, CUP_OPENING_RANGE_DEG)?,
        neck_shaft_angle_rad: deg("neck-shaft", d.neck_shaft_angle_rad, NECK_SHAFT_ANGLE_RANGE_DEG)?,
        stem_flexion_rad: deg("stem-flexion", d.stem_flexion_rad, STEM_FLEXION_RANGE_DEG)?,
        stem_adduction_rad: deg("stem-adduction", d.stem_adduction_rad, STEM_ADDUCTION_RANGE_DEG)?,
        stem_anteversion_rad: deg("stem-anteversion", d.stem_anteversion_rad, STEM_ANTEVERSION_RANGE_DEG)?,
    };
    // Every range above is the implant's own, so this only confirms them.
    implant.validate().map_err(|e| e.to_string())?;
    Ok(implant)
}

/// The implant as the user gave it (mm, degrees), for the JSON of every cup command.
pub fn implant_json(implant: &Implant) -> serde_json::Value {
    serde_json::to_value(ImplantInput::from_implant(implant)).expect("plain numbers serialise")
}

/// One line naming the implant and the seat, printed above every cup command's text output.
pub fn inputs_line(implant: &Implant, sitting_knee_deg: f64) -> String {
    let i = ImplantInput::from_implant(implant);
    format!(
        "Inputs: seat knee {sitting_knee_deg}°; implant head {} mm, neck {} mm, cup opening {}°, neck–shaft {}°, stem flexion {}°, adduction {}°, anteversion {}°{}",
        i.head_diameter_mm,
        i.neck_diameter_mm,
        i.cup_opening_deg,
        i.neck_shaft_angle_deg,
        i.stem_flexion_deg,
        i.stem_adduction_deg,
        i.stem_anteversion_deg,
        if *implant == Implant::default() { " (Table 9, stem 15°)" } else { "" }
    )
}

