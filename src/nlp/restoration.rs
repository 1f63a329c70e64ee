//! The feasibility-restoration phase (Wächter & Biegler 2006 §3.3, Eq. 29–33): when the filter
//! line search finds no acceptable step, the solver minimises the ℓ1 constraint violation
//! close to the current point,
//!
//! ```text
//!   min_{w, p, n}  ρ Σᵢ (pᵢ + nᵢ) + ζ/2 ‖D_R (w − w_R)‖²
//!   s.t.           c(w) − p + n = 0,   p, n ≥ 0,   w within its bounds,
//! ```
//!
//! with ρ = 1000 (Ipopt `resto_penalty_parameter`), ζ = √μ_R, D_R = diag(min(1, 1/|w_R|)) and
//! its own barrier parameter μ_R = max(μ, ‖c(w_R)‖∞). It is solved by this same interior-point
//! method (its own filter, μ updates, line search and KKT system), started at w_R with p, n from
//! Eq. (33) and λ = 0. It returns to the original problem as soon as an iterate has
//! θ(w) ≤ κ_resto θ(w_R) (κ_resto = 0.9) and is acceptable to the original filter.
//! If instead the restoration problem converges while ‖c‖ is still above
//! [`SolverOptions::constraint_tolerance`], the problem is locally infeasible.

use super::formulation::{norm_1, Internal, Iterate, Layout, StructureKey};
use super::kkt::LdltFactor;
use super::linesearch::Filter;
use super::options::{IterationInfo, SolverOptions, SolverStatus, WarmStart};
use super::scaling::Scaling;
use super::NlpProblem;

const RHO: f64 = 1000.0;
const KAPPA_RESTO: f64 = 0.9;
/// Bound multipliers larger than this after restoration are reset to 1 (Ipopt
/// `bound_mult_reset_threshold`).
const BOUND_MULT_RESET: f64 = 1e3;

/// The restoration problem's KKT structure, kept between restorations of one problem.
pub(crate) struct RestoCache {
    pub layout: Layout,
    pub factor: LdltFactor,
}

/// The restoration problem over v = (w, p, n).
struct RestoNlp<'a, 'b> {
    ip: &'a Internal<'b>,
    w_r: Vec<f64>,
    d2: Vec<f64>,
    zeta: f64,
    jac: Vec<(usize, usize)>,
    /// For each outer Jacobian entry: its index among the restoration problem's entries.
    jac_map: Vec<usize>,
    hess: Vec<(usize, usize)>,
    hess_map: Vec<usize>,
}

impl<'a, 'b> RestoNlp<'a, 'b> {
    fn new(ip: &'a Internal<'b>, w_r: Vec<f64>, zeta: f64) -> RestoNlp<'a, 'b> {
        let lay = ip.lay;
        let (nw, m, nf) = (lay.nw, lay.m, lay.nf());
        let mut jac = Vec::new();
        let mut jac_map = vec![usize::MAX; lay.jac.len()];
        for (k, &(r, c)) in lay.jac.iter().enumerate() {
            let cr = lay.reduced[c];
            if cr != usize::MAX {
                jac_map[k] = jac.len();
                jac.push((r, cr));
            }
        }
        for (s, &r) in lay.row_of_slack.iter().enumerate() {
            jac.push((r, nf + s));
        }
        for i in 0..m {
            jac.push((i, nw + i));
            jac.push((i, nw + m + i));
        }
        let mut hess = Vec::new();
        let mut hess_map = vec![usize::MAX; lay.hess.len()];
        for (k, &(r, c)) in lay.hess.iter().enumerate() {
            let (rr, cr) = (lay.reduced[r], lay.reduced[c]);
            if rr != usize::MAX && cr != usize::MAX {
                hess_map[k] = hess.len();
                hess.push((rr.max(cr), rr.min(cr)));
            }
        }
        for j in 0..nw {
            hess.push((j, j));
        }
        let d2 = w_r.iter().map(|v| (1.0 / v.abs().max(1.0)).powi(2)).collect();
        RestoNlp { ip, w_r, d2, zeta, jac, jac_map, hess, hess_map }
    }
    fn nw(&self) -> usize {
        self.ip.lay.nw
    }
    fn key(&self) -> StructureKey {
        let nv = self.nw() + 2 * self.ip.lay.m;
        StructureKey {
            n: nv,
            m: self.ip.lay.m,
            jac: self.jac.clone(),
            hess: self.hess.clone(),
            fixed: vec![false; nv],
            inequality: vec![false; self.ip.lay.m],
        }
    }
}

