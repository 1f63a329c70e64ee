//! The page's stiffness-slider walk natively, through `PlannerSession` (what the page's worker
//! runs): stiffness 1.0 → 2.0 in steps of 0.05 on a mesh, each plan warm from the last (capped at
//! `WARM_START_ITERATION_CAP`, cold fallback); prints each move's time, iterations, warm/cold,
//! restoration iterations and peak hip flexion.
//!
//! `cargo run --profile test --example mesh_slider_walk [paper|converged]`
use hipspine::planner::{PlanRequest, PlannerSession};
use std::time::Instant;
fn main() {
    let mesh = std::env::args().nth(1).unwrap_or("converged".into());
    let mut session = PlannerSession::new();
    let t0 = Instant::now();
    let clock = move || t0.elapsed().as_secs_f64() * 1e3;
    for i in 0..=20 {
        let k = 1.0 + 0.05 * i as f64;
        let mut req = PlanRequest::default();
        req.motion.mesh = mesh.clone();
        req.spine.stiffness_factor = (k * 100.0).round() / 100.0;
        let t = Instant::now();
        let v = session.plan(&req, &clock).unwrap();
        let s = &v.simulation;
        println!(
            "stiffness {:.2}: {:7.0} ms {:16} {:4} it. warm {:5} peak {:.3}",
            req.spine.stiffness_factor,
            t.elapsed().as_secs_f64() * 1e3,
            s.status.as_str(),
            s.iterations,
            s.warm_started,
            s.peak_hip_flexion_deg
        );
    }
}
