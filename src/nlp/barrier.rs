//! The barrier-parameter update.
//!
//! - Monotone: the Fiacco–McCormick rule of Wächter & Biegler 2006 §2.1, Eq. (7), repeated
//!   while the barrier subproblem is already solved (Ipopt `mu_strategy = monotone`;
//!   `mu_linear_decrease_factor` κ_μ = 0.2, `mu_superlinear_decrease_power` θ_μ = 1.5,
//!   `barrier_tol_factor` κ_ε = 10).
//! - Adaptive (Nocedal, Wächter & Waltz 2009, SIAM J. Optim. 19(4):1674–1693; Ipopt
//!   `mu_strategy = adaptive`): in the *free mode* an oracle proposes μ at every iteration from
//!   the current point and the factorised KKT matrix (Mehrotra's probing, §3 of the paper, or
//!   the quality function, §4); a globalisation test (§5: the KKT error must fall
//!   sufficiently against the last few free-mode values, or (f, θ) must be acceptable to a
//!   filter of the free-mode points) sends the iteration to the *monotone mode* with μ = 0.8 ×
//!   the average complementarity when it fails, and back to the free mode when it passes again.

use super::formulation::Internal;
use super::options::{AdaptiveMuOptions, MuGlobalization, MuOracle};
use std::collections::VecDeque;

const KAPPA_EPS: f64 = 10.0;
const KAPPA_MU: f64 = 0.2;
const THETA_MU: f64 = 1.5;

/// The next μ: `max(μ_min, min(κ_μ μ, μ^θ_μ))` for as long as the barrier error
/// `e_mu(μ) ≤ κ_ε μ`.
pub(crate) fn monotone_update(mu: f64, mu_min: f64, e_mu: impl Fn(f64) -> f64) -> f64 {
    let mut mu = mu;
    while mu > mu_min && e_mu(mu) <= KAPPA_EPS * mu {
        mu = mu_min.max((KAPPA_MU * mu).min(mu.powf(THETA_MU)));
    }
    mu
}


/// Fraction-to-the-boundary τ_min (Wächter & Biegler 2006 Eq. 8; Ipopt `tau_min`).
pub(crate) const TAU_MIN: f64 = 0.99;

/// What the adaptive rule needs to know of the current iterate.
pub(crate) struct Progress {
    /// The primal–dual KKT error: ‖dual‖²/n_w + ‖c‖²/m + ‖z∘s‖²/n_b (2-norm squared per
    /// component, complementarity at μ = 0; Ipopt `adaptive_mu_kkt_norm_type = 2-norm-squared`).
    pub kkt: f64,
    /// Objective and ‖c‖₁ (the obj-constr filter's pair).
    pub f: f64,
    pub theta: f64,
    /// Optimality error at μ = 0 (sets τ in the free mode).
    pub nlp_error: f64,
    /// Average complementarity zᵀs / n_b (`None` without bounds).
    pub avg_compl: Option<f64>,
}

/// The adaptive rule's decision for one iteration.
#[derive(Debug, PartialEq)]
pub(crate) enum Decision {
    /// Ask the oracle for μ in [μ_min, μ_max]; fraction to the boundary τ.
    Free { tau: f64, mu_max: f64 },
    /// Use this μ (monotone mode); `reset` when it differs from the previous one (or the mode
    /// changed), so the filter must be cleared.
    Fixed { mu: f64, reset: bool },
}

/// State of the adaptive μ strategy across the iterations of one solve.
pub(crate) struct AdaptiveMu {
    opt: AdaptiveMuOptions,
    pub free: bool,
    /// KKT errors of the last free-mode points (globalisation `KktError`).
    refs: VecDeque<f64>,
    /// (f, θ) of the free-mode points, non-dominated (globalisation `ObjConstrFilter`).
    filter: Vec<(f64, f64)>,
    mu_max: Option<f64>,
    /// Free → monotone switches.
    pub fallbacks: usize,
}

impl AdaptiveMu {
    pub fn new(opt: &AdaptiveMuOptions) -> AdaptiveMu {
        AdaptiveMu { opt: opt.clone(), free: true, refs: VecDeque::new(), filter: Vec::new(), mu_max: None, fallbacks: 0 }
    }

