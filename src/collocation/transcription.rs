//! The shared direct-collocation core: variables, constraints, exact sparse Jacobian and
//! Hessian of the transcribed NLP, for any [`Method`].
//!
//! Variables `z = [t0, tf, x_0, u_0, x_1, u_1, …, x_{P−1}, u_{P−1}]` over the `P` points of
//! the method. Rows: defects (stencil-major, one per state), path constraints at every point,
//! boundary constraints. Objective `T Σ_p w_p (‖r_p‖² + ℓ_p) + B(x_0, x_{P−1})`, `T = tf − t0`.

// Index loops mirror the equations (i: state, k: variable, p: point).
#![allow(clippy::needless_range_loop)]

use std::cell::RefCell;

use super::curvature::{self, TapeVar};
use super::method::{Method, Stencil};
use super::solution::OcpSolution;
use super::{Bounds, DynamicsForm, Guess, HessianMode, OcpFunctions, OcpProblem};
use crate::nlp::{NlpProblem, Solution};
use crate::scalar::{Dual, Scalar};

/// Seeded inputs per dual-number evaluation.
const CHUNK: usize = 8;
type D = Dual<CHUNK>;
/// Seeded inputs per pass of the finite-difference curvature gradients (tests only).
#[cfg(test)]
const WIDE: usize = 32;

/// Values and first derivatives at one point, w.r.t. the point's `(x, u)`.
#[derive(Clone, Debug, Default)]
struct PointJac {
    f: Vec<f64>,
    jf: Vec<f64>,
    r: Vec<f64>,
    jr: Vec<f64>,
    l: f64,
    gl: Vec<f64>,
    c: Vec<f64>,
    jc: Vec<f64>,
}

/// Derivatives of all points and of the boundary functions at one `z`.
#[derive(Clone, Debug, Default)]
struct DerivCache {
    z: Vec<f64>,
    points: Vec<PointJac>,
    /// Boundary cost gradient w.r.t. (x_0, x_f).
    gb: Vec<f64>,
    cb: Vec<f64>,
    jb: Vec<f64>,
}

/// The collocation NLP of an [`OcpProblem`] (implements [`NlpProblem`]).
pub struct Transcription<'a, F: OcpFunctions> {
    f: &'a F,
    bounds: &'a Bounds,
    guess: &'a Guess,
    method: Method,
    segments: usize,
    /// Uniform segments (no junctions).
    uniform: bool,
    hessian: HessianMode,
    /// See [`super::CollocationOptions::curvature_threshold`].
    curvature_threshold: f64,
    nx: usize,
    nu: usize,
    /// Variables per point: x, u and, in the implicit form, x'.
    nz: usize,
    /// Implicit form: x' variables and F = 0 rows.
    implicit: bool,
    /// User path constraints (the implicit residual rows follow them).
    nc_user: usize,
    np: usize,
    nr: usize,
    nc: usize,
    nb: usize,
    tau: Vec<f64>,
    w: Vec<f64>,
    stencils: Vec<Stencil>,
    /// For every point, the (stencil, b) pairs that use its dynamics.
    b_of_point: Vec<Vec<(usize, f64)>>,
    n_def: usize,
    free_time: bool,
    sp: Sparsity,
    cache: RefCell<DerivCache>,
}

/// Structural non-zeros of the per-point and boundary functions, found once by probing the
/// dual-number Jacobians at several pseudo-random points (a coincidental zero at all probes
/// has probability zero for analytic functions).
#[derive(Clone, Debug, Default)]
struct Sparsity {
    /// Columns (within the point's (x, u)) of each dynamics row.
    jf: Vec<Vec<usize>>,
    /// Columns of each path-constraint row.
    jc: Vec<Vec<usize>>,
    /// Lower-triangle pairs of the per-point Hessian (exact or Gauss–Newton).
    hess: Vec<(usize, usize)>,
    /// Columns (within (x_0, x_f)) of each boundary-constraint row.
    jb: Vec<Vec<usize>>,
    /// Lower-triangle pairs of the boundary Hessian.
    hess_b: Vec<(usize, usize)>,
    /// Point variables with a non-constant Jacobian column (they enter some function
    /// nonlinearly); the curvature terms of the exact Hessian live on these only.
    nonlinear: Vec<usize>,
    /// [`HessianMode::GaussNewtonConstraints`]: for every dynamics row (0..nx) and then every
    /// path-constraint row (nx..nx+nc), the lower-triangle pairs (i ≥ j) of its Hessian that
    /// are not identically zero (empty for a linear row).
    curved_rows: Vec<Vec<(usize, usize)>>,
    /// [`HessianMode::GaussNewtonConstraints`]: the [`CurvaturePlan`] of every set of active
    /// rows met so far (it depends on the set only).
    plans: RefCell<std::collections::HashMap<Vec<usize>, CurvaturePlan>>,
    /// How [`Transcription::point_jac`] seeds the dual numbers (empty until probed).
    colouring: Colouring,
}

/// Column groups of the point Jacobian (Curtis, Powell & Reid, *On the estimation of sparse
/// Jacobian matrices*, IMA J Appl Math 13:117, 1974): the columns of one group touch no common
/// row of `f`, `r`, `c` or ℓ, so one dual-number lane seeded with all of them carries each
/// one's derivatives in its own rows, and every entry comes out bit for bit as with a lane of
/// its own (the other columns of the lane contribute nothing to those rows). The sit-to-stand's
/// 41–44 columns need 31 lanes (its q, q̇, q̈ and seat force all meet in the torque rows; the
/// jerks and the fused levels' states join them), four dual passes of [`CHUNK`] instead of six.
#[derive(Clone, Debug, Default)]
struct Colouring {
    /// Passes of at most [`CHUNK`] lanes; every lane the columns it seeds.
    passes: Vec<Vec<Vec<usize>>>,
    /// Per column: the dynamics, residual and constraint rows it enters, and whether ℓ does.
    rows_f: Vec<Vec<usize>>,
    rows_r: Vec<Vec<usize>>,
    rows_c: Vec<Vec<usize>>,
    in_l: Vec<bool>,
}

impl Colouring {
    /// Greedy colouring in column order: each column joins the first group none of whose rows
    /// it enters (`rows_f[k]`, `rows_r[k]`, `rows_c[k]`: column `k`'s dynamics, residual and
    /// constraint rows, of `n_rows` = [nx, nr, nc]; `in_l[k]`: whether ℓ depends on it).
    fn greedy(rows_f: Vec<Vec<usize>>, rows_r: Vec<Vec<usize>>, rows_c: Vec<Vec<usize>>, in_l: Vec<bool>, n_rows: [usize; 3]) -> Colouring {
        let nz = rows_f.len();
        let [nf, nr, nc] = n_rows;
        let key = |k: usize| -> Vec<usize> {
            let mut v: Vec<usize> = rows_f[k].clone();
            v.extend(rows_r[k].iter().map(|i| nf + i));
            v.extend(rows_c[k].iter().map(|i| nf + nr + i));
            if in_l[k] {
                v.push(nf + nr + nc);
            }
            v
        };
        let mut groups: Vec<(Vec<bool>, Vec<usize>)> = Vec::new();
        for k in 0..nz {
            let rows = key(k);
            match groups.iter_mut().find(|(taken, _)| rows.iter().all(|&i| !taken[i])) {
                Some((taken, cols)) => {
                    rows.iter().for_each(|&i| taken[i] = true);
                    cols.push(k);
                }
                None => {
                    let mut taken = vec![false; nf + nr + nc + 1];
                    rows.iter().for_each(|&i| taken[i] = true);
                    groups.push((taken, vec![k]));
                }
            }
        }
        let lanes: Vec<Vec<usize>> = groups.into_iter().map(|(_, cols)| cols).collect();
        let passes = lanes.chunks(CHUNK).map(|c| c.to_vec()).collect();
        Colouring { passes, rows_f, rows_r, rows_c, in_l }
    }

