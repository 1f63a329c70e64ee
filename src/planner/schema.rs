//! # The input schema: the one description of every input
//!
//! Each input a user gives the planner (page control, CLI flag, JSON request field, URL fragment
//! key) is described ONCE, here: its name, where it sits in a [`PlanRequest`], the page section
//! that shows it, its CLI flag, unit, accepted range (or the rule relating it to another field),
//! default, step, label and help text. Beside the fields: the scenario presets, the clinical
//! reference orientation, the searched ranges, the legacy seat and the ΔSS rule.
//!
//! Who reads it (nobody else writes these facts):
//! - validation: [`InputSchema::check`] (called by `PlanRequest::validate`, `CupRequest::validate`);
//!   every error names the field, the accepted range and the value given;
//! - the CLI (src/bin/hipspine/args.rs `Args::field`, `schema_help`): each option's flag, range,
//!   default, help line and error;
//! - the page: src/wasm.rs exports [`InputSchema::current`] as `input_schema()`, and www/app.js
//!   builds every control (min, max, step, value, label, help), the presets and its constants
//!   from it at start-up (`buildControls`).
//!
//! ## How to add an input (one place, plus the struct it lives in)
//! 1. Add the field to its request struct in [`super::request`] (`PatientInput`, `SpineInput`,
//!    `MotionInput`, `CupRequest`, `ImplantInput`, or a new struct in [`PlanRequest`]), in the
//!    user's units, with its default in that struct's `Default` (the default is read from there).
//!    An optional input (absent from old requests) is `Option<f64>` with `#[serde(default)]`
//!    and [`Field::optional`] set.
//! 2. Add ONE [`Field`] to the list in [`InputSchema::current`], where the page should show it
//!    (`section`): `name` = the serde field name, `path` = where the struct sits in the request
//!    (`"patient"`, `"cup.implant"`, …), `flag` = the CLI option without `--`, `unit`, `range`
//!    (a [`Range`]: take the core module's constant if it owns one, else write the numbers here),
//!    `default`, `step`, `label`, `help`. Relations to other fields: [`Range::BelowField`] or
//!    [`Rule::NotAbove`].
//! 3. Done: the request is validated against the new entry, the page shows a control for it in
//!    its section (a new `section` needs one `<div class="fields" data-section="…">` in
//!    www/index.html), the fragment and the export carry it. A CLI command that should take it
//!    reads it with one call, `args.field(schema, "name", default)?` (the flag, its range, its
//!    error and its line in `hipspine --help` come from the entry).
//! 4. Tests: tests/schema.rs checks every entry (defaults inside ranges, the request's JSON has
//!    the field, the CLI help shows it); web-tests/schema.test.mjs compares the page's controls
//!    with the schema. Add a test of what the new input *does*, not of its bounds.

use super::request::{ImplantInput, PlanRequest, LEGACY_SITTING_KNEE_DEG};
use crate::error::InputError;
use crate::implant::category::STIFF_DELTA_SACRAL_SLOPE_DEG;
use crate::implant::geometry::{
    CUP_OPENING_RANGE_DEG, HEAD_DIAMETER_RANGE_MM, NECK_SHAFT_ANGLE_RANGE_DEG, STEM_ADDUCTION_RANGE_DEG, STEM_ANTEVERSION_RANGE_DEG,
    STEM_FLEXION_RANGE_DEG,
};
use crate::implant::optimise::{ANTEVERSION_SEARCH_RANGE_DEG, TWO_ANGLE_INCLINATION_RANGE_DEG};
use crate::implant::orientation::{ANTEVERSION_RANGE_DEG, INCLINATION_RANGE_DEG};
use crate::implant::scan::{LEWINNEK_ANTEVERSION_RANGE_DEG, LEWINNEK_INCLINATION_RANGE_DEG};
use crate::model::{HEIGHT_RANGE_CM, MASS_RANGE_KG};
use crate::spine::{LumbarLevel, STIFFNESS_RANGE};
use crate::sts::scenario::{DURATION_RANGE_S, SITTING_KNEE_RANGE_DEG};
use crate::sts::{Scenario, SCENARIO_NAMES, SEGMENTS_RANGE};
use serde_json::Value;

/// The accepted values of one field.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Range {
    /// `min ≤ value ≤ max`.
    Closed { min: f64, max: f64 },
    /// `min < value < ` the value of `field` (e.g. the neck is thinner than the head).
    BelowField { min: f64, field: &'static str },
}

