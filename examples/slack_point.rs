//! Where a patient's optimal sit-to-stand puts the ligaments that can go slack (c < 0 in
//! Table 2: ALL, PLL, CL): the planner's solve of one patient of a cohort CSV (fitted to its
//! radiographs, converged mesh), its attempts, and every collocation point where such a
//! ligament's elastic force F_k is within 0.05 N of zero, the model law's kink
//! (docs/sit-to-stand.md, "The ligaments' slack point").
//!
//! `python3 scripts/generate_patients.py 1000 14 > p1000.csv`
//! `cargo run --release --example slack_point p1000.csv p0301`

use hipspine::model::FIRST_LUMBAR_JOINT;
use hipspine::radiograph::batch::parse_patients_csv;
use hipspine::radiograph::fit_radiographs;
use hipspine::spine::{slack_able_elastic_forces, LumbarLevel};
use hipspine::sts::{SitToStand, StsSettings, Transcription};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (path, id) = match args.as_slice() {
        [path, id] => (path, id),
        _ => panic!("usage: slack_point PATIENTS.csv ID"),
    };
    let rows = parse_patients_csv(&std::fs::read_to_string(path).expect("a readable CSV")).expect("a patients CSV");
    let row = rows.iter().flatten().find(|r| &r.id == id).expect("the patient's row");
    let settings = StsSettings { transcription: Transcription::Converged, ..row.settings.clone() };
    let fit = fit_radiographs(&row.scenario, &settings, &row.radiographs).expect("a fit");
    let sol = SitToStand::new().solve(&fit.scenario, &fit.settings).expect("valid");
    let attempts: Vec<String> = sol.attempts.iter().map(|a| format!("{} {} {}", a.kind, a.status.as_str(), a.iterations)).collect();
    println!("{id}: stiffness factor {:.4}, {} after {} iterations ({})", fit.scenario.stiffness_factor, sol.result.status, sol.result.iterations, attempts.join(", "));
    let k = fit.scenario.stiffness_factor;
    let ocp = &sol.ocp;
    for p in 0..ocp.time.len() {
        for (l, level) in LumbarLevel::ALL.iter().enumerate() {
            for (ligament, fk) in slack_able_elastic_forces(*level, ocp.state[FIRST_LUMBAR_JOINT + l][p], k) {
                if fk.abs() < 0.05 {
                    println!("  point {p:2} (t = {:.3} s, {:3.0} % of the motion) {level:?} {}: F_k = {fk:+.5} N", ocp.time[p], 100.0 * ocp.time[p] / ocp.time[ocp.time.len() - 1], ligament.name());
                }
            }
        }
    }
}
