//! The interior-point solver on problems with published optima.
//!
//! Hock–Schittkowski problems: W. Hock and K. Schittkowski, "Test Examples for Nonlinear
//! Programming Codes", Lecture Notes in Economics and Mathematical Systems 187, Springer 1981
//! (problem numbers and optimal values f* as printed there).

use hipspine::nlp::{NlpProblem, NlpSolver, SolverOptions, SolverStatus};

/// A small dense test problem: closures for values, dense Jacobian (row-major m×n) and dense
/// lower-triangle Hessian of the Lagrangian.
struct Dense {
    n: usize,
    m: usize,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    f: fn(&[f64]) -> f64,
    grad: fn(&[f64], &mut [f64]),
    g: fn(&[f64], &mut [f64]),
    /// Fills the m×n row-major Jacobian.
    jac: fn(&[f64], &mut [f64]),
    /// Fills the n×n row-major Hessian of obj_factor·f + Σ λ g (full; lower part is read).
    hess: fn(&[f64], f64, &[f64], &mut [f64]),
}

impl NlpProblem for Dense {
    fn n_variables(&self) -> usize {
        self.n
    }
    fn n_constraints(&self) -> usize {
        self.m
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.x_l);
        x_u.copy_from_slice(&self.x_u);
        g_l.copy_from_slice(&self.g_l);
        g_u.copy_from_slice(&self.g_u);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (self.f)(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        (self.grad)(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        (self.g)(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.m).flat_map(|i| (0..self.n).map(move |j| (i, j))).collect()
    }
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) {
        (self.jac)(x, vals)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) {
        let mut full = vec![0.0; self.n * self.n];
        (self.hess)(x, obj_factor, lambda, &mut full);
        let mut k = 0;
        for i in 0..self.n {
            for j in 0..=i {
                vals[k] = full[i * self.n + j];
                k += 1;
            }
        }
    }
}

const INF: f64 = f64::INFINITY;

fn hs071() -> Dense {
    Dense {
        n: 4,
        m: 2,
        x_l: vec![1.0; 4],
        x_u: vec![5.0; 4],
        g_l: vec![25.0, 40.0],
        g_u: vec![INF, 40.0],
        x0: vec![1.0, 5.0, 5.0, 1.0],
        f: |x| x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
        grad: |x, g| {
            g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
            g[1] = x[0] * x[3];
            g[2] = x[0] * x[3] + 1.0;
            g[3] = x[0] * (x[0] + x[1] + x[2]);
        },
        g: |x, g| {
            g[0] = x[0] * x[1] * x[2] * x[3];
            g[1] = x.iter().map(|v| v * v).sum();
        },
        jac: |x, j| {
            j[0] = x[1] * x[2] * x[3];
            j[1] = x[0] * x[2] * x[3];
            j[2] = x[0] * x[1] * x[3];
            j[3] = x[0] * x[1] * x[2];
            for k in 0..4 {
                j[4 + k] = 2.0 * x[k];
            }
        },
        hess: |x, s, l, h| {
            let set = |h: &mut [f64], i: usize, j: usize, v: f64| {
                h[i * 4 + j] += v;
                if i != j {
                    h[j * 4 + i] += v;
                }
            };
            set(h, 0, 0, s * 2.0 * x[3]);
            set(h, 1, 0, s * x[3]);
            set(h, 2, 0, s * x[3]);
            set(h, 3, 0, s * (2.0 * x[0] + x[1] + x[2]));
            set(h, 3, 1, s * x[0]);
            set(h, 3, 2, s * x[0]);
            set(h, 1, 0, l[0] * x[2] * x[3]);
            set(h, 2, 0, l[0] * x[1] * x[3]);
            set(h, 3, 0, l[0] * x[1] * x[2]);
            set(h, 2, 1, l[0] * x[0] * x[3]);
            set(h, 3, 1, l[0] * x[0] * x[2]);
            set(h, 3, 2, l[0] * x[0] * x[1]);
            for i in 0..4 {
                set(h, i, i, l[1] * 2.0);
            }
        },
    }
}

