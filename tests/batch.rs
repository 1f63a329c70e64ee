//! Cohorts (`hipspine batch`, issue #14): no row is lost, a bad row is reported by its number, and
//! every row is the plan that one `hipspine optimize-cup` run gives that patient, bit for bit,
//! whatever the order of the rows and the number of threads. The warm-started variant
//! (`--warm`) is checked only for not depending on the threads.

use hipspine::planner::schema::InputSchema;
use hipspine::radiograph::batch::{parse_patients_csv, run_batch, BatchOptions, PatientResult, OUTPUT_COLUMNS};

/// Three patients the fit accepts (one with radiographs, one fused with a reference tilt, one
/// without radiographs but with its own height and stem), a bad cell and a refused fit.
const HEADER: &str = "id,pi_deg,pt_standing_deg,ll_standing_deg,pt_sitting_deg,ll_sitting_deg,reference_tilt_deg,fused_levels,height_cm,stem_anteversion_deg";
const ROWS: [&str; 5] = [
    "a,50,12,58,30,44,,,,",
    "bad,55,abc,60,26,50,,,,",
    "c,58,15,62,32,46,5,S1-L5,,",
    "refused,55,10,60,40,15,,S1-L5;L5-L4,,",
    "e,,,,,,,,160,10",
];

fn csv(rows: &[&str]) -> String {
    let mut s = String::from(HEADER);
    for r in rows {
        s.push('\n');
        s.push_str(r);
    }
    s.push('\n');
    s
}

