//! The 10-DoF skeletal model: mass properties, kinematics, dynamics (Eq. 7) and derivatives.
#![allow(clippy::needless_range_loop)] // matrices and vectors indexed together, as in the equations

use hipspine::model::{self, Model, Patient, HEIGHT_RANGE_CM, MASS_RANGE_KG, N_JOINTS};
use hipspine::scalar::{Dual, Scalar};
use hipspine::spine::SpineCondition;

const N: usize = N_JOINTS;

/// A small deterministic generator (no external crates): uniform in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn posture(&mut self, m: &Model) -> [f64; N] {
        let b = m.joint_bounds();
        std::array::from_fn(|i| b[i].0 + (b[i].1 - b[i].0) * self.next())
    }
    fn vec(&mut self, scale: f64) -> [f64; N] {
        std::array::from_fn(|_| scale * (2.0 * self.next() - 1.0))
    }
}

fn matvec(m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| (0..N).map(|j| m[i][j] * v[j]).sum())
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_over_random_postures() {
    let m = Model::default_patient();
    let mut rng = Lcg(1);
    for _ in 0..200 {
        let q = rng.posture(&m);
        let mm = model::mass_matrix(&m, &q);
        for i in 0..N {
            for j in 0..N {
                assert!((mm[i][j] - mm[j][i]).abs() < 1e-12);
            }
        }
        let mat = nalgebra::SMatrix::<f64, N, N>::from_fn(|i, j| mm[i][j]);
        let eig = mat.symmetric_eigenvalues();
        assert!(eig.min() > 1e-6, "min eigenvalue {}", eig.min());
    }
}

#[test]
fn inverse_dynamics_equals_m_qdd_plus_c_plus_g() {
    let m = Model::default_patient();
    let mut rng = Lcg(2);
    for _ in 0..100 {
        let (q, qd, qdd) = (rng.posture(&m), rng.vec(3.0), rng.vec(20.0));
        let id = model::inverse_dynamics(&m, &q, &qd, &qdd);
        let mq = matvec(&model::mass_matrix(&m, &q), &qdd);
        let cg = model::bias_forces(&m, &q, &qd);
        let rhs: Vec<f64> = (0..N).map(|i| mq[i] + cg[i]).collect();
        assert!(max_abs_diff(&id, &rhs) < 1e-9 * (1.0 + id.iter().map(|v| v.abs()).fold(0.0, f64::max)));
    }
}

#[test]
fn gravity_torques_are_the_gradient_of_potential_energy() {
    // G(q) = ∂V/∂q, an independent check of the RNEA's gravity terms.
    let m = Model::default_patient();
    let mut rng = Lcg(3);
    for _ in 0..20 {
        let q = rng.posture(&m);
        let g = model::gravity_forces(&m, &q);
        for j in 0..N {
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[j] += h;
            qm[j] -= h;
            let fd = (model::potential_energy(&m, &qp) - model::potential_energy(&m, &qm)) / (2.0 * h);
            assert!((g[j] - fd).abs() < 1e-5 * (1.0 + fd.abs()), "joint {j}: {} vs {fd}", g[j]);
        }
    }
}

#[test]
fn static_ankle_torque_is_body_weight_times_com_lever() {
    // Known answer: standing still, the ankle moment of the moving bodies is g Σ m x_c; a
    // dorsiflexion torque (sign −1 to the z-rotation) is its negative.
    let m = Model::default_patient();
    let mut rng = Lcg(4);
    let q = rng.posture(&m);
    let k = model::kinematics(&m, &q);
    let lever: f64 = (0..N).map(|i| m.segments[i].mass_kg * k.com_positions[i][0]).sum();
    let g = model::gravity_forces(&m, &q);
    assert!((g[0] + 9.81 * lever).abs() < 1e-9);
}

