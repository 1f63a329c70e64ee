//! Implant impingement and acetabular-cup orientation (paper §2.6, §3.4–3.5, Eq. 10–11,
//! Table 9, Fig. 11–14).
//!
//! Given a motion as plain data (hip flexion and pelvic tilt per time sample), this module
//! computes the Angular Impingement Distance
//!   θ_AID = π/2 + α − asin(d_neck/d_head) − φ_stem            (Eq. 10)
//! with α read as the cup's opening beyond a hemisphere (θ_AID = opening/2 − asin(…) − φ_stem),
//! scans it over the Lewinnek zone, finds the cup orientation that maximises its minimum over
//! the motion (Eq. 11), and puts the patient in a category of Fig. 14.
//!
//! - [`orientation`] — [`CupOrientation`] (radiographic, Murray 1993), operative and anatomic
//!   conversions, the cup axis.
//! - [`geometry`] — [`Implant`] (Table 9), the femoral neck axis, θ_AID at one posture.
//! - [`motion`] — [`HipMotion`], [`aid_trajectory`].
//! - [`scan`] — [`scan_orientations`] over an [`OrientationGrid`] (default: the Lewinnek zone).
//! - [`optimise`] — [`optimise_cup`] (Eq. 11).
//! - [`category`] — [`classify_patient`].
//! - [`analysis`] — [`CupAnalysis`]: the cup analysis of one motion in degrees (what the views draw).
//! - [`placement`] — [`Technique`], [`PlacementError`]: how far the achieved cup and stem lie from
//!   the plan (published presets); [`combined_anteversion`] against Dorr's and Widmer's zones.
//! - [`risk`] — [`placement_risk`] (P(impingement) and the percentile margin), [`probability_map`],
//!   [`robust_cup`].
//! - [`uncertainty`] — [`analyse_placement`]: nominal against robust cup, combined anteversion, the
//!   femur-first table, in degrees.
//!
//! Frame (right hip): x anterior, y superior, z = x × y lateral (the patient's right). Angles in
//! radians. Conventions and readings: docs/implant.md.

pub mod analysis;
pub mod category;
pub mod geometry;
pub mod motion;
pub mod optimise;
pub mod orientation;
pub mod placement;
pub mod risk;
pub mod scan;
pub mod uncertainty;

pub use analysis::{AidMap, CupAnalysis, LewinnekSummary, OrientationResult, StemAlternative};
pub use category::{classify_patient, FusionClass, PatientCategory};
pub use geometry::{impingement_side, Implant, ImpingementSide};
pub use motion::{aid_trajectory, AidTrajectory, CriticalInstant, HipMotion};
pub use optimise::{optimise_cup, CupRecommendation, OptimiserSettings};
pub use placement::{combined_anteversion, CombinedAnteversion, PlacementError, Technique};
pub use risk::{placement_risk, probability_map, robust_cup, PlacementRisk, RiskEngine, RobustCup};
pub use orientation::{CupOrientation, InclinationAnteversion, OrientationDefinition};
pub use uncertainty::{analyse_placement, PlacementAnalysis, PlacementRequest};
pub use scan::{scan_orientations, OrientationGrid, OrientationScan, ScannedOrientation};
