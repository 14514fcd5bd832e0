"""models/msl/DCPM_Start.py and DCPM_CurrentControlled.py against the MSL 4.0.0 reference
results (Dymola).

Each model is simulated with its own experiment settings (those of the reference run), the
result is written to CSV and compared with the reference twice: with the project's
``acausal.result.compare`` and with the independent tool ``tools/compare_results.py`` of the
shared folder (exit status 0), both with the MSL regression tolerance rel = 2e-3. The
reference of DCPM_CurrentControlled comes from the MSL 3.2.3 regression run (the 4.0.0 file
is not in the shared folder); the model is the same in both versions (only the
enumeration of LimPID's initType was renamed, InitPID to Init).
"""
from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acausal.result.compare import compare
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


@pytest.mark.parametrize("name", NAMES)
def test_matches_msl_reference(name, results, msl_reference, compare_tool, tmp_path):
    folder = msl_reference(name)
    signals = json.loads((folder / "experiment.json").read_text())["signals"]
    res = results(name)
    assert res.status == "ok", res.message
    csv = tmp_path / f"{name}.csv"
    res.to_csv(csv)
    reference = folder / "reference.csv"

    report = compare(reference, csv, rel=2e-3)
    assert sorted(s.name for s in report.signals) == sorted(signals)
    assert report.passed, str(report)

    tool = subprocess.run([sys.executable, str(compare_tool), str(reference), str(csv),
                           "--rel", "2e-3"], capture_output=True, text=True)
    assert tool.returncode == 0, tool.stdout + tool.stderr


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
