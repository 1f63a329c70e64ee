//! The cup-orientation optimiser of Eq. (11):
//!   argmax over (βAnt, βInc) in a box of  min over t of θ_AID(t, βAnt, βInc),
//! with βInc in a clinical range (default 40–45°, paper §2.6 after [9, 15]); and the same over a
//! wide two-angle box.
//!
//! The objective is a minimum of smooth functions: continuous but with kinks where the critical
//! instant switches (typically the optimum balances an anterior contact in deep flexion against
//! a posterior one near standing). Line searches such as golden section can stall on such kinks,
//! so the search is a dense grid over the whole box, then repeated zooms (a 9 × 9 grid over
//! ±one step around each of the best few points, the step shrinking fourfold) until the step is
//! below the tolerance. θ_AID = limit − φ_stem with φ_stem = acos(e·n) decreasing in e·n, so the
//! search maximises min_t e_t·n, one dot product per instant and orientation.

use super::geometry::Implant;
use super::motion::{aid_trajectory_from_axes, AidTrajectory, CriticalInstant, HipMotion};
use super::orientation::CupOrientation;
use super::scan::grid_values;
use crate::error::InputError;
use nalgebra::Vector3;

/// βAnt searched by Eq. (11), for the recommendation and the two-angle optimum (paper §2.6): 0–50°.
pub const ANTEVERSION_SEARCH_RANGE_DEG: (f64, f64) = (0.0, 50.0);
/// The clinical inclination range of Eq. (11) by default (paper §3.5, Table 10; its refs. [9, 15]).
pub const DEFAULT_INCLINATION_RANGE_DEG: (f64, f64) = (40.0, 45.0);
/// βInc of the two-angle optimum: the inclination range of the Lewinnek zone.
pub const TWO_ANGLE_INCLINATION_RANGE_DEG: (f64, f64) = super::scan::LEWINNEK_INCLINATION_RANGE_DEG;

/// The search box and resolution of the optimiser (radians).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OptimiserSettings {
    pub anteversion_min_rad: f64,
    pub anteversion_max_rad: f64,
    /// Lower end of the inclination range (βIncMin of Eq. 11). Equal ends fix the inclination.
    pub inclination_min_rad: f64,
    /// Upper end of the inclination range (βIncMax of Eq. 11).
    pub inclination_max_rad: f64,
    /// Step of the initial grid (rad).
    pub grid_step_rad: f64,
    /// The zooms stop when the step is below this (rad).
    pub tolerance_rad: f64,
}

impl Default for OptimiserSettings {
    /// Eq. (11) as in the paper: βInc in 40–45° (the clinical range of [9, 15]), βAnt searched
    /// over 0–50°; initial grid 0.5°, tolerance 0.001°.
    fn default() -> Self {
        OptimiserSettings {
            anteversion_min_rad: ANTEVERSION_SEARCH_RANGE_DEG.0.to_radians(),
            anteversion_max_rad: ANTEVERSION_SEARCH_RANGE_DEG.1.to_radians(),
            inclination_min_rad: DEFAULT_INCLINATION_RANGE_DEG.0.to_radians(),
            inclination_max_rad: DEFAULT_INCLINATION_RANGE_DEG.1.to_radians(),
            grid_step_rad: 0.5f64.to_radians(),
            tolerance_rad: 0.001f64.to_radians(),
        }
    }
}

impl OptimiserSettings {
    /// The two-angle optimum over a clinical box: βInc 30–50° (the inclination range of the
    /// Lewinnek zone, Lewinnek et al. 1978), βAnt 0–50°.
    pub fn two_angle_clinical_box() -> Self {
        let (lo, hi) = TWO_ANGLE_INCLINATION_RANGE_DEG;
        OptimiserSettings { inclination_min_rad: lo.to_radians(), inclination_max_rad: hi.to_radians(), ..Default::default() }
    }

    /// Eq. (11) with the inclination range `[lo, hi]` in degrees.
    pub fn with_inclination_range_deg(lo: f64, hi: f64) -> Self {
        OptimiserSettings { inclination_min_rad: lo.to_radians(), inclination_max_rad: hi.to_radians(), ..Default::default() }
    }

    /// Bounds within the accepted cup angles, min ≤ max, grid step 0.01–5°, tolerance
    /// 1e-6° … grid step.
    pub fn validate(&self) -> Result<(), InputError> {
        let d = |r: f64| r.to_degrees();
        super::orientation::check_orientation_box(
            (self.anteversion_min_rad, self.anteversion_max_rad),
            (self.inclination_min_rad, self.inclination_max_rad),
        )?;
        InputError::check_range("grid_step_deg", d(self.grid_step_rad), 0.01, 5.0, "deg")?;
        InputError::check_range("tolerance_deg", d(self.tolerance_rad), 1e-6, d(self.grid_step_rad), "deg")
    }
}

