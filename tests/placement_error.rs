//! Placement error (src/implant/placement.rs, src/implant/risk.rs): the probability of
//! impingement and the percentile margin against an independent brute-force Monte Carlo, the
//! exact nominal answer at zero SD, the robust optimum's properties, and bad input.

use hipspine::implant::geometry::angle_between;
use hipspine::implant::risk::ROBUST_TIE_PROBABILITY;
use hipspine::implant::{
    aid_trajectory, optimise_cup, placement_risk, probability_map, robust_cup, CupOrientation, HipMotion, Implant, OptimiserSettings,
    PlacementError, Technique,
};
use nalgebra::Vector3;

/// Sitting at 80°, a peak of `peak_deg` at 30 %, standing at `end_deg`, 51 samples.
fn motion(peak_deg: f64, end_deg: f64) -> HipMotion {
    let n = 51;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.03).collect();
    let hip: Vec<f64> = (0..n)
        .map(|k| {
            let s = k as f64 / (n - 1) as f64;
            let d = if s < 0.3 { 80.0 + (peak_deg - 80.0) * (s / 0.3) } else { peak_deg + (end_deg - peak_deg) * (s - 0.3) / 0.7 };
            d.to_radians()
        })
        .collect();
    HipMotion::from_hip_flexion(time, hip).unwrap()
}

/// SplitMix64 (Steele, Lea & Flood 2014): a fixed-seed generator of uniform (0, 1) numbers.
struct SplitMix(u64);
impl SplitMix {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Two independent standard normals (Box–Muller, std's ln/cos/sin: not the crate's libm).
    fn normals(&mut self) -> (f64, f64) {
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let t = std::f64::consts::TAU * v;
        (r * t.cos(), r * t.sin())
    }
}

/// Brute force: sample the achieved inclination, anteversion and stem anteversion, and count
/// the min AID computed with the crate's own geometry (Implant::neck_axis,
/// CupOrientation::axis, angle_between). Returns the min AID (rad) of every sample.
fn monte_carlo(implant: &Implant, motion: &HipMotion, cup: &CupOrientation, e: &PlacementError, samples: usize, seed: u64) -> Vec<f64> {
    // neck(q, s) = sin s · P + cos s · Q + C, read off the implant at stems 0°, 90°, 180°
    let neck = |stem_deg: f64| {
        let i = Implant { stem_anteversion_rad: stem_deg.to_radians(), ..implant.clone() };
        motion.hip_flexion_rad.iter().map(|&q| i.neck_axis(q)).collect::<Vec<Vector3<f64>>>()
    };
    let (e0, e90, e180) = (neck(0.0), neck(90.0), neck(180.0));
    let c: Vec<Vector3<f64>> = e0.iter().zip(&e180).map(|(a, b)| (a + b) / 2.0).collect();
    let q: Vec<Vector3<f64>> = e0.iter().zip(&e180).map(|(a, b)| (a - b) / 2.0).collect();
    let p: Vec<Vector3<f64>> = e90.iter().zip(&c).map(|(a, b)| a - b).collect();
    let limit = implant.impingement_free_angle_rad();
    let mut rng = SplitMix(seed);
    let r = |d: f64| d.to_radians();
    let rho = e.correlation;
    (0..samples)
        .map(|_| {
            let (z1, z2) = rng.normals();
            let (z3, _) = rng.normals();
            let inc = cup.inclination_rad + r(e.bias_inclination_deg) + r(e.sd_inclination_deg) * z1;
            let ant = cup.anteversion_rad + r(e.bias_anteversion_deg) + r(e.sd_anteversion_deg) * (rho * z1 + (1.0 - rho * rho).sqrt() * z2);
            let stem = implant.stem_anteversion_rad + r(e.sd_stem_deg) * z3;
            let n = CupOrientation { inclination_rad: inc, anteversion_rad: ant }.axis();
            let (ss, cs) = stem.sin_cos();
            let mut worst = Vector3::zeros();
            let mut worst_dot = f64::INFINITY;
            for t in 0..p.len() {
                let et = p[t] * ss + q[t] * cs + c[t];
                let d = et.dot(&n);
                if d < worst_dot {
                    worst_dot = d;
                    worst = et;
                }
            }
            limit - angle_between(&worst, &n)
        })
        .collect()
}

