//! The lumbar functional spine unit: ligament law (Eq. 1–3), disc law (Eq. 4–6), geometry,
//! joint passive torque and its derivative, the FSU pure-moment solve, Table 7, and the CLI.

use hipspine::scalar::{Dual, Scalar};
use hipspine::spine::disc::{self, disc_elastic, disc_torque};
use hipspine::spine::fsu::{self, Direction, FsuError};
use hipspine::spine::geometry::{level_geometry, rotate_upper};
use hipspine::spine::ligament::{self, elastic_force, ligament_force, Ligament, LigamentParams};
use hipspine::spine::*;
use std::process::Command;

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} (±{tol})");
}

// ---------------------------------------------------------------- ligament law, Eq. (1)–(3)

#[test]
fn ligament_elastic_force_matches_hand_values() {
    // ALL, ε = 2 mm: (2 − 9.06)/5.625 = −1.25511; e^· = 0.28506; ln(1.28506) = 0.25082;
    // 174.5·0.25082 − 24.53 = 19.2334 N.
    assert_close(elastic_force(&ligament::ALL, 2.0), 19.2334, 1e-3, "ALL at 2 mm");
    // ALL, ε = 0: e^(−1.61067) = 0.19978; ln(1.19978) = 0.18214; 174.5·0.18214 − 24.53 = 7.2494 N.
    assert_close(elastic_force(&ligament::ALL, 0.0), 7.2494, 1e-3, "ALL at 0 mm (pretension)");
    // ISL, ε = 5 mm: the exponent (5 − 3.612)/0.024 = 57.833 is large, ln(e^x + 1) ≈ x;
    // 0.442·57.833 = 25.562 N.
    assert_close(elastic_force(&ligament::ISL, 5.0), 25.5623, 1e-3, "ISL at 5 mm");
    // CL, ε = 0: e^(0.26945) = 1.30925; ln(2.30925) = 0.83690; 94.334·0.83690 − 81.254 = −2.304 N.
    assert_close(elastic_force(&ligament::CL, 0.0), -2.3042, 1e-3, "CL at 0 mm");
    // FL, ε = 1 mm, d < 0: (1 + 4.31)/(−10.251) = −0.51800; e^· = 0.59571; ln(1.59571) = 0.46731;
    // 45.351·0.46731 + 53.833 = 75.026 N.
    assert_close(elastic_force(&ligament::FL, 1.0), 75.0264, 1e-3, "FL at 1 mm");
}

#[test]
fn ligament_is_tension_only() {
    // CL at rest: F_k = −2.30 N, a slack ligament: no force.
    assert_eq!(ligament_force(&ligament::CL, 0.0, 0.0), 0.0);
    // ISL well below its toe (ε = −5 mm): F_k ≈ 0⁺ but never negative.
    for l in Ligament::ALL {
        let p = l.params();
        let mut e = -20.0;
        while e <= 20.0 {
            for rate in [-500.0, -50.0, 0.0, 50.0] {
                let f = ligament_force(&p, e, rate);
                assert!(f >= 0.0, "{} at {e} mm, {rate} mm/s gave {f} N", l.name());
            }
            e += 0.5;
        }
    }
    // Shortening faster than 100 mm/s makes 1 + f·dε/dt < 0: still no push.
    assert_eq!(ligament_force(&ligament::ALL, 3.0, -200.0), 0.0);
}

/// The first and second derivatives of `f` at `x` by central differences.
fn differences(f: &dyn Fn(f64) -> f64, x: f64, h: f64) -> (f64, f64) {
    ((f(x + h) - f(x - h)) / (2.0 * h), (f(x + h) - 2.0 * f(x) + f(x - h)) / (h * h))
}

