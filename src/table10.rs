//! The reproduction of the paper's Table 10: for the eight spinal scenarios, the predicted motion,
//! the optimal cup anteversion of Eq. (11) and its minimum AID, next to the paper's values and to
//! the minimum AID of the clinical recommendations; and the paper's findings checked on our numbers.

use crate::error::InputError;
use crate::implant::{aid_trajectory, classify_patient, optimise_cup, CupOrientation, Implant, OptimiserSettings};
use crate::sts::{Scenario, SitToStand, StsSettings, StsSolution, SCENARIO_NAMES};

/// The paper's Table 10 for one scenario (degrees).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PaperRow {
    pub scenario: &'static str,
    pub optimal_anteversion_deg: f64,
    pub min_aid_deg: f64,
    /// The "lit" AID column (minimum AID with the clinical recommendation).
    pub clinical_aid_deg: f64,
    /// The literature orientation for this category (Vigdorchik et al.; Table 10's "mean" and
    /// "target" columns): inclination, anteversion. Fused rows without their own value take the
    /// long-fusion one (29°, 40–45° → 42°).
    pub literature_inclination_deg: f64,
    pub literature_anteversion_deg: f64,
}

/// Table 10 of the paper, in the order of [`SCENARIO_NAMES`].
pub const PAPER_TABLE10: [PaperRow; 8] = [
    PaperRow { scenario: "normal", optimal_anteversion_deg: 23.0, min_aid_deg: 26.7, clinical_aid_deg: 26.4, literature_inclination_deg: 42.0, literature_anteversion_deg: 23.0 },
    PaperRow { scenario: "stiff", optimal_anteversion_deg: 28.8, min_aid_deg: 20.9, clinical_aid_deg: 19.8, literature_inclination_deg: 45.0, literature_anteversion_deg: 28.0 },
    PaperRow { scenario: "fusion-S1-L5-L4", optimal_anteversion_deg: 34.0, min_aid_deg: 27.0, clinical_aid_deg: 19.3, literature_inclination_deg: 42.0, literature_anteversion_deg: 29.0 },
    PaperRow { scenario: "fusion-L5-L4-L3", optimal_anteversion_deg: 30.0, min_aid_deg: 24.0, clinical_aid_deg: 19.0, literature_inclination_deg: 42.0, literature_anteversion_deg: 29.0 },
    PaperRow { scenario: "fusion-L4-L3-L2", optimal_anteversion_deg: 28.0, min_aid_deg: 22.4, clinical_aid_deg: 18.7, literature_inclination_deg: 42.0, literature_anteversion_deg: 29.0 },
    PaperRow { scenario: "fusion-S1-L5", optimal_anteversion_deg: 32.0, min_aid_deg: 26.0, clinical_aid_deg: 18.5, literature_inclination_deg: 42.0, literature_anteversion_deg: 29.0 },
    PaperRow { scenario: "fusion-L3-L2", optimal_anteversion_deg: 27.0, min_aid_deg: 23.0, clinical_aid_deg: 20.1, literature_inclination_deg: 42.0, literature_anteversion_deg: 29.0 },
    PaperRow { scenario: "fused-stiff-S1-L5-L4", optimal_anteversion_deg: 38.0, min_aid_deg: 28.5, clinical_aid_deg: 20.3, literature_inclination_deg: 45.0, literature_anteversion_deg: 32.0 },
];