    /// Every one of the `nz` columns in a lane of its own and taken to enter every row (of
    /// `n_rows` = [nx, nr, nc]) and ℓ: the probe's seeding, before the rows are known.
    fn per_column(nz: usize, n_rows: [usize; 3]) -> Colouring {
        let [nf, nr, nc] = n_rows;
        let lanes: Vec<Vec<usize>> = (0..nz).map(|k| vec![k]).collect();
        Colouring {
            passes: lanes.chunks(CHUNK).map(|c| c.to_vec()).collect(),
            rows_f: vec![(0..nf).collect(); nz],
            rows_r: vec![(0..nr).collect(); nz],
            rows_c: vec![(0..nc).collect(); nz],
            in_l: vec![true; nz],
        }
    }
}

/// How [`Transcription::add_row_curvature`] computes the curvature of one set of active rows:
/// the tape's directions (a vertex cover of the rows' curved pairs) and, for every pair, where
/// its value lands in `h` and where it is read in the columns (along its first cover end).
#[derive(Clone, Debug, Default)]
struct CurvaturePlan {
    cover: Vec<usize>,
    /// (index in the nz × nz `h`, index in the nz × cover.len() columns).
    picks: Vec<(usize, usize)>,
}

/// Pairs (i ≥ j) of every support set, deduplicated and sorted.
fn pairs_of(supports: &[Vec<usize>]) -> Vec<(usize, usize)> {
    let mut set = std::collections::BTreeSet::new();
    for s in supports {
        for &i in s {
            for &j in s {
                if i >= j {
                    set.insert((i, j));
                }
            }
        }
    }
    set.into_iter().collect()
}

impl<'a, F: OcpFunctions> Transcription<'a, F> {
    /// The transcription of `problem` with its own guess (call `problem.validate()` first).
    pub fn new(problem: &'a OcpProblem<F>) -> Self {
        Self::with_guess(problem, &problem.guess)
    }

    /// The transcription of `problem` with another initial guess.
    pub fn with_guess(problem: &'a OcpProblem<F>, guess: &'a Guess) -> Self {
        let f = &problem.functions;
        let o = &problem.options;
        let (nx, nu) = (f.n_states(), f.n_controls());
        let implicit = f.dynamics_form() == DynamicsForm::Implicit;
        let mesh = super::junction_mesh(problem);
        let segments = mesh.as_ref().map_or(o.segments, |h| h.len());
        let np = o.method.n_points(segments);
        let stencils = match &mesh {
            Some(h) => o.method.mesh_stencils(h),
            None => o.method.stencils(o.segments),
        };
        let mut b_of_point = vec![Vec::new(); np];
        for (s, st) in stencils.iter().enumerate() {
            for &(p, b) in &st.b {
                b_of_point[p].push((s, b));
            }
        }
        let b = &problem.bounds;
        let mut tr = Transcription {
            f,
            bounds: b,
            guess,
            method: o.method,
            segments,
            uniform: mesh.is_none(),
            hessian: o.hessian,
            curvature_threshold: o.curvature_threshold,
            nx,
            nu,
            nz: if implicit { 2 * nx + nu } else { nx + nu },
            implicit,
            nc_user: f.n_path_constraints(),
            np,
            nr: f.n_path_residuals(),
            nc: f.n_path_constraints() + if implicit { nx } else { 0 },
            nb: f.n_boundary_constraints(),
            tau: match &mesh {
                Some(h) => o.method.mesh_points(h),
                None => o.method.points(o.segments),
            },
            w: if let Some(h) = &mesh {
                o.method.mesh_weights(h)
            } else {
                let fixed = b.initial_time.lower == b.initial_time.upper && b.final_time.lower == b.final_time.upper;
                let (t0, tf) = (b.initial_time.lower, b.final_time.lower);
                let jumps: Vec<f64> = if o.jump_quadrature && fixed && tf > t0 { f.jump_times().iter().map(|t| (t - t0) / (tf - t0)).collect() } else { Vec::new() };
                o.method.weights_with_jumps(o.segments, &jumps)
            },
            n_def: stencils.len() * nx,
            stencils,
            b_of_point,
            free_time: b.initial_time.lower < b.initial_time.upper || b.final_time.lower < b.final_time.upper,
            sp: Sparsity::default(),
            cache: RefCell::new(DerivCache::default()),
        };
        tr.sp = tr.probe_sparsity();
        tr
    }

    /// Finds the structural non-zeros by evaluating the derivatives at 4 pseudo-random points
    /// around the guess.
    fn probe_sparsity(&self) -> Sparsity {
        let (nx, nz, nr, nc, nb) = (self.nx, self.nz, self.nr, self.nc, self.nb);
        let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut rand = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let (t0, tf) = (self.guess.time[0], self.guess.time[self.guess.time.len() - 1]);
        let mut f_sup = vec![vec![false; nz]; nx];
        let mut r_sup = vec![vec![false; nz]; nr];
        let mut c_sup = vec![vec![false; nz]; nc];
        let mut l_sup = vec![false; nz];
        let n2 = 2 * nx;
        let mut b_sup = vec![vec![false; n2]; nb];
        let mut gb_sup = vec![false; n2];
        let mut v = vec![0.0; nz];
        let mut pj = PointJac::default();
        let mut first: Option<PointJac> = None;
        let mut nonlinear = vec![false; nz];
        let per_column = Colouring::per_column(nz, [nx, nr, nc]);
        for _ in 0..4 {
            let t = t0 + (0.5 + rand()) * (tf - t0);
            self.guess_at(t, &mut v);
            for val in v.iter_mut() {
                *val += (1.0 + val.abs()) * 0.3 * rand();
            }
            self.point_jac_by(&per_column, t, &v, &mut pj);
            for k in 0..nz {
                for i in 0..nx {
                    f_sup[i][k] |= pj.jf[i * nz + k] != 0.0;
                }
                for i in 0..nr {
                    r_sup[i][k] |= pj.jr[i * nz + k] != 0.0;
                }
                for i in 0..nc {
                    c_sup[i][k] |= pj.jc[i * nz + k] != 0.0;
                }
                l_sup[k] |= pj.gl[k] != 0.0;
            }
            match &first {
                None => first = Some(pj.clone()),
                Some(f0) => {
                    for k in 0..nz {
                        let differs = (0..nx).any(|i| pj.jf[i * nz + k] != f0.jf[i * nz + k])
                            || (0..nr).any(|i| pj.jr[i * nz + k] != f0.jr[i * nz + k])
                            || (0..nc).any(|i| pj.jc[i * nz + k] != f0.jc[i * nz + k])
                            || pj.gl[k] != f0.gl[k];
                        nonlinear[k] |= differs;
                    }
                }
            }
            let mut x0 = vec![0.0; nz];
            let mut xf = vec![0.0; nz];
            self.guess_at(t0, &mut x0);
            self.guess_at(tf, &mut xf);
            for val in x0.iter_mut().chain(xf.iter_mut()) {
                *val += (1.0 + val.abs()) * 0.3 * rand();
            }
            let (mut gb, mut cb, mut jb) = (Vec::new(), Vec::new(), Vec::new());
            self.boundary_jac(&x0[..nx], &xf[..nx], &mut gb, &mut cb, &mut jb);
            for k in 0..n2 {
                gb_sup[k] |= gb[k] != 0.0;
                for i in 0..nb {
                    b_sup[i][k] |= jb[i * n2 + k] != 0.0;
                }
            }
        }
        let cols = |m: &[Vec<bool>]| -> Vec<Vec<usize>> {
            m.iter().map(|row| (0..row.len()).filter(|&k| row[k]).collect()).collect()
        };
        let jf = cols(&f_sup);
        let jr = cols(&r_sup);
        let jc = cols(&c_sup);
        let jb = cols(&b_sup);
        let gl: Vec<usize> = (0..nz).filter(|&k| l_sup[k]).collect();
        let gb: Vec<usize> = (0..n2).filter(|&k| gb_sup[k]).collect();
        let nonlinear: Vec<usize> = (0..nz).filter(|&k| nonlinear[k]).collect();
        let rows_of = |m: &[Vec<bool>]| -> Vec<Vec<usize>> { (0..nz).map(|k| (0..m.len()).filter(|&i| m[i][k]).collect()).collect() };
        let colouring = Colouring::greedy(rows_of(&f_sup), rows_of(&r_sup), rows_of(&c_sup), l_sup.clone(), [nx, nr, nc]);
        let curved_rows = if matches!(self.hessian, HessianMode::GaussNewtonConstraints | HessianMode::ExactTape) {
            self.probe_curved_rows(&nonlinear, &colouring, &mut rand)
        } else {
            Vec::new()
        };
        let hess = match self.hessian {
            // Gauss–Newton: the pattern of JᵣᵀJᵣ.
            HessianMode::GaussNewton => pairs_of(&jr),
            // Gauss–Newton plus the probed curvature of the dynamics and constraint rows.
            HessianMode::GaussNewtonConstraints | HessianMode::ExactTape => {
                let mut set: std::collections::BTreeSet<(usize, usize)> = pairs_of(&jr).into_iter().collect();
                for row in &curved_rows {
                    set.extend(row.iter().copied());
                }
                set.into_iter().collect()
            }
            // Exact: every function's support couples with itself.
            HessianMode::Exact => {
                let mut all = jf.clone();
                all.extend(jr.iter().cloned());
                all.extend(jc.iter().cloned());
                all.push(gl);
                pairs_of(&all)
            }
        };
        let mut b_all = vec![gb];
        if self.hessian != HessianMode::GaussNewton {
            b_all.extend(jb.iter().cloned());
        }
        let hess_b = pairs_of(&b_all);
        Sparsity { jf, jc, hess, jb, hess_b, nonlinear, curved_rows, plans: RefCell::default(), colouring }
    }

