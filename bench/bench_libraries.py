"""Library benchmark: compile and simulation time of MSL examples built from the libraries.

For each model of models/msl (loaded as ``acausal simulate`` loads it): compile time (all
compiler stages, best of 3), the time to build the solver's functions, and the simulation
time of the model's own experiment (MSL's stop time, output interval and tolerance; best of
3), printed with the simulated time and the real-time factor = simulated time / wall time
of the simulation (a run that terminates early, as RobotR3_OneAxis does when its path
planning has come to rest, counts the time it reached). A model that fails to simulate is
reported with the error and the time reached. Run: python bench/bench_libraries.py [NAME...]
"""
from __future__ import annotations

import sys
import time

from common import best_of, load_msl

from acausal.compiler.pipeline import compile_model
from acausal.simulate import options_for
from acausal.solver.simulate import SimulationError, Simulator, parameter_vector

DEFAULT = ("DCPM_CurrentControlled", "RobotR3_OneAxis")
REPEAT = 3




def bench(name: str) -> dict:
    try:
        return _bench(name)
    except Exception as err:  # noqa: BLE001 - report and go on with the next model
        print(f"{name:24s} failed before simulating: {type(err).__name__}: "
              f"{str(err).splitlines()[0] if str(err) else ''}")
        return dict(name=name, error=err)


def _bench(name: str) -> dict:
    model = load_msl(name)
    t_compile, compiled = best_of(lambda: compile_model(model), REPEAT)
    t0 = time.perf_counter()
    sim = Simulator(compiled)
    t_functions = time.perf_counter() - t0
    opts = options_for(compiled)
    p = parameter_vector(compiled)

    def run():
        try:
            return sim.run(opts, p), None
        except SimulationError as err:
            return err.result, err
    t_sim, (result, error) = best_of(run, REPEAT)
    reached = float(result.time[-1]) if result is not None and len(result.time) else 0.0
    simulated = reached - opts.start_time
    row = dict(name=name, compile=t_compile, functions=t_functions, simulate=t_sim,
               stop=opts.stop_time, reached=reached, rtf=simulated / t_sim,
               states=len(compiled.emitted.x), solver=opts.solver,
               events=len(result.events) if result is not None else 0,
               status=getattr(result, "status", "failed"), error=error)
    end = f"stop {opts.stop_time:g} s" + (f", reached {reached:.4g} s ({row['status']})"
                                          if abs(reached - opts.stop_time) > 1e-9 else "")
    print(f"{name:24s} compile {t_compile * 1e3:7.1f} ms  (+ functions "
          f"{t_functions * 1e3:6.1f} ms)  simulate {t_sim * 1e3:8.1f} ms  [{end}, "
          f"interval {opts.interval:g} s, tol {opts.tolerance:g}]  real-time factor "
          f"{row['rtf']:7.2f}  [{opts.solver}, {row['states']} states, {row['events']} events]")
    if error is not None:
        print(f"{'':24s} simulation failed: {str(error).splitlines()[0]}")
    return row


def main(argv=None):
    names = list(argv if argv else sys.argv[1:]) or list(DEFAULT)
    print(f"MSL examples with their own experiments; best of {REPEAT}; real-time factor = "
          f"simulated time / simulation wall time")
    failed = [row["name"] for row in map(bench, names) if row["error"] is not None]
    if failed:
        print("failed:", ", ".join(failed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
