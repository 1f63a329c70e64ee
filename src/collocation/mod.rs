//! Direct collocation for optimal control, in the vocabulary of OptimTraj (Kelly 2017).
//!
//! The problem, over `t ∈ [t0, tf]` (both may be free):
//!
//! ```text
//!   min  B(x(t0), x(tf)) + ∫ ( ‖r(t, x, u)‖² + ℓ(t, x, u) ) dt
//!   s.t. x' = f(t, x, u)                              dynamics
//!        c_l ≤ c(t, x, u) ≤ c_u                       path constraints (at every point)
//!        b_l ≤ b(x(t0), x(tf)) ≤ b_u                  boundary constraints
//!        bounds on t0, tf, x(t), x(t0), x(tf), u(t)
//! ```
//!
//! The user implements [`OcpFunctions`] once, generic over [`Scalar`]; the transcription
//! evaluates it with `f64` for values and with [`Dual<8>`](crate::scalar::Dual) in chunks of 8
//! seeded inputs per point for exact Jacobians, for any number of states and controls.
//! [`Method::Trapezoidal`] and [`Method::HermiteSimpson`] only supply weights and defect
//! stencils to the one transcription core ([`transcription`]). The NLP is solved by
//! [`crate::nlp::NlpSolver`].
//!
//! Implicit dynamics `0 = F(t, x, x', u)` are selected by [`OcpFunctions::dynamics_form`]
//! ([`DynamicsForm::Implicit`]): `x'` becomes a variable at every point and `F = 0` a
//! constraint there. The inverse-dynamics form can also be written explicitly by taking the
//! highest derivative (or its rate) as a control: states `(q, q', q'')`, control `q'''`,
//! linear dynamics, and the torque `τ = M(q) q'' + C + G` computed inside
//! [`OcpFunctions::path_residuals`] / [`OcpFunctions::path_constraints`]. The defects stay
//! linear and the cost a sum of squares, so the Gauss–Newton Hessian applies (see
//! [`bench_problem`]).

mod bench;
mod curvature;
mod method;
mod solution;
mod transcription;

pub use bench::{bench_problem, BenchOscillators};
pub use method::Method;
pub use solution::OcpSolution;
pub use transcription::Transcription;

use crate::error::InputError;
use crate::nlp::{IterationInfo, NlpSolver, SolverOptions};
use crate::scalar::Scalar;

/// The user's functions of an optimal-control problem. Every function is generic over the
/// scalar so that the transcription gets exact first derivatives by dual numbers.
pub trait OcpFunctions {
    /// Number of states.
    fn n_states(&self) -> usize;
    /// Number of controls.
    fn n_controls(&self) -> usize;
    /// Explicit dynamics `x' = f(t, x, u)`; `t` in seconds (the Jacobian ignores an explicit
    /// dependence on `t` when the initial or final time is free). Unused (write an empty body)
    /// when [`OcpFunctions::dynamics_form`] is [`DynamicsForm::Implicit`].
    fn dynamics<S: Scalar>(&self, t: f64, x: &[S], u: &[S], xdot: &mut [S]);
    /// Which form of the dynamics the transcription uses. Default explicit.
    fn dynamics_form(&self) -> DynamicsForm {
        DynamicsForm::Explicit
    }
    /// Implicit dynamics residual `F(t, x, x', u)` (one per state), driven to 0 at every point;
    /// the transcription adds `x'` as variables at every point, so the defects stay linear.
    fn implicit_dynamics<S: Scalar>(&self, _t: f64, _x: &[S], _xdot: &[S], _u: &[S], _residual: &mut [S]) {}
    /// Number of least-squares path residuals.
    fn n_path_residuals(&self) -> usize {
        0
    }
    /// Least-squares path cost: the integrand gets `‖r(t, x, u)‖²`.
    fn path_residuals<S: Scalar>(&self, _t: f64, _x: &[S], _u: &[S], _r: &mut [S]) {}
    /// A general scalar path-cost integrand `ℓ(t, x, u)`.
    fn path_cost<S: Scalar>(&self, _t: f64, _x: &[S], _u: &[S]) -> S {
        S::zero()
    }
    /// Number of path constraints.
    fn n_path_constraints(&self) -> usize {
        0
    }
    /// Path constraints `c(t, x, u)`, bounded by [`Bounds::path_constraint`].
    fn path_constraints<S: Scalar>(&self, _t: f64, _x: &[S], _u: &[S], _c: &mut [S]) {}
    /// Both [`Self::path_residuals`] and [`Self::path_constraints`] at one point (the transcription
    /// calls this where it needs both). Override it when the two share expensive work; it must
    /// give the same values as the two calls.
    fn path_residuals_and_constraints<S: Scalar>(&self, t: f64, x: &[S], u: &[S], r: &mut [S], c: &mut [S]) {
        if !r.is_empty() {
            self.path_residuals(t, x, u, r);
        }
        if !c.is_empty() {
            self.path_constraints(t, x, u, c);
        }
    }
    /// Times (s) at which the integrand jumps because a control is made to (e.g. the seat force,
    /// which must vanish from seat-off on). The quadrature then integrates each side of a jump
    /// with its own points ([`Method::weights_with_jumps`]); times outside the motion are ignored,
    /// and so are all of them when the initial or final time is free. Default none.
    fn jump_times(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Number of boundary constraints.
    fn n_boundary_constraints(&self) -> usize {
        0
    }
    /// Boundary constraints `b(x(t0), x(tf))`, bounded by [`Bounds::boundary_constraint`].
    fn boundary_constraints<S: Scalar>(&self, _x0: &[S], _xf: &[S], _c: &mut [S]) {}
    /// Boundary cost `B(x(t0), x(tf))`.
    fn boundary_cost<S: Scalar>(&self, _x0: &[S], _xf: &[S]) -> S {
        S::zero()
    }
}

/// The form of the dynamics (see [`OcpFunctions::dynamics_form`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DynamicsForm {
    /// `x' = f(t, x, u)` from [`OcpFunctions::dynamics`].
    Explicit,
    /// `0 = F(t, x, x', u)` from [`OcpFunctions::implicit_dynamics`], with `x'` as extra
    /// variables at every point (for inverse dynamics: no mass-matrix inversion).
    Implicit,
}

