//! The converged transcription's cold run of fused-stiff-S1-L5-L4 cycles at μ = 1e-7 to the
//! iteration limit; a primal–dual restart from its last iterate with the adaptive barrier update
//! finishes it, a monotone restart cycles on (what `SitToStand::solve` does with
//! `Transcription::Converged`, docs/sit-to-stand.md).
//!
//! `cargo run --profile test --example cycle_rescue [SCENARIO] [FIRST_CAP]` (default
//! fused-stiff-S1-L5-L4, 150)
use hipspine::nlp::{MuStrategy, SolverOptions};
use hipspine::sts::{build_problem, Scenario, SitToStand, StsSettings, Transcription};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().cloned().unwrap_or("fused-stiff-S1-L5-L4".into());
    let first_cap: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(150);
    let sc = Scenario::named(&name).unwrap();
    let s = StsSettings { transcription: Transcription::Converged, max_iterations: first_cap, ..Default::default() };
    let mut sts = SitToStand::new();
    let t = Instant::now();
    let first = sts.solve_direct(&sc, &s, None).unwrap();
    println!("first: {} {} it {:.0} ms peak {:.3}", first.result.status, first.result.iterations, t.elapsed().as_secs_f64() * 1e3, first.result.peak_hip_flexion_deg);
    let mut adaptive = SitToStand::with_builder(Box::new(|sc: &Scenario, st: &StsSettings| {
        let mut p = build_problem(sc, st)?;
        p.options.nlp = SolverOptions { mu_strategy: MuStrategy::Adaptive, ..p.options.nlp.clone() };
        Ok(p)
    }));
    let s2 = StsSettings { max_iterations: 500, ..s.clone() };
    let t = Instant::now();
    let w = adaptive.solve_warm(&sc, &s2, &first).unwrap();
    println!("warm adaptive: {} {} it {:.0} ms peak {:.3}", w.result.status, w.result.iterations, t.elapsed().as_secs_f64() * 1e3, w.result.peak_hip_flexion_deg);
    let t = Instant::now();
    let w = sts.solve_warm(&sc, &s2, &first).unwrap();
    println!("warm monotone: {} {} it {:.0} ms peak {:.3}", w.result.status, w.result.iterations, t.elapsed().as_secs_f64() * 1e3, w.result.peak_hip_flexion_deg);
}
