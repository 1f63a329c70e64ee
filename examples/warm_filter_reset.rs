//! Two changes to the warm re-solve, side by side from the same cold solution (docs/solver.md
//! "The filter reset", docs/sit-to-stand.md "Where the fallback starts"): each warm re-solve
//! run (a) without the filter reset and with the exact attempt's fallback from the warm start
//! again, as before both; (b) with Ipopt's filter reset (`nlp::SolverOptions::max_filter_resets`);
//! (c) with the reset and the fallback going on from where the exact attempt stopped when that
//! reduced the optimality error (the planner's). Iterations, filter resets, status, the NLP's
//! objective and the peak hip flexion of each.
//!
//! `cargo run --release --example warm_filter_reset [paper|converged] [STEPS]`: the five
//! activities for normal, stiff, fusion-S1-L5-L4 and fused-stiff-S1-L5-L4 after each stiffness
//! step of STEPS (default 0.02,0.1,0.3), on the converged mesh (the default) or the paper's
//! (which has neither the reset nor an exact attempt, so the three columns agree there: a check
//! that its numbers stay as they were). Iterations, not times, are compared (a row's time is
//! printed for scale only).

use hipspine::activity::{Activity, ActivitySolver, TaskSettings};
use hipspine::sts::{Scenario, StsSettings, Transcription, WarmVariants};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let transcription = match args.first().map(String::as_str) {
        None | Some("converged") => Transcription::Converged,
        Some("paper") => Transcription::Paper,
        Some(other) => panic!("mesh `{other}`: expected paper or converged"),
    };
    let steps: Vec<f64> = args.get(1).map(|s| s.split(',').map(|v| v.parse().expect("a step")).collect()).unwrap_or_else(|| vec![0.02, 0.1, 0.3]);
    let settings = StsSettings { transcription, ..StsSettings::default() };
    let spines = ["normal", "stiff", "fusion-S1-L5-L4", "fused-stiff-S1-L5-L4"];
    println!("warm re-solves on the {} mesh: (a) as before | (b) with the filter reset | (c) and the fallback onward (the planner's)", transcription.name());
    let mut totals = [(0usize, 0usize); 3];
    let mut largest_change: f64 = 0.0;
    for activity in Activity::ALL {
        for name in spines {
            let spine = Scenario::named(name).expect("built in");
            let mut solver = ActivitySolver::new(activity, &TaskSettings::default()).expect("default task");
            let cold = solver.solve(&spine, &settings).expect("valid scenario");
            for &step in &steps {
                let moved = Scenario { stiffness_factor: spine.stiffness_factor + step, ..spine.clone() };
                let mut line = format!("{:13} {:22} +{step:<4}", activity.name(), name);
                let mut peaks = [0.0; 3];
                let mut all = true;
                for (k, (no_reset, again)) in [(true, true), (false, true), (false, false)].into_iter().enumerate() {
                    solver.set_warm_variants(WarmVariants { no_filter_reset: no_reset, fallback_from_warm_start: again, ..Default::default() });
                    let t = Instant::now();
                    let warm = solver.solve_warm(&moved, &settings, &cold).expect("valid scenario");
                    let ms = t.elapsed().as_secs_f64() * 1e3;
                    let r = &warm.result.result;
                    let resets = warm.solution.filter_resets();
                    totals[k].0 += r.iterations;
                    totals[k].1 += usize::from(!r.status.is_converged());
                    peaks[k] = r.peak_hip_flexion_deg;
                    all &= r.status.is_converged();
                    line += &format!(
                        " | {:3} it {} resets {:>15} objective {:.8} hip {:8.3}° {:6.0} ms",
                        r.iterations,
                        resets,
                        r.status.to_string(),
                        warm.solution.ocp.nlp.objective,
                        r.peak_hip_flexion_deg,
                        ms
                    );
                }
                solver.set_warm_variants(WarmVariants::default());
                if all {
                    largest_change = largest_change.max((peaks[0] - peaks[1]).abs()).max((peaks[0] - peaks[2]).abs());
                }
                println!("{line}");
            }
        }
    }
    println!(
        "total: (a) {} iterations, {} not converged | (b) {} iterations, {} not converged | (c) {} iterations, {} not converged; where all three converged the peak hip flexion moved by at most {:.3}°",
        totals[0].0, totals[0].1, totals[1].0, totals[1].1, totals[2].0, totals[2].1, largest_change
    );
}
