//! Placement error: how far the cup and the stem the surgeon achieves lie from the planned ones.
//!
//! The achieved orientation is modelled as a Gaussian around the planned one (radiographic
//! angles, Murray 1993, as everywhere in [`crate::implant`]):
//!
//!   inclination = planned + bias_inc + sd_inc · z₁
//!   anteversion = planned + bias_ant + sd_ant · (ρ z₁ + √(1 − ρ²) z₂)
//!   stem anteversion = planned + sd_stem · z₃,        z₁, z₂, z₃ independent standard normals,
//!
//! so ρ is the correlation of the inclination and anteversion errors. The stem error is
//! independent of the cup's (the stem is broached after a cup-first cup is placed).
//!
//! The presets ([`Technique`]) take their standard deviations from published accuracy studies
//! (docs/implant.md, "Placement error", lists each with what was measured). Their biases and
//! correlation are 0: a bias is a surgeon's own (the studies disagree in sign), and none of
//! them reports the correlation. Every value can be edited; [`PlacementError::validate`] names
//! the field and its range.
//!
//! Left out (docs/implant.md): pelvic tilt and rotation on the table (they make the
//! radiographic error larger than the instrument's), the errors' non-Gaussian tails, and the
//! cup's position (centre of rotation), head size or liner.

use crate::error::InputError;

/// Accepted standard deviation of the cup's inclination error, degrees.
pub const SD_INCLINATION_RANGE_DEG: (f64, f64) = (0.0, 15.0);
/// Accepted standard deviation of the cup's anteversion error, degrees (the freehand arm of
/// the navigation RCT below scattered by 16°).
pub const SD_ANTEVERSION_RANGE_DEG: (f64, f64) = (0.0, 20.0);
/// Accepted bias of either cup angle, degrees.
pub const BIAS_RANGE_DEG: (f64, f64) = (-15.0, 15.0);
/// Accepted correlation of the inclination and anteversion errors.
pub const CORRELATION_RANGE: (f64, f64) = (-0.95, 0.95);
/// Accepted standard deviation of the stem's anteversion, degrees.
pub const SD_STEM_RANGE_DEG: (f64, f64) = (0.0, 20.0);
/// Accepted percentile of the minimum-AID distribution, percent.
pub const PERCENTILE_RANGE_PCT: (f64, f64) = (0.5, 50.0);
/// The percentile the margin is reported at by default: the 5th.
pub const DEFAULT_PERCENTILE_PCT: f64 = 5.0;

/// Stem anteversion SD when the cup goes in first: 9.5°, the SD of the difference between the
/// native femoral version and the final cementless stem's version (Worlicek et al. 2016, BMC
/// Musculoskelet Disord 17:399: 1.9° ± 9.5°, range −20.7…21.5°, 55 hips, navigated
/// measurement). The native version is what a cup-first surgeon can know before the femur is
/// broached. (Emerson 2012, Clin Orthop 470:477, found stems 8.1° ± 7.4° more anteverted than
/// the native neck: a bias the user may enter into the planned stem anteversion.)
pub const CUP_FIRST_SD_STEM_DEG: f64 = 9.5;

/// A placement technique: a preset of [`PlacementError`], or the user's own values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Technique {
    /// Conventional instruments and landmarks.
    Freehand,
    /// Imageless (landmark-registered) navigation.
    Navigation,
    /// Robotic-arm assistance (CT-planned).
    Robotic,
    /// Values entered by the user.
    Custom,
}

/// The names the CLI and the page accept, in order.
pub const TECHNIQUE_NAMES: [&str; 4] = ["freehand", "navigation", "robotic", "custom"];

