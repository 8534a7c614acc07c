//! Forward kinematics, Jacobian and `J̇ q̇` of URDF models: the bundled IRB140 against
//! pvc-core's Denavit–Hartenberg IRB140 (an independent implementation of the same geometry),
//! the Jacobian and `J̇ q̇` against central differences of the forward kinematics, and the
//! norm polytope of the tool acceleration limit against the ball it must stay inside.

use pvc_core::kinematics::Irb140;
use pvc_opt::robot::{RobotModel, ToolFrame, NORM_POLYTOPE_SCALE};

const IRB140: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots/irb140.urdf");

fn irb140() -> RobotModel {
    RobotModel::from_urdf_file(IRB140, &ToolFrame::link("tool0")).unwrap()
}

/// Deterministic joint vectors inside the IRB140's ranges.
fn configurations(n: usize) -> Vec<Vec<f64>> {
    (0..n).map(|k| (0..6).map(|j| ((k * 7 + j * 3) as f64 * 0.77).sin() * 1.4).collect()).collect()
}

#[test]
fn irb140_urdf_tool_pose_equals_dh_flange_pose() {
    let model = irb140();
    let mut ws = model.workspace();
    let dh = Irb140::default();
    for q in configurations(50) {
        model.set_configuration(&mut ws, &q);
        let urdf = model.tool_pose(&ws);
        let flange = dh.flange_pose(&q);
        for i in 0..3 {
            assert!(
                (urdf.p[i] - flange.p[i]).abs() < 1e-12,
                "q = {q:?}: position {i}: {} vs {}",
                urdf.p[i],
                flange.p[i]
            );
            for j in 0..3 {
                assert!((urdf.r[(i, j)] - flange.r[i][j]).abs() < 1e-12, "q = {q:?}: rotation ({i},{j})");
            }
        }
    }
}

#[test]
fn irb140_calibration_pose_puts_the_flange_at_515_0_712_mm() {
    let model = irb140();
    let mut ws = model.workspace();
    model.set_configuration(&mut ws, &[0.0; 6]);
    let p = model.tool_position(&ws);
    assert!((p - nalgebra::Vector3::new(0.515, 0.0, 0.712)).norm() < 1e-15);
}

fn central_difference(
    model: &RobotModel,
    q: &[f64],
    dir: &[f64],
    h: f64,
) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    // first and second derivative of the tool position along q + t·dir at t = 0
    let mut ws = model.workspace();
    let mut at = |t: f64| {
        let qt: Vec<f64> = q.iter().zip(dir).map(|(a, b)| a + t * b).collect();
        model.set_configuration(&mut ws, &qt);
        model.tool_position(&ws)
    };
    let (p_m, p_0, p_p) = (at(-h), at(0.0), at(h));
    ((p_p - p_m) / (2.0 * h), (p_p - 2.0 * p_0 + p_m) / (h * h))
}

#[test]
fn jacobian_and_bias_acceleration_match_differences_of_forward_kinematics() {
    let model = irb140();
    let mut ws = model.workspace();
    for (k, q) in configurations(10).into_iter().enumerate() {
        let qd: Vec<f64> = (0..6).map(|j| ((k + j) as f64 * 1.3).cos()).collect();
        model.set_configuration(&mut ws, &q);
        let mut jac = vec![0.0; 36];
        model.tool_jacobian(&ws, &mut jac);
        let v = model.tool_velocity(&ws, &qd);
        for r in 0..3 {
            let jq: f64 = (0..6).map(|j| jac[r * 6 + j] * qd[j]).sum();
            assert!((jq - v[r]).abs() < 1e-13);
        }
        // along the straight line q(t) = q + t q̇ (q̈ = 0): ṗ = J q̇, p̈ = J̇ q̇
        let (dp, ddp) = central_difference(&model, &q, &qd, 1e-4);
        let (bias, _) = model.tool_bias_acceleration(&mut ws, &qd);
        assert!((dp - v).norm() < 1e-7 * (1.0 + v.norm()), "velocity {dp} vs {v}");
        assert!((ddp - bias).norm() < 1e-5 * (1.0 + bias.norm()), "J̇q̇ {ddp} vs {bias}");
    }
}

