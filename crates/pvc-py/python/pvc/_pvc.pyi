"""Type stubs of the native module ``pvc._pvc`` (re-exported by ``pvc``).

Units: SI and radians. ``s`` is the dimensionless path parameter, ``v1 = s_dot`` in 1/s,
``v2 = s_ddot`` in 1/s², joint positions in rad, velocities in rad/s, accelerations in
rad/s², times in s. Array arguments accept anything ``numpy.asarray`` turns into a real
(float or integer) array; results are new float64 arrays.
"""
from __future__ import annotations

from os import PathLike
from typing import Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

__version__: str
__all__: list[str]

# ---------------------------------------------------------------- errors

class PvcError(ValueError):
    """Base class of every error raised by pvc (a subclass of ValueError)."""

class InputError(PvcError):
    """An argument with the wrong type, dtype, shape or value."""

class PathError(PvcError):
    """A path could not be built (too few rows, NaN, repeated waypoint, ...)."""

class ModelError(PvcError):
    """A model or limit with bad parameters (wrong joint count, non-finite, lower >= upper)."""

class SolveError(PvcError):
    """The time-optimal solve failed."""

class InfeasibleError(SolveError):
    """No admissible speed profile exists; the message says at which s and which joint."""

class ControllerError(PvcError):
    """The PVC, controller, plant or closed loop refused its settings or inputs."""

class LogError(PvcError):
    """Writing an MCAP log failed."""

class InternalError(PvcError):
    """A bug inside pvc (a Rust panic caught at the boundary); please report it."""

# ---------------------------------------------------------------- paths

