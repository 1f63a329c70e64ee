//! The internal formulation of the problem: variables w = (free x, slacks), equality rows
//! c(w) = 0, bounds on w, and the evaluations the iteration needs (Wächter & Biegler 2006 §3.4:
//! slacks for inequality rows; fixed variables eliminated).

// Index loops mirror the equations (j: internal variable, i: row).
#![allow(clippy::needless_range_loop)]

use super::kkt::SymPattern;
use super::NlpProblem;

/// Damping of one-sided bounds κ_d (Wächter & Biegler 2006 §3.7).
pub(crate) const KAPPA_D: f64 = 1e-4;

#[derive(PartialEq)]
pub(crate) struct StructureKey {
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) jac: Vec<(usize, usize)>,
    pub(crate) hess: Vec<(usize, usize)>,
    pub(crate) fixed: Vec<bool>,
    pub(crate) inequality: Vec<bool>,
}

impl StructureKey {
    /// The structure of a problem with these sparsity patterns and bounds: a variable with
    /// `x_l = x_u` is fixed, a row with `g_l ≠ g_u` an inequality.
    pub(crate) fn from_bounds(jac: Vec<(usize, usize)>, hess: Vec<(usize, usize)>, x_l: &[f64], x_u: &[f64], g_l: &[f64], g_u: &[f64]) -> StructureKey {
        StructureKey {
            n: x_l.len(),
            m: g_l.len(),
            jac,
            hess,
            fixed: x_l.iter().zip(x_u).map(|(l, u)| l == u).collect(),
            inequality: g_l.iter().zip(g_u).map(|(l, u)| l != u).collect(),
        }
    }
}

/// Index bookkeeping of the internal formulation w = (free x, slacks), c(w) = 0.
pub(crate) struct Layout {
    pub(crate) n: usize,
    pub(crate) m: usize,
    /// Original index of each free variable.
    pub(crate) free: Vec<usize>,
    /// Reduced index of each original variable (`usize::MAX` if fixed).
    pub(crate) reduced: Vec<usize>,
    /// Slack index (0-based among slacks) of each row, `usize::MAX` for equalities.
    pub(crate) slack_of_row: Vec<usize>,
    /// Row of each slack.
    pub(crate) row_of_slack: Vec<usize>,
    pub(crate) nw: usize,
    pub(crate) jac: Vec<(usize, usize)>,
    pub(crate) hess: Vec<(usize, usize)>,
    pub(crate) pattern: SymPattern,
    pub(crate) slot_diag: Vec<usize>,
    pub(crate) slot_hess: Vec<usize>,
    pub(crate) slot_jac: Vec<usize>,
    pub(crate) slot_slack: Vec<usize>,
}

impl Layout {
    pub(crate) fn new(key: &StructureKey) -> Layout {
        let (n, m) = (key.n, key.m);
        let mut free = Vec::new();
        let mut reduced = vec![usize::MAX; n];
        for j in 0..n {
            if !key.fixed[j] {
                reduced[j] = free.len();
                free.push(j);
            }
        }
        let nf = free.len();
        let mut slack_of_row = vec![usize::MAX; m];
        let mut row_of_slack = Vec::new();
        for i in 0..m {
            if key.inequality[i] {
                slack_of_row[i] = row_of_slack.len();
                row_of_slack.push(i);
            }
        }
        let nw = nf + row_of_slack.len();
        let dim = nw + m;
        let mut entries: Vec<(usize, usize)> = Vec::new();
        let mut slot_kind = Vec::new(); // (kind, index) to map back
        for i in 0..dim {
            entries.push((i, i));
            slot_kind.push((0u8, i));
        }
        for (k, &(r, c)) in key.hess.iter().enumerate() {
            let (rr, cr) = (reduced[r], reduced[c]);
            if rr != usize::MAX && cr != usize::MAX {
                entries.push((rr, cr));
                slot_kind.push((1, k));
            }
        }
        for (k, &(r, c)) in key.jac.iter().enumerate() {
            let cr = reduced[c];
            if cr != usize::MAX {
                entries.push((nw + r, cr));
                slot_kind.push((2, k));
            }
        }
        for (s, &r) in row_of_slack.iter().enumerate() {
            entries.push((nw + r, nf + s));
            slot_kind.push((3, s));
        }
        let (pattern, slots) = SymPattern::from_triplets(dim, &entries);
        let mut slot_diag = vec![0; dim];
        let mut slot_hess = vec![usize::MAX; key.hess.len()];
        let mut slot_jac = vec![usize::MAX; key.jac.len()];
        let mut slot_slack = vec![0; row_of_slack.len()];
        for (e, &(kind, k)) in slot_kind.iter().enumerate() {
            match kind {
                0 => slot_diag[k] = slots[e],
                1 => slot_hess[k] = slots[e],
                2 => slot_jac[k] = slots[e],
                _ => slot_slack[k] = slots[e],
            }
        }
        Layout {
            n,
            m,
            free,
            reduced,
            slack_of_row,
            row_of_slack,
            nw,
            jac: key.jac.clone(),
            hess: key.hess.clone(),
            pattern,
            slot_diag,
            slot_hess,
            slot_jac,
            slot_slack,
        }
    }
    pub(crate) fn nf(&self) -> usize {
        self.free.len()
    }
}

