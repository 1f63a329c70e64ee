//! The sparse symmetric KKT matrix and its LDLᵀ factorisation (faer; AMD order; simplicial or
//! supernodal as faer's flop-ratio heuristic chooses).
//!
//! The pattern (lower triangle, compressed columns) is built once from the problem's Jacobian
//! and Hessian structures; every entry the solver writes has a precomputed slot. The symbolic
//! factorisation is computed once per pattern and reused for every numerical factorisation.

// Index loops mirror the equations (i: state, k: variable, p: point).
#![allow(clippy::needless_range_loop)]

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

use super::formulation::Layout;

/// A symmetric sparsity pattern, lower triangle in CSC, with slot lookup from triplets.
#[derive(Debug, Clone)]
pub(crate) struct SymPattern {
    pub dim: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
}

impl SymPattern {
    /// Builds the pattern from `(row, col)` triplets (any triangle; duplicates merged) and
    /// returns, for every triplet, its slot in the value array.
    pub fn from_triplets(dim: usize, entries: &[(usize, usize)]) -> (SymPattern, Vec<usize>) {
        let mut keyed: Vec<(usize, usize, usize)> = entries
            .iter()
            .enumerate()
            .map(|(k, &(r, c))| {
                let (r, c) = if r >= c { (r, c) } else { (c, r) };
                (c, r, k)
            })
            .collect();
        keyed.sort_unstable();
        let mut col_ptr = vec![0usize; dim + 1];
        let mut row_idx = Vec::with_capacity(keyed.len());
        let mut slot = vec![0usize; entries.len()];
        let mut last: Option<(usize, usize)> = None;
        for &(c, r, k) in &keyed {
            if last != Some((c, r)) {
                row_idx.push(r);
                col_ptr[c + 1] += 1;
                last = Some((c, r));
            }
            slot[k] = row_idx.len() - 1;
        }
        for j in 0..dim {
            col_ptr[j + 1] += col_ptr[j];
        }
        (SymPattern { dim, col_ptr, row_idx }, slot)
    }

    /// `y = K x` for the symmetric matrix with lower-triangle values `vals`.
    ///
    /// Column `j`'s own entry `y[j]` is accumulated in a register: the rows below the diagonal
    /// never alias it, so the additions happen in the same order as entry by entry (same
    /// result to the bit) without a load and store of `y[j]` per non-zero. This product runs
    /// in every iterative-refinement step.
    pub fn sym_mul(&self, vals: &[f64], x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.dim {
            let (a, b) = (self.col_ptr[j], self.col_ptr[j + 1]);
            let xj = x[j];
            let mut yj = y[j];
            for (&i, &v) in self.row_idx[a..b].iter().zip(&vals[a..b]) {
                if i == j {
                    yj += v * xj;
                } else {
                    y[i] += v * xj;
                    yj += v * x[i];
                }
            }
            y[j] = yj;
        }
    }
}

/// Inertia of a factorised symmetric matrix: counts of positive, negative and zero pivots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Inertia {
    pub positive: usize,
    pub negative: usize,
    pub zero: usize,
}

/// Symbolic analysis plus numeric factor storage for one pattern.
pub(crate) struct LdltFactor {
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    buffer: MemBuffer,
    valid: bool,
}

impl LdltFactor {
    /// Symbolic analysis (AMD ordering, elimination tree, column counts), done once.
    pub fn analyse(p: &SymPattern) -> Option<LdltFactor> {
        Self::analyse_with(p, CholeskySymbolicParams::default())
    }

    fn analyse_with(p: &SymPattern, params: CholeskySymbolicParams<'_>) -> Option<LdltFactor> {
        let sym = SymbolicSparseColMatRef::new_checked(p.dim, p.dim, &p.col_ptr, None, &p.row_idx);
        let symbolic =
            factorize_symbolic_cholesky(sym, Side::Lower, SymmetricOrdering::Amd, params).ok()?;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Spec::<LdltParams, f64>::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let l_values = vec![0.0; symbolic.len_val()];
        Some(LdltFactor { symbolic, l_values, buffer: MemBuffer::new(req), valid: false })
    }