class Path:
    """A joint-space path ``q = f(s)``; the base class of :class:`Spline` and :class:`Line`."""

    @property
    def dof(self) -> int:
        """Number of joints ``n``."""
    @property
    def s_range(self) -> tuple[float, float]:
        """The parameter interval ``(s0, sf)`` (``(0, 1)`` for every constructor here)."""
    def evaluate(self, s: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(f(s), f'(s), f''(s))``: for a 1-D ``s`` three arrays of shape ``(len(s), n)``
        (rad, rad per unit s, rad per unit s²); for a scalar three of shape ``(n,)``. ``s``
        outside ``s_range`` is clamped."""

class Spline(Path):
    """A C2 piecewise cubic path."""

    @staticmethod
    def through_waypoints(
        waypoints: ArrayLike,
        *,
        parametrisation: str = "chord_length",
        boundary: str = "not_a_knot",
        start_slope: Optional[ArrayLike] = None,
        end_slope: Optional[ArrayLike] = None,
    ) -> Spline:
        """The C2 cubic spline through ``waypoints`` (shape ``(m, n)``, rad, ``m >= 2``) over
        ``s`` in ``[0, 1]``.

        parametrisation: ``"chord_length"`` (default: ``s_i`` the cumulative joint-space
        distance, normalised) or ``"uniform"``.
        boundary: ``"not_a_knot"`` (default, as scipy's CubicSpline), ``"natural"``
        (``f'' = 0`` at both ends) or ``"clamped"`` with ``start_slope``/``end_slope``
        (shape ``(n,)``, rad per unit s; zero when omitted).
        Raises PathError (too few rows, NaN/inf, a repeated consecutive waypoint) or
        InputError (dtype, shape, unknown option)."""
    @staticmethod
    def fit_recording(
        samples: ArrayLike,
        tolerance: float = 1e-3,
        *,
        initial_segments: int = 4,
        max_knots: int = 1000,
        min_samples_per_segment: int = 8,
        noise_deadband: float = 4.0,
        best_effort: bool = False,
    ) -> tuple[Spline, FitReport]:
        """Least-squares C2 cubic spline through a dense recording (``samples`` of shape
        ``(k, n)``, rad), knots added until every sample is within ``tolerance`` (rad,
        default 1e-3). ``initial_segments``: equal knot spans of the first fit; ``max_knots``
        caps the breakpoints (both ends included); ``min_samples_per_segment``: fewest
        distinct samples per knot span (>= 4); ``noise_deadband``: radius of the chord-length
        deadband in units of the estimated noise deviation (0: plain chord length); with
        ``best_effort`` the best fit is returned even when the tolerance is not met
        (``report.tolerance_met`` is then False), otherwise PathError. Releases the GIL."""
    @staticmethod
    def from_coefficients(breaks: ArrayLike, coefficients: ArrayLike) -> Spline:
        """A spline from breakpoints (shape ``(m+1,)``, strictly increasing) and coefficients
        (shape ``(m, n, 4)``: ``c0 + c1 t + c2 t² + c3 t³`` with ``t = s - breaks[i]``)."""
    @property
    def breaks(self) -> FloatArray:
        """Breakpoints ``s_0 < ... < s_m``, shape ``(m+1,)``."""
    @property
    def coefficients(self) -> FloatArray:
        """Coefficients, shape ``(m, n, 4)`` (layout in :meth:`from_coefficients`)."""

class Line(Path):
    """The straight joint-space line ``f(s) = q0 + s (q1 - q0)``, ``s`` in ``[0, 1]``."""

    def __init__(self, q0: ArrayLike, q1: ArrayLike) -> None:
        """``q0``, ``q1``: shape ``(n,)``, rad, not equal."""

class FitReport:
    """What :meth:`Spline.fit_recording` achieved; deviations ``|f(s_k) - q_k|`` in rad."""

    @property
    def max_deviation(self) -> float:
        """Largest deviation over all samples and joints (rad)."""
    @property
    def rms_deviation(self) -> float:
        """Root mean square of the deviations (rad)."""
    @property
    def worst_sample(self) -> int:
        """Sample (0-based row) with the largest deviation."""
    @property
    def worst_joint(self) -> int:
        """Joint (0-based) with the largest deviation."""
    @property
    def knots(self) -> int:
        """Breakpoints of the spline, both ends included."""
    @property
    def samples(self) -> int:
        """Samples in the recording."""
    @property
    def iterations(self) -> int:
        """Fits solved (refinement rounds)."""
    @property
    def tolerance_met(self) -> bool:
        """Whether ``max_deviation <= tolerance``."""
    @property
    def noise_std(self) -> FloatArray:
        """Estimated standard deviation of the recording's noise per joint (rad), shape ``(n,)``."""
    @property
    def sample_s(self) -> FloatArray:
        """The parameter ``s_k`` in ``[0, 1]`` given to each sample, shape ``(k,)``."""

# ---------------------------------------------------------------- models and limits

class Constraint:
    """A source of rows ``lo <= m s_ddot + c s_dot² + d s_dot + g <= hi`` along the path."""

    @property
    def num_rows(self) -> int:
        """Rows written at every path point."""
    @property
    def dof(self) -> Optional[int]:
        """Joints the constraint is written for (None: any)."""
    @property
    def name(self) -> str:
        """Short name used in error messages."""

class JointModels(Constraint):
    """The thesis's identified joint models ``K_i u_i = T_i q̈_i + q̇_i`` (eq. 4.5): the input
    ``u_i`` is a velocity reference in rad/s with ``u_min <= u <= u_max``."""

    def __init__(self, K: ArrayLike, T: ArrayLike, u_min: ArrayLike, u_max: ArrayLike) -> None:
        """``K``: gains (nonzero), shape ``(n,)``; ``T``: time constants in s (>= 0);
        ``u_min < u_max`` in rad/s. ``T``, ``u_min``, ``u_max`` may be scalars (broadcast)."""
    @staticmethod
    def irb140() -> JointModels:
        """The IRB140 models of the thesis (appendix D.1), bounds ±5 % of ABB's maximum joint
        speeds (3.49, 3.49, 4.53, 6.28, 6.28, 7.85 rad/s)."""
    @property
    def K(self) -> FloatArray: ...
    @property
    def T(self) -> FloatArray: ...
    @property
    def u_min(self) -> FloatArray: ...
    @property
    def u_max(self) -> FloatArray: ...

class LinearDynamics(Constraint):
    """Constant-coefficient dynamics ``M q̈ + D q̇ = τ`` (thesis eq. 2.8), ``tau_min <= τ <= tau_max``."""

    def __init__(self, M: ArrayLike, D: ArrayLike, tau_min: ArrayLike, tau_max: ArrayLike) -> None:
        """``M``, ``D``: ``(n, n)`` matrices or 1-D diagonals; bounds: scalars or ``(n,)``, in
        the input's unit (N·m for torques)."""

class VelocityLimits(Constraint):
    """Joint velocity limits ``|q̇_i| <= qd_max_i``."""

    def __init__(self, qd_max: ArrayLike) -> None:
        """``qd_max``: shape ``(n,)``, rad/s, positive."""

class AccelerationLimits(Constraint):
    """Joint acceleration limits ``qdd_min <= q̈ <= qdd_max``."""

    def __init__(self, qdd_max: ArrayLike, qdd_min: Optional[ArrayLike] = None) -> None:
        """``qdd_max``: shape ``(n,)``, rad/s²; ``qdd_min`` defaults to ``-qdd_max``."""

class RobotError(ModelError):
    """A URDF that cannot be read or describes an impossible robot; the message names the link or joint."""

class Robot:
    """A rigid-body robot from a URDF: the serial chain from the root link to a tool frame.
    Units: SI and radians, root frame, gravity ``(0, 0, -9.81)`` m/s². Every ``q``, ``qd``,
    ``qdd``, ``tau`` has shape ``(dof,)``."""

    @staticmethod
    def from_urdf(
        path: Union[str, PathLike[str]],
        tool: str,
        tool_offset: Optional[Sequence[float]] = None,
        tool_rpy: Optional[Sequence[float]] = None,
    ) -> Robot:
        """Loads a URDF file with the tool at link ``tool``, offset by ``tool_offset`` (m) and
        rotated by ``tool_rpy`` (rad, roll-pitch-yaw) in that link's frame. Raises
        :class:`RobotError` naming the link or joint of a bad model."""
    @property
    def dof(self) -> int:
        """Joints of the chain to the tool."""
    @property
    def joint_names(self) -> list[str]:
        """The URDF names of the chain's joints, ``q1…qn`` in order."""
    @property
    def locked_joints(self) -> list[str]:
        """Moving joints off the chain, held at 0 and merged into their links."""
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, gravity: bool = True) -> FloatArray:
        """Inverse dynamics ``M(q) q̈ + C(q, q̇) q̇ (+ g(q))`` (N·m or N), without friction."""
    def gravity(self, q: ArrayLike) -> FloatArray:
        """Gravity torques ``g(q)`` (N·m or N)."""
    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """The joint-space mass matrix ``M(q)``, shape ``(n, n)`` (kg·m² or kg)."""
    def tool_pose(self, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Forward kinematics of the tool frame: ``(position (3,) m, rotation (3, 3))``, root frame."""
    def jacobian(self, q: ArrayLike) -> FloatArray:
        """The tool Jacobian, shape ``(6, n)``: linear rows (tool-point velocity) first, then
        angular, root axes."""
    def tool_bias_acceleration(self, q: ArrayLike, qd: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``J̇ q̇``, the tool's acceleration at ``q̈ = 0``: ``(linear (3,) m/s², angular (3,) rad/s²)``."""
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> FloatArray:
        """Joint accelerations (rad/s²) under ``tau``, with the URDF's damping and Coulomb friction."""
    def tool_line_path(self, q_start: ArrayLike, end: Sequence[float], waypoints: int = 41) -> Path:
        """A path whose tool point runs straight from its position at ``q_start`` to ``end``
        (m, root frame) at ``q_start``'s orientation: inverse kinematics at ``waypoints``
        points, then the C2 spline through them, ``s`` in ``[0, 1]``."""
    def velocity_limits(self) -> VelocityLimits:
        """Joint speed limits from the URDF's ``<limit velocity>``."""

class TorqueLimits(Constraint):
    """``|τ_i| <= tau_max_i`` by inverse dynamics, with the URDF's damping and Coulomb friction."""

    def __init__(self, robot: Robot, tau_max: Optional[ArrayLike] = None, scale: float = 1.0) -> None:
        """``tau_max`` (N·m or N, one per joint), else the URDF's ``<limit effort>`` times ``scale``."""

class ToolSpeedLimit(Constraint):
    """The tool point's linear speed ``|J_v q̇| <= v_max``."""

    def __init__(self, robot: Robot, v_max: float) -> None:
        """``v_max`` in m/s, > 0."""

class ToolAccelerationLimit(Constraint):
    """The tool point's linear acceleration at most ``a_max``, per root axis or as a norm."""

    def __init__(self, robot: Robot, a_max: float, norm: bool = False) -> None:
        """``a_max`` in m/s², > 0; ``norm=True``: ``|p̈| <= a_max`` as a conservative polytope
        inside the ball (pvc-opt's ``ToolAccelerationLimit::norm``)."""

class JointRanges(Constraint):
    """The path stays inside the URDF's joint ranges ``<limit lower upper>`` (rad or m)."""

    def __init__(self, robot: Robot) -> None:
        """The ranges of ``robot``'s chain joints (continuous joints have none)."""

class GridConstraint(Constraint):
    """The generic form, for a user's own dynamics (pinocchio, Drake, by hand): the
    coefficients of ``lo <= m s_ddot + c s_dot² + d s_dot + g <= hi`` given on a grid.

    Between grid points the coefficients are interpolated linearly in ``s`` (and held outside
    the grid). ``pvc.solve`` solves on this grid when given neither ``intervals`` nor
    ``grid``, so the rows are exact at the collocation points; refinement (on by default)
    then adds nodes where the rows are interpolated. The dense check (``Result.dense_violation``)
    and refinement evaluate these rows by the same interpolation: they prove the interpolated
    rows, not the model the coefficients were sampled from (sample it finely where it bends).
    For rigid-body dynamics ``M(q) q̈ + C(q, q̇) q̇ + g(q) = τ``
    along ``q = f(s)``: ``m = M f'``, ``c = M f'' + C(q, f') f'``, ``d = D f'`` (viscous
    friction), ``g = g(q)``."""

    def __init__(
        self,
        s: ArrayLike,
        m: ArrayLike,
        c: ArrayLike,
        d: ArrayLike,
        g: ArrayLike,
        lo: ArrayLike,
        hi: ArrayLike,
        *,
        kind: str = "input",
        joints: Optional[Sequence[Optional[int]]] = None,
    ) -> None:
        """``s``: shape ``(N+1,)``, strictly increasing; ``m, c, d, g``: shape ``(N+1, n)``
        (row ``k`` at ``s[k]``, one column per constraint row), or ``(N+1,)`` for a single
        row; ``lo``, ``hi``: scalars, ``(n,)`` or ``(N+1, n)`` (``(N+1,)`` for a single row)
        with ``lo < hi`` (``±inf`` allowed for one side). ``joints``: per column the joint
        it belongs to (0-based) or None for a row on no joint (e.g. one ``s_dot² <= bmax(s)``
        row: ``m = d = g = 0``, ``c = 1``, ``hi = bmax``); left out, column ``j`` is joint
        ``j`` and the path must have ``n`` joints — except for a single row given as
        ``(N+1,)``, which is on no joint. Rows on no joint are labelled ``("user", k)``
        (``user row k+1`` in messages) whatever ``kind``. ``kind`` of the rows on a joint:
        ``"input"`` (default: reported in ``Result.tau``), ``"velocity"``,
        ``"acceleration"``, ``"position"`` or ``"other"``."""
    @property
    def s(self) -> FloatArray:
        """The grid the coefficients are given on."""
    @property
    def intervals(self) -> int:
        """``len(s) - 1``: the default ``intervals`` of a solve with this constraint."""

# ---------------------------------------------------------------- solve

class Smoothing:
    """The smoothing stage (thesis §4.3): with ``T <= (1 + epsilon) T*``, minimise the squared
    differences of ``s_ddot`` and of the normalised inputs along the grid."""

    def __init__(
        self,
        epsilon: Optional[float] = None,
        *,
        weight_acceleration: Optional[float] = None,
        weight_input: Optional[float] = None,
        max_iterations: Optional[int] = None,
    ) -> None:
        """epsilon: allowed relative increase of T; weights of the two roughness sums relative
        to their time-optimal values; max_iterations: convex solves at most where
        velocity-linear terms exist. Each left out takes the Rust default
        (``pvc.defaults()["smoothing.time_slack"]`` 0.02, ``…weight_acceleration`` 1,
        ``…weight_input`` 1, ``…max_iterations`` 2)."""
    epsilon: float
    weight_acceleration: float
    weight_input: float
    max_iterations: int

def solve(
    path: Union[Path, Problem],
    *constraints: Union[Constraint, Sequence[Constraint]],
    intervals: Optional[int] = None,
    grid: Optional[ArrayLike] = None,
    s_dot_start: Optional[float] = None,
    s_dot_end: Optional[float] = None,
    smoothing: Union[None, bool, float, Smoothing] = None,
    refinement: Union[None, bool, dict[str, float]] = None,
    backend: Optional[str] = None,
    dense_factor: Optional[int] = None,
    scp_tolerance: Optional[float] = None,
    scp_max_iterations: Optional[int] = None,
    max_clarabel_iterations: Optional[int] = None,
    solver_tolerance: Optional[float] = None,
    accept_almost_solved: Optional[bool] = None,
    feasibility_tolerance: Optional[float] = None,
    error_estimate: Optional[bool] = None,
    discretisation: Optional[str] = None,
) -> Result:
    """The minimum-time speed profile along ``path`` under every constraint given — or of a
    :class:`Problem` loaded from a problem file (then no constraints, grid or boundary speeds:
    the file's; the result is ``pvc-cli solve``'s, bit for bit).

    Every keyword left out (None) takes the problem file's value, else the Rust default
    (``pvc_opt::SolveSettings::default()``; ``pvc.defaults()`` lists them by the problem
    format's keys: ``grid.intervals`` 1000, ``grid.dense_factor`` 10, ``grid.backend``
    "auto", ``solver.scp_tolerance`` 1e-5, …).

    constraints: models and limits (or lists of them), at least one.
    intervals: at least N grid intervals, shared out by segment length with every knot of
    the path a node, then split where the limits need it. grid: the grid itself instead (strictly
    increasing, inside the path's range, need not be uniform); with neither, a
    GridConstraint's own grid is used if one is given. refinement: after the first solve,
    split the intervals where the dense check finds the limits broken between nodes and
    re-solve — True (the defaults: target 1e-3 of the bound, at most 6 rounds and 200 000
    intervals), False (solve on the first grid only), or a dict with any of ``target``,
    ``max_rounds``, ``max_intervals``; so ``Result.s`` may be non-uniform and longer than
    ``intervals + 1``. s_dot_start / s_dot_end: boundary path speeds in 1/s (rest to rest by
    default). smoothing: False (off, the default), True (Smoothing()), a float (its
    epsilon) or a Smoothing. backend: "auto" (without smoothing the reachability sweep
    where it proves its answer optimal, within scp_tolerance of T for velocity-linear rows;
    else Clarabel, with SCP for velocity-linear rows), "socp" or "reachability".
    dense_factor: sub-intervals per interval of the check between grid points.
    scp_tolerance: the relative accuracy in T asked of velocity-linear rows, in (0, 1): SCP
    stops when T changes by at most this fraction, and "auto" keeps a sweep proven within it;
    scp_max_iterations caps SCP. max_clarabel_iterations, solver_tolerance: Clarabel's limits.
    accept_almost_solved: accept Clarabel's AlmostSolved when the check proves the
    constraints hold. feasibility_tolerance: largest relative violation at a collocation
    point for a result to be returned. error_estimate: estimate T's discretisation error
    (``Result.t_error_estimate``; default True, ``grid.error_estimate``). discretisation:
    "first_order" (the default: ``s_ddot`` constant on each interval, T first order in the
    grid size) or "second_order" (``s_ddot`` linear across each interval, ``Result.delta``:
    T second order, on the 6-axis benchmark at N = 1000 within 2e-5 of the true minimum time
    against 1e-3; with velocity-linear rows such as JointModels by SCP over linearised
    polygons; not with smoothing; docs/accuracy.md).

    Releases the GIL while it runs, and uses up to one thread per core (the same answer, to
    the last bit, on any number of cores). Raises InfeasibleError (where and which joint),
    ModelError (joint counts), SolveError (solver status), InputError (a keyword of the wrong
    type or outside its range, the range of the problem file's key, docs/problem-format.md)."""

class Problem:
    """A problem file read, validated and lowered by the library (docs/problem-format.md):
    the object ``pvc-cli`` solves. Pass it to :func:`solve`."""

    @property
    def name(self) -> str:
        """The problem's ``name``, else its file."""
    @property
    def file(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def path(self) -> Path: ...
    @property
    def intervals(self) -> int:
        """Grid intervals N it is solved on (before refinement)."""
    @property
    def input_unit(self) -> str:
        """Unit of the model's inputs (``"-"`` without a model)."""
    @property
    def constraints(self) -> list[str]:
        """The ``kind`` of each ``[[constraint]]``, in file order."""

class Plan:
    """A plan file checked by pvc-core's loader (magic, version, both CRC-32s, sizes, every
    value): its header. Made by :func:`load_plan`."""

    @property
    def version(self) -> int: ...
    @property
    def dof(self) -> int: ...
    @property
    def segments(self) -> int:
        """Cubic segments of the path."""
    @property
    def profile_points(self) -> int:
        """Profile grid points ``N + 1``."""
    @property
    def model(self) -> str:
        """``"joint_models"`` or ``"joint_acceleration"``."""
    @property
    def traversal_time(self) -> float:
        """``T`` of the profile, s."""
    @property
    def time_optimal(self) -> float:
        """``T*`` before smoothing, s."""
    @property
    def s_range(self) -> tuple[float, float]: ...
    def to_bytes(self) -> bytes: ...
    def __len__(self) -> int:
        """File length in bytes."""

def load_plan(path: Union[str, PathLike[str]]) -> Plan:
    """Reads and validates a plan file (at most the format's largest size, checked before
    reading). Raises InputError with the loader's reason (truncated, corrupted, wrong
    version, a bad value) naming the file."""

def load_problem(file: Union[str, PathLike[str]]) -> Problem:
    """Reads and validates a TOML problem file (relative paths inside it are relative to its
    directory). Raises InputError, PathError or ModelError naming the file, line, column and
    key (``constraint[1].input_max``), joints as ``q1…qn``."""

def defaults() -> dict[str, Union[float, str, bool, None]]:
    """Every default of the problem format by its dotted key (``"grid.intervals"``,
    ``"simulate.pvc.h"``, …), read from the Rust ``Default``s: what an argument left out of
    :func:`solve`, :class:`Smoothing`, :class:`Pvc` or :func:`simulate` takes."""

class Result:
    """A solved speed profile on the grid ``s_0 < ... < s_N`` (N+1 nodes)."""

    @property
    def s(self) -> FloatArray:
        """Grid, shape ``(N+1,)``."""
    @property
    def b(self) -> FloatArray:
        """``b = s_dot²`` at the nodes (1/s²), shape ``(N+1,)``."""
    @property
    def v1(self) -> FloatArray:
        """Nominal path speed ``v1 = s_dot = sqrt(b)`` (1/s), shape ``(N+1,)``."""
    @property
    def v2(self) -> FloatArray:
        """Nominal path acceleration ``v2 = s_ddot`` at the nodes (1/s²), shape ``(N+1,)``:
        the mean of the two adjacent intervals' ``a``, the end interval's at the ends."""
    @property
    def a(self) -> FloatArray:
        """``s_ddot`` per interval (1/s²), shape ``(N,)``: ``(b[k+1] - b[k]) / (2 Δs_k)``, its
        mean over the interval with discretisation="second_order"."""
    @property
    def delta(self) -> FloatArray:
        """The change of ``s_ddot`` across each interval (1/s²), shape ``(N,)``: ``s_ddot =
        a[k] + (t - 1/2) delta[k]`` at the fraction ``t`` of interval ``k``; zeros with
        discretisation="first_order"."""
    @property
    def discretisation(self) -> str:
        """The discretisation solved: "first_order" or "second_order"."""
    @property
    def tau(self) -> FloatArray:
        """Values of the input rows (torque in N·m, or the thesis's velocity reference in rad/s)
        at the nodes, shape ``(N+1, len(tau_joints))``."""
    @property
    def tau_normalized(self) -> FloatArray:
        """``tau`` mapped from ``[lo, hi]`` to ``[-1, 1]`` (±1: on a bound)."""
    @property
    def tau_joints(self) -> list[int]:
        """Joint of each column of ``tau``."""
    @property
    def T(self) -> float:
        """Traversal time ``T = Σ 2 Δs_k / (sqrt(b_k) + sqrt(b_{k+1}))`` in s."""
    @property
    def traversal_time(self) -> float:
        """Same as ``T``."""
    @property
    def time_optimal(self) -> float:
        """The time-optimal ``T*`` before smoothing (s); equal to ``T`` without smoothing."""
    @property
    def t_error_estimate(self) -> Optional[float]:
        """The estimated discretisation error of ``time_optimal``, ``T*_N - T*_inf`` (s;
        positive: the continuous optimum is faster): the time-optimal stage solved again on
        the final grid with every other node removed (the path's knots kept), Richardson's
        step for the first-order scheme (0.76-0.95 of the true error on the test problems).
        None when off (``error_estimate=False``), when every node is a knot, or when the
        coarser problem fails."""
    @property
    def status(self) -> str:
        """How the last convex solve ended: ``"solved"`` or an accepted ``"almost_solved"``."""
    @property
    def backend(self) -> str:
        """``"socp"``, ``"scp"`` (sequential convex programming, velocity-linear terms) or
        ``"reachability"``."""
    @property
    def iterations(self) -> int:
        """Interior-point iterations summed over every Clarabel solve (0 for reachability)."""
    @property
    def scp_iterations(self) -> int:
        """Convex problems solved in the time-optimal stage."""
    @property
    def scp_converged(self) -> bool:
        """Whether SCP stopped on its tolerance."""
    @property
    def smoothing_iterations(self) -> int:
        """Convex problems solved in the smoothing stage (0 without smoothing)."""
    @property
    def solve_time(self) -> float:
        """Wall time of the Rust solve (rows, convex solves, checks) in s."""
    @property
    def dense_violation(self) -> float:
        """Largest relative violation of the exact constraints on a grid ``dense_factor``×
        denser than the solve grid (between grid points). A ``GridConstraint``'s rows are
        evaluated by their linear interpolation, not by the model they were sampled from."""
    @property
    def collocation_violation(self) -> float:
        """Largest relative violation at the collocation points."""
    @property
    def worst_violation(self) -> Optional[tuple[float, str, int]]:
        """Where the largest dense violation is: ``(s, kind, joint)``, or None. ``joint`` is
        0-based; for the kinds on no joint (``"tool_speed"``, ``"tool_acceleration"``,
        ``"user"``) it numbers the row within its constraint (the direction of a tool
        acceleration row)."""
    @property
    def binding(self) -> list[Optional[tuple[str, int]]]:
        """Per node, the row closest to its bound as ``(kind, joint)`` (as in
        ``worst_violation``), or None."""
    @property
    def refinement(self) -> Optional[dict[str, object]]:
        """What grid refinement did (None when off): ``target``, ``rounds``, ``outcome``
        (``"target_met"``, ``"max_rounds"``, ``"max_intervals"``, ``"no_dense_check"``,
        ``"solve_failed"``), ``error`` (of a failed re-solve) and ``history``: ``(intervals,
        dense_violation, T)`` of every solve, the last being this result's."""
    @property
    def optimality(self) -> dict[str, object]:
        """What is proven about optimality in the discrete problem: ``certified`` (bool),
        ``time_lower_bound`` and ``gap_bound`` (s, or None where no bound is known)."""
    @property
    def dof(self) -> int: ...
    @property
    def intervals(self) -> int:
        """Number of grid intervals N (after refinement)."""
    def roughness(self) -> tuple[float, float]:
        """``(Σ (a_{k+1} - a_k)², Σ_k Σ_j (τ̂_j(k+1) - τ̂_j(k))²)``: the smoothing measures."""
    def trajectory(self, dt: float) -> Trajectory:
        """The time-domain trajectory sampled every ``dt`` seconds (exact within the
        discretisation: ``s_ddot`` constant on each interval). Raises InputError for a bad
        ``dt``."""
    def plan_bytes(self) -> bytes:
        """The plan file a robot driver follows (docs/plan-format.md): path, profile tables,
        model and limits. For a result of a problem file the bytes are ``pvc-cli solve
        --plan``'s; otherwise the plan carries the :class:`JointModels` solved with. Raises
        ModelError for a model a plan cannot carry (a coupled ``linear`` model, a URDF robot)."""
    def write_plan(self, path: Union[str, PathLike[str]]) -> None:
        """Writes :meth:`plan_bytes` to ``path`` atomically (nothing left on failure; a
        missing directory raises InputError)."""

class Trajectory:
    """A trajectory sampled at ``t = 0, dt, 2 dt, ...`` and at exactly ``T``."""

    t: FloatArray
    """Sample times (s), shape ``(k,)``."""
    s: FloatArray
    """Path parameter, shape ``(k,)``."""
    s_dot: FloatArray
    """Path speed (1/s)."""
    s_ddot: FloatArray
    """Path acceleration (1/s²)."""
    q: FloatArray
    """Joint positions (rad), shape ``(k, n)``."""
    qd: FloatArray
    """Joint velocities (rad/s), shape ``(k, n)``."""
    qdd: FloatArray
    """Joint accelerations (rad/s²), shape ``(k, n)``."""
    tau: FloatArray
    """Inputs, shape ``(k, len(tau_joints))``."""
    tau_joints: list[int]
    T: float
    """Traversal time (s)."""
    def __len__(self) -> int: ...

# ---------------------------------------------------------------- the PVC

REASONS: list[str]
"""Every reason a PVC step can give, in the order of ``Run.metrics["reason_counts"]``."""

class PvcOutput:
    """What one :meth:`Pvc.step` returns."""

    @property
    def sigma(self) -> float:
        """``σ`` at the start of the period."""
    @property
    def sigma_dot(self) -> float:
        """``σ̇`` at the start of the period (1/s, >= 0)."""
    @property
    def sigma_ddot(self) -> float:
        """``σ̈`` applied over the period (1/s²): feed it to the controller
        (``τ = β1 σ̈ + β2``)."""
    @property
    def gamma(self) -> float:
        """Profile scaling ``γ`` at the start of the period, in [0, 1]."""
    @property
    def u(self) -> float:
        """The unsaturated command ``u = γ² v2 + α/2 (γ² v1² - σ̇²)`` (eq. 3.14), 1/s²."""
    @property
    def lower(self) -> float:
        """``σ̈min`` from the joint bounds (eq. 3.4–3.5), 1/s²."""
    @property
    def upper(self) -> float:
        """``σ̈max``, 1/s²."""
    @property
    def limits_active(self) -> bool:
        """Listing D.6's LimitsActive."""
    @property
    def limiting_joint(self) -> Optional[int]:
        """The joint (from 0) whose bound set ``σ̈``."""
    @property
    def v1(self) -> float:
        """Nominal speed ``v1(σ)`` (1/s)."""
    @property
    def v2(self) -> float:
        """Nominal acceleration ``v2(σ)`` (1/s²)."""
    @property
    def reason(self) -> str:
        """One of :data:`REASONS`: ``"nominal"``, ``"saturated_low"``, ``"saturated_high"``,
        ``"bounds_inverted"``, ``"scaling"``, ``"stopping"``, ``"stopped"``, ``"off"``,
        ``"stalled"``, ``"invalid_input"``, ``"fault_stop"``, ``"paused"``."""
    def to_dict(self) -> dict[str, Union[float, bool, int, str, None]]: ...

class Pvc:
    """The Path Velocity Controller (thesis ch. 3): tracks a profile ``v1(s), v2(s)``, slowing
    down along the path when the joints' limits would be broken.

    Settings (keyword arguments; the defaults are pvc-core's ``PvcSettings::default()``, as
    ``pvc.defaults()["simulate.pvc.*"]`` reports them, checked against these docs by the tests):

    - ``preset``: ``"default"`` or ``"thesis"`` (forward Euler, linear lookup, inverted bounds
      passed through, no terminal landing: the thesis's Simulink model);
    - ``h`` sample time, s (0.004); ``alpha`` internal feedback gain of eq. 3.14 (0);
      ``k`` profile-scaling gain of eq. 3.10 (0: no scaling); ``sfeps`` stopper tolerance
      (1e-6); ``beta1_tolerance`` (1e-9);
    - ``bounds_policy``: ``"decelerate"`` (default), ``"pass_through"`` (the thesis),
      ``"hardest_joint"`` — what to do when ``σ̈min > σ̈max``;
    - ``integrator``: ``"exact"`` (constant ``σ̈`` over the period, default) or
      ``"forward_euler"``; ``interpolation``: ``"squared_speed"`` (default) or ``"linear"``;
    - ``beta_filter_time_constant``: s, or None (default) for no filter on ``β1, β2``;
    - ``stall_steps`` (25), ``stall_speed`` (1e-6 1/s), ``accel_limit`` (1e6 1/s²),
      ``terminal_landing`` (True).

    Unknown settings or wrong types raise InputError; out-of-range values ControllerError
    (the message names the key, as a problem file's ``[simulate.pvc]``).
    """

    def __init__(self, result: Result, **settings: object) -> None:
        """``settings``: the keys above, each left out taking the Rust default."""
    @staticmethod
    def from_profile(s: ArrayLike, v1: ArrayLike, v2: ArrayLike, **settings: object) -> Pvc:
        """A PVC on tables ``s`` (strictly increasing), ``v1 >= 0`` (1/s), ``v2`` (1/s²)."""
    def step(self, beta1: ArrayLike, beta2: ArrayLike, tau_min: ArrayLike, tau_max: ArrayLike) -> PvcOutput:
        """One control period: from the controller's ``β1, β2`` (``τ = β1 σ̈ + β2`` per joint,
        eq. 3.2) and the input limits, returns the output and advances ``σ, σ̇, γ`` by ``h``.
        Non-finite values never raise: the step reports ``"invalid_input"``, holds the last
        usable bounds and latches a fault stop (``faulted``; later steps report
        ``"fault_stop"``, braking along the path to rest) until :meth:`clear_fault`."""
    def reset(self) -> None:
        """Back to ``σ = s0``, ``σ̇ = 0``, ``γ = 1``, enabled."""
    def set_state(self, sigma: float, sigma_dot: float, gamma: float) -> None: ...
    def set_speed_override(self, kappa: float) -> None:
        """The speed override ``κ`` in [0, 1] (clamped, NaN → 0), reached at the PVC's
        override rate with ``σ̇, σ̈`` within the bounds; ``κ = 0`` brakes to rest on the path
        and holds there (reason ``"paused"``): pause is ``set_speed_override(0)``, resume
        ``set_speed_override(1)``."""
    @property
    def speed_override(self) -> float:
        """The override ``κ`` the speed scale ramps to."""
    @property
    def speed_scale(self) -> float:
        """The speed scale in effect now, in [0, 1] (0 once a fault stop has ramped down)."""
    def fault_stop(self) -> None:
        """Latches a fault stop (e.g. on stale measurements)."""
    def clear_fault(self) -> None:
        """Clears a latched fault stop: the scale ramps back to the override from where the
        PVC is. The next invalid input latches it again."""
    @property
    def faulted(self) -> bool:
        """Whether a fault stop is latched."""
    @property
    def sigma(self) -> float: ...
    @property
    def sigma_dot(self) -> float: ...
    @property
    def gamma(self) -> float: ...
    enabled: bool
    """The on/off switch; off holds every integrator at rest."""
    @property
    def finished(self) -> bool:
        """Stopped at ``sf``."""
    @property
    def stalled(self) -> bool: ...
    @property
    def h(self) -> float: ...
    @property
    def s_range(self) -> tuple[float, float]: ...
    def __len__(self) -> int: ...

# ---------------------------------------------------------------- follower (robot drivers)

class Setpoint:
    """One control period of a :class:`Follower`: the setpoint to send to the robot."""

    @property
    def q_ref(self) -> FloatArray:
        """``q_ref = f(σ)`` (rad), shape ``(n,)``."""
    @property
    def qd_ref(self) -> FloatArray:
        """``q̇_ref = f'(σ) σ̇`` (rad/s)."""
    @property
    def qdd_ref(self) -> FloatArray:
        """``q̈_ref = f'(σ) σ̈ + f''(σ) σ̇²`` (rad/s²)."""
    @property
    def input(self) -> FloatArray:
        """The controller's input ``τ = β1 σ̈ + β2`` in the plan model's unit: the model's
        feed-forward ``K⁻¹(T q̈_ref + q̇_ref)`` for joint models (rad/s for the thesis's; a
        diagonal ``linear`` model's plan carries its own input unit, e.g. N·m:
        docs/plan-format.md), ``q̈_ref`` (rad/s²) for joint acceleration; with ``controller="pid"`` the thesis's feed-forward + PID. In a fault
        stop always the model's feed-forward."""
    @property
    def pvc(self) -> PvcOutput:
        """The PVC's output of the period (σ, σ̇, σ̈, γ, bounds, reason)."""
    @property
    def reason(self) -> str:
        """The PVC's reason, as :attr:`PvcOutput.reason`."""
    @property
    def sigma(self) -> float:
        """``σ`` at the start of the period (the reference is ``f(σ)``)."""
    @property
    def sigma_dot(self) -> float: ...
    @property
    def sigma_ddot(self) -> float: ...
    @property
    def progress(self) -> float:
        """``(σ − s0)/(sf − s0)`` at the start of the period, in [0, 1]."""
    @property
    def speed_scale(self) -> float:
        """The speed scale at the end of the period, in [0, 1]."""
    @property
    def state(self) -> str:
        """What the follower does after this period (as :attr:`Follower.state`)."""
    @property
    def issue(self) -> Optional[str]:
        """Why the measurement was refused (it latched a fault stop), e.g. ``"measurement of
        q2 is not finite"``, ``"measurement is stale (…)"``; None for a good one."""

class Follower:
    """A plan file followed one control period at a time, as a robot driver does (pvc-core's
    ``Follower``): measured state in, setpoint out. What an operator does maps to
    :meth:`set_speed_override`, :meth:`pause` / :meth:`resume` and :meth:`start_at`; the path
    is never left (every setpoint is ``f(σ)`` with the PVC's ``σ̇, σ̈``).

    A measurement that is not finite, older than ``max_measurement_age``, moved more than
    ``max_position_step`` since the last good one, or lies farther than ``max_tracking_error``
    from the reference does not raise: it latches a **fault stop** (``Setpoint.issue`` says
    why, the reason is ``"fault_stop"``), braking along the path to rest on the model alone,
    until :meth:`resume`. Arguments of the wrong shape or type raise InputError.

    ``plan``: the bytes of a plan file (:meth:`Result.plan_bytes`, ``pvc-cli solve --plan``),
    a :class:`Plan` (:func:`load_plan`) or a :class:`Result`.

    ``controller``: ``"feedforward"`` (the plan model's feed-forward; the robot's servo closes
    the loop) or ``"pid"`` (the thesis's feed-forward + PID on a joint-models plan, what
    :func:`simulate` runs) with gains ``kp``, ``ki``, ``kv`` (a scalar or one per joint, each
    in [0, 1e9]; default the thesis's §4.5, as :func:`simulate`).

    Measurement checks (None: pvc-core's ``FollowerSettings::default()``, listed by
    :attr:`checks`): ``max_measurement_age`` (0.012 s), ``max_position_step`` (0.1 rad),
    ``max_tracking_error`` (0.1 rad). ``**settings``: the PVC's, as for :class:`Pvc`
    (``h`` = 0.004 s, ``alpha``, ``k``, …). Out-of-range values raise ControllerError, a bad
    plan InputError with the loader's reason.
    """

    def __init__(
        self,
        plan: Union[bytes, bytearray, Plan, Result],
        *,
        controller: str = "feedforward",
        kp: Optional[ArrayLike] = None,
        ki: Optional[ArrayLike] = None,
        kv: Optional[ArrayLike] = None,
        max_measurement_age: Optional[float] = None,
        max_position_step: Optional[float] = None,
        max_tracking_error: Optional[float] = None,
        **settings: object,
    ) -> None: ...
    def step(self, q: ArrayLike, qd: ArrayLike, age: float = 0.0) -> Setpoint:
        """One control period: the measured joint positions ``q`` (rad) and velocities ``qd``
        (rad/s), each of shape ``(n,)``, measured ``age`` s ago; returns this period's
        setpoint and advances ``σ`` by ``h``. Raises InputError for a wrong length or dtype
        (the follower's state is left as it was)."""
    def set_speed_override(self, kappa: float) -> None:
        """The speed override ``κ`` in [0, 1], reached at the PVC's override rate with the
        setpoint within the limits; held while paused. A NaN or a value outside [0, 1] raises
        InputError."""
    def pause(self) -> None:
        """Brakes along the path to rest within the limits (state ``"pausing"``, then
        ``"paused"``)."""
    def resume(self) -> None:
        """Ends a pause or a fault stop: back to the speed override from where the path is.
        A measurement that is still bad latches the fault stop again."""
    def start_at(self, sigma: float, sigma_dot: float) -> None:
        """Takes over the path at ``σ`` (clamped to the path) moving at ``σ̇ >= 0`` (1/s): the
        speed scale starts at ``σ̇ / v1(σ)`` and ramps to the override. Non-finite values or a
        negative ``σ̇`` raise InputError."""
    @property
    def state(self) -> str:
        """``"running"``, ``"pausing"``, ``"paused"``, ``"fault_stopping"``,
        ``"fault_stopped"`` or ``"finished"``."""
    @property
    def sigma(self) -> float: ...
    @property
    def sigma_dot(self) -> float: ...
    @property
    def speed_scale(self) -> float: ...
    @property
    def speed_override(self) -> float:
        """The override the speed scale ramps to (0 while paused)."""
    @property
    def faulted(self) -> bool:
        """Whether a fault stop is latched."""
    @property
    def dof(self) -> int: ...
    @property
    def s_range(self) -> tuple[float, float]: ...
    @property
    def h(self) -> float: ...
    @property
    def checks(self) -> dict[str, float]:
        """The measurement checks in use (``max_measurement_age``, ``max_position_step``,
        ``max_tracking_error``)."""
    def __len__(self) -> int:
        """The plan's profile grid points."""

# ---------------------------------------------------------------- closed loop

def simulate(
    result: Result,
    *,
    models: Optional[JointModels] = None,
    gain_factors: Optional[ArrayLike] = None,
    noise_std: Optional[tuple[float, float]] = None,
    seed: Optional[int] = None,
    kp: Optional[ArrayLike] = None,
    ki: Optional[ArrayLike] = None,
    kv: Optional[ArrayLike] = None,
    kinematics: Optional[str] = "auto",
    t_max: Optional[float] = None,
    settle_time: Optional[float] = None,
    record: bool = True,
    **settings: object,
) -> Run:
    """Runs the closed loop PVC → thesis controller (eq. 4.6–4.10) → thesis plant
    (``K/((T s + 1) s)`` per joint, exact zero-order hold, inputs saturated at the models'
    bounds) on ``result``'s profile, from rest at ``f(s0)``, in Rust with the GIL released.

    A result solved from a :class:`Problem` runs the file's ``[simulate]``: every keyword
    given replaces its key, every one left out (None) keeps the file's value, else the Rust
    default (``pvc.defaults()``). The loop is ``pvc-cli simulate``'s (pvc-spec).

    models: the controller's and plant's JointModels (default: the problem's model, or those
    the result was solved with). gain_factors: plant gain errors per joint (thesis Simulation 4: ``[0.8, 1, ...]``).
    noise_std: measurement noise (rad, rad/s; default none), seeded by ``seed`` (default 0).
    kp, ki, kv: PID gains (scalars or per joint; default the thesis's 20, 1, 0.5/0.3). kinematics: ``"auto"``
    (IRB140 TCP error for 6 joints), ``"irb140"`` or None. t_max: time limit in s (default
    ``10 T + 1``). settle_time: s simulated after the end (default 0). record: keep per-period arrays
    (False: metrics only, faster). ``**settings``: the PVC's, as for :class:`Pvc`."""

class Run:
    """A simulated run: per-period arrays (attributes) and its metrics.

    Arrays (one entry per control period k, at ``t = k h``): ``t``, ``sigma``, ``sigma_dot``,
    ``sigma_ddot``, ``gamma``, ``u``, ``lower``, ``upper``, ``v1``, ``v2`` (nominal at σ),
    ``joint_error`` (rad), ``limits_active`` (bool), ``limiting_joint`` (int, -1: none),
    ``reason`` (str); shape ``(steps, n)``: ``q_ref``, ``qd_ref``, ``q``, ``qd``, ``q_meas``,
    ``beta1``, ``beta2``, ``tau`` (the controller's input, rad/s); ``tcp_error_mm``
    (``(steps, 3)``, mm, or None without kinematics).
    """

    @property
    def outcome(self) -> str:
        """``"reached_end"``, ``"time_limit"`` or ``"stalled"``."""
    @property
    def reached_end(self) -> bool: ...
    @property
    def T(self) -> float:
        """Traversal time (s): when ``sf`` was reached, else the time simulated."""
    @property
    def time_ratio(self) -> Optional[float]:
        """``T / T*`` (None unless ``sf`` was reached)."""
    @property
    def metrics(self) -> dict[str, object]:
        """``outcome``, ``T``, ``T_star``, ``time_ratio``, ``steps``, ``max_joint_error`` (rad)
        and ``max_joint_error_joint``, ``max_tcp_error_mm``, ``max_tcp_error_settling_mm``,
        ``limits_active_share`` (0..1), ``final_gamma``, ``final_sigma``, ``reason_counts``
        (dict reason → periods)."""
    def array_names(self) -> list[str]: ...
    def write_mcap(self, path: Union[str, PathLike[str]], *, command: str = "python") -> str:
        """Writes the run as MCAP in the CLI's layout (``/pvc/state``, ``/joints``,
        ``/tcp_error``, ``/profile/nominal``, ``/log``; JSON messages on jsonschema channels,
        log times in simulated time) with the same recorder as ``pvc-cli``: the same events
        and the same ``summary`` keys (docs/mcap-layout.md). The file appears
        only when complete. Returns the path. Raises LogError."""
    def __len__(self) -> int: ...
    def __getattr__(self, name: str) -> FloatArray: ...