fn solve(p: &Dense) -> hipspine::nlp::Solution {
    let mut solver = NlpSolver::new(SolverOptions { print_level: 1, ..Default::default() }).unwrap();
    let s = solver.solve(p);
    for line in &s.log {
        eprintln!("{line}");
    }
    s
}

fn assert_optimum(p: &Dense, f_star: f64, x_star: Option<&[f64]>) -> hipspine::nlp::Solution {
    let s = solve(p);
    assert_eq!(s.status, SolverStatus::Solved, "{s:?}");
    let rel = (s.objective - f_star).abs() / f_star.abs().max(1.0);
    assert!(rel < 1e-6, "f = {} vs f* = {f_star} (rel {rel:e})", s.objective);
    if let Some(xs) = x_star {
        for (a, b) in s.x.iter().zip(xs) {
            assert!((a - b).abs() < 1e-5 * b.abs().max(1.0), "x = {:?} vs x* = {xs:?}", s.x);
        }
    }
    assert!(s.constraint_violation < 1e-7, "violation {}", s.constraint_violation);
    s
}

#[test]
fn hs071_reaches_published_optimum() {
    // HS071: f* = 17.0140173, x* = (1, 4.7429994, 3.8211503, 1.3794082) (Hock & Schittkowski 1981).
    let s = assert_optimum(&hs071(), 17.0140173, Some(&[1.0, 4.7429994, 3.8211503, 1.3794082]));
    // Multipliers as reported by Ipopt's HS071 example (Wächter, Ipopt documentation):
    // λ = (−0.55229366, 0.16146856) in the convention ∇f + Jᵀλ − z_l + z_u = 0.
    assert!((s.lambda[0] + 0.55229366).abs() < 1e-6, "{:?}", s.lambda);
    assert!((s.lambda[1] - 0.16146856).abs() < 1e-6, "{:?}", s.lambda);
    assert!(s.z_l[0] > 1.0, "x1 sits on its lower bound: z_l = {:?}", s.z_l);
    assert!(s.iterations < 30, "{} iterations", s.iterations);
}

/// Adds `v` at (i, j) and (j, i) of a full row-major n×n matrix.
fn sym(h: &mut [f64], n: usize, i: usize, j: usize, v: f64) {
    h[i * n + j] += v;
    if i != j {
        h[j * n + i] += v;
    }
}

#[test]
fn hs006_equality_constrained_reaches_zero() {
    // HS006: min (1 − x1)² s.t. 10(x2 − x1²) = 0; f* = 0 at x* = (1, 1).
    let p = Dense {
        n: 2,
        m: 1,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![0.0],
        g_u: vec![0.0],
        x0: vec![-1.2, 1.0],
        f: |x| (1.0 - x[0]).powi(2),
        grad: |x, g| {
            g[0] = -2.0 * (1.0 - x[0]);
            g[1] = 0.0;
        },
        g: |x, g| g[0] = 10.0 * (x[1] - x[0] * x[0]),
        jac: |x, j| {
            j[0] = -20.0 * x[0];
            j[1] = 10.0;
        },
        hess: |_, s, l, h| sym(h, 2, 0, 0, 2.0 * s - 20.0 * l[0]),
    };
    assert_optimum(&p, 0.0, Some(&[1.0, 1.0]));
}

