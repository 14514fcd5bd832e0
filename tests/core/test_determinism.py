"""Determinism: the same model gives bit-identical results, in one process and across
processes with different string-hash seeds (set and dict orders of names differ there)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acausal.compiler.pipeline import compile_model
from acausal.simulate import simulate

from .models import BouncingBall, CapacitorLoop, CartesianPendulum

TESTS_DIR = str(Path(__file__).resolve().parents[1])


@pytest.mark.parametrize("model", [CartesianPendulum, CapacitorLoop, BouncingBall])
def test_two_runs_are_bit_identical(model):
    a = simulate(compile_model(model))
    b = simulate(compile_model(model))
    assert a.names == b.names
    np.testing.assert_array_equal(a.time, b.time)
    assert a.data.tobytes() == b.data.tobytes()
    assert a.events == b.events
    # and the same compiled model run twice
    c = compile_model(model)
    assert simulate(c).data.tobytes() == simulate(c).data.tobytes()


def test_reused_integrators_give_the_results_of_fresh_ones():
    """A parameter study on one compiled model (the integrator of a grid is built once and
    reused): each run equals, bit for bit, the run of a freshly compiled model."""
    c = compile_model(CartesianPendulum)
    runs = [simulate(c, parameters={"L": L}) for L in (1.3, 0.9, 1.3)]
    assert runs[0].data.tobytes() == runs[2].data.tobytes()
    fresh = simulate(compile_model(CartesianPendulum), parameters={"L": 0.9})
    assert runs[1].data.tobytes() == fresh.data.tobytes()
    assert not np.array_equal(runs[0]["x"], runs[1]["x"])


_CHILD = r"""
import hashlib, json, sys
sys.path.insert(0, sys.argv[1])
from core.models import MODELS
from acausal.compiler.pipeline import STAGES, compile_model
from acausal.simulate import simulate
out = {}
for name in sys.argv[2:]:
    cm = compile_model(MODELS[name])
    res = simulate(cm)
    out[name] = {
        "data": hashlib.sha256(res.time.tobytes() + res.data.tobytes()).hexdigest(),
        "names": res.names,
        "states": cm.emitted.x_names,
        "z": [s.name() for s in cm.emitted.z],
        "dumps": {s: hashlib.sha256(cm.dump(s).encode()).hexdigest() for s in STAGES
                  if s != "instantiate"},
    }
print(json.dumps(out))
"""

_NAMES = ["CartesianPendulum", "CapacitorLoop", "BouncingBall"]


@pytest.fixture(scope="module")
def seeded_runs():
    runs = []
    for seed in ("0", "1", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        proc = subprocess.run([sys.executable, "-c", _CHILD, TESTS_DIR, *_NAMES], env=env,
                              capture_output=True, text=True, timeout=120, cwd=TESTS_DIR)
        assert proc.returncode == 0, proc.stderr[-3000:]
        runs.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    return runs


def test_results_do_not_depend_on_the_hash_seed(seeded_runs):
    first = seeded_runs[0]
    for other in seeded_runs[1:]:
        for name in _NAMES:
            for key in ("data", "names", "states", "z"):
                assert first[name][key] == other[name][key], (name, key)


def test_intermediate_forms_do_not_depend_on_the_hash_seed(seeded_runs):
    first = seeded_runs[0]
    for other in seeded_runs[1:]:
        for name in _NAMES:
            diff = [s for s in first[name]["dumps"]
                    if first[name]["dumps"][s] != other[name]["dumps"][s]]
            assert not diff, (name, diff)
