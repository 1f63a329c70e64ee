//! The activities for many spines at once: independent cold solves shared among worker threads,
//! and the Table 10 scenarios with one column group per chosen activity and the union's cup.

use super::cup::{optimise_cup_for_activities, ActivityMotion, UnionRecommendation};
use super::{Activity, ActivitySolution, ActivitySolver, TaskSettings};
use crate::error::InputError;
use crate::implant::{Implant, OptimiserSettings};
use crate::sts::{Scenario, StsSettings, SCENARIO_NAMES};

/// Cold solves of `jobs` (activity, scenario), in their order, on `threads` workers (1: in the
/// calling thread); each worker keeps one solver per activity.
pub fn solve_all(jobs: &[(Activity, Scenario)], settings: &StsSettings, task: &TaskSettings, threads: usize) -> Vec<Result<ActivitySolution, InputError>> {
    let solve_one = |solvers: &mut Vec<ActivitySolver>, job: &(Activity, Scenario)| -> Result<ActivitySolution, InputError> {
        let (a, sc) = job;
        if !solvers.iter().any(|s| s.activity == *a) {
            solvers.push(ActivitySolver::new(*a, task)?);
        }
        let s = solvers.iter_mut().find(|s| s.activity == *a).expect("pushed above");
        s.solve(sc, settings)
    };
    #[cfg(not(target_arch = "wasm32"))]
    if threads > 1 && jobs.len() > 1 {
        use std::sync::atomic::{AtomicUsize, Ordering};
        use std::sync::Mutex;
        let next = AtomicUsize::new(0);
        let slots: Vec<Mutex<Option<Result<ActivitySolution, InputError>>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
        std::thread::scope(|scope| {
            for _ in 0..threads.min(jobs.len()) {
                scope.spawn(|| {
                    let mut solvers: Vec<ActivitySolver> = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= jobs.len() {
                            break;
                        }
                        let solved = solve_one(&mut solvers, &jobs[i]);
                        *slots[i].lock().expect("a solve does not poison its slot") = Some(solved);
                    }
                });
            }
        });
        return slots.into_iter().map(|m| m.into_inner().expect("no worker panicked").expect("every job was taken")).collect();
    }
    let _ = threads;
    let mut solvers = Vec::new();
    jobs.iter().map(|j| solve_one(&mut solvers, j)).collect()
}

/// The motions of solved activities for the cup analysis.
pub fn motions(solutions: &[ActivitySolution]) -> Result<Vec<ActivityMotion>, InputError> {
    solutions
        .iter()
        .map(|s| {
            Ok(ActivityMotion {
                activity: s.result.activity,
                motion: s.result.result.hip_motion()?,
                status: s.result.result.status,
                peak_hip_flexion_deg: s.result.result.peak_hip_flexion_deg,
            })
        })
        .collect()
}

/// One scenario with the chosen activities: the union's cup and each activity's own.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ActivityRow {
    pub scenario: String,
    pub union_anteversion_deg: f64,
    pub union_min_aid_deg: f64,
    pub binding_activity: Activity,
    pub binding_percent: f64,
    pub binding_side: String,
    /// Every activity's solve converged.
    pub all_converged: bool,
    pub per_activity: Vec<super::cup::PerActivityCup>,
}

/// The eight Table 10 scenarios with `activities` (cold solves on `threads` workers; `segments`
/// overrides the default grid).
pub fn activity_table(
    settings: &StsSettings,
    task: &TaskSettings,
    implant: &Implant,
    segments: Option<usize>,
    activities: &[Activity],
    threads: usize,
) -> Result<Vec<ActivityRow>, InputError> {
    let mut jobs = Vec::new();
    for name in SCENARIO_NAMES {
        let mut sc = Scenario::named(name)?;
        if let Some(s) = segments {
            sc.segments = s;
        }
        for a in activities {
            jobs.push((*a, sc.clone()));
        }
    }
    let solved = solve_all(&jobs, settings, task, threads);
    let mut solved = solved.into_iter();
    let mut rows = Vec::new();
    for name in SCENARIO_NAMES {
        let sols: Vec<ActivitySolution> = (0..activities.len()).map(|_| solved.next().expect("one per job")).collect::<Result<_, _>>()?;
        let ms = motions(&sols)?;
        let u: UnionRecommendation = optimise_cup_for_activities(implant, &ms, &OptimiserSettings::default())?;
        rows.push(ActivityRow {
            scenario: name.to_string(),
            union_anteversion_deg: u.recommendation.cup.anteversion_deg(),
            union_min_aid_deg: u.recommendation.min_aid_rad.to_degrees(),
            binding_activity: u.binding.activity,
            binding_percent: u.binding.percent_of_motion,
            binding_side: u.binding.side.name().into(),
            all_converged: sols.iter().all(|s| s.result.result.status.is_converged()),
            per_activity: u.per_activity,
        });
    }
    Ok(rows)
}