/// Function values at one internal point.
#[derive(Clone)]
pub(crate) struct Point {
    pub(crate) w: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) f: f64,
    pub(crate) g: Vec<f64>,
    pub(crate) c: Vec<f64>,
}

/// The problem as the iteration sees it: w = (free x, slacks), bounds, evaluations.
pub(crate) struct Internal<'a> {
    pub(crate) p: &'a dyn NlpProblem,
    pub(crate) lay: &'a Layout,
    pub(crate) x_fixed: Vec<f64>,
    /// Right-hand side of equality rows (g_l).
    pub(crate) g_eq: Vec<f64>,
    pub(crate) lw: Vec<f64>,
    pub(crate) uw: Vec<f64>,
    pub(crate) has_l: Vec<bool>,
    pub(crate) has_u: Vec<bool>,
    /// Unrelaxed original bounds, for the reported violation.
    pub(crate) g_l: Vec<f64>,
    pub(crate) g_u: Vec<f64>,
    /// Factors the rows were scaled by (1 without scaling): the violation is reported unscaled.
    pub(crate) con_scale: Vec<f64>,
}

impl Internal<'_> {
    pub(crate) fn full_x(&self, w: &[f64]) -> Vec<f64> {
        let mut x = self.x_fixed.clone();
        for (k, &j) in self.lay.free.iter().enumerate() {
            x[j] = w[k];
        }
        x
    }
    /// Evaluates f, g and c at w; `None` if anything is not finite.
    pub(crate) fn eval(&self, w: &[f64]) -> Option<Point> {
        let x = self.full_x(w);
        let f = self.p.objective(&x);
        if !f.is_finite() {
            return None;
        }
        let (g, c) = self.rows(&x, w)?;
        Some(Point { w: w.to_vec(), x, f, g, c })
    }
    /// c(w) alone (the restoration problem's constraints); `None` if not finite.
    pub(crate) fn eval_c(&self, w: &[f64]) -> Option<Vec<f64>> {
        Some(self.rows(&self.full_x(w), w)?.1)
    }
    /// g(x) and c(w) = g − (slack or right-hand side); `None` if g is not finite.
    fn rows(&self, x: &[f64], w: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let mut g = vec![0.0; self.lay.m];
        self.p.constraints(x, &mut g);
        if g.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let nf = self.lay.nf();
        let c = (0..self.lay.m)
            .map(|i| {
                let s = self.lay.slack_of_row[i];
                if s == usize::MAX {
                    g[i] - self.g_eq[i]
                } else {
                    g[i] - w[nf + s]
                }
            })
            .collect();
        Some((g, c))
    }
    /// Gradient of f with respect to w (zero for slacks).
    pub(crate) fn grad(&self, pt: &Point) -> Option<Vec<f64>> {
        let mut gx = vec![0.0; self.lay.n];
        self.p.gradient(&pt.x, &mut gx);
        if gx.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut gw = vec![0.0; self.lay.nw];
        for (k, &j) in self.lay.free.iter().enumerate() {
            gw[k] = gx[j];
        }
        Some(gw)
    }
    pub(crate) fn jac(&self, pt: &Point) -> Option<Vec<f64>> {
        let mut v = vec![0.0; self.lay.jac.len()];
        self.p.jacobian_values(&pt.x, &mut v);
        if v.iter().any(|a| !a.is_finite()) {
            return None;
        }
        Some(v)
    }
    /// out = Aᵀ y (length nw).
    pub(crate) fn at_mul(&self, jv: &[f64], y: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.lay.nw];
        for (k, &(r, c)) in self.lay.jac.iter().enumerate() {
            let cr = self.lay.reduced[c];
            if cr != usize::MAX {
                out[cr] += jv[k] * y[r];
            }
        }
        let nf = self.lay.nf();
        for (s, &r) in self.lay.row_of_slack.iter().enumerate() {
            out[nf + s] -= y[r];
        }
        out
    }
    /// Barrier function φ_μ(w) (with the one-sided-bound damping term).
    pub(crate) fn barrier(&self, pt: &Point, mu: f64) -> f64 {
        let mut phi = pt.f;
        for j in 0..self.lay.nw {
            let w = pt.w[j];
            if self.has_l[j] {
                phi -= mu * (w - self.lw[j]).ln();
                if !self.has_u[j] {
                    phi += KAPPA_D * mu * (w - self.lw[j]);
                }
            }
            if self.has_u[j] {
                phi -= mu * (self.uw[j] - w).ln();
                if !self.has_l[j] {
                    phi += KAPPA_D * mu * (self.uw[j] - w);
                }
            }
        }
        phi
    }
    /// ∇φ_μ(w).
    pub(crate) fn barrier_grad(&self, w: &[f64], gf: &[f64], mu: f64) -> Vec<f64> {
        let mut g = gf.to_vec();
        for j in 0..self.lay.nw {
            if self.has_l[j] {
                g[j] -= mu / (w[j] - self.lw[j]);
                if !self.has_u[j] {
                    g[j] += KAPPA_D * mu;
                }
            }
            if self.has_u[j] {
                g[j] += mu / (self.uw[j] - w[j]);
                if !self.has_l[j] {
                    g[j] -= KAPPA_D * mu;
                }
            }
        }
        g
    }
    /// Largest α ∈ (0, 1] with w + α d ≥ (1 − τ)(w − l) from the bounds (fraction to the
    /// boundary, Eq. 15).
    pub(crate) fn max_step(&self, w: &[f64], d: &[f64], tau: f64) -> f64 {
        let mut a: f64 = 1.0;
        for j in 0..self.lay.nw {
            if self.has_l[j] && d[j] < 0.0 {
                a = a.min(-tau * (w[j] - self.lw[j]) / d[j]);
            }
            if self.has_u[j] && d[j] > 0.0 {
                a = a.min(tau * (self.uw[j] - w[j]) / d[j]);
            }
        }
        a
    }
    /// Violation of the original constraints and bounds at x, unrelaxed.
    pub(crate) fn violation(&self, pt: &Point) -> f64 {
        let mut v: f64 = 0.0;
        for i in 0..self.lay.m {
            v = v.max((self.g_l[i] - pt.g[i]).max(pt.g[i] - self.g_u[i]) / self.con_scale[i]);
        }
        v.max(0.0)
    }
}

