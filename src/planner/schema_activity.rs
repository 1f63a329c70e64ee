//! The activity inputs on the one schema (`docs/activities.md`): the task durations, the low
//! chair's seat and the chosen set of activities. [`activity_fields`] is appended to
//! [`super::schema::InputSchema::current`]'s fields by one line; [`activity_choices`] describes
//! the chosen set (the page's check-boxes, the CLI's `--activities LIST`); [`ActivityInput`] is
//! the part of a [`super::PlanRequest`] that carries them.

use super::schema::{Field, Range};
use crate::activity::{Activity, TaskSettings, ACTIVITY_DURATION_RANGE_S, LOW_CHAIR_KNEE_RANGE_DEG};
use crate::error::InputError;

/// The activity inputs of a plan request, in the user's units.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActivityInput {
    /// Duration of the stand-to-sit (s).
    pub stand_to_sit_duration_s: f64,
    /// Duration of the seated reach and of the pick-up, there and back (s).
    pub reach_duration_s: f64,
    /// Knee flexion on the low chair (deg).
    pub low_chair_knee_deg: f64,
    /// The chosen activities, by name (`Activity::name`); the cup is planned for their union.
    #[serde(default = "default_chosen")]
    pub chosen: Vec<String>,
}

fn default_chosen() -> Vec<String> {
    vec![Activity::SitToStand.name().to_string()]
}

impl Default for ActivityInput {
    /// [`TaskSettings::default`]'s durations and seat; sit-to-stand alone.
    fn default() -> Self {
        let t = TaskSettings::default();
        ActivityInput {
            stand_to_sit_duration_s: t.stand_to_sit_duration_s,
            reach_duration_s: t.seated_reach_duration_s,
            low_chair_knee_deg: t.low_chair_knee_deg,
            chosen: default_chosen(),
        }
    }
}

impl ActivityInput {
    /// The task settings of these inputs, validated (errors name the field).
    pub fn task(&self) -> Result<TaskSettings, InputError> {
        let t = TaskSettings {
            stand_to_sit_duration_s: self.stand_to_sit_duration_s,
            seated_reach_duration_s: self.reach_duration_s,
            pick_up_duration_s: self.reach_duration_s,
            low_chair_knee_deg: self.low_chair_knee_deg,
            ..TaskSettings::default()
        };
        // the schema's names for the fields the user sets
        t.validate().map_err(|e| match e.field.as_str() {
            "seated_reach_duration_s" | "pick_up_duration_s" => InputError::new("reach_duration_s", e.message),
            _ => e,
        })?;
        Ok(t)
    }

    /// The chosen activities, distinct, at least one (the error names `chosen`).
    pub fn activities(&self) -> Result<Vec<Activity>, InputError> {
        Activity::parse_list("chosen", &self.chosen.join(","))
    }
}

/// One activity as the page's check-box and the CLI's help show it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ActivityChoice {
    /// `Activity::name`: the CLI's and the request's word.
    pub name: &'static str,
    pub label: &'static str,
    pub help: &'static str,
    /// Chosen when the page opens.
    pub default_on: bool,
}

/// The chosen set of activities: the request's `activities.chosen`, the CLI's `--activities`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ActivityChoices {
    pub name: &'static str,
    pub path: &'static str,
    pub flag: &'static str,
    pub label: &'static str,
    pub help: &'static str,
    pub choices: Vec<ActivityChoice>,
}

/// The activities in the order of the issue, sit-to-stand chosen by default.
pub fn activity_choices() -> ActivityChoices {
    let help = |a: Activity| match a {
        Activity::SitToStand => "The paper's motion: rising from the chair set under Motion.",
        Activity::StandToSit => "Sitting down on the same chair (its own problem, not the rise replayed).",
        Activity::SeatedReach => "From sitting, the hands to the floor beside the feet and back (deep flexion, seated).",
        Activity::PickUp => "From standing, the hands to an object on the floor in front of the feet and back; knees free.",
        Activity::LowChair => "Rising from the low chair set below (its knee angle).",
    };
    let label = |a: Activity| match a {
        Activity::SitToStand => "Sit-to-stand",
        Activity::StandToSit => "Stand-to-sit",
        Activity::SeatedReach => "Seated reach to the floor",
        Activity::PickUp => "Pick-up from the floor",
        Activity::LowChair => "Low chair",
    };
    ActivityChoices {
        name: "chosen",
        path: "activities",
        flag: "activities",
        label: "Activities",
        help: "The cup is planned for the union of the chosen motions (Eq. 11 over all of them); each motion's own optimum is shown beside it.",
        choices: Activity::ALL
            .iter()
            .map(|&a| ActivityChoice { name: a.name(), label: label(a), help: help(a), default_on: a == Activity::SitToStand })
            .collect(),
    }
}

/// The numeric activity inputs, shown in the page's "activities" section.
pub(super) fn activity_fields() -> Vec<Field> {
    let d = ActivityInput::default();
    let f = |name, flag, unit, range, default, step, label, help: &str| Field {
        help: help.to_string(),
        ..Field::number(name, "activities", "activities", flag, unit, range, default, step, label)
    };
    let (lo, hi) = ACTIVITY_DURATION_RANGE_S;
    let durations = Range::Closed { min: lo, max: hi };
    vec![
        f(
            "stand_to_sit_duration_s",
            "stand-to-sit-duration-s",
            "s",
            durations.clone(),
            d.stand_to_sit_duration_s,
            0.1,
            "Stand-to-sit duration (s)",
            "The sit-to-stand's 1.6 s by default (no measured stand-to-sit duration was read); a slower lowering leans further (2.0 s → peak hip flexion 114°, docs/activities.md).",
        ),
        f(
            "reach_duration_s",
            "reach-duration-s",
            "s",
            durations,
            d.reach_duration_s,
            0.1,
            "Seated-reach and pick-up duration (s)",
            "There and back, the hands at the target over 45–55 % of it; 3 s chosen (no measured duration was read).",
        ),
        f(
            "low_chair_knee_deg",
            "low-chair-knee",
            "deg",
            Range::Closed { min: LOW_CHAIR_KNEE_RANGE_DEG.0, max: LOW_CHAIR_KNEE_RANGE_DEG.1 },
            d.low_chair_knee_deg,
            1.0,
            "Low chair: knee angle seated (°)",
            "The low chair's seat; 110° by default, 15° deeper than the standard 95° seat (chosen).",
        ),
    ]
}
