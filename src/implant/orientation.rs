//! Acetabular-cup orientation: the radiographic, operative and anatomic definitions of
//! inclination and anteversion (Murray 1993, J Bone Joint Surg Br 75:228–232) and the cup axis.
//!
//! Frame: the pelvis frame of a **right** hip, x anterior, y superior, z = x × y, which points to
//! the patient's right, i.e. laterally for the right hip (ISB, Wu et al. 2002: Z to the right).
//! The cup axis `n` is the unit vector from the centre of the cup out through its opening: for
//! a usual cup it points lateral, inferior and anterior.
//!
//! With the components written as (anterior n_x, inferior n_inf = −n_y, lateral n_z):
//! - radiographic (angles against the coronal plane, as on an AP radiograph):
//!   sin RA = n_x, tan RI = n_z / n_inf;
//! - operative (against the sagittal plane, as seen by the surgeon with the patient on the side):
//!   sin OI = n_z, tan OA = n_x / n_inf;
//! - anatomic (against the longitudinal axis and in the transverse plane, as on axial CT):
//!   cos AI = n_inf, tan AA = n_x / n_z.
//!
//! Eliminating the axis gives Murray's conversions, used here in closed form:
//! tan OA = tan RA / cos RI, sin OI = cos RA · sin RI, tan AA = tan RA / sin RI,
//! cos AI = cos RA · cos RI.

use crate::error::InputError;
use nalgebra::Vector3;

/// Which of Murray's (1993) three definitions a pair of angles follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum OrientationDefinition {
    /// Against the coronal plane (AP radiograph). The definition of the Lewinnek zone and of
    /// this crate's [`CupOrientation`].
    Radiographic,
    /// Against the sagittal plane (the surgeon's view).
    Operative,
    /// Against the longitudinal axis and in the transverse plane (axial CT).
    Anatomic,
}

/// An (inclination, anteversion) pair in one of Murray's definitions, in radians.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InclinationAnteversion {
    /// Inclination (rad).
    pub inclination_rad: f64,
    /// Anteversion (rad), positive when the opening faces anteriorly.
    pub anteversion_rad: f64,
}

/// The orientation of the acetabular cup in the pelvis frame, as **radiographic** inclination
/// βInc and anteversion βAnt (Murray 1993), the angles of Eq. (11) and of the Lewinnek zone.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CupOrientation {
    /// Radiographic inclination βInc (rad): angle between the longitudinal axis and the cup
    /// axis projected onto the coronal plane.
    pub inclination_rad: f64,
    /// Radiographic anteversion βAnt (rad): angle between the cup axis and the coronal plane.
    pub anteversion_rad: f64,
}

/// Accepted radiographic inclination, degrees (a cup facing straight down … straight laterally).
pub const INCLINATION_RANGE_DEG: (f64, f64) = (0.0, 90.0);
/// Accepted radiographic anteversion, degrees (retroversion allowed).
pub const ANTEVERSION_RANGE_DEG: (f64, f64) = (-45.0, 70.0);

/// Checks a box of cup orientations (radians) searched or scanned: each end within the accepted
/// cup angles and each minimum at most its maximum. Errors name the `*_min_deg`/`*_max_deg` field.
pub fn check_orientation_box(anteversion_rad: (f64, f64), inclination_rad: (f64, f64)) -> Result<(), InputError> {
    let (a, i) = (ANTEVERSION_RANGE_DEG, INCLINATION_RANGE_DEG);
    let d = |r: f64| r.to_degrees();
    InputError::check_range("anteversion_min_deg", d(anteversion_rad.0), a.0, a.1, "deg")?;
    InputError::check_range("anteversion_max_deg", d(anteversion_rad.1), d(anteversion_rad.0), a.1, "deg")?;
    InputError::check_range("inclination_min_deg", d(inclination_rad.0), i.0, i.1, "deg")?;
    InputError::check_range("inclination_max_deg", d(inclination_rad.1), d(inclination_rad.0), i.1, "deg")
}

impl Default for CupOrientation {
    /// The clinically recommended orientation for a normal spine, βInc 42°, βAnt 23°
    /// (Vigdorchik et al., as used in the paper §3.5, Fig. 13.A).
    fn default() -> Self {
        CupOrientation::from_degrees(42.0, 23.0)
    }
}

