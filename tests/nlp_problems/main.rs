//! The interior-point solver on a set of published problems with known optima (`hs.rs`:
//! Hock–Schittkowski), plus scalable problems with closed-form answers (thousands of variables),
//! rank-deficient constraints, an infeasible problem, a badly scaled HS071 and a restoration
//! that succeeds. Derivatives come from second-order forward AD (`ad.rs`), itself checked
//! against central differences.

mod ad;
mod adaptive;
mod hs;

use ad::{Ad, NV};
use hipspine::nlp::{IterationInfo, NlpProblem, NlpSolver, Solution, SolverOptions, SolverStatus};
use hs::Hs;

const INF: f64 = f64::INFINITY;

/// A dense problem from AD: `fun` gives the objective and the constraint values; `scale`
/// multiplies the objective (for the badly scaled variants); `dup` repeats constraint rows
/// (rank-deficient but consistent Jacobians).
struct Dense<'a> {
    hs: &'a Hs,
    scale: f64,
    dup: Vec<usize>,
}

impl<'a> Dense<'a> {
    fn new(hs: &'a Hs) -> Dense<'a> {
        let m = hs.kinds.len();
        Dense { hs, scale: 1.0, dup: (0..m).collect() }
    }
    fn eval(&self, x: &[f64]) -> (Ad, Vec<Ad>) {
        assert!(x.len() <= NV);
        let v: Vec<Ad> = x.iter().enumerate().map(|(i, &xi)| Ad::var(xi, i)).collect();
        let (f, g) = (self.hs.fun)(&v);
        (f * self.scale, self.dup.iter().map(|&i| g[i]).collect())
    }
    fn n(&self) -> usize {
        self.hs.x0.len()
    }
}

impl NlpProblem for Dense<'_> {
    fn n_variables(&self) -> usize {
        self.n()
    }
    fn n_constraints(&self) -> usize {
        self.dup.len()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.hs.x_l);
        x_u.copy_from_slice(&self.hs.x_u);
        let kinds: Vec<char> = self.hs.kinds.chars().collect();
        for (r, &i) in self.dup.iter().enumerate() {
            g_l[r] = 0.0;
            g_u[r] = if kinds[i] == '=' { 0.0 } else { INF };
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.hs.x0);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.eval(x).0.v
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        let f = self.eval(x).0;
        grad.copy_from_slice(&f.g[..self.n()]);
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        for (o, c) in g.iter_mut().zip(self.eval(x).1) {
            *o = c.v;
        }
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.n();
        (0..self.dup.len()).flat_map(|i| (0..n).map(move |j| (i, j))).collect()
    }
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) {
        let n = self.n();
        for (i, c) in self.eval(x).1.iter().enumerate() {
            vals[i * n..(i + 1) * n].copy_from_slice(&c.g[..n]);
        }
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.n()).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) {
        let (f, g) = self.eval(x);
        let mut k = 0;
        for i in 0..self.n() {
            for j in 0..=i {
                vals[k] = obj_factor * f.h[i][j] + g.iter().zip(lambda).map(|(c, l)| l * c.h[i][j]).sum::<f64>();
                k += 1;
            }
        }
    }
}

fn solve_with(p: &dyn NlpProblem, options: SolverOptions) -> (Solution, usize) {
    let mut solver = NlpSolver::new(SolverOptions { print_level: 1, ..options }).unwrap();
    let mut resto = 0;
    let s = solver.solve_with_callback(p, None, &mut |info: &IterationInfo| {
        resto += info.restoration as usize;
        true
    });
    if std::env::var_os("NLP_LOG").is_some() {
        s.log.iter().for_each(|l| eprintln!("{l}"));
    }
    (s, resto)
}

