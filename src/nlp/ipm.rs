//! The interior-point algorithm (Wächter & Biegler 2006, Algorithm A with the §3 safeguards):
//! the solver object, its structure cache, and the main loop. The parts live beside it, along
//! Ipopt's seams: `formulation` (slacks, bounds, evaluations), `kkt` (the KKT system, inertia
//! correction, refined solve), `linesearch` (filter acceptor, α_min, second-order corrections),
//! `barrier` (μ update), `restoration` (the feasibility-restoration phase), `convergence`
//! (optimality error and termination), `scaling` (gradient-based problem scaling).

// Index loops mirror the equations (j: internal variable, i: row).
#![allow(clippy::needless_range_loop)]

use super::barrier::{self, AdaptiveMu, BoundStep, Decision, Progress, TAU_MIN};
use super::convergence::{opt_error, Termination};
use super::formulation::{norm_1, norm_inf, push_inside, relax, Bounds, Internal, Iterate, Layout, StructureKey};
use super::kkt::{KktSystem, LdltFactor, DELTA_C_STATIC};
use super::linesearch::{tiny_step, Direction, Filter, Search};
use super::options::{IterationInfo, MuOracle, MuStrategy, Solution, SolverOptions, SolverStatus, WarmStart};
use super::restoration::{restore, RestoCache, RestoOutcome};
use super::scaling::{Scaled, Scaling};
use super::NlpProblem;
use crate::error::InputError;

const KAPPA_SIGMA: f64 = 1e10; // z safeguard κ_Σ
/// Ipopt `nlp_scaling_min_value`.
const SCALING_MIN_VALUE: f64 = 1e-8;

/// The interior-point solver. Keeps the KKT pattern and its symbolic factorisation between
/// solves of problems with the same structure (a slider move re-solves the same problem).
pub struct NlpSolver {
    options: SolverOptions,
    cache: Option<Cache>,
}

/// Everything that depends only on the problem's structure.
struct Cache {
    key: StructureKey,
    layout: Layout,
    factor: LdltFactor,
    resto: Option<RestoCache>,
}

impl NlpSolver {
    /// A solver with the given options (validated).
    pub fn new(options: SolverOptions) -> Result<NlpSolver, InputError> {
        options.validate()?;
        Ok(NlpSolver { options, cache: None })
    }
    /// The current options.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }
    /// Replaces the options (validated); the cached symbolic analysis is kept.
    pub fn set_options(&mut self, options: SolverOptions) -> Result<(), InputError> {
        options.validate()?;
        self.options = options;
        Ok(())
    }

    /// Cold start from [`NlpProblem::initial_point`].
    pub fn solve<P: NlpProblem + ?Sized>(&mut self, problem: &P) -> Solution {
        self.solve_with_callback(problem, None, &mut |_| true)
    }

    /// Warm start from a previous primal–dual point, with barrier parameter
    /// [`SolverOptions::warm_start_mu`].
    pub fn solve_warm<P: NlpProblem + ?Sized>(&mut self, problem: &P, start: &WarmStart) -> Solution {
        self.solve_with_callback(problem, Some(start), &mut |_| true)
    }