#[test]
fn forward_then_inverse_dynamics_round_trips() {
    let m = Model::default_patient();
    let mut rng = Lcg(5);
    for with_passive in [false, true] {
        for _ in 0..50 {
            let (q, qd, u) = (rng.posture(&m), rng.vec(2.0), rng.vec(100.0));
            let qdd = model::forward_dynamics(&m, &q, &qd, &u, with_passive).unwrap();
            let r = model::residual(&m, &q, &qd, &qdd, with_passive);
            assert!(max_abs_diff(&r, &u) < 1e-8, "{r:?} vs {u:?}");
        }
    }
}

fn rk4_free_fall(m: &Model, q0: [f64; N], t_end: f64, steps: usize) -> ([f64; N], [f64; N]) {
    let f = |q: &[f64; N], qd: &[f64; N]| model::forward_dynamics(m, q, qd, &[0.0; N], false).unwrap();
    let dt = t_end / steps as f64;
    let (mut q, mut v) = (q0, [0.0; N]);
    let add = |a: &[f64; N], b: &[f64; N], s: f64| -> [f64; N] { std::array::from_fn(|i| a[i] + s * b[i]) };
    for _ in 0..steps {
        let k1q = v;
        let k1v = f(&q, &v);
        let k2q = add(&v, &k1v, dt / 2.0);
        let k2v = f(&add(&q, &k1q, dt / 2.0), &k2q);
        let k3q = add(&v, &k2v, dt / 2.0);
        let k3v = f(&add(&q, &k2q, dt / 2.0), &k3q);
        let k4q = add(&v, &k3v, dt);
        let k4v = f(&add(&q, &k3q, dt), &k4q);
        q = std::array::from_fn(|i| q[i] + dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]));
        v = std::array::from_fn(|i| v[i] + dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]));
    }
    (q, v)
}

#[test]
fn free_fall_conserves_energy_to_the_order_of_rk4() {
    // Passive elements and damping off, no torques: E = T + V is constant; RK4's error falls
    // ~16× per halving of the step.
    let m = Model::default_patient();
    let mut rng = Lcg(6);
    let q0 = rng.posture(&m);
    let e0 = model::potential_energy(&m, &q0);
    let t_end = 0.3;
    let mut errs = Vec::new();
    for steps in [300, 600, 1200] {
        let (q, v) = rk4_free_fall(&m, q0, t_end, steps);
        let e = model::kinetic_energy(&m, &q, &v) + model::potential_energy(&m, &q);
        errs.push((e - e0).abs());
    }
    eprintln!("free-fall energy error for 300/600/1200 RK4 steps: {errs:?}");
    // something actually moved: the kinetic energy is large against the errors
    let (q, v) = rk4_free_fall(&m, q0, t_end, 300);
    assert!(model::kinetic_energy(&m, &q, &v) > 1.0);
    assert!(errs[2] < 1e-4, "{errs:?}");
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(ratio > 8.0 && ratio < 40.0, "error ratio {ratio} ({errs:?}): not fourth order");
    }
}

#[test]
#[allow(clippy::approx_constant)] // 6.28 kg is Table 3, not 2π
fn default_patient_masses_and_inertias_agree_with_table3() {
    // Paper Table 3 (participant 2): one leg's shank and thigh, doubled for the sagittal model.
    let m = Model::default_patient();
    let s = &m.segments;
    let expect = [
        (2.0 * 5.22, 2.0 * 0.0567),
        (2.0 * 6.28, 2.0 * 0.0875),
        (7.84, 0.0060),
        (2.65, 0.0013),
        (1.98, 0.0011),
        (2.36, 0.0018),
        (2.05, 0.0014),
    ];
    for (i, (mass, inertia)) in expect.iter().enumerate() {
        assert!((s[i].mass_kg - mass).abs() < 1e-9, "{}", s[i].name);
        assert!((s[i].inertia_kg_m2 - inertia).abs() < 1e-12, "{}", s[i].name);
    }
    // L1 + thorax = the "L1–T6" row
    assert!((s[7].mass_kg + s[8].mass_kg - 8.62).abs() < 1e-9);
    assert!((s[7].inertia_kg_m2 + s[8].inertia_kg_m2 - 0.0191).abs() < 1e-12);
    // upper trunk = "T6–Head" (7.22 kg) + the arms; with the feet the total is 61.62 kg
    let arms = 61.62 - 44.22 - 11.50 - m.feet.mass_kg;
    assert!((s[9].mass_kg - 7.22 - arms).abs() < 1e-9);
    assert!((m.total_mass_kg() - 61.62).abs() < 1e-9);
}

