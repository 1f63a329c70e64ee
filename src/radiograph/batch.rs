//! Cohorts: one plan per patient row of a CSV (`hipspine batch`).
//!
//! Input: a header row naming any subset of [`input_columns`], then one row per patient; an
//! empty cell is "not measured" (or the default). Output: one row per input row, in the input's
//! order, with [`OUTPUT_COLUMNS`]; a row that cannot be planned keeps its row number and says
//! why in `error`, and the batch goes on.
//!
//! Identical to one-at-a-time runs (the default): every motion is solved cold with
//! [`SitToStand::solve`], on the fitted scenario and settings, exactly as `hipspine optimize-cup`
//! solves it, and the cup is found with the same settings; so every number of a row is the one
//! that `optimize-cup --json` prints for that patient, bit for bit (the CSV prints each number in
//! its shortest round-trip form), whatever the row order and the number of threads (tested,
//! tests/batch.rs). The fits and the motions run on all cores, one patient at a time per worker;
//! a worker keeps one solver, so the KKT pattern and its symbolic analysis (which depend only on
//! the problem's structure, not on the patient's numbers) are reused from one patient to the next;
//! nothing numeric is carried over.
//!
//! Warm starts (`warm: true`, `hipspine batch --warm`; not identical): each worker takes the next
//! chunk of [`CHUNK`] patients in an order that puts similar patients next to each other (the
//! same problem structure, then a nearest-neighbour chain, `similarity_order`), each solve
//! warm-started from the previous patient of its chunk (capped at
//! [`crate::planner::WARM_START_ITERATION_CAP`] iterations, then a cold solve). The chunks do not
//! depend on the number of threads, so neither do the results (tested). Each warm row is a
//! converged solution of that patient's own problem, to the solver's tolerance (its `status` and
//! `nlp_tolerance` say so), but the motion problem is not convex: a start from another patient's
//! motion can end in a neighbouring local optimum, so a warm row can differ from the
//! one-at-a-time plan (on 1,000 generated patients 96 of 699 rows by more than 0.1°, the largest
//! by 7.1° of recommended anteversion: docs/results.md), and it depends on the other rows.

use super::{fit_radiographs, hip_spine_group, Radiographs};
use crate::error::InputError;
use crate::implant::{classify_patient, optimise_cup, scan_orientations, OptimiserSettings, OrientationGrid};
use crate::planner::schema::InputSchema;
use crate::planner::ImplantInput;
use crate::spine::LumbarLevel;
use crate::sts::{Scenario, SitToStand, StsSettings, StsSolution};

/// Patients per chunk of warm-started solves.
pub const CHUNK: usize = 16;

/// The parts of a plan request whose schema fields are columns of a patients CSV: the
/// patient's size, the spine (the stiffness factor, used only when no seated measurement is
/// given), the motion (seat, duration, grid), the implant (Table 9 defaults) and the radiographs.
pub const INPUT_PATHS: [&str; 5] = ["patient", "spine", "motion", "cup.implant", crate::planner::RADIOGRAPHS];

/// The columns a patients CSV may have (any subset, any order): an identifier, the fused levels
/// (`S1-L5;L5-L4`, separated by `;`, `|` or spaces) and every field of the input schema in
/// [`INPUT_PATHS`], by its schema name (`pi_deg`, `height_cm`, `stem_anteversion_deg`, …).
pub fn input_columns() -> Vec<&'static str> {
    let schema = InputSchema::current();
    let fields = schema.fields.iter().filter(|f| INPUT_PATHS.contains(&f.path)).map(|f| f.name);
    ["id", "fused_levels"].into_iter().chain(fields).collect()
}

