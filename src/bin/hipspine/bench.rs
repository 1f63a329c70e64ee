//! `hipspine bench`: the shared benchmark set (also run in Chromium by `npm run bench:page`), and
//! with `--detail` the dynamics and solver reports of their modules.

use crate::args::Args;
use std::time::Instant;

pub fn run(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json", "detail", "no-table10"])?;
    let as_json = args.flag("json");
    let detail = args.flag("detail");
    let table10 = !args.flag("no-table10");
    // `--mesh converged`: the sit-to-stand and Table 10 timings again with that transcription,
    // beside the paper's, in the same run
    let schema = hipspine::planner::schema::InputSchema::current();
    let mesh = crate::scenario_args::mesh_from_args(&args, &schema)?;
    args.finish()?;
    if as_json && detail {
        return Err("`--detail` prints text reports: give it without `--json`".into());
    }
    let t0 = Instant::now();
    let now = move || t0.elapsed().as_secs_f64() * 1e3;
    let timings = hipspine::bench::run_with_meshes(&now, table10, &[mesh]);
    if as_json {
        let map: serde_json::Map<String, serde_json::Value> =
            timings.iter().map(|t| (t.name.clone(), serde_json::json!(t.median_ms))).collect();
        println!("{}", serde_json::Value::Object(map));
        return Ok(());
    }
    println!("hipspine bench (native{}), median milliseconds", if cfg!(debug_assertions) { ", DEBUG build: use --release" } else { "" });
    for t in &timings {
        println!("  {:<48} {:>10.4}  {}", t.name, t.median_ms, t.note);
    }
    if detail {
        println!();
        print!("{}", crate::bench_dynamics::run());
        println!();
        print!("{}", crate::bench_solver::run());
        println!();
        print!("{}", crate::bench_sts::run(table10));
    }
    Ok(())
}