#[test]
fn hs007_reaches_minus_sqrt3() {
    // HS007: min ln(1 + x1²) − x2 s.t. (1 + x1²)² + x2² − 4 = 0; f* = −√3 at x* = (0, √3).
    let p = Dense {
        n: 2,
        m: 1,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![0.0],
        g_u: vec![0.0],
        x0: vec![2.0, 2.0],
        f: |x| (1.0 + x[0] * x[0]).ln() - x[1],
        grad: |x, g| {
            g[0] = 2.0 * x[0] / (1.0 + x[0] * x[0]);
            g[1] = -1.0;
        },
        g: |x, g| g[0] = (1.0 + x[0] * x[0]).powi(2) + x[1] * x[1] - 4.0,
        jac: |x, j| {
            j[0] = 4.0 * x[0] * (1.0 + x[0] * x[0]);
            j[1] = 2.0 * x[1];
        },
        hess: |x, s, l, h| {
            let a = 1.0 + x[0] * x[0];
            sym(h, 2, 0, 0, s * 2.0 * (1.0 - x[0] * x[0]) / (a * a) + l[0] * (4.0 + 12.0 * x[0] * x[0]));
            sym(h, 2, 1, 1, 2.0 * l[0]);
        },
    };
    assert_optimum(&p, -(3f64.sqrt()), Some(&[0.0, 3f64.sqrt()]));
}

#[test]
fn hs021_bounds_and_linear_inequality() {
    // HS021: min 0.01x1² + x2² − 100 s.t. 10x1 − x2 − 10 ≥ 0, 2 ≤ x1 ≤ 50, −50 ≤ x2 ≤ 50;
    // f* = −99.96 at x* = (2, 0).
    let p = Dense {
        n: 2,
        m: 1,
        x_l: vec![2.0, -50.0],
        x_u: vec![50.0, 50.0],
        g_l: vec![0.0],
        g_u: vec![INF],
        x0: vec![-1.0, -1.0],
        f: |x| 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0,
        grad: |x, g| {
            g[0] = 0.02 * x[0];
            g[1] = 2.0 * x[1];
        },
        g: |x, g| g[0] = 10.0 * x[0] - x[1] - 10.0,
        jac: |_, j| {
            j[0] = 10.0;
            j[1] = -1.0;
        },
        hess: |_, s, _, h| {
            sym(h, 2, 0, 0, 0.02 * s);
            sym(h, 2, 1, 1, 2.0 * s);
        },
    };
    assert_optimum(&p, -99.96, Some(&[2.0, 0.0]));
}

#[test]
fn hs035_quadratic_with_inequality() {
    // HS035: f* = 1/9 at x* = (4/3, 7/9, 4/9).
    let p = Dense {
        n: 3,
        m: 1,
        x_l: vec![0.0; 3],
        x_u: vec![INF; 3],
        g_l: vec![0.0],
        g_u: vec![INF],
        x0: vec![0.5; 3],
        f: |x| {
            9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2] + 2.0 * x[0] * x[0] + 2.0 * x[1] * x[1] + x[2] * x[2]
                + 2.0 * x[0] * x[1]
                + 2.0 * x[0] * x[2]
        },
        grad: |x, g| {
            g[0] = -8.0 + 4.0 * x[0] + 2.0 * x[1] + 2.0 * x[2];
            g[1] = -6.0 + 4.0 * x[1] + 2.0 * x[0];
            g[2] = -4.0 + 2.0 * x[2] + 2.0 * x[0];
        },
        g: |x, g| g[0] = 3.0 - x[0] - x[1] - 2.0 * x[2],
        jac: |_, j| {
            j[0] = -1.0;
            j[1] = -1.0;
            j[2] = -2.0;
        },
        hess: |_, s, _, h| {
            sym(h, 3, 0, 0, 4.0 * s);
            sym(h, 3, 1, 1, 4.0 * s);
            sym(h, 3, 2, 2, 2.0 * s);
            sym(h, 3, 1, 0, 2.0 * s);
            sym(h, 3, 2, 0, 2.0 * s);
        },
    };
    assert_optimum(&p, 1.0 / 9.0, Some(&[4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0]));
}

