//! The problem set with the adaptive barrier update (`SolverOptions::mu_strategy =
//! MuStrategy::Adaptive`, Nocedal, Wächter & Waltz 2009) beside the monotone default: every
//! case solved to its answer (or reported infeasible), iterations both ways
//! (`cargo test --test nlp_problems adaptive -- --nocapture` prints the table).

use super::{check, find, hs, infeasible, Bvp, Circles, Dense, INF};
use hipspine::nlp::{AdaptiveMuOptions, IterationInfo, MuGlobalization, MuOracle, MuStrategy, NlpProblem, NlpSolver, Solution, SolverOptions, SolverStatus};

fn adaptive(oracle: MuOracle, globalization: MuGlobalization) -> SolverOptions {
    SolverOptions {
        mu_strategy: MuStrategy::Adaptive,
        adaptive_mu: AdaptiveMuOptions { oracle, globalization, ..Default::default() },
        ..Default::default()
    }
}

/// A case's acceptance test.
type Accept = Box<dyn Fn(&Solution) -> Result<(), String>>;

/// One case of the set: a problem, options beyond the strategy, and its acceptance test.
struct Case {
    name: String,
    problem: Box<dyn NlpProblem>,
    tolerance: f64,
    accept: Accept,
    /// Whether every variant must reach the same objective (not HS013: its answer is known
    /// only to the cube root of the final violation).
    same_objective: bool,
}

/// An owned `Dense` (the set's cases outlive the `Hs` they are built from).
struct Owned {
    hs: Box<hs::Hs>,
    scale: f64,
    dup: Vec<usize>,
}

impl Owned {
    fn dense(&self) -> Dense<'_> {
        Dense { hs: &self.hs, scale: self.scale, dup: self.dup.clone() }
    }
}

macro_rules! forward {
    ($($f:ident ( $($a:ident : $t:ty),* ) -> $r:ty;)*) => {
        impl NlpProblem for Owned {
            $(fn $f(&self, $($a: $t),*) -> $r { self.dense().$f($($a),*) })*
        }
    };
}
forward! {
    n_variables() -> usize;
    n_constraints() -> usize;
    bounds(x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) -> ();
    initial_point(x: &mut [f64]) -> ();
    objective(x: &[f64]) -> f64;
    gradient(x: &[f64], grad: &mut [f64]) -> ();
    constraints(x: &[f64], g: &mut [f64]) -> ();
    jacobian_structure() -> Vec<(usize, usize)>;
    jacobian_values(x: &[f64], vals: &mut [f64]) -> ();
    hessian_structure() -> Vec<(usize, usize)>;
    hessian_values(x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) -> ();
}

fn hs_case(name: String, hs: hs::Hs, scale: f64, dup: Option<Vec<usize>>) -> Case {
    let m = hs.kinds.len();
    let owned = Owned { hs: Box::new(hs), scale, dup: dup.unwrap_or_else(|| (0..m).collect()) };
    let reference = find_any(owned.hs.name, &owned.hs);
    Case {
        name,
        problem: Box::new(owned),
        tolerance: 1e-8,
        accept: Box::new(move |s| check(&reference, s, scale)),
        same_objective: true,
    }
}

/// A copy of the problem's data for the acceptance test (the start may be shifted).
fn find_any(name: &str, hs: &hs::Hs) -> hs::Hs {
    let mut h = if name == "infeasible disc" { infeasible() } else { find(name) };
    h.x0 = hs.x0.clone();
    h
}

