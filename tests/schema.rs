//! The input schema (src/planner/schema.rs) is what the validation, the CLI's options, help and
//! errors follow; a changed range changes all three with no other edit.
#![cfg(not(target_arch = "wasm32"))]

use hipspine::implant::Implant;
use hipspine::planner::schema::{cli_help, InputSchema, Range};
use hipspine::planner::{ImplantInput, PlanRequest};
use std::process::Command;

fn hipspine(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

/// `request` with the schema field `name` set to `v` (through the request's JSON, as the page sends it).
fn with_value(request: &PlanRequest, schema: &InputSchema, name: &str, v: f64) -> PlanRequest {
    let f = schema.field(name).unwrap();
    let mut json = serde_json::to_value(request).unwrap();
    let mut obj = &mut json;
    for key in f.path.split('.') {
        obj = &mut obj[key];
    }
    obj[name] = serde_json::json!(v);
    serde_json::from_value(json).unwrap()
}

/// A value just outside the field's accepted values (above the top, or at the exclusive bottom).
fn outside(schema: &InputSchema, name: &str) -> f64 {
    match &schema.field(name).unwrap().range {
        Range::Closed { max, .. } => max + 1.0,
        Range::BelowField { min, .. } => *min,
    }
}

#[test]
fn every_field_is_in_the_request_and_its_default_is_the_requests() {
    let schema = InputSchema::current();
    let json = serde_json::to_value(PlanRequest::default()).unwrap();
    for f in &schema.fields {
        let mut v = &json;
        for key in f.path.split('.') {
            v = &v[key];
        }
        if f.optional {
            // absent from a request without it (a radiograph not measured); its default is what
            // the plan then uses, the model's own value (tests/radiographs.rs)
            assert!(v[f.name].is_null(), "{}: an optional field is absent from the default request", f.name);
        } else {
            // the schema reads its defaults from the request's `Default`, so this checks that the
            // field's `path` and `name` reach that field in the request's JSON (a wrong path gives null)
            assert_eq!(v[f.name].as_f64(), Some(f.default), "{}: `{}` does not reach the request's field", f.name, f.path);
        }
        assert!(!f.label.is_empty() && !f.flag.is_empty() && f.step > 0.0, "{}", f.name);
    }
    // the names are unique (a name is a page id, a fragment key and an error field)
    let mut names: Vec<&str> = schema.fields.iter().map(|f| f.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), schema.fields.len());
    // the implant in the user's units (degrees rounded to 1e-9, as typed) converts back to the
    // core's default implant exactly: the rounding loses nothing
    assert_eq!(ImplantInput::default().to_implant().unwrap(), Implant::default());
}

#[test]
fn validation_refuses_each_field_outside_its_range_by_name_range_and_value() {
    let schema = InputSchema::current();
    let good = PlanRequest::default();
    good.validate().unwrap();
    for f in &schema.fields {
        let v = outside(&schema, f.name);
        let e = with_value(&good, &schema, f.name, v).validate().unwrap_err();
        assert_eq!(e.field, f.name, "{e}");
        let accepted = match &f.range {
            Range::Closed { min, max } => format!("between {min} and {max}"),
            Range::BelowField { min, field } => format!("greater than {min} and less than {field}"),
        };
        assert!(e.message.contains(&accepted) && e.message.ends_with(&format!("got {v}")), "{e}");
    }
    // NaN (an empty field of the page; JSON writes it as null) is refused by name too
    let mut r = good.clone();
    r.cup.implant.neck_diameter_mm = f64::NAN;
    let head = good.cup.implant.head_diameter_mm; // Table 9's 28 mm head
    assert_eq!(r.validate().unwrap_err().to_string(), format!("`neck_diameter_mm`: must be greater than 0 and less than head_diameter_mm ({head} mm), got NaN"));
    let mut r = good.clone();
    r.motion.segments = f64::NAN;
    assert_eq!(r.validate().unwrap_err().field, "segments");
    // the neck's rule relates it to the head entered, not to a fixed range
    let thick = with_value(&good, &schema, "neck_diameter_mm", 19.0);
    thick.validate().unwrap();
    let small_head = with_value(&thick, &schema, "head_diameter_mm", 22.0);
    assert!(with_value(&small_head, &schema, "neck_diameter_mm", 21.5).validate().is_ok());
    let e = with_value(&small_head, &schema, "neck_diameter_mm", 22.0).validate().unwrap_err();
    assert_eq!(e.to_string(), "`neck_diameter_mm`: must be greater than 0 and less than head_diameter_mm (22 mm), got 22");
    // the pair rule names the pair
    let top = good.cup.inclination_max_deg;
    let reversed = with_value(&good, &schema, "inclination_min_deg", top + 1.0);
    assert_eq!(reversed.validate().unwrap_err().to_string(), format!("`inclination_range`: from ({}°) must not be above to ({top}°)", top + 1.0));
    assert!(with_value(&good, &schema, "inclination_min_deg", top).validate().is_ok(), "a range of one inclination is a range");
}