/// A closed interval `[lower, upper]` (equal ends fix the value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lower: f64,
    pub upper: f64,
}

impl Interval {
    /// The fixed value `v`.
    pub fn fixed(v: f64) -> Interval {
        Interval { lower: v, upper: v }
    }
}

/// Element-wise bounds on a vector; ±∞ for none.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxBounds {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

impl BoxBounds {
    /// `n` unbounded entries.
    pub fn free(n: usize) -> BoxBounds {
        BoxBounds { lower: vec![f64::NEG_INFINITY; n], upper: vec![f64::INFINITY; n] }
    }
    /// Fixed values.
    pub fn fixed(v: &[f64]) -> BoxBounds {
        BoxBounds { lower: v.to_vec(), upper: v.to_vec() }
    }
    /// Same interval for all `n` entries.
    pub fn uniform(n: usize, lower: f64, upper: f64) -> BoxBounds {
        BoxBounds { lower: vec![lower; n], upper: vec![upper; n] }
    }
    fn check(&self, field: &str, n: usize) -> Result<(), InputError> {
        for (name, v) in [("lower", &self.lower), ("upper", &self.upper)] {
            if v.len() != n {
                return Err(InputError::new(
                    format!("{field}.{name}"),
                    format!("has {} entries, expected {n}", v.len()),
                ));
            }
        }
        for i in 0..n {
            let (l, u) = (self.lower[i], self.upper[i]);
            if l.is_nan() || u.is_nan() || l > u || l == f64::INFINITY || u == f64::NEG_INFINITY {
                return Err(InputError::new(
                    format!("{field}[{i}]"),
                    format!("bounds [{l}, {u}] are empty or NaN, expected lower ≤ upper"),
                ));
            }
        }
        Ok(())
    }
}

/// Bounds, as in OptimTraj's `problem.bounds`. Times in seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    pub initial_time: Interval,
    pub final_time: Interval,
    /// On the state at every point.
    pub state: BoxBounds,
    pub initial_state: BoxBounds,
    pub final_state: BoxBounds,
    pub control: BoxBounds,
    pub path_constraint: BoxBounds,
    pub boundary_constraint: BoxBounds,
}

impl Bounds {
    /// Fixed times, free states and controls, path and boundary constraints as equalities
    /// `= 0`, sized for `functions`.
    pub fn new<F: OcpFunctions>(functions: &F, initial_time: f64, final_time: f64) -> Bounds {
        let (nx, nu) = (functions.n_states(), functions.n_controls());
        Bounds {
            initial_time: Interval::fixed(initial_time),
            final_time: Interval::fixed(final_time),
            state: BoxBounds::free(nx),
            initial_state: BoxBounds::free(nx),
            final_state: BoxBounds::free(nx),
            control: BoxBounds::free(nu),
            path_constraint: BoxBounds::fixed(&vec![0.0; functions.n_path_constraints()]),
            boundary_constraint: BoxBounds::fixed(&vec![0.0; functions.n_boundary_constraints()]),
        }
    }
}

