"""FMU benchmark: export time and fmpy simulation time of each FMU kind against the
in-process simulation of the same model.

For each MSL model in models/msl (First, PID_Controller, DCPM_CurrentControlled,
DoublePendulum, Fourbar1 when present): the in-process compile and simulation times
(acausal.simulate, best of 3), then for each kind (FMI 2.0 / 3.0, Model Exchange /
Co-Simulation) the export time (FMU generation: analysis + CasADi C generation; C compile:
gcc -O1, the kinds exported one after the other, so the first compiles everything that is not
cached and the others reuse the model's generated code; a cold export with an empty object
cache is timed first) and fmpy.simulate_fmu's time (extract, load, instantiate, simulate with the model's output
interval, best of 3), printed with the ratio FMU / in-process simulation.
Model Exchange runs use fmpy's CVode; Co-Simulation runs the FMU's own integrator.

Run: python bench/bench_fmu.py [MODEL ...]
"""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from fmpy import simulate_fmu

from common import load_msl

from acausal.compiler.pipeline import compile_model
from acausal.fmu import export_fmu
from acausal.simulate import simulate

MODELS = ["First", "PID_Controller", "DCPM_CurrentControlled", "DoublePendulum", "Fourbar1"]
KINDS = [(2, "me"), (2, "cs"), (3, "me"), (3, "cs")]
REPEAT = 3




def best(f, n=REPEAT):
    times, out = [], None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main(names):
    work = Path(tempfile.mkdtemp(prefix="bench-fmu-"))
    cold_cache = work / "cache"
    rows = []
    try:
        for name in names:
            model = load_msl(name)
            t0 = time.perf_counter()
            compiled = compile_model(model)
            t_compile = time.perf_counter() - t0
            exp = compiled.experiment
            try:
                t_sim, res = best(lambda: simulate(compiled))
                ok = res.status in ("ok", "terminated")
            except Exception as e:     # noqa: BLE001 - report and go on
                print(f"{name}: in-process simulation failed ({type(e).__name__}), skipped")
                continue
            if not ok:
                print(f"{name}: in-process simulation {res.status}, skipped")
                continue
            print(f"\n{name}: compile {t_compile * 1e3:.0f} ms, in-process simulation "
                  f"{t_sim * 1e3:.1f} ms (stop {exp.stop_time:g} s, interval "
                  f"{exp.interval or (exp.stop_time - exp.start_time) / 500:g} s)")
            # a cold export: nothing cached (runtime and model C compiled)
            shutil.rmtree(cold_cache, ignore_errors=True)
            os.environ["XDG_CACHE_HOME"] = str(cold_cache)
            cold = export_fmu(compiled, work / "cold.fmu", 2, "me", info=True)
            print(f"  cold export (empty object cache): generate "
                  f"{cold.timings['generate'] * 1e3:.0f} ms + C compile "
                  f"{cold.timings['cc']:.2f} s")
            print(f"  {'kind':10s} {'generate':>9s} {'cc':>8s} {'fmpy sim':>10s} "
                  f"{'ratio':>7s}")
            shutil.rmtree(cold_cache, ignore_errors=True)
            for version, kind in KINDS:
                path = work / f"{name}_{version}{kind}.fmu"
                # runtime objects cached from the first kind on, as in a session
                info = export_fmu(compiled, path, version, kind, info=True)
                interval = exp.interval or (exp.stop_time - exp.start_time) / 500
                t_fmu, _ = best(lambda: simulate_fmu(str(path), output_interval=interval,
                                                     output=[]))
                label = f"FMI{version} {kind.upper()}"
                print(f"  {label:10s} {info.timings['generate'] * 1e3:7.0f}ms "
                      f"{info.timings['cc']:7.2f}s {t_fmu * 1e3:8.1f}ms {t_fmu / t_sim:7.2f}")
                rows.append((name, label, info.timings["generate"], info.timings["cc"], t_fmu,
                             t_fmu / t_sim))
    finally:
        os.environ.pop("XDG_CACHE_HOME", None)
        shutil.rmtree(work, ignore_errors=True)
    if rows:
        print("\nratio = fmpy simulation time of the FMU / in-process simulation time")
    return rows


if __name__ == "__main__":
    main(sys.argv[1:] or MODELS)