/// Checks f (relative 1e-6 of max(1, |f*|)) and, where published and unique, x* (1e-5);
/// or the same against the problem's other documented local minimum.
fn check(hs: &Hs, s: &Solution, scale: f64) -> Result<(), String> {
    if s.status != SolverStatus::Solved {
        return Err(format!("{}: status {:?} after {} iterations", hs.name, s.status, s.iterations));
    }
    let f = s.objective / scale;
    let matches = |f_star: f64, x_star: Option<&Vec<f64>>| -> Result<(), String> {
        let rel = (f - f_star).abs() / f_star.abs().max(1.0);
        if rel > 1e-6 {
            return Err(format!("{}: f = {f} vs f* = {f_star} (rel {rel:.1e})", hs.name));
        }
        if let Some(xs) = x_star {
            for (a, b) in s.x.iter().zip(xs) {
                if (a - b).abs() > 1e-5 * b.abs().max(1.0) {
                    return Err(format!("{}: x = {:?} vs x* = {xs:?}", hs.name, s.x));
                }
            }
        }
        Ok(())
    };
    match (matches(hs.f_star, hs.x_star.as_ref()), &hs.local) {
        (Ok(()), _) => Ok(()),
        (Err(e), Some((fl, xl))) => matches(*fl, Some(xl)).map_err(|_| e),
        (Err(e), None) => Err(e),
    }
}

#[test]
fn ad_derivatives_match_central_differences() {
    // HS100 and HS080 exercise powers, products, exp; HS056 sin; HS007 ln.
    for hs in hs::all().iter().filter(|h| ["HS100", "HS080", "HS056", "HS007", "HS024"].contains(&h.name)) {
        let d = Dense::new(hs);
        let n = d.n();
        let x: Vec<f64> = hs.x0.iter().enumerate().map(|(i, v)| v + 0.1 * (i as f64 + 1.0).sin()).collect();
        let (f, g) = d.eval(&x);
        let h = 1e-5;
        for j in 0..n {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += h;
            xm[j] -= h;
            let (fp, gp) = d.eval(&xp);
            let (fm, gm) = d.eval(&xm);
            let fd = (fp.v - fm.v) / (2.0 * h);
            assert!((fd - f.g[j]).abs() < 1e-6 * (1.0 + fd.abs()), "{} df/dx{j}: {fd} vs {}", hs.name, f.g[j]);
            for i in 0..n {
                let fd2 = (fp.g[i] - fm.g[i]) / (2.0 * h);
                assert!((fd2 - f.h[i][j]).abs() < 1e-5 * (1.0 + fd2.abs()), "{} d2f/dx{i}dx{j}", hs.name);
            }
            for (r, c) in g.iter().enumerate() {
                let fd = (gp[r].v - gm[r].v) / (2.0 * h);
                assert!((fd - c.g[j]).abs() < 1e-6 * (1.0 + fd.abs()), "{} dg{r}/dx{j}", hs.name);
                for i in 0..n {
                    let fd2 = (gp[r].g[i] - gm[r].g[i]) / (2.0 * h);
                    assert!((fd2 - c.h[i][j]).abs() < 1e-5 * (1.0 + fd2.abs()), "{} d2g{r}/dx{i}dx{j}", hs.name);
                }
            }
        }
    }
}

#[test]
fn every_hock_schittkowski_problem_reaches_its_published_optimum() {
    let all = hs::all();
    assert!(all.len() >= 60, "{} problems", all.len());
    let mut failures = Vec::new();
    let mut total = 0;
    // HS013 has no KKT point at x* and ends "acceptable" on the cusp: its own test below.
    for hs in all.iter().filter(|h| h.name != "HS013") {
        let (s, _) = solve_with(&Dense::new(hs), SolverOptions::default());
        total += s.iterations;
        eprintln!("{:6} {:>4} iterations  f = {:+.10e}  {:?}", hs.name, s.iterations, s.objective, s.status);
        if let Err(e) = check(hs, &s, 1.0) {
            for l in &s.log {
                eprintln!("   {l}");
            }
            failures.push(e);
        }
    }
    eprintln!("total iterations: {total}");
    assert!(failures.is_empty(), "{} of {} failed:\n{}", failures.len(), all.len(), failures.join("\n"));
}

