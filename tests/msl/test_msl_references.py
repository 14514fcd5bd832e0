"""Every MSL example in models/msl against its MSL 4.0.0 reference result (Dymola).

For each example that has a reference folder in the shared data: the model's experiment is
MSL's (the annotation or the reference run), ``acausal simulate`` runs it, and the
CSV it writes lies inside the 2e-3 tube of the reference for every reference signal, judged
by the project's ``acausal.result.compare`` and by the independent tool
``<shared>/tools/compare_results.py`` (exit status 0).
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from acausal.result.compare import compare
from msl_examples import available, load_model, run_example

REL = 2e-3
#: examples that do not reproduce their reference yet, with the reason (strict: a fix shows)
KNOWN_FAILING: dict[str, str] = {}
EXAMPLES = [pytest.param(n, marks=pytest.mark.xfail(reason=KNOWN_FAILING[n], strict=True))
            if n in KNOWN_FAILING else n for n in available()]


@pytest.mark.parametrize("name", available())
def test_experiment_is_msl_s(name, msl_reference):
    """Stop time, output interval and tolerance are those of the MSL experiment annotation
    or of the reference run (which MSL's regression runs derive from it)."""
    settings = json.loads((msl_reference(name) / "experiment.json").read_text())
    annotation = settings.get("model_experiment_annotation", {})
    exp = load_model(name).experiment
    assert exp.start_time == pytest.approx(settings["start_time"])
    assert exp.stop_time == pytest.approx(settings["stop_time"])
    for ours, run, key in ((exp.interval, settings["interval"], "Interval"),
                           (exp.tolerance, settings["tolerance"], "Tolerance")):
        allowed = [run] + ([annotation[key]] if key in annotation else [])
        if key == "Tolerance" and key not in annotation:
            allowed.append(1e-6)   # Modelica's default tolerance
        assert any(ours == pytest.approx(a) for a in allowed), (key, ours, allowed)


@pytest.mark.parametrize("name", EXAMPLES)
def test_inside_the_msl_tube(name, msl_reference):
    folder = msl_reference(name)
    signals = json.loads((folder / "experiment.json").read_text())["signals"]
    result, _ = run_example(name)
    report = compare(folder / "reference.csv", result, rel=REL)
    assert sorted(s.name for s in report.signals) == sorted(signals)
    assert report.passed, str(report)


@pytest.mark.parametrize("name", EXAMPLES)
def test_independent_tool_accepts_the_result(name, msl_reference, compare_tool):
    folder = msl_reference(name)
    _, csv = run_example(name)
    run = subprocess.run([sys.executable, str(compare_tool), str(folder / "reference.csv"),
                          str(csv), "--rel", str(REL)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.mark.parametrize("name", EXAMPLES)
def test_inside_the_msl_tube_with_radau(name, msl_reference):
    """The same examples with `--solver radau` (Radau IIA instead of SUNDIALS): inside the
    tube as well (events, time tables, index-reduced loops and friction included)."""
    folder = msl_reference(name)
    result, _ = run_example(name, "radau")
    report = compare(folder / "reference.csv", result, rel=REL)
    assert report.passed, str(report)
