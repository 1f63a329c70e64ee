//! Planning from the patient's radiographs (issue #14): no radiographs change nothing, the
//! model's own parameters round-trip, a stiff patient's radiographs raise the recommendation (the
//! cohort batch: tests/batch.rs).

use hipspine::implant::{optimise_cup, Implant, OptimiserSettings};
use hipspine::model::{Model, Patient, SpinopelvicShape};
use hipspine::radiograph::{fit_radiographs, model_parameters, Radiographs};
use hipspine::spine::SpineCondition;
use hipspine::sts::{Scenario, SitToStand, StsSettings};

fn recommended_anteversion(scenario: &Scenario, settings: &StsSettings) -> (f64, f64) {
    let sol = SitToStand::new().solve(scenario, settings).unwrap();
    assert_eq!(sol.result.status, "converged");
    let rec = optimise_cup(&Implant::default(), &sol.result.hip_motion().unwrap(), &OptimiserSettings::default()).unwrap();
    (rec.cup.anteversion_deg(), rec.min_aid_rad.to_degrees())
}

#[test]
fn without_radiographs_the_model_and_the_scenario_are_todays() {
    // the default shape builds the same model, bit for bit, and serialises no `shape`
    let spine = SpineCondition { stiffness_factor: 1.5, fused: vec![] };
    let a = Model::new(&Patient::default(), &spine).unwrap();
    let b = Model::with_shape(&Patient::default(), &spine, &SpinopelvicShape::default()).unwrap();
    assert_eq!(a, b);
    let json = serde_json::to_string(&Scenario::default()).unwrap();
    assert!(!json.contains("shape"), "{json}");
    let fit = fit_radiographs(&Scenario::default(), &StsSettings::default(), &Radiographs::default()).unwrap();
    assert_eq!(fit.scenario, Scenario::default());
    assert_eq!(fit.settings, StsSettings::default());
}

#[test]
fn the_models_own_radiographs_give_back_the_default_factor_and_cup() {
    let p = model_parameters(&Model::default_patient(), &StsSettings::default());
    let r = Radiographs {
        pi_deg: Some(p.pi_deg),
        ss_standing_deg: Some(p.ss_standing_deg),
        pt_standing_deg: Some(p.pt_standing_deg),
        ll_standing_deg: Some(p.ll_standing_deg),
        ss_sitting_deg: Some(p.ss_sitting_deg),
        pt_sitting_deg: Some(p.pt_sitting_deg),
        ll_sitting_deg: Some(p.ll_sitting_deg),
        ..Default::default()
    };
    let fit = fit_radiographs(&Scenario::default(), &StsSettings::default(), &r).unwrap();
    let k = fit.fitted_stiffness_factor.unwrap();
    assert!((k - 1.0).abs() < 1e-3, "{k}");
    let (today, today_aid) = recommended_anteversion(&Scenario::default(), &StsSettings::default());
    let (fitted, fitted_aid) = recommended_anteversion(&fit.scenario, &fit.settings);
    assert!((today - fitted).abs() < 0.1, "{today} vs {fitted}");
    assert!((today_aid - fitted_aid).abs() < 0.1);
}

#[test]
fn a_stiff_patients_radiographs_raise_the_recommendation() {
    // ΔSS 8° (< 10°: stiff), ΔLL 8°: a stiffer spine than the normal one, seated less reclined
    let r = Radiographs {
        pi_deg: Some(53.0),
        pt_standing_deg: Some(13.5),
        ll_standing_deg: Some(60.0),
        pt_sitting_deg: Some(21.5),
        ll_sitting_deg: Some(52.0),
        ..Default::default()
    };
    let fit = fit_radiographs(&Scenario::default(), &StsSettings::default(), &r).unwrap();
    assert!(fit.fitted_stiffness_factor.unwrap() > 1.2);
    let normal = recommended_anteversion(&Scenario::default(), &StsSettings::default()).0;
    let stiff = recommended_anteversion(&fit.scenario, &fit.settings).0;
    // measured: 28.67° against 27.79°; the polished solves resolve the optimum to about 0.1°
    assert!(stiff > normal + 0.3, "stiff {stiff} vs normal {normal}");
    let group = hipspine::radiograph::hip_spine_group(&fit.model, fit.measured_pi_minus_ll_deg, fit.measured_delta_ss_deg);
    assert_eq!(group.group, "1B");
    assert!(group.delta_ss_measured && group.pi_minus_ll_measured);
}