#[test]
fn hs039_two_nonlinear_equalities() {
    // HS039: min −x1 s.t. x2 − x1³ − x3² = 0, x1² − x2 − x4² = 0; f* = −1 at x* = (1, 1, 0, 0).
    let p = Dense {
        n: 4,
        m: 2,
        x_l: vec![-INF; 4],
        x_u: vec![INF; 4],
        g_l: vec![0.0; 2],
        g_u: vec![0.0; 2],
        x0: vec![2.0; 4],
        f: |x| -x[0],
        grad: |_, g| {
            g.iter_mut().for_each(|v| *v = 0.0);
            g[0] = -1.0;
        },
        g: |x, g| {
            g[0] = x[1] - x[0].powi(3) - x[2] * x[2];
            g[1] = x[0] * x[0] - x[1] - x[3] * x[3];
        },
        jac: |x, j| {
            j.copy_from_slice(&[-3.0 * x[0] * x[0], 1.0, -2.0 * x[2], 0.0, 2.0 * x[0], -1.0, 0.0, -2.0 * x[3]]);
        },
        hess: |x, _, l, h| {
            sym(h, 4, 0, 0, -6.0 * x[0] * l[0] + 2.0 * l[1]);
            sym(h, 4, 2, 2, -2.0 * l[0]);
            sym(h, 4, 3, 3, -2.0 * l[1]);
        },
    };
    assert_optimum(&p, -1.0, Some(&[1.0, 1.0, 0.0, 0.0]));
}

#[test]
fn hs040_three_nonlinear_equalities() {
    // HS040: min −x1x2x3x4 s.t. x1³ + x2² = 1, x1²x4 − x3 = 0, x4² − x2 = 0; f* = −0.25 at
    // x* = (2^(−1/3), 2^(−1/2), 2^(−11/12), 2^(−1/4)).
    let p = Dense {
        n: 4,
        m: 3,
        x_l: vec![-INF; 4],
        x_u: vec![INF; 4],
        g_l: vec![1.0, 0.0, 0.0],
        g_u: vec![1.0, 0.0, 0.0],
        x0: vec![0.8; 4],
        f: |x| -x[0] * x[1] * x[2] * x[3],
        grad: |x, g| {
            g[0] = -x[1] * x[2] * x[3];
            g[1] = -x[0] * x[2] * x[3];
            g[2] = -x[0] * x[1] * x[3];
            g[3] = -x[0] * x[1] * x[2];
        },
        g: |x, g| {
            g[0] = x[0].powi(3) + x[1] * x[1];
            g[1] = x[0] * x[0] * x[3] - x[2];
            g[2] = x[3] * x[3] - x[1];
        },
        jac: |x, j| {
            j.copy_from_slice(&[
                3.0 * x[0] * x[0],
                2.0 * x[1],
                0.0,
                0.0,
                2.0 * x[0] * x[3],
                0.0,
                -1.0,
                x[0] * x[0],
                0.0,
                -1.0,
                0.0,
                2.0 * x[3],
            ]);
        },
        hess: |x, s, l, h| {
            sym(h, 4, 1, 0, -s * x[2] * x[3]);
            sym(h, 4, 2, 0, -s * x[1] * x[3]);
            sym(h, 4, 3, 0, -s * x[1] * x[2]);
            sym(h, 4, 2, 1, -s * x[0] * x[3]);
            sym(h, 4, 3, 1, -s * x[0] * x[2]);
            sym(h, 4, 3, 2, -s * x[0] * x[1]);
            sym(h, 4, 0, 0, 6.0 * x[0] * l[0] + 2.0 * x[3] * l[1]);
            sym(h, 4, 1, 1, 2.0 * l[0]);
            sym(h, 4, 3, 0, 2.0 * x[0] * l[1]);
            sym(h, 4, 3, 3, 2.0 * l[2]);
        },
    };
    let two = 2f64;
    assert_optimum(&p, -0.25, Some(&[two.powf(-1.0 / 3.0), two.powf(-0.5), two.powf(-11.0 / 12.0), two.powf(-0.25)]));
}