/// The output columns.
pub const OUTPUT_COLUMNS: [&str; 30] = [
    "row",
    "id",
    "error",
    "fitted_stiffness_factor",
    "fitted_from",
    "hip_spine_group",
    "category",
    "pi_deg",
    "pt_standing_deg",
    "ll_standing_deg",
    "pt_sitting_deg",
    "ll_sitting_deg",
    "delta_ss_deg",
    "recommended_inclination_deg",
    "recommended_anteversion_deg",
    "functional_sitting_inclination_deg",
    "functional_sitting_anteversion_deg",
    "reference_inclination_deg",
    "reference_anteversion_deg",
    "rule_anteversion_departure_deg",
    "min_aid_deg",
    "min_aid_percent",
    "min_aid_side",
    "lewinnek_impinging",
    "status",
    "nlp_tolerance",
    "iterations",
    "peak_strength_joint",
    "peak_strength_share",
    "strained",
];

/// One patient as read from the CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct PatientRow {
    /// 1-based row number among the data rows (the header is row 0).
    pub row: usize,
    pub id: String,
    pub radiographs: Radiographs,
    pub scenario: Scenario,
    pub settings: StsSettings,
    pub implant: ImplantInput,
}

/// One patient's plan, or why there is none.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PatientResult {
    pub row: usize,
    pub id: String,
    pub error: Option<String>,
    /// The other columns of [`OUTPUT_COLUMNS`], already formatted, in their order (empty when
    /// not applicable).
    pub cells: Vec<String>,
}

impl PatientResult {
    /// The formatted cell of `column`, one of [`OUTPUT_COLUMNS`] after `row`, `id` and `error`
    /// (`None` for another name, or for a row without cells).
    pub fn cell(&self, column: &str) -> Option<&str> {
        let i = OUTPUT_COLUMNS[3..].iter().position(|c| *c == column)?;
        self.cells.get(i).map(String::as_str)
    }
}

/// Parses the CSV. A bad header (an unknown column, a repeated one) fails the whole file, naming
/// the column; a bad cell fails only its row.
pub fn parse_patients_csv(text: &str) -> Result<Vec<Result<PatientRow, (usize, String)>>, InputError> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let Some(header) = lines.next() else {
        return Err(InputError::new("input", "the CSV is empty (it needs a header row)"));
    };
    let names: Vec<String> = header.split(',').map(|h| h.trim().to_string()).collect();
    let columns = input_columns();
    for (i, n) in names.iter().enumerate() {
        if !columns.contains(&n.as_str()) {
            return Err(InputError::new("input", format!("unknown column `{n}`; the columns are {}", columns.join(", "))));
        }
        if names[..i].contains(n) {
            return Err(InputError::new("input", format!("column `{n}` appears twice")));
        }
    }
    Ok(lines.enumerate().map(|(k, line)| parse_row(k + 1, &names, line).map_err(|e| (k + 1, e))).collect())
}

fn parse_row(row: usize, names: &[String], line: &str) -> Result<PatientRow, String> {
    let cells: Vec<&str> = line.split(',').map(str::trim).collect();
    if cells.len() != names.len() {
        return Err(format!("{} cells for {} columns", cells.len(), names.len()));
    }
    let mut p = PatientRow {
        row,
        id: String::new(),
        radiographs: Radiographs::default(),
        scenario: Scenario { name: "radiographs".into(), ..Scenario::default() },
        // the planner's mesh, as `hipspine optimize-cup` without `--mesh` solves it
        settings: StsSettings { transcription: crate::planner::schema_mesh::PLANNER_MESH, ..StsSettings::default() },
        implant: ImplantInput::default(),
    };
    let schema = InputSchema::current();
    for (name, cell) in names.iter().zip(cells) {
        if cell.is_empty() {
            continue;
        }
        // a number; its range is checked with the whole row (the fit, the scenario and the
        // implant validate against the schema), so that the row keeps its id in the output
        let num = || cell.parse::<f64>().map_err(|_| format!("`{name}`: not a number: `{cell}`"));
        match name.as_str() {
            "id" => p.id = cell.to_string(),
            "fused_levels" => {
                for item in cell.split([';', '|', ' ']).filter(|s| !s.is_empty()) {
                    if item.eq_ignore_ascii_case("none") {
                        continue;
                    }
                    let level = LumbarLevel::parse_fusable("fused_levels", item).map_err(|e| e.to_string())?;
                    if p.scenario.fused_levels.contains(&level) {
                        return Err(format!("`fused_levels`: level `{}` is listed twice", level.name()));
                    }
                    p.scenario.fused_levels.push(level);
                }
            }
            "stiffness_factor" => p.scenario.stiffness_factor = num()?,
            "height_cm" => p.scenario.height_cm = num()?,
            "mass_kg" => p.scenario.mass_kg = num()?,
            "duration_s" => p.scenario.duration_s = num()?,
            "segments" => {
                // a whole number (the scenario holds it as one)
                let v = num()?;
                schema.field("segments").expect("a schema field").check(v, &|_| None).map_err(|e| e.to_string())?;
                p.scenario.segments = v as usize;
            }
            "sitting_knee_deg" => p.settings.sitting_knee_deg = num()?,
            "head_diameter_mm" => p.implant.head_diameter_mm = num()?,
            "neck_diameter_mm" => p.implant.neck_diameter_mm = num()?,
            "cup_opening_deg" => p.implant.cup_opening_deg = num()?,
            "neck_shaft_angle_deg" => p.implant.neck_shaft_angle_deg = num()?,
            "stem_flexion_deg" => p.implant.stem_flexion_deg = num()?,
            "stem_adduction_deg" => p.implant.stem_adduction_deg = num()?,
            "stem_anteversion_deg" => p.implant.stem_anteversion_deg = num()?,
            field => {
                let v = num()?;
                p.radiographs.set(field, Some(v));
            }
        }
    }
    Ok(p)
}