    fn sufficient_progress(&self, p: &Progress) -> bool {
        match self.opt.globalization {
            MuGlobalization::KktError => {
                self.refs.len() < self.opt.kkt_error_iterations
                    || self.refs.iter().any(|&r| p.kkt <= self.opt.kkt_error_reduction * r)
            }
            MuGlobalization::ObjConstrFilter => {
                let margin = 1e-5 * p.nlp_error.min(1.0);
                self.filter.iter().all(|&(f, t)| p.f + margin < f || p.theta + margin < t)
            }
            MuGlobalization::Never => true,
        }
    }

    fn remember(&mut self, p: &Progress) {
        match self.opt.globalization {
            MuGlobalization::KktError => {
                if self.refs.len() >= self.opt.kkt_error_iterations {
                    self.refs.pop_front();
                }
                self.refs.push_back(p.kkt);
            }
            MuGlobalization::ObjConstrFilter => {
                self.filter.retain(|&(f, t)| !(f >= p.f && t >= p.theta));
                self.filter.push((p.f, p.theta));
            }
            MuGlobalization::Never => {}
        }
    }

    /// The decision at the current iterate. `tiny`: the last step was negligible (the free
    /// mode then ends, as in Ipopt); `e_mu`: the barrier error for the monotone rule.
    pub fn decide(&mut self, p: &Progress, tiny: bool, mu: f64, mu_min: f64, e_mu: impl Fn(f64) -> f64) -> Decision {
        let Some(avg) = p.avg_compl else {
            // No bounds: μ does not enter the problem.
            return Decision::Fixed { mu: mu_min, reset: mu != mu_min };
        };
        let mu_max = *self.mu_max.get_or_insert_with(|| self.opt.mu_max.unwrap_or(self.opt.mu_max_fact * avg).max(mu_min));
        let ok = !tiny && self.sufficient_progress(p);
        if self.free {
            if !ok {
                self.free = false;
                self.fallbacks += 1;
                let new = (self.opt.monotone_init_factor * avg).clamp(mu_min, mu_max);
                return Decision::Fixed { mu: new, reset: true };
            }
        } else if !ok {
            let new = monotone_update(mu, mu_min, e_mu);
            return Decision::Fixed { mu: new, reset: new != mu };
        } else {
            self.free = true;
        }
        self.remember(p);
        Decision::Free { tau: TAU_MIN.max(1.0 - p.nlp_error), mu_max }
    }

    pub fn oracle(&self) -> MuOracle {
        self.opt.oracle
    }
    pub fn sigma_range(&self) -> (f64, f64) {
        (self.opt.sigma_min, self.opt.sigma_max)
    }
    pub fn max_section_steps(&self) -> usize {
        self.opt.max_section_steps
    }
}

/// A primal–dual step of the bound part: Δw and Δz.
pub(crate) struct BoundStep {
    pub dw: Vec<f64>,
    pub dzl: Vec<f64>,
    pub dzu: Vec<f64>,
}

/// The bound products after a step: Σ and Σ² of (s + α_p Δs)(z + α_d Δz) over all bounds.
fn products(ip: &Internal, w: &[f64], zl: &[f64], zu: &[f64], st: &BoundStep, ap: f64, ad: f64) -> (f64, f64) {
    let (mut sum, mut sq) = (0.0, 0.0);
    for j in 0..ip.lay.nw {
        if ip.has_l[j] {
            let v = (w[j] - ip.lw[j] + ap * st.dw[j]) * (zl[j] + ad * st.dzl[j]);
            sum += v;
            sq += v * v;
        }
        if ip.has_u[j] {
            let v = (ip.uw[j] - w[j] - ap * st.dw[j]) * (zu[j] + ad * st.dzu[j]);
            sum += v;
            sq += v * v;
        }
    }
    (sum, sq)
}

/// Largest α ≤ 1 keeping z + α Δz ≥ (1 − τ) z.
pub(crate) fn dual_step(zl: &[f64], zu: &[f64], dzl: &[f64], dzu: &[f64], tau: f64) -> f64 {
    let mut a: f64 = 1.0;
    for j in 0..dzl.len() {
        if dzl[j] < 0.0 {
            a = a.min(-tau * zl[j] / dzl[j]);
        }
        if dzu[j] < 0.0 {
            a = a.min(-tau * zu[j] / dzu[j]);
        }
    }
    a
}