/// An initial guess, as in OptimTraj: `state` has one row per state and one column per time
/// of `time`; `control` one row per control. Interpolated linearly onto the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Guess {
    /// Increasing times in seconds; the first and last give the guessed t0 and tf.
    pub time: Vec<f64>,
    pub state: Vec<Vec<f64>>,
    pub control: Vec<Vec<f64>>,
}

impl Guess {
    /// A straight line from `x0` at `t0` to `xf` at `tf`, with constant control `u`.
    pub fn linear(t0: f64, tf: f64, x0: &[f64], xf: &[f64], u: &[f64]) -> Guess {
        Guess {
            time: vec![t0, tf],
            state: x0.iter().zip(xf).map(|(a, b)| vec![*a, *b]).collect(),
            control: u.iter().map(|v| vec![*v, *v]).collect(),
        }
    }
}

/// The Hessian of the Lagrangian given to the NLP solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HessianMode {
    /// Exact: central finite differences of the dual-number gradients of the per-point
    /// Lagrangian (block-diagonal per point), plus the boundary block.
    Exact,
    /// Gauss–Newton for the residual cost, `2 JᵣᵀJᵣ` per point (positive semidefinite),
    /// plus the exact boundary-cost block; ignores the curvature of the dynamics, of `ℓ`
    /// and of the constraints.
    GaussNewton,
    /// Gauss–Newton for the cost (`2 JᵣᵀJᵣ` per point, the curvature of the residuals and of
    /// `ℓ` dropped) plus the curvature of the dynamics and constraints, `T Σᵢ μᵢ ∇²fᵢ +
    /// Σⱼ λⱼ ∇²cⱼ` per point and `Σ λ_b ∇²b` at the boundary (μ the defect multipliers summed
    /// with the stencil weights). Only the rows and variable pairs found curved when the
    /// problem is probed are differentiated, exactly: one recording of the point functions on
    /// a tape and one forward-over-reverse sweep along a vertex cover of the pairs per point
    /// (`collocation::curvature`); a row whose multiplier is at most
    /// [`CollocationOptions::curvature_threshold`] × 2σT·w_p is left out (a point with no
    /// such row keeps its Gauss–Newton block only).
    GaussNewtonConstraints,
    /// Exact, without finite differences: the whole per-point Lagrangian's Hessian
    /// (`σT·w_p(∇²ℓ + 2JᵣᵀJᵣ + 2Σₖ rₖ∇²rₖ) + T Σᵢ μᵢ ∇²fᵢ + Σⱼ λⱼ ∇²cⱼ`) as
    /// [`HessianMode::GaussNewtonConstraints`] computes its curvature terms: the residual rows
    /// (coefficient `2σT·w_p rₖ`) and ℓ (`σT·w_p`) join the dynamics and constraint rows on the
    /// tape, under the same [`CollocationOptions::curvature_threshold`]. The boundary block as
    /// [`HessianMode::Exact`].
    ExactTape,
}

/// Transcription and solver options, as in OptimTraj's `problem.options`.
#[derive(Clone, Debug, PartialEq)]
pub struct CollocationOptions {
    /// Default [`Method::HermiteSimpson`].
    pub method: Method,
    /// Number of grid segments (grid points = segments + 1). Default 25.
    pub segments: usize,
    /// Default [`HessianMode::Exact`].
    pub hessian: HessianMode,
    /// [`HessianMode::GaussNewtonConstraints`] only: a path-constraint or dynamics row whose
    /// multiplier (|λⱼ|, |T μᵢ|) is at most this times 2σT·w_p (the weight of the Gauss–Newton
    /// term at point p, whose residuals are O(1)) adds no curvature. 0 keeps every row with a
    /// non-zero multiplier. Default 1e-3 (measured in docs/solver.md, "Across meshes").
    pub curvature_threshold: f64,
    /// Integrate each side of the problem's [`OcpFunctions::jump_times`] with its own points
    /// ([`Method::weights_with_jumps`]) instead of the plain rule across them. Default off:
    /// measured on the sit-to-stand (docs/sit-to-stand.md, "The seat-off jump"), it changes the
    /// objective by 1–6 % but not the rate at which the outputs converge.
    pub jump_quadrature: bool,
    /// Split the grid at the problem's [`OcpFunctions::jump_times`] into phases: each phase gets
    /// its share of `segments` (uniform within it) and each jump a pair of nodes
    /// [`JUNCTION_GAP`] apart, the left and the right limit, so that the controls (and every
    /// point function) may jump there and each phase is collocated as a smooth problem
    /// (the NLP has one more point per jump). Default off (docs/sit-to-stand.md, "Junctions").
    pub junctions: bool,
    /// The NLP solver's settings (tolerance, iteration limit, …). Default
    /// [`SolverOptions::default`] with tolerance 1e-8.
    pub nlp: SolverOptions,
}

