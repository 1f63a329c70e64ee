//! Benchmarks that run the same workload natively (`hipspine bench`) and in the browser
//! (`wasm::run_benchmarks`, printed side by side by `npm run bench:page`). The caller supplies
//! the clock (milliseconds): `Instant` natively, `performance.now()` in the browser, so this
//! module never touches `std::time` (which panics on wasm32).

use crate::collocation::{bench_problem, CollocationSolver};
use crate::implant::{optimise_cup, scan_orientations, Implant, OptimiserSettings, OrientationGrid};
use crate::model::{inverse_dynamics, residual_jacobian, Model};
use crate::sts::{Scenario, SitToStand, StsSettings};

/// One timing: a name, the median time (ms) and what it counted (iterations, or repetitions).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Timing {
    pub name: String,
    pub median_ms: f64,
    pub note: String,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn time_reps(now: &dyn Fn() -> f64, reps: usize, inner: usize, mut f: impl FnMut()) -> f64 {
    let mut v = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t = now();
        for _ in 0..inner {
            f();
        }
        v.push((now() - t) / inner as f64);
    }
    median(v)
}

/// Runs every benchmark; `include_table10` adds the eight Table 10 solves (slow in a debug build).
pub fn run(now: &dyn Fn() -> f64, include_table10: bool) -> Vec<Timing> {
    let mut out = Vec::new();
    let model = Model::default_patient();
    let q = [0.1, 0.5, 0.6, 0.05, 0.04, 0.03, 0.02, 0.01, 0.01, 0.02];
    let qd = [0.3; 10];
    let qdd = [1.0; 10];
    let mut sink = 0.0;
    let id = time_reps(now, 9, 2000, || sink += inverse_dynamics(&model, &q, &qd, &qdd)[2]);
    out.push(Timing { name: "inverse dynamics, one evaluation".into(), median_ms: id, note: "2000 per sample".into() });
    let jac = time_reps(now, 9, 5, || {
        for k in 0..51 {
            let mut qk = q;
            qk[1] += 0.01 * k as f64;
            sink += residual_jacobian(&model, &qk, &qd, &qdd, true).jacobian[3][4];
        }
    });
    out.push(Timing { name: "residual Jacobian 10×30, 51 nodes".into(), median_ms: jac, note: String::new() });

    let base = bench_problem(1.0, 50);
    let moved = bench_problem(1.02, 50);
    let (mut cold, mut warm) = (Vec::new(), Vec::new());
    let (mut cold_it, mut warm_it) = (0, 0);
    for _ in 0..3 {
        let mut solver = CollocationSolver::new();
        let t = now();
        let c = solver.solve(&base).expect("the benchmark problem is valid");
        cold.push(now() - t);
        let t = now();
        let w = solver.solve_warm(&moved, &c).expect("valid");
        warm.push(now() - t);
        cold_it = c.iterations;
        warm_it = w.iterations;
    }
    out.push(Timing { name: "NLP solver, 10-joint problem, cold".into(), median_ms: median(cold), note: format!("{cold_it} iterations") });
    out.push(Timing { name: "NLP solver, 10-joint problem, warm".into(), median_ms: median(warm), note: format!("{warm_it} iterations") });

    let settings = StsSettings::default();
    let (timings, sol) = sts_cold_warm_timings(now, &settings, "", false);
    out.extend(timings);
    out.extend(kkt_factorisation_timing(now, &settings, ""));

    // the cup analyses over the last cold motion
    {
        let motion = sol.result.hip_motion().expect("a solved motion is valid");
        let implant = Implant::default();
        let scan = time_reps(now, 9, 3, || {
            sink += scan_orientations(&implant, &motion, &OrientationGrid::lewinnek(1f64.to_radians())).map(|s| s.min_aid_rad[0]).unwrap_or(0.0);
        });
        out.push(Timing { name: "Lewinnek scan 21×21 over the motion".into(), median_ms: scan, note: format!("{} samples", motion.len()) });
        // the page's minimum-AID map (each plan draws one; the union of activities one per
        // activity and one for the union)
        let grid = crate::planner::analysis::map_grid();
        let map = time_reps(now, 9, 3, || {
            sink += scan_orientations(&implant, &motion, &grid).map(|s| s.min_aid_rad[0]).unwrap_or(0.0);
        });
        let cells = grid.inclinations().len() * grid.anteversions().len();
        out.push(Timing { name: "minimum-AID map over the motion (the page's grid)".into(), median_ms: map, note: format!("{cells} orientations") });
        let opt = time_reps(now, 9, 3, || {
            sink += optimise_cup(&implant, &motion, &OptimiserSettings::default()).map(|r| r.min_aid_rad).unwrap_or(0.0);
        });
        out.push(Timing { name: "cup optimiser (Eq. 11)".into(), median_ms: opt, note: String::new() });
        // the page's placement redraw: P(impingement) on the 41 × 51 map and the robust cup
        let error = crate::implant::Technique::Freehand.preset();
        let incs: Vec<f64> = (0..41).map(|i| (20.0 + i as f64).to_radians()).collect();
        let ants: Vec<f64> = (0..51).map(|j| (j as f64).to_radians()).collect();
        let pmap = time_reps(now, 5, 1, || {
            sink += crate::implant::probability_map(&implant, &motion, &error, &incs, &ants).map(|p| p[0]).unwrap_or(0.0);
        });
        out.push(Timing { name: "P(impingement) map 41×51, freehand".into(), median_ms: pmap, note: String::new() });
        let robust = time_reps(now, 5, 1, || {
            sink += crate::implant::robust_cup(&implant, &motion, &error, &OptimiserSettings::default(), 5.0).map(|r| r.risk.probability).unwrap_or(0.0);
        });
        out.push(Timing { name: "robust cup (min P), freehand".into(), median_ms: robust, note: String::new() });
        // what the page's worker computes per placement request (placement_view without the
        // plot copy): the map's field, then the analysis on the same engine (the robust search
        // takes the field from the map), for each preset
        for technique in [crate::implant::Technique::Freehand, crate::implant::Technique::Robotic] {
            let request = crate::implant::PlacementRequest::preset(technique);
            let manual = crate::implant::CupOrientation::from_degrees(42.0, 23.0);
            let view = time_reps(now, 5, 1, || {
                let Ok(mut engine) = crate::implant::RiskEngine::new(&implant, &motion, &request.error) else { return };
                let p = engine.probability_map(&incs, &ants);
                let a = crate::implant::uncertainty::analyse_placement_with(&mut engine, (&implant, &motion), (&OptimiserSettings::default(), Some(&manual), &request));
                sink += p[0] + a.map(|a| a.robust.impingement_probability).unwrap_or(0.0);
            });
            out.push(Timing { name: format!("placement redraw (P map + robust cup + analysis), {}", technique.name()), median_ms: view, note: String::new() });
        }
    }
    // a small cohort through `radiograph::batch` (fit, motion, cup; each patient solved as
    // `hipspine optimize-cup` solves it): patients/s on all cores, beside the same patients one
    // at a time on one thread (the same numerical path: the ratio is what the cores give, without
    // the process start and extra outputs of one `optimize-cup` per patient)
    {
        let mut csv = String::from("id,pi_deg,pt_standing_deg,ll_standing_deg,pt_sitting_deg,ll_sitting_deg\n");
        for k in 0..8 {
            let d = k as f64;
            csv += &format!("b{k},{},{},{},{},{}\n", 50.0 + d, 12.0 + 0.5 * d, 58.0 + d, 30.0 + d, 44.0 - 0.5 * d);
        }
        let rows = crate::radiograph::batch::parse_patients_csv(&csv).expect("a valid built-in cohort");
        let options = crate::radiograph::batch::BatchOptions { threads: crate::table10::default_threads(), warm: false };
        let t = now();
        let results = crate::radiograph::batch::run_batch(&rows, options, &|_| {});
        let ms = now() - t;
        let ok = results.iter().filter(|r| r.error.is_none()).count();
        let mut note = format!("{:.2} patients/s, {ok}/8 planned, {} threads", 8.0 / (ms / 1e3), options.threads);
        if cfg!(not(target_arch = "wasm32")) {
            let t = now();
            for row in &rows {
                let one = crate::radiograph::batch::run_batch(std::slice::from_ref(row), crate::radiograph::batch::BatchOptions { threads: 1, warm: false }, &|_| {});
                sink += one.len() as f64;
            }
            let single = now() - t;
            note += &format!("; one at a time, 1 thread: {:.2} patients/s (the batch {:.2}x as fast)", 8.0 / (single / 1e3), single / ms);
        }
        out.push(Timing { name: "cohort of 8 patients (batch: fit, motion, cup)".into(), median_ms: ms, note });
    }
    out.extend(activity_timings(now, &settings, ""));
    if include_table10 {
        out.extend(table10_timings(now, &settings, ""));
    }
    if sink.is_nan() {
        out.push(Timing { name: "(sink)".into(), median_ms: 0.0, note: String::new() });
    }
    out
}