#[test]
fn standing_centre_of_mass_is_over_the_feet_at_the_usual_height() {
    // Quiet standing with a neutral spine: the whole-body COM lies about 55–57 % of stature
    // above the floor (Winter 2009: 0.55–0.56 H) and over the foot.
    let m = Model::default_patient();
    let k = model::kinematics(&m, &[0.0; N]);
    let h = 1.76;
    let com_height = (k.whole_body_com[1] + m.feet.ankle_height_m) / h;
    eprintln!("standing COM {:?} m, {com_height:.4} H above the floor", k.whole_body_com);
    assert!(com_height > 0.53 && com_height < 0.59, "COM height {com_height} H");
    assert!(k.whole_body_com[0] > m.feet.heel_x_m && k.whole_body_com[0] < m.feet.toe_x_m);
    // the vertex is near the stature
    let vertex = (k.vertex[1] + m.feet.ankle_height_m) / h;
    assert!(vertex > 0.95 && vertex < 1.03, "vertex {vertex} H");
    // clinical angles at the neutral posture, from their published sources (the kinematics must
    // reproduce the shape it was built from): standing PT 13.5° and PI 53°, the means of
    // Mac-Thiong et al. 2011; SS = PI − PT (the radiographic identity, not the code's constant);
    // LL 60° = the neutral segmental lordosis 24+16+10+6+3+1° (Bernhardt & Bridwell 1989).
    let (pt, ss) = (k.pelvic_tilt.to_degrees(), k.sacral_slope.to_degrees());
    assert!((pt - 13.5).abs() < 1e-9, "{pt}");
    assert!((pt + ss - 53.0).abs() < 1e-9, "PT + SS = PI: {pt} + {ss}");
    assert!((k.lumbar_lordosis.to_degrees() - 60.0).abs() < 1e-9);
}

#[test]
fn other_patients_scale_and_keep_their_total_mass() {
    let ((hlo, hhi), (mlo, mhi)) = (HEIGHT_RANGE_CM, MASS_RANGE_KG);
    for (h, bm) in [(150.0, 45.0), (190.0, 110.0), (hlo, mhi), (hhi, mlo)] {
        let m = Model::new(&Patient { height_cm: h, mass_kg: bm }, &SpineCondition::default()).unwrap();
        assert!((m.total_mass_kg() - bm).abs() < 1e-9);
        assert!(m.segments.iter().all(|s| s.mass_kg > 0.0 && s.inertia_kg_m2 > 0.0));
    }
    let tall = Model::new(&Patient { height_cm: 190.0, mass_kg: 61.62 }, &SpineCondition::default()).unwrap();
    let base = Model::default_patient();
    assert!((tall.segments[0].length_m() / base.segments[0].length_m() - 190.0 / 176.0).abs() < 1e-12);
}

