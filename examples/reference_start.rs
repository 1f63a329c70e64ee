//! Patients of a cohort CSV, each motion solved two ways on the planner's mesh: cold from the
//! smooth guess (what `hipspine optimize-cup` does) and warm-started from one fixed reference, the
//! default patient's normal spine solved cold once (capped at the session's warm-start cap, then
//! cold). Prints per patient the iterations, objective, peak hip flexion and recommended
//! anteversion of both, and the totals.
//!
//! `python3 scripts/generate_patients.py 40 14 > p40.csv`
//! `cargo run --profile test --example reference_start p40.csv [paper|converged]`

use hipspine::implant::{optimise_cup, Implant, OptimiserSettings};
use hipspine::planner::session::solve_warm_capped;
use hipspine::radiograph::batch::{parse_patients_csv, PatientRow};
use hipspine::radiograph::fit_radiographs;
use hipspine::sts::{Scenario, SitToStand, StsSettings, StsSolution, Transcription};
use std::time::Instant;

fn anteversion(sol: &StsSolution, implant: &Implant) -> f64 {
    let motion = sol.result.hip_motion().expect("a solved motion");
    optimise_cup(implant, &motion, &OptimiserSettings::default()).expect("a cup").cup.anteversion_deg()
}

fn main() {
    let path = std::env::args().nth(1).expect("a patients CSV");
    let transcription = std::env::args()
        .nth(2)
        .map_or(Ok(Transcription::Converged), |w| Transcription::parse("transcription", &w))
        .unwrap_or_else(|e| panic!("{e}"));
    let text = std::fs::read_to_string(&path).expect("readable CSV");
    let rows = parse_patients_csv(&text).expect("a patients CSV");
    let base = StsSettings { transcription, ..StsSettings::default() };
    let mut sts = SitToStand::new();
    let t = Instant::now();
    let reference = sts.solve(&Scenario::default(), &base).expect("the default patient");
    println!("reference: {} {} iterations {:.0} ms", reference.result.status, reference.result.iterations, t.elapsed().as_secs_f64() * 1e3);
    let (mut cold_it, mut ref_it, mut cold_ms, mut ref_ms, mut n, mut lower, mut higher, mut differ) = (0, 0, 0.0, 0.0, 0, 0, 0, 0);
    let mut fellback = 0;
    for row in rows.iter().flatten() {
        let Some((scenario, settings, implant)) = fitted(row, transcription) else { continue };
        let t = Instant::now();
        let cold = sts.solve(&scenario, &settings).expect("valid");
        let c_ms = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        // the session's warm start: capped, then cold (its iterations count both)
        let (warm, warm_started) = solve_warm_capped(&mut sts, &scenario, &settings, Some(&reference)).expect("valid");
        fellback += !warm_started as usize;
        let r_ms = t.elapsed().as_secs_f64() * 1e3;
        if !cold.result.status.is_converged() || !warm.result.status.is_converged() {
            println!("{:>5} cold {} / reference {}", row.id, cold.result.status, warm.result.status);
            continue;
        }
        let (ac, ar) = (anteversion(&cold, &implant), anteversion(&warm, &implant));
        let (jc, jr) = (cold.result.objective, warm.result.objective);
        n += 1;
        cold_it += cold.result.iterations;
        ref_it += warm.result.iterations;
        cold_ms += c_ms;
        ref_ms += r_ms;
        if (ac - ar).abs() > 0.1 {
            differ += 1;
            if jr < jc {
                lower += 1;
            } else {
                higher += 1;
            }
        }
        println!(
            "{:>5} cold {:3} it {:6.0} ms J {:.6} hip {:7.2} ant {:6.2} | reference {:3} it {:6.0} ms J {:.6} hip {:7.2} ant {:6.2} | Δant {:+.3}",
            row.id,
            cold.result.iterations,
            c_ms,
            jc,
            cold.result.peak_hip_flexion_deg,
            ac,
            warm.result.iterations,
            r_ms,
            jr,
            warm.result.peak_hip_flexion_deg,
            ar,
            ar - ac
        );
    }
    println!(
        "{n} patients converged both ways: iterations cold {cold_it} / reference start {ref_it} ({:.2}x), time {:.1} / {:.1} s ({:.2}x); {fellback} fell back to cold; {differ} differ by > 0.1° of anteversion ({lower} with the lower objective from the reference, {higher} from cold)",
        cold_it as f64 / ref_it as f64,
        cold_ms / 1e3,
        ref_ms / 1e3,
        cold_ms / ref_ms
    );
}

/// The row's patient fitted to its radiographs on `transcription`: scenario, settings, implant.
fn fitted(row: &PatientRow, transcription: Transcription) -> Option<(Scenario, StsSettings, Implant)> {
    let settings = StsSettings { transcription, ..row.settings.clone() };
    let implant = row.implant.to_implant().ok()?;
    let fit = fit_radiographs(&row.scenario, &settings, &row.radiographs).ok()?;
    Some((fit.scenario, fit.settings, implant))
}
