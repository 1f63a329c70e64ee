//! What the page shows for the activities: one activity's solve ([`ActivityView`], from an
//! [`ActivitySession`] that keeps that activity's warm start, one per page worker) and the
//! union of the chosen activities ([`UnionView`]: Eq. (11) over their union, computed here from
//! the motions the workers returned, never in the page), with the plots and the sentences the
//! page shows.

use super::cup::{min_aid_maps, optimise_cup_for_activities, ActivityInstant, ActivityMotion, PerActivityCup};
use super::{Activity, ActivityResult, ActivitySolution, ActivitySolver};
use crate::error::InputError;
use crate::implant::{aid_trajectory, HipMotion};
use crate::planner::session::frames_seated;
use crate::planner::{CupRequest, FramesView, PlanRequest, WARM_START_ITERATION_CAP};
use crate::plot::{AidMapPlot, LineKind, ShadedBand, TimeSeries, TimeSeriesPlot};
use crate::sts::{SolveStatus, StsSettings};

/// One activity's predicted motion as the page shows it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ActivityView {
    pub activity: Activity,
    pub status: SolveStatus,
    pub converged: bool,
    /// A plain-words explanation when not converged.
    pub message: String,
    pub iterations: usize,
    pub solve_ms: f64,
    pub warm_started: bool,
    pub segments: usize,
    /// The transcription solved (`motion.mesh`), the sit-to-stand's.
    pub mesh: crate::sts::Transcription,
    pub time_s: Vec<f64>,
    pub percent_motion: Vec<f64>,
    pub pelvic_tilt_deg: Vec<f64>,
    pub hip_flexion_deg: Vec<f64>,
    pub peak_hip_flexion_deg: f64,
    /// The activity in words: its seat, its reach, its peak ([`describe`]).
    pub summary: String,
    /// When the motion is strained (`sts::STRAIN_SHARE`), what that means, in the words of the
    /// sit-to-stand's motion fact (`planner::answer::strained_sentence`); `None` otherwise.
    pub strained_text: Option<String>,
    pub frames: FramesView,
}

/// The model's hip flexion limit (deg): the upper end of its range (`JOINT_RANGE_DEG`).
pub const HIP_MAX_DEG: f64 = crate::model::anthropometry::JOINT_RANGE_DEG[2].1;

/// How close to [`HIP_MAX_DEG`] a peak counts as at the limit (deg): the solver's bound
/// tolerance leaves a peak on the bound 0.00–0.04° below it (docs/activities.md).
pub const AT_HIP_LIMIT_DEG: f64 = 0.05;

/// The activity's own description of a solved motion (the CLI's summary line and the page's):
/// a rise names its seat-off, a lowering its seat contact, a reach where the hands went.
pub fn describe(r: &ActivityResult) -> String {
    let s = &r.result;
    let mut peak = format!("peak hip flexion {:.1}°", s.peak_hip_flexion_deg);
    if s.peak_hip_flexion_deg >= HIP_MAX_DEG - AT_HIP_LIMIT_DEG {
        // the motion is bounded by the model's hip range here, not by the task
        peak += &format!(", at the model's hip range limit ({HIP_MAX_DEG:.0}°)");
    }
    let seat = match r.seat_contact_percent {
        Some([on, _]) if r.activity == Activity::StandToSit => format!("the seat takes the weight from {on:.0} % of the motion"),
        Some(_) if matches!(r.activity, Activity::SitToStand | Activity::LowChair) => format!("seat-off at {:.0} %", s.seat_off_percent),
        Some(_) => "seated throughout".to_string(),
        None => "no seat".to_string(),
    };
    let reach = match (r.reach_window_percent, r.reach_shortfall_m) {
        (Some([a, b]), Some(short)) if short > 0.0 => {
            format!("; over {a:.0}–{b:.0} % the hands stay {short:.2} m short of the target (this spine cannot reach it)")
        }
        (Some([a, b]), _) => format!("; the hands at the target over {a:.0}–{b:.0} %"),
        _ => String::new(),
    };
    let knee = match r.activity {
        Activity::PickUp => {
            let k = s.joint_angles_deg.get("knee").map(|v| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)).unwrap_or(f64::NAN);
            format!("; peak knee flexion {k:.1}°")
        }
        _ => String::new(),
    };
    format!("{}: {peak}; {seat}{reach}{knee}", r.activity.name())
}