    /// Numeric LDLᵀ of the matrix with pattern `p` and values `vals`; returns the inertia, or
    /// `None` on a zero or non-finite pivot.
    pub fn factor(&mut self, p: &SymPattern, vals: &[f64]) -> Option<Inertia> {
        self.valid = false;
        if vals.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let sym = SymbolicSparseColMatRef::new_checked(p.dim, p.dim, &p.col_ptr, None, &p.row_idx);
        let a = SparseColMatRef::new(sym, vals);
        let stack = MemStack::new(&mut self.buffer);
        let res = self.symbolic.factorize_numeric_ldlt(
            &mut self.l_values,
            a,
            Side::Lower,
            LdltRegularization::default(),
            Par::Seq,
            stack,
            Spec::<LdltParams, f64>::default(),
        );
        if res.is_err() {
            return None;
        }
        // Read the pivots d_k: the simplicial factor stores d_k first in column k; a supernode
        // stores a dense column-major block whose diagonal holds its pivots.
        // Pivots are compared with exact zero: the solver's static δ_c keeps the constraint
        // block away from singular, and a relative threshold would misread −δ_c as zero.
        let mut inertia = Inertia { positive: 0, negative: 0, zero: 0 };
        let mut count = |d: f64| -> bool {
            if !d.is_finite() {
                return false;
            }
            if d == 0.0 {
                inertia.zero += 1;
            } else if d > 0.0 {
                inertia.positive += 1;
            } else {
                inertia.negative += 1;
            }
            true
        };
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(sy) => {
                let cp = sy.col_ptr();
                for k in 0..p.dim {
                    if !count(self.l_values[cp[k]]) {
                        return None;
                    }
                }
            }
            SymbolicCholeskyRaw::Supernodal(sy) => {
                let begin = sy.supernode_begin();
                let end = sy.supernode_end();
                let vp = sy.col_ptr_for_val();
                for sn in 0..sy.n_supernodes() {
                    let ncols = end[sn] - begin[sn];
                    let nrows = ncols + sy.supernode(sn).pattern().len();
                    let block = &self.l_values[vp[sn]..vp[sn + 1]];
                    for j in 0..ncols {
                        if !count(block[j * nrows + j]) {
                            return None;
                        }
                    }
                }
            }
        }
        self.valid = true;
        Some(inertia)
    }

    /// The size and cost of this factorisation of the pattern `p`.
    pub fn profile(&self, p: &SymPattern) -> KktProfile {
        // Σ c_j² over the columns, c_j the column's entries below the diagonal (explicit zeros
        // of merged supernodes included): the multiply-adds of the numeric factorisation.
        let mut flops = 0.0;
        let mut supernodes = 0;
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(sy) => {
                let cp = sy.col_ptr();
                for k in 0..p.dim {
                    let c = (cp[k + 1] - cp[k]).saturating_sub(1) as f64;
                    flops += c * c;
                }
            }
            SymbolicCholeskyRaw::Supernodal(sy) => {
                let (begin, end) = (sy.supernode_begin(), sy.supernode_end());
                supernodes = sy.n_supernodes();
                for sn in 0..supernodes {
                    let (ncols, below) = (end[sn] - begin[sn], sy.supernode(sn).pattern().len());
                    for j in 0..ncols {
                        let c = (ncols - 1 - j + below) as f64;
                        flops += c * c;
                    }
                }
            }
        }
        KktProfile { dimension: p.dim, matrix_entries: p.row_idx.len(), factor_entries: self.symbolic.len_val(), supernodes, flops }
    }

    /// Solves `K x = rhs` in place with the last successful factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        debug_assert!(self.valid);
        let n = rhs.len();
        let ldlt = faer::sparse::linalg::cholesky::LdltRef::new(&self.symbolic, &self.l_values);
        let stack = MemStack::new(&mut self.buffer);
        ldlt.solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(rhs, n, 1), Par::Seq, stack);
    }
}

/// Size and cost of one KKT factorisation ([`crate::nlp::time_kkt_factorisation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KktProfile {
    /// Rows of the KKT matrix (free variables, slacks, constraint rows).
    pub dimension: usize,
    /// Stored entries of its lower triangle.
    pub matrix_entries: usize,
    /// Stored entries of the factor (with the dense blocks of its supernodes).
    pub factor_entries: usize,
    /// Supernodes of the factor (0 for a simplicial one).
    pub supernodes: usize,
    /// Multiply-adds of one numeric factorisation, Σ c_j² (c_j: the factor's entries below the
    /// diagonal in column j).
    pub flops: f64,
}

/// The KKT matrix of `problem`'s structure at its (clamped) initial point: the Hessian of the
/// objective alone, Σ = I on every free variable and slack, the static −δ_c: quasi-definite,
/// so it factorises without perturbation. Returns its profile and the median times (ms, read
/// with `now`) of `reps` numeric factorisations and of one solve with the factor (`reps`
/// samples of 20 solves). A factorisation without pivoting costs the same for any values of the
/// same pattern, so this times the solver's factorisations of that problem, and its solves (one
/// right-hand side; the solver makes one per refinement step). `None` if the symbolic analysis
/// or the factorisation fails.
pub fn time_kkt_factorisation<P: super::NlpProblem>(problem: &P, reps: usize, now: &dyn Fn() -> f64) -> Option<KktTiming> {
    use super::formulation::StructureKey;
    let (n, m) = (problem.n_variables(), problem.n_constraints());
    let (mut x_l, mut x_u, mut g_l, mut g_u) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    problem.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
    let key = StructureKey::from_bounds(problem.jacobian_structure(), problem.hessian_structure(), &x_l, &x_u, &g_l, &g_u);
    let lay = Layout::new(&key);
    let mut factor = LdltFactor::analyse(&lay.pattern)?;
    let mut x = vec![0.0; n];
    problem.initial_point(&mut x);
    for j in 0..n {
        x[j] = x[j].clamp(x_l[j], x_u[j]);
    }
    let mut jv = vec![0.0; key.jac.len()];
    problem.jacobian_values(&x, &mut jv);
    let mut hv = vec![0.0; key.hess.len()];
    problem.hessian_values(&x, 1.0, &vec![0.0; m], &mut hv);
    let profile = factor.profile(&lay.pattern);
    let vals = {
        let mut kkt = KktSystem::new(&lay, &mut factor, 0);
        kkt.assemble(Some(&hv), &vec![1.0; lay.nw], 0.0, &jv, DELTA_C_STATIC);
        kkt.vals
    };
    factor.factor(&lay.pattern, &vals)?;
    let factorisations: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t = now();
            std::hint::black_box(factor.factor(&lay.pattern, &vals));
            now() - t
        })
        .collect();
    // The factor is valid: the timed factorisations repeat the first one's values.
    // Solves are timed in samples of several: one takes well under a millisecond, and a
    // browser's clock ticks in 0.1 ms.
    let rhs: Vec<f64> = (0..lay.pattern.dim).map(|i| (i as f64 * 0.37).sin()).collect();
    let solves: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t = now();
            for _ in 0..SOLVES_PER_SAMPLE {
                let mut x = rhs.clone();
                factor.solve(std::hint::black_box(&mut x));
            }
            (now() - t) / SOLVES_PER_SAMPLE as f64
        })
        .collect();
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    Some(KktTiming { profile, factor_ms: median(factorisations), solve_ms: median(solves) })
}

