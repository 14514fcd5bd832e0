"""Run fmpy.simulate_fmu in this (fresh) process: ``python _simulate_child.py JOBS``.

JOBS is a JSON file with a list of {"fmu": path, "kwargs": {...}, "out": path} and optionally
"input": {"names": [...], "rows": [...]}. Each result (a structured array) is saved to its
"out" with numpy.save; a failing job writes its error message to "out" + ".error" instead.
"""
import json
import sys
import traceback

import numpy as np


def run(job):
    from fmpy import simulate_fmu
    kwargs = dict(job.get("kwargs", {}))
    inp = job.get("input")
    if inp:
        dtype = [(n, float) for n in inp["names"]]
        kwargs["input"] = np.array([tuple(r) for r in inp["rows"]], dtype=dtype)
    result = simulate_fmu(job["fmu"], **kwargs)
    np.save(job["out"], result, allow_pickle=False)


if __name__ == "__main__":
    for job in json.loads(open(sys.argv[1]).read()):
        try:
            run(job)
        except Exception as e:  # noqa: BLE001 - reported to the parent test
            with open(job["out"] + ".error", "w") as f:
                f.write(f"{type(e).__name__}: {e}\n{traceback.format_exc()[-2000:]}")