    /// The general entry point: optional warm start and a progress hook called once per
    /// iteration (restoration iterations included, flagged in [`IterationInfo::restoration`]);
    /// the hook returns `false` to stop (status [`SolverStatus::UserStop`]).
    pub fn solve_with_callback<P: NlpProblem + ?Sized>(
        &mut self,
        problem: &P,
        start: Option<&WarmStart>,
        callback: &mut dyn FnMut(&IterationInfo) -> bool,
    ) -> Solution {
        let problem: &dyn NlpProblem = &Dyn(problem);
        let n = problem.n_variables();
        let m = problem.n_constraints();
        let invalid = |msg: String| Solution {
            x: vec![f64::NAN; n],
            lambda: vec![0.0; m],
            z_l: vec![0.0; n],
            z_u: vec![0.0; n],
            objective: f64::NAN,
            status: SolverStatus::InvalidProblem(msg),
            iterations: 0,
            constraint_violation: f64::NAN,
            dual_infeasibility: f64::NAN,
            factorizations: 0,
            hessian_evaluations: 0,
            restoration_iterations: 0,
            mu_monotone_fallbacks: 0,
            mu_free_iterations: 0,
            filter_resets: 0,
            log: Vec::new(),
        };
        let (mut x_l, mut x_u, mut g_l, mut g_u) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
        problem.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
        for j in 0..n {
            if x_l[j].is_nan() || x_u[j].is_nan() || x_l[j] > x_u[j] || x_l[j] == f64::INFINITY || x_u[j] == f64::NEG_INFINITY {
                return invalid(format!("x bounds [{}, {}] of variable {j} are empty or NaN", x_l[j], x_u[j]));
            }
        }
        for i in 0..m {
            if g_l[i].is_nan() || g_u[i].is_nan() || g_l[i] > g_u[i] || g_l[i] == f64::INFINITY || g_u[i] == f64::NEG_INFINITY {
                return invalid(format!("g bounds [{}, {}] of constraint {i} are empty or NaN", g_l[i], g_u[i]));
            }
        }
        let jac = problem.jacobian_structure();
        if let Some(&(r, c)) = jac.iter().find(|&&(r, c)| r >= m || c >= n) {
            return invalid(format!("jacobian_structure entry ({r}, {c}) outside {m}×{n}"));
        }
        let hess = problem.hessian_structure();
        if let Some(&(r, c)) = hess.iter().find(|&&(r, c)| r >= n || c >= n) {
            return invalid(format!("hessian_structure entry ({r}, {c}) outside {n}×{n}"));
        }
        if let Some(ws) = start {
            if ws.x.len() != n || ws.lambda.len() != m || ws.z_l.len() != n || ws.z_u.len() != n {
                return invalid(format!(
                    "warm start has x {}, lambda {}, z_l {}, z_u {} entries, expected {n}, {m}, {n}, {n}",
                    ws.x.len(),
                    ws.lambda.len(),
                    ws.z_l.len(),
                    ws.z_u.len()
                ));
            }
        }
        let key = StructureKey::from_bounds(jac, hess, &x_l, &x_u, &g_l, &g_u);
        if self.cache.as_ref().map(|c| c.key != key).unwrap_or(true) {
            let layout = Layout::new(&key);
            let Some(factor) = LdltFactor::analyse(&layout.pattern) else {
                return invalid("symbolic factorisation of the KKT pattern failed".into());
            };
            self.cache = Some(Cache { key, layout, factor, resto: None });
        }
        let cache = self.cache.as_mut().expect("cache was just filled");

        // Gradient-based scaling at the starting point (moved inside the bounds).
        let mut x0 = match start {
            Some(ws) => ws.x.clone(),
            None => {
                let mut x0 = vec![0.0; n];
                problem.initial_point(&mut x0);
                x0
            }
        };
        for j in 0..n {
            x0[j] = x0[j].clamp(x_l[j], x_u[j]);
        }
        let scaling = if self.options.scaling_max_gradient > 0.0 {
            Scaling::gradient_based(problem, &x0, self.options.scaling_max_gradient, SCALING_MIN_VALUE)
                .unwrap_or_else(|| Scaling::identity(m))
        } else {
            Scaling::identity(m)
        };
        let mut hook = |info: &IterationInfo, _x: &[f64]| -> bool { callback(info) };
        if scaling.is_identity() {
            return run(&self.options, problem, &cache.layout, &mut cache.factor, (x_l, x_u, g_l, g_u), start, &mut hook, &scaling, Some(&mut cache.resto));
        }
        // Solve the scaled problem; multipliers move with the scaling (λ̃ = λ·s_f/s_c, z̃ = z·s_f).
        let scaled = Scaled::new(problem, &scaling);
        let (sf, sc) = (scaling.obj, &scaling.con);
        for i in 0..m {
            g_l[i] *= sc[i];
            g_u[i] *= sc[i];
        }
        let start_scaled = start.map(|ws| WarmStart {
            x: ws.x.clone(),
            lambda: ws.lambda.iter().zip(sc).map(|(l, s)| l * sf / s).collect(),
            z_l: ws.z_l.iter().map(|z| z * sf).collect(),
            z_u: ws.z_u.iter().map(|z| z * sf).collect(),
        });
        let mut sol = run(
            &self.options,
            &scaled,
            &cache.layout,
            &mut cache.factor,
            (x_l, x_u, g_l, g_u),
            start_scaled.as_ref(),
            &mut hook,
            &scaling,
            Some(&mut cache.resto),
        );
        sol.objective /= sf;
        sol.lambda.iter_mut().zip(sc).for_each(|(l, s)| *l *= s / sf);
        sol.z_l.iter_mut().for_each(|z| *z /= sf);
        sol.z_u.iter_mut().for_each(|z| *z /= sf);
        sol.dual_infeasibility /= sf;
        sol
    }
}

/// `&P` as a `dyn NlpProblem` (the loop and the restoration phase are compiled once, for
/// `dyn NlpProblem`, which lets the restoration problem be solved by the same loop).
struct Dyn<'a, P: NlpProblem + ?Sized>(&'a P);

impl<P: NlpProblem + ?Sized> NlpProblem for Dyn<'_, P> {
    fn n_variables(&self) -> usize {
        self.0.n_variables()
    }
    fn n_constraints(&self) -> usize {
        self.0.n_constraints()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        self.0.bounds(x_l, x_u, g_l, g_u)
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.0.initial_point(x)
    }
    fn objective(&self, x: &[f64]) -> f64 {
        self.0.objective(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        self.0.gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        self.0.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) {
        self.0.jacobian_values(x, vals)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.0.hessian_structure()
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) {
        self.0.hessian_values(x, obj_factor, lambda, vals)
    }
}

/// Least-squares constraint multipliers (Wächter & Biegler 2006 §3.6): y minimising
/// ‖∇f + Aᵀy − z_l + z_u‖, from `[I, Aᵀ; A, 0]`; kept only if ‖y‖∞ ≤ 1e3 (Ipopt
/// `constr_mult_init_max`), else zero.
fn least_squares_multipliers(ip: &Internal, kkt: &mut KktSystem, it: &mut Iterate, gf: &[f64], jv: &[f64], mu: f64) {
    let (nw, m) = (ip.lay.nw, ip.lay.m);
    if m == 0 {
        return;
    }
    let ones = vec![1.0; nw];
    let saved = kkt.delta_w_last;
    let mut y = vec![0.0; m];
    if kkt.factor_with_correction(None, &ones, jv, mu).is_some() {
        let mut rhs = vec![0.0; nw + m];
        for j in 0..nw {
            rhs[j] = -(gf[j] - it.zl[j] + it.zu[j]);
        }
        if let Some(sol) = kkt.solve(&rhs, DELTA_C_STATIC) {
            if norm_inf(&sol[nw..]) <= 1e3 {
                y.copy_from_slice(&sol[nw..]);
            }
        }
    }
    it.y = y;
    kkt.delta_w_last = saved;
}