#[test]
fn tool_offset_moves_the_tool_point_in_the_link_frame() {
    let offset = ToolFrame::link("tool0").with_offset([0.0, 0.0, 0.1], [0.0; 3]);
    let model = RobotModel::from_urdf_file(IRB140, &offset).unwrap();
    let dh = Irb140 { tool: [0.0, 0.0, 0.1] };
    let mut ws = model.workspace();
    for q in configurations(10) {
        model.set_configuration(&mut ws, &q);
        let p = model.tool_position(&ws);
        let expected = pvc_core::kinematics::ForwardKinematics::tcp_position(&dh, &q);
        assert!((0..3).all(|i| (p[i] - expected[i]).abs() < 1e-12), "{p} vs {expected:?}");
    }
}

#[test]
fn norm_polytope_lies_inside_the_ball_and_touches_it() {
    // every unit vector has a cube direction within the covering angle: max_n |n·u| ≥ κ
    let dirs: Vec<nalgebra::Vector3<f64>> = {
        let mut d = Vec::new();
        for x in -1i32..=1 {
            for y in -1i32..=1 {
                for z in -1i32..=1 {
                    if (x, y, z) != (0, 0, 0) {
                        d.push(nalgebra::Vector3::new(x as f64, y as f64, z as f64).normalize());
                    }
                }
            }
        }
        d
    };
    let mut worst = f64::INFINITY;
    for i in 0..400 {
        for j in 0..400 {
            let (th, ph) = (std::f64::consts::PI * (i as f64 + 0.5) / 400.0, std::f64::consts::TAU * j as f64 / 400.0);
            let u = nalgebra::Vector3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            worst = worst.min(dirs.iter().map(|n| n.dot(&u)).fold(f64::MIN, f64::max));
        }
    }
    assert!(worst >= NORM_POLYTOPE_SCALE - 1e-12, "covering {worst} below κ");
    assert!(worst < NORM_POLYTOPE_SCALE + 1e-3, "κ {NORM_POLYTOPE_SCALE} is not tight ({worst})");
    let c = nalgebra::Vector3::new(1.0, 2f64.sqrt() - 1.0, 3f64.sqrt() - 2f64.sqrt()).normalize();
    assert!((dirs.iter().map(|n| n.dot(&c)).fold(f64::MIN, f64::max) - NORM_POLYTOPE_SCALE).abs() < 1e-15);
}

#[test]
fn link_frames_compose_to_the_flange_and_name_urdf_links() {
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    let model = irb140();
    let mut ws = model.workspace();
    for q in configurations(5) {
        let frames = model.link_frames(&mut ws, &q);
        assert_eq!(frames.len(), 7);
        assert_eq!((frames[0].parent.as_str(), frames[0].child.as_str()), ("base_link", "link_1"));
        assert_eq!((frames[6].parent.as_str(), frames[6].child.as_str()), ("tool0", pvc_opt::robot::TOOL_FRAME));
        let (mut r, mut p) = (UnitQuaternion::identity(), Vector3::zeros());
        for (f, g) in frames[..6].iter().zip(&frames[1..6]) {
            assert_eq!(f.child, g.parent, "a chain of URDF links");
        }
        for f in &frames[..6] {
            let [x, y, z, w] = f.rotation;
            let fr = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
            p += r * Vector3::from(f.translation);
            r *= fr;
        }
        // link_6's origin is the flange centre (the fixed joint to tool0 has no translation)
        let flange = Irb140::default().flange_pose(&q).p;
        assert!((0..3).all(|i| (p[i] - flange[i]).abs() < 1e-12), "{p} vs {flange:?}");
    }
}

#[test]
fn irb140_dh_jacobian_equals_the_urdf_jacobian() {
    let model = irb140();
    let mut ws = model.workspace();
    let dh = Irb140::default();
    for q in configurations(20) {
        model.set_configuration(&mut ws, &q);
        let mut jac = vec![0.0; 36];
        model.tool_jacobian(&ws, &mut jac);
        let j = dh.jacobian(&q);
        for r in 0..6 {
            for c in 0..6 {
                assert!(
                    (jac[r * 6 + c] - j[r][c]).abs() < 1e-12,
                    "q = {q:?}: J[{r}][{c}] {} vs {}",
                    jac[r * 6 + c],
                    j[r][c]
                );
            }
        }
    }
}
