//! Bad input at every public entry point the page or the CLI reaches: random and malformed values
//! never panic, never give NaN, and every rejection names its field.
#![cfg(not(target_arch = "wasm32"))]

use hipspine::model::{Model, Patient, HEIGHT_RANGE_CM, MASS_RANGE_KG};
use hipspine::planner::{analyse_cup, CupRequest, ImplantInput};
use hipspine::spine::{fsu, SpineCondition, STIFFNESS_RANGE};
use hipspine::implant::HipMotion;
use proptest::prelude::*;

/// Any f64 a user or JavaScript can send: ordinary, extreme, NaN, infinities, zero, negative.
fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -500.0..500.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(1e308),
        1 => Just(-1e-308),
    ]
}

/// Mostly valid values for a field accepting [lo, hi], and the rest anything at all.
fn near(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![6 => lo..=hi, 1 => any_number()]
}

fn motion() -> HipMotion {
    let n = 41;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.04).collect();
    let hip: Vec<f64> = (0..n).map(|k| (95.0 * (1.0 - k as f64 / (n - 1) as f64)).to_radians()).collect();
    HipMotion::from_hip_flexion(t, hip).unwrap()
}

const CUP_FIELDS: [&str; 12] = [
    "head_diameter_mm",
    "neck_diameter_mm",
    "cup_opening_deg",
    "neck_shaft_angle_deg",
    "stem_flexion_deg",
    "stem_adduction_deg",
    "stem_anteversion_deg",
    "cup_inclination_deg",
    "cup_anteversion_deg",
    "inclination_min_deg",
    "inclination_max_deg",
    "inclination_range",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn cup_analysis_never_panics_and_never_returns_nan(
        head in near(22.0, 40.0), neck in near(5.0, 20.0), opening in near(140.0, 200.0), shaft in near(110.0, 150.0),
        sflex in near(-15.0, 15.0), sadd in near(-15.0, 15.0), sant in near(-30.0, 45.0),
        inc in near(0.0, 90.0), ant in near(-45.0, 70.0), lo in near(30.0, 45.0), hi in near(40.0, 55.0),
    ) {
        let req = CupRequest {
            implant: ImplantInput {
                head_diameter_mm: head, neck_diameter_mm: neck, cup_opening_deg: opening,
                neck_shaft_angle_deg: shaft, stem_flexion_deg: sflex, stem_adduction_deg: sadd,
                stem_anteversion_deg: sant,
            },
            cup_inclination_deg: inc, cup_anteversion_deg: ant, inclination_min_deg: lo, inclination_max_deg: hi,
        };
        match analyse_cup(&req, &motion()) {
            Ok(a) => {
                for v in [a.recommended.min_aid_deg, a.manual.min_aid_deg, a.clinical.min_aid_deg, a.two_angle.min_aid_deg] {
                    prop_assert!(v.is_finite());
                }
                prop_assert!(a.map.min_aid_deg.iter().all(|v| v.is_finite()));
                prop_assert!(a.recommended.aid_deg.iter().all(|v| v.is_finite()));
            }
            Err(e) => {
                prop_assert!(CUP_FIELDS.contains(&e.field.as_str()), "unexpected field {}", e.field);
                prop_assert!(e.to_string().contains("got") || e.to_string().contains("must"), "{e}");
            }
        }
    }

    // The ranges come from the constants the core validates with (their reasons are beside
    // them); what is tested is that the accepted values are exactly those and give finite models.
    #[test]
    fn patients_outside_the_range_are_rejected_by_name(h in near(HEIGHT_RANGE_CM.0, HEIGHT_RANGE_CM.1), m in near(MASS_RANGE_KG.0, MASS_RANGE_KG.1)) {
        let p = Patient { height_cm: h, mass_kg: m };
        match Model::new(&p, &SpineCondition::default()) {
            Ok(model) => {
                prop_assert!((HEIGHT_RANGE_CM.0..=HEIGHT_RANGE_CM.1).contains(&h) && (MASS_RANGE_KG.0..=MASS_RANGE_KG.1).contains(&m));
                prop_assert!((model.total_mass_kg() - m).abs() < 1e-9 * m, "the model keeps the mass entered");
                prop_assert!(model.segments.iter().all(|s| s.mass_kg > 0.0 && s.length_m() > 0.0));
            }
            Err(e) => prop_assert!(e.field.contains("height") || e.field.contains("mass"), "{e}"),
        }
    }

    #[test]
    fn spine_unit_accepts_only_the_stiffness_range(k in near(STIFFNESS_RANGE.0, STIFFNESS_RANGE.1)) {
        match fsu::table7(k) {
            Ok(t) => {
                prop_assert!((STIFFNESS_RANGE.0..=STIFFNESS_RANGE.1).contains(&k));
                prop_assert!(t.rows.iter().all(|r| r.ours_deg.is_finite() && r.ours_deg > 0.0));
            }
            Err(e) => prop_assert!(e.to_string().contains("stiffness"), "{e}"),
        }
    }
}

#[test]
fn cup_request_json_with_unknown_or_missing_fields_is_rejected() {
    let good = serde_json::to_value(CupRequest::default()).unwrap();
    let mut extra = good.clone();
    extra["implant"]["head_size"] = serde_json::json!(28);
    let e = serde_json::from_value::<CupRequest>(extra).unwrap_err().to_string();
    assert!(e.contains("head_size"), "{e}");
    let mut missing = good.clone();
    missing.as_object_mut().unwrap().remove("cup_anteversion_deg");
    let e = serde_json::from_value::<CupRequest>(missing).unwrap_err().to_string();
    assert!(e.contains("cup_anteversion_deg"), "{e}");
    let mut wrong_type = good;
    wrong_type["cup_inclination_deg"] = serde_json::json!("forty");
    assert!(serde_json::from_value::<CupRequest>(wrong_type).is_err());
}
