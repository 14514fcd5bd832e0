"""What the benchmark scripts share: the best-of-n timer and the loader of MSL example
models (models/msl/<Name>.py, imported by path with its folder on sys.path, as the CLI does,
so sibling packages such as RobotR3 are found)."""
from __future__ import annotations

import math
import pathlib
import time

from acausal.cli import load_module

MSL_MODELS = pathlib.Path(__file__).resolve().parents[1] / "models" / "msl"


def load_msl(name: str):
    """The Model class ``name`` of models/msl/<name>.py."""
    return getattr(load_module(str(MSL_MODELS / f"{name}.py")), name)


def best_of(fn, n: int = 5):
    """(shortest wall time of n calls of fn [s], the value of the last call)."""
    best, value = math.inf, None
    for _ in range(n):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value
