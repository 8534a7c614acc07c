#!/usr/bin/env python3
"""Side by side: pvc's reachability backend against toppra (seidel) and copp-py's topp2_ra,
and against pvc's own Clarabel SOCP on the same discrete problem.

The Rust example `reach_problem` builds the 6-axis fixture of `benches/lib.rs` (a C2 spline
through 8 waypoints, joint velocity and acceleration limits, rest to rest), times building the
constraint rows and the sweep separately (minimum over `--repeat` runs) and exports spline
coefficients, limits and grid (`--export`). The peers get exactly that path (rebuilt from the
coefficients), limits and grid through the helpers of `benches/compare_peers.py`, and every
profile `b_k = ṡ²` is judged by the same numbers: `T = Σ 2Δs_k/(√b_k + √b_{k+1})` and the
dense violation (rows re-evaluated at 10 points per interval, relative to the bound).
With `--socp` the example `solve_problem --backend socp` solves the same grid with Clarabel,
for the agreement of `T` (issue 6: 1e-6 relative at N = 1 000 and 10 000).

Peers are timed as a user calls them (constraint objects and problem built inside the timed
call, as in compare_peers.py); pvc's "sweep" column is `reach::solve` on prebuilt rows, its
"rows + sweep" column adds building the rows from the spline.

Usage (workspace root; venv: python3 -m venv /work/tgt/reach-venv &&
/work/tgt/reach-venv/bin/pip install numpy scipy toppra copp-py):

    cargo build --release -p pvc-benches --example reach_problem --example solve_problem
    /work/tgt/reach-venv/bin/python benches/compare_reach.py --intervals 100 1000 10000 --socp
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_peers  # noqa: E402
from compare_peers import Problem, dense_violation, run_copp_ra, run_toppra  # noqa: E402


def binary(name: str) -> str:
    target = os.environ.get("CARGO_TARGET_DIR", "target")
    return os.path.join(target, "release", "examples", name)


def run_json(cmd: list[str], check: bool = True) -> dict:
    """The example's JSON line; with `check=False` a failed run's JSON (it prints one with
    an "error" field) is returned too."""
    out = subprocess.run(cmd, check=check, capture_output=True, text=True)
    return json.loads(out.stdout.splitlines()[0]) if out.stdout.strip() else {"error": out.stderr.strip()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--intervals", type=int, nargs="+", default=[100, 1000, 10000])
    ap.add_argument("--repeat", type=int, default=20, help="runs per tool at N <= 1000; the minimum is kept")
    ap.add_argument("--socp", action="store_true", help="also solve with pvc's SOCP for the T agreement")
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args()

    rows = []
    print("| tool | N | wall (ms) | CPU (ms) | × pvc sweep (CPU) | T (s) | T / T_pvc − 1 | dense violation | note |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n in args.intervals:
        repeat = args.repeat if n <= 1000 else max(3, args.repeat // 4)
        with tempfile.TemporaryDirectory() as tmp:
            export = os.path.join(tmp, "problem.json")
            ours = run_json([binary("reach_problem"), "--intervals", str(n), "--repeat", str(repeat), "--export", export])
            with open(export, encoding="utf-8") as fh:
                prob = Problem.from_json(json.load(fh))
        t_ref, T_ref = ours["sweep_time_s"], ours["traversal_time_s"]
        cpu_ref = ours.get("sweep_cpu_s") or math.nan
        cpu_rows = ours.get("rows_cpu_s") or math.nan
        dense = dense_violation(prob, np.asarray(prob.ours["b"]))  # the export carries our b
        gap = ours["optimality_gap_bound_s"]
        note = f"gap bound {gap:.1e} s, {ours['nodes_below_envelope']} nodes below envelope" if gap else "certified optimal"
        entries = [
            ("pvc reach (sweep)", t_ref, cpu_ref, T_ref, dense, note),
            ("pvc reach (rows + sweep)", ours["rows_time_s"] + t_ref, cpu_rows + cpu_ref, T_ref, dense,
             f"rows {cpu_rows * 1e3:.2f} ms CPU"),
        ]
        if args.socp:
            s = run_json([binary("solve_problem"), "--intervals", str(n), "--backend", "socp", "--repeat", "1"], check=False)
            if "error" in s:
                entries.append(("pvc SOCP (Clarabel)", s.get("solve_time_s", math.nan), s.get("cpu_time_s") or math.nan,
                                math.nan, math.nan, f"error: {s['error']}"))
            else:
                entries.append(("pvc SOCP (Clarabel)", s["solve_time_s"], s.get("cpu_time_s") or math.nan, s["traversal_time_s"],
                                s["dense_violation"], f"{s['status']}, {s['clarabel_iterations']} it"))
        for runner in (run_toppra, run_copp_ra):
            compare_peers.LAST_CPU[0] = math.nan
            r = runner(prob, repeat)  # best_of leaves its minimum CPU time in LAST_CPU
            entries.append((r.tool, r.time_s, compare_peers.LAST_CPU[0], r.T, r.dense, r.status))
        for tool, t, cpu, T, dv, note in entries:
            ratio = cpu / cpu_ref if cpu_ref > 0 else math.nan
            print(f"| {tool} | {n} | {t * 1e3:.3f} | {cpu * 1e3:.3f} | {ratio:.1f} | {T:.9f} | {T / T_ref - 1:+.2e} "
                  f"| {dv:.2e} | {note} |", flush=True)
            rows.append({"tool": tool, "intervals": n, "wall_s": t, "cpu_s": cpu, "T": T, "dense": dv, "note": note})
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