impl Technique {
    pub fn name(self) -> &'static str {
        match self {
            Technique::Freehand => "freehand",
            Technique::Navigation => "navigation",
            Technique::Robotic => "robotic",
            Technique::Custom => "custom",
        }
    }

    /// Parses a technique name; the error names `field` and lists the accepted names.
    pub fn parse(field: &str, name: &str) -> Result<Technique, InputError> {
        match name.trim().to_ascii_lowercase().as_str() {
            "freehand" => Ok(Technique::Freehand),
            "navigation" => Ok(Technique::Navigation),
            "robotic" => Ok(Technique::Robotic),
            "custom" => Ok(Technique::Custom),
            _ => Err(InputError::new(field, format!("unknown technique `{name}`, expected one of {}", TECHNIQUE_NAMES.join(", ")))),
        }
    }

    /// The technique's published error (for [`Technique::Custom`]: no error at all, to be edited).
    pub fn preset(self) -> PlacementError {
        match self {
            // The multicentre study of cups against each surgeon's own preoperative target with
            // standard instruments (J Orthop Traumatol 2024, doi:10.1186/s10195-024-00766-2,
            // 170 hips): achieved inclination SD 7.6° (target SD 0.9°), version SD 5.6° (target
            // SD 3.9°). Its mean errors, inclination −1.7° and version +7.8°, are not put into
            // the preset (see the module doc); enter them as biases to reproduce that study.
            Technique::Freehand => PlacementError { sd_inclination_deg: 7.6, sd_anteversion_deg: 5.6, ..PlacementError::zero(CUP_FIRST_SD_STEM_DEG) },
            // Prospective randomised study, image-free navigation against freehand, target
            // 45°/15°, postoperative CT (EFORT 2009, J Bone Joint Surg Br 92-B Supp II 311,
            // doi:10.1302/0301-620X.92BSUPP_II.0920311c, 25 + 25 hips): navigated inclination
            // 45.0° ± 2.8°, anteversion 14.4° ± 5.0° (freehand arm 42.3° ± 8.0°, 24.0° ± 16.0°).
            Technique::Navigation => PlacementError { sd_inclination_deg: 2.8, sd_anteversion_deg: 5.0, ..PlacementError::zero(CUP_FIRST_SD_STEM_DEG) },
            // Kanawade et al. 2015, J Arthroplasty 30:392 (MAKO, 43 hips, postoperative CT against
            // the plan): 12 % of inclinations and 16 % of anteversions more than 5° off. A
            // zero-mean Gaussian with that fraction beyond ±5° has SD 5°/Φ⁻¹(1 − p/2):
            // 5/Φ⁻¹(0.94) = 3.2°, 5/Φ⁻¹(0.92) = 3.6° (`robotic_preset_matches_kanawade_outliers`).
            Technique::Robotic => PlacementError { sd_inclination_deg: 3.2, sd_anteversion_deg: 3.6, ..PlacementError::zero(CUP_FIRST_SD_STEM_DEG) },
            Technique::Custom => PlacementError::zero(0.0),
        }
    }
}

/// The spread of the achieved orientation around the planned one (degrees; see the module doc).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementError {
    /// SD of the cup's radiographic inclination (deg), [`SD_INCLINATION_RANGE_DEG`].
    pub sd_inclination_deg: f64,
    /// SD of the cup's radiographic anteversion (deg), [`SD_ANTEVERSION_RANGE_DEG`].
    pub sd_anteversion_deg: f64,
    /// Mean inclination error, achieved − planned (deg), [`BIAS_RANGE_DEG`].
    pub bias_inclination_deg: f64,
    /// Mean anteversion error, achieved − planned (deg), [`BIAS_RANGE_DEG`].
    pub bias_anteversion_deg: f64,
    /// Correlation of the two cup errors, [`CORRELATION_RANGE`].
    pub correlation: f64,
    /// SD of the stem's anteversion (deg), [`SD_STEM_RANGE_DEG`]; 0 for a femur-first plan.
    pub sd_stem_deg: f64,
}

impl Default for PlacementError {
    /// The freehand preset.
    fn default() -> Self {
        Technique::Freehand.preset()
    }
}

impl PlacementError {
    /// No cup error; the given stem SD.
    pub fn zero(sd_stem_deg: f64) -> Self {
        PlacementError {
            sd_inclination_deg: 0.0,
            sd_anteversion_deg: 0.0,
            bias_inclination_deg: 0.0,
            bias_anteversion_deg: 0.0,
            correlation: 0.0,
            sd_stem_deg,
        }
    }