fn find(name: &str) -> Hs {
    hs::all().into_iter().find(|h| h.name == name).unwrap()
}

#[test]
fn degenerate_hs013_is_solved_in_a_reasonable_iteration_count() {
    // The constraint qualification fails at x* = (1, 0): no multipliers exist there, and the
    // iterates approach x* along the cusp x₂ ≤ (1 − x₁)³, where a violation v of the constraint
    // allows x₁ = 1 + v^⅓ (f = 1 − 2v^⅓ + …). Ipopt 3.14 (MUMPS) takes 55 iterations (issue #17).
    let hs = find("HS013");
    let (s, _) = solve_with(&Dense::new(&hs), SolverOptions::default());
    eprintln!("HS013: {} iterations, {:?}, f = {}, violation {:e}", s.iterations, s.status, s.objective, s.constraint_violation);
    assert!(matches!(s.status, SolverStatus::Solved | SolverStatus::Acceptable), "{:?}", s.status);
    assert!(s.constraint_violation <= 1e-6);
    let cusp = s.constraint_violation.cbrt();
    assert!((s.x[0] - 1.0).abs() <= 1.01 * cusp + 1e-6 && s.x[1].abs() < 1e-6, "x = {:?}", s.x);
    assert!((s.objective - 1.0).abs() <= 2.1 * cusp + 1e-6, "f = {}", s.objective);
    assert!(s.iterations <= 100, "{} iterations", s.iterations);
}

#[test]
fn badly_scaled_hs071_is_solved_in_few_iterations() {
    // Objective ×10⁴: gradient-based scaling (Ipopt's nlp_scaling_max_gradient = 100) brings
    // it back; Ipopt needs 15 iterations (issue #17's measurement).
    let hs = find("HS071");
    for scale in [1e4, 1e6] {
        let d = Dense { scale, ..Dense::new(&hs) };
        let (s, _) = solve_with(&d, SolverOptions::default());
        eprintln!("HS071 ×{scale:e}: {} iterations", s.iterations);
        check(&hs, &s, scale).unwrap();
        assert!(s.iterations <= 30, "{} iterations", s.iterations);
    }
}

#[test]
fn rank_deficient_constraints_are_solved() {
    // Each constraint row repeated (HS028 and HS048 linear, HS006 and HS039 nonlinear): the
    // Jacobian loses rank, the problem and its solution do not change.
    for name in ["HS028", "HS048", "HS006", "HS039", "HS071"] {
        let hs = find(name);
        let m = hs.kinds.len();
        let d = Dense { dup: (0..m).chain(0..m).collect(), ..Dense::new(&hs) };
        let (s, _) = solve_with(&d, SolverOptions::default());
        eprintln!("{name} with repeated rows: {} iterations {:?}", s.iterations, s.status);
        check(&hs, &s, 1.0).unwrap();
    }
}