/// Solves per timed sample in [`time_kkt_factorisation`].
const SOLVES_PER_SAMPLE: usize = 20;

/// [`time_kkt_factorisation`]'s result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KktTiming {
    pub profile: KktProfile,
    /// Median of one numeric factorisation, ms.
    pub factor_ms: f64,
    /// Median of one solve with the factor ([`LdltFactor::solve`], one right-hand side), ms.
    pub solve_ms: f64,
}

/// Static δ_c: makes the KKT matrix quasi-definite (always factorisable without pivoting); the
/// solve removes it again by iterative refinement against the matrix without it.
pub(crate) const DELTA_C_STATIC: f64 = 1e-8;
/// Ipopt `residual_ratio_singular`: a solve whose residual ratio against the matrix without
/// δ_c stays above this after refinement finds that matrix singular, and the step solves the
/// regularised system; above this even against the factored (regularised) matrix, the
/// factorisation is not trusted and the caller perturbs the matrix further.
const RESIDUAL_RATIO_SINGULAR: f64 = 1e-5;
/// Ipopt `min_refinement_steps`: every solve is refined at least once.
const MIN_REFINEMENT_STEPS: usize = 1;
/// Ipopt `residual_ratio_max`: refinement stops once Ipopt's residual ratio is below this.
const RESIDUAL_RATIO_MAX: f64 = 1e-10;
/// Ipopt `residual_improvement_factor`: refinement stops when a step reduces the residual by
/// less than this factor.
const RESIDUAL_IMPROVEMENT_FACTOR: f64 = 0.999999999;

/// The KKT system `[W + Σ + δ_w I, Aᵀ; A, −δ_c I]` of the internal formulation, its
/// factorisation with inertia correction (Wächter & Biegler 2006 §3.1, Algorithm IC) and the
/// refined solve.
pub(crate) struct KktSystem<'a> {
    pub lay: &'a Layout,
    pub vals: Vec<f64>,
    pub factor: &'a mut LdltFactor,
    pub factorizations: usize,
    pub delta_w_last: f64,
    pub max_refine: usize,
    /// Set when the last solve found the matrix without δ_c singular (rank-deficient Jacobian):
    /// the step then solves the regularised system (Ipopt's δ_c > 0 case).
    pub singular_solves: usize,
    /// Makes the next factorisation start with a perturbation δ_w > 0 (a solve could not be
    /// trusted).
    pub force_perturbation: bool,
    /// Refine by GMRES to Ipopt's accuracy ([`crate::nlp::SolverOptions::exact_refinement`]).
    pub exact_refinement: bool,
    max_abs: f64,
}

