//! `hipspine model` (segments, joints, URDF) and `hipspine inverse-dynamics` (torques from a CSV
//! of states).

use crate::args::Args;
use hipspine::planner::schema::InputSchema;
use hipspine::model::{self as skeleton, Model, Patient, JOINT_NAMES, JOINT_POSITIVE, N_JOINTS};
use hipspine::spine::SpineCondition;
use std::fmt::Write as _;

/// The patient from `--height-cm` and `--mass-kg` (defaults: participant 2 of the paper).
fn patient_from(args: &Args) -> Result<Patient, String> {
    let d = Patient::default();
    let schema = InputSchema::current();
    Ok(Patient { height_cm: args.field(&schema, "height_cm", d.height_cm)?, mass_kg: args.field(&schema, "mass_kg", d.mass_kg)? })
}

/// `hipspine model [--height-cm H] [--mass-kg M] [--urdf]`.
pub fn run_model(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["urdf", "json"])?;
    let patient = patient_from(&args)?;
    let (urdf, json) = (args.flag("urdf"), args.flag("json"));
    args.finish()?;
    if urdf && json {
        return Err("choose one of --urdf and --json".into());
    }
    let model = Model::new(&patient, &SpineCondition::default()).map_err(|e| e.to_string())?;
    if json {
        println!("{}", serde_json::to_string_pretty(&model_json(&model)).map_err(|e| e.to_string())?);
    } else {
        print!("{}", if urdf { urdf_text(&model) } else { describe(&model) });
    }
    Ok(())
}

/// What [`describe`] prints, as JSON (SI units, angles in degrees).
fn model_json(model: &Model) -> serde_json::Value {
    let b = model.joint_bounds();
    let f = model.feet;
    serde_json::json!({
        "patient": {"height_cm": model.patient.height_cm, "mass_kg": model.patient.mass_kg},
        "total_mass_kg": model.total_mass_kg(),
        "segments": model.segments.iter().map(|seg| serde_json::json!({
            "name": seg.name, "length_m": seg.length_m(), "mass_kg": seg.mass_kg,
            "inertia_kg_m2": seg.inertia_kg_m2, "com_m": seg.com_m,
        })).collect::<Vec<_>>(),
        "feet": {"mass_kg": f.mass_kg, "com_m": f.com_m, "heel_x_m": f.heel_x_m, "toe_x_m": f.toe_x_m, "ankle_height_m": f.ankle_height_m},
        "joints": (0..N_JOINTS).map(|i| serde_json::json!({
            "index": i, "name": JOINT_NAMES[i], "positive": JOINT_POSITIVE[i], "sign": model.joint_sign[i],
            "offset_deg": model.joint_offset_rad[i].to_degrees(),
            "bounds_deg": [b[i].0.to_degrees(), b[i].1.to_degrees()],
        })).collect::<Vec<_>>(),
    })
}

