//! The placement-error options of `aid` and `optimize-cup` (src/implant/placement.rs): every flag,
//! range, default, help line and error from the schema's placement entries
//! (src/planner/schema_placement.rs).

use crate::args::Args;
use hipspine::implant::placement::TECHNIQUE_NAMES;
use hipspine::implant::{PlacementRequest, Technique};
use hipspine::planner::schema::InputSchema;
use hipspine::planner::schema_placement::{placement_cli_help, set_value, value_of};

/// The placement lines of `hipspine --help`.
pub fn help(schema: &InputSchema) -> String {
    format!("                     Placement error of aid, optimize-cup (docs/implant.md, \"Placement error\"):\n{}", placement_cli_help(schema, 23))
}

/// The placement request of the command line, `None` without `--technique` (then any
/// placement option is an error naming `--technique`).
pub fn placement_from_args(args: &Args, schema: &InputSchema) -> Result<Option<PlacementRequest>, String> {
    let fields = &schema.placement.fields;
    let Some(name) = args.string("technique") else {
        for f in fields {
            if args.string(f.flag).is_some() {
                return Err(format!("`--{}` needs `--technique` ({})", f.flag, TECHNIQUE_NAMES.join(" | ")));
            }
        }
        return Ok(None);
    };
    let technique = Technique::parse("--technique", &name).map_err(|e| e.to_string())?;
    let mut r = PlacementRequest::preset(technique);
    for f in fields {
        if let Some(text) = args.string(f.flag) {
            set_value(&mut r, f.name, f.parse_cli(&text, schema, &|_| None)?);
        }
        debug_assert!(f.check(value_of(&r, f.name), &|_| None).is_ok());
    }
    r.validate().map_err(|e| e.to_string())?;
    Ok(Some(r))
}