/// Projection of N points (a_i, b_i) (outside the unit disc) onto the convex set
/// {x² + y² ≤ 1, x ≤ ½}: min Σ (x_i − a_i)² + (y_i − b_i)² s.t. x_i² + y_i² ≤ 1, x_i ≤ ½.
/// Answer: the nearest of the feasible candidates on the boundary pieces (the radial projection
/// onto the arc, the projection onto the chord x = ½, the corners (½, ±√¾)), unique because the
/// set is convex.
struct Circles {
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Circles {
    fn new(count: usize) -> Circles {
        let t: Vec<f64> = (0..count).map(|i| 0.3 + 6.0 * i as f64 / count as f64).collect();
        Circles {
            a: t.iter().enumerate().map(|(i, t)| (1.6 + 0.5 * (i as f64).sin()) * t.cos()).collect(),
            b: t.iter().enumerate().map(|(i, t)| (1.6 + 0.5 * (i as f64).sin()) * t.sin()).collect(),
        }
    }
    fn answer(&self, i: usize) -> (f64, f64) {
        let (a, b) = (self.a[i], self.b[i]);
        let r = (a * a + b * b).sqrt();
        let c = 0.75f64.sqrt();
        let candidates = [(a / r, b / r), (0.5, b), (0.5, c), (0.5, -c)];
        let feasible = |&(x, y): &(f64, f64)| x <= 0.5 + 1e-12 && x * x + y * y <= 1.0 + 1e-12;
        let dist = |&(x, y): &(f64, f64)| (x - a).powi(2) + (y - b).powi(2);
        *candidates.iter().filter(|p| feasible(p)).min_by(|p, q| dist(p).total_cmp(&dist(q))).expect("a corner is feasible")
    }
}

impl NlpProblem for Circles {
    fn n_variables(&self) -> usize {
        2 * self.a.len()
    }
    fn n_constraints(&self) -> usize {
        self.a.len()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.fill(-INF);
        x_u.fill(INF);
        for i in 0..self.a.len() {
            x_u[2 * i] = 0.5;
        }
        g_l.fill(-INF);
        g_u.fill(1.0);
    }
    fn initial_point(&self, x: &mut [f64]) {
        for (i, v) in x.iter_mut().enumerate() {
            *v = if i % 2 == 0 { -0.2 } else { 0.3 };
        }
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (0..self.a.len()).map(|i| (x[2 * i] - self.a[i]).powi(2) + (x[2 * i + 1] - self.b[i]).powi(2)).sum()
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        for i in 0..self.a.len() {
            g[2 * i] = 2.0 * (x[2 * i] - self.a[i]);
            g[2 * i + 1] = 2.0 * (x[2 * i + 1] - self.b[i]);
        }
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = x[2 * i].powi(2) + x[2 * i + 1].powi(2);
        }
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.a.len()).flat_map(|i| [(i, 2 * i), (i, 2 * i + 1)]).collect()
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 2.0 * x[k];
        }
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..2 * self.a.len()).map(|k| (k, k)).collect()
    }
    fn hessian_values(&self, _x: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 2.0 * s + 2.0 * l[k / 2];
        }
    }
}

#[test]
fn four_thousand_variable_projection_reaches_its_closed_form_answer() {
    let p = Circles::new(2000);
    // tolerance 1e-10: points near the corner keep the disc constraint barely inactive, and its
    // barrier term moves them by ~μ/slack at the final μ
    let (s, _) = solve_with(&p, SolverOptions { tolerance: 1e-10, ..Default::default() });
    eprintln!("circles: {} iterations {:?}", s.iterations, s.status);
    assert_eq!(s.status, SolverStatus::Solved);
    let mut active = 0;
    for i in 0..2000 {
        let (x, y) = p.answer(i);
        active += (x == 0.5) as usize;
        assert!((s.x[2 * i] - x).abs() < 1e-6 && (s.x[2 * i + 1] - y).abs() < 1e-6, "point {i}: {:?} vs {:?}", &s.x[2 * i..2 * i + 2], (x, y));
    }
    assert!(active > 100 && active < 1900, "{active} points on the bound");
    assert!(s.iterations <= 40, "{} iterations", s.iterations);
}

/// A discretised boundary-value problem: min Σ h(v_i²/2 − u_i) over u_0..u_N (u_0 = u_N = 0,
/// fixed) and v_0..v_{N−1}, s.t. u_{i+1} − u_i − h v_i = 0 and u_i ≤ c. Its optimality
/// conditions are −(u_{i+1} − 2u_i + u_{i−1})/h² = 1 (plus the obstacle), solved exactly at
/// the nodes by u = x(1 − x)/2 when c is not active (the second difference is exact for a
/// quadratic). With the obstacle c = 0.1 the answer is u = min(c, ...) of the obstacle problem:
/// u = x(1−x)/2 shifted: on [0, a] u = x(2a − x)/2·... we check the unobstructed case exactly
/// and the obstructed one against its analytic contact set.
struct Bvp {
    n: usize,
    cap: f64,
}

impl Bvp {
    fn h(&self) -> f64 {
        1.0 / self.n as f64
    }
}