/// Mehrotra's probing (Nocedal, Wächter & Waltz 2009 §3; Ipopt `mu_oracle = probing`): the
/// affine-scaling step's step lengths to the boundary (τ = 1) give μ_aff, the average
/// complementarity after it; σ = min(σ_max, (μ_aff/μ_avg)³) and μ = σ μ_avg.
#[allow(clippy::too_many_arguments)]
pub(crate) fn probing_mu(ip: &Internal, w: &[f64], zl: &[f64], zu: &[f64], aff: &BoundStep, avg: f64, n_b: usize, sigma_max: f64) -> f64 {
    let ap = ip.max_step(w, &aff.dw, 1.0);
    let ad = dual_step(zl, zu, &aff.dzl, &aff.dzu, 1.0);
    let mu_aff = products(ip, w, zl, zu, aff, ap, ad).0 / n_b as f64;
    let sigma = (mu_aff / avg).powi(3).min(sigma_max);
    sigma * avg
}

/// The quality-function oracle (Nocedal, Wächter & Waltz 2009 §4; Ipopt `mu_oracle =
/// quality-function` with its defaults: 2-norm squared, no centrality or balancing term): for
/// the step d(σ) = d_aff + σ d_cen (d_cen: the step for μ = μ_avg minus the affine one), with
/// its fraction-to-the-boundary step lengths α_p, α_d, the linear model of the KKT error
///
/// ```text
///   q(σ) = (1 − α_d)² ‖dual‖²/n_w + (1 − α_p)² ‖c‖²/m + ‖(s + α_p Δs)∘(z + α_d Δz)‖²/n_b
/// ```
///
/// is minimised over σ ∈ [σ_lo, σ_hi] by golden section: on [1, σ_hi] if q decreases at σ = 1
/// (q(1) < q(0.99)), else on log σ over [σ_lo, 1], at most `steps` sections, until the bracket
/// is within 1 % of its upper end. Returns μ = σ μ_avg.
#[allow(clippy::too_many_arguments)]
pub(crate) fn quality_function_mu(
    ip: &Internal,
    w: &[f64],
    zl: &[f64],
    zu: &[f64],
    aff: &BoundStep,
    cen: &BoundStep,
    tau: f64,
    dual_sq: f64,
    primal_sq: f64,
    avg: f64,
    n_b: usize,
    sigma: (f64, f64),
    steps: usize,
) -> f64 {
    let nw = ip.lay.nw as f64;
    let m = ip.lay.m.max(1) as f64;
    let q = |s: f64| -> f64 {
        let st = BoundStep {
            dw: aff.dw.iter().zip(&cen.dw).map(|(a, c)| a + s * c).collect(),
            dzl: aff.dzl.iter().zip(&cen.dzl).map(|(a, c)| a + s * c).collect(),
            dzu: aff.dzu.iter().zip(&cen.dzu).map(|(a, c)| a + s * c).collect(),
        };
        let ap = ip.max_step(w, &st.dw, tau);
        let ad = dual_step(zl, zu, &st.dzl, &st.dzu, tau);
        (1.0 - ad).powi(2) * dual_sq / nw + (1.0 - ap).powi(2) * primal_sq / m + products(ip, w, zl, zu, &st, ap, ad).1 / n_b as f64
    };
    let (lo, hi) = (sigma.0, sigma.1);
    if hi <= lo {
        return lo * avg;
    }
    // The bracket, in the variable the section works on (σ above 1, log σ below).
    let (a, b, log) = if lo >= 1.0 {
        (lo, hi, false)
    } else if hi <= 1.0 {
        (lo.ln(), hi.ln(), true)
    } else if q(1.0) < q(0.99) {
        (1.0, hi, false)
    } else {
        (lo.ln(), 0.0, true)
    };
    let to_sigma = |t: f64| if log { t.exp() } else { t };
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a, b);
    let mut best = (f64::INFINITY, 1.0);
    let consider = |s: f64, v: f64, best: &mut (f64, f64)| {
        if v < best.0 {
            *best = (v, s);
        }
    };
    let (qa, qb) = (q(to_sigma(a)), q(to_sigma(b)));
    consider(to_sigma(a), qa, &mut best);
    consider(to_sigma(b), qb, &mut best);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut qc, mut qd) = (q(to_sigma(c)), q(to_sigma(d)));
    consider(to_sigma(c), qc, &mut best);
    consider(to_sigma(d), qd, &mut best);
    for _ in 0..steps {
        if (to_sigma(b) - to_sigma(a)) <= 1e-2 * to_sigma(b) {
            break;
        }
        if qc < qd {
            b = d;
            d = c;
            qd = qc;
            c = b - g * (b - a);
            qc = q(to_sigma(c));
            consider(to_sigma(c), qc, &mut best);
        } else {
            a = c;
            c = d;
            qc = qd;
            d = a + g * (b - a);
            qd = q(to_sigma(d));
            consider(to_sigma(d), qd, &mut best);
        }
    }
    best.1 * avg
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nlp::options::AdaptiveMuOptions;

    fn progress(kkt: f64) -> Progress {
        Progress { kkt, f: 0.0, theta: 0.0, nlp_error: 0.5, avg_compl: Some(0.1) }
    }

    #[test]
    fn the_kkt_error_globalisation_falls_back_to_monotone_and_returns() {
        let mut a = AdaptiveMu::new(&AdaptiveMuOptions { globalization: MuGlobalization::KktError, ..Default::default() });
        // Four references are taken without a test, then a stalled error (1.0 ≥ 0.9999·1.0).
        for _ in 0..4 {
            assert!(matches!(a.decide(&progress(1.0), false, 0.1, 1e-9, |_| 1.0), Decision::Free { .. }));
        }
        // μ = 0.8 × average complementarity 0.1.
        match a.decide(&progress(1.0), false, 0.1, 1e-9, |_| 1.0) {
            Decision::Fixed { mu, reset: true } => assert!((mu - 0.08).abs() < 1e-15, "{mu}"),
            d => panic!("{d:?}"),
        }
        assert_eq!(a.fallbacks, 1);
        // Monotone mode: barrier error too large, μ kept.
        assert_eq!(a.decide(&progress(1.0), false, 0.08, 1e-9, |_| 1.0), Decision::Fixed { mu: 0.08, reset: false });
        // Progress against the references: back to the free mode.
        assert!(matches!(a.decide(&progress(0.5), false, 0.08, 1e-9, |_| 1.0), Decision::Free { .. }));
        assert!(a.free);
        // A tiny step ends the free mode.
        assert!(matches!(a.decide(&progress(0.1), true, 0.08, 1e-9, |_| 1.0), Decision::Fixed { .. }));
        assert_eq!(a.fallbacks, 2);
    }

    #[test]
    fn the_filter_globalisation_wants_progress_in_f_or_theta() {
        let mut a = AdaptiveMu::new(&AdaptiveMuOptions { globalization: MuGlobalization::ObjConstrFilter, ..Default::default() });
        let p = |f: f64, theta: f64| Progress { kkt: 1.0, f, theta, nlp_error: 1.0, avg_compl: Some(1.0) };
        assert!(matches!(a.decide(&p(1.0, 1.0), false, 0.1, 1e-9, |_| 1.0), Decision::Free { .. }));
        assert!(matches!(a.decide(&p(2.0, 0.5), false, 0.1, 1e-9, |_| 1.0), Decision::Free { .. }));
        // Dominated by (1, 1) within the margin: fallback.
        assert!(matches!(a.decide(&p(1.0, 1.0), false, 0.1, 1e-9, |_| 1.0), Decision::Fixed { .. }));
    }

    #[test]
    fn mu_falls_superlinearly_while_the_subproblem_is_solved() {
        // e_μ = 0: every subproblem solved, μ goes 0.1 → 0.02 → 0.02^1.5 … down to μ_min.
        assert_eq!(monotone_update(0.1, 1e-9, |_| 0.0), 1e-9);
        // e_μ > κ_ε μ: unchanged.
        assert_eq!(monotone_update(0.1, 1e-9, |_| 2.0), 0.1);
        // one step: 0.1 → min(0.02, 0.0316) = 0.02, then e = 1 > 10·0.02 stops.
        let mu = monotone_update(0.1, 1e-9, |mu| if mu > 0.05 { 0.0 } else { 1.0 });
        assert!((mu - 0.02).abs() < 1e-15);
    }
}