/// One row of our Table 10 beside the paper's.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Table10Row {
    pub scenario: String,
    /// The transcription of the motion solved (`--mesh`: "paper" or "converged").
    pub mesh: crate::sts::Transcription,
    pub status: crate::sts::SolveStatus,
    /// Interior-point iterations of the sit-to-stand solve (every attempt counted).
    pub iterations: usize,
    /// The NLP tolerance the motion meets (`StsResult::nlp_tolerance`).
    pub nlp_tolerance: Option<f64>,
    pub optimal_anteversion_deg: f64,
    pub optimal_inclination_deg: f64,
    pub min_aid_deg: f64,
    /// When the minimum AID of the optimum happens (% motion) and on which side.
    pub critical_percent: f64,
    pub critical_side: String,
    /// Minimum AID with Vigdorchik's normal-spine recommendation 42°/23°.
    pub clinical_min_aid_deg: f64,
    /// Minimum AID with the literature orientation of this category.
    pub literature_min_aid_deg: f64,
    pub paper_anteversion_deg: f64,
    pub paper_min_aid_deg: f64,
    pub paper_clinical_aid_deg: f64,
    pub anteversion_difference_deg: f64,
    pub min_aid_difference_deg: f64,
    pub category: String,
    pub peak_hip_flexion_deg: f64,
    pub delta_ss_deg: f64,
    pub delta_ll_deg: f64,
    /// The largest peak torque of the motion as a share of its joint's strength
    /// (`StsResult::peak_strength`; a motion at or above `sts::STRAIN_SHARE` is strained).
    pub peak_strength_share: f64,
}

/// A finding of the paper, checked on our table.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Finding {
    pub finding: String,
    pub holds: bool,
    /// How far the finding is from flipping (°): positive when it holds, negative by how much it
    /// misses. For an ordering, the smallest gap; for a range, the distance to its nearer end;
    /// for the Lewinnek finding, minus the worst cup's minimum AID. Compared in tests with the
    /// solver's resolution ([`FINDING_RESOLUTION_DEG`]) and with the change from a finer mesh.
    pub margin_deg: f64,
    pub detail: String,
}

/// The resolution below which a finding's margin means nothing (°): a cold and a warm solve of
/// the same spine, both converged to the NLP tolerance, give recommended anteversions up to
/// 0.1° apart (docs/results.md, "warm starts"; the optimiser's own tolerance is 0.001°), and the
/// minimum AIDs as much. A finding is only claimed when it holds by more than this on the
/// default mesh and on a finer one (tests/table10.rs).
pub const FINDING_RESOLUTION_DEG: f64 = 0.1;

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Table10 {
    pub rows: Vec<Table10Row>,
    pub findings: Vec<Finding>,
    /// Orientations inside the Lewinnek zone that impinge for the stiff spine (Fig. 11).
    pub lewinnek_impinging_stiff: usize,
    /// The minimum AID of the stiff spine's worst cup inside the Lewinnek zone (°).
    pub lewinnek_worst_stiff_deg: f64,
}

fn row<'a>(rows: &'a [Table10Row], name: &str) -> &'a Table10Row {
    rows.iter().find(|r| r.scenario == name).expect("every scenario has a row")
}

