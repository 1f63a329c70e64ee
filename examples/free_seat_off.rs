//! A free seat-off time, measured as a profile (docs/sit-to-stand.md, "A free seat-off time"):
//! the sit-to-stand fixes seat-off at a fraction τ of the motion (`StsSettings::seat_off_fraction`,
//! 0.40). Freeing it is the same as minimising the optimal objective J(τ) over τ, which this
//! program does on the converged mesh: J at τ = 0.20, 0.225, …, 0.50 (the accepted range starts at 0.2) (each solve warm-started
//! from its neighbour, walking out from 0.40), then a golden-section search to 0.001 in the
//! bracket around the least grid value, and a cold solve at the τ found (the warm walk follows one
//! branch of local optima; the cold solve says whether the planner's strategy lands on it).
//! For τ = 0.40 and the τ found: J, the peak hip flexion and the recommended anteversion
//! (Eq. 11, default implant and settings).
//!
//! `cargo run --release --example free_seat_off [SPINE,SPINE,…]` (default: the eight Table 10
//! spines).

use hipspine::implant::{optimise_cup, Implant, OptimiserSettings};
use hipspine::sts::{Scenario, SitToStand, StsSettings, StsSolution, Transcription, SCENARIO_NAMES};

fn settings(tau: f64) -> StsSettings {
    StsSettings { transcription: Transcription::Converged, seat_off_fraction: tau, ..StsSettings::default() }
}

fn anteversion(s: &StsSolution) -> f64 {
    let motion = s.result.hip_motion().expect("a solved motion is valid");
    optimise_cup(&Implant::default(), &motion, &OptimiserSettings::default()).expect("valid").cup.anteversion_deg()
}

fn main() {
    let spines: Vec<String> = std::env::args().nth(1).map_or_else(|| SCENARIO_NAMES.iter().map(|s| s.to_string()).collect(), |a| a.split(',').map(String::from).collect());
    println!("spine                  | tau=0.40: J, peak hip, anteversion | tau* (warm walk): J, peak hip, anteversion | cold at tau*: J, peak hip");
    for name in &spines {
        let sc = Scenario::named(name).expect("a Table 10 spine");
        let mut sts = SitToStand::new();
        let base = sts.solve(&sc, &settings(0.40)).expect("valid");
        assert!(base.result.status.is_converged(), "{name} at 0.40: {}", base.result.status);
        // the grid, walking out from 0.40 in both directions, each warm from its neighbour
        let grid: Vec<f64> = (0..=12).map(|i| (1e6 * (0.20 + 0.025 * i as f64)).round() / 1e6).collect();
        let mut solved: Vec<(f64, StsSolution)> = vec![(0.40, base.clone())];
        for dir in [1.0, -1.0] {
            let mut last = base.clone();
            for step in 1.. {
                let tau = (1e6 * (0.40 + dir * 0.025 * step as f64)).round() / 1e6;
                if !(0.20..=0.50).contains(&tau) {
                    break;
                }
                let s = sts.solve_warm(&sc, &settings(tau), &last).expect("valid");
                if !s.result.status.is_converged() {
                    println!("{name}: tau {tau:.3} did not converge ({}), the walk stops there", s.result.status);
                    break;
                }
                last = s.clone();
                solved.push((tau, s));
            }
        }
        solved.sort_by(|a, b| a.0.partial_cmp(&b.0).expect("finite"));
        let best = solved.iter().min_by(|a, b| a.1.result.objective.partial_cmp(&b.1.result.objective).expect("finite")).expect("one");
        let line: Vec<String> = grid
            .iter()
            .map(|t| solved.iter().find(|(x, _)| (x - t).abs() < 1e-9).map_or(format!("{t:.3} —"), |(_, s)| format!("{t:.3} {:.5} {:.1}°", s.result.objective, s.result.peak_hip_flexion_deg)))
            .collect();
        // golden section in the bracket around the least grid value, each solve warm from the
        // closest one solved so far
        let (mut a, mut b) = ((best.0 - 0.025).max(0.20), (best.0 + 0.025).min(0.50));
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let mut eval = |tau: f64, solved: &mut Vec<(f64, StsSolution)>| -> f64 {
            let near = solved.iter().min_by(|x, y| (x.0 - tau).abs().partial_cmp(&(y.0 - tau).abs()).expect("finite")).expect("one").1.clone();
            let s = sts.solve_warm(&sc, &settings(tau), &near).expect("valid");
            if !s.result.status.is_converged() {
                // not a start for the next solve, nor a candidate for the optimum
                return f64::INFINITY;
            }
            let j = s.result.objective;
            solved.push((tau, s));
            j
        };
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (eval(c, &mut solved), eval(d, &mut solved));
        while b - a > 0.001 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = eval(c, &mut solved);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = eval(d, &mut solved);
            }
        }
        let star = solved.iter().filter(|(_, s)| s.result.status.is_converged()).min_by(|x, y| x.1.result.objective.partial_cmp(&y.1.result.objective).expect("finite")).expect("one");
        let cold = SitToStand::new().solve(&sc, &settings(star.0)).expect("valid");
        let r0 = &base.result;
        let rs = &star.1.result;
        println!(
            "{name:22} | {:.5}, {:.2}°, {:.2}° | tau* {:.3}: {:.5}, {:.2}°, {:.2}° | {} {:.5}, {:.2}°\n    grid (tau, J, peak hip): {}",
            r0.objective,
            r0.peak_hip_flexion_deg,
            anteversion(&base),
            star.0,
            rs.objective,
            rs.peak_hip_flexion_deg,
            anteversion(&star.1),
            cold.result.status,
            cold.result.objective,
            cold.result.peak_hip_flexion_deg,
            line.join(" | ")
        );
    }
}
