//! Settings, results and progress reports of the interior-point solver.

use crate::error::InputError;

/// The largest [`SolverOptions::hessian_reuse`].
pub const HESSIAN_REUSE_MAX: usize = 1000;

/// Settings of [`crate::nlp::NlpSolver`]. Defaults follow Ipopt 3.14 where it has the option.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// Convergence tolerance on the scaled optimality error (Ipopt `tol`). Default 1e-8.
    pub tolerance: f64,
    /// Tolerance on the violation of the original (unrelaxed) constraints and bounds at
    /// convergence (Ipopt `constr_viol_tol`, whose default is 1e-4). Default 1e-6.
    pub constraint_tolerance: f64,
    /// Iteration limit (Ipopt `max_iter`). Default 3000.
    pub max_iterations: usize,
    /// Initial barrier parameter for a cold start (Ipopt `mu_init`). Default 0.1.
    pub mu_init: f64,
    /// Initial barrier parameter for a warm start. Default 1e-6.
    pub warm_start_mu: f64,
    /// Distance a warm-start point is pushed inside its bounds, relative (Ipopt
    /// `warm_start_bound_push`). Default 1e-8.
    pub warm_start_bound_push: f64,
    /// Relative relaxation of all bounds (Ipopt `bound_relax_factor`, default there 1e-8).
    /// Default 1e-10: fixed variables are eliminated, so only a small relaxation is needed.
    pub bound_relax_factor: f64,
    /// Compute least-squares initial constraint multipliers on a cold start. Default true.
    pub least_squares_multipliers: bool,
    /// Try second-order corrections when the full step is rejected. Default true.
    pub second_order_correction: bool,
    /// At most this many corrections in a row (Ipopt `max_soc`). Default 4.
    pub max_soc: usize,
    /// After an accepted correction, step λ along the corrected direction (Ipopt); `false`
    /// keeps the uncorrected λ step. Default true.
    pub soc_corrected_multipliers: bool,
    /// Backtrack down to α = 1e-14 before entering restoration instead of stopping at α_min of
    /// Wächter & Biegler 2006 Eq. (23). Default false (the paper's α_min).
    pub backtrack_to_tiny_steps: bool,
    /// Maximum iterative-refinement steps per KKT solve. Default 8.
    pub max_refinement_steps: usize,
    /// Remove the static δ_c of the KKT factorisation by GMRES (preconditioned by the factor)
    /// to Ipopt's accuracy (at least one step, until Ipopt's residual ratio is ≤ 1e-10
    /// `residual_ratio_max`, the residual stops falling, or `max_refinement_steps`), instead of
    /// plain refinement stopped by the first step that does not halve the residual. Plain
    /// refinement can leave constraint-row residuals the size of near-active slacks, and so a
    /// different direction from Ipopt's (docs/solver.md, "Against Ipopt"). Default false.
    pub exact_refinement: bool,
    /// Iterations that one evaluation of the Lagrangian Hessian serves: 1 evaluates it at every
    /// iterate (Ipopt, which has no such option); k > 1 evaluates it at the first iterate and
    /// then every k-th, and afresh after a step the line search shortened or corrected, after a
    /// restoration phase and after a watchdog return; a direction from a reused Hessian that
    /// fails (no factorisation, or no acceptable step) is computed again with a fresh one before
    /// that failure counts. The Newton steps in between use the older
    /// Hessian (the directions, not the termination test, change: a solve still ends only when
    /// the optimality error at its own iterate meets the tolerance). Worth it when the Hessian
    /// is costly against a factorisation and the steps are full, as in a warm re-solve with an
    /// exact Hessian (docs/solver.md, "Hessian reuse in the warm re-solve"). Default 1.
    pub hessian_reuse: usize,
    /// 0: silent; 1: one line per iteration collected in [`Solution::log`]. Default 0.
    pub print_level: u8,
    /// Gradient-based scaling: objective and rows are scaled so that their gradients at the
    /// start are at most this (Ipopt `nlp_scaling_max_gradient`, default 100); 0 disables the
    /// scaling (Ipopt `nlp_scaling_method = none`). Default 100.
    pub scaling_max_gradient: f64,
    /// "Acceptable" termination (Ipopt `acceptable_tol`, `acceptable_iter`,
    /// `acceptable_constr_viol_tol`, `acceptable_compl_inf_tol`, `acceptable_dual_inf_tol`):
    /// this many consecutive iterations meeting the looser levels end the solve with
    /// [`SolverStatus::Acceptable`]; 0 disables it. Defaults 1e-6, 15, 1e-2, 1e-2, 1e10.
    pub acceptable_tolerance: f64,
    pub acceptable_iterations: usize,
    pub acceptable_constraint_tolerance: f64,
    pub acceptable_compl_tolerance: f64,
    pub acceptable_dual_tolerance: f64,
    /// Unscaled dual infeasibility and complementarity required at [`SolverStatus::Solved`]
    /// (Ipopt `dual_inf_tol`, `compl_inf_tol`). Defaults 1 and 1e-4.
    pub dual_tolerance: f64,
    pub compl_tolerance: f64,
    /// Watchdog (Ipopt `watchdog_shortened_iter_trigger`, `watchdog_trial_iter_max`): after this
    /// many consecutive shortened steps, up to `watchdog_trial_iterations` full steps are tried
    /// without the filter test and kept only if one of them is acceptable to the filter at the
    /// point where the watchdog started; 0 disables it. Defaults 10 and 3.
    pub watchdog_trigger: usize,
    pub watchdog_trial_iterations: usize,
    /// Filter reset (Ipopt `filter_reset_trigger`, `max_filter_resets`): when in this many
    /// consecutive iterations the line search's last rejected trial point had passed every other
    /// test but the filter, the filter is emptied, at most `max_filter_resets` times in a
    /// solve; 0 resets disables it. A warm start whose first step raises the barrier function
    /// while it reduces the violation leaves a filter entry that then forbids every step that
    /// raises the violation above that point's, and the iterates crawl (docs/solver.md, "The
    /// filter reset"). Defaults 5 and 5 (Ipopt's).
    pub filter_reset_trigger: usize,
    pub max_filter_resets: usize,
    /// How the barrier parameter μ is updated (Ipopt `mu_strategy`). Default
    /// [`MuStrategy::Monotone`].
    pub mu_strategy: MuStrategy,
    /// Settings of [`MuStrategy::Adaptive`] (ignored by the monotone rule).
    pub adaptive_mu: AdaptiveMuOptions,
}

