//! Direct collocation on problems with known answers (Kelly 2017, "An Introduction to
//! Trajectory Optimization: How to Do Your Own Direct Collocation", SIAM Review 59(4)).

use hipspine::collocation::{
    Bounds, BoxBounds, CollocationOptions, CollocationSolver, DynamicsForm, Guess, HessianMode, Interval, Method, OcpFunctions,
    OcpProblem, Transcription,
};
use hipspine::nlp::{NlpProblem, SolverStatus};
use hipspine::scalar::Scalar;

/// x'' = u, min ∫ u² dt, x: 0 → 1 in 1 s at rest (Kelly 2017 §2): u* = 6 − 12t,
/// x* = 3t² − 2t³, J* = 12.
#[derive(Clone)]
struct DoubleIntegrator;
impl OcpFunctions for DoubleIntegrator {
    fn n_states(&self) -> usize {
        2
    }
    fn n_controls(&self) -> usize {
        1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], xdot: &mut [S]) {
        xdot[0] = x[1];
        xdot[1] = u[0];
    }
    fn n_path_residuals(&self) -> usize {
        1
    }
    fn path_residuals<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], r: &mut [S]) {
        r[0] = u[0];
    }
}

fn double_integrator(method: Method, segments: usize, hessian: HessianMode) -> OcpProblem<DoubleIntegrator> {
    let mut bounds = Bounds::new(&DoubleIntegrator, 0.0, 1.0);
    bounds.initial_state = BoxBounds::fixed(&[0.0, 0.0]);
    bounds.final_state = BoxBounds::fixed(&[1.0, 0.0]);
    OcpProblem {
        functions: DoubleIntegrator,
        bounds,
        guess: Guess::linear(0.0, 1.0, &[0.0, 0.0], &[1.0, 0.0], &[0.0]),
        options: CollocationOptions { method, segments, hessian, ..Default::default() },
    }
}

/// Max error of the interpolated state and control against the analytic solution.
fn double_integrator_error(method: Method, segments: usize) -> (f64, f64) {
    let p = double_integrator(method, segments, HessianMode::Exact);
    let s = CollocationSolver::new().solve(&p).unwrap();
    assert_eq!(s.status, SolverStatus::Solved);
    let (mut ex, mut eu) = (0.0f64, 0.0f64);
    for q in 0..=200 {
        let t = q as f64 / 200.0;
        let (x, u) = s.interpolate(t);
        ex = ex.max((x[0] - (3.0 * t * t - 2.0 * t * t * t)).abs());
        eu = eu.max((u[0] - (6.0 - 12.0 * t)).abs());
    }
    (ex, eu)
}

#[test]
fn double_integrator_matches_the_analytic_solution() {
    for hessian in [HessianMode::Exact, HessianMode::GaussNewton] {
        // Hermite–Simpson represents the cubic x* and linear u* exactly.
        let s = CollocationSolver::new().solve(&double_integrator(Method::HermiteSimpson, 10, hessian)).unwrap();
        assert_eq!(s.status, SolverStatus::Solved);
        assert!((s.objective - 12.0).abs() < 1e-7, "J = {}", s.objective);
        for q in 0..=50 {
            let t = q as f64 / 50.0;
            let (x, u) = s.interpolate(t);
            assert!((x[0] - (3.0 * t * t - 2.0 * t.powi(3))).abs() < 1e-8);
            assert!((x[1] - (6.0 * t - 6.0 * t * t)).abs() < 1e-8);
            assert!((u[0] - (6.0 - 12.0 * t)).abs() < 1e-7);
        }
        assert!(s.max_segment_error() < 1e-8, "{:?}", s.segment_error);
        // The trapezoid is second-order accurate: close at 20 segments.
        let s = CollocationSolver::new().solve(&double_integrator(Method::Trapezoidal, 20, hessian)).unwrap();
        assert_eq!(s.status, SolverStatus::Solved);
        assert!((s.objective - 12.0).abs() < 0.02 * 12.0, "J = {}", s.objective);
        for (p, &t) in s.time.iter().enumerate() {
            assert!((s.state[0][p] - (3.0 * t * t - 2.0 * t.powi(3))).abs() < 2e-3, "t = {t}");
        }
        // A linear problem with a quadratic cost: one Newton step after the barrier.
        assert!(s.iterations < 25, "{} iterations", s.iterations);
    }
}

/// x' = u, min ∫ (x² + u²) dt, x(0) = 1, x(1) = 0: x* = sinh(1 − t)/sinh(1),
/// u* = −cosh(1 − t)/sinh(1), J* = coth(1) (Euler–Lagrange: x'' = x). Not polynomial, so
/// neither method is exact.
#[derive(Clone)]
struct ExponentialLq;
impl OcpFunctions for ExponentialLq {
    fn n_states(&self) -> usize {
        1
    }
    fn n_controls(&self) -> usize {
        1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], xdot: &mut [S]) {
        xdot[0] = u[0];
    }
    fn n_path_residuals(&self) -> usize {
        2
    }
    fn path_residuals<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], r: &mut [S]) {
        r[0] = x[0];
        r[1] = u[0];
    }
}