/// A fitted patient, ready to solve.
struct Prepared {
    index: usize,
    fit: super::RadiographFit,
    implant: crate::implant::Implant,
}

fn prepare(p: &PatientRow) -> Result<(super::RadiographFit, crate::implant::Implant), String> {
    let implant = p.implant.to_implant().map_err(|e| e.to_string())?;
    let fit = fit_radiographs(&p.scenario, &p.settings, &p.radiographs).map_err(|e| e.to_string())?;
    Ok((fit, implant))
}

/// A number in its shortest round-trip form (`f(v).parse() == Ok(v)`), as `optimize-cup --json`
/// prints it, so that a row can be compared with one-at-a-time runs bit for bit.
fn f(v: f64) -> String {
    format!("{v}")
}

/// The per cent of motion rounded to 1e-9 (as `optimize-cup --json` prints `critical_percent`:
/// 40, not 40.00000000000001).
fn percent(v: f64) -> String {
    f((v * 1e9).round() / 1e9)
}

/// The last three cells: the joint with the largest peak torque as a share of its strength,
/// that share, and whether the motion is strained (`sts::STRAIN_SHARE`).
fn strain_cells(r: &crate::sts::StsResult) -> [String; 3] {
    let (joint, share) = r.peak_strength();
    [joint, f(share), r.is_strained().to_string()]
}

/// The plan of one fitted patient from its solved motion.
fn finish_row(row: &PatientRow, prepared: &Prepared, solution: &StsSolution) -> Result<Vec<String>, InputError> {
    let fit = &prepared.fit;
    let r = &solution.result;
    let motion = r.hip_motion()?;
    let rec = optimise_cup(&prepared.implant, &motion, &OptimiserSettings::default())?;
    let lewinnek = scan_orientations(&prepared.implant, &motion, &OrientationGrid::lewinnek(1f64.to_radians()))?;
    let category = classify_patient(&fit.scenario.spine(), r.delta_ss_deg.to_radians())?;
    let m = &fit.model;
    let seated = rec.cup.tilted((m.pt_sitting_deg - m.pt_standing_deg).to_radians());
    let reference = fit.reference_tilt_deg.map(|t| rec.cup.tilted((t - m.pt_standing_deg).to_radians()));
    let group = hip_spine_group(m, fit.measured_pi_minus_ll_deg, fit.measured_delta_ss_deg);
    let departure = group.anteversion_departure_deg(rec.cup.anteversion_deg());
    let _ = row;
    Ok(vec![
        fit.fitted_stiffness_factor.map(f).unwrap_or_default(),
        fit.fitted_from.map(|m| m.name().to_string()).unwrap_or_default(),
        group.group.clone(),
        category.label_with_sacrum(),
        f(m.pi_deg),
        f(m.pt_standing_deg),
        f(m.ll_standing_deg),
        f(m.pt_sitting_deg),
        f(m.ll_sitting_deg),
        f(m.delta_ss_deg),
        f(rec.cup.inclination_deg()),
        f(rec.cup.anteversion_deg()),
        f(seated.inclination_deg()),
        f(seated.anteversion_deg()),
        reference.map(|c| f(c.inclination_deg())).unwrap_or_default(),
        reference.map(|c| f(c.anteversion_deg())).unwrap_or_default(),
        departure.map(f).unwrap_or_default(),
        f(rec.min_aid_rad.to_degrees()),
        percent(rec.critical.percent_of_motion),
        rec.critical.side.name().to_string(),
        lewinnek.impinging.len().to_string(),
        r.status.to_string(),
        r.nlp_tolerance.map(|t| format!("{t:e}")).unwrap_or_default(),
        r.iterations.to_string(),
    ]
    .into_iter()
    .chain(strain_cells(r))
    .collect())
}