/// The recommended cup orientation and what limits it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CupRecommendation {
    /// The optimal radiographic inclination and anteversion.
    pub cup: CupOrientation,
    /// The maximised minimum over the motion of θ_AID (rad).
    pub min_aid_rad: f64,
    /// The instant of that minimum, its % of motion and side (anterior / posterior).
    pub critical: CriticalInstant,
    /// θ_AID along the motion at the optimum (with the anterior and posterior minima: at a
    /// balanced optimum the two are equal).
    pub trajectory: AidTrajectory,
    /// The optimum lies on the anteversion bound of the box (the box limited it).
    pub anteversion_at_bound: bool,
    /// The optimum lies on an inclination bound (for a sagittal motion θ_AID grows with the
    /// inclination, so this is the rule, not the exception).
    pub inclination_at_bound: bool,
    /// Orientations evaluated.
    pub evaluations: usize,
}

/// min over the samples of e_t · n: the objective (θ_AID decreases with φ_stem = acos(e·n)).
fn worst_alignment(necks: &[Vector3<f64>], inclination_rad: f64, anteversion_rad: f64) -> f64 {
    let n = CupOrientation { inclination_rad, anteversion_rad }.axis();
    necks.iter().map(|e| e.dot(&n)).fold(f64::INFINITY, f64::min)
}

/// The orientation maximising the minimum over `motion` of θ_AID within the box of `settings`
/// (Eq. 11). Validates every input.
pub fn optimise_cup(implant: &Implant, motion: &HipMotion, settings: &OptimiserSettings) -> Result<CupRecommendation, InputError> {
    implant.validate()?;
    motion.validate()?;
    settings.validate()?;
    let necks = motion.neck_axes(implant);
    let s = settings;
    let (a_lo, a_hi, i_lo, i_hi) = (s.anteversion_min_rad, s.anteversion_max_rad, s.inclination_min_rad, s.inclination_max_rad);
    let mut evaluations = 0usize;
    let mut eval = |i: f64, a: f64| {
        evaluations += 1;
        worst_alignment(&necks, i, a)
    };

    // 1. Dense grid over the whole box.
    let ants = grid_values(a_lo, a_hi, s.grid_step_rad);
    let incs = grid_values(i_lo, i_hi, s.grid_step_rad);
    let mut grid: Vec<(f64, f64, f64)> = Vec::with_capacity(ants.len() * incs.len());
    for &i in &incs {
        for &a in &ants {
            grid.push((eval(i, a), i, a));
        }
    }
    grid.sort_by(|x, y| y.0.total_cmp(&x.0));

    // 2. Zoom around the best few grid points (distinct by more than one step).
    let mut seeds: Vec<(f64, f64, f64)> = Vec::new();
    for &g in &grid {
        if seeds.len() == 3 {
            break;
        }
        let far = seeds.iter().all(|&(_, i, a)| (i - g.1).abs() > 1.5 * s.grid_step_rad || (a - g.2).abs() > 1.5 * s.grid_step_rad);
        if far {
            seeds.push(g);
        }
    }
    let mut best = seeds[0];
    for seed in seeds {
        let mut cur = seed;
        let mut h = s.grid_step_rad;
        while h > s.tolerance_rad {
            let centre = cur;
            for di in -4..=4 {
                for da in -4..=4 {
                    let i = (centre.1 + di as f64 * h / 4.0).clamp(i_lo, i_hi);
                    let a = (centre.2 + da as f64 * h / 4.0).clamp(a_lo, a_hi);
                    let v = eval(i, a);
                    if v > cur.0 {
                        cur = (v, i, a);
                    }
                }
            }
            h /= 4.0;
        }
        if cur.0 > best.0 {
            best = cur;
        }
    }

    let cup = CupOrientation { inclination_rad: best.1, anteversion_rad: best.2 };
    let trajectory = aid_trajectory_from_axes(implant, &cup, motion, &necks);
    let edge = 1e-9;
    let anteversion_at_bound = a_hi > a_lo && (best.2 - a_lo < edge || a_hi - best.2 < edge);
    let inclination_at_bound = i_hi > i_lo && (best.1 - i_lo < edge || i_hi - best.1 < edge);
    Ok(CupRecommendation {
        cup,
        min_aid_rad: trajectory.minimum.aid_rad,
        critical: trajectory.minimum.clone(),
        trajectory,
        anteversion_at_bound,
        inclination_at_bound,
        evaluations,
    })
}
