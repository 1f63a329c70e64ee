//! The Lewinnek scan (paper §3.4, Fig. 11–12): θ_AID over a grid of cup orientations at every
//! instant of a motion, its minimum over the motion per orientation, and the orientations that
//! impinge (minimum θ_AID ≤ 0).

use super::geometry::{angle_between, impingement_side, Implant};
use super::motion::{CriticalInstant, HipMotion};
use super::orientation::CupOrientation;
use crate::error::InputError;

/// Most orientations a scan may hold (keeps the page responsive).
pub const MAX_GRID_ORIENTATIONS: usize = 40_000;

/// A grid of radiographic cup orientations (rad), inclusive of both ends.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrientationGrid {
    pub anteversion_min_rad: f64,
    pub anteversion_max_rad: f64,
    pub inclination_min_rad: f64,
    pub inclination_max_rad: f64,
    /// Grid step (rad) in both angles.
    pub step_rad: f64,
}

impl Default for OrientationGrid {
    /// The Lewinnek safe zone, 5° ≤ βAnt ≤ 25°, 30° ≤ βInc ≤ 50° (Lewinnek et al. 1978, as in
    /// the paper §3.4), in 1° steps: 21 × 21 orientations.
    fn default() -> Self {
        OrientationGrid::lewinnek(1f64.to_radians())
    }
}

/// The Lewinnek safe zone (Lewinnek et al. 1978): anteversion 5–25°, inclination 30–50°
/// (radiographic).
pub const LEWINNEK_ANTEVERSION_RANGE_DEG: (f64, f64) = (5.0, 25.0);
pub const LEWINNEK_INCLINATION_RANGE_DEG: (f64, f64) = (30.0, 50.0);

/// The values lo, lo + step, …, and hi itself (appended if the step does not land on it).
pub(crate) fn grid_values(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let count = ((hi - lo) / step + 1e-9).floor() as usize + 1;
    let mut v: Vec<f64> = (0..count).map(|k| lo + k as f64 * step).collect();
    if hi - v[count - 1] > 1e-9 * step.max(1e-12) {
        v.push(hi);
    }
    v
}

impl OrientationGrid {
    /// The Lewinnek zone (5–25° anteversion, 30–50° inclination) with the given step (rad).
    pub fn lewinnek(step_rad: f64) -> Self {
        let (a, i) = (LEWINNEK_ANTEVERSION_RANGE_DEG, LEWINNEK_INCLINATION_RANGE_DEG);
        OrientationGrid {
            anteversion_min_rad: a.0.to_radians(),
            anteversion_max_rad: a.1.to_radians(),
            inclination_min_rad: i.0.to_radians(),
            inclination_max_rad: i.1.to_radians(),
            step_rad,
        }
    }

    /// Bounds within the accepted cup angles, min ≤ max, step > 0 and at most
    /// [`MAX_GRID_ORIENTATIONS`] orientations.
    pub fn validate(&self) -> Result<(), InputError> {
        super::orientation::check_orientation_box(
            (self.anteversion_min_rad, self.anteversion_max_rad),
            (self.inclination_min_rad, self.inclination_max_rad),
        )?;
        InputError::check_range("grid_step_deg", self.step_rad.to_degrees(), 0.01, 10.0, "deg")?;
        let count = self.anteversions().len() * self.inclinations().len();
        if count > MAX_GRID_ORIENTATIONS {
            return Err(InputError::new(
                "grid_step_deg",
                format!("gives {count} orientations, more than the {MAX_GRID_ORIENTATIONS} allowed: use a larger step"),
            ));
        }
        Ok(())
    }

    /// The anteversion values (rad), ascending.
    pub fn anteversions(&self) -> Vec<f64> {
        grid_values(self.anteversion_min_rad, self.anteversion_max_rad, self.step_rad)
    }

    /// The inclination values (rad), ascending.
    pub fn inclinations(&self) -> Vec<f64> {
        grid_values(self.inclination_min_rad, self.inclination_max_rad, self.step_rad)
    }
}

/// One orientation of a scan and its worst instant.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ScannedOrientation {
    pub cup: CupOrientation,
    /// The minimum over the motion of θ_AID, and where.
    pub critical: CriticalInstant,
}