/// The right-hand side of the primal–dual system at barrier parameter μ, and ∇φ_μ.
fn newton_rhs(ip: &Internal, it: &Iterate, gf: &[f64], jv: &[f64], mu: f64) -> (Vec<f64>, Vec<f64>) {
    let (nw, m) = (ip.lay.nw, ip.lay.m);
    let gphi = ip.barrier_grad(&it.pt.w, gf, mu);
    let aty = ip.at_mul(jv, &it.y);
    let mut rhs = vec![0.0; nw + m];
    for j in 0..nw {
        rhs[j] = -(gphi[j] + aty[j]);
    }
    for i in 0..m {
        rhs[nw + i] = -it.pt.c[i];
    }
    (rhs, gphi)
}

/// An oracle for μ (the adaptive strategy's free mode): called once the KKT matrix is
/// factorised, with a function that solves the primal–dual system for a given μ; returns the
/// μ for the step, or `None` if one of its solves failed.
type MuOracleFn<'a> = dyn FnMut(&mut dyn FnMut(f64) -> Option<BoundStep>) -> Option<f64> + 'a;

/// The Newton direction at `it` for barrier parameter μ, or for the μ the `oracle` chooses
/// with the factorised matrix (the matrix does not depend on μ); returns the direction, δ_w
/// and the μ used. `None` if the KKT system could not be factorised or solved reliably even
/// with perturbation.
#[allow(clippy::too_many_arguments)]
fn direction(
    ip: &Internal,
    kkt: &mut KktSystem,
    it: &Iterate,
    gf: &[f64],
    jv: &[f64],
    hv: &[f64],
    mu: f64,
    mut oracle: Option<&mut MuOracleFn>,
) -> Option<(Direction, f64, f64)> {
    let nw = ip.lay.nw;
    let mut sigma = vec![0.0; nw];
    for j in 0..nw {
        if ip.has_l[j] {
            sigma[j] += it.zl[j] / (it.pt.w[j] - ip.lw[j]);
        }
        if ip.has_u[j] {
            sigma[j] += it.zu[j] / (ip.uw[j] - it.pt.w[j]);
        }
    }
    // A solve that cannot be trusted (residual check) perturbs the matrix and tries again.
    for _ in 0..4 {
        let (delta_w, delta_c) = kkt.factor_with_correction(Some(hv), &sigma, jv, mu)?;
        // The oracle's solves, by μ: the system is affine in μ, so two of them give the step
        // for any μ without another solve.
        let mut probes: Vec<(f64, Vec<f64>)> = Vec::new();
        let mu = match oracle.as_deref_mut() {
            None => mu,
            Some(o) => {
                let mut probe = |m: f64| -> Option<BoundStep> {
                    let (rhs, _) = newton_rhs(ip, it, gf, jv, m);
                    let sol = kkt.solve(&rhs, delta_c)?;
                    let dw = sol[..nw].to_vec();
                    let (dzl, dzu) = bound_multiplier_step(ip, it, &dw, m);
                    probes.push((m, sol));
                    Some(BoundStep { dw, dzl, dzu })
                };
                match o(&mut probe) {
                    Some(m) => m,
                    None => {
                        kkt.force_perturbation = true;
                        continue;
                    }
                }
            }
        };
        let (rhs, gphi) = newton_rhs(ip, it, gf, jv, mu);
        let sol = match probes.as_slice() {
            [(ma, sa), (mb, sb), ..] if ma != mb => {
                let t = (mu - ma) / (mb - ma);
                sa.iter().zip(sb).map(|(a, b)| a + t * (b - a)).collect()
            }
            _ => match kkt.solve(&rhs, delta_c) {
                Some(sol) => sol,
                None => {
                    kkt.force_perturbation = true;
                    continue;
                }
            },
        };
        let dw = sol[..nw].to_vec();
        let dy = sol[nw..].to_vec();
        let (dzl, dzu) = bound_multiplier_step(ip, it, &dw, mu);
        let slope = gphi.iter().zip(&dw).map(|(a, b)| a * b).sum();
        return Some((Direction { dw, dy, dzl, dzu, rhs, delta_c, slope }, delta_w, mu));
    }
    None
}

