//! Our interior-point solver (`hipspine::nlp`) against Ipopt + MUMPS on the same NLPs: the
//! sit-to-stand's collocation transcription (`hipspine::collocation::Transcription`, the
//! `NlpProblem` the planner solves) handed to both through the same callbacks (sizes, bounds,
//! start, f, ∇f, g, sparse Jacobian, sparse Hessian: ours Gauss–Newton, given to Ipopt as its
//! "exact" Hessian), the same cold start and the options that correspond (`ipopt_options`).
//! Both are timed in this binary, in the same run, interleaved, each from a fresh transcription
//! and a fresh solver (so the symbolic analysis is in both times). Run via
//! scripts/compare-ipopt.sh; see docs/solver.md, "Against Ipopt".
//!
//! `ipopt-compare [--scenarios normal,stiff,…] [--grids 25,50,100]
//! [--methods trapezoid,hermite-simpson,converged] [--nlp sts,defaults] [--repeats 5] [--tolerance T]
//! [--mu monotone,adaptive,adaptive-probing] [--ipopt-num|--ipopt-int|--ipopt-str KEY=VALUE]…
//! [--log DIR] [--hs] [--no-sts] [--exact-refinement]`

mod ipopt;

use hipspine::collocation::Transcription;
use hipspine::nlp::problems::Hs071;
use hipspine::nlp::{MuGlobalization, MuOracle, MuStrategy, NlpProblem, NlpSolver, SolverOptions, SolverStatus};
use hipspine::sts::{build_problem, sts_nlp_options, Scenario, StsSettings, SCENARIO_NAMES};
use ipopt::Opt;
use std::cell::Cell;
use std::time::Instant;

/// Ipopt's options for ours, where the two codes have the same option (docs/solver.md, "Options
/// against Ipopt 3.14"). Not mapped (no Ipopt counterpart): `soc_corrected_multipliers`,
/// `backtrack_to_tiny_steps`; warm-start options (both solves are cold).
/// `extra` (`--ipopt-num/int/str KEY=VALUE`) follow; a later value of the same option wins.
fn ipopt_options(o: &SolverOptions, extra: &[Opt]) -> Vec<Opt> {
    let mut v = vec![
        Opt::Str("sb".into(), "yes".into()),
        Opt::Int("print_level".into(), 0),
        Opt::Str("linear_solver".into(), "mumps".into()),
        Opt::Str("hessian_approximation".into(), "exact".into()),
        Opt::Num("tol".into(), o.tolerance),
        Opt::Num("constr_viol_tol".into(), o.constraint_tolerance),
        Opt::Num("dual_inf_tol".into(), o.dual_tolerance),
        Opt::Num("compl_inf_tol".into(), o.compl_tolerance),
        Opt::Int("max_iter".into(), o.max_iterations as i32),
        Opt::Num("acceptable_tol".into(), o.acceptable_tolerance),
        Opt::Int("acceptable_iter".into(), o.acceptable_iterations as i32),
        Opt::Num("acceptable_constr_viol_tol".into(), o.acceptable_constraint_tolerance),
        Opt::Num("acceptable_compl_inf_tol".into(), o.acceptable_compl_tolerance),
        Opt::Num("acceptable_dual_inf_tol".into(), o.acceptable_dual_tolerance),
        Opt::Num("mu_init".into(), o.mu_init),
        Opt::Num("bound_relax_factor".into(), o.bound_relax_factor),
        Opt::Int("max_soc".into(), if o.second_order_correction { o.max_soc as i32 } else { 0 }),
        Opt::Int("watchdog_shortened_iter_trigger".into(), o.watchdog_trigger as i32),
        Opt::Int("watchdog_trial_iter_max".into(), o.watchdog_trial_iterations.max(1) as i32),
        Opt::Int("max_refinement_steps".into(), o.max_refinement_steps as i32),
        Opt::Num("constr_mult_init_max".into(), if o.least_squares_multipliers { 1e3 } else { 0.0 }),
    ];
    if o.scaling_max_gradient > 0.0 {
        v.push(Opt::Str("nlp_scaling_method".into(), "gradient-based".into()));
        v.push(Opt::Num("nlp_scaling_max_gradient".into(), o.scaling_max_gradient));
    } else {
        v.push(Opt::Str("nlp_scaling_method".into(), "none".into()));
    }
    match o.mu_strategy {
        MuStrategy::Monotone => v.push(Opt::Str("mu_strategy".into(), "monotone".into())),
        MuStrategy::Adaptive => {
            let a = &o.adaptive_mu;
            v.push(Opt::Str("mu_strategy".into(), "adaptive".into()));
            v.push(Opt::Str(
                "mu_oracle".into(),
                match a.oracle {
                    MuOracle::Probing => "probing",
                    MuOracle::QualityFunction => "quality-function",
                }
                .into(),
            ));
            v.push(Opt::Str(
                "adaptive_mu_globalization".into(),
                match a.globalization {
                    MuGlobalization::KktError => "kkt-error",
                    MuGlobalization::ObjConstrFilter => "obj-constr-filter",
                    MuGlobalization::Never => "never-monotone-mode",
                }
                .into(),
            ));
            v.push(Opt::Num("mu_max_fact".into(), a.mu_max_fact));
            if let Some(m) = a.mu_max {
                v.push(Opt::Num("mu_max".into(), m));
            }
            v.push(Opt::Num("sigma_max".into(), a.sigma_max));
            v.push(Opt::Num("sigma_min".into(), a.sigma_min));
            v.push(Opt::Int("adaptive_mu_kkterror_red_iters".into(), a.kkt_error_iterations as i32));
            v.push(Opt::Num("adaptive_mu_kkterror_red_fact".into(), a.kkt_error_reduction));
            v.push(Opt::Num("adaptive_mu_monotone_init_factor".into(), a.monotone_init_factor));
            v.push(Opt::Int("quality_function_max_section_steps".into(), a.max_section_steps as i32));
        }
    }
    v.extend(extra.iter().cloned());
    v
}

