//! One cup for several activities: Eq. (11) generalised to the union of the chosen motions,
//!
//! ```text
//!   argmax over (βAnt, βInc) of  min over activities a, min over t of θ_AID,a(t, βAnt, βInc)
//! ```
//!
//! i.e. the max–min over the union of every activity's samples. θ_AID at a sample depends only on
//! the hip flexion there, so the union is one motion made of the activities' samples one after
//! the other; the optimiser of Eq. (11) ([`optimise_cup`]) runs on it unchanged, and its critical
//! instants are traced back to the activity and the % of its motion. Beside it, each activity's
//! own optimum, and that optimum evaluated on the union (what a plan for that motion alone leaves
//! for the others).

use super::Activity;
use crate::error::InputError;
use crate::implant::{
    aid_trajectory, optimise_cup, scan_orientations, CriticalInstant, CupRecommendation, HipMotion, Implant, ImpingementSide,
    OptimiserSettings, OrientationGrid, OrientationScan,
};

/// One chosen activity's motion for the cup analysis.
#[derive(Clone, Debug)]
pub struct ActivityMotion {
    pub activity: Activity,
    pub motion: HipMotion,
    /// How the solve ended and its peak hip flexion (deg), carried to the report.
    pub status: crate::sts::SolveStatus,
    pub peak_hip_flexion_deg: f64,
}

/// An instant of one activity: where the union's minimum AID is attained.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ActivityInstant {
    pub activity: Activity,
    /// Sample index into that activity's motion, its time (s) and % of motion.
    pub index: usize,
    pub time_s: f64,
    pub percent_of_motion: f64,
    pub aid_deg: f64,
    pub hip_flexion_deg: f64,
    pub side: ImpingementSide,
}

/// One activity's own optimum beside the union's.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PerActivityCup {
    pub activity: Activity,
    pub recommended_inclination_deg: f64,
    pub recommended_anteversion_deg: f64,
    /// The maximised minimum AID of this activity alone (deg).
    pub min_aid_deg: f64,
    /// This activity's optimum evaluated on the union (deg): ≤ the union's `min_aid_deg`.
    pub min_aid_on_union_deg: f64,
    pub peak_hip_flexion_deg: f64,
    pub status: crate::sts::SolveStatus,
}

/// The union's recommendation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct UnionRecommendation {
    /// Eq. (11) over the union (its trajectory runs over the activities one after the other;
    /// its `critical` index is into that concatenation: use `binding`).
    pub recommendation: CupRecommendation,
    /// The activity and instant of the union's minimum AID, and of the minimum on each rim side.
    pub binding: ActivityInstant,
    pub anterior: Option<ActivityInstant>,
    pub posterior: Option<ActivityInstant>,
    pub per_activity: Vec<PerActivityCup>,
}

/// The union of the motions as one motion (samples one after another, times shifted to keep them
/// increasing) and, per union sample, (activity number, sample index).
pub fn union_motion(motions: &[ActivityMotion]) -> Result<(HipMotion, Vec<(usize, usize)>), InputError> {
    if motions.is_empty() {
        return Err(InputError::new("activities", "must name at least one activity"));
    }
    let (mut time, mut hip, mut pt, mut origin) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut offset = 0.0;
    for (a, m) in motions.iter().enumerate() {
        m.motion.validate()?;
        let t0 = m.motion.time_s[0];
        for i in 0..m.motion.len() {
            time.push(offset + m.motion.time_s[i] - t0);
            hip.push(m.motion.hip_flexion_rad[i]);
            pt.push(m.motion.pelvic_tilt_rad[i]);
            origin.push((a, i));
        }
        offset = time[time.len() - 1] + 1.0;
    }
    Ok((HipMotion::new(time, hip, pt)?, origin))
}

fn instant(motions: &[ActivityMotion], origin: &[(usize, usize)], c: &CriticalInstant) -> ActivityInstant {
    let (a, i) = origin[c.index];
    let m = &motions[a].motion;
    ActivityInstant {
        activity: motions[a].activity,
        index: i,
        time_s: m.time_s[i],
        percent_of_motion: m.percent_of_motion(i),
        aid_deg: c.aid_rad.to_degrees(),
        hip_flexion_deg: c.hip_flexion_rad.to_degrees(),
        side: c.side,
    }
}

/// Eq. (11) over the union of `motions`, the binding activity and instant on both rim sides,
/// and each activity's own optimum (evaluated on the union too).
pub fn optimise_cup_for_activities(
    implant: &Implant,
    motions: &[ActivityMotion],
    settings: &OptimiserSettings,
) -> Result<UnionRecommendation, InputError> {
    let (union, origin) = union_motion(motions)?;
    let rec = optimise_cup(implant, &union, settings)?;
    let t = &rec.trajectory;
    let binding = instant(motions, &origin, &t.minimum);
    let anterior = t.anterior_minimum.as_ref().map(|c| instant(motions, &origin, c));
    let posterior = t.posterior_minimum.as_ref().map(|c| instant(motions, &origin, c));
    let mut per_activity = Vec::with_capacity(motions.len());
    for m in motions {
        let own = optimise_cup(implant, &m.motion, settings)?;
        let on_union = aid_trajectory(implant, &own.cup, &union)?;
        per_activity.push(PerActivityCup {
            activity: m.activity,
            recommended_inclination_deg: own.cup.inclination_deg(),
            recommended_anteversion_deg: own.cup.anteversion_deg(),
            min_aid_deg: own.min_aid_rad.to_degrees(),
            min_aid_on_union_deg: on_union.minimum.aid_rad.to_degrees(),
            peak_hip_flexion_deg: m.peak_hip_flexion_deg,
            status: m.status,
        });
    }
    Ok(UnionRecommendation { recommendation: rec, binding, anterior, posterior, per_activity })
}

