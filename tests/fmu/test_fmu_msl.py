"""FMUs of the MSL example models: every kind (FMI 2.0 / 3.0, Model Exchange /
Co-Simulation) passes fmpy's validation without a message, and fmpy's simulation of it, in a
fresh process, stays inside the 2e-3 tube of the MSL reference result (acausal.result.compare).

A model whose file does not exist yet in models/msl is skipped with that reason.
"""
from __future__ import annotations

import json

import pytest
from fmpy.validation import validate_fmu

from acausal.result.compare import compare
from fmu_helpers import KIND_IDS, KINDS, load_msl_model, simulate_fresh, to_result
from shared_data import shared_path

MSL = ["First", "PID_Controller", "DCPM_CurrentControlled", "DoublePendulum", "Fourbar1"]

#: models the in-process simulation does not reproduce yet (tests/msl marks them xfail):
#: their FMUs cannot either
IN_PROCESS_FAILS: dict[str, str] = {}


def _tube_param(name):
    reason = IN_PROCESS_FAILS.get(name)
    marks = [pytest.mark.xfail(reason=reason, strict=False)] if reason else []
    return pytest.param(name, marks=marks, id=name)


def _model(name):
    model = load_msl_model(name)
    if model is None:
        pytest.skip(f"models/msl/{name}.py does not exist yet")
    return model


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
@pytest.mark.parametrize("name", MSL)
def test_fmu_validates(name, kind, build_fmu):
    fmu = build_fmu(name, _model(name), *kind)
    assert validate_fmu(str(fmu)) == []


@pytest.mark.parametrize("kind", KINDS, ids=KIND_IDS)
@pytest.mark.parametrize("name", [_tube_param(n) for n in MSL])
def test_fmu_matches_msl_reference(name, kind, build_fmu, tmp_path):
    model = _model(name)
    folder = shared_path("reference", "msl", name)
    experiment = json.loads((folder / "experiment.json").read_text())
    signals = experiment["signals"]
    fmu = build_fmu(name, model, *kind)
    interval = model.experiment.interval or experiment["interval"]
    arr = simulate_fresh(fmu, tmp_path, output=signals, output_interval=interval)
    report = compare(folder / "reference.csv", to_result(arr, signals), rel=2e-3)
    worst = max(report.signals, key=lambda s: s.ratio)
    print(f"{name} FMI{kind[0]} {kind[1].upper()}: worst tube ratio {worst.ratio:.3g} "
          f"({worst.name})")
    assert report.passed, str(report)


#: more MSL examples, two kinds each: time tables (periodic, jumps), LimPID variants
EXTRA = ["MT_CombiTimeTable_Test1", "MT_LimPID"]
EXTRA_KINDS = [(2, "me"), (3, "cs")]


@pytest.mark.parametrize("kind", EXTRA_KINDS, ids=["fmi2-me", "fmi3-cs"])
@pytest.mark.parametrize("name", EXTRA)
def test_more_msl_examples(name, kind, build_fmu, tmp_path):
    test_fmu_validates(name, kind, build_fmu)
    test_fmu_matches_msl_reference(name, kind, build_fmu, tmp_path)
