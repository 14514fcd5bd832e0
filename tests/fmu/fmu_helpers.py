"""Helpers of the FMU tests: building FMUs once per session, simulating them with fmpy in a
fresh process, turning fmpy results into acausal Results."""
from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from acausal.result import Result

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
CHILD = HERE / "_simulate_child.py"
KINDS = [(2, "me"), (2, "cs"), (3, "me"), (3, "cs")]
KIND_IDS = ["fmi2-me", "fmi2-cs", "fmi3-me", "fmi3-cs"]


class SimulationFailed(Exception):
    pass


def load_msl_model(name: str):
    """The Model class `name` of models/msl/<name>.py, or None when the file does not exist."""
    path = REPO / "models" / "msl" / f"{name}.py"
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location(f"fmu_msl_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


_counter = [0]


def simulate_fresh(fmu, tmp_path: Path, input=None, timeout=600, **kwargs):
    """fmpy.simulate_fmu(fmu, input=..., **kwargs) in a new Python process."""
    return ok(simulate_fresh_many([dict(fmu=fmu, input=input, **kwargs)], tmp_path, timeout)[0])


def simulate_fresh_many(jobs, tmp_path: Path, timeout=600):
    """Several simulations in one new Python process; each job is a dict of simulate_fmu's
    arguments (``fmu`` and optionally ``input`` a structured array). Returns the results in
    order; a failed simulation is a SimulationFailed instance in its place."""
    specs = []
    for job in jobs:
        job = dict(job)
        _counter[0] += 1
        fmu = job.pop("fmu")
        inp = job.pop("input", None)
        out = tmp_path / f"{Path(fmu).stem}-{_counter[0]}.npy"
        spec = {"fmu": str(fmu), "kwargs": job, "out": str(out)}
        if inp is not None:
            spec["input"] = {"names": list(inp.dtype.names),
                             "rows": [list(map(float, r)) for r in inp]}
        specs.append(spec)
    jobs_path = tmp_path / f"jobs-{_counter[0]}.json"
    jobs_path.write_text(json.dumps(specs))
    r = subprocess.run([sys.executable, str(CHILD), str(jobs_path)], capture_output=True,
                       text=True, timeout=timeout)
    results = []
    for spec in specs:
        out = Path(spec["out"])
        err = Path(spec["out"] + ".error")
        if err.is_file():
            results.append(SimulationFailed(err.read_text()))
        elif out.is_file():
            results.append(np.load(out, allow_pickle=False))
        else:
            results.append(SimulationFailed(f"the simulation process ended with status "
                                            f"{r.returncode}: {r.stderr[-3000:]}"))
    return results


def ok(result):
    """The result of simulate_fresh(_many), raising its failure."""
    if isinstance(result, SimulationFailed):
        raise result
    return result


def to_result(arr, names=None) -> Result:
    names = [n for n in arr.dtype.names if n != "time"] if names is None else list(names)
    return Result(np.asarray(arr["time"], dtype=float), names,
                  np.column_stack([np.asarray(arr[n], dtype=float) for n in names]))