    /// The curved pairs of every dynamics and path-constraint row: at two pseudo-random points
    /// around the guess, each nonlinear variable `j` is moved by a finite step and every
    /// Jacobian entry `(row, k)` that changes marks the pair `(k, j)` of that row. (An entry
    /// that depends on `j` but takes the same value after the step at both probes has
    /// probability zero for analytic functions, as in [`Self::probe_sparsity`].)
    fn probe_curved_rows(&self, nonlinear: &[usize], colouring: &Colouring, rand: &mut impl FnMut() -> f64) -> Vec<Vec<(usize, usize)>> {
        let (nx, nz, nc) = (self.nx, self.nz, self.nc);
        let (t0, tf) = (self.guess.time[0], self.guess.time[self.guess.time.len() - 1]);
        let exact = self.hessian == HessianMode::ExactTape;
        let nr = if exact { self.nr } else { 0 };
        let mut rows = vec![std::collections::BTreeSet::new(); nx + nc + if exact { nr + 1 } else { 0 }];
        let (mut base, mut moved) = (PointJac::default(), PointJac::default());
        let mut v = vec![0.0; nz];
        for _ in 0..2 {
            let t = t0 + (0.5 + rand()) * (tf - t0);
            self.guess_at(t, &mut v);
            for val in v.iter_mut() {
                *val += (1.0 + val.abs()) * 0.3 * rand();
            }
            self.point_jac_by(colouring, t, &v, &mut base);
            for &j in nonlinear {
                let v0 = v[j];
                v[j] = v0 + (1.0 + v0.abs()) * (0.1 + 0.05 * rand());
                self.point_jac_by(colouring, t, &v, &mut moved);
                v[j] = v0;
                for k in 0..nz {
                    let pair = (k.max(j), k.min(j));
                    for i in 0..nx {
                        if moved.jf[i * nz + k] != base.jf[i * nz + k] {
                            rows[i].insert(pair);
                        }
                    }
                    for i in 0..nc {
                        if moved.jc[i * nz + k] != base.jc[i * nz + k] {
                            rows[nx + i].insert(pair);
                        }
                    }
                    if exact {
                        for i in 0..nr {
                            if moved.jr[i * nz + k] != base.jr[i * nz + k] {
                                rows[nx + nc + i].insert(pair);
                            }
                        }
                        if moved.gl[k] != base.gl[k] {
                            rows[nx + nc + nr].insert(pair);
                        }
                    }
                }
            }
        }
        rows.into_iter().map(|r| r.into_iter().collect()).collect()
    }

    /// The gradient of `φ(v) = Σ coef · row(v)` over the rows `active` (index as in
    /// `Sparsity::curved_rows`, coefficient) w.r.t. the variables `seeds`, into `out[seed]`.
    /// Seeds go in chunks of [`WIDE`] (one model pass for up to 32 of them: the non-dual part
    /// of a pass, e.g. every sin and cos, is paid once instead of four times).
    #[cfg(test)]
    fn curved_rows_grad(&self, t: f64, v: &[f64], seeds: &[usize], active: &[(usize, f64)], out: &mut [f64]) {
        type W = Dual<WIDE>;
        let (nx, nz, nr, nc) = (self.nx, self.nz, self.nr, self.nc);
        let mut vars: Vec<W> = v.iter().map(|&x| W::cst(x)).collect();
        let mut fd = vec![W::cst(0.0); nx];
        let mut rd = vec![W::cst(0.0); nr];
        let mut cd = vec![W::cst(0.0); nc];
        for chunk in seeds.chunks(WIDE) {
            for (s, &k) in chunk.iter().enumerate() {
                vars[k] = W::var(v[k], s);
            }
            self.eval_point(t, &vars, &mut fd, &mut rd, &mut cd);
            for (s, &k) in chunk.iter().enumerate() {
                let mut g = 0.0;
                for &(row, coef) in active {
                    g += coef * if row < nx { fd[row].eps[s] } else { cd[row - nx].eps[s] };
                }
                out[k] = g;
                vars[k] = W::cst(v[k]);
            }
        }
        debug_assert_eq!(vars.len(), nz);
    }

    /// The pairs of the `active` rows (index as in `Sparsity::curved_rows`) and a vertex cover
    /// of them, most-connected variable first: `(curved, pairs, cover)` with `curved[i·nz + j]`
    /// for every pair (i ≥ j). Greedy: the curved diagonals first, then the variable with the
    /// most uncovered pairs.
    fn curvature_plan(&self, active: &[(usize, f64)]) -> (Vec<bool>, Vec<(usize, usize)>, Vec<usize>) {
        let nz = self.nz;
        let mut curved = vec![false; nz * nz];
        let mut pairs = Vec::new();
        for &(row, _) in active {
            for &(i, j) in &self.sp.curved_rows[row] {
                if !curved[i * nz + j] {
                    curved[i * nz + j] = true;
                    pairs.push((i, j));
                }
            }
        }
        let mut cover = vec![false; nz];
        for &(i, j) in &pairs {
            if i == j {
                cover[i] = true;
            }
        }
        let mut degree = vec![0usize; nz];
        loop {
            degree.iter_mut().for_each(|d| *d = 0);
            for &(i, j) in &pairs {
                if !cover[i] && !cover[j] {
                    degree[i] += 1;
                    degree[j] += 1;
                }
            }
            let (best, &d) = degree.iter().enumerate().max_by_key(|&(_, d)| *d).unwrap();
            if d == 0 {
                break;
            }
            cover[best] = true;
        }
        let mut order: Vec<usize> = (0..nz).filter(|&k| cover[k]).collect();
        let pairs_of_k = |k: usize| (0..nz).filter(|&j| curved[k.max(j) * nz + k.min(j)]).count();
        order.sort_by_key(|&k| std::cmp::Reverse(pairs_of_k(k)));
        (curved, pairs, order)
    }

