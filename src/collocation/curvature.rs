//! Exact second derivatives of a weighted sum of point rows, for
//! [`HessianMode::GaussNewtonConstraints`](super::HessianMode::GaussNewtonConstraints).
//!
//! The point functions are evaluated once with [`TapeVar`], a [`Scalar`] that records every
//! operation on a thread-local tape (its argument nodes and its first and second local
//! partials; a value plus or minus a constant shares its argument's node). Then
//! [`hessian_columns`] runs one forward sweep carrying the tangents along `m` chosen inputs
//! and one reverse sweep carrying the adjoint of `φ = Σ coef · row` and its tangents
//! (forward-over-reverse, second-order adjoints; Griewank & Walther, *Evaluating
//! Derivatives*, 2nd ed., SIAM 2008, ch. 5): the columns `∂²φ/∂v ∂v_d` for the `m` inputs `d`
//! at the cost of roughly four `m`-wide dual-number passes, independent of how many rows are
//! summed, and without the truncation error of a finite difference.

use std::cell::RefCell;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::scalar::Scalar;

/// Index of "no node": a constant, or the missing second argument of a unary node.
const NONE: u32 = u32::MAX;

/// One recorded operation `y = g(a, b)`: its arguments and local partials.
#[derive(Clone, Copy, Debug)]
struct Node {
    a: u32,
    b: u32,
    da: f64,
    db: f64,
    haa: f64,
    hab: f64,
    hbb: f64,
}

thread_local! {
    static TAPE: RefCell<Vec<Node>> = const { RefCell::new(Vec::new()) };
    static SWEEP: RefCell<Sweep> = const { RefCell::new(Sweep::new()) };
}

/// Buffers of the two sweeps, kept between calls (no allocation or clearing once grown).
/// Tangents are stored only for the nodes that have one, `W` values each, at their slot.
struct Sweep {
    slot: Vec<u32>,
    tangent: Vec<f64>,
    adj: Vec<f64>,
    adj_slot: Vec<u32>,
    adj_tangent: Vec<f64>,
}

impl Sweep {
    const fn new() -> Self {
        Sweep { slot: Vec::new(), tangent: Vec::new(), adj: Vec::new(), adj_slot: Vec::new(), adj_tangent: Vec::new() }
    }
}

/// A value on the current thread's tape (see the module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TapeVar {
    v: f64,
    i: u32,
}

fn push(n: Node) -> u32 {
    TAPE.with(|t| {
        let mut t = t.borrow_mut();
        t.push(n);
        (t.len() - 1) as u32
    })
}

impl TapeVar {
    /// Clears the tape and records `values.len()` inputs (nodes `0..values.len()`), into `out`.
    pub(crate) fn start(values: &[f64], out: &mut Vec<TapeVar>) {
        TAPE.with(|t| t.borrow_mut().clear());
        out.clear();
        let leaf = Node { a: NONE, b: NONE, da: 0.0, db: 0.0, haa: 0.0, hab: 0.0, hbb: 0.0 };
        out.extend(values.iter().map(|&v| TapeVar { v, i: push(leaf) }));
    }

    /// The tape node of this value (`None` for a constant).
    pub(crate) fn node(&self) -> Option<usize> {
        (self.i != NONE).then_some(self.i as usize)
    }

    #[inline]
    fn unary(self, v: f64, d: f64, h: f64) -> Self {
        if self.i == NONE {
            return TapeVar { v, i: NONE };
        }
        TapeVar { v, i: push(Node { a: self.i, b: NONE, da: d, db: 0.0, haa: h, hab: 0.0, hbb: 0.0 }) }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn binary(self, o: Self, v: f64, da: f64, db: f64, haa: f64, hab: f64, hbb: f64) -> Self {
        match (self.i == NONE, o.i == NONE) {
            (true, true) => TapeVar { v, i: NONE },
            (false, true) => self.unary(v, da, haa),
            (true, false) => o.unary(v, db, hbb),
            (false, false) => TapeVar { v, i: push(Node { a: self.i, b: o.i, da, db, haa, hab, hbb }) },
        }
    }
}

impl Add for TapeVar {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        match (self.i == NONE, o.i == NONE) {
            (_, true) => TapeVar { v: self.v + o.v, i: self.i },
            (true, false) => TapeVar { v: self.v + o.v, i: o.i },
            _ => self.binary(o, self.v + o.v, 1.0, 1.0, 0.0, 0.0, 0.0),
        }
    }
}
impl Sub for TapeVar {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        if o.i == NONE {
            return TapeVar { v: self.v - o.v, i: self.i };
        }
        self.binary(o, self.v - o.v, 1.0, -1.0, 0.0, 0.0, 0.0)
    }
}
impl Mul for TapeVar {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        self.binary(o, self.v * o.v, o.v, self.v, 0.0, 1.0, 0.0)
    }
}
impl Div for TapeVar {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        self.binary(o, q, inv, -q * inv, 0.0, -inv * inv, 2.0 * q * inv * inv)
    }
}
impl Neg for TapeVar {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.unary(-self.v, -1.0, 0.0)
    }
}
impl AddAssign for TapeVar {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for TapeVar {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl MulAssign for TapeVar {
    #[inline]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}
impl Add<f64> for TapeVar {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        TapeVar { v: self.v + o, i: self.i }
    }
}
impl Sub<f64> for TapeVar {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        TapeVar { v: self.v - o, i: self.i }
    }
}
impl Mul<f64> for TapeVar {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        self.unary(self.v * o, o, 0.0)
    }
}
impl Div<f64> for TapeVar {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        self.unary(self.v / o, 1.0 / o, 0.0)
    }
}

