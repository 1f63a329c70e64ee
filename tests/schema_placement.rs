//! The placement-error inputs on the one schema (src/planner/schema_placement.rs): every entry
//! sane, the core's validation and the schema's check agree on every bound, the CLI's flags, help
//! and errors come from the entries, and the presets are valid.

use hipspine::implant::placement::TECHNIQUE_NAMES;
use hipspine::implant::{PlacementRequest, Technique};
use hipspine::planner::schema::{InputSchema, Range};
use hipspine::planner::schema_placement::{set_value, value_of};

fn bounds(r: &Range) -> (f64, f64) {
    match r {
        Range::Closed { min, max } => (*min, *max),
        Range::BelowField { .. } => panic!("placement inputs have closed ranges"),
    }
}

#[test]
fn every_placement_entry_is_sane_and_its_default_is_the_freehand_preset() {
    let s = InputSchema::current();
    let p = &s.placement;
    assert_eq!(p.fields.len(), 7);
    assert_eq!(p.default_technique, Technique::Freehand);
    let freehand = PlacementRequest::default();
    for f in &p.fields {
        let (lo, hi) = bounds(&f.range);
        assert!(lo < hi && f.default >= lo && f.default <= hi && f.step > 0.0, "{}", f.name);
        assert_eq!(f.default, value_of(&freehand, f.name), "{}", f.name);
        assert_eq!(f.section, "placement");
        assert!(f.path == "error" || f.path.is_empty(), "{}", f.name);
        assert!(!f.label.is_empty() && !f.help.is_empty() && !f.flag.is_empty(), "{}", f.name);
        // no placement input collides with a plan input's name or flag
        assert!(s.field(f.name).is_none() && s.fields.iter().all(|g| g.flag != f.flag), "{}", f.name);
    }
    let names: Vec<&str> = p.techniques.iter().map(|(t, _)| t.name()).collect();
    assert_eq!(names, TECHNIQUE_NAMES);
    for (t, e) in &p.techniques {
        assert_eq!(e, &t.preset());
        p.check(&PlacementRequest::preset(*t)).unwrap();
    }
}

/// The core's `PlacementRequest::validate` and the schema's check accept and refuse the same
/// values, under the same field name, at every bound.
#[test]
fn core_validation_and_the_schema_agree_on_every_bound() {
    let p = InputSchema::current().placement;
    for f in &p.fields {
        let (lo, hi) = bounds(&f.range);
        for (v, ok) in [(lo, true), (hi, true), (lo - 1e-9, false), (hi + 1e-9, false), (f64::NAN, false)] {
            let mut r = PlacementRequest::default();
            set_value(&mut r, f.name, v);
            let core = r.validate();
            let schema = p.check(&r);
            assert_eq!(core.is_ok(), ok, "{} = {v}: core {core:?}", f.name);
            assert_eq!(schema.is_ok(), ok, "{} = {v}: schema {schema:?}", f.name);
            if !ok {
                let (c, s) = (core.unwrap_err(), schema.unwrap_err());
                assert_eq!(c.field, f.name);
                assert_eq!(s.field, f.name);
                assert!(s.message.contains(&format!("between {lo} and {hi}")), "{s}");
            }
        }
    }
}

fn hipspine(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

#[test]
fn the_cli_help_and_errors_come_from_the_entries() {
    let out = hipspine(&["--help"]);
    let help = String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    let s = InputSchema::current();
    assert!(help.contains("--technique T"), "{help}");
    for f in &s.placement.fields {
        let (lo, hi) = bounds(&f.range);
        let line = help.lines().find(|l| l.trim_start().starts_with(&format!("--{} ", f.flag))).unwrap_or_else(|| panic!("no help line for --{}", f.flag));
        assert!(line.contains(&format!("{lo} … {hi}")) && line.contains(&format!("(default {})", f.default)), "{line}");
        // one past the top is refused with the entry's range
        let over = format!("{}", hi + 1.0);
        let e = hipspine(&["aid", "--grid", "10", "--technique", "custom", &format!("--{}", f.flag), &over]);
        assert!(!e.status.success());
        let err = String::from_utf8_lossy(&e.stderr);
        assert!(err.contains(&format!("`--{}` must be between {lo} and {hi}", f.flag)), "{err}");
    }
}