#[test]
fn bad_patients_are_rejected_naming_value_and_range() {
    // the ranges are the constants the core holds (the corners are accepted by
    // other_patients_scale_and_keep_their_total_mass); just outside is refused, by name and range
    let ((hlo, hhi), (mlo, mhi)) = (HEIGHT_RANGE_CM, MASS_RANGE_KG);
    let e = Model::new(&Patient { height_cm: hhi + 1.0, mass_kg: 70.0 }, &SpineCondition::default()).unwrap_err();
    assert_eq!(e.to_string(), format!("`height_cm`: must be between {hlo} and {hhi} cm, got {}", hhi + 1.0));
    let e = Model::new(&Patient { height_cm: 170.0, mass_kg: mlo - 1.0 }, &SpineCondition::default()).unwrap_err();
    assert_eq!(e.to_string(), format!("`mass_kg`: must be between {mlo} and {mhi} kg, got {}", mlo - 1.0));
    assert!(Model::new(&Patient { height_cm: f64::INFINITY, mass_kg: 70.0 }, &SpineCondition::default()).is_err());
    let bad_spine = SpineCondition { stiffness_factor: 5.0, fused: vec![] };
    assert!(Model::new(&Patient::default(), &bad_spine).is_err());
}

#[test]
fn residual_jacobian_agrees_with_central_differences() {
    let m = Model::new(&Patient::default(), &SpineCondition { stiffness_factor: 1.5, fused: vec![] }).unwrap();
    let mut rng = Lcg(7);
    for with_passive in [false, true] {
        for _ in 0..5 {
            let (q, qd, qdd) = (rng.posture(&m), rng.vec(2.0), rng.vec(10.0));
            let jac = model::residual_jacobian(&m, &q, &qd, &qdd, with_passive);
            assert!(max_abs_diff(&jac.value, &model::residual(&m, &q, &qd, &qdd, with_passive)) < 1e-10);
            let mut z: Vec<f64> = q.iter().chain(&qd).chain(&qdd).copied().collect();
            let eval = |z: &[f64]| {
                let a: [f64; N] = std::array::from_fn(|i| z[i]);
                let b: [f64; N] = std::array::from_fn(|i| z[N + i]);
                let c: [f64; N] = std::array::from_fn(|i| z[2 * N + i]);
                model::residual(&m, &a, &b, &c, with_passive)
            };
            for j in 0..3 * N {
                let h = 1e-6;
                let z0 = z[j];
                z[j] = z0 + h;
                let rp = eval(&z);
                z[j] = z0 - h;
                let rm = eval(&z);
                z[j] = z0;
                for i in 0..N {
                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                    let d = jac.jacobian[i][j];
                    assert!((d - fd).abs() < 1e-5 * (1.0 + fd.abs()), "∂r{i}/∂z{j}: {d} vs {fd}");
                }
            }
        }
    }
}

