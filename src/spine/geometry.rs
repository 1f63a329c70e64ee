//! Sagittal geometry of each lumbar functional spine unit and the ligament insertion points.
//!
//! Frame (per joint): origin at the joint's centre of rotation (COR), x anterior, y superior,
//! millimetres. The lower vertebra is fixed; the upper vertebra rotates about the COR by the
//! flexion angle θ (flexion positive: its top moves anteriorly, a rotation of −θ about z).
//!
//! Sources (values rounded to the millimetre; an idealised, symmetric vertebra, see docs/spine.md):
//! - Endplate (disc) depth 31–35 mm and spinal-canal depth ≈ 17 mm: Panjabi et al. 1992,
//!   "Human lumbar vertebrae: quantitative three-dimensional anatomy", Spine 17(3):299–306.
//! - Disc heights 8–12 mm, increasing caudally to L4–L5: Zhou et al. 2000 (Clin Biomech) and
//!   Frobin et al. 1997 (Clin Biomech) radiographic means, rounded.
//! - COR of flexion–extension in the posterior half of the disc, at the superior endplate of the
//!   lower vertebra: Pearcy & Bogduk 1988 (Spine 13:1033); placed at 35 % of the depth from
//!   the posterior wall.
//! - Spinous process ≈ 30–35 mm long behind the laminae (Panjabi 1992); ISL at its middle,
//!   SSL at its tip. Per-level rest lengths ≈ ALL 20, PLL 20, FL 16, CL 10, ISL 13, SSL 22 mm,
//!   the scale of the lengths tabulated by Pintar et al. 1992 / Chazal et al. 1985.

use super::ligament::Ligament;
use super::LumbarLevel;

/// Depth of the spinal canal (posterior vertebral wall to laminae), mm (Panjabi 1992, rounded).
pub const CANAL_DEPTH_MM: f64 = 17.0;
/// COR position as a fraction of the disc depth, measured anteriorly from the posterior wall
/// (Pearcy & Bogduk 1988: posterior half of the disc).
pub const COR_FRACTION_FROM_POSTERIOR: f64 = 0.35;
/// Distance from the laminae to the middle of the interspinous space (ISL), mm.
pub const ISL_FROM_LAMINA_MM: f64 = 18.0;
/// Distance from the laminae to the spinous-process tips (SSL), mm (Panjabi 1992, rounded).
pub const SSL_FROM_LAMINA_MM: f64 = 32.0;

/// One ligament's line of action: insertion on the lower vertebra and on the upper vertebra
/// (the latter in the reference configuration θ = 0), mm in the joint frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LigamentPath {
    pub ligament: Ligament,
    /// [x, y] mm, fixed.
    pub lower_mm: [f64; 2],
    /// [x, y] mm at θ = 0; rotates with the upper vertebra.
    pub upper_mm: [f64; 2],
}

impl LigamentPath {
    /// Rest (reference) length, mm.
    pub fn rest_length_mm(&self) -> f64 {
        let dx = self.upper_mm[0] - self.lower_mm[0];
        let dy = self.upper_mm[1] - self.lower_mm[1];
        (dx * dx + dy * dy).sqrt()
    }

    /// Elongation ε (mm) from the rest length when the upper vertebra is rotated by `theta_rad`
    /// from the geometric zero about the COR ([`rotate_upper`]).
    pub fn elongation_mm(&self, theta_rad: f64) -> f64 {
        self.stretched(theta_rad.sin(), theta_rad.cos()).elongation_mm
    }

    /// The path with the upper vertebra rotated by θ about the COR, given sin θ and cos θ (one
    /// pair serves a joint's six ligaments, [`rotate_upper_sin_cos`]): the one computation of a
    /// ligament's stretch that the passive torques (with dual numbers) and the scans of
    /// [`LigamentPath::elongation_mm`] share.
    #[inline]
    pub fn stretched<S: crate::scalar::Scalar>(&self, sin: S, cos: S) -> Stretch<S> {
        let (upper_mm, du) = rotate_upper_sin_cos(self.upper_mm, sin, cos);
        let (dx, dy) = (upper_mm[0] - self.lower_mm[0], upper_mm[1] - self.lower_mm[1]);
        let length_mm = (dx * dx + dy * dy).sqrt();
        Stretch {
            upper_mm,
            lower_to_upper_mm: [dx, dy],
            length_mm,
            elongation_mm: length_mm - self.rest_length_mm(),
            dlength_dtheta_mm: (dx * du[0] + dy * du[1]) / length_mm,
        }
    }
}

