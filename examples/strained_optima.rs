//! Strained motions and their several optima (docs/sit-to-stand.md, "Strained motions"): for
//! each patient, three solves whose inputs differ in the seventh digit (the stiffness factor
//! times 1 − 1e-6, 1 and 1 + 1e-6; at the fit's bounds of the factor, 1 ± 2e-6 for the
//! step that would leave them), each the planner's cold solve on the converged mesh, and
//! for each its status, objective, peak torque as a share of strength (and the joint) and the
//! recommended anteversion (Eq. 11, the default implant). A motion that lands on one optimum
//! gives three nearly equal rows; one that lands on several does not.
//!
//! `cargo run --release --example strained_optima [PATIENTS.csv [ID,ID,…]]`: the patients of a
//! `hipspine batch` input (`python3 scripts/generate_patients.py 1000 14`), all or the listed
//! ones; without a file, the eight Table 10 spines.

use hipspine::implant::{optimise_cup, Implant, OptimiserSettings};
use hipspine::radiograph::batch::parse_patients_csv;
use hipspine::radiograph::fit_radiographs;
use hipspine::spine::MODEL_STIFFNESS_RANGE;
use hipspine::sts::{Scenario, SitToStand, StsSettings, Transcription, SCENARIO_NAMES, STRAIN_SHARE};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut patients: Vec<(String, Scenario, StsSettings)> = Vec::new();
    let converged = StsSettings { transcription: Transcription::Converged, ..StsSettings::default() };
    match args.first() {
        None => {
            for name in SCENARIO_NAMES {
                patients.push((name.to_string(), Scenario::named(name).expect("a Table 10 spine"), converged.clone()));
            }
        }
        Some(path) => {
            let wanted: Option<Vec<&str>> = args.get(1).map(|l| l.split(',').collect());
            let text = std::fs::read_to_string(path).expect("a readable CSV");
            for row in parse_patients_csv(&text).expect("a patients CSV").into_iter().flatten() {
                if wanted.as_ref().is_some_and(|w| !w.contains(&row.id.as_str())) {
                    continue;
                }
                let settings = StsSettings { transcription: Transcription::Converged, ..row.settings.clone() };
                // rows the planner refuses (a measured change the spine cannot give) are skipped
                if let Ok(fit) = fit_radiographs(&row.scenario, &settings, &row.radiographs) {
                    patients.push((row.id.clone(), fit.scenario, fit.settings));
                }
            }
        }
    }
    println!("patient | k | per solve (k×(1−1e-6), k, k×(1+1e-6); at a bound of k, 1 ± 2e-6 for the step that would leave it): status, objective, peak torque/strength, anteversion | anteversion spread");
    let mut groups = [(0usize, 0usize, 0.0f64), (0, 0, 0.0)]; // (patients, with a spread > 0.1°, largest spread) unstrained, strained
    for (id, scenario, settings) in &patients {
        let mut cells = Vec::new();
        let (mut lo, mut hi, mut strained) = (f64::INFINITY, f64::NEG_INFINITY, false);
        for factor in [1.0 - 1e-6, 1.0, 1.0 + 1e-6] {
            let (k, (k_lo, k_hi)) = (scenario.stiffness_factor, MODEL_STIFFNESS_RANGE);
            // a step out of the accepted range goes twice as far the other way
            let k = if (k_lo..=k_hi).contains(&(k * factor)) { k * factor } else { k * (1.0 - 2.0 * (factor - 1.0)) };
            let sc = Scenario { stiffness_factor: k, ..scenario.clone() };
            let s = SitToStand::new().solve(&sc, settings).expect("valid inputs");
            let motion = s.result.hip_motion().expect("a solved motion");
            let av = optimise_cup(&Implant::default(), &motion, &OptimiserSettings::default()).expect("valid").cup.anteversion_deg();
            let (joint, share) = s.result.peak_strength();
            strained |= share >= STRAIN_SHARE;
            (lo, hi) = (lo.min(av), hi.max(av));
            cells.push(format!("{} {:.5} {share:.3} {joint} {av:.2}°", s.result.status, s.result.objective));
        }
        let g = &mut groups[strained as usize];
        g.0 += 1;
        g.1 += (hi - lo > 0.1) as usize;
        g.2 = g.2.max(hi - lo);
        println!("{id} | {:.3} | {} | {:.2}°", scenario.stiffness_factor, cells.join(" | "), hi - lo);
    }
    for (name, g) in ["unstrained", "strained"].iter().zip(groups) {
        let which = if *name == "strained" { format!("some solve's peak share at {STRAIN_SHARE} or more") } else { format!("every solve's peak share below {STRAIN_SHARE}") };
        println!("{name} ({which}): {} patients, {} with an anteversion spread > 0.1°, largest spread {:.2}°", g.0, g.1, g.2);
    }
}