/// One activity's solves for the page: the last converged solution is the next warm start
/// (capped at [`WARM_START_ITERATION_CAP`] iterations, then a cold solve, as the sit-to-stand's
/// [`crate::planner::PlannerSession`]).
pub struct ActivitySession {
    pub activity: Activity,
    solver: Option<ActivitySolver>,
    /// The last converged solution and the transcription it was solved on.
    anchor: Option<(crate::sts::Transcription, ActivitySolution)>,
    progress: Option<Box<dyn FnMut(usize)>>,
}

impl ActivitySession {
    pub fn new(activity: Activity) -> ActivitySession {
        ActivitySession { activity, solver: None, anchor: None, progress: None }
    }

    /// Forgets the warm start: the next plan is a cold solve, as the CLI's.
    pub fn reset(&mut self) {
        self.anchor = None;
    }

    /// Sets (or clears) the progress callback of the next solves.
    pub fn set_progress(&mut self, progress: Option<Box<dyn FnMut(usize)>>) {
        self.progress = progress;
    }

    /// Solves this activity for `request` (its spine, patient, seat, motion grid and activity
    /// inputs; radiographs fitted as the sit-to-stand's are). `now_ms`: the caller's clock.
    pub fn plan(&mut self, request: &PlanRequest, now_ms: &dyn Fn() -> f64) -> Result<ActivityView, InputError> {
        request.validate()?;
        let task = request.activities.task()?;
        let (scenario, settings) = (request.scenario()?, request.settings()?);
        let (scenario, settings) = if request.radiographs.is_blank() {
            (scenario, settings)
        } else {
            let f = crate::radiograph::fit_radiographs(&scenario, &settings, &request.radiographs)?;
            (f.scenario, f.settings)
        };
        if self.solver.as_ref().map(|s| s.task != task).unwrap_or(true) {
            self.solver = Some(ActivitySolver::new(self.activity, &task)?);
        }
        let solver = self.solver.as_mut().expect("set above");
        solver.set_progress(self.progress.take());
        let t0 = now_ms();
        let mut warm_started = false;
        let mut spent = 0;
        let mut solved = None;
        // a solution of the other mesh would only be interpolated as a guess: solved cold instead
        // (as the sit-to-stand's session)
        if self.anchor.as_ref().is_some_and(|(mesh, _)| *mesh != settings.transcription) {
            self.anchor = None;
        }
        if let Some((_, anchor)) = &self.anchor {
            let capped = StsSettings { max_iterations: WARM_START_ITERATION_CAP, ..settings.clone() };
            let warm = solver.solve_warm(&scenario, &capped, anchor)?;
            if warm.result.result.status.is_converged() {
                warm_started = true;
                solved = Some(warm);
            } else {
                spent = warm.result.result.iterations;
            }
        }
        let mut sol = match solved {
            Some(s) => s,
            None => solver.solve(&scenario, &settings)?,
        };
        self.progress = None;
        sol.result.result.iterations += spent;
        sol.result.result.solve_ms = now_ms() - t0;
        if sol.result.result.status.is_converged() {
            self.anchor = Some((settings.transcription, sol.clone()));
        }
        let r = &sol.result;
        let ankle = sol.solution.problem.functions.model.feet.ankle_height_m;
        let n = r.result.time_s.len();
        // the chair under the seated frame: the first for a motion that starts seated, the last
        // for the stand-to-sit, none for the pick-up
        let seated = match self.activity {
            Activity::PickUp => None,
            Activity::StandToSit => Some(n.saturating_sub(1)),
            _ => Some(0),
        };
        let s = &r.result;
        Ok(ActivityView {
            activity: self.activity,
            status: s.status,
            converged: s.status.is_converged(),
            message: s.status.message().to_string(),
            iterations: s.iterations,
            solve_ms: s.solve_ms,
            warm_started,
            segments: scenario.segments,
            mesh: settings.transcription,
            time_s: s.time_s.clone(),
            percent_motion: s.percent_motion.clone(),
            pelvic_tilt_deg: s.pelvic_tilt_deg.clone(),
            hip_flexion_deg: s.hip_flexion_deg.clone(),
            peak_hip_flexion_deg: s.peak_hip_flexion_deg,
            summary: describe(r),
            strained_text: crate::planner::answer::strained_sentence(&s.strained_joints()),
            frames: frames_seated(s, ankle, seated),
        })
    }
}