/// θ_AID over a grid of orientations and a motion.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrientationScan {
    /// Anteversion grid values (rad), ascending; index `j`.
    pub anteversion_rad: Vec<f64>,
    /// Inclination grid values (rad), ascending; index `i`.
    pub inclination_rad: Vec<f64>,
    /// θ_AID (rad) at every instant and orientation, flattened: `[(k · n_inc + i) · n_ant + j]`
    /// for sample `k`; see [`OrientationScan::aid_at`].
    pub aid_rad: Vec<f64>,
    /// Per orientation (`[i · n_ant + j]`) the minimum over the motion of θ_AID (rad).
    pub min_aid_rad: Vec<f64>,
    /// Per orientation, the sample index of that minimum.
    pub critical_index: Vec<usize>,
    /// Per sample, the minimum of θ_AID over the grid (rad): the lower envelope of Fig. 11.
    pub instant_min_aid_rad: Vec<f64>,
    /// The orientation with the smallest minimum θ_AID (the paper's Fig. 12 "most critical").
    pub worst: ScannedOrientation,
    /// The orientation with the largest minimum θ_AID.
    pub best: ScannedOrientation,
    /// The orientations whose minimum θ_AID is ≤ 0 (they impinge during the motion).
    pub impinging: Vec<ScannedOrientation>,
}

impl OrientationScan {
    /// θ_AID (rad) at sample `k`, inclination index `i`, anteversion index `j`.
    pub fn aid_at(&self, k: usize, i: usize, j: usize) -> f64 {
        let (ni, nj) = (self.inclination_rad.len(), self.anteversion_rad.len());
        self.aid_rad[(k * ni + i) * nj + j]
    }

    /// Minimum over the motion of θ_AID (rad) at inclination index `i`, anteversion index `j`.
    pub fn min_aid(&self, i: usize, j: usize) -> f64 {
        self.min_aid_rad[i * self.anteversion_rad.len() + j]
    }
}

/// θ_AID over `grid` at every sample of `motion` (the neck axes are computed once per sample).
pub fn scan_orientations(implant: &Implant, motion: &HipMotion, grid: &OrientationGrid) -> Result<OrientationScan, InputError> {
    implant.validate()?;
    motion.validate()?;
    grid.validate()?;
    let necks = motion.neck_axes(implant);
    let ants = grid.anteversions();
    let incs = grid.inclinations();
    let (ni, nj, nk) = (incs.len(), ants.len(), necks.len());
    let limit = implant.impingement_free_angle_rad();
    let cups: Vec<CupOrientation> =
        incs.iter().flat_map(|&inc| ants.iter().map(move |&ant| CupOrientation { inclination_rad: inc, anteversion_rad: ant })).collect();
    let axes: Vec<_> = cups.iter().map(|c| c.axis()).collect();
    let mut aid_rad = vec![0.0; nk * ni * nj];
    let mut min_aid_rad = vec![f64::INFINITY; ni * nj];
    let mut critical_index = vec![0usize; ni * nj];
    let mut instant_min_aid_rad = vec![f64::INFINITY; nk];
    for (k, e) in necks.iter().enumerate() {
        let row = &mut aid_rad[k * ni * nj..(k + 1) * ni * nj];
        for (o, n) in axes.iter().enumerate() {
            let a = limit - angle_between(e, n);
            row[o] = a;
            if a < min_aid_rad[o] {
                min_aid_rad[o] = a;
                critical_index[o] = k;
            }
            if a < instant_min_aid_rad[k] {
                instant_min_aid_rad[k] = a;
            }
        }
    }
    let entry = |o: usize| {
        let k = critical_index[o];
        ScannedOrientation {
            cup: cups[o],
            critical: CriticalInstant {
                index: k,
                time_s: motion.time_s[k],
                percent_of_motion: motion.percent_of_motion(k),
                aid_rad: min_aid_rad[o],
                hip_flexion_rad: motion.hip_flexion_rad[k],
                side: impingement_side(&necks[k], &axes[o]),
            },
        }
    };
    let mut worst = 0;
    let mut best = 0;
    for o in 1..ni * nj {
        if min_aid_rad[o] < min_aid_rad[worst] {
            worst = o;
        }
        if min_aid_rad[o] > min_aid_rad[best] {
            best = o;
        }
    }
    let impinging: Vec<ScannedOrientation> = (0..ni * nj).filter(|&o| min_aid_rad[o] <= 0.0).map(entry).collect();
    let (worst, best) = (entry(worst), entry(best));
    Ok(OrientationScan {
        anteversion_rad: ants,
        inclination_rad: incs,
        aid_rad,
        min_aid_rad,
        critical_index,
        instant_min_aid_rad,
        worst,
        best,
        impinging,
    })
}
