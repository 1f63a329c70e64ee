//! What the page shows about placement error for one plan: the analysis of
//! [`crate::implant::uncertainty`], the card's sentence, and the minimum-AID map with the
//! contours of P(impingement) and the nominal and robust cups marked. Computed after the motion
//! (the page asks for it once the plan is drawn), from the motion and the map of that plan.

use crate::error::InputError;
use crate::implant::uncertainty::{analyse_placement_with, risk_sentence, PlacementAnalysis, PlacementRequest};
use crate::implant::{CupOrientation, HipMotion, Implant, OptimiserSettings, RiskEngine};
use crate::plot::{AidMapPlot, CupOrientation as PlotCup, ProbabilityContours, DEFAULT_PROBABILITY_LEVELS};

/// The placement panel: numbers, words and the map to draw.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PlacementView {
    pub analysis: PlacementAnalysis,
    /// "With freehand placement this cup impinges in N % of placements; the robust cup X°/Y° in M %."
    pub sentence: String,
    /// The combined anteversion of the recommended cup in words, with its zone.
    pub combined_sentence: String,
    /// The map of the plan with the probability contours and the robust cup added.
    pub map: AidMapPlot,
}

/// The placement view: `map` is the plan's minimum-AID map (its grid is reused for the
/// probability), `settings` Eq. (11)'s box, `manual` the surgeon's cup.
pub fn placement_view(
    implant: &Implant,
    motion: &HipMotion,
    settings: &OptimiserSettings,
    manual: &CupOrientation,
    map: &AidMapPlot,
    request: &PlacementRequest,
) -> Result<PlacementView, InputError> {
    request.validate()?;
    // one engine: the map's lines serve the robust search and the reported risks
    let mut engine = RiskEngine::new(implant, motion, &request.error)?;
    let rad = |v: &[f64]| v.iter().map(|d| d.to_radians()).collect::<Vec<f64>>();
    let probability = engine.probability_map(&rad(&map.inclination_deg), &rad(&map.anteversion_deg));
    let analysis = analyse_placement_with(&mut engine, (implant, motion), (settings, Some(manual), request))?;
    let mut plot = map.clone();
    plot.probability = Some(ProbabilityContours {
        label: request.technique.name().to_string(),
        probability,
        levels: DEFAULT_PROBABILITY_LEVELS.to_vec(),
    });
    plot.robust = Some(PlotCup { inclination_deg: analysis.robust.inclination_deg, anteversion_deg: analysis.robust.anteversion_deg });
    let c = &analysis.nominal.combined;
    let combined_sentence = format!(
        "Combined anteversion of the recommended cup: {:.1}° cup + {:.1}° stem = {:.1}°, {} Dorr's 25–45° zone; cup + 0.7 × stem = {:.1}° (Widmer: 37.3°).",
        c.cup_anteversion_deg,
        c.stem_anteversion_deg,
        c.combined_deg,
        if c.in_dorr_zone { "inside" } else { "outside" },
        c.widmer_deg
    );
    Ok(PlacementView { sentence: risk_sentence(&analysis), combined_sentence, analysis, map: plot })
}
