//! A planning session: one plan request in, everything the page shows out, with warm starts
//! between neighbouring requests and the normal-spine reference of the current patient.

use super::analysis::analyse_cup;
use super::export::trajectories_csv;
use super::request::PlanRequest;
use crate::error::InputError;
use crate::implant::{classify_patient, CupAnalysis, PatientCategory};
use crate::sts::{Scenario, SitToStand, StsResult, StsSettings, StsSolution};
use crate::views::{planner_plots, MotionSeries, PlannerPlots};

/// The solver's account of the motion solve, and the motion's clinical numbers.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SimulationView {
    pub scenario: String,
    /// How the solve ended (its stable string form in JSON).
    pub status: crate::sts::SolveStatus,
    pub converged: bool,
    /// A plain-words explanation when not converged.
    pub message: String,
    pub iterations: usize,
    /// The NLP tolerance the motion meets (`None`: it did not converge).
    pub nlp_tolerance: Option<f64>,
    pub solve_ms: f64,
    pub warm_started: bool,
    /// True when only the cup inputs changed and the previous motion was reused.
    pub reused_motion: bool,
    pub segments: usize,
    /// The transcription solved (`motion.mesh`: "paper" or "converged").
    pub mesh: crate::sts::Transcription,
    pub objective: f64,
    pub time_s: Vec<f64>,
    pub percent_motion: Vec<f64>,
    pub pelvic_tilt_deg: Vec<f64>,
    pub lumbar_lordosis_deg: Vec<f64>,
    pub hip_flexion_deg: Vec<f64>,
    pub delta_ss_deg: f64,
    pub delta_ll_deg: f64,
    pub peak_hip_flexion_deg: f64,
    /// The joints whose peak torque reaches `sts::STRAIN_SHARE` of their strength, with
    /// that share (`StsResult::strained_joints`; empty for most motions).
    pub strained_joints: Vec<(String, f64)>,
}

/// The stick figure: a template (bones, ground, chair) and the point positions at every sample.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FramesView {
    pub template: crate::plot::StickFigurePlot,
    pub points: Vec<Vec<crate::plot::BodyPoint>>,
}

/// Everything the page shows for one plan.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlanView {
    pub simulation: SimulationView,
    pub cup: CupAnalysis,
    pub category: PatientCategory,
    pub plots: PlannerPlots,
    pub frames: FramesView,
    /// The full trajectories as CSV (the page's export).
    pub csv: String,
    /// The fit to the patient's radiographs, when the request has any (left out otherwise, so
    /// a plan without radiographs serialises as before).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radiographs: Option<crate::radiograph::RadiographView>,
    /// Every sentence the page shows about this plan, written by the core.
    pub answer: super::answer::AnswerText,
}

/// Names of the stick-figure points, in the order of [`StsResult::joint_positions_m`].
pub const FIGURE_POINTS: [&str; 11] = ["ankle", "knee", "hip", "S1", "L5", "L4", "L3", "L2", "L1", "T6", "head"];

fn motion_series(r: &StsResult) -> MotionSeries {
    MotionSeries {
        percent_motion: r.percent_motion.clone(),
        pelvic_tilt_deg: r.pelvic_tilt_deg.clone(),
        lumbar_lordosis_deg: r.lumbar_lordosis_deg.clone(),
        hip_flexion_deg: r.hip_flexion_deg.clone(),
    }
}

fn frames(r: &StsResult, ankle_height_m: f64) -> FramesView {
    frames_seated(r, ankle_height_m, Some(0))
}

/// The stick figure of `r` with the chair under the frame `seated` (none: no chair).
pub(crate) fn frames_seated(r: &StsResult, ankle_height_m: f64, seated: Option<usize>) -> FramesView {
    use crate::plot::{BodyPoint, Bone, ChairOutline, StickFigurePlot};
    let bones = FIGURE_POINTS
        .windows(2)
        .map(|w| Bone { from: w[0].into(), to: w[1].into(), highlighted: w[0] == "hip" })
        .collect();
    let points: Vec<Vec<BodyPoint>> = r
        .joint_positions_m
        .iter()
        .map(|fig| fig.iter().zip(FIGURE_POINTS).map(|(p, name)| BodyPoint { name: name.into(), x_m: p[0], y_m: p[1] }).collect())
        .collect();
    let (hip0, knee0) = r.joint_positions_m.get(seated.unwrap_or(0)).map(|f| (f[2], f[1])).unwrap_or(([0.0, 0.5], [0.3, 0.5]));
    let template = StickFigurePlot {
        title: String::new(),
        points: Vec::new(),
        bones,
        ground_y_m: -ankle_height_m,
        chair: seated.map(|_| ChairOutline { seat_height_m: hip0[1] - 0.02, seat_front_x_m: knee0[0] - 0.1, seat_back_x_m: hip0[0] - 0.3 }),
        critical: false,
    };
    FramesView { template, points }
}

