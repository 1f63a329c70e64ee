//! The converged transcription as a first-class choice (issue #17): `StsSettings::transcription`
//! (`Transcription::Paper` by default in the core, bit for bit the paper's problem;
//! `Transcription::Converged` = Hermite–Simpson + junctions + the gn-constraints Hessian + NLP
//! tolerance 1e-6, the planner's default), the wrapper
//! (`SitToStand::solve`, `solve_warm`) giving the direct answer with it, and the planner's
//! `motion.mesh` / the CLI's `--mesh`.

use hipspine::collocation::{HessianMode, Method};
use hipspine::planner::{PlanRequest, PlannerSession};
use hipspine::nlp::{MuStrategy, SolverOptions};
use hipspine::sts::{build_problem, sts_nlp_options, Scenario, SitToStand, StsSettings, Transcription, CONVERGED_NLP_TOLERANCE};

fn converged() -> StsSettings {
    StsSettings { transcription: Transcription::Converged, ..StsSettings::default() }
}

fn hipspine(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("the CLI runs")
}

#[test]
fn without_the_field_the_settings_and_the_solve_are_todays_bit_for_bit() {
    // old JSON (no `transcription`) reads as the paper's, and the paper's is not written
    let d = StsSettings::default();
    let mut v = serde_json::to_value(&d).unwrap();
    assert!(v.get("transcription").is_none(), "the default settings serialise as before");
    v.as_object_mut().unwrap().remove("transcription");
    let back: StsSettings = serde_json::from_value(v).unwrap();
    assert_eq!(back, d);
    assert_eq!(back.transcription, Transcription::Paper);
    // the problem is today's: uniform trapezoid, Gauss–Newton, the settings' tolerance
    let sc = Scenario::named("normal").unwrap();
    let p = build_problem(&sc, &d).unwrap();
    assert_eq!(p.options.method, Method::Trapezoidal);
    assert_eq!(p.options.hessian, HessianMode::GaussNewton);
    assert!(!p.options.junctions && !p.options.jump_quadrature);
    assert_eq!(p.options.nlp.tolerance, d.tolerance);
    // the planner's default is the converged mesh (issue #17): a request without
    // `motion.mesh` plans it, and leaves the default out of its JSON; "paper" is written
    let mut req = serde_json::to_value(PlanRequest::default()).unwrap();
    assert!(req["motion"].get("mesh").is_none());
    req["motion"].as_object_mut().unwrap().remove("mesh");
    let old: PlanRequest = serde_json::from_value(req).unwrap();
    assert_eq!(old.settings().unwrap(), StsSettings { transcription: Transcription::Converged, ..d.clone() });
    assert_eq!(hipspine::planner::schema_mesh::PLANNER_MESH, Transcription::Converged);
    let mut paper_req = PlanRequest::default();
    paper_req.motion.mesh = "paper".into();
    assert_eq!(serde_json::to_value(&paper_req).unwrap()["motion"]["mesh"], "paper");
    assert_eq!(paper_req.settings().unwrap(), d);
    let a = SitToStand::new().solve(&sc, &d).unwrap().result;
    let b = SitToStand::new().solve(&sc, &StsSettings { transcription: Transcription::Paper, ..d.clone() }).unwrap().result;
    let (ja, jb) = (serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
    assert_eq!(ja, jb);
    assert!(!ja.contains("transcription"));
    assert_eq!(a.status, "converged");
}

#[test]
fn the_converged_transcription_is_hermite_simpson_with_junctions_gn_constraints_at_1e_6() {
    let sc = Scenario::named("stiff").unwrap();
    let s = converged();
    let p = build_problem(&sc, &s).unwrap();
    assert_eq!(p.options.method, Method::HermiteSimpson);
    assert_eq!(p.options.hessian, HessianMode::GaussNewtonConstraints);
    assert!(p.options.junctions);
    assert!(!p.options.jump_quadrature);
    assert_eq!(p.options.segments, 25, "the grid stays the scenario's");
    assert_eq!(p.options.nlp.tolerance, CONVERGED_NLP_TOLERANCE);
    assert_eq!(s.nlp_tolerance(), 1e-6);
    // no separate looser cold phase: one run to 1e-6
    assert_eq!(s.cold_nlp_tolerance(), 1e-6);
    // a tighter tolerance of the settings is kept
    assert_eq!(StsSettings { tolerance: 1e-8, ..s.clone() }.nlp_tolerance(), 1e-8);
    // the word round-trips and an unknown one is refused by name with the accepted words
    for t in Transcription::ALL {
        assert_eq!(Transcription::parse("mesh", t.name()).unwrap(), t);
        assert_eq!(serde_json::to_value(t).unwrap(), serde_json::json!(t.name()));
    }
    let e = Transcription::parse("mesh", "fine").unwrap_err();
    assert_eq!(e.field, "mesh");
    assert!(e.message.contains("paper") && e.message.contains("converged") && e.message.contains("fine"), "{}", e.message);
}

/// The wrapper's cold solve and a warm re-solve after a stiffness step of 0.1 against one direct
/// cold run to the same tolerance, with the converged transcription.
fn wrapper_matches_direct(names: &[&str]) {
    let s = converged();
    // one direct run; where the monotone barrier update cycles to the iteration limit
    // (fused-stiff-S1-L5-L4), one direct run with the adaptive update
    let direct_of = |sc: &Scenario| {
        let d = SitToStand::new().solve_direct(sc, &s, None).unwrap().result;
        if d.status.is_converged() {
            return d;
        }
        let adaptive = SolverOptions { mu_strategy: MuStrategy::Adaptive, ..sts_nlp_options(&s) };
        SitToStand::new().solve_direct(sc, &s, Some(adaptive)).unwrap().result
    };
    for name in names {
        let sc = Scenario::named(name).unwrap();
        let direct = direct_of(&sc);
        let mut sts = SitToStand::new();
        let cold = sts.solve(&sc, &s).unwrap();
        assert_eq!(direct.status, "converged", "{name}: direct");
        assert_eq!(cold.result.status, "converged", "{name}: cold {:?}", cold.attempts);
        assert_eq!(cold.result.nlp_tolerance, Some(1e-6), "{name}");
        assert_eq!(cold.result.transcription, Transcription::Converged);
        let d = cold.result.peak_hip_flexion_deg - direct.peak_hip_flexion_deg;
        assert!(d.abs() <= 0.05, "{name}: cold {} vs direct {} ({:?})", cold.result.peak_hip_flexion_deg, direct.peak_hip_flexion_deg, cold.attempts);
        let stepped = Scenario { stiffness_factor: sc.stiffness_factor + 0.1, name: "custom".into(), ..sc.clone() };
        let warm = sts.solve_warm(&stepped, &s, &cold).unwrap();
        let direct_stepped = direct_of(&stepped);
        assert_eq!(warm.result.status, "converged", "{name}+0.1: warm {:?}", warm.attempts);
        assert_eq!(direct_stepped.status, "converged", "{name}+0.1: direct");
        let d = warm.result.peak_hip_flexion_deg - direct_stepped.peak_hip_flexion_deg;
        assert!(d.abs() <= 0.01, "{name}+0.1: warm {} vs direct {}", warm.result.peak_hip_flexion_deg, direct_stepped.peak_hip_flexion_deg);
        // the exact (tape) Hessian and a start at the last barrier parameter: Newton's local
        // convergence, 2–3 iterations on all eight spines (18 with the Gauss–Newton-plus-
        // constraints Hessian at μ = 1e-6; docs/sit-to-stand.md)
        assert_eq!(warm.problem.options.hessian, HessianMode::ExactTape, "{name}");
        assert!(warm.result.iterations <= 4, "{name}+0.1: warm took {} iterations", warm.result.iterations);
    }
}

#[test]
fn a_warm_start_at_the_tolerance_stops_on_the_barrier_problems_solution() {
    // Why the converged mesh warm-starts at tolerance/10 (Ipopt's last μ): started at
    // μ = 1e-6 = the tolerance, the warm re-solve of fusion-L5-L4-L3 after +0.1 passes the
    // termination test at the μ = 1e-6 barrier problem's solution, about 0.25° of peak hip
    // flexion and 0.07 % of objective from the optimum the direct run finds.
    let s = converged();
    assert_eq!(sts_nlp_options(&s).warm_start_mu, 1e-7);
    assert_eq!(sts_nlp_options(&StsSettings::default()).warm_start_mu, 1e-6, "the paper's mesh keeps 1e-6");
    let sc = Scenario::named("fusion-L5-L4-L3").unwrap();
    let stepped = Scenario { stiffness_factor: 1.1, name: "custom".into(), ..sc.clone() };
    let direct = SitToStand::new().solve_direct(&stepped, &s, None).unwrap().result;
    let mut sts = SitToStand::new();
    let cold = sts.solve(&sc, &s).unwrap();
    let good = sts.solve_warm(&stepped, &s, &cold).unwrap().result;
    let early = SitToStand::with_builder(Box::new(|sc: &Scenario, st: &StsSettings| {
        let mut p = build_problem(sc, st)?;
        p.options.nlp.warm_start_mu = 1e-6;
        Ok(p)
    }))
    .solve_warm(&stepped, &s, &cold)
    .unwrap()
    .result;
    assert_eq!(direct.status, "converged");
    assert_eq!(good.status, "converged");
    assert_eq!(early.status, "converged");
    assert!((good.peak_hip_flexion_deg - direct.peak_hip_flexion_deg).abs() <= 0.01, "{} vs {}", good.peak_hip_flexion_deg, direct.peak_hip_flexion_deg);
    assert!((early.peak_hip_flexion_deg - direct.peak_hip_flexion_deg).abs() > 0.1, "{} vs {}", early.peak_hip_flexion_deg, direct.peak_hip_flexion_deg);
    assert!(early.objective > direct.objective * (1.0 + 2e-4), "{} vs {}", early.objective, direct.objective);
}

#[test]
fn with_the_converged_mesh_the_wrapper_gives_the_direct_answer_cold_and_warm() {
    // the stiff spine is where the wrapper once gave another answer (103.45° against 105.34°,
    // docs/sit-to-stand.md); normal and one fusion beside it. All eight:
    // `cargo run --profile test --example converged_wrapper` (docs/sit-to-stand.md).
    wrapper_matches_direct(&["normal", "stiff", "fusion-S1-L5-L4"]);
}

#[test]
#[ignore = "slow: the other five Table 10 spines (run with --ignored)"]
fn with_the_converged_mesh_the_wrapper_gives_the_direct_answer_on_the_other_five_spines() {
    wrapper_matches_direct(&["fusion-L5-L4-L3", "fusion-L4-L3-L2", "fusion-S1-L5", "fusion-L3-L2", "fused-stiff-S1-L5-L4"]);
}

#[test]
fn the_planner_takes_the_mesh_by_name_and_says_which_it_solved() {
    let mut session = PlannerSession::new();
    let clock = || 0.0;
    let mut paper_req = PlanRequest::default();
    paper_req.motion.mesh = "paper".into();
    let paper = session.plan(&paper_req, &clock).unwrap();
    let mut req = PlanRequest::default();
    req.motion.mesh = "converged".into();
    let conv = session.plan(&req, &clock).unwrap();
    assert_eq!(paper.simulation.mesh, Transcription::Paper);
    assert_eq!(conv.simulation.mesh, Transcription::Converged);
    assert!(conv.simulation.converged, "{}", conv.simulation.message);
    assert_eq!(conv.simulation.nlp_tolerance, Some(1e-6));
    // the converged mesh raises the normal spine's peak hip flexion by about 5.6° (98.8 → 104.4)
    let rise = conv.simulation.peak_hip_flexion_deg - paper.simulation.peak_hip_flexion_deg;
    assert!(rise > 3.0, "paper {} converged {}", paper.simulation.peak_hip_flexion_deg, conv.simulation.peak_hip_flexion_deg);
    let json = serde_json::to_value(&conv).unwrap();
    assert_eq!(json["simulation"]["mesh"], "converged");
    assert!(conv.answer.facts.iter().any(|f| f.id == "solver" && f.text.contains("converged mesh")));
    // an unknown word is refused under `mesh`, naming the accepted ones
    req.motion.mesh = "fine".into();
    let e = req.validate().unwrap_err();
    assert_eq!(e.field, "mesh");
    assert!(e.message.contains("paper, converged"), "{}", e.message);
    // the schema describes it once: field, section, flag, default, the two options
    let schema = hipspine::planner::schema::InputSchema::current();
    let m = &schema.mesh;
    assert_eq!((m.name, m.path, m.section, m.flag, m.default), ("mesh", "motion", "advanced", "mesh", "converged"));
    assert_eq!(m.options.iter().map(|o| o.name).collect::<Vec<_>>(), vec!["paper", "converged"]);
}

#[test]
fn the_cli_reads_the_mesh_from_the_schema_and_says_which_it_solved() {
    let help = String::from_utf8(hipspine(&["--help"]).stdout).unwrap();
    assert!(help.contains("--mesh paper|converged"), "{help}");
    let bad = hipspine(&["simulate", "--mesh", "fine"]);
    assert!(!bad.status.success());
    let err = String::from_utf8(bad.stderr).unwrap();
    assert!(err.contains("--mesh") && err.contains("paper, converged") && err.contains("fine"), "{err}");
    let out = hipspine(&["optimize-cup", "--mesh", "converged", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["mesh"], "converged");
    assert!(v["peak_hip_flexion_deg"].as_f64().unwrap() > 103.0, "{}", v["peak_hip_flexion_deg"]);
    // the default is the converged mesh, the same plan to the bit; `--mesh paper` the paper's
    let out = hipspine(&["optimize-cup", "--json"]);
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(d, v);
    let out = hipspine(&["optimize-cup", "--mesh", "paper", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["mesh"], "paper");
    assert!(v["peak_hip_flexion_deg"].as_f64().unwrap() < 100.0, "{}", v["peak_hip_flexion_deg"]);
}

#[test]
fn a_warm_start_the_exact_hessian_does_not_finish_is_run_again_with_the_cold_solves_hessian() {
    // The one failure of the exact warm start seen: the pick-up (docs/activities.md), its reach
    // start, on the
    // converged transcription, normal spine, stiffness +0.2 (the planner solves the pick-up on
    // the paper's; this builds it on the converged one; +0.1 until the ligaments' slack clamps
    // were smoothed, after which its exact attempt ends with a larger optimality error than it
    // started with, so its fallback starts from the warm start). The exact warm start does not converge
    // within EXACT_WARM_START_ITERATIONS (alone it ran to the iteration limit of 500); a run with
    // the Gauss–Newton-plus-constraints Hessian converges. It goes on from the exact attempt's
    // last iterate, which has the lower optimality error, and so needs fewer iterations than the
    // same run from the warm start again (`WarmVariants::fallback_from_warm_start`, as before), to
    // the same motion.
    use hipspine::activity::{build_activity_problem_from, Activity, ReachStart, TaskSettings};
    use hipspine::sts::EXACT_WARM_START_ITERATIONS;
    let task = TaskSettings::default();
    let s = converged();
    let mut sts = SitToStand::with_builder(Box::new(move |sc: &Scenario, st: &StsSettings| {
        build_activity_problem_from(Activity::PickUp, &TaskSettings::default(), sc, st, ReachStart::Reach)
    }));
    let sc = task.scenario_for(Activity::PickUp, &Scenario::named("normal").unwrap());
    let cold = sts.solve(&sc, &s).unwrap();
    assert_eq!(cold.result.status, "converged", "{:?}", cold.attempts);
    let stepped = Scenario { stiffness_factor: 1.2, name: "custom".into(), ..sc.clone() };
    let warm = sts.solve_warm(&stepped, &s, &cold).unwrap();
    eprintln!("{:?}", warm.attempts);
    assert_eq!(warm.result.status, "converged", "{:?}", warm.attempts);
    let kinds: Vec<&str> = warm.attempts.iter().map(|a| a.kind).collect();
    assert_eq!(kinds, vec!["exact warm", "warm from the exact attempt"]);
    assert_eq!(warm.attempts[0].iterations, EXACT_WARM_START_ITERATIONS);
    assert_ne!(warm.attempts[0].status, "converged");
    assert_eq!(warm.result.iterations, warm.attempts[0].iterations + warm.attempts[1].iterations);
    assert_eq!(warm.problem.options.hessian, HessianMode::GaussNewtonConstraints);
    sts.set_warm_variants(hipspine::sts::WarmVariants { fallback_from_warm_start: true, ..Default::default() });
    let again = sts.solve_warm(&stepped, &s, &cold).unwrap();
    eprintln!("from the warm start again: {:?}", again.attempts);
    assert_eq!(again.result.status, "converged");
    assert_eq!(again.attempts.iter().map(|a| a.kind).collect::<Vec<_>>(), vec!["exact warm", "warm"]);
    assert!(warm.result.iterations < again.result.iterations, "{} vs {}", warm.result.iterations, again.result.iterations);
    assert!((warm.result.objective - again.result.objective).abs() < 1e-6 * again.result.objective);
    assert!((warm.result.peak_hip_flexion_deg - again.result.peak_hip_flexion_deg).abs() < 0.01);
}

#[test]
fn a_warm_re_solve_reuses_its_exact_hessian_and_ends_where_a_fresh_one_every_iteration_does() {
    // WARM_HESSIAN_REUSE: the exact warm start evaluates the tape's Hessian at its start and
    // every third iterate (and after any shortened step); against the same re-solve with a fresh
    // Hessian at every iterate it takes no more iterations, evaluates fewer Hessians and ends
    // at the same motion (the tolerance, not the Hessian, decides where a solve stops).
    use hipspine::sts::WARM_HESSIAN_REUSE;
    let s = converged();
    for name in ["normal", "fusion-S1-L5-L4"] {
        let sc = Scenario::named(name).unwrap();
        let mut sts = SitToStand::new();
        let cold = sts.solve(&sc, &s).unwrap();
        let stepped = Scenario { stiffness_factor: sc.stiffness_factor + 0.1, name: "custom".into(), ..sc.clone() };
        let reused = sts.solve_warm(&stepped, &s, &cold).unwrap();
        sts.set_warm_variants(hipspine::sts::WarmVariants { fresh_hessians: true, ..Default::default() });
        let fresh = sts.solve_warm(&stepped, &s, &cold).unwrap();
        eprintln!("{name}+0.1: reused {} iterations, {} Hessians; fresh {} and {}", reused.result.iterations, reused.hessian_evaluations(), fresh.result.iterations, fresh.hessian_evaluations());
        assert_eq!(reused.result.status, "converged", "{name}");
        assert_eq!(fresh.result.status, "converged", "{name}");
        assert_eq!(reused.problem.options.nlp.hessian_reuse, WARM_HESSIAN_REUSE, "{name}");
        assert_eq!(fresh.problem.options.nlp.hessian_reuse, 1, "{name}");
        assert_eq!(fresh.hessian_evaluations(), fresh.result.iterations, "{name}");
        assert!(reused.hessian_evaluations() < fresh.hessian_evaluations(), "{name}");
        assert!(reused.result.iterations <= fresh.result.iterations, "{name}");
        let d = reused.result.peak_hip_flexion_deg - fresh.result.peak_hip_flexion_deg;
        assert!(d.abs() <= 1e-3, "{name}: peak hip flexion {} vs {}", reused.result.peak_hip_flexion_deg, fresh.result.peak_hip_flexion_deg);
        assert!((reused.result.objective / fresh.result.objective - 1.0).abs() <= 1e-6, "{name}: objective {} vs {}", reused.result.objective, fresh.result.objective);
    }
}