impl CupOrientation {
    /// From radiographic inclination and anteversion in degrees.
    pub fn from_degrees(inclination_deg: f64, anteversion_deg: f64) -> Self {
        CupOrientation { inclination_rad: inclination_deg.to_radians(), anteversion_rad: anteversion_deg.to_radians() }
    }

    pub fn inclination_deg(&self) -> f64 {
        self.inclination_rad.to_degrees()
    }

    pub fn anteversion_deg(&self) -> f64 {
        self.anteversion_rad.to_degrees()
    }

    /// Checks both angles are finite and in [`INCLINATION_RANGE_DEG`], [`ANTEVERSION_RANGE_DEG`].
    pub fn validate(&self) -> Result<(), InputError> {
        InputError::check_range("cup_inclination_deg", self.inclination_deg(), INCLINATION_RANGE_DEG.0, INCLINATION_RANGE_DEG.1, "deg")?;
        InputError::check_range("cup_anteversion_deg", self.anteversion_deg(), ANTEVERSION_RANGE_DEG.0, ANTEVERSION_RANGE_DEG.1, "deg")
    }

    /// The cup axis (unit vector out of the opening) in the pelvis frame of a right hip
    /// (x anterior, y superior, z lateral): n = (sin RA, −cos RA cos RI, cos RA sin RI).
    pub fn axis(&self) -> Vector3<f64> {
        let (sa, ca) = self.anteversion_rad.sin_cos();
        let (si, ci) = self.inclination_rad.sin_cos();
        Vector3::new(sa, -ca * ci, ca * si)
    }

    /// The radiographic angles of this cup (defined in the standing pelvis frame, whose axes are
    /// the body's when standing) read in the body's frame after the pelvis has tilted by
    /// `delta_tilt_rad` in the sagittal plane, posterior tilt positive (the PT convention): the
    /// cup axis turns with the pelvis, n' = R_z(Δ)·n. For the seated pelvis Δ = PT_seated −
    /// PT_standing (functional seated orientation); for an operating-table or navigation
    /// reference whose pelvic tilt is τ, Δ = τ − PT_standing (the target in that frame).
    ///
    /// sin RA' = cos Δ·sin RA + sin Δ·cos RA·cos RI and tan RI' = cos RA·sin RI /
    /// (cos Δ·cos RA·cos RI − sin Δ·sin RA): at Δ = 0, dRA'/dΔ = cos RI, about 0.7–0.77° of
    /// anteversion per degree of posterior tilt at 40–45° inclination — the tilt correction of
    /// Lembeck et al. 2005 (Acta Orthop 76:517), as used by Zhu, Wan & Dorr 2010 (Clin Orthop
    /// Relat Res 468:571). Posterior tilt opens the cup anteriorly.
    pub fn tilted(&self, delta_tilt_rad: f64) -> CupOrientation {
        let n = self.axis();
        let (s, c) = delta_tilt_rad.sin_cos();
        let turned = Vector3::new(c * n.x - s * n.y, s * n.x + c * n.y, n.z);
        CupOrientation::from_axis(&turned).expect("a unit axis turned stays a unit axis")
    }

    /// The radiographic angles of a cup axis (need not be normalised; must not be zero).
    /// Returns `None` for a zero or non-finite vector.
    pub fn from_axis(axis: &Vector3<f64>) -> Option<CupOrientation> {
        let norm = axis.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        let n = axis / norm;
        Some(CupOrientation { inclination_rad: n.z.atan2(-n.y), anteversion_rad: n.x.clamp(-1.0, 1.0).asin() })
    }

    /// Operative inclination and anteversion (Murray 1993):
    /// tan OA = tan RA / cos RI, sin OI = cos RA · sin RI.
    pub fn to_operative(&self) -> InclinationAnteversion {
        let (ri, ra) = (self.inclination_rad, self.anteversion_rad);
        InclinationAnteversion {
            inclination_rad: (ra.cos() * ri.sin()).clamp(-1.0, 1.0).asin(),
            anteversion_rad: ra.sin().atan2(ra.cos() * ri.cos()),
        }
    }

    /// Anatomic inclination and anteversion (Murray 1993):
    /// tan AA = tan RA / sin RI, cos AI = cos RA · cos RI.
    pub fn to_anatomic(&self) -> InclinationAnteversion {
        let (ri, ra) = (self.inclination_rad, self.anteversion_rad);
        InclinationAnteversion {
            inclination_rad: (ra.cos() * ri.cos()).clamp(-1.0, 1.0).acos(),
            anteversion_rad: ra.sin().atan2(ra.cos() * ri.sin()),
        }
    }