#[test]
fn kinematic_and_ground_reaction_derivatives_agree_with_central_differences() {
    type D = Dual<N>;
    let m = Model::default_patient();
    let mut rng = Lcg(8);
    let (q, qd, qdd) = (rng.posture(&m), rng.vec(1.0), rng.vec(5.0));
    let qx: [D; N] = std::array::from_fn(|i| D::var(q[i], i));
    let qdx: [D; N] = qd.map(D::cst);
    let qddx: [D; N] = qdd.map(D::cst);
    let k = model::kinematics(&m, &qx);
    let gr = model::ground_reaction(&m, &qx, &qdx, &qddx);
    let mmd = model::mass_matrix_generic(&m, &qx);
    let scalars = |q: &[f64; N]| -> Vec<f64> {
        let k = model::kinematics(&m, q);
        let gr = model::ground_reaction(&m, q, &qd, &qdd);
        let mm = model::mass_matrix(&m, q);
        let mut v = vec![
            k.whole_body_com[0],
            k.whole_body_com[1],
            k.pelvic_tilt,
            k.lumbar_lordosis,
            k.hip_flexion,
            k.sacral_slope,
            k.vertex[0],
            gr.force[0],
            gr.force[1],
            gr.moment_about_ankle,
            gr.cop_x,
        ];
        v.extend(mm.iter().flatten());
        v
    };
    let mut duals = vec![
        k.whole_body_com[0],
        k.whole_body_com[1],
        k.pelvic_tilt,
        k.lumbar_lordosis,
        k.hip_flexion,
        k.sacral_slope,
        k.vertex[0],
        gr.force[0],
        gr.force[1],
        gr.moment_about_ankle,
        gr.cop_x,
    ];
    duals.extend(mmd.iter().flatten());
    let base = scalars(&q);
    for (d, v) in duals.iter().zip(&base) {
        assert!((d.re() - v).abs() < 1e-12);
    }
    for j in 0..N {
        let h = 1e-6;
        let (mut qp, mut qm) = (q, q);
        qp[j] += h;
        qm[j] -= h;
        let (sp, sm) = (scalars(&qp), scalars(&qm));
        for (idx, d) in duals.iter().enumerate() {
            let fd = (sp[idx] - sm[idx]) / (2.0 * h);
            assert!((d.eps[j] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "quantity {idx}, q{j}: {} vs {fd}", d.eps[j]);
        }
    }
}

#[test]
fn ground_reaction_equals_the_rate_of_momentum_plus_weight() {
    // Independent check: along q(t) = q0 + q̇ t + ½ q̈ t², R = Σ m a_c + (Σ m + m_feet) g ŷ with
    // a_c by finite differences of the COM positions.
    let m = Model::default_patient();
    let mut rng = Lcg(9);
    let (q0, qd, qdd) = (rng.posture(&m), rng.vec(1.0), rng.vec(5.0));
    let qt = |t: f64| -> [f64; N] { std::array::from_fn(|i| q0[i] + qd[i] * t + 0.5 * qdd[i] * t * t) };
    let h = 1e-4;
    let (kp, k0, km) = (model::kinematics(&m, &qt(h)), model::kinematics(&m, &qt(0.0)), model::kinematics(&m, &qt(-h)));
    let mut expect = [0.0, m.total_mass_kg() * 9.81];
    for i in 0..N {
        for a in 0..2 {
            let acc = (kp.com_positions[i][a] - 2.0 * k0.com_positions[i][a] + km.com_positions[i][a]) / (h * h);
            expect[a] += m.segments[i].mass_kg * acc;
        }
    }
    let gr = model::ground_reaction(&m, &q0, &qd, &qdd);
    assert!((gr.force[0] - expect[0]).abs() < 1e-3 * (1.0 + expect[0].abs()), "{:?} vs {expect:?}", gr.force);
    assert!((gr.force[1] - expect[1]).abs() < 1e-3 * expect[1].abs());
    // standing still: the vertical reaction is the whole body weight and the COP is under the COM
    let gs = model::ground_reaction(&m, &[0.0; N], &[0.0; N], &[0.0; N]);
    assert!((gs.force[1] - 61.62 * 9.81).abs() < 1e-9);
    assert!(gs.force[0].abs() < 1e-12);
    let k = model::kinematics(&m, &[0.0; N]);
    assert!((gs.cop_x - k.whole_body_com[0]).abs() < 1e-12);
}

#[test]
fn passive_torques_act_only_at_the_lumbar_joints() {
    let m = Model::default_patient();
    let mut q = [0.05; N];
    q[9] = 0.1;
    let p = model::passive_torques(&m, &q, &[0.0; N]);
    for i in [0, 1, 2, 9] {
        assert_eq!(p[i], 0.0);
    }
    for (i, t) in p.iter().enumerate().take(9).skip(3) {
        assert!(*t < 0.0, "joint {i}: flexion must be resisted, got {t}");
    }
}

// ---- CLI (the built binary)

fn hipspine(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hipspine")).args(args).output().unwrap()
}

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("hipspine_model_{}_{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn cli_model_prints_segments_and_joints() {
    let out = hipspine(&["model"]);
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    for word in ["shanks", "thighs", "pelvis", "upper_trunk", "feet", "S1-L5", "T6-T5", "dorsiflexion", "61.62"] {
        assert!(s.contains(word), "missing `{word}` in\n{s}");
    }
    let tall = String::from_utf8(hipspine(&["model", "--height-cm", "190", "--mass-kg", "80"]).stdout).unwrap();
    assert!(tall.contains("height 190 cm, mass 80 kg"));
}

#[test]
fn cli_model_json_is_the_library_model() {
    let out = hipspine(&["model", "--json", "--height-cm", "190", "--mass-kg", "80"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = Model::new(&Patient { height_cm: 190.0, mass_kg: 80.0 }, &SpineCondition::default()).unwrap();
    let segs = v["segments"].as_array().unwrap();
    assert_eq!(segs.len(), m.segments.len());
    for (j, s) in segs.iter().zip(&m.segments) {
        assert_eq!(j["name"].as_str(), Some(s.name));
        // serde_json reads a float back to within an ulp
        assert!((j["mass_kg"].as_f64().unwrap() - s.mass_kg).abs() < 1e-12 * s.mass_kg);
        assert!((j["length_m"].as_f64().unwrap() - s.length_m()).abs() < 1e-12);
    }
    let masses: f64 = segs.iter().map(|s| s["mass_kg"].as_f64().unwrap()).sum::<f64>() + v["feet"]["mass_kg"].as_f64().unwrap();
    assert!((masses - v["total_mass_kg"].as_f64().unwrap()).abs() < 1e-9);
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), N_JOINTS);
    let b = m.joint_bounds();
    assert!((joints[2]["bounds_deg"][1].as_f64().unwrap() - b[2].1.to_degrees()).abs() < 1e-9);
    let both = hipspine(&["model", "--json", "--urdf"]);
    assert!(String::from_utf8(both.stderr).unwrap().contains("choose one of --urdf and --json"));
}

#[test]
fn cli_model_urdf_has_ten_revolute_joints_and_a_fixed_foot() {
    let out = hipspine(&["model", "--urdf"]);
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(s.starts_with("<?xml"));
    assert_eq!(s.matches("type=\"revolute\"").count(), 10);
    assert_eq!(s.matches("type=\"fixed\"").count(), 1);
    assert_eq!(s.matches("<link name=").count(), 12); // world, feet, 10 bodies
    let total: f64 = s
        .split("<mass value=\"")
        .skip(1)
        .map(|t| t.split('"').next().unwrap().parse::<f64>().unwrap())
        .sum();
    assert!((total - 61.62).abs() < 1e-4, "URDF mass {total}");
    assert!(s.trim_end().ends_with("</robot>"));
}

#[test]
fn cli_inverse_dynamics_matches_the_library_row_by_row() {
    let m = Model::default_patient();
    let mut rng = Lcg(10);
    let mut csv = String::from("# states\n");
    let mut expect = Vec::new();
    for _ in 0..3 {
        let (q, qd, qdd) = (rng.posture(&m), rng.vec(1.0), rng.vec(5.0));
        let row: Vec<String> = q.iter().chain(&qd).chain(&qdd).map(|v| format!("{v:.17e}")).collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
        expect.push((model::residual(&m, &q, &qd, &qdd, true), model::inverse_dynamics(&m, &q, &qd, &qdd)));
    }
    let path = temp_file("states.csv", &csv);
    for no_passive in [false, true] {
        let mut args = vec!["inverse-dynamics", "--input", path.to_str().unwrap()];
        if no_passive {
            args.push("--no-passive");
        }
        let out = hipspine(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let s = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines.len(), 4, "header + one row per state");
        for (k, line) in lines[1..].iter().enumerate() {
            let got: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
            let want = if no_passive { expect[k].1 } else { expect[k].0 };
            assert!(max_abs_diff(&got, &want) < 1e-5, "{got:?} vs {want:?}");
        }
        // the same torques as JSON, unrounded
        args.push("--json");
        let out = hipspine(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["passive_subtracted"].as_bool(), Some(!no_passive));
        assert_eq!(v["joints"].as_array().unwrap().len(), N_JOINTS);
        let rows = v["torques_nm"].as_array().unwrap();
        assert_eq!(rows.len(), 3);
        for (k, row) in rows.iter().enumerate() {
            let got: Vec<f64> = row.as_array().unwrap().iter().map(|t| t.as_f64().unwrap()).collect();
            let want = if no_passive { expect[k].1 } else { expect[k].0 };
            assert!(max_abs_diff(&got, &want) < 1e-12, "{got:?} vs {want:?}");
        }
    }
    std::fs::remove_file(path).ok();
}

#[test]
fn cli_rejects_malformed_csv_and_impossible_patients() {
    let mut fields = vec!["0".to_string(); 30];
    fields[12] = "abc".into();
    let path = temp_file("bad.csv", &format!("{}\n{}\n", vec!["0"; 30].join(","), fields.join(",")));
    let out = hipspine(&["inverse-dynamics", "--input", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let e = String::from_utf8(out.stderr).unwrap();
    assert!(e.contains("line 2, column 13") && e.contains("abc"), "{e}");
    let short = temp_file("short.csv", "1,2,3\n");
    let e = String::from_utf8(hipspine(&["inverse-dynamics", "--input", short.to_str().unwrap()]).stderr).unwrap();
    assert!(e.contains("line 1") && e.contains("30 columns"), "{e}");
    let ((hlo, hhi), (mlo, mhi)) = (HEIGHT_RANGE_CM, MASS_RANGE_KG);
    let short_patient = format!("{}", hlo - 10.0);
    let e = String::from_utf8(hipspine(&["model", "--height-cm", &short_patient]).stderr).unwrap();
    assert!(e.contains("--height-cm") && e.contains(&format!("{hlo} and {hhi} cm")) && e.contains(&short_patient), "{e}");
    let e = String::from_utf8(hipspine(&["model", "--mass-kg", "heavy"]).stderr).unwrap();
    assert!(e.contains("--mass-kg") && e.contains(&format!("{mlo} and {mhi} kg")) && e.contains("heavy"), "{e}");
    let e = String::from_utf8(hipspine(&["inverse-dynamics"]).stderr).unwrap();
    assert!(e.contains("--input"), "{e}");
    std::fs::remove_file(path).ok();
    std::fs::remove_file(short).ok();
}

#[test]
fn positive_joint_angles_follow_the_isb_conventions() {
    let m = Model::default_patient();
    let at = |i: usize, v: f64| {
        let mut q = [0.0; N];
        q[i] = v;
        model::kinematics(&m, &q)
    };
    let k0 = model::kinematics(&m, &[0.0; N]);
    // ankle dorsiflexion: the shank tilts forward, the knee moves anteriorly
    assert!(at(0, 0.2).joint_positions[1][0] > 0.05);
    // knee flexion with the shank fixed: the hip moves posteriorly (and down)
    let k = at(1, 0.5);
    assert!(k.joint_positions[2][0] < -0.1 && k.joint_positions[2][1] < k0.joint_positions[2][1]);
    // hip flexion over a fixed thigh: the pelvis tilts anteriorly (PT falls), the trunk leans forward
    let k = at(2, 0.3);
    assert!((k.pelvic_tilt - (k0.pelvic_tilt - 0.3)).abs() < 1e-12 && k.vertex[0] > k0.vertex[0] + 0.1);
    assert!((k.hip_flexion - 0.3).abs() < 1e-15);
    // spinal flexion at every level: the upper body moves anteriorly, lordosis falls
    for i in 3..N {
        let k = at(i, 0.1);
        assert!(k.vertex[0] > k0.vertex[0] + 0.01, "joint {i}");
        if i < 9 {
            assert!((k.lumbar_lordosis - (k0.lumbar_lordosis - 0.1)).abs() < 1e-12);
        }
    }
    // sitting (knee 90°, hip 68.5°): thigh horizontal, hip behind the knee; the thigh turned 90°
    // and the hip flexed 68.5° over it, so the pelvis tilts back by 90 − 68.5 = 21.5°
    let mut q = [0.0; N];
    q[1] = 90f64.to_radians();
    q[2] = 68.5f64.to_radians();
    let k = model::kinematics(&m, &q);
    assert!((k.joint_positions[2][1] - k.joint_positions[1][1]).abs() < 1e-12);
    assert!(((k.pelvic_tilt - k0.pelvic_tilt).to_degrees() - 21.5).abs() < 1e-9);
    // the foot is a real base of support
    assert!(m.feet.heel_x_m < 0.0 && m.feet.toe_x_m > 0.1);
    for (lo, hi) in m.joint_bounds() {
        assert!(lo < 0.0 && hi > 0.0);
    }
}

/// The numbers inside `attr="…"` after `key` in `s`.
fn attr_numbers(s: &str, key: &str) -> Vec<f64> {
    let start = s.find(key).unwrap() + key.len();
    let rest = &s[start..];
    rest[..rest.find('"').unwrap()].split_whitespace().map(|t| t.parse().unwrap()).collect()
}

#[test]
fn urdf_forward_kinematics_matches_the_library() {
    // Chain the URDF's joint transforms at a random posture and compare joint and COM positions.
    let m = Model::default_patient();
    let urdf = String::from_utf8(hipspine(&["model", "--urdf"]).stdout).unwrap();
    let joints: Vec<&str> = urdf.split("type=\"revolute\">").skip(1).collect();
    let links: Vec<&str> = urdf.split("<link name=").skip(2).collect(); // after world
    assert_eq!(joints.len(), N);
    let q = Lcg(11).posture(&m);
    let k = model::kinematics(&m, &q);
    let (mut pos, mut th) = ([0.0f64; 2], 0.0f64);
    for i in 0..N {
        let xyz = attr_numbers(joints[i], "<origin xyz=\"");
        let rpy = attr_numbers(joints[i], "rpy=\"");
        let axis = attr_numbers(joints[i], "<axis xyz=\"");
        // joint origin in the parent frame
        pos = [pos[0] + th.cos() * xyz[0] - th.sin() * xyz[1], pos[1] + th.sin() * xyz[0] + th.cos() * xyz[1]];
        th += rpy[2] + axis[2] * q[i];
        assert!((pos[0] - k.joint_positions[i][0]).abs() < 1e-5 && (pos[1] - k.joint_positions[i][1]).abs() < 1e-5, "joint {i}");
        let com = attr_numbers(links[i + 1], "<origin xyz=\"");
        let c = [pos[0] + th.cos() * com[0] - th.sin() * com[1], pos[1] + th.sin() * com[0] + th.cos() * com[1]];
        assert!((c[0] - k.com_positions[i][0]).abs() < 1e-5 && (c[1] - k.com_positions[i][1]).abs() < 1e-5, "COM {i}");
    }
}

#[test]
fn point_dynamics_is_the_three_separate_calls_in_one_pass() {
    let m = Model::default_patient();
    let mut rng = Lcg(7);
    for _ in 0..20 {
        let (q, qd, qdd) = (rng.posture(&m), rng.vec(3.0), rng.vec(20.0));
        let d = model::point_dynamics(&m, &q, &qd, &qdd);
        let id = model::inverse_dynamics(&m, &q, &qd, &qdd);
        let gr = model::ground_reaction(&m, &q, &qd, &qdd);
        let kin = model::kinematics(&m, &q);
        // the same arithmetic in the same order: equal to the bit
        assert_eq!(d.torques, id);
        assert_eq!(d.ground_force, gr.force);
        assert_eq!(d.ground_moment, gr.moment_about_ankle);
        assert_eq!(d.joint_positions, kin.joint_positions);
    }
}
