//! Spinal ligaments, Eq. (1)–(3) with the a, b, c, d of Table 2.
//!
//! Reading of Table 2 (see `docs/spine.md`): ε is the ligament **elongation in millimetres**
//! from its length in the reference (geometric zero) configuration of the joint, b and d are in
//! mm (the table's "m" read as mm), a and c in N. Then a/d is the ligament's stiffness in N/mm at
//! large stretch (ALL 31, ISL 18 N/mm), the scale of published lumbar ligament stiffnesses
//! (Pintar et al. 1992: ALL 33, ISL 11.5 N/mm). The law is used exactly as printed:
//! F_k(0) > 0 is an in-situ pretension (ALL, PLL, FL), F_k < 0 means the ligament is slack
//! (tension only: the force is then zero). No offset is applied. (The optimal-control problem
//! rounds the slack clamp over ±0.01 N: [`ligament_force_smoothed`].)

use crate::scalar::Scalar;

/// The six ligament groups of Table 1 (paper §2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Ligament {
    /// Anterior longitudinal ligament (anterior vertebral bodies).
    All,
    /// Posterior longitudinal ligament (posterior vertebral bodies).
    Pll,
    /// Ligamentum flavum (between the laminae).
    Fl,
    /// Capsular ligament of the facet joints.
    Cl,
    /// Interspinous ligament (between adjacent spinous processes).
    Isl,
    /// Supraspinous ligament (tips of the spinous processes).
    Ssl,
}

impl Ligament {
    pub const ALL: [Ligament; 6] = [Ligament::All, Ligament::Pll, Ligament::Fl, Ligament::Cl, Ligament::Isl, Ligament::Ssl];

    /// The paper's abbreviation: "ALL", "PLL", "FL", "CL", "ISL", "SSL".
    pub fn name(self) -> &'static str {
        match self {
            Ligament::All => "ALL",
            Ligament::Pll => "PLL",
            Ligament::Fl => "FL",
            Ligament::Cl => "CL",
            Ligament::Isl => "ISL",
            Ligament::Ssl => "SSL",
        }
    }

    /// The Table 2 parameters of this ligament (stiffness factor 1).
    pub fn params(self) -> LigamentParams {
        match self {
            Ligament::All => ALL,
            Ligament::Pll => PLL,
            Ligament::Fl => FL,
            Ligament::Cl => CL,
            Ligament::Isl => ISL,
            Ligament::Ssl => SSL,
        }
    }
}

/// Coefficients of Eq. (2), F_k = a·ln(exp((ε + b)/d) + 1) + c.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LigamentParams {
    /// a, N (scaled by the stiffness factor).
    pub a_n: f64,
    /// b, mm.
    pub b_mm: f64,
    /// c, N (scaled by the stiffness factor).
    pub c_n: f64,
    /// d, mm.
    pub d_mm: f64,
}

impl LigamentParams {
    /// The parameters of a spine of stiffness `factor`: a and c multiplied (Table 6 = factor 1.5),
    /// b and d unchanged.
    pub fn scaled(self, factor: f64) -> LigamentParams {
        LigamentParams { a_n: self.a_n * factor, c_n: self.c_n * factor, ..self }
    }

    /// Whether F_k can fall to zero, i.e. the ligament can go slack: c < 0 (ALL, PLL, CL; F_k
    /// tends to c as the ligament shortens). With c ≥ 0 (FL, ISL, SSL) F_k > 0 at every
    /// elongation. A stiffness factor (> 0) does not change the answer.
    pub fn can_go_slack(&self) -> bool {
        self.c_n < 0.0
    }
}

// Table 2 (MohammadiNasrabadi & McPhee), ligament rows; units as read in the module doc.
/// Table 2, ALL.
pub const ALL: LigamentParams = LigamentParams { a_n: 174.500, b_mm: -9.060, c_n: -24.530, d_mm: 5.625 };
/// Table 2, PLL.
pub const PLL: LigamentParams = LigamentParams { a_n: 52.121, b_mm: -42.971, c_n: -2.500, d_mm: 15.002 };
/// Table 2, FL. Its d is negative: the printed law falls with stretch (from 76.7 N towards c).
pub const FL: LigamentParams = LigamentParams { a_n: 45.351, b_mm: 4.310, c_n: 53.833, d_mm: -10.251 };
/// Table 2, CL.
pub const CL: LigamentParams = LigamentParams { a_n: 94.334, b_mm: 19.271, c_n: -81.254, d_mm: 71.521 };
/// Table 2, ISL.
pub const ISL: LigamentParams = LigamentParams { a_n: 0.442, b_mm: -3.612, c_n: 0.000, d_mm: 0.024 };
/// Table 2, SSL.
pub const SSL: LigamentParams = LigamentParams { a_n: 1.213, b_mm: -21.971, c_n: 0.000, d_mm: 1.372 };
/// Table 2, SSL_neg. Not used by the model: a < 0 would make the element push, and with
/// b = −35 mm it would act only beyond 35 mm of elongation, outside any lumbar motion (docs/spine.md).
pub const SSL_NEG: LigamentParams = LigamentParams { a_n: -51.432, b_mm: -35.000, c_n: -0.028, d_mm: 4.718 };

