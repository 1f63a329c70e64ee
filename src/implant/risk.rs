//! The probability of impingement under a placement error, the AID margin at a percentile, and
//! the robust cup (the orientation minimising that probability).
//!
//! With the achieved orientation x = (inclination, anteversion, stem anteversion) Gaussian
//! around the plan ([`super::placement`]), the probability is
//!   P = Pr[ F(x) ≤ 0 ],   F(x) = min over the motion of θ_AID(t, x)        (Eq. 10–11),
//! the integral of an indicator. It is computed deterministically, without sampling:
//!
//! 1. **Anteversion, exactly.** For a fixed inclination I the cup axis
//!    n(a) = (sin a, −cos a cos I, cos a sin I) runs along a great circle, so for every instant
//!    e_t·n(a) = A_t sin a + B_t cos a = R_t sin(a + ψ_t) with A_t = e_x, B_t = −e_y cos I +
//!    e_z sin I. θ_AID > 0 ⟺ e_t·n > cos(limit) (φ_stem = acos(e·n) < limit), so the safe set of
//!    each instant is an arc, found with one asin, and the safe set of the motion is their
//!    intersection (an interval when cos(limit) ≥ 0). The anteversion error's Gaussian mass on
//!    the complement is a sum of erfc's: no interpolation and no sampling along this axis.
//! 2. **Inclination**, by the trapezoid rule on a lattice of step SD/3 over ±5 SD, the
//!    inclination-dependent part of the correlated anteversion mean moving with each node.
//!    The lattice is shared by every target orientation (the map, the robust search).
//! 3. **Stem anteversion**, by 10-point Gauss–Hermite.
//!
//! The stated error ([`PlacementRisk::probability_error`]) is the difference between this rule
//! and one with half the nodes (lattice SD·2/3, 7-point Gauss–Hermite), plus 10⁻⁶ for the
//! truncated inclination tails (2Φ(−5) = 5.7·10⁻⁷). tests/placement_error.rs checks it against
//! 10⁶-sample Monte Carlo. The percentile margin solves CDF(c) = q for c, where CDF(c) is the
//! same integral with the threshold cos(limit − c), by a bracketed Newton iteration on the exact
//! derivative (each safe-set endpoint moves with the threshold as 1/(R√(1 − k²))); it is exact
//! to 10⁻⁷ rad in c given the quadrature.
//!
//! Reproducibility: every transcendental function here is the `libm` crate's (a port of musl's
//! libm, the same code natively and in wasm), the evaluation order is fixed (no hash maps, no
//! threads), and Rust does not contract a·b + c into FMA, so the numbers agree to the last digit
//! across platforms. When every SD is zero the answers are the nominal ones of
//! [`super::motion::aid_trajectory`], exactly.

use super::geometry::Implant;
use super::motion::{aid_trajectory, HipMotion};
use super::optimise::{CupRecommendation, OptimiserSettings};
use super::orientation::CupOrientation;
use super::placement::{validate_percentile, PlacementError};
use super::scan::grid_values;
use crate::error::InputError;
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI, SQRT_2, TAU};

/// The inclination quadrature spans the mean ± this many SDs.
const INCLINATION_WINDOW_SD: f64 = 5.0;
/// The stated error's floor: the inclination tails beyond ±5 SD (2Φ(−5) = 5.7e-7), rounded up.
pub const PROBABILITY_ERROR_FLOOR: f64 = 1e-6;
/// Two robust candidates tie when both probabilities lie within this of the lowest (and neither
/// is above the nominal cup's): the stated error's floor, below which the method does not
/// resolve probabilities; the larger percentile margin then wins. (It was 10⁻³, which let a
/// cup 0.02 percentage point riskier than the nominal one win on its margin.)
pub const ROBUST_TIE_PROBABILITY: f64 = PROBABILITY_ERROR_FLOOR;
/// Step of the robust search's grid (deg).
pub const ROBUST_GRID_STEP_DEG: f64 = 1.0;
/// The reported margin is solved to this (rad, 5.7e-6°); the robust search compares margins
/// solved to [`SEARCH_QUANTILE_TOLERANCE_RAD`] (0.006°).
const QUANTILE_TOLERANCE_RAD: f64 = 1e-7;
const SEARCH_QUANTILE_TOLERANCE_RAD: f64 = 1e-4;
/// At most this many tied cups get their percentile margin computed: those whose mean
/// placement has the largest min AID (and the nominal cup, if tied).
const MAX_TIE_CANDIDATES: usize = 6;

#[derive(Clone, Copy, Debug)]
struct Quadrature {
    /// Inclination lattice step, in inclination SDs.
    inclination_step_sd: f64,
    /// Gauss–Hermite nodes in stem anteversion.
    stem_nodes: usize,
}

const FINE: Quadrature = Quadrature { inclination_step_sd: 1.0 / 3.0, stem_nodes: 10 };
const COARSE: Quadrature = Quadrature { inclination_step_sd: 2.0 / 3.0, stem_nodes: 7 };
/// The robust search ranks tied cups by margins on this cheaper rule (a ranking, not a report).
const RANKING: Quadrature = Quadrature { inclination_step_sd: 1.0, stem_nodes: 5 };

