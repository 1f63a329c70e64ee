//! The cup analysis of one motion (paper §3.4–3.5): θ_AID over the motion for the recommended,
//! the manual and the clinical orientation (Fig. 13), the minimum-AID map over inclination ×
//! anteversion with the Lewinnek zone (Fig. 11–12) and the optimum of Eq. (11).

use super::request::{CupRequest, CLINICAL_ANTEVERSION_DEG, CLINICAL_INCLINATION_DEG};
use crate::error::InputError;
use crate::implant::geometry::STEM_ANTEVERSION_RANGE_DEG;
use crate::implant::{
    aid_trajectory, optimise_cup, scan_orientations, AidMap, CupAnalysis, CupOrientation, HipMotion, Implant,
    LewinnekSummary, OptimiserSettings, OrientationGrid, OrientationResult, StemAlternative,
};

/// The map spans a wider box than the Lewinnek zone so the optimum is visible beside it.
pub const MAP_INCLINATION_RANGE_DEG: (f64, f64) = (20.0, 60.0);
pub const MAP_ANTEVERSION_RANGE_DEG: (f64, f64) = crate::implant::optimise::ANTEVERSION_SEARCH_RANGE_DEG;
pub const MAP_STEP_DEG: f64 = 1.0;

/// The grid of the minimum-AID map: [`MAP_INCLINATION_RANGE_DEG`] × [`MAP_ANTEVERSION_RANGE_DEG`]
/// at [`MAP_STEP_DEG`].
pub fn map_grid() -> OrientationGrid {
    OrientationGrid {
        anteversion_min_rad: MAP_ANTEVERSION_RANGE_DEG.0.to_radians(),
        anteversion_max_rad: MAP_ANTEVERSION_RANGE_DEG.1.to_radians(),
        inclination_min_rad: MAP_INCLINATION_RANGE_DEG.0.to_radians(),
        inclination_max_rad: MAP_INCLINATION_RANGE_DEG.1.to_radians(),
        step_rad: MAP_STEP_DEG.to_radians(),
    }
}

/// A scan's minimum AID in degrees, row-major by anteversion (the map's layout).
pub fn aid_map(scan: &crate::implant::OrientationScan) -> AidMap {
    let (ni, nj) = (scan.inclination_rad.len(), scan.anteversion_rad.len());
    let mut min_aid_deg = vec![0.0; ni * nj];
    for j in 0..nj {
        for i in 0..ni {
            min_aid_deg[j * ni + i] = scan.min_aid(i, j).to_degrees();
        }
    }
    AidMap {
        inclination_deg: scan.inclination_rad.iter().map(|r| r.to_degrees()).collect(),
        anteversion_deg: scan.anteversion_rad.iter().map(|r| r.to_degrees()).collect(),
        min_aid_deg,
    }
}

/// How far either side of the entered stem anteversion the page shows the recommendation (°).
pub const STEM_SENSITIVITY_STEP_DEG: f64 = 5.0;