fn custom(sd_inc: f64, sd_ant: f64, bias_inc: f64, bias_ant: f64, rho: f64, sd_stem: f64) -> PlacementError {
    PlacementError {
        sd_inclination_deg: sd_inc,
        sd_anteversion_deg: sd_ant,
        bias_inclination_deg: bias_inc,
        bias_anteversion_deg: bias_ant,
        correlation: rho,
        sd_stem_deg: sd_stem,
    }
}

/// The fast method agrees with 10⁶ Monte Carlo samples within its stated error plus four MC
/// standard errors, for the probability and for the percentile margin (CDF_MC(margin) ≈ q).
#[test]
fn probability_and_margin_agree_with_a_million_sample_monte_carlo() {
    let implant = Implant::default();
    let m = motion(100.0, -10.0);
    let cases: Vec<(&str, CupOrientation, PlacementError)> = vec![
        ("freehand 42/23", CupOrientation::from_degrees(42.0, 23.0), Technique::Freehand.preset()),
        ("freehand 40/10", CupOrientation::from_degrees(40.0, 10.0), Technique::Freehand.preset()),
        ("navigation 38/12", CupOrientation::from_degrees(38.0, 12.0), Technique::Navigation.preset()),
        ("robotic 36/8", CupOrientation::from_degrees(36.0, 8.0), Technique::Robotic.preset()),
        ("custom correlated, biased", CupOrientation::from_degrees(44.0, 18.0), custom(6.0, 8.0, -2.0, 4.0, 0.5, 5.0)),
        ("stem only", CupOrientation::from_degrees(42.0, 12.0), custom(0.0, 0.0, 0.0, 0.0, 0.0, 9.5)),
    ];
    let n = 1_000_000;
    let mut informative = 0;
    for (k, (name, cup, e)) in cases.iter().enumerate() {
        let risk = placement_risk(&implant, &m, cup, e, 5.0).unwrap();
        let aids = monte_carlo(&implant, &m, cup, e, n, 0x5EED + k as u64);
        let p_mc = aids.iter().filter(|&&a| a <= 0.0).count() as f64 / n as f64;
        let se = (p_mc * (1.0 - p_mc) / n as f64).sqrt().max(1.0 / n as f64);
        let diff = (risk.probability - p_mc).abs();
        println!(
            "{name}: P = {:.5} ± {:.1e} (stated), MC {p_mc:.5} ± {se:.1e}, |diff| {diff:.1e}; 5th-percentile margin {:.3}°",
            risk.probability,
            risk.probability_error,
            risk.margin_rad.to_degrees()
        );
        assert!(diff <= risk.probability_error + 4.0 * se, "{name}: P {} vs MC {p_mc}", risk.probability);
        assert!(risk.probability_error < 5e-3, "{name}: the stated error {} is too loose to mean anything", risk.probability_error);
        if p_mc > 0.01 && p_mc < 0.99 {
            informative += 1;
        }
        let below = aids.iter().filter(|&&a| a <= risk.margin_rad).count() as f64 / n as f64;
        let q_se = (0.05 * 0.95 / n as f64).sqrt();
        assert!((below - 0.05).abs() <= 4.0 * q_se + risk.probability_error, "{name}: {below} of the MC samples fall below the 5th-percentile margin");
    }
    assert!(informative >= 4, "the cases must exercise the boundary, not only certain answers");
}

#[test]
fn zero_sd_gives_back_the_nominal_answer_exactly() {
    let implant = Implant::default();
    let m = motion(105.0, -5.0);
    let zero = PlacementError::zero(0.0);
    for (inc, ant) in [(42.0, 23.0), (45.0, 2.0), (30.0, 45.0), (40.0, 28.0)] {
        let cup = CupOrientation::from_degrees(inc, ant);
        let nominal = aid_trajectory(&implant, &cup, &m).unwrap();
        let risk = placement_risk(&implant, &m, &cup, &zero, 5.0).unwrap();
        assert_eq!(risk.probability, if nominal.impinges { 1.0 } else { 0.0 });
        assert_eq!(risk.margin_rad, nominal.minimum.aid_rad);
        assert_eq!(risk.probability_error, 0.0);
    }
    let settings = OptimiserSettings::default();
    let rec = optimise_cup(&implant, &m, &settings).unwrap();
    let robust = robust_cup(&implant, &m, &zero, &settings, 5.0).unwrap();
    assert_eq!(robust.cup, rec.cup);
    assert_eq!(robust.risk.margin_rad, rec.min_aid_rad);
}