/// What the adaptive μ rule needs of the iterate: its [`Progress`], the number of bounds, and
/// ‖dual‖₂², ‖c‖₂² (for the quality function).
fn adaptive_progress(ip: &Internal, it: &Iterate, gf: &[f64], jv: &[f64], nlp_error: f64) -> (Progress, usize, f64, f64) {
    let nw = ip.lay.nw;
    let aty = ip.at_mul(jv, &it.y);
    let (mut dual_sq, mut compl_sq, mut compl_sum, mut n_b) = (0.0, 0.0, 0.0, 0usize);
    for j in 0..nw {
        dual_sq += (gf[j] + aty[j] - it.zl[j] + it.zu[j]).powi(2);
        if ip.has_l[j] {
            let v = it.zl[j] * (it.pt.w[j] - ip.lw[j]);
            compl_sq += v * v;
            compl_sum += v;
            n_b += 1;
        }
        if ip.has_u[j] {
            let v = it.zu[j] * (ip.uw[j] - it.pt.w[j]);
            compl_sq += v * v;
            compl_sum += v;
            n_b += 1;
        }
    }
    let primal_sq: f64 = it.pt.c.iter().map(|c| c * c).sum();
    let mut kkt = dual_sq / nw.max(1) as f64;
    if ip.lay.m > 0 {
        kkt += primal_sq / ip.lay.m as f64;
    }
    if n_b > 0 {
        kkt += compl_sq / n_b as f64;
    }
    let progress = Progress {
        kkt,
        f: it.pt.f,
        theta: norm_1(&it.pt.c),
        nlp_error,
        avg_compl: (n_b > 0).then(|| compl_sum / n_b as f64),
    };
    (progress, n_b, dual_sq, primal_sq)
}

/// Δz from Δw (the eliminated rows of the primal–dual system).
fn bound_multiplier_step(ip: &Internal, it: &Iterate, dw: &[f64], mu: f64) -> (Vec<f64>, Vec<f64>) {
    let nw = ip.lay.nw;
    let mut dzl = vec![0.0; nw];
    let mut dzu = vec![0.0; nw];
    for j in 0..nw {
        if ip.has_l[j] {
            let s = it.pt.w[j] - ip.lw[j];
            dzl[j] = (mu - it.zl[j] * s - it.zl[j] * dw[j]) / s;
        }
        if ip.has_u[j] {
            let s = ip.uw[j] - it.pt.w[j];
            dzu[j] = (mu - it.zu[j] * s + it.zu[j] * dw[j]) / s;
        }
    }
    (dzl, dzu)
}

/// Largest step in z by the fraction-to-the-boundary rule.
fn dual_step(it: &Iterate, dzl: &[f64], dzu: &[f64], tau: f64) -> f64 {
    barrier::dual_step(&it.zl, &it.zu, dzl, dzu, tau)
}

/// The watchdog's checkpoint (Ipopt `watchdog_shortened_iter_trigger`).
struct Watchdog {
    checkpoint: Iterate,
    gf: Vec<f64>,
    jv: Vec<f64>,
    theta: f64,
    phi: f64,
    slope: f64,
    alpha: f64,
    trials: usize,
}