    /// Every field finite and in its range; the error names the field.
    pub fn validate(&self) -> Result<(), InputError> {
        let (lo, hi) = SD_INCLINATION_RANGE_DEG;
        InputError::check_range("sd_inclination_deg", self.sd_inclination_deg, lo, hi, "deg")?;
        let (lo, hi) = SD_ANTEVERSION_RANGE_DEG;
        InputError::check_range("sd_anteversion_deg", self.sd_anteversion_deg, lo, hi, "deg")?;
        let (lo, hi) = BIAS_RANGE_DEG;
        InputError::check_range("bias_inclination_deg", self.bias_inclination_deg, lo, hi, "deg")?;
        InputError::check_range("bias_anteversion_deg", self.bias_anteversion_deg, lo, hi, "deg")?;
        let (lo, hi) = CORRELATION_RANGE;
        InputError::check_range("correlation", self.correlation, lo, hi, "")?;
        let (lo, hi) = SD_STEM_RANGE_DEG;
        InputError::check_range("sd_stem_deg", self.sd_stem_deg, lo, hi, "deg")
    }

    /// Whether every SD is zero (the achieved orientation is the planned one plus the biases).
    pub fn is_deterministic(&self) -> bool {
        self.sd_inclination_deg == 0.0 && self.sd_anteversion_deg == 0.0 && self.sd_stem_deg == 0.0
    }
}

/// Checks a percentile (percent) against [`PERCENTILE_RANGE_PCT`].
pub fn validate_percentile(percentile_pct: f64) -> Result<(), InputError> {
    let (lo, hi) = PERCENTILE_RANGE_PCT;
    InputError::check_range("percentile_pct", percentile_pct, lo, hi, "%")
}

// ------------------------------------------------------------------ combined anteversion

/// Dorr's combined-anteversion zone, cup + stem: 25–45° (Dorr et al. 2009, Clin Orthop
/// 467:119, "Combined anteversion technique for total hip arthroplasty"; as quoted by
/// Arthroplasty 2024, doi:10.1186/s42836-024-00248-0, which adds +5° for women).
pub const DORR_COMBINED_ZONE_DEG: (f64, f64) = (25.0, 45.0);
/// Widmer & Zurfluh 2004 (J Orthop Res 22:815): cup anteversion + 0.7 × stem anteversion =
/// 37.3° for the widest impingement-free range of motion (inclination 40–45°).
pub const WIDMER_TARGET_DEG: f64 = 37.3;
pub const WIDMER_STEM_FACTOR: f64 = 0.7;

/// Cup + stem anteversion of one plan, against the published zones.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CombinedAnteversion {
    pub cup_anteversion_deg: f64,
    pub stem_anteversion_deg: f64,
    /// cup + stem (deg), Dorr's combined anteversion.
    pub combined_deg: f64,
    /// Whether `combined_deg` lies in [`DORR_COMBINED_ZONE_DEG`].
    pub in_dorr_zone: bool,
    /// cup + 0.7 × stem (deg), Widmer's combined version.
    pub widmer_deg: f64,
    /// `widmer_deg` − 37.3° (deg).
    pub widmer_difference_deg: f64,
}