#[test]
fn the_smooth_ramp_is_max_zero_outside_its_window_twice_differentiable_and_at_most_3w_16_above() {
    use ligament::smooth_ramp;
    let w = 0.01;
    for x in [-1.0, -2.0 * w, -w, w, 2.0 * w, 1.0] {
        assert_eq!(smooth_ramp(x, w), x.max(0.0), "at {x}");
    }
    // value, slope and curvature continuous at ±w (differences from inside and outside)
    let ramp = |x: f64| smooth_ramp(x, w);
    for edge in [-w, w] {
        let h = 1e-4 * w;
        let (inside, outside) = if edge < 0.0 { (edge + 2.0 * h, edge - 2.0 * h) } else { (edge - 2.0 * h, edge + 2.0 * h) };
        let (d1_in, d2_in) = differences(&ramp, inside, h);
        let (d1_out, d2_out) = differences(&ramp, outside, h);
        assert!((d1_in - d1_out).abs() < 1e-3, "slope at {edge}: {d1_in} vs {d1_out}");
        assert!((d2_in - d2_out).abs() < 1e-1 / w, "curvature at {edge}: {d2_in} vs {d2_out}");
    }
    // the exact max(0, x) jumps in slope by 1 at 0; the ramp's slope there is its dual derivative
    let at_zero = smooth_ramp(Dual::<1>::var(0.0, 0), w);
    assert_close(at_zero.re(), 3.0 * w / 16.0, 1e-15, "the largest excess, at 0");
    assert_close(at_zero.eps[0], 0.5, 1e-12, "slope at 0");
    // never below max(0, x), never more than 3w/16 above, non-decreasing; dual slope = differences
    let mut last = 0.0;
    for k in 0..=2000 {
        let x = -1.5 * w + 3.0 * w * k as f64 / 2000.0;
        let r = smooth_ramp(x, w);
        assert!(r >= x.max(0.0) && r - x.max(0.0) <= 3.0 * w / 16.0 + 1e-15 && r >= last, "at {x}: {r}");
        last = r;
        let d = smooth_ramp(Dual::<1>::var(x, 0), w).eps[0];
        assert_close(d, differences(&ramp, x, 1e-7 * w).0, 1e-5, &format!("slope at {x}"));
    }
}