impl<'a> KktSystem<'a> {
    pub fn new(lay: &'a Layout, factor: &'a mut LdltFactor, max_refine: usize) -> KktSystem<'a> {
        KktSystem {
            lay,
            vals: vec![0.0; lay.pattern.row_idx.len()],
            factor,
            factorizations: 0,
            delta_w_last: 0.0,
            max_refine,
            singular_solves: 0,
            force_perturbation: false,
            exact_refinement: false,
            max_abs: 0.0,
        }
    }

    /// Fills the KKT values: Hessian `hv` (or none), diagonal `diag_w` + δ_w, Jacobian, −δ_c.
    pub fn assemble(&mut self, hv: Option<&[f64]>, diag_w: &[f64], delta_w: f64, jv: &[f64], delta_c: f64) {
        let lay = self.lay;
        self.vals.iter_mut().for_each(|v| *v = 0.0);
        if let Some(hv) = hv {
            for (k, &s) in lay.slot_hess.iter().enumerate() {
                if s != usize::MAX {
                    self.vals[s] += hv[k];
                }
            }
        }
        for j in 0..lay.nw {
            self.vals[lay.slot_diag[j]] += diag_w[j] + delta_w;
        }
        for (k, &s) in lay.slot_jac.iter().enumerate() {
            if s != usize::MAX {
                self.vals[s] += jv[k];
            }
        }
        for &s in &lay.slot_slack {
            self.vals[s] -= 1.0;
        }
        for i in 0..lay.m {
            self.vals[lay.slot_diag[lay.nw + i]] -= delta_c;
        }
        self.max_abs = self.vals.iter().fold(0.0, |a, v| a.max(v.abs()));
    }

    /// Factorises with inertia correction (Wächter & Biegler 2006, Algorithm IC). Returns the
    /// δ_w and δ_c used, or `None` if no regularisation gave the right inertia. Zero pivots
    /// (a singular matrix) raise δ_c to `1e-8·μ^¼` (Ipopt `jacobian_regularization_value`,
    /// `_exponent`) before δ_w is touched.
    pub fn factor_with_correction(&mut self, hv: Option<&[f64]>, diag_w: &[f64], jv: &[f64], mu: f64) -> Option<(f64, f64)> {
        let (nw, m) = (self.lay.nw, self.lay.m);
        let want = Inertia { positive: nw, negative: m, zero: 0 };
        let mut delta_c = if m > 0 { DELTA_C_STATIC } else { 0.0 };
        let mut delta_w = 0.0;
        let mut bumped_c = false;
        let forced = std::mem::take(&mut self.force_perturbation);
        for attempt in 0..80 {
            let inertia = if forced && attempt == 0 {
                None // a solve with the unperturbed matrix was not trusted: perturb first
            } else {
                self.assemble(hv, diag_w, delta_w, jv, delta_c);
                self.factorizations += 1;
                self.factor.factor(&self.lay.pattern, &self.vals)
            };
            if inertia == Some(want) {
                if delta_w > 0.0 {
                    self.delta_w_last = delta_w;
                }
                return Some((delta_w, delta_c));
            }
            let singular = inertia.map(|i| i.zero > 0).unwrap_or(true);
            if singular && !bumped_c && m > 0 {
                // Ipopt's 1e-8·μ^¼ is below our static δ_c; 1e-6 is the measured floor that
                // keeps the sit-to-stand KKT systems factorisable without many δ_w retries.
                delta_c = delta_c.max(1e-8 * mu.powf(0.25)).max(1e-6);
                bumped_c = true;
                if attempt == 0 && !forced {
                    continue;
                }
            }
            delta_w = if delta_w == 0.0 {
                if self.delta_w_last == 0.0 {
                    1e-4
                } else {
                    (self.delta_w_last / 3.0).max(1e-20)
                }
            } else if self.delta_w_last == 0.0 {
                delta_w * 100.0
            } else {
                delta_w * 8.0
            };
            if delta_w > 1e40 {
                return None;
            }
        }
        None
    }

    /// `rhs − K x` with K the assembled matrix, minus its −δ_c block if `remove_delta_c`.
    fn residual(&self, rhs: &[f64], x: &[f64], delta_c: f64, remove_delta_c: bool) -> Vec<f64> {
        let lay = self.lay;
        let mut kx = vec![0.0; rhs.len()];
        lay.pattern.sym_mul(&self.vals, x, &mut kx);
        let mut r: Vec<f64> = rhs.iter().zip(&kx).map(|(b, k)| b - k).collect();
        if remove_delta_c {
            for i in 0..lay.m {
                r[lay.nw + i] -= delta_c * x[lay.nw + i]; // undo −δ_c in K x
            }
        }
        r
    }

    /// Plain iterative refinement of `x` (at most `max_refine` steps, each kept only if it
    /// reduces the residual, stopped by a step that does not halve it); returns the final
    /// residual ratio ‖r‖∞ / (‖b‖∞ + ‖K‖max·‖x‖∞).
    fn refine_plain(&mut self, rhs: &[f64], x: &mut Vec<f64>, delta_c: f64, remove_delta_c: bool) -> f64 {
        let bnorm = norm_inf(rhs);
        let ratio = |r: &[f64], x: &[f64], max_abs: f64| norm_inf(r) / (bnorm + max_abs * norm_inf(x)).max(1e-300);
        let mut r = self.residual(rhs, x, delta_c, remove_delta_c);
        let mut rnorm = norm_inf(&r);
        for _ in 0..self.max_refine {
            if !(rnorm > 1e-14 * bnorm.max(1.0)) {
                break;
            }
            let mut dx = r.clone();
            self.factor.solve(&mut dx);
            let xn: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + b).collect();
            let rn = self.residual(rhs, &xn, delta_c, remove_delta_c);
            let rnn = norm_inf(&rn);
            if !(rnn < rnorm) {
                break;
            }
            let improved = rnn < 0.5 * rnorm;
            *x = xn;
            r = rn;
            rnorm = rnn;
            if !improved {
                break;
            }
        }
        ratio(&r, x, self.max_abs)
    }

    /// Refines `x` against the matrix (without its −δ_c block if `remove_delta_c`): with
    /// [`crate::nlp::SolverOptions::exact_refinement`] by GMRES with the factorisation as
    /// preconditioner, for at most `max_refine` solves; returns the final
    /// residual ratio ‖r‖∞ / (‖b‖∞ + ‖K‖max·‖x‖∞) (the singularity test's measure).
    ///
    /// Stopping follows Ipopt's iterative refinement (`PDFullSpaceSolver`): until Ipopt's
    /// residual ratio ‖r‖∞ / (min(‖x‖∞, 10⁶‖b‖∞) + ‖b‖∞) is at most `residual_ratio_max` =
    /// 1e-10, or a step no longer reduces the residual (`residual_improvement_factor`), or after
    /// `max_refinement_steps`. Ipopt factorises the matrix itself (δ_c = 0, with pivoting), so
    /// its refinement only cleans up rounding; ours has to remove the static δ_c, and plain
    /// refinement (x ← x + K_δ⁻¹ r) does that by a factor ‖δ_c K_δ⁻¹ E‖ per step, which is near
    /// 1 when the Jacobian rows of nearly active inequalities are nearly dependent (sit-to-stand
    /// on 100 segments: 0.67–0.92 per step, leaving residuals of 1e-6–2e-5 in the constraint
    /// rows, the size of the slacks there, and so a wrong fraction-to-the-boundary step). The
    /// steps are therefore combined by GMRES (right-preconditioned by the factor, which
    /// minimises ‖r‖₂ over the span of the same preconditioned residuals that plain refinement
    /// adds up, so it is never worse in that norm): one solve and one product per step. Near
    /// degenerate active rows it gives the undamped (large) multiplier step that plain
    /// refinement's early stop used to damp (docs/solver.md, "Against Ipopt").
    fn refine(&mut self, rhs: &[f64], x: &mut Vec<f64>, delta_c: f64, remove_delta_c: bool) -> f64 {
        if !self.exact_refinement {
            return self.refine_plain(rhs, x, delta_c, remove_delta_c);
        }
        let bnorm = norm_inf(rhs);
        let ratio = |r: &[f64], x: &[f64], max_abs: f64| norm_inf(r) / (bnorm + max_abs * norm_inf(x)).max(1e-300);
        let ipopt_ratio = |r: &[f64], x: &[f64]| {
            let den = norm_inf(x).min(1e6 * bnorm) + bnorm;
            if den > 0.0 {
                norm_inf(r) / den
            } else {
                norm_inf(r)
            }
        };
        let dim = rhs.len();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(u, v)| u * v).sum::<f64>();
        let x0 = x.clone();
        let r0 = self.residual(rhs, &x0, delta_c, remove_delta_c);
        let mut best_r = r0.clone();
        let mut best_ratio = ipopt_ratio(&r0, &x0);
        let beta = dot(&r0, &r0).sqrt();
        if self.max_refine == 0 || !(beta > 0.0) {
            return ratio(&best_r, x, self.max_abs);
        }
        // Arnoldi basis V (residual space), preconditioned directions Z = K_δ⁻¹ V, the
        // Hessenberg matrix reduced by Givens rotations (cs, sn) to R, and g = Qᵀ β e₁.
        let mut v: Vec<Vec<f64>> = vec![r0.iter().map(|a| a / beta).collect()];
        let mut z: Vec<Vec<f64>> = Vec::new();
        let mut r_cols: Vec<Vec<f64>> = Vec::new();
        let (mut cs, mut sn): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
        let mut g = vec![beta];
        let mut res_old = beta;
        for k in 0..self.max_refine {
            let mut zk = v[k].clone();
            self.factor.solve(&mut zk);
            if zk.iter().any(|a| !a.is_finite()) {
                break;
            }
            // w = K₀ z_k (K₀: the matrix the residual is taken against).
            let zero = vec![0.0; dim];
            let mut w: Vec<f64> = self.residual(&zero, &zk, delta_c, remove_delta_c).iter().map(|a| -a).collect();
            let mut h = vec![0.0; k + 2];
            for i in 0..=k {
                h[i] = dot(&w, &v[i]);
                for (wj, vj) in w.iter_mut().zip(&v[i]) {
                    *wj -= h[i] * vj;
                }
            }
            h[k + 1] = dot(&w, &w).sqrt();
            for i in 0..k {
                let t = cs[i] * h[i] + sn[i] * h[i + 1];
                h[i + 1] = -sn[i] * h[i] + cs[i] * h[i + 1];
                h[i] = t;
            }
            let rho = h[k].hypot(h[k + 1]);
            if !(rho > 0.0) {
                break;
            }
            let (c, s_) = (h[k] / rho, h[k + 1] / rho);
            cs.push(c);
            sn.push(s_);
            h[k] = rho;
            let gk = g[k];
            g[k] = c * gk;
            g.push(-s_ * gk);
            z.push(zk);
            r_cols.push(h[..=k].to_vec());
            // x_k = x₀ + Z y with R y = g (back substitution), and its true residual.
            let mut y = g[..=k].to_vec();
            for i in (0..=k).rev() {
                for j in i + 1..=k {
                    y[i] -= r_cols[j][i] * y[j];
                }
                y[i] /= r_cols[i][i];
            }
            let mut xk = x0.clone();
            for (yj, zj) in y.iter().zip(&z) {
                for (a, b) in xk.iter_mut().zip(zj) {
                    *a += yj * b;
                }
            }
            if xk.iter().any(|a| !a.is_finite()) {
                break;
            }
            let rk = self.residual(rhs, &xk, delta_c, remove_delta_c);
            let rat = ipopt_ratio(&rk, &xk);
            if rat < best_ratio {
                best_ratio = rat;
                best_r = rk;
                *x = xk;
            }
            let res = g[k + 1].abs();
            if (k + 1 >= MIN_REFINEMENT_STEPS && !(best_ratio > RESIDUAL_RATIO_MAX)) || !(res < RESIDUAL_IMPROVEMENT_FACTOR * res_old) || !(h[k + 1] > 0.0) {
                break;
            }
            res_old = res;
            v.push(w.iter().map(|a| a / h[k + 1]).collect());
        }
        ratio(&best_r, x, self.max_abs)
    }

    /// Solves with the current factor, refining against the matrix without δ_c. If that
    /// matrix is singular (the refinement cannot reach `RESIDUAL_RATIO_SINGULAR`), the step
    /// solves the regularised system instead; `None` if even that residual is above it (the
    /// factorisation is not to be trusted).
    pub fn solve(&mut self, rhs: &[f64], delta_c: f64) -> Option<Vec<f64>> {
        let mut x = rhs.to_vec();
        self.factor.solve(&mut x);
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        if self.max_refine == 0 {
            return Some(x);
        }
        let x0 = x.clone();
        let ratio = self.refine(rhs, &mut x, delta_c, delta_c > 0.0);
        if ratio <= RESIDUAL_RATIO_SINGULAR && !(self.exact_refinement && delta_c > 0.0 && self.multipliers_blow_up(&x0, &x)) {
            return Some(x);
        }
        // Rank-deficient constraints: keep δ_c in the model.
        self.singular_solves += 1;
        let mut x = x0;
        let ratio = if delta_c > 0.0 { self.refine(rhs, &mut x, delta_c, false) } else { ratio };
        (ratio <= RESIDUAL_RATIO_SINGULAR && x.iter().all(|v| v.is_finite())).then_some(x)
    }
}