impl Scalar for TapeVar {
    #[inline]
    fn cst(v: f64) -> Self {
        TapeVar { v, i: NONE }
    }
    #[inline]
    fn re(&self) -> f64 {
        self.v
    }
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(c, -s, -c)
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.unary(e, e, e)
    }
    fn ln(self) -> Self {
        let inv = 1.0 / self.v;
        self.unary(self.v.ln(), inv, -inv * inv)
    }
    fn tanh(self) -> Self {
        let t = self.v.tanh();
        let d = 1.0 - t * t;
        self.unary(t, d, -2.0 * t * d)
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.unary(s, 0.5 / s, -0.25 / (s * self.v))
    }
    fn powi(self, n: i32) -> Self {
        let (d, h) = match n {
            0 => (0.0, 0.0),
            1 => (1.0, 0.0),
            _ => {
                let nf = n as f64;
                (nf * self.v.powi(n - 1), nf * (nf - 1.0) * self.v.powi(n - 2))
            }
        };
        self.unary(self.v.powi(n), d, h)
    }
    fn softplus(self) -> Self {
        let sp = f64::softplus(self.v);
        // σ(x) = 1 − e^{−softplus(x)} would lose digits for large x; use the logistic directly.
        let sig = if self.v >= 0.0 {
            1.0 / (1.0 + (-self.v).exp())
        } else {
            let e = self.v.exp();
            e / (1.0 + e)
        };
        self.unary(sp, sig, sig * (1.0 - sig))
    }
}

/// After a recording ([`TapeVar::start`] and an evaluation), the second derivatives of
/// `φ = Σ coef · node` over `outputs` (tape node, coefficient) along the `dirs` inputs:
/// `out[k · m + c] = ∂²φ / ∂v_k ∂v_{dirs[c]}` for every input `k < n_inputs` (`m = dirs.len()`).
/// Directions go up to [`MAX_WIDTH`] at a time (fixed-width tangents: the inner loops vectorise).
pub(crate) fn hessian_columns(n_inputs: usize, dirs: &[usize], outputs: &[(usize, f64)], out: &mut [f64]) {
    let m = dirs.len();
    out[..n_inputs * m].iter_mut().for_each(|v| *v = 0.0);
    TAPE.with(|tape| {
        SWEEP.with(|sweep| {
            let tape = tape.borrow();
            let mut sw = sweep.borrow_mut();
            for (chunk, ds) in dirs.chunks(MAX_WIDTH).enumerate() {
                let (sw, c0) = (&mut *sw, chunk * MAX_WIDTH);
                macro_rules! widths {
                    ($($w:literal),*) => {
                        match ds.len() {
                            $(n if n <= $w => sweep_chunk::<$w>(&tape, n_inputs, ds, outputs, sw, out, m, c0),)*
                            _ => unreachable!(),
                        }
                    };
                }
                widths!(2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24);
            }
        })
    })
}

/// Most directions per sweep (more go in several sweeps).
const MAX_WIDTH: usize = 24;

#[inline]
fn lane<const W: usize>(v: &[f64], slot: u32) -> &[f64; W] {
    let at = slot as usize * W;
    v[at..at + W].try_into().unwrap()
}

#[inline]
fn lane_mut<const W: usize>(v: &mut [f64], slot: u32) -> &mut [f64; W] {
    let at = slot as usize * W;
    (&mut v[at..at + W]).try_into().unwrap()
}

