//! `hipspine`: the command-line tool (batch studies, reproducible tables, benchmarks).

mod activity_args;
mod args;
mod batch;
mod cup;
mod implant_args;
mod scenario_args;
mod fsu;
mod bench;
mod bench_dynamics;
mod bench_solver;
mod model;
mod mesh_study;
mod radiograph_args;
mod bench_sts;
mod simulate;
mod placement_args;

use hipspine::planner::schema::{cli_help, InputSchema};

const HELP: &str = "\
hipspine: hip-spine planner (predictive sit-to-stand and acetabular-cup orientation)

USAGE: hipspine <command> [options]

COMMANDS
  fsu                Functional spine unit under a pure moment: the Table 7 comparison.
FSU_OPTIONS
                       --json          machine-readable output
  model              The patient's skeleton: segments (length, mass, inertia, COM) and joints
                     (index, name, sign convention, bounds).
MODEL_OPTIONS
                       --urdf          write the skeleton as URDF instead
                       --json          the same as JSON
  inverse-dynamics   Joint torques (N·m) from states: one output row of 10 torques per input row.
                       --input FILE    CSV rows of q(10), qd(10), qdd(10) in rad, rad/s, rad/s²,
                                       joints in the order of `hipspine model`; an optional header
                       --no-passive    omit the passive spinal torques (default: u = ID − passive)
                       --height-cm H, --mass-kg M   as for `model`
                       --json          the torques as JSON
  simulate           Predictive sit-to-stand (paper Eq. 8-9): summary, or the full result.
                       --json | --csv  the whole result (time series) instead of the summary
  convergence        Mesh convergence of the sit-to-stand: peak hip flexion, pelvic-tilt range
                     and objective for 10 … 60 segments, each grid warm-started from the one
                     before (so it follows one branch of local optima). Options as for
                     `simulate` but --grid; --json; --grids LIST (8 … 200) instead.
                       --table10       the mesh study instead: the eight Table 10 spines solved
                                       cold on each grid and method (status, first attempt,
                                       iterations, ms, peak hip flexion, recommended anteversion
                                       and their changes against the finest grid), on
                                       the paper's transcription unless --mesh is given
                       --methods LIST  trapezoid,hermite-simpson (default both)
                       --grids LIST    default 10,15,20,25,35,50,70,100,140,200
                       --scenarios LIST  default the eight of Table 10
                       --direct        one cold NLP run per solve (no stall detector,
                                       continuation or polish)
                       --nlp sts|defaults  the sit-to-stand's line search or the solver's
                       --log DIR       iteration logs of the solves that do not converge
                       --max-iterations N  the NLP iteration limit (default 500)
                       --hessian gauss-newton|gn-constraints|exact|exact-tape  the
                                       Hessian of the transcription (default: the
                                       sit-to-stand's; exact-tape: exact, by the tape)
                       --curvature-threshold X  gn-constraints: rows with |multiplier| ≤
                                       X·2σT·w_p add no curvature (default 1e-3)
                       --jump-quadrature  each side of the seat-off integrated with its
                                       own points (docs/sit-to-stand.md, The seat-off jump)
                       --junctions     the grid split at seat-off into two phases joined by
                                       a left and a right node: the controls may jump there
                       --mu monotone|adaptive|adaptive-probing  the NLP's barrier update
                                       (default: the sit-to-stand's, monotone)
                       --nlp-tolerance X  the NLP tolerance (default the settings' 5e-5)
                       --mu-init X     the NLP's initial barrier parameter (default 0.1)
                       --hessian-reuse K  iterations one Hessian evaluation serves, 1 … 1000
                                       (default 1; SolverOptions::hessian_reuse)
  compare            The predicted sit-to-stand against a measured one, per angle: ranges of motion,
                     the paper's Eq. 12 and the RMS (its Table 8). Options as for `simulate`, and
                       --measured FILE CSV: header `percent,knee,hip,…` (any of the joints of
                                       `hipspine model`, pelvic_tilt, lumbar_lordosis), then rows;
                                       % motion from 0 (sitting) to 100 (standing), angles in °
                                       (within ±180)
                       --json
  bench              Timings (median ms): inverse dynamics and its Jacobian, the NLP solver,
                     the sit-to-stand cold and warm, the cup analysis, Table 10.
                       --json  --detail (module reports)  --no-table10
                       --mesh paper|converged  the paper's mesh's rows, and (converged, the
                                         default) the converged mesh's beside them, one run
  aid                θ_AID (Eq. 10) over the predicted motion for one cup orientation.
                     The cup is radiographic (Murray 1993); the default is the clinical one.
AID_OPTIONS
                       --json
  optimize-cup       The recommended cup (Eq. 11), the two-angle optimum, the category.
OPTIMIZE_OPTIONS
                       --json
  lewinnek           Minimum AID over the Lewinnek zone (LEWINNEK_ZONE), impinging cups.
                       --step D   grid step 0.2 … 5° (default 1°)  --json
  table10            The paper's Table 10 reproduced for its eight scenarios, with differences
                     and the paper's findings checked.  --grid N  --sitting-knee D  --json
                     Options of simulate, convergence, aid, optimize-cup, lewinnek (the motion):
SCENARIO_OPTIONS
ACTIVITY_OPTIONS
IMPLANT_OPTIONS
RADIOGRAPH_OPTIONS
  batch              One plan per patient of a CSV, each the plan optimize-cup gives that patient,
                     bit for bit, on all cores (docs/results.md: columns, sharding).
                       --input FILE    header row of any of: id, the radiograph fields (pi_deg,
                                       ss_standing_deg, …, reference_tilt_deg), fused_levels
                                       (S1-L5;L5-L4), stiffness_factor, height_cm, mass_kg,
                                       sitting_knee_deg, duration_s, the implant (head_diameter_mm …)
                       --output FILE   results CSV (default stdout); a bad row gets its error there
                       --threads N     workers (default: all cores)
                       --warm          warm starts between similar patients: faster, but a row
                                       can differ from optimize-cup's plan (local optima)
                       --mesh paper|converged  every motion on that mesh, each row the plan of
                                       `optimize-cup --mesh` for that patient (default converged)
  schema             The input schema (every input's name, flag, unit, range, default, label,
                     help; the presets and reference orientations) as JSON: what the page,
                     the CLI and the validation all read.  --json
  help               This text.

Angles are printed in degrees, moments in N·m.
Exit code: 0 done; 2 bad input (the message names the option and its range); 3 done, but a solve
did not converge (the output is printed from its last iterate and a warning names it on stderr).
";

const COMMANDS: [&str; 13] = [
    "batch", "schema", "fsu", "aid", "optimize-cup", "lewinnek", "table10", "model", "inverse-dynamics", "simulate", "convergence", "compare", "bench",
];

/// Set when a solve ended without converging: its numbers are printed (from the last iterate,
/// and said so on stderr), and the exit code is 3, so a batch script can find such runs.
static UNCONVERGED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Warns on stderr that `what` ended `status` (not converged) and marks the run for exit code 3.
pub fn not_converged(what: &str, status: impl std::fmt::Display) {
    eprintln!("warning: {what} ended `{status}` (not converged); its numbers come from the last iterate");
    UNCONVERGED.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// This text with every input option's line built from the schema.
fn help() -> String {
    let schema = InputSchema::current();
    let s = &schema.searched;
    HELP.replace("SCENARIO_OPTIONS\n", &scenario_args::help(&schema))
        .replace("ACTIVITY_OPTIONS
", &activity_args::help(&schema))
        .replace("IMPLANT_OPTIONS
", &format!("{}{}", implant_args::help(&schema), placement_args::help(&schema)))
        .replace("RADIOGRAPH_OPTIONS
", &radiograph_args::help(&schema))
        .replace("FSU_OPTIONS\n", &cli_help(&schema, &["stiffness_factor"], 23))
        .replace("MODEL_OPTIONS\n", &cli_help(&schema, &["height_cm", "mass_kg"], 23))
        .replace("AID_OPTIONS\n", &cli_help(&schema, &["cup_inclination_deg", "cup_anteversion_deg"], 23))
        .replace("OPTIMIZE_OPTIONS\n", &cli_help(&schema, &["inclination_min_deg"], 23))
        .replace(
            "LEWINNEK_ZONE",
            &format!(
                "{}–{}° ant, {}–{}° inc",
                s.lewinnek_anteversion_deg.0, s.lewinnek_anteversion_deg.1, s.lewinnek_inclination_deg.0, s.lewinnek_inclination_deg.1
            ),
        )
}

/// `hipspine schema --json`: the input schema the page and the CLI are built from.
fn run_schema(raw: &[String]) -> Result<(), String> {
    let args = args::Args::parse(raw, &["json"])?;
    let _ = args.flag("json"); // JSON is the only form
    args.finish()?;
    println!("{}", serde_json::to_string_pretty(&InputSchema::current()).map_err(|e| e.to_string())?);
    Ok(())
}

/// Output piped into `head` must end quietly, as `cat` does, not panic on a closed pipe: Rust
/// ignores SIGPIPE by default, so restore the default action (Linux and macOS: signal 13).
#[cfg(unix)]
fn die_quietly_on_closed_pipe() {
    extern "C" {
        fn signal(signum: i32, handler: usize) -> usize;
    }
    const SIGPIPE: i32 = 13;
    const SIG_DFL: usize = 0;
    // SAFETY: `signal` with SIG_DFL installs no Rust code as a handler.
    unsafe {
        signal(SIGPIPE, SIG_DFL);
    }
}

fn main() {
    #[cfg(unix)]
    die_quietly_on_closed_pipe();
    let raw: Vec<String> = std::env::args().skip(1).collect();
    let Some(cmd) = raw.first().cloned() else {
        print!("{}", help());
        return;
    };
    let rest = &raw[1..];
    if COMMANDS.contains(&cmd.as_str()) && rest.iter().any(|a| a == "--help" || a == "-h") {
        print!("{}", help());
        return;
    }
    let result: Result<(), String> = match cmd.as_str() {
        "help" | "--help" | "-h" => {
            print!("{}", help());
            Ok(())
        }
        "schema" => run_schema(rest),
        "fsu" => fsu::run(rest),
        "aid" => cup::run_aid(rest),
        "optimize-cup" => cup::run_optimize_cup(rest),
        "lewinnek" => cup::run_lewinnek(rest),
        "table10" => cup::run_table10(rest),
        "model" => model::run_model(rest),
        "inverse-dynamics" => model::run_inverse_dynamics(rest),
        "simulate" => simulate::run_simulate(rest),
        "convergence" => simulate::run_convergence(rest),
        "compare" => simulate::run_compare(rest),
        "bench" => bench::run(rest),
        "batch" => batch::run(rest),
        other => Err(format!("unknown command `{other}`; run `hipspine --help` for the list")),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
    if UNCONVERGED.load(std::sync::atomic::Ordering::Relaxed) {
        std::process::exit(3);
    }
}