/// The human-readable description: segments and joints.
pub fn describe(model: &Model) -> String {
    let mut s = String::new();
    let p = model.patient;
    let _ = writeln!(s, "Patient: height {} cm, mass {} kg (model total {:.2} kg)", p.height_cm, p.mass_kg, model.total_mass_kg());
    let _ = writeln!(s, "Frames: x anterior, y superior, origin at the ankle; body frames at the proximal joint.\n");
    let _ = writeln!(s, "SEGMENTS");
    let _ = writeln!(s, "{:<12} {:>9} {:>9} {:>12} {:>16}", "body", "length_m", "mass_kg", "Iz_kg_m2", "com_m (x, y)");
    for seg in &model.segments {
        let _ = writeln!(
            s,
            "{:<12} {:>9.4} {:>9.3} {:>12.5} {:>7.4}, {:>7.4}",
            seg.name,
            seg.length_m(),
            seg.mass_kg,
            seg.inertia_kg_m2,
            seg.com_m[0],
            seg.com_m[1]
        );
    }
    let f = model.feet;
    let _ = writeln!(
        s,
        "{:<12} {:>9.4} {:>9.3} {:>12} {:>7.4}, {:>7.4}   (fixed; heel x {:.4} m, toe x {:.4} m, ankle height {:.4} m)",
        "feet",
        f.toe_x_m - f.heel_x_m,
        f.mass_kg,
        "-",
        f.com_m[0],
        f.com_m[1],
        f.heel_x_m,
        f.toe_x_m,
        f.ankle_height_m
    );
    let _ = writeln!(s, "\nJOINTS (revolute about z; child rotation relative to parent = offset + sign * q)");
    let _ = writeln!(s, "{:>5} {:<8} {:<36} {:>5} {:>10} {:>18}", "index", "name", "positive q", "sign", "offset_deg", "bounds_deg");
    let b = model.joint_bounds();
    for i in 0..N_JOINTS {
        let _ = writeln!(
            s,
            "{:>5} {:<8} {:<36} {:>5} {:>10.2} {:>8.2} … {:>6.2}",
            i,
            JOINT_NAMES[i],
            JOINT_POSITIVE[i],
            if model.joint_sign[i] > 0.0 { "+1" } else { "-1" },
            model.joint_offset_rad[i].to_degrees(),
            b[i].0.to_degrees(),
            b[i].1.to_degrees()
        );
    }
    let _ = writeln!(s, "\nPassive elements: lumbar discs and ligaments at S1-L5 … L1-T12; none at ankle, knee, hip, T6-T5.");
    s
}

fn xml_inertial(s: &mut String, mass: f64, com: [f64; 2], izz: f64) {
    let _ = writeln!(s, "    <inertial>");
    let _ = writeln!(s, "      <origin xyz=\"{:.6} {:.6} 0\" rpy=\"0 0 0\"/>", com[0], com[1]);
    let _ = writeln!(s, "      <mass value=\"{mass:.6}\"/>");
    // Only I_zz is modelled (sagittal plane); ixx = iyy = izz keeps the tensor physical.
    let _ = writeln!(s, "      <inertia ixx=\"{izz:.6}\" ixy=\"0\" ixz=\"0\" iyy=\"{izz:.6}\" iyz=\"0\" izz=\"{izz:.6}\"/>");
    let _ = writeln!(s, "    </inertial>");
}

/// The skeleton as URDF: feet fixed to the world, ten revolute joints about z.
pub fn urdf_text(model: &Model) -> String {
    let mut s = String::new();
    let p = model.patient;
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- hipspine 10-DoF sagittal skeleton: height {} cm, mass {} kg. Frames: x anterior, y superior, z = x cross y, to the right (ISB).\n     Gravity: {} m/s^2 along -y (URDF has no gravity element; set it so in the simulator).\n     Only izz is modelled; ixx and iyy are set equal to it. Joint effort/velocity limits are placeholders. -->",
        p.height_cm, p.mass_kg, model.gravity_m_s2
    );
    let _ = writeln!(s, "<robot name=\"hipspine\">");
    let _ = writeln!(s, "  <link name=\"world\"/>");
    let _ = writeln!(s, "  <link name=\"feet\">");
    xml_inertial(&mut s, model.feet.mass_kg, model.feet.com_m, 1e-6);
    let _ = writeln!(s, "  </link>");
    let _ = writeln!(s, "  <joint name=\"ground\" type=\"fixed\">\n    <parent link=\"world\"/>\n    <child link=\"feet\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n  </joint>");
    let bounds = model.joint_bounds();
    let mut parent = "feet";
    let mut origin = [0.0, 0.0];
    for i in 0..N_JOINTS {
        let seg = &model.segments[i];
        let _ = writeln!(s, "  <link name=\"{}\">", seg.name);
        xml_inertial(&mut s, seg.mass_kg, seg.com_m, seg.inertia_kg_m2);
        let _ = writeln!(s, "  </link>");
        // child rotation = offset + sign·q: the offset goes into rpy, the sign into the axis;
        // the limits are in q, mapped to the joint variable along that axis (same value).
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"revolute\">", JOINT_NAMES[i]);
        let _ = writeln!(s, "    <parent link=\"{parent}\"/>\n    <child link=\"{}\"/>", seg.name);
        let _ = writeln!(s, "    <origin xyz=\"{:.6} {:.6} 0\" rpy=\"0 0 {:.6}\"/>", origin[0], origin[1], model.joint_offset_rad[i]);
        let _ = writeln!(s, "    <axis xyz=\"0 0 {}\"/>", if model.joint_sign[i] > 0.0 { "1" } else { "-1" });
        let _ = writeln!(s, "    <limit lower=\"{:.6}\" upper=\"{:.6}\" effort=\"1000\" velocity=\"20\"/>", bounds[i].0, bounds[i].1);
        let _ = writeln!(s, "  </joint>");
        parent = seg.name;
        origin = seg.tip_m;
    }
    let _ = writeln!(s, "</robot>");
    s
}

