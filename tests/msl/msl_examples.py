"""The MSL examples we reproduce (models/msl/<Name>.py) and how a test runs one.

``run_example(name, folder)`` runs ``acausal simulate models/msl/<Name>.py --output
<folder>/<Name>.csv`` through the CLI's own entry point (in-process) and returns the Result
read back from that CSV; results are cached per test session, since several tests look at the
same run. ``load_model(name)`` gives the Model class for tests of a model's physics.
"""
from __future__ import annotations

import functools
import importlib.util
import sys
import tempfile
from pathlib import Path

from acausal.cli import main as cli_main
from acausal.result import Result

MODELS = Path(__file__).resolve().parents[2] / "models" / "msl"
_OUT = Path(tempfile.mkdtemp(prefix="acausal-msl-"))


def available() -> list[str]:
    """Names of the example models present in models/msl."""
    return sorted(p.stem for p in MODELS.glob("*.py") if not p.stem.startswith("_"))


def load_model(name: str):
    """The Model class `name` of models/msl/<name>.py."""
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.path.insert(0, str(MODELS))        # as the CLI does: the model's own folder
    try:
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(MODELS))
    return getattr(module, name)


@functools.lru_cache(maxsize=None)
def run_example(name: str, solver: str | None = None) -> tuple[Result, Path]:
    """(result, csv path) of `acausal simulate models/msl/<name>.py --output <csv>` (with
    `--solver <solver>` where one is given)."""
    csv = _OUT / f"{name}{'-' + solver if solver else ''}.csv"
    code = cli_main(["simulate", str(MODELS / f"{name}.py"), "--output", str(csv), "--quiet"]
                    + (["--solver", solver] if solver else []))
    if code != 0:
        raise AssertionError(f"acausal simulate {name}.py exited with {code}")
    return Result.read(csv), csv


@functools.lru_cache(maxsize=None)
def simulate_example(name: str) -> Result:
    """The in-process Result of an example (with its event list, which a CSV does not keep)."""
    from acausal.simulate import simulate
    return simulate(load_model(name))
