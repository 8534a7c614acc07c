//! RNEA and forward dynamics of the bundled planar 2R against its closed form
//! (Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*, §7.4.1), and the torque
//! rows against `τ = M q̈ + C q̇ + g` evaluated along a path.

use std::sync::Arc;

use pvc_opt::robot::{RobotModel, ToolFrame, TorqueLimits};
use pvc_opt::rows::{Constraint, PathPoint};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots/planar_2r.urdf");
const G: f64 = 9.81;
// the URDF's numbers: link lengths, masses, centre-of-mass distances, inertias about the com
const L1: f64 = 1.0;
const M1: f64 = 2.0;
const M2: f64 = 1.0;
const LC1: f64 = 0.5;
const LC2: f64 = 0.4;
const I1: f64 = 2.0 / 12.0;
const I2: f64 = 0.64 / 12.0;

fn model() -> RobotModel {
    RobotModel::from_urdf_file(URDF, &ToolFrame::link("tool")).unwrap()
}

/// `(M, C q̇, g)` of the planar 2R, angles from the horizontal, gravity down.
fn closed_form(q: [f64; 2], qd: [f64; 2]) -> ([[f64; 2]; 2], [f64; 2], [f64; 2]) {
    let c2 = q[1].cos();
    let h = M2 * L1 * LC2 * q[1].sin();
    let m11 = M1 * LC1 * LC1 + I1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I2;
    let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
    let m22 = M2 * LC2 * LC2 + I2;
    let cqd = [-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]];
    let g12 = M2 * LC2 * G * (q[0] + q[1]).cos();
    let g = [(M1 * LC1 + M2 * L1) * G * q[0].cos() + g12, g12];
    ([[m11, m12], [m12, m22]], cqd, g)
}

fn samples() -> Vec<([f64; 2], [f64; 2], [f64; 2])> {
    // a fixed, deterministic spread of states
    (0..20)
        .map(|k| {
            let t = k as f64;
            (
                [(1.3 * t).sin() * 2.5, (0.7 * t + 1.0).cos() * 2.0],
                [(2.1 * t).cos() * 3.0, (1.7 * t).sin() * 2.0],
                [(0.9 * t).sin() * 5.0, (1.1 * t + 0.5).cos() * 4.0],
            )
        })
        .collect()
}

