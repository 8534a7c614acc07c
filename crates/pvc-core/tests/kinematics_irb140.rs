//! IRB140 forward kinematics: the calibration pose from ABB's dimensions, the DH chain
//! against an independent chain of elementary rotations, and distances rotations preserve.

// Joint-indexed loops over parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use pvc_core::kinematics::{ForwardKinematics, Irb140, Pose};
use pvc_core::rng::Rng;

fn rot(axis: usize, a: f64) -> Pose {
    let (s, c) = (a.sin(), a.cos());
    let r = match axis {
        0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
        _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
    };
    Pose { r, p: [0.0; 3] }
}

fn shift(p: [f64; 3]) -> Pose {
    Pose { p, ..Pose::IDENTITY }
}

/// The flange centre by elementary transforms read off the dimension drawing (not DH):
/// `Rz(q1) Tz(.352) Tx(.070) Ry(q2) Tz(.360) Ry(q3) Tx(.380) Rx(q4) Ry(q5) Rx(q6) Tx(.065)`.
fn flange_by_elementary_chain(q: &[f64; 6]) -> [f64; 3] {
    let chain = [
        rot(2, q[0]),
        shift([0.070, 0.0, 0.352]),
        rot(1, q[1]),
        shift([0.0, 0.0, 0.360]),
        rot(1, q[2]),
        shift([0.380, 0.0, 0.0]),
        rot(0, q[3]),
        rot(1, q[4]),
        rot(0, q[5]),
        shift([0.065, 0.0, 0.0]),
    ];
    chain.iter().fold(Pose::IDENTITY, |t, x| t.compose(x)).p
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn random_q(rng: &mut Rng) -> [f64; 6] {
    core::array::from_fn(|_| 6.0 * (rng.uniform() - 0.5))
}

#[test]
fn calibration_pose_puts_the_flange_at_515_0_712_mm() {
    let p = Irb140::default().tcp_position(&[0.0; 6]);
    assert!(dist(p, [0.515, 0.0, 0.712]) < 1e-15, "{p:?}");
}

#[test]
fn dh_table_agrees_with_the_elementary_rotation_chain() {
    let mut rng = Rng::seed(11);
    let robot = Irb140::default();
    for _ in 0..500 {
        let q = random_q(&mut rng);
        let (a, b) = (robot.tcp_position(&q), flange_by_elementary_chain(&q));
        assert!(dist(a, b) < 1e-14, "q = {q:?}: {a:?} vs {b:?}");
    }
}

#[test]
fn known_poses_from_the_dimensions() {
    let robot = Irb140::default();
    let half = core::f64::consts::FRAC_PI_2;
    let cases: [([f64; 6], [f64; 3]); 4] = [
        // axis 1 by +90°: the arm turns to +y
        ([half, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.515, 0.712]),
        // axis 3 by +90°: forearm and flange point straight down from the elbow
        ([0.0, 0.0, half, 0.0, 0.0, 0.0], [0.070, 0.0, 0.712 - 0.445]),
        // axis 2 by +90°: upper arm horizontal forward, forearm pointing down
        ([0.0, half, 0.0, 0.0, 0.0, 0.0], [0.070 + 0.360, 0.0, 0.352 - 0.445]),
        // axis 5 by −90°: flange points up from the wrist centre
        ([0.0, 0.0, 0.0, 0.0, -half, 0.0], [0.450, 0.0, 0.712 + 0.065]),
    ];
    for (q, expected) in cases {
        let p = robot.tcp_position(&q);
        assert!(dist(p, expected) < 1e-15, "q = {q:?}: {p:?} vs {expected:?}");
    }
}

#[test]
fn joint_rotations_preserve_the_distances_they_must() {
    let mut rng = Rng::seed(5);
    let robot = Irb140::default();
    for _ in 0..200 {
        let q = random_q(&mut rng);
        let p = robot.tcp_position(&q);
        let mut q1 = q;
        q1[0] += 1.3;
        let p1 = robot.tcp_position(&q1);
        // axis 1 keeps height and distance from the z axis
        assert!((p1[2] - p[2]).abs() < 1e-14);
        assert!((p1[0].hypot(p1[1]) - p[0].hypot(p[1])).abs() < 1e-14);
        // axis 6 does not move the flange centre
        let mut q6 = q;
        q6[5] -= 2.1;
        assert!(dist(robot.tcp_position(&q6), p) < 1e-14);
        // axis 3 keeps the distance from the elbow (axis 3 on the upper arm)
        // elbow (axis 3) in closed form from the dimensions
        let r = 0.070 + 0.360 * q[1].sin();
        let elbow = [r * q[0].cos(), r * q[0].sin(), 0.352 + 0.360 * q[1].cos()];
        let mut q3 = q;
        q3[2] += 0.7;
        let d = |x| dist(x, elbow);
        assert!((d(robot.tcp_position(&q3)) - d(p)).abs() < 1e-14);
        // the wrist centre is 65 mm from the flange whatever the wrist angles
        let mut qw = q;
        qw[3] = 0.0;
        qw[4] = 0.0;
        qw[5] = 0.0;
        let wrist = robot.flange_pose(&qw).apply([0.0, 0.0, -0.065]);
        assert!((dist(p, wrist) - 0.065).abs() < 1e-14);
    }
}

#[test]
fn tool_offset_is_applied_in_the_flange_frame() {
    let robot = Irb140 { tool: [0.0, 0.0, 0.1] };
    // at the calibration pose the flange z axis (tool direction) is the base +x
    let p = robot.tcp_position(&[0.0; 6]);
    assert!(dist(p, [0.615, 0.0, 0.712]) < 1e-15, "{p:?}");
}
