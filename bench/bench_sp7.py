"""SP7 benchmark: compile time of the full model, simulation wall time of the default
trajectory and (with --study) of the whole 41-trajectory study, with real-time factors.

    python bench/bench_sp7.py              # compile + default trajectory + baseline ratio
    python bench/bench_sp7.py --study      # also the 41-trajectory study on every core

Printed: compile time (first in the process, and again), simulation wall time of the default
trajectory (38 s simulated) and its real-time factor (simulated seconds per wall second), and
the ratio against a baseline run in the same process: the first BASELINE_SPAN seconds with
the trajectory table at MSL's default timeEvents=Always (a time event at every one of its 120
rows per second) against the model's AtDiscontinuities. Goals (issue 5): compile <= 3 s,
real-time factor >= 100 on one core.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "models"))

from acausal.cli import load_module  # noqa: E402
from acausal.compiler.pipeline import compile_model  # noqa: E402
from acausal.simulate import simulate  # noqa: E402

BASELINE_SPAN = 4.0      # s of simulated time for the timeEvents baseline


def main(argv=None):
    p = argparse.ArgumentParser(description="SP7 benchmark")
    p.add_argument("--study", action="store_true", help="also run the 41-trajectory study")
    p.add_argument("--jobs", type=int, default=None, help="processes for the study")
    args = p.parse_args(argv)

    module = load_module(os.path.join(ROOT, "models", "sp7.py"))
    t = time.perf_counter()
    compiled = compile_model(module.SP7)
    first = time.perf_counter() - t
    t = time.perf_counter()
    compile_model(module.SP7)
    again = time.perf_counter() - t
    print(f"compile: {first:.2f} s (first in process), {again:.2f} s (again); goal <= 3 s")
    stages = ", ".join(f"{k} {1e3 * v:.0f} ms" for k, v in compiled.timings.items())
    print(f"  stages: {stages}")

    t = time.perf_counter()
    res = simulate(compiled, variable_filter=module.OUTPUT_FILTER)
    wall = time.perf_counter() - t
    span = res.time[-1] - res.time[0]
    print(f"default trajectory: {span:.1f} s simulated in {wall:.2f} s wall, real-time factor "
          f"{span / wall:.2f} (goal >= 100), status {res.status}")
    t = time.perf_counter()
    simulate(compiled, variable_filter=module.OUTPUT_FILTER)
    again = time.perf_counter() - t
    print(f"  again (its integrator reused, as in a parameter study): {again:.2f} s, real-time "
          f"factor {span / again:.2f}")

    walls = {}
    for mode in ("AtDiscontinuities", "Always"):
        c = compiled if mode == "AtDiscontinuities" else \
            compile_model(module.SP7(timeEvents=mode))
        simulate(c, stop_time=0.1, variable_filter=module.OUTPUT_FILTER)      # warm-up
        t = time.perf_counter()
        simulate(c, stop_time=BASELINE_SPAN, variable_filter=module.OUTPUT_FILTER)
        walls[mode] = time.perf_counter() - t
    print(f"first {BASELINE_SPAN:g} s: timeEvents=AtDiscontinuities {walls['AtDiscontinuities']:.2f}"
          f" s, baseline Always {walls['Always']:.2f} s: ratio "
          f"{walls['AtDiscontinuities'] / walls['Always']:.3f}")

    if args.study:
        from sp7 import study
        with tempfile.TemporaryDirectory() as out:
            t = time.perf_counter()
            summary = study.run_study(out, jobs=args.jobs)
            wall = time.perf_counter() - t
        simulated = sum(o.grid[-1] - o.grid[0] for o in summary["outcomes"])
        jobs = args.jobs or study.available_cores()
        print(f"study: {len(summary['outcomes'])} trajectories, {simulated:.0f} s simulated in "
              f"{wall:.1f} s wall on {jobs} processes: real-time factor {simulated / wall:.2f} "
              f"overall, {simulated / wall / jobs:.2f} per process")
        slowest = max(summary["outcomes"], key=lambda o: o.wall_time)
        print(f"  slowest run: {slowest.name} {slowest.wall_time:.1f} s; report RMSE "
              f"{summary['statistics'].rmse:.4f} deg, max {summary['statistics'].max:.4f} deg")


if __name__ == "__main__":
    main()
