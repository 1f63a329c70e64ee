//! The filter reset in warm re-solves (`nlp::SolverOptions::max_filter_resets`, docs/solver.md
//! "The filter reset"), side by side: each warm re-solve run without the reset
//! (`set_no_warm_filter_reset(true)`, as before it) and with it (the planner's), from the same
//! cold solution; iterations, filter resets, status and the peak hip flexion of each.
//!
//! `cargo run --release --example warm_filter_reset [paper|converged] [STEPS]`: the five
//! activities for normal, stiff, fusion-S1-L5-L4 and fused-stiff-S1-L5-L4 after each stiffness
//! step of STEPS (default 0.02,0.1,0.3), on the converged mesh (the default) or the paper's.
//! Iterations, not times, are compared (a row's time is printed for scale only).

use hipspine::activity::{Activity, ActivitySolver, TaskSettings};
use hipspine::sts::{Scenario, StsSettings, Transcription};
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
    println!("warm re-solves on the {} mesh: without the filter reset | with it", transcription.name());
    let mut totals = [(0usize, 0usize); 2];
    let mut largest_change: f64 = 0.0;
    for activity in Activity::ALL {
        for name in spines {
            let spine = Scenario::named(name).expect("built in");
            let mut solver = ActivitySolver::new(activity, &TaskSettings::default()).expect("default task");
            let cold = solver.solve(&spine, &settings).expect("valid scenario");
            for &step in &steps {
                let moved = Scenario { stiffness_factor: spine.stiffness_factor + step, ..spine.clone() };
                let mut line = format!("{:13} {:22} +{step:<4}", activity.name(), name);
                let mut peaks = [0.0; 2];
                let mut both = true;
                for (k, off) in [true, false].into_iter().enumerate() {
                    solver.set_no_warm_filter_reset(off);
                    let t = Instant::now();
                    let warm = solver.solve_warm(&moved, &settings, &cold).expect("valid scenario");
                    let ms = t.elapsed().as_secs_f64() * 1e3;
                    let r = &warm.result.result;
                    let resets: usize = warm.solution.attempts.iter().map(|a| a.filter_resets).sum();
                    totals[k].0 += r.iterations;
                    totals[k].1 += usize::from(!r.status.is_converged());
                    peaks[k] = r.peak_hip_flexion_deg;
                    both &= r.status.is_converged();
                    line += &format!(" | {:3} it {} resets {:>15} hip {:8.3}° {:6.0} ms", r.iterations, resets, r.status.to_string(), r.peak_hip_flexion_deg, ms);
                }
                solver.set_no_warm_filter_reset(false);
                if both {
                    largest_change = largest_change.max((peaks[0] - peaks[1]).abs());
                }
                println!("{line}");
            }
        }
    }
    println!(
        "total: {} iterations, {} not converged without the reset | {} iterations, {} not converged with it; where both converged the peak hip flexion moved by at most {:.3}°",
        totals[0].0, totals[0].1, totals[1].0, totals[1].1, largest_change
    );
}
