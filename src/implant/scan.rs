//! The Lewinnek scan (paper §3.4, Fig. 11–12): θ_AID over a grid of cup orientations at every
//! instant of a motion, its minimum over the motion per orientation, and the orientations that
//! impinge (minimum θ_AID ≤ 0).

use super::geometry::{angle_between, impingement_side, Implant};
use nalgebra::Vector3;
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
    /// Minimum over the motion of θ_AID (rad) at inclination index `i`, anteversion index `j`.
    pub fn min_aid(&self, i: usize, j: usize) -> f64 {
        self.min_aid_rad[i * self.anteversion_rad.len() + j]
    }
}

/// θ_AID over `grid` and the samples of `motion`: its minimum over the motion per orientation
/// and over the grid per sample (the neck axes are computed once per sample; θ_AID at one
/// sample and orientation is `implant.angular_impingement_distance`).
pub fn scan_orientations(implant: &Implant, motion: &HipMotion, grid: &OrientationGrid) -> Result<OrientationScan, InputError> {
    implant.validate()?;
    motion.validate()?;
    grid.validate()?;
    let necks = motion.neck_axes(implant);
    let ants = grid.anteversions();
    let incs = grid.inclinations();
    let (ni, nj) = (incs.len(), ants.len());
    let limit = implant.impingement_free_angle_rad();
    let cups: Vec<CupOrientation> =
        incs.iter().flat_map(|&inc| ants.iter().map(move |&ant| CupOrientation { inclination_rad: inc, anteversion_rad: ant })).collect();
    let axes: Vec<_> = cups.iter().map(|c| c.axis()).collect();
    let (min_aid_rad, critical_index, instant_min_aid_rad) = minima(limit, &necks, &axes);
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
        min_aid_rad,
        critical_index,
        instant_min_aid_rad,
        worst,
        best,
        impinging,
    })
}

/// How far above the least cosine a sample's (or an orientation's) cosine may lie and still be
/// evaluated in [`minima`]. θ_AID = limit − ∠(e, n) is least where the angle is largest, i.e.
/// where the cosine of unit vectors is least. A cosine larger by more than this margin means an
/// angle smaller by more than it (|d cos θ / dθ| ≤ 1), far beyond the ~1e-15 rounding of either
/// the cosine or `angle_between`: such a sample can neither be the minimum nor tie with it.
const COSINE_MARGIN: f64 = 1e-9;