    /// The curvature `Σ coef ∇²row` of the `active` rows at the point `(t, v)`, added on the
    /// rows' curved pairs to the lower triangle of `h` (nz × nz, row-major). One recording of
    /// the point functions on a [`TapeVar`] tape and one forward-over-reverse sweep
    /// ([`curvature::hessian_columns`]) give the exact columns `∇²φ eₖ` of the cover variables
    /// `k` of [`Self::curvature_plan`]; every pair has an end in the cover.
    fn add_row_curvature(&self, t: f64, v: &[f64], active: &[(usize, f64)], h: &mut [f64]) {
        let (nx, nz, nr, nc) = (self.nx, self.nz, self.nr, self.nc);
        let key: Vec<usize> = active.iter().map(|&(row, _)| row).collect();
        if !self.sp.plans.borrow().contains_key(&key) {
            let (_, pairs, cover) = self.curvature_plan(active);
            let m = cover.len();
            let mut pos = vec![usize::MAX; nz];
            for (c, &k) in cover.iter().enumerate() {
                pos[k] = c;
            }
            let picks = pairs
                .iter()
                .map(|&(i, j)| {
                    // Along the first cover variable (in `cover`) of the pair.
                    let (row, c) = match (pos[i], pos[j]) {
                        (pi, pj) if pj != usize::MAX && (pi == usize::MAX || pj <= pi) => (i, pj),
                        (pi, _) => (j, pi),
                    };
                    (i * nz + j, row * m + c)
                })
                .collect();
            let mut plans = self.sp.plans.borrow_mut();
            if plans.len() > 4096 {
                plans.clear();
            }
            plans.insert(key.clone(), CurvaturePlan { cover, picks });
        }
        let plans = self.sp.plans.borrow();
        let plan = &plans[&key];
        let mut vars = Vec::with_capacity(nz);
        TapeVar::start(v, &mut vars);
        let mut fd = vec![TapeVar::cst(0.0); nx];
        let mut rd = vec![TapeVar::cst(0.0); nr];
        let mut cd = vec![TapeVar::cst(0.0); nc];
        let l = self.eval_point(t, &vars, &mut fd, &mut rd, &mut cd);
        let outputs: Vec<(usize, f64)> = active
            .iter()
            .filter_map(|&(row, coef)| {
                let y = match row {
                    _ if row < nx => fd[row],
                    _ if row < nx + nc => cd[row - nx],
                    _ if row < nx + nc + nr => rd[row - nx - nc],
                    _ => l,
                };
                y.node().map(|n| (n, coef))
            })
            .collect();
        let mut cols = vec![0.0; nz * plan.cover.len()];
        curvature::hessian_columns(nz, &plan.cover, &outputs, &mut cols);
        for &(at, from) in &plan.picks {
            h[at] += cols[from];
        }
    }

    /// The curvature as [`Self::add_row_curvature`] computed it before the tape (kept to test
    /// the tape against it): each cover variable `k` costs one dual-number gradient at
    /// `v + δ eₖ` over the variables of its pairs not yet differenced along another cover
    /// variable, differenced against the cached gradient at `v` (forward differences,
    /// δ = `rel_step` (1 + |vₖ|); it was 1e-7; a negative step gives backward differences).
    #[cfg(test)]
    fn add_row_curvature_fd(&self, t: f64, v: &[f64], pj: &PointJac, active: &[(usize, f64)], rel_step: f64, h: &mut [f64]) {
        let (nx, nz) = (self.nx, self.nz);
        let (curved, pairs, order) = self.curvature_plan(active);
        let jac = |row: usize, k: usize| if row < nx { pj.jf[row * nz + k] } else { pj.jc[(row - nx) * nz + k] };
        let mut done = vec![false; nz * nz];
        let mut w = v.to_vec();
        let mut g = vec![0.0; nz];
        for &k in &order {
            let seeds: Vec<usize> =
                (0..nz).filter(|&j| curved[k.max(j) * nz + k.min(j)] && !done[k.max(j) * nz + k.min(j)]).collect();
            if seeds.is_empty() {
                continue;
            }
            let step = rel_step * (1.0 + v[k].abs());
            w[k] = v[k] + step;
            self.curved_rows_grad(t, &w, &seeds, active, &mut g);
            w[k] = v[k];
            for &j in &seeds {
                let g0: f64 = active.iter().map(|&(row, coef)| coef * jac(row, j)).sum();
                let at = k.max(j) * nz + k.min(j);
                h[at] += (g[j] - g0) / step;
                done[at] = true;
            }
        }
        debug_assert!(pairs.iter().all(|&(i, j)| done[i * nz + j]));
    }

    /// Number of NLP variables.
    pub fn n_variables_total(&self) -> usize {
        2 + self.np * self.nz
    }

    fn block(&self, p: usize) -> usize {
        2 + p * self.nz
    }

    fn time_of(&self, z: &[f64], p: usize) -> f64 {
        z[0] + self.tau[p] * (z[1] - z[0])
    }

    /// Evaluates the point functions on the point's variables `v = (x, u[, x'])`: dynamics `f`
    /// (the `x'` variables in the implicit form), residuals `r`, constraints `c` (user rows,
    /// then the implicit residual `F`), and returns the path cost ℓ.
    fn eval_point<S: Scalar>(&self, t: f64, v: &[S], f: &mut [S], r: &mut [S], c: &mut [S]) -> S {
        let (nx, nu) = (self.nx, self.nu);
        let (x, rest) = v.split_at(nx);
        let (u, xd) = rest.split_at(nu);
        if self.implicit {
            f.copy_from_slice(&xd[..nx]);
        } else {
            self.f.dynamics(t, x, u, f);
        }
        self.f.path_residuals_and_constraints(t, x, u, &mut r[..self.nr], &mut c[..self.nc_user]);
        if self.implicit {
            self.f.implicit_dynamics(t, x, xd, u, &mut c[self.nc_user..]);
        }
        self.f.path_cost(t, x, u)
    }

    /// Values and derivatives at one point by dual numbers, seeded by the probed
    /// [`Colouring`].
    fn point_jac(&self, t: f64, v: &[f64], out: &mut PointJac) {
        debug_assert!(!self.sp.colouring.passes.is_empty(), "point_jac before the probe");
        self.point_jac_by(&self.sp.colouring, t, v, out);
    }

    /// [`Self::point_jac`] with the column groups of `col`: every entry outside a column's
    /// rows in `col` is zero.
    fn point_jac_by(&self, col: &Colouring, t: f64, v: &[f64], out: &mut PointJac) {
        let (nx, nz, nr, nc) = (self.nx, self.nz, self.nr, self.nc);
        out.f.resize(nx, 0.0);
        out.r.resize(nr, 0.0);
        out.c.resize(nc, 0.0);
        for m in [&mut out.jf, &mut out.jr, &mut out.jc, &mut out.gl] {
            m.clear();
        }
        out.jf.resize(nx * nz, 0.0);
        out.jr.resize(nr * nz, 0.0);
        out.jc.resize(nc * nz, 0.0);
        out.gl.resize(nz, 0.0);
        let mut vars = vec![D::cst(0.0); nz];
        let mut fd = vec![D::cst(0.0); nx];
        let mut rd = vec![D::cst(0.0); nr];
        let mut cd = vec![D::cst(0.0); nc];
        for pass in &col.passes {
            for k in 0..nz {
                vars[k] = D::cst(v[k]);
            }
            for (lane, cols) in pass.iter().enumerate() {
                for &k in cols {
                    vars[k] = D::var(v[k], lane);
                }
            }
            let l = self.eval_point(t, &vars, &mut fd, &mut rd, &mut cd);
            out.l = l.re;
            for i in 0..nx {
                out.f[i] = fd[i].re;
            }
            for i in 0..nr {
                out.r[i] = rd[i].re;
            }
            for i in 0..nc {
                out.c[i] = cd[i].re;
            }
            for (lane, cols) in pass.iter().enumerate() {
                for &k in cols {
                    for &i in &col.rows_f[k] {
                        out.jf[i * nz + k] = fd[i].eps[lane];
                    }
                    for &i in &col.rows_r[k] {
                        out.jr[i * nz + k] = rd[i].eps[lane];
                    }
                    for &i in &col.rows_c[k] {
                        out.jc[i * nz + k] = cd[i].eps[lane];
                    }
                    if col.in_l[k] {
                        out.gl[k] = l.eps[lane];
                    }
                }
            }
        }
    }

