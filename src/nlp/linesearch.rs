//! The filter line-search acceptor (Wächter & Biegler 2006 §2.3–2.4): the filter, the switching
//! condition, the Armijo test on the barrier function, α_min (Eq. 23) and the loop of
//! second-order corrections (Algorithm A, steps ).

use super::formulation::{norm_1, Internal, Iterate, Point};
use super::kkt::KktSystem;

pub(crate) const GAMMA_THETA: f64 = 1e-5; // filter margins γ_θ, γ_φ
pub(crate) const GAMMA_PHI: f64 = 1e-8;
const DELTA_SW: f64 = 1.0; // switching condition δ, s_θ, s_φ
const S_THETA: f64 = 1.1;
const S_PHI: f64 = 2.3;
const ETA_PHI: f64 = 1e-4; // Armijo η_φ
const GAMMA_ALPHA: f64 = 0.05; // α_min safety factor γ_α
/// Second-order corrections are continued while the violation falls by κ_soc = 0.99 (Ipopt
/// `kappa_soc`), at most [`crate::nlp::SolverOptions::max_soc`] of them.
const KAPPA_SOC: f64 = 0.99;

/// The filter: pairs (θ, φ) a trial point must improve on in at least one, and the count of
/// Ipopt's filter reset.
#[derive(Clone, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
    /// Consecutive line searches whose last rejected trial was the filter's.
    filter_rejections: usize,
}

impl Filter {
    pub fn acceptable(&self, theta: f64, phi: f64) -> bool {
        self.entries.iter().all(|&(ft, fp)| theta < ft || phi < fp)
    }
    /// Adds the margin-shifted pair of the current iterate (Eq. 22).
    pub fn augment(&mut self, theta: f64, phi: f64) {
        let (t, p) = ((1.0 - GAMMA_THETA) * theta, phi - GAMMA_PHI * theta);
        self.entries.retain(|&(ft, fp)| !(ft >= t && fp >= p)); // dominated entries go
        self.entries.push((t, p));
    }
    /// Empties the filter and its reset count (Ipopt's `Reset`: a new μ, a return from
    /// restoration, the filter reset itself).
    pub fn clear(&mut self) {
        self.entries.clear();
        self.filter_rejections = 0;
    }
    /// Ipopt's filter reset, at an accepted step: one more line search whose last rejected
    /// trial was the filter's (`by_filter`), or the count starts again; at `trigger` in a row
    /// the filter is emptied. True when it was.
    pub fn count_search(&mut self, by_filter: bool, trigger: usize) -> bool {
        self.filter_rejections = if by_filter { self.filter_rejections + 1 } else { 0 };
        let reset = self.filter_rejections >= trigger;
        if reset {
            self.clear();
        }
        reset
    }
}

/// The primal–dual Newton direction and what the line search needs of it.
pub(crate) struct Direction {
    pub dw: Vec<f64>,
    pub dy: Vec<f64>,
    pub dzl: Vec<f64>,
    pub dzu: Vec<f64>,
    /// The KKT right-hand side (its dual part is reused by the corrections).
    pub rhs: Vec<f64>,
    pub delta_c: f64,
    /// ∇φ_μ(w)ᵀ d_w.
    pub slope: f64,
}

/// An accepted trial point.
pub(crate) struct Accepted {
    pub pt: Point,
    /// Primal step length (the one applied to λ).
    pub alpha: f64,
    /// True if accepted by the Armijo condition in the switching case (no filter entry).
    pub f_type: bool,
    /// The corrected direction if a second-order correction was accepted (its λ part and
    /// primal step are then those applied).
    pub soc: Option<(Vec<f64>, Vec<f64>, f64)>,
}

/// Why a trial point was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Rejection {
    /// φ not finite, or θ above θ_max.
    Bound,
    /// Too little progress against the current iterate (switching condition and Armijo, or the
    /// filter margins).
    Progress,
    /// Enough progress, but not acceptable to the filter.
    Filter,
}

impl Rejection {
    /// Ipopt's `last_rejection_due_to_filter_`: set by a filter rejection, cleared by a
    /// progress rejection, left as it was by a θ_max (or non-finite) rejection.
    fn note(self, last_by_filter: &mut bool) {
        match self {
            Rejection::Filter => *last_by_filter = true,
            Rejection::Progress => *last_by_filter = false,
            Rejection::Bound => {}
        }
    }
}

/// The settings of one line search.
pub(crate) struct Search<'a> {
    pub theta: f64,
    pub phi: f64,
    pub theta_min: f64,
    pub theta_max: f64,
    pub mu: f64,
    pub tau: f64,
    pub filter: &'a Filter,
    pub second_order_correction: bool,
    pub max_soc: usize,
    /// Backtrack down to 1e-14 before giving up (instead of α_min of Eq. 23).
    pub backtrack_to_tiny_steps: bool,
}

/// α_min of Eq. (23).
pub(crate) fn alpha_min(theta: f64, slope: f64, theta_min: f64) -> f64 {
    if slope < 0.0 {
        let base = GAMMA_THETA.min(GAMMA_PHI * theta / -slope);
        if theta <= theta_min {
            GAMMA_ALPHA * base.min(DELTA_SW * theta.powf(S_THETA) / (-slope).powf(S_PHI))
        } else {
            GAMMA_ALPHA * base
        }
    } else {
        GAMMA_ALPHA * GAMMA_THETA
    }
}