#[test]
fn the_smoothed_ligament_law_is_the_model_law_away_from_slack_and_has_a_continuous_slope_at_it() {
    use ligament::ligament_force_smoothed;
    let w = 0.01;
    for l in Ligament::ALL {
        for k in [1.0, 2.0] {
            let p = l.params().scaled(k);
            let mut e = -20.0;
            while e <= 20.0 {
                for rate in [-500.0, -50.0, 0.0, 50.0] {
                    let (exact, smooth) = (ligament_force(&p, e, rate), ligament_force_smoothed(&p, e, rate, w));
                    let fk = elastic_force(&p, e);
                    if p.c_n >= 0.0 || fk.abs() >= w {
                        assert_eq!(smooth, exact, "{} ×{k} at {e} mm, {rate} mm/s", l.name());
                    } else {
                        let bound = 3.0 * w / 16.0 * (1.0 + rate * 0.01).max(0.0);
                        assert!(smooth >= exact && smooth - exact <= bound + 1e-15, "{} at {e}: {smooth} vs {exact}", l.name());
                    }
                }
                e += 0.25;
            }
        }
    }
    // across the window of each ligament that can go slack, both sides of its slack point, with
    // the damping factor: never below the model's force, never more than 3w/16·(1 + f·dε/dt) above
    let slack_of = |p: &LigamentParams| {
        let (mut lo, mut hi) = (-40.0, 40.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if elastic_force(p, mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let (mut taut, mut slack_side) = (0, 0);
    for l in [Ligament::All, Ligament::Pll, Ligament::Cl] {
        for k in [1.0, 2.0] {
            let p = l.params().scaled(k);
            let e0 = slack_of(&p);
            let slope = elastic_force(&p, Dual::<1>::var(e0, 0)).eps[0];
            for j in -40..=40 {
                let e = e0 + j as f64 * 0.05 * w / slope; // F_k from −2w to 2w
                let fk = elastic_force(&p, e);
                for rate in [-50.0, 0.0, 50.0] {
                    let (exact, smooth) = (ligament_force(&p, e, rate), ligament_force_smoothed(&p, e, rate, w));
                    let bound = 3.0 * w / 16.0 * (1.0 + rate * 0.01);
                    if fk.abs() >= w {
                        assert_eq!(smooth, exact, "{} ×{k} at F_k = {fk}", l.name());
                    } else {
                        assert!(smooth >= exact && smooth - exact <= bound + 1e-15, "{} ×{k} at F_k = {fk}, {rate} mm/s: {smooth} vs {exact}", l.name());
                        taut += (fk > 0.0) as usize;
                        slack_side += (fk < 0.0) as usize;
                    }
                }
            }
        }
    }
    assert!(taut > 100 && slack_side > 100, "{taut} taut and {slack_side} slack samples inside the window");
    // ALL at its slack point (F_k = 0): the model's slope jumps from 0 to ≈ 4 N/mm, the smoothed
    // one is continuous, and its dual derivative is the difference quotient
    let p = ligament::ALL;
    let slack = slack_of(&p);
    let slope = |e: f64, smooth: bool| {
        let x = Dual::<1>::var(e, 0);
        if smooth { ligament_force_smoothed(&p, x, Dual::cst(0.0), w).eps[0] } else { ligament_force(&p, x, Dual::cst(0.0)).eps[0] }
    };
    let d = 1e-9;
    let jump = slope(slack + d, false) - slope(slack - d, false);
    assert!(jump > 3.5 && jump < 4.5, "the model law's slope jump at slack: {jump} N/mm");
    assert!((slope(slack + d, true) - slope(slack - d, true)).abs() < 1e-5, "smoothed: continuous");
    let f = |e: f64| ligament_force_smoothed(&p, e, 0.0, w);
    for e in [slack - 1e-3, slack, slack + 1e-3] {
        assert_close(slope(e, true), differences(&f, e, 1e-7).0, 1e-5, &format!("ALL slope at {e} mm"));
    }
}

#[test]
fn ligament_damping_has_the_sign_of_the_elongation_rate() {
    let fk = elastic_force(&ligament::ALL, 3.0);
    // Eq. (3): F_d = f·F_k·dε/dt, f = 10 s/m; 10 mm/s = 0.01 m/s → F_d = 0.1·F_k.
    assert_close(ligament_force(&ligament::ALL, 3.0, 10.0), 1.1 * fk, 1e-12, "lengthening");
    assert_close(ligament_force(&ligament::ALL, 3.0, -10.0), 0.9 * fk, 1e-12, "shortening");
    assert_close(ligament_force(&ligament::ALL, 3.0, 0.0), fk, 0.0, "static");
}

#[test]
fn stiffness_factor_one_and_a_half_reproduces_table6() {
    // Table 6 (paper), (a, b, c, d) for the stiff spine.
    let table6: [(Ligament, [f64; 4]); 6] = [
        (Ligament::All, [261.750, -9.060, -36.795, 5.625]),
        (Ligament::Pll, [78.182, -42.971, -3.750, 15.002]),
        (Ligament::Fl, [68.026, 4.310, 80.749, -10.251]),
        (Ligament::Cl, [141.501, 19.271, -121.881, 71.521]),
        (Ligament::Isl, [0.663, -3.612, 0.000, 0.024]),
        (Ligament::Ssl, [1.8195, -21.971, 0.000, 1.372]),
    ];
    for (l, [a, b, c, d]) in table6 {
        let p: LigamentParams = l.params().scaled(1.5);
        // Table 6 rounds to 3 decimals.
        assert_close(p.a_n, a, 1e-3, l.name());
        assert_close(p.b_mm, b, 0.0, l.name());
        assert_close(p.c_n, c, 1e-3, l.name());
        assert_close(p.d_mm, d, 0.0, l.name());
    }
    // SSL_neg is not used, but Table 6 scales it too.
    assert_close(ligament::SSL_NEG.scaled(1.5).a_n, -77.148, 1e-3, "SSL_neg");
    // Discs, Table 6: flexion p1 14.268, p3 −2.284; extension p1 7.708, p3 35.433.
    let phi: f64 = 0.15;
    let want_flex = 14.268 * (phi.powi(3) / 0.006).tanh() - 2.284 * phi;
    let want_ext = 7.708 * (phi.powi(3) / 0.008).tanh() + 35.433 * phi;
    assert_close(disc_elastic(phi, 1.5), want_flex, 1e-3, "disc flexion ×1.5");
    assert_close(disc_elastic(-phi, 1.5), -want_ext, 1e-3, "disc extension ×1.5");
}

// ---------------------------------------------------------------- disc law, Eq. (4)–(6)

#[test]
fn disc_elastic_torque_matches_hand_values() {
    // Flexion, φ = 0.15 rad: φ³/p2 = 0.003375/0.006 = 0.5625; tanh = 0.50980;
    // 9.512·0.50980 − 1.523·0.15 = 4.8492 − 0.2285 = 4.6211 N·m.
    assert_close(disc_elastic(0.15, 1.0), 4.6211, 1e-3, "disc flexion");
    // Extension, φ = −0.12 rad: |φ|³/p2 = 0.001728/0.008 = 0.216; tanh = 0.21270;
    // 5.139·0.21270 + 23.622·0.12 = 1.0931 + 2.8346 = 3.9277 N·m, returned with the sign of φ.
    assert_close(disc_elastic(-0.12, 1.0), -3.9277, 1e-3, "disc extension");
    assert_eq!(disc_elastic(0.0, 1.0), 0.0);
    // (p1, p2, p3 above are typed from the paper's Table 2, not read from `disc`: a changed
    // constant changes these torques; an assert that the constants equal themselves adds nothing.)
}

#[test]
fn disc_damping_is_linear_in_rate_with_the_documented_coefficient() {
    // Eq. (6): T_d = δ·φ', δ = the paper's "100" (§2.2) read as N·mm·s/rad = 0.1 N·m·s/rad
    // (docs/spine.md); 0.1 is that reading, not a copy of `DISC_DAMPING_NMS`.
    for (phi, rate) in [(0.1, 0.5), (-0.1, 0.5), (0.05, -2.0)] {
        let td = disc_torque(phi, rate, 1.0) - disc_elastic(phi, 1.0);
        assert_close(td, 0.1 * rate, 1e-12, "Eq. (6)");
    }
}

#[test]
fn the_disc_damping_read_in_n_mm_keeps_damping_small_and_the_printed_one_would_not() {
    // What the reading causes: at 0.5 rad/s (a brisk sit-to-stand) and 10° of flexion the disc's
    // damping torque is a small part of the joint's elastic resistance; the value as printed
    // (100 N·m·s/rad) would be many times that resistance, stopping the spine at any speed.
    let phi = 10f64.to_radians();
    let rate = 0.5;
    for level in LumbarLevel::ALL {
        let elastic = joint_passive_torque(level, phi, 0.0, 1.0).abs();
        let used = (disc_torque(phi, rate, 1.0) - disc_elastic(phi, 1.0)).abs();
        let printed = disc::PAPER_DISC_DAMPING_AS_PRINTED * rate;
        assert!(used < 0.05 * elastic, "{level:?}: damping {used} N·m vs elastic {elastic} N·m");
        assert!(printed > 5.0 * elastic, "{level:?}: as printed {printed} N·m vs elastic {elastic} N·m");
    }
}

// ---------------------------------------------------------------- geometry

#[test]
fn geometry_places_the_ligaments_in_anatomical_order() {
    for level in LumbarLevel::ALL {
        let g = level_geometry(level);
        let x: Vec<f64> = g.paths.iter().map(|p| p.lower_mm[0]).collect();
        // ALL anterior of the COR; PLL, FL, ISL, SSL ever more posterior.
        assert!(x[0] > 0.0 && x[1] < 0.0 && x[2] < x[1] && x[4] < x[2] && x[5] < x[4], "{level:?}: {x:?}");
        for p in &g.paths {
            let len = p.rest_length_mm();
            assert!((5.0..40.0).contains(&len), "{level:?} {}: rest length {len} mm", p.ligament.name());
            assert_eq!(p.lower_mm[0], p.upper_mm[0], "vertical in the reference posture");
        }
        assert_close(g.disc_depth_mm - g.cor_from_posterior_wall_mm, g.paths[0].lower_mm[0], 1e-12, "ALL on the anterior wall");
    }
}

#[test]
fn rotation_moves_the_top_anteriorly_in_flexion_and_derivative_is_exact() {
    let (u, _) = rotate_upper([0.0, 10.0], 0.1_f64);
    assert!(u[0] > 0.0, "flexion turns +y toward +x");
    let (p, th, h) = ([-12.0, 15.0], 0.2, 1e-6);
    let (_, du) = rotate_upper(p, th);
    let (a, _) = rotate_upper(p, th + h);
    let (b, _) = rotate_upper(p, th - h);
    assert_close(du[0], (a[0] - b[0]) / (2.0 * h), 1e-6, "dx/dθ");
    assert_close(du[1], (a[1] - b[1]) / (2.0 * h), 1e-6, "dy/dθ");
}

/// `LigamentPath::stretched`, the one computation of a path's stretch: its parts agree with each
/// other and with `rotate_upper`, and dℓ/dθ with central differences of ℓ, for every ligament of
/// every level, in flexion and extension.
#[test]
fn a_stretched_path_gives_its_length_elongation_and_their_slope() {
    for level in LumbarLevel::ALL {
        for path in level_geometry(level).paths {
            for th in [-0.12, 0.0, 0.07, 0.2] {
                let st = path.stretched(f64::sin(th), f64::cos(th));
                let (u, _) = rotate_upper(path.upper_mm, th);
                assert_eq!(st.upper_mm, u, "{level:?} {:?}", path.ligament);
                let [dx, dy] = st.lower_to_upper_mm;
                assert_eq!([dx, dy], [u[0] - path.lower_mm[0], u[1] - path.lower_mm[1]]);
                assert_eq!(st.length_mm, (dx * dx + dy * dy).sqrt());
                assert_eq!(st.elongation_mm, st.length_mm - path.rest_length_mm());
                assert_eq!(path.elongation_mm(th), st.elongation_mm);
                let h = 1e-6;
                let len = |t: f64| path.stretched(f64::sin(t), f64::cos(t)).length_mm;
                let fd = (len(th + h) - len(th - h)) / (2.0 * h);
                assert_close(st.dlength_dtheta_mm, fd, 1e-6 * (1.0 + fd.abs()), "dℓ/dθ");
            }
        }
    }
}

#[test]
fn ligament_moment_equals_force_times_lever_arm_at_small_rotation() {
    // PLL (vertical, at x = −x_c): at small flexion ε ≈ x_c·θ and the flexion torque ≈ −F·x_c.
    let level = LumbarLevel::L5L4;
    let g = level_geometry(level);
    let th = 0.05;
    let parts = passive_torques_geometric(level, th, 0.0, 1.0);
    let xc = g.cor_from_posterior_wall_mm;
    let pll = &g.paths[1];
    let (u, _) = rotate_upper(pll.upper_mm, th);
    let len = ((u[0] - pll.lower_mm[0]).powi(2) + (u[1] - pll.lower_mm[1]).powi(2)).sqrt();
    let eps = len - pll.rest_length_mm();
    assert_close(eps, xc * th, 0.05 * xc * th, "PLL elongation ≈ arm·θ");
    assert_eq!(pll.elongation_mm(th), eps, "LigamentPath::elongation_mm");
    assert_eq!(pll.elongation_mm(0.0), 0.0);
    let f = ligament_force(&ligament::PLL, eps, 0.0);
    assert_close(parts.ligaments[1], -f * xc / 1000.0, 0.05 * f * xc / 1000.0, "PLL torque ≈ −F·arm");
    assert!(parts.ligaments[1] < 0.0);
}

// ---------------------------------------------------------------- joint passive torque

#[test]
fn neutral_angles_are_unloaded_equilibria() {
    for level in LumbarLevel::ALL {
        assert_close(NEUTRAL_ANGLE_RAD[level.index()], compute_neutral_angle(level), 1e-12, level.name());
        for k in [1.0, 1.5, 3.0] {
            assert_close(joint_passive_torque(level, 0.0, 0.0, k), 0.0, 1e-9, level.name());
        }
    }
}

#[test]
fn passive_torque_resists_motion() {
    for level in LumbarLevel::ALL {
        for deg in [0.5, 2.0, 5.0, 10.0, 15.0] {
            let a = f64::to_radians(deg);
            assert!(joint_passive_torque(level, a, 0.0, 1.0) < 0.0, "{level:?} flexion {deg}°");
            assert!(joint_passive_torque(level, -a, 0.0, 1.0) > 0.0, "{level:?} extension {deg}°");
        }
        // Damping resists the rate.
        let a = 0.1;
        assert!(joint_passive_torque(level, a, 1.0, 1.0) < joint_passive_torque(level, a, 0.0, 1.0));
        assert!(joint_passive_torque(level, a, -1.0, 1.0) > joint_passive_torque(level, a, 0.0, 1.0));
    }
}

#[test]
fn passive_torque_is_the_stiffness_factor_times_the_normal_one_at_rest() {
    // Every elastic term (a, c, p1, p3) scales with the factor; b, d, p2 do not enter linearly
    // but are not scaled, so the static torque is exactly proportional.
    for level in LumbarLevel::ALL {
        for a in [-0.15, -0.05, 0.03, 0.12] {
            let t1 = joint_passive_torque(level, a, 0.0, 1.0);
            let t2 = joint_passive_torque(level, a, 0.0, 2.2);
            assert_close(t2, 2.2 * t1, 1e-12 * t1.abs().max(1.0), level.name());
        }
    }
}

#[test]
fn passive_torque_derivatives_match_central_differences() {
    let h = 1e-6;
    for level in LumbarLevel::ALL {
        for &(a, r, k) in &[(-0.2, 0.3, 1.0), (-0.05, -0.4, 1.5), (0.04, 0.2, 1.0), (0.15, -0.1, 2.5), (0.25, 0.8, 1.0)] {
            let d = joint_passive_torque(level, Dual::<2>::var(a, 0), Dual::<2>::var(r, 1), k);
            let f = |a: f64, r: f64| joint_passive_torque(level, a, r, k);
            assert_close(d.re(), f(a, r), 1e-13, "value");
            let da = (f(a + h, r) - f(a - h, r)) / (2.0 * h);
            let dr = (f(a, r + h) - f(a, r - h)) / (2.0 * h);
            assert_close(d.eps[0], da, 1e-5 * da.abs().max(1.0), &format!("{level:?} ∂T/∂angle at {a}"));
            assert_close(d.eps[1], dr, 1e-5 * dr.abs().max(1.0), &format!("{level:?} ∂T/∂rate at {a}"));
        }
    }
}

#[test]
fn joint_is_stable_except_a_shallow_plateau_at_the_geometric_zero() {
    // The printed laws (disc flexion p3 = −1.523 N·m/rad, FL with d < 0) leave a short
    // negative-stiffness stretch just past the geometric zero, where the ISL is not yet taut.
    // Guard its extent: the resisting torque never falls more than 0.01 N·m below its running
    // maximum, and the stiffness is positive farther than 1.5° from the geometric zero.
    for level in LumbarLevel::ALL {
        let zero_deg = -NEUTRAL_ANGLE_RAD[level.index()].to_degrees();
        let mut running_max = f64::NEG_INFINITY;
        let mut deg = 0.0;
        while deg <= 25.0 {
            let d = joint_passive_torque(level, Dual::<1>::var(f64::to_radians(deg), 0), Dual::cst(0.0), 1.0);
            let resisting = -d.re;
            running_max = running_max.max(resisting);
            assert!(resisting > running_max - 0.01, "{level:?} at {deg}°: {resisting} vs {running_max}");
            if (deg - zero_deg).abs() > 1.5 {
                assert!(d.eps[0] < 0.0, "{level:?} at {deg}°: stiffness {}", -d.eps[0]);
            }
            deg += 0.05;
        }
        let mut deg = -25.0;
        while deg < 0.0 {
            let d = joint_passive_torque(level, Dual::<1>::var(f64::to_radians(deg), 0), Dual::cst(0.0), 1.0);
            assert!(d.eps[0] < 0.0, "{level:?} at {deg}°: stiffness {}", -d.eps[0]);
            deg += 0.05;
        }
    }
}

// ---------------------------------------------------------------- FSU under a pure moment

#[test]
fn solved_rotation_is_in_equilibrium() {
    for dir in [Direction::Flexion, Direction::Extension] {
        for m in [0.5, 5.0, 10.0, 30.0] {
            let r = fsu::rotation_for_moment(m, dir, 1.0).unwrap();
            let s = if dir == Direction::Flexion { 1.0 } else { -1.0 };
            let t = joint_passive_torque(fsu::TABLE7_LEVEL, s * r, 0.0, 1.0);
            assert_close(t, -s * m, 1e-8, "applied + passive = 0");
        }
    }
    assert_eq!(fsu::rotation_for_moment(0.0, Direction::Flexion, 1.0).unwrap(), 0.0);
}

#[test]
fn table7_validation_inside_every_experimental_range() {
    let t = fsu::table7(1.0).unwrap();
    for r in &t.rows {
        println!(
            "{:?} {} N·m: ours {:.2}°, paper model {:.1}° (diff {:+.2}°), experiment {}–{}°",
            r.direction, r.moment_nm, r.ours_deg, r.paper_model_deg, r.difference_to_paper_deg(), r.experiment_min_deg, r.experiment_max_deg
        );
        assert!(r.inside_experimental_range(), "{r:?}");
    }
    // Known answers of Table 7 (paper) are carried through unchanged.
    assert_eq!(t.rows.map(|r| r.paper_model_deg), [7.3, 9.7, 5.2, 6.3]);
    assert_eq!(t.rows.map(|r| (r.experiment_min_deg, r.experiment_max_deg)), [(5.5, 11.5), (7.0, 15.5), (2.5, 6.5), (5.0, 12.5)]);
    // Every level (not only the Table 7 one) is inside the ranges.
    for level in LumbarLevel::ALL {
        for &(m, dir, _, lo, hi) in &fsu::TABLE7_PAPER {
            let d = fsu::rotation_for_moment_at(level, m, dir, 1.0).unwrap().to_degrees();
            assert!(d >= lo && d <= hi, "{level:?} {dir:?} {m} N·m: {d}°");
        }
    }
}

/// The sensitivity setting's ranges (`range_under_reference_moment`, docs/activities.md, "A stiff
/// spine with smaller ranges"): at factor 1 (and below) the in-vivo range itself; above 1 each end
/// is where the stiffer level carries the moment the factor-1 level carries at that end of its
/// range, so it lies inside the range and shrinks further as the factor grows.
#[test]
fn ranges_read_under_a_reference_moment_shrink_with_the_stiffness() {
    let ranges = hipspine::model::anthropometry::JOINT_RANGE_DEG;
    for (i, level) in LumbarLevel::ALL.iter().enumerate() {
        let (lo, hi) = ranges[hipspine::model::FIRST_LUMBAR_JOINT + i];
        for bound in [lo.to_radians(), hi.to_radians()] {
            assert_eq!(range_under_reference_moment(*level, bound, 1.0), bound, "{level:?}");
            assert_eq!(range_under_reference_moment(*level, bound, 0.7), bound, "{level:?}: not widened below 1");
            let reference: f64 = joint_passive_torque(*level, bound, 0.0, 1.0);
            let mut previous = bound;
            for k in [1.2, 1.5, 2.0, 3.0] {
                let end = range_under_reference_moment(*level, bound, k);
                let torque: f64 = joint_passive_torque(*level, end, 0.0, k);
                assert!((torque - reference).abs() <= 1e-9 * reference.abs(), "{level:?} k = {k}: {torque} N·m at the end, {reference} N·m wanted");
                assert!(end * bound > 0.0 && end.abs() < previous.abs(), "{level:?} k = {k}: end {end} rad against {previous} rad before");
                previous = end;
            }
        }
    }
}

#[test]
fn stiffer_spine_rotates_less() {
    let mut prev: Option<fsu::Table7> = None;
    for i in 0..=20 {
        let k = 1.0 + 0.1 * i as f64;
        let t = fsu::table7(k).unwrap();
        if let Some(p) = &prev {
            for j in 0..4 {
                assert!(t.rows[j].ours_deg < p.rows[j].ours_deg, "factor {k}, row {j}");
            }
        }
        prev = Some(t);
    }
    // Exact scaling: the rotation under M at factor k is that under M/k at factor 1.
    let a = fsu::rotation_for_moment(10.0, Direction::Flexion, 2.0).unwrap();
    let b = fsu::rotation_for_moment(5.0, Direction::Flexion, 1.0).unwrap();
    assert_close(a, b, 1e-9, "M/k scaling");
}

#[test]
fn moment_rotation_curve_is_monotone_and_passes_through_table7() {
    // Fine curve through the plateau (≈ 2.06 N·m): the loading path never turns back.
    let fine = fsu::moment_rotation_curve(1.0, 10.0, 1000).unwrap();
    for w in fine.windows(2) {
        assert!(w[1].moment_nm > w[0].moment_nm && w[1].rotation_deg > w[0].rotation_deg, "{w:?}");
    }
    let c = fsu::moment_rotation_curve(1.0, 10.0, 11).unwrap();
    assert_eq!(c.len(), 21);
    assert_eq!(c[10], fsu::CurvePoint { moment_nm: 0.0, rotation_deg: 0.0 });
    let t = fsu::table7(1.0).unwrap();
    assert_close(c[20].rotation_deg, t.flexion_10nm_deg(), 1e-9, "flexion 10 N·m");
    assert_close(c[15].rotation_deg, t.flexion_5nm_deg(), 1e-9, "flexion 5 N·m");
    assert_close(c[0].rotation_deg, -t.extension_10nm_deg(), 1e-9, "extension 10 N·m");
    let json = serde_json::to_string(&c[0]).unwrap();
    assert!(json.contains("\"moment_nm\":-10.0") && json.contains("rotation_deg"), "{json}");
}

fn input_field(e: FsuError) -> String {
    match e {
        FsuError::Input(i) => i.field,
        other => panic!("expected an input error, got {other}"),
    }
}

#[test]
fn fsu_rejects_bad_input_naming_the_field() {
    assert_eq!(input_field(fsu::rotation_for_moment(f64::NAN, Direction::Flexion, 1.0).unwrap_err()), "moment_nm");
    assert_eq!(input_field(fsu::rotation_for_moment(-1.0, Direction::Flexion, 1.0).unwrap_err()), "moment_nm");
    assert_eq!(input_field(fsu::rotation_for_moment(f64::INFINITY, Direction::Extension, 1.0).unwrap_err()), "moment_nm");
    // The stiffness range: its ends solve, just outside is refused naming the range it holds.
    let (lo, hi) = STIFFNESS_RANGE;
    for k in [lo, hi] {
        let r = fsu::rotation_for_moment(5.0, Direction::Flexion, k).unwrap();
        assert!(r.is_finite() && r > 0.0, "factor {k}: {r}");
    }
    for k in [lo - 1e-9, hi + 1e-9, 0.0, f64::NAN] {
        let e = fsu::rotation_for_moment(5.0, Direction::Flexion, k).unwrap_err();
        assert!(e.to_string().contains(&format!("between {lo} and {hi}")), "{e}");
        assert_eq!(input_field(e), "stiffness_factor");
        assert_eq!(input_field(fsu::table7(k).unwrap_err()), "stiffness_factor");
    }
    // why a factor must be refused at the bottom: at 0 the joint has no stiffness at all, so no
    // rotation balances any moment
    for a in [-0.2, 0.1, 0.3] {
        assert_eq!(joint_passive_torque(fsu::TABLE7_LEVEL, a, 0.0, 0.0), 0.0);
    }
    assert_eq!(input_field(fsu::moment_rotation_curve(1.0, 10.0, 1).unwrap_err()), "n_points");
    assert_eq!(input_field(fsu::moment_rotation_curve(1.0, 0.0, 5).unwrap_err()), "max_moment_nm");
    assert_eq!(input_field(fsu::moment_rotation_curve(1.0, f64::NAN, 5).unwrap_err()), "max_moment_nm");
}

// ---------------------------------------------------------------- CLI

fn hipspine(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

#[test]
fn cli_fsu_prints_the_table7_comparison() {
    let out = hipspine(&["fsu"]);
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    let t = fsu::table7(1.0).unwrap();
    assert!(s.contains("Table 7") && s.contains("paper model") && s.contains("experiment"), "{s}");
    assert_eq!(s.lines().filter(|l| l.starts_with("flexion") || l.starts_with("extension")).count(), 4, "{s}");
    assert!(s.contains(&format!("{:.2}°", t.flexion_5nm_deg())), "{s}");
    assert!(!s.contains(" NO"), "{s}");
}

#[test]
fn cli_fsu_json_has_exactly_the_documented_keys() {
    for (args, k) in [(vec!["fsu", "--json"], 1.0), (vec!["fsu", "--stiffness", "1.5", "--json"], 1.5)] {
        let out = hipspine(&args);
        assert!(out.status.success());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let o = v.as_object().unwrap();
        let mut keys: Vec<&str> = o.keys().map(|s| s.as_str()).collect();
        keys.sort();
        assert_eq!(keys, ["extension_10nm_deg", "extension_5nm_deg", "flexion_10nm_deg", "flexion_5nm_deg", "stiffness_factor"]);
        let t = fsu::table7(k).unwrap();
        assert_eq!(o["stiffness_factor"].as_f64(), Some(k));
        assert_close(o["flexion_5nm_deg"].as_f64().unwrap(), t.flexion_5nm_deg(), 1e-12, "json flexion 5");
        assert_close(o["extension_10nm_deg"].as_f64().unwrap(), t.extension_10nm_deg(), 1e-12, "json extension 10");
    }
}

#[test]
fn cli_fsu_rejects_bad_stiffness_naming_argument_and_range() {
    let (lo, hi) = STIFFNESS_RANGE;
    let above = format!("{}", hi + 0.5);
    for bad in ["-1", "abc", above.as_str()] {
        let out = hipspine(&["fsu", "--stiffness", bad]);
        assert!(!out.status.success(), "--stiffness {bad} must fail");
        let e = String::from_utf8(out.stderr).unwrap();
        assert!(e.contains("--stiffness") && e.contains(&format!("between {lo} and {hi}")), "{e}");
        assert!(out.stdout.is_empty());
    }
    let out = hipspine(&["fsu", "--stifness", "2"]);
    assert!(!out.status.success());
}

#[test]
fn cli_help_documents_fsu() {
    let out = hipspine(&["--help"]);
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(s.contains("fsu") && s.contains("--stiffness") && s.contains("--json"));
}

#[test]
fn the_ligaments_that_can_go_slack_are_all_pll_and_cl_with_their_elastic_force_at_each_angle() {
    for level in LumbarLevel::ALL {
        // at the geometric zero every path is at its rest length (ε = 0):
        // ALL: 174.5·ln(e^(−9.06/5.625) + 1) − 24.53 = 174.5·0.182117 − 24.53 = 7.2494 N;
        // PLL: 52.121·ln(e^(−42.971/15.002) + 1) − 2.5 = 52.121·0.055454 − 2.5 = 0.3903 N;
        // CL: −2.3042 N (the hand computation of `ligament_elastic_force_matches_hand_values`).
        let zero = -NEUTRAL_ANGLE_RAD[level.index()];
        let f = slack_able_elastic_forces(level, zero, 1.0);
        let names: Vec<&str> = f.iter().map(|(l, _)| l.name()).collect();
        assert_eq!(names, ["ALL", "PLL", "CL"], "{level:?}");
        for ((_, fk), want) in f.iter().zip([7.2494, 0.3903, -2.3042]) {
            assert_close(*fk, want, 1e-3, "F_k at the geometric zero");
        }
        // a stiffness factor multiplies a and c, so F_k at the same elongation
        for ((_, f15), (_, f1)) in slack_able_elastic_forces(level, zero, 1.5).iter().zip(&f) {
            assert_close(*f15, 1.5 * f1, 1e-12, "F_k at factor 1.5");
        }
    }
    // away from zero: the PLL of L5–L4 flexed 0.05 rad from the geometric zero, at the elongation
    // of `ligament_moment_equals_force_times_lever_arm_at_small_rotation`
    let level = LumbarLevel::L5L4;
    let pll = level_geometry(level).paths[1];
    let f = slack_able_elastic_forces(level, 0.05 - NEUTRAL_ANGLE_RAD[level.index()], 1.0);
    assert_eq!(f[1].1, elastic_force(&ligament::PLL, pll.elongation_mm(0.05)));
    assert!(f[1].1 > 0.3903, "flexion stretches the PLL");
}