pub(crate) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a.max(b.abs()))
}
pub(crate) fn norm_1(v: &[f64]) -> f64 {
    v.iter().map(|a| a.abs()).sum()
}

/// Iterate state (primal–dual) of the internal problem.
#[derive(Clone)]
pub(crate) struct Iterate {
    pub(crate) pt: Point,
    pub(crate) y: Vec<f64>,
    pub(crate) zl: Vec<f64>,
    pub(crate) zu: Vec<f64>,
}
pub(crate) type Bounds = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// Relaxes a bound outward by `factor·max(1, |b|)` (Ipopt `bound_relax_factor`).
pub(crate) fn relax(b: f64, factor: f64, up: bool) -> f64 {
    let d = factor * b.abs().max(1.0);
    if up {
        b + d
    } else {
        b - d
    }
}

/// Pushes `v` inside [l, u] by the rule of Wächter & Biegler (2006) §3.6.
pub(crate) fn push_inside(v: f64, l: f64, u: f64, has_l: bool, has_u: bool, kappa: f64) -> f64 {
    let mut v = v;
    if has_l && has_u {
        let pl = (kappa * l.abs().max(1.0)).min(kappa * (u - l));
        let pu = (kappa * u.abs().max(1.0)).min(kappa * (u - l));
        v = v.max(l + pl).min(u - pu);
    } else if has_l {
        v = v.max(l + kappa * l.abs().max(1.0));
    } else if has_u {
        v = v.min(u - kappa * u.abs().max(1.0));
    }
    v
}