/// Table 10 solved and optimised on one thread and, where there are more cores, on all of them
/// (`suffix` follows the thread count in the name, e.g. " (converged mesh)").
fn table10_timings(now: &dyn Fn() -> f64, settings: &StsSettings, suffix: &str) -> Vec<Timing> {
    let threads = crate::table10::default_threads();
    let mut runs = vec![1];
    if threads > 1 {
        runs.push(threads);
    }
    runs.into_iter()
        .map(|n| {
            let t0 = now();
            let table = crate::table10::reproduce_with_threads(settings, &Implant::default(), None, n);
            let ms = now() - t0;
            let (ok, iterations) = table
                .as_ref()
                .map(|t| (t.rows.iter().filter(|r| r.status.is_converged()).count(), t.rows.iter().map(|r| r.iterations).sum::<usize>()))
                .unwrap_or((0, 0));
            let threads = if n == 1 { "1 thread".to_string() } else { format!("{n} threads") };
            Timing {
                name: format!("Table 10: eight scenarios solved and optimised, {threads}{suffix}"),
                median_ms: ms,
                note: format!("{ok}/8 converged, {iterations} iterations"),
            }
        })
        .collect()
}

/// Each activity but the sit-to-stand: cold for the normal spine, warm after a stiffness step
/// of +0.1 (`suffix` ends the names, e.g. " (converged mesh)").
fn activity_timings(now: &dyn Fn() -> f64, settings: &StsSettings, suffix: &str) -> Vec<Timing> {
    let (normal, stiffer) = normal_and_stiffer();
    let mut out = Vec::new();
    for activity in crate::activity::Activity::ALL.into_iter().filter(|a| *a != crate::activity::Activity::SitToStand) {
        let (cold, warm, note) = activity_cold_and_warm(now, activity, &normal, &stiffer, settings);
        out.push(Timing { name: format!("{}, normal, cold{suffix}", activity.name()), median_ms: cold, note: note.0 });
        out.push(Timing { name: format!("{}, warm after stiffness +0.1{suffix}", activity.name()), median_ms: warm, note: note.1 });
    }
    out
}