impl Default for CollocationOptions {
    fn default() -> Self {
        CollocationOptions {
            method: Method::HermiteSimpson,
            segments: 25,
            hessian: HessianMode::Exact,
            curvature_threshold: 1e-3,
            jump_quadrature: false,
            junctions: false,
            nlp: SolverOptions::default(),
        }
    }
}

impl CollocationOptions {
    pub fn validate(&self) -> Result<(), InputError> {
        if self.segments == 0 || self.segments > 100_000 {
            return Err(InputError::new(
                "options.segments",
                format!("must be between 1 and 100000, got {}", self.segments),
            ));
        }
        if !(self.curvature_threshold.is_finite() && self.curvature_threshold >= 0.0) {
            return Err(InputError::new(
                "options.curvature_threshold",
                format!("must be a finite number ≥ 0, got {}", self.curvature_threshold),
            ));
        }
        self.nlp.validate().map_err(|e| InputError::new(format!("options.nlp.{}", e.field), e.message))
    }
}

/// An optimal-control problem: functions, bounds, guess and options.
#[derive(Clone, Debug)]
pub struct OcpProblem<F: OcpFunctions> {
    pub functions: F,
    pub bounds: Bounds,
    pub guess: Guess,
    pub options: CollocationOptions,
}

impl<F: OcpFunctions> OcpProblem<F> {
    /// Checks every dimension and bound; the message names the field ("guess.state has 5
    /// rows, expected 6").
    pub fn validate(&self) -> Result<(), InputError> {
        let f = &self.functions;
        let (nx, nu) = (f.n_states(), f.n_controls());
        if nx == 0 {
            return Err(InputError::new("functions.n_states", "must be at least 1, got 0"));
        }
        self.options.validate()?;
        let b = &self.bounds;
        for (name, iv) in [("bounds.initial_time", b.initial_time), ("bounds.final_time", b.final_time)] {
            if !(iv.lower.is_finite() && iv.upper.is_finite() && iv.lower <= iv.upper) {
                return Err(InputError::new(
                    name,
                    format!("must be a finite interval with lower ≤ upper, got [{}, {}]", iv.lower, iv.upper),
                ));
            }
        }
        if b.final_time.lower <= b.initial_time.upper {
            return Err(InputError::new(
                "bounds.final_time",
                format!(
                    "lower bound {} must exceed the upper bound of bounds.initial_time {}",
                    b.final_time.lower, b.initial_time.upper
                ),
            ));
        }
        b.state.check("bounds.state", nx)?;
        b.initial_state.check("bounds.initial_state", nx)?;
        b.final_state.check("bounds.final_state", nx)?;
        b.control.check("bounds.control", nu)?;
        b.path_constraint.check("bounds.path_constraint", f.n_path_constraints())?;
        b.boundary_constraint.check("bounds.boundary_constraint", f.n_boundary_constraints())?;
        for i in 0..nx {
            for (name, bb) in [("bounds.initial_state", &b.initial_state), ("bounds.final_state", &b.final_state)] {
                if bb.lower[i].max(b.state.lower[i]) > bb.upper[i].min(b.state.upper[i]) {
                    return Err(InputError::new(
                        format!("{name}[{i}]"),
                        format!(
                            "[{}, {}] does not meet bounds.state[{i}] = [{}, {}]",
                            bb.lower[i], bb.upper[i], b.state.lower[i], b.state.upper[i]
                        ),
                    ));
                }
            }
        }
        let g = &self.guess;
        let nt = g.time.len();
        if nt < 2 {
            return Err(InputError::new("guess.time", format!("has {nt} entries, expected at least 2")));
        }
        if g.time.iter().any(|t| !t.is_finite()) || g.time.windows(2).any(|w| w[1] <= w[0]) {
            return Err(InputError::new("guess.time", "must be finite and strictly increasing"));
        }
        for (name, m, rows) in [("guess.state", &g.state, nx), ("guess.control", &g.control, nu)] {
            if m.len() != rows {
                return Err(InputError::new(name, format!("has {} rows, expected {rows}", m.len())));
            }
            for (i, row) in m.iter().enumerate() {
                if row.len() != nt {
                    return Err(InputError::new(
                        format!("{name}[{i}]"),
                        format!("has {} columns, expected {nt} (one per guess.time)", row.len()),
                    ));
                }
                if row.iter().any(|v| !v.is_finite()) {
                    return Err(InputError::new(format!("{name}[{i}]"), "contains NaN or infinity"));
                }
            }
        }
        Ok(())
    }
}

