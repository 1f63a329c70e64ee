//! The activity options: `--activity NAME` (simulate, convergence), `--activities LIST`
//! (optimize-cup, table10) and the task settings, all read from the input schema
//! (src/planner/schema_activity.rs: flags, ranges, defaults, help).

use crate::args::Args;
use hipspine::activity::{Activity, TaskSettings};
use hipspine::planner::schema::{cli_help, InputSchema};
use hipspine::planner::ActivityInput;

/// The activity lines of `hipspine --help`, from the schema.
pub fn help(schema: &InputSchema) -> String {
    let c = &schema.activities;
    let names: Vec<&str> = c.choices.iter().map(|a| a.name).collect();
    let default: Vec<&str> = c.choices.iter().filter(|a| a.default_on).map(|a| a.name).collect();
    let mut s = String::from("                     Activity options (simulate, convergence: --activity; optimize-cup, table10: --activities):\n");
    s += &format!("                       --activity NAME  one of {} (default {})\n", names.join(", "), default.join(","));
    s += &format!("                       --{} LIST  comma-separated names, e.g. sit-to-stand,seated-reach,pick-up\n", c.flag);
    s += &cli_help(schema, &["stand_to_sit_duration_s", "reach_duration_s", "low_chair_knee_deg"], 23);
    s
}

/// The task settings with the command line's overrides (flags and ranges from the schema).
pub fn task_from_args(args: &Args, schema: &InputSchema) -> Result<TaskSettings, String> {
    let d = ActivityInput::default();
    let input = ActivityInput {
        stand_to_sit_duration_s: args.field(schema, "stand_to_sit_duration_s", d.stand_to_sit_duration_s)?,
        reach_duration_s: args.field(schema, "reach_duration_s", d.reach_duration_s)?,
        low_chair_knee_deg: args.field(schema, "low_chair_knee_deg", d.low_chair_knee_deg)?,
        chosen: d.chosen,
    };
    input.task().map_err(|e| e.to_string())
}

/// `--activity NAME` (default sit-to-stand).
pub fn activity_from_args(args: &Args) -> Result<Activity, String> {
    match args.string("activity") {
        None => Ok(Activity::SitToStand),
        Some(s) => Activity::parse("activity", &s).map_err(|e| format!("`--activity`: {}", e.message)),
    }
}

/// `--activities LIST` (the schema's flag for the chosen set), or `None` when not given.
pub fn activities_from_args(args: &Args, schema: &InputSchema) -> Result<Option<Vec<Activity>>, String> {
    let flag = schema.activities.flag;
    match args.string(flag) {
        None => Ok(None),
        Some(s) => Activity::parse_list(flag, &s).map(Some).map_err(|e| format!("`--{flag}`: {}", e.message)),
    }
}