/// A vanishing SD converges to the nominal answer through the general path too.
#[test]
fn small_sd_approaches_the_nominal_margin() {
    let implant = Implant::default();
    let m = motion(100.0, -5.0);
    let cup = CupOrientation::from_degrees(42.0, 23.0);
    let nominal = aid_trajectory(&implant, &cup, &m).unwrap().minimum.aid_rad;
    let r = placement_risk(&implant, &m, &cup, &custom(0.01, 0.01, 0.0, 0.0, 0.0, 0.01), 50.0).unwrap();
    assert!((r.margin_rad - nominal).abs() < 2e-4, "{} vs {}", r.margin_rad, nominal);
    assert!(r.probability < 1e-12 && nominal > 0.0);
}

/// The robust cup minimises P(impingement), so it can never be riskier than Eq. (11)'s cup under
/// the same error: strictly (no tolerance), for several motions, stems, boxes and techniques
/// (presets, a biased freehand, a correlated custom error). On a tie with the nominal cup it
/// keeps at least the nominal margin.
#[test]
fn robust_cup_never_risks_more_than_the_nominal_one() {
    let scenarios: Vec<(&str, Implant, HipMotion, OptimiserSettings)> = vec![
        ("peak 100, stem 15", Implant::default(), motion(100.0, -10.0), OptimiserSettings::default()),
        ("peak 115, stem 15", Implant::default(), motion(115.0, -5.0), OptimiserSettings::default()),
        ("peak 90, stem 5", Implant { stem_anteversion_rad: 5f64.to_radians(), ..Implant::default() }, motion(90.0, -15.0), OptimiserSettings::default()),
        ("peak 105, stem 25, box 38.5-46", Implant { stem_anteversion_rad: 25f64.to_radians(), ..Implant::default() }, motion(105.0, -10.0), OptimiserSettings::with_inclination_range_deg(38.5, 46.0)),
        ("peak 125, two-angle box", Implant::default(), motion(125.0, 0.0), OptimiserSettings::two_angle_clinical_box()),
    ];
    let errors: Vec<(&str, PlacementError)> = vec![
        ("freehand", Technique::Freehand.preset()),
        ("navigation", Technique::Navigation.preset()),
        ("robotic", Technique::Robotic.preset()),
        ("freehand, study bias", PlacementError { bias_inclination_deg: -1.7, bias_anteversion_deg: 7.8, ..Technique::Freehand.preset() }),
        ("custom correlated", custom(5.0, 7.0, 0.0, 0.0, 0.4, 4.0)),
    ];
    let mut strictly_better = 0;
    for (sname, implant, m, settings) in &scenarios {
        let rec = optimise_cup(implant, m, settings).unwrap();
        for (ename, e) in &errors {
            let robust = robust_cup(implant, m, e, settings, 5.0).unwrap();
            let nominal = placement_risk(implant, m, &rec.cup, e, 5.0).unwrap();
            println!(
                "{sname}, {ename}: nominal {:.2}/{:.2} P {:.6} margin {:.3}°; robust {:.0}/{:.0} P {:.6} margin {:.3}°",
                rec.cup.inclination_deg(),
                rec.cup.anteversion_deg(),
                nominal.probability,
                nominal.margin_rad.to_degrees(),
                robust.cup.inclination_deg(),
                robust.cup.anteversion_deg(),
                robust.risk.probability,
                robust.risk.margin_rad.to_degrees()
            );
            assert!(robust.risk.probability <= nominal.probability, "{sname}, {ename}: robust {} > nominal {}", robust.risk.probability, nominal.probability);
            if robust.risk.probability >= nominal.probability - ROBUST_TIE_PROBABILITY {
                assert!(robust.risk.margin_rad >= nominal.margin_rad, "{sname}, {ename}: a tie must be won on the margin");
            } else {
                strictly_better += 1;
            }
            // inside the box
            let (i, a) = (robust.cup.inclination_rad, robust.cup.anteversion_rad);
            assert!(i >= settings.inclination_min_rad - 1e-12 && i <= settings.inclination_max_rad + 1e-12, "{sname}, {ename}");
            assert!(a >= settings.anteversion_min_rad - 1e-12 && a <= settings.anteversion_max_rad + 1e-12, "{sname}, {ename}");
            // its reported risk is that cup's risk, to the bit
            let again = placement_risk(implant, m, &robust.cup, e, 5.0).unwrap();
            assert_eq!(again, robust.risk, "{sname}, {ename}");
        }
    }
    assert!(strictly_better >= 5, "the cases must include cups the robust search actually improves ({strictly_better})");
}

