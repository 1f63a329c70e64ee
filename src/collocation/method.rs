//! Collocation methods: each supplies only its grid, quadrature weights and defect stencils to
//! the shared transcription core (Kelly 2017, "An Introduction to Trajectory Optimization",
//! SIAM Review 59(4), §3 trapezoidal and §4 Hermite–Simpson, separated form).

// Index loops mirror the equations (i: state, k: variable, p: point).
#![allow(clippy::needless_range_loop)]

/// The transcription method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Trapezoidal collocation: states and controls at the segment ends; error O(h²).
    Trapezoidal,
    /// Hermite–Simpson collocation, separated form: states and controls also at the segment
    /// midpoints; error O(h⁴).
    HermiteSimpson,
}

/// One defect row family (applied to every state): `Σ a·x_p + T·Σ b·f_p = 0`, where `T` is the
/// duration and `f_p` the dynamics at point `p`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Stencil {
    pub a: Vec<(usize, f64)>,
    pub b: Vec<(usize, f64)>,
}

impl Method {
    /// Number of collocation points (nodes and, for Hermite–Simpson, midpoints).
    pub fn n_points(self, segments: usize) -> usize {
        match self {
            Method::Trapezoidal => segments + 1,
            Method::HermiteSimpson => 2 * segments + 1,
        }
    }

    /// Normalised times τ_p ∈ [0, 1] of the points (uniform segments).
    pub(crate) fn points(self, segments: usize) -> Vec<f64> {
        let n = self.n_points(segments);
        (0..n).map(|p| p as f64 / (n - 1) as f64).collect()
    }

    /// Quadrature weights (sum 1) such that ∫ L dt ≈ T Σ w_p L_p.
    pub(crate) fn weights(self, segments: usize) -> Vec<f64> {
        let k = segments as f64;
        let n = self.n_points(segments);
        let mut w = vec![0.0; n];
        match self {
            Method::Trapezoidal => {
                for s in 0..segments {
                    w[s] += 0.5 / k;
                    w[s + 1] += 0.5 / k;
                }
            }
            Method::HermiteSimpson => {
                for s in 0..segments {
                    w[2 * s] += 1.0 / (6.0 * k);
                    w[2 * s + 1] += 4.0 / (6.0 * k);
                    w[2 * s + 2] += 1.0 / (6.0 * k);
                }
            }
        }
        w
    }

    /// Quadrature weights (sum 1) for an integrand that jumps at the normalised times `jumps`
    /// (each in (0, 1); a point at a jump belongs to the side after it, as the problem's own
    /// `t < t_jump` tests do). Every segment without a jump keeps [`Method::weights`]; the segment
    /// holding a jump at the fraction θ ∈ (0, 1] of its length integrates each side with the points
    /// on that side only: one point takes its side's whole length; two points (0 and ½ before,
    /// or ½ and 1 after) take the weights that integrate a linear function on that side exactly.
    /// The trapezoid then weights the segment θ and 1 − θ (the rectangle rule before a jump at its
    /// right node), Hermite–Simpson θ − θ², θ², 1 − θ (θ > ½) or θ, (1 − θ)², θ − θ² (θ ≤ ½; the
    /// midpoint rule for a jump at the right node). Without this the rule averages the values of
    /// both sides over a segment (an O(h) error in the cost, which is what held the sit-to-stand,
    /// whose seat force drops to 0 at seat-off, to first order; docs/sit-to-stand.md).
    /// A second jump in a segment that already holds one keeps the first's weights.
    pub(crate) fn weights_with_jumps(self, segments: usize, jumps: &[f64]) -> Vec<f64> {
        const EPS: f64 = 1e-9;
        let mut w = self.weights(segments);
        let k = segments as f64;
        let mut done = vec![false; segments];
        for &tj in jumps {
            if !(tj > EPS && tj < 1.0 - EPS) {
                continue;
            }
            // the segment [s/k, (s+1)/k] with s/k < tj − EPS ≤ (s+1)/k
            let s = (((tj - EPS) * k).ceil() as usize).saturating_sub(1).min(segments - 1);
            if done[s] {
                continue;
            }
            done[s] = true;
            let theta = ((tj - s as f64 / k) * k).clamp(0.0, 1.0);
            let theta = if theta > 1.0 - EPS * k { 1.0 } else { theta };
            match self {
                Method::Trapezoidal => {
                    w[s] += (theta - 0.5) / k;
                    w[s + 1] += (0.5 - theta) / k;
                }
                Method::HermiteSimpson => {
                    let (l, m, r) = (2 * s, 2 * s + 1, 2 * s + 2);
                    let (wl, wm, wr) = if theta > 0.5 + EPS * k {
                        (theta - theta * theta, theta * theta, 1.0 - theta)
                    } else {
                        (theta, (1.0 - theta) * (1.0 - theta), theta - theta * theta)
                    };
                    w[l] += (wl - 1.0 / 6.0) / k;
                    w[m] += (wm - 4.0 / 6.0) / k;
                    w[r] += (wr - 1.0 / 6.0) / k;
                }
            }
        }
        w
    }