fn hipspine(args: &[String]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

/// The command-line options of one CSV row (each column's flag from the input schema).
fn options_of(row: &str) -> Vec<String> {
    let schema = InputSchema::current();
    let mut args = Vec::new();
    for (name, cell) in HEADER.split(',').zip(row.split(',')) {
        if cell.is_empty() || name == "id" {
            continue;
        }
        if name == "fused_levels" {
            args.push("--fused".to_string());
            args.push(cell.replace(';', ","));
        } else {
            args.push(format!("--{}", schema.field(name).unwrap_or_else(|| panic!("no field {name}")).flag));
            args.push(cell.to_string());
        }
    }
    args
}

/// The text of a top-level value of pretty-printed JSON (a number as printed, a string without
/// its quotes, `null`; absent also as `null`: without radiographs optimize-cup prints no
/// `fitted_from`): read from the text, because serde_json's own float parser is not bit-exact
/// without its `float_roundtrip` feature.
fn raw(json: &str, key: &str) -> String {
    let tag = format!("\n  \"{key}\": ");
    let Some(at) = json.find(&tag) else { return "null".into() };
    let at = at + tag.len();
    let rest = &json[at..];
    let end = rest.find(['\n']).unwrap_or(rest.len());
    rest[..end].trim_end_matches(',').trim_matches('"').to_string()
}

/// Equal bit for bit as numbers (both parsed by Rust's exact parser), or as text, or empty
/// against `null`.
fn same(batch: &str, single: &str) -> bool {
    match (batch.parse::<f64>(), single.parse::<f64>()) {
        (Ok(a), Ok(b)) => a.to_bits() == b.to_bits(),
        _ => batch == single || (batch.is_empty() && single == "null"),
    }
}

fn by_id(results: &[PatientResult]) -> std::collections::BTreeMap<String, (Option<String>, Vec<String>)> {
    results.iter().map(|r| (r.id.clone(), (r.error.clone(), r.cells.clone()))).collect()
}

#[test]
fn every_batch_row_is_the_optimize_cup_plan_of_that_patient_bit_for_bit_in_any_order_on_any_threads() {
    let rows = parse_patients_csv(&csv(&ROWS)).unwrap();
    let one = run_batch(&rows, BatchOptions { threads: 1, warm: false }, &|_| {});
    // no row lost, in the input's order, bad rows by number and field
    assert_eq!(one.iter().map(|r| r.row).collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
    assert_eq!(one.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(), vec!["a", "", "c", "refused", "e"]);
    assert!(one[1].error.as_ref().unwrap().contains("pt_standing_deg"), "{:?}", one[1].error);
    assert!(one[3].error.as_ref().unwrap().contains("ll_sitting_deg"), "{:?}", one[3].error);

    // the rows shuffled, on two threads: the same rows (by id; the row numbers follow the file)
    let shuffled = parse_patients_csv(&csv(&[ROWS[4], ROWS[3], ROWS[0], ROWS[2], ROWS[1]])).unwrap();
    let two = run_batch(&shuffled, BatchOptions { threads: 2, warm: false }, &|_| {});
    let (mut a, mut b) = (by_id(&one), by_id(&two));
    // the bad row has no id; its error names the row's field either way
    a.remove("");
    b.remove("");
    assert_eq!(a, b, "the order of the rows and the threads change nothing");

    // every number of every planned row is the one `optimize-cup --json` (and, for the
    // Lewinnek count, `lewinnek --json`) prints for that patient
    fn json_key(column: &str) -> &str {
        match column {
            "delta_ss_deg" => "posture_delta_ss_deg",
            "min_aid_percent" => "critical_percent",
            "min_aid_side" => "critical_side",
            c => c,
        }
    }
    let mut compared = 0;
    for (r, line) in one.iter().zip(ROWS) {
        if r.id.is_empty() {
            continue; // the bad cell: optimize-cup refuses it as the batch does
        }
        let mut args = vec!["optimize-cup".to_string(), "--json".to_string()];
        args.extend(options_of(line));
        let out = hipspine(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        if let Some(e) = &r.error {
            assert_eq!(out.status.code(), Some(2), "{} refused by the batch ({e}) but not by optimize-cup", r.id);
            assert!(stderr.contains("ll_sitting_deg") && e.contains("ll_sitting_deg"), "{stderr} / {e}");
            continue;
        }
        assert!(out.status.success(), "{}: {stderr}", r.id);
        let single = String::from_utf8(out.stdout).unwrap();
        for name in &OUTPUT_COLUMNS[3..] {
            let cell = r.cell(name).unwrap();
            let value = if *name == "lewinnek_impinging" {
                let mut args = vec!["lewinnek".to_string(), "--json".to_string()];
                args.extend(options_of(line));
                let out = hipspine(&args);
                assert!(out.status.success());
                let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
                v["impinging"].as_array().unwrap().len().to_string()
            } else {
                raw(&single, json_key(name))
            };
            assert!(same(cell, &value), "{} `{name}`: batch `{cell}`, optimize-cup `{value}`", r.id);
            compared += 1;
        }
        assert_eq!(r.cell("status"), Some("converged"), "{}", r.id);
    }
    assert_eq!(compared, 3 * (OUTPUT_COLUMNS.len() - 3));
    // the rows exercise the optional columns: a fitted factor, a reference frame, none fitted
    assert!(!one[0].cell("fitted_stiffness_factor").unwrap().is_empty());
    assert!(!one[2].cell("reference_anteversion_deg").unwrap().is_empty());
    assert!(one[4].cell("fitted_stiffness_factor").unwrap().is_empty());
}

/// `hipspine batch --mesh converged`: every row is the plan of `optimize-cup --mesh converged`
/// for that patient (one patient, through the two command lines), and the converged mesh's
/// plan is not the paper's.
#[test]
fn the_batch_takes_the_mesh_and_its_row_is_the_optimize_cup_plan_on_that_mesh() {
    let dir = std::env::temp_dir().join(format!("hipspine-batch-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("patients.csv");
    std::fs::write(&input, csv(&[ROWS[0]])).unwrap();
    let run = |mesh: &str| {
        let out = hipspine(&["batch".into(), "--input".into(), input.display().to_string(), "--mesh".into(), mesh.into()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stderr).contains(&format!("{mesh} mesh")), "the summary names the mesh");
        let text = String::from_utf8(out.stdout).unwrap();
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
        let cells: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
        assert!(lines.next().is_none());
        (header, cells)
    };
    let (header, converged) = run("converged");
    let (_, paper) = run("paper");
    let at = |name: &str| header.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"));
    let mut args = vec!["optimize-cup".to_string(), "--json".to_string(), "--mesh".to_string(), "converged".to_string()];
    args.extend(options_of(ROWS[0]));
    let out = hipspine(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let single = String::from_utf8(out.stdout).unwrap();
    assert_eq!(raw(&single, "mesh"), "converged");
    for name in ["recommended_anteversion_deg", "recommended_inclination_deg", "min_aid_deg", "fitted_stiffness_factor"] {
        assert!(same(&converged[at(name)], &raw(&single, name)), "`{name}`: batch {}, optimize-cup {}", converged[at(name)], raw(&single, name));
    }
    assert_eq!(converged[at("status")], "converged");
    let ant = |c: &[String]| c[at("recommended_anteversion_deg")].parse::<f64>().unwrap();
    assert!(ant(&converged) > ant(&paper) + 1.0, "converged {} against paper {}", ant(&converged), ant(&paper));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_warm_started_batch_loses_no_row_and_does_not_depend_on_the_threads() {
    let rows = parse_patients_csv(&csv(&ROWS)).unwrap();
    let one = run_batch(&rows, BatchOptions { threads: 1, warm: true }, &|_| {});
    let two = run_batch(&rows, BatchOptions { threads: 2, warm: true }, &|_| {});
    assert_eq!(one, two);
    assert_eq!(one.len(), 5);
    for r in one.iter().filter(|r| r.error.is_none()) {
        assert_eq!(r.cell("status"), Some("converged"), "{}", r.id);
    }
    assert_eq!(one.iter().filter(|r| r.error.is_some()).count(), 2);
}

/// The batch's strain columns and count (docs/sit-to-stand.md, "Strained motions"): patient
/// p0023 of `python3 scripts/generate_patients.py 1000 14`, whose rise needs the knee's full
/// strength, beside row `a`, which needs about a third of it.
#[test]
fn the_batch_marks_a_strained_motion_and_counts_it() {
    let dir = std::env::temp_dir().join(format!("hipspine-batch-strain-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("patients.csv");
    let text = "id,pi_deg,pt_standing_deg,ss_standing_deg,ll_standing_deg,pt_sitting_deg,ss_sitting_deg,ll_sitting_deg\np0023,39.5,21.6,18.0,42.4,55.5,-15.9,14.6\na,50,12,,58,30,,44\n";
    std::fs::write(&input, text).unwrap();
    let out = hipspine(&["batch".into(), "--input".into(), input.display().to_string()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("0 not converged, 1 strained"), "{stderr}");
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, OUTPUT_COLUMNS);
    let at = |name: &str| header.iter().position(|c| *c == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let share = |r: &[&str]| r[at("peak_strength_share")].parse::<f64>().unwrap();
    assert_eq!((rows[0][at("id")], rows[0][at("strained")], rows[0][at("peak_strength_joint")]), ("p0023", "true", "knee"));
    assert!(share(&rows[0]) >= hipspine::sts::STRAIN_SHARE, "{}", share(&rows[0]));
    assert_eq!((rows[1][at("id")], rows[1][at("strained")]), ("a", "false"));
    assert!((0.3..0.4).contains(&share(&rows[1])), "{}", share(&rows[1]));
    std::fs::remove_dir_all(&dir).ok();
}
