//! `hipspine convergence --table10`: the mesh study of issue #17. Every Table 10 spine solved
//! cold on each grid and each collocation method; converged or not (and how: the first cold
//! attempt, or the wrapper's grid continuation), iterations, time, peak hip flexion and the
//! recommended anteversion (Eq. 11), and their differences to the finest grid of the run.

use crate::args::Args;
use crate::implant_args::implant_from_args;
use crate::scenario_args::settings_from_args;
use hipspine::collocation::{HessianMode, OcpProblem};
use hipspine::error::InputError;
use hipspine::nlp::{AdaptiveMuOptions, MuOracle, MuStrategy, SolverOptions};
use hipspine::planner::schema::InputSchema;
use hipspine::sts::{
    build_problem, sts_nlp_options, Scenario, SitToStand, StsFunctions, StsSettings, SCENARIO_NAMES,
};
use hipspine::table10::{table10_row, PAPER_TABLE10};
use std::io::Write;
use std::time::Instant;

/// The grids of the study (segments) unless `--grids` says otherwise.
pub const STUDY_GRIDS: [usize; 10] = [10, 15, 20, 25, 35, 50, 70, 100, 140, 200];

/// One solve of the study.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StudyRow {
    pub method: &'static str,
    pub scenario: String,
    pub segments: usize,
    pub status: String,
    /// Status and iterations of the first cold attempt (before any grid continuation).
    pub first_attempt: String,
    pub iterations: usize,
    /// The NLP runs behind the solve: kind@segments:status/iterations.
    pub attempts: String,
    pub solve_ms: f64,
    pub peak_hip_flexion_deg: f64,
    pub recommended_anteversion_deg: f64,
    pub restoration_iterations: usize,
    /// Lagrangian Hessian evaluations over every NLP run (fewer than the iterations with
    /// `--hessian-reuse` above 1).
    pub hessian_evaluations: usize,
    /// Eq. (9) at the solution.
    pub objective: f64,
}

fn list(args: &Args, name: &str) -> Option<Vec<String>> {
    args.string(name).map(|s| {
        s.split(',')
            .map(|p| p.trim().to_string())
            .filter(|p| !p.is_empty())
            .collect()
    })
}

/// `--grids LIST` (numbers of segments within `SEGMENTS_RANGE`, as given), or `default`.
pub fn grids_from_args(args: &Args, default: &[usize]) -> Result<Vec<usize>, String> {
    let (lo, hi) = hipspine::sts::SEGMENTS_RANGE;
    match list(args, "grids") {
        None => Ok(default.to_vec()),
        Some(v) => v
            .iter()
            .map(|s| {
                s.parse::<usize>()
                    .ok()
                    .filter(|n| (lo..=hi).contains(n))
                    .ok_or_else(|| format!("`--grids`: `{s}` is not a number of segments between {lo} and {hi}"))
            })
            .collect(),
    }
}