/// Median cold solve of `activity` for `normal` and warm re-solve for `stiffer` (ms, three runs),
/// with the iterations and statuses of the last run.
fn activity_cold_and_warm(
    now: &dyn Fn() -> f64,
    activity: crate::activity::Activity,
    normal: &Scenario,
    stiffer: &Scenario,
    settings: &StsSettings,
) -> (f64, f64, (String, String)) {
    let task = crate::activity::TaskSettings::default();
    let (mut cold, mut warm) = (Vec::new(), Vec::new());
    let mut notes = (String::new(), String::new());
    for _ in 0..3 {
        let Ok(mut solver) = crate::activity::ActivitySolver::new(activity, &task) else { break };
        let t = now();
        let c = solver.solve(normal, settings).expect("valid scenario");
        cold.push(now() - t);
        let t = now();
        let w = solver.solve_warm(stiffer, settings, &c).expect("valid scenario");
        warm.push(now() - t);
        notes = (
            format!("{} iterations ({})", c.result.result.iterations, c.result.result.status),
            format!("{} iterations ({})", w.result.result.iterations, w.result.result.status),
        );
    }
    (median(cold), median(warm), notes)
}

/// The benchmarks' patient: the normal spine, and the same spine after a stiffness step of +0.1.
fn normal_and_stiffer() -> (Scenario, Scenario) {
    let normal = Scenario::named("normal").expect("built in");
    let stiffer = Scenario { stiffness_factor: 1.1, ..normal.clone() };
    (normal, stiffer)
}

