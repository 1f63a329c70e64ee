//! The sit-to-stand wrapper (`SitToStand::solve`, `solve_warm`) against one direct cold NLP run
//! (`solve_direct`) with a transcription (issue #17): per Table 10 spine, the peak hip flexion,
//! status, iterations, the NLP runs behind the solve and the time of each; then a warm re-solve
//! after a stiffness step of +0.1 from the wrapper's solution, against a direct solve of the
//! stepped spine.
//!
//! `cargo run --profile test --example converged_wrapper [converged|paper] [normal,stiff,…] [STIFFNESS]`

use hipspine::sts::{Scenario, SitToStand, StsSettings, StsSolution, Transcription, SCENARIO_NAMES};
use std::time::Instant;

fn line(label: &str, s: &StsSolution, ms: f64) -> String {
    let attempts: Vec<String> = s.attempts.iter().map(|a| format!("{}@{}:{}/{}", a.kind, a.segments, a.status, a.iterations)).collect();
    format!(
        "  {label:8} {:16} iters {:4} {:7.0} ms peak {:8.3} J {:.6} [{}]",
        s.result.status.as_str(),
        s.result.iterations,
        ms,
        s.result.peak_hip_flexion_deg,
        s.result.objective,
        attempts.join(" ")
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let transcription = args.first().map_or(Ok(Transcription::Converged), |w| Transcription::parse("transcription", w)).unwrap_or_else(|e| panic!("{e}"));
    // a third argument: the stiffness factor of every scenario (e.g. 2.0)
    let stiffness: Option<f64> = args.get(2).map(|s| s.parse().expect("a stiffness factor"));
    let names: Vec<String> = match args.get(1) {
        Some(list) => list.split(',').map(str::to_string).collect(),
        None => SCENARIO_NAMES.iter().map(|s| s.to_string()).collect(),
    };
    let settings = StsSettings { transcription, ..StsSettings::default() };
    let mut worst_cold = 0.0f64;
    let mut worst_warm = 0.0f64;
    for name in &names {
        let mut sc = Scenario::named(name).unwrap();
        if let Some(k) = stiffness {
            sc.stiffness_factor = k;
        }
        println!("{name} ({}, stiffness {})", transcription.name(), sc.stiffness_factor);
        let mut sts = SitToStand::new();
        let t = Instant::now();
        let direct = sts.solve_direct(&sc, &settings, None).unwrap();
        println!("{}", line("direct", &direct, t.elapsed().as_secs_f64() * 1e3));
        let mut sts = SitToStand::new();
        let t = Instant::now();
        let cold = sts.solve(&sc, &settings).unwrap();
        println!("{}", line("cold", &cold, t.elapsed().as_secs_f64() * 1e3));
        let stepped = Scenario { stiffness_factor: sc.stiffness_factor + 0.1, name: "custom".into(), ..sc.clone() };
        let t = Instant::now();
        let warm = sts.solve_warm(&stepped, &settings, &cold).unwrap();
        println!("{}", line("warm+0.1", &warm, t.elapsed().as_secs_f64() * 1e3));
        let mut fresh = SitToStand::new();
        let t = Instant::now();
        let direct_stepped = fresh.solve_direct(&stepped, &settings, None).unwrap();
        println!("{}", line("direct+.1", &direct_stepped, t.elapsed().as_secs_f64() * 1e3));
        let dc = cold.result.peak_hip_flexion_deg - direct.result.peak_hip_flexion_deg;
        let dw = warm.result.peak_hip_flexion_deg - direct_stepped.result.peak_hip_flexion_deg;
        println!("  cold − direct {dc:+.3}°, warm − direct {dw:+.3}°");
        worst_cold = worst_cold.max(dc.abs());
        worst_warm = worst_warm.max(dw.abs());
    }
    println!("largest |cold − direct| {worst_cold:.3}°, |warm − direct| {worst_warm:.3}°");
}
