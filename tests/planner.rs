//! The planner session the page and the CLI use: request → motion → cup analysis → view.

use hipspine::planner::{PlanRequest, PlannerSession};

fn clock() -> impl Fn() -> f64 {
    let t0 = std::time::Instant::now();
    move || t0.elapsed().as_secs_f64() * 1e3
}

#[test]
fn a_plan_is_solved_then_warm_started_then_reused() {
    let now = clock();
    let mut session = PlannerSession::new();
    let req = PlanRequest::default();
    let first = session.plan(&req, &now).expect("normal plan");
    assert!(first.simulation.converged, "{}", first.simulation.status);
    assert!(!first.simulation.warm_started);
    assert_eq!(first.simulation.scenario, "normal");
    assert!(first.cup.recommended.min_aid_deg > 0.0);
    assert_eq!(first.frames.points.len(), first.simulation.percent_motion.len());
    assert!(first.csv.lines().count() == first.simulation.time_s.len() + 1);
    let svg = hipspine::plot::render_svg_time_series(&first.plots.hip_flexion, 420, 280).unwrap();
    assert!(svg.contains("this patient"));

    // The cup alone changed: the motion is reused, not re-solved.
    let mut cup_only = req.clone();
    cup_only.cup.cup_anteversion_deg = 30.0;
    let again = session.plan(&cup_only, &now).unwrap();
    assert!(again.simulation.reused_motion);
    assert_eq!(again.simulation.iterations, first.simulation.iterations);
    assert_eq!(again.cup.manual.anteversion_deg, 30.0);

    // A slider move: warm start from the last solution, and the stiffer spine needs more flexion.
    let mut stiffer = req.clone();
    stiffer.spine.stiffness_factor = 1.1;
    let warm = session.plan(&stiffer, &now).unwrap();
    assert!(warm.simulation.converged);
    assert!(warm.simulation.warm_started);
    assert_eq!(warm.simulation.scenario, "custom");
}

#[test]
fn bad_plan_requests_name_the_field() {
    let now = clock();
    let mut session = PlannerSession::new();
    let mut req = PlanRequest::default();
    req.spine.fused = vec!["L6-L7".into()];
    let e = session.plan(&req, &now).unwrap_err();
    assert_eq!(e.field, "fused_levels[0]");
    assert!(e.message.contains("S1-L5"), "{e}");
    let mut req = PlanRequest::default();
    req.patient.height_cm = f64::NAN;
    assert_eq!(session.plan(&req, &now).unwrap_err().field, "height_cm");
    let mut req = PlanRequest::default();
    req.motion.segments = 7.5;
    assert_eq!(session.plan(&req, &now).unwrap_err().field, "segments");
    let mut req = PlanRequest::default();
    req.spine.stiffness_factor = 3.5;
    assert_eq!(session.plan(&req, &now).unwrap_err().field, "stiffness_factor");
    let mut req = PlanRequest::default();
    req.cup.implant.neck_diameter_mm = 30.0;
    assert_eq!(session.plan(&req, &now).unwrap_err().field, "neck_diameter_mm");
}

#[test]
fn a_solve_that_cannot_converge_says_so_with_a_hint_and_the_session_keeps_the_last_good_one() {
    let now = clock();
    let mut session = PlannerSession::new();
    // on the paper's mesh (the converged mesh, the default, converges the hard plan below)
    let mut paper = PlanRequest::default();
    paper.motion.mesh = "paper".into();
    let good = session.plan(&paper, &now).unwrap();
    assert!(good.simulation.converged);
    // Every level fused and the shortest duration: the balance and fusion bounds fight.
    let mut hard = paper.clone();
    hard.spine.fused = ["S1-L5", "L5-L4", "L4-L3", "L3-L2", "L2-L1"].iter().map(|s| s.to_string()).collect();
    hard.spine.stiffness_factor = 3.0;
    hard.motion.duration_s = 0.8;
    hard.motion.segments = 8.0;
    let v = session.plan(&hard, &now).unwrap();
    eprintln!("hard plan: {} after {} iterations", v.simulation.status, v.simulation.iterations);
    assert!(!v.simulation.converged, "this combination is expected not to converge");
    assert_ne!(v.simulation.status, "converged");
    assert!(v.simulation.message.contains("try"), "a failed solve needs a hint: {}", v.simulation.message);
    // Back to a neighbour of the good plan: it warm-starts from the last *converged* solution.
    let mut near = paper.clone();
    near.spine.stiffness_factor = 1.05;
    let back = session.plan(&near, &now).unwrap();
    assert!(back.simulation.converged);
    assert!(back.simulation.warm_started);
}