fn hipspine(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

#[test]
fn simulate_json_without_radiographs_is_todays_with_the_spinopelvic_fields_added() {
    // the library's default settings are the paper's problem: the CLI's `--mesh paper`
    let out = hipspine(&["simulate", "--mesh", "paper", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let o = cli.as_object_mut().unwrap();
    let close = |k: &str, v: f64| (o[k].as_f64().unwrap() - v).abs() < 1e-9;
    assert!(close("pi_deg", 53.0) && close("ss_standing_deg", 39.5) && close("pt_standing_deg", 13.5) && close("ll_standing_deg", 60.0));
    assert!(close("ss_sitting_deg", 21.2) && close("pt_sitting_deg", 31.8) && close("ll_sitting_deg", 43.4));
    assert_eq!(o["hip_spine_group"], "1A");
    assert!(o["fitted_stiffness_factor"].is_null());
    for k in [
        "pi_deg", "ss_standing_deg", "pt_standing_deg", "ll_standing_deg", "ss_sitting_deg", "pt_sitting_deg", "ll_sitting_deg",
        "pfa_sitting_deg", "posture_delta_ss_deg", "posture_delta_ll_deg", "hip_spine_group", "fitted_stiffness_factor", "radiographs",
    ] {
        assert!(o.remove(k).is_some(), "{k}");
    }
    // the activity's own fields (#16: `simulate` reports which activity it solved; the
    // sit-to-stand has a seat contact but no reach); then the library's result
    assert_eq!(o.remove("activity"), Some(serde_json::json!("sit-to-stand")));
    // and which mesh it solved (#17: `--mesh paper|converged`; the default is converged)
    assert_eq!(o.remove("mesh"), Some(serde_json::json!("paper")));
    // and whether the motion is strained (docs/sit-to-stand.md, "Strained motions"): the
    // normal spine is not
    assert_eq!(o.remove("strained"), Some(serde_json::json!(false)));
    assert_eq!(o.remove("strained_joints"), Some(serde_json::json!([])));
    assert_eq!(o.remove("peak_strength_joint"), Some(serde_json::json!("knee")));
    assert!(o.remove("peak_strength_share").unwrap().as_f64().unwrap() < hipspine::sts::STRAIN_SHARE);
    for k in ["seat_contact_percent", "reach_window_percent", "hand_target_m", "reach_margin_m", "reach_shortfall_m"] {
        o.remove(k);
    }
    // the rest is the library's result, value for value (the solve time aside)
    let lib = SitToStand::new().solve(&Scenario::default(), &StsSettings::default()).unwrap().result;
    // (through text, as the CLI's: serde_json's float parser is not bit-exact without its
    // `float_roundtrip` feature, so both sides are parsed from printed digits)
    let mut lib: serde_json::Value = serde_json::from_str(&serde_json::to_string(&lib).unwrap()).unwrap();
    lib.as_object_mut().unwrap().remove("solve_ms");
    o.remove("solve_ms");
    assert_eq!(cli, lib);
}

#[test]
fn a_conflicting_triple_is_refused_by_name_on_the_command_line() {
    let out = hipspine(&["optimize-cup", "--pi", "55", "--pt-standing", "10", "--ss-standing", "30", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8(out.stderr).unwrap();
    assert!(e.contains("pi_deg") && e.contains("pt_standing_deg") && e.contains("ss_standing_deg") && e.contains("--pi"), "{e}");
    let out = hipspine(&["simulate", "--ll-sitting", "140"]);
    let e = String::from_utf8(out.stderr).unwrap();
    assert!(e.contains("--ll-sitting") && e.contains("-40 and 100"), "{e}");
}

#[test]
fn a_plan_request_takes_the_radiographs_and_refuses_a_conflicting_triple_by_name() {
    use hipspine::planner::{PlanRequest, PlannerSession};
    let now = || 0.0;
    // a request written before radiographs existed still reads, and serialises as before
    let old = serde_json::to_string(&PlanRequest::default()).unwrap();
    assert!(!old.contains("radiographs"));
    let back: PlanRequest = serde_json::from_str(&old).unwrap();
    // the page sends every radiograph field, empty ones as null: the same request as none at all
    let mut page = serde_json::to_value(PlanRequest::default()).unwrap();
    page["radiographs"] = serde_json::json!(Radiographs::names().iter().map(|n| (n.to_string(), serde_json::Value::Null)).collect::<serde_json::Map<_, _>>());
    assert_eq!(serde_json::from_value::<PlanRequest>(page).unwrap(), back);
    let mut session = PlannerSession::new();
    let plain = session.plan(&back, &now).unwrap();
    assert!(plain.radiographs.is_none());
    assert!(!serde_json::to_string(&plain).unwrap().contains("\"radiographs\""));
    // a stiff patient's radiographs: fitted, and the recommendation rises
    let mut stiff = PlanRequest::default();
    stiff.radiographs = Radiographs {
        pt_standing_deg: Some(13.5),
        ll_standing_deg: Some(60.0),
        pt_sitting_deg: Some(21.5),
        ll_sitting_deg: Some(52.0),
        reference_tilt_deg: Some(5.0),
        ..Default::default()
    };
    let view = session.plan(&stiff, &now).unwrap();
    let r = view.radiographs.as_ref().unwrap();
    assert_eq!(r.hip_spine.group, "1B");
    assert!(r.fit.fitted_stiffness_factor.unwrap() > 1.2);
    assert!(view.cup.recommended.anteversion_deg > plain.cup.recommended.anteversion_deg + 0.3);
    // seated the pelvis reclines 8°: the cup opens by about cos(45°)·8°
    let opened = r.functional_sitting_anteversion_deg - view.cup.recommended.anteversion_deg;
    assert!((opened - 8.0 * 45f64.to_radians().cos()).abs() < 0.8, "{opened}");
    // the reference 8.5° less tilted than standing closes it
    assert!(r.reference_anteversion_deg.unwrap() < view.cup.recommended.anteversion_deg);
    // the round trip through JSON (the page's fragment and export carry the request)
    let text = serde_json::to_string(&stiff).unwrap();
    assert_eq!(serde_json::from_str::<PlanRequest>(&text).unwrap(), stiff);
    // a conflicting PI/PT/SS triple is refused by name
    let mut bad = PlanRequest::default();
    bad.radiographs = Radiographs { pi_deg: Some(55.0), pt_standing_deg: Some(10.0), ss_standing_deg: Some(30.0), ..Default::default() };
    let e = session.plan(&bad, &now).unwrap_err();
    assert_eq!(e.field, "pi_deg");
    assert!(e.message.contains("pt_standing_deg") && e.message.contains("ss_standing_deg"), "{e}");
}

#[test]
fn a_patient_whose_cold_solve_does_not_converge_gets_one_answer_from_every_command() {
    // Patient p0646 of `python3 scripts/generate_patients.py 1000 14` (L5–L4 and L4–L3 fused,
    // fitted stiffness factor 0.70, a strained motion): the cold solve and its restarts end
    // unconverged, and the same patient's normal spine, solved and continued to this spine,
    // converges. Until 2026-12-24 only the activities' solver (`simulate`) took that
    // continuation; `optimize-cup`, `batch` and the page reported such patients "stalled". Now
    // `SitToStand::solve` takes it for every command. (The patients this test used before are
    // finished earlier now: p0083 by the exact restart since 2026-12-25, p0975 by its first cold
    // attempt since the ligaments' slack clamps are smoothed: docs/sit-to-stand.md, "The exact
    // restart" and "The ligaments' slack point".)
    let radiographs = [
        "--pi", "43.4", "--pt-standing", "22.0", "--ss-standing", "21.4", "--ll-standing", "61.9", "--pt-sitting", "43.6", "--ss-sitting", "-0.3", "--ll-sitting", "43.0", "--fused", "L5-L4,L4-L3", "--json",
    ];
    let run = |command: &str| -> serde_json::Value {
        let out = hipspine(&[&[command][..], &radiographs[..]].concat());
        assert!(out.status.success(), "{command}: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let (sim, cup) = (run("simulate"), run("optimize-cup"));
    eprintln!("simulate: {} after {} iterations, peak {}; optimize-cup: {} after {}, peak {}", sim["status"], sim["iterations"], sim["peak_hip_flexion_deg"], cup["status"], cup["iterations"], cup["peak_hip_flexion_deg"]);
    assert_eq!((sim["status"].as_str(), cup["status"].as_str()), (Some("converged"), Some("converged")));
    assert_eq!(sim["iterations"], cup["iterations"]);
    assert_eq!(sim["peak_hip_flexion_deg"], cup["peak_hip_flexion_deg"]);
    // and the answer is the spine continuation's
    let converged = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
    let patient = Radiographs { pi_deg: Some(43.4), pt_standing_deg: Some(22.0), ss_standing_deg: Some(21.4), ll_standing_deg: Some(61.9), pt_sitting_deg: Some(43.6), ss_sitting_deg: Some(-0.3), ll_sitting_deg: Some(43.0), ..Default::default() };
    use hipspine::spine::LumbarLevel;
    let fused = Scenario { name: "custom".into(), fused_levels: vec![LumbarLevel::L5L4, LumbarLevel::L4L3], ..Scenario::default() };
    let fit = fit_radiographs(&fused, &converged, &patient).unwrap();
    let sol = SitToStand::new().solve(&fit.scenario, &fit.settings).unwrap();
    let last = sol.attempts.last().unwrap();
    assert_eq!((last.kind, last.status), ("spine continuation", hipspine::sts::SolveStatus::Converged));
    // the library's number printed and read back as the CLI's was (serde_json's default float
    // parser can land one ulp off the printed shortest form: p0646's 108.66729810001779)
    let printed: serde_json::Value = serde_json::from_str(&serde_json::to_string(&sol.result.peak_hip_flexion_deg).unwrap()).unwrap();
    assert_eq!(printed, sim["peak_hip_flexion_deg"]);
}

#[test]
fn a_cold_solve_that_ends_near_its_optimum_unconverged_is_finished_by_the_exact_restart() {
    // Patients of `python3 scripts/generate_patients.py 1000 14`. Before the exact restart
    // (docs/sit-to-stand.md, "The exact restart") p0308 ended `stalled` after 1,050 iterations and
    // p0771 at the iteration limit after 1,071: their cold runs cycle close to an optimum, which
    // the Gauss–Newton-plus-constraints Hessian does not finish. p0230 is one the exact restart
    // does not finish: the adaptive-μ restart after it still gets the budget it had before (the
    // budget less the cold attempt's iterations), and converges.
    let patient = |v: [f64; 7]| Radiographs {
        pi_deg: Some(v[0]),
        pt_standing_deg: Some(v[1]),
        ss_standing_deg: Some(v[2]),
        ll_standing_deg: Some(v[3]),
        pt_sitting_deg: Some(v[4]),
        ss_sitting_deg: Some(v[5]),
        ll_sitting_deg: Some(v[6]),
        ..Default::default()
    };
    use hipspine::collocation::HessianMode;
    use hipspine::sts::{SolveStatus, EXACT_RESTART_ITERATIONS};
    let cases = [
        ("p0308", patient([42.1, 17.6, 24.5, 48.9, 34.1, 8.0, 45.2]), vec![("cold", SolveStatus::Stalled), ("exact restart", SolveStatus::Converged)]),
        ("p0771", patient([58.8, 19.4, 39.4, 61.7, 33.4, 25.4, 56.8]), vec![("cold", SolveStatus::IterationLimit), ("exact restart", SolveStatus::Converged)]),
        (
            "p0230",
            patient([34.2, 14.1, 20.1, 49.0, 31.8, 2.4, 32.8]),
            vec![("cold", SolveStatus::Stalled), ("exact restart", SolveStatus::IterationLimit), ("adaptive-mu restart", SolveStatus::Converged)],
        ),
    ];
    let converged = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
    for (id, radiographs, expected) in cases {
        let fit = fit_radiographs(&Scenario::default(), &converged, &radiographs).unwrap();
        let sol = SitToStand::new().solve(&fit.scenario, &fit.settings).unwrap();
        let kinds: Vec<(&str, SolveStatus)> = sol.attempts.iter().map(|a| (a.kind, a.status)).collect();
        let total: usize = sol.attempts.iter().map(|a| a.iterations).sum();
        eprintln!("{id}: {} after {} iterations, {kinds:?}", sol.result.status, sol.result.iterations);
        assert_eq!(kinds, expected, "{id}");
        assert_eq!(sol.result.status, "converged", "{id}");
        assert_eq!(sol.result.iterations, total, "{id}");
        let (cold, exact) = (&sol.attempts[0], &sol.attempts[1]);
        assert_eq!((cold.hessian, exact.hessian), (HessianMode::GaussNewtonConstraints, HessianMode::ExactTape), "{id}");
        assert_eq!(exact.iteration_limit, EXACT_RESTART_ITERATIONS, "{id}");
        if id == "p0230" {
            assert_eq!(exact.iterations, EXACT_RESTART_ITERATIONS);
            let adaptive = &sol.attempts[2];
            assert_eq!(adaptive.hessian, HessianMode::GaussNewtonConstraints);
            assert_eq!(adaptive.iteration_limit, fit.settings.max_iterations - cold.iterations, "{id}");
        } else {
            // finished within a few Newton steps of where the cold run stopped
            assert!(exact.iterations <= 6, "{id}: {}", exact.iterations);
            assert_eq!(sol.problem.options.hessian, HessianMode::ExactTape, "{id}");
        }
    }
}

#[test]
fn a_motion_whose_optimum_puts_a_ligament_at_its_slack_point_converges_in_its_first_attempt() {
    // Patient p0301 of `python3 scripts/generate_patients.py 1000 14` (fitted stiffness factor
    // 1.17, not strained). With the ligaments' slack clamps exact its solve ended `stalled` after
    // 1,078 iterations, every attempt cycling where the S1–L5 anterior longitudinal ligament goes
    // slack (docs/sit-to-stand.md, "The ligaments' slack point"). With them smoothed
    // (`problem::LIGAMENT_SLACK_SMOOTHING_N`) the first cold attempt converges, and the optimum
    // has a ligament inside the smoothing window, where the exact law has its kink.
    use hipspine::model::FIRST_LUMBAR_JOINT;
    use hipspine::spine::{slack_able_elastic_forces, LumbarLevel};
    use hipspine::sts::{problem::LIGAMENT_SLACK_SMOOTHING_N, SolveStatus};
    let p0301 = Radiographs {
        pi_deg: Some(55.7),
        pt_standing_deg: Some(22.6),
        ss_standing_deg: Some(33.1),
        ll_standing_deg: Some(49.9),
        pt_sitting_deg: Some(47.3),
        ss_sitting_deg: Some(8.4),
        ll_sitting_deg: Some(36.1),
        ..Default::default()
    };
    let converged = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
    let fit = fit_radiographs(&Scenario::default(), &converged, &p0301).unwrap();
    let sol = SitToStand::new().solve(&fit.scenario, &fit.settings).unwrap();
    let kinds: Vec<(&str, SolveStatus)> = sol.attempts.iter().map(|a| (a.kind, a.status)).collect();
    eprintln!("p0301: {} after {} iterations, {kinds:?}", sol.result.status, sol.result.iterations);
    assert_eq!(kinds, vec![("cold", SolveStatus::Converged)]);
    assert!(!sol.result.is_strained());
    // the elastic force F_k of every ligament that can go slack (c < 0), at every point
    let k = fit.scenario.stiffness_factor;
    let mut closest = f64::INFINITY;
    for p in 0..sol.ocp.time.len() {
        for (l, level) in LumbarLevel::ALL.iter().enumerate() {
            for (_, fk) in slack_able_elastic_forces(*level, sol.ocp.state[FIRST_LUMBAR_JOINT + l][p], k) {
                closest = closest.min(fk.abs());
            }
        }
    }
    assert!(closest < LIGAMENT_SLACK_SMOOTHING_N, "the ligament closest to slack carries {closest} N");
}

#[test]
fn a_strained_motion_is_flagged_by_simulate_optimize_cup_and_the_plan_and_an_unstrained_one_is_not() {
    // Patient p0023 of `python3 scripts/generate_patients.py 1000 14` (fitted stiffness factor
    // 0.705, seated pelvic tilt 55.5°): its rise needs the knee's full strength, and solves whose
    // inputs differ in the seventh digit land on solutions of objective 6.4–14.3 with anteversions
    // 17–29° (`cargo run --release --example strained_optima`, docs/sit-to-stand.md, "Strained
    // motions"); the knee is the most loaded joint in each, at 0.70–1.0 of its strength. The
    // planner cannot tell which of them the patient would take, and says so. (`tests/batch.rs`
    // checks the batch's columns and count.)
    let p0023 = ["--pi", "39.5", "--pt-standing", "21.6", "--ss-standing", "18.0", "--ll-standing", "42.4", "--pt-sitting", "55.5", "--ss-sitting", "-15.9", "--ll-sitting", "14.6"];
    let run = |args: &[&str]| -> String {
        let out = hipspine(args);
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let json = |args: &[&str]| -> serde_json::Value { serde_json::from_str(&run(args)).unwrap() };
    let strength = hipspine::sts::DEFAULT_JOINT_STRENGTH_NM;
    let joints = hipspine::model::JOINT_NAMES;
    let sentence = "Strained motion (peak torque as a share of the joint's strength in the model: knee";
    for (args, strained) in [(&p0023[..], true), (&[][..], false)] {
        let sim = json(&[&["simulate", "--json"][..], args].concat());
        assert_eq!(sim["status"], "converged");
        // each joint's share against its peak |u| read off the printed torques
        for (j, s) in joints.iter().zip(strength) {
            let peak = sim["joint_torques_nm"][j].as_array().unwrap().iter().fold(0.0f64, |m, u| m.max(u.as_f64().unwrap().abs()));
            let share = sim["peak_strength_shares"][j].as_f64().unwrap();
            assert!((share - peak / s).abs() < 1e-12, "{j}: {share} against {}", peak / s);
        }
        assert_eq!(sim["strained"], strained);
        let text = run(&[&["simulate"][..], args].concat());
        assert_eq!(text.contains(sentence), strained, "{text}");

        let cup = json(&[&["optimize-cup", "--json"][..], args].concat());
        assert_eq!(cup["strained"], strained);
        assert_eq!(cup["peak_strength_joint"], "knee");
        assert_eq!(cup["peak_strength_share"], sim["peak_strength_share"]);
        let share = cup["peak_strength_share"].as_f64().unwrap();
        if strained {
            assert!(share >= hipspine::sts::STRAIN_SHARE, "{share}");
            assert_eq!(cup["strained_joints"][0][0], "knee");
        } else {
            // the normal spine needs about a third of the knee's strength
            assert!((0.3..0.4).contains(&share), "{share}");
            assert_eq!(cup["strained_joints"].as_array().unwrap().len(), 0);
        }
        let text = run(&[&["optimize-cup"][..], args].concat());
        assert_eq!(text.contains(sentence), strained, "{text}");
    }
    // the page's plan says the same in its motion fact, marked as a warning
    let mut session = hipspine::planner::PlannerSession::new();
    let mut request = hipspine::planner::PlanRequest::default();
    request.radiographs = Radiographs { pi_deg: Some(39.5), pt_standing_deg: Some(21.6), ss_standing_deg: Some(18.0), ll_standing_deg: Some(42.4), pt_sitting_deg: Some(55.5), ss_sitting_deg: Some(-15.9), ll_sitting_deg: Some(14.6), ..Default::default() };
    let view = session.plan(&request, &|| 0.0).unwrap();
    let fact = view.answer.facts.iter().find(|f| f.id == "motion").unwrap();
    assert!(fact.bad && fact.text.contains(sentence), "{fact:?}");
    assert_eq!(view.simulation.strained_joints[0].0, "knee");
}
