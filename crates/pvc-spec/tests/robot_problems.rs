//! Problem files with a `[robot]` (a URDF): the welding example holds its tool speed (checked
//! by differencing the forward kinematics, not by the limit's own row), the URDF's limits
//! reach the solver, and every bad file or bad combination is refused with its key located.

use std::path::{Path, PathBuf};

use pvc_core::path::PathEval;
use pvc_opt::robot::{RobotModel, ToolFrame};
use pvc_spec::{Dynamics, Spec};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// A problem file in examples/ (so that `robots/…` resolves), given as text.
fn parse(text: &str) -> Result<Spec, String> {
    Spec::parse(text, &examples().join("p.toml")).map_err(|e| e.to_string())
}

fn error(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

const ROBOT_2R: &str = "[robot]\nurdf = \"robots/planar_2r.urdf\"\ntool = \"tool\"\n";
const LINE_2: &str = "[path]\nkind = \"line\"\nstart = [0.0, 0.0]\nend = [1.0, 0.5]\n";

#[test]
fn the_welding_example_runs_its_tool_at_the_prescribed_speed_by_finite_differences() {
    let spec = Spec::load(&examples().join("05_weld_urdf.toml")).unwrap();
    let sol = spec.solve().unwrap();
    let model = RobotModel::from_urdf_file(examples().join("robots/irb140.urdf"), &ToolFrame::link("tool0")).unwrap();
    let mut ws = model.workspace();
    let path = &spec.path.path;
    let (mut q, mut dq, mut ddq) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    let mut tool = |s: f64| {
        path.eval(s, &mut q, &mut dq, &mut ddq);
        model.set_configuration(&mut ws, &q);
        model.tool_position(&ws)
    };
    let (h, v_max) = (1e-6, 0.1);
    let mut at_limit = 0;
    for (k, &s) in sol.s.iter().enumerate().filter(|(_, &s)| s > h && s < 1.0 - h) {
        // |dp/ds| by central differences of the forward kinematics, times ṡ = √b
        let speed = (tool(s + h) - tool(s - h)).norm() / (2.0 * h) * sol.b[k].max(0.0).sqrt();
        assert!(speed <= v_max * (1.0 + 1e-3), "tool speed {speed} m/s at s = {s}");
        at_limit += usize::from(speed >= v_max * (1.0 - 1e-3));
    }
    // the limit is active along the seam but for the acceleration and deceleration at its ends
    assert!(at_limit as f64 > 0.9 * sol.s.len() as f64, "at the limit at {at_limit} of {} nodes", sol.s.len());
    // the seam is 0.4 m: at 0.1 m/s it takes at least 4 s
    assert!(sol.traversal_time > 4.0 && sol.traversal_time < 4.3, "T = {}", sol.traversal_time);
    assert!(sol.check.dense_max < 1e-6, "dense check {}", sol.check.dense_max);
}

#[test]
fn urdf_torque_takes_the_efforts_scaled_and_makes_the_urdf_the_dynamics_model() {
    let text = format!("{ROBOT_2R}{LINE_2}\n[[constraint]]\nkind = \"urdf_torque\"\nscale = 0.5\n");
    let spec = parse(&text).unwrap();
    let inputs = spec.inputs().unwrap();
    assert_eq!(inputs.max, vec![20.0, 7.5]); // <limit effort> 40 and 15 N·m, halved
    assert_eq!(inputs.min, vec![-20.0, -7.5]);
    assert_eq!(inputs.unit, "N·m");
    assert!(matches!(&spec.lowered.dynamics, Some(Dynamics::Robot { model }) if model.dof() == 2));
}

#[test]
fn a_tool_limit_without_a_robot_names_the_kind_and_the_missing_table() {
    let text = format!("{LINE_2}\n[[constraint]]\nkind = \"tool_speed\"\nmax = 0.1\n");
    assert_eq!(
        error(&text),
        format!(
            "{}:7:1: `constraint[1].kind`: `tool_speed` needs a [robot] table (urdf = \"…\", tool = \"link\")",
            examples().join("p.toml").display()
        )
    );
}

#[test]
fn a_joint_space_model_beside_a_urdf_robot_is_refused() {
    let text = format!(
        "{ROBOT_2R}{LINE_2}\n[[constraint]]\nkind = \"linear\"\nmass = [1.0, 1.0]\ndamping = [0.0, 0.0]\ninput_max = [1.0, 1.0]\n"
    );
    let e = error(&text);
    assert!(e.contains("`constraint[1].kind`: `linear` is a second dynamics model beside the [robot]'s URDF"), "{e}");
}

#[test]
fn an_unknown_tool_link_is_located_at_robot_tool_and_lists_the_links() {
    let text = format!(
        "[robot]\nurdf = \"robots/planar_2r.urdf\"\ntool = \"tip\"\n{LINE_2}\n[[constraint]]\nkind = \"urdf_torque\"\n"
    );
    let e = error(&text);
    assert!(e.contains(":3:1: `robot.tool`: ") && e.contains("link \"tip\" is not in the URDF (links: "), "{e}");
}

#[test]
fn a_missing_urdf_file_is_located_at_robot_urdf() {
    let text = format!(
        "[robot]\nurdf = \"robots/none.urdf\"\ntool = \"tool\"\n{LINE_2}\n[[constraint]]\nkind = \"urdf_torque\"\n"
    );
    let e = error(&text);
    assert!(e.contains(":2:1: `robot.urdf`: ") && e.contains("cannot read URDF file"), "{e}");
}

#[test]
fn a_path_with_other_joints_than_the_robot_is_refused_naming_the_chain() {
    let text = format!(
        "{ROBOT_2R}[path]\nkind = \"line\"\nstart = [0.0, 0.0, 0.0]\nend = [1.0, 0.5, 0.0]\n\n[[constraint]]\nkind = \"urdf_torque\"\n"
    );
    let e = error(&text);
    assert!(e.contains("`path`: has 3 joints but the [robot]'s chain to the tool has 2 (joint_1, joint_2)"), "{e}");
}

#[test]
fn scale_and_max_together_are_refused() {
    let text = format!("{ROBOT_2R}{LINE_2}\n[[constraint]]\nkind = \"urdf_torque\"\nscale = 0.5\nmax = [1.0, 1.0]\n");
    assert!(error(&text).contains("`constraint[1].max`: give `scale` (of the URDF's efforts) or `max`, not both"));
}

#[test]
fn a_misspelt_acceleration_bound_gets_the_closest_name() {
    let text =
        format!("{ROBOT_2R}{LINE_2}\n[[constraint]]\nkind = \"tool_acceleration\"\nmax = 1.0\nbound = \"nrom\"\n");
    let e = error(&text);
    assert!(e.contains("`constraint[1].bound`") && e.contains("norm"), "{e}");
}

#[test]
fn a_non_positive_tool_speed_is_refused_with_its_unit() {
    let text = format!("{ROBOT_2R}{LINE_2}\n[[constraint]]\nkind = \"tool_speed\"\nmax = 0.0\n");
    assert!(error(&text).contains("`constraint[1].max`: is 0; must be > 0 m/s"));
}

#[test]
fn a_tool_line_without_a_robot_is_refused() {
    let text = "[path]\nkind = \"tool_line\"\nstart = [0.0, 0.0]\nend_position = [0.5, 0.0, 0.0]\n\n[[constraint]]\nkind = \"velocity_limits\"\nmax = [1.0, 1.0]\n";
    assert!(error(text).contains("`path.kind`: `tool_line` needs a [robot] table"));
}

#[test]
fn a_tool_line_whose_rotation_error_is_a_rounding_error_reaches_its_end() {
    // inverse kinematics once turned this seam into NaN (acos of a cosine rounded above 1)
    let end = [0.46, 0.205, 0.374];
    let text = format!(
        "[robot]\nurdf = \"robots/irb140.urdf\"\ntool = \"tool0\"\n[path]\nkind = \"tool_line\"\n\
         start = [-0.4, 0.4, 0.3, 0.0, 0.8708, 0.0]\nend_position = {end:?}\n\n[[constraint]]\nkind = \"tool_speed\"\nmax = 0.1\n"
    );
    let spec = parse(&text).unwrap();
    let model = RobotModel::from_urdf_file(examples().join("robots/irb140.urdf"), &ToolFrame::link("tool0")).unwrap();
    let (mut q, mut dq, mut ddq) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    spec.path.path.eval(1.0, &mut q, &mut dq, &mut ddq);
    let mut ws = model.workspace();
    model.set_configuration(&mut ws, &q);
    let p = model.tool_position(&ws);
    assert!((p - nalgebra::Vector3::from(end)).norm() < 1e-9, "tool at s = 1: {p:?}");
}