#[test]
fn the_same_inputs_give_bit_identical_results() {
    let now = clock();
    let a = PlannerSession::new().plan(&PlanRequest::default(), &now).unwrap();
    let b = PlannerSession::new().plan(&PlanRequest::default(), &now).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.simulation.pelvic_tilt_deg), bits(&b.simulation.pelvic_tilt_deg));
    assert_eq!(bits(&a.simulation.hip_flexion_deg), bits(&b.simulation.hip_flexion_deg));
    assert_eq!(bits(&a.cup.map.min_aid_deg), bits(&b.cup.map.min_aid_deg));
    assert_eq!(a.cup.recommended.anteversion_deg.to_bits(), b.cup.recommended.anteversion_deg.to_bits());
    assert_eq!(a.simulation.iterations, b.simulation.iterations);
}

#[test]
fn the_seat_height_is_an_input_that_moves_the_recommendation() {
    let now = clock();
    let mut session = PlannerSession::new();
    let req = PlanRequest::default();
    let first = session.plan(&req, &now).unwrap();
    // a higher chair (knee 5° less flexed than the default): a new motion, not the reused one
    let knee = req.motion.sitting_knee_deg;
    let mut higher = req.clone();
    higher.motion.sitting_knee_deg = knee - 5.0;
    let h = session.plan(&higher, &now).unwrap();
    assert!(h.simulation.converged && !h.simulation.reused_motion);
    // seated, the pelvis sits where the spine's passive stiffness puts it whatever the chair
    // (`sts::sitting_posture`), so the hip flexes exactly 5° less (the thigh turns with the knee)
    let seated_drop = first.simulation.hip_flexion_deg[0] - h.simulation.hip_flexion_deg[0];
    assert!((seated_drop - 5.0).abs() < 1e-6, "seated hip flexion falls by {seated_drop}°");
    // the rise from the higher seat flexes the hip less at its peak too: most of the seated drop
    // carries into the rise (measured 6.1° for the 5°; 0.8 of it leaves room for the default
    // mesh's resolution on a difference of two solves)
    let peak_drop = first.simulation.peak_hip_flexion_deg - h.simulation.peak_hip_flexion_deg;
    assert!(peak_drop > 0.8 * seated_drop, "peak hip flexion falls by {peak_drop}°");
    // and the cup follows the peak by the implant's own trade, +3.5–5.5° of anteversion per 10°
    // of peak flexion on synthetic motions (tests/implant_geometry.rs, rough check): AID depends
    // on the hip flexion only, not on how the motion was found
    let cup_drop = first.cup.recommended.anteversion_deg - h.cup.recommended.anteversion_deg;
    let per_degree = cup_drop / peak_drop;
    eprintln!("seat {knee}° → {}°: seated hip −{seated_drop:.3}°, peak −{peak_drop:.2}°, cup −{cup_drop:.2}° ({per_degree:.3} per degree)", knee - 5.0);
    assert!((0.35..=0.55).contains(&per_degree), "{cup_drop}° of cup for {peak_drop}° of peak hip flexion");
    // out of range: named, with the range the schema gives
    let schema = hipspine::planner::schema::InputSchema::current();
    let (lo, hi) = schema.field("sitting_knee_deg").unwrap().bounds(&schema);
    let mut bad = req.clone();
    bad.motion.sitting_knee_deg = hi + 10.0;
    let e = session.plan(&bad, &now).map(|_| ()).unwrap_err();
    assert_eq!(e.field, "sitting_knee_deg");
    assert!(e.message.contains(&format!("between {lo} and {hi}")), "{}", e.message);
    // a request written before the seat existed still reads, with the seat it was made with
    let mut v = serde_json::to_value(&req).unwrap();
    v["motion"].as_object_mut().unwrap().remove("sitting_knee_deg");
    let old: PlanRequest = serde_json::from_value(v).unwrap();
    assert_eq!(old.motion.sitting_knee_deg, hipspine::planner::LEGACY_SITTING_KNEE_DEG);
    // the seat was fixed at 100° before it was an input: `git show b6e320c^:src/sts/scenario.rs`
    // (line 210, `sitting_knee_deg: 100.0`), the commit that made it one
    assert_eq!(hipspine::planner::LEGACY_SITTING_KNEE_DEG, 100.0, "the seat before it was an input");
}