/// Errors of the exponential problem: (max state error at the collocation points, max error
/// of the interpolated state between them, objective error).
fn exponential_lq_error(method: Method, segments: usize) -> (f64, f64, f64) {
    let f = ExponentialLq;
    let mut bounds = Bounds::new(&f, 0.0, 1.0);
    bounds.initial_state = BoxBounds::fixed(&[1.0]);
    bounds.final_state = BoxBounds::fixed(&[0.0]);
    let p = OcpProblem {
        functions: f,
        bounds,
        guess: Guess::linear(0.0, 1.0, &[1.0], &[0.0], &[-1.0]),
        options: CollocationOptions { method, segments, ..Default::default() },
    };
    let s = CollocationSolver::new().solve(&p).unwrap();
    assert_eq!(s.status, SolverStatus::Solved);
    let sh = 1f64.sinh();
    let exact = |t: f64| (1.0 - t).sinh() / sh;
    let mut at_points = 0.0f64;
    for (p, &t) in s.time.iter().enumerate() {
        at_points = at_points.max((s.state[0][p] - exact(t)).abs());
    }
    let mut between = 0.0f64;
    for q in 0..=400 {
        let t = q as f64 / 400.0;
        between = between.max((s.interpolate(t).0[0] - exact(t)).abs());
    }
    (at_points, between, (s.objective - 1.0 / 1f64.tanh()).abs())
}

/// Observed orders log2(e(h)/e(h/2)) over successive grid halvings.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn trapezoid_converges_at_second_order_and_hermite_simpson_at_fourth() {
    // Trapezoid on the double integrator (state error) and on the exponential problem.
    let e: Vec<f64> = [10, 20, 40, 80].iter().map(|&k| double_integrator_error(Method::Trapezoidal, k).0).collect();
    let o = orders(&e);
    eprintln!("trapezoid, double integrator: errors {e:.3?}, orders {o:.2?}");
    assert!((o[o.len() - 1] - 2.0).abs() < 0.15, "{o:?}");
    // Both methods on the exponential problem: state at the collocation points and objective
    // converge at the method's order; the Hermite–Simpson interpolant between points at
    // third order, limited by its O(h²) control error (the control enters x' = u).
    for (method, expected, between_order) in [(Method::Trapezoidal, 2.0, 2.0), (Method::HermiteSimpson, 4.0, 3.0)] {
        let res: Vec<(f64, f64, f64)> = [10, 20, 40, 80].iter().map(|&k| exponential_lq_error(method, k)).collect();
        let (op, ob, oj) = (
            orders(&res.iter().map(|r| r.0).collect::<Vec<_>>()),
            orders(&res.iter().map(|r| r.1).collect::<Vec<_>>()),
            orders(&res.iter().map(|r| r.2).collect::<Vec<_>>()),
        );
        eprintln!("{method:?}: errors {res:.3?}; orders at points {op:.2?}, between {ob:.2?}, objective {oj:.2?}");
        for o in op.iter().chain(&oj) {
            assert!((o - expected).abs() < 0.25, "{method:?}: orders {op:?} {oj:?}");
        }
        for o in &ob {
            assert!((o - between_order).abs() < 0.25, "{method:?}: interpolant orders {ob:?}");
        }
    }
}

/// OptimTraj's pendulum demo (Kelly, OptimTraj `demo/pendulum/MAIN.m`): q'' = −k sin q − c q' + u,
/// k = 1, c = 0.1 (normalised), swing up from (0, 0) to (π, 0), min ∫ u² dt, final time free in
/// [0.5, 2.5] s, |u| ≤ 5.
#[derive(Clone)]
struct Pendulum {
    k: f64,
    c: f64,
}
impl OcpFunctions for Pendulum {
    fn n_states(&self) -> usize {
        2
    }
    fn n_controls(&self) -> usize {
        1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], xdot: &mut [S]) {
        xdot[0] = x[1];
        xdot[1] = -(x[0].sin() * self.k) - x[1] * self.c + u[0];
    }
    fn path_cost<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S]) -> S {
        u[0] * u[0]
    }
}

fn pendulum(method: Method, segments: usize) -> OcpProblem<Pendulum> {
    let f = Pendulum { k: 1.0, c: 0.1 };
    let pi = std::f64::consts::PI;
    let mut bounds = Bounds::new(&f, 0.0, 1.0);
    bounds.final_time = Interval { lower: 0.5, upper: 2.5 };
    bounds.state = BoxBounds { lower: vec![-2.0 * pi, f64::NEG_INFINITY], upper: vec![2.0 * pi, f64::INFINITY] };
    bounds.initial_state = BoxBounds::fixed(&[0.0, 0.0]);
    bounds.final_state = BoxBounds::fixed(&[pi, 0.0]);
    bounds.control = BoxBounds::uniform(1, -5.0, 5.0);
    OcpProblem {
        functions: f,
        bounds,
        guess: Guess::linear(0.0, 1.0, &[0.0, 0.0], &[pi, 0.0], &[0.0]),
        options: CollocationOptions { method, segments, ..Default::default() },
    }
}

