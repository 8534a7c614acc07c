//! A malformed or physically impossible URDF is refused with the element it concerns.

use std::sync::Arc;

use pvc_opt::robot::{urdf_velocity_limits, RobotError, RobotModel, ToolFrame, TorqueLimits};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots/planar_2r.urdf");

fn text() -> String {
    std::fs::read_to_string(URDF).unwrap()
}

fn load(text: &str, tool: &str) -> Result<RobotModel, RobotError> {
    RobotModel::from_urdf_str(text, &ToolFrame::link(tool))
}

#[test]
fn unknown_tool_link_is_named() {
    let e = load(&text(), "gripper").unwrap_err();
    assert!(matches!(&e, RobotError::UnknownLink { link, .. } if link == "gripper"), "{e}");
    assert!(e.to_string().contains("\"gripper\"") && e.to_string().contains("link_2"), "{e}");
}

#[test]
fn malformed_xml_is_an_error_not_a_panic() {
    for bad in
        ["", "<robot", "<robot name=\"x\"><link name=\"a\"><inertial><mass value=\"heavy\"/></inertial></link></robot>"]
    {
        assert!(matches!(load(bad, "a"), Err(RobotError::Malformed(_))), "{bad}");
    }
}

#[test]
fn a_value_that_is_not_a_number_names_its_element() {
    let e = load(&text().replacen(r#"xyz="1.0 0 0""#, r#"xyz="1.0 O 0""#, 1), "tool").unwrap_err();
    assert!(e.to_string().contains(r#"joint "joint_2": <origin xyz="1.0 O 0"> is not a number"#), "{e}");
    let e = load(&text().replacen(r#"<mass value="2.0"/>"#, r#"<mass value="2,0"/>"#, 1), "tool").unwrap_err();
    assert!(e.to_string().contains(r#"link "link_1": <mass value="2,0">"#), "{e}");
}

#[test]
fn negative_principal_moment_names_the_link() {
    let t = text().replacen(r#"iyy="0.16666666666666666""#, r#"iyy="-0.1""#, 1);
    let e = load(&t, "tool").unwrap_err();
    assert!(matches!(&e, RobotError::Inertia { link, .. } if link == "link_1"), "{e}");
    assert!(e.to_string().contains("positive semi-definite"), "{e}");
}

#[test]
fn inertia_breaking_the_triangle_inequality_names_the_link() {
    let t = text().replacen(r#"izz="0.05333333333333334""#, r#"izz="0.5""#, 1);
    let e = load(&t, "tool").unwrap_err();
    assert!(matches!(&e, RobotError::Inertia { link, .. } if link == "link_2"), "{e}");
}

#[test]
fn negative_mass_names_the_link() {
    let e = load(&text().replacen(r#"<mass value="1.0"/>"#, r#"<mass value="-1"/>"#, 1), "tool").unwrap_err();
    assert!(matches!(&e, RobotError::Mass { link, .. } if link == "link_2"), "{e}");
}

#[test]
fn massless_chain_is_refused() {
    let t = text()
        .replace(r#"<mass value="2.0"/>"#, r#"<mass value="0"/>"#)
        .replace(r#"<mass value="1.0"/>"#, r#"<mass value="0"/>"#);
    assert!(matches!(load(&t, "tool"), Err(RobotError::ZeroMassChain { .. })));
}

#[test]
fn missing_effort_and_velocity_limits_name_the_joint() {
    let t = text().replacen(r#"effort="15" velocity="4.0""#, r#"velocity="4.0""#, 1);
    let model = Arc::new(load(&t, "tool").unwrap());
    let e = TorqueLimits::from_urdf(model).unwrap_err();
    assert!(
        matches!(&e, RobotError::MissingLimit { joint, index: 2, attribute: "effort", .. } if joint == "joint_2"),
        "{e}"
    );
    assert!(e.to_string().contains("q2"), "{e}");
    let t = text().replacen(r#"<limit lower="-3.14159" upper="3.14159" effort="40" velocity="3.0"/>"#, "", 1);
    let e = urdf_velocity_limits(&load(&t, "tool").unwrap()).unwrap_err();
    assert!(matches!(&e, RobotError::MissingLimit { joint, attribute: "velocity", .. } if joint == "joint_1"), "{e}");
}

#[test]
fn tool_at_the_root_has_no_joints() {
    assert!(matches!(load(&text(), "base_link"), Err(RobotError::NoJoints { .. })));
}

#[test]
fn joint_to_an_undefined_link_is_named() {
    let t = text().replacen(r#"<child link="tool"/>"#, r#"<child link="ghost"/>"#, 1);
    let e = load(&t, "link_2").unwrap_err();
    assert!(matches!(&e, RobotError::DanglingJoint { joint, link } if joint == "tool_joint" && link == "ghost"), "{e}");
}

#[test]
fn floating_joint_on_the_chain_is_refused_but_off_the_chain_is_locked() {
    let t = text().replacen(r#"name="joint_2" type="revolute""#, r#"name="joint_2" type="floating""#, 1);
    let e = load(&t, "tool").unwrap_err();
    assert!(matches!(&e, RobotError::UnsupportedJoint { joint, .. } if joint == "joint_2"), "{e}");
    // with the tool on link_1, joint_2 is off the chain: held at 0, link_2 and tool merged into link_1
    let m = load(&text(), "link_1").unwrap();
    assert_eq!((m.dof(), m.locked_joints.clone()), (1, vec!["joint_2".to_string()]));
    assert!((m.joints[0].inertia.mass - 3.0).abs() < 1e-15);
}

#[test]
fn two_parents_are_not_a_tree() {
    let extra = r#"<joint name="loop" type="fixed"><parent link="base_link"/><child link="link_2"/></joint></robot>"#;
    let t = text().replacen("</robot>", extra, 1);
    let e = load(&t, "tool").unwrap_err();
    assert!(matches!(&e, RobotError::NotATree(m) if m.contains("link_2")), "{e}");
}

#[test]
fn zero_axis_names_the_joint() {
    let t = text().replacen(r#"<axis xyz="0 -1 0"/>"#, r#"<axis xyz="0 0 0"/>"#, 1);
    assert!(matches!(load(&t, "tool"), Err(RobotError::BadAxis { joint, .. }) if joint == "joint_1"));
}