/// Where the last plan's time went (milliseconds on the caller's clock), for profiling the page
/// (the wasm `Planner::last_timings`). Not part of the view: the plan's JSON is unchanged.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct PlanTimings {
    /// Validation and the radiograph fit.
    pub fit_ms: f64,
    /// The patient's motion (0 when reused).
    pub solve_ms: f64,
    /// The normal-spine reference (0 when the cached one applied).
    pub reference_ms: f64,
    /// How the reference was obtained: "cached", "same" (the patient is the normal spine),
    /// "cold" or "warm".
    pub reference: &'static str,
    /// Eq. 11 and the Lewinnek map.
    pub cup_ms: f64,
    /// Category, plots, frames, CSV, answer text and the radiographs view.
    pub view_ms: f64,
    pub total_ms: f64,
}

/// Iterations a warm start may take before the session falls back to a cold start.
pub const WARM_START_ITERATION_CAP: usize = 60;

/// One motion: warm-started from `anchor`, capped at [`WARM_START_ITERATION_CAP`] iterations
/// (a warm start is fast when it works but can wander on a perturbed problem), else, or when that
/// did not converge, cold with the same solver (its iterations then count the warm attempt's
/// too). Returns the solution and whether the warm start gave it. The session's patient and
/// reference and the cohort batch's warm chain all solve this way.
pub fn solve_warm_capped(sts: &mut SitToStand, scenario: &Scenario, settings: &StsSettings, anchor: Option<&StsSolution>) -> Result<(StsSolution, bool), InputError> {
    let mut spent = 0;
    if let Some(anchor) = anchor {
        let capped = StsSettings { max_iterations: WARM_START_ITERATION_CAP, ..settings.clone() };
        let warm = sts.solve_warm(scenario, &capped, anchor)?;
        if warm.result.status.is_converged() {
            return Ok((warm, true));
        }
        spent = warm.result.iterations;
    }
    let mut cold = sts.solve(scenario, settings)?;
    cold.result.iterations += spent;
    Ok((cold, false))
}

/// A planning session: keeps the last solution (warm starts for slider moves) and the normal-spine
/// reference of the current patient.
pub struct PlannerSession {
    sts: SitToStand,
    settings: StsSettings,
    /// The last converged solution (reused as is when only the cup inputs change).
    last: Option<(Scenario, StsSolution)>,
    /// The last converged solution, cold or warm: the source of the next warm start. Measured
    /// on a stiffness walk 1.0 → 2.0 → 1.0 in steps of 0.05 (polished solves, 5e-5): every warm
    /// start converged in 1–52 iterations and agreed with a cold solve of the same setting to
    /// 0.08° of peak hip flexion (one cold solve was the outlier, by 1.7°), back at 1.05 to
    /// 0.002°. (Chained warm starts had wandered with the earlier 1e-4 cold anchors.)
    anchor: Option<StsSolution>,
    /// The normal spine of the current patient and postures (the plots' reference curves).
    /// A radiograph edit refits the seated pelvis, so each one asks for a new reference; solved
    /// cold, it took 340–630 ms of a page edit's 480–860 (web-tests/bench-page.mjs), warm 50–120.
    /// Warm and cold references of the same edits differ by at most 0.06° of hip flexion and
    /// pelvic tilt and 0.12° of lordosis on the paper's mesh; on the converged mesh the cold
    /// solve of two of four edits ends on a worse stationary point, 0.29° of hip flexion away
    /// (tests/warm_reference.rs); no number of the plan but
    /// these curves depends on it.
    reference: Option<(Scenario, StsResult)>,
    /// The last converged normal-spine reference: the warm start of the next one, when a new
    /// posture (a radiograph edit refits the seated pelvis, so the settings change) or a new
    /// patient size asks for a new reference.
    reference_anchor: Option<StsSolution>,
    /// Warm-start the reference from `reference_anchor` (the default); `false`: every new
    /// reference is solved cold, as before (the page benchmark's side-by-side).
    warm_reference: bool,
    /// The solver of the references (its own, so the patient's progress callback is not called).
    reference_sts: SitToStand,
    timings: PlanTimings,
}