/// The barrier-parameter update (Ipopt `mu_strategy`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuStrategy {
    /// Fiacco–McCormick: μ is decreased when the barrier subproblem is solved to κ_ε μ
    /// (Wächter & Biegler 2006 §2.1, Eq. 7).
    Monotone,
    /// A new μ at every iteration from an oracle ([`AdaptiveMuOptions::oracle`]), with a
    /// globalisation that falls back to the monotone rule when the iterates stop making
    /// progress and returns to the oracle when they do again (Nocedal, Wächter & Waltz 2009,
    /// SIAM J. Optim. 19(4):1674–1693).
    Adaptive,
}

/// The oracle that proposes μ in the adaptive strategy's free mode (Ipopt `mu_oracle`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuOracle {
    /// Mehrotra's probing heuristic: σ = (μ_aff / μ_avg)³ from the affine-scaling step
    /// (μ = 0) and its fraction-to-the-boundary step lengths; μ = σ μ_avg.
    Probing,
    /// Minimise a linear model of the KKT error of the step with centring parameter σ,
    /// d(σ) = d_aff + σ d_cen, over σ ∈ [σ_min, σ_max] by golden section (Nocedal, Wächter &
    /// Waltz 2009 §4).
    QualityFunction,
}

/// When the adaptive strategy leaves the free mode (Ipopt `adaptive_mu_globalization`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuGlobalization {
    /// The primal–dual KKT error (2-norm squared, per component) must fall below
    /// `kkt_error_reduction` × one of the last `kkt_error_iterations` values the free mode
    /// accepted (Ipopt `kkt-error`).
    KktError,
    /// The pair (f, θ) must be acceptable to a filter of the points the free mode accepted,
    /// with a margin of 1e-5 · min(1, optimality error) (Ipopt `obj-constr-filter`).
    ObjConstrFilter,
    /// No fallback (Ipopt `never-monotone-mode`): not globally convergent.
    Never,
}