/// With a neck in the coronal plane (no stem anteversion, flexion or adduction) and a motion
/// symmetric in flexion and extension, the min-AID field is symmetric in anteversion about 0:
/// so are the probability map and the robust optimum.
#[test]
fn a_symmetric_field_gives_a_symmetric_answer() {
    let implant = Implant { stem_anteversion_rad: 0.0, stem_flexion_rad: 0.0, stem_adduction_rad: 0.0, ..Implant::default() };
    let n = 41;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.05).collect();
    let hip: Vec<f64> = (0..n).map(|k| (-60.0 + 120.0 * k as f64 / (n - 1) as f64).to_radians()).collect();
    let m = HipMotion::from_hip_flexion(time, hip).unwrap();
    let e = custom(4.0, 5.0, 0.0, 0.0, 0.0, 0.0);
    let incs: Vec<f64> = [35.0f64, 45.0, 55.0].iter().map(|d| d.to_radians()).collect();
    let ants: Vec<f64> = [-20.0f64, -7.0, 7.0, 20.0].iter().map(|d| d.to_radians()).collect();
    let map = probability_map(&implant, &m, &e, &incs, &ants).unwrap();
    for i in 0..3 {
        let p = |j: usize| map[j * 3 + i];
        assert!((p(0) - p(3)).abs() < 1e-9 && (p(1) - p(2)).abs() < 1e-9, "{:?}", (p(0), p(1), p(2), p(3)));
    }
    assert!(map.iter().any(|&p| p > 0.01 && p < 0.99), "{map:?}");
    let settings = OptimiserSettings {
        anteversion_min_rad: (-20f64).to_radians(),
        anteversion_max_rad: 20f64.to_radians(),
        inclination_min_rad: 40f64.to_radians(),
        inclination_max_rad: 45f64.to_radians(),
        ..OptimiserSettings::default()
    };
    let robust = robust_cup(&implant, &m, &e, &settings, 5.0).unwrap();
    assert!(robust.cup.anteversion_deg().abs() < 1e-9, "{:?}", robust.cup);
}

#[test]
fn invalid_placement_errors_are_refused_by_name() {
    let implant = Implant::default();
    let m = motion(95.0, 0.0);
    let cup = CupOrientation::default();
    for (field, e) in [
        ("sd_inclination_deg", custom(-1.0, 5.0, 0.0, 0.0, 0.0, 0.0)),
        ("sd_anteversion_deg", custom(5.0, 21.0, 0.0, 0.0, 0.0, 0.0)),
        ("bias_anteversion_deg", custom(5.0, 5.0, 0.0, f64::NAN, 0.0, 0.0)),
        ("correlation", custom(5.0, 5.0, 0.0, 0.0, -1.0, 0.0)),
        ("sd_stem_deg", custom(5.0, 5.0, 0.0, 0.0, 0.0, 30.0)),
    ] {
        let err = placement_risk(&implant, &m, &cup, &e, 5.0).unwrap_err();
        assert_eq!(err.field, field, "{err}");
        let err = robust_cup(&implant, &m, &e, &OptimiserSettings::default(), 5.0).unwrap_err();
        assert_eq!(err.field, field, "{err}");
    }
    let err = placement_risk(&implant, &m, &cup, &Technique::Freehand.preset(), 75.0).unwrap_err();
    assert_eq!(err.field, "percentile_pct");
}