/// The paper's findings (§3.3–3.5), checked on our rows.
pub fn findings(rows: &[Table10Row], lewinnek_impinging_stiff: usize, lewinnek_worst_stiff_deg: f64) -> Vec<Finding> {
    let a = |n: &str| row(rows, n).optimal_anteversion_deg;
    let c = |n: &str| row(rows, n).clinical_min_aid_deg;
    let mut out = Vec::new();
    let normal = a("normal");
    out.push(Finding {
        finding: "the normal spine's optimum lies within 23° ± 3°".into(),
        holds: (20.0..=26.0).contains(&normal),
        margin_deg: 3.0 - (normal - 23.0).abs(),
        detail: format!("{normal:.1}°"),
    });
    let others: Vec<&Table10Row> = rows.iter().filter(|r| r.scenario != "normal").collect();
    let all_more = others.iter().all(|r| r.optimal_anteversion_deg > normal);
    out.push(Finding {
        finding: "every stiff or fused spine needs more anteversion than the normal one".into(),
        holds: all_more,
        margin_deg: others.iter().map(|r| r.optimal_anteversion_deg - normal).fold(f64::INFINITY, f64::min),
        detail: others.iter().map(|r| format!("{} {:.1}°", r.scenario, r.optimal_anteversion_deg)).collect::<Vec<_>>().join(", "),
    });
    let pairs = [("fusion-S1-L5", "fusion-L3-L2"), ("fusion-S1-L5-L4", "fusion-L5-L4-L3")];
    for (with, without) in pairs {
        out.push(Finding {
            finding: format!("sacrum involvement needs more anteversion: {with} > {without}"),
            holds: a(with) > a(without),
            margin_deg: a(with) - a(without),
            detail: format!("{:.1}° vs {:.1}°", a(with), a(without)),
        });
    }
    let fs = a("fused-stiff-S1-L5-L4");
    out.push(Finding {
        finding: "the fused-and-stiff spine needs the most anteversion".into(),
        holds: rows.iter().all(|r| r.scenario == "fused-stiff-S1-L5-L4" || r.optimal_anteversion_deg < fs),
        margin_deg: fs - rows.iter().filter(|r| r.scenario != "fused-stiff-S1-L5-L4").map(|r| r.optimal_anteversion_deg).fold(f64::NEG_INFINITY, f64::max),
        detail: format!("{fs:.1}°"),
    });
    let cn = c("normal");
    out.push(Finding {
        finding: "with the clinical 42°/23°, stiff and fused spines keep a smaller minimum AID than the normal one".into(),
        holds: others.iter().all(|r| r.clinical_min_aid_deg < cn),
        margin_deg: cn - others.iter().map(|r| r.clinical_min_aid_deg).fold(f64::NEG_INFINITY, f64::max),
        detail: format!("normal {cn:.1}°; others {}", others.iter().map(|r| format!("{:.1}°", r.clinical_min_aid_deg)).collect::<Vec<_>>().join(", ")),
    });
    out.push(Finding {
        finding: "some orientations inside the Lewinnek zone impinge (AID ≤ 0) for the stiff spine".into(),
        holds: lewinnek_impinging_stiff > 0,
        margin_deg: -lewinnek_worst_stiff_deg,
        detail: format!("{lewinnek_impinging_stiff} of 441 orientations at 1° (the worst keeps {lewinnek_worst_stiff_deg:.2}°)"),
    });
    out
}

/// One scenario's row, from its solved motion.
pub fn table10_row(solution: &StsSolution, implant: &Implant, paper: &PaperRow) -> Result<Table10Row, InputError> {
    let r = &solution.result;
    let motion = r.hip_motion()?;
    let rec = optimise_cup(implant, &motion, &OptimiserSettings::default())?;
    let clinical = aid_trajectory(implant, &CupOrientation::from_degrees(42.0, 23.0), &motion)?;
    let lit = aid_trajectory(
        implant,
        &CupOrientation::from_degrees(paper.literature_inclination_deg, paper.literature_anteversion_deg),
        &motion,
    )?;
    let category = classify_patient(&r.scenario.spine(), r.delta_ss_deg.to_radians())?;
    let ant = rec.cup.anteversion_deg();
    let aid = rec.min_aid_rad.to_degrees();
    Ok(Table10Row {
        scenario: r.scenario.name.clone(),
        mesh: r.transcription,
        status: r.status,
        iterations: r.iterations,
        nlp_tolerance: r.nlp_tolerance,
        optimal_anteversion_deg: ant,
        optimal_inclination_deg: rec.cup.inclination_deg(),
        min_aid_deg: aid,
        critical_percent: rec.critical.percent_of_motion,
        critical_side: rec.critical.side.name().into(),
        clinical_min_aid_deg: clinical.minimum.aid_rad.to_degrees(),
        literature_min_aid_deg: lit.minimum.aid_rad.to_degrees(),
        paper_anteversion_deg: paper.optimal_anteversion_deg,
        paper_min_aid_deg: paper.min_aid_deg,
        paper_clinical_aid_deg: paper.clinical_aid_deg,
        anteversion_difference_deg: ant - paper.optimal_anteversion_deg,
        min_aid_difference_deg: aid - paper.min_aid_deg,
        category: category.label_with_sacrum(),
        peak_hip_flexion_deg: r.peak_hip_flexion_deg,
        peak_strength_share: r.peak_strength().1,
        delta_ss_deg: r.delta_ss_deg,
        delta_ll_deg: r.delta_ll_deg,
    })
}

