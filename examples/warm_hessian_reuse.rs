//! The exact warm start's Hessian reuse (`sts::WARM_HESSIAN_REUSE`, docs/solver.md "Hessian
//! reuse in the warm re-solve"), side by side: each warm re-solve on the converged mesh run
//! alternately with a fresh exact Hessian at every iterate (`WarmVariants::fresh_hessians`)
//! and with the reuse (the planner's), from the same cold solution; iterations, Hessians,
//! status, peak hip flexion, and the paired time ratio (fresh / reuse, mean of `REPEATS` pairs).
//!
//! `cargo run --release --example warm_hessian_reuse [STEPS] [REPEATS]`: the sit-to-stand of
//! the eight Table 10 spines after each stiffness step of STEPS (default 0.02,0.1,0.3,1), then
//! every other activity for normal, stiff and fusion-S1-L5-L4 after +0.1.

use hipspine::activity::{Activity, ActivitySolver, TaskSettings};
use hipspine::sts::{Scenario, SitToStand, StsSettings, StsSolution, Transcription, WarmVariants, SCENARIO_NAMES};
use std::time::Instant;

/// `solve(fresh)` alternately fresh and reused, `repeats` pairs: the row's text and the ratio.
fn paired(repeats: usize, mut solve: impl FnMut(bool) -> StsSolution) -> (String, f64) {
    let mut ms = [0.0; 2];
    let mut text = String::new();
    for k in 0..2 * repeats {
        let fresh = k % 2 == 0;
        let t = Instant::now();
        let w = solve(fresh);
        ms[k % 2] += t.elapsed().as_secs_f64() * 1e3 / repeats as f64;
        if k >= 2 * repeats - 2 {
            let r = &w.result;
            text += &format!(
                " | {} {:3} it {:3} H {:>10} hip {:8.4}",
                if fresh { "fresh" } else { "reuse" },
                r.iterations,
                w.hessian_evaluations(),
                r.status.as_str(),
                r.peak_hip_flexion_deg
            );
        }
    }
    (format!("{text} | {:6.1} / {:6.1} ms, ratio {:.3}", ms[0], ms[1], ms[0] / ms[1]), ms[0] / ms[1])
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps: Vec<f64> = args.first().map_or("0.02,0.1,0.3,1", |s| s.as_str()).split(',').map(|s| s.parse().expect("a stiffness step")).collect();
    let repeats: usize = args.get(1).map_or(3, |s| s.parse().expect("a number of pairs"));
    let settings = StsSettings { transcription: Transcription::Converged, ..StsSettings::default() };
    let mut ratios = Vec::new();
    for name in SCENARIO_NAMES {
        let sc = Scenario::named(name).expect("a Table 10 spine");
        let mut sts = SitToStand::new();
        let cold = sts.solve(&sc, &settings).expect("valid");
        for &step in &steps {
            let moved = Scenario { stiffness_factor: sc.stiffness_factor + step, name: "custom".into(), ..sc.clone() };
            let (text, ratio) = paired(repeats, |fresh| {
                sts.set_warm_variants(WarmVariants { fresh_hessians: fresh, ..Default::default() });
                sts.solve_warm(&moved, &settings, &cold).expect("valid")
            });
            ratios.push(ratio);
            println!("sit-to-stand  {name:22} +{step:<4}{text}");
        }
    }
    for activity in Activity::ALL.into_iter().filter(|&a| a != Activity::SitToStand) {
        for name in ["normal", "stiff", "fusion-S1-L5-L4"] {
            let sc = Scenario::named(name).expect("a Table 10 spine");
            let moved = Scenario { stiffness_factor: sc.stiffness_factor + 0.1, name: "custom".into(), ..sc.clone() };
            let mut solver = ActivitySolver::new(activity, &TaskSettings::default()).expect("valid task");
            let cold = solver.solve(&sc, &settings).expect("valid");
            let (text, ratio) = paired(repeats, |fresh| {
                solver.set_warm_variants(WarmVariants { fresh_hessians: fresh, ..Default::default() });
                solver.solve_warm(&moved, &settings, &cold).expect("valid").solution
            });
            ratios.push(ratio);
            println!("{:13} {name:22} +0.1 {text}", activity.name());
        }
    }
    ratios.sort_by(f64::total_cmp);
    let faster = ratios.iter().filter(|&&r| r > 1.0).count();
    println!("{} re-solves: fresh / reuse time ratio median {:.3} ({:.3}–{:.3}), reuse faster in {faster}", ratios.len(), ratios[ratios.len() / 2], ratios[0], ratios[ratios.len() - 1]);
}