/// Eq. (3) damping coefficient f, s/m (the elongation rate is converted to m/s).
pub const LIGAMENT_DAMPING_S_PER_M: f64 = 10.0;

/// Elastic force F_k of Eq. (2), N, at elongation `elongation_mm`, as printed (may be negative:
/// that is a slack ligament, see [`ligament_force`]).
#[inline]
pub fn elastic_force<S: Scalar>(p: &LigamentParams, elongation_mm: S) -> S {
    // Eq. (2); softplus(x) = ln(e^x + 1) without overflow.
    ((elongation_mm + p.b_mm) / p.d_mm).softplus() * p.a_n + p.c_n
}

/// Tension-only ligament force F = F_k + F_d (Eq. 1–3), N, ≥ 0.
///
/// `elongation_mm` is ε (mm), `elongation_rate_mm_s` is dε/dt (mm/s). F_d = f·F_k·dε/dt with
/// f = 10 s/m and dε/dt in m/s. The ligament carries no force when F_k ≤ 0 (slack), and the
/// total is clamped at zero (a ligament cannot push, even when shortening fast).
#[inline]
pub fn ligament_force<S: Scalar>(p: &LigamentParams, elongation_mm: S, elongation_rate_mm_s: S) -> S {
    let fk = elastic_force(p, elongation_mm);
    if fk.re() <= 0.0 {
        return S::zero();
    }
    damped(fk, elongation_rate_mm_s)
}

/// Eq. (1) and (3) on a tension `fk` ≥ 0: F = F_k + f·F_k·dε/dt, clamped at zero.
#[inline]
fn damped<S: Scalar>(fk: S, elongation_rate_mm_s: S) -> S {
    let f = fk + fk * (elongation_rate_mm_s * (LIGAMENT_DAMPING_S_PER_M / 1000.0));
    if f.re() <= 0.0 {
        S::zero()
    } else {
        f
    }
}

/// max(0, x) made C²: exact outside (−`w`, `w`), and inside it the quartic w·g(x/w) with
/// g(s) = (s + 1)³(3 − s)/16, whose value, slope and curvature meet those of max(0, x) at ±w.
/// Above max(0, x) by at most 3w/16 (at x = 0); non-decreasing.
#[inline]
pub fn smooth_ramp<S: Scalar>(x: S, w: f64) -> S {
    let r = x.re();
    if r <= -w {
        S::zero()
    } else if r >= w {
        x
    } else {
        let s = x / w;
        let a = s + 1.0;
        a * a * a * (-s + 3.0) * (w / 16.0)
    }
}

/// [`ligament_force`] as the optimal-control problem uses it. For a ligament that can go slack
/// (c < 0: ALL, PLL, CL) the slack clamp max(0, F_k) is a [`smooth_ramp`] of half-width
/// `width_n` (N): the force is then C² in the elongation where it is not shortening faster than
/// 100 mm/s (the damped clamp F ≤ 0, left as it is), equal to [`ligament_force`] wherever
/// |F_k| ≥ `width_n` (so exactly 0 for one slack by that much), and at most 3·`width_n`/16·(1 + f·dε/dt)
/// above it elsewhere. The others (c ≥ 0: FL, ISL, SSL) have F_k > 0 at every elongation, so no
/// slack kink: [`ligament_force`] unchanged.
#[inline]
pub fn ligament_force_smoothed<S: Scalar>(p: &LigamentParams, elongation_mm: S, elongation_rate_mm_s: S, width_n: f64) -> S {
    if !p.can_go_slack() {
        return ligament_force(p, elongation_mm, elongation_rate_mm_s);
    }
    // the damped clamp as in `ligament_force` (F ≤ 0 only when shortening faster than 100 mm/s)
    damped(smooth_ramp(elastic_force(p, elongation_mm), width_n), elongation_rate_mm_s)
}