#[test]
fn pendulum_swing_up_reaches_the_top_with_small_defects() {
    let mut objectives = Vec::new();
    for (method, segments) in [(Method::Trapezoidal, 30), (Method::Trapezoidal, 60), (Method::HermiteSimpson, 15), (Method::HermiteSimpson, 30)] {
        let s = CollocationSolver::new().solve(&pendulum(method, segments)).unwrap();
        assert_eq!(s.status, SolverStatus::Solved, "{method:?} {segments}");
        let last = s.time.len() - 1;
        assert!((s.state[0][last] - std::f64::consts::PI).abs() < 1e-6 && s.state[1][last].abs() < 1e-6);
        assert!(s.nlp.constraint_violation < 1e-6);
        let tf = s.time[last];
        eprintln!("pendulum {method:?} {segments}: J = {:.6}, tf = {tf:.4}, iterations {}, max segment error {:.2e}", s.objective, s.iterations, s.max_segment_error());
        // The dynamics error of the interpolant, integrated over the motion, is small compared
        // with the swing of π rad.
        assert!(s.segment_error.iter().sum::<f64>() < 1e-2, "{:?}", s.segment_error);
        objectives.push(s.objective);
    }
    // All four transcriptions agree on the optimal effort to within 1 %, Hermite–Simpson
    // grids to within 0.1 %.
    let reference = objectives[3];
    for j in &objectives {
        assert!((j - reference).abs() < 1e-2 * reference, "{objectives:?}");
    }
    assert!((objectives[2] - reference).abs() < 1e-3 * reference, "{objectives:?}");
}

/// Kelly (2017) Appendix E / OptimTraj `demo/cartPole/MAIN_minForce.m`: cart mass m1 = 2 kg,
/// pole mass m2 = 0.5 kg, pole length l = 0.5 m, g = 9.81 m/s²; states (x, θ, x', θ') with θ = 0
/// hanging down; move the cart 0.8 m and swing the pole up (θ = π) in 2 s, min ∫ u² dt,
/// |u| ≤ 100 N.
#[derive(Clone)]
struct CartPole {
    m1: f64,
    m2: f64,
    l: f64,
    g: f64,
}
impl OcpFunctions for CartPole {
    fn n_states(&self) -> usize {
        4
    }
    fn n_controls(&self) -> usize {
        1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], xdot: &mut [S]) {
        let (q2, dq2) = (x[1], x[3]);
        let (s, c) = (q2.sin(), q2.cos());
        let (m1, m2, l, g) = (self.m1, self.m2, self.l, self.g);
        // Kelly (2017) Eq. E.4–E.5.
        let ddq1 = (s * dq2 * dq2 * (l * m2) + u[0] + c * s * (m2 * g)) / ((-(c * c) + 1.0) * m2 + m1);
        let ddq2 = -(c * s * dq2 * dq2 * (l * m2) + u[0] * c + s * ((m1 + m2) * g)) / ((-(c * c) + 1.0) * (l * m2) + l * m1);
        xdot[0] = x[2];
        xdot[1] = x[3];
        xdot[2] = ddq1;
        xdot[3] = ddq2;
    }
    fn n_path_residuals(&self) -> usize {
        1
    }
    fn path_residuals<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], r: &mut [S]) {
        r[0] = u[0];
    }
}

fn cart_pole(method: Method, segments: usize, hessian: HessianMode) -> OcpProblem<CartPole> {
    let f = CartPole { m1: 2.0, m2: 0.5, l: 0.5, g: 9.81 };
    let pi = std::f64::consts::PI;
    let dist = 0.8;
    let mut bounds = Bounds::new(&f, 0.0, 2.0);
    bounds.state = BoxBounds {
        lower: vec![-2.0 * dist, -2.0 * pi, f64::NEG_INFINITY, f64::NEG_INFINITY],
        upper: vec![2.0 * dist, 2.0 * pi, f64::INFINITY, f64::INFINITY],
    };
    bounds.initial_state = BoxBounds::fixed(&[0.0; 4]);
    bounds.final_state = BoxBounds::fixed(&[dist, pi, 0.0, 0.0]);
    bounds.control = BoxBounds::uniform(1, -100.0, 100.0);
    OcpProblem {
        functions: f,
        bounds,
        guess: Guess::linear(0.0, 2.0, &[0.0; 4], &[dist, pi, 0.0, 0.0], &[0.0]),
        options: CollocationOptions { method, segments, hessian, ..Default::default() },
    }
}