    /// From operative angles (Murray 1993, inverted): tan RI = tan OI / cos OA,
    /// sin RA = cos OI · sin OA.
    pub fn from_operative(op: InclinationAnteversion) -> CupOrientation {
        let (oi, oa) = (op.inclination_rad, op.anteversion_rad);
        CupOrientation {
            inclination_rad: oi.sin().atan2(oi.cos() * oa.cos()),
            anteversion_rad: (oi.cos() * oa.sin()).clamp(-1.0, 1.0).asin(),
        }
    }

    /// From anatomic angles (Murray 1993, inverted): tan RI = tan AI · cos AA,
    /// sin RA = sin AI · sin AA.
    pub fn from_anatomic(an: InclinationAnteversion) -> CupOrientation {
        let (ai, aa) = (an.inclination_rad, an.anteversion_rad);
        CupOrientation {
            inclination_rad: (ai.sin() * aa.cos()).atan2(ai.cos()),
            anteversion_rad: (ai.sin() * aa.sin()).clamp(-1.0, 1.0).asin(),
        }
    }

    /// The angles in any of the three definitions.
    pub fn in_definition(&self, definition: OrientationDefinition) -> InclinationAnteversion {
        match definition {
            OrientationDefinition::Radiographic => {
                InclinationAnteversion { inclination_rad: self.inclination_rad, anteversion_rad: self.anteversion_rad }
            }
            OrientationDefinition::Operative => self.to_operative(),
            OrientationDefinition::Anatomic => self.to_anatomic(),
        }
    }

    /// The cup orientation from angles given in any of the three definitions.
    pub fn from_definition(definition: OrientationDefinition, angles: InclinationAnteversion) -> CupOrientation {
        match definition {
            OrientationDefinition::Radiographic => {
                CupOrientation { inclination_rad: angles.inclination_rad, anteversion_rad: angles.anteversion_rad }
            }
            OrientationDefinition::Operative => CupOrientation::from_operative(angles),
            OrientationDefinition::Anatomic => CupOrientation::from_anatomic(angles),
        }
    }
}

#[cfg(test)]
mod tilt_tests {
    use super::*;

    #[test]
    fn a_tilted_pelvis_turns_the_cup_as_computed_by_hand() {
        // RI 40°, RA 20°, 10° posterior tilt: sin RA' = cos10·sin20 + sin10·cos20·cos40
        // = 0.336824 + 0.125000 → 27.5049°; tan RI' = cos20·sin40 / (cos10·cos20·cos40 − sin10·sin20)
        // = 0.604023 / 0.649520 → 42.9214°
        let t = CupOrientation::from_degrees(40.0, 20.0).tilted(10f64.to_radians());
        assert!((t.anteversion_deg() - 27.504875).abs() < 1e-5, "{}", t.anteversion_deg());
        assert!((t.inclination_deg() - 42.921409).abs() < 1e-5, "{}", t.inclination_deg());
        // anterior tilt closes it: RI 45°, RA 15°, −5° → 11.4379°, 44.1750°
        let t = CupOrientation::from_degrees(45.0, 15.0).tilted((-5f64).to_radians());
        assert!((t.anteversion_deg() - 11.437897).abs() < 1e-5 && (t.inclination_deg() - 44.174984).abs() < 1e-5);
        // no tilt, no change; a tilt and its opposite cancel
        let c = CupOrientation::from_degrees(42.0, 23.0);
        let back = c.tilted(0.3).tilted(-0.3);
        assert!((back.anteversion_rad - c.anteversion_rad).abs() < 1e-12 && (back.inclination_rad - c.inclination_rad).abs() < 1e-12);
    }

    #[test]
    fn anteversion_changes_by_cos_inclination_per_degree_of_tilt() {
        for inc in [30.0f64, 40.0, 45.0, 50.0] {
            let c = CupOrientation::from_degrees(inc, 20.0);
            let h = 1e-6;
            let slope = (c.tilted(h).anteversion_rad - c.tilted(-h).anteversion_rad) / (2.0 * h);
            assert!((slope - inc.to_radians().cos()).abs() < 1e-6, "{inc}: {slope}");
        }
    }
}