impl NlpProblem for Bvp {
    fn n_variables(&self) -> usize {
        2 * self.n + 1
    }
    fn n_constraints(&self) -> usize {
        self.n
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        let n = self.n;
        x_l.fill(-INF);
        x_u.fill(INF);
        for i in 0..=n {
            x_u[i] = self.cap;
        }
        x_l[0] = 0.0;
        x_u[0] = 0.0;
        x_l[n] = 0.0;
        x_u[n] = 0.0;
        g_l.fill(0.0);
        g_u.fill(0.0);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.fill(0.0);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let (n, h) = (self.n, self.h());
        (0..n).map(|i| h * 0.5 * x[n + 1 + i].powi(2)).sum::<f64>() - (1..n).map(|i| h * x[i]).sum::<f64>()
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        let (n, h) = (self.n, self.h());
        g.fill(0.0);
        for i in 1..n {
            g[i] = -h;
        }
        for i in 0..n {
            g[n + 1 + i] = h * x[n + 1 + i];
        }
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        let (n, h) = (self.n, self.h());
        for i in 0..n {
            g[i] = x[i + 1] - x[i] - h * x[n + 1 + i];
        }
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.n;
        (0..n).flat_map(|i| [(i, i), (i, i + 1), (i, n + 1 + i)]).collect()
    }
    fn jacobian_values(&self, _x: &[f64], v: &mut [f64]) {
        let h = self.h();
        for c in v.chunks_mut(3) {
            c.copy_from_slice(&[-1.0, 1.0, -h]);
        }
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.n;
        (0..n).map(|i| (n + 1 + i, n + 1 + i)).collect()
    }
    fn hessian_values(&self, _x: &[f64], s: f64, _l: &[f64], v: &mut [f64]) {
        v.fill(s * self.h());
    }
}

#[test]
fn six_thousand_variable_boundary_value_problem_reaches_the_exact_nodes() {
    let p = Bvp { n: 3000, cap: INF };
    let (s, _) = solve_with(&p, SolverOptions::default());
    eprintln!("bvp: {} iterations {:?}", s.iterations, s.status);
    assert_eq!(s.status, SolverStatus::Solved);
    for i in 0..=3000 {
        let x = i as f64 / 3000.0;
        assert!((s.x[i] - x * (1.0 - x) / 2.0).abs() < 1e-7, "node {i}: {} vs {}", s.x[i], x * (1.0 - x) / 2.0);
    }
    // With the obstacle u ≤ c = 0.1: u = x(2a − x)/2 on [0, a] with a = √(2c) (u' = 0 where it
    // meets the obstacle), c on [a, 1 − a], symmetric on the right; the discrete answer is
    // within O(h) of it.
    let c = 0.1;
    let p = Bvp { n: 3000, cap: c };
    let (s, _) = solve_with(&p, SolverOptions::default());
    eprintln!("obstacle: {} iterations {:?}", s.iterations, s.status);
    assert_eq!(s.status, SolverStatus::Solved);
    let a = (2.0 * c).sqrt();
    for i in 0..=3000 {
        let x = i as f64 / 3000.0;
        let d = x.min(1.0 - x);
        let u = if d < a { d * (2.0 * a - d) / 2.0 } else { c };
        assert!((s.x[i] - u).abs() < 2e-3, "node {i}: {} vs {u}", s.x[i]);
    }
}

/// min x₁ + x₂ s.t. x₁² + x₂² ≤ 1 and x₁ + x₂ ≥ 3: infeasible (the smallest violation is
/// 3 − √2 ≈ 1.586 at x₁ = x₂ = 1/√2, the minimiser of the ℓ1 violation).
fn infeasible() -> Hs {
    Hs {
        name: "infeasible disc",
        x0: vec![0.0, 0.0],
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        kinds: ">>",
        f_star: f64::NAN,
        x_star: None,
        local: None,
        fun: |x| (x[0] + x[1], vec![1.0 - x[0].sq() - x[1].sq(), x[0] + x[1] - 3.0]),
    }
}

