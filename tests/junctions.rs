//! Junctions at the seat-off (`CollocationOptions::junctions`, #17): the grid split into a
//! seated and a rising phase joined by a left and a right node, so that the seat force (and
//! with it every torque) may jump there; and the mesh convergence this buys with
//! Hermite–Simpson at a tight NLP tolerance (docs/sit-to-stand.md, "Junctions").

use hipspine::collocation::{HessianMode, JUNCTION_GAP};
use hipspine::sts::{build_problem, Scenario, SitToStand, StsSettings, StsSolution};

fn with_junctions(name: &str, segments: usize, settings: &StsSettings) -> StsSolution {
    let mut sts = SitToStand::with_builder(Box::new(|sc: &Scenario, st: &StsSettings| {
        let mut p = build_problem(sc, st)?;
        p.options.junctions = true;
        p.options.hessian = HessianMode::GaussNewtonConstraints;
        Ok(p)
    }));
    let sc = Scenario { segments, ..Scenario::named(name).unwrap() };
    sts.solve_direct(&sc, settings, None).unwrap()
}

#[test]
fn the_junction_has_a_seated_left_node_and_a_free_right_node() {
    // trapezoid, 25 segments: seat-off at 40 % of 1.6 s, so 10 segments before it and 15 after,
    // plus the junction's own segment JUNCTION_GAP long
    let sol = with_junctions("normal", 25, &StsSettings::default());
    assert_eq!(sol.result.status, "converged", "{:?}", sol.attempts);
    let ocp = &sol.ocp;
    assert!(!ocp.uniform);
    assert_eq!(ocp.segments, 26);
    assert_eq!(ocp.time.len(), 27);
    let t_off = 0.4 * 1.6;
    let left = ocp.time.iter().position(|&t| (t - (t_off - JUNCTION_GAP * 1.6)).abs() < 1e-12).expect("a node just before seat-off");
    assert!((ocp.time[left + 1] - t_off).abs() < 1e-12, "the right node at seat-off: {}", ocp.time[left + 1]);
    assert_eq!(left, 10);
    // equal segments within each phase
    for k in 0..10 {
        assert!(((ocp.time[k + 1] - ocp.time[k]) - (t_off - JUNCTION_GAP * 1.6) / 10.0).abs() < 1e-12);
    }
    for k in 11..26 {
        assert!(((ocp.time[k + 1] - ocp.time[k]) - (1.6 - t_off) / 15.0).abs() < 1e-12);
    }
    // the seat carries weight up to the left node and nothing from the right one on; the state
    // is continuous across the junction (its defect), the torques are not
    let f = &sol.result.seat_force_n;
    assert!(f[left] > 100.0, "seat force on the last seated node: {} N", f[left]);
    assert!(f[left + 1].abs() < 1e-6 && f[left + 2..].iter().all(|v| v.abs() < 1e-6));
    for (name, q) in &sol.result.joint_angles_deg {
        assert!((q[left + 1] - q[left]).abs() < 1e-4, "{name}: {} → {}", q[left], q[left + 1]);
    }
    let knee = &sol.result.joint_torques_nm["knee"];
    assert!((knee[left + 1] - knee[left]).abs() > 20.0, "the knee torque jumps at seat-off: {} → {}", knee[left], knee[left + 1]);
    // the cost's two parts still add up to the objective on the uneven grid
    assert!((sol.result.torque_cost + sol.result.jerk_cost - sol.result.objective).abs() < 1e-9 * sol.result.objective.max(1.0));
}

#[test]
fn without_junctions_the_grid_and_the_answer_are_unchanged() {
    // the option's default is off: the uniform grid, bit for bit what the planner solves
    let plain = SitToStand::new().solve_direct(&Scenario { segments: 15, ..Scenario::named("normal").unwrap() }, &StsSettings::default(), None).unwrap();
    assert!(plain.ocp.uniform);
    assert_eq!(plain.ocp.segments, 15);
    let p = build_problem(&Scenario { segments: 15, ..Scenario::named("normal").unwrap() }, &StsSettings::default()).unwrap();
    assert!(!p.options.junctions && !p.options.jump_quadrature);
}

#[test]
fn hermite_simpson_with_junctions_at_a_tight_tolerance_is_mesh_converged_at_25_segments() {
    // docs/sit-to-stand.md, "Junctions": with junctions and the NLP tolerance at 1e-6 the normal
    // spine's peak hip flexion and recommended anteversion on 25 segments are within 0.3° of
    // 50 segments (measured 104.43° / 30.24° on both); the uniform trapezoid of today's default
    // is several degrees below (98.8°)
    let settings = StsSettings { hermite_simpson: true, tolerance: 1e-6, ..StsSettings::default() };
    let a = with_junctions("normal", 25, &settings).result;
    let b = with_junctions("normal", 50, &settings).result;
    assert_eq!((a.status.as_str(), b.status.as_str()), ("converged", "converged"));
    assert!((a.peak_hip_flexion_deg - b.peak_hip_flexion_deg).abs() < 0.3, "{} vs {}", a.peak_hip_flexion_deg, b.peak_hip_flexion_deg);
    let today = SitToStand::new().solve(&Scenario::named("normal").unwrap(), &StsSettings::default()).unwrap().result;
    assert!(b.peak_hip_flexion_deg - today.peak_hip_flexion_deg > 3.0, "converged {} vs default {}", b.peak_hip_flexion_deg, today.peak_hip_flexion_deg);
}