fn rosenbrock() -> Dense {
    Dense {
        n: 2,
        m: 0,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![],
        g_u: vec![],
        x0: vec![-1.2, 1.0],
        f: |x| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2),
        grad: |x, g| {
            g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
            g[1] = 200.0 * (x[1] - x[0] * x[0]);
        },
        g: |_, _| {},
        jac: |_, _| {},
        hess: |x, s, _, h| {
            sym(h, 2, 0, 0, s * (1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0));
            sym(h, 2, 1, 0, s * -400.0 * x[0]);
            sym(h, 2, 1, 1, s * 200.0);
        },
    }
}

#[test]
fn rosenbrock_unconstrained_reaches_one_one() {
    // Rosenbrock (1960): f* = 0 at (1, 1); nonconvex at the start, so inertia correction acts.
    let s = assert_optimum(&rosenbrock(), 0.0, Some(&[1.0, 1.0]));
    assert!(s.objective < 1e-14, "{}", s.objective);
}

#[test]
fn infeasible_problem_is_reported_infeasible() {
    // x1² + x2² ≤ 1 and x1 + x2 ≥ 3: the disc reaches x1 + x2 = √2 at most.
    let p = Dense {
        n: 2,
        m: 2,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![-INF, 3.0],
        g_u: vec![1.0, INF],
        x0: vec![0.0, 0.0],
        f: |x| x[0] * x[0] + x[1] * x[1],
        grad: |x, g| {
            g[0] = 2.0 * x[0];
            g[1] = 2.0 * x[1];
        },
        g: |x, g| {
            g[0] = x[0] * x[0] + x[1] * x[1];
            g[1] = x[0] + x[1];
        },
        jac: |x, j| j.copy_from_slice(&[2.0 * x[0], 2.0 * x[1], 1.0, 1.0]),
        hess: |_, s, l, h| {
            sym(h, 2, 0, 0, 2.0 * s + 2.0 * l[0]);
            sym(h, 2, 1, 1, 2.0 * s + 2.0 * l[0]);
        },
    };
    let s = solve(&p);
    assert_eq!(s.status, SolverStatus::Infeasible, "{:?}", s.log);
    assert!(s.constraint_violation > 0.5, "{}", s.constraint_violation);
}

#[test]
fn iteration_limit_is_reported() {
    let mut solver = NlpSolver::new(SolverOptions { max_iterations: 3, ..Default::default() }).unwrap();
    let s = solver.solve(&rosenbrock());
    assert_eq!(s.status, SolverStatus::MaxIterations);
    assert_eq!(s.iterations, 3);
}

#[test]
fn nan_at_start_is_a_numerical_error_and_bad_bounds_are_invalid() {
    let mut p = rosenbrock();
    p.f = |_| f64::NAN;
    assert_eq!(solve(&p).status, SolverStatus::NumericalError);
    let mut p = rosenbrock();
    p.x_l = vec![2.0, 0.0];
    p.x_u = vec![1.0, 1.0];
    assert!(matches!(solve(&p).status, SolverStatus::InvalidProblem(ref m) if m.contains("variable 0")));
}

/// HS071 with the sphere radius as a parameter, for warm starts.
struct Hs071Radius {
    inner: Dense,
    radius_sq: f64,
}
impl NlpProblem for Hs071Radius {
    fn n_variables(&self) -> usize {
        4
    }
    fn n_constraints(&self) -> usize {
        2
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        self.inner.bounds(x_l, x_u, g_l, g_u);
        g_l[1] = self.radius_sq;
        g_u[1] = self.radius_sq;
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x)
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.inner.objective(x)
    }
    fn gradient(&self, x: &[f64], g: &mut [f64]) {
        self.inner.gradient(x, g)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        self.inner.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.inner.jacobian_structure()
    }
    fn jacobian_values(&self, x: &[f64], v: &mut [f64]) {
        self.inner.jacobian_values(x, v)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.inner.hessian_structure()
    }
    fn hessian_values(&self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        self.inner.hessian_values(x, s, l, v)
    }
}