/// Every case of `tests/nlp_problems` (the HS set; HS013 as in its own test; HS071 ×1e4 and
/// ×1e6; the repeated rows; the two restorations; 4,000 and 6,001 variables; the infeasible
/// pair).
fn problem_set() -> Vec<Case> {
    let mut cases = Vec::new();
    for hs in hs::all() {
        let name = hs.name.to_string();
        if name == "HS013" {
            let m = hs.kinds.len();
            let owned = Owned { hs: Box::new(hs), scale: 1.0, dup: (0..m).collect() };
            cases.push(Case {
                name,
                problem: Box::new(owned),
                tolerance: 1e-8,
                accept: Box::new(|s| {
                    let ok = matches!(s.status, SolverStatus::Solved | SolverStatus::Acceptable)
                        && s.constraint_violation <= 1e-6
                        && (s.objective - 1.0).abs() <= 2.1 * s.constraint_violation.cbrt() + 1e-6;
                    ok.then_some(()).ok_or_else(|| format!("HS013: {:?}, f = {}", s.status, s.objective))
                }),
                same_objective: false,
            });
        } else {
            cases.push(hs_case(name, hs, 1.0, None));
        }
    }
    for scale in [1e4, 1e6] {
        cases.push(hs_case(format!("HS071 ×{scale:e}"), find("HS071"), scale, None));
    }
    for name in ["HS028", "HS048", "HS006", "HS039", "HS071"] {
        let hs = find(name);
        let m = hs.kinds.len();
        cases.push(hs_case(format!("{name} rows ×2"), hs, 1.0, Some((0..m).chain(0..m).collect())));
    }
    for (name, k, shift) in [("HS030", 10.0, 0.0), ("HS039", 1.0, 3.0)] {
        let mut hs = find(name);
        hs.x0 = hs.x0.iter().map(|v| k * v + shift).collect();
        cases.push(hs_case(format!("{name} x0×{k}+{shift}"), hs, 1.0, None));
    }
    cases.push(Case {
        name: "circles 4000".into(),
        problem: Box::new(Circles::new(2000)),
        tolerance: 1e-10,
        accept: Box::new(|s| {
            let p = Circles::new(2000);
            if s.status != SolverStatus::Solved {
                return Err(format!("circles: {:?}", s.status));
            }
            for i in 0..2000 {
                let (x, y) = p.answer(i);
                if (s.x[2 * i] - x).abs() >= 1e-6 || (s.x[2 * i + 1] - y).abs() >= 1e-6 {
                    return Err(format!("circles: point {i} {:?} vs {:?}", &s.x[2 * i..2 * i + 2], (x, y)));
                }
            }
            Ok(())
        }),
        same_objective: true,
    });
    cases.push(Case {
        name: "bvp 6001".into(),
        problem: Box::new(Bvp { n: 3000, cap: INF }),
        tolerance: 1e-8,
        accept: Box::new(|s| {
            if s.status != SolverStatus::Solved {
                return Err(format!("bvp: {:?}", s.status));
            }
            let bad = (0..=3000).find(|&i| {
                let x = i as f64 / 3000.0;
                (s.x[i] - x * (1.0 - x) / 2.0).abs() >= 1e-7
            });
            bad.map_or(Ok(()), |i| Err(format!("bvp: node {i} {}", s.x[i])))
        }),
        same_objective: true,
    });
    cases.push(Case {
        name: "obstacle 6001".into(),
        problem: Box::new(Bvp { n: 3000, cap: 0.1 }),
        tolerance: 1e-8,
        accept: Box::new(|s| {
            if s.status != SolverStatus::Solved {
                return Err(format!("obstacle: {:?}", s.status));
            }
            let a = 0.2f64.sqrt();
            let bad = (0..=3000).find(|&i| {
                let x = i as f64 / 3000.0;
                let d = x.min(1.0 - x);
                let u = if d < a { d * (2.0 * a - d) / 2.0 } else { 0.1 };
                (s.x[i] - u).abs() >= 2e-3
            });
            bad.map_or(Ok(()), |i| Err(format!("obstacle: node {i} {}", s.x[i])))
        }),
        same_objective: true,
    });
    let infeasible_case = |hs: hs::Hs, lo: f64, hi: f64| {
        let m = hs.kinds.len();
        Case {
            name: hs.name.into(),
            problem: Box::new(Owned { hs: Box::new(hs), scale: 1.0, dup: (0..m).collect() }),
            tolerance: 1e-8,
            accept: Box::new(move |s: &Solution| {
                (s.status == SolverStatus::Infeasible && s.constraint_violation > lo && s.constraint_violation < hi)
                    .then_some(())
                    .ok_or_else(|| format!("{:?}, violation {}", s.status, s.constraint_violation))
            }),
            same_objective: false,
        }
    };
    // Least violation 3 − √2 ≈ 1.586 (the other test: within (0.5, 3)); x² = −1: 1.
    cases.push(infeasible_case(infeasible(), 0.5, 3.0));
    cases.push(infeasible_case(
        hs::Hs {
            name: "x² = −1",
            x0: vec![3.0],
            x_l: vec![-INF],
            x_u: vec![INF],
            kinds: "=",
            f_star: f64::NAN,
            x_star: None,
            local: None,
            fun: |x| (x[0], vec![x[0] * x[0] + 1.0]),
        },
        1.0 - 1e-3,
        1.0 + 1e-3,
    ));
    cases
}