#[test]
fn cart_pole_swing_up_reaches_the_upright_target() {
    let mut objectives = Vec::new();
    let mut errors = Vec::new();
    for (method, segments, hessian) in [
        (Method::Trapezoidal, 40, HessianMode::Exact),
        (Method::HermiteSimpson, 20, HessianMode::Exact),
        (Method::HermiteSimpson, 40, HessianMode::Exact),
    ] {
        let s = CollocationSolver::new().solve(&cart_pole(method, segments, hessian)).unwrap();
        assert_eq!(s.status, SolverStatus::Solved, "{method:?} {segments}");
        let last = s.time.len() - 1;
        assert!((s.state[0][last] - 0.8).abs() < 1e-6 && (s.state[1][last] - std::f64::consts::PI).abs() < 1e-6);
        let total_error: f64 = s.segment_error.iter().sum();
        eprintln!("cart-pole {method:?} {segments}: J = {:.4}, iterations {}, total defect error {total_error:.2e}", s.objective, s.iterations);
        objectives.push(s.objective);
        errors.push(total_error);
    }
    // The integrated dynamics error (summed over the 4 states, in m and rad) falls by about 2⁴
    // when Hermite–Simpson's grid is halved (at least 2³ here): the order is the claim, checked
    // against the method's theory. The absolute bounds have no independent source: they are
    // guard bands at about 1.5× the errors measured (0.33, 0.17, 0.019 in December 2026), kept
    // to catch a transcription that gets worse without changing its order.
    assert!(errors[0] < 0.5 && errors[1] < 0.25 && errors[2] < 0.03, "{errors:?}");
    assert!(errors[1] / errors[2] > 8.0, "{errors:?}");
    let reference = objectives[2];
    for j in &objectives {
        assert!((j - reference).abs() < 0.03 * reference, "{objectives:?}");
    }
}

/// Central-difference check of the transcription's gradient, Jacobian and Hessian.
fn check_derivatives<F: OcpFunctions>(problem: &OcpProblem<F>, perturb: f64) {
    check_derivatives_with(problem, perturb, 0.7);
}

/// [`check_derivatives`] with the objective factor σ of the Hessian `σ ∇²f + Σ λᵢ ∇²gᵢ`.
fn check_derivatives_with<F: OcpFunctions>(problem: &OcpProblem<F>, perturb: f64, sigma: f64) {
    let tr = Transcription::new(problem);
    let (n, m) = (tr.n_variables(), tr.n_constraints());
    let mut z = vec![0.0; n];
    tr.initial_point(&mut z);
    // Move off the straight-line guess so that every term is exercised.
    for (k, v) in z.iter_mut().enumerate().skip(2) {
        *v += perturb * ((k as f64) * 0.7).sin();
    }
    let h = 1e-6;
    let mut grad = vec![0.0; n];
    tr.gradient(&z, &mut grad);
    let js = tr.jacobian_structure();
    let mut jv = vec![0.0; js.len()];
    tr.jacobian_values(&z, &mut jv);
    let mut jd = vec![vec![0.0; n]; m];
    for (k, &(r, c)) in js.iter().enumerate() {
        jd[r][c] += jv[k];
    }
    // Fixed variables (fixed times, fixed boundary states) are eliminated by the solver: their
    // derivatives are never used (the sit-to-stand's seated rows switch at a fixed instant,
    // so they are not differentiable in t0).
    let (mut xl, mut xu, mut gl, mut gu) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    tr.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    let free: Vec<bool> = (0..n).map(|j| xl[j] < xu[j]).collect();
    let (mut gp, mut gm) = (vec![0.0; m], vec![0.0; m]);
    for j in (0..n).filter(|&j| free[j]) {
        let mut zp = z.clone();
        let mut zm = z.clone();
        zp[j] += h;
        zm[j] -= h;
        let fd = (tr.objective(&zp) - tr.objective(&zm)) / (2.0 * h);
        assert!((fd - grad[j]).abs() < 1e-6 * (1.0 + fd.abs()), "gradient[{j}]: {} vs {fd}", grad[j]);
        tr.constraints(&zp, &mut gp);
        tr.constraints(&zm, &mut gm);
        for i in 0..m {
            let fd = (gp[i] - gm[i]) / (2.0 * h);
            assert!((fd - jd[i][j]).abs() < 1e-6 * (1.0 + fd.abs()), "jacobian[{i}][{j}]: {} vs {fd}", jd[i][j]);
        }
    }
    // Hessian of σf + λᵀg against differences of its exact gradient.
    let lambda: Vec<f64> = (0..m).map(|i| ((i as f64) * 1.3).cos()).collect();
    let lag_grad = |z: &[f64]| -> Vec<f64> {
        let mut g = vec![0.0; n];
        tr.gradient(z, &mut g);
        g.iter_mut().for_each(|v| *v *= sigma);
        let mut jv = vec![0.0; js.len()];
        tr.jacobian_values(z, &mut jv);
        for (k, &(r, c)) in js.iter().enumerate() {
            g[c] += lambda[r] * jv[k];
        }
        g
    };
    let hs = tr.hessian_structure();
    let mut hv = vec![0.0; hs.len()];
    tr.hessian_values(&z, sigma, &lambda, &mut hv);
    let mut hd = vec![vec![0.0; n]; n];
    for (k, &(r, c)) in hs.iter().enumerate() {
        assert!(r >= c, "hessian entry ({r}, {c}) above the diagonal");
        hd[r][c] += hv[k];
    }
    for j in 0..n {
        let mut zp = z.clone();
        let mut zm = z.clone();
        zp[j] += 1e-5;
        zm[j] -= 1e-5;
        let (a, b) = (lag_grad(&zp), lag_grad(&zm));
        for i in j..n {
            if !(free[i] && free[j]) {
                continue;
            }
            let fd = (a[i] - b[i]) / 2e-5;
            assert!((fd - hd[i][j]).abs() < 1e-4 * (1.0 + fd.abs()), "hessian[{i}][{j}]: {} vs {fd}", hd[i][j]);
        }
    }
}

