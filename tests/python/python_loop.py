"""The closed loop of pvc.simulate written out in Python around pvc.Pvc.step.

The thesis's controller in beta-form (eq. 4.6-4.10) and plant (K/((T s + 1) s) per joint,
exact zero-order hold) in numpy, one control period per Python iteration, in the order of
pvc-core's closed loop: measure, reference at sigma, beta, PVC step, input, plant, integrator.
Used by the tests (as an independent composition of simulate's parts) and by the benchmark
(the PVC step called from Python in a loop, against the vectorised simulate).
"""
from __future__ import annotations

import numpy as np

import pvc


def run_python_loop(result, path, models, *, h=0.004, t_max=None, gain_factors=None,
                    kp=20.0, ki=1.0, kv=None, **settings):
    """Returns (sigma per period, q per period) of the closed loop until the PVC finishes."""
    n = path.dof
    K, T = np.asarray(models.K), np.asarray(models.T)
    u_min, u_max = np.asarray(models.u_min), np.asarray(models.u_max)
    kv = np.array([0.5 if j < 3 else 0.3 for j in range(n)]) if kv is None else kv
    k_plant = K * (np.ones(n) if gain_factors is None else np.asarray(gain_factors))
    decay = np.exp(-h / T)
    t_max = 10.0 * result.T + 1.0 if t_max is None else t_max
    controller = pvc.Pvc(result, h=h, **settings)
    q, qd = path.evaluate(path.s_range[0])[0], np.zeros(n)
    z = np.zeros(n)
    sigmas, qs = [], []
    steps = 0
    while not controller.finished and steps * h < t_max:
        sigma, sd = controller.sigma, controller.sigma_dot
        f, df, ddf = path.evaluate(sigma)
        beta1 = T * df / K
        beta2 = (T * ddf * sd * sd + df * sd) / K + kp * (f - q) + ki * z + kv * (df * sd - qd)
        out = controller.step(beta1, beta2, u_min, u_max)
        tau = beta1 * out.sigma_ddot + beta2
        ku = k_plant * np.clip(tau, u_min, u_max)
        dw = qd - ku
        sigmas.append(sigma)
        qs.append(q)
        q, qd = q + ku * h + dw * T * (1.0 - decay), ku + dw * decay
        z = z + h * (f - qs[-1])
        steps += 1
    return np.array(sigmas), np.array(qs)