impl Search<'_> {
    /// Acceptance of a trial point (θ_t, φ_t) at step α: `Some(f_type)` or `None`.
    pub fn test(&self, th_t: f64, ph_t: f64, alpha: f64, slope: f64) -> Option<bool> {
        self.verdict(th_t, ph_t, alpha, slope).ok()
    }

    /// As [`Self::test`], with the reason of a rejection (what Ipopt's filter reset reads).
    fn verdict(&self, th_t: f64, ph_t: f64, alpha: f64, slope: f64) -> Result<bool, Rejection> {
        if !ph_t.is_finite() || th_t > self.theta_max {
            return Err(Rejection::Bound);
        }
        let progress = self.progress(th_t, ph_t, alpha, slope).ok_or(Rejection::Progress)?;
        if self.filter.acceptable(th_t, ph_t) {
            Ok(progress)
        } else {
            Err(Rejection::Filter)
        }
    }

    /// The sufficient-progress tests against the current iterate (switching condition and
    /// Armijo, or the filter margins), without the filter itself.
    fn progress(&self, th_t: f64, ph_t: f64, alpha: f64, slope: f64) -> Option<bool> {
        let switching = slope < 0.0 && alpha * (-slope).powf(S_PHI) > DELTA_SW * self.theta.powf(S_THETA);
        if self.theta <= self.theta_min && switching {
            return (ph_t <= self.phi + ETA_PHI * alpha * slope).then_some(true);
        }
        (th_t <= (1.0 - GAMMA_THETA) * self.theta || ph_t <= self.phi - GAMMA_PHI * self.theta).then_some(false)
    }

    /// Backtracking from α_max by halves down to α_min, with the second-order corrections on
    /// the first trial. `None`: no acceptable step (the caller enters restoration). The flag
    /// says whether the last rejected trial point (corrections included) was rejected by the
    /// filter alone ([`Rejection::note`]), which Ipopt's filter reset counts.
    pub fn run(&self, ip: &Internal, kkt: &mut KktSystem, it: &Iterate, d: &Direction, alpha_max: f64) -> (Option<Accepted>, bool) {
        let mut by_filter = false;
        let accepted = self.search(ip, kkt, it, d, alpha_max, &mut by_filter);
        (accepted, by_filter)
    }

    /// [`Self::run`]'s backtracking, `by_filter` updated at every rejection.
    fn search(&self, ip: &Internal, kkt: &mut KktSystem, it: &Iterate, d: &Direction, alpha_max: f64, by_filter: &mut bool) -> Option<Accepted> {
        let m = ip.lay.m;
        let mut a_min = alpha_min(self.theta, d.slope, self.theta_min);
        if self.backtrack_to_tiny_steps {
            a_min = a_min.min(1e-14);
        }
        let mut alpha = alpha_max;
        let mut first = true;
        while alpha >= a_min {
            let wt: Vec<f64> = it.pt.w.iter().zip(&d.dw).map(|(a, b)| a + alpha * b).collect();
            let Some(pt) = ip.eval(&wt) else {
                alpha *= 0.5;
                first = false;
                continue;
            };
            let th_t = norm_1(&pt.c);
            let ph_t = ip.barrier(&pt, self.mu);
            match self.verdict(th_t, ph_t, alpha, d.slope) {
                Ok(f_type) => return Some(Accepted { pt, alpha, f_type, soc: None }),
                Err(why) => why.note(by_filter),
            }
            if first && self.second_order_correction && th_t >= self.theta && m > 0 {
                if let Some(acc) = self.corrections(ip, kkt, it, d, alpha, &pt, th_t, by_filter) {
                    return Some(acc);
                }
            }
            first = false;
            alpha *= 0.5;
        }
        None
    }

    /// The second-order-correction loop (§2.4): c_soc ← α_soc c_soc + c(w + d_soc), same matrix.
    #[allow(clippy::too_many_arguments)]
    fn corrections(
        &self,
        ip: &Internal,
        kkt: &mut KktSystem,
        it: &Iterate,
        d: &Direction,
        alpha: f64,
        trial: &Point,
        th_trial: f64,
        by_filter: &mut bool,
    ) -> Option<Accepted> {
        let (nw, m) = (ip.lay.nw, ip.lay.m);
        let mut c_soc: Vec<f64> = (0..m).map(|i| alpha * it.pt.c[i] + trial.c[i]).collect();
        let mut th_old = th_trial;
        for _ in 0..self.max_soc {
            let mut rhs = d.rhs.clone();
            for i in 0..m {
                rhs[nw + i] = -c_soc[i];
            }
            let sol = kkt.solve(&rhs, d.delta_c)?;
            let dws = &sol[..nw];
            let a_soc = ip.max_step(&it.pt.w, dws, self.tau);
            let ws: Vec<f64> = it.pt.w.iter().zip(dws).map(|(a, b)| a + a_soc * b).collect();
            let ps = ip.eval(&ws)?;
            let th_s = norm_1(&ps.c);
            let ph_s = ip.barrier(&ps, self.mu);
            match self.verdict(th_s, ph_s, alpha, d.slope) {
                Ok(f_type) => return Some(Accepted { pt: ps, alpha, f_type, soc: Some((dws.to_vec(), sol[nw..].to_vec(), a_soc)) }),
                Err(why) => why.note(by_filter),
            }
            if th_s > KAPPA_SOC * th_old {
                return None;
            }
            th_old = th_s;
            for i in 0..m {
                c_soc[i] = a_soc * c_soc[i] + ps.c[i];
            }
        }
        None
    }
}

/// Is the step negligible against the iterate (Ipopt `tiny_step_tol` = 10 ε)?
pub(crate) fn tiny_step(w: &[f64], dw: &[f64]) -> bool {
    w.iter().zip(dw).all(|(w, d)| d.abs() <= 10.0 * f64::EPSILON * (1.0 + w.abs()))
}
