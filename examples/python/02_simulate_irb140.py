"""Example 2: the PVC in closed loop on the IRB140 example, nominal against obtained speed.

Mirrors `pvc-cli simulate examples/irb140.toml --mcap out/irb140.mcap --plot out/` and
`--model-error 1=0.8` (the Rust example: `cargo run --release -p pvc-opt --example
simulate_irb140`): the smoothed profile of example 1 tracked by the PVC (alpha = 500,
k = 50, h = 4 ms) with the thesis's controller and plant, once without model error and
once with joint 1's gain x 0.8 (the thesis's Simulation 4).

    python examples/python/02_simulate_irb140.py [out/python]

Writes `irb140_simulation.png` (thesis Figs. 4.13-4.16) and `irb140_sim4.mcap` (open it in
Foxglove, or read it with the `mcap` package).
"""
import pathlib
import sys

import numpy as np

import pvc

HERE = pathlib.Path(__file__).resolve().parent


def main(out_dir: pathlib.Path) -> None:
    samples = np.loadtxt(HERE.parent / "irb140_path.csv", delimiter=",", skiprows=1)
    path, _ = pvc.Spline.fit_recording(samples, tolerance=1e-3)
    result = pvc.solve(path, pvc.JointModels.irb140(), intervals=200, smoothing=pvc.Smoothing(epsilon=0.01))
    print(f"nominal profile: T = {result.T:.3f} s (time-optimal T* = {result.time_optimal:.3f} s)")

    runs = {
        "no model error": pvc.simulate(result, alpha=500.0, k=50.0),
        "joint 1 gain x 0.8": pvc.simulate(result, alpha=500.0, k=50.0, gain_factors=[0.8, 1, 1, 1, 1, 1]),
    }
    for name, run in runs.items():
        m = run.metrics
        print(f"{name:>20}: {run.outcome}, T = {run.T:.3f} s, T/T* = {run.time_ratio:.3f}, "
              f"max TCP error {m['max_tcp_error_mm']:.2f} mm, limits active {100 * m['limits_active_share']:.0f} %, "
              f"final gamma {m['final_gamma']:.3f}")
    file = out_dir / "irb140_sim4.mcap"
    file.parent.mkdir(parents=True, exist_ok=True)
    print(f"wrote {runs['joint 1 gain x 0.8'].write_mcap(file, command=' '.join(sys.argv))}")
    plot(out_dir / "irb140_simulation.png", result, runs)


def plot(file: pathlib.Path, result: pvc.Result, runs: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(4, 1, figsize=(9, 11), sharex=True, constrained_layout=True)
    ax[0].plot(result.s, result.v1, "k", lw=2, label="nominal v1(s)")
    for name, run in runs.items():
        ax[0].plot(run.sigma, run.sigma_dot, label=f"obtained ds/dt, {name}")
        ax[1].plot(run.sigma, run.sigma_ddot, lw=0.8, label=name)
        ax[2].plot(run.sigma, np.linalg.norm(run.tcp_error_mm, axis=1), label=name)
        ax[3].plot(run.sigma, run.gamma, label=name)
    ax[1].plot(result.s, result.v2, "k", lw=1.5, label="nominal v2(s)")
    ax[0].set_ylabel("path speed  [1/s]")
    ax[1].set_ylabel("path acceleration  [1/s²]")
    ax[2].set_ylabel("TCP error  [mm]")
    ax[3].set_ylabel("profile scaling γ  [-]")
    ax[3].set_xlabel("path parameter σ  [-]")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize="small")
    fig.suptitle("IRB140 example: PVC (α = 500, k = 50, h = 4 ms), nominal against obtained")
    fig.savefig(file, dpi=110)
    print(f"wrote {file}")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path("out/python"))