/// Settings of [`MuStrategy::Adaptive`]; names after Ipopt's options.
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveMuOptions {
    /// Ipopt `mu_oracle`. Default [`MuOracle::QualityFunction`] (Ipopt's).
    pub oracle: MuOracle,
    /// Ipopt `adaptive_mu_globalization`. Default [`MuGlobalization::KktError`].
    pub globalization: MuGlobalization,
    /// μ_max = this × the average complementarity at the first update (Ipopt `mu_max_fact`,
    /// 1e3) unless `mu_max` is given, which replaces it (Ipopt `mu_max`, used only when set).
    pub mu_max_fact: f64,
    pub mu_max: Option<f64>,
    /// Range of the centring parameter σ (Ipopt `sigma_max` 100, `sigma_min` 1e-6).
    pub sigma_max: f64,
    pub sigma_min: f64,
    /// Ipopt `adaptive_mu_kkterror_red_iters` (4) and `adaptive_mu_kkterror_red_fact`
    /// (0.9999).
    pub kkt_error_iterations: usize,
    pub kkt_error_reduction: f64,
    /// On entering the monotone mode μ = this × the average complementarity (Ipopt
    /// `adaptive_mu_monotone_init_factor`, 0.8).
    pub monotone_init_factor: f64,
    /// Golden-section steps of the quality-function oracle (Ipopt
    /// `quality_function_max_section_steps`, 8).
    pub max_section_steps: usize,
}

impl Default for AdaptiveMuOptions {
    fn default() -> Self {
        AdaptiveMuOptions {
            oracle: MuOracle::QualityFunction,
            globalization: MuGlobalization::KktError,
            mu_max_fact: 1e3,
            mu_max: None,
            sigma_max: 100.0,
            sigma_min: 1e-6,
            kkt_error_iterations: 4,
            kkt_error_reduction: 0.9999,
            monotone_init_factor: 0.8,
            max_section_steps: 8,
        }
    }
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            tolerance: 1e-8,
            constraint_tolerance: 1e-6,
            max_iterations: 3000,
            mu_init: 0.1,
            warm_start_mu: 1e-6,
            warm_start_bound_push: 1e-8,
            bound_relax_factor: 1e-10,
            least_squares_multipliers: true,
            second_order_correction: true,
            max_soc: 4,
            soc_corrected_multipliers: true,
            backtrack_to_tiny_steps: false,
            max_refinement_steps: 8,
            exact_refinement: false,
            hessian_reuse: 1,
            print_level: 0,
            scaling_max_gradient: 100.0,
            acceptable_tolerance: 1e-6,
            acceptable_iterations: 15,
            acceptable_constraint_tolerance: 1e-2,
            acceptable_compl_tolerance: 1e-2,
            acceptable_dual_tolerance: 1e10,
            dual_tolerance: 1.0,
            compl_tolerance: 1e-4,
            watchdog_trigger: 10,
            watchdog_trial_iterations: 3,
            filter_reset_trigger: 5,
            max_filter_resets: 5,
            mu_strategy: MuStrategy::Monotone,
            adaptive_mu: AdaptiveMuOptions::default(),
        }
    }
}

