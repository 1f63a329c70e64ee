//! Implant geometry, θ_AID (Eq. 10), the Lewinnek scan, the optimiser (Eq. 11) and the patient
//! categories (Fig. 14). Expected values are computed by hand in the comments.

use hipspine::implant::geometry::{rotate_z, HEAD_DIAMETER_RANGE_MM};
use hipspine::implant::*;
use hipspine::spine::{LumbarLevel, SpineCondition};
use nalgebra::Vector3;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// asin(12/28) = asin(3/7) = 25.376934°, so 90° − asin(3/7) = 64.623066° (Table 9 implant).
const FREE_ANGLE_DEG: f64 = 64.623066;

/// A simple implant for hand calculations: neck–shaft 135° (neck 45° from the shaft axis), no
/// stem flexion, adduction or anteversion; Table 9 head and neck.
fn plain_implant() -> Implant {
    Implant {
        neck_shaft_angle_rad: 135.0 * DEG,
        stem_flexion_rad: 0.0,
        stem_adduction_rad: 0.0,
        stem_anteversion_rad: 0.0,
        ..Implant::default()
    }
}

/// A motion whose hip flexion goes from `lo_deg` up to `hi_deg` and back to `end_deg` (101
/// samples over 2 s), like a sit-to-stand: sitting, flexing at seat-off, standing.
fn motion(lo_deg: f64, hi_deg: f64, end_deg: f64) -> HipMotion {
    let n = 101;
    let time: Vec<f64> = (0..n).map(|k| 2.0 * k as f64 / (n - 1) as f64).collect();
    let hip: Vec<f64> = (0..n)
        .map(|k| {
            let s = k as f64 / (n - 1) as f64;
            let q = if s < 0.3 { lo_deg + (hi_deg - lo_deg) * (s / 0.3) } else { hi_deg + (end_deg - hi_deg) * ((s - 0.3) / 0.7) };
            q * DEG
        })
        .collect();
    let tilt: Vec<f64> = (0..n).map(|k| (-20.0 + 0.3 * k as f64) * DEG).collect();
    HipMotion::new(time, hip, tilt).unwrap()
}

// ---------------------------------------------------------------- Murray 1993 conversions

#[test]
fn murray_conversions_match_hand_computed_values() {
    // RI 45°, RA 15°: sin OI = cos15·sin45 = 0.965926·0.707107 = 0.683013 → OI = 43.0795°;
    // tan OA = tan15/cos45 = 0.267949/0.707107 = 0.378937 → OA = 20.7536°;
    // cos AI = cos15·cos45 = 0.683013 → AI = 46.9205°; tan AA = tan15/sin45 → AA = 20.7536°.
    let c = CupOrientation::from_degrees(45.0, 15.0);
    let op = c.to_operative();
    let an = c.to_anatomic();
    assert!(close(op.inclination_rad / DEG, 43.0795, 1e-3), "{op:?}");
    assert!(close(op.anteversion_rad / DEG, 20.7536, 1e-3), "{op:?}");
    assert!(close(an.inclination_rad / DEG, 46.9205, 1e-3), "{an:?}");
    assert!(close(an.anteversion_rad / DEG, 20.7536, 1e-3), "{an:?}");
    // The Lewinnek centre RI 40°, RA 15°: OI = asin(0.965926·0.642788) = 38.3808°,
    // OA = atan(0.267949/0.766044) = 19.2790°, AI = acos(0.965926·0.766044) = 42.2735°,
    // AA = atan(0.267949/0.642788) = 22.6291°.
    let c = CupOrientation::from_degrees(40.0, 15.0);
    let (op, an) = (c.to_operative(), c.to_anatomic());
    assert!(close(op.inclination_rad / DEG, 38.3808, 1e-3));
    assert!(close(op.anteversion_rad / DEG, 19.2790, 1e-3));
    assert!(close(an.inclination_rad / DEG, 42.2735, 1e-3));
    assert!(close(an.anteversion_rad / DEG, 22.6291, 1e-3));
    // Murray's ordering for an anteverted cup: radiographic < operative anteversion.
    assert!(c.anteversion_rad < op.anteversion_rad && c.anteversion_rad < an.anteversion_rad);
}

#[test]
fn murray_formulas_agree_with_the_geometric_definitions_of_the_axis() {
    // The closed forms against the definitions read off the axis: sin OI = n_z,
    // tan OA = n_x/n_inf, cos AI = n_inf, tan AA = n_x/n_z.
    for inc in [10.0, 30.0, 42.0, 50.0, 75.0] {
        for ant in [-10.0, 0.0, 5.0, 23.0, 40.0] {
            let c = CupOrientation::from_degrees(inc, ant);
            let n = c.axis();
            let inf = -n.y;
            let op = c.to_operative();
            let an = c.to_anatomic();
            assert!(close(op.inclination_rad, n.z.asin(), 1e-12));
            assert!(close(op.anteversion_rad, n.x.atan2(inf), 1e-12));
            assert!(close(an.inclination_rad, inf.acos(), 1e-12));
            assert!(close(an.anteversion_rad, n.x.atan2(n.z), 1e-12));
        }
    }
}