#[test]
fn changing_the_technique_changes_the_probability_and_the_robust_optimum() {
    let implant = Implant::default();
    let m = motion(100.0, -10.0);
    let settings = OptimiserSettings::default();
    let rec = optimise_cup(&implant, &m, &settings).unwrap();
    let p = |t: Technique| placement_risk(&implant, &m, &rec.cup, &t.preset(), 5.0).unwrap();
    let (f, n, r) = (p(Technique::Freehand), p(Technique::Navigation), p(Technique::Robotic));
    assert!(f.probability > n.probability && f.probability > r.probability, "{f:?} {n:?} {r:?}");
    assert!(f.margin_rad < r.margin_rad);
    let robust = |t: Technique| robust_cup(&implant, &m, &t.preset(), &settings, 5.0).unwrap().cup;
    assert_ne!(robust(Technique::Freehand), robust(Technique::Robotic));
}

// ------------------------------------------------------------------ the CLI

fn hipspine(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = hipspine(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn cli_technique_changes_the_probability_and_the_robust_cup() {
    let run = |t: &str| json_of(&["optimize-cup", "--grid", "10", "--technique", t, "--json"]);
    let (f, r) = (run("freehand"), run("robotic"));
    for v in [&f, &r] {
        for key in ["impingement_probability", "robust_inclination_deg", "robust_anteversion_deg", "robust_impingement_probability"] {
            assert!(v[key].is_number(), "{key}: {v}");
        }
        let p = v["impingement_probability"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p));
        assert_eq!(v["impingement_probability"], v["placement"]["nominal"]["impingement_probability"]);
        assert!(v["robust_impingement_probability"].as_f64().unwrap() <= p);
        assert!(v["placement"]["femur_first"].as_array().unwrap().len() == 7);
    }
    assert_eq!(f["technique"], "freehand");
    assert_eq!(r["technique"], "robotic");
    assert!(f["impingement_probability"].as_f64().unwrap() > r["impingement_probability"].as_f64().unwrap());
    assert!(f["placement"]["robust"]["margin_deg"].as_f64().unwrap() < r["placement"]["robust"]["margin_deg"].as_f64().unwrap());
    let robust = |v: &serde_json::Value| (v["robust_inclination_deg"].as_f64().unwrap(), v["robust_anteversion_deg"].as_f64().unwrap());
    assert_ne!(robust(&f), robust(&r));
    // without --technique nothing is added
    let plain = json_of(&["optimize-cup", "--grid", "10", "--json"]);
    assert!(plain.get("impingement_probability").is_none());
    assert_eq!(plain["recommended_anteversion_deg"], f["recommended_anteversion_deg"]);
}

/// `aid --technique`: the probability of the given cup; an edited SD is used.
#[test]
fn cli_aid_gives_the_probability_of_its_cup() {
    let base = ["aid", "--grid", "10", "--inclination", "40", "--anteversion", "12", "--json", "--technique", "navigation"];
    let nav = json_of(&base);
    let p = nav["impingement_probability"].as_f64().unwrap();
    assert!(p > 0.0 && p < 1.0, "{nav}");
    assert_eq!(nav["placement_error"]["sd_inclination_deg"], 2.8);
    let wider: Vec<&str> = base.iter().copied().chain(["--sd-anteversion", "10"]).collect();
    let w = json_of(&wider);
    assert_eq!(w["placement_error"]["sd_anteversion_deg"], 10.0);
    assert!(w["impingement_probability"].as_f64().unwrap() > p);
    let zero: Vec<&str> = base.iter().copied().chain(["--sd-inclination", "0", "--sd-anteversion", "0", "--sd-stem", "0"]).collect();
    let z = json_of(&zero);
    assert_eq!(z["impingement_probability"], if z["impinges"].as_bool().unwrap() { 1.0 } else { 0.0 });
    assert_eq!(z["margin_deg"], z["min_aid_deg"]);
}

#[test]
fn cli_refuses_bad_placement_options_by_name() {
    for (args, expected) in [
        (vec!["optimize-cup", "--technique", "freehand", "--sd-inclination", "20"], "`--sd-inclination` must be between 0 and 15°, got 20"),
        (vec!["optimize-cup", "--technique", "robotic", "--sd-anteversion", "-1"], "`--sd-anteversion` must be between 0 and 20°"),
        (vec!["aid", "--technique", "navigation", "--sd-stem", "x"], "`--sd-stem` must be a number between 0 and 20°"),
        (vec!["aid", "--technique", "freehand", "--correlation", "1"], "`--correlation` must be between -0.95 and 0.95"),
        (vec!["aid", "--technique", "freehand", "--percentile", "90"], "`--percentile` must be between 0.5 and 50 %"),
        (vec!["optimize-cup", "--technique", "telepathy"], "`--technique`: unknown technique `telepathy`, expected one of freehand, navigation, robotic, custom"),
        (vec!["optimize-cup", "--sd-stem", "5"], "`--sd-stem` needs `--technique`"),
    ] {
        let out = hipspine(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}

/// The page's placement view: the map gains the probability (same grid) and the robust cup, and
/// renders with its contours; the card's sentence names the technique and both cups.
#[test]
fn placement_view_draws_contours_and_the_robust_cup() {
    use hipspine::implant::PlacementRequest;
    use hipspine::plot::{render_svg_aid_map, AidMapPlot};
    let implant = Implant::default();
    let m = motion(100.0, -10.0);
    let incs: Vec<f64> = (0..41).map(|i| 20.0 + i as f64).collect();
    let ants: Vec<f64> = (0..51).map(|j| j as f64).collect();
    let mut min_aid_deg = Vec::new();
    for &a in &ants {
        for &i in &incs {
            min_aid_deg.push(aid_trajectory(&implant, &CupOrientation::from_degrees(i, a), &m).unwrap().minimum.aid_rad.to_degrees());
        }
    }
    let map = AidMapPlot { inclination_deg: incs, anteversion_deg: ants, min_aid_deg, ..AidMapPlot::default() };
    let v = hipspine::placement_view::placement_view(
        &implant,
        &m,
        &OptimiserSettings::default(),
        &CupOrientation::default(),
        &map,
        &PlacementRequest::preset(Technique::Freehand),
    )
    .unwrap();
    let p = v.map.probability.as_ref().unwrap();
    assert_eq!(p.probability.len(), map.min_aid_deg.len());
    // where the nominal map impinges the probability is at least a half... and it is a probability
    for (k, &aid) in map.min_aid_deg.iter().enumerate() {
        assert!((0.0..=1.0).contains(&p.probability[k]));
        if aid < -5.0 {
            assert!(p.probability[k] > 0.5, "{aid}° but P {}", p.probability[k]);
        }
    }
    assert!(v.sentence.starts_with("With freehand placement this cup impinges in "), "{}", v.sentence);
    assert!(v.combined_sentence.contains("Dorr's 25–45° zone"));
    assert!(v.analysis.manual.is_some());
    let svg = render_svg_aid_map(&v.map, 640, 480).unwrap();
    assert!(svg.contains("robust") && svg.contains("P(impingement), freehand"), "the legend names the contours and the robust cup");
}

// ------------------------------------------------------------------ several activities

/// `--technique` with `--activities`: the placement analysis runs on the union of the motions
/// (src/activity/cup.rs). A placement impinges if any activity impinges, so for every cup the
/// union's P(impingement) is at least each activity's and at most their sum; the union's nominal
/// cup is Eq. (11) over the union, and its robust cup risks no more than it.
#[test]
fn placement_on_the_union_of_activities_counts_any_impinging_activity() {
    use hipspine::activity::cup::{optimise_cup_for_activities, union_motion, ActivityMotion};
    use hipspine::activity::Activity;
    use hipspine::implant::{analyse_placement, PlacementRequest};
    let implant = Implant::default();
    // a deep flexion (anterior rim) and a standing extension (posterior rim)
    let deep = ActivityMotion { activity: Activity::PickUp, motion: motion(118.0, 0.0), status: hipspine::sts::SolveStatus::Converged, peak_hip_flexion_deg: 118.0 };
    let sts = ActivityMotion { activity: Activity::SitToStand, motion: motion(95.0, -18.0), status: hipspine::sts::SolveStatus::Converged, peak_hip_flexion_deg: 95.0 };
    let motions = vec![sts.clone(), deep.clone()];
    let (union, _) = union_motion(&motions).unwrap();
    let settings = OptimiserSettings::default();
    let e = Technique::Freehand.preset();
    for (inc, ant) in [(42.0, 23.0), (40.0, 30.0), (45.0, 15.0), (43.0, 38.0)] {
        let cup = CupOrientation::from_degrees(inc, ant);
        let p = |m: &HipMotion| placement_risk(&implant, m, &cup, &e, 5.0).unwrap().probability;
        let (pu, ps, pd) = (p(&union), p(&sts.motion), p(&deep.motion));
        println!("{inc}/{ant}: union {pu:.5}, sit-to-stand {ps:.5}, pick-up {pd:.5}");
        assert!(pu >= ps.max(pd) - 1e-12 && pu <= ps + pd + 1e-12, "{inc}/{ant}: {pu} {ps} {pd}");
    }
    let a = analyse_placement(&implant, &union, &settings, None, &PlacementRequest::preset(Technique::Freehand)).unwrap();
    let u = optimise_cup_for_activities(&implant, &motions, &settings).unwrap();
    assert_eq!(a.nominal.inclination_deg, u.recommendation.cup.inclination_deg());
    assert_eq!(a.nominal.anteversion_deg, u.recommendation.cup.anteversion_deg());
    assert!(a.robust.impingement_probability <= a.nominal.impingement_probability);
    assert!(a.nominal.impingement_probability > 1e-4, "the union must be a case where placement error matters");
}

/// The CLI runs `--technique` with `--activities` (it was refused) and reports the union's
/// placement analysis with the same keys as the single motion's.
#[test]
fn cli_technique_with_activities_analyses_the_union() {
    let v = json_of(&["optimize-cup", "--grid", "10", "--activities", "sit-to-stand,seated-reach", "--technique", "navigation", "--json"]);
    assert_eq!(v["technique"], "navigation");
    assert_eq!(v["activities"], serde_json::json!(["sit-to-stand", "seated-reach"]));
    let p = v["impingement_probability"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&p));
    assert!(v["robust_impingement_probability"].as_f64().unwrap() <= p);
    assert_eq!(v["placement"]["nominal"]["anteversion_deg"], v["recommended_anteversion_deg"]);
    assert_eq!(v["placement"]["nominal"]["inclination_deg"], v["recommended_inclination_deg"]);
    let text = hipspine(&["optimize-cup", "--grid", "10", "--activities", "sit-to-stand,seated-reach", "--technique", "navigation"]);
    assert!(text.status.success(), "{}", String::from_utf8_lossy(&text.stderr));
    assert!(String::from_utf8_lossy(&text.stdout).contains("Placement error over the union of the activities"));
}

// ------------------------------------------------------------------ reproducibility

/// The probability results are reproducible to the last bit: the probe's numbers (nominal cup,
/// risks of three cups, a map and the robust cup under four errors) equal the committed
/// `tests/data/placement_bits.txt`, which the page test `web-tests/placement.test.mjs` also
/// compares the browser's wasm numbers with (so wasm = native, bit for bit).
/// `HIPSPINE_BLESS=1 cargo test --test placement_error placement_numbers` rewrites the file.
#[test]
fn placement_numbers_match_the_committed_bits() {
    let probe = hipspine::implant::risk::reproducibility_probe().unwrap();
    let text: String = probe.iter().map(|(k, v)| format!("{k} {:016x}\n", v.to_bits())).collect();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/placement_bits.txt");
    if std::env::var_os("HIPSPINE_BLESS").is_some() {
        std::fs::write(path, &text).unwrap();
    }
    let committed = std::fs::read_to_string(path).expect("tests/data/placement_bits.txt (HIPSPINE_BLESS=1 writes it)");
    for (c, t) in committed.lines().zip(text.lines()) {
        assert_eq!(c, t, "a placement number changed bits");
    }
    assert_eq!(committed.lines().count(), text.lines().count());
    assert!(probe.len() > 80);
}