#[test]
fn jacobians_and_hessians_match_central_differences() {
    // Free final time (pendulum), nonlinear dynamics and residuals (cart-pole), both methods.
    for method in [Method::Trapezoidal, Method::HermiteSimpson] {
        check_derivatives(&pendulum(method, 4), 0.1);
        check_derivatives(&cart_pole(method, 3, HessianMode::Exact), 0.1);
    }
}

#[test]
fn benchmark_problem_derivatives_match_central_differences() {
    // Nonlinear least-squares residuals (inverse-dynamics torques) over 40 variables per point:
    // exercises the chunked (Dual<8>) seeding and the curvature-of-residuals Hessian terms.
    let mut p = hipspine::collocation::bench_problem(1.0, 2);
    p.options.hessian = HessianMode::Exact;
    check_derivatives(&p, 0.3);
}

#[test]
fn constraint_curvature_hessian_is_exact_where_the_cost_is_gauss_newton() {
    // HessianMode::GaussNewtonConstraints drops only the curvature of the residuals and of ℓ.
    // Cart-pole: residual u (linear), nonlinear dynamics: the mode is the exact Hessian.
    for method in [Method::Trapezoidal, Method::HermiteSimpson] {
        let mut p = cart_pole(method, 3, HessianMode::GaussNewtonConstraints);
        p.options.curvature_threshold = 0.0;
        check_derivatives(&p, 0.1);
    }
    // The pendulum (nonlinear dynamics, free final time: the T-coupling) at σ = 0, since its
    // cost is a path cost ℓ = u², whose curvature the mode drops.
    for method in [Method::Trapezoidal, Method::HermiteSimpson] {
        let mut p = pendulum(method, 4);
        p.options.hessian = HessianMode::GaussNewtonConstraints;
        p.options.curvature_threshold = 0.0;
        check_derivatives_with(&p, 0.1, 0.0);
    }
    // The sit-to-stand at σ = 0 (the cost drops out; restoration calls the Hessian so): the
    // Hessian of λᵀg, i.e. of the torque rows, COP, ground force, hip position, COM boundary
    // row, with every multiplier non-zero.
    use hipspine::sts::{build_problem, Scenario, StsSettings};
    for (name, hermite_simpson) in [("normal", false), ("fusion-S1-L5-L4", true)] {
        let sc = Scenario { segments: 8, ..Scenario::named(name).unwrap() };
        let st = StsSettings { hermite_simpson, ..Default::default() };
        let mut p = build_problem(&sc, &st).unwrap();
        p.options.hessian = HessianMode::GaussNewtonConstraints;
        p.options.curvature_threshold = 0.0;
        check_derivatives_with(&p, 0.05, 0.0);
    }
}

#[test]
fn tape_hessian_is_the_whole_lagrangian_hessian() {
    // HessianMode::ExactTape adds the residuals' and ℓ's curvature to the tape: at σ ≠ 0 it is
    // the exact Hessian, which GaussNewtonConstraints is not. The pendulum (cost ℓ = u², free
    // final time), the benchmark arm (curved inverse-dynamics residuals) and the sit-to-stand
    // (torque residuals, both methods), threshold 0 so that every row counts.
    for method in [Method::Trapezoidal, Method::HermiteSimpson] {
        let mut p = pendulum(method, 4);
        p.options.hessian = HessianMode::ExactTape;
        p.options.curvature_threshold = 0.0;
        check_derivatives(&p, 0.1);
    }
    let mut p = hipspine::collocation::bench_problem(1.0, 2);
    p.options.hessian = HessianMode::ExactTape;
    p.options.curvature_threshold = 0.0;
    check_derivatives(&p, 0.3);
    use hipspine::sts::{build_problem, Scenario, StsSettings};
    for (name, hermite_simpson) in [("normal", false), ("fusion-S1-L5-L4", true)] {
        let sc = Scenario { segments: 8, ..Scenario::named(name).unwrap() };
        let st = StsSettings { hermite_simpson, ..Default::default() };
        let mut p = build_problem(&sc, &st).unwrap();
        p.options.hessian = HessianMode::ExactTape;
        p.options.curvature_threshold = 0.0;
        check_derivatives(&p, 0.05);
    }
}

