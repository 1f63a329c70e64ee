//! The placement-error inputs (#15) on the one schema: the cup's and the stem's error under a
//! placement technique and the percentile of the margin ([`crate::implant::PlacementRequest`]).
//!
//! They are not part of a [`super::PlanRequest`]: the page asks for the placement analysis after
//! a plan is drawn (www/placement.js), the CLI reads them for `aid` and `optimize-cup`. So they sit
//! in [`InputSchema::placement`], not in [`InputSchema::fields`] (whose every entry is a control
//! of the plan request). Each [`Field`]'s `path` is where it sits in a `PlacementRequest`
//! (`"error"` or `""`), its range the core's constant (src/implant/placement.rs, which validates
//! with the same constants), its default the freehand preset's. Readers: the CLI's flags, help
//! and errors (src/bin/hipspine/placement_args.rs), the page's technique panel (SDs shown and
//! editable), tests/schema_placement.rs.

use super::schema::{cli_help, Field, InputSchema, Range};
use crate::error::InputError;
use crate::implant::placement::{
    PlacementError, Technique, BIAS_RANGE_DEG, CORRELATION_RANGE, DEFAULT_PERCENTILE_PCT, PERCENTILE_RANGE_PCT, SD_ANTEVERSION_RANGE_DEG,
    SD_INCLINATION_RANGE_DEG, SD_STEM_RANGE_DEG, TECHNIQUE_NAMES,
};
use crate::implant::PlacementRequest;

/// The placement-error part of the schema.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PlacementSchema {
    /// The numeric inputs, in the page's order (`path` relative to a `PlacementRequest`).
    pub fields: Vec<Field>,
    /// Every technique with its preset (`--technique NAME`, the page's selector), in order.
    pub techniques: Vec<(Technique, PlacementError)>,
    /// The technique the page starts with.
    pub default_technique: Technique,
}

/// The placement inputs.
pub(super) fn placement_schema() -> PlacementSchema {
    let preset = PlacementRequest::default();
    let e = &preset.error;
    let f = |(name, flag, (min, max), default, label, help): (&'static str, &'static str, (f64, f64), f64, &'static str, &str)| Field {
        help: help.to_string(),
        ..Field::number(name, "error", "placement", flag, "deg", Range::Closed { min, max }, default, 0.1, label)
    };
    PlacementSchema {
        fields: vec![
            f(("sd_inclination_deg", "sd-inclination", SD_INCLINATION_RANGE_DEG, e.sd_inclination_deg, "SD inclination (°)", "Scatter of the achieved radiographic inclination about the plan.")),
            f(("sd_anteversion_deg", "sd-anteversion", SD_ANTEVERSION_RANGE_DEG, e.sd_anteversion_deg, "SD anteversion (°)", "Scatter of the achieved radiographic anteversion about the plan.")),
            f(("sd_stem_deg", "sd-stem", SD_STEM_RANGE_DEG, e.sd_stem_deg, "SD stem anteversion (°)", "Scatter of the stem's anteversion (cup first); 0 when the femur is prepared first.")),
            f(("bias_inclination_deg", "bias-inclination", BIAS_RANGE_DEG, e.bias_inclination_deg, "Bias inclination (°)", "Mean error, achieved − planned (a surgeon's or a setup's own).")),
            f(("bias_anteversion_deg", "bias-anteversion", BIAS_RANGE_DEG, e.bias_anteversion_deg, "Bias anteversion (°)", "Mean error, achieved − planned.")),
            Field { unit: "", step: 0.05, ..f(("correlation", "correlation", CORRELATION_RANGE, e.correlation, "Correlation", "Correlation of the inclination and anteversion errors.")) },
            Field {
                path: "",
                unit: "%",
                step: 0.5,
                ..f(("percentile_pct", "percentile", PERCENTILE_RANGE_PCT, DEFAULT_PERCENTILE_PCT, "Margin percentile (%)", "The AID margin that this % of placements fall below."))
            },
        ],
        techniques: [Technique::Freehand, Technique::Navigation, Technique::Robotic, Technique::Custom].iter().map(|&t| (t, t.preset())).collect(),
        default_technique: preset.technique,
    }
}

impl PlacementSchema {
    /// The field called `name`.
    pub fn field(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// Checks every field of a placement request against its entry; the error names the field.
    pub fn check(&self, request: &PlacementRequest) -> Result<(), InputError> {
        for f in &self.fields {
            f.check(value_of(request, f.name), &|_| None)?;
        }
        Ok(())
    }
}

/// The value of the field `name` in `request`.
pub fn value_of(request: &PlacementRequest, name: &str) -> f64 {
    let e = &request.error;
    match name {
        "sd_inclination_deg" => e.sd_inclination_deg,
        "sd_anteversion_deg" => e.sd_anteversion_deg,
        "sd_stem_deg" => e.sd_stem_deg,
        "bias_inclination_deg" => e.bias_inclination_deg,
        "bias_anteversion_deg" => e.bias_anteversion_deg,
        "correlation" => e.correlation,
        "percentile_pct" => request.percentile_pct,
        _ => panic!("`{name}` is not a placement input"),
    }
}

/// Sets the field `name` of `request` to `v`.
pub fn set_value(request: &mut PlacementRequest, name: &str, v: f64) {
    let e = &mut request.error;
    let slot = match name {
        "sd_inclination_deg" => &mut e.sd_inclination_deg,
        "sd_anteversion_deg" => &mut e.sd_anteversion_deg,
        "sd_stem_deg" => &mut e.sd_stem_deg,
        "bias_inclination_deg" => &mut e.bias_inclination_deg,
        "bias_anteversion_deg" => &mut e.bias_anteversion_deg,
        "correlation" => &mut e.correlation,
        "percentile_pct" => &mut request.percentile_pct,
        _ => panic!("`{name}` is not a placement input"),
    };
    *slot = v;
}

/// The placement lines of `hipspine --help`, indented by `indent` spaces: `--technique` and one
/// line per field (flag, range, default), from the entries.
pub fn placement_cli_help(schema: &InputSchema, indent: usize) -> String {
    let pad = " ".repeat(indent);
    let p = &schema.placement;
    let mut out = format!(
        "{pad}--technique T  {}: each a published cup error (docs/implant.md, \"Placement error\"); custom starts at 0\n",
        TECHNIQUE_NAMES.join(" | ")
    );
    let only = InputSchema { fields: p.fields.clone(), ..schema.clone() };
    let names: Vec<&str> = p.fields.iter().map(|f| f.name).collect();
    out.push_str(&cli_help(&only, &names, indent + 2));
    out.push_str(&format!("{pad}  (each overrides the technique's value; the defaults shown are {}'s)\n", p.default_technique.name()));
    out
}