/// Solves the eight scenarios (cold) and builds the table. `segments` overrides the default grid
/// when given. Natively the solves share the machine's cores ([`default_threads`]); the table is
/// the same, bit for bit, whatever the number of threads (each solve is cold and independent).
pub fn reproduce(settings: &StsSettings, implant: &Implant, segments: Option<usize>) -> Result<Table10, InputError> {
    reproduce_with_threads(settings, implant, segments, default_threads())
}

/// Worker threads for [`reproduce`]: the available parallelism natively (at most 8), 1 in wasm.
pub fn default_threads() -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::thread::available_parallelism().map(|n| n.get().min(8)).unwrap_or(1)
    }
    #[cfg(target_arch = "wasm32")]
    {
        1
    }
}

/// [`reproduce`] with `threads` workers (1: in the calling thread).
pub fn reproduce_with_threads(
    settings: &StsSettings,
    implant: &Implant,
    segments: Option<usize>,
    threads: usize,
) -> Result<Table10, InputError> {
    let mut scenarios = Vec::with_capacity(8);
    for (name, paper) in SCENARIO_NAMES.iter().zip(PAPER_TABLE10.iter()) {
        debug_assert_eq!(*name, paper.scenario);
        let mut scenario = Scenario::named(name)?;
        if let Some(s) = segments {
            scenario.segments = s;
        }
        scenarios.push(scenario);
    }
    // Cold solves: each row is then reproducible on its own (`hipspine optimize-cup`), and
    // a warm start from the normal spine can stall where a cold start does not.
    let solutions = solve_all(&scenarios, settings, threads);
    let mut rows = Vec::with_capacity(8);
    let mut lewinnek_impinging_stiff = 0;
    let mut lewinnek_worst_stiff_deg = f64::NAN;
    for ((solution, name), paper) in solutions.into_iter().zip(SCENARIO_NAMES).zip(PAPER_TABLE10.iter()) {
        let solution = solution?;
        if name == "stiff" {
            let scan = crate::implant::scan_orientations(implant, &solution.result.hip_motion()?, &Default::default())?;
            lewinnek_impinging_stiff = scan.impinging.len();
            lewinnek_worst_stiff_deg = scan.worst.critical.aid_rad.to_degrees();
        }
        rows.push(table10_row(&solution, implant, paper)?);
    }
    let findings = findings(&rows, lewinnek_impinging_stiff, lewinnek_worst_stiff_deg);
    Ok(Table10 { rows, findings, lewinnek_impinging_stiff, lewinnek_worst_stiff_deg })
}

/// Cold solves of `scenarios`, in their order, on `threads` workers taking the next unsolved
/// scenario as they finish (one solver each).
fn solve_all(scenarios: &[Scenario], settings: &StsSettings, threads: usize) -> Vec<Result<StsSolution, InputError>> {
    #[cfg(not(target_arch = "wasm32"))]
    if threads > 1 {
        use std::sync::atomic::{AtomicUsize, Ordering};
        use std::sync::Mutex;
        let next = AtomicUsize::new(0);
        let slots: Vec<Mutex<Option<Result<StsSolution, InputError>>>> = scenarios.iter().map(|_| Mutex::new(None)).collect();
        std::thread::scope(|scope| {
            for _ in 0..threads.min(scenarios.len()) {
                scope.spawn(|| {
                    let mut sts = SitToStand::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= scenarios.len() {
                            break;
                        }
                        let solved = sts.solve(&scenarios[i], settings);
                        *slots[i].lock().expect("a solve does not poison its slot") = Some(solved);
                    }
                });
            }
        });
        return slots
            .into_iter()
            .map(|m| m.into_inner().expect("no worker panicked holding a slot").expect("every scenario was taken"))
            .collect();
    }
    let _ = threads;
    let mut sts = SitToStand::new();
    scenarios.iter().map(|s| sts.solve(s, settings)).collect()
}