/// One chosen activity's motion as the page hands it back for the union (the fields of an
/// [`ActivityView`] or of the sit-to-stand's `SimulationView`, degrees).
#[derive(Clone, Debug, serde::Deserialize)]
pub struct MotionOfActivity {
    pub activity: Activity,
    pub time_s: Vec<f64>,
    pub hip_flexion_deg: Vec<f64>,
    pub pelvic_tilt_deg: Vec<f64>,
    pub status: SolveStatus,
    pub peak_hip_flexion_deg: f64,
}

/// The union's plots: each activity's hip flexion, and its AID at the union's cup.
#[derive(Clone, Debug, serde::Serialize)]
pub struct UnionPlots {
    pub hip_flexion: TimeSeriesPlot,
    pub aid: TimeSeriesPlot,
    /// The minimum-AID maps over inclination × anteversion: the union's first (its cup marked),
    /// then each activity's (its own optimum marked), on the plan's map grid.
    pub maps: Vec<AidMapPlot>,
}

/// The cup for the union of the chosen activities, as the page's card shows it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct UnionView {
    pub activities: Vec<Activity>,
    pub inclination_deg: f64,
    pub anteversion_deg: f64,
    pub min_aid_deg: f64,
    pub anteversion_at_bound: bool,
    /// Where the union's minimum binds, and the minimum on each rim side.
    pub binding: ActivityInstant,
    pub anterior: Option<ActivityInstant>,
    pub posterior: Option<ActivityInstant>,
    pub per_activity: Vec<PerActivityCup>,
    /// The chosen activities whose solve did not converge (their last iterate is in the union).
    pub not_converged: Vec<Activity>,
    /// The recommendation in words, and where it binds on both rim sides.
    pub summary: String,
    pub binding_text: String,
    pub plots: UnionPlots,
}

fn instant_text(i: &ActivityInstant) -> String {
    // no "-0.0°" for a hip a hair into extension
    let tidy = |x: f64| if x.abs() < 0.05 { 0.0 } else { x };
    format!("{} at {:.0} % of its motion (hip flexion {:.1}°, {:.1}°)", i.activity.name(), i.percent_of_motion, tidy(i.hip_flexion_deg), tidy(i.aid_deg))
}

