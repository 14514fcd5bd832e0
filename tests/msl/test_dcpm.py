"""models/msl/DCPM_Start.py and DCPM_CurrentControlled.py: their experiments are those of
the MSL reference runs, and the physics checks beyond the reference results (analytic steady
states, the current controller's limits). The comparison with the MSL references themselves,
with the project's acausal.result.compare and with the shared folder's tools/compare_results.py,
is in test_msl_references.py for every example. The reference of DCPM_CurrentControlled comes
from the MSL 3.2.3 regression run (the 4.0.0 file is not in the shared folder); the model is the
same in both versions (only the enumeration of LimPID's initType was renamed, InitPID to Init).
"""
from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

from acausal.simulate import simulate

MODELS = Path(__file__).resolve().parents[2] / "models" / "msl"
NAMES = ["DCPM_Start", "DCPM_CurrentControlled"]


def load_model(name: str):
    """The Model class `name` of models/msl/<name>.py."""
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


@pytest.fixture(scope="module")
def results():
    """Each model simulated once with its experiment settings."""
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = simulate(load_model(name))
        return cache[name]
    return get


@pytest.mark.parametrize("name", NAMES)
def test_experiment_is_the_reference_run_s(name, msl_reference):
    exp = load_model(name).experiment
    ref = json.loads((msl_reference(name) / "experiment.json").read_text())
    assert (exp.start_time, exp.stop_time) == (ref["start_time"], ref["stop_time"])
    assert exp.interval == pytest.approx(ref["interval"])
    assert exp.tolerance == pytest.approx(ref["tolerance"])


def test_start_reaches_the_analytic_steady_states(results):
    """Loss-free machine: kPhi = ViNominal/wNominal with ViNominal = 100 - 0.05*100 = 95 V.
    At 100 V without load the speed is Va/kPhi (ia = 0); after the load step TLoad the
    current is TLoad/kPhi and the speed (Va - Ra*ia)/kPhi."""
    res = results("DCPM_Start")
    wN = 1425 * 2 * math.pi / 60
    kphi = 95 / wN
    t = res.time
    before = (t > 1.45) & (t < 1.5)
    assert res["loadInertia.w"][before] == pytest.approx(100 / kphi, rel=1e-3)
    assert abs(res["dcpm.la.i"][before]).max() < 0.5
    ia = 63.66 / kphi
    assert res["dcpm.la.i"][-1] == pytest.approx(ia, rel=1e-3)
    assert res["loadInertia.w"][-1] == pytest.approx((100 - 0.05 * ia) / kphi, rel=1e-3)
    # rotor and load turn together; the machine's own speed output is the same
    assert np.allclose(res["dcpm.wMechanical"], res["loadInertia.w"], atol=1e-8)
    assert np.allclose(res["dcpm.ia"], res["dcpm.la.i"], atol=1e-10)


def test_current_controller_holds_the_nominal_current(results):
    """The PI controller drives ia to the reference IaNominal = 100 A within a few armature
    time constants and keeps it there while the machine accelerates."""
    res = results("DCPM_CurrentControlled")
    t = res.time
    assert abs(res["dcpm.la.i"][t < 0.1]).max() < 1e-9
    settled = t > 0.2
    assert res["dcpm.la.i"][settled] == pytest.approx(100.0, abs=0.5)
    assert res["PID.controlError"][settled] == pytest.approx(0.0, abs=0.5)
    # the voltage stays within the controller's limit
    assert abs(res["firstOrder.y"]).max() <= 100.0 + 1e-6