/// A rule between two fields, checked once both are in their ranges.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Rule {
    /// This field must not be above `field`; a violation is reported under `error_field` (the
    /// pair's name: both ends are in range, so the pair is wrong, not one end).
    NotAbove { field: &'static str, error_field: &'static str, label: &'static str },
}

/// How the page shows a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Control {
    Number,
    /// A slider (its value is shown beside the label).
    Range,
}

/// One input field.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Field {
    /// The request's field name: JSON key, page control id, fragment key, error field.
    pub name: &'static str,
    /// The object of [`PlanRequest`] holding it, dotted (`"cup.implant"`).
    pub path: &'static str,
    /// The page section showing it (a `data-section` of www/index.html).
    pub section: &'static str,
    /// The CLI option without `--` (fields sharing one flag are given as `LO,HI`).
    pub flag: &'static str,
    /// `"deg"`, `"mm"`, `"cm"`, `"kg"`, `"s"` or `""` (as the errors print it).
    pub unit: &'static str,
    pub range: Range,
    pub rule: Option<Rule>,
    /// Whole numbers only.
    pub integer: bool,
    /// May be absent (`null`) in a request.
    pub optional: bool,
    pub default: f64,
    pub step: f64,
    pub control: Control,
    /// What a clinician reads ("Head diameter (mm)").
    pub label: &'static str,
    /// One sentence or two under the control and in `hipspine --help` (may be empty).
    pub help: String,
}

/// A scenario preset of the page and the CLI (`--scenario NAME`): the paper's Table 10.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Preset {
    pub name: String,
    pub label: String,
    pub stiffness_factor: f64,
    pub fused: Vec<String>,
}

/// A cup orientation in degrees (radiographic, Murray 1993).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct OrientationDeg {
    pub inclination_deg: f64,
    pub anteversion_deg: f64,
}

/// The ranges the optimiser and the Lewinnek check search (°).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SearchedRanges {
    /// βAnt of Eq. (11), for the recommendation and the two-angle optimum.
    pub anteversion_deg: (f64, f64),
    /// βInc of the two-angle optimum (the Lewinnek zone's inclination).
    pub two_angle_inclination_deg: (f64, f64),
    pub lewinnek_inclination_deg: (f64, f64),
    pub lewinnek_anteversion_deg: (f64, f64),
}

/// Everything about the inputs, in one value (exported to the page as `input_schema()`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct InputSchema {
    /// The numeric fields, in the page's order.
    pub fields: Vec<Field>,
    /// The levels that can be fused (`fused` in the request, `--fused` on the CLI).
    pub fusable_levels: Vec<&'static str>,
    pub presets: Vec<Preset>,
    /// Vigdorchik et al.'s normal-spine recommendation: the page's and the CLI's "clinical" cup.
    pub clinical: OrientationDeg,
    pub searched: SearchedRanges,
    /// The seat of a request or link written before the seat was an input (knee flexion, °).
    pub legacy_sitting_knee_deg: f64,
    /// ΔSS below which a spine counts as stiff (Fig. 14), °.
    pub stiff_delta_ss_deg: f64,
    /// The chosen set of activities (`activities.chosen`, `--activities`), docs/activities.md.
    pub activities: super::schema_activity::ActivityChoices,
    /// The placement-error inputs (not part of a plan request; src/planner/schema_placement.rs).
    pub placement: super::schema_placement::PlacementSchema,
    /// The transcription of the motion (`motion.mesh`, `--mesh`), src/planner/schema_mesh.rs.
    pub mesh: super::schema_mesh::MeshChoices,
}

fn closed((min, max): (f64, f64)) -> Range {
    Range::Closed { min, max }
}

/// Table 10's scenario name in the page's words ("Fusion S1–L5–L4", "Stiff ×1.5").
fn preset_label(s: &Scenario) -> String {
    let levels = |rest: &str| rest.replace('-', "–");
    match s.name.as_str() {
        "normal" => "Normal".into(),
        "stiff" => format!("Stiff ×{}", s.stiffness_factor),
        n => match (n.strip_prefix("fusion-"), n.strip_prefix("fused-stiff-")) {
            (Some(rest), _) => format!("Fusion {}", levels(rest)),
            (_, Some(rest)) => format!("Fused + stiff {}", levels(rest)),
            _ => n.to_string(),
        },
    }
}