/// Eq. (11) over the union of `motions` with the cup inputs of `cup`: the page's union card and
/// its plots.
pub fn union_view(cup: &CupRequest, motions: &[MotionOfActivity]) -> Result<UnionView, InputError> {
    cup.validate()?;
    let implant = cup.implant.to_implant()?;
    let mut ms = Vec::with_capacity(motions.len());
    for m in motions {
        if ms.iter().any(|x: &ActivityMotion| x.activity == m.activity) {
            return Err(InputError::new("chosen", format!("activity `{}` is listed twice", m.activity.name())));
        }
        let rad = |v: &[f64]| v.iter().map(|d| d.to_radians()).collect::<Vec<f64>>();
        ms.push(ActivityMotion {
            activity: m.activity,
            motion: HipMotion::new(m.time_s.clone(), rad(&m.hip_flexion_deg), rad(&m.pelvic_tilt_deg))?,
            status: m.status,
            peak_hip_flexion_deg: m.peak_hip_flexion_deg,
        });
    }
    let u = optimise_cup_for_activities(&implant, &ms, &cup.optimiser_settings())?;
    let rec = &u.recommendation;
    let mut hip = Vec::new();
    let mut aid = Vec::new();
    for (k, m) in ms.iter().enumerate() {
        let pm: Vec<f64> = (0..m.motion.len()).map(|i| m.motion.percent_of_motion(i)).collect();
        let t = aid_trajectory(&implant, &rec.cup, &m.motion)?;
        let colour = Some(Activity::ALL.iter().position(|a| *a == m.activity).unwrap_or(k));
        hip.push(TimeSeries {
            name: m.activity.name().into(),
            percent_motion: pm.clone(),
            values_deg: m.motion.hip_flexion_rad.iter().map(|r| r.to_degrees()).collect(),
            line: LineKind::Solid,
            colour,
        });
        aid.push(TimeSeries {
            name: m.activity.name().into(),
            percent_motion: pm,
            values_deg: t.aid_rad.iter().map(|r| r.to_degrees()).collect(),
            line: LineKind::Solid,
            colour,
        });
    }
    let (inc, ant) = (rec.cup.inclination_deg(), rec.cup.anteversion_deg());
    let mut maps = Vec::new();
    for (name, scan) in min_aid_maps(&implant, &ms, &crate::planner::analysis::map_grid())? {
        let m = crate::planner::analysis::aid_map(&scan);
        let optimum = if name == "union" {
            Some(crate::plot::CupOrientation { inclination_deg: inc, anteversion_deg: ant })
        } else {
            u.per_activity
                .iter()
                .find(|p| p.activity.name() == name)
                .map(|p| crate::plot::CupOrientation { inclination_deg: p.recommended_inclination_deg, anteversion_deg: p.recommended_anteversion_deg })
        };
        maps.push(AidMapPlot {
            title: if name == "union" { "Minimum AID over every chosen activity".into() } else { format!("Minimum AID: {name}") },
            inclination_deg: m.inclination_deg,
            anteversion_deg: m.anteversion_deg,
            min_aid_deg: m.min_aid_deg,
            show_lewinnek: true,
            optimum,
            manual: None,
            probability: None,
            robust: None,
        });
    }
    let plots = UnionPlots {
        maps,
        hip_flexion: TimeSeriesPlot {
            title: "Hip flexion by activity".into(),
            y_label: "hip flexion (°)".into(),
            series: hip,
            ..TimeSeriesPlot::default()
        },
        aid: TimeSeriesPlot {
            title: format!("AID by activity at the union's cup {inc:.1}°/{ant:.1}°"),
            y_label: "θ_AID (°)".into(),
            series: aid,
            band: Some(ShadedBand { label: "impingement (θ ≤ 0)".into(), y_min_deg: None, y_max_deg: Some(0.0) }),
            ..TimeSeriesPlot::default()
        },
    };
    let names: Vec<&str> = ms.iter().map(|m| m.activity.name()).collect();
    let not_converged: Vec<Activity> = ms.iter().filter(|m| !m.status.is_converged()).map(|m| m.activity).collect();
    let min_aid = rec.min_aid_rad.to_degrees();
    let summary = format!(
        "For {} together (Eq. 11 over the union): inclination {inc:.1}°, anteversion {ant:.1}°, minimum AID {min_aid:.1}°{}.",
        names.join(", "),
        if rec.anteversion_at_bound { " (the anteversion sits on its search bound)" } else { "" }
    );
    let binding_text = match (&u.anterior, &u.posterior) {
        (Some(a), Some(p)) if (a.aid_deg - p.aid_deg).abs() < 0.5 => {
            format!("Balanced: anterior rim in {}; posterior rim in {}.", instant_text(a), instant_text(p))
        }
        _ => format!("Binding: {} rim in {}.", u.binding.side.name(), instant_text(&u.binding)),
    };
    Ok(UnionView {
        activities: ms.iter().map(|m| m.activity).collect(),
        inclination_deg: inc,
        anteversion_deg: ant,
        min_aid_deg: min_aid,
        anteversion_at_bound: rec.anteversion_at_bound,
        binding: u.binding.clone(),
        anterior: u.anterior.clone(),
        posterior: u.posterior.clone(),
        per_activity: u.per_activity.clone(),
        not_converged,
        summary,
        binding_text,
        plots,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(activity: Activity, peak_deg: f64, low_deg: f64) -> MotionOfActivity {
        let n = 41;
        let time_s: Vec<f64> = (0..n).map(|k| k as f64 * 0.05).collect();
        let hip_flexion_deg: Vec<f64> =
            (0..n).map(|k| low_deg + (peak_deg - low_deg) * (std::f64::consts::PI * k as f64 / (n - 1) as f64).sin().powi(2)).collect();
        MotionOfActivity { activity, time_s, pelvic_tilt_deg: vec![0.0; n], hip_flexion_deg, status: SolveStatus::Converged, peak_hip_flexion_deg: peak_deg }
    }

    /// A session that changes mesh solves the new one cold (the other mesh's solution is no warm
    /// start), then warm-starts on it; each view names its mesh.
    #[test]
    fn a_mesh_change_is_solved_cold_and_the_next_plan_on_it_warm() {
        let clock = || 0.0;
        let request = |mesh: &str, stiffness: f64| {
            let mut r = PlanRequest::default();
            r.motion.mesh = mesh.into();
            r.motion.segments = 10.0;
            r.spine.stiffness_factor = stiffness;
            r
        };
        let mut session = ActivitySession::new(Activity::StandToSit);
        let paper = session.plan(&request("paper", 1.0), &clock).unwrap();
        assert!(paper.converged && !paper.warm_started && paper.mesh == crate::sts::Transcription::Paper);
        let cold = session.plan(&request("converged", 1.0), &clock).unwrap();
        assert!(cold.converged && !cold.warm_started && cold.mesh == crate::sts::Transcription::Converged, "{}", cold.status);
        // Hermite–Simpson with junctions: more points than the paper's trapezoid on the same grid
        assert!(cold.time_s.len() > paper.time_s.len());
        let warm = session.plan(&request("converged", 1.1), &clock).unwrap();
        assert!(warm.converged && warm.warm_started, "{}", warm.status);
    }

    #[test]
    fn the_union_view_names_both_rims_and_is_never_worse_than_a_single_plan() {
        let ms = vec![motion(Activity::SeatedReach, 115.0, 60.0), motion(Activity::SitToStand, 95.0, -15.0)];
        let v = union_view(&CupRequest::default(), &ms).unwrap();
        assert_eq!(v.activities, vec![Activity::SeatedReach, Activity::SitToStand]);
        for p in &v.per_activity {
            assert!(v.min_aid_deg >= p.min_aid_on_union_deg - 1e-9, "{p:?}");
        }
        assert!(v.binding_text.contains("seated-reach") && v.binding_text.contains("sit-to-stand"), "{}", v.binding_text);
        assert_eq!(v.plots.hip_flexion.series.len(), 2);
        // the AID curves are at the union's cup: their smallest value is the union's minimum
        let lowest = v.plots.aid.series.iter().flat_map(|s| s.values_deg.iter().cloned()).fold(f64::INFINITY, f64::min);
        assert!((lowest - v.min_aid_deg).abs() < 1e-9);
        assert!(v.not_converged.is_empty());
        // the maps: the union's, then each activity's; the union's map is the pointwise minimum
        // of the activities' (a cup's minimum over the union is its worst activity), and its
        // marked cup is the union's recommendation
        let names: Vec<&str> = v.plots.maps.iter().map(|m| m.title.as_str()).collect();
        assert_eq!(names, ["Minimum AID over every chosen activity", "Minimum AID: seated-reach", "Minimum AID: sit-to-stand"]);
        let (union, a, b) = (&v.plots.maps[0], &v.plots.maps[1], &v.plots.maps[2]);
        for k in 0..union.min_aid_deg.len() {
            assert!((union.min_aid_deg[k] - a.min_aid_deg[k].min(b.min_aid_deg[k])).abs() < 1e-9, "cell {k}");
        }
        let o = union.optimum.as_ref().unwrap();
        assert!((o.inclination_deg - v.inclination_deg).abs() < 1e-12 && (o.anteversion_deg - v.anteversion_deg).abs() < 1e-12);
        assert_eq!(a.optimum.as_ref().unwrap().anteversion_deg, v.per_activity.iter().find(|p| p.activity == Activity::SeatedReach).unwrap().recommended_anteversion_deg);
        let twice = vec![motion(Activity::PickUp, 100.0, 0.0), motion(Activity::PickUp, 90.0, 0.0)];
        assert_eq!(union_view(&CupRequest::default(), &twice).unwrap_err().field, "chosen");
    }
}
