//! Timing of the sit-to-stand solves (native): cold and warm solve of the normal scenario and
//! the eight scenarios of Table 10.

use hipspine::sts::{Scenario, SitToStand, StsSettings, SCENARIO_NAMES};
use std::time::Instant;

/// The benchmark report.
/// With `table10`, also each of the eight Table 10 scenarios cold, one after another.
pub fn run(table10: bool) -> String {
    let settings = StsSettings::default();
    let mut out = String::from("sit-to-stand solves (native, this machine)\n");
    let mut sts = SitToStand::new();
    let normal = Scenario::named("normal").expect("built-in");
    let t = Instant::now();
    let cold = match sts.solve(&normal, &settings) {
        Ok(s) => s,
        Err(e) => return format!("normal scenario rejected: {e}\n"),
    };
    let cold_ms = t.elapsed().as_secs_f64() * 1e3;
    out += &format!(
        "  normal, cold:                     {:7.1} ms, {:3} iterations, {}\n",
        cold_ms, cold.result.iterations, cold.result.status
    );
    let moved = Scenario { stiffness_factor: 1.1, name: "custom".into(), ..normal.clone() };
    let t = Instant::now();
    match sts.solve_warm(&moved, &settings, &cold) {
        Ok(w) => {
            out += &format!(
                "  stiffness 1.0 → 1.1, warm:         {:7.1} ms, {:3} iterations, {}\n",
                t.elapsed().as_secs_f64() * 1e3,
                w.result.iterations,
                w.result.status
            )
        }
        Err(e) => out += &format!("  warm solve rejected: {e}\n"),
    }
    let t = Instant::now();
    if let Ok(c) = sts.solve(&moved, &settings) {
        out += &format!(
            "  stiffness 1.1, cold (reference):   {:7.1} ms, {:3} iterations, {}\n",
            t.elapsed().as_secs_f64() * 1e3,
            c.result.iterations,
            c.result.status
        );
    }
    if !table10 {
        return out;
    }
    out += "  Table 10 scenarios (cold each):\n";
    let all = Instant::now();
    for name in SCENARIO_NAMES {
        let s = Scenario::named(name).expect("built-in");
        let t = Instant::now();
        match sts.solve(&s, &settings) {
            Ok(sol) => {
                out += &format!(
                    "    {:22} {:7.1} ms, {:3} iterations, {}\n",
                    name,
                    t.elapsed().as_secs_f64() * 1e3,
                    sol.result.iterations,
                    sol.result.status
                )
            }
            Err(e) => out += &format!("    {name:22} rejected: {e}\n"),
        }
    }
    // one thread, one after another: the < 2 s target is the parallel Table 10 of the list above
    out += &format!("  all eight, one after another: {:.0} ms\n", all.elapsed().as_secs_f64() * 1e3);
    out
}