impl Default for PlannerSession {
    fn default() -> Self {
        PlannerSession {
            sts: SitToStand::new(),
            settings: StsSettings::default(),
            last: None,
            anchor: None,
            reference: None,
            reference_anchor: None,
            warm_reference: true,
            reference_sts: SitToStand::new(),
            timings: PlanTimings::default(),
        }
    }
}

impl PlannerSession {
    pub fn new() -> Self {
        Self::default()
    }

    /// The hip motion of the last plan kept for reuse (what the placement analysis integrates
    /// over, off the solve path), if any.
    pub fn last_motion(&self) -> Option<crate::implant::HipMotion> {
        self.last.as_ref().and_then(|(_, s)| s.result.hip_motion().ok())
    }

    /// Where the last plan's time went.
    pub fn last_timings(&self) -> &PlanTimings {
        &self.timings
    }

    /// The normal-spine reference of the last plan (its motion, status and objective), if one.
    pub fn reference_result(&self) -> Option<&StsResult> {
        self.reference.as_ref().map(|(_, r)| r)
    }

    /// Warm-start each new normal-spine reference from the last one (`true`, the default) or
    /// solve it cold (`false`, as the session did before; the page benchmark times both).
    pub fn set_warm_reference(&mut self, warm: bool) {
        self.warm_reference = warm;
    }

    /// Sets (or clears) a callback called with the solver's iteration number during a plan.
    pub fn set_progress(&mut self, progress: Option<Box<dyn FnMut(usize)>>) {
        self.sts.set_progress(progress);
    }

    fn solve(&mut self, scenario: &Scenario, now_ms: &dyn Fn() -> f64) -> Result<(StsSolution, bool, f64), InputError> {
        let t0 = now_ms();
        // a converged solve, warm or the cold fallback, becomes the next anchor
        let (solution, warm) = solve_warm_capped(&mut self.sts, scenario, &self.settings, self.anchor.as_ref())?;
        if solution.result.status.is_converged() {
            self.anchor = Some(solution.clone());
        }
        Ok((solution, warm, now_ms() - t0))
    }

    /// The normal-spine reference for `normal` under the session's settings: warm from the last
    /// reference when allowed (capped like the patient's warm start; a failed one falls back to
    /// cold), else cold with a fresh solver, as before. Returns the solution and whether it was
    /// warm-started.
    fn solve_reference(&mut self, normal: &Scenario) -> Result<(StsSolution, bool), InputError> {
        let (solution, warm) = if self.warm_reference {
            solve_warm_capped(&mut self.reference_sts, normal, &self.settings, self.reference_anchor.as_ref())?
        } else {
            solve_warm_capped(&mut SitToStand::new(), normal, &self.settings, None)?
        };
        if solution.result.status.is_converged() {
            self.reference_anchor = Some(solution.clone());
        }
        Ok((solution, warm))
    }