    /// Boundary cost gradient, constraint values and Jacobian w.r.t. (x_0, x_f).
    fn boundary_jac(&self, x0: &[f64], xf: &[f64], gb: &mut Vec<f64>, cb: &mut Vec<f64>, jb: &mut Vec<f64>) -> f64 {
        let (nx, nb) = (self.nx, self.nb);
        let n2 = 2 * nx;
        gb.resize(n2, 0.0);
        cb.resize(nb, 0.0);
        jb.resize(nb * n2, 0.0);
        let mut vars = vec![D::cst(0.0); n2];
        let mut cd = vec![D::cst(0.0); nb];
        let mut bcost = 0.0;
        let mut c0 = 0;
        while c0 < n2 {
            for k in 0..n2 {
                let val = if k < nx { x0[k] } else { xf[k - nx] };
                vars[k] = if k >= c0 && k < c0 + CHUNK { D::var(val, k - c0) } else { D::cst(val) };
            }
            let width = CHUNK.min(n2 - c0);
            let (a, b) = vars.split_at(nx);
            let cost = self.f.boundary_cost(a, b);
            bcost = cost.re;
            for j in 0..width {
                gb[c0 + j] = cost.eps[j];
            }
            if nb > 0 {
                self.f.boundary_constraints(a, b, &mut cd);
                for i in 0..nb {
                    cb[i] = cd[i].re;
                    for j in 0..width {
                        jb[i * n2 + c0 + j] = cd[i].eps[j];
                    }
                }
            }
            c0 += CHUNK;
        }
        bcost
    }

    fn ensure_cache(&self, z: &[f64]) {
        let mut cache = self.cache.borrow_mut();
        if cache.z.as_slice() == z && !cache.points.is_empty() {
            return;
        }
        cache.z = z.to_vec();
        cache.points.resize(self.np, PointJac::default());
        for p in 0..self.np {
            let b = self.block(p);
            let t = self.time_of(z, p);
            let mut pj = std::mem::take(&mut cache.points[p]);
            self.point_jac(t, &z[b..b + self.nz], &mut pj);
            cache.points[p] = pj;
        }
        let (b0, bf) = (self.block(0), self.block(self.np - 1));
        let (mut gb, mut cb, mut jb) = (Vec::new(), Vec::new(), Vec::new());
        self.boundary_jac(&z[b0..b0 + self.nx], &z[bf..bf + self.nx], &mut gb, &mut cb, &mut jb);
        cache.gb = gb;
        cache.cb = cb;
        cache.jb = jb;
    }

    /// Gradient w.r.t. the point's variables of the point Lagrangian with the residuals frozen at
    /// `r_bar`: `σ T w_p (Σ 2 r̄_i ∇r_i + ∇ℓ) + T Jfᵀ μ + Jcᵀ λ`, and, when `gt` is given, its
    /// derivative w.r.t. T. With `r_bar` the point's own residuals this is the gradient of
    /// `σ T w_p (‖r‖² + ℓ) + T Σ_i μ_i f_i + Σ_j λ_j c_j`; differentiated with `r_bar` held
    /// fixed, it gives the exact Hessian minus the Gauss–Newton term `2 σ T w_p JᵣᵀJᵣ`.
    #[allow(clippy::too_many_arguments)]
    fn point_lagrangian_grad(
        &self,
        pj: &PointJac,
        p: usize,
        sigma: f64,
        big_t: f64,
        mu: &[f64],
        lc: &[f64],
        r_bar: &[f64],
        g: &mut [f64],
        mut gt: Option<&mut [f64]>,
    ) {
        let (nx, nz, nr, nc) = (self.nx, self.nz, self.nr, self.nc);
        for k in 0..nz {
            let mut obj = pj.gl[k];
            for i in 0..nr {
                obj += 2.0 * r_bar[i] * pj.jr[i * nz + k];
            }
            let mut dyn_part = 0.0;
            for i in 0..nx {
                dyn_part += mu[i] * pj.jf[i * nz + k];
            }
            let mut con = 0.0;
            for j in 0..nc {
                con += lc[j] * pj.jc[j * nz + k];
            }
            let gt_k = sigma * self.w[p] * obj + dyn_part;
            if let Some(gt) = gt.as_deref_mut() {
                gt[k] = gt_k;
            }
            g[k] = big_t * gt_k + con;
        }
    }

    /// Converts the NLP result into an [`OcpSolution`].
    pub fn solution(&self, nlp: Solution) -> OcpSolution {
        let z = &nlp.x;
        let (nx, nu) = (self.nx, self.nu);
        let time: Vec<f64> = (0..self.np).map(|p| self.time_of(z, p)).collect();
        let mut state = vec![vec![0.0; self.np]; nx];
        let mut control = vec![vec![0.0; self.np]; nu];
        let mut state_derivative = vec![vec![0.0; self.np]; nx];
        let finite = z.iter().all(|v| v.is_finite());
        for p in 0..self.np {
            let b = self.block(p);
            for i in 0..nx {
                state[i][p] = z[b + i];
            }
            for j in 0..nu {
                control[j][p] = z[b + nx + j];
            }
            if finite {
                let mut fx = vec![0.0; nx];
                let (mut r, mut c) = (vec![0.0; self.nr], vec![0.0; self.nc]);
                self.eval_point(time[p], &z[b..b + self.nz], &mut fx, &mut r, &mut c);
                for i in 0..nx {
                    state_derivative[i][p] = fx[i];
                }
            }
        }
        let mut sol = OcpSolution {
            method: self.method,
            segments: self.segments,
            uniform: self.uniform,
            time,
            state,
            control,
            state_derivative,
            segment_error: Vec::new(),
            objective: nlp.objective,
            status: nlp.status.clone(),
            iterations: nlp.iterations,
            nlp,
        };
        if finite {
            sol.segment_error = (0..self.segments).map(|k| self.segment_error(&sol, k)).collect();
        }
        sol
    }

    /// Integrated absolute dynamics error of the interpolant over segment `k`, summed over
    /// states: `Σ_i ∫ |x̃_i'(t) − f_i(t, x̃, ũ)| dt` (Kelly 2017 §5.3), or `Σ_i ∫ |F_i(t, x̃,
    /// x̃', ũ)| dt` in the implicit form, by composite Simpson with 16 sub-intervals.
    fn segment_error(&self, sol: &OcpSolution, k: usize) -> f64 {
        let nodes = sol.node_indices();
        let (ta, tb) = (sol.time[nodes[k]], sol.time[nodes[k + 1]]);
        let n = 16;
        let h = (tb - ta) / n as f64;
        let mut fx = vec![0.0; self.nx];
        let mut total = 0.0;
        for q in 0..=n {
            let t = ta + q as f64 * h;
            let (x, u) = sol.interpolate(t);
            let xd = sol.state_derivative_at(t);
            let e: f64 = if self.implicit {
                // The implicit residual of the interpolant.
                self.f.implicit_dynamics(t, &x, &xd, &u, &mut fx);
                fx.iter().map(|v| v.abs()).sum()
            } else {
                self.f.dynamics(t, &x, &u, &mut fx);
                (0..self.nx).map(|i| (xd[i] - fx[i]).abs()).sum()
            };
            let wq = if q == 0 || q == n { 1.0 } else if q % 2 == 1 { 4.0 } else { 2.0 };
            total += wq * e;
        }
        total * h / 3.0
    }

