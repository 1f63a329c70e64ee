//! A predicted sit-to-stand against a measured one: the paper's Eq. (12) and Table 8.
//!
//! The paper validates its prediction against motion capture joint by joint (§3.1, Table 8):
//!
//! ```text
//!   RMS = (1/n_g) Σᵢ √((q_i^opt − q_i^exp)²)                           Eq. (12)
//! ```
//!
//! summed over the n_g grid points of the optimisation. As printed, √(x²) = |x|, so Eq. (12) is
//! the *mean absolute* difference, not a root mean square; both are reported
//! ([`JointComparison::eq12_deg`] and [`JointComparison::rms_deg`]) so that neither reading is
//! lost. The measured curve is interpolated linearly (in % of motion) onto the prediction's grid,
//! as Eq. (12) evaluates at the grid points; it must therefore cover the whole motion, 0 to 100 %.

use crate::error::InputError;
use crate::model::JOINT_NAMES;
use crate::sts::StsResult;

/// Measured angles, in degrees, over the motion in % (0 sitting, 100 standing).
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredMotion {
    /// Strictly increasing, from 0 to 100.
    pub percent_motion: Vec<f64>,
    /// One curve per measured quantity, named as [`comparable_names`] lists, each as long as
    /// `percent_motion`.
    pub curves: Vec<(String, Vec<f64>)>,
}

/// One quantity compared: ranges of motion (max − min) and the differences over the grid.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct JointComparison {
    pub name: String,
    pub predicted_range_deg: f64,
    pub measured_range_deg: f64,
    /// Eq. (12) as printed: mean of |predicted − measured| over the prediction's grid points.
    pub eq12_deg: f64,
    /// The root mean square of the same differences.
    pub rms_deg: f64,
    /// The largest |predicted − measured| and where (% motion).
    pub max_abs_deg: f64,
    pub max_abs_percent: f64,
}

/// What a measured curve may be called: the ten joints of `hipspine model` (ankle, knee, hip,
/// S1-L5 … T6-T5) and the spinopelvic angles `pelvic_tilt` and `lumbar_lordosis`.
pub fn comparable_names() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = JOINT_NAMES.to_vec();
    v.extend(["pelvic_tilt", "lumbar_lordosis"]);
    v
}

/// Eq. (12) as printed, (1/n) Σ √((a − b)²), over paired samples.
pub fn eq12(predicted: &[f64], measured: &[f64]) -> Result<f64, InputError> {
    check_pairs(predicted, measured)?;
    Ok(predicted.iter().zip(measured).map(|(a, b)| ((a - b) * (a - b)).sqrt()).sum::<f64>() / predicted.len() as f64)
}

/// √((1/n) Σ (a − b)²) over paired samples.
pub fn rms(predicted: &[f64], measured: &[f64]) -> Result<f64, InputError> {
    check_pairs(predicted, measured)?;
    Ok((predicted.iter().zip(measured).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / predicted.len() as f64).sqrt())
}

fn check_pairs(a: &[f64], b: &[f64]) -> Result<(), InputError> {
    if a.is_empty() || a.len() != b.len() {
        return Err(InputError::new("samples", format!("need the same number of predicted and measured samples, at least one; got {} and {}", a.len(), b.len())));
    }
    if let Some(i) = a.iter().chain(b).position(|v| !v.is_finite()) {
        return Err(InputError::new("samples", format!("sample {i} is not a finite number")));
    }
    Ok(())
}

/// The largest measured angle accepted (°): a joint or segment angle beyond ±180° is not one.
pub const MAX_MEASURED_ANGLE_DEG: f64 = 180.0;