/// The dense lower-triangle Hessian of the normal sit-to-stand on 8 segments (paper's settings)
/// with `hessian` and `threshold`, at its initial point, objective factor `sigma` and multipliers
/// `scale`·cos(1.3 i); `no_boundary`: the boundary row's multiplier 0 (its curvature is added
/// whatever the multiplier).
fn sts_dense_hessian(hessian: HessianMode, threshold: f64, sigma: f64, scale: f64, no_boundary: bool) -> Vec<Vec<f64>> {
    let sc = hipspine::sts::Scenario { segments: 8, ..hipspine::sts::Scenario::named("normal").unwrap() };
    let mut p = hipspine::sts::build_problem(&sc, &Default::default()).unwrap();
    p.options.hessian = hessian;
    p.options.curvature_threshold = threshold;
    let tr = Transcription::new(&p);
    let (n, m) = (tr.n_variables(), tr.n_constraints());
    let mut z = vec![0.0; n];
    tr.initial_point(&mut z);
    let mut lambda: Vec<f64> = (0..m).map(|i| scale * ((i as f64) * 1.3).cos()).collect();
    if no_boundary {
        lambda[m - 1] = 0.0;
    }
    let hs = tr.hessian_structure();
    let mut hv = vec![0.0; hs.len()];
    tr.hessian_values(&z, sigma, &lambda, &mut hv);
    let mut dense = vec![vec![0.0; n]; n];
    for (k, &(r, c)) in hs.iter().enumerate() {
        dense[r][c] += hv[k];
    }
    dense
}

#[test]
fn constraint_curvature_hessian_is_not_exact_where_the_residuals_are_curved() {
    // The test above is not vacuous: on the sit-to-stand at σ ≠ 0 the residuals' curvature
    // is what separates the two tape modes.
    let values = |hessian: HessianMode| sts_dense_hessian(hessian, 0.0, 0.7, 1.0, false);
    let gnc = values(HessianMode::GaussNewtonConstraints);
    let full = values(HessianMode::ExactTape);
    let largest = gnc.iter().flatten().zip(full.iter().flatten()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(largest > 1e-3, "the residual curvature changes the Hessian (largest difference {largest})");
}

#[test]
fn constraint_curvature_threshold_leaves_the_gauss_newton_block_alone() {
    // With every multiplier below the threshold no row adds curvature: the values are the
    // Gauss–Newton ones on the Gauss–Newton pattern, zero elsewhere.
    let values = |hessian: HessianMode, threshold: f64| sts_dense_hessian(hessian, threshold, 1.0, 1e-3, true);
    let gn = values(HessianMode::GaussNewton, 0.0);
    let skipped = values(HessianMode::GaussNewtonConstraints, 1e9);
    let kept = values(HessianMode::GaussNewtonConstraints, 0.0);
    assert_eq!(gn, skipped);
    assert_ne!(gn, kept);
}

#[test]
fn gauss_newton_hessian_is_the_residual_outer_product() {
    // With linear dynamics and a residual cost linear in (x, u), Gauss–Newton is exact.
    check_derivatives(&double_integrator(Method::HermiteSimpson, 3, HessianMode::GaussNewton), 0.1);
}

#[test]
fn bad_problem_descriptions_are_rejected_with_the_field_named() {
    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::Exact);
    p.guess.state.pop();
    let e = CollocationSolver::new().solve(&p).unwrap_err();
    assert_eq!(e.field, "guess.state");
    assert_eq!(e.message, "has 3 rows, expected 4");

    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::Exact);
    p.guess.control[0].push(1.0);
    assert_eq!(p.validate().unwrap_err().to_string(), "`guess.control[0]`: has 3 columns, expected 2 (one per guess.time)");

    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::Exact);
    p.bounds.control.lower = vec![];
    assert_eq!(p.validate().unwrap_err().field, "bounds.control.lower");

    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::Exact);
    p.bounds.state.lower[1] = 10.0;
    assert_eq!(p.validate().unwrap_err().field, "bounds.state[1]");

    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::Exact);
    p.bounds.final_time = Interval { lower: -1.0, upper: 2.0 };
    assert_eq!(p.validate().unwrap_err().field, "bounds.final_time");

    let mut p = cart_pole(Method::Trapezoidal, 0, HessianMode::Exact);
    assert_eq!(p.validate().unwrap_err().field, "options.segments");
    p.options.segments = 10;
    p.options.nlp.tolerance = f64::NAN;
    assert_eq!(p.validate().unwrap_err().field, "options.nlp.tolerance");

    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::GaussNewtonConstraints);
    p.options.curvature_threshold = f64::NAN;
    assert_eq!(p.validate().unwrap_err().to_string(), "`options.curvature_threshold`: must be a finite number ≥ 0, got NaN");

    let mut p = cart_pole(Method::Trapezoidal, 10, HessianMode::Exact);
    p.guess.time = vec![0.0, 0.0];
    assert_eq!(p.validate().unwrap_err().field, "guess.time");
}