impl InputSchema {
    /// The schema of this build: every input of [`PlanRequest`].
    pub fn current() -> InputSchema {
        let d = PlanRequest::default();
        let im = ImplantInput::default();
        let stiff = Scenario::named("stiff").expect("a Table 10 name");
        let deg = "deg";
        let f = Field::number;
        let mut fields = vec![
            f("height_cm", "patient", "patient", "height-cm", "cm", closed(HEIGHT_RANGE_CM), d.patient.height_cm, 1.0, "Height (cm)"),
            f("mass_kg", "patient", "patient", "mass-kg", "kg", closed(MASS_RANGE_KG), d.patient.mass_kg, 0.01, "Body mass (kg)"),
            Field {
                control: Control::Range,
                help: format!(
                    "{} = normal (paper Table 2), {} = anatomically stiff (Table 6); multiplies ligament and disc stiffness.",
                    d.spine.stiffness_factor, stiff.stiffness_factor
                ),
                ..f("stiffness_factor", "spine", "spine", "stiffness", "", closed(STIFFNESS_RANGE), d.spine.stiffness_factor, 0.05, "Spinal stiffness factor")
            },
            f("cup_inclination_deg", "cup", "cup-manual", "inclination", deg, closed(INCLINATION_RANGE_DEG), d.cup.cup_inclination_deg, 0.5, "Inclination (°)"),
            f("cup_anteversion_deg", "cup", "cup-manual", "anteversion", deg, closed(ANTEVERSION_RANGE_DEG), d.cup.cup_anteversion_deg, 0.5, "Anteversion (°)"),
            Field {
                rule: Some(Rule::NotAbove { field: "inclination_max_deg", error_field: "inclination_range", label: "Inclination range" }),
                ..f("inclination_min_deg", "cup", "cup-range", "inclination-range", deg, closed(INCLINATION_RANGE_DEG), d.cup.inclination_min_deg, 0.5, "Inclination range from (°)")
            },
            f("inclination_max_deg", "cup", "cup-range", "inclination-range", deg, closed(INCLINATION_RANGE_DEG), d.cup.inclination_max_deg, 0.5, "Inclination range to (°)"),
            f("head_diameter_mm", "cup.implant", "implant", "head-mm", "mm", closed(HEAD_DIAMETER_RANGE_MM), im.head_diameter_mm, 1.0, "Head diameter (mm)"),
            f("neck_diameter_mm", "cup.implant", "implant", "neck-mm", "mm", Range::BelowField { min: 0.0, field: "head_diameter_mm" }, im.neck_diameter_mm, 0.5, "Neck diameter (mm)"),
            f("cup_opening_deg", "cup.implant", "implant", "cup-opening", deg, closed(CUP_OPENING_RANGE_DEG), im.cup_opening_deg, 1.0, "Cup opening (°)"),
            f("neck_shaft_angle_deg", "cup.implant", "implant", "neck-shaft", deg, closed(NECK_SHAFT_ANGLE_RANGE_DEG), im.neck_shaft_angle_deg, 1.0, "Neck–shaft angle (°)"),
            f("stem_anteversion_deg", "cup.implant", "implant", "stem-anteversion", deg, closed(STEM_ANTEVERSION_RANGE_DEG), im.stem_anteversion_deg, 1.0, "Stem anteversion (°)"),
            f("stem_flexion_deg", "cup.implant", "implant", "stem-flexion", deg, closed(STEM_FLEXION_RANGE_DEG), im.stem_flexion_deg, 0.5, "Stem flexion (°)"),
            f("stem_adduction_deg", "cup.implant", "implant", "stem-adduction", deg, closed(STEM_ADDUCTION_RANGE_DEG), im.stem_adduction_deg, 0.5, "Stem adduction (°)"),
            Field {
                help: format!(
                    "Time from seat to standing; {} s is the paper's. It moves the answer strongly: a slower rise leans further forward (normal spine: 1.0 s → peak hip flexion 81°, anteversion 20°; 3.0 s → 120°, 37°; `hipspine optimize-cup --duration-s T` prints them). Use the patient's own rising time if it is known.",
                    d.motion.duration_s
                ),
                ..f("duration_s", "motion", "motion", "duration-s", "s", closed(DURATION_RANGE_S), d.motion.duration_s, 0.1, "Duration (s)")
            },
            Field {
                help: format!(
                    "{}°: the knee range of the paper's sit-to-stand (its Table 8; its stool gave \"about 90°\"); {}°: thigh horizontal (the seat of requests and links made before the seat was an input). A higher chair is a smaller angle and needs less hip flexion to rise; the recommended anteversion moves by about 5° per 10°. The chair sets the knee only: the sitting pelvic tilt comes from the spine's passive stiffness (less reclined for a stiff or fused spine) and the standing tilt is the model's, whatever the chair or the patient's size.",
                    d.motion.sitting_knee_deg, LEGACY_SITTING_KNEE_DEG
                ),
                ..f("sitting_knee_deg", "motion", "motion", "sitting-knee", deg, closed(SITTING_KNEE_RANGE_DEG), d.motion.sitting_knee_deg, 1.0, "Seat: knee angle seated (°)")
            },
            Field {
                integer: true,
                help: format!(
                    "More segments: a finer solution, slower. The default {} leaves the peak hip flexion about 3° low and the anteversion about 1° low against 50 segments; below 20 the motion is too coarse to plan with (`hipspine convergence` shows where results stop changing).",
                    d.motion.segments
                ),
                ..f("segments", "motion", "advanced", "grid", "", closed((SEGMENTS_RANGE.0 as f64, SEGMENTS_RANGE.1 as f64)), d.motion.segments, 1.0, "Grid segments")
            },
        ];
        fields.extend(super::schema_radiograph::radiograph_fields());
        fields.extend(super::schema_activity::activity_fields());
        let presets = SCENARIO_NAMES
            .iter()
            .map(|n| {
                let s = Scenario::named(n).expect("a Table 10 name");
                Preset {
                    label: preset_label(&s),
                    name: s.name.clone(),
                    stiffness_factor: s.stiffness_factor,
                    fused: s.fused_levels.iter().map(|l| l.name().to_string()).collect(),
                }
            })
            .collect();
        InputSchema {
            fields,
            fusable_levels: LumbarLevel::FUSABLE.iter().map(|l| l.name()).collect(),
            presets,
            clinical: OrientationDeg {
                inclination_deg: super::request::CLINICAL_INCLINATION_DEG,
                anteversion_deg: super::request::CLINICAL_ANTEVERSION_DEG,
            },
            searched: SearchedRanges {
                anteversion_deg: ANTEVERSION_SEARCH_RANGE_DEG,
                two_angle_inclination_deg: TWO_ANGLE_INCLINATION_RANGE_DEG,
                lewinnek_inclination_deg: LEWINNEK_INCLINATION_RANGE_DEG,
                lewinnek_anteversion_deg: LEWINNEK_ANTEVERSION_RANGE_DEG,
            },
            legacy_sitting_knee_deg: LEGACY_SITTING_KNEE_DEG,
            stiff_delta_ss_deg: STIFF_DELTA_SACRAL_SLOPE_DEG,
            activities: super::schema_activity::activity_choices(),
            placement: super::schema_placement::placement_schema(),
            mesh: super::schema_mesh::mesh_choices(),
        }
    }

