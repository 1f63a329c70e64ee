//! The planner: what a clinician asks (patient, spine, implant, cup) in the page's and the CLI's
//! units (degrees, mm), validated field by field, turned into a recommendation.
//!
//! By role:
//! - [`request`] — the request types ([`PlanRequest`], [`CupRequest`], …), defaults, validation.
//! - [`analysis`] — [`analyse_cup`]: one motion → the cup analysis ([`crate::implant::CupAnalysis`]).
//! - [`session`] — [`PlannerSession`]: a request → everything the page shows ([`PlanView`]).
//! - [`answer`] — [`answer::AnswerText`]: every sentence the page shows about a plan.
//! - [`export`] — the CSV of one plan.
//! - [`schema`] — the one description of every input (ranges, defaults, labels, flags): the
//!   place to add an input.
//!
//! Results flow one way: the core (`implant`, `sts`) → the planner → `views` → the page.

pub mod analysis;
pub mod answer;
pub mod export;
pub mod request;
pub mod schema;
mod schema_radiograph;
pub mod schema_activity;
pub mod schema_mesh;
pub mod schema_placement;
pub mod session;

pub use analysis::{analyse_cup, MAP_ANTEVERSION_RANGE_DEG, MAP_INCLINATION_RANGE_DEG, MAP_STEP_DEG, STEM_SENSITIVITY_STEP_DEG};
pub use crate::implant::{AidMap, CupAnalysis, LewinnekSummary, OrientationResult, StemAlternative};
pub use export::trajectories_csv;
pub use request::{
    CupRequest, ImplantInput, MotionInput, PatientInput, PlanRequest, SpineInput, CLINICAL_ANTEVERSION_DEG,
    CLINICAL_INCLINATION_DEG, DEFAULT_INCLINATION_RANGE_DEG, LEGACY_SITTING_KNEE_DEG,
};
pub use schema_radiograph::RADIOGRAPHS;
pub use schema_activity::ActivityInput;
pub use session::{FramesView, PlanView, PlannerSession, SimulationView, FIGURE_POINTS, WARM_START_ITERATION_CAP};