#[test]
fn infeasible_problems_are_reported_infeasible() {
    let hs = infeasible();
    let (s, resto) = solve_with(&Dense::new(&hs), SolverOptions::default());
    eprintln!("{}: {:?} after {} iterations ({resto} in restoration), violation {}", hs.name, s.status, s.iterations, s.constraint_violation);
    assert_eq!(s.status, SolverStatus::Infeasible, "{:#?}", s.log);
    assert!(resto > 0);
    // It stops near the least-violation point, not anywhere.
    assert!(s.constraint_violation > 0.5 && s.constraint_violation < 3.0, "{}", s.constraint_violation);
    // x² = −1: no real solution, violation at least 1.
    let hs = Hs {
        name: "x² = −1",
        x0: vec![3.0],
        x_l: vec![-INF],
        x_u: vec![INF],
        kinds: "=",
        f_star: f64::NAN,
        x_star: None,
        local: None,
        fun: |x| (x[0], vec![x[0].sq() + 1.0]),
    };
    let (s, _) = solve_with(&Dense::new(&hs), SolverOptions::default());
    assert_eq!(s.status, SolverStatus::Infeasible, "{:#?}", s.log);
    assert!((s.constraint_violation - 1.0).abs() < 1e-3, "{}", s.constraint_violation);
}

#[test]
fn a_restoration_phase_that_succeeds() {
    // HS030 from 10·x₀ = (10, 10, 10) and HS020 from x₀ − 3 = (−5, −2): the filter line
    // search finds no acceptable step on the way (found by `scan_for_restorations`); the
    // restoration phase reduces the violation, returns, and the regular iteration converges to
    // the published optimum. Every restoration iteration is reported to the progress hook.
    // (HS039 from x₀ + 3, the second start before the filter reset, now needs no restoration:
    // `the_filter_reset_spares_a_start_its_restoration`.)
    for (name, k, shift) in [("HS030", 10.0, 0.0), ("HS020", 1.0, -3.0)] {
        let mut hs = find(name);
        hs.x0 = hs.x0.iter().map(|v| k * v + shift).collect();
        let (s, resto) = solve_with(&Dense::new(&hs), SolverOptions::default());
        eprintln!("{name} from {:?}: {:?} after {} iterations, {resto} in restoration", hs.x0, s.status, s.iterations);
        assert!(resto > 0 && s.restoration_iterations == resto, "{resto} reported, {} counted", s.restoration_iterations);
        check(&hs, &s, 1.0).unwrap();
    }
}

#[test]
fn the_filter_reset_spares_a_start_its_restoration() {
    // HS039 from x₀ + 3 = (5, 5, 5, 5). Without the filter reset the line search at some point
    // finds no acceptable step and the restoration phase runs; with Ipopt's reset (the default:
    // after 5 iterations in a row whose last rejected trial was the filter's, at most 5 times)
    // the regular iteration reaches the published optimum without it.
    let mut hs = find("HS039");
    hs.x0 = hs.x0.iter().map(|v| v + 3.0).collect();
    let (off, resto_off) = solve_with(&Dense::new(&hs), SolverOptions { max_filter_resets: 0, ..Default::default() });
    eprintln!("HS039 from x₀ + 3 without the reset: {:?} after {} iterations, {resto_off} in restoration", off.status, off.iterations);
    assert!(resto_off > 0 && off.filter_resets == 0, "{resto_off} restoration iterations, {} resets", off.filter_resets);
    let (on, resto_on) = solve_with(&Dense::new(&hs), SolverOptions::default());
    eprintln!("HS039 from x₀ + 3 with the reset: {:?} after {} iterations, {} resets", on.status, on.iterations, on.filter_resets);
    assert_eq!(resto_on, 0);
    assert!(on.filter_resets >= 1 && on.filter_resets <= SolverOptions::default().max_filter_resets, "{}", on.filter_resets);
    check(&hs, &on, 1.0).unwrap();
    // a trigger of 0 would reset at every iteration: refused, the field named
    let e = NlpSolver::new(SolverOptions { filter_reset_trigger: 0, ..Default::default() }).err().expect("refused");
    assert_eq!(e.field, "filter_reset_trigger");
}