/// The normal spine's sit-to-stand with `settings`: a cold solve and the warm re-solve after a
/// stiffness step of +0.1, three times each; the two timings (named with `suffix`, their notes
/// with the peak hip flexion when `with_peak`) and the last cold solution.
fn sts_cold_warm_timings(now: &dyn Fn() -> f64, settings: &StsSettings, suffix: &str, with_peak: bool) -> (Vec<Timing>, crate::sts::StsSolution) {
    let (normal, stiffer) = normal_and_stiffer();
    let (mut cold, mut warm, mut fresh) = (Vec::new(), Vec::new(), Vec::new());
    let exact_warm = settings.transcription == crate::sts::Transcription::Converged;
    let mut last = None;
    for run in 0..3 {
        let mut sts = SitToStand::new();
        let t = now();
        let c = sts.solve(&normal, settings).expect("valid scenario");
        cold.push(now() - t);
        let warm_solve = |sts: &mut SitToStand, fresh_hessians: bool, times: &mut Vec<f64>| {
            sts.set_warm_variants(crate::sts::WarmVariants { fresh_hessians, ..Default::default() });
            let t = now();
            let s = sts.solve_warm(&stiffer, settings, &c).expect("valid scenario");
            times.push(now() - t);
            s
        };
        // side by side on the converged mesh, which goes first alternating: the warm re-solve
        // as the planner runs it, and with a fresh exact Hessian at every iterate
        let (w, f) = if exact_warm && run % 2 == 1 {
            let f = warm_solve(&mut sts, true, &mut fresh);
            (warm_solve(&mut sts, false, &mut warm), Some(f))
        } else {
            let w = warm_solve(&mut sts, false, &mut warm);
            (w, exact_warm.then(|| warm_solve(&mut sts, true, &mut fresh)))
        };
        last = Some((c, w, f));
    }
    let (c, w, f) = last.expect("three runs");
    let peak = |deg: f64| if with_peak { format!(", peak hip flexion {deg:.2}°") } else { String::new() };
    let mut timings = vec![
        Timing {
            name: format!("sit-to-stand normal, cold{suffix}"),
            median_ms: median(cold),
            note: format!(
                "{} iterations, {} factorisations ({} / {}){}",
                c.result.iterations,
                c.factorizations(),
                c.result.status,
                w.result.status,
                peak(c.result.peak_hip_flexion_deg)
            ),
        },
        Timing {
            name: format!("sit-to-stand, warm after stiffness +0.1{suffix}"),
            median_ms: median(warm),
            note: format!(
                "{} iterations, {} factorisations, {} Hessians{}",
                w.result.iterations,
                w.factorizations(),
                w.hessian_evaluations(),
                peak(w.result.peak_hip_flexion_deg)
            ),
        },
    ];
    if let Some(f) = f {
        timings.push(Timing {
            name: format!("sit-to-stand, warm after stiffness +0.1, a Hessian every iteration{suffix}"),
            median_ms: median(fresh),
            note: format!(
                "{} iterations, {} factorisations, {} Hessians{} (the row above reuses each for {} iterations)",
                f.result.iterations,
                f.factorizations(),
                f.hessian_evaluations(),
                peak(f.result.peak_hip_flexion_deg),
                crate::sts::WARM_HESSIAN_REUSE
            ),
        });
    }
    (timings, c)
}

/// One numeric LDLᵀ factorisation of the normal spine's sit-to-stand KKT matrix with
/// `settings` (its pattern, [`crate::nlp::time_kkt_factorisation`]), the sparse linear algebra
/// of every solver iteration, with the matrix's size and multiply-adds; and one solve with that
/// factor. Empty if the matrix does not factorise.
fn kkt_factorisation_timing(now: &dyn Fn() -> f64, settings: &StsSettings, suffix: &str) -> Vec<Timing> {
    let Ok(problem) = crate::sts::build_problem(&Scenario::named("normal").expect("built in"), settings) else {
        return Vec::new();
    };
    let nlp = crate::collocation::Transcription::new(&problem);
    let Some(t) = crate::nlp::time_kkt_factorisation(&nlp, 9, now) else {
        return Vec::new();
    };
    let profile = t.profile;
    vec![
        Timing {
            name: format!("KKT LDLᵀ factorisation, sit-to-stand{suffix}"),
            median_ms: t.factor_ms,
            note: format!(
                "dimension {}, {} factor entries, {} supernodes, {:.1} M multiply-adds",
                profile.dimension,
                profile.factor_entries,
                profile.supernodes,
                profile.flops / 1e6
            ),
        },
        Timing {
            name: format!("KKT solve with the factor, sit-to-stand{suffix}"),
            median_ms: t.solve_ms,
            note: format!("one right-hand side (one per refinement step); a factorisation takes {:.1} solves' time", t.factor_ms / t.solve_ms),
        },
    ]
}

/// [`run`], then for each transcription of `meshes` other than the paper's (the one [`run`]
/// times) the sit-to-stand cold solve, the warm re-solve after a stiffness step of +0.1 and (with
/// `include_table10`) Table 10 again, named "… (converged mesh)": both meshes side by side in one
/// run (`hipspine bench --mesh converged`).
pub fn run_with_meshes(now: &dyn Fn() -> f64, include_table10: bool, meshes: &[crate::sts::Transcription]) -> Vec<Timing> {
    let mut out = run(now, include_table10);
    for &t in meshes.iter().filter(|t| !t.is_paper()) {
        let settings = StsSettings { transcription: t, ..StsSettings::default() };
        let suffix = format!(" ({} mesh)", t.name());
        out.extend(sts_cold_warm_timings(now, &settings, &suffix, true).0);
        out.extend(kkt_factorisation_timing(now, &settings, &suffix));
        out.extend(activity_timings(now, &settings, &suffix));
        if include_table10 {
            out.extend(table10_timings(now, &settings, &suffix));
        }
    }
    out
}