/// With exact refinement: the solve without δ_c is taken as numerically singular when its
/// multiplier block exceeds the regularised solve's by this factor (the nearly dependent active
/// rows of docs/solver.md, "Against Ipopt": 2.7e5 against 5e-3).
const MULTIPLIER_BLOW_UP: f64 = 1e3;

impl KktSystem<'_> {
    fn multipliers_blow_up(&self, regularised: &[f64], exact: &[f64]) -> bool {
        let nw = self.lay.nw;
        let a = norm_inf(&regularised[nw..]);
        let b = norm_inf(&exact[nw..]);
        b > MULTIPLIER_BLOW_UP * a.max(1.0)
    }
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a.max(b.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_indefinite_kkt_and_counts_its_inertia() {
        // K = [[4,1,1],[1,3,1],[1,1,0]]: two positive and one negative eigenvalue.
        let entries = [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2), (0, 1)];
        let (p, slot) = SymPattern::from_triplets(3, &entries);
        let mut vals = vec![0.0; p.row_idx.len()];
        for (k, v) in [4.0, 0.5, 3.0, 1.0, 1.0, 0.0, 0.5].iter().enumerate() {
            vals[slot[k]] += v; // (1,0) given twice, once as (0,1): summed to 1
        }
        let mut f = LdltFactor::analyse(&p).unwrap();
        let inertia = f.factor(&p, &vals).unwrap();
        assert_eq!(inertia, Inertia { positive: 2, negative: 1, zero: 0 });
        let x_true = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        p.sym_mul(&vals, &x_true, &mut b);
        assert_eq!(b, [4.0 - 2.0 + 0.5, 1.0 - 6.0 + 0.5, 1.0 - 2.0]);
        f.solve(&mut b);
        for i in 0..3 {
            assert!((b[i] - x_true[i]).abs() < 1e-12, "{b:?}");
        }
    }

    /// The profile's multiply-adds, Σ c_j², against an independent count: the fill of the
    /// simplicial factor found by eliminating the permuted graph column by column (the
    /// structure of column j is its own lower entries and its children's structures). The
    /// supernodal factor counts at least as many (its dense blocks keep explicit zeros).
    #[test]
    fn the_factor_profile_counts_the_multiply_adds_of_the_elimination() {
        use faer::sparse::linalg::SupernodalThreshold;
        let (n, m) = (90, 40);
        let mut entries = Vec::new();
        for i in 0..n {
            entries.push((i, i));
            if i > 0 {
                entries.push((i, i - 1));
            }
        }
        for r in 0..m {
            for k in 0..3 {
                entries.push((n + r, (r * 5 + k * 23) % n));
            }
            entries.push((n + r, n + r));
        }
        let (p, _) = SymPattern::from_triplets(n + m, &entries);
        let simplicial = CholeskySymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL, ..Default::default() };
        let f = LdltFactor::analyse_with(&p, simplicial).unwrap();
        let prof = f.profile(&p);
        // Independent count over the same ordering.
        let dim = p.dim;
        let perm: Vec<usize> = match f.symbolic.perm() {
            Some(pm) => pm.arrays().0.iter().map(|&i| i as usize).collect(),
            None => (0..dim).collect(),
        };
        let mut pos = vec![0; dim];
        for (k, &v) in perm.iter().enumerate() {
            pos[v] = k;
        }
        let mut adj = vec![std::collections::BTreeSet::new(); dim];
        for j in 0..dim {
            for k in p.col_ptr[j]..p.col_ptr[j + 1] {
                let i = p.row_idx[k];
                if i != j {
                    adj[pos[i]].insert(pos[j]);
                    adj[pos[j]].insert(pos[i]);
                }
            }
        }
        let mut structure: Vec<std::collections::BTreeSet<usize>> = vec![Default::default(); dim];
        let mut children = vec![Vec::new(); dim];
        let (mut count, mut entries_below) = (0.0, 0);
        for j in 0..dim {
            let mut st: std::collections::BTreeSet<usize> = adj[j].iter().copied().filter(|&i| i > j).collect();
            for &c in &children[j] {
                let sc: &std::collections::BTreeSet<usize> = &structure[c];
                st.extend(sc.iter().copied().filter(|&i| i > j));
            }
            if let Some(&parent) = st.iter().next() {
                children[parent].push(j);
            }
            count += (st.len() * st.len()) as f64;
            entries_below += st.len();
            structure[j] = st;
        }
        assert_eq!(prof.flops, count);
        assert_eq!(prof.factor_entries, dim + entries_below);
        assert_eq!((prof.dimension, prof.supernodes), (n + m, 0));
        assert!(count > (n + 3 * m) as f64, "some fill: {count}");
        let supernodal = CholeskySymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
        let g = LdltFactor::analyse_with(&p, supernodal).unwrap().profile(&p);
        assert!(g.supernodes > 0 && g.supernodes < dim && g.flops >= count, "{g:?}");
    }

    /// HS071's KKT matrix: 4 free variables, 1 slack (the inequality row), 2 rows; it
    /// factorises, and the timings are medians of the repetitions (a clock that advances 1.5
    /// per reading).
    #[test]
    fn the_kkt_factorisation_is_timed_on_the_problems_pattern() {
        let clock = std::cell::Cell::new(0.0);
        let now = || {
            clock.set(clock.get() + 1.5);
            clock.get()
        };
        let t = time_kkt_factorisation(&crate::nlp::problems::Hs071, 5, &now).unwrap();
        let prof = t.profile;
        assert_eq!(prof.dimension, 4 + 1 + 2);
        assert!(prof.matrix_entries > 7 + 8 && prof.flops > 0.0, "{prof:?}");
        assert_eq!(t.factor_ms, 1.5, "each repetition reads the clock twice");
        assert_eq!(t.solve_ms, 1.5 / 20.0, "each sample of 20 solves reads it twice");
    }

    #[test]
    fn simplicial_and_supernodal_factors_give_the_same_inertia_and_solution() {
        use faer::sparse::linalg::SupernodalThreshold;
        // A KKT-like matrix: H (tridiagonal, one negative-curvature direction removed by the
        // diagonal shift) over n = 120, A with 3 entries per row for m = 80 rows, −1e-8 I.
        let (n, m) = (120, 80);
        let mut entries = Vec::new();
        let mut values = Vec::new();
        for i in 0..n {
            entries.push((i, i));
            values.push(4.0 + (i % 7) as f64);
            if i > 0 {
                entries.push((i, i - 1));
                values.push(-1.0);
            }
        }
        for r in 0..m {
            for k in 0..3 {
                entries.push((n + r, (r * 3 + k * 17) % n));
                values.push(1.0 + 0.1 * k as f64 + 0.01 * r as f64);
            }
            entries.push((n + r, n + r));
            values.push(-1e-8);
        }
        let (p, slot) = SymPattern::from_triplets(n + m, &entries);
        let mut vals = vec![0.0; p.row_idx.len()];
        for (k, v) in values.iter().enumerate() {
            vals[slot[k]] += v;
        }
        let x_true: Vec<f64> = (0..n + m).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; n + m];
        p.sym_mul(&vals, &x_true, &mut b);
        for threshold in [SupernodalThreshold::FORCE_SIMPLICIAL, SupernodalThreshold::FORCE_SUPERNODAL] {
            let params = CholeskySymbolicParams { supernodal_flop_ratio_threshold: threshold, ..Default::default() };
            let mut f = LdltFactor::analyse_with(&p, params).unwrap();
            let inertia = f.factor(&p, &vals).unwrap();
            assert_eq!(inertia, Inertia { positive: n, negative: m, zero: 0 }, "{threshold:?}");
            let mut x = b.clone();
            f.solve(&mut x);
            // The −1e-8 block costs digits (error ≈ 1e-5 here); two steps of iterative
            // refinement, as the solver does, recover them.
            for _ in 0..2 {
                let mut kx = vec![0.0; n + m];
                p.sym_mul(&vals, &x, &mut kx);
                let mut r: Vec<f64> = b.iter().zip(&kx).map(|(a, c)| a - c).collect();
                f.solve(&mut r);
                x.iter_mut().zip(&r).for_each(|(a, d)| *a += d);
            }
            let err = x.iter().zip(&x_true).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(err < 1e-10, "{threshold:?}: error {err}");
            // An indefinite H (one large negative diagonal entry) shows one more negative pivot.
            let mut bad = vals.clone();
            bad[slot[0]] = -50.0;
            let inertia = f.factor(&p, &bad).unwrap();
            assert_eq!(inertia.negative, m + 1, "{threshold:?}");
        }
    }

    /// The static δ_c is removed by refinement against the matrix without it. Two variables
    /// pressed against their bounds (Σ = 1e9) and one equality row over both make
    /// A (W + Σ)⁻¹ Aᵀ = 2e-9, below δ_c = 1e-8: a plain refinement step then shrinks the
    /// residual by only δ_c / (δ_c + 2e-9) ≈ 0.83, and the old rule (stop when a step does not
    /// halve it) returned y and the step of the near-active variables several times too small. The solve must
    /// reach Ipopt's accuracy (residual ratio ≤ 1e-10) against the unperturbed matrix.
    #[test]
    fn refinement_removes_the_static_delta_c_when_it_converges_slowly() {
        use crate::nlp::formulation::StructureKey;
        let key = StructureKey {
            n: 2,
            m: 1,
            jac: vec![(0, 0), (0, 1)],
            hess: vec![(0, 0), (1, 1)],
            fixed: vec![false, false],
            inequality: vec![false],
        };
        let lay = Layout::new(&key);
        let mut factor = LdltFactor::analyse(&lay.pattern).unwrap();
        let mut kkt = KktSystem::new(&lay, &mut factor, 8);
        kkt.exact_refinement = true;
        let (hv, sigma, jv) = ([1.0, 1.0], [1e9, 1e9], [1.0, 1.0]);
        let (delta_w, delta_c) = kkt.factor_with_correction(Some(&hv), &sigma, &jv, 0.1).unwrap();
        assert_eq!((delta_w, delta_c), (0.0, DELTA_C_STATIC));
        let b = [1e9, 0.0, 0.0];
        let x = kkt.solve(&b, delta_c).unwrap();
        // The exact solution of [d 0 1; 0 d 1; 1 1 0] x = b, d = 1 + 1e9.
        let d = 1.0 + 1e9;
        let y = (b[0] + b[1] - d * b[2]) / 2.0;
        let exact = [(b[0] - y) / d, (b[1] - y) / d, y];
        let resid = [d * x[0] + x[2] - b[0], d * x[1] + x[2] - b[1], x[0] + x[1] - b[2]];
        let xnorm = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let bnorm = b.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let ratio = resid.iter().fold(0.0f64, |a, v| a.max(v.abs())) / (xnorm + bnorm);
        assert!(ratio <= 1e-10, "residual ratio {ratio:e}, x {x:?}, exact {exact:?}");
        for k in 0..3 {
            assert!((x[k] - exact[k]).abs() <= 1e-8 * exact[k].abs(), "x[{k}] = {:e}, exact {:e}", x[k], exact[k]);
        }
        // Plain refinement (the default) stops after one step that shrinks the residual by
        // ≈ 0.83 and is far off: the behaviour `exact_refinement` exists for.
        kkt.exact_refinement = false;
        let plain = kkt.solve(&b, delta_c).unwrap();
        assert!((plain[0] - exact[0]).abs() > 0.2 * exact[0].abs(), "plain refinement: {plain:?}");
    }

    /// Exact refinement on two nearly dependent rows (x₁ + x₂ and x₁ + (1 + 1e-7) x₂, W = I):
    /// the matrix without δ_c is regular but A W⁻¹ Aᵀ has an eigenvalue ≈ 5e-15, far below
    /// δ_c = 1e-8, and its exact solution has multipliers ≈ 1e14 (the blown-up step of
    /// docs/solver.md, "Against Ipopt"). The solve must take the matrix as numerically singular
    /// and return the regularised system's solution (multipliers ≈ 1e8), counted as singular.
    #[test]
    fn exact_refinement_keeps_delta_c_when_nearly_dependent_rows_blow_the_multipliers_up() {
        use crate::nlp::formulation::StructureKey;
        let key = StructureKey {
            n: 2,
            m: 2,
            jac: vec![(0, 0), (0, 1), (1, 0), (1, 1)],
            hess: vec![(0, 0), (1, 1)],
            fixed: vec![false, false],
            inequality: vec![false, false],
        };
        let lay = Layout::new(&key);
        let mut factor = LdltFactor::analyse(&lay.pattern).unwrap();
        let mut kkt = KktSystem::new(&lay, &mut factor, 8);
        kkt.exact_refinement = true;
        let eps = 1e-7;
        let (hv, sigma, jv) = ([1.0, 1.0], [0.0, 0.0], [1.0, 1.0, 1.0, 1.0 + eps]);
        let (delta_w, delta_c) = kkt.factor_with_correction(Some(&hv), &sigma, &jv, 0.1).unwrap();
        assert_eq!((delta_w, delta_c), (0.0, DELTA_C_STATIC));
        let b = [0.0, 0.0, 1.0, 0.0];
        let before = kkt.singular_solves;
        let x = kkt.solve(&b, delta_c).unwrap();
        assert_eq!(kkt.singular_solves, before + 1, "the blow-up is taken as singular: {x:?}");
        // The regularised system: x + Aᵀy = 0, A x − δ_c y = c.
        let a = [[1.0, 1.0], [1.0, 1.0 + eps]];
        let r_w = [x[0] + a[0][0] * x[2] + a[1][0] * x[3], x[1] + a[0][1] * x[2] + a[1][1] * x[3]];
        let r_c = [a[0][0] * x[0] + a[0][1] * x[1] - delta_c * x[2] - b[2], a[1][0] * x[0] + a[1][1] * x[1] - delta_c * x[3] - b[3]];
        let ymax = x[2].abs().max(x[3].abs());
        assert!(ymax < 1e10, "multipliers of the regularised system, not the exact one's ~1e14: {x:?}");
        for r in r_w.iter().chain(&r_c) {
            assert!(r.abs() <= 1e-6 * (1.0 + ymax * delta_c), "regularised residual {r:e}: {x:?}");
        }
    }
}