/// Forwards every callback to `p` and adds up the time spent in them, so that each solver's
/// own time (total − callbacks) can be told apart from the (shared) function evaluations.
struct Timed<'a> {
    p: &'a dyn NlpProblem,
    ns: Cell<u128>,
}

impl<'a> Timed<'a> {
    fn new(p: &'a dyn NlpProblem) -> Self {
        Timed { p, ns: Cell::new(0) }
    }
    fn time<R>(&self, f: impl FnOnce() -> R) -> R {
        let t = Instant::now();
        let r = f();
        self.ns.set(self.ns.get() + t.elapsed().as_nanos());
        r
    }
    fn ms(&self) -> f64 {
        self.ns.get() as f64 * 1e-6
    }
}

impl NlpProblem for Timed<'_> {
    fn n_variables(&self) -> usize {
        self.p.n_variables()
    }
    fn n_constraints(&self) -> usize {
        self.p.n_constraints()
    }
    fn bounds(&self, a: &mut [f64], b: &mut [f64], c: &mut [f64], d: &mut [f64]) {
        self.time(|| self.p.bounds(a, b, c, d))
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.time(|| self.p.initial_point(x))
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.time(|| self.p.objective(x))
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.time(|| self.p.gradient(x, g))
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        self.time(|| self.p.constraints(x, g))
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.time(|| self.p.jacobian_structure())
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        self.time(|| self.p.jacobian_values(x, v))
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.time(|| self.p.hessian_structure())
    }
    fn hessian_values(&self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        self.time(|| self.p.hessian_values(x, s, l, v))
    }
}

/// The objective scaled by a constant (HS071 × 10⁴ of tests/nlp_problems).
struct ScaledObjective<P: NlpProblem>(P, f64);

impl<P: NlpProblem> NlpProblem for ScaledObjective<P> {
    fn n_variables(&self) -> usize {
        self.0.n_variables()
    }
    fn n_constraints(&self) -> usize {
        self.0.n_constraints()
    }
    fn bounds(&self, a: &mut [f64], b: &mut [f64], c: &mut [f64], d: &mut [f64]) {
        self.0.bounds(a, b, c, d)
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.0.initial_point(x)
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.1 * self.0.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.0.gradient(x, g);
        g.iter_mut().for_each(|v| *v *= self.1);
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        self.0.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        self.0.jacobian_values(x, v)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.0.hessian_structure()
    }
    fn hessian_values(&self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        self.0.hessian_values(x, s * self.1, l, v)
    }
}