/// Per orientation the minimum over the samples of `limit − ∠(neck, axis)` and its first sample,
/// and per sample the minimum over the orientations: the same values and indices, bit for bit,
/// as evaluating the angle at every pair, which was 80–90 % of a page's union of activities
/// (perf of `activity::view::union_view` in a scratch program; `hipspine bench` times the
/// scans, "Lewinnek scan 21×21" and "minimum-AID map over the motion"). Cosines are cheap (a
/// dot product of normalised copies); the angle (`angle_between`: atan2 of the cross product's
/// norm and the dot) is evaluated only for the pairs within [`COSINE_MARGIN`] of a least
/// cosine, typically one or two per orientation.
fn minima(limit: f64, necks: &[Vector3<f64>], axes: &[Vector3<f64>]) -> (Vec<f64>, Vec<usize>, Vec<f64>) {
    let unit = |v: &Vector3<f64>| v / v.norm();
    let e: Vec<Vector3<f64>> = necks.iter().map(unit).collect();
    let n: Vec<Vector3<f64>> = axes.iter().map(unit).collect();
    // first pass: the least cosine of each orientation (over the samples) and of each sample
    let mut least_o = vec![f64::INFINITY; n.len()];
    let mut least_k = vec![f64::INFINITY; e.len()];
    for (o, n_o) in n.iter().enumerate() {
        for (k, e_k) in e.iter().enumerate() {
            let c = e_k.dot(n_o);
            least_o[o] = least_o[o].min(c);
            least_k[k] = least_k[k].min(c);
        }
    }
    // second pass: the angle where a cosine is within the margin of either least one; samples
    // in ascending order and a strict `<`, so the first sample of a tie is kept, as before
    let mut min_aid = vec![f64::INFINITY; n.len()];
    let mut critical = vec![0usize; n.len()];
    let mut instant_min = vec![f64::INFINITY; e.len()];
    for (o, n_o) in n.iter().enumerate() {
        for (k, e_k) in e.iter().enumerate() {
            let c = e_k.dot(n_o);
            let (for_o, for_k) = (c <= least_o[o] + COSINE_MARGIN, c <= least_k[k] + COSINE_MARGIN);
            if !(for_o || for_k) {
                continue;
            }
            let a = limit - angle_between(&necks[k], &axes[o]);
            if for_o && a < min_aid[o] {
                min_aid[o] = a;
                critical[o] = k;
            }
            if for_k && a < instant_min[k] {
                instant_min[k] = a;
            }
        }
    }
    (min_aid, critical, instant_min)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pair evaluated, as the scan did before [`minima`].
    fn every_pair(limit: f64, necks: &[Vector3<f64>], axes: &[Vector3<f64>]) -> (Vec<f64>, Vec<usize>, Vec<f64>) {
        let mut min_aid = vec![f64::INFINITY; axes.len()];
        let mut critical = vec![0usize; axes.len()];
        let mut instant_min = vec![f64::INFINITY; necks.len()];
        for (k, e) in necks.iter().enumerate() {
            for (o, n) in axes.iter().enumerate() {
                let a = limit - angle_between(e, n);
                if a < min_aid[o] {
                    min_aid[o] = a;
                    critical[o] = k;
                }
                if a < instant_min[k] {
                    instant_min[k] = a;
                }
            }
        }
        (min_aid, critical, instant_min)
    }

    #[test]
    fn the_minima_are_those_of_every_pair_bit_for_bit() {
        let implant = Implant::default();
        let limit = implant.impingement_free_angle_rad();
        let grid = crate::planner::analysis::map_grid();
        let axes: Vec<Vector3<f64>> = grid
            .inclinations()
            .iter()
            .flat_map(|&inc| grid.anteversions().into_iter().map(move |ant| CupOrientation { inclination_rad: inc, anteversion_rad: ant }.axis()))
            .collect();
        let deg = |d: f64| d.to_radians();
        let motions: Vec<Vec<f64>> = vec![
            // a rise and fall through deep flexion into extension (both rim sides)
            (0..150).map(|k| deg(-20.0 + 145.0 * (std::f64::consts::PI * k as f64 / 149.0).sin())).collect(),
            // a plateau: exact ties over many samples (the first one must be kept)
            (0..60).map(|k| deg(if (20..40).contains(&k) { 118.0 } else { 90.0 + k as f64 * 0.1 })).collect(),
            // samples 1e-10° apart (far above rounding: the cosine order is the angle order)
            (0..80).map(|k| deg(110.0 + 1e-10 * k as f64)).collect(),
            // samples 3 ulps apart: near-ties where rounding can order the cosines and the
            // angles differently (a margin of 0 gets minima or first instants wrong here)
            (0..60).map(|k| f64::from_bits(95f64.to_radians().to_bits() + 3 * k)).collect(),
            // one sample
            vec![deg(95.0)],
        ];
        for hip in motions {
            let necks: Vec<Vector3<f64>> = hip.iter().map(|&q| implant.neck_axis(q)).collect();
            let (fast, slow) = (minima(limit, &necks, &axes), every_pair(limit, &necks, &axes));
            assert_eq!(fast.1, slow.1, "the critical samples");
            assert!(fast.0.iter().zip(&slow.0).all(|(a, b)| a.to_bits() == b.to_bits()), "the minima over the motion");
            assert!(fast.2.iter().zip(&slow.2).all(|(a, b)| a.to_bits() == b.to_bits()), "the minima over the grid");
        }
    }
}