#[test]
fn warm_start_after_a_small_change_takes_few_iterations() {
    // With either barrier update (the adaptive one's oracle chooses the warm start's μ too).
    for mu_strategy in [hipspine::nlp::MuStrategy::Monotone, hipspine::nlp::MuStrategy::Adaptive] {
        let mut solver = NlpSolver::new(SolverOptions { mu_strategy, ..Default::default() }).unwrap();
        let base = solver.solve(&Hs071Radius { inner: hs071(), radius_sq: 40.0 });
        assert_eq!(base.status, SolverStatus::Solved);
        let perturbed = Hs071Radius { inner: hs071(), radius_sq: 40.4 };
        let cold = solver.solve(&perturbed);
        let warm = solver.solve_warm(&perturbed, &base.warm_start());
        eprintln!("{mu_strategy:?}: cold {} warm {} iterations", cold.iterations, warm.iterations);
        assert_eq!(cold.status, SolverStatus::Solved);
        assert_eq!(warm.status, SolverStatus::Solved, "{warm:?}");
        assert!((warm.objective - cold.objective).abs() < 1e-7 * cold.objective.abs());
        assert!(warm.iterations <= 5 && warm.iterations * 2 <= cold.iterations, "warm {} vs cold {}", warm.iterations, cold.iterations);
    }
}

#[test]
fn progress_hook_sees_every_iteration_and_can_stop() {
    let mut solver = NlpSolver::new(SolverOptions::default()).unwrap();
    let mut seen = Vec::new();
    let s = solver.solve_with_callback(&hs071(), None, &mut |info| {
        seen.push(info.iteration);
        info.iteration < 2
    });
    assert_eq!(s.status, SolverStatus::UserStop);
    assert_eq!(seen, vec![0, 1, 2]);
}

#[test]
fn active_variable_bound_gives_the_bound_multiplier() {
    // min (x1 − 2)² + (x2 + 1)² with x1 ≤ 1, x2 ≥ 0: x* = (1, 0), z_u1 = 2, z_l2 = 2.
    let p = Dense {
        n: 2,
        m: 0,
        x_l: vec![-INF, 0.0],
        x_u: vec![1.0, INF],
        g_l: vec![],
        g_u: vec![],
        x0: vec![0.0, 5.0],
        f: |x| (x[0] - 2.0).powi(2) + (x[1] + 1.0).powi(2),
        grad: |x, g| {
            g[0] = 2.0 * (x[0] - 2.0);
            g[1] = 2.0 * (x[1] + 1.0);
        },
        g: |_, _| {},
        jac: |_, _| {},
        hess: |_, s, _, h| {
            sym(h, 2, 0, 0, 2.0 * s);
            sym(h, 2, 1, 1, 2.0 * s);
        },
    };
    let s = assert_optimum(&p, 2.0, Some(&[1.0, 0.0]));
    assert!((s.z_u[0] - 2.0).abs() < 1e-6 && (s.z_l[1] - 2.0).abs() < 1e-6, "{:?} {:?}", s.z_l, s.z_u);
    assert!(s.z_l[0] == 0.0 && s.z_u[1] == 0.0);
}

#[test]
fn fixed_variables_are_eliminated_and_get_multipliers() {
    // HS071 with x1 fixed at its optimal value 1: same optimum; z of x1 from stationarity.
    let mut p = hs071();
    p.x_u[0] = 1.0;
    let s = assert_optimum(&p, 17.0140173, Some(&[1.0, 4.7429994, 3.8211503, 1.3794082]));
    assert!(s.z_l[0] > 1.0 && s.z_u[0] == 0.0, "{:?}", s.z_l);
}