impl NlpProblem for RestoNlp<'_, '_> {
    fn n_variables(&self) -> usize {
        self.nw() + 2 * self.ip.lay.m
    }
    fn n_constraints(&self) -> usize {
        self.ip.lay.m
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        let nw = self.nw();
        for j in 0..nw {
            x_l[j] = if self.ip.has_l[j] { self.ip.lw[j] } else { f64::NEG_INFINITY };
            x_u[j] = if self.ip.has_u[j] { self.ip.uw[j] } else { f64::INFINITY };
        }
        x_l[nw..].fill(0.0);
        x_u[nw..].fill(f64::INFINITY);
        g_l.fill(0.0);
        g_u.fill(0.0);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.fill(0.0); // not used: the restoration is always warm-started
    }
    fn objective(&self, v: &[f64]) -> f64 {
        let nw = self.nw();
        let prox: f64 = (0..nw).map(|j| self.d2[j] * (v[j] - self.w_r[j]).powi(2)).sum();
        RHO * v[nw..].iter().sum::<f64>() + 0.5 * self.zeta * prox
    }
    fn gradient(&self, v: &[f64], g: &mut [f64]) {
        let nw = self.nw();
        for j in 0..nw {
            g[j] = self.zeta * self.d2[j] * (v[j] - self.w_r[j]);
        }
        g[nw..].fill(RHO);
    }
    fn constraints(&self, v: &[f64], g: &mut [f64]) {
        let (nw, m) = (self.nw(), self.ip.lay.m);
        match self.ip.eval_c(&v[..nw]) {
            Some(c) => {
                for i in 0..m {
                    g[i] = c[i] - v[nw + i] + v[nw + m + i];
                }
            }
            None => g.fill(f64::NAN),
        }
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.jac.clone()
    }
    fn jacobian_values(&self, v: &[f64], vals: &mut [f64]) {
        let lay = self.ip.lay;
        let x = self.ip.full_x(&v[..self.nw()]);
        let mut jv = vec![0.0; lay.jac.len()];
        self.ip.p.jacobian_values(&x, &mut jv);
        for (k, &t) in self.jac_map.iter().enumerate() {
            if t != usize::MAX {
                vals[t] = jv[k];
            }
        }
        let mut k = self.jac_map.iter().filter(|&&t| t != usize::MAX).count();
        for _ in 0..lay.row_of_slack.len() {
            vals[k] = -1.0;
            k += 1;
        }
        for _ in 0..lay.m {
            vals[k] = -1.0;
            vals[k + 1] = 1.0;
            k += 2;
        }
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.hess.clone()
    }
    fn hessian_values(&self, v: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) {
        let lay = self.ip.lay;
        let nw = self.nw();
        let x = self.ip.full_x(&v[..nw]);
        let mut hv = vec![0.0; lay.hess.len()];
        self.ip.p.hessian_values(&x, 0.0, lambda, &mut hv);
        vals.fill(0.0);
        for (k, &t) in self.hess_map.iter().enumerate() {
            if t != usize::MAX {
                vals[t] += hv[k];
            }
        }
        let base = self.hess.len() - nw;
        for j in 0..nw {
            vals[base + j] += obj_factor * self.zeta * self.d2[j];
        }
    }
}

/// How a restoration phase ended.
pub(crate) enum RestoOutcome {
    /// Back to the original problem at `it` (its λ to be re-estimated by the caller);
    /// `reset_filter` when the point is feasible but was not acceptable to the filter.
    Returned { reset_filter: bool },
    Infeasible,
    MaxIterations,
    Failed,
    UserStop,
}