#[test]
fn warm_start_after_a_parameter_change_is_much_faster() {
    let mut solver = CollocationSolver::new();
    let mut p = cart_pole(Method::HermiteSimpson, 25, HessianMode::Exact);
    let base = solver.solve(&p).unwrap();
    assert_eq!(base.status, SolverStatus::Solved);
    p.functions.m2 = 0.52; // a slider move: 4 % heavier pole
    let cold = solver.solve(&p).unwrap();
    let warm = solver.solve_warm(&p, &base).unwrap();
    assert_eq!(cold.status, SolverStatus::Solved);
    assert_eq!(warm.status, SolverStatus::Solved);
    eprintln!("cart-pole: cold {} iterations, warm {} iterations", cold.iterations, warm.iterations);
    assert!((warm.objective - cold.objective).abs() < 1e-6 * cold.objective);
    assert!(warm.iterations * 2 <= cold.iterations, "warm {} vs cold {}", warm.iterations, cold.iterations);
}

#[test]
fn mesh_refinement_from_a_coarse_solution_reduces_the_error() {
    let mut solver = CollocationSolver::new();
    let coarse_problem = cart_pole(Method::HermiteSimpson, 10, HessianMode::Exact);
    let coarse = solver.solve(&coarse_problem).unwrap();
    assert_eq!(coarse.status, SolverStatus::Solved);
    let fine_problem = cart_pole(Method::HermiteSimpson, 40, HessianMode::Exact);
    let fine = solver.refine(&fine_problem, &coarse).unwrap();
    let fine_cold = solver.solve(&fine_problem).unwrap();
    assert_eq!(fine.status, SolverStatus::Solved);
    eprintln!(
        "refinement: coarse error {:.2e} → fine {:.2e}; {} iterations from the coarse solution, {} cold",
        coarse.max_segment_error(),
        fine.max_segment_error(),
        fine.iterations,
        fine_cold.iterations
    );
    assert!(fine.max_segment_error() < coarse.max_segment_error() / 20.0);
    assert!((fine.objective - fine_cold.objective).abs() < 1e-6 * fine.objective);
    // Measured with the reworked line search (issue #17): 22 iterations from the coarse
    // solution against 16 cold (17 without problem scaling, whose factors are taken at the
    // interpolated start); before it 16 ≥ the refined count. Bounded here, not claimed faster.
    assert!(fine.iterations <= 3 * fine_cold.iterations / 2, "{} vs {}", fine.iterations, fine_cold.iterations);
}

/// The double integrator with its boundary conditions written as boundary constraints, a speed
/// limit as a path constraint `v ≤ v_max`, and a soft terminal cost instead of the hard final
/// velocity: exercises every user function of [`OcpFunctions`].
#[derive(Clone)]
struct ConstrainedIntegrator {
    terminal_weight: f64,
}
impl OcpFunctions for ConstrainedIntegrator {
    fn n_states(&self) -> usize {
        2
    }
    fn n_controls(&self) -> usize {
        1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], xdot: &mut [S]) {
        xdot[0] = x[1];
        xdot[1] = u[0];
    }
    fn n_path_residuals(&self) -> usize {
        1
    }
    fn path_residuals<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], r: &mut [S]) {
        r[0] = u[0];
    }
    fn n_path_constraints(&self) -> usize {
        1
    }
    fn path_constraints<S: Scalar>(&self, _t: f64, x: &[S], _u: &[S], c: &mut [S]) {
        c[0] = x[1];
    }
    fn n_boundary_constraints(&self) -> usize {
        3
    }
    fn boundary_constraints<S: Scalar>(&self, x0: &[S], xf: &[S], c: &mut [S]) {
        c[0] = x0[0];
        c[1] = x0[1];
        c[2] = xf[0] - 1.0;
    }
    fn boundary_cost<S: Scalar>(&self, _x0: &[S], xf: &[S]) -> S {
        xf[1] * xf[1] * self.terminal_weight
    }
}