/// `hipspine inverse-dynamics --input states.csv [--no-passive] [--height-cm H] [--mass-kg M]`.
pub fn run_inverse_dynamics(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["no-passive", "json"])?;
    let patient = patient_from(&args)?;
    let (no_passive, json) = (args.flag("no-passive"), args.flag("json"));
    let input = args.string("input");
    args.finish()?;
    let input = input.ok_or("`--input` is required: a CSV file of q(10), qd(10), qdd(10) per row (rad)")?;
    let model = Model::new(&patient, &SpineCondition::default()).map_err(|e| e.to_string())?;
    let text = std::fs::read_to_string(&input).map_err(|e| format!("`--input`: cannot read `{input}`: {e}"))?;
    let rows = parse_states(&text).map_err(|e| format!("`{input}`: {e}"))?;
    let torques: Vec<[f64; N_JOINTS]> = rows.iter().map(|(q, qd, qdd)| skeleton::residual(&model, q, qd, qdd, !no_passive)).collect();
    if json {
        let v = serde_json::json!({"joints": JOINT_NAMES, "passive_subtracted": !no_passive, "torques_nm": torques});
        println!("{}", serde_json::to_string(&v).map_err(|e| e.to_string())?);
        return Ok(());
    }
    let mut out = String::new();
    let _ = writeln!(out, "{}", JOINT_NAMES.map(|n| format!("{n}_Nm")).join(","));
    for tau in &torques {
        let _ = writeln!(out, "{}", tau.map(|t| format!("{t:.6}")).join(","));
    }
    print!("{out}");
    Ok(())
}

type State = ([f64; N_JOINTS], [f64; N_JOINTS], [f64; N_JOINTS]);

/// Rows of 30 numbers (q, q̇, q̈ in rad, rad/s, rad/s²). Blank lines and lines starting with `#`
/// are skipped; a first line with no number in it is a header. Errors name the line and column.
pub fn parse_states(text: &str) -> Result<Vec<State>, String> {
    let mut rows = Vec::new();
    let mut first = true;
    for (ln, line) in text.lines().enumerate() {
        let line_no = ln + 1;
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = t.split(',').map(str::trim).collect();
        if first && fields.iter().all(|f| f.parse::<f64>().is_err()) {
            first = false;
            continue; // header
        }
        first = false;
        if fields.len() != 3 * N_JOINTS {
            return Err(format!("line {line_no}: expected 30 columns (q 1-10, qd 11-20, qdd 21-30), got {}", fields.len()));
        }
        let mut v = [0.0; 3 * N_JOINTS];
        for (c, f) in fields.iter().enumerate() {
            v[c] = match f.parse::<f64>() {
                Ok(x) if x.is_finite() => x,
                _ => return Err(format!("line {line_no}, column {}: `{f}` is not a finite number", c + 1)),
            };
        }
        rows.push((
            std::array::from_fn(|i| v[i]),
            std::array::from_fn(|i| v[N_JOINTS + i]),
            std::array::from_fn(|i| v[2 * N_JOINTS + i]),
        ));
    }
    if rows.is_empty() {
        return Err("no data rows (expected rows of 30 numbers: q, qd, qdd)".into());
    }
    Ok(rows)
}