impl SolverOptions {
    /// Checks every field; the error names the field, the accepted range and the value.
    pub fn validate(&self) -> Result<(), InputError> {
        InputError::check_range("tolerance", self.tolerance, 1e-14, 1.0, "")?;
        InputError::check_range("constraint_tolerance", self.constraint_tolerance, 1e-14, 1.0, "")?;
        if self.max_iterations == 0 {
            return Err(InputError::new("max_iterations", "must be at least 1, got 0"));
        }
        InputError::check_range("mu_init", self.mu_init, 1e-12, 1e6, "")?;
        InputError::check_range("warm_start_mu", self.warm_start_mu, 1e-14, 1e6, "")?;
        InputError::check_range("warm_start_bound_push", self.warm_start_bound_push, 1e-14, 0.5, "")?;
        InputError::check_range("bound_relax_factor", self.bound_relax_factor, 0.0, 1e-2, "")?;
        if !(self.scaling_max_gradient == 0.0 || (1e-6..=1e12).contains(&self.scaling_max_gradient)) {
            return Err(InputError::new(
                "scaling_max_gradient",
                format!("must be 0 (off) or between 1e-6 and 1e12, got {}", self.scaling_max_gradient),
            ));
        }
        InputError::check_range("acceptable_tolerance", self.acceptable_tolerance, 1e-14, 1e10, "")?;
        InputError::check_range("acceptable_constraint_tolerance", self.acceptable_constraint_tolerance, 1e-14, 1e10, "")?;
        InputError::check_range("acceptable_compl_tolerance", self.acceptable_compl_tolerance, 1e-14, 1e10, "")?;
        InputError::check_range("acceptable_dual_tolerance", self.acceptable_dual_tolerance, 1e-14, 1e20, "")?;
        InputError::check_range("dual_tolerance", self.dual_tolerance, 1e-14, 1e20, "")?;
        InputError::check_range("compl_tolerance", self.compl_tolerance, 1e-14, 1e10, "")?;
        if self.filter_reset_trigger == 0 {
            return Err(InputError::new("filter_reset_trigger", "must be at least 1, got 0"));
        }
        let a = &self.adaptive_mu;
        InputError::check_range("adaptive_mu.mu_max_fact", a.mu_max_fact, 1e-6, 1e12, "")?;
        if let Some(v) = a.mu_max {
            InputError::check_range("adaptive_mu.mu_max", v, 1e-10, 1e20, "")?;
        }
        InputError::check_range("adaptive_mu.sigma_max", a.sigma_max, 1.0, 1e6, "")?;
        InputError::check_range("adaptive_mu.sigma_min", a.sigma_min, 1e-12, 1.0, "")?;
        InputError::check_range("adaptive_mu.kkt_error_reduction", a.kkt_error_reduction, 1e-6, 1.0, "")?;
        InputError::check_range("adaptive_mu.monotone_init_factor", a.monotone_init_factor, 1e-6, 1e3, "")?;
        if a.kkt_error_iterations == 0 || a.kkt_error_iterations > 100 {
            return Err(InputError::new(
                "adaptive_mu.kkt_error_iterations",
                format!("must be between 1 and 100, got {}", a.kkt_error_iterations),
            ));
        }
        if a.max_section_steps > 100 {
            return Err(InputError::new(
                "adaptive_mu.max_section_steps",
                format!("must be between 0 and 100, got {}", a.max_section_steps),
            ));
        }
        if !(1..=HESSIAN_REUSE_MAX).contains(&self.hessian_reuse) {
            return Err(InputError::new("hessian_reuse", format!("must be between 1 and {HESSIAN_REUSE_MAX}, got {}", self.hessian_reuse)));
        }
        if self.max_refinement_steps > 100 {
            return Err(InputError::new(
                "max_refinement_steps",
                format!("must be between 0 and 100, got {}", self.max_refinement_steps),
            ));
        }
        Ok(())
    }
}

/// How a solve ended.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverStatus {
    /// The optimality error is below the tolerance.
    Solved,
    /// The optimality error stayed below the "acceptable" levels for
    /// [`SolverOptions::acceptable_iterations`] iterations in a row without reaching the
    /// tolerance (Ipopt's "Solved To Acceptable Level"), or the solve could go no further
    /// from an acceptable point.
    Acceptable,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The problem is (locally) infeasible: the feasibility-restoration problem converged (to
    /// the solver's tolerance) to a point whose constraint violation ‖g − proj g‖∞ is still
    /// above [`SolverOptions::constraint_tolerance`], i.e. a stationary point of the ℓ1
    /// violation that is not feasible.
    Infeasible,
    /// The restoration phase could not find a point acceptable to the filter (its own line
    /// search failed) although the violation is not known to be irreducible.
    RestorationFailed,
    /// NaN/∞ in the functions at the start, or a KKT system that could not be regularised.
    NumericalError,
    /// Inconsistent problem data (sizes, bounds, structure indices), with the reason.
    InvalidProblem(String),
    /// The progress callback asked to stop.
    UserStop,
}

