//! The answer in words: every sentence the page shows about a plan (the card, the notes, the
//! facts, the patient's category), written once here from the results and the request.
//!
//! The page only places these strings ([`AnswerText`] travels in [`super::PlanView`]); it derives
//! nothing about the answer itself (which bound was reached, what range was searched, what a
//! category means), so the page and any other reader say the same thing.

use super::request::PlanRequest;
use super::schema::InputSchema;
use super::session::SimulationView;
use crate::implant::category::{FusionClass, PatientCategory};
use crate::implant::CupAnalysis;

/// Rim contacts closer than this (°) at the optimum are reported together ("balanced") rather
/// than naming one side by a hair.
pub const BALANCED_CONTACT_DEG: f64 = 0.5;

/// One fact line under the card.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Fact {
    /// Which fact ("clinical", "manual", "lewinnek", "two-angle", "stem", "motion", "solver"):
    /// the page shows it in the element `fact-<id>`.
    pub id: &'static str,
    pub text: String,
    /// The fact is a warning (an impinging cup, an unconverged solve): shown in red.
    pub bad: bool,
}

/// The sentences about one plan.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AnswerText {
    /// What the big orientation on the card is ("recommended cup …" or "least-impinging cup …").
    pub label: String,
    /// "45.0° / 27.8°".
    pub orientation: String,
    /// "4.1°": the recommendation's minimum AID.
    pub min_aid: String,
    /// When and on which rim side the minimum occurs.
    pub when: String,
    /// Set when even the best cup in the searched range impinges.
    pub warning: Option<String>,
    /// Bounds the recommendation reached, in words.
    pub notes: Vec<String>,
    /// The category's code and what it means (Fig. 14).
    pub category_label: String,
    pub category_text: String,
    pub facts: Vec<Fact>,
}

/// `x` to `d` decimals, or "—" when it is not a number.
fn fmt(x: f64, d: usize) -> String {
    if x.is_finite() {
        format!("{x:.d$}")
    } else {
        "—".to_string()
    }
}

fn fmt_opt(x: Option<f64>, d: usize) -> String {
    fmt(x.unwrap_or(f64::NAN), d)
}

fn range((lo, hi): (f64, f64)) -> String {
    format!("{lo}–{hi}")
}

/// What a strained motion (`sts::STRAIN_SHARE`) means for the plan, from its strained joints
/// (`None` when there are none): the page's motion fact and the CLI's summaries say the same.
pub fn strained_sentence(strained: &[(String, f64)]) -> Option<String> {
    if strained.is_empty() {
        return None;
    }
    let joints: Vec<String> = strained.iter().map(|(j, s)| format!("{j} {:.0} %", 100.0 * s)).collect();
    Some(format!(
        "Strained motion (peak torque as a share of the joint's strength in the model: {}; an unstrained motion needs about a third). For strained sit-to-stands the solver found different solutions after negligible changes of the inputs: in a sample of 12, the recommended anteversion moved by 4–13° for 4 of them. Treat this plan's anteversion as uncertain (docs/sit-to-stand.md, \"Strained motions\").",
        joints.join(", ")
    ))
}

/// Fig. 14's codes in words.
pub fn describe_category(cat: &PatientCategory, stiff_delta_ss_deg: f64) -> String {
    let mut parts = Vec::new();
    if let Some(class) = cat.fusion {
        let n = cat.fused_level_count;
        let code = match class {
            FusionClass::Short => "S_F1",
            FusionClass::Long => "S_F3",
        };
        parts.push(format!(
            "{code}: spinal fusion of {n} level{} ({} vertebrae; S_F1 joins two, S_F3 three or more), sacrum {}",
            if n == 1 { "" } else { "s" },
            n + 1,
            if cat.sacrum_engaged { "included" } else { "not included" }
        ));
    }
    if cat.anatomically_stiff {
        parts.push(format!(
            "S_A: stiff spine (raised stiffness, or standing − sitting sacral slope change ΔSS below {stiff_delta_ss_deg}°)"
        ));
    }
    if parts.is_empty() {
        parts.push("N: normal spinal stiffness and mobility".to_string());
    }
    parts.join("; ") + "."
}

