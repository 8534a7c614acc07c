"""The scipy phase-plane reference itself is right: without damping it gives the closed form."""
import math

import pytest

from phase_plane import bang_bang_time


def test_undamped_reference_matches_closed_form():
    # tau_1 = 4 s_dd binds: s_dd = +-1/4, symmetric switch at s = 1/2, each half takes
    # sqrt(2 * 0.5 / 0.25) = 2 s
    T, s_switch = bang_bang_time([1.0, 1.5], [0.0, 0.0], [4.0, 1.0], 1.0)
    assert T == pytest.approx(4.0, rel=1e-9)
    assert s_switch == pytest.approx(0.5, rel=1e-9)


def test_damped_reference_matches_the_analytic_curves():
    # with damping only joint 1 binds (thesis Fig. 2.3): 4 s_dd + 2 s_d = +-1.
    # Forward from rest: s_d = (1 - e^{-t/2})/2, s = t/2 - (1 - e^{-t/2}).
    # Backward into rest (reversed time r): s_d = (e^{r/2} - 1)/2, s_f - s = (e^{r/2} - 1) - r/2.
    T, s_switch = bang_bang_time([1.0, 1.5], [0.5, 0.3], [4.0, 1.0], 1.0)
    # at the switch both speeds agree: solve for (t, r) independently by fixed-point on the
    # closed forms
    from scipy.optimize import fsolve

    def eqs(x):
        t, r = x
        return [(1 - math.exp(-t / 2)) / 2 - (math.exp(r / 2) - 1) / 2,
                t / 2 - (1 - math.exp(-t / 2)) + (math.exp(r / 2) - 1) - r / 2 - 1.0]

    t, r = fsolve(eqs, [2.0, 2.0], xtol=1e-14)
    assert T == pytest.approx(t + r, rel=1e-9)
    assert s_switch == pytest.approx(t / 2 - (1 - math.exp(-t / 2)), rel=1e-9)
