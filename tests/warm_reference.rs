//! The normal-spine reference of a radiograph edit (issue #14, the page's latency): an edit of a
//! seated measurement refits the seated pelvis, so the session's postures change and the normal
//! spine's reference motion must be solved again. It is warm-started from the previous
//! reference; these tests compare it, edit by edit, with the cold reference the session solved
//! before, and check that nothing else in the plan changes.

use hipspine::planner::{PlanRequest, PlannerSession};

fn clock() -> impl Fn() -> f64 {
    let t0 = std::time::Instant::now();
    move || t0.elapsed().as_secs_f64() * 1e3
}

/// The page benchmark's patient (web-tests/bench-page.mjs): standing PT 13.5°, LL 60°, seated
/// PT 21.5°, seated LL `ll_sitting`.
fn patient(ll_sitting: f64) -> PlanRequest {
    let mut r = PlanRequest::default();
    r.radiographs.pt_standing_deg = Some(13.5);
    r.radiographs.ll_standing_deg = Some(60.0);
    r.radiographs.pt_sitting_deg = Some(21.5);
    r.radiographs.ll_sitting_deg = Some(ll_sitting);
    r
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The reference ("normal spine") series of a motion plot.
fn reference(plot: &hipspine::plot::TimeSeriesPlot) -> &[f64] {
    &plot.series.iter().find(|s| s.name == "normal spine").expect("a reference series").values_deg
}

#[test]
fn a_radiograph_edit_warm_starts_the_reference_and_changes_nothing_else() {
    // the paper's mesh: warm and cold references within the resolution of a 5e-5 solve
    warm_and_cold_references("paper", [0.1, 0.1, 0.2]);
}

#[test]
fn on_the_converged_mesh_a_radiograph_edit_warm_starts_the_reference_and_changes_nothing_else() {
    // The converged mesh (the planner's default). Measured (`cargo test --test warm_reference
    // -- --nocapture` prints each reference's objective): the warm references take 15, 2, 2 and 3
    // iterations, the cold ones 33–40. On the second and third edits they agree to 0.01°; on
    // the first and the last the cold solve ends on another stationary point, 0.29° of hip
    // flexion, 0.37° of pelvic tilt and 1.44° of lordosis away, and the warm one is the better
    // of the two (objective 0.1653051 against 0.1655076, 0.1653992 against 0.1656055). The
    // bounds say only that it is the same motion, with room over those differences.
    warm_and_cold_references("converged", [0.5, 0.5, 2.0]);
}

fn warm_and_cold_references(mesh: &str, bounds: [f64; 3]) {
    let now = clock();
    let mut warm = PlannerSession::new();
    let mut cold = PlannerSession::new();
    cold.set_warm_reference(false);
    // a plain plan first (the page's first plan), then the radiographs, then edits of the seated LL
    let requests: Vec<PlanRequest> = std::iter::once(PlanRequest::default())
        .chain([45.0, 44.0, 43.0, 40.0].map(patient))
        .map(|mut r| {
            r.motion.mesh = mesh.into();
            r
        })
        .collect();
    let mut kinds = Vec::new();
    for (i, request) in requests.iter().enumerate() {
        let a = warm.plan(request, &now).unwrap();
        let b = cold.plan(request, &now).unwrap();
        kinds.push((warm.last_timings().reference, cold.last_timings().reference));
        assert!(a.simulation.converged && b.simulation.converged, "request {i}");
        // the patient's own plan is the same, bit for bit: the motion, the cup, the fit
        assert_eq!(a.simulation.hip_flexion_deg, b.simulation.hip_flexion_deg, "request {i}");
        assert_eq!(a.simulation.iterations, b.simulation.iterations, "request {i}");
        assert_eq!(serde_json::to_value(&a.cup).unwrap(), serde_json::to_value(&b.cup).unwrap(), "request {i}");
        assert_eq!(serde_json::to_value(&a.radiographs).unwrap(), serde_json::to_value(&b.radiographs).unwrap(), "request {i}");
        assert_eq!(serde_json::to_value(&a.plots.aid).unwrap(), serde_json::to_value(&b.plots.aid).unwrap(), "request {i}");
        assert_eq!(a.csv, b.csv, "request {i}");
        eprintln!("request {i}: warm-reference session {:?}", warm.last_timings());
        eprintln!("request {i}: cold-reference session {:?}", cold.last_timings());
        // The reference curves (drawn only: no number of the plan depends on them) agree with
        // the cold ones within the resolution of a converged solve: warm and cold solves of one
        // problem, both to 5e-5, differ by up to 0.1° of hip flexion (src/table10.rs,
        // FINDING_RESOLUTION_DEG); the lordosis, a sum of six levels, by about twice that.
        // Measured on these edits (paper's mesh): at most 0.06° of hip flexion and pelvic tilt,
        // 0.12° of lordosis.
        // which reference is the better optimum: where the two differ beyond the 0.1°
        // resolution, the warm one's objective is the lower
        let (ra, rb) = (warm.reference_result().unwrap(), cold.reference_result().unwrap());
        eprintln!(
            "request {i}: reference objective warm {:.7} ({} iterations), cold {:.7} ({} iterations)",
            ra.objective, ra.iterations, rb.objective, rb.iterations
        );
        if max_abs_diff(reference(&a.plots.hip_flexion), reference(&b.plots.hip_flexion)) > 0.1 {
            assert!(ra.objective < rb.objective, "request {i}: warm {} against cold {}", ra.objective, rb.objective);
        }
        for (pa, pb, what, bound) in [
            (&a.plots.hip_flexion, &b.plots.hip_flexion, "hip flexion", bounds[0]),
            (&a.plots.pelvic_tilt, &b.plots.pelvic_tilt, "pelvic tilt", bounds[1]),
            (&a.plots.lumbar_lordosis, &b.plots.lumbar_lordosis, "lumbar lordosis", bounds[2]),
        ] {
            let d = max_abs_diff(reference(pa), reference(pb));
            eprintln!("request {i}: reference {what} differs from the cold one by at most {d:.4}°");
            assert!(d < bound, "request {i}: the warm reference's {what} is {d}° from the cold one (bound {bound}°)");
        }
    }
    // the first plan is the normal spine itself; entering the radiographs and each edit need a
    // new reference: warm in the default session, cold in the other
    assert_eq!(kinds[0], ("same", "same"));
    for (i, k) in kinds.iter().enumerate().skip(1) {
        assert_eq!(*k, ("warm", "cold"), "request {i}");
    }
}

#[test]
fn the_fit_starting_each_scan_at_the_stiffer_ends_crossing_is_the_full_scans_to_the_bit() {
    use hipspine::radiograph::fit::{fit_factor_for_tests, fit_factor_full_scan};
    use hipspine::spine::LumbarLevel::*;
    let moment = hipspine::sts::sitting_moment_nm(&hipspine::sts::StsSettings::default());
    let (mut fast_ms, mut full_ms, mut n) = (0.0, 0.0, 0);
    for fused in [vec![], vec![S1L5], vec![L4L3, L3L2], vec![S1L5, L5L4, L4L3, L3L2, L2L1]] {
        // seated flexions from 0.5° to 60° (beyond both ends of the factor's range for some)
        for i in 0..34 {
            let target = (0.5 + 1.8 * i as f64).to_radians();
            let t = std::time::Instant::now();
            let fast = fit_factor_for_tests(target, &fused, moment);
            fast_ms += t.elapsed().as_secs_f64() * 1e3;
            let t = std::time::Instant::now();
            let full = fit_factor_full_scan(target, &fused, moment);
            full_ms += t.elapsed().as_secs_f64() * 1e3;
            assert_eq!(fast.to_bits(), full.to_bits(), "fused {fused:?}, target {}°: {fast} against {full}", target.to_degrees());
            n += 1;
        }
    }
    eprintln!("{n} fits: {:.2} ms each starting at the stiffer end's crossing, {:.2} ms scanning from 0", fast_ms / n as f64, full_ms / n as f64);
}