/// Runs the restoration phase from `it` (barrier parameter `mu` of the original problem).
/// `iter` counts iterations across both problems; `hook` is the original run's progress hook.
#[allow(clippy::too_many_arguments)]
pub(crate) fn restore(
    ip: &Internal,
    it: &mut Iterate,
    mu: f64,
    filter: &Filter,
    opt: &SolverOptions,
    iter: &mut usize,
    resto_iters: &mut usize,
    cache: &mut Option<RestoCache>,
    hook: &mut dyn FnMut(&IterationInfo, &[f64]) -> bool,
) -> RestoOutcome {
    let (nw, m) = (ip.lay.nw, ip.lay.m);
    let c = &it.pt.c;
    let theta_r = norm_1(c);
    let c_inf = c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mu_r = mu.max(c_inf);
    let nlp = RestoNlp::new(ip, it.pt.w.clone(), mu_r.sqrt());
    // Eq. (33): the p, n that solve the restoration problem's p/n block for fixed w.
    let mut v = it.pt.w.clone();
    v.resize(nw + 2 * m, 0.0);
    for i in 0..m {
        let a = (mu_r - RHO * c[i]) / (2.0 * RHO);
        let n = a + (a * a + mu_r * c[i] / (2.0 * RHO)).sqrt();
        v[nw + i] = c[i] + n;
        v[nw + m + i] = n;
    }
    let mut z_l = vec![0.0; nw + 2 * m];
    let mut z_u = vec![0.0; nw + 2 * m];
    for j in 0..nw {
        z_l[j] = it.zl[j].min(RHO);
        z_u[j] = it.zu[j].min(RHO);
    }
    for k in nw..nw + 2 * m {
        z_l[k] = mu_r / v[k];
    }
    let start = WarmStart { x: v, lambda: vec![0.0; m], z_l, z_u };
    if cache.is_none() {
        let layout = Layout::new(&nlp.key());
        let Some(factor) = LdltFactor::analyse(&layout.pattern) else { return RestoOutcome::Failed };
        *cache = Some(RestoCache { layout, factor });
    }
    let rc = cache.as_mut().expect("filled above");
    let inner_opt = SolverOptions {
        max_iterations: (opt.max_iterations + 1).saturating_sub(*iter).max(1),
        warm_start_mu: mu_r,
        warm_start_bound_push: opt.warm_start_bound_push,
        least_squares_multipliers: false,
        print_level: 0,
        acceptable_iterations: 0,
        watchdog_trigger: 0,
        // The restoration phase evaluates its Hessian at every iterate (no reuse).
        hessian_reuse: 1,
        // The restoration problem keeps the monotone rule (μ_R and ζ = √μ_R are set for it).
        mu_strategy: super::options::MuStrategy::Monotone,
        ..opt.clone()
    };
    let mut returned: Option<Vec<f64>> = None;
    let mut user_stop = false;
    // Numbering: the failed iteration `*iter` is the restoration's iteration 0 (the same point);
    // its iteration j is reported as `*iter + j − 1`, and the point it returns with is reported
    // by the original problem's loop as its next iteration.
    let base = *iter;
    let mut inner_hook = |info: &IterationInfo, v: &[f64]| -> bool {
        if info.iteration == 0 {
            return true;
        }
        let w = &v[..nw];
        if let Some(pt) = ip.eval(w) {
            let th = norm_1(&pt.c);
            if th <= KAPPA_RESTO * theta_r && filter.acceptable(th, ip.barrier(&pt, mu)) {
                returned = Some(w.to_vec());
                return false;
            }
        }
        let outer = IterationInfo { iteration: base + info.iteration - 1, restoration: true, ..*info };
        if !hook(&outer, &ip.full_x(w)) {
            user_stop = true;
            return false;
        }
        true
    };
    let bounds = {
        let n = nw + 2 * m;
        let (mut a, mut b, mut cl, mut cu) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
        nlp.bounds(&mut a, &mut b, &mut cl, &mut cu);
        (a, b, cl, cu)
    };
    let sol = super::ipm::run(
        &inner_opt,
        &nlp,
        &rc.layout,
        &mut rc.factor,
        bounds,
        Some(&start),
        &mut inner_hook,
        &Scaling::identity(m),
        None,
    );
    *iter = (base + sol.iterations).max(base + 1) - 1;
    *resto_iters += sol.iterations.max(1) - 1; // those reported as restoration iterations
    if user_stop {
        return RestoOutcome::UserStop;
    }
    let back = |it: &mut Iterate, w: &[f64]| -> bool {
        let Some(pt) = ip.eval(w) else { return false };
        for j in 0..nw {
            it.zl[j] = sol.z_l[j];
            it.zu[j] = sol.z_u[j];
        }
        let zmax = it.zl.iter().chain(&it.zu).fold(0.0f64, |a, v| a.max(*v));
        if zmax > BOUND_MULT_RESET {
            for j in 0..nw {
                it.zl[j] = if ip.has_l[j] { 1.0 } else { 0.0 };
                it.zu[j] = if ip.has_u[j] { 1.0 } else { 0.0 };
            }
        }
        it.pt = pt;
        true
    };
    if let Some(w) = returned {
        return if back(it, &w) { RestoOutcome::Returned { reset_filter: false } } else { RestoOutcome::Failed };
    }
    match sol.status {
        SolverStatus::Solved | SolverStatus::Acceptable => {
            let w = sol.x[..nw].to_vec();
            let Some(pt) = ip.eval(&w) else { return RestoOutcome::Failed };
            if ip.violation(&pt) > opt.constraint_tolerance {
                it.pt = pt;
                RestoOutcome::Infeasible
            } else if back(it, &w) {
                RestoOutcome::Returned { reset_filter: true }
            } else {
                RestoOutcome::Failed
            }
        }
        SolverStatus::MaxIterations => RestoOutcome::MaxIterations,
        _ => RestoOutcome::Failed,
    }
}
