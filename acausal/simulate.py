"""The thin layer that joins compiler, solver and result: ``simulate(Model) -> Result``."""
from __future__ import annotations

from .compiler.pipeline import CompiledModel, compile_model
from .lang.component import ModelError
from .solver.simulate import SimulationError, SimulationOptions, Simulator, parameter_vector

SOLVERS = ("cvodes", "idas", "radau")


def options_for(compiled: CompiledModel, start_time=None, stop_time=None, interval=None,
                tolerance=None, solver=None) -> SimulationOptions:
    """Experiment settings of the model, overridden by the arguments that are not None."""
    exp = compiled.experiment
    t0 = exp.start_time if start_time is None else float(start_time)
    tf = exp.stop_time if stop_time is None else float(stop_time)
    if not tf > t0:
        raise ModelError(f"stop time {tf:g} must be after the start time {t0:g}")
    if interval is None:
        interval = exp.interval if exp.interval else (tf - t0) / 500.0
    if not interval > 0:
        raise ModelError(f"the output interval must be positive, got {interval:g}")
    tol = exp.tolerance if tolerance is None else float(tolerance)
    if not 0 < tol < 1:
        raise ModelError(f"the tolerance must be between 0 and 1, got {tol:g}")
    solver = solver or exp.solver
    if solver is None:
        solver = "cvodes" if compiled.emitted.is_ode else "idas"
    solver = solver.lower()
    if solver not in SOLVERS:
        raise ModelError(f"unknown solver '{solver}'; choose one of {', '.join(SOLVERS)}")
    if solver == "cvodes" and not compiled.emitted.is_ode:
        raise ModelError(f"CVODES needs an ODE, but {compiled.name} has algebraic iteration "
                         f"variables ({', '.join(s.name() for s in compiled.emitted.z)}); "
                         f"use --solver idas (or radau)")
    if solver == "radau" and tol < 1e-14:
        raise ModelError(f"the Radau integrator needs a tolerance of at least 1e-14 (rounding "
                         f"bounds its error estimate), got {tol:g}")
    return SimulationOptions(t0, tf, float(interval), tol, solver)


def simulate(model, *, start_time=None, stop_time=None, interval=None, tolerance=None,
             solver=None, parameters: dict | None = None, progress=None,
             variable_filter: str | None = None):
    """Compile (if needed) and simulate a model; returns a Result.

    model: a Model subclass or instance, or a CompiledModel. parameters: {name: value} for
    Real parameters (no recompilation). variable_filter: a regular expression; the result
    holds only the variables whose name it matches (re.search), and only those are computed
    (None: every variable). Raises SimulationError (with .result, the partial result) when
    the solver fails.
    """
    compiled = model if isinstance(model, CompiledModel) else compile_model(model)
    sim = getattr(compiled, "_simulator", None)
    if sim is None:
        sim = Simulator(compiled)
        compiled._simulator = sim
    opts = options_for(compiled, start_time, stop_time, interval, tolerance, solver)
    p = parameter_vector(compiled, parameters)
    return sim.run(opts, p, progress, variable_filter)


__all__ = ["simulate", "compile_model", "SimulationError", "options_for"]
