//! The radiograph inputs of the schema (issue #14): the patient's spinopelvic parameters as
//! measured on a standing and a relaxed-seated lateral radiograph, and the pelvic tilt of the
//! operating-table or navigation reference. Every one is optional (absent: not measured); its
//! `default` is the model's own value, what the plan uses when the field is left empty (read
//! off the default model's postures, `radiograph::model_parameters`, so it is never typed twice).
//!
//! The ranges refuse only impossible values: they are wider than the asymptomatic and the THA
//! cohorts' spans (Mac-Thiong et al. 2011: PI mean ± 2 SD 32–74°, PT 0–27°; Endo et al. 2012 and
//! Ochi et al. 2016 seated values lie well inside). PI, the standing PT and the standing LL are the
//! model's own ranges (`model::SpinopelvicShape`); the others are written here, once.
//! Signs and landmarks: docs/conventions.md (and `crate::radiograph`).

use super::schema::{Field, Range};
use crate::model::{Model, PELVIC_INCIDENCE_RANGE_DEG, STANDING_LORDOSIS_RANGE_DEG, STANDING_PELVIC_TILT_RANGE_DEG};
use crate::radiograph::{model_parameters, CLOSURE_TOLERANCE_DEG};
use crate::sts::StsSettings;

/// Where the radiographs sit in a [`super::PlanRequest`] (its `radiographs` object), and the
/// page section that shows them.
pub const RADIOGRAPHS: &str = "radiographs";

/// Sacral slope standing (deg): the S1 endplate from facing down-forward to far steeper than any
/// reported standing slope.
const SS_STANDING_RANGE_DEG: (f64, f64) = (-10.0, 80.0);
/// Seated: the sacrum may tilt back past horizontal (negative SS) in a slumped sitting posture.
const SS_SITTING_RANGE_DEG: (f64, f64) = (-30.0, 80.0);
const PT_SITTING_RANGE_DEG: (f64, f64) = (-10.0, 70.0);
/// Seated LL may be kyphotic (negative) in a slumped posture.
const LL_SITTING_RANGE_DEG: (f64, f64) = (-40.0, 100.0);
/// The pelvic–femoral angle seated: from a deeply flexed hip to a straight one.
const PFA_SITTING_RANGE_DEG: (f64, f64) = (60.0, 180.0);
/// The table's or the navigation reference's pelvic tilt (PT convention).
const REFERENCE_TILT_RANGE_DEG: (f64, f64) = (-40.0, 60.0);

/// The radiograph fields, in the page's order.
pub(super) fn radiograph_fields() -> Vec<Field> {
    let p = model_parameters(&Model::default_patient(), &StsSettings::default());
    // as a user would type it: 39.5, not 39.50000000000001
    let typed = |v: f64| (v * 1e9).round() / 1e9;
    let f = |name, flag, range: (f64, f64), default: f64, label, help: &str| Field {
        optional: true,
        help: help.to_string(),
        ..Field::number(name, RADIOGRAPHS, RADIOGRAPHS, flag, "deg", Range::Closed { min: range.0, max: range.1 }, typed(default), 0.1, label)
    };
    vec![
        Field {
            help: format!(
                "The angle between the S1 endplate's normal at its midpoint and the line from the hip axis to that midpoint; a shape, the same standing and seated. PI = PT + SS: with all three entered they must agree within {CLOSURE_TOLERANCE_DEG}°."
            ),
            ..f("pi_deg", "pi", PELVIC_INCIDENCE_RANGE_DEG, p.pi_deg, "Pelvic incidence PI (°)", "")
        },
        f("ss_standing_deg", "ss-standing", SS_STANDING_RANGE_DEG, p.ss_standing_deg, "Sacral slope SS, standing (°)", "The S1 endplate against the horizontal."),
        f(
            "pt_standing_deg",
            "pt-standing",
            STANDING_PELVIC_TILT_RANGE_DEG,
            p.pt_standing_deg,
            "Pelvic tilt PT, standing (°)",
            "The line hip axis → S1 endplate midpoint against the vertical, posterior tilt positive: the frame of the radiographic cup angles.",
        ),
        f("ll_standing_deg", "ll-standing", STANDING_LORDOSIS_RANGE_DEG, p.ll_standing_deg, "Lumbar lordosis LL L1–S1, standing (°)", "Cobb angle between the upper endplates of L1 and S1."),
        f("ss_sitting_deg", "ss-sitting", SS_SITTING_RANGE_DEG, p.ss_sitting_deg, "Sacral slope SS, seated (°)", "Relaxed-seated radiograph."),
        f("pt_sitting_deg", "pt-sitting", PT_SITTING_RANGE_DEG, p.pt_sitting_deg, "Pelvic tilt PT, seated (°)", ""),
        f(
            "ll_sitting_deg",
            "ll-sitting",
            LL_SITTING_RANGE_DEG,
            p.ll_sitting_deg,
            "Lumbar lordosis LL, seated (°)",
            "With the standing LL, the spine's stiffness is fitted to the change ΔLL (else to ΔSS, which the hip's flexion also moves).",
        ),
        f(
            "pfa_sitting_deg",
            "pfa-sitting",
            PFA_SITTING_RANGE_DEG,
            p.pfa_sitting_deg,
            "Pelvic–femoral angle, seated (°)",
            "At the hip axis, between the line to the S1 midpoint and the femoral shaft: it sets the seat.",
        ),
        f(
            "reference_tilt_deg",
            "reference-tilt",
            REFERENCE_TILT_RANGE_DEG,
            p.pt_standing_deg,
            "Reference pelvic tilt: table or navigation (°)",
            "The pelvic tilt (PT convention) of the operating-table or navigation reference: the cup target is also given in that frame. Empty: the standing pelvis.",
        ),
    ]
}
