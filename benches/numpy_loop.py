#!/usr/bin/env python3
"""The closed loop PVC -> thesis controller -> thesis plant, written plainly in NumPy.

What a Python user would otherwise write to simulate the PVC: a Python loop over the control
periods, NumPy arrays over the six joints inside it. The problem, the algorithm and the
settings are those of `benches/benches/closed_loop.rs` (its module docs): a 40-segment cubic
Hermite path, a 201-point rest-to-rest profile of 11 s, alpha = 500, k = 50, exact
integration of a constant path acceleration over the period, squared-speed interpolation of
the profile, the `Decelerate` policy for inverted bounds, the thesis's PID + feed-forward
controller (section 4.5 gains), the joint models K/((T s + 1) s) of table 4.2 discretised
exactly (zero-order hold) with input saturation, and the IRB140 forward kinematics (DH) for
the TCP error each period.

Usage: python benches/numpy_loop.py [repeats] [--no-tcp]   (numpy only; units SI and radians)
--no-tcp skips the forward kinematics (to compare with the Rust benchmark without TCP error).
Prints the traversal time and periods of the run (to compare with the Rust fixture run that
`cargo bench -p pvc-benches --bench closed_loop` prints), and the wall time and the CPU time
of the thread per run (the latter is what to compare on a loaded machine).
"""

import sys
import time

import numpy as np

H = 0.004  # s
DURATION = 11.0  # s, of the profile
AMPLITUDE = np.array([0.495, 0.385, 0.385, 0.44, 0.385, 0.44])  # rad
OMEGA = np.pi * (1.0 + 0.3 * np.arange(6))
PHASE = 0.2 * np.arange(6)
K = np.array([1.031, 1.077, 1.061, 1.051, 1.062, 1.062])
T = np.array([0.01907, 0.02043, 0.01913, 0.01716, 0.01791, 0.01745])  # s
KP, KI = 20.0, 1.0
KV = np.array([0.5, 0.5, 0.5, 0.3, 0.3, 0.3])
TAU_MAX = 0.05 * np.array([3.49, 3.49, 4.53, 6.28, 6.28, 7.85])  # rad/s
TAU_MIN = -TAU_MAX
ALPHA, KGAMMA, SFEPS, TOL = 500.0, 50.0, 1e-6, 1e-9
DH = [  # theta offset, d, a, alpha (kinematics.rs)
    (0.0, 0.352, 0.070, -np.pi / 2),
    (-np.pi / 2, 0.0, 0.360, 0.0),
    (0.0, 0.0, 0.0, -np.pi / 2),
    (0.0, 0.380, 0.0, np.pi / 2),
    (0.0, 0.0, 0.0, -np.pi / 2),
    (0.0, 0.065, 0.0, 0.0),
]


def fixture():
    breaks = np.linspace(0.0, 1.0, 41)
    f = lambda s: AMPLITUDE * np.sin(OMEGA * s + PHASE)
    df = lambda s: AMPLITUDE * OMEGA * np.cos(OMEGA * s + PHASE)
    coeffs = np.empty((40, 6, 4))
    for i in range(40):
        d = breaks[i + 1] - breaks[i]
        f0, f1, d0, d1 = f(breaks[i]), f(breaks[i + 1]), df(breaks[i]), df(breaks[i + 1])
        coeffs[i] = np.stack([f0, d0, (3 * (f1 - f0) / d - 2 * d0 - d1) / d, (2 * (f0 - f1) / d + d0 + d1) / d**2], axis=1)
    s = np.linspace(0.0, 1.0, 201)
    v1 = np.pi / DURATION * np.sqrt(np.maximum(s * (1 - s), 0.0))
    return breaks, coeffs, s, v1


def fk(q):
    t = np.eye(4)
    for (off, d, a, al), qi in zip(DH, q):
        ct, st, ca, sa = np.cos(qi + off), np.sin(qi + off), np.cos(al), np.sin(al)
        t = t @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
    return t[:3, 3]


