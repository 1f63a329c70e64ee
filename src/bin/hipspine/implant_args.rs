//! The implant options shared by `aid`, `optimize-cup`, `lewinnek` and `table10` (paper Table 9).

use crate::args::Args;
use hipspine::implant::geometry::{
    CUP_OPENING_RANGE_DEG, HEAD_DIAMETER_RANGE_MM, NECK_SHAFT_ANGLE_RANGE_DEG, STEM_ADDUCTION_RANGE_DEG, STEM_ANTEVERSION_RANGE_DEG,
    STEM_FLEXION_RANGE_DEG,
};
use hipspine::implant::Implant;

pub const HELP: &str = "                     Implant options of aid, optimize-cup, lewinnek, table10 (default Table 9):
                       --head-mm D 22 … 40 (28)   --neck-mm D < head (12)   --cup-opening D 140 … 200° (180)
                       --neck-shaft D 110 … 150° (130)   --stem-flexion D −15 … 15° (3)
                       --stem-adduction D −15 … 15° (5)  --stem-anteversion D −30 … 45° (15)
";

/// The implant with the command line's overrides; every error names the flag and its range.
pub fn implant_from_args(args: &Args) -> Result<Implant, String> {
    let d = Implant::default();
    let deg = |name: &str, default_rad: f64, range: (f64, f64)| -> Result<f64, String> {
        Ok(args.number(name, default_rad.to_degrees(), range.0, range.1, "°")?.to_radians())
    };
    let head = args.number("head-mm", d.head_diameter_mm, HEAD_DIAMETER_RANGE_MM.0, HEAD_DIAMETER_RANGE_MM.1, "mm")?;
    let neck = args.number("neck-mm", d.neck_diameter_mm, 0.0, HEAD_DIAMETER_RANGE_MM.1, "mm")?;
    let implant = Implant {
        head_diameter_mm: head,
        neck_diameter_mm: neck,
        cup_opening_rad: deg("cup-opening", d.cup_opening_rad, CUP_OPENING_RANGE_DEG)?,
        neck_shaft_angle_rad: deg("neck-shaft", d.neck_shaft_angle_rad, NECK_SHAFT_ANGLE_RANGE_DEG)?,
        stem_flexion_rad: deg("stem-flexion", d.stem_flexion_rad, STEM_FLEXION_RANGE_DEG)?,
        stem_adduction_rad: deg("stem-adduction", d.stem_adduction_rad, STEM_ADDUCTION_RANGE_DEG)?,
        stem_anteversion_rad: deg("stem-anteversion", d.stem_anteversion_rad, STEM_ANTEVERSION_RANGE_DEG)?,
    };
    // The ranges above are the implant's own; what is left is the neck against the head.
    implant.validate().map_err(|e| match e.field.as_str() {
        "neck_diameter_mm" => format!("`--neck-mm` must be greater than 0 and less than the head ({head} mm), got {neck}"),
        _ => e.to_string(),
    })?;
    Ok(implant)
}
