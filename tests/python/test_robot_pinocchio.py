"""pvc's URDF robot model against Pinocchio on URDFs that no one here wrote.

Pinocchio (`pin` on PyPI) and `example-robot-data` (its URDFs: Panda, UR5, Kinova, xArm 7,
Unitree Z1, SO-101, a double pendulum with continuous joints) are test-only dependencies.
pvc's model is evaluated by the Rust example `robot_eval` (JSON in, JSON out); Pinocchio's
model is built from the same file with the joints that are not on pvc's chain to the tool
locked at 0 (pvc merges them; it lists them as "locked"). At seeded random q, q̇, q̈ both must
give the same inverse dynamics (RNEA with gravity), gravity torques, mass matrix, tool pose,
tool Jacobian (LOCAL_WORLD_ALIGNED: tool-point velocity, root axes), tool classical
acceleration at q̈ = 0 (J̇ q̇) and forward dynamics (Pinocchio's ABA, with the URDF's damping
and friction as Pinocchio read them), to 1e-9 relative to the largest entry of each quantity.
"""
import importlib.metadata
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

REPO = Path(__file__).resolve().parents[2]
RTOL = 1e-9
STATES = 25

# (URDF path inside example-robot-data's robots/, tool link)
ROBOTS = [
    ("panda_description/urdf/panda.urdf", "panda_hand_tcp"),
    ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("kinova_description/robots/kinova.urdf", "j2s6s200_end_effector"),
    ("xarm_description/urdf/xarm7.urdf", "link_eef"),
    ("z1_description/urdf/z1.urdf", "gripperStator"),
    ("so_arm_description/urdf/so101.urdf", "gripper_frame_link"),
    ("double_pendulum_description/urdf/double_pendulum_continuous.urdf", "link2"),
]


def _robots_dir() -> Path:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("example-robot-data is not installed")
    return Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))


def _robot_eval() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    exe = target / "debug" / "examples" / "robot_eval"
    if not exe.exists():
        built = subprocess.run(
            ["cargo", "build", "-q", "-p", "pvc-opt", "--example", "robot_eval"], cwd=REPO, capture_output=True, text=True
        )
        if built.returncode != 0:
            pytest.skip(f"cannot build robot_eval: {built.stderr[-500:]}")
    return exe