#[test]
fn rnea_of_planar_2r_equals_closed_form() {
    let model = model();
    assert_eq!(model.dof(), 2);
    let mut ws = model.workspace();
    for (q, qd, qdd) in samples() {
        let (m, cqd, g) = closed_form(q, qd);
        model.set_configuration(&mut ws, &q);
        let mut tau = [0.0; 2];
        model.rnea(&mut ws, &qd, &qdd, true, &mut tau);
        for i in 0..2 {
            let expected = m[i][0] * qdd[0] + m[i][1] * qdd[1] + cqd[i] + g[i];
            assert!(
                (tau[i] - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                "q{}: {} vs {expected}",
                i + 1,
                tau[i]
            );
        }
        let mut mass = [0.0; 4];
        model.mass_matrix(&mut ws, &mut mass);
        for i in 0..2 {
            for j in 0..2 {
                assert!((mass[i * 2 + j] - m[i][j]).abs() < 1e-12, "M[{i}][{j}]");
            }
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let model = model();
    let mut ws = model.workspace();
    for (q, qd, qdd) in samples() {
        model.set_configuration(&mut ws, &q);
        let (m, cqd, g) = closed_form(q, qd);
        let tau: Vec<f64> = (0..2).map(|i| m[i][0] * qdd[0] + m[i][1] * qdd[1] + cqd[i] + g[i]).collect();
        let mut out = [0.0; 2];
        model.forward_dynamics(&mut ws, &qd, &tau, &mut out).unwrap();
        for i in 0..2 {
            assert!((out[i] - qdd[i]).abs() < 1e-10 * (1.0 + qdd[i].abs()), "q{}: {} vs {}", i + 1, out[i], qdd[i]);
        }
    }
}

#[test]
fn torque_rows_reproduce_inverse_dynamics_along_the_path() {
    let model = Arc::new(model());
    let rows = TorqueLimits::from_urdf(model).unwrap();
    for (q, fp, fpp) in samples() {
        let point = PathPoint { s: 0.0, q: &q, dq: &fp, ddq: &fpp };
        let mut out = Vec::new();
        rows.rows(&point, &mut out);
        assert_eq!(out.len(), 2);
        // any (a, b ≥ 0): q̇ = f'√b, q̈ = f' a + f'' b
        for (a, b) in [(0.3, 2.0), (-1.5, 0.7), (0.0, 0.0)] {
            let sd: f64 = f64::sqrt(b);
            let qd = [fp[0] * sd, fp[1] * sd];
            let qdd = [fp[0] * a + fpp[0] * b, fp[1] * a + fpp[1] * b];
            let (m, cqd, g) = closed_form(q, qd);
            for i in 0..2 {
                let expected = m[i][0] * qdd[0] + m[i][1] * qdd[1] + cqd[i] + g[i];
                let got = out[i].value(a, b);
                assert!((got - expected).abs() < 1e-11 * (1.0 + expected.abs()), "q{}: {got} vs {expected}", i + 1);
            }
        }
        assert_eq!((out[0].lo, out[0].hi, out[1].hi), (-40.0, 40.0, 15.0), "bounds from <limit effort>");
    }
}

#[test]
fn urdf_friction_enters_the_rows_viscous_in_d_coulomb_in_g() {
    let text = std::fs::read_to_string(URDF)
        .unwrap()
        .replace(r#"<dynamics damping="0" friction="0"/>"#, r#"<dynamics damping="0.5" friction="1.25"/>"#);
    let plain = TorqueLimits::from_urdf(Arc::new(model())).unwrap();
    let rough =
        TorqueLimits::from_urdf(Arc::new(RobotModel::from_urdf_str(&text, &ToolFrame::link("tool")).unwrap())).unwrap();
    let (q, fp, fpp) = ([0.3, -0.4], [1.5, -2.0], [0.2, 0.1]);
    let point = PathPoint { s: 0.0, q: &q, dq: &fp, ddq: &fpp };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    plain.rows(&point, &mut a);
    rough.rows(&point, &mut b);
    for i in 0..2 {
        assert_eq!((a[i].m, a[i].c), (b[i].m, b[i].c));
        assert_eq!(a[i].d, 0.0);
        assert!((b[i].d - 0.5 * fp[i]).abs() < 1e-15);
        assert!((b[i].g - a[i].g - 1.25 * fp[i].signum()).abs() < 1e-12);
    }
}

#[test]
fn fused_path_torque_terms_equal_three_rnea_calls_on_the_irb140() {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots/irb140.urdf");
    let model = RobotModel::from_urdf_file(urdf, &ToolFrame::link("tool0")).unwrap();
    let mut ws = model.workspace();
    for k in 0..20 {
        let v = |o: f64| -> Vec<f64> { (0..6).map(|j| ((k * 6 + j) as f64 * 0.61 + o).sin() * 2.0).collect() };
        let (q, fp, fpp) = (v(0.0), v(1.0), v(2.0));
        model.set_configuration(&mut ws, &q);
        let (mut m, mut c, mut g) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
        model.path_torque_terms(&mut ws, &fp, &fpp, &mut m, &mut c, &mut g);
        let (mut m3, mut c3, mut g3) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
        model.rnea(&mut ws, &[0.0; 6], &fp, false, &mut m3);
        model.rnea(&mut ws, &fp, &fpp, false, &mut c3);
        model.rnea(&mut ws, &[0.0; 6], &[0.0; 6], true, &mut g3);
        for i in 0..6 {
            for (what, a, b) in [("m", m[i], m3[i]), ("c", c[i], c3[i]), ("g", g[i], g3[i])] {
                assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{what} of q{}: {a} vs {b}", i + 1);
            }
        }
    }
}