/// One solve of a case: the solution, and (μ, free mode) of every iteration.
fn run(case: &Case, options: &SolverOptions) -> (Solution, Vec<(f64, bool)>) {
    let mut solver = NlpSolver::new(SolverOptions { tolerance: case.tolerance, print_level: 1, ..options.clone() }).unwrap();
    let mut trace = Vec::new();
    let s = solver.solve_with_callback(case.problem.as_ref(), None, &mut |info: &IterationInfo| {
        if !info.restoration {
            trace.push((info.mu, info.mu_free_mode));
        }
        true
    });
    if std::env::var_os("NLP_LOG").is_some() {
        s.log.iter().for_each(|l| eprintln!("   {l}"));
    }
    (s, trace)
}

/// Iterations of every case with the monotone rule and the adaptive variants; returns, per
/// variant, the failures (not at the case's answer, or, where the first variant is, at another
/// objective than the first variant's: relative 1e-6).
fn compare(variants: &[(&str, SolverOptions)]) -> (Vec<Vec<String>>, Vec<usize>) {
    // NLP_CASE=name: only that case (with NLP_LOG, its iteration logs).
    let only = std::env::var("NLP_CASE").ok();
    let cases: Vec<Case> = problem_set().into_iter().filter(|c| only.as_ref().is_none_or(|o| &c.name == o)).collect();
    let mut failures = vec![Vec::new(); variants.len()];
    let mut totals = vec![0usize; variants.len()];
    let mut header = format!("{:24}", "problem");
    for (name, _) in variants {
        header += &format!(" {name:>14}");
    }
    eprintln!("{header}   (iterations; * = not solved to its answer; f = monotone fallbacks)");
    for case in &cases {
        let mut line = format!("{:24}", case.name);
        let mut first: Option<f64> = None;
        for (k, (vname, o)) in variants.iter().enumerate() {
            let (s, _) = run(case, o);
            totals[k] += s.iterations;
            let mut ok = (case.accept)(&s);
            if ok.is_ok() && case.same_objective {
                match first {
                    None if k == 0 => first = Some(s.objective),
                    Some(f0) if (s.objective - f0).abs() > 1e-6 * f0.abs().max(1.0) => {
                        ok = Err(format!("f = {} vs {f0} of {}", s.objective, variants[0].0));
                    }
                    _ => {}
                }
            }
            let mark = if ok.is_ok() { " " } else { "*" };
            let fb = if s.mu_monotone_fallbacks > 0 { format!("f{}", s.mu_monotone_fallbacks) } else { String::new() };
            line += &format!(" {:>10}{mark}{fb:>3}", s.iterations);
            if let Err(e) = ok {
                failures[k].push(format!("{vname}: {} ({e})", case.name));
            }
        }
        eprintln!("{line}");
    }
    let mut line = format!("{:24}", "total");
    for t in &totals {
        line += &format!(" {t:>14}");
    }
    eprintln!("{line}\n{} cases", cases.len());
    (failures, totals)
}

/// The whole set with both strategies, iterations printed side by side; fails if any case
/// fails with the default (monotone) or the adaptive strategy, or if adaptive needs more
/// iterations over the set than monotone (docs/solver.md: 892 against 992 with the filter reset).
#[test]
fn the_problem_set_is_solved_with_adaptive_mu_too() {
    let variants = [
        ("monotone", SolverOptions::default()),
        ("adaptive", SolverOptions { mu_strategy: MuStrategy::Adaptive, ..Default::default() }),
    ];
    let (failures, totals) = compare(&variants);
    let all: Vec<String> = failures.into_iter().flatten().collect();
    assert!(all.is_empty(), "{} failures:\n{}", all.len(), all.join("\n"));
    assert!(totals[1] < totals[0], "adaptive {} iterations, monotone {}", totals[1], totals[0]);
}

