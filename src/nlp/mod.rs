//! A sparse primal–dual interior-point solver for smooth nonlinear programs, in the style of
//! Ipopt (Wächter & Biegler 2006, Math. Program. 106:25–57).
//!
//! The problem:
//!
//! ```text
//!     min_x  f(x)
//!     s.t.   g_l ≤ g(x) ≤ g_u      (a row with g_l = g_u is an equality; ±∞ allowed)
//!            x_l ≤ x ≤ x_u         (a variable with x_l = x_u is fixed and eliminated)
//! ```
//!
//! The user implements [`NlpProblem`] (values, gradient, sparse Jacobian, sparse lower-triangle
//! Hessian of the Lagrangian `obj_factor·f + Σ λᵢ gᵢ`). [`NlpSolver::solve`] returns a
//! [`Solution`] whose [`SolverStatus`] says how the solve ended; it never panics on a bad problem.
//!
//! Method (section numbers of Wächter & Biegler 2006):
//! - inequality rows get slacks `s`, `g(x) − s = 0`; bounds are handled by a log barrier with the
//!   monotone Fiacco–McCormick μ update (§2.1, Eq. 7) and the fraction-to-the-boundary rule (§2.2);
//! - the primal–dual Newton step solves the symmetric KKT system
//!   `[W + Σ + δ_w I, Aᵀ; A, −δ_c I]` by a sparse LDLᵀ factorisation (faer, AMD ordering,
//!   supernodal or simplicial as faer's flop ratio picks) whose symbolic analysis is computed
//!   once per problem structure and reused across iterations and solves; its inertia is read
//!   off the pivots and corrected by δ_w (§3.1); iterative refinement removes the static δ_c;
//! - a filter line search (§2.3–2.4: α_min of Eq. 23, second-order corrections, watchdog) with
//!   the feasibility-restoration phase of §3.3 (the ℓ1 restoration problem with proximity term,
//!   solved by this same method), which reports [`SolverStatus::Infeasible`] when it converges
//!   at a point that is not feasible;
//! - gradient-based problem scaling (§3.8) and Ipopt's termination tests (scaled error, unscaled
//!   violation, dual infeasibility and complementarity; "acceptable" levels). docs/solver.md
//!   compares every option with Ipopt's.

mod barrier;
mod convergence;
mod formulation;
mod ipm;
mod kkt;
mod linesearch;
mod options;
pub mod problems;
mod restoration;
mod scaling;

pub use ipm::NlpSolver;
pub use kkt::{time_kkt_factorisation, KktProfile, KktTiming};
pub use options::{
    AdaptiveMuOptions, IterationInfo, HESSIAN_REUSE_MAX, MuGlobalization, MuOracle, MuStrategy, Solution, SolverOptions, SolverStatus, WarmStart,
};

/// A smooth nonlinear program (see the module docs for the mathematical form).
///
/// Sparse structures are given as `(row, col)` pairs, computed once per solve; the value
/// callbacks fill the entries in the same order. Duplicate entries are summed.
pub trait NlpProblem {
    /// Number of variables `n`.
    fn n_variables(&self) -> usize;
    /// Number of constraint rows `m`.
    fn n_constraints(&self) -> usize;
    /// Bounds on the variables and the constraint rows (use `f64::INFINITY` for none).
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]);
    /// The starting point for a cold start (moved inside the bounds by the solver).
    fn initial_point(&self, x: &mut [f64]);
    /// Objective `f(x)`.
    fn objective(&self, x: &[f64]) -> f64;
    /// Gradient `∇f(x)` (dense, length `n`).
    fn gradient(&self, x: &[f64], grad: &mut [f64]);
    /// Constraint values `g(x)` (length `m`).
    fn constraints(&self, x: &[f64], g: &mut [f64]);
    /// Non-zeros `(row, col)` of the Jacobian `∂g/∂x`.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;
    /// Jacobian values in the order of [`NlpProblem::jacobian_structure`].
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]);
    /// Non-zeros `(row, col)` with `row ≥ col` of the Hessian of the Lagrangian.
    fn hessian_structure(&self) -> Vec<(usize, usize)>;
    /// Values of `obj_factor·∇²f + Σᵢ λᵢ ∇²gᵢ` in the order of [`NlpProblem::hessian_structure`].
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]);
}