/// The answer's sentences come from the core with the plan (the page only places them): they
/// follow the results they describe.
#[test]
fn the_answer_in_words_follows_the_results() {
    let now = clock();
    let mut session = PlannerSession::new();
    let req = PlanRequest::default();
    let view = session.plan(&req, &now).unwrap();
    let a = &view.answer;
    let r = &view.cup.recommended;
    assert!(r.min_aid_deg > 0.0 && a.warning.is_none(), "{a:?}");
    assert!(a.label.starts_with("recommended cup"));
    assert_eq!(a.orientation, format!("{:.1}° / {:.1}°", r.inclination_deg, r.anteversion_deg));
    assert!(a.category_text.starts_with("N: normal"), "{}", a.category_text);
    let ids: Vec<&str> = a.facts.iter().map(|f| f.id).collect();
    assert_eq!(ids, ["clinical", "manual", "lewinnek", "two-angle", "stem", "motion", "solver"]);
    let lewinnek = &a.facts[2];
    assert_eq!(lewinnek.bad, view.cup.lewinnek.impinging > 0);
    assert!(lewinnek.text.contains(&format!("of {} orientations", view.cup.lewinnek.orientations)) || view.cup.lewinnek.impinging == 0);
    let solver = a.facts.iter().find(|f| f.id == "solver").unwrap();
    assert!(!solver.bad && solver.text.contains(&format!("{} collocation segments", view.simulation.segments)), "{}", solver.text);
    // At the default (wide) inclination range the optimiser takes its top, and a note says so.
    let top = req.cup.inclination_max_deg;
    assert_eq!(a.notes.iter().any(|n| n.contains(&format!("({top}°)"))), (r.inclination_deg - top).abs() < 0.05, "{:?}", a.notes);

    // A range where every cup impinges: the label, the warning (with the range searched) and the
    // category of a fused spine change with it.
    let mut tight = PlanRequest::default();
    tight.spine.fused = vec!["S1-L5".into(), "L5-L4".into()];
    tight.cup.inclination_min_deg = 40.0;
    tight.cup.inclination_max_deg = 45.0;
    tight.cup.implant.head_diameter_mm = 22.0;
    tight.cup.implant.neck_diameter_mm = 20.0;
    let view = session.plan(&tight, &now).unwrap();
    let a = &view.answer;
    assert!(a.category_text.starts_with("S_F3: spinal fusion of 2 levels (3 vertebrae"), "{}", a.category_text);
    assert!(a.category_text.contains("sacrum included"));
    assert!(view.cup.recommended.min_aid_deg <= 0.0, "a 20 mm neck on a 22 mm head impinges");
    assert!(a.label.starts_with("least-impinging"));
    assert!(a.warning.as_deref().unwrap().contains("(inclination 40–45°, anteversion 0–50°)"), "{:?}", a.warning);
    assert!(a.facts.iter().find(|f| f.id == "manual").unwrap().bad == view.cup.manual.impinges);
}
