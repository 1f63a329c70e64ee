//! The placement-error analysis of one plan, in degrees (what the CLI and the page show): the
//! nominal (Eq. 11) and the robust cup side by side with what each risks under the technique,
//! how far apart they are, their combined anteversion, and a femur-first table (the recommended
//! cup for each achieved stem anteversion).

use super::geometry::{Implant, STEM_ANTEVERSION_RANGE_DEG};
use super::motion::HipMotion;
use super::optimise::{optimise_cup, OptimiserSettings};
use super::orientation::CupOrientation;
use super::placement::{combined_anteversion, CombinedAnteversion, PlacementError, Technique};
use super::risk::{PlacementRisk, RiskEngine};
use crate::error::InputError;

/// The stems of the femur-first table (deg): 0–30° in 5° steps (the usual range of cementless
/// stems, Worlicek et al. 2016: −20.7…21.5° about the native version), clipped to the accepted
/// stem range.
pub const FEMUR_FIRST_STEMS_DEG: [f64; 7] = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0];

/// What the user asks: a technique, its (possibly edited) error, and the percentile.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementRequest {
    pub technique: Technique,
    pub error: PlacementError,
    /// The percentile of the min-AID distribution the margin is reported at (%).
    pub percentile_pct: f64,
}

impl Default for PlacementRequest {
    /// Freehand, its preset, the 5th percentile.
    fn default() -> Self {
        PlacementRequest {
            technique: Technique::Freehand,
            error: Technique::Freehand.preset(),
            percentile_pct: super::placement::DEFAULT_PERCENTILE_PCT,
        }
    }
}

impl PlacementRequest {
    /// A technique's preset with the default percentile.
    pub fn preset(technique: Technique) -> Self {
        PlacementRequest { technique, error: technique.preset(), ..Default::default() }
    }

    pub fn validate(&self) -> Result<(), InputError> {
        self.error.validate()?;
        super::placement::validate_percentile(self.percentile_pct)
    }
}

/// One planned cup and what it risks, in degrees.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CupRisk {
    pub inclination_deg: f64,
    pub anteversion_deg: f64,
    /// P(min AID ≤ 0) under the technique, 0–1.
    pub impingement_probability: f64,
    /// Stated error of the probability.
    pub probability_error: f64,
    /// The min AID (deg) that `percentile_pct` % of placements fall below.
    pub margin_deg: f64,
    pub combined: CombinedAnteversion,
}

fn cup_risk(cup: &CupOrientation, risk: &PlacementRisk, stem_deg: f64) -> CupRisk {
    CupRisk {
        inclination_deg: cup.inclination_deg(),
        anteversion_deg: cup.anteversion_deg(),
        impingement_probability: risk.probability,
        probability_error: risk.probability_error,
        margin_deg: risk.margin_rad.to_degrees(),
        combined: combined_anteversion(cup.anteversion_deg(), stem_deg),
    }
}

/// A femur-first row: the stem as achieved (no stem error), the cup Eq. (11) recommends for it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FemurFirstRow {
    pub stem_anteversion_deg: f64,
    /// Eq. (11) with this stem, in the request's inclination range.
    pub cup_inclination_deg: f64,
    pub cup_anteversion_deg: f64,
    pub min_aid_deg: f64,
    /// P(impingement) of that cup under the technique's cup error (stem known: SD 0).
    pub impingement_probability: f64,
    /// Widmer & Zurfluh's cup for this stem, 37.3° − 0.7 × stem, for comparison.
    pub widmer_cup_anteversion_deg: f64,
}

/// Everything about placement error for one plan.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlacementAnalysis {
    pub technique: Technique,
    pub error: PlacementError,
    pub percentile_pct: f64,
    /// Eq. (11)'s cup (max–min AID) and its risk under the technique.
    pub nominal: CupRisk,
    /// The cup minimising P(impingement) in the same box, ties broken by the margin.
    pub robust: CupRisk,
    pub robust_tie_broken_by_margin: bool,
    pub robust_at_bound: bool,
    /// Angle between the nominal and the robust cup axes (deg).
    pub distance_deg: f64,
    /// The manual cup's risk (if a manual cup was given).
    pub manual: Option<CupRisk>,
    /// The recommended cup for each achieved stem (femur first).
    pub femur_first: Vec<FemurFirstRow>,
}