/// The reverse step of one node `k` towards its arguments.
struct Reverse<'s> {
    adj_slot: &'s mut [u32],
    adj_tangent: &'s mut [f64],
    adj_live: &'s mut u32,
    tangent: &'s [f64],
    /// Slots of ȧ_k, ṫ_a, ṫ_b (NONE: zero).
    sk: u32,
    sa: u32,
    sb: u32,
}

impl Reverse<'_> {
    /// `ȧ_arg += d · ȧ_k + wa · ṫ_a + wb · ṫ_b`.
    #[inline(always)]
    fn push<const W: usize>(&mut self, arg: usize, d: f64, wa: f64, wb: f64) {
        let wa = if self.sa == NONE { 0.0 } else { wa };
        let wb = if self.sb == NONE { 0.0 } else { wb };
        if self.sk == NONE && wa == 0.0 && wb == 0.0 {
            return;
        }
        if self.adj_slot[arg] == NONE {
            self.adj_slot[arg] = *self.adj_live;
            *lane_mut::<W>(self.adj_tangent, *self.adj_live) = [0.0; W];
            *self.adj_live += 1;
        }
        let at = self.adj_slot[arg];
        if self.sk != NONE {
            // Distinct slots (an argument precedes its node): split the buffer between them.
            let (lo, hi) = (at.min(self.sk) as usize * W, at.max(self.sk) as usize * W);
            let (head, tail) = self.adj_tangent.split_at_mut(hi);
            let (x, y): (&[f64; W], &mut [f64; W]) = if at < self.sk {
                ((&tail[..W]).try_into().unwrap(), (&mut head[lo..lo + W]).try_into().unwrap())
            } else {
                ((&head[lo..lo + W]).try_into().unwrap(), (&mut tail[..W]).try_into().unwrap())
            };
            axpy(y, d, x);
        }
        let t = lane_mut::<W>(self.adj_tangent, at);
        if wa != 0.0 {
            axpy(t, wa, lane::<W>(self.tangent, self.sa));
        }
        if wb != 0.0 {
            axpy(t, wb, lane::<W>(self.tangent, self.sb));
        }
    }
}

/// `y += a x` (`x` copied first: a local cannot alias `y`, so the loop vectorises).
#[inline(always)]
fn axpy<const W: usize>(y: &mut [f64; W], a: f64, x: &[f64; W]) {
    let x = *x;
    for c in 0..W {
        y[c] += a * x[c];
    }
}

/// `y = a x` (as [`axpy`]).
#[inline(always)]
fn scale<const W: usize>(y: &mut [f64; W], a: f64, x: &[f64; W]) {
    let x = *x;
    *y = std::array::from_fn(|c| a * x[c]);
}

/// `y = a x + b z` (as [`axpy`]).
#[inline(always)]
fn combine<const W: usize>(y: &mut [f64; W], a: f64, x: &[f64; W], b: f64, z: &[f64; W]) {
    let (x, z) = (*x, *z);
    *y = std::array::from_fn(|c| a * x[c] + b * z[c]);
}