#[test]
fn murray_conversions_round_trip() {
    for inc in [5.0, 20.0, 40.0, 45.0, 60.0, 85.0] {
        for ant in [-20.0, 0.0, 5.0, 15.0, 25.0, 45.0] {
            let c = CupOrientation::from_degrees(inc, ant);
            for def in [OrientationDefinition::Radiographic, OrientationDefinition::Operative, OrientationDefinition::Anatomic] {
                let back = CupOrientation::from_definition(def, c.in_definition(def));
                assert!(close(back.inclination_rad, c.inclination_rad, 1e-12), "{def:?} {inc} {ant}: {back:?}");
                assert!(close(back.anteversion_rad, c.anteversion_rad, 1e-12), "{def:?} {inc} {ant}: {back:?}");
            }
            let back = CupOrientation::from_axis(&(c.axis() * 3.0)).unwrap();
            assert!(close(back.inclination_rad, c.inclination_rad, 1e-12) && close(back.anteversion_rad, c.anteversion_rad, 1e-12));
        }
    }
    assert!(CupOrientation::from_axis(&Vector3::zeros()).is_none());
}

#[test]
fn cup_axis_points_out_of_the_opening_in_the_pelvis_frame() {
    let a = CupOrientation::from_degrees(0.0, 0.0).axis();
    assert!((a - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15, "RI 0: faces inferiorly");
    let a = CupOrientation::from_degrees(90.0, 0.0).axis();
    assert!((a - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15, "RI 90: faces laterally (+z, right hip)");
    let a = CupOrientation::from_degrees(45.0, 90.0).axis();
    assert!((a - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15, "RA 90: faces anteriorly");
    let a = CupOrientation::from_degrees(42.0, 23.0).axis();
    assert!(close(a.norm(), 1.0, 1e-15));
    // RA is the angle to the coronal (y–z) plane: sin RA = n_x.
    assert!(close(a.x.asin() / DEG, 23.0, 1e-12));
}

// ---------------------------------------------------------------- neck axis and θ_AID

#[test]
fn neck_axis_by_hand() {
    // Neck–shaft 135°, nothing else: e = (0, −cos45°, sin45°), 45° below horizontal laterally.
    let e = plain_implant().neck_axis(0.0);
    let h = 0.5f64.sqrt();
    assert!((e - Vector3::new(0.0, -h, h)).norm() < 1e-15, "{e:?}");
    // Hip flexion 90° turns the inferior component anteriorly: e = (cos45°, 0, sin45°).
    let e = plain_implant().neck_axis(90.0 * DEG);
    assert!((e - Vector3::new(h, 0.0, h)).norm() < 1e-15, "{e:?}");
    // Stem anteversion 15°: the neck's transverse projection is 15° from the coronal plane, the
    // head anterior, so the head → stem axis points 15° posteriorly of lateral.
    let imp = Implant { stem_anteversion_rad: 15.0 * DEG, ..plain_implant() };
    let e = imp.neck_axis(0.0);
    assert!(close((-e.x).atan2(e.z) / DEG, 15.0, 1e-12));
    // Neck–shaft 130° with 5° stem adduction: the coronal angle from vertical is 50° − 5° = 45°.
    let imp = Implant { neck_shaft_angle_rad: 130.0 * DEG, stem_adduction_rad: 5.0 * DEG, ..plain_implant() };
    let e = imp.neck_axis(0.0);
    assert!(close(e.z.atan2(-e.y) / DEG, 45.0, 1e-12));
    // Stem flexion adds to hip flexion.
    let imp = Implant::default();
    let no_flex = Implant { stem_flexion_rad: 0.0, ..Implant::default() };
    assert!((imp.neck_axis(30.0 * DEG) - no_flex.neck_axis(33.0 * DEG)).norm() < 1e-14);
}

#[test]
fn aid_by_hand_for_chosen_neck_and_cup_axes() {
    let imp = plain_implant();
    assert!(close(imp.impingement_free_angle_rad() / DEG, FREE_ANGLE_DEG, 1e-6));
    assert!(close(imp.alpha_rad(), 0.0, 1e-15), "hemispherical cup: α = 0");
    // Cup 45°/0°: n = (0, −cos45, sin45) = e → φ = 0, θ = 64.623066°.
    let c = CupOrientation::from_degrees(45.0, 0.0);
    assert!(close(imp.stem_cup_angle_rad(&c, 0.0), 0.0, 1e-12));
    assert!(close(imp.angular_impingement_distance(&c, 0.0) / DEG, FREE_ANGLE_DEG, 1e-6));
    // Cup 45°/30°: n·e = cos30·(cos²45 + sin²45) = cos30 → φ = 30°, θ = 34.623066°.
    let c = CupOrientation::from_degrees(45.0, 30.0);
    assert!(close(imp.stem_cup_angle_rad(&c, 0.0) / DEG, 30.0, 1e-9));
    assert!(close(imp.angular_impingement_distance(&c, 0.0) / DEG, FREE_ANGLE_DEG - 30.0, 1e-6));
    // Hip flexion 90°, cup 45°/0°: e = (√½, 0, √½), n·e = ½ → φ = 60°, θ = 4.623066°.
    let c = CupOrientation::from_degrees(45.0, 0.0);
    assert!(close(imp.angular_impingement_distance(&c, 90.0 * DEG) / DEG, FREE_ANGLE_DEG - 60.0, 1e-6));
    // A 160° cup removes 10° of cover: θ falls by exactly 10°.
    let shallow = Implant { cup_opening_rad: 160.0 * DEG, ..plain_implant() };
    assert!(close(shallow.angular_impingement_distance(&c, 0.0) / DEG, FREE_ANGLE_DEG - 10.0, 1e-6));
    // A 32 mm head with the 12 mm neck: asin(12/32) = 22.024313°, θ = 67.975687° at φ = 0.
    let big = Implant { head_diameter_mm: 32.0, ..plain_implant() };
    assert!(close(big.angular_impingement_distance(&c, 0.0) / DEG, 90.0 - 22.024313, 1e-5));
}

#[test]
fn aid_at_neutral_posture_for_table9_implant_and_clinical_cup() {
    // Default implant (NSA 130°, stem flexion 3°, adduction 5°, anteversion 15°), hip 0°:
    // e_stem = (−sin50 sin15, −cos50, sin50 cos15) = (−0.198267, −0.642788, 0.739942);
    // R_x(5°): y = −0.704829, z = 0.681104; R_z(3°): x = −0.161107, y = −0.714242.
    // Cup 42°/23°: n = (0.390731, −0.684068, 0.615938).
    // n·e = −0.062949 + 0.488592 + 0.419520 = 0.845163 → φ = 32.3111°, θ = 32.3120°.
    let imp = Implant::default();
    let e = imp.neck_axis(0.0);
    assert!((e - Vector3::new(-0.161107, -0.714242, 0.681104)).norm() < 2e-6, "{e:?}");
    let cup = CupOrientation::from_degrees(42.0, 23.0);
    assert!(close(imp.stem_cup_angle_rad(&cup, 0.0) / DEG, 32.3111, 1e-3));
    assert!(close(imp.angular_impingement_distance(&cup, 0.0) / DEG, 32.3120, 1e-3));
    // At neutral the neck lies posterior of the cup axis (combined anteversion): posterior side.
    assert_eq!(impingement_side(&e, &cup.axis()), ImpingementSide::Posterior);
    // In deep flexion it approaches the anterior rim.
    assert_eq!(impingement_side(&imp.neck_axis(100.0 * DEG), &cup.axis()), ImpingementSide::Anterior);
}

#[test]
fn aid_is_invariant_to_pelvic_tilt() {
    let imp = Implant::default();
    let cup = CupOrientation::from_degrees(42.0, 23.0);
    for q in [-10.0, 0.0, 45.0, 95.0, 120.0] {
        let reference = imp.angular_impingement_distance(&cup, q * DEG);
        for pt in [-30.0, -5.0, 0.0, 12.0, 40.0] {
            let (neck, axis) = imp.global_axes(&cup, q * DEG, pt * DEG);
            // The axes do move with the pelvis …
            assert!((axis - rotate_z(pt * DEG, &cup.axis())).norm() < 1e-15);
            // … but their angle does not.
            assert!(close(imp.angular_impingement_distance_global(&cup, q * DEG, pt * DEG), reference, 1e-13), "q {q} pt {pt}");
            assert!(close(neck.norm(), 1.0, 1e-14));
        }
    }
}

#[test]
fn aid_hip_flexion_derivative_matches_central_differences() {
    let imp = Implant::default();
    let h = 1e-6;
    for (inc, ant) in [(42.0, 23.0), (30.0, 5.0), (50.0, 25.0)] {
        let cup = CupOrientation::from_degrees(inc, ant);
        for q in [-10.0, 0.0, 30.0, 60.0, 95.0, 120.0] {
            let q = q * DEG;
            let fd = (imp.angular_impingement_distance(&cup, q + h) - imp.angular_impingement_distance(&cup, q - h)) / (2.0 * h);
            let d = imp.aid_hip_flexion_derivative(&cup, q).unwrap();
            assert!(close(d, fd, 1e-7), "inc {inc} ant {ant} q {q}: {d} vs {fd}");
        }
    }
    // On the axis the derivative does not exist.
    assert!(plain_implant().aid_hip_flexion_derivative(&CupOrientation::from_degrees(45.0, 0.0), 0.0).is_none());
}

#[test]
fn implant_validation_names_field_and_range() {
    assert!(Implant::default().validate().is_ok());
    let e = Implant { head_diameter_mm: 20.0, ..Implant::default() }.validate().unwrap_err();
    assert_eq!(e.field, "head_diameter_mm");
    assert!(e.to_string().contains(&format!("{}", HEAD_DIAMETER_RANGE_MM.0)) && e.to_string().contains("20"), "{e}");
    let e = Implant { neck_diameter_mm: 28.0, ..Implant::default() }.validate().unwrap_err();
    assert_eq!(e.field, "neck_diameter_mm");
    assert!(e.message.contains("less than head_diameter_mm"), "{e}");
    let e = Implant { neck_diameter_mm: f64::NAN, ..Implant::default() }.validate().unwrap_err();
    assert_eq!(e.field, "neck_diameter_mm");
    for (imp, field) in [
        (Implant { cup_opening_rad: 120.0 * DEG, ..Implant::default() }, "cup_opening_deg"),
        (Implant { neck_shaft_angle_rad: 170.0 * DEG, ..Implant::default() }, "neck_shaft_angle_deg"),
        (Implant { stem_flexion_rad: 20.0 * DEG, ..Implant::default() }, "stem_flexion_deg"),
        (Implant { stem_adduction_rad: -20.0 * DEG, ..Implant::default() }, "stem_adduction_deg"),
        (Implant { stem_anteversion_rad: f64::INFINITY, ..Implant::default() }, "stem_anteversion_deg"),
    ] {
        assert_eq!(imp.validate().unwrap_err().field, field);
    }
    assert_eq!(CupOrientation::from_degrees(95.0, 20.0).validate().unwrap_err().field, "cup_inclination_deg");
    assert_eq!(CupOrientation::from_degrees(40.0, f64::NAN).validate().unwrap_err().field, "cup_anteversion_deg");
}

// ---------------------------------------------------------------- along a motion

#[test]
fn aid_trajectory_minimum_critical_instant_and_sides() {
    let m = motion(90.0, 110.0, 0.0);
    let imp = Implant::default();
    let cup = CupOrientation::from_degrees(42.0, 23.0);
    let tr = aid_trajectory(&imp, &cup, &m).unwrap();
    assert_eq!(tr.aid_rad.len(), m.len());
    for k in 0..m.len() {
        assert!(close(tr.aid_rad[k], imp.angular_impingement_distance(&cup, m.hip_flexion_rad[k]), 1e-14));
    }
    let min = tr.aid_rad.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(tr.minimum.aid_rad, min);
    // Peak flexion (110°, sample 30 = 30 % of motion) is the critical instant, anterior side.
    assert_eq!(tr.minimum.index, 30);
    assert!(close(tr.minimum.percent_of_motion, 30.0, 1e-9));
    assert_eq!(tr.minimum.side, ImpingementSide::Anterior);
    // The posterior minimum is at the end (standing, hip 0°) and equals the neutral AID above.
    let post = tr.posterior_minimum.clone().unwrap();
    assert_eq!(post.index, 100);
    assert!(close(post.aid_rad / DEG, 32.3120, 1e-3));
    assert!(!tr.impinges && tr.minimum.aid_rad > 0.0);
}

#[test]
fn motion_validation_names_the_bad_sample() {
    let e = HipMotion::new(vec![0.0, 1.0], vec![0.0], vec![0.0, 0.0]).unwrap_err();
    assert_eq!(e.field, "hip_flexion_rad");
    assert!(e.message.contains("expected 2") && e.message.contains("got 1"), "{e}");
    let e = HipMotion::from_hip_flexion(vec![0.0, 1.0, 1.0], vec![0.0; 3]).unwrap_err();
    assert_eq!(e.field, "time_s[2]");
    let e = HipMotion::from_hip_flexion(vec![0.0, 1.0], vec![0.0, f64::NAN]).unwrap_err();
    assert_eq!(e.field, "hip_flexion_deg[1]");
    assert!(HipMotion::from_hip_flexion(vec![], vec![]).is_err());
    let single = HipMotion::from_hip_flexion(vec![0.0], vec![0.5]).unwrap();
    let tr = aid_trajectory(&Implant::default(), &CupOrientation::default(), &single).unwrap();
    assert_eq!(tr.minimum.percent_of_motion, 0.0);
}

// ---------------------------------------------------------------- the SPEC's rough check

#[test]
fn rough_check_optimum_near_26_deg_with_min_aid_near_29_deg() {
    // SPEC: stem anteversion 15°, hip flexion 0–95°, βInc 42–45° → βAnt ≈ 26°, min AID ≈ 29°.
    let imp = Implant::default();
    let settings = OptimiserSettings::with_inclination_range_deg(42.0, 45.0);
    let r = optimise_cup(&imp, &motion(60.0, 95.0, 0.0), &settings).unwrap();
    let (ant, aid) = (r.cup.anteversion_deg(), r.min_aid_rad / DEG);
    assert!(close(ant, 26.0, 1.0), "optimal anteversion {ant}");
    assert!(close(aid, 29.0, 1.0), "min AID {aid}");
    // For a sagittal motion θ_AID grows with inclination: the optimum sits on βIncMax.
    assert!(close(r.cup.inclination_deg(), 45.0, 1e-6) && r.inclination_at_bound && !r.anteversion_at_bound);
    // The optimum balances the anterior contact (peak flexion) and the posterior one (standing).
    let (a, p) = (r.trajectory.anterior_minimum.clone().unwrap(), r.trajectory.posterior_minimum.clone().unwrap());
    assert!(close(a.aid_rad, p.aid_rad, 0.01 * DEG), "{a:?} {p:?}");
    assert!(close(a.hip_flexion_rad / DEG, 95.0, 1e-9) && close(p.hip_flexion_rad / DEG, 0.0, 1e-9));

    // Each extra 10° of peak hip flexion moves the optimum up by about 4–5°.
    let r105 = optimise_cup(&imp, &motion(60.0, 105.0, 0.0), &settings).unwrap();
    let r115 = optimise_cup(&imp, &motion(60.0, 115.0, 0.0), &settings).unwrap();
    let d1 = r105.cup.anteversion_deg() - ant;
    let d2 = r115.cup.anteversion_deg() - r105.cup.anteversion_deg();
    eprintln!("rough check: βAnt {ant:.2}°, min AID {aid:.2}°, βInc {:.1}°; +10° peak: +{d1:.2}°, +{d2:.2}°", r.cup.inclination_deg());
    assert!((3.5..=5.5).contains(&d1) && (3.5..=5.5).contains(&d2), "shifts {d1} {d2}");
    assert!(r105.min_aid_rad < r.min_aid_rad && r115.min_aid_rad < r105.min_aid_rad);
}

/// An independent check of the implant geometry and the optimiser: Widmer & Zurfluh 2004 (J Orthop
/// Res 22:815; quoted as "cup radiographic anteversion + 0.7 × stem anteversion = 37.3°" for cup
/// inclination 40–45° by J Orthop Surg Res 2022, doi:10.1186/s13018-022-03112-6) found the cup that
/// gives a target range of motion moves by 0.7° per degree of stem anteversion. Their criteria are
/// a range of motion (flexion ≥ 130°, extension ≥ 40°, rotations), not a sit-to-stand, so the
/// trade between cup and stem is the comparison (0.6–0.95° of cup per degree of stem), and the
/// level is checked only loosely (within 2.5° of 37.3°), on a 0–98° hip (the paper's Table 8):
/// measured 0.79° per degree over stems 10–25°, and cup + 0.7 × stem = 37.5–38.9°.
#[test]
fn the_optimum_trades_cup_against_stem_anteversion_as_widmers_combined_version() {
    let settings = OptimiserSettings::with_inclination_range_deg(40.0, 45.0);
    let m = motion(60.0, 98.0, 0.0);
    let cup = |stem_deg: f64| {
        let imp = Implant { stem_anteversion_rad: stem_deg * DEG, ..Implant::default() };
        optimise_cup(&imp, &m, &settings).unwrap().cup.anteversion_deg()
    };
    let stems = [10.0, 15.0, 20.0, 25.0];
    let cups: Vec<f64> = stems.iter().map(|&s| cup(s)).collect();
    for (s, c) in stems.iter().zip(&cups) {
        eprintln!("stem {s:.0}°: cup {c:.2}°, cup + 0.7 × stem = {:.2}° (Widmer: 37.3°)", c + 0.7 * s);
        assert!(close(c + 0.7 * s, 37.3, 2.5), "stem {s}: combined {}", c + 0.7 * s);
    }
    let slope = (cups[0] - cups[3]) / 15.0;
    eprintln!("cup per degree of stem: {slope:.3}");
    assert!((0.6..=0.95).contains(&slope), "{slope}");
}

// ---------------------------------------------------------------- optimiser

#[test]
fn optimiser_is_not_beaten_by_a_fine_brute_force_grid() {
    let imp = Implant::default();
    let m = motion(85.0, 105.0, -5.0);
    let settings = OptimiserSettings::default();
    let r = optimise_cup(&imp, &m, &settings).unwrap();
    let mut best = f64::NEG_INFINITY;
    for i in 0..=50 {
        for a in 0..=500 {
            let cup = CupOrientation::from_degrees(40.0 + 0.1 * i as f64, 0.1 * a as f64);
            let v = m.hip_flexion_rad.iter().map(|&q| imp.angular_impingement_distance(&cup, q)).fold(f64::INFINITY, f64::min);
            best = best.max(v);
        }
    }
    assert!(r.min_aid_rad >= best - 1e-9, "optimiser {} < brute force {}", r.min_aid_rad / DEG, best / DEG);
    assert!(r.min_aid_rad - best < 0.05 * DEG, "and close to it");
    assert!(r.cup.inclination_rad >= settings.inclination_min_rad && r.cup.inclination_rad <= settings.inclination_max_rad);
}

#[test]
fn optimiser_with_fixed_inclination_and_two_angle_box() {
    let imp = Implant::default();
    let m = motion(80.0, 100.0, 0.0);
    let fixed = optimise_cup(&imp, &m, &OptimiserSettings::with_inclination_range_deg(42.0, 42.0)).unwrap();
    assert!(close(fixed.cup.inclination_deg(), 42.0, 1e-12) && !fixed.inclination_at_bound);
    let eq11 = optimise_cup(&imp, &m, &OptimiserSettings::default()).unwrap();
    let wide = optimise_cup(&imp, &m, &OptimiserSettings::two_angle_clinical_box()).unwrap();
    // A larger box can only do better.
    assert!(wide.min_aid_rad >= eq11.min_aid_rad - 1e-12 && eq11.min_aid_rad >= fixed.min_aid_rad - 1e-12);
    assert!(close(wide.cup.inclination_deg(), 50.0, 1e-6) && wide.inclination_at_bound);
    // Bad settings name the field.
    let bad = OptimiserSettings { inclination_max_rad: 35.0 * DEG, ..OptimiserSettings::default() };
    assert_eq!(optimise_cup(&imp, &m, &bad).unwrap_err().field, "inclination_max_deg");
    let bad = OptimiserSettings { grid_step_rad: 0.0, ..OptimiserSettings::default() };
    assert_eq!(bad.validate().unwrap_err().field, "grid_step_deg");
}

// ---------------------------------------------------------------- Lewinnek scan

#[test]
fn lewinnek_scan_values_minima_and_impinging_orientations() {
    let imp = Implant::default();
    // A deep flexion (to 125°) impinges in part of the zone.
    let m = motion(95.0, 125.0, 0.0);
    let scan = scan_orientations(&imp, &m, &OrientationGrid::default()).unwrap();
    // Lewinnek et al. 1978's safe zone, inclination 40 ± 10°, anteversion 15 ± 10°, at the
    // default 1° step: 21 × 21 orientations from (30°, 5°) to (50°, 25°)
    assert_eq!((scan.anteversion_rad.len(), scan.inclination_rad.len()), (21, 21));
    assert!(close(scan.anteversion_rad[20] / DEG, 25.0, 1e-9) && close(scan.inclination_rad[0] / DEG, 30.0, 1e-9));
    // every orientation's minimum and its instant are those of Eq. (10) at every sample
    for i in 0..21 {
        for j in 0..21 {
            let cup = CupOrientation { inclination_rad: scan.inclination_rad[i], anteversion_rad: scan.anteversion_rad[j] };
            let aid: Vec<f64> = m.hip_flexion_rad.iter().map(|&q| imp.angular_impingement_distance(&cup, q)).collect();
            let k = scan.critical_index[i * 21 + j];
            assert!(close(scan.min_aid(i, j), aid[k], 1e-13) && aid.iter().all(|&a| a >= scan.min_aid(i, j) - 1e-13));
            let tr = aid_trajectory(&imp, &cup, &m).unwrap();
            assert!(close(scan.min_aid(i, j), tr.minimum.aid_rad, 1e-13));
        }
    }
    assert!(!scan.impinging.is_empty(), "deep flexion must impinge somewhere in the zone");
    for o in &scan.impinging {
        assert!(o.critical.aid_rad <= 0.0);
        assert_eq!(o.critical.side, ImpingementSide::Anterior, "flexion impinges anteriorly");
    }
    let count = scan.min_aid_rad.iter().filter(|&&v| v <= 0.0).count();
    assert_eq!(count, scan.impinging.len());
    // The worst orientation is the least anteverted, least inclined corner (5°, 30°).
    assert!(close(scan.worst.cup.anteversion_deg(), 5.0, 1e-9) && close(scan.worst.cup.inclination_deg(), 30.0, 1e-9));
    assert!(scan.best.critical.aid_rad > scan.worst.critical.aid_rad);
    // A mild motion does not impinge anywhere in the zone.
    let calm = scan_orientations(&imp, &motion(60.0, 80.0, 10.0), &OrientationGrid::default()).unwrap();
    assert!(calm.impinging.is_empty());
    // Grid validation.
    let e = scan_orientations(&imp, &m, &OrientationGrid::lewinnek(0.0)).unwrap_err();
    assert_eq!(e.field, "grid_step_deg");
    let e = scan_orientations(&imp, &m, &OrientationGrid::lewinnek(0.05 * DEG)).unwrap_err();
    assert!(e.message.contains("orientations"), "{e}");
    // A step that does not divide the range still ends on the bound.
    let g = OrientationGrid::lewinnek(3.0 * DEG);
    assert!(close(*g.anteversions().last().unwrap() / DEG, 25.0, 1e-9));
}

/// The scan's size; its speed is measured by `hipspine bench` (no timed unit tests: a test's
/// wall time depends on the machine's load, not on the code).
#[test]
fn lewinnek_scan_of_100_samples_by_21_by_21_has_every_value() {
    let imp = Implant::default();
    let n = 100;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.02).collect();
    let hip: Vec<f64> = (0..n).map(|k| (100.0 * (std::f64::consts::PI * k as f64 / (n - 1) as f64).sin()) * DEG).collect();
    let m = HipMotion::from_hip_flexion(time, hip).unwrap();
    let scan = scan_orientations(&imp, &m, &OrientationGrid::default()).unwrap();
    assert_eq!((scan.min_aid_rad.len(), scan.critical_index.len(), scan.instant_min_aid_rad.len()), (21 * 21, 21 * 21, 100));
    assert!(scan.min_aid_rad.iter().chain(&scan.instant_min_aid_rad).all(|v| v.is_finite()));
    let r = optimise_cup(&imp, &m, &OptimiserSettings::default()).unwrap();
    assert!(r.min_aid_rad.is_finite());
}

// ---------------------------------------------------------------- categories (Fig. 14)

#[test]
fn patient_categories_of_fig14() {
    let normal = SpineCondition::default();
    let stiff = SpineCondition { stiffness_factor: 1.5, fused: vec![] };
    let fused = |levels: &[LumbarLevel], k: f64| SpineCondition { stiffness_factor: k, fused: levels.to_vec() };
    use LumbarLevel::*;
    let c = classify_patient(&normal, 20.0 * DEG).unwrap();
    assert!(c.is_normal() && c.label == "N" && !c.sacrum_engaged);
    // ΔSS < 10° makes an unfused spine S_A even at normal stiffness.
    assert_eq!(classify_patient(&normal, 8.0 * DEG).unwrap().label, "S_A");
    assert_eq!(classify_patient(&normal, 10.0 * DEG).unwrap().label, "N");
    assert_eq!(classify_patient(&stiff, 25.0 * DEG).unwrap().label, "S_A");
    let c = classify_patient(&fused(&[S1L5, L5L4, L4L3], 1.0), 3.0 * DEG).unwrap();
    assert_eq!((c.label.as_str(), c.fusion, c.sacrum_engaged, c.fused_level_count), ("S_F3", Some(FusionClass::Long), true, 3));
    assert_eq!(c.label_with_sacrum(), "S_F3 (S1✓)");
    let c = classify_patient(&fused(&[L3L2], 1.0), 12.0 * DEG).unwrap();
    assert_eq!((c.label.as_str(), c.sacrum_engaged), ("S_F1", false));
    assert_eq!(c.label_with_sacrum(), "S_F1 (S1×)");
    // Table 10's labels: S1–L5–L4 (two fused joints, three vertebrae) is a long fusion, S_F3.
    assert_eq!(classify_patient(&fused(&[S1L5, L5L4], 1.0), 5.0 * DEG).unwrap().label, "S_F3");
    assert_eq!(classify_patient(&fused(&[S1L5], 1.0), 5.0 * DEG).unwrap().label, "S_F1");
    assert_eq!(classify_patient(&fused(&[S1L5, L5L4, L4L3], 1.5), 2.0 * DEG).unwrap().label, "S_F3+S_A");
    assert_eq!(classify_patient(&normal, f64::NAN).unwrap_err().field, "delta_sacral_slope_deg");
    assert_eq!(classify_patient(&fused(&[L3L2, L3L2], 1.0), 0.0).unwrap_err().field, "fused_levels[1]");
}

#[test]
fn results_serialise_to_json() {
    let m = motion(80.0, 100.0, 0.0);
    let r = optimise_cup(&Implant::default(), &m, &OptimiserSettings::default()).unwrap();
    let s = serde_json::to_string(&r).unwrap();
    assert!(s.contains("\"min_aid_rad\"") && s.contains("\"side\""));
    let back: CupRecommendation = serde_json::from_str(&s).unwrap();
    assert!(close(back.min_aid_rad, r.min_aid_rad, 1e-12) && back.critical.index == r.critical.index);
    assert_eq!(back.trajectory.side, r.trajectory.side);
    let c = classify_patient(&SpineCondition::default(), 20.0 * DEG).unwrap();
    assert!(serde_json::to_string(&c).unwrap().contains("\"label\":\"N\""));
}

// ---------------------------------------------------------------- CLI (the built binary)

fn hipspine(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().expect("run hipspine")
}

/// Every implant parameter is an option of the cup commands, and the CLI's answer is the
/// library's on the same motion.
#[test]
fn cli_cup_commands_take_every_implant_parameter() {
    // (the library's default settings are the paper's mesh; the CLI's default is converged)
    let out = hipspine(&["aid", "--mesh", "paper", "--stem-anteversion", "25", "--neck-mm", "10", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cli_min = v["min_aid_deg"].as_f64().unwrap();

    let sol = hipspine::sts::SitToStand::new()
        .solve(&hipspine::sts::Scenario::named("normal").unwrap(), &hipspine::sts::StsSettings::default())
        .unwrap();
    let motion = sol.result.hip_motion().unwrap();
    let cup = CupOrientation::from_degrees(42.0, 23.0);
    let custom = Implant { stem_anteversion_rad: 25.0 * DEG, neck_diameter_mm: 10.0, ..Implant::default() };
    let lib_min = aid_trajectory(&custom, &cup, &motion).unwrap().minimum.aid_rad.to_degrees();
    let default_min = aid_trajectory(&Implant::default(), &cup, &motion).unwrap().minimum.aid_rad.to_degrees();
    assert!((cli_min - lib_min).abs() < 1e-6, "CLI {cli_min} vs library {lib_min}");
    // and the output names what it was computed with
    assert_eq!(v["implant"]["stem_anteversion_deg"].as_f64(), Some(25.0));
    assert_eq!(v["implant"]["neck_diameter_mm"].as_f64(), Some(10.0));
    // an option not given is Table 9's (the paper's implant: neck–shaft angle 130°)
    assert_eq!(v["implant"]["neck_shaft_angle_deg"].as_f64(), Some(130.0));
    assert_eq!(v["sitting_knee_deg"].as_f64(), Some(hipspine::sts::DEFAULT_SITTING_KNEE_DEG));
    assert!((cli_min - default_min).abs() > 1.0, "the options changed nothing: {cli_min} vs {default_min}");
}

#[test]
fn cli_implant_options_are_refused_by_name_and_range_before_any_solve() {
    // The accepted ranges are the schema's (tests/schema.rs checks the wording against a range
    // of its own); what this test adds is that each command refuses them, before any solve.
    use hipspine::planner::schema::{InputSchema, Range};
    let schema = InputSchema::current();
    let defaults = |other: &str| schema.field(other).map(|f| f.default);
    // the error `--flag text` gives, as the schema words it (the other field at `other`)
    let refusal = |name: &str, text: &str, other: &dyn Fn(&str) -> Option<f64>| -> String {
        let f = schema.field(name).unwrap();
        f.parse_cli(text, &schema, other).unwrap_err()
    };
    // a value above a field's top
    let above = |name: &str| match schema.field(name).unwrap().range {
        Range::Closed { max, .. } => format!("{}", max + 10.0),
        Range::BelowField { .. } => unreachable!(),
    };
    let head = schema.field("head_diameter_mm").unwrap().default;
    let thick_neck = format!("{}", head + 2.0);
    let (stem, head_big, knee) = (above("stem_anteversion_deg"), above("head_diameter_mm"), above("sitting_knee_deg"));
    let bigger_head = |_: &str| Some(head + 4.0);
    let bigger_head_text = format!("{}", head + 4.0);
    for (args, want) in [
        (vec!["aid", "--neck-mm", thick_neck.as_str()], refusal("neck_diameter_mm", &thick_neck, &defaults)),
        (vec!["aid", "--head-mm", bigger_head_text.as_str(), "--neck-mm", "-1"], refusal("neck_diameter_mm", "-1", &bigger_head)),
        (vec!["optimize-cup", "--stem-anteversion", stem.as_str()], refusal("stem_anteversion_deg", &stem, &defaults)),
        (vec!["lewinnek", "--cup-opening", "abc"], refusal("cup_opening_deg", "abc", &defaults)),
        (vec!["table10", "--head-mm", head_big.as_str()], refusal("head_diameter_mm", &head_big, &defaults)),
        (vec!["table10", "--sitting-knee", knee.as_str()], refusal("sitting_knee_deg", &knee, &defaults)),
        (vec!["aid", "--stem-antversion", "20"], "unknown option `--stem-antversion`".to_string()),
    ] {
        // no timing (a loaded machine would fail it): each command parses all its options into
        // a validated request before it solves, and a refusal prints nothing on stdout
        let out = hipspine(&args);
        assert!(!out.status.success(), "{args:?} must fail");
        let e = String::from_utf8(out.stderr).unwrap();
        assert!(e.contains(&want), "{args:?}: {e}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn cli_options_given_twice_without_a_value_or_unknown_are_refused_by_name() {
    for (args, want) in [
        // the last one must not win silently
        (vec!["aid", "--inclination", "42", "--inclination", "60"], "`--inclination` is given twice"),
        (vec!["aid", "--json", "--json"], "`--json` is given twice"),
        // a switch with a value would otherwise be read as the switch, or ignored
        (vec!["aid", "--json=false"], "`--json` takes no value"),
        // a typo of a switch is an unknown option, not an option waiting for its value
        (vec!["aid", "--jsn"], "unknown option `--jsn`"),
        (vec!["model", "--csv"], "unknown option `--csv`"),
        // an option of the command without its value, at the end or before another option
        (vec!["aid", "--inclination"], "`--inclination` needs a value"),
        (vec!["aid", "--inclination", "--json"], "`--inclination` needs a value"),
        (vec!["compare", "--measured"], "`--measured` needs a value"),
        // accepted and ignored before
        (vec!["convergence", "--grid", "30"], "`--grid` is not an option of convergence"),
        (vec!["convergence", "--grids", "10,500"], "`--grids`: `500` is not a number of segments between 8 and 200"),
        (vec!["bench", "--detail", "--json"], "`--detail` prints text reports"),
        // the pair is wrong, not the upper end
        (vec!["optimize-cup", "--inclination-range", "45,40"], "`--inclination-range` is `LO,HI` with LO ≤ HI, got 45,40"),
    ] {
        let out = hipspine(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?} must fail as bad input");
        let e = String::from_utf8(out.stderr).unwrap();
        assert!(e.contains(want), "{args:?}: {e}");
        assert!(out.stdout.is_empty());
    }
    // a negative value is a value, not an option
    let out = hipspine(&["optimize-cup", "--stem-anteversion", "-5", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // a fractional Lewinnek step labels its grid with the decimal (two columns read "6" before)
    // and its JSON grid is as the step made it (30, not 29.999999999999996)
    let out = hipspine(&["lewinnek", "--step", "0.7"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let header = text.lines().find(|l| l.contains("inc \\ ant")).unwrap();
    assert!(header.contains(" 5.7 ") && header.contains(" 6.4 "), "{header}");
    let out = hipspine(&["lewinnek", "--step", "0.7", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["inclination_deg"][0].as_f64(), Some(30.0));
    assert_eq!(v["anteversion_deg"][1].as_f64(), Some(5.7));
}

#[test]
fn cli_help_after_a_command_prints_the_help() {
    let out = hipspine(&["optimize-cup", "--help"]);
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(s.contains("--stem-anteversion") && s.contains("--sitting-knee"), "{s}");
    // an unknown command is still reported as such
    let out = hipspine(&["optimise-cup", "--help"]);
    assert!(!out.status.success());
    assert!(String::from_utf8(out.stderr).unwrap().contains("unknown command `optimise-cup`"));
}

/// `hipspine lewinnek | head -3` must end quietly when `head` closes the pipe, not panic.
#[cfg(unix)]
#[test]
fn cli_output_into_a_closed_pipe_ends_without_a_panic() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_hipspine"))
        .args(["lewinnek", "--grid", "10", "--step", "0.2", "--json"]) // 101 × 101 cups: far more than a pipe buffer
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.as_mut().unwrap().read_exact(&mut first).unwrap();
    drop(child.stdout.take()); // close the reading end, as `head` does
    let out = child.wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!e.contains("panicked"), "{e}");
}
