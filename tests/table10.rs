//! The reproduction of the paper's Table 10 and its findings (docs/results.md).
//! The findings that do not emerge in our model are kept as ignored tests whose reason gives the
//! numbers, so that `cargo test -- --ignored` shows where the model stands.

use hipspine::implant::Implant;
use hipspine::sts::StsSettings;
use hipspine::table10::{reproduce, reproduce_with_threads, Table10, FINDING_RESOLUTION_DEG, PAPER_TABLE10};
use std::sync::OnceLock;

fn table() -> &'static Table10 {
    static T: OnceLock<Table10> = OnceLock::new();
    T.get_or_init(|| reproduce(&StsSettings::default(), &Implant::default(), None).expect("Table 10"))
}

/// The same table on 50 segments, where the peak hip flexion is resolved to about 0.5° (25
/// segments leave it 2.5–3° low, docs/sit-to-stand.md).
fn fine_table() -> &'static Table10 {
    static T: OnceLock<Table10> = OnceLock::new();
    T.get_or_init(|| reproduce(&StsSettings::default(), &Implant::default(), Some(50)).expect("Table 10 on 50 segments"))
}

/// The table on the converged mesh, the planner's default (`hipspine table10`; the two above are
/// the paper's mesh, `--mesh paper`).
fn converged_table() -> &'static Table10 {
    static T: OnceLock<Table10> = OnceLock::new();
    T.get_or_init(|| {
        let s = StsSettings { transcription: hipspine::sts::Transcription::Converged, ..StsSettings::default() };
        reproduce(&s, &Implant::default(), None).expect("Table 10 on the converged mesh")
    })
}

fn finding_in<'a>(t: &'a Table10, prefix: &str) -> &'a hipspine::table10::Finding {
    t.findings.iter().find(|f| f.finding.starts_with(prefix)).expect("finding exists")
}

fn finding(prefix: &str) -> &'static hipspine::table10::Finding {
    finding_in(table(), prefix)
}

/// The findings the README and docs/results.md claim hold (the others are the ignored tests below).
const CLAIMED: [&str; 5] = [
    "every stiff or fused spine",
    "sacrum involvement needs more anteversion: fusion-S1-L5 >",
    "sacrum involvement needs more anteversion: fusion-S1-L5-L4",
    "the fused-and-stiff spine",
    "with the clinical 42°/23°",
];

/// A claimed finding must hold by more than the solver's resolution on the paper's mesh AND on a
/// twice-finer one: a margin that shrinks into the noise, or a finding that flips with the mesh,
/// fails here rather than passing on a hair.
#[test]
fn each_claimed_finding_holds_by_more_than_the_resolution_on_two_meshes() {
    for (mesh, t) in [("25 segments", table()), ("50 segments", fine_table())] {
        for prefix in CLAIMED {
            let f = finding_in(t, prefix);
            assert!(f.holds && f.margin_deg > FINDING_RESOLUTION_DEG, "{mesh}: {} holds by {:.3}° ({})", f.finding, f.margin_deg, f.detail);
        }
    }
}

/// On the converged mesh (the default of the planner and of `hipspine table10`) every claimed
/// finding holds by more than the resolution, and so does the Lewinnek one, which the paper's
/// 25-segment mesh misses (measured: margins +0.30, +0.92, +1.28, +0.26, +0.47°; 17 of 441
/// Lewinnek cups impinge for the stiff spine, the worst by 3.42°). Every solve converged.
#[test]
fn on_the_converged_mesh_every_claimed_finding_and_the_lewinnek_one_hold() {
    let t = converged_table();
    assert!(t.rows.iter().all(|r| r.status.is_converged()), "{:?}", t.rows.iter().map(|r| r.status).collect::<Vec<_>>());
    for prefix in CLAIMED.iter().chain(&["some orientations inside the Lewinnek zone"]) {
        let f = finding_in(t, prefix);
        assert!(f.holds && f.margin_deg > FINDING_RESOLUTION_DEG, "converged mesh: {} holds by {:.3}° ({})", f.finding, f.margin_deg, f.detail);
    }
    assert!(t.lewinnek_impinging_stiff > 0);
}

/// The margin is the finding's own distance from flipping: positive exactly when it holds.
#[test]
fn a_findings_margin_is_positive_exactly_when_it_holds() {
    for t in [table(), fine_table()] {
        for f in &t.findings {
            assert!(f.margin_deg.is_finite(), "{}", f.finding);
            assert_eq!(f.holds, f.margin_deg >= 0.0, "{}: margin {:.3}°", f.finding, f.margin_deg);
        }
    }
}

