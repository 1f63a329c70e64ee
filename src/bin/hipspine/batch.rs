//! `hipspine batch --input patients.csv --output results.csv`: one plan per patient row, each
//! the plan `hipspine optimize-cup` gives that patient (bit for bit); `--warm`: warm starts
//! between similar patients, faster but not identical (docs/results.md).

use crate::args::Args;
use hipspine::radiograph::batch::{parse_patients_csv, results_csv, run_batch, BatchOptions};
use std::io::Write;
use std::time::Instant;

pub fn run(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["cold", "warm"])?;
    let input = args.string("input");
    let output = args.string("output");
    let threads = args.integer("threads", hipspine::table10::default_threads(), 1, 256)?;
    // `--cold` is the default (kept for scripts written when warm starts were)
    let (warm, cold) = (args.flag("warm"), args.flag("cold"));
    // `--mesh paper|converged`: every patient's motion on that mesh, as `optimize-cup --mesh` solves it
    let mesh = crate::scenario_args::mesh_from_args(&args, &hipspine::planner::schema::InputSchema::current())?;
    args.finish()?;
    if warm && cold {
        return Err("`--warm` and `--cold` exclude each other (cold, the default, gives every patient the plan of `hipspine optimize-cup`)".into());
    }
    let Some(input) = input else {
        return Err("`--input` is required: a CSV of patients (see `hipspine --help` and docs/results.md)".into());
    };
    let text = std::fs::read_to_string(&input).map_err(|e| format!("`--input`: cannot read `{input}`: {e}"))?;
    let mut rows = parse_patients_csv(&text).map_err(|e| format!("`{input}`: {}", e.message))?;
    for p in rows.iter_mut().flatten() {
        p.settings.transcription = mesh;
    }
    let n = rows.len();
    let t0 = Instant::now();
    let progress = move |done: usize| {
        // every patient on a line of its own would flood a terminal: every 1 %, and the last
        if done == n || done % (n / 100).max(1) == 0 {
            let s = t0.elapsed().as_secs_f64();
            eprint!("\rbatch: {done}/{n} patients, {s:.1} s, {:.1} patients/s   ", done as f64 / s.max(1e-9));
            let _ = std::io::stderr().flush();
        }
    };
    let results = run_batch(&rows, BatchOptions { threads, warm }, &progress);
    let secs = t0.elapsed().as_secs_f64();
    let errors = results.iter().filter(|r| r.error.is_some()).count();
    let unconverged = results.iter().filter(|r| r.cell("status").is_some_and(|s| s != hipspine::sts::SolveStatus::Converged.as_str())).count();
    let strained = results.iter().filter(|r| r.cell("strained") == Some("true")).count();
    eprintln!(
        "\nbatch: {} rows in, {} rows out, {errors} with an error, {unconverged} not converged, {strained} strained (docs/sit-to-stand.md, \"Strained motions\"); {secs:.1} s on {threads} threads ({:.2} patients/s), {} mesh{}",
        n,
        results.len(),
        n as f64 / secs.max(1e-9),
        mesh.name(),
        if warm { ", warm starts (rows may differ from one-at-a-time runs)" } else { ", each motion solved as optimize-cup solves it" }
    );
    let csv = results_csv(&results);
    match output {
        Some(path) => std::fs::write(&path, csv).map_err(|e| format!("`--output`: cannot write `{path}`: {e}"))?,
        None => print!("{csv}"),
    }
    if unconverged > 0 {
        crate::not_converged(&format!("{unconverged} of the batch's solves"), "not converged");
    }
    Ok(())
}