/// Every sentence of the answer to `request`.
pub fn answer_text(
    request: &PlanRequest,
    schema: &InputSchema,
    sim: &SimulationView,
    cup: &CupAnalysis,
    category: &PatientCategory,
) -> AnswerText {
    let r = &cup.recommended;
    let req = &request.cup;
    let safe = r.min_aid_deg > 0.0;
    let anteversion_range = range(schema.searched.anteversion_deg);
    let balanced = matches!((r.anterior_min_deg, r.posterior_min_deg), (Some(a), Some(p)) if (a - p).abs() < BALANCED_CONTACT_DEG);
    let when = if balanced {
        format!(
            "anterior at {} % and posterior at {} % of the motion, balanced ({}° and {}°)",
            fmt_opt(r.anterior_percent, 0),
            fmt_opt(r.posterior_percent, 0),
            fmt_opt(r.anterior_min_deg, 1),
            fmt_opt(r.posterior_min_deg, 1)
        )
    } else {
        format!("at {} % of the motion ({})", fmt(r.critical_percent, 0), r.side)
    };
    let label = if safe {
        "recommended cup (inclination / anteversion)"
    } else {
        "least-impinging cup (inclination / anteversion): it still impinges"
    };
    let warning = (!safe).then(|| {
        format!(
            "No cup orientation in the searched range (inclination {}–{}°, anteversion {anteversion_range}°) avoids impingement during this motion: \
             the best one still impinges (minimum AID {}° at {} %). Check the implant (a larger head or a thinner neck gives more clearance) and the inclination range.",
            req.inclination_min_deg,
            req.inclination_max_deg,
            fmt(r.min_aid_deg, 1),
            fmt(r.critical_percent, 0)
        )
    });
    let mut notes = Vec::new();
    if cup.recommended_at_bound {
        notes.push(format!(
            "The recommended anteversion sits on the edge of its search range ({anteversion_range}°): the best cup may lie beyond it; check the implant inputs."
        ));
    }
    if (r.inclination_deg - req.inclination_max_deg).abs() < 0.05 && req.inclination_max_deg > req.inclination_min_deg {
        notes.push(format!(
            "The inclination is the top of the range you allow ({}°): in this sagittal motion a more inclined cup leaves more clearance, so the optimiser takes the highest inclination allowed.",
            req.inclination_max_deg
        ));
    }

    let mut facts = Vec::new();
    let cl = &cup.clinical;
    // The difference of the rounded values, so the sentence agrees with the numbers it prints.
    let rounded = |x: f64| fmt(x, 1).parse::<f64>().unwrap_or(x);
    facts.push(Fact {
        id: "clinical",
        text: format!(
            "Clinical recommendation {}°/{}° (Vigdorchik): minimum AID {}° at {} % ({}){}",
            schema.clinical.inclination_deg,
            schema.clinical.anteversion_deg,
            fmt(cl.min_aid_deg, 1),
            fmt(cl.critical_percent, 0),
            cl.side,
            if cl.min_aid_deg < r.min_aid_deg {
                format!(", {}° less than the recommendation.", fmt(rounded(r.min_aid_deg) - rounded(cl.min_aid_deg), 1))
            } else {
                ".".to_string()
            }
        ),
        bad: cl.min_aid_deg <= 0.0,
    });
    let m = &cup.manual;
    facts.push(Fact {
        id: "manual",
        text: format!(
            "Manual {}°/{}°: minimum AID {}° at {} % ({}){}.",
            fmt(m.inclination_deg, 1),
            fmt(m.anteversion_deg, 1),
            fmt(m.min_aid_deg, 1),
            fmt(m.critical_percent, 0),
            m.side,
            if m.impinges { ": IMPINGES" } else { "" }
        ),
        bad: m.impinges,
    });
    let lw = &cup.lewinnek;
    let worst = format!("{}°/{}°", fmt(lw.worst_inclination_deg, 0), fmt(lw.worst_anteversion_deg, 0));
    facts.push(Fact {
        id: "lewinnek",
        text: if lw.impinging > 0 {
            format!(
                "Lewinnek zone: {} of {} orientations {} during this motion (worst {worst}, {}°).",
                lw.impinging,
                lw.orientations,
                if lw.impinging == 1 { "impinges" } else { "impinge" },
                fmt(lw.worst_min_aid_deg, 1)
            )
        } else {
            format!("Lewinnek zone: no orientation impinges; the worst ({worst}) keeps {}°.", fmt(lw.worst_min_aid_deg, 1))
        },
        bad: lw.impinging > 0,
    });
    let t = &cup.two_angle;
    facts.push(Fact {
        id: "two-angle",
        text: format!(
            "Two-angle optimum (inclination {}°, anteversion {anteversion_range}°): {}°/{}°, minimum AID {}°.",
            range(schema.searched.two_angle_inclination_deg),
            fmt(t.inclination_deg, 1),
            fmt(t.anteversion_deg, 1),
            fmt(t.min_aid_deg, 1)
        ),
        bad: false,
    });
    let alternatives: Vec<String> = cup
        .stem_alternatives
        .iter()
        .map(|a| format!("{}° the recommended anteversion would be {}°", fmt(a.stem_anteversion_deg, 0), fmt(a.recommended_anteversion_deg, 1)))
        .collect();
    facts.push(Fact {
        id: "stem",
        text: format!(
            "The femoral stem matters: with a stem anteversion of {} ({}° entered, under Implant).",
            alternatives.join(", with "),
            fmt(req.implant.stem_anteversion_deg, 0)
        ),
        bad: false,
    });
    facts.push(Fact {
        id: "motion",
        text: format!(
            "Motion: peak hip flexion {}°, ΔSS {}°, ΔLL {}° (standing − sitting).{}",
            fmt(sim.peak_hip_flexion_deg, 1),
            fmt(sim.delta_ss_deg, 1),
            fmt(sim.delta_ll_deg, 1),
            strained_sentence(&sim.strained_joints).map(|t| format!(" {t}")).unwrap_or_default()
        ),
        bad: !sim.strained_joints.is_empty(),
    });
    let took = if sim.reused_motion {
        "the motion reused from the last solve (only the cup inputs changed)".to_string()
    } else {
        format!("{} iterations, {} ms", sim.iterations, fmt(sim.solve_ms, 0))
    };
    let tolerance = sim.nlp_tolerance.map(|t| format!(" to a tolerance of {}", exponential(t))).unwrap_or_default();
    facts.push(Fact {
        id: "solver",
        text: format!(
            "Solver: {}{tolerance}, {took}, on {} collocation segments{}.",
            sim.status,
            sim.segments,
            match sim.mesh {
                crate::sts::Transcription::Paper => "",
                crate::sts::Transcription::Converged => " (converged mesh: Hermite–Simpson, split at seat-off)",
            }
        ),
        bad: !sim.converged,
    });

    AnswerText {
        label: label.to_string(),
        orientation: format!("{}° / {}°", fmt(r.inclination_deg, 1), fmt(r.anteversion_deg, 1)),
        min_aid: format!("{}°", fmt(r.min_aid_deg, 1)),
        when,
        warning,
        notes,
        category_label: category.label.clone(),
        category_text: describe_category(category, schema.stiff_delta_ss_deg),
        facts,
    }
}

/// `1e-6`, as JavaScript's `toExponential(0)` writes a tolerance.
fn exponential(x: f64) -> String {
    let s = format!("{x:.0e}");
    // Rust writes "1e-6"; JavaScript "1e-6" too, and "1e+0" for exponents ≥ 0.
    match s.split_once('e') {
        Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_as_the_page_printed_them() {
        assert_eq!(fmt(27.84, 1), "27.8");
        assert_eq!(fmt(f64::NAN, 1), "—");
        assert_eq!(exponential(1e-6), "1e-6");
        assert_eq!(exponential(1.0), "1e+0");
    }
}