/// Hock & Schittkowski (1981) problem 13, degenerate (no KKT point at the optimum):
/// min (x₁ − 2)² + x₂² s.t. (1 − x₁)³ − x₂ ≥ 0, x ≥ 0, from (−2, −2); f* = 1 at (1, 0).
struct Hs013;

impl NlpProblem for Hs013 {
    fn n_variables(&self) -> usize {
        2
    }
    fn n_constraints(&self) -> usize {
        1
    }
    fn bounds(&self, xl: &mut [f64], xu: &mut [f64], gl: &mut [f64], gu: &mut [f64]) {
        xl.fill(0.0);
        xu.fill(f64::INFINITY);
        gl[0] = 0.0;
        gu[0] = f64::INFINITY;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[-2.0, -2.0]);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (x[0] - 2.0).powi(2) + x[1] * x[1]
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        g[0] = 2.0 * (x[0] - 2.0);
        g[1] = 2.0 * x[1];
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        g[0] = (1.0 - x[0]).powi(3) - x[1];
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (0, 1)]
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        v[0] = -3.0 * (1.0 - x[0]).powi(2);
        v[1] = -1.0;
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (1, 1)]
    }
    fn hessian_values(&self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        v[0] = 2.0 * s + l[0] * 6.0 * (1.0 - x[0]);
        v[1] = 2.0 * s;
    }
}

/// ‖violation‖∞ of bounds and rows at `x`, the same measure for both solvers' answers.
fn violation(p: &dyn NlpProblem, x: &[f64]) -> f64 {
    let (n, m) = (p.n_variables(), p.n_constraints());
    let (mut xl, mut xu, mut gl, mut gu) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    p.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    let mut g = vec![0.0; m];
    p.constraints(x, &mut g);
    let out = |v: f64, l: f64, u: f64| (l - v).max(v - u).max(0.0);
    let a = (0..n).map(|i| out(x[i], xl[i], xu[i])).fold(0.0, f64::max);
    let b = (0..m).map(|i| out(g[i], gl[i], gu[i])).fold(0.0, f64::max);
    a.max(b)
}

#[derive(Clone, Debug)]
struct Run {
    ms: f64,
    eval_ms: f64,
    status: String,
    converged: bool,
    iterations: usize,
    restoration: usize,
    objective: f64,
    violation: f64,
}

fn ours(p: &dyn NlpProblem, o: &SolverOptions) -> Run {
    let t = Timed::new(p);
    let start = Instant::now();
    let mut s = NlpSolver::new(o.clone()).expect("valid options");
    let sol = s.solve(&t);
    let ms = start.elapsed().as_secs_f64() * 1e3;
    Run {
        ms,
        eval_ms: t.ms(),
        status: format!("{:?}", sol.status),
        converged: matches!(sol.status, SolverStatus::Solved | SolverStatus::Acceptable),
        iterations: sol.iterations,
        restoration: sol.restoration_iterations,
        objective: sol.objective,
        violation: violation(p, &sol.x),
    }
}