/// Options of [`run_batch`].
#[derive(Clone, Copy, Debug)]
pub struct BatchOptions {
    pub threads: usize,
    /// Warm starts between neighbouring patients: faster, but a row can differ from the
    /// one-at-a-time plan (module docs). `false` (the default of `hipspine batch`): every motion
    /// solved as `hipspine optimize-cup` solves it, bit for bit.
    pub warm: bool,
}

/// Plans every row (see the module docs); `progress` is called with the number of patients done
/// (from any worker). The results are in the input's order, one per row.
pub fn run_batch(rows: &[Result<PatientRow, (usize, String)>], options: BatchOptions, progress: &(dyn Fn(usize) + Sync)) -> Vec<PatientResult> {
    let mut results: Vec<PatientResult> = rows
        .iter()
        .map(|r| match r {
            Ok(p) => PatientResult { row: p.row, id: p.id.clone(), ..Default::default() },
            Err((row, e)) => PatientResult { row: *row, error: Some(e.clone()), ..Default::default() },
        })
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(results.iter().filter(|r| r.error.is_some()).count());
    let tick = || progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
    let parsed: Vec<(usize, &PatientRow)> = rows.iter().enumerate().filter_map(|(i, r)| r.as_ref().ok().map(|p| (i, p))).collect();
    if !options.warm {
        // one patient per task: fit, cold motion, cup; each worker keeps its solver (and so the
        // symbolic analysis of each problem structure it has met)
        let planned = par_map_with(&parsed, options.threads, SitToStand::new, |sts, (index, p)| {
            let cells = prepare(p).and_then(|(fit, implant)| {
                let prepared = Prepared { index: *index, fit, implant };
                let sol = sts.solve(&prepared.fit.scenario, &prepared.fit.settings).map_err(|e| e.to_string())?;
                finish_row(p, &prepared, &sol).map_err(|e| e.to_string())
            });
            tick();
            cells
        });
        for ((index, _), cells) in parsed.iter().zip(planned) {
            match cells {
                Ok(c) => results[*index].cells = c,
                Err(e) => results[*index].error = Some(e),
            }
        }
        return results;
    }
    // the fits (cheap, but a cohort has many) on all cores
    let fits = par_map(&parsed, options.threads, |(_, p)| prepare(p));
    let mut prepared: Vec<Prepared> = Vec::new();
    for ((index, _), fit) in parsed.iter().zip(fits) {
        match fit {
            Ok((fit, implant)) => prepared.push(Prepared { index: *index, fit, implant }),
            Err(e) => {
                results[*index].error = Some(e);
                tick();
            }
        }
    }
    let prepared = similarity_order(prepared);
    let chunks: Vec<&[Prepared]> = prepared.chunks(CHUNK).collect();
    let solved = par_map(&chunks, options.threads, |chunk| {
        let mut sts = SitToStand::new();
        let mut anchor: Option<StsSolution> = None;
        let mut out = Vec::with_capacity(chunk.len());
        for p in chunk.iter() {
            let row = rows[p.index].as_ref().expect("only parsed rows are prepared");
            let solved = crate::planner::session::solve_warm_capped(&mut sts, &p.fit.scenario, &p.fit.settings, anchor.as_ref()).map(|(sol, _)| sol);
            let cells = match solved {
                Ok(sol) => {
                    let cells = finish_row(row, p, &sol).map_err(|e| e.to_string());
                    if sol.result.status.is_converged() {
                        anchor = Some(sol);
                    }
                    cells
                }
                Err(e) => Err(e.to_string()),
            };
            out.push((p.index, cells));
            tick();
        }
        out
    });
    for (index, cells) in solved.into_iter().flatten() {
        match cells {
            Ok(c) => results[index].cells = c,
            Err(e) => results[index].error = Some(e),
        }
    }
    results
}