/// The minimum-AID maps over `grid` (inclination × anteversion): the union's first, then each
/// activity's, labelled "union" and by activity name.
pub fn min_aid_maps(implant: &Implant, motions: &[ActivityMotion], grid: &OrientationGrid) -> Result<Vec<(String, OrientationScan)>, InputError> {
    let (union, _) = union_motion(motions)?;
    let mut out = vec![("union".to_string(), scan_orientations(implant, &union, grid)?)];
    for m in motions {
        out.push((m.activity.name().to_string(), scan_orientations(implant, &m.motion, grid)?));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(activity: Activity, peak_deg: f64, low_deg: f64) -> ActivityMotion {
        let n = 41;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.05).collect();
        // rises from `low` to `peak` and back: a flexion activity
        let hip: Vec<f64> = (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                (low_deg + (peak_deg - low_deg) * (std::f64::consts::PI * s).sin().powi(2)).to_radians()
            })
            .collect();
        ActivityMotion { activity, motion: HipMotion::from_hip_flexion(time, hip).unwrap(), status: crate::sts::SolveStatus::Converged, peak_hip_flexion_deg: peak_deg }
    }

    #[test]
    fn the_union_is_never_worse_than_any_single_activity_plan_and_names_the_binding_one() {
        let implant = Implant::default();
        let s = OptimiserSettings::default();
        // a deep-flexion activity (anterior rim) and one reaching extension (posterior rim)
        let ms = vec![motion(Activity::SeatedReach, 115.0, 60.0), motion(Activity::SitToStand, 95.0, -15.0)];
        let u = optimise_cup_for_activities(&implant, &ms, &s).unwrap();
        let union_min = u.recommendation.min_aid_rad.to_degrees();
        for p in &u.per_activity {
            assert!(union_min >= p.min_aid_on_union_deg - 1e-6, "{p:?} beats the union's {union_min}");
            // and the activity alone asks for at least as much as the union gives it
            assert!(p.min_aid_deg >= union_min - 1e-6);
        }
        // the union minimum is the smaller of the activities' minima at the union's cup,
        // attained in the activity reported as binding
        let mut per: Vec<(Activity, f64)> = Vec::new();
        for m in &ms {
            let t = aid_trajectory(&implant, &u.recommendation.cup, &m.motion).unwrap();
            per.push((m.activity, t.minimum.aid_rad.to_degrees()));
        }
        let (a_min, v_min) = per.iter().cloned().fold((Activity::PickUp, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
        assert!((v_min - union_min).abs() < 1e-9);
        assert_eq!(u.binding.activity, a_min);
        assert!((u.binding.aid_deg - union_min).abs() < 1e-9);
        // a balanced optimum: both rim sides bind, one in each activity
        let (ant, post) = (u.anterior.clone().unwrap(), u.posterior.clone().unwrap());
        assert_eq!(ant.activity, Activity::SeatedReach);
        assert_eq!(post.activity, Activity::SitToStand);
        assert!((ant.aid_deg - post.aid_deg).abs() < 0.05, "{ant:?} {post:?}");
        // the deep-flexion activity alone asks for more anteversion than the union gives
        let reach = &u.per_activity[0];
        assert!(reach.recommended_anteversion_deg > u.recommendation.cup.anteversion_deg());
    }

    #[test]
    fn one_activity_is_its_own_union() {
        let implant = Implant::default();
        let s = OptimiserSettings::default();
        let ms = vec![motion(Activity::PickUp, 100.0, 0.0)];
        let u = optimise_cup_for_activities(&implant, &ms, &s).unwrap();
        let own = optimise_cup(&implant, &ms[0].motion, &s).unwrap();
        assert_eq!(u.recommendation.cup, own.cup);
        assert_eq!(u.binding.index, own.critical.index);
        assert!((u.binding.percent_of_motion - own.critical.percent_of_motion).abs() < 1e-12);
    }

    #[test]
    fn the_union_map_is_the_pointwise_minimum_of_the_activity_maps() {
        let implant = Implant::default();
        let ms = vec![motion(Activity::SeatedReach, 115.0, 60.0), motion(Activity::SitToStand, 95.0, -15.0)];
        let maps = min_aid_maps(&implant, &ms, &OrientationGrid::lewinnek(5f64.to_radians())).unwrap();
        assert_eq!(maps.len(), 3);
        for o in 0..maps[0].1.min_aid_rad.len() {
            let m = maps[1].1.min_aid_rad[o].min(maps[2].1.min_aid_rad[o]);
            assert!((maps[0].1.min_aid_rad[o] - m).abs() < 1e-12);
        }
        assert!(union_motion(&[]).is_err());
    }
}