    /// The guess interpolated linearly at time `t`, into the state and control of a point.
    fn guess_at(&self, t: f64, out: &mut [f64]) {
        let g = self.guess;
        let nt = g.time.len();
        let t = t.clamp(g.time[0], g.time[nt - 1]);
        let mut k = 0;
        while k + 2 < nt && g.time[k + 1] < t {
            k += 1;
        }
        let s = ((t - g.time[k]) / (g.time[k + 1] - g.time[k])).clamp(0.0, 1.0);
        for i in 0..self.nx {
            out[i] = g.state[i][k] + s * (g.state[i][k + 1] - g.state[i][k]);
        }
        for j in 0..self.nu {
            out[self.nx + j] = g.control[j][k] + s * (g.control[j][k + 1] - g.control[j][k]);
        }
        if self.implicit {
            // x' guessed as the slope of the guessed state.
            for i in 0..self.nx {
                out[self.nx + self.nu + i] = (g.state[i][k + 1] - g.state[i][k]) / (g.time[k + 1] - g.time[k]);
            }
        }
    }
}

impl<F: OcpFunctions> NlpProblem for Transcription<'_, F> {
    fn n_variables(&self) -> usize {
        self.n_variables_total()
    }

    fn n_constraints(&self) -> usize {
        self.n_def + self.np * self.nc + self.nb
    }

    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        let b = self.bounds;
        x_l[0] = b.initial_time.lower;
        x_u[0] = b.initial_time.upper;
        x_l[1] = b.final_time.lower;
        x_u[1] = b.final_time.upper;
        for p in 0..self.np {
            let o = self.block(p);
            for i in 0..self.nx {
                let (mut lo, mut hi) = (b.state.lower[i], b.state.upper[i]);
                if p == 0 {
                    lo = lo.max(b.initial_state.lower[i]);
                    hi = hi.min(b.initial_state.upper[i]);
                }
                if p == self.np - 1 {
                    lo = lo.max(b.final_state.lower[i]);
                    hi = hi.min(b.final_state.upper[i]);
                }
                x_l[o + i] = lo;
                x_u[o + i] = hi;
            }
            for j in 0..self.nu {
                x_l[o + self.nx + j] = b.control.lower[j];
                x_u[o + self.nx + j] = b.control.upper[j];
            }
            for k in self.nx + self.nu..self.nz {
                x_l[o + k] = f64::NEG_INFINITY;
                x_u[o + k] = f64::INFINITY;
            }
        }
        for r in 0..self.n_def {
            g_l[r] = 0.0;
            g_u[r] = 0.0;
        }
        for p in 0..self.np {
            for j in 0..self.nc {
                let r = self.n_def + p * self.nc + j;
                let (lo, hi) = if j < self.nc_user { (b.path_constraint.lower[j], b.path_constraint.upper[j]) } else { (0.0, 0.0) };
                g_l[r] = lo;
                g_u[r] = hi;
            }
        }
        let o = self.n_def + self.np * self.nc;
        for j in 0..self.nb {
            g_l[o + j] = b.boundary_constraint.lower[j];
            g_u[o + j] = b.boundary_constraint.upper[j];
        }
    }

    fn initial_point(&self, z: &mut [f64]) {
        let g = self.guess;
        z[0] = g.time[0];
        z[1] = g.time[g.time.len() - 1];
        for p in 0..self.np {
            let o = self.block(p);
            let t = self.time_of(z, p);
            let (_, rest) = z.split_at_mut(o);
            self.guess_at(t, &mut rest[..self.nz]);
        }
    }

    fn objective(&self, z: &[f64]) -> f64 {
        let big_t = z[1] - z[0];
        let (nx, nr) = (self.nx, self.nr);
        let mut r = vec![0.0; nr];
        let mut sum = 0.0;
        for p in 0..self.np {
            let o = self.block(p);
            let t = self.time_of(z, p);
            let (x, u) = (&z[o..o + nx], &z[o + nx..o + nx + self.nu]);
            let mut lp = self.f.path_cost(t, x, u);
            if nr > 0 {
                self.f.path_residuals(t, x, u, &mut r);
                lp += r.iter().map(|v| v * v).sum::<f64>();
            }
            sum += self.w[p] * lp;
        }
        let (b0, bf) = (self.block(0), self.block(self.np - 1));
        big_t * sum + self.f.boundary_cost(&z[b0..b0 + nx], &z[bf..bf + nx])
    }

    fn gradient(&self, z: &[f64], grad: &mut [f64]) {
        self.ensure_cache(z);
        let cache = self.cache.borrow();
        let big_t = z[1] - z[0];
        let (nx, nz, nr) = (self.nx, self.nz, self.nr);
        grad.iter_mut().for_each(|g| *g = 0.0);
        let mut dt = 0.0;
        for (p, pj) in cache.points.iter().enumerate() {
            let o = self.block(p);
            let rr: f64 = pj.r.iter().map(|v| v * v).sum();
            dt += self.w[p] * (rr + pj.l);
            for k in 0..nz {
                let mut gk = pj.gl[k];
                for i in 0..nr {
                    gk += 2.0 * pj.r[i] * pj.jr[i * nz + k];
                }
                grad[o + k] += big_t * self.w[p] * gk;
            }
        }
        grad[1] += dt;
        grad[0] -= dt;
        let (b0, bf) = (self.block(0), self.block(self.np - 1));
        for i in 0..nx {
            grad[b0 + i] += cache.gb[i];
            grad[bf + i] += cache.gb[nx + i];
        }
    }

    fn constraints(&self, z: &[f64], g: &mut [f64]) {
        let big_t = z[1] - z[0];
        let (nx, nz, nc) = (self.nx, self.nz, self.nc);
        let mut fs = vec![0.0; self.np * nx];
        let mut cp = vec![0.0; nc];
        let mut rp = vec![0.0; self.nr];
        for p in 0..self.np {
            let o = self.block(p);
            let t = self.time_of(z, p);
            self.eval_point(t, &z[o..o + nz], &mut fs[p * nx..(p + 1) * nx], &mut rp, &mut cp);
            if nc > 0 {
                g[self.n_def + p * nc..self.n_def + (p + 1) * nc].copy_from_slice(&cp);
            }
        }
        for (s, st) in self.stencils.iter().enumerate() {
            for i in 0..nx {
                let mut d = 0.0;
                for &(p, a) in &st.a {
                    d += a * z[self.block(p) + i];
                }
                for &(p, b) in &st.b {
                    d += big_t * b * fs[p * nx + i];
                }
                g[s * nx + i] = d;
            }
        }
        if self.nb > 0 {
            let (b0, bf) = (self.block(0), self.block(self.np - 1));
            let o = self.n_def + self.np * nc;
            self.f.boundary_constraints(&z[b0..b0 + nx], &z[bf..bf + nx], &mut g[o..o + self.nb]);
        }
    }

    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let (nx, nc) = (self.nx, self.nc);
        let mut s = Vec::new();
        for (k, st) in self.stencils.iter().enumerate() {
            for i in 0..nx {
                let row = k * nx + i;
                s.push((row, 0));
                s.push((row, 1));
                for &(p, _) in &st.a {
                    s.push((row, self.block(p) + i));
                }
                for &(p, _) in &st.b {
                    for &j in &self.sp.jf[i] {
                        s.push((row, self.block(p) + j));
                    }
                }
            }
        }
        for p in 0..self.np {
            for j in 0..nc {
                let row = self.n_def + p * nc + j;
                for &k in &self.sp.jc[j] {
                    s.push((row, self.block(p) + k));
                }
            }
        }
        let (b0, bf) = (self.block(0), self.block(self.np - 1));
        for j in 0..self.nb {
            let row = self.n_def + self.np * nc + j;
            for &k in &self.sp.jb[j] {
                s.push((row, if k < nx { b0 + k } else { bf + k - nx }));
            }
        }
        s
    }

    fn jacobian_values(&self, z: &[f64], vals: &mut [f64]) {
        self.ensure_cache(z);
        let cache = self.cache.borrow();
        let big_t = z[1] - z[0];
        let (nx, nz, nc) = (self.nx, self.nz, self.nc);
        let mut q = 0;
        for st in &self.stencils {
            for i in 0..nx {
                let dt: f64 = st.b.iter().map(|&(p, b)| b * cache.points[p].f[i]).sum();
                vals[q] = -dt;
                vals[q + 1] = dt;
                q += 2;
                for &(_, a) in &st.a {
                    vals[q] = a;
                    q += 1;
                }
                for &(p, b) in &st.b {
                    let jf = &cache.points[p].jf;
                    for &j in &self.sp.jf[i] {
                        vals[q] = big_t * b * jf[i * nz + j];
                        q += 1;
                    }
                }
            }
        }
        for p in 0..self.np {
            for j in 0..nc {
                for &k in &self.sp.jc[j] {
                    vals[q] = cache.points[p].jc[j * nz + k];
                    q += 1;
                }
            }
        }
        let n2 = 2 * nx;
        for j in 0..self.nb {
            for &k in &self.sp.jb[j] {
                vals[q] = cache.jb[j * n2 + k];
                q += 1;
            }
        }
        debug_assert_eq!(q, vals.len());
    }

    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        let nz = self.nz;
        let mut s = Vec::new();
        for p in 0..self.np {
            let o = self.block(p);
            for &(i, j) in &self.sp.hess {
                s.push((o + i, o + j));
            }
            if self.free_time {
                for i in 0..nz {
                    s.push((o + i, 0));
                    s.push((o + i, 1));
                }
            }
        }
        let idx = self.boundary_indices();
        for &(a, b) in &self.sp.hess_b {
            s.push((idx[a], idx[b]));
        }
        s
    }

    fn hessian_values(&self, z: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) {
        self.ensure_cache(z);
        let cache = self.cache.borrow();
        let big_t = z[1] - z[0];
        let (nx, nz, nr, nc) = (self.nx, self.nz, self.nr, self.nc);
        let mut q = 0;
        let mut mu = vec![0.0; nx];
        let mut h = vec![0.0; nz * nz];
        let (mut gp, mut gm, mut gt) = (vec![0.0; nz], vec![0.0; nz], vec![0.0; nz]);
        let mut pj_pert = PointJac::default();
        let mut curv = vec![0.0; self.sp.nonlinear.len().pow(2)];
        let mut active: Vec<(usize, f64)> = Vec::new();
        for p in 0..self.np {
            let o = self.block(p);
            let pj = &cache.points[p];
            mu.iter_mut().for_each(|v| *v = 0.0);
            for &(s, b) in &self.b_of_point[p] {
                for i in 0..nx {
                    mu[i] += b * lambda[s * nx + i];
                }
            }
            let lc = &lambda[self.n_def + p * nc..self.n_def + (p + 1) * nc];
            // The Gauss–Newton term of the least-squares cost (both modes), analytically.
            let scale = obj_factor * big_t * self.w[p] * 2.0;
            for &(i, j) in &self.sp.hess {
                let mut v = 0.0;
                for k in 0..nr {
                    v += pj.jr[k * nz + i] * pj.jr[k * nz + j];
                }
                h[i * nz + j] = scale * v;
            }
            match self.hessian {
                HessianMode::GaussNewton => {}
                HessianMode::GaussNewtonConstraints | HessianMode::ExactTape => {
                    // Rows whose multiplier is not negligible against the Gauss–Newton weight.
                    let threshold = self.curvature_threshold * 2.0 * (obj_factor * big_t * self.w[p]).abs();
                    active.clear();
                    for (row, pairs) in self.sp.curved_rows.iter().enumerate() {
                        // dynamics (T μ), constraints (λ), then (ExactTape) residuals (2σT·w_p r)
                        // and ℓ (σT·w_p)
                        let coef = match row {
                            _ if row < nx => big_t * mu[row],
                            _ if row < nx + nc => lc[row - nx],
                            _ if row < nx + nc + nr => scale * pj.r[row - nx - nc],
                            _ => 0.5 * scale,
                        };
                        if !pairs.is_empty() && coef != 0.0 && coef.abs() > threshold {
                            active.push((row, coef));
                        }
                    }
                    if !active.is_empty() {
                        let t = self.time_of(z, p);
                        self.add_row_curvature(t, &z[o..o + nz], &active, &mut h);
                    }
                }
                HessianMode::Exact => {
                    // plus the curvature terms by central differences of the dual-number
                    // gradient over the nonlinear variables.
                    let t = self.time_of(z, p);
                    let mut v: Vec<f64> = z[o..o + nz].to_vec();
                    let nl = &self.sp.nonlinear;
                    for (a, &k) in nl.iter().enumerate() {
                        let step = 1e-5 * (1.0 + v[k].abs());
                        let v0 = v[k];
                        v[k] = v0 + step;
                        self.point_jac(t, &v, &mut pj_pert);
                        self.point_lagrangian_grad(&pj_pert, p, obj_factor, big_t, &mu, lc, &pj.r, &mut gp, None);
                        v[k] = v0 - step;
                        self.point_jac(t, &v, &mut pj_pert);
                        self.point_lagrangian_grad(&pj_pert, p, obj_factor, big_t, &mu, lc, &pj.r, &mut gm, None);
                        v[k] = v0;
                        for (b, &i) in nl.iter().enumerate() {
                            curv[b * nl.len() + a] = (gp[i] - gm[i]) / (2.0 * step);
                        }
                    }
                    for (a, &i) in nl.iter().enumerate() {
                        for (b, &j) in nl.iter().enumerate() {
                            if i >= j {
                                h[i * nz + j] += 0.5 * (curv[a * nl.len() + b] + curv[b * nl.len() + a]);
                            }
                        }
                    }
                }
            }
            for &(i, j) in &self.sp.hess {
                vals[q] = h[i * nz + j];
                q += 1;
            }
            if self.free_time {
                // ∂²/∂T∂v of T·(objective and dynamics terms): the T-derivative of the gradient.
                self.point_lagrangian_grad(pj, p, obj_factor, big_t, &mu, lc, &pj.r, &mut gp, Some(&mut gt));
                for i in 0..nz {
                    vals[q] = -gt[i];
                    vals[q + 1] = gt[i];
                    q += 2;
                }
            }
        }
        if self.sp.hess_b.is_empty() {
            debug_assert_eq!(q, vals.len());
            return;
        }
        // Boundary block: central differences of the dual gradient of σB + λ·b.
        let idx = self.boundary_indices();
        let n2 = idx.len();
        let lb = &lambda[self.n_def + self.np * nc..];
        let grad_b = |xs: &[f64], out: &mut Vec<f64>| {
            let (mut gb, mut cb, mut jb) = (Vec::new(), Vec::new(), Vec::new());
            self.boundary_jac(&xs[..nx], &xs[nx..], &mut gb, &mut cb, &mut jb);
            out.clear();
            for k in 0..n2 {
                let mut g = obj_factor * gb[k];
                if self.hessian != HessianMode::GaussNewton {
                    for j in 0..self.nb {
                        g += lb[j] * jb[j * n2 + k];
                    }
                }
                out.push(g);
            }
        };
        let mut xs: Vec<f64> = idx.iter().map(|&i| z[i]).collect();
        let mut hb = vec![0.0; n2 * n2];
        let (mut bp, mut bm) = (Vec::new(), Vec::new());
        // Only the columns the pattern reads (the COM row of the sit-to-stand: 10 of 2 nx).
        let mut in_pattern = vec![false; n2];
        for &(a, b) in &self.sp.hess_b {
            in_pattern[a] = true;
            in_pattern[b] = true;
        }
        for k in (0..n2).filter(|&k| in_pattern[k]) {
            let step = 1e-5 * (1.0 + xs[k].abs());
            let v0 = xs[k];
            xs[k] = v0 + step;
            grad_b(&xs, &mut bp);
            xs[k] = v0 - step;
            grad_b(&xs, &mut bm);
            xs[k] = v0;
            for i in 0..n2 {
                hb[i * n2 + k] = (bp[i] - bm[i]) / (2.0 * step);
            }
        }
        for &(a, b) in &self.sp.hess_b {
            vals[q] = 0.5 * (hb[a * n2 + b] + hb[b * n2 + a]);
            q += 1;
        }
        debug_assert_eq!(q, vals.len());
    }
}