/// What makes two fitted patients' motions alike, in degrees: the seated hip (seat less the
/// pelvis's recline standing → seated, which set the motion's first posture), the standing pelvis
/// and lordosis, the pelvic incidence and the spine's total seated flexion (its fitted stiffness).
fn features(p: &Prepared) -> [f64; 5] {
    let m = &p.fit.model;
    let hip = p.fit.settings.sitting_knee_deg - (m.pt_sitting_deg - m.pt_standing_deg);
    [hip, m.pt_standing_deg, m.ll_standing_deg, m.pi_deg, p.fit.sitting_lumbar_flexion_deg.iter().sum()]
}

/// The patients in the order they are solved: grouped by problem structure (fused levels, grid,
/// duration: a warm start needs the same), then within a group a nearest-neighbour chain over
/// [`features`] (from the patient with the lowest seated hip, each next one the closest not yet
/// taken; ties by row), so that each warm start comes from a similar patient. Depends only on the
/// rows, not on the threads.
fn similarity_order(mut prepared: Vec<Prepared>) -> Vec<Prepared> {
    let key = |p: &Prepared| (p.fit.scenario.fused_levels.clone(), p.fit.scenario.segments, p.fit.scenario.duration_s.to_bits());
    prepared.sort_by(|a, b| key(a).cmp(&key(b)).then(features(a)[0].total_cmp(&features(b)[0])).then(a.index.cmp(&b.index)));
    let mut out: Vec<Prepared> = Vec::with_capacity(prepared.len());
    let mut rest = prepared;
    while !rest.is_empty() {
        // a new group starts at its lowest seated hip (the first of the sorted rest)
        let mut group: Vec<Prepared> = Vec::new();
        let k0 = key(&rest[0]);
        let mut i = 0;
        while i < rest.len() {
            if key(&rest[i]) == k0 {
                group.push(rest.remove(i));
            } else {
                i += 1;
            }
        }
        let feats: Vec<[f64; 5]> = group.iter().map(features).collect();
        let mut taken = vec![false; group.len()];
        let mut chain = vec![0usize];
        taken[0] = true;
        for _ in 1..group.len() {
            let last = feats[*chain.last().expect("started")];
            let d = |j: usize| feats[j].iter().zip(&last).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
            let next = (0..group.len())
                .filter(|&j| !taken[j])
                .min_by(|&a, &b| d(a).total_cmp(&d(b)).then(group[a].index.cmp(&group[b].index)))
                .expect("one left");
            taken[next] = true;
            chain.push(next);
        }
        let mut slots: Vec<Option<Prepared>> = group.into_iter().map(Some).collect();
        out.extend(chain.into_iter().map(|j| slots[j].take().expect("each once")));
    }
    out
}

/// `f` over `items` on `threads` workers (each taking the next item as it finishes), the results
/// in the items' order; in the calling thread with one worker (and always in wasm).
fn par_map<T: Sync, R: Send>(items: &[T], threads: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    par_map_with(items, threads, || (), |_, item| f(item))
}