def run(breaks, coeffs, sgrid, v1tab, tcp=True, t_max=60.0):
    sigma, sd, gamma = 0.0, 0.0, 1.0
    c = coeffs[0]
    q, w, z = c[:, 0].copy(), np.zeros(6), np.zeros(6)
    decay, one_minus = np.exp(-H / T), -np.expm1(-H / T)
    steps, max_tcp, finished = 0, 0.0, False
    while steps * H < t_max and not finished:
        # path at sigma
        i = min(max(np.searchsorted(breaks, sigma, side="right") - 1, 0), 39)
        tt, c = sigma - breaks[i], coeffs[i]
        f = c[:, 0] + tt * (c[:, 1] + tt * (c[:, 2] + tt * c[:, 3]))
        df = c[:, 1] + tt * (2 * c[:, 2] + tt * 3 * c[:, 3])
        ddf = 2 * c[:, 2] + 6 * c[:, 3] * tt
        # controller in beta form
        b1 = T * df / K
        b2 = (T * ddf * sd**2 + df * sd) / K + KP * (f - q) + KI * z + KV * (df * sd - w)
        # bounds (eq. 3.4-3.5)
        with np.errstate(divide="ignore", invalid="ignore"):
            lo = np.where(b1 > TOL, (TAU_MIN - b2) / b1, np.where(b1 < -TOL, (TAU_MAX - b2) / b1, -np.inf))
            hi = np.where(b1 > TOL, (TAU_MAX - b2) / b1, np.where(b1 < -TOL, (TAU_MIN - b2) / b1, np.inf))
        lower, upper = lo.max(), hi.min()
        # profile, squared-speed interpolation
        k = min(max(np.searchsorted(sgrid, sigma, side="right") - 1, 0), len(sgrid) - 2)
        ds = sgrid[k + 1] - sgrid[k]
        bb0, bb1 = v1tab[k] ** 2, v1tab[k + 1] ** 2
        b = bb0 + (sigma - sgrid[k]) / ds * (bb1 - bb0)
        v1 = np.sqrt(b) if b > 0 else 0.0
        v2 = (bb1 - bb0) / (2 * ds)
        u = gamma**2 * v2 + ALPHA / 2 * (gamma**2 * v1**2 - sd**2)
        if lower <= upper:
            sdd, active = min(max(u, lower), upper), (u < lower or u > upper)
        else:
            sdd, active = min(u, upper), True
        if KGAMMA > 0 and active and v1 != 0 and gamma * v1 >= sd and sd > 0:
            target = sd / v1
            gamma = min(max(target + (gamma - target) * np.exp(-KGAMMA * sd * H), 0.0), 1.0)
        # exact integration, never backwards, stopper
        sd_new = sd + H * sdd
        if sd_new >= 0:
            sigma_new = sigma + H * sd + 0.5 * H * H * sdd
        else:
            sigma_new, sd_new, sdd = sigma + sd * sd / (-2 * sdd), 0.0, -sd / H
        sigma_new = min(max(sigma_new, sigma), 1.0)
        if sigma_new >= 1.0 - SFEPS:
            sigma_new, sd_new, finished = 1.0, 0.0, True
        # input, plant (exact ZOH), integrator, TCP error
        tau = b1 * sdd + b2
        ku = K * np.clip(tau, TAU_MIN, TAU_MAX)
        dw = w - ku
        if tcp:
            max_tcp = max(max_tcp, 1e3 * np.linalg.norm(fk(q) - fk(f)))
        z += H * (f - q)
        q, w = q + ku * H + dw * T * one_minus, ku + dw * decay
        sigma, sd = sigma_new, sd_new
        steps += 1
    return steps * H, steps, max_tcp


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    repeats = int(args[0]) if args else 5
    tcp = "--no-tcp" not in sys.argv
    data = fixture()
    times, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        t_end, steps, max_tcp = run(*data, tcp=tcp)
        times.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    print(f"NumPy loop (TCP error {'on' if tcp else 'off'}): T = {t_end:.3f} s, {steps} periods, max TCP error {max_tcp:.3f} mm")
    print(f"wall time per run: median {np.median(times) * 1e3:.1f} ms, min {min(times) * 1e3:.1f} ms over {repeats} runs")
    print(f"CPU time of the thread per run: median {np.median(cpu) * 1e3:.1f} ms, min {min(cpu) * 1e3:.1f} ms")
    print(f"per period (CPU, median): {np.median(cpu) / steps * 1e6:.1f} us")


if __name__ == "__main__":
    main()