fn theirs(p: &dyn NlpProblem, o: &[Opt]) -> Run {
    let t = Timed::new(p);
    let start = Instant::now();
    let r = ipopt::solve(&t, o).unwrap_or_else(|e| panic!("Ipopt: {e}"));
    let ms = start.elapsed().as_secs_f64() * 1e3;
    Run {
        ms,
        eval_ms: t.ms(),
        status: ipopt::status_name(r.status).to_string(),
        converged: ipopt::converged(r.status),
        iterations: r.iterations,
        restoration: r.restoration_iterations,
        objective: r.objective,
        violation: violation(p, &r.x),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

struct Row {
    problem: String,
    /// A sit-to-stand NLP (counted in the summary), not a test problem.
    sts: bool,
    /// Its segments and method (the summary's groups).
    group: String,
    options: String,
    size: String,
    ours: Run,
    theirs: Run,
    ours_ms: f64,
    theirs_ms: f64,
    ours_eval_ms: f64,
    theirs_eval_ms: f64,
}

/// `repeats` cold solves by each, interleaved (ours, Ipopt, ours, …), each on a fresh problem
/// from `make`; the first repeat's outcome (all repeats are deterministic, checked) and the
/// median times.
fn compare(
    label: &str,
    options_label: String,
    make: &mut dyn FnMut(&mut dyn FnMut(&dyn NlpProblem)),
    o: &SolverOptions,
    extra: &[Opt],
    repeats: usize,
    log: Option<&str>,
) -> Row {
    let io = ipopt_options(o, extra);
    let mut a: Vec<Run> = Vec::new();
    let mut b: Vec<Run> = Vec::new();
    let mut size = String::new();
    for k in 0..repeats {
        make(&mut |p| {
            size = format!("{}/{}", p.n_variables(), p.n_constraints());
            a.push(ours(p, o));
        });
        make(&mut |p| b.push(theirs(p, &io)));
        // A failed solve's time says little: one run of it is enough.
        if k == 0 && !(a[0].converged && b[0].converged) {
            break;
        }
    }
    // `--log DIR`: one more, untimed solve by each with its iteration log: ours (print_level 1)
    // to DIR/<label>-<options>-ours.log, Ipopt's (file_print_level 5) to …-ipopt.log.
    if let Some(dir) = log {
        let stem = format!("{dir}/{}-{}", label.replace([':', '@', ' ', ','], "_"), options_label.replace([' ', ','], "_"));
        make(&mut |p| {
            let mut s = NlpSolver::new(SolverOptions { print_level: 1, ..o.clone() }).expect("valid options");
            let sol = s.solve(p);
            std::fs::write(format!("{stem}-ours.log"), sol.log.join("\n"))
                .unwrap_or_else(|e| fail(&format!("`--log`: cannot write in `{dir}`: {e}")));
        });
        // The extra options last, so that they may change file_print_level too.
        let mut with_file = ipopt_options(o, &[]);
        with_file.push(Opt::Str("output_file".into(), format!("{stem}-ipopt.log")));
        with_file.push(Opt::Int("file_print_level".into(), 5));
        with_file.extend(extra.iter().cloned());
        make(&mut |p| {
            let _ = ipopt::solve(p, &with_file);
        });
    }
    for (runs, who) in [(&a, "ours"), (&b, "Ipopt")] {
        if runs.iter().any(|r| r.iterations != runs[0].iterations || r.objective.to_bits() != runs[0].objective.to_bits()) {
            eprintln!("  note: {who} not deterministic over repeats on {label}");
        }
    }
    let row = Row {
        problem: label.to_string(),
        sts: false,
        group: String::new(),
        options: options_label,
        size,
        ours_ms: median(a.iter().map(|r| r.ms).collect()),
        theirs_ms: median(b.iter().map(|r| r.ms).collect()),
        ours_eval_ms: median(a.iter().map(|r| r.eval_ms).collect()),
        theirs_eval_ms: median(b.iter().map(|r| r.eval_ms).collect()),
        ours: a[0].clone(),
        theirs: b[0].clone(),
    };
    eprintln!(
        "  {:28} {:8} ours {:>12} {:4} it {:9.1} ms | Ipopt {:>12} {:4} it {:9.1} ms | ratio {:5.2}",
        row.problem,
        row.options,
        short(&row.ours.status),
        row.ours.iterations,
        row.ours_ms,
        short(&row.theirs.status),
        row.theirs.iterations,
        row.theirs_ms,
        row.theirs_ms / row.ours_ms
    );
    row
}

fn short(s: &str) -> String {
    match s {
        "Solve_Succeeded" => "Solved".into(),
        "Solved_To_Acceptable_Level" => "Acceptable".into(),
        "Maximum_Iterations_Exceeded" => "MaxIter".into(),
        "MaxIterations" => "MaxIter".into(),
        o => o.chars().take(18).collect(),
    }
}

fn list(args: &[String], name: &str) -> Option<Vec<String>> {
    let i = args.iter().position(|a| a == name)?;
    let v = args.get(i + 1).unwrap_or_else(|| fail(&format!("`{name}` needs a value")));
    Some(v.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect())
}

fn fail(msg: &str) -> ! {
    eprintln!("ipopt-compare: {msg}");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let known = ["--scenarios", "--grids", "--methods", "--nlp", "--repeats", "--tolerance", "--log", "--mu"];
    // Ipopt options added after the mapped ones (experiments, e.g. `--ipopt-num
    // soft_resto_pderror_reduction_factor=0`); they are printed with the results.
    let mut extra: Vec<Opt> = Vec::new();
    let mut k = 0;
    while k < args.len() {
        if known.contains(&args[k].as_str()) {
            k += 2;
        } else if ["--ipopt-num", "--ipopt-int", "--ipopt-str"].contains(&args[k].as_str()) {
            let kv = args.get(k + 1).unwrap_or_else(|| fail(&format!("`{}` needs KEY=VALUE", args[k])));
            let (key, value) = kv.split_once('=').unwrap_or_else(|| fail(&format!("`{}`: `{kv}` is not KEY=VALUE", args[k])));
            let bad = format!("`{}`: `{value}` is not a value of that kind", args[k]);
            extra.push(match args[k].as_str() {
                "--ipopt-num" => Opt::Num(key.into(), value.parse().unwrap_or_else(|_| fail(&bad))),
                "--ipopt-int" => Opt::Int(key.into(), value.parse().unwrap_or_else(|_| fail(&bad))),
                _ => Opt::Str(key.into(), value.into()),
            });
            k += 2;
        } else if args[k] == "--hs" || args[k] == "--no-sts" || args[k] == "--exact-refinement" {
            k += 1;
        } else {
            fail(&format!("unknown argument `{}` (expected {} --ipopt-num/--ipopt-int/--ipopt-str KEY=VALUE --hs --no-sts --exact-refinement)", args[k], known.join(" ")));
        }
    }
    let scenarios = list(&args, "--scenarios").unwrap_or_else(|| SCENARIO_NAMES.iter().map(|s| s.to_string()).collect());
    for s in &scenarios {
        if !SCENARIO_NAMES.contains(&s.as_str()) {
            fail(&format!("`--scenarios`: `{s}` is not a Table 10 scenario ({})", SCENARIO_NAMES.join(", ")));
        }
    }
    let grids: Vec<usize> = list(&args, "--grids")
        .unwrap_or_else(|| vec!["25".into(), "50".into(), "100".into()])
        .iter()
        .map(|s| {
            s.parse().ok().filter(|n| (8..=200).contains(n)).unwrap_or_else(|| fail(&format!("`--grids`: `{s}` is not 8–200 segments")))
        })
        .collect();
    let methods = list(&args, "--methods").unwrap_or_else(|| vec!["trapezoid".into()]);
    for m in &methods {
        if m != "trapezoid" && m != "hermite-simpson" && m != "converged" {
            fail(&format!("`--methods`: `{m}`: expected trapezoid, hermite-simpson or converged (the planner's default transcription)"));
        }
    }
    let nlps = list(&args, "--nlp").unwrap_or_else(|| vec!["sts".into(), "defaults".into()]);
    for o in &nlps {
        if o != "sts" && o != "defaults" {
            fail(&format!("`--nlp`: `{o}`: expected sts (sts::sts_nlp_options) or defaults (SolverOptions::default())"));
        }
    }
    // The barrier update for both (ours `mu_strategy`/`adaptive_mu.oracle`, Ipopt's
    // `mu_strategy`/`mu_oracle`), on top of each option set.
    let exact_refinement = args.iter().any(|a| a == "--exact-refinement");
    let mus: Vec<String> = list(&args, "--mu").unwrap_or_else(|| vec!["monotone".into()]);
    for m in &mus {
        if !["monotone", "adaptive", "adaptive-probing"].contains(&m.as_str()) {
            fail(&format!("`--mu`: `{m}`: expected monotone, adaptive (quality function) or adaptive-probing"));
        }
    }
    let repeats: usize = list(&args, "--repeats")
        .map(|v| v[0].parse().ok().filter(|r| (1..=100).contains(r)).unwrap_or_else(|| fail("`--repeats`: 1–100")))
        .unwrap_or(5);
    // Both solvers' `tol` (default: the sit-to-stand's 5e-5, as `SitToStand::solve_direct`).
    let tolerance: Option<f64> = list(&args, "--tolerance").map(|v| {
        v[0].parse().ok().filter(|t: &f64| *t > 0.0 && *t < 1.0).unwrap_or_else(|| fail("`--tolerance`: a number in (0, 1)"))
    });
    let log_dir: Option<String> = list(&args, "--log").map(|v| v.join(","));
    if let Some(d) = &log_dir {
        std::fs::create_dir_all(d).unwrap_or_else(|e| fail(&format!("`--log`: cannot create `{d}`: {e}")));
    }
    let hs = args.iter().any(|a| a == "--hs");
    let sts_rows = !args.iter().any(|a| a == "--no-sts");
    if std::env::var("OPENBLAS_NUM_THREADS").ok().as_deref() != Some("1") {
        eprintln!("ipopt-compare: warning: OPENBLAS_NUM_THREADS is not 1; Ipopt's BLAS may use threads, ours uses none");
    }

    let (a, b, c) = ipopt::version();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("Ipopt {a}.{b}.{c} (linear solver MUMPS) against hipspine::nlp; {repeats} interleaved cold solves each, median wall time.");
    if !extra.is_empty() {
        println!("Ipopt options added to the mapped ones: {extra:?}");
    }
    println!("Load average at start: {}", load.split_whitespace().take(3).collect::<Vec<_>>().join(" "));

    let mut rows = Vec::new();
    if sts_rows {
        for method in &methods {
            let hermite = method == "hermite-simpson";
            // `converged`: the planner's default (sts::Transcription::Converged: Hermite–Simpson,
            // junctions, the gn-constraints Hessian, tolerance 1e-6, exact refinement), its NLP
            // and options exactly as `SitToStand::solve` builds them for the cold run
            let transcription = if method == "converged" { hipspine::sts::Transcription::Converged } else { hipspine::sts::Transcription::Paper };
            for name in &scenarios {
                for &n in &grids {
                    let sc = Scenario { segments: n, ..Scenario::named(name).unwrap_or_else(|e| fail(&e.to_string())) };
                    let settings = StsSettings { hermite_simpson: hermite, transcription, ..StsSettings::default() };
                    let problem = build_problem(&sc, &settings).unwrap_or_else(|e| fail(&e.to_string()));
                    problem.validate().unwrap_or_else(|e| fail(&e.to_string()));
                    let prefix = match method.as_str() {
                        "hermite-simpson" => "HS:",
                        "converged" => "C:",
                        _ => "",
                    };
                    let label = format!("{prefix}{name}@{n}");
                    for (nlp, mu) in nlps.iter().flat_map(|n| mus.iter().map(move |m| (n, m))) {
                        // As `SitToStand::solve_direct`: the options, with the settings' tolerance
                        // and iteration limit (5e-5, 500).
                        let base = if nlp == "sts" { sts_nlp_options(&settings) } else { SolverOptions::default() };
                        let base_exact_refinement = base.exact_refinement;
                        let mut o = SolverOptions {
                            tolerance: tolerance.unwrap_or(settings.nlp_tolerance()),
                            max_iterations: settings.max_iterations,
                            ..base
                        };
                        // `--exact-refinement`: ours with SolverOptions::exact_refinement (Ipopt
                        // is unchanged: it factorises without δ_c and refines to 1e-10 anyway).
                        o.exact_refinement = exact_refinement || base_exact_refinement;
                        if mu != "monotone" {
                            o.mu_strategy = MuStrategy::Adaptive;
                            o.adaptive_mu.oracle =
                                if mu == "adaptive-probing" { MuOracle::Probing } else { MuOracle::QualityFunction };
                        }
                        let mut make = |f: &mut dyn FnMut(&dyn NlpProblem)| f(&Transcription::new(&problem));
                        let mut tag = nlp.clone();
                        if mu != "monotone" {
                            tag = format!("{tag}, {mu}");
                        }
                        if let Some(t) = tolerance {
                            tag = format!("{tag}, tol {t:e}");
                        }
                        let mut row = compare(&label, tag, &mut make, &o, &extra, repeats, log_dir.as_deref());
                        row.sts = true;
                        row.group = format!("{method} @{n}");
                        rows.push(row);
                    }
                }
            }
        }
    }
    if hs {
        let o = SolverOptions { tolerance: tolerance.unwrap_or(1e-8), ..SolverOptions::default() };
        rows.push(compare("HS071", "defaults".into(), &mut |f| f(&Hs071), &o, &extra, repeats.max(21), log_dir.as_deref()));
        rows.push(compare("HS071 f×1e4", "defaults".into(), &mut |f| f(&ScaledObjective(Hs071, 1e4)), &o, &extra, repeats.max(21), log_dir.as_deref()));
        rows.push(compare("HS013", "defaults".into(), &mut |f| f(&Hs013), &o, &extra, repeats.max(21), log_dir.as_deref()));
    }

    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("Load average at end:   {}", load.split_whitespace().take(3).collect::<Vec<_>>().join(" "));
    println!();
    println!("| problem | options | n/m | ours: status, it | ours ms (eval) | Ipopt: status, it | Ipopt ms (eval) | Ipopt/ours time | J ours | J Ipopt | ΔJ/J | viol ours / Ipopt |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let rel = (r.ours.objective - r.theirs.objective).abs() / r.ours.objective.abs().max(1e-300);
        let resto = |run: &Run| if run.restoration > 0 { format!(" (R {})", run.restoration) } else { String::new() };
        println!(
            "| {} | {} | {} | {}, {}{} | {:.1} ({:.1}) | {}, {}{} | {:.1} ({:.1}) | {:.2} | {:.8e} | {:.8e} | {:.1e} | {:.0e} / {:.0e} |",
            r.problem,
            r.options,
            r.size,
            short(&r.ours.status),
            r.ours.iterations,
            resto(&r.ours),
            r.ours_ms,
            r.ours_eval_ms,
            short(&r.theirs.status),
            r.theirs.iterations,
            resto(&r.theirs),
            r.theirs_ms,
            r.theirs_eval_ms,
            r.theirs_ms / r.ours_ms,
            r.ours.objective,
            r.theirs.objective,
            rel,
            r.ours.violation,
            r.theirs.violation,
        );
    }
    println!();
    // Summary over the sit-to-stand rows where both converged.
    let mut tags: Vec<String> = rows.iter().map(|r| r.options.clone()).collect();
    tags.sort();
    tags.dedup();
    let mut groups: Vec<String> = rows.iter().filter(|r| r.sts).map(|r| r.group.clone()).collect();
    groups.sort_by_key(|g| (g.split('@').next().unwrap_or("").to_string(), g.rsplit('@').next().and_then(|n| n.parse::<usize>().ok())));
    groups.dedup();
    let selections: Vec<(String, Option<String>)> = tags
        .iter()
        .flat_map(|t| std::iter::once((t.clone(), None)).chain(groups.iter().map(move |g| (t.clone(), Some(g.clone())))))
        .collect();
    for (tag, group) in selections.iter() {
        let tag = &tag;
        let in_sel = |r: &&Row| &&r.options == tag && r.sts && group.as_ref().is_none_or(|g| &r.group == g);
        let both: Vec<&Row> = rows.iter().filter(in_sel).filter(|r| r.ours.converged && r.theirs.converged).collect();
        let all = rows.iter().filter(in_sel).count();
        let tag = match group {
            None => format!("{tag}, all"),
            Some(g) => format!("{tag}, {g}"),
        };
        if both.is_empty() {
            continue;
        }
        let ratios: Vec<f64> = both.iter().map(|r| r.theirs_ms / r.ours_ms).collect();
        let per_it: Vec<f64> = both
            .iter()
            .map(|r| (r.theirs_ms / r.theirs.iterations.max(1) as f64) / (r.ours_ms / r.ours.iterations.max(1) as f64))
            .collect();
        // Each solver's own time per iteration (total − callbacks), the linear algebra and
        // the algorithm without the (shared) function evaluations.
        let own_per_it: Vec<f64> = both
            .iter()
            .map(|r| {
                ((r.theirs_ms - r.theirs_eval_ms) / r.theirs.iterations.max(1) as f64)
                    / ((r.ours_ms - r.ours_eval_ms) / r.ours.iterations.max(1) as f64)
            })
            .collect();
        let same = both.iter().filter(|r| (r.ours.objective - r.theirs.objective).abs() <= 1e-6 * r.ours.objective.abs()).count();
        let geo = (ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64).exp();
        println!(
            "options {tag}: both converged in {}/{all} sit-to-stand cases; Ipopt/ours time: median {:.2}, geometric mean {:.2}, min {:.2}, max {:.2}; per iteration: median {:.2} (without the callbacks: {:.2}); same objective (≤1e-6 rel.) in {same}/{}",
            both.len(),
            median(ratios.clone()),
            geo,
            ratios.iter().cloned().fold(f64::INFINITY, f64::min),
            ratios.iter().cloned().fold(0.0, f64::max),
            median(per_it),
            median(own_per_it),
            both.len()
        );
        let only_ours = rows.iter().filter(in_sel).filter(|r| r.ours.converged && !r.theirs.converged).count();
        let only_theirs = rows.iter().filter(in_sel).filter(|r| !r.ours.converged && r.theirs.converged).count();
        println!("options {tag}: converged only ours {only_ours}, only Ipopt {only_theirs}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bindings hand a problem to Ipopt correctly: HS071 (dense Jacobian, lower-triangle
    /// Hessian, one equality, one inequality) reaches the published optimum, through the
    /// timing wrapper, with the options of both option sets (Ipopt refuses unknown ones).
    #[test]
    fn ipopt_solves_hs071_through_our_callbacks_with_both_option_sets() {
        for o in [SolverOptions::default(), sts_nlp_options(&StsSettings::default())] {
            let r = theirs(&Hs071, &ipopt_options(&o, &[]));
            assert!(r.converged, "{}", r.status);
            assert!((r.objective - 17.0140173).abs() < 1e-6 * 17.0, "{}", r.objective);
            assert!(r.eval_ms > 0.0);
        }
        let x = ipopt::solve(&Hs071, &ipopt_options(&SolverOptions::default(), &[])).unwrap().x;
        for (a, b) in x.iter().zip([1.0, 4.7429994, 3.8211503, 1.3794082]) {
            assert!((a - b).abs() < 1e-6, "{x:?}");
        }
    }

    /// Scaling the objective scales the Hessian's objective part too (HS071 × 10⁴ has the
    /// same minimiser), and HS013's derivatives are right (its minimiser (1, 0)).
    #[test]
    fn the_extra_test_problems_have_their_published_answers() {
        let o = ipopt_options(&SolverOptions::default(), &[]);
        let r = ipopt::solve(&ScaledObjective(Hs071, 1e4), &o).unwrap();
        assert!(ipopt::converged(r.status));
        assert!((r.objective - 17.0140173e4).abs() < 1e-6 * 17.0e4, "{}", r.objective);
        let r = ipopt::solve(&Hs013, &o).unwrap();
        assert!(ipopt::converged(r.status));
        assert!((r.x[0] - 1.0).abs() < 1e-2 && r.x[1].abs() < 1e-2, "{:?}", r.x);
    }

    /// The adaptive-μ options map onto options Ipopt accepts, and it solves HS071 with them.
    #[test]
    fn the_adaptive_mu_options_are_accepted_by_ipopt() {
        for oracle in [MuOracle::QualityFunction, MuOracle::Probing] {
            let mut o = SolverOptions { mu_strategy: MuStrategy::Adaptive, ..SolverOptions::default() };
            o.adaptive_mu.oracle = oracle;
            let r = ipopt::solve(&Hs071, &ipopt_options(&o, &[])).unwrap();
            assert!(ipopt::converged(r.status));
            assert!((r.objective - 17.0140173).abs() < 1e-6 * 17.0, "{}", r.objective);
        }
    }

    /// A refused option is an error naming it, not a silent default.
    #[test]
    fn a_refused_option_is_reported() {
        let e = ipopt::solve(&Hs071, &[Opt::Num("no_such_option".into(), 1.0)]).unwrap_err();
        assert!(e.contains("no_such_option"), "{e}");
    }

    #[test]
    fn the_violation_measure_counts_bounds_and_rows() {
        assert_eq!(violation(&Hs071, &[1.0, 4.7429994, 3.8211503, 1.3794082]) < 1e-5, true);
        // x₁ = 0.5 is 0.5 below its bound; Σx² = 0.25 + 75 ≠ 40.
        assert!((violation(&Hs071, &[0.5, 5.0, 5.0, 5.0]) - 35.25).abs() < 1e-12);
    }
}