/// [`par_map`] with a scratch state per worker (`init` once per worker, then handed to each of
/// its items in turn): `f` must not let the state change its results.
fn par_map_with<T: Sync, S, R: Send>(items: &[T], threads: usize, init: impl Fn() -> S + Sync, f: impl Fn(&mut S, &T) -> R + Sync) -> Vec<R> {
    #[cfg(not(target_arch = "wasm32"))]
    if threads > 1 && items.len() > 1 {
        use std::sync::atomic::{AtomicUsize, Ordering};
        use std::sync::Mutex;
        let next = AtomicUsize::new(0);
        let slots: Vec<Mutex<Option<R>>> = items.iter().map(|_| Mutex::new(None)).collect();
        std::thread::scope(|scope| {
            for _ in 0..threads.min(items.len()) {
                scope.spawn(|| {
                    let mut state = init();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= items.len() {
                            break;
                        }
                        let r = f(&mut state, &items[i]);
                        *slots[i].lock().expect("a worker does not poison its slot") = Some(r);
                    }
                });
            }
        });
        return slots.into_iter().map(|m| m.into_inner().expect("no worker panicked").expect("every item was taken")).collect();
    }
    let _ = threads;
    let mut state = init();
    items.iter().map(|item| f(&mut state, item)).collect()
}

/// The results as CSV ([`OUTPUT_COLUMNS`]).
pub fn results_csv(results: &[PatientResult]) -> String {
    let quote = |s: &str| {
        if s.contains([',', '"', '\n']) {
            format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
        } else {
            s.to_string()
        }
    };
    let mut out = OUTPUT_COLUMNS.join(",");
    out.push('\n');
    for r in results {
        let mut cells = vec![r.row.to_string(), quote(&r.id), quote(r.error.as_deref().unwrap_or(""))];
        if r.cells.is_empty() {
            cells.extend(std::iter::repeat_n(String::new(), OUTPUT_COLUMNS.len() - 3));
        } else {
            cells.extend(r.cells.iter().map(|c| quote(c)));
        }
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn similar_patients_are_solved_one_after_the_other() {
        // two structures (no fusion, S1-L5), seated changes far apart and close together
        let csv = "id,pt_standing_deg,pt_sitting_deg,fused_levels\na,13,40,\nb,13,22,S1-L5\nc,13,21,\nd,13,39,\ne,13,24,S1-L5\nf,13,30,\n";
        let rows = parse_patients_csv(csv).unwrap();
        let prepared: Vec<Prepared> = rows
            .iter()
            .enumerate()
            .map(|(index, r)| {
                let (fit, implant) = prepare(r.as_ref().unwrap()).unwrap();
                Prepared { index, fit, implant }
            })
            .collect();
        let order: Vec<&str> = similarity_order(prepared).iter().map(|p| rows[p.index].as_ref().unwrap().id.as_str()).collect();
        // the unfused group first (its key sorts first), from its most reclined seated pelvis (the
        // lowest seated hip), each next the nearest; then the fused pair
        assert_eq!(order, vec!["a", "d", "f", "c", "e", "b"]);
    }

    #[test]
    fn bad_rows_are_reported_by_number_and_bad_headers_by_name() {
        let e = parse_patients_csv("pi_deg,shoe_size\n50,42\n").unwrap_err();
        assert!(e.message.contains("shoe_size"), "{e}");
        let rows = parse_patients_csv("id,pi_deg,fused_levels\na,50,\nb,abc,\nc,55,S1-L5;L9\nd,52,S1-L5;L5-L4\ne,1\n").unwrap();
        assert_eq!(rows.len(), 5);
        assert!(rows[0].is_ok());
        assert_eq!(rows[1].as_ref().unwrap_err().0, 2);
        assert!(rows[1].as_ref().unwrap_err().1.contains("pi_deg"));
        assert!(rows[2].as_ref().unwrap_err().1.contains("L9"));
        let d = rows[3].as_ref().unwrap();
        assert_eq!(d.scenario.fused_levels, vec![LumbarLevel::S1L5, LumbarLevel::L5L4]);
        assert_eq!(d.radiographs.pi_deg, Some(52.0));
        assert!(rows[4].is_err());
    }
}