/// Gauss–Hermite nodes and weights for ∫ e^{−x²} f(x) dx (Newton on the orthonormal Hermite
/// recurrence, as Numerical Recipes' `gauher`; basic arithmetic and `libm` only).
pub fn gauss_hermite(n: usize) -> (Vec<f64>, Vec<f64>) {
    let pim4 = 0.751_125_544_464_942_5; // π^(−1/4)
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    let mut z = 0.0;
    for i in 0..n.div_ceil(2) {
        z = match i {
            0 => libm::sqrt(2.0 * nf + 1.0) - 1.85575 * libm::pow(2.0 * nf + 1.0, -0.16667),
            1 => z - 1.14 * libm::pow(nf, 0.426) / z,
            2 => 1.86 * z - 0.86 * x[0],
            3 => 1.91 * z - 0.91 * x[1],
            _ => 2.0 * z - x[i - 2],
        };
        let mut pp = 0.0;
        for _ in 0..100 {
            let (mut p1, mut p2) = (pim4, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                let jf = j as f64;
                p1 = z * libm::sqrt(2.0 / (jf + 1.0)) * p2 - libm::sqrt(jf / (jf + 1.0)) * p3;
            }
            pp = libm::sqrt(2.0 * nf) * p2;
            let z1 = z;
            z = z1 - p1 / pp;
            if (z - z1).abs() <= 1e-15 * z.abs().max(1.0) {
                break;
            }
        }
        x[i] = z;
        x[n - 1 - i] = -z;
        w[i] = 2.0 / (pp * pp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// Upper tail of the standard normal, Q(x) = Pr[Z > x] (`libm::erfc`; exact in the tails).
fn upper_tail(x: f64) -> f64 {
    0.5 * libm::erfc(x / SQRT_2)
}

/// Pr[l < Z < h] for standard normal Z, l ≤ h (either may be infinite), without cancellation.
fn gauss_mass(l: f64, h: f64) -> f64 {
    if l >= 0.0 {
        upper_tail(l) - upper_tail(h)
    } else if h <= 0.0 {
        upper_tail(-h) - upper_tail(-l)
    } else {
        1.0 - upper_tail(-l) - upper_tail(h)
    }
}

fn rotate_z(angle: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = (libm::sin(angle), libm::cos(angle));
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

fn rotate_x(angle: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = (libm::sin(angle), libm::cos(angle));
    [v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]]
}

/// The neck axis of every instant as a function of the stem anteversion s:
/// e_t(s) = sin s · p_t + cos s · q_t + c_t (the stem-frame axis (−sin β sin s, −cos β,
/// sin β cos s) of [`Implant::neck_axis_in_stem`] is linear in (sin s, cos s), and so is every
/// rotation after it).
struct NeckBasis {
    p: Vec<[f64; 3]>,
    q: Vec<[f64; 3]>,
    c: Vec<[f64; 3]>,
}

impl NeckBasis {
    fn new(implant: &Implant, motion: &HipMotion) -> Self {
        let b = PI - implant.neck_shaft_angle_rad;
        let (sb, cb) = (libm::sin(b), libm::cos(b));
        let to_pelvis = |q: f64, v: [f64; 3]| rotate_z(q, rotate_z(implant.stem_flexion_rad, rotate_x(implant.stem_adduction_rad, v)));
        let hips = &motion.hip_flexion_rad;
        NeckBasis {
            p: hips.iter().map(|&q| to_pelvis(q, [-sb, 0.0, 0.0])).collect(),
            q: hips.iter().map(|&q| to_pelvis(q, [0.0, 0.0, sb])).collect(),
            c: hips.iter().map(|&q| to_pelvis(q, [0.0, -cb, 0.0])).collect(),
        }
    }
}

/// Sorted, disjoint open intervals of the line's coordinate (rad) inside its window.
type Intervals = Vec<(f64, f64)>;

/// The coordinate a line runs along. Along each of them every instant's e_t·n is exactly
/// A sin x + B cos x + C = R sin(x + ψ) + C:
/// - anteversion a at fixed inclination I and stem: A = e_x, B = −e_y cos I + e_z sin I, C = 0
///   (n runs along a great circle);
/// - stem anteversion s at a fixed cup n: A = p·n, B = q·n, C = c·n ([`NeckBasis`]);
/// - inclination i at fixed anteversion a and stem: A = e_z cos a, B = −e_y cos a, C = e_x sin a.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Axis {
    Anteversion,
    Stem,
    Inclination,
}

impl Axis {
    /// The stretch of the coordinate the line covers; beyond it counts as impinging (its
    /// Gaussian mass is below 10⁻²⁰ for every accepted plan and SD).
    fn window(self) -> (f64, f64) {
        match self {
            Axis::Anteversion | Axis::Stem => (-FRAC_PI_2, FRAC_PI_2),
            Axis::Inclination => (-FRAC_PI_2, PI),
        }
    }
}

/// One line: per instant (R_t, ψ_t, C_t), and the safe set at the impingement threshold.
struct Line {
    axis: Axis,
    sinusoids: Vec<(f64, f64, f64)>,
    safe: Intervals,
}

/// The coordinates inside `window` (length < 2π) where R sin(x + ψ) > threshold: at most two
/// intervals (`count` of `pieces`).
fn arc_pieces(r: f64, psi: f64, threshold: f64, window: (f64, f64)) -> ([(f64, f64); 2], usize) {
    let mut pieces = [(0.0, 0.0); 2];
    if r <= 1e-300 {
        if 0.0 > threshold {
            pieces[0] = window;
            return (pieces, 1);
        }
        return (pieces, 0);
    }
    let k = threshold / r;
    if k >= 1.0 {
        return (pieces, 0);
    }
    if k < -1.0 {
        pieces[0] = window;
        return (pieces, 1);
    }
    // sin y > k on (asin k, π − asin k): centre π/2 − ψ, half-width π/2 − asin k (≤ π)
    let half = FRAC_PI_2 - libm::asin(k);
    let mut centre = FRAC_PI_2 - psi;
    let mid = 0.5 * (window.0 + window.1);
    centre -= TAU * ((centre - mid) / TAU).round();
    let mut count = 0;
    for shift in [-TAU, 0.0, TAU] {
        let lo = (centre + shift - half).max(window.0);
        let hi = (centre + shift + half).min(window.1);
        if lo < hi && count < 2 {
            pieces[count] = (lo, hi);
            count += 1;
        }
    }
    (pieces, count)
}

/// `a` ∩ `b` into `out` (cleared first).
fn intersect_into(a: &[(f64, f64)], b: &[(f64, f64)], out: &mut Intervals) {
    out.clear();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let lo = a[i].0.max(b[j].0);
        let hi = a[i].1.min(b[j].1);
        if lo < hi {
            out.push((lo, hi));
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
}

/// The coordinates where every instant's e_t·n > τ.
fn safe_set(axis: Axis, sinusoids: &[(f64, f64, f64)], tau: f64) -> Intervals {
    let window = axis.window();
    let mut set = Vec::with_capacity(4);
    set.push(window);
    let mut next = Vec::with_capacity(4);
    for &(r, psi, c) in sinusoids {
        let (pieces, count) = arc_pieces(r, psi, tau - c, window);
        intersect_into(&set, &pieces[..count], &mut next);
        std::mem::swap(&mut set, &mut next);
        if set.is_empty() {
            break;
        }
    }
    set
}

/// The Gaussian (mean `mean`, SD `sd`) mass of the complement of `safe` (the impinging
/// coordinates). `sd` = 0: whether `mean` impinges.
fn impinging_mass(safe: &[(f64, f64)], mean: f64, sd: f64) -> f64 {
    if sd == 0.0 {
        return if safe.iter().any(|&(lo, hi)| mean > lo && mean < hi) { 0.0 } else { 1.0 };
    }
    let mut mass = 0.0;
    let mut prev = f64::NEG_INFINITY;
    for &(lo, hi) in safe {
        mass += gauss_mass((prev - mean) / sd, (lo - mean) / sd);
        prev = hi;
    }
    mass + gauss_mass((prev - mean) / sd, f64::INFINITY)
}

/// [`safe_set`] with each endpoint's derivative with respect to τ: (lo, dlo/dτ, hi, dhi/dτ); 0
/// where the window clips. An arc's half-width π/2 − asin(k), k = (τ − C)/R, has the derivative
/// −1/(R√(1 − k²)). The endpoints are [`safe_set`]'s, to the bit.
/// The result is left in `set`; `next` is scratch (both reused by the caller: no allocation per
/// line, which in wasm's allocator cost more than the arithmetic).
fn safe_set_slopes_into(axis: Axis, sinusoids: &[(f64, f64, f64)], tau: f64, set: &mut Vec<(f64, f64, f64, f64)>, next: &mut Vec<(f64, f64, f64, f64)>) {
    let window = axis.window();
    set.clear();
    set.push((window.0, 0.0, window.1, 0.0));
    for &(r, psi, c) in sinusoids {
        let (pieces, count) = arc_pieces(r, psi, tau - c, window);
        let k = (tau - c) / r;
        let dhalf = if r > 1e-300 && k > -1.0 && k < 1.0 { -1.0 / (r * libm::sqrt(1.0 - k * k)) } else { 0.0 };
        next.clear();
        let (mut i, mut j) = (0, 0);
        while i < set.len() && j < count {
            let (alo, adlo, ahi, adhi) = set[i];
            let (blo, bhi) = pieces[j];
            let bdlo = if blo == window.0 { 0.0 } else { -dhalf };
            let bdhi = if bhi == window.1 { 0.0 } else { dhalf };
            let (lo, dlo) = if blo > alo { (blo, bdlo) } else { (alo, adlo) };
            let (hi, dhi) = if bhi < ahi { (bhi, bdhi) } else { (ahi, adhi) };
            if lo < hi {
                next.push((lo, dlo, hi, dhi));
            }
            if ahi < bhi {
                i += 1;
            } else {
                j += 1;
            }
        }
        std::mem::swap(set, next);
        if set.is_empty() {
            break;
        }
    }
}

/// [`impinging_mass`] (the same bits) and its derivative with respect to τ.
fn impinging_mass_slope(safe: &[(f64, f64, f64, f64)], mean: f64, sd: f64) -> (f64, f64) {
    if sd == 0.0 {
        return (if safe.iter().any(|&(lo, _, hi, _)| mean > lo && mean < hi) { 0.0 } else { 1.0 }, 0.0);
    }
    let density = |x: f64| {
        let z = (x - mean) / sd;
        libm::exp(-0.5 * z * z) / (sd * libm::sqrt(TAU))
    };
    let mut mass = 0.0;
    let mut slope = 0.0;
    let mut prev = f64::NEG_INFINITY;
    for &(lo, dlo, hi, dhi) in safe {
        mass += gauss_mass((prev - mean) / sd, (lo - mean) / sd);
        slope += density(lo) * dlo - density(hi) * dhi;
        prev = hi;
    }
    (mass + gauss_mass((prev - mean) / sd, f64::INFINITY), slope)
}

fn sinusoid(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    (libm::sqrt(a * a + b * b), libm::atan2(b, a), c)
}

/// The integrator for one implant, motion, placement error and quadrature. The line runs along
/// the anteversion when it varies given the inclination, else along the stem, else along the
/// inclination; the other varying coordinates are integrated by quadrature (inclination:
/// trapezoid, stem: Gauss–Hermite). Lines are built on demand and kept (a `BTreeMap`, so the
/// order of work never depends on hashing).
struct Integrator {
    limit: f64,
    tau0: f64,
    axis: Axis,
    sd_inc: f64,
    sd_ant: f64,
    sd_stem: f64,
    bias_inc: f64,
    bias_ant: f64,
    /// ρ, or 0 when the inclination does not vary (then the anteversion SD is unconditional).
    rho: f64,
    /// The anteversion SD given the inclination: sd_ant · √(1 − ρ²).
    sd_ant_given_inc: f64,
    inc_step: f64,
    planned_stem: f64,
    /// Stem nodes (rad) and weights of the quadrature (the line axis is not the stem).
    stems: Vec<(f64, f64)>,
    basis: NeckBasis,
    lines: BTreeMap<(u64, u64), Line>,
}

impl Integrator {
    fn new(implant: &Implant, motion: &HipMotion, error: &PlacementError, quad: Quadrature) -> Self {
        let r = |d: f64| d.to_radians();
        let sd_inc = r(error.sd_inclination_deg);
        let sd_ant = r(error.sd_anteversion_deg);
        let sd_stem = r(error.sd_stem_deg);
        let rho = if sd_inc > 0.0 { error.correlation } else { 0.0 };
        let sd_ant_given_inc = sd_ant * libm::sqrt(1.0 - rho * rho);
        let axis = if sd_ant_given_inc > 0.0 {
            Axis::Anteversion
        } else if sd_stem > 0.0 {
            Axis::Stem
        } else if sd_inc > 0.0 {
            Axis::Inclination
        } else {
            Axis::Anteversion // every SD zero: a line of zero width (an indicator)
        };
        let planned_stem = implant.stem_anteversion_rad;
        let stems = if sd_stem > 0.0 && axis == Axis::Anteversion {
            let (x, w) = gauss_hermite(quad.stem_nodes);
            x.iter().zip(&w).map(|(&x, &w)| (planned_stem + sd_stem * SQRT_2 * x, w / libm::sqrt(PI))).collect()
        } else {
            vec![(planned_stem, 1.0)]
        };
        // Implant::impingement_free_angle_rad with libm's asin (std's is the platform's)
        let limit = FRAC_PI_2 + implant.alpha_rad() - libm::asin(implant.neck_diameter_mm / implant.head_diameter_mm);
        Integrator {
            limit,
            tau0: libm::cos(limit),
            axis,
            sd_inc,
            sd_ant,
            sd_stem,
            bias_inc: r(error.bias_inclination_deg),
            bias_ant: r(error.bias_anteversion_deg),
            rho,
            sd_ant_given_inc,
            inc_step: sd_inc * quad.inclination_step_sd,
            planned_stem,
            stems,
            basis: NeckBasis::new(implant, motion),
            lines: BTreeMap::new(),
        }
    }

    /// (inclination node, weight) of the achieved inclination for a planned one: the trapezoid
    /// rule on the lattice m·h, normalised (the line does not run along the inclination).
    fn inclination_nodes(&self, planned_inc: f64) -> Vec<(f64, f64)> {
        let mean = planned_inc + self.bias_inc;
        if self.sd_inc == 0.0 || self.axis == Axis::Inclination {
            return vec![(mean, 1.0)];
        }
        let h = self.inc_step;
        let lo = ((mean - INCLINATION_WINDOW_SD * self.sd_inc) / h).ceil() as i64;
        let hi = ((mean + INCLINATION_WINDOW_SD * self.sd_inc) / h).floor() as i64;
        let mut nodes: Vec<(f64, f64)> = (lo..=hi)
            .map(|m| {
                let inc = m as f64 * h;
                let z = (inc - mean) / self.sd_inc;
                (inc, libm::exp(-0.5 * z * z))
            })
            .collect();
        let total: f64 = nodes.iter().map(|n| n.1).sum();
        for n in &mut nodes {
            n.1 /= total;
        }
        nodes
    }

    /// The line through the two fixed coordinates (for an anteversion line: inclination and
    /// stem; stem line: inclination and anteversion; inclination line: anteversion and stem).
    fn line(&mut self, u: f64, v: f64) -> &Line {
        let key = (u.to_bits(), v.to_bits());
        if !self.lines.contains_key(&key) {
            let b = &self.basis;
            let (ss, cs) = (libm::sin(v), libm::cos(v)); // the stem, for the anteversion and inclination lines
            let neck = |t: usize| {
                [ss * b.p[t][0] + cs * b.q[t][0] + b.c[t][0], ss * b.p[t][1] + cs * b.q[t][1] + b.c[t][1], ss * b.p[t][2] + cs * b.q[t][2] + b.c[t][2]]
            };
            let (su, cu) = (libm::sin(u), libm::cos(u));
            let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
            let sinusoids: Vec<(f64, f64, f64)> = (0..b.p.len())
                .map(|t| match self.axis {
                    Axis::Anteversion => {
                        let e = neck(t);
                        sinusoid(e[0], -e[1] * cu + e[2] * su, 0.0)
                    }
                    Axis::Stem => {
                        let n = [ss, -cs * cu, cs * su]; // CupOrientation::axis at inclination u, anteversion v
                        sinusoid(dot(b.p[t], n), dot(b.q[t], n), dot(b.c[t], n))
                    }
                    Axis::Inclination => {
                        let e = neck(t);
                        sinusoid(e[2] * cu, -e[1] * cu, e[0] * su)
                    }
                })
                .collect();
            let safe = safe_set(self.axis, &sinusoids, self.tau0);
            self.lines.insert(key, Line { axis: self.axis, sinusoids, safe });
        }
        &self.lines[&key]
    }

    /// Σ over the quadrature nodes of weight × f(line, mean and SD along the line).
    fn integrate(&mut self, planned: &CupOrientation, mut f: impl FnMut(&Line, f64, f64) -> f64) -> f64 {
        let mut total = 0.0;
        self.integrate_with(planned, |w, line, mean, sd| total += w * f(line, mean, sd));
        total
    }

    /// Calls `f(weight, line, mean, sd)` for every quadrature node, in a fixed order.
    fn integrate_with(&mut self, planned: &CupOrientation, mut f: impl FnMut(f64, &Line, f64, f64)) {
        let mean_inc = planned.inclination_rad + self.bias_inc;
        let mean_ant = planned.anteversion_rad + self.bias_ant;
        match self.axis {
            Axis::Inclination => {
                let (sd, stem) = (self.sd_inc, self.planned_stem);
                f(1.0, self.line(mean_ant, stem), mean_inc, sd);
            }
            Axis::Stem => {
                let (sd, stem) = (self.sd_stem, self.planned_stem);
                for (inc, w) in self.inclination_nodes(planned.inclination_rad) {
                    f(w, self.line(inc, mean_ant), stem, sd);
                }
            }
            Axis::Anteversion => {
                let sd = self.sd_ant_given_inc;
                for (inc, w_inc) in self.inclination_nodes(planned.inclination_rad) {
                    let shift = if self.sd_inc > 0.0 { self.rho * self.sd_ant * (inc - mean_inc) / self.sd_inc } else { 0.0 };
                    for k in 0..self.stems.len() {
                        let (stem, w_stem) = self.stems[k];
                        f(w_inc * w_stem, self.line(inc, stem), mean_ant + shift, sd);
                    }
                }
            }
        }
    }

    /// P(min AID ≤ 0) on a grid of planned cups, `[j * incs.len() + i]`. Without correlation
    /// the anteversion mean does not depend on the inclination node, so each node's sum over
    /// the stems and target anteversions is computed once and shared by every target
    /// inclination whose window holds it (the same terms as [`Integrator::probability`],
    /// summed stem-first: equal to rounding).
    fn probability_grid(&mut self, incs: &[f64], ants: &[f64]) -> Vec<f64> {
        let ni = incs.len();
        let mut out = vec![0.0; ni * ants.len()];
        if self.rho != 0.0 || self.axis == Axis::Inclination {
            for (i, &inc) in incs.iter().enumerate() {
                for (j, &ant) in ants.iter().enumerate() {
                    out[j * ni + i] = self.probability(&CupOrientation { inclination_rad: inc, anteversion_rad: ant });
                }
            }
            return out;
        }
        let mut sums: BTreeMap<u64, Vec<f64>> = BTreeMap::new();
        for (i, &inc) in incs.iter().enumerate() {
            for (node, w_inc) in self.inclination_nodes(inc) {
                if !sums.contains_key(&node.to_bits()) {
                    let row: Vec<f64> = ants
                        .iter()
                        .map(|&ant| {
                            let mean_ant = ant + self.bias_ant;
                            match self.axis {
                                Axis::Stem => {
                                    let (sd, stem) = (self.sd_stem, self.planned_stem);
                                    impinging_mass(&self.line(node, mean_ant).safe, stem, sd)
                                }
                                _ => {
                                    let sd = self.sd_ant_given_inc;
                                    let mut total = 0.0;
                                    for k in 0..self.stems.len() {
                                        let (stem, w_stem) = self.stems[k];
                                        total += w_stem * impinging_mass(&self.line(node, stem).safe, mean_ant, sd);
                                    }
                                    total
                                }
                            }
                        })
                        .collect();
                    sums.insert(node.to_bits(), row);
                }
                let row = &sums[&node.to_bits()];
                for j in 0..ants.len() {
                    out[j * ni + i] += w_inc * row[j];
                }
            }
        }
        for p in &mut out {
            *p = p.clamp(0.0, 1.0);
        }
        out
    }

    /// P(min AID ≤ 0) for a planned cup.
    fn probability(&mut self, planned: &CupOrientation) -> f64 {
        self.integrate(planned, |line, mean, sd| impinging_mass(&line.safe, mean, sd)).clamp(0.0, 1.0)
    }

    /// P(min AID ≤ c) for a planned cup (c in rad).
    #[cfg(test)]
    fn cdf(&mut self, planned: &CupOrientation, c: f64) -> f64 {
        self.cdf_slope(planned, c).0
    }

    /// The threshold cos(limit − c) of P(min AID ≤ c), or the answer itself (0 or 1) when the
    /// angle leaves (0, π).
    fn threshold(&self, c: f64) -> Result<f64, f64> {
        let angle = self.limit - c;
        if angle <= 0.0 {
            Err(1.0)
        } else if angle >= PI {
            Err(0.0)
        } else {
            Ok(libm::cos(angle))
        }
    }

    /// P(min AID ≤ c) and its derivative with respect to c (the density of the min AID at c):
    /// each safe set's endpoints move with the threshold τ = cos(limit − c), dτ/dc = sin(limit − c).
    fn cdf_slope(&mut self, planned: &CupOrientation, c: f64) -> (f64, f64) {
        let tau = match self.threshold(c) {
            Ok(t) => t,
            Err(p) => return (p, 0.0),
        };
        let (mut p, mut dp) = (0.0, 0.0);
        let (mut set, mut next) = (Vec::with_capacity(8), Vec::with_capacity(8));
        self.integrate_with(planned, |w, line, mean, sd| {
            safe_set_slopes_into(line.axis, &line.sinusoids, tau, &mut set, &mut next);
            let (m, d) = impinging_mass_slope(&set, mean, sd);
            p += w * m;
            dp += w * d;
        });
        (p.clamp(0.0, 1.0), dp * libm::sin(self.limit - c))
    }

    /// The `q`-quantile (0 < q < 1) of the min AID (rad): c with CDF(c) = q, by Newton's method
    /// on the CDF with its exact derivative ([`Integrator::cdf_slope`]), kept inside a bracket
    /// (a bisection when a step would leave it or the density vanishes), to `tol` rad. The
    /// bracket starts as the whole range [limit − π, limit] (CDF 0 and 1 there, no evaluation)
    /// cut at the min AID F̄ of the mean placement, and the first step is the tangent at F̄ (or,
    /// without a usable one, F̄ − 20°).
    fn quantile(&mut self, planned: &CupOrientation, q: f64, tol: f64) -> f64 {
        let centre = self.mean_min_aid(planned);
        let (mut a, mut b) = (self.limit - PI, self.limit);
        let (p0, d0) = self.cdf_slope(planned, centre);
        if p0 - q >= 0.0 {
            b = centre;
        } else {
            a = centre;
        }
        let mut c = if d0 > 0.0 { centre - (p0 - q) / d0 } else { f64::NAN };
        if !(c > a && c < b) {
            c = centre - 20f64.to_radians();
        }
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        for _ in 0..200 {
            let (p, dp) = self.cdf_slope(planned, c);
            let f = p - q;
            if f >= 0.0 {
                b = c;
            } else {
                a = c;
            }
            if b - a <= tol {
                break;
            }
            let next = if dp > 0.0 { c - f / dp } else { f64::NAN };
            if !(next > a && next < b) {
                c = 0.5 * (a + b);
                continue;
            }
            if (next - c).abs() <= tol {
                return next;
            }
            c = next;
        }
        b
    }

    /// The min AID (rad) of the mean placement (biases applied, no error), from the sinusoids.
    fn mean_min_aid(&self, planned: &CupOrientation) -> f64 {
        let (inc, ant, stem) = (planned.inclination_rad + self.bias_inc, planned.anteversion_rad + self.bias_ant, self.planned_stem);
        let n = [libm::sin(ant), -libm::cos(ant) * libm::cos(inc), libm::cos(ant) * libm::sin(inc)];
        let (ss, cs) = (libm::sin(stem), libm::cos(stem));
        let b = &self.basis;
        let mut worst = f64::INFINITY;
        for t in 0..b.p.len() {
            let d: f64 = (0..3).map(|k| (ss * b.p[t][k] + cs * b.q[t][k] + b.c[t][k]) * n[k]).sum();
            worst = worst.min(d);
        }
        self.limit - libm::acos(worst.clamp(-1.0, 1.0))
    }
}

/// The risk of one planned cup under a placement error.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlacementRisk {
    /// P(min over the motion of θ_AID ≤ 0), 0–1.
    pub probability: f64,
    /// Stated error of `probability` (see the module doc); 0 when every SD is zero.
    pub probability_error: f64,
    /// The percentile of the min-AID distribution the margin is given at (%).
    pub percentile_pct: f64,
    /// The min AID (rad) that `percentile_pct` % of placements fall below.
    pub margin_rad: f64,
}

fn validate_all(implant: &Implant, motion: &HipMotion, error: &PlacementError, percentile_pct: f64) -> Result<(), InputError> {
    implant.validate()?;
    motion.validate()?;
    error.validate()?;
    validate_percentile(percentile_pct)
}

/// The planned cup plus the biases (unchanged bits when the biases are zero).
fn biased(cup: &CupOrientation, error: &PlacementError) -> CupOrientation {
    CupOrientation {
        inclination_rad: cup.inclination_rad + error.bias_inclination_deg.to_radians(),
        anteversion_rad: cup.anteversion_rad + error.bias_anteversion_deg.to_radians(),
    }
}

/// One implant, motion and placement error, with the quadrature's lines kept between calls: the
/// map, the robust search and the reported risks of one plan share them (a line depends only on
/// the inclination node and the stem, not on the planned cup). Every answer is the same, to the
/// bit, as a fresh engine's: the cache only saves work.
pub struct RiskEngine {
    implant: Implant,
    motion: HipMotion,
    error: PlacementError,
    fine: Integrator,
    coarse: Option<Integrator>,
    ranking: Option<Integrator>,
    /// The cups of earlier [`RiskEngine::probability_map`] calls with their probabilities, by
    /// orientation to 10⁻⁶° (a map computed for the page serves the robust search).
    known: BTreeMap<(i64, i64), (CupOrientation, f64)>,
    /// Risks already reported, by the cup's and the percentile's bits.
    risks: BTreeMap<(u64, u64, u64), PlacementRisk>,
}

/// A cup's orientation to 10⁻⁶° (the key of [`RiskEngine::known`]).
fn orientation_key(cup: &CupOrientation) -> (i64, i64) {
    ((cup.inclination_rad.to_degrees() * 1e6).round() as i64, (cup.anteversion_rad.to_degrees() * 1e6).round() as i64)
}

impl RiskEngine {
    /// Validates the implant, the motion and the error.
    pub fn new(implant: &Implant, motion: &HipMotion, error: &PlacementError) -> Result<RiskEngine, InputError> {
        validate_all(implant, motion, error, super::placement::DEFAULT_PERCENTILE_PCT)?;
        Ok(RiskEngine {
            implant: implant.clone(),
            motion: motion.clone(),
            error: error.clone(),
            fine: Integrator::new(implant, motion, error, FINE),
            coarse: None,
            ranking: None,
            known: BTreeMap::new(),
            risks: BTreeMap::new(),
        })
    }

    pub fn error(&self) -> &PlacementError {
        &self.error
    }

    /// P(min AID ≤ 0) of a planned cup (the full rule; with every SD zero, 0 or 1 exactly).
    pub fn probability(&mut self, cup: &CupOrientation) -> f64 {
        self.fine.probability(cup)
    }

    /// P(impingement) and the percentile margin of `cup` (see [`placement_risk`]).
    pub fn risk(&mut self, cup: &CupOrientation, percentile_pct: f64) -> Result<PlacementRisk, InputError> {
        validate_percentile(percentile_pct)?;
        cup.validate()?;
        if self.error.is_deterministic() {
            let t = aid_trajectory(&self.implant, &biased(cup, &self.error), &self.motion)?;
            return Ok(PlacementRisk {
                probability: if t.impinges { 1.0 } else { 0.0 },
                probability_error: 0.0,
                percentile_pct,
                margin_rad: t.minimum.aid_rad,
            });
        }
        let key = (cup.inclination_rad.to_bits(), cup.anteversion_rad.to_bits(), percentile_pct.to_bits());
        if let Some(r) = self.risks.get(&key) {
            return Ok(r.clone());
        }
        let probability = self.fine.probability(cup);
        let coarse = self.coarse.get_or_insert_with(|| Integrator::new(&self.implant, &self.motion, &self.error, COARSE));
        let probability_error = (probability - coarse.probability(cup)).abs() + PROBABILITY_ERROR_FLOOR;
        let margin_rad = self.fine.quantile(cup, percentile_pct / 100.0, QUANTILE_TOLERANCE_RAD);
        let risk = PlacementRisk { probability, probability_error, percentile_pct, margin_rad };
        self.risks.insert(key, risk.clone());
        Ok(risk)
    }

    /// P(impingement) on a grid of planned cups (rad), `[j * inclinations.len() + i]` (see
    /// [`probability_map`]).
    pub fn probability_map(&mut self, inclinations_rad: &[f64], anteversions_rad: &[f64]) -> Vec<f64> {
        let field = self.fine.probability_grid(inclinations_rad, anteversions_rad);
        let ni = inclinations_rad.len();
        for (j, &anteversion_rad) in anteversions_rad.iter().enumerate() {
            for (i, &inclination_rad) in inclinations_rad.iter().enumerate() {
                let cup = CupOrientation { inclination_rad, anteversion_rad };
                self.known.entry(orientation_key(&cup)).or_insert((cup, field[j * ni + i]));
            }
        }
        field
    }

    /// The margin the robust search ranks tied cups by (a cheaper rule; a ranking, not a report).
    fn ranking_margin(&mut self, cup: &CupOrientation, q: f64) -> f64 {
        let ranking = self.ranking.get_or_insert_with(|| Integrator::new(&self.implant, &self.motion, &self.error, RANKING));
        ranking.quantile(cup, q, SEARCH_QUANTILE_TOLERANCE_RAD)
    }

    /// The robust cup in the box of `settings`, never riskier than `nominal` (Eq. 11's cup of
    /// the same box, a candidate itself); see [`robust_cup`].
    pub fn robust_cup(&mut self, settings: &OptimiserSettings, nominal: &CupRecommendation, percentile_pct: f64) -> Result<RobustCup, InputError> {
        validate_percentile(percentile_pct)?;
        settings.validate()?;
        let s = settings;
        let (i_lo, i_hi, a_lo, a_hi) = (s.inclination_min_rad, s.inclination_max_rad, s.anteversion_min_rad, s.anteversion_max_rad);
        let edge = 1e-9;
        let at_bounds = |c: &CupOrientation| {
            (
                i_hi > i_lo && (c.inclination_rad - i_lo < edge || i_hi - c.inclination_rad < edge),
                a_hi > a_lo && (c.anteversion_rad - a_lo < edge || a_hi - c.anteversion_rad < edge),
            )
        };
        let e = &self.error;
        if e.is_deterministic() && e.bias_inclination_deg == 0.0 && e.bias_anteversion_deg == 0.0 {
            let (inclination_at_bound, anteversion_at_bound) = at_bounds(&nominal.cup);
            return Ok(RobustCup {
                cup: nominal.cup,
                risk: PlacementRisk {
                    probability: if nominal.trajectory.impinges { 1.0 } else { 0.0 },
                    probability_error: 0.0,
                    percentile_pct,
                    margin_rad: nominal.min_aid_rad,
                },
                tie_broken_by_margin: true,
                inclination_at_bound,
                anteversion_at_bound,
                evaluations: 1,
            });
        }
        let q = percentile_pct / 100.0;
        let step = ROBUST_GRID_STEP_DEG.to_radians();
        let incs = grid_values(i_lo, i_hi, step);
        let ants = grid_values(a_lo, a_hi, step);
        // the full rule on the grid (the map's rule: the robust cup is the minimum of the
        // drawn field; points the map already holds are taken from it), and the nominal cup as
        // one more candidate, last
        let keys: Vec<(i64, i64)> =
            ants.iter().flat_map(|&a| incs.iter().map(move |&i| orientation_key(&CupOrientation { inclination_rad: i, anteversion_rad: a }))).collect();
        let mut grid: Vec<Candidate> = Vec::with_capacity(keys.len() + 1);
        if keys.iter().all(|k| self.known.contains_key(k)) {
            for k in &keys {
                let (cup, probability) = self.known[k];
                grid.push(Candidate { cup, probability, margin: None });
            }
        } else {
            let field = self.probability_map(&incs, &ants);
            for (j, &ant) in ants.iter().enumerate() {
                for (i, &inc) in incs.iter().enumerate() {
                    let cup = CupOrientation { inclination_rad: inc, anteversion_rad: ant };
                    grid.push(Candidate { cup, probability: field[j * incs.len() + i], margin: None });
                }
            }
        }
        let nominal_p = self.fine.probability(&nominal.cup);
        let nominal_k = grid.len();
        grid.push(Candidate { cup: nominal.cup, probability: nominal_p, margin: None });
        let evaluations = grid.len();
        // tied: within the tolerance of the lowest, and no riskier than the nominal cup
        let p_min = grid.iter().map(|c| c.probability).fold(f64::INFINITY, f64::min);
        let ceiling = (p_min + ROBUST_TIE_PROBABILITY).min(nominal_p);
        let is_tied = |c: &Candidate| c.probability <= ceiling;
        let tied: Vec<usize> = (0..grid.len()).filter(|&k| is_tied(&grid[k])).collect();
        let better = |a: &Candidate, b: &Candidate| match (a.margin, b.margin) {
            (Some(x), Some(y)) if x != y => x > y,
            _ => a.probability < b.probability,
        };
        let mut best = tied[0];
        if tied.len() > 1 {
            // the percentile margins of the tied cups whose mean placement keeps the largest
            // min AID (a free proxy of the margin), and of the nominal cup if it ties
            let mut by_proxy: Vec<(f64, usize)> = tied.iter().map(|&k| (self.fine.mean_min_aid(&grid[k].cup), k)).collect();
            by_proxy.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
            let mut seeds: Vec<usize> = by_proxy.iter().take(MAX_TIE_CANDIDATES).map(|&(_, k)| k).collect();
            if is_tied(&grid[nominal_k]) && !seeds.contains(&nominal_k) {
                seeds.push(nominal_k);
            }
            for (n, &k) in seeds.iter().enumerate() {
                let m = self.ranking_margin(&grid[k].cup, q);
                grid[k].margin = Some(m);
                if n == 0 || better(&grid[k], &grid[best]) {
                    best = k;
                }
            }
        }
        // the report, on the full rule; the guarantee checked on it: never riskier than the
        // nominal cup, and on a tie with it, not a smaller reported margin
        let mut cup = grid[best].cup;
        let mut risk = self.risk(&cup, percentile_pct)?;
        if best != nominal_k {
            let nominal_risk = self.risk(&nominal.cup, percentile_pct)?;
            let tie = risk.probability >= nominal_risk.probability - ROBUST_TIE_PROBABILITY;
            if risk.probability > nominal_risk.probability || (tie && nominal_risk.margin_rad > risk.margin_rad) {
                cup = nominal.cup;
                risk = nominal_risk;
            }
        }
        let (inclination_at_bound, anteversion_at_bound) = at_bounds(&cup);
        Ok(RobustCup { cup, risk, tie_broken_by_margin: tied.len() > 1, inclination_at_bound, anteversion_at_bound, evaluations })
    }
}

/// P(impingement) and the percentile margin of `cup` (the planned orientation; the stem is the
/// implant's) under `error`. With every SD zero: the nominal answer of the (biased) cup exactly.
pub fn placement_risk(
    implant: &Implant,
    motion: &HipMotion,
    cup: &CupOrientation,
    error: &PlacementError,
    percentile_pct: f64,
) -> Result<PlacementRisk, InputError> {
    validate_all(implant, motion, error, percentile_pct)?;
    RiskEngine::new(implant, motion, error)?.risk(cup, percentile_pct)
}

/// P(impingement) on a grid of planned cups (rad), ordered like the AID map:
/// `[j * inclinations.len() + i]` for anteversion `j`, inclination `i`.
pub fn probability_map(
    implant: &Implant,
    motion: &HipMotion,
    error: &PlacementError,
    inclinations_rad: &[f64],
    anteversions_rad: &[f64],
) -> Result<Vec<f64>, InputError> {
    Ok(RiskEngine::new(implant, motion, error)?.probability_map(inclinations_rad, anteversions_rad))
}

/// The orientation minimising P(impingement) within the optimiser's box.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RobustCup {
    pub cup: CupOrientation,
    /// Its risk (probability, stated error, margin).
    pub risk: PlacementRisk,
    /// Whether several candidates tied on the probability (within [`ROBUST_TIE_PROBABILITY`] of
    /// the lowest, none riskier than the nominal cup), so the percentile margin chose among them.
    pub tie_broken_by_margin: bool,
    pub inclination_at_bound: bool,
    pub anteversion_at_bound: bool,
    /// Planned orientations whose probability was computed.
    pub evaluations: usize,
}

#[derive(Clone, Copy)]
struct Candidate {
    cup: CupOrientation,
    probability: f64,
    /// The ranking margin, once computed.
    margin: Option<f64>,
}

/// The robust cup: minimises P(impingement) under `error` over the box of `settings` (the
/// same box as Eq. 11's nominal optimum), ties broken by the margin at `percentile_pct`. The
/// candidates are a 1° grid over the box on the full rule (the map's) and Eq. (11)'s own cup;
/// cups within [`ROBUST_TIE_PROBABILITY`] of the lowest probability and no riskier than Eq.
/// (11)'s cup tie, and the larger margin (ranked on a cheaper rule, among the six tied cups whose
/// mean placement keeps the largest min AID, and Eq. (11)'s cup if tied) wins. The winner is reported on the
/// full rule and checked there against Eq. (11)'s cup, which it replaces if riskier: **the
/// robust cup never risks more than the nominal one** under the same error
/// (`robust_cup_never_risks_more_than_the_nominal_one`). Its resolution is the 1° grid, a
/// third of the smallest preset SD. With every SD zero and no bias it is the nominal optimum of
/// [`super::optimise_cup`] (every non-impinging cup ties, the margin is the min AID).
pub fn robust_cup(
    implant: &Implant,
    motion: &HipMotion,
    error: &PlacementError,
    settings: &OptimiserSettings,
    percentile_pct: f64,
) -> Result<RobustCup, InputError> {
    validate_all(implant, motion, error, percentile_pct)?;
    settings.validate()?;
    let nominal = super::optimise_cup(implant, motion, settings)?;
    RiskEngine::new(implant, motion, error)?.robust_cup(settings, &nominal, percentile_pct)
}

/// Numbers of the placement analysis on a fixed motion (an 80° seat, a 100° peak at 30 %, −10° at
/// standing; 51 samples, built with basic arithmetic only), for the check that they agree to the
/// bit natively and in wasm: `tests/placement_error.rs` compares them with the committed
/// `tests/data/placement_bits.txt`, and the page test `web-tests/placement.test.mjs` compares the
/// browser's (the `placement_probe` test export) with the same file. Each entry: a name and a value.
pub fn reproducibility_probe() -> Result<Vec<(String, f64)>, InputError> {
    let n = 51;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.03).collect();
    let hip: Vec<f64> = (0..n)
        .map(|k| {
            let s = k as f64 / (n - 1) as f64;
            let d = if s < 0.3 { 80.0 + 20.0 * (s / 0.3) } else { 100.0 - 110.0 * (s - 0.3) / 0.7 };
            d.to_radians()
        })
        .collect();
    let motion = HipMotion::from_hip_flexion(time, hip)?;
    let implant = Implant::default();
    let settings = OptimiserSettings::default();
    let nominal = super::optimise_cup(&implant, &motion, &settings)?;
    let mut out = vec![("nominal.inclination_rad".to_string(), nominal.cup.inclination_rad), ("nominal.anteversion_rad".to_string(), nominal.cup.anteversion_rad)];
    let correlated = PlacementError { bias_inclination_deg: -1.7, bias_anteversion_deg: 7.8, correlation: 0.3, ..super::Technique::Freehand.preset() };
    for (name, error) in [
        ("freehand", super::Technique::Freehand.preset()),
        ("navigation", super::Technique::Navigation.preset()),
        ("robotic", super::Technique::Robotic.preset()),
        ("biased-correlated", correlated),
    ] {
        let mut engine = RiskEngine::new(&implant, &motion, &error)?;
        for (inc, ant) in [(42.0f64, 23.0f64), (40.0, 10.0), (45.0, 35.0)] {
            let r = engine.risk(&CupOrientation::from_degrees(inc, ant), 5.0)?;
            out.push((format!("{name}.{inc}/{ant}.probability"), r.probability));
            out.push((format!("{name}.{inc}/{ant}.probability_error"), r.probability_error));
            out.push((format!("{name}.{inc}/{ant}.margin_rad"), r.margin_rad));
        }
        let incs: Vec<f64> = [30.0f64, 40.0, 50.0].iter().map(|d| d.to_radians()).collect();
        let ants: Vec<f64> = [0.0f64, 15.0, 30.0, 45.0].iter().map(|d| d.to_radians()).collect();
        for (k, p) in engine.probability_map(&incs, &ants).into_iter().enumerate() {
            out.push((format!("{name}.map[{k}]"), p));
        }
        let robust = engine.robust_cup(&settings, &nominal, 5.0)?;
        out.push((format!("{name}.robust.inclination_rad"), robust.cup.inclination_rad));
        out.push((format!("{name}.robust.anteversion_rad"), robust.cup.anteversion_rad));
        out.push((format!("{name}.robust.probability"), robust.risk.probability));
        out.push((format!("{name}.robust.margin_rad"), robust.risk.margin_rad));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_hermite_integrates_polynomials_and_the_gaussian() {
        for n in [7, 10] {
            let (x, w) = gauss_hermite(n);
            let m = |k: i32| x.iter().zip(&w).map(|(x, w)| w * x.powi(k)).sum::<f64>();
            let sp = PI.sqrt();
            assert!((m(0) - sp).abs() < 1e-13, "{n}: {}", m(0));
            assert!((m(2) - sp / 2.0).abs() < 1e-13);
            assert!((m(4) - 3.0 * sp / 4.0).abs() < 1e-12);
            assert!(m(1).abs() < 1e-13 && m(3).abs() < 1e-12);
        }
    }

    #[test]
    fn gaussian_mass_is_accurate_in_both_tails() {
        assert!((gauss_mass(f64::NEG_INFINITY, 0.0) - 0.5).abs() < 1e-16);
        assert!((gauss_mass(-1.0, 1.0) - 0.682_689_492_137_085_9).abs() < 1e-15);
        // tail masses without cancellation
        let t = gauss_mass(8.0, f64::INFINITY);
        assert!((t / 6.220_960_574_271_785e-16 - 1.0).abs() < 1e-12, "{t}");
        assert!((gauss_mass(f64::NEG_INFINITY, -8.0) - t).abs() < 1e-30);
    }

    /// The analytic safe set agrees with a fine sampling of every instant's e·n along the line.
    #[test]
    fn safe_set_matches_sampling() {
        let sinusoids = [(0.9, 0.3, 0.0), (0.8, -1.2, 0.1), (0.95, 2.0, -0.05), (0.7, 0.9, 0.0)];
        for (axis, tau) in [(Axis::Anteversion, 0.43), (Axis::Stem, 0.1), (Axis::Inclination, -0.2), (Axis::Anteversion, 0.6), (Axis::Inclination, 0.3)] {
            let set = safe_set(axis, &sinusoids, tau);
            let (w0, w1) = axis.window();
            for k in 0..=20_000 {
                let a = w0 + (w1 - w0) * k as f64 / 20_000.0;
                let safe = sinusoids.iter().all(|&(r, psi, c): &(f64, f64, f64)| r * (a + psi).sin() + c > tau);
                let inside = set.iter().any(|&(lo, hi)| a > lo && a < hi);
                let near = set.iter().any(|&(lo, hi)| (a - lo).abs() < 1e-9 || (a - hi).abs() < 1e-9);
                assert!(safe == inside || near, "tau {tau} a {a}: sampled {safe}, set {set:?}");
            }
        }
    }

    /// Each axis' sinusoid R sin(x + ψ) + C is e_t·n computed from Implant and CupOrientation.
    #[test]
    fn line_sinusoids_match_the_geometry() {
        let implant = Implant::default();
        let motion = HipMotion::from_hip_flexion(vec![0.0, 1.0, 2.0], vec![-0.2, 0.7, 1.7]).unwrap();
        let (inc, ant, stem) = (0.71, 0.33, 0.21);
        for axis in [Axis::Anteversion, Axis::Stem, Axis::Inclination] {
            let error = match axis {
                Axis::Anteversion => PlacementError { sd_anteversion_deg: 5.0, ..PlacementError::zero(0.0) },
                Axis::Stem => PlacementError::zero(5.0),
                Axis::Inclination => PlacementError { sd_inclination_deg: 5.0, ..PlacementError::zero(0.0) },
            };
            let mut g = Integrator::new(&implant, &motion, &error, FINE);
            assert_eq!(g.axis, axis);
            let (u, v) = match axis {
                Axis::Anteversion => (inc, stem),
                Axis::Stem => (inc, ant),
                Axis::Inclination => (ant, stem),
            };
            let line = g.line(u, v);
            for x in [-0.4, 0.1, 0.5] {
                let (i, a, s) = match axis {
                    Axis::Anteversion => (inc, x, stem),
                    Axis::Stem => (inc, ant, x),
                    Axis::Inclination => (x, ant, stem),
                };
                let n = CupOrientation { inclination_rad: i, anteversion_rad: a }.axis();
                let imp = Implant { stem_anteversion_rad: s, ..implant.clone() };
                for (t, &q) in motion.hip_flexion_rad.iter().enumerate() {
                    let (r, psi, c) = line.sinusoids[t];
                    let direct = imp.neck_axis(q).dot(&n);
                    assert!((r * (x + psi).sin() + c - direct).abs() < 1e-14, "{axis:?} t {t} x {x}");
                }
            }
        }
    }

    #[test]
    fn the_grid_path_equals_the_pointwise_probability() {
        let implant = Implant::default();
        let n = 31;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.05).collect();
        let hip: Vec<f64> = (0..n).map(|k| (-10.0 + 110.0 * (k as f64 / (n - 1) as f64)).to_radians()).collect();
        let motion = HipMotion::from_hip_flexion(time, hip).unwrap();
        let incs: Vec<f64> = [30.0f64, 41.5, 50.0].iter().map(|d| d.to_radians()).collect();
        let ants: Vec<f64> = [5.0f64, 17.0, 33.0].iter().map(|d| d.to_radians()).collect();
        for error in [PlacementError::default(), PlacementError { sd_anteversion_deg: 0.0, ..PlacementError::default() }] {
            let mut g = Integrator::new(&implant, &motion, &error, FINE);
            let grid = g.probability_grid(&incs, &ants);
            for (i, &inc) in incs.iter().enumerate() {
                for (j, &ant) in ants.iter().enumerate() {
                    let p = g.probability(&CupOrientation { inclination_rad: inc, anteversion_rad: ant });
                    assert!((grid[j * 3 + i] - p).abs() < 1e-14, "{i} {j}: {} vs {p}", grid[j * 3 + i]);
                }
            }
            assert!(grid.iter().any(|&p| p > 1e-3 && p < 0.999), "{grid:?}");
        }
    }

    #[test]
    fn neck_basis_reproduces_the_implant_neck_axis() {
        let implant = Implant { stem_anteversion_rad: 0.37, ..Implant::default() };
        let motion = HipMotion::from_hip_flexion(vec![0.0, 1.0, 2.0], vec![-0.1, 0.8, 1.6]).unwrap();
        let b = NeckBasis::new(&implant, &motion);
        for (t, &q) in motion.hip_flexion_rad.iter().enumerate() {
            let e = implant.neck_axis(q);
            let s = implant.stem_anteversion_rad;
            for k in 0..3 {
                let v = s.sin() * b.p[t][k] + s.cos() * b.q[t][k] + b.c[t][k];
                assert!((v - e[k]).abs() < 1e-14, "{t} {k}: {v} vs {}", e[k]);
            }
        }
    }

    /// A motion from −12° to 108° and errors along each line axis (anteversion, with correlation
    /// and bias; stem; inclination).
    fn cdf_cases() -> (Implant, HipMotion, [PlacementError; 4]) {
        let n = 61;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.05).collect();
        let hip: Vec<f64> = (0..n).map(|k| (-12.0 + 120.0 * (k as f64 / (n - 1) as f64)).to_radians()).collect();
        let errors = [
            PlacementError::default(),
            PlacementError { correlation: 0.5, bias_anteversion_deg: 4.0, ..PlacementError::default() },
            PlacementError { sd_anteversion_deg: 0.0, ..PlacementError::default() },
            PlacementError { sd_anteversion_deg: 0.0, sd_stem_deg: 0.0, ..PlacementError::default() },
        ];
        (Implant::default(), HipMotion::from_hip_flexion(time, hip).unwrap(), errors)
    }

    /// The CDF's derivative ([`Integrator::cdf_slope`]) against central differences, and its
    /// value equal to [`impinging_mass`]'s sum to the bit.
    #[test]
    fn the_cdf_slope_matches_finite_differences() {
        let (implant, motion, errors) = cdf_cases();
        for error in errors {
            let mut g = Integrator::new(&implant, &motion, &error, FINE);
            for (inc, ant) in [(42.0f64, 23.0f64), (38.0, 8.0), (47.0, 40.0)] {
                let cup = CupOrientation::from_degrees(inc, ant);
                let centre = g.mean_min_aid(&cup);
                for k in 1..12 {
                    let c = centre - 20f64.to_radians() * k as f64 / 12.0;
                    let (p, dp) = g.cdf_slope(&cup, c);
                    let tau = libm::cos(g.limit - c);
                    let direct = g.integrate(&cup, |line, mean, sd| impinging_mass(&safe_set(line.axis, &line.sinusoids, tau), mean, sd)).clamp(0.0, 1.0);
                    assert_eq!(p.to_bits(), direct.to_bits(), "{error:?} {inc}/{ant} c {c}");
                    let h = 1e-6;
                    let fd = (g.cdf(&cup, c + h) - g.cdf(&cup, c - h)) / (2.0 * h);
                    assert!((dp - fd).abs() <= 1e-4 * fd.abs().max(1.0), "{error:?} {inc}/{ant} c {c}: {dp} vs {fd}");
                }
            }
        }
    }
}