/// Stress starts (x₀ scaled and shifted) of every problem; prints those that enter restoration
/// and whether they end at a published optimum (`cargo test --test nlp_problems -- --ignored`).
#[test]
#[ignore]
fn scan_for_restorations() {
    for hs in hs::all() {
        for (k, shift) in [(10.0, 0.0), (1.0, 3.0), (1.0, -3.0), (-1.0, 0.0), (3.0, 1.0)] {
            let mut h = hs::all().into_iter().find(|h| h.name == hs.name).unwrap();
            h.x0 = h.x0.iter().map(|v| k * v + shift).collect();
            let (s, resto) = solve_with(&Dense::new(&h), SolverOptions { print_level: 0, ..Default::default() });
            if resto > 0 {
                let ok = check(&hs, &s, 1.0).is_ok();
                eprintln!("{} x0×{k}+{shift}: {:?} {} it, {resto} resto, matches: {ok}", hs.name, s.status, s.iterations);
            }
        }
    }
}

#[test]
fn with_a_reused_hessian_every_problem_still_reaches_its_published_optimum() {
    // `hessian_reuse = 3`: the Hessian at the first iterate and every third after it (and after
    // a shortened step, a restoration or a watchdog return). The directions change, not the
    // termination test: every problem must still end at its published optimum, and the
    // evaluations are counted (one per iteration without reuse).
    let mut failures = Vec::new();
    let (mut evaluations, mut main_iterations, mut iterations) = (0, 0, 0);
    for hs in hs::all().iter().filter(|h| h.name != "HS013") {
        let (fresh, _) = solve_with(&Dense::new(hs), SolverOptions::default());
        assert_eq!(fresh.hessian_evaluations, fresh.iterations - fresh.restoration_iterations, "{}", hs.name);
        let (s, _) = solve_with(&Dense::new(hs), SolverOptions { hessian_reuse: 3, ..Default::default() });
        eprintln!("{:6} {:>4} iterations, {:>4} Hessians ({:>4} and {:>4} fresh)  {:?}", hs.name, s.iterations, s.hessian_evaluations, fresh.iterations, fresh.hessian_evaluations, s.status);
        evaluations += s.hessian_evaluations;
        main_iterations += s.iterations - s.restoration_iterations;
        iterations += s.iterations;
        if let Err(e) = check(hs, &s, 1.0) {
            failures.push(e);
        }
    }
    eprintln!("{evaluations} Hessians in {iterations} iterations ({main_iterations} outside restoration)");
    assert!(evaluations < main_iterations, "{evaluations} Hessians in {main_iterations} iterations outside restoration: nothing reused");
    assert!(failures.is_empty(), "{} failed:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn a_hessian_reuse_outside_1_to_1000_names_its_field() {
    for k in [0, 1001] {
        let e = NlpSolver::new(SolverOptions { hessian_reuse: k, ..Default::default() }).err().expect("rejected");
        assert_eq!(e.field, "hessian_reuse");
        assert!(e.to_string().contains("between 1 and 1000"), "{e}");
    }
    assert!(NlpSolver::new(SolverOptions { hessian_reuse: 1000, ..Default::default() }).is_ok());
}

#[test]
fn a_reused_hessian_still_solves_the_restoration_starts_and_reports_the_infeasible_disc() {
    // One Hessian meant to serve 1000 iterations. From HS030 from 10·x₀ (a start of
    // `a_restoration_phase_that_succeeds`) and HS039 from x₀ + 3 (one before the filter reset)
    // the loop retakes a fresh Hessian after every shortened step and before a failed line
    // search counts (these starts then need no restoration at all) and ends at the published
    // optimum. (Not from every start: HS020 from x₀ − 3, the other start of that test, ends
    // `Infeasible` with k ≥ 3, reset or not; docs/solver.md, "Hessian reuse in the warm
    // re-solve".) The infeasible disc still goes through restoration and is still reported
    // infeasible.
    for (name, k, shift) in [("HS030", 10.0, 0.0), ("HS039", 1.0, 3.0)] {
        let mut hs = find(name);
        hs.x0 = hs.x0.iter().map(|v| k * v + shift).collect();
        let (s, resto) = solve_with(&Dense::new(&hs), SolverOptions { hessian_reuse: 1000, ..Default::default() });
        eprintln!("{name}: {:?} after {} iterations, {resto} in restoration, {} Hessians", s.status, s.iterations, s.hessian_evaluations);
        assert!(s.hessian_evaluations >= 2 && s.hessian_evaluations < s.iterations, "{name}: {} Hessians", s.hessian_evaluations);
        check(&hs, &s, 1.0).unwrap();
    }
    let hs = infeasible();
    let (s, resto) = solve_with(&Dense::new(&hs), SolverOptions { hessian_reuse: 1000, ..Default::default() });
    eprintln!("{}: {:?} after {} iterations ({resto} in restoration), {} Hessians", hs.name, s.status, s.iterations, s.hessian_evaluations);
    assert_eq!(s.status, SolverStatus::Infeasible, "{:#?}", s.log);
    assert!(resto > 0);
}

#[test]
fn with_hessian_reuse_hs020_from_x0_minus_3_ends_at_a_local_minimiser_of_the_violation() {
    // HS020 from x₀ − 3 = (−5, −2): with a Hessian at every iterate the restoration phase
    // returns and the solve reaches the local minimum (−½, √3/2) (`a_restoration_phase_that_succeeds`).
    // With the Hessian reused for 3 iterations the path differs from iteration 2 on and the second
    // restoration ends at (−½, −√3/2): in x₂ < 0 no point is feasible (x₁² + x₂ ≥ 0 needs
    // x₂ ≥ −¼ and x₁² + x₂² ≥ 1 needs |x₂| ≥ √3/2 for |x₁| ≤ ½), and there the ℓ₁ violation is
    // locally least. `Infeasible` is then the local verdict it is for Ipopt: not a wrong answer,
    // another basin (docs/solver.md, "Hessian reuse in the warm re-solve").
    let mut hs = find("HS020");
    hs.x0 = hs.x0.iter().map(|v| v - 3.0).collect();
    let (every, _) = solve_with(&Dense::new(&hs), SolverOptions::default());
    check(&hs, &every, 1.0).unwrap();
    let (reused, resto) = solve_with(&Dense::new(&hs), SolverOptions { hessian_reuse: 3, ..Default::default() });
    eprintln!("HS020 from x₀ − 3, Hessian reused for 3 iterations: {:?} after {} iterations ({resto} in restoration) at {:?}", reused.status, reused.iterations, reused.x);
    assert_eq!(reused.status, SolverStatus::Infeasible);
    let s3 = 3f64.sqrt();
    assert!((reused.x[0] + 0.5).abs() < 1e-6 && (reused.x[1] + s3 / 2.0).abs() < 1e-6, "{:?}", reused.x);
    // the ℓ₁ violation of the three g ≥ 0 rows, at the end point and around it within x₁'s bounds
    let l1 = |x1: f64, x2: f64| [x2 + x1 * x1, x1 + x2 * x2, x1 * x1 + x2 * x2 - 1.0].iter().map(|g| (-g).max(0.0)).sum::<f64>();
    let at = l1(-0.5, -s3 / 2.0);
    assert!(at > 0.6, "{at}");
    for i in 0..=4 {
        for j in -4..=4 {
            let (x1, x2) = (-0.5 + 1e-3 * i as f64, -s3 / 2.0 + 1e-3 * j as f64);
            assert!(l1(x1, x2) >= at - 1e-12, "({x1}, {x2}): {} < {at}", l1(x1, x2));
        }
    }
}
