//! The mesh input on the one schema (issue #17): which transcription the sit-to-stand is solved
//! with ([`Transcription`]: the paper's coarse trapezoid or the mesh-converged configuration).
//! A choice of words, not a number: described, like the activities' chosen set
//! (`schema_activity.rs`), by one struct that the page builds its select from
//! (www/mesh.js), the CLI its `--mesh` option and its help line, and validation its error.
//! The request carries it as `motion.mesh`.

use crate::error::InputError;
use crate::sts::{Transcription, CONVERGED_NLP_TOLERANCE};

/// One transcription as the page's select and the CLI's help show it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MeshOption {
    /// [`Transcription::name`]: the request's, the CLI's and the fragment's word.
    pub name: &'static str,
    pub label: &'static str,
    pub help: String,
}

/// The mesh choice: the request's `motion.mesh`, the CLI's `--mesh`, the page's select in its
/// "advanced" section, the fragment key `mesh`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MeshChoices {
    /// The request's field name (in `path`), the page control's id, the fragment key, the error field.
    pub name: &'static str,
    pub path: &'static str,
    pub section: &'static str,
    /// The CLI option without `--`.
    pub flag: &'static str,
    pub label: &'static str,
    pub help: &'static str,
    /// The option of a request (or link) that does not give one.
    pub default: &'static str,
    pub options: Vec<MeshOption>,
}

impl MeshChoices {
    /// The option called `word` (the error names the field and the accepted words).
    pub fn parse(&self, word: &str) -> Result<Transcription, InputError> {
        Transcription::parse(self.name, word)
    }

    /// The accepted words, `|`-separated (the CLI's help).
    pub fn words(&self) -> String {
        self.options.iter().map(|o| o.name).collect::<Vec<_>>().join("|")
    }
}

/// What the planner solves when a request, a link or a command does not name a mesh: the
/// mesh-converged transcription (issue #17: on 25 segments within 0.06° of the 100-segment answer
/// on every Table 10 spine, and within 0.3° of 200 on seven: fusion-S1-L5's 140 and 200 find
/// another solution, 0.9° higher;
/// docs/sit-to-stand.md, "The default mesh"). The core's
/// `StsSettings::default()` stays the paper's problem, the one the reproduction tests pin.
pub const PLANNER_MESH: Transcription = Transcription::Converged;

/// The two transcriptions, the paper's first; the default [`PLANNER_MESH`].
pub fn mesh_choices() -> MeshChoices {
    let option = |t: Transcription| match t {
        Transcription::Paper => MeshOption {
            name: t.name(),
            label: "Paper (trapezoid, coarse)",
            help: "The paper's transcription: trapezoidal collocation on a uniform grid, NLP tolerance 5e-5. On 25 segments it leaves the peak hip flexion about 5.6° and the recommended anteversion about 2.4° below the converged answer (normal spine).".into(),
        },
        Transcription::Converged => MeshOption {
            name: t.name(),
            label: "Converged (Hermite–Simpson, default)",
            help: format!(
                "Hermite–Simpson collocation with the grid split at seat-off, NLP tolerance {CONVERGED_NLP_TOLERANCE:e}: on 25 segments within 0.1° of the 100-segment answer on every Table 10 spine (normal spine 104.4° peak hip flexion); a cold solve costs about three times the paper's, a warm re-solve about twice."
            ),
        },
    };
    MeshChoices {
        name: "mesh",
        path: "motion",
        section: "advanced",
        flag: "mesh",
        label: "Mesh",
        help: "How the motion is discretised: the mesh-converged transcription (the default), or the paper's coarse trapezoid, which reproduces the paper's Table 10 (docs/sit-to-stand.md, \"The default mesh\"). Every chosen activity is solved on the same mesh.",
        default: PLANNER_MESH.name(),
        options: Transcription::ALL.into_iter().map(option).collect(),
    }
}
