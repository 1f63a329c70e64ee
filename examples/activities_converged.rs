//! The activities that the planner solves on the paper's transcription (stand-to-sit, seated
//! reach, pick-up) built on the converged one instead (docs/activities.md, "On the converged
//! transcription"): per spine, the cold solve from each start of `ReachStart::ALL` (the lowest
//! converged objective kept, as `ActivitySolver::solve` keeps it), then a warm re-solve after a
//! stiffness step of +0.1 from it; both transcriptions side by side.
//!
//! `cargo run --profile test --example activities_converged [normal,stiff,…] [paper|converged|both]
//! [stand-to-sit,seated-reach,pick-up]`

use hipspine::activity::{build_activity_problem_from, Activity, ReachStart, TaskSettings, START_TIE_RELATIVE};
use hipspine::sts::{Scenario, SitToStand, StsSettings, StsSolution, Transcription};
use std::time::Instant;

fn solver(activity: Activity, start: ReachStart) -> SitToStand {
    SitToStand::with_builder(Box::new(move |sc: &Scenario, st: &StsSettings| {
        build_activity_problem_from(activity, &TaskSettings::default(), sc, st, start)
    }))
}

fn main() {
    let names: Vec<String> = match std::env::args().nth(1) {
        Some(list) => list.split(',').map(str::to_string).collect(),
        None => vec!["normal".into(), "stiff".into()],
    };
    let task = TaskSettings::default();
    let transcriptions: Vec<Transcription> = match std::env::args().nth(2).as_deref() {
        Some("paper") => vec![Transcription::Paper],
        Some("converged") => vec![Transcription::Converged],
        _ => vec![Transcription::Paper, Transcription::Converged],
    };
    let activities: Vec<Activity> = match std::env::args().nth(3) {
        Some(list) => list.split(',').map(|n| Activity::parse("activities", n).expect("an activity name")).collect(),
        None => vec![Activity::StandToSit, Activity::SeatedReach, Activity::PickUp],
    };
    for &transcription in &transcriptions {
        let settings = StsSettings { transcription, ..StsSettings::default() };
        for &activity in &activities {
            let starts: &[ReachStart] = if matches!(activity, Activity::SeatedReach | Activity::PickUp) { &ReachStart::ALL } else { &[ReachStart::Reach] };
            for name in &names {
                let sc = task.scenario_for(activity, &Scenario::named(name).expect("a Table 10 name"));
                let t = Instant::now();
                let mut best: Option<(ReachStart, StsSolution)> = None;
                let mut spent = 0;
                let mut per_start = Vec::new();
                for &start in starts {
                    let s = solver(activity, start).solve(&sc, &settings).expect("valid scenario");
                    spent += s.result.iterations;
                    per_start.push(format!("{}:{}/{} J {:.5}", start.name(), s.result.status.as_str(), s.result.iterations, s.result.objective));
                    let better = match &best {
                        None => true,
                        Some((_, b)) => s.result.status.is_converged() && (!b.result.status.is_converged() || s.result.objective < b.result.objective * (1.0 - START_TIE_RELATIVE)),
                    };
                    if better {
                        best = Some((start, s));
                    }
                }
                let cold_ms = t.elapsed().as_secs_f64() * 1e3;
                let (start, cold) = best.expect("one start at least");
                let stepped = Scenario { stiffness_factor: sc.stiffness_factor + 0.1, name: "custom".into(), ..sc.clone() };
                let t = Instant::now();
                let warm = solver(activity, start).solve_warm(&stepped, &settings, &cold).expect("valid scenario");
                let warm_ms = t.elapsed().as_secs_f64() * 1e3;
                let attempts: Vec<String> = warm.attempts.iter().map(|a| format!("{}:{}/{}", a.kind, a.status.as_str(), a.iterations)).collect();
                println!(
                    "{:9} {:13} {name:22} cold {:16} {:4} it {:6.0} ms peak {:7.2} | warm +0.1 {:16} {:3} it {:6.0} ms peak {:7.2} [{}] starts [{}]",
                    transcription.name(),
                    activity.name(),
                    cold.result.status.as_str(),
                    spent,
                    cold_ms,
                    cold.result.peak_hip_flexion_deg,
                    warm.result.status.as_str(),
                    warm.result.iterations,
                    warm_ms,
                    warm.result.peak_hip_flexion_deg,
                    attempts.join(" "),
                    per_start.join(", ")
                );
            }
        }
    }
}