/// The main loop on the internal formulation of `problem` (already scaled). `resto` is the
/// restoration problem's structure cache, `None` inside a restoration (no nested one: a failed
/// line search there ends with [`SolverStatus::RestorationFailed`]). `hook` sees each iterate's
/// progress and x.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    opt: &SolverOptions,
    problem: &dyn NlpProblem,
    lay: &Layout,
    factor: &mut LdltFactor,
    bounds: Bounds,
    start: Option<&WarmStart>,
    hook: &mut dyn FnMut(&IterationInfo, &[f64]) -> bool,
    scaling: &Scaling,
    mut resto: Option<&mut Option<RestoCache>>,
) -> Solution {
    let (x_l, x_u, g_l, g_u) = bounds;
    let (n, m, nw, nf) = (lay.n, lay.m, lay.nw, lay.nf());
    let mut log = Vec::new();

    // Internal bounds on w = (free x, slacks), relaxed.
    let (mut lw, mut uw) = (vec![f64::NEG_INFINITY; nw], vec![f64::INFINITY; nw]);
    for (k, &j) in lay.free.iter().enumerate() {
        lw[k] = x_l[j];
        uw[k] = x_u[j];
    }
    for (s, &r) in lay.row_of_slack.iter().enumerate() {
        lw[nf + s] = g_l[r];
        uw[nf + s] = g_u[r];
    }
    let has_l: Vec<bool> = lw.iter().map(|v| v.is_finite()).collect();
    let has_u: Vec<bool> = uw.iter().map(|v| v.is_finite()).collect();
    for j in 0..nw {
        if has_l[j] {
            lw[j] = relax(lw[j], opt.bound_relax_factor, false);
        }
        if has_u[j] {
            uw[j] = relax(uw[j], opt.bound_relax_factor, true);
        }
    }
    let mut x_fixed = vec![0.0; n];
    for j in 0..n {
        if x_l[j] == x_u[j] {
            x_fixed[j] = x_l[j];
        }
    }
    let g_eq: Vec<f64> = (0..m).map(|i| if lay.slack_of_row[i] == usize::MAX { g_l[i] } else { 0.0 }).collect();
    let ip = Internal { p: problem, lay, x_fixed, g_eq, lw, uw, has_l, has_u, g_l, g_u, con_scale: scaling.con.clone() };

    // Starting point.
    let warm = start.is_some();
    let push = if warm { opt.warm_start_bound_push } else { 1e-2 };
    let x0 = match start {
        Some(ws) => ws.x.clone(),
        None => {
            let mut x0 = vec![0.0; n];
            problem.initial_point(&mut x0);
            x0
        }
    };
    let mut w0 = vec![0.0; nw];
    for (k, &j) in lay.free.iter().enumerate() {
        w0[k] = push_inside(x0[j], ip.lw[k], ip.uw[k], ip.has_l[k], ip.has_u[k], push);
    }
    let mut mu = if warm { opt.warm_start_mu } else { opt.mu_init };
    let numerical = |it_count: usize, log: Vec<String>| Solution {
        x: x0.clone(),
        lambda: vec![0.0; m],
        z_l: vec![0.0; n],
        z_u: vec![0.0; n],
        objective: f64::NAN,
        status: SolverStatus::NumericalError,
        iterations: it_count,
        constraint_violation: f64::NAN,
        dual_infeasibility: f64::NAN,
        factorizations: 0,
        hessian_evaluations: 0,
        restoration_iterations: 0,
        mu_monotone_fallbacks: 0,
        mu_free_iterations: 0,
        filter_resets: 0,
        log,
    };
    {
        let x = ip.full_x(&w0);
        let mut g = vec![0.0; m];
        problem.constraints(&x, &mut g);
        if g.iter().any(|v| !v.is_finite()) {
            return numerical(0, vec!["constraints not finite at the starting point".into()]);
        }
        for (s, &r) in lay.row_of_slack.iter().enumerate() {
            let k = nf + s;
            w0[k] = push_inside(g[r], ip.lw[k], ip.uw[k], ip.has_l[k], ip.has_u[k], push);
        }
    }
    let Some(pt0) = ip.eval(&w0) else {
        return numerical(0, vec!["objective or constraints not finite at the starting point".into()]);
    };
    let mut kkt = KktSystem::new(lay, factor, opt.max_refinement_steps);
    kkt.exact_refinement = opt.exact_refinement;
    let (mut zl, mut zu) = (vec![0.0; nw], vec![0.0; nw]);
    let mut y = vec![0.0; m];
    match start {
        Some(ws) => {
            y.copy_from_slice(&ws.lambda);
            for (k, &j) in lay.free.iter().enumerate() {
                if ip.has_l[k] {
                    zl[k] = ws.z_l[j].max(0.01 * mu / (w0[k] - ip.lw[k]));
                }
                if ip.has_u[k] {
                    zu[k] = ws.z_u[j].max(0.01 * mu / (ip.uw[k] - w0[k]));
                }
            }
            for (s, &r) in lay.row_of_slack.iter().enumerate() {
                let k = nf + s;
                if ip.has_l[k] {
                    zl[k] = (-y[r]).max(0.01 * mu / (w0[k] - ip.lw[k]));
                }
                if ip.has_u[k] {
                    zu[k] = y[r].max(0.01 * mu / (ip.uw[k] - w0[k]));
                }
            }
        }
        None => {
            for j in 0..nw {
                zl[j] = if ip.has_l[j] { 1.0 } else { 0.0 };
                zu[j] = if ip.has_u[j] { 1.0 } else { 0.0 };
            }
        }
    }
    let mut it = Iterate { pt: pt0, y, zl, zu };
    let Some(mut gf) = ip.grad(&it.pt) else {
        return numerical(0, vec!["gradient not finite at the starting point".into()]);
    };
    let Some(mut jv) = ip.jac(&it.pt) else {
        return numerical(0, vec!["Jacobian not finite at the starting point".into()]);
    };
    if !warm && opt.least_squares_multipliers {
        least_squares_multipliers(&ip, &mut kkt, &mut it, &gf, &jv, mu);
    }

    let theta0 = norm_1(&it.pt.c);
    let theta_max = 1e4 * theta0.max(1.0);
    let theta_min = 1e-4 * theta0.max(1.0);
    let mut filter = Filter::default();
    let mut filter_resets = 0usize;
    let mut tau = TAU_MIN.max(1.0 - mu);
    // μ_min: tol/10, and low enough that the unscaled complementarity μ/s_f can meet
    // `compl_tolerance` when the objective is scaled down.
    let mu_min = opt.tolerance.min(opt.compl_tolerance * scaling.obj) / 10.0;
    let mut iter = 0usize;
    let mut resto_iters = 0usize;
    let mut last_alpha = 0.0;
    let mut last_delta_w = 0.0;
    let mut hv = vec![0.0; lay.hess.len()];
    // Iterations since `hv` was evaluated (`SolverOptions::hessian_reuse`); MAX: evaluate next.
    let mut hessian_age = usize::MAX;
    let mut hessian_evaluations = 0usize;
    let mut term = Termination::default();
    let mut shortened = 0usize;
    let mut watchdog: Option<Watchdog> = None;
    let mut watchdog_reverted = false;
    let mut adaptive = (opt.mu_strategy == MuStrategy::Adaptive).then(|| AdaptiveMu::new(&opt.adaptive_mu));
    // Adaptive strategy: whether the last step was negligible, whether μ came from the oracle.
    let mut last_tiny = false;
    let mut mu_free = false;
    let mut free_iterations = 0usize;
    let status;

    loop {
        let err = opt_error(&ip, &it, &gf, &jv, 0.0);
        let violation = ip.violation(&it.pt);
        if opt.print_level >= 1 {
            log.push(format!(
                "{iter:4} f={:+.8e} inf_pr={:.2e} inf_du={:.2e} mu={:.1e} alpha={:.2e} dw={:.1e}{}{}",
                it.pt.f,
                err.primal,
                err.dual,
                mu,
                last_alpha,
                last_delta_w,
                if watchdog.is_some() { " w" } else { "" },
                match (&adaptive, mu_free) {
                    (None, _) => "",
                    (Some(_), true) => " free",
                    (Some(_), false) => " mono",
                }
            ));
        }
        let info = IterationInfo {
            iteration: iter,
            objective: it.pt.f,
            constraint_violation: err.primal,
            dual_infeasibility: err.dual,
            mu,
            step: last_alpha,
            regularization: last_delta_w,
            restoration: false,
            mu_free_mode: mu_free,
        };
        if let Some(s) = term.check(opt, &err, violation, scaling.obj) {
            status = s;
            break;
        }
        if !hook(&info, &it.pt.x) {
            status = SolverStatus::UserStop;
            break;
        }
        if iter >= opt.max_iterations {
            status = SolverStatus::MaxIterations;
            break;
        }
        // Barrier update (frozen while the watchdog runs: its reference φ is at this μ). The
        // adaptive strategy's free mode leaves μ to the oracle below.
        let mut free_mode: Option<(f64, f64, Progress, usize, f64, f64)> = None;
        if watchdog.is_none() {
            let e_mu = |mu: f64| opt_error(&ip, &it, &gf, &jv, mu).total;
            let new_mu = match adaptive.as_mut() {
                None => barrier::monotone_update(mu, mu_min, e_mu),
                Some(ad) => {
                    let (progress, n_b, dual_sq, primal_sq) = adaptive_progress(&ip, &it, &gf, &jv, err.total);
                    match ad.decide(&progress, last_tiny, mu, mu_min, e_mu) {
                        Decision::Fixed { mu: new, reset } => {
                            if reset {
                                filter.clear();
                                tau = TAU_MIN.max(1.0 - new);
                            }
                            mu_free = false;
                            new
                        }
                        Decision::Free { tau, mu_max } => {
                            free_mode = Some((tau, mu_max, progress, n_b, dual_sq, primal_sq));
                            mu
                        }
                    }
                }
            };
            if new_mu != mu {
                mu = new_mu;
                tau = TAU_MIN.max(1.0 - mu);
                filter.clear();
            }
        }
        iter += 1;

        // Newton direction.
        if hessian_age >= opt.hessian_reuse {
            problem.hessian_values(&it.pt.x, 1.0, &it.y, &mut hv);
            hessian_evaluations += 1;
            if hv.iter().any(|v| !v.is_finite()) {
                status = SolverStatus::NumericalError;
                break;
            }
            hessian_age = 0;
        }
        hessian_age += 1;
        // `hv` was evaluated at an earlier iterate (`hessian_reuse` > 1): a failure below is
        // retried with a fresh Hessian before it counts.
        let stale = hessian_age > 1;
        let found = match free_mode.as_ref() {
            None => direction(&ip, &mut kkt, &it, &gf, &jv, &hv, mu, None),
            Some(&(tau_free, mu_max, ref progress, n_b, dual_sq, primal_sq)) => {
                let ad = adaptive.as_ref().expect("free mode is adaptive");
                let (kind, (s_min, s_max), steps) = (ad.oracle(), ad.sigma_range(), ad.max_section_steps());
                let avg = progress.avg_compl.expect("free mode has bounds");
                let (w, zl, zu) = (&it.pt.w, &it.zl, &it.zu);
                let ipr = &ip;
                let mut oracle = |solve: &mut dyn FnMut(f64) -> Option<BoundStep>| -> Option<f64> {
                    let aff = solve(0.0)?;
                    let raw = match kind {
                        MuOracle::Probing => barrier::probing_mu(ipr, w, zl, zu, &aff, avg, n_b, s_max),
                        MuOracle::QualityFunction => {
                            let at_avg = solve(avg)?;
                            let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<f64>>();
                            let cen = BoundStep {
                                dw: diff(&at_avg.dw, &aff.dw),
                                dzl: diff(&at_avg.dzl, &aff.dzl),
                                dzu: diff(&at_avg.dzu, &aff.dzu),
                            };
                            let range = (s_min.max(mu_min / avg), s_max.min(mu_max / avg));
                            barrier::quality_function_mu(ipr, w, zl, zu, &aff, &cen, tau_free, dual_sq, primal_sq, avg, n_b, range, steps)
                        }
                    };
                    Some(if raw.is_finite() { raw.clamp(mu_min, mu_max) } else { mu_min.max(mu.min(mu_max)) })
                };
                let found = direction(&ip, &mut kkt, &it, &gf, &jv, &hv, mu, Some(&mut oracle));
                if let Some((_, _, new_mu)) = found.as_ref() {
                    mu = *new_mu;
                    tau = tau_free;
                    filter.clear();
                    mu_free = true;
                    free_iterations += 1;
                }
                found
            }
        };
        let Some((d, delta_w, _)) = found else {
            if stale {
                hessian_age = usize::MAX;
                continue;
            }
            status = SolverStatus::NumericalError;
            break;
        };
        last_delta_w = delta_w;
        let alpha_max = ip.max_step(&it.pt.w, &d.dw, tau);
        let alpha_z = dual_step(&it, &d.dzl, &d.dzu, tau);
        let theta = norm_1(&it.pt.c);
        let phi = ip.barrier(&it.pt, mu);
        let search = Search {
            theta,
            phi,
            theta_min,
            theta_max,
            mu,
            tau,
            filter: &filter,
            second_order_correction: opt.second_order_correction,
            max_soc: opt.max_soc,
            backtrack_to_tiny_steps: opt.backtrack_to_tiny_steps,
        };

        // Watchdog (Ipopt's): after `watchdog_trigger` shortened steps in a row, this point and
        // its direction become the checkpoint; full steps are then taken without the filter
        // test, kept if one of them is acceptable against the checkpoint, and otherwise the
        // iteration goes back to the checkpoint after `watchdog_trial_iterations` of them.
        if watchdog.is_none() && opt.watchdog_trigger > 0 && shortened >= opt.watchdog_trigger {
            shortened = 0;
            watchdog = Some(Watchdog {
                checkpoint: it.clone(),
                gf: gf.clone(),
                jv: jv.clone(),
                theta,
                phi,
                slope: d.slope,
                alpha: alpha_max,
                trials: 0,
            });
        }
        if let Some(wd) = watchdog.as_mut() {
            let wt: Vec<f64> = it.pt.w.iter().zip(&d.dw).map(|(a, b)| a + alpha_max * b).collect();
            let trial = ip.eval(&wt);
            let reference = Search { theta: wd.theta, phi: wd.phi, ..search };
            let ok = if wd.trials == 0 {
                None // the checkpoint's own step: taken regardless
            } else {
                trial.as_ref().and_then(|pt| reference.test(norm_1(&pt.c), ip.barrier(pt, mu), wd.alpha, wd.slope))
            };
            wd.trials += 1;
            let (wd_theta, wd_phi, trials) = (wd.theta, wd.phi, wd.trials);
            match (trial, ok) {
                (Some(pt), Some(f_type)) => {
                    if !f_type {
                        filter.augment(wd_theta, wd_phi);
                    }
                    watchdog = None;
                    if !take_step(&ip, &mut it, &mut gf, &mut jv, pt, alpha_max, &d, alpha_z, None, true) {
                        status = SolverStatus::NumericalError;
                        break;
                    }
                }
                (Some(pt), None) if trials <= opt.watchdog_trial_iterations => {
                    if !take_step(&ip, &mut it, &mut gf, &mut jv, pt, alpha_max, &d, alpha_z, None, true) {
                        status = SolverStatus::NumericalError;
                        break;
                    }
                }
                _ => {
                    // Back to the checkpoint; the next iteration searches its direction again.
                    let wd = watchdog.take().expect("in watchdog");
                    it = wd.checkpoint;
                    gf = wd.gf;
                    jv = wd.jv;
                    last_alpha = 0.0;
                    watchdog_reverted = true;
                    hessian_age = usize::MAX;
                    continue;
                }
            }
            last_alpha = alpha_max;
            safeguard_z(&ip, &mut it, mu);
            continue;
        }

        last_tiny = tiny_step(&it.pt.w, &d.dw);
        // (accepted point, whether the line search ran and its last rejection was the filter's)
        let (accepted, by_filter) = if last_tiny {
            let wt: Vec<f64> = it.pt.w.iter().zip(&d.dw).map(|(a, b)| a + alpha_max * b).collect();
            (ip.eval(&wt).map(|pt| super::linesearch::Accepted { pt, alpha: alpha_max, f_type: true, soc: None }), None)
        } else {
            let (acc, by_filter) = search.run(&ip, &mut kkt, &it, &d, alpha_max);
            (acc, Some(by_filter))
        };
        match accepted {
            Some(acc) => {
                // Ipopt's filter reset, at the acceptance (before this iterate's own entry goes
                // in): the last rejected trial was the filter's in `filter_reset_trigger`
                // consecutive line searches; a tiny step, which skips the search, counts neither way
                if let (Some(by_filter), true) = (by_filter, filter_resets < opt.max_filter_resets) {
                    if filter.count_search(by_filter, opt.filter_reset_trigger) {
                        filter_resets += 1;
                    }
                }
                if !acc.f_type {
                    filter.augment(theta, phi);
                }
                // A step shortened by the line search counts towards the watchdog (not after a
                // reverted watchdog: that search is the one the watchdog deferred).
                shortened = if acc.alpha < alpha_max && !watchdog_reverted { shortened + 1 } else { 0 };
                if acc.alpha < alpha_max || acc.soc.is_some() {
                    // the model did not give a full step: a reused Hessian is not kept on
                    hessian_age = usize::MAX;
                }
                watchdog_reverted = false;
                if !take_step(&ip, &mut it, &mut gf, &mut jv, acc.pt, acc.alpha, &d, alpha_z, acc.soc, opt.soc_corrected_multipliers) {
                    status = SolverStatus::NumericalError;
                    break;
                }
                last_alpha = acc.alpha;
            }
            None if stale => {
                // no acceptable step along a reused Hessian's direction: a fresh one first
                hessian_age = usize::MAX;
                last_alpha = 0.0;
                continue;
            }
            None => {
                let Some(resto) = resto.as_deref_mut() else {
                    status = SolverStatus::RestorationFailed;
                    break;
                };
                filter.augment(theta, phi);
                let outcome = restore(&ip, &mut it, mu, &filter, opt, &mut iter, &mut resto_iters, resto, hook);
                match outcome {
                    RestoOutcome::Returned { reset_filter } => {
                        if reset_filter {
                            filter.clear();
                        }
                    }
                    RestoOutcome::Infeasible => {
                        status = SolverStatus::Infeasible;
                        break;
                    }
                    RestoOutcome::MaxIterations => {
                        status = SolverStatus::MaxIterations;
                        break;
                    }
                    RestoOutcome::UserStop => {
                        status = SolverStatus::UserStop;
                        break;
                    }
                    RestoOutcome::Failed => {
                        status = if term.last_acceptable { SolverStatus::Acceptable } else { SolverStatus::RestorationFailed };
                        break;
                    }
                }
                let (Some(gf_t), Some(jv_t)) = (ip.grad(&it.pt), ip.jac(&it.pt)) else {
                    status = SolverStatus::NumericalError;
                    break;
                };
                gf = gf_t;
                jv = jv_t;
                least_squares_multipliers(&ip, &mut kkt, &mut it, &gf, &jv, mu);
                shortened = 0;
                last_alpha = 0.0;
                hessian_age = usize::MAX;
                continue;
            }
        }
        safeguard_z(&ip, &mut it, mu);
    }

    // Report in the original variables.
    let aty = ip.at_mul(&jv, &it.y);
    let mut z_l = vec![0.0; n];
    let mut z_u = vec![0.0; n];
    let mut dual_inf: f64 = 0.0;
    for (k, &j) in lay.free.iter().enumerate() {
        z_l[j] = it.zl[k];
        z_u[j] = it.zu[k];
        dual_inf = dual_inf.max((gf[k] + aty[k] - it.zl[k] + it.zu[k]).abs());
    }
    // Fixed variables: their bound multiplier is the stationarity residual.
    if lay.free.len() < n {
        let mut gx = vec![0.0; n];
        problem.gradient(&it.pt.x, &mut gx);
        let mut r = gx;
        for (k, &(row, col)) in lay.jac.iter().enumerate() {
            if lay.reduced[col] == usize::MAX {
                r[col] += jv[k] * it.y[row];
            }
        }
        for j in 0..n {
            if lay.reduced[j] == usize::MAX {
                z_l[j] = r[j].max(0.0);
                z_u[j] = (-r[j]).max(0.0);
            }
        }
    }
    Solution {
        x: it.pt.x.clone(),
        lambda: it.y.clone(),
        z_l,
        z_u,
        objective: it.pt.f,
        status,
        iterations: iter,
        constraint_violation: ip.violation(&it.pt),
        dual_infeasibility: dual_inf,
        factorizations: kkt.factorizations,
        hessian_evaluations,
        restoration_iterations: resto_iters,
        mu_monotone_fallbacks: adaptive.as_ref().map(|a| a.fallbacks).unwrap_or(0),
        mu_free_iterations: free_iterations,
        filter_resets,
        log,
    }
}

