"""Robots from their URDF in Python: `pvc.Robot` and its constraint classes give the problem
file's answer bit for bit, the welding seam's tool speed — computed independently by
differencing the forward kinematics along the time-domain trajectory — never exceeds the
prescribed speed and reaches it along the seam, and bad inputs raise `pvc.PvcError`s that
name what is wrong."""
import tomllib
from pathlib import Path

import numpy as np
import pytest

import pvc

REPO = Path(__file__).resolve().parents[2]
WELD = REPO / "examples" / "05_weld_urdf.toml"
IRB140 = REPO / "examples" / "robots" / "irb140.urdf"


def _weld_by_hand():
    """examples/05_weld_urdf.toml written with the Python classes."""
    toml = tomllib.loads(WELD.read_text())
    robot = pvc.Robot.from_urdf(IRB140, tool=toml["robot"]["tool"])
    p = toml["path"]
    path = robot.tool_line_path(p["start"], p["end_position"], p["waypoints"])
    limits = {c["kind"]: c for c in toml["constraint"]}
    constraints = [
        pvc.TorqueLimits(robot),
        robot.velocity_limits(),
        pvc.JointRanges(robot),
        pvc.ToolSpeedLimit(robot, limits["tool_speed"]["max"]),
        pvc.ToolAccelerationLimit(robot, limits["tool_acceleration"]["max"]),
    ]
    return robot, path, constraints, toml["grid"]["intervals"], limits["tool_speed"]["max"]


def test_the_python_classes_give_the_problem_file_answer_bit_for_bit():
    _, path, constraints, intervals, _ = _weld_by_hand()
    by_hand = pvc.solve(path, constraints, intervals=intervals)
    from_file = pvc.solve(pvc.load_problem(WELD))
    assert by_hand.T == from_file.T
    assert by_hand.b.tolist() == from_file.b.tolist()


def test_the_tool_speed_from_differenced_forward_kinematics_holds_the_welding_speed():
    robot, path, constraints, intervals, v_max = _weld_by_hand()
    result = pvc.solve(path, constraints, intervals=intervals)
    dt = 1e-3
    traj = result.trajectory(dt)
    positions = np.array([robot.tool_pose(q)[0] for q in traj.q])
    # central differences on the uniform part of the time grid (the last sample is at T)
    speed = np.linalg.norm(positions[2:-1] - positions[:-3], axis=1) / (2 * dt)
    assert speed.max() <= v_max * (1 + 1e-3), speed.max()
    assert np.mean(speed >= v_max * (1 - 1e-3)) > 0.9  # the limit is active along the seam
    assert ("tool_speed", 0) in result.binding  # the tool's row, named without a joint
    # the seam's length by the same forward kinematics: 0.4 m
    assert np.sum(np.linalg.norm(np.diff(positions, axis=0), axis=1)) == pytest.approx(0.4, rel=1e-4)


def test_an_unknown_tool_link_is_a_robot_error_listing_the_links():
    with pytest.raises(pvc.RobotError, match=r'link "tip" is not in the URDF \(links: .*tool0'):
        pvc.Robot.from_urdf(IRB140, tool="tip")
    assert issubclass(pvc.RobotError, pvc.ModelError) and issubclass(pvc.RobotError, pvc.PvcError)


def test_a_configuration_of_the_wrong_length_is_an_input_error():
    robot = pvc.Robot.from_urdf(IRB140, tool="tool0")
    with pytest.raises(pvc.InputError, match="q"):
        robot.gravity([0.0, 0.0])


def test_a_non_positive_tool_speed_is_refused_with_its_unit():
    robot = pvc.Robot.from_urdf(IRB140, tool="tool0")
    with pytest.raises(pvc.RobotError, match="m/s must be finite and positive"):
        pvc.ToolSpeedLimit(robot, 0.0)


def test_a_tool_offset_moves_the_tool_point_in_the_tool_links_frame():
    plain = pvc.Robot.from_urdf(IRB140, tool="tool0")
    offset = pvc.Robot.from_urdf(IRB140, tool="tool0", tool_offset=[0.0, 0.0, 0.1])
    q = [0.3, -0.2, 0.4, 0.5, 0.6, 0.7]
    p0, r0 = plain.tool_pose(q)
    p1, _ = offset.tool_pose(q)
    np.testing.assert_allclose(p1, p0 + 0.1 * r0[:, 2], rtol=0, atol=1e-14)