def _pvc(urdf: Path, tool: str, states: list) -> dict:
    request = json.dumps({"urdf": str(urdf), "tool": tool, "states": states})
    done = subprocess.run([str(_robot_eval())], input=request, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def _pinocchio(urdf: Path, locked: list):
    full = pin.buildModelFromUrdf(str(urdf))
    ids = [full.getJointId(name) for name in locked]
    assert all(i < full.njoints for i in ids), f"locked joints {locked} not all in Pinocchio's model"
    model = pin.buildReducedModel(full, ids, pin.neutral(full)) if ids else full
    return model, model.createData()


def _pin_q(model, q):
    """pvc's joint angles as Pinocchio's configuration (continuous joints are (cos, sin))."""
    out = []
    for joint, value in zip(model.joints[1:], q):
        out += [np.cos(value), np.sin(value)] if joint.nq == 2 else [value]
    return np.array(out)


def _close(ours, theirs, what: str):
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    assert ours.shape == theirs.shape, f"{what}: shape {ours.shape} vs {theirs.shape}"
    scale = max(1.0, float(np.max(np.abs(theirs))))
    err = float(np.max(np.abs(ours - theirs)))
    assert err <= RTOL * scale, f"{what}: max difference {err:.3e} (scale {scale:.3e})"


@pytest.mark.parametrize("relpath,tool", ROBOTS, ids=[Path(r).stem for r, _ in ROBOTS])
def test_dynamics_and_kinematics_equal_pinocchio(relpath, tool):
    urdf = _robots_dir() / relpath
    assert urdf.exists(), urdf
    probe = _pvc(urdf, tool, [])
    names, n = probe["joints"], len(probe["joints"])
    model, data = _pinocchio(urdf, probe["locked"])
    assert list(model.names[1:]) == names, "same chain, same joint order"
    fid = model.getFrameId(tool, pin.BODY)
    rng = np.random.default_rng(12)
    states = [
        {
            "q": rng.uniform(-np.pi, np.pi, n).tolist(),
            "qd": rng.uniform(-2, 2, n).tolist(),
            "qdd": rng.uniform(-5, 5, n).tolist(),
            "tau_in": rng.uniform(-10, 10, n).tolist(),
        }
        for _ in range(STATES)
    ]
    ours = _pvc(urdf, tool, states)["states"]
    for state, mine in zip(states, ours):
        q, qd, qdd = _pin_q(model, state["q"]), np.array(state["qd"]), np.array(state["qdd"])
        _close(mine["tau"], pin.rnea(model, data, q, qd, qdd), "RNEA")
        _close(mine["gravity"], pin.computeGeneralizedGravity(model, data, q), "gravity")
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        _close(np.reshape(mine["mass"], (n, n)), m, "mass matrix")
        pin.framesForwardKinematics(model, data, q)
        pose = data.oMf[fid]
        _close(mine["position"], pose.translation, "tool position")
        _close(np.reshape(mine["rotation"], (3, 3)), pose.rotation, "tool rotation")
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        _close(np.reshape(mine["jacobian"], (6, n)), jac, "tool Jacobian")
        pin.forwardKinematics(model, data, q, qd, np.zeros(n))
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        _close(mine["bias_linear"], acc.linear, "tool J̇q̇ (linear)")
        _close(mine["bias_angular"], acc.angular, "tool J̇q̇ (angular)")
        # ABA has no friction: subtract the URDF's <dynamics> as Pinocchio read them
        friction = model.damping * qd + model.friction * np.sign(qd)
        _close(mine["forward"], pin.aba(model, data, q, qd, np.array(state["tau_in"]) - friction), "forward dynamics")


def test_torque_limited_time_agrees_with_toppra():
    """Same URDF (the bundled IRB140), spline, grid and limits as benches/robot_vs_toppra.py.

    Torque limits alone: both impose the rows at both ends of every interval with its
    constant s_ddot, so T agrees to solver accuracy. With the joint speed limits too, pvc
    bounds them over each whole interval and toppra at the nodes only: pvc is slower by a
    small fraction of T, never faster.
    """
    toppra = pytest.importorskip("toppra")
    from toppra import algorithm as ta_algo
    from toppra import constraint as ta_constraint

    urdf = REPO / "examples" / "robots" / "irb140.urdf"
    waypoints = np.array(
        [[-1.0, -0.2, 0.1, 0.0, 0.5, 0.0], [0.0, 0.6, -0.4, 0.8, -0.3, 1.0], [1.0, 0.9, -0.9, 1.5, 0.4, 2.0]]
    )
    n = 200
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    tau_max, qd_max = np.array(model.effortLimit), np.array(model.velocityLimit)
    path = toppra.SplineInterpolator(np.linspace(0, 1, len(waypoints)), waypoints, bc_type="not-a-knot")
    grid = np.linspace(0.0, 1.0, n + 1)
    toppra.setup_logging("WARNING")

    def times(with_velocity: bool):
        request = {"waypoints": waypoints.tolist(), "intervals": n, "velocity_limits": with_velocity}
        done = subprocess.run(
            [str(_robot_eval())],
            input=json.dumps({"urdf": str(urdf), "tool": "tool0", "states": [], "solve": request}),
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert done.returncode == 0, done.stderr
        ours = json.loads(done.stdout)["solve"]
        constraints = [
            ta_constraint.JointTorqueConstraint(
                lambda q, v, a: pin.rnea(model, data, q, v, a),
                np.column_stack([-tau_max, tau_max]),
                np.zeros(model.nv),
                discretization_scheme=ta_constraint.DiscretizationType.Interpolation,
            )
        ]
        if with_velocity:
            constraints.append(ta_constraint.JointVelocityConstraint(np.column_stack([-qd_max, qd_max])))
        _, sd, _ = ta_algo.TOPPRA(constraints, path, gridpoints=grid, solver_wrapper="seidel").compute_parameterization(0, 0)
        assert np.allclose(ours["s"], grid, atol=1e-15)
        return ours["traversal_time"], float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))

    ours, theirs = times(False)
    assert abs(ours - theirs) <= 1e-6 * theirs, (ours, theirs)
    ours, theirs = times(True)
    assert theirs * (1 - 1e-9) <= ours <= theirs * (1 + 2e-3), (ours, theirs)