    /// The field called `name`.
    pub fn field(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// Checks every field of the schema found in `value`, a JSON request or the part of one at
    /// `at` (`""`: a whole [`PlanRequest`]; `"cup"`: a `CupRequest`; `"cup.implant"`: an
    /// `ImplantInput`). Field by field in the schema's order, then the rules between fields.
    pub fn check(&self, value: &Value, at: &str) -> Result<(), InputError> {
        let fields: Vec<&Field> = self.fields.iter().filter(|f| within(f.path, at)).collect();
        let get = |name: &str| -> Option<f64> {
            let f = self.field(name)?;
            lookup(value, relative(f.path, at)?, f.name)
        };
        for f in &fields {
            let Some(rel) = relative(f.path, at) else { continue };
            let Some(slot) = object_at(value, rel).and_then(|o| o.get(f.name)) else { continue };
            if slot.is_null() && f.optional {
                continue;
            }
            // JSON has no NaN: serde writes a non-finite number as null
            let v = slot.as_f64().unwrap_or(f64::NAN);
            f.check(v, &get)?;
        }
        for f in &fields {
            if let Some(Rule::NotAbove { field, error_field, .. }) = &f.rule {
                if let (Some(a), Some(b)) = (get(f.name), get(field)) {
                    if a.is_finite() && b.is_finite() && a > b {
                        let (la, lb) = (self.label_word(f.name), self.label_word(field));
                        return Err(InputError::new(*error_field, format!("{la} ({a}{u}) must not be above {lb} ({b}{u})", u = symbol(f.unit))));
                    }
                }
            }
        }
        Ok(())
    }

    /// The last word(s) of a paired field's label ("from", "to") as the pair's message says it.
    fn label_word(&self, name: &str) -> String {
        let label = self.field(name).map(|f| f.label).unwrap_or(name);
        let label = label.split(" (").next().unwrap_or(label);
        label.rsplit(' ').next().unwrap_or(label).to_string()
    }
}

/// The unit as printed after a number in the page's and the CLI's words (`°`, ` mm`).
pub fn symbol(unit: &str) -> String {
    match unit {
        "" => String::new(),
        "deg" => "°".into(),
        u => format!(" {u}"),
    }
}

impl Field {
    /// A number field with no rule to another field, not whole-numbers-only, not optional, shown
    /// as a number box, with no help text: what every field starts from (its part of the schema
    /// sets the rest).
    #[allow(clippy::too_many_arguments)]
    pub fn number(
        name: &'static str,
        path: &'static str,
        section: &'static str,
        flag: &'static str,
        unit: &'static str,
        range: Range,
        default: f64,
        step: f64,
        label: &'static str,
    ) -> Field {
        Field {
            name,
            path,
            section,
            flag,
            unit,
            range,
            rule: None,
            integer: false,
            optional: false,
            default,
            step,
            control: Control::Number,
            label,
            help: String::new(),
        }
    }

