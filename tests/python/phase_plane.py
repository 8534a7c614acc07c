"""An independent minimum-time reference for a straight-line path, with no optimiser.

For dynamics `tau_i = m_i f'_i s_dd + d_i f'_i s_d` along `q = f(s)` with constant `f'`
(thesis eq. 2.20) and `|tau_i| <= tau_max_i`, the time-optimal motion from rest to rest is
bang-bang in the phase plane (s, s_d): accelerate as hard as every joint allows from
(0, 0), decelerate as hard as allowed into (s_f, 0), switch where the two curves meet.
The curves are integrated in time with scipy's `solve_ivp` (events end them), the
switching point is found with `brentq`, and T is the time along the forward curve to the
switch plus the time along the backward curve from it.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

RTOL, ATOL = 1e-12, 1e-14


def _extreme_acceleration(sd, mf, df, tau_max, sign):
    """The largest (sign=+1) or smallest (sign=-1) s_dd that every joint admits at speed sd."""
    # tau_i = mf_i * sdd + df_i * sd, |tau_i| <= tau_max_i, mf_i > 0
    upper = (tau_max - df * sd) / mf
    lower = (-tau_max - df * sd) / mf
    return float(np.min(upper)) if sign > 0 else float(np.max(lower))


def _curve(mf, df, tau_max, s_start, s_stop, sign):
    """Integrates one extremal curve from rest at s_start until s reaches s_stop.

    Forward (sign=+1): t runs forward, maximal acceleration. Backward (sign=-1): integrate the
    maximal deceleration backwards in time from rest at s_start = s_f, i.e. in reversed time
    r = -t: ds/dr = -sd, dsd/dr = -sdd_min.
    """

    def rhs(_, x):
        s, sd = x
        sdd = _extreme_acceleration(sd, mf, df, tau_max, sign)
        return [sign * sd, sign * sdd]

    def reached(_, x):
        return x[0] - s_stop

    reached.terminal = True
    sol = solve_ivp(rhs, (0.0, 1e3), [s_start, 0.0], events=reached, dense_output=True,
                    rtol=RTOL, atol=ATOL, method="DOP853")
    assert sol.status == 1, "the curve never reached the other end of the path"
    return sol


def _time_at(sol, s_target):
    """The time along a monotone-in-s curve at which s = s_target."""
    t_end = sol.t_events[0][0]
    return brentq(lambda t: sol.sol(t)[0] - s_target, 0.0, t_end, xtol=1e-14, rtol=1e-15)


def bang_bang_time(mass, damping, direction, tau_max, s_f=1.0):
    """Minimum traversal time and switching point `(T, s_switch)` along `q = direction * s`.

    mass, damping: diagonals of M and D; direction: f' (all > 0); tau_max: symmetric bounds.
    """
    mf = np.asarray(mass, float) * np.asarray(direction, float)
    df = np.asarray(damping, float) * np.asarray(direction, float)
    tau_max = np.broadcast_to(np.asarray(tau_max, float), mf.shape)
    fwd = _curve(mf, df, tau_max, 0.0, s_f, +1)
    bwd = _curve(mf, df, tau_max, s_f, 0.0, -1)

    def speed_gap(s):
        return fwd.sol(_time_at(fwd, s))[1] - bwd.sol(_time_at(bwd, s))[1]

    s_switch = brentq(speed_gap, 1e-9 * s_f, s_f * (1 - 1e-9), xtol=1e-14)
    return _time_at(fwd, s_switch) + _time_at(bwd, s_switch), s_switch
