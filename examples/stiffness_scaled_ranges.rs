//! A sensitivity of the activities to one modelling assumption (docs/activities.md, "A stiff
//! spine with smaller ranges"): the lumbar ranges of motion fixed at their in-vivo values for
//! every stiffness factor (the model's default, the paper's), against ranges that shrink with the
//! factor to the rotation under the moment that brings the factor-1 level to its range
//! (`StsSettings::stiffness_scaled_ranges`). Per activity and spine, `ActivitySolver::solve` on
//! the converged mesh (every start the planner tries) with each setting: status, iterations, peak
//! hip flexion, for the reaches how far the hands stay from the target, and for the sit-to-stand
//! the recommended cup (Eq. 11, default implant and inclination range, as `hipspine
//! optimize-cup`). First the ranges themselves per level at each factor.
//!
//! `cargo run --profile test --example stiffness_scaled_ranges [normal,stiff,…]
//! [sit-to-stand,stand-to-sit,seated-reach,pick-up,low-chair]`

use hipspine::activity::{Activity, ActivitySolver, TaskSettings};
use hipspine::implant::{optimise_cup, Implant, OptimiserSettings};
use hipspine::model::lumbar_ranges_under_reference_moment;
use hipspine::spine::LumbarLevel;
use hipspine::sts::{Scenario, StsSettings, Transcription};

fn main() {
    let names: Vec<String> = match std::env::args().nth(1) {
        Some(list) => list.split(',').map(str::to_string).collect(),
        None => vec!["normal".into(), "stiff".into()],
    };
    let activities: Vec<Activity> = match std::env::args().nth(2) {
        Some(list) => list.split(',').map(|n| Activity::parse("activities", n).expect("an activity name")).collect(),
        None => vec![Activity::SitToStand, Activity::StandToSit, Activity::SeatedReach, Activity::PickUp],
    };
    for k in [1.0, 1.5, 3.0] {
        let mut line = format!("ranges at factor {k}: ");
        let (mut flex, mut ext) = (0.0, 0.0);
        for (level, (lo, hi)) in LumbarLevel::ALL.iter().zip(lumbar_ranges_under_reference_moment(k)) {
            let (a, b) = (lo.to_degrees(), hi.to_degrees());
            flex += b;
            ext += a;
            line += &format!("{level:?} {a:.2}…{b:.2}°; ");
        }
        println!("{line}flexion {flex:.1}°, extension {:.1}° in all", -ext);
    }
    let task = TaskSettings::default();
    for &activity in &activities {
        for name in &names {
            let scenario = Scenario::named(name).expect("a Table 10 name");
            let mut line = format!("{} {name}:", activity.name());
            for scaled in [false, true] {
                let settings = StsSettings { transcription: Transcription::Converged, stiffness_scaled_ranges: scaled, ..StsSettings::default() };
                let mut solver = ActivitySolver::new(activity, &task).expect("valid task");
                let s = solver.solve(&scenario, &settings).expect("valid scenario");
                let r = &s.solution.result;
                let mut short = s.result.reach_shortfall_m.map(|m| format!(", hands {:.3} m short", m)).unwrap_or_default();
                if activity == Activity::SitToStand {
                    let motion = r.hip_motion().expect("a solved motion");
                    let cup = optimise_cup(&Implant::default(), &motion, &OptimiserSettings::default()).expect("valid inputs");
                    short += &format!(", cup {:.2}° / {:.2}°", cup.cup.inclination_deg(), cup.cup.anteversion_deg());
                }
                line += &format!(
                    "  {}: {} ({} it.), peak hip {:.2}°, J {:.5}{short};",
                    if scaled { "scaled ranges" } else { "in-vivo ranges" },
                    r.status,
                    r.iterations,
                    r.peak_hip_flexion_deg,
                    r.objective
                );
            }
            println!("{line}");
        }
    }
}