/// The combined anteversion of a cup (radiographic anteversion, deg) and a stem (deg). Dorr
/// measured the cup on CT; the radiographic angle is used here as for every other zone of the
/// planner, so the zone is a guide (docs/implant.md).
pub fn combined_anteversion(cup_anteversion_deg: f64, stem_anteversion_deg: f64) -> CombinedAnteversion {
    let combined_deg = cup_anteversion_deg + stem_anteversion_deg;
    let widmer_deg = cup_anteversion_deg + WIDMER_STEM_FACTOR * stem_anteversion_deg;
    CombinedAnteversion {
        cup_anteversion_deg,
        stem_anteversion_deg,
        combined_deg,
        in_dorr_zone: (DORR_COMBINED_ZONE_DEG.0..=DORR_COMBINED_ZONE_DEG.1).contains(&combined_deg),
        widmer_deg,
        widmer_difference_deg: widmer_deg - WIDMER_TARGET_DEG,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ⁻¹ by bisection on libm's erfc (independent of the preset's rounding).
    fn normal_quantile(p: f64) -> f64 {
        let (mut lo, mut hi) = (-10.0, 10.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if 0.5 * libm::erfc(-mid / std::f64::consts::SQRT_2) < p {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn robotic_preset_matches_kanawade_outliers() {
        let r = Technique::Robotic.preset();
        // 12 % / 16 % beyond ±5°
        assert!((r.sd_inclination_deg - 5.0 / normal_quantile(0.94)).abs() < 0.05, "{}", 5.0 / normal_quantile(0.94));
        assert!((r.sd_anteversion_deg - 5.0 / normal_quantile(0.92)).abs() < 0.05, "{}", 5.0 / normal_quantile(0.92));
    }

    /// docs/implant.md's cross-check: a freehand cup aimed at the centre of Callanan's box
    /// (abduction 30–45°, version 5–25°) lands inside it in 63 % of placements.
    #[test]
    fn freehand_preset_against_callanan_box() {
        let f = Technique::Freehand.preset();
        let inside = |half: f64, sd: f64| 1.0 - libm::erfc(half / sd / std::f64::consts::SQRT_2);
        let (a, b) = (inside(7.5, f.sd_inclination_deg), inside(10.0, f.sd_anteversion_deg));
        assert!((a - 0.676).abs() < 5e-4 && (b - 0.926).abs() < 5e-4, "{a} {b}");
        assert!((a * b - 0.63).abs() < 5e-3);
    }

    #[test]
    fn presets_are_valid_and_named() {
        for name in TECHNIQUE_NAMES {
            let t = Technique::parse("technique", name).unwrap();
            assert_eq!(t.name(), name);
            t.preset().validate().unwrap();
        }
        let e = Technique::parse("technique", "telepathy").unwrap_err();
        assert_eq!(e.field, "technique");
        assert!(e.message.contains("freehand, navigation, robotic, custom"), "{e}");
        // robots and navigation scatter less than the hand
        let (f, n, r) = (Technique::Freehand.preset(), Technique::Navigation.preset(), Technique::Robotic.preset());
        assert!(n.sd_inclination_deg < f.sd_inclination_deg && r.sd_inclination_deg < f.sd_inclination_deg);
        assert!(r.sd_anteversion_deg < n.sd_anteversion_deg && r.sd_anteversion_deg < f.sd_anteversion_deg);
    }

    #[test]
    fn invalid_values_are_refused_by_name() {
        let cases: [(&str, fn(&mut PlacementError)); 6] = [
            ("sd_inclination_deg", |e| e.sd_inclination_deg = -1.0),
            ("sd_anteversion_deg", |e| e.sd_anteversion_deg = 25.0),
            ("bias_inclination_deg", |e| e.bias_inclination_deg = f64::NAN),
            ("bias_anteversion_deg", |e| e.bias_anteversion_deg = 16.0),
            ("correlation", |e| e.correlation = 1.0),
            ("sd_stem_deg", |e| e.sd_stem_deg = f64::INFINITY),
        ];
        for (field, spoil) in cases {
            let mut e = PlacementError::default();
            spoil(&mut e);
            let err = e.validate().unwrap_err();
            assert_eq!(err.field, field);
            assert!(err.message.contains("must be between"), "{err}");
        }
        assert_eq!(validate_percentile(0.1).unwrap_err().field, "percentile_pct");
        validate_percentile(5.0).unwrap();
    }

    #[test]
    fn combined_anteversion_against_dorr_and_widmer() {
        let c = combined_anteversion(27.8, 15.0);
        assert!((c.combined_deg - 42.8).abs() < 1e-12 && c.in_dorr_zone);
        assert!((c.widmer_deg - 38.3).abs() < 1e-12);
        assert!((c.widmer_difference_deg - 1.0).abs() < 1e-9);
        assert!(!combined_anteversion(35.0, 15.0).in_dorr_zone);
        assert!(combined_anteversion(10.0, 15.0).in_dorr_zone);
        assert!(!combined_anteversion(5.0, 15.0).in_dorr_zone);
    }
}