/// Every number of `t`'s rows as bits (the JSON form holds each f64 exactly: shortest round trip).
fn bits(t: &Table10) -> Vec<u64> {
    fn walk(v: &serde_json::Value, out: &mut Vec<u64>) {
        match v {
            serde_json::Value::Number(n) => out.push(n.as_f64().unwrap().to_bits()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&serde_json::to_value(&t.rows).unwrap(), &mut out);
    out
}

#[test]
fn the_table_does_not_depend_on_the_number_of_threads() {
    // on the default mesh: one thread against the default pool, every number to the bit
    let one = reproduce_with_threads(&StsSettings::default(), &Implant::default(), None, 1).unwrap();
    let (a, b) = (bits(&one), bits(table()));
    assert_eq!(a.len(), b.len());
    let differ: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
    assert!(differ.is_empty(), "{} of {} numbers differ between 1 thread and the pool", differ.len(), a.len());
    assert_eq!(one.rows, table().rows);
    // the pool above is the machine's parallelism; 3 threads on a coarse grid, whatever the machine
    let coarse = |threads| reproduce_with_threads(&StsSettings::default(), &Implant::default(), Some(12), threads).unwrap();
    assert_eq!(bits(&coarse(1)), bits(&coarse(3)));
}

#[test]
fn every_scenario_converges_and_sits_beside_the_papers_row() {
    let t = table();
    assert_eq!(t.rows.len(), 8);
    for (row, paper) in t.rows.iter().zip(PAPER_TABLE10.iter()) {
        assert_eq!(row.scenario, paper.scenario);
        assert_eq!(row.status, "converged", "{}", row.scenario);
        assert_eq!(row.paper_anteversion_deg, paper.optimal_anteversion_deg);
        assert!((row.anteversion_difference_deg - (row.optimal_anteversion_deg - paper.optimal_anteversion_deg)).abs() < 1e-12);
        assert!((40.0..=45.0).contains(&row.optimal_inclination_deg));
        // the optimum is at least as good as both clinical orientations
        assert!(row.min_aid_deg >= row.clinical_min_aid_deg - 1e-9 && row.min_aid_deg >= row.literature_min_aid_deg - 1e-9);
        assert!(row.min_aid_deg > 0.0, "{} impinges even at its optimum", row.scenario);
    }
    let cat = |n: &str| t.rows.iter().find(|r| r.scenario == n).unwrap().category.clone();
    assert_eq!(cat("normal"), "N");
    assert_eq!(cat("stiff"), "S_A");
    assert_eq!(cat("fusion-S1-L5-L4"), "S_F3 (S1✓)");
    assert_eq!(cat("fusion-L3-L2"), "S_F1 (S1×)");
    assert_eq!(cat("fused-stiff-S1-L5-L4"), "S_F3+S_A (S1✓)");
}

#[test]
fn a_sacral_fusion_needs_more_anteversion_than_the_normal_spine() {
    let t = table();
    let a = |n: &str| t.rows.iter().find(|r| r.scenario == n).unwrap().optimal_anteversion_deg;
    assert!(a("fusion-S1-L5-L4") > a("normal") && a("fusion-S1-L5") > a("normal") && a("fused-stiff-S1-L5-L4") > a("normal"));
}

#[test]
#[ignore = "not on the paper's 25-segment mesh: the stiff spine's worst Lewinnek cup (30°/5°) keeps 0.3° (docs/results.md); see the resolved-mesh and converged-mesh tests"]
fn some_lewinnek_orientations_impinge_for_the_stiff_spine() {
    assert!(finding("some orientations inside the Lewinnek zone").holds);
    assert!(table().lewinnek_impinging_stiff > 0);
}

/// The same finding on 50 segments (measured 1, 3, 3, 6 impinging cups on 30, 40, 50, 60
/// segments): it holds, by more than the resolution, once the motion is resolved.
#[test]
fn some_lewinnek_orientations_impinge_for_the_stiff_spine_on_a_resolved_mesh() {
    let t = fine_table();
    let f = finding_in(t, "some orientations inside the Lewinnek zone");
    assert!(t.lewinnek_impinging_stiff > 0 && f.margin_deg > FINDING_RESOLUTION_DEG, "{}", f.detail);
}

#[test]
#[ignore = "does not emerge: normal optimum 27.8° (paper 23°) with the peak hip flexion of the paper's Table 8 (98.8° against 98°) and a 15° stem (docs/results.md)"]
fn the_normal_optimum_lies_within_23_plus_minus_3() {
    assert!(finding("the normal spine's optimum").holds);
}


#[test]
fn no_table10_spine_is_strained_on_either_mesh() {
    // every spine rises with about a third of its strongest-loaded joint's strength, well below
    // `STRAIN_SHARE` (docs/sit-to-stand.md, "Strained motions")
    for t in [table(), converged_table()] {
        for row in &t.rows {
            assert!((0.3..0.4).contains(&row.peak_strength_share), "{} on {:?}: {}", row.scenario, row.mesh, row.peak_strength_share);
        }
    }
}