/// The result of a solve: primal–dual point and how it was reached.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Variables (length n).
    pub x: Vec<f64>,
    /// Constraint multipliers λ (length m), sign convention ∇f + Jᵀλ − z_l + z_u = 0.
    pub lambda: Vec<f64>,
    /// Multipliers of the lower variable bounds (≥ 0; 0 where there is no bound).
    pub z_l: Vec<f64>,
    /// Multipliers of the upper variable bounds (≥ 0; 0 where there is no bound).
    pub z_u: Vec<f64>,
    /// Objective f(x).
    pub objective: f64,
    pub status: SolverStatus,
    /// Number of interior-point iterations (restoration iterations included).
    pub iterations: usize,
    /// ‖g(x) − proj_[g_l, g_u] g(x)‖∞ at the returned point.
    pub constraint_violation: f64,
    /// ‖∇f + Jᵀλ − z_l + z_u‖∞ at the returned point (free variables only).
    pub dual_infeasibility: f64,
    /// Number of numerical KKT factorisations.
    pub factorizations: usize,
    /// Evaluations of the Lagrangian Hessian by the main loop: one per iteration outside
    /// restoration with [`SolverOptions::hessian_reuse`] = 1, fewer with more (a restoration
    /// phase's own evaluations are not counted, nor are its iterations in this comparison).
    pub hessian_evaluations: usize,
    /// Iterations spent in the feasibility-restoration phase (included in `iterations`).
    pub restoration_iterations: usize,
    /// How often the adaptive μ strategy fell back from its oracle to the monotone rule (its
    /// globalisation found too little progress); 0 under [`MuStrategy::Monotone`].
    pub mu_monotone_fallbacks: usize,
    /// Iterations whose μ the adaptive strategy's oracle chose.
    pub mu_free_iterations: usize,
    /// Times the filter was emptied by the filter reset ([`SolverOptions::max_filter_resets`]).
    pub filter_resets: usize,
    /// One line per iteration when `print_level ≥ 1`.
    pub log: Vec<String>,
}

impl Solution {
    /// The primal–dual point of this solution, to warm-start a related solve.
    pub fn warm_start(&self) -> WarmStart {
        WarmStart {
            x: self.x.clone(),
            lambda: self.lambda.clone(),
            z_l: self.z_l.clone(),
            z_u: self.z_u.clone(),
        }
    }
}

/// A primal–dual starting point (for example a previous [`Solution`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WarmStart {
    pub x: Vec<f64>,
    pub lambda: Vec<f64>,
    pub z_l: Vec<f64>,
    pub z_u: Vec<f64>,
}

/// What the progress hook sees once per iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationInfo {
    pub iteration: usize,
    pub objective: f64,
    /// ‖c‖∞ of the internal (slack) formulation.
    pub constraint_violation: f64,
    /// Scaled dual infeasibility.
    pub dual_infeasibility: f64,
    /// Barrier parameter μ.
    pub mu: f64,
    /// Primal step length of the previous iteration.
    pub step: f64,
    /// Hessian regularisation δ_w of the previous iteration.
    pub regularization: f64,
    /// True inside the feasibility-restoration phase (then `objective` and
    /// `dual_infeasibility` are those of the restoration problem, `constraint_violation` that
    /// of its constraints c(x) − p + n = 0).
    pub restoration: bool,
    /// True when `mu` was chosen by the adaptive strategy's oracle (its free mode); false
    /// under the monotone rule, including the adaptive strategy's monotone fallback.
    pub mu_free_mode: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn default_options_are_valid_and_bad_ones_name_the_field() {
        assert!(SolverOptions::default().validate().is_ok());
        let e = SolverOptions { tolerance: -1.0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "tolerance");
        let e = SolverOptions { max_iterations: 0, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "max_iterations");
        let e = SolverOptions { mu_init: f64::NAN, ..Default::default() }.validate().unwrap_err();
        assert_eq!(e.field, "mu_init");
    }
}