/// Every oracle × globalisation (`cargo test --test nlp_problems adaptive_variants -- --ignored
/// --nocapture`): the measurement behind the defaults in docs/solver.md.
#[test]
#[ignore]
fn adaptive_variants() {
    let variants = [
        ("monotone", SolverOptions::default()),
        ("qf/kkt", adaptive(MuOracle::QualityFunction, MuGlobalization::KktError)),
        ("qf/filter", adaptive(MuOracle::QualityFunction, MuGlobalization::ObjConstrFilter)),
        ("probing/kkt", adaptive(MuOracle::Probing, MuGlobalization::KktError)),
        ("probing/filter", adaptive(MuOracle::Probing, MuGlobalization::ObjConstrFilter)),
        ("qf/never", adaptive(MuOracle::QualityFunction, MuGlobalization::Never)),
        ("probing/never", adaptive(MuOracle::Probing, MuGlobalization::Never)),
    ];
    for (k, f) in compare(&variants).0.iter().enumerate() {
        eprintln!("{}: {} failures {:?}", variants[k].0, f.len(), f);
    }
}

/// Stress starts of every HS problem (x₀ scaled and shifted, as `scan_for_restorations`), each
/// variant: how many end at a published optimum, how many `Solved` elsewhere or not solved,
/// total iterations (`cargo test --test nlp_problems adaptive_stress_starts -- --ignored
/// --nocapture`).
#[test]
#[ignore]
fn adaptive_stress_starts() {
    let variants = [
        ("monotone", SolverOptions::default()),
        ("qf/kkt", adaptive(MuOracle::QualityFunction, MuGlobalization::KktError)),
        ("qf/filter", adaptive(MuOracle::QualityFunction, MuGlobalization::ObjConstrFilter)),
        ("qf/never", adaptive(MuOracle::QualityFunction, MuGlobalization::Never)),
        ("probing/kkt", adaptive(MuOracle::Probing, MuGlobalization::KktError)),
        ("probing/never", adaptive(MuOracle::Probing, MuGlobalization::Never)),
    ];
    let starts = [(10.0, 0.0), (1.0, 3.0), (1.0, -3.0), (-1.0, 0.0), (3.0, 1.0)];
    for (vname, o) in &variants {
        let (mut at_optimum, mut elsewhere, mut unsolved, mut iterations, mut fallbacks) = (0, 0, Vec::new(), 0, 0);
        for hs in hs::all() {
            for (k, shift) in starts {
                let mut h = find(hs.name);
                h.x0 = h.x0.iter().map(|v| k * v + shift).collect();
                let case = hs_case(format!("{} x0×{k}+{shift}", hs.name), h, 1.0, None);
                let (s, _) = run(&case, o);
                iterations += s.iterations;
                fallbacks += s.mu_monotone_fallbacks;
                if (case.accept)(&s).is_ok() {
                    at_optimum += 1;
                } else if matches!(s.status, SolverStatus::Solved | SolverStatus::Acceptable) {
                    elsewhere += 1;
                } else {
                    unsolved.push(format!("{} {:?}/{} at x = {:.3?}, violation {:.2e}", case.name, s.status, s.iterations, s.x, s.constraint_violation));
                }
            }
        }
        eprintln!(
            "{vname:14} at a published optimum {at_optimum:3}, converged elsewhere {elsewhere:3}, not converged {:3}, iterations {iterations:5}, fallbacks {fallbacks:3}  {unsolved:?}",
            unsolved.len()
        );
    }
}

#[test]
fn adaptive_mu_solves_hs071_to_the_monotone_answer_with_either_oracle() {
    use hipspine::nlp::problems::Hs071;
    let mut solver = NlpSolver::new(SolverOptions::default()).unwrap();
    let reference = solver.solve(&Hs071);
    assert_eq!(reference.status, SolverStatus::Solved);
    assert_eq!((reference.mu_free_iterations, reference.mu_monotone_fallbacks), (0, 0));
    for oracle in [MuOracle::QualityFunction, MuOracle::Probing] {
        let mut solver = NlpSolver::new(adaptive(oracle, MuGlobalization::KktError)).unwrap();
        let s = solver.solve(&Hs071);
        eprintln!("HS071 {oracle:?}: {} iterations (monotone {})", s.iterations, reference.iterations);
        assert_eq!(s.status, SolverStatus::Solved, "{oracle:?}");
        assert!((s.objective - 17.0140173).abs() < 1e-6, "{}", s.objective);
        assert!((s.objective - reference.objective).abs() < 1e-9 * reference.objective, "{} vs {}", s.objective, reference.objective);
        for (a, b) in s.x.iter().zip(&reference.x) {
            assert!((a - b).abs() < 1e-6, "{:?} vs {:?}", s.x, reference.x);
        }
        for (a, b) in s.lambda.iter().zip(&reference.lambda) {
            assert!((a - b).abs() < 1e-5 * b.abs().max(1.0), "{:?} vs {:?}", s.lambda, reference.lambda);
        }
        // The oracle chose μ in every iteration but the first (the start's μ_init).
        assert_eq!(s.mu_free_iterations, s.iterations, "{oracle:?}");
        assert!(s.iterations <= 12, "{} iterations", s.iterations);
    }
}