/// The placement-error analysis: nominal and robust cups over `settings`' box (Eq. 11's), the
/// manual cup's risk, and the femur-first table.
pub fn analyse_placement(
    implant: &Implant,
    motion: &HipMotion,
    settings: &OptimiserSettings,
    manual: Option<&CupOrientation>,
    request: &PlacementRequest,
) -> Result<PlacementAnalysis, InputError> {
    request.validate()?;
    let mut engine = RiskEngine::new(implant, motion, &request.error)?;
    analyse_placement_with(&mut engine, (implant, motion), (settings, manual, request))
}

/// [`analyse_placement`] on an engine built for `implant`, `motion` and `request.error` (the
/// placement view shares it with the probability map).
pub fn analyse_placement_with(
    engine: &mut RiskEngine,
    (implant, motion): (&Implant, &HipMotion),
    (settings, manual, request): (&OptimiserSettings, Option<&CupOrientation>, &PlacementRequest),
) -> Result<PlacementAnalysis, InputError> {
    request.validate()?;
    if engine.error() != &request.error {
        return Err(InputError::new("placement", "the risk engine was built for another placement error"));
    }
    let e = &request.error;
    let q = request.percentile_pct;
    let stem_deg = implant.stem_anteversion_rad.to_degrees();
    let rec = optimise_cup(implant, motion, settings)?;
    let nominal_risk = engine.risk(&rec.cup, q)?;
    let robust = engine.robust_cup(settings, &rec, q)?;
    let manual = match manual {
        Some(cup) => Some(cup_risk(cup, &engine.risk(cup, q)?, stem_deg)),
        None => None,
    };
    let distance_deg = super::geometry::angle_between(&rec.cup.axis(), &robust.cup.axis()).to_degrees();
    let known_stem = PlacementError { sd_stem_deg: 0.0, ..e.clone() };
    let mut femur_first = Vec::new();
    for &s in FEMUR_FIRST_STEMS_DEG.iter().filter(|s| (STEM_ANTEVERSION_RANGE_DEG.0..=STEM_ANTEVERSION_RANGE_DEG.1).contains(*s)) {
        let with_stem = Implant { stem_anteversion_rad: s.to_radians(), ..implant.clone() };
        let r = optimise_cup(&with_stem, motion, settings)?;
        // the probability only (no margin, no stated error): seven rows stay cheap
        let probability = super::risk::probability_map(&with_stem, motion, &known_stem, &[r.cup.inclination_rad], &[r.cup.anteversion_rad])?[0];
        femur_first.push(FemurFirstRow {
            stem_anteversion_deg: s,
            cup_inclination_deg: r.cup.inclination_deg(),
            cup_anteversion_deg: r.cup.anteversion_deg(),
            min_aid_deg: r.min_aid_rad.to_degrees(),
            impingement_probability: probability,
            widmer_cup_anteversion_deg: super::placement::WIDMER_TARGET_DEG - super::placement::WIDMER_STEM_FACTOR * s,
        });
    }
    Ok(PlacementAnalysis {
        technique: request.technique,
        error: e.clone(),
        percentile_pct: q,
        nominal: cup_risk(&rec.cup, &nominal_risk, stem_deg),
        robust: cup_risk(&robust.cup, &robust.risk, stem_deg),
        robust_tie_broken_by_margin: robust.tie_broken_by_margin,
        robust_at_bound: robust.inclination_at_bound || robust.anteversion_at_bound,
        distance_deg,
        manual,
        femur_first,
    })
}

/// The card's sentence: "with freehand placement this cup impinges in N % of placements; the
/// robust cup X°/Y° in M %".
pub fn risk_sentence(a: &PlacementAnalysis) -> String {
    let pct = |p: f64| {
        let v = 100.0 * p;
        if v > 0.0 && v < 0.1 {
            "under 0.1".to_string()
        } else {
            format!("{v:.1}")
        }
    };
    let how = match a.technique {
        Technique::Freehand => "freehand placement".to_string(),
        Technique::Navigation => "imageless navigation".to_string(),
        Technique::Robotic => "robotic placement".to_string(),
        Technique::Custom => "the entered placement error".to_string(),
    };
    format!(
        "With {how} this cup impinges in {} % of placements; the robust cup {:.1}°/{:.1}° in {} %.",
        pct(a.nominal.impingement_probability),
        a.robust.inclination_deg,
        a.robust.anteversion_deg,
        pct(a.robust.impingement_probability)
    )
}
