#!/usr/bin/env python3
"""Generate examples/irb140_path.csv: a synthetic lead-through recording for an ABB IRB140.

What it models
--------------
An operator hand-guides the six joints of an IRB140 (lead-through, thesis §4.2) through a
handful of poses for about 40 s, while the controller logs the joint angles at 250 Hz
(sample time 4 ms, the IRB140's control period). The recording has what a real log has:

* smooth human motion: each move from one pose to the next is a minimum-jerk submovement
  (Flash & Hogan 1985, the standard model of human point-to-point motion), bowed sideways
  in joint space (a hand does not move along straight lines in joint space);
* blends and stops: consecutive submovements that overlap in time pass through a pose
  without stopping; where they do not, the robot stands still (a pause of 0.5-1.5 s, the
  operator adjusting the grip), and at those stops the path may turn a corner;
* rest at both ends (the log starts and ends with the robot standing);
* sensor noise: white Gaussian, standard deviation 1e-4 rad per joint.

Sizes are chosen like the thesis's path: joint excursions of 0.3-0.6 rad between poses,
all inside the IRB140's ranges (axis 1 +-180 deg, 2 -90..110 deg, 3 -230..50 deg, 4 +-200 deg,
5 +-115 deg, 6 +-400 deg), so that traversing it at 5 % of ABB's maximum joint speeds
(3.49, 3.49, 4.53, 6.28, 6.28, 7.85 rad/s) takes on the order of 10 s (the thesis's optimum
was 10.87 s). The script prints the velocity-limited lower bound of that time,
T_v = integral of max_j |f_j'(s)| / v_max_j ds, computed on the clean path.

Output: CSV, header q1,...,q6, one row per sample, radians, 6 decimals (the 1e-6 rad
rounding is far below the noise). Seeded: the same file on every run.

Usage: python3 scripts/make_irb140_path.py [output.csv]   (needs numpy only)
"""

import sys

import numpy as np

SEED = 140
DT = 0.004  # s, 250 Hz
NOISE_STD = 1e-4  # rad
VMAX_5PCT = 0.05 * np.array([3.49, 3.49, 4.53, 6.28, 6.28, 7.85])  # rad/s
LIMITS_DEG = np.array([[-180, 180], [-90, 110], [-230, 50], [-200, 200], [-115, 115], [-400, 400]])

# Poses (rad) the operator guides the robot through, in order.
POSES = np.array([
    [0.00, 0.20, 0.10, 0.00, 0.50, 0.00],
    [0.40, 0.38, -0.12, 0.30, 0.78, -0.35],
    [0.72, 0.10, 0.18, -0.08, 0.45, 0.15],
    [0.45, -0.18, 0.42, -0.40, 0.18, 0.50],
    [0.05, 0.02, 0.30, -0.05, 0.40, 0.30],
    [-0.25, 0.25, 0.05, 0.25, 0.65, -0.10],
])

# One submovement per pair of consecutive poses: (start time s, duration s, bow rad).
# Overlapping submovements blend through the pose; a gap between them is a pause.
SUBMOVEMENTS = [
    (0.8, 6.5, 0.06),   # rest 0.8 s, then move
    (6.2, 6.0, 0.05),   # starts before the first ends: blends through pose 1
    (13.5, 6.5, 0.07),  # pause 1.3 s at pose 2, then a corner
    (20.5, 7.0, 0.05),  # pause 0.5 s at pose 3
    (28.5, 6.5, 0.06),  # pause 1.5 s at pose 4
]
T_END = 36.0  # s; rest at pose 5 after the last submovement ends at 35.0 s


def min_jerk(tau):
    """Minimum-jerk position profile 10 tau^3 - 15 tau^4 + 6 tau^5, clamped to [0, 1]."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)


def bow_direction(delta, rng):
    """A unit vector orthogonal to delta: the side the hand bows to."""
    v = rng.standard_normal(delta.shape)
    v -= v.dot(delta) / delta.dot(delta) * delta
    return v / np.linalg.norm(v)


def clean_motion(t, rng):
    """Joint angles (len(t) x 6, rad) of the superposed submovements."""
    q = np.tile(POSES[0], (len(t), 1))
    for i, (start, duration, bow) in enumerate(SUBMOVEMENTS):
        delta = POSES[i + 1] - POSES[i]
        m = min_jerk((t - start) / duration)[:, None]
        side = bow * bow_direction(delta, rng)
        # sin^2(pi m) leaves the straight line and returns to it tangentially
        q += m * delta + np.sin(np.pi * m) ** 2 * side
    return q


def velocity_limited_time(q):
    """Lower bound of the traversal time at VMAX_5PCT: sum over steps of max_j |dq_j|/v_j."""
    return float(np.sum(np.max(np.abs(np.diff(q, axis=0)) / VMAX_5PCT, axis=1)))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "examples/irb140_path.csv"
    rng = np.random.default_rng(SEED)
    t = np.arange(0.0, T_END + DT / 2, DT)
    clean = clean_motion(t, rng)
    lo, hi = np.deg2rad(LIMITS_DEG).T
    assert np.all(clean > lo) and np.all(clean < hi), "pose outside the IRB140's joint ranges"
    noisy = clean + NOISE_STD * rng.standard_normal(clean.shape)
    np.savetxt(out, noisy, fmt="%.6f", delimiter=",", header="q1,q2,q3,q4,q5,q6", comments="")
    speed = np.abs(np.diff(clean, axis=0)) / DT
    print(f"{out}: {len(t)} samples, {t[-1]:.1f} s at {1 / DT:.0f} Hz, noise std {NOISE_STD} rad")
    print("joint excursion (max - min), rad:", np.round(clean.max(0) - clean.min(0), 3))
    print("peak hand-guided joint speed, rad/s:", np.round(speed.max(0), 3))
    print(f"velocity-limited time at 5 % of ABB max speeds: {velocity_limited_time(clean):.2f} s")


if __name__ == "__main__":
    main()
