"""models/msl/First.py and Oscillator.py against the MSL 4.0.0 reference results (Dymola).

Each model is simulated with its own experiment settings, the result is written to CSV and
compared with the reference twice: with the project's ``acausal.result.compare`` and with the
independent tool ``tools/compare_results.py`` of the shared folder (exit status 0), both with
the MSL regression tolerance rel = 2e-3.
"""
from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from acausal.result.compare import compare
from acausal.simulate import simulate

MODELS = Path(__file__).resolve().parents[2] / "models" / "msl"


def load_model(name: str):
    """The Model class `name` of models/msl/<name>.py."""
    spec = importlib.util.spec_from_file_location(f"msl_model_{name}", MODELS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, name)


@pytest.mark.parametrize("name", ["First", "Oscillator"])
def test_experiment_annotation_is_msl_s(name):
    exp = load_model(name).experiment
    assert (exp.start_time, exp.stop_time, exp.interval, exp.tolerance) == (0.0, 1.0, 0.001,
                                                                            1e-6)


@pytest.mark.parametrize("name", ["First", "Oscillator"])
def test_matches_msl_reference(name, msl_reference, compare_tool, tmp_path):
    folder = msl_reference(name)
    signals = json.loads((folder / "experiment.json").read_text())["signals"]
    res = simulate(load_model(name))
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


def test_first_gear_couples_motor_and_gear_side_inertias():
    res = simulate(load_model("First"))
    # ratio 10: the motor turns 10 times the gear-side inertia; both start at rest at 0
    assert abs(res["inertia1.phi"] - 10 * res["inertia2.phi"]).max() < 1e-9
    assert res["idealGear.phi_support"].max() == 0.0


def test_oscillator_undamped_branch_grows_at_resonance():
    res = simulate(load_model("Oscillator"))
    early = abs(res["mass1.s"][res.time < 0.2] + 0.5).max()
    late = abs(res["mass1.s"][res.time > 0.8] + 0.5).max()
    damped = abs(res["mass2.s"][res.time > 0.8] + 0.5).max()
    assert late > 3 * early and damped < late