/// One forward and one reverse sweep for up to `W` directions `dirs`, into the columns
/// `c0..c0 + dirs.len()` of `out` (row stride `m`).
#[allow(clippy::too_many_arguments)]
fn sweep_chunk<const W: usize>(
    tape: &[Node],
    n_inputs: usize,
    dirs: &[usize],
    outputs: &[(usize, f64)],
    sw: &mut Sweep,
    out: &mut [f64],
    m: usize,
    c0: usize,
) {
    let Sweep { slot, tangent, adj, adj_slot, adj_tangent } = sw;
    let n = tape.len();
    // The nodes that feed an output (`adj_slot` doubles as the mark: 0 reached, NONE not):
    // only their tangents are needed.
    adj_slot.clear();
    adj_slot.resize(n, NONE);
    for &(node, _) in outputs {
        adj_slot[node] = 0;
    }
    for k in (n_inputs..n).rev() {
        if adj_slot[k] != NONE {
            let nd = tape[k];
            adj_slot[nd.a as usize] = 0;
            if nd.b != NONE {
                adj_slot[nd.b as usize] = 0;
            }
        }
    }
    slot.clear();
    slot.resize(n, NONE);
    if tangent.len() < n * W {
        tangent.resize(n * W, 0.0);
    }
    let mut live = 0u32;
    for (c, &d) in dirs.iter().enumerate() {
        slot[d] = live;
        let t = lane_mut::<W>(tangent, live);
        *t = [0.0; W];
        t[c] = 1.0;
        live += 1;
    }
    // Forward: the tangents of the nodes that depend on a direction and feed an output
    // (written before they are read).
    for k in n_inputs..n {
        if adj_slot[k] == NONE {
            continue;
        }
        let nd = tape[k];
        let sa = slot[nd.a as usize];
        let sb = if nd.b == NONE { NONE } else { slot[nd.b as usize] };
        if sa == NONE && sb == NONE {
            continue;
        }
        let (head, rest) = tangent.split_at_mut(live as usize * W);
        let tk: &mut [f64; W] = (&mut rest[..W]).try_into().unwrap();
        match (sa != NONE, sb != NONE) {
            (true, true) => combine(tk, nd.da, lane::<W>(head, sa), nd.db, lane::<W>(head, sb)),
            (true, false) => scale(tk, nd.da, lane::<W>(head, sa)),
            _ => scale(tk, nd.db, lane::<W>(head, sb)),
        }
        slot[k] = live;
        live += 1;
    }
    // Reverse: the adjoints of φ and their tangents,
    // ȧ_arg += ∂g/∂arg · ȧ_k + ā_k (∂²g/∂arg∂a ṫ_a + ∂²g/∂arg∂b ṫ_b).
    adj.clear();
    adj.resize(n, 0.0);
    adj_slot.iter_mut().for_each(|s| *s = NONE);
    if adj_tangent.len() < n * W {
        adj_tangent.resize(n * W, 0.0);
    }
    let mut adj_live = 0u32;
    for &(node, coef) in outputs {
        adj[node] += coef;
    }
    for k in (n_inputs..n).rev() {
        let nd = tape[k];
        let ab = adj[k];
        let sk = adj_slot[k];
        if ab == 0.0 && sk == NONE {
            continue;
        }
        let (a, b) = (nd.a as usize, nd.b as usize);
        let has_b = nd.b != NONE;
        adj[a] += nd.da * ab;
        if has_b {
            adj[b] += nd.db * ab;
        }
        let sa = slot[a];
        let sb = if has_b { slot[b] } else { NONE };
        let mut ctx = Reverse { adj_slot, adj_tangent, adj_live: &mut adj_live, tangent, sk, sa, sb };
        ctx.push::<W>(a, nd.da, ab * nd.haa, ab * nd.hab);
        if has_b {
            ctx.push::<W>(b, nd.db, ab * nd.hab, ab * nd.hbb);
        }
    }
    for k in 0..n_inputs {
        if adj_slot[k] != NONE {
            let t = lane::<W>(adj_tangent, adj_slot[k]);
            out[k * m + c0..k * m + c0 + dirs.len()].copy_from_slice(&t[..dirs.len()]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<S: Scalar>(x: &[S]) -> [S; 2] {
        let a = (x[0] * x[1]).sin() + x[2].exp() / (x[0] + 3.0) - x[1].powi(3) * 0.5;
        let b = (x[2] * x[2] + 1.0).sqrt().ln() * x[0].tanh() + (x[1] - x[2]).softplus() + x[0].cos().abs();
        [a, b]
    }

    #[test]
    fn tape_hessian_columns_match_central_differences_of_dual_gradients() {
        use crate::scalar::Dual;
        let x0 = [0.7, -0.4, 0.3];
        let coef = [1.3, -0.6];
        let mut v = Vec::new();
        TapeVar::start(&x0, &mut v);
        let y = f(&v);
        assert!((y[0].re() - f(&x0)[0]).abs() < 1e-15 && (y[1].re() - f(&x0)[1]).abs() < 1e-15);
        let outputs: Vec<(usize, f64)> = (0..2).map(|i| (y[i].node().unwrap(), coef[i])).collect();
        let dirs = [2, 0];
        let mut cols = vec![0.0; 3 * 2];
        hessian_columns(3, &dirs, &outputs, &mut cols);
        let grad = |x: &[f64]| -> Vec<f64> {
            let d: Vec<Dual<3>> = x.iter().enumerate().map(|(i, &v)| Dual::var(v, i)).collect();
            let y = f(&d);
            (0..3).map(|k| coef[0] * y[0].eps[k] + coef[1] * y[1].eps[k]).collect()
        };
        for (c, &d) in dirs.iter().enumerate() {
            let h = 1e-5;
            let (mut xp, mut xm) = (x0, x0);
            xp[d] += h;
            xm[d] -= h;
            let (gp, gm) = (grad(&xp), grad(&xm));
            for k in 0..3 {
                let fd = (gp[k] - gm[k]) / (2.0 * h);
                assert!((cols[k * 2 + c] - fd).abs() < 1e-8 * (1.0 + fd.abs()), "[{k},{d}]: {} vs {fd}", cols[k * 2 + c]);
            }
        }
    }
}