    /// Normalised times of the points of a grid with segment lengths `h` (normalised, sum 1):
    /// nodes at the cumulative sums, and for Hermite–Simpson the midpoints between them.
    pub(crate) fn mesh_points(self, h: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0];
        let mut t = 0.0;
        for (s, &hs) in h.iter().enumerate() {
            let end = if s + 1 == h.len() { 1.0 } else { t + hs };
            if self == Method::HermiteSimpson {
                out.push(t + 0.5 * (end - t));
            }
            out.push(end);
            t = end;
        }
        out
    }

    /// [`Method::weights`] on the grid of segment lengths `h` (normalised, sum 1).
    pub(crate) fn mesh_weights(self, h: &[f64]) -> Vec<f64> {
        let mut w = vec![0.0; self.n_points(h.len())];
        for (s, &hs) in h.iter().enumerate() {
            match self {
                Method::Trapezoidal => {
                    w[s] += 0.5 * hs;
                    w[s + 1] += 0.5 * hs;
                }
                Method::HermiteSimpson => {
                    w[2 * s] += hs / 6.0;
                    w[2 * s + 1] += 4.0 * hs / 6.0;
                    w[2 * s + 2] += hs / 6.0;
                }
            }
        }
        w
    }

    /// [`Method::stencils`] on the grid of segment lengths `h` (normalised, sum 1).
    pub(crate) fn mesh_stencils(self, h: &[f64]) -> Vec<Stencil> {
        let mut out = Vec::new();
        for (s, &hs) in h.iter().enumerate() {
            match self {
                Method::Trapezoidal => out.push(Stencil { a: vec![(s + 1, 1.0), (s, -1.0)], b: vec![(s, -0.5 * hs), (s + 1, -0.5 * hs)] }),
                Method::HermiteSimpson => {
                    let (l, m, r) = (2 * s, 2 * s + 1, 2 * s + 2);
                    out.push(Stencil { a: vec![(m, 1.0), (l, -0.5), (r, -0.5)], b: vec![(l, -hs / 8.0), (r, hs / 8.0)] });
                    out.push(Stencil { a: vec![(r, 1.0), (l, -1.0)], b: vec![(l, -hs / 6.0), (m, -4.0 * hs / 6.0), (r, -hs / 6.0)] });
                }
            }
        }
        out
    }

    /// Defect stencils (Kelly 2017 Eq. 3.4 for the trapezoid; Eq. 4.3 and 4.4 for
    /// Hermite–Simpson: the Simpson quadrature defect and the Hermite midpoint interpolation).
    pub(crate) fn stencils(self, segments: usize) -> Vec<Stencil> {
        let k = segments as f64;
        let mut out = Vec::new();
        match self {
            Method::Trapezoidal => {
                for s in 0..segments {
                    out.push(Stencil {
                        a: vec![(s + 1, 1.0), (s, -1.0)],
                        b: vec![(s, -0.5 / k), (s + 1, -0.5 / k)],
                    });
                }
            }
            Method::HermiteSimpson => {
                for s in 0..segments {
                    let (l, m, r) = (2 * s, 2 * s + 1, 2 * s + 2);
                    // x_m − (x_l + x_r)/2 − h/8 (f_l − f_r) = 0
                    out.push(Stencil {
                        a: vec![(m, 1.0), (l, -0.5), (r, -0.5)],
                        b: vec![(l, -1.0 / (8.0 * k)), (r, 1.0 / (8.0 * k))],
                    });
                    // x_r − x_l − h/6 (f_l + 4 f_m + f_r) = 0
                    out.push(Stencil {
                        a: vec![(r, 1.0), (l, -1.0)],
                        b: vec![(l, -1.0 / (6.0 * k)), (m, -4.0 / (6.0 * k)), (r, -1.0 / (6.0 * k))],
                    });
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrature_weights_integrate_polynomials_exactly() {
        // Trapezoid is exact for linear, Simpson for cubic integrands.
        for (method, degree) in [(Method::Trapezoidal, 1), (Method::HermiteSimpson, 3)] {
            let tau = method.points(4);
            let w = method.weights(4);
            for d in 0..=degree {
                let q: f64 = tau.iter().zip(&w).map(|(t, w)| w * t.powi(d)).sum();
                assert!((q - 1.0 / (d as f64 + 1.0)).abs() < 1e-14, "{method:?} degree {d}: {q}");
            }
        }
    }

    /// A function linear on each side of a jump: ∫₀¹ with the jump at `tj`.
    fn jump_integral(tj: f64, left: (f64, f64), right: (f64, f64)) -> f64 {
        let lin = |(a, b): (f64, f64), t0: f64, t1: f64| a * (t1 - t0) + 0.5 * b * (t1 * t1 - t0 * t0);
        lin(left, 0.0, tj) + lin(right, tj, 1.0)
    }

    #[test]
    fn weights_with_jumps_integrate_each_side_without_mixing_them() {
        // Piecewise constants are integrated exactly by both methods wherever the jump lies,
        // and, by Hermite–Simpson, piecewise linears when the jump is on a node. The plain
        // rules are not exact for a jump on a node.
        let segments = 5;
        for method in [Method::Trapezoidal, Method::HermiteSimpson] {
            let tau = method.points(segments);
            for tj in [0.4, 0.43, 0.5, 0.55, 0.6, 0.71, 0.3 + 1e-12] {
                let w = method.weights_with_jumps(segments, &[tj]);
                assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
                assert!(w.iter().all(|&x| x >= 0.0), "{method:?} {tj}: {w:?}");
                let eval = |left: (f64, f64), right: (f64, f64)| -> f64 {
                    let f = |t: f64| if t < tj - 1e-9 { left.0 + left.1 * t } else { right.0 + right.1 * t };
                    tau.iter().zip(&w).map(|(&t, &w)| w * f(t)).sum()
                };
                let (l, r) = ((2.0, 0.0), (-1.0, 0.0));
                let exact = jump_integral(tj, l, r);
                assert!((eval(l, r) - exact).abs() < 1e-13, "{method:?} jump at {tj}: {} vs {exact}", eval(l, r));
                let s = (tj * segments as f64 + 1e-9).fract();
                let on_node = s < 1e-6;
                if on_node {
                    let plain: f64 = tau.iter().zip(&method.weights(segments)).map(|(&t, &w)| w * if t < tj - 1e-9 { 2.0 } else { -1.0 }).sum();
                    assert!((plain - exact).abs() > 0.1 / segments as f64, "{method:?} {tj}: the plain rule is exact too");
                }
                // a jump on a node (0.4, 0.6 on 5 segments): Hermite–Simpson's segment before it
                // keeps two points (the midpoint rule), so linear pieces are exact
                if method == Method::HermiteSimpson && on_node {
                    let (l, r) = ((2.0, 3.0), (-1.0, 0.5));
                    assert!((eval(l, r) - jump_integral(tj, l, r)).abs() < 1e-13, "{method:?} {tj}");
                }
            }
            // no jump inside: the plain weights
            assert_eq!(method.weights_with_jumps(segments, &[0.0, 1.0]), method.weights(segments));
        }
    }

    #[test]
    fn mesh_rules_are_exact_on_uneven_grids_and_match_the_uniform_ones() {
        let h = [0.1, 0.35, 1e-7, 0.25, 0.3 - 1e-7];
        for (method, degree) in [(Method::Trapezoidal, 1), (Method::HermiteSimpson, 3)] {
            let tau = method.mesh_points(&h);
            let w = method.mesh_weights(&h);
            assert_eq!(tau.len(), method.n_points(h.len()));
            for d in 0..=degree {
                let q: f64 = tau.iter().zip(&w).map(|(t, w)| w * t.powi(d)).sum();
                assert!((q - 1.0 / (d as f64 + 1.0)).abs() < 1e-14, "{method:?} degree {d}: {q}");
            }
            let (x, f): (fn(f64) -> f64, fn(f64) -> f64) = match method {
                Method::Trapezoidal => (|t| t * t, |t| 2.0 * t),
                Method::HermiteSimpson => (|t| t * t * t, |t| 3.0 * t * t),
            };
            for st in method.mesh_stencils(&h) {
                let d: f64 = st.a.iter().map(|&(p, a)| a * x(tau[p])).sum::<f64>() + st.b.iter().map(|&(p, b)| b * f(tau[p])).sum::<f64>();
                assert!(d.abs() < 1e-14, "{method:?}: defect {d}");
            }
            let k = 4;
            let uniform = vec![1.0 / k as f64; k];
            let close = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15);
            assert!(close(&method.mesh_points(&uniform), &method.points(k)));
            assert!(close(&method.mesh_weights(&uniform), &method.weights(k)));
        }
    }

    #[test]
    fn stencils_vanish_on_exact_polynomial_trajectories() {
        // x(t) = t³ has x' = 3t²: the Simpson and Hermite rows are exact for cubics,
        // the trapezoid rows for x = t² (x' = 2t) only.
        let check = |method: Method, x: fn(f64) -> f64, f: fn(f64) -> f64| {
            let tau = method.points(3);
            for st in method.stencils(3) {
                let d: f64 = st.a.iter().map(|&(p, a)| a * x(tau[p])).sum::<f64>()
                    + st.b.iter().map(|&(p, b)| b * f(tau[p])).sum::<f64>();
                assert!(d.abs() < 1e-14, "{method:?}: defect {d}");
            }
        };
        check(Method::HermiteSimpson, |t| t * t * t, |t| 3.0 * t * t);
        check(Method::Trapezoidal, |t| t * t, |t| 2.0 * t);
    }
}