#[test]
fn the_monotone_fallback_takes_over_when_the_kkt_error_stalls_and_hands_back() {
    // HS013 has no KKT point at its solution (the constraint qualification fails, multipliers
    // grow without bound along the cusp): in the free mode the KKT error stops falling, the
    // globalisation (KKT error ≤ 0.9999 × one of the last four free-mode values) fails, the
    // iteration continues with the monotone rule from μ = 0.8 × the average complementarity,
    // and the free mode resumes once the error has fallen below the references again.
    let hs = find("HS013");
    let m = hs.kinds.len();
    let case = hs_case("HS013".into(), hs, 1.0, Some((0..m).collect()));
    let (s, trace) = run(&case, &adaptive(MuOracle::QualityFunction, MuGlobalization::KktError));
    eprintln!("HS013 adaptive: {:?} after {} iterations, {} fallbacks, {} free", s.status, s.iterations, s.mu_monotone_fallbacks, s.mu_free_iterations);
    assert!(s.mu_monotone_fallbacks >= 1);
    // Free, then monotone (μ constant while the barrier problem is not solved), then free again.
    let first_free = trace.iter().position(|t| t.1).expect("a free iteration");
    let fallback = first_free + trace[first_free..].iter().position(|t| !t.1).expect("a fallback");
    let back = fallback + trace[fallback..].iter().position(|t| t.1).expect("a return to the free mode");
    assert!(back > fallback + 1, "{trace:?}");
    assert!(trace[fallback..back].windows(2).all(|w| w[1].0 <= w[0].0), "μ rose in the monotone mode: {trace:?}");
    // The hook sees every iterate but the last (the solve ends before reporting it).
    let free_seen = trace.iter().filter(|t| t.1).count();
    assert!(s.mu_free_iterations == free_seen || s.mu_free_iterations == free_seen + 1, "{} vs {free_seen}", s.mu_free_iterations);
    // The answer of the monotone rule's test: at the cusp, within the violation's cube root.
    assert!(matches!(s.status, SolverStatus::Solved | SolverStatus::Acceptable), "{:?}", s.status);
    let cusp = s.constraint_violation.cbrt();
    assert!(s.constraint_violation <= 1e-6 && (s.objective - 1.0).abs() <= 2.1 * cusp + 1e-6, "f = {}", s.objective);
    assert!(s.iterations <= 100, "{} iterations", s.iterations);
    // Without the globalisation the oracle keeps μ in every iteration.
    let (never, _) = run(&case, &adaptive(MuOracle::QualityFunction, MuGlobalization::Never));
    assert_eq!((never.mu_monotone_fallbacks, never.mu_free_iterations), (0, never.iterations));
}

#[test]
fn bad_adaptive_options_name_their_field() {
    let bad = |a: AdaptiveMuOptions| NlpSolver::new(SolverOptions { mu_strategy: MuStrategy::Adaptive, adaptive_mu: a, ..Default::default() }).err().map(|e| e.field);
    assert_eq!(bad(AdaptiveMuOptions { sigma_max: 0.5, ..Default::default() }).as_deref(), Some("adaptive_mu.sigma_max"));
    assert_eq!(bad(AdaptiveMuOptions { kkt_error_iterations: 0, ..Default::default() }).as_deref(), Some("adaptive_mu.kkt_error_iterations"));
    assert_eq!(bad(AdaptiveMuOptions { mu_max: Some(f64::NAN), ..Default::default() }).as_deref(), Some("adaptive_mu.mu_max"));
    assert_eq!(bad(AdaptiveMuOptions { kkt_error_reduction: 1.5, ..Default::default() }).as_deref(), Some("adaptive_mu.kkt_error_reduction"));
    assert!(bad(AdaptiveMuOptions::default()).is_none());
}