#[test]
fn the_cli_help_and_errors_follow_the_schema() {
    let schema = InputSchema::current();
    let out = hipspine(&["--help"]);
    let help = String::from_utf8(out.stdout).unwrap();
    for f in &schema.fields {
        let line = cli_help(&schema, &[f.name], 0);
        assert!(help.contains(line.trim()), "`hipspine --help` lacks {:?}", line.trim());
    }
    for p in &schema.presets {
        assert!(help.contains(&p.name), "{}", p.name);
    }
    // each implant and scenario flag's error is the schema's, through a real command
    for (cmd, name) in [("aid", "head_diameter_mm"), ("aid", "stem_anteversion_deg"), ("optimize-cup", "duration_s"), ("table10", "sitting_knee_deg"), ("aid", "neck_diameter_mm")] {
        let f = schema.field(name).unwrap();
        let v = outside(&schema, name).to_string();
        let out = hipspine(&[cmd, &format!("--{}", f.flag), &v]);
        assert_eq!(out.status.code(), Some(2), "{cmd} --{} {v}", f.flag);
        let want = f.parse_cli(&v, &schema, &|other| schema.field(other).map(|o| o.default)).unwrap_err();
        assert_eq!(String::from_utf8(out.stderr).unwrap().trim(), format!("error: {want}"));
    }
    // the schema command prints the schema itself (the page tests compare the page with it)
    let out = hipspine(&["schema", "--json"]);
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(printed, serde_json::to_value(&schema).unwrap());
}

/// The "done when": one range changed in (a copy of) the schema changes the validation,
/// the CLI's help line and its error; the page's control is web-tests/schema.test.mjs's.
#[test]
fn changing_one_range_changes_validation_cli_help_and_cli_error() {
    let current = InputSchema::current();
    let Range::Closed { min: lo, max: hi } = current.field("head_diameter_mm").unwrap().range else { panic!("a closed range") };
    assert!(lo <= 22.0 && hi >= 38.0, "the test's 38 mm head is inside the current range {lo}…{hi}");
    let mut narrowed = current.clone();
    let head = narrowed.fields.iter_mut().find(|f| f.name == "head_diameter_mm").unwrap();
    head.range = Range::Closed { min: 22.0, max: 36.0 };

    let request = with_value(&PlanRequest::default(), &current, "head_diameter_mm", 38.0);
    request.validate_with(&current).unwrap();
    let e = request.validate_with(&narrowed).unwrap_err();
    assert_eq!(e.to_string(), "`head_diameter_mm`: must be between 22 and 36 mm, got 38");

    assert!(cli_help(&current, &["head_diameter_mm"], 0).contains(&format!("{lo} … {hi} mm")));
    assert!(cli_help(&narrowed, &["head_diameter_mm"], 0).contains("22 … 36 mm"));
    // the neck's help and bound follow the head's
    assert_eq!(narrowed.field("neck_diameter_mm").unwrap().bounds(&narrowed), (0.0, 36.0));

    let f = narrowed.field("head_diameter_mm").unwrap();
    assert_eq!(f.parse_cli("38", &narrowed, &|_| None).unwrap_err(), "`--head-mm` must be between 22 and 36 mm, got 38");
    assert_eq!(current.field("head_diameter_mm").unwrap().parse_cli("38", &current, &|_| None), Ok(38.0));
}

#[test]
fn every_status_has_one_string_form_in_json_display_and_as_str() {
    use hipspine::sts::SolveStatus;
    for st in SolveStatus::ALL {
        let json = serde_json::to_value(st).unwrap();
        assert_eq!(json, serde_json::json!(st.as_str()));
        assert_eq!(st.to_string(), st.as_str());
        assert_eq!(serde_json::from_value::<SolveStatus>(json).unwrap(), st);
        assert_eq!(st.message().is_empty(), st.is_converged(), "{st}: only a converged solve goes without words");
    }
}

#[test]
fn the_activity_inputs_are_on_the_schema_and_the_cli_reads_them_from_it() {
    // src/planner/schema_activity.rs: the durations and the low chair as fields, the chosen set
    // as the schema's `activities` entry; the request carries them under `activities`
    let schema = InputSchema::current();
    for name in ["stand_to_sit_duration_s", "reach_duration_s", "low_chair_knee_deg"] {
        let f = schema.field(name).unwrap_or_else(|| panic!("{name} is not on the schema"));
        assert_eq!((f.path, f.section), ("activities", "activities"));
    }
    let names: Vec<&str> = schema.activities.choices.iter().map(|c| c.name).collect();
    assert_eq!(names, ["sit-to-stand", "stand-to-sit", "seated-reach", "pick-up", "low-chair"]);
    let on: Vec<&str> = schema.activities.choices.iter().filter(|c| c.default_on).map(|c| c.name).collect();
    assert_eq!(on, ["sit-to-stand"]);
    assert_eq!(PlanRequest::default().activities.activities().unwrap(), vec![hipspine::activity::Activity::SitToStand]);
    // the chosen set of a request is checked by name
    let mut r = PlanRequest::default();
    r.activities.chosen = vec!["pick-up".into(), "jump".into()];
    let e = r.activities.activities().unwrap_err();
    assert_eq!(e.field, "chosen");
    assert!(e.message.contains("jump") && e.message.contains("seated-reach"), "{}", e.message);
    // the CLI's help and errors come from the schema entries
    let help = String::from_utf8(hipspine(&["--help"]).stdout).unwrap();
    assert!(help.contains(&cli_help(&schema, &["low_chair_knee_deg"], 23)), "{help}");
    let out = hipspine(&["simulate", "--activity", "low-chair", "--low-chair-knee", "130"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("`--low-chair-knee` must be between 60 and 120°, got 130"), "{err}");
    let out = hipspine(&["simulate", "--activity", "pick-up", "--reach-duration-s", "9"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("`--reach-duration-s` must be between 0.8 and 4 s, got 9"));
}