/// The cup analysis of `request` over `motion` (validated first: errors name the field).
pub fn analyse_cup(request: &CupRequest, motion: &HipMotion) -> Result<CupAnalysis, InputError> {
    request.validate()?;
    let implant = request.implant.to_implant()?;
    let rec = optimise_cup(&implant, motion, &request.optimiser_settings())?;
    let two = optimise_cup(&implant, motion, &OptimiserSettings::two_angle_clinical_box())?;
    let manual = aid_trajectory(&implant, &request.manual_cup(), motion)?;
    let clinical =
        aid_trajectory(&implant, &CupOrientation::from_degrees(CLINICAL_INCLINATION_DEG, CLINICAL_ANTEVERSION_DEG), motion)?;

    let zone = scan_orientations(&implant, motion, &OrientationGrid::lewinnek(1f64.to_radians()))?;
    let lewinnek = LewinnekSummary {
        orientations: zone.min_aid_rad.len(),
        impinging: zone.impinging.len(),
        worst_inclination_deg: zone.worst.cup.inclination_deg(),
        worst_anteversion_deg: zone.worst.cup.anteversion_deg(),
        worst_min_aid_deg: zone.worst.critical.aid_rad.to_degrees(),
        worst_critical_percent: zone.worst.critical.percent_of_motion,
    };

    let map = aid_map(&scan_orientations(&implant, motion, &map_grid())?);
    let mut stem_alternatives = Vec::new();
    for step in [-STEM_SENSITIVITY_STEP_DEG, STEM_SENSITIVITY_STEP_DEG] {
        let stem_deg = request.implant.stem_anteversion_deg + step;
        if !(STEM_ANTEVERSION_RANGE_DEG.0..=STEM_ANTEVERSION_RANGE_DEG.1).contains(&stem_deg) {
            continue;
        }
        let other = Implant { stem_anteversion_rad: stem_deg.to_radians(), ..implant.clone() };
        let r = optimise_cup(&other, motion, &request.optimiser_settings())?;
        stem_alternatives.push(StemAlternative {
            stem_anteversion_deg: stem_deg,
            recommended_anteversion_deg: r.cup.anteversion_deg(),
            min_aid_deg: r.min_aid_rad.to_degrees(),
        });
    }
    Ok(CupAnalysis {
        recommended: OrientationResult::from_trajectory(&rec.trajectory),
        recommended_at_bound: rec.anteversion_at_bound,
        two_angle: OrientationResult::from_trajectory(&two.trajectory),
        manual: OrientationResult {
            // Report the orientation exactly as entered (no degree → radian → degree round trip).
            inclination_deg: request.cup_inclination_deg,
            anteversion_deg: request.cup_anteversion_deg,
            ..OrientationResult::from_trajectory(&manual)
        },
        clinical: OrientationResult::from_trajectory(&clinical),
        lewinnek,
        map,
        stem_alternatives,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flexion_motion(peak_deg: f64) -> HipMotion {
        let n = 51;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.03).collect();
        // Sitting at 80°, a peak of `peak_deg` at 30 %, standing at 0°.
        let hip: Vec<f64> = (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                let d = if s < 0.3 { 80.0 + (peak_deg - 80.0) * (s / 0.3) } else { peak_deg * (1.0 - (s - 0.3) / 0.7) };
                d.to_radians()
            })
            .collect();
        HipMotion::from_hip_flexion(time, hip).unwrap()
    }

    #[test]
    fn recommendation_beats_manual_and_clinical_and_moves_with_peak_flexion() {
        let req = CupRequest::default();
        let a = analyse_cup(&req, &flexion_motion(95.0)).unwrap();
        assert!(a.recommended.min_aid_deg >= a.manual.min_aid_deg - 1e-9);
        assert!(a.recommended.min_aid_deg >= a.clinical.min_aid_deg - 1e-9);
        assert!(a.two_angle.min_aid_deg >= a.recommended.min_aid_deg - 1e-9);
        // for a sagittal motion θ_AID grows with inclination: the optimum sits at the top of the
        // range entered (not merely inside the default range)
        assert!((a.recommended.inclination_deg - req.inclination_max_deg).abs() < 1e-6, "{}", a.recommended.inclination_deg);
        // Lewinnek et al. 1978's zone (30–50° × 5–25°) in 1° steps
        assert_eq!(a.lewinnek.orientations, 21 * 21);
        assert_eq!(a.map.min_aid_deg.len(), a.map.inclination_deg.len() * a.map.anteversion_deg.len());
        // the stem either side of the one entered: more stem anteversion, less cup, by the trade
        // Widmer & Zurfluh 2004 found (0.7° of cup per degree of stem; 0.6–0.95 is the range
        // tests/implant_geometry.rs accepts for their criteria against ours)
        let [lower, higher] = &a.stem_alternatives[..] else { panic!("{:?}", a.stem_alternatives) };
        let stem = req.implant.stem_anteversion_deg;
        assert!(lower.stem_anteversion_deg < stem && higher.stem_anteversion_deg > stem);
        assert!((stem - lower.stem_anteversion_deg - (higher.stem_anteversion_deg - stem)).abs() < 1e-12, "symmetric");
        let cup = a.recommended.anteversion_deg;
        for alt in [lower, higher] {
            let per_degree = (alt.recommended_anteversion_deg - cup) / (stem - alt.stem_anteversion_deg);
            assert!((0.6..=0.95).contains(&per_degree), "{per_degree}° of cup per degree of stem");
        }
        let mut edge = req.clone();
        edge.implant.stem_anteversion_deg = STEM_ANTEVERSION_RANGE_DEG.1;
        let e = analyse_cup(&edge, &flexion_motion(95.0)).unwrap();
        assert_eq!(e.stem_alternatives.len(), 1, "only the side inside the stem range");
        // each side's minimum: the overall one is the smaller; at the max–min optimum the anterior
        // contact at peak flexion and the posterior one standing are balanced
        let r = &a.recommended;
        let (ant, post) = (r.anterior_min_deg.unwrap(), r.posterior_min_deg.unwrap());
        assert!((ant.min(post) - r.min_aid_deg).abs() < 1e-12, "{ant} {post} {}", r.min_aid_deg);
        assert!((ant - post).abs() < 0.05, "not balanced: anterior {ant}°, posterior {post}°");
        assert!((r.anterior_percent.unwrap() - 30.0).abs() < 3.0 && r.posterior_percent.unwrap() > 90.0);
        // a cup far from the optimum is limited by one side only
        let m = &a.manual;
        assert!(m.anterior_min_deg.unwrap() < m.posterior_min_deg.unwrap() - 1.0);
        let deeper = analyse_cup(&req, &flexion_motion(110.0)).unwrap();
        assert!(deeper.recommended.anteversion_deg > a.recommended.anteversion_deg + 3.0);
        assert!(deeper.clinical.min_aid_deg < a.clinical.min_aid_deg);
    }

    #[test]
    fn bad_cup_requests_name_the_field() {
        let motion = flexion_motion(95.0);
        let mut req = CupRequest::default();
        req.implant.head_diameter_mm = 10.0;
        let e = analyse_cup(&req, &motion).unwrap_err();
        assert_eq!(e.field, "head_diameter_mm");
        let mut req = CupRequest::default();
        req.cup_anteversion_deg = f64::NAN;
        assert_eq!(analyse_cup(&req, &motion).unwrap_err().field, "cup_anteversion_deg");
        let mut req = CupRequest::default();
        req.inclination_min_deg = 50.0;
        req.inclination_max_deg = 40.0;
        assert_eq!(analyse_cup(&req, &motion).unwrap_err().field, "inclination_range");
        req.inclination_max_deg = 95.0;
        assert_eq!(analyse_cup(&req, &motion).unwrap_err().field, "inclination_max_deg");
    }
}