/// Normalised length of the segment between the two nodes of a junction (the left and the
/// right limit at a jump time, [`CollocationOptions::junctions`]): 1e-7 of the motion (0.16 µs of
/// a 1.6 s sit-to-stand), far above the 1e-9 s by which the problems tell the sides of a jump
/// apart and far below any segment.
pub const JUNCTION_GAP: f64 = 1e-7;

/// The segment lengths (normalised, sum 1) of the grid of `problem` with junctions
/// ([`CollocationOptions::junctions`]); `None` for the uniform grid (junctions off, no jump
/// inside the motion, a free initial or final time, or fewer segments than phases).
pub(crate) fn junction_mesh<F: OcpFunctions>(problem: &OcpProblem<F>) -> Option<Vec<f64>> {
    let o = &problem.options;
    let b = &problem.bounds;
    let fixed = b.initial_time.lower == b.initial_time.upper && b.final_time.lower == b.final_time.upper;
    let (t0, tf) = (b.initial_time.lower, b.final_time.lower);
    if !o.junctions || !fixed || !(tf > t0) {
        return None;
    }
    let mut cuts: Vec<f64> = problem.functions.jump_times().iter().map(|t| (t - t0) / (tf - t0)).filter(|&c| c > 1e-6 && c < 1.0 - 1e-6).collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let n = o.segments;
    if cuts.is_empty() || n < cuts.len() + 1 {
        return None;
    }
    let ends: Vec<f64> = std::iter::once(0.0).chain(cuts).chain(std::iter::once(1.0)).collect();
    let len: Vec<f64> = ends.windows(2).map(|w| w[1] - w[0]).collect();
    let mut count: Vec<usize> = len.iter().map(|l| ((l * n as f64).round() as usize).max(1)).collect();
    // the phases' shares to `n` in all: take from the most finely divided, give to the coarsest
    while count.iter().sum::<usize>() > n {
        let i = (0..len.len()).filter(|&i| count[i] > 1).min_by(|&a, &b| (len[a] / count[a] as f64).total_cmp(&(len[b] / count[b] as f64)))?;
        count[i] -= 1;
    }
    while count.iter().sum::<usize>() < n {
        let i = (0..len.len()).max_by(|&a, &b| (len[a] / count[a] as f64).total_cmp(&(len[b] / count[b] as f64)))?;
        count[i] += 1;
    }
    let mut h = Vec::with_capacity(n + len.len() - 1);
    for (i, (&l, &c)) in len.iter().zip(&count).enumerate() {
        let last = i + 1 == len.len();
        let l = if last { l } else { l - JUNCTION_GAP };
        h.extend(std::iter::repeat(l / c as f64).take(c));
        if !last {
            h.push(JUNCTION_GAP);
        }
    }
    Some(h)
}

/// Number of segments of the transcription of `problem`: `options.segments`, plus one per
/// junction.
pub(crate) fn transcribed_segments<F: OcpFunctions>(problem: &OcpProblem<F>) -> usize {
    junction_mesh(problem).map_or(problem.options.segments, |h| h.len())
}

/// Number of NLP variables of the transcription of `problem`.
fn n_nlp_variables<F: OcpFunctions>(problem: &OcpProblem<F>) -> usize {
    let f = &problem.functions;
    let per_point = f.n_states() + f.n_controls() + if f.dynamics_form() == DynamicsForm::Implicit { f.n_states() } else { 0 };
    2 + problem.options.method.n_points(transcribed_segments(problem)) * per_point
}

/// Solves optimal-control problems; keeps the NLP solver (and its symbolic factorisation)
/// between solves.
pub struct CollocationSolver {
    nlp: NlpSolver,
}

impl Default for CollocationSolver {
    fn default() -> Self {
        CollocationSolver::new()
    }
}