/// `hipspine convergence --table10 [--methods trapezoid,hermite-simpson] [--grids 10,15,…]
/// [--scenarios normal,stiff,…] [--direct] [--nlp sts|defaults] [--log DIR] [--json]
/// [--hessian gauss-newton|gn-constraints|exact|exact-tape] [--curvature-threshold X]
/// [--mu monotone|adaptive|adaptive-probing] [--nlp-tolerance X] [--jump-quadrature] [--junctions]
/// [--mu-init X] [--hessian-reuse K]`.
/// `--jump-quadrature`: each side of the seat-off (and seat contact) integrated with its own
/// points (`CollocationOptions::jump_quadrature`); `--junctions`: the grid split at seat-off
/// into two phases joined by a left and a right node (`CollocationOptions::junctions`).
/// `--direct`: one cold NLP run per solve (no stall detector, continuation or polish,
/// `SitToStand::solve_direct`); `--nlp defaults`: the solver's default line search instead of
/// `sts::sts_nlp_options`; `--log DIR`: the iteration log of every solve that does not converge;
/// `--mu`: the barrier update on top of those options (`SolverOptions::mu_strategy`; adaptive
/// with the quality-function oracle, or with Mehrotra probing); `--nlp-tolerance`: the NLP
/// tolerance instead of the settings' (5e-5), to tell different local optima from answers
/// that differ within the tolerance.
pub fn run(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["json", "table10", "direct", "jump-quadrature", "junctions"])?;
    let schema = InputSchema::current();
    let json = args.flag("json");
    let _ = args.flag("table10");
    let direct = args.flag("direct");
    let nlp_defaults = match args.string("nlp").as_deref() {
        None | Some("sts") => false,
        Some("defaults") => true,
        Some(o) => return Err(format!("`--nlp`: unknown value `{o}`, expected sts (sts::sts_nlp_options) or defaults (SolverOptions::default())")),
    };
    let mu_choice: Option<(MuStrategy, MuOracle)> = match args.string("mu").as_deref() {
        None => None,
        Some("monotone") => Some((MuStrategy::Monotone, MuOracle::QualityFunction)),
        Some("adaptive") => Some((MuStrategy::Adaptive, MuOracle::QualityFunction)),
        Some("adaptive-probing") => Some((MuStrategy::Adaptive, MuOracle::Probing)),
        Some(o) => {
            return Err(format!(
                "`--mu`: unknown value `{o}`, expected monotone, adaptive (quality function) or adaptive-probing"
            ))
        }
    };
    let log_dir = args.string("log");
    // None: the Hessian `build_problem` chooses (sts::sts_options).
    let hessian = match args.string("hessian").as_deref() {
        None => None,
        Some("gauss-newton") => Some(HessianMode::GaussNewton),
        Some("gn-constraints") => Some(HessianMode::GaussNewtonConstraints),
        Some("exact") => Some(HessianMode::Exact),
        Some("exact-tape") => Some(HessianMode::ExactTape),
        Some(o) => {
            return Err(format!(
                "`--hessian`: unknown value `{o}`, expected gauss-newton, gn-constraints, exact or exact-tape"
            ))
        }
    };
    let curvature_threshold = match args.string("curvature-threshold") {
        None => None,
        Some(v) => Some(v.parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0).ok_or_else(
            || format!("`--curvature-threshold`: `{v}` is not a number ≥ 0"),
        )?),
    };
    let jump_quadrature = args.flag("jump-quadrature");
    let junctions = args.flag("junctions");
    let custom_hessian = hessian.is_some() || curvature_threshold.is_some() || jump_quadrature || junctions;
    let methods: Vec<String> = list(&args, "methods")
        .unwrap_or_else(|| vec!["trapezoid".into(), "hermite-simpson".into()]);
    for m in &methods {
        if m != "trapezoid" && m != "hermite-simpson" {
            return Err(format!(
                "`--methods`: unknown method `{m}`, expected trapezoid or hermite-simpson"
            ));
        }
    }
    let grids = grids_from_args(&args, &STUDY_GRIDS)?;
    let scenarios: Vec<String> = match list(&args, "scenarios") {
        None => SCENARIO_NAMES.iter().map(|s| s.to_string()).collect(),
        Some(v) => v,
    };
    if let Some(bad) = scenarios
        .iter()
        .find(|n| !SCENARIO_NAMES.contains(&n.as_str()))
    {
        return Err(format!(
            "`--scenarios`: `{bad}` is not a Table 10 scenario, expected some of {}",
            SCENARIO_NAMES.join(", ")
        ));
    }
    let implant = implant_from_args(&args, &schema)?;
    let mut settings = settings_from_args(&args, &schema)?;
    // The study's own knobs (--methods, --junctions, --hessian, --nlp-tolerance) vary the
    // paper's transcription: it is the study's starting point unless `--mesh` names another.
    if args.string("mesh").is_none() {
        settings.transcription = hipspine::sts::Transcription::Paper;
    }
    settings.max_iterations =
        args.integer("max-iterations", settings.max_iterations, 1, 100_000)?;
    if let Some(v) = args.string("nlp-tolerance") {
        settings.tolerance = v
            .parse::<f64>()
            .ok()
            .filter(|x| (1e-12..=1e-2).contains(x))
            .ok_or_else(|| {
                format!("`--nlp-tolerance`: `{v}` is not a number between 1e-12 and 1e-2")
            })?;
    }
    // `--mu-init X`: the NLP's initial barrier parameter (`SolverOptions::mu_init`, 0.1)
    let mu_init = match args.string("mu-init") {
        None => None,
        Some(v) => Some(v.parse::<f64>().ok().filter(|x| (1e-12..=1e3).contains(x)).ok_or_else(|| format!("`--mu-init`: `{v}` is not a number between 1e-12 and 1e3"))?),
    };
    // `--hessian-reuse K`: iterations one Hessian evaluation serves (`SolverOptions::hessian_reuse`, 1)
    let hessian_reuse = match args.string("hessian-reuse") {
        None => None,
        Some(v) => {
            let max = hipspine::nlp::HESSIAN_REUSE_MAX;
            Some(v.parse::<usize>().ok().filter(|k| (1..=max).contains(k)).ok_or_else(|| format!("`--hessian-reuse`: `{v}` is not a whole number between 1 and {max}"))?)
        }
    };
    args.finish()?;
    if !settings.transcription.is_paper() && methods.iter().any(|m| m != "hermite-simpson") {
        return Err("`--mesh converged` is Hermite–Simpson: give it with `--methods hermite-simpson`".into());
    }
    let mut rows = Vec::new();
    let mut unconverged = 0usize;
    let mut sts = SitToStand::new();
    for method in &methods {
        let hs = method == "hermite-simpson";
        let s = StsSettings {
            hermite_simpson: hs,
            ..settings.clone()
        };
        for name in &scenarios {
            let base = Scenario::named(name).map_err(|e| e.to_string())?;
            let paper = PAPER_TABLE10
                .iter()
                .find(|p| p.scenario == name.as_str())
                .ok_or_else(|| format!("`--scenarios`: `{name}` is not a Table 10 scenario"))?;
            for &n in &grids {
                let sc = Scenario {
                    segments: n,
                    ..base.clone()
                };
                let t = Instant::now();
                let with_hessian = move |sc: &Scenario,
                                         st: &StsSettings|
                      -> Result<OcpProblem<StsFunctions>, InputError> {
                    let mut p = build_problem(sc, st)?;
                    if let Some(h) = hessian {
                        p.options.hessian = h;
                    }
                    if let Some(c) = curvature_threshold {
                        p.options.curvature_threshold = c;
                    }
                    p.options.jump_quadrature = jump_quadrature;
                    // (`--mesh converged` has them on already)
                    p.options.junctions |= junctions;
                    Ok(p)
                };
                let sol = if direct
                    || nlp_defaults
                    || custom_hessian
                    || log_dir.is_some()
                    || mu_choice.is_some()
                    || mu_init.is_some()
                    || hessian_reuse.is_some()
                {
                    let base = if nlp_defaults {
                        SolverOptions::default()
                    } else {
                        sts_nlp_options(&s)
                    };
                    let mut o = SolverOptions {
                        print_level: u8::from(log_dir.is_some()),
                        ..base
                    };
                    if let Some((strategy, oracle)) = mu_choice {
                        o.mu_strategy = strategy;
                        o.adaptive_mu = AdaptiveMuOptions {
                            oracle,
                            ..o.adaptive_mu
                        };
                    }
                    if let Some(m) = mu_init {
                        o.mu_init = m;
                    }
                    if let Some(k) = hessian_reuse {
                        o.hessian_reuse = k;
                    }
                    if direct && !custom_hessian {
                        sts.solve_direct(&sc, &s, Some(o))
                            .map_err(|e| e.to_string())?
                    } else if direct {
                        let mut with = SitToStand::with_builder(Box::new(with_hessian));
                        with.solve_direct(&sc, &s, Some(o))
                            .map_err(|e| e.to_string())?
                    } else {
                        let mut with = SitToStand::with_builder(Box::new(
                            move |sc: &Scenario, st: &StsSettings| {
                                let mut p = with_hessian(sc, st)?;
                                p.options.nlp = SolverOptions {
                                    tolerance: st.tolerance,
                                    max_iterations: st.max_iterations,
                                    ..o.clone()
                                };
                                Ok(p)
                            },
                        ));
                        with.solve(&sc, &s).map_err(|e| e.to_string())?
                    }
                } else {
                    sts.solve(&sc, &s).map_err(|e| e.to_string())?
                };
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let ant = table10_row(&sol, &implant, paper)
                    .map(|r| r.optimal_anteversion_deg)
                    .unwrap_or(f64::NAN);
                let attempts: Vec<String> = sol
                    .attempts
                    .iter()
                    .map(|a| format!("{}@{}:{}/{}", a.kind, a.segments, a.status, a.iterations))
                    .collect();
                let first = sol
                    .attempts
                    .first()
                    .map(|a| format!("{}/{}", a.status, a.iterations))
                    .unwrap_or_default();
                let row = StudyRow {
                    method: if hs { "hermite-simpson" } else { "trapezoid" },
                    scenario: name.clone(),
                    segments: n,
                    status: sol.result.status.to_string(),
                    first_attempt: first,
                    iterations: sol.result.iterations,
                    attempts: attempts.join(" "),
                    solve_ms: ms,
                    peak_hip_flexion_deg: sol.result.peak_hip_flexion_deg,
                    recommended_anteversion_deg: ant,
                    restoration_iterations: sol.ocp.nlp.restoration_iterations,
                    hessian_evaluations: sol.hessian_evaluations(),
                    objective: sol.result.objective,
                };
                if let Some(dir) = log_dir
                    .as_ref()
                    .filter(|_| !sol.result.status.is_converged())
                {
                    let path = format!("{dir}/{}-{}-{n}.log", row.method, row.scenario);
                    std::fs::write(&path, sol.ocp.nlp.log.join("\n"))
                        .map_err(|e| format!("`--log`: cannot write `{path}`: {e}"))?;
                }
                if !json {
                    eprintln!(
                        "{:15} {:20} {:4} {:16} iters {:4} {:9.0} ms peak {:7.2} ant {:6.2} J {:.6}  [{}]",
                        row.method,
                        row.scenario,
                        n,
                        row.status,
                        row.iterations,
                        ms,
                        row.peak_hip_flexion_deg,
                        ant,
                        row.objective,
                        row.attempts
                    );
                    let _ = std::io::stderr().flush();
                }
                if !sol.result.status.is_converged() {
                    unconverged += 1;
                }
                rows.push(row);
            }
        }
    }
    if unconverged > 0 {
        // the rows show each status; the exit code (3) lets a script find such a study
        crate::not_converged(&format!("{unconverged} of the study's {} solves", rows.len()), "not converged");
    }
    if json {
        println!(
            "{}",
            serde_json::to_string(&rows).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    print_table(&rows);
    Ok(())
}

/// Least-squares slope p of log|e| = c − p·log N over the points with |e| > 1e-3 (the observed
/// order of convergence), and how many points it used.
fn observed_order(points: &[(usize, f64)]) -> Option<(f64, usize)> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(_, e)| e.abs() > 1e-3)
        .map(|(n, e)| ((*n as f64).ln(), e.abs().ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some((-sxy / sxx, pts.len()))
}

fn print_table(rows: &[StudyRow]) {
    println!("| method | scenario | segments | status | first cold attempt | iterations | ms | peak hip ° | Δ peak ° | cup ant ° | Δ ant ° | objective |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        // the reference: the finest converged grid of the same method and scenario
        let reference = rows
            .iter()
            .filter(|q| q.method == r.method && q.scenario == r.scenario && q.status == "converged")
            .max_by_key(|q| q.segments);
        let (dp, da) = match reference {
            Some(f) => (
                format!("{:+.2}", r.peak_hip_flexion_deg - f.peak_hip_flexion_deg),
                format!(
                    "{:+.2}",
                    r.recommended_anteversion_deg - f.recommended_anteversion_deg
                ),
            ),
            None => ("–".into(), "–".into()),
        };
        println!(
            "| {} | {} | {} | {} | {} | {} | {:.0} | {:.2} | {} | {:.2} | {} | {:.5} |",
            r.method,
            r.scenario,
            r.segments,
            r.status,
            r.first_attempt,
            r.iterations,
            r.solve_ms,
            r.peak_hip_flexion_deg,
            dp,
            r.recommended_anteversion_deg,
            da,
            r.objective
        );
    }
    print_orders(rows);
}

/// The observed order per method and scenario, and the coarsest grid within 0.3°.
fn print_orders(rows: &[StudyRow]) {
    println!();
    println!("Observed order of convergence (least-squares slope of log|error| against log N over the converged grids, error against the finest converged grid):");
    println!("| method | scenario | reference grid | order, peak hip flexion | order, recommended anteversion | coarsest grid from which every finer one is within 0.3° of the reference (both) |");
    println!("|---|---|---|---|---|---|");
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for r in rows {
        if seen.contains(&(r.method, r.scenario.as_str())) {
            continue;
        }
        seen.push((r.method, r.scenario.as_str()));
        let same: Vec<&StudyRow> = rows
            .iter()
            .filter(|q| q.method == r.method && q.scenario == r.scenario && q.status == "converged")
            .collect();
        let Some(reference) = same.iter().max_by_key(|q| q.segments) else {
            continue;
        };
        let others: Vec<&&StudyRow> = same
            .iter()
            .filter(|q| q.segments < reference.segments)
            .collect();
        let peak: Vec<(usize, f64)> = others
            .iter()
            .map(|q| {
                (
                    q.segments,
                    q.peak_hip_flexion_deg - reference.peak_hip_flexion_deg,
                )
            })
            .collect();
        let ant: Vec<(usize, f64)> = others
            .iter()
            .map(|q| {
                (
                    q.segments,
                    q.recommended_anteversion_deg - reference.recommended_anteversion_deg,
                )
            })
            .collect();
        let fmt = |o: Option<(f64, usize)>| {
            o.map(|(p, k)| format!("{p:.2} ({k} grids)"))
                .unwrap_or_else(|| "–".into())
        };
        let mut within = reference.segments;
        for q in others.iter().rev() {
            let ok = (q.peak_hip_flexion_deg - reference.peak_hip_flexion_deg).abs() <= 0.3
                && (q.recommended_anteversion_deg - reference.recommended_anteversion_deg).abs()
                    <= 0.3;
            if !ok {
                break;
            }
            within = q.segments;
        }
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            r.method,
            r.scenario,
            reference.segments,
            fmt(observed_order(&peak)),
            fmt(observed_order(&ant)),
            within
        );
    }
}