    /// The accepted values in words, the unit written `unit` after a number and another field
    /// called `other_name` with its current value `other`: "between 22 and 40 mm", "greater
    /// than 0 and less than head_diameter_mm (28 mm)".
    fn accepted_text(&self, unit: &str, other_name: &str, other: Option<f64>) -> String {
        match &self.range {
            Range::Closed { min, max } if self.integer => format!("a whole number between {min} and {max}"),
            Range::Closed { min, max } => format!("between {min} and {max}{unit}"),
            Range::BelowField { min, .. } => match other {
                Some(v) => format!("greater than {min} and less than {other_name} ({v}{unit})"),
                None => format!("greater than {min} and less than {other_name}"),
            },
        }
    }

    fn other_field(&self) -> Option<&'static str> {
        match &self.range {
            Range::BelowField { field, .. } => Some(field),
            Range::Closed { .. } => None,
        }
    }

    fn in_range(&self, v: f64, other: Option<f64>) -> bool {
        v.is_finite()
            && (!self.integer || v.fract() == 0.0)
            && match &self.range {
                Range::Closed { min, max } => v >= *min && v <= *max,
                Range::BelowField { min, .. } => v > *min && other.map(|h| v < h).unwrap_or(true),
            }
    }

    /// Checks one value: finite, in range, whole if it must be. The error names the field, the
    /// accepted range and the value given. `other` gives another field's current value.
    pub fn check(&self, v: f64, other: &dyn Fn(&str) -> Option<f64>) -> Result<(), InputError> {
        let o = self.other_field().and_then(other);
        if self.in_range(v, o) {
            Ok(())
        } else {
            let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
            let accepted = self.accepted_text(&unit, self.other_field().unwrap_or(""), o);
            Err(InputError::new(self.name, format!("must be {accepted}, got {v}")))
        }
    }

    /// `(min, max)` for display and for the page's control (`max` of a [`Range::BelowField`] is
    /// the other field's top, the widest it can be).
    pub fn bounds(&self, schema: &InputSchema) -> (f64, f64) {
        match &self.range {
            Range::Closed { min, max } => (*min, *max),
            Range::BelowField { min, field } => (*min, schema.field(field).map(|f| f.bounds(schema).1).unwrap_or(f64::INFINITY)),
        }
    }

