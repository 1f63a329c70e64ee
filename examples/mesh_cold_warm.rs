//! The planner's solve on each grid (issue #17, "every Table 10 spine converges on every mesh from
//! 10 to 200 segments, cold and warm"): per spine and grid, the cold solve through the wrapper
//! (`SitToStand::solve`, as the planner's first plan) and a warm re-solve after a stiffness step
//! of +0.1 from it (as a slider move: `solve_warm_capped`, the session's warm start), each
//! with its status, iterations, time, peak hip flexion and recommended anteversion.
//!
//! `cargo run --profile test --example mesh_cold_warm [converged|paper] [GRIDS] [SPINES]`
//! e.g. `… converged 140,200 normal,stiff` (defaults: converged, 10,15,20,25,35,50,70,100,140,200,
//! the eight Table 10 spines).

use hipspine::implant::{optimise_cup, Implant, OptimiserSettings};
use hipspine::planner::session::solve_warm_capped;
use hipspine::sts::{Scenario, SitToStand, StsSettings, StsSolution, Transcription, SCENARIO_NAMES};
use std::time::Instant;

fn anteversion(sol: &StsSolution) -> f64 {
    let Ok(motion) = sol.result.hip_motion() else { return f64::NAN };
    optimise_cup(&Implant::default(), &motion, &OptimiserSettings::default()).map(|r| r.cup.anteversion_deg()).unwrap_or(f64::NAN)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let transcription = args.first().map_or(Ok(Transcription::Converged), |w| Transcription::parse("transcription", w)).unwrap_or_else(|e| panic!("{e}"));
    let grids: Vec<usize> = match args.get(1) {
        Some(list) => list.split(',').map(|g| g.parse().expect("a number of segments")).collect(),
        None => vec![10, 15, 20, 25, 35, 50, 70, 100, 140, 200],
    };
    let names: Vec<String> = match args.get(2) {
        Some(list) => list.split(',').map(str::to_string).collect(),
        None => SCENARIO_NAMES.iter().map(|s| s.to_string()).collect(),
    };
    let settings = StsSettings { transcription, ..StsSettings::default() };
    let (mut solves, mut converged) = (0, 0);
    for name in &names {
        for &segments in &grids {
            let sc = Scenario { segments, ..Scenario::named(name).expect("a Table 10 spine") };
            let mut sts = SitToStand::new();
            let t = Instant::now();
            let cold = sts.solve(&sc, &settings).expect("valid");
            let cold_ms = t.elapsed().as_secs_f64() * 1e3;
            let stepped = Scenario { stiffness_factor: sc.stiffness_factor + 0.1, name: "custom".into(), ..sc.clone() };
            let t = Instant::now();
            let (warm, warm_started) = solve_warm_capped(&mut sts, &stepped, &settings, Some(&cold)).expect("valid");
            let how = if warm_started { "warm" } else { "warm→cold" };
            let warm_ms = t.elapsed().as_secs_f64() * 1e3;
            solves += 2;
            converged += cold.result.status.is_converged() as usize + warm.result.status.is_converged() as usize;
            let attempts: Vec<String> = cold.attempts.iter().map(|a| format!("{}:{}/{}", a.kind, a.status.as_str(), a.iterations)).collect();
            println!(
                "{} {name:22} {segments:3} | cold {:16} {:4} it {:8.0} ms hip {:7.2} ant {:6.2} J {:.6} [{}] | +0.1 {how:9} {:16} {:3} it {:7.0} ms hip {:7.2} ant {:6.2}",
                transcription.name(),
                cold.result.status.as_str(),
                cold.result.iterations,
                cold_ms,
                cold.result.peak_hip_flexion_deg,
                anteversion(&cold),
                cold.result.objective,
                attempts.join(" "),
                warm.result.status.as_str(),
                warm.result.iterations,
                warm_ms,
                warm.result.peak_hip_flexion_deg,
                anteversion(&warm),
            );
        }
    }
    println!("{converged} of {solves} solves converged");
}