fn constrained_integrator(v_max: f64) -> OcpProblem<ConstrainedIntegrator> {
    let f = ConstrainedIntegrator { terminal_weight: 1e3 };
    let mut bounds = Bounds::new(&f, 0.0, 1.0);
    bounds.path_constraint = BoxBounds { lower: vec![f64::NEG_INFINITY], upper: vec![v_max] };
    OcpProblem {
        functions: f,
        bounds,
        guess: Guess::linear(0.0, 1.0, &[0.0, 0.0], &[1.0, 0.0], &[0.0]),
        options: CollocationOptions { method: Method::HermiteSimpson, segments: 20, ..Default::default() },
    }
}

#[test]
fn path_and_boundary_constraints_and_boundary_cost_are_honoured() {
    check_derivatives(&constrained_integrator(1.2), 0.1);
    let mut solver = CollocationSolver::new();
    // Inactive speed limit: the unconstrained optimum (peak speed 1.5 m/s at t = 0.5 s) with a
    // nearly hard terminal-velocity penalty, J ≈ 12 (Kelly 2017 §2).
    let free = solver.solve(&constrained_integrator(2.0)).unwrap();
    assert_eq!(free.status, SolverStatus::Solved);
    assert!((free.objective - 12.0).abs() < 0.05, "J = {}", free.objective);
    // Active limit v ≤ 1.2: the speed plateaus, effort rises.
    let limited = solver.solve(&constrained_integrator(1.2)).unwrap();
    assert_eq!(limited.status, SolverStatus::Solved);
    let last = limited.time.len() - 1;
    assert!(limited.state[0][0].abs() < 1e-8 && limited.state[1][0].abs() < 1e-8);
    assert!((limited.state[0][last] - 1.0).abs() < 1e-8);
    let v_peak = limited.state[1].iter().fold(f64::MIN, |a, &b| a.max(b));
    assert!(v_peak <= 1.2 + 1e-6 && v_peak > 1.2 - 1e-4, "peak speed {v_peak}");
    assert!(limited.objective > free.objective + 1.0, "{} vs {}", limited.objective, free.objective);
}

#[test]
fn progress_hook_reports_iterations_of_a_collocation_solve() {
    let mut seen = 0;
    let s = CollocationSolver::new()
        .solve_with_callback(&pendulum(Method::HermiteSimpson, 10), None, &mut |info| {
            seen += 1;
            assert!(info.objective.is_finite() && info.mu > 0.0);
            true
        })
        .unwrap();
    assert_eq!(s.status, SolverStatus::Solved);
    assert_eq!(seen, s.iterations, "one call per iteration before convergence");
}

/// The pendulum in the implicit (inverse-dynamics) form `0 = q'' + k sin q + c q' − u`.
#[derive(Clone)]
struct ImplicitPendulum(Pendulum);
impl OcpFunctions for ImplicitPendulum {
    fn n_states(&self) -> usize {
        2
    }
    fn n_controls(&self) -> usize {
        1
    }
    fn dynamics<S: Scalar>(&self, _t: f64, _x: &[S], _u: &[S], _xdot: &mut [S]) {}
    fn dynamics_form(&self) -> DynamicsForm {
        DynamicsForm::Implicit
    }
    fn implicit_dynamics<S: Scalar>(&self, _t: f64, x: &[S], xdot: &[S], u: &[S], res: &mut [S]) {
        res[0] = xdot[0] - x[1];
        res[1] = xdot[1] + x[0].sin() * self.0.k + x[1] * self.0.c - u[0];
    }
    fn path_cost<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S]) -> S {
        u[0] * u[0]
    }
}

#[test]
fn implicit_form_gives_the_explicit_solution() {
    for method in [Method::Trapezoidal, Method::HermiteSimpson] {
        let explicit = pendulum(method, 12);
        let implicit = OcpProblem {
            functions: ImplicitPendulum(explicit.functions.clone()),
            bounds: explicit.bounds.clone(),
            guess: explicit.guess.clone(),
            options: explicit.options.clone(),
        };
        check_derivatives(&implicit, 0.1);
        let mut solver = CollocationSolver::new();
        let a = solver.solve(&explicit).unwrap();
        let b = solver.solve(&implicit).unwrap();
        assert_eq!(b.status, SolverStatus::Solved, "{method:?}");
        // Same discretisation of the same dynamics: the same optimum.
        assert!((a.objective - b.objective).abs() < 1e-7 * a.objective, "{method:?}: {} vs {}", a.objective, b.objective);
        for p in 0..a.time.len() {
            assert!((a.state[0][p] - b.state[0][p]).abs() < 1e-6);
            assert!((a.state_derivative[1][p] - b.state_derivative[1][p]).abs() < 1e-5);
        }
        assert!(b.max_segment_error() < 1e-2, "{:?}", b.segment_error);
        let warm = solver.solve_warm(&implicit, &b).unwrap();
        assert_eq!(warm.status, SolverStatus::Solved);
        assert!(warm.iterations <= 3, "{}", warm.iterations);
    }
}