/// Moves the iterate to the accepted point: primal from `pt`, λ by α (or by the corrected
/// direction's step), z by α_z. `false` if the new derivatives are not finite.
#[allow(clippy::too_many_arguments)]
fn take_step(
    ip: &Internal,
    it: &mut Iterate,
    gf: &mut Vec<f64>,
    jv: &mut Vec<f64>,
    pt: super::formulation::Point,
    alpha: f64,
    d: &Direction,
    alpha_z: f64,
    soc: Option<(Vec<f64>, Vec<f64>, f64)>,
    corrected_multipliers: bool,
) -> bool {
    let (Some(gf_t), Some(jv_t)) = (ip.grad(&pt), ip.jac(&pt)) else { return false };
    match soc {
        None => {
            for i in 0..it.y.len() {
                it.y[i] += alpha * d.dy[i];
            }
        }
        Some(_) if !corrected_multipliers => {
            for i in 0..it.y.len() {
                it.y[i] += alpha * d.dy[i];
            }
        }
        Some((_, dy_soc, a_soc)) => {
            for i in 0..it.y.len() {
                it.y[i] += a_soc * dy_soc[i];
            }
        }
    }
    for j in 0..it.zl.len() {
        it.zl[j] += alpha_z * d.dzl[j];
        it.zu[j] += alpha_z * d.dzu[j];
    }
    it.pt = pt;
    *gf = gf_t;
    *jv = jv_t;
    true
}

/// The z safeguard of Eq. (16): z within [μ/(κ_Σ s), κ_Σ μ/s].
fn safeguard_z(ip: &Internal, it: &mut Iterate, mu: f64) {
    for j in 0..ip.lay.nw {
        if ip.has_l[j] {
            let s = it.pt.w[j] - ip.lw[j];
            it.zl[j] = it.zl[j].clamp(mu / (KAPPA_SIGMA * s), KAPPA_SIGMA * mu / s);
        }
        if ip.has_u[j] {
            let s = ip.uw[j] - it.pt.w[j];
            it.zu[j] = it.zu[j].clamp(mu / (KAPPA_SIGMA * s), KAPPA_SIGMA * mu / s);
        }
    }
}