impl CollocationSolver {
    pub fn new() -> CollocationSolver {
        CollocationSolver {
            nlp: NlpSolver::new(SolverOptions::default()).expect("default options are valid"),
        }
    }

    /// Cold solve from `problem.guess`.
    pub fn solve<F: OcpFunctions>(&mut self, problem: &OcpProblem<F>) -> Result<OcpSolution, InputError> {
        self.run(problem, None)
    }

    /// Warm solve from a previous solution on the same method and grid (for example after a
    /// parameter change); interpolates it as a guess (as [`CollocationSolver::refine`]) when the
    /// grid differs, and solves cold when it holds no finite point.
    pub fn solve_warm<F: OcpFunctions>(
        &mut self,
        problem: &OcpProblem<F>,
        previous: &OcpSolution,
    ) -> Result<OcpSolution, InputError> {
        self.solve_warm_with_callback(problem, previous, &mut |_| true)
    }

    /// [`CollocationSolver::solve_warm`] with a progress hook, called once per NLP iteration
    /// whichever way the warm start goes; return `false` from it to stop (status `UserStop`).
    pub fn solve_warm_with_callback<F: OcpFunctions>(
        &mut self,
        problem: &OcpProblem<F>,
        previous: &OcpSolution,
        callback: &mut dyn FnMut(&IterationInfo) -> bool,
    ) -> Result<OcpSolution, InputError> {
        problem.validate()?;
        if !previous.nlp.x.iter().all(|v| v.is_finite()) || previous.time.len() < 2 {
            return self.solve_with_callback(problem, None, callback);
        }
        let o = &problem.options;
        let n_vars = n_nlp_variables(problem);
        if previous.method == o.method && previous.segments == transcribed_segments(problem) && previous.nlp.x.len() == n_vars {
            self.solve_with_callback(problem, Some(previous), callback)
        } else {
            self.refine_with_callback(problem, previous, callback)
        }
    }

    /// Mesh refinement: solves `problem` (typically with more segments) from the `coarse`
    /// solution, sampled through its interpolants at the new grid's density, as the guess.
    pub fn refine<F: OcpFunctions>(
        &mut self,
        problem: &OcpProblem<F>,
        coarse: &OcpSolution,
    ) -> Result<OcpSolution, InputError> {
        self.refine_with_callback(problem, coarse, &mut |_| true)
    }

    fn refine_with_callback<F: OcpFunctions>(
        &mut self,
        problem: &OcpProblem<F>,
        coarse: &OcpSolution,
        callback: &mut dyn FnMut(&IterationInfo) -> bool,
    ) -> Result<OcpSolution, InputError> {
        problem.validate()?;
        let usable = coarse.time.len() >= 2 && coarse.nlp.x.iter().all(|v| v.is_finite());
        if !usable {
            return self.solve_with_callback(problem, None, callback);
        }
        let n = 2 * problem.options.method.n_points(problem.options.segments);
        let guess = coarse.as_guess(n);
        self.nlp.set_options(problem.options.nlp.clone())?;
        let tr = Transcription::with_guess(problem, &guess);
        let sol = self.nlp.solve_with_callback(&tr, None, callback);
        Ok(tr.solution(sol))
    }

    /// Cold (`warm = None`) or warm solve on the same grid with a progress hook, called once per
    /// NLP iteration; return `false` from it to stop (status `UserStop`).
    pub fn solve_with_callback<F: OcpFunctions>(
        &mut self,
        problem: &OcpProblem<F>,
        warm: Option<&OcpSolution>,
        callback: &mut dyn FnMut(&IterationInfo) -> bool,
    ) -> Result<OcpSolution, InputError> {
        problem.validate()?;
        let o = &problem.options;
        let n_vars = n_nlp_variables(problem);
        let segments = transcribed_segments(problem);
        let warm = warm.filter(|p| {
            p.method == o.method && p.segments == segments && p.nlp.x.len() == n_vars && p.nlp.x.iter().all(|v| v.is_finite())
        });
        self.nlp.set_options(problem.options.nlp.clone())?;
        let tr = Transcription::new(problem);
        let ws = warm.map(|p| p.nlp.warm_start());
        let sol = self.nlp.solve_with_callback(&tr, ws.as_ref(), callback);
        Ok(tr.solution(sol))
    }

    fn run<F: OcpFunctions>(
        &mut self,
        problem: &OcpProblem<F>,
        warm: Option<&OcpSolution>,
    ) -> Result<OcpSolution, InputError> {
        self.solve_with_callback(problem, warm, &mut |_| true)
    }
}