impl MeasuredMotion {
    /// Checks the grid (0 … 100 %, strictly increasing, at least 2 samples), the names and the
    /// lengths; every error names the curve or the sample.
    pub fn validate(&self) -> Result<(), InputError> {
        let p = &self.percent_motion;
        if p.len() < 2 {
            return Err(InputError::new("percent_motion", format!("needs at least 2 samples, got {}", p.len())));
        }
        if let Some(i) = p.iter().position(|v| !v.is_finite()) {
            return Err(InputError::new("percent_motion", format!("sample {} is not a finite number", i + 1)));
        }
        if let Some(i) = (1..p.len()).find(|&i| p[i] <= p[i - 1]) {
            return Err(InputError::new("percent_motion", format!("must increase strictly: sample {} ({}) follows {}", i + 1, p[i], p[i - 1])));
        }
        if p[0].abs() > 1e-9 || (p[p.len() - 1] - 100.0).abs() > 1e-9 {
            return Err(InputError::new(
                "percent_motion",
                format!("must run from 0 (sitting) to 100 (standing), got {} to {}", p[0], p[p.len() - 1]),
            ));
        }
        if self.curves.is_empty() {
            return Err(InputError::new("curves", format!("no measured angle; expected any of {}", comparable_names().join(", "))));
        }
        let names = comparable_names();
        for (k, (name, v)) in self.curves.iter().enumerate() {
            if !names.contains(&name.as_str()) {
                return Err(InputError::new(name.clone(), format!("unknown angle; expected one of {}", names.join(", "))));
            }
            if self.curves[..k].iter().any(|(n, _)| n == name) {
                return Err(InputError::new(name.clone(), "is given twice"));
            }
            if v.len() != p.len() {
                return Err(InputError::new(name.clone(), format!("has {} samples, percent_motion has {}", v.len(), p.len())));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(InputError::new(name.clone(), format!("sample {} is not a finite number", i + 1)));
            }
            // a joint angle in degrees lies within ±180°; beyond it the column is not degrees
            if let Some(i) = v.iter().position(|x| x.abs() > MAX_MEASURED_ANGLE_DEG) {
                return Err(InputError::new(
                    name.clone(),
                    format!("sample {} is {}°: angles are in degrees, between -{MAX_MEASURED_ANGLE_DEG} and {MAX_MEASURED_ANGLE_DEG}", i + 1, v[i]),
                ));
            }
        }
        Ok(())
    }

    /// Curve `k` at `percent` (linear interpolation; `percent` within 0 … 100).
    fn at(&self, k: usize, percent: f64) -> f64 {
        let p = &self.percent_motion;
        let v = &self.curves[k].1;
        let j = p.partition_point(|&x| x <= percent).clamp(1, p.len() - 1);
        let s = (percent - p[j - 1]) / (p[j] - p[j - 1]);
        v[j - 1] + s * (v[j] - v[j - 1])
    }
}

/// The prediction's curve of a comparable quantity (degrees).
fn predicted_curve<'a>(result: &'a StsResult, name: &str) -> &'a [f64] {
    match name {
        "pelvic_tilt" => &result.pelvic_tilt_deg,
        "lumbar_lordosis" => &result.lumbar_lordosis_deg,
        joint => &result.joint_angles_deg[joint],
    }
}

fn range(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
}

/// Every measured curve against the prediction, at the prediction's grid points (Eq. 12).
pub fn compare(result: &StsResult, measured: &MeasuredMotion) -> Result<Vec<JointComparison>, InputError> {
    measured.validate()?;
    let grid = &result.percent_motion;
    measured
        .curves
        .iter()
        .enumerate()
        .map(|(k, (name, values))| {
            let predicted = predicted_curve(result, name);
            let at_grid: Vec<f64> = grid.iter().map(|&p| measured.at(k, p)).collect();
            let (i_max, max_abs) = predicted
                .iter()
                .zip(&at_grid)
                .map(|(a, b)| (a - b).abs())
                .enumerate()
                .fold((0, 0.0), |best, (i, d)| if d > best.1 { (i, d) } else { best });
            Ok(JointComparison {
                name: name.clone(),
                predicted_range_deg: range(predicted),
                measured_range_deg: range(values),
                eq12_deg: eq12(predicted, &at_grid)?,
                rms_deg: rms(predicted, &at_grid)?,
                max_abs_deg: max_abs,
                max_abs_percent: grid[i_max],
            })
        })
        .collect()
}

/// Reads a measured motion from CSV text: a header naming the columns, the first `percent`
/// (% motion, 0 … 100), the others any of [`comparable_names`], in degrees; then one row per
/// sample. Blank lines and lines starting with `#` are skipped. Errors name the line and column.
pub fn parse_measured_csv(text: &str) -> Result<MeasuredMotion, InputError> {
    // spreadsheets write "CSV UTF-8" with a byte-order mark first
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_ln, header)) = lines.next() else {
        return Err(InputError::new("csv", "is empty; expected a header `percent,<angle>,…` and rows"));
    };
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    if names.first().map(String::as_str) != Some("percent") || names.len() < 2 {
        return Err(InputError::new(
            "csv",
            format!(
                "line {}: the header must be `percent` then one or more of {}, got `{}`",
                header_ln + 1,
                comparable_names().join(", "),
                header.trim()
            ),
        ));
    }
    let mut percent = Vec::new();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len() - 1];
    for (ln, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(InputError::new("csv", format!("line {}: expected {} columns, got {}", ln + 1, names.len(), fields.len())));
        }
        for (c, f) in fields.iter().enumerate() {
            let v = f
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| InputError::new("csv", format!("line {}, column {} (`{}`): `{f}` is not a finite number", ln + 1, c + 1, names[c])))?;
            if c == 0 {
                percent.push(v);
            } else {
                columns[c - 1].push(v);
            }
        }
    }
    let m = MeasuredMotion { percent_motion: percent, curves: names[1..].iter().cloned().zip(columns).collect() };
    m.validate()?;
    Ok(m)
}