    /// Plans one request. `now_ms` is the caller's clock (milliseconds; the browser's
    /// `performance.now`, natively `Instant`), used only to report the solve time.
    pub fn plan(&mut self, request: &PlanRequest, now_ms: &dyn Fn() -> f64) -> Result<PlanView, InputError> {
        let t_start = now_ms();
        let mut timings = PlanTimings { reference: "cached", ..PlanTimings::default() };
        request.validate()?;
        let scenario = request.scenario()?;
        let settings = request.settings()?;
        // the patient's radiographs, fitted into the scenario and its postures
        let fit = if request.radiographs.is_blank() {
            None
        } else {
            Some(crate::radiograph::fit_radiographs(&scenario, &settings, &request.radiographs)?)
        };
        let (scenario, settings) = match &fit {
            Some(f) => (f.scenario.clone(), f.settings.clone()),
            None => (scenario, settings),
        };
        if settings != self.settings {
            // a new seat: neither the last motion nor the normal reference applies; the last
            // solution still serves as a warm start, unless the mesh changed (a solution of the
            // other transcription would only be interpolated as a guess: solved cold instead)
            if settings.transcription != self.settings.transcription {
                self.anchor = None;
                self.reference_anchor = None;
            }
            self.settings = settings;
            self.last = None;
            self.reference = None;
        }
        timings.fit_ms = now_ms() - t_start;
        let t = now_ms();
        let reuse = matches!(&self.last, Some((s, sol)) if *s == scenario && sol.result.status.is_converged());
        let (solution, warm, ms) = if reuse {
            let (_, sol) = self.last.take().expect("checked");
            (sol, false, 0.0)
        } else {
            self.solve(&scenario, now_ms)?
        };
        let mut result = solution.result.clone();
        if !reuse {
            result.solve_ms = ms;
        }

        timings.solve_ms = now_ms() - t;
        let t = now_ms();
        // The normal spine of the same patient and motion settings, the reference curves.
        let mut normal = scenario.clone();
        normal.name = "normal".into();
        normal.stiffness_factor = 1.0;
        normal.fused_levels.clear();
        if self.reference.as_ref().map(|(s, _)| s != &normal).unwrap_or(true) {
            let r = if normal == scenario {
                timings.reference = "same";
                if self.warm_reference && solution.result.status.is_converged() {
                    self.reference_anchor = Some(solution.clone());
                }
                result.clone()
            } else {
                let (sol, warm) = self.solve_reference(&normal)?;
                timings.reference = if warm { "warm" } else { "cold" };
                sol.result
            };
            self.reference = Some((normal, r));
        }
        let reference = self.reference.as_ref().map(|(_, r)| motion_series(r));

        timings.reference_ms = now_ms() - t;
        let t = now_ms();
        let motion = result.hip_motion()?;
        let cup = analyse_cup(&request.cup, &motion)?;
        timings.cup_ms = now_ms() - t;
        let t = now_ms();
        let category = classify_patient(&scenario.spine(), result.delta_ss_deg.to_radians())?;
        let series = motion_series(&result);
        let plots = planner_plots(&series, reference.as_ref(), &cup);
        let converged = result.status.is_converged();
        let simulation = SimulationView {
            scenario: scenario.name.clone(),
            status: result.status,
            converged,
            message: result.status.message().to_string(),
            iterations: result.iterations,
            nlp_tolerance: result.nlp_tolerance,
            solve_ms: result.solve_ms,
            warm_started: warm,
            reused_motion: reuse,
            segments: scenario.segments,
            mesh: self.settings.transcription,
            objective: result.objective,
            time_s: result.time_s.clone(),
            percent_motion: result.percent_motion.clone(),
            pelvic_tilt_deg: result.pelvic_tilt_deg.clone(),
            lumbar_lordosis_deg: result.lumbar_lordosis_deg.clone(),
            hip_flexion_deg: result.hip_flexion_deg.clone(),
            delta_ss_deg: result.delta_ss_deg,
            delta_ll_deg: result.delta_ll_deg,
            peak_hip_flexion_deg: result.peak_hip_flexion_deg,
            strained_joints: result.strained_joints(),
        };
        let recommended = crate::implant::CupOrientation::from_degrees(cup.recommended.inclination_deg, cup.recommended.anteversion_deg);
        let answer = super::answer::answer_text(request, &super::schema::InputSchema::current(), &simulation, &cup, &category);
        let view = PlanView {
            answer,
            csv: trajectories_csv(&result, &cup),
            frames: frames(&result, crate::model::Model::new(&scenario.patient(), &scenario.spine())?.feet.ankle_height_m),
            simulation,
            cup,
            category,
            plots,
            radiographs: fit.map(|f| crate::radiograph::RadiographView::new(f, &request.radiographs, &recommended)).transpose()?,
        };
        // Keep a converged solution for the next warm start; after a failure keep the last good one.
        if converged || self.last.is_none() {
            self.last = Some((scenario, solution));
        }
        timings.view_ms = now_ms() - t;
        timings.total_ms = now_ms() - t_start;
        self.timings = timings;
        Ok(view)
    }
}