    /// The value of `--flag` as typed on the command line, checked against this field; the
    /// error, as the CLI prints it, names the option, the accepted values and what was typed.
    /// `other` gives another field's value (the neck's head).
    pub fn parse_cli(&self, text: &str, schema: &InputSchema, other: &dyn Fn(&str) -> Option<f64>) -> Result<f64, String> {
        let o = self.other_field().and_then(other);
        let other_name = self.other_field().and_then(|n| schema.field(n)).map(|f| format!("`--{}`", f.flag)).unwrap_or_default();
        let accepted = self.accepted_text(&symbol(self.unit), &other_name, o);
        match text.trim().parse::<f64>() {
            Ok(v) if self.in_range(v, o) => Ok(v),
            Ok(_) => Err(format!("`--{}` must be {accepted}, got {text}", self.flag)),
            Err(_) => Err(format!("`--{}` must be a number {}, got `{text}`", self.flag, accepted.trim_start_matches("a whole number "))),
        }
    }

    /// The accepted values for `hipspine --help` ("22 … 40 mm", "< `--head-mm`").
    fn help_range(&self, schema: &InputSchema) -> String {
        match &self.range {
            Range::Closed { min, max } => format!("{min} … {max}{}", symbol(self.unit)),
            Range::BelowField { min, field } => {
                let flag = schema.field(field).map(|f| f.flag).unwrap_or(field);
                format!("{min}{} < X < --{flag}", symbol(self.unit))
            }
        }
    }
}

/// The lines of `hipspine --help` for the fields called `names` (in that order; fields sharing a
/// flag make one `LO,HI` line), indented by `indent` spaces:
/// `--flag X  label: min … max unit (default d)` and the field's help, wrapped.
pub fn cli_help(schema: &InputSchema, names: &[&str], indent: usize) -> String {
    let pad = " ".repeat(indent);
    let mut out = String::new();
    let mut done: Vec<&str> = Vec::new();
    for name in names {
        let Some(f) = schema.field(name) else { continue };
        if done.contains(&f.flag) {
            continue;
        }
        done.push(f.flag);
        let pair: Vec<&Field> = schema.fields.iter().filter(|g| g.flag == f.flag).collect();
        let label = f.label.split(" (").next().unwrap_or(f.label);
        let line = if pair.len() == 2 {
            let label = label.rsplit_once(' ').map(|(a, _)| a).unwrap_or(label);
            format!(
                "--{} LO,HI  {label}: {}, LO ≤ HI (default {},{})",
                f.flag,
                f.help_range(schema),
                pair[0].default,
                pair[1].default
            )
        } else {
            let meta = if f.integer { "N" } else { "X" };
            let default = if f.optional { format!("optional; the model's {} when not given", f.default) } else { format!("default {}", f.default) };
            format!("--{} {meta}  {label}: {} ({default})", f.flag, f.help_range(schema))
        };
        out.push_str(&pad);
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// Whether an object at `path` lies inside the part of the request at `at`.
fn within(path: &str, at: &str) -> bool {
    at.is_empty() || path == at || path.starts_with(&format!("{at}."))
}

/// `path` relative to `at` (`None` when outside).
fn relative<'a>(path: &'a str, at: &str) -> Option<&'a str> {
    if at.is_empty() {
        Some(path)
    } else if path == at {
        Some("")
    } else {
        path.strip_prefix(at).and_then(|r| r.strip_prefix('.'))
    }
}

fn object_at<'a>(value: &'a Value, rel: &str) -> Option<&'a serde_json::Map<String, Value>> {
    let mut v = value;
    for key in rel.split('.').filter(|k| !k.is_empty()) {
        v = v.get(key)?;
    }
    v.as_object()
}

fn lookup(value: &Value, rel: &str, name: &str) -> Option<f64> {
    object_at(value, rel)?.get(name).map(|v| v.as_f64().unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_inside_and_outside_a_part() {
        assert_eq!(relative("cup.implant", ""), Some("cup.implant"));
        assert_eq!(relative("cup.implant", "cup"), Some("implant"));
        assert_eq!(relative("cup.implant", "cup.implant"), Some(""));
        assert_eq!(relative("patient", "cup"), None);
        assert!(!within("cupboard", "cup"));
    }

    #[test]
    fn preset_labels_read_as_the_paper_names_them() {
        let s = InputSchema::current();
        let labels: Vec<&str> = s.presets.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(labels[0], "Normal");
        assert_eq!(labels[1], "Stiff ×1.5");
        assert_eq!(labels[2], "Fusion S1–L5–L4");
        assert_eq!(labels[7], "Fused + stiff S1–L5–L4");
    }
}