impl<F: OcpFunctions> Transcription<'_, F> {
    /// NLP indices of (x_0, x_f), in that order.
    fn boundary_indices(&self) -> Vec<usize> {
        let (b0, bf) = (self.block(0), self.block(self.np - 1));
        (0..self.nx).map(|i| b0 + i).chain((0..self.nx).map(|i| bf + i)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coloured point Jacobian is the one-column-per-lane Jacobian bit for bit (zeros
    /// outside the probed rows), for the sit-to-stand with and without fused levels and every
    /// other activity, at points before and after seat-off and off the guess; and the colouring
    /// needs fewer dual passes than one lane per column.
    #[test]
    fn coloured_point_jacobians_equal_the_per_column_ones_bit_for_bit() {
        use crate::activity::{build_activity_problem, Activity, TaskSettings};
        use crate::sts::{Scenario, StsSettings};
        let mut cases = 0;
        for activity in Activity::ALL {
            for name in ["normal", "fused-stiff-S1-L5-L4"] {
                let sc = Scenario { segments: 8, ..Scenario::named(name).unwrap() };
                let p = build_activity_problem(activity, &TaskSettings::default(), &sc, &StsSettings::default()).unwrap();
                let tr = Transcription::new(&p);
                let nz = tr.nz;
                let passes = tr.sp.colouring.passes.len();
                assert!(passes < nz.div_ceil(CHUNK), "{activity:?} {name}: {passes} passes for {nz} columns");
                let mut z = vec![0.0; tr.n_variables()];
                tr.initial_point(&mut z);
                for (k, v) in z.iter_mut().enumerate().skip(2) {
                    *v += 0.05 * (1.0 + v.abs()) * ((k as f64) * 0.77).sin();
                }
                for p in [0, tr.np / 3, tr.np / 2, tr.np - 1] {
                    let (o, t) = (tr.block(p), tr.time_of(&z, p));
                    let (mut a, mut b) = (PointJac::default(), PointJac::default());
                    tr.point_jac(t, &z[o..o + nz], &mut a);
                    tr.point_jac_by(&Colouring::per_column(nz, [tr.nx, tr.nr, tr.nc]), t, &z[o..o + nz], &mut b);
                    let bits = |v: &[f64]| v.iter().map(|x| if *x == 0.0 { 0 } else { x.to_bits() }).collect::<Vec<u64>>();
                    for (what, x, y) in [("f", &a.f, &b.f), ("jf", &a.jf, &b.jf), ("r", &a.r, &b.r), ("jr", &a.jr, &b.jr), ("gl", &a.gl, &b.gl), ("c", &a.c, &b.c), ("jc", &a.jc, &b.jc)] {
                        assert_eq!(bits(x), bits(y), "{activity:?} {name} point {p}: {what}");
                    }
                    assert_eq!(a.l.to_bits(), b.l.to_bits());
                    assert!(a.jf.iter().chain(&a.jr).chain(&a.jc).filter(|v| **v != 0.0).count() > 200);
                    cases += 1;
                }
            }
        }
        assert_eq!(cases, 4 * 2 * Activity::ALL.len());
    }

    #[test]
    fn tape_curvature_reproduces_the_finite_difference_curvature() {
        // The sit-to-stand: every curved row (torques, COP, ground force, hip position, and the
        // fused rows' linear ones left out by the probe) active at once, with mixed signs, at
        // points before and after the seat-off, off the guess.
        use crate::sts::{build_problem, Scenario, StsSettings};
        for (name, hermite_simpson) in [("normal", false), ("fusion-S1-L5-L4", true)] {
            let sc = Scenario { segments: 8, ..Scenario::named(name).unwrap() };
            let st = StsSettings { hermite_simpson, ..Default::default() };
            let mut p = build_problem(&sc, &st).unwrap();
            p.options.hessian = HessianMode::GaussNewtonConstraints;
            let tr = Transcription::new(&p);
            let nz = tr.nz;
            let mut z = vec![0.0; tr.n_variables()];
            tr.initial_point(&mut z);
            for (k, v) in z.iter_mut().enumerate().skip(2) {
                *v += 0.05 * (1.0 + v.abs()) * ((k as f64) * 0.77).sin();
            }
            tr.ensure_cache(&z);
            let cache = tr.cache.borrow();
            let active: Vec<(usize, f64)> = tr
                .sp
                .curved_rows
                .iter()
                .enumerate()
                .filter(|(_, pairs)| !pairs.is_empty())
                .map(|(row, _)| (row, ((row as f64) * 1.7).cos()))
                .collect();
            assert!(active.len() >= 10, "{name}: {} curved rows", active.len());
            for p in [0, tr.np / 3, tr.np - 1] {
                let (o, t) = (tr.block(p), tr.time_of(&z, p));
                let (mut tape, mut fwd, mut bwd) = (vec![0.0; nz * nz], vec![0.0; nz * nz], vec![0.0; nz * nz]);
                tr.add_row_curvature(t, &z[o..o + nz], &active, &mut tape);
                // The old values (forward differences, step 1e-7) and the backward ones.
                tr.add_row_curvature_fd(t, &z[o..o + nz], &cache.points[p], &active, 1e-7, &mut fwd);
                tr.add_row_curvature_fd(t, &z[o..o + nz], &cache.points[p], &active, -1e-7, &mut bwd);
                let scale = fwd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(scale > 1e-3, "{name} point {p}: no curvature");
                let mut written = 0;
                for i in 0..nz * nz {
                    assert_eq!(tape[i] != 0.0, fwd[i] != 0.0, "{name} point {p} pair {i}: pattern");
                    written += usize::from(fwd[i] != 0.0);
                    let (row, col) = (i / nz, i % nz);
                    // Central differences (truncation O(δ²)) agree with the tape to rounding.
                    let central = 0.5 * (fwd[i] + bwd[i]);
                    let err = (tape[i] - central).abs();
                    assert!(err <= 1e-7 * (scale + central.abs()), "{name} point {p} ({row}, {col}): tape {} central {central}", tape[i]);
                    // The old forward values within their own truncation error, O(δ) = |fwd − bwd| / 2.
                    let err = (tape[i] - fwd[i]).abs();
                    let trunc = 0.5 * (fwd[i] - bwd[i]).abs();
                    assert!(err <= 1.5 * trunc + 1e-7 * (scale + fwd[i].abs()), "{name} point {p} ({row}, {col}): tape {} forward {}", tape[i], fwd[i]);
                }
                assert!(written > 100, "{name} point {p}: {written} pairs");
            }
        }
    }
}