/// A ligament path at a rotation ([`LigamentPath::stretched`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stretch<S> {
    /// The upper insertion, rotated, mm.
    pub upper_mm: [S; 2],
    /// From the lower insertion to the upper, mm.
    pub lower_to_upper_mm: [S; 2],
    /// Its length ℓ, mm.
    pub length_mm: S,
    /// ε = ℓ − the rest length, mm.
    pub elongation_mm: S,
    /// dℓ/dθ, mm/rad (so dε/dt = dℓ/dθ · θ̇).
    pub dlength_dtheta_mm: S,
}

/// The geometry of one lumbar joint.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LevelGeometry {
    pub level: LumbarLevel,
    /// Antero-posterior depth of the disc (mean of the adjacent endplates), mm.
    pub disc_depth_mm: f64,
    /// Mean disc height, mm.
    pub disc_height_mm: f64,
    /// The COR lies this far anterior of the posterior vertebral wall, mm.
    pub cor_from_posterior_wall_mm: f64,
    /// ALL, PLL, FL, CL, ISL, SSL, in the order of [`Ligament::ALL`].
    pub paths: [LigamentPath; 6],
}

/// Disc depth and height per level (mm): Panjabi 1992 endplate depths, Zhou 2000 / Frobin 1997
/// disc heights, rounded. L1–T12 uses the T12/L1 endplates.
fn depth_height_mm(level: LumbarLevel) -> (f64, f64) {
    match level {
        LumbarLevel::L1T12 => (31.0, 8.0),
        LumbarLevel::L2L1 => (33.0, 9.0),
        LumbarLevel::L3L2 => (34.0, 10.0),
        LumbarLevel::L4L3 => (35.0, 11.0),
        LumbarLevel::L5L4 => (35.0, 12.0),
        LumbarLevel::S1L5 => (34.0, 11.0),
    }
}

/// The geometry of `level` (a few flops; no allocation).
pub fn level_geometry(level: LumbarLevel) -> LevelGeometry {
    let (d, h) = depth_height_mm(level);
    let xc = COR_FRACTION_FROM_POSTERIOR * d;
    let x_all = d - xc; // anterior body surface
    let x_pll = -xc; // posterior body surface
    let x_fl = -xc - CANAL_DEPTH_MM; // laminae
    let x_cl = x_fl + 2.0; // facet capsules, just anterior of the laminae
    let x_isl = x_fl - ISL_FROM_LAMINA_MM;
    let x_ssl = x_fl - SSL_FROM_LAMINA_MM;
    let path = |ligament, lower: [f64; 2], upper: [f64; 2]| LigamentPath { ligament, lower_mm: lower, upper_mm: upper };
    LevelGeometry {
        level,
        disc_depth_mm: d,
        disc_height_mm: h,
        cor_from_posterior_wall_mm: xc,
        paths: [
            // Longitudinal ligaments: 5 mm into each vertebral body from the endplates.
            path(Ligament::All, [x_all, -5.0], [x_all, h + 5.0]),
            path(Ligament::Pll, [x_pll, -5.0], [x_pll, h + 5.0]),
            // Flavum: posterosuperior lamina below to anteroinferior lamina above.
            path(Ligament::Fl, [x_fl, -2.0], [x_fl, h + 4.0]),
            // Capsule across the facet joint, which lies above the disc.
            path(Ligament::Cl, [x_cl, h / 2.0 + 2.0], [x_cl, h / 2.0 + 12.0]),
            // Between the spinous processes (they lie caudal to the bodies).
            path(Ligament::Isl, [x_isl, -6.0], [x_isl, 7.0]),
            path(Ligament::Ssl, [x_ssl, -10.0], [x_ssl, 12.0]),
        ],
    }
}

/// Position (mm) of the upper insertion `p` after a flexion rotation `theta_rad` about the COR,
/// and its derivative with respect to θ.
#[inline]
pub fn rotate_upper<S: crate::scalar::Scalar>(p: [f64; 2], theta_rad: S) -> ([S; 2], [S; 2]) {
    rotate_upper_sin_cos(p, theta_rad.sin(), theta_rad.cos())
}

/// [`rotate_upper`] with sin θ and cos θ given (shared by the six ligaments of a joint).
#[inline]
pub fn rotate_upper_sin_cos<S: crate::scalar::Scalar>(p: [f64; 2], s: S, c: S) -> ([S; 2], [S; 2]) {
    let (x, y) = (p[0], p[1]);
    // R(−θ)·p: flexion turns +y toward +x.
    let u = [c * x + s * y, c * y - s * x];
    let du = [c * y - s * x, -(c * x) - s * y];
    (u, du)
}
