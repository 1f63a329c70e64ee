//! How well the sit-to-stand's free spine postures are determined (#17's mesh study): the
//! standing lumbar lordosis and T6–T5 angle at the end, the T6–T5 angle at the start (both free
//! in Eq. 8's boundary conditions), the peak hip flexion and the two parts of the objective, for
//! one spine on a list of grids, trapezoid and Hermite–Simpson, one cold direct run each with the
//! Gauss–Newton-plus-constraint-curvature Hessian (the mesh study's table (d) setting).
//! docs/sit-to-stand.md, "What holds the mesh convergence".
//!
//! `cargo run --profile test --example spine_end_posture [SCENARIO] [GRIDS] [junctions] [tol=X]
//! [method=trapezoid|hermite-simpson]` (default normal 25,50,100,140,200, the uniform grid, the
//! sit-to-stand's NLP tolerance 5e-5, both methods; `junctions`: `CollocationOptions::junctions`)

use hipspine::collocation::HessianMode;
use hipspine::sts::{build_problem, Scenario, SitToStand, StsSettings};

fn main() {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "normal".into());
    let grids: Vec<usize> = args
        .next()
        .unwrap_or_else(|| "25,50,100,140,200".into())
        .split(',')
        .map(|g| g.trim().parse().expect("GRIDS: whole numbers separated by commas"))
        .collect();
    let rest: Vec<String> = args.collect();
    let junctions = rest.iter().any(|a| a == "junctions");
    let tolerance: f64 = rest
        .iter()
        .find_map(|a| a.strip_prefix("tol="))
        .map_or(StsSettings::default().tolerance, |t| t.parse().expect("tol=X: a number"));
    let methods: Vec<bool> = match rest.iter().find_map(|a| a.strip_prefix("method=")) {
        Some("trapezoid") => vec![false],
        Some("hermite-simpson") => vec![true],
        _ => vec![false, true],
    };
    println!("{name}{}: method, segments → status, iterations, objective (torque + jerk part), peak hip flexion, T6–T5 at the start, at the end: lumbar lordosis, T6–T5, pelvic tilt (°)", if junctions { ", junctions at seat-off" } else { "" });
    println!("NLP tolerance {tolerance:e}");
    for hs in methods {
        for &n in &grids {
            let mut sts = SitToStand::with_builder(Box::new(move |sc: &Scenario, st: &StsSettings| {
                let mut p = build_problem(sc, st)?;
                p.options.hessian = HessianMode::GaussNewtonConstraints;
                p.options.junctions = junctions;
                Ok(p)
            }));
            let scenario = Scenario { segments: n, ..Scenario::named(&name).expect("a Table 10 name") };
            let settings = StsSettings { hermite_simpson: hs, max_iterations: 500, tolerance, ..Default::default() };
            let sol = sts.solve_direct(&scenario, &settings, None).expect("valid scenario");
            let r = sol.result;
            let t6 = &r.joint_angles_deg["T6-T5"];
            let last = r.lumbar_lordosis_deg.len() - 1;
            println!(
                "{:<15} {n:4}  {} {:4} {:.5} ({:.5} + {:.5}) {:7.2}  {:6.2}  {:6.2} {:6.2} {:6.2}",
                if hs { "hermite-simpson" } else { "trapezoid" },
                r.status,
                r.iterations,
                r.objective,
                r.torque_cost,
                r.jerk_cost,
                r.peak_hip_flexion_deg,
                t6[0],
                r.lumbar_lordosis_deg[last],
                t6[last],
                r.pelvic_tilt_deg[last]
            );
            // where the collocation error estimate (Kelly 2017 §5.3) sits: the largest segments
            let e = &sol.ocp.segment_error;
            let nodes = sol.ocp.node_indices();
            let total: f64 = e.iter().sum();
            let mut order: Vec<usize> = (0..e.len()).collect();
            order.sort_by(|&a, &b| e[b].total_cmp(&e[a]));
            let top: Vec<String> = order.iter().take(4).map(|&k| format!("{:.3}–{:.3} s {:.0} %", sol.ocp.time[nodes[k]], sol.ocp.time[nodes[k + 1]], 100.0 * e[k] / total)).collect();
            println!("{:<21} error estimate {total:.3e}, largest segments: {}", "", top.join(", "));
        }
    }
}
