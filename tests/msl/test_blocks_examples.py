"""MSL Blocks examples against the MSL 4.0.0 reference results (Dymola, MAP-LIB).

Each model in models/msl is simulated with its experiment settings; every reference signal
must lie in the tube of ``acausal.result.compare`` with rel = 2e-3, and the independent tool
``<shared>/tools/compare_results.py REF RES --rel 2e-3`` must accept the result as well.
The reference folder is found through the ``msl_reference`` fixture of tests/conftest.py
(or the same lookup written inline: $ACAUSAL_SHARED, else /work/shared; the test is skipped
when it is absent, unless ACAUSAL_REQUIRE_REFERENCES=1).
"""
from __future__ import annotations

import importlib.util
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acausal.result.compare import compare
from acausal.simulate import simulate

REPO = Path(__file__).resolve().parents[2]
MODELS = REPO / "models" / "msl"
REL = 2e-3


def _reference_folder(request, name: str) -> Path:
    try:
        lookup = request.getfixturevalue("msl_reference")
    except pytest.FixtureLookupError:
        lookup = None
    if lookup is not None:
        return lookup(name)
    env = os.environ.get("ACAUSAL_SHARED")
    root = Path(env) if env else Path("/work/shared")
    folder = root / "reference" / "msl" / name
    if not (folder / "reference.csv").is_file():
        message = f"MSL reference result '{name}' not found in {root}"
        if os.environ.get("ACAUSAL_REQUIRE_REFERENCES") == "1":
            pytest.fail(message + " and ACAUSAL_REQUIRE_REFERENCES=1")
        pytest.skip(message)
    return folder


def _load_model(name: str):
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


@pytest.fixture(scope="module")
def results():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = simulate(_load_model(name))
        return cache[name]
    return get


@pytest.mark.parametrize("name", ["PID_Controller", "MT_LimPID"])
def test_experiment_matches_reference_settings(request, name):
    folder = _reference_folder(request, name)
    settings = json.loads((folder / "experiment.json").read_text())
    exp = _load_model(name).experiment
    assert exp.start_time == pytest.approx(settings["start_time"])
    assert exp.stop_time == pytest.approx(settings["stop_time"])
    assert exp.interval == pytest.approx(settings["interval"])
    assert exp.tolerance == pytest.approx(settings["tolerance"])


@pytest.mark.parametrize("name", ["PID_Controller", "MT_LimPID"])
def test_every_reference_signal_in_the_tube(request, results, name):
    folder = _reference_folder(request, name)
    res = results(name)
    assert res.status == "ok"
    report = compare(folder / "reference.csv", res, rel=REL)
    signals = json.loads((folder / "experiment.json").read_text())["signals"]
    assert sorted(s.name for s in report.signals) == sorted(signals)
    assert report.passed, str(report)


@pytest.mark.parametrize("name", ["PID_Controller", "MT_LimPID"])
def test_independent_comparison_tool_accepts_result(request, results, tmp_path, name):
    folder = _reference_folder(request, name)
    try:
        tool = request.getfixturevalue("compare_tool")
    except pytest.FixtureLookupError:
        tool = folder.parents[2] / "tools" / "compare_results.py"
        if not tool.is_file():
            pytest.skip("tools/compare_results.py not found")
    out = tmp_path / f"{name}.csv"
    results(name).to_csv(out)
    run = subprocess.run([sys.executable, str(tool), str(folder / "reference.csv"), str(out),
                          "--rel", str(REL)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


def test_pid_controller_saturates_and_recovers(results):
    """The physics of the example: the motor holds the load torque (10 N.m, driving
    forward) with -10 N.m at rest, hits the limit yMin = -yMax = -12 N.m while braking, and
    the drive follows the reference speed at the end."""
    res = results("PID_Controller")
    tau = res["PI.y"]
    assert res.value("PI.y", 0.0) == pytest.approx(-10.0, rel=1e-9)
    assert tau.min() == pytest.approx(-12.0, abs=1e-9)
    assert tau.max() <= -6.0
    braking = (res.time > 2.2) & (res.time < 3.4)
    assert np.all(np.abs(tau[braking] + 12) < 1e-9)
    # the planned move has exactly the four switching instants of KinematicPTP
    assert sorted(round(t, 9) for t, k in res.events if k == "time event") == pytest.approx(
        [0.5, 1.5, 0.5 + math.pi / 2, 1.5 + math.pi / 2])
    assert res.value("inertia1.w", 4.0) == pytest.approx(res.value("integrator.y", 4.0),
                                                         abs=1e-3)
    # the reference speed is the integral of the planned acceleration: back to 0 at the end
    assert res.value("integrator.y", 4.0) == pytest.approx(0.0, abs=1e-9)


def test_mt_limpid_initial_saturation(results):
    """PID2 starts saturated at yMax and PID3 at yMin (steady state), PID1 and PID4
    inside the limits; the homotopy simplified models only guide the initialisation."""
    res = results("MT_LimPID")
    assert res.value("PID2.y", 0.0) == pytest.approx(1.0)
    assert res.value("PID3.y", 0.0) == pytest.approx(0.0, abs=1e-12)
    assert res.value("PID1.y", 0.0) == pytest.approx(0.5)
    assert res.value("PID4.y", 0.0) == pytest.approx(0.5)
    # steady state: the integrators do not move before the set-point steps at t = 1
    for k in range(1, 5):
        assert res.value(f"PID{k}.I.y", 0.99) == pytest.approx(res.value(f"PID{k}.I.y", 0))
