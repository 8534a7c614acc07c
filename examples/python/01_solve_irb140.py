"""Example 1: the time-optimal speed profile of the IRB140 example, from Python.

Mirrors `pvc-cli solve examples/irb140.toml --plot out/` (and the Rust example
`cargo run --release -p pvc-opt --example solve_problem`): the lead-through recording
`examples/irb140_path.csv` (rad, 250 Hz) fitted by a C2 spline to within 1 mrad, the thesis's
identified joint models (eq. 4.5, appendix D.1) with inputs limited to 5 % of ABB's maximum
joint speeds, 200 grid intervals (refined where the limits would break between nodes), then
the smoothing stage with T <= 1.01 T*.

    python examples/python/01_solve_irb140.py [out/python]

Writes `irb140_profiles.png`: v1(s), v2(s) and the normalised inputs (thesis Figs. 4.7-4.9).
"""
import pathlib
import sys

import numpy as np

import pvc

HERE = pathlib.Path(__file__).resolve().parent


def main(out_dir: pathlib.Path) -> None:
    samples = np.loadtxt(HERE.parent / "irb140_path.csv", delimiter=",", skiprows=1)
    path, fit = pvc.Spline.fit_recording(samples, tolerance=1e-3)
    print(f"path: {fit.samples} samples -> {fit.knots} knots, max deviation {fit.max_deviation:.2e} rad")

    models = pvc.JointModels.irb140()  # u_max = 5 % of 3.49, 3.49, 4.53, 6.28, 6.28, 7.85 rad/s
    optimal = pvc.solve(path, models, intervals=200)
    smooth = pvc.solve(path, models, intervals=200, smoothing=pvc.Smoothing(epsilon=0.01))
    for name, r in (("time-optimal", optimal), ("smoothed", smooth)):
        print(f"{name:>12}: T = {r.T:.3f} s on {r.intervals} intervals (refined from 200), {r.status}, "
              f"{r.backend} ({r.scp_iterations} convex solves, "
              f"{r.iterations} IPM iterations), {1e3 * r.solve_time:.0f} ms, dense violation {r.dense_violation:.1e}")
    plot(out_dir / "irb140_profiles.png", optimal, smooth)


def plot(file: pathlib.Path, optimal: pvc.Result, smooth: pvc.Result) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True, constrained_layout=True)
    for r, label, style in ((optimal, "time-optimal", "-"), (smooth, "smoothed (+1 %)", "--")):
        ax[0].plot(r.s, r.v1, style, label=f"{label}, T = {r.T:.2f} s")
        ax[1].plot(r.s, r.v2, style, label=label)
    ax[0].set_ylabel("v1 = ds/dt  [1/s]")
    ax[1].set_ylabel("v2 = d²s/dt²  [1/s²]")
    for j in range(smooth.tau_normalized.shape[1]):
        ax[2].plot(smooth.s, smooth.tau_normalized[:, j], label=f"u{smooth.tau_joints[j] + 1}")
    ax[2].axhline(1.0, color="k", lw=0.8, ls=":")
    ax[2].axhline(-1.0, color="k", lw=0.8, ls=":")
    ax[2].set_ylabel("u / u_max  (smoothed)  [-]")
    ax[2].set_xlabel("path parameter s  [-]")
    ax[0].legend()
    ax[2].legend(fontsize="small", loc="center left", bbox_to_anchor=(1.0, 0.5))
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("IRB140 example: nominal profiles and normalised inputs")
    file.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(file, dpi=110)
    print(f"wrote {file}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path("out/python"))
